/*
 * termguard.h -- the program's own output streams, made safe for a
 * terminal.
 *
 * A message names files and quotes arguments, and those are anyone's
 * bytes: a shard from a colleague's archive named with an OSC 52 sequence,
 * an argument pasted from a web page.  Rather than trust every one of the
 * hundred places that print a name to escape it, the streams escape what
 * passes through them: term_guard replaces stderr, always, and stdout when
 * it is a terminal, by streams that write every byte a terminal would obey
 * as a Lua escape (script_escape_text: "\27", "\u{9B}", "\255"), and let
 * through text, newlines, tabs and the carriage returns of a progress
 * line.  Data on stdout that is not a terminal (a CSV, JSON lines) is
 * left as it is.
 *
 * Thread rules: call it once, first thing, before any thread starts.
 */
#ifndef CABLAB_TERMGUARD_H
#define CABLAB_TERMGUARD_H

/* Guards stderr, and stdout too when it is a terminal and with_stdout is
 * set (not for the TUI, whose screen is written with escape sequences).
 * A stream that cannot be made stays as it was. */
void term_guard(int with_stdout);

#endif
