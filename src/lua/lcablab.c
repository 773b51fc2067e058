/*
 * lcablab.c -- the `cablab` Lua module: scenarios, controllers, runs, and
 * the model's parameters, equilibrium, modes, linear matrices and roads.
 *
 * Scenario tables are checked against the core's field tables
 * (scenario_section_at, through lfields.h), the same ones `--set` uses.
 * Bad values are raised as input errors (exit status 2) carrying the line
 * of the cablab.scenario call; everything else a script does wrong is a
 * plain Lua error (status 3).  cablab.run is the run of runbuild.h, the
 * one `cablab run` does.
 */
#include "lcablab.h"

#include <ctype.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <lauxlib.h>

#include "emit.h"
#include "lfields.h"
#include "linemap.h"
#include "linear.h"
#include "loader.h"
#include "luactrl.h"
#include "metrics.h"
#include "mpc.h"
#include "road.h"
#include "runbuild.h"
#include "sandbox.h"
#include "script_state.h"
#include "sim.h"
#include "status.h"

/* A message longer than this is cut; messages are one line anyway. */
#define MSG_LEN 512
/* cablab.road refuses to build more samples than this (80 MB of numbers). */
#define ROAD_MAX_SAMPLES 2000000

static void read_controllers(lua_State *L, int idx, Scenario *scn, const char *where)
{
    char err[MSG_LEN];
    if (lua_getfield(L, idx, "controllers") == LUA_TNIL) {
        lua_pop(L, 1);
        return;
    }
    linemap_at(L, idx, "controllers", "controllers");
    if (!lua_istable(L, -1))
        lfields_field_error(L, where, "controllers", "controllers: expects a list of names, got %s",
                            luaL_typename(L, -1));
    scn->ncontrollers = 0;
    lua_Integer n = (lua_Integer)lua_rawlen(L, -1);
    for (lua_Integer i = 1; i <= n; i++) {
        if (lua_rawgeti(L, -1, i) != LUA_TSTRING)
            lfields_field_error(L, where, "controllers", "controllers[%d]: expects a name, got %s", (int)i,
                                luaL_typename(L, -1));
        if (scenario_add_controller(scn, lua_tostring(L, -1), err, sizeof err))
            lfields_field_error(L, where, "controllers", "%s", err);
        lua_pop(L, 1);
    }
    lua_pop(L, 1);
}

static int is_plugin_key(const Scenario *scn, const char *key)
{
    char stem[SCENARIO_CTRL_NAME];
    for (int i = 0; i < scn->ncontrollers; i++)
        if (lfields_ctrl_stem(scn->controllers[i], stem, sizeof stem) == 0 && strcmp(stem, key) == 0)
            return 1;
    return 0;
}

static void unknown_top_key(lua_State *L, const Scenario *scn, const char *key, const char *where)
{
    char stem[SCENARIO_CTRL_NAME];
    FieldSuggest sg = { key, NULL, 0 };
    const ScenarioSection *sec;
    for (int i = 0; (sec = scenario_section_at(i)); i++) {
        if (*sec->name) field_suggest(&sg, sec->name);
        else for (const Field *f = sec->fields; f->name; f++) field_suggest(&sg, f->name);
    }
    field_suggest(&sg, "controllers");
    for (int i = 0; i < scn->ncontrollers; i++)
        if (lfields_ctrl_stem(scn->controllers[i], stem, sizeof stem) == 0) field_suggest(&sg, stem);
    /* the suggestion may point into stem, so the message is made here */
    lfields_field_error(L, where, key, "unknown field %s%s%s%s", key, sg.best ? " (did you mean " : "",
                        sg.best ? sg.best : "", sg.best ? "?)" : "");
}

void lcablab_to_scenario(lua_State *L, int idx, Scenario *scn, const char *where)
{
    char prefix[80], err[MSG_LEN];
    idx = lua_absindex(L, idx);
    luaL_checkstack(L, 8, "scenario");
    read_controllers(L, idx, scn, where);
    /* every key must be a field, a section, the list or a plugin's parameters */
    for (lua_pushnil(L); lua_next(L, idx); lua_pop(L, 1)) {
        if (lua_type(L, -2) != LUA_TSTRING)
            lfields_input_error(L, where, "scenario: unexpected list entry (fields are name = value)");
        const char *key = lua_tostring(L, -2);
        linemap_at(L, idx, key, key);
        const ScenarioSection *sec = scenario_section(key);
        int vehicle = sec && sec->fields == params_fields;
        if (vehicle && lua_type(L, -1) == LUA_TSTRING) {   /* vehicle = "NAME": a named set */
            loader_push_vehicle_set(L, lua_tostring(L, -1), where);
            lua_replace(L, -2);
        }
        if (sec && *sec->name) {
            if (!lua_istable(L, -1))
                lfields_field_error(L, where, key, "%s: expects a table of fields, got %s", key,
                                    luaL_typename(L, -1));
            snprintf(prefix, sizeof prefix, "%s.", key);
            if (vehicle) lfields_to_vehicle(L, -1, &scn->vehicle, NULL, NULL, where);
            else lfields_fill(L, -1, sec->fields, (char *)scn + sec->offset, prefix, where, NULL);
        } else if (is_plugin_key(scn, key)) {
            if (!lua_istable(L, -1))
                lfields_field_error(L, where, key, "%s: expects a table of plugin parameters, got %s", key,
                                    luaL_typename(L, -1));
        } else if (strcmp(key, "controllers") != 0 && !field_find(scenario_section("")->fields, key)) {
            unknown_top_key(L, scn, key, where);
        }
    }
    for (const Field *f = scenario_section("")->fields; f->name; f++) {
        if (lua_getfield(L, idx, f->name) != LUA_TNIL) {
            linemap_at(L, idx, f->name, f->name);
            lfields_set(L, f, scn, -1, "", where);
        }
        lua_pop(L, 1);
    }
    if (scenario_check(scn, err, sizeof err)) lfields_input_error(L, where, "%s", err);
    /* the name heads the table on the user's terminal */
    char raw[sizeof scn->name];
    memcpy(raw, scn->name, sizeof raw);
    sandbox_escape_text(scn->name, sizeof scn->name, raw);
}

/* Raises an error naming the script and line that called the running C
 * function (lfields_where: the nearest Lua caller, also through pcall,
 * where luaL_error's luaL_where names nothing). */
static int module_error(lua_State *L, const char *fmt, ...)
{
    char msg[MSG_LEN];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    lfields_where(L);
    lua_pushstring(L, msg);
    lua_concat(L, 2);
    return lua_error(L);
}

/* luaL_checktype for a table, its error naming the caller's line. */
static void check_table(lua_State *L, int idx, const char *what)
{
    if (!lua_istable(L, idx))
        module_error(L, "%s: expects a table, got %s", what, luaL_typename(L, idx));
}

/* ---- cablab.scenario / cablab.controller ------------------------------ */

static int l_scenario(lua_State *L)
{
    Scenario scn;
    check_table(L, 1, "cablab.scenario");
    lua_settop(L, 1);
    const char *where = lfields_where(L);
    scenario_default(&scn);
    lcablab_to_scenario(L, 1, &scn, where);
    lfields_mark_scenario(L, 1, where);
    lua_settop(L, 1);
    return 1;
}

static int l_controller(lua_State *L)
{
    static const struct { const char *key; int type; int required; } keys[] = {
        { "step", LUA_TFUNCTION, 1 }, { "init", LUA_TFUNCTION, 0 }, { "reset", LUA_TFUNCTION, 0 },
        { "params", LUA_TTABLE, 0 }, { "name", LUA_TSTRING, 0 },
    };
    check_table(L, 1, "cablab.controller");
    lua_settop(L, 1);
    for (size_t i = 0; i < sizeof keys / sizeof keys[0]; i++) {
        int t = lua_getfield(L, 1, keys[i].key);
        if (t != keys[i].type && (keys[i].required || t != LUA_TNIL))
            module_error(L, "cablab.controller: %s must be a %s, got %s", keys[i].key,
                       lua_typename(L, keys[i].type), luaL_typename(L, -1));
        lua_pop(L, 1);
    }
    lfields_mark_controller(L, 1);
    lua_settop(L, 1);
    return 1;
}

/* ---- Emit over Lua: results as tables ---------------------------------- */

/* The open table is on top; a keyed value goes in by name, an unkeyed one
 * (inside an array) at the end. */
static void le_set(Emit *e, const char *key)
{
    lua_State *L = e->ud;
    if (key) lua_setfield(L, -2, key);
    else lua_rawseti(L, -2, (lua_Integer)lua_rawlen(L, -2) + 1);
}

static void le_open(Emit *e, const char *key, int is_array)
{
    (void)is_array;
    lua_newtable((lua_State *)e->ud);
    lua_pushstring((lua_State *)e->ud, key ? key : "");   /* remembered for close */
    lua_insert((lua_State *)e->ud, -2);
}

/* The stack is parent, key, table: the table goes into the parent. */
static void le_close(Emit *e)
{
    lua_State *L = e->ud;
    const char *key = lua_tostring(L, -2);
    if (*key) {
        lua_setfield(L, -3, key);
        lua_pop(L, 1);
    } else {
        lua_remove(L, -2);
        le_set(e, NULL);
    }
}

/* A figure that does not exist (a reduction against nothing) is NaN, where
 * JSON has null: a nil would drop the key. */
static void le_num(Emit *e, const char *key, double v)
{
    lua_pushnumber((lua_State *)e->ud, v);
    le_set(e, key);
}

static void le_str(Emit *e, const char *key, const char *v)
{
    lua_pushstring((lua_State *)e->ud, v);
    le_set(e, key);
}

static void le_bool(Emit *e, const char *key, int v)
{
    lua_pushboolean((lua_State *)e->ud, v);
    le_set(e, key);
}

/* ---- cablab.run ------------------------------------------------------- */

/* cablab.run inside a controller inside cablab.run...: each level is a C
 * stack of the interpreter and the simulation, and Lua's own C-stack limit
 * does not see them (each controller has its own Lua thread). */
#define RUN_MAX_DEPTH 3
static _Thread_local int run_depth;

static int sim_box_gc(lua_State *L)
{
    Sim **box = lua_touserdata(L, 1);
    sim_free(*box);
    *box = NULL;
    return 0;
}

/* Refuses a simulation that takes the Script over its max_sim_s. */
static void check_sim_time(lua_State *L, Script *s, double seconds, const char *what, const char *where)
{
    if (script_charge_sim(s, seconds))
        lfields_input_error(L, where, "%s: %g s more of simulation is over this session's limit of %g s", what,
                            seconds, script_opts(s)->max_sim_s);
}

typedef struct RunCtx {
    Script *s;
    lua_State *L;
} RunCtx;

/* The maker of the run's controllers: loader_ctrl_new, as for the file's
 * own run, with the plugin parameters of the scenario table at index 1;
 * the controllers stay inside the state (luactrl_retain). */
static Ctrl *run_make(void *ud, const Scenario *scn, const Model *m, const char *name, int *status, char *err,
                      size_t errlen)
{
    RunCtx *c = ud;
    return loader_ctrl_new(c->s, c->L, 1, scn, m, name, status, err, errlen);
}

/* The place to raise a failed build's err from: where, or "" when err
 * already names a line of where's file.  A plugin's parameters are checked
 * against the scenario table (loader_ctrl_new), so the message names the
 * table's line or its field's; where again would repeat the file once per
 * level of nested runs. */
static const char *build_place(const char *err, const char *where)
{
    size_t n = strlen(where);
    while (n && (where[n - 1] == ' ' || where[n - 1] == ':')) n--;
    while (n && isdigit((unsigned char)where[n - 1])) n--;
    if (n < 2 || where[n - 1] != ':') return where;   /* not "file:line:" */
    return strncmp(err, where, n) == 0 && isdigit((unsigned char)err[n]) ? "" : where;
}

/* cablab.run(scenario) -> { {controller = "passive", rms = {...}, ...}, ...,
 * passive = <the same table>, ... }: the same records as run --json, from
 * the same run (runbuild.h). */
static int l_run(lua_State *L)
{
    Script *s = script_of(L);
    const ScriptOpts *o = script_opts(s);
    Scenario scn;
    char err[MSG_LEN];
    int status;
    sandbox_check(L);
    check_table(L, 1, "cablab.run");
    lua_settop(L, 1);
    const char *where = lfields_scenario_where(L, 1);
    if (!where) where = lfields_where(L);
    scenario_default(&scn);
    lcablab_to_scenario(L, 1, &scn, where);
    check_sim_time(L, s, scn.duration, "cablab.run", where);
    if (luactrl_in_step())
        return module_error(L, "cablab.run: not inside a controller's step (a step runs at the simulation "
                            "rate; run studies from a scenario program)");
    if (run_depth >= RUN_MAX_DEPTH)
        return module_error(L, "cablab.run: runs nested %d deep (a controller whose init runs a scenario "
                            "listing itself?)", run_depth);
    script_note_run(s);

    Sim **box = lua_newuserdatauv(L, sizeof *box, 0);   /* frees the sim on any error */
    *box = NULL;
    lua_createtable(L, 0, 1);
    lua_pushcfunction(L, sim_box_gc);
    lua_setfield(L, -2, "__gc");
    lua_setmetatable(L, -2);
    RunCtx ctx = { s, L };
    run_depth++;                 /* neither call raises, so the count and the clock come back */
    double left = sandbox_clock_stop(L);
    *box = run_build(&scn, o, RUN_PROGRAM, run_make, &ctx, &status, err, sizeof err);
    int rc = *box ? run_steps(*box, o, NULL, NULL, err, sizeof err) : status;
    sandbox_clock_go(L, left);
    run_depth--;
    if (!*box && rc == EXIT_INPUT) lfields_input_error(L, build_place(err, where), "%s", err);
    if (!*box) return module_error(L, "%s", err);
    if (rc == EXIT_SCRIPT) {      /* a limit: it ends the program */
        char msg[MSG_LEN + 300];
        snprintf(msg, sizeof msg, "%scablab.run: %s", where, err);
        return sandbox_fail(L, msg);
    }
    if (rc) return module_error(L, "cablab.run: %s", err);
    Emit e = { L, le_open, le_close, le_num, le_str, le_bool };
    lua_createtable(L, sim_nlanes(*box), sim_nlanes(*box));
    for (int i = 0; i < sim_nlanes(*box); i++) {
        sim_emit_lane(*box, i, &e);              /* appended at [i + 1] */
        lua_rawgeti(L, -1, i + 1);
        lua_setfield(L, -2, sim_lane(*box, i)->ctrl->name);
    }
    sim_free(*box);
    *box = NULL;
    return 1;
}

/* ---- the model -------------------------------------------------------- */

/* The parameter set with the overrides of the optional table at idx. */
static void read_vehicle(lua_State *L, int idx, Params *p)
{
    params_default(p);
    if (lua_isnoneornil(L, idx)) return;
    check_table(L, idx, "vehicle");
    const char *where = lfields_where(L);
    lfields_fill(L, idx, params_fields, p, "vehicle.", where, NULL);
    const char *msg = params_check(p);
    if (msg) lfields_input_error(L, where, "%s", msg);
}

static void make_model(lua_State *L, int idx, Model *m)
{
    Params p;
    char err[MSG_LEN];
    read_vehicle(L, idx, &p);
    if (model_init(m, &p, err, sizeof err)) lfields_input_error(L, lfields_where(L), "%s", err);
}

static void push_vec(lua_State *L, const double *v, int n)
{
    lua_createtable(L, n, 0);
    for (int i = 0; i < n; i++) {
        lua_pushnumber(L, v[i]);
        lua_rawseti(L, -2, i + 1);
    }
}

static int l_params(lua_State *L)
{
    Params p;
    read_vehicle(L, 1, &p);
    lfields_push(L, params_fields, &p);
    return 1;
}

/* cablab.equilibrium(vehicle) -> { q = {10}, coords = {names}, tire_force = {4},
 * mount_force = {4}, deflection = {12} } (static, absolute) */
static int l_equilibrium(lua_State *L)
{
    Model m;
    make_model(L, 1, &m);
    lua_newtable(L);
    push_vec(L, m.q0, NQ);
    lua_setfield(L, -2, "q");
    lua_createtable(L, NQ, 0);
    for (int j = 0; j < NQ; j++) {
        lua_pushstring(L, params_coord_name(j));
        lua_rawseti(L, -2, j + 1);
    }
    lua_setfield(L, -2, "coords");
    push_vec(L, m.f0 + E_TIRE, NWHEEL);
    lua_setfield(L, -2, "tire_force");
    push_vec(L, m.f0 + E_MOUNT, NMOUNT);
    lua_setfield(L, -2, "mount_force");
    push_vec(L, m.defl0, NELEM);
    lua_setfield(L, -2, "deflection");
    return 1;
}

/* The linear model of the vehicle at idx.  Linear holds GSL memory, so
 * callers copy out what they need and free it before touching Lua again:
 * a Lua error in between would leak it. */
static void make_linear(lua_State *L, int idx, Linear *lin)
{
    Model m;
    make_model(L, idx, &m);
    if (linear_new(lin, &m)) module_error(L, "out of memory");
}

/* cablab.modes(vehicle) -> { {freq_hz =, damping_ratio =, dominant =, shape = {10}}, ... } */
static int l_modes(lua_State *L)
{
    Linear lin;
    Mode modes[NQ];
    make_linear(L, 1, &lin);
    int rc = linear_modes(&lin, modes);
    linear_free(&lin);
    if (rc) return module_error(L, "cablab.modes: the eigenvalue solver failed");
    lua_createtable(L, NQ, 0);
    for (int k = 0; k < NQ; k++) {
        lua_createtable(L, 0, 4);
        lua_pushnumber(L, modes[k].freq_hz);
        lua_setfield(L, -2, "freq_hz");
        lua_pushnumber(L, modes[k].damping_ratio);
        lua_setfield(L, -2, "damping_ratio");
        lua_pushstring(L, modes[k].dominant);
        lua_setfield(L, -2, "dominant");
        push_vec(L, modes[k].shape, NQ);
        lua_setfield(L, -2, "shape");
        lua_rawseti(L, -2, k + 1);
    }
    return 1;
}

/* cablab.linear(vehicle) -> { A =, Bu =, Bw =, Cy =, Du =, Dw = }, each a
 * list of rows */
static int l_linear(lua_State *L)
{
    enum { NMAT = 6 };
    static const char *const names[NMAT] = { "A", "Bu", "Bw", "Cy", "Du", "Dw" };
    double buf[NMAT][NX * NX];
    size_t rows[NMAT], cols[NMAT];
    Linear lin;
    make_linear(L, 1, &lin);
    const gsl_matrix *mats[NMAT] = { lin.A, lin.Bu, lin.Bw, lin.Cy, lin.Du, lin.Dw };
    for (int i = 0; i < NMAT; i++) {
        rows[i] = mats[i]->size1;
        cols[i] = mats[i]->size2;
        gsl_matrix_view v = gsl_matrix_view_array(buf[i], rows[i], cols[i]);
        gsl_matrix_memcpy(&v.matrix, mats[i]);
    }
    linear_free(&lin);
    lua_newtable(L);
    for (int i = 0; i < NMAT; i++) {
        lua_createtable(L, (int)rows[i], 0);
        for (size_t r = 0; r < rows[i]; r++) {
            push_vec(L, buf[i] + r * cols[i], (int)cols[i]);
            lua_rawseti(L, -2, (lua_Integer)r + 1);
        }
        lua_setfield(L, -2, names[i]);
    }
    return 1;
}

/* cablab.lqr(vehicle, weights) -> K, 4 rows of 20: the LQR of the MPC's
 * stage cost (weights as in a scenario's mpc = {...}: q_acc, q_vel,
 * q_travel, r, ts), for u = -K [q; qd] on top of the linear damper. */
static int l_lqr(lua_State *L)
{
    Model m;
    MpcCfg c;
    double K[NMOUNT][NX];
    char err[MSG_LEN];
    lua_settop(L, 2);
    const char *where = lfields_where(L);
    make_model(L, 1, &m);
    mpc_cfg_default(&c);
    if (!lua_isnil(L, 2)) {
        check_table(L, 2, "cablab.lqr");
        lfields_fill(L, 2, mpc_fields, &c, "lqr.", where, NULL);
    }
    if (mpc_lqr_gain(&c, &m, K, err, sizeof err)) lfields_input_error(L, where, "%s", err);
    lua_createtable(L, NMOUNT, 0);
    for (int i = 0; i < NMOUNT; i++) {
        push_vec(L, K[i], NX);
        lua_rawseti(L, -2, i + 1);
    }
    return 1;
}

static int road_box_gc(lua_State *L)
{
    Road **box = lua_touserdata(L, 1);
    road_free(*box);
    *box = NULL;
    return 0;
}

static double opt_number(lua_State *L, int idx, const char *key, double def, const char *where)
{
    int t = lua_getfield(L, idx, key);
    if (t != LUA_TNIL && t != LUA_TNUMBER)
        lfields_field_error(L, where, key, "%s: expects a number, got %s", key, luaL_typename(L, -1));
    double v = t == LUA_TNUMBER ? lua_tonumber(L, -1) : def;
    lua_pop(L, 1);
    return v;
}

/* cablab.road{ class =, speed =, seed =, ..., duration =, dt = } ->
 * { t = {...}, q1 = {...}, ..., q4 = {...} } */
static int l_road(lua_State *L)
{
    static const char *const skip[] = { "duration", "dt", NULL };
    RoadCfg rc;
    Params p;
    char err[MSG_LEN];
    check_table(L, 1, "cablab.road");
    lua_settop(L, 1);
    const char *where = lfields_where(L);
    double duration = opt_number(L, 1, "duration", 10, where), dt = opt_number(L, 1, "dt", 0.001, where);
    if (!(duration > 0) || !(dt > 0) || duration / dt > ROAD_MAX_SAMPLES)
        lfields_input_error(L, where, "cablab.road: duration/dt must give 1 to %d samples", ROAD_MAX_SAMPLES);
    check_sim_time(L, script_of(L), duration, "cablab.road", where);
    road_cfg_default(&rc);
    lfields_fill(L, 1, road_fields, &rc, "road.", where, skip);
    params_default(&p);
    Road **box = lua_newuserdatauv(L, sizeof *box, 0);
    *box = NULL;
    lua_createtable(L, 0, 1);
    lua_pushcfunction(L, road_box_gc);
    lua_setfield(L, -2, "__gc");
    lua_setmetatable(L, -2);
    if (!(*box = road_new(&rc, &p, dt, err, sizeof err))) lfields_input_error(L, where, "%s", err);
    long n = lround(duration / dt) + 1;
    lua_newtable(L);
    int out = lua_gettop(L);
    static const char *const cols[] = { "t", "q1", "q2", "q3", "q4" };
    for (int c = 0; c < 5; c++) {
        lua_createtable(L, (int)n, 0);
        lua_setfield(L, out, cols[c]);
    }
    for (long k = 0; k < n; k++) {
        double q[NWHEEL];
        road_heights(*box, q);
        for (int c = 0; c < 5; c++) {
            lua_getfield(L, out, cols[c]);
            lua_pushnumber(L, c ? q[c - 1] : (double)k * dt);
            lua_rawseti(L, -2, k + 1);
            lua_pop(L, 1);
        }
        road_advance(*box);
    }
    return 1;
}

/* Most cells in one cablab.output row (the app may take fewer). */
#define OUTPUT_MAX_CELLS 256

static int cell_cmp(const void *a, const void *b)
{
    return strcmp(((const ScriptCell *)a)->key, ((const ScriptCell *)b)->key);
}

/* cablab.output{ key = number|string|boolean, ... }: one row into the file
 * the user named (ScriptOpts.output), never a file handle, so a sandboxed
 * script can save its results but cannot choose where. */
static int l_output(lua_State *L)
{
    ScriptCell cells[OUTPUT_MAX_CELLS];
    char err[MSG_LEN];
    int n = 0;
    sandbox_check(L);
    check_table(L, 1, "cablab.output");
    lua_settop(L, 1);
    const ScriptOpts *o = script_opts(script_of(L));
    if (!o->output)
        lfields_input_error(L, lfields_where(L), "cablab.output: no file to write to: pass --out FILE (.csv or .jsonl) to "
                            "cablab run");
    for (lua_pushnil(L); lua_next(L, 1); lua_pop(L, 1)) {
        if (lua_type(L, -2) != LUA_TSTRING || !*lua_tostring(L, -2))
            return module_error(L, "cablab.output: a row's keys are column names, got %s",
                              lua_type(L, -2) == LUA_TSTRING ? "\"\"" : luaL_typename(L, -2));
        if (n == OUTPUT_MAX_CELLS) return module_error(L, "cablab.output: more than %d columns", n);
        /* the table holds the key and value strings while the sink runs */
        ScriptCell *c = &cells[n++];
        c->key = lua_tostring(L, -2);
        c->str = NULL;
        switch (lua_type(L, -1)) {
        case LUA_TNUMBER: c->type = 'n', c->num = lua_tonumber(L, -1); break;
        case LUA_TBOOLEAN: c->type = 'b', c->num = lua_toboolean(L, -1); break;
        case LUA_TSTRING: c->type = 's', c->str = lua_tostring(L, -1); break;
        default:
            return module_error(L, "cablab.output: %s is a %s: a row holds numbers, strings and booleans", c->key,
                              luaL_typename(L, -1));
        }
    }
    if (!n) return module_error(L, "cablab.output: an empty row");
    qsort(cells, (size_t)n, sizeof *cells, cell_cmp);   /* pairs() has no order; columns need one */
    int rc = o->output(o->output_ud, cells, n, err, sizeof err);
    if (rc == SCRIPT_OUTPUT_FULL) {
        char msg[MSG_LEN + 64];
        snprintf(msg, sizeof msg, "%scablab.output: %s", lfields_where(L), err);
        return sandbox_fail(L, msg);
    }
    if (rc) return module_error(L, "cablab.output: %s", err);
    return 0;
}

/* cablab.has_output() -> true when cablab.output has a file: a program
 * that also prints its results can write rows only when asked. */
static int l_has_output(lua_State *L)
{
    lua_pushboolean(L, script_opts(script_of(L))->output != NULL);
    return 1;
}

int luaopen_cablab(lua_State *L)
{
    static const luaL_Reg funcs[] = {
        { "scenario", l_scenario }, { "controller", l_controller }, { "run", l_run },
        { "params", l_params }, { "equilibrium", l_equilibrium }, { "modes", l_modes },
        { "linear", l_linear }, { "lqr", l_lqr }, { "road", l_road }, { "output", l_output },
        { "has_output", l_has_output }, { NULL, NULL },
    };
    luaL_newlib(L, funcs);
    lua_pushliteral(L, CABLAB_VERSION);
    lua_setfield(L, -2, "version");
    return 1;
}
