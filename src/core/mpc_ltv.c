/*
 * mpc_ltv.c -- the side table and the stage of mpc_ltv.h.
 *
 * Every input of a stage enters through the same integral of the state
 * transition, Psi = int_0^ts e^(A t) dt: one exponential of [[A, I], [0, 0]] ts
 * per side combination gives Ad and Psi, and each input matrix is Psi times
 * its continuous one.  The continuous model of a combination is linear.h's
 * with the frame dampers at their side's slope.
 */
#include "mpc_ltv.h"

#include <gsl/gsl_linalg.h>
#include <math.h>
#include <string.h>

#include "linear.h"
#include "mpc_gemv.h"
#include "vec.h"

#define KN_PER_N 1e-3
_Static_assert(NWHEEL == 4 && NMOUNT == 4, "the fast stage's inputs are four columns (mpc_gemv4c)");

/* Continuous input columns of a generalised force -J_e' f / M per element e
 * of the group starting at `first` (mounts, frame suspensions, tires). */
static void force_columns(const Model *m, int first, double B[NX][NWHEEL])
{
    memset(B, 0, sizeof(double[NX][NWHEEL]));
    for (int j = 0; j < NQ; j++)
        for (int i = 0; i < NWHEEL; i++) B[NQ + j][i] = -m->jac[first + i][j] / m->mass[j];
}

/* out = Psi B for a continuous B of NWHEEL columns, scaled. */
static void through_psi(const gsl_matrix *ex, const double B[NX][NWHEEL], double scale, double out[NX][NWHEEL])
{
    for (int r = 0; r < NX; r++)
        for (int c = 0; c < NWHEEL; c++) {
            double s = 0;
            for (int l = 0; l < NX; l++) s += gsl_matrix_get(ex, (size_t)r, (size_t)(NX + l)) * B[l][c];
            out[r][c] = s * scale;
        }
}

static int side_stage(const Model *base, int sides, double ts, MpcStage *st)
{
    Model m = *base;
    for (int i = 0; i < NWHEEL; i++) {
        Damper *d = &m.damper[E_SUSP + i];
        double c = sides >> i & 1 ? d->tens.c[2] : d->comp.c[2];
        d->comp.c[2] = d->tens.c[2] = c;   /* damper_slope0 is then the side's slope */
    }
    Linear lin;
    if (linear_new(&lin, &m)) return -1;
    gsl_matrix *aug = gsl_matrix_calloc(2 * NX, 2 * NX), *ex = gsl_matrix_alloc(2 * NX, 2 * NX);
    int rc = -1;
    if (!aug || !ex) goto done;
    for (size_t i = 0; i < NX; i++) {
        for (size_t j = 0; j < NX; j++) gsl_matrix_set(aug, i, j, gsl_matrix_get(lin.A, i, j) * ts);
        gsl_matrix_set(aug, i, NX + i, ts);
    }
    if (gsl_linalg_exponential_ss(aug, ex, GSL_PREC_DOUBLE)) goto done;
    for (size_t i = 0; i < NX; i++)
        for (size_t j = 0; j < NX; j++) st->Ad[i][j] = gsl_matrix_get(ex, i, j);
    double B[NX][NWHEEL];
    force_columns(&m, E_MOUNT, B);
    through_psi(ex, B, 1 / KN_PER_N, st->Bd);
    force_columns(&m, E_SUSP, B);
    through_psi(ex, B, 1, st->Gs);
    force_columns(&m, E_TIRE, B);
    through_psi(ex, B, 1, st->Gt);
    /* the road acts through the tire's tangent stiffness */
    for (int r = 0; r < NX; r++)
        for (int c = 0; c < NWHEEL; c++) st->Ed[r][c] = st->Gt[r][c] * m.k[E_TIRE + c];
    rc = 0;
done:
    gsl_matrix_free(aug);
    gsl_matrix_free(ex);
    linear_free(&lin);
    return rc;
}

int mpc_ltv_init(MpcLtv *t, const Model *m, double ts)
{
    t->m = *m;
    t->fast = 0;
    for (int i = 0; i < NWHEEL; i++) {
        t->c_side[i][0] = m->damper[E_SUSP + i].comp.c[2] * 1e3;
        t->c_side[i][1] = m->damper[E_SUSP + i].tens.c[2] * 1e3;
    }
    for (int s = 0; s < MPC_SIDES; s++) {
        const MpcStage *st = &t->side[s];
        if (side_stage(m, s, ts, &t->side[s])) return -1;
        for (int r = 0; r < NX; r++)
            for (int c = 0; c < NWHEEL; c++) {
                t->in_cols[s][0][c][r] = st->Bd[r][c];
                t->in_cols[s][1][c][r] = st->Ed[r][c];
                t->in_cols[s][2][c][r] = st->Gs[r][c];
                t->in_cols[s][3][c][r] = st->Gt[r][c];
            }
    }
    return 0;
}

/* What the nonlinear elements of state x feel: each frame damper's
 * velocity, each tire's and mount's compression by the truck (the road
 * not yet added). */
typedef struct Motion {
    double v[NWHEEL], tire[NWHEEL], travel[NMOUNT];
} Motion;

static void motion(const MpcLtv *t, const double x[NX], Motion *mo)
{
    const Model *m = &t->m;
    if (t->fast) {
        mpc_gemv(m->jac[E_SUSP], NWHEEL, NQ, NQ, x + NQ, mo->v, 0);
        mpc_gemv(m->jac[E_TIRE], NWHEEL, NQ, NQ, x, mo->tire, 0);
        mpc_gemv(m->jac[E_MOUNT], NMOUNT, NQ, NQ, x, mo->travel, 0);
        return;
    }
    for (int i = 0; i < NWHEEL; i++) {
        mo->v[i] = vec_dot(m->jac[E_SUSP + i], x + NQ, NQ);
        mo->tire[i] = vec_dot(m->jac[E_TIRE + i], x, NQ);
        mo->travel[i] = vec_dot(m->jac[E_MOUNT + i], x, NQ);
    }
}

static int sides_of(const Motion *mo)
{
    int sides = 0;
    for (int i = 0; i < NWHEEL; i++)
        if (mo->v[i] < 0) sides |= 1 << i;
    return sides;
}

int mpc_ltv_sides(const MpcLtv *t, const double x[NX])
{
    Motion mo;
    motion(t, x, &mo);
    return sides_of(&mo);
}

/* The forces a stage holds: at the state of motion mo, what each nonlinear
 * element gives beyond the linear law of the stage's sides. */
static void held_forces(const MpcLtv *t, const Motion *mo, const double w[NWHEEL], int sides,
                        double rs[NWHEEL], double rt[NWHEEL], double rb[NMOUNT])
{
    const Model *m = &t->m;
    for (int i = 0; i < NWHEEL; i++) {
        /* frame damper: the curve beyond the side's slope */
        double v = mo->v[i];
        rs[i] = damper_force(&m->damper[E_SUSP + i], v) - t->c_side[i][sides >> i & 1] * v;
        /* tire: the fit beyond its tangent at the static load, lift-off included */
        double dx = mo->tire[i] + w[i];
        rt[i] = tire_force(&m->p, m->defl0[E_TIRE + i] + dx) - m->f0[E_TIRE + i] - m->k[E_TIRE + i] * dx;
        /* mount: the bump stop beyond the travel limit [kN] */
        double travel = mo->travel[i], over = fabs(travel) - m->p.s_max;
        rb[i] = over > 0 ? copysign(m->p.k_bumpstop * over, travel) * KN_PER_N : 0;
    }
}

/* xn = Ad x + Bd (u + rb) + Ed w + Gs rs + Gt rt for side combination
 * `sides`, the products summed left to right; the fast stage is given
 * Ad x in ax. */
static void stage(const MpcLtv *t, int sides, const double x[NX], const double ax[NX], const double u[NMOUNT],
                  const double w[NWHEEL], const double rs[NWHEEL], const double rt[NWHEEL], const double rb[NMOUNT],
                  double xn[NX])
{
    const MpcStage *st = &t->side[sides];
    double um[NMOUNT];
    for (int i = 0; i < NMOUNT; i++) um[i] = u[i] + rb[i];
    if (t->fast) {
        const double *in[4] = { um, w, rs, rt };
        memcpy(xn, ax, NX * sizeof *xn);
        for (int k = 0; k < 4; k++) mpc_gemv4c(&t->in_cols[sides][k][0][0], NX, in[k], xn, 1);
        return;
    }
    for (int r = 0; r < NX; r++)
        xn[r] = vec_dot(st->Ad[r], x, NX) + vec_dot(st->Bd[r], um, NMOUNT) + vec_dot(st->Ed[r], w, NWHEEL) +
                vec_dot(st->Gs[r], rs, NWHEEL) + vec_dot(st->Gt[r], rt, NWHEEL);
}

void mpc_ltv_step(const MpcLtv *t, const double x[NX], const double u[NMOUNT], const double w[NWHEEL],
                  double xn[NX], int *sides_out)
{
    double rs[NWHEEL], rt[NWHEEL], rb[NMOUNT], mid[NX], ax[NX];
    /* Held at the start of the stage, the forces are first-order accurate
     * only (the wheels' 10-50 Hz motion moves them within a stage); a
     * predictor step gives the stage's midpoint, where sides and forces are
     * taken for the real step.  Both steps start from x: the fast stage
     * takes Ad x once unless the midpoint's sides differ. */
    Motion mo;
    motion(t, x, &mo);
    int sides = sides_of(&mo);
    if (t->fast) mpc_gemv(&t->side[sides].Ad[0][0], NX, NX, NX, x, ax, 0);
    held_forces(t, &mo, w, sides, rs, rt, rb);
    stage(t, sides, x, ax, u, w, rs, rt, rb, mid);
    for (int r = 0; r < NX; r++) mid[r] = 0.5 * (mid[r] + x[r]);
    motion(t, mid, &mo);
    int mid_sides = sides_of(&mo);
    if (t->fast && mid_sides != sides) mpc_gemv(&t->side[mid_sides].Ad[0][0], NX, NX, NX, x, ax, 0);
    sides = mid_sides;
    held_forces(t, &mo, w, sides, rs, rt, rb);
    stage(t, sides, x, ax, u, w, rs, rt, rb, xn);
    if (sides_out) *sides_out = sides;
}
