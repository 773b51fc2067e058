/*
 * cli.h -- what the subcommands share: exit statuses, one option parser
 * over a table of what each command takes, and one way of reporting a bad
 * command line.
 */
#ifndef CABLAB_CLI_H
#define CABLAB_CLI_H

#include <stddef.h>

#include "scenario.h"
#include "status.h"


/* Prints "cablab CMD: message (try `cablab CMD --help`)" on stderr and
 * returns EXIT_INPUT. */
int cli_fail(const char *cmd, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* Parses a finite number into *v; on failure reports "--flag: ..." and
 * returns -1. */
int cli_number(const char *cmd, const char *flag, const char *text, double lo, double hi, double *v);

/* Parses "T0:T1" (seconds, T0 < T1) into *t0 and *t1; on failure reports
 * "FLAG ..." and returns EXIT_INPUT. */
int cli_window(const char *cmd, const char *flag, const char *text, double *t0, double *t1);

/* The names closest to a misspelt one, for "did you mean": feed every
 * candidate to cli_near_add, then cli_near_text.  Candidates are kept, not
 * copied: they must outlive the CliNear.  Close means the same letters in
 * another case, the start of the name ("--ref" for --reference), or a
 * typo's few letters (field_suggest's rule); every
 * candidate as close as the closest is kept, up to CLI_NEAR_MAX ("--seed
 * or --set"). */
#define CLI_NEAR_MAX 3
typedef struct CliNear {
    const char *name;                  /* what was typed */
    const char *best[CLI_NEAR_MAX];
    int n, dist;
} CliNear;
void cli_near_add(CliNear *near, const char *candidate);

/* "; did you mean run?" ("; did you mean --seed or --set?"), or "" when
 * nothing was close; in buf, which it returns. */
const char *cli_near_text(const CliNear *near, char *buf, size_t len);

/* 1 if argv[i] is "--help" or "-h". */
int cli_is_help(const char *arg);

/* 1 when the output name out (may be NULL; "-" is stdout) names the
 * existing file at path: an output that would replace one of the inputs. */
int cli_same_file(const char *out, const char *path);

/* rc, or EXIT_INPUT with a message when what went to stdout could not be
 * written (a full disk, a closed pipe): every process that writes a
 * command's result ends through it (main, a contained run's process). */
int cli_checked(int rc);

/* ---- the option table ------------------------------------------------ */

/* What an entry takes and what it stores at its offset.  The numbers are
 * checked against [lo, hi] by cli_number; CLI_INT and CLI_LONG drop a
 * fraction, as the options always have (-j 2.5 is -j 2), CLI_WHOLE
 * refuses one. */
typedef enum {
    CLI_END,        /* ends a table */
    CLI_FLAG,       /* no value: int, set to 1 */
    CLI_STR,        /* const char *: the value (the last one given counts) */
    CLI_NUM,        /* double */
    CLI_INT,        /* int */
    CLI_LONG,       /* long */
    CLI_WHOLE,      /* int */
    CLI_LIST,       /* char *[max]: every value in order, their number in the int at count */
    CLI_CALL,       /* call checks and stores the value(s) itself */
    CLI_GROUP,      /* the entries of group, their offsets counted from off */
} CliKind;

typedef struct CliOpt CliOpt;

/* Takes the values of opt (vals[0], ... vals[nvalues - 1]); at is the base
 * of the table plus opt->off.  Returns 0, or the status of cli_fail after
 * reporting a bad value. */
typedef int (*CliCall)(const char *cmd, const CliOpt *opt, char *const *vals, void *at);

/* One entry.  name is the option ("--csv", "-j"); a name without a dash is
 * the positional argument (a word not starting with "-", or "-" alone,
 * which names stdin), and the name is what messages call it ("scenario").
 * A table has at most one positional entry; of a kind other than CLI_LIST
 * and CLI_CALL it takes one argument. */
struct CliOpt {
    const char *name;
    CliKind kind;
    size_t off;               /* of the target, from the base cli_parse is given */
    double lo, hi;            /* the numbers' range */
    int max;                  /* CLI_LIST: room in the array */
    size_t count;             /* CLI_LIST: offset of the int that counts the values */
    int nvalues;              /* CLI_CALL: values after the option when more than one */
    CliCall call;             /* CLI_CALL */
    const char *extra;        /* CLI_CALL: a constant for call (road: the scenario path) */
    const CliOpt *group;      /* CLI_GROUP */
};

/* What cli_parse returns after printing the usage for --help or -h: the
 * command then ends with EXIT_OK. */
#define CLI_HELPED (-1)

/* Walks argv[1..argc-1] once, left to right: --help or -h prints usage
 * and ends the walk (CLI_HELPED); every other argument goes to its entry of
 * table, whose targets lie in the struct at base.  An option's values are
 * the arguments after it, whatever they look like.  Stops at the first
 * mistake (an unknown option, a missing value, a number that is not one or
 * lies out of range, a second positional argument, what a CLI_CALL
 * refuses) and returns EXIT_INPUT after cli_fail has named the option and
 * the value; 0 when all was taken.  Targets keep what the command put
 * there until an option sets them: defaults go in before the call. */
int cli_parse(const char *cmd, const char *usage, const CliOpt *table, int argc, char **argv, void *base);

/* What the commands that read one scenario file share: the SCENARIO
 * argument, --set KEY=VALUE and --trust, as the CLI_GROUP entry
 * { .kind = CLI_GROUP, .off = offsetof(Args, scenario), .group = cli_scenario_options }. */
#define CLI_MAX_SETS 64
typedef struct CliScenario {
    const char *path;            /* NULL until given */
    char *sets[CLI_MAX_SETS];
    int nsets, trust;
} CliScenario;
extern const CliOpt cli_scenario_options[];

/* The commands. */
int cmd_run(int argc, char **argv);
int cmd_bound(int argc, char **argv);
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
int cmd_grade(int argc, char **argv);
int cmd_plot(int argc, char **argv);

#endif
