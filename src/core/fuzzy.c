/*
 * fuzzy.c -- Mamdani inference for the fuzzy PID controller, its lookup
 * table and its export to fuzzylite (see fuzzy.h).
 *
 * The evenly spaced terms make the engine small.  An input in its range
 * falls between two neighbouring term centres and belongs only to those two
 * terms, with memberships 1-t and t, so at most four of the 49 rules fire.
 * On the output side, between two neighbouring centres only those two terms
 * are non-zero, so the clipped-and-maxed output set is, on each of the six
 * stretches, the max of two clipped ramps: piecewise linear with breakpoints
 * known in closed form.  Simpson's rule is exact on each linear piece (for
 * the area and for the first moment), so the centroid is exact, with no
 * resolution to choose.
 */
#include "fuzzy.h"

#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

/* Intervals between the seven term centres of a variable. */
#define NSEG (FUZZY_NTERMS - 1)

const char *const fuzzy_term_names[FUZZY_NTERMS + 1] = {"NB", "NM", "NS", "ZE", "PS", "PM", "PB", NULL};
static const char *const axis_names[FUZZY_NAXES] = {"heave", "pitch", "roll"};
static const char *const output_names[FUZZY_NOUT] = {"dKp", "dKi", "dKd"};

enum { NB, NM, NS, ZE, PS, PM, PB };

/* Rows e = NB..PB, columns ec = NB..PB.  dKp is the paper's Table 6.  The
 * paper does not print its dKi and dKd tables, so these are the ones the
 * self-tuning fuzzy PID literature has passed around for decades (they go
 * back to the Chinese PID textbooks, Liu Jinkun's "Advanced PID control" among
 * them, and fill countless embedded fuzzy-PID sources); their dKp companion
 * differs from Table 6 in a handful of cells only. */
static const signed char default_rules[FUZZY_NOUT][FUZZY_NTERMS][FUZZY_NTERMS] = {
    {   /* dKp */
        {PB, PB, PM, PM, PS, ZE, ZE},
        {PB, PB, PM, PS, PS, ZE, NS},
        {PM, PM, PM, PS, PS, ZE, NS},
        {PM, PM, PS, ZE, NS, NS, NM},
        {PS, PS, ZE, NS, NS, NM, NM},
        {PS, ZE, NS, NS, NM, NM, NS},
        {ZE, ZE, NM, NM, NB, NB, NB},
    },
    {   /* dKi */
        {NB, NB, NM, NM, NS, ZE, ZE},
        {NB, NB, NM, NS, NS, ZE, ZE},
        {NB, NM, NS, NS, ZE, PS, PS},
        {NM, NM, NS, ZE, PS, PM, PM},
        {NM, NS, ZE, PS, PS, PM, PB},
        {ZE, ZE, PS, PS, PM, PB, PB},
        {ZE, ZE, PS, PM, PM, PB, PB},
    },
    {   /* dKd */
        {PS, NS, NB, NB, NB, NM, PS},
        {PS, NS, NB, NM, NM, NS, ZE},
        {ZE, NS, NM, NM, NS, NS, ZE},
        {ZE, NS, NS, NS, NS, NS, ZE},
        {ZE, ZE, ZE, ZE, ZE, ZE, ZE},
        {PB, NS, PS, PS, PS, PS, PB},
        {PB, PM, PM, PM, PS, PS, PB},
    },
};

void fuzzy_cfg_default(FuzzyCfg *c)
{
    const FuzzyAxisCfg heave = {1.0, 0.1, {400, 20, 4}};
    const FuzzyAxisCfg tilt = {0.6, 0.06, {400, 20, 4}};  /* pitch and roll */
    c->axis[FUZZY_HEAVE] = heave;
    c->axis[FUZZY_PITCH] = tilt;
    c->axis[FUZZY_ROLL] = tilt;
    memcpy(c->rules, default_rules, sizeof c->rules);
    c->lut_size = 121;    /* 20 cells per term spacing: worst LUT error 2.3% of range */
    c->use_lut = 1;
}

static int lut_size_ok(int n)
{
    return n >= FUZZY_LUT_MIN && n <= FUZZY_LUT_MAX && (n - 1) % FUZZY_LUT_STEP == 0;
}

const char *fuzzy_cfg_check(const FuzzyCfg *c)
{
    static char msg[96];
    if (!lut_size_ok(c->lut_size))
        return "fuzzy_pid.lut_size: must be 12 k + 1 (13, 25, ..., 121, ..., 1201)";
    for (int o = 0; o < FUZZY_NOUT; o++)
        for (int i = 0; i < FUZZY_NTERMS; i++)
            for (int j = 0; j < FUZZY_NTERMS; j++) {
                int t = c->rules[o][i][j];
                if (t < 0 || t >= FUZZY_NTERMS) {
                    snprintf(msg, sizeof msg, "fuzzy_pid.rules.%s[%s][%s]: term index %d is not 0..6",
                             output_names[o], fuzzy_term_names[i], fuzzy_term_names[j], t);
                    return msg;
                }
            }
    return NULL;
}

int fuzzy_term_index(const char *name)
{
    for (int i = 0; i < FUZZY_NTERMS; i++)
        if (strcasecmp(name, fuzzy_term_names[i]) == 0) return i;
    return -1;
}

const char *fuzzy_term_name(int i)
{
    return i >= 0 && i < FUZZY_NTERMS ? fuzzy_term_names[i] : NULL;
}

const char *fuzzy_axis_name(int axis)
{
    return axis >= 0 && axis < FUZZY_NAXES ? axis_names[axis] : NULL;
}

const char *fuzzy_output_name(int out)
{
    return out >= 0 && out < FUZZY_NOUT ? output_names[out] : NULL;
}

/* Written as (k - 3) * h so that ZE sits on exactly 0. */
static double term_centre(double range, int k)
{
    return (k - FUZZY_NTERMS / 2) * (range / 3);
}

double fuzzy_membership(double range, int term, double x)
{
    double h = range / 3;
    double m = 1 - fabs(x - term_centre(range, term)) / h;
    return m > 0 ? m : 0;
}

/* Clamps x to [-range, range], cuts that into n equal cells and returns the
 * cell k (0..n-1) and the position t in [0, 1] within it.  With n = NSEG the
 * cells run between term centres; with n = lut_size-1, between grid nodes. */
static void locate(double range, double x, int n, int *k, double *t)
{
    double u = (fmin(fmax(x, -range), range) + range) / (2 * range) * n;
    int i = (int)floor(u);
    if (i > n - 1) i = n - 1;
    if (i < 0) i = 0;
    *k = i;
    *t = u - i;
}

/* max(min(wa, 1-t), min(wb, t)): the output set between two centres. */
static double ramp_max(double wa, double wb, double t)
{
    return fmax(fmin(wa, 1 - t), fmin(wb, t));
}

/* Area A and first moment M (in t) of ramp_max over t in [0, 1].  The
 * breakpoints are where a ramp meets its clip level (1-wa, wb) or the two
 * pieces cross (wa, 1-wb, 1/2); between them the set is linear and Simpson's
 * rule is exact for both integrals. */
static void segment_integrals(double wa, double wb, double *A, double *M)
{
    double p[7] = {0, 1, 1 - wa, wb, wa, 1 - wb, 0.5};
    int n = 7;
    for (int i = 1; i < n; i++)       /* insertion sort of seven numbers */
        for (int j = i; j > 0 && p[j] < p[j - 1]; j--) {
            double s = p[j]; p[j] = p[j - 1]; p[j - 1] = s;
        }
    *A = *M = 0;
    for (int i = 0; i + 1 < n; i++) {
        double a = p[i], b = p[i + 1], m = 0.5 * (a + b), w = (b - a) / 6;
        if (w == 0) continue;                 /* coincident breakpoints */
        double ya = ramp_max(wa, wb, a), ym = ramp_max(wa, wb, m), yb = ramp_max(wa, wb, b);
        *A += w * (ya + 4 * ym + yb);
        *M += w * (a * ya + 4 * m * ym + b * yb);
    }
}

/* Centroid over [-range, range] of the union of the terms clipped at w[]. */
static double centroid(double range, const double w[FUZZY_NTERMS])
{
    double h = range / 3, area = 0, moment = 0;
    for (int k = 0; k < NSEG; k++) {
        double A, M;
        if (w[k] == 0 && w[k + 1] == 0) continue;   /* most stretches are empty */
        segment_integrals(w[k], w[k + 1], &A, &M);
        area += A;
        moment += term_centre(range, k) * A + h * M;
    }
    /* Clamped inputs always fire a rule; 0 (ZE) only guards the division. */
    return area > 0 ? moment / area : 0;
}

void fuzzy_infer(const FuzzyCfg *c, int axis, double e, double ec, double d[FUZZY_NOUT])
{
    const FuzzyAxisCfg *a = &c->axis[axis];
    int i, j;
    double te, tc;
    locate(a->e_range, e, NSEG, &i, &te);
    locate(a->ec_range, ec, NSEG, &j, &tc);
    const double me[2] = {1 - te, te}, mc[2] = {1 - tc, tc};
    for (int o = 0; o < FUZZY_NOUT; o++) {
        double w[FUZZY_NTERMS] = {0};
        for (int p = 0; p < 2; p++)
            for (int q = 0; q < 2; q++) {
                int term = c->rules[o][i + p][j + q];
                w[term] = fmax(w[term], fmin(me[p], mc[q]));
            }
        d[o] = centroid(a->out_range[o], w);
    }
}

/* The axes share the rule base and differ only in their ranges: each
 * term's centre and half-width are a fixed fraction of its range, so the
 * inference is one surface of the inputs over their ranges, scaled by the
 * output's range.  The table keeps that surface once, on the unit square,
 * and each axis's ranges beside it.  A node is inferred the first time a
 * cell of it is evaluated (NaN until then: the inference never gives NaN):
 * a run visits a small part of the square, and building all of it was a
 * fifth of a 5 s run's time. */
struct FuzzyLut {
    int n;                                       /* grid points per input */
    FuzzyCfg unit;                               /* the rules, axis 0's ranges all 1 */
    double e_range[FUZZY_NAXES], ec_range[FUZZY_NAXES];
    double out_range[FUZZY_NAXES][FUZZY_NOUT];
    double v[];      /* [output][e node][ec node], all ranges 1 */
};

/* Offset of node (i, j) of output o in v[]. */
static size_t lut_index(int n, int o, int i, int j)
{
    return ((size_t)o * (size_t)n + (size_t)i) * (size_t)n + (size_t)j;
}

/* Infers node (i, j) if it is not yet known. */
static void lut_node(FuzzyLut *t, int i, int j)
{
    const int n = t->n;
    if (!isnan(t->v[lut_index(n, 0, i, j)])) return;
    double d[FUZZY_NOUT];
    fuzzy_infer(&t->unit, 0, -1 + 2.0 * i / (n - 1), -1 + 2.0 * j / (n - 1), d);
    for (int o = 0; o < FUZZY_NOUT; o++) t->v[lut_index(n, o, i, j)] = d[o];
}

FuzzyLut *fuzzy_lut_new(const FuzzyCfg *c)
{
    int n = c->lut_size;
    if (!lut_size_ok(n)) return NULL;
    size_t cells = (size_t)FUZZY_NOUT * (size_t)n * (size_t)n;
    FuzzyLut *t = malloc(sizeof *t + cells * sizeof(double));
    if (!t) return NULL;
    t->n = n;
    t->unit = *c;
    t->unit.axis[0] = (FuzzyAxisCfg){ .e_range = 1, .ec_range = 1, .out_range = { 1, 1, 1 } };
    for (int ax = 0; ax < FUZZY_NAXES; ax++) {
        t->e_range[ax] = c->axis[ax].e_range;
        t->ec_range[ax] = c->axis[ax].ec_range;
        for (int o = 0; o < FUZZY_NOUT; o++) t->out_range[ax][o] = c->axis[ax].out_range[o];
    }
    for (size_t k = 0; k < cells; k++) t->v[k] = NAN;
    return t;
}

void fuzzy_lut_free(FuzzyLut *t)
{
    free(t);
}

/* One sub-cell of the grid, corners g00 (i, j), g10 (i+1, j), g01, g11, at
 * (u, v) in [0, 1]^2.  On a diagonal sub-cell the surface has its kink along
 * that diagonal: interpolate linearly on the two triangles it makes, so the
 * kink is kept.  Elsewhere the surface is smooth and bilinear is used; both
 * reduce to the same linear blend on the edges, so the result is continuous. */
static double cell_interp(double g00, double g10, double g01, double g11,
                          double u, double v, int diag)
{
    switch (diag) {
    case 1:     /* kink along u = v */
        return u >= v ? g00 + u * (g10 - g00) + v * (g11 - g10)
                      : g00 + v * (g01 - g00) + u * (g11 - g01);
    case -1:    /* kink along u + v = 1 */
        return u + v <= 1 ? g00 + u * (g10 - g00) + v * (g01 - g00)
                          : g11 + (1 - u) * (g01 - g11) + (1 - v) * (g10 - g11);
    default:
        return (1 - u) * ((1 - v) * g00 + v * g01) + u * ((1 - v) * g10 + v * g11);
    }
}

void fuzzy_lut_eval(FuzzyLut *t, int axis, double e, double ec, double d[FUZZY_NOUT])
{
    int n = t->n, m = (n - 1) / NSEG, i, j;
    double u, v;
    locate(t->e_range[axis], e, n - 1, &i, &u);
    locate(t->ec_range[axis], ec, n - 1, &j, &v);
    lut_node(t, i, j), lut_node(t, i + 1, j), lut_node(t, i, j + 1), lut_node(t, i + 1, j + 1);
    int a = i % m, b = j % m;
    int diag = a == b ? 1 : a + b == m - 1 ? -1 : 0;   /* m even: never both */
    for (int o = 0; o < FUZZY_NOUT; o++) {
        const double *g = t->v + lut_index(n, o, i, j);
        d[o] = t->out_range[axis][o] * cell_interp(g[0], g[n], g[1], g[n + 1], u, v, diag);
    }
}

/* ---- FLL export ---------------------------------------------------------- */

/* "e" for a one-axis engine, "e_heave" when all axes share one. */
static void var_name(char *buf, size_t len, const char *base, int axis, int suffixed)
{
    snprintf(buf, len, "%s%s%s", base, suffixed ? "_" : "", suffixed ? axis_names[axis] : "");
}

static void write_terms(double range, FILE *f)
{
    double h = range / 3;
    for (int k = 0; k < FUZZY_NTERMS; k++) {
        double m = term_centre(range, k);
        fprintf(f, "  term: %s Triangle %.12g %.12g %.12g\n", fuzzy_term_names[k], m - h, m, m + h);
    }
}

static void write_input(const char *name, double range, FILE *f)
{
    fprintf(f, "InputVariable: %s\n  enabled: true\n  range: %.12g %.12g\n"
               "  lock-range: true\n", name, -range, range);
    write_terms(range, f);
}

static void write_output(const char *name, double range, FILE *f)
{
    fprintf(f, "OutputVariable: %s\n  enabled: true\n  range: %.12g %.12g\n"
               "  lock-range: false\n  aggregation: Maximum\n  defuzzifier: Centroid %d\n"
               "  default: nan\n  lock-previous: false\n", name, -range, range,
            FUZZY_FLL_RESOLUTION);
    write_terms(range, f);
}

static void write_variables(const FuzzyCfg *c, int axis, int suffixed, FILE *f)
{
    char name[32];
    var_name(name, sizeof name, "e", axis, suffixed);
    write_input(name, c->axis[axis].e_range, f);
    var_name(name, sizeof name, "ec", axis, suffixed);
    write_input(name, c->axis[axis].ec_range, f);
    for (int o = 0; o < FUZZY_NOUT; o++) {
        var_name(name, sizeof name, output_names[o], axis, suffixed);
        write_output(name, c->axis[axis].out_range[o], f);
    }
}

/* One rule per (e, ec) cell, with the three outputs as joint consequents. */
static void write_rules(const FuzzyCfg *c, int axis, int suffixed, FILE *f)
{
    char e[32], ec[32], out[FUZZY_NOUT][32];
    var_name(e, sizeof e, "e", axis, suffixed);
    var_name(ec, sizeof ec, "ec", axis, suffixed);
    for (int o = 0; o < FUZZY_NOUT; o++)
        var_name(out[o], sizeof out[o], output_names[o], axis, suffixed);
    fprintf(f, "RuleBlock: %s\n  enabled: true\n  conjunction: Minimum\n"
               "  disjunction: Maximum\n  implication: Minimum\n  activation: General\n",
            axis_names[axis]);
    for (int i = 0; i < FUZZY_NTERMS; i++)
        for (int j = 0; j < FUZZY_NTERMS; j++) {
            fprintf(f, "  rule: if %s is %s and %s is %s then", e, fuzzy_term_names[i], ec, fuzzy_term_names[j]);
            for (int o = 0; o < FUZZY_NOUT; o++)
                fprintf(f, "%s %s is %s", o ? " and" : "", out[o], fuzzy_term_names[c->rules[o][i][j]]);
            fputc('\n', f);
        }
}

/* Axes first..last; all variables come before the rule blocks because
 * fuzzylite resolves the names in a rule as it reads it. */
static int write_engine(const FuzzyCfg *c, int first, int last, FILE *f)
{
    int suffixed = first != last;
    if (suffixed) fprintf(f, "Engine: cablab_fuzzy_pid\n");
    else fprintf(f, "Engine: cablab_fuzzy_pid_%s\n", axis_names[first]);
    fprintf(f, "# cablab fuzzy PID gain scheduler (exported; edit the scenario, not this file)\n");
    for (int ax = first; ax <= last; ax++) write_variables(c, ax, suffixed, f);
    for (int ax = first; ax <= last; ax++) write_rules(c, ax, suffixed, f);
    return ferror(f) ? -1 : 0;
}

int fuzzy_export_fll(const FuzzyCfg *c, int axis, FILE *f)
{
    return write_engine(c, axis, axis, f);
}

int fuzzy_export_fll_all(const FuzzyCfg *c, FILE *f)
{
    return write_engine(c, 0, FUZZY_NAXES - 1, f);
}

