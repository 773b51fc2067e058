/*
 * report.h -- the results of a run, as a readable table or as the JSON
 * document of SPEC 8.
 */
#ifndef CABLAB_REPORT_H
#define CABLAB_REPORT_H

#include <stdio.h>

#include "json.h"
#include "mpc.h"
#include "sim.h"

/* The table of RMS and ride figures, one column per controller, reductions
 * against passive, the best value of each row marked with '*'. */
void report_table(FILE *f, Sim *sim);

/* One JSON document; `diverged` (may be NULL) goes in as "error". */
void report_json(FILE *f, Sim *sim, const char *diverged);

/* The MPC's solve figures as fields of the JSON object being written
 * (run --json "qp", bench --json "qp"). */
void report_qp_fields(Json *j, const MpcStats *ms);

/* The faults of every lane, one line each, as warnings on f. */
int report_faults(FILE *f, Sim *sim);

#endif
