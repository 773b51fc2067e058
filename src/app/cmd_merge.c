/*
 * cmd_merge.c -- `cablab merge`: the JSON lines of a sweep, from one file or
 * from its shards, back into the grid's table.
 *
 * Every line carries its grid (sweep_json), so merge needs no other input:
 * it checks that all lines come from one grid and that each variant is
 * there exactly once, naming those missing or doubled, and only then
 * computes.  The figures are the metrics with a reduction against passive
 * (metrics_fields); over the seeds of a point each is a mean with a 95 %
 * Student-t interval, and each pair of controllers is compared on the same
 * seeds (the interval of the paired differences), which removes the road's
 * variance that both share.  Points are written in grid order whatever the
 * order of the files and lines, so a sharded study merges to the same
 * bytes as the whole one.
 */
#include <gsl/gsl_cdf.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "json.h"
#include "metrics.h"
#include "plot.h"
#include "sim.h"
#include "sweep.h"

static const char usage[] =
    "usage: cablab merge FILE... [--json | --csv] [--plot FILE]\n"
    "\n"
    "Merges the JSON lines of `cablab run SCENARIO --sweep ... --jsonl` (one file, or\n"
    "the files of its shards in any order; - is stdin) into the grid's table: each\n"
    "point, each controller's RMS per axis and weighted figures with the change\n"
    "against passive.  Over seeds: the mean and its 95 % interval, and every pair\n"
    "of controllers compared on the same seeds (A - B: the mean difference and its\n"
    "interval, * where the interval excludes 0).\n"
    "\n"
    "  --json      one JSON document instead (docs/cli.md)\n"
    "  --csv       CSV instead: a row per point and controller, and per pair\n"
    "  --plot FILE also the figure (.png, .svg, .pdf): each controller's reduction of\n"
    "              cab heave, pitch and roll RMS against passive [%] at each point\n"
    "              (along the axis for a one-axis sweep), bars the 95 % interval\n"
    "  -h, --help  this text\n"
    "\n"
    "Every variant of the grid must be there exactly once, from one grid: else\n"
    "exit status 2 naming the variants missing or doubled.  Runs that failed are\n"
    "left out of the figures and named on stderr; the status is then 1.\n";

/* The t quantile of a two-sided 95 % interval. */
#define CONFIDENCE_TAIL 0.975
/* A message names at most this many variants, then says how many more. */
#define MAX_NAMED 8
/* Nesting a cablab line needs is 6; beyond this a line is not ours. */
#define JV_MAX_DEPTH 32
#define NAME_MAX_LEN 16384

/* ---- a JSON reader, just enough for the lines cablab writes ------------- */

typedef enum { JV_NULL, JV_BOOL, JV_NUM, JV_STR, JV_ARR, JV_OBJ } JvType;

typedef struct Jv {
    JvType t;
    double num;
    char *str;
    int n;
    char **keys;            /* JV_OBJ: n keys */
    struct Jv *items;       /* JV_ARR, JV_OBJ: n values */
} Jv;

static void jv_free(Jv *v)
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
static const char *jv_string(const char *p, char **out)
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

static const char *jv_parse(const char *p, Jv *v, int depth)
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
            p = jv_parse(p, &v->items[v->n], depth + 1);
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

/* Member key of object o, or NULL. */
static const Jv *jv_get(const Jv *o, const char *key)
{
    for (int i = 0; o && o->t == JV_OBJ && i < o->n; i++)
        if (strcmp(o->keys[i], key) == 0) return &o->items[i];
    return NULL;
}

/* A number member (null: NAN), or NAN when there is none. */
static double jv_num(const Jv *o, const char *key)
{
    const Jv *v = jv_get(o, key);
    return v && (v->t == JV_NUM || v->t == JV_NULL) ? v->num : NAN;
}

static const char *jv_str(const Jv *o, const char *key)
{
    const Jv *v = jv_get(o, key);
    return v && v->t == JV_STR ? v->str : NULL;
}

/* ---- the grid and its variants ------------------------------------------ */

typedef struct Figure {
    const MetricsField *f;
    char head[16];          /* a short column name: "heave rms", "roll We" */
} Figure;

typedef struct Variant {
    int seen;
    int file, line;         /* where it was first read */
    int file2, line2;       /* and where again, if it was */
    int status;
    int has_run;
    int nctrl;
    char *ctrl[SIM_MAX_LANES];
    double *val, *red;      /* [ctrl * nfig + fig] */
} Variant;

typedef struct Merge {
    Figure fig[32];
    int nfig;
    Sweep grid;
    char id[17], *scenario;
    int grid_file, grid_line;   /* the line the grid was taken from */
    Jv sets;                /* the grid's fixed --sets, kept for the output */
    Variant *var;
    /* the command line: the files at the front of argv, in their order */
    char **files;
    int nfiles, json, csv;
    const char *plot;
} Merge;

static void merge_free(Merge *m)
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
        return fprintf(stderr, "cablab merge: %s: the grid lacks its id, scenario, sets or axes\n", where), -1;
    for (int a = 0; a < axes->n; a++) {
        const Jv *vals = jv_get(&axes->items[a], "values");
        const char *key = jv_str(&axes->items[a], "key");
        int ok = key && vals && vals->t == JV_ARR;
        char **texts = ok ? calloc((size_t)vals->n + 1, sizeof *texts) : NULL;
        for (int i = 0; texts && i < vals->n; i++) ok &= (texts[i] = vals->items[i].str) != NULL;
        if (!texts || !ok) {
            free(texts);
            return fprintf(stderr, "cablab merge: %s: axis %d of the grid is not a key and values\n", where, a + 1), -1;
        }
        ok = sweep_add_values(&m->grid, key, texts, vals->n, err, sizeof err) == 0;
        free(texts);
        if (!ok) return fprintf(stderr, "cablab merge: %s: %s\n", where, err), -1;
    }
    snprintf(m->id, sizeof m->id, "%s", id);
    m->scenario = strdup(scn);
    m->sets = *sets;
    memset((Jv *)sets, 0, sizeof *sets);     /* moved into m */
    m->var = calloc((size_t)m->grid.size, sizeof *m->var);
    if (!m->var || !m->scenario) return fprintf(stderr, "cablab merge: out of memory\n"), -1;
    return 0;
}

/* The figures of one line's results into its variant. */
static int take_results(Merge *m, Variant *vr, const Jv *results)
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

/* One line of file fi.  -1 (a message given) ends the merge. */
static int take_line(Merge *m, int fi, int ln, const char *text)
{
    char where[1100];
    snprintf(where, sizeof where, "%s:%d", m->files[fi], ln);
    Jv doc;
    const char *end = jv_parse(text, &doc, 0);
    int rc = -1;
    if (!end || *ws(end) || doc.t != JV_OBJ) {
        fprintf(stderr, "cablab merge: %s: not a JSON line of `cablab run --jsonl`\n", where);
        goto done;
    }
    const Jv *grid = jv_get(&doc, "grid"), *variant = jv_get(&doc, "variant");
    const char *id = jv_str(grid, "id");
    double index = jv_num(variant, "index");
    if (!id || !variant) {
        fprintf(stderr, "cablab merge: %s: a line without its grid and variant (not from `run --jsonl`)\n", where);
        goto done;
    }
    if (!m->var) {
        if (take_grid(m, grid, where)) goto done;
        m->grid_file = fi, m->grid_line = ln;
    }
    if (strcmp(id, m->id)) {
        fprintf(stderr, "cablab merge: %s is from another grid (id %s) than %s:%d (id %s): merge the files of "
                        "one study\n", where, id, m->files[m->grid_file], m->grid_line, m->id);
        goto done;
    }
    if (!(index >= 0 && index < (double)m->grid.size && index == floor(index))) {
        fprintf(stderr, "cablab merge: %s: variant index %g is not in the grid of %ld\n", where, index, m->grid.size);
        goto done;
    }
    Variant *vr = &m->var[(long)index];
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
    if (rc) fprintf(stderr, "cablab merge: out of memory\n");
done:
    jv_free(&doc);
    return rc;
}

static int read_file(Merge *m, int fi)
{
    const char *name = m->files[fi];
    FILE *f = strcmp(name, "-") ? fopen(name, "r") : stdin;
    if (!f) return fprintf(stderr, "cablab merge: %s: cannot open\n", name), -1;
    char *line = NULL;
    size_t cap = 0;
    int rc = 0, ln = 0;
    while (!rc && getline(&line, &cap, f) >= 0)
        if (++ln, *ws(line)) rc = take_line(m, fi, ln, line);
    if (!rc && ferror(f)) rc = -1, fprintf(stderr, "cablab merge: %s: read error\n", name);
    free(line);
    if (f != stdin) fclose(f);
    return rc;
}

/* Names the variants with seen == want (0 missing, 2 or more doubled) in
 * one line.  Returns how many there were. */
static long name_variants(const Merge *m, int doubled)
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
            const Variant *vr = &m->var[v];
            if (doubled)
                fprintf(stderr, " (%s:%d and %s:%d%s)", m->files[vr->file], vr->line, m->files[vr->file2], vr->line2,
                        vr->seen > 2 ? ", and more" : "");
        }
    if (count > shown) fprintf(stderr, "; and %ld more", count - shown);
    fputc('\n', stderr);
    return count;
}

/* ---- statistics over the seeds of a point -------------------------------- */

typedef struct Stat {
    double mean, ci;        /* ci: half-width of the 95 % interval, NAN below 2 samples */
    int n;
} Stat;

static Stat stat_of(const double *x, int n)
{
    Stat s = { NAN, NAN, 0 };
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

static int significant(Stat s) { return isfinite(s.ci) && fabs(s.mean) > s.ci; }

/* The figures of one point: per controller (value, reduction), per pair. */
typedef struct PointStats {
    long first;                     /* its first usable variant, -1: none */
    int seeds, used;                /* variants of the point, those counted */
    int nctrl;
    const char *ctrl[SIM_MAX_LANES];
    Stat val[SIM_MAX_LANES][32], red[SIM_MAX_LANES][32];
    int npair, pa[SIM_MAX_LANES * SIM_MAX_LANES], pb[SIM_MAX_LANES * SIM_MAX_LANES];
    Stat diff[SIM_MAX_LANES * SIM_MAX_LANES][32];
} PointStats;

static int usable(const Variant *vr) { return vr->seen && vr->has_run && vr->status == 0; }

/* The value of controller `name`'s figure f in variant vr (NAN if absent). */
static double value_of(const Merge *m, const Variant *vr, const char *name, int f, int reduction)
{
    for (int c = 0; c < vr->nctrl; c++)
        if (strcmp(vr->ctrl[c], name) == 0) return (reduction ? vr->red : vr->val)[c * m->nfig + f];
    return NAN;
}

static void point_stats(const Merge *m, long p, PointStats *ps)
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
        if (usable(&m->var[v])) members[n++] = v;
    }
    ps->used = n;
    if (!n || !x || !y) goto done;
    ps->first = members[0];
    const Variant *v0 = &m->var[ps->first];
    ps->nctrl = v0->nctrl;
    for (int c = 0; c < ps->nctrl; c++) {
        ps->ctrl[c] = v0->ctrl[c];
        for (int f = 0; f < m->nfig; f++) {
            for (int k = 0; k < n; k++) x[k] = value_of(m, &m->var[members[k]], ps->ctrl[c], f, 0);
            ps->val[c][f] = stat_of(x, n);
            for (int k = 0; k < n; k++) x[k] = value_of(m, &m->var[members[k]], ps->ctrl[c], f, 1);
            ps->red[c][f] = stat_of(x, n);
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
                ps->diff[q][f] = stat_of(x, n);
            }
        }
done:
    free(members);
    free(x);
    free(y);
}

/* ---- the three outputs --------------------------------------------------- */

static void settings_of(const Merge *m, long v, Json *j)
{
    json_object(j);
    for (int a = 0; a < m->grid.naxes; a++)
        if (a != m->grid.seed_axis)
            json_kstr(j, m->grid.axes[a].key, m->grid.axes[a].values[sweep_coord(&m->grid, v, a)]);
    json_end(j);
}

static void json_stat(Json *j, const char *key, Stat s, int with_significance)
{
    json_key(j, key);
    json_object(j);
    json_knum(j, "mean", s.mean);
    json_knum(j, "ci95", s.ci);
    json_kint(j, "n", s.n);
    if (with_significance) {
        json_key(j, "significant");
        json_bool(j, significant(s));
    }
    json_end(j);
}

/* The figures grouped as in run --json: {"rms": {"heave": STAT, ...}, ...}. */
static void json_figures(const Merge *m, Json *j, const Stat *st, int with_significance)
{
    const char *open = NULL;
    for (int f = 0; f < m->nfig; f++) {
        const char *g = m->fig[f].f->group;
        if (open && (!g || strcmp(g, open))) json_end(j), open = NULL;
        if (g && !open) json_key(j, g), json_object(j), open = g;
        json_stat(j, m->fig[f].f->key, st[f], with_significance);
    }
    if (open) json_end(j);
}

static void write_json(const Merge *m, FILE *out)
{
    Json j;
    PointStats *ps = malloc(sizeof *ps);
    if (!ps) return;
    json_init(&j, out);
    json_object(&j);
    json_key(&j, "grid");
    json_object(&j);
    json_kstr(&j, "id", m->id);
    json_kstr(&j, "scenario", m->scenario);
    json_kint(&j, "variants", m->grid.size);
    json_kint(&j, "points", sweep_npoints(&m->grid));
    json_end(&j);
    json_key(&j, "points");
    json_array(&j);
    for (long p = 0; p < sweep_npoints(&m->grid); p++) {
        point_stats(m, p, ps);
        json_object(&j);
        json_kint(&j, "point", p);
        json_key(&j, "settings");
        settings_of(m, sweep_variant(&m->grid, p, 0), &j);
        json_kint(&j, "seeds", ps->seeds);
        json_kint(&j, "used", ps->used);
        json_key(&j, "controllers");
        json_array(&j);
        for (int c = 0; c < ps->nctrl; c++) {
            json_object(&j);
            json_kstr(&j, "controller", ps->ctrl[c]);
            json_figures(m, &j, ps->val[c], 0);
            json_key(&j, "reduction_pct");
            json_object(&j);
            for (int f = 0; f < m->nfig; f++) json_stat(&j, m->fig[f].f->key, ps->red[c][f], 0);
            json_end(&j);
            json_end(&j);
        }
        json_end(&j);
        json_key(&j, "paired");
        json_array(&j);
        for (int q = 0; q < ps->npair; q++) {
            json_object(&j);
            json_kstr(&j, "a", ps->ctrl[ps->pa[q]]);
            json_kstr(&j, "b", ps->ctrl[ps->pb[q]]);
            json_figures(m, &j, ps->diff[q], 1);
            json_end(&j);
        }
        json_end(&j);
        json_end(&j);
    }
    json_end(&j);
    json_end(&j);
    fputc('\n', out);
    free(ps);
}

/* A CSV cell, quoted when it holds a comma, a quote or a line break. */
static void csv_cell(FILE *f, const char *s, int first)
{
    if (!first) fputc(',', f);
    if (!strpbrk(s, ",\"\r\n")) {
        fputs(s, f);
        return;
    }
    fputc('"', f);
    for (; *s; s++) {
        if (*s == '"') fputc('"', f);
        fputc(*s, f);
    }
    fputc('"', f);
}

static void csv_num(FILE *f, double v)
{
    if (isfinite(v)) fprintf(f, ",%.10g", v);
    else fputc(',', f);
}

static void csv_row_head(const Merge *m, FILE *out, const PointStats *ps, const char *a, const char *b)
{
    int first = 1;
    for (int ax = 0; ax < m->grid.naxes; ax++)
        if (ax != m->grid.seed_axis)
            csv_cell(out, m->grid.axes[ax].values[sweep_coord(&m->grid, ps->first, ax)], first), first = 0;
    fprintf(out, "%s%d", first ? "" : ",", ps->used);
    csv_cell(out, a, 0);
    csv_cell(out, b, 0);
}

static void write_csv(const Merge *m, FILE *out)
{
    PointStats *ps = malloc(sizeof *ps);
    if (!ps) return;
    int first = 1;
    for (int ax = 0; ax < m->grid.naxes; ax++)
        if (ax != m->grid.seed_axis) csv_cell(out, m->grid.axes[ax].key, first), first = 0;
    fprintf(out, "%sseeds,controller,against", first ? "" : ",");
    for (int f = 0; f < m->nfig; f++) {
        const MetricsField *mf = m->fig[f].f;
        char name[128];
        snprintf(name, sizeof name, "%s%s%s", mf->group ? mf->group : "", mf->group ? "." : "", mf->key);
        fprintf(out, ",%s,%s_ci95,%s_reduction_pct,%s_reduction_ci95", name, name, name, name);
    }
    fputc('\n', out);
    for (long p = 0; p < sweep_npoints(&m->grid); p++) {
        point_stats(m, p, ps);
        if (ps->first < 0) continue;
        for (int c = 0; c < ps->nctrl; c++) {
            csv_row_head(m, out, ps, ps->ctrl[c], "");
            for (int f = 0; f < m->nfig; f++) {
                csv_num(out, ps->val[c][f].mean);
                csv_num(out, ps->val[c][f].ci);
                csv_num(out, ps->red[c][f].mean);
                csv_num(out, ps->red[c][f].ci);
            }
            fputc('\n', out);
        }
        for (int q = 0; q < ps->npair; q++) {
            csv_row_head(m, out, ps, ps->ctrl[ps->pa[q]], ps->ctrl[ps->pb[q]]);
            for (int f = 0; f < m->nfig; f++) {
                csv_num(out, ps->diff[q][f].mean);
                csv_num(out, ps->diff[q][f].ci);
                fputs(",,", out);
            }
            fputc('\n', out);
        }
    }
    free(ps);
}

/* "0.1725±0.0030" or "0.1725" with one seed; "-37.0±1.2%" or "-37%". */
static void cell_text(char *buf, size_t len, const char *fmt, Stat v, Stat red, int is_ref)
{
    char num[32];
    snprintf(num, sizeof num, fmt, v.mean);
    int k = isfinite(v.ci) ? snprintf(buf, len, "%s±%.4f", num, v.ci) : snprintf(buf, len, "%s", num);
    if (is_ref || !isfinite(red.mean) || k < 0 || (size_t)k >= len) return;
    if (isfinite(red.ci)) snprintf(buf + k, len - (size_t)k, " %+.1f±%.1f%%", -red.mean, red.ci);
    else snprintf(buf + k, len - (size_t)k, " %+.0f%%", -red.mean);
}

/* The column width of a table cell, in characters ("±" counts one). */
#define CELL_WIDTH 26

static void put_cell(FILE *out, const char *text)
{
    int chars = 0;
    for (const char *p = text; *p; p++) chars += ((unsigned char)*p & 0xC0) != 0x80;
    fprintf(out, "  %s%*s", text, chars < CELL_WIDTH ? CELL_WIDTH - chars : 0, "");
}

static void write_table(const Merge *m, FILE *out)
{
    PointStats *ps = malloc(sizeof *ps);
    if (!ps) return;
    fprintf(out, "%s", m->scenario);
    for (int i = 0; i < m->sets.n; i++) fprintf(out, " --set %s", m->sets.items[i].str ? m->sets.items[i].str : "");
    fprintf(out, "\n%ld runs: %ld points", m->grid.size, sweep_npoints(&m->grid));
    if (m->grid.seed_axis >= 0) fprintf(out, " x %ld seeds (mean ±95%% interval)", m->grid.axes[m->grid.seed_axis].n);
    fputc('\n', out);
    for (long p = 0; p < sweep_npoints(&m->grid); p++) {
        char name[NAME_MAX_LEN], cell[96];
        point_stats(m, p, ps);
        if (ps->first < 0) continue;
        sweep_name(&m->grid, ps->first, 0, name, sizeof name);
        fprintf(out, "\n%s", name);
        if (ps->used != ps->seeds) fprintf(out, "  (%d of %d runs usable)", ps->used, ps->seeds);
        fprintf(out, "\n%-20s", "");
        for (int c = 0; c < ps->nctrl; c++) put_cell(out, ps->ctrl[c]);
        fputc('\n', out);
        for (int f = 0; f < m->nfig; f++) {
            fprintf(out, "%-20s", m->fig[f].f->label);
            for (int c = 0; c < ps->nctrl; c++) {
                cell_text(cell, sizeof cell, m->fig[f].f->fmt, ps->val[c][f], ps->red[c][f],
                          !strcmp(ps->ctrl[c], "passive"));
                put_cell(out, cell);
            }
            fputc('\n', out);
        }
        if (ps->used < 2 || !ps->npair) continue;
        fprintf(out, "paired on the same %d seeds: A - B, * the interval excludes 0\n%-20s", ps->used, "");
        for (int f = 0; f < m->nfig; f++) fprintf(out, "  %-17s", m->fig[f].head);
        fputc('\n', out);
        for (int q = 0; q < ps->npair; q++) {
            snprintf(cell, sizeof cell, "%s - %s", ps->ctrl[ps->pa[q]], ps->ctrl[ps->pb[q]]);
            fprintf(out, "%-20.20s", cell);
            for (int f = 0; f < m->nfig; f++) {
                Stat d = ps->diff[q][f];
                snprintf(cell, sizeof cell, "%+.4f±%.4f%s", d.mean, d.ci, significant(d) ? "*" : "");
                fprintf(out, "  %-17s", cell);
            }
            fputc('\n', out);
        }
    }
    free(ps);
}

/* ---- the figure ----------------------------------------------------------- */

/* 1 when the points lie along one axis of numbers: they are then the x
 * axis at their values, else points are placed one after the other and
 * named. */
static int numeric_axis(const Merge *m, int *axis)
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

/* Point p's value on that axis. */
static double point_x(const Merge *m, int axis, long p)
{
    return strtod(m->grid.axes[axis].values[sweep_coord(&m->grid, sweep_variant(&m->grid, p, 0), axis)], NULL);
}

/* The controllers of the usable runs in order of first appearance: the
 * lanes' order, so that each has its colour of `run --plot`. */
static int plot_controllers(const Merge *m, const char **names)
{
    int n = 0;
    for (long v = 0; v < m->grid.size; v++)
        for (int c = 0; usable(&m->var[v]) && c < m->var[v].nctrl; c++) {
            int k = 0;
            while (k < n && strcmp(names[k], m->var[v].ctrl[c])) k++;
            if (k == n && n < SIM_MAX_LANES) names[n++] = m->var[v].ctrl[c];
        }
    return n;
}

/* The reduction of the RMS figures (heave, pitch, roll) of every
 * controller at every point, the means and intervals of the table
 * (point_stats), one panel per axis. */
static int write_plot(const Merge *m, const char *path, char *err, size_t errlen)
{
    enum { WIDTH = 1000, HEIGHT = 1200 };
    const char *names[SIM_MAX_LANES];
    int fig[3], nax = 0, axis, numeric = numeric_axis(m, &axis), nc = plot_controllers(m, names);
    long np = sweep_npoints(&m->grid);
    for (int f = 0; f < m->nfig && nax < 3; f++)
        if (m->fig[f].f->group && strcmp(m->fig[f].f->group, "rms") == 0) fig[nax++] = f;
    double lo = INFINITY, hi = -INFINITY;
    for (long p = 0; numeric && p < np; p++) {
        lo = fmin(lo, point_x(m, axis, p)), hi = fmax(hi, point_x(m, axis, p));
    }
    /* the controllers side by side at each point, so their bars do not hide
     * one another */
    double dx = numeric ? 0.02 * (hi - lo) : 0.08;
    PointStats *ps = malloc(sizeof *ps);
    Plot *pl = ps ? plot_open(path, WIDTH, HEIGHT, err, errlen) : NULL;
    if (!pl) {
        if (!ps) snprintf(err, errlen, "--plot: out of memory");
        free(ps);
        return -1;
    }
    /* one row per point: x, then per controller and axis the mean and the
     * half-width of its interval (NaN where it has none) */
    plot_block_begin(pl, "red");
    for (long p = 0; p < np; p++) {
        double row[1 + SIM_MAX_LANES * 3 * 2];
        point_stats(m, p, ps);
        row[0] = numeric ? point_x(m, axis, p) : (double)p;
        for (int k = 0; k < nc; k++) {
            int c = 0;
            while (c < ps->nctrl && strcmp(ps->ctrl[c], names[k])) c++;
            for (int a = 0; a < nax; a++) {
                Stat s = c < ps->nctrl ? ps->red[c][fig[a]] : (Stat){ NAN, NAN, 0 };
                row[1 + 2 * (k * nax + a)] = s.mean;
                row[2 + 2 * (k * nax + a)] = s.ci;
            }
        }
        plot_block_row(pl, row, 1 + 2 * nc * nax);
    }
    plot_block_end(pl);
    free(ps);

    char title[1024], q[2 * NAME_MAX_LEN + 8];
    int k = snprintf(title, sizeof title, "%s: reduction of cab RMS acceleration against passive", m->scenario);
    for (int a = 0, first = 1; a < m->grid.naxes && k > 0 && (size_t)k < sizeof title; a++)
        if (a != m->grid.seed_axis)
            k += snprintf(title + k, sizeof title - (size_t)k, "%s%s", first ? ", sweep " : " x ", m->grid.axes[a].key),
                first = 0;
    if (m->grid.seed_axis >= 0 && k > 0 && (size_t)k < sizeof title)
        snprintf(title + k, sizeof title - (size_t)k, "; mean and 95 %% interval over %ld seeds",
                 m->grid.axes[m->grid.seed_axis].n);
    plot_cmd(pl, "set multiplot layout 3,1 title %s", plot_quote(title, q, sizeof q));
    plot_cmd(pl, "set key outside right top vertical; set rmargin 18");
    plot_cmd(pl, "set xzeroaxis lt 1 lc rgb '#808080'");
    if (numeric) {
        plot_cmd(pl, "set xlabel %s", plot_quote(m->grid.axes[axis].key, q, sizeof q));
        /* a margin of the spread's tenth, or of 1 when there is one value */
        plot_cmd(pl, "set xrange [%.10g:%.10g]", lo - 5 * dx - (hi == lo), hi + 5 * dx + (hi == lo));
    } else {
        plot_cmd(pl, "set xlabel 'grid point'; set xrange [-0.5:%ld.5]; set xtics rotate by -20", np - 1);
        plot_text(pl, "set xtics (");
        for (long p = 0; p < np; p++) {
            char name[NAME_MAX_LEN];
            sweep_name(&m->grid, sweep_variant(&m->grid, p, 0), 0, name, sizeof name);
            plot_text(pl, "%s%s %ld", p ? ", " : "", plot_quote(name, q, sizeof q), p);
        }
        plot_cmd(pl, ")");
    }
    for (int a = 0; a < nax; a++) {
        snprintf(title, sizeof title, "%s RMS reduction [%%]", m->fig[fig[a]].f->key);
        plot_cmd(pl, "set ylabel %s", plot_quote(title, q, sizeof q));
        plot_text(pl, "plot ");
        for (int c = 0; c < nc; c++)
            plot_text(pl, "%s$red using ($1%+g):%d:%d with yerrorlines lw 1.5 pt 7 ps 0.8 lc rgb '%s' title %s",
                      c ? ", " : "", (c - (nc - 1) / 2.0) * dx, 2 + 2 * (c * nax + a), 3 + 2 * (c * nax + a),
                      plot_colour(c), a ? "''" : plot_quote(names[c], q, sizeof q));
        plot_cmd(pl, "%s", "");
    }
    plot_cmd(pl, "unset multiplot");
    return plot_close(pl, err, errlen);
}

/* A FILE: into the slot of argv the walk has passed, so the files need no
 * room of their own. */
static int add_file(const char *cmd, const CliOpt *opt, char *const *vals, void *at)
{
    Merge *m = at;
    (void)cmd, (void)opt;
    m->files[m->nfiles++] = vals[0];
    return 0;
}

static const CliOpt options[] = {
    { "file", CLI_CALL, .call = add_file },
    { "--json", CLI_FLAG, .off = offsetof(Merge, json) },
    { "--csv", CLI_FLAG, .off = offsetof(Merge, csv) },
    { "--plot", CLI_STR, .off = offsetof(Merge, plot) },
    { .kind = CLI_END },
};

int cmd_merge(int argc, char **argv)
{
    Merge m = { .files = argv + 1 };
    char err[512];
    int rc = cli_parse("merge", usage, options, argc, argv, &m);
    if (rc) return rc == CLI_HELPED ? EXIT_OK : rc;
    if (!m.nfiles) return cli_fail("merge", "which files? e.g. cablab merge shard-*.jsonl");
    if (m.json && m.csv) return cli_fail("merge", "--json or --csv, not both");
    if (m.plot && plot_check_path(m.plot, err, sizeof err)) return cli_fail("merge", "%s", err);
    rc = EXIT_INPUT;
    sweep_init(&m.grid);
    for (const MetricsField *f = metrics_fields; f->key && m.nfig < (int)(sizeof m.fig / sizeof m.fig[0]); f++)
        if (f->reduction) {
            m.fig[m.nfig].f = f;
            snprintf(m.fig[m.nfig].head, sizeof m.fig[m.nfig].head, "%.9s", f->label);
            m.nfig++;
        }
    for (int fi = 0; fi < m.nfiles; fi++)
        if (read_file(&m, fi)) goto done;
    if (!m.var) {
        fprintf(stderr, "cablab merge: no lines in %s%s\n", m.files[0], m.nfiles > 1 ? " and the others" : "");
        goto done;
    }
    if (name_variants(&m, 0) + name_variants(&m, 1)) goto done;
    rc = EXIT_OK;
    for (long v = 0; v < m.grid.size; v++)
        if (!usable(&m.var[v])) {
            char name[NAME_MAX_LEN];
            sweep_name(&m.grid, v, 1, name, sizeof name);
            fprintf(stderr, "cablab merge: left out %s (%s:%d): the run ended with status %d\n", name,
                    m.files[m.var[v].file], m.var[v].line, m.var[v].status);
            rc = EXIT_SIM;
        }
    if (m.json) write_json(&m, stdout);
    else if (m.csv) write_csv(&m, stdout);
    else write_table(&m, stdout);
    if (m.plot && write_plot(&m, m.plot, err, sizeof err)) {
        fprintf(stderr, "cablab merge: %s\n", err);
        rc = EXIT_INPUT;
    }
done:
    merge_free(&m);
    return rc;
}
