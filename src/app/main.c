/*
 * main.c -- the `cablab` program: picks the subcommand.
 *
 * Each command parses its own options and owns its --help, so this file is
 * only the table below.  `cablab` alone opens the TUI on the default
 * scenario.
 */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "termguard.h"
#include "tui.h"

typedef struct Command {
    const char *name;
    int (*run)(int argc, char **argv);
    const char *summary;
} Command;

static int cmd_tui(int argc, char **argv) { return tui_main(argc, argv); }

static const Command commands[] = {
    { "tui", cmd_tui, "the live terminal workbench (the default)" },
    { "run", cmd_run, "a scenario headless: table, JSON or CSV of every controller" },
    { "merge", cmd_merge, "the JSON lines of a sweep or its shards, as the grid's table" },
    { "bound", cmd_bound, "the clairvoyant semi-active optimum on a scenario's road" },
    { "tune", cmd_tune, "find controller gains by Nelder-Mead on the ride objective" },
    { "fuzzy", cmd_fuzzy, "export the fuzzy PID system to fuzzylite FLL, or evaluate it" },
    { "bench", cmd_bench, "performance figures: steps/s, real-time factors, QP times" },
    { "modes", cmd_modes, "natural frequencies and damping of the linearised truck" },
    { "road", cmd_road, "an ISO 8608 road profile as CSV, and its PSD" },
    { "validate", cmd_validate, "the passive model against a measured cab acceleration" },
    { "calibrate", cmd_calibrate, "fit vehicle parameters to measured RMS at several speeds" },
    { "fields", cmd_fields, "every scenario setting --set takes, with range and unit" },
    { "psd", cmd_psd, "Welch PSD of every controller's cab accelerations on one road" },
    { "frf", cmd_frf, "frequency responses of the linearised truck, road to cab" },
    { "lab", cmd_lab, "where a lab starts, and its answer key computed now" },
    { "grade", cmd_grade, "a student's controller on a lab's rubric, on roads it has not seen" },
    { "plot", cmd_plot, "the figure of a CSV time series: the TUI's export or run --csv" },
};
#define NCOMMANDS (sizeof commands / sizeof commands[0])

static void usage(FILE *f)
{
    fprintf(f, "usage: cablab [COMMAND] [ARGS]\n\n"
               "cablab simulates a ten-degree-of-freedom truck with a semi-active cab\n"
               "suspension on ISO 8608 roads and compares cab mount controllers.\n\ncommands:\n");
    for (size_t i = 0; i < NCOMMANDS; i++) fprintf(f, "  %-9s %s\n", commands[i].name, commands[i].summary);
    fprintf(f, "\n  cablab COMMAND --help   help on one command\n"
               "  cablab --version        the version\n");
}

static int dispatch(int argc, char **argv)
{
    if (argc < 2) {
        char *tui_argv[] = { "tui", NULL };
        return tui_main(1, tui_argv);
    }
    if (cli_is_help(argv[1])) {
        usage(stdout);
        return EXIT_OK;
    }
    if (strcmp(argv[1], "--version") == 0) {
        printf("cablab %s\n", CABLAB_VERSION);
        return EXIT_OK;
    }
    for (size_t i = 0; i < NCOMMANDS; i++)
        if (strcmp(argv[1], commands[i].name) == 0) return commands[i].run(argc - 1, argv + 1);
    CliNear near = { argv[1], { NULL }, 0, 0 };
    char hint[128];
    for (size_t i = 0; i < NCOMMANDS; i++) cli_near_add(&near, commands[i].name);
    fprintf(stderr, "cablab: unknown command \"%s\"%s (try `cablab --help`)\n", argv[1],
            cli_near_text(&near, hint, sizeof hint));
    return EXIT_INPUT;
}

int main(int argc, char **argv)
{
    /* the TUI writes its screen to stdout with escape sequences of its own */
    term_guard(argc >= 2 && strcmp(argv[1], "tui") != 0);
    return cli_checked(dispatch(argc, argv));
}
