/*
 * sandbox_budget.h -- the limits of a sandboxed Lua state: a counting
 * allocator, a budget of VM instructions per call and a wall-clock limit
 * per call that grows with the budget (sandbox.h tells the whole story).
 *
 * The budget is one counter per state, shared by every coroutine: the count
 * hook charges it on whatever thread fires, and a host or library function
 * that loops in C charges it for its work before doing it
 * (sandbox_charge).  Budgets nest: a controller step started from inside a
 * scenario program gets its own budget, and the program's resumes after,
 * its clock moved on by the time the inner call took.
 *
 * Thread rules: a state and its Sandbox belong to one thread at a time.
 */
#ifndef CABLAB_SANDBOX_BUDGET_H
#define CABLAB_SANDBOX_BUDGET_H

#include <stddef.h>

#include <lua.h>

/* The hook runs every SANDBOX_TICK instructions: often enough that the
 * clock is read before a hundred calls of string.rep can pile up, rarely
 * enough to cost about a percent. */
#define SANDBOX_TICK 100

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
    /* Told each call's deadline as it starts and as an inner call hands
     * back (may be NULL): a watchdog outside the state (contain.h) kills
     * a call that overstays it in C, where no hook can stop it. */
    void (*on_deadline)(double deadline);
    /* Given Lua's call, line and return events while set (sandbox_watch). */
    void (*on_event)(lua_State *L, lua_Debug *ar);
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

/* Stops the current call's clock while C work it asked for runs (a
 * program's cablab.run: that simulation is charged to the run's own
 * limits, --max-sim and --max-cpu, and is no Lua the clock must bound);
 * returns the time the call had left, to hand to sandbox_clock_go.
 * Inner calls (a Lua controller's step) still get their own deadlines. */
double sandbox_clock_stop(lua_State *L);
void sandbox_clock_go(lua_State *L, double left);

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

/* Hands Lua's call, line and return events of L's threads to f besides
 * the count hook's ticks, from now on (f NULL: no more).  A thread that
 * inherited the events drops them at its next one once f is NULL.  f runs
 * inside the hook: it may raise errors (memory) but must not call Lua. */
void sandbox_watch(lua_State *L, void (*f)(lua_State *L, lua_Debug *ar));

/* Raises the current call's fault, if it has one: the first thing a host
 * function that does real work calls. */
void sandbox_check(lua_State *L);

/* The Sandbox of L (the allocator's data): for the sandbox's own files. */
Sandbox *sandbox_of(lua_State *L);

/* 1 when the budget or the time of the current call is used up. */
int sandbox_spent(const Sandbox *sb);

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

#endif
