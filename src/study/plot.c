/*
 * plot.c -- the gnuplot driver and the figure of `cablab run --plot`.
 *
 * gnuplot is spawned (posix_spawnp, no shell) with a pipe on its stdin and
 * the atomic output file on its stdout; the image only replaces the target
 * when gnuplot exited cleanly.  Data go inline as datablocks ($name << EOD)
 * so that nothing else is written to disk.  Text is "noenhanced": a
 * controller called fuzzy_pid must not turn into a subscript.
 */
#include "plot.h"

#include <errno.h>
#include <math.h>
#include <signal.h>
#include <spawn.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "afile.h"

extern char **environ;

struct Plot {
    AFile af;
    FILE *in;            /* gnuplot's stdin */
    pid_t pid;
    struct sigaction old_pipe;
};

/* Distinct under colour-blindness first (Okabe-Ito), then Tableau; no greys. */
static const char *const palette[] = {
    "#0072b2", "#d55e00", "#009e73", "#cc79a7", "#e69f00",
    "#56b4e9", "#8c564b", "#9467bd", "#bcbd22", "#d62728",
};
#define NPALETTE (sizeof palette / sizeof palette[0])

const char *plot_colour(int i)
{
    return palette[(size_t)i % NPALETTE];
}

typedef struct Terminal {
    const char *ext, *fmt;   /* fmt takes width and height */
} Terminal;

/* pdfcairo sizes are in inches: 100 pixels to the inch keeps text the
 * same size relative to the figure as in the PNG. */
static const Terminal terminals[] = {
    { ".png", "set terminal pngcairo size %d,%d noenhanced font 'sans,10'" },
    { ".svg", "set terminal svg size %d,%d noenhanced font 'sans,10' background '#ffffff'" },
    { ".pdf", "set terminal pdfcairo size %d/100.,%d/100. noenhanced font 'sans,7'" },
};

static const Terminal *terminal_for(const char *path)
{
    size_t n = strlen(path);
    for (size_t i = 0; i < sizeof terminals / sizeof terminals[0]; i++) {
        size_t k = strlen(terminals[i].ext);
        if (n > k && strcasecmp(path + n - k, terminals[i].ext) == 0) return &terminals[i];
    }
    return NULL;
}

int plot_check_path(const char *path, char *err, size_t errlen)
{
    if (terminal_for(path)) return 0;
    snprintf(err, errlen, "--plot %s: the file name must end in .png, .svg or .pdf", path);
    return -1;
}

Plot *plot_open(const char *path, int width, int height, char *err, size_t errlen)
{
    const Terminal *term = terminal_for(path);
    if (!term) {
        plot_check_path(path, err, errlen);
        return NULL;
    }
    Plot *p = calloc(1, sizeof *p);
    int fds[2] = { -1, -1 };
    if (!p || pipe(fds)) {
        snprintf(err, errlen, "--plot: %s", strerror(errno));
        free(p);
        return NULL;
    }
    FILE *out = afile_open(&p->af, path, err, errlen);
    if (!out) goto fail;
    fflush(out);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_adddup2(&fa, fds[0], STDIN_FILENO);
    posix_spawn_file_actions_adddup2(&fa, fileno(out), STDOUT_FILENO);
    posix_spawn_file_actions_addclose(&fa, fds[1]);
    char *argv[] = { "gnuplot", NULL };
    int rc = posix_spawnp(&p->pid, "gnuplot", &fa, NULL, argv, environ);
    posix_spawn_file_actions_destroy(&fa);
    if (rc) {
        snprintf(err, errlen, "--plot: cannot start gnuplot (%s): install it (gnuplot-nox; ./setup.sh does)",
                 strerror(rc));
        afile_abort(&p->af);
        goto fail;
    }
    close(fds[0]);
    if (!(p->in = fdopen(fds[1], "w"))) {
        snprintf(err, errlen, "--plot: %s", strerror(errno));
        kill(p->pid, SIGTERM);
        waitpid(p->pid, NULL, 0);
        afile_abort(&p->af);
        close(fds[1]);
        free(p);
        return NULL;
    }
    /* gnuplot dying mid-figure must be an error message, not SIGPIPE */
    struct sigaction ign = { .sa_handler = SIG_IGN };
    sigaction(SIGPIPE, &ign, &p->old_pipe);
    plot_cmd(p, "set encoding utf8");
    plot_cmd(p, term->fmt, width, height);
    plot_cmd(p, "set grid lc rgb '#d0d0d0'");
    return p;
fail:
    close(fds[0]);
    close(fds[1]);
    free(p);
    return NULL;
}

void plot_text(Plot *p, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vfprintf(p->in, fmt, ap);
    va_end(ap);
}

void plot_cmd(Plot *p, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vfprintf(p->in, fmt, ap);
    va_end(ap);
    fputc('\n', p->in);
}

const char *plot_quote(const char *s, char *buf, size_t buflen)
{
    size_t k = 0;
    if (buflen < 3) return "''";
    buf[k++] = '\'';
    for (; *s && k + 3 < buflen; s++) {
        /* a line end would end the command: it becomes a space */
        char c = *s == '\n' || *s == '\r' ? ' ' : *s;
        if (c == '\'') buf[k++] = '\'';
        buf[k++] = c;
    }
    buf[k++] = '\'';
    buf[k] = 0;
    return buf;
}

void plot_block_begin(Plot *p, const char *name)
{
    fprintf(p->in, "$%s << EOD\n", name);
}

void plot_block_row(Plot *p, const double *v, int n)
{
    for (int i = 0; i < n; i++) {
        if (isfinite(v[i])) fprintf(p->in, i ? " %.7g" : "%.7g", v[i]);
        else fputs(i ? " NaN" : "NaN", p->in);
    }
    fputc('\n', p->in);
}

void plot_block_end(Plot *p)
{
    fputs("EOD\n", p->in);
}

int plot_close(Plot *p, char *err, size_t errlen)
{
    int status = 0, bad_pipe = fclose(p->in) != 0;
    while (waitpid(p->pid, &status, 0) < 0 && errno == EINTR) {}
    sigaction(SIGPIPE, &p->old_pipe, NULL);
    int rc = 0;
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || bad_pipe) {
        snprintf(err, errlen, "--plot %s: gnuplot failed (its message is above)", p->af.name);
        afile_abort(&p->af);
        rc = -1;
    } else if (afile_commit(&p->af, err, errlen)) {
        rc = -1;
    }
    free(p);
    return rc;
}

void plot_abort(Plot *p)
{
    fclose(p->in);
    kill(p->pid, SIGTERM);
    while (waitpid(p->pid, NULL, 0) < 0 && errno == EINTR) {}
    sigaction(SIGPIPE, &p->old_pipe, NULL);
    afile_abort(&p->af);
    free(p);
}

void plot_trace_init(PlotTrace *tr, int every, double from)
{
    memset(tr, 0, sizeof *tr);
    tr->every = every > 0 ? every : 1;
    tr->from = from;
}

void plot_trace_free(PlotTrace *tr)
{
    free(tr->t);
    for (int i = 0; i < SIM_MAX_LANES; i++)
        for (int a = 0; a < 3; a++) free(tr->acc[i][a]);
    memset(tr, 0, sizeof *tr);
}

static int trace_grow(PlotTrace *tr)
{
    size_t cap = tr->cap ? 2 * tr->cap : 4096;
    double *t = realloc(tr->t, cap * sizeof *t);
    if (!t) return -1;
    tr->t = t;
    for (int i = 0; i < tr->nlanes; i++)
        for (int a = 0; a < 3; a++) {
            double *v = realloc(tr->acc[i][a], cap * sizeof *v);
            if (!v) return -1;
            tr->acc[i][a] = v;
        }
    tr->cap = cap;
    return 0;
}

int plot_trace_row(void *ud, Sim *sim)
{
    PlotTrace *tr = ud;
    /* a sample is on the settle boundary when within half a step of it,
     * as metrics_add counts it */
    if (sim_time(sim) < tr->from - 0.5 * sim_scenario(sim)->dt || tr->steps++ % tr->every) return 0;
    if (!tr->nlanes) tr->nlanes = sim_nlanes(sim);
    if (tr->n == tr->cap && trace_grow(tr)) return -1;
    tr->t[tr->n] = sim_time(sim);
    for (int i = 0; i < tr->nlanes; i++) {
        const Lane *l = sim_lane(sim, i);
        for (int a = 0; a < 3; a++) tr->acc[i][a][tr->n] = l->xdot[NQ + Q_ZC + a];
    }
    tr->n++;
    return 0;
}

/* The axes in the order of the cab rows of the state (Q_ZC, Q_THC, Q_PHC). */
static const char *const axis_title[3] = {
    "cab heave acceleration [m/s²]", "cab pitch acceleration [rad/s²]", "cab roll acceleration [rad/s²]",
};

/* 1 when f is a bar of the run figure: an RMS, or an ISO 2631 weighted RMS
 * (the iso2631 rows in an RMS unit; VDV and crest factor are other
 * quantities). */
static int is_bar(const MetricsField *f)
{
    if (!f->group) return 0;
    if (strcmp(f->group, "rms") == 0) return 1;
    if (strcmp(f->group, "iso2631") != 0) return 0;
    for (const MetricsField *g = metrics_fields; g->key; g++)
        if (g->group && strcmp(g->group, "rms") == 0 && strcmp(g->unit, f->unit) == 0) return 1;
    return 0;
}

int plot_run(const char *path, Sim *sim, const PlotTrace *tr, char *err, size_t errlen)
{
    Plot *p = plot_open(path, PLOT_RUN_WIDTH, PLOT_RUN_HEIGHT, err, errlen);
    if (!p) return -1;
    plot_run_draw(p, sim, tr);
    return plot_close(p, err, errlen);
}

void plot_run_draw(Plot *p, Sim *sim, const PlotTrace *tr)
{
    const double top = 0.97, trace_h = 0.21, bars_h = 0.34;   /* of the figure */
    const Scenario *s = sim_scenario(sim);
    char q[2 * SCENARIO_CTRL_NAME + 8], q2[2 * sizeof s->name + 8];
    int nl = sim_nlanes(sim);

    plot_block_begin(p, "trace");
    for (size_t k = 0; k < tr->n; k++) {
        double row[1 + 3 * SIM_MAX_LANES];
        row[0] = tr->t[k];
        for (int i = 0; i < tr->nlanes; i++)
            for (int a = 0; a < 3; a++) row[1 + 3 * i + a] = tr->acc[i][a][k];
        plot_block_row(p, row, 1 + 3 * tr->nlanes);
    }
    plot_block_end(p);

    /* bars: one row per figure, one column per lane, from each lane's result */
    MetricsResult r[SIM_MAX_LANES];
    for (int i = 0; i < nl; i++) metrics_result(&sim_lane(sim, i)->metrics, &r[i]);
    plot_block_begin(p, "bars");
    for (const MetricsField *f = metrics_fields; f->key; f++) {
        if (!is_bar(f)) continue;
        plot_text(p, "\"%s %s\"", strcmp(f->group, "rms") == 0 ? "rms" : "weighted", f->key);
        for (int i = 0; i < nl; i++) plot_text(p, " %.7g", metrics_value(f, &r[i]));
        plot_cmd(p, "%s", "");
    }
    plot_block_end(p);

    plot_cmd(p, "set multiplot title %s", plot_quote(s->name, q2, sizeof q2));
    plot_cmd(p, "set tmargin 1.5; set bmargin 3.5");
    plot_cmd(p, "set key outside right top vertical");
    plot_cmd(p, "set lmargin 12; set rmargin 18");
    for (int a = 0; a < 3; a++) {
        plot_cmd(p, "set origin 0,%g; set size 1,%g", top - (a + 1) * trace_h, trace_h);
        plot_cmd(p, "set ylabel %s", plot_quote(axis_title[a], q, sizeof q));
        plot_cmd(p, "set xlabel 'time [s]'");
        plot_cmd(p, "set arrow 1 from first %g, graph 0 to first %g, graph 1 nohead dt 2 lc rgb '#808080'",
                 s->settle, s->settle);
        plot_text(p, "plot ");
        for (int i = 0; i < tr->nlanes; i++)
            plot_text(p, "%s$trace using 1:%d with lines lw 1 lc rgb '%s' title %s", i ? ", " : "",
                    2 + 3 * i + a, plot_colour(i),
                    a ? "''" : plot_quote(sim_lane(sim, i)->ctrl->name, q, sizeof q));
        plot_cmd(p, "%s", "");
    }
    plot_cmd(p, "unset arrow 1");
    plot_cmd(p, "set origin 0,0; set size 1,%g", bars_h);
    plot_cmd(p, "set title 'RMS and ISO 2631 weighted RMS (Wk heave, We pitch and roll), after %g s settling'",
             s->settle);
    plot_cmd(p, "set ylabel 'm/s² (heave), rad/s² (pitch, roll)'; unset xlabel");
    plot_cmd(p, "set style data histograms; set style histogram clustered gap 1");
    plot_cmd(p, "set style fill solid 0.85 border -1; set boxwidth 0.9; set yrange [0:*]");
    plot_cmd(p, "set xtics scale 0");
    plot_text(p, "plot ");
    for (int i = 0; i < nl; i++)
        plot_text(p, "%s$bars using %d%s lc rgb '%s' title %s", i ? ", " : "", 2 + i, i ? "" : ":xtic(1)",
                plot_colour(i), plot_quote(sim_lane(sim, i)->ctrl->name, q, sizeof q));
    plot_cmd(p, "%s", "");
    plot_cmd(p, "unset multiplot");
    fflush(p->in);   /* it may be the contained process that draws, and ends with _exit */
}
