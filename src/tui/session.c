/*
 * session.c -- loading, reloading and live changes of one TUI run.
 *
 * The run pipeline (run.h) does the loading and the reload transaction;
 * this file keeps the screen's side in step with it: the traces, the road
 * label and speed the keys move, and the state the status line shows.
 */
#include "session.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "status.h"

/* Lua's print goes to the bottom line: stdout is the screen. */
static void catch_print(void *ud, const char *line)
{
    Session *s = ud;
    snprintf(s->printed, sizeof s->printed, "%s", line);
    s->printed_new = 1;
}

/* The live class and speed from the road as the scenario set it up. */
static void road_from_scenario(Session *s)
{
    const RoadCfg *rc = &run_scenario(s->run)->road;
    s->cls = rc->gq == 0 ? road_cfg_class(rc) : -1;
    s->speed = road_speed(sim_road(s->sim));
}

int session_open(Session *s, const char *path, const ScriptOpts *opts, char *err, size_t errlen)
{
    ScriptOpts o = *opts;
    memset(s, 0, sizeof *s);
    snprintf(s->path, sizeof s->path, "%s", path);
    o.print = catch_print;
    o.print_ud = s;
    int rc = run_open(&s->run, path, &o, NULL, 0, err, errlen);
    if (!rc && !run_sim(s->run)) {
        snprintf(err, errlen, "%s: a program, not a scenario (run it with `cablab run`)", path);
        rc = EXIT_INPUT;
    }
    if (rc) {
        session_close(s);
        return rc;
    }
    s->sim = run_sim(s->run);
    road_from_scenario(s);
    hist_reset(&s->hist, 0);
    return 0;
}

void session_close(Session *s)
{
    run_free(s->run);
    s->run = NULL;
    s->sim = NULL;
}

int session_step(Session *s)
{
    if (sim_step(s->sim)) {
        s->diverged = 1;
        return -1;
    }
    hist_add(&s->hist, s->sim, sim_time(s->sim));
    return 0;
}

int session_reload(Session *s)
{
    char err[sizeof s->message];
    RunReload what;
    RoadCfg before = run_scenario(s->run)->road;
    if (run_reload(s->run, &what, err, sizeof err)) {
        snprintf(s->message, sizeof s->message, "%s", err);
        s->reload_failed = 1;
        return -1;
    }
    const RoadCfg *now = &run_scenario(s->run)->road;
    /* the keys' road settings stay unless the file changed that setting */
    int cls_changed = now->cls != before.cls || now->gq != before.gq;
    int cls = s->cls;
    if (what == RUN_RELOAD_RESTARTED) {
        s->sim = run_sim(s->run);
        s->diverged = 0;
        hist_reset(&s->hist, 0);
    }
    road_from_scenario(s);
    if (what != RUN_RELOAD_RESTARTED && !cls_changed) s->cls = cls;
    s->reloaded = what;
    s->reload_failed = 0;
    s->message[0] = 0;
    s->reload_at = time(NULL);
    return 0;
}

int session_watch(Session *s, Watch *w)
{
    watch_clear(w);
    int rc = 0;
    for (int i = 0; i < run_nfiles(s->run); i++) rc |= watch_add(w, run_file(s->run, i));
    return rc;
}

int session_restart(Session *s)
{
    if (sim_restart(s->sim)) return -1;
    s->diverged = 0;
    hist_reset(&s->hist, 0);
    /* the restarted road is the scenario's: put the live settings back */
    const RoadCfg *rc = &run_scenario(s->run)->road;
    if (s->speed != rc->speed) road_set_speed(sim_road(s->sim), s->speed);
    if (s->cls >= 0 && (s->cls != rc->cls || !road_kind_of(rc)->random))
        road_set_gq(sim_road(s->sim), road_class_gq(s->cls));
    return 0;
}

int session_set_class(Session *s, int cls)
{
    if (cls < 0 || cls >= ROAD_NCLASS || road_set_gq(sim_road(s->sim), road_class_gq(cls))) return -1;
    s->cls = cls;
    sim_metrics_restart(s->sim);
    return 0;
}

int session_set_speed(Session *s, double u)
{
    u = fmax(SESSION_SPEED_MIN, fmin(SESSION_SPEED_MAX, u));
    if (u == s->speed) return 0;
    if (road_set_speed(sim_road(s->sim), u)) return -1;
    s->speed = u;
    sim_metrics_restart(s->sim);
    return 0;
}

int session_bump(Session *s, int side)
{
    const RoadCfg *rc = &run_scenario(s->run)->road;
    if (road_add_bump(sim_road(s->sim), rc->height, rc->length, side, 0)) return -1;
    sim_metrics_restart(s->sim);
    return 0;
}

const char *session_road_label(const Session *s, char *buf, size_t len)
{
    double gq = road_gq(sim_road(s->sim));
    if (s->cls >= 0) snprintf(buf, len, "%c", 'A' + s->cls);
    else if (gq == 0) snprintf(buf, len, "%s", road_kind_of(&run_scenario(s->run)->road)->name);
    else snprintf(buf, len, "Gq %.3g", gq);
    return buf;
}
