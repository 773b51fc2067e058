/*
 * plotfig.c -- the figures more than one command draws: the time series of
 * a run's cab accelerations (run --plot, bound --plot, cablab plot) with
 * the recorder that keeps them, and the fuzzy PID's rule surfaces (lab 5).
 *
 * The time series are small multiples, a column per controller and a row
 * per axis, because five controllers drawn over one another hide each
 * other; every row shares a scale so the columns compare, and passive is
 * drawn grey behind the others as the reference.
 */
#include "plot.h"

#include <assert.h>
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "scenario.h"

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
/* Tick labels a small panel has room for along its time axis */
#define PANEL_XTICS 3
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
    double xstep = plot_tic_step(t1 - t0, PANEL_XTICS);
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
                plot_cmd(p, "set ylabel \"%s\\n[%s]\" offset -1,0; set format y '%%g'", plot_axis_name(a),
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
    plot_cmd(p, "unset label %d", PLOT_STILL_LABEL);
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
             settle, top * 1.05, plot_tic_step(top, 3));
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
    plot_flush(p);   /* it may be the contained process that draws, and ends with _exit */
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
