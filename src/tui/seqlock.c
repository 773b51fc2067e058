/*
 * seqlock.c -- see seqlock.h.
 *
 * The release fence after the first increment keeps the writes of the
 * bytes from moving above it; the acquire fence after the copy keeps the
 * reads of the bytes from moving below the second look at the counter.
 */
#include "seqlock.h"

#include <string.h>

void seqlock_begin(atomic_uint *seq)
{
    unsigned s = atomic_load_explicit(seq, memory_order_relaxed);
    atomic_store_explicit(seq, s | 1, memory_order_relaxed);
    atomic_thread_fence(memory_order_release);
}

void seqlock_end(atomic_uint *seq)
{
    unsigned s = atomic_load_explicit(seq, memory_order_relaxed);
    atomic_store_explicit(seq, s + 1, memory_order_release);
}

int seqlock_read(atomic_uint *seq, void *dst, const void *src, size_t n)
{
    unsigned s = atomic_load_explicit(seq, memory_order_acquire);
    if (s == 0 || s % 2) return -1;
    memcpy(dst, src, n);
    atomic_thread_fence(memory_order_acquire);
    return atomic_load_explicit(seq, memory_order_relaxed) == s ? 0 : -1;
}
