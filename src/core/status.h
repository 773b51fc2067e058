/*
 * status.h -- the exit statuses of cablab, one list for every layer.
 *
 * The core reports which kind of failure happened (bad input, a diverged
 * simulation), the Lua layer adds script errors and limits, and the program
 * exits with the same number; tools that run cablab rely on them.
 */
#ifndef CABLAB_STATUS_H
#define CABLAB_STATUS_H

enum {
    EXIT_OK = 0,        /* success */
    EXIT_SIM = 1,       /* the simulation failed: diverged, non-finite state */
    EXIT_INPUT = 2,     /* bad command line or bad input: the message names the field or line */
    EXIT_SCRIPT = 3     /* a script error, a limit, or a controller that faulted */
};

#endif
