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
#include "guarded.h"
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
    "  --plot FILE     magnitude and (unwrapped) phase of the cab accelerations,\n"
    "                  mount travel and tire load (.png, .svg or .pdf, 16:9; gnuplot)\n"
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

/* The table of responses into f (an atomic file the parent opened). */
static void write_csv(FILE *f, const Frf *r)
{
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
}

/* Line widths of q1..q4 and "all", drawn in that order: a wide line under a
 * narrower one, so inputs that give the same response (left and right of a
 * symmetric truck) show as bands of two colours rather than hiding. */
static const double input_width[FRF_NIN] = { 8, 5.5, 3.5, 1.5, 2 };

/* 1 when inputs i and j give output o the same magnitude everywhere. */
static int same_response(const Frf *r, int o, int i, int j)
{
    for (size_t k = 0; k < r->n; k++)
        if (fabs(r->mag[o][i][k] - r->mag[o][j][k]) > 1e-9 * fmax(r->mag[o][i][k], FRF_NO_RESPONSE)) return 0;
    return 1;
}

/* The column header of output o: what it is, its unit, and which inputs
 * coincide ("q1=q2", one colour hides another) or give nothing ("all=0",
 * round-off under the floor, not drawn), so the panel says why a colour is
 * missing. */
static void panel_title(const Frf *r, int o, double floor_mag, char *buf, size_t len)
{
    static const char *const what[] = {
        [FRF_HEAVE_ACC] = "cab heave acc.", [FRF_PITCH_ACC] = "cab pitch acc.", [FRF_ROLL_ACC] = "cab roll acc.",
        [FRF_TRAVEL1] = "mount 1 travel", [FRF_TIRE1] = "tire 1 load",
    };
    char unit[32];
    size_t k = (size_t)snprintf(buf, len, "%s\n[%s]\n", what[o], plot_unit(frf_outputs[o].unit, unit, sizeof unit));
    const char *sep = "";
    for (int i = 0; i < FRF_NIN && k < len; i++) {
        double top = 0;
        for (size_t f = 0; f < r->n; f++) top = fmax(top, r->mag[o][i][f]);
        int twin = -1;
        for (int j = 0; j < i && twin < 0; j++)
            if (same_response(r, o, j, i)) twin = j;
        if (top < floor_mag) k += (size_t)snprintf(buf + k, len - k, "%s%s=0", sep, frf_inputs[i]), sep = " ";
        else if (twin >= 0) k += (size_t)snprintf(buf + k, len - k, "%s%s=%s", sep, frf_inputs[twin], frf_inputs[i]), sep = " ";
    }
}

/* The outputs drawn, a column each: magnitude (log-log) above, unwrapped
 * phase below; one colour per input, the legend above them all, and
 * beside each cab acceleration the "all" input's ISO 2631 weighted
 * response, dashed.  A response under the figure's floor (FRF_PLOT_DECADES
 * below the output's largest) is round-off and is not drawn. */
static int write_plot(Plot *p, const Frf *r, const char *name, char *const *sets, int nsets)
{
    static const int cols[] = { FRF_HEAVE_ACC, FRF_PITCH_ACC, FRF_ROLL_ACC, FRF_TRAVEL1, FRF_TIRE1 };
    enum { NCOLS = sizeof cols / sizeof cols[0] };
    const double left = 0.085, right = 0.99, gap = 0.06, top = 0.72, mid = 0.45, bottom = 0.11;
    char text[1100], q[2300];
    double *ph = malloc(r->n * sizeof *ph);
    double *row = ph ? malloc((1 + 2 * NCOLS * FRF_NIN + NCOLS) * r->n * sizeof *row) : NULL;
    if (!row) {
        free(ph);
        fprintf(stderr, "cablab frf: --plot: out of memory\n");
        return EXIT_SIM;
    }
    double floor_mag[NCOLS];
    for (int c = 0; c < NCOLS; c++) {
        double m = 0;
        for (int i = 0; i < FRF_NIN; i++)
            for (size_t k = 0; k < r->n; k++) m = fmax(m, r->mag[cols[c]][i][k]);
        floor_mag[c] = m * pow(10, -FRF_PLOT_DECADES);
    }
    /* per column and input: magnitude, and the phase unwrapped where the
     * magnitude is above the floor (NaN elsewhere) */
    plot_block_begin(p, "frf");
    enum { W = 1 + 2 * NCOLS * FRF_NIN + NCOLS };   /* the weighted "all" of each column last */
    for (size_t k = 0; k < r->n; k++) row[k * W] = r->f[k];
    for (int c = 0; c < NCOLS; c++) {
        int o = cols[c];
        for (int i = 0; i < FRF_NIN; i++) {
            for (size_t k = 0; k < r->n; k++) ph[k] = r->mag[o][i][k] > floor_mag[c] ? r->phase[o][i][k] : NAN;
            plot_unwrap_deg(ph, r->n);
            for (size_t k = 0; k < r->n; k++) {
                row[k * W + 1 + 2 * (c * FRF_NIN + i)] = r->mag[o][i][k];
                row[k * W + 2 + 2 * (c * FRF_NIN + i)] = ph[k];
            }
        }
        for (size_t k = 0; k < r->n; k++)
            row[k * W + 1 + 2 * NCOLS * FRF_NIN + c] = o <= FRF_ROLL_ACC ? r->mag[o + FRF_HEAVE_WK][FRF_ALL][k] : NAN;
    }
    for (size_t k = 0; k < r->n; k++) plot_block_row(p, row + k * W, W);
    plot_block_end(p);

    int k = snprintf(text, sizeof text, "Frequency response: ");
    plot_title(text + k, sizeof text - (size_t)k, name, sets, nsets);
    k = (int)strlen(text);
    if (r->delay > 0) snprintf(text + k, sizeof text - (size_t)k, " · rear wheels %.3f s behind", r->delay);
    else snprintf(text + k, sizeof text - (size_t)k, " · all four wheels in phase");
    plot_cmd(p, "set multiplot title %s", plot_quote(text, q, sizeof q));
    plot_cmd(p, "set logscale x; set format x '%%g'; set xrange [%g:%g]", r->f[0], r->f[r->n - 1]);
    plot_cmd(p, "unset key; set label 1 'frequency [Hz]' at screen %g, screen 0.04 center", (left + right) / 2);
    /* the inputs' line styles, and the weighted "all" dashed after them */
    char style[FRF_NIN + 1][96];
    for (int i = 0; i < FRF_NIN; i++)
        snprintf(style[i], sizeof style[i], "lw %g lc rgb '%s'", input_width[i], plot_colour(i));
    snprintf(style[FRF_NIN], sizeof style[FRF_NIN], "dt 2 lw 2 lc rgb '%s'", plot_colour(FRF_ALL));
    double w = (right - left + gap) / NCOLS;
    for (int c = 0; c < NCOLS; c++) {
        int o = cols[c];
        double x0 = left + c * w, x1 = x0 + w - gap;
        double lo = INFINITY, hi = -INFINITY;
        for (size_t f = 0; f < r->n; f++)
            for (int i = 0; i < FRF_NIN; i++) {
                double v = row[f * W + 2 + 2 * (c * FRF_NIN + i)];
                if (isfinite(v)) lo = fmin(lo, v), hi = fmax(hi, v);
            }
        panel_title(r, o, floor_mag[c], text, sizeof text);
        plot_frame(p, x0, x1, mid, top);
        plot_cmd(p, "set title %s; set format x ''", plot_quote_lines(text, q, sizeof q));
        plot_cmd(p, "set logscale y; set format y '1e%%T'; set yrange [%g:%g]; set ytics autofreq", floor_mag[c],
                 floor_mag[c] * pow(10, FRF_PLOT_DECADES) * 2);
        plot_cmd(p, c ? "unset ylabel" : "set ylabel '|H|'");
        plot_text(p, "plot ");
        for (int i = 0; i < FRF_NIN; i++)
            plot_text(p, "%s$frf using 1:%d with lines %s notitle", i ? ", " : "", 2 + 2 * (c * FRF_NIN + i), style[i]);
        if (o <= FRF_ROLL_ACC) plot_text(p, ", $frf using 1:%d with lines %s notitle", 2 + 2 * NCOLS * FRF_NIN + c, style[FRF_NIN]);
        plot_cmd(p, "%s", "");
        /* the phase: 90 degree ticks while they fit, coarser when it turns far */
        double span = hi > lo ? hi - lo : 360;
        plot_frame(p, x0, x1, bottom, mid - 0.03);
        plot_cmd(p, "unset title; set format x '%%g'; unset logscale y; set format y '%%g'");
        plot_cmd(p, "set yrange [%g:%g]; set ytics %d", hi > lo ? 90 * floor(lo / 90) : -180,
                 hi > lo ? 90 * ceil(hi / 90) : 180, span <= 360 ? 90 : span <= 720 ? 180 : 360 * (int)ceil(span / 1440));
        plot_cmd(p, c ? "unset ylabel" : "set ylabel 'phase [deg]'");
        plot_text(p, "plot ");
        for (int i = 0; i < FRF_NIN; i++)
            plot_text(p, "%s$frf using 1:%d with lines %s notitle", i ? ", " : "", 3 + 2 * (c * FRF_NIN + i), style[i]);
        plot_cmd(p, "%s", "");
    }
    const char *titles[FRF_NIN + 1] = { [FRF_NIN] = "all, Wk/We weighted" }, *styles[FRF_NIN + 1];
    for (int i = 0; i <= FRF_NIN; i++) {
        if (i < FRF_NIN) titles[i] = frf_inputs[i];
        styles[i] = style[i];
    }
    plot_legend(p, FRF_NIN + 1, titles, styles);
    plot_cmd(p, "unset multiplot");
    free(row);
    free(ph);
    return EXIT_OK;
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

/* The command's work, contained (guarded_run) when a scenario is loaded:
 * the series and the figure go to the outputs the parent opened. */
typedef struct FrfJob {
    const FrfArgs *a;
    ScriptOpts opts;
    FILE *csv;           /* --csv, NULL without */
    Plot *plot;          /* --plot, NULL without */
} FrfJob;

/* What the work tells the parent: which outputs are whole. */
typedef struct FrfReply {
    int keep_csv, keep_plot;
} FrfReply;

static int frf_body(void *ud, void *reply)
{
    const FrfJob *job = ud;
    const FrfArgs *a = job->a;
    const CliScenario *sa = &a->sa;
    FrfReply *keep = reply;
    char err[512];
    int rc = EXIT_OK;
    Scenario scn;
    if (sa->path) {
        Script *script = NULL;
        rc = run_load(sa->path, &job->opts, sa->sets, sa->nsets, &script, &scn, err, sizeof err);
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

    Frf r = { .n = (size_t)a->points };
    rc = frf_compute(&r, &scn, sa->path != NULL, a->fmin, a->fmax, err, sizeof err);
    if (rc) fprintf(stderr, "cablab frf: %s\n", err);
    if (!rc && job->csv) write_csv(job->csv, &r), keep->keep_csv = 1;
    if (!rc && job->plot && !(rc = write_plot(job->plot, &r, sa->path ? scn.name : "default truck", sa->sets, sa->nsets)))
        keep->keep_plot = 1;
    if (!rc) {
        if (a->json) write_json(&r);
        else write_table(&r);
    }
    frf_free(&r);
    return rc;
}

int cmd_frf(int argc, char **argv)
{
    FrfArgs a = { .fmin = FRF_FMIN, .fmax = FRF_FMAX, .points = FRF_POINTS };
    FrfJob job = { .a = &a };
    FrfReply keep = { 0 };
    AFile af;
    char err[512];
    int rc = cli_parse("frf", usage, options, argc, argv, &a);

    if (rc) return rc == CLI_HELPED ? EXIT_OK : rc;
    if (a.fmin >= a.fmax) return cli_fail("frf", "--fmin %g must be below --fmax %g", a.fmin, a.fmax);
    if (a.plot && plot_check_path(a.plot, err, sizeof err)) return cli_fail("frf", "%s", err);
    script_opts_default(&job.opts);
    /* the default truck runs no script */
    job.opts.trust = a.sa.trust || !a.sa.path;
    if (a.csv && !(job.csv = afile_open(&af, a.csv, err, sizeof err))) {
        fprintf(stderr, "cablab frf: %s\n", err);
        return EXIT_INPUT;
    }
    rc = guarded_run("frf", a.plot, &job.plot, &job.opts, frf_body, &job, &keep, sizeof keep, &keep.keep_plot);
    if (job.csv && !keep.keep_csv) afile_abort(&af);
    else if (job.csv && afile_commit(&af, err, sizeof err)) {
        fprintf(stderr, "cablab frf: %s\n", err);
        if (!rc) rc = EXIT_INPUT;
    }
    return rc;
}
