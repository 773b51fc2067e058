/*
 * cli.c -- the command line of every subcommand.
 *
 * A command declares what it takes as a static const table (cli.h): each
 * entry names an option, its kind and where its value goes, as an offset
 * into the command's own struct of arguments.  So the checks every option
 * needs (a value that is missing, a number that is not one or lies out of
 * range, an option nobody knows) are written once, here, worded the same
 * for every command, and a table reads as the list of what the command
 * takes.  cli_parse walks argv once and stops at the first mistake, as the
 * user typed it from the left.  What ties options together (run's --sweep
 * needs --jsonl) stays in the command, after the walk: a table says what
 * each option is, not how they combine.
 */
#include "cli.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>

#include "fields.h"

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

int cli_window(const char *cmd, const char *flag, const char *text, double *t0, double *t1)
{
    const char *colon = strchr(text, ':');
    char a[64];
    if (!colon || (size_t)(colon - text) >= sizeof a)
        return cli_fail(cmd, "%s \"%s\": T0:T1 in seconds, e.g. 2:6", flag, text);
    memcpy(a, text, (size_t)(colon - text));
    a[colon - text] = 0;
    if (cli_number(cmd, flag, a, 0, 1e9, t0) || cli_number(cmd, flag, colon + 1, 0, 1e9, t1)) return EXIT_INPUT;
    if (!(*t1 > *t0)) return cli_fail(cmd, "%s %s: T1 must come after T0", flag, text);
    return 0;
}

/* What was typed is the start of a name at least this long ("--ref" for
 * --reference, "calib" for calibrate): as close as a slip of one letter. */
#define NEAR_PREFIX 4

void cli_near_add(CliNear *near, const char *candidate)
{
    FieldSuggest one = { near->name, NULL, 0 };   /* its distance, if a typo's */
    size_t n = strlen(near->name);
    if (strcasecmp(near->name, candidate) == 0) one.best = candidate;   /* --JSON: the closest there is */
    else if (n >= NEAR_PREFIX && strncmp(near->name, candidate, n) == 0) one.best = candidate, one.dist = 1;
    else field_suggest(&one, candidate);
    if (!one.best || (near->n && one.dist > near->dist)) return;
    if (!near->n || one.dist < near->dist) near->n = 0, near->dist = one.dist;
    for (int i = 0; i < near->n; i++)
        if (strcmp(near->best[i], candidate) == 0) return;   /* a name met twice (a group's) */
    if (near->n < CLI_NEAR_MAX) near->best[near->n++] = candidate;
}

const char *cli_near_text(const CliNear *near, char *buf, size_t len)
{
    size_t used = 0;
    buf[0] = '\0';
    for (int i = 0; i < near->n && used < len; i++)
        used += (size_t)snprintf(buf + used, len - used, "%s%s", i == 0 ? "; did you mean " : i == near->n - 1 ? " or " : ", ",
                                 near->best[i]);
    if (near->n && used < len) snprintf(buf + used, len - used, "?");
    return buf;
}

int cli_is_help(const char *arg) { return strcmp(arg, "--help") == 0 || strcmp(arg, "-h") == 0; }

const CliOpt cli_scenario_options[] = {
    { "scenario", CLI_STR, .off = offsetof(CliScenario, path) },
    { "--set", CLI_LIST, .off = offsetof(CliScenario, sets), .max = CLI_MAX_SETS,
      .count = offsetof(CliScenario, nsets) },
    { "--trust", CLI_FLAG, .off = offsetof(CliScenario, trust) },
    { .kind = CLI_END },
};

/* "-" alone is not an option but a file name: stdin. */
static int is_option(const char *arg) { return arg[0] == '-' && arg[1]; }

/* The entry of table (or of a group in it) that takes arg, and in *base
 * the base its offsets count from; NULL when none does. */
static const CliOpt *find(const CliOpt *table, char **base, const char *arg)
{
    for (const CliOpt *o = table; o->kind != CLI_END; o++) {
        char *group_base = *base + o->off;
        const CliOpt *g = o->kind == CLI_GROUP ? find(o->group, &group_base, arg) : NULL;
        if (g) {
            *base = group_base;
            return g;
        }
        if (o->kind != CLI_GROUP && (is_option(arg) ? strcmp(o->name, arg) == 0 : o->name[0] != '-')) return o;
    }
    return NULL;
}

/* Every option of table and its groups, as candidates for what was typed. */
static void near_options(const CliOpt *table, CliNear *near)
{
    for (const CliOpt *o = table; o->kind != CLI_END; o++)
        if (o->kind == CLI_GROUP) near_options(o->group, near);
        else if (o->name[0] == '-') cli_near_add(near, o->name);
}

/* The values an option takes after it. */
static int nvalues(const CliOpt *o)
{
    if (o->kind == CLI_FLAG) return 0;
    return o->kind == CLI_CALL && o->nvalues > 1 ? o->nvalues : 1;
}

/* Stores what o takes from vals into the struct at base. */
static int take(const char *cmd, const CliOpt *o, char *base, char *const *vals)
{
    char *at = base + o->off;
    double v;
    switch (o->kind) {
    case CLI_FLAG:
        *(int *)at = 1;
        return 0;
    case CLI_STR:
        *(const char **)at = vals[0];
        return 0;
    case CLI_LIST: {
        int *n = (int *)(base + o->count);
        if (*n == o->max) return cli_fail(cmd, "at most %d %s options", o->max, o->name);
        ((char **)at)[(*n)++] = vals[0];
        return 0;
    }
    case CLI_CALL:
        return o->call(cmd, o, vals, at);
    default:      /* a number */
        break;
    }
    if (cli_number(cmd, o->name, vals[0], o->lo, o->hi, &v)) return EXIT_INPUT;
    if (o->kind == CLI_WHOLE && v != floor(v))
        return cli_fail(cmd, "%s: \"%s\" is not a whole number", o->name, vals[0]);
    if (o->kind == CLI_NUM) *(double *)at = v;
    else if (o->kind == CLI_LONG) *(long *)at = (long)v;
    else *(int *)at = (int)v;
    return 0;
}

int cli_parse(const char *cmd, const char *usage, const CliOpt *table, int argc, char **argv, void *base)
{
    const char *positional = NULL;    /* the first positional argument, for "one ... at a time" */
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        char *level = base;     /* what the entry's offsets count from */
        if (cli_is_help(a)) {
            fputs(usage, stdout);
            return CLI_HELPED;
        }
        const CliOpt *o = find(table, &level, a);
        int option = is_option(a), rc;
        if (!o && option) {
            CliNear near = { a, { NULL }, 0, 0 };
            char hint[128];
            near_options(table, &near);
            return cli_fail(cmd, "unknown option \"%s\"%s", a, cli_near_text(&near, hint, sizeof hint));
        }
        if (!o) return cli_fail(cmd, "unexpected argument \"%s\"", a);
        int n = option ? nvalues(o) : 0;
        if (argc - 1 - i < n)
            return n > 1 ? cli_fail(cmd, "%s needs %d values", a, n) : cli_fail(cmd, "%s needs a value", a);
        if (!option && positional && o->kind != CLI_LIST && o->kind != CLI_CALL)
            return cli_fail(cmd, "one %s at a time (got \"%s\" and \"%s\")", o->name, positional, a);
        if (!option && !positional) positional = a;
        /* an option's values follow it; a positional argument is its own */
        if ((rc = take(cmd, o, level, argv + i + option))) return rc;
        i += n;
    }
    return 0;
}

int cli_checked(int rc)
{
    if (fflush(stdout) == 0 && !ferror(stdout)) return rc;
    fprintf(stderr, "cablab: writing the output failed: %s\n", errno ? strerror(errno) : "write error");
    return rc ? rc : EXIT_INPUT;
}

int cli_same_file(const char *out, const char *path)
{
    struct stat a, b;
    return out && strcmp(out, "-") && stat(out, &a) == 0 && stat(path, &b) == 0 && a.st_dev == b.st_dev &&
           a.st_ino == b.st_ino;
}
