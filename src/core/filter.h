/*
 * filter.h -- streaming IIR filters as cascades of second-order sections.
 *
 * Every filter cablab needs (the ISO 2631-1 weightings, the validation
 * band-pass) is defined in the analog domain by a product of rational
 * factors of at most second order.  Each factor becomes one digital biquad
 * by the bilinear transform; the designer prewarps the factor's corner
 * frequencies so that they land exactly where the analog ones are.  A
 * cascade of biquads is numerically far better behaved than one high-order
 * polynomial, and running it costs a few multiply-adds per sample with no
 * allocation, so it can sit inside the 1 ms simulation step.
 */
#ifndef CABLAB_FILTER_H
#define CABLAB_FILTER_H

#include <complex.h>

/* Enough for the largest cascade in use: ISO Wk (band high-pass, band
 * low-pass, transition, upward step). */
#define FILTER_MAX_SECTIONS 4
#define FILTER_MAX_STATES (2 * FILTER_MAX_SECTIONS)

/* One digital section, transposed direct form II:
 * H(z) = (b0 + b1 z^-1 + b2 z^-2) / (1 + a1 z^-1 + a2 z^-2); z1, z2 are the
 * state. */
typedef struct Biquad {
    double b0, b1, b2, a1, a2, z1, z2;
} Biquad;

/* Sections run in order s[0] .. s[n-1]. */
typedef struct Filter {
    int n;
    Biquad s[FILTER_MAX_SECTIONS];
} Filter;

/* One analog section H(s) = (b[0] s^2 + b[1] s + b[2]) / (a[0] s^2 + a[1] s + a[2]),
 * s in rad/s.  First-order factors have b[0] = a[0] = 0. */
typedef struct FilterAnalog {
    double b[3], a[3];
} FilterAnalog;

/* The analog angular frequency (rad/s) that the bilinear transform
 * s = 2 fs (1 - z^-1) / (1 + z^-1) maps onto f_hz: 2 fs tan(pi f_hz / fs).
 * Designing with it puts a corner exactly at f_hz.  Needs 0 <= f_hz < fs/2. */
double filter_prewarp(double f_hz, double fs);

/* H(j 2 pi f_hz) of one analog section. */
double complex filter_analog_response(const FilterAnalog *sec, double f_hz);

/* Appends the bilinear transform of sec (at sample rate fs, no further
 * warping: put prewarped frequencies in sec) as a new section with zero
 * state.  Returns 0, or -1 if the cascade is full or sec cannot be realised
 * (its denominator vanishes at s = 2 fs, which maps to z = infinity). */
int filter_add_analog(Filter *f, const FilterAnalog *sec, double fs);

/* Second-order Butterworth band-pass between f_lo and f_hi (the -3 dB
 * edges, exact after prewarping), unity gain at the geometric centre.
 * "Second order" is the order of the low-pass prototype, as MATLAB's
 * butter(2, [lo hi]) reads it: the band-pass itself is of fourth order,
 * two sections, falling 40 dB/decade on either side.  Returns 0, or -1
 * unless 0 < f_lo < f_hi < fs/2. */
int filter_butter_bandpass(Filter *f, double f_lo, double f_hi, double fs);

/* Fourth-order Butterworth high-pass at fc (the -3 dB edge, exact after
 * prewarping): two sections, 80 dB/decade below fc.  Returns 0, or -1
 * unless 0 < fc < fs/2. */
int filter_butter_highpass4(Filter *f, double fc, double fs);

/* Clears the state of every section (the coefficients stay). */
void filter_reset(Filter *f);

/* Feeds one sample, returns one output sample. */
double filter_run(Filter *f, double x);

/* The cascade as one discrete state-space system
 *     s+ = A s + B x,    y = C s + D x,
 * its state the sections' (z1, z2) in order, so it computes what
 * filter_run does; a model that predicts the filter (the MPC's ISO 2631
 * cost) takes it.  A is n x n row-major (n <= FILTER_MAX_STATES), B and C
 * have n entries.  Returns n = 2 f->n. */
int filter_state_space(const Filter *f, double *A, double *B, double *C, double *D);

/* |H(e^{j 2 pi f_hz / fs})| of the whole cascade. */
double filter_gain(const Filter *f, double f_hz, double fs);

#endif
