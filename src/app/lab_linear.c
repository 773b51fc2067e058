/*
 * lab_linear.c -- the ride of the linearised truck on an ISO 8608 road,
 * computed in frequency, for the lab 2 keys: what a speed or a coherence
 * does to the cab RMS, taken apart.
 *
 * At speed v the road's time PSD of height is G(f) = G_q(f/v)/v with
 * G_q(n) = G_q(n0) n0^2 / (n^2 + n_min^2) / (1 + (n/n_max)^4) (road.c's
 * generator: the cut-on and the Butterworth enveloping), so G ~ v at a
 * fixed frequency.  The cab responds to the four wheels through frf_eval:
 * the left track drives wheels 1 and 4 (the rear L/v later), the right
 * track wheels 2 and 3 through the coherence filter C(n):
 *   pade         C = (1 - i pi n B)/(1 + i pi n B)   (an all-pass)
 *   wavelength   C = 1/(1 + i 2 pi n B) and an independent part of power 1 - |C|^2
 *   independent  C = 0 and an independent part of power 1
 * so |H|^2 G = |H_left + C H_right|^2 G + (1 - |C|^2) |H_right|^2 G.
 * The rear delay and the coherence are the only parts that depend on the
 * speed besides G; holding either at a reference speed shows its share.
 */
#include <complex.h>
#include <math.h>
#include <stdio.h>

#include "frf.h"
#include "lab.h"
#include "model.h"

/* Frequencies of the integral: log-spaced over the band where the cab
 * moves and the tire hops (the wheel hop is near 19 Hz); 600 points keep
 * the cab peaks to well under a percent. */
#define RIDE_FMIN 0.05
#define RIDE_FMAX 80.0
#define RIDE_POINTS 600

/* The right track's coherence filter at spatial frequency n. */
static double complex coherence(int coh, double n, double track)
{
    if (coh == ROAD_COH_PADE) return (1 - I * M_PI * n * track) / (1 + I * M_PI * n * track);
    if (coh == ROAD_COH_WAVELENGTH) return 1 / (1 + I * 2 * M_PI * n * track);
    return 0;
}

/* The one-sided time PSD of road height at f Hz, speed v [m^2/Hz]. */
static double road_psd(const RoadCfg *c, double f, double v)
{
    double n = f / v;
    return road_cfg_gq(c) * c->n0 * c->n0 / (n * n + c->n_min * c->n_min) / (1 + pow(n / c->n_max, 4)) / v;
}

int lab_ride(const Scenario *scn, double v, int coh, int follow, double v_ref, LabRide *out, char *err,
             size_t errlen)
{
    Model m;
    Linear lin;
    int rc = -1;
    *out = (LabRide){ { 0, 0, 0 } };
    if (model_init(&m, &scn->vehicle, err, errlen)) return -1;
    if (linear_new(&lin, &m)) {
        snprintf(err, errlen, "the linearised truck: out of memory");
        return -1;
    }
    const Params *p = &scn->vehicle;
    double wheelbase = p->d1 + p->d2, track = p->d3 + p->d4;
    double v_delay = follow & LAB_FOLLOW_DELAY ? v : v_ref, v_coh = follow & LAB_FOLLOW_COHERENCE ? v : v_ref;
    double f[RIDE_POINTS];
    frf_logspace(RIDE_FMIN, RIDE_FMAX, RIDE_POINTS, f);
    for (int k = 0; k + 1 < RIDE_POINTS; k++) {
        double complex h[FRF_NOUT][FRF_NIN];
        double fm = sqrt(f[k] * f[k + 1]), df = f[k + 1] - f[k];
        if (frf_eval(&lin, &m, fm, 0, h)) {
            snprintf(err, errlen, "the linearised truck is singular at %.3g Hz", fm);
            goto done;
        }
        double complex rear = cexp(-I * 2 * M_PI * fm * wheelbase / v_delay);
        double complex c = coherence(coh, fm / v_coh, track);
        double g = road_psd(&scn->road, fm, v) * df;
        for (int a = 0; a < 3; a++) {
            double complex left = h[FRF_HEAVE_ACC + a][FRF_Q1] + rear * h[FRF_HEAVE_ACC + a][FRF_Q4];
            double complex right = h[FRF_HEAVE_ACC + a][FRF_Q2] + rear * h[FRF_HEAVE_ACC + a][FRF_Q3];
            double own = 1 - creal(c * conj(c));
            out->rms[a] += (pow(cabs(left + c * right), 2) + own * pow(cabs(right), 2)) * g;
        }
    }
    for (int a = 0; a < 3; a++) out->rms[a] = sqrt(out->rms[a]);
    rc = 0;
done:
    linear_free(&lin);
    return rc;
}

double lab_track_correlation(const Scenario *scn, double v, int coh, double f1, double f2)
{
    const Params *p = &scn->vehicle;
    double track = p->d3 + p->d4, num = 0, den = 0;
    double f[RIDE_POINTS];
    frf_logspace(f1, f2, RIDE_POINTS, f);
    for (int k = 0; k + 1 < RIDE_POINTS; k++) {
        double fm = sqrt(f[k] * f[k + 1]);
        /* the road velocity's PSD: (2 pi f)^2 G(f) */
        double w = pow(2 * M_PI * fm, 2) * road_psd(&scn->road, fm, v) * (f[k + 1] - f[k]);
        num += creal(coherence(coh, fm / v, track)) * w;
        den += w;
    }
    return den > 0 ? num / den : NAN;
}
