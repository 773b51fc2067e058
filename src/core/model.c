/*
 * model.c -- assembling and integrating the nonlinear truck model.
 *
 * The element Jacobians are the whole geometry: a point at (x, y) on a body
 * with heave z, pitch th and roll ph sits at z + x th + y ph, so its
 * row is [1, x, y] over that body's coordinates.  Everything else, forces,
 * equilibrium and linearisation, is written once in terms of those rows.
 */
#include "model.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_multiroots.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#define EQUILIBRIUM_TOL 1e-9     /* N: residual force accepted at rest */
#define EQUILIBRIUM_MAX_ITER 200
#define EQUILIBRIUM_GRAVITY_STEPS 8  /* continuation steps when the full load fails */

/* Adds s * [1, x, y] at the body whose heave coordinate is qz. */
static void add_point(double row[NQ], int qz, double x, double y, double s)
{
    row[qz] += s;
    row[qz + 1] += s * x;
    row[qz + 2] += s * y;
}

static void build_geometry(Model *m)
{
    const Params *p = &m->p;
    /* wheel order 1 FL, 2 FR, 3 RR, 4 RL (paper Eq. 4) */
    const double sx[4] = { p->d1, p->d1, -p->d2, -p->d2 };
    const double fy[4] = { p->d4, -p->d3, -p->d3, p->d4 };
    const double bx[4] = { p->b1, p->b1, p->b2, p->b2 };
    const double ax[4] = { p->a1, p->a1, -p->a2, -p->a2 };
    const double ay[4] = { p->a4, -p->a3, -p->a3, p->a4 };

    memset(m->jac, 0, sizeof m->jac);
    for (int i = 0; i < 4; i++) {
        int front = i < 2;
        /* tire: compression = road - wheel */
        m->jac[E_TIRE + i][Q_ZW1 + i] = -1;
        /* suspension: compression = wheel - frame point */
        m->jac[E_SUSP + i][Q_ZW1 + i] = 1;
        add_point(m->jac[E_SUSP + i], Q_ZF, sx[i], fy[i], -1);
        /* cab mount: compression = frame-side point - cab-side point */
        add_point(m->jac[E_MOUNT + i], Q_ZF, bx[i], fy[i], 1);
        add_point(m->jac[E_MOUNT + i], Q_ZC, ax[i], ay[i], -1);

        m->k[E_SUSP + i] = front ? p->k_susp_front : p->k_susp_rear;
        m->k[E_MOUNT + i] = front ? p->k_mount_front : p->k_mount_rear;
        m->mass[Q_ZW1 + i] = front ? p->m_wheel_front : p->m_wheel_rear;
    }
    m->mass[Q_ZF] = p->m_frame;
    m->mass[Q_THF] = p->i_frame_pitch;
    m->mass[Q_PHF] = p->i_frame_roll;
    m->mass[Q_ZC] = p->m_cab;
    m->mass[Q_THC] = p->i_cab_pitch;
    m->mass[Q_PHC] = p->i_cab_roll;
}

static double dot(const double *a, const double *b)
{
    double s = 0;
    for (int i = 0; i < NQ; i++) s += a[i] * b[i];
    return s;
}

void model_deflections(const Model *m, const double q[NQ], const double road[NWHEEL],
                       double defl[NELEM])
{
    for (int e = 0; e < NELEM; e++) defl[e] = dot(m->jac[e], q);
    for (int i = 0; i < NWHEEL; i++) defl[E_TIRE + i] += road[i];
}

static int is_heave(int q) { return q <= Q_ZW4 || q == Q_ZF || q == Q_ZC; }

/* Static generalised force: springs and gravity, no dampers, no stops. */
static void static_force(const Model *m, const double q[NQ], const double road[NWHEEL], double g,
                         double f[NELEM], double Q[NQ])
{
    double defl[NELEM];
    model_deflections(m, q, road, defl);
    for (int j = 0; j < NQ; j++) Q[j] = is_heave(j) ? -m->mass[j] * g : 0;
    for (int e = 0; e < NELEM; e++) {
        f[e] = e < E_SUSP ? tire_force(&m->p, defl[e]) : m->k[e] * defl[e];
        for (int j = 0; j < NQ; j++) Q[j] -= m->jac[e][j] * f[e];
    }
}

typedef struct { const Model *m; const double *road; double g; } EqCtx;

static int eq_f(const gsl_vector *x, void *ctx, gsl_vector *out)
{
    const EqCtx *c = ctx;
    double f[NELEM], Q[NQ];
    static_force(c->m, x->data, c->road, c->g, f, Q);
    for (int j = 0; j < NQ; j++) gsl_vector_set(out, (size_t)j, Q[j]);
    return GSL_SUCCESS;
}

/* dQ/dq = -sum_e k_e J_e' J_e with the tire's tangent stiffness. */
static int eq_df(const gsl_vector *x, void *ctx, gsl_matrix *jm)
{
    const EqCtx *c = ctx;
    double defl[NELEM];
    model_deflections(c->m, x->data, c->road, defl);
    gsl_matrix_set_zero(jm);
    for (int e = 0; e < NELEM; e++) {
        double k = e < E_SUSP ? tire_stiffness(&c->m->p, defl[e]) : c->m->k[e];
        for (int i = 0; i < NQ; i++)
            for (int j = 0; j < NQ; j++)
                *gsl_matrix_ptr(jm, (size_t)i, (size_t)j) -= k * c->m->jac[e][i] * c->m->jac[e][j];
    }
    return GSL_SUCCESS;
}

static int eq_fdf(const gsl_vector *x, void *ctx, gsl_vector *f, gsl_matrix *jm)
{
    eq_f(x, ctx, f);
    return eq_df(x, ctx, jm);
}

/* Newton from x at gravity g: 0, or -1 when it does not converge. */
static int solve_at(const Model *m, const double road[NWHEEL], double g, gsl_multiroot_fdfsolver *s, gsl_vector *x)
{
    EqCtx ctx = { m, road, g };
    gsl_multiroot_function_fdf fn = { eq_f, eq_df, eq_fdf, NQ, &ctx };
    int status = GSL_CONTINUE;
    if (gsl_multiroot_fdfsolver_set(s, &fn, x)) return -1;
    for (int it = 0; it < EQUILIBRIUM_MAX_ITER && status == GSL_CONTINUE; it++) {
        if (gsl_multiroot_fdfsolver_iterate(s)) break;
        status = gsl_multiroot_test_residual(s->f, EQUILIBRIUM_TOL);
    }
    if (status != GSL_SUCCESS) return -1;
    gsl_vector_memcpy(x, s->x);
    return 0;
}

int model_equilibrium(Model *m, const double road[NWHEEL])
{
    gsl_multiroot_fdfsolver *s = gsl_multiroot_fdfsolver_alloc(gsl_multiroot_fdfsolver_hybridsj, NQ);
    gsl_vector *x = gsl_vector_calloc(NQ);
    int rc = -1;
    if (!s || !x) goto done;
    if (m->have_eq) {
        /* From the last equilibrium, the wheels moved with their road: a
         * soft tire's Newton start 5 mm from the road can lie outside the
         * basin when the four road heights differ. */
        for (int i = 0; i < NQ; i++) gsl_vector_set(x, (size_t)i, m->q0[i]);
        for (int i = 0; i < NWHEEL; i++) gsl_vector_set(x, (size_t)i, m->q0[i] + road[i] - m->road0[i]);
        if (solve_at(m, road, m->p.g, s, x)) goto done;
    } else {
        /* Every tire a little compressed so the tangent stiffness is not
         * zero; soft springs sag far from that start, so gravity is raised
         * in steps, each solved from the last (a continuation), when the
         * full load at once does not converge. */
        for (int i = 0; i < NWHEEL; i++) gsl_vector_set(x, (size_t)i, road[i] - 0.005);
        gsl_vector *start = gsl_vector_alloc(NQ);
        if (!start) goto done;
        gsl_vector_memcpy(start, x);
        int failed = solve_at(m, road, m->p.g, s, x);
        if (failed) {
            gsl_vector_memcpy(x, start);
            failed = 0;
            for (int k = 1; k <= EQUILIBRIUM_GRAVITY_STEPS && !failed; k++)
                failed = solve_at(m, road, m->p.g * k / EQUILIBRIUM_GRAVITY_STEPS, s, x);
        }
        gsl_vector_free(start);
        if (failed) goto done;
    }
    memcpy(m->q0, x->data, sizeof m->q0);
    memcpy(m->road0, road, sizeof m->road0);
    double Q[NQ];
    static_force(m, m->q0, road, m->p.g, m->f0, Q);
    model_deflections(m, m->q0, road, m->defl0);
    for (int i = 0; i < NWHEEL; i++) m->k[E_TIRE + i] = tire_stiffness(&m->p, m->defl0[E_TIRE + i]);
    m->have_eq = 1;
    rc = 0;
done:
    gsl_multiroot_fdfsolver_free(s);
    gsl_vector_free(x);
    return rc;
}

int model_init(Model *m, const Params *p, char *err, size_t errlen)
{
    static const char *const fit_names[] = { "susp_damper_front", "susp_damper_rear",
                                             "mount_damper_front", "mount_damper_rear" };
    const DamperFit *fits[4] = { &p->susp_front, &p->susp_rear, &p->mount_front, &p->mount_rear };
    const double zero[NWHEEL] = { 0 };
    const char *msg = params_check(p);

    memset(m, 0, sizeof *m);
    m->p = *p;
    if (msg) {
        snprintf(err, errlen, "%s", msg);
        return -1;
    }
    build_geometry(m);
    for (int i = 0; i < 4; i++) {
        int front = i < 2;
        for (int k = 0; k < 2; k++) {     /* k = 0 suspension, 1 mount */
            int f = 2 * k + (front ? 0 : 1);
            if (damper_init(&m->damper[(k ? E_MOUNT : E_SUSP) + i], fits[f])) {
                snprintf(err, errlen, "vehicle.%s: a damper fit must start rising (c3 > 0)", fit_names[f]);
                return -1;
            }
        }
    }
    if (model_equilibrium(m, zero)) {
        snprintf(err, errlen, "vehicle: no static equilibrium found (is the truck too heavy for its springs?)");
        return -1;
    }
    for (int i = 0; i < NMOUNT; i++) {
        if (fabs(m->defl0[E_MOUNT + i]) > 0.5 || m->defl0[E_TIRE + i] <= 0) {
            snprintf(err, errlen, "vehicle: the static equilibrium is implausible (mount %d compressed %.0f mm)",
                     i + 1, m->defl0[E_MOUNT + i] * 1e3);
            return -1;
        }
    }
    return 0;
}

void model_deriv(const Model *m, const double x[NX], const double road[NWHEEL],
                 const ActuatorCfg *act, const double u[NMOUNT],
                 double xdot[NX], ModelForces *out)
{
    const double *q = x, *qd = x + NQ;
    double Q[NQ];
    ModelForces local;
    ModelForces *fo = out ? out : &local;

    for (int j = 0; j < NQ; j++) Q[j] = is_heave(j) ? -m->mass[j] * m->p.g : 0;
    for (int e = 0; e < NELEM; e++) {
        double defl = dot(m->jac[e], q), rate = dot(m->jac[e], qd), f;
        if (e < E_SUSP) {
            f = tire_force(&m->p, defl + road[e - E_TIRE]);
        } else if (e < E_MOUNT) {
            f = m->k[e] * defl + damper_force(&m->damper[e], rate);
        } else {
            int i = e - E_MOUNT;
            double travel = defl - m->defl0[e], over = fabs(travel) - m->p.s_max;
            double passive = damper_force(&m->damper[e], rate);
            double applied = actuator_apply(act, passive, u ? u[i] : 0, &fo->mount_excess[i]);
            fo->mount_travel[i] = travel;
            fo->mount_rate[i] = rate;
            fo->mount_passive[i] = passive;
            fo->mount_damper[i] = applied;
            fo->on_bumpstop[i] = over > 0;
            f = m->k[e] * defl + applied;
            if (over > 0) f += copysign(m->p.k_bumpstop * over, travel);
        }
        fo->elem[e] = f;
        for (int j = 0; j < NQ; j++) Q[j] -= m->jac[e][j] * f;
    }
    for (int j = 0; j < NQ; j++) {
        xdot[j] = qd[j];
        xdot[NQ + j] = Q[j] / m->mass[j];
    }
}

void model_step(const Model *m, double x[NX], const double road_a[NWHEEL],
                const double road_b[NWHEEL], const ActuatorCfg *act,
                const double u[NMOUNT], double dt)
{
    double k1[NX], k2[NX], k3[NX], k4[NX], xt[NX], mid[NWHEEL];
    for (int i = 0; i < NWHEEL; i++) mid[i] = 0.5 * (road_a[i] + road_b[i]);

    model_deriv(m, x, road_a, act, u, k1, NULL);
    for (int i = 0; i < NX; i++) xt[i] = x[i] + 0.5 * dt * k1[i];
    model_deriv(m, xt, mid, act, u, k2, NULL);
    for (int i = 0; i < NX; i++) xt[i] = x[i] + 0.5 * dt * k2[i];
    model_deriv(m, xt, mid, act, u, k3, NULL);
    for (int i = 0; i < NX; i++) xt[i] = x[i] + dt * k3[i];
    model_deriv(m, xt, road_b, act, u, k4, NULL);
    for (int i = 0; i < NX; i++) x[i] += dt / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
}

double model_energy(const Model *m, const double x[NX])
{
    double e = 0, dq[NQ];
    for (int j = 0; j < NQ; j++) {
        dq[j] = x[j] - m->q0[j];
        e += 0.5 * m->mass[j] * x[NQ + j] * x[NQ + j];
    }
    for (int el = 0; el < NELEM; el++) {
        double d = dot(m->jac[el], dq);
        e += 0.5 * m->k[el] * d * d;
    }
    return e;
}
