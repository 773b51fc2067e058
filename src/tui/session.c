/*
 * session.c -- loading, reloading and live changes of one TUI run.
 *
 * load_scenario() and load_ctrls() are the one place that turns the file
 * into a scenario and a controller per listed name, in a fresh Script;
 * everything else works on their Loaded result.
 */
#include "session.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "afile.h"
#include "script.h"

typedef struct Loaded {
    Script *script;          /* the fresh Lua state the load ran in */
    Scenario scn;
    int nctrl;
    Ctrl *ctrl[SIM_MAX_LANES];
} Loaded;

/* Drops what a load made that nobody took over.  The Script goes at once:
 * controllers handed to the sim keep their Lua state alive on their own. */
static void loaded_free(Loaded *ld)
{
    for (int i = 0; i < ld->nctrl; i++) ctrl_free(ld->ctrl[i]);
    ld->nctrl = 0;
    script_free(ld->script);
    ld->script = NULL;
}

/* Reads the scenario into a fresh Script.  Returns 0, 2 or 3 (SPEC 8).
 * The controllers are made once the truck exists (load_ctrls), since they
 * are designed for it. */
static void catch_print(void *ud, const char *line)
{
    Session *s = ud;
    snprintf(s->printed, sizeof s->printed, "%s", line);
    s->printed_new = 1;
}

static int load_scenario(Session *s, Loaded *ld, char *err, size_t errlen)
{
    ScriptOpts o = s->opts;
    memset(ld, 0, sizeof *ld);
    o.print = catch_print;
    o.print_ud = s;
    ld->script = script_new(&o, err, errlen);
    if (!ld->script) return 3;
    int rc = script_load_scenario(ld->script, s->path, &ld->scn, err, errlen);
    if (!rc && script_is_program(ld->script)) {
        snprintf(err, errlen, "%s: a program, not a scenario (run it with `cablab run`)", s->path);
        rc = 2;
    }
    return rc;
}

static int load_ctrls(Loaded *ld, const Model *m, char *err, size_t errlen)
{
    for (int i = 0; i < ld->scn.ncontrollers; i++) {
        ld->ctrl[i] = script_make_ctrl(ld->script, &ld->scn, m, ld->scn.controllers[i], err, errlen);
        if (!ld->ctrl[i]) return script_status(ld->script);
        ld->nctrl = i + 1;
    }
    return 0;
}

int session_open(Session *s, const char *path, const ScriptOpts *opts, char *err, size_t errlen)
{
    Loaded ld;
    memset(s, 0, sizeof *s);
    snprintf(s->path, sizeof s->path, "%s", path);
    s->opts = *opts;
    int rc = load_scenario(s, &ld, err, errlen);
    if (!rc && !(s->sim = sim_new(&ld.scn, err, errlen))) rc = 2;
    if (!rc) rc = load_ctrls(&ld, sim_model(s->sim), err, errlen);
    if (rc) {
        loaded_free(&ld);
        session_close(s);
        return rc;
    }
    for (int i = 0; i < ld.nctrl; i++) sim_add_lane(s->sim, ld.ctrl[i]);
    ld.nctrl = 0;
    s->script = ld.script;
    s->scn = ld.scn;
    s->cls = ld.scn.road.kind == ROAD_ISO8608 && ld.scn.road.gq == 0 ? ld.scn.road.cls : -1;
    s->speed = ld.scn.road.speed;
    hist_reset(&s->hist, 0);
    return 0;
}

void session_close(Session *s)
{
    sim_free(s->sim);
    s->sim = NULL;
    script_free(s->script);
    script_free(s->failed);
    s->script = s->failed = NULL;
}

int session_step(Session *s)
{
    if (sim_step(s->sim)) return -1;
    hist_add(&s->hist, s->sim, sim_time(s->sim));
    return 0;
}

static int find_lane(Sim *sim, const char *name)
{
    for (int l = 0; l < sim_nlanes(sim); l++)
        if (strcmp(sim_lane(sim, l)->ctrl->name, name) == 0) return l;
    return -1;
}

/* Hands the loaded controllers to the lanes of the same name; new names
 * get new lanes.  A lane whose name is no longer listed is switched off
 * (its controller, and the Lua state behind it, lives on with the lane). */
static void take_ctrls(Session *s, Loaded *ld)
{
    Sim *sim = s->sim;
    int listed[SIM_MAX_LANES] = { 0 };
    for (int i = 0; i < ld->nctrl; i++) {
        int l = find_lane(sim, ld->ctrl[i]->name);
        if (l >= 0) sim_replace_ctrl(sim, l, ld->ctrl[i]);
        else if ((l = sim_add_lane(sim, ld->ctrl[i])) < 0) ctrl_free(ld->ctrl[i]);   /* no room */
        if (l >= 0) listed[l] = 1;
        ld->ctrl[i] = NULL;
    }
    ld->nctrl = 0;
    for (int l = 0; l < sim_nlanes(sim); l++)
        if (!listed[l]) sim_lane(sim, l)->enabled = 0;
}

/* A roughness given in the file: a class, or G_q(n0) itself. */
static void apply_roughness(Session *s, const RoadCfg *rc)
{
    if (rc->gq <= 0) session_set_class(s, rc->cls);
    else if (road_set_gq(sim_road(s->sim), rc->gq) == 0) s->cls = -1;
}

int session_reload(Session *s)
{
    Loaded ld;
    char err[sizeof s->message];
    int rc = load_scenario(s, &ld, err, sizeof err);
    if (!rc && sim_update(s->sim, &ld.scn, err, sizeof err)) rc = 2;
    if (!rc) rc = load_ctrls(&ld, sim_model(s->sim), err, sizeof err);
    script_free(s->failed);
    s->failed = NULL;
    if (rc) {
        snprintf(s->message, sizeof s->message, "%s", err);
        s->reload_failed = 1;
        s->failed = ld.script;      /* kept for the files it read: fixing one recovers */
        ld.script = NULL;
        loaded_free(&ld);
        return -1;
    }
    take_ctrls(s, &ld);
    script_free(s->script);
    s->script = ld.script;
    /* the file's road speed and roughness, where they changed, apply live */
    if (ld.scn.road.speed != s->scn.road.speed) session_set_speed(s, ld.scn.road.speed);
    if (ld.scn.road.cls != s->scn.road.cls || ld.scn.road.gq != s->scn.road.gq) apply_roughness(s, &ld.scn.road);
    s->scn = ld.scn;
    s->reload_failed = 0;
    s->message[0] = 0;
    s->reload_at = time(NULL);
    return 0;
}

int session_watch(Session *s, Watch *w)
{
    watch_clear(w);
    int rc = watch_add(w, s->path);
    for (int i = 0; s->script && i < script_nfiles(s->script); i++) rc |= watch_add(w, script_file(s->script, i));
    for (int i = 0; s->failed && i < script_nfiles(s->failed); i++) rc |= watch_add(w, script_file(s->failed, i));
    return rc;
}

int session_restart(Session *s)
{
    if (sim_restart(s->sim)) return -1;
    hist_reset(&s->hist, 0);
    /* the restarted road is the scenario's: put the live settings back */
    if (s->speed != s->scn.road.speed) road_set_speed(sim_road(s->sim), s->speed);
    if (s->cls >= 0 && (s->cls != s->scn.road.cls || s->scn.road.kind != ROAD_ISO8608))
        road_set_gq(sim_road(s->sim), road_class_gq(s->cls));
    return 0;
}

int session_set_class(Session *s, int cls)
{
    if (cls < 0 || cls >= ROAD_NCLASS || road_set_gq(sim_road(s->sim), road_class_gq(cls))) return -1;
    s->cls = cls;
    return 0;
}

int session_set_speed(Session *s, double u)
{
    u = fmax(SESSION_SPEED_MIN, fmin(SESSION_SPEED_MAX, u));
    if (road_set_speed(sim_road(s->sim), u)) return -1;
    s->speed = u;
    return 0;
}

int session_bump(Session *s, int side)
{
    const RoadCfg *rc = &s->scn.road;
    return road_add_bump(sim_road(s->sim), rc->height, rc->length, side, 0);
}

const char *session_road_label(const Session *s, char *buf, size_t len)
{
    double gq = road_gq(sim_road(s->sim));
    if (s->cls >= 0) snprintf(buf, len, "%c", 'A' + s->cls);
    else if (gq == 0) snprintf(buf, len, "bump");
    else snprintf(buf, len, "Gq %.3g", gq);
    return buf;
}

int session_export(Session *s, char *msg, size_t len)
{
    char name[64], err[256];
    time_t now = time(NULL);
    strftime(name, sizeof name, "cablab-export-%Y%m%d-%H%M%S.csv", localtime(&now));
    AFile af;
    FILE *f = afile_open(&af, name, err, sizeof err);
    if (!f) {
        snprintf(msg, len, "export failed: %s", err);
        return -1;
    }
    if (hist_write_csv(&s->hist, s->sim, f)) {
        afile_abort(&af);
        snprintf(msg, len, "export failed: %s: write error", name);
        return -1;
    }
    if (afile_commit(&af, err, sizeof err)) {
        snprintf(msg, len, "export failed: %s", err);
        return -1;
    }
    snprintf(msg, len, "exported %d rows to %s", s->hist.count, name);
    return 0;
}
