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

CliCommon cli_common(const char *arg, const char *usage, int *json)
{
    if (cli_is_help(arg)) {
        fputs(usage, stdout);
        return CLI_HELP;
    }
    if (strcmp(arg, "--json") != 0) return CLI_OWN;
    *json = 1;
    return CLI_JSON;
}

int cli_scenario_arg(const char *cmd, CliScenario *s, int argc, char **argv, int *i)
{
    const char *a = argv[*i];
    if (strcmp(a, "--trust") == 0) {
        s->trust = 1;
    } else if (strcmp(a, "--set") == 0) {
        if (*i + 1 >= argc) return cli_fail(cmd, "--set needs a value"), -1;
        if (s->nsets == CLI_MAX_SETS) return cli_fail(cmd, "at most %d --set options", CLI_MAX_SETS), -1;
        s->sets[s->nsets++] = argv[++*i];
    } else if (a[0] == '-') {
        return 0;
    } else if (s->path) {
        return cli_fail(cmd, "one scenario at a time (got \"%s\" and \"%s\")", s->path, a), -1;
    } else {
        s->path = a;
    }
    return 1;
}
