/* pk_linalg.h - the small dense algebra the firmware needs (no heap): 3-vectors and row-major
 * 3x3 matrices, and a solver for n <= PK_LINALG_MAX.
 * The 3-vector / 3x3 helpers are static inline: they sit in the inner loops of the predictive
 * check and the stance feed-forward, where a call per product would cost time (tests/timing). */
#ifndef PK_LINALG_H
#define PK_LINALG_H

#define PK_LINALG_MAX 6

/* Strict C99 does not convert float (*)[3] to const float (*)[3] implicitly (C2x does). */
#define PK_C3(x) ((const float(*)[3])(x))

/* o = R v */
static inline void pk_mat_vec(const float (*R)[3], const float v[3], float o[3])
{
    int i;
    for (i = 0; i < 3; ++i) o[i] = R[i][0] * v[0] + R[i][1] * v[1] + R[i][2] * v[2];
}

/* o = R^T v */
static inline void pk_matT_vec(const float (*R)[3], const float v[3], float o[3])
{
    int i;
    for (i = 0; i < 3; ++i) o[i] = R[0][i] * v[0] + R[1][i] * v[1] + R[2][i] * v[2];
}

/* C = A B */
static inline void pk_mat_mul(const float (*A)[3], const float (*B)[3], float C[3][3])
{
    int i, k;
    for (i = 0; i < 3; ++i)
        for (k = 0; k < 3; ++k) C[i][k] = A[i][0] * B[0][k] + A[i][1] * B[1][k] + A[i][2] * B[2][k];
}

/* o = a x b */
static inline void pk_cross(const float a[3], const float b[3], float o[3])
{
    o[0] = a[1] * b[2] - a[2] * b[1];
    o[1] = a[2] * b[0] - a[0] * b[2];
    o[2] = a[0] * b[1] - a[1] * b[0];
}

/* x limited to [lo, hi] */
static inline float pk_clampf(float x, float lo, float hi) { return x < lo ? lo : (x > hi ? hi : x); }

/* Solve the n x n system A x = b (A row-major, n <= PK_LINALG_MAX) in place by Gaussian
 * elimination with partial pivoting; A and b are overwritten.  Singular when max|A| is not
 * above FLT_MIN or a pivot is not above rel_tol * max|A| (rel_tol = 0: not above FLT_MIN).
 * Returns 0, or 1 when singular (x is then zeroed). */
int pk_solve(int n, float *A, float *b, float *x, float rel_tol);

#endif
