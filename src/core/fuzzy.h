/*
 * fuzzy.h -- the Mamdani inference engine behind the fuzzy PID controller.
 *
 * Per axis (heave, pitch, roll) one two-input, three-output Mamdani system
 * maps the error e and its rate ec to the gain increments dKp, dKi, dKd
 * (paper section 3.3).  Every variable has seven triangular
 * terms NB NM NS ZE PS PM PB evenly spaced over its range [-R, R]: centres
 * -R, -2R/3, ..., R, each triangle reaching its neighbours' centres, so NB
 * and PB stick out of the range by half.  Inputs are clamped to their
 * ranges; AND and implication are min, aggregation is max, and the output is
 * the centroid of the aggregated set over the output range, integrated
 * exactly (the set is piecewise linear).  The parts of NB and PB outside the
 * output range do not count, as in fuzzylite.
 *
 * Direct inference is cheap but not free; the controller normally reads a
 * precomputed grid (FuzzyLut) with bilinear interpolation instead, the
 * paper's "Mamdani LUT".  The PID loop itself lives elsewhere.
 */
#ifndef CABLAB_FUZZY_H
#define CABLAB_FUZZY_H

#include <stdio.h>

#include "fields.h"

enum {
    FUZZY_NTERMS = 7,   /* NB NM NS ZE PS PM PB, in this order: index 0..6 */
    FUZZY_NAXES = 3,    /* heave, pitch, roll */
    FUZZY_NOUT = 3      /* dKp, dKi, dKd */
};

enum { FUZZY_HEAVE, FUZZY_PITCH, FUZZY_ROLL };
enum { FUZZY_DKP, FUZZY_DKI, FUZZY_DKD };

/* Half-widths R of the ranges [-R, R] of one axis's variables. */
typedef struct FuzzyAxisCfg {
    double e_range, ec_range;
    double out_range[FUZZY_NOUT];       /* dKp, dKi, dKd */
} FuzzyAxisCfg;

typedef struct FuzzyCfg {
    FuzzyAxisCfg axis[FUZZY_NAXES];
    /* rules[o][i][j]: IF e is term i AND ec is term j THEN output o is this
     * term (0..6).  All three axes share the rule base. */
    signed char rules[FUZZY_NOUT][FUZZY_NTERMS][FUZZY_NTERMS];
    int lut_size;                       /* LUT grid points per input: 12 k + 1 */
    int use_lut;                        /* 1: LUT (default), 0: direct inference */
} FuzzyCfg;

/* The study's ranges, paper Table 6 for dKp, the classic tables for dKi and dKd,
 * LUT on at lut_size 121. */
void fuzzy_cfg_default(FuzzyCfg *c);

/* Checks what the field ranges cannot (the rule entries, lut_size = 12 k + 1);
 * returns NULL or a message naming the offending entry (a static buffer,
 * valid until the next call). */
const char *fuzzy_cfg_check(const FuzzyCfg *c);

/* "NB".."PB" (any case) -> 0..6; -1 for anything else. */
int fuzzy_term_index(const char *name);
/* 0..6 -> "NB".."PB"; NULL out of range. */
const char *fuzzy_term_name(int i);
/* 0..2 -> "heave", "pitch", "roll"; and "dKp", "dKi", "dKd". */
const char *fuzzy_axis_name(int axis);
const char *fuzzy_output_name(int out);

/* Membership of x in term `term` of a variable with range [-range, range]
 * (not clamped: the outer halves of NB and PB are there). */
double fuzzy_membership(double range, int term, double x);

/* Direct inference for one axis: d = {dKp, dKi, dKd}.  e and ec are clamped
 * to their ranges; they must not be NaN. */
void fuzzy_infer(const FuzzyCfg *c, int axis, double e, double ec, double d[FUZZY_NOUT]);

/* The inference of all axes and outputs sampled on a lut_size x lut_size
 * grid spanning each axis's input ranges (grid ends on the range ends),
 * each node inferred the first time an evaluation needs it.
 *
 * The min in the rules gives the inference surface creases along the lines
 * where two memberships are equal: the diagonals of each term cell (between
 * neighbouring centres of e and ec) and its midlines.  lut_size = 12 k + 1
 * puts the midlines on grid lines and the diagonals through grid nodes; the
 * sub-cells a diagonal crosses are interpolated linearly on the two
 * triangles it cuts, the others bilinearly.  That halves plain bilinear's
 * worst error and makes it shrink with the square of the grid step.  Worst
 * error, as a fraction of the output range (the default rule base): 11% at
 * 37, 6.2% at 61, 2.3% at 121 (default), 0.7% at 241; RMS over the input
 * square 0.44%, 0.17%, 0.045%, 0.011%.  The worst spots are the corners of
 * the input square, where a half term outweighs a few weakly fired ones. */
typedef struct FuzzyLut FuzzyLut;

/* NULL if out of memory or lut_size is not 12 k + 1 in 13..1201. */
FuzzyLut *fuzzy_lut_new(const FuzzyCfg *c);
void fuzzy_lut_free(FuzzyLut *t);              /* NULL is fine */
/* Interpolates in the grid, inferring the cell's nodes not yet known (so
 * the table is not shared between threads); inputs clamped as in
 * fuzzy_infer. */
void fuzzy_lut_eval(FuzzyLut *t, int axis, double e, double ec, double d[FUZZY_NOUT]);

/* Resolution written into the exported Centroid defuzzifier.  fuzzylite
 * integrates with the midpoint rule at this many points, so its answers
 * differ from the exact centroid by a small fraction of the output range
 * (see tests/test_fuzzylite.c for the measured size). */
#define FUZZY_FLL_RESOLUTION 1000

/* One axis as a fuzzylite 6 FLL engine: inputs e, ec; outputs dKp, dKi,
 * dKd; one rule block of 49 rules.  Inputs have lock-range on, which is
 * fuzzylite's clamping.  Returns 0, or -1 on a write error. */
int fuzzy_export_fll(const FuzzyCfg *c, int axis, FILE *f);
/* All axes as one engine: inputs e_heave, ec_heave, e_pitch, ..., outputs
 * dKp_heave, dKi_heave, dKd_heave, dKp_pitch, ..., one rule block per axis
 * (named after it).  Returns 0, or -1 on a write error. */
int fuzzy_export_fll_all(const FuzzyCfg *c, FILE *f);

/* Accepted half-widths of the variable ranges: positive so that the
 * triangles are not degenerate; the bounds only catch typing errors. */
#define FUZZY_RANGE_MIN 1e-9
#define FUZZY_RANGE_MAX 1e9
/* LUT grid sizes: (n - 1) must be a multiple of 2 (FUZZY_NTERMS - 1), so
 * that term centres and the midlines between them, where the inference
 * surface has kinks, fall on grid lines (see fuzzy_lut_eval).  The largest
 * grid holds 9 tables of n*n doubles, about 26 MB. */
#define FUZZY_LUT_STEP (2 * (FUZZY_NTERMS - 1))
#define FUZZY_LUT_MIN (FUZZY_LUT_STEP + 1)
#define FUZZY_LUT_MAX (100 * FUZZY_LUT_STEP + 1)

/* "NB" .. "PB" and a NULL: the choices of a rule table field. */
extern const char *const fuzzy_term_names[];

/* The fuzzy system's settings as Field rows of a struct T that holds its
 * FuzzyCfg at member `base` (FUZZY_FIELDS(FuzzyPidCfg, fuzzy.)): the
 * ranges of each axis, the three rule tables, the LUT.  One list, for
 * whichever struct embeds the system. */
#define FUZZY_RANGES(name, T, base, k) \
    { name, FIELD_VEC, offsetof(T, base axis[k]), 2 + FUZZY_NOUT, FUZZY_RANGE_MIN, FUZZY_RANGE_MAX, NULL, "", \
      "half-ranges R of e, ec, dKp, dKi, dKd" }
#define FUZZY_RULES(name, T, base, out) \
    { name, FIELD_ENUMS, offsetof(T, base rules[out]), FUZZY_NTERMS * FUZZY_NTERMS, 0, 0, fuzzy_term_names, "", \
      "7x7 rule table, rows e NB..PB, columns ec NB..PB" }
#define FUZZY_FIELDS(T, base)                                                                                  \
    FUZZY_RANGES("ranges_heave", T, base, FUZZY_HEAVE), FUZZY_RANGES("ranges_pitch", T, base, FUZZY_PITCH),     \
    FUZZY_RANGES("ranges_roll", T, base, FUZZY_ROLL), FUZZY_RULES("rules_kp", T, base, FUZZY_DKP),              \
    FUZZY_RULES("rules_ki", T, base, FUZZY_DKI), FUZZY_RULES("rules_kd", T, base, FUZZY_DKD),                   \
    { "lut_size", FIELD_INT, offsetof(T, base lut_size), 1, FUZZY_LUT_MIN, FUZZY_LUT_MAX, NULL, "",             \
      "LUT grid points per input, 12 k + 1" },                                                                  \
    { "use_lut", FIELD_BOOL, offsetof(T, base use_lut), 1, 0, 1, NULL, "",                                      \
      "read the precomputed table instead of inferring at every step" }

#endif
