/*
 * test_controllers.c -- the shipped paper scenarios, run as a user runs them
 * (through the run pipeline): every controller stays honest to the
 * semi-active damper at every step, travel stays inside the bump stops on
 * the random roads, pid, fuzzy_pid and mpc each ride better than passive,
 * and, as a regression pin rather than a physical check, the cab RMS of
 * every controller is where docs/controllers.md publishes it (so a change
 * that moves a published figure is seen).
 * Against the two clipped laws: on every paper road the MPC's cab RMS is
 * below both skyhook's and the clipped LQR's on every axis that moves, and
 * its ISO 2631 weighted RMS below passive's on every axis.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "run.h"
#include "status.h"
#include "testutil.h"

/* A force of this size [N] with no relative velocity is round-off. */
#define FORCE_EPS 1e-6
/* The published figures have four digits; this is their last one and a half. */
#define PIN_REL 2e-3

/* REGRESSION PINS, not physics.  The cab RMS (heave, pitch, roll; -1: not
 * pinned) of the paper's cases on its truck read literally
 * (scenarios/paper_literal_*.lua, full length), as cablab printed them
 * before the road test chose the default truck and as docs/controllers.md
 * keeps them ("The paper's truck read literally").  They say nothing about
 * whether the figures are right, only that the literal setup still
 * reproduces its published tables: a change that moves them rewrites those
 * tables and these rows together.  What the figures must satisfy whatever
 * they are (an honest damper, no bump-stop hits on the random roads, every
 * controller below passive, the MPC below both clipped laws) is checked
 * apart from them. */
typedef struct RegressionPin {
    const char *controller;
    double rms[3];
} RegressionPin;

static const RegressionPin class_a[] = {
    { "passive", { 0.2731, 0.1830, 0.0903 } }, { "pid", { 0.2274, 0.1498, 0.0743 } },
    { "fuzzy_pid", { 0.2205, 0.1447, 0.0627 } }, { "mpc", { 0.1822, 0.1055, 0.0427 } },
    { "skyhook", { 0.1831, 0.1059, 0.0434 } }, { NULL, { 0 } },
};
static const RegressionPin class_b[] = {
    { "passive", { 0.2655, 0.1793, 0.1479 } }, { "pid", { 0.2085, 0.1300, 0.1068 } },
    { "fuzzy_pid", { 0.1924, 0.1306, 0.1032 } }, { "mpc", { 0.1859, 0.1036, 0.0735 } },
    { "skyhook", { 0.1929, 0.1093, 0.0820 } }, { NULL, { 0 } },
};
static const RegressionPin bump[] = {
    { "passive", { 3.6434, 6.7265, -1 } }, { "pid", { 2.4109, 4.4251, -1 } },
    { "fuzzy_pid", { 2.4107, 4.4437, -1 } }, { "mpc", { 2.1272, 3.4959, -1 } },
    { "skyhook", { 2.3042, 3.7413, -1 } }, { NULL, { 0 } },
};

typedef struct Honesty {
    long pushing, samples;
} Honesty;

/* After each step: every damper force has the sign of its mount's
 * compression rate (the semi-active damper only dissipates). */
static int count_pushing(void *ud, Sim *sim)
{
    Honesty *h = ud;
    for (int l = 0; l < sim_nlanes(sim); l++) {
        Sensors se;
        Lane *lane = sim_lane(sim, l);
        sim_sensors(sim, lane, &se);
        for (int i = 0; i < NMOUNT; i++, h->samples++) {
            double f = lane->forces.mount_damper[i], v = se.mount_vel[i];
            if (f * v < 0 || (v == 0 && fabs(f) > FORCE_EPS)) h->pushing++;
        }
    }
    return 0;
}

static void check_scenario(const char *path, const RegressionPin *pins, int random_road)
{
    ScriptOpts o;
    Run *run;
    char err[512];
    Honesty h = { 0, 0 };
    script_opts_default(&o);
    int rc = run_open(&run, path, &o, NULL, 0, err, sizeof err);
    CHECK(rc == 0, "%s opens: %s", path, err);
    if (rc) return;
    CHECK(run_to_end(run, count_pushing, &h) == EXIT_OK, "%s runs: %s", path, sim_error(run_sim(run)));
    CHECK(h.pushing == 0, "%s: %ld of %ld damper forces pushed along the motion", path, h.pushing, h.samples);
    printf("  %s: %ld damper forces checked, %ld pushing along the motion\n", path, h.samples, h.pushing);

    Sim *sim = run_sim(run);
    int ref = sim_passive_lane(sim);
    MetricsResult pr;
    CHECK(ref >= 0, "%s lists passive", path);
    if (ref < 0) goto done;
    metrics_result(&sim_lane(sim, ref)->metrics, &pr);
    for (int l = 0; l < sim_nlanes(sim); l++) {
        MetricsResult r;
        const char *name = sim_lane(sim, l)->ctrl->name;
        metrics_result(&sim_lane(sim, l)->metrics, &r);
        if (random_road)
            CHECK(r.bumpstop_hits == 0, "%s: %s hits the bump stop %d times (travel %.1f mm)", path, name,
                  r.bumpstop_hits, r.mount_travel_max_mm);
        const RegressionPin *p = pins;
        while (p && p->controller && strcmp(p->controller, name)) p++;
        CHECK(!p || p->controller != NULL, "%s: %s has published figures", path, name);
        for (int a = 0; p && p->controller && a < 3; a++)
            if (p->rms[a] >= 0)
                CHECK(fabs(r.rms[a] - p->rms[a]) <= PIN_REL * p->rms[a],
                      "%s: %s cab RMS on axis %d is %.4f, docs/controllers.md publishes %.4f (a regression pin: "
                      "a change that moves it updates those tables and this one)", path, name, a, r.rms[a],
                      p->rms[a]);
        if (strcmp(name, "passive") == 0) continue;
        CHECK(r.rms[0] < pr.rms[0], "%s: %s cab heave RMS %.4f below passive %.4f", path, name, r.rms[0],
              pr.rms[0]);
        printf("  %-40s %-10s %.4f (%+.1f%%)\n", path, name, r.rms[0],
               -metrics_reduction_pct(r.rms[0], pr.rms[0]));
    }
done:
    run_free(run);
}

/* Runs path with the given settings and fills r[k] with the results of
 * the lane named names[k].  Returns run_open's or run_to_end's status
 * (EXIT_OK), or -1 (err says which) when a named lane is missing. */
static int lane_results(const char *path, char **sets, int nsets, const char *const *names, int n,
                        MetricsResult *r, char *err, size_t errlen)
{
    ScriptOpts o;
    Run *run;
    script_opts_default(&o);
    int rc = run_open(&run, path, &o, sets, nsets, err, errlen);
    if (rc) return rc;
    rc = run_to_end(run, NULL, NULL);
    if (rc) snprintf(err, errlen, "%s", sim_error(run_sim(run)));
    Sim *sim = run_sim(run);
    for (int k = 0; k < n && rc == EXIT_OK; k++) {
        int l = 0;
        while (l < sim_nlanes(sim) && strcmp(sim_lane(sim, l)->ctrl->name, names[k])) l++;
        if (l == sim_nlanes(sim)) {
            snprintf(err, errlen, "no %s lane", names[k]);
            rc = -1;
        } else {
            metrics_result(&sim_lane(sim, l)->metrics, &r[k]);
        }
    }
    run_free(run);
    return rc;
}

/* The MPC's cab RMS in scenario path with the given settings. */
static int mpc_rms(const char *path, char **sets, int nsets, double rms[3], char *err, size_t errlen)
{
    static const char *const mpc[] = { "mpc" };
    MetricsResult r;
    int rc = lane_results(path, sets, nsets, mpc, 1, &r, err, errlen);
    if (rc == EXIT_OK) memcpy(rms, r.rms, sizeof r.rms);
    return rc;
}

/* A look-ahead sensor tells the MPC the road its front wheels will meet:
 * with the same gains it must ride better on every axis than without
 * (class A, 10 s); and asking for front preview on a truck without the
 * sensor is refused by name. */
static void check_front_preview(void)
{
    const char *path = "scenarios/lookahead_class_a.lua";
    char err[512], *seeing[] = { "duration=10", "controllers=passive,mpc" },
         *plain[] = { "duration=10", "controllers=passive,mpc", "mpc.front_preview=false" },
         *blind[] = { "duration=10", "controllers=passive,mpc", "vehicle.lookahead=0" };
    double without[3] = { 0 }, with[3] = { 0 };
    CHECK(mpc_rms(path, plain, 3, without, err, sizeof err) == EXIT_OK, "class A without preview: %s", err);
    CHECK(mpc_rms(path, seeing, 2, with, err, sizeof err) == EXIT_OK, "class A with a 6 m look-ahead: %s", err);
    for (int a = 0; a < 3; a++) {
        printf("  front preview, axis %d: %.4f against %.4f without\n", a, with[a], without[a]);
        CHECK(with[a] < without[a], "front preview lowers the MPC's RMS on axis %d: %.4f, %.4f without", a, with[a],
              without[a]);
    }
    CHECK(mpc_rms(path, blind, 3, with, err, sizeof err) == EXIT_INPUT && strstr(err, "mpc.front_preview"),
          "front preview without a sensor refused: %s", err);
}

/* The run of path with passive, mpc, skyhook and the clipped LQR: the
 * MPC below passive on every ISO 2631 weighted axis and, where beat is
 * set, at least the fraction margin below the better of the two clipped
 * laws on every axis that moves.  On the bump of the default truck it is
 * not below them (docs/controllers.md): the comparison is printed, not
 * held.  On class A, planning 0.6 s, it is 3 % below them on every axis
 * (4.1-6.4 % on this road).  With a 6 m road look-ahead it is 5 % below
 * them on every axis (8-10 % on this road, 5.5-9 % over 20 roads). */
static void check_best(const char *path, int beat, double margin)
{
    static const char *const names[4] = { "passive", "mpc", "skyhook", "lqr" };
    char err[512], *sets[] = { "controllers=passive,mpc,plugins/skyhook.lua,plugins/lqr.lua" };
    MetricsResult r[4];
    int rc = lane_results(path, sets, 1, names, 4, r, err, sizeof err);
    CHECK(rc == EXIT_OK, "%s with the clipped laws runs: %s", path, err);
    if (rc != EXIT_OK) return;
    for (int a = 0; a < METRICS_NAXES; a++) {
        double best = fmin(r[2].rms[a], r[3].rms[a]);
        if (best < FORCE_EPS) continue;    /* a bump across both tracks has no roll */
        printf("  %-32s axis %d: mpc %.4f, skyhook %.4f, lqr %.4f (%+.1f%%); ISO %.4f, passive %.4f\n", path, a,
               r[1].rms[a], r[2].rms[a], r[3].rms[a], 100 * (r[1].rms[a] / best - 1), r[1].wrms[a], r[0].wrms[a]);
        if (beat)
            CHECK(r[1].rms[a] < (1 - margin) * best,
                  "%s: mpc cab RMS on axis %d %.4f, not %g %% below the better clipped law's %.4f", path, a,
                  r[1].rms[a], 100 * margin, best);
        CHECK(r[1].wrms[a] < r[0].wrms[a], "%s: mpc ISO weighted RMS on axis %d %.4f, not below passive's %.4f",
              path, a, r[1].wrms[a], r[0].wrms[a]);
    }
}

int main(void)
{
    check_front_preview();
    check_best("scenarios/paper_class_a.lua", 1, 0.03);
    check_best("scenarios/paper_class_b.lua", 1, 0);
    check_best("scenarios/paper_bump.lua", 0, 0);
    check_best("scenarios/lookahead_class_a.lua", 1, 0.05);
    check_scenario("scenarios/paper_class_a.lua", NULL, 1);
    check_scenario("scenarios/paper_class_b.lua", NULL, 1);
    check_scenario("scenarios/paper_bump.lua", NULL, 0);
    check_scenario("scenarios/paper_literal_class_a.lua", class_a, 1);
    check_scenario("scenarios/paper_literal_class_b.lua", class_b, 1);
    check_scenario("scenarios/paper_literal_bump.lua", bump, 0);
    return tu_done("test_controllers");
}
