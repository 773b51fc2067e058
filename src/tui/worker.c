/*
 * worker.c -- the simulation thread of the TUI (see worker.h).
 *
 * Each time round, holding mu:
 *   1. apply the queued key commands and the run settings;
 *   2. reload the scenario once its files have been quiet for DEBOUNCE_S;
 *   3. step for the wall time since the last round times the speed
 *      factor, at most WORKER_BATCH_S of work; when the worker has been
 *      behind for WORK_CAP_S the backlog is dropped (the status line shows
 *      the speed reached);
 *   4. hand mu to the drawer if it waits for it;
 *   5. when nothing is owed, release mu and sleep in poll(2) on the wake
 *      pipe and the file watch for TICK_S (or until a command when
 *      paused).
 *
 * To say which lane a hanging controller is in, the Sim publishes the lane
 * whose controller runs into an atomic of the worker (sim_publish_lane):
 * two relaxed stores a call, and the core stays unaware of the threads.
 */
#include "worker.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

/* Behind the wall clock this long, the worker drops what it owes rather
 * than fall further behind. */
#define WORK_CAP_S 0.05
/* How often a running simulation wakes to step what it owes: the charts
 * move by a fraction of a frame each time. */
#define TICK_S 0.01
/* Editors save in several writes; a save is over when the files have been
 * quiet this long (well inside the half second a reload may take). */
#define DEBOUNCE_S 0.1
/* The longest the worker waits for a drawer that asked for mu. */
#define HANDOFF_S 0.05

double worker_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static struct timespec deadline(clockid_t clock, double after_s)
{
    struct timespec ts;
    clock_gettime(clock, &ts);
    double ns = (double)ts.tv_nsec + after_s * 1e9;
    ts.tv_sec += (time_t)(ns / 1e9);
    ts.tv_nsec = (long)fmod(ns, 1e9);
    return ts;
}

static void set_task(Worker *w, WorkerTask task)
{
    atomic_store(&w->since, worker_now());
    atomic_store(&w->task, (int)task);
}

WorkerTask worker_busy(Worker *w, int *lane, double *since)
{
    WorkerTask task = (WorkerTask)atomic_load(&w->task);
    *lane = atomic_load(&w->lane);
    *since = atomic_load(&w->since);
    return task;
}

/* The Sim says which lane's controller runs (sim_publish_lane); a new Sim
 * (the first load, a reload that restarts) is told where. */
static void track_lanes(Worker *w, Sim *sim)
{
    sim_publish_lane(sim, &w->lane);
}

static void wake(Worker *w)
{
    char b = 1;
    ssize_t n = write(w->wake[1], &b, 1);     /* full pipe: a wake-up is pending anyway */
    (void)n;
}

static void note(Worker *w, const char *msg)
{
    snprintf(w->note, sizeof w->note, "%s", msg);
    w->note_new = 1;
}

/* The class next to the road's roughness, for c and C on a road that was
 * given by G_q or is a bump road. */
static int class_step(const Session *s, int dir)
{
    if (s->cls >= 0) return s->cls + dir;
    double gq = road_gq(sim_road(s->sim));
    if (gq <= 0) return dir > 0 ? 0 : -1;
    /* classes are a factor 4 apart, A at 16e-6 */
    int near = (int)lround(log(gq / road_class_gq(0)) / log(4));
    return near + dir;
}

/* The state of the stepping loop, the worker's alone. */
typedef struct Loop {
    double last;             /* when the last round began */
    double debt;             /* simulated seconds owed to the wall clock */
    double behind_since;     /* since when the worker has owed steps, -1: it does not */
    double reload_due;       /* when to reload, 0 for no change pending */
    int was_running;
    int paused;
    double factor;
} Loop;

static void command(Worker *w, Loop *r, WorkerCmd cmd, int arg)
{
    Session *s = w->session;
    char msg[256];
    switch (cmd) {
    case WORKER_CLASS_UP: session_set_class(s, class_step(s, 1)); break;
    case WORKER_CLASS_DOWN: session_set_class(s, class_step(s, -1)); break;
    case WORKER_SPEED_UP: session_set_speed(s, floor(s->speed) + 1); break;
    case WORKER_SPEED_DOWN: session_set_speed(s, ceil(s->speed) - 1); break;
    case WORKER_BUMP_BOTH: session_bump(s, ROAD_SIDE_BOTH); break;
    case WORKER_BUMP_LEFT: session_bump(s, ROAD_SIDE_LEFT); break;
    case WORKER_TOGGLE_LANE:
        if (arg >= 0 && arg < sim_nlanes(s->sim)) sim_lane(s->sim, arg)->enabled ^= 1;
        break;
    case WORKER_RESTART:
        set_task(w, WORKER_RESTARTING);
        if (session_restart(s)) {
            note(w, sim_error(s->sim));
        } else {
            r->debt = 0;
        }
        break;
    case WORKER_EXPORT:
        set_task(w, WORKER_EXPORTING);
        session_export(s, msg, sizeof msg);
        note(w, msg);
        break;
    }
}

/* Applies what the keys sent since the last round (mu held). */
static void take_commands(Worker *w, Loop *r)
{
    struct { WorkerCmd cmd; int arg; } q[WORKER_QUEUE];
    pthread_mutex_lock(&w->qmu);
    int n = w->qlen;
    for (int i = 0; i < n; i++) {
        q[i].cmd = w->queue[(w->qhead + i) % WORKER_QUEUE].cmd;
        q[i].arg = w->queue[(w->qhead + i) % WORKER_QUEUE].arg;
    }
    w->qhead = (w->qhead + n) % WORKER_QUEUE;
    w->qlen = 0;
    if (r->paused != w->paused || r->factor != w->factor) atomic_store(&w->changed, 1);
    r->paused = w->paused;
    r->factor = w->factor;
    pthread_mutex_unlock(&w->qmu);
    for (int i = 0; i < n; i++) command(w, r, q[i].cmd, q[i].arg);
    if (n) atomic_store(&w->changed, 1);
    set_task(w, WORKER_IDLE);
}

static void reload(Worker *w, Loop *r)
{
    Session *s = w->session;
    set_task(w, WORKER_RELOAD);
    r->reload_due = 0;
    session_reload(s);
    /* watch what this load read, whether or not it succeeded: a file that
     * an error came from must be watched so that fixing it recovers */
    session_watch(s, w->watch);
    track_lanes(w, s->sim);
    set_task(w, WORKER_IDLE);
    atomic_store(&w->changed, 1);
}

/* Steps what the wall clock asks, for at most WORKER_BATCH_S.  1 when
 * steps are still owed (or the factor is "max"): the next round comes at
 * once. */
static int step_batch(Worker *w, Loop *r)
{
    Session *s = w->session;
    double now = worker_now(), dt = sim_scenario(s->sim)->dt;
    int running = !r->paused && !s->diverged;
    /* no debt across a pause: only time spent running is owed */
    if (running && r->was_running && r->factor > 0) r->debt += (now - r->last) * r->factor;
    r->last = now;
    r->was_running = running;
    if (!running) {
        r->debt = 0;
        r->behind_since = -1;
        return 0;
    }
    int owed = 0;
    set_task(w, WORKER_STEP);
    while (r->factor <= 0 || r->debt >= dt) {
        if (worker_now() - now > WORKER_BATCH_S) {
            owed = 1;
            break;
        }
        if (session_step(s)) {          /* the session stays diverged until a restart */
            note(w, sim_error(s->sim));
            break;
        }
        if (r->factor > 0) r->debt -= dt;
        w->sim_stepped += dt;
        atomic_store_explicit(&w->changed, 1, memory_order_relaxed);
    }
    set_task(w, WORKER_IDLE);
    if (!owed || r->factor <= 0) {
        r->behind_since = -1;
        return owed;
    }
    if (r->behind_since < 0) {
        r->behind_since = now;
    } else if (now - r->behind_since > WORK_CAP_S) {
        r->debt = 0;         /* cannot keep up: drop the backlog */
        r->behind_since = -1;
        return 0;
    }
    return 1;
}

/* Lets the drawer have mu if it asked (mu held, and held again after). */
static void hand_over(Worker *w)
{
    if (!atomic_load(&w->draw_waiting)) return;
    struct timespec until = deadline(CLOCK_MONOTONIC, HANDOFF_S);
    while (atomic_load(&w->draw_waiting) && !atomic_load(&w->stop))
        if (pthread_cond_timedwait(&w->handed, &w->mu, &until) == ETIMEDOUT) break;
}

/* Sleeps without mu until a command, a file change or the next tick. */
static void sleep_round(Worker *w, Loop *r, int running)
{
    struct pollfd fds[2] = { { .fd = w->wake[0], .events = POLLIN }, { .fd = watch_fd(w->watch), .events = POLLIN } };
    nfds_t nfds = fds[1].fd >= 0 ? 2 : 1;
    int timeout = running ? (int)(TICK_S * 1e3) : -1;
    if (r->reload_due > 0) {
        int until = (int)ceil(fmax(0, r->reload_due - worker_now()) * 1e3);
        if (timeout < 0 || until < timeout) timeout = until;
    }
    int wt = watch_timeout_ms(w->watch);
    if (wt >= 0 && (timeout < 0 || wt < timeout)) timeout = wt;
    pthread_mutex_unlock(&w->mu);
    poll(fds, nfds, timeout);
    char buf[64];
    while (read(w->wake[0], buf, sizeof buf) > 0) continue;
    pthread_mutex_lock(&w->mu);
}

static void *worker_main(void *arg)
{
    Worker *w = arg;
    Loop r = { .last = worker_now(), .behind_since = -1 };
    pthread_mutex_lock(&w->mu);
    while (!atomic_load(&w->stop)) {
        take_commands(w, &r);
        if (r.reload_due > 0 && worker_now() >= r.reload_due) reload(w, &r);
        int owed = step_batch(w, &r);
        if (watch_check(w->watch)) r.reload_due = worker_now() + DEBOUNCE_S;
        hand_over(w);
        if (!owed && !atomic_load(&w->stop)) sleep_round(w, &r, !r.paused && !w->session->diverged);
    }
    /* closing runs the scripts' finalizers, which may hang as well */
    set_task(w, WORKER_CLOSING);
    session_close(w->session);
    pthread_mutex_unlock(&w->mu);
    pthread_mutex_lock(&w->qmu);
    w->done = 1;
    pthread_cond_broadcast(&w->done_cv);
    pthread_mutex_unlock(&w->qmu);
    return NULL;
}

static int monotonic_cond(pthread_cond_t *c)
{
    pthread_condattr_t a;
    if (pthread_condattr_init(&a)) return -1;
    int rc = pthread_condattr_setclock(&a, CLOCK_MONOTONIC) || pthread_cond_init(c, &a);
    pthread_condattr_destroy(&a);
    return rc ? -1 : 0;
}

int worker_start(Worker *w, Session *s, Watch *watch, int paused, double factor)
{
    w->session = s;
    w->watch = watch;
    w->paused = paused;
    w->factor = factor;
    atomic_init(&w->lane, -1);
    track_lanes(w, s->sim);
    if (pipe(w->wake)) return -1;
    for (int i = 0; i < 2; i++) fcntl(w->wake[i], F_SETFL, O_NONBLOCK);
    if (pthread_mutex_init(&w->mu, NULL) || pthread_mutex_init(&w->qmu, NULL) || monotonic_cond(&w->handed) ||
        monotonic_cond(&w->done_cv))
        return -1;
    /* the thread inherits the mask: every asynchronous signal then goes to
     * the main thread, whose poll it wakes; faults stay with the thread
     * that causes them */
    sigset_t all, old;
    sigfillset(&all);
    static const int sync_signals[] = { SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGTRAP, SIGABRT, SIGSYS };
    for (size_t i = 0; i < sizeof sync_signals / sizeof sync_signals[0]; i++) sigdelset(&all, sync_signals[i]);
    pthread_sigmask(SIG_BLOCK, &all, &old);
    int rc = pthread_create(&w->thread, NULL, worker_main, w);
    pthread_sigmask(SIG_SETMASK, &old, NULL);
    w->started = rc == 0;
    return rc ? -1 : 0;
}

void worker_send(Worker *w, WorkerCmd cmd, int arg)
{
    pthread_mutex_lock(&w->qmu);
    if (w->qlen < WORKER_QUEUE) {
        int i = (w->qhead + w->qlen++) % WORKER_QUEUE;
        w->queue[i].cmd = cmd;
        w->queue[i].arg = arg;
    }
    pthread_mutex_unlock(&w->qmu);
    wake(w);
}

void worker_set_run(Worker *w, int paused, double factor)
{
    pthread_mutex_lock(&w->qmu);
    w->paused = paused;
    w->factor = factor;
    pthread_mutex_unlock(&w->qmu);
    wake(w);
}

int worker_lock(Worker *w, double timeout_s)
{
    atomic_store(&w->draw_waiting, 1);
    /* pthread_mutex_timedlock counts in CLOCK_REALTIME: a wall clock set
     * back while it waits lengthens this one wait */
    struct timespec until = deadline(CLOCK_REALTIME, timeout_s);
    int rc = pthread_mutex_timedlock(&w->mu, &until);
    atomic_store(&w->draw_waiting, 0);
    pthread_cond_broadcast(&w->handed);
    return rc ? -1 : 0;
}

void worker_unlock(Worker *w) { pthread_mutex_unlock(&w->mu); }

int worker_changed(Worker *w) { return atomic_exchange(&w->changed, 0); }

int worker_stop(Worker *w, double timeout_s)
{
    if (!w->started) {
        session_close(w->session);      /* no thread ever ran: it is ours to close */
        return 0;
    }
    atomic_store(&w->stop, 1);
    pthread_cond_broadcast(&w->handed);
    wake(w);
    struct timespec until = deadline(CLOCK_MONOTONIC, timeout_s);
    pthread_mutex_lock(&w->qmu);
    while (!w->done)
        if (pthread_cond_timedwait(&w->done_cv, &w->qmu, &until) == ETIMEDOUT) break;
    int done = w->done;
    pthread_mutex_unlock(&w->qmu);
    if (!done) return -1;
    pthread_join(w->thread, NULL);
    close(w->wake[0]);
    close(w->wake[1]);
    return 0;
}
