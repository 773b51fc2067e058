/*
 * vec.h -- the two vector kernels the MPC and its QP spend their time in.
 *
 * Unrolled by four by hand: a single running sum waits on each addition's
 * latency, the compiler may not reorder floating-point sums itself, and at
 * -O2 GCC vectorises a loop of unknown length only when its body is already
 * unrolled like this.  Inline, because they are called in the innermost
 * loops with lengths of 4 to 100.
 */
#ifndef CABLAB_VEC_H
#define CABLAB_VEC_H

/* a . b over n entries. */
static inline double vec_dot(const double *restrict a, const double *restrict b, int n)
{
    double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
    int i = 0;
    for (; i + 4 <= n; i += 4) {
        s0 += a[i] * b[i];
        s1 += a[i + 1] * b[i + 1];
        s2 += a[i + 2] * b[i + 2];
        s3 += a[i + 3] * b[i + 3];
    }
    for (; i < n; i++) s0 += a[i] * b[i];
    return (s0 + s1) + (s2 + s3);
}

/* y += alpha x over n entries. */
static inline void vec_axpy(double *restrict y, double alpha, const double *restrict x, int n)
{
    int i = 0;
    for (; i + 4 <= n; i += 4) {
        y[i] += alpha * x[i];
        y[i + 1] += alpha * x[i + 1];
        y[i + 2] += alpha * x[i + 2];
        y[i + 3] += alpha * x[i + 3];
    }
    for (; i < n; i++) y[i] += alpha * x[i];
}

#endif
