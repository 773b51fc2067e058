/*
 * mpc_block.h -- move blocking: the MPC's N forces per mount over its
 * horizon held constant over M blocks of steps, so that its QP chooses M
 * moves per mount instead of N.
 *
 * The prediction keeps its N steps of ts, so the cost still sees every
 * step of the horizon; only the freedom shrinks.  A block of steps k0..k1
 * contributes the sum of its steps' columns of every map from the forces
 * (T' M for rows, M T for columns, T the 0/1 map from moves to steps),
 * which leaves the QP's Hessian T' H T and its gradient T' g.  The first
 * block is one step, so the move that is applied sees the exact band of
 * its step; the later blocks grow, since their moves are only planned, and
 * re-planned before they are applied: the N - 1 steps after the first go
 * to the M - 1 blocks left, each one step and its share, rounded down, of
 * the rest in proportion to 1, 3, 5, ... (lengths growing linearly), the
 * steps the rounding leaves one each to the last blocks.  30 steps in 8
 * moves: 1, 1, 2, 3, 4, 6, 6, 7.
 */
#ifndef CABLAB_MPC_BLOCK_H
#define CABLAB_MPC_BLOCK_H

typedef struct MpcBlocks {
    int N, M;        /* steps, blocks */
    int *start;      /* M + 1 entries: block j holds steps start[j] .. start[j + 1] - 1 */
} MpcBlocks;

/* The blocks of at most `moves` moves over N steps (moves = 0, or N and
 * more: every step is its own block).  Returns 0, or -1 out of memory. */
int mpc_blocks_init(MpcBlocks *bl, int N, int moves);
void mpc_blocks_free(MpcBlocks *bl);

/* out[w j + i] = sum over the steps k of block j of in[w k + i], i < w:
 * a row of w-wide step groups folded onto the moves (T' v for w = 4). */
void mpc_blocks_sum(const MpcBlocks *bl, int w, const double *in, double *out);

/* out[w k + i] = in[w j + i] for every step k of block j: the moves
 * spread over their steps (T v). */
void mpc_blocks_expand(const MpcBlocks *bl, int w, const double *in, double *out);

#endif
