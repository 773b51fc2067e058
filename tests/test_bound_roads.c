/*
 * test_bound_roads.c -- the lane "bound" (boundlane.h) on a short window
 * of each paper road, with every shipped controller beside it: its
 * objective is below every controller's, the simulation's replay of it
 * agrees with what the optimiser predicted within 1 %, and no damper
 * force of the replay ever leaves its band.  On the bump, the same under
 * both tracks, the replay's roll stays at passive's: none, to round-off
 * (left and right are tied, bound.h), whichever of the starts (the best
 * three controllers, the MPC among them) won.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "bound.h"
#include "boundlane.h"
#include "run.h"
#include "testutil.h"

/* Every shipped controller: the built-ins and the plugins. */
#define SHIPPED "controllers=passive,pid,fuzzy_pid,mpc,plugins/skyhook.lua,plugins/lqr.lua,plugins/groundhook.lua"

typedef struct Band {
    int lane;
    double worst;     /* the farthest a damper force fell outside its band [N] */
} Band;

static int watch_band(void *ud, Sim *sim)
{
    Band *w = ud;
    const Lane *l = sim_lane(sim, w->lane);
    for (int i = 0; i < NMOUNT; i++) {
        double lo, hi, f = l->forces.mount_damper[i];
        actuator_band(&sim_scenario(sim)->actuator, l->forces.mount_passive[i], &lo, &hi);
        w->worst = fmax(w->worst, fmax(lo - f, f - hi));
    }
    return 0;
}

/* The objective of lane i against passive, as tune and bound count it. */
static double objective(Sim *sim, int i)
{
    MetricsResult r, p;
    metrics_result(&sim_lane(sim, i)->metrics, &r);
    metrics_result(&sim_lane(sim, sim_passive_lane(sim))->metrics, &p);
    double j = 0;
    int n = 0;
    for (int a = 0; a < BOUND_NAXES; a++)
        if (p.rms[a] >= BOUND_ROUND_OFF) j += r.rms[a] / p.rms[a], n++;
    return j / n;
}

static void check_road(const char *path, int symmetric)
{
    char *sets[] = { SHIPPED, "duration=2.5", "settle=0.5" };
    char err[512];
    ScriptOpts opts;
    Run *run = NULL;
    BoundLane *bl = NULL;
    BoundLaneCfg cfg;
    script_opts_default(&opts);
    bound_lane_cfg_default(&cfg);
    cfg.max_iter = 60;
    cfg.quiet = 1;
    CHECK(run_open(&run, path, &opts, sets, 3, err, sizeof err) == 0, "%s opens: %s", path, err);
    if (!run) return;
    CHECK(bound_lane_attach(run, &cfg, &bl, err, sizeof err) == 0, "%s: the bound is found: %s", path, err);
    if (!bl) goto done;
    Sim *sim = run_sim(run);
    Band band = { sim_nlanes(sim) - 1, 0 };
    CHECK(run_to_end(run, watch_band, &band) == 0, "%s: the replay runs", path);
    double pred, rep;
    bound_lane_objective(bl, &pred, &rep);
    printf("%s: bound J %.4f replayed, %.4f predicted; farthest out of the band %.3g N\n", path, rep, pred,
           band.worst);
    CHECK_REL(rep, pred, 0.01, "replayed J = predicted within 1 %");
    CHECK(band.worst <= 1e-9, "%s: the replay never leaves the band (%g N)", path, band.worst);
    MetricsResult rb, rp;
    metrics_result(&sim_lane(sim, band.lane)->metrics, &rb);
    metrics_result(&sim_lane(sim, sim_passive_lane(sim))->metrics, &rp);
    printf("  roll RMS: passive %.3g, bound %.3g rad/s^2\n", rp.rms[BOUND_ROLL], rb.rms[BOUND_ROLL]);
    CHECK((rp.rms[BOUND_ROLL] < BOUND_ROUND_OFF) == symmetric, "%s: passive rolls exactly when the tracks differ",
          path);
    if (symmetric)
        CHECK(rb.rms[BOUND_ROLL] < BOUND_ROUND_OFF, "%s: the bound does not roll the cab (%g rad/s^2)", path,
              rb.rms[BOUND_ROLL]);
    for (int i = 0; i < sim_nlanes(sim) - 1; i++) {
        if (i == sim_passive_lane(sim)) continue;
        double j = objective(sim, i);
        printf("  %-22s J %.4f\n", sim_lane(sim, i)->ctrl->name, j);
        CHECK(rep < j, "%s: the bound (%.4f) below %s (%.4f)", path, rep, sim_lane(sim, i)->ctrl->name, j);
    }
done:
    bound_lane_free(bl);
    run_free(run);
}

int main(void)
{
    check_road("scenarios/paper_class_a.lua", 0);
    check_road("scenarios/paper_class_b.lua", 0);
    check_road("scenarios/paper_bump.lua", 1);
    return tu_done("test_bound_roads");
}
