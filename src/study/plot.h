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
 * and their failure shows at plot_close.  plot_setting_label reads the
 * scenario's field tables: scenario_section's thread rule.
 *
 * The figures are laid out for a slide (below): panels at fixed fractions
 * of the figure, one legend outside them, units on every axis, titles that
 * say what ran, and no panel scaled onto round-off.
 */
#ifndef CABLAB_PLOT_H
#define CABLAB_PLOT_H

#include <stddef.h>

#include "metrics.h"
#include "sim.h"

typedef struct Plot Plot;

/* Every figure is drawn for a slide: PLOT_WIDTH x PLOT_HEIGHT pixels, 16:9,
 * and a PDF is PLOT_PX_PER_IN pixels to the inch (10 x 5.6 in) with text of
 * PLOT_FONT_PT points; the PNG and SVG keep the same proportion of text to
 * figure, so the three read alike. */
#define PLOT_WIDTH 1600
#define PLOT_HEIGHT 900
#define PLOT_PX_PER_IN 160
#define PLOT_FONT_PT 10

/* The environment variable that names a file to receive a copy of every
 * command and data block sent to gnuplot: the figure's script, to edit by
 * hand or for a test to read.  It is written as the figure is, and kept
 * whatever gnuplot makes of it. */
#define PLOT_SCRIPT_ENV "CABLAB_PLOT_SCRIPT"

/* 0 when path ends in .png, .svg or .pdf, else -1 with a message: checked
 * before a long computation rather than after it. */
int plot_check_path(const char *path, char *err, size_t errlen);

/* Starts gnuplot drawing a figure of width x height pixels (PDF: at
 * PLOT_PX_PER_IN) into path.  NULL with a message when gnuplot cannot be
 * started or a file cannot be opened. */
Plot *plot_open(const char *path, int width, int height, char *err, size_t errlen);

/* One gnuplot command (a line end is added), or a part of one (plot_text;
 * the command ends with the next plot_cmd). */
void plot_cmd(Plot *p, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
void plot_text(Plot *p, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* s as a gnuplot string literal: single-quoted, quotes doubled, so any
 * controller name is only text; a line end is a space.  Returns buf. */
const char *plot_quote(const char *s, char *buf, size_t buflen);
/* The same with each line end of s a line break of the text: two literals
 * joined, 'a'."\n".'b'.  For the figures' own titles. */
const char *plot_quote_lines(const char *s, char *buf, size_t buflen);

/* What ran, for a figure's title: name, then each --set override as given,
 * "5 cm bump at 15 m/s · road.speed=20".  Truncated to len.  Returns buf. */
const char *plot_title(char *buf, size_t len, const char *name, char *const *sets, int nsets);

/* A unit as a figure writes it: "m/s^2" as "m/s²".  Returns buf. */
const char *plot_unit(const char *unit, char *buf, size_t len);

/* A --set path as an axis title, with its unit from the scenario's field
 * tables: "road.speed [m/s]" (the path alone when it has none).  Returns
 * buf.  Reads the tables: the thread rule of scenario_section. */
const char *plot_setting_label(const char *path, char *buf, size_t len);

/* The name ("heave", "pitch", "roll") and unit of a cab axis
 * (METRICS_HEAVE...), from the metrics schema. */
const char *plot_axis_name(int axis);
const char *plot_axis_unit(int axis);

/* An inline data block $name: begin, rows of n numbers (non-finite ones
 * written as NaN, which gnuplot skips), end. */
void plot_block_begin(Plot *p, const char *name);
void plot_block_row(Plot *p, const double *v, int n);
void plot_block_end(Plot *p);

/* The one legend of a figure: a row under its title, outside every panel,
 * so it covers no data; entry i is titles[i] beside a line sample of
 * styles[i] ("lw 2 lc rgb '#0072b2'", what "with lines" takes).  It is an
 * empty plot of its own and leaves the settings so: the last plot of a
 * multiplot. */
void plot_legend(Plot *p, int n, const char *const *titles, const char *const *styles);

/* The next panel's frame, in fractions of the figure from its bottom left. */
void plot_frame(Plot *p, double x0, double x1, double y0, double y1);

/* A panel whose data never leave [-floor, floor], where floor is
 * PLOT_STILL or PLOT_STILL_REL of the largest span of its figure, shows
 * round-off, not motion: 1 when a panel of data in [lo, hi] is such. */
#define PLOT_STILL 1e-4          /* m/s^2, rad/s^2: a thousandth of what is felt (ISO 2631: 0.01 m/s^2 weighted) */
#define PLOT_STILL_REL 1e-6
int plot_still(double lo, double hi, double largest);

/* The y range and tics of the next panel: [lo, hi] with a margin and a few
 * tics clear of its edges, or, when plot_still, a fixed +-10 PLOT_STILL
 * about zero, the tic 0 alone and "no motion" written in the panel (the
 * label is the panel's: unset by the next plot_yrange).  Returns
 * plot_still. */
int plot_yrange(Plot *p, double lo, double hi, double largest);
#define PLOT_STILL_LABEL 99   /* the label's number: no other label of a panel takes it */

/* A step of 1, 2 or 5 times a power of ten that cuts span into about n. */
double plot_tic_step(double span, int n);

/* Phase in degrees made continuous along n frequencies: a step of more
 * than 180 degrees between neighbours is taken the short way round, across
 * NaN gaps too, so a figure shows no wrap-around lines. */
void plot_unwrap_deg(double *deg, size_t n);

/* Hands gnuplot (and the script) what was written so far: before a
 * process that drew ends with _exit. */
void plot_flush(Plot *p);

/* Stops gnuplot and leaves the file as it was: a figure whose data never
 * came (its run failed). */
void plot_abort(Plot *p);

/* Waits for gnuplot and commits the file.  0, or -1 with a message (gnuplot
 * failed, or the file could not be written); the file is then untouched. */
int plot_close(Plot *p, char *err, size_t errlen);

/* The colour of trace i as "#rrggbb": distinct, none of them grey, so a
 * figure's traces are told apart from its axes and grid (and counted by
 * the tests).  PLOT_REFERENCE is the grey of a reference drawn behind. */
const char *plot_colour(int i);
#define PLOT_REFERENCE "#c0c0c0"

/* A recorder of every lane's cab accelerations, one sample every `every`
 * steps from time `from` to time `to` (to <= from: the end), and of the cab
 * heave velocity: the time series the run figure, `cablab psd` and the
 * rule surface's operating points take, as the simulation produced them. */
typedef struct PlotTrace {
    int nlanes, every;
    long steps;
    double from, to;
    size_t n, cap;
    double *t;
    double *acc[SIM_MAX_LANES][3];   /* heave m/s^2, pitch and roll rad/s^2 */
    double *vel[SIM_MAX_LANES];      /* cab heave velocity, m/s */
} PlotTrace;
void plot_trace_init(PlotTrace *tr, int every, double from, double to);
/* The samples of a trace in a figure: more than its panel is wide in pixels
 * shows no more, fewer loses the shape of a 3 Hz oscillation over 30 s. */
#define PLOT_TRACE_POINTS 6000
/* A RunRow (run.h): ud is the PlotTrace.  -1 when out of memory. */
int plot_trace_row(void *ud, Sim *sim);
/* Room for n samples of nlanes lanes, filled by the caller (a file read
 * back): 0, or -1 when out of memory. */
int plot_trace_alloc(PlotTrace *tr, int nlanes, size_t n);
void plot_trace_free(PlotTrace *tr);

/* What the time-series figures show besides the data: the title (what
 * ran), the settle time (a dashed line; < 0: none) and the window of time
 * drawn (t0 >= t1: all of it). */
typedef struct PlotView {
    const char *title;
    double settle, t0, t1;
} PlotView;

/* The time series of tr as small multiples: one row per cab axis, one
 * column per lane (names[i] its name), each row on one scale, the passive
 * lane (if one is called so) in grey behind the others.  The whole figure
 * when bars is NULL, else the traces above and, below, grouped bars of the
 * RMS and ISO 2631 weighted RMS of each lane's result in bars[i].  Into p,
 * opened at PLOT_WIDTH x PLOT_HEIGHT by a process that may start gnuplot
 * and drawn by one that may not (a contained run, which inherits p): the
 * caller closes p. */
void plot_series_draw(Plot *p, const PlotTrace *tr, const char *const *names, const MetricsResult *bars,
                      const PlotView *v);

/* The run figure: plot_series_draw of sim's lanes, their names and
 * results, into p (the caller closes it); plot_run, into a file of its own,
 * returns 0 or -1 with a message. */
void plot_run_draw(Plot *p, Sim *sim, const PlotTrace *tr, const PlotView *v);
int plot_run(const char *path, Sim *sim, const PlotTrace *tr, const PlotView *v, char *err, size_t errlen);

/* The fuzzy PID's gain changes of one axis over its inputs (e, ec) on a
 * grid, and where a run put the inputs: three maps side by side, coloured
 * by the change on a scale symmetric about 0, each colour bar titled with
 * the output and its unit; the visited (e, ec) as dots, clamped to the
 * grid's ranges as the rules clamp them (the share beyond is written under
 * the maps), and the box of their RMS about 0.  The grid is uniform, e and
 * ec increasing from -range to +range; n > 1.  Into a file of its own: 0,
 * or -1 with a message (the file untouched). */
typedef struct PlotSurface {
    const char *title;
    int n;                         /* grid points per input */
    const double *e, *ec;          /* n each */
    const double *d[3];            /* n x n each, row i for e[i]: dKp, dKi, dKd */
    const char *unit[3];           /* of dKp, dKi, dKd */
    const char *e_label, *ec_label;   /* with their units */
    size_t nvisit;
    const double *ve, *vec;        /* visited inputs, nvisit each (may be 0) */
} PlotSurface;
int plot_surface(const char *path, const PlotSurface *s, char *err, size_t errlen);

#endif
