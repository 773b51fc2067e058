/*
 * lfields.h -- Lua tables to the core's structs and back, and the input
 * errors a bad table raises (for the files of the scripting layer).
 *
 * An input error is the user's input at fault (an unknown field, a value
 * out of range): the front end exits with 2 for it instead of 3
 * (status.h), even when it passed through the script's own pcall.  Every
 * function here that reads a table raises an input error on bad content,
 * and a memory error; none raises anything else.
 */
#ifndef CABLAB_LFIELDS_H
#define CABLAB_LFIELDS_H

#include <stddef.h>

#include <lua.h>

#include "fields.h"
#include "params.h"

/* Registers the input error's metatable in L: once per state, before any
 * other call here.  Memory errors. */
void lfields_open(lua_State *L);

/* Raises an input error: the message is "<where> <formatted text>", where
 * is a "file:line:" prefix (lfields_where) or another place to blame
 * ("--set"; may be ""). */
int lfields_input_error(lua_State *L, const char *where, const char *fmt, ...);
/* The same about the field at path ("road.speed") of a table whose place
 * is where: when where is the "file:N:" (or "file:") of a file the Script
 * loaded, the message names the line, from N on, that writes the field (a
 * table constructor keeps no line numbers of its own); else where. */
int lfields_field_error(lua_State *L, const char *where, const char *path, const char *fmt, ...);
/* 1 if the value at idx is an input error; its message is then pushed. */
int lfields_input_message(lua_State *L, int idx);

/* Pushes and returns "file:line: " of the nearest Lua function calling
 * the running C function (lua_getinfo on the caller's level; "" when there
 * is none).  The string stays on the stack, so it stays alive. */
const char *lfields_where(lua_State *L);

/* Marks the table at idx as made by cablab.scenario at where (a
 * "file:line:" kept with the mark), or by cablab.controller.  Memory
 * errors. */
void lfields_mark_scenario(lua_State *L, int idx, const char *where);
void lfields_mark_controller(lua_State *L, int idx);
/* The "file:line:" of the cablab.scenario call that made the table at idx,
 * or NULL if it was not made by cablab.scenario.  Cannot fail. */
const char *lfields_scenario_where(lua_State *L, int idx);
/* 1 if the value at idx was made by cablab.controller.  Cannot fail. */
int lfields_is_controller(lua_State *L, int idx);

/* For a controller name ending in ".lua", its file stem ("plugins/sky.lua"
 * -> "sky"): the lane's name and the scenario key of its parameters.
 * Returns 0, or -1 when name is not a .lua name or the stem does not fit. */
int lfields_ctrl_stem(const char *name, char *stem, size_t len);

/* Sets every key of the table at idx on the struct at base by fields
 * (names prefixed by prefix in messages); keys listed in skip (NULL-ended,
 * may be NULL) are the caller's and pass.  Raises an input error naming
 * the field, prefixed by where. */
void lfields_fill(lua_State *L, int idx, const Field *fields, void *base, const char *prefix, const char *where,
                  const char *const *skip);
/* Sets field f of base from the value at v. */
void lfields_set(lua_State *L, const Field *f, void *base, int v, const char *prefix, const char *where);

/* Sets p from the vehicle table at idx (a scenario's `vehicle = {...}` or
 * a vehicle set's file).  Its key VEHICLE_SET_META is not a parameter: a
 * calibrated set records there how it was fitted, and when meta is not
 * NULL that table is read into meta_base by the fields meta. */
void lfields_to_vehicle(lua_State *L, int idx, Params *p, const Field *meta, void *meta_base, const char *where);

/* Pushes a table of the fields of the struct at base ({name = value}). */
void lfields_push(lua_State *L, const Field *fields, const void *base);

#endif
