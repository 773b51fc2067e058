/*
 * snap.h -- what one frame of the TUI shows, and how it crosses from the
 * simulation child to the screen.
 *
 * The child (worker.h) owns the simulation; the screen (tui.c) owns the
 * terminal.  Between them is a SnapBox in shared memory: two slots, each
 * guarded by a seqlock (seqlock.h).  The child writes the slot it did not write last and then
 * points `latest` at it, so a reader nearly always finds a finished slot
 * and never waits: if both are being written (or the child died halfway),
 * the read fails and the screen keeps the copy it has.
 *
 * The child runs untrusted code, so a snapshot is untrusted input: snap_read
 * bounds every count and index, ends and escapes every string and drops
 * non-finite trace points before the screen uses any of it.
 */
#ifndef CABLAB_SNAP_H
#define CABLAB_SNAP_H

#include <stdatomic.h>

#include "hist.h"
#include "metrics.h"
#include "sim.h"

typedef struct SnapLane {
    char name[64];               /* the controller's name, escaped */
    int enabled;
    int fallback;                /* it faulted: passive from then on */
    double since;                /* its metrics count from since + the settle time [s] */
    MetricsResult rms;
} SnapLane;

typedef struct Snap {
    unsigned gen;                /* one more each time the child publishes */
    double t;                    /* simulated time [s] */
    double stepped;              /* simulated seconds stepped since the child started */
    double speed;                /* vehicle speed [m/s] */
    int cls;                     /* the ISO class the keys move, -1: the scenario's own G_q */
    char road[32];               /* "A", "bump", "Gq 2e-05" */
    int replaying;               /* the child is replaying its predecessor's run (worker.h) */
    int nlanes, passive;         /* passive: the reference lane, -1 for none */
    SnapLane lane[SIM_MAX_LANES];
    int diverged;                /* the run stands still until a restart */
    int reload_failed;           /* the file on disk does not load */
    long long reload_at;         /* time(2) of the last good reload, 0 for none */
    char message[512];           /* the reload error ("file:line: ...") */
    char fault[384];             /* the latest controller fault, "" for none */
    unsigned note_gen;           /* one more for each new note */
    char note[256];              /* a divergence, a restart that failed */
    unsigned print_gen;          /* one more for each line a script printed */
    char printed[256];
    Hist hist;
} Snap;

typedef struct SnapBox {
    struct {
        atomic_uint seq;         /* seqlock.h */
        Snap snap;
    } slot[2];
    atomic_uint latest;          /* the slot finished last */
} SnapBox;

/* The writer's side (the child alone): snap_begin gives the slot to fill,
 * whose previous contents are an older snapshot; snap_commit publishes it. */
Snap *snap_begin(SnapBox *b);
void snap_commit(SnapBox *b);

/* Copies the latest finished snapshot into *out, checked (see above).  0,
 * or -1 when none could be read (then *out may be torn: keep another). */
int snap_read(SnapBox *b, Snap *out);

#endif
