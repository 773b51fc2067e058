/*
 * sandbox.h -- limits and a safe global environment for untrusted Lua code.
 *
 * Scenario files and plugins come from anywhere (a colleague, a course
 * page), so by default they run with the pure-computation parts of Lua only
 * (docs/security.md): no io, no os beyond clock/time/date, no package, no
 * debug, no bytecode, no file loading.  Limits stop runaway code with a
 * message naming the script: a budget of VM instructions per call, a
 * wall-clock limit per call that grows with the budget, and a cap on the
 * bytes the whole state may hold (a counting allocator).
 *
 * The budget is one counter per state, shared by every coroutine: the count
 * hook charges it on whatever thread fires, and the library functions that
 * can loop in C without returning to the VM (string.rep, table.move, the
 * pattern functions, ...) are replaced in the sandbox by versions that
 * charge it for their work before doing it.  Nothing a script can reach
 * runs with hooks off: finalizers (__gc) are refused and xpcall never runs
 * a message handler for a limit error.
 *
 * Budgets nest: a controller step started from inside a scenario program
 * gets its own budget, and the program's resumes after, its clock moved on
 * by the time the inner call took.
 *
 * This header is the sandbox as the rest of the Lua layer sees it; each
 * part has its own header, and the parts include only those below them:
 *   sandbox_budget.h  the allocator, the budget, limits and faults
 *   sandbox_env.h     the environment of a chunk (over the budget and the
 *                     charged libraries, sandbox_lib.h and sandbox_match.h)
 *   sandbox_io.h      source files and text for people
 */
#ifndef CABLAB_SANDBOX_H
#define CABLAB_SANDBOX_H

#include "sandbox_budget.h"
#include "sandbox_env.h"
#include "sandbox_io.h"

#endif
