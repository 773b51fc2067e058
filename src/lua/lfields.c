/*
 * lfields.c -- Lua tables to the core's structs and back, and the input
 * errors a bad table raises.
 *
 * Tables are checked against the core's field tables (params_fields, the
 * scenario's sections), the same ones `--set` uses, so a name or a range
 * means the same thing from Lua and from the command line.  Bad values are
 * raised as input errors (exit status 2), which stay input errors through a
 * script's own pcall; the tables cablab.scenario and cablab.controller
 * made are marked here, so that a scenario's table keeps the place it was
 * written.
 */
#include "lfields.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <lauxlib.h>

#include "linemap.h"
#include "sandbox.h"
#include "script_state.h"
#include "vehicle_set.h"

#define INPUT_ERROR_MT "cablab.InputError"
/* Weak-keyed registry sets of the tables cablab.scenario and
 * cablab.controller made (the value is the call site / true). */
static const char scenario_marks = 0, controller_marks = 0;

/* A message longer than this is cut; messages are one line anyway. */
#define MSG_LEN 512
/* Longest vector field (params: 4); anything longer is a user error. */
#define MAX_VEC 16
/* Room for a rule table's names (7 x 7 short terms). */
#define NAMES_LEN 2048

/* ---- input errors --------------------------------------------------- */

static int input_error_tostring(lua_State *L)
{
    lua_rawgeti(L, 1, 1);
    return 1;
}

void lfields_open(lua_State *L)
{
    luaL_newmetatable(L, INPUT_ERROR_MT);
    lua_pushcfunction(L, input_error_tostring);
    lua_setfield(L, -2, "__tostring");
    lua_pop(L, 1);
}

/* Where the field named path was written, when the record of the load
 * has it (linemap.h); else where, the line of the call.  A place "--set"
 * is the command line's, whatever a file wrote there. */
static const char *field_where(lua_State *L, const char *where, const char *path)
{
    const char *line = strncmp(where, "--set", 5) != 0 ? linemap_where(L, path) : NULL;
    return line ? line : where;
}

/* Raises "<where> <body>" as an input error. */
static int raise_input(lua_State *L, const char *where, const char *body)
{
    char msg[MSG_LEN];
    size_t wl = strlen(where);
    /* where is a file:line, short next to the message; lfields_where's
     * ends with a space already */
    snprintf(msg, sizeof msg, "%.200s%s%.*s", where, wl && where[wl - 1] != ' ' ? " " : "",
             (int)sizeof msg - 202, body);
    lua_createtable(L, 1, 0);
    lua_pushstring(L, msg);
    lua_rawseti(L, -2, 1);
    luaL_setmetatable(L, INPUT_ERROR_MT);
    return lua_error(L);
}

int lfields_input_error(lua_State *L, const char *where, const char *fmt, ...)
{
    char body[MSG_LEN];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(body, sizeof body, fmt, ap);
    va_end(ap);
    return raise_input(L, where, body);
}

int lfields_field_error(lua_State *L, const char *where, const char *path, const char *fmt, ...)
{
    char body[MSG_LEN];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(body, sizeof body, fmt, ap);
    va_end(ap);
    return raise_input(L, field_where(L, where, path), body);
}

int lfields_input_message(lua_State *L, int idx)
{
    idx = lua_absindex(L, idx);
    if (lua_type(L, idx) != LUA_TTABLE || !lua_getmetatable(L, idx)) return 0;
    luaL_getmetatable(L, INPUT_ERROR_MT);
    int same = lua_rawequal(L, -1, -2);
    lua_pop(L, 2);
    if (!same) return 0;
    lua_rawgeti(L, idx, 1);
    return 1;
}

/* ---- tables to structs ------------------------------------------------ */

static int is_marked(lua_State *L, const void *key, int idx)
{
    idx = lua_absindex(L, idx);
    if (lua_rawgetp(L, LUA_REGISTRYINDEX, key) != LUA_TTABLE) {
        lua_pop(L, 1);
        return 0;
    }
    lua_pushvalue(L, idx);
    lua_rawget(L, -2);
    lua_remove(L, -2);
    return 1;  /* leaves the mark (or nil) */
}

/* marks the table at idx with the value on top (popped) */
static void mark(lua_State *L, const void *key, int idx)
{
    idx = lua_absindex(L, idx);
    if (lua_rawgetp(L, LUA_REGISTRYINDEX, key) != LUA_TTABLE) {
        lua_pop(L, 1);
        lua_newtable(L);
        lua_newtable(L);
        lua_pushliteral(L, "k");
        lua_setfield(L, -2, "__mode");
        lua_setmetatable(L, -2);
        lua_pushvalue(L, -1);
        lua_rawsetp(L, LUA_REGISTRYINDEX, key);
    }
    lua_insert(L, -2);        /* value, marks -> marks, value */
    lua_pushvalue(L, idx);
    lua_insert(L, -2);        /* marks, t, value */
    lua_rawset(L, -3);
    lua_pop(L, 1);
}

void lfields_mark_scenario(lua_State *L, int idx, const char *where)
{
    lua_pushstring(L, where);
    mark(L, &scenario_marks, idx);
}

void lfields_mark_controller(lua_State *L, int idx)
{
    lua_pushboolean(L, 1);
    mark(L, &controller_marks, idx);
}

const char *lfields_scenario_where(lua_State *L, int idx)
{
    if (!is_marked(L, &scenario_marks, idx)) return NULL;
    const char *where = lua_tostring(L, -1);
    lua_pop(L, 1);   /* the string stays alive in the marks table */
    return where;
}

int lfields_is_controller(lua_State *L, int idx)
{
    if (!is_marked(L, &controller_marks, idx)) return 0;
    int yes = lua_toboolean(L, -1);
    lua_pop(L, 1);
    return yes;
}

int lfields_ctrl_stem(const char *name, char *stem, size_t len)
{
    size_t n = strlen(name);
    if (n < 5 || strcmp(name + n - 4, ".lua") != 0) return -1;
    const char *base = strrchr(name, '/');
    base = base ? base + 1 : name;
    size_t sn = (size_t)(name + n - 4 - base);
    if (sn == 0 || sn >= len) return -1;
    memcpy(stem, base, sn);
    stem[sn] = 0;
    return 0;
}

/* A rule table (FIELD_ENUMS) given as a list of names, or as a list of
 * rows of names, becomes the space-separated text the core parses. */
static void join_names(lua_State *L, int v, const Field *f, const char *path, const char *where, char *buf,
                       size_t len)
{
    size_t used = 0;
    buf[0] = 0;
    for (lua_Integer i = 1; i <= (lua_Integer)lua_rawlen(L, v); i++) {
        int row = lua_rawgeti(L, v, i) == LUA_TTABLE;
        lua_Integer n = row ? (lua_Integer)lua_rawlen(L, -1) : 1;
        for (lua_Integer j = 1; j <= n; j++) {
            if (row) lua_rawgeti(L, -1, j);
            if (lua_type(L, -1) != LUA_TSTRING)
                lfields_field_error(L, where, path, "%s: expects %d names, got a %s at [%d]", path, f->n,
                                    luaL_typename(L, -1), (int)i);
            int w = snprintf(buf + used, len - used, "%s%s", used ? " " : "", lua_tostring(L, -1));
            if (w < 0 || (size_t)w >= len - used)
                lfields_field_error(L, where, path, "%s: too many names", path);
            used += (size_t)w;
            if (row) lua_pop(L, 1);
        }
        lua_pop(L, 1);
    }
}

void lfields_set(lua_State *L, const Field *f, void *base, int v, const char *prefix, const char *where)
{
    char err[MSG_LEN], kind[128], path[128];
    int rc;
    snprintf(path, sizeof path, "%s%s", prefix, f->name);
    switch (lua_type(L, v)) {
    case LUA_TNUMBER:
        rc = field_set_num(f, base, lua_tonumber(L, v), prefix, err, sizeof err);
        break;
    case LUA_TSTRING:
        rc = field_set_str(f, base, lua_tostring(L, v), prefix, err, sizeof err);
        break;
    case LUA_TBOOLEAN:
        if (f->kind != FIELD_BOOL) goto mismatch;
        rc = field_set_num(f, base, lua_toboolean(L, v), prefix, err, sizeof err);
        break;
    case LUA_TTABLE: {
        double vec[MAX_VEC];
        char names[NAMES_LEN];
        lua_Integer n = (lua_Integer)lua_rawlen(L, v);
        if (f->kind == FIELD_ENUMS) {
            join_names(L, lua_absindex(L, v), f, path, where, names, sizeof names);
            rc = field_set_str(f, base, names, prefix, err, sizeof err);
            break;
        }
        if (f->kind != FIELD_VEC) goto mismatch;
        if (n > MAX_VEC) n = MAX_VEC + 1;   /* field_set_vec then names the count */
        for (lua_Integer i = 1; i <= n && i <= MAX_VEC; i++) {
            if (lua_rawgeti(L, v, i) != LUA_TNUMBER)
                lfields_field_error(L, where, path, "%s: expects %s, got a %s at [%d]", path,
                                    field_kind_name(f, kind, sizeof kind), luaL_typename(L, -1), (int)i);
            vec[i - 1] = lua_tonumber(L, -1);
            lua_pop(L, 1);
        }
        rc = field_set_vec(f, base, vec, (int)n, prefix, err, sizeof err);
        break;
    }
    default:
        goto mismatch;
    }
    if (rc) lfields_field_error(L, where, path, "%s", err);
    return;
mismatch:
    lfields_field_error(L, where, path, "%s: expects %s, got %s", path,
                        field_kind_name(f, kind, sizeof kind), luaL_typename(L, v));
}

void lfields_fill(lua_State *L, int idx, const Field *fields, void *base, const char *prefix, const char *where,
                  const char *const *skip)
{
    idx = lua_absindex(L, idx);
    for (lua_pushnil(L); lua_next(L, idx); lua_pop(L, 1)) {
        if (lua_type(L, -2) != LUA_TSTRING)
            lfields_input_error(L, where, "%s: unexpected list entry (fields are name = value)",
                                *prefix ? prefix : "scenario");
        const char *key = lua_tostring(L, -2);
        int skipped = 0;
        for (int i = 0; skip && skip[i] && !skipped; i++) skipped = strcmp(skip[i], key) == 0;
        if (skipped) continue;
        char path[128];
        snprintf(path, sizeof path, "%s%s", prefix, key);
        linemap_at(L, idx, key, path);
        const Field *f = field_find(fields, key);
        if (!f) {
            FieldSuggest sg = { key, NULL, 0 };
            for (const Field *c = fields; c->name; c++) field_suggest(&sg, c->name);
            lfields_field_error(L, where, path, "unknown field %s%s%s%s%s", path, sg.best ? " (did you mean " : "",
                                sg.best ? prefix : "", sg.best ? sg.best : "", sg.best ? "?)" : "");
        }
        lfields_set(L, f, base, -1, prefix, where);
    }
}

/* The controllers list, and the stems of its .lua entries for the keys
 * that carry plugin parameters. */

void lfields_to_vehicle(lua_State *L, int idx, Params *p, const Field *meta, void *meta_base, const char *where)
{
    static const char *const not_params[] = { VEHICLE_SET_META, NULL };
    idx = lua_absindex(L, idx);
    lfields_fill(L, idx, params_fields, p, "vehicle.", where, not_params);
    if (lua_getfield(L, idx, VEHICLE_SET_META) != LUA_TNIL && meta) {
        linemap_at(L, idx, VEHICLE_SET_META, "vehicle." VEHICLE_SET_META);
        if (!lua_istable(L, -1))
            lfields_field_error(L, where, "vehicle." VEHICLE_SET_META, "vehicle.%s: expects a table of fields, got %s",
                                VEHICLE_SET_META, luaL_typename(L, -1));
        lfields_fill(L, -1, meta, meta_base, "vehicle." VEHICLE_SET_META ".", where, NULL);
    }
    lua_pop(L, 1);
}

void lfields_push(lua_State *L, const Field *fields, const void *base)
{
    lua_newtable(L);
    for (const Field *f = fields; f->name; f++) {
        const char *p = (const char *)base + f->offset;
        switch (f->kind) {
        case FIELD_NUM: lua_pushnumber(L, *(const double *)p); break;
        case FIELD_INT: lua_pushinteger(L, *(const int *)p); break;
        case FIELD_BOOL: lua_pushboolean(L, *(const int *)p); break;
        case FIELD_ENUM: lua_pushstring(L, f->choices[*(const int *)p]); break;
        case FIELD_STR: lua_pushstring(L, p); break;
        case FIELD_VEC:
            lua_createtable(L, f->n, 0);
            for (int i = 0; i < f->n; i++) {
                lua_pushnumber(L, ((const double *)p)[i]);
                lua_rawseti(L, -2, i + 1);
            }
            break;
        case FIELD_ENUMS:
            lua_createtable(L, f->n, 0);
            for (int i = 0; i < f->n; i++) {
                lua_pushstring(L, f->choices[((const signed char *)p)[i]]);
                lua_rawseti(L, -2, i + 1);
            }
            break;
        }
        lua_setfield(L, -2, f->name);
    }
}

const char *lfields_where(lua_State *L)
{
    sandbox_where(L);
    return lua_tostring(L, -1);
}

