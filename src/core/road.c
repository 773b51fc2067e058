/*
 * road.c -- ISO 8608 profiles sampled exactly, a distance history for the rear
 * axle, and bumps on top.
 *
 * The profile generator is a small linear system x' = A x + G w.  Sampling it
 * with Van Loan's method (one matrix exponential of [[-A, GWG'], [0, A']] dt)
 * gives the exact transition Phi and noise covariance Qd over one step, so the
 * sampled road has the continuous road's statistics at any dt.  Qd is nearly
 * singular at small steps (the noise enters one state and reaches the others
 * only through integrals), so it is factored by a Cholesky that tolerates
 * semi-definite matrices; the factor is lower triangular with the left-track
 * states first, which keeps the left track's random numbers, and so the left
 * track itself, independent of the coherence option.
 */
#include "road.h"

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
 * of A are of the order of the cut-off (good for the exponential) and so the
 * state does not depend on speed.  The independent track's filter follows
 * the left one; the coherence filter state, when there is one, comes last. */
enum { S_RAW, S_Y, S_V, TRACK_NSTATE };
#define S_IND TRACK_NSTATE          /* offset of the independent track's filter */
#define NSTATE_MAX (2 * TRACK_NSTATE + 1)
#define NN (NSTATE_MAX * NSTATE_MAX)

#define GQ_MAX 524288e-6      /* m^3: class H's upper limit, the roughest ISO 8608 road */
#define DT_MIN 1e-5           /* s: finer steps would only bloat the distance history */
#define DT_RESOLVE 0.25       /* max dt n_max u: at least four steps per cut-off period */
#define SEMIDEF_TOL 1e-12     /* relative pivot below which a state is taken as
                               * determined by the states before it */
#define DOUBLING_TOL 1e-15    /* |Phi^(2^k)| at which the Lyapunov sum has converged */
#define DOUBLING_MAX 64
#define RIGHT_SEED_OFFSET 0x80000000UL  /* right stream seed: never any left seed */
#define HIST_MARGIN 8         /* history entries beyond one wheelbase (>= 3 needed) */

typedef struct HistPt { double x, q1, q2; } HistPt;
typedef struct Bump { double x0, h, l; int side; } Bump;

struct Road {
    RoadCfg cfg;              /* speed follows live changes */
    double gq;                /* G_q(n0) now */
    double dt, t, x;          /* step, time, front axle position */
    int n;                    /* states in use */
    double s[NSTATE_MAX];     /* generator state */
    double phi[NN], chol[NN]; /* transition over dt; lower-triangular factor of Qd */
    double c1[NSTATE_MAX], c2[NSTATE_MAX];  /* left and right height from the state */
    gsl_rng *rng_left, *rng_right;
    HistPt *hist;             /* ring of front-axle samples, oldest at hhead */
    size_t hcap, hhead, hlen;
    Bump *bumps;
    size_t nbumps, bcap;
};

/* ---------------------------------------------------------------- config */

static const char *const kind_names[] = {"iso8608", "bump", NULL};
static const char *const class_names[] = {"A", "B", "C", "D", "E", "F", "G", "H", NULL};
static const char *const coherence_names[] = {"pade", "independent", "wavelength", NULL};
static const char *const side_names[] = {"both", "left", "right", NULL};

#define NUM(name, member, lo, hi, unit, help) \
    { name, FIELD_NUM, offsetof(RoadCfg, member), 1, lo, hi, NULL, unit, help }
#define ENUM(name, member, choices, count, help) \
    { name, FIELD_ENUM, offsetof(RoadCfg, member), 1, 0, (count) - 1, choices, "", help }

const Field road_fields[] = {
    ENUM("kind", kind, kind_names, 2, "iso8608 random road, or a flat road with one bump"),
    ENUM("class", cls, class_names, ROAD_NCLASS, "ISO 8608 roughness class"),
    NUM("gq_n0", gq, 0, GQ_MAX, "m^3", "G_q(n0) in m^3, e.g. 16e-6 for class A; 0 = from the class"),
    NUM("speed", speed, 0.5, 60, "m/s", "vehicle speed"),
    { "seed", FIELD_INT, offsetof(RoadCfg, seed), 1, 0, INT_MAX, NULL, "",
      "random stream; the same seed gives the same road" },
    ENUM("coherence", coherence, coherence_names, 3, "right track from the left: paper's Pade all-pass, independent, or coherence falling with wavelength"),
    NUM("n0", n0, 0.01, 10, "cycles/m", "reference spatial frequency of G_q(n0)"),
    NUM("n_min", n_min, 1e-4, 1, "cycles/m", "low cut-on of the profile spectrum"),
    NUM("n_max", n_max, 0.1, 100, "cycles/m", "cut-off of the tire-enveloping low-pass"),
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
        .coherence = ROAD_COH_PADE,
        .n0 = 0.1, .n_min = 0.011, .n_max = 2.83,
        .height = 0.05, .length = 1.0, .side = ROAD_SIDE_BOTH, .bump_at = 1.0,
        .wheelbase = 5.0, .track = 1.2,
    };
}

double road_class_gq(int cls)
{
    /* Geometric class means are 16e-6 m^3 times 4 per class (Table 4). */
    return cls >= 0 && cls < ROAD_NCLASS ? 16e-6 * pow(4, cls) : NAN;
}

double road_cfg_gq(const RoadCfg *c)
{
    if (c->kind == ROAD_BUMP) return 0;
    return c->gq > 0 ? c->gq : road_class_gq(c->cls);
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

/* Step limit shared by road_new and road_set_speed. */
static int check_dt(double dt, double n_max, double u, char *err, size_t len)
{
    if (!(dt >= DT_MIN) || !isfinite(dt))
        return fail(err, len, "dt: %g s is not a usable step (at least %g s)", dt, DT_MIN);
    if (dt * n_max * u > DT_RESOLVE)
        return fail(err, len, "dt too large for speed: %g s at %g m/s cannot resolve the "
                    "%g cycles/m low-pass (need dt <= %.3g s)", dt, u, n_max,
                    DT_RESOLVE / (n_max * u));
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
    if (c->n_min >= c->n_max)
        return fail(err, len, "road.n_min: %g must be below road.n_max (%g cycles/m)",
                    c->n_min, c->n_max);
    if (!(c->wheelbase > 0) || !isfinite(c->wheelbase))
        return fail(err, len, "road.wheelbase: %g m must be > 0 (d1 + d2 of the vehicle)",
                    c->wheelbase);
    if (!(c->track > 0) || !isfinite(c->track))
        return fail(err, len, "road.track: %g m must be > 0 (d3 + d4 of the vehicle)", c->track);
    return check_dt(dt, c->n_max, c->speed, err, len);
}

/* ------------------------------------------------------------ generator */

/* Sets A[i][j] = v inside the Van Loan matrix M = [[-A, Q], [0, A']] dt. */
static void vl_set_a(gsl_matrix *m, int n, int i, int j, double v, double dt)
{
    gsl_matrix_set(m, (size_t)i, (size_t)j, -v * dt);
    gsl_matrix_set(m, (size_t)(n + j), (size_t)(n + i), v * dt);
}

/* One track filter at offset o: raw' = -a raw + b w, then the Q = 1/sqrt 2
 * low-pass y'' + sqrt2 wc y' + wc^2 y = wc^2 raw with v = y'/wc.  w has a
 * one-sided PSD of 1, i.e. intensity 1/2, so raw has the one-sided PSD
 * b^2 / (w^2 + a^2), the paper's Eq. 13. */
static void vl_track(gsl_matrix *m, int n, int o, double u, double gq,
                     const RoadCfg *c, double dt)
{
    double a = 2 * M_PI * c->n_min * u, wc = 2 * M_PI * c->n_max * u;
    double b2 = 4 * M_PI * M_PI * c->n0 * c->n0 * gq * u;
    vl_set_a(m, n, o + S_RAW, o + S_RAW, -a, dt);
    vl_set_a(m, n, o + S_Y, o + S_V, wc, dt);
    vl_set_a(m, n, o + S_V, o + S_RAW, wc, dt);
    vl_set_a(m, n, o + S_V, o + S_Y, -wc, dt);
    vl_set_a(m, n, o + S_V, o + S_V, -M_SQRT2 * wc, dt);
    gsl_matrix_set(m, (size_t)(o + S_RAW), (size_t)(n + o + S_RAW), b2 / 2 * dt);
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

/* Exact discretisation at speed u and roughness gq: phi, the factor of the
 * step's noise covariance, and (when qd is not NULL) the covariance itself. */
static int discretise(const Road *r, double u, double gq, double *phi, double *chol,
                      double *qd)
{
    const RoadCfg *c = &r->cfg;
    int n = r->n, n2 = 2 * r->n;
    double mbuf[4 * NN], ebuf[4 * NN], q[NN];
    gsl_matrix_view m = gsl_matrix_view_array(mbuf, (size_t)n2, (size_t)n2);
    gsl_matrix_view e = gsl_matrix_view_array(ebuf, (size_t)n2, (size_t)n2);

    gsl_matrix_set_zero(&m.matrix);
    vl_track(&m.matrix, n, 0, u, gq, c, r->dt);
    if (c->coherence != ROAD_COH_PADE) vl_track(&m.matrix, n, S_IND, u, gq, c, r->dt);
    if (c->coherence != ROAD_COH_INDEPENDENT) {
        /* p' = (d - p)/tau with d = y_left (pade) or y_left - y_ind. */
        int p = n - 1;
        double tau = c->coherence == ROAD_COH_PADE ? c->track / (2 * u) : c->track / u;
        vl_set_a(&m.matrix, n, p, p, -1 / tau, r->dt);
        vl_set_a(&m.matrix, n, p, S_Y, 1 / tau, r->dt);
        if (c->coherence == ROAD_COH_WAVELENGTH)
            vl_set_a(&m.matrix, n, p, S_IND + S_Y, -1 / tau, r->dt);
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
            q[i * n + j] = s;
        }
    for (int i = 0; i < n; i++)
        for (int j = 0; j < i; j++)
            q[i * n + j] = q[j * n + i] = (q[i * n + j] + q[j * n + i]) / 2;
    semidef_cholesky(n, q, chol);
    if (qd) memcpy(qd, q, sizeof(double) * (size_t)(n * n));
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

/* out = l z with z unit normal: the left track's draws from its own stream. */
static void draw(const Road *r, const double *l, double *out)
{
    double z[NSTATE_MAX];
    for (int i = 0; i < r->n; i++)
        z[i] = gsl_ran_gaussian_ziggurat(i < TRACK_NSTATE ? r->rng_left : r->rng_right, 1.0);
    for (int i = 0; i < r->n; i++) {
        double s = 0;
        for (int k = 0; k <= i; k++) s += l[i * r->n + k] * z[k];
        out[i] = s;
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

/* -------------------------------------------------------------- history */

/* Entries that one wheelbase spans at speed u, plus the margin. */
static size_t hist_need(const Road *r, double u)
{
    return (size_t)ceil(r->cfg.wheelbase / (u * r->dt)) + HIST_MARGIN;
}

/* Grows the ring (keeping its order) to hold a wheelbase at speed u.
 * Capacity never shrinks: after a slow-down the ring then always holds the
 * wheelbase, so a full ring's oldest entry is never needed. */
static int hist_reserve(Road *r, double u)
{
    size_t need = hist_need(r, u);
    if (need <= r->hcap) return 0;
    HistPt *h = malloc(need * sizeof *h);
    if (!h) return -1;
    for (size_t i = 0; i < r->hlen; i++) h[i] = r->hist[(r->hhead + i) % r->hcap];
    free(r->hist);
    r->hist = h;
    r->hcap = need;
    r->hhead = 0;
    return 0;
}

static const HistPt *hist_at(const Road *r, size_t i)
{
    return &r->hist[(r->hhead + i) % r->hcap];
}

static void hist_push(Road *r)
{
    if (r->hlen == r->hcap) {
        r->hhead = (r->hhead + 1) % r->hcap;
        r->hlen--;
    }
    r->hist[(r->hhead + r->hlen) % r->hcap] =
        (HistPt){r->x, dot(r->n, r->c1, r->s), dot(r->n, r->c2, r->s)};
    r->hlen++;
}

/* Left and right heights the front axle met at position x, linearly
 * interpolated (clamped to the ends of the history). */
static void hist_lookup(const Road *r, double x, double *q1, double *q2)
{
    size_t lo = 0, hi = r->hlen - 1;
    if (x <= hist_at(r, lo)->x) hi = lo;
    else if (x >= hist_at(r, hi)->x) lo = hi;
    while (hi - lo > 1) {
        size_t mid = lo + (hi - lo) / 2;
        if (hist_at(r, mid)->x <= x) lo = mid; else hi = mid;
    }
    const HistPt *a = hist_at(r, lo), *b = hist_at(r, hi);
    double w = hi == lo ? 0 : (x - a->x) / (b->x - a->x);
    *q1 = a->q1 + w * (b->q1 - a->q1);
    *q2 = a->q2 + w * (b->q2 - a->q2);
}

/* ----------------------------------------------------------------- road */

Road *road_new(const RoadCfg *c, double dt, char *err, size_t errlen)
{
    if (check_cfg(c, dt, err, errlen)) return NULL;
    Road *r = calloc(1, sizeof *r);
    if (!r) goto oom;
    r->cfg = *c;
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
    r->rng_left = gsl_rng_alloc(gsl_rng_mt19937);
    r->rng_right = gsl_rng_alloc(gsl_rng_mt19937);
    if (!r->rng_left || !r->rng_right || hist_reserve(r, c->speed)) goto oom;
    gsl_rng_set(r->rng_left, (unsigned long)c->seed);
    gsl_rng_set(r->rng_right, (unsigned long)c->seed + RIGHT_SEED_OFFSET);

    double qd[NN], p[NN], lp[NN];
    if (discretise(r, c->speed, r->gq, r->phi, r->chol, qd)) goto oom;
    stationary_cov(r->n, r->phi, qd, p);
    semidef_cholesky(r->n, p, lp);
    draw(r, lp, r->s);

    /* The truck has been driving: run the front axle up from one wheelbase
     * behind the start, so the history already holds what the rear meets. */
    size_t pre = hist_need(r, c->speed) - HIST_MARGIN / 2;
    double step = c->speed * dt;
    r->x = -(double)pre * step;
    hist_push(r);
    for (size_t i = pre; i-- > 0;) {
        step_state(r);
        r->x = -(double)i * step;
        hist_push(r);
    }
    if (c->kind == ROAD_BUMP &&
        road_add_bump(r, c->height, c->length, c->side, c->bump_at)) goto oom;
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
    free(r->hist);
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
    double xr = r->x - r->cfg.wheelbase, q1r, q2r;
    hist_lookup(r, xr, &q1r, &q2r);
    q[0] = dot(r->n, r->c1, r->s) + bumps_at(r, r->x, ROAD_SIDE_LEFT);
    q[1] = dot(r->n, r->c2, r->s) + bumps_at(r, r->x, ROAD_SIDE_RIGHT);
    q[2] = q2r + bumps_at(r, xr, ROAD_SIDE_RIGHT);
    q[3] = q1r + bumps_at(r, xr, ROAD_SIDE_LEFT);
}

void road_advance(Road *r)
{
    step_state(r);
    r->t += r->dt;
    r->x += r->cfg.speed * r->dt;
    hist_push(r);
}

double road_time(const Road *r) { return r->t; }
double road_position(const Road *r) { return r->x; }
double road_speed(const Road *r) { return r->cfg.speed; }
double road_gq(const Road *r) { return r->gq; }

/* Swaps in the sampling for (u, gq), or changes nothing. */
static int resample(Road *r, double u, double gq)
{
    double phi[NN], chol[NN];
    if (hist_reserve(r, u) || discretise(r, u, gq, phi, chol, NULL)) return -1;
    memcpy(r->phi, phi, sizeof phi);
    memcpy(r->chol, chol, sizeof chol);
    r->cfg.speed = u;
    r->gq = gq;
    return 0;
}

int road_set_speed(Road *r, double u)
{
    const Field *f = field_find(road_fields, "speed");
    if (!(u >= f->lo && u <= f->hi) || check_dt(r->dt, r->cfg.n_max, u, NULL, 0)) return -1;
    return resample(r, u, r->gq);
}

int road_set_gq(Road *r, double gq)
{
    if (!(gq >= 0 && gq <= GQ_MAX)) return -1;
    return resample(r, r->cfg.speed, gq);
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
