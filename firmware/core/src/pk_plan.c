/* pk_plan.c - the jump planner (see pk_plan.h; thesis 2.2.1, 3.2-3.4).
 *
 * Frames: world W (z up), stance frame S = W yawed by the heading at command time with its
 * origin on the support directly below the start CoM, body frame B (x forward).  R_sb maps
 * B -> S.  During thrust the feet are fixed in S and the desired base pose comes from the
 * thrust trajectory; desired feet in B follow eq. 2.7, q_des from analytic IK (eq. 2.8),
 * dq_des from the trajectory's own velocity through the leg Jacobian (eq. 2.9). */
#include "pronk/pk_plan.h"
#include "pronk/pk_linalg.h"

#include <math.h>
#include <string.h>

#define DLS_LAMBDA     0.005f  /* damped least squares for dq_des near knee extension [m] */
#define ACC_FD_H       0.002f  /* half step of the central difference for the CoM acceleration [s] */
#define BALLISTIC_TOL  0.30f   /* predicted landing may miss the target by tol + frac * dist [m] */
#define BALLISTIC_FRAC 0.5f    /* [-] */
#define INPLACE_XY     1e-5f   /* |dx|, |dy| below this: an in-place jump, azimuth 0 [m] */
#define SHORTEN_ROUND  1e-3f   /* rounding slack of max_shorten / PK_SHORTEN_STEP [-] */
#define RETIME_MARGIN \
    0.002f  /* retimed crouch: lowest CoM this far above the base-height floor
                                * (covers the CoM offset turning with the planned pitch) [m] */

#define HERMITE_PEAK 1.5f    /* peak of d/dx (3x^2 - 2x^3) [-] */

float pk_flight_blend_t(const pk_robot_t *rb, const float from[PK_NUM_JOINTS], const float to[PK_NUM_JOINTS])
{
    float T = PK_BLEND_T;
    int k;
    for (k = 0; k < PK_NUM_JOINTS; ++k) {
        float t = HERMITE_PEAK * fabsf(to[k] - from[k]) / (PK_BLEND_DQ_FRAC * rb->dq_max[k % 3]);
        if (t > T) T = t;
    }
    return T;
}

void pk_plan_begin(pk_plan_t *p, const pk_jump_cmd_t *cmd)
{
    p->cmd = *cmd;
    p->shorten_k = 0;
    p->retime = 1;
}

/* Stance frame from the measured state (eq. 2.7 inputs): heading, feet, start CoM c0; rpy =
 * the measured attitude. */
static void stance_frame(pk_plan_t *p, const pk_robot_t *rb, const pk_low_state_t *st, float rpy[3],
                         float c0[3], float *com_dz)
{
    float R_sb[3][3], q_foot[3], com_s[3], h = 0.0f;
    int leg;
    pk_euler_from_quat(st->quat, rpy);
    p->yaw0 = rpy[2];
    pk_rot_from_euler(0.0f, 0.0f, p->yaw0, p->R_heading);
    pk_rot_stance(p->yaw0, st->quat, R_sb);
    pk_mat_vec(PK_C3(R_sb), rb->com_offset, com_s);
    for (leg = 0; leg < PK_NUM_LEGS; ++leg) {
        pk_kin_fk(rb, leg, &st->q[3 * leg], q_foot);
        pk_mat_vec(PK_C3(R_sb), q_foot, p->foot_stance[leg]);   /* relative to the base for now */
        h += p->foot_stance[leg][2];
    }
    h = -h / PK_NUM_LEGS + rb->foot_radius;      /* base origin height above the support */
    for (leg = 0; leg < PK_NUM_LEGS; ++leg) {     /* shift: origin below the CoM, on the support */
        p->foot_stance[leg][0] -= com_s[0];
        p->foot_stance[leg][1] -= com_s[1];
        p->foot_stance[leg][2] += h;
    }
    c0[0] = 0.0f;
    c0[1] = 0.0f;
    c0[2] = h + com_s[2];
    *com_dz = com_s[2];
    memcpy(p->com0, c0, sizeof p->com0);
}

/* Ballistic feasibility (eq. 2.21) of the (scaled) target tg as planned: comes down at the
 * landing height, lands near the target (the flown lift-off, slower when the motors saturate,
 * is judged by the check: pk_check_flown_liftoff).  Sets p->excess. */
static pk_reason_t feasible(pk_plan_t *p, const float tg[PK_TARGET_DIM])
{
    const float *v = p->thrust.v_lo;
    float ex = p->ball.landing[0] - tg[0], ey = p->ball.landing[1] - tg[1];
    float dist = sqrtf(tg[0] * tg[0] + tg[1] * tg[1]);
    float miss = sqrtf(ex * ex + ey * ey) - (BALLISTIC_TOL + BALLISTIC_FRAC * dist);
    p->excess = p->ball.lands ? 0.0f : p->z_land - p->ball.apex_z;
    if (!p->ball.lands || v[2] <= 0.0f) return PK_REASON_BALLISTIC;
    p->excess = miss;
    if (miss > 0.0f) return PK_REASON_BALLISTIC;
    p->excess = 0.0f;
    return PK_REASON_NONE;
}

pk_reason_t pk_plan_make(pk_plan_t *p, const pk_robot_t *rb, const pk_mlp_t *net, const pk_low_state_t *st)
{
    const pk_jump_cmd_t *cmd = &p->cmd;
    pk_target_t tgt = cmd->target;
    float s = 1.0f - (float)p->shorten_k * PK_SHORTEN_STEP;
    float tg[PK_TARGET_DIM], action[PK_ACTION_DIM], rpy[3], c0[3], zero[3] = { 0, 0, 0 }, phi0[3], az, com_dz;

    tgt.dx *= s;
    tgt.dy *= s;
    tgt.droll *= s;
    tgt.dpitch *= s;
    tgt.dyaw *= s;   /* dz kept */
    tg[0] = tgt.dx;
    tg[1] = tgt.dy;
    tg[2] = tgt.dz;
    tg[3] = tgt.droll;
    tg[4] = tgt.dpitch;
    tg[5] = tgt.dyaw;
    p->scale = s;
    p->excess = 0.0f;
    if (cmd->use_action) {
        memcpy(action, cmd->action, sizeof action);
    } else if (!net || pk_policy_act(net, rb, &tgt, action, &p->scratch) != 0) {
        return PK_REASON_POLICY;
    }
    stance_frame(p, rb, st, rpy, c0, &com_dz);
    if (p->retime && rb->retime_t_min > 0.0f)   /* plan within the base-height floor */
        action[PK_A_T_TH] =
            pk_thrust_retime(c0, action, rb->ws_z_min + com_dz + RETIME_MARGIN, rb->retime_t_min);
    memcpy(p->action, action, sizeof action);
    az = (fabsf(tg[0]) < INPLACE_XY && fabsf(tg[1]) < INPLACE_XY) ? 0.0f : atan2f(tg[1], tg[0]);
    phi0[0] = rpy[0];
    phi0[1] = rpy[1];
    phi0[2] = 0.0f;
    if (pk_thrust_plan(&p->thrust, c0, zero, phi0, zero, action, az) != 0) return PK_REASON_NOT_FINITE;
    p->z_land = c0[2] + tg[2];
    pk_ballistic_predict(p->thrust.c_lo, p->thrust.v_lo, p->z_land, &p->ball);
    return feasible(p, tg);
}

int pk_plan_shorten(pk_plan_t *p, pk_reason_t why, float excess, const float action[PK_ACTION_DIM])
{
    const pk_jump_cmd_t *cmd = &p->cmd;
    int k_max = (int)floorf(cmd->max_shorten / PK_SHORTEN_STEP + SHORTEN_ROUND);
    if (p->shorten_k == 0) {
        p->reason_full = why;
        p->excess_full = excess;
        memcpy(p->action_full, action, sizeof p->action_full);
    }
    if (!cmd->use_action && fabsf(cmd->target.dz) <= PK_FLAT_DZ && p->shorten_k < k_max
        && why >= PK_REASON_BALLISTIC && why <= PK_REASON_TORQUE_LIMIT) {
        p->shorten_k++;
        return 1;
    }
    return 0;
}

/* CoM acceleration at t by central difference of the trajectory velocity (one-sided at the
 * ends of [0, T]). */
static void com_acc(const pk_thrust_t *tr, float t, float acc_c[3])
{
    float c[3], dc[3], phi[3], dphi[3], c2[3], dc2[3], phi2[3], dphi2[3];
    float tb = t + ACC_FD_H > tr->T ? tr->T : t + ACC_FD_H;
    float ta = t - ACC_FD_H < 0.0f ? 0.0f : t - ACC_FD_H;
    int k;
    pk_thrust_eval(tr, ta, c, dc, phi, dphi);
    pk_thrust_eval(tr, tb, c2, dc2, phi2, dphi2);
    for (k = 0; k < 3; ++k) acc_c[k] = tb > ta ? (dc2[k] - dc[k]) / (tb - ta) : 0.0f;
}

pk_kin_status_t pk_plan_joint_ref(const pk_plan_t *p, const pk_robot_t *rb, float t, float q[PK_NUM_JOINTS],
                                  float dq[PK_NUM_JOINTS], float R_d[3][3], float acc_c[3],
                                  float J[PK_NUM_LEGS][3][3])
{
    float c[3], dc[3], phi[3], dphi[3], w[3], b_d[3], com_s[3], d[3], pf[3], v[3], wx[3];
    int leg, k;
    pk_kin_status_t worst = PK_KIN_OK, s;
    pk_thrust_eval(&p->thrust, t, c, dc, phi, dphi);
    pk_rot_from_euler(phi[0], phi[1], phi[2], R_d);
    pk_omega_from_euler_rates(phi, dphi, w);
    pk_mat_vec(PK_C3(R_d), rb->com_offset, com_s);
    for (k = 0; k < 3; ++k) b_d[k] = c[k] - com_s[k];
    for (leg = 0; leg < PK_NUM_LEGS; ++leg) {
        /* eq. 2.7: foot in the desired base frame */
        for (k = 0; k < 3; ++k) d[k] = p->foot_stance[leg][k] - b_d[k];
        pk_matT_vec(PK_C3(R_d), d, pf);
        s = pk_kin_ik(rb, leg, pf, &q[3 * leg]);
        if (s > worst) worst = s;
        /* foot velocity in B: R_d^T (-dc - w x (f - c)) */
        for (k = 0; k < 3; ++k) d[k] = p->foot_stance[leg][k] - c[k];
        pk_cross(w, d, wx);
        for (k = 0; k < 3; ++k) d[k] = -dc[k] - wx[k];
        pk_matT_vec(PK_C3(R_d), d, v);
        pk_kin_jacobian(rb, leg, &q[3 * leg], J[leg]);
        pk_kin_dq_from_v(PK_C3(J[leg]), v, DLS_LAMBDA, &dq[3 * leg]);   /* eq. 2.9 */
    }
    if (acc_c) com_acc(&p->thrust, t, acc_c);
    return worst;
}
