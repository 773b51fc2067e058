/*
 * lqr.h -- the discrete algebraic Riccati equation and the LQR gain.
 *
 * For x+ = A x + B u and the stage cost x'Qx + 2 x'S u + u'Ru, P solves
 *   P = Q + A'PA - (A'PB + S)(R + B'PB)^-1 (B'PA + S'),
 * and u = -K x with K = (R + B'PB)^-1 (B'PA + S') is optimal over an infinite
 * horizon.  The MPC takes P as its terminal cost, so that its short horizon
 * stands for the whole future; the LQR plugin takes K.
 */
#ifndef CABLAB_LQR_H
#define CABLAB_LQR_H

#include <gsl/gsl_matrix.h>

/* Solves for P (n x n, caller-allocated); S may be NULL.  K (m x n) may be
 * NULL.  Returns 0, or -1 when the iteration does not converge. */
int lqr_dare(const gsl_matrix *A, const gsl_matrix *B, const gsl_matrix *Q,
             const gsl_matrix *R, const gsl_matrix *S, gsl_matrix *P, gsl_matrix *K);

/* max |residual of the Riccati equation| / max |P|, for tests. */
double lqr_residual(const gsl_matrix *A, const gsl_matrix *B, const gsl_matrix *Q,
                    const gsl_matrix *R, const gsl_matrix *S, const gsl_matrix *P);

#endif
