/*
 * test_run.c -- the run pipeline's reload, as a transaction:
 *   - a reload of an unchanged file changes nothing: the same controller
 *     objects, the same truck states, and at the end figures identical to
 *     a run that was never reloaded;
 *   - a reload that fails (a controller that does not load, together with
 *     a new cab mass) leaves the running truck exactly as it was;
 *   - a changed plugin parameter replaces that plugin only (the MPC keeps
 *     its state) and restarts the figures from the reload;
 *   - a new cab mass rebuilds the truck without a jolt: the trucks keep
 *     their deviation from equilibrium;
 *   - a new wheelbase restarts the run, and the rear wheels read the road
 *     the front ones read L/u earlier, L the new wheelbase;
 *   - 100 reloads of a scenario whose load leaves failed inner runs holding
 *     Lua controllers keep the resident memory bounded (each state is
 *     closed when its last controller goes).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "run.h"
#include "status.h"
#include "testutil.h"

/* The scenario, in a fresh directory (its plugins come from the data dir). */
static char dir[] = "/tmp/cablab-test-run-XXXXXX", scn_path[64], new_path[64];
#define SCN scn_path

/* Writes the test scenario with the given cab mass, skyhook gain, extra
 * controller (may be "") and wheelbase term d1. */
static void write_scenario(double cab_mass, double c_sky, const char *extra, double d1)
{
    FILE *f = fopen(new_path, "w");
    fprintf(f,
            "return cablab.scenario {\n"
            "  name = 'reload test', duration = 4, settle = 0.5,\n"
            "  road = { class = 'B', speed = 10, seed = 3 },\n"
            "  vehicle = { cab_mass = %.17g, d1 = %.17g },\n"
            "  controllers = { 'passive', 'mpc', 'plugins/skyhook.lua'%s },\n"
            "  skyhook = { c_sky = %.17g },\n"
            "}\n",
            cab_mass, d1, extra, c_sky);
    fclose(f);
    rename(new_path, SCN);       /* as editors save */
}

static Run *open_run(void)
{
    ScriptOpts o;
    Run *r;
    char err[512];
    script_opts_default(&o);
    int rc = run_open(&r, SCN, &o, NULL, 0, err, sizeof err);
    CHECK(rc == EXIT_OK, "the scenario opens: %s", err);
    return rc ? NULL : r;
}

static void steps(Run *r, double seconds)
{
    long n = lround(seconds / sim_scenario(run_sim(r))->dt);
    for (long k = 0; k < n; k++)
        if (run_step(r)) {
            CHECK(0, "steps: %s", sim_error(run_sim(r)));
            return;
        }
}

/* The rear wheels meet what the front ones met L/u earlier, L the
 * wheelbase of the truck now running: over 1.5 s the road under each rear
 * wheel, as the truck gets it (its sensor view), is the front wheel's of
 * its side delayed by L/u, interpolated between the steps, at several
 * times; delayed by the wheelbase with the old d1 it is not. */
static void rear_follows_front(Run *r, double old_d1)
{
    enum { T_MAX_MS = 1500 };
    static double front[T_MAX_MS + 1][2], rear[T_MAX_MS + 1][2];
    const double times[] = { 0.6, 0.8, 1.0, 1.2, 1.4 };
    Sim *sim = run_sim(r);
    const double dt = sim_scenario(sim)->dt, u = sim_scenario(sim)->road.speed;
    const double d2 = sim_model(sim)->p.d2, L = sim_model(sim)->p.d1 + d2, L_old = old_d1 + d2;
    long n = lround(T_MAX_MS * 1e-3 / dt);
    CHECK(dt == 1e-3, "the scenario steps 1 ms (%g s)", dt);
    if (dt != 1e-3) return;
    double err = 0, err_old = 0, max_h = 0;
    for (long k = 0; k <= n; k++) {
        Sensors s;
        if (k && run_step(r)) {
            CHECK(0, "steps: %s", sim_error(sim));
            return;
        }
        sim_sensors(sim, sim_lane(sim, 0), &s);
        /* wheels 1 FL, 2 FR, 3 RR, 4 RL: RR follows FR, RL follows FL */
        front[k][0] = s.road[0], front[k][1] = s.road[1];
        rear[k][0] = s.road[3], rear[k][1] = s.road[2];
    }
    for (size_t i = 0; i < sizeof times / sizeof times[0]; i++) {
        long k = lround(times[i] / dt);
        for (int side = 0; side < 2; side++) {
            double at = (times[i] - L / u) / dt, at_old = (times[i] - L_old / u) / dt;
            long j = (long)floor(at), j_old = (long)floor(at_old);
            double w = at - (double)j, w_old = at_old - (double)j_old;
            double delayed = (1 - w) * front[j][side] + w * front[j + 1][side];
            double delayed_old = (1 - w_old) * front[j_old][side] + w_old * front[j_old + 1][side];
            err = fmax(err, fabs(rear[k][side] - delayed));
            err_old = fmax(err_old, fabs(rear[k][side] - delayed_old));
            max_h = fmax(max_h, fabs(rear[k][side]));
        }
    }
    /* the interpolation between 1 cm of road costs well under a micrometre
     * on a class B road; the old wheelbase is 20 cm off */
    CHECK(err < 1e-6 && err_old > 100 * err,
          "the rear wheels read the road L = %.2f m behind the front (off by %.2g m at most; by %.2g m with L = %.2f m; "
          "heights up to %.2g m)", L, err, err_old, L_old, max_h);
}

/* Every lane's state and controller, for "nothing changed". */
typedef struct Snapshot {
    int n;
    Ctrl *ctrl[SIM_MAX_LANES];
    double x[SIM_MAX_LANES][NX];
    double cab_mass, t;
} Snapshot;

static void snap(Run *r, Snapshot *s)
{
    Sim *sim = run_sim(r);
    s->n = sim_nlanes(sim);
    for (int l = 0; l < s->n; l++) {
        s->ctrl[l] = sim_lane(sim, l)->ctrl;
        memcpy(s->x[l], sim_lane(sim, l)->x, sizeof s->x[l]);
    }
    s->cab_mass = sim_model(sim)->p.m_cab;
    s->t = sim_time(sim);
}

static int same(const Snapshot *a, const Snapshot *b)
{
    if (a->n != b->n || a->cab_mass != b->cab_mass || a->t != b->t) return 0;
    for (int l = 0; l < a->n; l++)
        if (a->ctrl[l] != b->ctrl[l] || memcmp(a->x[l], b->x[l], sizeof a->x[l])) return 0;
    return 1;
}

static void unchanged_reloads(void)
{
    char err[512];
    RunReload what;
    Snapshot before, after;
    write_scenario(980, 5000, "", 2.4);
    Run *a = open_run(), *b = open_run();
    if (!a || !b) return;
    steps(a, 1.5);
    snap(a, &before);
    write_scenario(980, 5000, "", 2.4);              /* the same text, saved again */
    CHECK(run_reload(a, &what, err, sizeof err) == EXIT_OK, "an unchanged reload succeeds: %s", err);
    snap(a, &after);
    CHECK(what == RUN_RELOAD_NOTHING, "an unchanged reload says nothing changed (%d)", (int)what);
    CHECK(same(&before, &after), "an unchanged reload keeps every controller and truck state");
    steps(a, 1.0);
    CHECK(run_reload(a, &what, err, sizeof err) == EXIT_OK && what == RUN_RELOAD_NOTHING, "a second one too");
    steps(a, 1.5);
    steps(b, 4.0);
    for (int l = 0; l < sim_nlanes(run_sim(a)); l++) {
        MetricsResult ra, rb;
        metrics_result(&sim_lane(run_sim(a), l)->metrics, &ra);
        metrics_result(&sim_lane(run_sim(b), l)->metrics, &rb);
        CHECK(memcmp(ra.rms, rb.rms, sizeof ra.rms) == 0,
              "%s: RMS after two unchanged reloads %.6f %.6f %.6f, without %.6f %.6f %.6f",
              sim_lane(run_sim(a), l)->ctrl->name, ra.rms[0], ra.rms[1], ra.rms[2], rb.rms[0], rb.rms[1], rb.rms[2]);
    }
    run_free(a);
    run_free(b);
}

static void failed_reload(void)
{
    char err[512] = "";
    RunReload what;
    Snapshot before, after;
    write_scenario(980, 5000, "", 2.4);
    Run *r = open_run();
    if (!r) return;
    steps(r, 1.0);
    snap(r, &before);
    write_scenario(1200, 5000, ", 'plugins/no_such_plugin.lua'", 2.4);
    int rc = run_reload(r, &what, err, sizeof err);
    CHECK(rc == EXIT_INPUT, "a reload with a missing plugin fails with %d: %s", rc, err);
    CHECK(strstr(err, "no_such_plugin") != NULL, "its message names the plugin: %s", err);
    snap(r, &after);
    CHECK(same(&before, &after), "the running truck is exactly as it was (cab mass %g, lanes %d)", after.cab_mass,
          after.n);
    CHECK(run_scenario(r)->vehicle.m_cab == 980, "the running scenario keeps its cab mass");
    run_free(r);
}

static void changed_reloads(void)
{
    char err[512];
    RunReload what;
    Snapshot before;
    write_scenario(980, 5000, "", 2.4);
    Run *r = open_run();
    if (!r) return;
    steps(r, 1.0);
    snap(r, &before);
    Sim *sim = run_sim(r);

    write_scenario(980, 3000, "", 2.4);
    CHECK(run_reload(r, &what, err, sizeof err) == EXIT_OK && what == RUN_RELOAD_CONTROLLERS,
          "a new skyhook gain replaces controllers: %s", err);
    CHECK(sim_lane(sim, 0)->ctrl == before.ctrl[0] && sim_lane(sim, 1)->ctrl == before.ctrl[1],
          "passive and the MPC keep their controller objects");
    CHECK(sim_lane(sim, 2)->ctrl != before.ctrl[2], "the skyhook is new");
    CHECK(sim_lane(sim, 0)->since == sim_time(sim), "the figures count from the reload");
    CHECK(memcmp(sim_lane(sim, 1)->x, before.x[1], sizeof before.x[1]) == 0, "the trucks did not move");

    double dev[NQ];
    for (int j = 0; j < NQ; j++) dev[j] = sim_lane(sim, 0)->x[j] - sim_model(sim)->q0[j];
    write_scenario(1100, 3000, "", 2.4);
    CHECK(run_reload(r, &what, err, sizeof err) == EXIT_OK && what == RUN_RELOAD_VEHICLE,
          "a new cab mass rebuilds the truck: %s", err);
    CHECK(sim_model(sim)->p.m_cab == 1100, "the truck has the new cab mass");
    CHECK(sim_lane(sim, 1)->ctrl != before.ctrl[1], "the MPC is made again for the new truck");
    int kept = 1;
    for (int j = 0; j < NQ; j++) kept &= fabs(sim_lane(sim, 0)->x[j] - sim_model(sim)->q0[j] - dev[j]) < 1e-12;
    CHECK(kept, "each truck keeps its deviation from equilibrium (no jolt)");
    steps(r, 0.5);

    write_scenario(1100, 3000, "", 2.6);
    CHECK(run_reload(r, &what, err, sizeof err) == EXIT_OK && what == RUN_RELOAD_RESTARTED,
          "a new wheelbase restarts the run: %s", err);
    CHECK(sim_time(run_sim(r)) == 0, "from t = 0");
    CHECK(sim_model(run_sim(r))->p.d1 == 2.6, "with the new d1");
    rear_follows_front(r, 2.4);
    run_free(r);
}

/* Resident memory of this process [MB], from /proc. */
static double rss_mb(void)
{
    char line[256];
    double kb = 0;
    FILE *f = fopen("/proc/self/status", "r");
    while (f && fgets(line, sizeof line, f))
        if (sscanf(line, "VmRSS: %lf", &kb) == 1) break;
    if (f) fclose(f);
    return kb / 1024;
}

/* The reload figure of the TUI: 100 MB after 100 reloads. */
#define RELOADS 100
#define RSS_LIMIT_MB 100.0

static void reloads_do_not_leak(void)
{
    char path[96], err[512];
    RunReload what;
    snprintf(path, sizeof path, "%s/hold.lua", dir);
    FILE *f = fopen(path, "w");
    fprintf(f, "return cablab.controller { init = function(self) self.big = string.rep('x', 1e6) end,\n"
               "  step = function() return 0, 0, 0, 0 end }\n");
    fclose(f);
    f = fopen(new_path, "w");
    fprintf(f, "for i = 1, 3 do\n"
               "  pcall(cablab.run, cablab.scenario { duration = 0.5, settle = 0,\n"
               "    controllers = { 'hold.lua', 'nonexistent.lua' } })\n"
               "end\n"
               "return cablab.scenario { duration = 600, controllers = { 'passive', 'hold.lua' } }\n");
    fclose(f);
    rename(new_path, SCN);
    Run *r = open_run();
    if (!r) return;
    double before = rss_mb();
    int ok = 1;
    for (int i = 0; i < RELOADS && ok; i++) ok = run_reload(r, &what, err, sizeof err) == EXIT_OK;
    double after = rss_mb();
    CHECK(ok, "%d reloads of the leaking scenario: %s", RELOADS, ok ? "ok" : err);
    printf("  %d reloads: resident memory %.1f MB before, %.1f MB after\n", RELOADS, before, after);
#ifndef __SANITIZE_ADDRESS__    /* ASan keeps freed memory in quarantine; its leak check is the test there */
    CHECK(after < RSS_LIMIT_MB, "resident memory after %d reloads %.1f MB, under %.0f MB", RELOADS, after,
          RSS_LIMIT_MB);
#endif
    run_free(r);
    unlink(path);
}

int main(void)
{
    if (!mkdtemp(dir)) return 1;
    snprintf(scn_path, sizeof scn_path, "%s/reload.lua", dir);
    snprintf(new_path, sizeof new_path, "%s/.reload.lua.new", dir);
    unchanged_reloads();
    failed_reload();
    changed_reloads();
    reloads_do_not_leak();
    unlink(SCN);
    rmdir(dir);
    return tu_done("test_run");
}
