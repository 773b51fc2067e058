/*
 * contain.c -- see contain.h.
 *
 * The filter is an allow-list: every system call not named below fails
 * with EPERM, and those that would reach outside (exec, sockets, new
 * processes, ptrace) kill the child outright, so an attempt is a clean
 * "killed by the sandbox's filter" rather than an error a script could
 * work around.  openat is allowed for reading only: the sandbox's own
 * checks (sandbox_open_source) say which files, the filter says how.
 *
 * The supervisor polls: the child's pidfd wakes it the moment the child
 * ends, and between ends it looks at the board and the child's CPU clock
 * every SUPERVISE_EVERY_S, which costs nothing next to a run.  One round
 * of it is contain_poll, so a parent with work of its own (the TUI) runs
 * the same supervisor from its own loop.
 */
#define _GNU_SOURCE     /* O_TMPFILE, strsignal */
#include "contain.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <seccomp.h>

#include "sandbox.h"
#include "status.h"

/* How often the supervisor looks at the clocks [s]. */
#define SUPERVISE_EVERY_S 0.02
/* Descriptors the child may have open: its inherited outputs and the few
 * source files a load reads one after the other. */
#define CONTAIN_MAX_FDS 64
/* What the address space holds besides the Lua heap: the libraries, the
 * simulation (an MPC's matrices), the stack. */
#define CONTAIN_AS_BASE (1ull << 30)

/* A sanitizer build: its shadow memory is terabytes of address space.
 * (The child ends with _exit, so the leak check, which would need threads
 * and ptrace, never runs inside the filter.) */
#if defined(__SANITIZE_ADDRESS__)
#define CONTAIN_SANITIZER 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define CONTAIN_SANITIZER 1
#endif
#endif

ContainBoard *contain_board;

void contain_publish_deadline(double deadline)
{
    if (contain_board)
        atomic_store_explicit(&contain_board->deadline, isfinite(deadline) ? deadline : 0, memory_order_relaxed);
}

void contain_publish_who(const char *who)
{
    ContainBoard *b = contain_board;
    if (b && strncmp(b->who, who, sizeof b->who - 1)) snprintf(b->who, sizeof b->who, "%s", who);
}

void contain_publish_step(const char *ctrl, double t)
{
    ContainBoard *b = contain_board;
    if (!b) return;
    if (strncmp(b->ctrl, ctrl, sizeof b->ctrl - 1)) snprintf(b->ctrl, sizeof b->ctrl, "%s", ctrl);
    b->t = t;
}

/* ---- the child's side ---------------------------------------------------- */

/* What a run needs, beyond openat (read only) and ioctl (terminal queries);
 * poll, for a child that waits on a descriptor it inherited (the TUI's
 * simulation on its command pipe). */
static const char *const allowed[] = {
    "read", "readv", "pread64", "write", "writev", "pwrite64", "lseek", "close", "fstat", "newfstatat",
    "stat", "lstat", "statx", "access", "faccessat", "faccessat2", "readlink", "readlinkat", "getcwd",
    "fcntl", "dup", "mmap", "munmap", "mremap", "mprotect", "brk", "madvise", "futex", "clock_gettime",
    "clock_getres", "gettimeofday", "time", "nanosleep", "clock_nanosleep", "getpid", "gettid", "getrusage",
    "getrandom", "sched_yield", "getrlimit", "rt_sigaction", "rt_sigprocmask", "rt_sigreturn",
    "sigaltstack", "exit", "exit_group", "restart_syscall", "uname", "sysinfo", "poll", "ppoll", NULL
};
/* What would reach outside the child: refused by killing it. */
static const char *const fatal[] = {
    "execve", "execveat", "fork", "vfork", "socket", "socketpair", "connect", "bind", "listen", "accept",
    "accept4", "sendto", "sendmsg", "ptrace", "process_vm_writev", "kill", "tkill", NULL
};

static int add_rules(scmp_filter_ctx ctx, const char *const *names, uint32_t action)
{
    for (int i = 0; names[i]; i++) {
        int nr = seccomp_syscall_resolve_name(names[i]);
        if (nr != __NR_SCMP_ERROR && seccomp_rule_add(ctx, action, nr, 0) < 0) return -1;
    }
    return 0;
}

static int install_filter(void)
{
    scmp_filter_ctx ctx = seccomp_init(SCMP_ACT_ERRNO(EPERM));
    int rc = -1;
    if (!ctx) return -1;
    const uint32_t write_flags = O_WRONLY | O_RDWR | O_CREAT | O_TRUNC | O_APPEND | O_TMPFILE;
    if (seccomp_rule_add(ctx, SCMP_ACT_ALLOW, SCMP_SYS(openat), 1, SCMP_A2(SCMP_CMP_MASKED_EQ, write_flags, 0)) ||
        seccomp_rule_add(ctx, SCMP_ACT_ALLOW, SCMP_SYS(open), 1, SCMP_A1(SCMP_CMP_MASKED_EQ, write_flags, 0)) ||
        add_rules(ctx, fatal, SCMP_ACT_KILL_PROCESS))
        goto done;
    /* signals and limits: its own only (abort() signals itself; getrlimit
     * is prlimit64 on itself without a new limit) */
    if (add_rules(ctx, allowed, SCMP_ACT_ALLOW) ||
        seccomp_rule_add(ctx, SCMP_ACT_ALLOW, SCMP_SYS(tgkill), 1, SCMP_A0(SCMP_CMP_EQ, (scmp_datum_t)getpid())) ||
        seccomp_rule_add(ctx, SCMP_ACT_ALLOW, SCMP_SYS(prlimit64), 2, SCMP_A0(SCMP_CMP_EQ, 0),
                         SCMP_A2(SCMP_CMP_EQ, 0)) ||
        seccomp_rule_add(ctx, SCMP_ACT_ALLOW, SCMP_SYS(ioctl), 1, SCMP_A1(SCMP_CMP_EQ, TCGETS)) ||
        seccomp_rule_add(ctx, SCMP_ACT_ALLOW, SCMP_SYS(ioctl), 1, SCMP_A1(SCMP_CMP_EQ, TIOCGWINSZ)))
        goto done;
    rc = seccomp_load(ctx);
done:
    seccomp_release(ctx);
    if (rc) errno = rc < 0 ? -rc : EINVAL;
    return rc ? -1 : 0;
}

static int set_limit(int what, rlim_t soft, rlim_t hard)
{
    struct rlimit r = { soft, hard };
    return setrlimit(what, &r);
}

int contain_enter(const ContainLimits *lim)
{
    if (lim->cpu_s > 0) {
        /* the kernel's backstop behind the supervisor's clock: SIGXCPU
         * once past it, SIGKILL a second later */
        rlim_t s = (rlim_t)ceil(lim->cpu_s + 2 * CONTAIN_GRACE_S);
        if (set_limit(RLIMIT_CPU, s, s + 1)) return -1;
    }
#ifndef CONTAIN_SANITIZER   /* the sanitizer's shadow memory is terabytes of address space */
    if (lim->mem && set_limit(RLIMIT_AS, lim->mem + CONTAIN_AS_BASE, lim->mem + CONTAIN_AS_BASE)) return -1;
#endif
    if (set_limit(RLIMIT_FSIZE, CONTAIN_MAX_FILE, CONTAIN_MAX_FILE) ||
        set_limit(RLIMIT_NOFILE, CONTAIN_MAX_FDS, CONTAIN_MAX_FDS) || set_limit(RLIMIT_CORE, 0, 0))
        return -1;
    /* the filter refuses threads: Ipopt's linear solver (MUMPS) orders
     * with SCOTCH, which would start some, fail and end the process, so
     * it is told to work in this one */
    if (setenv("SCOTCH_PTHREAD_NUMBER", "1", 1)) return -1;
    return install_filter();
}

/* ---- the parent's side --------------------------------------------------- */

static double mono_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double cpu_of(clockid_t clock)
{
    struct timespec ts;
    if (clock_gettime(clock, &ts)) return 0;
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* What a signal that ended the child means, as a limit where it is one. */
static void signal_limit(int sig, const ContainLimits *lim, ContainEnd *end)
{
    snprintf(end->why, sizeof end->why, "killed by signal %d (%s)", sig, strsignal(sig));
    if (sig == SIGXCPU) snprintf(end->limit, sizeof end->limit, "its CPU time limit of %g s", lim->cpu_s);
    else if (sig == SIGXFSZ)
        snprintf(end->limit, sizeof end->limit, "the file size limit of %llu MiB", CONTAIN_MAX_FILE >> 20);
    else if (sig == SIGSYS)
        snprintf(end->limit, sizeof end->limit, "the sandbox's system call filter (no exec, no network)");
    else if (sig == SIGSEGV || sig == SIGBUS)
        snprintf(end->limit, sizeof end->limit, "a crash in the C code a script called (a stack overflow?)");
}

/* Where the child was when it ended: the board names a script and a
 * controller only while one of their calls is under way; between calls
 * they are the last ones, not the ones to blame. */
static void take_board(ContainChild *c)
{
    const ContainBoard *b = c->board;
    ContainEnd *end = &c->end;
    if (atomic_load(&b->deadline) > 0) {
        end->lane = atomic_load(&b->lane);
        end->t = b->t;
        memcpy(end->who, b->who, sizeof end->who);
        memcpy(end->ctrl, b->ctrl, sizeof end->ctrl);
        end->who[sizeof end->who - 1] = end->ctrl[sizeof end->ctrl - 1] = 0;
    }
}

int contain_poll(ContainChild *c)
{
    ContainEnd *end = &c->end;
    if (!c->pid) return 1;
    int st = 0;
    pid_t r = waitpid(c->pid, &st, WNOHANG);
    if (r == 0 || (r < 0 && errno == EINTR)) {
        if (c->killed || c->trusted) return 0;
        double dl = atomic_load_explicit(&c->board->deadline, memory_order_relaxed);
        if (dl > 0 && mono_s() > dl + CONTAIN_GRACE_S) {
            snprintf(end->why, sizeof end->why, "killed");
            snprintf(end->limit, sizeof end->limit, "still running %.1f s past the time limit of its call",
                     CONTAIN_GRACE_S);
            c->killed = kill(c->pid, SIGKILL) == 0;
        } else if (c->have_cpu && c->lim.cpu_s > 0 && cpu_of(c->cpu) > c->lim.cpu_s + CONTAIN_GRACE_S) {
            snprintf(end->why, sizeof end->why, "killed");
            snprintf(end->limit, sizeof end->limit, "its CPU time limit of %g s is used up", c->lim.cpu_s);
            c->killed = kill(c->pid, SIGKILL) == 0;
        }
        return 0;
    }
    c->pid = 0;
    take_board(c);
    if (WIFEXITED(st) && !c->killed) {
        end->status = WEXITSTATUS(st);
        return 1;
    }
    end->killed = 1;
    end->status = EXIT_SCRIPT;
    if (!c->killed && WIFSIGNALED(st)) signal_limit(WTERMSIG(st), &c->lim, end);
    return 1;
}

int contain_spawn(ContainChild *c, const ContainLimits *lim, ContainBody body, void *ud, size_t shared_len)
{
    memset(c, 0, sizeof *c);
    c->pidfd = -1;
    if (lim) c->lim = *lim;
    c->trusted = !lim;
    c->end.lane = -1;
    c->size = sizeof(ContainBoard) + shared_len;
    ContainBoard *b = mmap(NULL, c->size, PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
    if (b == MAP_FAILED) return -1;
    memset(b, 0, c->size);
    atomic_store(&b->lane, -1);
    c->board = b;
    c->shared = b + 1;
    pid_t parent = getpid();
    pid_t pid = fork();
    if (pid < 0) {
        munmap(b, c->size);
        c->board = NULL;
        return -1;
    }
    if (pid == 0) {
        contain_board = b;
        int rc = EXIT_SCRIPT;
        /* a run outlives no supervisor: killed or interrupted, the parent
         * takes its child with it (and one that died before this line) */
        if (prctl(PR_SET_PDEATHSIG, SIGKILL) != 0 || getppid() != parent) _exit(EXIT_SCRIPT);
        if (lim && contain_enter(lim))
            fprintf(stderr, "cablab: cannot start the sandbox: %s\n", strerror(errno));
        else rc = body(ud, c->shared);
        fflush(NULL);
        _exit(rc);     /* the parent's atexit handlers are the parent's */
    }
    c->pid = pid;
    c->have_cpu = clock_getcpuclockid(pid, &c->cpu) == 0;
    c->pidfd = (int)syscall(SYS_pidfd_open, pid, 0);
    return 0;
}

void contain_release(ContainChild *c)
{
    if (!c->board) return;       /* never started, or released already */
    if (c->pid) {
        kill(c->pid, SIGKILL);
        while (waitpid(c->pid, NULL, 0) < 0 && errno == EINTR) continue;
        c->pid = 0;
    }
    if (c->pidfd >= 0) close(c->pidfd);
    c->pidfd = -1;
    munmap(c->board, c->size);
    c->board = NULL;
    c->shared = NULL;
}

int contain_run(const ContainLimits *lim, ContainBody body, void *ud, void *reply, size_t reply_len,
                ContainEnd *end)
{
    ContainChild c;
    if (contain_spawn(&c, lim, body, ud, reply_len)) return -1;
    while (!contain_poll(&c)) {
        struct pollfd p = { c.pidfd, POLLIN, 0 };
        if (c.pidfd >= 0) poll(&p, 1, (int)(SUPERVISE_EVERY_S * 1e3));
        else nanosleep(&(struct timespec){ 0, (long)(SUPERVISE_EVERY_S * 1e9) }, NULL);
    }
    *end = c.end;
    if (reply_len) memcpy(reply, c.shared, reply_len);
    contain_release(&c);
    return 0;
}

void contain_message(const ContainEnd *end, char *buf, size_t len)
{
    char raw[600];
    if (*end->who)
        snprintf(raw, sizeof raw, "%s: %s%s%s", end->who, end->why, *end->limit ? ": " : "", end->limit);
    else
        snprintf(raw, sizeof raw, "outside any script's call, the run's process was %s%s%s", end->why,
                 *end->limit ? ": " : "", end->limit);
    sandbox_escape_text(buf, len, raw);
}
