/*
 * json.c -- see json.h.  Compact output, one document per call sequence.
 * Strings are checked as UTF-8 byte by byte while they are written, so a
 * string costs no copy and no allocation.
 */
#include "json.h"

#include <assert.h>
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
    assert(j->depth < JSON_MAX_DEPTH - 1);
    sep(j);
    fputc(c, j->f);
    j->depth++;
    j->count[j->depth] = 0;
    j->close[j->depth] = (char)close;
}

void json_object(Json *j) { open(j, '{', '}'); }
void json_array(Json *j) { open(j, '[', ']'); }

void json_end(Json *j)
{
    assert(j->depth > 0);
    fputc(j->close[j->depth], j->f);
    j->depth--;
}

/* Where a well-formed UTF-8 sequence starts at p (Unicode 15, table 3-7:
 * no overlong forms, no surrogates, nothing above U+10FFFF), its length;
 * otherwise minus the length of its longest well-formed prefix, at least 1.
 * Replacing each such prefix by one U+FFFD is the practice Unicode
 * recommends (section 3.9), so every decoder counts the same replacements.
 * A NUL ends any sequence, so p is never read past the string's end. */
static int utf8_seq(const unsigned char *p)
{
    unsigned char lo = 0x80, hi = 0xBF;     /* range of the second byte */
    int n;
    if (p[0] < 0x80) return 1;
    if (p[0] >= 0xC2 && p[0] <= 0xDF) n = 2;
    else if (p[0] >= 0xE0 && p[0] <= 0xEF) {
        n = 3;
        if (p[0] == 0xE0) lo = 0xA0;        /* overlong below U+0800 */
        if (p[0] == 0xED) hi = 0x9F;        /* surrogates U+D800..DFFF */
    } else if (p[0] >= 0xF0 && p[0] <= 0xF4) {
        n = 4;
        if (p[0] == 0xF0) lo = 0x90;        /* overlong below U+10000 */
        if (p[0] == 0xF4) hi = 0x8F;        /* above U+10FFFF */
    } else {
        return -1;      /* a continuation byte, an overlong lead C0/C1, F5..FF */
    }
    for (int i = 1; i < n; i++) {
        if (p[i] < lo || p[i] > hi) return -i;
        lo = 0x80;
        hi = 0xBF;
    }
    return n;
}

/* Writes s as a JSON string that is valid UTF-8 whatever s holds: quotes
 * and backslashes escaped, control characters (C0, DEL and the C1 range
 * U+0080..U+009F, which terminals obey too) as \u00XX, and every invalid
 * UTF-8 sequence as U+FFFD, the replacement character. */
static void put_string(FILE *f, const char *s)
{
    fputc('"', f);
    for (const unsigned char *p = (const unsigned char *)s; *p;) {
        int n = utf8_seq(p);
        if (n < 0) {
            fputs("\xEF\xBF\xBD", f);
            p += -n;
            continue;
        }
        /* the code point matters only below U+0100, where the escapes are */
        unsigned cp = n == 1 ? *p : n == 2 ? (unsigned)(p[0] & 0x1F) << 6 | (p[1] & 0x3F) : 0x100;
        switch (cp) {
        case '"': fputs("\\\"", f); break;
        case '\\': fputs("\\\\", f); break;
        case '\n': fputs("\\n", f); break;
        case '\r': fputs("\\r", f); break;
        case '\t': fputs("\\t", f); break;
        default:
            if (cp < 0x20 || (cp >= 0x7f && cp <= 0x9f)) fprintf(f, "\\u%04x", cp);
            else fwrite(p, 1, (size_t)n, f);
        }
        p += n;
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
