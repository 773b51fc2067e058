/*
 * lqr.c -- the DARE by the structure-preserving doubling algorithm.
 *
 * Plain Riccati iteration converges at the rate of the slowest closed-loop
 * mode, thousands of steps for a cab mode of 0.7 Hz sampled at 5 ms;
 * doubling squares that rate each iteration, so a few dozen suffice.  The
 * cross term S is removed first by u = v - R^-1 S' x.
 */
#include "lqr.h"

#include <gsl/gsl_blas.h>
#include <gsl/gsl_linalg.h>
#include <math.h>

#define LQR_MAX_ITER 100
#define LQR_TOL 1e-13   /* relative change of P between doublings */

/* max |m_ij|, or infinity when an entry is not finite (fmax would drop a
 * NaN, and a NaN in P would then pass for convergence). */
static double max_abs(const gsl_matrix *m)
{
    double v = 0;
    for (size_t i = 0; i < m->size1; i++)
        for (size_t j = 0; j < m->size2; j++) {
            double a = fabs(gsl_matrix_get(m, i, j));
            if (!isfinite(a)) return INFINITY;
            v = fmax(v, a);
        }
    return v;
}

/* out = inv(M) * X through LU; M is overwritten. */
static int solve_into(gsl_matrix *M, const gsl_matrix *X, gsl_matrix *out, gsl_permutation *p)
{
    int sign;
    if (gsl_linalg_LU_decomp(M, p, &sign)) return -1;
    for (size_t j = 0; j < X->size2; j++) {
        gsl_vector_const_view col = gsl_matrix_const_column(X, j);
        gsl_vector_view o = gsl_matrix_column(out, j);
        if (gsl_linalg_LU_solve(M, p, &col.vector, &o.vector)) return -1;
    }
    return 0;
}

/* K = (R + B'PB)^-1 (B'PA + S'). */
static int gain(const gsl_matrix *A, const gsl_matrix *B, const gsl_matrix *R,
                const gsl_matrix *S, const gsl_matrix *P, gsl_matrix *K)
{
    size_t n = A->size1, m = B->size2;
    gsl_matrix *PB = gsl_matrix_alloc(n, m), *W = gsl_matrix_alloc(m, m), *V = gsl_matrix_alloc(m, n);
    gsl_permutation *perm = gsl_permutation_alloc(m);
    int rc = -1;
    if (!PB || !W || !V || !perm) goto done;
    gsl_blas_dgemm(CblasNoTrans, CblasNoTrans, 1, P, B, 0, PB);
    gsl_matrix_memcpy(W, R);
    gsl_blas_dgemm(CblasTrans, CblasNoTrans, 1, B, PB, 1, W);
    gsl_blas_dgemm(CblasTrans, CblasNoTrans, 1, PB, A, 0, V);      /* B'PA (P symmetric) */
    if (S)
        for (size_t i = 0; i < m; i++)
            for (size_t j = 0; j < n; j++) *gsl_matrix_ptr(V, i, j) += gsl_matrix_get(S, j, i);
    rc = solve_into(W, V, K, perm);
done:
    gsl_matrix_free(PB);
    gsl_matrix_free(W);
    gsl_matrix_free(V);
    gsl_permutation_free(perm);
    return rc;
}

int lqr_dare(const gsl_matrix *A, const gsl_matrix *B, const gsl_matrix *Q,
             const gsl_matrix *R, const gsl_matrix *S, gsl_matrix *P, gsl_matrix *K)
{
    size_t n = A->size1, m = B->size2;
    gsl_matrix *Ak = gsl_matrix_alloc(n, n), *G = gsl_matrix_alloc(n, n), *H = gsl_matrix_alloc(n, n);
    gsl_matrix *RiBt = gsl_matrix_alloc(m, n), *RiSt = gsl_matrix_alloc(m, n);
    gsl_matrix *W = gsl_matrix_alloc(n, n), *T1 = gsl_matrix_alloc(n, n), *T2 = gsl_matrix_alloc(n, n);
    gsl_matrix *T3 = gsl_matrix_alloc(n, n), *Rc = gsl_matrix_alloc(m, m);
    gsl_permutation *pn = gsl_permutation_alloc(n), *pm = gsl_permutation_alloc(m);
    int rc = -1;
    if (!Ak || !G || !H || !RiBt || !RiSt || !W || !T1 || !T2 || !T3 || !Rc || !pn || !pm) goto done;

    /* R^-1 B' and R^-1 S' */
    gsl_matrix *Bt = gsl_matrix_alloc(m, n);
    if (!Bt) goto done;
    gsl_matrix_transpose_memcpy(Bt, B);
    gsl_matrix_memcpy(Rc, R);
    int bad = solve_into(Rc, Bt, RiBt, pm);
    if (S && !bad) {
        gsl_matrix_transpose_memcpy(Bt, S);
        gsl_matrix_memcpy(Rc, R);
        bad = solve_into(Rc, Bt, RiSt, pm);
    }
    gsl_matrix_free(Bt);
    if (bad) goto done;

    /* A0 = A - B R^-1 S', G0 = B R^-1 B', H0 = Q - S R^-1 S' */
    gsl_matrix_memcpy(Ak, A);
    gsl_matrix_memcpy(H, Q);
    if (S) {
        gsl_blas_dgemm(CblasNoTrans, CblasNoTrans, -1, B, RiSt, 1, Ak);
        gsl_blas_dgemm(CblasNoTrans, CblasNoTrans, -1, S, RiSt, 1, H);
    }
    gsl_blas_dgemm(CblasNoTrans, CblasNoTrans, 1, B, RiBt, 0, G);

    for (int it = 0; it < LQR_MAX_ITER; it++) {
        /* W = I + G H; T1 = W^-1 A; T2 = W^-1 G */
        gsl_matrix_set_identity(W);
        gsl_blas_dgemm(CblasNoTrans, CblasNoTrans, 1, G, H, 1, W);
        gsl_matrix_memcpy(T3, W);
        if (solve_into(T3, Ak, T1, pn)) goto done;
        gsl_matrix_memcpy(T3, W);
        if (solve_into(T3, G, T2, pn)) goto done;
        /* H += A' H T1 ; G += A T2 A' ; A = A T1 */
        double before = max_abs(H);
        /* H grows without bound: no stabilising solution */
        if (!isfinite(before)) goto done;
        gsl_blas_dgemm(CblasNoTrans, CblasNoTrans, 1, H, T1, 0, W);
        gsl_matrix_memcpy(T3, H);
        gsl_blas_dgemm(CblasTrans, CblasNoTrans, 1, Ak, W, 1, H);
        gsl_matrix_sub(T3, H);
        gsl_blas_dgemm(CblasNoTrans, CblasTrans, 1, T2, Ak, 0, W);
        gsl_blas_dgemm(CblasNoTrans, CblasNoTrans, 1, Ak, W, 1, G);
        gsl_blas_dgemm(CblasNoTrans, CblasNoTrans, 1, Ak, T1, 0, W);
        gsl_matrix_memcpy(Ak, W);
        if (max_abs(T3) <= LQR_TOL * fmax(before, 1e-300)) {
            /* symmetrise against round-off */
            for (size_t i = 0; i < n; i++)
                for (size_t j = 0; j < n; j++)
                    gsl_matrix_set(P, i, j, 0.5 * (gsl_matrix_get(H, i, j) + gsl_matrix_get(H, j, i)));
            rc = K ? gain(A, B, R, S, P, K) : 0;
            goto done;
        }
    }
done:
    gsl_matrix_free(Ak), gsl_matrix_free(G), gsl_matrix_free(H);
    gsl_matrix_free(RiBt), gsl_matrix_free(RiSt);
    gsl_matrix_free(W), gsl_matrix_free(T1), gsl_matrix_free(T2), gsl_matrix_free(T3), gsl_matrix_free(Rc);
    gsl_permutation_free(pn), gsl_permutation_free(pm);
    return rc;
}

double lqr_residual(const gsl_matrix *A, const gsl_matrix *B, const gsl_matrix *Q,
                    const gsl_matrix *R, const gsl_matrix *S, const gsl_matrix *P)
{
    size_t n = A->size1, m = B->size2;
    gsl_matrix *K = gsl_matrix_alloc(m, n), *PB = gsl_matrix_alloc(n, m), *M = gsl_matrix_alloc(n, m);
    gsl_matrix *Res = gsl_matrix_alloc(n, n), *PA = gsl_matrix_alloc(n, n);
    double r = INFINITY;
    if (!K || !PB || !M || !Res || !PA || gain(A, B, R, S, P, K)) goto done;
    /* Res = Q + A'PA - (A'PB + S) K - P */
    gsl_matrix_memcpy(Res, Q);
    gsl_matrix_sub(Res, P);
    gsl_blas_dgemm(CblasNoTrans, CblasNoTrans, 1, P, A, 0, PA);
    gsl_blas_dgemm(CblasTrans, CblasNoTrans, 1, A, PA, 1, Res);
    gsl_blas_dgemm(CblasNoTrans, CblasNoTrans, 1, P, B, 0, PB);
    gsl_blas_dgemm(CblasTrans, CblasNoTrans, 1, A, PB, 0, M);
    if (S) gsl_matrix_add(M, S);
    gsl_blas_dgemm(CblasNoTrans, CblasNoTrans, -1, M, K, 1, Res);
    r = max_abs(Res) / fmax(max_abs(P), 1e-300);
done:
    gsl_matrix_free(K), gsl_matrix_free(PB), gsl_matrix_free(M), gsl_matrix_free(Res), gsl_matrix_free(PA);
    return r;
}
