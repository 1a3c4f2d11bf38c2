/* pk_linalg.c - Gaussian elimination with partial pivoting (see pk_linalg.h). */
#include <float.h>
#include <math.h>
#include "pronk/pk_linalg.h"

int pk_solve(int n, float *A, float *b, float *x, float rel_tol)
{
    int i, j, k;
    float amax = 0.0f, tol;
    for (i = 0; i < n * n; ++i)
        if (fabsf(A[i]) > amax) amax = fabsf(A[i]);
    tol = rel_tol > 0.0f ? rel_tol * amax : FLT_MIN;
    if (!(amax > FLT_MIN) || n > PK_LINALG_MAX) goto singular;
    for (k = 0; k < n; ++k) {
        int piv = k;
        float m = fabsf(A[k * n + k]);
        for (i = k + 1; i < n; ++i)
            if (fabsf(A[i * n + k]) > m) {
                m = fabsf(A[i * n + k]);
                piv = i;
            }
        if (!(m > tol)) goto singular;
        if (piv != k) {
            for (j = 0; j < n; ++j) {
                float t = A[k * n + j];
                A[k * n + j] = A[piv * n + j];
                A[piv * n + j] = t;
            }
            {
                float t = b[k];
                b[k] = b[piv];
                b[piv] = t;
            }
        }
        for (i = k + 1; i < n; ++i) {
            const float f = A[i * n + k] / A[k * n + k];
            for (j = k; j < n; ++j) A[i * n + j] -= f * A[k * n + j];
            b[i] -= f * b[k];
        }
    }
    for (i = n - 1; i >= 0; --i) {
        float s = b[i];
        for (j = i + 1; j < n; ++j) s -= A[i * n + j] * x[j];
        x[i] = s / A[i * n + i];
    }
    return 0;
singular:
    for (i = 0; i < n; ++i) x[i] = 0.0f;
    return 1;
}
