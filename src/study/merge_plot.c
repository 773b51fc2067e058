/*
 * merge_plot.c -- the figure of a merged grid: each controller's change of
 * cab heave, pitch and roll RMS against passive at every point, with the
 * table's sign and its 95 % intervals (merge.h).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "merge.h"
#include "plot.h"

/* The change of the RMS figures (heave, pitch, roll) of every controller
 * against passive at every point, with the sign of the table (negative:
 * better) and its means and intervals (merge_point_stats), one panel per
 * axis side by side under one legend. */
int merge_plot(const Merge *m, const char *path, char *err, size_t errlen)
{
    const char *names[SIM_MAX_LANES];
    int fig[3], nax = 0, axis, numeric = merge_numeric_axis(m, &axis), nc = merge_controllers(m, names);
    long np = sweep_npoints(&m->grid);
    for (int f = 0; f < m->nfig && nax < 3; f++)
        if (m->fig[f].f->group && strcmp(m->fig[f].f->group, "rms") == 0) fig[nax++] = f;
    double lo = INFINITY, hi = -INFINITY;
    for (long p = 0; numeric && p < np; p++) {
        lo = fmin(lo, merge_point_x(m, axis, p)), hi = fmax(hi, merge_point_x(m, axis, p));
    }
    /* the controllers side by side at each point, so their bars do not hide
     * one another */
    double dx = numeric ? 0.02 * (hi - lo) : 0.08;
    MergePoint *ps = malloc(sizeof *ps);
    Plot *pl = ps ? plot_open(path, PLOT_WIDTH, PLOT_HEIGHT, err, errlen) : NULL;
    if (!pl) {
        if (!ps) snprintf(err, errlen, "--plot: out of memory");
        free(ps);
        return -1;
    }
    /* one row per point: x, then per controller and axis the mean change
     * and the half-width of its interval (NaN where it has none) */
    plot_block_begin(pl, "red");
    for (long p = 0; p < np; p++) {
        double row[1 + SIM_MAX_LANES * 3 * 2];
        merge_point_stats(m, p, ps);
        row[0] = numeric ? merge_point_x(m, axis, p) : (double)p;
        for (int k = 0; k < nc; k++) {
            int c = 0;
            while (c < ps->nctrl && strcmp(ps->ctrl[c], names[k])) c++;
            for (int a = 0; a < nax; a++) {
                MergeStat s = c < ps->nctrl ? ps->red[c][fig[a]] : (MergeStat){ NAN, NAN, 0 };
                row[1 + 2 * (k * nax + a)] = -s.mean;   /* a reduction is a change below zero */
                row[2 + 2 * (k * nax + a)] = s.ci;
            }
        }
        plot_block_row(pl, row, 1 + 2 * nc * nax);
    }
    plot_block_end(pl);
    free(ps);

    char title[1024], q[2 * NAME_MAX_LEN + 8];
    /* what ran under the panels, the comparison above them */
    char *sets[64];
    int ns = 0;
    for (int i = 0; i < m->sets.n && ns < (int)(sizeof sets / sizeof sets[0]); i++)
        if (m->sets.items[i].str) sets[ns++] = m->sets.items[i].str;
    plot_cmd(pl, "set label 1 %s at screen 0.5, screen 0.03 center",
             plot_quote(plot_title(title, sizeof title, m->scenario, sets, ns), q, sizeof q));
    int k = snprintf(title, sizeof title, "Cab RMS acceleration against passive");
    for (int a = 0, first = 1; a < m->grid.naxes && k > 0 && (size_t)k < sizeof title; a++)
        if (a != m->grid.seed_axis)
            k += snprintf(title + k, sizeof title - (size_t)k, "%s%s", first ? " · sweep " : " x ", m->grid.axes[a].key),
                first = 0;
    if (m->grid.seed_axis >= 0 && k > 0 && (size_t)k < sizeof title)
        snprintf(title + k, sizeof title - (size_t)k, " · mean and 95 %% interval of %ld seeds",
                 m->grid.axes[m->grid.seed_axis].n);
    plot_cmd(pl, "set multiplot title %s", plot_quote(title, q, sizeof q));
    plot_cmd(pl, "unset key; set xzeroaxis lt 1 lw 1.5 lc rgb '#808080'");
    if (numeric) {
        plot_cmd(pl, "set xlabel %s", plot_quote(plot_setting_label(m->grid.axes[axis].key, title, sizeof title), q, sizeof q));
        /* a margin of the spread's tenth, or of 1 when there is one value */
        plot_cmd(pl, "set xrange [%.10g:%.10g]", lo - 5 * dx - (hi == lo), hi + 5 * dx + (hi == lo));
    } else {
        plot_cmd(pl, "set xlabel 'grid point'; set xrange [-0.5:%ld.5]; set xtics rotate by -30", np - 1);
        plot_text(pl, "set xtics (");
        for (long p = 0; p < np; p++) {
            char name[NAME_MAX_LEN];
            sweep_name(&m->grid, sweep_variant(&m->grid, p, 0), 0, name, sizeof name);
            plot_text(pl, "%s%s %ld", p ? ", " : "", plot_quote(name, q, sizeof q), p);
        }
        plot_cmd(pl, ")");
    }
    const double left = 0.08, right = 0.985, gap = 0.06, top = 0.8, bottom = 0.2;
    double w = (right - left + gap) / (nax ? nax : 1);
    char style[SIM_MAX_LANES][64];
    const char *styles[SIM_MAX_LANES];
    for (int c = 0; c < nc; c++) {
        snprintf(style[c], sizeof style[c], "lw 2 lc rgb '%s'", plot_colour(c));
        styles[c] = style[c];
    }
    for (int a = 0; a < nax; a++) {
        plot_frame(pl, left + a * w, left + (a + 1) * w - gap, bottom, top);
        snprintf(title, sizeof title, "%s RMS", m->fig[fig[a]].f->key);
        plot_cmd(pl, "set title %s", plot_quote(title, q, sizeof q));
        plot_cmd(pl, a ? "unset ylabel" : "set ylabel 'change [%%] (below 0: better)'");
        plot_text(pl, "plot ");
        for (int c = 0; c < nc; c++)
            plot_text(pl, "%s$red using ($1%+g):%d:%d with yerrorlines %s pt 7 ps 0.8 notitle", c ? ", " : "",
                      (c - (nc - 1) / 2.0) * dx, 2 + 2 * (c * nax + a), 3 + 2 * (c * nax + a), styles[c]);
        plot_cmd(pl, "%s", "");
    }
    plot_legend(pl, nc, names, styles);
    plot_cmd(pl, "unset multiplot");
    return plot_close(pl, err, errlen);
}

