/*
 * sandbox_env.h -- the global environment of an untrusted chunk.
 *
 * Built by allow-list: the pure-computation parts of Lua (docs/security.md),
 * with the library functions whose loops the count hook cannot see replaced
 * by charged ones (sandbox_lib.h, sandbox_match.h) and a few base functions
 * replaced so that no script code ever runs with hooks off.  Every call
 * raises only a memory error.
 */
#ifndef CABLAB_SANDBOX_ENV_H
#define CABLAB_SANDBOX_ENV_H

#include <lua.h>

/* Pushes a fresh environment table for one chunk: the safe subset when
 * trust is 0, everything (through __index to the real globals) when 1.
 * Library tables are copied, so one script cannot patch another's.  The
 * first untrusted environment also points the string metatable's __index
 * at the safe string library, so that ("").rep is the charged one. */
void sandbox_push_env(lua_State *L, int trust);

/* Pushes a shallow copy of the table at idx. */
void sandbox_push_copy(lua_State *L, int idx);

#endif
