/* test_scene.c - cmocka tests of the static step scenes (train/env/pke_scene.c).
 *
 * The invariant checked on every feasible platform target: seen from the box that the scene
 * builder places, the four foot spheres of the standing pose at the start and at the target
 * lie on the right sides of the box's near edge, each at least PKE_EDGE_MARGIN clear of it
 * (up jumps: start on the ground, landing on the box; down jumps the other way round).  Foot
 * positions are recomputed here from pk_kin_fk, independently of the builder's own loops. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "pke_scene.h"
#include "pronk/pk_kin.h"

#define N_RANDOM 4000

static uint32_t lcg(uint32_t *s) { *s = *s * 1664525u + 1013904223u; return *s >> 8; }
static double uni(uint32_t *s, double lo, double hi) { return lo + (hi - lo) * (lcg(s) / 16777216.0); }

/* Base-frame point b of a standing robot, in the start heading frame for a robot whose CoM
 * is at (ox, oy), yawed. */
static void to_start(const pk_robot_t *rb, const float b[3], double yaw, double ox, double oy, double out[2])
{
    double x = b[0] - rb->com_offset[0], y = b[1] - rb->com_offset[1];
    out[0] = ox + cos(yaw) * x - sin(yaw) * y;
    out[1] = oy + sin(yaw) * x + cos(yaw) * y;
}

/* Discs the edge must keep clear, sampled independently of the builder: the foot spheres,
 * and, for a robot on the ground beside a box h high (h > 0), the thigh housing when it
 * reaches below h and N_LINK points along each thigh and calf whose capsule surface does. */
#define N_LINK 200
#define MAX_DISCS (PK_NUM_LEGS * (2 + 2 * (N_LINK + 1)))
typedef struct { int n; double p[MAX_DISCS][3]; } discs_t;

static void discs(const pk_robot_t *rb, double yaw, double ox, double oy, double h, discs_t *d)
{
    int leg, seg, k;
    d->n = 0;
    for (leg = 0; leg < PK_NUM_LEGS; ++leg) {
        const float *q = &rb->q_stand[3 * leg];
        float pt[3][3];
        pk_kin_thigh_joint(rb, leg, q[0], pt[0]);
        pk_kin_knee(rb, leg, q, pt[1]);
        pk_kin_fk(rb, leg, q, pt[2]);
        to_start(rb, pt[2], yaw, ox, oy, d->p[d->n]);
        d->p[d->n++][2] = rb->foot_radius;
        if (h <= 0.0) continue;
        if (rb->stand_height + pt[0][2] - rb->housing_radius < h) {
            to_start(rb, pt[0], yaw, ox, oy, d->p[d->n]);
            d->p[d->n++][2] = rb->housing_radius;
        }
        for (seg = 0; seg < 2; ++seg)
            for (k = 0; k <= N_LINK; ++k) {
                float c[3];
                int j;
                for (j = 0; j < 3; ++j)
                    c[j] = pt[seg][j] + (float)k / N_LINK * (pt[seg + 1][j] - pt[seg][j]);
                if (rb->stand_height + c[2] - PKE_LINK_RADIUS >= h) continue;
                to_start(rb, c, yaw, ox, oy, d->p[d->n]);
                d->p[d->n++][2] = PKE_LINK_RADIUS;
            }
    }
}

/* The start (pose 0) and landing (pose 1) disc sets of target t: the robot on the ground
 * (start of an up jump, landing of a down jump) has the box beside it. */
static void pose_discs(const pk_robot_t *rb, const float t[6], int pose, discs_t *d)
{
    if (pose == 0) discs(rb, 0.0, 0.0, 0.0, t[2] > 0 ? t[2] : 0.0, d);
    else discs(rb, t[5], t[0], t[1], t[2] < 0 ? -t[2] : 0.0, d);
}

/* Signed distance of a point along the box normal from the box centre, and |lateral|
 * position in the box frame. */
static void box_frame(const pke_scene_t *sc, const double f[2], double *along, double *across)
{
    double dx = f[0] - sc->xy[0], dy = f[1] - sc->xy[1];
    *along = cos(sc->yaw) * dx + sin(sc->yaw) * dy;
    *across = -sin(sc->yaw) * dx + cos(sc->yaw) * dy;
}

/* Room between the two disc sets across an edge square to the unit direction n (the edge a
 * builder that only looks along one direction would use). */
static double gap_along(const pk_robot_t *rb, const float t[6], double nx, double ny)
{
    static discs_t d0, d1;
    double hi0 = -1e9, lo1 = 1e9;
    int i;
    pose_discs(rb, t, 0, &d0);
    pose_discs(rb, t, 1, &d1);
    for (i = 0; i < d0.n; ++i) hi0 = fmax(hi0, d0.p[i][0] * nx + d0.p[i][1] * ny + d0.p[i][2]);
    for (i = 0; i < d1.n; ++i) lo1 = fmin(lo1, d1.p[i][0] * nx + d1.p[i][1] * ny - d1.p[i][2]);
    return lo1 - hi0;
}

static void check_sides(const pk_robot_t *rb, const float t[6], const pke_scene_t *sc)
{
    static discs_t d;
    const double half = 0.5 * sc->size[0], m = PKE_EDGE_MARGIN - 1e-6;
    double along, across;
    int i, pose;
    for (pose = 0; pose < 2; ++pose) {          /* 0 start, 1 landing */
        int on_box = (sc->scene == 2) ? pose == 1 : pose == 0;
        pose_discs(rb, t, pose, &d);
        for (i = 0; i < d.n; ++i) {
            const double r = d.p[i][2];
            box_frame(sc, d.p[i], &along, &across);
            if (on_box) {
                /* up: clear of the near edge (-half); down: clear of the far edge (+half) */
                double in = (sc->scene == 2) ? along + half : half - along;
                assert_true(in - r >= m);
                assert_true(fabs(across) + r <= 0.5 * sc->size[1]);
            } else {
                double out = (sc->scene == 2) ? -half - along : along - half;
                assert_true(out - r >= m);
            }
        }
    }
}

static void test_flat_always_feasible(void **st)
{
    pke_scene_t sc;
    const float t[6] = {0.0f, 0.0f, 0.01f, 0.0f, 0.0f, 0.3f};
    (void)st;
    assert_int_equal(pke_scene_for_target(&pk_robot_go1, t, &sc), 1);
    assert_int_equal(sc.scene, 0);
}

static void test_in_place_step_infeasible(void **st)
{
    pke_scene_t sc;
    const float up[6] = {0.0f, 0.0f, 0.2f, 0.0f, 0.0f, 0.0f};
    const float near_up[6] = {0.2f, 0.1f, 0.2f, 0.0f, 0.0f, 0.0f};
    (void)st;
    assert_int_equal(pke_scene_for_target(&pk_robot_go1, up, &sc), 0);
    assert_int_equal(pke_scene_for_target(&pk_robot_go1, near_up, &sc), 0);
    assert_true(sc.gap < 0.0);
}

/* Every feasible random target puts the feet on the right sides; the builder's edge leaves at
 * least as much room as an edge square to the jump direction or to either body axis. */
static void test_random_targets_feet_clear_of_edge(void **st)
{
    uint32_t s = 12345u;
    int i, feasible = 0, up = 0, down = 0;
    const pk_robot_t *robots[2] = {&pk_robot_go1, &pk_robot_aliengo};
    (void)st;
    for (i = 0; i < N_RANDOM; ++i) {
        const pk_robot_t *rb = robots[i & 1];
        pke_scene_t sc;
        float t[6] = {0};
        double d, best_simple;
        t[0] = (float)uni(&s, -0.6, 1.2);
        t[1] = (float)uni(&s, -0.6, 0.6);
        t[2] = (float)uni(&s, -0.4, 0.4);
        t[5] = (float)uni(&s, -1.5707963, 1.5707963);
        if (fabs(t[2]) < PKE_FLAT_DZ) continue;
        d = sqrt((double)t[0] * t[0] + (double)t[1] * t[1]);
        best_simple = fmax(gap_along(rb, t, t[0] / d, t[1] / d),
                           fmax(gap_along(rb, t, t[0] > 0 ? 1.0 : -1.0, 0.0),
                                gap_along(rb, t, 0.0, t[1] > 0 ? 1.0 : -1.0)));
        if (pke_scene_for_target(rb, t, &sc)) {
            ++feasible;
            if (sc.scene == 2) ++up; else ++down;
            assert_true(sc.scene == 1 || sc.scene == 2);
            assert_true(fabs(sc.h - fabs(t[2])) < 1e-6);
            check_sides(rb, t, &sc);
        }
        /* the sampled links hold a subset of the builder's clipped ones: 2 mm for the sampling */
        assert_true(sc.gap + 2.0 * PKE_EDGE_MARGIN >= best_simple - 2e-3);
    }
    /* the region holds both kinds (a builder that never says yes would pass the loop) */
    assert_true(up > 50);
    assert_true(down > 50);
    assert_true(feasible > 200);
}

/* A diagonal step that an edge square to the jump direction cannot separate (its room there
 * is below two margins) but one along the robot's side can. */
static void test_diagonal_step_uses_side_edge(void **st)
{
    pke_scene_t sc;
    const float t[6] = {0.2f, 0.47f, 0.15f, 0.0f, 0.0f, 0.0f};
    double d = sqrt(0.2 * 0.2 + 0.47 * 0.47);
    (void)st;
    assert_true(gap_along(&pk_robot_go1, t, 0.2 / d, 0.47 / d) < 2.0 * PKE_EDGE_MARGIN);
    assert_int_equal(pke_scene_for_target(&pk_robot_go1, t, &sc), 1);
    assert_int_equal(sc.scene, 2);
    assert_true(fabs(sc.yaw - 1.5707963) < 0.05);   /* edge along x: normal to the left */
    check_sides(&pk_robot_go1, t, &sc);
}

/* The Go1's knees point back (~10 cm behind the rear feet, ~0.2 m up): a step up behind the
 * robot needs that room, one ahead of it does not (its knees are behind the front feet).
 * (-0.59, 0.17, +0.165) is the step up whose box cut the rear calves of the standing robot in
 * the emulator before the builder kept the legs clear. */
static void test_step_up_behind_keeps_legs_clear(void **st)
{
    pke_scene_t sc;
    const float back[6] = {-0.59f, 0.17f, 0.165f, 0.0f, 0.0f, 0.0f};
    const float fwd[6] = {0.59f, 0.17f, 0.165f, 0.0f, 0.0f, 0.0f};
    const float back_low[6] = {-0.62f, 0.0f, 0.03f, 0.0f, 0.0f, 0.0f};
    const float back_far[6] = {-0.80f, 0.0f, 0.165f, 0.0f, 0.0f, 0.0f};
    (void)st;
    assert_int_equal(pke_scene_for_target(&pk_robot_go1, back, &sc), 0);
    assert_int_equal(pke_scene_for_target(&pk_robot_go1, fwd, &sc), 1);
    check_sides(&pk_robot_go1, fwd, &sc);
    /* a low step is only the foot spheres and the calves' lowest cm */
    assert_int_equal(pke_scene_for_target(&pk_robot_go1, back_low, &sc), 1);
    check_sides(&pk_robot_go1, back_low, &sc);
    assert_int_equal(pke_scene_for_target(&pk_robot_go1, back_far, &sc), 1);
    check_sides(&pk_robot_go1, back_far, &sc);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_flat_always_feasible),
        cmocka_unit_test(test_in_place_step_infeasible),
        cmocka_unit_test(test_random_targets_feet_clear_of_edge),
        cmocka_unit_test(test_diagonal_step_uses_side_edge),
        cmocka_unit_test(test_step_up_behind_keeps_legs_clear),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
