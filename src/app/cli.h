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

/* The commands. */
int cmd_run(int argc, char **argv);
int cmd_merge(int argc, char **argv);
int cmd_modes(int argc, char **argv);
int cmd_road(int argc, char **argv);
int cmd_bench(int argc, char **argv);
int cmd_tune(int argc, char **argv);
int cmd_fuzzy(int argc, char **argv);
int cmd_validate(int argc, char **argv);

#endif
