/*
 * progress.h -- how far a long command has come, on one line of stderr:
 * "cablab run: run 12/40, 4.2 s elapsed, ~10 s left", rewritten in place
 * (\r), then a final line "cablab run: 40 runs in 12.3 s".  Only when
 * stderr is a terminal: through a pipe, into a file or a test's capture
 * nothing is written, so results and logs stay as they were.
 *
 * Every long command draws its progress through here (run's sweeps, tune,
 * road, merge), so they all say it the same way.
 *
 * Threads: a Progress belongs to the thread that began it; the functions
 * keep no state of their own.  They cannot fail: a write error on stderr
 * is ignored, as a lost progress line costs nothing.
 */
#ifndef CABLAB_PROGRESS_H
#define CABLAB_PROGRESS_H

typedef struct Progress {
    const char *cmd, *unit;   /* "run", "run": "cablab run: run 12/40"; not copied */
    int on;                   /* stderr is a terminal */
    int shown;                /* characters of the line on screen, 0: none */
    long done, n;             /* the last update's count and total */
    double t0, last;          /* monotonic seconds: the start, the last drawing */
} Progress;

/* Starts the clock of a job that counts units (a noun, singular: "run",
 * "evaluation"); nothing is drawn yet.  cmd and unit must outlive p. */
void progress_begin(Progress *p, const char *cmd, const char *unit);

/* done of n units are done (n <= 0: the total is not known yet, and there
 * is no estimate of what is left).  detail, when not NULL, follows the
 * count ("J = 0.8312").  Draws at most every PROGRESS_EVERY_S, and always
 * the first time, when done reaches n and after progress_clear. */
void progress_update(Progress *p, long done, long n, const char *detail);

/* Blanks the line before the caller writes something else on the
 * terminal (a message, a result on stdout); the next update draws it
 * again. */
void progress_clear(Progress *p);

/* Ends the line with the final one, "cablab run: 40 runs in 12.3 s",
 * when anything was counted; p may then be begun again. */
void progress_end(Progress *p);

#endif
