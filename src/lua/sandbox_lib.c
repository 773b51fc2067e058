/*
 * sandbox_lib.c -- the string and table functions whose loops run in C,
 * out of the count hook's sight, charged to the budget before they work.
 *
 * string.rep("", math.maxinteger) or table.move({}, 1, math.maxinteger - 1,
 * 1) is one VM instruction that would never end.  Each replacement works
 * out what the call will do, charges it (one instruction per element
 * moved, or per SANDBOX_BYTES_PER_INSTRUCTION bytes built) and refuses
 * when that is more than the call has left.  A length that comes from a
 * __len metamethod is asked for once and used for both the charge and
 * the work: a __len that answers 1 and then math.maxinteger gains nothing.
 */
#include "sandbox_lib.h"

#include <math.h>
#include <string.h>

#include <lauxlib.h>

#include "sandbox_budget.h"

/* the number of elements from f to e, saturated */
static lua_Integer span(lua_Integer f, lua_Integer e)
{
    if (e < f) return 0;
    lua_Unsigned d = (lua_Unsigned)e - (lua_Unsigned)f;
    return d >= (lua_Unsigned)LUA_MAXINTEGER ? LUA_MAXINTEGER : (lua_Integer)d + 1;
}

/* string.rep(s, n [, sep]), built by doubling: its cost is the bytes it
 * makes, so ("").rep(math.maxinteger) is free and instant. */
static int sandbox_rep(lua_State *L)
{
    size_t l, lsep;
    const char *s = luaL_checklstring(L, 1, &l);
    lua_Integer n = luaL_checkinteger(L, 2);
    const char *sep = luaL_optlstring(L, 3, "", &lsep);
    if (n <= 0 || l + lsep == 0) {
        lua_pushliteral(L, "");
        return 1;
    }
    size_t unit = l + lsep;
    if (unit < l || unit > (size_t)LUA_MAXINTEGER / (lua_Unsigned)n)
        return luaL_error(L, "resulting string too large");
    size_t total = (size_t)n * unit - lsep;
    sandbox_charge(L, (lua_Integer)(total / SANDBOX_BYTES_PER_INSTRUCTION) + 1, "string.rep");
    luaL_Buffer b;
    char *p = luaL_buffinitsize(L, &b, total);
    size_t done = l < total ? l : total;
    memcpy(p, s, done);
    if (done < total) {
        memcpy(p + done, sep, lsep < total - done ? lsep : total - done);
        done += lsep < total - done ? lsep : total - done;
    }
    while (done < total) {   /* the text is periodic: its prefix is its continuation */
        size_t k = done < total - done ? done : total - done;
        memcpy(p + done, p, k);
        done += k;
    }
    luaL_pushresultsize(&b, total);
    return 1;
}

/* table.move(a1, f, e, t [, a2]) */
static int sandbox_move(lua_State *L)
{
    sandbox_charge(L, span(luaL_checkinteger(L, 2), luaL_checkinteger(L, 3)), "table.move");
    return sandbox_call_real(L);
}

/* table.insert(t, [pos,] v) */
static int sandbox_insert(lua_State *L)
{
    luaL_checktype(L, 1, LUA_TTABLE);
    lua_Integer e = luaL_len(L, 1) + 1, pos = e;   /* first empty slot */
    switch (lua_gettop(L)) {
    case 2:
        break;
    case 3:
        pos = luaL_checkinteger(L, 2);
        /* 1 <= pos <= e, as unsigned so that a negative pos fails too */
        luaL_argcheck(L, (lua_Unsigned)pos - 1u < (lua_Unsigned)e, 2, "position out of bounds");
        sandbox_charge(L, e - pos, "table.insert");
        for (lua_Integer i = e; i > pos; i--) {
            lua_geti(L, 1, i - 1);
            lua_seti(L, 1, i);
        }
        break;
    default:
        return luaL_error(L, "wrong number of arguments to 'insert'");
    }
    lua_seti(L, 1, pos);
    return 0;
}

/* table.remove(t [, pos]) */
static int sandbox_remove(lua_State *L)
{
    luaL_checktype(L, 1, LUA_TTABLE);
    lua_Integer size = luaL_len(L, 1), pos = luaL_optinteger(L, 2, size);
    if (pos != size)   /* pos may be size + 1 too */
        luaL_argcheck(L, (lua_Unsigned)pos - 1u <= (lua_Unsigned)size, 2, "position out of bounds");
    lua_geti(L, 1, pos);
    sandbox_charge(L, size - pos, "table.remove");
    for (; pos < size; pos++) {
        lua_geti(L, 1, pos + 1);
        lua_seti(L, 1, pos);
    }
    lua_pushnil(L);
    lua_seti(L, 1, pos);
    return 1;
}

/* table.concat(t [, sep [, i [, j]]]) and table.unpack(t [, i [, j]]):
 * the real ones, given explicit bounds so that they do not ask __len
 * again. */
static int bounded_call(lua_State *L, int first, const char *what)
{
    lua_Integer i = luaL_optinteger(L, first, 1);
    lua_Integer j = lua_isnoneornil(L, first + 1) ? luaL_len(L, 1) : luaL_checkinteger(L, first + 1);
    sandbox_charge(L, span(i, j), what);
    lua_settop(L, first + 1);
    lua_pushinteger(L, i);
    lua_replace(L, first);
    lua_pushinteger(L, j);
    lua_replace(L, first + 1);
    return sandbox_call_real(L);
}

static int sandbox_concat(lua_State *L)
{
    luaL_checktype(L, 1, LUA_TTABLE);
    return bounded_call(L, 3, "table.concat");
}

static int sandbox_unpack(lua_State *L) { return bounded_call(L, 2, "table.unpack"); }

/* table.sort(t [, comp]): n log n comparisons, which may be C functions
 * (tonumber) that never return to the VM, and which compare strings in C
 * (strcoll, one call per NUL-separated piece): so each comparison is
 * charged one instruction per byte of the longest string in the table, on
 * top of a scan of the table charged first.  The real sort asks for the
 * length itself, so a __len would be asked twice: refused. */
static int sandbox_sort(lua_State *L)
{
    luaL_checktype(L, 1, LUA_TTABLE);
    if (luaL_getmetafield(L, 1, "__len") != LUA_TNIL)
        return luaL_error(L, "table.sort: a table with a __len metamethod is not sorted in the sandbox");
    lua_Integer n = (lua_Integer)lua_rawlen(L, 1);
    sandbox_charge(L, n, "table.sort");
    size_t longest = 0;
    for (lua_Integer i = 1; i <= n; i++) {
        if (lua_rawgeti(L, 1, i) == LUA_TSTRING && lua_rawlen(L, -1) > longest) longest = lua_rawlen(L, -1);
        lua_pop(L, 1);
    }
    double cost = (double)n * ceil(log2((double)n + 2)) * (1 + (double)longest);
    sandbox_charge(L, cost < (double)LUA_MAXINTEGER ? (lua_Integer)cost : LUA_MAXINTEGER, "table.sort");
    return sandbox_call_real(L);
}

void sandbox_open_strlib(lua_State *L, int string_idx)
{
    string_idx = lua_absindex(L, string_idx);
    lua_pushcfunction(L, sandbox_rep);
    lua_setfield(L, string_idx, "rep");
}

void sandbox_open_tablib(lua_State *L, int table_idx)
{
    static const luaL_Reg own[] = { { "insert", sandbox_insert }, { "remove", sandbox_remove }, { NULL, NULL } };
    static const luaL_Reg wrapped[] = {
        { "move", sandbox_move }, { "concat", sandbox_concat }, { "unpack", sandbox_unpack },
        { "sort", sandbox_sort }, { NULL, NULL },
    };
    table_idx = lua_absindex(L, table_idx);
    lua_pushvalue(L, table_idx);
    luaL_setfuncs(L, own, 0);
    lua_pop(L, 1);
    for (int i = 0; wrapped[i].name; i++) sandbox_wrap_field(L, table_idx, wrapped[i].name, wrapped[i].func);
}
