/*
 * script.h -- the Lua scripting layer as the app and the TUI see it.
 *
 * A Script is one Lua state with the `cablab` module, the sandbox and the
 * files the last load read.  It turns a scenario file into a Scenario and
 * controller names into Ctrl objects (built-ins through scenario_ctrl_new, ".lua"
 * names as Lua controllers).  Every failure comes back as a status and a
 * one-line message naming the file, the line where known, and the field.
 *
 * Lifetime: Lua controllers keep their Script alive, so a hot reload can
 * make a new Script, swap the controllers of a running Sim one by one and
 * free the old Script at once; its state closes with its last controller.
 */
#ifndef CABLAB_SCRIPT_H
#define CABLAB_SCRIPT_H

#include <stddef.h>
#include <stdio.h>

#include "ctrl.h"
#include "model.h"
#include "scenario.h"

/* One cell of a row a program writes with cablab.output: a number, a
 * string or a boolean (type 'n', 's' or 'b'; num holds the boolean). */
typedef struct ScriptCell {
    const char *key;
    char type;
    double num;
    const char *str;
} ScriptCell;

/* A controller that killed a contained run's process at simulated time t
 * (contain.h): in the run tried again, its step fails there with msg, so
 * its lane falls back to passive from then on and the others go on. */
typedef struct ScriptDoom {
    char ctrl[64];
    double t;
    char msg[384];
} ScriptDoom;

#define SCRIPT_OUTPUT_FULL (-2)

typedef struct ScriptOpts {
    int trust;              /* 1: full standard libraries (--trust) */
    long budget;            /* VM instructions per controller step (--budget) */
    long load_budget;       /* VM instructions to run a scenario file or load a
                             * plugin, and per cablab.* call of a program */
    size_t mem_cap;         /* bytes the whole Lua state may hold */
    const char *data_dir;   /* the program's data dir (plugins/, lua/), may be NULL */
    /* Where Lua's print goes: NULL writes lines to stdout; the TUI, whose
     * screen stdout is, catches them here instead. */
    void (*print)(void *ud, const char *line);
    void *print_ud;
    /* Where cablab.output's rows go, its cells sorted by key: the file the
     * user named (run --out), so a script writes results without ever
     * holding a file.  NULL: cablab.output is an error.  Returns 0, -1
     * with a message (a row whose keys differ from the first's), or
     * SCRIPT_OUTPUT_FULL with a message when the row would pass the size
     * limit: that ends the program (a limit cannot be caught). */
    int (*output)(void *ud, const ScriptCell *cells, int n, char *err, size_t errlen);
    void *output_ud;
    /* Simulated time all cablab.run and cablab.road calls of one Script
     * may ask for together [s]; 0 = no limit.  C work is not charged to the
     * instruction budget, so a harness that must finish (the fuzz target)
     * bounds it here. */
    double max_sim_s;
    /* What a run may spend (SimLimits): a controller's mean compute time
     * per step (--step-ms), and the CPU time of a whole run (--max-cpu),
     * C work done for a script included. */
    double step_limit_s, max_cpu_s;
    /* The controllers to fail at a time, by name (the caller's array). */
    const ScriptDoom *doom;
    int ndoom;
} ScriptOpts;

/* trust 0, budget 2e6 (about 10 ms of Lua per 1 ms step), load_budget 50e6
 * (well under a second), mem_cap 64 MiB, the data dir the program was
 * built with, print to stdout, no limit on simulated time, 100 ms per
 * controller step, an hour of CPU time per run. */
void script_opts_default(ScriptOpts *o);

/* Where the scenario file path names: path itself when it is absolute or
 * readable from here, else the shipped file data_dir/path when that is
 * readable ("scenarios/paper_class_a.lua" from any directory, in buf of
 * len bytes), else path (whose open then fails and says so). */
const char *script_find_scenario(const char *path, const char *data_dir, char *buf, size_t len);

typedef struct Script Script;

/* NULL with a message when the state cannot be made (out of memory). */
Script *script_new(const ScriptOpts *o, char *err, size_t errlen);
void script_free(Script *s);

/* Loads a scenario file into *scn: defaults first, then the table the file
 * returns.  Returns 0; 2 for bad input (missing file, unknown or ill-typed
 * field, value out of range); 3 for a Lua error, a syntax error or a limit.
 * err gets one line: "scenarios/x.lua:4: road.speed: -3 is out of range
 * [0.5, 60] m/s".  Plugin parameters stay in the Script for script_make_ctrl.
 * A file that returns nothing but called cablab.run is a program: it has
 * done its work, and script_is_program says so. */
int script_load_scenario(Script *s, const char *path, Scenario *scn, char *err, size_t errlen);

/* Makes the controller `name` of the loaded scenario for a truck m.
 * ".lua" names are searched beside the scenario file, then as given, then in
 * plugins/ and lua/ (current dir, then the data dir).  NULL with a message;
 * script_status then tells 2 from 3. */
Ctrl *script_make_ctrl(Script *s, const Scenario *scn, const Model *m, const char *name,
                       char *err, size_t errlen);

/* Applies `path=value` to scn (scenario_set_text) or, when path names a
 * plugin's parameter ("skyhook.c_sky=3000"), to that plugin's parameters.
 * Returns 0, or 2 with a message. */
int script_set_text(Script *s, Scenario *scn, const char *assignment, char *err, size_t errlen);

/* A vehicle set is a Lua file that returns a table of vehicle fields
 * (params_fields), as `vehicle = require "vehicles.NAME"` or the shorthand
 * `vehicle = "NAME"` in a scenario uses it.  A set made by `cablab
 * calibrate` also holds VEHICLE_SET_META = {...}: how it was fitted. */
#define VEHICLE_SET_META "calibration"

/* Loads the vehicle set `name` into p (which holds defaults or earlier
 * values): a name is the module vehicles.NAME, looked for where require
 * looks (lua/vehicles/NAME.lua here or in the data dir, among others); a
 * name ending in ".lua" is a file path.  When meta is not NULL, the set's
 * VEHICLE_SET_META table is read into meta_base by those fields.  Returns 0,
 * or 2/3 with a message (script_status). */
int script_load_vehicle(Script *s, const char *name, Params *p, const Field *meta, void *meta_base, char *err,
                        size_t errlen);

/* The status (2 or 3) of the last failure. */
int script_status(const Script *s);

/* The files the last load read (scenario, plugins, modules), for watching. */
int script_nfiles(const Script *s);
const char *script_file(const Script *s, int i);

/* Writes a line a script printed to f, its control bytes escaped when f is
 * a terminal (an escape sequence in a script's output must not drive the
 * user's terminal); a file or pipe gets the bytes as they are. */
void script_put_line(FILE *f, const char *line);

/* 1 if the last scenario file was a program (it ran cablab.run itself). */
int script_is_program(const Script *s);

#endif
