/*
 * cmd_lab.c -- `cablab lab N`: where a lab starts, and its answer key.
 *
 * A lab is a list of steps, each a question of the handout and the cablab
 * command that answers it.  `cablab lab N` prints the handout, the scenario
 * and the first commands; `--answers` runs every step in this process,
 * through the same command functions a user calls, and prints what they
 * print.  So the key is computed, never stored: after a teacher changes the
 * lab's scenario, or passes --set (given to every step that runs the lab's
 * scenario, and its vehicle settings to `modes`), the key follows.  The
 * closing figure of each lab is its last step, drawn when --plot names a
 * file.  Lab 5's rule surface is drawn here, from the fuzzy system of the
 * lab's scenario, and here its heave inputs are counted over the terms
 * during a run (how often the scheduling sees anything but ZE).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "fuzzy.h"
#include "pid.h"
#include "plot.h"
#include "run.h"

/* Which of the teacher's --set a step takes. */
typedef enum { SETS_NONE, SETS_ALL, SETS_VEHICLE } SetsUse;

#define STEP_MAX_ARGS 24   /* lab 6's tune steps: 22 words and the NULL */
#define LAB_MAX_STEPS 9

/* In args: "@S" is the lab's scenario, "@D/..." a path in the data dir,
 * "@P" the --plot file. */
typedef struct Step {
    const char *question;
    const char *args[STEP_MAX_ARGS];   /* the command and its arguments, NULL-ended */
    SetsUse sets;
} Step;

typedef struct Lab {
    const char *title, *handout, *scenario;
    Step steps[LAB_MAX_STEPS];         /* the last one with "@P" is the figure */
} Lab;

static int cmd_surface(int argc, char **argv);
static int cmd_terms(int argc, char **argv);

/* Lab 6's trade between the axes: the MPC tuned on one axis against skyhook. */
#define TRADE_STEP(axis)                                                                              \
    "tune", "@S", "--controller", "mpc", "--reference", "plugins/skyhook.lua", "--axes", axis,      \
        "--objective", "max", "--param", "mpc.q_acc", "--param", "mpc.q_vel=50,50,50", "--param", \
        "mpc.r", "--set", "duration=5", "--set", "mpc.resolve=0.001", "--evaluations", "30"

static const Lab lab_table[] = {
    { "the passive truck, its modes and frequency response", "docs/labs/lab1.md",
      "scenarios/labs/lab1_passive.lua", {
        { "1.1 the ten modes", { "modes" }, SETS_VEHICLE },
        { "1.2 a heavier cab", { "modes", "--set", "vehicle.cab_mass=1200" }, SETS_VEHICLE },
        { "1.3 responses to all four wheels in phase", { "frf" }, SETS_VEHICLE },
        { "1.4 the same at the scenario's speed, rear wheels delayed", { "frf", "@S" }, SETS_ALL },
        { "1.5 the passive ride on class A", { "run", "@S" }, SETS_ALL },
        { "figure: frequency responses", { "frf", "@S", "--plot", "@P" }, SETS_ALL },
    } },
    { "ISO 8608 roads, PSD, speed and the left/right coherence", "docs/labs/lab2.md",
      "scenarios/labs/lab2_roads.lua", {
        { "2.1 the spatial PSD of a class B road against its line",
          { "road", "--class", "B", "--speed", "10", "--duration", "300", "--seed", "1", "--psd" }, SETS_NONE },
        { "2.1 the same road class, another seed: the scatter of the estimate",
          { "road", "--class", "B", "--speed", "10", "--duration", "300", "--seed", "2", "--psd" }, SETS_NONE },
        { "2.2 the passive ride at 10 m/s", { "run", "@S" }, SETS_ALL },
        { "2.3 at 20 m/s", { "run", "@S", "--set", "road.speed=20" }, SETS_ALL },
        { "2.4 right track independent of the left", { "run", "@S", "--set", "road.coherence=independent" },
          SETS_ALL },
        { "2.4 coherence falling with wavelength", { "run", "@S", "--set", "road.coherence=wavelength" },
          SETS_ALL },
        { "2.5 where in frequency the cab moves", { "psd", "@S" }, SETS_ALL },
        { "figure: the road against the ISO classes",
          { "road", "--class", "B", "--speed", "10", "--duration", "300", "--seed", "1", "--plot", "@P" },
          SETS_NONE },
    } },
    { "skyhook and the semi-active band", "docs/labs/lab3.md", "scenarios/labs/lab3_skyhook.lua", {
        { "3.1 passive against the clipped skyhook", { "run", "@S" }, SETS_ALL },
        { "3.2 the skyhook gain swept, with the clipped fraction", { "run", "@D/lua/lab_skyhook_sweep.lua" },
          SETS_NONE },
        { "3.3 an ideal active force instead of the damper",
          { "run", "@S", "--set", "actuator.mode=active", "--set", "actuator.f_max=2000" }, SETS_ALL },
        { "3.4 a wider band at the soft end alone", { "run", "@S", "--set", "actuator.soft=0.05" }, SETS_ALL },
        { "3.4 a wider band at the hard end alone", { "run", "@S", "--set", "actuator.hard=5" }, SETS_ALL },
        { "figure: time traces and RMS bars", { "run", "@S", "--plot", "@P" }, SETS_ALL },
    } },
    { "PID tuning by hand and by cablab tune", "docs/labs/lab4.md", "scenarios/labs/lab4_pid.lua", {
        { "4.1 the gains of the scenario", { "run", "@S" }, SETS_ALL },
        { "4.2 by hand: the built-in starting gains", { "run", "@S", "--set", "pid.kp=6000,1500,3000", "--set",
                                                        "pid.kd=50,10,20" }, SETS_ALL },
        { "4.3 by the optimiser (worst axis, 20 short runs)",
          { "tune", "@S", "--controller", "pid", "--objective", "max", "--set", "duration=5", "--evaluations",
            "20" }, SETS_ALL },
        { "4.4 the same gains on a rougher road, slower",
          { "run", "@S", "--set", "road.class=B", "--set", "road.speed=5" }, SETS_ALL },
        { "figure: time traces and RMS bars", { "run", "@S", "--plot", "@P" }, SETS_ALL },
    } },
    { "fuzzy PID and its rule surface", "docs/labs/lab5.md", "scenarios/labs/lab5_fuzzy.lua", {
        { "5.1 the gain changes at the term centres (heave)", { "surface", "@S" }, SETS_ALL },
        { "5.2 fuzzy PID against PID from the same K0", { "run", "@S" }, SETS_ALL },
        { "5.3 where the heave inputs lie among the terms", { "terms", "@S" }, SETS_ALL },
        { "5.3 the same with the input ranges doubled",
          { "terms", "@S", "--set", "fuzzy_pid.ranges_heave=2,0.2,400,20,4" }, SETS_ALL },
        { "5.3 the heave output ranges ten times the paper's",
          { "run", "@S", "--set", "fuzzy_pid.ranges_heave=1,0.1,4000,200,40" }, SETS_ALL },
        { "5.4 where in frequency the scheduling acts", { "psd", "@S" }, SETS_ALL },
        { "figure: the rule surfaces dKp, dKi, dKd of heave", { "surface", "@S", "--plot", "@P" }, SETS_ALL },
    } },
    { "MPC weights, horizon and constraints", "docs/labs/lab6.md", "scenarios/labs/lab6_mpc.lua", {
        { "6.1 MPC against skyhook", { "run", "@S" }, SETS_ALL },
        { "6.2 a shorter horizon", { "run", "@S", "--set", "mpc.horizon=10" }, SETS_ALL },
        { "6.3 the band known at the first step only", { "run", "@S", "--set", "mpc.band_horizon=false" },
          SETS_ALL },
        { "6.4 a weight on cab velocity too", { "run", "@S", "--set", "mpc.q_vel=50,50,50" }, SETS_ALL },
        { "6.5 a travel limit every controller reaches, softened in the MPC",
          { "run", "@S", "--set", "vehicle.mount_travel_max=0.003" }, SETS_ALL },
        { "6.6 tuned for heave alone, re-solved every 1 ms", { TRADE_STEP("heave") }, SETS_ALL },
        { "6.7 tuned for roll alone", { TRADE_STEP("roll") }, SETS_ALL },
        { "6.8 the first move asked for as it is", { "run", "@S", "--set", "mpc.edge_request=false" }, SETS_ALL },
        { "figure: time traces and RMS bars", { "run", "@S", "--plot", "@P" }, SETS_ALL },
    } },
    { "your own controller in Lua", "docs/labs/lab7.md", "scenarios/labs/lab7_own.lua", {
        { "7.1 mine.lua against skyhook", { "run", "@S" }, SETS_ALL },
        { "7.2 twice the gain", { "run", "@S", "--set", "mine.gain=8000" }, SETS_ALL },
        { "7.3 its gain by the optimiser",
          { "tune", "@S", "--controller", "mine.lua", "--param", "mine.gain=4000", "--set", "duration=5",
            "--evaluations", "12" }, SETS_ALL },
        { "figure: time traces and RMS bars", { "run", "@S", "--plot", "@P" }, SETS_ALL },
    } },
};
#define NLABS (int)(sizeof lab_table / sizeof lab_table[0])

static const struct {
    const char *name;
    int (*run)(int argc, char **argv);
} step_commands[] = {
    { "run", cmd_run }, { "modes", cmd_modes }, { "road", cmd_road }, { "frf", cmd_frf },
    { "psd", cmd_psd }, { "tune", cmd_tune }, { "surface", cmd_surface },
    { "terms", cmd_terms },
};

static const char usage[] =
    "usage: cablab lab N [--answers [--plot FILE]] [--set KEY=VALUE]...\n"
    "\n"
    "Lab N of the course (1-7): prints its handout, its scenario and the\n"
    "commands to start with.  --answers runs every question's command and\n"
    "prints the answer key, computed by the program now: change the lab's\n"
    "scenario, or pass --set (to every question that runs the scenario; its\n"
    "vehicle.* settings also to `modes`), and the key follows.  --plot FILE\n"
    "also draws the lab's closing figure (.png, .svg or .pdf).\n"
    "\n"
    "  --answers       compute and print the answer key\n"
    "  --plot FILE     with --answers: the figure the student should have made\n"
    "  --set K=V       a scenario override for the key, e.g. vehicle.cab_mass=1100\n"
    "  -h, --help      this text\n";

/* Expands one argument of a step; buf holds the result when it is a path. */
static const char *expand(const char *arg, const Lab *lab, const char *data, const char *plot, char *buf,
                          size_t len)
{
    if (strcmp(arg, "@S") == 0) snprintf(buf, len, "%s/%s", data, lab->scenario);
    else if (strncmp(arg, "@D/", 3) == 0) snprintf(buf, len, "%s/%s", data, arg + 3);
    else if (strcmp(arg, "@P") == 0) return plot;
    else return arg;
    return buf;
}

static int is_figure(const Step *st)
{
    for (int k = 0; st->args[k]; k++)
        if (strcmp(st->args[k], "@P") == 0) return 1;
    return 0;
}

/* Runs one step with the teacher's sets; prints the command first. */
static int lab_step(const Lab *lab, const Step *st, const char *data, const char *plot, char *const *sets,
                    int nsets)
{
    enum { MAX_ARGV = STEP_MAX_ARGS + 2 * CLI_MAX_SETS + 1 };
    char paths[STEP_MAX_ARGS][1200];
    char *argv[MAX_ARGV];
    int argc = 0;
    argv[argc++] = (char *)st->args[0];
    /* the teacher's sets before the question's own, so that the last --set,
     * the question's, wins: 1.2's heavier cab stays what 1.2 asks */
    for (int k = 0; k < nsets && st->sets != SETS_NONE; k++) {
        if (st->sets == SETS_VEHICLE && strncmp(sets[k], "vehicle.", 8) != 0) continue;
        argv[argc++] = "--set";
        argv[argc++] = sets[k];
    }
    for (int k = 1; st->args[k]; k++)
        argv[argc++] = (char *)expand(st->args[k], lab, data, plot, paths[k], sizeof paths[k]);
    argv[argc] = NULL;
    printf("\n== %s\n", st->question);
    /* surface and terms are no commands of their own: say what they compute */
    const char *what = strcmp(argv[0], "surface") == 0 ? "# fuzzy inference of the scenario's fuzzy_pid over (e, ec):"
                       : strcmp(argv[0], "terms") == 0 ? "# the scenario's fuzzy_pid lane, counted over its terms:"
                                                       : NULL;
    printf("%s", what ? what : "$ cablab");
    for (int k = what ? 1 : 0; k < argc; k++) printf(" %s", argv[k]);
    printf("\n");
    fflush(stdout);
    for (size_t c = 0; c < sizeof step_commands / sizeof step_commands[0]; c++)
        if (strcmp(argv[0], step_commands[c].name) == 0) {
            int rc = step_commands[c].run(argc, argv);
            fflush(stdout);
            return rc;
        }
    return EXIT_INPUT;
}

typedef struct LabArgs {
    int n, answers;           /* n: 0 until given */
    const char *plot;
    char *sets[CLI_MAX_SETS];
    int nsets;
} LabArgs;

static const CliOpt options[] = {
    { "N", CLI_WHOLE, .off = offsetof(LabArgs, n), .lo = 1, .hi = NLABS },
    { "--answers", CLI_FLAG, .off = offsetof(LabArgs, answers) },
    { "--plot", CLI_STR, .off = offsetof(LabArgs, plot) },
    { "--set", CLI_LIST, .off = offsetof(LabArgs, sets), .max = CLI_MAX_SETS, .count = offsetof(LabArgs, nsets) },
    { .kind = CLI_END },
};

int cmd_lab(int argc, char **argv)
{
    LabArgs a = { .n = 0 };
    char err[256];
    int rc = cli_parse("lab", usage, options, argc, argv, &a);
    if (rc) return rc == CLI_HELPED ? EXIT_OK : rc;
    if (!a.n) return cli_fail("lab", "which lab? 1-%d, e.g. cablab lab 1", NLABS);
    if (a.plot && !a.answers) return cli_fail("lab", "--plot draws the answer key's figure: give --answers too");
    if (a.plot && plot_check_path(a.plot, err, sizeof err)) return cli_fail("lab", "%s", err);

    const Lab *lab = &lab_table[a.n - 1];
    ScriptOpts o;
    script_opts_default(&o);
    const char *data = o.data_dir ? o.data_dir : ".";
    char buf[1200];
    printf("Lab %d: %s\n", a.n, lab->title);
    printf("handout:   %s/%s\n", data, lab->handout);
    printf("scenario:  %s/%s\n", data, lab->scenario);
    if (!a.answers) {
        printf("\nstart with:\n");
        for (int k = 0; k < 2 && lab->steps[k].question; k++) {
            printf("  cablab");
            for (int j = 0; lab->steps[k].args[j]; j++)
                printf(" %s", expand(lab->steps[k].args[j], lab, data, "FILE.png", buf, sizeof buf));
            printf("    # %s\n", lab->steps[k].question);
        }
        printf("\nthe answer key, computed now: cablab lab %d --answers [--plot FILE.png]\n", a.n);
        return EXIT_OK;
    }
    for (int k = 0; k < LAB_MAX_STEPS && lab->steps[k].question; k++) {
        const Step *st = &lab->steps[k];
        if (is_figure(st) && !a.plot) {
            printf("\n== %s: cablab lab %d --answers --plot FILE.png draws it\n", st->question, a.n);
            continue;
        }
        if ((rc = lab_step(lab, st, data, a.plot, a.sets, a.nsets))) {
            fprintf(stderr, "cablab lab: question \"%s\" failed with exit status %d\n", st->question, rc);
            return rc;
        }
    }
    return EXIT_OK;
}

/* Grid points per input of the drawn surface: 12 k + 1 lands on every
 * term centre of the seven-term partition. */
#define SURFACE_POINTS 49

typedef struct SurfaceArgs {
    CliScenario sa;
    const char *plot;
} SurfaceArgs;

static const CliOpt surface_options[] = {
    { .kind = CLI_GROUP, .off = offsetof(SurfaceArgs, sa), .group = cli_scenario_options },
    { "--plot", CLI_STR, .off = offsetof(SurfaceArgs, plot) },
    { .kind = CLI_END },
};

static const char surface_usage[] = "usage (a step of cablab lab): surface SCENARIO [--plot FILE] [--set K=V]...\n";

/* Lab 5's figure: the heave rule surfaces over the grid (plot_surface), and
 * the (e, ec) a run of the scenario gives its fuzzy PID, as pid.c forms
 * them, after the settle time; without a fuzzy_pid lane, the surfaces
 * alone. */
static int surface_figure(const CliScenario *sa, const Scenario *scn, const FuzzyCfg *c, const char *path)
{
    static const char *const unit[FUZZY_NOUT] = { "N s/m", "N/m", "N s^2/m" };   /* heave's K0, pid.h */
    const FuzzyAxisCfg *ax = &c->axis[FUZZY_HEAVE];
    double e[SURFACE_POINTS], ec[SURFACE_POINTS], d[FUZZY_NOUT][SURFACE_POINTS * SURFACE_POINTS], out[FUZZY_NOUT];
    for (int i = 0; i < SURFACE_POINTS; i++) {
        e[i] = ax->e_range * (2.0 * i / (SURFACE_POINTS - 1) - 1);
        ec[i] = ax->ec_range * (2.0 * i / (SURFACE_POINTS - 1) - 1);
    }
    for (int i = 0; i < SURFACE_POINTS; i++)
        for (int j = 0; j < SURFACE_POINTS; j++) {
            fuzzy_infer(c, FUZZY_HEAVE, e[i], ec[j], out);
            for (int o = 0; o < FUZZY_NOUT; o++) d[o][i * SURFACE_POINTS + j] = out[o];
        }
    char err[512], title[1024], name[256];
    Run *run = NULL;
    PlotTrace tr;
    ScriptOpts opts;
    script_opts_default(&opts);
    plot_trace_init(&tr, (int)(scn->duration / scn->dt / PLOT_TRACE_POINTS) + 1, scn->settle, 0);
    int rc = run_open(&run, sa->path, &opts, sa->sets, sa->nsets, err, sizeof err), lane = -1;
    Sim *sim = rc ? NULL : run_sim(run);
    for (int i = 0; sim && i < sim_nlanes(sim); i++)
        if (strcmp(sim_lane(sim, i)->ctrl->name, "fuzzy_pid") == 0) lane = i;
    if (!rc && lane >= 0 && (rc = run_to_end(run, plot_trace_row, &tr))) snprintf(err, sizeof err, "%s", sim_error(sim));
    double *ve = NULL, *vec = NULL;
    if (!rc && lane >= 0 && tr.n && (!(ve = malloc(tr.n * sizeof *ve)) || !(vec = malloc(tr.n * sizeof *vec)))) {
        snprintf(err, sizeof err, "out of memory");
        rc = EXIT_INPUT;
    }
    for (size_t k = 0; ve && vec && k < tr.n; k++) ve[k] = -tr.vel[lane][k], vec[k] = -tr.acc[lane][FUZZY_HEAVE][k];
    snprintf(name, sizeof name, "Fuzzy PID rule surfaces of heave: %s", scn->name);
    PlotSurface ps = {
        .title = plot_title(title, sizeof title, name, sa->sets, sa->nsets), .n = SURFACE_POINTS, .e = e, .ec = ec,
        .d = { d[0], d[1], d[2] }, .unit = { unit[0], unit[1], unit[2] },
        .e_label = "e = -heave velocity [m/s]", .ec_label = "ec = -heave acceleration [m/s²]",
        .nvisit = ve && vec ? tr.n : 0, .ve = ve, .vec = vec,
    };
    if (!rc && plot_surface(path, &ps, err, sizeof err)) rc = EXIT_INPUT;
    if (rc) fprintf(stderr, "cablab lab: %s\n", err);
    free(ve);
    free(vec);
    plot_trace_free(&tr);
    run_free(run);
    return rc;
}

/* The fuzzy PID's gain changes over (e, ec) for cab heave, from the
 * scenario's fuzzy system (direct inference, as the LUT is tested against
 * it). */
static int cmd_surface(int argc, char **argv)
{
    SurfaceArgs a = { .plot = NULL };
    const CliScenario *sa = &a.sa;
    char err[512];
    int rc = cli_parse("lab", surface_usage, surface_options, argc, argv, &a);
    if (rc) return rc == CLI_HELPED ? EXIT_OK : rc;
    Scenario scn;
    Script *script = NULL;
    ScriptOpts opts;
    script_opts_default(&opts);
    rc = run_load(sa->path, &opts, sa->sets, sa->nsets, &script, &scn, err, sizeof err);
    script_free(script);
    if (rc) {
        fprintf(stderr, "cablab lab: %s\n", err);
        return rc;
    }
    const FuzzyPidCfg *fp = scenario_ctrl_cfg_const(&scn, "fuzzy_pid");
    if (!fp) {
        fprintf(stderr, "cablab lab: %s has no fuzzy_pid settings\n", sa->path);
        return EXIT_INPUT;
    }
    const FuzzyCfg *c = &fp->fuzzy;
    const FuzzyAxisCfg *ax = &c->axis[FUZZY_HEAVE];
    double d[FUZZY_NOUT];
    if (!a.plot) {
        printf("dKp of heave at the term centres (rows e, columns ec)\n%10s", "e \\ ec");
        for (int j = 0; j < FUZZY_NTERMS; j++) printf(" %8.3g", ax->ec_range * (j - 3) / 3.0);
        printf("\n");
        for (int i = 0; i < FUZZY_NTERMS; i++) {
            double e = ax->e_range * (i - 3) / 3.0;
            printf("%10.3g", e);
            for (int j = 0; j < FUZZY_NTERMS; j++) {
                fuzzy_infer(c, FUZZY_HEAVE, e, ax->ec_range * (j - 3) / 3.0, d);
                /* a centroid of a symmetric set is 0 up to round-off (-7e-15) */
                printf(" %8.1f", fabs(d[FUZZY_DKP]) < 1e-9 * ax->out_range[FUZZY_DKP] ? 0.0 : d[FUZZY_DKP]);
            }
            printf("\n");
        }
        return EXIT_OK;
    }
    return surface_figure(sa, &scn, c, a.plot);
}

/* How often the fuzzy PID's heave inputs lie nearest each term, counted
 * over the steps after settle: what the scheduling gets to act on. */
typedef struct TermTally {
    int lane;
    double settle, range[2];              /* e, ec */
    long n, nearest[2][FUZZY_NTERMS];
} TermTally;

static int tally_step(void *ud, Sim *sim)
{
    TermTally *t = ud;
    if (sim_time(sim) < t->settle) return 0;
    Sensors s;
    sim_sensors(sim, sim_lane(sim, t->lane), &s);
    const double x[2] = { -s.cab_vel[FUZZY_HEAVE], -s.cab_acc[FUZZY_HEAVE] };   /* as pid.c forms e, ec */
    for (int v = 0; v < 2; v++) {
        /* term centres at (k - 3) range / 3; beyond the range is the end term */
        double k = fmin(fmax(round(3 * x[v] / t->range[v]), -3), 3) + 3;
        t->nearest[v][(int)k]++;
    }
    t->n++;
    return 0;
}

static const CliOpt terms_options[] = {
    { .kind = CLI_GROUP, .off = 0, .group = cli_scenario_options },
    { .kind = CLI_END },
};

static const char terms_usage[] = "usage (a step of cablab lab): terms SCENARIO [--set K=V]...\n";

static int cmd_terms(int argc, char **argv)
{
    static const char *const term[FUZZY_NTERMS] = { "NB", "NM", "NS", "ZE", "PS", "PM", "PB" };
    CliScenario sa = { .path = NULL };
    char err[512];
    Run *run = NULL;
    int rc = cli_parse("lab", terms_usage, terms_options, argc, argv, &sa);
    if (rc) return rc == CLI_HELPED ? EXIT_OK : rc;
    ScriptOpts opts;
    script_opts_default(&opts);
    if ((rc = run_open(&run, sa.path, &opts, sa.sets, sa.nsets, err, sizeof err))) {
        fprintf(stderr, "cablab lab: %s\n", err);
        goto done;
    }
    Sim *sim = run_sim(run);
    TermTally t = { .lane = -1 };
    for (int i = 0; sim && i < sim_nlanes(sim); i++)
        if (strcmp(sim_lane(sim, i)->ctrl->name, "fuzzy_pid") == 0) t.lane = i;
    if (t.lane < 0) {
        fprintf(stderr, "cablab lab: %s runs no fuzzy_pid\n", sa.path);
        rc = EXIT_INPUT;
        goto done;
    }
    const FuzzyAxisCfg *ax = &((const FuzzyPidCfg *)scenario_ctrl_cfg_const(run_scenario(run), "fuzzy_pid"))
                                  ->fuzzy.axis[FUZZY_HEAVE];
    t.settle = run_scenario(run)->settle;
    t.range[0] = ax->e_range, t.range[1] = ax->ec_range;
    if ((rc = run_to_end(run, tally_step, &t))) {
        fprintf(stderr, "cablab lab: %s\n", sim_error(sim));
        goto done;
    }
    printf("share of the %ld steps after settle nearest each term, heave\n%-18s %5s", t.n, "", "range");
    for (int k = 0; k < FUZZY_NTERMS; k++) printf(" %6s", term[k]);
    printf("\n");
    static const char *const input[2] = { "e  = -velocity", "ec = -acceleration" };
    for (int v = 0; v < 2; v++) {
        printf("%-18s %5.3g", input[v], t.range[v]);
        for (int k = 0; k < FUZZY_NTERMS; k++) printf(" %5.1f%%", 100.0 * t.nearest[v][k] / (t.n ? t.n : 1));
        printf("\n");
    }
done:
    run_free(run);
    return rc;
}
