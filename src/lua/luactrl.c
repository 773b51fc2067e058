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
#include "luactrl.h"

#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <lauxlib.h>

#include "contain.h"
#include "lfields.h"
#include "scenario.h"
#include "sandbox.h"
#include "script_state.h"

/* Slots of the holder table that keeps a controller's Lua objects alive
 * under one registry reference. */
enum { H_SELF = 1, H_SENSORS, H_THREAD, H_SUB };

/* The sensor view is the core's sensor_fields schema: numbers for the
 * scalars, named axes for the cab, lists 1..n for mounts, wheels and the
 * state (params.h order).  Subtables are made once, in holder slots
 * H_SUB + row. */
static int nrows(void)
{
    static int n;
    if (!n)
        while (sensor_fields[n].name) n++;
    return n;
}

typedef struct LuaCtrl {
    Script *script;
    lua_State *T;          /* the controller's thread; NULL once it failed */
    int ref;               /* registry reference to the holder table */
    long budget;
    int retained;          /* holds a reference to its Script (luactrl_retain) */
    char file[160];        /* shorter than Ctrl.err, so messages keep their tail */
    double doom_t;         /* from this simulated time on it fails (ScriptOpts.doom); HUGE_VAL */
    const char *doom_msg;
    const Sensors *in;     /* the step's input and output, for the protected call */
    double out[NMOUNT];
} LuaCtrl;

/* Sets field row of the sensors table at index 3 from s. */
static void fill_row(lua_State *T, int holder, int r, const Sensors *s)
{
    const SensorField *row = &sensor_fields[r];
    const double *v = (const double *)((const char *)s + row->offset);
    if (row->n == 1) {
        lua_pushnumber(T, v[0]);
    } else {
        lua_rawgeti(T, holder, H_SUB + r);
        for (int i = 0; i < row->n; i++) {
            lua_pushnumber(T, v[i]);
            if (row->keys) lua_setfield(T, -2, row->keys[i]);
            else lua_rawseti(T, -2, i + 1);
        }
    }
    lua_setfield(T, 3, row->name);
}

static int step_protected(lua_State *T)
{
    LuaCtrl *lc = lua_touserdata(T, 1);
    const Sensors *s = lc->in;
    lua_rawgeti(T, LUA_REGISTRYINDEX, lc->ref);   /* 2: holder */
    lua_rawgeti(T, 2, H_SENSORS);                 /* 3: sensors */
    for (int r = 0; r < nrows(); r++) fill_row(T, 2, r, s);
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
    else if (status == LUA_OK)                        /* c->err holds the message */
        ;
    else if (lua_type(lc->T, -1) == LUA_TSTRING)
        snprintf(c->err, sizeof c->err, "%s", lua_tostring(lc->T, -1));
    else if (lfields_input_message(lc->T, -1)) {      /* a bad scenario made inside the step */
        snprintf(c->err, sizeof c->err, "%s", lua_tostring(lc->T, -1));
        lua_pop(lc->T, 1);
    }
    else
        snprintf(c->err, sizeof c->err, "%.160s: raised a %s value", lc->file, luaL_typename(lc->T, -1));
    char raw[sizeof c->err];
    memcpy(raw, c->err, sizeof raw);
    sandbox_escape_text(c->err, sizeof c->err, raw);   /* shown on terminals and in tables */
    for (char *p = c->err; *p; p++)
        if (*p == '\n' || *p == '\r') *p = ' ';
    lua_pop(lc->T, 1);
    luaL_unref(lc->T, LUA_REGISTRYINDEX, lc->ref);
    lc->T = NULL;
}

static _Thread_local int stepping;

int luactrl_in_step(void) { return stepping > 0; }

static int luactrl_step(Ctrl *c, const Sensors *s, double u[NMOUNT])
{
    LuaCtrl *lc = c->state;
    if (!lc->T) {
        if (!c->err[0]) snprintf(c->err, sizeof c->err, "%.160s: failed earlier", lc->file);
        return -1;
    }
    lc->in = s;
    lua_State *T = lc->T;                          /* fail() lets go of lc->T */
    if (s->t >= lc->doom_t) {                      /* it killed the process there in an earlier try */
        snprintf(c->err, sizeof c->err, "%s", lc->doom_msg);
        lua_pushnil(T);
        fail(c, lc, LUA_OK);
        return -1;
    }
    contain_publish_who(lc->file);
    contain_publish_step(c->name, s->t);
    SandboxBudget saved = sandbox_budget_push(T, lc->budget, "per call; raise it with --budget");
    lua_pushcfunction(T, step_protected);
    lua_pushlightuserdata(T, lc);
    stepping++;
    int status = lua_pcall(T, 1, 0, 0);
    stepping--;
    if (status == LUA_OK && sandbox_fault(T)) {     /* a limit the plugin caught still ends its step */
        lua_pushstring(T, sandbox_fault(T));
        status = LUA_ERRRUN;
    }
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

/* The simulated time a reset is published at: before every step, so a
 * controller that killed its process in a reset fails in the next try
 * before its reset and from its first step on. */
#define RESET_T (-1.0)

static void luactrl_reset(Ctrl *c)
{
    LuaCtrl *lc = c->state;
    if (!lc->T) return;
    const ScriptOpts *o = script_opts(lc->script);
    lua_State *T = lc->T;
    if (lc->doom_t <= RESET_T) {
        snprintf(c->err, sizeof c->err, "%s", lc->doom_msg);
        lua_pushnil(T);
        fail(c, lc, LUA_OK);                     /* the next step reports it */
        return;
    }
    contain_publish_who(lc->file);
    contain_publish_step(c->name, RESET_T);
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
    if (lc->retained) script_release(lc->script);
    free(lc);
}

static const CtrlOps luactrl_ops = { luactrl_step, luactrl_reset, luactrl_free, NULL };

/* Nesting of parameter tables the fingerprint follows, and entries it
 * looks at in all; deeper or further ones count as changed on every
 * reload, which is safe.  The total bounds the walk whatever the table:
 * one that contains itself 64 times would be 64^5 entries deep. */
#define FP_DEPTH 4
#define FP_MAX_ENTRIES 4096

/* An order-free hash of a parameter table at idx: the sum of one hash per
 * (path, value), so that pairs()'s order does not matter.  *left counts
 * down the entries the walk may still visit. */
static unsigned long long params_fp(lua_State *L, int idx, unsigned long long path, int depth, int *left)
{
    unsigned long long sum = 0;
    idx = lua_absindex(L, idx);
    for (lua_pushnil(L); lua_next(L, idx); lua_pop(L, 1)) {
        if (--*left < 0) {                         /* too big to compare: new on every load */
            lua_pop(L, 2);
            return sum + (unsigned long long)lua_topointer(L, idx);
        }
        size_t n;
        lua_pushvalue(L, -2);                      /* tostring on a copy: lua_next needs the key */
        const char *k = lua_tolstring(L, -1, &n);
        unsigned long long h = field_hash_bytes(path, k ? k : "?", k ? n : 1);
        lua_pop(L, 1);
        int t = lua_type(L, -1);
        h = field_hash_bytes(h, &t, sizeof t);
        if (t == LUA_TTABLE) {
            sum += depth < FP_DEPTH ? params_fp(L, -1, h, depth + 1, left) : (unsigned long long)lua_topointer(L, -1);
        } else if (t == LUA_TNUMBER) {
            double v = lua_tonumber(L, -1);
            sum += field_hash_bytes(h, &v, sizeof v);
        } else if (t == LUA_TSTRING || t == LUA_TBOOLEAN) {
            const char *v = lua_toboolean(L, -1) ? "1" : "0";
            size_t vn = 1;
            if (t == LUA_TSTRING) v = lua_tolstring(L, -1, &vn);
            sum += field_hash_bytes(h, v, vn);
        } else {
            sum += (unsigned long long)lua_topointer(L, -1);   /* a function: new each load */
        }
    }
    return sum;
}

/* The plugin's source as it is on disk now, hashed. */
static unsigned long long file_fp(const char *path, unsigned long long h)
{
    char buf[4096];
    size_t n;
    FILE *f = fopen(path, "rb");
    if (!f) return h;
    while ((n = fread(buf, 1, sizeof buf, f)) > 0) h = field_hash_bytes(h, buf, n);
    fclose(f);
    return h;
}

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
    lua_createtable(L, H_SUB + nrows(), 0);
    int holder = lua_gettop(L);
    lua_pushvalue(L, ctrl_idx);
    lua_rawseti(L, holder, H_SELF);
    lua_createtable(L, 0, nrows());
    lua_rawseti(L, holder, H_SENSORS);
    lua_State *T = lua_newthread(L);
    lua_rawseti(L, holder, H_THREAD);
    for (int r = 0; r < nrows(); r++) {
        const SensorField *row = &sensor_fields[r];
        if (row->n == 1) continue;
        lua_createtable(L, row->keys ? 0 : row->n, row->keys ? row->n : 0);
        lua_rawseti(L, holder, H_SUB + r);
    }
    int ref = luaL_ref(L, LUA_REGISTRYINDEX);   /* pops the holder */
    LuaCtrl *lc = calloc(1, sizeof *lc);
    char shown[SCENARIO_CTRL_NAME];   /* a file's name heads a column on the user's terminal */
    sandbox_escape_text(shown, sizeof shown, name);
    Ctrl *c = lc ? ctrl_new(&luactrl_ops, lc, shown) : NULL;
    if (!c) {
        free(lc);
        luaL_unref(L, LUA_REGISTRYINDEX, ref);
        luaL_error(L, "%s: out of memory", file);
    }
    lua_getfield(L, ctrl_idx, "params");
    c->fp = file_fp(file, field_hash_bytes(FIELD_HASH_SEED, name, strlen(name)));
    int left = FP_MAX_ENTRIES;
    if (lua_istable(L, -1)) c->fp += params_fp(L, -1, c->fp, 0, &left);
    lua_pop(L, 1);
    lc->ref = ref;
    lc->script = s;
    lc->T = T;
    lc->budget = script_opts(s)->budget;
    lc->doom_t = HUGE_VAL;
    for (int i = 0; i < script_opts(s)->ndoom; i++)
        if (strcmp(script_opts(s)->doom[i].ctrl, c->name) == 0) {
            lc->doom_t = script_opts(s)->doom[i].t;
            lc->doom_msg = script_opts(s)->doom[i].msg;
        }
    snprintf(lc->file, sizeof lc->file, "%s", file);
    return c;
}

void luactrl_retain(Ctrl *c)
{
    LuaCtrl *lc = c->state;
    if (c->ops != &luactrl_ops || lc->retained) return;
    lc->retained = 1;
    script_retain(lc->script);
}
