/*
 * sweep.h -- a grid of scenario variants, and the pool of processes that
 * runs independent jobs on this machine's cores.
 *
 * A Sweep is a list of axes, each a `--set` path and the texts of its
 * values; the variants are the cartesian product, numbered with the last
 * axis varying fastest, so variant v is the same assignments on every
 * machine and a shard (K of N) is a pure function of v.  The axis of
 * road.seed is the repetition axis: a grid *point* is a variant without
 * its seed, and merge aggregates the seeds of a point.
 *
 * The pool forks one process per job: a job owns its whole address space
 * (its own Lua state, its own Sim), so runs cannot share state and a run
 * that crashes costs only itself.  Each job writes into a pipe; the pool
 * hands the outputs back in job order, so a parallel sweep writes exactly
 * what a serial one writes.
 *
 * Contract: a Sweep owns copies of its keys and values (sweep_free);
 * a refused axis leaves the grid as it was.  The grid functions are pure
 * and thread-safe on a Sweep no one changes.  sweep_pool forks: call it
 * from a process with one thread (the commands do), and jobs must not
 * rely on anything the parent does after the fork.
 */
#ifndef CABLAB_SWEEP_H
#define CABLAB_SWEEP_H

#include <stddef.h>
#include <stdio.h>

#include "json.h"
#include "progress.h"

#define SWEEP_MAX_AXES 16
/* Beyond this many variants a grid is a typing mistake rather than a study
 * (a million runs is weeks of CPU time, docs/batch.md). */
#define SWEEP_MAX_VARIANTS 1000000L
/* The repetition axis. */
#define SWEEP_SEED_KEY "road.seed"

typedef struct SweepAxis {
    char *key;
    char **values;
    long n;
} SweepAxis;

typedef struct Sweep {
    SweepAxis axes[SWEEP_MAX_AXES];
    int naxes;
    int seed_axis;          /* index of the road.seed axis, -1 without one */
    long size;              /* variants: the product of the axes' sizes */
} Sweep;

void sweep_init(Sweep *s);
void sweep_free(Sweep *s);

/* Adds the axis of `KEY=LIST` (LIST: a,b,c or a;b;c when the values hold
 * commas, start:stop[:step], log:start:stop:n).  -1 with a message naming
 * the key on a bad list, a repeated key or too many variants. */
int sweep_add(Sweep *s, const char *spec, char *err, size_t errlen);

/* Adds an axis of n given values (copied); as sweep_add. */
int sweep_add_values(Sweep *s, const char *key, char *const *values, long n, char *err, size_t errlen);

/* The value index of axis a in variant v. */
long sweep_coord(const Sweep *s, long v, int a);

/* The grid point of variant v (v with its seed dropped), and their count. */
long sweep_point(const Sweep *s, long v);
long sweep_npoints(const Sweep *s);
/* The variant of point p on the seed axis' k-th value (k = 0 without one). */
long sweep_variant(const Sweep *s, long p, long k);

/* Writes the assignments KEY=VALUE of variant v, one per axis, into buf and
 * points sets[0 .. naxes-1] at them.  -1 if buf is too small. */
int sweep_sets(const Sweep *s, long v, char *buf, size_t len, char **sets);

/* "road.speed=10 mpc.horizon=20" for variant v; with_seed 0 leaves the
 * seed out (the point's name). */
void sweep_name(const Sweep *s, long v, int with_seed, char *buf, size_t len);

/* The grid's identity: the scenario as named, the fixed `--set`s and the
 * axes, hashed, as 16 hex digits in id[17]. */
void sweep_id(const Sweep *s, const char *scenario, char *const *sets, int nsets, char id[17]);

/* The grid as a JSON object, the next value of j: {"id", "scenario",
 * "sets": [...], "axes": [{"key", "values": [...]}], "variants"}, what
 * merge reads back to check and name the points. */
void sweep_json(Json *j, const Sweep *s, const char *id, const char *scenario, char *const *sets, int nsets);

/* Parses "K/N" (1 <= K <= N).  -1 with a message. */
int sweep_shard(const char *text, long *k, long *n, char *err, size_t errlen);

/* Whether variant v belongs to shard k of n: the variants are dealt round
 * robin, so every shard gets a share of each axis' costly end. */
int sweep_in_shard(long v, long k, long n);

/* The processors this process may run on. */
int sweep_cores(void);

/* A job: writes its result into out and returns an exit status.  It runs
 * in a child process, which ends when it returns; its stdout is stderr. */
typedef int (*PoolJob)(void *ud, long job, FILE *out);
/* What became of job i (status: the job's return value, or EXIT_SIM if the
 * process died, and then len is 0); out holds what it wrote.  Called in job order; nonzero
 * stops the pool (jobs running are waited for). */
typedef int (*PoolDone)(void *ud, long job, int status, const char *out, size_t len);

/* Runs jobs 0 .. n-1, at most `jobs` at a time.  progress, when not NULL
 * (begun and ended by the caller), counts the jobs as they finish, in
 * whatever order, and is cleared before each done.  Returns 0, the first
 * nonzero return of done, or -1 when no process or pipe could be made
 * (errno says why). */
int sweep_pool(int jobs, long n, PoolJob job, PoolDone done, void *ud, Progress *progress);

#endif
