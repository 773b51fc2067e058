/*
 * json.c -- see json.h.  Compact output, one document per call sequence.
 */
#include "json.h"

#include <math.h>

void json_init(Json *j, FILE *f)
{
    j->f = f;
    j->depth = 0;
    j->count[0] = 0;
    j->after_key = 0;
}

/* Writes the separator a new value needs at the current level. */
static void sep(Json *j)
{
    if (j->after_key) {
        j->after_key = 0;
        return;
    }
    if (j->count[j->depth]++) fputc(',', j->f);
}

static void open(Json *j, int c, int close)
{
    sep(j);
    fputc(c, j->f);
    if (j->depth < JSON_MAX_DEPTH - 1) {
        j->depth++;
        j->count[j->depth] = 0;
        j->close[j->depth] = (char)close;
    }
}

void json_object(Json *j) { open(j, '{', '}'); }
void json_array(Json *j) { open(j, '[', ']'); }

void json_end(Json *j)
{
    if (j->depth == 0) return;
    fputc(j->close[j->depth], j->f);
    j->depth--;
}

static void put_string(FILE *f, const char *s)
{
    fputc('"', f);
    for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
        switch (*p) {
        case '"': fputs("\\\"", f); break;
        case '\\': fputs("\\\\", f); break;
        case '\n': fputs("\\n", f); break;
        case '\r': fputs("\\r", f); break;
        case '\t': fputs("\\t", f); break;
        default:
            if (*p < 0x20 || *p == 0x7f) fprintf(f, "\\u%04x", *p);
            else fputc(*p, f);
        }
    }
    fputc('"', f);
}

void json_key(Json *j, const char *k)
{
    sep(j);
    put_string(j->f, k);
    fputc(':', j->f);
    j->after_key = 1;
}

void json_str(Json *j, const char *s)
{
    sep(j);
    put_string(j->f, s ? s : "");
}

void json_num(Json *j, double v)
{
    sep(j);
    if (isfinite(v)) fprintf(j->f, "%.10g", v);
    else fputs("null", j->f);
}

void json_int(Json *j, long v)
{
    sep(j);
    fprintf(j->f, "%ld", v);
}

void json_bool(Json *j, int v)
{
    sep(j);
    fputs(v ? "true" : "false", j->f);
}

void json_null(Json *j)
{
    sep(j);
    fputs("null", j->f);
}

void json_kstr(Json *j, const char *k, const char *s) { json_key(j, k); json_str(j, s); }
void json_knum(Json *j, const char *k, double v) { json_key(j, k); json_num(j, v); }
void json_kint(Json *j, const char *k, long v) { json_key(j, k); json_int(j, v); }
