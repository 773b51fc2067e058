/*
 * cmd_run.c -- `cablab run`: a scenario headless, every controller on the
 * same road, results as a table or one JSON document; or, with --jsonl, a
 * grid of variants of it (--sweep, --seeds), one JSON line each.
 *
 * A sweep checks every swept value once before it starts, so a typing
 * mistake costs no runs; then each variant is a run of its own in a child
 * process (sweep.h), loaded by the same run_open with the variant's
 * assignments after the fixed --sets, and its line is the run --json
 * document (report_json_doc) inside the grid and the variant's settings.
 */
#include <errno.h>
#include <math.h>
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "afile.h"
#include "boundlane.h"
#include "cli.h"
#include "csv.h"
#include "output.h"
#include "plot.h"
#include "report.h"
#include "run.h"
#include "sandbox.h"
#include "sweep.h"
#include "watch.h"

#define MAX_SETS 64
/* More processes than this is a typo: each holds a Lua state and a Sim. */
#define MAX_JOBS 1024
/* A program's rows are results, not a dump: far more than a study needs,
 * far less than fills a disk. */
#define DEFAULT_MAX_OUTPUT_MB 256

static const char usage[] =
    "usage: cablab run SCENARIO [--json] [--csv FILE [--every N | --rate HZ] [--units]]\n"
    "                  [--plot FILE [--window T0:T1]] [--out FILE] [--bound]\n"
    "                  [--set KEY=VALUE]... [--watch] [--trust] [--budget N] [--mem-mb M]\n"
    "                  [--step-ms MS] [--max-cpu S] [--max-sim S] [--max-output MB]\n"
    "       cablab run SCENARIO --jsonl [--sweep KEY=LIST]... [--seeds N] [--shard K/N]\n"
    "                  [-j N] [--set KEY=VALUE]... [--trust] [--budget N] ...\n"
    "\n"
    "Runs a scenario headless: every controller it lists drives the same truck over\n"
    "the same road.  Prints a table of ride figures (RMS of cab heave, pitch and\n"
    "roll acceleration, ISO 2631 weighted values, travel, tire loads, clipping),\n"
    "with the reduction against passive and the best value of each row marked *.\n"
    "\n"
    "  --json          print one JSON document instead (names in docs/cli.md)\n"
    "  --csv FILE      write the time series (road, cab accelerations, damper forces),\n"
    "                  atomically: an interrupted run leaves no partial file; - is\n"
    "                  stdout, and the table or JSON then goes to stderr\n"
    "  --every N       a CSV row every N steps only (default 1)\n"
    "  --rate HZ       a CSV row HZ times a simulated second: 1/dt divided by a\n"
    "                  whole number (100 with dt = 0.001 s is --every 10)\n"
    "  --units         a second CSV row under the header: the unit of each column\n"
    "  --plot FILE     draw cab heave, pitch and roll acceleration over time, one\n"
    "                  panel per controller and axis, and the RMS bars of every\n"
    "                  controller (.png, .svg or .pdf, 16:9; gnuplot)\n"
    "  --window T0:T1  the figure's traces from T0 to T1 seconds only (the bars\n"
    "                  stay the whole run's)\n"
    "  --bound         add the lane \"bound\": the clairvoyant semi-active optimum on\n"
    "                  this road, replayed (cablab bound, with its defaults), and\n"
    "                  each controller's share of the possible reduction\n"
    "  --out FILE      a program's cablab.output rows (docs/lua-api.md), atomically:\n"
    "                  FILE.csv (header: the first row's keys), FILE.jsonl, or -\n"
    "                  for CSV on stdout\n"
    "  --set K=V       override a scenario field: road.speed=12, duration=60,\n"
    "                  mpc.horizon=30, vehicle.cab_mass=1100, skyhook.c_sky=4000\n"
    "  --watch         run again whenever the scenario or a file it loaded changes\n"
    "  --trust         give scripts the full Lua libraries (io, os, ...): only for\n"
    "                  files you trust (docs/security.md)\n"
    "  --budget N      Lua instructions per controller step (default 2000000)\n"
    "  --mem-mb M      memory cap of the Lua interpreter in MiB (default 64)\n"
    "  --step-ms MS    a controller averaging more compute time per step than this\n"
    "                  faults and its lane runs passive (default 100; 0: no limit)\n"
    "  --max-cpu S     CPU time the whole run may use (default 3600; 0: no limit)\n"
    "  --max-sim S     simulated time a scenario program's cablab.run calls may ask\n"
    "                  for together (default: no limit)\n"
    "  --max-output MB what a program's cablab.output rows may hold (default 256;\n"
    "                  0: no limit); past it the program stops (exit 3) and --out\n"
    "                  keeps the rows before\n"
    "  -h, --help      this text\n"
    "\n"
    "Grids of variants (docs/batch.md), one JSON line per run on stdout:\n"
    "  --jsonl         write JSON lines: the variant's settings and the --json result\n"
    "  --sweep K=LIST  run every value of the --set path K: a,b,c (a;b;c when the\n"
    "                  values hold commas), start:stop[:step] or log:start:stop:n;\n"
    "                  several --sweep make the cartesian grid\n"
    "  --seeds N       repeat every point on road seeds 1..N (as road.seed=1:N)\n"
    "  --shard K/N     run only the K-th of N slices of the grid (cablab merge)\n"
    "  -j N            runs at a time, one process each (default: every core)\n"
    "\n"
    "exit status: 0 ok, 1 the simulation diverged, 2 bad input, 3 a script error or\n"
    "limit, or a controller that faulted and fell back to passive; of a sweep, the\n"
    "highest of its runs'.\n";

typedef struct RunArgs {
    const char *scenario, *csv, *plot, *out;
    int json, watch, every, jsonl, units, bound;
    double window[2];   /* --window [s]; equal: the whole run */
    double rate;    /* --rate [Hz], 0: none; its --every is known with dt */
    char *sets[MAX_SETS];
    int nsets;
    ScriptOpts opts;
    Sweep sweep;
    long seeds, shard_k, shard_n;   /* 0: none; shard 1/1 without --shard */
    int jobs;
    double mem_mb, step_ms;         /* into opts after the parse; 0 and -1: not given */
    double max_output_mb;           /* what a program's cablab.output rows may hold; 0: no limit */
} RunArgs;

static int sweep_opt(const char *cmd, const CliOpt *opt, char *const *vals, void *at)
{
    char err[512];
    (void)opt;
    return sweep_add(&((RunArgs *)at)->sweep, vals[0], err, sizeof err) ? cli_fail(cmd, "--sweep %s", err) : 0;
}

static int shard_opt(const char *cmd, const CliOpt *opt, char *const *vals, void *at)
{
    RunArgs *a = at;
    char err[512];
    (void)opt;
    return sweep_shard(vals[0], &a->shard_k, &a->shard_n, err, sizeof err) ? cli_fail(cmd, "%s", err) : 0;
}

static int window_opt(const char *cmd, const CliOpt *opt, char *const *vals, void *at)
{
    RunArgs *a = at;
    (void)opt;
    return cli_window(cmd, "--window", vals[0], &a->window[0], &a->window[1]);
}

/* --out FILE: its name says the format, checked before anything runs. */
static int out_opt(const char *cmd, const CliOpt *opt, char *const *vals, void *at)
{
    char err[512];
    (void)opt;
    ((RunArgs *)at)->out = vals[0];
    return output_check_name(vals[0], err, sizeof err) ? cli_fail(cmd, "%s", err) : 0;
}

static const CliOpt options[] = {
    { "scenario", CLI_STR, .off = offsetof(RunArgs, scenario) },
    { "--json", CLI_FLAG, .off = offsetof(RunArgs, json) },
    { "--jsonl", CLI_FLAG, .off = offsetof(RunArgs, jsonl) },
    { "--sweep", CLI_CALL, .call = sweep_opt },
    { "--seeds", CLI_LONG, .off = offsetof(RunArgs, seeds), .lo = 1, .hi = SWEEP_MAX_VARIANTS },
    { "--shard", CLI_CALL, .call = shard_opt },
    { "-j", CLI_INT, .off = offsetof(RunArgs, jobs), .lo = 1, .hi = MAX_JOBS },
    { "--watch", CLI_FLAG, .off = offsetof(RunArgs, watch) },
    { "--trust", CLI_FLAG, .off = offsetof(RunArgs, opts.trust) },
    { "--csv", CLI_STR, .off = offsetof(RunArgs, csv) },
    { "--out", CLI_CALL, .call = out_opt },
    { "--plot", CLI_STR, .off = offsetof(RunArgs, plot) },
    { "--window", CLI_CALL, .call = window_opt },
    { "--every", CLI_INT, .off = offsetof(RunArgs, every), .lo = 1, .hi = 1e9 },
    { "--rate", CLI_NUM, .off = offsetof(RunArgs, rate), .lo = 1e-9, .hi = 1e12 },
    { "--units", CLI_FLAG, .off = offsetof(RunArgs, units) },
    { "--bound", CLI_FLAG, .off = offsetof(RunArgs, bound) },
    { "--set", CLI_LIST, .off = offsetof(RunArgs, sets), .max = MAX_SETS, .count = offsetof(RunArgs, nsets) },
    { "--budget", CLI_LONG, .off = offsetof(RunArgs, opts.budget), .lo = 1e3, .hi = 1e12 },
    { "--mem-mb", CLI_NUM, .off = offsetof(RunArgs, mem_mb), .lo = 1, .hi = 65536 },
    { "--step-ms", CLI_NUM, .off = offsetof(RunArgs, step_ms), .lo = 0, .hi = 1e6 },
    { "--max-cpu", CLI_NUM, .off = offsetof(RunArgs, opts.max_cpu_s), .lo = 0, .hi = 1e9 },
    { "--max-sim", CLI_NUM, .off = offsetof(RunArgs, opts.max_sim_s), .lo = 0, .hi = 1e12 },
    { "--max-output", CLI_NUM, .off = offsetof(RunArgs, max_output_mb), .lo = 0, .hi = 1e9 },
    { .kind = CLI_END },
};

static int parse(int argc, char **argv, RunArgs *a)
{
    memset(a, 0, sizeof *a);
    script_opts_default(&a->opts);
    sweep_init(&a->sweep);
    a->shard_k = a->shard_n = 1;
    a->jobs = sweep_cores();
    a->step_ms = -1;
    a->max_output_mb = DEFAULT_MAX_OUTPUT_MB;
    int rc = cli_parse("run", usage, options, argc, argv, a);
    if (rc) return rc;
    if (a->mem_mb) a->opts.mem_cap = (size_t)a->mem_mb << 20;
    if (a->step_ms >= 0) a->opts.step_limit_s = a->step_ms * 1e-3;
    if (a->json || a->jsonl) a->opts.print = script_print_stderr;
    char err[512];
    if (!a->scenario) return cli_fail("run", "which scenario? e.g. cablab run scenarios/paper_class_a.lua");
    if (a->plot && plot_check_path(a->plot, err, sizeof err)) return cli_fail("run", "%s", err);
    if (a->window[1] > a->window[0] && !a->plot) return cli_fail("run", "--window shapes the figure: give --plot too");
    if ((a->every || a->rate || a->units) && !a->csv)
        return cli_fail("run", "--every, --rate and --units shape the --csv rows: give --csv too");
    if (a->every && a->rate) return cli_fail("run", "--every N or --rate HZ: one of them");
    if (!a->jsonl && (a->sweep.naxes || a->seeds || a->shard_n > 1))
        return cli_fail("run", "--sweep, --seeds and --shard write JSON lines: add --jsonl");
    if (a->jsonl && (a->json || a->csv || a->out || a->watch))
        return cli_fail("run", "--jsonl writes the results itself: not with --json, --csv, --out or --watch");
    if (a->bound && (a->jsonl || a->watch)) return cli_fail("run", "--bound is one optimisation of one run: not with --jsonl or --watch");
    if (a->seeds) {
        if (a->sweep.seed_axis >= 0) return cli_fail("run", "--seeds and --sweep %s: one of them", SWEEP_SEED_KEY);
        char spec[64];
        snprintf(spec, sizeof spec, "%s=1:%ld", SWEEP_SEED_KEY, a->seeds);
        if (sweep_add(&a->sweep, spec, err, sizeof err)) return cli_fail("run", "--seeds: %s", err);
    }
    if (a->csv && strcmp(a->csv, "-") == 0) a->opts.print = script_print_stderr;   /* stdout is the series */
    if (a->out && strcmp(a->out, "-") == 0) a->opts.print = script_print_stderr;   /* stdout is the rows */
    return 0;
}

/* The CSV's columns in csv_row's order: the road's once, then each lane's
 * under its controller's name.  The header and the units row both walk it,
 * so a column cannot gain a name without its unit. */
static const struct CsvCol {
    const char *name, *unit;
    int per_lane;
} csv_cols[] = {
    { "t", "s", 0 },          { "q1", "m", 0 },          { "q2", "m", 0 },         { "q3", "m", 0 },
    { "q4", "m", 0 },         { "heave", "m/s^2", 1 },   { "pitch", "rad/s^2", 1 }, { "roll", "rad/s^2", 1 },
    { "f1", "N", 1 },         { "f2", "N", 1 },          { "f3", "N", 1 },         { "f4", "N", 1 },
};
#define NCSV_COLS (sizeof csv_cols / sizeof csv_cols[0])

/* The header row, or (units) the row of units under it. */
static void csv_names(FILE *f, Sim *sim, int units)
{
    for (size_t c = 0; c < NCSV_COLS; c++)
        if (!csv_cols[c].per_lane) fprintf(f, "%s%s", c ? "," : "", units ? csv_cols[c].unit : csv_cols[c].name);
    for (int i = 0; i < sim_nlanes(sim); i++)
        for (size_t c = 0; c < NCSV_COLS; c++) {
            if (!csv_cols[c].per_lane) continue;
            if (units) fprintf(f, ",%s", csv_cols[c].unit);
            else csv_put_name(f, sim_lane(sim, i)->ctrl->name, csv_cols[c].name);
        }
    fputc('\n', f);
}

/* --rate HZ as a row every N steps: N must be whole, since a row is a step. */
static int rate_every(double rate, double dt, int *every)
{
    double n = 1 / (rate * dt);
    if (!(n >= 1 - 1e-9) || fabs(n - round(n)) > 1e-9 * n) {
        fprintf(stderr, "cablab run: --rate %g: a row every %g steps of dt = %g s; the rate must be %g Hz "
                "divided by a whole number (%g, %g, %g, ...)\n", rate, n, dt, 1 / dt, 1 / dt, 1 / dt / 2, 1 / dt / 3);
        return EXIT_INPUT;
    }
    *every = (int)round(n);
    return 0;
}

/* Where each step goes: the CSV (every `every` steps) and the plot's trace. */
typedef struct Rows {
    FILE *csv;
    long every, step;
    PlotTrace *trace;
} Rows;


/* One CSV row per step; a write error stops the run. */
static int csv_row(FILE *f, Sim *sim)
{
    Sensors s;
    sim_sensors(sim, sim_lane(sim, 0), &s);
    fprintf(f, "%.6f,%.6g,%.6g,%.6g,%.6g", sim_time(sim), s.road[0], s.road[1], s.road[2], s.road[3]);
    for (int i = 0; i < sim_nlanes(sim); i++) {
        const Lane *l = sim_lane(sim, i);
        fprintf(f, ",%.6g,%.6g,%.6g", l->xdot[NQ + Q_ZC], l->xdot[NQ + Q_THC], l->xdot[NQ + Q_PHC]);
        for (int m = 0; m < NMOUNT; m++) fprintf(f, ",%.6g", l->forces.mount_damper[m]);
    }
    fputc('\n', f);
    return ferror(f) ? -1 : 0;
}

static int rows(void *ud, Sim *sim)
{
    Rows *r = ud;
    if (r->csv && r->step++ % r->every == 0 && csv_row(r->csv, sim)) return -1;
    return r->trace ? plot_trace_row(r->trace, sim) : 0;
}

/* What a run's process tells the parent besides its exit status. */
#define RUN_MAX_WATCHED 32
typedef struct OnceReply {
    int keep_csv, keep_out;     /* the output is whole (or a valid part of it): commit it */
    int keep_plot;              /* the figure was drawn */
    int nfiles;                 /* the files the load read, for --watch */
    char files[RUN_MAX_WATCHED][256];
} OnceReply;

/* One run as its process sees it: the outputs are opened by the parent
 * before the process starts (it may open no file for writing). */
typedef struct Once {
    const RunArgs *a;
    ScriptOpts opts;            /* a->opts, the rows' sink and the controllers to fail */
    Output rows;                /* --out */
    size_t out_bytes;           /* what the rows hold so far, against --max-output */
    int out_full;
    AFile af;                   /* --csv */
    FILE *csv;
    Plot *plot;                 /* --plot: gnuplot started by the parent */
} Once;

/* The bytes a row adds to the output, as --max-output counts them: its
 * keys and values, and room for a number's digits and the separators. */
#define ROW_CELL_BYTES 32

/* The rows' sink with the size limit: a row that would pass it is refused
 * whole, so the file ends with a complete row. */
static int limited_row(void *ud, const ScriptCell *cells, int n, char *err, size_t errlen)
{
    Once *o = ud;
    size_t bytes = 0;
    for (int i = 0; i < n; i++)
        bytes += strlen(cells[i].key) + (cells[i].str ? strlen(cells[i].str) : 0) + ROW_CELL_BYTES;
    if (o->a->max_output_mb > 0 && o->out_bytes + bytes > (size_t)(o->a->max_output_mb * (1 << 20))) {
        o->out_full = 1;
        snprintf(err, errlen, "the rows would pass --max-output of %g MiB: %s holds the %ld rows before",
                 o->a->max_output_mb, o->a->out, o->rows.rows);
        return SCRIPT_OUTPUT_FULL;
    }
    o->out_bytes += bytes;
    return output_row(&o->rows, cells, n, err, errlen);
}

/* An output that is one of the run's inputs would replace it: refused. */
static int output_is_input(const RunArgs *a, const char *input)
{
    const char *outs[] = { a->csv, a->out, a->plot };
    const char *opts[] = { "--csv", "--out", "--plot" };
    for (int i = 0; i < 3; i++)
        if (cli_same_file(outs[i], input)) {
            char esc[1100];
            sandbox_escape_text(esc, sizeof esc, input);
            fprintf(stderr, "cablab run: %s %s: that is %s, an input of the run; write the output elsewhere\n",
                    opts[i], esc, esc);
            return 1;
        }
    return 0;
}

/* The run figure: titled with what ran, over the --window if one was given. */
static void draw_run(Plot *p, Sim *sim, const PlotTrace *tr, const RunArgs *a, const Scenario *scn)
{
    char title[1024];
    PlotView v = { plot_title(title, sizeof title, scn->name, a->sets, a->nsets), scn->settle,
                   a->window[1] > a->window[0] ? a->window[0] : 0,
                   a->window[1] > a->window[0] ? fmin(a->window[1], scn->duration) : scn->duration };
    plot_run_draw(p, sim, tr, &v);
}

/* The run itself: load, simulate, report, in the process that may run
 * untrusted code.  Returns the exit status. */
static int once_body(void *ud, void *reply)
{
    Once *o = ud;
    OnceReply *r = reply;
    const RunArgs *a = o->a;
    Run *run = NULL;
    FILE *csv = o->csv;
    char err[512];
    BoundLane *bound = NULL;
    int program = 0;
    int rc = run_open(&run, a->scenario, &o->opts, a->sets, a->nsets, err, sizeof err);
    for (int i = 1; run && i < run_nfiles(run) && r->nfiles < RUN_MAX_WATCHED; i++)
        snprintf(r->files[r->nfiles++], sizeof r->files[0], "%s", run_file(run, i));
    if (rc) {
        fprintf(stderr, "cablab run: %s\n", err);
        goto done;
    }
    for (int i = 1; i < run_nfiles(run); i++)
        if (output_is_input(a, run_file(run, i))) {
            rc = EXIT_INPUT;
            goto done;
        }
    Sim *sim = run_sim(run);
    program = !sim;
    if (sim && a->out) {
        fprintf(stderr, "cablab run: %s is a scenario table: --out takes the rows a program writes with "
                "cablab.output; --csv writes a scenario's time series\n", a->scenario);
        rc = EXIT_INPUT;
        goto done;
    }
    if (!sim && (a->json || a->csv)) {
        /* a program has done its own work by now; what it printed went to
         * stderr under --json, so stdout holds no half document */
        fprintf(stderr, "cablab run: %s is a program (it runs cablab.run itself): --json and --csv apply to a "
                "scenario table; a program prints its own results\n", a->scenario);
        rc = EXIT_INPUT;
        goto done;
    }
    if (!sim) goto done;     /* a program: it did its own work */
    BoundLaneCfg bcfg;
    bound_lane_cfg_default(&bcfg);
    if (a->bound && (rc = bound_lane_attach(run, &bcfg, &bound, err, sizeof err))) {
        fprintf(stderr, "cablab run: %s\n", err);
        goto done;
    }
    sim = run_sim(run);      /* the bound built it again, with its lane */
    const Scenario *scn = sim_scenario(sim);
    int every = a->every ? a->every : 1;
    if (a->rate && (rc = rate_every(a->rate, scn->dt, &every))) goto done;
    if (csv) csv_names(csv, sim, 0);
    if (csv && a->units) csv_names(csv, sim, 1);
    PlotTrace trace;
    const double *w = a->window;
    if (w[1] > w[0] && w[0] >= scn->duration) {
        fprintf(stderr, "cablab run: --window %g:%g: the run lasts %g s\n", w[0], w[1], scn->duration);
        rc = EXIT_INPUT;
        goto done;
    }
    double shown = w[1] > w[0] ? fmin(w[1], scn->duration) - w[0] : scn->duration;
    plot_trace_init(&trace, (int)(shown / scn->dt / PLOT_TRACE_POINTS) + 1, w[0], w[1]);
    Rows sink = { csv, every, 0, a->plot ? &trace : NULL };
    rc = run_to_end(run, csv || a->plot ? rows : NULL, &sink);
    const char *stopped = rc == EXIT_SIM || rc == EXIT_SCRIPT ? sim_error(sim) : NULL;
    if (stopped) fprintf(stderr, "cablab run: %s\n", stopped);
    if (rc == EXIT_INPUT && a->csv) fprintf(stderr, "cablab run: %s: write error, the run stopped\n", a->csv);
    else if (rc == EXIT_INPUT) fprintf(stderr, "cablab run: out of memory recording the plot\n");
    r->keep_csv = csv && rc != EXIT_INPUT;
    if (csv) fflush(csv);
    /* with --csv - the series has stdout, so the report goes to stderr */
    FILE *out = a->csv && strcmp(a->csv, "-") == 0 ? stderr : stdout;
    ReportSets sets = { a->sets, a->nsets };
    if (a->json) report_json(out, sim, stopped, sets);
    else report_table(out, sim, sets);
    if (bound && !a->json) bound_lane_print(out, bound);
    fflush(out);
    if (report_faults(stderr, sim) && !rc) rc = EXIT_SCRIPT;
    if (o->plot && rc != EXIT_INPUT) {
        draw_run(o->plot, sim, &trace, a, scn);
        r->keep_plot = 1;
    }
    plot_trace_free(&trace);
done:
    /* the rows appear only if the program ran to its end, or as far as
     * --max-output let it */
    r->keep_out = a->out && ((!rc && program) || o->out_full);
    if (a->out) fflush(o->rows.f);
    bound_lane_free(bound);
    run_free(run);
    return cli_checked(rc);
}

/* Before a contained run is tried again: the series starts over. */
static int once_retry(void *ud)
{
    Once *o = ud;
    if (!o->csv || o->af.kind == AFILE_STDOUT || (ftruncate(fileno(o->csv), 0) == 0 && fseek(o->csv, 0, SEEK_SET) == 0))
        return 0;
    fprintf(stderr, "cablab run: %s: %s\n", o->a->csv, strerror(errno));
    return -1;
}

/* One run: the outputs checked and opened, the run (contained unless
 * --trust), the outputs committed; w (may be NULL) is given every file the
 * load read.  Returns the exit status. */
static int run_once(const RunArgs *a, Watch *w)
{
    Once o = { .a = a, .opts = a->opts };
    OnceReply reply = { 0 };
    char err[512];
    int rc = EXIT_INPUT;
    if (output_is_input(a, a->scenario)) return EXIT_INPUT;
    if (a->out && output_open(&o.rows, a->out, err, sizeof err))
        return fprintf(stderr, "cablab run: %s\n", err), EXIT_INPUT;
    if (a->out) o.opts.output = limited_row, o.opts.output_ud = &o;
    if (a->csv && !(o.csv = afile_open(&o.af, a->csv, err, sizeof err))) {
        fprintf(stderr, "cablab run: %s\n", err);
        goto done;
    }
    if (a->plot && !(o.plot = plot_open(a->plot, PLOT_WIDTH, PLOT_HEIGHT, err, sizeof err))) {
        fprintf(stderr, "cablab run: %s\n", err);
        goto done;
    }
    ScriptDoom doom[SIM_MAX_LANES];
    rc = a->opts.trust ? once_body(&o, &reply)
                       : run_contained(&o.opts, doom, once_body, &o, &reply, sizeof reply, once_retry, "cablab run");
    if (o.plot && !reply.keep_plot) plot_abort(o.plot);
    else if (o.plot && plot_close(o.plot, err, sizeof err)) {
        fprintf(stderr, "cablab run: %s\n", err);
        if (!rc) rc = EXIT_INPUT;
    }
    o.plot = NULL;
done:
    if (o.plot) plot_abort(o.plot);
    if (o.csv && !reply.keep_csv) afile_abort(&o.af);
    else if (o.csv && afile_commit(&o.af, err, sizeof err)) {
        fprintf(stderr, "cablab run: %s\n", err);
        if (!rc) rc = EXIT_INPUT;
    }
    if (a->out && output_close(&o.rows, reply.keep_out, err, sizeof err)) {
        fprintf(stderr, "cablab run: %s\n", err);
        if (!rc) rc = EXIT_INPUT;
    }
    if (w) {
        watch_clear(w);
        watch_add(w, a->scenario);
        for (int i = 0; i < reply.nfiles; i++) watch_add(w, reply.files[i]);
    }
    return rc;
}

/* --watch: run again on every change, until interrupted. */
static int run_watch(const RunArgs *a)
{
    Watch *w = watch_new();
    if (!w) return run_once(a, NULL);
    for (;;) {
        run_once(a, w);
        fprintf(stderr, "cablab run: watching %s and the files it loads (Ctrl-C to stop)\n", a->scenario);
        while (!watch_check(w)) {
            struct pollfd pfd = { watch_fd(w), POLLIN, 0 };
            poll(&pfd, pfd.fd >= 0 ? 1 : 0, watch_timeout_ms(w));
        }
        fprintf(stderr, "cablab run: changed, running again\n");
    }
}

/* ---- --jsonl: a grid of variants --------------------------------------- */

/* Room for a variant's assignments: every axis' key and value. */
#define VARIANT_SETS_MAX 16384

typedef struct SweepRun {
    const RunArgs *a;
    char id[17];
    long *variants;     /* those of this shard, in grid order */
    int worst;          /* the highest exit status of the runs so far */
} SweepRun;

/* Every swept value assigned once, axis by axis, to the scenario as loaded:
 * an unknown key or a value out of range is refused before any run.  A
 * pool job like the runs (and contained like them), so that whatever the
 * scenario prints while it loads stays off the lines. */
static int sweep_check_body(void *ud, void *reply)
{
    const RunArgs *a = ((const SweepRun *)ud)->a;
    Script *sc = NULL;
    (void)reply;
    Scenario *scn = malloc(sizeof *scn);
    char err[512];
    int rc = scn ? run_load(a->scenario, &a->opts, a->sets, a->nsets, &sc, scn, err, sizeof err) : EXIT_SCRIPT;
    if (!scn) snprintf(err, sizeof err, "out of memory");
    if (rc) fprintf(stderr, "cablab run: %s\n", err);
    else if (script_is_program(sc))
        rc = cli_fail("run", "%s is a program, not a scenario table: --jsonl runs scenarios", a->scenario);
    for (int ax = 0; !rc && ax < a->sweep.naxes; ax++)
        for (long i = 0; !rc && i < a->sweep.axes[ax].n; i++) {
            char set[VARIANT_SETS_MAX];
            snprintf(set, sizeof set, "%s=%s", a->sweep.axes[ax].key, a->sweep.axes[ax].values[i]);
            /* the message is worded for --set; here the value came from --sweep */
            if ((rc = script_set_text(sc, scn, set, err, sizeof err)))
                fprintf(stderr, "cablab run: --sweep %s\n", strncmp(err, "--set ", 6) ? err : err + 6);
        }
    script_free(sc);
    free(scn);
    return rc;
}

static int sweep_check(void *ud, long job, FILE *out)
{
    ScriptOpts opts = ((const SweepRun *)ud)->a->opts;
    ScriptDoom doom[SIM_MAX_LANES];
    (void)job, (void)out;
    return opts.trust ? sweep_check_body(ud, NULL)
                      : run_contained(&opts, doom, sweep_check_body, ud, NULL, 0, NULL, "cablab run");
}

/* One variant of a grid, as its process sees it. */
typedef struct SweepJob {
    const SweepRun *sr;
    long i;
    FILE *out;
    ScriptOpts opts;       /* the run's, and the controllers to fail */
} SweepJob;

/* The variant's run: its line goes to out. */
static int sweep_job_body(void *ud, void *reply)
{
    SweepJob *job = ud;
    const SweepRun *sr = job->sr;
    const RunArgs *a = sr->a;
    long v = sr->variants[job->i];
    FILE *out = job->out;
    char *sets[MAX_SETS + SWEEP_MAX_AXES], buf[VARIANT_SETS_MAX], name[VARIANT_SETS_MAX], err[512];
    const char *msg = NULL;
    Run *run = NULL;
    Sim *sim = NULL;
    int rc = EXIT_INPUT;
    (void)reply;
    memcpy(sets, a->sets, (size_t)a->nsets * sizeof *sets);
    sweep_name(&a->sweep, v, 1, name, sizeof name);
    if (sweep_sets(&a->sweep, v, buf, sizeof buf, sets + a->nsets))
        snprintf(err, sizeof err, "the assignments are longer than %d bytes", VARIANT_SETS_MAX), msg = err;
    else if ((rc = run_open(&run, a->scenario, &job->opts, sets, a->nsets + a->sweep.naxes, err, sizeof err)))
        msg = err;
    else if ((sim = run_sim(run)) && (run_set_progress(run, 0), rc = run_to_end(run, NULL, NULL)))
        msg = sim_error(sim);
    if (msg) fprintf(stderr, "cablab run: %s: %s\n", name, msg);
    if (sim && report_faults(stderr, sim) && !rc) rc = EXIT_SCRIPT;

    Json j;
    json_init(&j, out);
    json_object(&j);
    json_key(&j, "grid");
    sweep_json(&j, &a->sweep, sr->id, a->scenario, a->sets, a->nsets);
    json_key(&j, "variant");
    json_object(&j);
    json_kint(&j, "index", v);
    json_kint(&j, "point", sweep_point(&a->sweep, v));
    json_key(&j, "settings");
    json_object(&j);
    for (int ax = 0; ax < a->sweep.naxes; ax++)
        json_kstr(&j, a->sweep.axes[ax].key, a->sweep.axes[ax].values[sweep_coord(&a->sweep, v, ax)]);
    json_end(&j);
    json_end(&j);
    json_kint(&j, "status", rc);
    if (msg) json_kstr(&j, "error", msg);
    if (sim) {
        json_key(&j, "run");
        report_json_doc(&j, sim, rc == EXIT_SIM || rc == EXIT_SCRIPT ? msg : NULL,
                        (ReportSets){ sets, a->nsets + a->sweep.naxes });
    }
    json_end(&j);
    fputc('\n', out);
    run_free(run);
    return rc;
}

/* One variant, in a process of the pool (sweep.h) that supervises the
 * contained one that runs it (unless --trust). */
static int sweep_job(void *ud, long i, FILE *out)
{
    SweepJob job = { ud, i, out, ((const SweepRun *)ud)->a->opts };
    ScriptDoom doom[SIM_MAX_LANES];
    if (job.opts.trust) return sweep_job_body(&job, NULL);
    char prefix[VARIANT_SETS_MAX + 16], name[VARIANT_SETS_MAX];
    sweep_name(&job.sr->a->sweep, job.sr->variants[i], 1, name, sizeof name);
    snprintf(prefix, sizeof prefix, "cablab run: %s", name);
    return run_contained(&job.opts, doom, sweep_job_body, &job, NULL, 0, NULL, prefix);
}

/* A variant's line, in grid order, onto stdout. */
static int sweep_done(void *ud, long i, int status, const char *out, size_t len)
{
    SweepRun *sr = ud;
    if (!len) {
        char name[VARIANT_SETS_MAX];
        sweep_name(&sr->a->sweep, sr->variants[i], 1, name, sizeof name);
        fprintf(stderr, "cablab run: %s: the run's process ended without a result\n", name);
        if (!status) status = EXIT_SIM;
    }
    fwrite(out, 1, len, stdout);
    if (status > sr->worst) sr->worst = status;
    return ferror(stdout) ? -1 : 0;
}

/* The check's status, as the worst so far. */
static int sweep_checked(void *ud, long job, int status, const char *out, size_t len)
{
    (void)job, (void)out, (void)len;
    ((SweepRun *)ud)->worst = status;
    return 0;
}

static int run_sweep(const RunArgs *a)
{
    SweepRun sr = { .a = a };
    if (sweep_pool(1, 1, sweep_check, sweep_checked, &sr, NULL)) {
        perror("cablab run: checking the sweep");
        return EXIT_SIM;
    }
    if (sr.worst) return sr.worst;
    if (!(sr.variants = calloc((size_t)(a->sweep.size / a->shard_n + 1), sizeof(long))))
        return fprintf(stderr, "cablab run: out of memory\n"), EXIT_SCRIPT;
    sweep_id(&a->sweep, a->scenario, a->sets, a->nsets, sr.id);
    long n = 0;     /* runs of this shard */
    for (long v = 0; v < a->sweep.size; v++)
        if (sweep_in_shard(v, a->shard_k, a->shard_n)) sr.variants[n++] = v;
    Progress progress;
    progress_begin(&progress, "run", "run");
    if (sweep_pool(a->jobs, n, sweep_job, sweep_done, &sr, &progress) && !ferror(stdout)) {
        perror("cablab run: starting a run");
        sr.worst = EXIT_SIM;
    }
    progress_end(&progress);
    free(sr.variants);
    return sr.worst;
}

int cmd_run(int argc, char **argv)
{
    RunArgs a;
    int rc = parse(argc, argv, &a);
    if (!rc) {
        afile_install_signal_cleanup();
        rc = a.jsonl ? run_sweep(&a) : a.watch ? run_watch(&a) : run_once(&a, NULL);
    }
    sweep_free(&a.sweep);
    return rc == CLI_HELPED ? EXIT_OK : rc;
}
