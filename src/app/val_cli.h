/*
 * val_cli.h -- the options of validation.h's ValOptions for cli_parse,
 * shared by `cablab validate` and `cablab calibrate`.
 */
#ifndef CABLAB_VAL_CLI_H
#define CABLAB_VAL_CLI_H

#include "calib.h"
#include "cli.h"
#include "validation.h"

/* Measured points, as --point KMH:RMS gives them. */
typedef struct ValPoints {
    CalibPoint pts[CALIB_MAX_POINTS];
    int n;
} ValPoints;

/* A CLI_CALL for --point whose .off is a ValPoints: one KMH:RMS, checked
 * (a speed in the road's range, an RMS above 0) and appended. */
int val_point_opt(const char *cmd, const CliOpt *opt, char *const *vals, void *at);

/* `cablab validate --report`: the model-selection table (modelsel.h).
 * An exit status. */
int val_report(int argc, char **argv);

/* Those options, for a CLI_GROUP entry at the command's ValOptions;
 * --gq and --ruler-mm are checked as they come (a bad one is reported by
 * cli_fail), the others when val_options_apply reads them. */
extern const CliOpt val_cli_options[];

#endif
