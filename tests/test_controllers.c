/*
 * test_controllers.c -- the shipped paper scenarios, as a user runs them:
 * every controller stays honest to the semi-active damper at every step,
 * travel stays inside the bump stops on the random roads, and pid,
 * fuzzy_pid and mpc each ride better (cab heave RMS) than passive.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "script.h"
#include "sim.h"
#include "testutil.h"

/* A force of this size [N] with no relative velocity is round-off. */
#define FORCE_EPS 1e-6

static void check_scenario(const char *path, double duration, int random_road)
{
    ScriptOpts o;
    Scenario s;
    char err[512];
    script_opts_default(&o);
    Script *sc = script_new(&o, err, sizeof err);
    CHECK(sc && script_load_scenario(sc, path, &s, err, sizeof err) == 0, "%s loads: %s", path, err);
    s.duration = duration;
    Sim *sim = sim_new(&s, err, sizeof err);
    CHECK(sim != NULL, "%s: sim: %s", path, err);
    if (!sim) return;
    for (int i = 0; i < s.ncontrollers; i++) {
        Ctrl *c = script_make_ctrl(sc, &s, sim_model(sim), s.controllers[i], err, sizeof err);
        CHECK(c != NULL, "%s: controller %s: %s", path, s.controllers[i], err);
        if (c) sim_add_lane(sim, c);
    }
    long n = (long)llround(s.duration / s.dt), pushing = 0, samples = 0;
    for (long k = 0; k < n; k++) {
        if (sim_step(sim)) {
            CHECK(0, "%s: %s", path, sim_error(sim));
            break;
        }
        for (int l = 0; l < sim_nlanes(sim); l++) {
            Sensors se;
            Lane *lane = sim_lane(sim, l);
            sim_sensors(sim, lane, &se);
            for (int i = 0; i < NMOUNT; i++, samples++) {
                double f = lane->forces.mount_damper[i], v = se.mount_vel[i];
                /* dissipative: the damper force has the sign of the compression rate */
                if (f * v < 0 || (v == 0 && fabs(f) > FORCE_EPS)) pushing++;
            }
        }
    }
    CHECK(pushing == 0, "%s: %ld of %ld damper forces pushed along the motion", path, pushing, samples);
    printf("  %s: %ld damper forces checked, %ld pushing along the motion\n", path, samples, pushing);

    MetricsResult pr;
    int ref = -1;
    for (int l = 0; l < sim_nlanes(sim); l++)
        if (strcmp(sim_lane(sim, l)->ctrl->name, "passive") == 0) ref = l;
    CHECK(ref >= 0, "%s lists passive", path);
    if (ref < 0) return;
    metrics_result(&sim_lane(sim, ref)->metrics, &pr);
    for (int l = 0; l < sim_nlanes(sim); l++) {
        MetricsResult r;
        const char *name = sim_lane(sim, l)->ctrl->name;
        metrics_result(&sim_lane(sim, l)->metrics, &r);
        if (random_road)
            CHECK(r.bumpstop_hits == 0, "%s: %s hits the bump stop %d times (travel %.1f mm)", path, name,
                  r.bumpstop_hits, r.mount_travel_max_mm);
        if (strcmp(name, "pid") && strcmp(name, "fuzzy_pid") && strcmp(name, "mpc")) continue;
        char what[160];
        snprintf(what, sizeof what, "%s: %s cab heave RMS below passive (%.4f)", path, name, pr.rms[0]);
        CHECK(r.rms[0] < pr.rms[0], "%s: %.4f vs %.4f", what, r.rms[0], pr.rms[0]);
        printf("  %-60s %.4f (%+.1f%%)\n", what, r.rms[0], -metrics_reduction_pct(r.rms[0], pr.rms[0]));
    }
    sim_free(sim);
    script_free(sc);
}

int main(void)
{
    check_scenario("scenarios/paper_class_a.lua", 10, 1);
    check_scenario("scenarios/paper_class_b.lua", 10, 1);
    check_scenario("scenarios/paper_bump.lua", 5, 0);
    return tu_done("test_controllers");
}
