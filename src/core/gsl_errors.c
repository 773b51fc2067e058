/*
 * gsl_errors.c -- GSL's aborting error handler off, in every program that
 * links the core, before main runs.
 *
 * GSL's default handler prints and calls abort() on any failure, so a
 * singular matrix from in-range settings (mpc.q_acc = 1e9, mpc.r = 1e-9)
 * killed cablab with SIGABRT, in the TUI too.  With the handler off every
 * GSL call returns its status instead, and the core turns each status that
 * data can cause (LU, Cholesky, triangular inverse, matrix exponential,
 * eigenproblem, root finding, FFT) into its usual error return.  Calls that
 * fail only on mismatched dimensions (dgemm, memcpy, add), which the code
 * fixes, are not checked.
 *
 * Why a constructor and not a core_init() for every caller to remember:
 * the program, each C test, each fuzz target and the Lua layer's users
 * would all need the call, and one forgotten entry point is an abort
 * again.  The core is a static library, whose objects the linker takes
 * only when something refers to them, so this file is not in it: meson
 * compiles it into every target that uses core_dep (its `sources`).  The
 * function is static, so the copies in several libraries of one program
 * do not clash; each one only sets the handler off again.
 */
#include <gsl/gsl_errno.h>

__attribute__((constructor)) static void gsl_errors_off(void)
{
    gsl_set_error_handler_off();
}
