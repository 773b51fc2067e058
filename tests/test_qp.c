/* test_qp.c -- the dense QP solver against brute-force active-set enumeration
 * on small problems, KKT conditions checked here from the multipliers, soft
 * and infeasible rows, warm start, and an MPC-sized problem. */
#include "qp.h"
#include "testutil.h"

#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAXN 96
#define MAXM 200

/* CHECK that also prints what it checked. */
#define CHECKV(cond, ...) report((cond), __FILE__, __LINE__, __VA_ARGS__)

static void report(int ok, const char *file, int line, const char *fmt, ...)
{
    char msg[256];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    printf("  %-70s %s\n", msg, ok ? "ok" : "FAIL");
    tu_check(ok, file, line, "%s", msg);
}

static uint64_t rng = 0x9e3779b97f4a7c15ULL;

static double urand(void) /* [0, 1), splitmix64 */
{
    uint64_t z = (rng += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return (double)((z ^ (z >> 31)) >> 11) / 9007199254740992.0;
}

static double srand1(void) { return 2 * urand() - 1; }

typedef struct Problem {
    int n, m;
    double H[MAXN * MAXN], g[MAXN], A[MAXM * MAXN], lo[MAXM], hi[MAXM], lb[MAXN], ub[MAXN];
    int soft[MAXM]; /* slack variable of each row or -1 */
} Problem;

static double objective(const Problem *p, const double *x)
{
    double f = 0;
    for (int i = 0; i < p->n; i++) {
        double hx = 0;
        for (int j = 0; j < p->n; j++)
            hx += p->H[i * p->n + j] * x[j];
        f += x[i] * (0.5 * hx + p->g[i]);
    }
    return f;
}

/* KKT conditions in the convention of qp.h, written out here rather than
 * trusting qp_kkt_residual. */
static double kkt(const Problem *p, const double *x, const double *y, const double *z)
{
    int n = p->n;
    double r[MAXN], worst = 0;
    for (int i = 0; i < n; i++) {
        r[i] = p->g[i] + z[i];
        for (int j = 0; j < n; j++)
            r[i] += p->H[i * n + j] * x[j];
    }
    for (int i = 0; i < p->m; i++) {
        double ax = 0, s = p->soft[i] >= 0 ? x[p->soft[i]] : 0;
        for (int j = 0; j < n; j++) {
            ax += p->A[i * n + j] * x[j];
            r[j] += p->A[i * n + j] * y[i];
        }
        if (p->soft[i] >= 0)
            r[p->soft[i]] -= fabs(y[i]);
        worst = fmax(worst, fmax(p->lo[i] - s - ax, ax - s - p->hi[i]));
        if (y[i] > 0) /* upper side: must exist and be tight */
            worst = fmax(worst, p->hi[i] == INFINITY ? y[i] : fabs(y[i] * (p->hi[i] + s - ax)));
        if (y[i] < 0)
            worst = fmax(worst, p->lo[i] == -INFINITY ? -y[i] : fabs(y[i] * (ax + s - p->lo[i])));
    }
    for (int j = 0; j < n; j++) {
        worst = fmax(worst, fmax(fabs(r[j]), fmax(p->lb[j] - x[j], x[j] - p->ub[j])));
        if (z[j] > 0)
            worst = fmax(worst, p->ub[j] == INFINITY ? z[j] : fabs(z[j] * (p->ub[j] - x[j])));
        if (z[j] < 0)
            worst = fmax(worst, p->lb[j] == -INFINITY ? -z[j] : fabs(z[j] * (x[j] - p->lb[j])));
    }
    return worst;
}

/* ---- reference: enumerate active sets ---- */

/* One-sided form c'x >= b of every finite limit; soft rows are expanded into
 * their two relaxed rows, so the reference knows nothing of slacks. */
typedef struct Ref {
    int n, k;
    double C[4 * MAXM * 16], b[4 * MAXM];
    double x0[16], G[16 * 4 * MAXM], M[4 * MAXM * 4 * MAXM];
    int item[4 * MAXM]; /* which row or bound, so one item is active once */
    int sel[16], best_found;
    double best[16];
    long candidates;
} Ref;

static void ref_add(Ref *R, const double *c, double b, int item)
{
    memcpy(R->C + R->k * R->n, c, R->n * sizeof(double));
    R->b[R->k] = b;
    R->item[R->k++] = item;
}

/* Gaussian elimination with partial pivoting; 0 if singular. */
static int gauss(int k, double *M, double *v)
{
    for (int c = 0; c < k; c++) {
        int p = c;
        for (int i = c + 1; i < k; i++)
            if (fabs(M[i * k + c]) > fabs(M[p * k + c]))
                p = i;
        if (fabs(M[p * k + c]) < 1e-10)
            return 0;
        for (int j = 0; j < k; j++) {
            double t = M[c * k + j]; M[c * k + j] = M[p * k + j]; M[p * k + j] = t;
        }
        double t = v[c]; v[c] = v[p]; v[p] = t;
        for (int i = c + 1; i < k; i++) {
            double f = M[i * k + c] / M[c * k + c];
            for (int j = c; j < k; j++)
                M[i * k + j] -= f * M[c * k + j];
            v[i] -= f * v[c];
        }
    }
    for (int i = k - 1; i >= 0; i--) {
        for (int j = i + 1; j < k; j++)
            v[i] -= M[i * k + j] * v[j];
        v[i] /= M[i * k + i];
    }
    return 1;
}

/* Is the active set sel[0..k) the optimum? Equality on it, multipliers >= 0,
 * every other constraint satisfied. */
static void ref_try(Ref *R, int k)
{
    int n = R->n;
    double M[256], lam[16], x[16];
    R->candidates++;
    for (int i = 0; i < k; i++) {
        lam[i] = R->b[R->sel[i]];
        for (int j = 0; j < n; j++)
            lam[i] -= R->C[R->sel[i] * n + j] * R->x0[j];
        for (int j = 0; j < k; j++)
            M[i * k + j] = R->M[R->sel[i] * R->k + R->sel[j]];
    }
    if (!gauss(k, M, lam))
        return;
    for (int i = 0; i < k; i++)
        if (lam[i] < -1e-9)
            return;
    memcpy(x, R->x0, n * sizeof(double));
    for (int i = 0; i < k; i++)
        for (int j = 0; j < n; j++)
            x[j] += R->G[j * R->k + R->sel[i]] * lam[i];
    for (int c = 0; c < R->k; c++) {
        double v = -R->b[c];
        for (int j = 0; j < n; j++)
            v += R->C[c * n + j] * x[j];
        if (v < -1e-9)
            return;
    }
    memcpy(R->best, x, n * sizeof(double));
    R->best_found = 1;
}

static void ref_search(Ref *R, int from, int k)
{
    if (R->best_found)
        return;
    ref_try(R, k);
    if (k == R->n)
        return;
    for (int c = from; c < R->k && !R->best_found; c++) {
        int clash = 0;
        for (int i = 0; i < k; i++)
            clash |= R->item[R->sel[i]] == R->item[c];
        if (clash)
            continue;
        R->sel[k] = c;
        ref_search(R, c + 1, k + 1);
    }
}

/* x of the optimum by enumeration (n <= 16); 0 if none (infeasible). */
static int reference(const Problem *p, double *x)
{
    static Ref R;
    int n = p->n;
    double c[16];
    R.n = n;
    R.k = 0;
    R.best_found = 0;
    R.candidates = 0;
    for (int j = 0; j < n; j++) {
        memset(c, 0, sizeof c);
        c[j] = 1;
        if (p->lb[j] > -INFINITY) ref_add(&R, c, p->lb[j], j);
        c[j] = -1;
        if (p->ub[j] < INFINITY) ref_add(&R, c, -p->ub[j], j);
    }
    for (int i = 0; i < p->m; i++) {
        int s = p->soft[i];
        /* a soft row's sides are separate items: both may be active */
        for (int j = 0; j < n; j++) c[j] = p->A[i * n + j] + (s == j);
        if (p->lo[i] > -INFINITY) ref_add(&R, c, p->lo[i], n + 2 * i);
        for (int j = 0; j < n; j++) c[j] = -p->A[i * n + j] + (s == j);
        if (p->hi[i] < INFINITY) ref_add(&R, c, -p->hi[i], n + 2 * i + (s >= 0));
    }
    /* Hinv by Gauss on each unit vector; then x0 = -Hinv g, G = Hinv C', M = C G. */
    double Hinv[256];
    for (int j = 0; j < n; j++) {
        double Hc[256], e[16] = {0};
        memcpy(Hc, p->H, n * n * sizeof(double));
        e[j] = 1;
        gauss(n, Hc, e);
        for (int i = 0; i < n; i++)
            Hinv[i * n + j] = e[i];
    }
    for (int i = 0; i < n; i++) {
        R.x0[i] = 0;
        for (int j = 0; j < n; j++)
            R.x0[i] -= Hinv[i * n + j] * p->g[j];
        for (int c2 = 0; c2 < R.k; c2++) {
            double t = 0;
            for (int j = 0; j < n; j++)
                t += Hinv[i * n + j] * R.C[c2 * n + j];
            R.G[i * R.k + c2] = t;
        }
    }
    for (int a = 0; a < R.k; a++)
        for (int b = 0; b < R.k; b++) {
            double t = 0;
            for (int j = 0; j < n; j++)
                t += R.C[a * n + j] * R.G[j * R.k + b];
            R.M[a * R.k + b] = t;
        }
    ref_search(&R, 0, 0);
    memcpy(x, R.best, n * sizeof(double));
    return R.best_found;
}

/* ---- problem generation ---- */

static void random_spd(Problem *p, double shift)
{
    int n = p->n;
    double B[MAXN * MAXN];
    for (int i = 0; i < n * n; i++)
        B[i] = srand1();
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            double t = i == j ? shift : 0;
            for (int k = 0; k < n; k++)
                t += B[i * n + k] * B[j * n + k];
            p->H[i * n + j] = t;
        }
}

/* Limits around the value `centre` takes at a random point, so most problems
 * are feasible; kinds mixed so that bounds, equalities and one-sided rows all
 * occur, and now and then the interval is moved off the point. */
static void random_limits(double *lo, double *hi, double centre)
{
    double c = centre + (urand() < 0.06 ? (urand() < 0.5 ? -2 : 2) : 0);
    double a = c - 1.5 * urand(), b = c + 1.5 * urand();
    switch ((int)(urand() * 6)) {
    case 0: *lo = a; *hi = b; break;
    case 1: *lo = a; *hi = INFINITY; break;
    case 2: *lo = -INFINITY; *hi = b; break;
    case 3: *lo = *hi = c; break;
    case 4: *lo = -INFINITY; *hi = INFINITY; break;
    default: *lo = c; *hi = b; break;
    }
}

static void random_problem(Problem *p, int n, int m)
{
    double xf[MAXN];
    p->n = n;
    p->m = m;
    random_spd(p, 0.1);
    for (int j = 0; j < n; j++) {
        xf[j] = srand1();
        p->g[j] = 3 * srand1();
        random_limits(&p->lb[j], &p->ub[j], xf[j]);
    }
    for (int i = 0; i < m; i++) {
        double centre = 0;
        for (int j = 0; j < n; j++) {
            p->A[i * n + j] = srand1();
            centre += p->A[i * n + j] * xf[j];
        }
        random_limits(&p->lo[i], &p->hi[i], centre);
        p->soft[i] = -1;
    }
}

static Qp *solver_for(const Problem *p)
{
    Qp *qp = qp_new(p->n, p->m > 0 ? p->m : 1);
    if (!qp || qp_set_hessian(qp, p->H) != 0) {
        qp_free(qp);
        return NULL;
    }
    for (int i = 0; i < p->m; i++)
        qp_set_soft(qp, i, p->soft[i]);
    return qp;
}

static int solve(Qp *qp, const Problem *p, int flags, double *x, QpInfo *info)
{
    return qp_solve(qp, p->g, p->m, p->A, p->lo, p->hi, p->lb, p->ub, 1000, flags, x, info);
}

static int solve_cold_status(const Problem *p)
{
    double x[MAXN];
    QpInfo info;
    Qp *qp = solver_for(p);
    solve(qp, p, 0, x, &info);
    qp_free(qp);
    return info.status;
}

/* What the optimum exercised: active bounds, active equality rows, active
 * rows with one infinite side, fixed variables (lb == ub). */
typedef struct Cover { int bound, equality, one_sided, fixed; } Cover;

static void cover(const Problem *p, const double *y, const double *z, Cover *cv)
{
    for (int j = 0; j < p->n; j++) {
        cv->bound += z[j] != 0;
        cv->fixed += z[j] != 0 && p->lb[j] == p->ub[j];
    }
    for (int i = 0; i < p->m; i++) {
        cv->equality += y[i] != 0 && p->lo[i] == p->hi[i];
        cv->one_sided += y[i] != 0 && (p->lo[i] == -INFINITY || p->hi[i] == INFINITY);
    }
}

/* Solver against the enumeration; returns the KKT residual computed here. */
static double compare(const Problem *p, int *status_out, int *agree, Cover *cv)
{
    double x[MAXN], xr[MAXN], y[MAXM], z[MAXN];
    QpInfo info;
    Qp *qp = solver_for(p);
    int st = solve(qp, p, 0, x, &info), feasible = reference(p, xr);
    qp_multipliers(qp, y, z);
    *status_out = st;
    double res = 0;
    if (feasible && st == QP_OK) {
        double dx = 0;
        for (int j = 0; j < p->n; j++)
            dx = fmax(dx, fabs(x[j] - xr[j]));
        *agree = dx < 1e-6 && fabs(info.obj - objective(p, xr)) < 1e-6 * (1 + fabs(info.obj));
        res = kkt(p, x, y, z);
        cover(p, y, z, cv);
    } else {
        *agree = !feasible && st == QP_INFEASIBLE;
    }
    qp_free(qp);
    return res;
}

static void test_random_small(void)
{
    int instances = 0, agree_all = 0, infeasible = 0, optimal = 0;
    Cover cv = {0, 0, 0, 0};
    double worst_kkt = 0;
    while (instances < 400) {
        Problem *p = calloc(1, sizeof *p);
        int n = 2 + (int)(urand() * 7), m = (int)(urand() * 13);
        random_problem(p, n, m);
        /* keep the enumeration affordable: shrink m for large n */
        while (p->m > 0 && p->m + n > 12 + (8 - n) * 2)
            p->m--;
        int st, agree;
        double r = compare(p, &st, &agree, &cv);
        worst_kkt = fmax(worst_kkt, r);
        agree_all += agree;
        infeasible += st == QP_INFEASIBLE;
        optimal += st == QP_OK;
        if (!agree)
            printf("  disagreement: n=%d m=%d status=%d\n", n, p->m, st);
        instances++;
        free(p);
    }
    CHECKV(agree_all == instances, "%d/%d random problems agree with enumeration (x, obj to 1e-6)",
          agree_all, instances);
    CHECKV(worst_kkt <= 1e-6, "worst KKT residual from the multipliers %.2e", worst_kkt);
    CHECKV(optimal > 300 && infeasible > 0, "both outcomes covered: %d optimal, %d infeasible",
          optimal, infeasible);
    CHECKV(cv.bound > 100 && cv.equality > 100 && cv.one_sided > 40 && cv.fixed > 20,
          "optima had %d active bounds (%d fixed variables), %d equality rows, %d one-sided rows",
          cv.bound, cv.fixed, cv.equality, cv.one_sided);
}

/* Hand-made: min 1/2|x|^2 - 2 x0 on x0 + x1 = 1 gives (1.5, -0.5); adding
 * x1 >= 0 moves it to (1, 0); an infinite upper side stays inert. */
static void test_handmade(void)
{
    double H[4] = {1, 0, 0, 1}, g[2] = {-2, 0}, A[2] = {1, 1}, lo[1] = {1}, hi[1] = {1};
    double lb[2] = {-INFINITY, -INFINITY}, ub[2] = {INFINITY, INFINITY}, x[2], y[1], z[2];
    QpInfo info;
    Qp *qp = qp_new(2, 1);
    CHECKV(qp_set_hessian(qp, H) == 0, "identity Hessian accepted");
    qp_solve(qp, g, 1, A, lo, hi, lb, ub, 50, 0, x, &info);
    qp_multipliers(qp, y, z);
    CHECKV(info.status == QP_OK, "equality row: status %d", info.status);
    CHECK_NEAR(x[0], 1.5, 1e-12, "equality row x0");
    CHECK_NEAR(x[1], -0.5, 1e-12, "equality row x1");
    CHECK_NEAR(y[0], 0.5, 1e-12, "equality multiplier (sign of the convention)");
    lb[1] = 0;
    qp_solve(qp, g, 1, A, lo, hi, lb, ub, 50, QP_WARM, x, &info);
    qp_multipliers(qp, y, z);
    CHECKV(fabs(x[0] - 1) < 1e-12 && fabs(x[1]) < 1e-12, "bound x1 >= 0 active: (%g, %g)", x[0], x[1]);
    CHECKV(z[1] < 0, "lower bound multiplier negative: %g", z[1]);
    hi[0] = INFINITY;
    qp_solve(qp, g, 1, A, lo, hi, lb, ub, 50, QP_WARM, x, &info);
    CHECKV(fabs(x[0] - 2) < 1e-12 && fabs(x[1]) < 1e-12 && info.n_active == 1,
          "row relaxed to x0 + x1 >= 1: x = (%g, %g), %d active", x[0], x[1], info.n_active);
    double bad[4] = {1, 2, 2, 1}, skew[4] = {1, 0.5, 0, 1};
    CHECKV(qp_set_hessian(qp, skew) == -1, "asymmetric Hessian refused");
    CHECKV(qp_set_hessian(qp, bad) == -1, "indefinite Hessian refused");
    CHECKV(qp_solve(qp, g, 1, A, lo, hi, lb, ub, 50, 0, x, &info) == QP_BAD_INPUT,
          "no solve without a good Hessian");
    qp_set_hessian(qp, H);
    lo[0] = NAN;
    CHECKV(qp_solve(qp, g, 1, A, lo, hi, lb, ub, 50, 0, x, &info) == QP_BAD_INPUT, "NaN limit refused");
    lo[0] = 1;
    A[1] = NAN;
    CHECKV(qp_solve(qp, g, 1, A, lo, hi, lb, ub, 50, 0, x, &info) == QP_BAD_INPUT, "NaN in A refused");
    qp_free(qp);
}

/* Travel-like limit that cannot be met: x >= 1 on three variables but
 * x0 + x1 + x2 <= 2. Hard: infeasible. Soft with slack x3: the slack takes
 * the excess, and the point is optimal for the penalised problem. */
static void test_soft(void)
{
    Problem *p = calloc(1, sizeof *p);
    double x[MAXN], xr[MAXN], y[MAXM], z[MAXN];
    QpInfo info;
    p->n = 4;
    p->m = 2;
    random_spd(p, 0.5);
    for (int j = 0; j < 4; j++) {
        p->H[3 * 4 + j] = p->H[j * 4 + 3] = 0;
        p->g[j] = srand1();
        p->lb[j] = 1;
        p->ub[j] = INFINITY;
    }
    p->H[15] = 10;  /* rho_quad */
    p->g[3] = 5;    /* rho_lin */
    p->lb[3] = 0;
    /* static const, not automatic: GCC 12.2 with AVX-512 code generation
     * (-mavx512f, -march=native here) stores an automatic {1, 1, 1, 0}
     * copied by memcpy as a broadcast of 1.0 (a miscompilation: the same
     * three lines alone reproduce it, no undefined behaviour involved);
     * a table in memory is copied as it is. */
    static const double row0[4] = {1, 1, 1, 0}, row1[4] = {1, -1, 0, 0};
    memcpy(p->A, row0, sizeof row0);
    memcpy(p->A + 4, row1, sizeof row1);
    p->lo[0] = -INFINITY; p->hi[0] = 2;
    p->lo[1] = -0.5;      p->hi[1] = 0.5;
    p->soft[0] = p->soft[1] = -1;
    Qp *qp = solver_for(p);
    solve(qp, p, 0, x, &info);
    CHECKV(info.status == QP_INFEASIBLE, "hard travel limit: infeasible (status %d)", info.status);
    qp_free(qp);

    p->soft[0] = 3;
    qp = solver_for(p);
    solve(qp, p, 0, x, &info);
    CHECKV(info.status == QP_OK, "soft travel limit: solved (status %d)", info.status);
    qp_multipliers(qp, y, z);
    CHECKV(x[3] > 0.99, "slack takes the excess: %g", x[3]);
    CHECKV(kkt(p, x, y, z) <= 1e-9, "soft problem KKT %.2e", kkt(p, x, y, z));
    CHECKV(reference(p, xr), "penalised problem feasible for the enumeration");
    double dx = 0;
    for (int j = 0; j < 4; j++)
        dx = fmax(dx, fabs(x[j] - xr[j]));
    CHECKV(dx < 1e-8, "soft solution matches the penalised optimum (|dx| %.1e)", dx);
    qp_free(qp);

    /* Random soft problems with a shared slack against the enumeration. */
    int agree_all = 0, slack_used = 0, count = 60;
    Cover cv = {0, 0, 0, 0};
    for (int t = 0; t < count; t++) {
        int n = 3 + (int)(urand() * 3), m = 2 + (int)(urand() * 3), st, agree;
        random_problem(p, n, m);
        int s = n - 1;
        for (int j = 0; j < n; j++)
            p->H[s * n + j] = p->H[j * n + s] = 0;
        p->H[s * n + s] = 1 + 10 * urand();
        p->g[s] = 3 * urand();
        p->lb[s] = 0;
        p->ub[s] = INFINITY;
        for (int i = 0; i < m; i++) {
            p->A[i * n + s] = 0;
            p->soft[i] = urand() < 0.7 ? s : -1;
        }
        double r = compare(p, &st, &agree, &cv);
        qp = solver_for(p);
        solve(qp, p, 0, x, &info);
        slack_used += info.status == QP_OK && x[s] > 1e-6;
        qp_free(qp);
        agree_all += agree && r <= 1e-6;
    }
    CHECKV(agree_all == count, "%d/%d random soft problems agree with enumeration", agree_all, count);
    CHECKV(slack_used > 5, "slack positive in %d of them", slack_used);
    free(p);
}

/* Warm start after a small change of g and the limits: same solution as a
 * cold start, no more iterations. */
static void test_warm(void)
{
    Problem *p = calloc(1, sizeof *p);
    double xw[MAXN], xc[MAXN];
    QpInfo iw, ic;
    int same = 0, fewer = 0, strictly = 0, count = 100, cold_total = 0, warm_total = 0;
    do /* a feasible instance: warm start is about optima */
        random_problem(p, 20, 30);
    while (solve_cold_status(p) != QP_OK);
    Qp *warm = solver_for(p), *cold = solver_for(p);
    solve(warm, p, 0, xw, &iw);
    for (int t = 0; t < count; t++) {
        for (int j = 0; j < p->n; j++)
            p->g[j] += 0.05 * srand1();
        for (int i = 0; i < p->m; i++) {
            double d = 0.02 * srand1();
            p->lo[i] += d;
            p->hi[i] += d;
        }
        solve(warm, p, QP_WARM, xw, &iw);
        solve(cold, p, 0, xc, &ic);
        double dx = 0;
        for (int j = 0; j < p->n; j++)
            dx = fmax(dx, fabs(xw[j] - xc[j]));
        same += iw.status == QP_OK && ic.status == QP_OK && dx < 1e-9;
        fewer += iw.iterations <= ic.iterations;
        strictly += iw.iterations < ic.iterations;
        cold_total += ic.iterations;
        warm_total += iw.iterations;
    }
    CHECKV(same == count, "warm and cold agree on %d/%d perturbed problems", same, count);
    CHECKV(fewer == count, "warm needs <= iterations on %d/%d (strictly fewer on %d)", fewer, count,
          strictly);
    CHECKV(warm_total * 2 < cold_total, "iterations: %d warm vs %d cold", warm_total, cold_total);
    qp_free(warm);
    qp_free(cold);
    free(p);
}

/* MPC-sized: 20 steps of 4 inputs; outputs Y = B U with B lower block
 * Toeplitz from a decaying random impulse response, H = B'QB + R plus two
 * slack variables; 80 soft travel rows and 80 soft load rows, force bands. */
#define MPC_STEPS 20
#define MPC_NU 4
#define MPC_NX (MPC_STEPS * MPC_NU)

static void toeplitz(double *B)
{
    double blk[MPC_STEPS][MPC_NU * MPC_NU];
    for (int k = 0; k < MPC_STEPS; k++)
        for (int e = 0; e < MPC_NU * MPC_NU; e++)
            blk[k][e] = pow(0.85, k) * srand1() * (k == 0 ? 0.3 : 1);
    memset(B, 0, sizeof(double) * MPC_NX * MPC_NX);
    for (int i = 0; i < MPC_STEPS; i++)
        for (int j = 0; j <= i; j++)
            for (int a = 0; a < MPC_NU; a++)
                for (int b = 0; b < MPC_NU; b++)
                    B[(i * MPC_NU + a) * MPC_NX + j * MPC_NU + b] = blk[i - j][a * MPC_NU + b];
}

typedef struct Mpc {
    Problem p;
    double B1[MPC_NX * MPC_NX], B2[MPC_NX * MPC_NX], free1[MPC_NX], free2[MPC_NX];
} Mpc;

/* Limits of one step: the free responses shift the rows, the force band moves. */
static void mpc_limits(Mpc *c, double phase)
{
    Problem *p = &c->p;
    for (int i = 0; i < MPC_NX; i++) {
        c->free1[i] = 1.5 * sin(0.3 * i + phase);
        c->free2[i] = 1.0 * cos(0.2 * i + 1.3 * phase);
    }
    for (int i = 0; i < MPC_NX; i++) {
        p->lo[i] = -1 - c->free1[i];
        p->hi[i] = 1 - c->free1[i];
        p->lo[MPC_NX + i] = -0.8 - c->free2[i];
        p->hi[MPC_NX + i] = INFINITY;
        p->g[i] = 0;
        for (int k = 0; k < MPC_NX; k++)
            p->g[i] += c->B1[k * MPC_NX + i] * c->free1[k];
        double mid = 0.3 * sin(0.5 * i + phase);
        p->lb[i] = mid - 0.4;
        p->ub[i] = mid + 0.4;
    }
}

static Mpc *mpc_problem(void)
{
    Mpc *c = calloc(1, sizeof *c);
    Problem *p = &c->p;
    int n = MPC_NX + 2;
    p->n = n;
    p->m = 2 * MPC_NX;
    toeplitz(c->B1);
    toeplitz(c->B2);
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            double t = i == j ? 0.05 : 0;
            for (int k = 0; i < MPC_NX && j < MPC_NX && k < MPC_NX; k++)
                t += c->B1[k * MPC_NX + i] * c->B1[k * MPC_NX + j];
            p->H[i * n + j] = t;
        }
    p->H[MPC_NX * n + MPC_NX] = p->H[(MPC_NX + 1) * n + MPC_NX + 1] = 100;
    for (int i = 0; i < MPC_NX; i++) {
        memcpy(p->A + i * n, c->B1 + i * MPC_NX, MPC_NX * sizeof(double));
        memcpy(p->A + (MPC_NX + i) * n, c->B2 + i * MPC_NX, MPC_NX * sizeof(double));
        p->soft[i] = MPC_NX;
        p->soft[MPC_NX + i] = MPC_NX + 1;
    }
    for (int s = MPC_NX; s < n; s++) {
        p->lb[s] = 0;
        p->ub[s] = INFINITY;
    }
    mpc_limits(c, 0);
    p->g[MPC_NX] = p->g[MPC_NX + 1] = 50;
    return c;
}

static void test_mpc(void)
{
    Mpc *c = mpc_problem();
    Problem *p = &c->p;
    double x[MAXN], y[MAXM], z[MAXN], worst = 0;
    QpInfo info;
    Qp *qp = solver_for(p);
    CHECKV(qp != NULL, "MPC Hessian factored");
    solve(qp, p, 0, x, &info);
    qp_multipliers(qp, y, z);
    CHECKV(info.status == QP_OK, "MPC cold solve: status %d, %d iterations, %d active",
          info.status, info.iterations, info.n_active);
    CHECKV(kkt(p, x, y, z) <= 1e-6, "MPC KKT from multipliers %.2e", kkt(p, x, y, z));
    CHECKV(fabs(info.kkt_residual - kkt(p, x, y, z)) < 1e-9, "solver's own residual agrees");
    int ok = 0, steps = 1000, max_it = 0, total_it = 0, cold_it = info.iterations, unchecked = 0;
    for (int t = 1; t <= steps; t++) {
        mpc_limits(c, 0.05 * t);
        p->g[MPC_NX] = p->g[MPC_NX + 1] = 50;
        /* every other solve without the solver's own check, as the MPC runs */
        solve(qp, p, QP_WARM | (t % 2 ? QP_NO_CHECK : 0), x, &info);
        unchecked += t % 2 && isnan(info.kkt_residual);
        qp_multipliers(qp, y, z);
        double r = kkt(p, x, y, z);
        worst = fmax(worst, r);
        ok += info.status == QP_OK && r <= 1e-6;
        max_it = info.iterations > max_it ? info.iterations : max_it;
        total_it += info.iterations;
    }
    CHECKV(ok == steps, "%d/%d warm MPC steps optimal, worst KKT %.2e", ok, steps, worst);
    CHECKV(unchecked == steps / 2, "QP_NO_CHECK leaves the residual unset (%d of %d)", unchecked, steps / 2);
    CHECKV(total_it * 4 < steps * cold_it, "warm start pays: mean %.1f iterations warm (max %d) vs "
           "%d cold, %d active", (double)total_it / steps, max_it, cold_it, info.n_active);
    solve(qp, p, QP_WARM, x, &info);
    CHECKV(info.status == QP_OK && info.iterations == 0,
          "re-solving the same problem warm takes 0 iterations (%d)", info.iterations);
    /* An iteration cap: the point is clipped into the bounds. */
    qp_solve(qp, p->g, p->m, p->A, p->lo, p->hi, p->lb, p->ub, 3, 0, x, &info);
    CHECKV(info.status == QP_MAX_ITER && info.iterations == 3, "cap of 3 iterations reported");
    int inside = 1;
    for (int j = 0; j < p->n; j++)
        inside &= x[j] >= p->lb[j] && x[j] <= p->ub[j];
    CHECKV(inside, "capped point within the bounds");
    qp_free(qp);
    free(c);
}

/* QP_FAST sums every product in the order of the loops it replaces, so
 * its solves are the plain ones to the bit: the same point, multipliers
 * and iterations, cold on random problems of every size from 1 to 24
 * (every tail of the four-row and sixteen-entry kernels) and warm along
 * the MPC-sized sequence (82 variables).  Tolerance 0. */
static void test_fast(void)
{
    Problem *p = calloc(1, sizeof *p);
    double xf[MAXN], xo[MAXN], yf[MAXM], yo[MAXM];
    QpInfo inf, ino;
    int differ = 0, count = 0;
    for (int n = 1; n <= 24; n++)
        for (int t = 0; t < 10; t++, count++) {
            random_problem(p, n, n + 3);
            Qp *qp = solver_for(p);
            solve(qp, p, QP_FAST, xf, &inf);
            qp_multipliers(qp, yf, NULL);
            solve(qp, p, 0, xo, &ino);
            qp_multipliers(qp, yo, NULL);
            differ += memcmp(xf, xo, (size_t)n * sizeof *xf) != 0 || memcmp(yf, yo, (size_t)p->m * sizeof *yf) != 0 ||
                      inf.status != ino.status || inf.iterations != ino.iterations;
            qp_free(qp);
        }
    CHECKV(differ == 0, "QP_FAST: %d of %d cold random solves differ from the plain ones", differ, count);
    Mpc *c = mpc_problem();
    Qp *fast = solver_for(&c->p), *plain = solver_for(&c->p);
    int warm_differ = 0, changes = 0;
    for (int t = 0; t <= 1000; t++) {
        mpc_limits(c, 0.05 * t);
        c->p.g[MPC_NX] = c->p.g[MPC_NX + 1] = 50;
        int flags = t ? QP_WARM : 0;
        solve(fast, &c->p, flags | QP_FAST, xf, &inf);
        solve(plain, &c->p, flags, xo, &ino);
        warm_differ += memcmp(xf, xo, (size_t)c->p.n * sizeof *xf) != 0 || inf.iterations != ino.iterations;
        changes += inf.iterations;
    }
    CHECKV(warm_differ == 0 && changes > 1000, "QP_FAST: %d of 1001 warm MPC solves differ (%d active-set changes)",
           warm_differ, changes);
    qp_free(fast);
    qp_free(plain);
    free(c);
    free(p);
}

int main(void)
{
    test_handmade();
    test_random_small();
    test_soft();
    test_warm();
    test_mpc();
    test_fast();
    return tu_done("test_qp");
}
