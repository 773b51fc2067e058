/*
 * frf.c -- frequency responses: one complex LU of j w I - A per frequency.
 *
 * Solving for the four road columns of Bw gives the state response to each
 * wheel; the in-phase input is their sum by linearity, the rear columns
 * times e^(-j w delay).  Outputs are then rows applied to those states:
 * the acceleration rows of the linear model (Cy, Dw), the element rows of
 * the model's Jacobian for mount travel, and k_t (J_t q + w) for the
 * compressive dynamic tire load, the same sign conventions as the
 * simulation's metrics.
 */
#include "frf.h"

#include <gsl/gsl_complex_math.h>
#include <gsl/gsl_linalg.h>
#include <math.h>

#include "iso2631.h"

const FrfOutput frf_outputs[FRF_NOUT] = {
    [FRF_HEAVE_ACC] = { "cab_heave_acc", "(m/s^2)/m", "cab heave acceleration" },
    [FRF_PITCH_ACC] = { "cab_pitch_acc", "(rad/s^2)/m", "cab pitch acceleration" },
    [FRF_ROLL_ACC] = { "cab_roll_acc", "(rad/s^2)/m", "cab roll acceleration" },
    [FRF_HEAVE_WK] = { "cab_heave_acc_wk", "(m/s^2)/m", "cab heave acceleration, Wk weighted" },
    [FRF_PITCH_WE] = { "cab_pitch_acc_we", "(rad/s^2)/m", "cab pitch acceleration, We weighted" },
    [FRF_ROLL_WE] = { "cab_roll_acc_we", "(rad/s^2)/m", "cab roll acceleration, We weighted" },
    [FRF_HEAVE_DISP] = { "cab_heave", "m/m", "cab heave displacement (transmissibility)" },
    [FRF_TRAVEL1] = { "mount_travel_1", "m/m", "mount 1 travel" },
    [FRF_TRAVEL2] = { "mount_travel_2", "m/m", "mount 2 travel" },
    [FRF_TRAVEL3] = { "mount_travel_3", "m/m", "mount 3 travel" },
    [FRF_TRAVEL4] = { "mount_travel_4", "m/m", "mount 4 travel" },
    [FRF_TIRE1] = { "tire_load_1", "N/m", "dynamic tire load 1" },
    [FRF_TIRE2] = { "tire_load_2", "N/m", "dynamic tire load 2" },
    [FRF_TIRE3] = { "tire_load_3", "N/m", "dynamic tire load 3" },
    [FRF_TIRE4] = { "tire_load_4", "N/m", "dynamic tire load 4" },
};

const char *const frf_inputs[FRF_NIN] = { "q1", "q2", "q3", "q4", "all" };

/* The rear wheels (3 RR, 4 RL) meet the road after the front ones. */
static int is_rear(int wheel)
{
    return wheel >= 2;
}

static double complex row_dot(const double *row, const double complex *x, int n)
{
    double complex s = 0;
    for (int i = 0; i < n; i++) s += row[i] * x[i];
    return s;
}

int frf_eval(const Linear *lin, const Model *m, double f_hz, double delay, double complex h[FRF_NOUT][FRF_NIN])
{
    double w = 2 * M_PI * f_hz;
    gsl_matrix_complex *z = gsl_matrix_complex_alloc(NX, NX);
    gsl_permutation *perm = gsl_permutation_alloc(NX);
    gsl_vector_complex *b = gsl_vector_complex_alloc(NX), *x = gsl_vector_complex_alloc(NX);
    int rc = -1, sign;
    if (!z || !perm || !b || !x) goto done;
    for (size_t i = 0; i < NX; i++)
        for (size_t j = 0; j < NX; j++)
            gsl_matrix_complex_set(z, i, j, gsl_complex_rect(-gsl_matrix_get(lin->A, i, j), i == j ? w : 0));
    if (gsl_linalg_complex_LU_decomp(z, perm, &sign)) goto done;

    double complex xs[FRF_NIN][NX] = { { 0 } };
    double complex rear = cexp(-I * w * delay);
    for (int k = 0; k < NWHEEL; k++) {
        for (size_t i = 0; i < NX; i++) gsl_vector_complex_set(b, i, gsl_complex_rect(gsl_matrix_get(lin->Bw, i, (size_t)k), 0));
        if (gsl_linalg_complex_LU_solve(z, perm, b, x)) goto done;
        for (size_t i = 0; i < NX; i++) {
            gsl_complex v = gsl_vector_complex_get(x, i);
            xs[k][i] = GSL_REAL(v) + I * GSL_IMAG(v);
            xs[FRF_ALL][i] += (is_rear(k) ? rear : 1) * xs[k][i];
        }
    }
    for (int in = 0; in < FRF_NIN; in++) {
        /* the road heights of this input: one wheel, or all with the delay */
        double complex road[NWHEEL];
        for (int k = 0; k < NWHEEL; k++) road[k] = in == FRF_ALL ? (is_rear(k) ? rear : 1) : (k == in);
        for (int a = 0; a < NY; a++) {
            double cy[NX];
            for (size_t j = 0; j < NX; j++) cy[j] = gsl_matrix_get(lin->Cy, (size_t)a, j);
            double complex acc = row_dot(cy, xs[in], NX);
            for (int k = 0; k < NWHEEL; k++) acc += gsl_matrix_get(lin->Dw, (size_t)a, (size_t)k) * road[k];
            h[FRF_HEAVE_ACC + a][in] = acc;
            h[FRF_HEAVE_WK + a][in] = acc * iso_weighting_analog_response(a ? ISO_WE : ISO_WK, f_hz);
        }
        h[FRF_HEAVE_DISP][in] = xs[in][Q_ZC];
        for (int k = 0; k < NMOUNT; k++) h[FRF_TRAVEL1 + k][in] = row_dot(m->jac[E_MOUNT + k], xs[in], NQ);
        for (int k = 0; k < NWHEEL; k++)
            h[FRF_TIRE1 + k][in] = m->k[E_TIRE + k] * (row_dot(m->jac[E_TIRE + k], xs[in], NQ) + road[k]);
    }
    rc = 0;
done:
    gsl_matrix_complex_free(z);
    gsl_permutation_free(perm);
    gsl_vector_complex_free(b);
    gsl_vector_complex_free(x);
    return rc;
}

void frf_logspace(double fmin, double fmax, size_t n, double *f)
{
    for (size_t i = 0; i < n; i++)
        f[i] = n > 1 ? fmin * pow(fmax / fmin, (double)i / (double)(n - 1)) : fmin;
}

double frf_peak(const double *f, const double *mag, size_t n, double lo, double hi)
{
    size_t best = n;
    for (size_t i = 0; i < n; i++)
        if (f[i] >= lo && f[i] <= hi && (best == n || mag[i] > mag[best])) best = i;
    if (best == n) return NAN;
    if (best == 0 || best == n - 1 || mag[best - 1] <= 0 || mag[best + 1] <= 0) return f[best];
    double x0 = log(f[best - 1]), x1 = log(f[best]), x2 = log(f[best + 1]);
    double y0 = log(mag[best - 1]), y1 = log(mag[best]), y2 = log(mag[best + 1]);
    /* vertex of the parabola through the three points */
    double d = (x0 - x1) * (x0 - x2) * (x1 - x2);
    double a = (x2 * (y1 - y0) + x1 * (y0 - y2) + x0 * (y2 - y1)) / d;
    double bb = (x2 * x2 * (y0 - y1) + x1 * x1 * (y2 - y0) + x0 * x0 * (y1 - y2)) / d;
    return a < 0 ? exp(-bb / (2 * a)) : f[best];
}
