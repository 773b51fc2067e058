/*
 * worker.c -- the simulation child of the TUI (see worker.h).
 *
 * Each time round:
 *   1. apply the commands the pipe holds (the run settings, road keys,
 *      restart, reload);
 *   2. step for the wall time since the last round times the speed
 *      factor, at most WORKER_BATCH_S of work; when the worker has been
 *      behind for WORK_CAP_S the backlog is dropped (the status line shows
 *      the speed reached);
 *   3. publish a snapshot when something changed, at most every PUBLISH_S
 *      unless a command or a reload changed it;
 *   4. when nothing is owed, sleep in poll(2) on the pipe for TICK_S (or
 *      until a command when paused).
 *
 * The task and its start are published before every piece of work, so
 * that the screen can say what a worker that does not answer is stuck in;
 * the lane whose controller runs is on the contained process's board
 * (contain.h), where the run pipeline puts it.
 *
 * Every command that changes the simulation goes into the journal with
 * the steps done since t = 0 (worker.h); a worker that replays one takes
 * no command from the pipe until the replay is over, so that what it
 * journals again is the same list.
 */
#include "worker.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <poll.h>
#include <stdatomic.h>
#include <stdio.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "contain.h"
#include "seqlock.h"
#include "session.h"

/* Behind the wall clock this long, the worker drops what it owes rather
 * than fall further behind. */
#define WORK_CAP_S 0.05
/* How often a running simulation wakes to step what it owes: the charts
 * move by a fraction of a frame each time. */
#define TICK_S 0.01
/* The longest between two snapshots of a running simulation: above the
 * screen's 30 frames a second, so every frame has a new one. */
#define PUBLISH_S 0.02
/* Commands taken from the pipe in one read. */
#define READ_MSGS 32
/* Descriptors below this are closed at start, all but the two pipes: the
 * worker needs none of the screen's (the terminal, the file watch). */
#define CLOSE_FDS_BELOW 1024

typedef struct Worker {
    WorkerShared *sh;
    Session session;
    int fd;                      /* the command pipe */
    int paused;
    double factor;
    double stepped;              /* simulated seconds stepped, never reset */
    long long steps;             /* steps since t = 0, for the journal */
    const WorkerJournal *replay; /* the journal being replayed, NULL when live */
    int next;                    /* its next entry */
    double replay_to;            /* the replay lasts until this simulated time [s] */
    unsigned gen, note_gen, print_gen;
    char note[256];
    int changed;                 /* something to publish */
    int urgent;                  /* publish at once (a command, a reload) */
    double published;            /* when the last snapshot went out */
    /* the stepping loop */
    double last;                 /* when the last round began */
    double debt;                 /* simulated seconds owed to the wall clock */
    double behind_since;         /* since when steps have been owed, -1: none */
    int was_running;
} Worker;

double worker_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void set_task(Worker *w, WorkerTask task)
{
    atomic_store(&w->sh->since, worker_now());
    atomic_store(&w->sh->task, (int)task);
}

static void note(Worker *w, const char *msg)
{
    snprintf(w->note, sizeof w->note, "%s", msg);
    w->note_gen++;
}

/* The screen's terminal and descriptors are not the worker's: it keeps
 * only fd, stdin and stdout become /dev/null (opened for reading as the
 * filter allows, so writes fail) and stderr err, the screen's pipe (or
 * /dev/null too when err is -1).  The filter allows dup, not dup2: each
 * dup takes the lowest free descriptor, 0, 1, then 2. */
static void drop_descriptors(int fd, int err)
{
    for (int i = 0; i < CLOSE_FDS_BELOW; i++)
        if (i != fd && i != err) close(i);
    int null = open("/dev/null", O_RDONLY);
    if (null < 0) return;
    dup(null);
    dup(err >= 0 ? err : null);
    if (err >= 0) close(err);
}

/* ---- the journal (worker.h) ---------------------------------------------- */

static void journal_add(Worker *w, WorkerCmd cmd, int arg)
{
    WorkerJournal *j = &w->sh->journal;
    if (j->n < 0) return;
    if (j->n == WORKER_JOURNAL) {
        j->n = -1;
        return;
    }
    j->e[j->n] = (WorkerEntry){ (int)cmd, arg, w->steps };
    atomic_thread_fence(memory_order_release);    /* a worker that dies here leaves the count as it was */
    j->n++;
}

/* The simulation is at t = 0: a journal begins, from the road the keys
 * set and the lanes switched off. */
static void journal_begin(Worker *w)
{
    WorkerJournal *j = &w->sh->journal;
    Session *s = &w->session;
    j->n = 0;
    j->cls = s->cls;
    j->speed = s->speed;
    w->steps = 0;
    for (int l = 0; l < sim_nlanes(s->sim); l++)
        if (!sim_lane(s->sim, l)->enabled) journal_add(w, WORKER_TOGGLE_LANE, l);
}

static void publish_files(Worker *w)
{
    WorkerShared *sh = w->sh;
    Run *run = w->session.run;
    WorkerFiles *f = &sh->files;
    seqlock_begin(&sh->files_seq);
    f->n = 0;
    for (int i = 0; i < run_nfiles(run) && f->n < WORKER_MAX_FILES; i++)
        snprintf(f->path[f->n++], WORKER_PATH, "%s", run_file(run, i));
    seqlock_end(&sh->files_seq);
}

static void publish(Worker *w)
{
    Session *s = &w->session;
    Sim *sim = s->sim;
    Snap *p = snap_begin(&w->sh->snaps);
    p->gen = ++w->gen;
    p->t = sim_time(sim);
    p->stepped = w->stepped;
    p->speed = s->speed;
    p->cls = s->cls;
    session_road_label(s, p->road, sizeof p->road);
    p->replaying = w->replay != NULL;
    p->nlanes = sim_nlanes(sim);
    p->passive = sim_passive_lane(sim);
    const SimFault *fault = NULL;
    for (int l = 0; l < p->nlanes; l++) {
        const Lane *lane = sim_lane(sim, l);
        SnapLane *sl = &p->lane[l];
        snprintf(sl->name, sizeof sl->name, "%s", lane->ctrl->name);
        sl->enabled = lane->enabled;
        sl->fallback = lane->fallback;
        sl->since = lane->since;
        metrics_result(&lane->metrics, &sl->rms);
        if (lane->nfaults && (!fault || lane->faults[lane->nfaults - 1].t >= fault->t))
            fault = &lane->faults[lane->nfaults - 1];
    }
    p->diverged = s->diverged;
    p->reload_failed = s->reload_failed;
    p->reload_at = (long long)s->reload_at;
    snprintf(p->message, sizeof p->message, "%s", s->message);
    snprintf(p->fault, sizeof p->fault, "%s", fault ? fault->msg : "");
    if (s->printed_new) w->print_gen++;
    s->printed_new = 0;
    p->print_gen = w->print_gen;
    snprintf(p->printed, sizeof p->printed, "%s", s->printed);
    p->note_gen = w->note_gen;
    snprintf(p->note, sizeof p->note, "%s", w->note);
    p->hist = s->hist;
    snap_commit(&w->sh->snaps);
    w->published = worker_now();
    w->changed = w->urgent = 0;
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

static void reload(Worker *w)
{
    set_task(w, WORKER_RELOADING);
    /* a reload that failed changed nothing: no entry */
    if (session_reload(&w->session) == 0) {
        if (w->session.reloaded == RUN_RELOAD_RESTARTED) journal_begin(w);
        else journal_add(w, WORKER_RELOAD, 0);
    }
    /* what this load read, whether or not it succeeded: a file that an
     * error came from must be watched so that fixing it recovers */
    publish_files(w);
}

static void command(Worker *w, const WorkerMsg *m)
{
    Session *s = &w->session;
    switch ((WorkerCmd)m->cmd) {
    case WORKER_RUN:
        w->paused = m->arg;
        w->factor = m->x;
        break;
    case WORKER_CLASS_UP: session_set_class(s, class_step(s, 1)); break;
    case WORKER_CLASS_DOWN: session_set_class(s, class_step(s, -1)); break;
    case WORKER_SPEED_UP: session_set_speed(s, floor(s->speed) + 1); break;
    case WORKER_SPEED_DOWN: session_set_speed(s, ceil(s->speed) - 1); break;
    case WORKER_BUMP_BOTH: session_bump(s, ROAD_SIDE_BOTH); break;
    case WORKER_BUMP_LEFT: session_bump(s, ROAD_SIDE_LEFT); break;
    case WORKER_TOGGLE_LANE:
        if (m->arg >= 0 && m->arg < sim_nlanes(s->sim)) sim_lane(s->sim, m->arg)->enabled ^= 1;
        break;
    case WORKER_RESTART:
        set_task(w, WORKER_RESTARTING);
        if (session_restart(s)) {
            note(w, sim_error(s->sim));
            w->sh->journal.n = -1;      /* half restarted: nothing to replay from */
        } else {
            w->debt = 0;
            journal_begin(w);
        }
        break;
    case WORKER_RELOAD: reload(w); break;
    }
    if (m->cmd >= WORKER_CLASS_UP && m->cmd <= WORKER_TOGGLE_LANE) journal_add(w, (WorkerCmd)m->cmd, m->arg);
    w->changed = w->urgent = 1;
    set_task(w, WORKER_IDLE);
}

/* Applies what the pipe holds.  -1 when it has ended: the screen is gone
 * or wants the worker to end. */
static int take_commands(Worker *w)
{
    WorkerMsg q[READ_MSGS];
    for (;;) {
        ssize_t n = read(w->fd, q, sizeof q);
        if (n == 0) return -1;
        if (n < 0) return errno == EAGAIN || errno == EINTR ? 0 : -1;
        for (size_t i = 0; i < (size_t)n / sizeof q[0]; i++) command(w, &q[i]);
    }
}

/* Applies the journal's entries due before the next step.  1 while the
 * replay goes on; at its end the worker is live, owing nothing. */
static int replay_step(Worker *w)
{
    const WorkerJournal *j = w->replay;
    Session *s = &w->session;
    int applied = 0;
    for (; w->next < j->n && j->e[w->next].step <= w->steps; applied = 1) {
        const WorkerEntry *e = &j->e[w->next++];
        command(w, &(WorkerMsg){ e->cmd, e->arg, 0 });
    }
    if (applied) set_task(w, WORKER_STEPPING);
    if (!s->diverged && (w->next < j->n || sim_time(s->sim) < w->replay_to)) return 1;
    w->replay = NULL;
    w->debt = 0;
    w->urgent = 1;
    return 0;
}

/* Steps what the wall clock asks, for at most WORKER_BATCH_S.  1 when
 * steps are still owed (or the factor is "max", or a replay runs): the
 * next round comes at once. */
static int step_batch(Worker *w)
{
    Session *s = &w->session;
    double now = worker_now(), dt = sim_scenario(s->sim)->dt;
    /* a replay runs as fast as it can, paused or not */
    double factor = w->replay ? 0 : w->factor;
    int running = (w->replay || !w->paused) && !s->diverged;
    /* no debt across a pause: only time spent running is owed */
    if (running && w->was_running && factor > 0) w->debt += (now - w->last) * factor;
    w->last = now;
    w->was_running = running;
    if (!running) {
        w->debt = 0;
        w->behind_since = -1;
        return 0;
    }
    int owed = 0;
    set_task(w, WORKER_STEPPING);
    while (factor <= 0 || w->debt >= dt) {
        if (worker_now() - now > WORKER_BATCH_S) {
            owed = 1;
            break;
        }
        if (w->replay && !replay_step(w)) break;
        if (session_step(s)) {          /* the session stays diverged until a restart */
            note(w, sim_error(s->sim));
            w->urgent = 1;
            break;
        }
        if (factor > 0) w->debt -= dt;
        w->stepped += dt;
        w->steps++;
        w->changed = 1;
    }
    set_task(w, WORKER_IDLE);
    if (!owed || factor <= 0) {
        w->behind_since = -1;
        return owed;
    }
    if (w->behind_since < 0) {
        w->behind_since = now;
    } else if (now - w->behind_since > WORK_CAP_S) {
        w->debt = 0;         /* cannot keep up: drop the backlog */
        w->behind_since = -1;
        return 0;
    }
    return 1;
}

/* Sleeps until a command or the next tick (paused: until a command). */
static void sleep_round(Worker *w)
{
    int running = !w->paused && !w->session.diverged;
    struct pollfd p = { .fd = w->fd, .events = POLLIN };
    poll(&p, 1, running ? (int)(TICK_S * 1e3) : -1);
}

/* The worker's first load: its result goes to the screen, which waits for
 * it before it takes the terminal. */
static int open_session(Worker *w, const WorkerStart *ws)
{
    WorkerShared *sh = w->sh;
    char err[sizeof sh->load_error];
    set_task(w, WORKER_LOADING);
    int rc = session_open(&w->session, ws->path, &ws->opts, err, sizeof err);
    if (rc) {
        sh->load_status = rc;
        snprintf(sh->load_error, sizeof sh->load_error, "%s", err);
        atomic_store(&sh->state, WORKER_FAILED);
        return rc;
    }
    if (ws->keep_road) {
        if (ws->cls >= 0 && ws->cls != w->session.cls) session_set_class(&w->session, ws->cls);
        session_set_speed(&w->session, ws->speed);
    }
    journal_begin(w);
    w->replay = ws->replay;
    w->replay_to = ws->replay_to;
    publish_files(w);
    publish(w);
    set_task(w, WORKER_IDLE);
    atomic_store(&sh->state, WORKER_READY);
    return 0;
}

int worker_main(void *ud, void *shared)
{
    const WorkerStart *ws = ud;
    static Worker w;             /* large (the session's traces); one per process */
    w.sh = shared;
    w.fd = ws->cmd_fd;
    w.paused = ws->paused;
    w.factor = ws->factor;
    w.behind_since = -1;
    drop_descriptors(w.fd, ws->err_fd);
    fcntl(w.fd, F_SETFL, O_NONBLOCK);
    int rc = open_session(&w, ws);
    if (rc) return rc;
    w.last = worker_now();
    /* the commands that come during a replay wait in the pipe */
    while (w.replay || take_commands(&w) == 0) {
        int owed = step_batch(&w);
        double now = worker_now();
        if (w.urgent || (w.changed && now - w.published >= PUBLISH_S)) publish(&w);
        if (!owed) sleep_round(&w);
    }
    /* closing runs the scripts' finalizers (trusted ones), which may hang
     * as well: the screen kills a worker that takes too long */
    set_task(&w, WORKER_CLOSING);
    session_close(&w.session);
    return 0;
}
