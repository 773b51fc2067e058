/*
 * worker.h -- the thread that runs the simulation for the TUI.
 *
 * Everything that runs Lua or touches the Sim (stepping, reloading,
 * restarting, the live road keys, exporting, closing the session) happens
 * on this thread, so a script that never returns freezes the simulation
 * and nothing else: the main thread goes on reading keys, handling
 * signals and drawing.
 *
 * The Session is shared through one mutex.  The worker holds it while it
 * steps a short batch (WORKER_BATCH_S of wall time) or runs a command or
 * a reload, and releases it between batches; when the drawing thread is
 * waiting for it, the worker hands it over before its next batch.  The
 * drawing thread takes it with a timeout (worker_lock) and, when the
 * worker has been busy too long, asks worker_busy() what it is stuck in.
 *
 * Commands from keys go into a small queue under a second mutex that is
 * never held for longer than a copy, so sending one never blocks on a
 * stuck worker.  All asynchronous signals are blocked in the worker, so
 * they reach the main thread.
 */
#ifndef CABLAB_WORKER_H
#define CABLAB_WORKER_H

#include <pthread.h>
#include <stdatomic.h>

#include "session.h"
#include "watch.h"

/* Wall time of one batch of steps between releases of the mutex: short
 * enough that a frame never waits for long, long enough that locking
 * costs nothing next to the steps. */
#define WORKER_BATCH_S 0.004
#define WORKER_QUEUE 32

typedef enum WorkerCmd {
    WORKER_CLASS_UP, WORKER_CLASS_DOWN,
    WORKER_SPEED_UP, WORKER_SPEED_DOWN,
    WORKER_BUMP_BOTH, WORKER_BUMP_LEFT,
    WORKER_TOGGLE_LANE,          /* the lane in arg */
    WORKER_RESTART,
    WORKER_EXPORT,
} WorkerCmd;

/* What the worker is doing, for the "not responding" line. */
typedef enum WorkerTask {
    WORKER_IDLE, WORKER_STEP, WORKER_RELOAD, WORKER_RESTARTING, WORKER_EXPORTING, WORKER_CLOSING,
} WorkerTask;

typedef struct Worker {
    Session *session;            /* under mu */
    Watch *watch;                /* the worker's alone once it runs */
    pthread_t thread;
    int started;

    pthread_mutex_t mu;          /* the session and the fields marked "under mu" */
    pthread_cond_t handed;       /* the drawer is done with mu */
    atomic_int draw_waiting;     /* the drawer wants mu: hand it over */
    char note[256];              /* under mu: an export's file, a divergence */
    int note_new;                /* under mu: note not yet shown */
    double sim_stepped;          /* under mu: simulated seconds stepped, never reset */
    atomic_int changed;          /* something to redraw since worker_changed() */

    pthread_mutex_t qmu;         /* the fields below; held only to copy them */
    pthread_cond_t done_cv;
    struct { WorkerCmd cmd; int arg; } queue[WORKER_QUEUE];
    int qhead, qlen;
    int paused;
    double factor;               /* speed factor, <= 0: as fast as possible */
    int done;                    /* the thread has closed the session and ends */

    atomic_int stop;
    int wake[2];                 /* a pipe: a byte wakes the worker's poll */

    atomic_int task;             /* a WorkerTask */
    atomic_int lane;             /* the lane whose controller runs, or -1 */
    _Atomic double since;        /* monotonic time the task began */
} Worker;

double worker_now(void);

/* Starts the thread on an open session and its watch; both belong to the
 * worker from then on (the session is closed by worker_stop).  Called
 * with the signals the main thread handles not yet blocked anywhere.
 * Returns 0 or -1. */
int worker_start(Worker *w, Session *s, Watch *watch, int paused, double factor);

/* Queues a command; dropped when the queue is full (a stuck worker). */
void worker_send(Worker *w, WorkerCmd cmd, int arg);
void worker_set_run(Worker *w, int paused, double factor);

/* Takes mu for reading the session, waiting at most timeout_s.  0 when
 * held (then worker_unlock), -1 when the worker kept it. */
int worker_lock(Worker *w, double timeout_s);
void worker_unlock(Worker *w);

/* 1 if there is something new to draw since the last call. */
int worker_changed(Worker *w);

/* What the worker is busy with, since when and in which lane (-1: none);
 * safe to call without mu. */
WorkerTask worker_busy(Worker *w, int *lane, double *since);

/* Asks the worker to close the session and end, and waits up to
 * timeout_s.  0 when it has ended, -1 when it is stuck (it is then left
 * running; see tui.c for why exiting under it is safe). */
int worker_stop(Worker *w, double timeout_s);

#endif
