/* pk_pd.h - PD gain schedule per phase (thesis 2.2.1 eq. 2.15). */
#ifndef PK_PD_H
#define PK_PD_H

#include "pk_robot.h"

typedef enum {
    PK_GAINS_STAND = 0,
    PK_GAINS_THRUST,
    PK_GAINS_FLIGHT,
    PK_GAINS_LIFTOFF,
    PK_GAINS_LANDING,
    PK_GAINS_DAMPING
} pk_gain_set_t;

/* Fill kp/kd for all 12 joints from the robot's gains for `set`. */
void pk_pd_gains(const pk_robot_t *rb, pk_gain_set_t set, float kp[PK_NUM_JOINTS], float kd[PK_NUM_JOINTS]);

#endif
