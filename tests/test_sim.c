/*
 * test_sim.c -- the runner and the integration: results do not depend on
 * the step, lanes in lockstep see one road, the sensor view is the
 * lane's state's, and the weighted allocation makes the axis commands it
 * was asked for.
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
    static const char *const names[] = { "pid", "passive", "pid" };
    Scenario s;
    char err[256];
    MetricsResult r0, r1, rp;
    scenario_default(&s);
    s.duration = 5;
    Sim *sim = sim_new(&s, err, sizeof err);
    CHECK(sim != NULL, "sim: %s", err);
    if (!sim) return;
    for (int i = 0; i < 3; i++) {
        Ctrl *c = scenario_ctrl_new(&s, names[i], sim_model(sim), err, sizeof err);
        CHECK(c != NULL, "lane %d, %s: %s", i, names[i], err);
        if (!c) goto done;
        CHECK(sim_add_lane(sim, c) == i, "lane %d, %s: added", i, names[i]);
    }
    int rc = 0;
    long k = 0;
    while (k < 5000 && rc == 0) rc = sim_step(sim), k++;
    CHECK(rc == 0, "5000 steps: step %ld failed: %s", k, sim_error(sim));
    metrics_result(&sim_lane(sim, 0)->metrics, &r0);
    metrics_result(&sim_lane(sim, 1)->metrics, &rp);
    metrics_result(&sim_lane(sim, 2)->metrics, &r1);
    CHECK(r0.rms[0] > 0 && r0.rms[0] != rp.rms[0], "the PID lanes ran, and not as passive (heave RMS %g, passive %g)",
          r0.rms[0], rp.rms[0]);
    CHECK(memcmp(r0.rms, r1.rms, sizeof r0.rms) == 0, "same controller, same road, same result");
done:
    sim_free(sim);
}

/* The sensor view is read from the one evaluation of the elements at the
 * end of a step (Lane.forces), not evaluated again: it must be exactly that
 * of the lane's state now, after steps and after a new truck is taken over
 * (a reload), when the forces of the last step belong to the old truck. */
static void check_view(Sim *sim, const char *when)
{
    static const double zero[NWHEEL] = { 0 };
    const Model *m = sim_model(sim);
    const Lane *l = sim_lane(sim, 0);
    Sensors v;
    ModelForces f;
    double defl[NELEM], rate[NELEM], xdot[NX];
    sim_sensors(sim, l, &v);
    model_deflections(m, l->x, v.road, defl);
    model_deflections(m, l->x + NQ, zero, rate);
    model_deriv(m, l->x, v.road, &sim_scenario(sim)->actuator, l->u_cmd, xdot, &f);
    int ok = 1;
    for (int i = 0; i < NMOUNT; i++) {
        int e = E_MOUNT + i;
        ok &= v.mount_travel[i] == defl[e] - m->defl0[e] && v.mount_vel[i] == rate[e] &&
              v.mount_passive[i] == damper_force(&m->damper[e], rate[e]) && v.tire_force[i] == f.elem[E_TIRE + i];
    }
    for (int r = 0; r < 3; r++) ok &= v.cab_acc[r] == xdot[NQ + Q_ZC + r];
    CHECK(ok, "%s: the sensor view is the state's (mount 1 travel %.17g, from the state %.17g; cab heave acc %.17g, %.17g)",
          when, v.mount_travel[0], defl[E_MOUNT] - m->defl0[E_MOUNT], v.cab_acc[0], xdot[NQ + Q_ZC]);
}

static void test_sensors_of_state(void)
{
    Scenario s, heavier;
    Model m;
    char err[256];
    int status, rc = 0;
    scenario_default(&s);
    Sim *sim = sim_build(&s, NULL, NULL, &status, err, sizeof err);
    CHECK(sim != NULL, "sim: %s", err);
    if (!sim) return;
    for (int k = 0; k < 300 && rc == 0; k++) rc = sim_step(sim);
    CHECK(rc == 0, "300 steps: %s", sim_error(sim));
    check_view(sim, "after 300 steps");
    heavier = s;
    heavier.vehicle.m_cab *= 1.3;
    CHECK(sim_model_for(sim, &heavier, &m, err, sizeof err) == 0, "a heavier cab: %s", err);
    sim_take(sim, &heavier, &m);
    check_view(sim, "after a heavier cab is taken over");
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
    test_sensors_of_state();
    test_allocation();
    return tu_done("test_sim");
}
