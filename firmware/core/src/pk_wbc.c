/* pk_wbc.c - gravity compensation (thesis 2.2.1): minimum-norm contact-force split
 * f = G^T (G G^T)^-1 w (eq. 2.10-2.13, G = J_cb^T of eq. 2.11 restricted to the contacting
 * feet, moments about the CoM) and feed-forward torques tau_ff = -J^T f (eq. 2.14).
 * Forces [N] in the world-aligned frame; positions [m]; torques [N m]. */
#include <math.h>
#include <float.h>
#include <string.h>
#include "pronk/pk_wbc.h"
#include "pronk/pk_kin.h"
#include "pronk/pk_linalg.h"

#define CONTACT_N        5.0f   /* foot counted as loaded for the stance feed-forward [N] */
#define FULL_WRENCH_FEET 3      /* loaded feet the whole wrench needs (pk_wbc_force_split) */
#define LS_WRENCH_FEET   2      /* ... with the two-foot least-squares split (landing balance) */
#define SPLIT_REL_TOL    1e-6f  /* pivot tolerance of the 6x6 solve, relative to max |A| */
#define TWO_FEET_MIN_D2  1e-6f  /* squared distance two feet must be apart: 1 mm [m^2] */

/* Eq. 2.13 with G_i = [I; [r_i]x] (6x3) per contacting foot i:
 *   G G^T = sum_i [ I, [r_i]x^T ; [r_i]x, [r_i]x [r_i]x^T ],  f_i = G_i^T y = y_f + y_m x r_i.
 * The moment rows are equilibrated by a lever length L (RMS of |r_i|): with r' = r / L and
 * w' = (w_f, w_m / L) the constraint G f = w and therefore the minimum-norm f are unchanged,
 * but the 6x6 system is O(1) in both blocks (condition ~10x better in float).
 * Fewer than 3 contacts (G G^T rank <= 5) or collinear feet: returns 1 with f = 0. */
int pk_wbc_force_split(const float r_foot[PK_NUM_LEGS][3], const int contact[PK_NUM_LEGS],
                       const float wrench[6], float f[PK_NUM_LEGS][3])
{
    float A[6][6], b[6], y[6], rs[PK_NUM_LEGS][3];
    float L2 = 0.0f, invL;
    int i, j, leg, n = 0;

    memset(f, 0, sizeof(float) * PK_NUM_LEGS * 3);
    memset(A, 0, sizeof(A));
    for (leg = 0; leg < PK_NUM_LEGS; ++leg) {
        if (!contact[leg]) continue;
        ++n;
        L2 += r_foot[leg][0] * r_foot[leg][0] + r_foot[leg][1] * r_foot[leg][1]
            + r_foot[leg][2] * r_foot[leg][2];
    }
    if (n < 3) return 1;
    L2 /= (float)n;
    if (!(L2 > FLT_MIN)) return 1;
    invL = 1.0f / sqrtf(L2);
    for (leg = 0; leg < PK_NUM_LEGS; ++leg) {
        float S[3][3];      /* [r']x */
        const float *r = rs[leg];
        if (!contact[leg]) continue;
        for (i = 0; i < 3; ++i) rs[leg][i] = r_foot[leg][i] * invL;
        /* clang-format off */ /* one matrix row per line */
        S[0][0] = 0.0f;  S[0][1] = -r[2]; S[0][2] = r[1];
        S[1][0] = r[2];  S[1][1] = 0.0f;  S[1][2] = -r[0];
        S[2][0] = -r[1]; S[2][1] = r[0];  S[2][2] = 0.0f;
        /* clang-format on */
        for (i = 0; i < 3; ++i) {
            A[i][i] += 1.0f;
            for (j = 0; j < 3; ++j) {
                int k;
                float ss = 0.0f;
                A[3 + i][j] += S[i][j];          /* [r']x        */
                A[i][3 + j] += S[j][i];          /* [r']x^T      */
                for (k = 0; k < 3; ++k) ss += S[i][k] * S[j][k];
                A[3 + i][3 + j] += ss;           /* [r']x [r']x^T */
            }
        }
    }
    for (i = 0; i < 3; ++i) {
        b[i] = wrench[i];
        b[3 + i] = wrench[3 + i] * invL;
    }
    if (pk_solve(6, &A[0][0], b, y, SPLIT_REL_TOL)) return 1;
    for (leg = 0; leg < PK_NUM_LEGS; ++leg) {
        const float *r = rs[leg];
        if (!contact[leg]) continue;
        /* f = y_f + y'_m x r' */
        f[leg][0] = y[0] + y[4] * r[2] - y[5] * r[1];
        f[leg][1] = y[1] + y[5] * r[0] - y[3] * r[2];
        f[leg][2] = y[2] + y[3] * r[1] - y[4] * r[0];
    }
    return 0;
}

/* Two feet a, b (d = r_a - r_b): f_a = F/2 + g, f_b = F/2 - g keeps sum f = F for any g, and
 * the moment about the CoM is c x F + d x g with c = (r_a + r_b)/2.  d x g spans the moments
 * normal to d; the least-norm g giving m = w_m - c x F there is g = (m x d) / |d|^2
 * (d x (m x d) = m |d|^2 - d (d.m)), so the moment along d is what is dropped. */
int pk_wbc_force_split_ls(const float r_foot[PK_NUM_LEGS][3], const int contact[PK_NUM_LEGS],
                          const float wrench[6], float f[PK_NUM_LEGS][3])
{
    float c[3], d[3], m[3], g[3], d2;
    int leg, i, a = -1, b = -1, n = 0;
    for (leg = 0; leg < PK_NUM_LEGS; ++leg) {
        if (!contact[leg]) continue;
        ++n;
        if (a < 0) a = leg;
        else b = leg;
    }
    if (n != 2) return pk_wbc_force_split(r_foot, contact, wrench, f);
    memset(f, 0, sizeof(float) * PK_NUM_LEGS * 3);
    for (i = 0; i < 3; ++i) {
        c[i] = 0.5f * (r_foot[a][i] + r_foot[b][i]);
        d[i] = r_foot[a][i] - r_foot[b][i];
    }
    d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    if (!(d2 > TWO_FEET_MIN_D2)) return 1;            /* feet closer than 1 mm */
    m[0] = wrench[3] - (c[1] * wrench[2] - c[2] * wrench[1]);
    m[1] = wrench[4] - (c[2] * wrench[0] - c[0] * wrench[2]);
    m[2] = wrench[5] - (c[0] * wrench[1] - c[1] * wrench[0]);
    g[0] = (m[1] * d[2] - m[2] * d[1]) / d2;
    g[1] = (m[2] * d[0] - m[0] * d[2]) / d2;
    g[2] = (m[0] * d[1] - m[1] * d[0]) / d2;
    for (i = 0; i < 3; ++i) {
        f[a][i] = 0.5f * wrench[i] + g[i];
        f[b][i] = 0.5f * wrench[i] - g[i];
    }
    return 0;
}

/* Eq. 2.12: w = (0, 0, m g, 0, 0, 0) [N, N m]. */
void pk_wbc_gravity_wrench(const pk_robot_t *rb, float wrench[6])
{
    int i;
    for (i = 0; i < 6; ++i) wrench[i] = 0.0f;
    wrench[2] = rb->mass * PK_G;
}

/* Eq. 2.14 for one leg: tau = -J^T (R^T f); R base -> world, so R^T f is the force in the
 * base frame where the leg Jacobian lives. */
void pk_wbc_leg_tau(const float J[3][3], const float R[3][3], const float f[3], float tau[3])
{
    float fb[3];
    int i, j;
    for (i = 0; i < 3; ++i) fb[i] = R[0][i] * f[0] + R[1][i] * f[1] + R[2][i] * f[2];
    for (j = 0; j < 3; ++j) tau[j] = -(J[0][j] * fb[0] + J[1][j] * fb[1] + J[2][j] * fb[2]);
}

void pk_wbc_tau_ff(const pk_robot_t *rb, const float q[PK_NUM_JOINTS], const float R[3][3],
                   const float f[PK_NUM_LEGS][3], float tau_ff[PK_NUM_JOINTS])
{
    int leg;
    for (leg = 0; leg < PK_NUM_LEGS; ++leg) {
        float J[3][3];
        pk_kin_jacobian(rb, leg, &q[3 * leg], J);
        pk_wbc_leg_tau((const float(*)[3])J, R, f[leg], &tau_ff[3 * leg]);
    }
}

/* Feet by FK (centred on the CoM, rotated to S) and which of them are loaded; returns how many. */
static int stance_feet(const pk_robot_t *rb, const pk_low_state_t *st, const float R[3][3],
                       float p[PK_NUM_LEGS][3], float r[PK_NUM_LEGS][3], int contact[PK_NUM_LEGS])
{
    float d[3];
    int leg, k, n = 0;
    for (leg = 0; leg < PK_NUM_LEGS; ++leg) {
        pk_kin_fk(rb, leg, &st->q[3 * leg], p[leg]);      /* foot in B */
        for (k = 0; k < 3; ++k) d[k] = p[leg][k] - rb->com_offset[k];
        pk_mat_vec(R, d, r[leg]);
        contact[leg] = st->foot_force[leg] > CONTACT_N;
        n += contact[leg];
    }
    return n;
}

/* Landing balance: w -= (m kv v_S, kw w_S), v_B = -(J dq + w_B x p_foot) averaged over the n
 * loaded feet. */
static void balance_wrench(const pk_robot_t *rb, const pk_low_state_t *st, const float R[3][3],
                           const float p[PK_NUM_LEGS][3], const float J[PK_NUM_LEGS][3][3],
                           const int contact[PK_NUM_LEGS], int n, float kv, float kw, float w[6])
{
    float vb[3] = { 0, 0, 0 }, vs[3], ws[3], jv[3], wx[3];
    int leg, k;
    for (leg = 0; leg < PK_NUM_LEGS; ++leg) {
        if (!contact[leg]) continue;
        pk_mat_vec(PK_C3(J[leg]), &st->dq[3 * leg], jv);
        pk_cross(st->gyro, p[leg], wx);
        for (k = 0; k < 3; ++k) vb[k] -= (jv[k] + wx[k]) / (float)n;
    }
    pk_mat_vec(R, vb, vs);
    pk_mat_vec(R, st->gyro, ws);
    for (k = 0; k < 3; ++k) {
        w[k] -= rb->mass * kv * vs[k];
        w[3 + k] -= kw * ws[k];
    }
}

void pk_wbc_stance_ff(const pk_robot_t *rb, const pk_low_state_t *st, const float R[3][3], float kv, float kw,
                      float tau[PK_NUM_JOINTS])
{
    float r[PK_NUM_LEGS][3], f[PK_NUM_LEGS][3], w[6], p[PK_NUM_LEGS][3];
    float J[PK_NUM_LEGS][3][3];                            /* each leg's Jacobian, built once */
    int contact[PK_NUM_LEGS], leg, n, balance = kv > 0.0f || kw > 0.0f;
    int two = balance && rb->land_min_feet <= LS_WRENCH_FEET;
    n = stance_feet(rb, st, R, p, r, contact);
    if (n < (two ? LS_WRENCH_FEET : FULL_WRENCH_FEET)) {
        memset(tau, 0, sizeof(float) * PK_NUM_JOINTS);
        return;
    }
    for (leg = 0; leg < PK_NUM_LEGS; ++leg) pk_kin_jacobian(rb, leg, &st->q[3 * leg], J[leg]);
    pk_wbc_gravity_wrench(rb, w);
    if (balance) balance_wrench(rb, st, R, PK_C3(p), (const float(*)[3][3])J, contact, n, kv, kw, w);
    if ((two ? pk_wbc_force_split_ls(PK_C3(r), contact, w, f) : pk_wbc_force_split(PK_C3(r), contact, w, f))
        != 0) {
        memset(tau, 0, sizeof(float) * PK_NUM_JOINTS);
        return;
    }
    for (leg = 0; leg < PK_NUM_LEGS; ++leg) pk_wbc_leg_tau(PK_C3(J[leg]), R, f[leg], &tau[3 * leg]);
}

void pk_wbc_gravity_comp(const pk_robot_t *rb, const pk_low_state_t *st, const float R[3][3],
                         float tau[PK_NUM_JOINTS])
{
    pk_wbc_stance_ff(rb, st, R, 0.0f, 0.0f, tau);
}
