/*
 * bound.c -- the semi-active optimum by single shooting, adjoint gradients
 * and Ipopt.
 *
 * The forward pass is the simulation's own arithmetic: model_step and
 * model_deriv with the request (r - 1) x passive(v), so that a replay in
 * sim.c gives the same numbers.  The backward pass is the adjoint of that
 * discrete step: each RK4 stage's vector-Jacobian product is taken element
 * by element (a force depends on its element's compression and rate only),
 * through the tire's lift-off, the bump stop and the band's clip as the
 * forward pass took them.  The ISO weightings are linear filters, so their
 * adjoint is the transposed state-space system run backwards in time.
 *
 * The last forward pass is kept with the point it was taken at: Ipopt asks
 * for J, its gradient, the ceilings and their gradients at the same point,
 * and each of those is then one backward pass over it.
 */
#include "bound.h"

#include <IpStdCInterface.h>
#include <assert.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "iso2631.h"
#include "linear.h"

struct Bound {
    BoundSpec s;
    long nint, nvar, ncount;
    int tied;                    /* left and right share a multiplier (bound_tied) */
    int nper;                    /* multipliers per interval: NMOUNT, or an axle's one when tied */
    int counted[BOUND_NFIG];     /* figure f enters J */
    int nfig;                    /* how many do */
    double *x;                   /* (nsteps + 1) x NX states */
    double *y;                   /* nsteps x BOUND_NFIG: accelerations, then weighted */
    double *ybar;                /* nsteps x BOUND_NFIG, backward pass */
    double *at;                  /* the variables of the forward pass in x and y */
    int at_ok;                   /* at holds them (and fwd is its figures) */
    double fwd[BOUND_NFIG];
    int nceil, ceil_fig[BOUND_NFIG];   /* the figures with a ceiling */
    Filter weight[BOUND_NAXES];
    int fn[BOUND_NAXES];         /* states of each weighting */
    double fA[BOUND_NAXES][FILTER_MAX_STATES * FILTER_MAX_STATES];
    double fB[BOUND_NAXES][FILTER_MAX_STATES], fC[BOUND_NAXES][FILTER_MAX_STATES], fD[BOUND_NAXES];
    /* the linear plant: x+ = Ad x + Bu u + Bw w, y = Cy x+ + Du u + Dw w+ */
    double Ad[NX][NX], Bu[NX][NMOUNT], Bw[NX][NWHEEL];
    double Cy[BOUND_NAXES][NX], Du[BOUND_NAXES][NMOUNT], Dw[BOUND_NAXES][NWHEEL];
    double c0[NMOUNT];           /* its mount damper slopes [N s/m] */
    /* the solve: the best point any evaluation met */
    double best_j, best_over, *best_r;
    long evals;
    BoundInfo *info;             /* of the solve under way */
};

static const IsoWeighting axis_weighting[BOUND_NAXES] = { ISO_WK, ISO_WE, ISO_WE };

static double now_cpu(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double dotq(const double *a, const double *b)
{
    double s = 0;
    for (int i = 0; i < NQ; i++) s += a[i] * b[i];
    return s;
}

static int linear_setup(Bound *b, char *err, size_t errlen)
{
    Linear lin;
    int rc = -1;
    gsl_matrix *Ad = gsl_matrix_alloc(NX, NX), *Bu = gsl_matrix_alloc(NX, NMOUNT), *Bw = gsl_matrix_alloc(NX, NWHEEL);
    if (!Ad || !Bu || !Bw || linear_new(&lin, b->s.model)) {
        snprintf(err, errlen, "out of memory");
        goto done;
    }
    if (linear_discretize(&lin, b->s.dt, Ad, Bu, Bw) == 0) {
        for (int i = 0; i < NX; i++) {
            for (int j = 0; j < NX; j++) b->Ad[i][j] = gsl_matrix_get(Ad, (size_t)i, (size_t)j);
            for (int j = 0; j < NMOUNT; j++) b->Bu[i][j] = gsl_matrix_get(Bu, (size_t)i, (size_t)j);
            for (int j = 0; j < NWHEEL; j++) b->Bw[i][j] = gsl_matrix_get(Bw, (size_t)i, (size_t)j);
        }
        for (int a = 0; a < BOUND_NAXES; a++) {
            for (int j = 0; j < NX; j++) b->Cy[a][j] = gsl_matrix_get(lin.Cy, (size_t)a, (size_t)j);
            for (int j = 0; j < NMOUNT; j++) b->Du[a][j] = gsl_matrix_get(lin.Du, (size_t)a, (size_t)j);
            for (int j = 0; j < NWHEEL; j++) b->Dw[a][j] = gsl_matrix_get(lin.Dw, (size_t)a, (size_t)j);
        }
        for (int i = 0; i < NMOUNT; i++) b->c0[i] = damper_slope0(&b->s.model->damper[E_MOUNT + i]);
        rc = 0;
    } else {
        snprintf(err, errlen, "the linear model could not be discretised at dt = %g s", b->s.dt);
    }
    linear_free(&lin);
done:
    gsl_matrix_free(Ad);
    gsl_matrix_free(Bu);
    gsl_matrix_free(Bw);
    return rc;
}

int bound_counts(unsigned axes, int iso, int f, const double base[])
{
    if (!axes) axes = (1u << BOUND_NAXES) - 1;
    return (f < BOUND_NAXES || iso) && (axes >> (f % BOUND_NAXES) & 1) && base[f] >= BOUND_ROUND_OFF;
}

int bound_check_actuator(const ActuatorCfg *act, char *err, size_t errlen)
{
    if (act->mode != ACT_SEMI_ACTIVE)
        return snprintf(err, errlen, "actuator.mode: the bound is the semi-active optimum; the actuator is not semi-active"), -1;
    if (act->lag > 0)
        return snprintf(err, errlen, "actuator.lag: the bound assumes a damper that follows at once (lag 0), not %g s", act->lag), -1;
    return 0;
}

Bound *bound_new(const BoundSpec *s, char *err, size_t errlen)
{
    assert(s->model && s->road && s->dt > 0);
    if (bound_check_actuator(&s->act, err, errlen)) return NULL;
    if (s->grid < 1 || s->nsteps < 1 || s->first < 0 || s->first >= s->nsteps) {
        snprintf(err, errlen, "the window holds no sample to count (%ld steps, settle of %ld)", s->nsteps, s->first);
        return NULL;
    }
    Bound *b = calloc(1, sizeof *b);
    if (!b) {
        snprintf(err, errlen, "out of memory");
        return NULL;
    }
    b->s = *s;
    b->nint = (s->nsteps + s->grid - 1) / s->grid;
    b->tied = s->base[BOUND_ROLL] < BOUND_ROUND_OFF;
    b->nper = b->tied ? NMOUNT / 2 : NMOUNT;
    b->nvar = b->nint * b->nper;
    b->ncount = s->nsteps - s->first;
    for (int f = 0; f < BOUND_NFIG; f++) {
        b->counted[f] = bound_counts(s->axes, s->iso, f, s->base);
        b->nfig += b->counted[f];
    }
    b->x = malloc(sizeof(double) * NX * (size_t)(s->nsteps + 1));
    b->y = malloc(sizeof(double) * BOUND_NFIG * (size_t)s->nsteps);
    b->ybar = malloc(sizeof(double) * BOUND_NFIG * (size_t)s->nsteps);
    b->best_r = malloc(sizeof(double) * (size_t)b->nvar);
    b->at = malloc(sizeof(double) * (size_t)b->nvar);
    if (!b->x || !b->y || !b->ybar || !b->best_r || !b->at) {
        snprintf(err, errlen, "out of memory for a schedule of %ld steps", s->nsteps);
        goto fail;
    }
    if (b->nfig == 0) {
        snprintf(err, errlen, "the reference does not move on any axis: there is nothing to reduce");
        goto fail;
    }
    for (int f = 0; f < BOUND_NFIG; f++) {
        if (s->ceiling[f] == 0) continue;
        if (!(s->ceiling[f] > 0 && isfinite(s->ceiling[f]))) {
            snprintf(err, errlen, "a ceiling on a figure must be a positive number, not %g", s->ceiling[f]);
            goto fail;
        }
        b->ceil_fig[b->nceil++] = f;
    }
    for (int a = 0; a < BOUND_NAXES; a++) {
        if (iso_weighting_design(&b->weight[a], axis_weighting[a], 1 / s->dt)) {
            snprintf(err, errlen, "dt: %g s is too coarse for the ISO 2631 weightings", s->dt);
            goto fail;
        }
        b->fn[a] = filter_state_space(&b->weight[a], b->fA[a], b->fB[a], b->fC[a], &b->fD[a]);
    }
    if (s->plant == BOUND_LINEAR && linear_setup(b, err, errlen)) goto fail;
    return b;
fail:
    bound_free(b);
    return NULL;
}

void bound_free(Bound *b)
{
    if (!b) return;
    free(b->x);
    free(b->y);
    free(b->ybar);
    free(b->best_r);
    free(b->at);
    free(b);
}

long bound_nvars(const Bound *b) { return b->nvar; }
long bound_intervals(const Bound *b) { return b->nint; }
int bound_tied(const Bound *b) { return b->tied; }
const double *bound_outputs(const Bound *b) { return b->y; }

/* ---- the step and its adjoint ------------------------------------------ */

/* Mount i's rate and passive force at state x, as sim_sensors finds them. */
static void mount_passive(const Model *m, const double *x, double v[NMOUNT], double p[NMOUNT])
{
    double rate[NELEM];
    model_deflections(m, x + NQ, (const double[NWHEEL]){ 0 }, rate);
    for (int i = 0; i < NMOUNT; i++) {
        v[i] = rate[E_MOUNT + i];
        p[i] = damper_force(&m->damper[E_MOUNT + i], v[i]);
    }
}

/* xbar += (d xdot / dx)' w and ubar += (d xdot / du)' w at (x, road, u):
 * the transpose of model_deriv's Jacobian, taken element by element. */
static void deriv_vjp(const Model *m, const ActuatorCfg *act, const double *x, const double road[NWHEEL],
                      const double u[NMOUNT], const double w[NX], double xbar[NX], double ubar[NMOUNT])
{
    const double *q = x, *qd = x + NQ;
    double wm[NQ];
    for (int j = 0; j < NQ; j++) {
        xbar[NQ + j] += w[j];          /* q' = qd */
        wm[j] = w[NQ + j] / m->mass[j];
    }
    for (int e = 0; e < NELEM; e++) {
        /* xdot[NQ + j] = -sum_e jac[e][j] f_e / mass[j] */
        double fbar = -dotq(m->jac[e], wm);
        if (fbar == 0) continue;
        double defl = dotq(m->jac[e], q), rate = dotq(m->jac[e], qd), dd, dr = 0;
        if (e < E_SUSP) {
            dd = tire_stiffness(&m->p, defl + road[e - E_TIRE]);
        } else if (e < E_MOUNT) {
            dd = m->k[e];
            dr = damper_slope(&m->damper[e], rate);
        } else {
            int i = e - E_MOUNT;
            double travel = defl - m->defl0[e], over = fabs(travel) - m->p.s_max;
            double passive = damper_force(&m->damper[e], rate), lo, hi, want = passive + u[i], dp, du = 0;
            actuator_band(act, passive, &lo, &hi);
            /* the ends of the band: soft x passive below for a positive passive force */
            if (want < lo) dp = passive >= 0 ? act->soft : act->hard;
            else if (want > hi) dp = passive >= 0 ? act->hard : act->soft;
            else dp = 1, du = 1;
            dd = m->k[e] + (over > 0 ? m->p.k_bumpstop : 0);
            dr = dp * damper_slope(&m->damper[e], rate);
            ubar[i] += fbar * du;
        }
        for (int j = 0; j < NQ; j++) {
            xbar[j] += fbar * dd * m->jac[e][j];
            xbar[NQ + j] += fbar * dr * m->jac[e][j];
        }
    }
}

/* The request of step k: u_i = (r_i - 1) passive_i at the step's start. */
static void request(const Bound *b, const double *x, const double *r, double u[NMOUNT])
{
    double v[NMOUNT], p[NMOUNT];
    if (b->s.plant == BOUND_NONLINEAR) {
        mount_passive(b->s.model, x, v, p);
    } else {
        for (int i = 0; i < NMOUNT; i++) p[i] = b->c0[i] * dotq(b->s.model->jac[E_MOUNT + i], x + NQ);
    }
    for (int i = 0; i < NMOUNT; i++) u[i] = (r[i] - 1) * p[i];
}

/* xbar += (du/dx)' ubar and rbar += (du/dr)' ubar. */
static void request_vjp(const Bound *b, const double *x, const double *r, const double ubar[NMOUNT], double *xbar,
                        double *rbar)
{
    const Model *m = b->s.model;
    for (int i = 0; i < NMOUNT; i++) {
        const double *jm = m->jac[E_MOUNT + i];
        double v = dotq(jm, x + NQ), p, dp;
        if (b->s.plant == BOUND_NONLINEAR) {
            p = damper_force(&m->damper[E_MOUNT + i], v);
            dp = damper_slope(&m->damper[E_MOUNT + i], v);
        } else {
            p = b->c0[i] * v;
            dp = b->c0[i];
        }
        rbar[i] += ubar[i] * p;
        for (int j = 0; j < NQ; j++) xbar[NQ + j] += ubar[i] * (r[i] - 1) * dp * jm[j];
    }
}

static const double *road_at(const Bound *b, long k) { return b->s.road + (size_t)k * NWHEEL; }

/* One step from x (in place) with request u; acc gets the cab
 * accelerations at the new state, as the simulation's metrics see them. */
static void plant_step(const Bound *b, long k, double *x, const double u[NMOUNT], double acc[BOUND_NAXES])
{
    const double *ra = road_at(b, k), *rb = road_at(b, k + 1);
    if (b->s.plant == BOUND_NONLINEAR) {
        double xdot[NX];
        model_step(b->s.model, x, ra, rb, &b->s.act, u, b->s.dt);
        model_deriv(b->s.model, x, rb, &b->s.act, u, xdot, NULL);
        for (int a = 0; a < BOUND_NAXES; a++) acc[a] = xdot[NQ + Q_ZC + a];
        return;
    }
    const double *w0 = b->s.model->road0;
    double xn[NX];
    for (int i = 0; i < NX; i++) {
        double s = 0;
        for (int j = 0; j < NX; j++) s += b->Ad[i][j] * x[j];
        for (int j = 0; j < NMOUNT; j++) s += b->Bu[i][j] * u[j];
        for (int j = 0; j < NWHEEL; j++) s += b->Bw[i][j] * (ra[j] - w0[j]);
        xn[i] = s;
    }
    memcpy(x, xn, sizeof xn);
    for (int a = 0; a < BOUND_NAXES; a++) {
        double s = 0;
        for (int j = 0; j < NX; j++) s += b->Cy[a][j] * x[j];
        for (int j = 0; j < NMOUNT; j++) s += b->Du[a][j] * u[j];
        for (int j = 0; j < NWHEEL; j++) s += b->Dw[a][j] * (rb[j] - w0[j]);
        acc[a] = s;
    }
}

/* The adjoint of plant_step k from state x (before the step) with request
 * u: given lam = dJ/dx+ (with the output's share already added through
 * accbar), writes dJ/dx into xbar (the request's path not included) and
 * adds dJ/du into ubar. */
static void plant_step_vjp(const Bound *b, long k, const double *x, const double u[NMOUNT],
                           const double *xnext, const double accbar[BOUND_NAXES], double lam[NX], double xbar[NX],
                           double ubar[NMOUNT])
{
    const double *ra = road_at(b, k), *rb = road_at(b, k + 1);
    const double h = b->s.dt;
    if (b->s.plant == BOUND_LINEAR) {
        for (int a = 0; a < BOUND_NAXES; a++) {
            for (int j = 0; j < NX; j++) lam[j] += b->Cy[a][j] * accbar[a];
            for (int j = 0; j < NMOUNT; j++) ubar[j] += b->Du[a][j] * accbar[a];
        }
        for (int j = 0; j < NX; j++) {
            double s = 0;
            for (int i = 0; i < NX; i++) s += b->Ad[i][j] * lam[i];
            xbar[j] = s;
        }
        for (int j = 0; j < NMOUNT; j++)
            for (int i = 0; i < NX; i++) ubar[j] += b->Bu[i][j] * lam[i];
        return;
    }
    const Model *m = b->s.model;
    const ActuatorCfg *act = &b->s.act;
    double w[NX] = { 0 };
    for (int a = 0; a < BOUND_NAXES; a++) w[NQ + Q_ZC + a] = accbar[a];
    deriv_vjp(m, act, xnext, rb, u, w, lam, ubar);     /* the output at the new state */

    /* x+ = x + h/6 (k1 + 2 k2 + 2 k3 + k4), ks = f(xs): back through the stages */
    static const int at[4] = { 0, 1, 1, 2 };
    static const double wk[4] = { 1.0 / 6, 1.0 / 3, 1.0 / 3, 1.0 / 6 }, frac[4] = { 0, 0.5, 0.5, 1 };
    ModelStages st;
    double kb[NX], xs[NX];
    model_stages(m, x, ra, rb, act, u, h, &st);
    memcpy(xbar, lam, sizeof(double) * NX);
    memset(xs, 0, sizeof xs);
    for (int s = 3; s >= 0; s--) {
        /* stage s feeds x+ with weight wk[s] and stage s + 1's start with frac[s + 1] */
        for (int i = 0; i < NX; i++) kb[i] = h * (wk[s] * lam[i] + (s < 3 ? frac[s + 1] * xs[i] : 0));
        memset(xs, 0, sizeof xs);
        deriv_vjp(m, act, st.x[s], st.road[at[s]], u, kb, xs, ubar);
        for (int i = 0; i < NX; i++) xbar[i] += xs[i];
    }
}

/* ---- the objective ----------------------------------------------------- */

/* The mounts in the order of params.h (FL, FR, RR, RL): the multiplier
 * each takes of its interval's row when the tracks are tied, its axle's. */
static const int axle_of[NMOUNT] = { 0, 0, 1, 1 };

static int var_of(const Bound *b, int mount) { return b->tied ? axle_of[mount] : mount; }

/* Step k's multiplier of every mount. */
static void sched(const Bound *b, const double *x, long k, double r[NMOUNT])
{
    const double *row = x + (k / b->s.grid) * b->nper;
    for (int i = 0; i < NMOUNT; i++) r[i] = row[var_of(b, i)];
}

void bound_schedule(const Bound *b, const double *x, double *r)
{
    for (long j = 0; j < b->nint; j++) sched(b, x, j * b->s.grid, r + j * NMOUNT);
}

void bound_variables(const Bound *b, const double *r, double *x)
{
    memset(x, 0, sizeof(double) * (size_t)b->nvar);
    for (long j = 0; j < b->nint; j++)
        for (int i = 0; i < NMOUNT; i++) x[j * b->nper + var_of(b, i)] += r[j * NMOUNT + i] * b->nper / NMOUNT;
}

/* The simulation of schedule r into b->x and b->y, and its figures into
 * b->fwd; nothing to do when the last pass was at r.  Returns 0, or -1 if
 * the state went non-finite. */
static int forward(Bound *b, const double *r)
{
    const long n = b->s.nsteps;
    if (b->at_ok && memcmp(b->at, r, sizeof(double) * (size_t)b->nvar) == 0) goto done;
    double sq[BOUND_NFIG] = { 0 }, u[NMOUNT], rk[NMOUNT];
    double *x = b->x;
    if (b->s.plant == BOUND_NONLINEAR) {
        memcpy(x, b->s.model->q0, sizeof(double) * NQ);
        memset(x + NQ, 0, sizeof(double) * NQ);
    } else {
        memset(x, 0, sizeof(double) * NX);
    }
    for (int a = 0; a < BOUND_NAXES; a++) filter_reset(&b->weight[a]);
    for (long k = 0; k < n; k++) {
        double *xk = x + (size_t)k * NX, *xn = xk + NX, *y = b->y + (size_t)k * BOUND_NFIG;
        memcpy(xn, xk, sizeof(double) * NX);
        sched(b, r, k, rk);
        request(b, xk, rk, u);
        plant_step(b, k, xn, u, y);
        for (int a = 0; a < BOUND_NAXES; a++) y[BOUND_NAXES + a] = filter_run(&b->weight[a], y[a]);
        if (k < b->s.first) continue;
        for (int g = 0; g < BOUND_NFIG; g++) sq[g] += y[g] * y[g];
    }
    for (int g = 0; g < BOUND_NFIG; g++) b->fwd[g] = sqrt(sq[g] / (double)b->ncount);
    memcpy(b->at, r, sizeof(double) * (size_t)b->nvar);
    b->at_ok = 1;
    b->evals++;
done:
    for (int g = 0; g < BOUND_NFIG; g++)
        if (!isfinite(b->fwd[g])) return -1;
    return 0;
}

/* grad = d(sum_f w_f fig_f)/dr at the forward pass at r (forward first):
 * one backward pass. */
static void adjoint(Bound *b, const double *r, const double w[BOUND_NFIG], double *grad)
{
    const long n = b->s.nsteps;
    const double *f = b->fwd, *x = b->x;
    double u[NMOUNT], rk[NMOUNT];
    /* dfig/dy for every counted sample, the weighted ones through the
     * weighting's adjoint (the transposed filter, backwards in time) */
    memset(b->ybar, 0, sizeof(double) * BOUND_NFIG * (size_t)n);
    for (long k = b->s.first; k < n; k++)
        for (int g = 0; g < BOUND_NFIG; g++)
            if (w[g] != 0 && f[g] > 0)
                b->ybar[(size_t)k * BOUND_NFIG + g] = w[g] * b->y[(size_t)k * BOUND_NFIG + g] / (f[g] * (double)b->ncount);
    for (int a = 0; a < BOUND_NAXES; a++) {
        double mu[FILTER_MAX_STATES] = { 0 }, nm[FILTER_MAX_STATES];
        int ns = b->fn[a];
        if (w[BOUND_NAXES + a] == 0) continue;
        for (long k = n - 1; k >= 0; k--) {
            double *yb = b->ybar + (size_t)k * BOUND_NFIG, yw = yb[BOUND_NAXES + a], s = b->fD[a] * yw;
            for (int i = 0; i < ns; i++) s += b->fB[a][i] * mu[i];
            yb[a] += s;
            for (int i = 0; i < ns; i++) {
                double t = b->fC[a][i] * yw;
                for (int l = 0; l < ns; l++) t += b->fA[a][l * ns + i] * mu[l];
                nm[i] = t;
            }
            memcpy(mu, nm, sizeof(double) * (size_t)ns);
        }
    }
    double lam[NX] = { 0 }, xbar[NX], ubar[NMOUNT], rbar[NMOUNT];
    memset(grad, 0, sizeof(double) * (size_t)b->nvar);
    for (long k = n - 1; k >= 0; k--) {
        const double *xk = x + (size_t)k * NX;
        double *gk = grad + (k / b->s.grid) * b->nper;
        memset(ubar, 0, sizeof ubar);
        memset(rbar, 0, sizeof rbar);
        sched(b, r, k, rk);
        request(b, xk, rk, u);
        plant_step_vjp(b, k, xk, u, xk + NX, b->ybar + (size_t)k * BOUND_NFIG, lam, xbar, ubar);
        request_vjp(b, xk, rk, ubar, xbar, rbar);
        for (int i = 0; i < NMOUNT; i++) gk[var_of(b, i)] += rbar[i];
        memcpy(lam, xbar, sizeof lam);
    }
}

double bound_eval(Bound *b, const double *r, double *grad, double fig[BOUND_NFIG])
{
    if (forward(b, r)) {
        if (fig) memcpy(fig, b->fwd, sizeof b->fwd);
        return NAN;
    }
    double j = 0, w[BOUND_NFIG];
    for (int g = 0; g < BOUND_NFIG; g++) {
        w[g] = b->counted[g] ? 1 / (b->nfig * b->s.base[g]) : 0;
        j += w[g] * b->fwd[g];
    }
    if (fig) memcpy(fig, b->fwd, sizeof b->fwd);
    if (grad) adjoint(b, r, w, grad);
    return j;
}

int bound_nceilings(const Bound *b) { return b->nceil; }

int bound_ceilings(Bound *b, const double *x, double *g, double *jac)
{
    if (forward(b, x)) return -1;
    for (int i = 0; i < b->nceil; i++) {
        int f = b->ceil_fig[i];
        double w[BOUND_NFIG] = { 0 };
        w[f] = 1 / b->s.ceiling[f];
        if (g) g[i] = b->fwd[f] * w[f] - 1;
        if (jac) adjoint(b, x, w, jac + (size_t)i * (size_t)b->nvar);
    }
    return 0;
}

double bound_over(const Bound *b, const double fig[BOUND_NFIG])
{
    double over = b->nceil ? -INFINITY : 0;
    for (int i = 0; i < b->nceil; i++) over = fmax(over, fig[b->ceil_fig[i]] / b->s.ceiling[b->ceil_fig[i]] - 1);
    return over;
}

/* ---- Ipopt ------------------------------------------------------------- */

/* Point (j1, over1) is better than (j0, over0): meeting the ceilings
 * first, then the lower J; of two that miss them, the nearer. */
static int better(double j1, double over1, double j0, double over0)
{
    int met1 = over1 <= BOUND_CEILING_TOL, met0 = over0 <= BOUND_CEILING_TOL;
    if (!isfinite(j1)) return 0;
    if (met1 != met0) return met1;
    return met1 ? j1 < j0 : over1 < over0;
}

static void keep_best(Bound *b, const double *r, double j, const double fig[BOUND_NFIG])
{
    double over = bound_over(b, fig);
    if (better(j, over, b->best_j, b->best_over)) {
        b->best_j = j;
        b->best_over = over;
        memcpy(b->best_r, r, sizeof(double) * (size_t)b->nvar);
    }
}

static Bool ip_f(Index n, Number *x, Bool new_x, Number *obj, UserDataPtr ud)
{
    Bound *b = ud;
    double fig[BOUND_NFIG];
    (void)n, (void)new_x;
    *obj = bound_eval(b, x, NULL, fig);
    keep_best(b, x, *obj, fig);
    return isfinite(*obj);
}

static Bool ip_grad(Index n, Number *x, Bool new_x, Number *g, UserDataPtr ud)
{
    (void)n, (void)new_x;
    return isfinite(bound_eval(ud, x, g, NULL));
}

static Bool ip_g(Index n, Number *x, Bool new_x, Index m, Number *g, UserDataPtr ud)
{
    (void)n, (void)new_x, (void)m;
    return bound_ceilings(ud, x, g, NULL) == 0;
}

/* Dense: every multiplier moves every figure. */
static Bool ip_jac(Index n, Number *x, Bool new_x, Index m, Index nele, Index *ir, Index *jc, Number *v,
                   UserDataPtr ud)
{
    (void)new_x, (void)nele;
    if (v) return bound_ceilings(ud, x, NULL, v) == 0;
    for (Index i = 0; i < m; i++)
        for (Index j = 0; j < n; j++) ir[i * n + j] = i, jc[i * n + j] = j;
    return TRUE;
}

/* Never called with a limited-memory Hessian, but Ipopt 3.11 wants one. */
static Bool ip_h(Index n, Number *x, Bool new_x, Number of, Index m, Number *lam, Bool new_lam, Index nele,
                 Index *ir, Index *jc, Number *v, UserDataPtr ud)
{
    (void)n, (void)x, (void)new_x, (void)of, (void)m, (void)lam, (void)new_lam, (void)nele, (void)ir, (void)jc,
        (void)v, (void)ud;
    return FALSE;
}

static Bool ip_iter(Index alg_mod, Index iter, Number obj, Number inf_pr, Number inf_du, Number mu, Number d_norm,
                    Number reg, Number alpha_du, Number alpha_pr, Index ls, UserDataPtr ud)
{
    (void)alg_mod, (void)obj, (void)inf_pr, (void)inf_du, (void)mu, (void)d_norm, (void)reg, (void)alpha_du,
        (void)alpha_pr, (void)ls;
    ((Bound *)ud)->info->iterations = iter;
    return TRUE;
}

/* The start is a good schedule (a controller's), mostly at the band's ends:
 * the interior point method should move it a little inside, not to the
 * middle of the box, and start its barrier low.  Measured on 3 s of the
 * class A road (docs/controllers.md): these reach J 0.443 in 200
 * iterations where Ipopt's defaults (0.01, 0.1, monotone) reach 0.465. */
#define BOUND_PUSH 1e-3
#define BOUND_MUMPS_QAMD 6    /* Ipopt's mumps_pivot_order for QAMD */
#define BOUND_MU_INIT 1e-3

int bound_solve(Bound *b, double *r, const BoundSolveCfg *cfg, BoundInfo *info)
{
    BoundInfo local;
    BoundInfo *in = info ? info : &local;
    double *lo = malloc(sizeof(double) * (size_t)b->nvar), *hi = malloc(sizeof(double) * (size_t)b->nvar);
    double *x = malloc(sizeof(double) * (size_t)b->nvar);
    IpoptProblem nlp = NULL;
    int rc = -1;
    memset(in, 0, sizeof *in);
    double t0 = now_cpu();
    b->best_j = b->best_over = INFINITY;
    b->evals = 0;
    int m = b->nceil;
    double glo[BOUND_NFIG], ghi[BOUND_NFIG] = { 0 }, fig[BOUND_NFIG];
    for (int i = 0; i < m; i++) glo[i] = -2e19;     /* below Ipopt's -1e19: no lower end */
    if (!lo || !hi || !x) goto done;
    for (long i = 0; i < b->nvar; i++) {
        bound_box(&b->s, &lo[i], &hi[i]);
        x[i] = fmin(hi[i], fmax(lo[i], r[i]));
    }
    in->j_start = bound_eval(b, x, NULL, fig);
    keep_best(b, x, in->j_start, fig);
    if (!isfinite(in->j_start)) goto done;
    nlp = CreateIpoptProblem((Index)b->nvar, lo, hi, m, glo, ghi, (Index)(m * b->nvar), 0, 0, ip_f, ip_g, ip_grad,
                             ip_jac, ip_h);
    if (!nlp) goto done;
    AddIpoptStrOption(nlp, "hessian_approximation", "limited-memory");
    AddIpoptStrOption(nlp, "sb", "yes");
    AddIpoptIntOption(nlp, "print_level", 0);
    AddIpoptIntOption(nlp, "max_iter", cfg->max_iter);
    AddIpoptNumOption(nlp, "tol", cfg->tol);
    AddIpoptNumOption(nlp, "bound_push", BOUND_PUSH);
    AddIpoptNumOption(nlp, "bound_frac", BOUND_PUSH);
    AddIpoptNumOption(nlp, "mu_init", BOUND_MU_INIT);
    AddIpoptStrOption(nlp, "mu_strategy", "adaptive");
    AddIpoptNumOption(nlp, "constr_viol_tol", BOUND_CEILING_TOL);
    /* the ceilings' rows are dense: with MUMPS's automatic ordering one
     * front took every variable (1 GB on 12000 multipliers, and the
     * contained process's memory limit ended the solve); the quasi-dense
     * AMD orders them last, and costs the box-only program nothing */
    AddIpoptIntOption(nlp, "mumps_pivot_order", BOUND_MUMPS_QAMD);
    /* a tied variable carries two mounts' gradient: halving J keeps Ipopt's
     * steps those of the untied program on a symmetric schedule */
    AddIpoptNumOption(nlp, "obj_scaling_factor", (double)b->nper / NMOUNT);
    SetIntermediateCallback(nlp, ip_iter);
    b->info = in;
    double obj;
    in->status = IpoptSolve(nlp, x, NULL, &obj, NULL, NULL, NULL, b);
    /* Ipopt relaxes the bounds by a few 1e-8: back into the box */
    for (long i = 0; i < b->nvar; i++) r[i] = fmin(hi[i], fmax(lo[i], b->best_r[i]));
    in->j = bound_eval(b, r, NULL, in->fig);
    in->over = bound_over(b, in->fig);
    rc = 0;
done:
    in->evaluations = b->evals;
    in->cpu_s = now_cpu() - t0;
    if (nlp) FreeIpoptProblem(nlp);
    free(lo);
    free(hi);
    free(x);
    return rc;
}

int bound_solve_starts(Bound *b, double *const *x, int n, const BoundSolveCfg *cfg, int scout_iter,
                       BoundInfo *scout, BoundInfo *info)
{
    assert(n >= 1 && scout_iter >= 0);
    BoundSolveCfg first = { n > 1 && scout_iter < cfg->max_iter ? scout_iter : cfg->max_iter, cfg->tol };
    double cpu = 0;
    long evals = 0;
    int best = -1;
    for (int i = 0; i < n; i++) {
        if (bound_solve(b, x[i], &first, &scout[i]) == 0 &&
            (best < 0 || better(scout[i].j, scout[i].over, scout[best].j, scout[best].over)))
            best = i;
        cpu += scout[i].cpu_s;
        evals += scout[i].evaluations;
    }
    *info = scout[best < 0 ? 0 : best];
    if (best >= 0 && first.max_iter < cfg->max_iter) {
        /* the winner goes on from where its scout stopped, to the cap */
        BoundSolveCfg rest = { cfg->max_iter - first.max_iter, cfg->tol };
        BoundInfo more;
        if (bound_solve(b, x[best], &rest, &more) == 0) {
            info->status = more.status;
            info->iterations += more.iterations;
            info->j = more.j;
            info->over = more.over;
            memcpy(info->fig, more.fig, sizeof more.fig);
        }
        cpu += more.cpu_s;
        evals += more.evaluations;
    }
    info->cpu_s = cpu;
    info->evaluations = evals;
    return best;
}

/* Ipopt's ApplicationReturnStatus codes (IpReturnCodes_inc.h) a solve
 * can end with, in words. */
static const struct {
    int status;
    const char *text;
} status_text[] = {
    { Solve_Succeeded, "converged" },
    { Solved_To_Acceptable_Level, "converged to an acceptable level" },
    { Infeasible_Problem_Detected, "found the ceilings locally infeasible" },
    { Search_Direction_Becomes_Too_Small, "stopped: its step became too small" },
    { Diverging_Iterates, "stopped: the iterates diverged" },
    { Maximum_Iterations_Exceeded, "stopped at the iteration cap" },
    { Restoration_Failed, "stopped: its restoration phase failed" },
    { Error_In_Step_Computation, "stopped: a step could not be computed" },
    { Invalid_Number_Detected, "stopped: a simulation went non-finite" },
    { Insufficient_Memory, "stopped: out of memory" },
};

const char *bound_status_text(int status)
{
    for (size_t i = 0; i < sizeof status_text / sizeof status_text[0]; i++)
        if (status_text[i].status == status) return status_text[i].text;
    return "stopped on an Ipopt error";
}

void bound_box(const BoundSpec *s, double *lo, double *hi)
{
    /* the linear plant has no clip: its box is the band */
    double reach = s->plant == BOUND_NONLINEAR ? BOUND_REACH * (s->act.hard - s->act.soft) : 0;
    *lo = s->act.soft - reach;
    *hi = s->act.hard + reach;
}

/* ---- the replay -------------------------------------------------------- */

typedef struct Replay {
    double *r;
    long nint, grid;
    BoundEmit emit;
    void *ud;
} Replay;

static int replay_step(Ctrl *c, const Sensors *s, double u[NMOUNT])
{
    const Replay *p = c->state;
    long j = lround(s->t / s->dt) / p->grid;
    const double *r = p->r + (j < p->nint ? j : p->nint - 1) * NMOUNT;
    for (int i = 0; i < NMOUNT; i++) u[i] = (r[i] - 1) * s->mount_passive[i];
    return 0;
}

static void replay_free(Ctrl *c)
{
    Replay *p = c->state;
    free(p->r);
    free(p);
}

static void replay_emit(Ctrl *c, Emit *e)
{
    const Replay *p = c->state;
    if (p->emit) p->emit(p->ud, e);
}

static const CtrlOps replay_ops = { replay_step, NULL, replay_free, replay_emit };

Ctrl *bound_replay_new(const double *r, long nint, long grid, BoundEmit emit, void *ud)
{
    assert(nint > 0 && grid > 0);
    Replay *p = calloc(1, sizeof *p);
    Ctrl *c = NULL;
    if (p && (p->r = malloc(sizeof(double) * NMOUNT * (size_t)nint))) {
        memcpy(p->r, r, sizeof(double) * NMOUNT * (size_t)nint);
        *p = (Replay){ p->r, nint, grid, emit, ud };
        c = ctrl_new(&replay_ops, p, "bound");
    }
    if (!c && p) {
        free(p->r);
        free(p);
    }
    return c;
}
