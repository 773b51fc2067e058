/*
 * table.c -- the RMS table.
 */
#include "table.h"

#include <curses.h>
#include <math.h>
#include <string.h>

#include "chart.h"

/* Width of the row labels ("pitch rad/s^2" and a gap). */
#define LABEL_W 15
/* A cell needs "0.123 -45%*"; wider columns are kept for longer names. */
#define CELL_MIN 12
#define CELL_MAX 20

/* The lane with the lowest value of f among enabled lanes with samples;
 * -1 where nothing moves (every value round-off), since a best of nothing
 * is no result. */
static int best_lane(Sim *sim, const MetricsResult *r, const MetricsField *f)
{
    int best = -1;
    double hi = 0;
    for (int l = 0; l < sim_nlanes(sim); l++) {
        if (!sim_lane(sim, l)->enabled || r[l].n == 0) continue;
        hi = fmax(hi, metrics_value(f, &r[l]));
        if (best < 0 || metrics_value(f, &r[l]) < metrics_value(f, &r[best])) best = l;
    }
    return hi > METRICS_ROUND_OFF ? best : -1;
}

/* Three significant digits in fixed notation, so a column's values line
 * up and keep their trailing zeros ("0.240", "0.0934", "12.3"). */
static int format_rms(char *buf, size_t len, double v)
{
    int decimals = v > 0 ? 2 - (int)floor(log10(v)) : 3;
    if (decimals < 0) decimals = 0;
    if (decimals > 6) decimals = 6;
    return snprintf(buf, len, "%.*f", decimals, v);
}

void table_draw(Sim *sim, int top, int cols)
{
    int n = sim_nlanes(sim);
    MetricsResult r[SIM_MAX_LANES];
    for (int l = 0; l < n; l++) metrics_result(&sim_lane(sim, l)->metrics, &r[l]);
    int cw = n ? (cols - LABEL_W) / n : CELL_MAX;
    if (cw > CELL_MAX) cw = CELL_MAX;
    if (cw < CELL_MIN) cw = CELL_MIN;     /* the last columns fall off a narrow screen */
    int ref = sim_passive_lane(sim);
    double since = 0;
    for (int l = 0; l < n; l++) since = fmax(since, sim_lane(sim, l)->since);

    /* after a reload that changed something the figures count from it */
    if (since > 0) mvprintw(top, 1, "RMS from %.1fs", since);
    else mvprintw(top, 1, "RMS");
    for (int l = 0; l < n; l++) {
        const Lane *lane = sim_lane(sim, l);
        int x = LABEL_W + l * cw;
        if (x + CELL_MIN > cols) break;
        attr_set(lane->enabled ? chart_lane_attr(l) : A_DIM, 0, NULL);
        mvprintw(top, x, "%d %-*.*s", l + 1, cw - 3, cw - 3, lane->ctrl->name);
        attr_set(A_NORMAL, 0, NULL);
    }
    int y = top;
    for (const MetricsField *f = metrics_fields; f->key; f++) {
        if (!f->live) continue;
        int best = best_lane(sim, r, f);
        mvprintw(++y, 1, "%-5s %s", f->key, f->unit);
        for (int l = 0; l < n; l++) {
            int x = LABEL_W + l * cw;
            if (x + CELL_MIN > cols) break;
            char cell[32];
            if (r[l].n == 0) {
                snprintf(cell, sizeof cell, "-");    /* still settling */
            } else {
                double v = metrics_value(f, &r[l]);
                int len = format_rms(cell, sizeof cell, v);
                double red = ref >= 0 && l != ref && r[ref].n ? metrics_reduction_pct(v, metrics_value(f, &r[ref])) : NAN;
                if (isfinite(red)) {
                    char change[16];
                    metrics_change_text(change, sizeof change, red);
                    len += snprintf(cell + len, sizeof cell - (size_t)len, " %s", change);
                }
                if (l == best) snprintf(cell + len, sizeof cell - (size_t)len, "*");
            }
            attr_set(!sim_lane(sim, l)->enabled ? A_DIM : l == best ? A_BOLD : A_NORMAL, 0, NULL);
            mvprintw(y, x, "%-.*s", cw - 1, cell);
            attr_set(A_NORMAL, 0, NULL);
        }
    }
}
