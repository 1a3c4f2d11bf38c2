/* test_plan.c - firmware/core/src/pk_plan.c: the planner's feasibility verdicts and what a plan
 * reports, and the shortening bookkeeping (pk_plan_shorten), called directly. */
#include "fw_test_util.h"
#include "pronk/pk_plan.h"
#include "pronk/pk_linalg.h"

#include <string.h>

#define RB (&pk_robot_go1)


static pk_jump_cmd_t action_cmd(float dx, float dz, const float a[PK_ACTION_DIM])
{
    pk_jump_cmd_t c;
    memset(&c, 0, sizeof c);
    c.id = 7;
    c.target.dx = dx;
    c.target.dz = dz;
    c.use_action = 1;
    memcpy(c.action, a, sizeof c.action);
    return c;
}

/* The hand-set plan: feasible, its action reported, lift-off state = the trajectory's end, the
 * stance frame below the CoM (the feet's mean centre foot_radius above the support), landing
 * near the target. */
static void test_plan_good(void **state)
{
    pk_jump_cmd_t c = action_cmd(0.3f, 0.0f, FW_A_GOOD);
    pk_low_state_t st;
    pk_plan_t p;
    int leg;
    float zf = 0.0f;
    (void)state;
    fw_stand_state(RB, 0, &st);
    pk_plan_begin(&p, &c);
    assert_int_equal(p.shorten_k, 0);
    assert_int_equal(pk_plan_make(&p, RB, NULL, &st), PK_REASON_NONE);
    assert_true(p.scale == 1.0f && p.excess == 0.0f);
    assert_memory_equal(p.action, FW_A_GOOD, sizeof p.action);
    ASSERT_NEAR(p.thrust.T, FW_A_GOOD[PK_A_T_TH], 1e-6);
    for (leg = 0; leg < PK_NUM_LEGS; ++leg) zf += p.foot_stance[leg][2] / PK_NUM_LEGS;
    ASSERT_NEAR(zf, RB->foot_radius, 1e-5);
    ASSERT_NEAR(p.com0[0], 0.0, 0.0);
    ASSERT_NEAR(p.z_land, p.com0[2], 1e-6);
    assert_true(p.ball.lands && p.ball.apex_z > p.z_land);
    assert_true(fabsf(p.ball.landing[0] - 0.3f) < 0.3f + 0.5f * 0.3f);
}

/* Retiming (pk_plan_make, p->retime, rb->retime_t_min 0.15 s): a crouch that dips below the
 * base-height floor (r 0.24, the hand-set WS plan of test_check.c) is planned with a shorter
 * Bezier thrust whose lowest base height (the check's own base-height test, sampled every ms)
 * stays above ws_z_min, and its lift-off state is the action's; with retime 0 the action is
 * flown as given and dips; the Go1 as shipped (retime_t_min 0) does not retime. */
static void test_plan_retime(void **state)
{
    const float ws[PK_ACTION_DIM] = { 0.7f, 0.24f, 1.35f, 1.45f, 1.0f, 0, 0, 0, 0, 0, 0, 1.0f, 0.0f };
    pk_jump_cmd_t c = action_cmd(0.3f, 0.0f, ws);
    pk_robot_t rb = *RB;
    pk_low_state_t st;
    pk_plan_t p, q;
    float low[2];
    int pass, i, k;
    (void)state;
    rb.retime_t_min = 0.15f;
    fw_stand_state(RB, 0, &st);
    for (pass = 0; pass < 2; ++pass) {
        pk_plan_t *x = pass ? &q : &p;
        pk_plan_begin(x, &c);
        x->retime = pass == 0;
        assert_int_equal(pk_plan_make(x, &rb, NULL, &st), PK_REASON_NONE);
        low[pass] = 1.0f;
        for (i = 0; i <= 1000; ++i) {
            float cc[3], dc[3], phi[3], dphi[3], R[3][3], com_s[3];
            pk_thrust_eval(&x->thrust, x->thrust.T * (float)i / 1000.0f, cc, dc, phi, dphi);
            pk_rot_from_euler(phi[0], phi[1], phi[2], R);
            pk_mat_vec(PK_C3(R), RB->com_offset, com_s);
            if (cc[2] - com_s[2] < low[pass]) low[pass] = cc[2] - com_s[2];
        }
    }
    print_message("lowest base height: retimed %.4f m, as given %.4f m\n", low[0], low[1]);
    assert_true(low[1] < RB->ws_z_min);                    /* as given: below the floor */
    assert_true(low[0] >= RB->ws_z_min && low[0] < RB->ws_z_min + 0.005f);
    assert_true(p.action[PK_A_T_TH] < ws[PK_A_T_TH] && q.action[PK_A_T_TH] == ws[PK_A_T_TH]);
    for (k = 0; k < 3; ++k) {
        ASSERT_NEAR(p.thrust.c_lo[k], q.thrust.c_lo[k], 1e-6);
        ASSERT_NEAR(p.thrust.v_lo[k], q.thrust.v_lo[k], 1e-6);
    }
    pk_plan_begin(&p, &c);
    assert_int_equal(pk_plan_make(&p, RB, NULL, &st), PK_REASON_NONE);
    assert_true(RB->retime_t_min == 0.0f && p.action[PK_A_T_TH] == ws[PK_A_T_TH]);
}

/* Immediate refusals: no policy (a policy command without a net), a plan that does not come
 * down at the landing height or misses the target.  The lift-off speed is the check's: a
 * plan faster than max_liftoff_speed is made (pk_check_flown_liftoff judges it). */
static void test_plan_refusals(void **state)
{
    pk_jump_cmd_t c = action_cmd(0.3f, 0.0f, FW_A_GOOD);
    pk_robot_t rb = *RB;
    pk_low_state_t st;
    pk_plan_t p;
    (void)state;
    fw_stand_state(RB, 0, &st);
    c.use_action = 0;
    pk_plan_begin(&p, &c);
    assert_int_equal(pk_plan_make(&p, RB, NULL, &st), PK_REASON_POLICY);

    rb.max_liftoff_speed = 1.0f;                      /* r_v 1.45 m/s: 45 % too fast */
    c = action_cmd(0.3f, 0.0f, FW_A_GOOD);
    pk_plan_begin(&p, &c);
    assert_int_equal(pk_plan_make(&p, &rb, NULL, &st), PK_REASON_NONE);

    c = action_cmd(0.3f, 0.5f, FW_A_GOOD);               /* apex below a 0.5 m step */
    pk_plan_begin(&p, &c);
    assert_int_equal(pk_plan_make(&p, RB, NULL, &st), PK_REASON_BALLISTIC);
    assert_false(p.ball.lands);
    ASSERT_NEAR(p.excess, p.z_land - p.ball.apex_z, 1e-6);
    c = action_cmd(2.0f, 0.0f, FW_A_GOOD);               /* lands ~1.5 m short */
    pk_plan_begin(&p, &c);
    assert_int_equal(pk_plan_make(&p, RB, NULL, &st), PK_REASON_BALLISTIC);
    assert_true(p.excess > 0.3f);
}

/* pk_plan_shorten: the full-length refusal is kept; flat policy jumps shorten one step per
 * call up to max_shorten for the feasibility reasons only; explicit actions and step jumps
 * never. */
static void test_shorten_bookkeeping(void **state)
{
    static const float a1[PK_ACTION_DIM] = { 1, 2, 3 }, a2[PK_ACTION_DIM] = { 4, 5, 6 };
    pk_jump_cmd_t c = action_cmd(0.5f, 0.0f, FW_A_GOOD);
    pk_plan_t p;
    int k;
    (void)state;
    c.use_action = 0;
    c.max_shorten = 0.2f;                             /* 4 steps of PK_SHORTEN_STEP */
    pk_plan_begin(&p, &c);
    assert_int_equal(pk_plan_shorten(&p, PK_REASON_TORQUE_LIMIT, 0.3f, a1), 1);
    for (k = 2; k <= 4; ++k) {
        assert_int_equal(pk_plan_shorten(&p, PK_REASON_BALLISTIC, 0.1f * (float)k, a2), 1);
        assert_int_equal(p.shorten_k, k);
    }
    assert_int_equal(pk_plan_shorten(&p, PK_REASON_BALLISTIC, 0.9f, a2), 0);
    assert_int_equal(p.shorten_k, 4);
    assert_int_equal(p.reason_full, PK_REASON_TORQUE_LIMIT);
    assert_true(p.excess_full == 0.3f);
    assert_memory_equal(p.action_full, a1, sizeof a1);

    pk_plan_begin(&p, &c);                            /* not a feasibility reason */
    assert_int_equal(pk_plan_shorten(&p, PK_REASON_POLICY, 0.0f, a1), 0);
    assert_int_equal(pk_plan_shorten(&p, PK_REASON_STEP_CLEARANCE, 0.0f, a1), 0);
    c.target.dz = 2.0f * PK_FLAT_DZ;                  /* step jump */
    pk_plan_begin(&p, &c);
    assert_int_equal(pk_plan_shorten(&p, PK_REASON_JOINT_LIMIT, 0.1f, a1), 0);
    c.target.dz = 0.0f;
    c.use_action = 1;                                 /* explicit action */
    pk_plan_begin(&p, &c);
    assert_int_equal(pk_plan_shorten(&p, PK_REASON_JOINT_LIMIT, 0.1f, a1), 0);
    c.use_action = 0;
    c.max_shorten = 0.0f;                             /* exactly or refused */
    pk_plan_begin(&p, &c);
    assert_int_equal(pk_plan_shorten(&p, PK_REASON_JOINT_LIMIT, 0.1f, a1), 0);
    assert_int_equal(p.shorten_k, 0);
}

/* A shortened plan scales dx, dy and the angles by s = 1 - k PK_SHORTEN_STEP, not dz. */
static void test_shorten_scale(void **state)
{
    pk_jump_cmd_t c = action_cmd(0.3f, 0.0f, FW_A_GOOD);
    pk_low_state_t st;
    pk_plan_t p, p2;
    (void)state;
    fw_stand_state(RB, 0, &st);
    pk_plan_begin(&p, &c);
    assert_int_equal(pk_plan_make(&p, RB, NULL, &st), PK_REASON_NONE);
    c.target.dx = 0.3f / (1.0f - 2.0f * PK_SHORTEN_STEP);
    pk_plan_begin(&p2, &c);
    p2.shorten_k = 2;
    assert_int_equal(pk_plan_make(&p2, RB, NULL, &st), PK_REASON_NONE);
    ASSERT_NEAR(p2.scale, 1.0 - 2.0 * PK_SHORTEN_STEP, 1e-6);
    ASSERT_NEAR(p2.z_land, p.z_land, 1e-6);           /* dz kept */
    ASSERT_NEAR(p2.ball.landing[0], p.ball.landing[0], 1e-6);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_plan_good),
        cmocka_unit_test(test_plan_retime),
        cmocka_unit_test(test_plan_refusals),
        cmocka_unit_test(test_shorten_bookkeeping),
        cmocka_unit_test(test_shorten_scale),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
