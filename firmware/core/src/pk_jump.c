/* pk_jump.c - the jump phase machine (thesis 2.2.1, 3.2-3.4).
 *
 *   STAND --command ok--> CHECK --check passed--> THRUST --t >= T--> FLIGHT_RETRACT
 *     ^   <--refused---                                                  | apex
 *     |                                                                  v
 *     +------------------------ settled ---------- LANDING <--touchdown-- FLIGHT_EXTEND
 *   any phase --watchdog/fall/sensor--> DAMPING (terminal until re-init)
 *   implausible reading (pk_sensor.h): last command held, then DAMPING
 *
 * Here: command validation, one function per phase and enter_phase, through which every phase
 * change goes.  The plan (pk_plan.c: policy, stance frame, thrust trajectory, joint reference,
 * shortening), its predictive check (pk_check.c) and the stance feed-forward (pk_wbc.c) live in
 * their own modules.  Frames: see pk_plan.c. */
#include "pronk/pk_jump.h"
#include "pronk/pk_kin.h"
#include "pronk/pk_wbc.h"
#include "pronk/pk_pd.h"
#include "pronk/pk_linalg.h"

#include <math.h>
#include <string.h>

#define LAND_MIN_T       0.3f  /* minimum landing phase duration [s] */
#define LAND_MAX_T       1.0f  /* "stands again" at the latest this long after touchdown [s] */
#define LAND_GAIN_T      0.25f /* landing -> stand gain ramp starts at this time [s] */
#define SETTLE_DQ        0.5f  /* max |dq| for "settled" [rad/s] */
#define TD_TIMEOUT       0.8f  /* touchdown fallback after apex [s] */
#define BOOT_BLEND_T     0.5f  /* blend from the measured pose to stand at boot [s] */
#define BOOT_BLEND_TICKS 500   /* the same in ticks (integer: no float boundary) [ticks] */
#define LIFTOFF_DEBOUNCE 3     /* all feet unloaded this long is lift-off [ticks] */
#define LIFTOFF_FROM     0.8f  /* lift-off is counted from this fraction of the thrust on [-] */

/* enter_phase: how the q_des blend goes on */
typedef enum {
    BLEND_KEEP,      /* only the phase changes (stand <-> check: the stand blend goes on) */
    BLEND_RESTART    /* the phase starts now: tick_phase, `changed`, blend from the last q_des */
} blend_mode_t;

/* Every phase change goes through here. */
static void enter_phase(pk_jump_t *j, pk_phase_t p, int64_t tick, blend_mode_t blend)
{
    j->phase = p;
    j->status.phase = p;
    if (blend == BLEND_KEEP) return;
    j->tick_phase = tick;
    j->status.changed = 1;
    memcpy(j->q_blend_from, j->q_des, sizeof j->q_des);
    j->tick_blend = tick;
}

void pk_jump_init(pk_jump_t *j, const pk_robot_t *rb, const pk_mlp_t *net)
{
    memset(j, 0, sizeof *j);
    j->rb = rb;
    j->net = net;
    enter_phase(j, PK_PHASE_STAND, 0, BLEND_KEEP);
    j->tick = -1;
    j->status.id = -1;
    j->status.rejected_id = -1;
    j->status.tick_liftoff = j->status.tick_apex = -1;
    j->status.tick_touchdown = j->status.tick_stand = -1;
    j->status.scale = 1.0f;
    j->status.tick_end = -1;
    memcpy(j->q_des, rb->q_stand, sizeof j->q_des);
}

void pk_jump_damp(pk_jump_t *j, pk_reason_t why)
{
    if (j->phase == PK_PHASE_DAMPING) return;
    if (j->phase != PK_PHASE_STAND) {
        j->status.result = PK_RESULT_ABORTED;
        j->status.tick_end = j->tick;
    }
    j->status.reason = why;
    enter_phase(j, PK_PHASE_DAMPING, j->tick, BLEND_RESTART);
}

/* ---------- command: validation, plan, check ---------- */

static int all_finite(const float *v, int n)
{
    int i;
    for (i = 0; i < n; ++i)
        if (!isfinite(v[i])) return 0;
    return 1;
}

/* Why a command offered at `tick` cannot be taken whatever it says (PK_REASON_NONE: it can). */
static pk_reason_t readiness(const pk_jump_t *j, int64_t tick)
{
    if (j->phase == PK_PHASE_DAMPING || !j->have_q_des) return PK_REASON_NOT_READY;
    if (j->phase != PK_PHASE_STAND) return PK_REASON_BUSY;
    if (tick - j->tick_blend < BOOT_BLEND_TICKS) return PK_REASON_NOT_READY;  /* blending to stand */
    if (j->bad_ticks > 0) return PK_REASON_SENSOR;
    return PK_REASON_NONE;
}

/* Why a command cannot be taken now (PK_REASON_NONE: it can). */
static pk_reason_t validate(const pk_jump_t *j, const pk_jump_cmd_t *cmd, const pk_low_state_t *st)
{
    const pk_robot_t *rb = j->rb;
    float tg[PK_TARGET_DIM];
    pk_reason_t why = readiness(j, st->tick);
    int i;
    tg[0] = cmd->target.dx;
    tg[1] = cmd->target.dy;
    tg[2] = cmd->target.dz;
    tg[3] = cmd->target.droll;
    tg[4] = cmd->target.dpitch;
    tg[5] = cmd->target.dyaw;
    if (why != PK_REASON_NONE) return why;
    if (pk_sensor_check(rb, st) != PK_SENSOR_OK) return PK_REASON_SENSOR;
    if (!all_finite(tg, PK_TARGET_DIM) || !all_finite(&cmd->max_shorten, 1)
        || (cmd->use_action && !all_finite(cmd->action, PK_ACTION_DIM)))
        return PK_REASON_NOT_FINITE;
    for (i = 0; i < PK_TARGET_DIM; ++i)
        if (tg[i] < rb->target_min[i] || tg[i] > rb->target_max[i]) return PK_REASON_OUT_OF_ENVELOPE;
    if (cmd->max_shorten < 0.0f || cmd->max_shorten > PK_SHORTEN_MAX) return PK_REASON_OUT_OF_ENVELOPE;
    if (cmd->use_action)
        for (i = 0; i < PK_ACTION_DIM; ++i)
            if (cmd->action[i] < rb->action_min[i] || cmd->action[i] > rb->action_max[i])
                return PK_REASON_OUT_OF_ENVELOPE;
    return PK_REASON_NONE;
}

/* Refuse a command before planning (validation). */
static pk_result_t reject(pk_jump_t *j, const pk_jump_cmd_t *cmd, pk_reason_t why, int64_t st_tick)
{
    j->status.rejected_id = cmd->id;
    j->status.rejected_reason = why;
    j->status.changed = 1;
    /* BUSY / NOT_READY / SENSOR: the running (or aborted) jump's id, result and reason stay */
    if (why == PK_REASON_BUSY || why == PK_REASON_NOT_READY || why == PK_REASON_SENSOR)
        return PK_RESULT_REJECTED;
    j->status.id = cmd->id;
    j->status.tick_end = st_tick;
    j->status.excess = 0.0f;
    j->status.scale = 1.0f;
    j->status.result = PK_RESULT_REJECTED;
    j->status.reason = why;
    return PK_RESULT_REJECTED;
}

/* The status of the plan just made (refused for `why` or not): what the plan reached. */
static void plan_report(pk_jump_t *j, pk_reason_t why)
{
    const pk_plan_t *p = &j->plan;
    int k;
    j->status.scale = p->scale;
    j->status.excess = p->excess;
    if (why == PK_REASON_POLICY) return;
    memcpy(j->status.action, p->action, sizeof j->status.action);
    if (why == PK_REASON_NOT_FINITE) return;
    for (k = 0; k < 3; ++k) {
        j->status.liftoff_pos[k] = p->thrust.c_lo[k];
        j->status.liftoff_vel[k] = p->thrust.v_lo[k];
        j->status.landing_pos[k] = p->ball.landing[k];
    }
    j->status.t_liftoff = p->thrust.T;
    j->status.apex_height = p->ball.apex_z;
}

/* Standing in CHECK with the command PENDING; `changed` only if that is new (a shorter
 * re-plan changes neither). */
static void check_pending(pk_jump_t *j, int64_t tick)
{
    if (j->phase != PK_PHASE_CHECK || j->status.result != PK_RESULT_PENDING) j->status.changed = 1;
    j->status.result = PK_RESULT_PENDING;
    j->status.reason = PK_REASON_NONE;
    enter_phase(j, PK_PHASE_CHECK, tick, BLEND_KEEP);
}

/* A plan was made at `tick`: the predictive check of its whole thrust runs over the next
 * ticks while the robot keeps standing. */
static pk_result_t plan_taken(pk_jump_t *j, int64_t tick)
{
    check_pending(j, tick);
    j->status.tick_liftoff = j->status.tick_apex = -1;
    j->status.tick_touchdown = j->status.tick_stand = -1;
    j->replan = 0;
    pk_check_begin(&j->check, &j->plan);
    j->check.fixed_timing = j->unchecked;   /* the research knob flies the action as given */
    j->tick_command = tick;
    return PK_RESULT_PENDING;
}

/* The plan was refused for `why` (excess in status.excess): plan one PK_SHORTEN_STEP shorter
 * on the next tick when the command allows it (pk_plan_shorten), else refuse the command with
 * the full-length plan's reason, excess and action. */
static pk_result_t plan_refused(pk_jump_t *j, pk_reason_t why, int64_t tick)
{
    const pk_plan_t *p = &j->plan;
    if (pk_plan_shorten(&j->plan, why, j->status.excess, j->status.action)) {
        j->replan = 1;
        j->tick_command = tick;
        check_pending(j, tick);
        return PK_RESULT_PENDING;
    }
    j->status.changed = 1;
    j->replan = 0;
    enter_phase(j, PK_PHASE_STAND, tick, BLEND_KEEP);
    j->status.result = PK_RESULT_REJECTED;
    j->status.reason = p->reason_full;
    j->status.excess = p->excess_full;
    j->status.scale = 1.0f;
    memcpy(j->status.action, p->action_full, sizeof p->action_full);
    j->status.rejected_id = p->cmd.id;
    j->status.rejected_reason = p->reason_full;
    j->status.tick_end = tick;
    return PK_RESULT_REJECTED;
}

/* Plan j->plan.cmd at its current length from st, at `tick` (j->unchecked: the plan's
 * ballistic refusal is waived). */
static pk_result_t make_plan(pk_jump_t *j, const pk_low_state_t *st, int64_t tick)
{
    pk_reason_t why;
    j->plan.retime = !j->unchecked;   /* the research knob flies the action as given */
    why = pk_plan_make(&j->plan, j->rb, j->net, st);
    if (j->unchecked && why == PK_REASON_BALLISTIC) {
        why = PK_REASON_NONE;   /* research knob: fly it anyway */
        j->plan.excess = 0.0f;
    }
    plan_report(j, why);
    if (why != PK_REASON_NONE) return plan_refused(j, why, tick);
    return plan_taken(j, tick);
}

pk_result_t pk_jump_command(pk_jump_t *j, const pk_jump_cmd_t *cmd, const pk_low_state_t *st)
{
    pk_reason_t why = validate(j, cmd, st);
    if (why != PK_REASON_NONE) return reject(j, cmd, why, st->tick);
    pk_plan_begin(&j->plan, cmd);
    j->status.id = cmd->id;
    j->status.tick_end = -1;
    return make_plan(j, st, st->tick);
}

/* ---------- the phases (one tick each) ---------- */

/* Hermite blend of q_des from q_blend_from to target over T. */
static void blend_to(const pk_jump_t *j, int64_t tick, const float target[PK_NUM_JOINTS], float T,
                     float q[PK_NUM_JOINTS])
{
    float s = pk_hermite_blend((float)(tick - j->tick_blend) * PK_DT, T);
    int k;
    for (k = 0; k < PK_NUM_JOINTS; ++k) q[k] = j->q_blend_from[k] + s * (target[k] - j->q_blend_from[k]);
}

/* Start the thrust on the tick after `tick`; the status reports the flown lift-off the check
 * predicted. */
static void start_thrust(pk_jump_t *j, int64_t tick)
{
    const pk_robot_t *rb = j->rb;
    float T;
    int k;
    pk_thrust_stretch(&j->plan.thrust, j->check.stretch);   /* flown slower where the plan is too fast */
    T = j->plan.thrust.T;
    j->status.t_liftoff = T;
    for (k = 0; k < 3; ++k) {
        j->status.liftoff_vel[k] = j->check.v_fly[k];
        j->status.landing_pos[k] = j->check.ball_fly.landing[k];
    }
    j->status.apex_height = j->check.ball_fly.apex_z;
    j->status.result = PK_RESULT_ACCEPTED;
    j->tick_thrust = tick + 1;
    j->tick_lo_plan = j->tick_thrust + (int64_t)(int32_t)ceilf(T / PK_DT);
    pk_liftoff_init(&j->liftoff, rb->liftoff_force, LIFTOFF_DEBOUNCE,
                    j->tick_thrust + (int64_t)(int32_t)(LIFTOFF_FROM * T / PK_DT));
    memset(j->unloaded, 0, sizeof j->unloaded);
    enter_phase(j, PK_PHASE_THRUST, j->tick_thrust, BLEND_RESTART);
}

/* |roll| or |pitch| beyond PK_FALL_ANGLE: keep this tick's command as the last q_des and damp
 * (PK_REASON_FALL) from the next tick on.  Returns 1 when it fired. */
static int fall_abort(pk_jump_t *j, const float rpy[3], const pk_low_cmd_t *cmd)
{
    if (!(fabsf(rpy[0]) > PK_FALL_ANGLE || fabsf(rpy[1]) > PK_FALL_ANGLE)) return 0;
    memcpy(j->q_des, cmd->q_des, sizeof j->q_des);
    pk_jump_damp(j, PK_REASON_FALL);
    return 1;
}

/* STAND and CHECK: hold the stand pose (a fall damps); in CHECK (not on the plan's own tick) make the next
 * shorter plan, or run the check's samples of this tick and start the thrust when all passed. */
static void phase_stand(pk_jump_t *j, const pk_low_state_t *st, const float (*R_sb)[3], const float rpy[3],
                        pk_low_cmd_t *cmd, float kp[PK_NUM_JOINTS], float kd[PK_NUM_JOINTS])
{
    const pk_robot_t *rb = j->rb;
    int64_t tick = st->tick;
    pk_reason_t why;
    blend_to(j, tick, rb->q_stand, BOOT_BLEND_T, cmd->q_des);
    pk_pd_gains(rb, PK_GAINS_STAND, kp, kd);
    pk_wbc_gravity_comp(rb, st, R_sb, cmd->tau_ff);
    if (fall_abort(j, rpy, cmd)) return;   /* knocked over while standing (a pending plan: aborted) */
    if (j->phase != PK_PHASE_CHECK || tick <= j->tick_command) return;
    if (j->replan) {                          /* a shorter plan: its own tick */
        (void)make_plan(j, st, tick);
        return;
    }
    why = pk_check_run(&j->check, &j->plan, rb, PK_CHECK_PER_TICK, PK_PLATFORM_PER_TICK);
    if (why != PK_REASON_NONE && j->unchecked) {   /* research knob: go on sampling */
        pk_check_waive(&j->check);
        why = PK_REASON_NONE;
    }
    if (why != PK_REASON_NONE) {              /* refused: keep standing (or plan shorter) */
        j->status.excess = j->check.excess;
        plan_refused(j, why, tick);
    } else if (pk_check_done(&j->check)) {
        memcpy(j->q_des, cmd->q_des, sizeof j->q_des);
        start_thrust(j, tick);
    }
}

/* Late in the thrust (from LIFTOFF_FROM x T), a leg whose foot has been unloaded for
 * LIFTOFF_DEBOUNCE ticks has lifted off early: it is held where it was then, under the lift-off
 * gains, instead of being driven along the plan at up to its no-load speed. */
static void hold_unloaded(pk_jump_t *j, const pk_low_state_t *st, float t, pk_low_cmd_t *cmd,
                          float kp[PK_NUM_JOINTS], float kd[PK_NUM_JOINTS])
{
    const pk_robot_t *rb = j->rb;
    float kpl[PK_NUM_JOINTS], kdl[PK_NUM_JOINTS];
    int leg, k, late = t >= LIFTOFF_FROM * j->plan.thrust.T;
    if (!pk_check_saturated(&j->check)) return;   /* flown as planned */
    pk_pd_gains(rb, PK_GAINS_LIFTOFF, kpl, kdl);
    for (leg = 0; leg < PK_NUM_LEGS; ++leg) {
        j->unloaded[leg] = late && st->foot_force[leg] < rb->liftoff_force ? j->unloaded[leg] + 1 : 0;
        if (j->unloaded[leg] == LIFTOFF_DEBOUNCE)
            memcpy(&j->q_hold[3 * leg], &st->q[3 * leg], 3 * sizeof(float));
        if (j->unloaded[leg] < LIFTOFF_DEBOUNCE) continue;
        for (k = 3 * leg; k < 3 * leg + 3; ++k) {
            cmd->q_des[k] = j->q_hold[k];
            cmd->dq_des[k] = 0.0f;
            kp[k] = kpl[k];
            kd[k] = kdl[k];
        }
    }
}

/* THRUST: track the plan's joint reference (legs that lifted off early held); flight from the
 * tick after the planned lift-off; a fall aborts. */
static void phase_thrust(pk_jump_t *j, const pk_low_state_t *st, const float (*R_sb)[3], const float rpy[3],
                         pk_low_cmd_t *cmd, float kp[PK_NUM_JOINTS], float kd[PK_NUM_JOINTS])
{
    const pk_robot_t *rb = j->rb;
    int64_t tick = st->tick;
    float t = (float)(tick - j->tick_thrust) * PK_DT, R_d[3][3], J[PK_NUM_LEGS][3][3];
    pk_plan_joint_ref(&j->plan, rb, t, cmd->q_des, cmd->dq_des, R_d, 0, J);
    pk_pd_gains(rb, PK_GAINS_THRUST, kp, kd);
    pk_wbc_gravity_comp(rb, st, R_sb, cmd->tau_ff);
    hold_unloaded(j, st, t, cmd, kp, kd);
    if (fall_abort(j, rpy, cmd)) return;
    if (pk_liftoff_update(&j->liftoff, tick, st->foot_force) && j->status.tick_liftoff < 0)
        j->status.tick_liftoff = j->liftoff.tick_fired;
    if (tick >= j->tick_lo_plan) { /* last thrust tick (t >= T): flight starts next tick, its */
        int sat = pk_check_saturated(&j->check);   /* legs lag the plan: blend from where they are */
        memcpy(j->q_des, sat ? st->q : cmd->q_des, sizeof j->q_des);
        enter_phase(j, PK_PHASE_FLIGHT_RETRACT, tick + 1, BLEND_RESTART);
        j->blend_t = sat ? pk_flight_blend_t(rb, j->q_des, rb->q_retract) : PK_BLEND_T;
        j->vz_est = j->check.v_fly[2];
        pk_apex_init(&j->apex, j->tick_lo_plan + (int64_t)(int32_t)(j->check.ball_fly.t_apex / PK_DT),
                     PK_APEX_VZ_MARGIN);
    }
}

/* FLIGHT_RETRACT until the apex, then FLIGHT_EXTEND until touchdown (or TD_TIMEOUT); a fall
 * (roll / pitch only: a twist turns in yaw) aborts. */
static void phase_flight(pk_jump_t *j, const pk_low_state_t *st, const float rpy[3], pk_low_cmd_t *cmd,
                         float kp[PK_NUM_JOINTS], float kd[PK_NUM_JOINTS])
{
    const pk_robot_t *rb = j->rb;
    int64_t tick = st->tick;
    float a_w[3], R_wb[3][3];
    pk_rot_from_quat(st->quat, R_wb);
    pk_mat_vec(PK_C3(R_wb), st->accel, a_w);
    j->vz_est += (a_w[2] - PK_G) * PK_DT;   /* specific force -> vertical acceleration */
    if (j->status.tick_liftoff < 0 && pk_liftoff_update(&j->liftoff, tick, st->foot_force))
        j->status.tick_liftoff = j->liftoff.tick_fired;
    if (j->phase == PK_PHASE_FLIGHT_RETRACT) {
        blend_to(j, tick, rb->q_retract, j->blend_t, cmd->q_des);
        if (pk_apex_update(&j->apex, tick, j->vz_est)) {
            j->status.tick_apex = tick;
            memcpy(j->q_des, cmd->q_des, sizeof j->q_des);
            enter_phase(j, PK_PHASE_FLIGHT_EXTEND, tick, BLEND_RESTART);
            j->blend_t =
                pk_check_saturated(&j->check) ? pk_flight_blend_t(rb, j->q_des, rb->q_stand) : PK_BLEND_T;
            pk_touchdown_init(&j->touchdown, rb->touchdown_force, rb->touchdown_debounce);
            j->touchdown.min_feet = rb->touchdown_min_feet;
        }
    } else {
        blend_to(j, tick, rb->q_stand, j->blend_t, cmd->q_des);
        if (pk_touchdown_update(&j->touchdown, tick, st->foot_force)
            || (float)(tick - j->tick_phase) * PK_DT > TD_TIMEOUT) {
            j->status.tick_touchdown = j->touchdown.fired ? j->touchdown.tick_fired : tick;
            memcpy(j->q_des, cmd->q_des, sizeof j->q_des);
            enter_phase(j, PK_PHASE_LANDING, tick, BLEND_RESTART);
        }
    }
    pk_pd_gains(rb,
                pk_check_saturated(&j->check) && j->phase == PK_PHASE_FLIGHT_RETRACT
                        && (float)(tick - j->tick_phase) * PK_DT < PK_LIFTOFF_BRAKE_T
                    ? PK_GAINS_LIFTOFF
                    : PK_GAINS_FLIGHT,
                kp, kd);
    (void)fall_abort(j, rpy, cmd);
}

/* LANDING: blend to stand with the gains ramping from landing to stand and the balance
 * feed-forward; a fall aborts to damping, settled (or LAND_MAX_T) stands again. */
static void phase_landing(pk_jump_t *j, const pk_low_state_t *st, const float (*R_sb)[3], const float rpy[3],
                          pk_low_cmd_t *cmd, float kp[PK_NUM_JOINTS], float kd[PK_NUM_JOINTS])
{
    const pk_robot_t *rb = j->rb;
    int64_t tick = st->tick;
    float t = (float)(tick - j->tick_phase) * PK_DT, s, kp2[PK_NUM_JOINTS], kd2[PK_NUM_JOINTS];
    float dqmax = 0.0f;
    int k;
    blend_to(j, tick, rb->q_stand, PK_BLEND_T, cmd->q_des);
    pk_pd_gains(rb, PK_GAINS_LANDING, kp, kd);
    pk_pd_gains(rb, PK_GAINS_STAND, kp2, kd2);
    s = pk_hermite_blend(t - LAND_GAIN_T, LAND_MIN_T);   /* ramp to stand gains */
    for (k = 0; k < PK_NUM_JOINTS; ++k) {
        kp[k] += s * (kp2[k] - kp[k]);
        kd[k] += s * (kd2[k] - kd[k]);
        if (fabsf(st->dq[k]) > dqmax) dqmax = fabsf(st->dq[k]);
    }
    pk_wbc_stance_ff(rb, st, R_sb, rb->land_kv, rb->land_kw, cmd->tau_ff);   /* balance */
    if (fall_abort(j, rpy, cmd)) return;
    if ((t >= LAND_GAIN_T + LAND_MIN_T && dqmax < SETTLE_DQ) || t >= LAND_MAX_T) {
        j->status.tick_stand = tick;
        j->status.tick_end = tick;
        j->status.result = PK_RESULT_LANDED;
        memcpy(j->q_des, cmd->q_des, sizeof j->q_des);
        enter_phase(j, PK_PHASE_STAND, tick, BLEND_RESTART);
        j->tick_blend = tick - BOOT_BLEND_TICKS; /* already at stand */
    }
}

/* DAMPING: hold where the joints are, damping gains only. */
static void phase_damping(const pk_jump_t *j, const pk_low_state_t *st, pk_low_cmd_t *cmd,
                          float kp[PK_NUM_JOINTS], float kd[PK_NUM_JOINTS])
{
    memcpy(cmd->q_des, st->q, sizeof cmd->q_des);
    pk_pd_gains(j->rb, PK_GAINS_DAMPING, kp, kd);
}

/* An implausible reading: the last command again (for this tick) while bad_ticks <=
 * PK_SENSOR_HOLD_TICKS, then damping: zero position gain, the last q_des (the reading's q may be
 * NaN).  Before any plausible reading there is no last command: damping output at once. */
static void sensor_hold(pk_jump_t *j, const pk_low_state_t *st, pk_low_cmd_t *cmd)
{
    j->bad_ticks++;
    j->status.bad_states++;
    j->tick = st->tick;
    if (j->bad_ticks > PK_SENSOR_HOLD_TICKS) pk_jump_damp(j, PK_REASON_SENSOR);
    if (j->phase != PK_PHASE_DAMPING && j->have_q_des) {
        *cmd = j->last_cmd;
    } else {
        memset(cmd, 0, sizeof *cmd);
        memcpy(cmd->q_des, j->q_des, sizeof cmd->q_des);
        pk_pd_gains(j->rb, PK_GAINS_DAMPING, cmd->kp, cmd->kd);
    }
    cmd->tick = st->tick;
}

void pk_jump_refuse(pk_jump_t *j, int64_t id, pk_reason_t why)
{
    j->status.rejected_id = id;
    j->status.rejected_reason = why;
    j->status.changed = 1;
}

void pk_jump_tick(pk_jump_t *j, const pk_low_state_t *st, pk_low_cmd_t *cmd)
{
    float R_sb[3][3], rpy[3], kp[PK_NUM_JOINTS], kd[PK_NUM_JOINTS];
    int64_t tick = st->tick;

    j->status.changed = 0;
    if (pk_sensor_check(j->rb, st) != PK_SENSOR_OK) {
        sensor_hold(j, st, cmd);
        j->status.ready = 0;
        j->status.tick = tick;
        return;
    }
    j->bad_ticks = 0;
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
    pk_rot_stance(j->plan.yaw0, st->quat, R_sb);

    switch (j->phase) {
    case PK_PHASE_STAND:
    case PK_PHASE_CHECK:          phase_stand(j, st, PK_C3(R_sb), rpy, cmd, kp, kd); break;
    case PK_PHASE_THRUST:         phase_thrust(j, st, PK_C3(R_sb), rpy, cmd, kp, kd); break;
    case PK_PHASE_FLIGHT_RETRACT:
    case PK_PHASE_FLIGHT_EXTEND:  phase_flight(j, st, rpy, cmd, kp, kd); break;
    case PK_PHASE_LANDING:        phase_landing(j, st, PK_C3(R_sb), rpy, cmd, kp, kd); break;
    case PK_PHASE_DAMPING:
    default:                      phase_damping(j, st, cmd, kp, kd); break;
    }
    memcpy(cmd->kp, kp, sizeof kp);
    memcpy(cmd->kd, kd, sizeof kd);
    memcpy(j->q_des, cmd->q_des, sizeof j->q_des);
    j->last_cmd = *cmd;
    j->status.ready = readiness(j, tick + 1) == PK_REASON_NONE;
    j->status.tick = tick;
}
