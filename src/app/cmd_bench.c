/*
 * cmd_bench.c -- `cablab bench`: the performance figures, against their targets, on this
 * machine, measured, not assumed.
 *
 *   model steps per second   one passive truck, RK4 at dt
 *   model, old path          the same truck with the work the step did
 *                            before the element forces were shared (the
 *                            metrics' and the next sensors' passes over
 *                            the elements, a sensor view for the passive
 *                            lane) done again after each step, against the
 *                            shipped step in the same rounds, CPU time; and
 *                            that work timed alone, whose share of the old
 *                            step predicts the ratio
 *   real-time factor         simulated / wall time, one controller per run
 *   MPC QP                   median, 99th percentile and max warm solve
 *                            time (wall time), iterations, from an MPC run
 *   MPC step by horizon      median and 99th percentile of a whole MPC
 *                            sample and of its QP, N = 10, 20, 40, 80, a
 *                            move a step
 *   MPC old path             the step median and mean as shipped against the
 *                            old path (mpc.fast=false, every re-solve
 *                            linearised, a move a step), in the same run,
 *                            and the fast loops alone
 *   four controllers, 60 s   passive, pid, fuzzy_pid, mpc in lockstep
 *   isolation                a Lua skyhook alone and the whole scenario,
 *                            untrusted in a contained process (contain.h)
 *                            against --trust in this one: the ratio
 *   resident memory          peak RSS of this process
 */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>
#include <unistd.h>

#include "builtin.h"
#include "cli.h"
#include "contain.h"
#include "element.h"
#include "json.h"
#include "model.h"
#include "mpc.h"
#include "report.h"
#include "run.h"

#define BENCH_RUN_S 10.0          /* simulated seconds per controller */
#define FOUR_RUN_S 60.0
#define TARGET_QP_MEDIAN_US 12.0      /* at the paper scenarios' N = 15 */
#define TARGET_QP_P99_US 100.0
#define TARGET_QP_MAX_US 500.0
#define TARGET_STEP_MEDIAN_US 150.0   /* a whole MPC sample at N = 20 */
#define SWEEP_RUN_S 5.0               /* simulated seconds per horizon of the sweep */
/* The old path against today's: rounds of runs in turn, so that a
 * neighbour's load on a shared machine falls on each; the median round. */
#define FAST_ROUNDS 3
#define TARGET_FAST_RATIO 2.0
#define TARGET_FOUR_S 2.0
#define TARGET_RSS_MB 50.0
/* The model's old path against today's: rounds of a passive run each, long
 * enough (100 000 steps) that a round is tenths of a second of CPU. */
#define MODEL_ROUNDS 5
#define MODEL_RUN_S 100.0
#define MODEL_REPEAT_CALLS 200000     /* timings of the repeated work alone */
#define COST_PLUGIN "plugins/skyhook.lua"
#define COST_PLUGIN_S 60.0            /* simulated seconds of the plugin alone */
#define COST_REPEATS 3                /* runs of each kind; the median is kept */
#define TARGET_COST_RATIO 1.10        /* a whole run contained, against --trust */

static const char usage[] =
    "usage: cablab bench [--json] [--scenario FILE --trust]\n"
    "\n"
    "Measures on this machine: model steps per second (and against the old path,\n"
    "which evaluated the element forces three times a step), the real-time\n"
    "factor of each controller of the scenario (default scenarios/paper_class_a.lua),\n"
    "the MPC's QP solve time (median, 99th percentile and max of the warm-started\n"
    "solves, wall time) and iterations, the time of a whole MPC sample and of\n"
    "its QP at horizons 10, 20, 40 and 80 (a move a step), the sample as shipped\n"
    "against the MPC's old path (mpc.fast=false mpc.relinearise=1 mpc.moves=0) and\n"
    "their ratio, a 60 s run of passive, pid, fuzzy_pid and mpc together, the\n"
    "cost of running scripts contained (the Lua skyhook alone, then the whole\n"
    "scenario, in a sandboxed process against --trust in this one), and the peak\n"
    "resident memory, each against its target.\n"
    "\n"
    "  --json          one JSON document: {\"qp\": {\"median_us\", \"max_us\",\n"
    "                  \"iterations_mean\", ...}, \"controllers\": [{\"controller\",\n"
    "                  \"realtime_factor\", \"step_us_mean\"}], \"four_controller_60s_s\", ...}\n"
    "  --scenario F    the scenario whose road, truck and gains are used (default\n"
    "                  the shipped paper class A scenario)\n"
    "  --trust         needed with --scenario: the timings run the file's scripts\n"
    "                  in this process, outside the contained one\n"
    "  -h, --help      this text\n";

static double wall_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

typedef struct Result {
    char name[64];
    double rtf, step_us;
} Result;

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median(double *v, int n)
{
    qsort(v, (size_t)n, sizeof *v, cmp_double);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

static const int sweep_horizons[] = { 10, 20, 40, 80 };

/* The MPC's step on its old path and on today's, medians over the rounds:
 * old is mpc.fast=false with every re-solve linearised (mpc.relinearise=1),
 * loops the fast loops alone (relinearise=1), and the shipped path the
 * scenario's own settings, which share a linearisation between re-solves. */
typedef struct FastPath {
    double old_step_us, loops_step_us, step_us;   /* step medians */
    double old_mean_us, mean_us;                  /* step means: a shared linearisation makes the
                                                   * samples of a model step unequal */
    double old_qp_us, qp_us, qp_p99_us, ratio, mean_ratio;
} FastPath;
#define NSWEEP (int)(sizeof sweep_horizons / sizeof *sweep_horizons)

/* The passive truck's step as shipped and on the old path, CPU time. */
typedef struct ModelPath {
    double step_ns, old_step_ns;   /* a lane-step, medians over the rounds */
    double repeat_ns;              /* the old path's repeated work alone */
    double ratio;                  /* median of old / shipped over the rounds */
    double share;                  /* repeat_ns / old_step_ns */
    double predicted;              /* the ratio that share predicts, 1 / (1 - share) */
} ModelPath;

/* ModelPath's JSON object ("model_path"): its fields as named there. */
static const struct {
    const char *key;
    size_t off;
} model_path_json[] = {
    { "step_ns", offsetof(ModelPath, step_ns) },        { "old_step_ns", offsetof(ModelPath, old_step_ns) },
    { "repeat_ns", offsetof(ModelPath, repeat_ns) },    { "steps_ratio", offsetof(ModelPath, ratio) },
    { "repeat_share", offsetof(ModelPath, share) },     { "predicted_ratio", offsetof(ModelPath, predicted) },
};

/* Runs the scenario for `seconds` with the given controllers; wall time out. */
static int timed_run(Run *r, const char *const *names, int n, double seconds, double *wall, char *err,
                     size_t errlen)
{
    Scenario *scn = run_scenario(r);
    if (isatty(STDERR_FILENO))
        fprintf(stderr, "\rcablab bench: %g s of %s%s          ", seconds, names[0], n > 1 ? " and the others" : "");
    scn->ncontrollers = 0;
    scn->duration = seconds;
    for (int i = 0; i < n; i++)
        if (scenario_add_controller(scn, names[i], err, errlen)) return EXIT_INPUT;
    int rc = run_rebuild(r, err, errlen);
    if (rc) return rc;
    double t0 = wall_s();
    rc = run_to_end(r, NULL, NULL);
    *wall = wall_s() - t0;
    if (rc) snprintf(err, errlen, "%s", sim_error(run_sim(r)));
    return rc;
}

/* CPU time of this thread [s]: a neighbour's load on a shared machine
 * does not count, as the wall time would. */
static double thread_cpu_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* What keeps the repeated work from being optimised away. */
static volatile double model_sink;

/* The work each lane-step did on the old path beyond today's, on lane 0:
 * the metrics' pass over the element deflections, and the next step's
 * sensor view (which passive got too) with its two passes (travel, rate)
 * and four mount dampers.  Today all of it reads Lane.forces, which the
 * step's one model_deriv filled. */
static int old_path_row(void *ud, Sim *sim)
{
    (void)ud;
    const Model *m = sim_model(sim);
    const Lane *l = sim_lane(sim, 0);
    static const double no_road[NWHEEL];
    double defl[NELEM], rate[NELEM], sum = 0;
    Sensors s;
    sim_sensors(sim, l, &s);
    model_deflections(m, l->x, s.road, defl);           /* feed_metrics */
    sum += defl[E_MOUNT];
    model_deflections(m, l->x, s.road, defl);           /* sim_sensors: travel */
    model_deflections(m, l->x + NQ, no_road, rate);     /* sim_sensors: rate */
    for (int i = 0; i < NMOUNT; i++) sum += defl[E_MOUNT + i] + damper_force(&m->damper[E_MOUNT + i], rate[E_MOUNT + i]);
    model_sink = sum + s.band_hi[0];
    return 0;
}

/* The shipped path's row: a call that does nothing, so that both paths
 * pay for the call of a row. */
static int shipped_row(void *ud, Sim *sim)
{
    (void)ud;
    (void)sim;
    return 0;
}

/* The passive truck on both paths, MODEL_ROUNDS rounds in turn, then the
 * repeated work alone on the last state. */
static int model_path(Run *r, ModelPath *mp, char *err, size_t errlen)
{
    const char *passive[] = { "passive" };
    RunRow rows[2] = { shipped_row, old_path_row };
    double ns[2][MODEL_ROUNDS], ratio[MODEL_ROUNDS];
    Scenario *scn = run_scenario(r);
    double steps = MODEL_RUN_S / scn->dt;
    for (int k = 0; k < 2 * MODEL_ROUNDS; k++) {
        int old = k % 2, rc;
        if (isatty(STDERR_FILENO))
            fprintf(stderr, "\rcablab bench: %g s of passive, the %s path          ", MODEL_RUN_S, old ? "old" : "shipped");
        scn->ncontrollers = 0;
        scn->duration = MODEL_RUN_S;
        if (scenario_add_controller(scn, passive[0], err, errlen)) return EXIT_INPUT;
        if ((rc = run_rebuild(r, err, errlen))) return rc;
        run_set_progress(r, 0);
        double t0 = thread_cpu_s();
        rc = run_to_end(r, rows[old], NULL);
        ns[old][k / 2] = (thread_cpu_s() - t0) / steps * 1e9;
        run_set_progress(r, 1);
        if (rc) return snprintf(err, errlen, "%s", sim_error(run_sim(r))), rc;
        if (old) ratio[k / 2] = ns[1][k / 2] / ns[0][k / 2];
    }
    double t0 = thread_cpu_s();
    for (int i = 0; i < MODEL_REPEAT_CALLS; i++) old_path_row(NULL, run_sim(r));
    mp->repeat_ns = (thread_cpu_s() - t0) / MODEL_REPEAT_CALLS * 1e9;
    mp->step_ns = median(ns[0], MODEL_ROUNDS);
    mp->old_step_ns = median(ns[1], MODEL_ROUNDS);
    mp->ratio = median(ratio, MODEL_ROUNDS);
    mp->share = mp->repeat_ns / mp->old_step_ns;
    mp->predicted = 1.0 / (1.0 - mp->share);
    return 0;
}

/* The variants of FastPath, in the order each round runs them. */
enum { FP_OLD, FP_LOOPS, FP_SHIPPED, FP_N };

/* Runs the MPC alone FAST_ROUNDS times on each variant in turn, so that a
 * neighbour's load falls on all; puts the scenario's own mpc.fast and
 * mpc.relinearise back. */
static int fast_path(Run *r, const MpcCfg *mpc, FastPath *fp, char *err, size_t errlen)
{
    const char *only_mpc[] = { "mpc" };
    double med[FP_N][FAST_ROUNDS], mean[FP_N][FAST_ROUNDS], qp[2][FAST_ROUNDS], ratio[2][FAST_ROUNDS], wall;
    char shipped[3][48];
    snprintf(shipped[0], sizeof shipped[0], "mpc.fast=%s", mpc->fast ? "true" : "false");
    snprintf(shipped[1], sizeof shipped[1], "mpc.relinearise=%d", mpc->relinearise);
    snprintf(shipped[2], sizeof shipped[2], "mpc.moves=%d", mpc->moves);
    /* the old path: the plain loops, every re-solve linearised, a move a step */
    const char *sets[FP_N][3] = { { "mpc.fast=false", "mpc.relinearise=1", "mpc.moves=0" },
                                  { "mpc.fast=true", "mpc.relinearise=1", "mpc.moves=0" },
                                  { shipped[0], shipped[1], shipped[2] } };
    for (int k = 0; k < FP_N * FAST_ROUNDS; k++) {
        int v = k % FP_N, round = k / FP_N, rc;
        MpcStats st;
        for (int i = 0; i < 3; i++)
            if (scenario_set_text(run_scenario(r), sets[v][i], err, errlen)) return EXIT_INPUT;
        if ((rc = timed_run(r, only_mpc, 1, SWEEP_RUN_S, &wall, err, errlen))) return rc;
        mpc_stats(sim_lane(run_sim(r), 0)->ctrl, &st);
        med[v][round] = st.step_us_median;
        mean[v][round] = st.step_us_mean;
        if (v == FP_OLD) qp[0][round] = st.us_median;
        if (v == FP_SHIPPED) {
            qp[1][round] = st.us_median;
            fp->qp_p99_us = fmax(fp->qp_p99_us, st.us_p99);
            ratio[0][round] = med[FP_OLD][round] / st.step_us_median;
            ratio[1][round] = mean[FP_OLD][round] / st.step_us_mean;
        }
    }
    fp->old_step_us = median(med[FP_OLD], FAST_ROUNDS);
    fp->loops_step_us = median(med[FP_LOOPS], FAST_ROUNDS);
    fp->step_us = median(med[FP_SHIPPED], FAST_ROUNDS);
    fp->old_mean_us = median(mean[FP_OLD], FAST_ROUNDS);
    fp->mean_us = median(mean[FP_SHIPPED], FAST_ROUNDS);
    fp->old_qp_us = median(qp[0], FAST_ROUNDS);
    fp->qp_us = median(qp[1], FAST_ROUNDS);
    fp->ratio = median(ratio[0], FAST_ROUNDS);
    fp->mean_ratio = median(ratio[1], FAST_ROUNDS);
    return 0;
}

/* The lane whose controller reports its own figures (the MPC), or -1. */
static int qp_lane(Sim *sim)
{
    for (int i = 0; i < sim_nlanes(sim); i++)
        if (sim_lane(sim, i)->ctrl->ops->emit) return i;
    return -1;
}

/* ---- what the isolation costs ---------------------------------------- */

/* One run of the cost figure: the scenario as it is, or with ctrl alone
 * for `seconds`. */
typedef struct CostRun {
    const char *scenario, *ctrl;
    double seconds;
    ScriptOpts opts;
} CostRun;

static int cost_body(void *ud, void *reply)
{
    CostRun *c = ud;
    Run *r = NULL;
    char err[512];
    (void)reply;
    int rc = run_open(&r, c->scenario, &c->opts, NULL, 0, err, sizeof err);
    if (!rc && !run_sim(r)) rc = EXIT_INPUT;
    if (!rc && c->ctrl) {
        Scenario *s = run_scenario(r);
        s->ncontrollers = 0;
        s->duration = c->seconds;
        rc = scenario_add_controller(s, c->ctrl, err, sizeof err) ? EXIT_INPUT : run_rebuild(r, err, sizeof err);
    }
    if (!rc) {
        run_set_progress(r, 0);
        rc = run_to_end(r, NULL, NULL);
    }
    run_free(r);
    return rc;
}

/* CPU time [s] of this process and of its children that have ended. */
static double cpu_used_s(void)
{
    struct rusage self, kids;
    getrusage(RUSAGE_SELF, &self);
    getrusage(RUSAGE_CHILDREN, &kids);
    const struct timeval *tv[] = { &self.ru_utime, &self.ru_stime, &kids.ru_utime, &kids.ru_stime };
    double s = 0;
    for (int i = 0; i < 4; i++) s += (double)tv[i]->tv_sec + 1e-6 * (double)tv[i]->tv_usec;
    return s;
}

/* Seconds of CPU time (this process and the children it waited for) a run
 * took: on a shared machine the wall time measures the neighbours. */
typedef struct CostTime {
    double trusted, contained;
} CostTime;

/* The median CPU time of the run with --trust in this process and without
 * it in a contained one (the supervisor's time included), taken in turns
 * so that the state of the machine falls on both alike. */
static int cost_of(CostRun *c, CostTime *out, char *err, size_t errlen)
{
    double t[COST_REPEATS], u[COST_REPEATS];
    ContainLimits lim = { c->opts.max_cpu_s, c->opts.mem_cap };
    for (int k = 0; k < COST_REPEATS; k++) {
        ContainEnd end;
        c->opts.trust = 1;
        double t0 = cpu_used_s();
        int rc = cost_body(c, NULL);
        t[k] = cpu_used_s() - t0;
        c->opts.trust = 0;
        fflush(stdout);
        t0 = cpu_used_s();
        if (!rc && contain_run(&lim, cost_body, c, NULL, 0, &end)) rc = EXIT_SCRIPT;
        u[k] = cpu_used_s() - t0;
        if (!rc) rc = end.status;
        if (rc) return snprintf(err, errlen, "%s: the cost runs failed (status %d)", c->scenario, rc), rc;
    }
    out->trusted = median(t, COST_REPEATS);
    out->contained = median(u, COST_REPEATS);
    return 0;
}

typedef struct BenchArgs {
    const char *scenario;
    int json, trust;
} BenchArgs;

static const CliOpt options[] = {
    { "--json", CLI_FLAG, .off = offsetof(BenchArgs, json) },
    { "--scenario", CLI_STR, .off = offsetof(BenchArgs, scenario) },
    { "--trust", CLI_FLAG, .off = offsetof(BenchArgs, trust) },
    { .kind = CLI_END },
};

int cmd_bench(int argc, char **argv)
{
    BenchArgs a = { .scenario = run_default_scenario() };
    int rc, nres = 0;
    char err[512];
    Run *run = NULL;
    ScriptOpts opts;
    Result res[SCENARIO_MAX_CTRL];
    MpcStats qp = { 0 }, sweep[NSWEEP];
    FastPath fp = { 0 };
    ModelPath mp;
    double wall, four_s = 0, steps_per_s = 0;

    if ((rc = cli_parse("bench", usage, options, argc, argv, &a))) return rc == CLI_HELPED ? EXIT_OK : rc;
    /* the timings run the scenario's scripts in this process: the shipped
     * scenario is the program's own, another file must be trusted */
    if (a.scenario != run_default_scenario() && !a.trust)
        return cli_fail("bench", "--scenario %s: bench runs its scripts in its own process, uncontained; "
                        "give --trust too if you trust the file", a.scenario);
    const char *scenario = a.scenario;
    script_opts_default(&opts);
    if ((rc = run_open(&run, scenario, &opts, NULL, 0, err, sizeof err))) goto fail;
    if (!run_sim(run)) {
        snprintf(err, sizeof err, "%s is a program, not a scenario table", scenario);
        rc = EXIT_INPUT;
        goto fail;
    }
    Scenario listed = *run_scenario(run);
    const MpcCfg *mpc = scenario_ctrl_cfg(&listed, "mpc");
    run_scenario(run)->settle = 0;

    /* one passive truck: the cost of the model itself */
    const char *passive[] = { "passive" };
    if ((rc = timed_run(run, passive, 1, BENCH_RUN_S, &wall, err, sizeof err))) goto fail;
    steps_per_s = BENCH_RUN_S / listed.dt / wall;
    if ((rc = model_path(run, &mp, err, sizeof err))) goto fail;

    for (int i = 0; i < listed.ncontrollers; i++) {
        const char *name[] = { listed.controllers[i] };
        MetricsResult mr;
        if ((rc = timed_run(run, name, 1, BENCH_RUN_S, &wall, err, sizeof err))) goto fail;
        Lane *l = sim_lane(run_sim(run), 0);
        metrics_result(&l->metrics, &mr);
        snprintf(res[nres].name, sizeof res[nres].name, "%s", l->ctrl->name);
        res[nres].rtf = BENCH_RUN_S / wall;
        res[nres++].step_us = mr.step_us_mean;
    }
    /* how a sample's cost grows with the horizon, the MPC alone with a
     * move a step; the scenario's other settings (ts, preview, gains) stay */
    const char *only_mpc[] = { "mpc" };
    for (int k = 0; k <= NSWEEP && mpc; k++) {
        /* the last pass puts the scenario's own horizon and moves back */
        char set[64], moves[64];
        snprintf(set, sizeof set, "mpc.horizon=%d", k < NSWEEP ? sweep_horizons[k] : mpc->horizon);
        snprintf(moves, sizeof moves, "mpc.moves=%d", k < NSWEEP ? 0 : mpc->moves);
        if (scenario_set_text(run_scenario(run), set, err, sizeof err) ||
            scenario_set_text(run_scenario(run), moves, err, sizeof err)) {
            rc = EXIT_INPUT;
            goto fail;
        }
        if (k == NSWEEP) break;
        if ((rc = timed_run(run, only_mpc, 1, SWEEP_RUN_S, &wall, err, sizeof err))) goto fail;
        mpc_stats(sim_lane(run_sim(run), 0)->ctrl, &sweep[k]);
    }
    if (mpc && (rc = fast_path(run, mpc, &fp, err, sizeof err))) goto fail;
    /* every built-in together; the QP figures are those of its MPC */
    const char *all[BUILTIN_MAX];
    int nall = 0;
    for (const Builtin *b = builtin_ctrls; b->name; b++) all[nall++] = b->name;
    if ((rc = timed_run(run, all, nall, FOUR_RUN_S, &four_s, err, sizeof err))) goto fail;
    Sim *sim = run_sim(run);
    int q = qp_lane(sim);
    if (q >= 0) mpc_stats(sim_lane(sim, q)->ctrl, &qp);

    /* the isolation: a Lua plugin alone, then the whole scenario */
    if (isatty(STDERR_FILENO)) fprintf(stderr, "\r%70s\rcablab bench: the cost of isolation", "");
    CostRun plug = { scenario, COST_PLUGIN, COST_PLUGIN_S, opts }, whole = { scenario, NULL, 0, opts };
    CostTime pc, wc;
    if ((rc = cost_of(&plug, &pc, err, sizeof err)) || (rc = cost_of(&whole, &wc, err, sizeof err))) goto fail;
    double plug_step_us = (pc.contained - pc.trusted) / (COST_PLUGIN_S / listed.dt) * 1e6;

    if (isatty(STDERR_FILENO)) fprintf(stderr, "\r%70s\r", "");
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    double rss_mb = (double)ru.ru_maxrss / 1024.0;

    if (a.json) {
        Json j;
        Emit e;
        json_init(&j, stdout);
        report_json_emit(&e, &j);
        json_object(&j);
        json_kstr(&j, "cablab", CABLAB_VERSION);
        json_kstr(&j, "scenario", scenario);
        json_knum(&j, "model_steps_per_s", steps_per_s);
        json_key(&j, "model_path");
        json_object(&j);
        for (size_t i = 0; i < sizeof model_path_json / sizeof *model_path_json; i++)
            json_knum(&j, model_path_json[i].key, *(const double *)((const char *)&mp + model_path_json[i].off));
        json_end(&j);
        if (q >= 0) sim_lane(sim, q)->ctrl->ops->emit(sim_lane(sim, q)->ctrl, &e);
        json_key(&j, "controllers");
        json_array(&j);
        for (int i = 0; i < nres; i++) {
            json_object(&j);
            json_kstr(&j, "controller", res[i].name);
            json_knum(&j, "realtime_factor", res[i].rtf);
            json_knum(&j, "step_us_mean", res[i].step_us);
            json_end(&j);
        }
        json_end(&j);
        json_key(&j, "horizons");
        json_array(&j);
        for (int k = 0; k < NSWEEP && mpc; k++) {
            json_object(&j);
            json_knum(&j, "horizon", sweep_horizons[k]);
            json_knum(&j, "step_median_us", sweep[k].step_us_median);
            json_knum(&j, "step_p99_us", sweep[k].step_us_p99);
            json_knum(&j, "qp_median_us", sweep[k].us_median);
            json_knum(&j, "qp_p99_us", sweep[k].us_p99);
            json_end(&j);
        }
        json_end(&j);
        if (mpc) {
            json_key(&j, "fast_path");
            json_object(&j);
            json_knum(&j, "old_step_median_us", fp.old_step_us);
            json_knum(&j, "loops_step_median_us", fp.loops_step_us);
            json_knum(&j, "step_median_us", fp.step_us);
            json_knum(&j, "old_step_mean_us", fp.old_mean_us);
            json_knum(&j, "step_mean_us", fp.mean_us);
            json_knum(&j, "old_qp_median_us", fp.old_qp_us);
            json_knum(&j, "qp_median_us", fp.qp_us);
            json_knum(&j, "qp_p99_us", fp.qp_p99_us);
            json_knum(&j, "step_ratio", fp.ratio);
            json_knum(&j, "step_mean_ratio", fp.mean_ratio);
            json_end(&j);
        }
        json_knum(&j, "four_controller_60s_s", four_s);
        json_key(&j, "isolation");
        json_object(&j);
        json_knum(&j, "plugin_trusted_cpu_s", pc.trusted);
        json_knum(&j, "plugin_contained_cpu_s", pc.contained);
        json_knum(&j, "plugin_ratio", pc.contained / pc.trusted);
        json_knum(&j, "plugin_step_us", plug_step_us);
        json_knum(&j, "run_trusted_cpu_s", wc.trusted);
        json_knum(&j, "run_contained_cpu_s", wc.contained);
        json_knum(&j, "run_ratio", wc.contained / wc.trusted);
        json_end(&j);
        json_knum(&j, "rss_mb", rss_mb);
        json_key(&j, "targets");
        json_object(&j);
        json_knum(&j, "qp_median_us", TARGET_QP_MEDIAN_US);
        json_knum(&j, "qp_p99_us", TARGET_QP_P99_US);
        json_knum(&j, "qp_max_us", TARGET_QP_MAX_US);
        json_knum(&j, "step_median_us", TARGET_STEP_MEDIAN_US);
        json_knum(&j, "fast_step_ratio", TARGET_FAST_RATIO);
        json_knum(&j, "four_controller_60s_s", TARGET_FOUR_S);
        json_knum(&j, "run_ratio", TARGET_COST_RATIO);
        json_knum(&j, "rss_mb", TARGET_RSS_MB);
        json_end(&j);
        json_end(&j);
        fputc('\n', stdout);
    } else {
        printf("cablab bench on %s\n\n", scenario);
        printf("model                    %.0f steps/s (dt %g s: x%.0f real time)\n", steps_per_s, listed.dt,
               steps_per_s * listed.dt);
        printf("model, old path          %.0f ns a lane-step shipped, %.0f ns with the old path's repeated\n"
               "                         evaluations (the metrics' and the next sensors' passes over the\n"
               "                         elements, a sensor view for passive), CPU time: steps/s x%.3f;\n"
               "                         that work alone %.0f ns, %.1f %% of the old step: predicts x%.3f\n",
               mp.step_ns, mp.old_step_ns, mp.ratio, mp.repeat_ns, 100 * mp.share, mp.predicted);
        for (int i = 0; i < nres; i++)
            printf("%-24s x%-8.1f real time, %.2f us per step\n", res[i].name, res[i].rtf, res[i].step_us);
        printf("MPC QP (N = %d, %d vars) median %.1f us (target < %.0f), 99th percentile %.1f us (target < %.0f),\n"
               "                         max %.1f us (target < %.0f), %.1f iterations, %ld solves,\n"
               "                         %ld capped, %ld fallbacks, cold start %.0f us\n",
               mpc->horizon, 4 * (mpc->moves ? mpc->moves : mpc->horizon) + 8, qp.us_median, TARGET_QP_MEDIAN_US, qp.us_p99, TARGET_QP_P99_US,
               qp.us_max, TARGET_QP_MAX_US, qp.iterations_mean, qp.solves, qp.capped, qp.fallbacks, qp.cold_us_max);
        printf("MPC step (whole sample)  median %.1f us (target < %.0f at N = 20), 99th percentile %.1f us\n",
               qp.step_us_median, TARGET_STEP_MEDIAN_US, qp.step_us_p99);
        for (int k = 0; k < NSWEEP && mpc; k++)
            printf("  N = %-3d alone, %g s    step median %.1f us, p99 %.1f us; QP median %.1f us, p99 %.1f us\n",
                   sweep_horizons[k], SWEEP_RUN_S, sweep[k].step_us_median, sweep[k].step_us_p99, sweep[k].us_median,
                   sweep[k].us_p99);
        if (mpc)
            printf("MPC speed-up, N = %-3d   step median %.1f us shipped against %.1f us on the old path (mpc.fast=false,\n"
                   "                         mpc.relinearise=1, mpc.moves=0): x%.2f (target >= %.0f); the fast loops\n"
                   "                         alone %.1f us;\n"
                   "                         step mean %.1f us against %.1f us: x%.2f; QP median %.1f us against %.1f us,\n"
                   "                         QP p99 %.1f us (target < %.0f)\n",
                   mpc->horizon, fp.step_us, fp.old_step_us, fp.ratio, TARGET_FAST_RATIO, fp.loops_step_us,
                   fp.mean_us, fp.old_mean_us, fp.mean_ratio, fp.qp_us, fp.old_qp_us, fp.qp_p99_us, TARGET_QP_P99_US);
        printf("four controllers, 60 s   %.2f s (target < %.0f s)\n", four_s, TARGET_FOUR_S);
        printf("isolation, %s alone   CPU %.3f s contained, %.3f s with --trust over %g s: x%.3f, "
               "%+.2f us per step\n", COST_PLUGIN, pc.contained, pc.trusted, COST_PLUGIN_S,
               pc.contained / pc.trusted, plug_step_us);
        printf("isolation, whole run     CPU %.3f s contained, %.3f s with --trust: x%.3f (target < x%.2f)\n",
               wc.contained, wc.trusted, wc.contained / wc.trusted, TARGET_COST_RATIO);
        printf("peak resident memory     %.1f MB (target < %.0f MB)\n", rss_mb, TARGET_RSS_MB);
    }
    run_free(run);
    return EXIT_OK;
fail:
    fprintf(stderr, "cablab bench: %s\n", err);
    run_free(run);
    return rc ? rc : EXIT_INPUT;
}
