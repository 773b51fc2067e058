/* qp.h -- dense strictly convex QP solver for the MPC.
 *
 *   minimise   1/2 x'Hx + g'x
 *   subject to lo_i - x_s(i) <= a_i'x <= hi_i + x_s(i)   i = 0..m-1  (rows)
 *              lb_j <= x_j <= ub_j                        j = 0..n-1  (bounds)
 *
 * H is symmetric positive definite and set once (qp_set_hessian); g, the rows
 * and all limits may change from solve to solve. Any limit may be -INFINITY or
 * +INFINITY; lo_i == hi_i makes row i an equality.
 *
 * Soft rows. A row is hard unless qp_set_soft() names a slack variable x_s for
 * it; then both of its sides are relaxed by x_s as written above. The slack is
 * an ordinary variable chosen by the caller, who also writes its penalty into
 * the problem: H[s][s] = rho_quad (> 0, which keeps H positive definite),
 * g[s] = rho_lin, lb[s] = 0, ub[s] = INFINITY, and column s of every row 0.
 * One slack may serve several rows (for example all travel rows of a mount,
 * which penalises the worst violation). With rho_lin larger than the largest
 * multiplier of the hard problem the penalty is exact: a feasible hard problem
 * gets zero slack.
 *
 * Multipliers (qp_multipliers) follow this sign convention, for which the
 * optimality conditions read
 *   H x + g + A'y + z - sum_i |y_i| e_s(i) = 0,
 *   y_i > 0 only if the upper side of row i is active (y_i < 0: lower side),
 *   z_j > 0 only if x_j = ub_j (z_j < 0: x_j = lb_j),
 * where the e_s(i) term appears only for soft rows.
 */
#ifndef CABLAB_QP_H
#define CABLAB_QP_H

typedef struct Qp Qp;

typedef struct QpInfo {
    int status;          /* QP_OK, QP_MAX_ITER, QP_INFEASIBLE, QP_BAD_INPUT */
    int iterations;      /* active-set changes (adds and drops) this solve */
    int n_active;        /* active rows and bounds at exit */
    double obj;          /* 1/2 x'Hx + g'x at the returned x */
    double kkt_residual; /* qp_kkt_residual() of the returned point */
} QpInfo;

enum { QP_OK = 0, QP_MAX_ITER = 1, QP_INFEASIBLE = 2, QP_BAD_INPUT = 3 };

/* qp_solve flags. */
enum {
    /* Start from the previous solve's active set. When the active rows are
     * unchanged (bitwise) the factorisation is reused as well, so a solve
     * whose active set does not change costs O(n^2 + m n). */
    QP_WARM = 1,
    /* Skip the KKT evaluation of the result and its safety net, the cold
     * retry of a warm solve whose residual is off: info->kkt_residual and
     * info->obj are then NaN.  For a caller that checks every so often
     * (the retry never fired in 27 000 warm MPC solves; the check is 5-7 %
     * of a solve). */
    QP_NO_CHECK = 2,
    /* The products of a step and of pricing four rows at a time: the same
     * bits as without, sooner (the flag's absence keeps the old loops to
     * measure against). */
    QP_FAST = 4
};

/* Workspace for n variables and up to max_rows rows, allocated once.
 * NULL on bad sizes or out of memory. */
Qp *qp_new(int n, int max_rows);
void qp_free(Qp *qp);

/* H is row-major n*n. Factors it (H = L L') once; 0 on success, -1 if H is not
 * symmetric positive definite (the solver is then unusable until a good H). */
int qp_set_hessian(Qp *qp, const double *H);

/* Relaxes row `row` by variable `slack` (see above); slack = -1 makes it hard
 * again. All rows start hard. 0 on success, -1 on bad indices. */
int qp_set_soft(Qp *qp, int row, int slack);

/* Solves the QP with m rows (A row-major m*n). lo/hi may be NULL when m == 0,
 * lb/ub may be NULL for "no bounds". x (n) receives the solution; info may be
 * NULL. Returns info->status.
 *
 * The method is dual: its iterates satisfy every constraint in the active set
 * and are optimal for the problem restricted to it, but may violate others.
 * So on QP_MAX_ITER x is the last iterate clipped into [lb, ub]: the bounds
 * hold (for the MPC, the actuator limits), rows may be violated, and
 * info->kkt_residual says by how much the point is off. The caller should
 * treat it as a fallback, not an optimum. On QP_INFEASIBLE x is the same kind
 * of point. On QP_BAD_INPUT (NaN data, crossed limits lo > hi or lb > ub, m out
 * of range, no Hessian) x is meaningless and the active set is forgotten.
 * Crossed limits are rejected as a caller bug, even on soft rows. */
int qp_solve(Qp *qp, const double *g, int m, const double *A,
             const double *lo, const double *hi, const double *lb, const double *ub,
             int max_iter, int flags, double *x, QpInfo *info);

/* Multipliers of the last solve: y (m, may be NULL) for the rows and z (n,
 * may be NULL) for the bounds, in the convention above. */
void qp_multipliers(const Qp *qp, double *y, double *z);

/* Largest violation of the optimality conditions at (x, y, z) for the given
 * problem (Hessian and soft rows from qp): stationarity, primal feasibility,
 * sign of the multipliers and complementarity, as one max-abs number.
 * Uses qp's scratch space, so not concurrently with qp_solve on the same qp. */
double qp_kkt_residual(const Qp *qp, const double *g, int m, const double *A,
                       const double *lo, const double *hi,
                       const double *lb, const double *ub,
                       const double *x, const double *y, const double *z);

#endif
