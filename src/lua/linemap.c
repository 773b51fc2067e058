/*
 * linemap.c -- the line each field of a script's tables was written on
 * (linemap.h says how it is found and what it cannot know).
 *
 * The record is registry[map_key], a table with weak keys: for each table
 * a script built, the lines of its string keys, { speed = "x.lua:8: " };
 * registry[values_key] holds the values they had then, so that a key
 * written again (`r.speed = -1` in a helper) moves to its new line.
 * The few numbers the watcher keeps between events (how deep the loads
 * nest, the events left, the previous line of each function) live in one
 * userdata, made with the state, so starting a load allocates nothing.
 */
#include "linemap.h"

#include <stdio.h>
#include <string.h>

#include <lauxlib.h>

#include "sandbox_budget.h"

/* registry keys: the record, the watcher's state, the table being read */
static const char map_key = 0, values_key = 0, state_key = 0, at_key = 0;

/* Functions whose previous line is remembered at once: the chain of calls
 * that builds a scenario is short; an older slot is taken over. */
#define LINEMAP_FUNCS 32

typedef struct FnLine {
    const void *fn;
    int line;                /* of its previous event; 0 before its first */
} FnLine;

typedef struct LineState {
    int depth;               /* loads under way, nested */
    long events;             /* looked at in this load */
    int nfn, next;           /* slots used; the one to take over next */
    FnLine fn[LINEMAP_FUNCS];
    char path[128];          /* the dotted name of the field being read */
    char key[64];            /* and its key in the table at registry[at_key] */
} LineState;

static LineState *state_of(lua_State *L)
{
    lua_rawgetp(L, LUA_REGISTRYINDEX, &state_key);
    LineState *st = lua_touserdata(L, -1);
    lua_pop(L, 1);
    return st;
}

/* The record and the state, made once with the state (script_bind's
 * caller), under its protection: memory errors. */
void linemap_open(lua_State *L)
{
    LineState *st = lua_newuserdatauv(L, sizeof *st, 0);
    memset(st, 0, sizeof *st);
    lua_rawsetp(L, LUA_REGISTRYINDEX, &state_key);
    const void *keys[] = { &map_key, &values_key };
    for (int i = 0; i < 2; i++) {
        lua_newtable(L);
        lua_createtable(L, 0, 1);
        lua_pushliteral(L, "k");
        lua_setfield(L, -2, "__mode");
        lua_setmetatable(L, -2);
        lua_rawsetp(L, LUA_REGISTRYINDEX, keys[i]);
    }
}

static FnLine *fn_slot(LineState *st, const void *fn)
{
    for (int i = 0; i < st->nfn; i++)
        if (st->fn[i].fn == fn) return &st->fn[i];
    FnLine *f = st->nfn < LINEMAP_FUNCS ? &st->fn[st->nfn++] : &st->fn[st->next++ % LINEMAP_FUNCS];
    f->fn = fn;
    f->line = 0;
    return f;
}

/* Records, as written at the string at stack index w, each string key of
 * the table at t whose value is not the one recorded with it (a new key,
 * or one written again since); looks at no more than *budget keys.  The
 * lines map is at stack index map, the values map at map + 1. */
static void note_table(lua_State *L, int map, int t, int w, int *budget)
{
    int base = lua_gettop(L), stored = 1;
    lua_pushvalue(L, t);
    if (lua_rawget(L, map) == LUA_TTABLE) {
        lua_pushvalue(L, t);
        lua_rawget(L, map + 1);
    } else {
        lua_pop(L, 1);
        lua_newtable(L);                    /* both kept only once a key has a line */
        lua_newtable(L);
        stored = 0;
    }
    int lines = base + 1, values = base + 2;
    lua_pushnil(L);
    while (*budget > 0 && lua_next(L, t)) {     /* key, value */
        --*budget;
        if (lua_type(L, -2) != LUA_TSTRING) {
            lua_pop(L, 1);
            continue;
        }
        lua_pushvalue(L, -2);
        lua_rawget(L, values);
        int same = lua_rawequal(L, -1, -2);     /* the value is never nil, the old one is for a new key */
        lua_pop(L, 1);
        if (same) {
            lua_pop(L, 1);
            continue;
        }
        if (!stored) {
            for (int i = 0; i < 2; i++) {
                lua_pushvalue(L, t);
                lua_pushvalue(L, lines + i);
                lua_rawset(L, map + i);
            }
            stored = 1;
        }
        lua_pushvalue(L, -2);
        lua_pushvalue(L, w);
        lua_rawset(L, lines);
        lua_pushvalue(L, -2);
        lua_insert(L, -2);                      /* key, key, value */
        lua_rawset(L, values);                  /* key, for lua_next */
    }
    lua_settop(L, base);                        /* and the key lua_next left when the budget ran out */
}

/* The tables held by the registers and locals of the function at ar,
 * their new keys as written at from:line. */
static void scan(lua_State *L, lua_Debug *ar, const char *from, int line)
{
    int top = lua_gettop(L), budget = LINEMAP_MAX_KEYS;
    lua_rawgetp(L, LUA_REGISTRYINDEX, &map_key);
    int map = lua_gettop(L);
    lua_rawgetp(L, LUA_REGISTRYINDEX, &values_key);
    lua_pushfstring(L, "%s:%d: ", from, line);
    int w = lua_gettop(L);
    for (int n = 1; budget > 0 && lua_getlocal(L, ar, n); n++) {
        if (lua_type(L, -1) == LUA_TTABLE) note_table(L, map, lua_gettop(L), w, &budget);
        lua_settop(L, w);
    }
    lua_settop(L, top);
}

/* The sandbox's hook hands every call, line and return event here while
 * a load is under way. */
static void observe(lua_State *L, lua_Debug *ar)
{
    LineState *st = state_of(L);
    if (!st || st->depth == 0 || ++st->events > LINEMAP_MAX_EVENTS) {
        sandbox_watch(L, NULL);
        return;
    }
    /* a hook has LUA_MINSTACK slots; scan and note_table use about ten */
    if (!lua_checkstack(L, 16) || !lua_getinfo(L, "Slf", ar)) return;
    const void *fn = lua_topointer(L, -1);
    lua_pop(L, 1);
    if (*ar->what == 'C') return;
    FnLine *f = fn_slot(st, fn);
    if (ar->event == LUA_HOOKCALL || ar->event == LUA_HOOKTAILCALL) {
        f->line = 0;
        return;
    }
    if (f->line > 0) {
        scan(L, ar, ar->short_src, f->line);
    } else {
        /* what the function holds at its start, its caller wrote */
        lua_Debug caller;
        if (lua_getstack(L, 1, &caller) && lua_getinfo(L, "Sl", &caller) && caller.currentline > 0)
            scan(L, ar, caller.short_src, caller.currentline);
    }
    f->line = ar->event == LUA_HOOKRET ? 0 : ar->currentline;
}

void linemap_begin(lua_State *L)
{
    LineState *st = state_of(L);
    if (!st) return;                        /* the state is still being made */
    if (st->depth++ == 0) {
        st->events = 0;
        st->nfn = st->next = 0;
        sandbox_watch(L, observe);
    }
}

void linemap_end(lua_State *L)
{
    LineState *st = state_of(L);
    if (st && st->depth > 0 && --st->depth == 0) sandbox_watch(L, NULL);
}

void linemap_at(lua_State *L, int idx, const char *key, const char *path)
{
    LineState *st = state_of(L);
    if (!st) return;
    lua_pushvalue(L, idx);
    lua_rawsetp(L, LUA_REGISTRYINDEX, &at_key);
    snprintf(st->key, sizeof st->key, "%s", key);
    snprintf(st->path, sizeof st->path, "%s", path);
}

const char *linemap_where(lua_State *L, const char *path)
{
    LineState *st = state_of(L);
    if (!st || strcmp(st->path, path) != 0) return NULL;
    const char *where = NULL;
    lua_rawgetp(L, LUA_REGISTRYINDEX, &map_key);
    if (lua_rawgetp(L, LUA_REGISTRYINDEX, &at_key) == LUA_TTABLE && lua_rawget(L, -2) == LUA_TTABLE &&
        lua_getfield(L, -1, st->key) == LUA_TSTRING)
        where = lua_tostring(L, -1);        /* held by the record's entry */
    lua_pop(L, 3);
    return where;
}
