/*
 * psd.c -- Welch PSD: Hann window, 50 % overlap, averaged periodograms.
 *
 * The window is normalised by its power (sum of w^2) so that a PSD
 * integrates to the mean square whatever window is used; interior bins are
 * doubled to fold the negative frequencies in, DC and Nyquist are not.
 */
#include "psd.h"

#include <gsl/gsl_fft_real.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

int psd_welch(const double *x, size_t n, double fs, size_t nseg,
              double *freq, double *pxx)
{
    if (!x || !freq || !pxx || !(fs > 0) || nseg < 4 || (nseg & (nseg - 1)) || n < nseg)
        return -1;
    double *w = malloc(2 * nseg * sizeof *w);
    if (!w) return -1;
    double *buf = w + nseg;
    size_t nbins = nseg / 2 + 1, hop = nseg / 2;
    size_t nsegs = 1 + (n - nseg) / hop;

    /* Periodic Hann: overlapped by half, the windows then sum to a
     * constant, so every sample weighs the same. */
    double wpow = 0;
    for (size_t i = 0; i < nseg; i++) {
        w[i] = 0.5 * (1 - cos(2 * M_PI * (double)i / (double)nseg));
        wpow += w[i] * w[i];
    }
    memset(pxx, 0, nbins * sizeof *pxx);
    for (size_t s = 0; s < nsegs; s++) {
        const double *seg = x + s * hop;
        for (size_t i = 0; i < nseg; i++) buf[i] = seg[i] * w[i];
        if (gsl_fft_real_radix2_transform(buf, 1, nseg)) {
            free(w);
            return -1;
        }
        /* radix-2 half-complex layout: Re k at [k], Im k at [nseg - k]. */
        pxx[0] += buf[0] * buf[0];
        pxx[nseg / 2] += buf[nseg / 2] * buf[nseg / 2];
        for (size_t k = 1; k < nseg / 2; k++)
            pxx[k] += 2 * (buf[k] * buf[k] + buf[nseg - k] * buf[nseg - k]);
    }
    double scale = 1.0 / (fs * wpow * (double)nsegs);
    for (size_t k = 0; k < nbins; k++) {
        pxx[k] *= scale;
        freq[k] = (double)k * fs / (double)nseg;
    }
    free(w);
    return 0;
}
