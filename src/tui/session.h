/*
 * session.h -- what the TUI runs: a scenario file, its simulation, the
 * recent traces, the live road settings and the state of hot reload.
 *
 * It lives in the TUI's simulation child (worker.h).  The scenario runs
 * through the run pipeline (run.h), whose reload is a
 * transaction: a version that does not load changes nothing, and one that
 * changes nothing keeps every lane as it was.  The session adds what only
 * the screen needs: the traces, the live road settings of the keys, and
 * the reload state for the status line.
 */
#ifndef CABLAB_SESSION_H
#define CABLAB_SESSION_H

#include <stddef.h>
#include <time.h>

#include "hist.h"
#include "run.h"
#include "watch.h"

/* A vehicle speed range the keys move in: walking pace to motorway. */
#define SESSION_SPEED_MIN 1.0
#define SESSION_SPEED_MAX 40.0

typedef struct Session {
    char path[1024];         /* the scenario file */
    Run *run;                /* run_scenario(run) is the last version that loaded */
    Sim *sim;                /* run_sim(run), which a restarting reload replaces */
    Hist hist;
    int cls;                 /* ISO class shown and moved by the keys, -1: the scenario's own G_q */
    double speed;            /* vehicle speed now [m/s] */
    int reload_failed;       /* 1 while the file on disk does not load */
    int diverged;            /* 1 from a divergence until a restart: the run stands still */
    time_t reload_at;        /* last successful reload, 0 for none yet */
    RunReload reloaded;      /* what it changed */
    char message[512];       /* the reload error ("file:line: ...") */
    char printed[256];       /* the last line a script printed (stdout is the screen) */
    int printed_new;         /* 1 until the screen has shown it */
} Session;

/* Loads path and builds its simulation.  Returns 0, or the exit status
 * (status.h: 2 bad input, 3 script error) with a message in err. */
int session_open(Session *s, const char *path, const ScriptOpts *opts, char *err, size_t errlen);
void session_close(Session *s);

/* One simulation step, recorded in the history.  -1 when the simulation
 * diverged (sim_error(s->sim) says how). */
int session_step(Session *s);

/* Loads the file again (run_reload).  Returns 0, or -1 with s->message
 * set and the old version still running as it was. */
int session_reload(Session *s);

/* Watches the scenario and every file its last load read. */
int session_watch(Session *s, Watch *w);

/* The road from its seed, every truck at equilibrium, metrics and traces
 * cleared; the live class and speed stay.  -1 on failure. */
int session_restart(Session *s);

/* Live road changes.  Each returns 0, or -1 when the road refused it.
 * A change restarts every lane's metrics, as a reload that changes
 * something does: a figure never mixes two roads. */
int session_set_class(Session *s, int cls);
int session_set_speed(Session *s, double u);
int session_bump(Session *s, int side);

/* "A", "B", ... or "bump" or "Gq 2e-05", for the status line. */
const char *session_road_label(const Session *s, char *buf, size_t len);

#endif
