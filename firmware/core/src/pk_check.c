/* pk_check.c - the predictive check of a plan (see pk_check.h). */
#include "pronk/pk_check.h"
#include "pronk/pk_kin.h"
#include "pronk/pk_wbc.h"
#include "pronk/pk_linalg.h"

#include <math.h>
#include <string.h>

/* Excess reported when the violated quantity has no distance of its own (IK unreachable, force
 * split singular, IK clamped at a joint limit inside the margins) [m or rad]. */
#define EXCESS_UNKNOWN 0.01f
#define HULL_FAR       -1e9f   /* "outside by" start value of hull_out [m] */
#define HULL_MIN_EDGE  1e-6f   /* hull edges shorter than this give no outward distance [m] */

/* Start feet in hull order FR, FL, RL, RR (legs 0 1 3 2). */
static const int hull_legs[PK_NUM_LEGS] = { 0, 1, 3, 2 };

void pk_check_begin(pk_check_t *c, const pk_plan_t *p)
{
    c->thrust_i = 0;
    c->thrust_n = (int)ceilf(p->thrust.T / PK_CHECK_DT);
    c->platform_i = 0;
    c->platform_n = -1;
    if (p->cmd.target.dz < -PK_FLAT_DZ && p->ball.lands)     /* down jump: replay its flight */
        c->platform_n = (int)ceilf(p->ball.t_flight / PK_CHECK_DT);
    c->reason = PK_REASON_NONE;
    c->excess = 0.0f;
}

int pk_check_done(const pk_check_t *c)
{
    return c->reason == PK_REASON_NONE && c->thrust_i > c->thrust_n && c->platform_i > c->platform_n;
}

void pk_check_waive(pk_check_t *c)
{
    c->reason = PK_REASON_NONE;
    c->excess = 0.0f;
}

/* The hull's edges (direction and length) for hull_out: once per plan, step jumps only. */
static void hull_edges(pk_check_t *c, const pk_plan_t *p)
{
    int e;
    for (e = 0; e < PK_NUM_LEGS; ++e) {
        const float *a = p->foot_stance[hull_legs[e]], *b = p->foot_stance[hull_legs[(e + 1) % PK_NUM_LEGS]];
        float ex = b[0] - a[0], ey = b[1] - a[1];
        c->hull_e[e][0] = ex;
        c->hull_e[e][1] = ey;
        c->hull_e[e][2] = sqrtf(ex * ex + ey * ey);
    }
}

/* How far (x, y) lies outside the counter-clockwise hull of the stance feet [m] (max over its
 * edges of the outward distance; <= g: inside the hull grown by g). */
static float hull_out(const pk_check_t *c, const pk_plan_t *p, float x, float y)
{
    float worst = HULL_FAR;
    int e;
    for (e = 0; e < PK_NUM_LEGS; ++e) {
        const float *a = p->foot_stance[hull_legs[e]];
        float ex = c->hull_e[e][0], ey = c->hull_e[e][1], len = c->hull_e[e][2];
        /* outward normal (ey, -ex) / len */
        float out = len > HULL_MIN_EDGE ? ((x - a[0]) * ey - (y - a[1]) * ex) / len : 0.0f;
        if (out > worst) worst = out;
    }
    return worst;
}

/* How far joint angle q [rad] of joint type jt lies outside its limits less check_q_margin
 * (0 inside). */
static float margin_excess(const pk_robot_t *rb, int jt, float q)
{
    float lo = rb->q_min[jt] + rb->check_q_margin, hi = rb->q_max[jt] - rb->check_q_margin;
    return q < lo ? lo - q : (q > hi ? q - hi : 0.0f);
}

/* Workspace of one leg at joint angles q (base at b_d, orientation R_d): reach, knee above the
 * support, and for a step up its thigh housing clear of the platform. */
static pk_reason_t leg_clear(const pk_check_t *c, const pk_plan_t *p, const pk_robot_t *rb, int leg,
                             const float q[3], const float (*R_d)[3], const float b_d[3], float *excess)
{
    float pf[3], kn[3], kw[3], rc;
    pk_kin_fk(rb, leg, q, pf);
    rc = pk_kin_leg_reach(rb, leg, pf);
    if (rc > rb->leg_reach_max) {
        *excess = rc - rb->leg_reach_max;
        return PK_REASON_WORKSPACE;
    }
    if (rc < rb->leg_reach_min) {
        *excess = rb->leg_reach_min - rc;
        return PK_REASON_WORKSPACE;
    }
    pk_kin_knee(rb, leg, q, kn);                           /* knee above the support */
    pk_mat_vec(R_d, kn, kw);
    if (b_d[2] + kw[2] < rb->knee_clearance) {
        *excess = rb->knee_clearance - (b_d[2] + kw[2]);
        return PK_REASON_WORKSPACE;
    }
    if (p->cmd.target.dz > PK_FLAT_DZ) {   /* step up: thigh housing above a platform */
        float hb[3], hw[3], low;
        pk_kin_thigh_joint(rb, leg, q[0], hb);
        pk_mat_vec(R_d, hb, hw);
        low = b_d[2] + hw[2] - rb->housing_radius - p->cmd.target.dz;   /* above the top */
        if (hull_out(c, p, b_d[0] + hw[0], b_d[1] + hw[1])
                > rb->foot_radius + rb->step_margin - rb->housing_radius
            && low < rb->step_clear) {
            *excess = rb->step_clear - low;
            return PK_REASON_STEP_CLEARANCE;
        }
    }
    return PK_REASON_NONE;
}

/* Joint limits less check_q_margin; at lift-off (lo) also each joint's stopping point under the
 * flight gains, q + dq |dq| / (2 stop_acc). */
static pk_reason_t joint_limits(const pk_robot_t *rb, pk_kin_status_t ks, const float q[PK_NUM_JOINTS],
                                const float dq[PK_NUM_JOINTS], int lo, float *excess)
{
    float worst = 0.0f;
    int k;
    pk_reason_t why = PK_REASON_NONE;
    for (k = 0; k < PK_NUM_JOINTS; ++k) {
        float e = margin_excess(rb, k % 3, q[k]);
        if (ks == PK_KIN_JOINT_LIMIT || e > 0.0f) {
            why = PK_REASON_JOINT_LIMIT;
            if (e > worst) worst = e;
        }
    }
    if (lo) {
        for (k = 0; k < PK_NUM_JOINTS; ++k) {
            float e = margin_excess(rb, k % 3, q[k] + dq[k] * fabsf(dq[k]) / (2.0f * rb->stop_acc[k % 3]));
            if (e > 0.0f) {
                why = PK_REASON_JOINT_LIMIT;
                if (e > worst) worst = e;
            }
        }
    }
    if (why != PK_REASON_NONE) *excess = worst > 0.0f ? worst : EXCESS_UNKNOWN;
    return why;
}

/* Joint speeds up to frac of dq_max; excess: fraction of the limit. */
static pk_reason_t joint_speed(const pk_robot_t *rb, const float dq[PK_NUM_JOINTS], float frac, float *excess)
{
    float worst = 0.0f;
    int k;
    pk_reason_t why = PK_REASON_NONE;
    for (k = 0; k < PK_NUM_JOINTS; ++k) {
        float e = fabsf(dq[k]) / (frac * rb->dq_max[k % 3]) - 1.0f;
        if (e > 0.0f) {
            why = PK_REASON_VELOCITY_LIMIT;
            if (e > worst) worst = e;
        }
    }
    if (why != PK_REASON_NONE) *excess = worst;
    return why;
}

/* Torques for m (c_ddot + g) split over the four stance feet (eq. 2.13, CoM at com) and mapped
 * by eq. 2.14 with the plan's J, inside the torque-speed envelope at the planned speed. */
static pk_reason_t torque_envelope(const pk_plan_t *p, const pk_robot_t *rb, const float com[3],
                                   const float acc[3], const float dq[PK_NUM_JOINTS], const float (*R_d)[3],
                                   const float J[PK_NUM_LEGS][3][3], float *excess)
{
    float r[PK_NUM_LEGS][3], f[PK_NUM_LEGS][3], w[6], tau[PK_NUM_JOINTS], worst = 0.0f;
    int contact[PK_NUM_LEGS] = { 1, 1, 1, 1 };
    int k, leg;
    pk_reason_t why = PK_REASON_NONE;
    for (leg = 0; leg < PK_NUM_LEGS; ++leg)
        for (k = 0; k < 3; ++k) r[leg][k] = p->foot_stance[leg][k] - com[k];
    pk_wbc_gravity_wrench(rb, w);
    for (k = 0; k < 3; ++k) w[k] += rb->mass * acc[k];
    if (pk_wbc_force_split(PK_C3(r), contact, w, f) != 0) {
        *excess = EXCESS_UNKNOWN;
        return PK_REASON_WORKSPACE;
    }
    for (leg = 0; leg < PK_NUM_LEGS; ++leg) pk_wbc_leg_tau(J[leg], R_d, f[leg], &tau[3 * leg]);
    for (k = 0; k < PK_NUM_JOINTS; ++k) {
        /* torque-speed envelope (pks_motor's law) at the planned speed; tolerance (margin - 1) x tau_max: the PD may
         * saturate briefly, as on the real robot, but not by more than that */
        int jt = k % 3;
        float tm = rb->tau_max[jt], x = dq[k] / rb->dq_max[jt];
        float hi = pk_clampf(tm * (1.0f - x), 0.0f, tm), lo = pk_clampf(tm * (-1.0f - x), -tm, 0.0f);
        float e = (tau[k] > hi ? tau[k] - hi : (tau[k] < lo ? lo - tau[k] : 0.0f)) / tm;
        if (e > rb->torque_margin - 1.0f) {
            why = PK_REASON_TORQUE_LIMIT;
            if (e - (rb->torque_margin - 1.0f) > worst) worst = e - (rb->torque_margin - 1.0f);
        }
    }
    *excess = worst;
    return why;
}

/* One thrust sample: workspace (IK reach, base height, knee clearance), joint limits less
 * check_q_margin (at the lift-off sample also the joints' stopping points under the flight
 * gains, stop_acc), joint speed from eq. 2.9 up to check_dq_frac of the limit (shorten_dq_frac
 * for a shortened plan), and the torque-speed envelope.  The two margins leave room for what
 * the plan does not see: tracking error and the trunk driving the legs through still-loaded
 * feet around lift-off (docs/check.md). */
pk_reason_t pk_check_thrust_sample(const pk_check_t *c, const pk_plan_t *p, const pk_robot_t *rb, float t,
                                   float *excess)
{
    float q[PK_NUM_JOINTS], dq[PK_NUM_JOINTS], R_d[3][3], acc[3], com[3], dc[3], phi[3], dphi[3];
    float b_d[3], com_s[3], J[PK_NUM_LEGS][3][3];
    float frac = p->shorten_k > 0 ? rb->shorten_dq_frac : rb->check_dq_frac;
    int k, leg;
    pk_kin_status_t ks;
    pk_reason_t why;

    ks = pk_plan_joint_ref(p, rb, t, q, dq, R_d, acc, J);
    pk_thrust_eval(&p->thrust, t, com, dc, phi, dphi);
    pk_mat_vec(PK_C3(R_d), rb->com_offset, com_s);
    for (k = 0; k < 3; ++k) b_d[k] = com[k] - com_s[k];
    if (ks == PK_KIN_UNREACHABLE) {
        *excess = EXCESS_UNKNOWN;
        return PK_REASON_WORKSPACE;
    }
    if (b_d[2] < rb->ws_z_min) {
        *excess = rb->ws_z_min - b_d[2];
        return PK_REASON_WORKSPACE;
    }
    for (leg = 0; leg < PK_NUM_LEGS; ++leg) {
        why = leg_clear(c, p, rb, leg, &q[3 * leg], PK_C3(R_d), b_d, excess);
        if (why != PK_REASON_NONE) return why;
    }
    why = joint_limits(rb, ks, q, dq, t >= p->thrust.T, excess);
    if (why != PK_REASON_NONE) return why;
    why = joint_speed(rb, dq, frac, excess);
    if (why != PK_REASON_NONE) return why;
    return torque_envelope(p, rb, com, acc, dq, PK_C3(R_d), (const float(*)[3][3])J, excess);
}

pk_reason_t pk_check_platform_sample(const pk_check_t *c, const pk_plan_t *p, const pk_robot_t *rb, int i,
                                     float *excess)
{
    float tau = (float)i * PK_CHECK_DT, q[PK_NUM_JOINTS], R[3][3];
    float pos[3], qa[PK_NUM_JOINTS], grow = rb->foot_radius + rb->step_margin;
    float t_apex = (p->thrust.v_lo[2] + PK_APEX_VZ_MARGIN) / PK_G, worst = 0.0f;
    int k, leg;
    if (tau > p->ball.t_flight) tau = p->ball.t_flight;
    if (t_apex < PK_DT) t_apex = PK_DT; /* apex is detected after lift-off */
    /* leg references as pk_jump_tick flies them: q_lo -> q_retract, then at apex -> q_stand */
    for (k = 0; k < PK_NUM_JOINTS; ++k) {
        float h = pk_hermite_blend(tau < t_apex ? tau : t_apex, PK_BLEND_T);
        qa[k] = c->q_lo[k] + h * (rb->q_retract[k] - c->q_lo[k]);
        q[k] = tau < t_apex ? qa[k]
                            : qa[k] + pk_hermite_blend(tau - t_apex, PK_BLEND_T) * (rb->q_stand[k] - qa[k]);
    }
    /* CoM parabola (eq. 2.21) and attitude: lift-off roll / pitch, yaw with its rate */
    for (k = 0; k < 3; ++k) pos[k] = p->thrust.c_lo[k] + p->thrust.v_lo[k] * tau;
    pos[2] -= 0.5f * PK_G * tau * tau;
    pk_rot_from_euler(c->att_lo[0], c->att_lo[1], c->att_lo[2] + c->dyaw_lo * tau, R);
    for (leg = 0; leg < PK_NUM_LEGS; ++leg) {
        float pf[3], d[3], f[3], bottom;
        pk_kin_fk(rb, leg, &q[3 * leg], pf);
        for (k = 0; k < 3; ++k) d[k] = pf[k] - rb->com_offset[k];
        pk_mat_vec(PK_C3(R), d, f);
        for (k = 0; k < 3; ++k) f[k] += pos[k];
        /* over the start platform: inside the start hull grown by `grow` */
        bottom = f[2] - rb->foot_radius; /* sphere bottom above the start support */
        if (hull_out(c, p, f[0], f[1]) <= grow && rb->step_clear - bottom > worst)
            worst = rb->step_clear - bottom;
    }
    *excess = worst;
    return worst > 0.0f ? PK_REASON_STEP_CLEARANCE : PK_REASON_NONE;
}

/* Up to `budget` thrust samples; the first call of a step jump also builds the hull. */
static pk_reason_t run_thrust(pk_check_t *c, const pk_plan_t *p, const pk_robot_t *rb, int budget)
{
    if (c->thrust_i == 0 && fabsf(p->cmd.target.dz) > PK_FLAT_DZ) hull_edges(c, p);
    while (budget-- > 0 && c->thrust_i <= c->thrust_n) {
        float t = (float)c->thrust_i * PK_CHECK_DT;
        float e = 0.0f;
        pk_reason_t why;
        if (t > p->thrust.T) t = p->thrust.T;
        why = pk_check_thrust_sample(c, p, rb, t, &e);
        c->thrust_i++;
        if (why != PK_REASON_NONE) {
            c->excess = e;
            return why;
        }
    }
    return PK_REASON_NONE;
}

/* Up to `budget` platform-clearance samples.  The first call also computes the lift-off leg
 * reference and attitude (an IK of all legs: not on the command tick, whose budget the policy
 * call fills). */
static pk_reason_t run_platform(pk_check_t *c, const pk_plan_t *p, const pk_robot_t *rb, int budget)
{
    if (c->platform_i == 0 && c->platform_n >= 0) {
        float dq[PK_NUM_JOINTS], R_d[3][3], J[PK_NUM_LEGS][3][3], com[3], dc[3], dphi[3];
        pk_plan_joint_ref(p, rb, p->thrust.T, c->q_lo, dq, R_d, 0, J);
        pk_thrust_eval(&p->thrust, p->thrust.T, com, dc, c->att_lo, dphi);
        c->dyaw_lo = dphi[2];
    }
    while (budget-- > 0 && c->platform_i <= c->platform_n) {
        float e = 0.0f;
        pk_reason_t why = pk_check_platform_sample(c, p, rb, c->platform_i, &e);
        c->platform_i++;
        if (why != PK_REASON_NONE) {
            c->excess = e;
            return why;
        }
    }
    return PK_REASON_NONE;
}

pk_reason_t pk_check_run(pk_check_t *c, const pk_plan_t *p, const pk_robot_t *rb, int thrust_budget,
                         int platform_budget)
{
    c->reason = c->thrust_i <= c->thrust_n ? run_thrust(c, p, rb, thrust_budget)
                                           : run_platform(c, p, rb, platform_budget);
    return c->reason;
}
