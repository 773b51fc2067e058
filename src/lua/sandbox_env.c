/*
 * sandbox_env.c -- the safe environment of untrusted chunks.
 *
 * The environment is built by allow-list, never by deleting names from the
 * real globals: a name that a future Lua adds is then absent, not open.
 * The safe libraries are built once per state (registry) and every
 * environment gets copies of them.  A few base functions are replaced so
 * that no script code ever runs with hooks off (Lua calls finalizers and
 * xpcall's message handler so): setmetatable refuses __gc, xpcall runs its
 * handler after the error has unwound and never for a limit error.
 */
#include "sandbox_env.h"

#include <string.h>

#include <lauxlib.h>

#include "sandbox_budget.h"
#include "sandbox_lib.h"
#include "sandbox_match.h"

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

