/*
 * fuzz_csv.c -- libFuzzer target: csv_read on arbitrary bytes through
 * fmemopen, as `cablab validate --measured` reads a file, or csv_read_table,
 * as `cablab plot` does.
 *
 * The first byte picks the reader and the column: its bit 1 asks for the
 * table, else its low bit asks for "az" by name, otherwise the reader
 * chooses.  Beyond "no crash, no leak", the target checks what csv.h
 * promises: on success at least one row, finite values (the table's may be
 * NaN, a missing value, but never in its time column) and strictly
 * increasing times; on failure an empty result and a one-line message that
 * starts with a line number and a colon.
 */
#include <ctype.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "csv.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void check_ok(const CsvSeries *s)
{
    if (s->n == 0 || !s->v || !memchr(s->column, 0, sizeof s->column)) abort();
    for (size_t i = 0; i < s->n; i++) {
        if (!isfinite(s->v[i])) abort();
        if (s->t && (!isfinite(s->t[i]) || (i > 0 && !(s->t[i] > s->t[i - 1])))) abort();
    }
}

static void check_message(const char *err)
{
    const char *p = err;
    while (isdigit((unsigned char)*p)) p++;
    if (p == err || *p != ':' || strpbrk(err, "\r\n")) abort();
}

static void check_refused(const CsvSeries *s, const char *err)
{
    if (s->n || s->v || s->t) abort();
    check_message(err);
}

static void check_table(const CsvTable *t)
{
    if (t->n == 0 || t->ncol < 1 || !t->v || t->tcol >= t->ncol) abort();
    for (size_t r = 0; r < t->n; r++)
        for (int c = 0; c < t->ncol; c++) {
            double v = t->v[r * t->ncol + c];
            if (isinf(v) || (c == t->tcol && (isnan(v) || (r > 0 && !(v > t->v[(r - 1) * t->ncol + c]))))) abort();
        }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    CsvSeries s;
    char err[256] = "";
    /* glibc's fmemopen refuses a zero-length buffer (test_csv reads an
     * empty file) */
    if (size < 2) return 0;
    const char *column = data[0] & 1 ? "az" : NULL;
    FILE *f = fmemopen((void *)(data + 1), size - 1, "r");
    if (!f) return 0;
    if (data[0] & 2) {
        CsvTable t;
        if (csv_read_table(f, &t, err, sizeof err) == 0) check_table(&t);
        else if (t.n || t.v || t.name) abort();
        else check_message(err);
        csv_table_free(&t);
    } else {
        if (csv_read(f, column, &s, err, sizeof err) == 0) check_ok(&s);
        else check_refused(&s, err);
        csv_free(&s);
    }
    fclose(f);
    return 0;
}
