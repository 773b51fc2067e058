/*
 * cmd_road.c -- `cablab road`: the road profile under the four wheels as
 * CSV, and optionally its spatial PSD against the ISO 8608 line, printed
 * (a table or --json) or drawn against the class lines (one estimate
 * serves all).
 *
 * Options are turned into scenario assignments ("road.speed=10"), so the
 * same field tables validate them as a scenario file would.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "afile.h"
#include "cli.h"
#include "json.h"
#include "plot.h"
#include "progress.h"
#include "psd.h"
#include "road.h"

static const char usage[] =
    "usage: cablab road (--class A..H | --gq G | --ruler-mm D) --speed U --duration T\n"
    "                   [--seed S] [--dt DT] [--coherence pade|independent|wavelength]\n"
    "                   [--csv FILE] [--psd] [--json] [--plot FILE]\n"
    "\n"
    "Generates the ISO 8608 road under the four wheels (1 FL, 2 FR, 3 RR, 4 RL) and\n"
    "writes it as CSV with the header t,q1,q2,q3,q4 (seconds, metres).\n"
    "\n"
    "  --class C        ISO 8608 class A..H (G_q(n0) 16e-6 ... 262144e-6 m^3)\n"
    "  --gq G           G_q(n0) in m^3 instead of a class, e.g. 20e-6\n"
    "  --ruler-mm D     G_q(n0) from a 3 m straightedge reading D in mm\n"
    "  --speed U        vehicle speed [m/s]\n"
    "  --duration T     length of the record [s]\n"
    "  --seed S         random stream (default 1): the same seed gives the same road\n"
    "  --dt DT          sample step [s] (default 0.001)\n"
    "  --coherence K    right track from the left (default independent)\n"
    "  --csv FILE       output file, written atomically\n"
    "  --psd            also print the spatial PSD of track 1 (Welch) against G_q(n)\n"
    "  --json           that PSD as JSON: {\"road\": {\"gq_n0\", \"n0\", \"speed\", \"duration\",\n"
    "                   \"seed\"}, \"bands\": [{\"n\", \"estimate\", \"iso\", \"ratio\"}],\n"
    "                   \"fit\": {\"slope\", \"gq_n0\"} or null}\n"
    "  --plot FILE      draw that PSD against the ISO 8608 class lines, log-log, the\n"
    "                   road's class band shaded (.png, .svg or .pdf, 16:9; gnuplot)\n"
    "  (one of --csv, --psd, --json and --plot is needed)\n"
    "  -h, --help       this text\n";

#define PSD_SEGMENT_M 200.0   /* Welch segment length: resolves 0.005 cycles/m */
/* A progress line for a record of more than a million samples (some
 * seconds of CSV), counted every 65536 of them: the clock is read far
 * less often than a sample is written. */
#define PROGRESS_MIN_SAMPLES 1000000
#define PROGRESS_SAMPLES 65536

/* The largest CSV road writes.  A slip in --duration or --dt (a day at
 * 10 us is over half a terabyte) would otherwise fill the disk, for hours,
 * before anyone noticed; 2 GB is seven hours of road at the default 1 ms,
 * far more than a PSD or a lab needs. */
#define ROAD_MAX_CSV_BYTES 2e9
/* A height as %.9g with its comma, e.g. ",-0.00442837234": the row size
 * of a real class A record to within a few per cent. */
#define ROAD_HEIGHT_BYTES 15
/* t as %.6f: the integer digits, the point and six decimals */
#define ROAD_TIME_DECIMALS 7

/* Bytes of the CSV: the header and one row per sample. */
static double csv_bytes(double duration, double dt)
{
    double rows = floor(duration / dt + 0.5) + 1;
    double t_bytes = floor(log10(fmax(duration, 1))) + 1 + ROAD_TIME_DECIMALS;
    return (double)sizeof "t,q1,q2,q3,q4\n" + rows * (t_bytes + 4 * ROAD_HEIGHT_BYTES + 1);
}

/* x rounded to two significant digits, up or down, for a suggestion that
 * still holds after rounding. */
static double two_digits(double x, double (*round_fn)(double))
{
    double p = pow(10, floor(log10(x)) - 1);
    return round_fn(x / p) * p;
}

/* Refuses a record whose CSV would be larger than ROAD_MAX_CSV_BYTES, with
 * its size and the duration or dt that would fit. */
static int check_size(double duration, double dt)
{
    double bytes = csv_bytes(duration, dt);
    if (bytes <= ROAD_MAX_CSV_BYTES) return 0;
    double scale = ROAD_MAX_CSV_BYTES / bytes;
    return cli_fail("road", "--duration %g s at --dt %g s is %.0f rows, about %.3g GB of CSV, more than the "
                    "%.0f GB limit: shorten --duration to %g s or raise --dt to %g s",
                    duration, dt, floor(duration / dt + 0.5) + 1, bytes / 1e9, ROAD_MAX_CSV_BYTES / 1e9,
                    two_digits(duration * scale, floor), two_digits(dt / scale, ceil));
}

/* The Welch estimate of a profile's spatial PSD: n [cycles/m] and G_q(n)
 * [m^3], bins 1..nb-1 (bin 0 is the mean). */
typedef struct Spatial {
    size_t nb;
    double *n, *g;
} Spatial;

static int spatial_psd(Spatial *s, const double *q, size_t n, double dt, double u)
{
    size_t nseg = 1;
    while ((double)nseg * 2 * u * dt <= PSD_SEGMENT_M && nseg * 2 <= n) nseg *= 2;
    s->nb = nseg / 2 + 1;
    s->n = malloc(s->nb * sizeof *s->n);
    s->g = malloc(s->nb * sizeof *s->g);
    if (!s->n || !s->g || psd_welch(q, n, 1 / dt, nseg, s->n, s->g)) return -1;
    /* from time (Hz, m^2/Hz) to distance: n = f/u, G(n) = u G(f) */
    for (size_t i = 0; i < s->nb; i++) s->n[i] /= u, s->g[i] *= u;
    return 0;
}

/* The longest wave of the fit is 20 m (0.05 cycles/m); a record of fewer
 * than ten of them gives Welch too few segments for its level and slope
 * to mean much. */
#define FIT_MIN_DISTANCE_M 200.0

/* The estimate in octave bands next to the ISO line, and the level at n0
 * and slope fitted over 0.05-1 cycles/m: what --psd prints and --json
 * writes. */
#define ROAD_PSD_BANDS 16     /* octaves from 0.0125 cycles/m: past any n_max */
typedef struct PsdTable {
    int nbands;
    double n[ROAD_PSD_BANDS], est[ROAD_PSD_BANDS], iso[ROAD_PSD_BANDS];   /* band centre, mean G_q, line */
    int fitted;               /* 0: fewer than three bins in the fit's range */
    double slope, gq_fit;
} PsdTable;

static void psd_table(const Spatial *s, double gq, double n0, double n_max, PsdTable *t)
{
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    int m = 0;
    t->nbands = 0;
    for (double lo = 0.0125; lo < n_max && t->nbands < ROAD_PSD_BANDS; lo *= 2) {
        double sum = 0;
        int k = 0;
        for (size_t i = 1; i < s->nb; i++)
            if (s->n[i] >= lo && s->n[i] < 2 * lo) sum += s->g[i], k++;
        if (!k) continue;
        double nc = lo * sqrt(2);
        t->n[t->nbands] = nc, t->est[t->nbands] = sum / k, t->iso[t->nbands] = gq * pow(nc / n0, -2);
        t->nbands++;
    }
    for (size_t i = 1; i < s->nb; i++) {
        if (s->n[i] < 0.05 || s->n[i] > 1 || s->g[i] <= 0) continue;
        double x = log10(s->n[i] / n0), y = log10(s->g[i]);
        sx += x, sy += y, sxx += x * x, sxy += x * y, m++;
    }
    t->fitted = m > 2;
    t->slope = t->fitted ? (m * sxy - sx * sy) / (m * sxx - sx * sx) : NAN;
    t->gq_fit = t->fitted ? pow(10, (sy - t->slope * sx) / m) : NAN;
}

static void print_psd(const PsdTable *t, double gq)
{
    printf("   n [cycles/m]   G_q estimate [m^3]   ISO line [m^3]   ratio\n");
    for (int b = 0; b < t->nbands; b++)
        printf("   %12.4f   %18.4g   %14.4g   %5.2f\n", t->n[b], t->est[b], t->iso[b], t->est[b] / t->iso[b]);
    if (t->fitted)
        printf("fit over 0.05-1 cycles/m: slope %.3f (ISO -2), G_q(n0) %.4g m^3 (set %.4g m^3)\n", t->slope,
               t->gq_fit, gq);
}

/* The same as one JSON document, with the road it was estimated on. */
static void write_json(const PsdTable *t, const RoadCfg *rc, double duration)
{
    Json j;
    json_init(&j, stdout);
    json_object(&j);
    json_key(&j, "road");
    json_object(&j);
    json_knum(&j, "gq_n0", road_cfg_gq(rc));
    json_knum(&j, "n0", rc->n0);
    json_knum(&j, "speed", rc->speed);
    json_knum(&j, "duration", duration);
    json_kint(&j, "seed", (long)rc->seed);
    json_end(&j);
    json_key(&j, "bands");
    json_array(&j);
    for (int b = 0; b < t->nbands; b++) {
        json_object(&j);
        json_knum(&j, "n", t->n[b]);
        json_knum(&j, "estimate", t->est[b]);
        json_knum(&j, "iso", t->iso[b]);
        json_knum(&j, "ratio", t->est[b] / t->iso[b]);
        json_end(&j);
    }
    json_end(&j);
    json_key(&j, "fit");
    if (t->fitted) {
        json_object(&j);
        json_knum(&j, "slope", t->slope);
        json_knum(&j, "gq_n0", t->gq_fit);
        json_end(&j);
    } else {
        json_null(&j);
    }
    json_end(&j);
    fputc('\n', stdout);
}

/* ISO 8608 classes A..H; each spans a factor 2 either side of its
 * geometric mean G_q(n0). */
#define ROAD_NCLASSES 8
#define ROAD_CLASS_HALF_WIDTH 2.0

/* The estimate against the eight class lines G_q(n0) (n/n0)^-2, the band of
 * the class holding gq shaded and the road's own line dashed. */
static int plot_psd(const Spatial *s, const char *path, double gq, double n0, double n_min, double n_max,
                    double speed)
{
    char err[512], style[3][64];
    Plot *p = plot_open(path, PLOT_WIDTH, PLOT_HEIGHT, err, sizeof err);
    if (!p) goto fail;
    int cls = (int)lround(log(gq / road_class_gq(0)) / log(4));
    cls = cls < 0 ? 0 : cls >= ROAD_NCLASSES ? ROAD_NCLASSES - 1 : cls;
    plot_block_begin(p, "est");
    for (size_t i = 1; i < s->nb; i++) plot_block_row(p, (double[]){ s->n[i], s->g[i] }, 2);
    plot_block_end(p);
    plot_cmd(p, "set multiplot title 'Road profile PSD, track 1 (Welch, at %g m/s), against the ISO 8608 classes'", speed);
    plot_frame(p, 0.1, 0.97, 0.13, 0.84);
    plot_cmd(p, "set logscale xy; set format y '1e%%T'; set format x '%%g'; set xrange [%g:%g]", n_min, n_max * 2);
    plot_cmd(p, "set yrange [%g:%g]", road_class_gq(0) * pow(n_max * 2 / n0, -2) / ROAD_CLASS_HALF_WIDTH,
             road_class_gq(ROAD_NCLASSES - 1) * pow(n_min / n0, -2));
    plot_cmd(p, "set xlabel 'spatial frequency n [cycles/m]'; set ylabel 'G_q(n) [m³]'; unset key");
    plot_cmd(p, "iso(g, n) = g * (n / %g)**-2", n0);
    for (int c = 0; c < ROAD_NCLASSES; c++)
        plot_cmd(p, "set label %d '%c' at %g, %g center tc rgb '#505050'", c + 1, 'A' + c, n_min * 1.3,
                 road_class_gq(c) * pow(n_min * 1.3 / n0, -2) * 1.4);
    plot_text(p, "plot '+' using 1:(iso(%g, $1)):(iso(%g, $1)) with filledcurves fs transparent solid 0.25 "
                 "noborder lc rgb '%s',",
              road_class_gq(cls) / ROAD_CLASS_HALF_WIDTH, road_class_gq(cls) * ROAD_CLASS_HALF_WIDTH, plot_colour(1));
    plot_text(p, " for [c=0:%d] iso(%g * 4**c, x) with lines lc rgb '#a0a0a0',", ROAD_NCLASSES - 1, road_class_gq(0));
    plot_text(p, " iso(%g, x) with lines dt 2 lw 2 lc rgb '%s',", gq, plot_colour(1));
    plot_cmd(p, " $est using 1:2 with lines lw 1.5 lc rgb '%s'", plot_colour(0));
    /* the band's sample: its colour at the band's transparency (ARGB) */
    snprintf(style[0], sizeof style[0], "lw 12 lc rgb '#bf%s'", plot_colour(1) + 1);
    snprintf(style[1], sizeof style[1], "dt 2 lw 2 lc rgb '%s'", plot_colour(1));
    snprintf(style[2], sizeof style[2], "lw 1.5 lc rgb '%s'", plot_colour(0));
    char band[32], set[64];
    snprintf(band, sizeof band, "class %c band", 'A' + cls);
    snprintf(set, sizeof set, "G_q(n_0) = %.3g m³ (set)", gq);
    plot_legend(p, 3, (const char *const[]){ band, set, "estimate" }, (const char *const[]){ style[0], style[1], style[2] });
    plot_cmd(p, "unset multiplot");
    if (plot_close(p, err, sizeof err)) goto fail;
    return EXIT_OK;
fail:
    fprintf(stderr, "cablab road: %s\n", err);
    return EXIT_INPUT;
}

typedef struct RoadArgs {
    Scenario scn;
    const char *csv, *plot;
    int psd, json, have_speed, have_duration, roughness;
} RoadArgs;

/* An option that is a scenario setting, its path in opt->extra. */
static int road_set(const char *cmd, const CliOpt *opt, char *const *vals, void *at)
{
    RoadArgs *r = at;
    char set[300], err[320];
    snprintf(set, sizeof set, "%s=%s", opt->extra, vals[0]);
    if (scenario_set_text(&r->scn, set, err, sizeof err)) {
        /* the field's reason without its path, and the value given unless
         * the reason cites it: quoted ("\"Z\" is not one of"), or as the
         * number read ("-1 is out of range") */
        const char *why = strchr(err, ':') ? strchr(err, ':') + 2 : err;
        char quoted[160], *end;
        snprintf(quoted, sizeof quoted, "\"%s\"", vals[0]);
        strtod(why, &end);
        if (strstr(why, quoted) || end != why) return cli_fail(cmd, "%s: %s", opt->name, why);
        return cli_fail(cmd, "%s: \"%s\": %s", opt->name, vals[0], why);
    }
    r->have_speed |= strcmp(opt->name, "--speed") == 0;
    r->have_duration |= strcmp(opt->name, "--duration") == 0;
    return 0;
}

/* --class, --gq or --ruler-mm: the roughness is one of the three, not a
 * class overridden by a G_q. */
static int roughness(const char *cmd, const CliOpt *opt, char *const *vals, void *at)
{
    RoadArgs *r = at;
    double d;
    if (r->roughness++)
        return cli_fail(cmd, "give one of --class, --gq or --ruler-mm: each sets the roughness G_q(n0)");
    if (opt->extra) return road_set(cmd, opt, vals, at);
    if (cli_number(cmd, opt->name, vals[0], opt->lo, opt->hi, &d)) return EXIT_INPUT;
    r->scn.road.gq = road_gq_from_straightedge(d);
    return 0;
}

static const CliOpt options[] = {
    { "--class", CLI_CALL, .call = roughness, .extra = "road.class" },
    { "--gq", CLI_CALL, .call = roughness, .extra = "road.gq_n0" },
    { "--ruler-mm", CLI_CALL, .lo = 0.07, .hi = 100, .call = roughness },
    { "--speed", CLI_CALL, .call = road_set, .extra = "road.speed" },
    { "--duration", CLI_CALL, .call = road_set, .extra = "duration" },
    { "--seed", CLI_CALL, .call = road_set, .extra = "road.seed" },
    { "--dt", CLI_CALL, .call = road_set, .extra = "dt" },
    { "--coherence", CLI_CALL, .call = road_set, .extra = "road.coherence" },
    { "--csv", CLI_STR, .off = offsetof(RoadArgs, csv) },
    { "--plot", CLI_STR, .off = offsetof(RoadArgs, plot) },
    { "--psd", CLI_FLAG, .off = offsetof(RoadArgs, psd) },
    { "--json", CLI_FLAG, .off = offsetof(RoadArgs, json) },
    { .kind = CLI_END },
};

int cmd_road(int argc, char **argv)
{
    RoadArgs a = { .csv = NULL };
    char err[320];

    scenario_default(&a.scn);
    a.scn.settle = 0;
    int status = cli_parse("road", usage, options, argc, argv, &a);
    if (status) return status == CLI_HELPED ? EXIT_OK : status;
    if (!a.have_speed || !a.have_duration)
        return cli_fail("road", "add %s%s%s", a.have_speed ? "" : "--speed U (the vehicle's speed, m/s)",
                        a.have_speed || a.have_duration ? "" : " and ",
                        a.have_duration ? "" : "--duration T (the record's length, s)");
    if (!(a.csv || a.psd || a.json || a.plot))
        return cli_fail("road", "nothing to write: add --csv FILE, --psd or --plot FILE");
    if (a.plot && plot_check_path(a.plot, err, sizeof err)) return cli_fail("road", "%s", err);
    a.psd |= a.json;         /* --json is the estimate's document */
    int psd_asked = a.psd;   /* --plot alone draws the estimate without printing it */
    a.psd |= a.plot != NULL;
    if (a.csv && check_size(a.scn.duration, a.scn.dt)) return EXIT_INPUT;

    RoadCfg rc = a.scn.road;
    Road *road = road_new(&rc, &a.scn.vehicle, a.scn.dt, err, sizeof err);
    if (!road) return cli_fail("road", "%s", err);

    size_t n = (size_t)llround(a.scn.duration / a.scn.dt) + 1;
    double *q1 = a.psd ? malloc(n * sizeof *q1) : NULL;
    AFile af;
    FILE *f = NULL;
    Spatial sp = { 0 };
    int rc_exit = EXIT_OK;
    Progress progress;
    if (a.psd && !q1) {
        fprintf(stderr, "cablab road: out of memory\n");
        rc_exit = EXIT_INPUT;
        goto done;
    }
    if (a.csv && !(f = afile_open(&af, a.csv, err, sizeof err))) {
        fprintf(stderr, "cablab road: %s\n", err);
        rc_exit = EXIT_INPUT;
        goto done;
    }
    afile_install_signal_cleanup();
    if (f) fputs("t,q1,q2,q3,q4\n", f);
    progress_begin(&progress, "road", "sample");
    for (size_t i = 0; i < n; i++) {
        double q[4];
        road_heights(road, q);
        if (f) fprintf(f, "%.6f,%.9g,%.9g,%.9g,%.9g\n", (double)i * a.scn.dt, q[0], q[1], q[2], q[3]);
        if (q1) q1[i] = q[0];
        road_advance(road);
        if (i % PROGRESS_SAMPLES == 0 && n > PROGRESS_MIN_SAMPLES) progress_update(&progress, (long)i, (long)n, NULL);
    }
    if (n > PROGRESS_MIN_SAMPLES) progress_update(&progress, (long)n, (long)n, NULL);
    progress_end(&progress);
    if (f && afile_commit(&af, err, sizeof err)) {
        fprintf(stderr, "cablab road: %s\n", err);
        rc_exit = EXIT_INPUT;
        goto done;
    }
    if (!a.psd) goto done;
    if (spatial_psd(&sp, q1, n, a.scn.dt, rc.speed)) {
        fprintf(stderr, "cablab road: the record is too short for a PSD estimate\n");
        rc_exit = EXIT_INPUT;
        goto done;
    }
    if (psd_asked) {
        PsdTable t;
        psd_table(&sp, road_cfg_gq(&rc), rc.n0, rc.n_max, &t);
        if (a.json) write_json(&t, &rc, a.scn.duration);
        else print_psd(&t, road_cfg_gq(&rc));
    }
    if (a.psd && rc.speed * a.scn.duration < FIT_MIN_DISTANCE_M)
        fprintf(stderr, "cablab road: warning: %.0f m of road is too short for the PSD's level and slope to mean "
                "much (their longest wave is 20 m); drive at least %.0f m (--duration or --speed)\n",
                rc.speed * a.scn.duration, FIT_MIN_DISTANCE_M);
    if (a.plot) rc_exit = plot_psd(&sp, a.plot, road_cfg_gq(&rc), rc.n0, rc.n_min, rc.n_max, rc.speed);
done:
    free(sp.n);
    free(sp.g);
    free(q1);
    road_free(road);
    return rc_exit;
}
