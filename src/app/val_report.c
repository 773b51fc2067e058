/*
 * val_report.c -- `cablab validate --report`: the model-selection table of
 * src/study/modelsel.c as a table, JSON and a figure.
 *
 * The defaults are the paper's road test: its two training points (20 and
 * 60 km/h on a 3 mm straightedge road).  The third speed of that test is
 * held out and appears nowhere here.  The figure draws each calibrated
 * candidate's simulated RMS against speed, the chosen one with the spread
 * of its roads, the paper's literal reading beside them, and the measured
 * points on top.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "json.h"
#include "modelsel.h"
#include "plot.h"
#include "road.h"
#include "val_cli.h"

static const char usage[] =
    "usage: cablab validate --report [--point KMH:RMS]... [--gq G | --ruler-mm D]\n"
    "                       [--seeds N] [--seed S] [--duration T] [--fit-seeds N]\n"
    "                       [--fit-seed S] [--fit-duration T] [--json] [--plot FILE]\n"
    "\n"
    "Compares every reading of what the paper leaves open -- the tire fit in mm or\n"
    "cm, the inertia pairing (as printed, swapped, or the frame pitch from a\n"
    "dynamic index of 0.5 or 1), the coherence of the tracks, the sensor at the\n"
    "cab's centre or on the seat floor -- by static tire deflection and stiffness,\n"
    "wheel-hop and frame modes, the share of the sensor's variance above 15 Hz and\n"
    "the accuracy A_c at the training points.  Each plausible candidate is then\n"
    "calibrated (the two spring scales) and measured again on the check roads.\n"
    "The chosen one has the best lower A_c after calibration among the plausible\n"
    "candidates whose fit is not poor.\n"
    "\n"
    "  --point KMH:RMS  a training point (default the paper's road test:\n"
    "                   20:0.26183 and 60:0.45766 on --ruler-mm 3)\n"
    "  --gq G, --ruler-mm D  the road's roughness (default --ruler-mm 3)\n"
    "  --seeds N        check roads, every figure is their mean (default 16)\n"
    "  --seed S         the first check road (default 101)\n"
    "  --duration T     simulated time per check road [s] (default 60)\n"
    "  --fit-seeds N    the calibrations' roads (default 16), from --fit-seed\n"
    "                   (default 1), of --fit-duration s (default 30); they must\n"
    "                   not overlap the check roads\n"
    "  --json           one JSON document instead of the table (docs/validate.md)\n"
    "  --plot FILE      also the figure (.png, .svg, .pdf): simulated RMS against\n"
    "                   speed for each calibrated candidate, the measured points\n"
    "  -h, --help       this text\n"
    "\n"
    "It runs every candidate on every road: a few minutes on two cores.\n"
    "exit status: 0 ok, 1 a simulation diverged, 2 bad input.\n";

static const CalibPoint road_test[] = { { 20, 0.26183 }, { 60, 0.45766 } };
#define ROAD_TEST_RULER_MM 3.0
#define DEFAULT_CHECK_SEEDS 16
#define DEFAULT_CHECK_SEED 101
#define DEFAULT_DURATION_S 60
#define DEFAULT_FIT_SEEDS 16
#define DEFAULT_FIT_DURATION_S 30
/* The figure's speeds [km/h], each on the check roads, half as long. */
static const double curve_kmh[] = { 10, 20, 30, 40, 50, 60, 70, 80 };
#define NCURVE (sizeof curve_kmh / sizeof curve_kmh[0])

typedef struct Args {
    int report, json;
    ValPoints points;
    double gq, ruler_mm;
    int seeds, seed, fit_seeds, fit_seed;
    double duration, fit_duration;
    const char *plot;
} Args;

static const CliOpt options[] = {
    { "--report", CLI_FLAG, .off = offsetof(Args, report) },
    { "--json", CLI_FLAG, .off = offsetof(Args, json) },
    { "--point", CLI_CALL, .call = val_point_opt, .off = offsetof(Args, points) },
    { "--gq", CLI_NUM, .off = offsetof(Args, gq), .lo = 1e-9, .hi = 524288e-6 },
    { "--ruler-mm", CLI_NUM, .off = offsetof(Args, ruler_mm), .lo = RULER_MM_MIN, .hi = RULER_MM_MAX },
    { "--seeds", CLI_INT, .off = offsetof(Args, seeds), .lo = 2, .hi = VAL_MAX_SEEDS },
    { "--seed", CLI_INT, .off = offsetof(Args, seed), .lo = 0, .hi = 2147483647 - VAL_MAX_SEEDS },
    { "--duration", CLI_NUM, .off = offsetof(Args, duration), .lo = SKIP_S + MIN_COUNTED_S, .hi = 86400 },
    { "--fit-seeds", CLI_INT, .off = offsetof(Args, fit_seeds), .lo = 2, .hi = VAL_MAX_SEEDS },
    { "--fit-seed", CLI_INT, .off = offsetof(Args, fit_seed), .lo = 0, .hi = 2147483647 - VAL_MAX_SEEDS },
    { "--fit-duration", CLI_NUM, .off = offsetof(Args, fit_duration), .lo = SKIP_S + MIN_COUNTED_S, .hi = 86400 },
    { "--plot", CLI_STR, .off = offsetof(Args, plot) },
    { .kind = CLI_END },
};

static void print_table(const MselCfg *cfg, const MselRow *rows, int n, int chosen)
{
    printf("model selection: %d candidates, training points", n);
    for (int i = 0; i < cfg->npts; i++) printf(" %g km/h %.5f m/s^2", cfg->pts[i].kmh, cfg->pts[i].rms);
    printf("\ncheck roads: %d of %g s from seed %d; calibrations on %d of %g s from seed %d\n\n", cfg->check_seeds,
           cfg->check_duration, cfg->check_seed, cfg->fit_seeds, cfg->fit_duration, cfg->fit_seed);
    printf("%-4s %-9s %-11s %-10s  %5s %5s  %5s  %9s  %4s %4s  %9s  %-15s", "tire", "inertia", "coherence",
           "sensor", "defl", "mm", "MN/m", "hop Hz", "frame", "Hz", ">15 Hz %", "typical A_c %");
    printf("  %-16s %-15s %s\n", "verdict", "fitted A_c %", "frame x, cab x");
    for (int k = 0; k < n; k++) {
        const MselRow *r = &rows[k];
        char heave[8] = "   -";   /* no mode is the frame's heave alone when it mixes with the cab's */
        if (r->frame_heave_hz > 0) snprintf(heave, sizeof heave, "%4.1f", r->frame_heave_hz);
        printf("%-4s %-9s %-11s %-10s  %5.1f %5.1f  %5.2f  %4.1f-%4.1f  %s %4.1f ", r->tire, r->inertia, r->coherence,
               r->sensor, r->tire_defl_mm[0], r->tire_defl_mm[1], r->tire_k[0] / 1e6, r->hop_hz[0], r->hop_hz[1],
               heave, r->frame_pitch_hz);
        for (int i = 0; i < cfg->npts; i++) printf(" %4.0f", 100 * r->gap[i].hi_share);
        printf("  ");
        for (int i = 0; i < cfg->npts; i++) printf(" %6.1f", val_accuracy_pct(cfg->pts[i].rms, r->gap[i].mean));
        printf("  ");
        if (r->implausible) {
            printf("no: %-12s\n", r->implausible);
            continue;
        }
        printf("%-16s", k == chosen ? "CHOSEN" : r->poor ? "poor fit" : "plausible");
        for (int i = 0; i < cfg->npts; i++) printf(" %6.1f", val_accuracy_pct(cfg->pts[i].rms, r->fitted[i].mean));
        printf("  %5.3f+-%2.0f%% %5.3f+-%2.0f%%\n", r->scale[0].value, 100 * r->scale[0].sd, r->scale[1].value,
               100 * r->scale[1].sd);
    }
    if (chosen < 0) {
        printf("\nno candidate qualifies: every plausible one ends with a poor fit\n");
        return;
    }
    const MselRow *c = &rows[chosen];
    printf("\nchosen: tire fit in %s, inertia %s, %s coherence, sensor at the %s: the best lower check-road A_c "
           "after calibration, %.1f %%, among the plausible candidates whose fit is not poor\n",
           c->tire, c->inertia, c->coherence, c->sensor, c->score);
}

static void json_points(Json *j, const char *key, const MselCfg *cfg, const ValRms *r)
{
    json_key(j, key);
    json_array(j);
    for (int i = 0; i < cfg->npts; i++) {
        double lo, hi, a = msel_accuracy(cfg->pts[i].rms, &r[i], &lo, &hi);
        json_object(j);
        json_knum(j, "speed_kmh", cfg->pts[i].kmh);
        json_knum(j, "simulated_rms", r[i].mean);
        json_knum(j, "simulated_rms_min", r[i].min);
        json_knum(j, "simulated_rms_max", r[i].max);
        json_knum(j, "accuracy_pct", a);
        json_knum(j, "accuracy_lo", lo);
        json_knum(j, "accuracy_hi", hi);
        json_knum(j, "share_above_15hz", r[i].hi_share);
        json_end(j);
    }
    json_end(j);
}

static void print_json(const MselCfg *cfg, const MselRow *rows, int n, int chosen)
{
    Json j;
    json_init(&j, stdout);
    json_object(&j);
    json_kstr(&j, "criterion", "the highest lower check-road accuracy after calibration, among the plausible "
              "candidates whose fit is not poor");
    json_kint(&j, "check_seeds", cfg->check_seeds);
    json_kint(&j, "check_seed", cfg->check_seed);
    json_kint(&j, "fit_seeds", cfg->fit_seeds);
    json_kint(&j, "fit_seed", cfg->fit_seed);
    json_key(&j, "candidates");
    json_array(&j);
    for (int k = 0; k < n; k++) {
        const MselRow *r = &rows[k];
        json_object(&j);
        json_kstr(&j, "tire", r->tire);
        json_kstr(&j, "inertia", r->inertia);
        json_kstr(&j, "coherence", r->coherence);
        json_kstr(&j, "sensor", r->sensor);
        json_knum(&j, "frame_pitch_inertia", r->vehicle.i_frame_pitch);
        json_knum(&j, "tire_deflection_front_mm", r->tire_defl_mm[0]);
        json_knum(&j, "tire_deflection_rear_mm", r->tire_defl_mm[1]);
        json_knum(&j, "tire_stiffness_front", r->tire_k[0]);
        json_knum(&j, "tire_stiffness_rear", r->tire_k[1]);
        json_knum(&j, "wheel_hop_lo_hz", r->hop_hz[0]);
        json_knum(&j, "wheel_hop_hi_hz", r->hop_hz[1]);
        json_knum(&j, "frame_heave_hz", r->frame_heave_hz);
        json_knum(&j, "frame_pitch_hz", r->frame_pitch_hz);
        json_points(&j, "typical", cfg, r->gap);
        if (r->implausible) json_kstr(&j, "implausible", r->implausible);
        else json_key(&j, "implausible"), json_null(&j);
        json_key(&j, "calibrated");
        json_bool(&j, r->calibrated);
        if (r->calibrated) {
            json_key(&j, "scales");
            json_array(&j);
            for (int s = 0; s < 2; s++) {
                json_object(&j);
                json_kstr(&j, "name", r->scale[s].name);
                json_knum(&j, "value", r->scale[s].value);
                json_knum(&j, "sd_ln", r->scale[s].sd);
                json_end(&j);
            }
            json_end(&j);
            json_kint(&j, "poor", r->poor);
            json_points(&j, "fitted", cfg, r->fitted);
            json_knum(&j, "score", r->score);
        }
        json_end(&j);
    }
    json_end(&j);
    if (chosen >= 0) json_kint(&j, "chosen", chosen);
    else json_key(&j, "chosen"), json_null(&j);
    json_end(&j);
    fputc('\n', stdout);
}

/* The passive truck p at every curve speed on the check roads. */
static int curve(const MselCfg *cfg, const Params *p, const ValSetup *setup, ValRms *out, char *err, size_t errlen)
{
    static Scenario s;         /* large; one report at a time */
    double speeds[NCURVE];
    ValSetup v = *setup;
    scenario_default(&s);
    s.vehicle = *p;
    s.road.gq = cfg->gq;
    v.seeds = cfg->check_seeds;
    v.seed = cfg->check_seed;
    v.duration = cfg->check_duration / 2;
    for (size_t i = 0; i < NCURVE; i++) speeds[i] = curve_kmh[i] / KMH_PER_MS;
    return val_simulate_speeds(&s, &v, speeds, (int)NCURVE, out, err, errlen);
}

static int draw(const char *path, const MselCfg *cfg, const MselRow *rows, int n, int chosen, char *err,
                size_t errlen)
{
    int rc = EXIT_OK, shown = 0;
    char name[128], q[256];
    ValRms c[NCURVE];
    Plot *p = plot_open(path, PLOT_WIDTH, PLOT_HEIGHT, err, errlen);
    if (!p) return EXIT_INPUT;
    /* the literal reading: the first candidate, the paper's table as printed */
    for (int k = 0; k < n && rc == EXIT_OK; k++) {
        const MselRow *r = &rows[k];
        if (!r->calibrated && k != 0) continue;
        Params v = r->vehicle;
        if (r->calibrated) msel_fitted_vehicle(r, &v);
        if ((rc = curve(cfg, &v, &r->setup, c, err, errlen))) break;
        snprintf(name, sizeof name, "c%d", k);
        plot_block_begin(p, name);
        for (size_t i = 0; i < NCURVE; i++) {
            double row[4] = { curve_kmh[i], c[i].mean, c[i].min, c[i].max };
            plot_block_row(p, row, 4);
        }
        plot_block_end(p);
        if (cfg->progress) fprintf(cfg->progress, "figure: curve %d of candidate %d\n", ++shown, k + 1);
    }
    if (rc) {
        plot_close(p, NULL, 0);
        return rc;
    }
    plot_block_begin(p, "measured");
    for (int i = 0; i < cfg->npts; i++) plot_block_row(p, (double[]){ cfg->pts[i].kmh, cfg->pts[i].rms }, 2);
    plot_block_end(p);
    /* the legend beside the axes, the title over the whole figure */
    plot_cmd(p, "set label 1 'Passive truck against the road test: band-passed (0.5-15 Hz) cab floor RMS' "
                "at screen 0.5, screen 0.95 center; set tmargin at screen 0.88");
    plot_cmd(p, "set xlabel 'speed [km/h]'; set ylabel 'RMS vertical acceleration [m/s²]'");
    plot_cmd(p, "set key outside right top vertical samplen 2 width -12; set grid; set xrange [0:90]; set yrange [0:*]");
    plot_text(p, "plot ");
    if (chosen >= 0)
        plot_text(p, "$c%d using 1:3:4 with filledcurves lc rgb '#c8d8f0' title 'chosen, spread of %d roads', ",
                  chosen, cfg->check_seeds);
    for (int k = 0; k < n; k++) {
        const MselRow *r = &rows[k];
        if (!r->calibrated && k != 0) continue;
        snprintf(name, sizeof name, "%s %s, %s, %s%s", r->tire, r->inertia, r->coherence, r->sensor,
                 k == 0 ? " (as printed)" : r->calibrated ? ", fitted" : "");
        plot_text(p, "$c%d using 1:2 with lines lw %d dt %d lc rgb '%s' title %s, ", k, k == chosen ? 3 : 1,
                  k == 0 ? 2 : 1, k == chosen ? "#1f4e9c" : plot_colour(k % 6 + 1), plot_quote(name, q, sizeof q));
    }
    plot_cmd(p, "$measured using 1:2 with points pt 7 ps 1.6 lc rgb 'black' title 'measured (training points)'");
    return plot_close(p, err, errlen) ? EXIT_INPUT : EXIT_OK;
}

int val_report(int argc, char **argv)
{
    Args a = { .seeds = DEFAULT_CHECK_SEEDS, .seed = DEFAULT_CHECK_SEED, .duration = DEFAULT_DURATION_S,
               .fit_seeds = DEFAULT_FIT_SEEDS, .fit_seed = 1, .fit_duration = DEFAULT_FIT_DURATION_S };
    char err[512];
    int rc = cli_parse("validate", usage, options, argc, argv, &a);
    if (rc) return rc == CLI_HELPED ? EXIT_OK : rc;
    if (a.gq > 0 && a.ruler_mm > 0) return cli_fail("validate", "give the roughness once: --gq G or --ruler-mm D");
    if (a.plot && plot_check_path(a.plot, err, sizeof err)) return cli_fail("validate", "--plot: %s", err);
    MselCfg cfg = { .gq = a.gq > 0 ? a.gq : road_gq_from_straightedge(a.ruler_mm > 0 ? a.ruler_mm : ROAD_TEST_RULER_MM),
                    .fit_seeds = a.fit_seeds, .fit_seed = a.fit_seed, .fit_duration = a.fit_duration,
                    .check_seeds = a.seeds, .check_seed = a.seed, .check_duration = a.duration,
                    .progress = stderr };
    if (a.points.n == 0) {
        cfg.npts = (int)(sizeof road_test / sizeof road_test[0]);
        memcpy(cfg.pts, road_test, sizeof road_test);
    } else {
        if (a.points.n > MSEL_MAX_POINTS) return cli_fail("validate", "--report takes at most %d points", MSEL_MAX_POINTS);
        cfg.npts = a.points.n;
        memcpy(cfg.pts, a.points.pts, sizeof(CalibPoint) * (size_t)a.points.n);
    }
    if (msel_cfg_check(&cfg, err, sizeof err)) return cli_fail("validate", "%s", err);
    MselRow *rows;
    int n;
    if ((rc = msel_run(&cfg, &rows, &n, err, sizeof err))) {
        fprintf(stderr, "cablab validate: %s\n", err);
        return rc;
    }
    int chosen = msel_chosen(rows, n);
    if (a.json) print_json(&cfg, rows, n, chosen);
    else print_table(&cfg, rows, n, chosen);
    if (a.plot && (rc = draw(a.plot, &cfg, rows, n, chosen, err, sizeof err)))
        fprintf(stderr, "cablab validate: --plot %s: %s\n", a.plot, err);
    free(rows);
    return rc;
}
