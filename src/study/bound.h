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
 * truck's.  A figure whose base is round-off is left out; when it is roll
 * (the road is the same under both tracks, as on the bump), the left and
 * right mounts of each axle share one multiplier, so that the schedule is
 * mirror-symmetric like the road and the truck, and cannot buy heave or
 * pitch with a roll the objective does not see (bound_tied).
 *
 * Ceilings (BoundSpec.ceiling) turn the question round: the least J with each
 * figure that has a ceiling at most that, fig_f <= ceiling_f, e.g. every axis 5 % below
 * the better of two controllers.  When no schedule Ipopt finds meets them,
 * the one that comes nearest is returned, and BoundInfo.over says by how
 * much it misses.
 *
 * Single shooting: the whole road is simulated from the equilibrium, and
 * the gradient is the exact adjoint of the discrete step (RK4 of
 * model_step, every clip and branch of the force laws included), so it
 * costs about three simulations whatever the number of multipliers; each
 * ceiling's gradient is one more backward pass over the same forward one.
 * Ipopt (limited-memory quasi-Newton, bounds, and the ceilings as inequality
 * constraints) solves the program.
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
enum { BOUND_HEAVE, BOUND_PITCH, BOUND_ROLL };

/* Below this a reference figure is round-off, not motion: not counted. */
#define BOUND_ROUND_OFF 1e-9

/* 1 when figure f enters J: a cab axis of axes (bit a: axis a; 0: all
 * three), its weighted figure only with iso, and the reference's figure
 * base[f] is motion.  The one rule of the objective, for its callers too. */
int bound_counts(unsigned axes, int iso, int f, const double base[]);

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
    double ceiling[BOUND_NFIG];  /* the most figure f may be (> 0), or 0: none */
} BoundSpec;

typedef struct Bound Bound;

/* 0 when the bound can model actuator act (semi-active, no lag), else -1
 * with a message naming the field. */
int bound_check_actuator(const ActuatorCfg *act, char *err, size_t errlen);

/* Checks the spec and allocates the workspace.  NULL with a message naming
 * what is wrong (an active or lagged actuator, a window without samples,
 * no figure with motion, a ceiling not a positive number) or "out of memory". */
Bound *bound_new(const BoundSpec *s, char *err, size_t errlen);
void bound_free(Bound *b);

/* The program's variables: bound_nvars of them, interval-major, NMOUNT
 * per interval (x[j * NMOUNT + i] is mount i's multiplier over interval
 * j), or when tied two, front axle then rear.  A schedule is always
 * bound_intervals x NMOUNT multipliers, interval-major. */
long bound_nvars(const Bound *b);
long bound_intervals(const Bound *b);

/* 1 when the reference does not roll, so that left and right are tied. */
int bound_tied(const Bound *b);

/* Variables x into schedule r, and a schedule into the variables nearest
 * it (a tied pair gets the mean of its two). */
void bound_schedule(const Bound *b, const double *x, double *r);
void bound_variables(const Bound *b, const double *r, double *x);

/* J at variables x; grad (may be NULL) gets dJ/dx (bound_nvars entries),
 * fig (may be NULL) the BOUND_NFIG figures.  x must lie in the box.
 * Returns J, or NAN if the state went non-finite. */
double bound_eval(Bound *b, const double *x, double *grad, double fig[BOUND_NFIG]);

/* Cab accelerations of the last bound_eval, nsteps x BOUND_NFIG (the
 * accelerations, then their weighted values). */
const double *bound_outputs(const Bound *b);

/* The ceilings as constraints g_i(x) = fig_f / ceiling_f - 1 <= 0, one per
 * figure with a ceiling, in figure order: bound_nceilings of them.  g (may be NULL) gets
 * their values at x, jac (may be NULL) their gradients, row i of
 * bound_nvars entries.  Shares the forward pass of a bound_eval at the
 * same x.  Returns 0, or -1 if the state went non-finite. */
int bound_nceilings(const Bound *b);
int bound_ceilings(Bound *b, const double *x, double *g, double *jac);

/* How far the figures fig miss the ceilings: the largest fig_f /
 * ceiling_f - 1 (<= 0 when all are met), 0 without ceilings. */
double bound_over(const Bound *b, const double fig[BOUND_NFIG]);

/* A ceiling counts as met up to this relative excess (Ipopt's constraint
 * tolerance on g): 1e-4 of it is below a table's four digits. */
#define BOUND_CEILING_TOL 1e-4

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
    long evaluations;  /* simulations (forward passes); a gradient is one backward
                        * pass over the forward pass at its point */
    double j_start, j; /* objective at the start and at the returned schedule */
    double fig[BOUND_NFIG];
    double over;       /* bound_over of fig: <= BOUND_CEILING_TOL when the ceilings are met */
    double cpu_s;      /* process CPU time the solve took */
} BoundInfo;

/* Minimises J from the variables in x (in the box), which get the best
 * point any evaluation met: never worse than the start.  With ceilings, a
 * point that meets them beats one that does not, and of two that do not
 * the one nearer wins.  Returns 0, or -1
 * when Ipopt could not start or the start does not simulate (x is then
 * unchanged); info (may be NULL) is filled either way. */
int bound_solve(Bound *b, double *x, const BoundSolveCfg *cfg, BoundInfo *info);

/* Several starts, since the program is not convex and where Ipopt ends
 * depends on where it starts: each of the n points x[i] (variables, in
 * the box) gets scout_iter iterations, each left with its scout's best
 * in x[i] and its figures in scout[i]; the best of them then goes on to
 * cfg->max_iter iterations in all.  With one start (or scout_iter >=
 * max_iter) every start runs to the cap.  The best is ranked as
 * bound_solve ranks points (ceilings met first, then J).  Returns the index of the
 * winner, whose x holds the result (never worse than any scout's), with
 * info its figures (j_start its start's, iterations its own, cpu_s and
 * evaluations those of the whole); -1 when no start simulates. */
int bound_solve_starts(Bound *b, double *const *x, int n, const BoundSolveCfg *cfg, int scout_iter,
                       BoundInfo *scout, BoundInfo *info);

/* Ipopt's status in words ("stopped at the iteration cap"), for the
 * report: a solve that ended there found a bound, not the optimum. */
const char *bound_status_text(int status);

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
