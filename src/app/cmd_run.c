/*
 * cmd_run.c -- `cablab run`: a scenario headless, every controller on the
 * same road, results as a table or one JSON document.
 */
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "afile.h"
#include "cli.h"
#include "csv.h"
#include "plot.h"
#include "report.h"
#include "run.h"
#include "watch.h"

#define MAX_SETS 64

static const char usage[] =
    "usage: cablab run SCENARIO [--json] [--csv FILE [--every N]] [--plot FILE]\n"
    "                  [--set KEY=VALUE]... [--watch] [--trust] [--budget N] [--mem-mb M]\n"
    "                  [--step-ms MS] [--max-cpu S] [--max-sim S]\n"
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
    "  --plot FILE     draw cab heave, pitch and roll acceleration over time and\n"
    "                  the RMS bars of every controller (.png, .svg or .pdf; gnuplot)\n"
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
    "  -h, --help      this text\n"
    "\n"
    "exit status: 0 ok, 1 the simulation diverged, 2 bad input, 3 a script error or\n"
    "limit, or a controller that faulted and fell back to passive.\n";

typedef struct RunArgs {
    const char *scenario, *csv, *plot;
    int json, watch, every;
    char *sets[MAX_SETS];
    int nsets;
    ScriptOpts opts;
} RunArgs;

/* With --json (or --csv -), stdout holds one document: scripts print to stderr. */
static void print_stderr(void *ud, const char *line)
{
    (void)ud;
    script_put_line(stderr, line);
}

static int parse(int argc, char **argv, RunArgs *a)
{
    memset(a, 0, sizeof *a);
    script_opts_default(&a->opts);
    for (int i = 1; i < argc; i++) {
        const char *s = argv[i];
        double v;
        if (cli_is_help(s)) {
            fputs(usage, stdout);
            return -1;
        } else if (strcmp(s, "--json") == 0) {
            a->json = 1;
            a->opts.print = print_stderr;
        } else if (strcmp(s, "--watch") == 0) {
            a->watch = 1;
        } else if (strcmp(s, "--trust") == 0) {
            a->opts.trust = 1;
        } else if (strcmp(s, "--csv") == 0 && i + 1 < argc) {
            a->csv = argv[++i];
        } else if (strcmp(s, "--plot") == 0 && i + 1 < argc) {
            a->plot = argv[++i];
        } else if (strcmp(s, "--every") == 0) {
            if (cli_number("run", s, i + 1 < argc ? argv[++i] : NULL, 1, 1e9, &v)) return EXIT_INPUT;
            a->every = (int)v;
        } else if (strcmp(s, "--set") == 0 && i + 1 < argc) {
            if (a->nsets == MAX_SETS) return cli_fail("run", "at most %d --set options", MAX_SETS);
            a->sets[a->nsets++] = argv[++i];
        } else if (strcmp(s, "--budget") == 0) {
            if (cli_number("run", s, i + 1 < argc ? argv[++i] : NULL, 1e3, 1e12, &v)) return EXIT_INPUT;
            a->opts.budget = (long)v;
        } else if (strcmp(s, "--mem-mb") == 0) {
            if (cli_number("run", s, i + 1 < argc ? argv[++i] : NULL, 1, 65536, &v)) return EXIT_INPUT;
            a->opts.mem_cap = (size_t)v << 20;
        } else if (strcmp(s, "--step-ms") == 0) {
            if (cli_number("run", s, i + 1 < argc ? argv[++i] : NULL, 0, 1e6, &v)) return EXIT_INPUT;
            a->opts.step_limit_s = v * 1e-3;
        } else if (strcmp(s, "--max-cpu") == 0) {
            if (cli_number("run", s, i + 1 < argc ? argv[++i] : NULL, 0, 1e9, &v)) return EXIT_INPUT;
            a->opts.max_cpu_s = v;
        } else if (strcmp(s, "--max-sim") == 0) {
            if (cli_number("run", s, i + 1 < argc ? argv[++i] : NULL, 0, 1e12, &v)) return EXIT_INPUT;
            a->opts.max_sim_s = v;
        } else if (s[0] == '-') {
            return cli_fail("run", "unknown option \"%s\"%s", s,
                            strcmp(s, "--set") == 0 || strcmp(s, "--csv") == 0 || strcmp(s, "--plot") == 0
                                ? " without a value" : "");
        } else if (!a->scenario) {
            a->scenario = s;
        } else {
            return cli_fail("run", "one scenario at a time (got \"%s\" and \"%s\")", a->scenario, s);
        }
    }
    if (!a->scenario) return cli_fail("run", "which scenario? e.g. cablab run scenarios/paper_class_a.lua");
    char err[256];
    if (a->plot && plot_check_path(a->plot, err, sizeof err)) return cli_fail("run", "%s", err);
    if (a->every && !a->csv) return cli_fail("run", "--every thins the --csv rows: give --csv too");
    if (a->csv && strcmp(a->csv, "-") == 0) a->opts.print = print_stderr;   /* stdout is the series */
    return 0;
}

static void csv_header(FILE *f, Sim *sim)
{
    static const char *const cols[] = { "heave", "pitch", "roll", "f1", "f2", "f3", "f4" };
    fputs("t,q1,q2,q3,q4", f);
    for (int i = 0; i < sim_nlanes(sim); i++)
        for (size_t c = 0; c < sizeof cols / sizeof cols[0]; c++) csv_put_name(f, sim_lane(sim, i)->ctrl->name, cols[c]);
    fputc('\n', f);
}

/* Where each step goes: the CSV (every `every` steps) and the plot's trace. */
typedef struct Rows {
    FILE *csv;
    long every, step;
    PlotTrace *trace;
} Rows;

/* The points of a time trace in the figure: more than its width in pixels
 * shows no more, fewer loses the shape of a 3 Hz oscillation over 30 s. */
#define PLOT_TRACE_POINTS 6000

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

/* One run: load, simulate, report; w (may be NULL) is given every file the
 * load read.  Returns the exit status. */
static int run_once(const RunArgs *a, Watch *w)
{
    Run *run = NULL;
    AFile af;
    FILE *csv = NULL;
    char err[512];
    int rc = run_open(&run, a->scenario, &a->opts, a->sets, a->nsets, err, sizeof err);
    if (w) {
        watch_clear(w);
        watch_add(w, a->scenario);
        for (int i = 1; run && i < run_nfiles(run); i++) watch_add(w, run_file(run, i));
    }
    if (rc) {
        fprintf(stderr, "cablab run: %s\n", err);
        goto done;
    }
    Sim *sim = run_sim(run);
    if (!sim && (a->json || a->csv)) {
        /* a program has done its own work by now; what it printed went to
         * stderr under --json, so stdout holds no half document */
        fprintf(stderr, "cablab run: %s is a program (it runs cablab.run itself): --json and --csv apply to a "
                "scenario table; a program prints its own results\n", a->scenario);
        rc = EXIT_INPUT;
        goto done;
    }
    if (!sim) goto done;     /* a program: it did its own work */
    if (a->csv && !(csv = afile_open(&af, a->csv, err, sizeof err))) {
        fprintf(stderr, "cablab run: %s\n", err);
        rc = EXIT_INPUT;
        goto done;
    }
    if (csv) csv_header(csv, sim);
    const Scenario *scn = sim_scenario(sim);
    PlotTrace trace;
    plot_trace_init(&trace, (int)(scn->duration / scn->dt / PLOT_TRACE_POINTS) + 1, 0);
    Rows sink = { csv, a->every ? a->every : 1, 0, a->plot ? &trace : NULL };
    rc = run_to_end(run, csv || a->plot ? rows : NULL, &sink);
    const char *stopped = rc == EXIT_SIM || rc == EXIT_SCRIPT ? sim_error(sim) : NULL;
    if (stopped) fprintf(stderr, "cablab run: %s\n", stopped);
    if (rc == EXIT_INPUT && a->csv) fprintf(stderr, "cablab run: %s: write error, the run stopped\n", a->csv);
    else if (rc == EXIT_INPUT) fprintf(stderr, "cablab run: out of memory recording the plot\n");
    if (csv && rc == EXIT_INPUT) afile_abort(&af);
    else if (csv && afile_commit(&af, err, sizeof err)) {
        fprintf(stderr, "cablab run: %s\n", err);
        if (!rc) rc = EXIT_INPUT;
    }
    /* with --csv - the series has stdout, so the report goes to stderr */
    FILE *out = a->csv && strcmp(a->csv, "-") == 0 ? stderr : stdout;
    ReportSets sets = { a->sets, a->nsets };
    if (a->json) report_json(out, sim, stopped, sets);
    else report_table(out, sim, sets);
    fflush(out);
    if (report_faults(stderr, sim) && !rc) rc = EXIT_SCRIPT;
    if (a->plot && rc != EXIT_INPUT && plot_run(a->plot, sim, &trace, err, sizeof err)) {
        fprintf(stderr, "cablab run: %s\n", err);
        if (!rc) rc = EXIT_INPUT;
    }
    plot_trace_free(&trace);
done:
    run_free(run);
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

int cmd_run(int argc, char **argv)
{
    RunArgs a;
    int rc = parse(argc, argv, &a);
    if (rc) return rc < 0 ? EXIT_OK : rc;
    afile_install_signal_cleanup();
    return a.watch ? run_watch(&a) : run_once(&a, NULL);
}
