/*
 * script_opts.h -- the options of a Lua session (a Script): its sandbox
 * limits, where its output goes, what its runs may spend.
 *
 * The bottom of the scripting layer: every part of it reads these, none
 * of them is needed to fill them in.  script_opts_default is safe from any
 * thread (the data dir it looks up is computed again on each call, into a
 * buffer of its own: call it before starting threads).
 */
#ifndef CABLAB_SCRIPT_OPTS_H
#define CABLAB_SCRIPT_OPTS_H

#include <stddef.h>

/* One cell of a row a program writes with cablab.output: a number, a
 * string or a boolean (type 'n', 's' or 'b'; num holds the boolean). */
typedef struct ScriptCell {
    const char *key;
    char type;
    double num;
    const char *str;
} ScriptCell;

/* A controller that killed a contained run's process at simulated time t
 * (contain.h): in the run tried again, its step fails there with msg, so
 * its lane falls back to passive from then on and the others go on. */
typedef struct ScriptDoom {
    char ctrl[64];
    double t;
    char msg[384];
} ScriptDoom;

#define SCRIPT_OUTPUT_FULL (-2)

typedef struct ScriptOpts {
    int trust;              /* 1: full standard libraries (--trust) */
    long budget;            /* VM instructions per controller step (--budget) */
    long load_budget;       /* VM instructions to run a scenario file or load a
                             * plugin, and per cablab.* call of a program */
    size_t mem_cap;         /* bytes the whole Lua state may hold */
    const char *data_dir;   /* the program's data dir (plugins/, lua/), may be NULL */
    /* Where Lua's print goes: NULL writes lines to stdout; the TUI, whose
     * screen stdout is, catches them here instead. */
    void (*print)(void *ud, const char *line);
    void *print_ud;
    /* Where cablab.output's rows go, its cells sorted by key: the file the
     * user named (run --out), so a script writes results without ever
     * holding a file.  NULL: cablab.output is an error.  Returns 0, -1
     * with a message (a row whose keys differ from the first's), or
     * SCRIPT_OUTPUT_FULL with a message when the row would pass the size
     * limit: that ends the program (a limit cannot be caught). */
    int (*output)(void *ud, const ScriptCell *cells, int n, char *err, size_t errlen);
    void *output_ud;
    /* Simulated time all cablab.run and cablab.road calls of one Script
     * may ask for together [s]; 0 = no limit.  C work is not charged to the
     * instruction budget, so a harness that must finish (the fuzz target)
     * bounds it here. */
    double max_sim_s;
    /* What a run may spend (SimLimits): a controller's mean compute time
     * per step (--step-ms), and the CPU time of a whole run (--max-cpu),
     * C work done for a script included. */
    double step_limit_s, max_cpu_s;
    /* The controllers to fail at a time, by name (the caller's array). */
    const ScriptDoom *doom;
    int ndoom;
} ScriptOpts;

/* trust 0, budget 2e6 (about 10 ms of Lua per 1 ms step), load_budget 50e6
 * (well under a second), mem_cap 64 MiB, the data dir the program was
 * built with, print to stdout, no limit on simulated time, 100 ms per
 * controller step, an hour of CPU time per run. */
void script_opts_default(ScriptOpts *o);

#endif
