/*
 * alloc.h -- turning cab axis commands into four mount forces.
 *
 * Mount forces u act on the cab at the cab-side mount points, so the heave
 * force, pitch moment and roll moment they make are G u, with
 * G = [1 1 1 1; x1..x4; y1..y4] the cab-side geometry.  The allocation is
 * the minimum-norm solution u = G'(G G')^-1 diag(beta) tau (paper Eq. 30's
 * weighted distribution), so G u reproduces beta * tau exactly.
 */
#ifndef CABLAB_ALLOC_H
#define CABLAB_ALLOC_H

#include "params.h"

typedef struct Alloc {
    double G[3][NMOUNT];      /* cab-side geometry */
    double pinv[NMOUNT][3];   /* G'(G G')^-1 */
} Alloc;

/* Returns 0, or -1 if the mounts cannot make all three axes (degenerate). */
int alloc_init(Alloc *a, const Params *p);

/* tau = {heave force [N], pitch moment [N m], roll moment [N m]}. */
void alloc_apply(const Alloc *a, const double beta[3], const double tau[3], double u[NMOUNT]);

/* The axis commands G u that mount forces u produce. */
void alloc_axes(const Alloc *a, const double u[NMOUNT], double tau[3]);

#endif
