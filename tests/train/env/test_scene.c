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

/* Foot centre of `leg` in the start heading frame for a robot whose CoM is at (ox, oy), yawed. */
static void foot_xy(const pk_robot_t *rb, int leg, double yaw, double ox, double oy, double out[2])
{
    float p[3];
    double x, y;
    pk_kin_fk(rb, leg, &rb->q_stand[3 * leg], p);
    x = p[0] - rb->com_offset[0];
    y = p[1] - rb->com_offset[1];
    out[0] = ox + cos(yaw) * x - sin(yaw) * y;
    out[1] = oy + sin(yaw) * x + cos(yaw) * y;
}

/* Signed distance of a foot sphere's surface inside the box, along the box normal from the
 * near (up) or far (down) edge: > 0 inside; and |lateral| position in the box frame. */
static void box_frame(const pke_scene_t *sc, const double f[2], double *along, double *across)
{
    double dx = f[0] - sc->xy[0], dy = f[1] - sc->xy[1];
    *along = cos(sc->yaw) * dx + sin(sc->yaw) * dy;
    *across = -sin(sc->yaw) * dx + cos(sc->yaw) * dy;
}

/* Room between the footprints across an edge square to the unit direction n (the edge a
 * builder that only looks along one direction would use). */
static double gap_along(const pk_robot_t *rb, const float t[6], double nx, double ny)
{
    double hi0 = -1e9, lo1 = 1e9, f[2];
    int leg;
    for (leg = 0; leg < PK_NUM_LEGS; ++leg) {
        foot_xy(rb, leg, 0.0, 0.0, 0.0, f);
        hi0 = fmax(hi0, f[0] * nx + f[1] * ny + rb->foot_radius);
        foot_xy(rb, leg, t[5], t[0], t[1], f);
        lo1 = fmin(lo1, f[0] * nx + f[1] * ny - rb->foot_radius);
    }
    return lo1 - hi0;
}

static void check_sides(const pk_robot_t *rb, const float t[6], const pke_scene_t *sc)
{
    const double half = 0.5 * sc->size[0], r = rb->foot_radius, m = PKE_EDGE_MARGIN - 1e-6;
    double f[2], along, across;
    int leg, pose;
    for (pose = 0; pose < 2; ++pose) {          /* 0 start, 1 landing */
        int on_box = (sc->scene == 2) ? pose == 1 : pose == 0;
        for (leg = 0; leg < PK_NUM_LEGS; ++leg) {
            if (pose == 0) foot_xy(rb, leg, 0.0, 0.0, 0.0, f);
            else foot_xy(rb, leg, t[5], t[0], t[1], f);
            box_frame(sc, f, &along, &across);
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
        assert_true(sc.gap + 2.0 * PKE_EDGE_MARGIN >= best_simple - 1e-6);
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

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_flat_always_feasible),
        cmocka_unit_test(test_in_place_step_infeasible),
        cmocka_unit_test(test_random_targets_feet_clear_of_edge),
        cmocka_unit_test(test_diagonal_step_uses_side_edge),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
