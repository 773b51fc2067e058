/* test_cli_parse.c -- the option parser every command uses (cli.h): each
 * kind takes what it should, and each mistake (a missing value, a number
 * out of range or not one, a fraction where a whole number goes, an
 * unknown option, a second positional argument, a full list, what a
 * callback refuses) is refused with EXIT_INPUT and one line on stderr
 * naming the option, nothing on stdout. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "testutil.h"

#define MAX_LIST 2

typedef struct Args {
    CliScenario sc;
    int flag, count;
    const char *str, *pair[2];
    double num;
    long big;
    char *list[MAX_LIST];
    int nlist;
} Args;

/* Takes two values, and refuses "no" as the first. */
static int pair(const char *cmd, const CliOpt *opt, char *const *vals, void *at)
{
    Args *a = at;
    if (strcmp(vals[0], "no") == 0) return cli_fail(cmd, "%s: not \"%s\"", opt->name, vals[0]);
    a->pair[0] = vals[0];
    a->pair[1] = vals[1];
    return 0;
}

static const CliOpt options[] = {
    { .kind = CLI_GROUP, .off = offsetof(Args, sc), .group = cli_scenario_options },
    { "--flag", CLI_FLAG, .off = offsetof(Args, flag) },
    { "--str", CLI_STR, .off = offsetof(Args, str) },
    { "--num", CLI_NUM, .off = offsetof(Args, num), .lo = 0, .hi = 10 },
    { "-n", CLI_INT, .off = offsetof(Args, count), .lo = 1, .hi = 100 },
    { "--big", CLI_LONG, .off = offsetof(Args, big), .lo = 0, .hi = 1e12 },
    { "--whole", CLI_WHOLE, .off = offsetof(Args, count), .lo = 1, .hi = 100 },
    { "--list", CLI_LIST, .off = offsetof(Args, list), .max = MAX_LIST, .count = offsetof(Args, nlist) },
    { "--pair", CLI_CALL, .nvalues = 2, .call = pair },
    { .kind = CLI_END },
};

/* The same without a positional entry. */
static const CliOpt no_positional[] = {
    { "--flag", CLI_FLAG, .off = offsetof(Args, flag) },
    { .kind = CLI_END },
};

static const char usage[] = "usage: cablab test [SCENARIO] [--flag] ...\n";

/* What one parse printed. */
static char out_text[1024], err_text[1024];

static void slurp(FILE *f, char *buf, size_t len)
{
    size_t n;
    rewind(f);
    n = fread(buf, 1, len - 1, f);
    buf[n] = '\0';
    fclose(f);
}

/* Parses the NULL-ended words (after the command name) into *a, fresh,
 * with stdout and stderr caught in out_text and err_text. */
static int parse_with(const CliOpt *table, Args *a, const char *const *words)
{
    char *argv[32] = { "test" };
    int argc = 1;
    while (words[argc - 1]) argv[argc] = (char *)words[argc - 1], argc++;
    memset(a, 0, sizeof *a);
    FILE *out = tmpfile(), *err = tmpfile();
    int saved_out = dup(STDOUT_FILENO), saved_err = dup(STDERR_FILENO);
    fflush(stdout);
    fflush(stderr);
    dup2(fileno(out), STDOUT_FILENO);
    dup2(fileno(err), STDERR_FILENO);
    int rc = cli_parse("test", usage, table, argc, argv, a);
    fflush(stdout);
    fflush(stderr);
    dup2(saved_out, STDOUT_FILENO);
    dup2(saved_err, STDERR_FILENO);
    close(saved_out);
    close(saved_err);
    slurp(out, out_text, sizeof out_text);
    slurp(err, err_text, sizeof err_text);
    return rc;
}

#define PARSE(a, ...) parse_with(options, (a), (const char *const[]){ __VA_ARGS__, NULL })

/* The words must be refused: EXIT_INPUT, one line on stderr in the
 * common form holding want, nothing on stdout. */
static void refused(const CliOpt *table, const char *want, const char *const *words)
{
    Args a;
    int rc = parse_with(table, &a, words);
    char *nl = strchr(err_text, '\n');
    CHECK(rc == EXIT_INPUT, "%s: status %d, want %d", want, rc, EXIT_INPUT);
    CHECK(strstr(err_text, want) != NULL, "message \"%s\" lacks \"%s\"", err_text, want);
    CHECK(strncmp(err_text, "cablab test: ", 13) == 0 && strstr(err_text, " (try `cablab test --help`)\n"),
          "the common form: \"%s\"", err_text);
    CHECK(nl && nl[1] == '\0', "one line: \"%s\"", err_text);
    CHECK(out_text[0] == '\0', "nothing on stdout: \"%s\"", out_text);
    printf("  refused: %s", err_text);
}

static void test_kinds(void)
{
    Args a;
    printf("every kind takes its value\n");
    int rc = PARSE(&a, "--flag", "--str", "text", "--num", "2.5", "-n", "3.9", "--big", "1e10", "--list", "x",
                   "--list", "y", "--pair", "p", "q", "s.lua", "--set", "k=v", "--trust");
    CHECK(rc == 0 && err_text[0] == '\0', "accepted: %d %s", rc, err_text);
    CHECK(a.flag == 1 && a.str && strcmp(a.str, "text") == 0, "flag and string");
    CHECK(a.num == 2.5 && a.count == 3 && a.big == 10000000000L, "numbers: %g %d %ld (a fraction dropped)", a.num,
          a.count, a.big);
    CHECK(a.nlist == 2 && strcmp(a.list[0], "x") == 0 && strcmp(a.list[1], "y") == 0, "the list in order");
    CHECK(a.pair[0] && strcmp(a.pair[0], "p") == 0 && strcmp(a.pair[1], "q") == 0, "a callback's two values");
    CHECK(a.sc.path && strcmp(a.sc.path, "s.lua") == 0 && a.sc.nsets == 1 && strcmp(a.sc.sets[0], "k=v") == 0 &&
          a.sc.trust, "the scenario group");

    rc = PARSE(&a, "--whole", "4", "--str", "a", "--str", "b", "--flag", "--flag");
    CHECK(rc == 0 && a.count == 4 && strcmp(a.str, "b") == 0 && a.flag == 1, "a whole number; the last value counts");

    rc = PARSE(&a, "--str", "--flag");
    CHECK(rc == 0 && strcmp(a.str, "--flag") == 0 && !a.flag, "a value that looks like an option is a value");

    rc = PARSE(&a, "-");
    CHECK(rc == 0 && a.sc.path && strcmp(a.sc.path, "-") == 0, "\"-\" alone is a positional argument (stdin)");

    rc = parse_with(no_positional, &a, (const char *const[]){ NULL });
    CHECK(rc == 0 && !a.flag, "no arguments");
}

static void test_help(void)
{
    Args a;
    printf("--help and -h print the usage, wherever the walk meets them\n");
    CHECK(PARSE(&a, "--help") == CLI_HELPED && strcmp(out_text, usage) == 0 && !err_text[0], "--help");
    CHECK(PARSE(&a, "--flag", "-h", "--bogus") == CLI_HELPED && strcmp(out_text, usage) == 0, "-h before a mistake");
    CHECK(PARSE(&a, "--str", "--help") == 0 && !out_text[0] && strcmp(a.str, "--help") == 0, "--help as a value");
}

/* Mistakes, each with what its message must hold; the first mistake of a
 * command line is the one reported. */
static const struct {
    const char *want, *words[8];
} mistakes[] = {
    { "--str needs a value", { "--str" } },
    { "--num needs a value", { "s.lua", "--num" } },
    { "--set needs a value", { "--set" } },
    { "--pair needs 2 values", { "--pair", "p" } },
    { "--num: 11 is out of range [0, 10]", { "--num", "11" } },
    { "--num: -1 is out of range [0, 10]", { "--num", "-1" } },
    { "-n: 0.5 is out of range [1, 100]", { "-n", "0.5" } },
    { "--num: \"x\" is not a number", { "--num", "x", "--bogus" } },
    { "--num: \"1e999\" is not a number", { "--num", "1e999" } },
    { "--num: \"nan\" is not a number", { "--num", "nan" } },
    { "--num: \"\" is not a number", { "--num", "" } },
    { "--num: \"2x\" is not a number", { "--num", "2x" } },
    { "--whole: \"2.5\" is not a whole number", { "--whole", "2.5" } },
    { "unknown option \"--bogus\"", { "--bogus", "--help" } },
    { "unknown option \"--fla\"; did you mean --flag?", { "--fla" } },
    { "unknown option \"--FLAG\"; did you mean --flag?", { "--FLAG" } },
    { "unknown option \"--st\"; did you mean --set or --str?", { "--st", "k=v" } },
    { "unknown option \"--bogus\" (try", { "--bogus" } },
    { "unknown option \"--whol\"; did you mean --whole?", { "--whol", "3" } },
    { "unknown option \"--tru\"; did you mean --trust?", { "--tru" } },
    { "unknown option \"-x\"", { "s.lua", "-x", "1" } },
    { "one scenario at a time (got \"a.lua\" and \"b.lua\")", { "a.lua", "--flag", "b.lua" } },
    { "at most 2 --list options", { "--list", "a", "--list", "b", "--list", "c" } },
    { "--pair: not \"no\"", { "--pair", "no", "q" } },
};

static void test_refused(void)
{
    printf("mistakes, each named\n");
    for (size_t k = 0; k < sizeof mistakes / sizeof mistakes[0]; k++)
        refused(options, mistakes[k].want, mistakes[k].words);
    refused(no_positional, "unexpected argument \"s.lua\"", (const char *const[]){ "--flag", "s.lua", NULL });
    refused(no_positional, "unknown option \"--set\"", (const char *const[]){ "--set", "k=v", NULL });
}

int main(void)
{
    test_kinds();
    test_help();
    test_refused();
    return tu_done("test_cli_parse");
}
