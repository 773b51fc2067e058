/*
 * test_mpc_ride.c -- re-solves that share the MPC plan's linearisation
 * (mpc.relinearise, the default) ride as re-solves that each linearise:
 * on the three paper scenarios in full, the MPC's cab RMS of heave, pitch
 * and roll within 0.5 % of the every-solve MPC's on each axis, with most
 * re-solves sharing on the random roads.
 */
#include <math.h>
#include <stdio.h>

#include "metrics.h"
#include "mpc.h"
#include "run.h"
#include "testutil.h"

#define RIDE_REL 5e-3   /* the most a speed-up may move a ride figure */
#define NO_AXIS 1e-2    /* an axis below this fraction of the largest is not excited */

/* The MPC alone on path, with one more setting; its results and figures. */
static int mpc_ride(const char *path, char *set, MetricsResult *r, MpcStats *st)
{
    char *sets[] = { "controllers=mpc", set };
    char err[512];
    ScriptOpts opts;
    Run *run = NULL;
    script_opts_default(&opts);
    int rc = run_open(&run, path, &opts, sets, 2, err, sizeof err);
    CHECK(rc == 0, "%s opens with %s: %s", path, set, err);
    if (rc) return -1;
    rc = run_to_end(run, NULL, NULL);
    CHECK(rc == 0, "%s runs with %s: %s", path, set, sim_error(run_sim(run)));
    const Lane *l = sim_lane(run_sim(run), 0);
    metrics_result(&l->metrics, r);
    mpc_stats(l->ctrl, st);
    run_free(run);
    return rc;
}

static void check_road(const char *path, int random_road)
{
    static const char *const axis[3] = { "heave", "pitch", "roll" };
    MetricsResult every, shared;
    MpcStats se, ss;
    if (mpc_ride(path, "mpc.relinearise=1", &every, &se) || mpc_ride(path, "mpc.relinearise=0", &shared, &ss))
        return;
    long solves = ss.solves + ss.cold_solves;
    printf("%s: %ld of %ld solves linearised\n", path, ss.linearisations, solves);
    const double largest = fmax(every.rms[0], fmax(every.rms[1], every.rms[2]));
    for (int a = 0; a < 3; a++) {
        /* no roll on the bump across both tracks: what there is (up to
         * 1e-3 of pitch) is rounding that a change of the QP's active
         * set grows, the mounts summed in an order no mirror keeps */
        if (every.rms[a] < NO_AXIS * largest) continue;
        double rel = shared.rms[a] / every.rms[a] - 1;
        printf("  %-5s RMS %.5f every solve, %.5f shared: %+.2f %%\n", axis[a], every.rms[a], shared.rms[a],
               100 * rel);
        CHECK(fabs(rel) < RIDE_REL, "%s: shared linearisations move the %s RMS by %+.2f %%", path, axis[a],
              100 * rel);
    }
    if (random_road)
        CHECK(ss.linearisations < solves / 2, "%s: most re-solves share (%ld linearisations, %ld solves)", path,
              ss.linearisations, solves);
}

int main(void)
{
    check_road("scenarios/paper_class_a.lua", 1);
    check_road("scenarios/paper_class_b.lua", 1);
    check_road("scenarios/paper_bump.lua", 0);
    return tu_done("test_mpc_ride");
}
