/* test_check.c - firmware/core/src/pk_check.c (the predictive check) called directly on plans
 * made by pk_plan_make from a synthetic standing state: the per-tick budgets, each refusal
 * reason with its excess, the refusing sample agreeing with the single-sample functions, and
 * the flown lift-off (a plan faster than the motors flown slower).  The check as the phase machine runs it (ticks, status,
 * refusal record) is in test_jump.c. */
#include "fw_test_util.h"
#include "pronk/pk_check.h"
#include "pronk/pk_plan.h"

#include <string.h>

#define RB (&pk_robot_go1)
#define MAX_CALLS    1000       /* pk_check_run calls before a test gives up */

/* The hand-set plans of test_jump.c: FW_A_GOOD passes a 0.3 m forward jump; WS leaves the
 * workspace (r 0.24: the base lifts off at 0.25 m, below a ws_z_min of 0.26 m), JL clips the rear calves (theta 1.2 with
 * pitch rate -0.75 rad/s), TQ needs a ~60 g explosive segment (k 1.2 over d 2 mm). */
static const float A_WS[PK_ACTION_DIM] = { 0.7f, 0.24f, 1.35f, 1.45f, 1.0f, 0, 0, 0, 0, 0, 0, 1.0f, 0.0f };
static const float A_JL[PK_ACTION_DIM] = { 0.7f, 0.36f, 1.2f, 1.45f, 1.0f, 0, 0, 0, 0, -0.75f, 0, 1.0f, 0.0f };
static const float A_TQ[PK_ACTION_DIM] = { 0.7f, 0.35f, 1.35f, 1.45f, 1.0f, 0, 0, 0, 0, 0, 0, 1.2f, 0.002f };

/* Plan the explicit action a for target (dx, 0, dz) from the standing state; it must pass the
 * plan's own feasibility. */
static void plan_for(pk_plan_t *p, const pk_robot_t *rb, float dx, float dz, const float a[PK_ACTION_DIM])
{
    pk_jump_cmd_t cmd;
    pk_low_state_t st;
    memset(&cmd, 0, sizeof cmd);
    cmd.id = 1;
    cmd.target.dx = dx;
    cmd.target.dz = dz;
    cmd.use_action = 1;
    memcpy(cmd.action, a, sizeof cmd.action);
    fw_stand_state(RB, 0, &st);
    memset(p, 0, sizeof *p);
    pk_plan_begin(p, &cmd);
    assert_int_equal(pk_plan_make(p, rb, NULL, &st), PK_REASON_NONE);
}

/* Run the check to its end with the given budgets; *calls = pk_check_run calls made.  Checks
 * on the way that a call runs thrust samples or platform samples, never both, and never more
 * than its budget. */
static pk_reason_t run_all(pk_check_t *c, const pk_plan_t *p, const pk_robot_t *rb, int tb, int pb,
                           int *calls)
{
    pk_reason_t why = PK_REASON_NONE;
    *calls = 0;
    while (!pk_check_done(c) && why == PK_REASON_NONE && *calls < MAX_CALLS) {
        int ti = c->thrust_i, pi = c->platform_i;
        why = pk_check_run(c, p, rb, tb, pb);
        ++*calls;
        assert_true(c->thrust_i - ti <= tb && c->platform_i - pi <= pb);
        assert_true(c->thrust_i == ti || c->platform_i == pi);
        assert_true(c->thrust_i > ti || c->platform_i > pi);            /* progress */
        if (c->platform_i > pi) assert_true(ti > c->thrust_n);            /* thrust first */
    }
    assert_true(*calls < MAX_CALLS);
    assert_int_equal(c->reason, why);
    return why;
}

static int ceil_div(int a, int b) { return (a + b - 1) / b; }

/* A flat plan that passes: thrust samples 0 .. ceil(T / PK_CHECK_DT), no flight replay, the
 * check done after ceil((n + 1) / budget) calls for any budget. */
static void test_budget_thrust(void **state)
{
    static const int budgets[] = { 1, 2, 3, 7, 100 };
    pk_plan_t p;
    pk_check_t c;
    int b, calls, n;
    (void)state;
    plan_for(&p, RB, 0.3f, 0.0f, FW_A_GOOD);
    for (b = 0; b < (int)(sizeof budgets / sizeof budgets[0]); ++b) {
        pk_check_begin(&c, &p);
        n = c.thrust_n + 1;
        assert_int_equal(c.thrust_n, (int)ceilf(p.thrust.T / PK_CHECK_DT));
        assert_int_equal(c.platform_n, -1);
        assert_false(pk_check_done(&c));
        assert_int_equal(run_all(&c, &p, RB, budgets[b], 1, &calls), PK_REASON_NONE);
        assert_int_equal(calls, ceil_div(n, budgets[b]));
        assert_true(pk_check_done(&c));
        assert_int_equal(c.thrust_i, n);
    }
}

/* A down jump onto a platform that ends 1 m inside the footprint (step_margin -1: no foot is
 * ever over it) passes its flight replay too: ceil(t_flight / PK_CHECK_DT) + 1 platform
 * samples after the thrust samples, each kind on its own calls. */
static void test_budget_platform(void **state)
{
    pk_robot_t rb = *RB;
    pk_plan_t p;
    pk_check_t c;
    int calls, n, m;
    (void)state;
    rb.step_margin = -1.0f;
    plan_for(&p, &rb, 0.3f, -0.2f, FW_A_GOOD);
    pk_check_begin(&c, &p);
    n = c.thrust_n + 1;
    m = (int)ceilf(p.ball.t_flight / PK_CHECK_DT) + 1;
    assert_true(p.ball.lands && m > 10);
    assert_int_equal(c.platform_n, -1);                      /* set by the flown lift-off */
    assert_int_equal(run_all(&c, &p, &rb, PK_CHECK_PER_TICK, PK_PLATFORM_PER_TICK, &calls), PK_REASON_NONE);
    assert_true(c.speed_ratio < 1.0f);                       /* flown as planned */
    assert_int_equal(c.platform_n, (int)ceilf(p.ball.t_flight / PK_CHECK_DT));
    assert_int_equal(calls, ceil_div(n, PK_CHECK_PER_TICK) + ceil_div(m, PK_PLATFORM_PER_TICK));
    assert_int_equal(c.platform_i, m);
    pk_check_begin(&c, &p);
    assert_int_equal(run_all(&c, &p, &rb, 5, 3, &calls), PK_REASON_NONE);
    assert_int_equal(calls, ceil_div(n, 5) + ceil_div(m, 3));
}

/* Run plan p's check (thrust budget 2) and expect a refusal for `want` in the thrust samples:
 * the single-sample function agrees on the refusing sample, every earlier sample passes. */
static void expect_thrust_refusal(const pk_plan_t *p, const pk_robot_t *rb, pk_reason_t want)
{
    pk_check_t c;
    int calls, i;
    float e;
    pk_check_begin(&c, p);
    assert_int_equal(run_all(&c, p, rb, PK_CHECK_PER_TICK, PK_PLATFORM_PER_TICK, &calls), want);
    assert_false(pk_check_done(&c));
    assert_true(c.excess > 0.0f);
    assert_int_equal(c.platform_i, 0);
    for (i = 0; i < c.thrust_i; ++i) {
        float t = (float)i * PK_CHECK_DT;
        pk_reason_t why;
        if (t > p->thrust.T) t = p->thrust.T;
        e = -1.0f;
        why = pk_check_thrust_sample(&c, p, rb, t, &e, NULL);
        if (i < c.thrust_i - 1) {
            assert_int_equal(why, PK_REASON_NONE);
        } else {
            assert_int_equal(why, want);
            assert_true(e == c.excess);
        }
    }
}

/* One plan refused for each reason of the thrust samples; a plan the motors cannot follow
 * (check_dq_frac 0.2: they reach 20 % of dq_max) is not refused for it (nor a plan faster than
 * plan_dq_frac: test_stretch). */
static void test_thrust_reasons(void **state)
{
    pk_robot_t rb = *RB;
    pk_plan_t p;
    (void)state;
    rb.ws_z_min = 0.26f;                                    /* A_WS lifts off below it */
    plan_for(&p, &rb, 0.3f, 0.0f, A_WS);
    expect_thrust_refusal(&p, &rb, PK_REASON_WORKSPACE);
    rb = *RB;
    plan_for(&p, RB, 0.3f, 0.0f, A_JL);
    expect_thrust_refusal(&p, RB, PK_REASON_JOINT_LIMIT);
    plan_for(&p, RB, 0.3f, 0.0f, A_TQ);
    expect_thrust_refusal(&p, RB, PK_REASON_TORQUE_LIMIT);
    rb.trunk_half[2] = 0.25f;                               /* a 0.5 m tall trunk touches down */
    plan_for(&p, &rb, 0.3f, 0.0f, FW_A_GOOD);
    expect_thrust_refusal(&p, &rb, PK_REASON_WORKSPACE);
    rb = *RB;
    rb.housing_radius = 0.3f;                               /* step up: housing over the top */
    plan_for(&p, &rb, 0.3f, 0.05f, FW_A_GOOD);
    expect_thrust_refusal(&p, &rb, PK_REASON_STEP_CLEARANCE);
    plan_for(&p, &rb, 0.3f, 0.0f, FW_A_GOOD);                  /* flat: the housing on the ground */
    expect_thrust_refusal(&p, &rb, PK_REASON_WORKSPACE);
    rb = *RB;
    rb.check_dq_frac = 0.2f;
    plan_for(&p, &rb, 0.3f, 0.0f, FW_A_GOOD);
    {
        pk_check_t c;
        int calls;
        pk_check_begin(&c, &p);
        assert_int_equal(run_all(&c, &p, &rb, PK_CHECK_PER_TICK, PK_PLATFORM_PER_TICK, &calls), PK_REASON_NONE);
        assert_true(c.speed_ratio > 1.0f);
    }
}

/* A plan faster than plan_dq_frac x dq_max is accepted and stretched: the stretch brings its
 * fastest joint to that fraction (recomputed on the stretched plan from the single-sample
 * function at every flown sample time), the path is the same at the same fraction of the
 * thrust, the flown lift-off velocity is the planned one over the stretch, the legs are not
 * saturated (the flight flies it as planned); one needing more than PK_STRETCH_MAX is refused
 * (velocity_limit); with fixed_timing (the research knob) nothing is stretched. */
static void test_stretch(void **state)
{
    pk_robot_t rb = *RB;
    pk_plan_t p, ps;
    pk_check_t c;
    float q[PK_NUM_JOINTS], dq[PK_NUM_JOINTS], qs[PK_NUM_JOINTS], dqs[PK_NUM_JOINTS], R[3][3];
    float J[PK_NUM_LEGS][3][3], e, worst = 0.0f, frac;
    int calls, i, k;
    (void)state;
    plan_for(&p, &rb, 0.3f, 0.0f, FW_A_GOOD);
    pk_check_begin(&c, &p);
    assert_int_equal(run_all(&c, &p, &rb, PK_CHECK_PER_TICK, PK_PLATFORM_PER_TICK, &calls), PK_REASON_NONE);
    ASSERT_NEAR(c.stretch, 1.0f, 0.0);                      /* the Go1's rule: not stretched */
    frac = c.speed_ratio * rb.check_dq_frac / 1.5f;         /* a rule 1.5 x slower than it */
    rb.plan_dq_frac = frac;
    pk_check_begin(&c, &p);
    assert_int_equal(run_all(&c, &p, &rb, PK_CHECK_PER_TICK, PK_PLATFORM_PER_TICK, &calls), PK_REASON_NONE);
    ASSERT_NEAR(c.stretch, 1.5f, 1e-5);
    assert_false(pk_check_saturated(&c));                  /* flown as planned, slower */
    for (k = 0; k < 3; ++k) ASSERT_NEAR(c.v_fly[k], p.thrust.v_lo[k] / c.stretch, 1e-6);
    ps = p;
    pk_thrust_stretch(&ps.thrust, c.stretch);
    ASSERT_NEAR(ps.thrust.T, c.stretch * p.thrust.T, 1e-6);
    for (k = 0; k < 3; ++k) ASSERT_NEAR(ps.thrust.v_lo[k], c.v_fly[k], 1e-6);
    for (i = 0; i <= c.thrust_n; ++i) {
        float t = (float)i * PK_CHECK_DT, r = -1.0f;
        if (t > p.thrust.T) t = p.thrust.T;
        (void)pk_check_thrust_sample(&c, &ps, &rb, c.stretch * t, &e, &r);
        if (r > worst) worst = r;
        assert_int_equal(pk_plan_joint_ref(&p, &rb, t, q, dq, R, NULL, J), PK_KIN_OK);
        assert_int_equal(pk_plan_joint_ref(&ps, &rb, c.stretch * t, qs, dqs, R, NULL, J), PK_KIN_OK);
        for (k = 0; k < PK_NUM_JOINTS; ++k) {
            ASSERT_NEAR(qs[k], q[k], 1e-5);
            ASSERT_NEAR(dqs[k], dq[k] / c.stretch, 1e-4);
        }
    }
    ASSERT_NEAR(worst * rb.check_dq_frac, frac, 1e-4);       /* the fastest joint at the rule */
    rb.plan_dq_frac = 0.99f * c.speed_ratio * rb.check_dq_frac / PK_STRETCH_MAX;   /* needs > max */
    pk_check_begin(&c, &p);
    assert_int_equal(run_all(&c, &p, &rb, PK_CHECK_PER_TICK, PK_PLATFORM_PER_TICK, &calls),
                     PK_REASON_VELOCITY_LIMIT);
    ASSERT_NEAR(c.excess, c.stretch / PK_STRETCH_MAX - 1.0f, 1e-6);
    assert_true(c.excess > 0.0f && c.excess < 0.02f);
    rb.plan_dq_frac = frac;
    pk_check_begin(&c, &p);
    c.fixed_timing = 1;
    assert_int_equal(run_all(&c, &p, &rb, PK_CHECK_PER_TICK, PK_PLATFORM_PER_TICK, &calls), PK_REASON_NONE);
    ASSERT_NEAR(c.stretch, 1.0f, 0.0);
    for (k = 0; k < 3; ++k) ASSERT_NEAR(c.v_fly[k], p.thrust.v_lo[k], 1e-6);
}

/* The joint-limit excess is the largest distance of a joint past its limit less
 * check_q_margin at the refusing sample, recomputed here from the plan's joint reference. */
static void test_joint_limit_excess(void **state)
{
    pk_robot_t rb = *RB;
    pk_plan_t p;
    pk_check_t c;
    float q[PK_NUM_JOINTS], dq[PK_NUM_JOINTS], R[3][3], J[PK_NUM_LEGS][3][3], t, worst = 0.0f;
    int calls, k;
    (void)state;
    rb.check_q_margin[0] = rb.check_q_margin[1] = rb.check_q_margin[2] = 0.5f;
    plan_for(&p, &rb, 0.3f, 0.0f, FW_A_GOOD);
    pk_check_begin(&c, &p);
    assert_int_equal(run_all(&c, &p, &rb, PK_CHECK_PER_TICK, PK_PLATFORM_PER_TICK, &calls),
                     PK_REASON_JOINT_LIMIT);
    t = (float)(c.thrust_i - 1) * PK_CHECK_DT;
    if (t > p.thrust.T) t = p.thrust.T;
    assert_true(t < p.thrust.T);                  /* not the lift-off sample (stopping points) */
    assert_int_equal(pk_plan_joint_ref(&p, &rb, t, q, dq, R, NULL, J), PK_KIN_OK);
    for (k = 0; k < PK_NUM_JOINTS; ++k) {
        float lo = rb.q_min[k % 3] + 0.5f, hi = rb.q_max[k % 3] - 0.5f;
        float e = q[k] < lo ? lo - q[k] : (q[k] > hi ? q[k] - hi : 0.0f);
        if (e > worst) worst = e;
    }
    assert_true(worst > 0.0f);
    ASSERT_NEAR(c.excess, worst, 1e-6);
}

/* The flown lift-off: the speed ratio is the largest over the thrust samples (recomputed with
 * the single-sample function), the flown lift-off velocity the planned one divided by it when
 * above 1; its speed above max_liftoff_speed refuses (excess |v| / cap - 1), after every
 * thrust sample; a flight too slow to reach a step's top refuses as ballistic. */
static void test_flown_liftoff(void **state)
{
    pk_robot_t rb = *RB;
    pk_plan_t p;
    pk_check_t c;
    int calls, i, k;
    float worst = 0.0f, v2 = 0.0f, e;
    (void)state;
    rb.check_dq_frac = 0.2f;                       /* the motors reach 20 % of dq_max */
    plan_for(&p, &rb, 0.3f, 0.0f, FW_A_GOOD);
    pk_check_begin(&c, &p);
    assert_int_equal(run_all(&c, &p, &rb, PK_CHECK_PER_TICK, PK_PLATFORM_PER_TICK, &calls), PK_REASON_NONE);
    for (i = 0; i <= c.thrust_n; ++i) {
        float t = (float)i * PK_CHECK_DT, r = -1.0f;
        if (t > p.thrust.T) t = p.thrust.T;
        (void)pk_check_thrust_sample(&c, &p, &rb, t, &e, &r);
        if (r > worst) worst = r;
    }
    ASSERT_NEAR(c.speed_ratio, worst, 0.0);
    assert_true(worst > 1.0f);
    for (k = 0; k < 3; ++k) {
        ASSERT_NEAR(c.v_fly[k], p.thrust.v_lo[k] / worst, 1e-6);
        v2 += c.v_fly[k] * c.v_fly[k];
    }
    assert_true(c.ball_fly.lands && c.ball_fly.apex_z < p.ball.apex_z);
    rb.max_liftoff_speed = 0.5f * sqrtf(v2);         /* the flown speed twice the cap */
    pk_check_begin(&c, &p);
    assert_int_equal(run_all(&c, &p, &rb, PK_CHECK_PER_TICK, PK_PLATFORM_PER_TICK, &calls),
                     PK_REASON_VELOCITY_LIMIT);
    assert_int_equal(c.thrust_i, c.thrust_n + 1);
    ASSERT_NEAR(c.excess, 1.0, 1e-5);
    rb = *RB;
    rb.check_dq_frac = 0.1f;
    plan_for(&p, &rb, 0.3f, 0.1f, FW_A_GOOD);        /* a 0.1 m step: reached as planned ... */
    assert_true(p.ball.lands);
    pk_check_begin(&c, &p);
    assert_int_equal(run_all(&c, &p, &rb, PK_CHECK_PER_TICK, PK_PLATFORM_PER_TICK, &calls),
                     PK_REASON_BALLISTIC);         /* ... not at a tenth of the motors' speed */
    assert_false(c.ball_fly.lands);
    ASSERT_NEAR(c.excess, p.z_land - c.ball_fly.apex_z, 1e-6);
}

/* The down jump of test_jump.c: its thrust passes, the flight replay finds a foot within
 * step_clear over the start platform.  The excess is step_clear less the foot's height there:
 * 1 cm more clearance asked, 1 cm more excess. */
static void test_platform_clearance(void **state)
{
    pk_robot_t rb = *RB;
    pk_plan_t p;
    pk_check_t c;
    int calls, i_rej;
    float e0, e1;
    (void)state;
    plan_for(&p, &rb, 0.3f, -0.2f, FW_A_GOOD);
    pk_check_begin(&c, &p);
    assert_int_equal(run_all(&c, &p, &rb, PK_CHECK_PER_TICK, PK_PLATFORM_PER_TICK, &calls),
                     PK_REASON_STEP_CLEARANCE);
    assert_int_equal(c.thrust_i, c.thrust_n + 1);                /* all thrust samples ran */
    assert_true(c.platform_i > 0 && c.platform_i <= c.platform_n + 1);
    assert_true(c.excess > 0.0f && c.excess < 0.5f);
    i_rej = c.platform_i - 1;
    assert_int_equal(pk_check_platform_sample(&c, &p, &rb, i_rej, &e0), PK_REASON_STEP_CLEARANCE);
    assert_true(e0 == c.excess);
    if (i_rej > 0) assert_int_equal(pk_check_platform_sample(&c, &p, &rb, i_rej - 1, &e1), PK_REASON_NONE);
    rb.step_clear += 0.01f;
    assert_int_equal(pk_check_platform_sample(&c, &p, &rb, i_rej, &e1), PK_REASON_STEP_CLEARANCE);
    ASSERT_NEAR(e1 - e0, 0.01, 1e-5);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_budget_thrust),
        cmocka_unit_test(test_budget_platform),
        cmocka_unit_test(test_thrust_reasons),
        cmocka_unit_test(test_stretch),
        cmocka_unit_test(test_joint_limit_excess),
        cmocka_unit_test(test_flown_liftoff),
        cmocka_unit_test(test_platform_clearance),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
