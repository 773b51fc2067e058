/*
 * chart.h -- one live chart: a dot canvas, a y scale, the traces of a history.
 *
 * On a UTF-8 terminal each character cell is a braille pattern (U+2800 +
 * 8 bits), 2 dots wide and 4 high, so a trace has eight times the cells'
 * resolution.  In ASCII mode a cell is one dot, drawn with the lane's own
 * glyph so that traces stay apart without colour.  A cell shows the colour
 * of the last trace that put a dot in it; lanes are drawn in order, so the
 * passive reference lies under the controllers.
 *
 * The y scale is symmetric about zero.  In auto mode it follows the peak
 * of the visible window: it grows at once (a trace is never clipped for
 * long) and shrinks slowly, and only in steps of 1-2-5, so the labels do
 * not jitter from frame to frame.  Locked, it stays where it is.
 */
#ifndef CABLAB_CHART_H
#define CABLAB_CHART_H

#include <curses.h>

#include "snap.h"

typedef struct ChartCanvas {
    int w, h;               /* cells */
    int ascii;              /* 1 dot per cell, glyphs instead of braille */
    unsigned char *dots;    /* per cell: braille bits, or nonzero in ASCII */
    unsigned char *ink;     /* per cell: lane + 1 of the last dot, 0 for none */
} ChartCanvas;

typedef struct ChartScale {
    double envelope;        /* decaying peak of the traces */
    double half;            /* the axis runs from -half to +half */
    int locked;
} ChartScale;

/* Sets up the colour pairs of the lanes (when the terminal has colours). */
void chart_init_colors(void);
/* Curses attributes of lane i's trace, legend and table column. */
attr_t chart_lane_attr(int lane);
/* Lane i's glyph in ASCII mode. */
char chart_lane_glyph(int lane);

/* Resizes the canvas (cells); -1 when out of memory. */
int chart_canvas_resize(ChartCanvas *c, int w, int h, int ascii);
void chart_canvas_free(ChartCanvas *c);

/* The time span [*t0, *t1] the charts show: the last HIST_WINDOW seconds,
 * or the first ones while the history is shorter. */
void chart_window(const Hist *h, double *t0, double *t1);

/* Moves an auto scale after wall_dt seconds towards the peak of axis in
 * the window of snap's traces (enabled lanes only). */
void chart_scale_update(ChartScale *s, const Snap *snap, int axis, double wall_dt);

/* Draws the chart of axis into rows top..top+rows-1 of stdscr: a title
 * row, then the plot with its y labels.  Needs rows >= 3. */
void chart_draw(ChartCanvas *c, const ChartScale *s, const Snap *snap, int axis, const char *title, int top,
                int rows, int cols);

/* Columns taken by the y labels left of the plot (the time axis lines up). */
#define CHART_LABEL_W 8

/* Draws the time labels of the window under the plots on row y. */
void chart_draw_time_axis(const Hist *h, int y, int cols, int ascii);

#endif
