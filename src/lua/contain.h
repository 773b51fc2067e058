/*
 * contain.h -- the second layer: untrusted code runs in a supervised child.
 *
 * The sandbox (sandbox.h) stops what it can see from inside the process;
 * a C path it misses (a library loop no budget charges, a stack overflow in
 * liblua) would hang or crash cablab itself.  So without --trust a command
 * runs its whole Lua work -- loading, stepping, a program's cablab.run --
 * in a child process that cannot do harm whatever happens inside it:
 *
 *   - rlimits: CPU time, address space, file size, open descriptors;
 *   - a seccomp filter (libseccomp) allowing what a run needs: reading
 *     files, writing to the descriptors it inherited, memory, clocks.  No
 *     exec, no network, no process or thread, no file opened for writing:
 *     the outputs the command line names are opened by the parent before
 *     the child starts, and committed (or dropped) by the parent after;
 *   - a supervisor in the parent that watches the clock: a Lua call that
 *     has not returned CONTAIN_GRACE_S after its own time limit, or a
 *     child past its CPU time, is killed.
 *
 * The child tells the parent what it is doing through a small board in
 * shared memory (ContainBoard): the deadline of the Lua call under way and,
 * during a controller step of the top-level simulation, the lane, the
 * controller and the simulated time.  Writing it is a few stores a call, so
 * the per-step cost stays in the noise (docs/security.md).  When the child
 * dies, the board says whom to blame.
 *
 * A child can also run on beside its parent (the TUI's simulation):
 * contain_spawn starts it and returns, and the parent calls contain_poll
 * between its own work to do what contain_run's supervisor does.
 *
 * Thread rules: contain_run blocks the calling thread until the child has
 * ended; a ContainChild belongs to the thread that spawned it;
 * contain_board is the child's own, written only by its one thread.
 */
#ifndef CABLAB_CONTAIN_H
#define CABLAB_CONTAIN_H

#include <stdatomic.h>
#include <stddef.h>
#include <sys/types.h>

/* How long past a Lua call's own time limit the parent waits before it
 * kills the child: the first layer's message, when it comes, is better. */
#define CONTAIN_GRACE_S 1.0

/* The largest file the child may write (RLIMIT_FSIZE): far above any
 * result (a 120 s series of five lanes at 1 kHz is under 50 MB). */
#define CONTAIN_MAX_FILE (2ull << 30)

typedef struct ContainBoard {
    _Atomic double deadline;     /* monotonic s: the Lua call under way must end by then; 0: none */
    atomic_int lane;             /* top-level lane whose controller runs (sim_publish_lane), -1 */
    double t;                    /* simulated time of that controller's step */
    char who[160];               /* the script of the Lua call under way */
    char ctrl[64];               /* the controller of the step under way */
} ContainBoard;

/* The board of this process when it is a contained child, else NULL. */
extern ContainBoard *contain_board;

/* Say on the board (no-ops outside a contained child): the Lua call under
 * way must end by deadline (HUGE_VAL: none); it runs script who; it is
 * controller ctrl's step at simulated time t. */
void contain_publish_deadline(double deadline);
void contain_publish_who(const char *who);
void contain_publish_step(const char *ctrl, double t);

typedef struct ContainLimits {
    double cpu_s;                /* CPU time of the child [s]; 0: none */
    size_t mem;                  /* address space [bytes]; 0: none */
} ContainLimits;

/* How a contained child ended. */
typedef struct ContainEnd {
    int status;                  /* its exit status; EXIT_SCRIPT when killed */
    int killed;                  /* 1: a signal or the supervisor ended it */
    char why[160];               /* then: "killed by signal 11 (Segmentation fault)", ... */
    char limit[160];             /* the limit it passed, "" when none is known */
    /* Where it was, when a script's call was under way ("" and -1 else):
     * the lane whose controller ran (-1 for none), the simulated time of
     * its step, the script and the controller. */
    int lane;
    double t;
    char who[160], ctrl[64];
} ContainEnd;

/* Runs body(ud, reply) in a contained child and waits for it, killing it
 * when it passes a limit; the child's exit status is body's return value.
 * What body writes into its reply_len bytes of reply (zeroed first) is
 * copied into reply when the child has ended, dead or not: a body that
 * must say more than its status says it there.  The caller flushes its
 * streams first (the child's copies would write them again).  Returns 0
 * with *end filled, or -1 (errno) when the child could not be started. */
typedef int (*ContainBody)(void *ud, void *reply);
int contain_run(const ContainLimits *lim, ContainBody body, void *ud, void *reply, size_t reply_len,
                ContainEnd *end);

/* A child that runs beside its parent. */
typedef struct ContainChild {
    pid_t pid;                   /* 0 once reaped */
    int pidfd;                   /* readable when the child has ended; -1 where the kernel has none */
    ContainBoard *board;         /* shared with the child, followed by the caller's bytes */
    void *shared;                /* the caller's shared_len bytes, zeroed before the fork */
    size_t size;                 /* of the whole mapping */
    ContainLimits lim;
    int trusted;                 /* spawned without limits */
    clockid_t cpu;               /* the child's CPU clock, when have_cpu */
    int have_cpu;
    int killed;                  /* the supervisor has killed it (end.why says why) */
    ContainEnd end;              /* how it ended, once contain_poll said so */
} ContainChild;

/* Starts body(ud, c->shared) in a contained child and returns at once; the
 * child's exit status is body's return value.  lim NULL: the scripts are
 * trusted (--trust), so no rlimits, no filter and no clock: the child is
 * only another process, whose crash or hang is not its parent's.
 * c->shared is shared memory, mapped before the fork, that both sides may
 * read and write while the child runs (the caller's protocol; the parent
 * must treat what the child wrote as untrusted).  The caller flushes its streams first.  Returns 0,
 * or -1 (errno) with nothing left behind. */
int contain_spawn(ContainChild *c, const ContainLimits *lim, ContainBody body, void *ud, size_t shared_len);

/* One round of supervision, never blocking: kills a child past a limit,
 * and reaps one that has ended.  1 when it has ended (c->end filled, and
 * filled once: later calls return 1 and change nothing), 0 while it runs.
 * Call it at least every few tens of milliseconds, or when c->pidfd is
 * readable. */
int contain_poll(ContainChild *c);

/* Kills the child if it still runs, reaps it and unmaps the shared memory.
 * Does nothing on a ContainChild that is all zero, that contain_spawn
 * failed to start, or that was released already. */
void contain_release(ContainChild *c);

/* Applies the limits and the filter to this process (a child that has
 * its own supervisor, such as a sweep's job).  0, or -1 with errno. */
int contain_enter(const ContainLimits *lim);

/* "who: why: limit" (who the script whose call was under way), escaped
 * for a terminal: the message of a child that died. */
void contain_message(const ContainEnd *end, char *buf, size_t len);

#endif
