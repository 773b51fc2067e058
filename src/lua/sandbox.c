/*
 * sandbox.c -- the counting allocator, the instruction budget and the safe
 * environment of untrusted chunks.
 *
 * The environment is built by allow-list, never by deleting names from the
 * real globals: a name that a future Lua adds is then absent, not open.
 * The safe libraries are built once per state (registry) and every
 * environment gets copies of them.  A few base functions are replaced so
 * that no script code ever runs with hooks off (Lua calls finalizers and
 * xpcall's message handler so): setmetatable refuses __gc, xpcall runs its
 * handler after the error has unwound and never for a limit error.
 */
#include "sandbox.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <lauxlib.h>
#include <lualib.h>

#include "contain.h"

/* The hook runs every SANDBOX_TICK instructions: often enough that the
 * clock is read before a hundred calls of string.rep can pile up, rarely
 * enough to cost about a percent. */
#define SANDBOX_TICK 100
/* The time a call may take, per instruction of its budget: several times
 * what the VM needs for plain code, so only work hidden inside library
 * calls (string.rep, table.concat of huge strings) runs into it. */
#define SANDBOX_S_PER_INSTRUCTION 40e-9
#define SANDBOX_MIN_S 2.0      /* and never less: a budget is not a real-time deadline */
/* Allocations this large look at the clock (small ones are too many, and
 * too cheap to hide much work). */
#define SANDBOX_TIMED_ALLOC 4096
/* coroutine.close runs the pending __close handlers of the coroutine on
 * the C stack, and a handler that closes another coroutine nests: Lua
 * 5.4.4 does not count those levels, and 30 000 of them overflow the C
 * stack.  Far more than any real script nests. */
#define SANDBOX_MAX_CLOSING 200
/* What making or resuming a coroutine costs: a new thread starts with a
 * fresh hook count, so up to a tick of its work would go uncharged. */
#define SANDBOX_COROUTINE_COST SANDBOX_TICK

/* registry key of the table of safe libraries */
static const char sandbox_libs_key = 0;

static double now_s(void);
static double call_time_s(const Sandbox *sb);

static Sandbox *sandbox_of(lua_State *L)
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
static int sandbox_spent(const Sandbox *sb) { return sb->remaining <= 0 || now_s() > sb->deadline; }

/* Charges a tick to the shared counter, whatever thread fires: a thread
 * of its own per coroutine must not mean a budget of its own. */
static void sandbox_hook(lua_State *L, lua_Debug *ar)
{
    Sandbox *sb = sandbox_of(L);
    int exhausted = lua_gethookcount(L) == 1;
    if (sb->faulted) raise_fault(L, sb);
    if (!exhausted) sb->remaining -= SANDBOX_TICK;
    if (!sandbox_spent(sb)) {
        if (exhausted) lua_sethook(L, sandbox_hook, LUA_MASKCOUNT, SANDBOX_TICK);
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
    contain_publish_deadline(sb->deadline);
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
    contain_publish_deadline(sb->deadline);
}

static const char *const safe_base[] = {
    "assert", "error", "getmetatable", "ipairs", "next", "pairs", "pcall", "print",
    "rawequal", "rawget", "rawlen", "rawset", "select", "setmetatable", "tonumber",
    "tostring", "type", "xpcall", "_VERSION", NULL
};
static const char *const safe_libs[] = { "string", "table", "math", "utf8", "coroutine", NULL };
static const char *const safe_os[] = { "clock", "time", "date", NULL };
/* names that are closed on purpose (the rest of the world is just absent) */
static const char *const closed_globals[] = { "io", "debug", "package", "dofile", "loadfile", NULL };
static const char *const closed_os[] = { "execute", "exit", "getenv", "remove", "rename", "tmpname",
                                         "setlocale", NULL };
/* what collectgarbage may do: look and help, never stop or retune the collector */
static const char *const safe_gc[] = { "count", "collect", "step", "isrunning", NULL };
/* the coroutine functions that start a thread's work, charged a tick each */
static const char *const charged_coroutine[] = { "create", "wrap", "resume", NULL };

/* copies the named fields (all when names is NULL) of the table at src
 * into a new table left on the stack */
static void copy_fields(lua_State *L, int src, const char *const *names)
{
    src = lua_absindex(L, src);
    lua_newtable(L);
    if (names) {
        for (int i = 0; names[i]; i++) {
            lua_getfield(L, src, names[i]);
            lua_setfield(L, -2, names[i]);
        }
        return;
    }
    for (lua_pushnil(L); lua_next(L, src);) {   /* key, value -> key */
        lua_pushvalue(L, -2);
        lua_insert(L, -2);
        lua_rawset(L, -4);
    }
}

void sandbox_push_copy(lua_State *L, int idx) { copy_fields(L, idx, NULL); }

int sandbox_call_real(lua_State *L)
{
    /* called in this frame, not through lua_call: its errors then name the
     * script's line and the function as the script called it */
    lua_CFunction f = lua_tocfunction(L, lua_upvalueindex(1));
    return f(L);
}

/* load(chunk [, name [, mode [, env]]]) with mode forced to text and the
 * calling script's environment as the default env */
static int safe_load(lua_State *L)
{
    int n = lua_gettop(L);
    if (n >= 3 && !lua_isnil(L, 3) && strchr(luaL_checkstring(L, 3), 'b'))
        return luaL_error(L, "load: binary chunks are refused in the sandbox (run with --trust)");
    lua_settop(L, 4);
    if (n < 4) {
        lua_pushvalue(L, lua_upvalueindex(2));
        lua_replace(L, 4);
    }
    lua_pushliteral(L, "t");
    lua_replace(L, 3);
    return sandbox_call_real(L);
}

/* A full collection walks every byte the state holds: charged for them. */
static int safe_collectgarbage(lua_State *L)
{
    if (luaL_checkoption(L, 1, "collect", safe_gc) == 1)
        sandbox_charge(L, (lua_Integer)(sandbox_of(L)->used / SANDBOX_BYTES_PER_INSTRUCTION), "collectgarbage");
    return sandbox_call_real(L);
}

/* Lua runs finalizers with hooks off (also at lua_close), where no limit
 * can stop them; an object is marked for finalization when it gets a
 * metatable with a __gc field (even false: the field is looked up again
 * when the object dies), so refusing that here closes the door. */
static int safe_setmetatable(lua_State *L)
{
    if (lua_type(L, 2) == LUA_TTABLE) {
        lua_pushliteral(L, "__gc");
        int gc = lua_rawget(L, 2) != LUA_TNIL;
        lua_pop(L, 1);
        if (gc)
            return luaL_error(L, "setmetatable: __gc finalizers are refused in the sandbox (they run outside "
                                 "every limit; run with --trust)");
    }
    return sandbox_call_real(L);
}

/* The metatables the host made with luaL_newmetatable (input errors,
 * simulation handles) are not handed out: with one, a script could forge
 * the host's objects. */
static int safe_getmetatable(lua_State *L)
{
    luaL_checkany(L, 1);
    if (!lua_getmetatable(L, 1)) {
        lua_pushnil(L);
        return 1;
    }
    lua_pushliteral(L, "__metatable");
    if (lua_rawget(L, -2) != LUA_TNIL) return 1;
    lua_pop(L, 1);
    lua_pushliteral(L, "__name");
    int host = lua_rawget(L, -2) == LUA_TSTRING &&
               lua_rawget(L, LUA_REGISTRYINDEX) != LUA_TNIL && lua_rawequal(L, -1, -2);
    if (host) lua_pushliteral(L, "locked");
    else lua_settop(L, 2);
    return 1;
}

/* xpcall's continuation: stack is h, true, results or the error.  Lua
 * would run the handler h inside the failing call, and for a limit error
 * that is inside the count hook, with hooks off; here it runs after the
 * unwinding, under the call's budget, and not at all for a limit error
 * (nor for a memory error, as in Lua). */
static int safe_xpcall_done(lua_State *L, int status, lua_KContext ctx)
{
    (void)ctx;
    if (status == LUA_OK || status == LUA_YIELD) return lua_gettop(L) - 1;
    lua_pushboolean(L, 0);
    lua_replace(L, 2);
    if (status != LUA_ERRMEM && !sandbox_spent(sandbox_of(L)) && !sandbox_of(L)->faulted) {
        lua_pushvalue(L, 1);
        lua_insert(L, 3);
        lua_pcall(L, 1, 1, 0);
    }
    return 2;
}

static int safe_xpcall(lua_State *L)
{
    int n = lua_gettop(L);
    luaL_checktype(L, 2, LUA_TFUNCTION);
    lua_pushvalue(L, 2);
    lua_pushboolean(L, 1);
    lua_pushvalue(L, 1);
    lua_rotate(L, 3, 3);     /* f h h true f args... */
    lua_remove(L, 1);
    lua_remove(L, 1);        /* h true f args... */
    int status = lua_pcallk(L, n - 2, LUA_MULTRET, 0, 0, safe_xpcall_done);
    return safe_xpcall_done(L, status, 0);
}

/* coroutine.create/wrap/resume: refused once the budget is spent (a tree
 * of fresh coroutines would otherwise outrun the hook) and charged a tick. */
static int charged_coroutine_call(lua_State *L)
{
    sandbox_charge(L, SANDBOX_COROUTINE_COST, lua_tostring(L, lua_upvalueindex(2)));
    return sandbox_call_real(L);
}

/* coroutine.close, nested at most SANDBOX_MAX_CLOSING deep.  A level an
 * error unwinds stays counted until the next call: refusing early is safe. */
static int safe_close(lua_State *L)
{
    Sandbox *sb = sandbox_of(L);
    sandbox_charge(L, SANDBOX_COROUTINE_COST, "coroutine.close");
    if (sb->closing >= SANDBOX_MAX_CLOSING) {
        sandbox_where(L);
        lua_pushfstring(L, "%scoroutine.close: nested more than %d deep (a __close handler that closes "
                        "another coroutine, and so on)", lua_tostring(L, -1), SANDBOX_MAX_CLOSING);
        return sandbox_fail(L, lua_tostring(L, -1));
    }
    sb->closing++;
    int n = sandbox_call_real(L);
    sb->closing--;
    return n;
}

/* __index of a sandboxed environment and of its os table: a closed name
 * gets a clear refusal instead of "attempt to call a nil value" */
static int refuse_closed(lua_State *L)
{
    const char *const *closed = lua_touserdata(L, lua_upvalueindex(1));
    const char *key = lua_tostring(L, 2);
    for (int i = 0; key && closed[i]; i++)
        if (strcmp(key, closed[i]) == 0)
            return luaL_error(L, "%s%s is not available in the sandbox (run with --trust)",
                              lua_tostring(L, lua_upvalueindex(2)), key);
    return 0;
}

static void set_refusals(lua_State *L, const char *const *closed, const char *prefix)
{
    lua_createtable(L, 0, 1);
    lua_pushlightuserdata(L, (void *)closed);
    lua_pushstring(L, prefix);
    lua_pushcclosure(L, refuse_closed, 2);
    lua_setfield(L, -2, "__index");
    lua_setmetatable(L, -2);
}

void sandbox_wrap_field(lua_State *L, int idx, const char *name, lua_CFunction f)
{
    idx = lua_absindex(L, idx);
    lua_getfield(L, idx, name);
    lua_pushcclosure(L, f, 1);
    lua_setfield(L, idx, name);
}

/* Builds the safe libraries once per state: {string=..., table=...,
 * base = {the safe base functions}}, and gives strings' methods the safe
 * string library. */
static void push_safe_libs(lua_State *L, int g)
{
    if (lua_rawgetp(L, LUA_REGISTRYINDEX, &sandbox_libs_key) == LUA_TTABLE) return;
    lua_pop(L, 1);
    lua_newtable(L);
    int libs = lua_gettop(L);
    for (int i = 0; safe_libs[i]; i++) {
        lua_getfield(L, g, safe_libs[i]);
        copy_fields(L, -1, NULL);
        lua_setfield(L, libs, safe_libs[i]);
        lua_pop(L, 1);
    }
    lua_getfield(L, libs, "string");
    /* bytecode is refused by load anyway; dump would only invite attempts */
    lua_pushnil(L);
    lua_setfield(L, -2, "dump");
    sandbox_open_strlib(L, -1);
    sandbox_open_match(L, -1);
    /* ("").rep must be the charged one too: the string metatable is the
     * state's, and a Script's chunks are all sandboxed or all trusted */
    lua_pushliteral(L, "");
    lua_getmetatable(L, -1);
    lua_pushvalue(L, -3);
    lua_setfield(L, -2, "__index");
    lua_pop(L, 3);
    lua_getfield(L, libs, "table");
    sandbox_open_tablib(L, -1);
    lua_pop(L, 1);
    lua_getfield(L, libs, "coroutine");
    for (int i = 0; charged_coroutine[i]; i++) {
        lua_getfield(L, -1, charged_coroutine[i]);
        lua_pushfstring(L, "coroutine.%s", charged_coroutine[i]);
        lua_pushcclosure(L, charged_coroutine_call, 2);
        lua_setfield(L, -2, charged_coroutine[i]);
    }
    sandbox_wrap_field(L, -1, "close", safe_close);
    lua_pop(L, 1);
    copy_fields(L, g, safe_base);
    sandbox_wrap_field(L, -1, "setmetatable", safe_setmetatable);
    sandbox_wrap_field(L, -1, "getmetatable", safe_getmetatable);
    lua_pushcfunction(L, safe_xpcall);
    lua_setfield(L, -2, "xpcall");
    lua_setfield(L, libs, "base");
    lua_pushvalue(L, libs);
    lua_rawsetp(L, LUA_REGISTRYINDEX, &sandbox_libs_key);
}

void sandbox_push_env(lua_State *L, int trust)
{
    lua_pushglobaltable(L);
    int g = lua_gettop(L);
    if (trust) {
        lua_newtable(L);
        lua_newtable(L);
        lua_pushvalue(L, g);
        lua_setfield(L, -2, "__index");
        lua_setmetatable(L, -2);
        lua_remove(L, g);
        return;
    }
    push_safe_libs(L, g);
    int libs = lua_gettop(L);
    lua_getfield(L, libs, "base");
    copy_fields(L, -1, NULL);
    lua_remove(L, -2);
    int env = lua_gettop(L);
    for (int i = 0; safe_libs[i]; i++) {
        lua_getfield(L, libs, safe_libs[i]);
        copy_fields(L, -1, NULL);
        lua_remove(L, -2);
        lua_setfield(L, env, safe_libs[i]);
    }
    lua_getfield(L, g, "os");
    copy_fields(L, -1, safe_os);
    set_refusals(L, closed_os, "os.");
    lua_setfield(L, env, "os");
    lua_pop(L, 1);
    lua_getfield(L, g, "load");
    lua_pushvalue(L, env);
    lua_pushcclosure(L, safe_load, 2);
    lua_setfield(L, env, "load");
    lua_getfield(L, g, "collectgarbage");
    lua_pushcclosure(L, safe_collectgarbage, 1);
    lua_setfield(L, env, "collectgarbage");
    lua_pushvalue(L, env);
    lua_setfield(L, env, "_G");
    lua_pushvalue(L, env);
    set_refusals(L, closed_globals, "");
    lua_pop(L, 1);
    lua_insert(L, g);
    lua_settop(L, g);
}
