/* test_metrics.c -- ride metrics from known signals: RMS, peak, weighted RMS,
 * VDV and crest factor of sines; settling excluded; bump-stop hits and
 * lift-offs counted as rising edges; tire load, clipping and timing
 * statistics; the reduction against passive. */
#include "filter.h"
#include "iso2631.h"
#include "metrics.h"
#include "testutil.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define DT 1e-3
#define FS (1.0 / DT)
#define TIRE_STATIC 20000.0

static double sine(double amp, double f, double t)
{
    return amp * sin(2.0 * M_PI * f * t);
}

static void quiet_sample(MetricsSample *s)
{
    memset(s, 0, sizeof *s);
    for (int i = 0; i < METRICS_NCORNERS; i++) s->tire_force[i] = s->tire_static[i] = TIRE_STATIC;
}

/* Everything but the weighting: the first second (settle) carries large
 * values and edges that must not show in the result. */
static void test_counted_quantities(void)
{
    const double settle = 1.0, end = 11.0;
    const long n_expect = 10000;
    Metrics m;
    MetricsResult r;
    MetricsSample s;
    printf("unweighted metrics, settling excluded, edges, tire load, clipping, timing\n");
    CHECK(metrics_init(&m, DT, settle) == 0, "init");
    metrics_result(&m, &r);
    CHECK(r.n == 0 && r.rms[0] == 0.0 && r.crest[0] == 0.0 && r.clip_mean_n == 0.0,
          "empty result is all zero, no NaN");

    double t = 0.0;   /* accumulated, as a simulation loop does */
    for (long k = 0; t < end - DT / 2; k++, t += DT) {
        quiet_sample(&s);
        if (t < settle) {
            s.cab_acc[0] = s.cab_acc[1] = s.cab_acc[2] = 50.0;
            s.mount_travel[1] = 0.1;
            s.n_clipped = 4;
            s.clip_excess = 1e4;
            s.step_time_s = 1.0;
            s.tire_force[0] = 2.0 * TIRE_STATIC;
        } else {
            s.cab_acc[0] = sine(2.0, 5.0, t);
            s.cab_acc[1] = sine(0.5, 2.0, t);
            s.mount_travel[1] = sine(0.01, 1.0, t);
            s.n_clipped = k % 4 == 0 ? 2 : 0;
            s.clip_excess = k % 4 == 0 ? 2 * 150.0 : 0.0;
            s.step_time_s = k == 5000 ? 80e-6 : 20e-6;
        }
        /* mount 0: one stay from inside settle across its end (no hit), two
         * later stays; mount 2: one stay.  Tire 1 lifts off across the
         * settle end only (no lift-off counted). */
        s.on_bumpstop[0] = (k >= 500 && k < 1200) || (k >= 3000 && k < 3100) ||
                           (k >= 5000 && k < 5050);
        s.on_bumpstop[2] = k >= 4000 && k < 4500;
        if (k >= 900 && k < 1100) s.tire_force[1] = 0.0;
        metrics_add(&m, t, &s);
    }
    metrics_result(&m, &r);
    CHECK(r.n == n_expect, "counted samples %ld == %ld", r.n, n_expect);
    CHECK_NEAR(r.duration, 10.0, 1e-9, "duration counted, s");
    CHECK_REL(r.rms[0], 2.0 / sqrt(2.0), 1e-6, "heave RMS = A/sqrt 2");
    CHECK_REL(r.peak[0], 2.0, 1e-6, "heave peak = A");
    CHECK_REL(r.rms[1], 0.5 / sqrt(2.0), 1e-6, "pitch RMS = A/sqrt 2");
    CHECK_NEAR(r.rms[2], 0.0, 1e-12, "roll RMS (no signal after settle)");
    CHECK_REL(r.mount_travel_rms_mm, 10.0 / sqrt(2.0) / 2.0, 1e-6, "mount travel RMS over 4, mm");
    CHECK_REL(r.mount_travel_max_mm, 10.0, 1e-3, "mount travel max, mm");
    CHECK(r.bumpstop_hits == 3, "bump-stop hits %d == 3", r.bumpstop_hits);
    CHECK(r.liftoffs == 0, "lift-off begun in settle not counted (%d)", r.liftoffs);
    /* only tire 1's first 100 counted samples (lifted, |F - Fs| = Fs) count;
     * tire 0's doubled load in settle does not */
    CHECK_REL(r.tire_load_rms, TIRE_STATIC * sqrt(100.0 / (4.0 * n_expect)), 1e-9,
              "tire load RMS");
    CHECK_REL(r.tire_load_ratio_max, 1.0, 1e-12, "tire load ratio max (lifted tire)");
    CHECK_REL(r.clip_fraction, 2.0 / 16.0, 1e-9, "clip fraction");
    CHECK_REL(r.clip_mean_n, 150.0, 1e-9, "mean excess of clipped requests, N");
    CHECK_REL(r.step_us_mean, 20.0 + 60.0 / n_expect, 1e-9, "step time mean, us");
    CHECK_REL(r.step_us_max, 80.0, 1e-9, "step time max, us");
}

/* Weighted RMS, VDV and crest factor of sines whose weights are known from
 * the designed filters; heave at 8 Hz (Wk ~1, We ~0.16) tells Wk from We.
 * A tire load swinging by 0.75 of static load rides along. */
static void test_weighted(void)
{
    const double settle = 5.0, end = 25.0, T = end - settle;
    static const double amp[METRICS_NAXES] = {1.5, 0.8, 0.8};
    static const double freq[METRICS_NAXES] = {8.0, 1.0, 16.0};
    static const IsoWeighting kind[METRICS_NAXES] = {ISO_WK, ISO_WE, ISO_WE};
    static const char *const axis[METRICS_NAXES] = {"heave", "pitch", "roll"};
    Metrics m;
    MetricsResult r;
    MetricsSample s;
    char what[80];
    printf("weighted RMS, VDV and crest factor of sines; tire load ratio\n");
    CHECK(metrics_init(&m, DT, settle) == 0, "init");
    for (long k = 0; k < lround(end * FS); k++) {
        double t = k * DT;
        quiet_sample(&s);
        for (int a = 0; a < METRICS_NAXES; a++) s.cab_acc[a] = sine(amp[a], freq[a], t);
        s.tire_force[0] = TIRE_STATIC + sine(0.75 * TIRE_STATIC, 3.0, t);
        metrics_add(&m, t, &s);
    }
    metrics_result(&m, &r);
    CHECK_REL(r.tire_load_ratio_max, 0.75, 1e-3, "tire load ratio max");
    CHECK_REL(r.tire_load_rms, 0.75 * TIRE_STATIC / sqrt(2.0) / 2.0, 1e-6,
              "tire load RMS, one tire of four swinging");
    CHECK(r.liftoffs == 0, "no lift-off");
    for (int a = 0; a < METRICS_NAXES; a++) {
        Filter w;
        iso_weighting_design(&w, kind[a], FS);
        double aw = amp[a] * filter_gain(&w, freq[a], FS);
        snprintf(what, sizeof what, "%s weighted RMS", axis[a]);
        CHECK_REL(r.wrms[a], aw / sqrt(2.0), 2e-3, what);
        snprintf(what, sizeof what, "%s weighted RMS vs analog weight", axis[a]);
        CHECK_REL(r.wrms[a], amp[a] * iso_weighting_analog_gain(kind[a], freq[a]) / sqrt(2.0),
                  0.02, what);
        snprintf(what, sizeof what, "%s VDV = (3/8 Aw^4 T)^(1/4)", axis[a]);
        CHECK_REL(r.vdv[a], pow(3.0 / 8.0 * pow(aw, 4) * T, 0.25), 2e-3, what);
        snprintf(what, sizeof what, "%s crest factor = sqrt 2", axis[a]);
        CHECK_REL(r.crest[a], sqrt(2.0), 5e-3, what);
    }
}

/* Lift-offs are rising edges per tire; a lifted tire's ratio is 1. */
static void test_liftoffs(void)
{
    Metrics m;
    MetricsResult r;
    MetricsSample s;
    printf("lift-offs as rising edges\n");
    CHECK(metrics_init(&m, DT, 0.0) == 0, "init, no settle");
    for (long k = 0; k < 1000; k++) {
        quiet_sample(&s);
        if ((k >= 100 && k < 110) || (k >= 200 && k < 220)) s.tire_force[3] = 0.0;
        if (k >= 300 && k < 350) s.tire_force[1] = 0.0;
        metrics_add(&m, k * DT, &s);
    }
    metrics_result(&m, &r);
    CHECK(r.n == 1000, "all counted with settle 0");
    CHECK(r.liftoffs == 3, "lift-offs %d == 3", r.liftoffs);
    CHECK_REL(r.tire_load_ratio_max, 1.0, 1e-12, "ratio max of a lifted tire");
    CHECK_REL(r.tire_load_rms, TIRE_STATIC * sqrt(80.0 / 4000.0), 1e-9, "tire load RMS");
}

int main(void)
{
    Metrics m;
    test_counted_quantities();
    test_weighted();
    test_liftoffs();
    printf("reductions and refusals\n");
    CHECK_NEAR(metrics_reduction_pct(8.0, 10.0), 20.0, 1e-12, "8 against 10 is 20 %");
    CHECK_NEAR(metrics_reduction_pct(12.0, 10.0), -20.0, 1e-12, "12 against 10 is -20 %");
    CHECK(isnan(metrics_reduction_pct(1.0, 0.0)), "passive 0 gives NaN");
    CHECK(metrics_init(&m, 0.0, 1.0) == -1, "dt 0 refused");
    CHECK(metrics_init(&m, DT, -1.0) == -1, "negative settle refused");
    CHECK(metrics_init(&m, 0.05, 1.0) == -1, "20 Hz rate refused (too low for Wk)");
    return tu_done("test_metrics");
}
