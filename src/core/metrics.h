/*
 * metrics.h -- streaming ride metrics for one controller run.
 *
 * The simulation hands one MetricsSample per step to metrics_add; the
 * accumulator keeps running sums (no buffers), so a run of any length costs
 * a fixed few hundred bytes, nothing is allocated, and metrics_result can
 * be read at any moment, which is how the TUI shows live values.  The
 * ISO 2631-1 weighting filters run on every sample, settling time
 * included, so that their start-up transient is gone by the time samples
 * are counted.  Metrics is a plain struct so that a run can embed it; its
 * members are private to metrics.c.
 */
#ifndef CABLAB_METRICS_H
#define CABLAB_METRICS_H

#include <stddef.h>

#include "emit.h"
#include "filter.h"

/* The paper's band of road-induced cab vibration (second-order
 * Butterworth band-pass, as its validation filters): the rms_band figures,
 * so that no ranking rests on wheel hop above it. */
#define METRICS_BAND_LO_HZ 0.5
#define METRICS_BAND_HI_HZ 15.0

/* Cab axes, in this order in every array below. */
enum { METRICS_HEAVE, METRICS_PITCH, METRICS_ROLL, METRICS_NAXES };
#define METRICS_NCORNERS 4   /* cab mounts and tires alike */

typedef struct MetricsSample {
    double cab_acc[METRICS_NAXES];           /* heave m/s^2, pitch rad/s^2, roll rad/s^2 */
    double mount_travel[METRICS_NCORNERS];   /* m, relative to static, compression + */
    int on_bumpstop[METRICS_NCORNERS];       /* 1 while that mount is past its travel limit */
    double tire_force[METRICS_NCORNERS];     /* N, current */
    double tire_static[METRICS_NCORNERS];    /* N, static load */
    int n_clipped;                           /* how many of the 4 requested forces were clipped */
    double clip_excess;                      /* sum |requested - applied| this step, N */
    double step_time_s;                      /* controller compute time this step */
} MetricsSample;

typedef struct MetricsResult {
    double rms[METRICS_NAXES], peak[METRICS_NAXES];
    double rms_band[METRICS_NAXES]; /* band-passed 0.5-15 Hz, the paper's band (METRICS_BAND_*) */
    double wrms[METRICS_NAXES];     /* ISO 2631 weighted: heave Wk, pitch and roll We */
    double vdv[METRICS_NAXES];      /* vibration dose value of the weighted signals,
                                     * m/s^1.75 (rad/s^1.75) */
    double crest[METRICS_NAXES];    /* peak of the weighted signal / weighted RMS */
    double mount_travel_rms_mm, mount_travel_max_mm;   /* over all four mounts, |travel| */
    int bumpstop_hits;              /* entries onto a bump stop, rising edges per mount */
    double tire_load_rms;           /* dynamic tire load RMS over all four, N */
    double tire_load_ratio_max;     /* max |F - F_static| / F_static */
    int liftoffs;                   /* transitions to zero tire force, rising edges per tire */
    double clip_fraction;           /* clipped requests / all requests */
    double clip_mean_n;             /* mean excess of the clipped ones, N (0 if none) */
    double step_us_mean, step_us_max;
    double duration;                /* seconds counted (after settle) */
    long n;                         /* samples counted */
} MetricsResult;

/* The metrics as a schema: one row per figure of MetricsResult, walked by
 * every writer (the text table, run --json, the Lua result, the TUI's
 * table), so a new metric is one row here and its computation in
 * metrics.c. */
typedef struct MetricsField {
    const char *group;       /* the object it sits in ("rms", "iso2631"), or NULL: the result itself */
    const char *key;         /* its name there */
    const char *label;       /* text table row, NULL: not in the table */
    const char *unit;
    const char *fmt;         /* printf format of the table */
    size_t offset;           /* of the value in MetricsResult */
    int is_int;              /* an int there, not a double */
    int lower_is_better;     /* the table marks the best controller */
    int reduction;           /* the % reduction against passive is reported */
    int live;                /* also in the TUI's running table */
} MetricsField;

/* Ends with a row whose key is NULL.  Its rules, which the writers rely
 * on and metrics_schema_check states: a (group, key) pair names one row; a
 * group's rows stand together (a JSON writer opens each group once); the
 * rows with a reduction have distinct bare keys (the result's
 * "reduction_pct" object is keyed by the bare key, {"heave": ...}) and a
 * label (the table rows of merge); no group is called "reduction_pct". */
extern const MetricsField metrics_fields[];

/* 0 when the table fields (ending with a NULL key) keeps those rules, else
 * -1 with a message naming the row that breaks one. */
int metrics_schema_check(const MetricsField *fields, char *err, size_t errlen);

typedef struct Metrics {
    double dt, settle;
    Filter weight[METRICS_NAXES], band[METRICS_NAXES];
    long n;
    double sq[METRICS_NAXES], peak[METRICS_NAXES];
    double bsq[METRICS_NAXES];
    double wsq[METRICS_NAXES], w4[METRICS_NAXES], wpeak[METRICS_NAXES];
    double travel_sq, travel_max;
    int was_on_stop[METRICS_NCORNERS], was_lifted[METRICS_NCORNERS];
    int bumpstop_hits, liftoffs;
    double tire_sq, tire_ratio_max;
    long clipped;
    double clip_excess;
    double step_sum, step_max;
} Metrics;

/* Starts an empty accumulator for samples dt seconds apart; samples
 * before settle seconds are not counted.  Returns 0, or -1 if dt or settle
 * is not usable (dt <= 0, settle < 0, or 1/dt too low a rate for Wk). */
int metrics_init(Metrics *m, double dt, double settle);

/* Adds the sample taken at time t.  Samples with t < settle (within half a
 * step, so that a t built by repeated addition does not decide it) only
 * advance the weighting filters and the edge detectors. */
void metrics_add(Metrics *m, double t, const MetricsSample *s);

/* The metrics of the samples counted so far; all zero while none are. */
void metrics_result(const Metrics *m, MetricsResult *r);

/* Below this a figure is round-off, not motion (a flat road's roll): no
 * reduction against it, no best among such. */
#define METRICS_ROUND_OFF 1e-9

/* The value of field f in r. */
double metrics_value(const MetricsField *f, const MetricsResult *r);

/* (passive - value) / passive * 100; NAN when the passive figure is
 * round-off rather than motion (a flat road's roll, a bump's roll), since a
 * percentage of nothing means nothing. */
double metrics_reduction_pct(double value, double passive);

/* The change against passive as tables print it: "+12%", "-37%" (minus is
 * better), and "0%" for what rounds to nothing, never "-0%". */
void metrics_change_text(char *buf, size_t len, double reduction_pct);

/* Writes r through e, grouped as the schema says, and, when ref (the
 * passive result; may be NULL) is given, "reduction_pct" with one entry per
 * field that reports one, keyed by the field's key. */
void metrics_emit(Emit *e, const MetricsResult *r, const MetricsResult *ref);

#endif
