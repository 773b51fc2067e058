/*
 * table.h -- the live RMS table: one row per cab axis, one column per lane.
 *
 * Each cell is the running RMS since the settling time (metrics_result),
 * with the change against the lane named "passive" in percent (negative
 * is better).  The lowest value of each row among the enabled lanes is
 * bold and starred.  A switched-off lane keeps its column, dimmed, with
 * the values it had reached; one whose controller faulted and fell back
 * to passive has a "!" after its name.  When the figures count from a change (a
 * reload, a road key) rather than from the start, the header says from
 * when: "RMS from t=12.3 s".
 */
#ifndef CABLAB_TABLE_H
#define CABLAB_TABLE_H

#include "snap.h"

/* Header plus heave, pitch and roll. */
#define TABLE_ROWS 4

/* Draws the table of s into rows top..top+TABLE_ROWS-1 of stdscr, cols wide. */
void table_draw(const Snap *s, int top, int cols);

#endif
