/*
 * plot.c -- the gnuplot driver, and what every figure's panels share:
 * titles, units, the legend, frames, y ranges that refuse round-off.
 *
 * gnuplot is spawned (posix_spawnp, no shell) with a pipe on its stdin and
 * the atomic output file on its stdout; the image only replaces the target
 * when gnuplot exited cleanly.  Data go inline as datablocks ($name << EOD)
 * so that nothing else is written to disk (but the script, when asked for).
 * Text is "noenhanced": a controller called fuzzy_pid must not turn into a
 * subscript.  Panels are placed at fixed fractions of the figure rather than
 * by gnuplot's layout, so a row of small multiples shares its scale and its
 * edges, and the one legend sits outside every panel.  The figures drawn by
 * more than one command are in plotfig.c.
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
 * pixels they take for 1/72 inch too; pdfcairo sizes are in inches, and
 * its fonts would be drawn at half their size (its default fontscale 0.5)
 * and its lines a point wide where the PNG's are a pixel (72/160 = 0.45).
 * The PNG's and SVG's font is the PDF's scaled by PLOT_PX_PER_IN / 72. */
static const Terminal terminals[] = {
    { ".png", "set terminal pngcairo size %g,%g noenhanced font 'sans,%.3g'" },
    { ".svg", "set terminal svg size %g,%g noenhanced font 'sans,%.3g' background '#ffffff'" },
    { ".pdf", "set terminal pdfcairo size %gin,%gin noenhanced font 'sans,%.3g' fontscale 1 linewidth 0.45" },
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

void plot_flush(Plot *p)
{
    fflush(p->in);
    if (p->script) fflush(p->script);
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

const char *plot_axis_name(int axis)
{
    assert(axis >= 0 && axis < METRICS_NAXES);
    return axis_key[axis];
}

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

/* Tick labels a small panel has room for, up its y axis */
#define PANEL_YTICS 3

double plot_tic_step(double span, int n)
{
    double raw = span / n, mag = pow(10, floor(log10(raw))), f = raw / mag;
    return (f < 1.5 ? 1 : f < 3 ? 2 : f < 7 ? 5 : 10) * mag;
}

/* The fixed half-range of a still panel, in PLOT_STILL */
#define STILL_RANGE 10

int plot_yrange(Plot *p, double lo, double hi, double largest)
{
    if (plot_still(lo, hi, largest)) {
        plot_cmd(p, "set yrange [%g:%g]; set ytics (0)", -STILL_RANGE * PLOT_STILL, STILL_RANGE * PLOT_STILL);
        plot_cmd(p, "set label %d 'no motion' at graph 0.5, graph 0.5 center front tc rgb '#505050'", PLOT_STILL_LABEL);
        return 1;
    }
    /* a constant is drawn a tenth of its value from the edges */
    double pad = hi - lo > 1e-9 * fmax(fabs(lo), fabs(hi)) ? 0.06 * (hi - lo) : 0.1 * fmax(fabs(lo), fabs(hi));
    double y0 = lo - pad, y1 = hi + pad, step = plot_tic_step(y1 - y0, PANEL_YTICS);
    /* no number at the panel's edges, where it would meet the next panel's */
    plot_cmd(p, "set yrange [%.7g:%.7g]; set ytics %.7g, %.7g, %.7g", y0, y1, ceil((y0 + 0.2 * step) / step) * step,
             step, y1 - 0.2 * step);
    plot_cmd(p, "unset label %d", PLOT_STILL_LABEL);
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

