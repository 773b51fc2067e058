/*
 * sandbox_io.h -- how the sandbox reads source files, and how it shows a
 * script's text to a person.
 *
 * A source file comes from anywhere: it is opened without blocking, must be
 * a regular file of bounded size and is loaded as text only.  A script's
 * text may hold bytes a terminal would obey: they are written as escapes.
 */
#ifndef CABLAB_SANDBOX_IO_H
#define CABLAB_SANDBOX_IO_H

#include <stddef.h>
#include <stdio.h>

#include <lua.h>

/* ---- files ------------------------------------------------------------- */

/* A source file larger than this is not a scenario or a plugin. */
#define SANDBOX_MAX_SOURCE (16u << 20)

/* Opens path for reading as a source file: never blocking (a FIFO), never
 * a device, at most SANDBOX_MAX_SOURCE bytes, and with nofollow not through
 * a symbolic link in its last component.  Returns the descriptor, or -1
 * with *why set to a reason for a message. */
int sandbox_open_source(const char *path, int nofollow, const char **why);

/* Loads the file at path as text (never bytecode) with chunk name "@name"
 * and the table at env_idx as its _ENV; pushes the function.  Returns
 * LUA_OK, LUA_ERRFILE (message pushed) when the file cannot be read, or the
 * status of luaL_loadbufferx (message pushed). */
int sandbox_load_file(lua_State *L, const char *path, const char *name, int nofollow, int env_idx);

/* Resolves path (realpath) into real and checks that it lies inside one of
 * the directories roots[0..n-1] (each resolved too, "" being the current
 * dir; NULL or missing ones are skipped).  Returns 0 when inside, 1 when
 * outside, -1 when path cannot be resolved (errno). */
int sandbox_path_inside(const char *path, const char *const *roots, int n, char *real, size_t len);

/* ---- text --------------------------------------------------------------- */

/* Copies src into dst (always NUL-terminated) with the bytes a terminal
 * would obey written as Lua escapes: control characters other than \n and
 * \t become "\27", C1 controls (U+0080..U+009F) "\u{9B}", and bytes that are
 * not UTF-8 "\255".  Returns the length written. */
size_t sandbox_escape_text(char *dst, size_t len, const char *src);

/* Writes a line a script printed to f, its control bytes escaped when f is
 * a terminal (an escape sequence in a script's output must not drive the
 * user's terminal); a file or pipe gets the bytes as they are. */
void sandbox_put_line(FILE *f, const char *line);

#endif
