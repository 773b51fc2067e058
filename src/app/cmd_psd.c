/*
 * cmd_psd.c -- `cablab psd`: the Welch PSD of every controller's cab
 * accelerations on the scenario's road, with the RMS per octave band.
 *
 * The time series are the run's own (PlotTrace records them from the
 * settle time on, as the metrics count them), so the spectrum integrates
 * to the RMS that `cablab run` reports.  The band table and the figure
 * show where in frequency a controller gains on passive and where it
 * loses.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "json.h"
#include "plot.h"
#include "psd.h"
#include "guarded.h"
#include "run.h"

/* Longest Welch segment [s] (a power of two of steps: 8.192 s at 1 ms): a
 * 0.12 Hz resolution resolves the 0.7 Hz roll mode, and a 30 s run still
 * averages about six half-overlapping segments. */
#define PSD_SEGMENT_S 10.0
#define PSD_FMAX 30.0        /* Hz: the cab's band, well under the wheel hop */
#define PSD_MIN_SAMPLES 64   /* fewer after settling make no spectrum */

static const char usage[] =
    "usage: cablab psd SCENARIO [--json] [--plot FILE] [--fmax F] [--set KEY=VALUE]... [--trust]\n"
    "\n"
    "Runs the scenario and estimates the power spectral density (Welch, Hann,\n"
    "half-overlapping segments of about 8 s) of every controller's cab heave,\n"
    "pitch and roll acceleration after the settle time.  Prints the RMS in\n"
    "octave bands, so that one sees where a controller gains on passive and\n"
    "where it loses.\n"
    "\n"
    "  --json          {\"freq_hz\": [...], \"units\": {...}, \"results\": [{\"controller\",\n"
    "                  \"heave\": [...], \"pitch\": [...], \"roll\": [...], \"octaves\":\n"
    "                  {\"heave\": [{\"lo_hz\", \"hi_hz\", \"rms\"}, ...], ...}}]}: the spectra\n"
    "                  and the band table\n"
    "  --plot FILE     the three spectra side by side, one colour per controller\n"
    "                  (.png, .svg or .pdf, 16:9; gnuplot)\n"
    "  --fmax F        highest frequency reported [Hz] (default 30)\n"
    "  --set K=V       override a scenario field, e.g. road.speed=15\n"
    "  --trust         full Lua libraries for the scenario (docs/security.md)\n"
    "  -h, --help      this text\n";

static const char *const axis_key[3] = { "heave", "pitch", "roll" };
static const char *const axis_unit[3] = { "(m/s^2)^2/Hz", "(rad/s^2)^2/Hz", "(rad/s^2)^2/Hz" };

typedef struct Spectra {
    int nlanes;
    size_t nbins;     /* reported: up to fmax */
    double *f, *p[SIM_MAX_LANES][3];
} Spectra;

static void spectra_free(Spectra *s)
{
    free(s->f);
    for (int i = 0; i < SIM_MAX_LANES; i++)
        for (int a = 0; a < 3; a++) free(s->p[i][a]);
}

static int spectra_compute(Spectra *s, const PlotTrace *tr, double dt, double fmax)
{
    size_t nseg = 4;
    while (nseg * 2 <= tr->n && (double)(nseg * 2) * dt <= PSD_SEGMENT_S) nseg *= 2;
    size_t nb = nseg / 2 + 1;
    s->nlanes = tr->nlanes;
    if (!(s->f = malloc(nb * sizeof *s->f))) return -1;
    for (int i = 0; i < tr->nlanes; i++)
        for (int a = 0; a < 3; a++)
            if (!(s->p[i][a] = malloc(nb * sizeof(double))) ||
                psd_welch(tr->acc[i][a], tr->n, 1 / dt, nseg, s->f, s->p[i][a]))
                return -1;
    s->nbins = nb;
    while (s->nbins > 2 && s->f[s->nbins - 1] > fmax) s->nbins--;
    return 0;
}

/* RMS of lane i, axis a over [lo, hi) Hz: the square root of the PSD's
 * integral there. */
static double band_rms(const Spectra *s, int i, int a, double lo, double hi)
{
    double df = s->f[1] - s->f[0], sum = 0;
    for (size_t k = 0; k < s->nbins; k++)
        if (s->f[k] >= lo && s->f[k] < hi) sum += s->p[i][a][k] * df;
    return sqrt(sum);
}

/* The octave bands both writers report: from PSD_BAND_LO up, [lo, 2 lo),
 * the last cut at the highest frequency reported.  Their number. */
#define PSD_BAND_LO 0.25     /* Hz: under the roll mode's 0.7, above the Welch resolution */
#define PSD_MAX_BANDS 24     /* 0.25 Hz doubled 24 times is past any --fmax (1e5) */
static int octaves(const Spectra *s, double lo[PSD_MAX_BANDS], double hi[PSD_MAX_BANDS])
{
    double top = s->f[s->nbins - 1];
    int n = 0;
    for (double l = PSD_BAND_LO; l < top && n < PSD_MAX_BANDS; l *= 2, n++) lo[n] = l, hi[n] = fmin(2 * l, top);
    return n;
}

static void write_table(const Spectra *s, Sim *sim)
{
    static const char *const unit[3] = { "m/s^2", "rad/s^2", "rad/s^2" };
    double lo[PSD_MAX_BANDS], hi[PSD_MAX_BANDS];
    int nb = octaves(s, lo, hi);
    for (int a = 0; a < 3; a++) {
        printf("%s acceleration RMS [%s] by octave band\n  band [Hz]   ", axis_key[a], unit[a]);
        for (int i = 0; i < s->nlanes; i++) printf(" %12.12s", sim_lane(sim, i)->ctrl->name);
        printf("\n");
        for (int b = 0; b < nb; b++) {
            printf("  %5.2f-%-5.2f", lo[b], hi[b]);
            for (int i = 0; i < s->nlanes; i++) printf(" %12.4g", band_rms(s, i, a, lo[b], hi[b]));
            printf("\n");
        }
        printf("\n");
    }
}

static void write_json(const Spectra *s, Sim *sim)
{
    double lo[PSD_MAX_BANDS], hi[PSD_MAX_BANDS];
    int nb = octaves(s, lo, hi);
    Json j;
    json_init(&j, stdout);
    json_object(&j);
    json_kstr(&j, "scenario", sim_scenario(sim)->name);
    json_key(&j, "units");
    json_object(&j);
    for (int a = 0; a < 3; a++) json_kstr(&j, axis_key[a], axis_unit[a]);
    json_end(&j);
    json_key(&j, "freq_hz");
    json_array(&j);
    for (size_t k = 0; k < s->nbins; k++) json_num(&j, s->f[k]);
    json_end(&j);
    json_key(&j, "results");
    json_array(&j);
    for (int i = 0; i < s->nlanes; i++) {
        json_object(&j);
        json_kstr(&j, "controller", sim_lane(sim, i)->ctrl->name);
        for (int a = 0; a < 3; a++) {
            json_key(&j, axis_key[a]);
            json_array(&j);
            for (size_t k = 0; k < s->nbins; k++) json_num(&j, s->p[i][a][k]);
            json_end(&j);
        }
        /* the text's band table: each band's edges and the lane's RMS there */
        json_key(&j, "octaves");
        json_object(&j);
        for (int a = 0; a < 3; a++) {
            json_key(&j, axis_key[a]);
            json_array(&j);
            for (int b = 0; b < nb; b++) {
                json_object(&j);
                json_knum(&j, "lo_hz", lo[b]);
                json_knum(&j, "hi_hz", hi[b]);
                json_knum(&j, "rms", band_rms(s, i, a, lo[b], hi[b]));
                json_end(&j);
            }
            json_end(&j);
        }
        json_end(&j);
        json_end(&j);
    }
    json_end(&j);
    json_end(&j);
    fputc('\n', stdout);
}

/* One panel per cab axis side by side, log-log, one colour per controller
 * and the legend above them; an axis no controller moves (roll on a bump
 * across both tracks) is said to be still rather than drawn as round-off. */
static void write_plot(Plot *p, const Spectra *s, Sim *sim, char *const *sets, int nsets)
{
    enum { NAX = 3 };
    const double left = 0.06, right = 0.985, gap = 0.06, top = 0.78, bottom = 0.14;
    char q[1100], text[1024], unit[32];
    plot_block_begin(p, "psd");
    for (size_t k = 1; k < s->nbins; k++) {   /* bin 0 (DC) has no place on a log axis */
        double row[1 + 3 * SIM_MAX_LANES];
        row[0] = s->f[k];
        for (int i = 0; i < s->nlanes; i++)
            for (int a = 0; a < NAX; a++) row[1 + 3 * i + a] = s->p[i][a][k];
        plot_block_row(p, row, 1 + 3 * s->nlanes);
    }
    plot_block_end(p);
    /* the RMS each panel stands for, for the still test */
    double rms[NAX], largest = 0;
    for (int a = 0; a < NAX; a++) {
        rms[a] = 0;
        for (int i = 0; i < s->nlanes; i++) rms[a] = fmax(rms[a], band_rms(s, i, a, 0, INFINITY));
        largest = fmax(largest, rms[a]);
    }
    const Scenario *scn = sim_scenario(sim);
    plot_title(text, sizeof text, scn->name, sets, nsets);
    plot_cmd(p, "set multiplot title %s", plot_quote(text, q, sizeof q));
    plot_cmd(p, "set logscale xy; set format y '1e%%T'; set format x '%%g'; set xlabel 'frequency [Hz]'");
    plot_cmd(p, "set autoscale xfix; set mxtics 10");
    plot_cmd(p, "unset key");
    const char *names[SIM_MAX_LANES], *styles[SIM_MAX_LANES];
    char style[SIM_MAX_LANES][64];
    for (int i = 0; i < s->nlanes; i++) {
        names[i] = sim_lane(sim, i)->ctrl->name;
        /* the first drawn widest: a spectrum equal to a later one shows as its border */
        snprintf(style[i], sizeof style[i], "lw %g lc rgb '%s'", 2 + 0.6 * (s->nlanes - 1 - i), plot_colour(i));
        styles[i] = style[i];
    }
    double w = (right - left + gap) / NAX;
    for (int a = 0; a < NAX; a++) {
        plot_frame(p, left + a * w, left + (a + 1) * w - gap, bottom, top);
        snprintf(text, sizeof text, "%s PSD [(%s)²/Hz]", a == 0 ? "heave" : a == 1 ? "pitch" : "roll",
                 plot_unit(plot_axis_unit(a), unit, sizeof unit));
        plot_cmd(p, "set title %s", plot_quote(text, q, sizeof q));
        int still = plot_still(0, rms[a], largest);
        if (still) {
            plot_cmd(p, "set yrange [1e-12:1e-6]; unset ytics; set label 1 'no motion' at graph 0.5, graph 0.5 center");
        } else {
            plot_cmd(p, "set autoscale y; set ytics; unset label 1");
        }
        plot_text(p, "plot ");
        for (int i = 0; i < s->nlanes; i++)
            plot_text(p, "%s$psd using 1:%s%d%s with lines %s notitle", i ? ", " : "", still ? "(NaN*$" : "", 2 + 3 * i + a,
                      still ? ")" : "", style[i]);
        plot_cmd(p, "%s", "");
    }
    plot_legend(p, s->nlanes, names, styles);
    plot_cmd(p, "unset multiplot");
}

typedef struct PsdArgs {
    CliScenario sa;
    const char *plot;
    int json;
    double fmax;
} PsdArgs;

static const CliOpt options[] = {
    { .kind = CLI_GROUP, .off = offsetof(PsdArgs, sa), .group = cli_scenario_options },
    { "--json", CLI_FLAG, .off = offsetof(PsdArgs, json) },
    { "--fmax", CLI_NUM, .off = offsetof(PsdArgs, fmax), .lo = 0.1, .hi = 1e5 },
    { "--plot", CLI_STR, .off = offsetof(PsdArgs, plot) },
    { .kind = CLI_END },
};

/* The command's work, contained (guarded_run): the figure goes to the Plot
 * the parent opened, and keep (the reply) says it was drawn. */
typedef struct PsdJob {
    const PsdArgs *a;
    ScriptOpts opts;
    Plot *plot;          /* --plot, NULL without */
} PsdJob;

static int psd_body(void *ud, void *reply)
{
    const PsdJob *job = ud;
    const PsdArgs *a = job->a;
    const CliScenario *sa = &a->sa;
    int *keep = reply;
    char err[512];
    Run *run = NULL;
    PlotTrace tr;
    Spectra s = { 0 };
    int rc = run_open(&run, sa->path, &job->opts, sa->sets, sa->nsets, err, sizeof err);
    Sim *sim = rc ? NULL : run_sim(run);
    if (!rc && !sim) {
        snprintf(err, sizeof err, "%s is a program, not a scenario table", sa->path);
        rc = EXIT_INPUT;
    }
    if (rc) {
        fprintf(stderr, "cablab psd: %s\n", err);
        run_free(run);
        return rc;
    }
    const Scenario *scn = sim_scenario(sim);
    plot_trace_init(&tr, 1, scn->settle, 0);
    rc = run_to_end(run, plot_trace_row, &tr);
    if (rc == EXIT_SIM || rc == EXIT_SCRIPT) fprintf(stderr, "cablab psd: %s\n", sim_error(sim));
    else if (rc) fprintf(stderr, "cablab psd: out of memory recording the run\n");
    else if (tr.n < PSD_MIN_SAMPLES) {
        fprintf(stderr, "cablab psd: %zu samples after the settle time: too few for a spectrum "
                        "(a longer duration, or a shorter settle)\n", tr.n);
        rc = EXIT_INPUT;
    } else if (spectra_compute(&s, &tr, scn->dt, a->fmax)) {
        fprintf(stderr, "cablab psd: out of memory\n");
        rc = EXIT_SIM;
    } else {
        if (job->plot) write_plot(job->plot, &s, sim, sa->sets, sa->nsets), *keep = 1;
        if (a->json) write_json(&s, sim);
        else write_table(&s, sim);
    }
    spectra_free(&s);
    plot_trace_free(&tr);
    run_free(run);
    return rc;
}

int cmd_psd(int argc, char **argv)
{
    PsdArgs a = { .fmax = PSD_FMAX };
    PsdJob job = { .a = &a };
    char err[512];
    int rc = cli_parse("psd", usage, options, argc, argv, &a), keep = 0;

    if (rc) return rc == CLI_HELPED ? EXIT_OK : rc;
    if (!a.sa.path) return cli_fail("psd", "which scenario? e.g. cablab psd scenarios/paper_class_a.lua");
    if (a.plot && plot_check_path(a.plot, err, sizeof err)) return cli_fail("psd", "%s", err);
    script_opts_default(&job.opts);
    job.opts.trust = a.sa.trust;
    if (a.json) job.opts.print = script_print_stderr;     /* stdout is the document */
    return guarded_run("psd", a.plot, &job.plot, &job.opts, psd_body, &job, &keep, sizeof keep, &keep);
}
