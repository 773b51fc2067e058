/*
 * test_sim.c -- the runner and the integration: results do not depend on
 * the step, lanes in lockstep see one road, and the weighted allocation
 * makes the axis commands it was asked for.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "alloc.h"
#include "builtin.h"
#include "fuzzy.h"
#include "pid.h"
#include "sim.h"
#include "testutil.h"

/* Runs passive on class A at 10 m/s for 60 s with step dt; cab RMS out. */
static void run_passive(double dt, double rms[3])
{
    Scenario s;
    char err[256];
    int status;
    MetricsResult r;
    scenario_default(&s);
    s.duration = 60;
    s.dt = dt;
    Sim *sim = sim_build(&s, NULL, NULL, &status, err, sizeof err);
    CHECK(sim != NULL, "sim: %s", err);
    if (!sim) return;
    CHECK(sim_run(sim, NULL, NULL) == 0, "passive runs: %s", sim_error(sim));
    metrics_result(&sim_lane(sim, 0)->metrics, &r);
    memcpy(rms, r.rms, sizeof r.rms);
    sim_free(sim);
}

static void test_step_independence(void)
{
    static const char *const axes[] = { "heave", "pitch", "roll" };
    double a[3], b[3];
    run_passive(0.001, a);
    run_passive(0.0005, b);
    for (int r = 0; r < 3; r++) {
        char what[64];
        snprintf(what, sizeof what, "cab %s RMS, dt 1 ms vs 0.5 ms", axes[r]);
        CHECK_REL(a[r], b[r], 0.02, what);
    }
    CHECK(a[0] > 0.05 && a[0] < 1.0, "passive cab heave RMS plausible on class A (%g m/s^2)", a[0]);
}

/* Two identical controllers in two lanes give identical results: the lanes
 * share one road and nothing else. */
static void test_lockstep(void)
{
    Scenario s;
    char err[256];
    MetricsResult r0, r1;
    scenario_default(&s);
    s.duration = 5;
    Sim *sim = sim_new(&s, err, sizeof err);
    sim_add_lane(sim, scenario_ctrl_new(&s, "pid", sim_model(sim), err, sizeof err));
    sim_add_lane(sim, scenario_ctrl_new(&s, "passive", sim_model(sim), err, sizeof err));
    sim_add_lane(sim, scenario_ctrl_new(&s, "pid", sim_model(sim), err, sizeof err));
    for (int k = 0; k < 5000; k++) sim_step(sim);
    metrics_result(&sim_lane(sim, 0)->metrics, &r0);
    metrics_result(&sim_lane(sim, 2)->metrics, &r1);
    CHECK(memcmp(r0.rms, r1.rms, sizeof r0.rms) == 0, "same controller, same road, same result");
    sim_free(sim);
}

static void test_allocation(void)
{
    Params p;
    Alloc a;
    params_default(&p);
    CHECK(alloc_init(&a, &p) == 0, "allocation built");
    const double beta[3] = { 1, 1, 1 }, tau[3] = { 1200, -350, 240 };
    double u[NMOUNT], back[3];
    alloc_apply(&a, beta, tau, u);
    alloc_axes(&a, u, back);
    CHECK_NEAR(back[0], tau[0], 1e-9, "heave force reproduced [N]");
    CHECK_NEAR(back[1], tau[1], 1e-9, "pitch moment reproduced [N m]");
    CHECK_NEAR(back[2], tau[2], 1e-9, "roll moment reproduced [N m]");
    const double half[3] = { 0.5, 2, 0 };
    alloc_apply(&a, half, tau, u);
    alloc_axes(&a, u, back);
    CHECK_NEAR(back[0], 600, 1e-9, "beta scales the heave command");
    CHECK_NEAR(back[1], -700, 1e-9, "beta scales the pitch command");
    CHECK_NEAR(back[2], 0, 1e-9, "beta 0 drops the roll command");
    /* the allocation is the minimum-norm one: orthogonal to the null space
     * of G (3 x 4, columns: what each mount force does to heave, pitch,
     * roll), whose vector is the signed 3 x 3 minors of G */
    double G[3][NMOUNT], null[NMOUNT], norm = 0, dot = 0;
    for (int i = 0; i < NMOUNT; i++) {
        double e[NMOUNT] = { 0 };
        e[i] = 1;
        alloc_axes(&a, e, back);
        for (int r = 0; r < 3; r++) G[r][i] = back[r];
    }
    for (int i = 0; i < NMOUNT; i++) {
        int c[3], k = 0;
        for (int j = 0; j < NMOUNT; j++)
            if (j != i) c[k++] = j;
        double det = G[0][c[0]] * (G[1][c[1]] * G[2][c[2]] - G[1][c[2]] * G[2][c[1]]) -
                     G[0][c[1]] * (G[1][c[0]] * G[2][c[2]] - G[1][c[2]] * G[2][c[0]]) +
                     G[0][c[2]] * (G[1][c[0]] * G[2][c[1]] - G[1][c[1]] * G[2][c[0]]);
        null[i] = i % 2 ? -det : det;
        norm += null[i] * null[i];
    }
    CHECK(norm > 1e-12, "the mount geometry has a twist that moves nothing (|n|^2 = %g)", norm);
    alloc_axes(&a, null, back);
    CHECK_NEAR(fabs(back[0]) + fabs(back[1]) + fabs(back[2]), 0, 1e-9 * sqrt(norm), "G n = 0");
    alloc_apply(&a, beta, tau, u);
    for (int i = 0; i < NMOUNT; i++) dot += u[i] * null[i];
    CHECK_NEAR(dot / sqrt(norm), 0, 1e-9, "no force spent on the twist that moves nothing");
}

/* The fuzzy scheduler on and off: with output ranges too small to move
 * the gains, fuzzy_pid is the PID with its initial gains K0, to round-off;
 * with the scheduler on, the same K0 ride differently -- though only a
 * little, since the paper's dK ranges (Kp +-400) are small beside the
 * tuned K0. */
static void test_fuzzy_on_off(void)
{
    Scenario s;
    char err[256];
    int status;
    scenario_default(&s);
    s.duration = 5;
    s.road.cls = 1;
    PidCfg *pid = scenario_ctrl_cfg(&s, "pid");
    FuzzyPidCfg *fz = scenario_ctrl_cfg(&s, "fuzzy_pid");
    *pid = fz->pid;                                   /* the same K0 */
    scenario_add_controller(&s, "pid", err, sizeof err);
    scenario_add_controller(&s, "fuzzy_pid", err, sizeof err);
    Sim *sim = sim_build(&s, NULL, NULL, &status, err, sizeof err);
    CHECK(sim != NULL, "sim: %s", err);
    if (!sim) return;
    FuzzyPidCfg off = *fz;
    for (int a = 0; a < 3; a++)
        for (int o = 0; o < FUZZY_NOUT; o++) off.fuzzy.axis[a].out_range[o] = FUZZY_RANGE_MIN;
    Ctrl *c = fuzzy_pid_new(&off, sim_model(sim), err, sizeof err);
    CHECK(c != NULL, "fuzzy_pid with the scheduler off: %s", err);
    if (c) sim_add_lane(sim, c);
    CHECK(sim_run(sim, NULL, NULL) == 0, "runs: %s", sim_error(sim));
    MetricsResult rp, ron, roff;
    metrics_result(&sim_lane(sim, 0)->metrics, &rp);
    metrics_result(&sim_lane(sim, 1)->metrics, &ron);
    metrics_result(&sim_lane(sim, 2)->metrics, &roff);
    CHECK(fabs(roff.rms[0] - rp.rms[0]) <= 1e-6 * rp.rms[0],
          "scheduler off: fuzzy_pid heave RMS %.6f = PID with K0 %.6f", roff.rms[0], rp.rms[0]);
    CHECK(fabs(ron.rms[0] - rp.rms[0]) > 1e-4 * rp.rms[0],
          "scheduler on: heave RMS %.6f differs from the PID with K0 (%.6f) by more than 0.01 %%", ron.rms[0],
          rp.rms[0]);
    printf("  class B 5 s, heave RMS: PID with K0 %.4f, fuzzy on %.4f, fuzzy off %.4f\n", rp.rms[0], ron.rms[0],
           roff.rms[0]);
    sim_free(sim);
}

int main(void)
{
    test_fuzzy_on_off();
    test_step_independence();
    test_lockstep();
    test_allocation();
    return tu_done("test_sim");
}
