/* pk_check.c - the predictive check of a plan (see pk_check.h). */
#include "pronk/pk_check.h"
#include "pronk/pk_kin.h"
#include "pronk/pk_wbc.h"
#include "pronk/pk_linalg.h"
#include "pronk/pk_ballistic.h"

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
    c->platform_n = -1;       /* set by pk_check_flown_liftoff */
    c->speed_ratio = 0.0f;
    c->fixed_timing = 0;
    c->stretch = 1.0f;
    c->reason = PK_REASON_NONE;
    c->excess = 0.0f;
}

/* The stretch that brings the plan's fastest joint down to plan_dq_frac x dq_max (1 when it is
 * there already), and the flown speed factor: 1 / stretch, over the ratio still left above what
 * the motors reach. */
static float flown_speed_factor(pk_check_t *c, const pk_robot_t *rb)
{
    float lam = c->speed_ratio * rb->check_dq_frac / rb->plan_dq_frac, left;
    c->stretch = !c->fixed_timing && lam > 1.0f ? lam : 1.0f;
    left = c->speed_ratio / c->stretch;
    return (left > 1.0f ? 1.0f / left : 1.0f) / c->stretch;
}

pk_reason_t pk_check_flown_liftoff(pk_check_t *c, const pk_plan_t *p, const pk_robot_t *rb, float *excess)
{
    float slow = flown_speed_factor(c, rb), v2 = 0.0f;
    int k;
    for (k = 0; k < 3; ++k) {
        c->v_fly[k] = slow * p->thrust.v_lo[k];
        v2 += c->v_fly[k] * c->v_fly[k];
    }
    pk_ballistic_predict(p->thrust.c_lo, c->v_fly, p->z_land, &c->ball_fly);
    if (p->cmd.target.dz < -PK_FLAT_DZ && c->ball_fly.lands)     /* down jump: replay its flight */
        c->platform_n = (int)ceilf(c->ball_fly.t_flight / PK_CHECK_DT);
    *excess = c->stretch / PK_STRETCH_MAX - 1.0f;
    if (*excess > 0.0f) return PK_REASON_VELOCITY_LIMIT;   /* far too fast to fly even slowed */
    *excess = sqrtf(v2) / rb->max_liftoff_speed - 1.0f;
    if (*excess > 0.0f) return PK_REASON_VELOCITY_LIMIT;
    *excess = c->ball_fly.lands ? 0.0f : p->z_land - c->ball_fly.apex_z;
    if (!c->ball_fly.lands || c->v_fly[2] <= 0.0f) return PK_REASON_BALLISTIC;
    *excess = 0.0f;
    return PK_REASON_NONE;
}

int pk_check_saturated(const pk_check_t *c) { return c->speed_ratio > c->stretch; }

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
    float lo = rb->q_min[jt] + rb->check_q_margin[jt], hi = rb->q_max[jt] - rb->check_q_margin[jt];
    return q < lo ? lo - q : (q > hi ? q - hi : 0.0f);
}

/* Workspace of one leg at joint angles q (base at b_d, orientation R_d): reach, knee centre and
 * thigh housing knee_clearance above the support, and for a step up the housing clear of the
 * platform. */
static pk_reason_t leg_clear(const pk_check_t *c, const pk_plan_t *p, const pk_robot_t *rb, int leg,
                             const float q[3], const float (*R_d)[3], const float b_d[3], float *excess)
{
    float pf[3], kn[3], kw[3], hb[3], hw[3], rc, low;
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
    pk_kin_thigh_joint(rb, leg, q[0], hb);
    pk_mat_vec(R_d, hb, hw);
    low = b_d[2] + hw[2] - rb->housing_radius;             /* housing bottom above the support */
    if (p->cmd.target.dz > PK_FLAT_DZ                     /* step up: ... and above a platform */
        && hull_out(c, p, b_d[0] + hw[0], b_d[1] + hw[1])
            > rb->foot_radius + rb->step_margin - rb->housing_radius
        && low - p->cmd.target.dz < rb->step_clear) {
        *excess = rb->step_clear - (low - p->cmd.target.dz);
        return PK_REASON_STEP_CLEARANCE;
    }
    if (low < rb->knee_clearance) {
        *excess = rb->knee_clearance - low;
        return PK_REASON_WORKSPACE;
    }
    return PK_REASON_NONE;
}

/* Joint limits less check_q_margin; at lift-off (lo) also each joint's stopping point under the
 * flight gains, q + dq |dq| / (2 stop_acc) at the planned speed: a plan faster than the motors
 * lifts off late, and the trunk's momentum carries the joint on through the still-loaded foot. */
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

/* How far the trunk box (rb->trunk_half about the base origin) reaches below the base origin at
 * orientation R (body -> stance frame) [m]. */
static float trunk_depth(const pk_robot_t *rb, const float (*R)[3])
{
    return fabsf(R[2][0]) * rb->trunk_half[0] + fabsf(R[2][1]) * rb->trunk_half[1]
        + fabsf(R[2][2]) * rb->trunk_half[2];
}

/* The plan's largest joint-speed ratio to what the saturated motors reach, check_dq_frac x dq_max. */
static float speed_ratio(const pk_robot_t *rb, const float dq[PK_NUM_JOINTS])
{
    float worst = 0.0f;
    int k;
    for (k = 0; k < PK_NUM_JOINTS; ++k) {
        float r = fabsf(dq[k]) / (rb->check_dq_frac * rb->dq_max[k % 3]);
        if (r > worst) worst = r;
    }
    return worst;
}

/* Torques for m (c_ddot + g) split over the four stance feet (eq. 2.13, CoM at com) and mapped
 * by eq. 2.14 with the plan's J, within torque_margin x the motors' stall torque: forces the
 * motors can produce at all (at speed they produce less, and the plan is flown slower). */
static pk_reason_t torque_envelope(const pk_plan_t *p, const pk_robot_t *rb, const float com[3],
                                   const float acc[3], const float (*R_d)[3],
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
        float e = fabsf(tau[k]) / rb->tau_max[k % 3] - 1.0f;   /* past the stall torque, in tau_max */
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
 * gains, stop_acc), and the torques of the plan's forces; books the plan's joint-speed ratio
 * (eq. 2.9) to what the motors reach.  The margin leaves room for what the plan does not see:
 * tracking error and the trunk driving the legs through still-loaded feet around lift-off
 * (docs/check.md). */
pk_reason_t pk_check_thrust_sample(const pk_check_t *c, const pk_plan_t *p, const pk_robot_t *rb, float t,
                                   float *excess, float *ratio)
{
    float q[PK_NUM_JOINTS], dq[PK_NUM_JOINTS], R_d[3][3], acc[3], com[3], dc[3], phi[3], dphi[3];
    float b_d[3], com_s[3], J[PK_NUM_LEGS][3][3], low, r;
    int k, leg;
    pk_kin_status_t ks;
    pk_reason_t why;

    ks = pk_plan_joint_ref(p, rb, t, q, dq, R_d, acc, J);
    r = speed_ratio(rb, dq);
    if (ratio) *ratio = r;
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
    low = b_d[2] - trunk_depth(rb, PK_C3(R_d));    /* the trunk box's lowest corner */
    if (low < rb->knee_clearance) {
        *excess = rb->knee_clearance - low;
        return PK_REASON_WORKSPACE;
    }
    for (leg = 0; leg < PK_NUM_LEGS; ++leg) {
        why = leg_clear(c, p, rb, leg, &q[3 * leg], PK_C3(R_d), b_d, excess);
        if (why != PK_REASON_NONE) return why;
    }
    why = joint_limits(rb, ks, q, dq, t >= p->thrust.T, excess);
    if (why != PK_REASON_NONE) return why;
    return torque_envelope(p, rb, com, acc, PK_C3(R_d), (const float(*)[3][3])J, excess);
}

pk_reason_t pk_check_platform_sample(const pk_check_t *c, const pk_plan_t *p, const pk_robot_t *rb, int i,
                                     float *excess)
{
    float tau = (float)i * PK_CHECK_DT, q[PK_NUM_JOINTS], R[3][3];
    float pos[3], qa[PK_NUM_JOINTS], grow = rb->foot_radius + rb->step_margin, T_ext;
    float t_apex = (c->v_fly[2] + PK_APEX_VZ_MARGIN) / PK_G, worst = 0.0f;
    int k, leg;
    if (tau > c->ball_fly.t_flight) tau = c->ball_fly.t_flight;
    if (t_apex < PK_DT) t_apex = PK_DT; /* apex is detected after lift-off */
    /* leg references as pk_jump_tick flies them: q_lo -> q_retract, then at apex -> q_stand */
    for (k = 0; k < PK_NUM_JOINTS; ++k) {
        float h = pk_hermite_blend(tau < t_apex ? tau : t_apex, c->blend_lo);
        qa[k] = c->q_lo[k] + h * (rb->q_retract[k] - c->q_lo[k]);
    }
    T_ext = pk_check_saturated(c) ? pk_flight_blend_t(rb, qa, rb->q_stand) : PK_BLEND_T;
    for (k = 0; k < PK_NUM_JOINTS; ++k)
        q[k] =
            tau < t_apex ? qa[k] : qa[k] + pk_hermite_blend(tau - t_apex, T_ext) * (rb->q_stand[k] - qa[k]);
    /* CoM parabola (eq. 2.21) and attitude: lift-off roll / pitch, yaw with its rate */
    for (k = 0; k < 3; ++k) pos[k] = p->thrust.c_lo[k] + c->v_fly[k] * tau;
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

/* Up to `budget` thrust samples, then (after the last) the flown lift-off; the first call of a
 * step jump also builds the hull. */
static pk_reason_t run_thrust(pk_check_t *c, const pk_plan_t *p, const pk_robot_t *rb, int budget)
{
    float e = 0.0f;
    pk_reason_t why = PK_REASON_NONE;
    if (c->thrust_i == 0 && fabsf(p->cmd.target.dz) > PK_FLAT_DZ) hull_edges(c, p);
    while (budget-- > 0 && c->thrust_i <= c->thrust_n && why == PK_REASON_NONE) {
        float t = (float)c->thrust_i * PK_CHECK_DT, r = 0.0f;
        if (t > p->thrust.T) t = p->thrust.T;
        why = pk_check_thrust_sample(c, p, rb, t, &e, &r);
        if (r > c->speed_ratio) c->speed_ratio = r;
        if (++c->thrust_i > c->thrust_n) {
            float e_lo = 0.0f;
            pk_reason_t why_lo = pk_check_flown_liftoff(c, p, rb, &e_lo);
            if (why == PK_REASON_NONE) {
                why = why_lo;
                e = e_lo;
            }
        }
    }
    if (why != PK_REASON_NONE) c->excess = e;
    return why;
}

/* Up to `budget` platform-clearance samples.  The first call also computes the lift-off leg
 * reference and attitude (an IK of all legs: not on the command tick, whose budget the policy
 * call fills). */
static pk_reason_t run_platform(pk_check_t *c, const pk_plan_t *p, const pk_robot_t *rb, int budget)
{
    if (c->platform_i == 0 && c->platform_n >= 0) {
        float dq[PK_NUM_JOINTS], R_d[3][3], J[PK_NUM_LEGS][3][3], com[3], dc[3], dphi[3];
        pk_plan_joint_ref(p, rb, p->thrust.T, c->q_lo, dq, R_d, 0, J);
        c->blend_lo = pk_check_saturated(c) ? pk_flight_blend_t(rb, c->q_lo, rb->q_retract) : PK_BLEND_T;
        pk_thrust_eval(&p->thrust, p->thrust.T, com, dc, c->att_lo, dphi);
        c->dyaw_lo = dphi[2] / c->stretch;   /* the plan is stretched when the thrust starts */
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
