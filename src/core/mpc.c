/*
 * mpc.c -- the condensed MPC (see mpc.h for what it does).
 *
 * All matrices that do not depend on the measured state are built once:
 * the predictions of the state, of the mount velocities, travels and tire
 * loads as affine functions of (x0, U, W), the Hessian and the gradient
 * maps.  A sample then costs a few matrix-vector products and one QP solve.
 *
 * With move blocking (mpc.moves, mpc_block.h) these are built over every
 * step's forces and folded onto the moves once, so the QP is that of the
 * moves while the cost still sees every step.
 *
 * Units inside the QP are chosen so that its numbers are near one: forces
 * in kN, travel in mm, tire loads in kN.
 *
 * The fast path (mpc.fast) runs the same arithmetic reorganised: the
 * products four rows at a time (mpc_gemv.h), the columns that can only
 * add zeros left out of the offset and defect maps, every sum in the old
 * order, so the forces are the old path's to the bit; the old loops stay
 * for cablab bench to measure against.
 *
 * Re-solving faster than the model step (resolve < ts), the re-solves of
 * one step may share the LTV plan's linearisation (mpc.relinearise): its
 * two rollouts and the defects' products, most of a sample's cost outside
 * the QP, are then made once for up to ts / resolve solves, as long as the
 * last linearisations moved little (relin_span).  relinearise = 1 is the
 * old path's every-solve linearisation.
 */
#include "mpc.h"

#include <gsl/gsl_blas.h>
#include <gsl/gsl_linalg.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "filter.h"
#include "iso2631.h"
#include "linear.h"
#include "lqr.h"
#include "mpc_block.h"
#include "mpc_gemv.h"
#include "mpc_ltv.h"
#include "qp.h"
#include "vec.h"

#define U_SCALE 1e-3        /* N -> kN */
#define TRAVEL_SCALE 1e3    /* m -> mm */
#define NSLACK 8            /* travel and tire-load slack per corner */
#define MAX_TIMES 131072    /* solve times kept for the median (11 min at 5 ms) */
#define HIST 16384          /* front road samples kept for preview (>= (L + lookahead)/(u dt)) */
/* Warm solves between the QP's own KKT check and its cold-retry safety net:
 * rounding drift in the warm-started factors builds over thousands of
 * solves (the retry never fired in 27 000), and the check costs 5-7 % of
 * a solve. */
#define QP_CHECK_EVERY 64
#define NF_MAX (NY * FILTER_MAX_STATES)   /* ISO filter states of the three axes */
/* A linearisation of the LTV plan is kept for the re-solves of a model step
 * while its share of the gradient moves by less than this fraction of the
 * gradient's largest entry over that span (and its share of the travel
 * offsets by less than this fraction of the travel limit).  On the default
 * truck's random roads the share moves by 2 % (median; 4 % at the 90th
 * percentile) over the four re-solves of a 4 ms step; on the paper's truck
 * read literally, whose tires lift off, by 50 %, so there nearly every
 * re-solve relinearises; at 0.05 the bump's pitch RMS moved by 0.9 %
 * against relinearising every solve, at 0.1 by 0.3 % (docs/controllers.md). */
#define RELIN_TOL 0.1
/* By default a linearisation serves at most this long a span of re-solves,
 * even where the model step is longer: the rule above was measured on 4 ms
 * steps, and on 20 ms stages re-solved every 1 ms it let one serve up to
 * 20, which with the gains first tuned for them moved the pitch RMS by
 * 0.8 % (class A) against relinearising every re-solve (0.3 % with the
 * gains shipped).  With 4 ms every paper road stays within 0.4 %. */
#define RELIN_MAX_S 0.004
_Static_assert(NWHEEL == 4 && NMOUNT == 4, "the fast stage's inputs are four columns (mpc_gemv4c)");

/* The linear model and its output rows; the stacked predictions Sx, Su, Sw
 * are kept only while building. */
typedef struct Build {
    double Ad[NX][NX], Bd[NX][NMOUNT], Ed[NX][NWHEEL];   /* Bd in kN */
    double Cy[NY][NX], Du[NY][NMOUNT], Dw[NY][NWHEEL];   /* Du in kN */
    double Cv[NMOUNT][NX], Ct[NMOUNT][NX], Cf[NMOUNT][NX], Df[NMOUNT];
    double *Sx, *Su, *Sw;    /* (N+1) blocks of NX rows: x_k = Sx x0 + Su U + Sw W */
    double *P;               /* terminal weight, na x na over [x; ISO filter state] */
    int na;
    double Xss[NX][NWHEEL];  /* static state under a held road: (I - Ad)^-1 Ed */
    double in_cols[2][NWHEEL][NX];   /* Bd and Ed by columns, for the fast stage */
} Build;

/* How well each model predicts the cab accelerations over the horizon, on
 * the run's own trajectory: every solve replays the horizon that began N
 * solves ago, from the state then, under the forces the dampers really gave
 * since (band clipping included), with both models, against the
 * accelerations the sensors showed; once under the road forecast the MPC
 * had then, once under the road that came (the models' own error).  Only
 * when one solve is one model step, so that samples line up. */
typedef struct PredErr {
    double *x, *w, *road, *u, *acc;  /* rings of N + 1 solves: state, road forecast (N x 4),
                                      * road now, force [kN], cab acc */
    long made;                       /* solves stored */
    double err2[2][2][NY], sig2[NY]; /* [forecast or road that came][model][axis] */
    long count;                      /* predicted samples */
} PredErr;

/* The ISO 2631-1 weighting of every axis that has a q_iso weight, as one
 * block-diagonal discrete system at the MPC's rate driven by the cab
 * accelerations: f+ = A f + B y, y_w = C f + D y. */
typedef struct Iso {
    int n;
    double A[NF_MAX][NF_MAX], B[NF_MAX][NY], C[NY][NF_MAX], D[NY];
} Iso;

/* A product M z of the fast path: the rows it needs and, of their first
 * `len` columns (those the full product sums), only the aligned groups of
 * four that can give anything -- a group is left out when each of its
 * columns is zero in every kept row or meets an entry of z that is always
 * zero.  Each kept column stays in its lane modulo four and a left-out
 * product would have added a zero to its lane's sum, which leaves the sum
 * as it is: the product is bit for bit the full one (mpc_gemv.h). */
typedef struct Packed {
    int rows, cols;
    int *col;                        /* kept column -> column of the full matrix */
    double *M, *zg;                  /* rows x cols, and z gathered */
} Packed;

typedef struct Mpc {
    MpcCfg cfg;
    ActuatorCfg act;
    int N, nu, nv, n, m, nsub;       /* steps, forces over the steps (N NMOUNT), the QP's forces (M NMOUNT,
                                      * moves of the blocks bl), its variables (nv + slacks), rows */
    MpcBlocks bl;
    int shift;                       /* re-solving every ts: shift the last plan by a step */
    double dt;
    double c_lin[NMOUNT];            /* the linear model's damper [N s/m] */
    double c_side[NMOUNT][2];        /* compression, tension slope at 0 [N s/m] */
    double road0[NWHEEL], wheelbase, s_max_mm, f_static_kn[NWHEEL];
    double *H;                       /* n x n */
    double *Gx, *Gw, *Vx, *Vw;       /* build only: gradient and mount velocity maps */
    double *Tx, *Tw, *Fx, *Fw;       /* build only: travel [mm] and tire load [kN] maps */
    double *Vu;                      /* mount velocity at steps 0..N-1 from the plan */
    double *Uf;                      /* the plan's forces at steps 0..N-1 (nu): the QP's moves spread */
    /* Everything that moves with the measurement, as one map Off z (z's
     * blocks: z_at): rows are the gradient (nv), the travel and tire-load
     * offsets and the free mount velocities (nu each; off_at). */
    double *Off, *z, *off;
    int noff;
    double *A, *lo, *hi, *lb, *ub, *g, *U, *vpred;
    double *zmul;                    /* the QP's bound multipliers (edge_request) */
    double u_model[NMOUNT];          /* held force as the linear model sees it [N] */
    int have_plan;
    long count;
    double hist_x[HIST], hist_q[HIST][2], pos;   /* the front tracks by position */
    double lookahead;                /* how far ahead of pos the front tracks are known [m] */
    long nhist;
    int hist_dup;                    /* a position was stored not beyond the one before it */
    long hint[2];                    /* fast path: where the rear and front searches of stage 0 ended */
    float *times, *step_times;
    long ntimes, solves, colds, fallbacks, capped, lins;
    double it_sum, t_sum, t_max, t_cold, t_step_sum;
    Qp *qp;
    Build *b;                        /* the linear model, for the plan's defects */
    MpcLtv *ltv;                     /* the side table (also measures the LTI prediction's error) */
    int use_ltv;                     /* mpc.model = "ltv" */
    double *Ge;                      /* nv x N NX: gradient per unit defect of x_1..x_N */
    double *W, *Xl, *Xn, *E;         /* road w_0..w_N-1; LTI and LTV plan x_0..x_N; defects x_1..x_N */
    double *gdef, *odef;             /* the defects' share of the gradient (nv) and of the travel and
                                      * tire-load offsets (2 nu), kept for the re-solves that reuse them */
    double *gprev, *oprev;           /* gdef and odef of the linearisation before */
    int relin, lin_age, lin_span;    /* re-solves a linearisation may serve, since the last one, and
                                      * how many the present one serves */
    int have_lin;                    /* gprev and oprev hold a linearisation of this plan */
    PredErr pe;
    Iso iso;
    double xf[NF_MAX];               /* the ISO filters' state, run on the measured accelerations */
    double *Gf;                      /* build only: gradient per unit filter state */
    int nts;                         /* simulation steps per model step: the filters' rate */
    /* the fast path (cfg.fast): the offsets' rows, of the free mount
     * velocities (LTI only) and the defect gradient, packed */
    Packed off_pk, voff_pk, ge_pk;
} Mpc;

void mpc_cfg_default(MpcCfg *c)
{
    *c = (MpcCfg){
        .horizon = 20, .ts = 0.005, .resolve = 0,
        .q_acc = { 1, 1, 1 }, .q_vel = { 0, 0, 0 }, .q_iso = { 0, 0, 0 }, .q_travel = 0, .r = 0.01,
        .terminal = 1, .band_horizon = 1, .edge_request = 1, .preview = 0, .front_preview = 0, .tire_rows = 0,
        .rho_travel = 10, .rho_tire = 0.1,
        .max_iter = 200, .model = MPC_MODEL_LTV, .relinearise = 0, .fast = MPC_GEMV_NATIVE, .moves = 0,
    };
}

#define NUM(name, member, lo, hi, unit, help) \
    { name, FIELD_NUM, offsetof(MpcCfg, member), 1, lo, hi, NULL, unit, help }
#define VEC(name, member, help) \
    { name, FIELD_VEC, offsetof(MpcCfg, member), 3, 0, 1e9, NULL, "", help }
#define FLAG(name, member, help) \
    { name, FIELD_BOOL, offsetof(MpcCfg, member), 1, 0, 1, NULL, "", help }

static const char *const model_names[] = { "lti", "ltv", NULL };

const Field mpc_fields[] = {
    { "horizon", FIELD_INT, offsetof(MpcCfg, horizon), 1, 1, 100, NULL, "steps", "prediction horizon N" },
    { "moves", FIELD_INT, offsetof(MpcCfg, moves), 1, 0, 100, NULL, "",
      "most free moves per mount over the horizon (move blocking); 0, or horizon and more: one a step" },
    NUM("ts", ts, 1e-4, 0.1, "s", "sample time of the prediction model"),
    NUM("resolve", resolve, 0, 0.1, "s", "re-solve period, a multiple of dt; 0 = ts"),
    VEC("q_acc", q_acc, "weights on cab heave, pitch, roll acceleration"),
    VEC("q_vel", q_vel, "weights on cab heave, pitch, roll velocity"),
    VEC("q_iso", q_iso, "weights on ISO 2631-1 weighted cab heave (Wk), pitch, roll (We) acceleration"),
    NUM("q_travel", q_travel, 0, 1e6, "1/mm^2", "weight on each mount's travel"),
    NUM("r", r, 1e-9, 1e6, "1/kN^2", "weight on each mount force"),
    FLAG("terminal", terminal, "Riccati terminal cost"),
    FLAG("band_horizon", band_horizon, "semi-active band over the whole horizon"),
    FLAG("edge_request", edge_request, "at a band edge, ask beyond it: the damper holds the edge through the step"),
    FLAG("preview", preview, "rear wheels previewed from the front wheels' road"),
    FLAG("front_preview", front_preview, "front wheels previewed from the look-ahead sensor (vehicle.lookahead)"),
    FLAG("tire_rows", tire_rows, "soft dynamic tire-load limit (off: see docs/controllers.md)"),
    NUM("rho_travel", rho_travel, 1e-6, 1e9, "1/mm", "penalty on travel beyond the limit"),
    NUM("rho_tire", rho_tire, 1e-6, 1e9, "1/kN", "penalty on tire load beyond static"),
    { "max_iter", FIELD_INT, offsetof(MpcCfg, max_iter), 1, 1, 100000, NULL, "", "QP active-set changes per solve" },
    { "model", FIELD_ENUM, offsetof(MpcCfg, model), 1, 0, 0, model_names, "",
      "prediction: lti (one linearisation) or ltv (along the last plan, real dampers and tires)" },
    { "relinearise", FIELD_INT, offsetof(MpcCfg, relinearise), 1, 0, 100, NULL, "solves",
      "re-solves sharing one linearisation of the ltv plan, at most ts/resolve (0: ts/resolve, at most 4 ms of "
      "them; 1: every one)" },
    FLAG("fast", fast, "the same figures, sooner: products four rows at a time, zero columns left out"),
    { 0 }
};

/* y[r] (+)= M[r] . x for each row; M row-major with `stride` columns, of
 * which the first `cols` are used.  The old path's loop, one row at a time;
 * mpc_gemv gives the same bits sooner. */
static void matvec(const double *M, int rows, int cols, int stride, const double *x, double *y, int add)
{
    for (int r = 0; r < rows; r++) y[r] = (add ? y[r] : 0) + vec_dot(M + (size_t)r * (size_t)stride, x, cols);
}

/* Packs rows [0, rows) of M (row-major, `stride` columns) over its first
 * len columns; zero_z (may be NULL) marks the entries of z that are always
 * zero.  Returns 0, or -1 out of memory. */
static int pack(Packed *pk, const double *M, int rows, int len, int stride, const unsigned char *zero_z)
{
    const int tail = len & 3;
    pk->rows = rows;
    pk->cols = 0;
    if (!(pk->col = malloc((size_t)len * sizeof *pk->col + 1))) return -1;
    for (int j0 = 0; j0 < len; j0 += 4) {
        int keep = j0 >= len - tail;   /* the tail is summed apart: always kept */
        for (int j = j0; j < j0 + 4 && j < len && !keep; j++)
            for (int r = 0; r < rows && !(zero_z && zero_z[j]); r++)
                if (M[(size_t)r * (size_t)stride + (size_t)j] != 0) keep = 1;
        for (int j = j0; keep && j < j0 + 4 && j < len; j++) pk->col[pk->cols++] = j;
    }
    if (!(pk->M = malloc((size_t)rows * (size_t)pk->cols * sizeof *pk->M + 1)) ||
        !(pk->zg = malloc((size_t)pk->cols * sizeof *pk->zg + 1)))
        return -1;
    for (int r = 0; r < rows; r++)
        for (int j = 0; j < pk->cols; j++)
            pk->M[(size_t)r * (size_t)pk->cols + (size_t)j] = M[(size_t)r * (size_t)stride + (size_t)pk->col[j]];
    return 0;
}

static void packed_free(Packed *pk)
{
    free(pk->col), free(pk->M), free(pk->zg);
}

/* y (+)= M z, as matvec over the packed matrix's full columns. */
static void packed_apply(const Packed *pk, const double *z, double *y, int add)
{
    for (int j = 0; j < pk->cols; j++) pk->zg[j] = z[pk->col[j]];
    mpc_gemv(pk->M, pk->rows, pk->cols, pk->cols, pk->zg, y, add);
}

/* Wall time from the vDSO's CLOCK_MONOTONIC (tens of ns): thread CPU time
 * is a system call of about 2 us here, twice a solve, which inflated every
 * figure it measured.  A busy machine's pauses then show in the tail, so
 * the bench reports medians and percentiles. */
static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* ---------- building ---------------------------------------------------- */

static void copy_gsl(const gsl_matrix *m, double *out, size_t cols, double scale)
{
    for (size_t i = 0; i < m->size1; i++)
        for (size_t j = 0; j < m->size2; j++) out[i * cols + j] = gsl_matrix_get(m, i, j) * scale;
}

static int discretise(Build *b, const Model *m, double ts, Linear *lin)
{
    gsl_matrix *Ad = gsl_matrix_alloc(NX, NX), *Bd = gsl_matrix_alloc(NX, NMOUNT), *Ed = gsl_matrix_alloc(NX, NWHEEL);
    int rc = -1;
    if (!Ad || !Bd || !Ed || linear_discretize(lin, ts, Ad, Bd, Ed)) goto done;
    copy_gsl(Ad, &b->Ad[0][0], NX, 1);
    copy_gsl(Bd, &b->Bd[0][0], NMOUNT, 1 / U_SCALE);
    copy_gsl(Ed, &b->Ed[0][0], NWHEEL, 1);
    copy_gsl(lin->Cy, &b->Cy[0][0], NX, 1);
    copy_gsl(lin->Du, &b->Du[0][0], NMOUNT, 1 / U_SCALE);
    copy_gsl(lin->Dw, &b->Dw[0][0], NWHEEL, 1);
    for (int r = 0; r < NX; r++)
        for (int c = 0; c < NWHEEL; c++) b->in_cols[0][c][r] = b->Bd[r][c], b->in_cols[1][c][r] = b->Ed[r][c];
    memset(b->Cv, 0, sizeof b->Cv);
    memset(b->Ct, 0, sizeof b->Ct);
    memset(b->Cf, 0, sizeof b->Cf);
    for (int i = 0; i < NMOUNT; i++) {
        for (int j = 0; j < NQ; j++) {
            b->Cv[i][NQ + j] = m->jac[E_MOUNT + i][j];
            b->Ct[i][j] = m->jac[E_MOUNT + i][j] * TRAVEL_SCALE;
        }
        /* dynamic tire load k_t (w - z_w), in kN */
        b->Cf[i][Q_ZW1 + i] = -m->k[E_TIRE + i] * U_SCALE;
        b->Df[i] = m->k[E_TIRE + i] * U_SCALE;
    }
    /* where the truck settles if the road stays where it is */
    gsl_matrix_scale(Ad, -1);
    gsl_matrix_add_diagonal(Ad, 1);
    int sign;
    gsl_permutation *perm = gsl_permutation_alloc(NX);
    if (!perm || gsl_linalg_LU_decomp(Ad, perm, &sign)) goto done_perm;
    for (size_t k = 0; k < NWHEEL; k++) {
        gsl_vector_view col = gsl_matrix_column(Ed, k);
        if (gsl_linalg_LU_svx(Ad, perm, &col.vector)) goto done_perm;
        for (size_t i = 0; i < NX; i++) b->Xss[i][k] = gsl_vector_get(&col.vector, i);
    }
    rc = 0;
done_perm:
    gsl_permutation_free(perm);
done:
    gsl_matrix_free(Ad), gsl_matrix_free(Bd), gsl_matrix_free(Ed);
    return rc;
}

/* x_{k+1} = Ad x_k + Bd u_k + Ed w_k, stacked for k = 0..N. */
static void predict(Build *b, int N)
{
    int nu = NMOUNT * N;
    for (int i = 0; i < NX; i++) b->Sx[i * NX + i] = 1;
    for (int k = 0; k < N; k++) {
        double *sx0 = b->Sx + (size_t)k * NX * NX, *sx1 = sx0 + NX * NX;
        double *su0 = b->Su + (size_t)k * NX * nu, *su1 = su0 + NX * nu;
        double *sw0 = b->Sw + (size_t)k * NX * nu, *sw1 = sw0 + NX * nu;
        for (int i = 0; i < NX; i++) {
            for (int l = 0; l < NX; l++) {
                double a = b->Ad[i][l];
                if (a == 0) continue;
                for (int j = 0; j < NX; j++) sx1[i * NX + j] += a * sx0[l * NX + j];
                for (int j = 0; j < nu; j++) {
                    su1[i * nu + j] += a * su0[l * nu + j];
                    sw1[i * nu + j] += a * sw0[l * nu + j];
                }
            }
            for (int j = 0; j < NMOUNT; j++) {
                su1[i * nu + NMOUNT * k + j] += b->Bd[i][j];
                sw1[i * nu + NMOUNT * k + j] += b->Ed[i][j];
            }
        }
    }
}

/* Rows R (nr x NX) applied to block k of the prediction: out_x = R Sx_k,
 * out_u = R Su_k, out_w = R Sw_k (+ D at column block k for w). */
static void rows_at(const Build *b, int N, int k, const double *R, int nr, const double *Dw_diag,
                    double *ox, double *ou, double *ow)
{
    int nu = NMOUNT * N;
    const double *sx = b->Sx + (size_t)k * NX * NX, *su = b->Su + (size_t)k * NX * nu,
                 *sw = b->Sw + (size_t)k * NX * nu;
    for (int r = 0; r < nr; r++) {
        for (int j = 0; j < NX; j++) {
            double s = 0;
            for (int l = 0; l < NX; l++) s += R[r * NX + l] * sx[l * NX + j];
            ox[r * NX + j] = s;
        }
        for (int j = 0; j < nu; j++) {
            double s = 0, t = 0;
            for (int l = 0; l < NX; l++) s += R[r * NX + l] * su[l * nu + j], t += R[r * NX + l] * sw[l * nu + j];
            ou[r * nu + j] = s;
            ow[r * nu + j] = t;
        }
        if (Dw_diag && k < N) ow[r * nu + NMOUNT * k + r] += Dw_diag[r];
    }
}

/* The ISO weightings of the axes with a q_iso weight at the MPC's rate:
 * the digital filters the metrics run, so the cost weights what the
 * results report.  Returns 0, or -1 if ts is too slow for a weighting. */
static int iso_build(Iso *iso, const MpcCfg *c)
{
    memset(iso, 0, sizeof *iso);
    for (int r = 0; r < NY; r++) {
        Filter f;
        double A[FILTER_MAX_STATES * FILTER_MAX_STATES], B[FILTER_MAX_STATES], C[FILTER_MAX_STATES];
        if (c->q_iso[r] == 0) continue;
        if (iso_weighting_design(&f, r == 0 ? ISO_WK : ISO_WE, 1 / c->ts)) return -1;
        int n = filter_state_space(&f, A, B, C, &iso->D[r]), o = iso->n;
        for (int i = 0; i < n; i++) {
            for (int j = 0; j < n; j++) iso->A[o + i][o + j] = A[i * n + j];
            iso->B[o + i][r] = B[i];
            iso->C[r][o + i] = C[i];
        }
        iso->n += n;
    }
    return 0;
}

/* One weighted output of the stage cost, linear in the truck state x,
 * the ISO filter state f, the mount forces u [kN] and the road w. */
typedef struct CostOut {
    double w, x[NX], f[NF_MAX], u[NMOUNT], road[NWHEEL];
} CostOut;
#define MAX_COST_OUT (3 * NY + NMOUNT)

/* The outputs the stage cost weighs (those with a weight): the cab
 * accelerations, velocities, their ISO weighted versions and the mount
 * travels.  The one list the horizon's rows and the Riccati terminal
 * weight are both built from.  Returns their number. */
static int cost_outputs(const Build *b, const MpcCfg *c, const Iso *iso, CostOut out[MAX_COST_OUT])
{
    int n = 0;
    for (int r = 0; r < NY; r++) {
        const double d[2] = { 1, iso->D[r] }, w[2] = { c->q_acc[r], c->q_iso[r] };
        for (int weighted = 0; weighted < 2; weighted++) {   /* acc, then C f + D acc */
            if (w[weighted] == 0) continue;
            CostOut *o = memset(&out[n++], 0, sizeof *out);
            o->w = w[weighted];
            for (int j = 0; j < NX; j++) o->x[j] = d[weighted] * b->Cy[r][j];
            for (int i = 0; i < NMOUNT; i++)
                o->u[i] = d[weighted] * b->Du[r][i], o->road[i] = d[weighted] * b->Dw[r][i];
            if (weighted) memcpy(o->f, iso->C[r], sizeof o->f);
        }
        if (c->q_vel[r] != 0) {
            CostOut *o = memset(&out[n++], 0, sizeof *out);
            o->w = c->q_vel[r];
            o->x[NQ + Q_ZC + r] = 1;
        }
    }
    for (int i = 0; i < NMOUNT && c->q_travel != 0; i++) {
        CostOut *o = memset(&out[n++], 0, sizeof *out);
        o->w = c->q_travel;
        memcpy(o->x, b->Ct[i], sizeof o->x);
    }
    return n;
}

/* The terminal weight: the DARE of the stage cost below over the state
 * [x; f] (truck and ISO filters), into b->P; the LQR gain into K (kN per
 * state unit, may be NULL). */
static int terminal_cost(Build *b, const MpcCfg *c, const Iso *iso, gsl_matrix *K)
{
    const int nf = iso->n, na = NX + nf, nc = na + NMOUNT;
    gsl_matrix *A = gsl_matrix_calloc(na, na), *B = gsl_matrix_calloc(na, NMOUNT), *Q = gsl_matrix_calloc(na, na);
    gsl_matrix *R = gsl_matrix_calloc(NMOUNT, NMOUNT), *S = gsl_matrix_calloc(na, NMOUNT), *P = gsl_matrix_alloc(na, na);
    double *out = calloc((size_t)nc, sizeof *out);
    CostOut outs[MAX_COST_OUT];
    int rc = -1;
    if (!A || !B || !Q || !R || !S || !P || !out) goto done;
    /* x+ = Ad x + Bd u;  f+ = A_f f + B_f (Cy x + Du u) */
    for (int i = 0; i < NX; i++) {
        for (int j = 0; j < NX; j++) gsl_matrix_set(A, (size_t)i, (size_t)j, b->Ad[i][j]);
        for (int u = 0; u < NMOUNT; u++) gsl_matrix_set(B, (size_t)i, (size_t)u, b->Bd[i][u]);
    }
    for (int f = 0; f < nf; f++) {
        for (int g = 0; g < nf; g++) gsl_matrix_set(A, (size_t)(NX + f), (size_t)(NX + g), iso->A[f][g]);
        for (int r = 0; r < NY; r++) {
            for (int j = 0; j < NX; j++) *gsl_matrix_ptr(A, (size_t)(NX + f), (size_t)j) += iso->B[f][r] * b->Cy[r][j];
            for (int u = 0; u < NMOUNT; u++) *gsl_matrix_ptr(B, (size_t)(NX + f), (size_t)u) += iso->B[f][r] * b->Du[r][u];
        }
    }
    /* the stage cost's outputs over [x; f; u] (the road is the disturbance),
     * each adding w out out' */
    for (int k = 0, no = cost_outputs(b, c, iso, outs); k < no; k++) {
        const double w = outs[k].w;
        memcpy(out, outs[k].x, NX * sizeof *out);
        memcpy(out + NX, outs[k].f, (size_t)nf * sizeof *out);
        memcpy(out + na, outs[k].u, NMOUNT * sizeof *out);
        for (int i = 0; i < nc; i++)
            for (int j = 0; j < nc; j++) {
                double v = w * out[i] * out[j];
                if (v == 0) continue;
                if (i < na && j < na) *gsl_matrix_ptr(Q, (size_t)i, (size_t)j) += v;
                else if (i < na) *gsl_matrix_ptr(S, (size_t)i, (size_t)(j - na)) += v;
                else if (j >= na) *gsl_matrix_ptr(R, (size_t)(i - na), (size_t)(j - na)) += v;
            }
    }
    gsl_matrix_add_diagonal(R, c->r);
    if (lqr_dare(A, B, Q, R, S, P, K)) goto done;
    free(b->P);
    if (!(b->P = malloc((size_t)na * (size_t)na * sizeof *b->P))) goto done;
    copy_gsl(P, b->P, (size_t)na, 1);
    b->na = na;
    rc = 0;
done:
    gsl_matrix_free(A), gsl_matrix_free(B), gsl_matrix_free(Q);
    gsl_matrix_free(R), gsl_matrix_free(S), gsl_matrix_free(P);
    free(out);
    return rc;
}

/* Where a cost row's columns lie: every output the cost weighs is an
 * affine function of x0, the forces U, the road W, the plan's defects E
 * (of x_1..x_N) and the ISO filters' state f0, one coefficient each. */
typedef struct Cols {
    int x, u, w, e, f, len;
} Cols;

static Cols cols_of(const Mpc *p)
{
    Cols c = { .x = 0, .u = NX, .w = NX + p->nu, .e = NX + 2 * p->nu };
    c.f = c.e + p->N * NX;
    c.len = c.f + p->iso.n;
    return c;
}

/* The row of output crow x_k + du u_k + dw w_k (du, dw may be NULL): crow
 * through the stacked prediction of stage k; a defect of x_k moves it by
 * crow. */
static void stage_row(const Mpc *p, const Build *b, int k, const double *crow, const double *du, const double *dw,
                      double *row)
{
    const int nu = p->nu;
    const Cols c = cols_of(p);
    const double *sx = b->Sx + (size_t)k * NX * NX, *su = b->Su + (size_t)k * NX * nu,
                 *sw = b->Sw + (size_t)k * NX * nu;
    memset(row, 0, (size_t)c.len * sizeof *row);
    for (int l = 0; l < NX; l++) {
        double a = crow[l];
        if (a == 0) continue;
        for (int j = 0; j < NX; j++) row[c.x + j] += a * sx[l * NX + j];
        for (int j = 0; j < nu; j++) row[c.u + j] += a * su[l * nu + j], row[c.w + j] += a * sw[l * nu + j];
        if (k > 0) row[c.e + (k - 1) * NX + l] = a;
    }
    for (int i = 0; i < NMOUNT; i++) {
        if (du) row[c.u + NMOUNT * k + i] += du[i];
        if (dw) row[c.w + NMOUNT * k + i] += dw[i];
    }
}

/* G += w (T' a_u) row': a cost term's share of the Hessian (G's u
 * columns) and of every gradient map (the other columns), its rows folded
 * onto the moves before the product, so that it costs nv rows, not nu;
 * a = row for a squared output, ab nv doubles of scratch. */
static void add_outer(const Mpc *p, double *G, const double *a, const double *row, double w, double *ab)
{
    const Cols c = cols_of(p);
    mpc_blocks_sum(&p->bl, NMOUNT, a + c.u, ab);
    for (int i = 0; i < p->nv; i++) {
        double s = w * ab[i];
        if (s == 0) continue;
        double *g = G + (size_t)i * (size_t)c.len;
        for (int j = 0; j < c.len; j++) g[j] += s * row[j];
    }
}

/* H and the gradient maps from the stage outputs of cost_outputs and
 * sqrt(r) u_k, k = 0..N-1, and the terminal cost
 * [x_N - Xss w_N-1; f_N]' P [...], over every step's forces, then folded
 * onto the moves (T' H T, T' of each map).  Returns 0, or -1 out of
 * memory. */
static int cost(Mpc *p, const Build *b)
{
    const int N = p->N, nu = p->nu, nv = p->nv, n = p->n, nf = p->iso.n, na = NX + nf;
    const Cols c = cols_of(p);
    const size_t L = (size_t)c.len;
    const Iso *iso = &p->iso;
    double *G = calloc((size_t)nv * L, sizeof *G), *Y = calloc(NY * L, sizeof *Y), *row = calloc(L, sizeof *row);
    double *F = calloc((size_t)nf * L + 1, sizeof *F), *Fn = calloc((size_t)nf * L + 1, sizeof *Fn);
    double *Z = calloc((size_t)na * L, sizeof *Z), *ab = calloc((size_t)nv, sizeof *ab);
    CostOut outs[MAX_COST_OUT];
    const int no = cost_outputs(b, &p->cfg, iso, outs);
    int rc = -1;
    if (!G || !Y || !row || !F || !Fn || !Z || !ab) goto done;
    for (int f = 0; f < nf; f++) F[f * L + (size_t)(c.f + f)] = 1;   /* f_0 */
    for (int k = 0; k < N; k++) {
        /* each output at stage k: its truck part through the prediction,
         * its filter part through the filters' rows F */
        for (int o = 0; o < no; o++) {
            stage_row(p, b, k, outs[o].x, outs[o].u, outs[o].road, row);
            for (int f = 0; f < nf; f++)
                if (outs[o].f[f] != 0)
                    for (size_t j = 0; j < L; j++) row[j] += outs[o].f[f] * F[f * L + j];
            add_outer(p, G, row, row, outs[o].w, ab);
        }
        /* the filters' input, the cab accelerations: f_k+1 = A f_k + B acc_k */
        for (int r = 0; r < NY && nf; r++) stage_row(p, b, k, b->Cy[r], b->Du[r], b->Dw[r], Y + r * L);
        for (int f = 0; f < nf; f++)
            for (size_t j = 0; j < L; j++) {
                double v = 0;
                for (int g = 0; g < nf; g++) v += iso->A[f][g] * F[g * L + j];
                for (int r = 0; r < NY; r++) v += iso->B[f][r] * Y[r * L + j];
                Fn[f * L + j] = v;
            }
        double *t = F;
        F = Fn, Fn = t;
    }
    if (p->cfg.terminal) {
        /* terminal cost on the distance from where the held road would
         * leave the truck at rest (the filters' input is then 0) */
        for (int r = 0; r < NX; r++) {
            double crow[NX] = { 0 };
            crow[r] = 1;
            stage_row(p, b, N, crow, NULL, NULL, Z + r * L);
            for (int i = 0; i < NWHEEL; i++) Z[r * L + (size_t)(c.w + NMOUNT * (N - 1) + i)] -= b->Xss[r][i];
        }
        memcpy(Z + NX * L, F, (size_t)nf * L * sizeof *Z);
        for (int a = 0; a < na; a++) {
            memset(row, 0, L * sizeof *row);
            for (int q = 0; q < na; q++) {
                double w = b->P[a * na + q];
                if (w == 0) continue;
                for (size_t j = 0; j < L; j++) row[j] += w * Z[q * L + j];
            }
            add_outer(p, G, Z + a * L, row, 1, ab);
        }
    }
    for (int i = 0; i < nv; i++) {
        const double *g = G + (size_t)i * L;
        const int j = i / NMOUNT;
        mpc_blocks_sum(&p->bl, NMOUNT, g + c.u, p->H + (size_t)i * (size_t)n);
        p->H[i * n + i] += p->cfg.r * (p->bl.start[j + 1] - p->bl.start[j]);
        memcpy(p->Gx + (size_t)i * NX, g + c.x, NX * sizeof *g);
        memcpy(p->Gw + (size_t)i * (size_t)nu, g + c.w, (size_t)nu * sizeof *g);
        memcpy(p->Ge + (size_t)i * (size_t)(N * NX), g + c.e, (size_t)(N * NX) * sizeof *g);
        memcpy(p->Gf + (size_t)i * (size_t)nf, g + c.f, (size_t)nf * sizeof *g);
    }
    /* slacks: 1/2 rho s^2 + rho s */
    const double rho[2] = { p->cfg.rho_travel, p->cfg.rho_tire };
    for (int s = 0; s < NSLACK; s++) p->H[(nv + s) * n + nv + s] = rho[s / NMOUNT];
    /* keep H exactly symmetric */
    for (int i = 0; i < n; i++)
        for (int j = 0; j < i; j++) p->H[i * n + j] = p->H[j * n + i] = 0.5 * (p->H[i * n + j] + p->H[j * n + i]);
    rc = 0;
done:
    free(G), free(Y), free(row), free(F), free(Fn), free(Z), free(ab);
    return rc;
}

/* The rows that never change: travel and tire load at steps 1..N, over
 * the moves. */
static void fixed_rows(Mpc *p, const Build *b)
{
    const int N = p->N, nu = p->nu, nv = p->nv, n = p->n;
    double *ou = malloc((size_t)NMOUNT * (size_t)nu * sizeof *ou);
    for (int k = 1; k <= N; k++) {
        int base = NMOUNT * (k - 1);
        rows_at(b, N, k, &b->Ct[0][0], NMOUNT, NULL, p->Tx + base * NX, ou, p->Tw + base * nu);
        for (int i = 0; i < NMOUNT; i++) {
            mpc_blocks_sum(&p->bl, NMOUNT, ou + i * nu, p->A + (size_t)(base + i) * (size_t)n);
            qp_set_soft(p->qp, base + i, nv + i);
        }
        rows_at(b, N, k, &b->Cf[0][0], NMOUNT, b->Df, p->Fx + base * NX, ou, p->Fw + base * nu);
        for (int i = 0; i < NMOUNT && p->cfg.tire_rows; i++) {
            mpc_blocks_sum(&p->bl, NMOUNT, ou + i * nu, p->A + (size_t)(nu + base + i) * (size_t)n);
            qp_set_soft(p->qp, nu + base + i, nv + NMOUNT + i);
        }
    }
    for (int k = 0; k < N; k++)
        rows_at(b, N, k, &b->Cv[0][0], NMOUNT, NULL, p->Vx + NMOUNT * k * NX, p->Vu + (size_t)NMOUNT * k * nu,
                p->Vw + (size_t)NMOUNT * k * nu);
    free(ou);
}

/* z = [x0; ISO filter state; road now; rear preview - road now (2 a
 * stage); front preview - road now (2 a stage)], and Off's columns alike:
 * where block `block` starts (Z_END: the length). */
enum { Z_X, Z_F, Z_ROAD, Z_REAR, Z_FRONT, Z_END };
static int z_at(const Mpc *p, int block)
{
    const int len[Z_END] = { NX, p->iso.n, NWHEEL, 2 * p->N, 2 * p->N };
    int at = 0;
    for (int i = 0; i < block; i++) at += len[i];
    return at;
}

/* Off's rows and the offsets alike: the gradient (nv rows), then the
 * travel, tire-load and free mount velocity rows (nu each); where family
 * f starts (OFF_END: the rows). */
enum { OFF_G, OFF_T, OFF_F, OFF_V, OFF_END };
static int off_at(const Mpc *p, int f)
{
    return f == OFF_G ? 0 : p->nv + (f - OFF_T) * p->nu;
}

/* Folds the four maps of (x0, f0, W) into Off over z: the road held at its
 * present heights sums the W columns of each wheel; with preview the rear
 * wheels' columns also act on their difference from that.  Only the
 * gradient depends on the ISO filters' state. */
static void assemble_offsets(Mpc *p)
{
    const int nu = p->nu, nf = p->iso.n, zr = z_at(p, Z_ROAD), zb = z_at(p, Z_REAR), zf = z_at(p, Z_FRONT);
    const double *mx[4] = { p->Gx, p->Tx, p->Fx, p->Vx }, *mw[4] = { p->Gw, p->Tw, p->Fw, p->Vw };
    for (int f = 0; f < OFF_END; f++)
        for (int r = 0; r < (f == OFF_G ? p->nv : nu); r++) {
            double *row = p->Off + (size_t)(off_at(p, f) + r) * (size_t)p->noff;
            const double *wrow = mw[f] + (size_t)r * (size_t)nu;
            memcpy(row, mx[f] + (size_t)r * NX, NX * sizeof *row);
            if (f == 0) memcpy(row + z_at(p, Z_F), p->Gf + (size_t)r * (size_t)nf, (size_t)nf * sizeof *row);
            for (int k = 0; k < p->N; k++) {
                for (int i = 0; i < NWHEEL; i++) row[zr + i] += wrow[NMOUNT * k + i];
                row[zb + 2 * k] = wrow[NMOUNT * k + 2];
                row[zb + 2 * k + 1] = wrow[NMOUNT * k + 3];
                row[zf + 2 * k] = wrow[NMOUNT * k + 0];
                row[zf + 2 * k + 1] = wrow[NMOUNT * k + 1];
            }
        }
    free(p->Gx), free(p->Gw), free(p->Tx), free(p->Tw), free(p->Fx), free(p->Fw), free(p->Vx), free(p->Vw);
    free(p->Gf);
    p->Gx = p->Gw = p->Tx = p->Tw = p->Fx = p->Fw = p->Vx = p->Vw = p->Gf = NULL;
}

/* ---------- running ----------------------------------------------------- */

/* The band of the model's input u = f - c v for a mount moving at v: the
 * total force f lies between soft and hard times the passive force, with
 * the compression or tension slope as v has (in kN). */
static void band_at(const Mpc *p, int i, double v, double *lo, double *hi)
{
    double c = p->c_side[i][v >= 0 ? 0 : 1];
    double a = (p->act.soft * c - p->c_lin[i]) * v, b = (p->act.hard * c - p->c_lin[i]) * v;
    *lo = fmin(a, b) * U_SCALE;
    *hi = fmax(a, b) * U_SCALE;
}

/* Front track heights at position x, from what the front wheels (or the
 * look-ahead sensor) met; beyond the newest, the newest.  The fast path
 * walks from *hint (where a search near x ended, updated) instead of
 * bisecting: while the stored positions rise strictly, both find the last
 * entry at or before x, the only answer. */
static int history_at(const Mpc *p, double x, double q[2], long *hint)
{
    long lo = p->nhist > HIST ? p->nhist - HIST : 0, hi = p->nhist - 1;
    if (hi < 1 || x < p->hist_x[lo % HIST]) return -1;
    if (x > p->hist_x[hi % HIST]) x = p->hist_x[hi % HIST];
    if (p->cfg.fast && !p->hist_dup) {
        long j = *hint < lo ? lo : *hint > hi - 1 ? hi - 1 : *hint;
        while (j > lo && p->hist_x[j % HIST] > x) j--;
        while (j + 1 < hi && p->hist_x[(j + 1) % HIST] <= x) j++;
        *hint = lo = j;
        hi = j + 1;
    }
    while (hi - lo > 1) {
        long mid = (lo + hi) / 2;
        if (p->hist_x[mid % HIST] <= x) lo = mid;
        else hi = mid;
    }
    double x0 = p->hist_x[lo % HIST], x1 = p->hist_x[hi % HIST], f = x1 > x0 ? (x - x0) / (x1 - x0) : 0;
    for (int s = 0; s < 2; s++) q[s] = (1 - f) * p->hist_q[lo % HIST][s] + f * p->hist_q[hi % HIST][s];
    return 0;
}

/* The road part of z: heights now (held over the horizon) and, with
 * preview, how far the rear wheels (and with front_preview the front ones)
 * will be from them at each step. */
static void road_forecast(Mpc *p, const Sensors *s)
{
    double *w0 = p->z + z_at(p, Z_ROAD), *rear = p->z + z_at(p, Z_REAR), *front = p->z + z_at(p, Z_FRONT);
    for (int i = 0; i < NWHEEL; i++) w0[i] = s->road[i] - p->road0[i];
    /* each stage's search starts where the stage before ended, stage 0's
     * where it ended a sample ago */
    long hint[2] = { p->hint[0], p->hint[1] };
    for (int k = 0; k < p->N; k++) {
        double q[2], x = p->pos + s->speed * p->cfg.ts * k;
        /* rear-right follows front-right, rear-left follows front-left */
        int seen = p->cfg.preview && history_at(p, x - p->wheelbase, q, &hint[0]) == 0;
        rear[2 * k] = seen ? q[1] - s->road[2] : 0;
        rear[2 * k + 1] = seen ? q[0] - s->road[3] : 0;
        seen = p->cfg.front_preview && history_at(p, x, q, &hint[1]) == 0;
        front[2 * k] = seen ? q[0] - s->road[0] : 0;
        front[2 * k + 1] = seen ? q[1] - s->road[1] : 0;
        if (k == 0) memcpy(p->hint, hint, sizeof hint);
    }
}

/* Cold solves (the first of a run, or after a fallback) are counted apart:
 * the performance targets are for the steady, warm-started case. */
static void record_time(Mpc *p, double t, double t_step, int iters, int warm)
{
    if (!warm) {
        p->colds++;
        if (t > p->t_cold) p->t_cold = t;
        return;
    }
    p->solves++;
    p->it_sum += iters;
    p->t_sum += t;
    p->t_step_sum += t_step;
    if (t > p->t_max) p->t_max = t;
    if (p->ntimes < MAX_TIMES) p->step_times[p->ntimes] = (float)t_step, p->times[p->ntimes++] = (float)t;
}

/* The road over the horizon, w_0..w_N-1: the present heights held, the
 * rear wheels previewed. */
static void road_horizon(Mpc *p)
{
    const double *w0 = p->z + z_at(p, Z_ROAD), *rear = p->z + z_at(p, Z_REAR), *front = p->z + z_at(p, Z_FRONT);
    for (int k = 0; k < p->N; k++) {
        double *w = p->W + NWHEEL * k;
        memcpy(w, w0, NWHEEL * sizeof *w);
        w[0] += front[2 * k], w[1] += front[2 * k + 1];   /* zero unless previewed */
        w[2] += rear[2 * k], w[3] += rear[2 * k + 1];
    }
}

/* One stage of the linear model: xn = Ad x + Bd u + Ed w (xn not aliasing
 * x); fast: Ad x four rows at a time, the same bits. */
static void lti_stage(const Build *b, const double *x, const double *u, const double *w, double *xn, int fast)
{
    if (fast) {
        mpc_gemv(&b->Ad[0][0], NX, NX, NX, x, xn, 0);
        mpc_gemv4c(&b->in_cols[0][0][0], NX, u, xn, 1);
        mpc_gemv4c(&b->in_cols[1][0][0], NX, w, xn, 1);
        return;
    }
    for (int r = 0; r < NX; r++)
        xn[r] = vec_dot(b->Ad[r], x, NX) + vec_dot(b->Bd[r], u, NMOUNT) + vec_dot(b->Ed[r], w, NWHEEL);
}

/* The linear model's plan from X[0] under the road W. */
static void lti_plan(const Mpc *p, const double *U, double *X)
{
    for (int k = 0; k < p->N; k++)
        lti_stage(p->b, X + NX * k, U + NMOUNT * k, p->W + NWHEEL * k, X + NX * (k + 1), p->cfg.fast);
}

/* y (+)= C x for the NMOUNT rows of C, a map of the state. */
static void mount_rows(const Mpc *p, const double C[NMOUNT][NX], const double *x, double *y, int add)
{
    if (p->cfg.fast) mpc_gemv(&C[0][0], NMOUNT, NX, NX, x, y, add);
    else matvec(&C[0][0], NMOUNT, NX, NX, x, y, add);
}

/* The real-time iteration's linearisation point: the last plan predicted
 * with the real dampers and tires (Xn), and its defects E against the
 * linear model's prediction of the same plan.  E moves the gradient, the
 * travel and tire-load offsets, and the band follows Xn's mount velocities. */
static void plan_defects(Mpc *p)
{
    const int N = p->N, nu = p->nu;
    const Build *b = p->b;
    memcpy(p->Xl, p->z, NX * sizeof *p->Xl);
    memcpy(p->Xn, p->z, NX * sizeof *p->Xn);
    lti_plan(p, p->Uf, p->Xl);
    for (int k = 0; k < N; k++)
        mpc_ltv_step(p->ltv, p->Xn + NX * k, p->Uf + NMOUNT * k, p->W + NWHEEL * k, p->Xn + NX * (k + 1), NULL);
    for (int j = 0; j < N * NX; j++) p->E[j] = p->Xn[NX + j] - p->Xl[NX + j];
    if (p->cfg.fast) packed_apply(&p->ge_pk, p->E, p->gdef, 0);
    else matvec(p->Ge, p->nv, N * NX, N * NX, p->E, p->gdef, 0);
    for (int k = 1; k <= N; k++) {
        const double *e = p->E + NX * (k - 1);
        mount_rows(p, b->Ct, e, p->odef + NMOUNT * (k - 1), 0);
        if (p->cfg.tire_rows) mount_rows(p, b->Cf, e, p->odef + nu + NMOUNT * (k - 1), 0);
    }
    for (int k = 0; k < N; k++) mount_rows(p, b->Cv, p->Xn + NX * k, p->vpred + NMOUNT * k, 0);
}

/* How many re-solves the linearisation just made may serve: all that
 * relinearise allows while the last ones moved the defects' share of the
 * gradient and of the travel offsets little, else one.  Each is measured
 * by its change since the linearisation before, per re-solve, times the
 * span it would be kept for, against RELIN_TOL of the gradient's largest
 * entry and of the travel limit. */
static void relin_span(Mpc *p)
{
    const int nu = p->nu, nv = p->nv;
    double dg = 0, dt = 0, gmax = 0;
    for (int r = 0; r < nv; r++) {
        dg = fmax(dg, fabs(p->gdef[r] - p->gprev[r]));
        gmax = fmax(gmax, fabs(p->g[r] + p->gdef[r]));
    }
    for (int r = 0; r < nu; r++) dt = fmax(dt, fabs(p->odef[r] - p->oprev[r]));
    const double per = (double)p->relin / (double)(p->lin_age > 0 ? p->lin_age : 1);
    p->lin_span = p->have_lin && dg * per <= RELIN_TOL * gmax && dt * per <= RELIN_TOL * p->s_max_mm ? p->relin : 1;
    memcpy(p->gprev, p->gdef, (size_t)nv * sizeof *p->gprev);
    memcpy(p->oprev, p->odef, (size_t)nu * sizeof *p->oprev);
    p->have_lin = 1;
    p->lin_age = 0;
}

/* Stores this solve's state, forecast, road, applied force and measured
 * accelerations, then replays the horizon that began N solves ago. */
static void pred_record(Mpc *p, const Sensors *s)
{
    PredErr *pe = &p->pe;
    const int N = p->N, R = N + 1;
    const Build *b = p->b;
    long c = pe->made++;
    memcpy(pe->x + (c % R) * NX, p->z, NX * sizeof *pe->x);
    memcpy(pe->w + (c % R) * N * NWHEEL, p->W, (size_t)(N * NWHEEL) * sizeof *pe->w);
    memcpy(pe->road + (c % R) * NWHEEL, p->z + z_at(p, Z_ROAD), NWHEEL * sizeof *pe->road);
    for (int i = 0; i < NMOUNT; i++) {
        double lin = p->c_lin[i] * s->mount_vel[i], f = lin + p->u_model[i];
        if (p->act.mode == ACT_SEMI_ACTIVE) f = fmin(fmax(f, s->band_lo[i]), s->band_hi[i]);
        pe->u[(c % R) * NMOUNT + i] = (f - lin) * U_SCALE;
    }
    memcpy(pe->acc + (c % R) * NY, s->cab_acc, NY * sizeof *pe->acc);
    if (c < N) return;
    long c0 = c - N;
    for (int known = 0; known < 2; known++) {
        double xl[NX], xn[NX], next[NX];
        memcpy(xl, pe->x + (c0 % R) * NX, sizeof xl);
        memcpy(xn, xl, sizeof xn);
        for (int k = 0; k < N; k++) {
            const double *u = pe->u + ((c0 + k) % R) * NMOUNT, *acc = pe->acc + ((c0 + k + 1) % R) * NY;
            double w[NWHEEL];
            for (int i = 0; i < NWHEEL; i++)
                w[i] = known ? 0.5 * (pe->road[((c0 + k) % R) * NWHEEL + i] + pe->road[((c0 + k + 1) % R) * NWHEEL + i])
                             : pe->w[(c0 % R) * N * NWHEEL + NWHEEL * k + i];
            lti_stage(b, xl, u, w, next, 0);
            memcpy(xl, next, sizeof xl);
            mpc_ltv_step(p->ltv, xn, u, w, next, NULL);
            memcpy(xn, next, sizeof xn);
            for (int r = 0; r < NY; r++) {
                double du = vec_dot(b->Du[r], u, NMOUNT);
                double el = vec_dot(b->Cy[r], xl, NX) + du - acc[r], en = vec_dot(b->Cy[r], xn, NX) + du - acc[r];
                pe->err2[known][MPC_MODEL_LTI][r] += el * el;
                pe->err2[known][MPC_MODEL_LTV][r] += en * en;
                if (!known) pe->sig2[r] += acc[r] * acc[r];
            }
            pe->count += !known;
        }
    }
}

/* A first move held at an edge of the band is a choice of that edge (as
 * soft or as hard as the damper goes), not of the force the edge allowed
 * at the start of the step: as the mount's velocity moves within the step,
 * so does the edge.  Asking for the move the QP would have made without
 * the edge -- to first order the move plus its bound multiplier over its
 * Hessian diagonal -- lets the damper clip the request into its band at
 * every instant, so the force follows the edge, as it follows for a
 * clipped law.  At the step's start the clip gives the QP's move exactly;
 * moves inside the band are asked for as they are. */
static void edge_request(Mpc *p)
{
    qp_multipliers(p->qp, NULL, p->zmul);
    for (int i = 0; i < NMOUNT; i++) p->u_model[i] += p->zmul[i] / p->H[i * p->n + i] / U_SCALE;
}

/* The columns of Off the offsets sum: without preview its preview
 * columns meet zeros, and the old path leaves them out. */
static int off_cols(const Mpc *p)
{
    return p->cfg.preview || p->cfg.front_preview ? p->noff : z_at(p, Z_REAR);
}

/* The fast path's packed products, over the columns the old path sums.
 * Returns 0, or -1 out of memory. */
static int pack_fast(Mpc *p)
{
    const int nu = p->nu, cols = off_cols(p), zb = z_at(p, Z_REAR), zf = z_at(p, Z_FRONT);
    const int rows = off_at(p, p->cfg.tire_rows ? OFF_V : OFF_F);
    unsigned char *zero = calloc((size_t)p->noff, 1);
    int rc = -1;
    if (!zero) return -1;
    for (int j = zb; j < zf && !p->cfg.preview; j++) zero[j] = 1;
    for (int j = zf; j < p->noff && !p->cfg.front_preview; j++) zero[j] = 1;
    if (pack(&p->off_pk, p->Off, rows, cols, p->noff, zero)) goto done;
    if (!p->use_ltv &&
        pack(&p->voff_pk, p->Off + (size_t)off_at(p, OFF_V) * (size_t)p->noff, nu, cols, p->noff, zero))
        goto done;
    rc = pack(&p->ge_pk, p->Ge, p->nv, p->N * NX, p->N * NX, NULL);
done:
    free(zero);
    return rc;
}

/* The bounds of mount i's move at step k: the exact band (or force
 * limit) at the first step, the band at the predicted mount velocity over
 * the rest of the horizon (lin: the linear damper's force now). */
static void step_bounds(const Mpc *p, const Sensors *s, int i, int k, double lin, double *lo, double *hi)
{
    if (p->act.mode != ACT_SEMI_ACTIVE) {
        double shift = k ? 0 : s->mount_passive[i] - lin;
        *lo = (-p->act.f_max + shift) * U_SCALE;
        *hi = (p->act.f_max + shift) * U_SCALE;
    } else if (k == 0) {
        *lo = (s->band_lo[i] - lin) * U_SCALE;
        *hi = (s->band_hi[i] - lin) * U_SCALE;
    } else if (p->cfg.band_horizon) {
        band_at(p, i, p->vpred[NMOUNT * k + i], lo, hi);
    } else {
        *lo = -INFINITY, *hi = INFINITY;
    }
}

static void solve(Mpc *p, const Sensors *s)
{
    const int nu = p->nu, nv = p->nv, n = p->n;
    double t_step = now_s();
    for (int j = 0; j < NQ; j++) p->z[j] = s->q[j], p->z[NQ + j] = s->qd[j];
    memcpy(p->z + z_at(p, Z_F), p->xf, (size_t)p->iso.n * sizeof *p->z);
    road_forecast(p, s);
    road_horizon(p);
    /* without preview the preview columns of Off are zero: leave them out */
    double *tof = p->off + off_at(p, OFF_T), *fof = p->off + off_at(p, OFF_F), *voff = p->off + off_at(p, OFF_V);
    if (p->cfg.fast) {
        /* the free mount velocities serve the LTI model only */
        packed_apply(&p->off_pk, p->z, p->off, 0);
        if (!p->use_ltv) packed_apply(&p->voff_pk, p->z, voff, 0);
    } else {
        int cols = off_cols(p);
        matvec(p->Off, off_at(p, p->cfg.tire_rows ? OFF_V : OFF_F), cols, p->noff, p->z, p->off, 0);
        matvec(p->Off + (size_t)off_at(p, OFF_V) * (size_t)p->noff, nu, cols, p->noff, p->z, voff, 0);
    }
    memcpy(p->g, p->off, (size_t)nv * sizeof *p->g);
    for (int i = 0; i < NSLACK; i++) p->g[nv + i] = i < NMOUNT ? p->cfg.rho_travel : p->cfg.rho_tire;
    /* the last plan, moved on by a step, is where this one starts from:
     * each move from its block's first step */
    if (p->have_plan && p->shift) {
        memmove(p->Uf, p->Uf + NMOUNT, (size_t)(nu - NMOUNT) * sizeof *p->Uf);
        for (int j = 0; j < p->bl.M; j++)
            memcpy(p->U + NMOUNT * j, p->Uf + NMOUNT * p->bl.start[j], NMOUNT * sizeof *p->U);
    }
    if (p->use_ltv) {
        /* within a model step the re-solves may share one linearisation:
         * its defects, and the band's predicted velocities */
        if (!p->have_plan || ++p->lin_age >= p->lin_span) {
            plan_defects(p);
            relin_span(p);
            p->lins++;
        }
        for (int r = 0; r < nv; r++) p->g[r] += p->gdef[r];
        for (int r = 0; r < nu; r++) tof[r] += p->odef[r];
        for (int r = 0; r < nu && p->cfg.tire_rows; r++) fof[r] += p->odef[nu + r];
    } else {
        /* predicted mount velocities: free response plus the last plan */
        memcpy(p->vpred, voff, (size_t)nu * sizeof *p->vpred);
        if (p->have_plan) matvec(p->Vu, nu, nu, nu, p->Uf, p->vpred, 1);
    }
    /* travel and tire rows: only their offsets move */
    for (int r = 0; r < nu; r++) {
        p->lo[r] = -p->s_max_mm - tof[r], p->hi[r] = p->s_max_mm - tof[r];
        if (p->cfg.tire_rows)
            p->lo[nu + r] = -p->f_static_kn[r % NMOUNT] - fof[r], p->hi[nu + r] = p->f_static_kn[r % NMOUNT] - fof[r];
    }
    /* a move's bounds hold at every step of its block */
    for (int j = nv; j < n; j++) p->lb[j] = 0, p->ub[j] = INFINITY;
    for (int i = 0; i < NMOUNT; i++) {
        double lin = p->c_lin[i] * s->mount_vel[i];
        for (int j = 0; j < p->bl.M; j++) {
            double lo = -INFINITY, hi = INFINITY;
            for (int k = p->bl.start[j]; k < p->bl.start[j + 1]; k++) {
                double l, h;
                step_bounds(p, s, i, k, lin, &l, &h);
                if (l > lo) lo = l;   /* not fmax: a libm call a step of the horizon */
                if (h < hi) hi = h;
            }
            p->lb[NMOUNT * j + i] = lo, p->ub[NMOUNT * j + i] = hi;
        }
    }
    QpInfo info;
    double t0 = now_s();
    int warm = p->have_plan;
    int flags = (warm ? QP_WARM | (p->solves % QP_CHECK_EVERY ? QP_NO_CHECK : 0) : 0) | (p->cfg.fast ? QP_FAST : 0);
    int st = qp_solve(p->qp, p->g, p->m, p->A, p->lo, p->hi, p->lb, p->ub, p->cfg.max_iter, flags, p->U, &info);
    double t1 = now_s();
    record_time(p, t1 - t0, t1 - t_step, info.iterations, warm);
    if (st == QP_OK || st == QP_MAX_ITER) {
        /* a capped solve still holds its bounds, the exact band of the
         * first step: a safe command, if not the optimal one */
        for (int i = 0; i < NMOUNT; i++) p->u_model[i] = p->U[i] / U_SCALE;
        if (st == QP_OK && p->cfg.edge_request) edge_request(p);
        mpc_blocks_expand(&p->bl, NMOUNT, p->U, p->Uf);
        p->have_plan = 1;
        p->capped += st == QP_MAX_ITER;
    } else {
        /* passive for this sample: the total force is the damper's own */
        p->fallbacks++;
        for (int i = 0; i < NMOUNT; i++) p->u_model[i] = s->mount_passive[i] - p->c_lin[i] * s->mount_vel[i];
        p->have_plan = p->have_lin = 0;
        memset(p->U, 0, (size_t)n * sizeof *p->U);
        memset(p->Uf, 0, (size_t)nu * sizeof *p->Uf);
    }
}

/* The ISO filters take one sample a model step: the cab acceleration
 * measured now, which ends the step the last force was held over. */
static void iso_update(Mpc *p, const double acc[NY])
{
    const Iso *iso = &p->iso;
    double f[NF_MAX];
    for (int i = 0; i < iso->n; i++) f[i] = vec_dot(iso->A[i], p->xf, iso->n) + vec_dot(iso->B[i], acc, NY);
    memcpy(p->xf, f, (size_t)iso->n * sizeof *f);
}

static int mpc_step(Ctrl *c, const Sensors *s, double u[NMOUNT])
{
    Mpc *p = c->state;
    long h = p->nhist % HIST;
    if (p->iso.n && p->count % p->nts == 0) iso_update(p, s->cab_acc);
    if (p->lookahead > 0 && p->nhist == 0) {
        /* the first sample: the front wheels' road, so that the rear one
         * is known (interpolated) up to the look-ahead from the start */
        p->hist_x[0] = p->pos;
        p->hist_q[0][0] = s->road[0], p->hist_q[0][1] = s->road[1];
        h = ++p->nhist;
    }
    p->hist_x[h] = p->pos + p->lookahead;
    memcpy(p->hist_q[h], p->lookahead > 0 ? s->road_ahead : s->road, sizeof p->hist_q[h]);
    if (p->nhist > 0 && !(p->hist_x[h] > p->hist_x[(p->nhist - 1) % HIST])) p->hist_dup = 1;
    p->nhist++;
    if (p->count++ % p->nsub == 0) {
        solve(p, s);
        /* the figures of the prediction are bookkeeping, outside the step's time */
        if (p->shift) pred_record(p, s);
    }
    p->pos += s->speed * s->dt;
    for (int i = 0; i < NMOUNT; i++) u[i] = p->u_model[i] + p->c_lin[i] * s->mount_vel[i] - s->mount_passive[i];
    return 0;
}

static void mpc_reset(Ctrl *c)
{
    Mpc *p = c->state;
    p->have_plan = 0;
    p->count = 0;
    p->nhist = 0;
    p->hist_dup = 0;
    p->hint[0] = p->hint[1] = 0;
    p->pos = 0;
    p->pe.made = 0;
    p->lin_age = 0;
    p->have_lin = 0;
    memset(p->u_model, 0, sizeof p->u_model);
    memset(p->xf, 0, sizeof p->xf);
    memset(p->U, 0, (size_t)p->n * sizeof *p->U);   /* the LTV plan starts passive */
    memset(p->Uf, 0, (size_t)p->nu * sizeof *p->Uf);
}

static void mpc_free(Ctrl *c)
{
    Mpc *p = c->state;
    if (!p) return;
    qp_free(p->qp);
    free(p->H), free(p->Gx), free(p->Gw), free(p->Vx), free(p->Vu), free(p->Vw);
    free(p->Tx), free(p->Tw), free(p->Fx), free(p->Fw), free(p->Off), free(p->z), free(p->off);
    free(p->A), free(p->lo), free(p->hi), free(p->lb), free(p->ub), free(p->g), free(p->U), free(p->zmul);
    free(p->vpred), free(p->times), free(p->step_times), free(p->Uf);
    mpc_blocks_free(&p->bl);
    if (p->b) free(p->b->Sx), free(p->b->Su), free(p->b->Sw), free(p->b->P);
    free(p->Gf);
    free(p->b), free(p->ltv), free(p->Ge), free(p->W), free(p->Xl), free(p->Xn), free(p->E);
    free(p->gdef), free(p->odef), free(p->gprev), free(p->oprev);
    free(p->pe.x), free(p->pe.w), free(p->pe.road), free(p->pe.u), free(p->pe.acc);
    packed_free(&p->off_pk), packed_free(&p->voff_pk), packed_free(&p->ge_pk);
    free(p);
}

static void mpc_emit(Ctrl *c, Emit *e);
static const CtrlOps mpc_ops = { mpc_step, mpc_reset, mpc_free, mpc_emit };

static int cmp_float(const void *a, const void *b)
{
    float x = *(const float *)a, y = *(const float *)b;
    return (x > y) - (x < y);
}

/* The solver's figures, the "qp" object of run --json and bench --json. */
static void mpc_emit(Ctrl *c, Emit *e)
{
    MpcStats st;
    const Mpc *p = c->state;
    mpc_stats(c, &st);
    e->open(e, "qp", 0);
    e->num(e, "horizon", p->cfg.horizon);
    e->num(e, "moves", p->bl.M);
    e->num(e, "ts", p->cfg.ts);
    e->num(e, "solves", (double)st.solves);
    e->num(e, "fallbacks", (double)st.fallbacks);
    e->num(e, "capped", (double)st.capped);
    e->num(e, "linearisations", (double)st.linearisations);
    e->num(e, "median_us", st.us_median);
    e->num(e, "p99_us", st.us_p99);
    e->num(e, "max_us", st.us_max);
    e->num(e, "mean_us", st.us_mean);
    e->num(e, "iterations_mean", st.iterations_mean);
    e->num(e, "cold_max_us", st.cold_us_max);
    e->str(e, "model", model_names[p->cfg.model]);
    e->num(e, "step_median_us", st.step_us_median);
    e->num(e, "step_p99_us", st.step_us_p99);
    e->num(e, "step_mean_us", st.step_us_mean);
    static const char *const axis[3] = { "heave", "pitch", "roll" };
    const double *rms[5] = { st.pred_err_rms[0][MPC_MODEL_LTI], st.pred_err_rms[0][MPC_MODEL_LTV],
                             st.pred_err_rms[1][MPC_MODEL_LTI], st.pred_err_rms[1][MPC_MODEL_LTV], st.acc_rms };
    static const char *const what[5] = { "lti", "ltv", "lti_road", "ltv_road", "measured" };
    e->open(e, "prediction", 0);
    for (int k = 0; k < 5; k++) {
        e->open(e, what[k], 0);
        for (int r = 0; r < 3; r++) e->num(e, axis[r], rms[k][r]);
        e->close(e);
    }
    e->close(e);
    e->close(e);
}

/* Median and 99th percentile of n times [s], in us, sorting a copy in tmp. */
static void percentiles(float *tmp, const float *t, long n, double *median, double *p99)
{
    memcpy(tmp, t, (size_t)n * sizeof *tmp);
    qsort(tmp, (size_t)n, sizeof *tmp, cmp_float);
    *median = 1e6 * tmp[n / 2];
    *p99 = 1e6 * tmp[n * 99 / 100];
}

int mpc_plan(const Ctrl *c, double *u, int n)
{
    if (!c || c->ops != &mpc_ops) return -1;
    const Mpc *p = c->state;
    if (n < p->nu) return -1;
    for (int j = 0; j < p->nu; j++) u[j] = p->Uf[j] / U_SCALE;
    return p->N;
}

int mpc_stats(const Ctrl *c, MpcStats *st)
{
    if (!c || c->ops != &mpc_ops) return -1;
    const Mpc *p = c->state;
    memset(st, 0, sizeof *st);
    st->solves = p->solves;
    st->cold_solves = p->colds;
    st->cold_us_max = 1e6 * p->t_cold;
    st->fallbacks = p->fallbacks;
    st->capped = p->capped;
    st->linearisations = p->lins;
    if (!p->solves) return 0;
    st->us_mean = 1e6 * p->t_sum / (double)p->solves;
    st->step_us_mean = 1e6 * p->t_step_sum / (double)p->solves;
    st->us_max = 1e6 * p->t_max;
    st->iterations_mean = p->it_sum / (double)p->solves;
    for (int r = 0; r < 3 && p->pe.count; r++) {
        for (int f = 0; f < 2; f++)
            for (int k = 0; k < 2; k++) st->pred_err_rms[f][k][r] = sqrt(p->pe.err2[f][k][r] / (double)p->pe.count);
        st->acc_rms[r] = sqrt(p->pe.sig2[r] / (double)p->pe.count);
    }
    float *tmp = malloc((size_t)p->ntimes * sizeof *tmp);
    if (tmp) {
        percentiles(tmp, p->times, p->ntimes, &st->us_median, &st->us_p99);
        percentiles(tmp, p->step_times, p->ntimes, &st->step_us_median, &st->step_us_p99);
        free(tmp);
    }
    return 0;
}

#define ALLOC(ptr, count) ((ptr) = calloc((size_t)(count), sizeof *(ptr))) == NULL

Ctrl *mpc_new(const MpcCfg *c, const Model *m, const ActuatorCfg *act, double dt,
              char *err, size_t errlen)
{
    Mpc *p = calloc(1, sizeof *p);
    Build *b = calloc(1, sizeof *b);
    if (p) p->b = b;
    Linear lin = { 0 };
    Ctrl *ctrl = NULL;
    int have_lin = 0;
    if (!p || !b) goto oom;
    p->cfg = *c;
    p->act = *act;
    p->dt = dt;
    double period = c->resolve > 0 ? c->resolve : c->ts;
    p->nsub = (int)lround(period / dt);
    if (p->nsub < 1 || fabs(p->nsub * dt - period) > 1e-9 * period) {
        snprintf(err, errlen, "mpc.%s: %g s is not a whole multiple of dt (%g s)", c->resolve > 0 ? "resolve" : "ts",
                 period, dt);
        goto fail;
    }
    if (period > c->ts * (1 + 1e-9)) {
        snprintf(err, errlen, "mpc.resolve: %g s is longer than the model step mpc.ts = %g s", period, c->ts);
        goto fail;
    }
    /* the last plan moves on by one model step per solve only when the two agree */
    p->shift = fabs(period - c->ts) <= 1e-9 * c->ts;
    /* a linearisation serves the re-solves of one model step at most: the
     * plan's stages do not move between them; by default RELIN_MAX_S of them */
    const int per_step = (int)lround(c->ts / period), span = (int)fmax(1, floor(RELIN_MAX_S / period + 1e-9));
    p->relin = c->relinearise ? c->relinearise : per_step < span ? per_step : span;
    if (p->relin > per_step) {
        snprintf(err, errlen, "mpc.relinearise: %d re-solves span more than one model step (mpc.ts / mpc.resolve "
                 "= %d)", c->relinearise, per_step);
        goto fail;
    }
    if (iso_build(&p->iso, c)) {
        snprintf(err, errlen, "mpc.q_iso: at mpc.ts = %g s the ISO 2631 weighting does not fit below the "
                 "Nyquist frequency; shorten mpc.ts", c->ts);
        goto fail;
    }
    p->nts = (int)lround(c->ts / dt);
    if (p->iso.n && (p->nts < 1 || fabs(p->nts * dt - c->ts) > 1e-9 * c->ts)) {
        snprintf(err, errlen, "mpc.q_iso: the ISO filters run at mpc.ts = %g s, which must be a whole multiple "
                 "of dt (%g s)", c->ts, dt);
        goto fail;
    }
    const int nf = p->iso.n;
    if (mpc_blocks_init(&p->bl, c->horizon, c->moves)) goto oom;
    const int N = p->N = c->horizon, nu = p->nu = NMOUNT * N, nv = p->nv = NMOUNT * p->bl.M, n = p->n = nv + NSLACK;
    p->m = c->tire_rows ? 2 * nu : nu;
    for (int i = 0; i < NMOUNT; i++) {
        const Damper *d = &m->damper[E_MOUNT + i];
        p->c_lin[i] = damper_slope0(d);
        p->c_side[i][0] = d->comp.c[2] * 1e3;
        p->c_side[i][1] = d->tens.c[2] * 1e3;
        p->road0[i] = m->road0[i];
        p->f_static_kn[i] = m->f0[E_TIRE + i] * U_SCALE;
    }
    p->wheelbase = m->p.d1 + m->p.d2;
    if (c->front_preview && !(m->p.lookahead > 0)) {
        snprintf(err, errlen, "mpc.front_preview: the truck has no look-ahead sensor; give vehicle.lookahead "
                 "(how far ahead of the front axle it reads the road, m)");
        goto fail;
    }
    p->lookahead = c->front_preview ? m->p.lookahead : 0;
    p->s_max_mm = m->p.s_max * TRAVEL_SCALE;

    if (ALLOC(b->Sx, (N + 1) * NX * NX) || ALLOC(b->Su, (N + 1) * NX * nu) || ALLOC(b->Sw, (N + 1) * NX * nu))
        goto oom;
    if (linear_new(&lin, m)) goto oom;
    have_lin = 1;
    if (discretise(b, m, c->ts, &lin)) {
        snprintf(err, errlen, "mpc: the linear model could not be discretised at ts = %g s", c->ts);
        goto fail;
    }
    predict(b, N);
    if (c->terminal && terminal_cost(b, c, &p->iso, NULL)) {
        snprintf(err, errlen, "mpc: the Riccati equation has no stabilising solution for these weights "
                 "(mpc.q_acc, mpc.q_vel, mpc.q_iso, mpc.q_travel, mpc.r); change them or set mpc.terminal = false");
        goto fail;
    }
    if (ALLOC(p->H, n * n) || ALLOC(p->Gx, nv * NX) || ALLOC(p->Gw, nv * nu) || ALLOC(p->Vx, nu * NX) ||
        ALLOC(p->Vu, nu * nu) || ALLOC(p->Vw, nu * nu) || ALLOC(p->Tx, nu * NX) || ALLOC(p->Tw, nu * nu) ||
        ALLOC(p->Fx, nu * NX) || ALLOC(p->Fw, nu * nu) || ALLOC(p->A, p->m * n) || ALLOC(p->lo, p->m) ||
        ALLOC(p->hi, p->m) || ALLOC(p->lb, n) || ALLOC(p->ub, n) || ALLOC(p->g, n) || ALLOC(p->U, n) || ALLOC(p->zmul, n) ||
        ALLOC(p->Uf, nu) || ALLOC(p->Off, off_at(p, OFF_END) * z_at(p, Z_END)) || ALLOC(p->z, z_at(p, Z_END)) ||
        ALLOC(p->Gf, nv * nf + 1) ||
        ALLOC(p->off, off_at(p, OFF_END)) || ALLOC(p->vpred, nu) ||
        ALLOC(p->times, MAX_TIMES) || ALLOC(p->step_times, MAX_TIMES) || ALLOC(p->Ge, nv * N * NX) ||
        ALLOC(p->W, NWHEEL * N) || ALLOC(p->Xl, NX * (N + 1)) || ALLOC(p->Xn, NX * (N + 1)) ||
        ALLOC(p->E, NX * N) || ALLOC(p->gdef, nv) || ALLOC(p->odef, 2 * nu) || ALLOC(p->gprev, nv) ||
        ALLOC(p->oprev, nu) || ALLOC(p->pe.x, (N + 1) * NX) || ALLOC(p->pe.w, (N + 1) * N * NWHEEL) ||
        ALLOC(p->pe.road, (N + 1) * NWHEEL) || ALLOC(p->pe.u, (N + 1) * NMOUNT) || ALLOC(p->pe.acc, (N + 1) * NY) ||
        ALLOC(p->ltv, 1) || !(p->qp = qp_new(n, p->m)))
        goto oom;
    p->use_ltv = c->model == MPC_MODEL_LTV;
    if (mpc_ltv_init(p->ltv, m, c->ts)) {
        snprintf(err, errlen, "mpc: the time-varying model could not be built at ts = %g s", c->ts);
        goto fail;
    }
    if (cost(p, b)) goto oom;
    if (qp_set_hessian(p->qp, p->H)) {
        snprintf(err, errlen, "mpc: the cost is not strictly convex (raise mpc.r)");
        goto fail;
    }
    fixed_rows(p, b);
    p->noff = z_at(p, Z_END);
    assemble_offsets(p);
    p->ltv->fast = c->fast;
    if (c->fast && pack_fast(p)) goto oom;
    ctrl = ctrl_new(&mpc_ops, p, "mpc");
    if (!ctrl) goto oom;
    goto done;
oom:
    snprintf(err, errlen, "mpc: out of memory");
fail:
    if (p) {
        Ctrl tmp = { .state = p };
        mpc_free(&tmp);
    }
done:
    if (have_lin) linear_free(&lin);
    if (ctrl) {
        /* the stacked predictions served the build only */
        free(b->Sx), free(b->Su), free(b->Sw);
        b->Sx = b->Su = b->Sw = NULL;
    } else if (!p) {
        free(b);
    }
    return ctrl;
}

int mpc_lqr_gain(const MpcCfg *c, const Model *m, double K[NMOUNT][NX], char *err, size_t errlen)
{
    Build *b = calloc(1, sizeof *b);
    gsl_matrix *Kk = gsl_matrix_alloc(NMOUNT, NX);
    Linear lin;
    Iso none = { 0 };
    int rc = -1;
    if (c->q_iso[0] != 0 || c->q_iso[1] != 0 || c->q_iso[2] != 0) {
        snprintf(err, errlen, "lqr: q_iso needs the ISO filters' states, which a gain on the truck's state "
                 "cannot feed back; use the mpc controller");
        goto done_alloc;
    }
    if (!b || !Kk || linear_new(&lin, m)) {
        snprintf(err, errlen, "lqr: out of memory");
        goto done_alloc;
    }
    if (discretise(b, m, c->ts, &lin)) {
        snprintf(err, errlen, "lqr: the linear model could not be discretised at ts = %g s", c->ts);
        goto done;
    }
    if (terminal_cost(b, c, &none, Kk)) {
        snprintf(err, errlen, "lqr: the Riccati equation has no stabilising solution for these weights "
                 "(q_acc, q_vel, q_travel, r)");
        goto done;
    }
    for (int i = 0; i < NMOUNT; i++)
        for (int j = 0; j < NX; j++) K[i][j] = gsl_matrix_get(Kk, (size_t)i, (size_t)j) / U_SCALE;
    rc = 0;
done:
    linear_free(&lin);
done_alloc:
    gsl_matrix_free(Kk);
    if (b) free(b->P);
    free(b);
    return rc;
}
