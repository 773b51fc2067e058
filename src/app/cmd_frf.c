/*
 * cmd_frf.c -- `cablab frf`: frequency responses of the linearised truck
 * as a table of peaks, JSON, CSV or a figure.
 *
 * The responses are computed once (frf.c) into one table of magnitudes and
 * phases that every writer reads, so the JSON, the CSV and the figure show
 * the same numbers.  A scenario brings its vehicle and, through its speed,
 * the delay of the rear wheels behind the front ones; without one the
 * default truck is shaken in phase.
 */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "afile.h"
#include "cli.h"
#include "frf.h"
#include "json.h"
#include "plot.h"
#include "run.h"

#define FRF_FMIN 0.1        /* Hz: below the lowest cab mode (0.7 Hz) by a decade */
#define FRF_FMAX 60.0       /* Hz: above the front wheel hop (52 Hz) */
#define FRF_POINTS 400      /* 145 per decade: a 1.6 % step, refined at peaks */
#define FRF_MAX_POINTS 100000
/* A largest response below this (in any output's unit per metre) is the
 * round-off of one the input cannot excite: roll from an in-phase shake. */
#define FRF_NO_RESPONSE 1e-9
#define FRF_PLOT_DECADES 5  /* of magnitude a figure shows below its largest response */

static const char usage[] =
    "usage: cablab frf [SCENARIO] [--json] [--csv FILE] [--plot FILE]\n"
    "                  [--fmin F] [--fmax F] [--points N] [--set KEY=VALUE]... [--trust]\n"
    "\n"
    "Frequency responses of the truck linearised about its static equilibrium,\n"
    "from the road height under each wheel (q1 FL, q2 FR, q3 RR, q4 RL) and from\n"
    "all four in phase (input \"all\"; with a SCENARIO the rear wheels meet the\n"
    "road wheelbase/speed later) to cab heave, pitch and roll acceleration (also\n"
    "ISO 2631 weighted: Wk heave, We pitch and roll), cab heave displacement,\n"
    "mount travel and dynamic tire load.  Prints the peak of each response to\n"
    "the \"all\" input.\n"
    "\n"
    "  --json          {\"freq_hz\": [...], \"responses\": [{\"input\", \"output\", \"unit\",\n"
    "                  \"mag\", \"phase_deg\", \"peak_hz\"}]}\n"
    "  --csv FILE      freq_hz, then INPUT:OUTPUT_mag and INPUT:OUTPUT_phase_deg\n"
    "  --plot FILE     magnitude and phase of the cab accelerations, mount travel\n"
    "                  and tire load (.png, .svg or .pdf; gnuplot)\n"
    "  --fmin F        lowest frequency [Hz] (default 0.1)\n"
    "  --fmax F        highest frequency [Hz] (default 60)\n"
    "  --points N      frequencies, log-spaced (default 400)\n"
    "  --set K=V       override a scenario field, e.g. vehicle.cab_mass=1100\n"
    "  --trust         full Lua libraries for the scenario (docs/security.md)\n"
    "  -h, --help      this text\n";

typedef struct Frf {
    size_t n;
    double *f, delay;
    double *mag[FRF_NOUT][FRF_NIN], *phase[FRF_NOUT][FRF_NIN];
} Frf;

static void frf_free(Frf *r)
{
    free(r->f);
    for (int o = 0; o < FRF_NOUT; o++)
        for (int i = 0; i < FRF_NIN; i++) free(r->mag[o][i]), free(r->phase[o][i]);
}

static int frf_compute(Frf *r, const Scenario *scn, int delayed, double fmin, double fmax, char *err, size_t errlen)
{
    Model m;
    Linear lin;
    if (model_init(&m, &scn->vehicle, err, errlen)) return EXIT_INPUT;
    if (linear_new(&lin, &m)) {
        snprintf(err, errlen, "out of memory");
        return EXIT_SIM;
    }
    r->delay = delayed && scn->road.speed > 0 ? (scn->vehicle.d1 + scn->vehicle.d2) / scn->road.speed : 0;
    int ok = (r->f = malloc(r->n * sizeof *r->f)) != NULL;
    for (int o = 0; o < FRF_NOUT; o++)
        for (int i = 0; i < FRF_NIN; i++)
            ok &= (r->mag[o][i] = malloc(r->n * sizeof(double))) && (r->phase[o][i] = malloc(r->n * sizeof(double)));
    if (ok) frf_logspace(fmin, fmax, r->n, r->f);
    for (size_t k = 0; ok && k < r->n; k++) {
        double complex h[FRF_NOUT][FRF_NIN];
        if (frf_eval(&lin, &m, r->f[k], r->delay, h)) {
            snprintf(err, errlen, "the linear model is singular at %g Hz", r->f[k]);
            linear_free(&lin);
            return EXIT_SIM;
        }
        for (int o = 0; o < FRF_NOUT; o++)
            for (int i = 0; i < FRF_NIN; i++) {
                r->mag[o][i][k] = cabs(h[o][i]);
                r->phase[o][i][k] = carg(h[o][i]) * 180 / M_PI;
            }
    }
    linear_free(&lin);
    if (!ok) snprintf(err, errlen, "out of memory");
    return ok ? EXIT_OK : EXIT_SIM;
}

static double peak(const Frf *r, int o, int i)
{
    return frf_peak(r->f, r->mag[o][i], r->n, r->f[0], r->f[r->n - 1]);
}

static void write_json(const Frf *r)
{
    Json j;
    json_init(&j, stdout);
    json_object(&j);
    json_knum(&j, "rear_delay_s", r->delay);
    json_key(&j, "freq_hz");
    json_array(&j);
    for (size_t k = 0; k < r->n; k++) json_num(&j, r->f[k]);
    json_end(&j);
    json_key(&j, "responses");
    json_array(&j);
    for (int o = 0; o < FRF_NOUT; o++)
        for (int i = 0; i < FRF_NIN; i++) {
            json_object(&j);
            json_kstr(&j, "input", frf_inputs[i]);
            json_kstr(&j, "output", frf_outputs[o].name);
            json_kstr(&j, "unit", frf_outputs[o].unit);
            json_knum(&j, "peak_hz", peak(r, o, i));
            json_key(&j, "mag");
            json_array(&j);
            for (size_t k = 0; k < r->n; k++) json_num(&j, r->mag[o][i][k]);
            json_end(&j);
            json_key(&j, "phase_deg");
            json_array(&j);
            for (size_t k = 0; k < r->n; k++) json_num(&j, r->phase[o][i][k]);
            json_end(&j);
            json_end(&j);
        }
    json_end(&j);
    json_end(&j);
    fputc('\n', stdout);
}

static int write_csv(const Frf *r, const char *path)
{
    AFile af;
    char err[512];
    FILE *f = afile_open(&af, path, err, sizeof err);
    if (!f) {
        fprintf(stderr, "cablab frf: %s\n", err);
        return EXIT_INPUT;
    }
    fputs("freq_hz", f);
    for (int o = 0; o < FRF_NOUT; o++)
        for (int i = 0; i < FRF_NIN; i++)
            fprintf(f, ",%s:%s_mag,%s:%s_phase_deg", frf_inputs[i], frf_outputs[o].name, frf_inputs[i],
                    frf_outputs[o].name);
    fputc('\n', f);
    for (size_t k = 0; k < r->n; k++) {
        fprintf(f, "%.6g", r->f[k]);
        for (int o = 0; o < FRF_NOUT; o++)
            for (int i = 0; i < FRF_NIN; i++) fprintf(f, ",%.6g,%.5g", r->mag[o][i][k], r->phase[o][i][k]);
        fputc('\n', f);
    }
    if (afile_commit(&af, err, sizeof err)) {
        fprintf(stderr, "cablab frf: %s\n", err);
        return EXIT_INPUT;
    }
    return EXIT_OK;
}

/* The gnuplot column (from 1, frequency first) of output o's magnitude for
 * input i; its phase is the next one. */
static int column(int o, int i)
{
    return 2 + 2 * (o * FRF_NIN + i);
}

/* Magnitude (log-log) on the left, phase on the right, one row per output
 * in rows[]; one colour per input, and beside each cab acceleration the
 * "all" input's ISO 2631 weighted response, dashed. */
static int write_plot(const Frf *r, const char *path, const char *name)
{
    static const int rows[] = { FRF_HEAVE_ACC, FRF_PITCH_ACC, FRF_ROLL_ACC, FRF_TRAVEL1, FRF_TIRE1 };
    enum { NROWS = sizeof rows / sizeof rows[0], NCOL = 1 + 2 * FRF_NOUT * FRF_NIN, WIDTH = 1200, HEIGHT = 1500 };
    char err[512], text[300], q[320];
    Plot *p = plot_open(path, WIDTH, HEIGHT, err, sizeof err);
    if (!p) goto fail;
    plot_block_begin(p, "frf");
    for (size_t k = 0; k < r->n; k++) {
        double row[NCOL];
        row[0] = r->f[k];
        for (int o = 0; o < FRF_NOUT; o++)
            for (int i = 0; i < FRF_NIN; i++) {
                row[column(o, i) - 1] = r->mag[o][i][k];
                row[column(o, i)] = r->phase[o][i][k];   /* the next column */
            }
        plot_block_row(p, row, NCOL);
    }
    plot_block_end(p);
    if (r->delay > 0)
        snprintf(text, sizeof text, "Frequency response of the linearised truck: %s (rear wheels %.3f s behind)",
                 name, r->delay);
    else
        snprintf(text, sizeof text, "Frequency response of the linearised truck: %s (all four wheels in phase)",
                 name);
    plot_cmd(p, "set multiplot layout %d,2 title %s", NROWS, plot_quote(text, q, sizeof q));
    plot_cmd(p, "set logscale x; set xlabel 'frequency [Hz]'; set key top right font ',8' samplen 2");
    for (int k = 0; k < NROWS; k++) {
        int o = rows[k];
        snprintf(text, sizeof text, "%s [%s]", frf_outputs[o].what, frf_outputs[o].unit);
        /* from the largest response down FRF_PLOT_DECADES: an input that
         * cannot move this output (roll from the in-phase shake) is round-off,
         * 1e-14, and would otherwise squash the rest into the top band */
        double top = 0;
        for (int i = 0; i < FRF_NIN; i++)
            for (size_t k = 0; k < r->n; k++) top = fmax(top, r->mag[o][i][k]);
        double floor_mag = top * pow(10, -FRF_PLOT_DECADES);
        plot_cmd(p, "set logscale y; set format y '%%g'; set yrange [%g:%g]; set ylabel %s", floor_mag, top * 2,
                 plot_quote(text, q, sizeof q));
        plot_text(p, "plot ");
        for (int i = 0; i < FRF_NIN; i++)
            plot_text(p, "%s$frf using 1:%d with lines lw %d lc rgb '%s' title '%s'", i ? ", " : "",
                      column(o, i), i == FRF_ALL ? 2 : 1, plot_colour(i), frf_inputs[i]);
        if (o <= FRF_ROLL_ACC)
            plot_text(p, ", $frf using 1:%d with lines dt 2 lc rgb '%s' title 'all, %s'",
                      column(o + FRF_HEAVE_WK - FRF_HEAVE_ACC, FRF_ALL), plot_colour(FRF_ALL),
                      o == FRF_HEAVE_ACC ? "Wk" : "We");
        plot_cmd(p, "%s", "");
        plot_cmd(p, "unset logscale y; set format y '%%g'; set yrange [-180:180]; set ytics 90;"
                    " set ylabel 'phase [deg]'");
        plot_text(p, "plot ");
        for (int i = 0; i < FRF_NIN; i++)
            /* the phase of a response under the floor is the phase of round-off */
            plot_text(p, "%s$frf using 1:($%d > %g ? $%d : NaN) with lines lw %d lc rgb '%s' notitle",
                      i ? ", " : "", column(o, i), floor_mag, column(o, i) + 1, i == FRF_ALL ? 2 : 1,
                      plot_colour(i));
        plot_cmd(p, "%s", "");
        plot_cmd(p, "set ytics autofreq");
    }
    plot_cmd(p, "unset multiplot");
    if (plot_close(p, err, sizeof err)) goto fail;
    return EXIT_OK;
fail:
    fprintf(stderr, "cablab frf: %s\n", err);
    return EXIT_INPUT;
}

static void write_table(const Frf *r)
{
    printf("response to all four wheels%s, %g-%g Hz\n", r->delay > 0 ? " (rear delayed)" : " in phase", r->f[0],
           r->f[r->n - 1]);
    printf("  output             unit          |H| at %-6g  peak [Hz]  |H| at peak\n", r->f[0]);
    for (int o = 0; o < FRF_NOUT; o++) {
        double fp = peak(r, o, FRF_ALL);
        size_t k = 0;
        while (k + 1 < r->n && r->f[k + 1] <= fp) k++;
        if (r->mag[o][FRF_ALL][k] < FRF_NO_RESPONSE)
            printf("  %-18s %-12s  no response: the input is symmetric to it\n", frf_outputs[o].name,
                   frf_outputs[o].unit);
        else
            printf("  %-18s %-12s  %12.4g  %9.3f  %11.4g\n", frf_outputs[o].name, frf_outputs[o].unit,
                   r->mag[o][FRF_ALL][0], fp, r->mag[o][FRF_ALL][k]);
    }
}

typedef struct FrfArgs {
    CliScenario sa;
    const char *csv, *plot;
    int json;
    double fmin, fmax, points;
} FrfArgs;

static const CliOpt options[] = {
    { .kind = CLI_GROUP, .off = offsetof(FrfArgs, sa), .group = cli_scenario_options },
    { "--json", CLI_FLAG, .off = offsetof(FrfArgs, json) },
    { "--fmin", CLI_NUM, .off = offsetof(FrfArgs, fmin), .lo = 1e-4, .hi = 1e4 },
    { "--fmax", CLI_NUM, .off = offsetof(FrfArgs, fmax), .lo = 1e-4, .hi = 1e4 },
    { "--points", CLI_NUM, .off = offsetof(FrfArgs, points), .lo = 2, .hi = FRF_MAX_POINTS },
    { "--csv", CLI_STR, .off = offsetof(FrfArgs, csv) },
    { "--plot", CLI_STR, .off = offsetof(FrfArgs, plot) },
    { .kind = CLI_END },
};

int cmd_frf(int argc, char **argv)
{
    FrfArgs a = { .fmin = FRF_FMIN, .fmax = FRF_FMAX, .points = FRF_POINTS };
    const CliScenario *sa = &a.sa;
    char err[512];
    int rc = cli_parse("frf", usage, options, argc, argv, &a);

    if (rc) return rc == CLI_HELPED ? EXIT_OK : rc;
    if (a.fmin >= a.fmax) return cli_fail("frf", "--fmin %g must be below --fmax %g", a.fmin, a.fmax);
    if (a.plot && plot_check_path(a.plot, err, sizeof err)) return cli_fail("frf", "%s", err);

    Scenario scn;
    if (sa->path) {
        Script *script = NULL;
        ScriptOpts opts;
        script_opts_default(&opts);
        opts.trust = sa->trust;
        rc = run_load(sa->path, &opts, sa->sets, sa->nsets, &script, &scn, err, sizeof err);
        if (!rc && script_is_program(script)) {
            snprintf(err, sizeof err, "%s is a program, not a scenario table", sa->path);
            rc = EXIT_INPUT;
        }
        script_free(script);
    } else {
        scenario_default(&scn);
        for (int i = 0; i < sa->nsets && !rc; i++)
            rc = scenario_set_text(&scn, sa->sets[i], err, sizeof err) ? EXIT_INPUT : EXIT_OK;
    }
    if (rc) {
        fprintf(stderr, "cablab frf: %s\n", err);
        return rc;
    }

    Frf r = { .n = (size_t)a.points };
    rc = frf_compute(&r, &scn, sa->path != NULL, a.fmin, a.fmax, err, sizeof err);
    if (rc) fprintf(stderr, "cablab frf: %s\n", err);
    if (!rc && a.csv) rc = write_csv(&r, a.csv);
    if (!rc && a.plot) rc = write_plot(&r, a.plot, sa->path ? scn.name : "default truck");
    if (!rc) {
        if (a.json) write_json(&r);
        else write_table(&r);
    }
    frf_free(&r);
    return rc;
}
