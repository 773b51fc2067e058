/*
 * merge.h -- the results of a sweep read back from its JSON lines, and the
 * statistics over the seeds of each grid point: the engine of `cablab merge`.
 *
 * Every line carries its grid (sweep_json), so the reader needs no other
 * input: the first line's grid becomes the Merge's, every later line must
 * come from the same grid (its id), and each variant is counted where it
 * was seen, so that merge_name_variants can name those missing or doubled.
 * The figures are the metrics with a reduction against passive
 * (metrics_fields).  Over the seeds of a point each is a mean with a 95 %
 * Student-t interval, and each pair of controllers other than passive is
 * compared on the same seeds (the interval of the paired differences),
 * which removes the road's variance that both share.
 *
 * Errors: the reading functions print one line "cablab merge: FILE:LINE:
 * what" on stderr (over the progress line, if there is one) and return -1; the Merge then holds what was read so far
 * and must still be freed.  Threads: a Merge belongs to one thread; the
 * functions keep no state of their own (merge_stat calls GSL's t quantile,
 * which is pure).
 */
#ifndef CABLAB_MERGE_H
#define CABLAB_MERGE_H

#include <stdio.h>

#include "jsonread.h"
#include "metrics.h"
#include "progress.h"
#include "sim.h"
#include "sweep.h"

/* Room for the figures: more than the metrics with a reduction. */
#define MERGE_MAX_FIGURES 32
/* The longest line read [bytes]: a `run --jsonl` line is some 8 kB with
 * five lanes, and a file that is no such thing (a binary, /dev/zero) is
 * refused after this much instead of filling memory. */
#define MERGE_MAX_LINE (1 << 20)
/* Room for a variant's name (sweep_name of a grid of long values). */
#define NAME_MAX_LEN 16384

typedef struct MergeFigure {
    const MetricsField *f;
} MergeFigure;

/* One variant of the grid as read. */
typedef struct MergeVariant {
    int seen;               /* lines that held it */
    int file, line;         /* where it was first read */
    int file2, line2;       /* and where again, if it was */
    int status;             /* the run's exit status */
    int has_run;
    int nctrl;
    char *ctrl[SIM_MAX_LANES];
    double *val, *red;      /* [ctrl * nfig + fig]; NAN where a line lacks it */
} MergeVariant;

typedef struct Merge {
    MergeFigure fig[MERGE_MAX_FIGURES];
    int nfig;
    Sweep grid;
    char id[17], *scenario;
    int grid_file, grid_line;   /* the line the grid was taken from */
    Jv sets;                /* the grid's fixed --sets, kept for the output */
    MergeVariant *var;      /* grid.size of them once the first line is read; NULL before */
    char **files;           /* the files' names, for messages (not owned) */
    int nfiles;
    Progress *progress;     /* counts the lines read, NULL: none (not owned) */
    long lines;             /* lines read from all the files */
} Merge;

/* A mean over seeds. */
typedef struct MergeStat {
    double mean, ci;        /* ci: half-width of the 95 % interval, NAN below 2 samples */
    int n;                  /* the finite samples it counts */
} MergeStat;

/* The figures of one point: per controller (value, reduction), per pair. */
typedef struct MergePoint {
    long first;                     /* its first usable variant, -1: none */
    int seeds, used;                /* variants of the point, those counted */
    int nctrl;
    const char *ctrl[SIM_MAX_LANES];  /* names owned by the Merge */
    MergeStat val[SIM_MAX_LANES][MERGE_MAX_FIGURES], red[SIM_MAX_LANES][MERGE_MAX_FIGURES];
    int npair, pa[SIM_MAX_LANES * SIM_MAX_LANES], pb[SIM_MAX_LANES * SIM_MAX_LANES];
    MergeStat diff[SIM_MAX_LANES * SIM_MAX_LANES][MERGE_MAX_FIGURES];
} MergePoint;

/* An empty Merge that will read the nfiles files named in files (kept, not
 * copied), with its figures from metrics_fields. */
void merge_init(Merge *m, char **files, int nfiles);

/* Frees what m holds; m may be anywhere between merge_init and the end. */
void merge_free(Merge *m);

/* Reads file fi of m->files ("-" is stdin) line by line; blank lines are
 * skipped, a line longer than MERGE_MAX_LINE or holding a NUL byte is
 * refused, naming the file and the line, after reading at most
 * MERGE_MAX_LINE bytes of it.  Returns 0, or -1 after a message. */
int merge_read_file(Merge *m, int fi);

/* Takes text, line ln of file fi: one `run --jsonl` line.  A variant seen
 * again is counted, not an error.  Returns 0, or -1 after a message. */
int merge_line(Merge *m, int fi, int ln, const char *text);

/* Names on stderr, in one line, the variants missing (doubled 0) or seen
 * more than once (doubled 1).  Returns how many there are.  Needs a grid
 * (m->var not NULL). */
long merge_name_variants(const Merge *m, int doubled);

/* 1 when variant vr holds a run that ended with status 0. */
int merge_usable(const MergeVariant *vr);

/* Mean and 95 % interval of the finite ones of x[0..n-1]. */
MergeStat merge_stat(const double *x, int n);

/* 1 when s's interval excludes 0. */
int merge_significant(MergeStat s);

/* The statistics of grid point p (0 <= p < sweep_npoints) over its usable
 * seeds into *ps (large: keep it on the heap).  The controllers are those
 * of the point's first usable variant; ps->first is -1 when none is. */
void merge_point_stats(const Merge *m, long p, MergePoint *ps);

/* 1 when the points lie along one axis of numbers, that axis in *axis:
 * a plot then places them at their values, else one after the other. */
int merge_numeric_axis(const Merge *m, int *axis);

/* Point p's value on that axis. */
double merge_point_x(const Merge *m, int axis, long p);

/* The controllers of the usable runs in order of first appearance (the
 * lanes' order, so that each keeps its colour of `run --plot`) into names
 * (room for SIM_MAX_LANES, owned by m).  Returns their number. */
int merge_controllers(const Merge *m, const char **names);

/* Draws the grid's figure into path (.png, .svg, .pdf; merge_plot.c): the
 * change of each controller's cab heave, pitch and roll RMS against
 * passive [%] at each point, bars the 95 % interval over seeds.  0, or -1
 * with the message in err (the file then does not exist). */
int merge_plot(const Merge *m, const char *path, char *err, size_t errlen);

#endif
