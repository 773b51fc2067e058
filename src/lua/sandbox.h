/*
 * sandbox.h -- limits and a safe global environment for untrusted Lua code.
 *
 * Scenario files and plugins come from anywhere (a colleague, a course
 * page), so by default they run with the pure-computation parts of Lua only
 * (docs/security.md): no io, no os beyond clock/time/date, no package, no
 * debug, no bytecode, no file loading.  Limits stop runaway code with a
 * message naming the script: a budget of VM instructions per call, a
 * wall-clock limit per call that grows with the budget, and a cap on the
 * bytes the whole state may hold (a counting allocator).
 *
 * The budget is one counter per state, shared by every coroutine: the count
 * hook charges it on whatever thread fires, and the library functions that
 * can loop in C without returning to the VM (string.rep, table.move, the
 * pattern functions, ...) are replaced in the sandbox by versions that
 * charge it for their work before doing it.  Nothing a script can reach
 * runs with hooks off: finalizers (__gc) are refused and xpcall never runs
 * a message handler for a limit error.
 *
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
    int faulted;           /* the current call ran into a limit: fault holds the message */
    char fault[320];
    int closing;           /* coroutine.close calls nested inside each other */
} Sandbox;

/* A budget saved by sandbox_budget_push, to be handed back to _pop. */
typedef struct SandboxBudget {
    long remaining, budget;
    const char *per;
    double deadline, started;
    int late, faulted;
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

/* The message of the limit the current call ran into, or NULL.  A limit
 * is sticky: every further instruction and every charged or host call of
 * the call fails with it, on whatever coroutine, so a pcall that caught it
 * gains nothing, and a call that returned normally has still failed. */
const char *sandbox_fault(lua_State *L);

/* Makes msg the current call's fault (a limit the host found: the CPU
 * time, the output size) and raises it. */
int sandbox_fail(lua_State *L, const char *msg);

/* Pushes "file:line: " of the nearest Lua function on the call stack (""
 * when there is none): the place to blame for an error raised in C, also
 * when the script called the C function through pcall or another C
 * function, where luaL_where(L, 1) gives nothing. */
void sandbox_where(lua_State *L);

/* Raises the current call's fault, if it has one: the first thing a host
 * function that does real work calls. */
void sandbox_check(lua_State *L);

/* Pushes a fresh environment table for one chunk: the safe subset when
 * trust is 0, everything (through __index to the real globals) when 1.
 * Library tables are copied, so one script cannot patch another's.  The
 * first untrusted environment also points the string metatable's __index
 * at the safe string library, so that ("").rep is the charged one. */
void sandbox_push_env(lua_State *L, int trust);

/* Pushes a shallow copy of the table at idx. */
void sandbox_push_copy(lua_State *L, int idx);

/* ---- files ------------------------------------------------------------- */

/* A source file larger than this is not a scenario or a plugin. */
#define SANDBOX_MAX_SOURCE (16u << 20)

/* Opens path for reading as a source file: never blocking (a FIFO), never
 * a device, at most SANDBOX_MAX_SOURCE bytes, and with nofollow not through
 * a symbolic link in its last component.  Returns the descriptor, or -1
 * with *why set to a reason for a message. */
int sandbox_open_source(const char *path, int nofollow, const char **why);

/* Loads the file at path as text (never bytecode) with chunk name "@name"
 * and the table at env_idx as its _ENV; pushes the function.  Returns
 * LUA_OK, LUA_ERRFILE (message pushed) when the file cannot be read, or the
 * status of luaL_loadbufferx (message pushed). */
int sandbox_load_file(lua_State *L, const char *path, const char *name, int nofollow, int env_idx);

/* Resolves path (realpath) into real and checks that it lies inside one of
 * the directories roots[0..n-1] (each resolved too, "" being the current
 * dir; NULL or missing ones are skipped).  Returns 0 when inside, 1 when
 * outside, -1 when path cannot be resolved (errno). */
int sandbox_path_inside(const char *path, const char *const *roots, int n, char *real, size_t len);

/* ---- text --------------------------------------------------------------- */

/* Copies src into dst (always NUL-terminated) with the bytes a terminal
 * would obey written as Lua escapes: control characters other than \n and
 * \t become "\27", C1 controls (U+0080..U+009F) "\u{9B}", and bytes that are
 * not UTF-8 "\255".  Returns the length written. */
size_t sandbox_escape_text(char *dst, size_t len, const char *src);

/* ---- for the sandbox's library replacements (sandbox_*.c) --------------- */

/* Charges n instructions of work a library function is about to do, or
 * raises the budget error (naming what) when fewer are left. */
void sandbox_charge(lua_State *L, lua_Integer n, const char *what);

/* Runs the C function in upvalue 1 (a library function that uses no
 * upvalues) on the arguments as they are: the tail of a wrapper that
 * checks or charges first. */
int sandbox_call_real(lua_State *L);

/* Replaces t[name] (t at idx) by f, with the old value as f's upvalue 1. */
void sandbox_wrap_field(lua_State *L, int idx, const char *name, lua_CFunction f);

/* Library work is charged one instruction per this many bytes copied or
 * scanned: memcpy and memmem are that much cheaper than a VM instruction. */
#define SANDBOX_BYTES_PER_INSTRUCTION 64

/* Replace, in the string and table library copies at the given indices,
 * the functions whose C loops the count hook cannot see. */
void sandbox_open_strlib(lua_State *L, int string_idx);
void sandbox_open_tablib(lua_State *L, int table_idx);
/* find, match, gmatch and gsub with a matcher that charges each step. */
void sandbox_open_match(lua_State *L, int string_idx);

#endif
