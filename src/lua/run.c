/*
 * run.c -- see run.h.
 *
 * load() is the one place a file becomes a Scenario (a fresh Script, the
 * file, the `--set` overrides); run_build (runbuild.h) is the one place a
 * Scenario becomes a Sim.  run_reload classifies the change first, builds what the
 * new version needs, and commits only after the last step that can fail.
 */
#include "run.h"

#include <assert.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "contain.h"
#include "runbuild.h"
#include "sandbox.h"
#include "status.h"

/* Progress is worth showing only for runs longer than this [s of wall time]. */
#define PROGRESS_AFTER_S 1.0
/* and then at most this often [s] */
#define PROGRESS_EVERY_S 0.2

struct Run {
    char path[1024];
    ScriptOpts opts;
    char *const *sets;         /* the caller's `--set` texts; they outlive the Run */
    int nsets;
    Script *script;            /* where the running version was loaded */
    Script *failed;            /* the last failed reload, for its file list; NULL */
    unsigned long long modules_fp;  /* the files the running version read, hashed */
    Scenario scn;              /* the running version, as loaded and overridden */
    Sim *sim;
    int quiet;                 /* no progress line (run_set_progress) */
};

Ctrl *run_make_ctrl(void *ud, const Scenario *s, const Model *m, const char *name, int *status, char *err,
                    size_t errlen)
{
    Script *sc = ud;
    Ctrl *c = script_make_ctrl(sc, s, m, name, err, errlen);
    if (!c) *status = script_status(sc);
    return c;
}

/* The contents of every file a Script read but the scenario itself, hashed:
 * a plugin whose module changed is a changed plugin. */
static unsigned long long modules_fp(const Run *r, const Script *s)
{
    unsigned long long h = FIELD_HASH_SEED;
    char buf[4096];
    for (int i = 0; i < script_nfiles(s); i++) {
        const char *path = script_file(s, i);
        FILE *f = strcmp(path, r->path) ? fopen(path, "rb") : NULL;
        if (!f) continue;
        for (size_t n; (n = fread(buf, 1, sizeof buf, f)) > 0;) h = field_hash_bytes(h, buf, n);
        fclose(f);
    }
    return h;
}

const char *run_default_scenario(void)
{
    static char path[1100];
    ScriptOpts o;
    script_opts_default(&o);
    return script_find_scenario(RUN_DEFAULT_SCENARIO, o.data_dir, path, sizeof path);
}

/* The file's own run (runbuild.h), its controllers made by run_make_ctrl. */
static Sim *build(const Run *r, const Scenario *scn, Script *s, int *status, char *err, size_t errlen)
{
    return run_build(scn, &r->opts, RUN_TOP, run_make_ctrl, s, status, err, errlen);
}

int run_load(const char *path, const ScriptOpts *opts, char *const *sets, int nsets, Script **out,
             Scenario *scn, char *err, size_t errlen)
{
    int rc;
    *out = script_new(opts, err, errlen);
    if (!*out) return EXIT_SCRIPT;
    if ((rc = script_load_scenario(*out, path, scn, err, errlen)) || script_is_program(*out)) return rc;
    for (int i = 0; i < nsets; i++)
        if ((rc = script_set_text(*out, scn, sets[i], err, errlen))) return rc;
    scenario_fill_controllers(scn);
    return EXIT_OK;
}

static int load(const Run *r, Script **out, Scenario *scn, char *err, size_t errlen)
{
    return run_load(r->path, &r->opts, r->sets, r->nsets, out, scn, err, errlen);
}

/* A message for the user's terminal may quote a script's text or a file's
 * name: escaped here, whichever part of the load wrote it (escaping is
 * idempotent, so what was escaped already stays as it is). */
static void escape_message(char *err, size_t errlen)
{
    char raw[1024];
    snprintf(raw, sizeof raw, "%s", err);
    sandbox_escape_text(err, errlen, raw);
}

int run_open(Run **out, const char *path, const ScriptOpts *opts, char *const *sets, int nsets, char *err,
             size_t errlen)
{
    Run *r = calloc(1, sizeof *r);
    int rc = EXIT_SCRIPT;
    *out = NULL;
    if (!r) {
        snprintf(err, errlen, "out of memory");
        return rc;
    }
    snprintf(r->path, sizeof r->path, "%s", path);
    r->opts = *opts;
    r->sets = sets;
    r->nsets = nsets;
    rc = load(r, &r->script, &r->scn, err, errlen);
    if (!rc && !script_is_program(r->script))
        r->sim = build(r, &r->scn, r->script, &rc, err, errlen);
    if (rc) {
        escape_message(err, errlen);
        run_free(r);
        return rc;
    }
    r->modules_fp = modules_fp(r, r->script);
    *out = r;
    return EXIT_OK;
}

void run_free(Run *r)
{
    if (!r) return;
    sim_free(r->sim);
    script_free(r->script);
    script_free(r->failed);
    free(r);
}

Sim *run_sim(Run *r) { return r->sim; }
Script *run_script(Run *r) { return r->script; }
Scenario *run_scenario(Run *r) { return &r->scn; }

int run_step(Run *r) { return sim_step(r->sim); }

static double wall_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

typedef struct Progress {
    RunRow row;
    void *ud;
    int tty, shown;
    long k, n;
    double t0, last;
} Progress;

static int observe(void *ud, Sim *sim)
{
    Progress *p = ud;
    if (p->row && p->row(p->ud, sim)) return -1;
    if (p->tty && (++p->k & 1023) == 0) {
        double now = wall_s();
        if (now - p->t0 > PROGRESS_AFTER_S && now - p->last > PROGRESS_EVERY_S) {
            double eta = (now - p->t0) * (double)(p->n - p->k) / (double)p->k;
            fprintf(stderr, "\rcablab: %5.1f of %g s simulated, %.0f s left ", sim_time(sim),
                    sim_scenario(sim)->duration, eta);
            p->last = now, p->shown = 1;
        }
    }
    return 0;
}

void run_set_progress(Run *r, int on) { r->quiet = !on; }

int run_to_end(Run *r, RunRow row, void *ud)
{
    const Scenario *s = sim_scenario(r->sim);
    Progress p = { row, ud, !r->quiet && isatty(STDERR_FILENO), 0, 0, (long)(s->duration / s->dt + 0.5), wall_s(),
                   0 };
    char err[512];   /* sim_error says it too, where the callers read it */
    int rc = run_steps(r->sim, &r->opts, observe, &p, err, sizeof err);
    if (p.shown) fprintf(stderr, "\r%60s\r", "");
    return rc;
}

int run_rebuild(Run *r, char *err, size_t errlen)
{
    int rc;
    Sim *sim = build(r, &r->scn, r->script, &rc, err, errlen);
    if (!sim) return rc;
    sim_free(r->sim);
    r->sim = sim;
    return EXIT_OK;
}

/* The road fields a running road can take live; any other change needs a
 * road laid out anew. */
static const char *const live_road[] = { "speed", "class", "gq_n0", NULL };
static int needs_restart(const Scenario *a, const Scenario *b)
{
    /* the wheelbase d1 + d2, the track d3 + d4 and the look-ahead the road
     * was laid out for */
    const Params *p = &a->vehicle, *q = &b->vehicle;
    int geometry = p->d1 != q->d1 || p->d2 != q->d2 || p->d3 != q->d3 || p->d4 != q->d4 ||
                   p->lookahead != q->lookahead;
    return a->dt != b->dt || geometry || !field_equal(road_fields, &a->road, &b->road, live_road);
}

static int find_lane(Sim *sim, const char *name)
{
    for (int l = 0; l < sim_nlanes(sim); l++)
        if (strcmp(sim_lane(sim, l)->ctrl->name, name) == 0) return l;
    return -1;
}

/* Keeps the new version's Script, drops the old one (controllers still
 * running keep theirs alive). */
static void take_script(Run *r, Script *ns, const Scenario *scn)
{
    script_free(r->script);
    script_free(r->failed);
    r->script = ns;
    r->failed = NULL;
    r->modules_fp = modules_fp(r, ns);
    r->scn = *scn;
}

/* Applies the file's road speed and roughness where they changed. */
static int road_live(Run *r, const RoadCfg *now)
{
    Road *road = sim_road(r->sim);
    int changed = 0;
    if (now->speed != r->scn.road.speed && road_set_speed(road, now->speed) == 0) changed = 1;
    if ((now->cls != r->scn.road.cls || now->gq != r->scn.road.gq) && road_set_gq(road, road_cfg_gq(now)) == 0)
        changed = 1;
    return changed;
}

int run_reload(Run *r, RunReload *what, char *err, size_t errlen)
{
    Script *ns;
    Scenario scn;
    Model model;
    Ctrl *made[SIM_MAX_LANES] = { 0 };
    int keep[SIM_MAX_LANES], lane_of[SIM_MAX_LANES], nnew = 0, changed = 0;
    int rc = load(r, &ns, &scn, err, errlen);
    if (!rc && script_is_program(ns)) {
        snprintf(err, errlen, "%s: a program, not a scenario (run it with `cablab run`)", r->path);
        rc = EXIT_INPUT;
    }
    if (rc) goto fail;
    if (needs_restart(&r->scn, &scn)) {
        Sim *sim = build(r, &scn, ns, &rc, err, errlen);
        if (!sim) goto fail;
        sim_free(r->sim);
        r->sim = sim;
        take_script(r, ns, &scn);
        *what = RUN_RELOAD_RESTARTED;
        return EXIT_OK;
    }
    int vehicle = !field_equal(params_fields, &r->scn.vehicle, &scn.vehicle, NULL) ||
                  !field_equal(actuator_fields, &r->scn.actuator, &scn.actuator, NULL);
    rc = EXIT_INPUT;
    if (vehicle && sim_model_for(r->sim, &scn, &model, err, errlen)) goto fail;
    for (int i = 0; i < scn.ncontrollers; i++)
        if (!(made[i] = run_make_ctrl(ns, &scn, vehicle ? &model : sim_model(r->sim), scn.controllers[i], &rc, err,
                                  errlen)))
            goto fail;
    /* after the plugins loaded: they are among the files */
    int modules_same = modules_fp(r, ns) == r->modules_fp;
    for (int i = 0; i < scn.ncontrollers; i++) {
        int l = lane_of[i] = find_lane(r->sim, made[i]->name);
        const Lane *lane = l >= 0 ? sim_lane(r->sim, l) : NULL;
        int lua = strstr(scn.controllers[i], ".lua") != NULL;
        keep[i] = !vehicle && lane && lane->enabled && !lane->fallback && lane->ctrl->fp == made[i]->fp &&
                  (modules_same || !lua);
        nnew += l < 0;
        changed |= !keep[i];
    }
    if (sim_nlanes(r->sim) + nnew > SIM_MAX_LANES) {
        snprintf(err, errlen, "controllers: at most %d lanes in one session, counting those switched off",
                 SIM_MAX_LANES);
        goto fail;
    }

    /* commit: nothing below can fail */
    sim_take(r->sim, &scn, vehicle ? &model : NULL);
    int listed[SIM_MAX_LANES] = { 0 };
    for (int i = 0; i < scn.ncontrollers; i++) {
        int l = lane_of[i];
        if (keep[i]) ctrl_free(made[i]);
        else if (l >= 0) sim_replace_ctrl(r->sim, l, made[i]);
        else l = sim_add_lane(r->sim, made[i]);
        sim_lane(r->sim, l)->enabled = 1;
        listed[l] = 1;
    }
    for (int l = 0; l < sim_nlanes(r->sim); l++)
        if (!listed[l] && sim_lane(r->sim, l)->enabled) {
            sim_lane(r->sim, l)->enabled = 0;
            changed = 1;
        }
    changed |= road_live(r, &scn.road);
    if (changed) sim_metrics_restart(r->sim);
    take_script(r, ns, &scn);
    *what = vehicle ? RUN_RELOAD_VEHICLE : changed ? RUN_RELOAD_CONTROLLERS : RUN_RELOAD_NOTHING;
    return EXIT_OK;

fail:
    escape_message(err, errlen);
    for (int i = 0; i < SIM_MAX_LANES; i++) ctrl_free(made[i]);
    script_free(r->failed);
    r->failed = ns;
    return rc;
}

int run_nfiles(const Run *r)
{
    return 1 + script_nfiles(r->script) + (r->failed ? script_nfiles(r->failed) : 0);
}

const char *run_file(const Run *r, int i)
{
    if (i == 0) return r->path;
    if (--i < script_nfiles(r->script)) return script_file(r->script, i);
    return r->failed ? script_file(r->failed, i - script_nfiles(r->script)) : NULL;
}

int run_contained(ScriptOpts *opts, ScriptDoom *doom, ContainBody body, void *ud, void *reply, size_t reply_len,
                  int (*retry)(void *ud), const char *prefix)
{
    ContainLimits lim = { opts->max_cpu_s, opts->mem_cap };
    for (;;) {
        ContainEnd end;
        char msg[600];
        fflush(NULL);     /* every stream: the child's copy of a buffer would write it again */
        if (contain_run(&lim, body, ud, reply, reply_len, &end)) {
            fprintf(stderr, "%s: starting the run's process: %s\n", prefix, strerror(errno));
            return EXIT_SCRIPT;
        }
        if (!end.killed) return end.status;
        contain_message(&end, msg, sizeof msg);
        if (end.lane < 0 || !*end.ctrl || opts->ndoom == SIM_MAX_LANES) {
            fprintf(stderr, "%s: %s; the run is lost\n", prefix, msg);
            return EXIT_SCRIPT;
        }
        ScriptDoom *d = &doom[opts->ndoom++];
        snprintf(d->ctrl, sizeof d->ctrl, "%s", end.ctrl);
        d->t = end.t;
        snprintf(d->msg, sizeof d->msg, "%.340s (its process was ended)", msg);
        opts->doom = doom;
        fprintf(stderr, "%s: %s in the step at t = %.3f s; running again with %s passive from then on\n", prefix, msg,
                end.t, end.ctrl);
        if (retry && retry(ud)) return EXIT_INPUT;
    }
}

/* run_guarded's body in the child: the caller's, then a mark after the
 * caller's reply that it returned (a library that calls exit does not). */
typedef struct Guard {
    ContainBody body;
    void *ud;
    size_t len;
} Guard;

static int guard_body(void *ud, void *reply)
{
    const Guard *g = ud;
    int rc = g->body(g->ud, reply);
    ((unsigned char *)reply)[g->len] = 1;
    return rc;
}

int run_guarded(const ScriptOpts *opts, ContainBody body, void *ud, void *reply, size_t reply_len, char *err,
                size_t errlen)
{
    assert(errlen > 0);
    *err = '\0';
    if (reply) memset(reply, 0, reply_len);     /* as a contained body finds it */
    if (opts->trust) return body(ud, reply);
    ContainLimits lim = { opts->max_cpu_s, opts->mem_cap };
    ContainEnd end;
    Guard g = { body, ud, reply ? reply_len : 0 };
    unsigned char *back = malloc(g.len + 1);
    if (!back) return snprintf(err, errlen, "out of memory"), EXIT_SCRIPT;
    fflush(NULL);     /* every stream: the child's copy of a buffer would write it again */
    int rc = EXIT_SCRIPT;
    if (contain_run(&lim, guard_body, &g, back, g.len + 1, &end))
        snprintf(err, errlen, "starting the contained process: %s", strerror(errno));
    else if (end.killed)
        contain_message(&end, err, errlen);
    else if (!back[g.len])
        snprintf(err, errlen, "the contained process ended (exit status %d) before its work was done", end.status);
    else
        rc = end.status;
    if (reply) memcpy(reply, back, g.len);
    free(back);
    return rc;
}
