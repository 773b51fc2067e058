/*
 * view.c -- layout, status line, legend, bottom line and help overlay.
 */
#include "view.h"

#include <math.h>
#include <string.h>
#include <time.h>

#include "table.h"

/* Rows that are not charts: status, two of time axis, the table, bottom. */
#define FIXED_ROWS (1 + 2 + TABLE_ROWS + 1)

const char *const view_keys[][2] = {
    { "space", "pause / run" },
    { "+ -", "simulation speed (x0.1 ... max)" },
    { "c C", "road class rougher / smoother" },
    { "] [", "vehicle speed up / down (1 m/s)" },
    { "b B", "a bump now, on both tracks / the left one" },
    { "1-9", "switch a controller off / on" },
    { "r", "restart: road from its seed, trucks at rest" },
    { "e", "export the traces on screen to CSV" },
    { "y", "lock / unlock the y scales" },
    { "?", "this help" },
    { "q", "quit" },
    { NULL, NULL },
};

static const char *const chart_titles[METRICS_NAXES] = {
    "cab heave acceleration [m/s^2]",
    "cab pitch acceleration [rad/s^2]",
    "cab roll acceleration [rad/s^2]",
};

static const char *basename_of(const char *path)
{
    const char *slash = strrchr(path, '/');
    return slash ? slash + 1 : path;
}

static void draw_status(const View *v, const Snap *s, int cols)
{
    char factor[32];
    if (v->alert[0]) {
        attr_set(chart_lane_attr(1) | A_BOLD, 0, NULL);
        mvprintw(0, 1, "%.*s", cols - 2, v->alert);
        attr_set(A_NORMAL, 0, NULL);
        return;
    }
    if (v->factor <= 0) snprintf(factor, sizeof factor, "max x%.0f", v->achieved);
    else if (!v->paused && !s->diverged && v->achieved < 0.9 * v->factor) snprintf(factor, sizeof factor, "x%g (x%.2g)", v->factor, v->achieved);
    else snprintf(factor, sizeof factor, "x%g", v->factor);
    attr_set(A_BOLD, 0, NULL);
    mvprintw(0, 1, "cablab");
    attr_set(A_NORMAL, 0, NULL);
    printw("  %s  road %s  %.1f m/s  t %.2f s  %s  %.0f fps", basename_of(v->path), s->road, s->speed, s->t,
           factor, v->fps);
    if (s->diverged) {
        /* stays until r: a stopped run must not look like a slow one */
        attr_set(chart_lane_attr(1) | A_REVERSE | A_BOLD, 0, NULL);
        printw("  DIVERGED (r restarts) ");
        attr_set(A_NORMAL, 0, NULL);
    } else if (v->paused) {
        attr_set(A_REVERSE, 0, NULL);
        printw("  PAUSED ");
        attr_set(A_NORMAL, 0, NULL);
    }
    char state[64] = "";
    time_t at = (time_t)s->reload_at;
    const struct tm *tm = at ? localtime(&at) : NULL;
    if (s->reload_failed) snprintf(state, sizeof state, "reload failed");
    else if (tm) strftime(state, sizeof state, "reloaded %H:%M:%S", tm);
    int x = cols - (int)strlen(state) - 1;
    if (state[0] && x > getcurx(stdscr)) {
        attr_set(s->reload_failed ? chart_lane_attr(1) | A_BOLD : A_NORMAL, 0, NULL);
        mvprintw(0, x, "%s", state);
        attr_set(A_NORMAL, 0, NULL);
    }
}

/* Lane names in their colours, right-aligned on row y after column from. */
static void draw_legend(const View *v, const Snap *s, int y, int from, int cols)
{
    char item[SIM_MAX_LANES][80];
    int len = 0, n = s->nlanes;
    for (int l = 0; l < n; l++) {
        const SnapLane *lane = &s->lane[l];
        char glyph[2] = { v->ascii ? chart_lane_glyph(l) : 0, 0 };   /* ASCII: " *1:passive " */
        len += snprintf(item[l], sizeof item[l], " %s%d:%s%s ", glyph, l + 1, lane->name,
                        lane->enabled ? "" : "(off)");
    }
    int x = cols - len - 1;
    if (x < from) {
        /* an 80-column screen: the names alone (the table's header numbers them) */
        len = 0;
        for (int l = 0; l < n; l++)
            len += snprintf(item[l], sizeof item[l], " %s%s ", s->lane[l].name, s->lane[l].enabled ? "" : "(off)");
        x = cols - len - 1;
    }
    if (x < from) return;     /* no room at all: the table's header names them too */
    for (int l = 0; l < n; l++) {
        attr_set(s->lane[l].enabled ? chart_lane_attr(l) | A_BOLD : A_DIM, 0, NULL);
        mvprintw(y, x, "%s", item[l]);
        x += (int)strlen(item[l]);
        attr_set(A_NORMAL, 0, NULL);
    }
}

static void draw_bottom(const View *v, const Snap *s, int y, int cols, double now)
{
    if (v->alert[0] && v->alert_keys) {
        attr_set(A_DIM, 0, NULL);
        mvprintw(y, 1, "%.*s", cols - 2, v->alert_keys);
    } else if (s->reload_failed) {
        attr_set(chart_lane_attr(1) | A_BOLD, 0, NULL);
        mvprintw(y, 1, "error: %.*s", cols - 9, s->message);
    } else if (s->fault[0] && now >= v->note_until) {
        /* a controller on passive fallback stays announced */
        attr_set(chart_lane_attr(1) | A_BOLD, 0, NULL);
        mvprintw(y, 1, "fault: %.*s", cols - 9, s->fault);
    } else if (now < v->note_until) {
        attr_set(A_BOLD, 0, NULL);
        mvprintw(y, 1, "%.*s", cols - 2, v->note);
    } else {
        /* every key; the short form fits the 78 columns of an 80-column
         * terminal (the help spells each one out) */
        static const char hints[] = "? help  q quit  space pause  +/- speed  c/C road  [ ] m/s  b/B bump  "
                                    "1-9 on/off  r restart  e export  y lock";
        static const char hints_short[] = "?:help q:quit spc:pause +-:x cC:road []:m/s bB:bump 1-9:on r:rst e:csv y:lock";
        attr_set(A_DIM, 0, NULL);
        mvprintw(y, 1, "%.*s", cols - 2, cols - 2 >= (int)strlen(hints) ? hints : hints_short);
    }
    attr_set(A_NORMAL, 0, NULL);
}

static void draw_help(int rows, int cols)
{
    int n = 0;
    while (view_keys[n][0]) n++;
    int h = n + 4, w = 56, top = (rows - h) / 2, left = (cols - w) / 2;
    for (int y = 0; y < h; y++) mvhline(top + y, left, ' ', w);
    /* a frame, so the keys do not read as part of the charts behind */
    mvhline(top - 1, left - 1, ACS_HLINE, w + 2);
    mvhline(top + h, left - 1, ACS_HLINE, w + 2);
    mvvline(top - 1, left - 1, ACS_VLINE, h + 2);
    mvvline(top - 1, left + w, ACS_VLINE, h + 2);
    mvaddch(top - 1, left - 1, ACS_ULCORNER);
    mvaddch(top - 1, left + w, ACS_URCORNER);
    mvaddch(top + h, left - 1, ACS_LLCORNER);
    mvaddch(top + h, left + w, ACS_LRCORNER);
    attr_set(A_REVERSE, 0, NULL);
    mvprintw(top, left, "%-*s", w, " cablab keys");
    attr_set(A_NORMAL, 0, NULL);
    for (int i = 0; i < n; i++) mvprintw(top + 2 + i, left + 2, "%-7s %.*s", view_keys[i][0], w - 11, view_keys[i][1]);
    attr_set(A_DIM, 0, NULL);
    mvprintw(top + h - 1, left + 2, "? closes this help");
    attr_set(A_NORMAL, 0, NULL);
}

static void draw_too_small(int rows, int cols)
{
    char msg[80];
    int n = snprintf(msg, sizeof msg, "terminal too small (need %dx%d, have %dx%d)", VIEW_MIN_COLS, VIEW_MIN_ROWS, cols, rows);
    int x = cols > n ? (cols - n) / 2 : 0;
    mvprintw(rows / 2, x, "%.*s", cols, msg);
}

void view_draw(View *v, const Snap *s, double wall_dt, double now)
{
    int rows = LINES, cols = COLS;
    erase();
    if (rows < VIEW_MIN_ROWS || cols < VIEW_MIN_COLS) {
        draw_too_small(rows, cols);
        return;
    }
    draw_status(v, s, cols);
    int avail = rows - FIXED_ROWS, top = 1;
    for (int a = 0; a < METRICS_NAXES; a++) {
        int h = avail / METRICS_NAXES + (a < avail % METRICS_NAXES);
        v->canvas[a].ascii = v->ascii;
        chart_scale_update(&v->scale[a], s, a, wall_dt);
        chart_draw(&v->canvas[a], &v->scale[a], s, a, chart_titles[a], top, h, cols);
        if (a == 0) draw_legend(v, s, top, (int)strlen(chart_titles[0]) + 4, cols);
        top += h;
    }
    chart_draw_time_axis(&s->hist, top, cols, v->ascii);
    table_draw(s, top + 2, cols);
    draw_bottom(v, s, rows - 1, cols, now);
    if (v->help) draw_help(rows, cols);
}

void view_free(View *v)
{
    for (int a = 0; a < METRICS_NAXES; a++) chart_canvas_free(&v->canvas[a]);
}
