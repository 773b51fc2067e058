/*
 * sandbox_budget.c -- the counting allocator, the instruction budget and
 * the limits every call of a sandboxed state runs under.
 *
 * The count hook charges one shared counter per state, whatever thread
 * fires it; a limit, once met, is the call's fault and is raised again at
 * every further tick and charged call (sandbox_budget.h).  This file knows
 * nothing of environments or libraries: sandbox_env.c and the library
 * replacements (sandbox_lib.c, sandbox_match.c) are built on it.
 */
#include "sandbox_budget.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <lauxlib.h>
#include <lualib.h>

/* The time a call may take, per instruction of its budget: several times
 * what the VM needs for plain code, so only work hidden inside library
 * calls (string.rep, table.concat of huge strings) runs into it. */
#define SANDBOX_S_PER_INSTRUCTION 40e-9
#define SANDBOX_MIN_S 2.0      /* and never less: a budget is not a real-time deadline */
/* Allocations this large look at the clock (small ones are too many, and
 * too cheap to hide much work). */
#define SANDBOX_TIMED_ALLOC 4096
static double now_s(void);
static double call_time_s(const Sandbox *sb);

Sandbox *sandbox_of(lua_State *L)
{
    void *ud;
    lua_getallocf(L, &ud);
    return ud;
}

static void *sandbox_alloc(void *ud, void *ptr, size_t osize, size_t nsize)
{
    Sandbox *sb = ud;
    /* for a new block osize is a type tag, not a size */
    size_t old = ptr ? osize : 0;
    if (nsize == 0) {
        free(ptr);
        sb->used -= old;
        return NULL;
    }
    /* Lua requires that shrinking never fails, so only growth is refused:
     * beyond the cap, or past the call's time (the count hook cannot see a
     * library call that builds megabytes, but it allocates them) */
    if (nsize > old && sb->used - old + nsize > sb->cap) return NULL;
    if (nsize > old && nsize >= SANDBOX_TIMED_ALLOC && now_s() > sb->deadline) {
        sb->late = 1;
        return NULL;
    }
    void *p = realloc(ptr, nsize);
    if (p) sb->used = sb->used - old + nsize;
    return p;
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* The wall time a call with this budget may take. */
static double call_time_s(const Sandbox *sb)
{
    double t = (double)sb->budget * SANDBOX_S_PER_INSTRUCTION;
    return t > SANDBOX_MIN_S ? t : SANDBOX_MIN_S;
}

static void sandbox_hook(lua_State *L, lua_Debug *ar);

/* The events a thread's hook asks for: the ticks, and Lua's call, line and
 * return events while someone watches them. */
static int hook_mask(const Sandbox *sb)
{
    return LUA_MASKCOUNT | (sb->on_event ? LUA_MASKCALL | LUA_MASKLINE | LUA_MASKRET : 0);
}

void sandbox_watch(lua_State *L, void (*f)(lua_State *L, lua_Debug *ar))
{
    Sandbox *sb = sandbox_of(L);
    sb->on_event = f;
    lua_sethook(L, sandbox_hook, hook_mask(sb), lua_gethookcount(L));
}

/* Raises the current call's fault from now on: every tick of every
 * thread (the hook of this one fires at once) and every charged call. */
static int raise_fault(lua_State *L, Sandbox *sb)
{
    lua_sethook(L, sandbox_hook, LUA_MASKCOUNT, 1);
    lua_pushstring(L, sb->fault);
    return lua_error(L);
}

int sandbox_fail(lua_State *L, const char *msg)
{
    Sandbox *sb = sandbox_of(L);
    if (!sb->faulted) snprintf(sb->fault, sizeof sb->fault, "%s", msg);
    sb->faulted = 1;
    return raise_fault(L, sb);
}

const char *sandbox_fault(lua_State *L)
{
    Sandbox *sb = sandbox_of(L);
    return sb->faulted ? sb->fault : NULL;
}

void sandbox_where(lua_State *L)
{
    lua_Debug ar;
    for (int level = 1; lua_getstack(L, level, &ar); level++) {
        lua_getinfo(L, "Sl", &ar);
        if (ar.currentline > 0) {
            lua_pushfstring(L, "%s:%d: ", ar.short_src, ar.currentline);
            return;
        }
    }
    lua_pushliteral(L, "");
}

void sandbox_check(lua_State *L)
{
    Sandbox *sb = sandbox_of(L);
    if (sb->faulted) raise_fault(L, sb);
}

/* Pushes "instruction budget exceeded (...)" or "time limit exceeded (...)"
 * after the where prefix and makes it the call's fault. */
static int sandbox_limit_error(lua_State *L, const Sandbox *sb, const char *where, const char *by)
{
    if (now_s() > sb->deadline)
        lua_pushfstring(L, "%stime limit exceeded (%f s for a budget of %I instructions %s)", where,
                        call_time_s(sb), (lua_Integer)sb->budget, sb->per);
    else
        lua_pushfstring(L, "%sinstruction budget exceeded (%I %s)%s%s", where, (lua_Integer)sb->budget, sb->per,
                        by ? " in " : "", by ? by : "");
    return sandbox_fail(L, lua_tostring(L, -1));
}

/* The budget or the time of the current call is used up. */
int sandbox_spent(const Sandbox *sb) { return sb->remaining <= 0 || now_s() > sb->deadline; }

/* Charges a tick to the shared counter, whatever thread fires: a thread
 * of its own per coroutine must not mean a budget of its own. */
static void sandbox_hook(lua_State *L, lua_Debug *ar)
{
    Sandbox *sb = sandbox_of(L);
    if (ar->event != LUA_HOOKCOUNT) {
        /* no tick: nothing is charged for a watcher's events */
        if (!sb->on_event) lua_sethook(L, sandbox_hook, LUA_MASKCOUNT, lua_gethookcount(L));
        else if (!sb->faulted) sb->on_event(L, ar);
        return;
    }
    int exhausted = lua_gethookcount(L) == 1;
    if (sb->faulted) raise_fault(L, sb);
    if (!exhausted) sb->remaining -= SANDBOX_TICK;
    if (!sandbox_spent(sb)) {
        if (exhausted) lua_sethook(L, sandbox_hook, hook_mask(sb), SANDBOX_TICK);
        return;
    }
    lua_getinfo(L, "Sl", ar);
    char where[LUA_IDSIZE + 24];
    snprintf(where, sizeof where, "%s:%d: ", ar->short_src, ar->currentline);
    sandbox_limit_error(L, sb, where, NULL);
}

void sandbox_charge(lua_State *L, lua_Integer n, const char *what)
{
    Sandbox *sb = sandbox_of(L);
    if (sb->faulted) raise_fault(L, sb);
    /* past the call's time too: a coroutine tree must stop growing then */
    if (n < sb->remaining && now_s() <= sb->deadline) {
        if (n > 0) sb->remaining -= (long)n;
        return;
    }
    if (n >= sb->remaining) sb->remaining = 0;
    sandbox_where(L);
    sandbox_limit_error(L, sb, lua_tostring(L, -1), what);
}

/* Runs inside lua_pcall so that running out of memory is an error, not a panic. */
static int sandbox_setup(lua_State *L)
{
    luaL_openlibs(L);
    /* getmetatable("") would hand out the shared string library */
    lua_pushliteral(L, "");
    if (lua_getmetatable(L, -1)) {
        lua_pushliteral(L, "locked");
        lua_setfield(L, -2, "__metatable");
    }
    return 0;
}

lua_State *sandbox_state_new(Sandbox *sb)
{
    lua_State *L = lua_newstate(sandbox_alloc, sb);
    if (!L) return NULL;
    sb->deadline = HUGE_VAL;     /* until a call sets one */
    lua_pushcfunction(L, sandbox_setup);
    if (lua_pcall(L, 0, 0, 0) != LUA_OK) {
        lua_close(L);
        return NULL;
    }
    lua_sethook(L, sandbox_hook, LUA_MASKCOUNT, SANDBOX_TICK);
    return L;
}

void sandbox_errmem_message(lua_State *L, const char *name, char *buf, size_t len)
{
    Sandbox *sb;
    lua_getallocf(L, (void **)&sb);
    if (sb->late)
        snprintf(buf, len, "%.160s: time limit exceeded (%.1f s for a budget of %ld instructions %s)", name,
                 call_time_s(sb), sb->budget, sb->per);
    else
        snprintf(buf, len, "%.160s: memory limit exceeded (%zu MiB for all scripts)", name, sb->cap >> 20);
}

SandboxBudget sandbox_budget_push(lua_State *L, long n, const char *per)
{
    Sandbox *sb;
    lua_getallocf(L, (void **)&sb);
    SandboxBudget saved = { sb->remaining, sb->budget, sb->per, sb->deadline, now_s(), sb->late, sb->faulted };
    sb->late = sb->faulted = sb->closing = 0;
    sb->remaining = sb->budget = n;
    sb->per = per;
    sb->deadline = saved.started + call_time_s(sb);
    if (sb->on_deadline) sb->on_deadline(sb->deadline);
    return saved;
}

void sandbox_budget_pop(lua_State *L, SandboxBudget saved)
{
    Sandbox *sb;
    lua_getallocf(L, (void **)&sb);
    sb->remaining = saved.remaining;
    sb->budget = saved.budget;
    sb->per = saved.per;
    sb->late = saved.late;
    sb->faulted = saved.faulted;
    /* the outer call's clock does not run while the inner one works */
    sb->deadline = saved.deadline + (now_s() - saved.started);
    if (sb->on_deadline) sb->on_deadline(sb->deadline);
}

double sandbox_clock_stop(lua_State *L)
{
    Sandbox *sb;
    lua_getallocf(L, (void **)&sb);
    double left = sb->deadline - now_s();
    sb->deadline = HUGE_VAL;
    if (sb->on_deadline) sb->on_deadline(sb->deadline);
    return left;
}

void sandbox_clock_go(lua_State *L, double left)
{
    Sandbox *sb;
    lua_getallocf(L, (void **)&sb);
    sb->deadline = now_s() + left;
    if (sb->on_deadline) sb->on_deadline(sb->deadline);
}

int sandbox_call_real(lua_State *L)
{
    /* called in this frame, not through lua_call: its errors then name the
     * script's line and the function as the script called it */
    lua_CFunction f = lua_tocfunction(L, lua_upvalueindex(1));
    return f(L);
}

void sandbox_wrap_field(lua_State *L, int idx, const char *name, lua_CFunction f)
{
    idx = lua_absindex(L, idx);
    lua_getfield(L, idx, name);
    lua_pushcclosure(L, f, 1);
    lua_setfield(L, idx, name);
}
