/*
 * script_state.h -- what a Script is inside, for the files of the
 * scripting layer (script.h is the public face; this is to it what Lua's
 * lstate.h is to lua.h).
 *
 * One Script per Lua state; the state holds it in its registry, so any C
 * function reaches it with script_of.  A Script lives while its owner or
 * any Lua controller made from it holds a reference (script_retain).
 * Thread rules: the Script, like its state, belongs to one thread at a
 * time.
 */
#ifndef CABLAB_SCRIPT_STATE_H
#define CABLAB_SCRIPT_STATE_H

#include <lua.h>

#include "sandbox.h"
#include "script_opts.h"

#define SCRIPT_PATH 1024
/* Files remembered for watching; a scenario with more is unusual, and
 * the rest is simply not watched. */
#define SCRIPT_MAX_FILES 64

typedef struct Script {
    Sandbox sb;
    lua_State *L;
    ScriptOpts opts;
    char data_dir[SCRIPT_PATH];
    int refs;              /* the owner plus one per live Lua controller */
    int scn_ref;           /* the last good scenario table (plugin parameters) */
    int program, ran;      /* the last file was a program; the file being run called cablab.run */
    int status;            /* of the last failure */
    double sim_s;          /* simulated time the state's cablab.run/road calls asked for */
    char dir[SCRIPT_PATH]; /* folder of the scenario file, "" for the current dir */
    char tree[SCRIPT_PATH];/* the scenario's tree (loader_find_tree), "" when it has none */
    int nfiles;
    char files[SCRIPT_MAX_FILES][SCRIPT_PATH];
} Script;

/* Makes s the Script of L (and of every thread of L).  Memory errors. */
void script_bind(lua_State *L, Script *s);

/* The Script that owns L (any of its threads).  Cannot fail. */
Script *script_of(lua_State *L);
const ScriptOpts *script_opts(const Script *s);

/* Records that the file being loaded ran cablab.run (a program). */
void script_note_run(Script *s);

/* Adds the simulated seconds a cablab.run or cablab.road call asks for;
 * -1 when that takes the Script over ScriptOpts.max_sim_s. */
int script_charge_sim(Script *s, double seconds);

/* Remembers path among the files the load read (once; beyond
 * SCRIPT_MAX_FILES it is not remembered). */
void script_add_file(Script *s, const char *path);

/* Keeps the Script alive while a controller of it lives; the last release
 * closes the state (its finalizers run under the load budget) and frees
 * the Script.  release(NULL) does nothing. */
void script_retain(Script *s);
void script_release(Script *s);

#endif
