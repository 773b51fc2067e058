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
#include <assert.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "csv.h"
#include "json.h"
#include "merge.h"
#include "plot.h"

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

/* The command line: the files at the front of argv, in their order (the
 * walk puts them there), and how to write the result. */
typedef struct Args {
    Merge m;
    int json, csv;
    const char *plot;
} Args;

/* ---- the three outputs --------------------------------------------------- */

static void settings_of(const Merge *m, long v, Json *j)
{
    json_object(j);
    for (int a = 0; a < m->grid.naxes; a++)
        if (a != m->grid.seed_axis)
            json_kstr(j, m->grid.axes[a].key, m->grid.axes[a].values[sweep_coord(&m->grid, v, a)]);
    json_end(j);
}

static void json_stat(Json *j, const char *key, MergeStat s, int with_significance)
{
    json_key(j, key);
    json_object(j);
    json_knum(j, "mean", s.mean);
    json_knum(j, "ci95", s.ci);
    json_kint(j, "n", s.n);
    if (with_significance) {
        json_key(j, "significant");
        json_bool(j, merge_significant(s));
    }
    json_end(j);
}

/* The figures grouped as in run --json: {"rms": {"heave": STAT, ...}, ...}. */
static void json_figures(const Merge *m, Json *j, const MergeStat *st, int with_significance)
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
    MergePoint *ps = malloc(sizeof *ps);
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
        merge_point_stats(m, p, ps);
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

/* A cell of a row, after a comma unless it is the row's first. */
static void csv_cell(FILE *f, const char *s, int first)
{
    if (!first) fputc(',', f);
    csv_put_cell(f, s);
}

static void csv_num(FILE *f, double v)
{
    if (isfinite(v)) fprintf(f, ",%.10g", v);
    else fputc(',', f);
}

static void csv_row_head(const Merge *m, FILE *out, const MergePoint *ps, const char *a, const char *b)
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
    MergePoint *ps = malloc(sizeof *ps);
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
        merge_point_stats(m, p, ps);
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

/* ---- the table ------------------------------------------------------------ */

/* The table's width, a terminal's and a page's: a point's controllers, and
 * its pairs, go in as many blocks of columns as it takes. */
#define TABLE_COLUMNS 100
/* The row labels' column: metrics_fields' labels with their units. */
#define LABEL_WIDTH 20
/* Decimals at most: an interval below half the last of them prints as
 * "±<1e-6", not as a row of zeros. */
#define MAX_DECIMALS 6

/* "0.23±0.11": the interval to two significant digits and the mean to the
 * same decimal, "+" before a positive one when sign; the mean as fmt (the
 * schema's) without an interval, or with "±0" for none at all (equal
 * seeds); "±<1e-6" for one too small to print. */
static int interval_text(char *buf, size_t len, const char *fmt, double mean, double ci, int sign)
{
    assert(fmt[0] == '%');
    char f[16];
    snprintf(f, sizeof f, "%s%s%s", sign ? "%+" : "%", fmt + 1, ci == 0 ? "±0" : "");
    if (!isfinite(ci) || ci == 0) return snprintf(buf, len, f, mean);
    int tiny = ci < 0.5 * pow(10, -MAX_DECIMALS), d = tiny ? MAX_DECIMALS : 1 - (int)floor(log10(ci));
    d = d < 0 ? 0 : d;
    if (fabs(mean) < 0.5 * pow(10, -d)) mean = 0;     /* "+0.0", not "-0.0" */
    if (tiny) return snprintf(buf, len, sign ? "%+.*f±<1e-%d" : "%.*f±<1e-%d", d, mean, MAX_DECIMALS);
    return snprintf(buf, len, sign ? "%+.*f±%.*f" : "%.*f±%.*f", d, mean, d, ci);
}

/* A controller's cell: "0.197±0.010 -14.5±8.4%", the change against
 * passive (minus is better) unless it is passive. */
static void cell_text(char *buf, size_t len, const char *fmt, MergeStat v, MergeStat red, int is_ref)
{
    int k = interval_text(buf, len, fmt, v.mean, v.ci, 0);
    if (is_ref || !isfinite(red.mean) || k < 0 || (size_t)k + 2 >= len) return;
    buf[k++] = ' ';
    k += interval_text(buf + k, len - (size_t)k, isfinite(red.ci) ? "%.1f" : "%.0f", -red.mean, red.ci, 1);
    if ((size_t)k < len) snprintf(buf + k, len - (size_t)k, "%%");
}

/* Characters of text, "±" counting one. */
static int chars(const char *text)
{
    int n = 0;
    for (const char *p = text; *p; p++) n += ((unsigned char)*p & 0xC0) != 0x80;
    return n;
}

static void put_cell(FILE *out, const char *text, int width)
{
    int n = chars(text);
    fprintf(out, "  %s%*s", text, n < width ? width - n : 0, "");
}

#define CELL_MAX 96
/* The cells of one block of a point: [figure][column]. */
typedef char Cells[MERGE_MAX_FIGURES][SIM_MAX_LANES * SIM_MAX_LANES][CELL_MAX];

/* Rows of figures (their labels carry their units), columns headed by
 * head[0..ncol-1], as many to a block as TABLE_COLUMNS holds. */
static void put_blocks(const Merge *m, FILE *out, char (*head)[CELL_MAX], int ncol, Cells cells)
{
    assert(ncol > 0);
    int width = 0;
    for (int c = 0; c < ncol; c++) {
        width = chars(head[c]) > width ? chars(head[c]) : width;
        for (int f = 0; f < m->nfig; f++) width = chars(cells[f][c]) > width ? chars(cells[f][c]) : width;
    }
    int room = TABLE_COLUMNS - LABEL_WIDTH - 2;
    if (width > room) width = room;      /* a name that long is cut, in the header only */
    int per = (TABLE_COLUMNS - LABEL_WIDTH) / (2 + width);
    int nblocks = (ncol + per - 1) / per;
    per = (ncol + nblocks - 1) / nblocks;    /* blocks of even size: 2 + 2, not 3 + 1 */
    for (int c0 = 0; c0 < ncol; c0 += per) {
        int c1 = c0 + per < ncol ? c0 + per : ncol;
        if (c0) fputc('\n', out);
        fprintf(out, "%-*s", LABEL_WIDTH, "");
        for (int c = c0; c < c1; c++) fprintf(out, "  %-*.*s", c == c1 - 1 ? 0 : width, width, head[c]);
        fputc('\n', out);
        for (int f = 0; f < m->nfig; f++) {
            fprintf(out, "%-*s", LABEL_WIDTH, m->fig[f].f->label);
            for (int c = c0; c < c1; c++) put_cell(out, cells[f][c], c == c1 - 1 ? 0 : width);
            fputc('\n', out);
        }
    }
}

static void write_table(const Merge *m, FILE *out)
{
    MergePoint *ps = malloc(sizeof *ps);
    Cells *cells = malloc(sizeof *cells);
    char (*head)[CELL_MAX] = malloc(SIM_MAX_LANES * SIM_MAX_LANES * sizeof *head);
    if (!ps || !cells || !head) goto done;
    /* the command line the grid came from, wrapped between its words */
    int col = fprintf(out, "%s", m->scenario);
    for (int i = 0; i < m->sets.n; i++) {
        const char *set = m->sets.items[i].str ? m->sets.items[i].str : "";
        int n = (int)strlen(" --set ") + chars(set);
        if (col + n > TABLE_COLUMNS) col = fprintf(out, "\n ") - 1;
        col += fprintf(out, " --set %s", set);
    }
    fprintf(out, "\n%ld runs: %ld points", m->grid.size, sweep_npoints(&m->grid));
    if (m->grid.seed_axis >= 0) fprintf(out, " x %ld seeds (mean ±95%% interval)", m->grid.axes[m->grid.seed_axis].n);
    fputc('\n', out);
    for (long p = 0; p < sweep_npoints(&m->grid); p++) {
        char name[NAME_MAX_LEN];
        merge_point_stats(m, p, ps);
        if (ps->first < 0) continue;
        sweep_name(&m->grid, ps->first, 0, name, sizeof name);
        fprintf(out, "\n%s", name);
        if (ps->used != ps->seeds) fprintf(out, "  (%d of %d runs usable)", ps->used, ps->seeds);
        fputc('\n', out);
        for (int c = 0; c < ps->nctrl; c++) {
            snprintf(head[c], CELL_MAX, "%s", ps->ctrl[c]);
            for (int f = 0; f < m->nfig; f++)
                cell_text((*cells)[f][c], CELL_MAX, m->fig[f].f->fmt, ps->val[c][f], ps->red[c][f],
                          !strcmp(ps->ctrl[c], "passive"));
        }
        put_blocks(m, out, head, ps->nctrl, *cells);
        if (ps->used < 2 || !ps->npair) continue;
        fprintf(out, "\npaired on the same %d seeds: A - B in the row's unit, * the interval excludes 0\n", ps->used);
        for (int q = 0; q < ps->npair; q++) {
            snprintf(head[q], CELL_MAX, "%s - %s", ps->ctrl[ps->pa[q]], ps->ctrl[ps->pb[q]]);
            for (int f = 0; f < m->nfig; f++) {
                MergeStat d = ps->diff[q][f];
                int k = interval_text((*cells)[f][q], CELL_MAX, m->fig[f].f->fmt, d.mean, d.ci, 1);
                if (merge_significant(d) && k > 0 && k + 1 < CELL_MAX) strcpy((*cells)[f][q] + k, "*");
            }
        }
        put_blocks(m, out, head, ps->npair, *cells);
    }
done:
    free(head);
    free(cells);
    free(ps);
}

/* ---- the figure ----------------------------------------------------------- */

/* A FILE: into the slot of argv the walk has passed, so the files need no
 * room of their own. */
static int add_file(const char *cmd, const CliOpt *opt, char *const *vals, void *at)
{
    Merge *m = &((Args *)at)->m;
    (void)cmd, (void)opt;
    m->files[m->nfiles++] = vals[0];
    return 0;
}

static const CliOpt options[] = {
    { "file", CLI_CALL, .call = add_file },
    { "--json", CLI_FLAG, .off = offsetof(Args, json) },
    { "--csv", CLI_FLAG, .off = offsetof(Args, csv) },
    { "--plot", CLI_STR, .off = offsetof(Args, plot) },
    { .kind = CLI_END },
};

int cmd_merge(int argc, char **argv)
{
    Args a = { .json = 0 };
    Merge *m = &a.m;
    char err[512];
    merge_init(m, argv + 1, 0);     /* holds nothing to free until a file is read */
    int status = 0, rc = cli_parse("merge", usage, options, argc, argv, &a);
    if (rc) return rc == CLI_HELPED ? EXIT_OK : rc;
    if (!m->nfiles) return cli_fail("merge", "which files? e.g. cablab merge shard-*.jsonl");
    if (a.json && a.csv) return cli_fail("merge", "--json or --csv, not both");
    if (a.plot && plot_check_path(a.plot, err, sizeof err)) return cli_fail("merge", "%s", err);
    rc = EXIT_INPUT;
    Progress progress;
    progress_begin(&progress, "merge", "line");
    m->progress = &progress;
    for (int fi = 0; fi < m->nfiles && !status; fi++) status = merge_read_file(m, fi);
    if (!status) progress_end(&progress);     /* after a message, no tally */
    m->progress = NULL;
    if (status) goto done;
    if (!m->var) {
        fprintf(stderr, "cablab merge: no lines in %s%s\n", m->files[0], m->nfiles > 1 ? " and the others" : "");
        goto done;
    }
    if (merge_name_variants(m, 0) + merge_name_variants(m, 1)) goto done;
    rc = EXIT_OK;
    for (long v = 0; v < m->grid.size; v++)
        if (!merge_usable(&m->var[v])) {
            char name[NAME_MAX_LEN];
            sweep_name(&m->grid, v, 1, name, sizeof name);
            fprintf(stderr, "cablab merge: left out %s (%s:%d): the run ended with status %d\n", name,
                    m->files[m->var[v].file], m->var[v].line, m->var[v].status);
            rc = EXIT_SIM;
        }
    if (a.json) write_json(m, stdout);
    else if (a.csv) write_csv(m, stdout);
    else write_table(m, stdout);
    if (a.plot && merge_plot(m, a.plot, err, sizeof err)) {
        fprintf(stderr, "cablab merge: %s\n", err);
        rc = EXIT_INPUT;
    }
done:
    merge_free(m);
    return rc;
}
