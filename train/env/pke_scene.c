/* pke_scene.c - static step scenes for up/down jumps (see pke_scene.h). */
#include "pke_scene.h"
#include "pronk/pk_kin.h"
#include <math.h>
#include <string.h>

/* Discs (centre in the start heading frame, radius) that a box edge must keep to one side:
 * the foot spheres, and on the robot standing on the ground beside the box the parts of its
 * legs that are lower than the box top. */
#define PTS_PER_LEG 6
typedef struct {
    int n;
    double p[PK_NUM_LEGS * PTS_PER_LEG][3];
} discs_t;

/* A standing robot's pose in the start heading frame: yaw (cos, sin) about its CoM, CoM at
 * (ox, oy) [m]. */
typedef struct {
    double c, s, ox, oy;
} pose_t;

/* Disc of radius r [m] at base-frame point b of the robot at pose ps. */
static void add_disc(discs_t *d, const pk_robot_t *rb, const pose_t *ps, const float b[3], double r)
{
    double x = b[0] - rb->com_offset[0], y = b[1] - rb->com_offset[1];
    d->p[d->n][0] = ps->ox + ps->c * x - ps->s * y;
    d->p[d->n][1] = ps->oy + ps->s * x + ps->c * y;
    d->p[d->n][2] = r;
    ++d->n;
}

/* The part of the link a-b (base frame, radius PKE_LINK_RADIUS) that comes lower than h above
 * the ground (base origin at stand_height): its end points, clipped where the link's surface
 * rises above h. */
static void add_link_below(discs_t *d, const pk_robot_t *rb, const pose_t *ps, const float a[3],
                           const float b[3], double h)
{
    const double r = PKE_LINK_RADIUS;
    double za = rb->stand_height + a[2] - r, zb = rb->stand_height + b[2] - r;
    float c[3];
    int k;
    if (za >= h && zb >= h) return;
    if (za < h) add_disc(d, rb, ps, a, r);
    if (zb < h) add_disc(d, rb, ps, b, r);
    if ((za < h) != (zb < h)) {
        double s = (h - za) / (zb - za);   /* crossing of the link's lowest line with h */
        for (k = 0; k < 3; ++k) c[k] = (float)(a[k] + s * (b[k] - a[k]));
        add_disc(d, rb, ps, c, r);
    }
}

/* Standing robot rotated by yaw about its CoM and placed at (ox, oy) [m]: its foot spheres,
 * and if h > 0 (it stands on the ground beside a box h high) its thigh housings, thighs and
 * calves below the box top (the knees point back, up to ~17 cm behind the rear feet on the
 * Go1: a step up behind the robot needs that room). The trunk lies between the housings. */
static void footprint(const pk_robot_t *rb, double yaw, double ox, double oy, double h, discs_t *d)
{
    const pose_t ps = { cos(yaw), sin(yaw), ox, oy };
    int leg;
    d->n = 0;
    for (leg = 0; leg < PK_NUM_LEGS; ++leg) {
        const float *q = &rb->q_stand[3 * leg];
        float foot[3], knee[3], thigh[3];
        pk_kin_fk(rb, leg, q, foot);
        add_disc(d, rb, &ps, foot, rb->foot_radius);
        if (h <= 0.0) continue;
        pk_kin_knee(rb, leg, q, knee);
        pk_kin_thigh_joint(rb, leg, q[0], thigh);
        if (rb->stand_height + thigh[2] - rb->housing_radius < h)
            add_disc(d, rb, &ps, thigh, rb->housing_radius);
        add_link_below(d, rb, &ps, thigh, knee, h);
        add_link_below(d, rb, &ps, knee, foot, h);
    }
}

/* The widest edge found so far: clearance [m], unit normal n (start -> landing side) and the
 * edge's offset along n from the start CoM [m]. */
typedef struct {
    double gap, n[2], edge;
} edge_t;

/* Candidate edge with normal (cx, cy), turned to point towards the target: the start discs
 * end at hi0 along it, the landing discs begin at lo1; kept if it leaves more room than the
 * best so far (earlier candidates win ties). */
static void try_edge(const discs_t *d0, const discs_t *d1, const float t[6], double cx, double cy,
                     edge_t *best)
{
    double len = sqrt(cx * cx + cy * cy), hi0 = -1e9, lo1 = 1e9;
    int i;
    if (len < 1e-9) return;
    cx /= len;
    cy /= len;
    if (cx * t[0] + cy * t[1] < 0.0) {
        cx = -cx;
        cy = -cy;
    }
    for (i = 0; i < d0->n; ++i) {
        double s0 = d0->p[i][0] * cx + d0->p[i][1] * cy + d0->p[i][2];
        if (s0 > hi0) hi0 = s0;
    }
    for (i = 0; i < d1->n; ++i) {
        double s1 = d1->p[i][0] * cx + d1->p[i][1] * cy - d1->p[i][2];
        if (s1 < lo1) lo1 = s1;
    }
    if (lo1 - hi0 > best->gap + 1e-9) {
        best->gap = lo1 - hi0;
        best->n[0] = cx;
        best->n[1] = cy;
        best->edge = 0.5 * (hi0 + lo1);
    }
}

int pke_scene_for_target(const pk_robot_t *rb, const float t[6], pke_scene_t *sc)
{
    double dist = sqrt((double)t[0] * t[0] + (double)t[1] * t[1]);
    discs_t d0, d1;
    const discs_t *side[2];
    edge_t best = { -1e9, { 1.0, 0.0 }, 0.0 };
    const double *n = best.n;
    int i, a, b;
    memset(sc, 0, sizeof *sc);
    if (fabs(t[2]) < PKE_FLAT_DZ) {
        sc->gap = 1.0;
        return 1;
    }
    if (dist < 1e-6) {
        sc->gap = -1.0;
        return 0;
    }
    /* the robot on the ground (start of an up jump, landing of a down jump) has the box beside it */
    footprint(rb, 0.0, 0.0, 0.0, t[2] > 0 ? t[2] : 0.0, &d0);
    footprint(rb, t[5], t[0], t[1], t[2] < 0 ? -t[2] : 0.0, &d1);
    side[0] = &d0;
    side[1] = &d1;
    /* Widest straight edge between the two disc sets.  For discs of one radius the separating
     * direction that maximises the gap is normal to an edge of one set's hull, so the
     * normals of every pair of discs of either set are the candidates, after the jump
     * direction itself (first: it wins ties); with the legs' smaller discs in a set this is
     * a close approximation, and the gap reported is exact for the edge chosen. */
    try_edge(&d0, &d1, t, t[0], t[1], &best);
    for (i = 0; i < 2; ++i)
        for (a = 0; a < side[i]->n; ++a)
            for (b = a + 1; b < side[i]->n; ++b)
                try_edge(&d0, &d1, t, side[i]->p[a][1] - side[i]->p[b][1],
                         side[i]->p[b][0] - side[i]->p[a][0], &best);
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

const pk_robot_t *pke_robot(const char *robot)
{
    return (robot && !strcmp(robot, "aliengo")) ? &pk_robot_aliengo : &pk_robot_go1;
}

int pke_target_feasible(const char *robot, const float target[6])
{
    pke_scene_t sc;
    return pke_scene_for_target(pke_robot(robot), target, &sc);
}

int pke_scene(const char *robot, const float target[6], double out[8])
{
    pke_scene_t sc;
    int ok = pke_scene_for_target(pke_robot(robot), target, &sc);
    out[0] = sc.scene;
    out[1] = sc.h;
    out[2] = sc.xy[0];
    out[3] = sc.xy[1];
    out[4] = sc.yaw;
    out[5] = sc.size[0];
    out[6] = sc.size[1];
    out[7] = sc.gap;
    return ok;
}

int pke_solve3_transposed(const float J[3][3], const float tau[3], float f[3])
{
    /* Cramer's rule on A = J^T */
    double A[3][3], det;
    int i, k;
    for (i = 0; i < 3; ++i)
        for (k = 0; k < 3; ++k) A[i][k] = J[k][i];
    det = A[0][0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1])
        - A[0][1] * (A[1][0] * A[2][2] - A[1][2] * A[2][0])
        + A[0][2] * (A[1][0] * A[2][1] - A[1][1] * A[2][0]);
    if (fabs(det) < 1e-9) return -1;
    for (i = 0; i < 3; ++i) {
        double M[3][3];
        int r;
        for (r = 0; r < 3; ++r)
            for (k = 0; k < 3; ++k) M[r][k] = (k == i) ? tau[r] : A[r][k];
        f[i] = (float)((M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1])
                        - M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0])
                        + M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0]))
                       / det);
    }
    return 0;
}
