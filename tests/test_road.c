/* test_road.c -- road profiles: ISO 8608 spectrum at any dt and speed, one
 * profile q(x) for a seed whatever dt and speed, wheel delays and coherence,
 * seeds, bumps, live changes, refused configurations, and the Welch
 * estimator they are measured with. */
#include "psd.h"
#include "road.h"
#include "testutil.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define ROAD_LEN 2000.0     /* m of road per spectrum: ~40 Welch segments */
#define SEG_LEN 80.0        /* m per Welch segment: bins ~0.012 cycles/m apart */

/* The truck the roads are laid out for: its wheelbase d1 + d2 delays the
 * rear wheels, its track d3 + d4 sets the coherence filter. */
static Params truck;
#define WHEELBASE (truck.d1 + truck.d2)

/* Heights of all four wheels for n steps; rows of 4. */
static double *drive(const RoadCfg *c, double dt, size_t n)
{
    char err[256];
    Road *r = road_new(c, &truck, dt, err, sizeof err);
    CHECK(r != NULL, "road_new: %s", r ? "ok" : err);
    if (!r) exit(tu_done("test_road"));
    double *q = malloc(4 * n * sizeof *q);
    for (size_t i = 0; i < n; i++) {
        road_heights(r, q + 4 * i);
        road_advance(r);
    }
    road_free(r);
    return q;
}

static double *column(const double *q, size_t n, int w)
{
    double *x = malloc(n * sizeof *x);
    for (size_t i = 0; i < n; i++) x[i] = q[4 * i + w];
    return x;
}

/* Spatial PSD of wheel w's track sampled every dx metres: the level at n0 of
 * the best n^-2 line (pxx (n/n0)^2, flat for an ISO line, averaged over
 * 0.05-0.5 cycles/m: a few bins alone scatter by ~8 % from seed to seed) and
 * the least-squares log-log slope over 0.05-1 cycles/m. */
static void spectrum(const double *q, size_t n, int w, double dx, double *level, double *slope)
{
    size_t nseg = 1;
    while ((double)nseg * dx < SEG_LEN) nseg *= 2;
    double *x = column(q, n, w), *f = malloc((nseg / 2 + 1) * sizeof *f),
           *p = malloc((nseg / 2 + 1) * sizeof *p);
    CHECK(psd_welch(x, n, 1 / dx, nseg, f, p) == 0, "psd_welch accepts %zu-point segments", nseg);
    double lv = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
    int nl = 0, ns = 0;
    for (size_t k = 1; k <= nseg / 2; k++) {
        if (f[k] >= 0.05 && f[k] <= 0.5) { lv += p[k] * (f[k] / 0.1) * (f[k] / 0.1); nl++; }
        if (f[k] >= 0.05 && f[k] <= 1.0) {
            double lx = log(f[k]), ly = log(p[k]);
            sx += lx; sy += ly; sxx += lx * lx; sxy += lx * ly; ns++;
        }
    }
    *level = lv / nl;
    *slope = (ns * sxy - sx * sy) / (ns * sxx - sx * sx);
    free(x); free(f); free(p);
}

static double rms_diff(const double *q, size_t n, int w, double dt)
{
    double s = 0;
    for (size_t i = 1; i < n; i++) {
        double v = (q[4 * i + w] - q[4 * (i - 1) + w]) / dt;
        s += v * v;
    }
    return sqrt(s / (double)(n - 1));
}

/* Integral of (2 pi f)^(2k) times the road model's temporal spectrum
 * Gq n0^2 u / (f^2 + (n_min u)^2) times the low-pass |H|^2 = 1/(1 + (f/fc)^4):
 * k = 0 the height variance, k = 1 the wheel velocity variance. */
static double spectrum_moment(const RoadCfg *c, int k)
{
    double u = c->speed, fc = c->n_max * u, fm = c->n_min * u, s = 0, df = fm / 50;
    for (double f = df / 2; f < 60 * fc; f += df)
        s += pow(2 * M_PI * f, 2 * k) * road_cfg_gq(c) * c->n0 * c->n0 * u /
             (f * f + fm * fm) / (1 + pow(f / fc, 4)) * df;
    return s;
}

static double correlation(const double *q, size_t n, int a, int b)
{
    double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
    for (size_t i = 0; i < n; i++) {
        double x = q[4 * i + a], y = q[4 * i + b];
        sa += x; sb += y; saa += x * x; sbb += y * y; sab += x * y;
    }
    double m = (double)n;
    return (sab / m - sa / m * sb / m) /
           sqrt((saa / m - sa / m * sa / m) * (sbb / m - sb / m * sb / m));
}

/* Correlation of the two front tracks' slopes, which short wavelengths dominate. */
static double slope_correlation(const double *q, size_t n)
{
    double *d = malloc(4 * (n - 1) * sizeof *d);
    for (size_t i = 0; i + 1 < n; i++)
        for (int w = 0; w < 4; w++) d[4 * i + w] = q[4 * (i + 1) + w] - q[4 * i + w];
    double rho = correlation(d, n - 1, 0, 1);
    free(d);
    return rho;
}

static void test_welch(void)
{
    enum { N = 1 << 15, NSEG = 1024 };
    double fs = 100, *x = malloc(N * sizeof *x), f[NSEG / 2 + 1], p[NSEG / 2 + 1];
    for (int i = 0; i < N; i++) x[i] = 0.3 * sin(2 * M_PI * 12.5 * i / fs);
    CHECK(psd_welch(x, N, fs, NSEG, f, p) == 0, "welch runs");
    double total = 0;
    size_t peak = 0;
    for (size_t k = 0; k <= NSEG / 2; k++) {
        total += p[k] * fs / NSEG;
        if (p[k] > p[peak]) peak = k;
    }
    CHECK_REL(total, 0.3 * 0.3 / 2, 0.01, "welch: a sine's PSD integrates to its mean square");
    CHECK_NEAR(f[peak], 12.5, fs / NSEG, "welch: the peak sits at the sine's frequency");
    CHECK(psd_welch(x, N, fs, 1000, f, p) == -1, "welch refuses a segment that is not a power of two");
    CHECK(psd_welch(x, 100, fs, NSEG, f, p) == -1, "welch refuses a signal shorter than a segment");
    free(x);
}

/* Level and slope at n0 for one dt and speed; returns the level. */
static double test_spectrum_at(double dt, double u)
{
    RoadCfg c;
    road_cfg_default(&c);
    c.speed = u;
    size_t n = (size_t)(ROAD_LEN / (u * dt));
    double *q = drive(&c, dt, n), level, slope;
    spectrum(q, n, 0, u * dt, &level, &slope);
    printf("  dt %g s, %g m/s: level at n0 %.3g (G_q %.3g), slope %.3f\n", dt, u, level,
           road_cfg_gq(&c), slope);
    CHECK_REL(level, road_cfg_gq(&c), 0.15, "spatial PSD at n0 is G_q(n0)");
    CHECK_NEAR(slope, -2, 0.2, "spatial PSD falls as n^-2 over 0.05-1 cycles/m");
    double v = rms_diff(q, n, 0, dt), vt = sqrt(spectrum_moment(&c, 1));
    printf("  wheel velocity RMS %.4f m/s, spectrum says %.4f\n", v, vt);
    CHECK_REL(v, vt, 0.05, "wheel velocity RMS matches the band-limited spectrum");
    free(q);
    return level;
}

static void test_spectrum(void)
{
    double l1 = test_spectrum_at(1e-3, 10), l2 = test_spectrum_at(0.5e-3, 10);
    /* the same road read every 5 mm instead of every 1 cm: Welch's segments
     * cover the same metres, so only the finer sampling can move the level */
    CHECK_REL(l2, l1, 1e-3, "same road: the level at dt 0.5 ms is the one at dt 1 ms");
    test_spectrum_at(1e-3, 25);
    test_spectrum_at(2e-3, 5);
    test_spectrum_at(0.3e-3, 33);   /* 9.9 mm steps, off the road's 1 cm grid */
}

/* Largest |a - b| over wheels 0..3 of rows ia[i], ib[i] of two drives, and
 * the RMS of a's front-left heights. */
static double worst_rel_diff(const double *a, const double *b, size_t n, size_t sa, size_t sb)
{
    double worst = 0, ms = 0;
    for (size_t i = 0; i < n; i++) {
        for (int w = 0; w < 4; w++) worst = fmax(worst, fabs(a[4 * i * sa + w] - b[4 * i * sb + w]));
        ms += a[4 * i * sa] * a[4 * i * sa];
    }
    return worst / sqrt(ms / (double)n);
}

/* One seed, one profile q(x): the road is made on a distance grid, so a
 * finer time step reads the same road more often, and a faster truck drives
 * the same road sooner. */
static void test_same_road(void)
{
    RoadCfg c;
    road_cfg_default(&c);
    size_t n = 20000;                                   /* 200 m at 10 m/s, 1 ms */
    double *a = drive(&c, 1e-3, n), *b = drive(&c, 0.5e-3, 2 * n);
    double d = worst_rel_diff(a, b, n, 1, 2);
    printf("  dt 1 ms vs 0.5 ms at the same times: worst difference %.2g of the RMS\n", d);
    CHECK(d < 1e-6, "dt 0.5 ms drives the road of dt 1 ms (worst %.2g of the RMS)", d);
    free(b);

    int coh[] = {ROAD_COH_PADE, ROAD_COH_WAVELENGTH};
    for (int k = 0; k < 2; k++) {
        c.coherence = coh[k];
        c.speed = 10;
        double *f = drive(&c, 1e-3, n);
        c.speed = 5;
        double *s = drive(&c, 1e-3, 2 * n);
        d = worst_rel_diff(f, s, n, 1, 2);              /* sample i at 10 m/s, 2i at 5 m/s */
        printf("  %s: 10 vs 5 m/s at the same positions: worst difference %.2g of the RMS\n",
               k ? "wavelength" : "pade", d);
        CHECK(d < 1e-6, "5 m/s drives the road of 10 m/s, all four wheels (worst %.2g of the RMS)", d);
        free(f); free(s);
    }
    free(a);
}

/* Between its grid points the road is interpolated with its slopes: read
 * every 1 mm, the slope under a wheel must change smoothly, as on the
 * continuous road (a straight line between grid points would make the slope
 * a staircase, jumping by ~0.6 of its RMS at grid points). */
static void test_smooth(void)
{
    RoadCfg c;
    road_cfg_default(&c);
    double dt = 1e-4, dx = c.speed * dt;
    size_t n = 100000;                                  /* 100 m */
    double *q = drive(&c, dt, n);
    for (int w = 0; w < 4; w += 3) {
        double ms = 0, worst = 0, prev = 0;
        for (size_t i = 1; i < n; i++) {
            double v = (q[4 * i + w] - q[4 * (i - 1) + w]) / dx;
            ms += v * v;
            if (i > 1) worst = fmax(worst, fabs(v - prev));
            prev = v;
        }
        double ratio = worst / sqrt(ms / (double)(n - 1));
        printf("  wheel %d read every 1 mm: largest slope change %.3f of the slope RMS\n",
               w + 1, ratio);
        CHECK(ratio < 0.25, "the slope under wheel %d is continuous (largest change %.3f of "
              "its RMS)", w + 1, ratio);
    }
    free(q);
}

static void test_delay_and_coherence(void)
{
    RoadCfg c;
    road_cfg_default(&c);
    c.coherence = ROAD_COH_PADE;   /* the paper's model first, the others after */
    double dt = 1e-3, dx = c.speed * dt;
    size_t n = (size_t)(ROAD_LEN / dx), lag = (size_t)lround(WHEELBASE / dx);
    double *q = drive(&c, dt, n), worst = 0, step1 = 0, step4 = 0;
    for (size_t i = 0; i + lag < n; i++) {
        worst = fmax(worst, fabs(q[4 * (i + lag) + 3] - q[4 * i + 0]));
        worst = fmax(worst, fabs(q[4 * (i + lag) + 2] - q[4 * i + 1]));
    }
    /* Before L/u the rear wheels run on road the front met before t = 0:
     * it must move like road, not sit at one height. */
    for (size_t i = 1; i < lag; i++) {
        step1 += pow(q[4 * i] - q[4 * (i - 1)], 2);
        step4 += pow(q[4 * i + 3] - q[4 * (i - 1) + 3], 2);
    }
    double ratio = sqrt(step4 / step1);
    printf("  rear = front delayed by L/u: worst difference %.2g m; before L/u the rear "
           "steps are %.2f times the front's\n", worst, ratio);
    CHECK(worst < 1e-12, "rear wheels meet the front heights L/u later (worst %.2g m)", worst);
    CHECK(ratio > 0.5 && ratio < 2, "rear wheels run on real road from t = 0 (step ratio %.2f)",
          ratio);

    double l1, s1, l2, s2, d = 0;
    spectrum(q, n, 0, dx, &l1, &s1);
    spectrum(q, n, 1, dx, &l2, &s2);
    for (size_t i = 0; i < n; i++) d = fmax(d, fabs(q[4 * i] - q[4 * i + 1]));
    CHECK_REL(l2, l1, 0.1, "pade: the right track has the left's level");
    CHECK_NEAR(s2, s1, 0.05, "pade: the right track has the left's slope");
    printf("  pade: max |q1 - q2| %.3g m, correlation %.3f\n", d, correlation(q, n, 0, 1));
    CHECK(d > 1e-4, "pade: the right track is not a copy (max difference %.3g m)", d);
    CHECK(correlation(q, n, 0, 1) > 0.8, "pade: the tracks are strongly correlated (%.2f)",
          correlation(q, n, 0, 1));

    c.coherence = ROAD_COH_INDEPENDENT;
    double *qi = drive(&c, dt, n), same = 0;
    for (size_t i = 0; i < n; i++) same = fmax(same, fabs(qi[4 * i] - q[4 * i]));
    printf("  left track pade vs independent: max difference %.2g m; independent correlation %.3f\n",
           same, correlation(qi, n, 0, 1));
    CHECK(same < 1e-12, "the left track does not depend on the coherence option (%.2g m)", same);
    spectrum(qi, n, 1, dx, &l2, &s2);
    CHECK_REL(l2, road_cfg_gq(&c), 0.15, "independent: the right track has the ISO level");
    CHECK(fabs(correlation(qi, n, 0, 1)) < 0.4, "independent: the tracks are uncorrelated (%.2f)",
          correlation(qi, n, 0, 1));

    c.coherence = ROAD_COH_WAVELENGTH;
    double *qw = drive(&c, dt, n);
    spectrum(qw, n, 1, dx, &l2, &s2);
    double rho = correlation(qw, n, 0, 1), slope_rho = slope_correlation(qw, n);
    CHECK_REL(l2, road_cfg_gq(&c), 0.15, "wavelength: the right track has the ISO level");
    CHECK_NEAR(s2, -2, 0.2, "wavelength: the right track has the ISO slope");
    printf("  wavelength: height correlation %.3f, slope correlation %.3f (pade %.3f, "
           "independent %.3f)\n", rho, slope_rho, slope_correlation(q, n), slope_correlation(qi, n));
    CHECK(rho > 0.5, "wavelength: heights (long waves) are correlated (%.2f)", rho);
    CHECK(slope_rho >= 0 && slope_rho < 0.3, "wavelength: slopes (short waves) are nearly "
          "independent (%.2f; pade %.2f, independent %.2f)", slope_rho, slope_correlation(q, n),
          slope_correlation(qi, n));
    free(q); free(qi); free(qw);
}

/* Over many seeds the heights at t = 0 have the stationary variance: the
 * road starts in its steady state, with no start-up transient. */
static void test_stationary_start(void)
{
    enum { NSEED = 800 };
    RoadCfg c;
    road_cfg_default(&c);
    c.speed = 40;
    double s1 = 0, s4 = 0, q[4];
    char err[256];
    for (int i = 0; i < NSEED; i++) {
        c.seed = 100 + i;
        Road *r = road_new(&c, &truck, 1e-3, err, sizeof err);
        road_heights(r, q);
        s1 += q[0] * q[0];
        s4 += q[3] * q[3];
        road_free(r);
    }
    printf("  height variance at t = 0 over %d seeds: front %.3g, rear %.3g m^2\n", NSEED,
           s1 / NSEED, s4 / NSEED);
    CHECK_REL(s1 / NSEED, spectrum_moment(&c, 0), 0.2, "front heights start stationary");
    CHECK_REL(s4 / NSEED, spectrum_moment(&c, 0), 0.2, "rear heights start stationary");
}

static void test_seeds(void)
{
    RoadCfg c;
    road_cfg_default(&c);
    size_t n = 2000;
    double *a = drive(&c, 1e-3, n), *b = drive(&c, 1e-3, n);
    c.seed = 2;
    double *o = drive(&c, 1e-3, n);
    CHECK(memcmp(a, b, 4 * n * sizeof *a) == 0, "same seed, same road");
    CHECK(fabs(a[4 * (n - 1)] - o[4 * (n - 1)]) > 1e-6, "another seed, another road");
    free(a); free(b); free(o);
}

static void test_measured(void)
{
    CHECK_NEAR(road_gq_from_straightedge(3), 20e-6, 0.5e-6, "3 mm straightedge gap gives ~20e-6 m^3");
    CHECK_NEAR(road_iri_from_straightedge(3), 2.6523, 1e-4, "IRI from the gap (Eq. 24)");
    CHECK_REL(road_class_gq(0), 16e-6, 1e-12, "class A is 16e-6 m^3");
    CHECK_REL(road_class_gq(7), 262144e-6, 1e-12, "class H is 262144e-6 m^3");
    CHECK(isnan(road_class_gq(8)), "no class I");
}

/* Time and height of the largest q[w] over n steps. */
static void peak(const double *q, size_t n, int w, double dt, double *t, double *h)
{
    size_t k = 0;
    for (size_t i = 0; i < n; i++) if (q[4 * i + w] > q[4 * k + w]) k = i;
    *t = (double)k * dt;
    *h = q[4 * k + w];
}

static void test_bumps(void)
{
    RoadCfg c;
    road_cfg_default(&c);
    c.kind = ROAD_BUMP;
    c.speed = 15;
    double dt = 1e-3, t, h, tr, hr, t_front = c.bump_at + c.length / (2 * c.speed);
    size_t n = 3000;
    double *q = drive(&c, dt, n), before = 0;
    for (size_t i = 0; (double)i * dt < c.bump_at - dt; i++) before = fmax(before, fabs(q[4 * i]));
    peak(q, n, 0, dt, &t, &h);
    peak(q, n, 3, dt, &tr, &hr);
    CHECK(before == 0, "flat until the front wheels reach the bump");
    CHECK_NEAR(h, c.height, 1e-4, "front bump peak is h");
    CHECK_NEAR(t, t_front, 1.5 * dt, "front wheels top the bump l/(2u) after bump_at");
    CHECK_NEAR(hr, c.height, 1e-4, "rear bump peak is h");
    CHECK_NEAR(tr - t, WHEELBASE / c.speed, 1.5 * dt, "rear wheels top it L/u later");
    CHECK(q[4 * (size_t)lround(t / dt) + 1] == h, "a both-sided bump is under both tracks");
    free(q);

    c.side = ROAD_SIDE_LEFT;
    q = drive(&c, dt, n);
    double right = 0;
    for (size_t i = 0; i < n; i++) right = fmax(right, fabs(q[4 * i + 1]) + fabs(q[4 * i + 2]));
    CHECK(right == 0, "a left bump leaves the right track flat");
    free(q);

    /* road_add_bump on a random road: the difference is exactly the bump */
    road_cfg_default(&c);
    char err[256];
    Road *a = road_new(&c, &truck, dt, err, sizeof err), *b = road_new(&c, &truck, dt, err, sizeof err);
    double qa[4], qb[4], top = 0, t_top = 0;
    for (int i = 0; i < 500; i++) { road_advance(a); road_advance(b); }
    CHECK(road_add_bump(b, 0.03, 2.0, ROAD_SIDE_BOTH, 0.2) == 0, "bump added on a rough road");
    CHECK(road_add_bump(b, 0.03, 0, ROAD_SIDE_BOTH, 0.2) == -1, "zero-length bump refused");
    for (int i = 0; i < 1000; i++) {
        road_heights(a, qa);
        road_heights(b, qb);
        if (qb[0] - qa[0] > top) { top = qb[0] - qa[0]; t_top = road_time(b); }
        road_advance(a); road_advance(b);
    }
    CHECK_NEAR(top, 0.03, 1e-4, "added bump adds its height to the road");
    CHECK_NEAR(t_top, 0.5 + 0.2 + 1.0 / c.speed, 1.5 * dt, "added bump topped when due");
    road_free(a); road_free(b);
}

static void test_live_changes(void)
{
    RoadCfg c;
    road_cfg_default(&c);
    double dt = 1e-3, err_rear = 0, err_lin = 0, ms = 0, jump = 0, jump_at = 0, q[4], prev[4];
    int exact = 0;
    enum { N = 6000 };
    static double xs[N], f1[N], f2[N];
    char err[256];
    Road *r = road_new(&c, &truck, dt, err, sizeof err);
    road_heights(r, prev);
    for (int i = 0; i < N; i++) {
        if (i == N / 3) CHECK(road_set_speed(r, 20) == 0, "speed raised to 20 m/s");
        if (i == 2 * N / 3) CHECK(road_set_speed(r, 4) == 0, "speed lowered to 4 m/s");
        road_heights(r, q);
        xs[i] = road_position(r); f1[i] = q[0]; f2[i] = q[1];
        ms += q[0] * q[0];
        /* The rear axle is at x - L; find what the front met there: exactly
         * where the front was sampled at x - L (the steps are 1, 2 and 0.4 cm,
         * so that is often), else between two front samples up to 2 cm
         * apart, where a straight line is all the test has. */
        double xr = xs[i] - WHEELBASE;
        for (int k = 1; k < i; k++)
            if (xs[k] >= xr && xs[k - 1] <= xr) {
                int j = fabs(xs[k] - xr) < 1e-9 ? k : fabs(xs[k - 1] - xr) < 1e-9 ? k - 1 : -1;
                if (j >= 0) {
                    err_rear = fmax(err_rear, fmax(fabs(q[3] - f1[j]), fabs(q[2] - f2[j])));
                    exact++;
                } else {
                    double w = (xr - xs[k - 1]) / (xs[k] - xs[k - 1]);
                    err_lin = fmax(err_lin, fabs(q[3] - (f1[k - 1] + w * (f1[k] - f1[k - 1]))));
                    err_lin = fmax(err_lin, fabs(q[2] - (f2[k - 1] + w * (f2[k] - f2[k - 1]))));
                }
                break;
            }
        double d = fabs(q[0] - prev[0]) / (road_speed(r) * dt);   /* slope, per metre */
        if (i == N / 3 || i == N / 3 + 1) jump_at = fmax(jump_at, d);
        else jump = fmax(jump, d);
        memcpy(prev, q, sizeof q);
        road_advance(r);
    }
    double rms = sqrt(ms / N);
    printf("  speed 10 -> 20 -> 4 m/s: rear vs front at the same position worst %.2g m over %d "
           "points, between front samples %.2g of the RMS; slope at the change %.3g, elsewhere "
           "up to %.3g\n", err_rear, exact, err_lin / rms, jump_at, jump);
    CHECK(exact > 3000 && err_rear < 1e-12, "rear wheels follow the front by distance through "
          "speed changes (%.2g m at %d points)", err_rear, exact);
    CHECK(err_lin < 0.01 * rms, "between front samples the rear is within a line's error "
          "(%.2g of the RMS)", err_lin / rms);
    CHECK(jump_at < jump, "the profile stays continuous at a speed change (slope %.3g vs %.3g)",
          jump_at, jump);
    CHECK_NEAR(road_position(r) - xs[N - 1], 4 * dt, 1e-12, "position moves at the new speed");
    CHECK(road_set_speed(r, 0) == -1 && road_set_speed(r, NAN) == -1, "speed 0 and NaN refused");
    CHECK(road_set_speed(r, 60) == 0 && road_set_speed(r, 10) == 0, "up to 60 m/s at dt 1 ms");

    double before[4], after[4];
    road_heights(r, before);
    CHECK(road_set_gq(r, 256e-6) == 0, "roughness raised to class C");
    CHECK(road_set_gq(r, -1) == -1 && road_set_gq(r, 1) == -1, "negative and absurd G_q refused");
    road_heights(r, after);
    CHECK(memcmp(before, after, sizeof q) == 0, "a roughness change does not move the road");
    road_free(r);
}

/* The look-ahead sensor reads, lookahead ahead, the heights the front
 * wheels meet lookahead / u later, on the random road and on a bump; and
 * a truck with the sensor drives the same road as one without. */
static void test_lookahead(void)
{
    RoadCfg c;
    char err[256];
    road_cfg_default(&c);
    const double dt = 1e-3, ahead = 3.0;
    const size_t n = 20000, lag = (size_t)lround(ahead / (c.speed * dt));
    for (int bump = 0; bump < 2; bump++) {
        c.kind = bump ? ROAD_BUMP : ROAD_ISO8608;
        Params seeing = truck;
        seeing.lookahead = ahead;
        Road *r = road_new(&c, &seeing, dt, err, sizeof err), *blind = road_new(&c, &truck, dt, err, sizeof err);
        CHECK(r && blind, "roads with and without the sensor: %s", err);
        if (!r || !blind) return;
        double *seen = malloc(2 * n * sizeof *seen), worst = 0, same = 0, peak = 0;
        for (size_t i = 0; i < n; i++) {
            double q[4], qb[4];
            road_heights(r, q);
            road_heights(blind, qb);
            road_heights_ahead(r, seen + 2 * i);
            if (i >= lag)
                for (int s = 0; s < 2; s++) worst = fmax(worst, fabs(q[s] - seen[2 * (i - lag) + s]));
            for (int w = 0; w < 4; w++) same = fmax(same, fabs(q[w] - qb[w])), peak = fmax(peak, fabs(q[w]));
            road_advance(r);
            road_advance(blind);
        }
        printf("  %s: front wheels meet the look-ahead heights %.1f m later to %.2g m (peak %.3g m)\n",
               bump ? "bump" : "class A", ahead, worst, peak);
        CHECK(worst < 1e-9 * fmax(peak, 1e-3), "%s: look-ahead heights met %g m later (worst %.2g m)",
              bump ? "bump" : "class A", ahead, worst);
        CHECK(same == 0, "%s: the sensor leaves the road as it was (worst %.2g m)", bump ? "bump" : "class A", same);
        free(seen);
        road_free(r);
        road_free(blind);
    }
}

/* road_new must refuse cfg with err naming want. */
static void refused(const RoadCfg *c, double dt, const char *want, const char *why)
{
    char err[256] = "";
    Road *r = road_new(c, &truck, dt, err, sizeof err);
    CHECK(r == NULL && strstr(err, want) != NULL, "%s refused: %s", why, err);
    road_free(r);
}

static void test_refused(void)
{
    RoadCfg c, d;
    road_cfg_default(&c);
    d = c; d.speed = 0;            refused(&d, 1e-3, "road.speed", "speed 0");
    d = c; d.speed = NAN;          refused(&d, 1e-3, "road.speed", "NaN speed");
    d = c; d.cls = 8;              refused(&d, 1e-3, "road.class", "class I");
    d = c; d.gq = 16;              refused(&d, 1e-3, "m^3", "G_q 16 (meant 16e-6)");
    d = c; d.gq = -1e-6;           refused(&d, 1e-3, "road.gq_n0", "negative G_q");
    d = c; d.n_min = 3;            refused(&d, 1e-3, "road.n_min", "n_min above n_max");
    truck.d1 = truck.d2 = 0;       refused(&c, 1e-3, "road.wheelbase", "a truck without a wheelbase");
    params_default(&truck);
    d = c; d.kind = ROAD_BUMP; d.length = 0;
                                   refused(&d, 1e-3, "road.length", "zero bump length");
    refused(&c, 0, "dt", "dt 0");
    refused(&c, NAN, "dt", "NaN dt");
    refused(&c, 0.2, "m per step", "dt 0.2 s at 10 m/s (2 m of road per step)");
    d = c; d.speed = 60;           refused(&d, 20e-3, "m per step", "dt 20 ms at 60 m/s");
    d = c; d.n_max = 20;           refused(&d, 1e-3, "road.n_max", "n_max beyond the road grid");
    char err[256];
    /* the road is a function of distance: a coarse step only reads it less often */
    Road *r = road_new(&c, &truck, 0.01, err, sizeof err);
    CHECK(r != NULL, "dt 10 ms at 10 m/s accepted: %s", r ? "ok" : err);
    road_free(r);
    const Field *f = field_find(road_fields, "class");
    CHECK(f && field_set_text(f, &c, "C", "road.", err, sizeof err) == 0 && c.cls == 2,
          "class given by letter");
    f = field_find(road_fields, "coherence");
    CHECK(f && field_set_text(f, &c, "wavelength", "road.", err, sizeof err) == 0 &&
          c.coherence == ROAD_COH_WAVELENGTH, "coherence given by name");
    CHECK(field_find(road_fields, "wheelbase") == NULL, "wheelbase is the vehicle's, not a road field");
}

int main(void)
{
    params_default(&truck);
    test_welch();
    test_spectrum();
    test_same_road();
    test_smooth();
    test_delay_and_coherence();
    test_stationary_start();
    test_seeds();
    test_measured();
    test_bumps();
    test_live_changes();
    test_lookahead();
    test_refused();
    return tu_done("test_road");
}
