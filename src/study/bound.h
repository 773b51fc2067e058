/*
 * bound.h -- the clairvoyant semi-active optimum: the best damper schedule
 * on a road known in advance, as a nonlinear program.
 *
 * The decision is a multiplier r of the passive mount damper force, per
 * mount, piecewise constant on a control grid of `grid` simulation steps.
 * At every step the request is u = (r - 1) x passive(v), v the mount's
 * velocity at the step's start, held over the step and clipped into the
 * band [soft, hard] x passive by the actuator at every stage of the
 * integrator: exactly what a controller asking for r x passive gets in
 * the simulation (sim.c), so a schedule replayed there (bound_replay_new)
 * reproduces the figures predicted here, and the damper never leaves its
 * band whatever r is.  The box of r (bound_box) reaches BOUND_REACH band
 * widths beyond [soft, hard]: a request past the band's end holds the
 * force on that end while the velocity grows within a step, as the
 * clipped controllers' requests do; r inside [soft, hard] alone cannot,
 * and a clipped skyhook's schedule then loses 4 % on class A, an MPC's
 * 20 % on the bump (measured, docs/controllers.md).
 *
 * The objective is the one `cablab tune` minimises against the passive
 * truck: the mean over the counted figures f of fig_f / base_f, fig_f the
 * RMS of the cab heave, pitch and roll acceleration (and with iso their
 * ISO 2631-1 weighted RMS) over the counted samples, base_f the passive
 * truck's.  A figure whose base is round-off (no roll on a symmetric bump)
 * is left out.
 *
 * Single shooting: the whole road is simulated from the equilibrium, and
 * the gradient is the exact adjoint of the discrete step (RK4 of
 * model_step, every clip and branch of the force laws included), so it
 * costs about three simulations whatever the number of multipliers.
 * Ipopt (limited-memory quasi-Newton, bounds only) solves the program.
 *
 * A Bound is not shared between threads; the model and road it is given
 * are borrowed and must outlive it.
 */
#ifndef CABLAB_BOUND_H
#define CABLAB_BOUND_H

#include <stddef.h>

#include "actuator.h"
#include "ctrl.h"
#include "model.h"

/* Figures of the objective, in this order: RMS heave, pitch, roll, then
 * their ISO 2631-1 weighted RMS (heave Wk, pitch and roll We). */
#define BOUND_NAXES 3
#define BOUND_NFIG (2 * BOUND_NAXES)

/* Below this a reference figure is round-off, not motion: not counted. */
#define BOUND_ROUND_OFF 1e-9

typedef enum {
    BOUND_NONLINEAR,   /* the truck of model.c, stepped as sim.c steps it */
    BOUND_LINEAR       /* its linearisation (linear.c), zero-order hold at dt:
                        * a small smooth case to check the solver on */
} BoundPlant;

typedef struct BoundSpec {
    const Model *model;          /* borrowed; its q0 is the starting state */
    ActuatorCfg act;             /* semi-active, no lag */
    BoundPlant plant;
    double dt;                   /* simulation step [s] */
    long nsteps;                 /* steps simulated */
    const double *road;          /* (nsteps + 1) x NWHEEL heights, one row per
                                  * step boundary, as the simulation saw them */
    long grid;                   /* steps per control interval (>= 1) */
    long first;                  /* samples 0 .. first - 1 (output after step k
                                  * is sample k) are not counted: the settle */
    int iso;                     /* the weighted figures enter J too */
    unsigned axes;               /* bit a: axis a (and its weighted figure) counts;
                                  * 0: all three */
    double base[BOUND_NFIG];     /* the reference's figures (the passive truck's) */
} BoundSpec;

typedef struct Bound Bound;

/* 0 when the bound can model actuator act (semi-active, no lag), else -1
 * with a message naming the field. */
int bound_check_actuator(const ActuatorCfg *act, char *err, size_t errlen);

/* Checks the spec and allocates the workspace.  NULL with a message naming
 * what is wrong (an active or lagged actuator, a window without samples,
 * no figure with motion) or "out of memory". */
Bound *bound_new(const BoundSpec *s, char *err, size_t errlen);
void bound_free(Bound *b);

/* Multipliers of a schedule: intervals x NMOUNT, interval-major
 * (r[j * NMOUNT + i] is mount i's over interval j). */
long bound_nvars(const Bound *b);
long bound_intervals(const Bound *b);

/* J at schedule r; grad (may be NULL) gets dJ/dr (bound_nvars entries),
 * fig (may be NULL) the BOUND_NFIG figures.  r must lie in the box.
 * Returns J, or NAN if the state went non-finite. */
double bound_eval(Bound *b, const double *r, double *grad, double fig[BOUND_NFIG]);

/* Cab accelerations of the last bound_eval, nsteps x BOUND_NAXES. */
const double *bound_outputs(const Bound *b);

/* The box of the multipliers: on the nonlinear truck [soft, hard] widened
 * by BOUND_REACH x (hard - soft) on either side (half a width reproduces
 * the controllers' schedules within 0.2 %, a whole one no better); on the
 * linear one, which has no clip, the band [soft, hard] itself. */
#define BOUND_REACH 0.5
void bound_box(const BoundSpec *s, double *lo, double *hi);

typedef struct BoundSolveCfg {
    int max_iter;      /* Ipopt iterations */
    double tol;        /* Ipopt's (scaled) optimality tolerance */
} BoundSolveCfg;

typedef struct BoundInfo {
    int status;        /* Ipopt's ApplicationReturnStatus */
    int iterations;
    long evaluations;  /* simulations, gradients included */
    double j_start, j; /* objective at the start and at the returned schedule */
    double fig[BOUND_NFIG];
    double cpu_s;      /* process CPU time the solve took */
} BoundInfo;

/* Minimises J from the schedule in r (in the box), which gets the best
 * schedule any evaluation met: never worse than the start.  Returns 0, or
 * -1 when Ipopt could not start or the start does not simulate (r is then
 * unchanged); info (may be NULL) is filled either way. */
int bound_solve(Bound *b, double *r, const BoundSolveCfg *cfg, BoundInfo *info);

/* What the replay writes into its result beside the metrics (may be NULL):
 * the caller's figures of the solve, called with ud from the Ctrl's emit. */
typedef void (*BoundEmit)(void *ud, Emit *e);

/* The controller "bound": it plays schedule r (copied; nint intervals of
 * grid steps) open loop, at step k asking for (r - 1) x passive of
 * interval k / grid (the last one beyond the end).  emit (may be NULL;
 * ud borrowed) writes its figures into its result.  NULL when out of
 * memory. */
Ctrl *bound_replay_new(const double *r, long nint, long grid, BoundEmit emit, void *ud);

#endif
