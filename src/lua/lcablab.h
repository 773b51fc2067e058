/*
 * lcablab.h -- the `cablab` Lua module (for the files of the scripting
 * layer; what it offers a script is docs/lua-api.md).
 */
#ifndef CABLAB_LCABLAB_H
#define CABLAB_LCABLAB_H

#include <lua.h>

#include "scenario.h"

/* Pushes the module table.  Memory errors. */
int luaopen_cablab(lua_State *L);

/* Fills scn (which holds defaults or earlier values) from the scenario
 * table at idx, checking every key against the scenario's sections; a
 * vehicle given by name is loaded as a vehicle set.  Raises an input error
 * naming the field path, prefixed by where. */
void lcablab_to_scenario(lua_State *L, int idx, Scenario *scn, const char *where);

#endif
