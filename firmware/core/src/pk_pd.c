/* pk_pd.c - PD gain schedule (thesis eq. 2.15): the same (kp [N m/rad],
 * kd [N m s/rad]) on all 12 joints for a phase.  An unknown set gives the damping gains. */
#include "pronk/pk_pd.h"

void pk_pd_gains(const pk_robot_t *rb, pk_gain_set_t set, float kp[PK_NUM_JOINTS], float kd[PK_NUM_JOINTS])
{
    pk_gain_t g;
    int i;
    switch (set) {
    case PK_GAINS_STAND:   g = rb->gain_stand; break;
    case PK_GAINS_THRUST:  g = rb->gain_thrust; break;
    case PK_GAINS_FLIGHT:  g = rb->gain_flight; break;
    case PK_GAINS_LIFTOFF: g = rb->gain_liftoff; break;
    case PK_GAINS_LANDING: g = rb->gain_landing; break;
    case PK_GAINS_DAMPING:
    default:               g = rb->gain_damping; break;
    }
    for (i = 0; i < PK_NUM_JOINTS; ++i) {
        kp[i] = g.kp;
        kd[i] = g.kd;
    }
}
