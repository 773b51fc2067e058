/*
 * cli.h -- what the subcommands share: exit statuses, option parsing
 * helpers and one way of reporting a bad command line.
 */
#ifndef CABLAB_CLI_H
#define CABLAB_CLI_H

#include "scenario.h"
#include "status.h"


/* Prints "cablab CMD: message (try `cablab CMD --help`)" on stderr and
 * returns EXIT_INPUT. */
int cli_fail(const char *cmd, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* Parses a finite number into *v; on failure reports "--flag: ..." and
 * returns -1. */
int cli_number(const char *cmd, const char *flag, const char *text, double lo, double hi, double *v);

/* 1 if argv[i] is "--help" or "-h". */
int cli_is_help(const char *arg);

/* The head every option loop shares, for one argument: --help or -h
 * prints usage (CLI_HELP: the command then returns EXIT_OK), --json sets
 * *json (CLI_JSON); anything else is the command's own (CLI_OWN). */
typedef enum { CLI_OWN, CLI_HELP, CLI_JSON } CliCommon;
CliCommon cli_common(const char *arg, const char *usage, int *json);

/* What the commands that read one scenario file share: the SCENARIO
 * argument, --set KEY=VALUE and --trust. */
#define CLI_MAX_SETS 64
typedef struct CliScenario {
    const char *path;            /* NULL until given */
    char *sets[CLI_MAX_SETS];
    int nsets, trust;
} CliScenario;

/* Takes argv[*i] when it is one of those (advancing *i past its value):
 * returns 1, 0 when argv[*i] is something else, or -1 after reporting a
 * bad one with cli_fail. */
int cli_scenario_arg(const char *cmd, CliScenario *s, int argc, char **argv, int *i);

/* The commands. */
int cmd_run(int argc, char **argv);
int cmd_merge(int argc, char **argv);
int cmd_modes(int argc, char **argv);
int cmd_road(int argc, char **argv);
int cmd_bench(int argc, char **argv);
int cmd_tune(int argc, char **argv);
int cmd_fuzzy(int argc, char **argv);
int cmd_validate(int argc, char **argv);
int cmd_calibrate(int argc, char **argv);
int cmd_fields(int argc, char **argv);
int cmd_frf(int argc, char **argv);
int cmd_psd(int argc, char **argv);
int cmd_lab(int argc, char **argv);

#endif
