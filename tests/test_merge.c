/* test_merge.c -- the merge engine on hand-made `run --jsonl` lines: the
 * mean and the 95 % Student-t interval over seeds, the paired differences
 * that remove the road's variance, grid order whatever the line order,
 * and the variants named when missing, doubled or from another grid;
 * the lines a file's reading counts on its progress. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "merge.h"
#include "testutil.h"

/* t quantile 0.975 with 2 degrees of freedom, from a table */
#define T_975_2 4.302652729749464

static char *files[] = { "a.jsonl", "b.jsonl" };

/* Variant v of a 2 speeds x 3 seeds grid with heave RMS for three
 * controllers, into buf. */
static const char *line(char *buf, size_t len, const char *id, long v, double passive, double pid, double mpc)
{
    snprintf(buf, len,
             "{\"grid\": {\"id\": \"%s\", \"scenario\": \"s.lua\", \"sets\": [\"duration=5\"], \"axes\": ["
             "{\"key\": \"road.speed\", \"values\": [\"10\", \"20\"]}, "
             "{\"key\": \"road.seed\", \"values\": [\"1\", \"2\", \"3\"]}]}, "
             "\"variant\": {\"index\": %ld}, \"status\": 0, \"run\": {\"results\": ["
             "{\"controller\": \"passive\", \"rms\": {\"heave\": %g}, \"reduction_pct\": {\"heave\": 0}}, "
             "{\"controller\": \"pid\", \"rms\": {\"heave\": %g}, \"reduction_pct\": {\"heave\": %g}}, "
             "{\"controller\": \"mpc\", \"rms\": {\"heave\": %g}, \"reduction_pct\": {\"heave\": %g}}]}}",
             id, v, passive, pid, 100 * (1 - pid / passive), mpc, 100 * (1 - mpc / passive));
    return buf;
}

static int heave_figure(const Merge *m)
{
    for (int f = 0; f < m->nfig; f++)
        if (strcmp(m->fig[f].f->group, "rms") == 0 && strcmp(m->fig[f].f->key, "heave") == 0) return f;
    return -1;
}

/* The six variants, read in the order given. */
static void read_all(Merge *m, const long *order)
{
    char buf[2048];
    for (int i = 0; i < 6; i++) {
        long v = order[i], seed = v % 3 + 1;
        /* speed 10: passive 2 s, pid s, mpc s + 0.5; speed 20 doubles them */
        double k = v < 3 ? 1 : 2;
        CHECK(merge_line(m, i % 2, i + 1, line(buf, sizeof buf, "g1", v, k * 2 * seed, k * seed,
                                               k * (seed + 0.5))) == 0, "line %d read", i);
    }
}

static void test_stats(void)
{
    Merge m;
    merge_init(&m, files, 2);
    static const long order[] = { 5, 0, 3, 1, 4, 2 };
    read_all(&m, order);
    CHECK(m.grid.size == 6 && sweep_npoints(&m.grid) == 2, "2 x 3 grid, 2 points");
    CHECK(merge_name_variants(&m, 0) == 0 && merge_name_variants(&m, 1) == 0, "none missing or doubled");
    int f = heave_figure(&m);
    CHECK(f >= 0, "rms.heave is a figure");
    MergePoint *ps = malloc(sizeof *ps);
    merge_point_stats(&m, 1, ps);
    CHECK(ps->first == 3 && ps->seeds == 3 && ps->used == 3 && ps->nctrl == 3, "point 1: variants 3-5");
    CHECK(strcmp(ps->ctrl[1], "pid") == 0, "controllers in the lines' order");
    /* pid at speed 20: 2, 4, 6: mean 4, sd 2, interval t 2 / sqrt 3 */
    CHECK_NEAR(ps->val[1][f].mean, 4, 1e-12, "pid mean");
    CHECK_NEAR(ps->val[1][f].ci, T_975_2 * 2 / sqrt(3), 1e-9, "pid 95 % interval");
    CHECK(ps->val[1][f].n == 3, "three samples");
    CHECK_NEAR(ps->red[1][f].mean, 50, 1e-9, "pid reduction 50 %");
    CHECK_NEAR(ps->red[1][f].ci, 0, 1e-9, "the same reduction on every road");
    /* the pair pid - mpc: -1 on every seed, so no spread at all */
    CHECK(ps->npair == 1 && ps->pa[0] == 1 && ps->pb[0] == 2, "one pair, passive left out");
    CHECK_NEAR(ps->diff[0][f].mean, -1, 1e-12, "paired mean difference");
    CHECK_NEAR(ps->diff[0][f].ci, 0, 1e-12, "paired: the road's variance is gone");
    CHECK(merge_significant(ps->diff[0][f]), "the paired difference is significant");
    CHECK(!merge_significant(ps->val[1][f]), "pid's mean is not (its interval holds 0)");
    CHECK(m.nfig > 1 && isnan(ps->val[1][(f + 1) % m.nfig].mean) && ps->val[1][(f + 1) % m.nfig].n == 0,
          "a figure no line holds is NAN");
    free(ps);
    merge_free(&m);
}

static void test_plain_stat(void)
{
    const double x[] = { 1, NAN, 3, 5 };
    MergeStat s = merge_stat(x, 4);
    CHECK(s.n == 3 && s.mean == 3, "mean of the finite ones");
    CHECK_NEAR(s.ci, T_975_2 * 2 / sqrt(3), 1e-9, "interval of 1, 3, 5");
    s = merge_stat(x, 1);
    CHECK(s.n == 1 && s.mean == 1 && isnan(s.ci), "one sample: no interval");
    CHECK(!merge_significant(s), "no interval, not significant");
}

/* The same lines in another order give the same figures. */
static void test_order(void)
{
    Merge a, b;
    static const long fwd[] = { 0, 1, 2, 3, 4, 5 }, rev[] = { 5, 4, 3, 2, 1, 0 };
    merge_init(&a, files, 2);
    merge_init(&b, files, 2);
    read_all(&a, fwd);
    read_all(&b, rev);
    MergePoint *pa = malloc(sizeof *pa), *pb = malloc(sizeof *pb);
    for (long p = 0; p < 2; p++) {
        merge_point_stats(&a, p, pa);
        merge_point_stats(&b, p, pb);
        CHECK(memcmp(pa->val, pb->val, sizeof pa->val) == 0 && memcmp(pa->diff, pb->diff, sizeof pa->diff) == 0,
              "point %ld: same figures in any line order", p);
    }
    free(pa);
    free(pb);
    merge_free(&a);
    merge_free(&b);
}

static void test_refused(void)
{
    Merge m;
    char buf[2048];
    merge_init(&m, files, 2);
    CHECK(merge_line(&m, 0, 1, line(buf, sizeof buf, "g1", 0, 2, 1, 1.5)) == 0, "first line");
    CHECK(merge_line(&m, 1, 1, line(buf, sizeof buf, "g1", 0, 2, 1, 1.5)) == 0, "a doubled line is counted");
    CHECK(merge_line(&m, 0, 2, line(buf, sizeof buf, "g2", 1, 2, 1, 1.5)) == -1, "another grid is refused");
    CHECK(merge_line(&m, 0, 3, line(buf, sizeof buf, "g1", 6, 2, 1, 1.5)) == -1, "an index beyond the grid");
    CHECK(merge_line(&m, 0, 4, "{\"grid\": 1") == -1, "not JSON");
    CHECK(merge_line(&m, 0, 5, "[1, 2]") == -1, "not an object");
    CHECK(merge_name_variants(&m, 0) == 5, "five variants missing");
    CHECK(merge_name_variants(&m, 1) == 1, "one doubled");
    CHECK(m.var[0].file2 == 1 && m.var[0].line2 == 1, "where it was seen again");
    merge_free(&m);
}

/* A file read counts its lines on the progress, against the grid's size
 * once the first line has given it; a refused line is not counted. */
static void test_progress(void)
{
    char path[] = "/tmp/cablab-test_merge-XXXXXX", buf[2048];
    int fd = mkstemp(path);
    FILE *f = fd >= 0 ? fdopen(fd, "w") : NULL;
    CHECK(f != NULL, "a temporary file");
    if (!f) return;
    for (long v = 0; v < 3; v++) fprintf(f, "%s\n%s", line(buf, sizeof buf, "g1", v, 2, 1, 1.5), v == 1 ? "\n" : "");
    fputs("junk\n", f);
    fclose(f);
    char *names[] = { path };
    Merge m;
    Progress p;
    merge_init(&m, names, 1);
    progress_begin(&p, "merge", "line");
    m.progress = &p;
    CHECK(merge_read_file(&m, 0) == -1, "the junk line is refused");
    CHECK(p.done == 4 && p.n == 6, "4 lines counted before it (a blank one too) of 6 variants: %ld of %ld", p.done,
          p.n);
    merge_free(&m);
    remove(path);
}

int main(void)
{
    test_progress();
    test_plain_stat();
    test_stats();
    test_order();
    test_refused();
    return tu_done("test_merge");
}
