/*
 * guarded.h -- a command's contained work with the figure it draws: the
 * one way psd, bound and frf run run_guarded (run.h) around a --plot.
 *
 * gnuplot is a process the contained child may not start, so it is
 * started here before the child, which writes its commands into the pipe
 * it inherits; after the child has ended the figure is committed when the
 * child said it was drawn, else dropped, so a child that died leaves no
 * file.
 */
#ifndef CABLAB_GUARDED_H
#define CABLAB_GUARDED_H

#include "plot.h"
#include "run.h"

/* Starts gnuplot drawing into path (NULL: no figure; *plot is then NULL),
 * runs body(ud, reply) through run_guarded with *opts, and commits the
 * figure if *drawn (a flag inside reply that body sets) or drops it.
 * Messages go to stderr after "cablab CMD: ".  Returns body's status, or
 * EXIT_SCRIPT for a child that died, or EXIT_INPUT when the figure could
 * not be started (body has not run) or written. */
int guarded_run(const char *cmd, const char *path, Plot **plot, const ScriptOpts *opts, ContainBody body, void *ud,
                void *reply, size_t reply_len, const int *drawn);

#endif
