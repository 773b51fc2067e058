/*
 * test_model.c -- the truck model: structure, equilibrium, energy, modes,
 * and agreement of the nonlinear model with its linearisation.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "linear.h"
#include "model.h"
#include "testutil.h"

static void test_symmetry(const Linear *lin)
{
    double worst = 0, scale = 0;
    for (int i = 0; i < NQ; i++)
        for (int j = 0; j < NQ; j++) {
            worst = fmax(worst, fabs(lin->K[i][j] - lin->K[j][i]) + fabs(lin->C[i][j] - lin->C[j][i]));
            scale = fmax(scale, fabs(lin->K[i][j]));
        }
    CHECK(worst <= 1e-12 * scale, "K and C symmetric (worst asymmetry %g)", worst);
    for (int i = 0; i < NQ; i++) CHECK(lin->K[i][i] > 0, "K diagonal positive at %d", i);
}

/* Zero net force at equilibrium, and the loads add up to the weight. */
static void test_equilibrium(const Model *m)
{
    double x[NX] = { 0 }, xd[NX];
    memcpy(x, m->q0, sizeof m->q0);
    model_deriv(m, x, m->road0, &(ActuatorCfg){ .mode = ACT_SEMI_ACTIVE, .soft = 0.2, .hard = 3 },
                NULL, xd, NULL);
    double worst = 0;
    for (int j = 0; j < NQ; j++) worst = fmax(worst, fabs(xd[NQ + j]));
    CHECK_NEAR(worst, 0, 1e-8, "max |acceleration| at static equilibrium");
    double total = 0, weight = 0;
    for (int i = 0; i < NWHEEL; i++) total += m->f0[E_TIRE + i];
    for (int j = 0; j < NQ; j++)
        if (j <= Q_ZW4 || j == Q_ZF || j == Q_ZC) weight += m->mass[j] * m->p.g;
    CHECK_REL(total, weight, 1e-9, "tire loads sum to the weight [N]");
    /* independent implementation figures (issue 2): 13.66 kN front, 8.07 kN rear */
    CHECK_REL(m->f0[E_TIRE + 0], 13.66e3, 0.01, "static front tire load [N]");
    CHECK_REL(m->f0[E_TIRE + 2], 8.07e3, 0.01, "static rear tire load [N]");
    CHECK_NEAR(m->f0[E_TIRE + 0], m->f0[E_TIRE + 1], 1e-6, "left/right symmetric loads");
}

/* The undamped linear model, integrated exactly by its matrix exponential,
 * keeps x'Px constant only if the assembled K is a true potential. */
static void test_energy(const Model *m, const Linear *lin)
{
    Linear und = *lin;
    und.A = gsl_matrix_alloc(NX, NX);
    gsl_matrix_memcpy(und.A, lin->A);
    for (size_t i = 0; i < NQ; i++)
        for (size_t j = 0; j < NQ; j++) gsl_matrix_set(und.A, NQ + i, NQ + j, 0);
    gsl_matrix *Ad = gsl_matrix_alloc(NX, NX), *Bu = gsl_matrix_alloc(NX, 4), *Bw = gsl_matrix_alloc(NX, 4);
    CHECK(linear_discretize(&und, 0.01, Ad, Bu, Bw) == 0, "discretise");
    double x[NX] = { 0 }, y[NX];
    x[Q_ZC] = 0.01, x[Q_THC] = 0.005, x[Q_PHF] = 0.003, x[Q_ZW2] = 0.001;
    x[NQ + Q_ZF] = 0.05;
    for (int j = 0; j < NQ; j++) x[j] += m->q0[j];
    double e0 = model_energy(m, x), emax = 0;
    for (int j = 0; j < NQ; j++) x[j] -= m->q0[j];
    for (int step = 0; step < 20000; step++) {   /* 200 s, 140 periods of the slowest mode */
        for (size_t i = 0; i < NX; i++) {
            y[i] = 0;
            for (size_t j = 0; j < NX; j++) y[i] += gsl_matrix_get(Ad, i, j) * x[j];
        }
        memcpy(x, y, sizeof x);
        double xa[NX];
        memcpy(xa, x, sizeof xa);
        for (int j = 0; j < NQ; j++) xa[j] += m->q0[j];
        emax = fmax(emax, fabs(model_energy(m, xa) - e0));
    }
    CHECK(emax <= 1e-6 * e0, "undamped energy conserved over 200 s (drift %.3g of %.3g J)", emax, e0);
    printf("  energy drift over 200 s: %.3g J of %.4g J\n", emax, e0);
    gsl_matrix_free(und.A);
    gsl_matrix_free(Ad);
    gsl_matrix_free(Bu);
    gsl_matrix_free(Bw);
}

/* The ZOH matrices against a truncated Taylor series of the exponential. */
static void test_zoh(const Linear *lin)
{
    const double ts = 0.002;
    gsl_matrix *Ad = gsl_matrix_alloc(NX, NX), *Bu = gsl_matrix_alloc(NX, 4), *Bw = gsl_matrix_alloc(NX, 4);
    linear_discretize(lin, ts, Ad, Bu, Bw);
    /* series: Ad = sum (A ts)^k / k!, Bd = sum A^k ts^(k+1)/(k+1)! B */
    static double term[NX][NX], sumA[NX][NX], sumB[NX][NX], tmp[NX][NX];
    memset(sumA, 0, sizeof sumA);
    memset(term, 0, sizeof term);
    for (int i = 0; i < NX; i++) term[i][i] = 1;
    memset(sumB, 0, sizeof sumB);
    for (int k = 0; k < 40; k++) {
        for (int i = 0; i < NX; i++)
            for (int j = 0; j < NX; j++) {
                sumA[i][j] += term[i][j];
                sumB[i][j] += term[i][j] * ts / (k + 1);
            }
        for (int i = 0; i < NX; i++)
            for (int j = 0; j < NX; j++) {
                double s = 0;
                for (int l = 0; l < NX; l++) s += term[i][l] * gsl_matrix_get(lin->A, (size_t)l, (size_t)j);
                tmp[i][j] = s * ts / (k + 1);
            }
        memcpy(term, tmp, sizeof term);
    }
    double ea = 0, eb = 0;
    for (int i = 0; i < NX; i++) {
        for (int j = 0; j < NX; j++) ea = fmax(ea, fabs(sumA[i][j] - gsl_matrix_get(Ad, (size_t)i, (size_t)j)));
        for (int k = 0; k < 4; k++) {
            double s = 0;
            for (int l = 0; l < NX; l++) s += sumB[i][l] * gsl_matrix_get(lin->Bu, (size_t)l, (size_t)k);
            eb = fmax(eb, fabs(s - gsl_matrix_get(Bu, (size_t)i, (size_t)k)));
        }
    }
    CHECK(ea < 1e-9, "Ad matches the series (max err %g)", ea);
    CHECK(eb < 1e-12, "Bdu matches the series (max err %g)", eb);
    gsl_matrix_free(Ad);
    gsl_matrix_free(Bu);
    gsl_matrix_free(Bw);
}

/* The paper's truck read literally (lua/vehicles/paper_literal.lua): the
 * one an independent implementation was written for. */
static void literal_params(Params *p)
{
    params_default(p);
    p->tire_fit_unit = TIRE_FIT_MM;
    p->i_frame_pitch = PARAMS_PAPER_I_FRAME_X;
    p->k_susp_front = PARAMS_GAP_SUSP_FRONT;
    p->k_susp_rear = PARAMS_GAP_SUSP_REAR;
    p->k_mount_front = PARAMS_GAP_MOUNT_FRONT;
    p->k_mount_rear = PARAMS_GAP_MOUNT_REAR;
}

static void test_modes(void)
{
    /* figures of an independent implementation of the literal truck */
    const double ref[NQ] = { 0.70, 1.85, 2.80, 3.72, 4.37, 17.9, 38.0, 38.3, 52.0, 52.0 };
    Params p;
    Model m;
    Linear lin;
    Mode modes[NQ];
    char err[256];
    literal_params(&p);
    CHECK(model_init(&m, &p, err, sizeof err) == 0 && linear_new(&lin, &m) == 0, "literal truck builds: %s", err);
    CHECK(linear_modes(&lin, modes) == 0, "modes solved");
    linear_free(&lin);
    for (int k = 0; k < NQ; k++) {
        char what[64];
        snprintf(what, sizeof what, "mode %d (%s) [Hz]", k + 1, modes[k].dominant);
        CHECK_REL(modes[k].freq_hz, ref[k], 0.01, what);
        CHECK(modes[k].damping_ratio > 0, "mode %d damped", k + 1);
    }
    CHECK(strcmp(modes[0].dominant, "cab roll") == 0, "slowest mode is cab roll (%s)", modes[0].dominant);
}

/* Small road input: nonlinear RK4 response against the linear ZOH response.
 * The fitted dampers differ in compression and tension even at v -> 0, a
 * real nonlinearity that small inputs do not remove, so this runs on a truck
 * whose dampers are made linear and symmetric; the tire stays nonlinear. */
static void test_small_input(void)
{
    Params p;
    Model mm, *m = &mm;
    Linear ll, *lin = &ll;
    char err[256];
    params_default(&p);
    DamperFit *fits[4] = { &p.susp_front, &p.susp_rear, &p.mount_front, &p.mount_rear };
    for (int f = 0; f < 4; f++) {
        double c3 = 0.5 * (fits[f]->comp[2] + fits[f]->tens[2]);
        *fits[f] = (DamperFit){ { 0, 0, c3 }, { 0, 0, c3 } };
    }
    CHECK(model_init(m, &p, err, sizeof err) == 0 && linear_new(lin, m) == 0, "linear-damper truck");
    const double dt = 0.001, amp = 1e-4;
    ActuatorCfg act;
    actuator_cfg_default(&act);
    gsl_matrix *Ad = gsl_matrix_alloc(NX, NX), *Bu = gsl_matrix_alloc(NX, 4), *Bw = gsl_matrix_alloc(NX, 4);
    linear_discretize(lin, dt, Ad, Bu, Bw);
    double x[NX] = { 0 }, xl[NX] = { 0 }, y[NX], u[4] = { 0 };
    memcpy(x, m->q0, sizeof m->q0);
    double worst = 0, peak = 0;
    for (int k = 0; k < 3000; k++) {
        double t = k * dt, ra[4], rb[4], rm[4];
        for (int i = 0; i < 4; i++) {
            double ph = i * 0.7;
            ra[i] = amp * sin(2 * M_PI * 1.5 * t + ph);
            rb[i] = amp * sin(2 * M_PI * 1.5 * (t + dt) + ph);
            rm[i] = 0.5 * (ra[i] + rb[i]);   /* the ZOH sees the road held at mid-step */
        }
        model_step(m, x, ra, rb, &act, u, dt);
        for (size_t i = 0; i < NX; i++) {
            y[i] = 0;
            for (size_t j = 0; j < NX; j++) y[i] += gsl_matrix_get(Ad, i, j) * xl[j];
            for (size_t j = 0; j < 4; j++) y[i] += gsl_matrix_get(Bw, i, j) * rm[j];
        }
        memcpy(xl, y, sizeof xl);
        double dz = x[Q_ZC] - m->q0[Q_ZC];
        worst = fmax(worst, fabs(dz - xl[Q_ZC]));
        peak = fmax(peak, fabs(xl[Q_ZC]));
    }
    CHECK(peak > 0.5 * amp, "the cab responds (peak %g m)", peak);
    /* the damper fits are not linear at small velocity (c2 term), so allow a few % */
    CHECK(worst < 0.01 * peak, "nonlinear cab heave follows the linear model (max diff %g of %g m)", worst, peak);
    printf("  small input: max |nonlinear - linear| cab heave %.3g m of peak %.3g m\n", worst, peak);
    gsl_matrix_free(Ad);
    gsl_matrix_free(Bu);
    gsl_matrix_free(Bw);
    linear_free(lin);
}

/* Damper laws: continuous, monotone, opposing velocity. */
static void test_dampers(const Model *m)
{
    for (int e = E_SUSP; e < NELEM; e++) {
        double prev = -INFINITY;
        int monotone = 1, opposes = 1;
        for (double v = -1.5; v <= 1.5; v += 0.0005) {
            double f = damper_force(&m->damper[e], v);
            if (f < prev - 1e-9) monotone = 0;
            if (f * v < 0) opposes = 0;
            prev = f;
        }
        CHECK(monotone, "damper %d never decreases with velocity", e);
        CHECK(opposes, "damper %d force opposes velocity", e);
    }
    /* the rear mount compression fit bends over near 169 mm/s: flat beyond */
    const DamperSide *rc = &m->damper[E_MOUNT + 2].comp;
    CHECK(rc->v_e < 200 && rc->slope == 0, "rear mount compression capped at its maximum (v_e %.1f)", rc->v_e);
    CHECK(tire_force(&m->p, -0.001) == 0, "tire pulls nothing");
}

/* The two readings of the tire fit's units: in cm the same force needs ten
 * times the deflection, so the tangent stiffness is a tenth. */
static void test_tire_reading(void)
{
    Params mm, cm;
    params_default(&mm);
    mm.tire_fit_unit = TIRE_FIT_MM;
    cm = mm;
    cm.tire_fit_unit = TIRE_FIT_CM;
    const double x = 0.003;
    CHECK_REL(tire_force(&cm, 10 * x), tire_force(&mm, x), 1e-12, "cm reading: 10x the deflection for one force [N]");
    CHECK_REL(tire_stiffness(&cm, 10 * x), tire_stiffness(&mm, x) / 10, 1e-12, "cm reading: a tenth of the stiffness");
    /* 0.3857 * 800 + 372.18 = 680.74 N/cm^2, 0.0138 * 800 - 4.8361 = 6.2039 N/cm at 3 cm */
    CHECK_REL(tire_force(&cm, 0.03), 680.74 * 9 + 6.2039 * 3, 1e-12, "cm reading at 3 cm against the fit by hand [N]");
}

/* Soft frame springs on soft tires sag far from the solver's start; the
 * equilibrium is still found, and it is one. */
static void test_soft_equilibrium(void)
{
    Params p;
    Model m;
    char err[256];
    params_default(&p);
    p.tire_fit_unit = TIRE_FIT_CM;
    p.k_susp_front = 150e3;
    p.k_susp_rear = 225e3;
    p.k_mount_front = 120e3;
    p.k_mount_rear = 80e3;
    CHECK(model_init(&m, &p, err, sizeof err) == 0, "soft truck on cm-read tires builds: %s", err);
    test_equilibrium(&m);
    CHECK(m.defl0[E_TIRE] > 0.03, "its front tire compressed %.1f mm (a truck tire's tens of mm)", m.defl0[E_TIRE] * 1e3);
}

int main(void)
{
    Params p;
    Model m;
    Linear lin;
    char err[256];
    params_default(&p);
    CHECK(model_init(&m, &p, err, sizeof err) == 0, "model builds: %s", err);
    CHECK(linear_new(&lin, &m) == 0, "linearises");
    test_symmetry(&lin);
    test_equilibrium(&m);
    test_energy(&m, &lin);
    test_zoh(&lin);
    test_modes();
    test_small_input();
    test_dampers(&m);
    test_tire_reading();
    test_soft_equilibrium();
    linear_free(&lin);
    return tu_done("test_model");
}
