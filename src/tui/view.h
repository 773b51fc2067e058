/*
 * view.h -- the whole screen, composed from a snapshot each frame.
 *
 * Top to bottom: a status line; the heave, pitch and roll charts sharing
 * one time axis, the legend on the first chart's title row; the RMS table;
 * a bottom line with the keys, a passing note (an export) or the reload
 * error.  A help overlay lists the keys.  While the simulation child is
 * gone or does not answer, the last snapshot stays on screen and the
 * status line says what happened instead.  The frame is built in curses'
 * buffer (erase, draw; the caller refreshes once), so the terminal gets
 * only the cells that changed.  Below VIEW_MIN_COLS x VIEW_MIN_ROWS the layout cannot
 * hold three readable charts and the table, so the screen says so instead.
 */
#ifndef CABLAB_VIEW_H
#define CABLAB_VIEW_H

#include "chart.h"
#include "snap.h"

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
    const char *path;              /* the scenario file, named on the status line */
    char alert[640];               /* "" or what replaces the status line: the child died, hangs */
    const char *alert_keys;        /* with an alert, the bottom line: the keys that still work */
    ChartCanvas canvas[METRICS_NAXES];
    ChartScale scale[METRICS_NAXES];
} View;

/* The keys, for the overlay and `cablab tui --help`: pairs of key and
 * meaning, ended by a NULL key. */
extern const char *const view_keys[][2];

/* Composes one frame of s in curses' buffer (the caller refreshes);
 * wall_dt is the time since the last one (the auto scales decay with it),
 * now the monotonic time (for the note). */
void view_draw(View *v, const Snap *s, double wall_dt, double now);
void view_free(View *v);

#endif
