/*
 * plot.h -- figures drawn by gnuplot, driven through a pipe.
 *
 * cablab does not draw images itself: it starts gnuplot with the cairo
 * terminal that matches the file's extension (pngcairo, svg, pdfcairo),
 * hands it commands and inline data blocks, and lets it write the image to
 * an atomic output file (afile.h) on its stdout, so an interrupted or failed
 * plot never leaves half an image.  The numbers plotted are the callers':
 * each figure takes them from the same result its JSON is written from.
 *
 * Contract: a Plot owns its gnuplot process and its output file until
 * plot_close, which every plot_open must be paired with (on error too:
 * the file is then left untouched).  While a Plot is open SIGPIPE is
 * ignored process-wide (a gnuplot that died must not kill cablab), so one
 * thread draws at a time; the commands are written to gnuplot unchecked
 * and their failure shows at plot_close.
 */
#ifndef CABLAB_PLOT_H
#define CABLAB_PLOT_H

#include <stddef.h>

#include "sim.h"

typedef struct Plot Plot;

/* 0 when path ends in .png, .svg or .pdf, else -1 with a message: checked
 * before a long computation rather than after it. */
int plot_check_path(const char *path, char *err, size_t errlen);

/* Starts gnuplot drawing a figure of width x height pixels (PDF: at 100
 * pixels per inch) into path.  NULL with a message when gnuplot cannot be
 * started or the file cannot be opened. */
Plot *plot_open(const char *path, int width, int height, char *err, size_t errlen);

/* One gnuplot command (a line end is added), or a part of one (plot_text;
 * the command ends with the next plot_cmd). */
void plot_cmd(Plot *p, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
void plot_text(Plot *p, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* s as a gnuplot string literal: single-quoted, quotes doubled, so any
 * controller name is only text.  Returns buf. */
const char *plot_quote(const char *s, char *buf, size_t buflen);

/* An inline data block $name: begin, rows of n numbers (non-finite ones
 * written as NaN, which gnuplot skips), end. */
void plot_block_begin(Plot *p, const char *name);
void plot_block_row(Plot *p, const double *v, int n);
void plot_block_end(Plot *p);

/* Stops gnuplot and leaves the file as it was: a figure whose data never
 * came (its run failed). */
void plot_abort(Plot *p);

/* Waits for gnuplot and commits the file.  0, or -1 with a message (gnuplot
 * failed, or the file could not be written); the file is then untouched. */
int plot_close(Plot *p, char *err, size_t errlen);

/* The colour of trace i as "#rrggbb": distinct, none of them grey, so a
 * figure's traces are told apart from its axes and grid (and counted by
 * the tests). */
const char *plot_colour(int i);

/* Cab heave, pitch and roll acceleration of every lane of sim over time
 * (from `every` steps of the run, recorded by PlotTrace), then grouped bars
 * of the RMS and ISO 2631 weighted RMS of each lane's result.  0 or -1 with
 * a message. */
typedef struct PlotTrace PlotTrace;
int plot_run(const char *path, Sim *sim, const PlotTrace *tr, char *err, size_t errlen);

/* The same figure into p, opened by plot_open(path, PLOT_RUN_WIDTH,
 * PLOT_RUN_HEIGHT) by a process that may start gnuplot, and drawn by one
 * that may not (a contained run, which inherits p): the caller closes p. */
#define PLOT_RUN_WIDTH 1200
#define PLOT_RUN_HEIGHT 1500
void plot_run_draw(Plot *p, Sim *sim, const PlotTrace *tr);

/* A recorder of every lane's cab accelerations, one sample every `every`
 * steps from time `from` on: the time series the run figure and `cablab psd`
 * take, as the simulation produced them. */
struct PlotTrace {
    int nlanes, every;
    long steps;
    double from;
    size_t n, cap;
    double *t;
    double *acc[SIM_MAX_LANES][3];   /* heave m/s^2, pitch and roll rad/s^2 */
};
void plot_trace_init(PlotTrace *tr, int every, double from);
/* A RunRow (run.h): ud is the PlotTrace.  -1 when out of memory. */
int plot_trace_row(void *ud, Sim *sim);
void plot_trace_free(PlotTrace *tr);

#endif
