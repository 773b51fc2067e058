/* test_fuzzylite.c -- the FLL export, read back and evaluated by the
 * `fuzzylite` program, agrees with fuzzy_infer.  Skipped (exit 77, meson's
 * skip code) when fuzzylite is not installed (Debian package fuzzylite).
 *
 * fuzzylite's Centroid is the midpoint rule at FUZZY_FLL_RESOLUTION points
 * over the output range, while fuzzy_infer integrates exactly; the
 * aggregated set has slopes up to 3/R, so the midpoint rule misses by
 * roughly (2R/N)^2 * 3/R per kink, a few 1e-5 of the range at N = 1000.
 * Measured: 4.9e-6 of the range; asserted: 2e-4. */
#include "fuzzy.h"
#include "testutil.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define SKIP 77
#define GRID 13                 /* inputs per axis and per input: 13 x 13 */
#define OVERSHOOT 1.25          /* grid reaches beyond the ranges to test lock-range */
#define TOL 2e-4                /* of the output range; see the top comment */

/* Input k of a GRID x GRID grid for one axis (e index k / GRID, ec k % GRID). */
static void grid_point(const FuzzyAxisCfg *a, int k, double *e, double *ec)
{
    double s = 2 * OVERSHOOT / (GRID - 1);
    *e = a->e_range * (-OVERSHOOT + s * (k / GRID));
    *ec = a->ec_range * (-OVERSHOOT + s * (k % GRID)) + 1e-3 * a->ec_range;  /* off the centres */
}

/* Exports (all axes when axis < 0), evaluates the grid with fuzzylite and
 * returns the worst error relative to the output range, or -1 on failure. */
static double compare(const FuzzyCfg *c, int axis, const char *dir)
{
    char fll[256], fld[256], cmd[1024];
    double worst = -1;
    int first = axis < 0 ? 0 : axis, last = axis < 0 ? FUZZY_NAXES - 1 : axis;
    int nout = (last - first + 1) * FUZZY_NOUT, rows = 0;
    snprintf(fll, sizeof fll, "%s/engine.fll", dir);
    snprintf(fld, sizeof fld, "%s/inputs.fld", dir);
    FILE *f = fopen(fll, "w"), *in = fopen(fld, "w"), *out = NULL;
    if (!f || !in) goto done;
    int rc = axis < 0 ? fuzzy_export_fll_all(c, f) : fuzzy_export_fll(c, axis, f);
    if (fclose(f) != 0 || rc != 0) { f = NULL; goto done; }
    f = NULL;
    /* all axes get the same grid, scaled to their ranges */
    for (int k = 0; k < GRID * GRID; k++) {
        for (int ax = first; ax <= last; ax++) {
            double e, ec;
            grid_point(&c->axis[ax], k, &e, &ec);
            fprintf(in, "%.17g %.17g ", e, ec);
        }
        fputc('\n', in);
    }
    if (fclose(in) != 0) { in = NULL; goto done; }
    in = NULL;
    snprintf(cmd, sizeof cmd, "fuzzylite -i '%s' -of fld -d '%s' -dheader false -dinputs false "
             "-decimals 12 2>&1", fll, fld);
    if (!(out = popen(cmd, "r"))) goto done;
    worst = 0;
    for (; rows < GRID * GRID; rows++) {
        double v[FUZZY_NAXES * FUZZY_NOUT];
        for (int o = 0; o < nout; o++)
            if (fscanf(out, "%lf", &v[o]) != 1) { worst = -1; goto done; }
        for (int ax = first; ax <= last; ax++) {
            double e, ec, d[FUZZY_NOUT];
            grid_point(&c->axis[ax], rows, &e, &ec);
            fuzzy_infer(c, ax, e, ec, d);
            for (int o = 0; o < FUZZY_NOUT; o++) {
                double err = fabs(d[o] - v[(ax - first) * FUZZY_NOUT + o]) / c->axis[ax].out_range[o];
                worst = isnan(err) ? INFINITY : fmax(worst, err);
            }
        }
    }
done:
    if (out && pclose(out) != 0) worst = -1;
    if (f) fclose(f);
    if (in) fclose(in);
    unlink(fll);
    unlink(fld);
    if (worst < 0) fprintf(stderr, "compare: export or fuzzylite run failed after %d rows\n", rows);
    return worst;
}

int main(void)
{
    if (system("command -v fuzzylite >/dev/null 2>&1") != 0) {
        printf("test_fuzzylite: SKIP: the fuzzylite program is not on PATH "
               "(apt-get install fuzzylite to run this comparison)\n");
        return SKIP;
    }
    char dir[] = "/tmp/cablab-fuzzylite-XXXXXX";
    if (!mkdtemp(dir)) {
        perror("mkdtemp");
        return 1;
    }
    FuzzyCfg c;
    fuzzy_cfg_default(&c);
    printf("fuzzylite vs fuzzy_infer on a %d x %d grid reaching %.0f%% beyond the ranges\n",
           GRID, GRID, 100 * (OVERSHOOT - 1));
    CHECK_NEAR(compare(&c, -1, dir), 0, TOL, "all axes, one engine: worst error / range");
    CHECK_NEAR(compare(&c, FUZZY_PITCH, dir), 0, TOL, "pitch alone: worst error / range");
    /* a different rule base and ranges, so that the export follows the cfg */
    c.rules[FUZZY_DKP][3][3] = 6;
    c.rules[FUZZY_DKD][1][5] = 0;
    c.axis[FUZZY_ROLL].e_range = 2.5;
    c.axis[FUZZY_ROLL].out_range[FUZZY_DKI] = 7;
    CHECK_NEAR(compare(&c, FUZZY_ROLL, dir), 0, TOL, "edited roll: worst error / range");
    rmdir(dir);
    return tu_done("test_fuzzylite");
}
