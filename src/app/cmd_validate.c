/*
 * cmd_validate.c -- `cablab validate`: the model against a measured cab
 * acceleration, as in the paper's validation (sections 2.5-2.6, Eq. 26).
 *
 * Both signals go through the same second-order Butterworth band-pass,
 * 0.5-15 Hz, each at its own sample rate: the measured one at the
 * logger's, the simulated one at the simulation's.  The band is where road
 * irregularities move a truck cab; above it lies engine and driveline
 * vibration that the model does not contain.  The first seconds of both
 * filtered signals are left out of the RMS while the filter settles.  The
 * truck is the passive one (the test truck had no controller), on an
 * ISO 8608 road of the given G_q(n0).  The measurement is a record, or only
 * its RMS (the paper's Table 5 gives no more).  The simulated signal is
 * taken where the sensor sat (validation.c), averaged over several roads
 * when asked, so that one lucky or unlucky road does not decide an
 * accuracy.
 *
 * Settings come in three layers: defaults, then the calibration record of
 * a vehicle set (--vehicle: validating a calibrated truck measures what its
 * fit measured), then the flags.  The options become scenario assignments
 * ("road.speed=5.56"), so the same field tables check them as a scenario
 * file would.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "builtin.h"
#include "cli.h"
#include "csv.h"
#include "json.h"
#include "val_cli.h"

static const char usage[] =
    "usage: cablab validate (--measured FILE | --measured-rms R) --speed KMH (--gq G | --ruler-mm D)\n"
    "                       [--column NAME] [--fs HZ] [--sensor X,Y] [--coherence C]\n"
    "                       [--vehicle NAME|FILE] [--seeds N] [--seed S] [--duration T] [--json]\n"
    "       cablab validate --report ...   (the model selection; validate --report --help)\n"
    "\n"
    "Compares a measured vertical cab acceleration with the simulated passive truck\n"
    "at the same speed on a road of the same roughness: both are band-passed\n"
    "0.5-15 Hz (second-order Butterworth) and their RMS compared by the accuracy\n"
    "A_c = (1 - |M - S| / M) x 100 %.\n"
    "\n"
    "  --measured FILE  CSV with a header row, acceleration in m/s^2; a column\n"
    "                   named t, time or time_s gives the times in seconds\n"
    "  --measured-rms R the measured band-passed RMS in m/s^2, instead of a record\n"
    "  --column NAME    the acceleration column (default: the first numeric one\n"
    "                   other than the time column)\n"
    "  --fs HZ          sample rate of FILE: needed without a time column, and\n"
    "                   used instead of it when given\n"
    "  --speed KMH      the test speed in km/h\n"
    VAL_OPTIONS_HELP
    "  --duration T     simulated time per road [s] (default: as long as the\n"
    "                   record; 60 s with --measured-rms)\n"
    "  --json           print one JSON document instead of the table\n"
    "  -h, --help       this text\n"
    "\n"
    "examples (the record is synthetic, made by the simulator plus noise, not a\n"
    "real measurement; see docs/examples/README.md):\n"
    "  cablab validate --measured docs/examples/measured_20kmh.csv --speed 20 --ruler-mm 3\n"
    "  cablab validate --measured-rms 0.26183 --speed 20 --ruler-mm 3 --vehicle validated\n"
    "\n"
    "exit status: 0 ok, 1 the simulation diverged, 2 bad input.\n";

#define FS_MAX_HZ 1e6       /* a rate no vibration logger reaches: a typo */
/* A measured RMS above this is not a cab on a road (50 g, the range of the
 * paper's accelerometers). */
#define MEASURED_RMS_MAX 490.0

typedef struct ValArgs {
    const char *measured, *column, *vehicle;
    double measured_rms;    /* --measured-rms, 0 until given; used when measured is NULL */
    double fs;              /* 0: from the time column */
    double speed_kmh;       /* 0 until given */
    int have_duration, json;
    ValOptions o;           /* as given, until applied */
    Scenario scn;
    ValSetup setup;
} ValArgs;

typedef struct ValResult {
    double measured_rms, fs, measured_s;
    ValRms sim;
    long samples;
    char column[CSV_MAX_NAME];
} ValResult;

/* --measured-rms: a band-passed RMS a cab on a road can have. */
static int measured_rms_opt(const char *cmd, const CliOpt *opt, char *const *vals, void *at)
{
    ValArgs *a = at;
    if (cli_number(cmd, opt->name, vals[0], -INFINITY, INFINITY, &a->measured_rms)) return EXIT_INPUT;
    if (!(a->measured_rms > 0 && a->measured_rms <= MEASURED_RMS_MAX))
        return cli_fail(cmd, "--measured-rms: %g m/s^2 is not an RMS; it must be above 0 and at most %g m/s^2",
                        a->measured_rms, MEASURED_RMS_MAX);
    return 0;
}

/* --speed in km/h, within the road field's range in m/s. */
static int speed_opt(const char *cmd, const CliOpt *opt, char *const *vals, void *at)
{
    ValArgs *a = at;
    const Field *f = field_find(road_fields, "speed");
    char err[512];
    if (cli_number(cmd, opt->name, vals[0], f->lo * KMH_PER_MS, f->hi * KMH_PER_MS, &a->speed_kmh))
        return EXIT_INPUT;
    if (val_set_num(&a->scn, opt->name, "road.speed", a->speed_kmh / KMH_PER_MS, err, sizeof err))
        return cli_fail(cmd, "%s", err);
    return 0;
}

static const CliOpt options[] = {
    { "--json", CLI_FLAG, .off = offsetof(ValArgs, json) },
    { "--measured", CLI_STR, .off = offsetof(ValArgs, measured) },
    { "--measured-rms", CLI_CALL, .call = measured_rms_opt },
    { "--column", CLI_STR, .off = offsetof(ValArgs, column) },
    { "--fs", CLI_NUM, .off = offsetof(ValArgs, fs), .lo = 1, .hi = FS_MAX_HZ },
    { "--speed", CLI_CALL, .call = speed_opt },
    { .kind = CLI_GROUP, .off = offsetof(ValArgs, o), .group = val_cli_options },
    { .kind = CLI_END },
};

/* Returns 0, CLI_HELPED, or an exit status (message printed). */
static int parse(int argc, char **argv, ValArgs *a)
{
    char err[512];

    memset(a, 0, sizeof *a);
    scenario_default(&a->scn);
    val_setup_default(&a->setup);
    snprintf(a->scn.name, sizeof a->scn.name, "validation");
    int rc = cli_parse("validate", usage, options, argc, argv, a);
    if (rc) return rc;
    if (!a->measured == !(a->measured_rms > 0))
        return a->measured ? cli_fail("validate", "--measured FILE or --measured-rms R, not both")
                           : cli_fail("validate", "add --measured FILE or --measured-rms R");
    if (!(a->speed_kmh > 0)) return cli_fail("validate", "add --speed KMH (the test speed in km/h)");
    if (a->measured_rms > 0 && (a->column || a->fs > 0))
        return cli_fail("validate", "--column and --fs describe a --measured FILE, not --measured-rms");
    a->vehicle = a->o.vehicle;
    a->have_duration = a->o.duration != NULL;
    rc = val_options_apply(&a->o, &a->scn, &a->setup, err, sizeof err);
    if (rc == EXIT_INPUT) return cli_fail("validate", "%s", err);
    if (rc) fprintf(stderr, "cablab validate: %s\n", err);
    return rc;
}

/* The sample rate of the record: --fs, or from its time column, which must
 * then be evenly sampled (each time within half a step of the grid). */
static int sample_rate(const ValArgs *a, const CsvSeries *s, double *fs, char *err, size_t errlen)
{
    *fs = a->fs;
    if (*fs > 0) return 0;
    if (!s->t || s->n < 2) {
        snprintf(err, errlen, "%s: %s; give the sample rate with --fs HZ", a->measured,
                 s->t ? "one row is not a record" : "no time column (t, time or time_s)");
        return -1;
    }
    double span = s->t[s->n - 1] - s->t[0];
    *fs = (double)(s->n - 1) / span;
    for (size_t i = 0; i < s->n; i++)
        if (fabs(s->t[i] - s->t[0] - (double)i / *fs) > 0.5 / *fs) {
            snprintf(err, errlen, "%s: data row %zu: time %g s is off the even %g Hz grid of the record "
                     "(give --fs to ignore the time column)", a->measured, i + 1, s->t[i], *fs);
            return -1;
        }
    return 0;
}

/* Reads and band-passes the record: fills the measured half of *r. */
static int measure(const ValArgs *a, ValResult *r, char *err, size_t errlen)
{
    CsvSeries s;
    BandRms b;
    char msg[320];
    int rc = -1;
    FILE *f = fopen(a->measured, "r");

    memset(&s, 0, sizeof s);
    if (!f) {
        snprintf(err, errlen, "%s: cannot open: %s", a->measured, strerror(errno));
        return -1;
    }
    if (csv_read(f, a->column, &s, msg, sizeof msg)) {
        snprintf(err, errlen, "%s:%s", a->measured, msg);
        goto done;
    }
    if (sample_rate(a, &s, &r->fs, err, errlen)) goto done;
    r->measured_s = (double)s.n / r->fs;
    if (r->measured_s < SKIP_S + MIN_COUNTED_S) {
        snprintf(err, errlen, "%s: %.3g s of data; at least %g s are needed (the first %g s settle the filter)",
                 a->measured, r->measured_s, SKIP_S + MIN_COUNTED_S, SKIP_S);
        goto done;
    }
    if (band_rms_init(&b, r->fs)) {
        snprintf(err, errlen, "%s: a sample rate of %g Hz cannot carry the %g-%g Hz band (it needs above %g Hz)",
                 a->measured, r->fs, BAND_LO_HZ, BAND_HI_HZ, 2 * BAND_HI_HZ);
        goto done;
    }
    /* The band-pass removes a constant offset (gravity, sensor bias) anyway;
     * taking the mean out first spares the filter a start-up step that
     * SKIP_S would have to outlast. */
    double mean = 0;
    for (size_t i = 0; i < s.n; i++) mean += s.v[i] / (double)s.n;
    for (size_t i = 0; i < s.n; i++) band_rms_add(&b, s.v[i] - mean);
    r->measured_rms = band_rms(&b);
    r->samples = (long)s.n;
    snprintf(r->column, sizeof r->column, "%s", s.column);
    rc = 0;
done:
    csv_free(&s);
    fclose(f);
    return rc;
}

/* Simulates: fills the simulated half of *r.  Returns an exit status. */
static int simulate(ValArgs *a, ValResult *r, char *err, size_t errlen)
{
    /* a record is matched by as long a simulation, unless told otherwise */
    if (a->measured && !a->have_duration) a->setup.duration = r->measured_s;
    if (a->setup.duration < SKIP_S + MIN_COUNTED_S) {
        snprintf(err, errlen, "--duration: %g s; at least %g s are needed", a->setup.duration,
                 SKIP_S + MIN_COUNTED_S);
        return EXIT_INPUT;
    }
    return val_simulate(&a->scn, &a->setup, &r->sim, err, errlen);
}

static const char *coherence_name(int c) { return field_find(road_fields, "coherence")->choices[c]; }

static void report(const ValArgs *a, const ValResult *r)
{
    const ValSetup *v = &a->setup;
    double gq = a->scn.road.gq, acc = val_accuracy_pct(r->measured_rms, r->sim.mean);
    if (a->json) {
        Json j;
        json_init(&j, stdout);
        json_object(&j);
        json_knum(&j, "measured_rms", r->measured_rms);
        json_knum(&j, "simulated_rms", r->sim.mean);
        json_knum(&j, "accuracy_pct", acc);
        json_knum(&j, "simulated_rms_sd", r->sim.sd);
        json_knum(&j, "simulated_rms_min", r->sim.min);
        json_knum(&j, "simulated_rms_max", r->sim.max);
        json_knum(&j, "speed_kmh", a->speed_kmh);
        json_knum(&j, "gq_n0", gq);
        if (a->measured) {
            json_kint(&j, "samples", r->samples);
            json_kstr(&j, "column", r->column);
            json_kstr(&j, "file", a->measured);
            json_knum(&j, "fs_hz", r->fs);
        }
        json_knum(&j, "simulated_duration", v->duration);
        json_kint(&j, "seed", v->seed);
        json_kint(&j, "seeds", v->seeds);
        json_knum(&j, "sensor_x", v->sensor[0]);
        json_knum(&j, "sensor_y", v->sensor[1]);
        json_kstr(&j, "coherence", coherence_name(v->coherence));
        json_kstr(&j, "vehicle", a->vehicle ? a->vehicle : "default");
        json_end(&j);
        fputc('\n', stdout);
        return;
    }
    if (a->measured)
        printf("measured   %s, column %s: %ld samples at %g Hz (%.1f s)\n", a->measured, r->column, r->samples,
               r->fs, r->measured_s);
    else
        printf("measured   an RMS given: %g m/s^2\n", r->measured_rms);
    printf("simulated  passive truck (%s vehicle) at %g km/h (%.3g m/s), G_q(n0) %.3g m^3, %s coherence,\n"
           "           %d road%s from seed %d, %g s each at dt %g s\n",
           a->vehicle ? a->vehicle : "default", a->speed_kmh, a->scn.road.speed, gq, coherence_name(v->coherence),
           v->seeds, v->seeds > 1 ? "s" : "", v->seed, v->duration, a->scn.dt);
    printf("sensor     x %+.3g m, y %+.3g m from the cab's centre of mass\n", v->sensor[0], v->sensor[1]);
    printf("band-pass  %g-%g Hz, second-order Butterworth; the first %g s of each left out\n\n", BAND_LO_HZ,
           BAND_HI_HZ, SKIP_S);
    printf("measured RMS    %.4f m/s^2\n", r->measured_rms);
    if (v->seeds > 1)
        printf("simulated RMS   %.4f m/s^2  mean of %d roads, sd %.4f, %.4f-%.4f\n", r->sim.mean, v->seeds,
               r->sim.sd, r->sim.min, r->sim.max);
    else
        printf("simulated RMS   %.4f m/s^2\n", r->sim.mean);
    if (isfinite(acc)) printf("accuracy A_c    %.1f %%\n", acc);
    else printf("accuracy A_c    undefined: the measured RMS is 0\n");
}

int cmd_validate(int argc, char **argv)
{
    ValArgs a;
    ValResult r;
    char err[512];
    for (int i = 0; i < argc; i++)
        if (strcmp(argv[i], "--report") == 0) return val_report(argc, argv);
    int rc = parse(argc, argv, &a);

    if (rc) return rc == CLI_HELPED ? EXIT_OK : rc;
    memset(&r, 0, sizeof r);
    if (a.measured) {
        if (measure(&a, &r, err, sizeof err)) {
            fprintf(stderr, "cablab validate: %s\n", err);
            return EXIT_INPUT;
        }
    } else {
        r.measured_rms = a.measured_rms;
    }
    if ((rc = simulate(&a, &r, err, sizeof err)) != EXIT_OK) {
        fprintf(stderr, "cablab validate: %s\n", err);
        return rc;
    }
    report(&a, &r);
    return EXIT_OK;
}
