/*
 * chart.c -- braille canvas, line drawing, scales and axes.
 */
#include "chart.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* A braille cell is 2 x 4 dots; the bit of dot (col, row), from U+2800. */
#define BRAILLE_BASE 0x2800
static const unsigned char braille_bit[4][2] = {
    { 0x01, 0x08 }, { 0x02, 0x10 }, { 0x04, 0x20 }, { 0x40, 0x80 },
};

/* Time for the auto scale's envelope to fall to 1/e: slow enough that a
 * quiet second does not rescale the chart, quick enough to follow a road
 * that became smoother. */
#define SCALE_DECAY_S 3.0
/* Head room above the peak, so the highest dot is not on the frame. */
#define SCALE_MARGIN 1.1
/* The smallest half-range [m/s^2 or rad/s^2], so that an axis that does
 * not move (roll on a bump across both tracks) shows a flat line, not its
 * round-off blown up: a driver does not feel a hundredth of that (the
 * perception threshold of ISO 2631-1 is about 0.015 m/s^2). */
#define SCALE_MIN 0.01
/* Time labels every so many seconds: five or six in the 10 s window. */
#define TIME_TICK_S 2.0

/* Lane colours: passive (lane 0 in every shipped scenario) in white, the
 * rest in colours that read on dark and light backgrounds; blue last. */
static const short lane_colors[] = { COLOR_WHITE, COLOR_RED, COLOR_GREEN, COLOR_YELLOW,
                                     COLOR_CYAN, COLOR_MAGENTA, COLOR_BLUE };
#define NCOLORS ((int)(sizeof lane_colors / sizeof lane_colors[0]))
static const char lane_glyphs[SIM_MAX_LANES] = { '*', '+', 'o', 'x', '#', '@', '%', '&', '=' };

void chart_init_colors(void)
{
    if (!has_colors()) return;
    start_color();
    use_default_colors();
    for (int i = 0; i < NCOLORS; i++) init_pair((short)(i + 1), lane_colors[i], -1);
}

attr_t chart_lane_attr(int lane)
{
    if (!has_colors()) return lane % 2 ? A_BOLD : A_NORMAL;
    /* lanes beyond the palette repeat it in bold */
    return COLOR_PAIR(lane % NCOLORS + 1) | (lane >= NCOLORS ? A_BOLD : A_NORMAL);
}

char chart_lane_glyph(int lane) { return lane_glyphs[lane % SIM_MAX_LANES]; }

int chart_canvas_resize(ChartCanvas *c, int w, int h, int ascii)
{
    c->ascii = ascii;
    if (w == c->w && h == c->h) return 0;
    size_t n = (size_t)w * (size_t)h;
    unsigned char *dots = realloc(c->dots, n ? n : 1);
    if (!dots) return -1;
    c->dots = dots;
    unsigned char *ink = realloc(c->ink, n ? n : 1);
    if (!ink) return -1;
    c->ink = ink;
    c->w = w;
    c->h = h;
    return 0;
}

void chart_canvas_free(ChartCanvas *c)
{
    free(c->dots);
    free(c->ink);
    memset(c, 0, sizeof *c);
}

static int xres(const ChartCanvas *c) { return c->ascii ? c->w : 2 * c->w; }
static int yres(const ChartCanvas *c) { return c->ascii ? c->h : 4 * c->h; }

static void set_dot(ChartCanvas *c, int x, int y, int lane)
{
    if (x < 0 || y < 0 || x >= xres(c) || y >= yres(c)) return;
    int cell = c->ascii ? y * c->w + x : (y / 4) * c->w + x / 2;
    c->dots[cell] |= c->ascii ? 1 : braille_bit[y % 4][x % 2];
    c->ink[cell] = (unsigned char)(lane + 1);
}

/* Bresenham: every dot between the two ends, so steep slopes stay joined. */
static void draw_line(ChartCanvas *c, int x0, int y0, int x1, int y1, int lane)
{
    int dx = abs(x1 - x0), sx = x0 < x1 ? 1 : -1;
    int dy = -abs(y1 - y0), sy = y0 < y1 ? 1 : -1;
    int err = dx + dy;
    for (;;) {
        set_dot(c, x0, y0, lane);
        if (x0 == x1 && y0 == y1) break;
        int e2 = 2 * err;
        if (e2 >= dy) err += dy, x0 += sx;
        if (e2 <= dx) err += dx, y0 += sy;
    }
}

void chart_window(const Hist *h, double *t0, double *t1)
{
    double last = h->count ? hist_t(h, h->count - 1) : 0;
    double first = h->count ? hist_t(h, 0) - HIST_PERIOD : 0;
    *t1 = fmax(last, first + HIST_WINDOW);
    *t0 = *t1 - HIST_WINDOW;
}

/* The smallest 1, 2 or 5 times a power of ten that is >= v. */
static double nice_ceil(double v)
{
    double p = pow(10, floor(log10(v)));
    double m = v / p;
    return (m <= 1 ? 1 : m <= 2 ? 2 : m <= 5 ? 5 : 10) * p;
}

void chart_scale_update(ChartScale *s, const Snap *snap, int axis, double wall_dt)
{
    const Hist *h = &snap->hist;
    if (s->locked) return;
    double peak = 0;
    for (int l = 0; l < h->nlanes; l++) {
        if (!snap->lane[l].enabled) continue;
        for (int k = 0; k < h->count; k++) {
            double v = fabs(hist_v(h, l, axis, k));
            if (v > peak) peak = v;    /* NAN compares false */
        }
    }
    s->envelope = fmax(peak, s->envelope * exp(-wall_dt / SCALE_DECAY_S));
    double want = nice_ceil(fmax(s->envelope * SCALE_MARGIN, SCALE_MIN));
    /* grow at once; shrink only when the envelope is well inside the next
     * step down, so a peak near a boundary does not flip the scale */
    if (want > s->half || (want < s->half && s->envelope * SCALE_MARGIN < 0.8 * want))
        s->half = want;
}

/* Joins the column means of one lane's points.  Several points fall into
 * one dot column on a narrow chart; drawing each would paint a solid bar,
 * so they are averaged into one dot per column (the decimation to the
 * chart's resolution) and the columns joined by lines. */
static void plot_lane(ChartCanvas *c, const ChartScale *s, const Hist *h, int lane, int axis,
                      double t0, double xs, double ys)
{
    int have_prev = 0, px = 0, py = 0, col = -1, n = 0;
    double sum = 0;
    for (int k = 0; k <= h->count; k++) {
        double v = k < h->count ? hist_v(h, lane, axis, k) : NAN;
        int x = k < h->count ? (int)lround((hist_t(h, k) - t0) * xs) : -1;
        if (n && (x != col || isnan(v))) {      /* the column is complete */
            double m = fmax(-s->half, fmin(s->half, sum / n));    /* clipped to the frame */
            int y = (int)lround((s->half - m) * ys);
            if (have_prev) draw_line(c, px, py, col, y, lane);
            else set_dot(c, col, y, lane);
            have_prev = 1, px = col, py = y;
            n = 0, sum = 0;
        }
        if (x < 0 || isnan(v)) {                /* before the window, or the lane was off */
            have_prev = 0;
            continue;
        }
        col = x;
        sum += v;
        n++;
    }
}

static void plot_traces(ChartCanvas *c, const ChartScale *s, const Snap *snap, int axis)
{
    const Hist *h = &snap->hist;
    double t0, t1;
    chart_window(h, &t0, &t1);
    memset(c->dots, 0, (size_t)c->w * (size_t)c->h);
    memset(c->ink, 0, (size_t)c->w * (size_t)c->h);
    double xs = (xres(c) - 1) / (t1 - t0), ys = (yres(c) - 1) / (2 * s->half);
    for (int l = 0; l < h->nlanes; l++)
        if (snap->lane[l].enabled) plot_lane(c, s, h, l, axis, t0, xs, ys);
}

static void put_canvas(const ChartCanvas *c, int top, int left)
{
    for (int y = 0; y < c->h; y++)
        for (int x = 0; x < c->w; x++) {
            int cell = y * c->w + x;
            if (!c->dots[cell]) continue;
            int lane = c->ink[cell] - 1;
            attr_t a = chart_lane_attr(lane);
            if (c->ascii) {
                mvaddch(top + y, left + x, (chtype)chart_lane_glyph(lane) | a);
            } else {
                wchar_t wc[2] = { (wchar_t)(BRAILLE_BASE + c->dots[cell]), 0 };
                cchar_t cc;
                setcchar(&cc, wc, a, (short)PAIR_NUMBER(a), NULL);
                mvadd_wch(top + y, left + x, &cc);
            }
        }
}

void chart_draw(ChartCanvas *c, const ChartScale *s, const Snap *snap, int axis, const char *title, int top,
                int rows, int cols)
{
    int pw = cols - CHART_LABEL_W, ph = rows - 1;
    mvhline(top, 0, c->ascii ? '-' : ACS_HLINE, cols);
    mvprintw(top, 1, " %s%s ", title, s->locked ? "  (y locked)" : "");
    for (int y = 0; y < ph; y++) mvaddch(top + 1 + y, CHART_LABEL_W - 1, c->ascii ? '|' : ACS_VLINE);
    mvprintw(top + 1, 0, "%+*.3g", CHART_LABEL_W - 2, s->half);
    if (ph >= 3) mvprintw(top + 1 + ph / 2, 0, "%*d", CHART_LABEL_W - 2, 0);
    mvprintw(top + ph, 0, "%+*.3g", CHART_LABEL_W - 2, -s->half);
    if (chart_canvas_resize(c, pw, ph, c->ascii)) return;
    plot_traces(c, s, snap, axis);
    put_canvas(c, top + 1, CHART_LABEL_W);
}

void chart_draw_time_axis(const Hist *h, int y, int cols, int ascii)
{
    double t0, t1;
    chart_window(h, &t0, &t1);
    int pw = cols - CHART_LABEL_W;
    mvhline(y, CHART_LABEL_W - 1, ascii ? '-' : ACS_HLINE, pw + 1);
    mvaddch(y, CHART_LABEL_W - 1, ascii ? '+' : ACS_LLCORNER);
    const char *unit = "t [s]";
    int unit_x = cols - (int)strlen(unit);
    for (double tick = ceil(t0 / TIME_TICK_S) * TIME_TICK_S; tick <= t1; tick += TIME_TICK_S) {
        int x = CHART_LABEL_W + (int)lround((tick - t0) / (t1 - t0) * (pw - 1));
        char label[16];
        int n = snprintf(label, sizeof label, "%.0f", tick);
        int lx = x - n / 2;
        mvaddch(y, x, ascii ? '+' : ACS_BTEE);
        if (lx + n < unit_x - 1 && lx >= CHART_LABEL_W) mvprintw(y + 1, lx, "%s", label);
    }
    mvprintw(y + 1, unit_x, "%s", unit);
}
