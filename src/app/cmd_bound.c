/*
 * cmd_bound.c -- `cablab bound`: the lane "bound" (boundlane.h) with its
 * own options, reported as `run` reports a scenario.
 */
#include <stdio.h>
#include <string.h>

#include "bound.h"
#include "boundlane.h"
#include "cli.h"
#include "guarded.h"
#include "plot.h"
#include "report.h"
#include "run.h"

#define MAX_SETS 64

static const char usage[] =
    "usage: cablab bound SCENARIO [--window T0:T1] [--iso] [--json] [--plot FILE]\n"
    "                    [--axes AXIS[,AXIS]...] [--grid MS] [--iterations N]\n"
    "                    [--starts N] [--below NAME[,NAME]... [--margin PCT]]\n"
    "                    [--set KEY=VALUE]... [--trust]\n"
    "\n"
    "The clairvoyant semi-active optimum on the scenario's road: the damper\n"
    "schedule that minimises the ride objective of `cablab tune` (the mean over\n"
    "cab heave, pitch and roll of rms / rms_passive) with the whole road known in\n"
    "advance and every damper inside its band [soft, hard] x passive at every\n"
    "instant.  A nonlinear program in one multiplier of the passive force per mount\n"
    "and control interval (left and right tied on a road the same under both\n"
    "tracks), solved by Ipopt from the best controllers' schedules, then replayed\n"
    "in the simulation as the lane \"bound\".  Prints the run table with that\n"
    "lane and each controller's share of the possible reduction, (passive -\n"
    "controller) / (passive - bound), per axis.\n"
    "\n"
    "  --window T0:T1  count the objective from T0 to T1 seconds (the road is\n"
    "                  driven from 0, the schedule before T0 optimised too)\n"
    "  --iso           the ISO 2631 weighted figures (heave Wk, pitch and roll We)\n"
    "                  enter the objective too\n"
    "  --json          one JSON document, as run --json, the optimum one entry of\n"
    "                  \"results\" whose controller is \"bound\"\n"
    "  --plot FILE     the run figure with the bound's lane (.png, .svg or .pdf)\n"
    "  --axes A        the axes the objective counts, of heave, pitch and roll\n"
    "                  (default all three): --axes heave is the most any damper\n"
    "                  schedule can take off heave, whatever pitch and roll do\n"
    "  --grid MS       control interval in ms, a whole number of steps (default:\n"
    "                  one step, a request every step as the controllers make)\n"
    "  --iterations N  Ipopt iterations at most (default 300)\n"
    "  --starts N      start from the schedules of the best N controllers (default\n"
    "                  3, at most 8), each with a sixth of the iterations, the\n"
    "                  best then on to the cap\n"
    "  --below NAMES   a ceiling on every figure the objective counts: the lowest\n"
    "                  of these controllers' (e.g. skyhook,lqr) on this road, less\n"
    "                  --margin; says whether any schedule meets them all at once\n"
    "  --margin PCT    how far below them, in per cent (default 0)\n"
    "  --set K=V       override a scenario field, as in run\n"
    "  --trust         full Lua libraries for the scenario's scripts\n"
    "  -h, --help      this text\n"
    "\n"
    "exit status: 0 ok, 1 a simulation diverged, 2 bad input (an active or lagged\n"
    "actuator, a window outside the run), 3 a script error or limit.\n";

typedef struct BoundArgs {
    const char *scenario, *plot;
    int json, has_window;
    double t0, t1;
    BoundLaneCfg cfg;
    char *sets[MAX_SETS];
    int nsets;
    ScriptOpts opts;
} BoundArgs;

static int window_opt(const char *cmd, const CliOpt *opt, char *const *vals, void *at)
{
    BoundArgs *a = at;
    (void)opt;
    if (cli_window(cmd, "--window", vals[0], &a->t0, &a->t1)) return EXIT_INPUT;
    a->has_window = 1;
    return 0;
}

/* --axes heave,roll into the mask of the objective's axes. */
static int axes_opt(const char *cmd, const CliOpt *opt, char *const *vals, void *at)
{
    char err[256];
    (void)opt;
    if (bound_lane_axes(vals[0], &((BoundArgs *)at)->cfg.axes, err, sizeof err)) return cli_fail(cmd, "--axes %s", err);
    return 0;
}

static const CliOpt options[] = {
    { "scenario", CLI_STR, .off = offsetof(BoundArgs, scenario) },
    { "--axes", CLI_CALL, .call = axes_opt },
    { "--window", CLI_CALL, .call = window_opt },
    { "--iso", CLI_FLAG, .off = offsetof(BoundArgs, cfg.iso) },
    { "--json", CLI_FLAG, .off = offsetof(BoundArgs, json) },
    { "--plot", CLI_STR, .off = offsetof(BoundArgs, plot) },
    { "--grid", CLI_NUM, .off = offsetof(BoundArgs, cfg.grid_ms), .lo = 1e-3, .hi = 1e4 },
    { "--iterations", CLI_WHOLE, .off = offsetof(BoundArgs, cfg.max_iter), .lo = 0, .hi = 1e6 },
    { "--starts", CLI_WHOLE, .off = offsetof(BoundArgs, cfg.starts), .lo = 1, .hi = BOUND_LANE_MAX_STARTS },
    { "--below", CLI_STR, .off = offsetof(BoundArgs, cfg.below) },
    { "--margin", CLI_NUM, .off = offsetof(BoundArgs, cfg.margin), .lo = 0, .hi = 99 },
    { "--set", CLI_LIST, .off = offsetof(BoundArgs, sets), .max = MAX_SETS, .count = offsetof(BoundArgs, nsets) },
    { "--trust", CLI_FLAG, .off = offsetof(BoundArgs, opts.trust) },
    { .kind = CLI_END },
};

/* The command's work, contained (guarded_run): the figure goes to the Plot
 * the parent opened, and keep (the reply) says it was drawn. */
typedef struct BoundJob {
    const BoundArgs *a;
    Plot *plot;          /* --plot, NULL without */
} BoundJob;

static int bound_body(void *ud, void *reply)
{
    const BoundJob *job = ud;
    const BoundArgs *a = job->a;
    int *keep = reply;
    Run *run = NULL;
    BoundLane *bl = NULL;
    char err[512];
    int rc = run_open(&run, a->scenario, &a->opts, a->sets, a->nsets, err, sizeof err);
    if (rc) goto fail;
    if (!run_sim(run)) {
        snprintf(err, sizeof err, "%s is a program, not a scenario table: there is no road to bound", a->scenario);
        rc = EXIT_INPUT;
        goto fail;
    }
    if (a->has_window) {
        Scenario *scn = run_scenario(run);
        if (a->t1 > scn->duration + 0.5 * scn->dt) {
            snprintf(err, sizeof err, "--window %g:%g: the run lasts %g s", a->t0, a->t1, scn->duration);
            rc = EXIT_INPUT;
            goto fail;
        }
        scn->duration = a->t1;
        scn->settle = a->t0;
    }
    if ((rc = bound_lane_attach(run, &a->cfg, &bl, err, sizeof err))) goto fail;
    Sim *sim = run_sim(run);
    PlotTrace trace;
    const Scenario *scn = sim_scenario(sim);
    plot_trace_init(&trace, (int)(scn->duration / scn->dt / PLOT_TRACE_POINTS) + 1, 0, 0);
    rc = run_to_end(run, a->plot ? plot_trace_row : NULL, &trace);
    const char *stopped = rc == EXIT_SIM || rc == EXIT_SCRIPT ? sim_error(sim) : NULL;
    if (stopped) fprintf(stderr, "cablab bound: %s\n", stopped);
    ReportSets sets = { a->sets, a->nsets };
    if (a->json) {
        report_json(stdout, sim, stopped, sets);
    } else {
        report_table(stdout, sim, sets);
        bound_lane_print(stdout, bl);
    }
    if (report_faults(stderr, sim) && !rc) rc = EXIT_SCRIPT;
    char title[1024];
    PlotView view = { plot_title(title, sizeof title, scn->name, a->sets, a->nsets), scn->settle, 0, scn->duration };
    if (job->plot && !rc) plot_run_draw(job->plot, sim, &trace, &view), *keep = 1;
    plot_trace_free(&trace);
    bound_lane_free(bl);
    run_free(run);
    return rc;
fail:
    fprintf(stderr, "cablab bound: %s\n", err);
    run_free(run);
    return rc;
}

int cmd_bound(int argc, char **argv)
{
    BoundArgs a;
    BoundJob job = { .a = &a };
    char err[512];
    int keep = 0;
    memset(&a, 0, sizeof a);
    bound_lane_cfg_default(&a.cfg);
    script_opts_default(&a.opts);
    int rc = cli_parse("bound", usage, options, argc, argv, &a);
    if (rc) return rc == CLI_HELPED ? EXIT_OK : rc;
    if (!a.scenario) return cli_fail("bound", "which scenario? e.g. cablab bound scenarios/paper_class_a.lua");
    if (a.cfg.margin > 0 && !a.cfg.below) return cli_fail("bound", "--margin is how far below the controllers of --below: give --below too");
    if (a.plot && plot_check_path(a.plot, err, sizeof err)) return cli_fail("bound", "%s", err);
    if (a.json) a.opts.print = script_print_stderr;     /* stdout is the document */
    return guarded_run("bound", a.plot, &job.plot, &a.opts, bound_body, &job, &keep, sizeof keep, &keep);
}
