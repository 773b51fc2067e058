/*
 * output.h -- the file of `cablab run PROGRAM --out FILE`: the rows a
 * program writes with cablab.output (ScriptOpts.output), as CSV or JSON
 * lines by the name's extension, written atomically (afile.h).
 *
 * Contract: an Output owns its file and its column names from output_open
 * to output_close, which frees them whatever happens; a failed row is
 * refused by output_row with a message and the file is then not put into
 * place unless the caller asks.  One Output belongs to one thread.
 */
#ifndef CABLAB_OUTPUT_H
#define CABLAB_OUTPUT_H

#include <stddef.h>

#include "afile.h"
#include "script.h"

/* Most columns a row may have. */
#define OUTPUT_MAX_COLS 256

typedef struct Output {
    AFile af;
    FILE *f;
    int jsonl;      /* 1: JSON lines; 0: CSV */
    long rows;
    int ncols;      /* CSV: the first row's keys, the header */
    char *cols[OUTPUT_MAX_COLS];
} Output;

/* Checks the name: ".csv" or "-" (stdout) is CSV, ".jsonl" JSON lines.
 * Returns 0, or -1 with a message naming --out. */
int output_check_name(const char *name, char *err, size_t errlen);

/* Opens the file (the name passed output_check_name).  0, or -1 with a
 * message. */
int output_open(Output *o, const char *name, char *err, size_t errlen);

/* A ScriptOpts.output sink; ud is the Output. */
int output_row(void *ud, const ScriptCell *cells, int n, char *err, size_t errlen);

/* ok: puts the file into place (0, or -1 with a message); otherwise the
 * previous file stays as it was.  Frees what o holds either way. */
int output_close(Output *o, int ok, char *err, size_t errlen);

#endif
