/*
 * cmd_fuzzy.c -- `cablab fuzzy`: the fuzzy PID's inference system, exported
 * to fuzzylite's FLL format or evaluated at a point.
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
    "                    | --eval AXIS E EC) [--set KEY=VALUE]...\n"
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

int cmd_fuzzy(int argc, char **argv)
{
    const char *scenario = NULL, *out = NULL, *eval_axis = NULL;
    char *sets[32], err[512];
    int nsets = 0, axis = -1, rc = EXIT_OK;
    double e = 0, ec = 0;
    Script *script = NULL;
    Scenario scn;

    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (cli_is_help(a)) {
            fputs(usage, stdout);
            return EXIT_OK;
        } else if (strcmp(a, "--export-fll") == 0 && i + 1 < argc) {
            out = argv[++i];
        } else if (strcmp(a, "--axis") == 0 && i + 1 < argc) {
            if ((axis = axis_index(argv[++i])) < 0) return cli_fail("fuzzy", "--axis: heave, pitch or roll");
        } else if (strcmp(a, "--eval") == 0 && i + 3 < argc) {
            eval_axis = argv[++i];
            if (cli_number("fuzzy", "--eval E", argv[++i], -1e9, 1e9, &e) ||
                cli_number("fuzzy", "--eval EC", argv[++i], -1e9, 1e9, &ec))
                return EXIT_INPUT;
        } else if (strcmp(a, "--set") == 0 && i + 1 < argc && nsets < 32) {
            sets[nsets++] = argv[++i];
        } else if (a[0] != '-' && !scenario) {
            scenario = a;
        } else {
            return cli_fail("fuzzy", "unexpected argument \"%s\"", a);
        }
    }
    if (!out && !eval_axis) return cli_fail("fuzzy", "--export-fll FILE or --eval AXIS E EC is needed");
    if (eval_axis && axis_index(eval_axis) < 0) return cli_fail("fuzzy", "--eval: the axis is heave, pitch or roll");

    if (scenario) {
        ScriptOpts opts;
        script_opts_default(&opts);
        if ((rc = run_load(scenario, &opts, sets, nsets, &script, &scn, err, sizeof err))) goto fail;
    } else {
        scenario_default(&scn);
        for (int i = 0; i < nsets; i++)
            if (scenario_set_text(&scn, sets[i], err, sizeof err)) {
                rc = EXIT_INPUT;
                goto fail;
            }
    }
    const FuzzyCfg *fz = &((const FuzzyPidCfg *)scenario_ctrl_cfg(&scn, "fuzzy_pid"))->fuzzy;
    const char *bad = fuzzy_cfg_check(fz);
    if (bad) {
        snprintf(err, sizeof err, "%s", bad);
        rc = EXIT_INPUT;
        goto fail;
    }
    if (eval_axis) {
        double direct[3], table[3];
        FuzzyLut *lut = fuzzy_lut_new(fz);
        fuzzy_infer(fz, axis_index(eval_axis), e, ec, direct);
        snap_zero(fz, axis_index(eval_axis), direct);
        printf("%s e=%g ec=%g\n  direct inference  dKp %.6g  dKi %.6g  dKd %.6g\n", eval_axis, e, ec, direct[0],
               direct[1], direct[2]);
        if (lut) {
            fuzzy_lut_eval(lut, axis_index(eval_axis), e, ec, table);
            snap_zero(fz, axis_index(eval_axis), table);
            printf("  lookup table      dKp %.6g  dKi %.6g  dKd %.6g\n", table[0], table[1], table[2]);
        }
        fuzzy_lut_free(lut);
    }
    if (out) {
        AFile af;
        FILE *f = afile_open(&af, out, err, sizeof err);
        if (!f) {
            rc = EXIT_INPUT;
            goto fail;
        }
        if ((axis >= 0 ? fuzzy_export_fll(fz, axis, f) : fuzzy_export_fll_all(fz, f)) != 0) {
            afile_abort(&af);
            snprintf(err, sizeof err, "%s: write error", out);
            rc = EXIT_INPUT;
            goto fail;
        }
        if (afile_commit(&af, err, sizeof err)) {
            rc = EXIT_INPUT;
            goto fail;
        }
    }
    script_free(script);
    return EXIT_OK;
fail:
    fprintf(stderr, "cablab fuzzy: %s\n", err);
    script_free(script);
    return rc;
}
