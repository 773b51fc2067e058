/*
 * linear.h -- the truck linearised about static equilibrium.
 *
 * M qdd + C qd + K q = -Jm' u + Jt' Kt w, with dampers at their small-velocity
 * slope and tires at their tangent stiffness.  In state space,
 * x = [q; qd] (20), u = the four mount forces, w = the four road heights,
 * y = cab heave, pitch and roll acceleration:
 *     xdot = A x + Bu u + Bw w,    y = Cy x + Du u + Dw w.
 * Used by the MPC, the LQR plugin, `cablab modes` and frequency responses.
 */
#ifndef CABLAB_LINEAR_H
#define CABLAB_LINEAR_H

#include <gsl/gsl_matrix.h>

#include "model.h"

#define NY 3

typedef struct Linear {
    double M[NQ];              /* diagonal mass */
    double K[NQ][NQ], C[NQ][NQ];
    gsl_matrix *A, *Bu, *Bw;   /* NX x NX, NX x 4, NX x 4 */
    gsl_matrix *Cy, *Du, *Dw;  /* NY x NX, NY x 4, NY x 4 */
} Linear;

/* Allocates and fills; returns 0 or -1 on allocation failure. */
int linear_new(Linear *lin, const Model *m);
void linear_free(Linear *lin);

/* Zero-order-hold discretisation with sample time ts through the matrix
 * exponential of [[A, B], [0, 0]] ts, for B = [Bu Bw].  Ad is NX x NX, Bdu and
 * Bdw NX x 4 (caller-allocated).  Returns 0 or -1. */
int linear_discretize(const Linear *lin, double ts, gsl_matrix *Ad, gsl_matrix *Bdu,
                      gsl_matrix *Bdw);

typedef struct Mode {
    double freq_hz;          /* undamped natural frequency, K phi = w^2 M phi */
    double damping_ratio;    /* phi' C phi / (2 w phi' M phi) */
    char dominant[24];       /* body and direction with most modal kinetic energy */
    double shape[NQ];        /* mass-normalised mode shape */
} Mode;

/* The NQ modes in ascending frequency.  Returns 0 or -1. */
int linear_modes(const Linear *lin, Mode modes[NQ]);

#endif
