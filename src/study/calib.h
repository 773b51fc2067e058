/*
 * calib.h -- fitting vehicle parameters to measured band-passed RMS values
 * at several speeds: what `cablab calibrate` runs, and what the model
 * selection of `cablab validate --report` runs for each candidate truck.
 *
 * The fit is a maximum a posteriori estimate.  Two or three RMS values
 * cannot pin many parameters, so each parameter carries a prior: centred on
 * its start (a typical value), with a standard deviation of a factor of 2 at
 * two deviations for a positive parameter (log space), a quarter of its
 * span otherwise.  The data enter as r_i = ln(S_i / M_i) / sigma_i, where
 * sigma_i is the standard error of ln S_i over the roads at the start, so
 * a point counts by how well the roads determine it.  GSL's trust-region
 * Levenberg-Marquardt (gsl_multifit_nlinear) minimises the sum of squares
 * of both kinds of residual; the inverse of J'J at the optimum is the
 * posterior covariance, whose diagonal gives each value's uncertainty.
 *
 * Every evaluation runs the same roads (seeds seed .. seed + seeds - 1):
 * the objective is a smooth, deterministic function of the parameters.
 *
 * Not thread-safe: one Calib per thread; calib_fit itself runs the roads on
 * the machine's cores (val_simulate_speeds).
 */
#ifndef CABLAB_CALIB_H
#define CABLAB_CALIB_H

#include <stdio.h>

#include "fields.h"
#include "scenario.h"
#include "validation.h"

#define CALIB_MAX_POINTS VAL_MAX_SPEEDS
#define CALIB_MAX_PARAMS 16
/* A training point below this accuracy, or a parameter on its bound, is a
 * poor fit: calibrate warns, and fails with --strict. */
#define CALIB_POOR_ACCURACY_PCT 90.0
/* "On its bound": within this share of its range (log range for a positive
 * parameter) of either end. */
#define CALIB_BOUND_SHARE 0.01

typedef struct CalibPoint {
    double kmh, rms;            /* speed [km/h], measured band-passed RMS [m/s^2] */
} CalibPoint;

/* One fitted quantity: a vehicle field, a pair of fields scaled together
 * (value = the scale, 1 at their typical values), or a sensor coordinate. */
typedef struct CalibParam {
    char name[64];
    const Field *field[2];      /* the fields it sets; field[1] only for a pair */
    double typical[2];          /* a pair's fields at scale 1 */
    int sensor_axis;            /* 0 x, 1 y for the sensor, else -1 */
    double lo, hi;              /* bounds of the value */
    double start;               /* the start, also the prior's centre */
    double value;               /* the fitted value (after calib_fit) */
    double sd;                  /* its posterior standard deviation: of ln(value) when log */
    int log;                    /* positive: searched, and given its prior, in ln(value) */
} CalibParam;

typedef struct Calib {
    Scenario scn;               /* the truck and road; the fit writes its vehicle */
    ValSetup setup;             /* sensor, coherence, roads */
    CalibPoint pts[CALIB_MAX_POINTS];
    int npts;
    CalibParam par[CALIB_MAX_PARAMS];
    int np;
    int max_evals;              /* objective evaluations allowed */
    FILE *progress;             /* a line per improvement, or NULL */
    /* results of calib_fit */
    double s[CALIB_MAX_POINTS];     /* simulated RMS at the fitted values */
    double sigma[CALIB_MAX_POINTS]; /* standard error of ln S at the start */
    double objective;               /* sum of squared residuals, data and prior */
    int evals;
    char err[512];
} Calib;

/* Empty fit on scn and setup, for n points. */
void calib_init(Calib *c, const Scenario *scn, const ValSetup *setup, const CalibPoint *pts, int n);

/* Adds one parameter: NAME or NAME:LO:HI; NAME is a number field of the
 * vehicle, one of the stated pairs (calib_default_fit), or sensor_x /
 * sensor_y.  A stated parameter starts at its typical value when
 * from_typical is set, else at the vehicle's; its bounds are the stated
 * ones unless given.  0, or -1 with a message (nothing added). */
int calib_add(Calib *c, const char *item, int from_typical, char *err, size_t errlen);

/* The names fitted when none are asked for, comma-separated. */
const char *calib_default_fit(void);

/* Fits: the vehicle and sensor in c->scn and c->setup end at the fitted
 * values, with c->s, c->sigma, c->objective, each par's value and sd.
 * Returns an exit status (EXIT_OK, EXIT_SIM when a simulation at the start
 * fails, EXIT_INPUT when the start is not a valid truck) with c->err. */
int calib_fit(Calib *c);

/* Whether parameter k ended on (or beyond) a bound. */
int calib_on_bound(const Calib *c, int k);

/* Counts the poor-fit findings (a point below CALIB_POOR_ACCURACY_PCT, a
 * parameter on its bound) and writes them, one per line, to f when f is
 * not NULL. */
int calib_poor(const Calib *c, FILE *f);

/* The uncertainty of parameter k as a range of one standard deviation
 * either side of its value. */
void calib_range(const CalibParam *p, double *lo, double *hi);

#endif
