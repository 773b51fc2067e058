/*
 * modelsel.h -- choosing the truck by the road test: every reading of what
 * the paper leaves open, compared on the training points and on physical
 * plausibility (`cablab validate --report`).
 *
 * A candidate is one choice of each open reading: the units of the tire
 * fit (mm or cm), the frame and cab inertias (the paper's pairing, the
 * pairing swapped, or the frame pitch inertia from a dynamic index), the
 * left/right coherence of the road and the sensor point (the cab's centre
 * of mass or the driver's seat floor).  Each is first measured with the
 * typical gap-filled springs: its static tire deflection and stiffness,
 * wheel-hop and frame modes, the accuracy A_c at the training points on
 * the check roads, and the share of the sensor's variance above 15 Hz.
 * A candidate outside the plausibility limits (MSEL_* below, with their
 * sources in docs/validate.md), or with the sensor anywhere but where the
 * paper's sat (the seat floor), stops there.  Each plausible one is then
 * calibrated (calib.h, the two spring scales, on the fit roads) and
 * measured again on the check roads, which the fit never saw.
 *
 * The criterion: the highest score, the lower of the check-road
 * accuracies of the calibrated truck, among the plausible candidates whose
 * fit is not poor (calib_poor: no training point below 90 %, no scale on
 * its bound).  msel_chosen applies it, and a test applies it
 * again to the report.
 *
 * Not thread-safe (one report at a time); the simulations inside use the
 * machine's cores.
 */
#ifndef CABLAB_MODELSEL_H
#define CABLAB_MODELSEL_H

#include <stdio.h>

#include "calib.h"

/* Plausibility limits, from published truck figures (docs/validate.md). */
#define MSEL_TIRE_K_MIN 0.3e6       /* N/m: tangent stiffness at static load */
#define MSEL_TIRE_K_MAX 2.0e6
#define MSEL_TIRE_DEFL_MIN_MM 10.0  /* static deflection */
#define MSEL_TIRE_DEFL_MAX_MM 80.0
#define MSEL_HOP_MIN_HZ 8.0         /* wheel hop */
#define MSEL_HOP_MAX_HZ 25.0
#define MSEL_FRAME_MAX_HZ 6.0       /* frame heave and pitch */

#define MSEL_MAX_POINTS 4

typedef struct MselCfg {
    double gq;                      /* road roughness G_q(n0) [m^3] */
    CalibPoint pts[MSEL_MAX_POINTS];
    int npts;
    int fit_seeds, fit_seed;        /* the calibration's roads */
    double fit_duration;
    int check_seeds, check_seed;    /* the roads every figure of the table is measured on */
    double check_duration;
    FILE *progress;                 /* a line per candidate, or NULL */
} MselCfg;

/* The check-road seeds must not overlap the fit's: 0, or -1 with a message. */
int msel_cfg_check(const MselCfg *cfg, char *err, size_t errlen);

typedef struct MselRow {
    const char *tire, *inertia, *coherence, *sensor;   /* the readings' names */
    Params vehicle;                 /* with the typical springs */
    ValSetup setup;                 /* sensor and coherence; roads of the check */
    double tire_defl_mm[2];         /* static, front and rear */
    double tire_k[2];               /* tangent stiffness at static load [N/m] */
    double hop_hz[2];               /* lowest and highest wheel mode */
    double frame_heave_hz, frame_pitch_hz;
    ValRms gap[MSEL_MAX_POINTS];    /* check roads, typical springs */
    const char *implausible;        /* NULL, or the limit it fails */
    /* plausible candidates only: */
    int calibrated;
    CalibParam scale[2];            /* the fitted spring scales with their sd */
    int poor;                       /* calib_poor's count */
    ValRms fitted[MSEL_MAX_POINTS]; /* check roads, fitted springs */
    double score;                   /* lower check-road A_c after the fit [%]; NAN if none */
} MselRow;

/* The candidates, every reading against every other, into rows (malloc'd,
 * *n of them; the caller frees).  Row 0 is the paper's literal reading: the
 * tire in mm, the inertias as printed, pade, the sensor at the centre.  Returns an exit status with err. */
int msel_run(const MselCfg *cfg, MselRow **rows, int *n, char *err, size_t errlen);

/* The row's truck with its fitted springs (a calibrated row). */
void msel_fitted_vehicle(const MselRow *r, Params *p);

/* The index of the chosen row by the criterion above, or -1 if none
 * qualifies. */
int msel_chosen(const MselRow *rows, int n);

/* A_c of the mean of r against measured m, and its range over the roads. */
double msel_accuracy(double m, const ValRms *r, double *lo, double *hi);

#endif
