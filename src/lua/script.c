/*
 * script.c -- the Lua state, scenario loading, controller lookup and the
 * sandboxed require.
 *
 * Every entry point runs its Lua work inside lua_pcall with a fresh
 * instruction budget, so that no error, limit or out-of-memory condition
 * can reach Lua's panic handler, and turns the outcome into an exit status
 * (status.h) and one line of text.  Each file (scenario, plugin, module) runs
 * in its own environment table, and each script (the scenario, each
 * plugin) with its own module cache; a reload makes new ones, so edited
 * modules are read again.
 */
#include "script.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <lauxlib.h>

#include "builtin.h"
#include "contain.h"
#include "lualayer.h"
#include "sandbox.h"

#define SCRIPT_PATH 1024
/* Files remembered for watching; a scenario with more is unusual, and
 * the rest is simply not watched. */
#define SCRIPT_MAX_FILES 64
#define MIB (1024u * 1024u)

/* Defaults (script.h says why these sizes). */
#define DEFAULT_BUDGET 2000000L
#define DEFAULT_LOAD_BUDGET 50000000L
#define DEFAULT_MEM_CAP (64u * MIB)
/* A controller a hundred times slower than real time at dt = 1 ms is
 * broken, not slow; an hour of CPU is far beyond any run of a study. */
#define DEFAULT_STEP_LIMIT_S 0.1
#define DEFAULT_MAX_CPU_S 3600.0

struct Script {
    Sandbox sb;
    lua_State *L;
    ScriptOpts opts;
    char data_dir[SCRIPT_PATH];
    int refs;              /* the owner plus one per live Lua controller */
    int scn_ref;           /* the last good scenario table (plugin parameters) */
    int program, ran;      /* the last file was a program; the file being run called cablab.run */
    int status;            /* of the last failure */
    double sim_s;          /* simulated time the state's cablab.run/road calls asked for */
    char dir[SCRIPT_PATH]; /* folder of the scenario file, "" for the current dir */
    char tree[SCRIPT_PATH];/* the scenario's tree (see find_tree), "" when it has none */
    int nfiles;
    char files[SCRIPT_MAX_FILES][SCRIPT_PATH];
};

/* registry keys */
static const char script_key = 0, module_key = 0;
/* the plugin parameters --set gave ("skyhook.c_sky" = true), so that an
 * error in one is blamed on the command line, not on a scenario line */
static const char set_keys = 0;

/* the library names require hands out from a sandboxed environment */
static const char *const safe_modules[] = { "string", "table", "math", "utf8", "coroutine", NULL };
static const char *const closed_modules[] = { "io", "os", "package", "debug", NULL };

/* The data dir: $CABLAB_DATADIR when set; the source tree for a binary
 * that is still in the build tree it was built in (a clone's
 * ./build/src/app/cablab and the tests); else the installed data beside the
 * binary (BINDIR/../share/cablab, which holds under --destdir and a moved
 * prefix too), and last the prefix it was configured with. */
static const char *data_dir(void)
{
    static char dir[PATH_MAX];
    const char *env = getenv("CABLAB_DATADIR");
    if (env && *env) return env;
    char exe[SCRIPT_PATH];
    ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (n <= 0) return CABLAB_DATADIR;
    exe[n] = 0;
    if (strncmp(exe, CABLAB_BUILDDIR "/", sizeof CABLAB_BUILDDIR) == 0) return CABLAB_SRCDIR;
    char *slash = strrchr(exe, '/');
    *slash = 0;
    char near[SCRIPT_PATH];
    int w = snprintf(near, sizeof near, "%s/%s", exe, CABLAB_DATADIR_FROM_BIN);
    /* canonical, so messages name share/cablab rather than bin/../share */
    return w > 0 && (size_t)w < sizeof near && realpath(near, dir) ? dir : CABLAB_DATADIR;
}

void script_opts_default(ScriptOpts *o)
{
    o->trust = 0;
    o->budget = DEFAULT_BUDGET;
    o->load_budget = DEFAULT_LOAD_BUDGET;
    o->mem_cap = DEFAULT_MEM_CAP;
    o->data_dir = data_dir();
    o->print = NULL;
    o->print_ud = NULL;
    o->output = NULL;
    o->output_ud = NULL;
    o->max_sim_s = 0;
    o->step_limit_s = DEFAULT_STEP_LIMIT_S;
    o->max_cpu_s = DEFAULT_MAX_CPU_S;
    o->doom = NULL;
    o->ndoom = 0;
}

Script *script_of(lua_State *L)
{
    lua_rawgetp(L, LUA_REGISTRYINDEX, &script_key);
    Script *s = lua_touserdata(L, -1);
    lua_pop(L, 1);
    return s;
}

const ScriptOpts *script_opts(const Script *s) { return &s->opts; }
void script_note_run(Script *s) { s->ran = 1; }

int script_charge_sim(Script *s, double seconds)
{
    s->sim_s += seconds;
    return s->opts.max_sim_s > 0 && s->sim_s > s->opts.max_sim_s ? -1 : 0;
}
int script_status(const Script *s) { return s->status; }
int script_nfiles(const Script *s) { return s->nfiles; }
const char *script_file(const Script *s, int i) { return i >= 0 && i < s->nfiles ? s->files[i] : NULL; }
int script_is_program(const Script *s) { return s->program; }

static void add_file(Script *s, const char *path)
{
    for (int i = 0; i < s->nfiles; i++)
        if (strcmp(s->files[i], path) == 0) return;
    if (s->nfiles < SCRIPT_MAX_FILES) snprintf(s->files[s->nfiles++], SCRIPT_PATH, "%s", path);
}

/* copies src into dst as one line: error messages end up in a status line */
/* A message for a human: one line, and no byte a terminal would obey (a
 * script's error text can hold escape sequences). */
static void copy_line(char *dst, size_t len, const char *src)
{
    sandbox_escape_text(dst, len, src);
    for (char *p = dst; *p; p++)
        if (*p == '\n' || *p == '\r' || *p == '\t') *p = ' ';
}

void script_put_line(FILE *f, const char *line)
{
    size_t n = strlen(line);
    char *esc = isatty(fileno(f)) ? malloc(4 * n + 1) : NULL;   /* an escape is at most 4 bytes a byte */
    if (esc) sandbox_escape_text(esc, 4 * n + 1, line);
    fputs(esc ? esc : line, f);
    fputc('\n', f);
    free(esc);
}

/* Runs f(ud, arg) protected on L with the load budget, arg being the
 * value at index arg of the caller (nil when 0); returns 0, or 2/3 with the
 * message in err (what names the file for a memory error). */
static int protect(Script *s, lua_State *L, lua_CFunction f, void *ud, int arg, const char *per,
                   const char *what, char *err, size_t errlen)
{
    SandboxBudget saved = sandbox_budget_push(L, s->opts.load_budget, per);
    if (arg) arg = lua_absindex(L, arg);
    contain_publish_who(what);
    lua_pushcfunction(L, f);
    lua_pushlightuserdata(L, ud);
    if (arg) lua_pushvalue(L, arg);
    else lua_pushnil(L);
    int rc = lua_pcall(L, 2, 0, 0);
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
    } else if (lcablab_input_message(L, -1)) {
        status = EXIT_INPUT;
        snprintf(msg, sizeof msg, "%s", lua_tostring(L, -1));
        lua_pop(L, 1);
    } else if (lua_type(L, -1) == LUA_TSTRING) {
        snprintf(msg, sizeof msg, "%s", lua_tostring(L, -1));
    } else {
        snprintf(msg, sizeof msg, "%s: raised a %s value", what, luaL_typename(L, -1));
    }
    lua_pop(L, 1);
    copy_line(err, errlen, msg);
    s->status = status;
    return status;
}

static int script_require(lua_State *L);

/* print(...): as Lua's, tab-separated tostring of the arguments, but to
 * the sink the options name. */
static int script_print(lua_State *L)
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
    else script_put_line(stdout, line);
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
    lua_pushcfunction(L, script_print);
    lua_setfield(L, -2, "print");
    lua_rawgetp(L, LUA_REGISTRYINDEX, &module_key);
    lua_setfield(L, -2, "cablab");
    lua_pushvalue(L, -1);
    if (modules) lua_pushvalue(L, modules);
    else lua_newtable(L);
    lua_pushcclosure(L, script_require, 2);
    lua_setfield(L, -2, "require");
}

/* The folders of a tree (the data dir, or the tree a scenario lies in)
 * that plugins and modules come from; each holds everything below it. */
static const char *const tree_subs[] = { "plugins", "lua", "scenarios" };
#define NSUBS (int)(sizeof tree_subs / sizeof tree_subs[0])
/* A scenario lies at most this deep in its tree: scenarios/labs/x.lua. */
#define TREE_MAX_UP 2

/* The scenario's tree: the nearest of its folder and the folders above it
 * (at most TREE_MAX_UP up) that has one of tree_subs, so that a scenario
 * names "plugins/skyhook.lua" as its tree lays it out, wherever the
 * command runs from; "" when there is none. */
static void find_tree(Script *s)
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
static void load_file(Script *s, lua_State *L, const char *path, int modules)
{
    if (modules) modules = lua_absindex(L, modules);
    char real[SCRIPT_PATH];
    const char *open_path = path;
    int confined = !s->opts.trust && s->nfiles > 0;
    if (confined) {
        int rc = confined_path(s, path, real, sizeof real);
        if (rc < 0) lcablab_input_error(L, "", "%s: cannot open (%s)", path, strerror(errno));
        if (rc > 0)
            lcablab_input_error(L, "", "%s: outside the folders a sandboxed script may load files from "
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
    add_file(s, path);
    int rc = sandbox_load_file(L, open_path, path, confined, -1);
    lua_remove(L, -2);
    if (rc == LUA_ERRFILE) lcablab_input_error(L, "", "%s", lua_tostring(L, -1));
    if (rc != LUA_OK) lua_error(L);
}

static int readable(const char *path) { return access(path, R_OK) == 0; }

const char *script_find_scenario(const char *path, const char *data_dir, char *buf, size_t len)
{
    if (path[0] == '/' || readable(path) || !data_dir) return path;
    int n = snprintf(buf, len, "%s/%s", data_dir, path);
    return n > 0 && (size_t)n < len && readable(buf) ? buf : path;
}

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
 * path; else the first readable one, which load_file then refuses and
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
static int script_require(lua_State *L)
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
        load_file(s, L, path, modules);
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

static int init_protected(lua_State *L)
{
    lua_settop(L, 1);
    lua_pushvalue(L, 1);
    lua_rawsetp(L, LUA_REGISTRYINDEX, &script_key);
    luaopen_cablab(L);
    lua_rawsetp(L, LUA_REGISTRYINDEX, &module_key);
    return 0;
}

Script *script_new(const ScriptOpts *o, char *err, size_t errlen)
{
    Script *s = calloc(1, sizeof *s);
    err[0] = 0;
    if (!s) goto fail;
    s->opts = *o;
    snprintf(s->data_dir, sizeof s->data_dir, "%s", o->data_dir ? o->data_dir : "");
    s->opts.data_dir = *s->data_dir ? s->data_dir : NULL;
    s->sb.cap = o->mem_cap;
    s->refs = 1;
    s->scn_ref = LUA_NOREF;
    if (!(s->L = sandbox_state_new(&s->sb))) goto fail;
    if (protect(s, s->L, init_protected, s, 0, "to start", "cablab", err, errlen)) goto fail;
    return s;
fail:
    if (s && s->L) lua_close(s->L);
    free(s);
    if (!err[0]) snprintf(err, errlen, "cannot start Lua: out of memory");
    return NULL;
}

void script_retain(Script *s) { s->refs++; }

void script_release(Script *s)
{
    if (!s || --s->refs > 0) return;
    /* finalizers a script left behind run here, under a budget too */
    sandbox_budget_push(s->L, s->opts.load_budget, "to close");
    lua_close(s->L);
    free(s);
}

void script_free(Script *s) { script_release(s); }

typedef struct LoadCtx {
    Script *s;
    const char *path;
    Scenario *scn;
} LoadCtx;

static int load_protected(lua_State *L)
{
    LoadCtx *c = lua_touserdata(L, 1);
    char where[SCRIPT_PATH + 2];
    load_file(c->s, L, c->path, 0);
    lua_call(L, 0, 1);
    if (lua_istable(L, -1)) {
        const char *w = lcablab_scenario_where(L, -1);
        if (!w) {
            snprintf(where, sizeof where, "%s:", c->path);
            w = where;
        }
        lcablab_to_scenario(L, -1, c->scn, w);
        luaL_unref(L, LUA_REGISTRYINDEX, c->s->scn_ref);
        c->s->scn_ref = luaL_ref(L, LUA_REGISTRYINDEX);
    } else if (lua_isnil(L, -1) && c->s->ran) {
        c->s->program = 1;
    } else {
        lcablab_input_error(L, "", "%s: a scenario file returns cablab.scenario{...} or calls cablab.run, "
                            "this one returned %s", c->path, luaL_typename(L, -1));
    }
    return 0;
}

int script_load_scenario(Script *s, const char *path, Scenario *scn, char *err, size_t errlen)
{
    Scenario tmp;
    char shipped[SCRIPT_PATH];
    path = script_find_scenario(path, s->opts.data_dir, shipped, sizeof shipped);
    LoadCtx c = { s, path, &tmp };
    const char *slash = strrchr(path, '/');
    scenario_default(&tmp);
    snprintf(tmp.file, sizeof tmp.file, "%s", path);
    snprintf(s->dir, sizeof s->dir, "%.*s", slash ? (slash == path ? 1 : (int)(slash - path)) : 0, path);
    find_tree(s);
    s->nfiles = 0;
    s->program = s->ran = 0;
    int rc = protect(s, s->L, load_protected, &c, 0, "to load a file", path, err, errlen);
    if (rc == 0) *scn = tmp;
    return rc;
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
    const char *w = c->tbl ? lcablab_scenario_where(L, c->tbl) : NULL;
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
            lua_pushvalue(L, -2);
            int t = lua_rawget(L, params);
            lua_pop(L, 1);
            if (t == LUA_TNIL) {
                FieldSuggest sg = { key, NULL, 0 };
                for (lua_pushnil(L); lua_next(L, params); lua_pop(L, 1))
                    if (lua_type(L, -2) == LUA_TSTRING) field_suggest(&sg, lua_tostring(L, -2));
                lcablab_input_error(L, param_where(L, c->stem, key, w), "%s.%s: unknown parameter of %s%s%s%s",
                                    c->stem, key, c->path,
                                    sg.best ? " (did you mean " : "", sg.best ? sg.best : "", sg.best ? "?)" : "");
            }
            if (t != lua_type(L, -1))
                lcablab_input_error(L, param_where(L, c->stem, key, w), "%s.%s: expects a %s, got %s", c->stem,
                                    key, lua_typename(L, t),
                                    luaL_typename(L, -1));
            if (t == LUA_TNUMBER && !isfinite(lua_tonumber(L, -1)))     /* 1e999 reads as inf */
                lcablab_input_error(L, w, "%s.%s: must be a finite number", c->stem, key);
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
    load_file(c->s, L, c->path, 0);
    lua_call(L, 0, 1);
    int self = lua_gettop(L);
    if (!lcablab_is_controller(L, self))
        return luaL_error(L, "%s: a plugin returns cablab.controller{...}, this one returned %s", c->path,
                          luaL_typename(L, self));
    merge_params(L, c, self);
    lcablab_push_fields(L, params_fields, &c->scn->vehicle);
    lua_setfield(L, self, "vehicle");
    c->ctrl = luactrl_new(L, self, c->stem, c->path);
    return 0;
}

Ctrl *script_ctrl_new(Script *s, lua_State *L, int tbl, const Scenario *scn, const Model *m, const char *name,
                      int *status, char *err, size_t errlen)
{
    char stem[SCENARIO_CTRL_NAME], path[SCRIPT_PATH];
    *status = EXIT_INPUT;
    if (lcablab_ctrl_stem(name, stem, sizeof stem)) {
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
    *status = protect(s, L, ctrl_protected, &c, tbl, "to load a plugin", path, err, errlen);
    return c.ctrl;
}

Ctrl *script_make_ctrl(Script *s, const Scenario *scn, const Model *m, const char *name, char *err,
                       size_t errlen)
{
    int status;
    int t = lua_rawgeti(s->L, LUA_REGISTRYINDEX, s->scn_ref);
    Ctrl *c = script_ctrl_new(s, s->L, t == LUA_TTABLE ? -1 : 0, scn, m, name, &status, err, errlen);
    lua_pop(s->L, 1);
    if (c) luactrl_retain(c);
    return c;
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

int script_set_text(Script *s, Scenario *scn, const char *assignment, char *err, size_t errlen)
{
    char stem[SCENARIO_CTRL_NAME], section[SCENARIO_CTRL_NAME], msg[512];
    if (scenario_set_text(scn, assignment, msg, sizeof msg) == 0) return 0;
    const char *dot = strchr(assignment, '.'), *eq = strchr(assignment, '=');
    if (dot && eq && dot < eq && s->scn_ref != LUA_NOREF && (size_t)(dot - assignment) < sizeof section) {
        snprintf(section, sizeof section, "%.*s", (int)(dot - assignment), assignment);
        for (int i = 0; i < scn->ncontrollers; i++) {
            if (lcablab_ctrl_stem(scn->controllers[i], stem, sizeof stem) || strcmp(stem, section)) continue;
            char key[128];
            snprintf(key, sizeof key, "%.*s", (int)(eq - dot - 1), dot + 1);
            SetCtx c = { s, stem, key, eq + 1 };
            return protect(s, s->L, set_protected, &c, 0, "to set", "--set", err, errlen);
        }
    }
    copy_line(err, errlen, msg);
    s->status = EXIT_INPUT;
    return EXIT_INPUT;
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
        if (!readable(name)) lcablab_input_error(L, "", "vehicle \"%s\": cannot read the file", name);
        load_file(s, L, name, 0);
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

void script_push_vehicle_set(lua_State *L, const char *name, const char *where)
{
    lua_pushcfunction(L, push_set);
    lua_pushstring(L, name);
    if (lua_pcall(L, 1, 1, 0) != LUA_OK) {
        if (lcablab_input_message(L, -1)) lua_error(L);
        lcablab_input_error(L, where, "vehicle \"%s\": %s", name, lua_tostring(L, -1));
    }
    if (!lua_istable(L, -1))
        lcablab_input_error(L, where, "vehicle \"%s\": a vehicle set returns a table of vehicle fields, this one "
                            "returned %s", name, luaL_typename(L, -1));
}

typedef struct VehicleCtx {
    const char *name;
    Params *p;
    const Field *meta;
    void *meta_base;
} VehicleCtx;

static int vehicle_protected(lua_State *L)
{
    VehicleCtx *c = lua_touserdata(L, 1);
    char where[SCRIPT_PATH + 2];
    snprintf(where, sizeof where, "vehicle %s:", c->name);
    script_push_vehicle_set(L, c->name, where);
    lcablab_to_vehicle(L, -1, c->p, c->meta, c->meta_base, where);
    const char *msg = params_check(c->p);
    if (msg) lcablab_input_error(L, where, "%s", msg);
    return 0;
}

int script_load_vehicle(Script *s, const char *name, Params *p, const Field *meta, void *meta_base, char *err,
                        size_t errlen)
{
    Params tmp = *p;
    VehicleCtx c = { name, &tmp, meta, meta_base };
    int rc = protect(s, s->L, vehicle_protected, &c, 0, "to load a file", name, err, errlen);
    if (rc == 0) *p = tmp;
    return rc;
}
