/*
 * progress.c -- see progress.h.  The line is built whole, cut to the
 * terminal's width, and written with one fprintf, padded with blanks over
 * what a longer line before it left.
 */
#include "progress.h"

#include <assert.h>
#include <stdio.h>
#include <sys/ioctl.h>
#include <time.h>
#include <unistd.h>

/* Ten drawings a second: the eye sees it move, the terminal is not flooded
 * by a sweep of short runs. */
#define PROGRESS_EVERY_S 0.1
/* Times above this are given in minutes. */
#define MINUTES_FROM_S 120.0
#define LINE_MAX 256

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* "4.2 s", "37 s", "12 min". */
static void duration_text(char *buf, size_t len, double s)
{
    if (s >= MINUTES_FROM_S) snprintf(buf, len, "%.0f min", s / 60);
    else snprintf(buf, len, s < 10 ? "%.1f s" : "%.0f s", s);
}

void progress_begin(Progress *p, const char *cmd, const char *unit)
{
    assert(cmd && unit);
    *p = (Progress){ .cmd = cmd, .unit = unit, .on = isatty(STDERR_FILENO), .t0 = now_s() };
}

/* Writes text over the line, blanking what is left of a longer one. */
static void draw(Progress *p, const char *text, int n, const char *end)
{
    fprintf(stderr, "\r%s%*s%s", text, p->shown > n ? p->shown - n : 0, "", end);
    p->shown = *end ? 0 : n;
}

void progress_update(Progress *p, long done, long n, const char *detail)
{
    p->done = done, p->n = n;
    if (!p->on) return;
    double t = now_s();
    if (p->shown && t - p->last < PROGRESS_EVERY_S && !(n > 0 && done >= n)) return;
    char line[LINE_MAX], took[32], left[32];
    int k = snprintf(line, sizeof line, "cablab %s: %s %ld", p->cmd, p->unit, done);
    if (n > 0 && k < (int)sizeof line) k += snprintf(line + k, sizeof line - (size_t)k, "/%ld", n);
    if (detail && k < (int)sizeof line) k += snprintf(line + k, sizeof line - (size_t)k, ", %s", detail);
    duration_text(took, sizeof took, t - p->t0);
    if (k < (int)sizeof line) k += snprintf(line + k, sizeof line - (size_t)k, ", %s elapsed", took);
    if (n > 0 && done > 0 && done < n && k < (int)sizeof line) {
        duration_text(left, sizeof left, (t - p->t0) * (double)(n - done) / (double)done);
        k += snprintf(line + k, sizeof line - (size_t)k, ", ~%s left", left);
    }
    if (k >= (int)sizeof line) k = (int)sizeof line - 1;
    struct winsize ws;
    /* a line the terminal wraps cannot be rewritten by \r: cut it to fit */
    if (ioctl(STDERR_FILENO, TIOCGWINSZ, &ws) == 0 && ws.ws_col > 1 && k >= ws.ws_col) line[k = ws.ws_col - 1] = '\0';
    draw(p, line, k, "");
    p->last = t;
}

void progress_clear(Progress *p)
{
    if (!p->on || !p->shown) return;
    draw(p, "", 0, "");
    fputc('\r', stderr);
}

void progress_end(Progress *p)
{
    if (!p->on || (!p->shown && !p->done)) return;
    char line[LINE_MAX], took[32];
    duration_text(took, sizeof took, now_s() - p->t0);
    int k = snprintf(line, sizeof line, "cablab %s: %ld %s%s in %s", p->cmd, p->done, p->unit,
                     p->done == 1 ? "" : "s", took);
    draw(p, line, k < (int)sizeof line ? k : (int)sizeof line - 1, "\n");
    p->done = 0;
}
