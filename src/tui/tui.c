/*
 * tui.c -- options, the terminal, and the loop that steps, draws and reads keys.
 *
 * One thread does everything, in this order each time round:
 *   1. step the simulation for the wall time since the last round times
 *      the speed factor (at most WORK_CAP_S of work, so keys stay
 *      responsive when the machine cannot keep up: the backlog is dropped
 *      and the status line shows the speed reached);
 *   2. reload the scenario once its files have been quiet for DEBOUNCE_S;
 *   3. draw a frame when one is due (at most FPS_MAX a second, and only
 *      when something changed);
 *   4. sleep in poll(2) on the keyboard and the file watch until the next
 *      frame is due.
 * So stepping is decoupled from drawing: at x10 one round steps about
 * 333 ms of simulated time and draws once.
 */
#include "tui.h"

#include <curses.h>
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
#include "view.h"
#include "watch.h"

/* Frames a second: smooth to the eye, a small share of the CPU. */
#define FPS_MAX 30.0
/* The longest one round may step before it reads keys and draws again. */
#define WORK_CAP_S 0.05
/* Editors save in several writes; a save is over when the files have been
 * quiet this long (well inside the half second a reload may take). */
#define DEBOUNCE_S 0.1
/* A note on the bottom line stays this long. */
#define NOTE_S 5.0
/* Steps between looks at the clock while stepping. */
#define CLOCK_EVERY 64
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
    Session session;
    View view;
    Watch *watch;
    int factor_idx;
    double debt;             /* simulated seconds owed to the wall clock */
    double reload_due;       /* when to reload, 0 for no change pending */
    int diverged;
    int dirty;               /* redraw at the next frame */
    int quit;
    /* rate measurement */
    double rate_since, rate_sim0;
    int rate_frames;
} Tui;

static volatile sig_atomic_t got_signal;

static void on_signal(int sig)
{
    (void)sig;
    got_signal = 1;
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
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
            TUI_DEFAULT_SCENARIO);
    for (int i = 0; view_keys[i][0]; i++) fprintf(f, "  %-7s %s\n", view_keys[i][0], view_keys[i][1]);
}

static void note(Tui *t, const char *msg)
{
    snprintf(t->view.note, sizeof t->view.note, "%s", msg);
    t->view.note_until = now_s() + NOTE_S;
}

/* Steps for wall_dt of wall time at the current factor. */
static void advance(Tui *t, double wall_dt)
{
    Session *s = &t->session;
    double dt = s->scn.dt, factor = factors[t->factor_idx];
    double start = now_s();
    if (factor > 0) t->debt += wall_dt * factor;
    for (long k = 0;; k++) {
        if (factor > 0 && t->debt < dt) break;
        if (k % CLOCK_EVERY == 0 && k && now_s() - start > (factor > 0 ? WORK_CAP_S : 1 / FPS_MAX)) {
            t->debt = 0;     /* cannot keep up: drop the backlog, stay responsive */
            break;
        }
        if (session_step(s)) {
            t->diverged = 1;
            note(t, sim_error(s->sim));
            break;
        }
        t->debt -= dt;
        t->dirty = 1;
    }
}

static void restart(Tui *t)
{
    if (session_restart(&t->session)) {
        note(t, sim_error(t->session.sim));
        return;
    }
    t->diverged = 0;
    t->debt = 0;
    t->rate_sim0 = 0;
}

/* The class next to the road's roughness, for c and C on a road that was
 * given by G_q or is a bump road. */
static int class_step(const Session *s, int dir)
{
    if (s->cls >= 0) return s->cls + dir;
    double gq = road_gq(sim_road(s->sim));
    if (gq <= 0) return dir > 0 ? 0 : -1;
    /* classes are a factor 4 apart, A at 16e-6 */
    int near = (int)lround(log(gq / road_class_gq(0)) / log(4));
    return near + dir;
}

static void key(Tui *t, int ch)
{
    Session *s = &t->session;
    char msg[256];
    switch (ch) {
    case ' ': t->view.paused = !t->view.paused; break;
    case '+': case '=':
        if (t->factor_idx < NFACTORS - 1) t->factor_idx++;
        break;
    case '-': case '_':
        if (t->factor_idx > 0) t->factor_idx--;
        break;
    case 'c': session_set_class(s, class_step(s, 1)); break;
    case 'C': session_set_class(s, class_step(s, -1)); break;
    case ']': session_set_speed(s, floor(s->speed) + 1); break;
    case '[': session_set_speed(s, ceil(s->speed) - 1); break;
    case 'b': session_bump(s, ROAD_SIDE_BOTH); break;
    case 'B': session_bump(s, ROAD_SIDE_LEFT); break;
    case 'r': restart(t); break;
    case 'e':
        session_export(s, msg, sizeof msg);
        note(t, msg);
        break;
    case 'y': {
        int lock = !t->view.scale[0].locked;
        for (int a = 0; a < METRICS_NAXES; a++) t->view.scale[a].locked = lock;
        break;
    }
    case '?': t->view.help = !t->view.help; break;
    case 27: t->view.help = 0; break;        /* Escape */
    case 'q': case 'Q': t->quit = 1; break;
    default:
        if (ch >= '1' && ch <= '9' && ch - '1' < sim_nlanes(s->sim)) {
            Lane *lane = sim_lane(s->sim, ch - '1');
            lane->enabled = !lane->enabled;
        }
        break;                               /* KEY_RESIZE and the rest: just redraw */
    }
    t->dirty = 1;
}

static void reload(Tui *t)
{
    Session *s = &t->session;
    t->reload_due = 0;
    session_reload(s);
    /* watch what this load read, whether or not it succeeded: a file that
     * an error came from must be watched so that fixing it recovers */
    session_watch(s, t->watch);
    t->dirty = 1;
}

static void measure(Tui *t, double now)
{
    t->rate_frames++;
    double span = now - t->rate_since;
    if (span < RATE_WINDOW_S) return;
    double sim_t = sim_time(t->session.sim);
    t->view.fps = t->rate_frames / span;
    t->view.achieved = sim_t >= t->rate_sim0 ? (sim_t - t->rate_sim0) / span : 0;
    t->rate_frames = 0;
    t->rate_since = now;
    t->rate_sim0 = sim_t;
}

/* Waits for a key, a file change or the next frame. */
static void wait_events(Tui *t, double next_frame)
{
    struct pollfd fds[2] = { { .fd = 0, .events = POLLIN }, { .fd = watch_fd(t->watch), .events = POLLIN } };
    int nfds = fds[1].fd >= 0 ? 2 : 1;
    double until = next_frame;
    if (t->reload_due > 0 && t->reload_due < until) until = t->reload_due;
    int timeout = (int)ceil(fmax(0, until - now_s()) * 1e3);
    int wt = watch_timeout_ms(t->watch);
    if (wt >= 0 && wt < timeout) timeout = wt;
    poll(fds, (nfds_t)nfds, timeout);     /* EINTR (a resize, a signal) is just a wake-up */
    int ch;
    while ((ch = getch()) != ERR) key(t, ch);
    if (watch_check(t->watch)) t->reload_due = now_s() + DEBOUNCE_S;
}

static void run(Tui *t)
{
    double last = now_s(), last_frame = last, next_frame = last;
    t->rate_since = last;
    t->dirty = 1;
    while (!t->quit && !got_signal) {
        double now = now_s();
        if (!t->view.paused && !t->diverged) advance(t, now - last);
        last = now;
        if (t->reload_due > 0 && now >= t->reload_due) reload(t);
        if (t->session.printed_new) {
            char msg[sizeof t->view.note];
            snprintf(msg, sizeof msg, "print: %.240s", t->session.printed);
            note(t, msg);
            t->session.printed_new = 0;
            t->dirty = 1;
        }
        if (now >= next_frame && (t->dirty || now - last_frame >= IDLE_REDRAW_S)) {
            t->view.factor = factors[t->factor_idx];
            view_draw(&t->view, &t->session, now - last_frame, now);
            measure(t, now);
            last_frame = now;
            next_frame = now + 1 / FPS_MAX;
            t->dirty = 0;
        }
        int busy = t->dirty || (!t->view.paused && !t->diverged);
        wait_events(t, busy ? next_frame : last_frame + IDLE_REDRAW_S);
    }
}

/* The default scenario here, else in the tree the program was built from. */
static const char *default_scenario(void)
{
    static char path[1100];
    ScriptOpts o;
    script_opts_default(&o);
    if (access(TUI_DEFAULT_SCENARIO, R_OK) == 0 || !o.data_dir) return TUI_DEFAULT_SCENARIO;
    snprintf(path, sizeof path, "%s/%s", o.data_dir, TUI_DEFAULT_SCENARIO);
    return path;
}

/* A whole number within [lo, hi] from text, or -1. */
static long parse_count(const char *text, long lo, long hi)
{
    char *end;
    long v = text ? strtol(text, &end, 10) : -1;
    return text && *text && !*end && v >= lo && v <= hi ? v : -1;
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
                        mem ? "1 to 65536 MiB" : "at least 1000 instructions");
                return 2;
            }
            if (mem) opts->mem_cap = (size_t)v << 20;
            else opts->budget = v;
        } else if (a[0] == '-' || *path) {
            fprintf(stderr, "cablab tui: unexpected argument \"%s\" (try `cablab tui --help`)\n", a);
            return 2;
        } else {
            *path = a;
        }
    }
    if (!*path) *path = default_scenario();
    return -1;
}

/* newterm, not initscr: initscr exits with status 1 ("diverged", SPEC 8)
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
    rc = session_open(&t.session, path, &opts, err, sizeof err);
    if (rc) {
        fprintf(stderr, "cablab tui: %s\n", err);
        return rc;
    }
    t.watch = watch_new();
    if (!t.watch || session_watch(&t.session, t.watch)) {
        fprintf(stderr, "cablab tui: out of memory\n");
        rc = 2;
        goto out;
    }
    t.factor_idx = FACTOR_DEFAULT;
    t.view.ascii = ascii;
    struct sigaction sa = { .sa_handler = on_signal };
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    sigaction(SIGHUP, &sa, NULL);
    if (screen_start()) {
        const char *term = getenv("TERM");
        fprintf(stderr, "cablab tui: TERM=%s: not a terminal type this system knows (try TERM=xterm-256color)\n",
                term && *term ? term : "(unset)");
        rc = 2;
        goto out;
    }
    run(&t);
    endwin();
out:
    view_free(&t.view);
    watch_free(t.watch);
    session_close(&t.session);
    return rc;
}
