/*
 * cmd_plot.c -- `cablab plot FILE.csv`: the figure of a time series cablab
 * wrote, the TUI's export (key e) or `run --csv`.
 *
 * Both files name a controller's cab accelerations NAME_heave, NAME_pitch
 * and NAME_roll beside a time column t, so a controller is found by those
 * three columns whatever else the file holds (road inputs, damper forces, a
 * units row); an empty cell is a lane that was off and draws nothing.  The
 * figure is run --plot's traces (plot_series_draw), without the RMS bars,
 * which need the settle time and the weighting a CSV does not carry.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "cli.h"
#include "csv.h"
#include "plot.h"

static const char usage[] =
    "usage: cablab plot FILE.csv [--out FIG] [--window T0:T1]\n"
    "\n"
    "Draws the cab heave, pitch and roll acceleration of every controller in a\n"
    "CSV cablab wrote (the TUI's export, key e, or run --csv): one panel per\n"
    "controller and axis, each axis on one scale.  The controllers are the\n"
    "columns NAME_heave, NAME_pitch and NAME_roll beside the time column t.\n"
    "\n"
    "  --out FIG       the figure: .png, .svg or .pdf (default FILE with .png\n"
    "                  for .csv), 16:9, written atomically; gnuplot draws it\n"
    "  --window T0:T1  from T0 to T1 seconds only\n"
    "  -h, --help      this text\n"
    "\n"
    "exit status: 0 ok, 2 bad input (the file, its columns, the window, no gnuplot).\n";

/* The axes' column suffixes, in the order of the figure's rows. */
static const char *const suffix[3] = { "_heave", "_pitch", "_roll" };

typedef struct PlotArgs {
    const char *csv, *out;
    double window[2];   /* equal: the whole file */
} PlotArgs;

static int window_opt(const char *cmd, const CliOpt *opt, char *const *vals, void *at)
{
    PlotArgs *a = at;
    (void)opt;
    return cli_window(cmd, "--window", vals[0], &a->window[0], &a->window[1]);
}

static const CliOpt options[] = {
    { "file", CLI_STR, .off = offsetof(PlotArgs, csv) },
    { "--out", CLI_STR, .off = offsetof(PlotArgs, out) },
    { "--window", CLI_CALL, .call = window_opt },
    { .kind = CLI_END },
};

/* The column named name, or -1. */
static int column(const CsvTable *t, const char *name)
{
    for (int i = 0; i < t->ncol; i++)
        if (strcmp(t->name[i], name) == 0) return i;
    return -1;
}

/* The controllers of t: col[l][a] is lane l's column of axis a and
 * names[l] its name.  Returns how many. */
static int find_lanes(const CsvTable *t, int col[][3], char names[][CSV_MAX_NAME])
{
    int nl = 0;
    size_t k = strlen(suffix[0]);
    for (int i = 0; i < t->ncol && nl < SIM_MAX_LANES; i++) {
        size_t n = strlen(t->name[i]);
        if (n <= k || strcmp(t->name[i] + n - k, suffix[0]) != 0) continue;
        snprintf(names[nl], CSV_MAX_NAME, "%.*s", (int)(n - k), t->name[i]);
        int ok = 1;
        for (int a = 0; a < 3 && ok; a++) {
            char want[2 * CSV_MAX_NAME];
            snprintf(want, sizeof want, "%s%s", names[nl], suffix[a]);
            ok = (col[nl][a] = column(t, want)) >= 0;
        }
        nl += ok;
    }
    return nl;
}

/* FILE.csv -> FILE.png; anything else gets .png appended. */
static void default_out(const char *csv, char *buf, size_t len)
{
    size_t n = strlen(csv);
    int ext = n > 4 && strcasecmp(csv + n - 4, ".csv") == 0;
    snprintf(buf, len, "%.*s.png", (int)(ext ? n - 4 : n), csv);
}

int cmd_plot(int argc, char **argv)
{
    PlotArgs a = { .csv = NULL };
    char err[512], out[4096], title[CSV_MAX_NAME * 2 + 64];
    int rc = cli_parse("plot", usage, options, argc, argv, &a);
    if (rc) return rc == CLI_HELPED ? EXIT_OK : rc;
    if (!a.csv) return cli_fail("plot", "which file? e.g. cablab plot cablab-export.csv");
    if (!a.out) default_out(a.csv, out, sizeof out);
    else snprintf(out, sizeof out, "%s", a.out);
    if (plot_check_path(out, err, sizeof err)) return cli_fail("plot", "%s", err);
    if (cli_same_file(out, a.csv)) return cli_fail("plot", "--out %s is the input file", out);

    FILE *f = fopen(a.csv, "r");
    if (!f) return cli_fail("plot", "%s: %s", a.csv, strerror(errno));
    CsvTable t;
    rc = csv_read_table(f, &t, err, sizeof err);
    fclose(f);
    if (rc) return cli_fail("plot", "%s:%s", a.csv, err);

    int col[SIM_MAX_LANES][3], nl = 0;
    char names[SIM_MAX_LANES][CSV_MAX_NAME];
    const char *name_of[SIM_MAX_LANES];
    PlotTrace tr;
    plot_trace_init(&tr, 1, 0, 0);
    rc = EXIT_INPUT;
    if (t.tcol < 0) {
        fprintf(stderr, "cablab plot: %s: no time column (t, time or time_s)\n", a.csv);
        goto done;
    }
    if (!(nl = find_lanes(&t, col, names))) {
        fprintf(stderr, "cablab plot: %s: no controller's columns NAME_heave, NAME_pitch and NAME_roll: "
                        "not a cablab export or run --csv\n", a.csv);
        goto done;
    }
    /* the rows in the window, one in `every` of them, as run --plot keeps them */
    const double *w = a.window;
    size_t first = 0, last = t.n;
    while (w[1] > w[0] && first < t.n && t.v[first * t.ncol + t.tcol] < w[0]) first++;
    while (w[1] > w[0] && last > first && t.v[(last - 1) * t.ncol + t.tcol] > w[1]) last--;
    if (last == first) {
        fprintf(stderr, "cablab plot: --window %g:%g: %s holds no row in it (%g to %g s)\n", w[0], w[1], a.csv,
                t.v[t.tcol], t.v[(t.n - 1) * t.ncol + t.tcol]);
        goto done;
    }
    size_t every = (last - first + PLOT_TRACE_POINTS - 1) / PLOT_TRACE_POINTS;
    if (plot_trace_alloc(&tr, nl, (last - first + every - 1) / every)) {
        fprintf(stderr, "cablab plot: out of memory\n");
        goto done;
    }
    for (size_t r = first; r < last; r += every, tr.n++) {
        const double *row = t.v + r * t.ncol;
        tr.t[tr.n] = row[t.tcol];
        for (int l = 0; l < nl; l++)
            for (int ax = 0; ax < 3; ax++) tr.acc[l][ax][tr.n] = row[col[l][ax]];
    }
    for (int l = 0; l < nl; l++) name_of[l] = names[l];
    const char *base = strrchr(a.csv, '/');
    snprintf(title, sizeof title, "Cab accelerations in %s", base ? base + 1 : a.csv);
    PlotView v = { title, -1, w[0], w[1] };
    Plot *p = plot_open(out, PLOT_WIDTH, PLOT_HEIGHT, err, sizeof err);
    if (!p || (plot_series_draw(p, &tr, name_of, NULL, &v), plot_close(p, err, sizeof err))) {
        fprintf(stderr, "cablab plot: %s\n", err);
        goto done;
    }
    rc = EXIT_OK;
done:
    plot_trace_free(&tr);
    csv_table_free(&t);
    return rc;
}
