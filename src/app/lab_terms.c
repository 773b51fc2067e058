/*
 * lab_terms.c -- lab 5.3's step: how often the fuzzy PID's heave inputs lie
 * nearest each of the seven terms during a run of the lab's scenario, what
 * the gain scheduling gets to act on (anything but ZE).
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "fuzzy.h"
#include "lab.h"
#include "pid.h"
#include "run.h"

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

int lab_cmd_terms(int argc, char **argv)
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
