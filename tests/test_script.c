/* test_script.c -- scenario files: fields, errors with file, line and field,
 * plugin parameters, programs, the module's model functions. */
#include <string.h>

#include "builtin.h"
#include "test_lua_util.h"
#include "testutil.h"

/* Expects status want and a message containing every one of the strings. */
static void expect(const char *name, const char *text, int want, const char *s1, const char *s2)
{
    Scenario scn;
    char err[512] = "";
    int rc = tl_load(name, text, &scn, err, sizeof err);
    CHECK(rc == want, "%s: status %d, expected %d (%s)", name, rc, want, err);
    CHECK(!s1 || strstr(err, s1), "%s: message names \"%s\": %s", name, s1, err);
    CHECK(!s2 || strstr(err, s2), "%s: message names \"%s\": %s", name, s2, err);
    CHECK(!strchr(err, '\n'), "%s: message is one line", name);
}

int main(void)
{
    Scenario scn;
    char err[512];

    int rc = tl_load("good.lua",
        "-- a paper-style scenario\n"
        "return cablab.scenario {\n"
        "  name = 'class C at 12 m/s', duration = 5, dt = 0.0005, settle = 0.5,\n"
        "  road = { kind = 'iso8608', class = 'C', speed = 12, seed = 7, coherence = 'independent' },\n"
        "  vehicle = { tire_pressure_kpa = 750, cab_mass = 1000 },\n"
        "  actuator = { mode = 'semi-active', soft = 0.25, hard = 2.5 },\n"
        "  controllers = { 'passive', 'plugins/skyhook.lua' },\n"
        "  skyhook = { c_sky = 5000 },\n"
        "}\n", &scn, err, sizeof err);
    CHECK(rc == 0, "good scenario loads: %s", err);
    CHECK(strcmp(scn.name, "class C at 12 m/s") == 0, "name");
    CHECK(scn.duration == 5 && scn.dt == 0.0005 && scn.settle == 0.5, "times");
    CHECK(scn.road.cls == 2 && scn.road.speed == 12 && scn.road.seed == 7 &&
          scn.road.coherence == ROAD_COH_INDEPENDENT, "road fields");
    CHECK(scn.vehicle.tire_pressure_kpa == 750 && scn.vehicle.m_cab == 1000, "vehicle overrides");
    CHECK(scn.vehicle.m_frame == 3150, "untouched vehicle fields keep their defaults");
    CHECK(scn.actuator.soft == 0.25 && scn.actuator.hard == 2.5, "actuator");
    CHECK(scn.ncontrollers == 2 && strcmp(scn.controllers[1], "plugins/skyhook.lua") == 0, "controllers");
    CHECK(strstr(scn.file, "good.lua") != NULL, "file recorded");

    rc = tl_load("plain.lua", "return { duration = 3, road = { speed = 20 } }\n", &scn, err, sizeof err);
    CHECK(rc == 0 && scn.duration == 3 && scn.road.speed == 20, "a plain table is a scenario too: %s", err);

    ScriptOpts o;
    script_opts_default(&o);
    Script *s = script_new(&o, err, sizeof err);
    rc = script_load_scenario(s, "/nonexistent/dir/none.lua", &scn, err, sizeof err);
    CHECK(rc == 2 && strstr(err, "/nonexistent/dir/none.lua"), "missing file: 2 naming it: %s", err);
    CHECK(script_nfiles(s) == 1, "a missing scenario is still watched");

    expect("syntax.lua", "return cablab.scenario {\n  duration = 3,\n  dt = = 0.001,\n}\n", 3, "syntax.lua:3:", NULL);
    /* the message points at the line that writes the bad value */
    expect("speed.lua", "local x = 1\nreturn cablab.scenario {\n  road = { speed = -3 },\n}\n", 2,
           "speed.lua:3: road.speed: -3 is out of range [0.5, 60]", NULL);
    expect("speed2.lua", "return cablab.scenario {\n  name = 'speed = 3',\n  road = {\n    class = 'A',\n"
           "    speed = -3,\n  },\n}\n", 2, "speed2.lua:5: road.speed", NULL);
    expect("class.lua", "return cablab.scenario { road = { class = 'Z' } }\n", 2, "road.class", "\"Z\"");
    expect("dtstr.lua", "return cablab.scenario { dt = '0.001' }\n", 2, "dt: expects a number, got a string", NULL);
    expect("spede.lua", "return cablab.scenario { road = { spede = 10 } }\n", 2,
           "unknown field road.spede", "did you mean road.speed?");
    expect("durr.lua", "return cablab.scenario { durration = 10 }\n", 2, "unknown field durration",
           "did you mean duration?");
    expect("vec.lua", "return cablab.scenario { vehicle = { tire_alpha = { 1, 2 } } }\n", 2,
           "vehicle.tire_alpha", "4 numbers");
    expect("ctrls.lua", "return cablab.scenario { controllers = { 'passive', 'passive' } }\n", 2,
           "listed twice", NULL);
    expect("settle.lua", "return cablab.scenario { duration = 1, settle = 2 }\n", 2, "settle", NULL);
    expect("number.lua", "return 42\n", 2, "returned number", NULL);
    /* an error a C function of the module raises names the script and the
     * line that called it, from Lua's debug information, also when the call
     * went through pcall (where luaL_error's position names nothing) */
    expect("ctrlerr.lua", "local x = 1\nlocal ok, e = pcall(cablab.controller, {})\nerror(e, 0)\n", 3,
           "ctrlerr.lua:2: cablab.controller: step must be a function, got nil", NULL);
    expect("runerr.lua", "local ok, e = pcall(cablab.run, 42)\nerror(e, 0)\n", 3,
           "runerr.lua:1: cablab.run: expects a table, got number", NULL);
    /* a bad field of cablab.scenario{} in a module, called through a C
     * function (pcall) from a function of the module: the module's line */
    tl_write("badmod.lua", "local M = {}\nfunction M.make()\n  return cablab.scenario {\n"
             "    road = { speed = -3 } }\nend\nreturn M\n");
    expect("usemod.lua", "local m = require 'badmod'\nlocal ok, e = pcall(m.make)\nerror(e, 0)\n", 2,
           "badmod.lua:4: road.speed: -3 is out of range", NULL);
    expect("error.lua", "local t = nil\nlocal x = t.field\n", 3, "error.lua:2:", "attempt to index");
    /* a plain table has no call to name: the field's own line, from the top */
    expect("plain_bad.lua", "return {\n  duration = 3,\n  road = { speed = 99 } }\n", 2, "plain_bad.lua:3: road.speed",
           NULL);
    /* the line comes from Lua's line events, not from the text: a comment
     * that reads like the field, a value a helper writes over, a table a
     * loop fills, a field a module's function writes */
    expect("comment.lua", "-- road = { speed = 5 } is what most use\nreturn {\n  road = {\n    class = 'A',\n"
           "    speed = -3 } }\n", 2, "comment.lua:5: road.speed", NULL);
    expect("helper.lua", "local base = { class = 'A', speed = 10 }\nlocal function slow(r)\n  r.speed = -1\n"
           "  return r\nend\nreturn { road = slow(base) }\n", 2, "helper.lua:3: road.speed: -1", NULL);
    expect("loop.lua", "local v = {}\nfor _, k in ipairs { 'cab_mass', 'frame_mass' } do\n  v[k] = 2000\nend\n"
           "v.cab_masss = 1\nreturn { vehicle = v }\n", 2, "loop.lua:5: unknown field vehicle.cab_masss", NULL);
    tl_write("roadmod.lua", "local M = {}\nfunction M.road(v)\n  local r = { class = 'B' }\n  r.speed = v\n"
             "  return r\nend\nreturn M\n");
    expect("usemod2.lua", "local m = require 'roadmod'\nreturn cablab.scenario {\n  road = m.road(-2),\n}\n", 2,
           "roadmod.lua:4: road.speed: -2", NULL);

    /* plugin parameters: from the scenario, from --set, checked against the plugin */
    rc = script_load_scenario(s, tl_write("params.lua",
        "return cablab.scenario { controllers = { 'passive', 'plugins/skyhook.lua' },\n"
        "  skyhook = { c_sky = 1234 } }\n"), &scn, err, sizeof err);
    CHECK(rc == 0, "plugin params scenario loads: %s", err);
    Model m;
    CHECK(model_init(&m, &scn.vehicle, err, sizeof err) == 0, "model");
    Ctrl *c = script_make_ctrl(s, &scn, &m, "plugins/skyhook.lua", err, sizeof err);
    CHECK(c && strcmp(c->name, "skyhook") == 0, "Lua controller named by its stem: %s", c ? c->name : err);
    ctrl_free(c);
    CHECK(script_nfiles(s) == 2, "scenario and plugin watched (%d)", script_nfiles(s));
    CHECK(script_set_text(s, &scn, "road.speed=14", err, sizeof err) == 0 && scn.road.speed == 14, "--set core path");
    CHECK(script_set_text(s, &scn, "skyhook.c_skyy=1", err, sizeof err) == 0, "--set plugin path is stored");
    c = script_make_ctrl(s, &scn, &m, "plugins/skyhook.lua", err, sizeof err);
    CHECK(!c && script_status(s) == 2 && strstr(err, "skyhook.c_skyy") && strstr(err, "did you mean c_sky?"),
          "unknown plugin parameter: %s", err);
    ctrl_free(c);
    CHECK(script_set_text(s, &scn, "road.sped=3", err, sizeof err) == 2 && strstr(err, "road.sped"),
          "--set unknown path: %s", err);
    c = script_make_ctrl(s, &scn, &m, "plugins/none.lua", err, sizeof err);
    CHECK(!c && script_status(s) == 2 && strstr(err, "plugins/none.lua"), "missing plugin: %s", err);
    c = script_make_ctrl(s, &scn, &m, "bogus", err, sizeof err);
    CHECK(!c && script_status(s) == 2 && strstr(err, "bogus"), "unknown built-in: %s", err);
    c = script_make_ctrl(s, &scn, &m, "passive", err, sizeof err);
    CHECK(c != NULL, "built-in through the same call");
    ctrl_free(c);

    rc = script_load_scenario(s, tl_write("typed.lua",
        "return cablab.scenario { controllers = { 'plugins/skyhook.lua' }, skyhook = { c_sky = 'hard' } }\n"),
        &scn, err, sizeof err);
    c = rc ? NULL : script_make_ctrl(s, &scn, &m, "plugins/skyhook.lua", err, sizeof err);
    CHECK(!c && strstr(err, "skyhook.c_sky: expects a number, got string"), "plugin parameter type: %s", err);

    /* modules: require finds lua/ and the scenario's folder, and is watched */
    tl_write("helper.lua", "return { speed = function() return 17 end }\n");
    rc = script_load_scenario(s, tl_write("req.lua",
        "local h = require 'helper'\nlocal lab = require 'cablab_lab'\n"
        "assert(type(lab.sweep) == 'function')\n"
        "return cablab.scenario { road = { speed = h.speed() } }\n"), &scn, err, sizeof err);
    CHECK(rc == 0 && scn.road.speed == 17, "require beside the scenario and in lua/: %s", err);
    CHECK(script_nfiles(s) == 3 && strstr(script_file(s, 2), "cablab_lab.lua"), "modules watched (%d)",
          script_nfiles(s));

    /* the model through the module, checked inside Lua */
    rc = script_load_scenario(s, tl_write("model.lua",
        "local p = cablab.params()\n"
        "assert(p.cab_mass == 980 and p.a1 == 0.7 and #p.tire_alpha == 4, 'params')\n"
        "assert(cablab.params{ cab_mass = 1200 }.cab_mass == 1200, 'params override')\n"
        "local e = cablab.equilibrium()\n"
        "assert(#e.q == 10 and e.coords[8] == 'cab heave', 'equilibrium')\n"
        "local f = e.tire_force[1] + e.tire_force[2] + e.tire_force[3] + e.tire_force[4]\n"
        "local mg = (2*p.wheel_mass_front + 2*p.wheel_mass_rear + p.frame_mass + p.cab_mass) * p.gravity\n"
        "assert(math.abs(f - mg) < 1e-6 * mg, 'tires carry the truck')\n"
        "local m = cablab.modes()\n"
        "assert(#m == 10 and m[1].freq_hz > 0 and m[10].freq_hz > m[1].freq_hz, 'modes')\n"
        "assert(type(m[1].dominant) == 'string' and m[1].damping_ratio > 0, 'mode fields')\n"
        "local l = cablab.linear()\n"
        "assert(#l.A == 20 and #l.A[1] == 20 and #l.Bu[1] == 4 and #l.Cy == 3, 'linear sizes')\n"
        "local r1 = cablab.road{ class = 'C', speed = 10, duration = 1, dt = 0.01, seed = 2 }\n"
        "local r2 = cablab.road{ class = 'C', speed = 10, duration = 1, dt = 0.01, seed = 2 }\n"
        "assert(#r1.t == 101 and #r1.q4 == 101 and r1.q1[50] == r2.q1[50], 'road, same seed same road')\n"
        "assert(type(cablab.version) == 'string')\n"
        "return cablab.scenario {}\n"), &scn, err, sizeof err);
    CHECK(rc == 0, "params, equilibrium, modes, linear, road from Lua: %s", err);
    rc = script_load_scenario(s, tl_write("badveh.lua", "cablab.modes{ cab_mas = 1 }\n"), &scn, err, sizeof err);
    CHECK(rc == 2 && strstr(err, "badveh.lua:1:") && strstr(err, "vehicle.cab_mas"), "module checks too: %s", err);

    /* a program: runs cablab.run itself and returns nothing */
    rc = script_load_scenario(s, tl_write("prog.lua",
        "local lab = require 'cablab_lab'\n"
        "local base = { duration = 2, settle = 0.5, road = { class = 'B', speed = 10 },\n"
        "  controllers = { 'passive', 'plugins/skyhook.lua' } }\n"
        "local rows = lab.sweep(base, 'skyhook.c_sky', { 2000, 8000 })\n"
        "assert(#rows == 2 and rows[2].results.skyhook.rms.heave < rows[2].results.passive.rms.heave)\n"
        "assert(rows[1].results[1].controller == 'passive')\n"), &scn, err, sizeof err);
    CHECK(rc == 0 && script_is_program(s), "a program runs and is recognised: %s", err);
    script_free(s);
    return tu_done("test_script");
}
