/*
 * model.h -- the ten-degree-of-freedom nonlinear truck model.
 *
 * Twelve elements join the bodies: four tires (road to wheel), four frame
 * suspensions (wheel to frame) and four cab mounts (frame to cab).  Each is
 * built from the two points it joins: its compression is a row of a
 * Jacobian over the coordinates, and its force returns through the
 * transpose, so the stiffness and damping matrices are symmetric by
 * construction (the printed moment equations of the paper have sign slips).
 *
 * Coordinates (params.h) are displacements from the unloaded geometry, with
 * gravity acting; the static equilibrium is solved numerically because the
 * tire is nonlinear.  States handed to controllers and metrics are relative
 * to that equilibrium.
 */
#ifndef CABLAB_MODEL_H
#define CABLAB_MODEL_H

#include <stddef.h>

#include "actuator.h"
#include "element.h"
#include "params.h"

enum { E_TIRE = 0, E_SUSP = 4, E_MOUNT = 8, NELEM = 12 };

typedef struct Model {
    Params p;
    double mass[NQ];            /* diagonal of the mass matrix */
    double jac[NELEM][NQ];      /* compression of element e = jac[e] . q (+ road for tires) */
    double k[NELEM];            /* spring rate [N/m]; tires: tangent at static load */
    Damper damper[NELEM];       /* suspension and mount dampers (tires have none) */
    double road0[NWHEEL];       /* road heights of the equilibrium */
    double q0[NQ];              /* static equilibrium */
    int have_eq;                /* q0 holds a solved equilibrium (the next search starts there) */
    double defl0[NELEM];        /* static compressions [m] */
    double f0[NELEM];           /* static element forces [N] */
} Model;

/* What one evaluation of the equations of motion found: the runner keeps
 * the one at the end of each step, and the sensors and the metrics read it
 * instead of evaluating the elements again.  Forces are compressive-positive. */
typedef struct ModelForces {
    double elem[NELEM];             /* total element forces */
    double mount_travel[NMOUNT];    /* compression from static [m] */
    double mount_rate[NMOUNT];      /* compression rate [m/s] */
    double mount_passive[NMOUNT];   /* what the passive mount damper would give */
    double mount_damper[NMOUNT];    /* what the controlled damper gives */
    double mount_excess[NMOUNT];    /* |requested - applied| */
    int on_bumpstop[NMOUNT];
} ModelForces;

/* Builds the model and its static equilibrium on a flat road.  Returns 0, or
 * -1 with a message naming the parameter. */
int model_init(Model *m, const Params *p, char *err, size_t errlen);

/* Solves the static equilibrium for the given road heights into m->q0 (and
 * defl0, f0, k of the tires).  Returns 0, or -1 if the solver fails. */
int model_equilibrium(Model *m, const double road[NWHEEL]);

/* Compressions of every element at configuration q (road for the tires). */
void model_deflections(const Model *m, const double q[NQ], const double road[NWHEEL],
                       double defl[NELEM]);

/* Equations of motion: xdot = f(x, road, u).  u is the requested mount
 * force, applied through the actuator; out (may be NULL) gets the forces. */
void model_deriv(const Model *m, const double x[NX], const double road[NWHEEL],
                 const ActuatorCfg *act, const double u[NMOUNT],
                 double xdot[NX], ModelForces *out);

/* One classical Runge-Kutta step of length dt; the road moves linearly from
 * road_a to road_b over the step, the request u is held (zero-order hold). */
void model_step(const Model *m, double x[NX], const double road_a[NWHEEL],
                const double road_b[NWHEEL], const ActuatorCfg *act,
                const double u[NMOUNT], double dt);

/* Total energy relative to equilibrium for the undamped linear system
 * (kinetic plus quadratic potential), used by tests and docs. */
double model_energy(const Model *m, const double x[NX]);

#endif
