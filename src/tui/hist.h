/*
 * hist.h -- the recent cab accelerations of every lane, for the charts.
 *
 * The simulation runs at 1 kHz; a chart has at most a few hundred dot
 * columns.  So every HIST_PERIOD seconds of simulated time the mean of the
 * steps since the last point becomes one point (the mean is a box filter:
 * it keeps what a chart column can show and drops what would alias).  A
 * ring of HIST_LEN points per lane and axis covers the visible window.  A
 * lane that was switched off has NAN points there, so its trace has a gap
 * rather than a line across the time it did not run.
 */
#ifndef CABLAB_HIST_H
#define CABLAB_HIST_H

#include "metrics.h"
#include "sim.h"

/* 20 ms per point resolves cab and frame modes (below 15 Hz) and makes
 * 500 points for the 10 s window: more than the dot columns of a 200
 * column terminal, so the chart, not the history, sets the resolution. */
#define HIST_PERIOD 0.02
#define HIST_LEN 500
#define HIST_WINDOW (HIST_PERIOD * HIST_LEN)

typedef struct Hist {
    int nlanes;
    int head, count;                  /* next slot, points held */
    double t[HIST_LEN];               /* sim time at the end of each point */
    float v[SIM_MAX_LANES][METRICS_NAXES][HIST_LEN];
    double sum[SIM_MAX_LANES][METRICS_NAXES];
    int nsum[SIM_MAX_LANES];          /* steps summed per lane into the next point */
    double t_next;                    /* when the next point closes */
} Hist;

/* Empties the history; points start at sim time t. */
void hist_reset(Hist *h, double t);

/* Takes the cab accelerations of every enabled lane after a step that
 * ended at sim time t. */
void hist_add(Hist *h, Sim *sim, double t);

/* Point k counted from the oldest (0 <= k < count); NAN where the lane
 * was off. */
double hist_t(const Hist *h, int k);
double hist_v(const Hist *h, int lane, int axis, int k);

#endif
