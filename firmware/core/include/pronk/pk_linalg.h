/* pk_linalg.h - the small dense solver the firmware needs (no heap, n <= PK_LINALG_MAX). */
#ifndef PK_LINALG_H
#define PK_LINALG_H

#define PK_LINALG_MAX 6

/* Solve the n x n system A x = b (A row-major, n <= PK_LINALG_MAX) in place by Gaussian
 * elimination with partial pivoting; A and b are overwritten.  Singular when max|A| is not
 * above FLT_MIN or a pivot is not above rel_tol * max|A| (rel_tol = 0: not above FLT_MIN).
 * Returns 0, or 1 when singular (x is then zeroed). */
int pk_solve(int n, float *A, float *b, float *x, float rel_tol);

#endif
