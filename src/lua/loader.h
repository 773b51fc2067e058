/*
 * loader.h -- how a Script loads files and runs Lua work from C (for the
 * files of the scripting layer; script.h is the public face).
 *
 * Files are loaded each into its own sandboxed environment (cablab,
 * require, print); require and plugins are found on one search path
 * beside the scenario and in the data dir.  The loader_* functions that
 * take a lua_State run inside a protected call and raise on failure
 * (input errors, lfields.h, for the user's mistakes); loader_protect is
 * the protected call, and the functions taking a Script run protected.
 */
#ifndef CABLAB_LOADER_H
#define CABLAB_LOADER_H

#include <stddef.h>

#include <lua.h>

#include "ctrl.h"
#include "model.h"
#include "params.h"
#include "scenario.h"
#include "script_state.h"

/* Makes the table on top of L (popped) the cablab module every file's
 * environment gets a copy of.  Once per state. */
void loader_set_module(lua_State *L);

/* Runs f(ud, arg) protected on L with the load budget, arg being the value
 * at index arg of the caller (nil when 0).  Returns 0, or 2 (an input
 * error) / 3 (any other error, a limit) with one line in err and s->status
 * set; what names the file for a memory error. */
int loader_protect(Script *s, lua_State *L, lua_CFunction f, void *ud, int arg, const char *per, const char *what,
                   char *err, size_t errlen);

/* Copies src into dst as one line a person can read: no control bytes
 * (sandbox_escape_text), newlines and tabs as spaces. */
void loader_copy_line(char *dst, size_t len, const char *src);

/* Sets s->tree from s->dir: the nearest of the scenario's folder and the
 * folders above it (at most two up) that has plugins/, lua/ or scenarios/,
 * so that a scenario names "plugins/skyhook.lua" as its tree lays it out,
 * wherever the command runs from; "" when there is none. */
void loader_find_tree(Script *s);

/* Loads path into a new environment whose require uses the module table
 * at modules (0: a new one) and pushes the function.  The first file of a
 * load is the scenario the user named, which defines the folder a
 * sandboxed script may load files from.  Raises an input error for a file
 * that cannot be read or lies outside those folders, an error for a
 * syntax error. */
void loader_load_file(Script *s, lua_State *L, const char *path, int modules);

/* Makes the controller `name` for a run of scn on truck m: a built-in
 * through scenario_ctrl_new, a ".lua" name as a Lua controller, its
 * parameters from the scenario table at index tbl of L (0: none) over the
 * plugin's defaults.  Runs protected: NULL with a one-line message and
 * *status (2 or 3) on failure.  The controller does not hold the Script
 * (luactrl_retain). */
Ctrl *loader_ctrl_new(Script *s, lua_State *L, int tbl, const Scenario *scn, const Model *m, const char *name,
                      int *status, char *err, size_t errlen);

/* Sets the parameter stem.key of the last loaded scenario's plugin to
 * value (a number, true/false, else the text), remembered as given on the
 * command line.  Runs protected: 0, or a status with a message. */
int loader_set_param(Script *s, const char *stem, const char *key, const char *value, char *err, size_t errlen);

/* Pushes the table of the vehicle set `name` (script_load_vehicle says
 * how it is found); raises an input error naming it, prefixed by where,
 * when there is none. */
void loader_push_vehicle_set(lua_State *L, const char *name, const char *where);

#endif
