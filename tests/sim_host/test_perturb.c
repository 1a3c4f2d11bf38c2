/* test_perturb - the sim core's robot that is not the model (pks_perturb_t, pks_sim.h): every
 * field changes a deterministic quantity of the standing robot the way its physics says, the
 * nominal table matches the compiled model (so nominal = untouched), an explicitly nominal
 * perturbation runs bit-identically to the default configuration, and values out of range are
 * refused with a message naming the field. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>
#include <mujoco/mujoco.h>
#include "pks_sim.h"

#define SETTLE     1000 /* standing ticks before a measurement */
#define G          9.81 /* [m/s^2] */
#define STAND_KP   50.0f
#define STAND_KD   1.5f
#define PUSH_G     0.45   /* the push of the friction test [x weight]: above 0.4, below 0.8 */
#define PUSH_TICKS 300    /* its duration [ticks] */
#define PUSH_KP    150.0f /* the stand PD holding the legs meanwhile [N m/rad] */
#define PUSH_KD    4.5f   /* [N m s/rad] */
#define SLID_RATIO 1.5    /* the feet slide at least this much farther at 0.4 than at 0.8 */

enum { FR, FL, RR, RL };

static pks_sim_t *make_p(const pks_perturb_t *p, int settle) {
    pks_config_t cfg;
    char err[512];
    pks_config_default(&cfg);
    if (p) cfg.perturb = *p;
    cfg.settle_ticks = settle;
    pks_sim_t *s = pks_create(&cfg, err, sizeof err);
    if (!s) fail_msg("pks_create: %s", err);
    return s;
}

/* One field set, the others nominal. */
static pks_sim_t *make1(const char *name, double v, int settle) {
    pks_perturb_t p;
    pks_perturb_default(&p);
    for (int i = 0; i < pks_perturb_count(); ++i)
        if (!strcmp(pks_perturb_name(i), name)) *pks_perturb_field(&p, i) = v;
    return make_p(&p, settle);
}

static void near(double a, double b, double tol, const char *what) {
    if (fabs(a - b) > tol) fail_msg("%s: %.7g vs %.7g (tol %.1g)", what, a, b, tol);
}

static double sum_fn(const pk_low_state_t *ls) {
    return (double)ls->foot_force[FR] + ls->foot_force[FL] + ls->foot_force[RR] + ls->foot_force[RL];
}

static void standing(pks_sim_t *s, pk_low_state_t *ls, pks_truth_t *gt) {
    pks_low_state(s, ls);
    pks_truth(s, gt);
}

/* Mass x 1.2 / 0.8: the standing feet carry 1.2 / 0.8 x the weight. */
static void test_mass(void **st) {
    (void)st;
    const double scale[2] = {0.8, 1.2};
    pk_low_state_t l0, l1;
    pks_truth_t g;
    pks_sim_t *s0 = make_p(NULL, SETTLE);
    const double m0 = mj_getTotalmass(pks_mj_model(s0));
    standing(s0, &l0, &g);
    near(sum_fn(&l0), m0 * G, 0.01 * m0 * G, "nominal weight on the feet");
    for (int k = 0; k < 2; ++k) {
        pks_sim_t *s = make1("mass_scale", scale[k], SETTLE);
        near(mj_getTotalmass(pks_mj_model(s)), scale[k] * m0, 1e-9, "total mass");
        standing(s, &l1, &g);
        near(sum_fn(&l1) / sum_fn(&l0), scale[k], 0.01, "foot forces / nominal");
        pks_destroy(s);
    }
    pks_destroy(s0);
}

/* The whole-robot CoM moves by (com_x, com_y) in the trunk frame (same pose at tick 0), and the
 * standing load moves toward the front / left feet. */
static void test_com(void **st) {
    (void)st;
    const char *name[2] = {"com_x", "com_y"};
    pk_low_state_t l0, l1;
    pks_truth_t g0, g1;
    pks_sim_t *s0 = make_p(NULL, 0), *a0 = make_p(NULL, SETTLE);
    pks_truth(s0, &g0);
    standing(a0, &l0, &g0);
    pks_truth(s0, &g0);
    for (int k = 0; k < 2; ++k) {
        for (int sign = -1; sign <= 1; sign += 2) {
            const double d = 0.02 * sign;
            pks_sim_t *s = make1(name[k], d, 0), *a = make1(name[k], d, SETTLE);
            pks_truth(s, &g1);
            near(g1.com_pos[k] - g0.com_pos[k], d, 1e-3 * 0.02, "whole-robot CoM shift");
            near(g1.com_pos[1 - k] - g0.com_pos[1 - k], 0.0, 1e-3 * 0.02, "the other axis");
            standing(a, &l1, &g1);
            const int lead0 = k == 0 ? FR : FL, lead1 = k == 0 ? FL : RL;  /* front / left feet */
            const double share0 = (l0.foot_force[lead0] + l0.foot_force[lead1]) / sum_fn(&l0);
            const double share1 = (l1.foot_force[lead0] + l1.foot_force[lead1]) / sum_fn(&l1);
            if (!((share1 - share0) * sign > 0.02))
                fail_msg("%s %+.2f: front/left share %.4f -> %.4f", name[k], d, share0, share1);
            pks_destroy(s);
            pks_destroy(a);
        }
    }
    pks_destroy(s0);
    pks_destroy(a0);
}

/* A horizontal push of PUSH_G x the weight on the trunk of the standing robot: its feet slide
 * (their mean travel) when the friction is below that; above, only MuJoCo's soft-contact creep
 * moves them, less the higher the friction. */
static double pushed(pks_sim_t *s) {
    pk_low_cmd_t cmd;
    pks_truth_t a, b;
    mjData *d = pks_mj_data(s);
    const mjModel *m = pks_mj_model(s);
    const int trunk = mj_name2id(m, mjOBJ_BODY, "trunk");
    pks_truth(s, &a);
    pks_stand_cmd(pks_robot(s), PUSH_KP, PUSH_KD, &cmd);
    for (int k = 0; k < SETTLE; ++k) pks_step(s, &cmd);
    pks_truth(s, &a);
    d->xfrc_applied[6 * trunk] = PUSH_G * mj_getTotalmass(m) * G;
    for (int k = 0; k < PUSH_TICKS; ++k) pks_step(s, &cmd);
    d->xfrc_applied[6 * trunk] = 0.0;
    pks_truth(s, &b);
    double dx = 0.0;  /* mean foot travel */
    for (int l = 0; l < 4; ++l) dx += 0.25 * (b.foot_pos[l][0] - a.foot_pos[l][0]);
    return dx;
}

static void test_friction(void **st) {
    (void)st;
    const double mu[3] = {0.4, 0.8, 1.0};
    double dx[3];
    for (int k = 0; k < 3; ++k) {
        pks_sim_t *s = make1("friction", mu[k], SETTLE);
        const mjData *dd = pks_mj_data(s);
        assert_true(dd->ncon >= 4);
        for (int c = 0; c < dd->ncon; ++c) near(dd->contact[c].friction[0], mu[k], 1e-12, "contact friction");
        dx[k] = pushed(s);
        pks_destroy(s);
    }
    if (!(dx[0] > SLID_RATIO * dx[1] && dx[1] > dx[2] && dx[2] > 0.0))
        fail_msg("pushed %.4f / %.4f / %.4f m at friction 0.4 / 0.8 / 1.0", dx[0], dx[1], dx[2]);
}

/* A saturating feed-forward at rest: the applied torque is the torque limit x motor_scale. */
static void test_motor(void **st) {
    (void)st;
    const double scale[2] = {0.9, 1.1};
    pk_low_cmd_t cmd;
    pks_truth_t g0, g1;
    pks_sim_t *s0 = make_p(NULL, SETTLE);
    pks_stand_cmd(pks_robot(s0), 0.0f, 0.0f, &cmd);
    for (int j = 0; j < PK_NUM_JOINTS; ++j) cmd.tau_ff[j] = 1000.0f;
    pks_step(s0, &cmd);
    pks_truth(s0, &g0);
    for (int k = 0; k < 2; ++k) {
        pks_sim_t *s = make1("motor_scale", scale[k], SETTLE);
        near(pks_robot(s)->tau_max[2], scale[k] * pks_robot(s0)->tau_max[2], 1e-5, "calf torque limit");
        pks_step(s, &cmd);
        pks_truth(s, &g1);
        for (int j = 0; j < PK_NUM_JOINTS; ++j) near(g1.tau[j] / g0.tau[j], scale[k], 1e-6, "applied / nominal");
        pks_destroy(s);
    }
    pks_destroy(s0);
}

/* Softer contact (longer time constant), deeper standing feet. */
static double sink(pks_sim_t *s) {
    pks_truth_t g;
    pks_truth(s, &g);
    double z = 0.0;
    for (int l = 0; l < 4; ++l) z += pks_robot(s)->foot_radius - g.foot_pos[l][2];
    return 0.25 * z;
}

static void test_contact(void **st) {
    (void)st;
    double r[3];
    pks_sim_t *s0 = make_p(NULL, 0);
    const mjModel *m = pks_mj_model(s0);
    pks_perturb_t nom;
    pks_perturb_default(&nom);
    for (int gi = 0; gi < m->ngeom; ++gi)   /* the table's nominal is the model's own */
        near(m->geom_solref[mjNREF * gi], nom.contact_tc, 0.0, "model solref vs nominal contact_tc");
    pks_destroy(s0);
    const double tc[3] = {0.005, 0.01, 0.02};
    for (int k = 0; k < 3; ++k) {
        pks_sim_t *s = make1("contact_tc", tc[k], SETTLE);
        r[k] = sink(s);
        pks_destroy(s);
    }
    if (!(r[0] < r[1] && r[1] < r[2] && r[2] > 1.5 * r[1]))
        fail_msg("feet sink %.5f / %.5f / %.5f m at 5 / 10 / 20 ms", r[0], r[1], r[2]);
}

/* The IMU of the robot standing on the slope reads the tilt, its accelerometer the downhill
 * gravity component, and the downhill feet carry more. */
static void test_slope(void **st) {
    (void)st;
    const double a = 0.08;
    pk_low_state_t ls;
    pks_truth_t gt;
    for (int axis = 0; axis < 2; ++axis) {
        pks_sim_t *s = make1(axis == 0 ? "slope_x" : "slope_y", a, SETTLE);
        standing(s, &ls, &gt);
        const double w = ls.quat[0], x = ls.quat[1], y = ls.quat[2], z = ls.quat[3];
        const double roll = atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y));
        const double pitch = asin(2 * (w * y - z * x));
        const double up = sum_fn(&ls) > 0 ? (axis == 0 ? ls.foot_force[FL] + ls.foot_force[RL]
                                                      : ls.foot_force[RR] + ls.foot_force[RL])
                                          : 0;
        /* slope_x > 0: the +y (left) side up; slope_y > 0: the -x (rear) side up */
        if (axis == 0) {
            near(roll, a, 0.01, "IMU roll on slope_x");
            near(ls.accel[1], G * sin(a), 0.1, "accel y (uphill +y)");
        } else {
            near(pitch, a, 0.03, "IMU pitch on slope_y");
            near(ls.accel[0], -G * sin(a), 0.1, "accel x (uphill -x)");
        }
        if (!(up / sum_fn(&ls) < 0.45)) fail_msg("slope %d: uphill feet carry %.3f of the weight", axis, up / sum_fn(&ls));
        assert_int_equal(gt.nonfoot_contact, 0);
        pks_destroy(s);
    }
}

/* Every field explicitly at its nominal value: bit-identical to the default configuration. */
static void test_nominal(void **st) {
    (void)st;
    pks_perturb_t p;
    for (int i = 0; i < pks_perturb_count(); ++i) {
        double r[3];
        assert_int_equal(pks_perturb_range(i, r), 0);
        *pks_perturb_field(&p, i) = r[0];
    }
    pks_sim_t *a = make_p(NULL, 500), *b = make_p(&p, 500);
    pk_low_cmd_t cmd;
    pks_stand_cmd(pks_robot(a), STAND_KP, STAND_KD, &cmd);
    for (int k = 0; k < 300; ++k) {
        pk_low_state_t la, lb;
        pks_truth_t ga, gb;
        cmd.tau_ff[1] = (float)(3.0 * sin(0.02 * k));
        pks_step(a, &cmd);
        pks_step(b, &cmd);
        standing(a, &la, &ga);
        standing(b, &lb, &gb);
        assert_memory_equal(&la, &lb, sizeof la);
        assert_memory_equal(&ga, &gb, sizeof ga);
    }
    assert_memory_equal(pks_robot(a), pks_robot(b), sizeof(pk_robot_t));
    pks_destroy(a);
    pks_destroy(b);
}

/* Out of range (both ends, NaN), and the ends themselves. */
static void test_errors(void **st) {
    (void)st;
    char err[256];
    for (int i = 0; i < pks_perturb_count(); ++i) {
        double r[3];
        pks_perturb_range(i, r);
        const double bad[3] = {r[1] - 1e-6, r[2] + 1e-6, NAN};
        for (int k = 0; k < 3; ++k) {
            pks_config_t cfg;
            pks_config_default(&cfg);
            *pks_perturb_field(&cfg.perturb, i) = bad[k];
            err[0] = '\0';
            assert_int_equal(pks_perturb_check(&cfg.perturb, err, sizeof err), -1);
            assert_null(pks_create(&cfg, err, sizeof err));
            if (!strstr(err, pks_perturb_name(i))) fail_msg("error does not name %s: %s", pks_perturb_name(i), err);
        }
        for (int k = 1; k < 3; ++k) {
            pks_perturb_t p;
            pks_perturb_default(&p);
            *pks_perturb_field(&p, i) = r[k];
            assert_int_equal(pks_perturb_check(&p, err, sizeof err), 0);
        }
    }
    assert_null(pks_perturb_name(pks_perturb_count()));
    assert_null(pks_perturb_field(NULL, -1));
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_mass),    cmocka_unit_test(test_com),   cmocka_unit_test(test_friction),
        cmocka_unit_test(test_motor),   cmocka_unit_test(test_contact), cmocka_unit_test(test_slope),
        cmocka_unit_test(test_nominal), cmocka_unit_test(test_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
