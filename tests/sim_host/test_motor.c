/* test_motor - motor model of the sim core: torque-speed envelope, clipping, and that
 * pronk joint index 3*leg+j drives exactly the MuJoCo joint of that leg and type. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>
#include <mujoco/mujoco.h>
#include "pks_sim.h"

#define EPS 1e-12

static void check_env(const pk_robot_t *rb, int jt, double frac, double lo_exp, double hi_exp) {
    double lo, hi, vmax = rb->dq_max[jt], tmax = rb->tau_max[jt];
    pks_motor_envelope(rb, jt, frac * vmax, &lo, &hi);
    assert_true(fabs(lo - lo_exp * tmax) < 1e-9 * tmax);
    assert_true(fabs(hi - hi_exp * tmax) < 1e-9 * tmax);
}

/* Envelope at speeds from -2 to +2 x dq_max (fractions of tau_max), every joint type, both robots. */
static void test_envelope(void **st) {
    (void)st;
    const pk_robot_t *robots[2] = {&pk_robot_go1, &pk_robot_aliengo};
    for (int r = 0; r < 2; ++r)
        for (int jt = 0; jt < 3; ++jt) {
            const pk_robot_t *rb = robots[r];
            check_env(rb, jt, 0.0, -1.0, 1.0);
            check_env(rb, jt, 0.25, -1.0, 0.75);   /* moving +: less torque along the motion */
            check_env(rb, jt, 0.5, -1.0, 0.5);
            check_env(rb, jt, -0.5, -0.5, 1.0);   /* moving -: mirror */
            check_env(rb, jt, 1.0, -1.0, 0.0);    /* at no-load speed: cannot push further */
            check_env(rb, jt, -1.0, 0.0, 1.0);
            check_env(rb, jt, 1.5, -1.0, 0.0);    /* beyond dq_max: only braking torque */
            check_env(rb, jt, -2.0, 0.0, 1.0);
            check_env(rb, jt, 3.0, -1.0, 0.0);
        }
}

static void test_pd_inside_envelope(void **st) {
    (void)st;
    const pk_robot_t *rb = &pk_robot_go1;
    /* 50 (1.0 - 0.9) + 1.5 (0.2 - 0.1) + 0.3 = 5.45 N m, well inside the envelope */
    double t = pks_motor_torque(rb, 1, 0.9, 0.1, 1.0, 0.2, 50.0, 1.5, 0.3);
    assert_true(fabs(t - 5.45) < 1e-9);
    t = pks_motor_torque(rb, 2, -1.5, 0.0, -1.5, 0.0, 50.0, 1.5, -3.0);
    assert_true(fabs(t + 3.0) < EPS);
}

static void test_clipping(void **st) {
    (void)st;
    const pk_robot_t *rb = &pk_robot_go1;
    for (int jt = 0; jt < 3; ++jt) {
        double tmax = rb->tau_max[jt], vmax = rb->dq_max[jt];
        assert_true(fabs(pks_motor_torque(rb, jt, 0, 0, 10, 0, 50, 0, 0) - tmax) < EPS);
        assert_true(fabs(pks_motor_torque(rb, jt, 0, 0, -10, 0, 50, 0, 0) + tmax) < EPS);
        /* at half speed forward the forward limit is half tau_max; braking keeps full tau_max */
        assert_true(fabs(pks_motor_torque(rb, jt, 0, 0.5 * vmax, 0, 0, 0, 0, 1e3) - 0.5 * tmax) < 1e-9);
        assert_true(fabs(pks_motor_torque(rb, jt, 0, 0.5 * vmax, 0, 0, 0, 0, -1e3) + tmax) < 1e-9);
        /* beyond dq_max moving forward: forward request gives 0 */
        assert_true(fabs(pks_motor_torque(rb, jt, 0, 1.2 * vmax, 0, 0, 0, 0, 5.0)) < EPS);
        assert_true(fabs(pks_motor_torque(rb, jt, 0, -1.2 * vmax, 0, 0, 0, 0, -5.0)) < EPS);
    }
    /* non-finite requests apply zero torque */
    assert_true(pks_motor_torque(rb, 0, 0, 0, NAN, 0, 50, 0, 0) == 0.0);
    assert_true(pks_motor_torque(rb, 0, 0, 0, 0, 0, 0, 0, INFINITY) == 0.0);
}

/* Step applies exactly the motor-model torque at the right dof, and reports it as tau_est. */
static void test_step_uses_envelope(void **st) {
    (void)st;
    pks_config_t cfg;
    pks_config_default(&cfg);
    cfg.settle_ticks = 0;
    char err[256];
    pks_sim_t *s = pks_create(&cfg, err, sizeof err);
    assert_non_null(s);
    pk_low_cmd_t cmd;
    memset(&cmd, 0, sizeof cmd);
    for (int i = 0; i < PK_NUM_JOINTS; ++i) cmd.tau_ff[i] = 100.0f;  /* far beyond tau_max */
    pks_step(s, &cmd);
    pks_truth_t gt;
    pks_truth(s, &gt);
    pk_low_state_t ls;
    pks_low_state(s, &ls);
    const pk_robot_t *rb = pks_robot(s);
    for (int i = 0; i < PK_NUM_JOINTS; ++i) {
        assert_true(gt.tau[i] <= rb->tau_max[i % 3] + EPS);
        assert_true(fabs(gt.tau[i] + gt.tau_clip[i] - 100.0) < 1e-9);
        assert_true(fabsf(ls.tau_est[i] - (float)gt.tau[i]) < 1e-5f);
    }
    pks_destroy(s);
}

static const char *kLeg[4] = {"FR", "FL", "RR", "RL"};
static const char *kJt[3] = {"hip", "thigh", "calf"};

/* In the air (no contacts), a torque on pronk joint i changes the velocity of MuJoCo joint
 * <leg>_<type>_joint most, and the other legs barely. */
static void test_joint_order(void **st) {
    (void)st;
    pks_config_t cfg;
    pks_config_default(&cfg);
    cfg.settle_ticks = 0;
    char err[256];
    pks_sim_t *s = pks_create(&cfg, err, sizeof err);
    assert_non_null(s);
    const mjModel *m = pks_mj_model(s);
    mjData *d = pks_mj_data(s);
    for (int i = 0; i < PK_NUM_JOINTS; ++i) {
        char name[64];
        snprintf(name, sizeof name, "%s_%s_joint", kLeg[i / 3], kJt[i % 3]);
        int jid = mj_name2id(m, mjOBJ_JOINT, name);
        assert_true(jid >= 0);
        assert_int_equal(m->jnt_qposadr[jid], 7 + i);  /* pronk order = qpos order after the free joint */
        assert_int_equal(m->jnt_dofadr[jid], 6 + i);
    }
    double base[PK_NUM_JOINTS];
    for (int i = -1; i < PK_NUM_JOINTS; ++i) {
        pks_reset(s);
        d->qpos[2] += 1.0;  /* lift 1 m: free flight */
        mj_forward(m, d);
        pk_low_cmd_t cmd;
        memset(&cmd, 0, sizeof cmd);
        if (i >= 0) cmd.tau_ff[i] = 2.0f;
        pks_step(s, &cmd);
        pk_low_state_t ls;
        pks_low_state(s, &ls);
        if (i < 0) {
            for (int j = 0; j < PK_NUM_JOINTS; ++j) base[j] = ls.dq[j];
            continue;
        }
        assert_true(d->qfrc_applied[6 + i] == 2.0);
        int best = 0;
        double own = 0, other_leg = 0;
        for (int j = 0; j < PK_NUM_JOINTS; ++j) {
            double dd = fabs(ls.dq[j] - base[j]);
            if (dd > fabs(ls.dq[best] - base[best])) best = j;
            if (j == i) own = dd;
            if (j / 3 != i / 3 && dd > other_leg) other_leg = dd;
        }
        assert_int_equal(best, i);
        assert_true(own > 1e-3);
        assert_true(other_leg < 0.25 * own);  /* measured <= 0.21 (hip roll couples via the trunk) */
    }
    pks_destroy(s);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_envelope),
        cmocka_unit_test(test_pd_inside_envelope),
        cmocka_unit_test(test_clipping),
        cmocka_unit_test(test_step_uses_envelope),
        cmocka_unit_test(test_joint_order),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
