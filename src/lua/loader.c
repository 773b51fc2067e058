/*
 * loader.c -- how a Script loads files: each file in its own sandboxed
 * environment, require confined to the scenario's folder and the data
 * dir, plugins found on one search path and made into controllers, vehicle
 * sets, and every such call protected.
 *
 * Every entry point that runs Lua work from C does it inside lua_pcall
 * with a fresh instruction budget (loader_protect), so that no error,
 * limit or out-of-memory condition can reach Lua's panic handler, and
 * turns the outcome into an exit status (status.h) and one line of text.
 * Each script (the scenario, each plugin) has its own module cache; a
 * reload makes a new Script, so edited modules are read again.
 */
#include "loader.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <lauxlib.h>

#include "contain.h"
#include "lfields.h"
#include "linemap.h"
#include "luactrl.h"
#include "sandbox.h"
#include "status.h"

/* registry key of the cablab module table */
static const char module_key = 0;
/* the plugin parameters --set gave ("skyhook.c_sky" = true), so that an
 * error in one is blamed on the command line, not on a scenario line */
static const char set_keys = 0;

/* the library names require hands out from a sandboxed environment */
static const char *const safe_modules[] = { "string", "table", "math", "utf8", "coroutine", NULL };
static const char *const closed_modules[] = { "io", "os", "package", "debug", NULL };

/* A message for a human: one line, and no byte a terminal would obey (a
 * script's error text can hold escape sequences). */
void loader_copy_line(char *dst, size_t len, const char *src)
{
    sandbox_escape_text(dst, len, src);
    for (char *p = dst; *p; p++)
        if (*p == '\n' || *p == '\r' || *p == '\t') *p = ' ';
}

int loader_protect(Script *s, lua_State *L, lua_CFunction f, void *ud, int arg, const char *per, const char *what,
                   char *err, size_t errlen)
{
    SandboxBudget saved = sandbox_budget_push(L, s->opts.load_budget, per);
    if (arg) arg = lua_absindex(L, arg);
    linemap_begin(L);
    contain_publish_who(what);
    lua_pushcfunction(L, f);
    lua_pushlightuserdata(L, ud);
    if (arg) lua_pushvalue(L, arg);
    else lua_pushnil(L);
    int rc = lua_pcall(L, 2, 0, 0);
    linemap_end(L);
    char msg[512];
    const char *fault = sandbox_fault(L);
    if (rc == LUA_ERRMEM) sandbox_errmem_message(L, what, msg, sizeof msg);
    else if (fault) snprintf(msg, sizeof msg, "%s", fault);   /* caught by the script: it still ends the call */
    sandbox_budget_pop(L, saved);
    if (rc == LUA_OK && !fault) return 0;
    if (rc == LUA_OK) lua_pushnil(L);
    int status = EXIT_SCRIPT;
    if (rc == LUA_ERRMEM || fault) {
        /* the message is in msg already */
    } else if (lfields_input_message(L, -1)) {
        status = EXIT_INPUT;
        snprintf(msg, sizeof msg, "%s", lua_tostring(L, -1));
        lua_pop(L, 1);
    } else if (lua_type(L, -1) == LUA_TSTRING) {
        snprintf(msg, sizeof msg, "%s", lua_tostring(L, -1));
    } else {
        snprintf(msg, sizeof msg, "%s: raised a %s value", what, luaL_typename(L, -1));
    }
    lua_pop(L, 1);
    loader_copy_line(err, errlen, msg);
    s->status = status;
    return status;
}

static int loader_require(lua_State *L);

/* print(...): as Lua's, tab-separated tostring of the arguments, but to
 * the sink the options name. */
static int loader_print(lua_State *L)
{
    Script *s = script_of(L);
    luaL_Buffer b;
    int n = lua_gettop(L);
    luaL_buffinit(L, &b);
    for (int i = 1; i <= n; i++) {
        if (i > 1) luaL_addchar(&b, '\t');
        luaL_tolstring(L, i, NULL);
        luaL_addvalue(&b);
    }
    luaL_pushresult(&b);
    const char *line = lua_tostring(L, -1);
    if (s->opts.print) s->opts.print(s->opts.print_ud, line);
    else sandbox_put_line(stdout, line);
    return 0;
}

/* Pushes a new environment for one file: the sandbox, cablab, require,
 * print.  require's modules table is the one at modules (0: a new one):
 * each script (the scenario, each plugin) has its own, shared with the
 * modules it requires, so that no script can patch a module another one
 * uses.  Its string keys are the loaded modules, its integer keys the
 * modules being loaded ("name (path)"), for naming a cycle. */
static void push_env(Script *s, lua_State *L, int modules)
{
    if (modules) modules = lua_absindex(L, modules);
    sandbox_push_env(L, s->opts.trust);
    lua_pushcfunction(L, loader_print);
    lua_setfield(L, -2, "print");
    lua_rawgetp(L, LUA_REGISTRYINDEX, &module_key);
    lua_setfield(L, -2, "cablab");
    lua_pushvalue(L, -1);
    if (modules) lua_pushvalue(L, modules);
    else lua_newtable(L);
    lua_pushcclosure(L, loader_require, 2);
    lua_setfield(L, -2, "require");
}

/* The folders of a tree (the data dir, or the tree a scenario lies in)
 * that plugins and modules come from; each holds everything below it. */
static const char *const tree_subs[] = { "plugins", "lua", "scenarios" };
#define NSUBS (int)(sizeof tree_subs / sizeof tree_subs[0])
/* A scenario lies at most this deep in its tree: scenarios/labs/x.lua. */
#define TREE_MAX_UP 2

void loader_find_tree(Script *s)
{
    char dir[SCRIPT_PATH], sub[SCRIPT_PATH + 16];
    s->tree[0] = 0;
    if (!realpath(*s->dir ? s->dir : ".", dir)) return;
    for (int up = 0; up <= TREE_MAX_UP; up++) {
        for (int i = 0; i < NSUBS; i++) {
            struct stat st;
            snprintf(sub, sizeof sub, "%s/%s", strcmp(dir, "/") ? dir : "", tree_subs[i]);
            if (stat(sub, &st) == 0 && S_ISDIR(st.st_mode)) {
                snprintf(s->tree, sizeof s->tree, "%s", dir);
                return;
            }
        }
        char *slash = strrchr(dir, '/');
        if (!slash || slash == dir) return;
        *slash = 0;
    }
}

/* The directories a sandboxed script may load files from: the scenario's
 * folder, and plugins/, lua/ and scenarios/ of its tree and of the data
 * dir (each with everything below it). */
static int confined_path(const Script *s, const char *path, char *real, size_t len)
{
    const char *bases[2] = { s->tree, s->opts.data_dir };
    char sub[2][NSUBS][SCRIPT_PATH + 16];
    const char *roots[1 + 2 * NSUBS] = { s->dir };
    int n = 1;
    for (int b = 0; b < 2; b++)
        for (int i = 0; i < NSUBS && bases[b] && *bases[b]; i++) {
            snprintf(sub[b][i], sizeof sub[b][i], "%s/%s", bases[b], tree_subs[i]);
            roots[n++] = sub[b][i];
        }
    return sandbox_path_inside(path, roots, n, real, len);
}

/* Loads path into a new environment and pushes the function; a file that
 * cannot be read, or (sandboxed) lies outside the allowed folders, is the
 * user's input (2), a syntax error a script error.  The first file of a
 * load is the scenario the user named, which defines the folder. */
void loader_load_file(Script *s, lua_State *L, const char *path, int modules)
{
    if (modules) modules = lua_absindex(L, modules);
    char real[SCRIPT_PATH];
    const char *open_path = path;
    int confined = !s->opts.trust && s->nfiles > 0;
    if (confined) {
        int rc = confined_path(s, path, real, sizeof real);
        if (rc < 0) lfields_input_error(L, "", "%s: cannot open (%s)", path, strerror(errno));
        if (rc > 0)
            lfields_input_error(L, "", "%s: outside the folders a sandboxed script may load files from "
                                "(the scenario's folder, and plugins/, lua/ and scenarios/ of %s%s%s); "
                                "run with --trust to allow it", path, *s->tree ? s->tree : "", *s->tree ? " and of " : "",
                                s->opts.data_dir ? s->opts.data_dir : "the data dir");
        open_path = real;
    }
    push_env(s, L, modules);
    /* each file its own cablab table: a scenario that replaces
     * cablab.controller must not rewire the plugins loaded after it */
    lua_getfield(L, -1, "cablab");
    sandbox_push_copy(L, -1);
    lua_setfield(L, -3, "cablab");
    lua_pop(L, 1);
    script_add_file(s, path);
    int rc = sandbox_load_file(L, open_path, path, confined, -1);
    lua_remove(L, -2);
    if (rc == LUA_ERRFILE) lfields_input_error(L, "", "%s", lua_tostring(L, -1));
    if (rc != LUA_OK) lua_error(L);
}

static int readable(const char *path) { return access(path, R_OK) == 0; }

/* Where plugins and modules are looked for, in this order: beside the
 * scenario, then in its tree, then in the data dir, each as rel itself
 * ("plugins/skyhook.lua") and under each of tree_subs ("skyhook.lua").
 * Never the working directory: what a scenario loads does not depend on
 * where the command runs.  Sandboxed, a candidate outside the folders
 * confined_path allows is passed over, so the search and the sandbox
 * never disagree. */
#define SEARCH_WHERE "beside the scenario, or in plugins/, lua/ or scenarios/ of the scenario's tree " \
                     "or of the data dir"

/* The first readable rel on the search path that the sandbox allows into
 * path; else the first readable one, which loader_load_file then refuses and
 * says why; 0, or -1 if none is readable. */
static int search_file(const Script *s, const char *rel, char *path, size_t len)
{
    const char *bases[3] = { *s->dir ? s->dir : ".", s->tree, s->opts.data_dir };
    char real[SCRIPT_PATH], refused[SCRIPT_PATH] = "";
    for (int b = 0; b < 3; b++) {
        if (!bases[b] || !*bases[b]) continue;
        for (int i = -1; i < (b ? NSUBS : 0); i++) {
            int n = snprintf(path, len, "%s/%s%s%s", bases[b], i < 0 ? "" : tree_subs[i], i < 0 ? "" : "/", rel);
            if (n < 0 || (size_t)n >= len || !readable(path)) continue;
            if (s->opts.trust || confined_path(s, path, real, sizeof real) == 0) return 0;
            if (!*refused) snprintf(refused, sizeof refused, "%s", path);
        }
    }
    if (!*refused) return -1;
    snprintf(path, len, "%s", refused);
    return 0;
}

/* Raises "a cycle" when name is among the depth modules being loaded,
 * naming each file of the cycle: without this, the loads would recurse
 * until "C stack overflow", which names none. */
static void require_cycle(lua_State *L, int modules, lua_Integer depth, const char *name)
{
    size_t n = strlen(name);
    for (lua_Integer i = 1; i <= depth; i++) {
        lua_rawgeti(L, modules, i);
        const char *e = lua_tostring(L, -1);
        lua_pop(L, 1);
        if (!e || strncmp(e, name, n) || strncmp(e + n, " (", 2)) continue;
        luaL_Buffer b;
        luaL_buffinit(L, &b);
        for (lua_Integer k = i; k <= depth; k++) {
            lua_rawgeti(L, modules, k);
            luaL_addvalue(&b);
            luaL_addstring(&b, ", which requires ");
        }
        luaL_addstring(&b, name);
        luaL_addstring(&b, " again");
        luaL_pushresult(&b);
        luaL_error(L, "require \"%s\": a cycle: %s", name, lua_tostring(L, -1));
    }
}

/* require(name): modules come only from the scenario's folder, lua/ and
 * plugins/ (and the data dir's), loaded as text into their own sandbox. */
static int loader_require(lua_State *L)
{
    Script *s = script_of(L);
    const char *name = luaL_checkstring(L, 1);
    char rel[SCRIPT_PATH], path[SCRIPT_PATH];
    for (int i = 0; safe_modules[i]; i++)
        if (strcmp(name, safe_modules[i]) == 0) {
            lua_getfield(L, lua_upvalueindex(1), name);
            return 1;
        }
    for (int i = 0; !s->opts.trust && closed_modules[i]; i++)
        if (strcmp(name, closed_modules[i]) == 0)
            return luaL_error(L, "require \"%s\": not available in the sandbox (os.clock, os.time and os.date "
                                 "are there already; run with --trust for the rest)", name);
    const int modules = lua_upvalueindex(2);
    if (lua_getfield(L, modules, name) != LUA_TNIL) return 1;
    lua_settop(L, 1);
    size_t n = strlen(name);
    int ok = n > 0 && n < 128 && name[0] != '.' && !strstr(name, "..");
    for (size_t i = 0; ok && i < n; i++) {
        char ch = name[i];
        ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') || ch == '_' ||
             ch == '-' || ch == '.';
        rel[i] = ch == '.' ? '/' : ch;
    }
    if (!ok) return luaL_error(L, "require \"%s\": a module name is letters, digits, _ - and dots", name);
    rel[n] = 0;
    strcat(rel, ".lua");
    if (search_file(s, rel, path, sizeof path) == 0) {
        lua_Integer depth = (lua_Integer)lua_rawlen(L, modules);
        require_cycle(L, modules, depth, name);
        lua_pushfstring(L, "%s (%s)", name, path);
        lua_rawseti(L, modules, depth + 1);
        loader_load_file(s, L, path, modules);
        lua_pushvalue(L, 1);
        lua_call(L, 1, 1);
        if (lua_isnil(L, -1)) {
            lua_pop(L, 1);
            lua_pushboolean(L, 1);
        }
        lua_pushvalue(L, -1);
        lua_setfield(L, modules, name);
        lua_pushnil(L);
        lua_rawseti(L, modules, depth + 1);
        return 1;
    }
    if (s->opts.trust) {
        lua_getglobal(L, "require");
        lua_pushvalue(L, 1);
        lua_call(L, 1, 1);
        return 1;
    }
    return luaL_error(L, "require \"%s\": no %s " SEARCH_WHERE, name, rel);
}

/* Where a .lua controller name is looked for, in order. */
static int find_plugin(const Script *s, const char *name, char *path, size_t len)
{
    if (name[0] == '/') {
        snprintf(path, len, "%s", name);
        return readable(path) ? 0 : -1;
    }
    return search_file(s, name, path, len);
}

typedef struct CtrlCtx {
    Script *s;
    int tbl;               /* index of the scenario table inside the protected call, 0 if none */
    const Scenario *scn;
    const char *path, *stem;
    Ctrl *ctrl;
} CtrlCtx;

/* The place to blame for parameter key of stem: "--set" when the command
 * line gave it, else w (the scenario's line). */
static const char *param_where(lua_State *L, const char *stem, const char *key, const char *w)
{
    int from_set = 0;
    if (lua_rawgetp(L, LUA_REGISTRYINDEX, &set_keys) == LUA_TTABLE) {
        lua_pushfstring(L, "%s.%s", stem, key);
        from_set = lua_rawget(L, -2) != LUA_TNIL;
        lua_pop(L, 1);
    }
    lua_pop(L, 1);
    return from_set ? "--set" : w;
}

/* self.params: the plugin's defaults, overridden by the scenario's
 * `stem = {...}` table; names and types must match the defaults. */
static void merge_params(lua_State *L, const CtrlCtx *c, int self)
{
    char where[SCRIPT_PATH + 2];
    const char *w = c->tbl ? lfields_scenario_where(L, c->tbl) : NULL;
    if (!w) {
        snprintf(where, sizeof where, "%s%s", c->scn->file, *c->scn->file ? ":" : "");
        w = where;
    }
    lua_newtable(L);
    int params = lua_gettop(L);
    if (lua_getfield(L, self, "params") == LUA_TTABLE)
        for (lua_pushnil(L); lua_next(L, -2);) {
            lua_pushvalue(L, -2);
            lua_insert(L, -2);
            lua_rawset(L, params);
        }
    lua_pop(L, 1);
    if (c->tbl && lua_getfield(L, c->tbl, c->stem) == LUA_TTABLE)
        for (lua_pushnil(L); lua_next(L, -2); lua_pop(L, 1)) {
            const char *key = lua_type(L, -2) == LUA_TSTRING ? lua_tostring(L, -2) : "?";
            char path[SCENARIO_CTRL_NAME + 128];
            snprintf(path, sizeof path, "%s.%s", c->stem, key);
            linemap_at(L, -3, key, path);
            lua_pushvalue(L, -2);
            int t = lua_rawget(L, params);
            lua_pop(L, 1);
            if (t == LUA_TNIL) {
                FieldSuggest sg = { key, NULL, 0 };
                for (lua_pushnil(L); lua_next(L, params); lua_pop(L, 1))
                    if (lua_type(L, -2) == LUA_TSTRING) field_suggest(&sg, lua_tostring(L, -2));
                lfields_field_error(L, param_where(L, c->stem, key, w), path, "%s: unknown parameter of %s%s%s%s",
                                    path, c->path,
                                    sg.best ? " (did you mean " : "", sg.best ? sg.best : "", sg.best ? "?)" : "");
            }
            if (t != lua_type(L, -1))
                lfields_field_error(L, param_where(L, c->stem, key, w), path, "%s: expects a %s, got %s", path,
                                    lua_typename(L, t), luaL_typename(L, -1));
            if (t == LUA_TNUMBER && !isfinite(lua_tonumber(L, -1)))     /* 1e999 reads as inf */
                lfields_field_error(L, w, path, "%s: must be a finite number", path);
            lua_pushvalue(L, -2);
            lua_pushvalue(L, -2);
            lua_rawset(L, params);
        }
    lua_settop(L, params);
    lua_setfield(L, self, "params");
}

static int ctrl_protected(lua_State *L)
{
    CtrlCtx *c = lua_touserdata(L, 1);
    c->tbl = lua_istable(L, 2) ? 2 : 0;
    loader_load_file(c->s, L, c->path, 0);
    lua_call(L, 0, 1);
    int self = lua_gettop(L);
    if (!lfields_is_controller(L, self))
        return luaL_error(L, "%s: a plugin returns cablab.controller{...}, this one returned %s", c->path,
                          luaL_typename(L, self));
    merge_params(L, c, self);
    lfields_push(L, params_fields, &c->scn->vehicle);
    lua_setfield(L, self, "vehicle");
    c->ctrl = luactrl_new(L, self, c->stem, c->path);
    return 0;
}

Ctrl *loader_ctrl_new(Script *s, lua_State *L, int tbl, const Scenario *scn, const Model *m, const char *name,
                      int *status, char *err, size_t errlen)
{
    char stem[SCENARIO_CTRL_NAME], path[SCRIPT_PATH];
    *status = EXIT_INPUT;
    if (lfields_ctrl_stem(name, stem, sizeof stem)) {
        Ctrl *c = scenario_ctrl_new(scn, name, m, err, errlen);
        if (!c) s->status = *status;
        return c;
    }
    if (find_plugin(s, name, path, sizeof path)) {
        snprintf(err, errlen, "controllers: %s not found " SEARCH_WHERE, name);
        s->status = *status;
        return NULL;
    }
    CtrlCtx c = { s, 0, scn, path, stem, NULL };
    *status = loader_protect(s, L, ctrl_protected, &c, tbl, "to load a plugin", path, err, errlen);
    return c.ctrl;
}

typedef struct SetCtx {
    Script *s;
    const char *stem, *key, *value;
} SetCtx;

/* A number, true/false, or else the text itself; the plugin's defaults
 * decide later whether the type is right. */
static int set_protected(lua_State *L)
{
    SetCtx *c = lua_touserdata(L, 1);
    lua_rawgeti(L, LUA_REGISTRYINDEX, c->s->scn_ref);
    if (lua_getfield(L, -1, c->stem) != LUA_TTABLE) {
        lua_pop(L, 1);
        lua_newtable(L);
        lua_pushvalue(L, -1);
        lua_setfield(L, -3, c->stem);
    }
    if (strcmp(c->value, "true") == 0 || strcmp(c->value, "false") == 0)
        lua_pushboolean(L, c->value[0] == 't');
    else if (!lua_stringtonumber(L, c->value))
        lua_pushstring(L, c->value);
    lua_setfield(L, -2, c->key);
    if (lua_rawgetp(L, LUA_REGISTRYINDEX, &set_keys) != LUA_TTABLE) {
        lua_pop(L, 1);
        lua_newtable(L);
        lua_pushvalue(L, -1);
        lua_rawsetp(L, LUA_REGISTRYINDEX, &set_keys);
    }
    lua_pushfstring(L, "%s.%s", c->stem, c->key);
    lua_pushboolean(L, 1);
    lua_rawset(L, -3);
    return 0;
}

int loader_set_param(Script *s, const char *stem, const char *key, const char *value, char *err, size_t errlen)
{
    SetCtx c = { s, stem, key, value };
    return loader_protect(s, s->L, set_protected, &c, 0, "to set", "--set", err, errlen);
}

/* ---- vehicle sets ------------------------------------------------------ */

#define VEHICLE_SET_DIR "vehicles"
#define LUA_SUFFIX ".lua"

static int is_lua_path(const char *name)
{
    size_t n = strlen(name), k = strlen(LUA_SUFFIX);
    return n > k && strcmp(name + n - k, LUA_SUFFIX) == 0;
}

/* The set's table: a file is run like a module; a name goes through the
 * sandboxed require, so it is found wherever a scenario's modules are. */
static int push_set(lua_State *L)
{
    Script *s = script_of(L);
    const char *name = lua_tostring(L, 1);
    char module[SCRIPT_PATH];
    if (is_lua_path(name)) {
        if (!readable(name)) lfields_input_error(L, "", "vehicle \"%s\": cannot read the file", name);
        loader_load_file(s, L, name, 0);
        lua_call(L, 0, 1);
        return 1;
    }
    snprintf(module, sizeof module, "%s.%s", VEHICLE_SET_DIR, name);
    push_env(s, L, 0);
    lua_getfield(L, -1, "require");
    lua_pushstring(L, module);
    lua_call(L, 1, 1);
    return 1;
}

void loader_push_vehicle_set(lua_State *L, const char *name, const char *where)
{
    lua_pushcfunction(L, push_set);
    lua_pushstring(L, name);
    if (lua_pcall(L, 1, 1, 0) != LUA_OK) {
        if (lfields_input_message(L, -1)) lua_error(L);
        lfields_input_error(L, where, "vehicle \"%s\": %s", name, lua_tostring(L, -1));
    }
    if (!lua_istable(L, -1))
        lfields_input_error(L, where, "vehicle \"%s\": a vehicle set returns a table of vehicle fields, this one "
                            "returned %s", name, luaL_typename(L, -1));
}

void loader_set_module(lua_State *L) { lua_rawsetp(L, LUA_REGISTRYINDEX, &module_key); }
