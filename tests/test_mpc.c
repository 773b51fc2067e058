/*
 * test_mpc.c -- the MPC against theory: without active constraints its
 * first move is the LQR move (the Riccati terminal cost makes the finite
 * horizon exact), and in semi-active mode its forces stay in the band;
 * its fast path asks for the old path's forces, bit for bit; re-solves
 * that share a linearisation of the plan ask for nearly the forces of
 * re-solves that each linearise, on the same states; move blocking with a
 * move a step is no blocking to the bit, and a long horizon in a few moves
 * asks for nearly the forces of the same horizon with a move a step.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "linear.h"
#include "lqr.h"
#include "mpc.h"
#include "mpc_block.h"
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

/* The stage cost of mpc.h written out directly, in N: the discrete model
 * (A, B), the stage weights x'Qx + 2x'Su + u'Ru, the Riccati terminal
 * weight P and the LQR gain K. */
typedef struct Lq {
    gsl_matrix *A, *B, *Q, *R, *S, *P, *K;
} Lq;

static void lq_new(const Model *m, const MpcCfg *c, Lq *lq)
{
    Linear lin;
    linear_new(&lin, m);
    gsl_matrix *E = gsl_matrix_alloc(NX, 4);
    lq->A = gsl_matrix_alloc(NX, NX), lq->B = gsl_matrix_alloc(NX, 4);
    lq->Q = gsl_matrix_calloc(NX, NX), lq->R = gsl_matrix_calloc(4, 4), lq->S = gsl_matrix_calloc(NX, 4);
    lq->P = gsl_matrix_alloc(NX, NX), lq->K = gsl_matrix_alloc(4, NX);
    gsl_matrix *A = lq->A, *B = lq->B, *Q = lq->Q, *R = lq->R, *S = lq->S, *P = lq->P;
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
    CHECK(lqr_dare(A, B, Q, R, S, P, lq->K) == 0, "DARE solved");
    double res = lqr_residual(A, B, Q, R, S, P);
    CHECK(res < 1e-9, "Riccati residual %g", res);
    printf("  Riccati residual %.3g\n", res);
    gsl_matrix_free(E);
    linear_free(&lin);
}

static void lq_free(Lq *lq)
{
    gsl_matrix_free(lq->A), gsl_matrix_free(lq->B), gsl_matrix_free(lq->Q), gsl_matrix_free(lq->R);
    gsl_matrix_free(lq->S), gsl_matrix_free(lq->P), gsl_matrix_free(lq->K);
}

/* The MPC's objective of a plan of N steps from x0 on a flat road, forces
 * U [N] (N x 4), by the weights of lq: the stage costs and x_N' P x_N. */
static double plan_cost(const Lq *lq, const double x0[NX], const double *U, int N)
{
    double x[NX], xn[NX], J = 0;
    memcpy(x, x0, sizeof x);
    for (int k = 0; k < N; k++) {
        const double *u = U + 4 * k;
        for (int i = 0; i < NX; i++) {
            double qx = 0, su = 0;
            for (int j = 0; j < NX; j++) qx += gsl_matrix_get(lq->Q, (size_t)i, (size_t)j) * x[j];
            for (int j = 0; j < 4; j++) su += gsl_matrix_get(lq->S, (size_t)i, (size_t)j) * u[j];
            J += x[i] * (qx + 2 * su);
        }
        for (int i = 0; i < 4; i++)
            for (int j = 0; j < 4; j++) J += u[i] * gsl_matrix_get(lq->R, (size_t)i, (size_t)j) * u[j];
        for (int i = 0; i < NX; i++) {
            xn[i] = 0;
            for (int j = 0; j < NX; j++) xn[i] += gsl_matrix_get(lq->A, (size_t)i, (size_t)j) * x[j];
            for (int j = 0; j < 4; j++) xn[i] += gsl_matrix_get(lq->B, (size_t)i, (size_t)j) * u[j];
        }
        memcpy(x, xn, sizeof x);
    }
    for (int i = 0; i < NX; i++)
        for (int j = 0; j < NX; j++) J += x[i] * gsl_matrix_get(lq->P, (size_t)i, (size_t)j) * x[j];
    return J;
}

/* The LQR's case: an LTI MPC (the LQR is of the linearisation) with
 * velocity weights, an active actuator whose limit never binds, and a
 * state away from equilibrium on every body. */
static void lqr_case(MpcCfg *c, ActuatorCfg *act, double x[NX])
{
    mpc_cfg_default(c);
    c->q_vel[0] = 50, c->q_vel[1] = 20, c->q_vel[2] = 30;
    c->model = MPC_MODEL_LTI;
    actuator_cfg_default(act);
    act->mode = ACT_ACTIVE;
    act->f_max = 1e7;
    memset(x, 0, NX * sizeof *x);
    x[Q_ZC] = 0.004, x[Q_THC] = -0.002, x[Q_PHC] = 0.003, x[Q_ZF] = -0.003;
    x[NQ + Q_ZC] = 0.05, x[NQ + Q_PHF] = -0.02, x[NQ + Q_THC] = 0.03;
}

static void test_lqr_equivalence(const Model *m)
{
    MpcCfg c;
    ActuatorCfg act;
    char err[256];
    double x[NX];
    lqr_case(&c, &act, x);
    Lq lq;
    lq_new(m, &c, &lq);
    const gsl_matrix *K = lq.K;
    const int horizons[] = { 1, 5, 20 };
    for (int h = 0; h < 3; h++) {
        c.horizon = horizons[h];
        Ctrl *ctl = mpc_new(&c, m, &act, c.ts, err, sizeof err);
        CHECK(ctl != NULL, "mpc built: %s", err);
        if (!ctl) continue;
        double u[4], worst = 0, scale = 0;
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
    lq_free(&lq);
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
    c.moves = 6;   /* the band of every step of a block bounds its move */
    Ctrl *blocked = mpc_new(&c, m, &act, c.ts, err, sizeof err);
    CHECK(blocked != NULL, "semi-active mpc in 6 moves built: %s", err);
    if (!edge || !move || !blocked) return;
    unsigned seed = 12345;
    long outside = 0, binding = 0, beyond = 0, wrong = 0, n = 0, blocked_out = 0, blocked_edge = 0;
    double worst = 0, worst_clip = 0;
    for (int trial = 0; trial < 300; trial++) {
        double x[NX] = { 0 }, u[4], ue[4], ub[4];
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
        CHECK(blocked->ops->step(blocked, &s, ub) == 0, "step %d in 6 moves", trial);
        for (int i = 0; i < NMOUNT; i++, n++) {
            double lo = s.band_lo[i], hi = s.band_hi[i], tol = 1e-6 * (1 + fabs(hi - lo));
            double f = s.mount_passive[i] + u[i], fe = s.mount_passive[i] + ue[i];
            double over = fmax(lo - f, f - hi), clip = fmin(fmax(fe, lo), hi), fb = s.mount_passive[i] + ub[i];
            blocked_out += fmax(lo - fb, fb - hi) > tol;
            blocked_edge += fb < lo + tol || fb > hi - tol;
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
    CHECK(blocked_out == 0 && blocked_edge > 0, "in 6 moves: %ld of %ld first moves outside the band (%ld on an "
          "edge)", blocked_out, n, blocked_edge);
    CHECK_NEAR(worst_clip, 0, 1e-6, "edge requests clipped into the band against the first moves [N]");
    CHECK(beyond > 0 && wrong == 0, "edge requests beyond the band: %ld, %ld of them not beyond the move's own edge",
          beyond, wrong);
    printf("  semi-active band: %ld moves, %ld on a band edge, none outside (worst %.2g N); "
           "%ld asked beyond their edge\n", n, binding, worst, beyond);
    ctrl_free(edge);
    ctrl_free(move);
    ctrl_free(blocked);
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
/* Two MPCs (a, b) in one simulation of 4 s of the default scenario: every
 * force b asks for must be a's to the bit. */
static void same_forces(const MpcCfg *a_cfg, const MpcCfg *b_cfg, const char *what)
{
    Scenario s;
    char err[256];
    scenario_default(&s);
    s.duration = 4;
    s.dt = 0.001;
    Sim *sim = sim_new(&s, err, sizeof err);
    CHECK(sim != NULL, "sim: %s", err);
    if (!sim) return;
    CHECK(s.actuator.mode == ACT_SEMI_ACTIVE, "the default actuator is semi-active");
    Ctrl *fast = mpc_new(a_cfg, sim_model(sim), &s.actuator, s.dt, err, sizeof err);
    CHECK(fast != NULL, "%s: first mpc built: %s", what, err);
    Ctrl *old = mpc_new(b_cfg, sim_model(sim), &s.actuator, s.dt, err, sizeof err);
    CHECK(old != NULL, "%s: second mpc built: %s", what, err);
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
    CHECK(differ == 0, "%s: %ld of %ld forces differ (worst %.3g N)", what, differ, steps * NMOUNT, worst);
    CHECK(size > 100 && active > steps, "%s: the MPC acts (largest request %.0f N)", what, size);
    CHECK(sf.iterations_mean > 0.5 && sf.solves > 3000, "%s: the QP's active set moves (%.2f changes a solve, "
          "%ld solves)", what, sf.iterations_mean, sf.solves);
    CHECK(sf.iterations_mean == so.iterations_mean, "%s: the same active-set changes (%.4f, %.4f a solve)", what,
          sf.iterations_mean, so.iterations_mean);
    printf("  %s: %ld steps, every force the same to the bit (largest %.0f N, %.2f QP changes a solve)\n", what,
           steps, size, sf.iterations_mean);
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

/* The fast path against the old one. */
static void fast_against_old(MpcCfg c, const char *what)
{
    MpcCfg old = c;
    c.fast = 1, old.fast = 0;
    same_forces(&c, &old, what);
}

static void test_fast_path(void)
{
    MpcCfg c;
    paper_cfg(&c);
    fast_against_old(c, "fast path, paper ltv");
    c.model = MPC_MODEL_LTI, c.preview = 0, c.tire_rows = 1;
    fast_against_old(c, "fast path, lti, tire rows");
}

/* The blocks of every horizon up to 100 in every number of moves: the
 * first block one step (the applied move sees its step's exact band), none
 * empty, lengths never shrinking, the horizon covered; a move a step when
 * moves is 0, N or more.  Folding the spread moves gives each move times its
 * block's length (T' T = diag of the lengths). */
static void test_blocks(void)
{
    long bad = 0, cases = 0;
    for (int N = 1; N <= 100; N++)
        for (int M = 0; M <= N + 2; M++, cases++) {
            MpcBlocks bl;
            if (mpc_blocks_init(&bl, N, M)) {
                bad++;
                continue;
            }
            int ok = bl.M == (M && M < N ? M : N) && bl.start[0] == 0 && bl.start[bl.M] == N;
            for (int j = 0; j < bl.M; j++) {
                int len = bl.start[j + 1] - bl.start[j];
                ok &= len >= 1 && (j == 0 ? bl.M == 1 || len == 1 : len >= bl.start[j] - bl.start[j - 1]);
                ok &= bl.M != N || len == 1;
            }
            bad += !ok;
            mpc_blocks_free(&bl);
        }
    CHECK(bad == 0, "move blocks: %ld of %ld (horizon, moves) cases break the rule", bad, cases);
    MpcBlocks bl;
    if (mpc_blocks_init(&bl, 30, 8)) return;
    const int want[9] = { 0, 1, 2, 4, 7, 11, 17, 23, 30 };
    CHECK(memcmp(bl.start, want, sizeof want) == 0, "30 steps in 8 moves: blocks of 1, 1, 2, 3, 4, 6, 6, 7 steps");
    double v[2 * 8], spread[2 * 30], back[2 * 8], worst = 0;
    for (int i = 0; i < 16; i++) v[i] = 1 + 0.5 * i;
    mpc_blocks_expand(&bl, 2, v, spread);
    mpc_blocks_sum(&bl, 2, spread, back);
    for (int j = 0; j < 8; j++)
        for (int i = 0; i < 2; i++)
            worst = fmax(worst, fabs(back[2 * j + i] - (bl.start[j + 1] - bl.start[j]) * v[2 * j + i]));
    CHECK_NEAR(worst, 0, 0, "T' T v = block length times v");
    mpc_blocks_free(&bl);
}

#define BLOCK_REL 0.15    /* first moves, 8 moves against a move a step: 0.103 measured */
#define SHARED_FROM 1000   /* steps: the start's transient (a plan built from passive) apart */

/* A shadow MPC's first moves against those of the MPC that drives: a 4 s
 * run of the default scenario driven by `drive`, whose sensors are given
 * to `shadow` too, so that both solve the same problems.  After the
 * start's transient: the RMS of the difference over the force's RMS, the
 * worst difference and the largest force [N]; each one's figures. */
typedef struct Shadow {
    double rel, worst, size;
    MpcStats drive, shadow;
} Shadow;

static int shadow_run(const MpcCfg *drive_cfg, const MpcCfg *shadow_cfg, const char *what, Shadow *out)
{
    Scenario s;
    char err[256];
    scenario_default(&s);
    s.duration = 4;
    s.dt = 0.001;
    Sim *sim = sim_new(&s, err, sizeof err);
    CHECK(sim != NULL, "sim: %s", err);
    if (!sim) return -1;
    Ctrl *drive = mpc_new(drive_cfg, sim_model(sim), &s.actuator, s.dt, err, sizeof err);
    CHECK(drive != NULL, "%s: the driving mpc built: %s", what, err);
    Ctrl *shadow = mpc_new(shadow_cfg, sim_model(sim), &s.actuator, s.dt, err, sizeof err);
    CHECK(shadow != NULL, "%s: the shadow mpc built: %s", what, err);
    if (!drive || !shadow) {
        ctrl_free(drive), ctrl_free(shadow), sim_free(sim);
        return -1;
    }
    sim_add_lane(sim, drive);
    double d2 = 0, f2 = 0;
    out->worst = out->size = 0;
    for (long steps = 0; steps < 4000; steps++) {
        Sensors se;
        double u[NMOUNT];
        sim_sensors(sim, sim_lane(sim, 0), &se);
        CHECK(shadow->ops->step(shadow, &se, u) == 0, "%s: step %ld: the shadow mpc steps", what, steps);
        CHECK(sim_step(sim) == 0, "step %ld: %s", steps, sim_error(sim));
        const double *ref = sim_lane(sim, 0)->u_req;
        for (int i = 0; i < NMOUNT && steps >= SHARED_FROM; i++) {
            d2 += (u[i] - ref[i]) * (u[i] - ref[i]);
            f2 += ref[i] * ref[i];
            out->worst = fmax(out->worst, fabs(u[i] - ref[i]));
            out->size = fmax(out->size, fabs(ref[i]));
        }
    }
    mpc_stats(drive, &out->drive);
    mpc_stats(shadow, &out->shadow);
    out->rel = sqrt(d2 / f2);
    ctrl_free(shadow);
    sim_free(sim);
    return 0;
}

/* Re-solves that share the plan's linearisation (mpc.relinearise, the
 * default: up to ts / resolve = 4 of them) against re-solves that each
 * linearise (relinearise = 1), on the same states.  After the start's
 * transient their first moves must agree within 2.5 % of the force's RMS
 * (RMS of the difference: 2.1 % measured, 3.0 % when the shared re-solves
 * leave the defects out) and 6 % of the largest force at the worst step
 * (4.5 %; 6.6 % without the defects), and most re-solves must have
 * shared. */
static void test_shared_linearisation(void)
{
    MpcCfg every, shared;
    Shadow r;
    paper_cfg(&every);
    shared = every;
    every.relinearise = 1, shared.relinearise = 0;
    if (shadow_run(&every, &shared, "shared linearisation", &r)) return;
    const MpcStats *se = &r.drive, *ss = &r.shadow;
    printf("  shared linearisation: %ld of %ld solves linearised (every solve: %ld); first moves differ by %.2g "
           "of their RMS, worst %.0f N of %.0f N\n", ss->linearisations, ss->solves + ss->cold_solves,
           se->linearisations, r.rel, r.worst, r.size);
    CHECK(se->linearisations == se->solves + se->cold_solves, "relinearise = 1 linearises every solve (%ld of %ld)",
          se->linearisations, se->solves + se->cold_solves);
    CHECK(ss->linearisations < (ss->solves + ss->cold_solves) / 2, "most re-solves share a linearisation (%ld "
          "linearisations, %ld solves)", ss->linearisations, ss->solves + ss->cold_solves);
    CHECK(r.size > 100, "the MPC acts (largest request %.0f N)", r.size);
    CHECK(r.rel < 0.025, "shared and every-solve first moves within 2.5 %% RMS (%.3g)", r.rel);
    CHECK(r.worst < 0.06 * r.size, "shared and every-solve first moves within 6 %% of the largest (%.0f N of "
          "%.0f N)", r.worst, r.size);
}

/* The blocked QP is the whole one restricted to plans constant over the
 * blocks: without active bounds (active mode, the LQR test's state), the
 * plan of 20 steps in 6 moves is constant over each block, and the
 * objective written out directly (plan_cost) is stationary along every
 * move (each move's central difference, exact for a quadratic, is below
 * 1e-6 of the one at the passive plan), while it is not stationary along
 * single steps; the plan of a move a step is stationary along every step
 * and costs less. */
static void test_blocked_optimum(const Model *m)
{
    MpcCfg c;
    ActuatorCfg act;
    char err[256];
    double x[NX], u[4];
    lqr_case(&c, &act, x);
    Lq lq;
    lq_new(m, &c, &lq);
    Sensors s;
    sensors_at(m, x, c.ts, &s);
    enum { N = 20, M = 6 };
    double plan[2][4 * N], cost[2], step_grad[2] = { 0 }, move_grad = 0, scale = 0;
    MpcBlocks bl;
    if (mpc_blocks_init(&bl, N, M)) return;
    c.horizon = N;
    for (int b = 0; b < 2; b++) {
        c.moves = b ? M : 0;
        Ctrl *ctl = mpc_new(&c, m, &act, c.ts, err, sizeof err);
        CHECK(ctl != NULL, "mpc built: %s", err);
        if (!ctl) continue;
        ctl->ops->step(ctl, &s, u);
        CHECK(mpc_plan(ctl, plan[b], 4 * N) == N, "the plan of %d steps", N);
        ctrl_free(ctl);
        cost[b] = plan_cost(&lq, x, plan[b], N);
        /* along single steps, and (blocked) along each move */
        const double eps = 1;
        double up[4 * N], dn[4 * N], zero[4 * N] = { 0 };
        for (int k = 0; k < 4 * N; k++) {
            memcpy(up, plan[b], sizeof up), memcpy(dn, plan[b], sizeof dn);
            up[k] += eps, dn[k] -= eps;
            step_grad[b] = fmax(step_grad[b], fabs(plan_cost(&lq, x, up, N) - plan_cost(&lq, x, dn, N)) / (2 * eps));
            memcpy(up, zero, sizeof up), memcpy(dn, zero, sizeof dn);
            up[k] += eps, dn[k] -= eps;
            scale = fmax(scale, fabs(plan_cost(&lq, x, up, N) - plan_cost(&lq, x, dn, N)) / (2 * eps));
        }
        for (int j = 0; j < M && b; j++)
            for (int i = 0; i < 4; i++) {
                memcpy(up, plan[b], sizeof up), memcpy(dn, plan[b], sizeof dn);
                for (int k = bl.start[j]; k < bl.start[j + 1]; k++) up[4 * k + i] += eps, dn[4 * k + i] -= eps;
                move_grad = fmax(move_grad, fabs(plan_cost(&lq, x, up, N) - plan_cost(&lq, x, dn, N)) / (2 * eps));
            }
    }
    double spread = 0;
    for (int j = 0; j < M; j++)
        for (int k = bl.start[j]; k < bl.start[j + 1]; k++)
            for (int i = 0; i < 4; i++) spread = fmax(spread, fabs(plan[1][4 * k + i] - plan[1][4 * bl.start[j] + i]));
    printf("  20 steps in 6 moves, no active bounds: objective %.6g against %.6g a move a step; largest slope "
           "along a move %.2g, along a step %.2g (a move a step: %.2g), at the passive plan %.2g\n", cost[1], cost[0],
           move_grad, step_grad[1], step_grad[0], scale);
    CHECK_NEAR(spread, 0, 0, "6 moves: the plan is constant over each block [N]");
    CHECK(scale > 0 && move_grad < 1e-6 * scale, "6 moves: stationary along every move (%.3g of %.3g)", move_grad,
          scale);
    CHECK(step_grad[1] > 1e-3 * scale, "6 moves: not stationary along single steps (%.3g of %.3g)", step_grad[1],
          scale);
    CHECK(step_grad[0] < 1e-6 * scale, "a move a step: stationary along every step (%.3g of %.3g)", step_grad[0],
          scale);
    CHECK(cost[0] < cost[1], "a move a step costs less than 6 moves (%.8g, %.8g)", cost[0], cost[1]);
    mpc_blocks_free(&bl);
    lq_free(&lq);
}

/* A move is bounded by the band of every step of its block: on a first
 * solve (LTI, so that the bands are those of the free response) from a
 * state where the band binds, each planned move of 20 steps in 6 moves
 * lies within the band the free response gives every step of its block
 * (the band written out from the damper's slopes and the actuator's soft
 * and hard factors), and some move is held by a step that does not end
 * its block. */
static void test_blocked_band(const Model *m)
{
    MpcCfg c;
    ActuatorCfg act;
    char err[256];
    double x[NX], u[4], plan[4 * 20];
    lqr_case(&c, &act, x);
    c.horizon = 20, c.moves = 6, c.edge_request = 0;
    actuator_cfg_default(&act);   /* semi-active */
    Lq lq;
    lq_new(m, &c, &lq);
    Sensors s;
    sensors_at(m, x, c.ts, &s);
    for (int i = 0; i < NMOUNT; i++) actuator_band(&act, s.mount_passive[i], &s.band_lo[i], &s.band_hi[i]);
    Ctrl *ctl = mpc_new(&c, m, &act, c.ts, err, sizeof err);
    CHECK(ctl != NULL, "mpc built: %s", err);
    MpcBlocks bl;
    if (!ctl || mpc_blocks_init(&bl, 20, 6)) {
        ctrl_free(ctl), lq_free(&lq);
        return;
    }
    ctl->ops->step(ctl, &s, u);
    mpc_plan(ctl, plan, 4 * 20);
    /* the free response's band at steps 1..19 (step 0's is the sensors') */
    double lo[20][4], hi[20][4], xk[NX], xn[NX];
    memcpy(xk, x, sizeof xk);
    for (int k = 0; k < 20; k++) {
        for (int i = 0; i < NMOUNT; i++) {
            const Damper *d = &m->damper[E_MOUNT + i];
            double v = 0, c_lin = damper_slope0(d);
            for (int j = 0; j < NQ; j++) v += m->jac[E_MOUNT + i][j] * xk[NQ + j];
            double side = 1e3 * (v >= 0 ? d->comp.c[2] : d->tens.c[2]);
            double a = (act.soft * side - c_lin) * v, b = (act.hard * side - c_lin) * v;
            lo[k][i] = k ? fmin(a, b) : s.band_lo[i] - c_lin * s.mount_vel[i];
            hi[k][i] = k ? fmax(a, b) : s.band_hi[i] - c_lin * s.mount_vel[i];
        }
        for (int i = 0; i < NX; i++) {
            xn[i] = 0;
            for (int j = 0; j < NX; j++) xn[i] += gsl_matrix_get(lq.A, (size_t)i, (size_t)j) * xk[j];
        }
        memcpy(xk, xn, sizeof xk);
    }
    long outside = 0, inner = 0;
    double worst = 0;
    for (int j = 0; j < 6; j++)
        for (int k = bl.start[j]; k < bl.start[j + 1]; k++)
            for (int i = 0; i < NMOUNT; i++) {
                double f = plan[4 * k + i], tol = 1e-6 * (1 + hi[k][i] - lo[k][i]);
                double over = fmax(lo[k][i] - f, f - hi[k][i]);
                worst = fmax(worst, over);
                outside += over > tol;
                inner += k < bl.start[j + 1] - 1 && fabs(over) <= tol;
            }
    printf("  20 steps in 6 moves: planned moves against the band of each step of their block: %ld outside "
           "(worst %.2g N), %ld held by a step inside its block\n", outside, worst, inner);
    CHECK(outside == 0, "6 moves: %ld planned moves outside a step's band in their block (worst %.3g N)", outside,
          worst);
    CHECK(inner > 0, "some move is held by the band of a step that does not end its block (%ld)", inner);
    mpc_blocks_free(&bl);
    ctrl_free(ctl);
    lq_free(&lq);
}

/* Move blocking.  With a move a step (moves = N, or more) it is no
 * blocking, to the bit, on both prediction models.  A 0.6 s horizon (30 steps of 20 ms) in 8 moves
 * per mount asks, on the states the same horizon with a move a step
 * drives, for nearly its first moves, and far nearer than the same
 * horizon in one move (the blocks' maps folded wrongly, or the wrong
 * move's bounds, move them apart). */
static void test_blocking(void)
{
    MpcCfg c, b;
    paper_cfg(&c);
    b = c;
    b.moves = c.horizon;
    same_forces(&c, &b, "a move a step against no blocking, ltv");
    c.model = b.model = MPC_MODEL_LTI, c.preview = b.preview = 0, c.tire_rows = b.tire_rows = 1;
    b.moves = c.horizon + 5;   /* more moves than steps: a move a step */
    same_forces(&c, &b, "more moves than steps against no blocking, lti, tire rows");
    paper_cfg(&c);
    c.horizon = 30, c.ts = 0.02;
    Shadow few, one;
    b = c, b.moves = 8;
    if (shadow_run(&c, &b, "8 moves", &few)) return;
    b.moves = 1;
    if (shadow_run(&c, &b, "1 move", &one)) return;
    printf("  30 steps of 20 ms in 8 moves: first moves differ from a move a step's by %.3g of their RMS (in one "
           "move: %.3g); QP %.1f us against %.1f us (median)\n", few.rel, one.rel, few.shadow.us_median,
           few.drive.us_median);
    CHECK(few.size > 100, "the long-horizon MPC acts (largest request %.0f N)", few.size);
    CHECK(few.rel < BLOCK_REL, "8 moves: first moves within %.0f %% RMS of a move a step's (%.3g)", 100 * BLOCK_REL,
          few.rel);
    CHECK(one.rel > 2 * few.rel, "one move is further from a move a step than 8 moves (%.3g, %.3g)", one.rel,
          few.rel);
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
    test_blocks();
    test_blocked_optimum(&m);
    test_blocked_band(&m);
    test_blocking();
    return tu_done("test_mpc");
}
