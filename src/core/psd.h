/*
 * psd.h -- Welch estimate of a one-sided power spectral density.
 *
 * The road tests and `cablab road --psd` check generated profiles against the
 * ISO 8608 line the way the paper does (MATLAB's pwelch): Hann-windowed
 * segments overlapping by half, periodograms averaged.  Segments are a power
 * of two long so that GSL's in-place radix-2 real FFT needs no workspace.
 */
#ifndef CABLAB_PSD_H
#define CABLAB_PSD_H

#include <stddef.h>

/* One-sided PSD of x[0..n-1] sampled at fs, in units of x^2 per unit of fs
 * (m^2/Hz for a time series, m^3 for a profile sampled in cycles/m).  nseg
 * is the segment length, a power of two >= 4 and <= n; freq and pxx receive
 * nseg/2 + 1 bins, freq[k] = k fs / nseg.  The mean is not removed (as
 * pwelch).  Integrating pxx over freq gives the mean square of x.  Returns
 * 0, or -1 on bad arguments or when out of memory. */
int psd_welch(const double *x, size_t n, double fs, size_t nseg,
              double *freq, double *pxx);

#endif
