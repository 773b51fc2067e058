/* test_lua_ctrl.c -- Lua controllers in the runner: a Lua skyhook matches
 * the same law in C exactly; a broken controller (wrong count, a string,
 * NaN, an error, an endless loop, a memory hog) falls back to passive with
 * the fault recorded while the other lanes run on unaffected. */
#include <math.h>
#include <string.h>
#include <sys/resource.h>

#include "run.h"
#include "sim.h"
#include "test_lua_util.h"
#include "testutil.h"

/* CPU time of this process and of the children it has waited for [s]. */
static double cpu_s(void)
{
    struct rusage self, kids;
    getrusage(RUSAGE_SELF, &self);
    getrusage(RUSAGE_CHILDREN, &kids);
    return (double)(self.ru_utime.tv_sec + self.ru_stime.tv_sec + kids.ru_utime.tv_sec + kids.ru_stime.tv_sec) +
           1e-6 * (double)(self.ru_utime.tv_usec + self.ru_stime.tv_usec + kids.ru_utime.tv_usec + kids.ru_stime.tv_usec);
}

#define C_SKY 6000.0

typedef struct CSky {
    double x[NMOUNT], y[NMOUNT];
} CSky;

/* plugins/skyhook.lua, written in C with the same operations in the same order */
static int csky_step(Ctrl *c, const Sensors *s, double u[NMOUNT])
{
    const CSky *k = c->state;
    for (int i = 0; i < NMOUNT; i++) {
        double v = s->cab_vel[0] + k->x[i] * s->cab_vel[1] + k->y[i] * s->cab_vel[2];
        u[i] = -C_SKY * v - s->mount_passive[i];
    }
    return 0;
}

static const CtrlOps csky_ops = { csky_step, NULL, NULL, NULL };

/* Runs every controller of the loaded scenario (plus extra, may be NULL)
 * to the end; returns the sim for inspection. */
static Sim *run(Script *s, const Scenario *scn, Ctrl *extra)
{
    char err[512];
    int status;
    Sim *sim = sim_build(scn, run_make_ctrl, s, &status, err, sizeof err);
    CHECK(sim != NULL, "sim: %s", err);
    if (!sim) return NULL;
    if (extra) sim_add_lane(sim, extra);
    CHECK(sim_run(sim, NULL, NULL) == 0, "sim diverged: %s", sim_error(sim));
    return sim;
}

static MetricsResult result(Sim *sim, int lane)
{
    MetricsResult r;
    metrics_result(&sim_lane(sim, lane)->metrics, &r);
    return r;
}

static int same_metrics(const MetricsResult *a, const MetricsResult *b)
{
    for (int k = 0; k < METRICS_NAXES; k++)
        if (a->rms[k] != b->rms[k] || a->wrms[k] != b->wrms[k] || a->vdv[k] != b->vdv[k]) return 0;
    return a->mount_travel_max_mm == b->mount_travel_max_mm && a->tire_load_ratio_max == b->tire_load_ratio_max &&
           a->clip_fraction == b->clip_fraction;
}

static Script *load(const char *path, size_t cap, Scenario *scn)
{
    ScriptOpts o;
    char err[512];
    script_opts_default(&o);
    if (cap) o.mem_cap = cap;
    Script *s = script_new(&o, err, sizeof err);
    int rc = s ? script_load_scenario(s, path, scn, err, sizeof err) : -1;
    CHECK(rc == 0, "load %s: %s", path, err);
    return s;
}

static void skyhook_matches_c(void)
{
    Scenario scn;
    Script *s = load(tl_write("sky.lua",
        "return cablab.scenario { duration = 6, settle = 1, road = { class = 'B', speed = 15, seed = 5 },\n"
        "  controllers = { 'passive', 'plugins/skyhook.lua', 'plugins/groundhook.lua' },\n"
        "  skyhook = { c_sky = 6000 } }\n"), 0, &scn);
    CSky k = { { scn.vehicle.a1, scn.vehicle.a1, -scn.vehicle.a2, -scn.vehicle.a2 },
               { scn.vehicle.a4, -scn.vehicle.a3, -scn.vehicle.a3, scn.vehicle.a4 } };
    Sim *sim = run(s, &scn, ctrl_new(&csky_ops, &k, "c_skyhook"));
    MetricsResult p = result(sim, 0), lua = result(sim, 1), g = result(sim, 2), c = result(sim, 3);
    CHECK(same_metrics(&lua, &c), "Lua skyhook == C skyhook exactly: heave %.9g vs %.9g, pitch %.9g vs %.9g",
          lua.rms[0], c.rms[0], lua.rms[1], c.rms[1]);
    CHECK(lua.rms[0] < 0.9 * p.rms[0], "skyhook cuts cab heave RMS (%.4f vs passive %.4f)", lua.rms[0], p.rms[0]);
    CHECK(g.rms[0] != p.rms[0] && !sim_lane(sim, 2)->fallback, "groundhook runs and acts");
    CHECK(!sim_lane(sim, 1)->fallback && !sim_lane(sim, 2)->fallback, "no faults");
    printf("  class B 15 m/s, 5 s counted: heave RMS passive %.4f, skyhook %.4f (%+.1f %%), groundhook %.4f; "
           "Lua skyhook %.2f us/step mean\n", p.rms[0], lua.rms[0], metrics_reduction_pct(lua.rms[0], p.rms[0]) * -1,
           g.rms[0], lua.step_us_mean);
    sim_free(sim);
    script_free(s);
}

static const struct { const char *file, *text, *want; double t_fault; } broken[] = {
    { "three.lua", "return cablab.controller{ step = function() return 1, 2, 3 end }\n",
      "three.lua: step returned 3 forces, expected 4", 0 },
    { "tbl3.lua", "return cablab.controller{ step = function() return { 1, 2, 3 } end }\n",
      "tbl3.lua: step returned a table of 3 forces, expected 4", 0 },
    { "str.lua", "return cablab.controller{ step = function() return 'a', 0, 0, 0 end }\n",
      "str.lua: step returned a string as force 1, expected a number", 0 },
    { "nan.lua", "return cablab.controller{ step = function() return 0, 0, 0/0, 0 end }\n",
      "nan.lua: step returned a non-finite force 3", 0 },
    { "err.lua", "return cablab.controller{ step = function(self, s)\n"
                 "  if s.t >= 0.5 then error('boom') end\n  return 0, 0, 0, 0 end }\n",
      "err.lua:2: boom", 0.5 },
    { "spin.lua", "return cablab.controller{ step = function(self, s)\n"
                  "  while s.t >= 0.5 do end\n  return 0, 0, 0, 0 end }\n",
      "instruction budget exceeded (2000000 per call", 0.5 },
    { "hog.lua", "return cablab.controller{ init = function(self) self.t = {} end, step = function(self, s)\n"
                 "  while s.t >= 0.5 do self.t[#self.t + 1] = string.rep('x', 1 << 20) .. #self.t end\n  return 0, 0, 0, 0 end }\n",
      "hog.lua: memory limit exceeded (32 MiB", 0.5 },
};
#define NBROKEN (int)(sizeof broken / sizeof broken[0])

static void faults_fall_back(void)
{
    Scenario scn, ref_scn;
    char text[2048];
    int used = snprintf(text, sizeof text, "return cablab.scenario { duration = 2, settle = 0.2,\n"
                        "  road = { class = 'C', speed = 12 },\n  controllers = { 'passive', 'plugins/skyhook.lua'");
    for (int i = 0; i < NBROKEN; i++) {
        tl_write(broken[i].file, broken[i].text);
        used += snprintf(text + used, sizeof text - (size_t)used, ", '%s'", broken[i].file);
    }
    snprintf(text + used, sizeof text - (size_t)used, " } }\n");
    Script *s = load(tl_write("broken.lua", text), 32u << 20, &scn);
    double t0 = cpu_s();
    Sim *sim = run(s, &scn, NULL);
    double spent = cpu_s() - t0;
    /* the limits stop the loop and the hog within their budgets: about
     * 0.3 s of CPU in all; 5 s would be a limit that did not hold */
    CHECK(spent < 5, "the run with a looping and a hogging controller took %.2f s of CPU", spent);
    MetricsResult passive = result(sim, 0);
    for (int i = 0; i < NBROKEN; i++) {
        Lane *l = sim_lane(sim, 2 + i);
        MetricsResult r = result(sim, 2 + i);
        CHECK(l->fallback && l->nfaults == 1, "%s: fell back to passive (%d faults)", broken[i].file, l->nfaults);
        CHECK(l->nfaults && strstr(l->faults[0].msg, broken[i].want), "%s: fault says \"%s\": %s", broken[i].file,
              broken[i].want, l->nfaults ? l->faults[0].msg : "");
        CHECK(l->nfaults && fabs(l->faults[0].t - broken[i].t_fault) <= 1.5 * scn.dt, "%s: fault at t = %.4f",
              broken[i].file, l->nfaults ? l->faults[0].t : -1);
        CHECK(isfinite(r.rms[0]) && isfinite(r.rms[1]) && isfinite(r.rms[2]), "%s: metrics finite", broken[i].file);
        if (broken[i].t_fault == 0)
            CHECK(same_metrics(&r, &passive), "%s: passive from the first step, same as passive", broken[i].file);
        if (l->nfaults) printf("  %s\n", l->faults[0].msg);
    }
    /* the same road without the broken lanes: the others are unaffected */
    ref_scn = scn;
    ref_scn.ncontrollers = 2;
    Sim *ref = run(s, &ref_scn, NULL);
    MetricsResult a = result(sim, 1), b = result(ref, 1), pb = result(ref, 0);
    CHECK(same_metrics(&a, &b) && same_metrics(&passive, &pb), "passive and skyhook lanes unaffected by the faults");
    CHECK(!sim_lane(sim, 1)->fallback, "skyhook kept running beside the memory hog");
    sim_free(ref);
    sim_free(sim);
    script_free(s);
}

static void fault_nan_scenario(void)
{
    Scenario scn;
    Script *s = load("scenarios/fault_nan.lua", 0, &scn);
    Sim *sim = run(s, &scn, NULL);
    Lane *nan = sim_lane(sim, 2);
    CHECK(nan->fallback && nan->nfaults == 1 && fabs(nan->faults[0].t - 5) <= 1.5 * scn.dt,
          "scenarios/fault_nan.lua: the plugin fails at t = 5 s (%s)", nan->nfaults ? nan->faults[0].msg : "no fault");
    CHECK(!sim_lane(sim, 0)->fallback && !sim_lane(sim, 1)->fallback, "passive and skyhook run on");
    sim_free(sim);
    script_free(s);
}

/* A hot reload frees the old Script while its controllers still run.  The
 * controller counts its steps from init and asks that count as force 1, so
 * the request shows whether a reset ran init again. */
static void script_outlived_by_controller(void)
{
    Scenario scn;
    char err[512];
    tl_write("count.lua", "return cablab.controller {\n"
                          "  init = function(self) self.n = 0 end,\n"
                          "  step = function(self, s) self.n = self.n + 1 return self.n, 0, 0, 0 end }\n");
    Script *s = load(tl_write("life.lua", "return cablab.scenario { duration = 1, settle = 0.1,\n"
                                          "  controllers = { 'count.lua' } }\n"), 0, &scn);
    Sim *sim = sim_new(&scn, err, sizeof err);
    Ctrl *c = sim ? script_make_ctrl(s, &scn, sim_model(sim), "count.lua", err, sizeof err) : NULL;
    CHECK(c != NULL, "controller: %s", err);
    if (!c) return;
    sim_add_lane(sim, c);
    script_free(s);
    Lane *l = sim_lane(sim, 0);
    int ok = 1;
    for (int k = 0; k < 200 && ok; k++) ok = sim_step(sim) == 0;
    CHECK(ok && !l->fallback && l->u_req[0] == 200, "the controller runs on after script_free (step %g of 200)",
          l->u_req[0]);
    ok = sim_restart(sim) == 0 && sim_step(sim) == 0;
    CHECK(ok && !l->fallback && l->u_req[0] == 1, "reset calls init again: the first step after it counts %g, want 1",
          l->u_req[0]);
    sim_free(sim);
}

/* Every field of the sensor view reaches a Lua controller, by the names
 * and shapes of the schema (sensor_fields); a plugin that finds one wrong
 * errors, and its lane would fall back. */
static void sensor_view(void)
{
    Scenario scn;
    tl_write("view.lua",
        "return cablab.controller{ step = function(self, s)\n"
        "  assert(s.speed == 12.5, 'speed ' .. tostring(s.speed))\n"
        "  assert(s.dt == 0.001 and s.t >= 0, 'time')\n"
        "  for _, a in ipairs{ 'heave', 'pitch', 'roll' } do\n"
        "    assert(type(s.cab_vel[a]) == 'number' and type(s.cab_acc[a]) == 'number', a) end\n"
        "  for _, k in ipairs{ 'mount_travel', 'mount_vel', 'mount_passive', 'band_lo', 'band_hi', 'tire_force', 'road' } do\n"
        "    assert(#s[k] == 4, k) end\n"
        "  assert(#s.q == 10 and #s.qd == 10, 'state')\n"
        "  assert(s.tire_force[1] > 1000, 'tire force includes the static load')\n"
        "  return 0, 0, 0, 0 end }\n");
    Script *s = load(tl_write("viewscn.lua", "return cablab.scenario { duration = 0.2, settle = 0,\n"
                                             "  road = { speed = 12.5 }, controllers = { 'view.lua' } }\n"), 0, &scn);
    Sim *sim = run(s, &scn, NULL);
    const Lane *l = sim ? sim_lane(sim, 0) : NULL;
    CHECK(l && !l->fallback, "a Lua controller sees every sensor field (speed 12.5 m/s among them): %s",
          l && l->nfaults ? l->faults[0].msg : "ok");
    sim_free(sim);
    script_free(s);
}

int main(void)
{
    sensor_view();
    skyhook_matches_c();
    faults_fall_back();
    fault_nan_scenario();
    script_outlived_by_controller();
    return tu_done("test_lua_ctrl");
}
