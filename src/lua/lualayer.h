/*
 * lualayer.h -- what the parts of the scripting layer share among
 * themselves (not part of the public interface, which is script.h).
 *
 * script.c owns the state and the files; lcablab.c is the `cablab` module
 * and the table-to-Scenario walker; luactrl.c turns a cablab.controller
 * table into a Ctrl.  Errors that are the user's input (an unknown field, a
 * value out of range) are raised as "input errors" so that the front end
 * can exit with 2 instead of 3 (status.h), even when they pass through the
 * script's own pcall.
 */
#ifndef CABLAB_LUALAYER_H
#define CABLAB_LUALAYER_H

#include <stddef.h>

#include <lua.h>

#include "ctrl.h"
#include "model.h"
#include "scenario.h"
#include "script.h"
#include "status.h"


/* The Script that owns L (any of its threads). */
Script *script_of(lua_State *L);
const ScriptOpts *script_opts(const Script *s);

/* Makes the controller `name` for a run of scn, taking plugin parameters
 * from the scenario table at index tbl of L (0: none).  Runs protected;
 * NULL with a one-line message and *status (2 or 3) on failure. */
Ctrl *script_ctrl_new(Script *s, lua_State *L, int tbl, const Scenario *scn, const Model *m,
                      const char *name, int *status, char *err, size_t errlen);

/* Records that the file being loaded ran cablab.run (a program). */
void script_note_run(Script *s);

/* Adds the simulated seconds a cablab.run or cablab.road call asks for;
 * -1 when that takes the Script over ScriptOpts.max_sim_s. */
int script_charge_sim(Script *s, double seconds);

/* Keeps the Script alive while a controller of it lives (script_free only
 * drops the owner's reference). */
void script_retain(Script *s);
void script_release(Script *s);

/* Raises an input error: the message is "<where> <formatted text>", where
 * is a "file:line:" prefix (may be ""). */
int lcablab_input_error(lua_State *L, const char *where, const char *fmt, ...);
/* 1 if the value at idx is an input error; its message is then pushed. */
int lcablab_input_message(lua_State *L, int idx);

/* Fills scn (which holds defaults or earlier values) from the scenario
 * table at idx, checking every key against the scenario's sections; raises an
 * input error naming the field path, prefixed by where. */
void lcablab_to_scenario(lua_State *L, int idx, Scenario *scn, const char *where);

/* Sets p from the vehicle table at idx (a scenario's `vehicle = {...}` or
 * a vehicle set's file).  Its key VEHICLE_SET_META is not a parameter: a
 * calibrated set records there how it was fitted, and when meta is not
 * NULL that table is read into meta_base by the fields meta. */
void lcablab_to_vehicle(lua_State *L, int idx, Params *p, const Field *meta, void *meta_base, const char *where);

/* Pushes the table of the vehicle set `name` (see script_load_vehicle);
 * raises an input error naming it when there is none. */
void script_push_vehicle_set(lua_State *L, const char *name, const char *where);

/* The "file:line:" of the cablab.scenario call that made the table at idx,
 * or NULL if it was not made by cablab.scenario. */
const char *lcablab_scenario_where(lua_State *L, int idx);

/* 1 if the value at idx was made by cablab.controller. */
int lcablab_is_controller(lua_State *L, int idx);

/* For a controller name ending in ".lua", its file stem ("plugins/sky.lua"
 * -> "sky"): the lane's name and the scenario key of its parameters.
 * Returns 0, or -1 when name is not a .lua name or the stem does not fit. */
int lcablab_ctrl_stem(const char *name, char *stem, size_t len);

/* Pushes a table of the fields of the struct at base ({name = value}). */
void lcablab_push_fields(lua_State *L, const Field *fields, const void *base);


int luaopen_cablab(lua_State *L);

/* The controller described by the cablab.controller table at ctrl_idx of L
 * (an instance loaded for this lane), with self.params already merged; the
 * file names it in messages.  Calls init.  Runs inside a protected call:
 * raises on failure. */
Ctrl *luactrl_new(lua_State *L, int ctrl_idx, const char *name, const char *file);

/* A controller that leaves its state (handed to a Sim outside it) keeps its
 * Script alive; one that a cablab.run inside the state made must not, or
 * the state and the controller would hold each other for ever.  No-op for
 * built-in controllers. */
void luactrl_retain(Ctrl *c);

/* 1 while a Lua controller's step runs on this thread. */
int luactrl_in_step(void);

#endif
