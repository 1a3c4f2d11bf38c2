/* pke_scene.c - static step scenes for up/down jumps (see pke_scene.h). */
#include "pke_scene.h"
#include "pronk/pk_kin.h"
#include <math.h>
#include <string.h>

/* Extent of the standing footprint (foot centres +- radius) along unit direction u, for a
 * robot whose CoM sits at `c` and that is rotated by yaw. */
static void footprint_extent(const pk_robot_t *rb, double yaw, const double u[2],
                             double *lo, double *hi)
{
    int leg;
    double cy = cos(yaw), sy = sin(yaw);
    *lo = 1e9; *hi = -1e9;
    for (leg = 0; leg < PK_NUM_LEGS; ++leg) {
        float p[3];
        double x, y, s;
        pk_kin_fk(rb, leg, &rb->q_stand[3 * leg], p);
        x = p[0] - rb->com_offset[0];
        y = p[1] - rb->com_offset[1];
        s = (cy * x - sy * y) * u[0] + (sy * x + cy * y) * u[1];
        if (s - rb->foot_radius < *lo) *lo = s - rb->foot_radius;
        if (s + rb->foot_radius > *hi) *hi = s + rb->foot_radius;
    }
}

int pke_scene_for_target(const pk_robot_t *rb, const float t[6], pke_scene_t *sc)
{
    double dist = sqrt((double)t[0] * t[0] + (double)t[1] * t[1]), u[2], lo0, hi0, lo1, hi1, edge;
    memset(sc, 0, sizeof *sc);
    if (fabs(t[2]) < PKE_FLAT_DZ) { sc->gap = 1.0; return 1; }
    if (dist < 1e-6) { sc->gap = -1.0; return 0; }
    u[0] = t[0] / dist; u[1] = t[1] / dist;
    footprint_extent(rb, 0.0, u, &lo0, &hi0);
    footprint_extent(rb, t[5], u, &lo1, &hi1);
    /* start footprint ends at hi0; the landing footprint starts at dist + lo1 */
    sc->gap = (dist + lo1) - hi0 - 2.0 * PKE_EDGE_MARGIN;
    edge = 0.5 * (hi0 + dist + lo1);
    sc->h = fabs(t[2]);
    sc->yaw = atan2(u[1], u[0]);
    sc->size[0] = PKE_STEP_DEPTH;
    sc->size[1] = PKE_STEP_WIDTH;
    if (t[2] > 0) {  /* landing box beyond the edge */
        sc->scene = 2;
        sc->xy[0] = (edge + 0.5 * PKE_STEP_DEPTH) * u[0];
        sc->xy[1] = (edge + 0.5 * PKE_STEP_DEPTH) * u[1];
    } else {         /* start box up to the edge */
        sc->scene = 1;
        sc->xy[0] = (edge - 0.5 * PKE_STEP_DEPTH) * u[0];
        sc->xy[1] = (edge - 0.5 * PKE_STEP_DEPTH) * u[1];
    }
    return sc->gap >= 0.0;
}

int pke_target_feasible(const char *robot, const float target[6])
{
    pke_scene_t sc;
    const pk_robot_t *rb = (robot && !strcmp(robot, "aliengo")) ? &pk_robot_aliengo : &pk_robot_go1;
    return pke_scene_for_target(rb, target, &sc);
}

int pke_scene(const char *robot, const float target[6], double out[8])
{
    pke_scene_t sc;
    const pk_robot_t *rb = (robot && !strcmp(robot, "aliengo")) ? &pk_robot_aliengo : &pk_robot_go1;
    int ok = pke_scene_for_target(rb, target, &sc);
    out[0] = sc.scene; out[1] = sc.h; out[2] = sc.xy[0]; out[3] = sc.xy[1];
    out[4] = sc.yaw; out[5] = sc.size[0]; out[6] = sc.size[1]; out[7] = sc.gap;
    return ok;
}

int pke_solve3_transposed(const float J[3][3], const float tau[3], float f[3])
{
    /* Cramer's rule on A = J^T */
    double A[3][3], det;
    int i, k;
    for (i = 0; i < 3; ++i)
        for (k = 0; k < 3; ++k) A[i][k] = J[k][i];
    det = A[0][0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1]) - A[0][1] * (A[1][0] * A[2][2] - A[1][2] * A[2][0])
        + A[0][2] * (A[1][0] * A[2][1] - A[1][1] * A[2][0]);
    if (fabs(det) < 1e-9) return -1;
    for (i = 0; i < 3; ++i) {
        double M[3][3];
        int r;
        for (r = 0; r < 3; ++r)
            for (k = 0; k < 3; ++k) M[r][k] = (k == i) ? tau[r] : A[r][k];
        f[i] = (float)((M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1]) - M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0])
                      + M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0])) / det);
    }
    return 0;
}
