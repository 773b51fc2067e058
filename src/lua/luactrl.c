/*
 * luactrl.c -- a controller written in Lua, behind the CtrlOps interface.
 *
 * The plugin's table is `self`; step(self, sensors, dt) runs at the
 * simulation rate, so the sensors table is made once per controller and
 * its numbers are overwritten in place each step (no garbage per step).
 * The sensor subtables are put back into it every step, so a plugin that
 * replaces or clears one cannot break the next call.  Each controller runs
 * on its own Lua thread with its own instruction budget per call.  Any
 * failure (an error, the budget, the memory cap, a wrong result) makes
 * step return -1 with a message naming the file; the controller then lets
 * go of its Lua objects, the runner falls back to passive.
 */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <lauxlib.h>

#include "lualayer.h"
#include "sandbox.h"

/* Slots of the holder table that keeps a controller's Lua objects alive
 * under one registry reference. */
enum { H_SELF = 1, H_SENSORS, H_THREAD, H_SUB };

static const char *const axis_keys[] = { "heave", "pitch", "roll" };

/* The sensor view as Lua sees it: named axes for the cab, lists 1..4 for
 * mounts and wheels, lists 1..10 (params.h order) for the state. */
static const struct SensorRow {
    const char *name;
    size_t offset;
    int n;
    const char *const *keys;   /* NULL: a list */
} sensor_rows[] = {
    { "cab_vel", offsetof(Sensors, cab_vel), 3, axis_keys },
    { "cab_acc", offsetof(Sensors, cab_acc), 3, axis_keys },
    { "mount_travel", offsetof(Sensors, mount_travel), NMOUNT, NULL },
    { "mount_vel", offsetof(Sensors, mount_vel), NMOUNT, NULL },
    { "mount_passive", offsetof(Sensors, mount_passive), NMOUNT, NULL },
    { "band_lo", offsetof(Sensors, band_lo), NMOUNT, NULL },
    { "band_hi", offsetof(Sensors, band_hi), NMOUNT, NULL },
    { "tire_force", offsetof(Sensors, tire_force), NWHEEL, NULL },
    { "road", offsetof(Sensors, road), NWHEEL, NULL },
    { "q", offsetof(Sensors, q), NQ, NULL },
    { "qd", offsetof(Sensors, qd), NQ, NULL },
};
#define NROWS ((int)(sizeof sensor_rows / sizeof sensor_rows[0]))

typedef struct LuaCtrl {
    Script *script;
    lua_State *T;          /* the controller's thread; NULL once it failed */
    int ref;               /* registry reference to the holder table */
    long budget;
    char file[160];        /* shorter than Ctrl.err, so messages keep their tail */
    const Sensors *in;     /* the step's input and output, for the protected call */
    double out[NMOUNT];
} LuaCtrl;

static void fill_row(lua_State *T, const struct SensorRow *row, const Sensors *s)
{
    const double *v = (const double *)((const char *)s + row->offset);
    for (int i = 0; i < row->n; i++) {
        lua_pushnumber(T, v[i]);
        if (row->keys) lua_setfield(T, -2, row->keys[i]);
        else lua_rawseti(T, -2, i + 1);
    }
}

static int step_protected(lua_State *T)
{
    LuaCtrl *lc = lua_touserdata(T, 1);
    const Sensors *s = lc->in;
    lua_rawgeti(T, LUA_REGISTRYINDEX, lc->ref);   /* 2: holder */
    lua_rawgeti(T, 2, H_SENSORS);                 /* 3: sensors */
    lua_pushnumber(T, s->t);
    lua_setfield(T, 3, "t");
    lua_pushnumber(T, s->dt);
    lua_setfield(T, 3, "dt");
    for (int r = 0; r < NROWS; r++) {
        lua_rawgeti(T, 2, H_SUB + r);
        fill_row(T, &sensor_rows[r], s);
        lua_setfield(T, 3, sensor_rows[r].name);
    }
    lua_rawgeti(T, 2, H_SELF);                    /* 4: self */
    int base = lua_gettop(T);
    lua_getfield(T, 4, "step");
    lua_pushvalue(T, 4);
    lua_pushvalue(T, 3);
    lua_pushnumber(T, s->dt);
    lua_call(T, 3, LUA_MULTRET);
    int n = lua_gettop(T) - base;
    if (n == 1 && lua_istable(T, -1)) {           /* a table of four */
        lua_Unsigned len = lua_rawlen(T, -1);
        if (len != NMOUNT)
            return luaL_error(T, "%s: step returned a table of %d forces, expected %d", lc->file, (int)len, NMOUNT);
        for (int i = 1; i <= NMOUNT; i++) lua_rawgeti(T, base + 1, i);
        base++;
        n = NMOUNT;
    }
    if (n != NMOUNT)
        return luaL_error(T, "%s: step returned %d forces, expected %d", lc->file, n, NMOUNT);
    for (int i = 0; i < NMOUNT; i++) {
        if (lua_type(T, base + 1 + i) != LUA_TNUMBER)
            return luaL_error(T, "%s: step returned a %s as force %d, expected a number", lc->file,
                              luaL_typename(T, base + 1 + i), i + 1);
        lc->out[i] = lua_tonumber(T, base + 1 + i);
        if (!isfinite(lc->out[i]))
            return luaL_error(T, "%s: step returned a non-finite force %d", lc->file, i + 1);
    }
    return 0;
}

/* Takes the message of a failed call on T, then lets go of the Lua side:
 * its memory (a runaway table, say) becomes garbage for the other lanes. */
static void fail(Ctrl *c, LuaCtrl *lc, int status)
{
    if (status == LUA_ERRMEM)
        sandbox_errmem_message(lc->T, lc->file, c->err, sizeof c->err);
    else if (lua_type(lc->T, -1) == LUA_TSTRING)
        snprintf(c->err, sizeof c->err, "%s", lua_tostring(lc->T, -1));
    else
        snprintf(c->err, sizeof c->err, "%.160s: raised a %s value", lc->file, luaL_typename(lc->T, -1));
    for (char *p = c->err; *p; p++)
        if (*p == '\n' || *p == '\r') *p = ' ';
    lua_pop(lc->T, 1);
    luaL_unref(lc->T, LUA_REGISTRYINDEX, lc->ref);
    lc->T = NULL;
}

static int luactrl_step(Ctrl *c, const Sensors *s, double u[NMOUNT])
{
    LuaCtrl *lc = c->state;
    if (!lc->T) {
        if (!c->err[0]) snprintf(c->err, sizeof c->err, "%.160s: failed earlier", lc->file);
        return -1;
    }
    lc->in = s;
    lua_State *T = lc->T;                          /* fail() lets go of lc->T */
    SandboxBudget saved = sandbox_budget_push(T, lc->budget, "per call; raise it with --budget");
    lua_pushcfunction(T, step_protected);
    lua_pushlightuserdata(T, lc);
    int status = lua_pcall(T, 1, 0, 0);
    if (status != LUA_OK) fail(c, lc, status);    /* before the pop: the message needs the call's limits */
    sandbox_budget_pop(T, saved);
    if (status != LUA_OK) return -1;
    memcpy(u, lc->out, sizeof lc->out);
    return 0;
}

/* reset(self) if the plugin has one, else init(self) again. */
static int reset_protected(lua_State *T)
{
    LuaCtrl *lc = lua_touserdata(T, 1);
    lua_rawgeti(T, LUA_REGISTRYINDEX, lc->ref);
    lua_rawgeti(T, -1, H_SELF);
    if (lua_getfield(T, -1, "reset") == LUA_TNIL) {
        lua_pop(T, 1);
        lua_getfield(T, -1, "init");
    }
    if (lua_isnil(T, -1)) return 0;
    lua_pushvalue(T, -2);
    lua_call(T, 1, 0);
    return 0;
}

static void luactrl_reset(Ctrl *c)
{
    LuaCtrl *lc = c->state;
    if (!lc->T) return;
    const ScriptOpts *o = script_opts(lc->script);
    lua_State *T = lc->T;
    SandboxBudget saved = sandbox_budget_push(T, o->load_budget, "to reset a controller");
    lua_pushcfunction(T, reset_protected);
    lua_pushlightuserdata(T, lc);
    int status = lua_pcall(T, 1, 0, 0);
    if (status != LUA_OK) fail(c, lc, status);   /* the next step reports it */
    sandbox_budget_pop(T, saved);
}

static void luactrl_free(Ctrl *c)
{
    LuaCtrl *lc = c->state;
    if (lc->T) luaL_unref(lc->T, LUA_REGISTRYINDEX, lc->ref);
    script_release(lc->script);
    free(lc);
}

static const CtrlOps luactrl_ops = { luactrl_step, luactrl_reset, luactrl_free };

Ctrl *luactrl_new(lua_State *L, int ctrl_idx, const char *name, const char *file)
{
    Script *s = script_of(L);
    ctrl_idx = lua_absindex(L, ctrl_idx);
    /* all Lua work first, so that a failure leaves nothing to undo */
    if (lua_getfield(L, ctrl_idx, "init") == LUA_TFUNCTION) {
        lua_pushvalue(L, ctrl_idx);
        lua_call(L, 1, 0);
    } else {
        lua_pop(L, 1);
    }
    lua_createtable(L, H_SUB + NROWS, 0);
    int holder = lua_gettop(L);
    lua_pushvalue(L, ctrl_idx);
    lua_rawseti(L, holder, H_SELF);
    lua_createtable(L, 0, NROWS + 2);
    lua_rawseti(L, holder, H_SENSORS);
    lua_State *T = lua_newthread(L);
    lua_rawseti(L, holder, H_THREAD);
    for (int r = 0; r < NROWS; r++) {
        lua_createtable(L, sensor_rows[r].keys ? 0 : sensor_rows[r].n, sensor_rows[r].keys ? sensor_rows[r].n : 0);
        lua_rawseti(L, holder, H_SUB + r);
    }
    int ref = luaL_ref(L, LUA_REGISTRYINDEX);   /* pops the holder */
    LuaCtrl *lc = calloc(1, sizeof *lc);
    Ctrl *c = lc ? ctrl_new(&luactrl_ops, lc, name) : NULL;
    if (!c) {
        free(lc);
        luaL_unref(L, LUA_REGISTRYINDEX, ref);
        luaL_error(L, "%s: out of memory", file);
    }
    lc->ref = ref;
    lc->script = s;
    lc->T = T;
    lc->budget = script_opts(s)->budget;
    snprintf(lc->file, sizeof lc->file, "%s", file);
    script_retain(s);
    return c;
}
