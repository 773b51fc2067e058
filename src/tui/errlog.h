/*
 * errlog.h -- what the TUI's simulation children write to their stderr.
 *
 * The children share one pipe for their stderr (worker.h): a liblua panic,
 * a sanitizer's report, a trusted script's io.stderr.  The screen drains
 * it without ever blocking (the read end is non-blocking, and one drain
 * reads at most ERRLOG_READ_MAX bytes, so a child that floods it is held
 * back by the full pipe rather than the screen by the child).  Only the
 * last ERRLOG_KEEP bytes are kept, whole lines where possible; the lines
 * dropped before them are counted.  The bytes come from untrusted code:
 * everything that leaves here is escaped (sandbox_escape_text, a NUL as
 * "\0"), for the status line as for the real stderr after the screen has
 * closed.
 *
 * Thread rules: an ErrLog belongs to the thread that opened it.
 */
#ifndef CABLAB_ERRLOG_H
#define CABLAB_ERRLOG_H

#include <stddef.h>
#include <stdio.h>

/* A few screens of a report; a sanitizer's full one is longer, and its
 * end (the summary) is what is kept. */
#define ERRLOG_KEEP 4096
/* Read per drain: a frame's worth of a flood is plenty. */
#define ERRLOG_READ_MAX 65536

typedef struct ErrLog {
    int rd, wr;                  /* the pipe; -1 when none could be made */
    char buf[ERRLOG_KEEP];
    size_t len;                  /* bytes held */
    size_t mark;                 /* where the latest child's bytes begin */
    long dropped;                /* lines dropped from the front */
} ErrLog;

/* Makes the pipe.  0, or -1 with errno (then the children's stderr is
 * /dev/null and the log stays empty). */
int errlog_open(ErrLog *g);

/* The descriptor a child gets as its stderr, or -1. */
int errlog_fd(const ErrLog *g);

/* Takes what the pipe holds, never blocking. */
void errlog_drain(ErrLog *g);

/* A new child starts: what it writes begins here (after a drain of what
 * the previous one left). */
void errlog_mark(ErrLog *g);

/* The newest line with something in it that the latest child wrote,
 * escaped and flattened to one line, into dst.  0, or -1 when it wrote
 * nothing (dst is then ""). */
int errlog_last(const ErrLog *g, char *dst, size_t len);

/* Writes every line kept to f, escaped, each after prefix; the count of
 * those dropped first.  Nothing when the children wrote nothing. */
void errlog_dump(const ErrLog *g, FILE *f, const char *prefix);

/* Closes the pipe (the kept lines stay readable). */
void errlog_close(ErrLog *g);

#endif
