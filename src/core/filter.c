/*
 * filter.c -- biquad cascades: design by the bilinear transform, streaming
 * evaluation, and the digital frequency response.
 *
 * Sections run in transposed direct form II, which needs two state words
 * and keeps round-off small for the low corners (0.4 Hz at 1 kHz) that the
 * weightings need.  The response is evaluated with real cosines and sines
 * so that callers need no complex arithmetic.
 */
#include "filter.h"

#include <complex.h>
#include <gsl/gsl_complex.h>
#include <gsl/gsl_complex_math.h>
#include <math.h>
#include <string.h>

/* Angle of the upper pole of the second-order Butterworth low-pass
 * prototype, s^2 + sqrt(2) s + 1: exp(j 3 pi / 4). */
#define BUTTER2_POLE_ANGLE (0.75 * M_PI)

double filter_prewarp(double f_hz, double fs)
{
    return 2.0 * fs * tan(M_PI * f_hz / fs);
}

double complex filter_analog_response(const FilterAnalog *sec, double f_hz)
{
    double w = 2.0 * M_PI * f_hz;
    /* p(jw) = (p2 - p0 w^2) + j p1 w for p(s) = p0 s^2 + p1 s + p2 */
    double complex num = (sec->b[2] - sec->b[0] * w * w) + I * sec->b[1] * w;
    double complex den = (sec->a[2] - sec->a[0] * w * w) + I * sec->a[1] * w;
    return num / den;
}

int filter_add_analog(Filter *f, const FilterAnalog *sec, double fs)
{
    if (f->n >= FILTER_MAX_SECTIONS) return -1;
    /* s = K (1 - z^-1) / (1 + z^-1); multiplying through by (1 + z^-1)^2
     * turns p(s) into p(K) + 2 (p2 - p0 K^2) z^-1 + p(-K) z^-2. */
    double k = 2.0 * fs, k2 = k * k;
    const double *b = sec->b, *a = sec->a;
    double d0 = a[0] * k2 + a[1] * k + a[2];
    if (d0 == 0.0) return -1;
    Biquad *q = &f->s[f->n++];
    q->b0 = (b[0] * k2 + b[1] * k + b[2]) / d0;
    q->b1 = 2.0 * (b[2] - b[0] * k2) / d0;
    q->b2 = (b[0] * k2 - b[1] * k + b[2]) / d0;
    q->a1 = 2.0 * (a[2] - a[0] * k2) / d0;
    q->a2 = (a[0] * k2 - a[1] * k + a[2]) / d0;
    q->z1 = q->z2 = 0.0;
    return 0;
}

int filter_butter_bandpass(Filter *f, double f_lo, double f_hi, double fs)
{
    if (!(f_lo > 0.0 && f_lo < f_hi && f_hi < fs / 2.0)) return -1;
    double wl = filter_prewarp(f_lo, fs), wh = filter_prewarp(f_hi, fs);
    double bw = wh - wl, w0sq = wl * wh;
    /* The low-pass to band-pass map p = (s^2 + w0^2) / (bw s) sends each
     * prototype pole p to the two roots of s^2 - p bw s + w0^2 = 0.  The
     * conjugate prototype pole gives the conjugate roots, so each root of
     * the upper pole is one real pole pair, i.e. one section bw s / (...);
     * the two numerators together give the band-pass's bw^2 s^2. */
    gsl_complex pb = gsl_complex_polar(bw, BUTTER2_POLE_ANGLE);
    gsl_complex d = gsl_complex_sqrt(
        gsl_complex_sub_real(gsl_complex_mul(pb, pb), 4.0 * w0sq));
    gsl_complex root[2] = {
        gsl_complex_mul_real(gsl_complex_add(pb, d), 0.5),
        gsl_complex_mul_real(gsl_complex_sub(pb, d), 0.5),
    };
    f->n = 0;
    for (int i = 0; i < 2; i++) {
        FilterAnalog sec = {{0.0, bw, 0.0},
                            {1.0, -2.0 * GSL_REAL(root[i]), gsl_complex_abs2(root[i])}};
        if (filter_add_analog(f, &sec, fs) != 0) return -1;
    }
    return 0;
}

int filter_butter_highpass4(Filter *f, double fc, double fs)
{
    if (!(fc > 0.0 && fc < fs / 2.0)) return -1;
    double w = filter_prewarp(fc, fs);
    /* the fourth-order Butterworth's pole pairs lie at pi/8 and 3 pi/8 from
     * the negative real axis: damping terms 2 cos(pi/8) and 2 cos(3 pi/8) */
    const double two_cos[2] = { 2.0 * cos(M_PI / 8.0), 2.0 * cos(3.0 * M_PI / 8.0) };
    f->n = 0;
    for (int i = 0; i < 2; i++) {
        FilterAnalog sec = {{1.0, 0.0, 0.0}, {1.0, two_cos[i] * w, w * w}};
        if (filter_add_analog(f, &sec, fs) != 0) return -1;
    }
    return 0;
}

void filter_reset(Filter *f)
{
    for (int i = 0; i < f->n; i++) f->s[i].z1 = f->s[i].z2 = 0.0;
}

double filter_run(Filter *f, double x)
{
    for (int i = 0; i < f->n; i++) {
        Biquad *q = &f->s[i];
        double y = q->b0 * x + q->z1;
        q->z1 = q->b1 * x - q->a1 * y + q->z2;
        q->z2 = q->b2 * x - q->a2 * y;
        x = y;
    }
    return x;
}

int filter_state_space(const Filter *f, double *A, double *B, double *C, double *D)
{
    const int n = 2 * f->n;
    /* the signal entering section i, as c . s + d x */
    double c[FILTER_MAX_STATES] = { 0 }, d = 1;
    memset(A, 0, (size_t)n * (size_t)n * sizeof *A);
    for (int i = 0; i < f->n; i++) {
        const Biquad *q = &f->s[i];
        const int j = 2 * i;
        double g1 = q->b1 - q->a1 * q->b0, g2 = q->b2 - q->a2 * q->b0;
        /* y = b0 in + z1;  z1+ = b1 in - a1 y + z2;  z2+ = b2 in - a2 y */
        for (int k = 0; k < n; k++) A[j * n + k] = g1 * c[k], A[(j + 1) * n + k] = g2 * c[k];
        A[j * n + j] -= q->a1;
        A[j * n + j + 1] += 1;
        A[(j + 1) * n + j] -= q->a2;
        B[j] = g1 * d, B[j + 1] = g2 * d;
        for (int k = 0; k < n; k++) c[k] *= q->b0;
        c[j] += 1;
        d *= q->b0;
    }
    memcpy(C, c, (size_t)n * sizeof *C);
    *D = d;
    return n;
}

double filter_gain(const Filter *f, double f_hz, double fs)
{
    double w = 2.0 * M_PI * f_hz / fs;
    double c1 = cos(w), s1 = sin(w), c2 = cos(2.0 * w), s2 = sin(2.0 * w);
    double g = 1.0;
    for (int i = 0; i < f->n; i++) {
        const Biquad *q = &f->s[i];
        /* p0 + p1 e^{-jw} + p2 e^{-2jw}: real part, minus the imaginary part */
        double nr = q->b0 + q->b1 * c1 + q->b2 * c2, ni = q->b1 * s1 + q->b2 * s2;
        double dr = 1.0 + q->a1 * c1 + q->a2 * c2, di = q->a1 * s1 + q->a2 * s2;
        g *= hypot(nr, ni) / hypot(dr, di);
    }
    return g;
}
