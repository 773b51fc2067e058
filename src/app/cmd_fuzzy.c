/*
 * cmd_fuzzy.c -- `cablab fuzzy`: the fuzzy PID's inference system, exported
 * to fuzzylite's FLL format or evaluated at a point.  A scenario's load is
 * Lua, so with one the work runs in a contained process (run_guarded).
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "afile.h"
#include "cli.h"
#include "fuzzy.h"
#include "pid.h"
#include "run.h"

static const char usage[] =
    "usage: cablab fuzzy [SCENARIO] (--export-fll FILE [--axis heave|pitch|roll]\n"
    "                    | --eval AXIS E EC) [--set KEY=VALUE]... [--trust]\n"
    "\n"
    "The fuzzy gain scheduler of the fuzzy PID controller: seven triangular terms\n"
    "per variable, Mamdani min/max inference, centroid defuzzification.  The rule\n"
    "tables and ranges are the scenario's `fuzzy_pid` section (defaults without a\n"
    "scenario).\n"
    "\n"
    "  --export-fll FILE  write the system in fuzzylite's FLL format (atomically):\n"
    "                     one engine with all three axes, or one axis with --axis\n"
    "  --eval AXIS E EC   print dKp dKi dKd for error E and error rate EC on AXIS,\n"
    "                     by direct inference and through the lookup table\n"
    "  --set K=V          e.g. --set fuzzy_pid.lut_size=241\n"
    "  --trust            full Lua libraries for the scenario, loaded in this\n"
    "                     process (docs/security.md)\n"
    "  -h, --help         this text\n";

static int axis_index(const char *s)
{
    for (int a = 0; a < 3; a++)
        if (strcmp(s, fuzzy_axis_name(a)) == 0) return a;
    return -1;
}

/* A centroid of a symmetric output is 0 up to round-off (8e-15): printed as
 * 0, not as a number that looks like a result.  Below this part of the
 * output's range it is round-off. */
#define ROUND_OFF 1e-12
static void snap_zero(const FuzzyCfg *c, int axis, double out[3])
{
    for (int o = 0; o < 3; o++)
        if (fabs(out[o]) < ROUND_OFF * c->axis[axis].out_range[o]) out[o] = 0;
}

typedef struct FuzzyArgs {
    CliScenario sa;           /* the scenario is optional here */
    const char *out, *eval_axis;
    int axis;                 /* --axis, -1: all three */
    double e, ec;
} FuzzyArgs;

static int axis_opt(const char *cmd, const CliOpt *opt, char *const *vals, void *at)
{
    (void)opt;
    if ((((FuzzyArgs *)at)->axis = axis_index(vals[0])) < 0) return cli_fail(cmd, "--axis: heave, pitch or roll");
    return 0;
}

/* --eval AXIS E EC; the axis is checked once the command line is read. */
static int eval_opt(const char *cmd, const CliOpt *opt, char *const *vals, void *at)
{
    FuzzyArgs *a = at;
    (void)opt;
    a->eval_axis = vals[0];
    return cli_number(cmd, "--eval E", vals[1], -1e9, 1e9, &a->e) ||
           cli_number(cmd, "--eval EC", vals[2], -1e9, 1e9, &a->ec) ? EXIT_INPUT : 0;
}

static const CliOpt options[] = {
    { .kind = CLI_GROUP, .off = offsetof(FuzzyArgs, sa), .group = cli_scenario_options },
    { "--export-fll", CLI_STR, .off = offsetof(FuzzyArgs, out) },
    { "--axis", CLI_CALL, .call = axis_opt },
    { "--eval", CLI_CALL, .nvalues = 3, .call = eval_opt },
    { .kind = CLI_END },
};

/* What the work needs: the command line, and --export-fll's file, opened
 * by the caller so that a contained process can write it. */
typedef struct FuzzyJob {
    const FuzzyArgs *a;
    FILE *out;
} FuzzyJob;

/* The scenario's fuzzy system (its load is the only Lua here), evaluated
 * and exported; says itself what went wrong.  With a scenario it runs in
 * the contained process (run_guarded). */
static int fuzzy_body(void *ud, void *reply)
{
    const FuzzyJob *j = ud;
    const FuzzyArgs *a = j->a;
    char err[512];
    Script *script = NULL;
    Scenario scn;
    int rc = EXIT_OK;
    (void)reply;

    if (a->sa.path) {
        ScriptOpts opts;
        script_opts_default(&opts);
        opts.trust = a->sa.trust;
        if ((rc = run_load(a->sa.path, &opts, a->sa.sets, a->sa.nsets, &script, &scn, err, sizeof err))) goto done;
    } else {
        scenario_default(&scn);
        for (int i = 0; i < a->sa.nsets; i++)
            if (scenario_set_text(&scn, a->sa.sets[i], err, sizeof err)) {
                rc = EXIT_INPUT;
                goto done;
            }
    }
    const FuzzyCfg *fz = &((const FuzzyPidCfg *)scenario_ctrl_cfg(&scn, "fuzzy_pid"))->fuzzy;
    const char *bad = fuzzy_cfg_check(fz);
    if (bad) {
        snprintf(err, sizeof err, "%s", bad);
        rc = EXIT_INPUT;
        goto done;
    }
    if (a->eval_axis) {
        double direct[3], table[3];
        FuzzyLut *lut = fuzzy_lut_new(fz);
        fuzzy_infer(fz, axis_index(a->eval_axis), a->e, a->ec, direct);
        snap_zero(fz, axis_index(a->eval_axis), direct);
        printf("%s e=%g ec=%g\n  direct inference  dKp %.6g  dKi %.6g  dKd %.6g\n", a->eval_axis, a->e, a->ec,
               direct[0], direct[1], direct[2]);
        if (lut) {
            fuzzy_lut_eval(lut, axis_index(a->eval_axis), a->e, a->ec, table);
            snap_zero(fz, axis_index(a->eval_axis), table);
            printf("  lookup table      dKp %.6g  dKi %.6g  dKd %.6g\n", table[0], table[1], table[2]);
        }
        fuzzy_lut_free(lut);
    }
    if (j->out && ((a->axis >= 0 ? fuzzy_export_fll(fz, a->axis, j->out) : fuzzy_export_fll_all(fz, j->out)) != 0 ||
                   fflush(j->out) != 0)) {
        snprintf(err, sizeof err, "%s: write error", a->out);
        rc = EXIT_INPUT;
    }
done:
    if (rc) fprintf(stderr, "cablab fuzzy: %s\n", err);
    script_free(script);
    return rc;
}

int cmd_fuzzy(int argc, char **argv)
{
    FuzzyArgs a = { .axis = -1 };
    char err[512];
    AFile af;
    int rc = cli_parse("fuzzy", usage, options, argc, argv, &a);

    if (rc) return rc == CLI_HELPED ? EXIT_OK : rc;
    if (!a.out && !a.eval_axis) return cli_fail("fuzzy", "--export-fll FILE or --eval AXIS E EC is needed");
    if (a.eval_axis && axis_index(a.eval_axis) < 0)
        return cli_fail("fuzzy", "--eval: \"%s\" is not an axis (heave, pitch or roll)", a.eval_axis);
    FuzzyJob job = { &a, NULL };
    if (a.out && !(job.out = afile_open(&af, a.out, err, sizeof err))) {
        fprintf(stderr, "cablab fuzzy: %s\n", err);
        return EXIT_INPUT;
    }
    if (a.sa.path) {
        ScriptOpts opts;
        script_opts_default(&opts);
        opts.trust = a.sa.trust;
        fflush(NULL);
        rc = run_guarded(&opts, fuzzy_body, &job, NULL, 0, err, sizeof err);
        if (err[0]) fprintf(stderr, "cablab fuzzy: %s\n", err);
    } else {
        rc = fuzzy_body(&job, NULL);
    }
    if (job.out && rc) afile_abort(&af);
    else if (job.out && afile_commit(&af, err, sizeof err)) {
        fprintf(stderr, "cablab fuzzy: %s\n", err);
        rc = EXIT_INPUT;
    }
    return rc;
}
