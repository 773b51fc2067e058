/*
 * worker.h -- the TUI's simulation child: the process that owns the
 * session and runs every line of Lua.
 *
 * The screen (tui.c) starts it through child.h as a contained process
 * (contain.h): without --trust it has the rlimits and the system call
 * filter of `cablab run`'s child, and the screen supervises it as
 * contain_run would.  A script that hangs or crashes takes this process
 * with it and nothing else: the screen goes on reading keys and drawing
 * the last snapshot, and starts a fresh worker when asked.
 *
 * Between the two is a WorkerShared in shared memory, mapped before the
 * fork.  The worker publishes there what it is doing (task and since when,
 * for the "not responding" line), the result of its first load, the files
 * its last load read (the screen watches them: inotify is not for a
 * filtered process), the snapshots of the frames (snap.h) and the journal
 * of the commands that changed the simulation (below).  It reads
 * its commands from a pipe: WorkerMsg records, each written whole (smaller
 * than PIPE_BUF), so the screen writes them without blocking and never
 * waits for a worker that does not read.  The end of the pipe (the screen
 * closed it, or died) ends the worker.  Its stderr is a pipe the screen
 * reads (errlog.h); its stdin and stdout are /dev/null.
 *
 * The simulation is deterministic, so the journal is enough to bring a
 * fresh worker to where one that died was: the commands that changed the
 * simulation since it was last at t = 0 (its start, a restart, a reload
 * that started it again), each with the number of steps before it, and
 * the road the keys had set at t = 0.  A worker started with a journal
 * (WorkerStart.replay) applies those commands at their steps, stepping as
 * fast as it can and reading no command, until it is past replay_to; then
 * it goes on as any other, the commands that came meanwhile first.  The
 * screen does that when a worker died inside a controller's step, with
 * that controller failing there (ScriptDoom), as `cablab run` does.
 *
 * Thread rules: the worker is its process's only thread.  The screen
 * writes nothing in WorkerShared and treats all of it as untrusted.
 */
#ifndef CABLAB_WORKER_H
#define CABLAB_WORKER_H

#include <stdatomic.h>

#include "script.h"
#include "snap.h"

/* Wall time of one batch of steps between looks at the command pipe:
 * short enough that a key is answered within a frame. */
#define WORKER_BATCH_S 0.004
/* The files of a load the screen watches; a load reads a handful. */
#define WORKER_MAX_FILES 64
#define WORKER_PATH 1024

/* CLASS_UP to TOGGLE_LANE change the simulation and go into the journal
 * as they are, RELOAD when it succeeded without starting the run again
 * (RESTART and such a reload begin a new journal). */
typedef enum WorkerCmd {
    WORKER_RUN,                  /* arg: paused; x: the speed factor, <= 0 as fast as possible */
    WORKER_CLASS_UP, WORKER_CLASS_DOWN,
    WORKER_SPEED_UP, WORKER_SPEED_DOWN,
    WORKER_BUMP_BOTH, WORKER_BUMP_LEFT,
    WORKER_TOGGLE_LANE,          /* arg: the lane */
    WORKER_RESTART,
    WORKER_RELOAD,               /* the watched files changed and are quiet again */
} WorkerCmd;

typedef struct WorkerMsg {
    int cmd, arg;
    double x;
} WorkerMsg;

/* Journal entries: a few a second of key presses for as long as the run
 * was not restarted; one that needs more is not replayed. */
#define WORKER_JOURNAL 512

typedef struct WorkerEntry {
    int cmd, arg;                /* a WorkerCmd that changes the simulation, and its argument */
    long long step;              /* the steps since t = 0 before it */
} WorkerEntry;

typedef struct WorkerJournal {
    int n;                       /* entries; -1 when more came than fit (no replay then) */
    int cls;                     /* the road at t = 0: the class (-1: the scenario's G_q) */
    double speed;                /* and the speed [m/s] */
    WorkerEntry e[WORKER_JOURNAL];
} WorkerJournal;

/* What the worker is doing, for the "not responding" line. */
typedef enum WorkerTask {
    WORKER_IDLE, WORKER_LOADING, WORKER_STEPPING, WORKER_RELOADING, WORKER_RESTARTING, WORKER_CLOSING,
} WorkerTask;

/* How its first load went. */
typedef enum WorkerState { WORKER_STARTING, WORKER_READY, WORKER_FAILED } WorkerState;

/* The files the last load read (run_nfiles), for the screen's watch. */
typedef struct WorkerFiles {
    int n;
    char path[WORKER_MAX_FILES][WORKER_PATH];
} WorkerFiles;

typedef struct WorkerShared {
    atomic_int state;            /* a WorkerState */
    atomic_int task;             /* a WorkerTask */
    _Atomic double since;        /* monotonic time the task began */
    int load_status;             /* WORKER_FAILED: the exit status (status.h) */
    char load_error[512];        /* and the message */
    atomic_uint files_seq;       /* seqlock.h, over files */
    WorkerFiles files;
    /* Written by the worker alone, each entry before the count; read by
     * the screen once the worker has ended. */
    WorkerJournal journal;
    SnapBox snaps;
} WorkerShared;

/* What a worker starts from (copied into the child by the fork). */
typedef struct WorkerStart {
    const char *path;            /* the scenario file */
    ScriptOpts opts;
    int cmd_fd;                  /* the read end of the command pipe */
    int err_fd;                  /* becomes its stderr (a pipe the screen reads); -1: /dev/null */
    int paused;
    double factor;
    /* A fresh worker that replaces one keeps the road the keys had set:
     * keep_road 1, and the class (-1: the scenario's G_q) and speed. */
    int keep_road, cls;
    double speed;
    /* NULL, or the journal of the worker this one replaces (above), the
     * road at its t = 0 in keep_road, cls and speed, and the simulated
     * time to replay to [s]. */
    const WorkerJournal *replay;
    double replay_to;
} WorkerStart;

double worker_now(void);

/* The worker's whole life, as a ContainBody: ud is a WorkerStart, shared a
 * zeroed WorkerShared.  Loads the scenario, then steps, publishes and
 * obeys commands until the pipe ends.  Returns the exit status: 0, or that
 * of a first load that failed (also in load_status). */
int worker_main(void *ud, void *shared);

#endif
