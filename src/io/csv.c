/*
 * csv.c -- see csv.h.
 *
 * One line at a time goes into a fixed buffer (so a line costs no
 * allocation and cannot grow without bound), is split in place into
 * fields, and only the two columns wanted are converted and appended to
 * arrays that grow by doubling up to CSV_MAX_ROWS.  Every failure is
 * written into the caller's err by fail() and leaves through the single
 * exit of csv_read, which frees what was allocated.
 */
#include "csv.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#define FIRST_CAPACITY 1024   /* rows: a few seconds of a typical record */
#define SHOWN_CHARS 40        /* of a bad value or a name quoted in a message */

typedef struct Reader {
    FILE *f;
    long line;                       /* number of the line in buf, 1-based */
    char buf[CSV_MAX_LINE + 1];
    size_t len;
    char *field[CSV_MAX_COLUMNS];    /* into buf, after split() */
    int nfield;
    char head[CSV_MAX_LINE + 1];     /* the header line, split */
    char *name[CSV_MAX_COLUMNS];     /* into head */
    int nname;
    char sep;                        /* ',' or, as European loggers write, ';' */
    char *err;
    size_t errlen;
} Reader;

/* Writes "LINE: message" into the reader's err; returns -1. */
static int fail(Reader *r, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static int fail(Reader *r, const char *fmt, ...)
{
    va_list ap;
    int used = snprintf(r->err, r->errlen, "%ld: ", r->line);
    va_start(ap, fmt);
    if (used >= 0 && (size_t)used < r->errlen) vsnprintf(r->err + used, r->errlen - (size_t)used, fmt, ap);
    va_end(ap);
    return -1;
}

/* A printable excerpt of s for a message: the message must stay one line
 * whatever bytes the file holds, so control bytes become '?'. */
static const char *shown(const char *s, char *buf, size_t len)
{
    size_t i = 0;
    for (; s[i] && i < SHOWN_CHARS && i + 1 < len; i++)
        buf[i] = (unsigned char)s[i] < 0x20 || s[i] == 0x7f ? '?' : s[i];
    buf[i] = 0;
    return buf;
}

/* Reads the next line into r->buf without its LF or CRLF.  Returns 1, 0 at
 * the end of the file, or -1 (message) for a line too long, a NUL byte or
 * a read error. */
static int read_line(Reader *r)
{
    int c = getc(r->f);
    if (c == EOF && !ferror(r->f)) return 0;
    r->line++;
    r->len = 0;
    for (; c != EOF && c != '\n'; c = getc(r->f)) {
        if (c == 0) return fail(r, "a NUL byte: this is not a text file");
        if (r->len == CSV_MAX_LINE) return fail(r, "line longer than %d bytes", CSV_MAX_LINE);
        r->buf[r->len++] = (char)c;
    }
    if (ferror(r->f)) return fail(r, "read error: %s", strerror(errno));
    if (r->len && r->buf[r->len - 1] == '\r') r->len--;
    r->buf[r->len] = 0;
    /* Spreadsheets start UTF-8 files with a byte order mark. */
    if (r->line == 1 && strncmp(r->buf, "\xEF\xBB\xBF", 3) == 0) {
        memmove(r->buf, r->buf + 3, r->len - 2);
        r->len -= 3;
    }
    return 1;
}

static int is_space(char c) { return c == ' ' || c == '\t'; }

static int is_blank(const char *s)
{
    while (is_space(*s)) s++;
    return *s == 0;
}

/* The separator, from the header line: ';' when it has one outside quotes
 * (files that write 9,81 for 9.81 separate fields by ';'), else ','. */
static char separator_of(const char *line)
{
    int quoted = 0;
    for (const char *p = line; *p; p++) {
        if (*p == '"') quoted = !quoted;
        else if (*p == ';' && !quoted) return ';';
    }
    return ',';
}

/* Splits r->buf in place into r->field[]: fields are separated by r->sep,
 * trimmed of spaces, and may be quoted ("a, b" and "say ""hi""").  The
 * write position never passes the read position, so unquoting in place
 * is safe.  Returns 0, or -1 (message) for too many columns or a bad
 * quote. */
static int split(Reader *r)
{
    char *p = r->buf, *w = r->buf;
    r->nfield = 0;
    for (;;) {
        if (r->nfield == CSV_MAX_COLUMNS) return fail(r, "more than %d columns", CSV_MAX_COLUMNS);
        int col = r->nfield + 1;
        r->field[r->nfield++] = w;
        while (is_space(*p)) p++;
        if (*p == '"') {
            for (p++;; p++) {
                if (!*p) return fail(r, "column %d: the quote is not closed (quoted line breaks are not supported)", col);
                if (*p == '"' && p[1] != '"') break;
                if (*p == '"') p++;
                *w++ = *p;
            }
            p++;
            while (is_space(*p)) p++;
            if (*p && *p != r->sep) return fail(r, "column %d: text after the closing quote", col);
        } else {
            char *end = w;
            for (; *p && *p != r->sep; p++) {
                *w++ = *p;
                if (!is_space(*p)) end = w;
            }
            w = end;
        }
        int more = *p == r->sep;
        *w++ = 0;
        if (!more) return 0;
        p++;
    }
}

/* A finite decimal number and nothing else: strtod alone would also take
 * "nan", "inf", hex floats and leading spaces.  In a ';'-separated file
 * a decimal comma is a decimal point. */
static int parse_number(const Reader *r, const char *s, double *v)
{
    char buf[64], *end;
    size_t n = strlen(s);
    if (!n || n >= sizeof buf || s[strspn(s, r->sep == ';' ? "0123456789+-.,eE" : "0123456789+-.eE")]) return -1;
    memcpy(buf, s, n + 1);
    char *comma = strchr(buf, ',');
    if (comma) {
        if (strchr(comma + 1, ',') || strchr(buf, '.')) return -1;    /* 1,000.5 or 1,2,3 */
        *comma = '.';
    }
    *v = strtod(buf, &end);
    return *end || !isfinite(*v) ? -1 : 0;
}

static int is_time_name(const char *s)
{
    return strcasecmp(s, "t") == 0 || strcasecmp(s, "time") == 0 || strcasecmp(s, "time_s") == 0;
}

/* Keeps the header now split in r and finds in it the time column and,
 * when asked by name, the data column.  *vcol stays -1 when the data column
 * is to be chosen from the first data row. */
static int read_header(Reader *r, const char *column, CsvSeries *out, int *tcol, int *vcol)
{
    char a[SHOWN_CHARS + 1];
    memcpy(r->head, r->buf, r->len + 1);
    r->nname = r->nfield;
    for (int i = 0; i < r->nfield; i++) r->name[i] = r->head + (r->field[i] - r->buf);
    *tcol = *vcol = -1;
    for (int i = 0; i < r->nfield; i++) {
        if (*tcol < 0 && is_time_name(r->field[i])) *tcol = i;
        if (column && strcmp(r->field[i], column) == 0) {
            if (*vcol >= 0) return fail(r, "column \"%s\" appears twice in the header", shown(column, a, sizeof a));
            *vcol = i;
        }
    }
    if (*tcol >= 0) snprintf(out->time, sizeof out->time, "%s", r->field[*tcol]);
    /* so that choose_column always has a column to choose */
    if (!column && r->nfield == 1 && *tcol == 0) return fail(r, "no data column besides the time column");
    if (!column || (*vcol >= 0 && *vcol != *tcol)) return 0;
    /* the time column against itself would "validate" any record */
    if (*vcol >= 0)
        fail(r, "column \"%s\" is the time column, not a measurement; columns are:", shown(column, a, sizeof a));
    else
        fail(r, "no column \"%s\"; columns are:", shown(column, a, sizeof a));
    for (int i = 0; i < r->nfield; i++) {
        size_t used = strlen(r->err);
        if (used + 1 < r->errlen)
            snprintf(r->err + used, r->errlen - used, "%s %s", i ? "," : "", shown(r->field[i], a, sizeof a));
    }
    return -1;
}

/* The default data column, from the first data row now split in r: the
 * first column other than the time column that holds a number, else the
 * first other column at all, whose bad value is then reported as such. */
static int choose_column(const Reader *r, int tcol)
{
    double v;
    int first = -1;
    for (int i = 0; i < r->nfield; i++) {
        if (i == tcol) continue;
        if (parse_number(r, r->field[i], &v) == 0) return i;
        if (first < 0) first = i;
    }
    return first;
}

/* Appends one data row of the split line in r. */
static int read_row(Reader *r, int tcol, int *vcol, CsvSeries *out, size_t *cap)
{
    char a[SHOWN_CHARS + 1];
    double t = 0, v;
    if (r->nfield != r->nname) return fail(r, "%d fields where the header has %d", r->nfield, r->nname);
    if (*vcol < 0) *vcol = choose_column(r, tcol);
    if (tcol >= 0 && parse_number(r, r->field[tcol], &t))
        return fail(r, "column %d: \"%s\" is not a number", tcol + 1, shown(r->field[tcol], a, sizeof a));
    if (parse_number(r, r->field[*vcol], &v))
        return fail(r, "column %d: \"%s\" is not a number", *vcol + 1, shown(r->field[*vcol], a, sizeof a));
    if (tcol >= 0 && out->n > 0 && !(t > out->t[out->n - 1]))
        return fail(r, "column %d: time %g does not come after %g", tcol + 1, t, out->t[out->n - 1]);
    if (out->n == CSV_MAX_ROWS) return fail(r, "more than %d data rows", CSV_MAX_ROWS);
    if (out->n == *cap) {
        size_t want = *cap ? *cap * 2 : FIRST_CAPACITY;
        if (want > CSV_MAX_ROWS) want = CSV_MAX_ROWS;
        double *nv = realloc(out->v, want * sizeof *nv);
        if (nv) out->v = nv;
        double *nt = nv && tcol >= 0 ? realloc(out->t, want * sizeof *nt) : NULL;
        if (nt) out->t = nt;
        if (!nv || (tcol >= 0 && !nt)) return fail(r, "out of memory");
        *cap = want;
    }
    if (tcol >= 0) out->t[out->n] = t;
    out->v[out->n++] = v;
    return 0;
}

/* A reader of f (two line buffers and their field pointers, some 12 KB:
 * on the heap rather than on a stack whose size the caller chose) at its
 * header line, split.  NULL when out of memory (err says so); *header is 0
 * when the file has none or it cannot be split (err says why). */
static Reader *reader_at_header(FILE *f, char *err, size_t errlen, int *header)
{
    Reader *r = calloc(1, sizeof *r);
    int got;
    *header = 0;
    if (!r) {
        snprintf(err, errlen, "0: out of memory");
        return NULL;
    }
    r->f = f, r->err = err, r->errlen = errlen;
    while ((got = read_line(r)) == 1 && is_blank(r->buf)) {}
    if (got == 0) {
        r->line += !r->line;
        fail(r, "the file is empty: expected a header row such as t,az");
    }
    if (got != 1) return r;
    r->sep = separator_of(r->buf);
    *header = split(r) == 0;
    return r;
}

int csv_read(FILE *f, const char *column, CsvSeries *out, char *err, size_t errlen)
{
    size_t cap = 0;
    int tcol = -1, vcol = -1, rc = -1, got, header;
    long blank = 0;   /* first blank line after the header, 0 if none */

    memset(out, 0, sizeof *out);
    Reader *r = reader_at_header(f, err, errlen, &header);
    if (!r) return -1;
    if (!header || read_header(r, column, out, &tcol, &vcol)) goto done;
    while ((got = read_line(r)) == 1) {
        if (is_blank(r->buf)) {
            if (!blank) blank = r->line;
            continue;
        }
        if (blank) {
            r->line = blank;
            fail(r, "a blank line between data rows");
            goto done;
        }
        if (split(r) || read_row(r, tcol, &vcol, out, &cap)) goto done;
    }
    if (got < 0) goto done;
    if (out->n == 0) {
        fail(r, "a header but no data rows");
        goto done;
    }
    snprintf(out->column, sizeof out->column, "%s", r->name[vcol]);
    rc = 0;
done:
    if (rc) csv_free(out);
    free(r);
    return rc;
}

void csv_free(CsvSeries *s)
{
    free(s->t);
    free(s->v);
    memset(s, 0, sizeof *s);
}

/* The characters that make a cell need quotes. */
#define CSV_SPECIAL ",\"\r\n"

/* s inside the quotes of a cell: a quote inside is doubled. */
void csv_table_free(CsvTable *t)
{
    free(t->name);
    free(t->unit);
    free(t->v);
    memset(t, 0, sizeof *t);
    t->tcol = -1;
}

/* One line of the table: the units row (only right under the header) or a
 * data row appended to out. */
static int table_row(Reader *r, CsvTable *out, size_t *cap, int first)
{
    char a[SHOWN_CHARS + 1];
    double v;
    if (r->nfield != out->ncol) return fail(r, "%d fields where the header has %d", r->nfield, out->ncol);
    if (first && out->tcol >= 0 && parse_number(r, r->field[out->tcol], &v)) {
        for (int i = 0; i < out->ncol; i++) snprintf(out->unit[i], CSV_MAX_NAME, "%s", r->field[i]);
        return 0;
    }
    if ((out->n + 1) * (size_t)out->ncol > CSV_MAX_CELLS) return fail(r, "more than %d values", CSV_MAX_CELLS);
    if (out->n == *cap) {
        size_t want = *cap ? *cap * 2 : FIRST_CAPACITY;
        double *nv = realloc(out->v, want * (size_t)out->ncol * sizeof *nv);
        if (!nv) return fail(r, "out of memory");
        out->v = nv;
        *cap = want;
    }
    double *row = out->v + out->n * (size_t)out->ncol;
    for (int i = 0; i < out->ncol; i++) {
        if (is_blank(r->field[i]) && i != out->tcol) row[i] = NAN;
        else if (parse_number(r, r->field[i], &row[i]))
            return fail(r, "column %d: \"%s\" is not a number", i + 1, shown(r->field[i], a, sizeof a));
    }
    if (out->tcol >= 0 && out->n > 0 && !(row[out->tcol] > row[out->tcol - (long)out->ncol]))
        return fail(r, "column %d: time %g does not come after %g", out->tcol + 1, row[out->tcol],
                    row[out->tcol - (long)out->ncol]);
    out->n++;
    return 0;
}

int csv_read_table(FILE *f, CsvTable *out, char *err, size_t errlen)
{
    size_t cap = 0;
    int rc = -1, got, header;
    memset(out, 0, sizeof *out);
    out->tcol = -1;
    Reader *r = reader_at_header(f, err, errlen, &header);
    if (!r) return -1;
    if (!header) goto done;
    out->ncol = r->nfield;
    out->name = calloc((size_t)out->ncol, sizeof *out->name);
    out->unit = calloc((size_t)out->ncol, sizeof *out->unit);
    if (!out->name || !out->unit) {
        fail(r, "out of memory");
        goto done;
    }
    for (int i = 0; i < out->ncol; i++) {
        snprintf(out->name[i], CSV_MAX_NAME, "%s", r->field[i]);
        if (out->tcol < 0 && is_time_name(r->field[i])) out->tcol = i;
    }
    for (int first = 1; (got = read_line(r)) == 1;)
        if (!is_blank(r->buf)) {
            if (split(r) || table_row(r, out, &cap, first)) goto done;
            first = 0;
        }
    if (got < 0) goto done;
    if (out->n == 0) {
        fail(r, "a header but no data rows");
        goto done;
    }
    rc = 0;
done:
    if (rc) csv_table_free(out);
    free(r);
    return rc;
}

static void put_quoted(FILE *f, const char *s)
{
    for (const char *p = s; *p; p++) {
        if (*p == '"') fputc('"', f);
        fputc(*p, f);
    }
}

void csv_put_name(FILE *f, const char *name, const char *suffix)
{
    if (!strpbrk(name, CSV_SPECIAL)) {
        fprintf(f, ",%s_%s", name, suffix);
        return;
    }
    fputs(",\"", f);
    put_quoted(f, name);
    fprintf(f, "_%s\"", suffix);
}

void csv_put_cell(FILE *f, const char *s)
{
    if (!strpbrk(s, CSV_SPECIAL)) {
        fputs(s, f);
        return;
    }
    fputc('"', f);
    put_quoted(f, s);
    fputc('"', f);
}
