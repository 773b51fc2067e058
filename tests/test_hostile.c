/* test_hostile.c -- the sandbox's own pattern matcher and charged library
 * functions give the results and errors of Lua's string and table library
 * on a table of cases, and text for a terminal is escaped. */
#include <string.h>

#include <lauxlib.h>

#include "sandbox.h"
#include "testutil.h"

/* Runs every case through both libraries (real = Lua's, safe = the
 * sandbox's) and returns the cases whose results differ, one a line. */
static const char compare_lua[] =
    "local real, safe = ...\n"
    "local function show(...)\n"
    "  local t = {}\n"
    "  for i = 1, select('#', ...) do local v = select(i, ...); t[i] = (math.type(v) or type(v)) .. ':' .. tostring(v) end\n"
    "  return table.concat(t, ' ')\n"
    "end\n"
    "local function call(f, ...) return show(pcall(f, ...)) end\n"
    "local function all(lib, s, p, i)\n"
    "  local out = { call(lib.find, s, p, i), call(lib.match, s, p, i), call(lib.find, s, p, i, true) }\n"
    "  out[#out + 1] = call(function() local r = {} for a, b in lib.gmatch(s, p, i) do r[#r + 1] = show(a, b)\n"
    "    if #r > 50 then break end end return table.concat(r, ';') end)\n"
    "  for _, rep in ipairs { '<%0>', '%1|%2', '%%', '%', '%9', 'x' } do out[#out + 1] = call(lib.gsub, s, p, rep) end\n"
    "  out[#out + 1] = call(lib.gsub, s, p, function(...) return show(...) end, 3)\n"
    "  out[#out + 1] = call(lib.gsub, s, p, { a = 'A', [''] = false, ab = 1 })\n"
    "  return table.concat(out, '\\n')\n"
    "end\n"
    "local subjects = { '', 'a', 'hello world', 'aaab', '  x = 12, y=-3.5e2 ', 'f(a(b)c)d', 'THE (quick) fox',\n"
    "  'abcabcabc', 'x\\0y\\0z', '[]%^$', 'caf\\195\\169 na\\195\\175ve', 'key=val&k2=v2', 'aXbXXcXXX' }\n"
    "local patterns = { '', 'a', 'a*', 'a+', 'a-', 'a?', '^a', 'b$', '^$', '.', '.-', '.*', '%a+', '%A+', '%d+',\n"
    "  '%s*', '%S+', '%w+', '%p', '%u%l*', '%x+', '%c', '%g+', '[%a_][%w_]*', '[^%s]+', '[a-c]+', '[]]', '[^]]+',\n"
    "  '[%]]', '[a-]', '[-a]', '()a()', '(a)(b)', '((a)(b))', '(a*(.)%w(%s*))', '%b()', '%bxy', '%f[%w]%w+',\n"
    "  '%f[%W]', '%f[%a]', '(%w+)=(%w+)', '(a)%1', '(.)%1', '(%a+) %1', '%1', '(a', 'a)', '%', '[a', '[', '%b',\n"
    "  '%f', '%fa', '%z', '\\0', 'x%zy', '%.', '%%', '[%d.eE+-]+', '%-?%d+%.?%d*', '^(%s*)(.-)(%s*)$', 'X+',\n"
    "  '(X*)', '(()X())', '$', 'a$b', '^^', '%^', '[%^]', '[^%^]', '(h)(e)(l)(l)(o)', '(%a)(%a)%2%1' }\n"
    "local bad = {}\n"
    "for _, s in ipairs(subjects) do for _, p in ipairs(patterns) do for _, i in ipairs { 1, 3, -2, 100 } do\n"
    "  local a, b = all(real, s, p, i), all(safe, s, p, i)\n"
    "  if a ~= b then bad[#bad + 1] = ('%q %q %d:\\n%s\\n---\\n%s'):format(s, p, i, a, b) end\n"
    "end end end\n"
    "return table.concat(bad, '\\n')\n";

static const char tables_lua[] =
    "local real, safe = ...\n"
    "local function run(lib)\n"
    "  local out = {}\n"
        /* a bare function value has no name of its own: Lua finds its own in
     * package.loaded, the sandbox's is not there; and Lua releases differ
     * on which argument of table.remove a bad position is */
    "  local function rec(...) local t = table.pack(...)\n"
    "    for i = 1, t.n do t[i] = tostring(t[i]):gsub(\"#%d to '[%w.?]+'\", 'to F') end\n"
    "    out[#out + 1] = table.concat(t, ',') end\n"
    "  local t = { 1, 2, 3 }\n"
    "  rec(pcall(lib.insert, t, 4)); rec(pcall(lib.insert, t, 1, 0)); rec(pcall(lib.insert, t, 6, 9))\n"
    "  rec(pcall(lib.insert, t, 0, 9)); rec(pcall(lib.insert, t, 1, 2, 3)); rec(pcall(lib.insert, t))\n"
    "  rec(lib.concat(t, ' ')); rec(pcall(lib.remove, t)); rec(pcall(lib.remove, t, 1)); rec(pcall(lib.remove, t, 7))\n"
    "  rec(pcall(lib.remove, {}, 0)); rec(pcall(lib.remove, {}, 1)); rec(pcall(lib.remove, { n = 1 }))\n"
    "  rec(lib.concat(t, '-', 2)); rec(lib.concat(t, '', 2, 3)); rec(pcall(lib.concat, { 1, {} }))\n"
    "  rec(lib.unpack(t)); rec(lib.unpack(t, 2)); rec(lib.unpack(t, -1, 1)); rec(lib.unpack(t, 3, 2))\n"
    "  rec(table.concat(lib.move({ 1, 2, 3 }, 1, 3, 2), ','));\n"
    "  local s = { 5, 2, 8, 1 }; lib.sort(s); rec(table.concat(s, ',')); lib.sort(s, function(a, b) return a > b end)\n"
    "  rec(table.concat(s, ',')); rec(pcall(lib.sort, { 1, 'x' }))\n"
    "  return table.concat(out, '\\n')\n"
    "end\n"
    "local a, b = run(real), run(safe)\n"
    "return a == b and '' or a .. '\\n---\\n' .. b\n";

/* Runs chunk in a sandboxed environment with (real lib, safe lib) as its
 * arguments and checks that it returns "". */
static void compare(lua_State *L, const char *what, const char *chunk, const char *lib)
{
    sandbox_push_env(L, 0);
    int env = lua_gettop(L);
    CHECK(luaL_loadbufferx(L, chunk, strlen(chunk), what, "t") == LUA_OK, "%s compiles", what);
    lua_pushvalue(L, env);
    lua_setupvalue(L, -2, 1);
    lua_getglobal(L, lib);
    lua_getfield(L, env, lib);
    SandboxBudget saved = sandbox_budget_push(L, 1000000000L, "for the test");
    int rc = lua_pcall(L, 2, 1, 0);
    sandbox_budget_pop(L, saved);
    const char *diff = lua_tostring(L, -1);
    CHECK(rc == LUA_OK && diff && !*diff, "%s: the sandbox's library agrees with Lua's:\n%s", what,
          diff ? diff : "(no message)");
    lua_settop(L, env - 1);
}

static void escaped(const char *in, const char *want)
{
    char out[128];
    sandbox_escape_text(out, sizeof out, in);
    CHECK(strcmp(out, want) == 0, "escape %s -> %s, want %s", in, out, want);
}

int main(void)
{
    Sandbox sb = { .cap = 256u << 20 };
    lua_State *L = sandbox_state_new(&sb);
    CHECK(L != NULL, "a sandbox state");
    compare(L, "patterns", compare_lua, "string");
    compare(L, "tables", tables_lua, "table");
    lua_close(L);

    escaped("plain text\twith a tab\nand lines", "plain text\twith a tab\nand lines");
    escaped("\033[2Jclear\r\a", "\\27[2Jclear\\13\\7");
    escaped("caf\xc3\xa9 \xc2\x9b" "1m \xff\x80", "caf\xc3\xa9 \\u{9B}1m \\255\\128");
    char small[5];
    sandbox_escape_text(small, sizeof small, "ab\033cd");
    CHECK(strcmp(small, "ab") == 0, "an escape is never cut in half: %s", small);
    return tu_done("test_hostile");
}
