/*
 * session.c -- loading, reloading and live changes of one TUI run.
 *
 * load() is the one place that turns the file into a scenario and a
 * controller per listed name; everything else works on its Loaded result.
 */
#include "session.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "afile.h"
#include "builtin.h"

/* Until the Lua layer lands the file is not read: the default scenario
 * runs with these lanes, so the screen shows several traces. */
static const char *const interim_lanes[] = { "passive", "passive-2", "passive-3", "passive-4" };
#define NINTERIM ((int)(sizeof interim_lanes / sizeof interim_lanes[0]))

typedef struct Loaded {
    Scenario scn;
    int nctrl;
    Ctrl *ctrl[SIM_MAX_LANES];
} Loaded;

static void loaded_free(Loaded *ld)
{
    for (int i = 0; i < ld->nctrl; i++) ctrl_free(ld->ctrl[i]);
    ld->nctrl = 0;
}

/* A controller for name under the loaded scenario, for truck m. */
static Ctrl *make_ctrl(Loaded *ld, const Model *m, const char *name, char *err, size_t errlen)
{
    Ctrl *c = builtin_new("passive", &ld->scn, m, err, errlen);
    if (c) snprintf(c->name, sizeof c->name, "%s", name);
    return c;
}

/* Reads the scenario; the controllers are made once the truck exists
 * (load_ctrls), since they are designed for it. */
static int load_scenario(Session *s, Loaded *ld, char *err, size_t errlen)
{
    memset(ld, 0, sizeof *ld);
    scenario_default(&ld->scn);
    snprintf(ld->scn.file, sizeof ld->scn.file, "%s", s->path);
    for (int i = 0; i < NINTERIM; i++)
        if (scenario_add_controller(&ld->scn, interim_lanes[i], err, errlen)) return 2;
    return 0;
}

static int load_ctrls(Loaded *ld, const Model *m, char *err, size_t errlen)
{
    for (int i = 0; i < ld->scn.ncontrollers; i++) {
        ld->ctrl[i] = make_ctrl(ld, m, ld->scn.controllers[i], err, errlen);
        if (!ld->ctrl[i]) {
            loaded_free(ld);
            return 3;
        }
        ld->nctrl = i + 1;
    }
    return 0;
}

int session_open(Session *s, const char *path, int trust, char *err, size_t errlen)
{
    Loaded ld;
    memset(s, 0, sizeof *s);
    snprintf(s->path, sizeof s->path, "%s", path);
    s->trust = trust;
    int rc = load_scenario(s, &ld, err, errlen);
    if (rc) return rc;
    s->sim = sim_new(&ld.scn, err, errlen);
    if (!s->sim) return 2;
    rc = load_ctrls(&ld, sim_model(s->sim), err, errlen);
    if (rc) {
        session_close(s);
        return rc;
    }
    for (int i = 0; i < ld.nctrl; i++) sim_add_lane(s->sim, ld.ctrl[i]);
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
 * get new lanes.  Lanes whose name is gone keep running their name made
 * afresh (no controller may outlive the load that made it) but are
 * switched off. */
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
    for (int l = 0; l < sim_nlanes(sim); l++) {
        if (listed[l]) continue;
        Lane *lane = sim_lane(sim, l);
        char err[256];
        Ctrl *c = make_ctrl(ld, sim_model(sim), lane->ctrl->name, err, sizeof err);
        if (!c && (c = ctrl_passive_new())) snprintf(c->name, sizeof c->name, "%s", lane->ctrl->name);
        if (c) sim_replace_ctrl(sim, l, c);
        lane->enabled = 0;
    }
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
    if (rc) {
        snprintf(s->message, sizeof s->message, "%s", err);
        s->reload_failed = 1;
        return -1;
    }
    take_ctrls(s, &ld);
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
    return watch_add(w, s->path);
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
