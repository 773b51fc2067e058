/*
 * guarded.c -- a command's contained work with the figure it draws
 * (guarded.h).
 */
#include "guarded.h"

#include <stdio.h>

#include "status.h"

int guarded_run(const char *cmd, const char *path, Plot **plot, const ScriptOpts *opts, ContainBody body, void *ud,
                void *reply, size_t reply_len, const int *drawn)
{
    char err[512];
    *plot = NULL;
    if (path && !(*plot = plot_open(path, PLOT_WIDTH, PLOT_HEIGHT, err, sizeof err))) {
        fprintf(stderr, "cablab %s: %s\n", cmd, err);
        return EXIT_INPUT;
    }
    int rc = run_guarded(opts, body, ud, reply, reply_len, err, sizeof err);
    if (*err) fprintf(stderr, "cablab %s: %s\n", cmd, err);
    if (*plot && !*drawn) plot_abort(*plot);
    else if (*plot && plot_close(*plot, err, sizeof err)) {
        fprintf(stderr, "cablab %s: %s\n", cmd, err);
        if (!rc) rc = EXIT_INPUT;
    }
    *plot = NULL;
    return rc;
}
