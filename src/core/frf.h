/*
 * frf.h -- frequency responses of the linearised truck.
 *
 * H(j w) = C (j w I - A)^-1 Bw + D from the road height under each wheel
 * (q1 FL, q2 FR, q3 RR, q4 RL) and from the in-phase input of all four,
 * the rear pair meeting the same road `delay` seconds later (wheelbase /
 * speed; 0 for a pure in-phase shake), to the cab accelerations (also
 * through the ISO 2631 weightings), the cab heave displacement, the four
 * mount travels and the four dynamic tire loads.  Pure computation: no I/O.
 */
#ifndef CABLAB_FRF_H
#define CABLAB_FRF_H

#include <complex.h>
#include <stddef.h>

#include "linear.h"

enum { FRF_Q1, FRF_Q2, FRF_Q3, FRF_Q4, FRF_ALL, FRF_NIN };

enum {
    FRF_HEAVE_ACC, FRF_PITCH_ACC, FRF_ROLL_ACC,   /* the order of the cab axes */
    FRF_HEAVE_WK, FRF_PITCH_WE, FRF_ROLL_WE,
    FRF_HEAVE_DISP,
    FRF_TRAVEL1, FRF_TRAVEL2, FRF_TRAVEL3, FRF_TRAVEL4,
    FRF_TIRE1, FRF_TIRE2, FRF_TIRE3, FRF_TIRE4,
    FRF_NOUT
};

typedef struct FrfOutput {
    const char *name;    /* the JSON "output" */
    const char *unit;    /* of the response: output unit per metre of road */
    const char *what;    /* a few words for tables and figures */
} FrfOutput;

extern const FrfOutput frf_outputs[FRF_NOUT];
extern const char *const frf_inputs[FRF_NIN];   /* "q1" ... "q4", "all" */

/* The responses of every output to every input at f_hz.  Returns 0, or -1
 * when j w I - A is singular there or memory ran out. */
int frf_eval(const Linear *lin, const Model *m, double f_hz, double delay, double complex h[FRF_NOUT][FRF_NIN]);

/* n frequencies from fmin to fmax, evenly spaced on a log scale. */
void frf_logspace(double fmin, double fmax, size_t n, double *f);

/* The frequency of the largest of mag[0..n-1] over f within [lo, hi],
 * refined by a parabola through its neighbours in log f and log mag (the
 * grid alone would be a step of the spacing off); NAN when [lo, hi] holds
 * no point. */
double frf_peak(const double *f, const double *mag, size_t n, double lo, double hi);

#endif
