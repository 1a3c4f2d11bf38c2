/* test_jump.c - firmware/core/src/pk_jump.c (the jump phase machine) on synthetic
 * pk_low_state_t sequences built here (no simulator): Go1 stand pose, identity attitude,
 * scripted foot forces, IMU specific force and joint speeds.
 *
 * Covers every phase transition at its exact tick (boot blend, STAND -> CHECK -> THRUST ->
 * FLIGHT_RETRACT -> FLIGHT_EXTEND -> LANDING -> STAND, touchdown timeout, LAND_MAX_T, fall,
 * watchdog damping), the gains / feed-forward per phase, q_des continuity across phase
 * changes, every rejection reason with a constructed command (NOT_READY during the boot
 * blend; BUSY keeping the running jump's status, reported in rejected_id / rejected_reason),
 * and the enum names.
 *
 * Boot is tick 0 (first pk_jump_tick); commands are refused NOT_READY while the boot blend to
 * the stand pose runs (BOOT_BLEND_T = 0.5 s, ticks 0 .. T_READY - 1).  Every test that wants
 * a command taken offers it at T_READY + an offset, and every exact tick is computed from
 * that command tick. */
#include "fw_test_util.h"
#include "pronk/pk_jump.h"
#include "pronk/pk_kin.h"
#include "pronk/pk_linalg.h"

#include <string.h>

#define RB (&pk_robot_go1)
#define DQ_TICK_MAX  0.05f      /* |delta q_des| per tick anywhere [rad] (thrust ~ 30 rad/s max) */
#define DQ_EDGE_MAX  0.005f     /* |delta q_des| on a phase-change tick and the one after [rad] */
#define MAX_TRANS    32
#define T_READY      500        /* first tick a command is taken: BOOT_BLEND_T / PK_DT after boot */

/* ---------------------------------------------------------------------------------------
 * Rig: the controller plus a scripted world.  The scene callback fills the state of the
 * tick about to be stepped, from the tick and the controller phase before the step. */
typedef struct rig rig_t;
typedef void (*scene_fn)(rig_t *r, pk_low_state_t *st);

typedef struct { int64_t tick; pk_phase_t from, to; } trans_t;

struct rig {
    pk_jump_t j;
    pk_low_state_t st;
    pk_low_cmd_t cmd, prev;
    int64_t t;                    /* next tick to step */
    int stepped;
    scene_fn scene;
    /* scene parameters */
    int64_t unload_from;          /* thrust: feet unloaded from this tick on (-1: never) */
    int64_t early_unload_from, early_unload_to;   /* thrust: an early squat unload [from, to) */
    int64_t td_from;              /* flight: all feet loaded from this tick on (-1: never) */
    int64_t bounce_from, bounce_to;                /* flight: feet 0, 1 loaded in [from, to) */
    int64_t single_from, single_to;                /* flight: only foot 2 loaded in [from, to) */
    float flight_accel_z;         /* flight: body specific force z [m/s^2] (0: free fall) */
    float land_dq;                /* landing: |dq| on every joint until land_dq_until */
    int64_t land_dq_until;
    float land_roll;              /* landing: roll angle of the trunk [rad] */
    float land_gyro[3];           /* landing: body rate [rad/s] */
    int land_rear_only;           /* landing: only the rear feet (2, 3) loaded */
    pk_phase_t tilt_phase;        /* scene_tilt: this attitude in this phase from tilt_from on */
    int64_t tilt_from;
    float tilt_rpy[3];            /* roll, pitch, yaw [rad] (ZYX) */
    /* record */
    trans_t trans[MAX_TRANS];
    int n_trans;
    float max_dq_tick, max_dq_edge;
    int64_t tick_max_dq_edge;
};

static void set_feet(pk_low_state_t *st, float a, float b, float c, float d)
{
    st->foot_force[0] = a; st->foot_force[1] = b; st->foot_force[2] = c; st->foot_force[3] = d;
}

/* The default world: standing, thrust with loaded feet until unload_from, free fall in
 * flight until td_from, scripted joint speeds / roll in landing. */
static void scene_default(rig_t *r, pk_low_state_t *st)
{
    int64_t t = r->t;
    int k;
    fw_stand_state(RB, t, st);
    switch (r->j.phase) {
    case PK_PHASE_THRUST:
        if ((r->unload_from >= 0 && t >= r->unload_from)
            || (t >= r->early_unload_from && t < r->early_unload_to))
            set_feet(st, 0, 0, 0, 0);
        break;
    case PK_PHASE_FLIGHT_RETRACT:
    case PK_PHASE_FLIGHT_EXTEND:
        set_feet(st, 0, 0, 0, 0);
        st->accel[2] = r->flight_accel_z;
        if (t >= r->bounce_from && t < r->bounce_to) set_feet(st, 40, 40, 0, 0);
        if (t >= r->single_from && t < r->single_to) set_feet(st, 0, 0, 60, 0);
        if (r->td_from >= 0 && t >= r->td_from) set_feet(st, 40, 35, 30, 45);
        break;
    case PK_PHASE_LANDING:
        if (t < r->land_dq_until)
            for (k = 0; k < PK_NUM_JOINTS; ++k) st->dq[k] = (k % 2 ? -1.0f : 1.0f) * r->land_dq;
        if (r->land_roll != 0.0f) {
            st->quat[0] = cosf(0.5f * r->land_roll);
            st->quat[1] = sinf(0.5f * r->land_roll);
        }
        memcpy(st->gyro, r->land_gyro, sizeof st->gyro);
        if (r->land_rear_only) set_feet(st, 0, 0, 60, 60);
        break;
    default:
        break;
    }
}

/* The robot the rig's phase machine runs with (a test may point it at a modified copy). */
static const pk_robot_t *rig_rb = RB;

static void rig_init(rig_t *r)
{
    memset(r, 0, sizeof *r);
    pk_jump_init(&r->j, rig_rb, NULL);
    r->scene = scene_default;
    r->unload_from = -1;
    r->early_unload_from = r->early_unload_to = -1;
    r->td_from = -1;
    r->bounce_from = r->bounce_to = -1;
    r->single_from = r->single_to = -1;
    r->flight_accel_z = 0.0f;
    r->land_dq_until = -1;
}

static float max_abs_diff(const float *a, const float *b, int n)
{
    float m = 0.0f;
    int i;
    for (i = 0; i < n; ++i)
        if (fabsf(a[i] - b[i]) > m) m = fabsf(a[i] - b[i]);
    return m;
}

/* Largest per-tick change of q_des over the joints whose new q_des moved away from the measured
 * position q: a reference set to (or towards) where the joint is - a leg held where it lifted
 * off, the flight blend starting from the measured legs - is no kick. */
static float max_kick(const float *q_new, const float *q_prev, const float *q)
{
    float m = 0.0f;
    int i;
    for (i = 0; i < PK_NUM_JOINTS; ++i) {
        float d = fabsf(q_new[i] - q_prev[i]);
        if (fabsf(q_new[i] - q[i]) > fabsf(q_prev[i] - q[i]) + 1e-6f && d > m) m = d;
    }
    return m;
}

static void assert_all(const float *v, float x, float tol, const char *what, int64_t tick)
{
    int i;
    for (i = 0; i < PK_NUM_JOINTS; ++i)
        if (!(fabsf(v[i] - x) <= tol))
            fail_msg("tick %lld: %s[%d] = %.9g, expected %.9g", (long long)tick, what, i, v[i], x);
}

static void assert_gains(const pk_low_cmd_t *c, pk_gain_t g, int64_t tick)
{
    assert_all(c->kp, g.kp, 1e-4f, "kp", tick);
    assert_all(c->kd, g.kd, 1e-5f, "kd", tick);
}


/* A flight tick flown with the lift-off gains: still in FLIGHT_RETRACT when the gains were set
 * (the phase after the tick, or damping after a fall in it), less than PK_LIFTOFF_BRAKE_T after
 * the retract phase began (the last transition into it). */
static int liftoff_gains(const rig_t *r, pk_phase_t before, int64_t tick)
{
    int i = r->n_trans - 1;
    int in_retract = pk_check_saturated(&r->j.check) && (r->j.phase == PK_PHASE_FLIGHT_RETRACT
                     || (r->j.phase == PK_PHASE_DAMPING && before == PK_PHASE_FLIGHT_RETRACT));
    while (i >= 0 && r->trans[i].to != PK_PHASE_FLIGHT_RETRACT) --i;
    /* the transition is booked on the last thrust tick; the retract phase starts one later */
    return in_retract && i >= 0 && (float)(tick - (r->trans[i].tick + 1)) * PK_DT < PK_LIFTOFF_BRAKE_T;
}

/* Thrust gains on every leg but one that lifted off early (held: the lift-off gains, zero
 * dq_des, its q_des constant). */
static void assert_thrust_gains(const rig_t *r, int64_t tick)
{
    int leg, k;
    for (leg = 0; leg < PK_NUM_LEGS; ++leg) {
        int held = r->j.unloaded[leg] >= 3;
        pk_gain_t g = held ? RB->gain_liftoff : RB->gain_thrust;
        for (k = 3 * leg; k < 3 * leg + 3; ++k) {
            if (fabsf(r->cmd.kp[k] - g.kp) > 1e-4f || fabsf(r->cmd.kd[k] - g.kd) > 1e-5f)
                fail_msg("tick %lld: leg %d %s, joint %d gains %g %g", (long long)tick, leg,
                         held ? "held" : "tracking", k, r->cmd.kp[k], r->cmd.kd[k]);
            if (held && (r->cmd.dq_des[k] != 0.0f || r->cmd.q_des[k] != r->j.q_hold[k]))
                fail_msg("tick %lld: held leg %d joint %d moves", (long long)tick, leg, k);
        }
    }
}

/* Step one tick (state from the scene unless `own` is set: then r->st is used as is).
 * Checks that hold on every tick: q_des continuity, gains of the phase the tick ran in,
 * zero feed-forward in flight and damping, `changed` exactly when phase or result changed. */
static void rig_step_state(rig_t *r, int own)
{
    pk_phase_t before = r->j.phase;
    pk_result_t res_before = r->j.status.result;
    int64_t t = r->t;
    if (!own) r->scene(r, &r->st);
    r->st.tick = t;
    pk_jump_tick(&r->j, &r->st, &r->cmd);
    assert_true(r->cmd.tick == t);
    assert_true(r->j.status.tick == t);
    if (r->stepped && before != PK_PHASE_DAMPING && r->j.phase != PK_PHASE_DAMPING) {
        float d = max_kick(r->cmd.q_des, r->prev.q_des, r->st.q);
        int edge = r->n_trans > 0 && t - r->trans[r->n_trans - 1].tick <= 1;
        if (d > r->max_dq_tick) r->max_dq_tick = d;
        if (d > DQ_TICK_MAX) fail_msg("tick %lld (%s): |dq_des| %.4g > %.4g", (long long)t, pk_phase_str(before), d, DQ_TICK_MAX);
        if (edge && d > r->max_dq_edge) { r->max_dq_edge = d; r->tick_max_dq_edge = t; }
        if (edge && d > DQ_EDGE_MAX)
            fail_msg("tick %lld (%s, just after a phase change): |dq_des| %.4g > %.4g",
                     (long long)t, pk_phase_str(before), d, DQ_EDGE_MAX);
    }
    switch (before) {
    case PK_PHASE_STAND:
    case PK_PHASE_CHECK:   assert_gains(&r->cmd, RB->gain_stand, t); break;
    case PK_PHASE_THRUST:  assert_thrust_gains(r, t); break;
    case PK_PHASE_FLIGHT_RETRACT:
    case PK_PHASE_FLIGHT_EXTEND:
        assert_gains(&r->cmd, liftoff_gains(r, before, t) ? RB->gain_liftoff : RB->gain_flight, t);
        assert_all(r->cmd.tau_ff, 0.0f, 0.0f, "tau_ff (flight)", t);
        assert_all(r->cmd.dq_des, 0.0f, 0.0f, "dq_des (flight)", t);
        break;
    case PK_PHASE_DAMPING:
        assert_gains(&r->cmd, RB->gain_damping, t);
        assert_all(r->cmd.tau_ff, 0.0f, 0.0f, "tau_ff (damping)", t);
        assert_all(r->cmd.dq_des, 0.0f, 0.0f, "dq_des (damping)", t);
        assert_true(max_abs_diff(r->cmd.q_des, r->st.q, PK_NUM_JOINTS) == 0.0f);
        break;
    case PK_PHASE_LANDING: {  /* between landing and stand gains, per joint the same */
        int k;
        for (k = 0; k < PK_NUM_JOINTS; ++k) {
            assert_true(r->cmd.kp[k] >= RB->gain_landing.kp - 1e-5f && r->cmd.kp[k] <= RB->gain_stand.kp + 1e-5f);
            assert_true(r->cmd.kd[k] <= RB->gain_landing.kd + 1e-5f && r->cmd.kd[k] >= RB->gain_stand.kd - 1e-5f);
        }
        break;
    }
    case PK_PHASE_COUNT:
        fail_msg("tick %lld: phase out of range", (long long)t);
        break;
    }
    assert_int_equal(r->j.status.phase, r->j.phase);
    if (r->j.phase != before) {
        assert_true(r->n_trans < MAX_TRANS);
        r->trans[r->n_trans].tick = t;
        r->trans[r->n_trans].from = before;
        r->trans[r->n_trans].to = r->j.phase;
        r->n_trans++;
    }
    if ((r->j.phase != before || r->j.status.result != res_before) != (r->j.status.changed != 0))
        fail_msg("tick %lld: changed = %d, phase %s -> %s, result %d -> %d", (long long)t,
                 r->j.status.changed, pk_phase_str(before), pk_phase_str(r->j.phase),
                 (int)res_before, (int)r->j.status.result);
    r->prev = r->cmd;
    r->stepped = 1;
    r->t++;
}

static void rig_step(rig_t *r) { rig_step_state(r, 0); }

/* Step through tick `last` inclusive. */
static void rig_run_to(rig_t *r, int64_t last)
{
    while (r->t <= last) rig_step(r);
}

/* Step until the phase becomes `p` (at most `max` ticks); returns the tick it changed on. */
static int64_t rig_run_until(rig_t *r, pk_phase_t p, int64_t max)
{
    int64_t end = r->t + max;
    while (r->j.phase != p) {
        if (r->t >= end) fail_msg("phase %s not reached by tick %lld (in %s)", pk_phase_str(p),
                                  (long long)end, pk_phase_str(r->j.phase));
        rig_step(r);
    }
    return r->t - 1;
}

/* Step up to `tick`: still in `from` after tick - 1, in `to` (changed) after tick. */
static void rig_cross(rig_t *r, int64_t tick, pk_phase_t from, pk_phase_t to)
{
    rig_run_to(r, tick - 1);
    assert_int_equal(r->j.phase, from);
    rig_step(r);
    assert_int_equal(r->j.phase, to);
    assert_int_equal(r->j.status.changed, 1);
}

static pk_jump_cmd_t make_cmd(int64_t id, float dx, float dy, float dz, const float action[PK_ACTION_DIM])
{
    pk_jump_cmd_t c;
    memset(&c, 0, sizeof c);
    c.id = id;
    c.target.dx = dx; c.target.dy = dy; c.target.dz = dz;
    c.use_action = 1;
    memcpy(c.action, action, sizeof c.action);
    return c;
}

/* Offer a command on tick r->t with the state of that tick (as the port does: command, then
 * step, on the same low_state). */
static pk_result_t rig_command(rig_t *r, const pk_jump_cmd_t *c)
{
    pk_low_state_t st;
    r->scene(r, &st);
    st.tick = r->t;
    return pk_jump_command(&r->j, c, &st);
}

/* Boot standing and step through tick `last`. */
static void rig_boot(rig_t *r, int64_t last)
{
    rig_init(r);
    rig_run_to(r, last);
}

/* Predictive check: samples 0..n, n = ceil(T / PK_CHECK_DT), PK_CHECK_PER_TICK per tick, the
 * first batch on the tick after the command tick (none on the command tick itself).
 * Returns the tick the CHECK -> THRUST transition happens on. */
static int64_t expected_check_end(int64_t tick_cmd, float T)
{
    int n = (int)ceilf(T / PK_CHECK_DT);
    return tick_cmd + (n + 1 + PK_CHECK_PER_TICK - 1) / PK_CHECK_PER_TICK;
}

/* The robot keeps standing normally after a rejection / at rest. */
static void assert_standing(rig_t *r, int ticks)
{
    int i;
    for (i = 0; i < ticks; ++i) {
        rig_step(r);
        assert_int_equal(r->j.phase, PK_PHASE_STAND);
        assert_gains(&r->cmd, RB->gain_stand, r->t - 1);
        assert_true(max_abs_diff(r->cmd.q_des, RB->q_stand, PK_NUM_JOINTS) < 1e-6f);
    }
}

/* ---------------------------------------------------------------------------------------
 * Boot: the first step commands the measured pose, then a Hermite blend to stand over 0.5 s. */
static void test_boot_blend(void **state)
{
    rig_t r;
    pk_low_state_t boot;
    float q0[PK_NUM_JOINTS];
    int k;
    (void)state;
    rig_init(&r);
    fw_stand_state(RB, 0, &boot);
    for (k = 0; k < PK_NUM_JOINTS; ++k) boot.q[k] += (k % 3 == 2) ? -0.3f : 0.2f;
    memcpy(q0, boot.q, sizeof q0);
    r.st = boot;
    rig_step_state(&r, 1);
    assert_true(max_abs_diff(r.cmd.q_des, q0, PK_NUM_JOINTS) == 0.0f);   /* no jump at boot */
    assert_int_equal(r.j.phase, PK_PHASE_STAND);
    assert_int_equal(r.j.status.changed, 0);
    assert_gains(&r.cmd, RB->gain_stand, 0);
    /* measured pose stays off stand: the blend is open loop in time */
    while (r.t <= 600) {
        float s;
        r.st = boot;
        rig_step_state(&r, 1);
        s = pk_hermite_blend((float)(r.t - 1) * PK_DT, 0.5f);
        for (k = 0; k < PK_NUM_JOINTS; ++k)
            ASSERT_NEAR(r.cmd.q_des[k], q0[k] + s * (RB->q_stand[k] - q0[k]), 1e-5);
        if (r.t - 1 == 250) assert_true(max_abs_diff(r.cmd.q_des, RB->q_stand, PK_NUM_JOINTS) > 0.1f);
    }
    assert_true(max_abs_diff(r.cmd.q_des, RB->q_stand, PK_NUM_JOINTS) < 1e-6f);
    /* max Hermite slope 1.5 / T x 0.3 rad = 0.0009 rad per tick */
    assert_true(r.max_dq_tick < 0.001f && r.max_dq_tick > 0.0008f);
    assert_int_equal(r.n_trans, 0);
}

/* The whole nominal jump, every transition on its exact tick. */
static void test_nominal_jump(void **state)
{
    rig_t r;
    pk_jump_cmd_t c = make_cmd(42, 0.3f, 0, 0, FW_A_GOOD);
    int64_t t_cmd = T_READY + 100, t_thrust_sw, tick_thrust, tick_lo, tick_apex, t_bounce, t_td, t_td_sw, t_stand;
    float q_thrust_last[PK_NUM_JOINTS], tau_sum = 0.0f;
    int k;
    (void)state;
    rig_boot(&r, t_cmd - 1);
    assert_int_equal(r.j.phase, PK_PHASE_STAND);

    /* STAND -> CHECK on the command (result PENDING) */
    assert_int_equal(rig_command(&r, &c), PK_RESULT_PENDING);
    assert_int_equal(r.j.phase, PK_PHASE_CHECK);
    assert_int_equal(r.j.status.phase, PK_PHASE_CHECK);
    assert_int_equal(r.j.status.result, PK_RESULT_PENDING);
    assert_int_equal(r.j.status.reason, PK_REASON_NONE);
    assert_int_equal(r.j.status.changed, 1);
    assert_true(r.j.status.id == 42);
    assert_true(r.j.status.tick_liftoff == -1 && r.j.status.tick_apex == -1);
    assert_true(r.j.status.tick_touchdown == -1 && r.j.status.tick_stand == -1);
    ASSERT_NEAR(r.j.status.t_liftoff, 0.7, 1e-6);
    for (k = 0; k < PK_ACTION_DIM; ++k) ASSERT_NEAR(r.j.status.action[k], FW_A_GOOD[k], 0);

    /* CHECK -> THRUST: 71 samples (n = 70), 2 per tick from the tick after the command:
     * ticks t_cmd + 1 .. t_cmd + 36 */
    assert_int_equal((int)ceilf(0.7f / PK_CHECK_DT), 70);
    t_thrust_sw = expected_check_end(t_cmd, r.j.status.t_liftoff);
    assert_true(t_thrust_sw == t_cmd + 36);
    rig_step(&r);                                 /* the command tick: no sample yet */
    assert_int_equal(r.j.check.thrust_i, 0);
    rig_run_to(&r, t_thrust_sw - 1);
    assert_int_equal(r.j.phase, PK_PHASE_CHECK);
    assert_int_equal(r.j.status.result, PK_RESULT_PENDING);
    assert_true(max_abs_diff(r.cmd.q_des, RB->q_stand, PK_NUM_JOINTS) < 1e-6f);   /* still standing */
    rig_step(&r);
    assert_int_equal(r.j.phase, PK_PHASE_THRUST);
    assert_int_equal(r.j.status.changed, 1);
    assert_int_equal(r.j.status.result, PK_RESULT_ACCEPTED);
    tick_thrust = t_thrust_sw + 1;

    /* THRUST -> FLIGHT_RETRACT on the planned lift-off tick tick_thrust + ceil(T / dt) = +700.
     * Early squat unload before the lift-off gate (0.8 T): ignored; real unload at tick_lo - 16. */
    tick_lo = tick_thrust + (int64_t)ceilf(r.j.status.t_liftoff / PK_DT);
    assert_true(tick_lo == tick_thrust + 700);
    r.early_unload_from = tick_thrust + 300; r.early_unload_to = tick_thrust + 320;
    r.unload_from = tick_lo - 16;
    for (; r.t < tick_lo; ) {
        rig_step(&r);
        assert_int_equal(r.j.phase, PK_PHASE_THRUST);
        assert_int_equal(r.j.status.changed, 0);
        if (r.t - 1 < r.early_unload_from) {
            for (k = 0; k < PK_NUM_JOINTS; ++k) tau_sum += fabsf(r.cmd.tau_ff[k]);
        }
        if (r.t - 1 >= r.unload_from) assert_all(r.cmd.tau_ff, 0.0f, 0.0f, "tau_ff (unloaded)", r.t - 1);
    }
    assert_true(tau_sum > 1.0f);                  /* gravity compensation while loaded */
    assert_true(r.j.status.tick_liftoff == r.unload_from);   /* the early unload did not count */
    rig_step(&r);                                 /* tick_lo: last thrust tick */
    assert_int_equal(r.j.phase, PK_PHASE_FLIGHT_RETRACT);
    assert_int_equal(r.j.status.changed, 1);
    assert_true(r.j.tick_phase == tick_lo + 1);
    memcpy(q_thrust_last, r.cmd.q_des, sizeof q_thrust_last);
    assert_false(pk_check_saturated(&r.j.check));   /* a plan the motors follow: flown as planned */
    rig_step(&r);                       /* first flight tick: the blend starts from q_des */
    assert_true(max_abs_diff(r.cmd.q_des, q_thrust_last, PK_NUM_JOINTS) < 1e-7f);
    ASSERT_NEAR(r.j.blend_t, PK_BLEND_T, 0.0);
    rig_run_to(&r, tick_lo + 1 + (int64_t)ceilf(r.j.blend_t / PK_DT)); /* blend to the retraction pose */
    assert_true(max_abs_diff(r.cmd.q_des, RB->q_retract, PK_NUM_JOINTS) < 1e-6f);

    /* FLIGHT_RETRACT -> FLIGHT_EXTEND at the predicted apex (free fall: the IMU vz crosses
     * -0.2 m/s only 145 ticks after lift-off, later than the prediction) */
    tick_apex = tick_lo + (int64_t)(int32_t)(r.j.plan.ball.t_apex / PK_DT);
    assert_true(tick_apex == tick_lo + 124);     /* v_lo,z = 1.2201 m/s: 124.4 ms */
    ASSERT_NEAR(r.j.status.liftoff_vel[2] / PK_G, r.j.plan.ball.t_apex, 1e-4);
    rig_cross(&r, tick_apex, PK_PHASE_FLIGHT_RETRACT, PK_PHASE_FLIGHT_EXTEND);
    assert_true(r.j.status.tick_apex == tick_apex);
    assert_true(r.j.status.tick_touchdown == -1);

    /* FLIGHT_EXTEND -> LANDING: a 2-tick bounce of two feet and a 1-foot contact must not
     * trigger (debounce 3, 2 feet); the real touchdown at t_td is confirmed at t_td + 2. */
    t_bounce = tick_apex + 40;
    r.bounce_from = t_bounce; r.bounce_to = t_bounce + RB->touchdown_debounce - 1;
    r.single_from = tick_apex + 60; r.single_to = tick_apex + 90;
    t_td = tick_apex + 150;
    r.td_from = t_td;
    t_td_sw = t_td + RB->touchdown_debounce - 1;
    rig_run_to(&r, tick_apex + 1 + (int64_t)ceilf(r.j.blend_t / PK_DT));
    assert_true(max_abs_diff(r.cmd.q_des, RB->q_stand, PK_NUM_JOINTS) < 1e-6f);   /* extended */
    rig_cross(&r, t_td_sw, PK_PHASE_FLIGHT_EXTEND, PK_PHASE_LANDING);
    assert_true(r.j.status.tick_touchdown == t_td);

    /* LANDING: landing gains first, ramp to stand gains; LANDING -> STAND (LANDED) once the
     * joints are slower than 0.5 rad/s after the minimum time: here they move at 0.8 rad/s
     * until t_td_sw + 620, so the landing ends exactly then. */
    r.land_dq = 0.8f;
    r.land_dq_until = t_td_sw + 620;
    rig_step(&r);
    assert_gains(&r.cmd, RB->gain_landing, r.t - 1);
    assert_true(fw_norm3(r.cmd.tau_ff) > 0.1);    /* gravity compensation on the ground */
    rig_run_to(&r, t_td_sw + 600);
    assert_gains(&r.cmd, RB->gain_stand, r.t - 1);      /* ramp done at 0.55 s */
    assert_true(max_abs_diff(r.cmd.q_des, RB->q_stand, PK_NUM_JOINTS) < 1e-6f);
    t_stand = rig_run_until(&r, PK_PHASE_STAND, 1000);
    assert_true(t_stand == r.land_dq_until);
    assert_int_equal(r.j.status.changed, 1);
    assert_int_equal(r.j.status.result, PK_RESULT_LANDED);
    assert_int_equal(r.j.status.reason, PK_REASON_NONE);
    assert_true(r.j.status.id == 42);
    assert_true(r.j.status.tick_stand == t_stand);
    assert_true(r.j.status.tick_liftoff == r.unload_from);
    assert_true(r.j.status.tick_apex == tick_apex);
    assert_true(r.j.status.tick_touchdown == t_td);

    /* the recorded transitions, exactly */
    {
        const trans_t want[] = {
            { t_thrust_sw, PK_PHASE_CHECK, PK_PHASE_THRUST },
            { tick_lo, PK_PHASE_THRUST, PK_PHASE_FLIGHT_RETRACT },
            { tick_apex, PK_PHASE_FLIGHT_RETRACT, PK_PHASE_FLIGHT_EXTEND },
            { t_td_sw, PK_PHASE_FLIGHT_EXTEND, PK_PHASE_LANDING },
            { t_stand, PK_PHASE_LANDING, PK_PHASE_STAND },
        };
        int i;
        assert_int_equal(r.n_trans, 5);
        for (i = 0; i < 5; ++i) {
            if (r.trans[i].tick != want[i].tick || r.trans[i].from != want[i].from || r.trans[i].to != want[i].to)
                fail_msg("transition %d: tick %lld %s -> %s, expected tick %lld %s -> %s", i,
                         (long long)r.trans[i].tick, pk_phase_str(r.trans[i].from), pk_phase_str(r.trans[i].to),
                         (long long)want[i].tick, pk_phase_str(want[i].from), pk_phase_str(want[i].to));
        }
    }
    assert_true(r.max_dq_edge < DQ_EDGE_MAX);

    /* stands again and takes the next command */
    r.land_dq = 0.0f;
    assert_standing(&r, 20);
    c.id = 43;
    assert_int_equal(rig_command(&r, &c), PK_RESULT_PENDING);
    assert_true(r.j.status.tick_stand == -1);
}

/* Helper: boot, command the good plan at tick T_READY + 100, run into flight. Returns tick_lo
 * (the last thrust tick: thrust starts the tick after the check ends, lasts ceil(T / dt)). */
static int64_t run_to_flight(rig_t *r)
{
    pk_jump_cmd_t c = make_cmd(7, 0.3f, 0, 0, FW_A_GOOD);
    const int64_t t_cmd = T_READY + 100;
    int64_t sw, lo;
    rig_boot(r, t_cmd - 1);
    assert_int_equal(rig_command(r, &c), PK_RESULT_PENDING);
    sw = rig_run_until(r, PK_PHASE_THRUST, 100);
    assert_true(sw == expected_check_end(t_cmd, 0.7f));
    lo = rig_run_until(r, PK_PHASE_FLIGHT_RETRACT, 800);
    assert_true(lo == sw + 1 + 700);
    return lo;
}

/* Apex earlier than predicted: the IMU-integrated vz goes below -0.2 m/s.  Specific force
 * -40.19 m/s^2 (z, body = world): vz falls by 50 m/s^2 x 1 ms = 0.05 m/s per tick from
 * v_lo,z = 1.2201: below -0.2 on the 29th flight tick (1.4201 / 0.05 = 28.4). */
static void test_apex_from_imu(void **state)
{
    rig_t r;
    int64_t tick_lo, tick_apex;
    (void)state;
    rig_init(&r);
    tick_lo = run_to_flight(&r);
    r.flight_accel_z = PK_G - 50.0f;
    tick_apex = rig_run_until(&r, PK_PHASE_FLIGHT_EXTEND, 200);
    assert_true(tick_apex == tick_lo + 29);
    assert_true(tick_apex < tick_lo + 124);       /* well before the predicted apex */
    assert_true(r.j.status.tick_apex == tick_apex);
    /* one tick less deceleration would not yet cross: vz after 28 ticks is -0.180 */
    ASSERT_NEAR(r.j.vz_est, 1.2201 - 29 * 0.05, 2e-3);
}

/* No touchdown: LANDING after TD_TIMEOUT (0.8 s) past the apex; the touchdown tick is then
 * the fallback tick.  Without contacts the landing ends at LAND_MAX_T (1 s) at the latest:
 * joints kept moving at 1 rad/s. */
static void test_touchdown_timeout_and_land_max(void **state)
{
    rig_t r;
    int64_t tick_lo, tick_apex, t_land, t_stand;
    (void)state;
    rig_init(&r);
    tick_lo = run_to_flight(&r);
    tick_apex = rig_run_until(&r, PK_PHASE_FLIGHT_EXTEND, 200);
    assert_true(tick_apex == tick_lo + 124);
    r.land_dq = 1.0f;
    r.land_dq_until = INT64_MAX;
    t_land = rig_run_until(&r, PK_PHASE_LANDING, 1000);
    assert_true(t_land == tick_apex + 801);       /* (t - t_apex) dt > 0.8 s */
    assert_true(r.j.status.tick_touchdown == t_land);
    assert_int_equal(r.j.status.changed, 1);
    t_stand = rig_run_until(&r, PK_PHASE_STAND, 1200);
    assert_true(t_stand == t_land + 1000);        /* LAND_MAX_T, not settled */
    assert_int_equal(r.j.status.result, PK_RESULT_LANDED);
    assert_true(r.j.status.tick_stand == t_stand);
    /* gains: exactly the stand gains at the end of the ramp */
    assert_gains(&r.cmd, RB->gain_stand, t_stand);
}

/* Settled exactly at the minimum landing time (0.25 s ramp start + 0.3 s) with joint speeds
 * just under 0.5 rad/s; 0.5 rad/s itself is not settled. */
static void test_landing_settle_threshold(void **state)
{
    int pass;
    (void)state;
    for (pass = 0; pass < 2; ++pass) {
        rig_t r;
        int64_t t_land, t_stand;
        rig_init(&r);
        (void)run_to_flight(&r);
        r.td_from = r.t + 200;
        t_land = rig_run_until(&r, PK_PHASE_LANDING, 1000);
        assert_true(t_land == r.td_from + 2);
        assert_true(r.j.status.tick_touchdown == r.td_from);
        r.land_dq = pass == 0 ? 0.49f : 0.5f;
        r.land_dq_until = INT64_MAX;
        t_stand = rig_run_until(&r, PK_PHASE_STAND, 1200);
        assert_true(t_stand == t_land + (pass == 0 ? 550 : 1000));
    }
}

/* Foot force f (world = body frame here) from one leg's feed-forward tau = -J^T f. */
static void leg_force(int leg, const float q[3], const float tau[3], double f[3])
{
    float J[3][3], A[9], b[3], x[3];
    int i, k;
    pk_kin_jacobian(RB, leg, q, J);
    for (i = 0; i < 3; ++i) {
        b[i] = -tau[i];
        for (k = 0; k < 3; ++k) A[3 * i + k] = J[k][i];      /* A = J^T */
    }
    assert_int_equal(pk_solve(3, A, b, x, 0.0f), 0);
    for (k = 0; k < 3; ++k) f[k] = x[k];
}

/* LANDING feed-forward = the balance wrench: with a trunk rate w (joints still, four feet
 * loaded, trunk level) the feet's forces, recovered from tau_ff through the leg Jacobians,
 * change by exactly F = -m kv v and M = -kw w about the CoM, v = -(w x p_foot) averaged. */
static void test_landing_balance_wrench(void **state)
{
    rig_t r;
    float tau0[PK_NUM_JOINTS], w[3] = { 0.6f, -0.4f, 0.9f }, v[3] = { 0, 0, 0 };
    double dF[3] = { 0, 0, 0 }, dM[3] = { 0, 0, 0 };
    int leg, k;
    (void)state;
    assert_true(RB->land_kv > 0.0f && RB->land_kw > 0.0f);
    rig_init(&r);
    (void)run_to_flight(&r);
    r.td_from = r.t + 200;
    (void)rig_run_until(&r, PK_PHASE_LANDING, 1000);
    rig_run_to(&r, r.t + 5);
    memcpy(tau0, r.cmd.tau_ff, sizeof tau0);
    memcpy(r.land_gyro, w, sizeof w);
    rig_step(&r);
    assert_int_equal(r.j.phase, PK_PHASE_LANDING);
    for (leg = 0; leg < PK_NUM_LEGS; ++leg) {
        float p[3];
        double f0[3], f1[3], df[3], rr[3];
        pk_kin_fk(RB, leg, &RB->q_stand[3 * leg], p);
        v[0] -= (w[1] * p[2] - w[2] * p[1]) / PK_NUM_LEGS;
        v[1] -= (w[2] * p[0] - w[0] * p[2]) / PK_NUM_LEGS;
        v[2] -= (w[0] * p[1] - w[1] * p[0]) / PK_NUM_LEGS;
        leg_force(leg, &RB->q_stand[3 * leg], &tau0[3 * leg], f0);
        leg_force(leg, &RB->q_stand[3 * leg], &r.cmd.tau_ff[3 * leg], f1);
        for (k = 0; k < 3; ++k) { df[k] = f1[k] - f0[k]; rr[k] = p[k] - RB->com_offset[k]; dF[k] += df[k]; }
        dM[0] += rr[1] * df[2] - rr[2] * df[1];
        dM[1] += rr[2] * df[0] - rr[0] * df[2];
        dM[2] += rr[0] * df[1] - rr[1] * df[0];
    }
    for (k = 0; k < 3; ++k) {
        ASSERT_NEAR(dF[k], -RB->mass * RB->land_kv * v[k], 1e-3 + 1e-3 * fabs(RB->mass * RB->land_kv * v[k]));
        ASSERT_NEAR(dM[k], -RB->land_kw * w[k], 1e-3 + 1e-3 * fabs(RB->land_kw * w[k]));
    }
}

/* A fresh rig jumped and 5 ticks into LANDING on the two rear feet only. */
static void land_on_rear_feet(rig_t *r)
{
    rig_init(r);
    (void)run_to_flight(r);
    r->td_from = r->t + 200;
    (void)rig_run_until(r, PK_PHASE_LANDING, 1000);
    r->land_rear_only = 1;
    rig_run_to(r, r->t + 5);
    assert_int_equal(r->j.phase, PK_PHASE_LANDING);
}

/* LANDING on two feet (a backward jump nose-up: the rear pair down first).  With
 * land_min_feet = 2 the two loaded legs carry the whole balance wrench's force, here m g with
 * a still, level trunk, and the moment normal to the line through them (zero); the unloaded
 * legs get no feed-forward, and standing gravity compensation on two feet stays off (needs
 * three).  With land_min_feet = 3 there is no landing feed-forward on two feet. */
static void test_landing_two_feet(void **state)
{
    rig_t r;
    pk_robot_t rb = *RB;
    double F[3] = { 0, 0, 0 }, M[3] = { 0, 0, 0 }, d[3], dn, Mn[3], along = 0.0;
    float pr[2][3];
    int leg, k;
    (void)state;
    rb.land_min_feet = 3;
    rig_rb = &rb;
    land_on_rear_feet(&r);                /* 3: none on two feet */
    for (k = 0; k < PK_NUM_JOINTS; ++k) ASSERT_NEAR(r.cmd.tau_ff[k], 0.0f, 0.0);

    rb.land_min_feet = 2;
    land_on_rear_feet(&r);
    for (k = 0; k < 6; ++k) ASSERT_NEAR(r.cmd.tau_ff[k], 0.0f, 0.0);          /* front legs */
    for (leg = 2; leg < PK_NUM_LEGS; ++leg) {
        float p[3];
        double f[3], rr[3];
        pk_kin_fk(RB, leg, &RB->q_stand[3 * leg], p);
        leg_force(leg, &RB->q_stand[3 * leg], &r.cmd.tau_ff[3 * leg], f);
        for (k = 0; k < 3; ++k) { rr[k] = p[k] - RB->com_offset[k]; F[k] += f[k]; pr[leg - 2][k] = (float)rr[k]; }
        M[0] += rr[1] * f[2] - rr[2] * f[1];
        M[1] += rr[2] * f[0] - rr[0] * f[2];
        M[2] += rr[0] * f[1] - rr[1] * f[0];
    }
    ASSERT_NEAR(F[0], 0.0, 1e-2);
    ASSERT_NEAR(F[1], 0.0, 1e-2);
    ASSERT_NEAR(F[2], RB->mass * PK_G, 1e-3 * RB->mass * PK_G);
    for (k = 0; k < 3; ++k) d[k] = (double)pr[0][k] - pr[1][k];
    dn = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    for (k = 0; k < 3; ++k) along += M[k] * d[k] / dn;
    for (k = 0; k < 3; ++k) Mn[k] = M[k] - along * d[k] / dn;
    for (k = 0; k < 3; ++k) ASSERT_NEAR(Mn[k], 0.0, 1e-2);
    assert_true(fabs(along) > 0.5);      /* the CoM is ahead of the rear feet: moment dropped */

    rig_init(&r);                         /* standing on two feet: no gravity compensation */
    rig_run_to(&r, 400);
    fw_stand_state(RB, r.t, &r.st);
    set_feet(&r.st, 0, 0, 60, 60);
    rig_step_state(&r, 1);
    rig_rb = RB;
    assert_int_equal(r.j.phase, PK_PHASE_STAND);
    for (k = 0; k < PK_NUM_JOINTS; ++k) ASSERT_NEAR(r.cmd.tau_ff[k], 0.0f, 0.0);
}

/* LANDING -> DAMPING (ABORTED, FALL) when |roll| > 1 rad; 0.95 rad is no fall. */
static void test_landing_fall(void **state)
{
    rig_t r;
    int64_t t_land, t_fall;
    pk_jump_cmd_t c = make_cmd(8, 0.3f, 0, 0, FW_A_GOOD);
    (void)state;
    rig_init(&r);
    (void)run_to_flight(&r);
    r.td_from = r.t + 200;
    t_land = rig_run_until(&r, PK_PHASE_LANDING, 1000);
    r.land_roll = 0.95f;
    r.land_dq = 2.0f; r.land_dq_until = INT64_MAX;
    rig_run_to(&r, t_land + 20);
    assert_int_equal(r.j.phase, PK_PHASE_LANDING);
    r.land_roll = 1.05f;
    rig_step(&r);
    t_fall = r.t - 1;
    assert_int_equal(r.j.phase, PK_PHASE_DAMPING);
    assert_int_equal(r.j.status.changed, 1);
    assert_int_equal(r.j.status.result, PK_RESULT_ABORTED);
    assert_int_equal(r.j.status.reason, PK_REASON_FALL);
    assert_true(r.j.status.tick_stand == -1);
    assert_true(r.trans[r.n_trans - 1].tick == t_fall);
    /* damping output: q_des = measured, kp 0, kd damping, tau_ff 0 (checked in rig_step) */
    rig_run_to(&r, t_fall + 50);
    assert_int_equal(r.j.phase, PK_PHASE_DAMPING);
    assert_true(r.cmd.kp[0] == 0.0f && r.cmd.kd[0] == RB->gain_damping.kd);
    /* terminal: commands are NOT_READY, and the abort (ABORTED / FALL) stays reported */
    assert_int_equal(rig_command(&r, &c), PK_RESULT_REJECTED);
    assert_int_equal(r.j.status.result, PK_RESULT_ABORTED);
    assert_int_equal(r.j.status.reason, PK_REASON_FALL);
    assert_true(r.j.status.rejected_id == 8);
    assert_int_equal(r.j.status.rejected_reason, PK_REASON_NOT_READY);
    assert_int_equal(r.j.phase, PK_PHASE_DAMPING);
}

/* pk_jump_damp: watchdog from thrust (ABORTED) and from stand; damping output. */
static void test_damp_watchdog(void **state)
{
    rig_t r;
    pk_jump_cmd_t c = make_cmd(9, 0.3f, 0, 0, FW_A_GOOD);
    int k;
    (void)state;
    rig_boot(&r, T_READY + 99);
    assert_int_equal(rig_command(&r, &c), PK_RESULT_PENDING);
    assert_true(rig_run_until(&r, PK_PHASE_THRUST, 100) == expected_check_end(T_READY + 100, 0.7f));
    rig_run_to(&r, r.t + 300);
    assert_int_equal(r.j.phase, PK_PHASE_THRUST);
    pk_jump_damp(&r.j, PK_REASON_WATCHDOG);
    assert_int_equal(r.j.phase, PK_PHASE_DAMPING);
    assert_int_equal(r.j.status.phase, PK_PHASE_DAMPING);
    assert_int_equal(r.j.status.changed, 1);
    assert_int_equal(r.j.status.result, PK_RESULT_ABORTED);
    assert_int_equal(r.j.status.reason, PK_REASON_WATCHDOG);
    /* a later damp does not overwrite the reason */
    pk_jump_damp(&r.j, PK_REASON_FALL);
    assert_int_equal(r.j.status.reason, PK_REASON_WATCHDOG);
    fw_stand_state(RB, r.t, &r.st);
    for (k = 0; k < PK_NUM_JOINTS; ++k) r.st.q[k] += 0.01f * (float)k;
    rig_step_state(&r, 1);
    assert_int_equal(r.j.status.changed, 0);
    for (k = 0; k < PK_NUM_JOINTS; ++k) {
        assert_true(r.cmd.kp[k] == 0.0f);
        assert_true(r.cmd.kd[k] == RB->gain_damping.kd);
        assert_true(r.cmd.tau_ff[k] == 0.0f);
        assert_true(r.cmd.q_des[k] == r.st.q[k]);
    }

    /* from stand: damping with the watchdog reason, nothing was aborted */
    rig_boot(&r, T_READY + 10);
    pk_jump_damp(&r.j, PK_REASON_WATCHDOG);
    assert_int_equal(r.j.phase, PK_PHASE_DAMPING);
    assert_int_equal(r.j.status.reason, PK_REASON_WATCHDOG);
    assert_int_equal(r.j.status.result, PK_RESULT_NONE);
    rig_step(&r);
    assert_gains(&r.cmd, RB->gain_damping, r.t - 1);
}

/* ---------------------------------------------------------------------------------------
 * Rejections. */

/* Immediate rejection on tick T_READY + 50 of a standing robot, then it keeps standing and the
 * good command is still accepted. */
static void reject_now(const pk_jump_cmd_t *c, pk_reason_t why, int want_excess)
{
    rig_t r;
    pk_jump_cmd_t good = make_cmd(1000, 0.3f, 0, 0, FW_A_GOOD);
    rig_boot(&r, T_READY + 49);
    if (rig_command(&r, c) != PK_RESULT_REJECTED)
        fail_msg("command %lld: not rejected (phase %s)", (long long)c->id, pk_phase_str(r.j.phase));
    if (r.j.status.reason != why)
        fail_msg("command %lld: reason %s, expected %s", (long long)c->id,
                 pk_reason_str(r.j.status.reason), pk_reason_str(why));
    assert_int_equal(r.j.status.result, PK_RESULT_REJECTED);
    assert_int_equal(r.j.status.changed, 1);
    assert_true(r.j.status.id == c->id);
    assert_true(r.j.status.rejected_id == c->id);
    assert_int_equal(r.j.status.rejected_reason, why);
    assert_int_equal(r.j.phase, PK_PHASE_STAND);
    if (want_excess) assert_true(r.j.status.excess > 0.0f);
    else assert_true(r.j.status.excess == 0.0f);
    assert_standing(&r, 40);
    assert_int_equal(r.j.status.result, PK_RESULT_REJECTED);
    assert_int_equal(r.j.status.reason, why);
    assert_true(r.j.status.rejected_id == c->id);
    assert_int_equal(rig_command(&r, &good), PK_RESULT_PENDING);
    assert_true(r.j.status.id == 1000);
    assert_true(r.j.status.rejected_id == c->id);  /* the last refused command */
}

/* Rejection found by the predictive check: PENDING first, standing during CHECK, back to
 * STAND with the reason and a positive excess before the check would have ended. */
static void reject_in_check(const pk_jump_cmd_t *c, pk_reason_t why)
{
    rig_t r;
    int64_t t_rej, t_end;
    pk_jump_cmd_t good = make_cmd(1000, 0.3f, 0, 0, FW_A_GOOD);
    const int64_t t_cmd = T_READY + 50;
    rig_boot(&r, t_cmd - 1);
    if (rig_command(&r, c) != PK_RESULT_PENDING)
        fail_msg("command %lld: not taken for checking (reason %s)", (long long)c->id,
                 pk_reason_str(r.j.status.reason));
    t_end = expected_check_end(t_cmd, r.j.status.t_liftoff);
    t_rej = rig_run_until(&r, PK_PHASE_STAND, 200);
    assert_true(t_rej <= t_end);
    if (r.j.status.reason != why)
        fail_msg("command %lld: reason %s, expected %s (excess %g)", (long long)c->id,
                 pk_reason_str(r.j.status.reason), pk_reason_str(why), r.j.status.excess);
    assert_int_equal(r.j.status.result, PK_RESULT_REJECTED);
    assert_int_equal(r.j.status.changed, 1);
    assert_true(r.j.status.id == c->id);
    assert_true(r.j.status.excess > 0.0f);
    assert_true(r.j.status.rejected_id == c->id);
    assert_int_equal(r.j.status.rejected_reason, why);
    assert_true(max_abs_diff(r.cmd.q_des, RB->q_stand, PK_NUM_JOINTS) < 1e-6f);
    assert_int_equal(r.n_trans, 1);               /* CHECK -> STAND, never THRUST */
    assert_standing(&r, 40);
    assert_int_equal(r.j.status.reason, why);
    assert_int_equal(rig_command(&r, &good), PK_RESULT_PENDING);
}

static void test_reject_not_finite(void **state)
{
    pk_jump_cmd_t c;
    (void)state;
    c = make_cmd(1, 0.3f, 0, 0, FW_A_GOOD); c.target.dy = NAN;
    reject_now(&c, PK_REASON_NOT_FINITE, 0);
    c = make_cmd(2, 0.3f, 0, 0, FW_A_GOOD); c.action[PK_A_RV] = INFINITY;
    reject_now(&c, PK_REASON_NOT_FINITE, 0);
    c = make_cmd(3, 0.3f, 0, 0, FW_A_GOOD); c.target.dyaw = -INFINITY;
    reject_now(&c, PK_REASON_NOT_FINITE, 0);
    /* the action is ignored without use_action: then it is the (missing) policy */
    c = make_cmd(4, 0.3f, 0, 0, FW_A_GOOD); c.action[PK_A_RV] = NAN; c.use_action = 0;
    reject_now(&c, PK_REASON_POLICY, 0);
}

static void test_reject_out_of_envelope(void **state)
{
    pk_jump_cmd_t c;
    (void)state;
    c = make_cmd(1, RB->target_max[0] + 0.01f, 0, 0, FW_A_GOOD);
    reject_now(&c, PK_REASON_OUT_OF_ENVELOPE, 0);
    c = make_cmd(2, 0.3f, 0, RB->target_min[2] - 0.01f, FW_A_GOOD);
    reject_now(&c, PK_REASON_OUT_OF_ENVELOPE, 0);
    c = make_cmd(3, 0.3f, 0, 0, FW_A_GOOD); c.target.dyaw = 1.6f;
    reject_now(&c, PK_REASON_OUT_OF_ENVELOPE, 0);
    c = make_cmd(4, 0.3f, 0, 0, FW_A_GOOD); c.action[PK_A_R] = RB->action_max[PK_A_R] + 0.01f;
    reject_now(&c, PK_REASON_OUT_OF_ENVELOPE, 0);
    c = make_cmd(5, 0.3f, 0, 0, FW_A_GOOD); c.action[PK_A_K] = 0.9f;     /* k < 1 */
    reject_now(&c, PK_REASON_OUT_OF_ENVELOPE, 0);
    c = make_cmd(6, 0.3f, 0, 0, FW_A_GOOD); c.action[PK_A_T_TH] = 0.3f;  /* < 0.4 s */
    reject_now(&c, PK_REASON_OUT_OF_ENVELOPE, 0);
}

static void test_reject_policy(void **state)
{
    pk_jump_cmd_t c = make_cmd(1, 0.3f, 0, 0, FW_A_GOOD);
    (void)state;
    c.use_action = 0;                             /* net == NULL */
    reject_now(&c, PK_REASON_POLICY, 0);
}

static void test_reject_ballistic(void **state)
{
    /* slow and steep (r_v 1.0 m/s at 1.3 rad) to a 1.2 m target: lands 0.14 m out */
    const float slow[PK_ACTION_DIM] = { 0.7f, 0.36f, 1.35f, 1.0f, 1.3f, 0, 0, 0, 0, 0, 0, 1.0f, 0.0f };
    pk_jump_cmd_t c = make_cmd(1, 1.2f, 0, 0, slow);
    rig_t r;
    float ex, ey, miss;
    (void)state;
    reject_now(&c, PK_REASON_BALLISTIC, 1);
    rig_boot(&r, T_READY + 10);
    assert_int_equal(rig_command(&r, &c), PK_RESULT_REJECTED);
    ex = r.j.status.landing_pos[0] - 1.2f; ey = r.j.status.landing_pos[1];
    miss = sqrtf(ex * ex + ey * ey) - (0.30f + 0.5f * 1.2f);
    ASSERT_NEAR(r.j.status.excess, miss, 1e-5);
    assert_true(r.j.status.landing_pos[0] < 0.3f);
    /* the same plan to a near target is fine */
    c = make_cmd(2, 0.3f, 0, 0, slow);
    rig_boot(&r, T_READY + 10);
    assert_int_equal(rig_command(&r, &c), PK_RESULT_PENDING);

    /* up-jump by 0.4 m with the good plan: apex 0.43 m < landing CoM height 0.70 m */
    c = make_cmd(3, 0.3f, 0, 0.4f, FW_A_GOOD);
    reject_now(&c, PK_REASON_BALLISTIC, 1);
    rig_boot(&r, T_READY + 10);
    assert_int_equal(rig_command(&r, &c), PK_RESULT_REJECTED);
    assert_true(r.j.status.apex_height < r.j.plan.z_land);
    ASSERT_NEAR(r.j.status.excess, r.j.plan.z_land - r.j.status.apex_height, 1e-6);
}

static void test_reject_velocity_limit(void **state)
{
    /* the hand-set plan, |v_lo| = k r_v = 1.45 m/s: refused after the thrust samples on a
     * robot capped at 1 m/s, excess |v_fly| / 1 - 1 */
    pk_robot_t rb = *RB;
    pk_jump_cmd_t c = make_cmd(1, 0.3f, 0, 0, FW_A_GOOD);
    rig_t r;
    float v2 = 0.0f;
    int k;
    (void)state;
    rb.max_liftoff_speed = 1.0f;
    rig_rb = &rb;
    reject_in_check(&c, PK_REASON_VELOCITY_LIMIT);
    rig_boot(&r, T_READY + 10);
    assert_int_equal(rig_command(&r, &c), PK_RESULT_PENDING);
    (void)rig_run_until(&r, PK_PHASE_STAND, 400);
    for (k = 0; k < 3; ++k) v2 += r.j.check.v_fly[k] * r.j.check.v_fly[k];
    ASSERT_NEAR(r.j.status.excess, sqrtf(v2) - 1.0f, 1e-5);
    assert_true(r.j.status.excess > 0.4f);
    rig_rb = RB;
}

/* Found by an action search in the test setup (target (0.3, 0, 0)), rounded, with the reason
 * it trips on:
 *   WORKSPACE    r 0.24: the lift-off point is too low, the knees come within 35 mm of
 *                the ground / the base goes below ws_z_min (45 of 71 samples pass)
 *   JOINT_LIMIT  theta 1.2 with pitch rate -0.75 rad/s: the IK clips the rear calves
 *   TORQUE_LIMIT k 1.2 over d 2 mm: a ~60 g explosive segment */
static void test_reject_check_found(void **state)
{
    const float ws[PK_ACTION_DIM] = { 0.7f, 0.24f, 1.35f, 1.45f, 1.0f, 0, 0, 0, 0, 0, 0, 1.0f, 0.0f };
    const float jl[PK_ACTION_DIM] = { 0.7f, 0.36f, 1.2f, 1.45f, 1.0f, 0, 0, 0, 0, -0.75f, 0, 1.0f, 0.0f };
    const float tq[PK_ACTION_DIM] = { 0.7f, 0.35f, 1.35f, 1.45f, 1.0f, 0, 0, 0, 0, 0, 0, 1.2f, 0.002f };
    pk_robot_t rb = *RB;
    pk_jump_cmd_t c;
    (void)state;
    rb.ws_z_min = 0.26f;            /* ws lifts off with the base at 0.25 m: no retiming helps */
    rig_rb = &rb;
    c = make_cmd(1, 0.3f, 0, 0, ws);
    reject_in_check(&c, PK_REASON_WORKSPACE);
    rig_rb = RB;
    c = make_cmd(2, 0.3f, 0, 0, jl);
    reject_in_check(&c, PK_REASON_JOINT_LIMIT);
    c = make_cmd(3, 0.3f, 0, 0, tq);
    reject_in_check(&c, PK_REASON_TORQUE_LIMIT);
}

/* The check's limits are the robot struct's: the hand-set good plan passes with the Go1's
 * margins and with none; with motors reaching only 20 % of their speed limits it is still
 * flown (slower: the status reports the flown lift-off velocity, the plan's over the speed
 * ratio), refused for the lift-off speed when that is capped at 1 m/s, for joint limits when
 * the plan must stay 0.5 rad inside (the thrust extends the calves past -1.388 rad); planned
 * joint speeds above plan_dq_frac x dq_max stretch the thrust (duration, lift-off velocity in
 * the status and the planned lift-off tick the stretched plan's) and lift off. */
static void test_check_margins(void **state)
{
    pk_robot_t rb = *RB;
    pk_jump_cmd_t c = make_cmd(1, 0.3f, 0, 0, FW_A_GOOD);
    rig_t r;
    (void)state;
    int k;
    assert_true(RB->check_q_margin[0] > 0.0f && RB->check_q_margin[2] > 0.0f && RB->check_dq_frac < 1.0f);
    rig_rb = &rb;
    for (k = 0; k < 3; ++k) rb.check_q_margin[k] = 0.0f;
    rig_boot(&r, T_READY + 10);
    assert_int_equal(rig_command(&r, &c), PK_RESULT_PENDING);
    rig_run_to(&r, T_READY + 400);
    assert_true(r.j.phase != PK_PHASE_STAND && r.j.status.reason == PK_REASON_NONE);
    rb.check_dq_frac = 0.2f;
    rig_boot(&r, T_READY + 10);
    assert_int_equal(rig_command(&r, &c), PK_RESULT_PENDING);
    rig_run_to(&r, T_READY + 400);
    assert_true(r.j.phase != PK_PHASE_STAND && r.j.status.reason == PK_REASON_NONE);
    assert_true(r.j.check.speed_ratio > 1.0f);
    for (k = 0; k < 3; ++k)
        ASSERT_NEAR(r.j.status.liftoff_vel[k], r.j.plan.thrust.v_lo[k] / r.j.check.speed_ratio, 1e-6);
    rb = *RB;
    rb.max_liftoff_speed = 1.0f;
    reject_in_check(&c, PK_REASON_VELOCITY_LIMIT);
    rb = *RB;
    rb.plan_dq_frac = 0.4f;         /* faster than that: flown slower along its path */
    rig_boot(&r, T_READY + 10);
    assert_int_equal(rig_command(&r, &c), PK_RESULT_PENDING);
    rig_run_until(&r, PK_PHASE_THRUST, 200);
    assert_true(r.j.check.stretch > 1.0f && !pk_check_saturated(&r.j.check));
    ASSERT_NEAR(r.j.plan.thrust.T, r.j.check.stretch * (r.j.plan.thrust.T_b + r.j.plan.thrust.T_e), 1e-6);
    ASSERT_NEAR(r.j.status.t_liftoff, r.j.plan.thrust.T, 0.0);
    assert_int_equal(r.j.tick_lo_plan - r.j.tick_thrust, (int64_t)ceilf(r.j.plan.thrust.T / PK_DT));
    for (k = 0; k < 3; ++k) ASSERT_NEAR(r.j.status.liftoff_vel[k], r.j.plan.thrust.v_lo[k], 1e-6);
    rig_run_until(&r, PK_PHASE_FLIGHT_RETRACT, (int64_t)ceilf(r.j.plan.thrust.T / PK_DT) + 2);
    rb = *RB;
    for (k = 0; k < 3; ++k) rb.check_q_margin[k] = 0.5f;
    reject_in_check(&c, PK_REASON_JOINT_LIMIT);
    rig_rb = RB;
    rig_boot(&r, T_READY + 10);
    assert_int_equal(rig_command(&r, &c), PK_RESULT_PENDING);
    rig_run_to(&r, T_READY + 400);
    assert_true(r.j.phase != PK_PHASE_STAND && r.j.status.reason == PK_REASON_NONE);
}

/* Stopping points at the planned lift-off (stop_acc): the hand-set plan passes with the
 * Go1's decelerations; with a calf that could brake at only 1 rad/s^2 its lift-off speed
 * (~15 rad/s) would carry it far past the limit, so the plan is refused for the joint limit,
 * and only on the tick of the last sample (t = T): the earlier samples do not use stop_acc. */
static void test_check_stopping(void **state)
{
    pk_robot_t rb = *RB;
    pk_jump_cmd_t c = make_cmd(1, 0.3f, 0, 0, FW_A_GOOD);
    const int64_t t_cmd = T_READY + 50;
    int64_t t_end, t_rej;
    rig_t r;
    (void)state;
    assert_true(RB->stop_acc[0] > 0.0f && RB->stop_acc[1] > 0.0f && RB->stop_acc[2] > 0.0f);
    rig_rb = &rb;
    rb.stop_acc[2] = 1.0f;
    reject_in_check(&c, PK_REASON_JOINT_LIMIT);
    rig_boot(&r, t_cmd - 1);
    assert_int_equal(rig_command(&r, &c), PK_RESULT_PENDING);
    t_end = expected_check_end(t_cmd, r.j.status.t_liftoff);
    t_rej = rig_run_until(&r, PK_PHASE_STAND, 200);
    assert_true(t_rej == t_end);
    assert_true(r.j.status.excess > 0.1f);        /* rad past the margin */
    rb.stop_acc[2] = RB->stop_acc[2];
    rig_boot(&r, t_cmd - 1);
    assert_int_equal(rig_command(&r, &c), PK_RESULT_PENDING);
    rig_run_to(&r, T_READY + 400);
    assert_true(r.j.phase != PK_PHASE_STAND && r.j.status.reason == PK_REASON_NONE);
    rig_rb = RB;
}

/* A plan the motors cannot follow (check_dq_frac 0.2: they reach 20 % of dq_max) flies with
 * the flight adapted to lagging legs: legs whose feet unload late in the thrust are held where
 * they were (the rig's per-tick checks: lift-off gains, q_des constant, dq_des 0), the flight
 * blend starts from the measured legs and lasts pk_flight_blend_t; the early squat unload
 * before 0.8 T holds nothing. */
static void test_saturated_flight(void **state)
{
    pk_robot_t rb = *RB;
    pk_jump_cmd_t c = make_cmd(1, 0.3f, 0, 0, FW_A_GOOD);
    const int64_t t_cmd = T_READY + 50;
    int64_t tick_thrust, tick_lo;
    float q_last[PK_NUM_JOINTS];
    rig_t r;
    int leg;
    (void)state;
    rb.check_dq_frac = 0.2f;
    rig_rb = &rb;
    rig_boot(&r, t_cmd - 1);
    assert_int_equal(rig_command(&r, &c), PK_RESULT_PENDING);
    tick_thrust = rig_run_until(&r, PK_PHASE_THRUST, 200) + 1;
    assert_true(pk_check_saturated(&r.j.check));
    tick_lo = tick_thrust + (int64_t)ceilf(r.j.status.t_liftoff / PK_DT);
    r.early_unload_from = tick_thrust + 300; r.early_unload_to = tick_thrust + 320;
    r.unload_from = tick_lo - 16;
    rig_run_to(&r, tick_thrust + 330);
    for (leg = 0; leg < PK_NUM_LEGS; ++leg) assert_int_equal(r.j.unloaded[leg], 0);
    rig_run_to(&r, tick_lo - 1);
    for (leg = 0; leg < PK_NUM_LEGS; ++leg) assert_true(r.j.unloaded[leg] >= 3);
    memcpy(q_last, r.st.q, sizeof q_last);
    rig_step(&r);                                 /* tick_lo: last thrust tick */
    assert_int_equal(r.j.phase, PK_PHASE_FLIGHT_RETRACT);
    memcpy(q_last, r.st.q, sizeof q_last);
    rig_step(&r);                                 /* first flight tick: from the measured legs */
    assert_true(max_abs_diff(r.cmd.q_des, q_last, PK_NUM_JOINTS) < 1e-7f);
    ASSERT_NEAR(r.j.blend_t, pk_flight_blend_t(&rb, q_last, rb.q_retract), 0.0);
    rig_run_to(&r, tick_lo + 100);
    rig_rb = RB;
}

/* ---------------------------------------------------------------------------------------
 * Shortening (pk_jump_cmd_t.max_shorten).  A one-layer test "policy": the FW_A_GOOD plan with
 * its lift-off speed r_v growing with dx, r_v = 1.45 + 2 (dx - 0.3) m/s (raw = W obs + b,
 * obs unnormalised, raw_clip 1: action = min + (raw + 1) / 2 (max - min)). */
static float lin_W[PK_ACTION_DIM * PK_OBS_DIM], lin_b[PK_ACTION_DIM];

static pk_mlp_t lin_net(void)
{
    pk_mlp_t n;
    int i;
    memset(&n, 0, sizeof n);
    memset(lin_W, 0, sizeof lin_W);
    n.abi_version = PK_POLICY_ABI;
    n.n_layers = 1;
    n.sizes[0] = PK_OBS_DIM;
    n.sizes[1] = PK_ACTION_DIM;
    n.W[0] = lin_W;
    n.b[0] = lin_b;
    for (i = 0; i < PK_OBS_DIM; ++i) { n.obs_mean[i] = 0.0f; n.obs_std[i] = 1.0f; }
    n.raw_clip = 1.0f;
    n.weights_hash = "test-linear";
    for (i = 0; i < PK_ACTION_DIM; ++i)
        lin_b[i] = 2.0f * (FW_A_GOOD[i] - RB->action_min[i]) / (RB->action_max[i] - RB->action_min[i]) - 1.0f;
    /* r_v (index 3): slope 2 m/s per m of dx, about dx = 0.3 */
    lin_W[3 * PK_OBS_DIM + 0] = 2.0f * 2.0f / (RB->action_max[3] - RB->action_min[3]);
    lin_b[3] -= 0.3f * lin_W[3 * PK_OBS_DIM + 0];
    return n;
}

static pk_jump_cmd_t policy_cmd(int64_t id, float dx, float dz, float max_shorten)
{
    pk_jump_cmd_t c;
    memset(&c, 0, sizeof c);
    c.id = id;
    c.target.dx = dx; c.target.dz = dz;
    c.max_shorten = max_shorten;
    return c;
}

/* Command c with `net` on robot rig_rb at tick T_READY + 50; run until THRUST or back to
 * STAND (at most 600 ticks), standing (stand pose, stand gains) all the while. */
static pk_result_t run_policy_cmd(rig_t *r, const pk_mlp_t *net, const pk_jump_cmd_t *c)
{
    int i;
    rig_boot(r, T_READY + 49);
    r->j.net = net;
    rig_command(r, c);
    for (i = 0; i < 600 && r->j.phase == PK_PHASE_CHECK; ++i) {
        rig_step(r);
        if (r->j.phase == PK_PHASE_CHECK || r->j.phase == PK_PHASE_STAND) {
            assert_gains(&r->cmd, RB->gain_stand, r->t - 1);
            assert_true(max_abs_diff(r->cmd.q_des, RB->q_stand, PK_NUM_JOINTS) < 1e-6f);
        }
    }
    return r->j.status.result;
}

/* The shortened jump is the longest one on the PK_SHORTEN_STEP grid whose own plan passes the
 * check (oracle: the same net commanded s x target, no shortening), here on a robot copy whose
 * lift-off speed cap (1.95 m/s) refuses the full length (r_v 2.05 m/s).  max_shorten 0, a step target (dz 0.05) and a
 * hand-set action are never shortened; the refusal then reports the full-length plan. */
static void test_shorten(void **state)
{
    pk_mlp_t net = lin_net();
    pk_robot_t capped = *RB;
    pk_jump_cmd_t c;
    pk_jump_status_t full;
    rig_t r;
    const float dx = 0.6f;
    int k, k_ok = -1;
    (void)state;
    capped.max_liftoff_speed = 1.95f;
    capped.plan_dq_frac = 10.0f;    /* never stretched: the cap sees the planned lift-off */
    rig_rb = &capped;
    c = policy_cmd(1, dx, 0.0f, 0.0f);
    assert_int_equal(run_policy_cmd(&r, &net, &c), PK_RESULT_REJECTED);   /* full length */
    assert_int_equal(r.j.phase, PK_PHASE_STAND);
    assert_true(r.j.status.scale == 1.0f);
    full = r.j.status;
    for (k = 1; k <= 10 && k_ok < 0; ++k) {
        c = policy_cmd(2, dx * (1.0f - (float)k * PK_SHORTEN_STEP), 0.0f, 0.0f);
        if (run_policy_cmd(&r, &net, &c) == PK_RESULT_ACCEPTED) k_ok = k;
    }
    if (k_ok < 2) fail_msg("test net: first plan the strict check accepts at k = %d (want >= 2)", k_ok);

    /* allowed exactly as far as needed, and one step less */
    c = policy_cmd(3, dx, 0.0f, (float)k_ok * PK_SHORTEN_STEP);
    assert_int_equal(run_policy_cmd(&r, &net, &c), PK_RESULT_ACCEPTED);
    assert_int_equal(r.j.phase, PK_PHASE_THRUST);
    ASSERT_NEAR(r.j.status.scale, 1.0f - (float)k_ok * PK_SHORTEN_STEP, 1e-6);
    assert_true(r.j.status.id == 3 && r.j.status.reason == PK_REASON_NONE);
    assert_true(r.j.status.landing_pos[0] < 0.95f * dx);
    c = policy_cmd(4, dx, 0.0f, (float)(k_ok - 1) * PK_SHORTEN_STEP);
    assert_int_equal(run_policy_cmd(&r, &net, &c), PK_RESULT_REJECTED);
    assert_int_equal(r.j.status.reason, full.reason);      /* the full-length plan's refusal */
    assert_true(r.j.status.excess == full.excess && r.j.status.scale == 1.0f);
    assert_true(max_abs_diff(r.j.status.action, full.action, PK_ACTION_DIM) == 0.0f);
    assert_true(r.j.status.rejected_id == 4);
    assert_standing(&r, 20);
    /* the largest allowance flies the same jump */
    c = policy_cmd(5, dx, 0.0f, PK_SHORTEN_MAX);
    assert_int_equal(run_policy_cmd(&r, &net, &c), PK_RESULT_ACCEPTED);
    ASSERT_NEAR(r.j.status.scale, 1.0f - (float)k_ok * PK_SHORTEN_STEP, 1e-6);

    /* never shortened: a step target, a hand-set action */
    c = policy_cmd(6, dx, 0.05f, PK_SHORTEN_MAX);
    assert_int_equal(run_policy_cmd(&r, &net, &c), PK_RESULT_REJECTED);
    assert_true(r.j.status.scale == 1.0f && r.j.plan.shorten_k == 0);
    c = make_cmd(7, 0.3f, 0, 0, full.action);
    c.max_shorten = PK_SHORTEN_MAX;
    assert_int_equal(run_policy_cmd(&r, &net, &c), PK_RESULT_REJECTED);
    assert_true(r.j.status.scale == 1.0f && r.j.plan.shorten_k == 0);

    /* the allowance is validated */
    c = policy_cmd(8, dx, 0.0f, PK_SHORTEN_MAX + 0.01f);
    rig_boot(&r, T_READY + 49);
    assert_int_equal(rig_command(&r, &c), PK_RESULT_REJECTED);
    assert_int_equal(r.j.status.reason, PK_REASON_OUT_OF_ENVELOPE);
    c.max_shorten = -0.05f;
    assert_int_equal(rig_command(&r, &c), PK_RESULT_REJECTED);
    assert_int_equal(r.j.status.reason, PK_REASON_OUT_OF_ENVELOPE);
    c.max_shorten = NAN;
    assert_int_equal(rig_command(&r, &c), PK_RESULT_REJECTED);
    assert_int_equal(r.j.status.reason, PK_REASON_NOT_FINITE);
    rig_rb = RB;
}

/* Step clearance (PK_PLATFORM_PER_TICK): the hand-set 0.3 m plan commanded as a 0.2 m down jump
 * brings the rear feet down onto the start platform (they are still over it when the CoM has
 * fallen below stand height): refused STEP_CLEARANCE after the thrust samples, while the
 * step samples run, the robot standing throughout.  The same plan as a flat jump (dz -0.01)
 * has no step samples; with a platform that ends 1 m inside the footprint (step_margin -1)
 * every step sample passes and the thrust starts after them. */
static void test_step_clearance(void **state)
{
    pk_robot_t rb = *RB;
    pk_jump_cmd_t c = make_cmd(1, 0.3f, 0, -0.2f, FW_A_GOOD);
    rig_t r;
    int64_t t_cmd = T_READY + 50, t_end, t_rej, t_thr;
    int n_step;
    (void)state;
    rig_boot(&r, t_cmd - 1);
    assert_int_equal(rig_command(&r, &c), PK_RESULT_PENDING);
    assert_int_equal(r.j.check.platform_n, -1);          /* set by the flown lift-off */
    t_end = expected_check_end(t_cmd, r.j.status.t_liftoff);
    t_rej = rig_run_until(&r, PK_PHASE_STAND, 400);
    n_step = r.j.check.platform_n + 1;
    assert_true(n_step > 10 && r.j.check.platform_n == (int)ceilf(r.j.plan.ball.t_flight / PK_CHECK_DT));
    assert_int_equal(r.j.status.reason, PK_REASON_STEP_CLEARANCE);
    assert_int_equal(r.j.status.result, PK_RESULT_REJECTED);
    assert_true(r.j.status.rejected_id == 1);
    assert_true(r.j.status.excess > 0.0f && r.j.status.excess < 0.5f);
    assert_true(t_rej > t_end && t_rej <= t_end + (n_step + PK_PLATFORM_PER_TICK - 1) / PK_PLATFORM_PER_TICK);
    assert_int_equal(r.n_trans, 1);               /* CHECK -> STAND, never THRUST */
    assert_standing(&r, 20);

    c = make_cmd(2, 0.3f, 0, -0.01f, FW_A_GOOD);   /* flat: no step samples */
    rig_boot(&r, t_cmd - 1);
    assert_int_equal(rig_command(&r, &c), PK_RESULT_PENDING);
    assert_int_equal(r.j.check.platform_n, -1);
    t_thr = rig_run_until(&r, PK_PHASE_THRUST, 400);
    assert_true(t_thr == expected_check_end(t_cmd, r.j.status.t_liftoff));

    rb.step_margin = -1.0f;                       /* no foot is ever over the platform */
    rig_rb = &rb;
    c = make_cmd(3, 0.3f, 0, -0.2f, FW_A_GOOD);
    rig_boot(&r, t_cmd - 1);
    assert_int_equal(rig_command(&r, &c), PK_RESULT_PENDING);
    t_thr = rig_run_until(&r, PK_PHASE_THRUST, 400);
    n_step = r.j.check.platform_n + 1;
    rig_rb = RB;
    assert_int_equal(r.j.status.reason, PK_REASON_NONE);
    assert_true(t_thr == expected_check_end(t_cmd, r.j.status.t_liftoff)
                         + (n_step + PK_PLATFORM_PER_TICK - 1) / PK_PLATFORM_PER_TICK);
}

/* Step up (dz > PK_FLAT_DZ): a thrust sample whose thigh housing (radius housing_radius) is
 * over the possible platform (outside the start hull grown by foot_radius + step_margin -
 * housing_radius) and less than step_clear above its top refuses STEP_CLEARANCE during the
 * thrust samples.  Made certain with a 0.3 m housing; the Go1's own value passes this 5 cm
 * step, and a flat jump never runs the test. */
static void test_step_up_housing(void **state)
{
    pk_robot_t rb = *RB;
    pk_jump_cmd_t c = make_cmd(1, 0.3f, 0, 0.05f, FW_A_GOOD);
    rig_t r;
    int64_t t_cmd = T_READY + 50, t_rej;
    (void)state;
    rb.housing_radius = 0.3f;
    rig_rb = &rb;
    rig_boot(&r, t_cmd - 1);
    assert_int_equal(rig_command(&r, &c), PK_RESULT_PENDING);
    assert_int_equal(r.j.check.platform_n, -1);                 /* no flight replay for a step up */
    t_rej = rig_run_until(&r, PK_PHASE_STAND, 400);
    assert_int_equal(r.j.status.reason, PK_REASON_STEP_CLEARANCE);
    assert_int_equal(r.j.status.result, PK_RESULT_REJECTED);
    assert_true(r.j.status.excess > 0.0f && r.j.status.excess < 1.0f);
    assert_true(t_rej <= expected_check_end(t_cmd, r.j.status.t_liftoff));
    assert_int_equal(r.n_trans, 1);                   /* CHECK -> STAND, never THRUST */

    c = make_cmd(2, 0.3f, 0, 0.0f, FW_A_GOOD);           /* flat: the housing is on the ground */
    rig_boot(&r, t_cmd - 1);
    assert_int_equal(rig_command(&r, &c), PK_RESULT_PENDING);
    (void)rig_run_until(&r, PK_PHASE_STAND, 400);
    rig_rb = RB;
    assert_int_equal(r.j.status.reason, PK_REASON_WORKSPACE);

    c = make_cmd(3, 0.3f, 0, 0.05f, FW_A_GOOD);          /* the Go1's housing over a 5 cm step */
    rig_boot(&r, t_cmd - 1);
    assert_int_equal(rig_command(&r, &c), PK_RESULT_PENDING);
    (void)rig_run_until(&r, PK_PHASE_THRUST, 400);
    assert_int_equal(r.j.status.reason, PK_REASON_NONE);
}

/* Everything of the status except the refusal record (rejected_id / rejected_reason) and
 * `changed` is equal in a and b. */
static void assert_status_same(const pk_jump_status_t *a, const pk_jump_status_t *b, const char *when)
{
    int k;
    if (a->tick != b->tick || a->id != b->id || a->phase != b->phase || a->result != b->result
        || a->reason != b->reason)
        fail_msg("%s: status tick %lld id %lld phase %s result %d reason %s, before tick %lld id %lld "
                 "phase %s result %d reason %s", when, (long long)a->tick, (long long)a->id,
                 pk_phase_str(a->phase), (int)a->result, pk_reason_str(a->reason), (long long)b->tick,
                 (long long)b->id, pk_phase_str(b->phase), (int)b->result, pk_reason_str(b->reason));
    for (k = 0; k < PK_ACTION_DIM; ++k) assert_true(a->action[k] == b->action[k]);
    for (k = 0; k < 3; ++k) {
        assert_true(a->liftoff_pos[k] == b->liftoff_pos[k]);
        assert_true(a->liftoff_vel[k] == b->liftoff_vel[k]);
        assert_true(a->landing_pos[k] == b->landing_pos[k]);
    }
    assert_true(a->apex_height == b->apex_height && a->t_liftoff == b->t_liftoff);
    assert_true(a->excess == b->excess);
    assert_true(a->tick_liftoff == b->tick_liftoff && a->tick_apex == b->tick_apex);
    assert_true(a->tick_touchdown == b->tick_touchdown && a->tick_stand == b->tick_stand);
}

/* A BUSY refusal of command `id` in phase `p`: the running jump's status stays exactly as it
 * was, the refusal is recorded in rejected_id / rejected_reason, `changed` is set. */
static void busy_refusal(rig_t *r, int64_t id, pk_phase_t p, pk_result_t running)
{
    pk_jump_cmd_t c = make_cmd(id, 0.3f, 0, 0, FW_A_GOOD);
    pk_jump_status_t before = r->j.status;
    char when[64];
    assert_int_equal(r->j.phase, p);
    assert_int_equal(before.result, running);
    assert_true(before.id == 1);
    assert_int_equal(before.reason, PK_REASON_NONE);
    snprintf(when, sizeof when, "BUSY refusal of %lld in %s", (long long)id, pk_phase_str(p));
    assert_int_equal(rig_command(r, &c), PK_RESULT_REJECTED);
    assert_status_same(&r->j.status, &before, when);
    assert_true(r->j.status.rejected_id == id);
    assert_int_equal(r->j.status.rejected_reason, PK_REASON_BUSY);
    assert_int_equal(r->j.status.changed, 1);
    assert_int_equal(r->j.phase, p);
}

/* BUSY in every phase of a running jump (CHECK - the command tick itself and later - THRUST,
 * FLIGHT_RETRACT, FLIGHT_EXTEND, LANDING): refused without touching the running jump's
 * id / result / reason (nor any other status field), which goes on with every transition on
 * its undisturbed tick and lands with LANDED, NONE, its own id.  Ready again right after the
 * landing (no boot blend). */
static void test_reject_busy(void **state)
{
    rig_t r;
    pk_jump_cmd_t c = make_cmd(1, 0.3f, 0, 0, FW_A_GOOD);
    const int64_t t_cmd = T_READY + 100;
    int64_t sw, tick_lo, tick_apex, t_land, t_stand;
    (void)state;
    rig_boot(&r, t_cmd - 1);
    assert_true(r.j.status.rejected_id == -1);    /* nothing refused yet */
    assert_int_equal(rig_command(&r, &c), PK_RESULT_PENDING);
    assert_true(r.j.status.rejected_id == -1);
    /* during CHECK: the running check is not disturbed and ends on its tick */
    busy_refusal(&r, 2, PK_PHASE_CHECK, PK_RESULT_PENDING);     /* same tick as the command */
    rig_run_to(&r, t_cmd + 10);
    busy_refusal(&r, 3, PK_PHASE_CHECK, PK_RESULT_PENDING);
    sw = rig_run_until(&r, PK_PHASE_THRUST, 100);
    assert_true(sw == expected_check_end(t_cmd, 0.7f));
    assert_int_equal(r.j.status.result, PK_RESULT_ACCEPTED);
    assert_true(r.j.status.id == 1 && r.j.status.rejected_id == 3);
    /* mid-jump (thrust and flight): refused, the jump goes on */
    rig_run_to(&r, r.t + 200);
    busy_refusal(&r, 4, PK_PHASE_THRUST, PK_RESULT_ACCEPTED);
    tick_lo = rig_run_until(&r, PK_PHASE_FLIGHT_RETRACT, 800);
    assert_true(tick_lo == sw + 1 + 700);
    busy_refusal(&r, 5, PK_PHASE_FLIGHT_RETRACT, PK_RESULT_ACCEPTED);
    tick_apex = rig_run_until(&r, PK_PHASE_FLIGHT_EXTEND, 200);
    assert_true(tick_apex == tick_lo + 124);
    busy_refusal(&r, 6, PK_PHASE_FLIGHT_EXTEND, PK_RESULT_ACCEPTED);
    r.td_from = r.t + 50;
    t_land = rig_run_until(&r, PK_PHASE_LANDING, 1000);
    assert_true(t_land == r.td_from + RB->touchdown_debounce - 1);
    assert_true(r.j.status.tick_touchdown == r.td_from);
    rig_run_to(&r, t_land + 10);
    busy_refusal(&r, 7, PK_PHASE_LANDING, PK_RESULT_ACCEPTED);
    t_stand = rig_run_until(&r, PK_PHASE_STAND, 1100);
    assert_true(t_stand == t_land + 550);         /* settled at the minimum landing time */
    assert_int_equal(r.j.status.result, PK_RESULT_LANDED);
    assert_int_equal(r.j.status.reason, PK_REASON_NONE);
    assert_true(r.j.status.id == 1);
    assert_true(r.j.status.tick_stand == t_stand && r.j.status.tick_touchdown == r.td_from);
    assert_true(r.j.status.tick_apex == tick_apex);
    assert_true(r.j.status.rejected_id == 7);     /* the last refused command */
    assert_int_equal(r.j.status.rejected_reason, PK_REASON_BUSY);
    assert_int_equal(r.n_trans, 5);
    /* ready on the very next tick: the boot blend does not apply after a landing */
    c.id = 8;
    assert_int_equal(rig_command(&r, &c), PK_RESULT_PENDING);
    assert_true(r.j.status.id == 8 && r.j.status.rejected_id == 7);
    assert_int_equal(r.j.phase, PK_PHASE_CHECK);
    assert_true(rig_run_until(&r, PK_PHASE_THRUST, 100) == expected_check_end(t_stand + 1, 0.7f));
}

static void test_reject_not_ready(void **state)
{
    pk_jump_t j;
    pk_low_state_t st;
    pk_jump_cmd_t c = make_cmd(5, 0.3f, 0, 0, FW_A_GOOD);
    rig_t r;
    (void)state;
    /* before the first step */
    pk_jump_init(&j, RB, NULL);
    assert_true(j.status.rejected_id == -1);
    fw_stand_state(RB, 0, &st);
    assert_int_equal(pk_jump_command(&j, &c, &st), PK_RESULT_REJECTED);
    assert_int_equal(j.status.reason, PK_REASON_NONE);      /* NOT_READY leaves the status */
    assert_int_equal(j.status.result, PK_RESULT_NONE);
    assert_true(j.status.id == -1 && j.status.rejected_id == 5);
    assert_int_equal(j.status.rejected_reason, PK_REASON_NOT_READY);
    assert_int_equal(j.phase, PK_PHASE_STAND);
    /* in damping (after the boot blend: NOT_READY because of the damping) */
    rig_boot(&r, T_READY + 10);
    pk_jump_damp(&r.j, PK_REASON_WATCHDOG);
    rig_step(&r);
    assert_int_equal(rig_command(&r, &c), PK_RESULT_REJECTED);
    assert_int_equal(r.j.status.reason, PK_REASON_WATCHDOG);   /* the damping cause stays */
    assert_true(r.j.status.rejected_id == 5);
    assert_int_equal(r.j.status.rejected_reason, PK_REASON_NOT_READY);
    assert_int_equal(r.j.phase, PK_PHASE_DAMPING);
    rig_step(&r);
    assert_gains(&r.cmd, RB->gain_damping, r.t - 1);
}

/* A command during the boot blend (ticks 0 .. T_READY - 1: the robot is still moving from the
 * measured boot pose to stand) is refused NOT_READY - the blend goes on undisturbed - and the
 * first command on tick T_READY is taken; the thrust then starts from the stand pose being
 * commanded (rig_step: |delta q_des| <= DQ_EDGE_MAX at the switch). */
static void test_reject_not_ready_boot_blend(void **state)
{
    rig_t r;
    pk_jump_cmd_t c;
    pk_low_state_t boot, st;
    float q0[PK_NUM_JOINTS];
    const int64_t offer[] = { 1, 2, 250, T_READY - 2, T_READY - 1 };
    int k, i = 0;
    int64_t sw;
    (void)state;
    assert_int_equal(T_READY, 500);               /* BOOT_BLEND_T 0.5 s / 1 ms */
    rig_init(&r);
    fw_stand_state(RB, 0, &boot);
    for (k = 0; k < PK_NUM_JOINTS; ++k) boot.q[k] += (k % 3 == 2) ? -0.3f : 0.2f;
    memcpy(q0, boot.q, sizeof q0);
    while (r.t < T_READY) {                       /* boot 0.3 rad away from stand */
        float s;
        if (i < (int)(sizeof offer / sizeof offer[0]) && r.t == offer[i]) {
            c = make_cmd(10 + i, 0.3f, 0, 0, FW_A_GOOD);
            st = boot;
            st.tick = r.t;
            assert_int_equal(pk_jump_command(&r.j, &c, &st), PK_RESULT_REJECTED);
            assert_int_equal(r.j.status.reason, PK_REASON_NONE);   /* status untouched */
            assert_int_equal(r.j.status.result, PK_RESULT_NONE);
            assert_true(r.j.status.id == -1);
            assert_true(r.j.status.rejected_id == 10 + i);
            assert_int_equal(r.j.status.rejected_reason, PK_REASON_NOT_READY);
            assert_true(r.j.status.excess == 0.0f);
            assert_int_equal(r.j.status.changed, 1);
            assert_int_equal(r.j.phase, PK_PHASE_STAND);
            ++i;
        }
        r.st = boot;
        rig_step_state(&r, 1);
        s = pk_hermite_blend((float)(r.t - 1) * PK_DT, 0.5f);
        for (k = 0; k < PK_NUM_JOINTS; ++k)
            ASSERT_NEAR(r.cmd.q_des[k], q0[k] + s * (RB->q_stand[k] - q0[k]), 1e-5);
        assert_int_equal(r.j.phase, PK_PHASE_STAND);
    }
    assert_int_equal(i, 5);
    assert_int_equal(r.n_trans, 0);
    assert_int_equal(r.j.status.result, PK_RESULT_NONE);       /* refusals only in rejected_* */
    assert_int_equal(r.j.status.rejected_reason, PK_REASON_NOT_READY);
    /* tick T_READY: blend done (the robot has followed it to stand), the command is taken */
    c = make_cmd(1, 0.3f, 0, 0, FW_A_GOOD);
    assert_true(r.t == T_READY);
    assert_int_equal(rig_command(&r, &c), PK_RESULT_PENDING);
    assert_true(r.j.status.id == 1);
    assert_int_equal(r.j.status.reason, PK_REASON_NONE);
    assert_true(r.j.status.rejected_id == 14);
    assert_int_equal(r.j.phase, PK_PHASE_CHECK);
    rig_step(&r);                                 /* the command tick: blend at its end */
    assert_true(max_abs_diff(r.cmd.q_des, RB->q_stand, PK_NUM_JOINTS) < 1e-6f);
    assert_int_equal(r.j.check.thrust_i, 0);
    sw = rig_run_until(&r, PK_PHASE_THRUST, 100);
    assert_true(sw == expected_check_end(T_READY, 0.7f));
    rig_run_to(&r, r.t + 10);
    assert_int_equal(r.j.phase, PK_PHASE_THRUST);
    assert_true(r.max_dq_edge < DQ_EDGE_MAX);
}

/* ---------------------------------------------------------------------------------------
 * Names: distinct, none "unknown"; out-of-range values are "unknown". */
/* ---------------------------------------------------------------------------------------
 * Falls in every phase, implausible readings, readiness and the end of a jump. */

/* scene_default with the trunk at tilt_rpy (ZYX) in tilt_phase from tilt_from on; the flight
 * phases count as one. */
static void scene_tilt(rig_t *r, pk_low_state_t *st)
{
    const float *e = r->tilt_rpy;
    const float cr = cosf(0.5f * e[0]), sr = sinf(0.5f * e[0]), cp = cosf(0.5f * e[1]);
    const float sp = sinf(0.5f * e[1]), cy = cosf(0.5f * e[2]), sy = sinf(0.5f * e[2]);
    pk_phase_t p = r->j.phase == PK_PHASE_FLIGHT_EXTEND ? PK_PHASE_FLIGHT_RETRACT : r->j.phase;
    scene_default(r, st);
    if (p != r->tilt_phase || r->t < r->tilt_from) return;
    st->quat[0] = cr * cp * cy + sr * sp * sy;
    st->quat[1] = sr * cp * cy - cr * sp * sy;
    st->quat[2] = cr * sp * cy + sr * cp * sy;
    st->quat[3] = cr * cp * sy - sr * sp * cy;
}

static void set_tilt(rig_t *r, pk_phase_t p, int64_t from, float roll, float pitch, float yaw)
{
    r->scene = scene_tilt;
    r->tilt_phase = p;
    r->tilt_from = from;
    r->tilt_rpy[0] = roll; r->tilt_rpy[1] = pitch; r->tilt_rpy[2] = yaw;
}

/* The tick after `t_fall` ran in DAMPING: aborted for a fall, the jump's end at t_fall. */
static void assert_fell(rig_t *r, int64_t t_fall)
{
    assert_int_equal(r->j.phase, PK_PHASE_DAMPING);
    assert_int_equal(r->j.status.result, PK_RESULT_ABORTED);
    assert_int_equal(r->j.status.reason, PK_REASON_FALL);
    assert_true(r->j.status.tick_end == t_fall);
    assert_true(r->trans[r->n_trans - 1].tick == t_fall);
    assert_int_equal(r->j.status.ready, 0);
}

/* Standing (no command yet) and during a pending check: pitch just inside PK_FALL_ANGLE stands
 * on, past it damps on that tick (the pending command: ABORTED / FALL, its end that tick). */
static void test_fall_stand(void **state)
{
    rig_t r;
    pk_jump_cmd_t c = make_cmd(22, 0.3f, 0, 0, FW_A_GOOD);
    (void)state;
    rig_boot(&r, T_READY + 9);
    set_tilt(&r, PK_PHASE_STAND, r.t, 0.0f, PK_FALL_ANGLE - 0.02f, 0.0f);
    rig_run_to(&r, T_READY + 60);
    assert_int_equal(r.j.phase, PK_PHASE_STAND);
    r.tilt_rpy[1] = -(PK_FALL_ANGLE + 0.02f);
    rig_step(&r);
    assert_int_equal(r.j.phase, PK_PHASE_DAMPING);
    assert_int_equal(r.j.status.reason, PK_REASON_FALL);
    assert_int_equal(r.j.status.ready, 0);

    rig_boot(&r, T_READY + 99);
    assert_int_equal(rig_command(&r, &c), PK_RESULT_PENDING);
    rig_step(&r);
    assert_int_equal(r.j.phase, PK_PHASE_CHECK);
    set_tilt(&r, PK_PHASE_CHECK, r.t, PK_FALL_ANGLE + 0.02f, 0.0f, 0.0f);
    rig_step(&r);
    assert_fell(&r, r.t - 1);
}

/* Thrust: roll just inside PK_FALL_ANGLE goes on, past it aborts on that tick. */
static void test_fall_thrust(void **state)
{
    rig_t r;
    pk_jump_cmd_t c = make_cmd(21, 0.3f, 0, 0, FW_A_GOOD);
    int64_t t_sw;
    (void)state;
    rig_boot(&r, T_READY + 99);
    assert_int_equal(rig_command(&r, &c), PK_RESULT_PENDING);
    t_sw = rig_run_until(&r, PK_PHASE_THRUST, 100);
    set_tilt(&r, PK_PHASE_THRUST, t_sw + 1, PK_FALL_ANGLE - 0.02f, 0.0f, 0.3f);
    rig_run_to(&r, t_sw + 200);
    assert_int_equal(r.j.phase, PK_PHASE_THRUST);
    r.tilt_rpy[0] = -(PK_FALL_ANGLE + 0.02f);
    rig_step(&r);
    assert_fell(&r, r.t - 1);
}

/* Flight: yaw alone (a twist) never is a fall; pitch past PK_FALL_ANGLE is, in either flight
 * phase. */
static void test_fall_flight(void **state)
{
    rig_t r;
    int64_t lo;
    (void)state;
    rig_init(&r);
    lo = run_to_flight(&r);
    set_tilt(&r, PK_PHASE_FLIGHT_RETRACT, lo + 1, 0.0f, 0.0f, 3.0f);
    r.td_from = r.t + 300;
    (void)rig_run_until(&r, PK_PHASE_LANDING, 1000);
    (void)rig_run_until(&r, PK_PHASE_STAND, 1200);
    assert_int_equal(r.j.status.result, PK_RESULT_LANDED);

    rig_init(&r);
    lo = run_to_flight(&r);
    set_tilt(&r, PK_PHASE_FLIGHT_RETRACT, lo + 1, 0.0f, PK_FALL_ANGLE - 0.02f, 0.0f);
    rig_run_to(&r, lo + 20);
    assert_int_equal(r.j.phase, PK_PHASE_FLIGHT_RETRACT);
    r.tilt_rpy[1] = PK_FALL_ANGLE + 0.02f;
    rig_step(&r);
    assert_fell(&r, r.t - 1);

    rig_init(&r);
    lo = run_to_flight(&r);
    (void)rig_run_until(&r, PK_PHASE_FLIGHT_EXTEND, 800);
    set_tilt(&r, PK_PHASE_FLIGHT_RETRACT, r.t, PK_FALL_ANGLE + 0.02f, 0.0f, 0.0f);
    rig_step(&r);
    assert_fell(&r, r.t - 1);
}

/* Step one tick with r->st (not through rig_step: its per-phase output checks assume a
 * plausible reading). */
static void raw_step(rig_t *r)
{
    r->st.tick = r->t;
    pk_jump_tick(&r->j, &r->st, &r->cmd);
    assert_true(r->cmd.tick == r->t && r->j.status.tick == r->t);
    r->t++;
    r->stepped = 0;   /* the next rig_step skips its continuity check */
}

/* Bad readings from now on in phase p: the last command is repeated for PK_SENSOR_HOLD_TICKS
 * ticks (phase unchanged, not ready), then damping (SENSOR) with finite output. */
static void hold_then_damp(rig_t *r, pk_phase_t p, int aborts)
{
    pk_low_cmd_t last = r->cmd;
    int i, k;
    assert_int_equal(r->j.phase, p);
    for (i = 1; i <= PK_SENSOR_HOLD_TICKS + 1; ++i) {
        r->scene(r, &r->st);
        r->st.quat[0] = NAN;      /* a broken IMU: no longer read as a level trunk */
        raw_step(r);
        if (i <= PK_SENSOR_HOLD_TICKS) {
            assert_int_equal(r->j.phase, p);
            last.tick = r->cmd.tick;
            assert_memory_equal(&r->cmd, &last, sizeof last);
        }
        assert_int_equal(r->j.status.ready, 0);
        assert_true(r->j.status.bad_states == i);
    }
    assert_int_equal(r->j.phase, PK_PHASE_DAMPING);
    assert_int_equal(r->j.status.reason, PK_REASON_SENSOR);
    assert_int_equal(r->j.status.changed, 1);
    assert_int_equal(r->j.status.result, aborts ? PK_RESULT_ABORTED : PK_RESULT_NONE);
    for (k = 0; k < PK_NUM_JOINTS; ++k) {
        assert_true(isfinite(r->cmd.q_des[k]) && r->cmd.kp[k] == 0.0f);
        assert_true(r->cmd.kd[k] == RB->gain_damping.kd && r->cmd.tau_ff[k] == 0.0f);
    }
    rig_step(r);                  /* plausible again: damping is terminal */
    assert_int_equal(r->j.phase, PK_PHASE_DAMPING);
}

static void test_sensor_hold_then_damp(void **state)
{
    rig_t r;
    pk_jump_cmd_t c = make_cmd(31, 0.3f, 0, 0, FW_A_GOOD);
    (void)state;
    rig_boot(&r, T_READY + 20);
    hold_then_damp(&r, PK_PHASE_STAND, 0);

    rig_boot(&r, T_READY + 99);
    assert_int_equal(rig_command(&r, &c), PK_RESULT_PENDING);
    (void)rig_run_until(&r, PK_PHASE_THRUST, 100);
    rig_run_to(&r, r.t + 100);
    hold_then_damp(&r, PK_PHASE_THRUST, 1);
    rig_init(&r);
    (void)run_to_flight(&r);
    rig_run_to(&r, r.t + 10);
    hold_then_damp(&r, PK_PHASE_FLIGHT_RETRACT, 1);

    rig_init(&r);
    (void)run_to_flight(&r);
    r.td_from = r.t + 200;
    (void)rig_run_until(&r, PK_PHASE_LANDING, 1000);
    rig_run_to(&r, r.t + 5);
    hold_then_damp(&r, PK_PHASE_LANDING, 1);
}

/* Fewer than PK_SENSOR_HOLD_TICKS bad readings during the thrust: held, then the jump goes on
 * and lands; a zero quaternion (not a unit one) counts as bad as well. */
static void test_sensor_recover(void **state)
{
    rig_t r;
    pk_jump_cmd_t c = make_cmd(32, 0.3f, 0, 0, FW_A_GOOD);
    int i;
    (void)state;
    rig_boot(&r, T_READY + 99);
    assert_int_equal(rig_command(&r, &c), PK_RESULT_PENDING);
    (void)rig_run_until(&r, PK_PHASE_THRUST, 100);
    rig_run_to(&r, r.t + 100);
    for (i = 0; i < PK_SENSOR_HOLD_TICKS; ++i) {
        r.scene(&r, &r.st);
        memset(r.st.quat, 0, sizeof r.st.quat);
        raw_step(&r);
    }
    assert_int_equal(r.j.phase, PK_PHASE_THRUST);
    r.td_from = r.t + 900;
    (void)rig_run_until(&r, PK_PHASE_LANDING, 1500);
    (void)rig_run_until(&r, PK_PHASE_STAND, 1200);
    assert_int_equal(r.j.status.result, PK_RESULT_LANDED);
    assert_true(r.j.status.bad_states == PK_SENSOR_HOLD_TICKS);
}

/* A command is refused SENSOR while the readings are bad, or when its own reading is; the
 * robot keeps standing and takes the next command once the readings are plausible. */
static void test_sensor_refuses_command(void **state)
{
    rig_t r;
    pk_jump_cmd_t c = make_cmd(33, 0.3f, 0, 0, FW_A_GOOD);
    pk_low_state_t st;
    (void)state;
    rig_boot(&r, T_READY + 20);
    fw_stand_state(RB, r.t, &st);
    st.q[4] = RB->q_max[1] + 1.0f;   /* a thigh reading far past its limit */
    assert_int_equal(pk_jump_command(&r.j, &c, &st), PK_RESULT_REJECTED);
    assert_int_equal(r.j.status.rejected_reason, PK_REASON_SENSOR);
    assert_true(r.j.status.rejected_id == 33 && r.j.status.id == -1);
    assert_int_equal(r.j.status.result, PK_RESULT_NONE);
    fw_stand_state(RB, r.t, &r.st);
    r.st.foot_force[2] = -5.0f;
    raw_step(&r);
    assert_int_equal(r.j.status.ready, 0);
    c.id = 34;
    assert_int_equal(rig_command(&r, &c), PK_RESULT_REJECTED);   /* this reading is fine, */
    assert_int_equal(r.j.status.rejected_reason, PK_REASON_SENSOR);   /* the last was not */
    rig_step(&r);
    assert_int_equal(r.j.status.ready, 1);
    c.id = 35;
    assert_int_equal(rig_command(&r, &c), PK_RESULT_PENDING);
}

/* ready: 0 during the boot blend, 1 from the tick before the first accepted tick; 0 while a
 * jump runs, 1 again after it landed.  tick_end: -1 until the command's final result. */
static void test_ready_and_end(void **state)
{
    rig_t r;
    pk_jump_cmd_t bad = make_cmd(40, 5.0f, 0, 0, FW_A_GOOD), c = make_cmd(41, 0.3f, 0, 0, FW_A_GOOD);
    int64_t t_stand;
    (void)state;
    rig_boot(&r, T_READY - 2);
    assert_int_equal(r.j.status.ready, 0);
    assert_true(r.j.status.tick_end == -1);
    rig_step(&r);
    assert_int_equal(r.j.status.ready, 1);
    rig_run_to(&r, T_READY + 9);
    assert_int_equal(rig_command(&r, &bad), PK_RESULT_REJECTED);
    assert_true(r.j.status.tick_end == T_READY + 10 && r.j.status.id == 40);
    rig_run_to(&r, T_READY + 99);
    assert_int_equal(rig_command(&r, &c), PK_RESULT_PENDING);
    assert_true(r.j.status.tick_end == -1 && r.j.status.id == 41);
    rig_step(&r);
    assert_int_equal(r.j.status.ready, 0);
    r.td_from = r.t + 1000;
    (void)rig_run_until(&r, PK_PHASE_LANDING, 1600);
    assert_true(r.j.status.tick_end == -1);
    t_stand = rig_run_until(&r, PK_PHASE_STAND, 1200);
    assert_true(r.j.status.tick_end == t_stand && r.j.status.tick_stand == t_stand);
    assert_int_equal(r.j.status.ready, 1);
    /* a command the port replaced: only rejected_id / rejected_reason */
    pk_jump_refuse(&r.j, 77, PK_REASON_REPLACED);
    assert_true(r.j.status.rejected_id == 77 && r.j.status.id == 41);
    assert_int_equal(r.j.status.rejected_reason, PK_REASON_REPLACED);
    assert_int_equal(r.j.status.result, PK_RESULT_LANDED);
    assert_int_equal(r.j.status.changed, 1);
}

static void test_names(void **state)
{
    const char *rs[PK_REASON_COUNT], *ps[PK_PHASE_CHECK + 1];
    int i, k;
    (void)state;
    for (i = 0; i < PK_REASON_COUNT; ++i) {
        rs[i] = pk_reason_str((pk_reason_t)i);
        assert_non_null(rs[i]);
        assert_true(strcmp(rs[i], "unknown") != 0 && rs[i][0] != '\0');
        for (k = 0; k < i; ++k) assert_true(strcmp(rs[i], rs[k]) != 0);
    }
    for (i = 0; i <= PK_PHASE_CHECK; ++i) {
        ps[i] = pk_phase_str((pk_phase_t)i);
        assert_non_null(ps[i]);
        assert_true(strcmp(ps[i], "unknown") != 0 && ps[i][0] != '\0');
        for (k = 0; k < i; ++k) assert_true(strcmp(ps[i], ps[k]) != 0);
    }
    assert_string_equal(pk_reason_str(PK_REASON_COUNT), "unknown");
    assert_string_equal(pk_reason_str(PK_REASON_SENSOR), "sensor");
    assert_string_equal(pk_reason_str(PK_REASON_REPLACED), "replaced");
    assert_string_equal(pk_phase_str((pk_phase_t)(PK_PHASE_CHECK + 1)), "unknown");
    assert_string_equal(pk_phase_str(PK_PHASE_CHECK), "check");
    assert_string_equal(pk_reason_str(PK_REASON_TORQUE_LIMIT), "torque_limit");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_boot_blend),
        cmocka_unit_test(test_nominal_jump),
        cmocka_unit_test(test_saturated_flight),
        cmocka_unit_test(test_apex_from_imu),
        cmocka_unit_test(test_touchdown_timeout_and_land_max),
        cmocka_unit_test(test_landing_balance_wrench),
        cmocka_unit_test(test_landing_two_feet),
        cmocka_unit_test(test_landing_settle_threshold),
        cmocka_unit_test(test_landing_fall),
        cmocka_unit_test(test_damp_watchdog),
        cmocka_unit_test(test_reject_not_finite),
        cmocka_unit_test(test_reject_out_of_envelope),
        cmocka_unit_test(test_reject_policy),
        cmocka_unit_test(test_reject_ballistic),
        cmocka_unit_test(test_reject_velocity_limit),
        cmocka_unit_test(test_reject_check_found),
        cmocka_unit_test(test_check_margins),
        cmocka_unit_test(test_check_stopping),
        cmocka_unit_test(test_shorten),
        cmocka_unit_test(test_step_clearance),
        cmocka_unit_test(test_step_up_housing),
        cmocka_unit_test(test_reject_busy),
        cmocka_unit_test(test_reject_not_ready),
        cmocka_unit_test(test_reject_not_ready_boot_blend),
        cmocka_unit_test(test_fall_stand),
        cmocka_unit_test(test_fall_thrust),
        cmocka_unit_test(test_fall_flight),
        cmocka_unit_test(test_sensor_hold_then_damp),
        cmocka_unit_test(test_sensor_recover),
        cmocka_unit_test(test_sensor_refuses_command),
        cmocka_unit_test(test_ready_and_end),
        cmocka_unit_test(test_names),
    };
    return cmocka_run_group_tests_name("pk_jump", tests, NULL, NULL);
}
