/*
 * output.c -- the rows of cablab.output into the --out file.
 *
 * A CSV's header is the keys of the first row (sorted, as the cells come),
 * so every later row must have the same keys: a column that appears or
 * goes missing halfway would shift every cell after it.  JSON lines name
 * their keys on each line, and may differ.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "csv.h"
#include "json.h"
#include "output.h"

static int ends_with(const char *s, const char *tail)
{
    size_t n = strlen(s), k = strlen(tail);
    return n > k && strcmp(s + n - k, tail) == 0;
}

int output_check_name(const char *name, char *err, size_t errlen)
{
    if (strcmp(name, "-") == 0 || ends_with(name, ".csv") || ends_with(name, ".jsonl")) return 0;
    snprintf(err, errlen, "--out %s: the name says the format: FILE.csv, FILE.jsonl, or - for CSV on stdout", name);
    return -1;
}

int output_open(Output *o, const char *name, char *err, size_t errlen)
{
    memset(o, 0, sizeof *o);
    o->jsonl = ends_with(name, ".jsonl");
    return (o->f = afile_open(&o->af, name, err, errlen)) ? 0 : -1;
}

/* The first difference of the row's sorted keys from the header's. */
static int same_keys(const Output *o, const ScriptCell *c, int n, char *err, size_t errlen)
{
    int i = 0, k = 0;
    while (i < n || k < o->ncols) {
        int d = i == n ? 1 : k == o->ncols ? -1 : strcmp(c[i].key, o->cols[k]);
        if (d < 0) snprintf(err, errlen, "row %ld has \"%s\", which the first row (the CSV header) has not",
                            o->rows + 1, c[i].key);
        else if (d > 0) snprintf(err, errlen, "row %ld lacks \"%s\", which the first row (the CSV header) has",
                                 o->rows + 1, o->cols[k]);
        if (d) return -1;
        i++, k++;
    }
    return 0;
}

static void csv_cell(FILE *f, const ScriptCell *c)
{
    /* a spreadsheet reads an empty cell as missing, "nan" as text */
    if (c->type == 'n' && isfinite(c->num)) fprintf(f, "%.10g", c->num);
    else if (c->type == 'b') fputs(c->num ? "true" : "false", f);
    else if (c->type == 's') csv_put_cell(f, c->str);
}

static void json_line(FILE *f, const ScriptCell *c, int n)
{
    Json j;
    json_init(&j, f);
    json_object(&j);
    for (int i = 0; i < n; i++) {
        json_key(&j, c[i].key);
        if (c[i].type == 'n') json_num(&j, c[i].num);
        else if (c[i].type == 'b') json_bool(&j, (int)c[i].num);
        else json_str(&j, c[i].str);
    }
    json_end(&j);
    fputc('\n', f);
}

/* The first row's keys become the columns and the header row. */
static int csv_header(Output *o, const ScriptCell *c, int n, char *err, size_t errlen)
{
    if (n > OUTPUT_MAX_COLS) return snprintf(err, errlen, "more than %d columns", OUTPUT_MAX_COLS), -1;
    for (int i = 0; i < n; i++) {
        if (!(o->cols[i] = strdup(c[i].key))) return snprintf(err, errlen, "out of memory"), -1;
        o->ncols = i + 1;
        if (i) fputc(',', o->f);
        csv_put_cell(o->f, c[i].key);
    }
    fputc('\n', o->f);
    return 0;
}

int output_row(void *ud, const ScriptCell *c, int n, char *err, size_t errlen)
{
    Output *o = ud;
    if (o->jsonl) {
        json_line(o->f, c, n);
    } else {
        if (o->rows == 0 ? csv_header(o, c, n, err, errlen) : same_keys(o, c, n, err, errlen)) return -1;
        for (int i = 0; i < n; i++) {
            if (i) fputc(',', o->f);
            csv_cell(o->f, &c[i]);
        }
        fputc('\n', o->f);
    }
    o->rows++;
    if (ferror(o->f)) return snprintf(err, errlen, "%s: write error", o->af.name), -1;
    return 0;
}

int output_close(Output *o, int ok, char *err, size_t errlen)
{
    int rc = 0;
    if (ok) rc = afile_commit(&o->af, err, errlen);
    else afile_abort(&o->af);
    for (int i = 0; i < o->ncols; i++) free(o->cols[i]);
    o->ncols = 0;
    return rc;
}
