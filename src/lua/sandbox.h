/*
 * sandbox.h -- limits and a safe global environment for untrusted Lua code.
 *
 * Scenario files and plugins come from anywhere (a colleague, a course
 * page), so by default they run with the pure-computation parts of Lua only
 * (SPEC 7, docs/security.md): no io, no os beyond clock/time/date, no
 * package, no debug, no bytecode, no file loading.  Limits stop runaway
 * code with a message naming the script: a budget of VM instructions per
 * call (a count hook), a wall-clock limit per call that grows with the
 * budget (the same hook: one instruction can be a string.rep of megabytes),
 * and a cap on the bytes the whole state may hold (a counting allocator).
 * Budgets nest: a controller step started from inside a scenario program
 * gets its own budget, and the program's resumes after, its clock moved on
 * by the time the inner call took.
 */
#ifndef CABLAB_SANDBOX_H
#define CABLAB_SANDBOX_H

#include <stddef.h>

#include <lua.h>

typedef struct Sandbox {
    size_t used, cap;      /* bytes held by the state, and the ceiling */
    long remaining;        /* VM instructions left in the current call */
    long budget;           /* what the current call started with (messages) */
    const char *per;       /* "to load a file", "per call; raise it with --budget" */
    double deadline;       /* monotonic seconds: the current call must end by then */
    int late;              /* the allocator refused memory because the time was up */
} Sandbox;

/* A budget saved by sandbox_budget_push, to be handed back to _pop. */
typedef struct SandboxBudget {
    long remaining, budget;
    const char *per;
    double deadline, started;
    int late;
} SandboxBudget;

/* A new state with the standard libraries, the allocator capped at sb->cap
 * and the budget hook installed (inherited by every coroutine).  NULL when
 * out of memory. */
lua_State *sandbox_state_new(Sandbox *sb);

/* "NAME: memory limit exceeded (...)" or, when the allocator refused
 * because the call's time was up, "NAME: time limit exceeded (...)": the
 * message of a LUA_ERRMEM from this state. */
void sandbox_errmem_message(lua_State *L, const char *name, char *buf, size_t len);

/* Starts a call with n instructions; returns what to restore afterwards. */
SandboxBudget sandbox_budget_push(lua_State *L, long n, const char *per);
void sandbox_budget_pop(lua_State *L, SandboxBudget saved);

/* Pushes a fresh environment table for one chunk: the safe subset when
 * trust is 0, everything (through __index to the real globals) when 1.
 * Library tables are copied, so one script cannot patch another's. */
void sandbox_push_env(lua_State *L, int trust);

/* Loads the file at path as text (never bytecode) with chunk name "@path"
 * and the table at env_idx as its _ENV; pushes the function.  Returns
 * LUA_OK, LUA_ERRFILE (message pushed) when the file cannot be read, or the
 * status of luaL_loadbufferx (message pushed). */
int sandbox_load_file(lua_State *L, const char *path, int env_idx);

#endif
