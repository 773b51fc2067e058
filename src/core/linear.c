/*
 * linear.c -- linearisation, zero-order-hold discretisation and modes.
 *
 * K and C are assembled from the same element rows as the nonlinear model,
 * K = sum k_e J_e' J_e, so their symmetry is structural.  The discretisation
 * and the eigenproblem are GSL's: gsl_linalg_exponential_ss for the matrix
 * exponential and gsl_eigen_gensymmv for K phi = w^2 M phi.
 */
#include "linear.h"

#include <gsl/gsl_eigen.h>
#include <gsl/gsl_linalg.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

static void assemble(Linear *lin, const Model *m)
{
    memset(lin->K, 0, sizeof lin->K);
    memset(lin->C, 0, sizeof lin->C);
    for (int e = 0; e < NELEM; e++) {
        double c = e < E_SUSP ? 0 : damper_slope0(&m->damper[e]);
        for (int i = 0; i < NQ; i++)
            for (int j = 0; j < NQ; j++) {
                double jj = m->jac[e][i] * m->jac[e][j];
                lin->K[i][j] += m->k[e] * jj;
                lin->C[i][j] += c * jj;
            }
    }
    memcpy(lin->M, m->mass, sizeof lin->M);
}

int linear_new(Linear *lin, const Model *m)
{
    memset(lin, 0, sizeof *lin);
    lin->A = gsl_matrix_calloc(NX, NX);
    lin->Bu = gsl_matrix_calloc(NX, NMOUNT);
    lin->Bw = gsl_matrix_calloc(NX, NWHEEL);
    lin->Cy = gsl_matrix_calloc(NY, NX);
    lin->Du = gsl_matrix_calloc(NY, NMOUNT);
    lin->Dw = gsl_matrix_calloc(NY, NWHEEL);
    if (!lin->A || !lin->Bu || !lin->Bw || !lin->Cy || !lin->Du || !lin->Dw) {
        linear_free(lin);
        return -1;
    }
    assemble(lin, m);
    for (int i = 0; i < NQ; i++) {
        gsl_matrix_set(lin->A, (size_t)i, (size_t)(NQ + i), 1);
        for (int j = 0; j < NQ; j++) {
            gsl_matrix_set(lin->A, (size_t)(NQ + i), (size_t)j, -lin->K[i][j] / lin->M[i]);
            gsl_matrix_set(lin->A, (size_t)(NQ + i), (size_t)(NQ + j), -lin->C[i][j] / lin->M[i]);
        }
        /* a mount force is compressive: generalised force -J' u */
        for (int k = 0; k < NMOUNT; k++)
            gsl_matrix_set(lin->Bu, (size_t)(NQ + i), (size_t)k, -m->jac[E_MOUNT + k][i] / lin->M[i]);
        /* the road compresses the tire: generalised force -J_t' k_t w */
        for (int k = 0; k < NWHEEL; k++)
            gsl_matrix_set(lin->Bw, (size_t)(NQ + i), (size_t)k,
                           -m->jac[E_TIRE + k][i] * m->k[E_TIRE + k] / lin->M[i]);
    }
    /* outputs: the cab rows of the acceleration half */
    for (int r = 0; r < NY; r++) {
        size_t row = (size_t)(NQ + Q_ZC + r);
        for (size_t j = 0; j < NX; j++) gsl_matrix_set(lin->Cy, (size_t)r, j, gsl_matrix_get(lin->A, row, j));
        for (size_t k = 0; k < NMOUNT; k++) {
            gsl_matrix_set(lin->Du, (size_t)r, k, gsl_matrix_get(lin->Bu, row, k));
            gsl_matrix_set(lin->Dw, (size_t)r, k, gsl_matrix_get(lin->Bw, row, k));
        }
    }
    return 0;
}

void linear_free(Linear *lin)
{
    gsl_matrix_free(lin->A);
    gsl_matrix_free(lin->Bu);
    gsl_matrix_free(lin->Bw);
    gsl_matrix_free(lin->Cy);
    gsl_matrix_free(lin->Du);
    gsl_matrix_free(lin->Dw);
    memset(lin, 0, sizeof *lin);
}

int linear_discretize(const Linear *lin, double ts, gsl_matrix *Ad, gsl_matrix *Bdu,
                      gsl_matrix *Bdw)
{
    const size_t n = NX + NMOUNT + NWHEEL;
    gsl_matrix *aug = gsl_matrix_calloc(n, n), *ex = gsl_matrix_alloc(n, n);
    int rc = -1;
    if (!aug || !ex) goto done;
    for (size_t i = 0; i < NX; i++) {
        for (size_t j = 0; j < NX; j++) gsl_matrix_set(aug, i, j, gsl_matrix_get(lin->A, i, j) * ts);
        for (size_t k = 0; k < NMOUNT; k++) gsl_matrix_set(aug, i, NX + k, gsl_matrix_get(lin->Bu, i, k) * ts);
        for (size_t k = 0; k < NWHEEL; k++)
            gsl_matrix_set(aug, i, NX + NMOUNT + k, gsl_matrix_get(lin->Bw, i, k) * ts);
    }
    if (gsl_linalg_exponential_ss(aug, ex, GSL_PREC_DOUBLE)) goto done;
    for (size_t i = 0; i < NX; i++) {
        for (size_t j = 0; j < NX; j++) gsl_matrix_set(Ad, i, j, gsl_matrix_get(ex, i, j));
        for (size_t k = 0; k < NMOUNT; k++) gsl_matrix_set(Bdu, i, k, gsl_matrix_get(ex, i, NX + k));
        for (size_t k = 0; k < NWHEEL; k++) gsl_matrix_set(Bdw, i, k, gsl_matrix_get(ex, i, NX + NMOUNT + k));
    }
    rc = 0;
done:
    gsl_matrix_free(aug);
    gsl_matrix_free(ex);
    return rc;
}

/* Names the mode by where its kinetic energy lies: a wheel pair (in phase is
 * heave, opposed is roll) or one body direction. */
static void name_mode(const Linear *lin, const double *phi, char *out, size_t len)
{
    static const char *const body[] = { "frame heave", "frame pitch", "frame roll",
                                        "cab heave", "cab pitch", "cab roll" };
    double best = -1;
    int arg = 0;
    double ek[NQ];
    for (int j = 0; j < NQ; j++) ek[j] = lin->M[j] * phi[j] * phi[j];
    double groups[8] = { ek[0] + ek[1], ek[2] + ek[3], ek[4], ek[5], ek[6], ek[7], ek[8], ek[9] };
    for (int g = 0; g < 8; g++)
        if (groups[g] > best) best = groups[g], arg = g;
    if (arg < 2) {
        int a = arg ? Q_ZW4 : Q_ZW1, b = arg ? Q_ZW3 : Q_ZW2;   /* left, right */
        snprintf(out, len, "%s wheels %s", arg ? "rear" : "front",
                 phi[a] * phi[b] >= 0 ? "heave" : "roll");
    } else {
        snprintf(out, len, "%s", body[arg - 2]);
    }
}

int linear_modes(const Linear *lin, Mode modes[NQ])
{
    gsl_matrix *K = gsl_matrix_alloc(NQ, NQ), *M = gsl_matrix_calloc(NQ, NQ);
    gsl_matrix *V = gsl_matrix_alloc(NQ, NQ);
    gsl_vector *w2 = gsl_vector_alloc(NQ);
    gsl_eigen_gensymmv_workspace *ws = gsl_eigen_gensymmv_alloc(NQ);
    int rc = -1;
    if (!K || !M || !V || !w2 || !ws) goto done;
    for (size_t i = 0; i < NQ; i++) {
        for (size_t j = 0; j < NQ; j++) gsl_matrix_set(K, i, j, lin->K[i][j]);
        gsl_matrix_set(M, i, i, lin->M[i]);
    }
    if (gsl_eigen_gensymmv(K, M, w2, V, ws)) goto done;
    gsl_eigen_gensymmv_sort(w2, V, GSL_EIGEN_SORT_VAL_ASC);
    for (int k = 0; k < NQ; k++) {
        double w = sqrt(fmax(0.0, gsl_vector_get(w2, (size_t)k)));
        double phi[NQ], pcp = 0, pmp = 0;
        for (int i = 0; i < NQ; i++) phi[i] = gsl_matrix_get(V, (size_t)i, (size_t)k);
        for (int i = 0; i < NQ; i++) {
            pmp += lin->M[i] * phi[i] * phi[i];
            for (int j = 0; j < NQ; j++) pcp += phi[i] * lin->C[i][j] * phi[j];
        }
        modes[k].freq_hz = w / (2 * M_PI);
        modes[k].damping_ratio = w > 0 ? pcp / (2 * w * pmp) : 0;
        memcpy(modes[k].shape, phi, sizeof phi);
        name_mode(lin, phi, modes[k].dominant, sizeof modes[k].dominant);
    }
    rc = 0;
done:
    gsl_matrix_free(K);
    gsl_matrix_free(M);
    gsl_matrix_free(V);
    gsl_vector_free(w2);
    gsl_eigen_gensymmv_free(ws);
    return rc;
}
