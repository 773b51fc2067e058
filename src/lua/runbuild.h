/*
 * runbuild.h -- a Scenario made into a Sim and run to its end: the one
 * pipeline under every run, `cablab run`'s, the TUI's, tune's and bench's
 * (through run.h) and a program's cablab.run alike, so that they give the
 * same figures.
 *
 * What a run may spend is set here and only here (ScriptOpts: the mean
 * compute time of a controller's step, the CPU time), and so is what a
 * contained run's supervisor learns of it.  Thread rules: a Sim runs on
 * the thread that built it.
 */
#ifndef CABLAB_RUNBUILD_H
#define CABLAB_RUNBUILD_H

#include <stddef.h>

#include "script_opts.h"
#include "sim.h"

/* Who asks for the run, which decides two things:
 *   RUN_TOP      the file's own run (run.h): its CPU limit counts from
 *                when it is built, and in a contained run the supervisor
 *                learns whose step killed the process, to try again with
 *                that controller failing there (run_contained);
 *   RUN_PROGRAM  a program's cablab.run: the CPU limit is the whole
 *                process's (runs one after another, each error caught,
 *                must still stop), and a death in it loses the run (a
 *                second try could not tell which of the program's runs to
 *                fail). */
typedef enum { RUN_TOP, RUN_PROGRAM } RunKind;

/* The limits of opts for a Sim built now (ScriptOpts.step_limit_s,
 * max_cpu_s), as RUN_TOP counts them. */
SimLimits run_limits(const ScriptOpts *opts);

/* sim_build with make/ud (SimMakeCtrl), then the limits of opts and the
 * supervisor's board for kind.  All or nothing: NULL with *status and a
 * message when a part cannot be made. */
Sim *run_build(const Scenario *scn, const ScriptOpts *opts, RunKind kind, SimMakeCtrl make, void *ud, int *status,
               char *err, size_t errlen);

/* Steps sim to the scenario's duration, calling obs after every step (may
 * be NULL).  Returns EXIT_OK; EXIT_SIM when the simulation diverged or
 * EXIT_SCRIPT when a limit stopped it, with the message in err (naming
 * opts' CPU limit when the process used it up); EXIT_INPUT when obs
 * stopped the run. */
int run_steps(Sim *sim, const ScriptOpts *opts, SimObserver obs, void *ud, char *err, size_t errlen);

#endif
