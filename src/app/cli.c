/*
 * cli.c -- shared command-line helpers.
 */
#include "cli.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int cli_fail(const char *cmd, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fprintf(stderr, "cablab %s: ", cmd);
    vfprintf(stderr, fmt, ap);
    fprintf(stderr, " (try `cablab %s --help`)\n", cmd);
    va_end(ap);
    return EXIT_INPUT;
}

int cli_number(const char *cmd, const char *flag, const char *text, double lo, double hi, double *v)
{
    char *end;
    if (!text) {
        cli_fail(cmd, "%s needs a value", flag);
        return -1;
    }
    errno = 0;
    *v = strtod(text, &end);
    if (end == text || *end || errno == ERANGE || !isfinite(*v)) {
        cli_fail(cmd, "%s: \"%s\" is not a number", flag, text);
        return -1;
    }
    if (*v < lo || *v > hi) {
        cli_fail(cmd, "%s: %g is out of range [%g, %g]", flag, *v, lo, hi);
        return -1;
    }
    return 0;
}

int cli_is_help(const char *arg) { return strcmp(arg, "--help") == 0 || strcmp(arg, "-h") == 0; }
