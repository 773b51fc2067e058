/*
 * tui.h -- the live terminal workbench (`cablab` and `cablab tui`).
 *
 * tui_main parses its own command line, argv[0] being "tui":
 *   cablab tui [SCENARIO] [--ascii] [--trust] [--help]
 * and runs until q (exit 0).  It returns an exit status of status.h: 2
 * for a bad command line or a scenario that does not load, 3 for a script
 * error.  The terminal is restored on every way out.
 */
#ifndef CABLAB_TUI_H
#define CABLAB_TUI_H

int tui_main(int argc, char **argv);

#endif
