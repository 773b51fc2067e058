/*
 * child.c -- the simulation child, from the screen's side (see child.h).
 *
 * The child is contained as `cablab run`'s is (run_contained's limits: the
 * CPU time of --max-cpu, the Lua cap plus the simulation's address space)
 * unless the scripts are trusted, and supervised by contain_poll from the
 * screen's own loop.  Everything it writes in shared memory is read as
 * untrusted: through snap_read's checks, or ended and escaped here, or
 * checked here entry by entry (the journal).
 */
#include "child.h"

#include <assert.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <poll.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "sandbox.h"
#include "seqlock.h"
#include "status.h"

/* How often child_wait_loaded looks at the child [s]. */
#define WAIT_EVERY_S 0.02

int child_start(Child *c, WorkerStart *ws)
{
    int p[2];
    memset(c, 0, sizeof *c);
    c->cmd = -1;
    if (pipe(p)) return -1;
    ws->cmd_fd = p[0];
    ContainLimits lim = { ws->opts.max_cpu_s, ws->opts.mem_cap };
    fflush(NULL);        /* the child's copy of a buffer would write it again */
    int rc = contain_spawn(&c->proc, ws->opts.trust ? NULL : &lim, worker_main, ws, sizeof(WorkerShared));
    int saved = errno;
    close(p[0]);
    if (rc) {
        close(p[1]);
        errno = saved;
        return -1;
    }
    c->cmd = p[1];
    /* a worker that does not read never blocks the screen */
    fcntl(c->cmd, F_SETFL, O_NONBLOCK);
    c->sh = c->proc.shared;
    c->live = 1;
    return 0;
}

/* How the child ended, in one line for the status line. */
static void describe_end(Child *c, double t_last)
{
    const ContainEnd *e = &c->proc.end;
    WorkerShared *sh = c->sh;
    char raw[sizeof c->death + sizeof sh->load_error], err[sizeof sh->load_error];
    if (atomic_load(&sh->state) == WORKER_FAILED) {
        memcpy(err, sh->load_error, sizeof err);
        err[sizeof err - 1] = 0;
        snprintf(raw, sizeof raw, "simulation stopped: %s", err);
    } else if (!e->killed) {
        snprintf(raw, sizeof raw, "simulation child exited with status %d at t=%.2f s", e->status, t_last);
    } else {
        /* when and where first: the status line may cut the rest */
        snprintf(raw, sizeof raw, "simulation child %s at t=%.2f s%s%s%s%s", e->why, e->lane >= 0 ? e->t : t_last,
                 *e->who ? " in " : "", e->who, *e->limit ? ": " : "", e->limit);
    }
    sandbox_escape_text(c->death, sizeof c->death, raw);
}

int child_poll(Child *c, double t_last)
{
    if (!c->live || !contain_poll(&c->proc)) return 0;
    c->live = 0;
    describe_end(c, t_last);
    return 1;
}

int child_wait_loaded(Child *c, char *err, size_t errlen)
{
    while (c->live && atomic_load(&c->sh->state) == WORKER_STARTING) {
        if (child_poll(c, 0)) break;
        struct pollfd p = { child_fd(c), POLLIN, 0 };
        poll(&p, p.fd >= 0, (int)(WAIT_EVERY_S * 1e3));
    }
    if (c->live && atomic_load(&c->sh->state) == WORKER_READY) return 0;
    /* a load that failed leaves its message; a child that died, its end */
    char msg[sizeof c->sh->load_error];
    memcpy(msg, c->sh->load_error, sizeof msg);
    msg[sizeof msg - 1] = 0;
    int failed = atomic_load(&c->sh->state) == WORKER_FAILED;
    if (c->live) child_poll(c, 0);
    if (failed) sandbox_escape_text(err, errlen, msg);
    else snprintf(err, errlen, "%s", c->death);
    int status = c->sh->load_status;
    return failed && (status == EXIT_INPUT || status == EXIT_SCRIPT) ? status : EXIT_SCRIPT;
}

int child_journal(const Child *c, WorkerJournal *out)
{
    assert(c->sh && !c->live);       /* a live child may still be writing it */
    *out = c->sh->journal;
    if (out->n < 0 || out->n > WORKER_JOURNAL || out->cls < -1 || out->cls >= ROAD_NCLASS || !isfinite(out->speed))
        return -1;
    for (int i = 0; i < out->n; i++) {
        const WorkerEntry *e = &out->e[i];
        int journaled = (e->cmd >= WORKER_CLASS_UP && e->cmd <= WORKER_TOGGLE_LANE) || e->cmd == WORKER_RELOAD;
        if (!journaled || e->step < (i ? e[-1].step : 0)) return -1;
    }
    return 0;
}

int child_fd(const Child *c) { return c->live ? c->proc.pidfd : -1; }

void child_send(Child *c, WorkerCmd cmd, int arg, double x)
{
    if (!c->live) return;
    WorkerMsg m = { (int)cmd, arg, x };
    ssize_t n = write(c->cmd, &m, sizeof m);    /* whole or not at all: sizeof m < PIPE_BUF */
    (void)n;
}

int child_snap(Child *c, Snap *out) { return c->sh ? snap_read(&c->sh->snaps, out) : -1; }

void child_watch(Child *c, Watch *w, const char *path)
{
    static WorkerFiles f;        /* 64 KiB: not on the stack */
    WorkerShared *sh = c->sh;
    if (!sh) return;
    unsigned seq = atomic_load(&sh->files_seq);
    if (seq == c->files_seq || seqlock_read(&sh->files_seq, &f, &sh->files, sizeof f)) return;   /* torn: next round */
    c->files_seq = seq;
    watch_clear(w);
    watch_add(w, path);
    for (int i = 0; i < f.n && i < WORKER_MAX_FILES; i++) {
        f.path[i][WORKER_PATH - 1] = 0;
        watch_add(w, f.path[i]);
    }
}

WorkerTask child_task(const Child *c, int *lane, double *since)
{
    *lane = -1;
    *since = 0;
    if (!c->live) return WORKER_IDLE;
    int task = atomic_load(&c->sh->task);
    *lane = atomic_load(&c->proc.board->lane);
    *since = atomic_load(&c->sh->since);
    return task >= WORKER_IDLE && task <= WORKER_CLOSING ? (WorkerTask)task : WORKER_IDLE;
}

void child_stop(Child *c, double wait_s)
{
    if (c->cmd >= 0) close(c->cmd);      /* the end of the pipe ends the worker */
    c->cmd = -1;
    for (double waited = 0; c->live && waited < wait_s; waited += WAIT_EVERY_S) {
        if (child_poll(c, 0)) break;
        struct pollfd p = { child_fd(c), POLLIN, 0 };
        poll(&p, p.fd >= 0, (int)(WAIT_EVERY_S * 1e3));
    }
    contain_release(&c->proc);
    c->live = 0;
    c->sh = NULL;
}
