/*
 * cmd_calibrate.c -- `cablab calibrate`: fit vehicle parameters (and, when
 * asked, the sensor position and the road coherence) so that the simulated
 * band-passed RMS matches measured RMS values at several speeds, and write
 * the result as a vehicle set that scenarios and `validate --vehicle` load.
 *
 * The objective is J = sum over the points of ln(S_i / M_i)^2: relative,
 * so a point at low speed counts as much as one at high speed, and
 * symmetric, so 10 % too much weighs as 10 % too little.  Each S_i is
 * val_simulate's, the same as validate computes, on the same fixed roads at
 * every evaluation: the objective is then a smooth, deterministic function
 * of the parameters and no seed's luck is fitted away between two of its
 * evaluations.
 *
 * GSL's Nelder-Mead simplex (nmsimplex2) searches an unbounded variable t
 * per parameter, mapped into its bounds by p = lo + (hi - lo)(1 + tanh t)/2
 * (in log space for positive bounds, where a spring rate's steps are
 * relative), so no evaluated parameter ever leaves its bounds.  A discrete
 * choice, the coherence, is fitted by running the search once per option
 * and keeping the best.
 *
 * With fewer points than parameters the fit is not unique; the search
 * starts from the spec's defaults and stops as soon as every point is
 * within --tol, so it returns a set near the defaults, not an arbitrary one.
 */
#include <gsl/gsl_multimin.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "afile.h"
#include "cli.h"
#include "json.h"
#include "script.h"
#include "val_cli.h"

static const char usage[] =
    "usage: cablab calibrate (--gq G | --ruler-mm D) --point KMH:RMS [--point KMH:RMS]...\n"
    "                        [--fit NAME[:LO:HI],...] [--sensor X,Y] [--coherence C]\n"
    "                        [--vehicle V] [--seeds N] [--seed S] [--duration T]\n"
    "                        [--tol PCT] [--evaluations N] --out FILE.lua [--json]\n"
    "\n"
    "Fits parameters of the passive truck so that its band-passed (0.5-15 Hz) RMS\n"
    "vertical acceleration at the sensor matches measured RMS values at several\n"
    "speeds, by Nelder-Mead (GSL nmsimplex2) on J = sum ln(S/M)^2, every\n"
    "parameter inside its bounds (docs/model.md).  Writes a vehicle set.\n"
    "\n"
    "  --point KMH:RMS  a measurement: speed in km/h, band-passed RMS in m/s^2\n"
    "  --fit LIST       what to fit, comma-separated (default: the gap-filled\n"
    "                   springs susp_spring_front, susp_spring_rear,\n"
    "                   mount_spring_front, mount_spring_rear): any number field\n"
    "                   of the vehicle, sensor_x, sensor_y, or coherence (each\n"
    "                   option tried); NAME:LO:HI gives the bounds\n"
    VAL_OPTIONS_HELP
    "                   (the sensor and coherence stay fixed unless fitted;\n"
    "                   --vehicle is the starting point, default the spec's)\n"
    "  --duration T     simulated time per road [s] (default 30; 4 roads)\n"
    "  --tol PCT        stop when every point is within PCT % (default 1), or\n"
    "                   when 30 evaluations gained less than 1 % in J\n"
    "  --evaluations N  objective evaluations per coherence option (default 150)\n"
    "  --out FILE.lua   the vehicle set to write (atomically); as\n"
    "                   lua/vehicles/NAME.lua it is found as --vehicle NAME\n"
    "  --json           the result as one JSON document on stdout (progress on\n"
    "                   stderr)\n"
    "  -h, --help       this text\n"
    "\n"
    "example (the two training points of the paper's road test):\n"
    "  cablab calibrate --ruler-mm 3 --point 20:0.26183 --point 60:0.45766 \\\n"
    "      --sensor 0,0.5 --coherence wavelength --seeds 4 --out my_truck.lua\n"
    "\n"
    "exit status: 0 ok, 1 a simulation diverged, 2 bad input.\n";

#define MAX_POINTS VAL_MAX_SPEEDS
#define MAX_PARAMS 16
#define INITIAL_STEP 0.5        /* in t: the first simplex spans about a quarter of each range */
#define FAILED_J 1e3            /* a parameter set that does not run scores worse than any that does */
/* Closer than this would fit the scatter of the simulated mean (about 2 %
 * from one set of roads to another), not the truck. */
#define DEFAULT_TOL_PCT 1.0
#define DEFAULT_EVALS 150
/* Four roads of 30 s (the paper's record length) per point: their mean
 * scatters by about 2 % from road to road set, and an evaluation of two
 * points costs about 0.3 s of CPU. */
#define DEFAULT_SEEDS 4
#define DEFAULT_DURATION_S 30
/* The search stops when the best J has gained less than STALL_GAIN
 * (relative) over the last STALL_EVALS evaluations: a simplex pressed
 * against a bound never shrinks, so the size test alone would not stop it. */
#define STALL_EVALS 30
#define STALL_GAIN 0.01
#define MAX_EVALS 100000
#define SIZE_TOL 1e-3           /* a simplex this small in t has stopped moving */
/* A generic field (one without a stated range below) may move this factor
 * either way of its start, within the field's own range. */
#define GENERIC_FACTOR 2.0
/* The edge of [0, 1] the start is kept from: tanh cannot reach a bound. */
#define START_MARGIN 0.02

/* The bounds docs/model.md states and justifies; the rows marked are what
 * is fitted by default (the spec's gap-filled springs). */
static const struct {
    const char *name;
    double lo, hi;
    int by_default;
} stated[] = {
    /* leaf springs: front corner ride frequency about 1.4-3.4 Hz */
    { "susp_spring_front", 100e3, 600e3, 1 },
    /* rear leaf springs, sized for the payload: stiffer unladen */
    { "susp_spring_rear", 150e3, 1200e3, 1 },
    /* cab mounts: from a soft coil or air cab suspension to stiff rubber */
    { "mount_spring_front", 15e3, 200e3, 1 },
    { "mount_spring_rear", 15e3, 200e3, 1 },
    /* a seat floor inside the cab */
    { "sensor_x", -CAB_FLOOR_HALF_LENGTH_M, CAB_FLOOR_HALF_LENGTH_M, 0 },
    { "sensor_y", -CAB_FLOOR_HALF_WIDTH_M, CAB_FLOOR_HALF_WIDTH_M, 0 },
};
#define NSTATED (sizeof stated / sizeof stated[0])
#define COHERENCE_NAME "coherence"

typedef struct Point {
    double kmh, rms;
} Point;

typedef struct Param {
    char name[64];
    const Field *field;     /* a vehicle field, or NULL for the sensor */
    int sensor_axis;        /* 0 x, 1 y when field is NULL */
    double lo, hi, start, value;
    int log;
} Param;

typedef struct Cal {
    Scenario scn;
    ValSetup setup;
    Point pts[MAX_POINTS];
    int npts;
    Param par[MAX_PARAMS];
    int np, fit_coherence;
    int evals, max_evals, json, failed;
    double tol;
    const char *out, *vehicle;
    ValOptions opt;            /* as given, until applied */
    FILE *progress;
    char err[512], fit_text[1024];
    /* the best evaluation of the current search */
    double best_j, best_p[MAX_PARAMS], best_s[MAX_POINTS];
} Cal;

/* ---- parameters ------------------------------------------------------- */

static double *param_slot(Cal *c, const Param *p)
{
    return p->field ? (double *)((char *)&c->scn.vehicle + p->field->offset) : &c->setup.sensor[p->sensor_axis];
}

static double from_t(const Param *p, double t)
{
    double s = (1 + tanh(t)) / 2;
    return p->log ? exp(log(p->lo) + (log(p->hi) - log(p->lo)) * s) : p->lo + (p->hi - p->lo) * s;
}

static double to_t(const Param *p, double v)
{
    double s = p->log ? (log(v) - log(p->lo)) / (log(p->hi) - log(p->lo)) : (v - p->lo) / (p->hi - p->lo);
    s = fmin(fmax(s, START_MARGIN), 1 - START_MARGIN);
    return atanh(2 * s - 1);
}

/* The range a parameter may take at all: its field's, or the cab floor. */
static void admissible(const Param *p, double *lo, double *hi)
{
    double half = p->sensor_axis == 1 ? CAB_FLOOR_HALF_WIDTH_M : CAB_FLOOR_HALF_LENGTH_M;
    *lo = p->field ? p->field->lo : -half;
    *hi = p->field ? p->field->hi : half;
}

/* A parameter's bounds when --fit gives none: the stated ones, or
 * GENERIC_FACTOR either way of its start within what its field accepts. */
static void default_bounds(const Param *p, double v, double *lo, double *hi)
{
    for (size_t i = 0; i < NSTATED; i++)
        if (strcmp(stated[i].name, p->name) == 0) {
            *lo = stated[i].lo;
            *hi = stated[i].hi;
            return;
        }
    double alo, ahi;
    admissible(p, &alo, &ahi);
    /* a start of 0 has no scale: then a unit either way */
    *lo = fmax(alo, v == 0 ? -1 : fmin(v / GENERIC_FACTOR, v * GENERIC_FACTOR));
    *hi = fmin(ahi, v == 0 ? 1 : fmax(v / GENERIC_FACTOR, v * GENERIC_FACTOR));
}

/* One entry of --fit: NAME or NAME:LO:HI, after the vehicle and sensor are
 * set (the start).  0, or -1 with a message. */
static int add_param(Cal *c, const char *item, char *err, size_t errlen)
{
    Param p = { .sensor_axis = -1 };
    const char *colon = strchr(item, ':');
    size_t n = colon ? (size_t)(colon - item) : strlen(item);
    if (n == 0 || n >= sizeof p.name) {
        snprintf(err, errlen, "--fit: \"%s\" is not NAME or NAME:LO:HI", item);
        return -1;
    }
    memcpy(p.name, item, n);
    if (strcmp(p.name, COHERENCE_NAME) == 0) {
        if (colon) {
            snprintf(err, errlen, "--fit: coherence is a choice among its options and takes no bounds");
            return -1;
        }
        c->fit_coherence = 1;
        return 0;
    }
    for (int i = 0; i < c->np; i++)
        if (strcmp(c->par[i].name, p.name) == 0) {
            snprintf(err, errlen, "--fit: %s is named twice", p.name);
            return -1;
        }
    if (c->np == MAX_PARAMS) {
        snprintf(err, errlen, "--fit: at most %d parameters", MAX_PARAMS);
        return -1;
    }
    if (strcmp(p.name, "sensor_x") == 0 || strcmp(p.name, "sensor_y") == 0) {
        p.sensor_axis = strcmp(p.name, "sensor_y") == 0;
    } else {
        p.field = field_find(params_fields, p.name);
        if (!p.field || p.field->kind != FIELD_NUM) {
            snprintf(err, errlen, "--fit: %s is %s; fit a number field of the vehicle (docs/model.md, section 4), "
                     "sensor_x, sensor_y or coherence", p.name, p.field ? "not a single number" : "no vehicle field");
            return -1;
        }
    }
    p.start = *param_slot(c, &p);
    if (colon) {
        char *end;
        double alo, ahi;
        p.lo = strtod(colon + 1, &end);
        const char *h = end + 1;
        if (end == colon + 1 || *end != ':' || (p.hi = strtod(h, &end), end == h) || *end || !isfinite(p.lo) ||
            !isfinite(p.hi)) {
            snprintf(err, errlen, "--fit: \"%s\" is not NAME or NAME:LO:HI (LO and HI numbers)", item);
            return -1;
        }
        admissible(&p, &alo, &ahi);
        if (!(p.lo < p.hi)) {
            snprintf(err, errlen, "--fit %s: bounds %g:%g cannot hold: the lower must be below the upper", p.name,
                     p.lo, p.hi);
            return -1;
        }
        if (p.lo < alo || p.hi > ahi) {
            snprintf(err, errlen, "--fit %s: bounds %g:%g cannot hold: %s takes values in [%g, %g]%s", p.name, p.lo,
                     p.hi, p.name, alo, ahi, p.field ? "" : " (the cab floor)");
            return -1;
        }
    } else {
        default_bounds(&p, p.start, &p.lo, &p.hi);
    }
    p.log = p.lo > 0;
    p.value = p.start;
    c->par[c->np++] = p;
    return 0;
}

/* ---- the search ------------------------------------------------------- */

/* S at every point for the parameters now in c.  Returns an exit status. */
static int simulate_points(Cal *c, double *s)
{
    const char *bad = params_check(&c->scn.vehicle);
    if (bad) {
        snprintf(c->err, sizeof c->err, "%s", bad);
        return EXIT_INPUT;
    }
    double speeds[MAX_POINTS];
    ValRms r[MAX_POINTS];
    for (int i = 0; i < c->npts; i++) speeds[i] = c->pts[i].kmh / KMH_PER_MS;
    int rc = val_simulate_speeds(&c->scn, &c->setup, speeds, c->npts, r, c->err, sizeof c->err);
    for (int i = 0; i < c->npts && rc == EXIT_OK; i++) s[i] = r[i].mean;
    return rc;
}

static double cost(const Cal *c, const double *s)
{
    double j = 0;
    for (int i = 0; i < c->npts; i++) j += log(s[i] / c->pts[i].rms) * log(s[i] / c->pts[i].rms);
    return j;
}

/* 1 when every point is within the tolerance. */
static int within_tol(const Cal *c, const double *s)
{
    for (int i = 0; i < c->npts; i++)
        if (fabs(s[i] / c->pts[i].rms - 1) * 100 > c->tol) return 0;
    return 1;
}

static void print_state(const Cal *c, const char *what, double j, const double *s)
{
    fprintf(c->progress, "%-6s J %.3e  A_c", what, j);
    for (int i = 0; i < c->npts; i++) fprintf(c->progress, " %5.1f", val_accuracy_pct(c->pts[i].rms, s[i]));
    fprintf(c->progress, " %%  ");
    for (int k = 0; k < c->np; k++) fprintf(c->progress, " %s %.4g", c->par[k].name, c->par[k].value);
    fputc('\n', c->progress);
    fflush(c->progress);
}

static double objective(const gsl_vector *t, void *ud)
{
    Cal *c = ud;
    double s[MAX_POINTS];
    char what[16];
    for (int k = 0; k < c->np; k++) *param_slot(c, &c->par[k]) = c->par[k].value = from_t(&c->par[k], gsl_vector_get(t, (size_t)k));
    c->evals++;
    if (simulate_points(c, s)) {
        c->failed++;
        return FAILED_J;
    }
    double j = cost(c, s);
    if (j < c->best_j) {
        c->best_j = j;
        for (int k = 0; k < c->np; k++) c->best_p[k] = c->par[k].value;
        memcpy(c->best_s, s, sizeof(double) * (size_t)c->npts);
        snprintf(what, sizeof what, "%d", c->evals);
        print_state(c, what, j, s);
    }
    return j;
}

/* One search from the start values at the current coherence: leaves the
 * best point in c->best_*.  Returns an exit status. */
static int search(Cal *c)
{
    c->best_j = INFINITY;
    c->evals = c->failed = 0;
    for (int k = 0; k < c->np; k++) *param_slot(c, &c->par[k]) = c->par[k].value = c->par[k].start;
    int rc = simulate_points(c, c->best_s);
    if (rc) {
        fprintf(stderr, "cablab calibrate: the starting point does not run: %s\n", c->err);
        return rc;
    }
    c->best_j = cost(c, c->best_s);
    for (int k = 0; k < c->np; k++) c->best_p[k] = c->par[k].start;
    print_state(c, "start", c->best_j, c->best_s);
    if (c->np == 0 || within_tol(c, c->best_s)) return EXIT_OK;

    gsl_multimin_fminimizer *mm = gsl_multimin_fminimizer_alloc(gsl_multimin_fminimizer_nmsimplex2, (size_t)c->np);
    gsl_vector *t = gsl_vector_alloc((size_t)c->np), *step = gsl_vector_alloc((size_t)c->np);
    gsl_multimin_function fn = { objective, (size_t)c->np, c };
    for (int k = 0; k < c->np; k++) gsl_vector_set(t, (size_t)k, to_t(&c->par[k], c->par[k].start));
    gsl_vector_set_all(step, INITIAL_STEP);
    gsl_multimin_fminimizer_set(mm, &fn, t, step);
    double mark_j = c->best_j;
    int mark = c->evals;
    while (c->evals < c->max_evals && !within_tol(c, c->best_s) &&
           gsl_multimin_fminimizer_iterate(mm) == GSL_SUCCESS) {
        if (gsl_multimin_test_size(gsl_multimin_fminimizer_size(mm), SIZE_TOL) == GSL_SUCCESS) break;
        if (c->evals - mark >= STALL_EVALS) {
            if (c->best_j > mark_j * (1 - STALL_GAIN)) break;
            mark_j = c->best_j;
            mark = c->evals;
        }
    }
    gsl_multimin_fminimizer_free(mm);
    gsl_vector_free(t);
    gsl_vector_free(step);
    if (c->failed) fprintf(stderr, "cablab calibrate: %d of %d evaluations did not run (last: %s)\n", c->failed,
                           c->evals, c->err);
    return EXIT_OK;
}

/* ---- command line ----------------------------------------------------- */

static int parse_point(const char *cmd, const CliOpt *opt, char *const *vals, void *at)
{
    const Field *speed = field_find(road_fields, "speed");
    Cal *c = at;
    const char *text = vals[0];
    char *end;
    (void)opt;
    if (c->npts == MAX_POINTS) return cli_fail(cmd, "--point: at most %d points", MAX_POINTS);
    Point p;
    p.kmh = strtod(text, &end);
    const char *r = end + 1;
    if (end == text || *end != ':' || (p.rms = strtod(r, &end), end == r) || *end || !isfinite(p.kmh) ||
        !isfinite(p.rms))
        return cli_fail(cmd, "--point: \"%s\" is not KMH:RMS (a speed in km/h, an RMS in m/s^2)", text);
    if (p.kmh < speed->lo * KMH_PER_MS || p.kmh > speed->hi * KMH_PER_MS)
        return cli_fail(cmd, "--point %s: the speed %g km/h is out of range [%g, %g]", text, p.kmh,
                        speed->lo * KMH_PER_MS, speed->hi * KMH_PER_MS);
    if (!(p.rms > 0))
        return cli_fail(cmd, "--point %s: the RMS %g m/s^2 must be above 0 (an RMS is never negative, and "
                        "0 cannot be matched in ratio)", text, p.rms);
    c->pts[c->npts++] = p;
    return 0;
}

/* --fit, into a list of them all: the set's header quotes the command
 * line, so the split is of a copy. */
static int add_fit(const char *cmd, const CliOpt *opt, char *const *vals, void *at)
{
    Cal *c = at;
    size_t used = strlen(c->fit_text);
    (void)opt;
    if (used + strlen(vals[0]) + 2 > sizeof c->fit_text) return cli_fail(cmd, "--fit: too long");
    snprintf(c->fit_text + used, sizeof c->fit_text - used, "%s%s", used ? "," : "", vals[0]);
    return 0;
}

static const CliOpt options[] = {
    { "--json", CLI_FLAG, .off = offsetof(Cal, json) },
    { "--point", CLI_CALL, .call = parse_point },
    { "--fit", CLI_CALL, .call = add_fit },
    { "--tol", CLI_NUM, .off = offsetof(Cal, tol), .lo = 1e-3, .hi = 50 },
    { "--evaluations", CLI_INT, .off = offsetof(Cal, max_evals), .lo = 1, .hi = MAX_EVALS },
    { "--out", CLI_STR, .off = offsetof(Cal, out) },
    { .kind = CLI_GROUP, .off = offsetof(Cal, opt), .group = val_cli_options },
    { .kind = CLI_END },
};

/* Returns 0, CLI_HELPED, or an exit status (message printed). */
static int parse(int argc, char **argv, Cal *c)
{
    const char *fits[MAX_PARAMS + 1];
    int nfits = 0;
    char err[512];

    memset(c, 0, sizeof *c);
    scenario_default(&c->scn);
    snprintf(c->scn.name, sizeof c->scn.name, "calibration");
    val_setup_default(&c->setup);
    c->setup.seeds = DEFAULT_SEEDS;   /* unless a start set's record or the flags say */
    c->setup.duration = DEFAULT_DURATION_S;
    c->tol = DEFAULT_TOL_PCT;
    c->max_evals = DEFAULT_EVALS;
    int rc = cli_parse("calibrate", usage, options, argc, argv, c);
    if (rc) return rc;
    if (c->npts == 0) return cli_fail("calibrate", "give the measurements: --point KMH:RMS, once per speed");
    if (!c->out) return cli_fail("calibrate", "--out FILE.lua is required: the fitted vehicle set goes there");
    rc = val_options_apply(&c->opt, &c->scn, &c->setup, err, sizeof err);
    if (rc == EXIT_INPUT) return cli_fail("calibrate", "%s", err);
    if (rc) {
        fprintf(stderr, "cablab calibrate: %s\n", err);
        return rc;
    }
    c->vehicle = c->opt.vehicle;
    for (char *item = strtok(c->fit_text, ","); item; item = strtok(NULL, ",")) {
        if (nfits == MAX_PARAMS + 1) return cli_fail("calibrate", "--fit: at most %d entries", MAX_PARAMS);
        fits[nfits++] = item;
    }
    if (nfits == 0)
        for (size_t i = 0; i < NSTATED; i++)
            if (stated[i].by_default) fits[nfits++] = stated[i].name;
    for (int i = 0; i < nfits; i++)
        if (add_param(c, fits[i], err, sizeof err)) return cli_fail("calibrate", "%s", err);
    c->progress = c->json ? stderr : stdout;
    return 0;
}

/* ---- the result ------------------------------------------------------- */

static const char *coherence_name(int c) { return field_find(road_fields, "coherence")->choices[c]; }

static const Param *fitted(const Cal *c, const char *name)
{
    for (int k = 0; k < c->np; k++)
        if (strcmp(c->par[k].name, name) == 0) return &c->par[k];
    return NULL;
}

/* The vehicle set: every field that differs from the spec's default (the
 * fitted ones always), then the record of how it was fitted. */
static void write_set(FILE *f, const Cal *c, int argc, char **argv, double wall_s)
{
    Params def;
    params_default(&def);
    fprintf(f, "-- A vehicle set written by `cablab calibrate` (docs/validate.md); the fields\n"
               "-- not listed keep the spec's defaults.  Load it with `vehicle = require \"...\"`,\n"
               "-- `vehicle = \"NAME\"` (for lua/vehicles/NAME.lua) or `cablab validate --vehicle`.\n--\n-- ");
    fputs("cablab", f);
    for (int i = 0; i < argc; i++) fprintf(f, " %s", argv[i]);
    fprintf(f, "\n--\n-- G_q(n0) %.6g m^3, %s coherence, sensor at x %g m, y %g m, %d road%s of %g s from seed %d\n",
            c->scn.road.gq, coherence_name(c->setup.coherence), c->setup.sensor[0], c->setup.sensor[1],
            c->setup.seeds, c->setup.seeds > 1 ? "s" : "", c->setup.duration, c->setup.seed);
    for (int i = 0; i < c->npts; i++)
        fprintf(f, "-- %6g km/h: measured %.6g m/s^2, simulated %.6g m/s^2, A_c %.2f %%\n", c->pts[i].kmh,
                c->pts[i].rms, c->best_s[i], val_accuracy_pct(c->pts[i].rms, c->best_s[i]));
    fprintf(f, "-- J %.4g after %d evaluations, %.0f s\nreturn {\n", c->best_j, c->evals, wall_s);
    for (const Field *fl = params_fields; fl->name; fl++) {
        const double *v = (const double *)((const char *)&c->scn.vehicle + fl->offset);
        const double *d = (const double *)((const char *)&def + fl->offset);
        const Param *p = fitted(c, fl->name);
        if (!p && memcmp(v, d, sizeof(double) * (size_t)fl->n) == 0) continue;
        fprintf(f, "  %s = ", fl->name);
        if (fl->kind == FIELD_VEC) {
            fputc('{', f);
            for (int i = 0; i < fl->n; i++) fprintf(f, "%s%.10g", i ? ", " : "", v[i]);
            fputc('}', f);
        } else {
            fprintf(f, "%.10g", *v);
        }
        fprintf(f, ",  -- %s, default %.6g", fl->unit, *d);
        if (p) fprintf(f, ", fitted within %.6g-%.6g", p->lo, p->hi);
        fputc('\n', f);
    }
    fprintf(f, "  %s = {\n", VEHICLE_SET_META);
    fprintf(f, "    sensor = {%.6g, %.6g},  -- m from the cab's centre of mass, x forward, y left%s\n",
            c->setup.sensor[0], c->setup.sensor[1], fitted(c, "sensor_x") || fitted(c, "sensor_y") ? " (fitted)" : "");
    fprintf(f, "    coherence = \"%s\",%s\n", coherence_name(c->setup.coherence), c->fit_coherence ? "  -- fitted" : "");
    fprintf(f, "    seeds = %d, seed = %d, duration = %g,\n  },\n}\n", c->setup.seeds, c->setup.seed, c->setup.duration);
}

static void report(const Cal *c, double wall_s)
{
    if (c->json) {
        Json j;
        json_init(&j, stdout);
        json_object(&j);
        json_kstr(&j, "out", c->out);
        json_knum(&j, "gq_n0", c->scn.road.gq);
        json_kstr(&j, "coherence", coherence_name(c->setup.coherence));
        json_knum(&j, "sensor_x", c->setup.sensor[0]);
        json_knum(&j, "sensor_y", c->setup.sensor[1]);
        json_kint(&j, "seeds", c->setup.seeds);
        json_kint(&j, "seed", c->setup.seed);
        json_knum(&j, "duration", c->setup.duration);
        json_knum(&j, "objective", c->best_j);
        json_kint(&j, "evaluations", c->evals);
        json_knum(&j, "wall_s", wall_s);
        json_key(&j, "points");
        json_array(&j);
        for (int i = 0; i < c->npts; i++) {
            json_object(&j);
            json_knum(&j, "speed_kmh", c->pts[i].kmh);
            json_knum(&j, "measured_rms", c->pts[i].rms);
            json_knum(&j, "simulated_rms", c->best_s[i]);
            json_knum(&j, "accuracy_pct", val_accuracy_pct(c->pts[i].rms, c->best_s[i]));
            json_end(&j);
        }
        json_end(&j);
        json_key(&j, "fitted");
        json_array(&j);
        for (int k = 0; k < c->np; k++) {
            json_object(&j);
            json_kstr(&j, "name", c->par[k].name);
            json_knum(&j, "value", c->best_p[k]);
            json_knum(&j, "start", c->par[k].start);
            json_knum(&j, "lo", c->par[k].lo);
            json_knum(&j, "hi", c->par[k].hi);
            json_end(&j);
        }
        json_end(&j);
        json_end(&j);
        fputc('\n', stdout);
        return;
    }
    printf("\nfitted (%s coherence, sensor x %g m y %g m, %d roads of %g s, %d evaluations, %.0f s)\n",
           coherence_name(c->setup.coherence), c->setup.sensor[0], c->setup.sensor[1], c->setup.seeds,
           c->setup.duration, c->evals, wall_s);
    printf("  %-22s %12s %12s %12s %12s\n", "parameter", "value", "start", "low", "high");
    for (int k = 0; k < c->np; k++)
        printf("  %-22s %12.5g %12.5g %12.5g %12.5g\n", c->par[k].name, c->best_p[k], c->par[k].start, c->par[k].lo,
               c->par[k].hi);
    printf("\n  %10s %14s %14s %8s\n", "speed km/h", "measured m/s2", "simulated", "A_c %");
    for (int i = 0; i < c->npts; i++)
        printf("  %10g %14.5f %14.5f %8.1f\n", c->pts[i].kmh, c->pts[i].rms, c->best_s[i],
               val_accuracy_pct(c->pts[i].rms, c->best_s[i]));
    printf("\nwrote %s\n", c->out);
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Puts the best of the last search into c's parameters and vehicle. */
static void take_best(Cal *c)
{
    for (int k = 0; k < c->np; k++) *param_slot(c, &c->par[k]) = c->par[k].value = c->best_p[k];
}

int cmd_calibrate(int argc, char **argv)
{
    static Cal c;              /* large (a Scenario); one per process */
    char err[512];
    AFile af;
    double t0 = now_s();
    int rc = parse(argc, argv, &c);
    if (rc) return rc == CLI_HELPED ? EXIT_OK : rc;

    /* the output is opened first, so a bad path fails before minutes of work */
    FILE *f = afile_open(&af, c.out, err, sizeof err);
    if (!f) {
        fprintf(stderr, "cablab calibrate: %s\n", err);
        return EXIT_INPUT;
    }
    double best_j = INFINITY, best_p[MAX_PARAMS], best_s[MAX_POINTS];
    int best_coh = c.setup.coherence, total = 0;
    int first = c.fit_coherence ? 0 : c.setup.coherence, last = c.fit_coherence ? ROAD_COH_WAVELENGTH : first;
    for (int coh = first; coh <= last; coh++) {
        c.setup.coherence = c.scn.road.coherence = coh;
        if (c.fit_coherence) fprintf(c.progress, "-- coherence %s\n", coherence_name(coh));
        if ((rc = search(&c))) {
            afile_abort(&af);
            return rc;
        }
        total += c.evals;
        if (c.best_j < best_j) {
            best_j = c.best_j;
            best_coh = coh;
            memcpy(best_p, c.best_p, sizeof best_p);
            memcpy(best_s, c.best_s, sizeof best_s);
        }
    }
    c.setup.coherence = c.scn.road.coherence = best_coh;
    c.best_j = best_j;
    c.evals = total;
    memcpy(c.best_p, best_p, sizeof best_p);
    memcpy(c.best_s, best_s, sizeof best_s);
    take_best(&c);
    double wall = now_s() - t0;
    write_set(f, &c, argc, argv, wall);
    if (afile_commit(&af, err, sizeof err)) {
        fprintf(stderr, "cablab calibrate: %s\n", err);
        return EXIT_INPUT;
    }
    report(&c, wall);
    return EXIT_OK;
}
