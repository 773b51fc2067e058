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
 * ISO 8608 road of the given G_q(n0), for as long as the record lasts.
 *
 * The options become scenario assignments ("road.speed=5.56"), so the same
 * field tables check them as a scenario file would, and no Lua is needed.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "builtin.h"
#include "cli.h"
#include "csv.h"
#include "filter.h"
#include "json.h"
#include "sim.h"

static const char usage[] =
    "usage: cablab validate --measured FILE --speed KMH (--gq G | --ruler-mm D)\n"
    "                       [--column NAME] [--fs HZ] [--duration T] [--seed S] [--json]\n"
    "\n"
    "Compares a measured vertical cab acceleration with the simulated passive truck\n"
    "at the same speed on a road of the same roughness: both are band-passed\n"
    "0.5-15 Hz (second-order Butterworth) and their RMS compared by the accuracy\n"
    "A_c = (1 - |M - S| / M) x 100 %.\n"
    "\n"
    "  --measured FILE  CSV with a header row, acceleration in m/s^2; a column\n"
    "                   named t, time or time_s gives the times in seconds\n"
    "  --column NAME    the acceleration column (default: the first numeric one\n"
    "                   other than the time column)\n"
    "  --fs HZ          sample rate of FILE: needed without a time column, and\n"
    "                   used instead of it when given\n"
    "  --speed KMH      the test speed in km/h\n"
    "  --gq G           road roughness G_q(n0) in m^3, e.g. 20e-6\n"
    "  --ruler-mm D     roughness from a 3 m straightedge reading D in mm\n"
    "                   (IRI = 0.9043 D - 0.0606, G_q(n0) = (IRI / 0.6)^2 1e-6 m^3)\n"
    "  --duration T     simulated time [s] (default: as long as the record)\n"
    "  --seed S         the simulated road's random stream (default 1)\n"
    "  --json           print one JSON document instead of the table\n"
    "  -h, --help       this text\n"
    "\n"
    "example (a synthetic record made by the simulator plus noise, not a real\n"
    "measurement; see docs/examples/README.md):\n"
    "  cablab validate --measured docs/examples/measured_20kmh.csv --speed 20 --ruler-mm 3\n"
    "\n"
    "exit status: 0 ok, 1 the simulation diverged, 2 bad input.\n";

#define BAND_LO_HZ 0.5      /* the paper's band of road-induced cab vibration */
#define BAND_HI_HZ 15.0
/* Left out of both RMS: the band-pass's slowest poles, at the 0.5 Hz edge,
 * decay with a time constant of about 0.45 s, so after 2 s their start-up
 * transient is down to about 1 %. */
#define SKIP_S 2.0
#define MIN_COUNTED_S 1.0   /* a record must leave at least this much after SKIP_S */
/* Straightedge readings accepted: the smallest gives a positive IRI
 * (0.0606 / 0.9043 = 0.067 mm), the largest is a 10 cm hole, not a road. */
#define RULER_MM_MIN 0.07
#define RULER_MM_MAX 100.0
#define KMH_PER_MS 3.6
#define FS_MAX_HZ 1e6       /* a rate no vibration logger reaches: a typo */

typedef struct ValArgs {
    const char *measured, *column;
    double fs;              /* 0: from the time column */
    double speed_kmh;
    int have_duration, json;
    Scenario scn;
} ValArgs;

typedef struct ValResult {
    double measured_rms, simulated_rms, fs, measured_s;
    long samples;
    char column[CSV_MAX_NAME];
} ValResult;

/* The RMS of a signal after the validation band-pass, streamed: no buffer,
 * whatever the length.  Samples within SKIP_S of the start only run the
 * filter. */
typedef struct BandRms {
    Filter f;
    long skip, seen, counted;
    double sq;
} BandRms;

static int band_rms_init(BandRms *b, double fs)
{
    memset(b, 0, sizeof *b);
    b->skip = (long)ceil(SKIP_S * fs);
    return filter_butter_bandpass(&b->f, BAND_LO_HZ, BAND_HI_HZ, fs);
}

static void band_rms_add(BandRms *b, double x)
{
    double y = filter_run(&b->f, x);
    if (b->seen++ < b->skip) return;
    b->sq += y * y;
    b->counted++;
}

static double band_rms(const BandRms *b) { return b->counted ? sqrt(b->sq / (double)b->counted) : 0; }

/* Applies "path=value" to the scenario.  A bad value is reported in err
 * against the flag, without the scenario path the user never typed. */
static int set(Scenario *scn, const char *flag, const char *path, const char *value, char *err, size_t errlen)
{
    char assignment[300], msg[320];
    snprintf(assignment, sizeof assignment, "%s=%s", path, value);
    if (scenario_set_text(scn, assignment, msg, sizeof msg) == 0) return 0;
    const char *colon = strstr(msg, ": ");
    snprintf(err, errlen, "%s: %s", flag, colon ? colon + 2 : msg);
    return -1;
}

static int set_num(Scenario *scn, const char *flag, const char *path, double v, char *err, size_t errlen)
{
    char text[32];
    snprintf(text, sizeof text, "%.17g", v);
    return set(scn, flag, path, text, err, errlen);
}

/* The options that take a value, so that a misspelt one is called unknown
 * rather than short of a value. */
static const char *const value_options[] = {
    "--measured", "--column", "--fs", "--speed", "--gq", "--ruler-mm", "--duration", "--seed", NULL
};

static int takes_value(const char *s)
{
    for (const char *const *o = value_options; *o; o++)
        if (strcmp(s, *o) == 0) return 1;
    return 0;
}

/* Returns 0, 1 after --help, or EXIT_INPUT (message printed). */
static int parse(int argc, char **argv, ValArgs *a)
{
    const Field *speed = field_find(road_fields, "speed");
    int nrough = 0, have_speed = 0;
    double v;
    char err[400];

    memset(a, 0, sizeof *a);
    scenario_default(&a->scn);
    snprintf(a->scn.name, sizeof a->scn.name, "validation");
    for (int i = 1; i < argc; i++) {
        const char *s = argv[i], *val = i + 1 < argc ? argv[i + 1] : NULL;
        if (cli_is_help(s)) {
            fputs(usage, stdout);
            return 1;
        }
        if (strcmp(s, "--json") == 0) {
            a->json = 1;
            continue;
        }
        if (!takes_value(s))
            return cli_fail("validate", "%s \"%s\"", s[0] == '-' ? "unknown option" : "unexpected argument", s);
        if (!val) return cli_fail("validate", "%s needs a value", s);
        i++;
        if (strcmp(s, "--measured") == 0) {
            a->measured = val;
        } else if (strcmp(s, "--column") == 0) {
            a->column = val;
        } else if (strcmp(s, "--fs") == 0) {
            if (cli_number("validate", s, val, 1, FS_MAX_HZ, &a->fs)) return EXIT_INPUT;
        } else if (strcmp(s, "--speed") == 0) {
            if (cli_number("validate", s, val, speed->lo * KMH_PER_MS, speed->hi * KMH_PER_MS, &a->speed_kmh))
                return EXIT_INPUT;
            if (set_num(&a->scn, s, "road.speed", a->speed_kmh / KMH_PER_MS, err, sizeof err))
                return cli_fail("validate", "%s", err);
            have_speed = 1;
        } else if (strcmp(s, "--gq") == 0) {
            if (set(&a->scn, s, "road.gq_n0", val, err, sizeof err)) return cli_fail("validate", "%s", err);
            /* in a scenario 0 means "G_q from the class", which is not what
             * someone giving --gq asked for */
            if (!(a->scn.road.gq > 0)) return cli_fail("validate", "--gq: G_q(n0) must be above 0 m^3");
            nrough++;
        } else if (strcmp(s, "--ruler-mm") == 0) {
            if (cli_number("validate", s, val, RULER_MM_MIN, RULER_MM_MAX, &v)) return EXIT_INPUT;
            if (set_num(&a->scn, s, "road.gq_n0", road_gq_from_straightedge(v), err, sizeof err))
                return cli_fail("validate", "%s", err);
            nrough++;
        } else if (strcmp(s, "--duration") == 0) {
            if (set(&a->scn, s, "duration", val, err, sizeof err)) return cli_fail("validate", "%s", err);
            a->have_duration = 1;
        } else {   /* --seed, the last of value_options */
            if (set(&a->scn, s, "road.seed", val, err, sizeof err)) return cli_fail("validate", "%s", err);
        }
    }
    if (!a->measured || !have_speed) return cli_fail("validate", "--measured and --speed are required");
    if (nrough != 1) return cli_fail("validate", "give the road roughness once: --gq G or --ruler-mm D");
    return 0;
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

/* Feeds each step's cab heave acceleration to the band-pass RMS. */
static int band_sample(void *ud, Sim *sim)
{
    band_rms_add(ud, sim_lane(sim, 0)->xdot[NQ + Q_ZC]);
    return 0;
}

/* Runs the passive truck and band-passes its cab heave acceleration: fills
 * the simulated half of *r.  Returns an exit status. */
static int simulate(ValArgs *a, ValResult *r, char *err, size_t errlen)
{
    BandRms b;
    int rc = EXIT_INPUT;

    if (!a->have_duration && set_num(&a->scn, "--measured", "duration", r->measured_s, err, errlen)) return EXIT_INPUT;
    const Scenario *scn = &a->scn;
    if (scn->duration < SKIP_S + MIN_COUNTED_S) {
        snprintf(err, errlen, "--duration: %g s; at least %g s are needed", scn->duration, SKIP_S + MIN_COUNTED_S);
        return EXIT_INPUT;
    }
    if (band_rms_init(&b, 1 / scn->dt)) {
        snprintf(err, errlen, "dt: %g s is too coarse for the %g Hz band edge", scn->dt, BAND_HI_HZ);
        return EXIT_INPUT;
    }
    Scenario passive = *scn;
    passive.ncontrollers = 0;          /* the passive truck alone */
    Sim *sim = sim_build(&passive, NULL, NULL, &rc, err, errlen);
    if (!sim) return rc;
    if (sim_run(sim, band_sample, &b)) {
        snprintf(err, errlen, "%s", sim_error(sim));
        rc = EXIT_SIM;
    } else {
        r->simulated_rms = band_rms(&b);
    }
    sim_free(sim);
    return rc;
}

/* Eq. 26; NAN when the measured RMS is 0 (written as null in JSON). */
static double accuracy_pct(const ValResult *r)
{
    return r->measured_rms > 0 ? (1 - fabs(r->measured_rms - r->simulated_rms) / r->measured_rms) * 100 : NAN;
}

static void report(const ValArgs *a, const ValResult *r)
{
    double gq = a->scn.road.gq, acc = accuracy_pct(r);
    if (a->json) {
        Json j;
        json_init(&j, stdout);
        json_object(&j);
        json_knum(&j, "measured_rms", r->measured_rms);
        json_knum(&j, "simulated_rms", r->simulated_rms);
        json_knum(&j, "accuracy_pct", acc);
        json_knum(&j, "speed_kmh", a->speed_kmh);
        json_knum(&j, "gq_n0", gq);
        json_kint(&j, "samples", r->samples);
        json_kstr(&j, "column", r->column);
        json_kstr(&j, "file", a->measured);
        json_knum(&j, "fs_hz", r->fs);
        json_knum(&j, "simulated_duration", a->scn.duration);
        json_kint(&j, "seed", a->scn.road.seed);
        json_end(&j);
        fputc('\n', stdout);
        return;
    }
    printf("measured   %s, column %s: %ld samples at %g Hz (%.1f s)\n", a->measured, r->column, r->samples, r->fs,
           r->measured_s);
    printf("simulated  passive truck at %g km/h (%.3g m/s), G_q(n0) %.3g m^3, seed %d, %g s at dt %g s\n",
           a->speed_kmh, a->scn.road.speed, gq, a->scn.road.seed, a->scn.duration, a->scn.dt);
    printf("band-pass  %g-%g Hz, second-order Butterworth; the first %g s of each left out\n\n", BAND_LO_HZ,
           BAND_HI_HZ, SKIP_S);
    printf("measured RMS    %.4f m/s^2\n", r->measured_rms);
    printf("simulated RMS   %.4f m/s^2\n", r->simulated_rms);
    if (isfinite(acc)) printf("accuracy A_c    %.1f %%\n", acc);
    else printf("accuracy A_c    undefined: the measured RMS is 0\n");
}

int cmd_validate(int argc, char **argv)
{
    ValArgs a;
    ValResult r;
    char err[512];
    int rc = parse(argc, argv, &a);

    if (rc) return rc == 1 ? EXIT_OK : rc;
    memset(&r, 0, sizeof r);
    if (measure(&a, &r, err, sizeof err)) {
        fprintf(stderr, "cablab validate: %s\n", err);
        return EXIT_INPUT;
    }
    if ((rc = simulate(&a, &r, err, sizeof err)) != EXIT_OK) {
        fprintf(stderr, "cablab validate: %s\n", err);
        return rc;
    }
    report(&a, &r);
    return EXIT_OK;
}
