/* pk_jump.c - the jump phase machine (thesis 2.2.1, 3.2-3.4; SPEC 5).
 *
 *   STAND --command ok--> THRUST --t >= T--> FLIGHT_RETRACT --apex--> FLIGHT_EXTEND
 *     ^                                                                   | touchdown
 *     +------------------------ settled ---------- LANDING <--------------+
 *   any phase --watchdog/fall--> DAMPING (terminal until re-init)
 *
 * Frames: world W (z up), stance frame S = W yawed by the heading at command time with its
 * origin on the support directly below the start CoM, body frame B (x forward).  R_sb maps
 * B -> S.  During thrust the feet are fixed in S and the desired base pose comes from the
 * thrust trajectory; desired feet in B follow eq. 2.7, q_des from analytic IK (eq. 2.8),
 * dq_des from the trajectory's own velocity through the leg Jacobian (eq. 2.9), tau_ff from
 * the minimum-norm gravity-compensating force split (eq. 2.10-2.14). */
#include "pronk/pk_jump.h"
#include "pronk/pk_kin.h"
#include "pronk/pk_wbc.h"
#include "pronk/pk_pd.h"
#include "pronk/pk_linalg.h"

#include <math.h>
#include <string.h>

#define BLEND_T        0.1f    /* Hermite blend duration [s] (thesis 3.2.1) */
#define DLS_LAMBDA     0.005f  /* damped least squares for dq_des near knee extension */
#define LAND_MIN_T     0.3f    /* minimum landing phase duration [s] */
#define LAND_MAX_T     1.0f    /* "stands again" at the latest this long after touchdown [s] */
#define LAND_GAIN_T    0.25f   /* landing -> stand gain ramp starts at this time [s] */
#define SETTLE_DQ      0.5f    /* max |dq| [rad/s] for "settled" */
#define APEX_VZ_MARGIN 0.2f    /* apex when estimated vz < -margin [m/s] */
#define TD_TIMEOUT     0.8f    /* touchdown fallback after apex [s] */
#define REACH_MARGIN   1.0f    /* predictive check slack on velocity/torque limits (1 = exact) */
#define BALLISTIC_TOL  0.30f   /* predicted landing may miss the target by tol + frac * dist [m] */
#define BALLISTIC_FRAC 0.5f
#define BOOT_BLEND_T   0.5f    /* blend from the measured pose to stand at boot [s] */
#define BOOT_BLEND_TICKS 500   /* the same in ticks (integer: no float boundary) */

/* Desired joint state at thrust time t: eq. 2.7 - 2.9.  Also returns the desired R (B -> S)
 * and each leg's Jacobian at q (J[leg], base frame) for the caller's torque mapping. */
static pk_kin_status_t thrust_joint_ref(const pk_jump_t *j, float t, float q[PK_NUM_JOINTS],
                                        float dq[PK_NUM_JOINTS], float R_d[3][3], float acc_c[3],
                                        float J[PK_NUM_LEGS][3][3])
{
    const pk_robot_t *rb = j->rb;
    float c[3], dc[3], phi[3], dphi[3], w[3], b_d[3], com_s[3], d[3], p[3], v[3], wx[3];
    int leg, k;
    pk_kin_status_t worst = PK_KIN_OK, s;
    pk_thrust_eval(&j->thrust, t, c, dc, phi, dphi);
    pk_rot_from_euler(phi[0], phi[1], phi[2], R_d);
    pk_omega_from_euler_rates(phi, dphi, w);
    pk_mat_vec(PK_C3(R_d), rb->com_offset, com_s);
    for (k = 0; k < 3; ++k) b_d[k] = c[k] - com_s[k];
    for (leg = 0; leg < PK_NUM_LEGS; ++leg) {
        /* eq. 2.7: foot in the desired base frame */
        for (k = 0; k < 3; ++k) d[k] = j->foot_stance[leg][k] - b_d[k];
        pk_matT_vec(PK_C3(R_d), d, p);
        s = pk_kin_ik(rb, leg, p, &q[3 * leg]);
        if (s > worst) worst = s;
        /* foot velocity in B: R_d^T (-dc - w x (f - c)) */
        for (k = 0; k < 3; ++k) d[k] = j->foot_stance[leg][k] - c[k];
        pk_cross(w, d, wx);
        for (k = 0; k < 3; ++k) d[k] = -dc[k] - wx[k];
        pk_matT_vec(PK_C3(R_d), d, v);
        pk_kin_jacobian(rb, leg, &q[3 * leg], J[leg]);
        pk_kin_dq_from_v(PK_C3(J[leg]), v, DLS_LAMBDA, &dq[3 * leg]);   /* eq. 2.9 */
    }
    if (acc_c) {
        float c2[3], dc2[3], phi2[3], dphi2[3], h = 0.002f;
        float tb = t + h > j->thrust.T ? j->thrust.T : t + h;
        float ta = t - h < 0.0f ? 0.0f : t - h;
        pk_thrust_eval(&j->thrust, ta, c, dc, phi, dphi);
        pk_thrust_eval(&j->thrust, tb, c2, dc2, phi2, dphi2);
        for (k = 0; k < 3; ++k) acc_c[k] = tb > ta ? (dc2[k] - dc[k]) / (tb - ta) : 0.0f;
    }
    return worst;
}

static void set_phase(pk_jump_t *j, pk_phase_t p, int64_t tick)
{
    j->phase = p;
    j->tick_phase = tick;
    j->status.phase = p;
    j->status.changed = 1;
    memcpy(j->q_blend_from, j->q_des, sizeof j->q_des);
    j->tick_blend = tick;
}

void pk_jump_init(pk_jump_t *j, const pk_robot_t *rb, const pk_mlp_t *net)
{
    memset(j, 0, sizeof *j);
    j->rb = rb;
    j->net = net;
    j->phase = PK_PHASE_STAND;
    j->tick = -1;
    j->status.id = -1;
    j->status.rejected_id = -1;
    j->status.phase = PK_PHASE_STAND;
    j->status.tick_liftoff = j->status.tick_apex = -1;
    j->status.tick_touchdown = j->status.tick_stand = -1;
    j->status.scale = 1.0f;
    memcpy(j->q_des, rb->q_stand, sizeof j->q_des);
}

void pk_jump_damp(pk_jump_t *j, pk_reason_t why)
{
    if (j->phase == PK_PHASE_DAMPING) return;
    if (j->phase != PK_PHASE_STAND) j->status.result = PK_RESULT_ABORTED;
    j->status.reason = why;
    set_phase(j, PK_PHASE_DAMPING, j->tick);
}

static int all_finite(const float *v, int n)
{
    int i;
    for (i = 0; i < n; ++i)
        if (!isfinite(v[i])) return 0;
    return 1;
}

/* How far joint angle q [rad] of joint type jt lies outside its limits less check_q_margin
 * (0 inside). */
static float margin_excess(const pk_robot_t *rb, int jt, float q)
{
    float lo = rb->q_min[jt] + rb->check_q_margin, hi = rb->q_max[jt] - rb->check_q_margin;
    return q < lo ? lo - q : (q > hi ? q - hi : 0.0f);
}

/* Start feet in hull order FR, FL, RL, RR (legs 0 1 3 2). */
static const int hull_legs[PK_NUM_LEGS] = { 0, 1, 3, 2 };

/* The hull's edges (direction and length) for hull_out: once per plan, step jumps only. */
static void hull_edges(pk_jump_t *j)
{
    int e;
    for (e = 0; e < PK_NUM_LEGS; ++e) {
        const float *a = j->foot_stance[hull_legs[e]], *b = j->foot_stance[hull_legs[(e + 1) % PK_NUM_LEGS]];
        float ex = b[0] - a[0], ey = b[1] - a[1];
        j->hull_e[e][0] = ex;
        j->hull_e[e][1] = ey;
        j->hull_e[e][2] = sqrtf(ex * ex + ey * ey);
    }
}

/* How far (x, y) lies outside the counter-clockwise hull of the stance feet [m] (max over its
 * edges of the outward distance; <= g: inside the hull grown by g). */
static float hull_out(const pk_jump_t *j, float x, float y)
{
    float worst = -1e9f;
    int e;
    for (e = 0; e < PK_NUM_LEGS; ++e) {
        const float *a = j->foot_stance[hull_legs[e]];
        float ex = j->hull_e[e][0], ey = j->hull_e[e][1], len = j->hull_e[e][2];
        /* outward normal (ey, -ex) / len */
        float out = len > 1e-6f ? ((x - a[0]) * ey - (y - a[1]) * ex) / len : 0.0f;
        if (out > worst) worst = out;
    }
    return worst;
}

/* Predictive check of one thrust sample at time t: workspace (IK reach, base height, knee
 * clearance), joint limits less check_q_margin (at the lift-off sample also the joints'
 * stopping points under the flight gains, stop_acc), joint speed from eq. 2.9 up to check_dq_frac
 * of the limit (shorten_dq_frac for a shortened plan), and the torque-speed envelope of the
 * torques for m (c_ddot + g) split by eq. 2.13 and mapped by eq. 2.14.  The two margins
 * leave room for what the plan does not see: tracking error and the trunk driving the legs
 * through still-loaded feet around lift-off (docs/training.md, limits).  Sets *excess. */
static pk_reason_t check_sample(pk_jump_t *j, float t, float *excess)
{
    const pk_robot_t *rb = j->rb;
    float q[PK_NUM_JOINTS], dq[PK_NUM_JOINTS], R_d[3][3], acc[3], r[PK_NUM_LEGS][3];
    float f[PK_NUM_LEGS][3], w[6], tau[PK_NUM_JOINTS], c[3], dc[3], phi[3], dphi[3];
    float b_d[3], com_s[3], worst = 0.0f, J[PK_NUM_LEGS][3][3];
    float frac = j->shorten_k > 0 ? rb->shorten_dq_frac : rb->check_dq_frac;
    int contact[PK_NUM_LEGS] = { 1, 1, 1, 1 };
    int k, leg;
    pk_kin_status_t ks;
    pk_reason_t why = PK_REASON_NONE;

    ks = thrust_joint_ref(j, t, q, dq, R_d, acc, J);
    pk_thrust_eval(&j->thrust, t, c, dc, phi, dphi);
    pk_mat_vec(PK_C3(R_d), rb->com_offset, com_s);
    for (k = 0; k < 3; ++k) b_d[k] = c[k] - com_s[k];
    if (ks == PK_KIN_UNREACHABLE) { *excess = 0.01f; return PK_REASON_WORKSPACE; }
    if (b_d[2] < rb->ws_z_min) { *excess = rb->ws_z_min - b_d[2]; return PK_REASON_WORKSPACE; }
    for (leg = 0; leg < PK_NUM_LEGS; ++leg) {
        float p[3], kn[3], kw[3], rc;
        pk_kin_fk(rb, leg, &q[3 * leg], p);
        rc = pk_kin_leg_reach(rb, leg, p);
        if (rc > rb->leg_reach_max) { *excess = rc - rb->leg_reach_max; return PK_REASON_WORKSPACE; }
        if (rc < rb->leg_reach_min) { *excess = rb->leg_reach_min - rc; return PK_REASON_WORKSPACE; }
        pk_kin_knee(rb, leg, &q[3 * leg], kn);             /* knee above the support */
        pk_mat_vec(PK_C3(R_d), kn, kw);
        if (b_d[2] + kw[2] < rb->knee_clearance) {
            *excess = rb->knee_clearance - (b_d[2] + kw[2]);
            return PK_REASON_WORKSPACE;
        }
        for (k = 0; k < 3; ++k) r[leg][k] = j->foot_stance[leg][k] - c[k];
        if (j->cmd.target.dz > PK_FLAT_DZ) {   /* step up: thigh housing above a platform */
            float hb[3], hw[3], low;
            pk_kin_thigh_joint(rb, leg, q[3 * leg], hb);
            pk_mat_vec(PK_C3(R_d), hb, hw);
            low = b_d[2] + hw[2] - rb->housing_radius - j->cmd.target.dz;   /* above the top */
            if (hull_out(j, b_d[0] + hw[0], b_d[1] + hw[1])
                    > rb->foot_radius + rb->step_margin - rb->housing_radius
                && low < rb->step_clear) {
                *excess = rb->step_clear - low;
                return PK_REASON_STEP_CLEARANCE;
            }
        }
    }
    for (k = 0; k < PK_NUM_JOINTS; ++k) {
        float e = margin_excess(rb, k % 3, q[k]);
        if (ks == PK_KIN_JOINT_LIMIT || e > 0.0f) { why = PK_REASON_JOINT_LIMIT; if (e > worst) worst = e; }
    }
    if (t >= j->thrust.T) {       /* lift-off: each joint must also stop inside, q + dq |dq| / (2 a) */
        for (k = 0; k < PK_NUM_JOINTS; ++k) {
            float e = margin_excess(rb, k % 3, q[k] + dq[k] * fabsf(dq[k]) / (2.0f * rb->stop_acc[k % 3]));
            if (e > 0.0f) { why = PK_REASON_JOINT_LIMIT; if (e > worst) worst = e; }
        }
    }
    if (why != PK_REASON_NONE) { *excess = worst > 0.0f ? worst : 0.01f; return why; }
    for (k = 0; k < PK_NUM_JOINTS; ++k) {
        float e = fabsf(dq[k]) / (frac * rb->dq_max[k % 3]) - 1.0f;
        if (e > 0.0f) { why = PK_REASON_VELOCITY_LIMIT; if (e > worst) worst = e; }
    }
    if (why != PK_REASON_NONE) { *excess = worst; return why; }
    pk_wbc_gravity_wrench(rb, w);
    for (k = 0; k < 3; ++k) w[k] += rb->mass * acc[k];
    if (pk_wbc_force_split(PK_C3(r), contact, w, f) != 0) { *excess = 0.01f; return PK_REASON_WORKSPACE; }
    for (leg = 0; leg < PK_NUM_LEGS; ++leg)                 /* eq. 2.14 with the plan's J */
        pk_wbc_leg_tau(PK_C3(J[leg]), PK_C3(R_d), f[leg], &tau[3 * leg]);
    for (k = 0; k < PK_NUM_JOINTS; ++k) {
        /* envelope of SPEC 6 at the planned speed; tolerance (margin - 1) x tau_max: the PD may
         * saturate briefly, as on the real robot, but not by more than that */
        int jt = k % 3;
        float tm = rb->tau_max[jt], x = dq[k] / rb->dq_max[jt];
        float hi = pk_clampf(tm * (1.0f - x), 0.0f, tm), lo = pk_clampf(tm * (-1.0f - x), -tm, 0.0f);
        float e = (tau[k] > hi ? tau[k] - hi : (tau[k] < lo ? lo - tau[k] : 0.0f)) / tm;
        if (e > rb->torque_margin - 1.0f) { why = PK_REASON_TORQUE_LIMIT; if (e - (rb->torque_margin - 1.0f) > worst) worst = e - (rb->torque_margin - 1.0f); }
    }
    *excess = worst;
    return why;
}

/* Step-clearance sample i of a down jump (PK_STEP_PER_TICK in pk_jump.h): flight time
 * tau = i x PK_CHECK_DT after the planned lift-off.  Sets *excess [m] on a refusal. */
static pk_reason_t step_sample(pk_jump_t *j, int i, float *excess)
{
    const pk_robot_t *rb = j->rb;
    float tau = (float)i * PK_CHECK_DT, q[PK_NUM_JOINTS], R[3][3];
    float pos[3], qa[PK_NUM_JOINTS], grow = rb->foot_radius + rb->step_margin;
    float t_apex = (j->thrust.v_lo[2] + APEX_VZ_MARGIN) / PK_G, worst = 0.0f;
    int k, leg;
    if (tau > j->ball.t_flight) tau = j->ball.t_flight;
    if (t_apex < PK_DT) t_apex = PK_DT;              /* apex is detected after lift-off */
    /* leg references as pk_jump_step flies them: q_lo -> q_retract, then at apex -> q_stand */
    for (k = 0; k < PK_NUM_JOINTS; ++k) {
        float h = pk_hermite_blend(tau < t_apex ? tau : t_apex, BLEND_T);
        qa[k] = j->q_lo[k] + h * (rb->q_retract[k] - j->q_lo[k]);
        q[k] = tau < t_apex ? qa[k]
             : qa[k] + pk_hermite_blend(tau - t_apex, BLEND_T) * (rb->q_stand[k] - qa[k]);
    }
    /* CoM parabola (eq. 2.21) and attitude: lift-off roll / pitch, yaw with its rate */
    for (k = 0; k < 3; ++k) pos[k] = j->thrust.c_lo[k] + j->thrust.v_lo[k] * tau;
    pos[2] -= 0.5f * PK_G * tau * tau;
    pk_rot_from_euler(j->att_lo[0], j->att_lo[1], j->att_lo[2] + j->dyaw_lo * tau, R);
    for (leg = 0; leg < PK_NUM_LEGS; ++leg) {
        float p[3], d[3], f[3], bottom;
        pk_kin_fk(rb, leg, &q[3 * leg], p);
        for (k = 0; k < 3; ++k) d[k] = p[k] - rb->com_offset[k];
        pk_mat_vec(PK_C3(R), d, f);
        for (k = 0; k < 3; ++k) f[k] += pos[k];
        /* over the start platform: inside the start hull grown by `grow` */
        bottom = f[2] - rb->foot_radius;          /* sphere bottom above the start support */
        if (hull_out(j, f[0], f[1]) <= grow && rb->step_clear - bottom > worst)
            worst = rb->step_clear - bottom;
    }
    *excess = worst;
    return worst > 0.0f ? PK_REASON_STEP_CLEARANCE : PK_REASON_NONE;
}

/* Up to `budget` step-clearance samples; PK_REASON_NONE while they pass.  The first call
 * also computes the lift-off leg reference and attitude (an IK of all legs: not on the
 * command tick, whose budget the policy call fills). */
static pk_reason_t step_check(pk_jump_t *j, int budget)
{
    if (j->step_i == 0 && j->step_n >= 0) {
        float dq[PK_NUM_JOINTS], R_d[3][3], J[PK_NUM_LEGS][3][3], c[3], dc[3], dphi[3];
        thrust_joint_ref(j, j->thrust.T, j->q_lo, dq, R_d, 0, J);
        pk_thrust_eval(&j->thrust, j->thrust.T, c, dc, j->att_lo, dphi);
        j->dyaw_lo = dphi[2];
    }
    while (budget-- > 0 && j->step_i <= j->step_n) {
        float e = 0.0f;
        pk_reason_t why = step_sample(j, j->step_i, &e);
        j->step_i++;
        if (why != PK_REASON_NONE) { j->status.excess = e; return why; }
    }
    return PK_REASON_NONE;
}

/* Run up to `budget` samples of the predictive check; PK_REASON_NONE while it passes. */
static pk_reason_t check_step(pk_jump_t *j, int budget)
{
    if (j->check_i == 0 && fabsf(j->cmd.target.dz) > PK_FLAT_DZ) hull_edges(j);
    while (budget-- > 0 && j->check_i <= j->check_n) {
        float t = (float)j->check_i * PK_CHECK_DT;
        float e = 0.0f;
        pk_reason_t why;
        if (t > j->thrust.T) t = j->thrust.T;
        why = check_sample(j, t, &e);
        j->check_i++;
        if (why != PK_REASON_NONE) { j->status.excess = e; return why; }
    }
    return PK_REASON_NONE;
}

/* Refuse a command before planning (validation). */
static pk_result_t reject(pk_jump_t *j, const pk_jump_cmd_t *cmd, pk_reason_t why)
{
    j->status.rejected_id = cmd->id;
    j->status.rejected_reason = why;
    j->status.changed = 1;
    /* BUSY / NOT_READY: the running (or aborted) jump's id, result and reason stay */
    if (why == PK_REASON_BUSY || why == PK_REASON_NOT_READY) return PK_RESULT_REJECTED;
    j->status.id = cmd->id;
    j->status.excess = 0.0f;
    j->status.scale = 1.0f;
    j->status.result = PK_RESULT_REJECTED;
    j->status.reason = why;
    return PK_RESULT_REJECTED;
}

/* Plan j->cmd at s = 1 - shorten_k x PK_SHORTEN_STEP from the measured state: action (policy
 * for the scaled target, or the commanded one), stance frame, thrust trajectory and the
 * immediate feasibility (lift-off speed, ballistic).  Returns the refusal reason (excess in
 * status.excess) or PK_REASON_NONE; the predictive check then runs over the next ticks. */
static pk_reason_t plan(pk_jump_t *j, const pk_low_state_t *st)
{
    const pk_robot_t *rb = j->rb;
    const pk_jump_cmd_t *cmd = &j->cmd;
    pk_target_t tgt = cmd->target;
    float s = 1.0f - (float)j->shorten_k * PK_SHORTEN_STEP;
    float tg[6], action[PK_ACTION_DIM], R_sb[3][3], rpy[3], p[3], c0[3], zero[3] = { 0, 0, 0 };
    float phi0[3], az, h = 0.0f, com_s[3];
    int leg, k;

    tgt.dx *= s; tgt.dy *= s; tgt.droll *= s; tgt.dpitch *= s; tgt.dyaw *= s;   /* dz kept */
    tg[0] = tgt.dx; tg[1] = tgt.dy; tg[2] = tgt.dz;
    tg[3] = tgt.droll; tg[4] = tgt.dpitch; tg[5] = tgt.dyaw;
    j->status.scale = s;
    j->status.excess = 0.0f;
    if (cmd->use_action) {
        memcpy(action, cmd->action, sizeof action);
    } else if (!j->net || pk_policy_act(j->net, rb, &tgt, action, &j->scratch) != 0) {
        return PK_REASON_POLICY;
    }
    memcpy(j->status.action, action, sizeof action);

    /* Stance frame from the measured state (eq. 2.7 inputs): heading, feet, start CoM. */
    pk_euler_from_quat(st->quat, rpy);
    j->yaw0 = rpy[2];
    pk_rot_from_euler(0.0f, 0.0f, j->yaw0, j->R_heading);
    pk_rot_stance(j->yaw0, st->quat, R_sb);
    pk_mat_vec(PK_C3(R_sb), rb->com_offset, com_s);
    for (leg = 0; leg < PK_NUM_LEGS; ++leg) {
        pk_kin_fk(rb, leg, &st->q[3 * leg], p);
        pk_mat_vec(PK_C3(R_sb), p, j->foot_stance[leg]);   /* relative to the base for now */
        h += j->foot_stance[leg][2];
    }
    h = -h / PK_NUM_LEGS + rb->foot_radius;      /* base origin height above the support */
    for (leg = 0; leg < PK_NUM_LEGS; ++leg) {     /* shift: origin below the CoM, on the support */
        j->foot_stance[leg][0] -= com_s[0];
        j->foot_stance[leg][1] -= com_s[1];
        j->foot_stance[leg][2] += h;
    }
    c0[0] = 0.0f; c0[1] = 0.0f; c0[2] = h + com_s[2];
    memcpy(j->com0, c0, sizeof c0);

    az = (fabsf(tg[0]) < 1e-5f && fabsf(tg[1]) < 1e-5f) ? 0.0f : atan2f(tg[1], tg[0]);
    phi0[0] = rpy[0]; phi0[1] = rpy[1]; phi0[2] = 0.0f;
    if (pk_thrust_plan(&j->thrust, c0, zero, phi0, zero, action, az) != 0)
        return PK_REASON_NOT_FINITE;

    /* Ballistic feasibility (eq. 2.21): lift-off speed, comes down at the landing height,
     * lands near the (scaled) target. */
    for (k = 0; k < 3; ++k) {
        j->status.liftoff_pos[k] = j->thrust.c_lo[k];
        j->status.liftoff_vel[k] = j->thrust.v_lo[k];
    }
    j->status.t_liftoff = j->thrust.T;
    j->z_land = c0[2] + tg[2];
    pk_ballistic_predict(j->thrust.c_lo, j->thrust.v_lo, j->z_land, &j->ball);
    for (k = 0; k < 3; ++k) j->status.landing_pos[k] = j->ball.landing[k];
    j->status.apex_height = j->ball.apex_z;
    {
        float v2 = j->thrust.v_lo[0] * j->thrust.v_lo[0] + j->thrust.v_lo[1] * j->thrust.v_lo[1]
                   + j->thrust.v_lo[2] * j->thrust.v_lo[2];
        float ex = j->ball.landing[0] - tg[0], ey = j->ball.landing[1] - tg[1];
        float dist = sqrtf(tg[0] * tg[0] + tg[1] * tg[1]);
        float miss = sqrtf(ex * ex + ey * ey) - (BALLISTIC_TOL + BALLISTIC_FRAC * dist);
        j->status.excess = sqrtf(v2) / rb->max_liftoff_speed - 1.0f;
        if (j->status.excess > 0.0f) return PK_REASON_VELOCITY_LIMIT;
        j->status.excess = j->ball.lands ? 0.0f : j->z_land - j->ball.apex_z;
        if (!j->ball.lands || j->thrust.v_lo[2] <= 0.0f) return PK_REASON_BALLISTIC;
        j->status.excess = miss;
        if (miss > 0.0f) return PK_REASON_BALLISTIC;
    }
    j->status.excess = 0.0f;
    return PK_REASON_NONE;
}

/* Standing in CHECK with the command PENDING; `changed` only if that is new (a shorter
 * re-plan changes neither). */
static void check_pending(pk_jump_t *j)
{
    if (j->phase != PK_PHASE_CHECK || j->status.result != PK_RESULT_PENDING) j->status.changed = 1;
    j->status.result = PK_RESULT_PENDING;
    j->status.reason = PK_REASON_NONE;
    j->phase = PK_PHASE_CHECK;
    j->status.phase = PK_PHASE_CHECK;
}

/* A plan was made at `tick`: the predictive check of its whole thrust runs over the next
 * ticks (PK_CHECK_PER_TICK samples each) while the robot keeps standing. */
static pk_result_t plan_taken(pk_jump_t *j, int64_t tick)
{
    check_pending(j);
    j->status.tick_liftoff = j->status.tick_apex = -1;
    j->status.tick_touchdown = j->status.tick_stand = -1;
    j->replan = 0;
    j->check_i = 0;
    j->check_n = (int)ceilf(j->thrust.T / PK_CHECK_DT);
    j->step_i = 0;
    j->step_n = -1;
    if (j->cmd.target.dz < -PK_FLAT_DZ && j->ball.lands)     /* down jump: replay its flight */
        j->step_n = (int)ceilf(j->ball.t_flight / PK_CHECK_DT);
    j->tick_command = tick;
    return PK_RESULT_PENDING;
}

/* The plan of j->cmd was refused for `why`: plan one PK_SHORTEN_STEP shorter on the next
 * tick when the command allows it (flat policy jump, a feasibility reason, within
 * max_shorten), else refuse the command with the full-length plan's reason, excess and
 * action. */
static pk_result_t plan_refused(pk_jump_t *j, pk_reason_t why, int64_t tick)
{
    const pk_jump_cmd_t *cmd = &j->cmd;
    int k_max = (int)floorf(cmd->max_shorten / PK_SHORTEN_STEP + 1e-3f);
    if (j->shorten_k == 0) {
        j->reason_full = why;
        j->excess_full = j->status.excess;
        memcpy(j->action_full, j->status.action, sizeof j->action_full);
    }
    if (!cmd->use_action && fabsf(cmd->target.dz) <= PK_FLAT_DZ && j->shorten_k < k_max
        && why >= PK_REASON_BALLISTIC && why <= PK_REASON_TORQUE_LIMIT) {
        j->shorten_k++;
        j->replan = 1;
        j->tick_command = tick;
        check_pending(j);
        return PK_RESULT_PENDING;
    }
    j->status.changed = 1;
    j->replan = 0;
    j->phase = PK_PHASE_STAND;
    j->status.phase = PK_PHASE_STAND;
    j->status.result = PK_RESULT_REJECTED;
    j->status.reason = j->reason_full;
    j->status.excess = j->excess_full;
    j->status.scale = 1.0f;
    memcpy(j->status.action, j->action_full, sizeof j->action_full);
    j->status.rejected_id = cmd->id;
    j->status.rejected_reason = j->reason_full;
    return PK_RESULT_REJECTED;
}

pk_result_t pk_jump_command(pk_jump_t *j, const pk_jump_cmd_t *cmd, const pk_low_state_t *st)
{
    const pk_robot_t *rb = j->rb;
    float tg[6];
    int i;
    pk_reason_t why;

    tg[0] = cmd->target.dx; tg[1] = cmd->target.dy; tg[2] = cmd->target.dz;
    tg[3] = cmd->target.droll; tg[4] = cmd->target.dpitch; tg[5] = cmd->target.dyaw;
    if (j->phase == PK_PHASE_DAMPING || !j->have_q_des) return reject(j, cmd, PK_REASON_NOT_READY);
    if (j->phase != PK_PHASE_STAND) return reject(j, cmd, PK_REASON_BUSY);
    if (st->tick - j->tick_blend < BOOT_BLEND_TICKS)          /* still blending to stand */
        return reject(j, cmd, PK_REASON_NOT_READY);
    if (!all_finite(tg, 6) || !all_finite(&cmd->max_shorten, 1)
        || (cmd->use_action && !all_finite(cmd->action, PK_ACTION_DIM)))
        return reject(j, cmd, PK_REASON_NOT_FINITE);
    for (i = 0; i < 6; ++i)
        if (tg[i] < rb->target_min[i] || tg[i] > rb->target_max[i])
            return reject(j, cmd, PK_REASON_OUT_OF_ENVELOPE);
    if (cmd->max_shorten < 0.0f || cmd->max_shorten > PK_SHORTEN_MAX)
        return reject(j, cmd, PK_REASON_OUT_OF_ENVELOPE);
    if (cmd->use_action)
        for (i = 0; i < PK_ACTION_DIM; ++i)
            if (cmd->action[i] < rb->action_min[i] || cmd->action[i] > rb->action_max[i])
                return reject(j, cmd, PK_REASON_OUT_OF_ENVELOPE);

    j->cmd = *cmd;
    j->shorten_k = 0;
    j->status.id = cmd->id;
    why = plan(j, st);
    if (why != PK_REASON_NONE) return plan_refused(j, why, st->tick);
    return plan_taken(j, st->tick);
}

/* Start the thrust on the tick after `tick`. */
static void start_thrust(pk_jump_t *j, int64_t tick)
{
    const pk_robot_t *rb = j->rb;
    j->status.result = PK_RESULT_ACCEPTED;
    j->tick_thrust = tick + 1;
    j->tick_lo_plan = j->tick_thrust + (int64_t)(int32_t)ceilf(j->thrust.T / PK_DT);
    pk_liftoff_init(&j->liftoff, rb->liftoff_force, 3, j->tick_thrust + (int64_t)(int32_t)(0.8f * j->thrust.T / PK_DT));
    set_phase(j, PK_PHASE_THRUST, j->tick_thrust);
}

/* Hermite blend of q_des from q_blend_from to target over BLEND_T (or T). */
static void blend_to(pk_jump_t *j, int64_t tick, const float target[PK_NUM_JOINTS], float T,
                     float q[PK_NUM_JOINTS])
{
    float s = pk_hermite_blend((float)(tick - j->tick_blend) * PK_DT, T);
    int k;
    for (k = 0; k < PK_NUM_JOINTS; ++k) q[k] = j->q_blend_from[k] + s * (target[k] - j->q_blend_from[k]);
}

void pk_jump_step(pk_jump_t *j, const pk_low_state_t *st, pk_low_cmd_t *cmd)
{
    const pk_robot_t *rb = j->rb;
    float R_sb[3][3], rpy[3], kp[PK_NUM_JOINTS], kd[PK_NUM_JOINTS];
    int k;
    int64_t tick = st->tick;

    j->status.changed = 0;
    if (!j->have_q_des) { /* boot: blend from where the joints are */
        memcpy(j->q_blend_from, st->q, sizeof j->q_blend_from);
        memcpy(j->q_des, st->q, sizeof j->q_des);
        j->tick_blend = tick;
        j->tick_phase = tick;
        j->have_q_des = 1;
    }
    j->tick = tick;
    memset(cmd, 0, sizeof *cmd);
    cmd->tick = tick;
    pk_euler_from_quat(st->quat, rpy);
    pk_rot_stance(j->yaw0, st->quat, R_sb);

    switch (j->phase) {
    case PK_PHASE_STAND:
    case PK_PHASE_CHECK:
        blend_to(j, tick, rb->q_stand, BOOT_BLEND_T, cmd->q_des);
        pk_pd_gains(rb, PK_GAINS_STAND, kp, kd);
        pk_wbc_gravity_comp(rb, st, PK_C3(R_sb), cmd->tau_ff);
        if (j->phase == PK_PHASE_CHECK && tick > j->tick_command && j->replan) {
            pk_reason_t why = plan(j, st);        /* a shorter plan: its own tick */
            if (why != PK_REASON_NONE) plan_refused(j, why, tick);
            else plan_taken(j, tick);
        } else if (j->phase == PK_PHASE_CHECK && tick > j->tick_command) {  /* not on the plan's tick */
            pk_reason_t why = j->check_i <= j->check_n ? check_step(j, PK_CHECK_PER_TICK)
                                                       : step_check(j, PK_STEP_PER_TICK);
            if (why != PK_REASON_NONE) {          /* refused: keep standing (or plan shorter) */
                plan_refused(j, why, tick);
            } else if (j->check_i > j->check_n && j->step_i > j->step_n) {
                memcpy(j->q_des, cmd->q_des, sizeof j->q_des);
                start_thrust(j, tick);
            }
        }
        break;

    case PK_PHASE_THRUST: {
        float t = (float)(tick - j->tick_thrust) * PK_DT, R_d[3][3], J[PK_NUM_LEGS][3][3];
        thrust_joint_ref(j, t, cmd->q_des, cmd->dq_des, R_d, 0, J);
        pk_pd_gains(rb, PK_GAINS_THRUST, kp, kd);
        pk_wbc_gravity_comp(rb, st, PK_C3(R_sb), cmd->tau_ff);
        if (pk_liftoff_update(&j->liftoff, tick, st->foot_force) && j->status.tick_liftoff < 0)
            j->status.tick_liftoff = j->liftoff.tick_fired;
        if (tick >= j->tick_lo_plan) { /* last thrust tick (t >= T): flight starts next tick */
            memcpy(j->q_des, cmd->q_des, sizeof j->q_des);
            set_phase(j, PK_PHASE_FLIGHT_RETRACT, tick + 1);
            j->vz_est = j->thrust.v_lo[2];
            pk_apex_init(&j->apex, j->tick_lo_plan + (int64_t)(int32_t)(j->ball.t_apex / PK_DT), APEX_VZ_MARGIN);
        }
        break;
    }

    case PK_PHASE_FLIGHT_RETRACT:
    case PK_PHASE_FLIGHT_EXTEND: {
        float a_w[3], R_wb[3][3];
        pk_rot_from_quat(st->quat, R_wb);
        pk_mat_vec(PK_C3(R_wb), st->accel, a_w);
        j->vz_est += (a_w[2] - PK_G) * PK_DT;   /* specific force -> vertical acceleration */
        if (j->status.tick_liftoff < 0 && pk_liftoff_update(&j->liftoff, tick, st->foot_force))
            j->status.tick_liftoff = j->liftoff.tick_fired;
        if (j->phase == PK_PHASE_FLIGHT_RETRACT) {
            blend_to(j, tick, rb->q_retract, BLEND_T, cmd->q_des);
            if (pk_apex_update(&j->apex, tick, j->vz_est)) {
                j->status.tick_apex = tick;
                memcpy(j->q_des, cmd->q_des, sizeof j->q_des);
                set_phase(j, PK_PHASE_FLIGHT_EXTEND, tick);
                pk_touchdown_init(&j->touchdown, rb->touchdown_force, rb->touchdown_debounce);
                j->touchdown.min_feet = rb->touchdown_min_feet;
            }
        } else {
            blend_to(j, tick, rb->q_stand, BLEND_T, cmd->q_des);
            if (pk_touchdown_update(&j->touchdown, tick, st->foot_force)
                || (float)(tick - j->tick_phase) * PK_DT > TD_TIMEOUT) {
                j->status.tick_touchdown = j->touchdown.fired ? j->touchdown.tick_fired : tick;
                memcpy(j->q_des, cmd->q_des, sizeof j->q_des);
                set_phase(j, PK_PHASE_LANDING, tick);
            }
        }
        pk_pd_gains(rb, PK_GAINS_FLIGHT, kp, kd);
        break;
    }

    case PK_PHASE_LANDING: {
        float t = (float)(tick - j->tick_phase) * PK_DT, s, kp2[PK_NUM_JOINTS], kd2[PK_NUM_JOINTS];
        float dqmax = 0.0f;
        blend_to(j, tick, rb->q_stand, BLEND_T, cmd->q_des);
        pk_pd_gains(rb, PK_GAINS_LANDING, kp, kd);
        pk_pd_gains(rb, PK_GAINS_STAND, kp2, kd2);
        s = pk_hermite_blend(t - LAND_GAIN_T, LAND_MIN_T);   /* ramp to stand gains */
        for (k = 0; k < PK_NUM_JOINTS; ++k) {
            kp[k] += s * (kp2[k] - kp[k]);
            kd[k] += s * (kd2[k] - kd[k]);
            if (fabsf(st->dq[k]) > dqmax) dqmax = fabsf(st->dq[k]);
        }
        pk_wbc_stance_ff(rb, st, PK_C3(R_sb), rb->land_kv, rb->land_kw, cmd->tau_ff);   /* balance */
        if (fabsf(rpy[0]) > PK_FALL_ANGLE || fabsf(rpy[1]) > PK_FALL_ANGLE) {
            memcpy(j->q_des, cmd->q_des, sizeof j->q_des);
            pk_jump_damp(j, PK_REASON_FALL);
            break;
        }
        if ((t >= LAND_GAIN_T + LAND_MIN_T && dqmax < SETTLE_DQ) || t >= LAND_MAX_T) {
            j->status.tick_stand = tick;
            j->status.result = PK_RESULT_LANDED;
            memcpy(j->q_des, cmd->q_des, sizeof j->q_des);
            set_phase(j, PK_PHASE_STAND, tick);
            j->tick_blend = tick - BOOT_BLEND_TICKS; /* already at stand */
        }
        break;
    }

    case PK_PHASE_DAMPING:
    default:
        memcpy(cmd->q_des, st->q, sizeof cmd->q_des);
        pk_pd_gains(rb, PK_GAINS_DAMPING, kp, kd);
        break;
    }
    memcpy(cmd->kp, kp, sizeof kp);
    memcpy(cmd->kd, kd, sizeof kd);
    memcpy(j->q_des, cmd->q_des, sizeof j->q_des);
    j->status.tick = tick;
}
