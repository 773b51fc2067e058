/*
 * tui.c -- options, the terminal, and the screen's loop: keys, signals,
 * the file watch and frames.
 *
 * The simulation runs in a child process (worker.h, child.h), so whatever a
 * script does, this process goes on reading keys, handling signals and
 * drawing; it never waits for the child.  Each time round it
 *   1. supervises the child (child_poll): one past its limits is killed,
 *      one that ended is noted with how (and replayed, below); drains
 *      the children's stderr;
 *   2. reloads, once the watched files have been quiet for DEBOUNCE_S: a
 *      command to a live child, a fresh child in place of a dead or stuck
 *      one;
 *   3. draws a frame when one is due (at most FPS_MAX a second, and only
 *      when something changed) from the latest snapshot; while the child
 *      is gone, or busy with one thing for STUCK_S, the status line says
 *      so over the last snapshot;
 *   4. sleeps in poll(2) on the keyboard, the signal pipe, the file watch
 *      and the child's end until the next frame is due.
 * Keys that change the simulation are sent to the child; pause and the
 * speed factor are kept here (the screen shows them at once) and passed
 * on; r starts a fresh child when the one there is dead or stuck.
 *
 * A child killed inside a controller's step is replaced at once by one
 * that replays its journal (worker.h) with that controller failing at
 * the time of that step, as `cablab run` tries again (run_contained): the
 * other lanes go on as if nothing happened, that one runs passive from
 * there.  Once per controller, so a plugin that kills every fresh child
 * ends as any other death.  r and a save clear those dooms: they start a
 * fresh child from t = 0 (the plugin may have been fixed).  What the
 * children write to stderr is kept (errlog.h): the newest line goes on the
 * status line when one dies, all of it to the real stderr once the
 * terminal is restored.  q,
 * SIGINT, SIGTERM and SIGHUP, and the terminal going away (hang-up or end
 * of input), end the loop.
 */
#include "tui.h"

#include <curses.h>
#include <errno.h>
#include <fcntl.h>
#include <float.h>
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

#include "child.h"
#include "errlog.h"
#include "export.h"
#include "run.h"
#include "script.h"
#include "status.h"
#include "view.h"
#include "watch.h"

/* Frames a second: smooth to the eye, a small share of the CPU. */
#define FPS_MAX 30.0
/* A child busy this long with one batch, reload or command is stuck in a
 * script, and the status line says so. */
#define STUCK_S 0.5
/* After q or a signal, how long the child gets to close the session
 * (trusted finalizers run then) before it is killed. */
#define QUIT_WAIT_S 0.3
/* Editors save in several writes; a save is over when the files have been
 * quiet this long (well inside the half second a reload may take). */
#define DEBOUNCE_S 0.1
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
    const char *path;        /* the scenario file */
    ScriptOpts opts;
    Child child;
    ErrLog errlog;           /* the children's stderr */
    char words[256];         /* the newest line a child that died wrote there, escaped */
    Watch *watch;
    /* the controllers that killed a child, failing in its successors, and
     * the journal of the last one that died in one's step */
    ScriptDoom doom[SIM_MAX_LANES];
    int ndoom;
    WorkerJournal journal;
    double replay_to;        /* > 0 while a fresh child replays to there [s] */
    Snap snaps[2];           /* the one shown and the one read into */
    Snap *snap;              /* the one shown: the latest read whole */
    View view;
    int factor_idx;
    int dirty;               /* redraw at the next frame */
    int alerted;             /* the last frame had an alert (it may change every frame) */
    int quit;
    int empty_reads;         /* rounds in a row the keyboard was readable but gave no key */
    double last_frame;       /* when the last frame was drawn */
    double reload_due;       /* when to reload, 0 for no change pending */
    unsigned note_gen, print_gen;   /* of the child's note and print line last shown */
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
    /* the child may die with commands on their way: a write to its pipe
     * then fails (EPIPE) instead of ending the screen */
    signal(SIGPIPE, SIG_IGN);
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

static void send_run(Tui *t) { child_send(&t->child, WORKER_RUN, t->view.paused, factors[t->factor_idx]); }

static void note(Tui *t, const char *msg, double now)
{
    snprintf(t->view.note, sizeof t->view.note, "%s", msg);
    t->view.note_until = now + NOTE_S;
}

/* The child's task when it has been at it for STUCK_S, else WORKER_IDLE. */
static WorkerTask stuck(const Tui *t, double now, int *lane, double *for_s)
{
    double since;
    WorkerTask task = child_task(&t->child, lane, &since);
    *for_s = now - since;
    return *for_s >= STUCK_S ? task : WORKER_IDLE;
}

/* Starts a child from *ws with the dooms, its stderr into the log. */
static int start_child(Tui *t, WorkerStart *ws)
{
    ws->err_fd = errlog_fd(&t->errlog);
    ws->opts.doom = t->ndoom ? t->doom : NULL;
    ws->opts.ndoom = t->ndoom;
    errlog_mark(&t->errlog);
    t->note_gen = t->print_gen = 0;
    return child_start(&t->child, ws);
}

/* Starts *ws in place of the child there (killed at once if it still
 * runs), or says why it could not. */
static void restart_child(Tui *t, WorkerStart *ws, double now)
{
    child_stop(&t->child, 0);
    if (start_child(t, ws)) {
        char msg[sizeof t->view.note];
        snprintf(msg, sizeof msg, "cannot start the simulation: %s", strerror(errno));
        note(t, msg, now);
        t->replay_to = 0;
    }
}

/* A fresh child from t = 0, without dooms: the file as it is on disk, the
 * road the keys had set. */
static void fresh_child(Tui *t, double now)
{
    WorkerStart ws = { .path = t->path, .opts = t->opts, .paused = t->view.paused,
                       .factor = factors[t->factor_idx], .keep_road = 1, .cls = t->snap->cls,
                       .speed = t->snap->speed };
    t->ndoom = 0;
    t->replay_to = 0;
    restart_child(t, &ws, now);
}

/* The child has died.  Inside a controller's step, and that controller is
 * not failing already: a fresh child replays the run to there with it
 * failing from then on. */
static void replay_without(Tui *t, double now)
{
    const ContainEnd *e = &t->child.proc.end;
    if (!e->killed || e->lane < 0 || !*e->ctrl || t->ndoom == SIM_MAX_LANES) return;
    for (int i = 0; i < t->ndoom; i++)
        if (strcmp(t->doom[i].ctrl, e->ctrl) == 0) return;    /* it killed its replay too */
    if (child_journal(&t->child, &t->journal)) return;
    char msg[600];
    ScriptDoom *d = &t->doom[t->ndoom++];
    contain_message(e, msg, sizeof msg);
    snprintf(d->ctrl, sizeof d->ctrl, "%s", e->ctrl);
    d->t = e->t;
    snprintf(d->msg, sizeof d->msg, "%.340s (its process was ended)", msg);
    WorkerStart ws = { .path = t->path, .opts = t->opts, .paused = t->view.paused,
                       .factor = factors[t->factor_idx], .keep_road = 1, .cls = t->journal.cls,
                       .speed = t->journal.speed, .replay = &t->journal, .replay_to = e->t };
    t->replay_to = fmax(e->t, DBL_MIN);       /* a doom in a reset is at t = -1: the replay is still on */
    restart_child(t, &ws, now);
}

/* One round of supervision: a child that has just died is noted with its
 * last words on stderr, and replayed without its killer if it has one. */
static void supervise(Tui *t, double now)
{
    errlog_drain(&t->errlog);
    if (!child_poll(&t->child, t->snap->t)) return;
    errlog_drain(&t->errlog);
    errlog_last(&t->errlog, t->words, sizeof t->words);
    t->replay_to = 0;
    replay_without(t, now);
    t->dirty = 1;
}

static void key(Tui *t, int ch, double now)
{
    Child *c = &t->child;
    int lane;
    double for_s;
    switch (ch) {
    case ' ':
        t->view.paused = !t->view.paused;
        send_run(t);
        break;
    case '+': case '=':
        if (t->factor_idx < NFACTORS - 1) t->factor_idx++;
        send_run(t);
        break;
    case '-': case '_':
        if (t->factor_idx > 0) t->factor_idx--;
        send_run(t);
        break;
    case 'c': child_send(c, WORKER_CLASS_UP, 0, 0); break;
    case 'C': child_send(c, WORKER_CLASS_DOWN, 0, 0); break;
    case ']': child_send(c, WORKER_SPEED_UP, 0, 0); break;
    case '[': child_send(c, WORKER_SPEED_DOWN, 0, 0); break;
    case 'b': child_send(c, WORKER_BUMP_BOTH, 0, 0); break;
    case 'B': child_send(c, WORKER_BUMP_LEFT, 0, 0); break;
    case 'r':
        if (c->live && !t->ndoom && stuck(t, now, &lane, &for_s) == WORKER_IDLE) child_send(c, WORKER_RESTART, 0, 0);
        else fresh_child(t, now);
        break;
    case 'e': {
        char msg[sizeof t->view.note];
        export_traces(t->snap, msg, sizeof msg);
        note(t, msg, now);
        break;
    }
    case 'y': {
        int lock = !t->view.scale[0].locked;
        for (int a = 0; a < METRICS_NAXES; a++) t->view.scale[a].locked = lock;
        break;
    }
    case '?': t->view.help = !t->view.help; break;
    case 27: t->view.help = 0; break;        /* Escape */
    case 'q': case 'Q': t->quit = 1; break;
    default:
        if (ch >= '1' && ch <= '9') child_send(c, WORKER_TOGGLE_LANE, ch - '1', 0);
        break;                               /* KEY_RESIZE and the rest: just redraw */
    }
    t->dirty = 1;
}

/* Takes the child's latest snapshot and what it had to say.  1 when
 * there is a new one. */
static int take_snapshot(Tui *t, double now)
{
    Snap *next = t->snap == &t->snaps[0] ? &t->snaps[1] : &t->snaps[0];
    if (child_snap(&t->child, next) || next->gen == t->snap->gen) return 0;
    t->snap = next;
    if (next->gen && !next->replaying) t->replay_to = 0;   /* gen 0: the new child has published nothing yet */
    char msg[sizeof t->view.note];
    if (next->note_gen != t->note_gen) note(t, next->note, now);
    if (next->print_gen != t->print_gen) {
        snprintf(msg, sizeof msg, "print: %.240s", next->printed);
        note(t, msg, now);
    }
    t->note_gen = next->note_gen;
    t->print_gen = next->print_gen;
    return 1;
}

/* The fps and the simulated speed reached. */
static void measure(Tui *t, double now)
{
    t->rate_frames++;
    double span = now - t->rate_since, sim_t = t->snap->stepped;
    if (sim_t < t->rate_sim0) t->rate_sim0 = 0;     /* a fresh child counts from 0 */
    if (span < RATE_WINDOW_S) return;
    t->view.fps = t->rate_frames / span;
    t->view.achieved = (sim_t - t->rate_sim0) / span;
    t->rate_frames = 0;
    t->rate_since = now;
    t->rate_sim0 = sim_t;
}

/* The status line's alert, if any: the child is gone, or stuck in one
 * thing ("simulation not responding: lane 2 hang, step, for 3.1 s"), or
 * replaying its predecessor's run. */
static void set_alert(Tui *t, double now)
{
    static const char *const what[] = {
        [WORKER_IDLE] = "", [WORKER_LOADING] = "loading", [WORKER_STEPPING] = "step",
        [WORKER_RELOADING] = "reload", [WORKER_RESTARTING] = "restart", [WORKER_CLOSING] = "closing",
    };
    View *v = &t->view;
    const Snap *s = t->snap;
    int lane;
    double for_s;
    WorkerTask task = stuck(t, now, &lane, &for_s);
    v->alert[0] = 0;
    v->alert_keys = NULL;
    if (!t->child.live) {
        snprintf(v->alert, sizeof v->alert, "%.380s%s%.200s; r starts a fresh one", t->child.death, *t->words ? "; stderr: " : "",
                 t->words);
        v->alert_keys = "r restart  ? help  q quit  (the other keys need a running simulation)";
    } else if (task != WORKER_IDLE) {
        char who[96] = "";
        if (lane >= 0 && lane < s->nlanes) snprintf(who, sizeof who, "lane %d %s, ", lane + 1, s->lane[lane].name);
        else if (lane >= 0) snprintf(who, sizeof who, "lane %d, ", lane + 1);
        snprintf(v->alert, sizeof v->alert, "simulation not responding: %s%s, for %.1f s", who, what[task], for_s);
        v->alert_keys = "q quit  r kill it and start afresh  (the other keys wait for the simulation)";
    } else if (t->replay_to > 0) {
        const ScriptDoom *d = &t->doom[t->ndoom - 1];
        snprintf(v->alert, sizeof v->alert, "replaying to t=%.2f s with %s passive from there: %s", fmax(d->t, 0),
                 d->ctrl, d->msg);
    }
}

static void frame(Tui *t, double now)
{
    t->view.factor = factors[t->factor_idx];
    set_alert(t, now);
    view_draw(&t->view, t->snap, now - t->last_frame, now);
    measure(t, now);
    refresh();
    t->last_frame = now;
    t->alerted = t->view.alert[0] != 0;
    t->dirty = 0;
}

/* Reloads once the files have been quiet for DEBOUNCE_S: the child does
 * it, keeping what did not change; a child that is gone or stuck is
 * replaced by a fresh one, which loads the file as it is now. */
static void watch_files(Tui *t, double now)
{
    int lane;
    double for_s;
    child_watch(&t->child, t->watch, t->path);
    if (watch_check(t->watch)) t->reload_due = now + DEBOUNCE_S;
    if (t->reload_due <= 0 || now < t->reload_due) return;
    t->reload_due = 0;
    if (t->child.live && !t->ndoom && stuck(t, now, &lane, &for_s) == WORKER_IDLE)
        child_send(&t->child, WORKER_RELOAD, 0, 0);
    else fresh_child(t, now);
    t->dirty = 1;
}

/* Waits for a key, a signal or the next frame.  Notices the terminal
 * going away, which would otherwise make poll return at once for ever: a
 * hang-up, or input that is readable yet gives no key (end of file or a
 * read error, which getch reports as no key) several rounds in a row. */
static void wait_input(Tui *t, double until)
{
    struct pollfd fds[4] = { { .fd = 0, .events = POLLIN }, { .fd = signal_pipe[0], .events = POLLIN },
                             { .fd = watch_fd(t->watch), .events = POLLIN },
                             { .fd = child_fd(&t->child), .events = POLLIN } };
    if (t->reload_due > 0 && t->reload_due < until) until = t->reload_due;
    int timeout = (int)ceil(fmax(0, until - worker_now()) * 1e3);
    int wt = watch_timeout_ms(t->watch);
    if (wt >= 0 && wt < timeout) timeout = wt;
    int n = poll(fds, 4, timeout);     /* EINTR (a resize) is just a wake-up; fd -1 is skipped */
    char buf[16];
    while (read(signal_pipe[0], buf, sizeof buf) > 0) continue;
    if (n > 0 && (fds[0].revents & (POLLHUP | POLLERR | POLLNVAL))) {
        t->quit = 1;
        return;
    }
    int ch, keys = 0;
    for (; (ch = getch()) != ERR; keys++) key(t, ch, worker_now());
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
        supervise(t, now);
        watch_files(t, now);
        if (now >= next_frame) {
            if (take_snapshot(t, now)) t->dirty = 1;
            if (t->dirty || t->alerted || now - t->last_frame >= IDLE_REDRAW_S) frame(t, now);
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
    static Tui t;            /* large (the snapshots); one per process */
    int ascii = 0;
    script_opts_default(&t.opts);
    int rc = parse_args(argc, argv, &t.path, &ascii, &t.opts);
    if (rc >= 0) return rc;
    setlocale(LC_ALL, "");
    if (strcmp(nl_langinfo(CODESET), "UTF-8") != 0) ascii = 1;
    t.factor_idx = FACTOR_DEFAULT;
    t.view.ascii = ascii;
    t.view.path = t.path;
    t.snap = &t.snaps[0];
    char err[600];
    /* the first load, before the screen starts: its error goes to stderr,
     * and until then the signals' default actions end a load that hangs
     * (the child dies with this process) */
    WorkerStart ws = { .path = t.path, .opts = t.opts, .factor = factors[t.factor_idx] };
    t.watch = watch_new();
    errlog_open(&t.errlog);      /* without a pipe the children's stderr is /dev/null, as it was */
    if (!t.watch || start_child(&t, &ws)) {
        fprintf(stderr, "cablab tui: cannot start the simulation: %s\n", strerror(t.watch ? errno : ENOMEM));
        errlog_close(&t.errlog);
        watch_free(t.watch);
        return EXIT_SCRIPT;
    }
    rc = child_wait_loaded(&t.child, err, sizeof err);
    const char *why = rc ? err : catch_signals() ? strerror(errno) : NULL;
    if (!why && screen_start()) {
        const char *term = getenv("TERM");
        snprintf(err, sizeof err, "TERM=%s: not a terminal type this system knows (try TERM=xterm-256color)",
                 term && *term ? term : "(unset)");
        why = err;
    }
    if (why) {
        fprintf(stderr, "cablab tui: %s\n", why);
        child_stop(&t.child, 0);
        rc = rc ? rc : EXIT_INPUT;
    } else {
        take_snapshot(&t, worker_now());
        child_watch(&t.child, t.watch, t.path);
        run(&t);
        endwin();
        child_stop(&t.child, QUIT_WAIT_S);
        rc = EXIT_OK;
    }
    /* the terminal is the user's again: what the children said, marked as theirs */
    errlog_drain(&t.errlog);
    errlog_dump(&t.errlog, stderr, "cablab tui: simulation child: ");
    errlog_close(&t.errlog);
    view_free(&t.view);
    watch_free(t.watch);
    return rc;
}
