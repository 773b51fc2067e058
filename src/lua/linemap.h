/*
 * linemap.h -- the line each field of a script's tables was written on,
 * from Lua's own line events.
 *
 * A table constructor keeps no line numbers: by the time cablab.scenario
 * reads `road = { speed = -3 }`, nothing says that speed was on line 8.
 * So while a file loads, the sandbox's hook also passes Lua's call, line
 * and return events here (sandbox_watch).  At each event of a Lua
 * function, the tables its registers and locals hold are looked over; a
 * string key that is new, or holds another value, since the function's
 * previous event was written by the instructions that ran in between, which were those of the line
 * of that previous event (at a function's first event: its caller's
 * current line).  The record is a weak-keyed table in the registry, so
 * it lives as long as the tables it describes, and a freed table's
 * address never answers for a new one.
 *
 * Then, while a reader walks a table (lfields), it says which field it is
 * at (linemap_at), and an error about that field asks linemap_where for
 * its line.  What is not recorded -- a field written on the line that
 * calls the reader, a table of more than LINEMAP_MAX_KEYS keys, a load
 * past LINEMAP_MAX_EVENTS events -- has no line here, and the caller keeps
 * the place it had (the line of the call).
 *
 * Thread rules: those of the state.
 */
#ifndef CABLAB_LINEMAP_H
#define CABLAB_LINEMAP_H

#include <lua.h>

/* Events looked at per load: a scenario file is a few hundred lines; the
 * loops of a program past this are not followed (the hook's work is no
 * script's budget, so it is bounded here). */
#define LINEMAP_MAX_EVENTS 10000
/* Keys looked at per event over all tables: a table of data (a measured
 * profile) is not a table of fields. */
#define LINEMAP_MAX_KEYS 512

/* Makes the record of a new state: once, before its first load, under
 * protection (memory errors). */
void linemap_open(lua_State *L);

/* Starts (and nests) the record for a load of a file; linemap_end ends
 * it.  Memory errors. */
void linemap_begin(lua_State *L);
void linemap_end(lua_State *L);

/* The field being read: key of the table at idx, whose dotted name in
 * messages is path ("road.speed").  Memory errors. */
void linemap_at(lua_State *L, int idx, const char *key, const char *path);

/* "file:N: " where the field being read was written, when it is the one
 * named path and the record has it; else NULL.  The string lives while
 * that table does. */
const char *linemap_where(lua_State *L, const char *path);

#endif
