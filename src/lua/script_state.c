/*
 * script_state.c -- the Script a Lua state belongs to, as every part of
 * the scripting layer reaches it from the state.
 *
 * The Script is in the state's registry (script_bind), so a C function of
 * the cablab module or a controller finds its options, its limits and its
 * loaded files from whatever thread it runs on.
 */
#include "script_state.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* registry key of the Script */
static const char script_key = 0;

void script_bind(lua_State *L, Script *s)
{
    lua_pushlightuserdata(L, s);
    lua_rawsetp(L, LUA_REGISTRYINDEX, &script_key);
}

Script *script_of(lua_State *L)
{
    lua_rawgetp(L, LUA_REGISTRYINDEX, &script_key);
    Script *s = lua_touserdata(L, -1);
    lua_pop(L, 1);
    return s;
}

const ScriptOpts *script_opts(const Script *s) { return &s->opts; }
void script_note_run(Script *s) { s->ran = 1; }

int script_charge_sim(Script *s, double seconds)
{
    s->sim_s += seconds;
    return s->opts.max_sim_s > 0 && s->sim_s > s->opts.max_sim_s ? -1 : 0;
}

void script_add_file(Script *s, const char *path)
{
    for (int i = 0; i < s->nfiles; i++)
        if (strcmp(s->files[i], path) == 0) return;
    if (s->nfiles < SCRIPT_MAX_FILES) snprintf(s->files[s->nfiles++], SCRIPT_PATH, "%s", path);
}

void script_retain(Script *s) { s->refs++; }

void script_release(Script *s)
{
    if (!s || --s->refs > 0) return;
    /* finalizers a script left behind run here, under a budget too; then
     * the deadline is the caller's again (a long-lived contained process
     * would otherwise be killed for a call that ended) */
    SandboxBudget saved = sandbox_budget_push(s->L, s->opts.load_budget, "to close");
    lua_close(s->L);
    if (s->sb.on_deadline) s->sb.on_deadline(saved.deadline);
    free(s);
}
