/*
 * road.c -- ISO 8608 profiles on a distance grid, sampled exactly and read
 * under both axles by interpolation; bumps on top.
 *
 * The profile is a function of distance, made before the truck drives it, not
 * a function of time: the generator is a small linear system in x,
 * ds/dx = A s + G w(x), with w spatial white noise.  The time-domain road equation divided
 * by u is the first state, dq/dx = -2 pi n_min q + 2 pi n0 sqrt(G_q(n0)) w(x);
 * with w of one-sided PSD 1 per cycle/m its PSD is
 * G_q(n0) n0^2 / (n^2 + n_min^2), the ISO line G_q(n0) (n/n0)^-2 above n_min,
 * and at speed u it is the temporal spectrum (G(f) = G_q(f/u)/u, with
 * the cut-on at n_min u).  The n_max low-pass and the coherence filters are
 * spatial too (their time constants divided by u are lengths), so every
 * filter follows the speed by itself.  The system is stepped by the fixed
 * ROAD_DX, so one seed gives one profile q(x) whatever dt and speed: runs at
 * dt 1 ms and 0.5 ms, or at 5 and 10 m/s, drive the same road, and comparing
 * them measures the truck model, not the sampling noise.
 *
 * Van Loan's method (one matrix exponential of [[-A, GWG'], [0, A']] ROAD_DX)
 * gives the exact transition Phi and noise covariance Qd over one grid step,
 * so the grid has the continuous road's statistics and starts from its
 * stationary distribution.  Qd is nearly singular (the noise enters one state
 * and reaches the others only through integrals), so it is factored by a
 * Cholesky that tolerates semi-definite matrices; the factor is lower
 * triangular with the left-track states first, which keeps the left track's
 * random numbers, and so the left track itself, independent of the coherence
 * option.  Qd and the stationary covariance are worked out for G_q(n0) =
 * 1 m^3 and the draws scaled by sqrt(G_q(n0)), so a roughness change only
 * rescales the noise.
 *
 * Between grid points heights are cubic Hermite interpolants of the heights
 * and slopes at the grid points: the slopes are linear in the state (the
 * noise drives only the raw first-order states, which no output reads
 * directly), so the road under a wheel is continuous with a continuous slope
 * wherever the wheel is.  Grid points are made ahead as the front axle
 * advances and kept for one wheelbase, and the rear axle reads the same
 * function at x - L.
 */
#include "road.h"

#include <assert.h>
#include <gsl/gsl_blas.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* State layout.  A track filter is [raw first-order profile, low-passed
 * height y, slope dy/dx / (2 pi n_max)]; the slope is scaled so all entries
 * of A are of the order of the cut-off (good for the exponential).  The
 * independent track's filter follows the left one; the coherence filter
 * state, when there is one, comes last. */
enum { S_RAW, S_Y, S_V, TRACK_NSTATE };
#define S_IND TRACK_NSTATE          /* offset of the independent track's filter */
#define NSTATE_MAX (2 * TRACK_NSTATE + 1)
#define NN (NSTATE_MAX * NSTATE_MAX)

/* m: grid step.  The shortest wavelength, 1/n_max = 0.35 m, spans 35 steps.
 * Cubic Hermite interpolation then misses a sine at n_max by at most
 * (2 pi n_max ROAD_DX)^4 / 384 = 2.6e-6 of its amplitude (linear
 * interpolation would lose 1 - cos(pi n_max ROAD_DX) = 0.4 %).  On the ISO
 * spectrum itself the interpolation error is 1.3e-5 of the height RMS and
 * 0.5 % of the slope RMS (linear: 2e-4 and 7 %, the slope being a staircase). */
#define ROAD_DX 0.01
#define NMAX_MAX 10.0         /* cycles/m: keeps >= 10 grid steps per wavelength (Hermite
                               * error <= 4e-4 of a sine); 10 cm waves are shorter than
                               * any tire's contact patch, which envelopes them anyway */
#define STEP_MAX 1.0          /* m of road per time step (17 ms at 60 m/s): far coarser
                               * than any simulation step, so beyond it dt is a mistake */
#define GRID_MARGIN 4         /* grid points beyond one wheelbase: the wheelbase spans
                               * up to L/ROAD_DX + 3 points around the two axles */
#define GQ_MAX 524288e-6      /* m^3: class H's upper limit, the roughest ISO 8608 road */
#define SEMIDEF_TOL 1e-12     /* relative pivot below which a state is taken as
                               * determined by the states before it */
#define DOUBLING_TOL 1e-15    /* |Phi^(2^k)| at which the Lyapunov sum has converged */
#define DOUBLING_MAX 64
#define RIGHT_SEED_OFFSET 0x80000000UL  /* right stream seed: never any left seed */

typedef struct GridPt { double q1, q2, m1, m2; } GridPt;   /* heights [m], slopes d/dx */
typedef struct Bump { double x0, h, l; int side; } Bump;

struct Road {
    RoadCfg cfg;              /* speed follows live changes */
    const RoadKind *kind;
    double gq;                /* G_q(n0) now: the draws are scaled by its root */
    double dt, t, x;          /* step, time, front axle position */
    int n;                    /* states in use */
    double s[NSTATE_MAX];     /* generator state at the newest grid point */
    double phi[NN], chol[NN]; /* transition over ROAD_DX; factor of Qd at G_q 1 m^3 */
    double c1[NSTATE_MAX], c2[NSTATE_MAX];  /* left and right height from the state */
    double d1[NSTATE_MAX], d2[NSTATE_MAX];  /* their slopes d/dx, c' A */
    gsl_rng *rng_left, *rng_right;
    GridPt *grid;             /* ring: grid point k, at x = k ROAD_DX, in slot
                               * (k - kbase) mod gcap */
    size_t gcap;
    long long kbase, kend;    /* first grid point made, one past the newest */
    Bump *bumps;
    size_t nbumps, bcap;
};

/* ---------------------------------------------------------------- config */

/* The kinds' names: the first rows' here, a registered row's added by
 * road_kind_register; the "kind" field's choices. */
#define ISO8608_NAME "iso8608"
#define BUMP_NAME "bump"
static const char *kind_names[ROAD_MAX_KINDS + 1] = { ISO8608_NAME, BUMP_NAME, NULL };
static const char *const class_names[] = {"A", "B", "C", "D", "E", "F", "G", "H", NULL};
static const char *const coherence_names[] = {"pade", "independent", "wavelength", NULL};
static const char *const side_names[] = {"both", "left", "right", NULL};

#define NUM(name, member, lo, hi, unit, help) \
    { name, FIELD_NUM, offsetof(RoadCfg, member), 1, lo, hi, NULL, unit, help }
#define ENUM(name, member, choices, count, help) \
    { name, FIELD_ENUM, offsetof(RoadCfg, member), 1, 0, (count) - 1, choices, "", help }

const Field road_fields[] = {
    ENUM("kind", kind, kind_names, ROAD_MAX_KINDS, "iso8608 random road, or a flat road with one bump"),
    ENUM("class", cls, class_names, ROAD_NCLASS, "ISO 8608 roughness class"),
    NUM("gq_n0", gq, 0, GQ_MAX, "m^3", "G_q(n0) in m^3, e.g. 16e-6 for class A; 0 = from the class"),
    NUM("speed", speed, 0.5, 60, "m/s", "vehicle speed"),
    { "seed", FIELD_INT, offsetof(RoadCfg, seed), 1, 0, INT_MAX, NULL, "",
      "random stream; the same seed gives the same road" },
    ENUM("coherence", coherence, coherence_names, 3, "right track from the left: paper's Pade all-pass, independent, or coherence falling with wavelength"),
    NUM("n0", n0, 0.01, 10, "cycles/m", "reference spatial frequency of G_q(n0)"),
    NUM("n_min", n_min, 1e-4, 1, "cycles/m", "low cut-on of the profile spectrum"),
    NUM("n_max", n_max, 0.1, NMAX_MAX, "cycles/m", "cut-off of the tire-enveloping low-pass"),
    NUM("height", height, -0.5, 0.5, "m", "bump height (negative: a pothole)"),
    NUM("length", length, 0.01, 100, "m", "bump length"),
    ENUM("side", side, side_names, 3, "tracks the bump is on"),
    NUM("bump_at", bump_at, 0, 3600, "s", "time until the front wheels reach the bump"),
    { NULL, FIELD_NUM, 0, 0, 0, 0, NULL, NULL, NULL },
};

void road_cfg_default(RoadCfg *c)
{
    *c = (RoadCfg){
        .kind = ROAD_ISO8608, .cls = 0, .gq = 0, .speed = 10, .seed = 1,
        .coherence = ROAD_COH_INDEPENDENT,   /* chosen by the road test (docs/validate.md) */
        .n0 = 0.1, .n_min = 0.011, .n_max = 2.83,
        .height = 0.05, .length = 1.0, .side = ROAD_SIDE_BOTH, .bump_at = 1.0,
    };
}

double road_class_gq(int cls)
{
    /* Geometric class means are 16e-6 m^3 times 4 per class (Table 4). */
    return cls >= 0 && cls < ROAD_NCLASS ? 16e-6 * pow(4, cls) : NAN;
}

int road_class_of_gq(double gq)
{
    for (int k = 0; k < ROAD_NCLASS; k++)
        if (gq >= road_class_gq(k) / 2 && gq < road_class_gq(k) * 2) return k;
    return -1;
}

double road_cfg_gq(const RoadCfg *c)
{
    const RoadKind *k = road_kind_of(c);
    if (!k || !k->random) return 0;
    return c->gq > 0 ? c->gq : road_class_gq(c->cls);
}

int road_cfg_class(const RoadCfg *c)
{
    const RoadKind *k = road_kind_of(c);
    if (!k || !k->random) return -1;
    return c->gq > 0 ? road_class_of_gq(c->gq) : c->cls;
}

/* ----------------------------------------------------------------- kinds */

static void iso8608_describe(const RoadCfg *c, char *buf, size_t len)
{
    int k = road_cfg_class(c);
    snprintf(buf, len, "ISO 8608 class %s, G_q(n0) %.3g m^3%s, %.1f m/s, seed %d", k >= 0 ? class_names[k] : "?",
             road_cfg_gq(c), c->gq > 0 ? " as given" : "", c->speed, c->seed);
}

static int bump_lay(Road *r, const RoadCfg *c) { return road_add_bump(r, c->height, c->length, c->side, c->bump_at); }

static void bump_describe(const RoadCfg *c, char *buf, size_t len)
{
    snprintf(buf, len, "bump %.3f m high, %.2f m long, %.1f m/s", c->height, c->length, c->speed);
}

static const char *const iso8608_fields[] = { "class", "gq_n0", "seed", "coherence", "n0", "n_min", "n_max", NULL };
static const char *const bump_fields[] = { "height", "length", "side", "bump_at", NULL };

/* The ISO 8608 random road of a class or a G_q(n0); a flat road with one
 * raised-cosine bump (or pothole). */
static const RoadKind iso8608_kind = { ISO8608_NAME, iso8608_fields, 1, NULL, NULL, iso8608_describe };
static const RoadKind bump_kind = { BUMP_NAME, bump_fields, 0, bump_lay, NULL, bump_describe };

/* Row i is kind_names[i]'s. */
static const RoadKind *kinds[ROAD_MAX_KINDS] = { &iso8608_kind, &bump_kind };

int road_kind_register(const RoadKind *k)
{
    assert(k && k->name && k->fields && k->describe);
    for (const char *const *f = k->fields; *f; f++) assert(field_find(road_fields, *f));
    int i = 0;
    for (; i < ROAD_MAX_KINDS && kinds[i]; i++)
        if (strcmp(kinds[i]->name, k->name) == 0) return -1;
    if (i == ROAD_MAX_KINDS) return -1;
    kinds[i] = k;
    kind_names[i] = k->name;
    return i;
}

const RoadKind *road_kind_at(int i) { return i >= 0 && i < ROAD_MAX_KINDS ? kinds[i] : NULL; }

const RoadKind *road_kind_of(const RoadCfg *c) { return road_kind_at(c->kind); }

const char *road_describe(const RoadCfg *c, char *buf, size_t len)
{
    const RoadKind *k = road_kind_of(c);
    if (k) k->describe(c, buf, len);
    else snprintf(buf, len, "a road of no kind (%d)", c->kind);
    return buf;
}

double road_iri_from_straightedge(double d_mm) { return 0.9043 * d_mm - 0.0606; }

double road_gq_from_straightedge(double d_mm)
{
    double iri = road_iri_from_straightedge(d_mm);
    return iri / 0.6 * (iri / 0.6) * 1e-6;
}

static int fail(char *err, size_t len, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

static int fail(char *err, size_t len, const char *fmt, ...)
{
    if (err && len) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(err, len, fmt, ap);
        va_end(ap);
    }
    return -1;
}

/* Step limit shared by road_new and road_set_speed.  The road itself takes
 * any positive step: the profile lives on its distance grid, and a step only
 * says how far along it to read.  What is refused is a step that makes no
 * sense as a simulation step (the truck model checks its own dt). */
static int check_dt(double dt, double u, char *err, size_t len)
{
    if (!(dt > 0) || !isfinite(dt))
        return fail(err, len, "dt: %g s is not a usable step (must be > 0 and finite)", dt);
    if (u * dt > STEP_MAX)
        return fail(err, len, "dt: %g s at %g m/s moves the axle %g m per step; a simulation "
                    "step covers at most %g m of road (need dt <= %.3g s)", dt, u, u * dt,
                    STEP_MAX, STEP_MAX / u);
    return 0;
}

static int check_cfg(const RoadCfg *c, double dt, char *err, size_t len)
{
    for (const Field *f = road_fields; f->name; f++) {
        double v = field_get_num(f, c);
        if (isfinite(v) && v >= f->lo && v <= f->hi) continue;
        char kind[128];
        if (f->kind == FIELD_ENUM)
            return fail(err, len, "road.%s: %g is not %s", f->name, v,
                        field_kind_name(f, kind, sizeof kind));
        return fail(err, len, "road.%s: %g is out of range [%g, %g] %s (%s)", f->name, v,
                    f->lo, f->hi, f->unit, f->help);
    }
    if (!road_kind_of(c)) {
        char kind[128];
        return fail(err, len, "road.kind: %d is not %s", c->kind,
                    field_kind_name(field_find(road_fields, "kind"), kind, sizeof kind));
    }
    if (c->n_min >= c->n_max)
        return fail(err, len, "road.n_min: %g must be below road.n_max (%g cycles/m)",
                    c->n_min, c->n_max);
    if (!(c->wheelbase > 0) || !isfinite(c->wheelbase))
        return fail(err, len, "road.wheelbase: %g m must be > 0 (d1 + d2 of the vehicle)",
                    c->wheelbase);
    if (!(c->track > 0) || !isfinite(c->track))
        return fail(err, len, "road.track: %g m must be > 0 (d3 + d4 of the vehicle)", c->track);
    return check_dt(dt, c->speed, err, len);
}

/* ------------------------------------------------------------ generator */

/* One track filter at offset o, in x: raw' = -2 pi n_min raw + b w, then the
 * Q = 1/sqrt 2 low-pass y'' + sqrt2 wc y' + wc^2 y = wc^2 raw with
 * wc = 2 pi n_max and v = y'/wc.  w has a one-sided PSD of 1, i.e. intensity
 * 1/2, so raw has the one-sided PSD b^2 / (4 pi^2 (n^2 + n_min^2)) (the
 * paper's Eq. 13 in space); b^2 = 4 pi^2 n0^2 G_q(n0) makes it the ISO line.
 * g2 gets the intensity at G_q(n0) = 1 m^3. */
static void track_filter(double *a, double *g2, int n, int o, const RoadCfg *c)
{
    double lc = 2 * M_PI * c->n_min, wc = 2 * M_PI * c->n_max;
    a[(o + S_RAW) * n + o + S_RAW] = -lc;
    a[(o + S_Y) * n + o + S_V] = wc;
    a[(o + S_V) * n + o + S_RAW] = wc;
    a[(o + S_V) * n + o + S_Y] = -wc;
    a[(o + S_V) * n + o + S_V] = -M_SQRT2 * wc;
    g2[o + S_RAW] = 4 * M_PI * M_PI * c->n0 * c->n0 / 2;
}

/* The whole generator ds/dx = A s + G w: a (n x n, zeroed by the caller) and
 * the noise intensity of each state g2 (the white noises are independent). */
static void generator(const Road *r, double *a, double *g2)
{
    const RoadCfg *c = &r->cfg;
    int n = r->n;
    track_filter(a, g2, n, 0, c);
    if (c->coherence != ROAD_COH_PADE) track_filter(a, g2, n, S_IND, c);
    if (c->coherence != ROAD_COH_INDEPENDENT) {
        /* p' = (d - p)/tau with d = y_left (pade) or y_left - y_ind; tau
         * [m] is the temporal B/(2u) or B/u times u. */
        int p = n - 1;
        double tau = c->coherence == ROAD_COH_PADE ? c->track / 2 : c->track;
        a[p * n + p] = -1 / tau;
        a[p * n + S_Y] = 1 / tau;
        if (c->coherence == ROAD_COH_WAVELENGTH) a[p * n + S_IND + S_Y] = -1 / tau;
    }
}

/* Lower-triangular l with l l' = a for a symmetric positive semi-definite a:
 * a pivot that is zero to rounding leaves its column zero. */
static void semidef_cholesky(int n, const double *a, double *l)
{
    memset(l, 0, sizeof(double) * (size_t)(n * n));
    for (int j = 0; j < n; j++) {
        double d = a[j * n + j];
        for (int k = 0; k < j; k++) d -= l[j * n + k] * l[j * n + k];
        if (d <= SEMIDEF_TOL * a[j * n + j]) continue;
        l[j * n + j] = sqrt(d);
        for (int i = j + 1; i < n; i++) {
            double s = a[i * n + j];
            for (int k = 0; k < j; k++) s -= l[i * n + k] * l[j * n + k];
            l[i * n + j] = s / l[j * n + j];
        }
    }
}

/* Exact discretisation over one ROAD_DX: phi, the noise covariance qd and
 * its factor chol, from M = [[-A, GWG'], [0, A']] ROAD_DX. */
static int discretise(int n, const double *a, const double *g2, double *phi, double *chol,
                      double *qd)
{
    int n2 = 2 * n;
    double mbuf[4 * NN] = {0}, ebuf[4 * NN];
    gsl_matrix_view m = gsl_matrix_view_array(mbuf, (size_t)n2, (size_t)n2);
    gsl_matrix_view e = gsl_matrix_view_array(ebuf, (size_t)n2, (size_t)n2);
    for (int i = 0; i < n; i++) {
        for (int j = 0; j < n; j++) {
            mbuf[i * n2 + j] = -a[i * n + j] * ROAD_DX;
            mbuf[(n + j) * n2 + n + i] = a[i * n + j] * ROAD_DX;
        }
        mbuf[i * n2 + n + i] = g2[i] * ROAD_DX;
    }
    if (gsl_linalg_exponential_ss(&m.matrix, &e.matrix, GSL_PREC_DOUBLE)) return -1;

    /* Phi = E22', Qd = Phi E12 */
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++)
            phi[i * n + j] = gsl_matrix_get(&e.matrix, (size_t)(n + j), (size_t)(n + i));
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            double s = 0;
            for (int k = 0; k < n; k++)
                s += phi[i * n + k] * gsl_matrix_get(&e.matrix, (size_t)k, (size_t)(n + j));
            qd[i * n + j] = s;
        }
    for (int i = 0; i < n; i++)
        for (int j = 0; j < i; j++)
            qd[i * n + j] = qd[j * n + i] = (qd[i * n + j] + qd[j * n + i]) / 2;
    semidef_cholesky(n, qd, chol);
    return 0;
}

/* Stationary covariance P = Phi P Phi' + Qd by doubling:
 * P_{k+1} = P_k + F_k P_k F_k', F_{k+1} = F_k^2, starting at P_0 = Qd, F_0 = Phi. */
static void stationary_cov(int n, const double *phi, const double *qd, double *p)
{
    double f[NN], t[NN];
    memcpy(p, qd, sizeof(double) * (size_t)(n * n));
    memcpy(f, phi, sizeof(double) * (size_t)(n * n));
    gsl_matrix_view P = gsl_matrix_view_array(p, (size_t)n, (size_t)n);
    gsl_matrix_view F = gsl_matrix_view_array(f, (size_t)n, (size_t)n);
    gsl_matrix_view T = gsl_matrix_view_array(t, (size_t)n, (size_t)n);
    for (int it = 0; it < DOUBLING_MAX; it++) {
        double big = 0;
        for (int i = 0; i < n * n; i++) big = fmax(big, fabs(f[i]));
        if (big < DOUBLING_TOL) break;
        gsl_blas_dgemm(CblasNoTrans, CblasNoTrans, 1, &F.matrix, &P.matrix, 0, &T.matrix);
        gsl_blas_dgemm(CblasNoTrans, CblasTrans, 1, &T.matrix, &F.matrix, 1, &P.matrix);
        gsl_blas_dgemm(CblasNoTrans, CblasNoTrans, 1, &F.matrix, &F.matrix, 0, &T.matrix);
        gsl_matrix_memcpy(&F.matrix, &T.matrix);
    }
}

/* out = sqrt(G_q) l z with z unit normal: the left track's draws from its
 * own stream.  The numbers are drawn even on a flat road (G_q 0), so the
 * streams stay in step through roughness changes. */
static void draw(const Road *r, const double *l, double *out)
{
    double z[NSTATE_MAX], scale = sqrt(r->gq);
    for (int i = 0; i < r->n; i++)
        z[i] = gsl_ran_gaussian_ziggurat(i < TRACK_NSTATE ? r->rng_left : r->rng_right, 1.0);
    for (int i = 0; i < r->n; i++) {
        double s = 0;
        for (int k = 0; k <= i; k++) s += l[i * r->n + k] * z[k];
        out[i] = scale * s;
    }
}

static void step_state(Road *r)
{
    double next[NSTATE_MAX];
    draw(r, r->chol, next);
    for (int i = 0; i < r->n; i++)
        for (int k = 0; k < r->n; k++) next[i] += r->phi[i * r->n + k] * r->s[k];
    memcpy(r->s, next, sizeof(double) * (size_t)r->n);
}

static double dot(int n, const double *a, const double *b)
{
    double s = 0;
    for (int i = 0; i < n; i++) s += a[i] * b[i];
    return s;
}

/* ----------------------------------------------------------------- grid */

/* Grid point k at or before x: x lies in [k, k + 1) ROAD_DX. */
static long long grid_index(double x)
{
    return (long long)floor(x / ROAD_DX);
}

static const GridPt *grid_at(const Road *r, long long k)
{
    return &r->grid[(size_t)(k - r->kbase) % r->gcap];
}

/* Appends the grid point of the current state, over the oldest. */
static void grid_push(Road *r)
{
    r->grid[(size_t)(r->kend - r->kbase) % r->gcap] = (GridPt){
        dot(r->n, r->c1, r->s), dot(r->n, r->c2, r->s),
        dot(r->n, r->d1, r->s), dot(r->n, r->d2, r->s)};
    r->kend++;
}

/* Makes the grid up to the point after x, so x can be interpolated. */
static void grid_reach(Road *r, double x)
{
    long long k = grid_index(x);
    while (r->kend <= k + 1) {
        step_state(r);
        grid_push(r);
    }
}

/* Left and right heights at x: cubic Hermite between the grid points around
 * it, from their heights and slopes. */
static void grid_heights(const Road *r, double x, double *q1, double *q2)
{
    long long k = grid_index(x);
    const GridPt *a = grid_at(r, k), *b = grid_at(r, k + 1);
    double w = x / ROAD_DX - (double)k, w2 = w * w, w3 = w2 * w;
    double h00 = 2 * w3 - 3 * w2 + 1, h01 = 1 - h00;
    double h10 = (w3 - 2 * w2 + w) * ROAD_DX, h11 = (w3 - w2) * ROAD_DX;
    *q1 = h00 * a->q1 + h10 * a->m1 + h01 * b->q1 + h11 * b->m1;
    *q2 = h00 * a->q2 + h10 * a->m2 + h01 * b->q2 + h11 * b->m2;
}

/* ----------------------------------------------------------------- road */

Road *road_new(const RoadCfg *cfg, const Params *vehicle, double dt, char *err, size_t errlen)
{
    RoadCfg laid = *cfg;
    laid.wheelbase = vehicle->d1 + vehicle->d2;
    laid.track = vehicle->d3 + vehicle->d4;
    laid.lookahead = vehicle->lookahead;
    const RoadCfg *c = &laid;
    if (check_cfg(c, dt, err, errlen)) return NULL;
    Road *r = calloc(1, sizeof *r);
    if (!r) goto oom;
    r->cfg = *c;
    r->kind = road_kind_of(c);
    r->dt = dt;
    r->gq = road_cfg_gq(c);
    r->n = c->coherence == ROAD_COH_PADE ? TRACK_NSTATE + 1
         : c->coherence == ROAD_COH_INDEPENDENT ? 2 * TRACK_NSTATE : 2 * TRACK_NSTATE + 1;
    r->c1[S_Y] = 1;
    switch (c->coherence) {
    case ROAD_COH_PADE:        /* (1 - tau s)/(1 + tau s) = 2/(1 + tau s) - 1 */
        r->c2[r->n - 1] = 2;
        r->c2[S_Y] = -1;
        break;
    case ROAD_COH_INDEPENDENT:
        r->c2[S_IND + S_Y] = 1;
        break;
    default:                   /* y_ind + L (y_left - y_ind) */
        r->c2[S_IND + S_Y] = 1;
        r->c2[r->n - 1] = 1;
        break;
    }
    double a[NN] = {0}, g2[NSTATE_MAX] = {0}, qd[NN], p[NN], lp[NN];
    generator(r, a, g2);
    for (int i = 0; i < r->n; i++)
        for (int j = 0; j < r->n; j++) {
            r->d1[j] += r->c1[i] * a[i * r->n + j];
            r->d2[j] += r->c2[i] * a[i * r->n + j];
        }

    r->rng_left = gsl_rng_alloc(gsl_rng_mt19937);
    r->rng_right = gsl_rng_alloc(gsl_rng_mt19937);
    long long behind = (long long)ceil(c->wheelbase / ROAD_DX);
    r->gcap = (size_t)behind + (size_t)ceil(c->lookahead / ROAD_DX) + GRID_MARGIN;
    r->grid = malloc(r->gcap * sizeof *r->grid);
    if (!r->rng_left || !r->rng_right || !r->grid) goto oom;
    gsl_rng_set(r->rng_left, (unsigned long)c->seed);
    gsl_rng_set(r->rng_right, (unsigned long)c->seed + RIGHT_SEED_OFFSET);

    if (discretise(r->n, a, g2, r->phi, r->chol, qd)) goto oom;
    stationary_cov(r->n, r->phi, qd, p);
    semidef_cholesky(r->n, p, lp);
    draw(r, lp, r->s);

    /* The truck has been driving: the grid starts a wheelbase (and a point,
     * for rounding in floor) behind the start, so the rear wheels meet real
     * road from t = 0. */
    r->kbase = r->kend = -behind - 1;
    grid_push(r);
    grid_reach(r, c->lookahead);
    if (r->kind->lay && r->kind->lay(r, c)) goto oom;
    return r;

oom:
    road_free(r);
    fail(err, errlen, "road: out of memory");
    return NULL;
}

void road_free(Road *r)
{
    if (!r) return;
    gsl_rng_free(r->rng_left);
    gsl_rng_free(r->rng_right);
    free(r->grid);
    free(r->bumps);
    free(r);
}

static double bumps_at(const Road *r, double x, int side)
{
    double h = 0;
    for (size_t i = 0; i < r->nbumps; i++) {
        const Bump *b = &r->bumps[i];
        double s = x - b->x0;
        if (b->side != ROAD_SIDE_BOTH && b->side != side) continue;
        if (s >= 0 && s <= b->l) h += b->h / 2 * (1 - cos(2 * M_PI * s / b->l));
    }
    return h;
}

void road_heights(const Road *r, double q[4])
{
    double xr = r->x - r->cfg.wheelbase, q1, q2, q1r, q2r;
    grid_heights(r, r->x, &q1, &q2);
    grid_heights(r, xr, &q1r, &q2r);
    q[0] = q1 + bumps_at(r, r->x, ROAD_SIDE_LEFT);
    q[1] = q2 + bumps_at(r, r->x, ROAD_SIDE_RIGHT);
    q[2] = q2r + bumps_at(r, xr, ROAD_SIDE_RIGHT);
    q[3] = q1r + bumps_at(r, xr, ROAD_SIDE_LEFT);
    if (r->kind->height) {
        q[0] += r->kind->height(&r->cfg, r->x, 0);
        q[1] += r->kind->height(&r->cfg, r->x, 1);
        q[2] += r->kind->height(&r->cfg, xr, 1);
        q[3] += r->kind->height(&r->cfg, xr, 0);
    }
}

void road_heights_ahead(const Road *r, double q[2])
{
    double x = r->x + r->cfg.lookahead;
    grid_heights(r, x, &q[0], &q[1]);
    q[0] += bumps_at(r, x, ROAD_SIDE_LEFT);
    q[1] += bumps_at(r, x, ROAD_SIDE_RIGHT);
    if (r->kind->height) {
        q[0] += r->kind->height(&r->cfg, x, 0);
        q[1] += r->kind->height(&r->cfg, x, 1);
    }
}

void road_advance(Road *r)
{
    r->t += r->dt;
    r->x += r->cfg.speed * r->dt;
    /* the grid runs ahead as far as the look-ahead sensor reads */
    grid_reach(r, r->x + r->cfg.lookahead);
}

double road_time(const Road *r) { return r->t; }
double road_position(const Road *r) { return r->x; }
double road_speed(const Road *r) { return r->cfg.speed; }
double road_gq(const Road *r) { return r->gq; }

int road_set_speed(Road *r, double u)
{
    const Field *f = field_find(road_fields, "speed");
    if (!(u >= f->lo && u <= f->hi) || check_dt(r->dt, u, NULL, 0)) return -1;
    r->cfg.speed = u;
    return 0;
}

int road_set_gq(Road *r, double gq)
{
    if (!(gq >= 0 && gq <= GQ_MAX)) return -1;
    r->gq = gq;
    return 0;
}

int road_add_bump(Road *r, double height, double length, int side, double delay_s)
{
    if (!isfinite(height) || !(length > 0) || !isfinite(length) || !(delay_s >= 0) ||
        !isfinite(delay_s) || side < ROAD_SIDE_BOTH || side > ROAD_SIDE_RIGHT)
        return -1;
    /* Forget the bumps the rear axle has left behind. */
    size_t keep = 0;
    for (size_t i = 0; i < r->nbumps; i++)
        if (r->bumps[i].x0 + r->bumps[i].l >= r->x - r->cfg.wheelbase)
            r->bumps[keep++] = r->bumps[i];
    r->nbumps = keep;
    if (r->nbumps == r->bcap) {
        size_t cap = r->bcap ? 2 * r->bcap : 4;
        Bump *b = realloc(r->bumps, cap * sizeof *b);
        if (!b) return -1;
        r->bumps = b;
        r->bcap = cap;
    }
    r->bumps[r->nbumps++] = (Bump){r->x + r->cfg.speed * delay_s, height, length, side};
    return 0;
}
