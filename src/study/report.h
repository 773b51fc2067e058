/*
 * report.h -- the results of a run, as a readable table or as the JSON
 * document of the command line reference (docs/cli.md).
 *
 * Both walk the core's schemas (metrics_fields through sim_emit_lane), as
 * the Lua module and the TUI do, so every writer shows the same figures
 * under the same names.
 *
 * Contract: the writers only read the Sim (after its run, or between
 * steps) and own nothing of it; a failed write to f shows in ferror(f),
 * which the caller checks (json.h's writer is the same).  No state of their
 * own: any thread may write the report of a Sim it owns.
 */
#ifndef CABLAB_REPORT_H
#define CABLAB_REPORT_H

#include <stdio.h>

#include "emit.h"
#include "json.h"
#include "sim.h"

/* The `--set` overrides a run was given, recorded with its results. */
typedef struct ReportSets {
    char *const *sets;
    int n;
} ReportSets;

/* The table of RMS and ride figures, one column per controller, reductions
 * against passive, the best value of each row marked with '*', under a
 * header that says what ran: the road as it was, the overrides. */
void report_table(FILE *f, Sim *sim, ReportSets sets);

/* One JSON document; `diverged` (may be NULL) goes in as "error".  The
 * scenario object records the overrides and every setting the run used
 * ("settings": each section's fields), so a result file says how to
 * reproduce it. */
void report_json(FILE *f, Sim *sim, const char *diverged, ReportSets sets);

/* The same document as the next value of j (a sweep's line embeds it). */
void report_json_doc(Json *j, Sim *sim, const char *diverged, ReportSets sets);

/* An Emit that writes into the JSON document being written by j. */
void report_json_emit(Emit *e, Json *j);

/* The faults of every lane, one line each, as warnings on f. */
int report_faults(FILE *f, Sim *sim);

#endif
