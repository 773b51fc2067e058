/*
 * cmd_calibrate.c -- `cablab calibrate`: fit vehicle parameters (and, when
 * asked, the sensor position and the road coherence) so that the simulated
 * band-passed RMS matches measured RMS values at several speeds, and write
 * the result as a vehicle set that scenarios and `validate --vehicle` load.
 *
 * The fit is src/study/calib.c's: a maximum a posteriori estimate, each
 * parameter held to its typical value by a prior, each point weighed by
 * how well its roads determine it, with the uncertainty of every fitted
 * value from the posterior covariance.  This file parses the command line,
 * tries each coherence when asked, reports a poor fit (a point below 90 %,
 * a value on its bound) and writes the set.
 *
 * Without --vehicle the fit starts from the default truck with the fitted
 * springs at their typical values, so the plain command redoes the shipped
 * calibration from the gap-filled truck, not from its own answer.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "afile.h"
#include "calib.h"
#include "cli.h"
#include "json.h"
#include "script.h"
#include "val_cli.h"

static const char usage[] =
    "usage: cablab calibrate (--gq G | --ruler-mm D) --point KMH:RMS [--point KMH:RMS]...\n"
    "                        [--fit NAME[:LO:HI],...] [--sensor X,Y] [--coherence C]\n"
    "                        [--vehicle V] [--seeds N] [--seed S] [--duration T]\n"
    "                        [--evaluations N] [--strict] --out FILE.lua [--json]\n"
    "\n"
    "Fits parameters of the passive truck so that its band-passed (0.5-15 Hz) RMS\n"
    "vertical acceleration at the sensor matches measured RMS values at several\n"
    "speeds: the most probable values given the points and a prior that holds\n"
    "each parameter near its typical value (a factor of 2 at two standard\n"
    "deviations), by GSL's Levenberg-Marquardt, with the uncertainty of each.\n"
    "Writes a vehicle set.\n"
    "\n"
    "  --point KMH:RMS  a measurement: speed in km/h, band-passed RMS in m/s^2\n"
    "  --fit LIST       what to fit, comma-separated (default susp_springs,\n"
    "                   mount_springs: one scale on the frame suspension springs\n"
    "                   and one on the cab mounts, front and rear together):\n"
    "                   any number field of the vehicle, sensor_x, sensor_y, or\n"
    "                   coherence (each option tried); NAME:LO:HI gives the bounds\n"
    VAL_OPTIONS_HELP
    "                   (the sensor and coherence stay fixed unless fitted;\n"
    "                   --vehicle is the starting point, default the default\n"
    "                   truck with the fitted springs at their typical values)\n"
    "  --duration T     simulated time per road [s] (default 60; 32 roads: the\n"
    "                   mean of a point then scatters by about 0.6 %)\n"
    "  --evaluations N  simulations of every point allowed per coherence\n"
    "                   option (default 60)\n"
    "  --strict         exit 1 when the fit is poor: a point below 90 % or a\n"
    "                   value on its bound (without it, a warning)\n"
    "  --out FILE.lua   the vehicle set to write (atomically); as\n"
    "                   lua/vehicles/NAME.lua it is found as --vehicle NAME\n"
    "  --json           the result as one JSON document on stdout (progress on\n"
    "                   stderr)\n"
    "  -h, --help       this text\n"
    "\n"
    "example (the two training points of the paper's road test; this is how\n"
    "lua/vehicles/validated.lua, the default truck, was made):\n"
    "  cablab calibrate --ruler-mm 3 --point 20:0.26183 --point 60:0.45766 --out mine.lua\n"
    "\n"
    "exit status: 0 ok, 1 a simulation diverged or (--strict) the fit is poor,\n"
    "2 bad input.\n";

/* 32 roads of 60 s per point: the standard error of a point's mean is then
 * about 0.6 % (a single 60 s road scatters by 3.5 %), below the 1 %
 * differences the accuracy is read at. */
#define DEFAULT_SEEDS 32
#define DEFAULT_DURATION_S 60
#define DEFAULT_EVALS 60
#define MAX_EVALS 100000
#define COHERENCE_NAME "coherence"

typedef struct Cal {
    Calib fit;
    ValPoints points;
    int fit_coherence, max_evals, json, strict;
    const char *out;
    ValOptions opt;            /* as given, until applied */
    char fit_text[1024];
} Cal;

/* ---- command line ----------------------------------------------------- */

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
    { "--strict", CLI_FLAG, .off = offsetof(Cal, strict) },
    { "--point", CLI_CALL, .call = val_point_opt, .off = offsetof(Cal, points) },
    { "--fit", CLI_CALL, .call = add_fit },
    { "--evaluations", CLI_INT, .off = offsetof(Cal, max_evals), .lo = 1, .hi = MAX_EVALS },
    { "--out", CLI_STR, .off = offsetof(Cal, out) },
    { .kind = CLI_GROUP, .off = offsetof(Cal, opt), .group = val_cli_options },
    { .kind = CLI_END },
};

/* Returns 0, CLI_HELPED, or an exit status (message printed). */
static int parse(int argc, char **argv, Cal *c)
{
    static Scenario scn;       /* large; one per process */
    ValSetup setup;
    char err[512];

    memset(c, 0, sizeof *c);
    c->max_evals = DEFAULT_EVALS;
    int rc = cli_parse("calibrate", usage, options, argc, argv, c);
    if (rc) return rc;
    if (c->points.n == 0) return cli_fail("calibrate", "give the measurements: --point KMH:RMS, once per speed");
    if (!c->out) return cli_fail("calibrate", "--out FILE.lua is required: the fitted vehicle set goes there");
    scenario_default(&scn);
    snprintf(scn.name, sizeof scn.name, "calibration");
    val_setup_default(&setup);
    setup.seeds = DEFAULT_SEEDS;   /* unless a start set's record or the flags say */
    setup.duration = DEFAULT_DURATION_S;
    rc = val_options_apply(&c->opt, &scn, &setup, err, sizeof err);
    if (rc == EXIT_INPUT) return cli_fail("calibrate", "%s", err);
    if (rc) {
        fprintf(stderr, "cablab calibrate: %s\n", err);
        return rc;
    }
    calib_init(&c->fit, &scn, &setup, c->points.pts, c->points.n);
    c->fit.max_evals = c->max_evals;
    c->fit.progress = c->json ? stderr : stdout;
    if (!c->fit_text[0]) snprintf(c->fit_text, sizeof c->fit_text, "%s", calib_default_fit());
    char list[sizeof c->fit_text];
    snprintf(list, sizeof list, "%s", c->fit_text);
    for (char *item = strtok(list, ","); item; item = strtok(NULL, ",")) {
        if (strcmp(item, COHERENCE_NAME) == 0) {
            c->fit_coherence = 1;
            continue;
        }
        if (strncmp(item, COHERENCE_NAME ":", strlen(COHERENCE_NAME) + 1) == 0)
            return cli_fail("calibrate", "--fit: coherence is a choice among its options and takes no bounds");
        if (calib_add(&c->fit, item, c->opt.vehicle == NULL, err, sizeof err)) return cli_fail("calibrate", "%s", err);
    }
    return 0;
}

/* ---- the result ------------------------------------------------------- */

static const char *coherence_name(int c) { return field_find(road_fields, "coherence")->choices[c]; }

/* The parameter that sets field f, or NULL. */
static const CalibParam *setter(const Calib *c, const Field *f)
{
    for (int k = 0; k < c->np; k++)
        if (c->par[k].field[0] == f || c->par[k].field[1] == f) return &c->par[k];
    return NULL;
}

/* "x1.594 +-9.5 %" or "-0.5 +-0.1" */
static void format_fit(const CalibParam *p, char *buf, size_t len)
{
    if (p->log)
        snprintf(buf, len, "%s %.4g, ln sd %.3f", p->name, p->value, p->sd);
    else
        snprintf(buf, len, "%s %.4g +-%.3g", p->name, p->value, p->sd);
}

/* The vehicle set: every field that differs from the default truck (the
 * fitted ones always), then the record of how it was fitted. */
static void write_set(FILE *f, const Cal *c, int argc, char **argv, double wall_s)
{
    const Calib *k = &c->fit;
    Params def;
    char text[160];
    params_default(&def);
    fprintf(f, "-- A vehicle set written by `cablab calibrate` (docs/validate.md); the fields\n"
               "-- not listed keep the default truck's.  Load it with `vehicle = require \"...\"`,\n"
               "-- `vehicle = \"NAME\"` (for lua/vehicles/NAME.lua) or `cablab validate --vehicle`.\n--\n-- ");
    fputs("cablab", f);
    for (int i = 0; i < argc; i++) fprintf(f, " %s", argv[i]);
    fprintf(f, "\n--\n-- G_q(n0) %.6g m^3, %s coherence, sensor at x %g m, y %g m, %d road%s of %g s from seed %d\n",
            k->scn.road.gq, coherence_name(k->setup.coherence), k->setup.sensor[0], k->setup.sensor[1],
            k->setup.seeds, k->setup.seeds > 1 ? "s" : "", k->setup.duration, k->setup.seed);
    for (int i = 0; i < k->npts; i++)
        fprintf(f, "-- %6g km/h: measured %.6g m/s^2, simulated %.6g m/s^2, A_c %.2f %%\n", k->pts[i].kmh,
                k->pts[i].rms, k->s[i], val_accuracy_pct(k->pts[i].rms, k->s[i]));
    for (int p = 0; p < k->np; p++) {
        double lo, hi;
        calib_range(&k->par[p], &lo, &hi);
        format_fit(&k->par[p], text, sizeof text);
        fprintf(f, "-- %s (one sd: %.4g-%.4g), start %.4g, bounds %.4g-%.4g%s\n", text, lo, hi, k->par[p].start,
                k->par[p].lo, k->par[p].hi, calib_on_bound(k, p) ? ", ON ITS BOUND" : "");
    }
    fprintf(f, "-- objective %.4g after %d evaluations, %.0f s\nreturn {\n", k->objective, k->evals, wall_s);
    for (const Field *fl = params_fields; fl->name; fl++) {
        if (fl->kind != FIELD_NUM && fl->kind != FIELD_VEC && fl->kind != FIELD_ENUM) continue;
        const char *v = (const char *)&k->scn.vehicle + fl->offset, *d = (const char *)&def + fl->offset;
        const CalibParam *p = setter(k, fl);
        size_t size = fl->kind == FIELD_ENUM ? sizeof(int) : sizeof(double) * (size_t)fl->n;
        if (!p && memcmp(v, d, size) == 0) continue;
        fprintf(f, "  %s = ", fl->name);
        if (fl->kind == FIELD_ENUM) {
            fprintf(f, "\"%s\",\n", fl->choices[*(const int *)v]);
            continue;
        }
        const double *x = (const double *)v;
        if (fl->kind == FIELD_VEC) {
            fputc('{', f);
            for (int i = 0; i < fl->n; i++) fprintf(f, "%s%.10g", i ? ", " : "", x[i]);
            fputc('}', f);
        } else {
            fprintf(f, "%.10g", *x);
        }
        fprintf(f, ",  -- %s%s%s\n", fl->unit, p ? ", fitted: " : "", p ? p->name : "");
    }
    fprintf(f, "  %s = {\n", VEHICLE_SET_META);
    fprintf(f, "    sensor = {%.6g, %.6g},  -- m from the cab's centre of mass, x forward, y left\n",
            k->setup.sensor[0], k->setup.sensor[1]);
    fprintf(f, "    coherence = \"%s\",%s\n", coherence_name(k->setup.coherence), c->fit_coherence ? "  -- fitted" : "");
    fprintf(f, "    seeds = %d, seed = %d, duration = %g,\n  },\n}\n", k->setup.seeds, k->setup.seed, k->setup.duration);
}

static void report(const Cal *c, double wall_s)
{
    const Calib *k = &c->fit;
    if (c->json) {
        Json j;
        json_init(&j, stdout);
        json_object(&j);
        json_kstr(&j, "out", c->out);
        json_knum(&j, "gq_n0", k->scn.road.gq);
        json_kstr(&j, "coherence", coherence_name(k->setup.coherence));
        json_knum(&j, "sensor_x", k->setup.sensor[0]);
        json_knum(&j, "sensor_y", k->setup.sensor[1]);
        json_kint(&j, "seeds", k->setup.seeds);
        json_kint(&j, "seed", k->setup.seed);
        json_knum(&j, "duration", k->setup.duration);
        json_knum(&j, "objective", k->objective);
        json_kint(&j, "evaluations", k->evals);
        json_kint(&j, "poor", calib_poor(k, NULL));
        json_knum(&j, "wall_s", wall_s);
        json_key(&j, "points");
        json_array(&j);
        for (int i = 0; i < k->npts; i++) {
            json_object(&j);
            json_knum(&j, "speed_kmh", k->pts[i].kmh);
            json_knum(&j, "measured_rms", k->pts[i].rms);
            json_knum(&j, "simulated_rms", k->s[i]);
            json_knum(&j, "sigma_ln", k->sigma[i]);
            json_knum(&j, "accuracy_pct", val_accuracy_pct(k->pts[i].rms, k->s[i]));
            json_end(&j);
        }
        json_end(&j);
        json_key(&j, "fitted");
        json_array(&j);
        for (int p = 0; p < k->np; p++) {
            double lo, hi;
            calib_range(&k->par[p], &lo, &hi);
            json_object(&j);
            json_kstr(&j, "name", k->par[p].name);
            json_knum(&j, "value", k->par[p].value);
            json_knum(&j, "sd", k->par[p].sd);
            json_key(&j, "log");
            json_bool(&j, k->par[p].log);
            json_knum(&j, "sd_lo", lo);
            json_knum(&j, "sd_hi", hi);
            json_knum(&j, "start", k->par[p].start);
            json_knum(&j, "lo", k->par[p].lo);
            json_knum(&j, "hi", k->par[p].hi);
            json_key(&j, "on_bound");
            json_bool(&j, calib_on_bound(k, p));
            json_end(&j);
        }
        json_end(&j);
        json_end(&j);
        fputc('\n', stdout);
        return;
    }
    printf("\nfitted (%s coherence, sensor x %g m y %g m, %d roads of %g s, %d evaluations, %.0f s)\n",
           coherence_name(k->setup.coherence), k->setup.sensor[0], k->setup.sensor[1], k->setup.seeds,
           k->setup.duration, k->evals, wall_s);
    printf("  %-18s %10s %21s %10s %10s %10s\n", "parameter", "value", "one sd either side", "start", "low", "high");
    for (int p = 0; p < k->np; p++) {
        double lo, hi;
        calib_range(&k->par[p], &lo, &hi);
        printf("  %-18s %10.4g %10.4g-%-10.4g %10.4g %10.4g %10.4g%s\n", k->par[p].name, k->par[p].value, lo, hi,
               k->par[p].start, k->par[p].lo, k->par[p].hi, calib_on_bound(k, p) ? "  on its bound" : "");
    }
    printf("\n  %10s %14s %14s %8s\n", "speed km/h", "measured m/s2", "simulated", "A_c %");
    for (int i = 0; i < k->npts; i++)
        printf("  %10g %14.5f %14.5f %8.1f\n", k->pts[i].kmh, k->pts[i].rms, k->s[i],
               val_accuracy_pct(k->pts[i].rms, k->s[i]));
    printf("\nwrote %s\n", c->out);
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Fits at every coherence asked for, keeping the best in c->fit.  An exit
 * status. */
static int fit_all(Cal *c)
{
    static Calib trial;        /* large; one per process */
    int first = c->fit_coherence ? 0 : c->fit.setup.coherence;
    int last = c->fit_coherence ? ROAD_COH_WAVELENGTH : first, found = 0;
    for (int coh = first; coh <= last; coh++) {
        trial = c->fit;
        trial.setup.coherence = trial.scn.road.coherence = coh;
        if (c->fit_coherence) fprintf(trial.progress, "-- coherence %s\n", coherence_name(coh));
        int rc = calib_fit(&trial);
        if (rc) {
            fprintf(stderr, "cablab calibrate: %s\n", trial.err);
            return rc;
        }
        if (!found || trial.objective < c->fit.objective) c->fit = trial;
        found = 1;
    }
    return EXIT_OK;
}

int cmd_calibrate(int argc, char **argv)
{
    static Cal c;              /* large (two Scenarios); one per process */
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
    if ((rc = fit_all(&c))) {
        afile_abort(&af);
        return rc;
    }
    int poor = calib_poor(&c.fit, NULL);
    if (poor) {
        fprintf(stderr, "cablab calibrate: warning: a poor fit%s:\n", c.strict ? "; --strict, so nothing is written" : "");
        calib_poor(&c.fit, stderr);
        if (c.strict) {
            afile_abort(&af);
            return EXIT_SIM;
        }
    }
    double wall = now_s() - t0;
    write_set(f, &c, argc, argv, wall);
    if (afile_commit(&af, err, sizeof err)) {
        fprintf(stderr, "cablab calibrate: %s\n", err);
        return EXIT_INPUT;
    }
    report(&c, wall);
    return EXIT_OK;
}
