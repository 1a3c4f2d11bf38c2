/* pk_traj.h - thrust trajectory: cubic Bezier position (thesis table 3.3), UARM explosive
 * segment (eq. 3.11-3.21, computed on the segment itself), cubic Bezier orientation on ZYX
 * Euler angles over the whole thrust (table 3.2), and their time derivatives.
 * Frame: stance frame (world-aligned, yawed by the heading at command time, origin on the
 * support below the start CoM). */
#ifndef PK_TRAJ_H
#define PK_TRAJ_H

#include "pk_types.h"

/* Cubic Bezier with control points P[0..3] over duration T [s]. */
typedef struct {
    float P[4][3];
    float T;
} pk_bezier_t;

/* Control points from boundary conditions (p0, v0) -> (p1, v1) over T (table 3.3). */
void pk_bezier_init(pk_bezier_t *b, const float p0[3], const float v0[3], const float p1[3],
                    const float v1[3], float T);
/* Position and velocity at time t in [0, T] (t is clamped). */
void pk_bezier_eval(const pk_bezier_t *b, float t, float p[3], float v[3]);

/* Uniformly accelerated rectilinear motion from (c0, v0) to (c0 + d u, k v0), u = v0/|v0|:
 * a = (vf^2 - v0^2) / (2 d), T = 2 d / (v0 + vf) (eq. 3.15 on the segment length d). */
typedef struct {
    float c0[3];      /* start position */
    float u[3];       /* unit direction */
    float v0, vf;     /* speeds along u [m/s] */
    float a;          /* acceleration along u [m/s^2] */
    float T;          /* duration [s]; 0 when d == 0 (k == 1: constant speed, T = d / v0) */
} pk_uarm_t;

void pk_uarm_init(pk_uarm_t *s, const float c0[3], const float v0[3], float k, float d);
void pk_uarm_eval(const pk_uarm_t *s, float t, float p[3], float v[3]);

/* Whole thrust plan.  A plan may be flown slower along the same path (pk_thrust_stretch):
 * time t of the flown thrust is nominal time t / stretch, velocities are divided by stretch. */
typedef struct {
    pk_bezier_t pos;      /* over T_b */
    pk_uarm_t uarm;     /* over T_e, starts at T_b */
    pk_bezier_t orient;   /* Euler ZYX (roll, pitch, yaw) over T_b + T_e */
    float T_b, T_e;       /* nominal durations of the Bezier and UARM segments [s] */
    float stretch;        /* time stretch >= 1 (1: as the action asks) [-] */
    float T;              /* thrust duration as flown: stretch x (T_b + T_e) [s] */
    float c_lo[3], v_lo[3];       /* end of thrust = planned lift-off CoM state (after UARM) */
    float phi_lo[3], dphi_lo[3];  /* planned lift-off Euler angles and rates */
} pk_thrust_t;

/* Build the plan from the start CoM state (c0, v0), start Euler angles/rates, and the
 * physical action (pk_action_index_t), with the jumping-plane yaw az = atan2(dy, dx).
 * Returns 0 on success, nonzero for a degenerate action (non-finite, T <= 0). */
int pk_thrust_plan(pk_thrust_t *tr, const float c0[3], const float v0[3], const float phi0[3],
                   const float dphi0[3], const float action[PK_ACTION_DIM], float az);

/* Reference at time t since thrust start (clamped to [0, T]). */
void pk_thrust_eval(const pk_thrust_t *tr, float t, float c[3], float dc[3], float phi[3], float dphi[3]);

/* Cubic Hermite blend weight with zero end slopes: s = 3w^2 - 2w^3, w = clamp(t/T, 0, 1). */
/* Fly the plan stretch (> 1) times slower along the same path: T, v_lo and dphi_lo become the
 * flown ones; the path, c_lo and phi_lo are unchanged.  Joint speeds of the plan scale by
 * 1 / stretch, CoM accelerations by 1 / stretch^2.  Does nothing for stretch <= 1 or non-finite;
 * a second call sets the stretch anew (the same stretch twice changes nothing). */
void pk_thrust_stretch(pk_thrust_t *tr, float stretch);
float pk_hermite_blend(float t, float T);
/* Retiming of the crouch (planning within the workspace): the Bezier's lowest CoM height
 * above the start support, for a start at rest at height z0 (P0 = P1), ending at height z0 + e
 * with vertical speed vz after T: min over s of z0 + 3 D s^2 (1 - s) + e s^3, D = e - T vz / 3. */
float pk_bezier_min_height(float z0, float e, float vz, float T);
/* The largest Bezier duration T' <= T whose lowest CoM height (pk_bezier_min_height) is at
 * least z_floor, for the action's lift-off state (same lift-off position and velocity: a
 * shorter thrust dips less).  Returns T when the plan already stays above z_floor or when no
 * retiming can lift it (lift-off below the floor, not rising); never below t_min (nor above T). */
float pk_thrust_retime(const float c0[3], const float action[PK_ACTION_DIM], float z_floor, float t_min);


#endif
