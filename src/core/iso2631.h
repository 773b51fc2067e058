/*
 * iso2631.h -- ISO 2631-1 frequency weightings for whole-body vibration.
 *
 * Wk weights vertical acceleration (cab heave), We rotational acceleration
 * (cab pitch and roll).  Each weighting is defined by the standard as an
 * analog transfer function H = Hh Hl Ht Hs: band-limiting high- and
 * low-pass, an acceleration-velocity transition, and (Wk only) an upward
 * step.  The same definition gives both the exact analog gain, for tests
 * and plots, and the digital filter that runs in the simulation loop.
 */
#ifndef CABLAB_ISO2631_H
#define CABLAB_ISO2631_H

#include "filter.h"

typedef enum { ISO_WK, ISO_WE } IsoWeighting;

/* Designs the weighting as a biquad cascade for sample rate fs, one
 * section per factor, every corner prewarped.  A band-limiting section
 * whose corner is at or above fs/2 is left out: it would pass everything a
 * signal sampled at fs can hold anyway.  Returns 0, or -1 if fs is too low
 * for the weighting's shape (a transition or step corner at or above
 * fs/2). */
int iso_weighting_design(Filter *f, IsoWeighting w, double fs);

/* H(j 2 pi f_hz) straight from the analog definition, every factor
 * included (frequency responses through the weighting), and its modulus. */
double complex iso_weighting_analog_response(IsoWeighting w, double f_hz);
double iso_weighting_analog_gain(IsoWeighting w, double f_hz);

#endif
