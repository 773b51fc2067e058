/*
 * test_mpc.c -- the MPC against theory: without active constraints its
 * first move is the LQR move (the Riccati terminal cost makes the finite
 * horizon exact), and in semi-active mode its forces stay in the band;
 * its fast path asks for the old path's forces, bit for bit; re-solves
 * that share a linearisation of the plan ask for nearly the forces of
 * re-solves that each linearise, on the same states.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "linear.h"
#include "lqr.h"
#include "mpc.h"
#include "mpc_ltv.h"
#include "scenario.h"
#include "sim.h"
#include "testutil.h"

/* Sensors for a truck at deviation x from equilibrium, flat road. */
static void sensors_at(const Model *m, const double x[NX], double dt, Sensors *s)
{
    memset(s, 0, sizeof *s);
    s->dt = dt;
    s->speed = 10;
    for (int j = 0; j < NQ; j++) s->q[j] = x[j], s->qd[j] = x[NQ + j];
    for (int r = 0; r < 3; r++) s->cab_vel[r] = x[NQ + Q_ZC + r];
    for (int i = 0; i < NMOUNT; i++) {
        double v = 0;
        for (int j = 0; j < NQ; j++) v += m->jac[E_MOUNT + i][j] * x[NQ + j];
        s->mount_vel[i] = v;
        s->mount_passive[i] = damper_slope0(&m->damper[E_MOUNT + i]) * v;
        s->band_lo[i] = -1e9, s->band_hi[i] = 1e9;
        s->road[i] = m->road0[i];
    }
}

/* The stage cost of mpc.h written out directly, in N. */
static void lqr_gain(const Model *m, const MpcCfg *c, gsl_matrix *K)
{
    Linear lin;
    linear_new(&lin, m);
    gsl_matrix *A = gsl_matrix_alloc(NX, NX), *B = gsl_matrix_alloc(NX, 4), *E = gsl_matrix_alloc(NX, 4);
    gsl_matrix *Q = gsl_matrix_calloc(NX, NX), *R = gsl_matrix_calloc(4, 4), *S = gsl_matrix_calloc(NX, 4);
    gsl_matrix *P = gsl_matrix_alloc(NX, NX);
    linear_discretize(&lin, c->ts, A, B, E);
    for (size_t i = 0; i < NX; i++)
        for (size_t j = 0; j < NX; j++) {
            double q = 0;
            for (size_t r = 0; r < 3; r++) q += gsl_matrix_get(lin.Cy, r, i) * c->q_acc[r] * gsl_matrix_get(lin.Cy, r, j);
            gsl_matrix_set(Q, i, j, q);
        }
    for (size_t r = 0; r < 3; r++) *gsl_matrix_ptr(Q, NQ + Q_ZC + r, NQ + Q_ZC + r) += c->q_vel[r];
    for (size_t i = 0; i < NX; i++)
        for (size_t u = 0; u < 4; u++) {
            double s = 0;
            for (size_t r = 0; r < 3; r++) s += gsl_matrix_get(lin.Cy, r, i) * c->q_acc[r] * gsl_matrix_get(lin.Du, r, u);
            gsl_matrix_set(S, i, u, s);
        }
    for (size_t u = 0; u < 4; u++)
        for (size_t v = 0; v < 4; v++) {
            double s = u == v ? c->r * 1e-6 : 0;   /* r is per kN^2 */
            for (size_t r = 0; r < 3; r++) s += gsl_matrix_get(lin.Du, r, u) * c->q_acc[r] * gsl_matrix_get(lin.Du, r, v);
            gsl_matrix_set(R, u, v, s);
        }
    CHECK(lqr_dare(A, B, Q, R, S, P, K) == 0, "DARE solved");
    double res = lqr_residual(A, B, Q, R, S, P);
    CHECK(res < 1e-9, "Riccati residual %g", res);
    printf("  Riccati residual %.3g\n", res);
    gsl_matrix_free(A), gsl_matrix_free(B), gsl_matrix_free(E);
    gsl_matrix_free(Q), gsl_matrix_free(R), gsl_matrix_free(S), gsl_matrix_free(P);
    linear_free(&lin);
}

static void test_lqr_equivalence(const Model *m)
{
    MpcCfg c;
    ActuatorCfg act;
    char err[256];
    mpc_cfg_default(&c);
    c.q_vel[0] = 50, c.q_vel[1] = 20, c.q_vel[2] = 30;
    c.model = MPC_MODEL_LTI;   /* the LQR is of the linearisation */
    actuator_cfg_default(&act);
    act.mode = ACT_ACTIVE;
    act.f_max = 1e7;
    gsl_matrix *K = gsl_matrix_alloc(4, NX);
    lqr_gain(m, &c, K);
    const int horizons[] = { 1, 5, 20 };
    for (int h = 0; h < 3; h++) {
        c.horizon = horizons[h];
        Ctrl *ctl = mpc_new(&c, m, &act, c.ts, err, sizeof err);
        CHECK(ctl != NULL, "mpc built: %s", err);
        if (!ctl) continue;
        double x[NX] = { 0 }, u[4], worst = 0, scale = 0;
        x[Q_ZC] = 0.004, x[Q_THC] = -0.002, x[Q_PHC] = 0.003, x[Q_ZF] = -0.003;
        x[NQ + Q_ZC] = 0.05, x[NQ + Q_PHF] = -0.02, x[NQ + Q_THC] = 0.03;
        Sensors s;
        sensors_at(m, x, c.ts, &s);
        ctl->ops->step(ctl, &s, u);
        for (int i = 0; i < 4; i++) {
            double want = 0;
            for (int j = 0; j < NX; j++) want -= gsl_matrix_get(K, (size_t)i, (size_t)j) * x[j];
            worst = fmax(worst, fabs(u[i] - want));
            scale = fmax(scale, fabs(want));
        }
        char what[80];
        snprintf(what, sizeof what, "N = %d: first move vs LQR, max diff [N]", c.horizon);
        CHECK_NEAR(worst, 0, 1e-6 * scale + 1e-6, what);
        ctrl_free(ctl);
    }
    gsl_matrix_free(K);
}

/* The first of two moves, with the ISO filters fed one measured
 * acceleration before each, from horizon N (q_iso as given). */
static int iso_moves(const Model *m, MpcCfg c, const double q_iso[3], int N, double acc, double u[4])
{
    ActuatorCfg act;
    char err[256];
    actuator_cfg_default(&act);
    act.mode = ACT_ACTIVE;
    act.f_max = 1e7;
    c.horizon = N;
    memcpy(c.q_iso, q_iso, sizeof c.q_iso);
    Ctrl *ctl = mpc_new(&c, m, &act, c.ts, err, sizeof err);
    CHECK(ctl != NULL, "mpc with q_iso built: %s", err);
    if (!ctl) return -1;
    double x[NX] = { 0 };
    x[Q_ZC] = 0.004, x[Q_THC] = -0.002, x[Q_PHC] = 0.003, x[Q_ZF] = -0.003;
    x[NQ + Q_ZC] = 0.05, x[NQ + Q_PHF] = -0.02, x[NQ + Q_THC] = 0.03;
    Sensors s;
    sensors_at(m, x, c.ts, &s);
    s.cab_acc[0] = 0.8 * acc, s.cab_acc[1] = -0.5 * acc, s.cab_acc[2] = 0.3 * acc;
    ctl->ops->step(ctl, &s, u);
    x[Q_ZC] = 0.001, x[NQ + Q_THC] = -0.04, x[NQ + Q_ZW1] = 0.2;
    sensors_at(m, x, c.ts, &s);
    s.cab_acc[0] = -0.4 * acc, s.cab_acc[1] = 0.6 * acc, s.cab_acc[2] = -0.2 * acc;
    ctl->ops->step(ctl, &s, u);
    ctrl_free(ctl);
    return 0;
}

/* The ISO-weighted cost: its filter states join the model and the
 * terminal cost, so without active constraints the first move is the
 * augmented LQR's whatever the horizon -- N = 1 (one stage, then the
 * Riccati cost over truck and filters) against N = 5 and 20 catches any
 * disagreement between the stage rows, the filter recursion, the measured
 * filter state and the terminal weight.  And the weights must move it. */
static void test_iso_cost(const Model *m)
{
    MpcCfg c;
    mpc_cfg_default(&c);
    c.q_vel[0] = 50, c.q_vel[1] = 20, c.q_vel[2] = 30;
    c.ts = 0.002;
    c.model = MPC_MODEL_LTI;
    const double none[3] = { 0, 0, 0 }, iso[3] = { 30, 1000, 1000 };
    double u1[4], uN[4], u0[4], ua[4];
    if (iso_moves(m, c, iso, 1, 1, u1) || iso_moves(m, c, none, 1, 1, u0) || iso_moves(m, c, iso, 1, 0, ua)) return;
    double scale = 0, moved = 0, heard = 0;
    for (int i = 0; i < 4; i++) {
        scale = fmax(scale, fabs(u1[i]));
        moved = fmax(moved, fabs(u1[i] - u0[i]));
        heard = fmax(heard, fabs(u1[i] - ua[i]));
    }
    CHECK(moved > 0.05 * scale, "q_iso moves the first move: %.4g N of %.4g", moved, scale);
    /* the filters' state is the measured accelerations' */
    CHECK(heard > 0.01 * scale, "the filtered accelerations move it: %.4g N of %.4g", heard, scale);
    const int horizons[] = { 5, 20 };
    for (int h = 0; h < 2; h++) {
        if (iso_moves(m, c, iso, horizons[h], 1, uN)) continue;
        double worst = 0;
        for (int i = 0; i < 4; i++) worst = fmax(worst, fabs(uN[i] - u1[i]));
        char what[80];
        snprintf(what, sizeof what, "q_iso, N = %d against N = 1: max diff [N]", horizons[h]);
        CHECK_NEAR(worst, 0, 1e-6 * scale + 1e-6, what);
    }
}

/* Semi-active: from many states, with the band the actuator gives at each
 * mount's velocity, the MPC's first move keeps the total damper force
 * (passive + u) inside [band_lo, band_hi] -- it plans only what a
 * dissipative damper can give.  With edge_request (the default) a move at
 * an edge is asked for beyond it, on the side of that edge, and what the
 * damper's clip makes of the request is the first move exactly; a move
 * inside the band is asked for as it is.  A fixed pseudo-random sequence of
 * states, velocities of both signs; the simulation step is ts, so every
 * step solves. */
static void test_semi_active_band(const Model *m)
{
    MpcCfg c;
    ActuatorCfg act;
    char err[256];
    mpc_cfg_default(&c);
    actuator_cfg_default(&act);              /* semi-active, soft 0.2, hard 3.0 */
    Ctrl *edge = mpc_new(&c, m, &act, c.ts, err, sizeof err);
    CHECK(edge != NULL, "semi-active mpc built: %s", err);
    c.edge_request = 0;
    Ctrl *move = mpc_new(&c, m, &act, c.ts, err, sizeof err);
    CHECK(move != NULL, "semi-active mpc without edge requests built: %s", err);
    if (!edge || !move) return;
    unsigned seed = 12345;
    long outside = 0, binding = 0, beyond = 0, wrong = 0, n = 0;
    double worst = 0, worst_clip = 0;
    for (int trial = 0; trial < 300; trial++) {
        double x[NX] = { 0 }, u[4], ue[4];
        for (int j = 0; j < NX; j++) {
            seed = seed * 1103515245u + 12345u;
            double r = ((seed >> 8) & 0xffff) / 32768.0 - 1;       /* -1 .. 1 */
            x[j] = j < NQ ? 0.004 * r : 0.15 * r;
        }
        Sensors s;
        sensors_at(m, x, c.ts, &s);
        s.t = trial * c.ts;
        for (int i = 0; i < NMOUNT; i++) actuator_band(&act, s.mount_passive[i], &s.band_lo[i], &s.band_hi[i]);
        CHECK(move->ops->step(move, &s, u) == 0, "step %d", trial);
        CHECK(edge->ops->step(edge, &s, ue) == 0, "step %d with edge requests", trial);
        for (int i = 0; i < NMOUNT; i++, n++) {
            double lo = s.band_lo[i], hi = s.band_hi[i], tol = 1e-6 * (1 + fabs(hi - lo));
            double f = s.mount_passive[i] + u[i], fe = s.mount_passive[i] + ue[i];
            double over = fmax(lo - f, f - hi), clip = fmin(fmax(fe, lo), hi);
            worst = fmax(worst, over);
            worst_clip = fmax(worst_clip, fabs(clip - f));
            if (over > tol) outside++;
            int at_lo = f < lo + tol, at_hi = f > hi - tol;
            binding += at_lo || at_hi;
            if (fe < lo - tol || fe > hi + tol) {
                beyond++;
                if (!(at_lo && fe < lo) && !(at_hi && fe > hi)) wrong++;
            }
        }
    }
    CHECK(outside == 0, "semi-active: %ld of %ld first moves outside the band (worst %.3g N)", outside, n, worst);
    CHECK(binding > 0, "the band binds for some moves (%ld of %ld), so the test tests something", binding, n);
    CHECK_NEAR(worst_clip, 0, 1e-6, "edge requests clipped into the band against the first moves [N]");
    CHECK(beyond > 0 && wrong == 0, "edge requests beyond the band: %ld, %ld of them not beyond the move's own edge",
          beyond, wrong);
    printf("  semi-active band: %ld moves, %ld on a band edge, none outside (worst %.2g N); "
           "%ld asked beyond their edge\n", n, binding, worst, beyond);
    ctrl_free(edge);
    ctrl_free(move);
}

/* The nonlinear truck from x0 with the mount dampers held linear (total
 * mount force c v, as the MPC's model sees it with u = 0), integrated finely;
 * its cab accelerations at the n samples ts apart into acc. */
static void nonlinear_reference(const Model *m, const double x0[NX], double ts, int n, double acc[][3])
{
    const int sub = 50;   /* steps of ts / 50: integration error far below the models' */
    ActuatorCfg act;
    actuator_cfg_default(&act);
    act.mode = ACT_ACTIVE;
    act.f_max = 1e5;
    double x[NX], road[NWHEEL], xq[NX], xdot[NX];
    memcpy(road, m->road0, sizeof road);
    for (int j = 0; j < NX; j++) x[j] = (j < NQ ? m->q0[j] : 0) + x0[j];
    for (int k = 1; k <= n; k++) {
        for (int t = 0; t < sub; t++) {
            double u[NMOUNT];
            for (int i = 0; i < NMOUNT; i++) {
                double v = 0;
                for (int j = 0; j < NQ; j++) v += m->jac[E_MOUNT + i][j] * x[NQ + j];
                u[i] = damper_slope0(&m->damper[E_MOUNT + i]) * v - damper_force(&m->damper[E_MOUNT + i], v);
            }
            model_step(m, x, road, road, &act, u, ts / sub);
        }
        memcpy(xq, x, sizeof xq);
        double u[NMOUNT];
        for (int i = 0; i < NMOUNT; i++) {
            double v = 0;
            for (int j = 0; j < NQ; j++) v += m->jac[E_MOUNT + i][j] * x[NQ + j];
            u[i] = damper_slope0(&m->damper[E_MOUNT + i]) * v - damper_force(&m->damper[E_MOUNT + i], v);
        }
        model_deriv(m, xq, road, &act, u, xdot, NULL);
        for (int r = 0; r < 3; r++) acc[k - 1][r] = xdot[NQ + Q_ZC + r];
    }
}

/* From states with the frame dampers moving fast in both directions, 20
 * stages of 2 ms: the time-varying model (side table plus the held
 * nonlinear forces) against the linearisation, both against the nonlinear
 * truck.  The frame dampers are 3-4 times stiffer in rebound, so the
 * linearisation's error is of the size of the signal. */
static void test_ltv_prediction(const Model *m)
{
    enum { STAGES = 20 };
    const double ts = 0.002;
    static MpcLtv ltv;
    CHECK(mpc_ltv_init(&ltv, m, ts) == 0, "side table built");
    Linear lin;
    linear_new(&lin, m);
    gsl_matrix *A = gsl_matrix_alloc(NX, NX), *B = gsl_matrix_alloc(NX, 4), *E = gsl_matrix_alloc(NX, 4);
    linear_discretize(&lin, ts, A, B, E);
    double err[2] = { 0 }, sig = 0;
    unsigned seed = 777;
    for (int trial = 0; trial < 20; trial++) {
        double x0[NX] = { 0 }, acc[STAGES][3], xl[NX], xn[NX], next[NX];
        for (int j = 0; j < NX; j++) {
            seed = seed * 1103515245u + 12345u;
            double r = ((seed >> 8) & 0xffff) / 32768.0 - 1;
            x0[j] = j < NQ ? 0.003 * r : 0.2 * r;
        }
        nonlinear_reference(m, x0, ts, STAGES, acc);
        memcpy(xl, x0, sizeof xl);
        memcpy(xn, x0, sizeof xn);
        const double zero[4] = { 0 };
        for (int k = 0; k < STAGES; k++) {
            for (int i = 0; i < NX; i++) {
                next[i] = 0;
                for (int j = 0; j < NX; j++) next[i] += gsl_matrix_get(A, (size_t)i, (size_t)j) * xl[j];
            }
            memcpy(xl, next, sizeof xl);
            mpc_ltv_step(&ltv, xn, zero, zero, next, NULL);
            memcpy(xn, next, sizeof xn);
            for (int r = 0; r < 3; r++) {
                double yl = 0, yn = 0;
                for (int j = 0; j < NX; j++) {
                    yl += gsl_matrix_get(lin.Cy, (size_t)r, (size_t)j) * xl[j];
                    yn += gsl_matrix_get(lin.Cy, (size_t)r, (size_t)j) * xn[j];
                }
                err[0] += (yl - acc[k][r]) * (yl - acc[k][r]);
                err[1] += (yn - acc[k][r]) * (yn - acc[k][r]);
                sig += acc[k][r] * acc[k][r];
            }
        }
    }
    double rel_lti = sqrt(err[0] / sig), rel_ltv = sqrt(err[1] / sig);
    printf("  prediction error over 40 ms, relative RMS: linearisation %.3f, time-varying %.4f\n", rel_lti, rel_ltv);
    CHECK(rel_ltv < 0.5 * rel_lti, "time-varying model %.4f, under half the linearisation's %.3f", rel_ltv, rel_lti);
    gsl_matrix_free(A), gsl_matrix_free(B), gsl_matrix_free(E);
    linear_free(&lin);
}

/* mpc.fast reorganises the sample's products (four rows at a time, zero
 * columns left out) but keeps every sum in the old order, so it must ask
 * for the old path's forces to the bit: tolerance 0.  On a class A road,
 * semi-active, fast and old as two lanes of one run, every step compared:
 * the paper scenario's MPC (N = 15, ts 4 ms re-solved every 1 ms, rear
 * preview, the ISO weights of its gains, the ltv model), and the lti model
 * without preview but with the tire rows (the other packed products).  The
 * MPC must act and its QP's active set move, so that the warm-started
 * solver is exercised. */
static void fast_against_old(const MpcCfg *cfg, const char *what)
{
    Scenario s;
    char err[256];
    scenario_default(&s);
    s.duration = 4;
    s.dt = 0.001;
    MpcCfg c = *cfg;
    Sim *sim = sim_new(&s, err, sizeof err);
    CHECK(sim != NULL, "sim: %s", err);
    if (!sim) return;
    CHECK(s.actuator.mode == ACT_SEMI_ACTIVE, "the default actuator is semi-active");
    c.fast = 1;
    Ctrl *fast = mpc_new(&c, sim_model(sim), &s.actuator, s.dt, err, sizeof err);
    CHECK(fast != NULL, "%s: fast mpc built: %s", what, err);
    c.fast = 0;
    Ctrl *old = mpc_new(&c, sim_model(sim), &s.actuator, s.dt, err, sizeof err);
    CHECK(old != NULL, "%s: old mpc built: %s", what, err);
    if (!fast || !old) {
        ctrl_free(fast), ctrl_free(old), sim_free(sim);
        return;
    }
    sim_add_lane(sim, fast);
    sim_add_lane(sim, old);
    long steps = 0, differ = 0, active = 0;
    double worst = 0, size = 0;
    for (; steps < 4000; steps++) {
        CHECK(sim_step(sim) == 0, "step %ld: %s", steps, sim_error(sim));
        const Lane *a = sim_lane(sim, 0), *b = sim_lane(sim, 1);
        for (int i = 0; i < NMOUNT; i++) {
            differ += memcmp(&a->u_req[i], &b->u_req[i], sizeof a->u_req[i]) != 0;
            worst = fmax(worst, fabs(a->u_req[i] - b->u_req[i]));
            size = fmax(size, fabs(a->u_req[i]));
            active += a->u_req[i] != 0;
        }
    }
    MpcStats sf, so;
    mpc_stats(fast, &sf);
    mpc_stats(old, &so);
    CHECK(differ == 0, "%s: %ld of %ld forces of the fast path differ from the old path's (worst %.3g N)", what,
          differ, steps * NMOUNT, worst);
    CHECK(size > 100 && active > steps, "%s: the MPC acts (largest request %.0f N)", what, size);
    CHECK(sf.iterations_mean > 0.5 && sf.solves > 3000, "%s: the QP's active set moves (%.2f changes a solve, "
          "%ld solves)", what, sf.iterations_mean, sf.solves);
    CHECK(sf.iterations_mean == so.iterations_mean, "%s: the same active-set changes (%.4f, %.4f a solve)", what,
          sf.iterations_mean, so.iterations_mean);
    printf("  fast path, %s: %ld steps, every force the old path's to the bit (largest %.0f N, %.2f QP changes "
           "a solve)\n", what, steps, size, sf.iterations_mean);
    sim_free(sim);
}

/* The paper scenarios' MPC: N = 15 stages of 4 ms re-solved every 1 ms,
 * rear preview, ISO weights. */
static void paper_cfg(MpcCfg *c)
{
    mpc_cfg_default(c);
    c->horizon = 15, c->ts = 0.004, c->resolve = 0.001, c->preview = 1;
    const double q_acc[3] = { 1.4112, 0.31101, 19.749 }, q_vel[3] = { 89.508, 2.9661, 4.3027 },
                 q_iso[3] = { 0.38171, 0.050311, 7.3554 };
    memcpy(c->q_acc, q_acc, sizeof q_acc), memcpy(c->q_vel, q_vel, sizeof q_vel);
    memcpy(c->q_iso, q_iso, sizeof q_iso);
    c->r = 0.16229;
}

static void test_fast_path(void)
{
    MpcCfg c;
    paper_cfg(&c);
    fast_against_old(&c, "paper ltv");
    c.model = MPC_MODEL_LTI, c.preview = 0, c.tire_rows = 1;
    fast_against_old(&c, "lti, tire rows");
}

/* Re-solves that share the plan's linearisation (mpc.relinearise, the
 * default: up to ts / resolve = 4 of them) against re-solves that each
 * linearise (relinearise = 1), on the same states: a class A run driven by
 * the every-solve MPC, whose sensors are given to the sharing one too, so
 * that both solve the same problems but for the linearisation.  After the
 * start's transient their first moves must agree within 2.5 % of the
 * force's RMS (RMS of the difference: 2.1 % measured, 3.0 % when the shared
 * re-solves leave the defects out) and 6 % of the largest force at the
 * worst step (4.5 %; 6.6 % without the defects), and most re-solves must
 * have shared. */
#define SHARED_FROM 1000   /* steps: the start's transient (a plan built from passive) apart */
static void test_shared_linearisation(void)
{
    Scenario s;
    char err[256];
    MpcCfg c;
    scenario_default(&s);
    s.duration = 4;
    s.dt = 0.001;
    paper_cfg(&c);
    Sim *sim = sim_new(&s, err, sizeof err);
    CHECK(sim != NULL, "sim: %s", err);
    if (!sim) return;
    c.relinearise = 1;
    Ctrl *every = mpc_new(&c, sim_model(sim), &s.actuator, s.dt, err, sizeof err);
    CHECK(every != NULL, "every-solve mpc built: %s", err);
    c.relinearise = 0;
    Ctrl *shared = mpc_new(&c, sim_model(sim), &s.actuator, s.dt, err, sizeof err);
    CHECK(shared != NULL, "sharing mpc built: %s", err);
    if (!every || !shared) {
        ctrl_free(every), ctrl_free(shared), sim_free(sim);
        return;
    }
    sim_add_lane(sim, every);
    double d2 = 0, f2 = 0, worst = 0, size = 0;
    long steps = 0;
    for (; steps < 4000; steps++) {
        Sensors se;
        double u[NMOUNT];
        sim_sensors(sim, sim_lane(sim, 0), &se);
        CHECK(shared->ops->step(shared, &se, u) == 0, "step %ld: the sharing mpc steps", steps);
        CHECK(sim_step(sim) == 0, "step %ld: %s", steps, sim_error(sim));
        const double *ref = sim_lane(sim, 0)->u_req;
        for (int i = 0; i < NMOUNT && steps >= SHARED_FROM; i++) {
            d2 += (u[i] - ref[i]) * (u[i] - ref[i]);
            f2 += ref[i] * ref[i];
            worst = fmax(worst, fabs(u[i] - ref[i]));
            size = fmax(size, fabs(ref[i]));
        }
    }
    MpcStats se, ss;
    mpc_stats(every, &se);
    mpc_stats(shared, &ss);
    double rel = sqrt(d2 / f2);
    printf("  shared linearisation: %ld of %ld solves linearised (every solve: %ld); first moves differ by %.2g "
           "of their RMS, worst %.0f N of %.0f N\n", ss.linearisations, ss.solves + ss.cold_solves,
           se.linearisations, rel, worst, size);
    CHECK(se.linearisations == se.solves + se.cold_solves, "relinearise = 1 linearises every solve (%ld of %ld)",
          se.linearisations, se.solves + se.cold_solves);
    CHECK(ss.linearisations < (ss.solves + ss.cold_solves) / 2, "most re-solves share a linearisation (%ld "
          "linearisations, %ld solves)", ss.linearisations, ss.solves + ss.cold_solves);
    CHECK(size > 100, "the MPC acts (largest request %.0f N)", size);
    CHECK(rel < 0.025, "shared and every-solve first moves within 2.5 %% RMS (%.3g)", rel);
    CHECK(worst < 0.06 * size, "shared and every-solve first moves within 6 %% of the largest (%.0f N of %.0f N)",
          worst, size);
    ctrl_free(shared);
    sim_free(sim);
}

int main(void)
{
    Params p;
    Model m;
    char err[256];
    params_default(&p);
    CHECK(model_init(&m, &p, err, sizeof err) == 0, "model");
    test_lqr_equivalence(&m);
    test_iso_cost(&m);
    test_semi_active_band(&m);
    test_ltv_prediction(&m);
    test_fast_path();
    test_shared_linearisation();
    return tu_done("test_mpc");
}
