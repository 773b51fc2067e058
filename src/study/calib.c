/*
 * calib.c -- the maximum a posteriori fit of calib.h.
 *
 * Why a prior and not bounds alone: two training points cannot determine
 * four springs, and an unregularised search returns whichever set it meets
 * first.  Re-fits on other roads then wander from bound to bound.  With
 * each parameter held to its typical value by a stated width, the data
 * decide what they can (a combination of the springs, at a fraction of a
 * percent) and the prior the rest, and the posterior covariance says which
 * is which.  Scaling the springs in pairs (front and rear of the frame
 * suspension, front and rear of the cab mounts) keeps what the gap-filled
 * values chose, the stiffer rear axle, and leaves two numbers to fit.
 */
#include "calib.h"

#include <gsl/gsl_blas.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <gsl/gsl_vector.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "params.h"
#include "road.h"
#include "status.h"

/* A positive parameter's prior: a factor of 2 either way at two standard
 * deviations, the span of truck leaf springs and cab mounts around their
 * typical values (docs/model.md, section 15). */
#define PRIOR_LOG_SD (0.6931471805599453 / 2)
/* A parameter that can be negative (the sensor): its range is four
 * standard deviations wide. */
#define PRIOR_SPAN_SDS 4.0
/* A point never counts as better known than this standard error of ln S
 * (one road alone has no spread to estimate it from). */
#define SIGMA_FLOOR 0.005
/* A truck that does not run scores this residual per point, so the trust
 * region steps back from it. */
#define FAILED_RESIDUAL 1e3
/* Convergence: steps below 1e-3 in ln(value), 0.1 %, far inside the
 * uncertainty of any fitted value. */
#define XTOL 1e-3
#define GTOL 1e-8
#define FD_STEP 1e-3
#define FTOL 1e-10

/* What the fit knows: its bounds and typical values, and what is fitted
 * by default (the two pairs). */
static const struct {
    const char *name;
    const char *fields[2];          /* one field, a pair, or none (the sensor) */
    double typical[2];
    double lo[2], hi[2];            /* bounds of each field [N/m] or of the sensor [m] */
    int by_default;
} stated[] = {
    /* leaf springs: front corner ride frequency about 1.4-3.4 Hz; the rear,
     * sized for the payload, is stiffer unladen */
    { "susp_springs", { "susp_spring_front", "susp_spring_rear" },
      { PARAMS_GAP_SUSP_FRONT, PARAMS_GAP_SUSP_REAR }, { 100e3, 150e3 }, { 600e3, 1200e3 }, 1 },
    /* cab mounts: from a soft coil or air cab suspension to stiff rubber */
    { "mount_springs", { "mount_spring_front", "mount_spring_rear" },
      { PARAMS_GAP_MOUNT_FRONT, PARAMS_GAP_MOUNT_REAR }, { 15e3, 15e3 }, { 200e3, 200e3 }, 1 },
    { "susp_spring_front", { "susp_spring_front" }, { PARAMS_GAP_SUSP_FRONT }, { 100e3 }, { 600e3 }, 0 },
    { "susp_spring_rear", { "susp_spring_rear" }, { PARAMS_GAP_SUSP_REAR }, { 150e3 }, { 1200e3 }, 0 },
    { "mount_spring_front", { "mount_spring_front" }, { PARAMS_GAP_MOUNT_FRONT }, { 15e3 }, { 200e3 }, 0 },
    { "mount_spring_rear", { "mount_spring_rear" }, { PARAMS_GAP_MOUNT_REAR }, { 15e3 }, { 200e3 }, 0 },
    /* a seat floor inside the cab */
    { "sensor_x", { NULL }, { 0 }, { -CAB_FLOOR_HALF_LENGTH_M }, { CAB_FLOOR_HALF_LENGTH_M }, 0 },
    { "sensor_y", { NULL }, { 0 }, { -CAB_FLOOR_HALF_WIDTH_M }, { CAB_FLOOR_HALF_WIDTH_M }, 0 },
};
#define NSTATED (sizeof stated / sizeof stated[0])
/* A field without stated bounds may move this factor either way of its
 * start, within the field's own range. */
#define GENERIC_FACTOR 2.0

const char *calib_default_fit(void) { return "susp_springs,mount_springs"; }

void calib_init(Calib *c, const Scenario *scn, const ValSetup *setup, const CalibPoint *pts, int n)
{
    memset(c, 0, sizeof *c);
    c->scn = *scn;
    c->setup = *setup;
    c->npts = n < CALIB_MAX_POINTS ? n : CALIB_MAX_POINTS;
    memcpy(c->pts, pts, sizeof *pts * (size_t)c->npts);
    c->max_evals = 100;
}

static double *field_slot(Calib *c, const Field *f) { return (double *)((char *)&c->scn.vehicle + f->offset); }

/* Puts value v of parameter p into the truck (or the sensor). */
static void apply(Calib *c, const CalibParam *p, double v)
{
    if (p->sensor_axis >= 0)
        c->setup.sensor[p->sensor_axis] = v;
    else if (p->field[1])
        for (int i = 0; i < 2; i++) *field_slot(c, p->field[i]) = p->typical[i] * v;
    else
        *field_slot(c, p->field[0]) = v;
}

static int parse_bounds(const char *text, double *lo, double *hi)
{
    char *end;
    *lo = strtod(text, &end);
    if (end == text || *end != ':') return -1;
    const char *h = end + 1;
    *hi = strtod(h, &end);
    return end == h || *end || !isfinite(*lo) || !isfinite(*hi) ? -1 : 0;
}

int calib_add(Calib *c, const char *item, int from_typical, char *err, size_t errlen)
{
    CalibParam p = { .sensor_axis = -1 };
    const char *colon = strchr(item, ':');
    size_t n = colon ? (size_t)(colon - item) : strlen(item);
    double alo = -INFINITY, ahi = INFINITY;
    if (n == 0 || n >= sizeof p.name) {
        snprintf(err, errlen, "--fit: \"%s\" is not NAME or NAME:LO:HI", item);
        return -1;
    }
    memcpy(p.name, item, n);
    for (int i = 0; i < c->np; i++)
        if (strcmp(c->par[i].name, p.name) == 0) {
            snprintf(err, errlen, "--fit: %s is named twice", p.name);
            return -1;
        }
    if (c->np == CALIB_MAX_PARAMS) {
        snprintf(err, errlen, "--fit: at most %d parameters", CALIB_MAX_PARAMS);
        return -1;
    }
    size_t s = 0;
    while (s < NSTATED && strcmp(stated[s].name, p.name) != 0) s++;
    if (s < NSTATED && !stated[s].fields[0]) {             /* the sensor */
        p.sensor_axis = strcmp(p.name, "sensor_y") == 0;
        p.start = c->setup.sensor[p.sensor_axis];
        p.lo = alo = stated[s].lo[0];
        p.hi = ahi = stated[s].hi[0];
    } else if (s < NSTATED && stated[s].fields[1]) {       /* a pair, fitted as one scale */
        p.lo = 0;
        p.hi = INFINITY;
        for (int i = 0; i < 2; i++) {
            p.field[i] = field_find(params_fields, stated[s].fields[i]);
            p.typical[i] = from_typical ? stated[s].typical[i] : *field_slot(c, p.field[i]);
            p.lo = fmax(p.lo, stated[s].lo[i] / p.typical[i]);
            p.hi = fmin(p.hi, stated[s].hi[i] / p.typical[i]);
            alo = fmax(alo, p.field[i]->lo / p.typical[i]);
            ahi = fmin(ahi, p.field[i]->hi / p.typical[i]);
        }
        p.start = 1;
    } else {
        p.field[0] = field_find(params_fields, p.name);
        if (!p.field[0] || p.field[0]->kind != FIELD_NUM) {
            snprintf(err, errlen, "--fit: %s is %s; fit a number field of the vehicle (docs/model.md, section 4), "
                     "susp_springs, mount_springs, sensor_x or sensor_y", p.name,
                     p.field[0] ? "not a single number" : "no vehicle field");
            return -1;
        }
        alo = p.field[0]->lo;
        ahi = p.field[0]->hi;
        p.start = s < NSTATED && from_typical ? stated[s].typical[0] : *field_slot(c, p.field[0]);
        if (s < NSTATED) {
            p.lo = stated[s].lo[0];
            p.hi = stated[s].hi[0];
        } else {
            /* a start of 0 has no scale: then a unit either way */
            double v = p.start;
            p.lo = fmax(alo, v == 0 ? -1 : fmin(v / GENERIC_FACTOR, v * GENERIC_FACTOR));
            p.hi = fmin(ahi, v == 0 ? 1 : fmax(v / GENERIC_FACTOR, v * GENERIC_FACTOR));
        }
    }
    if (colon) {
        if (parse_bounds(colon + 1, &p.lo, &p.hi)) {
            snprintf(err, errlen, "--fit: \"%s\" is not NAME or NAME:LO:HI (LO and HI numbers)", item);
            return -1;
        }
        if (!(p.lo < p.hi)) {
            snprintf(err, errlen, "--fit %s: bounds %g:%g cannot hold: the lower must be below the upper", p.name,
                     p.lo, p.hi);
            return -1;
        }
        if (p.lo < alo || p.hi > ahi) {
            snprintf(err, errlen, "--fit %s: bounds %g:%g cannot hold: %s takes values in [%g, %g]", p.name, p.lo,
                     p.hi, p.name, alo, ahi);
            return -1;
        }
    }
    if (!(p.start >= p.lo && p.start <= p.hi)) {
        snprintf(err, errlen, "--fit %s: the start %g lies outside the bounds [%g, %g]", p.name, p.start, p.lo, p.hi);
        return -1;
    }
    p.log = p.lo > 0;
    p.value = p.start;
    c->par[c->np++] = p;
    return 0;
}

/* ---- the residuals ---------------------------------------------------- */

static double to_x(const CalibParam *p, double v) { return p->log ? log(v) : v; }
static double from_x(const CalibParam *p, double x) { return p->log ? exp(x) : x; }
static double prior_sd(const CalibParam *p) { return p->log ? PRIOR_LOG_SD : (p->hi - p->lo) / PRIOR_SPAN_SDS; }

/* S at every point for the values now in c.  An exit status. */
static int simulate(Calib *c, ValRms *r)
{
    const char *bad = params_check(&c->scn.vehicle);
    if (bad) {
        snprintf(c->err, sizeof c->err, "%s", bad);
        return EXIT_INPUT;
    }
    double speeds[CALIB_MAX_POINTS];
    for (int i = 0; i < c->npts; i++) speeds[i] = c->pts[i].kmh / KMH_PER_MS;
    return val_simulate_speeds(&c->scn, &c->setup, speeds, c->npts, r, c->err, sizeof c->err);
}

typedef struct Eval {
    Calib *c;
    double best;                /* the lowest sum of squares seen */
} Eval;

static void print_state(const Calib *c, const double *s, double cost)
{
    if (!c->progress) return;
    fprintf(c->progress, "%4d  cost %9.3f  A_c", c->evals, cost);
    for (int i = 0; i < c->npts; i++) fprintf(c->progress, " %5.1f", val_accuracy_pct(c->pts[i].rms, s[i]));
    fprintf(c->progress, " %%  ");
    for (int k = 0; k < c->np; k++) fprintf(c->progress, " %s %.4g", c->par[k].name, c->par[k].value);
    fputc('\n', c->progress);
    fflush(c->progress);
}

static int residuals(const gsl_vector *x, void *ud, gsl_vector *f)
{
    Eval *e = ud;
    Calib *c = e->c;
    ValRms r[CALIB_MAX_POINTS];
    double s[CALIB_MAX_POINTS], cost = 0;
    for (int k = 0; k < c->np; k++) {
        CalibParam *p = &c->par[k];
        p->value = from_x(p, gsl_vector_get(x, (size_t)k));
        apply(c, p, p->value);
        double rp = (gsl_vector_get(x, (size_t)k) - to_x(p, p->start)) / prior_sd(p);
        gsl_vector_set(f, (size_t)(c->npts + k), rp);
        cost += rp * rp;
    }
    c->evals++;
    int failed = simulate(c, r) != EXIT_OK;
    for (int i = 0; i < c->npts; i++) {
        s[i] = failed ? NAN : r[i].mean;
        double ri = failed ? FAILED_RESIDUAL : log(s[i] / c->pts[i].rms) / c->sigma[i];
        gsl_vector_set(f, (size_t)i, ri);
        cost += ri * ri;
    }
    if (!failed && cost < e->best) {
        e->best = cost;
        print_state(c, s, cost);
    }
    return GSL_SUCCESS;
}

/* ---- the fit ---------------------------------------------------------- */

int calib_on_bound(const Calib *c, int k)
{
    const CalibParam *p = &c->par[k];
    double span = p->log ? log(p->hi / p->lo) : p->hi - p->lo;
    double below = p->log ? log(p->value / p->lo) : p->value - p->lo;
    double above = p->log ? log(p->hi / p->value) : p->hi - p->value;
    return below <= CALIB_BOUND_SHARE * span || above <= CALIB_BOUND_SHARE * span;
}

void calib_range(const CalibParam *p, double *lo, double *hi)
{
    *lo = p->log ? p->value * exp(-p->sd) : p->value - p->sd;
    *hi = p->log ? p->value * exp(p->sd) : p->value + p->sd;
}

int calib_fit(Calib *c)
{
    ValRms r[CALIB_MAX_POINTS];
    size_t n = (size_t)(c->npts + c->np), np = (size_t)c->np;
    int rc;

    for (int k = 0; k < c->np; k++) apply(c, &c->par[k], c->par[k].value = c->par[k].start);
    c->evals = 1;
    if ((rc = simulate(c, r))) return rc;
    for (int i = 0; i < c->npts; i++) {
        c->s[i] = r[i].mean;
        double se = r[i].n > 1 ? r[i].sd / r[i].mean / sqrt(r[i].n) : 0;
        c->sigma[i] = fmax(se, SIGMA_FLOOR);
    }
    c->objective = 0;
    for (int i = 0; i < c->npts; i++) c->objective += pow(log(c->s[i] / c->pts[i].rms) / c->sigma[i], 2);
    print_state(c, c->s, c->objective);
    if (c->np == 0) return EXIT_OK;

    Eval e = { c, INFINITY };
    gsl_multifit_nlinear_parameters fp = gsl_multifit_nlinear_default_parameters();
    /* forward differences: a Jacobian column costs one evaluation (a whole
     * set of roads per point), and the trust region needs no more accuracy
     * than the step below gives */
    fp.fdtype = GSL_MULTIFIT_NLINEAR_FWDIFF;
    /* a step of 0.1 % in ln(value): far above the round-off of a whole
     * simulation (GSL's default, 1.5e-8, is not) and small against the
     * curvature of an RMS in a spring rate */
    fp.h_df = FD_STEP;
    gsl_multifit_nlinear_workspace *w = gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &fp, n, np);
    gsl_vector *x = gsl_vector_alloc(np);
    gsl_matrix *cov = gsl_matrix_alloc(np, np);
    gsl_multifit_nlinear_fdf fdf = { .f = residuals, .n = n, .p = np, .params = &e };
    rc = EXIT_SIM;
    if (!w || !x || !cov) {
        snprintf(c->err, sizeof c->err, "out of memory");
        goto done;
    }
    for (int k = 0; k < c->np; k++) gsl_vector_set(x, (size_t)k, to_x(&c->par[k], c->par[k].start));
    gsl_multifit_nlinear_init(x, &fdf, w);
    int info;
    /* each iteration costs a residual and np for its Jacobian */
    size_t iters = (size_t)(c->max_evals / (c->np + 1));
    gsl_multifit_nlinear_driver(iters > 0 ? iters : 1, XTOL, GTOL, FTOL, NULL, NULL, &info, w);
    gsl_multifit_nlinear_covar(gsl_multifit_nlinear_jac(w), 0.0, cov);
    const gsl_vector *best = gsl_multifit_nlinear_position(w);
    for (int k = 0; k < c->np; k++) {
        CalibParam *p = &c->par[k];
        p->value = fmin(fmax(from_x(p, gsl_vector_get(best, (size_t)k)), p->lo), p->hi);
        p->sd = sqrt(gsl_matrix_get(cov, (size_t)k, (size_t)k));
        apply(c, p, p->value);
    }
    /* the truck as it ends, clipped into the bounds, measured once more */
    if ((rc = simulate(c, r))) goto done;
    c->objective = 0;
    for (int i = 0; i < c->npts; i++) {
        c->s[i] = r[i].mean;
        c->objective += pow(log(c->s[i] / c->pts[i].rms) / c->sigma[i], 2);
    }
    for (int k = 0; k < c->np; k++)
        c->objective += pow((to_x(&c->par[k], c->par[k].value) - to_x(&c->par[k], c->par[k].start)) /
                            prior_sd(&c->par[k]), 2);
    rc = EXIT_OK;
done:
    gsl_multifit_nlinear_free(w);
    gsl_vector_free(x);
    gsl_matrix_free(cov);
    return rc;
}

int calib_poor(const Calib *c, FILE *f)
{
    int n = 0;
    for (int i = 0; i < c->npts; i++) {
        double a = val_accuracy_pct(c->pts[i].rms, c->s[i]);
        if (!(a >= CALIB_POOR_ACCURACY_PCT)) {
            if (f) fprintf(f, "the point at %g km/h ends at A_c %.1f %%, below %g %%\n", c->pts[i].kmh, a,
                           CALIB_POOR_ACCURACY_PCT);
            n++;
        }
    }
    for (int k = 0; k < c->np; k++)
        if (calib_on_bound(c, k)) {
            const CalibParam *p = &c->par[k];
            if (f) fprintf(f, "%s ends on its bound (%.4g, bounds %.4g-%.4g)\n", p->name, p->value, p->lo, p->hi);
            n++;
        }
    return n;
}
