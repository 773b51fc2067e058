/*
 * export.h -- the traces on screen to a CSV file (the e key).
 *
 * The screen's side writes it, from its snapshot (snap.h): the simulation
 * child may open no file for writing.
 */
#ifndef CABLAB_EXPORT_H
#define CABLAB_EXPORT_H

#include <stddef.h>
#include <stdio.h>

#include "snap.h"

/* The points of s's history as CSV: header t then lane_axis columns
 * ("passive_heave"), empty fields where a lane was off.  0, or -1 on a
 * write error. */
int export_csv(const Snap *s, FILE *f);

/* Writes export_csv to cablab-export-<time>.csv in the current directory,
 * atomically, never replacing a file.  Returns 0 with "exported N rows to
 * FILE" in msg, or -1 with the error in msg. */
int export_traces(const Snap *s, char *msg, size_t len);

#endif
