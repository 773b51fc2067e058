/*
 * merge.c -- see merge.h.  Reading keeps every variant's figures as the
 * lines give them; the statistics are computed per point when asked, so a
 * writer walks the points once and holds one point's figures at a time.
 */
#include "merge.h"

#include <gsl/gsl_cdf.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The t quantile of a two-sided 95 % interval. */
#define CONFIDENCE_TAIL 0.975
/* A message names at most this many variants, then says how many more. */
#define MAX_NAMED 8

/* "cablab merge: what" on stderr, over the progress line; returns -1. */
static int say(const Merge *m, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static int say(const Merge *m, const char *fmt, ...)
{
    va_list ap;
    if (m->progress) progress_clear(m->progress);
    va_start(ap, fmt);
    fputs("cablab merge: ", stderr);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
    return -1;
}

void merge_init(Merge *m, char **files, int nfiles)
{
    memset(m, 0, sizeof *m);
    m->files = files;
    m->nfiles = nfiles;
    sweep_init(&m->grid);
    for (const MetricsField *f = metrics_fields; f->key && m->nfig < MERGE_MAX_FIGURES; f++)
        if (f->reduction) m->fig[m->nfig++].f = f;
}

void merge_free(Merge *m)
{
    for (long v = 0; m->var && v < m->grid.size; v++) {
        for (int c = 0; c < m->var[v].nctrl; c++) free(m->var[v].ctrl[c]);
        free(m->var[v].val);
        free(m->var[v].red);
    }
    free(m->var);
    free(m->scenario);
    jv_free(&m->sets);
    sweep_free(&m->grid);
}

/* The grid of the first line: its axes become m->grid. */
static int take_grid(Merge *m, const Jv *g, const char *where)
{
    const Jv *axes = jv_get(g, "axes"), *sets = jv_get(g, "sets");
    const char *id = jv_str(g, "id"), *scn = jv_str(g, "scenario");
    char err[512];
    if (!id || !scn || !axes || axes->t != JV_ARR || !sets || sets->t != JV_ARR)
        return say(m, "%s: the grid lacks its id, scenario, sets or axes", where);
    for (int a = 0; a < axes->n; a++) {
        const Jv *vals = jv_get(&axes->items[a], "values");
        const char *key = jv_str(&axes->items[a], "key");
        int ok = key && vals && vals->t == JV_ARR;
        char **texts = ok ? calloc((size_t)vals->n + 1, sizeof *texts) : NULL;
        for (int i = 0; texts && i < vals->n; i++) ok &= (texts[i] = vals->items[i].str) != NULL;
        if (!texts || !ok) {
            free(texts);
            return say(m, "%s: axis %d of the grid is not a key and values", where, a + 1);
        }
        ok = sweep_add_values(&m->grid, key, texts, vals->n, err, sizeof err) == 0;
        free(texts);
        if (!ok) return say(m, "%s: %s", where, err);
    }
    snprintf(m->id, sizeof m->id, "%s", id);
    m->scenario = strdup(scn);
    m->sets = *sets;
    memset((Jv *)sets, 0, sizeof *sets);     /* moved into m */
    m->var = calloc((size_t)m->grid.size, sizeof *m->var);
    if (!m->var || !m->scenario) return say(m, "out of memory");
    return 0;
}

/* The figures of one line's results into its variant. */
static int take_results(Merge *m, MergeVariant *vr, const Jv *results)
{
    int n = results && results->t == JV_ARR ? results->n : 0;
    if (n > SIM_MAX_LANES) n = SIM_MAX_LANES;
    vr->val = calloc((size_t)(n * m->nfig) + 1, sizeof *vr->val);
    vr->red = calloc((size_t)(n * m->nfig) + 1, sizeof *vr->red);
    if (!vr->val || !vr->red) return -1;
    for (int c = 0; c < n; c++) {
        const Jv *r = &results->items[c], *red = jv_get(r, "reduction_pct");
        const char *name = jv_str(r, "controller");
        if (!(vr->ctrl[c] = strdup(name ? name : "?"))) return -1;
        vr->nctrl = c + 1;
        for (int f = 0; f < m->nfig; f++) {
            const MetricsField *mf = m->fig[f].f;
            vr->val[c * m->nfig + f] = jv_num(mf->group ? jv_get(r, mf->group) : r, mf->key);
            vr->red[c * m->nfig + f] = jv_num(red, mf->key);
        }
    }
    return 0;
}

int merge_line(Merge *m, int fi, int ln, const char *text)
{
    char where[1100];
    snprintf(where, sizeof where, "%s:%d", m->files[fi], ln);
    Jv doc;
    int rc = -1;
    if (jv_read(text, &doc) || doc.t != JV_OBJ) {
        say(m, "%s: not a JSON line of `cablab run --jsonl`", where);
        goto done;
    }
    const Jv *grid = jv_get(&doc, "grid"), *variant = jv_get(&doc, "variant");
    const char *id = jv_str(grid, "id");
    double index = jv_num(variant, "index");
    if (!id || !variant) {
        say(m, "%s: a line without its grid and variant (not from `run --jsonl`)", where);
        goto done;
    }
    if (!m->var) {
        if (take_grid(m, grid, where)) goto done;
        m->grid_file = fi, m->grid_line = ln;
    }
    if (strcmp(id, m->id)) {
        say(m, "%s is from another grid (id %s) than %s:%d (id %s): merge the files of one study", where, id,
            m->files[m->grid_file], m->grid_line, m->id);
        goto done;
    }
    if (!(index >= 0 && index < (double)m->grid.size && index == floor(index))) {
        say(m, "%s: variant index %g is not in the grid of %ld", where, index, m->grid.size);
        goto done;
    }
    MergeVariant *vr = &m->var[(long)index];
    if (vr->seen++) {
        vr->file2 = fi, vr->line2 = ln;
        rc = 0;     /* named with the others once all is read */
        goto done;
    }
    vr->file = fi, vr->line = ln;
    vr->status = (int)jv_num(&doc, "status");
    const Jv *run = jv_get(&doc, "run");
    vr->has_run = run != NULL;
    rc = take_results(m, vr, jv_get(run, "results"));
    if (rc) say(m, "out of memory");
done:
    jv_free(&doc);
    return rc;
}

/* What read_line found besides a line. */
enum { LINE_END = -1, LINE_LONG = -2, LINE_NUL = -3 };

/* The next line of f, without its line end, NUL-terminated in *buf (which
 * grows to at most MERGE_MAX_LINE + 1 bytes).  Returns its length, or
 * LINE_END at the end of the file (or a read error: ferror says), LINE_LONG
 * when it is longer than MERGE_MAX_LINE, LINE_NUL when it holds a NUL byte
 * (what a JSON line never does); the rest of such a line is not read. */
static long read_line(FILE *f, char **buf, size_t *cap)
{
    size_t n = 0;
    int c;
    while ((c = getc(f)) != EOF && c != '\n') {
        if (c == '\0') return LINE_NUL;
        if (n == MERGE_MAX_LINE) return LINE_LONG;
        if (n + 1 >= *cap) {
            size_t want = *cap ? 2 * *cap : 4096;
            if (want > MERGE_MAX_LINE + 1) want = MERGE_MAX_LINE + 1;
            char *p = realloc(*buf, want);
            if (!p) return LINE_LONG;
            *buf = p, *cap = want;
        }
        (*buf)[n++] = (char)c;
    }
    if (c == EOF && n == 0) return LINE_END;
    if (*cap == 0 && !(*buf = malloc(*cap = 1))) return LINE_LONG;
    (*buf)[n] = '\0';
    return (long)n;
}

int merge_read_file(Merge *m, int fi)
{
    const char *name = m->files[fi];
    FILE *f = strcmp(name, "-") ? fopen(name, "r") : stdin;
    if (!f) return say(m, "%s: cannot open", name);
    char *line = NULL;
    size_t cap = 0;
    long len;
    int rc = 0, ln = 0;
    while (!rc && (len = read_line(f, &line, &cap)) != LINE_END) {
        ln++;
        if (len == LINE_LONG)
            rc = say(m, "%s:%d: a line longer than %d MiB (or no memory for it): not a JSON line of "
                     "`cablab run --jsonl`", name, ln, MERGE_MAX_LINE >> 20);
        else if (len == LINE_NUL)
            rc = say(m, "%s:%d: a NUL byte: not a JSON line of `cablab run --jsonl`", name, ln);
        else if (line[strspn(line, " \t\r")])
            rc = merge_line(m, fi, ln, line);
        /* each line a variant: the grid's size is the total once one is read */
        if (m->progress && !rc) progress_update(m->progress, ++m->lines, m->var ? m->grid.size : 0, NULL);
    }
    if (!rc && ferror(f)) rc = say(m, "%s: read error", name);
    free(line);
    if (f != stdin) fclose(f);
    return rc;
}

long merge_name_variants(const Merge *m, int doubled)
{
    long count = 0;
    for (long v = 0; v < m->grid.size; v++)
        if (doubled ? m->var[v].seen > 1 : m->var[v].seen == 0) count++;
    if (!count) return 0;
    fprintf(stderr, "cablab merge: %ld of %ld variants %s:", count, m->grid.size,
            doubled ? "appear more than once" : "are missing");
    long shown = 0;
    for (long v = 0; v < m->grid.size && shown < MAX_NAMED; v++)
        if (doubled ? m->var[v].seen > 1 : m->var[v].seen == 0) {
            char name[NAME_MAX_LEN];
            sweep_name(&m->grid, v, 1, name, sizeof name);
            fprintf(stderr, "%s %s", shown++ ? ";" : "", name);
            const MergeVariant *vr = &m->var[v];
            if (doubled)
                fprintf(stderr, " (%s:%d and %s:%d%s)", m->files[vr->file], vr->line, m->files[vr->file2], vr->line2,
                        vr->seen > 2 ? ", and more" : "");
        }
    if (count > shown) fprintf(stderr, "; and %ld more", count - shown);
    fputc('\n', stderr);
    return count;
}

MergeStat merge_stat(const double *x, int n)
{
    MergeStat s = { NAN, NAN, 0 };
    double sum = 0, sq = 0;
    for (int i = 0; i < n; i++)
        if (isfinite(x[i])) sum += x[i], s.n++;
    if (!s.n) return s;
    s.mean = sum / s.n;
    for (int i = 0; i < n; i++)
        if (isfinite(x[i])) sq += (x[i] - s.mean) * (x[i] - s.mean);
    if (s.n > 1) s.ci = gsl_cdf_tdist_Pinv(CONFIDENCE_TAIL, s.n - 1) * sqrt(sq / (s.n - 1) / s.n);
    return s;
}

int merge_significant(MergeStat s)
{
    return isfinite(s.ci) && fabs(s.mean) > s.ci;
}

int merge_usable(const MergeVariant *vr)
{
    return vr->seen && vr->has_run && vr->status == 0;
}

/* The value of controller `name`'s figure f in variant vr (NAN if absent). */
static double value_of(const Merge *m, const MergeVariant *vr, const char *name, int f, int reduction)
{
    for (int c = 0; c < vr->nctrl; c++)
        if (strcmp(vr->ctrl[c], name) == 0) return (reduction ? vr->red : vr->val)[c * m->nfig + f];
    return NAN;
}

void merge_point_stats(const Merge *m, long p, MergePoint *ps)
{
    long seeds = m->grid.seed_axis < 0 ? 1 : m->grid.axes[m->grid.seed_axis].n;
    long *members = malloc((size_t)seeds * sizeof *members);
    double *x = malloc((size_t)seeds * sizeof *x), *y = malloc((size_t)seeds * sizeof *y);
    int n = 0;
    memset(ps, 0, sizeof *ps);
    ps->first = -1;
    ps->seeds = (int)seeds;
    for (long k = 0; members && k < seeds; k++) {
        long v = sweep_variant(&m->grid, p, k);
        if (merge_usable(&m->var[v])) members[n++] = v;
    }
    ps->used = n;
    if (!n || !x || !y) goto done;
    ps->first = members[0];
    const MergeVariant *v0 = &m->var[ps->first];
    ps->nctrl = v0->nctrl;
    for (int c = 0; c < ps->nctrl; c++) {
        ps->ctrl[c] = v0->ctrl[c];
        for (int f = 0; f < m->nfig; f++) {
            for (int k = 0; k < n; k++) x[k] = value_of(m, &m->var[members[k]], ps->ctrl[c], f, 0);
            ps->val[c][f] = merge_stat(x, n);
            for (int k = 0; k < n; k++) x[k] = value_of(m, &m->var[members[k]], ps->ctrl[c], f, 1);
            ps->red[c][f] = merge_stat(x, n);
        }
    }
    /* the pairs of controllers other than passive, which the reduction covers */
    for (int a = 0; a < ps->nctrl; a++)
        for (int b = a + 1; b < ps->nctrl; b++) {
            if (!strcmp(ps->ctrl[a], "passive") || !strcmp(ps->ctrl[b], "passive")) continue;
            int q = ps->npair++;
            ps->pa[q] = a, ps->pb[q] = b;
            for (int f = 0; f < m->nfig; f++) {
                for (int k = 0; k < n; k++) {
                    x[k] = value_of(m, &m->var[members[k]], ps->ctrl[a], f, 0);
                    y[k] = value_of(m, &m->var[members[k]], ps->ctrl[b], f, 0);
                    x[k] -= y[k];
                }
                ps->diff[q][f] = merge_stat(x, n);
            }
        }
done:
    free(members);
    free(x);
    free(y);
}

int merge_numeric_axis(const Merge *m, int *axis)
{
    *axis = -1;
    for (int a = 0; a < m->grid.naxes; a++)
        if (a != m->grid.seed_axis) {
            if (*axis >= 0) return 0;
            *axis = a;
        }
    if (*axis < 0) return 0;
    const SweepAxis *ax = &m->grid.axes[*axis];
    for (long i = 0; i < ax->n; i++) {
        char *end;
        double x = strtod(ax->values[i], &end);
        if (end == ax->values[i] || *end || !isfinite(x)) return 0;
    }
    return 1;
}

double merge_point_x(const Merge *m, int axis, long p)
{
    return strtod(m->grid.axes[axis].values[sweep_coord(&m->grid, sweep_variant(&m->grid, p, 0), axis)], NULL);
}

int merge_controllers(const Merge *m, const char **names)
{
    int n = 0;
    for (long v = 0; v < m->grid.size; v++)
        for (int c = 0; merge_usable(&m->var[v]) && c < m->var[v].nctrl; c++) {
            int k = 0;
            while (k < n && strcmp(names[k], m->var[v].ctrl[c])) k++;
            if (k == n && n < SIM_MAX_LANES) names[n++] = m->var[v].ctrl[c];
        }
    return n;
}
