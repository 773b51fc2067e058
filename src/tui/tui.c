/*
 * tui.c -- options, the terminal, and the main thread: keys, signals and
 * frames.
 *
 * The simulation runs on its own thread (worker.h), so whatever a script
 * does, this thread goes on reading keys, handling signals and drawing.
 * Each time round it
 *   1. draws a frame when one is due (at most FPS_MAX a second, and only
 *      when something changed): it takes the session's mutex for at most
 *      LOCK_WAIT_S, composes the frame, releases it and only then sends
 *      the frame to the terminal; when the worker keeps the mutex because
 *      a script has not returned for STUCK_S, it rewrites the status line
 *      to say so instead;
 *   2. sleeps in poll(2) on the keyboard and the signal pipe until the
 *      next frame is due.
 * Keys that change the simulation are sent to the worker; pause and the
 * speed factor are kept here (the screen shows them at once) and passed
 * on.  q, SIGINT, SIGTERM and SIGHUP, and the terminal going away (hang-up
 * or end of input), end the loop; see tui_main for leaving a stuck worker.
 */
#include "tui.h"

#include <curses.h>
#include <errno.h>
#include <fcntl.h>
#include <langinfo.h>
#include <locale.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <termcap.h>
#include <time.h>
#include <unistd.h>

#include "script.h"
#include "session.h"
#include "status.h"
#include "view.h"
#include "watch.h"
#include "worker.h"

/* Frames a second: smooth to the eye, a small share of the CPU. */
#define FPS_MAX 30.0
/* The longest a frame waits for the worker to let go of the session: a
 * frame's time, so keys are read at least that often. */
#define LOCK_WAIT_S (1 / FPS_MAX)
/* A worker busy this long with one batch, reload or command is stuck in a
 * script, and the status line says so. */
#define STUCK_S 0.5
/* After q or a signal, how long the worker gets to close the session
 * (finalizers run then) before the process leaves without it. */
#define QUIT_WAIT_S 0.3
/* Rounds in a row with readable input and no key that mean the input has
 * ended (one such round can be the tail of an escape sequence). */
#define EMPTY_READS_MAX 3
/* A note on the bottom line stays this long. */
#define NOTE_S 5.0
/* The measured fps and speed are averaged over this long. */
#define RATE_WINDOW_S 1.0
/* The status line clock and the measured rates change once a second even
 * when nothing else does. */
#define IDLE_REDRAW_S 1.0

/* Speed factors the +/- keys move through; 0 is "as fast as possible". */
static const double factors[] = { 0.1, 0.2, 0.5, 1, 2, 5, 10, 20, 50, 100, 0 };
#define NFACTORS ((int)(sizeof factors / sizeof factors[0]))
#define FACTOR_DEFAULT 3     /* real time */

typedef struct Tui {
    Session session;         /* the worker's; read here only under its mutex */
    View view;
    Worker worker;
    int factor_idx;
    int dirty;               /* redraw at the next frame */
    int stuck;               /* the last frame said "not responding" */
    int quit;
    int empty_reads;         /* rounds in a row the keyboard was readable but gave no key */
    double last_frame;       /* when the last whole frame was drawn */
    /* lane names as of the last whole frame, for the "not responding" line */
    char names[SIM_MAX_LANES][64];
    int nnames;
    /* rate measurement */
    double rate_since, rate_sim0;
    int rate_frames;
} Tui;

/* A signal handler may only write to a pipe: poll() here wakes on it. */
static volatile sig_atomic_t got_signal;
static int signal_pipe[2] = { -1, -1 };

static void on_signal(int sig)
{
    int saved = errno;
    got_signal = sig;
    ssize_t n = write(signal_pipe[1], "", 1);
    (void)n;
    errno = saved;
}

static int catch_signals(void)
{
    if (pipe(signal_pipe)) return -1;
    for (int i = 0; i < 2; i++) fcntl(signal_pipe[i], F_SETFL, O_NONBLOCK);
    struct sigaction sa = { .sa_handler = on_signal };
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    sigaction(SIGHUP, &sa, NULL);
    return 0;
}

static void usage(FILE *f)
{
    fprintf(f, "usage: cablab tui [SCENARIO] [--ascii] [--trust] [--budget N] [--mem-mb M]\n\n"
               "Live charts of cab heave, pitch and roll acceleration of every controller\n"
               "in SCENARIO (default %s), with their running RMS.\n"
               "The scenario and every file it loads are watched and reloaded on change.\n\n"
               "  --ascii        plain ASCII drawing (also chosen when the locale is not UTF-8)\n"
               "  --trust        run the scenario's Lua without the sandbox (docs/security.md)\n"
               "  --budget N     Lua instructions per controller step (default 2000000)\n"
               "  --mem-mb M     memory cap of the Lua interpreter in MiB (default 64)\n\nkeys:\n",
            RUN_DEFAULT_SCENARIO);
    for (int i = 0; view_keys[i][0]; i++) fprintf(f, "  %-7s %s\n", view_keys[i][0], view_keys[i][1]);
}

static void set_run(Tui *t) { worker_set_run(&t->worker, t->view.paused, factors[t->factor_idx]); }

static void key(Tui *t, int ch)
{
    Worker *w = &t->worker;
    switch (ch) {
    case ' ':
        t->view.paused = !t->view.paused;
        set_run(t);
        break;
    case '+': case '=':
        if (t->factor_idx < NFACTORS - 1) t->factor_idx++;
        set_run(t);
        break;
    case '-': case '_':
        if (t->factor_idx > 0) t->factor_idx--;
        set_run(t);
        break;
    case 'c': worker_send(w, WORKER_CLASS_UP, 0); break;
    case 'C': worker_send(w, WORKER_CLASS_DOWN, 0); break;
    case ']': worker_send(w, WORKER_SPEED_UP, 0); break;
    case '[': worker_send(w, WORKER_SPEED_DOWN, 0); break;
    case 'b': worker_send(w, WORKER_BUMP_BOTH, 0); break;
    case 'B': worker_send(w, WORKER_BUMP_LEFT, 0); break;
    case 'r': worker_send(w, WORKER_RESTART, 0); break;
    case 'e': worker_send(w, WORKER_EXPORT, 0); break;
    case 'y': {
        int lock = !t->view.scale[0].locked;
        for (int a = 0; a < METRICS_NAXES; a++) t->view.scale[a].locked = lock;
        break;
    }
    case '?': t->view.help = !t->view.help; break;
    case 27: t->view.help = 0; break;        /* Escape */
    case 'q': case 'Q': t->quit = 1; break;
    default:
        if (ch >= '1' && ch <= '9') worker_send(w, WORKER_TOGGLE_LANE, ch - '1');
        break;                               /* KEY_RESIZE and the rest: just redraw */
    }
    t->dirty = 1;
}

static void note(Tui *t, const char *msg, double now)
{
    snprintf(t->view.note, sizeof t->view.note, "%s", msg);
    t->view.note_until = now + NOTE_S;
}

/* What the worker and the scripts had to say since the last frame (mu held). */
static void take_notes(Tui *t, double now)
{
    Worker *w = &t->worker;
    Session *s = &t->session;
    if (w->note_new) note(t, w->note, now);
    w->note_new = 0;
    if (s->printed_new) {
        char msg[sizeof t->view.note];
        snprintf(msg, sizeof msg, "print: %.240s", s->printed);
        note(t, msg, now);
        s->printed_new = 0;
    }
    t->nnames = sim_nlanes(s->sim);
    for (int l = 0; l < t->nnames; l++) snprintf(t->names[l], sizeof t->names[l], "%s", sim_lane(s->sim, l)->ctrl->name);
}

/* The fps and the simulated speed reached (mu held). */
static void measure(Tui *t, double now)
{
    t->rate_frames++;
    double span = now - t->rate_since;
    if (span < RATE_WINDOW_S) return;
    double sim_t = t->worker.sim_stepped;
    t->view.fps = t->rate_frames / span;
    t->view.achieved = (sim_t - t->rate_sim0) / span;
    t->rate_frames = 0;
    t->rate_since = now;
    t->rate_sim0 = sim_t;
}

/* "simulation not responding: lane 2 hang, step, for 3.1 s" */
static void describe_stuck(const Tui *t, WorkerTask task, int lane, double for_s, char *buf, size_t len)
{
    static const char *const what[] = {
        [WORKER_IDLE] = "", [WORKER_STEP] = "step", [WORKER_RELOAD] = "reload",
        [WORKER_RESTARTING] = "restart", [WORKER_EXPORTING] = "export", [WORKER_CLOSING] = "closing",
    };
    char who[96] = "";
    if (lane >= 0 && lane < t->nnames) snprintf(who, sizeof who, "lane %d %s, ", lane + 1, t->names[lane]);
    else if (lane >= 0) snprintf(who, sizeof who, "lane %d, ", lane + 1);
    snprintf(buf, len, "simulation not responding: %s%s, for %.1f s", who, what[task], for_s);
}

static void frame(Tui *t, double now)
{
    Worker *w = &t->worker;
    t->view.factor = factors[t->factor_idx];
    if (worker_lock(w, LOCK_WAIT_S) == 0) {
        take_notes(t, now);
        view_draw(&t->view, &t->session, now - t->last_frame, now);
        measure(t, now);
        worker_unlock(w);
        refresh();           /* a slow terminal holds up this thread only */
        t->last_frame = now;
        t->dirty = t->stuck = 0;
        return;
    }
    int lane;
    double since;
    WorkerTask task = worker_busy(w, &lane, &since);
    if (task == WORKER_IDLE || now - since < STUCK_S) return;   /* a short wait: the last frame stays */
    char msg[sizeof t->view.note];
    describe_stuck(t, task, lane, now - since, msg, sizeof msg);
    view_draw_stuck(&t->view, msg);
    refresh();
    t->stuck = 1;
}

/* Waits for a key, a signal or the next frame.  Notices the terminal
 * going away, which would otherwise make poll return at once for ever: a
 * hang-up, or input that is readable yet gives no key (end of file or a
 * read error, which getch reports as no key) several rounds in a row. */
static void wait_input(Tui *t, double until)
{
    struct pollfd fds[2] = { { .fd = 0, .events = POLLIN }, { .fd = signal_pipe[0], .events = POLLIN } };
    int timeout = (int)ceil(fmax(0, until - worker_now()) * 1e3);
    int n = poll(fds, 2, timeout);     /* EINTR (a resize) is just a wake-up */
    char buf[16];
    while (read(signal_pipe[0], buf, sizeof buf) > 0) continue;
    if (n > 0 && (fds[0].revents & (POLLHUP | POLLERR | POLLNVAL))) {
        t->quit = 1;
        return;
    }
    int ch, keys = 0;
    for (; (ch = getch()) != ERR; keys++) key(t, ch);
    t->empty_reads = n > 0 && (fds[0].revents & POLLIN) && !keys ? t->empty_reads + 1 : 0;
    if (t->empty_reads >= EMPTY_READS_MAX) t->quit = 1;
}

static void run(Tui *t)
{
    double next_frame = worker_now();
    t->rate_since = t->last_frame = next_frame;
    t->dirty = 1;
    while (!t->quit && !got_signal) {
        double now = worker_now();
        if (now >= next_frame) {
            if (worker_changed(&t->worker)) t->dirty = 1;
            if (t->dirty || t->stuck || now - t->last_frame >= IDLE_REDRAW_S) frame(t, now);
            next_frame = now + 1 / FPS_MAX;
        }
        wait_input(t, next_frame);
    }
}

/* A whole number within [lo, hi] from text, or -1.  Read as a double so
 * that 1e12 is accepted, as `cablab run` does. */
static long parse_count(const char *text, long lo, long hi)
{
    char *end;
    double v = text ? strtod(text, &end) : -1;
    return text && *text && !*end && v == floor(v) && v >= (double)lo && v <= (double)hi ? (long)v : -1;
}

static int parse_args(int argc, char **argv, const char **path, int *ascii, ScriptOpts *opts)
{
    *path = NULL;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            usage(stdout);
            return 0;
        } else if (strcmp(a, "--ascii") == 0) {
            *ascii = 1;
        } else if (strcmp(a, "--trust") == 0) {
            opts->trust = 1;
        } else if (strcmp(a, "--budget") == 0 || strcmp(a, "--mem-mb") == 0) {
            int mem = a[2] == 'm';
            long v = parse_count(i + 1 < argc ? argv[++i] : NULL, mem ? 1 : 1000, mem ? 65536 : 1000000000000L);
            if (v < 0) {
                fprintf(stderr, "cablab tui: %s needs a whole number (%s) (try `cablab tui --help`)\n", a,
                        mem ? "1 to 65536 MiB" : "1000 to 1e12 instructions");
                return EXIT_INPUT;
            }
            if (mem) opts->mem_cap = (size_t)v << 20;
            else opts->budget = v;
        } else if (a[0] == '-' || *path) {
            fprintf(stderr, "cablab tui: unexpected argument \"%s\" (try `cablab tui --help`)\n", a);
            return EXIT_INPUT;
        } else {
            *path = a;
        }
    }
    if (!*path) *path = run_default_scenario();
    return -1;
}

/* newterm, not initscr: initscr exits with status 1 ("diverged", status.h)
 * when the terminal is unknown.  tgetent asks first, because a newterm that
 * fails leaks its half-made screen.  Returns 0, or -1 when TERM is unusable. */
static int screen_start(void)
{
    const char *term = getenv("TERM");
    if (!term || tgetent(NULL, term) != 1 || !newterm(NULL, stdout, stdin)) return -1;
    cbreak();
    noecho();
    nonl();
    keypad(stdscr, TRUE);
    nodelay(stdscr, TRUE);
    set_escdelay(25);        /* Escape closes the help without a pause */
    curs_set(0);
    chart_init_colors();
    return 0;
}

int tui_main(int argc, char **argv)
{
    static Tui t;            /* large (the traces); one per process */
    const char *path;
    int ascii = 0;
    ScriptOpts opts;
    script_opts_default(&opts);
    int rc = parse_args(argc, argv, &path, &ascii, &opts);
    if (rc >= 0) return rc;
    setlocale(LC_ALL, "");
    if (strcmp(nl_langinfo(CODESET), "UTF-8") != 0) ascii = 1;
    char err[512];
    /* the scenario loads here, before the worker exists: until the screen
     * starts, the signals' default actions end a load that hangs */
    rc = session_open(&t.session, path, &opts, err, sizeof err);
    if (rc) {
        fprintf(stderr, "cablab tui: %s\n", err);
        return rc;
    }
    Watch *watch = watch_new();
    const char *why = !watch || session_watch(&t.session, watch) ? "out of memory"
                      : catch_signals() ? strerror(errno) : NULL;
    if (why) {
        fprintf(stderr, "cablab tui: %s\n", why);
        session_close(&t.session);
        watch_free(watch);
        return EXIT_INPUT;
    }
    t.factor_idx = FACTOR_DEFAULT;
    t.view.ascii = ascii;
    if (screen_start()) {
        const char *term = getenv("TERM");
        fprintf(stderr, "cablab tui: TERM=%s: not a terminal type this system knows (try TERM=xterm-256color)\n",
                term && *term ? term : "(unset)");
        session_close(&t.session);
        watch_free(watch);
        return EXIT_INPUT;
    }
    if (worker_start(&t.worker, &t.session, watch, 0, factors[t.factor_idx]) == 0) run(&t);
    else rc = EXIT_SCRIPT;   /* no thread: a limit of this machine */
    endwin();
    if (rc) fprintf(stderr, "cablab tui: cannot start the simulation thread\n");
    if (worker_stop(&t.worker, QUIT_WAIT_S)) {
        /* The worker is inside a script that does not return: joining it
         * would hang, and freeing the session would pull its memory from
         * under it.  Leaving it running is safe: the terminal is restored,
         * and the worker writes no file at this point (an export in
         * progress goes to a temporary file that is renamed only when
         * complete).  _exit, not exit: stdio's exit-time flush could wait
         * for a lock the worker holds. */
        _exit(rc);
    }
    view_free(&t.view);
    watch_free(watch);
    return rc;
}
