/*
 * run.h -- one scenario file, run: the pipeline every front end uses.
 *
 * `cablab run`, `tune`, `bench`, the TUI and the tests open a scenario here,
 * step it, read its results and, for hot reload, load it again.  A Run owns
 * the Script the file was loaded in and the Sim built from it (run_build,
 * runbuild.h: the run a program's cablab.run does too).
 *
 * Reload is a transaction: the file is loaded into a fresh Script and
 * everything the new version needs (the truck, controllers) is built off to
 * the side; only when all of it succeeded is it committed, else the running
 * simulation is left exactly as it was.  What a successful reload does
 * depends on what changed (RunReload says which):
 *   nothing          nothing happens: every lane, controller state and
 *                    running RMS goes on untouched;
 *   a controller     a controller whose settings or source changed is
 *                    replaced (the others keep their state); new names get
 *                    new lanes, names no longer listed are switched off;
 *   vehicle/actuator the truck is rebuilt at its new equilibrium, each lane
 *                    keeping its deviation from equilibrium, and every
 *                    controller is made again for the new truck;
 *   road speed or    applied to the running road (the profile goes on);
 *   roughness
 *   the step, or any restart: the road laid out so far belongs to the old
 *   other road or    settings (a new seed, kind, coherence, wheelbase or
 *   geometry field   track), so the run starts again from t = 0.
 * Whenever anything changed, every lane's metrics start again from the
 * reload (after the settle time), so a figure never mixes two trucks or two
 * controllers; Lane.since says from when.
 */
#ifndef CABLAB_RUN_H
#define CABLAB_RUN_H

#include <stdio.h>

#include "contain.h"
#include "runbuild.h"
#include "script.h"
#include "sim.h"

typedef struct Run Run;

/* The one way from a file to a Scenario: a fresh Script *out with opts, the
 * file, then the `--set` assignments.  Returns a status with a message;
 * *out is set whenever the Script could be made (its file list helps even
 * after a failure) and is the caller's to free.  A program has run when
 * this returns (script_is_program). */
int run_load(const char *path, const ScriptOpts *opts, char *const *sets, int nsets, Script **out,
             Scenario *scn, char *err, size_t errlen);

/* What a successful run_reload changed. */
typedef enum {
    RUN_RELOAD_NOTHING,
    RUN_RELOAD_CONTROLLERS,  /* some lanes have new controllers */
    RUN_RELOAD_VEHICLE,      /* the truck (and so every controller) is new */
    RUN_RELOAD_RESTARTED     /* the run began again at t = 0 */
} RunReload;

/* The scenario the TUI and bench use when given none. */
#define RUN_DEFAULT_SCENARIO "scenarios/paper_class_a.lua"

/* RUN_DEFAULT_SCENARIO here, else in the data dir the program was built
 * with: so `cablab` and `cablab bench` work from any directory. */
const char *run_default_scenario(void);

/* sim_build's maker for the controllers of a Script (built-ins and its
 * plugins): ud is the Script. */
Ctrl *run_make_ctrl(void *ud, const Scenario *s, const Model *m, const char *name, int *status, char *err,
                    size_t errlen);

/* Loads path with opts, applies the `--set` assignments and builds the Sim.
 * Returns EXIT_OK with *out set, or a status (status.h) with a message; on
 * failure *out is NULL.  A file that is a program (it called cablab.run
 * itself) has done its work while loading: then run_sim is NULL. */
int run_open(Run **out, const char *path, const ScriptOpts *opts, char *const *sets, int nsets,
             char *err, size_t errlen);
void run_free(Run *r);

Sim *run_sim(Run *r);
Script *run_script(Run *r);
/* The scenario as loaded and overridden (what run_rebuild changes). */
Scenario *run_scenario(Run *r);

/* One step.  0, or -1 when the simulation diverged (sim_error). */
int run_step(Run *r);

/* Whether run_to_end shows its progress line on a terminal (on by
 * default; a sweep turns it off in its runs and counts runs instead). */
void run_set_progress(Run *r, int on);

/* Called after each step of run_to_end (may be NULL); -1 stops the run. */
typedef int (*RunRow)(void *ud, Sim *sim);

/* Steps to the scenario's duration; a progress line on stderr when it is a
 * terminal and the run is long.  Returns EXIT_OK, EXIT_SIM when the
 * simulation diverged or EXIT_SCRIPT when a limit stopped it (sim_error
 * says which), or EXIT_INPUT when row failed. */
int run_to_end(Run *r, RunRow row, void *ud);

/* Builds the Sim of run_scenario(r) again from t = 0, with the same Script:
 * what tune and bench do between runs.  Returns EXIT_OK or a status with a
 * message; on failure the old Sim is kept. */
int run_rebuild(Run *r, char *err, size_t errlen);

/* Loads the file again (see above).  Returns EXIT_OK with *what set, or a
 * status with a message, nothing changed. */
int run_reload(Run *r, RunReload *what, char *err, size_t errlen);

/* Runs body(ud, reply) in a contained process (contain.h) with the limits
 * of *opts, and waits for it.  A process that dies inside a controller's
 * step of its top-level simulation is started again with that controller
 * failing there (added to opts->doom, which then points at doom, room for
 * SIM_MAX_LANES), after retry(ud) (may be NULL; nonzero gives up with
 * EXIT_INPUT) has undone what the dead one wrote.  Messages go to stderr
 * after prefix ("cablab run").  Returns body's status, or EXIT_SCRIPT when
 * the run was lost (a death elsewhere), with a message. */
int run_contained(ScriptOpts *opts, ScriptDoom *doom, ContainBody body, void *ud, void *reply, size_t reply_len,
                  int (*retry)(void *ud), const char *prefix);

/* The Lua work of a command other than run (psd, tune, frf, bound, a
 * vehicle set's load): body(ud, reply) in a contained process with the
 * limits of *opts, or with opts->trust in this one; the outputs body
 * writes are opened by the caller before and committed after, as for
 * run_contained.  Returns body's status, with err "" (body said what went
 * wrong itself); or, when the process died, EXIT_SCRIPT and in err the
 * one line that says so (contain_message: the script, the limit), also
 * when it ended without body returning (a library that called exit).  A
 * death is not retried: the work is more than one top-level run, so a
 * controller failing from the step it died in on would not be the run
 * that died. */
int run_guarded(const ScriptOpts *opts, ContainBody body, void *ud, void *reply, size_t reply_len, char *err,
                size_t errlen);

/* The files to watch: the scenario, every file its last load read, and
 * those of the last failed reload (fixing one of them recovers). */
int run_nfiles(const Run *r);
const char *run_file(const Run *r, int i);

#endif
