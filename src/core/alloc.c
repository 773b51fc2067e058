/*
 * alloc.c -- see alloc.h.  The 3x3 inverse is done by GSL's LU.
 */
#include "alloc.h"

#include <gsl/gsl_linalg.h>
#include <math.h>

int alloc_init(Alloc *a, const Params *p)
{
    const double x[NMOUNT] = { p->a1, p->a1, -p->a2, -p->a2 };
    const double y[NMOUNT] = { p->a4, -p->a3, -p->a3, p->a4 };
    double ggt[9], inv[9];
    int sign;
    for (int i = 0; i < NMOUNT; i++) a->G[0][i] = 1, a->G[1][i] = x[i], a->G[2][i] = y[i];
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++) {
            ggt[3 * r + c] = 0;
            for (int i = 0; i < NMOUNT; i++) ggt[3 * r + c] += a->G[r][i] * a->G[c][i];
        }
    gsl_matrix_view m = gsl_matrix_view_array(ggt, 3, 3), mi = gsl_matrix_view_array(inv, 3, 3);
    gsl_permutation *perm = gsl_permutation_alloc(3);
    int rc = -1;
    if (!perm || gsl_linalg_LU_decomp(&m.matrix, perm, &sign)) goto done;
    if (fabs(gsl_linalg_LU_det(&m.matrix, sign)) < 1e-12) goto done;
    if (gsl_linalg_LU_invert(&m.matrix, perm, &mi.matrix)) goto done;
    for (int i = 0; i < NMOUNT; i++)
        for (int c = 0; c < 3; c++) {
            a->pinv[i][c] = 0;
            for (int r = 0; r < 3; r++) a->pinv[i][c] += a->G[r][i] * inv[3 * r + c];
        }
    rc = 0;
done:
    gsl_permutation_free(perm);
    return rc;
}

void alloc_apply(const Alloc *a, const double beta[3], const double tau[3], double u[NMOUNT])
{
    for (int i = 0; i < NMOUNT; i++)
        u[i] = a->pinv[i][0] * beta[0] * tau[0] + a->pinv[i][1] * beta[1] * tau[1] +
               a->pinv[i][2] * beta[2] * tau[2];
}

void alloc_axes(const Alloc *a, const double u[NMOUNT], double tau[3])
{
    for (int r = 0; r < 3; r++) {
        tau[r] = 0;
        for (int i = 0; i < NMOUNT; i++) tau[r] += a->G[r][i] * u[i];
    }
}
