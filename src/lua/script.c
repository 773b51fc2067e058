/*
 * script.c -- the scripting layer's public face (script.h): a Script made,
 * a scenario file loaded into a Scenario, controllers made for it,
 * `--set` applied, vehicle sets read.
 *
 * Each entry point runs its Lua work through loader_protect, so no error,
 * limit or out-of-memory condition reaches Lua's panic handler; the
 * outcome is an exit status (status.h) and one line of text.
 */
#include "script.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <lauxlib.h>

#include "contain.h"
#include "lcablab.h"
#include "lfields.h"
#include "linemap.h"
#include "loader.h"
#include "luactrl.h"
#include "sandbox.h"
#include "script_state.h"
#include "status.h"

int script_status(const Script *s) { return s->status; }
int script_nfiles(const Script *s) { return s->nfiles; }
const char *script_file(const Script *s, int i) { return i >= 0 && i < s->nfiles ? s->files[i] : NULL; }
int script_is_program(const Script *s) { return s->program; }

void script_put_line(FILE *f, const char *line) { sandbox_put_line(f, line); }
void script_print_stderr(void *ud, const char *line) { (void)ud, sandbox_put_line(stderr, line); }
size_t script_escape_text(char *dst, size_t len, const char *src) { return sandbox_escape_text(dst, len, src); }

static int init_protected(lua_State *L)
{
    script_bind(L, lua_touserdata(L, 1));
    lfields_open(L);
    linemap_open(L);
    luaopen_cablab(L);
    loader_set_module(L);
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
    s->sb.on_deadline = contain_publish_deadline;
    s->refs = 1;
    s->scn_ref = LUA_NOREF;
    if (!(s->L = sandbox_state_new(&s->sb))) goto fail;
    if (loader_protect(s, s->L, init_protected, s, 0, "to start", "cablab", err, errlen)) goto fail;
    return s;
fail:
    if (s && s->L) lua_close(s->L);
    free(s);
    if (!err[0]) snprintf(err, errlen, "cannot start Lua: out of memory");
    return NULL;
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
    loader_load_file(c->s, L, c->path, 0);
    lua_call(L, 0, 1);
    if (lua_istable(L, -1)) {
        const char *w = lfields_scenario_where(L, -1);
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
        lfields_input_error(L, "", "%s: a scenario file returns cablab.scenario{...} or calls cablab.run, "
                            "this one returned %s", c->path, luaL_typename(L, -1));
    }
    return 0;
}

const char *script_find_scenario(const char *path, const char *data_dir, char *buf, size_t len)
{
    if (path[0] == '/' || access(path, R_OK) == 0 || !data_dir) return path;
    int n = snprintf(buf, len, "%s/%s", data_dir, path);
    return n > 0 && (size_t)n < len && access(buf, R_OK) == 0 ? buf : path;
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
    loader_find_tree(s);
    s->nfiles = 0;
    s->program = s->ran = 0;
    int rc = loader_protect(s, s->L, load_protected, &c, 0, "to load a file", path, err, errlen);
    if (rc == 0) *scn = tmp;
    return rc;
}

Ctrl *script_make_ctrl(Script *s, const Scenario *scn, const Model *m, const char *name, char *err,
                       size_t errlen)
{
    int status;
    int t = lua_rawgeti(s->L, LUA_REGISTRYINDEX, s->scn_ref);
    Ctrl *c = loader_ctrl_new(s, s->L, t == LUA_TTABLE ? -1 : 0, scn, m, name, &status, err, errlen);
    lua_pop(s->L, 1);
    if (c) luactrl_retain(c);
    return c;
}

int script_set_text(Script *s, Scenario *scn, const char *assignment, char *err, size_t errlen)
{
    char stem[SCENARIO_CTRL_NAME], section[SCENARIO_CTRL_NAME], msg[512];
    if (scenario_set_text(scn, assignment, msg, sizeof msg) == 0) return 0;
    const char *dot = strchr(assignment, '.'), *eq = strchr(assignment, '=');
    if (dot && eq && dot < eq && s->scn_ref != LUA_NOREF && (size_t)(dot - assignment) < sizeof section) {
        snprintf(section, sizeof section, "%.*s", (int)(dot - assignment), assignment);
        for (int i = 0; i < scn->ncontrollers; i++) {
            if (lfields_ctrl_stem(scn->controllers[i], stem, sizeof stem) || strcmp(stem, section)) continue;
            char key[128];
            snprintf(key, sizeof key, "%.*s", (int)(eq - dot - 1), dot + 1);
            return loader_set_param(s, stem, key, eq + 1, err, errlen);
        }
    }
    loader_copy_line(err, errlen, msg);
    s->status = EXIT_INPUT;
    return EXIT_INPUT;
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
    loader_push_vehicle_set(L, c->name, where);
    lfields_to_vehicle(L, -1, c->p, c->meta, c->meta_base, where);
    const char *msg = params_check(c->p);
    if (msg) lfields_input_error(L, where, "%s", msg);
    return 0;
}

int script_load_vehicle(Script *s, const char *name, Params *p, const Field *meta, void *meta_base, char *err,
                        size_t errlen)
{
    Params tmp = *p;
    VehicleCtx c = { name, &tmp, meta, meta_base };
    int rc = loader_protect(s, s->L, vehicle_protected, &c, 0, "to load a file", name, err, errlen);
    if (rc == 0) *p = tmp;
    return rc;
}

