/*
 * val_cli.h -- the options of validation.h's ValOptions for cli_parse,
 * shared by `cablab validate` and `cablab calibrate`.
 */
#ifndef CABLAB_VAL_CLI_H
#define CABLAB_VAL_CLI_H

#include "cli.h"
#include "validation.h"

/* Those options, for a CLI_GROUP entry at the command's ValOptions;
 * --gq and --ruler-mm are checked as they come (a bad one is reported by
 * cli_fail), the others when val_options_apply reads them. */
extern const CliOpt val_cli_options[];

#endif
