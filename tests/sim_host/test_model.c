/* test_model - the MJCF models against the facts file and the firmware's pk_robot_t structs:
 * total mass, kinematics, joint limits, CoM offset and stand height at q_stand, foot placement,
 * scenes, contact forces at rest, determinism (same config -> bit-identical), reset. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>
#include <mujoco/mujoco.h>
#include "pks_sim.h"

static const char *kLeg[4] = {"FR", "FL", "RR", "RL"};

static pks_sim_t *make(const char *robot, int settle) {
    pks_config_t cfg;
    pks_config_default(&cfg);
    cfg.robot = robot;
    cfg.settle_ticks = settle;
    char err[512];
    pks_sim_t *s = pks_create(&cfg, err, sizeof err);
    if (!s) fail_msg("pks_create: %s", err);
    return s;
}

static void near(double a, double b, double tol, const char *what) {
    if (fabs(a - b) > tol) fail_msg("%s: %.7g vs %.7g (tol %.1g)", what, a, b, tol);
}

static void check_robot(const char *robot, double mass_facts) {
    pks_sim_t *s = make(robot, 0);
    const mjModel *m = pks_mj_model(s);
    const pk_robot_t *rb = pks_robot(s);
    near(mj_getTotalmass(m), mass_facts, 1e-3, "total mass vs facts");
    near(mj_getTotalmass(m), rb->mass, 1e-3, "total mass vs pk_robot_t");
    char n[64];
    for (int l = 0; l < 4; ++l) {
        double side = (l == 1 || l == 3) ? 1.0 : -1.0;
        snprintf(n, sizeof n, "%s_hip", kLeg[l]);
        int b = mj_name2id(m, mjOBJ_BODY, n);
        assert_true(b >= 0);
        for (int a = 0; a < 3; ++a) near(m->body_pos[3 * b + a], rb->hip_pos[l][a], 1e-6, "hip position");
        snprintf(n, sizeof n, "%s_thigh", kLeg[l]);
        b = mj_name2id(m, mjOBJ_BODY, n);
        near(m->body_pos[3 * b + 1], side * rb->hip_offset, 1e-6, "hip offset");
        snprintf(n, sizeof n, "%s_calf", kLeg[l]);
        b = mj_name2id(m, mjOBJ_BODY, n);
        near(m->body_pos[3 * b + 2], -rb->thigh_len, 1e-6, "thigh length");
        snprintf(n, sizeof n, "%s_foot", kLeg[l]);
        int g = mj_name2id(m, mjOBJ_GEOM, n);
        near(m->geom_pos[3 * g + 2], -rb->calf_len, 1e-6, "calf length");
        near(m->geom_size[3 * g], rb->foot_radius, 1e-6, "foot radius");
        near(m->geom_friction[3 * g], 0.8, 1e-12, "foot friction");
        assert_int_equal(m->geom_condim[g], 3);
        for (int j = 0; j < 3; ++j) {
            int jid = m->dof_jntid[6 + 3 * l + j];
            assert_true(m->jnt_limited[jid]);
            near(m->jnt_range[2 * jid], rb->q_min[j], 1e-6, "joint lower limit");
            near(m->jnt_range[2 * jid + 1], rb->q_max[j], 1e-6, "joint upper limit");
            near(m->dof_armature[6 + 3 * l + j], 0.01, 1e-12, "armature");
        }
    }
    near(m->opt.timestep, 0.001, 1e-15, "timestep");
    assert_int_equal(m->opt.integrator, mjINT_EULER);
    assert_int_equal(m->opt.cone, mjCONE_PYRAMIDAL);

    /* create places the stand pose with all four feet on the ground */
    pks_truth_t gt;
    pks_truth(s, &gt);
    for (int l = 0; l < 4; ++l) near(gt.foot_pos[l][2], rb->foot_radius, 2e-4, "foot on the ground");
    near(gt.base_pos[2], rb->stand_height, 1e-3, "stand_height (base origin over the support at q_stand)");
    /* CoM in the base frame at q_stand: R^T (com - base) */
    double R[9], dcom[3], cb[3];
    mju_quat2Mat(R, gt.base_quat);
    for (int a = 0; a < 3; ++a) dcom[a] = gt.com_pos[a] - gt.base_pos[a];
    mju_mulMatTVec(cb, R, dcom, 3, 3);
    print_message("%s: mass %.6f, CoM in base frame at q_stand (%.4f, %.4f, %.4f), stand height %.4f\n", robot,
                  mj_getTotalmass(m), cb[0], cb[1], cb[2], gt.base_pos[2]);
    for (int a = 0; a < 3; ++a) near(cb[a], rb->com_offset[a], 5e-3, "com_offset");
    pks_destroy(s);
}

static void test_go1(void **st) { (void)st; check_robot("go1", 13.0994); }
static void test_aliengo(void **st) { (void)st; check_robot("aliengo", 24.936); }

/* After settling the feet carry the weight, nothing else touches, the IMU reads +g. */
static void test_rest(void **st) {
    (void)st;
    pks_sim_t *s = make("go1", 1000);
    pk_low_state_t ls;
    pks_truth_t gt;
    pks_low_state(s, &ls);
    pks_truth(s, &gt);
    double mg = mj_getTotalmass(pks_mj_model(s)) * 9.81, fn = 0, fz = 0;
    for (int l = 0; l < 4; ++l) {
        fn += ls.foot_force[l];
        fz += gt.foot_force[l][2];
        assert_true(ls.foot_force[l] > 10.0f);
    }
    near(fn, mg, 0.01 * mg, "sum of foot normal forces");
    near(fz, mg, 0.01 * mg, "sum of foot force z (world)");
    assert_int_equal(gt.nonfoot_contact, 0);
    near(ls.accel[2], 9.81, 0.05, "accelerometer z at rest");
    near(ls.quat[0], 1.0, 1e-3, "quat w");
    assert_int_equal(ls.tick, 0);
    pks_destroy(s);
}

static void run(pks_sim_t *s, int n, pks_truth_t *gt, pk_low_state_t *ls) {
    pk_low_cmd_t cmd;
    pks_stand_cmd(pks_robot(s), 50.0f, 1.5f, &cmd);
    for (int k = 0; k < n; ++k) {
        cmd.tau_ff[2] = (float)(2.0 * sin(0.01 * k));  /* some excitation */
        pks_step(s, &cmd);
    }
    pks_truth(s, gt);
    pks_low_state(s, ls);
}

static void test_determinism_and_reset(void **st) {
    (void)st;
    pks_config_t cfg;
    pks_config_default(&cfg);
    cfg.imu_noise = 0.01;
    cfg.seed = 7;
    char err[256];
    pks_sim_t *a = pks_create(&cfg, err, sizeof err), *b = pks_create(&cfg, err, sizeof err);
    assert_non_null(a);
    assert_non_null(b);
    pks_truth_t ga, gb;
    pk_low_state_t la, lb;
    run(a, 700, &ga, &la);
    run(b, 700, &gb, &lb);
    assert_memory_equal(&ga, &gb, sizeof ga);
    assert_memory_equal(&la, &lb, sizeof la);
    pks_reset(a);
    assert_int_equal(pks_tick(a), 0);
    run(a, 700, &ga, &la);
    assert_memory_equal(&ga, &gb, sizeof ga);
    assert_memory_equal(&la, &lb, sizeof la);
    /* noise is on, and a different seed changes it */
    pks_destroy(b);
    cfg.seed = 8;
    b = pks_create(&cfg, err, sizeof err);
    run(b, 700, &gb, &lb);
    assert_true(memcmp(lb.gyro, la.gyro, sizeof la.gyro) != 0);
    pks_destroy(a);
    pks_destroy(b);
}

/* Contact stiffness (gen_mjcf.py: solref 0.01 s): the standing robot dropped from 0.25 m
 * above its stance lands with its feet sunk at most 12 mm into the ground (the MuJoCo default
 * 0.02 s lets them sink ~2 cm on hard landings and the calf capsule touch the ground), and
 * not less than 1 mm (a contact that stiff would be a different model). */
static void test_drop_penetration(void **st) {
    (void)st;
    const char *robots[2] = {"go1", "aliengo"};
    for (int r = 0; r < 2; ++r) {
        pks_sim_t *s = make(robots[r], 500);
        const pk_robot_t *rb = pks_robot(s);
        mjData *d = pks_mj_data(s);
        d->qpos[2] += 0.25;                           /* free joint: base z */
        mj_forward(pks_mj_model(s), d);
        pk_low_cmd_t cmd;
        pks_stand_cmd(rb, rb->gain_stand.kp, rb->gain_stand.kd, &cmd);
        pks_truth_t gt;
        double deepest = 0.0;
        for (int k = 0; k < 600; ++k) {
            pks_step(s, &cmd);
            pks_truth(s, &gt);
            for (int l = 0; l < 4; ++l) {
                double pen = rb->foot_radius - gt.foot_pos[l][2];
                if (pen > deepest) deepest = pen;
            }
        }
        printf("%s: peak foot penetration %.4f m after a 0.25 m drop\n", robots[r], deepest);
        if (deepest > 0.012 || deepest < 0.001)
            fail_msg("%s: peak foot penetration %.4f m after a 0.25 m drop", robots[r], deepest);
        assert_int_equal(gt.nonfoot_contact, 0);
        pks_destroy(s);
    }
}

static void test_scenes(void **st) {
    (void)st;
    pks_config_t cfg;
    pks_config_default(&cfg);
    char err[256];
    /* down jump start: robot stands on a 0.3 m box */
    cfg.scene = PKS_SCENE_START_PLATFORM;
    cfg.platform_h = 0.3;
    cfg.init_yaw = 0.5;
    pks_sim_t *s = pks_create(&cfg, err, sizeof err);
    assert_non_null(s);
    near(pks_support_height(s), 0.3, 1e-12, "support height");
    pks_truth_t gt;
    pks_truth(s, &gt);
    for (int l = 0; l < 4; ++l) assert_true(gt.foot_pos[l][2] > 0.3);
    assert_true(gt.base_pos[2] > 0.3 + 0.25);
    near(2.0 * atan2(gt.base_quat[3], gt.base_quat[0]), 0.5, 0.03, "initial yaw");
    assert_int_equal(gt.nonfoot_contact, 0);
    int g = mj_name2id(pks_mj_model(s), mjOBJ_GEOM, "platform");
    assert_true(g >= 0);
    pks_destroy(s);
    /* up jump target: a box at (1, 0.2), robot on the ground */
    cfg.scene = PKS_SCENE_LAND_PLATFORM;
    cfg.init_yaw = 0;
    cfg.platform_h = 0.2;
    cfg.platform_xy[0] = 1.0;
    cfg.platform_xy[1] = 0.2;
    cfg.platform_yaw = 0.3;
    s = pks_create(&cfg, err, sizeof err);
    assert_non_null(s);
    const mjModel *m = pks_mj_model(s);
    g = mj_name2id(m, mjOBJ_GEOM, "platform");
    assert_true(g >= 0);
    near(m->geom_pos[3 * g], 1.0, 1e-9, "platform x");
    near(m->geom_pos[3 * g + 1], 0.2, 1e-9, "platform y");
    near(m->geom_pos[3 * g + 2] + m->geom_size[3 * g + 2], 0.2, 1e-9, "platform top");
    near(m->geom_size[3 * g], 0.5, 1e-9, "platform half size x (default 1 m)");
    pks_truth(s, &gt);
    near(pks_support_height(s), 0.0, 1e-12, "support height on the ground");
    pks_destroy(s);
}

static void test_errors(void **st) {
    (void)st;
    pks_config_t cfg;
    pks_config_default(&cfg);
    char err[256] = "";
    cfg.model_dir = "/nonexistent";
    assert_null(pks_create(&cfg, err, sizeof err));
    assert_non_null(strstr(err, "cannot open"));
    cfg.model_dir = NULL;
    cfg.robot = "a1";
    assert_null(pks_create(&cfg, err, sizeof err));
    assert_non_null(strstr(err, "unknown robot"));
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_go1),
        cmocka_unit_test(test_aliengo),
        cmocka_unit_test(test_rest),
        cmocka_unit_test(test_determinism_and_reset),
        cmocka_unit_test(test_drop_penetration),
        cmocka_unit_test(test_scenes),
        cmocka_unit_test(test_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
