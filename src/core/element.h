/*
 * element.h -- force laws of the model's elements: the nonlinear dampers
 * and the nonlinear tire.
 *
 * The paper's fits keep their own units: dampers take mm/s and give N, the
 * tire takes mm or cm (vehicle.tire_fit_unit) and gives N.  These functions take SI (m/s, m) and return N,
 * so that no other file needs to know about the fits' units.
 */
#ifndef CABLAB_ELEMENT_H
#define CABLAB_ELEMENT_H

#include "params.h"

/* Fits are trusted up to this speed; beyond it the force continues along a
 * straight line (see damper_init). */
#define DAMPER_FIT_LIMIT_MMS 500.0

typedef struct DamperSide {
    double c[3];        /* c1, c2, c3 of F = c1 v^3 + c2 v^2 + c3 v (v in mm/s) */
    double v_e;         /* end of the trusted range [mm/s] */
    double f_e, slope;  /* force [N] and slope [N/(mm/s)] at v_e */
} DamperSide;

typedef struct Damper {
    DamperSide comp, tens;
} Damper;

/* Prepares a damper from its fit.  Returns 0, or -1 if a fit does not start
 * by rising (c3 <= 0), which no real damper does. */
int damper_init(Damper *d, const DamperFit *fit);

/* Signed force [N] for relative velocity v [m/s], compression positive; it
 * opposes v, is continuous, and never falls as |v| grows. */
double damper_force(const Damper *d, double v);

/* Slope at v = 0 [N s/m]: the mean of compression and tension c3. */
double damper_slope0(const Damper *d);

/* Tire force [N] at compression x [m]: zero when x <= 0 (lift-off). */
double tire_force(const Params *p, double x);

/* Tangent stiffness [N/m] at compression x (zero in lift-off). */
double tire_stiffness(const Params *p, double x);

#endif
