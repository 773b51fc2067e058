/*
 * sandbox_match.c -- string.find, match, gmatch and gsub for the sandbox,
 * with a pattern matcher that charges every step to the budget.
 *
 * Lua patterns backtrack: string.find(("a"):rep(40), ("a*"):rep(30) .. "b")
 * takes longer than the universe is old, inside one call to the string
 * library, where the count hook never fires.  This matcher implements the
 * same language (Lua 5.4 manual, 6.4.1: classes, sets, the quantifiers
 * * + - ?, anchors, captures and position captures, %b, %f, back-references
 * %1-%9) by the same backtracking method, and takes one instruction of the
 * call's budget per step, so a pathological pattern ends with the budget
 * message.  Results and error messages are those of Lua's own library
 * (tests/test_hostile.c compares them on a table of patterns).  A plain
 * find (or a pattern without special characters) uses memmem, linear where
 * a naive search of a 4 MB needle in an 8 MB text is quadratic.
 */
#define _GNU_SOURCE   /* memmem */
#include "sandbox_match.h"

#include <ctype.h>
#include <string.h>

#include <lauxlib.h>

#include "sandbox_budget.h"

#define MATCH_CAP_UNFINISHED (-1)
#define MATCH_CAP_POSITION (-2)
#define MATCH_ESC '%'
#define MATCH_SPECIALS "^$*+?.([%-"
/* nesting of the matcher's recursion ("pattern too complex"), as Lua's */
#define MATCH_MAX_DEPTH 200
/* captures in one pattern ("too many captures"), as Lua's default */
#define MATCH_MAX_CAPTURES 32

typedef struct Match {
    const char *src, *src_end;   /* the subject */
    const char *p_end;           /* end of the pattern */
    lua_State *L;
    long steps;                  /* steps taken, charged when an attempt ends */
    int depth;                   /* recursion left */
    int level;                   /* captures open or closed */
    struct {
        const char *init;
        ptrdiff_t len;           /* or MATCH_CAP_UNFINISHED, MATCH_CAP_POSITION */
    } cap[MATCH_MAX_CAPTURES];
} Match;

static const char *match_here(Match *ms, const char *s, const char *p);

/* Every step of the matcher comes through here: the charge is settled
 * every 1024 steps and at the end of each attempt, so that the budget
 * itself is touched rarely. */
static void match_step(Match *ms)
{
    if (++ms->steps < 1024) return;
    sandbox_charge(ms->L, ms->steps, "a pattern match");
    ms->steps = 0;
}

static void match_settle(Match *ms)
{
    sandbox_charge(ms->L, ms->steps, "a pattern match");
    ms->steps = 0;
}

/* The end of the single-character class at p ("%a", "[...]", "x"). */
static const char *class_end(Match *ms, const char *p)
{
    if (*p == MATCH_ESC) {
        if (p + 1 >= ms->p_end) luaL_error(ms->L, "malformed pattern (ends with '%%')");
        return p + 2;
    }
    if (*p++ != '[') return p;
    if (*p == '^') p++;
    /* the first character of a set is never its end: "[]]" is a set of ']' */
    do {
        if (p >= ms->p_end) luaL_error(ms->L, "malformed pattern (missing ']')");
        if (*p++ == MATCH_ESC && p < ms->p_end) p++;
    } while (*p != ']');
    return p + 1;
}

/* c against a class letter (%a, %D, ...); any other letter is itself. */
static int class_has(int c, int cl)
{
    int yes;
    switch (tolower(cl)) {
    case 'a': yes = isalpha(c); break;
    case 'c': yes = iscntrl(c); break;
    case 'd': yes = isdigit(c); break;
    case 'g': yes = isgraph(c); break;
    case 'l': yes = islower(c); break;
    case 'p': yes = ispunct(c); break;
    case 's': yes = isspace(c); break;
    case 'u': yes = isupper(c); break;
    case 'w': yes = isalnum(c); break;
    case 'x': yes = isxdigit(c); break;
    case 'z': yes = c == 0; break;   /* deprecated in Lua, still there */
    default: return cl == c;
    }
    /* an upper-case class letter is the complement */
    return isupper(cl) ? !yes : yes != 0;
}

/* c against the set from p ('[') to end (its ']'). */
static int set_has(int c, const char *p, const char *end)
{
    int in = 1;
    if (p[1] == '^') {
        in = 0;
        p++;
    }
    while (++p < end) {
        if (*p == MATCH_ESC) {
            p++;
            if (class_has(c, (unsigned char)*p)) return in;
        } else if (p[1] == '-' && p + 2 < end) {
            if ((unsigned char)p[0] <= c && c <= (unsigned char)p[2]) return in;
            p += 2;
        } else if ((unsigned char)*p == c) {
            return in;
        }
    }
    return !in;
}

/* Does the character at s match the class from p to ep? */
static int single_match(const Match *ms, const char *s, const char *p, const char *ep)
{
    if (s >= ms->src_end) return 0;
    int c = (unsigned char)*s;
    switch (*p) {
    case '.': return 1;
    case MATCH_ESC: return class_has(c, (unsigned char)p[1]);
    case '[': return set_has(c, p, ep - 1);
    default: return (unsigned char)*p == c;
    }
}

/* %bxy at s: a balanced run from x to its matching y. */
static const char *match_balance(Match *ms, const char *s, const char *p)
{
    if (p >= ms->p_end - 1) luaL_error(ms->L, "malformed pattern (missing arguments to '%%b')");
    if (s >= ms->src_end || *s != p[0]) return NULL;
    int open = 1;
    while (++s < ms->src_end) {
        match_step(ms);
        if (*s == p[1]) {
            if (--open == 0) return s + 1;
        } else if (*s == p[0]) {
            open++;
        }
    }
    return NULL;
}

/* The class p..ep repeated as often as it matches, then backing off one
 * by one until the rest of the pattern matches ("*", "+"). */
static const char *match_greedy(Match *ms, const char *s, const char *p, const char *ep)
{
    ptrdiff_t n = 0;
    while (single_match(ms, s + n, p, ep)) {
        match_step(ms);
        n++;
    }
    for (; n >= 0; n--) {
        match_step(ms);
        const char *r = match_here(ms, s + n, ep + 1);
        if (r) return r;
    }
    return NULL;
}

/* The class repeated as rarely as the rest allows ("-"). */
static const char *match_lazy(Match *ms, const char *s, const char *p, const char *ep)
{
    for (;;) {
        match_step(ms);
        const char *r = match_here(ms, s, ep + 1);
        if (r) return r;
        if (!single_match(ms, s, p, ep)) return NULL;
        s++;
    }
}

static const char *open_capture(Match *ms, const char *s, const char *p, ptrdiff_t what)
{
    if (ms->level >= MATCH_MAX_CAPTURES) luaL_error(ms->L, "too many captures");
    ms->cap[ms->level].init = s;
    ms->cap[ms->level].len = what;
    ms->level++;
    const char *r = match_here(ms, s, p);
    if (!r) ms->level--;
    return r;
}

static const char *close_capture(Match *ms, const char *s, const char *p)
{
    int l = ms->level - 1;
    while (l >= 0 && ms->cap[l].len != MATCH_CAP_UNFINISHED) l--;
    if (l < 0) luaL_error(ms->L, "invalid pattern capture");
    ms->cap[l].len = s - ms->cap[l].init;
    const char *r = match_here(ms, s, p);
    if (!r) ms->cap[l].len = MATCH_CAP_UNFINISHED;
    return r;
}

/* The capture index of the digit c ('1'..'9') in a back-reference. */
static int capture_index(Match *ms, int c)
{
    int l = c - '1';
    if (l < 0 || l >= ms->level || ms->cap[l].len == MATCH_CAP_UNFINISHED)
        return luaL_error(ms->L, "invalid capture index %%%d", l + 1);
    return l;
}

/* %1..%9 at s: the same text as that capture (a position capture has no
 * text and never matches, as in Lua). */
static const char *match_backref(Match *ms, const char *s, int c)
{
    int l = capture_index(ms, c);
    ptrdiff_t len = ms->cap[l].len;
    if (len < 0 || ms->src_end - s < len || memcmp(ms->cap[l].init, s, (size_t)len) != 0) return NULL;
    return s + len;
}

/* Matches the pattern from p at s; returns the end of the match or NULL. */
static const char *match_here(Match *ms, const char *s, const char *p)
{
    if (ms->depth-- == 0) luaL_error(ms->L, "pattern too complex");
    while (s && p < ms->p_end) {
        match_step(ms);
        const char *ep;
        switch (*p) {
        case '(':
            s = p[1] == ')' ? open_capture(ms, s, p + 2, MATCH_CAP_POSITION)
                            : open_capture(ms, s, p + 1, MATCH_CAP_UNFINISHED);
            goto done;
        case ')':
            s = close_capture(ms, s, p + 1);
            goto done;
        case '$':
            if (p + 1 == ms->p_end) {
                s = s == ms->src_end ? s : NULL;
                goto done;
            }
            break;
        case MATCH_ESC:
            if (p[1] == 'b') {
                s = match_balance(ms, s, p + 2);
                p += 4;
                continue;
            }
            if (p[1] == 'f') {
                p += 2;
                if (*p != '[') luaL_error(ms->L, "missing '[' after '%%f' in pattern");
                ep = class_end(ms, p);
                int prev = s == ms->src ? 0 : (unsigned char)s[-1];
                int cur = s < ms->src_end ? (unsigned char)*s : 0;
                if (set_has(prev, p, ep - 1) || !set_has(cur, p, ep - 1)) s = NULL;
                p = ep;
                continue;
            }
            if (isdigit((unsigned char)p[1])) {
                s = match_backref(ms, s, (unsigned char)p[1]);
                p += 2;
                continue;
            }
            break;
        default:
            break;
        }
        /* a single-character class, perhaps with a quantifier */
        ep = class_end(ms, p);
        if (!single_match(ms, s, p, ep)) {
            if (*ep == '*' || *ep == '?' || *ep == '-') {
                p = ep + 1;   /* zero repetitions are fine */
                continue;
            }
            s = NULL;
            goto done;
        }
        switch (*ep) {
        case '?': {
            const char *r = match_here(ms, s + 1, ep + 1);
            if (r) {
                s = r;
                goto done;
            }
            p = ep + 1;
            continue;
        }
        case '+': s = match_greedy(ms, s + 1, p, ep); goto done;
        case '*': s = match_greedy(ms, s, p, ep); goto done;
        case '-': s = match_lazy(ms, s, p, ep); goto done;
        default:
            s++;
            p = ep;
            continue;
        }
    }
done:
    ms->depth++;
    return s;
}

/* One attempt to match p at s with fresh captures, charged. */
static const char *match_at(Match *ms, const char *s, const char *p)
{
    ms->level = 0;
    ms->depth = MATCH_MAX_DEPTH;
    const char *e = match_here(ms, s, p);
    match_settle(ms);
    return e;
}

static void match_init(Match *ms, lua_State *L, const char *s, size_t ls, const char *p, size_t lp)
{
    ms->L = L;
    ms->src = s;
    ms->src_end = s + ls;
    ms->p_end = p + lp;
    ms->steps = 0;
}

/* Pushes capture i (the whole match s..e when there are none). */
static void push_capture(Match *ms, int i, const char *s, const char *e)
{
    if (i >= ms->level) {
        if (i != 0) luaL_error(ms->L, "invalid capture index %%%d", i + 1);
        lua_pushlstring(ms->L, s, (size_t)(e - s));
        return;
    }
    ptrdiff_t len = ms->cap[i].len;
    if (len == MATCH_CAP_UNFINISHED) luaL_error(ms->L, "unfinished capture");
    if (len == MATCH_CAP_POSITION) lua_pushinteger(ms->L, ms->cap[i].init - ms->src + 1);
    else lua_pushlstring(ms->L, ms->cap[i].init, (size_t)len);
}

/* Pushes all captures (or the whole match when s is not NULL and there
 * are none); returns how many. */
static int push_captures(Match *ms, const char *s, const char *e)
{
    int n = ms->level == 0 && s ? 1 : ms->level;
    luaL_checkstack(ms->L, n, "too many captures");
    for (int i = 0; i < n; i++) push_capture(ms, i, s, e);
    return n;
}

/* A start position as Lua's string functions read one: negative counts
 * from the end, 0 is 1, before the start is 1.  Returns a 0-based offset,
 * possibly past the end. */
static size_t start_offset(lua_State *L, int arg, size_t len)
{
    lua_Integer pos = luaL_optinteger(L, arg, 1);
    if (pos > 0) return (size_t)pos - 1;
    if (pos == 0 || pos < -(lua_Integer)len) return 0;
    return len + (size_t)pos;
}

static int has_specials(const char *p, size_t lp)
{
    for (size_t i = 0; i < lp; i++)
        if (p[i] && strchr(MATCH_SPECIALS, p[i])) return 1;
    return 0;
}

static int find_or_match(lua_State *L, int find)
{
    size_t ls, lp;
    const char *s = luaL_checklstring(L, 1, &ls);
    const char *p = luaL_checklstring(L, 2, &lp);
    size_t init = start_offset(L, 3, ls);
    if (init > ls) {
        luaL_pushfail(L);
        return 1;
    }
    if (find && (lua_toboolean(L, 4) || !has_specials(p, lp))) {
        sandbox_charge(L, (lua_Integer)((ls - init + lp) / SANDBOX_BYTES_PER_INSTRUCTION), "string.find");
        const char *hit = lp == 0 ? s + init : memmem(s + init, ls - init, p, lp);
        if (!hit) {
            luaL_pushfail(L);
            return 1;
        }
        lua_pushinteger(L, hit - s + 1);
        lua_pushinteger(L, (lua_Integer)(hit - s + (ptrdiff_t)lp));
        return 2;
    }
    Match ms;
    int anchor = *p == '^';
    if (anchor) {
        p++;
        lp--;
    }
    match_init(&ms, L, s, ls, p, lp);
    const char *s1 = s + init;
    do {
        const char *e = match_at(&ms, s1, p);
        if (e) {
            if (!find) return push_captures(&ms, s1, e);
            lua_pushinteger(L, s1 - s + 1);
            lua_pushinteger(L, e - s);
            return push_captures(&ms, NULL, NULL) + 2;
        }
    } while (s1++ < ms.src_end && !anchor);
    luaL_pushfail(L);
    return 1;
}

static int sandbox_find(lua_State *L) { return find_or_match(L, 1); }
static int sandbox_match(lua_State *L) { return find_or_match(L, 0); }

/* The state of one gmatch iteration (upvalue 3; the subject and the
 * pattern are upvalues 1 and 2, which keep the pointers valid). */
typedef struct GMatch {
    const char *p;             /* the pattern */
    const char *next, *last;   /* where to try next; end of the last match */
    Match ms;
} GMatch;

static int gmatch_next(lua_State *L)
{
    GMatch *g = lua_touserdata(L, lua_upvalueindex(3));
    g->ms.L = L;   /* the iterator may be called from another coroutine */
    for (const char *s = g->next; s <= g->ms.src_end; s++) {
        const char *e = match_at(&g->ms, s, g->p);
        /* an empty match right where the last one ended is no new match */
        if (e && e != g->last) {
            g->next = g->last = e;
            return push_captures(&g->ms, s, e);
        }
    }
    return 0;
}

static int sandbox_gmatch(lua_State *L)
{
    size_t ls, lp;
    const char *s = luaL_checklstring(L, 1, &ls);
    const char *p = luaL_checklstring(L, 2, &lp);
    size_t init = start_offset(L, 3, ls);
    lua_settop(L, 2);
    GMatch *g = lua_newuserdatauv(L, sizeof *g, 0);
    if (init > ls) init = ls + 1;   /* no match at all */
    match_init(&g->ms, L, s, ls, p, lp);
    g->p = p;
    g->next = s + init;
    g->last = NULL;
    lua_pushcclosure(L, gmatch_next, 3);
    return 1;
}

/* Appends the replacement string (arg 3) for the match s..e: %0 the
 * match, %1-%9 captures, %% a percent sign. */
static void add_string(Match *ms, luaL_Buffer *b, const char *s, const char *e)
{
    lua_State *L = ms->L;
    size_t l;
    const char *r = lua_tolstring(L, 3, &l), *esc;
    while ((esc = memchr(r, MATCH_ESC, l)) != NULL) {
        luaL_addlstring(b, r, (size_t)(esc - r));
        esc++;   /* the character after '%': the string's NUL at the end */
        if (*esc == MATCH_ESC) {
            luaL_addchar(b, MATCH_ESC);
        } else if (*esc == '0') {
            luaL_addlstring(b, s, (size_t)(e - s));
        } else if (isdigit((unsigned char)*esc)) {
            push_capture(ms, *esc - '1', s, e);
            luaL_tolstring(L, -1, NULL);   /* a position capture is a number */
            lua_remove(L, -2);
            luaL_addvalue(b);
        } else {
            luaL_error(L, "invalid use of '%c' in replacement string", MATCH_ESC);
        }
        l -= (size_t)(esc + 1 - r);
        r = esc + 1;
    }
    luaL_addlstring(b, r, l);
}

/* Appends the replacement of the match s..e; 1 if it changed the text. */
static int add_value(Match *ms, luaL_Buffer *b, const char *s, const char *e, int type)
{
    lua_State *L = ms->L;
    if (type == LUA_TFUNCTION) {
        lua_pushvalue(L, 3);
        lua_call(L, push_captures(ms, s, e), 1);
    } else if (type == LUA_TTABLE) {
        push_capture(ms, 0, s, e);
        lua_gettable(L, 3);
    } else {
        add_string(ms, b, s, e);
        return 1;
    }
    if (!lua_toboolean(L, -1)) {   /* nil or false: keep the original */
        lua_pop(L, 1);
        luaL_addlstring(b, s, (size_t)(e - s));
        return 0;
    }
    if (!lua_isstring(L, -1)) return luaL_error(L, "invalid replacement value (a %s)", luaL_typename(L, -1));
    luaL_addvalue(b);
    return 1;
}

static int sandbox_gsub(lua_State *L)
{
    size_t ls, lp;
    const char *src = luaL_checklstring(L, 1, &ls);
    const char *p = luaL_checklstring(L, 2, &lp);
    const char *last = NULL;
    int type = lua_type(L, 3);
    lua_Integer max = luaL_optinteger(L, 4, (lua_Integer)ls + 1), n = 0;
    int anchor = *p == '^', changed = 0;
    luaL_argexpected(L, type == LUA_TNUMBER || type == LUA_TSTRING || type == LUA_TFUNCTION || type == LUA_TTABLE, 3,
                     "string/function/table");
    if (anchor) {
        p++;
        lp--;
    }
    Match ms;
    luaL_Buffer b;
    luaL_buffinit(L, &b);
    match_init(&ms, L, src, ls, p, lp);
    while (n < max) {
        const char *e = match_at(&ms, src, p);
        if (e && e != last) {
            n++;
            changed |= add_value(&ms, &b, src, e, type);
            src = last = e;
        } else if (src < ms.src_end) {
            luaL_addchar(&b, *src++);
        } else {
            break;
        }
        if (anchor) break;
    }
    if (!changed) {
        lua_pushvalue(L, 1);
    } else {
        luaL_addlstring(&b, src, (size_t)(ms.src_end - src));
        luaL_pushresult(&b);
    }
    lua_pushinteger(L, n);
    return 2;
}

void sandbox_open_match(lua_State *L, int string_idx)
{
    static const luaL_Reg funcs[] = {
        { "find", sandbox_find }, { "match", sandbox_match }, { "gmatch", sandbox_gmatch },
        { "gsub", sandbox_gsub }, { NULL, NULL },
    };
    lua_pushvalue(L, string_idx);
    luaL_setfuncs(L, funcs, 0);
    lua_pop(L, 1);
}
