/*
 * sandbox.c -- the counting allocator, the instruction budget and the safe
 * environment of untrusted chunks.
 *
 * The environment is built by allow-list, never by deleting names from the
 * real globals: a name that a future Lua adds is then absent, not open.
 */
#include "sandbox.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <lauxlib.h>
#include <lualib.h>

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
/* A source file larger than this is not a scenario or a plugin. */
#define SANDBOX_MAX_SOURCE (16u << 20)

static double now_s(void);
static double call_time_s(const Sandbox *sb);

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

static void sandbox_hook(lua_State *L, lua_Debug *ar)
{
    Sandbox *sb;
    lua_getallocf(L, (void **)&sb);
    /* Once the budget is gone the hook fires on every instruction, so that
     * a pcall around the runaway code cannot swallow the error and go on:
     * the first instruction after it fails too.  The next call with a
     * fresh budget puts the tick back. */
    int exhausted = lua_gethookcount(L) == 1;
    if (!exhausted) sb->remaining -= SANDBOX_TICK;
    int late = now_s() > sb->deadline;
    if (sb->remaining > 0 && !late) {
        if (exhausted) lua_sethook(L, sandbox_hook, LUA_MASKCOUNT, SANDBOX_TICK);
        return;
    }
    if (!exhausted) lua_sethook(L, sandbox_hook, LUA_MASKCOUNT, 1);
    lua_getinfo(L, "Sl", ar);
    if (late)
        lua_pushfstring(L, "%s:%d: time limit exceeded (%f s for a budget of %I instructions %s)", ar->short_src,
                        ar->currentline, call_time_s(sb), (lua_Integer)sb->budget, sb->per);
    else
        lua_pushfstring(L, "%s:%d: instruction budget exceeded (%I %s)", ar->short_src, ar->currentline,
                        (lua_Integer)sb->budget, sb->per);
    lua_error(L);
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
    SandboxBudget saved = { sb->remaining, sb->budget, sb->per, sb->deadline, now_s(), sb->late };
    sb->late = 0;
    sb->remaining = sb->budget = n;
    sb->per = per;
    sb->deadline = saved.started + call_time_s(sb);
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
    /* the outer call's clock does not run while the inner one works */
    sb->deadline = saved.deadline + (now_s() - saved.started);
}

static const char *const safe_base[] = {
    "assert", "error", "getmetatable", "ipairs", "next", "pairs", "pcall", "print",
    "rawequal", "rawget", "rawlen", "rawset", "select", "setmetatable", "tonumber",
    "tostring", "type", "xpcall", "_VERSION", NULL
};
static const char *const safe_libs[] = { "string", "table", "math", "utf8", "coroutine", NULL };
static const char *const safe_os[] = { "clock", "time", "date", NULL };
/* what collectgarbage may do: look and help, never stop or retune the collector */
/* names that are closed on purpose (the rest of the world is just absent) */
static const char *const closed_globals[] = { "io", "debug", "package", "dofile", "loadfile", NULL };
static const char *const closed_os[] = { "execute", "exit", "getenv", "remove", "rename", "tmpname",
                                         "setlocale", NULL };
static const char *const safe_gc[] = { "count", "collect", "step", "isrunning", NULL };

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
    lua_pushvalue(L, lua_upvalueindex(1));
    lua_insert(L, 1);
    lua_call(L, 4, LUA_MULTRET);
    return lua_gettop(L);
}

static int safe_collectgarbage(lua_State *L)
{
    luaL_checkoption(L, 1, "collect", safe_gc);
    lua_pushvalue(L, lua_upvalueindex(1));
    lua_insert(L, 1);
    lua_call(L, lua_gettop(L) - 1, LUA_MULTRET);
    return lua_gettop(L);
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
    copy_fields(L, g, safe_base);
    int env = lua_gettop(L);
    for (int i = 0; safe_libs[i]; i++) {
        lua_getfield(L, g, safe_libs[i]);
        copy_fields(L, -1, NULL);
        lua_remove(L, -2);
        lua_setfield(L, env, safe_libs[i]);
    }
    /* bytecode is refused by load anyway; dump would only invite attempts */
    lua_getfield(L, env, "string");
    lua_pushnil(L);
    lua_setfield(L, -2, "dump");
    lua_pop(L, 1);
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
    lua_remove(L, g);
}

int sandbox_load_file(lua_State *L, const char *path, int env_idx)
{
    env_idx = lua_absindex(L, env_idx);
    FILE *f = fopen(path, "rb");
    char *text = NULL;
    long size = -1;
    int status = LUA_ERRFILE;
    if (!f) {
        lua_pushfstring(L, "%s: cannot open (%s)", path, strerror(errno));
        return status;
    }
    if (fseek(f, 0, SEEK_END) == 0) size = ftell(f);
    if (size < 0 || (unsigned long)size > SANDBOX_MAX_SOURCE || fseek(f, 0, SEEK_SET) != 0 ||
        !(text = malloc((size_t)size + 1)) || fread(text, 1, (size_t)size, f) != (size_t)size) {
        lua_pushfstring(L, "%s: cannot read (not a regular file, or larger than %d MiB)", path,
                        (int)(SANDBOX_MAX_SOURCE >> 20));
        goto done;
    }
    /* a "#!" first line is skipped as lua does, keeping its newline so that
     * line numbers stay right */
    size_t skip = 0;
    if (size > 0 && text[0] == '#')
        while (skip < (size_t)size && text[skip] != '\n') skip++;
    lua_pushfstring(L, "@%s", path);
    status = luaL_loadbufferx(L, text + skip, (size_t)size - skip, lua_tostring(L, -1), "t");
    lua_remove(L, -2);
    if (status == LUA_OK) {
        lua_pushvalue(L, env_idx);
        lua_setupvalue(L, -2, 1);
    }
done:
    free(text);
    fclose(f);
    return status;
}
