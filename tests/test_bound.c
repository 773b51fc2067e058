/*
 * test_bound.c -- the semi-active optimum (bound.c): its forward pass is
 * the simulation's, its gradient the derivative of its objective, its
 * optimum is reached by a second method too, and the schedule it finds
 * does in the simulation what it predicted, inside the band; with
 * ceilings on figures it meets them where they can be met, and comes
 * nearer to them where they cannot.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bound.h"
#include "builtin.h"
#include "qp.h"
#include "sim.h"
#include "testutil.h"

/* A short class-A road with passive and pid: its road heights, the
 * passive figures and the sim (the caller frees both). */
typedef struct Case {
    Sim *sim;
    double *road;
    long n;
    double base[BOUND_NFIG];
} Case;

typedef struct Rec {
    double *road;
    long k;
} Rec;

static int record(void *ud, Sim *sim)
{
    Rec *r = ud;
    Sensors s;
    sim_sensors(sim, sim_lane(sim, 0), &s);
    memcpy(r->road + (size_t)++r->k * NWHEEL, s.road, sizeof s.road);
    return 0;
}

static void figures_of(const Lane *l, double fig[BOUND_NFIG])
{
    MetricsResult r;
    metrics_result(&l->metrics, &r);
    for (int a = 0; a < BOUND_NAXES; a++) fig[a] = r.rms[a], fig[BOUND_NAXES + a] = r.wrms[a];
}

static int case_open_road(Case *c, double duration, double settle, const char *const *road)
{
    Scenario s;
    char err[256];
    int status;
    scenario_default(&s);
    for (; road && *road; road++) CHECK(scenario_set_text(&s, *road, err, sizeof err) == 0, "%s: %s", *road, err);
    s.duration = duration;
    s.settle = settle;
    s.ncontrollers = 0;
    scenario_add_controller(&s, "passive", err, sizeof err);
    scenario_add_controller(&s, "pid", err, sizeof err);
    memset(c, 0, sizeof *c);
    c->sim = sim_build(&s, NULL, NULL, &status, err, sizeof err);
    CHECK(c->sim != NULL, "sim: %s", err);
    if (!c->sim) return -1;
    c->n = lround(duration / s.dt);
    c->road = malloc(sizeof(double) * NWHEEL * (size_t)(c->n + 1));
    Rec rec = { c->road, 0 };
    Sensors s0;
    sim_sensors(c->sim, sim_lane(c->sim, 0), &s0);
    memcpy(c->road, s0.road, sizeof s0.road);
    CHECK(sim_run(c->sim, record, &rec) == 0, "the case runs");
    figures_of(sim_lane(c->sim, 0), c->base);
    return 0;
}

static int case_open(Case *c, double duration, double settle) { return case_open_road(c, duration, settle, NULL); }

static void case_close(Case *c)
{
    sim_free(c->sim);
    free(c->road);
}

static BoundSpec spec_of(const Case *c, BoundPlant plant, long grid, int iso)
{
    const Scenario *s = sim_scenario(c->sim);
    BoundSpec b = { .model = sim_model(c->sim), .act = s->actuator, .plant = plant, .dt = s->dt,
                    .nsteps = c->n, .road = c->road, .grid = grid, .iso = iso };
    b.first = lround(s->settle / s->dt) - 1;
    memcpy(b.base, c->base, sizeof b.base);
    return b;
}

/* The passive schedule (r = 1) gives the passive lane's figures: the
 * forward pass is the simulation's own, to round-off. */
static void test_forward_is_the_sim(void)
{
    Case c;
    char err[256];
    if (case_open(&c, 2, 0.5)) return;
    BoundSpec sp = spec_of(&c, BOUND_NONLINEAR, 5, 1);
    Bound *b = bound_new(&sp, err, sizeof err);
    CHECK(b != NULL, "bound_new: %s", err);
    double *r = malloc(sizeof(double) * (size_t)bound_nvars(b)), fig[BOUND_NFIG];
    for (long i = 0; i < bound_nvars(b); i++) r[i] = 1;
    double j = bound_eval(b, r, NULL, fig);
    CHECK_NEAR(j, 1.0, 1e-12, "J of the passive schedule against passive");
    for (int f = 0; f < BOUND_NFIG; f++) CHECK_REL(fig[f], c.base[f], 1e-12, "a passive figure, bound vs sim");
    free(r);
    bound_free(b);
    case_close(&c);
}

/* The adjoint gradient against central differences, on both plants, with
 * the weighted figures, at a schedule inside the band where the clip and
 * the band's ends are met as the road goes.  tied: a reference without
 * roll (roll's figures zeroed), so that left and right share a multiplier. */
static void test_gradient(BoundPlant plant, int tied)
{
    Case c;
    char err[256];
    if (case_open(&c, 1.5, 0.3)) return;
    BoundSpec sp = spec_of(&c, plant, 10, 1);
    if (tied) sp.base[BOUND_ROLL] = sp.base[BOUND_NAXES + BOUND_ROLL] = 0;
    Bound *b = bound_new(&sp, err, sizeof err);
    CHECK(b != NULL, "bound_new: %s", err);
    CHECK(bound_tied(b) == tied, "left and right tied exactly when the reference does not roll");
    CHECK(bound_nvars(b) == bound_intervals(b) * (tied ? NMOUNT / 2 : NMOUNT), "the variables of %s schedule",
          tied ? "a tied" : "an untied");
    long n = bound_nvars(b);
    double *r = malloc(sizeof(double) * (size_t)n), *g = malloc(sizeof(double) * (size_t)n);
    srand(7);
    for (long i = 0; i < n; i++) r[i] = 0.4 + 2.2 * rand() / (double)RAND_MAX;
    bound_eval(b, r, g, NULL);
    double worst = 0, gmax = 0;
    for (long i = 0; i < n; i++) gmax = fmax(gmax, fabs(g[i]));
    /* The band's clip makes J piecewise smooth: a difference whose step
     * crosses a kink is off, so each entry takes the better of two steps,
     * and only an entry wrong at both counts. */
    static const double steps[2] = { 1e-5, 1e-6 };
    for (long i = 0; i < n; i += 7) {
        double keep = r[i], err = INFINITY;
        for (int s = 0; s < 2; s++) {
            r[i] = keep + steps[s];
            double jp = bound_eval(b, r, NULL, NULL);
            r[i] = keep - steps[s];
            double jm = bound_eval(b, r, NULL, NULL);
            err = fmin(err, fabs((jp - jm) / (2 * steps[s]) - g[i]));
        }
        r[i] = keep;
        worst = fmax(worst, err / gmax);
    }
    printf("gradient (%s plant%s): %ld multipliers, largest |dJ/dr| %.3g, worst |fd - adjoint| / max %.2g\n",
           plant == BOUND_LINEAR ? "linear" : "nonlinear", tied ? ", tied" : "", n, gmax, worst);
    CHECK(gmax > 1e-6, "the gradient is not zero");
    CHECK(worst < 1e-5, "adjoint gradient = finite differences (worst %g of the largest entry)", worst);
    free(r);
    free(g);
    bound_free(b);
    case_close(&c);
}

/* Each ceiling's gradient (bound_ceilings) against central differences of
 * its value, on the nonlinear truck with a raw and a weighted figure
 * capped, between evaluations of J that share the forward pass. */
static void test_ceiling_gradient(void)
{
    Case c;
    char err[256];
    if (case_open(&c, 1.5, 0.3)) return;
    BoundSpec sp = spec_of(&c, BOUND_NONLINEAR, 10, 1);
    sp.ceiling[BOUND_PITCH] = 0.5 * c.base[BOUND_PITCH];
    sp.ceiling[BOUND_NAXES + BOUND_ROLL] = 0.7 * c.base[BOUND_NAXES + BOUND_ROLL];
    Bound *b = bound_new(&sp, err, sizeof err);
    CHECK(b != NULL && bound_nceilings(b) == 2, "two ceilings: %s", b ? "" : err);
    long n = bound_nvars(b);
    double *r = malloc(sizeof(double) * (size_t)n), *jac = malloc(sizeof(double) * 2 * (size_t)n);
    double *gj = malloc(sizeof(double) * (size_t)n), g[2], fig[BOUND_NFIG];
    srand(11);
    for (long i = 0; i < n; i++) r[i] = 0.4 + 2.2 * rand() / (double)RAND_MAX;
    bound_eval(b, r, gj, fig);
    CHECK(bound_ceilings(b, r, g, jac) == 0, "the ceilings evaluate");
    CHECK_NEAR(g[0], fig[BOUND_PITCH] / sp.ceiling[BOUND_PITCH] - 1, 1e-12, "the pitch ceiling's value");
    CHECK_NEAR(g[1], fig[BOUND_NAXES + BOUND_ROLL] / sp.ceiling[BOUND_NAXES + BOUND_ROLL] - 1, 1e-12,
               "the weighted roll ceiling's value");
    CHECK_NEAR(bound_over(b, fig), fmax(g[0], g[1]), 1e-12, "bound_over is the larger excess");
    double worst = 0, gmax = 0;
    for (int row = 0; row < 2; row++) {
        const double *jr = jac + (size_t)row * (size_t)n;
        double rowmax = 0;
        for (long i = 0; i < n; i++) rowmax = fmax(rowmax, fabs(jr[i]));
        gmax = fmax(gmax, rowmax);
        static const double steps[2] = { 1e-5, 1e-6 };
        for (long i = row; i < n; i += 5) {
            double keep = r[i], e = INFINITY, gp[2], gm[2];
            for (int s = 0; s < 2; s++) {
                r[i] = keep + steps[s];
                bound_ceilings(b, r, gp, NULL);
                r[i] = keep - steps[s];
                bound_ceilings(b, r, gm, NULL);
                e = fmin(e, fabs((gp[row] - gm[row]) / (2 * steps[s]) - jr[i]));
            }
            r[i] = keep;
            worst = fmax(worst, e / rowmax);
        }
    }
    printf("ceiling gradients: largest entry %.3g, worst |fd - adjoint| / max %.2g\n", gmax, worst);
    CHECK(gmax > 1e-6, "the ceilings' gradients are not zero");
    CHECK(worst < 1e-5, "ceiling gradients = finite differences (worst %g of the row's largest entry)", worst);
    /* J's gradient after the ceilings' passes is still J's */
    double *gj2 = malloc(sizeof(double) * (size_t)n), d = 0;
    bound_eval(b, r, gj2, NULL);
    for (long i = 0; i < n; i++) d = fmax(d, fabs(gj2[i] - gj[i]));
    CHECK(d == 0, "J's gradient is the same before and after the ceilings' (%g)", d);
    free(r), free(jac), free(gj), free(gj2);
    bound_free(b);
    case_close(&c);
}

/* With ceilings: one the unconstrained optimum misses but the schedule can
 * meet is met, at some cost in J; one no damper can meet (heave at a
 * hundredth of passive) is missed by less than the start missed it, and
 * the result says so. */
static void test_ceilings(void)
{
    Case c;
    char err[256];
    if (case_open(&c, 1.5, 0.3)) return;
    BoundSpec sp = spec_of(&c, BOUND_NONLINEAR, 10, 0);
    BoundSolveCfg cfg = { 40, 1e-6 };
    BoundInfo free_info, cap_info, far_info;
    static const double bad[] = { -0.1, NAN, INFINITY };
    for (int i = 0; i < 3; i++) {
        sp.ceiling[BOUND_PITCH] = bad[i];
        Bound *no = bound_new(&sp, err, sizeof err);
        CHECK(no == NULL && strstr(err, "ceiling"), "a ceiling of %g refused: %s", bad[i], no ? "(accepted)" : err);
        bound_free(no);
    }
    sp.ceiling[BOUND_PITCH] = 0;
    Bound *b = bound_new(&sp, err, sizeof err);
    long n = bound_nvars(b);
    double *r = malloc(sizeof(double) * (size_t)n);
    for (long i = 0; i < n; i++) r[i] = 1;
    bound_solve(b, r, &cfg, &free_info);
    bound_free(b);

    /* heave 10 % below what the free optimum left it at */
    sp.ceiling[BOUND_HEAVE] = 0.9 * free_info.fig[BOUND_HEAVE];
    b = bound_new(&sp, err, sizeof err);
    for (long i = 0; i < n; i++) r[i] = 1;
    bound_solve(b, r, &cfg, &cap_info);
    printf("ceilings: free J %.4f heave %.4f; heave at most %.4f: J %.4f heave %.4f (over %.2g)\n", free_info.j,
           free_info.fig[BOUND_HEAVE], sp.ceiling[BOUND_HEAVE], cap_info.j, cap_info.fig[BOUND_HEAVE], cap_info.over);
    CHECK(cap_info.over <= BOUND_CEILING_TOL, "a ceiling within reach is met (over %g)", cap_info.over);
    CHECK(cap_info.fig[BOUND_HEAVE] <= sp.ceiling[BOUND_HEAVE] * (1 + BOUND_CEILING_TOL), "heave under its ceiling");
    CHECK(cap_info.j > free_info.j, "the ceiling costs J (%.4f against %.4f free)", cap_info.j, free_info.j);
    CHECK_REL(bound_eval(b, r, NULL, NULL), cap_info.j, 1e-12, "the variables hold the result");
    bound_free(b);

    sp.ceiling[BOUND_HEAVE] = 0.01 * c.base[BOUND_HEAVE];
    b = bound_new(&sp, err, sizeof err);
    for (long i = 0; i < n; i++) r[i] = 1;
    bound_solve(b, r, &cfg, &far_info);
    double start_over = 1 / 0.01 - 1;    /* passive's heave against a hundredth of it */
    printf("  heave at most a hundredth of passive: over %.2f (the start %.2f), heave %.4f\n", far_info.over,
           start_over, far_info.fig[BOUND_HEAVE]);
    CHECK(far_info.over > BOUND_CEILING_TOL, "an unreachable ceiling is reported missed (over %g)", far_info.over);
    CHECK(far_info.over < start_over, "the result is nearer to it than the start (%g, %g)", far_info.over, start_over);
    free(r);
    bound_free(b);
    case_close(&c);
}

/* The optimum on the nonlinear truck: below passive and pid, replayed in a
 * fresh simulation of the same road as predicted (test_bound_roads checks
 * the band on the paper roads). */
static void test_solve_and_replay(void)
{
    Case c;
    char err[256];
    int status;
    if (case_open(&c, 2.5, 0.5)) return;
    double pid[BOUND_NFIG];
    figures_of(sim_lane(c.sim, 1), pid);
    BoundSpec sp = spec_of(&c, BOUND_NONLINEAR, 5, 0);
    Bound *b = bound_new(&sp, err, sizeof err);
    long n = bound_nvars(b);
    double *r = malloc(sizeof(double) * (size_t)n);
    for (long i = 0; i < n; i++) r[i] = 1;
    BoundSolveCfg cfg = { 60, 1e-6 };
    BoundInfo info;
    CHECK(bound_solve(b, r, &cfg, &info) == 0, "the solve starts");
    double j_pid = 0;
    for (int a = 0; a < BOUND_NAXES; a++) j_pid += pid[a] / c.base[a] / BOUND_NAXES;
    printf("solve: status %d, %ld multipliers, J %.4f -> %.4f (pid %.4f), %d iterations, %ld evaluations, %.2f s CPU\n",
           info.status, n, info.j_start, info.j, j_pid, info.iterations, info.evaluations, info.cpu_s);
    CHECK(info.j < j_pid, "the bound (%g) is below pid (%g)", info.j, j_pid);
    double lo, hi;
    bound_box(&sp, &lo, &hi);
    int out = 0;
    for (long i = 0; i < n; i++) out += !(r[i] >= lo && r[i] <= hi);
    CHECK(out == 0, "every multiplier inside the box (%d outside)", out);

    /* the replay: a new simulation of the same scenario, the schedule a lane */
    Sim *sim = sim_build(sim_scenario(c.sim), NULL, NULL, &status, err, sizeof err);
    int lane = sim_add_lane(sim, bound_replay_new(r, bound_intervals(b), sp.grid, NULL, NULL));
    CHECK(sim_run(sim, NULL, NULL) == 0, "the replay runs");
    double fig[BOUND_NFIG], pas[BOUND_NFIG], jr = 0;
    figures_of(sim_lane(sim, lane), fig);
    figures_of(sim_lane(sim, 0), pas);
    for (int a = 0; a < BOUND_NAXES; a++) jr += fig[a] / pas[a] / BOUND_NAXES;
    printf("replay: J %.6f predicted %.6f\n", jr, info.j);
    CHECK_REL(jr, info.j, 0.01, "replayed J = predicted J within 1 %");
    sim_free(sim);
    free(r);
    bound_free(b);
    case_close(&c);
}

/* Several starts (bound_solve_starts): each start's scout is the single
 * solve with the scout's budget, the winner is the best of them, and it
 * goes on from there, so that the result is never worse than the best
 * single start. */
static void test_starts(void)
{
    enum { NSTART = 3, SCOUT = 6, CAP = 18 };
    static const double level[NSTART] = { 1.0, 0.5, 2.0 };    /* passive, soft, hard-ish */
    Case c;
    char err[256];
    if (case_open(&c, 1.5, 0.3)) return;
    BoundSpec sp = spec_of(&c, BOUND_NONLINEAR, 10, 0);
    Bound *b = bound_new(&sp, err, sizeof err);
    long n = bound_nvars(b);
    double *x[NSTART], *one = malloc(sizeof(double) * (size_t)n), single[NSTART];
    BoundSolveCfg scout_cfg = { SCOUT, 1e-6 }, cfg = { CAP, 1e-6 };
    BoundInfo scout[NSTART], info;
    int argmin = 0;
    for (int i = 0; i < NSTART; i++) {
        x[i] = malloc(sizeof(double) * (size_t)n);
        for (long k = 0; k < n; k++) x[i][k] = one[k] = level[i];
        bound_solve(b, one, &scout_cfg, &info);
        single[i] = info.j;
        if (single[i] < single[argmin]) argmin = i;
    }
    int win = bound_solve_starts(b, x, NSTART, &cfg, SCOUT, scout, &info);
    printf("starts: single J %.4f %.4f %.4f after %d iterations; several: start %d wins, J %.4f after %d\n", single[0],
           single[1], single[2], SCOUT, win, info.j, info.iterations);
    CHECK(win == argmin, "the winner is the best scout (%d, not %d)", win, argmin);
    for (int i = 0; i < NSTART; i++)
        CHECK_REL(scout[i].j, single[i], 1e-12, "a scout is the single start with the scout's budget");
    CHECK(info.j <= single[argmin], "several starts (%.6f) no worse than the best single one (%.6f)", info.j,
          single[argmin]);
    CHECK(info.iterations > SCOUT, "the winner went on past its scout (%d iterations)", info.iterations);
    double jx = bound_eval(b, x[win], NULL, NULL);
    CHECK_REL(jx, info.j, 1e-12, "the winner's variables hold the result");
    for (int i = 0; i < NSTART; i++) free(x[i]);
    free(one);
    bound_free(b);
    case_close(&c);
}

/* A bump across both tracks: passive does not roll, so left and right are
 * tied, and from a start that treats them differently the schedule found
 * rolls the cab no more than passive does, while it lowers heave and
 * pitch. */
static void test_symmetric_road(void)
{
    static const char *const bump[] = { "road.kind=bump", "road.side=both", "road.speed=15", "road.bump_at=0.3",
                                        NULL };
    Case c;
    char err[256];
    if (case_open_road(&c, 1.5, 0.2, bump)) return;
    BoundSpec sp = spec_of(&c, BOUND_NONLINEAR, 10, 0);
    printf("bump: passive roll RMS %.3g rad/s^2\n", sp.base[BOUND_ROLL]);
    CHECK(sp.base[BOUND_ROLL] < BOUND_ROUND_OFF, "passive does not roll on it (%g)", sp.base[BOUND_ROLL]);
    Bound *b = bound_new(&sp, err, sizeof err);
    CHECK(bound_tied(b), "left and right are tied");
    long nint = bound_intervals(b);
    double *r = malloc(sizeof(double) * NMOUNT * (size_t)nint), *x = malloc(sizeof(double) * NMOUNT * (size_t)nint);
    srand(3);
    for (long j = 0; j < nint; j++)      /* left soft, right hard, and noise (FL, FR, RR, RL) */
        for (int i = 0; i < NMOUNT; i++) r[j * NMOUNT + i] = (i == 0 || i == 3 ? 0.5 : 2.5) + 0.2 * rand() / (double)RAND_MAX;
    bound_variables(b, r, x);
    BoundSolveCfg cfg = { 20, 1e-6 };
    BoundInfo info;
    CHECK(bound_solve(b, x, &cfg, &info) == 0, "the solve starts");
    printf("  bound J %.4f: heave %.4f pitch %.4f (passive %.4f %.4f), roll %.3g\n", info.j, info.fig[BOUND_HEAVE],
           info.fig[BOUND_PITCH], sp.base[BOUND_HEAVE], sp.base[BOUND_PITCH], info.fig[BOUND_ROLL]);
    CHECK(info.j < 0.95, "the bound lowers heave and pitch (J %g)", info.j);
    CHECK(info.fig[BOUND_ROLL] < BOUND_ROUND_OFF, "its cab does not roll (%g rad/s^2)", info.fig[BOUND_ROLL]);
    bound_schedule(b, x, r);
    int asym = 0;
    for (long j = 0; j < nint; j++) asym += r[j * NMOUNT] != r[j * NMOUNT + 1] || r[j * NMOUNT + 2] != r[j * NMOUNT + 3];
    CHECK(asym == 0, "every axle's two mounts share their multiplier (%d intervals differ)", asym);
    free(r);
    free(x);
    bound_free(b);
    case_close(&c);
}

/* J and the figures of schedule r by the forward pass alone, and the
 * sensitivities S of every counted output to every multiplier by forward
 * differences: what the second method sees of the problem. */
static double sensitivities(Bound *b, const BoundSpec *sp, double *r, double *S, double fig[BOUND_NFIG])
{
    long n = bound_nvars(b), m = (sp->nsteps - sp->first) * BOUND_NAXES;
    const double h = 1e-5;
    double j = bound_eval(b, r, NULL, fig);
    double *y0 = malloc(sizeof(double) * (size_t)m);
    for (long k = 0; k < m; k++) y0[k] = bound_outputs(b)[(sp->first + k / BOUND_NAXES) * BOUND_NFIG + k % BOUND_NAXES];
    for (long i = 0; i < n; i++) {
        double keep = r[i];
        r[i] = keep + h;
        bound_eval(b, r, NULL, NULL);
        r[i] = keep;
        for (long k = 0; k < m; k++)
            S[k * n + i] = (bound_outputs(b)[(sp->first + k / BOUND_NAXES) * BOUND_NFIG + k % BOUND_NAXES] - y0[k]) / h;
    }
    memcpy(S + m * n, y0, sizeof(double) * (size_t)m);     /* the outputs themselves after S */
    free(y0);
    return j;
}

/* The second method: sequential QPs on qp.c, each the Gauss-Newton model
 * of J (the gradient and a Hessian built from the output sensitivities,
 * not from the adjoint) inside a trust region within the band's box. */
static double sqp_minimise(Bound *b, const BoundSpec *sp, double *r, int *iters)
{
    long n = bound_nvars(b), m = (sp->nsteps - sp->first) * BOUND_NAXES, cnt = sp->nsteps - sp->first;
    double *S = malloc(sizeof(double) * (size_t)((m + 1) * n + m)), *H = malloc(sizeof(double) * (size_t)(n * n));
    double *g = malloc(sizeof(double) * (size_t)n), *d = malloc(sizeof(double) * (size_t)n);
    double *lb = malloc(sizeof(double) * (size_t)n), *ub = malloc(sizeof(double) * (size_t)n);
    double *trial = malloc(sizeof(double) * (size_t)n), fig[BOUND_NFIG], rho = 0.5;
    Qp *qp = qp_new((int)n, 1);
    double j = sensitivities(b, sp, r, S, fig);
    int it = 0;
    for (; it < 200 && rho > 1e-7; it++) {
        const double *y = S + m * n;
        /* J = mean_a sqrt(mean_k y_ak^2) / base_a: its gradient, and the
         * Gauss-Newton Hessian of each root (an upper bound on its curvature) */
        memset(g, 0, sizeof(double) * (size_t)n);
        memset(H, 0, sizeof(double) * (size_t)(n * n));
        for (long k = 0; k < m; k++) {
            int a = (int)(k % BOUND_NAXES);
            double w = 1.0 / (BOUND_NAXES * sp->base[a] * fig[a] * (double)cnt);
            const double *row = S + k * n;
            for (long i = 0; i < n; i++) {
                g[i] += w * y[k] * row[i];
                for (long l = 0; l < n; l++) H[i * n + l] += w * row[i] * row[l];
            }
        }
        for (long i = 0; i < n; i++) H[i * n + i] += 1e-9;
        qp_set_hessian(qp, H);
        for (long i = 0; i < n; i++) {
            lb[i] = fmax(sp->act.soft - r[i], -rho);
            ub[i] = fmin(sp->act.hard - r[i], rho);
        }
        QpInfo qi;
        qp_solve(qp, g, 0, NULL, NULL, NULL, lb, ub, 500, 0, d, &qi);
        double step = 0;
        for (long i = 0; i < n; i++) trial[i] = r[i] + d[i], step = fmax(step, fabs(d[i]));
        double jt = bound_eval(b, trial, NULL, NULL);
        if (jt < j) {
            memcpy(r, trial, sizeof(double) * (size_t)n);
            j = sensitivities(b, sp, r, S, fig);
            if (step > 0.9 * rho) rho *= 2;
            if (step < 1e-7) break;
        } else {
            rho = 0.25 * fmin(rho, step);
        }
    }
    *iters = it;
    qp_free(qp);
    free(S), free(H), free(g), free(d), free(lb), free(ub), free(trial);
    return j;
}

/* On the linear truck over 2 s with a coarse schedule, Ipopt on the
 * adjoint and sequential QPs on finite-difference sensitivities, both from
 * the passive schedule, reach the same optimum. */
static void test_second_method(void)
{
    Case c;
    char err[256];
    if (case_open(&c, 2, 0.3)) return;
    BoundSpec sp = spec_of(&c, BOUND_LINEAR, 200, 0);
    Bound *b = bound_new(&sp, err, sizeof err);
    long n = bound_nvars(b);
    double *r1 = malloc(sizeof(double) * (size_t)n), *r2 = malloc(sizeof(double) * (size_t)n);
    for (long i = 0; i < n; i++) r1[i] = r2[i] = 1;
    BoundSolveCfg cfg = { 300, 1e-9 };
    BoundInfo info;
    bound_solve(b, r1, &cfg, &info);
    int iters;
    double j2 = sqp_minimise(b, &sp, r2, &iters);
    printf("linear truck, %ld multipliers: Ipopt J %.5f (%d iterations), sequential QPs J %.5f (%d iterations)\n", n,
           info.j, info.iterations, j2, iters);
    CHECK(info.j < 0.95, "the optimum is well below passive (%g)", info.j);
    CHECK_REL(info.j, j2, 0.01, "Ipopt's optimum = the sequential QPs' within 1 %");
    free(r1);
    free(r2);
    bound_free(b);
    case_close(&c);
}

int main(void)
{
    test_second_method();
    test_forward_is_the_sim();
    test_gradient(BOUND_LINEAR, 0);
    test_gradient(BOUND_NONLINEAR, 0);
    test_gradient(BOUND_NONLINEAR, 1);
    test_ceiling_gradient();
    test_ceilings();
    test_solve_and_replay();
    test_starts();
    test_symmetric_road();
    return tu_done("test_bound");
}
