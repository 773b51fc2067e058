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
#include "script_opts.h"
#include "vehicle_set.h"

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

/* A ScriptOpts.print for a command whose stdout holds its document
 * (--json): each line to stderr by script_put_line; ud unused. */
void script_print_stderr(void *ud, const char *line);

/* Copies src into dst (len bytes, always NUL-terminated) with every byte a
 * terminal would obey written as a Lua escape; the length written. */
size_t script_escape_text(char *dst, size_t len, const char *src);

/* 1 if the last scenario file was a program (it ran cablab.run itself). */
int script_is_program(const Script *s);

#endif
