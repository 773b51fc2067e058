/*
 * script_opts.c -- the options of a Lua session and their defaults, and
 * the data dir a session finds its plugins and modules in.
 */
#include "script_opts.h"

#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define OPTS_PATH 1024
#define MIB (1024u * 1024u)

/* Defaults (script_opts.h says why these sizes). */
#define DEFAULT_BUDGET 2000000L
#define DEFAULT_LOAD_BUDGET 50000000L
#define DEFAULT_MEM_CAP (64u * MIB)
/* A controller a hundred times slower than real time at dt = 1 ms is
 * broken, not slow; an hour of CPU is far beyond any run of a study. */
#define DEFAULT_STEP_LIMIT_S 0.1
#define DEFAULT_MAX_CPU_S 3600.0

/* The data dir: $CABLAB_DATADIR when set; the source tree for a binary
 * that is still in the build tree it was built in (a clone's
 * ./build/src/app/cablab and the tests); else the installed data beside the
 * binary (BINDIR/../share/cablab, which holds under --destdir and a moved
 * prefix too), and last the prefix it was configured with. */
static const char *data_dir(void)
{
    static char dir[PATH_MAX];
    const char *env = getenv("CABLAB_DATADIR");
    if (env && *env) return env;
    char exe[OPTS_PATH];
    ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (n <= 0) return CABLAB_DATADIR;
    exe[n] = 0;
    if (strncmp(exe, CABLAB_BUILDDIR "/", sizeof CABLAB_BUILDDIR) == 0) return CABLAB_SRCDIR;
    char *slash = strrchr(exe, '/');
    *slash = 0;
    char near[OPTS_PATH];
    int w = snprintf(near, sizeof near, "%s/%s", exe, CABLAB_DATADIR_FROM_BIN);
    /* canonical, so messages name share/cablab rather than bin/../share */
    return w > 0 && (size_t)w < sizeof near && realpath(near, dir) ? dir : CABLAB_DATADIR;
}

void script_opts_default(ScriptOpts *o)
{
    o->trust = 0;
    o->budget = DEFAULT_BUDGET;
    o->load_budget = DEFAULT_LOAD_BUDGET;
    o->mem_cap = DEFAULT_MEM_CAP;
    o->data_dir = data_dir();
    o->print = NULL;
    o->print_ud = NULL;
    o->output = NULL;
    o->output_ud = NULL;
    o->max_sim_s = 0;
    o->step_limit_s = DEFAULT_STEP_LIMIT_S;
    o->max_cpu_s = DEFAULT_MAX_CPU_S;
    o->doom = NULL;
    o->ndoom = 0;
}
