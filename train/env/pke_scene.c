/* pke_scene.c - static step scenes for up/down jumps (see pke_scene.h). */
#include "pke_scene.h"
#include "pronk/pk_kin.h"
#include <math.h>
#include <string.h>

/* Standing foot centres in the start heading frame for a robot rotated by yaw about its CoM
 * and placed at (ox, oy) [m]. */
static void footprint(const pk_robot_t *rb, double yaw, double ox, double oy, double f[PK_NUM_LEGS][2])
{
    int leg;
    double cy = cos(yaw), sy = sin(yaw);
    for (leg = 0; leg < PK_NUM_LEGS; ++leg) {
        float p[3];
        double x, y;
        pk_kin_fk(rb, leg, &rb->q_stand[3 * leg], p);
        x = p[0] - rb->com_offset[0];
        y = p[1] - rb->com_offset[1];
        f[leg][0] = ox + cy * x - sy * y;
        f[leg][1] = oy + sy * x + cy * y;
    }
}

/* The widest edge found so far: clearance [m], unit normal n (start -> landing side) and the
 * edge's offset along n from the start CoM [m]. */
typedef struct { double gap, n[2], edge; } edge_t;

/* Candidate edge with normal (cx, cy), turned to point towards the target: the start
 * footprint's foot spheres end at hi0 along it, the landing footprint's begin at lo1; kept if
 * it leaves more room than the best so far (earlier candidates win ties). */
static void try_edge(double f0[PK_NUM_LEGS][2], double f1[PK_NUM_LEGS][2], double r,
                     const float t[6], double cx, double cy, edge_t *best)
{
    double len = sqrt(cx * cx + cy * cy), hi0 = -1e9, lo1 = 1e9;
    int leg;
    if (len < 1e-9) return;
    cx /= len; cy /= len;
    if (cx * t[0] + cy * t[1] < 0.0) { cx = -cx; cy = -cy; }
    for (leg = 0; leg < PK_NUM_LEGS; ++leg) {
        double s0 = f0[leg][0] * cx + f0[leg][1] * cy + r;
        double s1 = f1[leg][0] * cx + f1[leg][1] * cy - r;
        if (s0 > hi0) hi0 = s0;
        if (s1 < lo1) lo1 = s1;
    }
    if (lo1 - hi0 > best->gap + 1e-9) {
        best->gap = lo1 - hi0;
        best->n[0] = cx; best->n[1] = cy;
        best->edge = 0.5 * (hi0 + lo1);
    }
}

int pke_scene_for_target(const pk_robot_t *rb, const float t[6], pke_scene_t *sc)
{
    double dist = sqrt((double)t[0] * t[0] + (double)t[1] * t[1]);
    double f0[PK_NUM_LEGS][2], f1[PK_NUM_LEGS][2];
    double (*feet[2])[2] = { f0, f1 };
    edge_t best = { -1e9, { 1.0, 0.0 }, 0.0 };
    const double *n = best.n;
    int i, a, b;
    memset(sc, 0, sizeof *sc);
    if (fabs(t[2]) < PKE_FLAT_DZ) { sc->gap = 1.0; return 1; }
    if (dist < 1e-6) { sc->gap = -1.0; return 0; }
    footprint(rb, 0.0, 0.0, 0.0, f0);
    footprint(rb, t[5], t[0], t[1], f1);
    /* Widest straight edge between the two footprints.  The separating direction of two
     * convex point sets (grown by the same foot radius) that maximises the gap is normal to
     * an edge of one of their hulls, so the normals of every foot pair of both footprints
     * are the candidates, after the jump direction itself (first: it wins ties). */
    try_edge(f0, f1, rb->foot_radius, t, t[0], t[1], &best);
    for (i = 0; i < 2; ++i)
        for (a = 0; a < PK_NUM_LEGS; ++a)
            for (b = a + 1; b < PK_NUM_LEGS; ++b)
                try_edge(f0, f1, rb->foot_radius, t, feet[i][a][1] - feet[i][b][1],
                         feet[i][b][0] - feet[i][a][0], &best);
    sc->gap = best.gap - 2.0 * PKE_EDGE_MARGIN;
    sc->h = fabs(t[2]);
    sc->yaw = atan2(n[1], n[0]);
    sc->size[0] = PKE_STEP_DEPTH;
    sc->size[1] = PKE_STEP_WIDTH;
    if (t[2] > 0) {  /* landing box beyond the edge */
        sc->scene = 2;
        sc->xy[0] = (best.edge + 0.5 * PKE_STEP_DEPTH) * n[0];
        sc->xy[1] = (best.edge + 0.5 * PKE_STEP_DEPTH) * n[1];
    } else {         /* start box up to the edge */
        sc->scene = 1;
        sc->xy[0] = (best.edge - 0.5 * PKE_STEP_DEPTH) * n[0];
        sc->xy[1] = (best.edge - 0.5 * PKE_STEP_DEPTH) * n[1];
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
