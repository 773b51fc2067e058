/* test_lua_sandbox.c -- what an untrusted scenario cannot do, and the limits
 * that stop a runaway one: refused with a clear message and no effect. */
#include <string.h>
#include <unistd.h>

#include "test_lua_util.h"
#include "testutil.h"

/* Loads text with the given trust; returns the status, err the message. */
static int load(const char *name, const char *text, int trust, size_t cap, char *err, size_t errlen)
{
    ScriptOpts o;
    Scenario scn;
    script_opts_default(&o);
    o.trust = trust;
    if (cap) o.mem_cap = cap;
    Script *s = script_new(&o, err, errlen);
    if (!s) return -1;
    int rc = script_load_scenario(s, tl_write(name, text), &scn, err, errlen);
    script_free(s);
    return rc;
}

static void refused(const char *name, const char *text, const char *want)
{
    char err[512] = "";
    int rc = load(name, text, 0, 0, err, sizeof err);
    CHECK(rc == 3, "%s: refused with status 3, got %d (%s)", name, rc, err);
    CHECK(strstr(err, name) && strstr(err, want), "%s: message names the file and \"%s\": %s", name, want, err);
}

int main(void)
{
    char err[512], text[1024], victim[600];
    snprintf(victim, sizeof victim, "%s/pwned", tl_dir());

    snprintf(text, sizeof text, "os.execute('touch %s')\nreturn cablab.scenario{}\n", victim);
    refused("exec.lua", text, "os.execute is not available in the sandbox");
    snprintf(text, sizeof text, "local f = io.open('%s', 'w')\nf:write('x')\n", victim);
    refused("io.lua", text, "io is not available in the sandbox");
    snprintf(text, sizeof text, "local os2 = require 'os'\nos2.remove('%s')\n", victim);
    refused("reqos.lua", text, "require \"os\": not available");
    refused("reqio.lua", "require 'io'\n", "not available in the sandbox");
    refused("reqpath.lua", "require '../../etc/passwd'\n", "a module name is");
    refused("reqnone.lua", "require 'no_such_module'\n", "no no_such_module.lua");
    refused("dbg.lua", "debug.sethook(function() end, '', 1)\n", "debug is not available");
    refused("dofile.lua", "dofile('/etc/passwd')\n", "dofile is not available");
    refused("dump.lua", "local b = string.dump(function() end)\n", "attempt to call a nil value (field 'dump')");
    refused("bytecode.lua", "local f, e = load('\\27LuaT\\0\\25\\147\\r\\n\\26\\n')\nassert(f == nil)\nerror(e)\n",
            "binary chunk");
    refused("loadb.lua", "load('return 1', 'x', 'b')\n", "binary chunks are refused");
    refused("gcstop.lua", "collectgarbage('stop')\n", "invalid option 'stop'");
    CHECK(access(victim, F_OK) != 0, "no file was created, none removed");

    /* a bytecode file is refused as a scenario */
    CHECK(load("binary.lua", "\033Lua\x54\x00 not really", 0, 0, err, sizeof err) == 3 && strstr(err, "binary"),
          "bytecode scenario refused: %s", err);

    /* what stays open, and text load keeps the script's environment */
    CHECK(load("ok.lua",
               "local t0 = os.clock()\nassert(type(os.time()) == 'number' and type(os.date('%Y')) == 'string')\n"
               "assert(collectgarbage('count') > 0)\n"
               "local f = load('return string.rep(\"ab\", 2)')\nassert(f() == 'abab')\n"
               "assert(getmetatable('') == 'locked', 'the string metatable is not handed out')\n"
               "assert(coroutine.wrap(function() coroutine.yield(3) end)() == 3)\n"
               "assert(utf8.len('h\\u{e9}') == 2 and math.floor(2.5) == 2 and table.concat({1,2}) == '12')\n"
               "assert(jit == nil, 'unknown globals are just nil')\n"
               "string.upper = nil\n"
               "return cablab.scenario{}\n", 0, 0, err, sizeof err) == 0, "safe libraries work: %s", err);
    CHECK(load("iso.lua", "assert(string.upper('a') == 'A', 'one script cannot patch another')\n"
               "return cablab.scenario{}\n", 0, 0, err, sizeof err) == 0, "environments are separate: %s", err);

    /* --trust opens everything */
    CHECK(load("trusted.lua", "assert(io.open and os.getenv and debug.getinfo and package.path)\n"
               "return cablab.scenario{}\n", 1, 0, err, sizeof err) == 0, "trusted script sees the full libraries: %s", err);

    /* runaway code: the instruction budget, even through pcall (the message
     * says which limit stopped it; how fast is the machine's business) */
    double t0 = tl_now();
    int rc = load("spin.lua", "local x = 0\nwhile true do x = x + 1 end\n", 0, 0, err, sizeof err);
    double dt = tl_now() - t0;
    CHECK(rc == 3 && strstr(err, "spin.lua:2:") && strstr(err, "instruction budget exceeded"),
          "endless loop stopped: %s", err);
    printf("  endless loop in a scenario stopped after %.3f s: %s\n", dt, err);
    t0 = tl_now();
    rc = load("trap.lua", "while true do pcall(function() while true do end end) end\n", 0, 0, err, sizeof err);
    CHECK(rc == 3 && strstr(err, "instruction budget"), "a pcall around the loop does not escape the budget: %s", err);
    rc = load("cospin.lua", "local co = coroutine.wrap(function() while true do end end)\nco()\n", 0, 0, err, sizeof err);
    CHECK(rc == 3 && strstr(err, "instruction budget"), "coroutines are counted too: %s", err);

    /* runaway memory: the cap */
    t0 = tl_now();
    rc = load("hog.lua", "local t = {}\nwhile true do t[#t + 1] = string.rep('x', 1000) .. #t end\n", 0, 16u << 20, err,
              sizeof err);
    CHECK(rc == 3 && strstr(err, "hog.lua") && strstr(err, "memory limit exceeded (16 MiB"), "memory hog stopped: %s", err);
    printf("  memory hog stopped after %.3f s: %s\n", tl_now() - t0, err);
    rc = load("rep.lua", "local s = string.rep('x', 1 << 30)\n", 0, 16u << 20, err, sizeof err);
    CHECK(rc == 3 && strstr(err, "memory limit"), "one huge allocation stopped: %s", err);
    return tu_done("test_lua_sandbox");
}
