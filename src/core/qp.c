/* qp.c -- Goldfarb-Idnani dual active-set QP solver with warm start.
 *
 * Goldfarb and Idnani (1983): start from the unconstrained minimum -H^-1 g and
 * add violated constraints one at a time, dropping active ones whose multiplier
 * would turn negative. Every iterate is the minimum over its active set, so
 * no feasible starting point is needed (the MPC never has one) and strict
 * convexity keeps every step well defined. The method maintains
 *
 *     J = L^-T Q,   J'N = [R; 0]     (H = L L', N = active normals, R upper
 *                                     triangular, Q orthogonal)
 *
 * and updates J and R with Givens rotations as constraints enter and leave,
 * O(n^2) per change; H is factored only once, in qp_set_hessian().
 *
 * Warm start: consecutive MPC problems differ little and their rows do not
 * change, so the previous active set is kept together with its J and R. A
 * triangular solve with R puts x on that set's face; members whose multiplier
 * comes out negative are dropped, and the dual iteration goes on from there,
 * usually a handful of changes instead of tens.
 *
 * Pricing (finding violated constraints) costs O(m n) a pass, so one pass
 * hands several of the most violated to the iteration, each rechecked in
 * O(n) before it enters.
 *
 * QP_FAST runs the products of pricing and of a step, the sums of scaled
 * columns and the triangle of the unconstrained minimum four rows or
 * sixteen entries at a time (mpc_gemv.h), each sum in the order of the
 * plain loop: the same bits, sooner.
 *
 * Inside, every limit is a one-sided constraint n'x >= b: side +1 is a lower
 * limit (n = a, b = lo), side -1 an upper one (n = -a, b = -hi); a soft row
 * adds e_s to n. Ids 0..n-1 are the bounds on x, ids n.. the rows, so an id
 * survives a change of m.
 */
#include "qp.h"

#include "mpc_gemv.h"
#include "vec.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* A constraint counts as violated when n'x - b < -QP_FEAS_TOL |n|. */
#define QP_FEAS_TOL 1e-10
/* A new normal is taken as dependent on the active ones when the part of
 * L^-1 n outside their span has relative squared size below this (an angle
 * of about 1e-9 rad): adding it would make R numerically singular. */
#define QP_DEP_TOL 1e-18
/* Largest relative asymmetry accepted in H; it is symmetrised anyway. */
#define QP_SYM_TOL 1e-9
/* A warm solve whose KKT residual exceeds this, relative to 1 + |g|, is
 * redone cold: a safety net against rounding drift in a J and R that have
 * been updated over thousands of solves. */
#define QP_RETRY_TOL 1e-7
/* Violated constraints one pricing pass hands to the iteration. */
#define QP_CANDIDATES 8

struct Qp {
    int n, max_rows;
    int have_h;         /* a good Hessian is set */
    int q;              /* active constraints */
    int m;              /* rows of the last solve (for qp_multipliers) */
    int fast;           /* QP_FAST in this solve's flags */
    double *H;          /* n*n row-major, symmetrised */
    double *J0;         /* L^-T, column-major: column k at J0 + k*n */
    double *J;          /* current J, column-major */
    double *R;          /* upper triangular q*q, column-major, column stride n */
    double *N;          /* normal of active constraint k at N + slot[k]*n */
    double *u;          /* n+1: active multipliers, then the entering one */
    double *x_unc;      /* -H^-1 g */
    double *gap;        /* n, by slot: b - n'x_unc of the active constraints */
    double *d, *z, *r, *np, *w;  /* step workspace, n each (r: n+1) */
    double *ax;         /* max_rows: a_i'x at the last pricing pass */
    double *y, *zb;     /* multipliers for the KKT check: max_rows, n */
    int *act;           /* n: id of active constraint k */
    int *slot;          /* n: a permutation; the first q entries are in use,
                         * so a deletion moves ints, not normals */
    signed char *side;  /* n: side of active constraint k */
    signed char *state; /* n+max_rows: side of each id when active, else 0 */
    int *soft;          /* max_rows: slack variable of each row or -1 */
    int n_cand;         /* candidates of the last pricing pass */
    int cand_c[QP_CANDIDATES];     /* 2*id + (side < 0), most violated first */
    double cand_v[QP_CANDIDATES];  /* their violations */
};

/* The data of one solve, passed around instead of eight arguments. */
typedef struct Prob {
    const double *g, *A, *lo, *hi, *lb, *ub;
    int m;
} Prob;

Qp *qp_new(int n, int max_rows)
{
    if (n < 1 || max_rows < 0 || n > 4096 || max_rows > (1 << 20))
        return NULL;
    size_t nn = (size_t)n * n;
    size_t nd = 5 * nn + 9 * (size_t)n + 2 + 2 * (size_t)max_rows;
    size_t ni = 2 * (size_t)n + (size_t)max_rows;
    size_t nc = 2 * (size_t)n + (size_t)max_rows;
    Qp *qp = calloc(1, sizeof *qp);
    char *mem = calloc(1, nd * sizeof(double) + ni * sizeof(int) + nc);
    if (!qp || !mem) {
        free(qp);
        free(mem);
        return NULL;
    }
    double *p = (double *)mem;
    qp->n = n;
    qp->max_rows = max_rows;
    qp->H = p;  p += nn;
    qp->J0 = p; p += nn;
    qp->J = p;  p += nn;
    qp->R = p;  p += nn;
    qp->N = p;  p += nn;
    qp->u = p;  p += n + 1;
    qp->x_unc = p; p += n;
    qp->gap = p; p += n;
    qp->d = p;  p += n;
    qp->z = p;  p += n;
    qp->r = p;  p += n + 1;
    qp->np = p; p += n;
    qp->w = p;  p += n;
    qp->zb = p; p += n;
    qp->ax = p; p += max_rows;
    qp->y = p;  p += max_rows;
    int *ip = (int *)p;
    qp->act = ip;  ip += n;
    qp->slot = ip; ip += n;
    qp->soft = ip; ip += max_rows;
    qp->side = (signed char *)ip;
    qp->state = qp->side + n;
    for (int i = 0; i < max_rows; i++)
        qp->soft[i] = -1;
    return qp;
}

void qp_free(Qp *qp)
{
    if (!qp)
        return;
    free(qp->H);  /* the start of the one workspace block */
    free(qp);
}

/* Forgets the active set: J = L^-T, nothing active. */
static void reset(Qp *qp)
{
    memcpy(qp->J, qp->J0, (size_t)qp->n * qp->n * sizeof(double));
    memset(qp->state, 0, (size_t)(qp->n + qp->max_rows));
    qp->q = 0;
    for (int k = 0; k < qp->n; k++)
        qp->slot[k] = k;
}

int qp_set_hessian(Qp *qp, const double *H)
{
    int n = qp->n, rc = 0;
    for (int i = 0; i < n; i++)
        for (int j = 0; j <= i; j++) {
            double a = H[i * n + j], b = H[j * n + i];
            if (!isfinite(a) || !isfinite(b) || fabs(a - b) > QP_SYM_TOL * (fabs(a) + fabs(b)))
                rc = -1;
            qp->H[i * n + j] = qp->H[j * n + i] = 0.5 * (a + b);
        }
    /* Factor in J0's storage: the lower triangle of the row-major L^-1 is,
     * read column-major, exactly L^-T. A matrix that is not positive
     * definite comes back as a status (GSL's handler is off: gsl_errors.c). */
    memcpy(qp->J0, qp->H, (size_t)n * n * sizeof(double));
    gsl_matrix_view v = gsl_matrix_view_array(qp->J0, n, n);
    if (rc == 0 && (gsl_linalg_cholesky_decomp1(&v.matrix) != GSL_SUCCESS ||
                    gsl_linalg_tri_invert(CblasLower, CblasNonUnit, &v.matrix) != GSL_SUCCESS))
        rc = -1;
    for (int i = 0; i < n; i++)
        for (int j = i + 1; j < n; j++)
            qp->J0[i * n + j] = 0;
    for (int i = 0; rc == 0 && i < n * n; i++)
        if (!isfinite(qp->J0[i]))
            rc = -1;
    qp->have_h = rc == 0;
    reset(qp);
    return rc;
}

int qp_set_soft(Qp *qp, int row, int slack)
{
    if (row < 0 || row >= qp->max_rows || slack < -1 || slack >= qp->n)
        return -1;
    qp->soft[row] = slack;
    return 0;
}

/* ---- constraints ---- */

static double lower_of(const Prob *P, int n, int c)
{
    if (c < n)
        return P->lb ? P->lb[c] : -INFINITY;
    return P->lo[c - n];
}

static double upper_of(const Prob *P, int n, int c)
{
    if (c < n)
        return P->ub ? P->ub[c] : INFINITY;
    return P->hi[c - n];
}

/* b of constraint c on side s (n'x >= b). */
static double rhs(const Prob *P, int n, int c, int s)
{
    return s > 0 ? lower_of(P, n, c) : -upper_of(P, n, c);
}

/* Equalities keep a free-signed multiplier and are never dropped. A soft row
 * with lo == hi is two inequalities, as its sides relax apart. */
static int is_equality(const Qp *qp, const Prob *P, int c)
{
    return lower_of(P, qp->n, c) == upper_of(P, qp->n, c) && (c < qp->n || qp->soft[c - qp->n] < 0);
}

static void build_normal(const Qp *qp, const Prob *P, int c, int s, double *out)
{
    int n = qp->n;
    if (c < n) {
        memset(out, 0, (size_t)n * sizeof(double));
        out[c] = s;
        return;
    }
    const double *a = P->A + (size_t)(c - n) * n;
    for (int j = 0; j < n; j++)
        out[j] = s * a[j];
    if (qp->soft[c - n] >= 0)
        out[qp->soft[c - n]] += 1;
}

/* ---- factorisation updates ---- */

/* The dot and axpy kernels are vec.h's; the rotation is unrolled the same way. */
static void givens(double a, double b, double *c, double *s)
{
    double h = sqrt(a * a + b * b);
    *c = h > 0 ? a / h : 1;
    *s = h > 0 ? b / h : 0;
}

/* (x, y) <- (c x + s y, -s x + c y), the hot loop of every update. */
static void rotate(double *restrict x, double *restrict y, int len, double c, double s)
{
    int i = 0;
    for (; i + 4 <= len; i += 4) {
        double t0 = c * x[i] + s * y[i], t1 = c * x[i + 1] + s * y[i + 1];
        double t2 = c * x[i + 2] + s * y[i + 2], t3 = c * x[i + 3] + s * y[i + 3];
        y[i] = c * y[i] - s * x[i];
        y[i + 1] = c * y[i + 1] - s * x[i + 1];
        y[i + 2] = c * y[i + 2] - s * x[i + 2];
        y[i + 3] = c * y[i + 3] - s * x[i + 3];
        x[i] = t0;
        x[i + 1] = t1;
        x[i + 2] = t2;
        x[i + 3] = t3;
    }
    for (; i < len; i++) {
        double t = c * x[i] + s * y[i];
        y[i] = c * y[i] - s * x[i];
        x[i] = t;
    }
}

/* out = R^-1 in for the leading q*q block, by columns of R (contiguous). */
static void back_solve(const Qp *qp, const double *in, double *out)
{
    int n = qp->n;
    memcpy(out, in, (size_t)qp->q * sizeof(double));
    for (int i = qp->q - 1; i >= 0; i--) {
        out[i] /= qp->R[i * n + i];
        vec_axpy(out, -out[i], qp->R + (size_t)i * n, i);
    }
}

/* For the normal np of constraint (c, s): d = J'np, z = J2 d2 (the primal
 * step), r = R^-1 d1 (the change of the active multipliers). Returns
 * |d2|^2 = z'np and stores |d|^2 in *dd. */
static double compute_step(Qp *qp, int c, int s, const double *np, double *dd)
{
    int n = qp->n, q = qp->q;
    double *d = qp->d, *z = qp->z;
    if (c < n) {  /* a bound: J'e_c is row c of J */
        for (int j = 0; j < n; j++)
            d[j] = s * qp->J[j * n + c];
    } else if (qp->fast) {
        mpc_gemv(qp->J, n, n, n, np, d, 0);
    } else {
        for (int j = 0; j < n; j++)
            d[j] = vec_dot(qp->J + (size_t)j * n, np, n);
    }
    memset(z, 0, (size_t)n * sizeof(double));
    if (qp->fast)
        mpc_colsum(z, qp->J + (size_t)q * n, n, d + q, n - q, n);
    else
        for (int j = q; j < n; j++)
            vec_axpy(z, d[j], qp->J + (size_t)j * n, n);
    double d2 = vec_dot(d + q, d + q, n - q);
    back_solve(qp, d, qp->r);
    *dd = vec_dot(d, d, q) + d2;
    return d2;
}

/* The same after active constraint l was deleted with d rotated along
 * (delete_constraint(qp, l, qp->d)): d = J'np still holds for the new J,
 * the freed column q joins J2, so z gains one term and only r needs a
 * triangular solve -- O(n + q^2) instead of recomputing d in O(n^2). */
static double step_after_delete(Qp *qp, double *dd)
{
    int n = qp->n, q = qp->q;
    double *d = qp->d;
    vec_axpy(qp->z, d[q], qp->J + (size_t)q * n, n);
    double d2 = vec_dot(d + q, d + q, n - q);
    back_solve(qp, d, qp->r);
    *dd = vec_dot(d, d, q) + d2;
    return d2;
}

/* Appends (c, s) with normal np, using d from compute_step: rotations fold
 * d2 into its first entry, which becomes R's new diagonal. */
static void add_constraint(Qp *qp, int c, int s, const double *np)
{
    int n = qp->n, q = qp->q;
    double *d = qp->d, cs, sn;
    for (int j = n - 1; j > q; j--) {
        if (d[j] == 0)
            continue;
        givens(d[j - 1], d[j], &cs, &sn);
        d[j - 1] = cs * d[j - 1] + sn * d[j];
        d[j] = 0;
        rotate(qp->J + (size_t)(j - 1) * n, qp->J + (size_t)j * n, n, cs, sn);
    }
    memcpy(qp->R + (size_t)q * n, d, (size_t)(q + 1) * sizeof(double));
    memcpy(qp->N + (size_t)qp->slot[q] * n, np, (size_t)n * sizeof(double));
    qp->act[q] = c;
    qp->side[q] = (signed char)s;
    qp->state[c] = (signed char)s;
    qp->q++;
}

/* Removes active constraint l. R loses a column and turns Hessenberg from l
 * on; rotations of row pairs restore it, and J's columns follow. The
 * multiplier slot of an entering constraint (u[q]) moves down with the rest.
 * If w is given (q entries with R'w = gap of the face), the same rotations
 * keep that relation for the smaller face: its first q-1 entries are then
 * the new face's w, an O(q) update instead of a triangular solve. */
static void delete_constraint(Qp *qp, int l, double *w)
{
    int n = qp->n;
    double cs, sn;
    int freed = qp->slot[l];
    qp->state[qp->act[l]] = 0;
    for (int k = l; k < qp->q - 1; k++) {
        qp->act[k] = qp->act[k + 1];
        qp->side[k] = qp->side[k + 1];
        qp->slot[k] = qp->slot[k + 1];
        memcpy(qp->R + (size_t)k * n, qp->R + (size_t)(k + 1) * n, (size_t)(k + 2) * sizeof(double));
    }
    qp->slot[qp->q - 1] = freed;
    for (int k = l; k < qp->q; k++)
        qp->u[k] = qp->u[k + 1];
    qp->q--;
    for (int k = l; k < qp->q; k++) {
        double *R = qp->R;
        givens(R[k * n + k], R[k * n + k + 1], &cs, &sn);
        for (int j = k; j < qp->q; j++) {
            double a = R[j * n + k], b = R[j * n + k + 1];
            R[j * n + k] = cs * a + sn * b;
            R[j * n + k + 1] = cs * b - sn * a;
        }
        R[k * n + k + 1] = 0;
        rotate(qp->J + (size_t)k * n, qp->J + (size_t)(k + 1) * n, n, cs, sn);
        if (w)
            rotate(w + k, w + k + 1, 1, cs, sn);
    }
}

/* ---- the solve ---- */

/* Multipliers of the active set's face: with J1 R = H^-1 N and
 * R'R = N'H^-1 N, w = R^-T (b - N'x_unc) and u = R^-1 w; the point is then
 * x_unc + J1 w. b - N'x_unc comes from gap[] (by slot), filled once a solve. */
static void face_multipliers(Qp *qp)
{
    int n = qp->n;
    double *w = qp->w;
    for (int i = 0; i < qp->q; i++)
        w[i] = (qp->gap[qp->slot[i]] - vec_dot(qp->R + (size_t)i * n, w, i)) / qp->R[i * n + i];
    back_solve(qp, w, qp->u);
}

/* Keeps what is still valid of the previous active set (same side finite,
 * bitwise same normal), then drops the most negative multiplier until the
 * face is dual feasible, and puts x on it. Returns the active-set changes. */
static int warm_start(Qp *qp, const Prob *P, double *x)
{
    int n = qp->n, changes = 0;
    for (int k = qp->q - 1; k >= 0; k--) {
        int c = qp->act[k], s = qp->side[k];
        double b = 0;
        int ok = (c < n || c - n < P->m) && isfinite(b = rhs(P, n, c, s));
        if (ok && c < n) {
            /* a bound's normal is s e_c whatever the data: O(1) */
            qp->gap[qp->slot[k]] = b - s * qp->x_unc[c];
        } else if (ok) {
            build_normal(qp, P, c, s, qp->np);
            ok = memcmp(qp->np, qp->N + (size_t)qp->slot[k] * n, (size_t)n * sizeof(double)) == 0;
            qp->gap[qp->slot[k]] = b - vec_dot(qp->np, qp->x_unc, n);
        }
        if (!ok) {
            delete_constraint(qp, k, NULL);
            changes++;
        }
    }
    face_multipliers(qp);
    for (;;) {
        int worst = -1;
        double most = 0;
        for (int k = 0; k < qp->q; k++)
            if (qp->u[k] < most && !is_equality(qp, P, qp->act[k])) {
                most = qp->u[k];
                worst = k;
            }
        if (worst < 0)
            break;
        delete_constraint(qp, worst, qp->w);
        back_solve(qp, qp->w, qp->u);
        changes++;
    }
    memcpy(x, qp->x_unc, (size_t)n * sizeof(double));
    if (qp->fast)
        mpc_colsum(x, qp->J, n, qp->w, qp->q, n);
    else
        for (int k = 0; k < qp->q; k++)
            vec_axpy(x, qp->w[k], qp->J + (size_t)k * n, n);
    return changes;
}

/* Violation of inactive constraint (c, s) at x relative to its normal's
 * length, from ax = a'x for a row; <= 0 when satisfied. */
static double violation(const Qp *qp, const Prob *P, int c, int s, const double *x, double ax)
{
    int n = qp->n;
    if (c < n)
        return s > 0 ? lower_of(P, n, c) - x[c] : x[c] - upper_of(P, n, c);
    int i = c - n, sl = qp->soft[i];
    double xs = sl >= 0 ? x[sl] : 0;
    double v = s > 0 ? P->lo[i] - ax - xs : ax - xs - P->hi[i];
    if (v <= 0)
        return v;  /* the row's length is worth computing only now */
    const double *a = P->A + (size_t)i * n;
    double aa = vec_dot(a, a, n) + (sl >= 0);
    return aa > 0 ? v / sqrt(aa) : v;
}

/* Keeps (c, s, v) among the QP_CANDIDATES most violated, largest first. */
static void note_candidate(Qp *qp, int c, int s, double v)
{
    int k = qp->n_cand < QP_CANDIDATES ? qp->n_cand++ : QP_CANDIDATES;
    if (k == QP_CANDIDATES && v <= qp->cand_v[k - 1])
        return;
    if (k == QP_CANDIDATES)
        k--;
    for (; k > 0 && qp->cand_v[k - 1] < v; k--) {
        qp->cand_v[k] = qp->cand_v[k - 1];
        qp->cand_c[k] = qp->cand_c[k - 1];
    }
    qp->cand_v[k] = v;
    qp->cand_c[k] = 2 * c + (s < 0);
}

/* Full pricing pass: collects the most violated inactive constraints into
 * the candidate list and leaves a_i'x in qp->ax (the final pass thus serves
 * the KKT check). Returns the number of candidates, -1 on NaN data. */
static int price(Qp *qp, const Prob *P, const double *x)
{
    int n = qp->n;
    qp->n_cand = 0;
    for (int j = 0; j < n; j++)
        for (int s = 1; !qp->state[j] && s >= -1; s -= 2) {
            double v = violation(qp, P, j, s, x, 0);
            if (v > QP_FEAS_TOL)
                note_candidate(qp, j, s, v);
        }
    if (qp->fast)
        mpc_gemv(P->A, P->m, n, n, x, qp->ax, 0);
    for (int i = 0; i < P->m; i++) {
        if (P->lo[i] == -INFINITY && P->hi[i] == INFINITY)
            continue;
        double ax = qp->fast ? qp->ax[i] : (qp->ax[i] = vec_dot(P->A + (size_t)i * n, x, n));
        if (isnan(ax))
            return -1;
        for (int s = 1; !qp->state[n + i] && s >= -1; s -= 2) {
            double v = violation(qp, P, n + i, s, x, ax);
            if (v > QP_FEAS_TOL)
                note_candidate(qp, n + i, s, v);
        }
    }
    return qp->n_cand;
}

/* NaN anywhere, or crossed limits: the caller's bug, not an infeasible QP. */
static int bad_input(const Qp *qp, const Prob *P)
{
    for (int j = 0; j < qp->n; j++) {
        double l = lower_of(P, qp->n, j), u = upper_of(P, qp->n, j);
        if (!isfinite(P->g[j]) || isnan(l) || isnan(u) || l > u)
            return 1;
    }
    for (int i = 0; i < P->m; i++)
        if (isnan(P->lo[i]) || isnan(P->hi[i]) || P->lo[i] > P->hi[i])
            return 1;
    return 0;
}

/* Makes violated constraint (c, s) active: dual steps drop the active
 * constraint that blocks, until the full step is possible. */
static int enter(Qp *qp, const Prob *P, int c, int s, double *x, int max_iter, int *iter)
{
    int n = qp->n;
    build_normal(qp, P, c, s, qp->np);
    double sp = vec_dot(qp->np, x, n) - rhs(P, n, c, s);
    qp->u[qp->q] = 0;
    double dd, d2 = compute_step(qp, c, s, qp->np, &dd);
    for (;;) {
        if (*iter >= max_iter)
            return QP_MAX_ITER;
        ++*iter;
        double t1 = INFINITY, t2 = INFINITY;
        int l = -1;
        for (int k = 0; k < qp->q; k++)
            if (qp->r[k] > 0 && !is_equality(qp, P, qp->act[k])) {
                double t = fmax(qp->u[k], 0) / qp->r[k];
                if (t < t1) { t1 = t; l = k; }
            }
        if (d2 > QP_DEP_TOL * dd)
            t2 = -sp / d2;
        double t = fmin(t1, t2);
        if (t == INFINITY)
            return QP_INFEASIBLE;
        if (t2 < INFINITY) {
            vec_axpy(x, t, qp->z, n);
            sp += t * d2;
        }
        vec_axpy(qp->u, -t, qp->r, qp->q);
        qp->u[qp->q] += t;
        if (t2 <= t1) {
            add_constraint(qp, c, s, qp->np);
            return QP_OK;
        }
        delete_constraint(qp, l, qp->d);
        d2 = step_after_delete(qp, &dd);
    }
}

/* The dual iteration. One pricing pass over all rows feeds several entries:
 * each later candidate is rechecked at the moved x, O(n), and skipped if no
 * longer violated; new violations are found by the next pass. Any violated
 * constraint is a valid choice for the method, and passes are the dominant
 * O(m n) cost. Optimal when a pass finds nothing. */
static int iterate(Qp *qp, const Prob *P, double *x, int max_iter, int *iter)
{
    int n = qp->n;
    for (;;) {
        int nc = price(qp, P, x);
        if (nc < 0)
            return QP_BAD_INPUT;
        if (nc == 0)
            return QP_OK;
        for (int k = 0; k < nc; k++) {
            int c = qp->cand_c[k] / 2, s = qp->cand_c[k] % 2 ? -1 : 1;
            if (k > 0) {
                double ax = c < n ? 0 : vec_dot(P->A + (size_t)(c - n) * n, x, n);
                if (qp->state[c] || violation(qp, P, c, s, x, ax) <= QP_FEAS_TOL)
                    continue;
            }
            int status = enter(qp, P, c, s, x, max_iter, iter);
            if (status != QP_OK)
                return status;
        }
    }
}

/* One solve from the active set in qp (empty unless warm). */
static int solve_from(Qp *qp, const Prob *P, int max_iter, double *x, int *iter)
{
    int n = qp->n;
    /* x_unc = -H^-1 g = -J0 J0'g, J0 upper triangular */
    if (qp->fast)
        mpc_gemv_tri(qp->J0, n, 1, n, P->g, qp->w);
    else
        for (int k = 0; k < n; k++)
            qp->w[k] = vec_dot(qp->J0 + (size_t)k * n, P->g, k + 1);
    memset(qp->x_unc, 0, (size_t)n * sizeof(double));
    if (qp->fast) {
        /* column k is zero below entry k: the terms it would add there are
         * zeros, which leave a sum as it is */
        for (int k = 0; k < n; k++)
            qp->np[k] = -qp->w[k];
        mpc_colsum(qp->x_unc, qp->J0, n, qp->np, n, n);
    } else {
        for (int k = 0; k < n; k++)
            vec_axpy(qp->x_unc, -qp->w[k], qp->J0 + (size_t)k * n, k + 1);
    }
    *iter += warm_start(qp, P, x);
    int status = iterate(qp, P, x, max_iter, iter);
    if (status == QP_MAX_ITER || status == QP_INFEASIBLE)
        for (int j = 0; j < n; j++)
            x[j] = fmin(fmax(x[j], lower_of(P, n, j)), upper_of(P, n, j));
    return status;
}

static double kkt_eval(const Qp *qp, const Prob *P, const double *x, const double *y,
                       const double *z, const double *ax, double *obj);

int qp_solve(Qp *qp, const double *g, int m, const double *A,
             const double *lo, const double *hi, const double *lb, const double *ub,
             int max_iter, int flags, double *x, QpInfo *info)
{
    QpInfo local;
    Prob P = {g, A, lo, hi, lb, ub, m};
    int iter = 0, status = QP_BAD_INPUT;
    if (!info)
        info = &local;
    memset(info, 0, sizeof *info);
    info->obj = info->kkt_residual = NAN;
    if (!qp->have_h || !g || !x || m < 0 || m > qp->max_rows ||
        (m > 0 && (!A || !lo || !hi)) || bad_input(qp, &P))
        goto done;
    if (!(flags & QP_WARM))
        reset(qp);
    qp->m = m;
    qp->fast = !!(flags & QP_FAST);
    for (int retry = !!(flags & QP_WARM);; retry = 0) {
        status = solve_from(qp, &P, max_iter, x, &iter);
        if (status == QP_BAD_INPUT)
            goto done;
        if (flags & QP_NO_CHECK)
            break;
        qp_multipliers(qp, qp->y, qp->zb);
        /* after QP_OK the last pricing pass saw the returned x */
        info->kkt_residual = kkt_eval(qp, &P, x, qp->y, qp->zb, status == QP_OK ? qp->ax : NULL,
                                      &info->obj);
        double gmax = 0;
        for (int j = 0; retry && j < qp->n; j++)
            gmax = fmax(gmax, fabs(g[j]));
        if (!retry || status != QP_OK || info->kkt_residual <= QP_RETRY_TOL * (1 + gmax))
            break;
        reset(qp);
    }
    info->n_active = qp->q;
done:
    if (status == QP_BAD_INPUT)
        reset(qp);  /* the active set may hold normals of bad data */
    info->status = status;
    info->iterations = iter;
    return status;
}

void qp_multipliers(const Qp *qp, double *y, double *z)
{
    int n = qp->n;
    if (y)
        memset(y, 0, (size_t)qp->m * sizeof(double));
    if (z)
        memset(z, 0, (size_t)n * sizeof(double));
    for (int k = 0; k < qp->q; k++) {
        int c = qp->act[k];
        double v = -qp->side[k] * qp->u[k];
        if (c < n && z)
            z[c] = v;
        else if (c >= n && y)
            y[c - n] = v;
    }
}

/* |mult| times the distance to its limit, or |mult| if that limit is absent. */
static double comp_violation(double mult, double gap)
{
    return isfinite(gap) ? fabs(mult * gap) : fabs(mult);
}

/* The KKT residual, and the objective on the way (obj may be NULL). ax holds
 * the row values a_i'x if known (rows with a finite side), else NULL. */
static double kkt_eval(const Qp *qp, const Prob *P, const double *x, const double *y,
                       const double *z, const double *ax_known, double *obj)
{
    int n = qp->n;
    double res = 0, f = 0, *st = qp->w;  /* w is free between solves */
    for (int i = 0; i < n; i++) {
        double hx = vec_dot(qp->H + (size_t)i * n, x, n);
        double l = lower_of(P, n, i), u = upper_of(P, n, i);
        f += x[i] * (0.5 * hx + P->g[i]);
        st[i] = hx + P->g[i] + z[i];
        res = fmax(res, fmax(l - x[i], x[i] - u));
        if (z[i] > 0)
            res = fmax(res, comp_violation(z[i], u - x[i]));
        else if (z[i] < 0)
            res = fmax(res, comp_violation(z[i], x[i] - l));
    }
    for (int i = 0; i < P->m; i++) {
        const double *a = P->A + (size_t)i * n;
        double lo = P->lo[i], hi = P->hi[i];
        if (lo == -INFINITY && hi == INFINITY && y[i] == 0)
            continue;
        double ax = ax_known && (lo > -INFINITY || hi < INFINITY) ? ax_known[i] : vec_dot(a, x, n), xs = qp->soft[i] >= 0 ? x[qp->soft[i]] : 0;
        if (y[i] != 0) {
            vec_axpy(st, y[i], a, n);
            if (qp->soft[i] >= 0)
                st[qp->soft[i]] -= fabs(y[i]);
        }
        res = fmax(res, fmax(lo - xs - ax, ax - xs - hi));
        if (y[i] > 0)
            res = fmax(res, comp_violation(y[i], hi + xs - ax));
        else if (y[i] < 0)
            res = fmax(res, comp_violation(y[i], ax + xs - lo));
    }
    for (int i = 0; i < n; i++)
        res = fmax(res, fabs(st[i]));
    if (obj)
        *obj = f;
    return res;
}

double qp_kkt_residual(const Qp *qp, const double *g, int m, const double *A,
                       const double *lo, const double *hi,
                       const double *lb, const double *ub,
                       const double *x, const double *y, const double *z)
{
    Prob P = {g, A, lo, hi, lb, ub, m};
    return kkt_eval(qp, &P, x, y, z, NULL, NULL);
}
