/*
 * mpc_block.c -- move blocking of the MPC's forces (see mpc_block.h).
 *
 * Sums start from a copy of a block's first step and add the others in
 * step order, so that with one step per block every product is the
 * unblocked one to the bit.
 */
#include "mpc_block.h"

#include <stdlib.h>
#include <string.h>

int mpc_blocks_init(MpcBlocks *bl, int N, int moves)
{
    const int M = moves > 0 && moves < N ? moves : N, K = M - 1, extra = N - M;
    bl->N = N, bl->M = M;
    bl->start = malloc((size_t)(M + 1) * sizeof *bl->start);
    if (!bl->start) return -1;
    bl->start[0] = 0;
    if (M > 1) bl->start[1] = 1;
    /* block j = 1..K: one step and its floor of the extra steps in
     * proportion to 2j - 1 (these sum to K^2); the left-over steps one
     * each to the last blocks, so that lengths never shrink */
    int given = 0;
    for (int j = 1; j <= K; j++) given += (int)((long)extra * (2 * j - 1) / ((long)K * K));
    const int left = extra - given;
    for (int j = 1; j <= K; j++) {
        int len = 1 + (int)((long)extra * (2 * j - 1) / ((long)K * K)) + (j > K - left);
        bl->start[j + 1] = bl->start[j] + len;
    }
    bl->start[M] = N;
    return 0;
}

void mpc_blocks_free(MpcBlocks *bl)
{
    free(bl->start);
    bl->start = NULL;
}

void mpc_blocks_sum(const MpcBlocks *bl, int w, const double *in, double *out)
{
    for (int j = 0; j < bl->M; j++) {
        double *o = out + (size_t)w * (size_t)j;
        memcpy(o, in + (size_t)w * (size_t)bl->start[j], (size_t)w * sizeof *o);
        for (int k = bl->start[j] + 1; k < bl->start[j + 1]; k++)
            for (int i = 0; i < w; i++) o[i] += in[(size_t)w * (size_t)k + (size_t)i];
    }
}

void mpc_blocks_expand(const MpcBlocks *bl, int w, const double *in, double *out)
{
    for (int j = 0; j < bl->M; j++)
        for (int k = bl->start[j]; k < bl->start[j + 1]; k++)
            memcpy(out + (size_t)w * (size_t)k, in + (size_t)w * (size_t)j, (size_t)w * sizeof *out);
}
