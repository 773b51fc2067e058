/* test_fuzzy.c -- fuzzy inference: terms, rule orientation, exact centroid,
 * clamping, symmetry, the lookup table and the FLL text. */
#include "fuzzy.h"
#include "pid.h"
#include "testutil.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Brute-force reference: fires all 49 rules through fuzzy_membership and
 * integrates the aggregated set with the trapezoid rule on REF_POINTS
 * points.  Shares nothing with the engine's two-term shortcut or its exact
 * piecewise integration. */
#define REF_POINTS 4001

static double clampd(double x, double r) { return x < -r ? -r : x > r ? r : x; }

static double reference(const FuzzyCfg *c, int axis, int o, double e, double ec)
{
    const FuzzyAxisCfg *a = &c->axis[axis];
    double w[FUZZY_NTERMS] = {0};
    e = clampd(e, a->e_range);
    ec = clampd(ec, a->ec_range);
    for (int i = 0; i < FUZZY_NTERMS; i++)
        for (int j = 0; j < FUZZY_NTERMS; j++) {
            double s = fmin(fuzzy_membership(a->e_range, i, e), fuzzy_membership(a->ec_range, j, ec));
            int k = c->rules[o][i][j];
            if (s > w[k]) w[k] = s;
        }
    double r = a->out_range[o], dx = 2 * r / (REF_POINTS - 1), area = 0, moment = 0;
    for (int p = 0; p < REF_POINTS; p++) {
        double x = -r + p * dx, y = 0;
        for (int k = 0; k < FUZZY_NTERMS; k++) y = fmax(y, fmin(w[k], fuzzy_membership(r, k, x)));
        double wt = (p == 0 || p == REF_POINTS - 1) ? 0.5 : 1;
        area += wt * y;
        moment += wt * y * x;
    }
    return moment / area;
}

static void test_terms(void)
{
    printf("term names (round trip, any case, unknown -> -1) and memberships\n");
    for (int i = 0; i < FUZZY_NTERMS; i++)
        CHECK(fuzzy_term_index(fuzzy_term_name(i)) == i, "name round trip %d", i);
    CHECK(fuzzy_term_index("pb") == 6 && fuzzy_term_index("Ze") == 3, "names are case-insensitive");
    CHECK(fuzzy_term_index("ZO") == -1 && fuzzy_term_index("") == -1 && fuzzy_term_index("NBB") == -1,
          "unknown names give -1");
    CHECK(fuzzy_term_name(7) == NULL && fuzzy_term_name(-1) == NULL, "term_name out of range");
    CHECK(strcmp(fuzzy_output_name(FUZZY_DKI), "dKi") == 0 && strcmp(fuzzy_axis_name(FUZZY_ROLL), "roll") == 0 &&
          fuzzy_output_name(3) == NULL && fuzzy_axis_name(-1) == NULL, "output and axis names");

    const double r = 0.6, h = r / 3;
    double worst_sum = 0, worst_centre = 0;
    int crowded = 0;
    for (int k = 0; k < FUZZY_NTERMS; k++)
        worst_centre = fmax(worst_centre, fabs(fuzzy_membership(r, k, -r + k * h) - 1));
    for (int p = 0; p <= 1000; p++) {
        double x = -r + 2 * r * p / 1000, sum = 0;
        int nonzero = 0;
        for (int k = 0; k < FUZZY_NTERMS; k++) {
            double m = fuzzy_membership(r, k, x);
            sum += m;
            nonzero += m > 0;
        }
        worst_sum = fmax(worst_sum, fabs(sum - 1));
        crowded += nonzero > 2;
    }
    CHECK_NEAR(worst_centre, 0, 1e-12, "membership 1 at every term centre");
    CHECK_NEAR(worst_sum, 0, 1e-12, "memberships sum to 1 across the range");
    CHECK(crowded == 0, "at most two terms non-zero anywhere (%d points with more)", crowded);
    CHECK_NEAR(fuzzy_membership(r, 0, -r - h / 2), 0.5, 1e-12, "NB's outer half exists beyond -R");
    CHECK_NEAR(fuzzy_membership(r, 6, r + h), 0, 1e-12, "PB ends at R + R/3");
    CHECK_NEAR(fuzzy_membership(r, 3, h / 4), 0.75, 1e-12, "ZE slope");
}

/* With inputs on term centres exactly one rule fires, at strength 1, and the
 * output is the centroid of one whole term: its centre for NM..PM, and for
 * NB/PB the centroid of the half inside the range, R - R/9 from 0 (the half
 * triangle's centroid lies a third of the way from its tall side). */
static void test_single_rules(void)
{
    printf("single fully fired rules (all axes, outputs, cells)\n");
    FuzzyCfg c;
    fuzzy_cfg_default(&c);
    double worst = 0;
    for (int ax = 0; ax < FUZZY_NAXES; ax++)
        for (int i = 0; i < FUZZY_NTERMS; i++)
            for (int j = 0; j < FUZZY_NTERMS; j++) {
                const FuzzyAxisCfg *a = &c.axis[ax];
                double d[FUZZY_NOUT];
                fuzzy_infer(&c, ax, a->e_range * (i - 3) / 3, a->ec_range * (j - 3) / 3, d);
                for (int o = 0; o < FUZZY_NOUT; o++) {
                    int k = c.rules[o][i][j];
                    double r = a->out_range[o], want = r * (k - 3) / 3;
                    if (k == 0) want = -8 * r / 9;
                    if (k == 6) want = 8 * r / 9;
                    worst = fmax(worst, fabs(d[o] - want) / r);
                }
            }
    CHECK_NEAR(worst, 0, 1e-12, "worst |output - term centroid| / range");

    /* Orientation: rows are e, columns ec, values from the paper's Table 6. */
    double d[FUZZY_NOUT];
    fuzzy_infer(&c, FUZZY_HEAVE, -2.0 / 3, 0.1, d);
    CHECK_NEAR(d[FUZZY_DKP], -400.0 / 3, 1e-9, "Table 6: e NM, ec PB -> NS");
    fuzzy_infer(&c, FUZZY_HEAVE, 1.0, -0.2 / 3, d);
    CHECK_NEAR(d[FUZZY_DKP], 0, 1e-9, "Table 6: e PB, ec NM -> ZE");
    fuzzy_infer(&c, FUZZY_PITCH, 0.4, 0.06, d);
    CHECK_NEAR(d[FUZZY_DKP], -400.0 / 3, 1e-9, "Table 6: e PM, ec PB -> NS");
    fuzzy_infer(&c, FUZZY_ROLL, -0.6, -0.06, d);
    CHECK_NEAR(d[FUZZY_DKP], 3200.0 / 9, 1e-9, "Table 6: e NB, ec NB -> PB (clipped half)");
    fuzzy_infer(&c, FUZZY_HEAVE, 0, 0, d);
    CHECK_NEAR(d[FUZZY_DKP], 0, 1e-12, "dKp(0,0) = ZE");
    CHECK_NEAR(d[FUZZY_DKI], 0, 1e-12, "dKi(0,0) = ZE");
    CHECK_NEAR(d[FUZZY_DKD], -4.0 / 3, 1e-12, "dKd(0,0) = NS (classic table)");
}

/* e on ZE, ec a quarter of the way from ZE to PS: rules (ZE,ZE) -> ZE at
 * 0.75 and (ZE,PS) -> PS at 0.25 fire.  With the output range 3 the terms
 * sit on the integers; the clipped union is x+1 on [-1,-1/4], 3/4 up to
 * 1/4, 1-x to 3/4, 1/4 to 7/4, 2-x to 2: area 19/16, moment 11/32, so the
 * centroid is 11/38.  Every other rule is NB and fires at 0. */
static void test_two_rules(void)
{
    printf("hand-computed two-rule case\n");
    FuzzyCfg c;
    fuzzy_cfg_default(&c);
    memset(c.rules, 0, sizeof c.rules);
    c.rules[FUZZY_DKP][3][3] = 3;
    c.rules[FUZZY_DKP][3][4] = 4;
    c.axis[FUZZY_HEAVE].out_range[FUZZY_DKP] = 3;
    double d[FUZZY_NOUT];
    fuzzy_infer(&c, FUZZY_HEAVE, 0, 0.25 * 0.1 / 3, d);
    CHECK_NEAR(d[FUZZY_DKP], 11.0 / 38, 1e-12, "centroid = 11/38");
    /* dKi: all four rules give NB, the strongest at 0.75: on [-R, -R + R/3]
     * with t = 0..1 the set is 3/4 up to t = 1/4, then 1 - t; area 15/32,
     * moment 21/128, so t = 7/20 and dKi = -20 + (7/20)(20/3) = -53/3. */
    CHECK_NEAR(d[FUZZY_DKI], -53.0 / 3, 1e-12, "clipped NB alone: -53/3");
}

static void test_reference(void)
{
    printf("exact centroid against brute force (%d-point trapezoid, all 49 rules)\n", REF_POINTS);
    FuzzyCfg c;
    fuzzy_cfg_default(&c);
    srand(12345);
    double worst = 0;
    for (int n = 0; n < 150; n++) {
        int ax = n % FUZZY_NAXES;
        /* 1.2 times the range so that some points are clamped */
        double e = c.axis[ax].e_range * 2.4 * ((double)rand() / RAND_MAX - 0.5);
        double ec = c.axis[ax].ec_range * 2.4 * ((double)rand() / RAND_MAX - 0.5);
        double d[FUZZY_NOUT];
        fuzzy_infer(&c, ax, e, ec, d);
        for (int o = 0; o < FUZZY_NOUT; o++)
            worst = fmax(worst, fabs(d[o] - reference(&c, ax, o, e, ec)) / c.axis[ax].out_range[o]);
    }
    /* the trapezoid rule's error at the kinks is O(dx^2): about 1e-7 here */
    CHECK_NEAR(worst, 0, 1e-5, "worst |exact - brute force| / range");
}

static void test_symmetry_and_clamping(void)
{
    printf("odd symmetry with an odd rule table; clamping\n");
    FuzzyCfg c;
    fuzzy_cfg_default(&c);
    /* term(i,j) = clamp(i+j-3) is odd: term(6-i,6-j) = 6 - term(i,j) */
    for (int o = 0; o < FUZZY_NOUT; o++)
        for (int i = 0; i < FUZZY_NTERMS; i++)
            for (int j = 0; j < FUZZY_NTERMS; j++) {
                int k = i + j - 3;
                c.rules[o][i][j] = (signed char)(k < 0 ? 0 : k > 6 ? 6 : k);
            }
    double worst = 0;
    for (int p = 0; p < 200; p++) {
        double e = 0.6 * sin(p * 0.77), ec = 0.06 * cos(p * 1.31), a[FUZZY_NOUT], b[FUZZY_NOUT];
        fuzzy_infer(&c, FUZZY_PITCH, e, ec, a);
        fuzzy_infer(&c, FUZZY_PITCH, -e, -ec, b);
        for (int o = 0; o < FUZZY_NOUT; o++) worst = fmax(worst, fabs(a[o] + b[o]));
    }
    CHECK_NEAR(worst, 0, 1e-9, "odd table: worst |d(e,ec) + d(-e,-ec)|");

    fuzzy_cfg_default(&c);
    FuzzyLut *t = fuzzy_lut_new(&c);
    CHECK(t != NULL, "LUT built");
    if (!t) return;
    double in[FUZZY_NOUT], out[FUZZY_NOUT], lin[FUZZY_NOUT], lout[FUZZY_NOUT], diff = 0;
    const double cases[][4] = {   /* outside point, its clamped image */
        {5, 3, 1, 0.1}, {-7, 0.05, -1, 0.05}, {0.3, -1, 0.3, -0.1}, {-1e6, -1e6, -1, -0.1},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        fuzzy_infer(&c, FUZZY_HEAVE, cases[k][0], cases[k][1], out);
        fuzzy_infer(&c, FUZZY_HEAVE, cases[k][2], cases[k][3], in);
        fuzzy_lut_eval(t, FUZZY_HEAVE, cases[k][0], cases[k][1], lout);
        fuzzy_lut_eval(t, FUZZY_HEAVE, cases[k][2], cases[k][3], lin);
        for (int o = 0; o < FUZZY_NOUT; o++)
            diff = fmax(diff, fmax(fabs(out[o] - in[o]), fabs(lout[o] - lin[o])));
    }
    CHECK_NEAR(diff, 0, 0, "outside inputs = clamped inputs (direct and LUT)");
    fuzzy_lut_free(t);
}

/* Worst and RMS |LUT - direct| / output range over a 601 x 601 grid whose
 * step (0.0034 R) is no multiple of the LUT's, reaching 2% beyond the
 * ranges; and the worst error at the LUT's own nodes, which must be 0. */
static void lut_error(const FuzzyCfg *c, FuzzyLut *t, double *worst, double *rms,
                      double *at_nodes)
{
    const int np = 307, n = c->lut_size;
    double sum2 = 0, d[FUZZY_NOUT], l[FUZZY_NOUT];
    *worst = *at_nodes = 0;
    for (int ax = 0; ax < FUZZY_NAXES; ax++) {
        const FuzzyAxisCfg *a = &c->axis[ax];
        for (int i = 0; i < np; i++)
            for (int j = 0; j < np; j++) {
                double e = a->e_range * 1.02 * (2.0 * i / (np - 1) - 1);
                double ec = a->ec_range * 1.02 * (2.0 * j / (np - 1) - 1);
                fuzzy_infer(c, ax, e, ec, d);
                fuzzy_lut_eval(t, ax, e, ec, l);
                for (int o = 0; o < FUZZY_NOUT; o++) {
                    double err = fabs(d[o] - l[o]) / a->out_range[o];
                    *worst = fmax(*worst, err);
                    sum2 += err * err;
                }
            }
        for (int i = 0; i < n; i++)
            for (int j = 0; j < n; j++) {
                double e = a->e_range * (2.0 * i / (n - 1) - 1), ec = a->ec_range * (2.0 * j / (n - 1) - 1);
                fuzzy_infer(c, ax, e, ec, d);
                fuzzy_lut_eval(t, ax, e, ec, l);
                for (int o = 0; o < FUZZY_NOUT; o++)
                    *at_nodes = fmax(*at_nodes, fabs(d[o] - l[o]) / a->out_range[o]);
            }
    }
    *rms = sqrt(sum2 / (FUZZY_NAXES * FUZZY_NOUT * (double)np * np));
}

/* Bounds: the measured errors (see fuzzy.h) times about 1.3.  Plain
 * bilinear interpolation (worst 0.17, 0.11, 0.059) or triangles cut along
 * the wrong diagonals (0.25, 0.18, 0.097) break them. */
static void test_lut(void)
{
    printf("LUT against direct inference\n");
    FuzzyCfg c;
    fuzzy_cfg_default(&c);
    const struct { int n; double worst, rms; } sizes[] = {
        {37, 0.15, 0.006}, {61, 0.08, 0.0023}, {121, 0.03, 0.0006},
    };
    for (size_t k = 0; k < sizeof sizes / sizeof sizes[0]; k++) {
        c.lut_size = sizes[k].n;
        FuzzyLut *t = fuzzy_lut_new(&c);
        CHECK(t != NULL, "LUT %d built", sizes[k].n);
        if (!t) continue;
        double worst, rms, nodes;
        char what[64];
        lut_error(&c, t, &worst, &rms, &nodes);
        snprintf(what, sizeof what, "lut_size %d: worst error / range", sizes[k].n);
        CHECK_NEAR(worst, 0, sizes[k].worst, what);
        snprintf(what, sizeof what, "lut_size %d: RMS error / range", sizes[k].n);
        CHECK_NEAR(rms, 0, sizes[k].rms, what);
        snprintf(what, sizeof what, "lut_size %d: error at the nodes", sizes[k].n);
        CHECK_NEAR(nodes, 0, 1e-12, what);
        fuzzy_lut_free(t);
    }
    /* The table keeps one surface and each axis's ranges: axes whose every
     * range differs must each still meet their own inference. */
    c.lut_size = 121;
    c.axis[FUZZY_PITCH] = (FuzzyAxisCfg){0.45, 0.08, {250, 15, 3}};
    c.axis[FUZZY_ROLL] = (FuzzyAxisCfg){0.3, 0.02, {120, 9, 2}};
    FuzzyLut *t = fuzzy_lut_new(&c);
    CHECK(t != NULL, "LUT with a range of its own on every axis built");
    if (t) {
        double worst, rms, nodes;
        lut_error(&c, t, &worst, &rms, &nodes);
        CHECK_NEAR(worst, 0, 0.03, "a range of its own on every axis: worst error / range");
        CHECK_NEAR(nodes, 0, 1e-12, "a range of its own on every axis: error at the nodes");
        fuzzy_lut_free(t);
    }
    fuzzy_cfg_default(&c);
    c.lut_size = 60;
    CHECK(fuzzy_lut_new(&c) == NULL, "lut_size 60 (not 12 k + 1) refused by lut_new");
    CHECK(fuzzy_cfg_check(&c) != NULL, "... and by cfg_check: %s", fuzzy_cfg_check(&c));
}

static void test_cfg_and_fields(void)
{
    printf("configuration checks (rule entries, lut_size) and fields (set, refuse, land)\n");
    FuzzyCfg c;
    char err[256];
    fuzzy_cfg_default(&c);
    CHECK(fuzzy_cfg_check(&c) == NULL, "defaults pass");
    c.rules[FUZZY_DKI][2][5] = 7;
    const char *msg = fuzzy_cfg_check(&c);
    CHECK(msg && strstr(msg, "dKi[NS][PM]"), "bad rule entry named: %s", msg ? msg : "(none)");
    /* the settings as a scenario writes them (fuzzy_pid_fields) */
    FuzzyPidCfg fp;
    fuzzy_pid_cfg_default(&fp);
    const Field *f = field_find(fuzzy_pid_fields, "ranges_pitch");
    CHECK(f && field_set_text(f, &fp, "0.6,0.06,300,10,2", "fuzzy_pid.", err, sizeof err) == 0 &&
          fp.fuzzy.axis[FUZZY_PITCH].out_range[FUZZY_DKI] == 10, "ranges_pitch set");
    CHECK(f && field_set_text(f, &fp, "0.6,0.06,300,0,2", "fuzzy_pid.", err, sizeof err) == -1,
          "zero range refused: %s", err);
    f = field_find(fuzzy_pid_fields, "ranges_roll");
    CHECK(f && field_set_text(f, &fp, "0.6,0.2,400,20,4", "", err, sizeof err) == 0 &&
          fp.fuzzy.axis[FUZZY_ROLL].ec_range == 0.2 && fp.fuzzy.axis[FUZZY_PITCH].ec_range == 0.06,
          "ranges_roll lands on roll only");
    f = field_find(fuzzy_pid_fields, "lut_size");
    CHECK(f && field_set_text(f, &fp, "1", "", err, sizeof err) == -1, "lut_size 1 refused: %s", err);
    f = field_find(fuzzy_pid_fields, "use_lut");
    CHECK(f && field_set_text(f, &fp, "false", "", err, sizeof err) == 0 && fp.fuzzy.use_lut == 0, "use_lut off");
}

static void test_fll_text(void)
{
    printf("FLL text (rule lines, orientation, terms, per-axis names)\n");
    FuzzyCfg c;
    char *buf = NULL;
    size_t len = 0;
    fuzzy_cfg_default(&c);
    FILE *f = open_memstream(&buf, &len);
    CHECK(f && fuzzy_export_fll(&c, FUZZY_HEAVE, f) == 0, "heave exported");
    if (f) fclose(f);
    CHECK(buf && strstr(buf, "rule: if e is NB and ec is NB then dKp is PB and dKi is NB and dKd is PS\n"),
          "first rule carries all three tables");
    CHECK(buf && strstr(buf, "rule: if e is PM and ec is PB then dKp is NS and dKi is PB and dKd is PB\n"),
          "rows are e, columns ec");
    CHECK(buf && strstr(buf, "term: NB Triangle -1.33333333333 -1 -0.666666666667\n"), "NB of heave e");
    CHECK(buf && strstr(buf, "term: ZE Triangle -0.0333333333333 0 0.0333333333333\n"), "ZE of heave ec");
    free(buf);
    buf = NULL;
    f = open_memstream(&buf, &len);
    CHECK(f && fuzzy_export_fll_all(&c, f) == 0, "all axes exported");
    if (f) fclose(f);
    CHECK(buf && strstr(buf, "rule: if e_roll is ZE and ec_roll is ZE then dKp_roll is ZE"),
          "suffixed names in the joint engine");
    CHECK(buf && strstr(buf, "InputVariable: ec_pitch\n") && strstr(buf, "OutputVariable: dKd_roll\n"),
          "joint engine declares per-axis variables");
    free(buf);
}

int main(void)
{
    test_terms();
    test_single_rules();
    test_two_rules();
    test_reference();
    test_symmetry_and_clamping();
    test_lut();
    test_cfg_and_fields();
    test_fll_text();
    return tu_done("test_fuzzy");
}
