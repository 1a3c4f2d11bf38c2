/* pke_scene.h - scene for a jump target: flat ground, or a real static step for |dz| > 0.
 * Up jumps land on a box of height dz whose near edge lies between the start footprint and
 * the landing footprint; down jumps start on a box of height -dz that ends there.  The edge
 * is the straight line that leaves the most room between the two footprints' foot spheres
 * (not necessarily square to the jump direction: a diagonal jump gets an edge along the
 * robot's side or front).  The robot standing on the ground beside the box keeps its legs'
 * parts lower than the box top (thigh housings, thighs, calves: the knees point back) on
 * its side too, with the same margin.  A target is feasible on static terrain only when that room is at
 * least 2 x PKE_EDGE_MARGIN (an in-place up jump cannot exist on a static box). */
#ifndef PKE_SCENE_H
#define PKE_SCENE_H
#include "pronk/pk_robot.h"

#ifdef __cplusplus
extern "C" {
#endif

#define PKE_FLAT_DZ     0.02   /* |dz| below this: flat ground [m] */
#define PKE_EDGE_MARGIN 0.05   /* foot-sphere clearance from the step edge [m] */
/* Leg link radius for the scene [m]: >= the thigh and calf capsules of both robots' MJCFs
 * (Go1 0.017 / 0.01, Aliengo 0.02 / 0.012). */
#define PKE_LINK_RADIUS 0.02
#define PKE_STEP_DEPTH  2.0    /* box length along the jump direction [m] */
#define PKE_STEP_WIDTH  3.0    /* box width across [m] */
/* Episode summary reason (not a pk_reason_t) for a target no static scene realises: reported
 * as rejected, nothing simulated (a box cannot end between overlapping footprints). */
#define PKE_REASON_NO_SCENE 100

typedef struct {
    int scene;          /* pks_scene_t: 0 flat, 1 start platform, 2 landing platform */
    double h;           /* box height [m] */
    double xy[2];       /* box centre in the start heading frame (= world at yaw 0) [m] */
    double yaw;         /* box yaw = direction of the edge normal, into the box for up jumps [rad] */
    double size[2];     /* full size along / across the edge normal [m] */
    double gap;         /* footprint separation across the edge minus 2 margins [m] (< 0: infeasible) */
} pke_scene_t;

/* The robot struct for "go1" | "aliengo" (anything else: go1; callers validate names). */
const pk_robot_t *pke_robot(const char *robot);
/* Writes value into entry k of the f32 field `name` of *rb (pke_contracts.c).  Returns 0, or -1
 * for an unknown field, a field that is not f32, or k out of range. */
int pke_robot_write_f32(pk_robot_t *rb, const char *name, int k, double value);
/* Returns 1 if the target can be realised on static terrain (always for flat). */
int pke_scene_for_target(const pk_robot_t *rb, const float target[6], pke_scene_t *sc);
int pke_target_feasible(const char *robot, const float target[6]);
/* Scene as numbers for tools (pronk_sim flags): out = scene, h, x, y, yaw, size_x, size_y, gap.
 * Returns the feasibility flag. */
int pke_scene(const char *robot, const float target[6], double out[8]);
/* Solve J^T f = tau for f (3x3). Returns 0, or -1 if singular. */
int pke_solve3_transposed(const float J[3][3], const float tau[3], float f[3]);

#ifdef __cplusplus
}
#endif
#endif
