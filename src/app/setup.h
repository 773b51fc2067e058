/*
 * setup.h -- from a scenario file to a Sim with one lane per controller:
 * what `run`, `tune` and `bench` share.
 */
#ifndef CABLAB_SETUP_H
#define CABLAB_SETUP_H

#include <stdio.h>

#include "script.h"
#include "sim.h"

typedef struct Setup {
    Script *script;
    Scenario scn;
    Sim *sim;
} Setup;

/* Loads `path`, applies the `--set` assignments, builds the Sim and its
 * lanes.  Returns EXIT_OK, or an exit status with the message in err.  A
 * scenario that is a program has already run: then sim is NULL. */
int setup_load(Setup *su, const char *path, const ScriptOpts *opts, char *const *sets, int nsets,
               char *err, size_t errlen);

/* Builds (again) the Sim of su->scn with its lanes, e.g. after the caller
 * changed su->scn.  Returns EXIT_OK or an exit status with a message. */
int setup_build(Setup *su, char *err, size_t errlen);

/* Runs to the scenario's duration.  csv (may be NULL) gets a row per step;
 * progress on stderr when it is a terminal and the run is long.  Returns
 * EXIT_OK, or EXIT_SIM when the simulation diverged (sim_error says why). */
int setup_run(Setup *su, FILE *csv);

void setup_free(Setup *su);

#endif
