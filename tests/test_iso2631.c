/* test_iso2631.c -- ISO 2631-1 weightings and the band-pass: analog gains
 * against an independent complex evaluation and the standard's table, the
 * digital designs against the analog, and a streamed sine against the
 * digital response. */
#include "filter.h"
#include "iso2631.h"
#include "testutil.h"

#include <complex.h>
#include <math.h>
#include <string.h>
#include <stdio.h>

/* The standard's formulas written out as printed (normalised "1 + ..."
 * factors, explicit (f5/f6)^2), in complex arithmetic: an independent
 * reading of the definition. */
static double ref_gain(int wk, double f)
{
    double complex s = 2.0 * M_PI * f * I;
    double w1 = 2 * M_PI * 0.4, w2 = 2 * M_PI * 100.0, q1 = 1.0 / sqrt(2.0);
    double w3 = 2 * M_PI * (wk ? 12.5 : 1.0), w4 = w3, q4 = 0.63;
    double w5 = 2 * M_PI * 2.37, w6 = 2 * M_PI * 3.35, q5 = 0.91, q6 = 0.91;
    double complex hh = 1.0 / (1.0 + w1 / (q1 * s) + w1 * w1 / (s * s));
    double complex hl = 1.0 / (1.0 + s / (q1 * w2) + s * s / (w2 * w2));
    double complex ht = (1.0 + s / w3) / (1.0 + s / (w4 * q4) + s * s / (w4 * w4));
    double complex hs = (1.0 + s / (w5 * q5) + s * s / (w5 * w5)) /
                        (1.0 + s / (w6 * q6) + s * s / (w6 * w6)) * pow(w5 / w6, 2);
    return cabs(hh * hl * ht * (wk ? hs : 1.0));
}

/* Steady-state amplitude of a unit sine at f streamed through filt: the RMS
 * over whole periods after a long run-in, times sqrt 2. */
static double streamed_amplitude(Filter *filt, double f, double fs)
{
    const double run_in_s = 10.0, measure_s = 10.0;
    long n0 = lround(run_in_s * fs), n1 = n0 + lround(measure_s * fs);
    double sq = 0.0;
    filter_reset(filt);
    for (long k = 0; k < n1; k++) {
        double y = filter_run(filt, sin(2.0 * M_PI * f * (double)k / fs));
        if (k >= n0) sq += y * y;
    }
    return sqrt(2.0 * sq / (double)(n1 - n0));
}

/* Largest |digital/analog - 1| over log-spaced frequencies in [lo, hi]. */
static double worst_digital_error(const Filter *filt, IsoWeighting w, double fs,
                                  double lo, double hi)
{
    const int points = 200;
    double worst = 0.0;
    for (int i = 0; i <= points; i++) {
        double f = lo * pow(hi / lo, (double)i / points);
        worst = fmax(worst, fabs(filter_gain(filt, f, fs) / iso_weighting_analog_gain(w, f) - 1.0));
    }
    return worst;
}

int main(void)
{
    static const double freqs[] = {0.5, 1, 2, 4, 5, 8, 16, 31.5};
    char what[80];
    Filter wk, we, bp;

    printf("analog gains against the complex evaluation of the definition\n");
    for (size_t i = 0; i < sizeof freqs / sizeof freqs[0]; i++) {
        snprintf(what, sizeof what, "Wk %.1f Hz", freqs[i]);
        CHECK_REL(iso_weighting_analog_gain(ISO_WK, freqs[i]), ref_gain(1, freqs[i]), 1e-9, what);
        snprintf(what, sizeof what, "We %.1f Hz", freqs[i]);
        CHECK_REL(iso_weighting_analog_gain(ISO_WE, freqs[i]), ref_gain(0, freqs[i]), 1e-9, what);
    }

    printf("Wk against the factors tabulated in ISO 2631-1 (rounded to 3 digits)\n");
    static const double wk_tab[][2] = {{1.0, 0.482}, {2.0, 0.531}, {4.0, 0.967}, {6.3, 1.054},
                                       {8.0, 1.036}, {16.0, 0.768}, {31.5, 0.405}};
    for (size_t i = 0; i < sizeof wk_tab / sizeof wk_tab[0]; i++) {
        snprintf(what, sizeof what, "Wk table %.1f Hz", wk_tab[i][0]);
        CHECK_REL(iso_weighting_analog_gain(ISO_WK, wk_tab[i][0]), wk_tab[i][1], 0.01, what);
    }
    printf("We is about 1 near 1 Hz and falls like 1/f above\n");
    CHECK_NEAR(iso_weighting_analog_gain(ISO_WE, 0.8), 1.0, 0.15, "We 0.8 Hz");
    CHECK_REL(iso_weighting_analog_gain(ISO_WE, 8.0) / iso_weighting_analog_gain(ISO_WE, 16.0),
              2.0, 0.05, "We(8)/We(16)");

    printf("digital designs at 1000 Hz within 2%% of analog over 0.5-30 Hz\n");
    CHECK(iso_weighting_design(&wk, ISO_WK, 1000.0) == 0 && wk.n == 4, "Wk: 4 sections");
    CHECK(iso_weighting_design(&we, ISO_WE, 1000.0) == 0 && we.n == 3, "We: 3 sections");
    CHECK_NEAR(worst_digital_error(&wk, ISO_WK, 1000.0, 0.5, 30.0), 0.0, 0.02, "Wk worst error");
    CHECK_NEAR(worst_digital_error(&we, ISO_WE, 1000.0, 0.5, 30.0), 0.0, 0.02, "We worst error");

    printf("at 200 Hz the 100 Hz band limit is dropped; the rest still fits\n");
    CHECK(iso_weighting_design(&wk, ISO_WK, 200.0) == 0 && wk.n == 3, "Wk at 200 Hz: 3 sections");
    CHECK(isfinite(filter_gain(&wk, 10.0, 200.0)), "finite response");
    CHECK_NEAR(worst_digital_error(&wk, ISO_WK, 200.0, 0.5, 10.0), 0.0, 0.02,
               "Wk at 200 Hz, worst error 0.5-10 Hz");
    CHECK(iso_weighting_design(&wk, ISO_WK, 20.0) == -1, "Wk refused at 20 Hz (12.5 Hz corner)");
    CHECK(iso_weighting_design(&we, ISO_WE, 0.0) == -1, "fs 0 refused");

    printf("streamed sine amplitude equals filter_gain\n");
    iso_weighting_design(&wk, ISO_WK, 1000.0);
    iso_weighting_design(&we, ISO_WE, 1000.0);
    static const double sine_f[] = {1.0, 6.0, 20.0};
    for (size_t i = 0; i < sizeof sine_f / sizeof sine_f[0]; i++) {
        snprintf(what, sizeof what, "Wk streamed %.0f Hz", sine_f[i]);
        CHECK_REL(streamed_amplitude(&wk, sine_f[i], 1000.0), filter_gain(&wk, sine_f[i], 1000.0),
                  5e-4, what);
        snprintf(what, sizeof what, "We streamed %.0f Hz", sine_f[i]);
        CHECK_REL(streamed_amplitude(&we, sine_f[i], 1000.0), filter_gain(&we, sine_f[i], 1000.0),
                  5e-4, what);
    }

    printf("the state-space form computes what filter_run does\n");
    for (int w = 0; w < 2; w++) {
        Filter f;
        double A[FILTER_MAX_STATES * FILTER_MAX_STATES], B[FILTER_MAX_STATES], C[FILTER_MAX_STATES], D;
        double st[FILTER_MAX_STATES] = { 0 }, nx[FILTER_MAX_STATES], worst = 0, peak = 0;
        iso_weighting_design(&f, w ? ISO_WE : ISO_WK, 1000.0);
        int n = filter_state_space(&f, A, B, C, &D);
        CHECK(n == 2 * f.n, "%s: %d states", w ? "We" : "Wk", n);
        unsigned seed = 7;
        for (int k = 0; k < 3000; k++) {
            seed = seed * 1103515245u + 12345u;
            double x = (double)(seed >> 8) / (double)(1u << 24) - 0.5, y = D * x;
            for (int i = 0; i < n; i++) y += C[i] * st[i];
            for (int i = 0; i < n; i++) {
                nx[i] = B[i] * x;
                for (int j = 0; j < n; j++) nx[i] += A[i * n + j] * st[j];
            }
            memcpy(st, nx, sizeof st);
            double ref = filter_run(&f, x);
            worst = fmax(worst, fabs(y - ref));
            peak = fmax(peak, fabs(ref));
        }
        snprintf(what, sizeof what, "%s: state space against filter_run, 3000 samples", w ? "We" : "Wk");
        CHECK_NEAR(worst, 0.0, 1e-10 * peak, what);   /* rounding, against O(peak) for a wrong term */
    }

    printf("Butterworth band-pass 0.5-15 Hz at 1000 Hz\n");
    CHECK(filter_butter_bandpass(&bp, 0.5, 15.0, 1000.0) == 0 && bp.n == 2, "designed, 2 sections");
    CHECK_REL(filter_gain(&bp, 0.5, 1000.0), M_SQRT1_2, 0.02, "gain at 0.5 Hz");
    CHECK_REL(filter_gain(&bp, 15.0, 1000.0), M_SQRT1_2, 0.02, "gain at 15 Hz");
    CHECK_REL(filter_gain(&bp, sqrt(0.5 * 15.0), 1000.0), 1.0, 1e-3, "gain at the centre");
    /* a second-order prototype falls 40 dB/decade: ~(15/150)^2 a decade out */
    CHECK(filter_gain(&bp, 150.0, 1000.0) < 0.012, "gain at 150 Hz %.4g < 0.012",
          filter_gain(&bp, 150.0, 1000.0));
    CHECK(filter_gain(&bp, 0.05, 1000.0) < 0.012, "gain at 0.05 Hz %.4g < 0.012",
          filter_gain(&bp, 0.05, 1000.0));
    CHECK_REL(streamed_amplitude(&bp, 3.0, 1000.0), filter_gain(&bp, 3.0, 1000.0), 5e-4,
              "band-pass streamed 3 Hz");
    CHECK(filter_butter_bandpass(&bp, 15.0, 0.5, 1000.0) == -1, "reversed edges refused");
    CHECK(filter_butter_bandpass(&bp, 0.5, 600.0, 1000.0) == -1, "edge above Nyquist refused");
    return tu_done("test_iso2631");
}
