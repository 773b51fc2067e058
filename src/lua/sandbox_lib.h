/*
 * sandbox_lib.h -- charged replacements of the string and table functions
 * whose loops run in C (sandbox_lib.c).  For sandbox_env.c only.
 */
#ifndef CABLAB_SANDBOX_LIB_H
#define CABLAB_SANDBOX_LIB_H

#include <lua.h>

/* Replace, in the string and table library copies at the given indices,
 * the functions whose C loops the count hook cannot see.  Memory errors
 * only. */
void sandbox_open_strlib(lua_State *L, int string_idx);
void sandbox_open_tablib(lua_State *L, int table_idx);

#endif
