/*
 * table.c -- the RMS table.
 */
#include "table.h"

#include <curses.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "chart.h"

/* Width of the row labels ("pitch rad/s^2" and a gap); the header's
 * "RMS from t=123.4 s" widens it. */
#define LABEL_W 15
/* A cell needs "0.123 -45%*"; wider columns are kept for longer names. */
#define CELL_MIN 12
#define CELL_MAX 20

/* The lane with the lowest value of f among enabled lanes with samples;
 * -1 where nothing moves (every value round-off), since a best of nothing
 * is no result. */
static int best_lane(const Snap *s, const MetricsField *f)
{
    int best = -1;
    double hi = 0;
    for (int l = 0; l < s->nlanes; l++) {
        const MetricsResult *r = &s->lane[l].rms;
        if (!s->lane[l].enabled || r->n == 0) continue;
        hi = fmax(hi, metrics_value(f, r));
        if (best < 0 || metrics_value(f, r) < metrics_value(f, &s->lane[best].rms)) best = l;
    }
    return hi > METRICS_ROUND_OFF ? best : -1;
}

/* Three significant digits in fixed notation, so a column's values line
 * up and keep their trailing zeros ("0.240", "0.0934", "12.3"). */
static void format_rms(char *buf, size_t len, double v)
{
    int decimals = v > 0 && isfinite(v) ? 2 - (int)floor(log10(v)) : 3;
    if (decimals < 0) decimals = 0;
    if (decimals > 6) decimals = 6;
    snprintf(buf, len, "%.*f", decimals, v);
}

void table_draw(const Snap *s, int top, int cols)
{
    int n = s->nlanes;
    double since = 0;
    for (int l = 0; l < n; l++) since = fmax(since, s->lane[l].since);
    /* after a reload or a road key the figures count from it; whole
     * seconds past 1000 s keep the header inside the 20 columns that an
     * 80-column screen has beside five cells */
    char head[40] = "RMS";
    if (since > 0 && since < 1000) snprintf(head, sizeof head, "RMS from t=%.1f s", since);
    else if (since > 0) snprintf(head, sizeof head, "RMS from t=%.0f s", since);
    int lw = (int)strlen(head) + 2 > LABEL_W ? (int)strlen(head) + 2 : LABEL_W;
    int cw = n ? (cols - lw) / n : CELL_MAX;
    if (cw > CELL_MAX) cw = CELL_MAX;
    if (cw < CELL_MIN) cw = CELL_MIN;     /* the last columns fall off a narrow screen */
    int ref = s->passive;
    mvprintw(top, 1, "%s", head);
    for (int l = 0; l < n; l++) {
        const SnapLane *lane = &s->lane[l];
        int x = lw + l * cw;
        if (x + CELL_MIN > cols) break;
        attr_set(lane->enabled ? chart_lane_attr(l) : A_DIM, 0, NULL);
        /* a lane that fell back to passive is marked, as in `cablab run`'s
         * table: its figures are not all its controller's */
        char name[CELL_MAX + 8];
        snprintf(name, sizeof name, "%.*s%s", lane->fallback ? cw - 5 : cw - 3, lane->name, lane->fallback ? " !" : "");
        mvprintw(top, x, "%d %-*.*s", l + 1, cw - 3, cw - 3, name);
        attr_set(A_NORMAL, 0, NULL);
    }
    int y = top;
    for (const MetricsField *f = metrics_fields; f->key; f++) {
        if (!f->live) continue;
        int best = best_lane(s, f);
        mvprintw(++y, 1, "%-5s %s", f->key, f->unit);
        for (int l = 0; l < n; l++) {
            const MetricsResult *r = &s->lane[l].rms;
            int x = lw + l * cw;
            if (x + CELL_MIN > cols) break;
            char cell[32];
            if (r->n == 0) {
                snprintf(cell, sizeof cell, "-");    /* still settling */
            } else {
                double v = metrics_value(f, r);
                const MetricsResult *p = ref >= 0 ? &s->lane[ref].rms : NULL;
                double red = p && l != ref && p->n ? metrics_reduction_pct(v, metrics_value(f, p)) : NAN;
                char num[24], change[16] = "";
                format_rms(num, sizeof num, v);
                if (isfinite(red)) metrics_change_text(change, sizeof change, red);
                snprintf(cell, sizeof cell, "%s%s%s%s", num, *change ? " " : "", change, l == best ? "*" : "");
            }
            attr_set(!s->lane[l].enabled ? A_DIM : l == best ? A_BOLD : A_NORMAL, 0, NULL);
            mvprintw(y, x, "%-.*s", cw - 1, cell);
            attr_set(A_NORMAL, 0, NULL);
        }
    }
}
