/*
 * sandbox_match.h -- Lua's pattern matcher, charged for each step
 * (sandbox_match.c).  For sandbox_env.c only.
 */
#ifndef CABLAB_SANDBOX_MATCH_H
#define CABLAB_SANDBOX_MATCH_H

#include <lua.h>

/* Replaces find, match, gmatch and gsub in the string library copy at
 * string_idx.  Memory errors only. */
void sandbox_open_match(lua_State *L, int string_idx);

#endif
