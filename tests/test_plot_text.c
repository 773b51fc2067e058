/* test_plot_text.c -- what the plot engine hands gnuplot, without gnuplot:
 * a name becomes one string literal whatever it holds (quotes doubled,
 * line ends gone, cut short still closed), the file name decides the
 * terminal, and the traces' colours are distinct and never grey. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plot.h"
#include "testutil.h"

/* 1 when q is one gnuplot single-quoted literal: quoted at both ends,
 * every quote inside doubled, no line end. */
static int one_literal(const char *q)
{
    size_t n = strlen(q);
    if (n < 2 || q[0] != '\'' || q[n - 1] != '\'' || strpbrk(q, "\r\n")) return 0;
    for (size_t i = 1; i + 1 < n; i++)
        if (q[i] == '\'') {
            if (i + 2 >= n || q[i + 1] != '\'') return 0;   /* its pair inside, not the closing quote */
            i++;
        }
    return 1;
}

int main(void)
{
    char buf[64], err[256] = "";
    CHECK(strcmp(plot_quote("mpc", buf, sizeof buf), "'mpc'") == 0, "a plain name");
    CHECK(strcmp(plot_quote("o'brien\nx", buf, sizeof buf), "'o''brien x'") == 0, "quote doubled, line end a "
                                                                                   "space: %s", buf);
    /* cut short at every length, with quotes where a cut may fall */
    const char *nasty = "''''''''''''''''''''''''''''''''''''''''''''''''''''''''''''''''''''";
    for (size_t len = 3; len <= sizeof buf; len++) {
        plot_quote(nasty, buf, len);
        CHECK(strlen(buf) < len && one_literal(buf), "cut to %zu bytes: %s", len, buf);
    }
    CHECK(strcmp(plot_quote("x", buf, 2), "''") == 0, "no room: the empty literal");

    CHECK(plot_check_path("a.png", err, sizeof err) == 0 && plot_check_path("a.svg", err, sizeof err) == 0 &&
              plot_check_path("dir/a.pdf", err, sizeof err) == 0,
          "png, svg, pdf");
    CHECK(plot_check_path("a.jpg", err, sizeof err) == -1 && strstr(err, "--plot a.jpg"), "jpg refused: %s", err);
    CHECK(plot_check_path("png", err, sizeof err) == -1, "an extension alone is no name");

    for (int i = 0; i < 10; i++) {
        unsigned r, g, b;
        const char *c = plot_colour(i);
        CHECK(sscanf(c, "#%2x%2x%2x", &r, &g, &b) == 3 && !(r == g && g == b), "colour %d %s is no grey", i, c);
        for (int k = 0; k < i; k++) CHECK(strcmp(c, plot_colour(k)) != 0, "colours %d and %d differ", i, k);
    }
    return tu_done("test_plot_text");
}
