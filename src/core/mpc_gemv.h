/*
 * mpc_gemv.h -- the matrix-vector product of the MPC's fast path and of its
 * QP, four rows at a time.
 *
 * A loop of vec_dot (vec.h) over the rows of a matrix waits on the adder:
 * each row's sum is one chain of dependent additions, and the rows of the
 * MPC are 20 to 300 entries long.  Here four rows are summed at once, four
 * independent chains, and each row's entries still in vec_dot's order
 * (four lanes by column modulo four, the tail into lane 0, then
 * (s0 + s1) + (s2 + s3)): the result is bit for bit that of the loop of
 * vec_dot, only sooner.
 *
 * The same holds for the products by a few columns and for the sums of
 * scaled columns below, each in the order of the loop it replaces.
 *
 * The lanes are GCC's vector extension (also Clang's): AVX2 on x86-64-v3,
 * pairs of SSE2 operations elsewhere, the same numbers either way, since
 * the build forms no fused multiply-add (-ffp-contract=off).
 */
#ifndef CABLAB_MPC_GEMV_H
#define CABLAB_MPC_GEMV_H

#include <stddef.h>
#include <string.h>

#include "vec.h"

typedef double MpcLanes __attribute__((vector_size(4 * sizeof(double))));

/* Whether four lanes are one register here.  Without AVX GCC expands them
 * piecewise, and the fast path measured slower than the plain loops (a
 * class A sample 35 us against 24 us), so the MPC leaves it off there. */
#ifdef __AVX__
#define MPC_GEMV_NATIVE 1
#else
#define MPC_GEMV_NATIVE 0
#endif

/* The lanes of four rows, `stride` apart from m0, over their first c4
 * columns (a multiple of four), into a.  Vectors go by pointer: passed by
 * value they would change the ABI between builds with and without AVX. */
typedef struct MpcLanes4 {
    MpcLanes a0, a1, a2, a3;
} MpcLanes4;

static inline void mpc_lanes4(const double *restrict m0, int stride, const double *restrict x, int c4,
                              MpcLanes4 *restrict out)
{
    const double *m1 = m0 + stride, *m2 = m1 + stride, *m3 = m2 + stride;
    MpcLanes4 a = { { 0 }, { 0 }, { 0 }, { 0 } };
    for (int j = 0; j < c4; j += 4) {
        MpcLanes xv, v0, v1, v2, v3;
        memcpy(&xv, x + j, sizeof xv);
        memcpy(&v0, m0 + j, sizeof v0);
        memcpy(&v1, m1 + j, sizeof v1);
        memcpy(&v2, m2 + j, sizeof v2);
        memcpy(&v3, m3 + j, sizeof v3);
        a.a0 += v0 * xv;
        a.a1 += v1 * xv;
        a.a2 += v2 * xv;
        a.a3 += v3 * xv;
    }
    *out = a;
}

/* The lanes a of row m (of length len) from column `from` on, then its sum
 * as vec_dot ends it: whole groups of four, the tail into lane 0,
 * (s0 + s1) + (s2 + s3). */
static inline double mpc_row_finish(const MpcLanes *lanes, const double *restrict m, const double *restrict x,
                                    int from, int len)
{
    MpcLanes a = *lanes;
    int j = from;
    for (; j + 4 <= len; j += 4) {
        MpcLanes xv, v;
        memcpy(&xv, x + j, sizeof xv);
        memcpy(&v, m + j, sizeof v);
        a += v * xv;
    }
    double t = a[0];
    for (; j < len; j++) t += m[j] * x[j];
    return (t + a[1]) + (a[2] + a[3]);
}

/* y[r] = (add ? y[r] : 0) + M_r . x for r < rows; M row-major, `stride`
 * doubles from one row to the next, the first `cols` of each used.  y must
 * not overlap M or x. */
static inline void mpc_gemv(const double *restrict M, int rows, int cols, int stride, const double *restrict x,
                            double *restrict y, int add)
{
    const int c4 = cols & ~3;
    int r = 0;
    for (; r + 4 <= rows; r += 4) {
        const double *m = M + (size_t)r * (size_t)stride;
        MpcLanes4 a;
        mpc_lanes4(m, stride, x, c4, &a);
        double *yr = y + r;
        yr[0] = (add ? yr[0] : 0) + mpc_row_finish(&a.a0, m, x, c4, cols);
        yr[1] = (add ? yr[1] : 0) + mpc_row_finish(&a.a1, m + stride, x, c4, cols);
        yr[2] = (add ? yr[2] : 0) + mpc_row_finish(&a.a2, m + 2 * stride, x, c4, cols);
        yr[3] = (add ? yr[3] : 0) + mpc_row_finish(&a.a3, m + 3 * stride, x, c4, cols);
    }
    for (; r < rows; r++) y[r] = (add ? y[r] : 0) + vec_dot(M + (size_t)r * (size_t)stride, x, cols);
}

/* y[r] = vec_dot(M_r, x, first + r) for r < rows: the rows of a triangle,
 * row r `first + r` long, `stride` apart.  Four rows at once over the
 * groups of four they all have, each row then finished alone. */
static inline void mpc_gemv_tri(const double *restrict M, int rows, int first, int stride, const double *restrict x,
                                double *restrict y)
{
    int r = 0;
    for (; r + 4 <= rows; r += 4) {
        const double *m = M + (size_t)r * (size_t)stride;
        const int len = first + r, c4 = len & ~3;
        MpcLanes4 a;
        mpc_lanes4(m, stride, x, c4, &a);
        y[r] = mpc_row_finish(&a.a0, m, x, c4, len);
        y[r + 1] = mpc_row_finish(&a.a1, m + stride, x, c4, len + 1);
        y[r + 2] = mpc_row_finish(&a.a2, m + 2 * stride, x, c4, len + 2);
        y[r + 3] = mpc_row_finish(&a.a3, m + 3 * stride, x, c4, len + 3);
    }
    for (; r < rows; r++) y[r] = vec_dot(M + (size_t)r * (size_t)stride, x, first + r);
}

/* y[r] = (add ? y[r] : 0) + vec_dot(M_r, x, 4) for r < rows (a multiple
 * of four), M a matrix of four columns stored by columns: column j at
 * T + j * rows.  Four rows of the short products at once, each summed as
 * vec_dot sums it. */
static inline void mpc_gemv4c(const double *restrict T, int rows, const double x[4], double *restrict y, int add)
{
    const MpcLanes zero = { 0 }, x0 = { x[0], x[0], x[0], x[0] }, x1 = { x[1], x[1], x[1], x[1] },
                   x2 = { x[2], x[2], x[2], x[2] }, x3 = { x[3], x[3], x[3], x[3] };
    for (int r = 0; r + 4 <= rows; r += 4) {
        MpcLanes c0, c1, c2, c3, yv = zero;
        memcpy(&c0, T + r, sizeof c0);
        memcpy(&c1, T + rows + r, sizeof c1);
        memcpy(&c2, T + 2 * rows + r, sizeof c2);
        memcpy(&c3, T + 3 * rows + r, sizeof c3);
        if (add) memcpy(&yv, y + r, sizeof yv);
        yv = yv + (((zero + c0 * x0) + (zero + c1 * x1)) + ((zero + c2 * x2) + (zero + c3 * x3)));
        memcpy(y + r, &yv, sizeof yv);
    }
}

/* y[i] += sum over j < ncols of c[j] M_j[i] for i < len, the terms added in
 * the order of j, M's column j at M + j * stride: the loop of vec_axpy over
 * the columns, bit for bit, with y kept in registers across the columns
 * instead of stored and loaded again for each. */
static inline void mpc_colsum(double *restrict y, const double *restrict M, int stride, const double *restrict c,
                              int ncols, int len)
{
    int i = 0;
    for (; i + 16 <= len; i += 16) {   /* four chains of additions at once */
        MpcLanes y0, y1, y2, y3;
        memcpy(&y0, y + i, sizeof y0);
        memcpy(&y1, y + i + 4, sizeof y1);
        memcpy(&y2, y + i + 8, sizeof y2);
        memcpy(&y3, y + i + 12, sizeof y3);
        for (int j = 0; j < ncols; j++) {
            const double *m = M + (size_t)j * (size_t)stride + i;
            const MpcLanes cj = { c[j], c[j], c[j], c[j] };
            MpcLanes m0, m1, m2, m3;
            memcpy(&m0, m, sizeof m0);
            memcpy(&m1, m + 4, sizeof m1);
            memcpy(&m2, m + 8, sizeof m2);
            memcpy(&m3, m + 12, sizeof m3);
            y0 = y0 + cj * m0;
            y1 = y1 + cj * m1;
            y2 = y2 + cj * m2;
            y3 = y3 + cj * m3;
        }
        memcpy(y + i, &y0, sizeof y0);
        memcpy(y + i + 4, &y1, sizeof y1);
        memcpy(y + i + 8, &y2, sizeof y2);
        memcpy(y + i + 12, &y3, sizeof y3);
    }
    for (; i + 4 <= len; i += 4) {
        MpcLanes y0;
        memcpy(&y0, y + i, sizeof y0);
        for (int j = 0; j < ncols; j++) {
            const MpcLanes cj = { c[j], c[j], c[j], c[j] };
            MpcLanes m0;
            memcpy(&m0, M + (size_t)j * (size_t)stride + i, sizeof m0);
            y0 = y0 + cj * m0;
        }
        memcpy(y + i, &y0, sizeof y0);
    }
    for (; i < len; i++)
        for (int j = 0; j < ncols; j++) y[i] += c[j] * M[(size_t)j * (size_t)stride + (size_t)i];
}

#endif
