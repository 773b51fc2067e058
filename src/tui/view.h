/*
 * view.h -- the whole screen, composed from the session each frame.
 *
 * Top to bottom: a status line; the heave, pitch and roll charts sharing
 * one time axis, the legend on the first chart's title row; the RMS table;
 * a bottom line with the keys, a passing note (an export) or the reload
 * error.  A help overlay lists the keys.  The frame is built in curses'
 * buffer (erase, draw; the caller refreshes once), so the terminal gets
 * only the cells that changed.  Below VIEW_MIN_COLS x VIEW_MIN_ROWS the layout cannot
 * hold three readable charts and the table, so the screen says so instead.
 */
#ifndef CABLAB_VIEW_H
#define CABLAB_VIEW_H

#include "chart.h"
#include "session.h"

#define VIEW_MIN_COLS 60
#define VIEW_MIN_ROWS 20

typedef struct View {
    int ascii;                     /* no braille, no line drawing characters */
    int help;                      /* the key overlay is shown */
    int paused;
    double factor;                 /* requested speed factor, <= 0: as fast as possible */
    double achieved;               /* simulated seconds per wall second, measured */
    double fps;                    /* frames per second, measured */
    char note[256];                /* shown on the bottom line until note_until */
    double note_until;             /* monotonic seconds */
    ChartCanvas canvas[METRICS_NAXES];
    ChartScale scale[METRICS_NAXES];
    int rows, cols;                /* the terminal's size at the last frame */
    int stuck_help;                /* the last "not responding" frame showed the help */
} View;

/* The keys, for the overlay and `cablab tui --help`: pairs of key and
 * meaning, ended by a NULL key. */
extern const char *const view_keys[][2];

/* Composes one frame in curses' buffer (the caller refreshes, after it
 * has let go of the session); wall_dt is the time since the last one (the
 * auto scales decay with it), now the monotonic time (for the note). */
void view_draw(View *v, Session *s, double wall_dt, double now);

/* While the simulation does not answer (the session cannot be read): the
 * last frame stays, with msg on the status line, "q quit" on the bottom
 * line and the help if it is open.  The caller refreshes. */
void view_draw_stuck(View *v, const char *msg);
void view_free(View *v);

#endif
