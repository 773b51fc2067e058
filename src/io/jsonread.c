/*
 * jsonread.c -- see jsonread.h.  A recursive descent over the text: each
 * value owns what it allocated, and a value that failed half-way is still
 * counted in its parent, so one jv_free releases everything.
 */
#include "jsonread.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Nesting a cablab line needs is 6; beyond this a text is not ours, and
 * the recursion stays far from the stack's end. */
#define JV_MAX_DEPTH 32

void jv_free(Jv *v)
{
    for (int i = 0; i < v->n; i++) {
        jv_free(&v->items[i]);
        if (v->keys) free(v->keys[i]);
    }
    free(v->items);
    free(v->keys);
    free(v->str);
}

static const char *ws(const char *p)
{
    while (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n') p++;
    return p;
}

/* Appends code point c as UTF-8. */
static char *put_utf8(char *o, unsigned c)
{
    if (c < 0x80) *o++ = (char)c;
    else if (c < 0x800) *o++ = (char)(0xC0 | c >> 6), *o++ = (char)(0x80 | (c & 0x3F));
    else if (c < 0x10000)
        *o++ = (char)(0xE0 | c >> 12), *o++ = (char)(0x80 | (c >> 6 & 0x3F)), *o++ = (char)(0x80 | (c & 0x3F));
    else
        *o++ = (char)(0xF0 | c >> 18), *o++ = (char)(0x80 | (c >> 12 & 0x3F)),
        *o++ = (char)(0x80 | (c >> 6 & 0x3F)), *o++ = (char)(0x80 | (c & 0x3F));
    return o;
}

static int hex4(const char *p, unsigned *c)
{
    *c = 0;
    for (int i = 0; i < 4; i++) {
        int h = p[i] >= '0' && p[i] <= '9' ? p[i] - '0' : p[i] >= 'a' && p[i] <= 'f' ? p[i] - 'a' + 10
              : p[i] >= 'A' && p[i] <= 'F' ? p[i] - 'A' + 10 : -1;
        if (h < 0) return -1;
        *c = *c << 4 | (unsigned)h;
    }
    return 0;
}

/* A string at p (after its opening quote); NULL on bad input. The decoded
 * text is never longer than its escaped form. */
const char *jv_string(const char *p, char **out)
{
    const char *end = p;
    while (*end && *end != '"') end += *end == '\\' && end[1] ? 2 : 1;
    if (!*end || !(*out = malloc((size_t)(end - p) + 1))) return NULL;
    char *o = *out;
    while (p < end) {
        if (*p != '\\') {
            *o++ = *p++;
            continue;
        }
        unsigned c;
        switch (*++p) {
        case 'b': *o++ = '\b'; break;
        case 'f': *o++ = '\f'; break;
        case 'n': *o++ = '\n'; break;
        case 'r': *o++ = '\r'; break;
        case 't': *o++ = '\t'; break;
        case 'u':
            if (end - p < 5 || hex4(p + 1, &c)) goto bad;
            p += 4;
            if (c >= 0xD800 && c < 0xDC00 && end - p >= 7 && p[1] == '\\' && p[2] == 'u') {
                unsigned lo;
                if (hex4(p + 3, &lo) == 0 && lo >= 0xDC00 && lo < 0xE000)
                    c = 0x10000 + ((c - 0xD800) << 10) + (lo - 0xDC00), p += 6;
            }
            o = put_utf8(o, c);
            break;
        default: *o++ = *p;    /* \" \\ \/ */
        }
        p++;
    }
    *o = '\0';
    return end + 1;
bad:
    free(*out);
    *out = NULL;
    return NULL;
}

static const char *parse(const char *p, Jv *v, int depth)
{
    memset(v, 0, sizeof *v);
    p = ws(p);
    if (depth > JV_MAX_DEPTH) return NULL;
    if (*p == '"') {
        v->t = JV_STR;
        return jv_string(p + 1, &v->str);
    }
    if (*p == '{' || *p == '[') {
        int obj = *p == '{';
        v->t = obj ? JV_OBJ : JV_ARR;
        p = ws(p + 1);
        if (*p == (obj ? '}' : ']')) return p + 1;
        for (int cap = 0;;) {
            if (v->n == cap) {
                cap = cap ? 2 * cap : 8;
                Jv *it = realloc(v->items, (size_t)cap * sizeof *it);
                char **ks = obj ? realloc(v->keys, (size_t)cap * sizeof *ks) : NULL;
                if (it) v->items = it;
                if (ks) v->keys = ks;
                if (!it || (obj && !ks)) return NULL;
            }
            if (obj) {
                p = ws(p);
                if (*p != '"' || !(p = jv_string(p + 1, &v->keys[v->n]))) return NULL;
                p = ws(p);
                if (*p++ != ':') {
                    free(v->keys[v->n]);
                    return NULL;
                }
            }
            p = parse(p, &v->items[v->n], depth + 1);
            v->n++;         /* counted even when it failed, so jv_free frees it */
            if (!p) return NULL;
            p = ws(p);
            if (*p == ',') p++;
            else if (*p == (obj ? '}' : ']')) return p + 1;
            else return NULL;
        }
    }
    if (strncmp(p, "true", 4) == 0 || strncmp(p, "false", 5) == 0) {
        v->t = JV_BOOL;
        v->num = *p == 't';
        return p + (*p == 't' ? 4 : 5);
    }
    if (strncmp(p, "null", 4) == 0) {
        v->num = NAN;
        return p + 4;
    }
    char *end;
    v->t = JV_NUM;
    v->num = strtod(p, &end);
    return end == p ? NULL : end;
}

int jv_read(const char *text, Jv *v)
{
    const char *end = parse(text, v, 0);
    if (end && !*ws(end)) return 0;
    jv_free(v);
    memset(v, 0, sizeof *v);
    return -1;
}

const Jv *jv_get(const Jv *o, const char *key)
{
    for (int i = 0; o && o->t == JV_OBJ && i < o->n; i++)
        if (strcmp(o->keys[i], key) == 0) return &o->items[i];
    return NULL;
}

double jv_num(const Jv *o, const char *key)
{
    const Jv *v = jv_get(o, key);
    return v && (v->t == JV_NUM || v->t == JV_NULL) ? v->num : NAN;
}

const char *jv_str(const Jv *o, const char *key)
{
    const Jv *v = jv_get(o, key);
    return v && v->t == JV_STR ? v->str : NULL;
}
