/* pk_traj.c - thrust trajectory (thesis 3.3): cubic Bezier position (table 3.3, eq. 3.22),
 * UARM explosive segment (eq. 3.11-3.19), Bezier orientation on ZYX Euler angles (table 3.2,
 * eq. 3.10), piecewise evaluation (eq. 3.23).  Stance frame: world-aligned axes yawed by the
 * heading at command time, z = 0 on the support surface below the start CoM [m, s, rad].
 *
 * Deviation from the thesis, on purpose: eq. 3.21 evaluates the UARM segment as two linear
 * interpolations (position and velocity lerped independently), which makes the position a
 * constant-velocity line whose derivative is not the velocity reference.  Here the segment is
 * the exact UARM motion p(tau) = c0 + u (v0 tau + a tau^2 / 2), v(tau) = u (v0 + a tau) with
 * the same end conditions (c_lo_b + d u, k v_lo_b) and the duration of eq. 3.15 computed on
 * the segment length d, so dp/dt == v everywhere. */
#include <math.h>
#include <string.h>
#include "pronk/pk_traj.h"

static int finitef(float x) { return isfinite(x) != 0; }

/* Table 3.3 / 3.2: P0 = p0, P1 = p0 + T/3 v0, P2 = p1 - T/3 v1, P3 = p1. */
void pk_bezier_init(pk_bezier_t *b, const float p0[3], const float v0[3], const float p1[3],
                    const float v1[3], float T)
{
    int i;
    const float h = (T > 0.0f ? T : 0.0f) / 3.0f;
    for (i = 0; i < 3; ++i) {
        b->P[0][i] = p0[i];
        b->P[1][i] = p0[i] + h * v0[i];
        b->P[2][i] = p1[i] - h * v1[i];
        b->P[3][i] = p1[i];
    }
    b->T = T;
}

/* Eq. 3.22: p(t) = B(s, P), v(t) = dB/ds / T with s = t / T clamped to [0, 1].
 * A non-positive duration gives the end point and zero velocity. */
void pk_bezier_eval(const pk_bezier_t *b, float t, float p[3], float v[3])
{
    int i;
    float s, u, b0, b1, b2, b3, d0, d1, d2, inv;
    if (!(b->T > 0.0f)) {
        for (i = 0; i < 3; ++i) {
            p[i] = b->P[3][i];
            v[i] = 0.0f;
        }
        return;
    }
    s = t / b->T;
    s = s < 0.0f ? 0.0f : (s > 1.0f ? 1.0f : s);
    u = 1.0f - s;
    b0 = u * u * u;
    b1 = 3.0f * u * u * s;
    b2 = 3.0f * u * s * s;
    b3 = s * s * s;
    inv = 3.0f / b->T;          /* derivative control points P'_i = 3/T (P_{i+1} - P_i) */
    d0 = u * u;
    d1 = 2.0f * u * s;
    d2 = s * s;
    for (i = 0; i < 3; ++i) {
        p[i] = b0 * b->P[0][i] + b1 * b->P[1][i] + b2 * b->P[2][i] + b3 * b->P[3][i];
        v[i] = inv
            * (d0 * (b->P[1][i] - b->P[0][i]) + d1 * (b->P[2][i] - b->P[1][i])
               + d2 * (b->P[3][i] - b->P[2][i]));
    }
}

/* UARM from (c0, v0) to (c0 + d u, k v0), u = v0/|v0| (eq. 3.17-3.19):
 * a = (vf^2 - v0^2) / (2 d), T = 2 d / (v0 + vf) (eq. 3.15 on the segment length d).
 * Degenerate (T = 0, end state = start state): d <= 0, k <= 0, |v0| == 0 or non-finite.
 * k == 1 with d > 0 is the UARM limit a = 0: a constant-velocity segment of duration d / |v0|,
 * so the plan is continuous in k at the bottom of its range (where clipping often lands). */
void pk_uarm_init(pk_uarm_t *s, const float c0[3], const float v0[3], float k, float d)
{
    const float sp = sqrtf(v0[0] * v0[0] + v0[1] * v0[1] + v0[2] * v0[2]);
    int i;
    for (i = 0; i < 3; ++i) {
        s->c0[i] = c0[i];
        s->u[i] = sp > 0.0f ? v0[i] / sp : 0.0f;
    }
    s->v0 = sp;
    if (!(d > 0.0f) || !(k > 0.0f) || !(sp > 0.0f) || !finitef(k) || !finitef(d)) {
        s->vf = sp;
        s->a = 0.0f;
        s->T = 0.0f;
        return;
    }
    s->vf = k * sp;
    s->a = (s->vf * s->vf - sp * sp) / (2.0f * d);
    s->T = 2.0f * d / (sp + s->vf);
}

/* Eq. 3.11 along u: p = c0 + u (v0 tau + a tau^2 / 2), v = u (v0 + a tau), tau in [0, T]. */
void pk_uarm_eval(const pk_uarm_t *s, float t, float p[3], float v[3])
{
    int i;
    const float tau = t < 0.0f ? 0.0f : (t > s->T ? s->T : t);
    const float dist = s->v0 * tau + 0.5f * s->a * tau * tau;
    const float spd = s->v0 + s->a * tau;
    for (i = 0; i < 3; ++i) {
        p[i] = s->c0[i] + s->u[i] * dist;
        v[i] = s->u[i] * spd;
    }
}

/* Thesis 3.4.2 action -> thrust plan (eq. 3.16-3.19, tables 3.2/3.3).
 * c0 [m]: start CoM in the stance frame (c0[2] = CoM height above the support);
 * v0 [m/s]; phi0 [rad], dphi0 [rad/s]: start ZYX Euler angles / rates; az [rad]: jumping-plane
 * yaw.  Lift-off position (spherical about the support point (c0x, c0y, 0)) and velocity:
 *   c_lo_b = (c0x, c0y, 0) + r (cos th cos az, cos th sin az, sin th)
 *   v_lo_b = r_v (cos th_v cos az, cos th_v sin az, sin th_v)
 * Lift-off orientation = action roll/pitch/yaw (yaw relative to the stance heading) with the
 * action rates, reached at T = T_b + T_e. */
int pk_thrust_plan(pk_thrust_t *tr, const float c0[3], const float v0[3], const float phi0[3],
                   const float dphi0[3], const float action[PK_ACTION_DIM], float az)
{
    float c_lo_b[3], v_lo_b[3];
    float r, th, rv, thv, caz, saz;
    int i;

    memset(tr, 0, sizeof(*tr));
    tr->stretch = 1.0f;
    for (i = 0; i < PK_ACTION_DIM; ++i)
        if (!finitef(action[i])) return 1;
    for (i = 0; i < 3; ++i)
        if (!finitef(c0[i]) || !finitef(v0[i]) || !finitef(phi0[i]) || !finitef(dphi0[i])) return 1;
    if (!finitef(az)) return 1;
    if (!(action[PK_A_T_TH] > 0.0f)) return 2;

    r = action[PK_A_R];
    th = action[PK_A_THETA];
    rv = action[PK_A_RV];
    thv = action[PK_A_THETA_V];
    caz = cosf(az);
    saz = sinf(az);
    c_lo_b[0] = c0[0] + r * cosf(th) * caz;
    c_lo_b[1] = c0[1] + r * cosf(th) * saz;
    c_lo_b[2] = r * sinf(th);
    v_lo_b[0] = rv * cosf(thv) * caz;
    v_lo_b[1] = rv * cosf(thv) * saz;
    v_lo_b[2] = rv * sinf(thv);

    tr->T_b = action[PK_A_T_TH];
    pk_bezier_init(&tr->pos, c0, v0, c_lo_b, v_lo_b, tr->T_b);
    pk_uarm_init(&tr->uarm, c_lo_b, v_lo_b, action[PK_A_K], action[PK_A_D]);
    tr->T_e = tr->uarm.T;
    tr->T = tr->T_b + tr->T_e;
    pk_uarm_eval(&tr->uarm, tr->T_e, tr->c_lo, tr->v_lo);

    tr->phi_lo[0] = action[PK_A_ROLL];
    tr->phi_lo[1] = action[PK_A_PITCH];
    tr->phi_lo[2] = action[PK_A_YAW];
    tr->dphi_lo[0] = action[PK_A_DROLL];
    tr->dphi_lo[1] = action[PK_A_DPITCH];
    tr->dphi_lo[2] = action[PK_A_DYAW];
    pk_bezier_init(&tr->orient, phi0, dphi0, tr->phi_lo, tr->dphi_lo, tr->T);

    for (i = 0; i < 3; ++i)
        if (!finitef(tr->c_lo[i]) || !finitef(tr->v_lo[i])) return 3;
    if (!finitef(tr->T)) return 3;
    return 0;
}

/* Eq. 3.23: position Bezier on [0, T_b], UARM on (T_b, T_b + T_e]; orientation Bezier over
 * both, in nominal time t / stretch.  t [s] since thrust start, clamped to [0, T]. */
void pk_thrust_eval(const pk_thrust_t *tr, float t, float c[3], float dc[3], float phi[3], float dphi[3])
{
    const float tc = t < 0.0f ? 0.0f : (t > tr->T ? tr->T : t);
    const float tn = tr->stretch != 1.0f ? tc / tr->stretch : tc;
    int k;
    if (tn <= tr->T_b) pk_bezier_eval(&tr->pos, tn, c, dc);
    else pk_uarm_eval(&tr->uarm, tn - tr->T_b, c, dc);
    pk_bezier_eval(&tr->orient, tn, phi, dphi);
    if (tr->stretch == 1.0f) return;
    for (k = 0; k < 3; ++k) {
        dc[k] /= tr->stretch;
        dphi[k] /= tr->stretch;
    }
}

void pk_thrust_stretch(pk_thrust_t *tr, float stretch)
{
    float f;
    int k;
    if (!(stretch > 1.0f) || !finitef(stretch)) return;
    f = tr->stretch / stretch;   /* from the current stretch: calling it twice is harmless */
    tr->stretch = stretch;
    tr->T = stretch * (tr->T_b + tr->T_e);
    for (k = 0; k < 3; ++k) {
        tr->v_lo[k] *= f;
        tr->dphi_lo[k] *= f;
    }
}

/* Smoothstep s = 3w^2 - 2w^3, w = clamp(t/T, 0, 1); 1 for T <= 0 (thesis 3.2.1 blends). */
float pk_hermite_blend(float t, float T)
{
    float w;
    if (!(T > 0.0f)) return 1.0f;
    w = t / T;
    w = w < 0.0f ? 0.0f : (w > 1.0f ? 1.0f : w);
    return w * w * (3.0f - 2.0f * w);
}

#define RETIME_ITERS 24   /* bisection steps on D: |dD| < 2^-24 of its start, sub-micrometre */

/* g(s) = 3 D s^2 (1 - s) + e s^3 = 3 D s^2 + (e - 3 D) s^3 has g'(s) = 0 at s* = 2 D / (3 D - e),
 * where g(s*) = D s*^2; otherwise its minimum is at an end (g(0) = 0, g(1) = e). */
static float bezier_dip(float D, float e)
{
    float den = 3.0f * D - e, lo = e < 0.0f ? e : 0.0f, s;
    if (D >= 0.0f || den >= 0.0f) return lo;
    s = 2.0f * D / den;
    if (s <= 0.0f || s >= 1.0f) return lo;
    return D * s * s < lo ? D * s * s : lo;
}

float pk_bezier_min_height(float z0, float e, float vz, float T)
{
    return z0 + bezier_dip(e - T * vz / 3.0f, e);
}

/* g is increasing in D (a higher P2 lifts every point of the curve), so bisect D in
 * [D(T), 0] for the lowest point at z_floor; T' = 3 (e - D') / vz. */
float pk_thrust_retime(const float c0[3], const float action[PK_ACTION_DIM], float z_floor, float t_min)
{
    const float T = action[PK_A_T_TH];
    const float e = action[PK_A_R] * sinf(action[PK_A_THETA]) - c0[2];
    const float vz = action[PK_A_RV] * sinf(action[PK_A_THETA_V]);
    const float f = z_floor - c0[2];
    float lo, hi, Tn;
    int i;
    if (!(vz > 0.0f) || !(T > 0.0f) || !(e > f) || !(f < 0.0f)) return T;
    lo = e - T * vz / 3.0f;
    if (bezier_dip(lo, e) >= f) return T;
    hi = 0.0f;
    for (i = 0; i < RETIME_ITERS; ++i) {
        float mid = 0.5f * (lo + hi);
        if (bezier_dip(mid, e) >= f) hi = mid;
        else lo = mid;
    }
    Tn = 3.0f * (e - hi) / vz;
    if (Tn < t_min) Tn = t_min;
    return Tn < T ? Tn : T;
}
