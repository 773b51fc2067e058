/*
 * table.h -- the live RMS table: one row per cab axis, one column per lane.
 *
 * Each cell is the running RMS since the settling time (metrics_result),
 * with the change against the lane named "passive" in percent (negative
 * is better).  The lowest value of each row among the enabled lanes is
 * bold and starred.  A switched-off lane keeps its column, dimmed, with
 * the values it had reached.
 */
#ifndef CABLAB_TABLE_H
#define CABLAB_TABLE_H

#include "sim.h"

/* Header plus heave, pitch and roll. */
#define TABLE_ROWS 4

/* Draws the table into rows top..top+TABLE_ROWS-1 of stdscr, cols wide. */
void table_draw(Sim *sim, int top, int cols);

#endif
