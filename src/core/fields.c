/*
 * fields.c -- setting configuration fields by name, with range checks.
 *
 * Kept free of any scripting dependency so that the same validation serves
 * Lua tables, `--set` text and the fuzz targets.
 */
#include "fields.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

const Field *field_find(const Field *table, const char *name)
{
    for (const Field *f = table; f->name; f++)
        if (strcmp(f->name, name) == 0) return f;
    return NULL;
}

static int fail(char *err, size_t len, const char *prefix, const Field *f,
                const char *what)
{
    if (err && len) snprintf(err, len, "%s%s: %s", prefix ? prefix : "", f->name, what);
    return -1;
}

static int check_range(const Field *f, double v, const char *prefix,
                       char *err, size_t len)
{
    char msg[160];
    if (!isfinite(v)) return fail(err, len, prefix, f, "must be a finite number");
    if (v < f->lo || v > f->hi) {
        snprintf(msg, sizeof msg, "%g is out of range [%g, %g]%s%s", v, f->lo, f->hi,
                 f->unit && *f->unit ? " " : "", f->unit ? f->unit : "");
        return fail(err, len, prefix, f, msg);
    }
    return 0;
}

int field_set_num(const Field *f, void *base, double v, const char *prefix,
                  char *err, size_t len)
{
    char *p = (char *)base + f->offset;
    switch (f->kind) {
    case FIELD_NUM:
        if (check_range(f, v, prefix, err, len)) return -1;
        *(double *)p = v;
        return 0;
    case FIELD_INT:
        if (check_range(f, v, prefix, err, len)) return -1;
        if (v != floor(v)) return fail(err, len, prefix, f, "must be a whole number");
        *(int *)p = (int)v;
        return 0;
    case FIELD_BOOL:
        if (v != 0 && v != 1) return fail(err, len, prefix, f, "must be true or false");
        *(int *)p = (int)v;
        return 0;
    default: {
        char kind[128], msg[160];
        snprintf(msg, sizeof msg, "expects %s, got a number", field_kind_name(f, kind, sizeof kind));
        return fail(err, len, prefix, f, msg);
    }
    }
}

int field_set_vec(const Field *f, void *base, const double *v, int n,
                  const char *prefix, char *err, size_t len)
{
    char msg[96];
    if (f->kind != FIELD_VEC) return fail(err, len, prefix, f, "is not a list of numbers");
    if (n != f->n) {
        snprintf(msg, sizeof msg, "expects %d numbers, got %d", f->n, n);
        return fail(err, len, prefix, f, msg);
    }
    for (int i = 0; i < n; i++)
        if (check_range(f, v[i], prefix, err, len)) return -1;
    memcpy((char *)base + f->offset, v, sizeof(double) * (size_t)n);
    return 0;
}

static int choice_index(const Field *f, const char *name)
{
    for (int i = 0; f->choices[i]; i++)
        if (strcasecmp(f->choices[i], name) == 0) return i;
    return -1;
}

/* All n names must parse before anything is stored. */
static int set_enums(const Field *f, char *p, const char *s, const char *prefix,
                     char *err, size_t len)
{
    signed char vals[256];
    char buf[2048], msg[160];
    int n = 0;
    if (strlen(s) >= sizeof buf || f->n > (int)sizeof vals) return fail(err, len, prefix, f, "value is too long");
    strcpy(buf, s);
    for (char *save = NULL, *tok = strtok_r(buf, " ,;\t\n", &save); tok;
         tok = strtok_r(NULL, " ,;\t\n", &save), n++) {
        int k = choice_index(f, tok);
        if (k < 0) {
            snprintf(msg, sizeof msg, "\"%.20s\" (entry %d) is not one of the terms", tok, n + 1);
            return fail(err, len, prefix, f, msg);
        }
        if (n < f->n) vals[n] = (signed char)k;
    }
    if (n != f->n) {
        snprintf(msg, sizeof msg, "expects %d terms, got %d", f->n, n);
        return fail(err, len, prefix, f, msg);
    }
    memcpy(p, vals, (size_t)n);
    return 0;
}

int field_set_str(const Field *f, void *base, const char *s, const char *prefix,
                  char *err, size_t len)
{
    char *p = (char *)base + f->offset;
    if (f->kind == FIELD_ENUM) {
        int k = choice_index(f, s);
        if (k >= 0) { *(int *)p = k; return 0; }
        char kind[128], msg[200];
        snprintf(msg, sizeof msg, "\"%.40s\" is not %s", s, field_kind_name(f, kind, sizeof kind));
        return fail(err, len, prefix, f, msg);
    }
    if (f->kind == FIELD_ENUMS) return set_enums(f, p, s, prefix, err, len);
    if (f->kind == FIELD_STR) {
        if (strlen(s) >= (size_t)f->n) return fail(err, len, prefix, f, "is too long");
        memcpy(p, s, strlen(s) + 1);
        return 0;
    }
    char kind[128], msg[160];
    snprintf(msg, sizeof msg, "expects %s, got a string", field_kind_name(f, kind, sizeof kind));
    return fail(err, len, prefix, f, msg);
}

/* strtod that insists on consuming the whole (trimmed) token.  An overflow
 * (1e999) is kept as the infinity strtod gives, so that the range check
 * refuses it as not finite rather than as not a number; an underflow
 * (1e-999) is the nearest double, as Lua reads it. */
static int parse_double(const char *s, double *out)
{
    char *end;
    while (*s == ' ') s++;
    if (!*s) return -1;
    *out = strtod(s, &end);
    while (*end == ' ') end++;
    return *end ? -1 : 0;
}

int field_set_text(const Field *f, void *base, const char *text, const char *prefix,
                   char *err, size_t len)
{
    double v;
    switch (f->kind) {
    case FIELD_NUM:
    case FIELD_INT:
        if (parse_double(text, &v)) return fail(err, len, prefix, f, "expects a number");
        return field_set_num(f, base, v, prefix, err, len);
    case FIELD_BOOL:
        if (strcasecmp(text, "true") == 0 || strcmp(text, "1") == 0) v = 1;
        else if (strcasecmp(text, "false") == 0 || strcmp(text, "0") == 0) v = 0;
        else return fail(err, len, prefix, f, "expects true or false");
        return field_set_num(f, base, v, prefix, err, len);
    case FIELD_VEC: {
        double vals[16];
        int n = 0;
        char buf[512];
        if (strlen(text) >= sizeof buf) return fail(err, len, prefix, f, "value is too long");
        strcpy(buf, text);
        for (char *save = NULL, *tok = strtok_r(buf, ",", &save); tok;
             tok = strtok_r(NULL, ",", &save)) {
            if (n == 16 || parse_double(tok, &vals[n]))
                return fail(err, len, prefix, f, "expects comma-separated numbers");
            n++;
        }
        return field_set_vec(f, base, vals, n, prefix, err, len);
    }
    case FIELD_ENUM:
    case FIELD_STR:
    case FIELD_ENUMS:
        return field_set_str(f, base, text, prefix, err, len);
    }
    return fail(err, len, prefix, f, "has an unknown kind");
}

double field_get_num(const Field *f, const void *base)
{
    const char *p = (const char *)base + f->offset;
    switch (f->kind) {
    case FIELD_NUM: return *(const double *)p;
    case FIELD_INT:
    case FIELD_BOOL:
    case FIELD_ENUM: return *(const int *)p;
    default: return NAN;
    }
}

const char *field_kind_name(const Field *f, char *buf, size_t len)
{
    switch (f->kind) {
    case FIELD_NUM: snprintf(buf, len, "a number"); break;
    case FIELD_INT: snprintf(buf, len, "a whole number"); break;
    case FIELD_BOOL: snprintf(buf, len, "true or false"); break;
    case FIELD_VEC: snprintf(buf, len, "a list of %d numbers", f->n); break;
    case FIELD_STR: snprintf(buf, len, "a string"); break;
    case FIELD_ENUMS: snprintf(buf, len, "%d terms", f->n); break;
    case FIELD_ENUM: {
        size_t used = (size_t)snprintf(buf, len, "one of ");
        for (int i = 0; f->choices[i] && used < len; i++)
            used += (size_t)snprintf(buf + used, len - used, "%s%s", i ? "|" : "", f->choices[i]);
        break;
    }
    }
    return buf;
}

/* The bytes a field's value takes in its struct. */
static size_t field_size(const Field *f)
{
    switch (f->kind) {
    case FIELD_NUM: return sizeof(double);
    case FIELD_VEC: return (size_t)f->n * sizeof(double);
    case FIELD_STR: return (size_t)f->n;
    case FIELD_ENUMS: return (size_t)f->n;
    default: return sizeof(int);
    }
}

unsigned long long field_hash_bytes(unsigned long long h, const void *p, size_t n)
{
    const unsigned char *b = p;
    for (size_t i = 0; i < n; i++) h = (h ^ b[i]) * 1099511628211ull;
    return h;
}

/* A string field counts up to its terminator: bytes after it are not the value. */
static size_t value_size(const Field *f, const void *base)
{
    return f->kind == FIELD_STR ? strnlen((const char *)base + f->offset, (size_t)f->n) : field_size(f);
}

unsigned long long field_hash(const Field *table, const void *base, unsigned long long h)
{
    for (const Field *f = table; f->name; f++)
        h = field_hash_bytes(h, (const char *)base + f->offset, value_size(f, base));
    return h;
}

static int skipped(const char *name, const char *const *skip)
{
    for (; skip && *skip; skip++)
        if (strcmp(*skip, name) == 0) return 1;
    return 0;
}

int field_equal(const Field *table, const void *a, const void *b, const char *const *skip)
{
    for (const Field *f = table; f->name; f++) {
        size_t n = value_size(f, a);
        if (skipped(f->name, skip)) continue;
        if (n != value_size(f, b) || memcmp((const char *)a + f->offset, (const char *)b + f->offset, n)) return 0;
    }
    return 1;
}

void field_emit(Emit *e, const Field *table, const void *base)
{
    for (const Field *f = table; f->name; f++) {
        const char *p = (const char *)base + f->offset;
        switch (f->kind) {
        case FIELD_NUM: e->num(e, f->name, *(const double *)p); break;
        case FIELD_INT: e->num(e, f->name, *(const int *)p); break;
        case FIELD_BOOL: e->boolean(e, f->name, *(const int *)p); break;
        case FIELD_ENUM: e->str(e, f->name, f->choices[*(const int *)p]); break;
        case FIELD_STR: e->str(e, f->name, p); break;
        case FIELD_VEC:
            e->open(e, f->name, 1);
            for (int i = 0; i < f->n; i++) e->num(e, NULL, ((const double *)p)[i]);
            e->close(e);
            break;
        case FIELD_ENUMS:
            e->open(e, f->name, 1);
            for (int i = 0; i < f->n; i++) e->str(e, NULL, f->choices[((const signed char *)p)[i]]);
            e->close(e);
            break;
        }
    }
}

static int edit_distance(const char *a, const char *b)
{
    enum { MAXN = 48 };
    size_t n = strlen(a), m = strlen(b);
    int row[MAXN + 1];
    if (n > MAXN || m > MAXN) return MAXN;
    for (size_t j = 0; j <= m; j++) row[j] = (int)j;
    for (size_t i = 1; i <= n; i++) {
        int diag = row[0];
        row[0] = (int)i;
        for (size_t j = 1; j <= m; j++) {
            int up = row[j], best = diag + (a[i - 1] != b[j - 1]);
            if (up + 1 < best) best = up + 1;
            if (row[j - 1] + 1 < best) best = row[j - 1] + 1;
            diag = up;
            row[j] = best;
        }
    }
    return row[m];
}

void field_suggest(FieldSuggest *sg, const char *candidate)
{
    int d = edit_distance(sg->name, candidate);
    /* a typo is a slip of a few letters, not a different word */
    int limit = strlen(sg->name) < 5 ? 1 : 2;
    if (d <= limit && (!sg->best || d < sg->dist)) {
        sg->best = candidate;
        sg->dist = d;
    }
}
