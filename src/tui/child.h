/*
 * child.h -- the screen's side of the simulation child (worker.h): start
 * it, supervise it, send it commands, take its snapshots, end it.
 *
 * Nothing here blocks on the child except child_wait_loaded, which the
 * TUI calls once, before it takes the terminal.  Commands go into a pipe
 * that never blocks the writer (a full pipe, a worker that does not read,
 * drops them); snapshots and the file list come through seqlocks; the
 * supervision is contain_poll, a few system calls a round.
 *
 * Thread rules: a Child belongs to the thread that started it.
 */
#ifndef CABLAB_CHILD_H
#define CABLAB_CHILD_H

#include "contain.h"
#include "watch.h"
#include "worker.h"

typedef struct Child {
    ContainChild proc;
    WorkerShared *sh;            /* proc.shared; NULL when no child was started */
    int cmd;                     /* the write end of the command pipe, -1 for none */
    int live;                    /* started and not yet ended */
    unsigned files_seq;          /* of the file list last watched */
    char death[600];             /* how it ended, for the status line ("" while it runs) */
} Child;

/* Starts a worker from *ws (its cmd_fd is set here).  0, or -1 with errno
 * (no process, no pipe, no memory) and c as after child_stop. */
int child_start(Child *c, WorkerStart *ws);

/* Waits for the first load of a started child, supervising it: 0 when it
 * loaded, else the exit status with a message in err (the load's own, or
 * how the child died). */
int child_wait_loaded(Child *c, char *err, size_t errlen);

/* One round of supervision (contain_poll).  1 when the child has just
 * ended: c->death says how, at the simulated time t_last when it was not
 * inside a controller's step (the last snapshot's). */
int child_poll(Child *c, double t_last);

/* The journal of a child that has ended (worker.h), checked: 0, or -1
 * when it cannot be replayed (it overflowed, or holds what no worker
 * writes). */
int child_journal(const Child *c, WorkerJournal *out);

/* The descriptor that becomes readable when the child ends, or -1. */
int child_fd(const Child *c);

/* Queues a command; dropped when the child is gone or its pipe is full. */
void child_send(Child *c, WorkerCmd cmd, int arg, double x);

/* Copies the latest snapshot into *out, checked (snap_read): 0, or -1
 * when there is none that can be read (then *out may be torn). */
int child_snap(Child *c, Snap *out);

/* When the child has published a new file list: the watch gets it, and
 * path besides (the scenario itself is watched whatever the child says). */
void child_watch(Child *c, Watch *w, const char *path);

/* What the child is busy with, since when and in which lane (-1: none).
 * WORKER_IDLE when there is no live child. */
WorkerTask child_task(const Child *c, int *lane, double *since);

/* Ends the pipe, gives the child wait_s to close its session (trusted
 * finalizers run then), kills it if it is still there and frees all. */
void child_stop(Child *c, double wait_s);

#endif
