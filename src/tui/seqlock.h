/*
 * seqlock.h -- bytes in shared memory with one writer and readers that
 * never wait.
 *
 * The counter is odd while the writer writes and advances by one at the
 * start and one at the end.  A reader copies the bytes and keeps the copy
 * only when the counter was even and the same before and after: the copy
 * may race with a write (the writer is another process that never waits
 * for a reader), and is then thrown away.  The writer's side belongs to
 * one thread; any number may read.
 */
#ifndef CABLAB_SEQLOCK_H
#define CABLAB_SEQLOCK_H

#include <stdatomic.h>
#include <stddef.h>

/* The writer's brackets around its writes of the guarded bytes. */
void seqlock_begin(atomic_uint *seq);
void seqlock_end(atomic_uint *seq);

/* Copies n guarded bytes from src to dst.  0 when the copy is whole; -1
 * when a write was under way (or none was ever finished: the counter is
 * still 0), and then dst holds garbage. */
int seqlock_read(atomic_uint *seq, void *dst, const void *src, size_t n);

#endif
