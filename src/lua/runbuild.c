/*
 * runbuild.c -- see runbuild.h.
 *
 * A program's runs share the process's CPU time: each is given what is
 * left of ScriptOpts.max_cpu_s, so the sim's own check (every
 * SIM_CPU_EVERY steps) stops the one that uses it up.
 */
#include "runbuild.h"

#include <stdio.h>
#include <time.h>

#include "contain.h"
#include "status.h"

/* The smallest CPU limit a run is given: 0 would mean none, so a program
 * with no CPU time left gets this, and its run stops at the first check. */
#define RUN_MIN_CPU_S 1e-9

static double process_cpu_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

SimLimits run_limits(const ScriptOpts *opts)
{
    return (SimLimits){ opts->step_limit_s, opts->max_cpu_s };
}

Sim *run_build(const Scenario *scn, const ScriptOpts *opts, RunKind kind, SimMakeCtrl make, void *ud, int *status,
               char *err, size_t errlen)
{
    Sim *sim = sim_build(scn, make, ud, status, err, errlen);
    if (!sim) return NULL;
    SimLimits lim = run_limits(opts);
    if (kind == RUN_PROGRAM && lim.cpu_s > 0) {
        lim.cpu_s -= process_cpu_s();
        if (lim.cpu_s < RUN_MIN_CPU_S) lim.cpu_s = RUN_MIN_CPU_S;
    }
    sim_set_limits(sim, &lim);
    if (kind == RUN_TOP && contain_board) sim_publish_lane(sim, &contain_board->lane);
    return sim;
}

int run_steps(Sim *sim, const ScriptOpts *opts, SimObserver obs, void *ud, char *err, size_t errlen)
{
    int rc = sim_run(sim, obs, ud);
    if (rc > 0) return EXIT_INPUT;
    if (rc == 0) return EXIT_OK;
    if (sim_status(sim) == EXIT_SCRIPT && opts->max_cpu_s > 0 && process_cpu_s() >= opts->max_cpu_s)
        snprintf(err, errlen, "the CPU time limit of %g s is used up (this run stopped at t = %.3f s)",
                 opts->max_cpu_s, sim_time(sim));
    else
        snprintf(err, errlen, "%s", sim_error(sim));
    return sim_status(sim);
}
