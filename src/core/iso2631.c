/*
 * iso2631.c -- the ISO 2631-1 weightings Wk and We, analog and digital.
 *
 * One function builds the analog factors of a weighting from its corner
 * frequencies.  Given a sample rate it prewarps every corner (so each lands
 * where the standard puts it) and leaves out band limits the rate cannot
 * hold; given none it returns the exact analog definition.  Design and the
 * reference gain therefore cannot drift apart.
 */
#include "iso2631.h"

#include <math.h>

/* Band limits common to both weightings (ISO 2631-1 Annex A), Butterworth
 * quality factor 1/sqrt(2). */
#define ISO_F1 0.4
#define ISO_F2 100.0
#define ISO_Q1 M_SQRT1_2

/* The shape of one weighting: acceleration-velocity transition (f3, f4,
 * Q4) and, when has_step, the upward step (f5, Q5, f6, Q6). */
typedef struct IsoShape {
    double f3, f4, q4;
    int has_step;
    double f5, q5, f6, q6;
} IsoShape;

static const IsoShape iso_shapes[] = {
    [ISO_WK] = {12.5, 12.5, 0.63, 1, 2.37, 0.91, 3.35, 0.91},
    [ISO_WE] = {1.0, 1.0, 0.63, 0, 0.0, 0.0, 0.0, 0.0},
};

/* The largest corner among the shape factors: above fs/2 there is no
 * digital version of the weighting. */
static double shape_top(const IsoShape *sh)
{
    double top = fmax(sh->f3, sh->f4);
    return sh->has_step ? fmax(top, fmax(sh->f5, sh->f6)) : top;
}

/* Angular frequency of a corner: exact when fs is 0 (analog), prewarped
 * for the bilinear transform otherwise. */
static double corner(double f_hz, double fs)
{
    return fs > 0.0 ? filter_prewarp(f_hz, fs) : 2.0 * M_PI * f_hz;
}

/* Fills sec[] with the factors of weighting w (fs = 0: analog, all of
 * them).  Returns their number, or -1 if fs cannot hold the shape. */
static int iso_sections(IsoWeighting w, double fs, FilterAnalog *sec)
{
    const IsoShape *sh = &iso_shapes[w];
    double nyq = fs > 0.0 ? fs / 2.0 : INFINITY;
    int n = 0;
    if (shape_top(sh) >= nyq) return -1;

    /* Hh = s^2 / (s^2 + w1 s / Q1 + w1^2); f1 lies below every shape
     * corner, so the check above keeps it under fs/2 */
    double w1 = corner(ISO_F1, fs);
    sec[n++] = (FilterAnalog){{1.0, 0.0, 0.0}, {1.0, w1 / ISO_Q1, w1 * w1}};
    /* Hl = w2^2 / (s^2 + w2 s / Q1 + w2^2); at fs <= 200 Hz it drops out */
    if (ISO_F2 < nyq) {
        double w2 = corner(ISO_F2, fs);
        sec[n++] = (FilterAnalog){{0.0, 0.0, w2 * w2}, {1.0, w2 / ISO_Q1, w2 * w2}};
    }
    /* Ht = (1 + s/w3) / (1 + s/(w4 Q4) + s^2/w4^2) */
    double w3 = corner(sh->f3, fs), w4 = corner(sh->f4, fs);
    sec[n++] = (FilterAnalog){{0.0, 1.0 / w3, 1.0}, {1.0 / (w4 * w4), 1.0 / (w4 * sh->q4), 1.0}};
    /* Hs = (w5/w6)^2 (1 + s/(w5 Q5) + s^2/w5^2) / (1 + s/(w6 Q6) + s^2/w6^2).
     * Multiplying out, the gain constant cancels the 1/w5^2 and 1/w6^2 of the
     * s^2 terms: Hs = (s^2 + w5 s/Q5 + w5^2) / (s^2 + w6 s/Q6 + w6^2), which
     * is (f5/f6)^2 ~ 0.50 at low frequency and 1 at high frequency, the
     * +6 dB step that lifts Wk from ~0.5 below 2 Hz to ~1 at 4-10 Hz. */
    if (sh->has_step) {
        double w5 = corner(sh->f5, fs), w6 = corner(sh->f6, fs);
        sec[n++] = (FilterAnalog){{1.0, w5 / sh->q5, w5 * w5}, {1.0, w6 / sh->q6, w6 * w6}};
    }
    return n;
}

int iso_weighting_design(Filter *f, IsoWeighting w, double fs)
{
    FilterAnalog sec[FILTER_MAX_SECTIONS];
    int n = fs > 0.0 ? iso_sections(w, fs, sec) : -1;
    if (n < 0) return -1;
    f->n = 0;
    for (int i = 0; i < n; i++)
        if (filter_add_analog(f, &sec[i], fs) != 0) return -1;
    return 0;
}

double complex iso_weighting_analog_response(IsoWeighting w, double f_hz)
{
    FilterAnalog sec[FILTER_MAX_SECTIONS];
    int n = iso_sections(w, 0.0, sec);
    double complex h = 1.0;
    for (int i = 0; i < n; i++) h *= filter_analog_response(&sec[i], f_hz);
    return h;
}

double iso_weighting_analog_gain(IsoWeighting w, double f_hz)
{
    return cabs(iso_weighting_analog_response(w, f_hz));
}
