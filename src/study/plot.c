/*
 * plot.c -- the gnuplot driver, and the figures more than one command draws:
 * the time series (run --plot, bound --plot, cablab plot) and the fuzzy
 * rule surface (lab 5).
 *
 * gnuplot is spawned (posix_spawnp, no shell) with a pipe on its stdin and
 * the atomic output file on its stdout; the image only replaces the target
 * when gnuplot exited cleanly.  Data go inline as datablocks ($name << EOD)
 * so that nothing else is written to disk (but the script, when asked for).
 * Text is "noenhanced": a controller called fuzzy_pid must not turn into a
 * subscript.  Panels are placed at fixed fractions of the figure rather than
 * by gnuplot's layout, so a row of small multiples shares its scale and its
 * edges, and the one legend sits outside every panel.
 */
#include "plot.h"

#include <assert.h>
#include <ctype.h>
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
#include "scenario.h"

extern char **environ;

struct Plot {
    AFile af;
    FILE *in;            /* gnuplot's stdin */
    FILE *script;        /* PLOT_SCRIPT_ENV's copy, or NULL */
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
    const char *ext, *fmt;   /* fmt takes width, height and the font size */
} Terminal;

/* The cairo terminals set text in points of 1/72 inch of a figure whose
 * pixels they take for 1/72 inch too; pdfcairo sizes are in inches.  The
 * PNG's and SVG's font is the PDF's scaled by PLOT_PX_PER_IN / 72. */
static const Terminal terminals[] = {
    { ".png", "set terminal pngcairo size %g,%g noenhanced font 'sans,%.3g'" },
    { ".svg", "set terminal svg size %g,%g noenhanced font 'sans,%.3g' background '#ffffff'" },
    { ".pdf", "set terminal pdfcairo size %gin,%gin noenhanced font 'sans,%.3g'" },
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
    const char *script = getenv(PLOT_SCRIPT_ENV);
    if (script && *script && !(p->script = fopen(script, "w")))
        fprintf(stderr, "cablab: %s=%s: %s (the figure is drawn without it)\n", PLOT_SCRIPT_ENV, script,
                strerror(errno));
    int pdf = strcmp(term->ext, ".pdf") == 0;
    double scale = pdf ? 1.0 / PLOT_PX_PER_IN : 1, font = PLOT_FONT_PT * (pdf ? 1 : PLOT_PX_PER_IN / 72.0);
    plot_cmd(p, "set encoding utf8");
    plot_cmd(p, term->fmt, width * scale, height * scale, font);
    plot_cmd(p, "set grid lc rgb '#d8d8d8'");
    /* a contained run draws in a child: nothing may sit in the buffers twice */
    fflush(p->in);
    if (p->script) fflush(p->script);
    return p;
fail:
    close(fds[0]);
    close(fds[1]);
    free(p);
    return NULL;
}

/* Everything gnuplot is sent goes through here, and to the script. */
static void put(Plot *p, const char *fmt, va_list ap)
{
    va_list copy;
    va_copy(copy, ap);
    vfprintf(p->in, fmt, ap);
    if (p->script) vfprintf(p->script, fmt, copy);
    va_end(copy);
}

void plot_text(Plot *p, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    put(p, fmt, ap);
    va_end(ap);
}

void plot_cmd(Plot *p, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    put(p, fmt, ap);
    va_end(ap);
    plot_text(p, "\n");
}

/* s as one gnuplot string; a line end is a space, or with breaks a line
 * break of the text. */
static const char *quote(const char *s, char *buf, size_t buflen, int breaks)
{
    static const char line_end[] = "'.\"\\n\".'";   /* a line break joined in: '...'."\n".'...' */
    size_t k = 0, n = sizeof line_end - 1;
    if (buflen < 3) return "''";
    buf[k++] = '\'';
    for (; *s && k + 3 + (breaks ? n : 0) < buflen; s++) {
        if (*s == '\n' && breaks) {
            memcpy(buf + k, line_end, n);
            k += n;
            continue;
        }
        /* a line end would end the command */
        char c = *s == '\n' || *s == '\r' ? ' ' : *s;
        if (c == '\'') buf[k++] = '\'';
        buf[k++] = c;
    }
    buf[k++] = '\'';
    buf[k] = 0;
    return buf;
}

const char *plot_quote(const char *s, char *buf, size_t buflen) { return quote(s, buf, buflen, 0); }

const char *plot_quote_lines(const char *s, char *buf, size_t buflen) { return quote(s, buf, buflen, 1); }

void plot_block_begin(Plot *p, const char *name)
{
    plot_cmd(p, "$%s << EOD", name);
}

void plot_block_row(Plot *p, const double *v, int n)
{
    for (int i = 0; i < n; i++) {
        if (isfinite(v[i])) plot_text(p, i ? " %.7g" : "%.7g", v[i]);
        else plot_text(p, i ? " NaN" : "NaN");
    }
    plot_text(p, "\n");
}

void plot_block_end(Plot *p)
{
    plot_cmd(p, "EOD");
}

/* The script is a copy for reading: its write errors are not the figure's. */
static void close_script(Plot *p)
{
    if (p->script) fclose(p->script);
    p->script = NULL;
}

int plot_close(Plot *p, char *err, size_t errlen)
{
    close_script(p);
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
    close_script(p);
    fclose(p->in);
    kill(p->pid, SIGTERM);
    while (waitpid(p->pid, NULL, 0) < 0 && errno == EINTR) {}
    sigaction(SIGPIPE, &p->old_pipe, NULL);
    afile_abort(&p->af);
    free(p);
}

const char *plot_title(char *buf, size_t len, const char *name, char *const *sets, int nsets)
{
    assert(len > 0);
    size_t k = (size_t)snprintf(buf, len, "%s", name);
    for (int i = 0; i < nsets && k < len; i++) k += (size_t)snprintf(buf + k, len - k, " · %s", sets[i]);
    return buf;
}

const char *plot_unit(const char *unit, char *buf, size_t len)
{
    static const struct { const char *ascii, *shown; } powers[] = { { "^2", "²" }, { "^3", "³" } };
    size_t k = 0;
    assert(len > 0);
    while (*unit && k + 4 < len) {
        size_t i = 0;
        while (i < sizeof powers / sizeof powers[0] && strncmp(unit, powers[i].ascii, 2) != 0) i++;
        if (i < sizeof powers / sizeof powers[0] && !isdigit((unsigned char)unit[2])) {
            k += (size_t)snprintf(buf + k, len - k, "%s", powers[i].shown);
            unit += 2;
        } else {
            buf[k++] = *unit++;
        }
    }
    buf[k] = 0;
    return buf;
}

const char *plot_setting_label(const char *path, char *buf, size_t len)
{
    const char *dot = strrchr(path, '.');
    char section[64] = "";
    if (dot && (size_t)(dot - path) < sizeof section) memcpy(section, path, (size_t)(dot - path)), section[dot - path] = 0;
    const ScenarioSection *sec = scenario_section(section);
    const Field *f = sec ? field_find(sec->fields, dot ? dot + 1 : path) : NULL;
    char unit[32];
    if (f && f->unit && *f->unit) snprintf(buf, len, "%s [%s]", path, plot_unit(f->unit, unit, sizeof unit));
    else snprintf(buf, len, "%s", path);
    return buf;
}

/* The axis keys of the metrics schema, in the order of METRICS_HEAVE... */
static const char *const axis_key[METRICS_NAXES] = { "heave", "pitch", "roll" };

const char *plot_axis_unit(int axis)
{
    assert(axis >= 0 && axis < METRICS_NAXES);
    for (const MetricsField *f = metrics_fields; f->key; f++)
        if (f->group && strcmp(f->group, "rms") == 0 && strcmp(f->key, axis_key[axis]) == 0) return f->unit;
    return "";
}

/* Of the figure's width, what a character of its text takes at most, near
 * enough (DejaVu Sans, gnuplot's sans, takes 0.64 em for a digit), and a
 * legend's line sample. */
#define CHAR_WIDTH (0.68 * PLOT_FONT_PT * PLOT_PX_PER_IN / 72.0 / PLOT_WIDTH)
#define SAMPLE_WIDTH 0.03
/* The labels and arrows of the legend: numbers no panel uses. */
#define LEGEND_ID 300

/* Characters of UTF-8 text: its bytes but the continuation bytes. */
static size_t text_chars(const char *s)
{
    size_t n = 0;
    for (; *s; s++) n += ((unsigned char)*s & 0xc0) != 0x80;
    return n;
}

void plot_legend(Plot *p, int n, const char *const *titles, const char *const *styles)
{
    char q[2 * SCENARIO_CTRL_NAME + 8];
    const double y = 0.905, gap = 0.04;
    /* placed entry by entry: gnuplot's own key wraps to the width of a panel */
    double width = 0;
    for (int i = 0; i < n; i++) width += SAMPLE_WIDTH + (text_chars(titles[i]) + 1) * CHAR_WIDTH + (i ? gap : 0);
    double x = 0.5 - width / 2;
    plot_frame(p, 0.02, 0.98, 0.885, 0.925);
    plot_cmd(p, "unset border; unset tics; unset grid; unset title; unset xlabel; unset ylabel; unset label;"
                " unset arrow; unset logscale; unset colorbox; unset key; unset xzeroaxis; unset yzeroaxis;"
                " set xrange [0:1]; set yrange [0:1]");
    for (int i = 0; i < n; i++) {
        plot_cmd(p, "set arrow %d from screen %g, screen %g to screen %g, screen %g nohead %s", LEGEND_ID + i, x, y,
                 x + SAMPLE_WIDTH, y, styles[i]);
        plot_cmd(p, "set label %d %s at screen %g, screen %g left", LEGEND_ID + i,
                 plot_quote(titles[i], q, sizeof q), x + SAMPLE_WIDTH + CHAR_WIDTH, y);
        x += SAMPLE_WIDTH + (text_chars(titles[i]) + 1) * CHAR_WIDTH + gap;
    }
    plot_cmd(p, "plot NaN notitle lc rgb '#ffffff'");
}

void plot_frame(Plot *p, double x0, double x1, double y0, double y1)
{
    plot_cmd(p, "set lmargin at screen %g; set rmargin at screen %g; set bmargin at screen %g;"
                " set tmargin at screen %g", x0, x1, y0, y1);
}

int plot_still(double lo, double hi, double largest)
{
    double m = fmax(fabs(lo), fabs(hi));
    return !(m >= PLOT_STILL) || m < PLOT_STILL_REL * largest;
}

/* Tick labels a small panel has room for, along x and y */
#define PANEL_XTICS 3
#define PANEL_YTICS 3

/* A step of 1, 2 or 5 times a power of ten that cuts span into about n. */
static double tic_step(double span, int n)
{
    double raw = span / n, mag = pow(10, floor(log10(raw))), f = raw / mag;
    return (f < 1.5 ? 1 : f < 3 ? 2 : f < 7 ? 5 : 10) * mag;
}

/* The label plot_yrange writes "no motion" with: a number no caller's
 * labels reach. */
#define STILL_LABEL 99
/* The fixed half-range of a still panel, in PLOT_STILL */
#define STILL_RANGE 10

int plot_yrange(Plot *p, double lo, double hi, double largest)
{
    if (plot_still(lo, hi, largest)) {
        plot_cmd(p, "set yrange [%g:%g]; set ytics (0)", -STILL_RANGE * PLOT_STILL, STILL_RANGE * PLOT_STILL);
        plot_cmd(p, "set label %d 'no motion' at graph 0.5, graph 0.5 center front tc rgb '#505050'", STILL_LABEL);
        return 1;
    }
    /* a constant is drawn a tenth of its value from the edges */
    double pad = hi - lo > 1e-9 * fmax(fabs(lo), fabs(hi)) ? 0.06 * (hi - lo) : 0.1 * fmax(fabs(lo), fabs(hi));
    double y0 = lo - pad, y1 = hi + pad, step = tic_step(y1 - y0, PANEL_YTICS);
    /* no number at the panel's edges, where it would meet the next panel's */
    plot_cmd(p, "set yrange [%.7g:%.7g]; set ytics %.7g, %.7g, %.7g", y0, y1, ceil((y0 + 0.2 * step) / step) * step,
             step, y1 - 0.2 * step);
    plot_cmd(p, "unset label %d", STILL_LABEL);
    return 0;
}

void plot_unwrap_deg(double *deg, size_t n)
{
    double off = 0, prev = NAN;
    for (size_t k = 0; k < n; k++) {
        if (!isfinite(deg[k])) continue;
        double x = deg[k] + off;
        if (isfinite(prev)) {
            double turns = round((x - prev) / 360);
            off -= 360 * turns;
            x -= 360 * turns;
        }
        deg[k] = prev = x;
    }
}

void plot_trace_init(PlotTrace *tr, int every, double from, double to)
{
    memset(tr, 0, sizeof *tr);
    tr->every = every > 0 ? every : 1;
    tr->from = from;
    tr->to = to;
}

void plot_trace_free(PlotTrace *tr)
{
    free(tr->t);
    for (int i = 0; i < SIM_MAX_LANES; i++) {
        for (int a = 0; a < 3; a++) free(tr->acc[i][a]);
        free(tr->vel[i]);
    }
    memset(tr, 0, sizeof *tr);
}

static int trace_grow(PlotTrace *tr, size_t cap)
{
    double *t = realloc(tr->t, cap * sizeof *t);
    if (!t) return -1;
    tr->t = t;
    for (int i = 0; i < tr->nlanes; i++)
        for (int a = 0; a < 4; a++) {
            double **v = a < 3 ? &tr->acc[i][a] : &tr->vel[i];
            double *nv = realloc(*v, cap * sizeof *nv);
            if (!nv) return -1;
            *v = nv;
        }
    tr->cap = cap;
    return 0;
}

int plot_trace_alloc(PlotTrace *tr, int nlanes, size_t n)
{
    assert(nlanes > 0 && nlanes <= SIM_MAX_LANES && tr->cap == 0);
    tr->nlanes = nlanes;
    return trace_grow(tr, n ? n : 1);
}

int plot_trace_row(void *ud, Sim *sim)
{
    PlotTrace *tr = ud;
    /* a sample is on the settle boundary when within half a step of it,
     * as metrics_add counts it */
    double t = sim_time(sim), half = 0.5 * sim_scenario(sim)->dt;
    if (t < tr->from - half || (tr->to > tr->from && t > tr->to + half) || tr->steps++ % tr->every) return 0;
    if (!tr->nlanes) tr->nlanes = sim_nlanes(sim);
    if (tr->n == tr->cap && trace_grow(tr, tr->cap ? 2 * tr->cap : 4096)) return -1;
    tr->t[tr->n] = t;
    for (int i = 0; i < tr->nlanes; i++) {
        const Lane *l = sim_lane(sim, i);
        for (int a = 0; a < 3; a++) tr->acc[i][a][tr->n] = l->xdot[NQ + Q_ZC + a];
        tr->vel[i][tr->n] = l->x[NQ + Q_ZC];
    }
    tr->n++;
    return 0;
}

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

/* Where the parts of a time-series figure sit, in fractions of it: the
 * title and the legend above TRACES_TOP, the traces' left edge leaves room
 * for a two-line axis title and its tick labels. */
#define TRACES_TOP 0.87
#define TRACES_LEFT 0.115
#define TRACES_RIGHT 0.985
#define TRACES_BOTTOM_ALONE 0.12   /* with no bars: room for the time axis */
#define TRACES_BOTTOM_BARS 0.40
#define BARS_TOP 0.27
#define BARS_BOTTOM 0.10
#define PANEL_GAP 0.012
/* The lane drawn grey behind the others, for comparison: passive. */
static int reference_lane(const PlotTrace *tr, const char *const *names)
{
    for (int i = 0; i < tr->nlanes; i++)
        if (strcmp(names[i], "passive") == 0) return i;
    return -1;
}

static void draw_traces(Plot *p, const PlotTrace *tr, const char *const *names, const PlotView *v, double bottom)
{
    char q[2 * SCENARIO_CTRL_NAME + 8], unit[32];
    int nl = tr->nlanes, ref = reference_lane(tr, names);
    double t0 = v->t1 > v->t0 ? v->t0 : tr->n ? tr->t[0] : 0;
    double t1 = v->t1 > v->t0 ? v->t1 : tr->n ? tr->t[tr->n - 1] : 1;
    if (!(t1 > t0)) t1 = t0 + 1;

    plot_block_begin(p, "trace");
    for (size_t k = 0; k < tr->n; k++) {
        double row[1 + 3 * SIM_MAX_LANES];
        row[0] = tr->t[k];
        for (int i = 0; i < nl; i++)
            for (int a = 0; a < 3; a++) row[1 + 3 * i + a] = tr->acc[i][a][k];
        plot_block_row(p, row, 1 + 3 * nl);
    }
    plot_block_end(p);

    /* one scale per row: every lane's extremes, and the figure's largest */
    double lo[3], hi[3], largest = 0;
    for (int a = 0; a < 3; a++) {
        lo[a] = INFINITY, hi[a] = -INFINITY;
        for (int i = 0; i < nl; i++)
            for (size_t k = 0; k < tr->n; k++)
                if (tr->t[k] >= t0 && tr->t[k] <= t1 && isfinite(tr->acc[i][a][k]))
                    lo[a] = fmin(lo[a], tr->acc[i][a][k]), hi[a] = fmax(hi[a], tr->acc[i][a][k]);
        if (lo[a] <= hi[a]) largest = fmax(largest, fmax(fabs(lo[a]), fabs(hi[a])));
    }

    double w = (TRACES_RIGHT - TRACES_LEFT + PANEL_GAP) / nl, h = (TRACES_TOP - bottom) / 3;
    /* no label at a panel's right edge, where it would meet the next one's first */
    double xstep = tic_step(t1 - t0, PANEL_XTICS);
    plot_cmd(p, "unset key; set xrange [%.7g:%.7g]; set xtics %.7g, %.7g, %.7g; set format y '%%g'", t0, t1,
             ceil(t0 / xstep - 1e-9) * xstep, xstep, t1 - 0.3 * xstep);
    for (int a = 0; a < 3; a++) {
        plot_yrange(p, lo[a] <= hi[a] ? lo[a] : 0, lo[a] <= hi[a] ? hi[a] : 0, largest);
        for (int i = 0; i < nl; i++) {
            plot_frame(p, TRACES_LEFT + i * w, TRACES_LEFT + (i + 1) * w - PANEL_GAP, TRACES_TOP - (a + 1) * h + PANEL_GAP,
                       TRACES_TOP - a * h);
            if (a == 0) plot_cmd(p, "set title %s tc rgb '%s'", plot_quote(names[i], q, sizeof q), plot_colour(i));
            else plot_cmd(p, "unset title");
            if (i == 0)   /* the schema's names and units: no quote to escape */
                plot_cmd(p, "set ylabel \"%s\\n[%s]\" offset -1,0; set format y '%%g'", axis_key[a],
                         plot_unit(plot_axis_unit(a), unit, sizeof unit));
            else
                plot_cmd(p, "unset ylabel; set format y ''");
            plot_cmd(p, "set format x %s", a == 2 ? "'%g'" : "''");
            int settle = v->settle > t0 && v->settle < t1;
            if (settle)
                plot_cmd(p, "set arrow 1 from first %g, graph 0 to first %g, graph 1 nohead dt 2 lw 1.5 lc rgb '#707070'",
                         v->settle, v->settle);
            else
                plot_cmd(p, "unset arrow 1");
            if (settle && a == 0 && i == 0)
                plot_cmd(p, "set label 1 'settle' at first %g, graph 1 offset -0.5,0.6 left front tc rgb '#505050'",
                         v->settle);
            else
                plot_cmd(p, "unset label 1");
            if (a == 2 && i == nl - 1)   /* with the last panel: a label is drawn by the plots after it */
                plot_cmd(p, "set label 2 'time [s]%s' at screen %g, screen %g center",
                         ref >= 0 ? "   (grey: passive, behind)" : "", (TRACES_LEFT + TRACES_RIGHT) / 2, bottom - 0.06);
            plot_text(p, "plot ");
            if (ref >= 0 && ref != i)
                plot_text(p, "$trace using 1:%d with lines lw 1 lc rgb '%s', ", 2 + 3 * ref + a, PLOT_REFERENCE);
            plot_cmd(p, "$trace using 1:%d with lines lw 1 lc rgb '%s'", 2 + 3 * i + a, plot_colour(i));
        }
    }
    plot_cmd(p, "unset arrow 1; unset label 1; unset label 2; unset title; unset ylabel; set format x '%%g';"
                " set format y '%%g'");
    plot_cmd(p, "unset label %d", STILL_LABEL);
}

static void draw_bars(Plot *p, const char *const *names, const MetricsResult *r, int nl, double settle)
{
    char q[2 * SCENARIO_CTRL_NAME + 8], unit[32];
    plot_block_begin(p, "bars");
    for (const MetricsField *f = metrics_fields; f->key; f++) {
        if (!is_bar(f)) continue;
        /* "heave_wk" is shown "heave Wk", and the unit under it */
        const char *us = strchr(f->key, '_');
        plot_text(p, "\"%.*s", us ? (int)(us - f->key) : (int)strlen(f->key), f->key);
        if (us && us[1]) plot_text(p, " %c%s", toupper((unsigned char)us[1]), us + 2);
        plot_text(p, "\\n[%s]\"", plot_unit(f->unit, unit, sizeof unit));
        for (int i = 0; i < nl; i++) plot_text(p, " %.7g", metrics_value(f, &r[i]));
        plot_cmd(p, "%s", "");
    }
    plot_block_end(p);
    double top = 0;
    for (const MetricsField *f = metrics_fields; f->key; f++)
        for (int i = 0; is_bar(f) && i < nl; i++) top = fmax(top, metrics_value(f, &r[i]));
    if (!(top > 0)) top = 1;
    plot_frame(p, TRACES_LEFT, TRACES_RIGHT, BARS_BOTTOM, BARS_TOP);
    plot_cmd(p, "set key at screen %g, screen %g center top horizontal maxrows 1 samplen 1.5", 
             (TRACES_LEFT + TRACES_RIGHT) / 2, BARS_TOP + 0.04);
    plot_cmd(p, "set ylabel \"RMS after\\n%g s\" offset -1,0; unset xlabel; set autoscale x; set yrange [0:%g]; set ytics %g",
             settle, top * 1.05, tic_step(top, 3));
    plot_cmd(p, "set style data histograms; set style histogram clustered gap 1");
    plot_cmd(p, "set style fill solid 0.85 border -1; set boxwidth 0.9");
    plot_cmd(p, "set xtics scale 0; set grid noxtics ytics");
    plot_text(p, "plot ");
    for (int i = 0; i < nl; i++)
        plot_text(p, "%s$bars using %d%s lc rgb '%s' title %s", i ? ", " : "", 2 + i, i ? "" : ":xtic(1)",
                  plot_colour(i), plot_quote(names[i], q, sizeof q));
    plot_cmd(p, "%s", "");
}

void plot_series_draw(Plot *p, const PlotTrace *tr, const char *const *names, const MetricsResult *bars,
                      const PlotView *v)
{
    char q[1024];
    assert(tr->nlanes > 0);
    plot_cmd(p, "set multiplot title %s", plot_quote(v->title, q, sizeof q));
    draw_traces(p, tr, names, v, bars ? TRACES_BOTTOM_BARS : TRACES_BOTTOM_ALONE);
    if (bars) draw_bars(p, names, bars, tr->nlanes, v->settle);
    plot_cmd(p, "unset multiplot");
    fflush(p->in);   /* it may be the contained process that draws, and ends with _exit */
    if (p->script) fflush(p->script);
}

void plot_run_draw(Plot *p, Sim *sim, const PlotTrace *tr, const PlotView *v)
{
    const char *names[SIM_MAX_LANES];
    MetricsResult r[SIM_MAX_LANES];
    for (int i = 0; i < sim_nlanes(sim); i++) {
        names[i] = sim_lane(sim, i)->ctrl->name;
        metrics_result(&sim_lane(sim, i)->metrics, &r[i]);
    }
    plot_series_draw(p, tr, names, r, v);
}

int plot_run(const char *path, Sim *sim, const PlotTrace *tr, const PlotView *v, char *err, size_t errlen)
{
    Plot *p = plot_open(path, PLOT_WIDTH, PLOT_HEIGHT, err, errlen);
    if (!p) return -1;
    plot_run_draw(p, sim, tr, v);
    return plot_close(p, err, errlen);
}

int plot_surface(const char *path, const PlotSurface *s, char *err, size_t errlen)
{
    static const char *const out_name[3] = { "dKp", "dKi", "dKd" };
    char q[1024], q2[64], text[256], unit[64];
    assert(s->n > 1);
    Plot *p = plot_open(path, PLOT_WIDTH, PLOT_HEIGHT, err, errlen);
    if (!p) return -1;
    for (int o = 0; o < 3; o++) {
        snprintf(text, sizeof text, "map%d", o);
        plot_block_begin(p, text);
        for (int j = 0; j < s->n; j++)
            for (int i = 0; i < s->n; i++) plot_block_row(p, (double[]){ s->e[i], s->ec[j], s->d[o][i * s->n + j] }, 3);
        plot_block_end(p);
    }
    /* the inputs as the rules see them: beyond a range is its end term */
    double re = 0, rec = 0, emax = s->e[s->n - 1], ecmax = s->ec[s->n - 1];
    size_t beyond = 0;
    plot_block_begin(p, "visit");
    for (size_t k = 0; k < s->nvisit; k++) {
        double e = fmin(fmax(s->ve[k], -emax), emax), ec = fmin(fmax(s->vec[k], -ecmax), ecmax);
        beyond += e != s->ve[k] || ec != s->vec[k];
        plot_block_row(p, (double[]){ e, ec }, 2);
        re += e * e, rec += ec * ec;
    }
    plot_block_end(p);
    if (s->nvisit) re = sqrt(re / s->nvisit), rec = sqrt(rec / s->nvisit);
    plot_block_begin(p, "rms");
    plot_block_row(p, (double[]){ 0, 0, re, rec }, 4);
    plot_block_end(p);
    plot_cmd(p, "set multiplot title %s", plot_quote(s->title, q, sizeof q));
    plot_cmd(p, "set palette defined (0 '%s', 1 '#ffffff', 2 '%s'); set grid front lc rgb '#a0a0a0'", plot_colour(0),
             plot_colour(1));
    plot_cmd(p, "set xrange [%g:%g]; set yrange [%g:%g]; set size noratio", s->e[0], s->e[s->n - 1], s->ec[0],
             s->ec[s->n - 1]);
    plot_cmd(p, "set xtics 3 autofreq; set ytics autofreq; set format x '%%g'; set format y '%%g'");
    plot_cmd(p, "set xlabel %s offset 0,0.3", plot_quote(s->e_label, q, sizeof q));
    plot_cmd(p, "set colorbox vertical user size 0.012, 0.56");
    if (s->nvisit)
        plot_cmd(p, "set label 4 'dots: (e, ec) at %zu steps of the run, %.0f %% of them beyond a range and drawn at "
                    "its edge; dashed: ±RMS' at screen 0.5, screen 0.04 center", s->nvisit, 100.0 * beyond / s->nvisit);
    /* three maps side by side, each with its colour bar and its unit; the
     * first alone carries the ec axis's title and numbers */
    const double left = 0.1, pitch = 0.31, width = 0.19, top = 0.83, bottom = 0.2;
    for (int o = 0; o < 3; o++) {
        double x0 = left + o * pitch;
        double m = 0;
        for (int k = 0; k < s->n * s->n; k++) m = fmax(m, fabs(s->d[o][k]));
        plot_frame(p, x0, x0 + width, bottom, top);
        plot_cmd(p, "set colorbox user origin %g, %g", x0 + width + 0.012, bottom);
        plot_cmd(p, "set cbrange [%g:%g]", -(m > 0 ? m : 1), m > 0 ? m : 1);
        snprintf(text, sizeof text, "%s [%s]", out_name[o], plot_unit(s->unit[o], unit, sizeof unit));
        plot_cmd(p, "set cblabel %s offset 0.5,0; set title %s", plot_quote(text, q, sizeof q),
                 plot_quote(out_name[o], q2, sizeof q2));
        if (o == 0) plot_cmd(p, "set ylabel %s", plot_quote(s->ec_label, q, sizeof q));
        else plot_cmd(p, "unset ylabel; set format y ''");
        plot_text(p, "plot $map%d using 1:2:3 with image notitle", o);
        if (s->nvisit)
            plot_text(p, ", $visit using 1:2 with dots lc rgb '#000000' notitle, "
                         "$rms with boxxyerror fs empty dt 2 lw 2 lc rgb '#000000' notitle");
        plot_cmd(p, "%s", "");
    }
    plot_cmd(p, "unset multiplot");
    return plot_close(p, err, errlen);
}
