/*
 * boundlane.h -- the lane "bound" of a run: the clairvoyant semi-active
 * optimum on the run's road (bound.h), found before the run and replayed
 * in it as one more lane, for `cablab bound` and `cablab run --bound`.
 */
#ifndef CABLAB_BOUNDLANE_H
#define CABLAB_BOUNDLANE_H

#include <stdio.h>

#include "run.h"

#define BOUND_LANE_MAX_STARTS 8

typedef struct BoundLaneCfg {
    double grid_ms;      /* control interval [ms]: a whole number of steps; 0: one step */
    int max_iter;        /* Ipopt iterations */
    int starts;          /* the best this many controllers' schedules are the starts
                          * (1 .. BOUND_LANE_MAX_STARTS) */
    int iso;             /* the ISO 2631 weighted figures enter the objective */
    unsigned axes;       /* bit a: cab axis a (heave, pitch, roll) counts */
    const char *below;   /* NULL, or controllers "skyhook,lqr" (borrowed): every
                          * figure J counts at most the lowest of theirs ... */
    double margin;       /* ... less this many per cent */
    int quiet;           /* no progress lines on stderr */
} BoundLaneCfg;

/* The defaults of `cablab bound` and `run --bound`. */
void bound_lane_cfg_default(BoundLaneCfg *c);

/* A list of axes, "heave,roll", into cfg.axes; -1 with a message naming
 * what is not an axis. */
int bound_lane_axes(const char *list, unsigned *mask, char *err, size_t errlen);

typedef struct BoundLane BoundLane;

/* Runs r's scenario once (its controllers and passive, which is added when
 * it is not listed), sets the ceilings of cfg->below from their figures
 * there, solves for the optimum from the schedules of the
 * cfg->starts controllers that did best on the objective (each a short
 * budget, the best on to the cap: bound_solve_starts), then rebuilds r's Sim from
 * t = 0 with the replay as a last lane named "bound": run it to the end
 * as any run.  Returns EXIT_OK with *out set (the caller's to free, after
 * the Sim's last report), or a status with a message and *out NULL (a
 * name of cfg->below that is no controller of the run: EXIT_INPUT); r's
 * Sim may then have run. */
int bound_lane_attach(Run *r, const BoundLaneCfg *cfg, BoundLane **out, char *err, size_t errlen);
void bound_lane_free(BoundLane *bl);

/* After the run: the solve in one line, then per axis each controller's
 * share of the possible reduction, (passive - it) / (passive - bound),
 * then each ceiling against the replay's figure, and whether all are met. */
void bound_lane_print(FILE *f, BoundLane *bl);

/* The replayed objective and the optimiser's prediction of it. */
void bound_lane_objective(const BoundLane *bl, double *predicted, double *replayed);

#endif
