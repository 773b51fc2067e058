/*
 * sim.c -- stepping every controller's truck over one shared road.
 *
 * Per step and lane: build the sensor view, ask the controller (timed), pass
 * the request through the actuator lag, take one RK4 step, evaluate the
 * forces at the new state, feed the metrics.  The road is advanced once per
 * step for all lanes.
 *
 * That one evaluation at the end of a step (Lane.forces: element forces,
 * mount travel and rate, the passive damper force) is what the metrics of
 * this step and the sensors of the next read, so the elements are evaluated
 * once per step outside the integrator; a lane whose controller reads no
 * sensors (passive) gets no sensor view at all.
 */
#include "sim.h"

#include <assert.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "builtin.h"
#include "linear.h"
#include "status.h"

/* A step must resolve the fastest mode: this many steps per period at least. */
#define SIM_STEPS_PER_PERIOD 10.0
/* A displacement beyond this from equilibrium [m or rad] is a runaway. */
#define SIM_RUNAWAY 2.0
/* A request clipped by less than this [N] does not count as clipped. */
#define SIM_CLIP_EPS 1e-6

struct Sim {
    Scenario scn;
    Model model;
    Road *road;
    double t;
    double road0[NWHEEL];        /* under the wheels at t = 0: the equilibrium's road */
    double road_now[NWHEEL];
    double ahead_now[2];             /* what the look-ahead sensor reads at road_now's place */
    int nlanes;
    Lane lanes[SIM_MAX_LANES];
    atomic_int *lane_out;        /* sim_publish_lane, may be NULL */
    SimLimits lim;
    double cpu0;                 /* process CPU time when the limits were set */
    long steps;
    int status;                  /* of the failure in err */
    char err[320];
};

/* The CPU clock is read every this many steps: often enough to stop within
 * a fraction of a second, rarely enough to cost nothing. */
#define SIM_CPU_EVERY 256

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double cpu_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* The fastest undamped mode, to tell whether dt can follow the model. */
static double fastest_mode_hz(const Model *m)
{
    Linear lin;
    Mode modes[NQ];
    double f = 0;
    if (linear_new(&lin, m)) return 0;
    if (linear_modes(&lin, modes) == 0) f = modes[NQ - 1].freq_hz;
    linear_free(&lin);
    return f;
}

static void lane_to_equilibrium(Sim *sim, Lane *l)
{
    memset(l->x, 0, sizeof l->x);
    memcpy(l->x, sim->model.q0, sizeof sim->model.q0);
    memset(l->u_req, 0, sizeof l->u_req);
    memset(l->u_cmd, 0, sizeof l->u_cmd);
    model_deriv(&sim->model, l->x, sim->road_now, &sim->scn.actuator, l->u_cmd, l->xdot, &l->forces);
    metrics_init(&l->metrics, sim->scn.dt, sim->scn.settle);
    l->since = 0;
    l->fallback = 0;
    l->nfaults = 0;
}

/* The truck of scenario s at its equilibrium on the road heights road0,
 * checked against the step s->dt. */
static int build_model(const Scenario *s, const double road0[NWHEEL], Model *m, char *err, size_t errlen)
{
    if (model_init(m, &s->vehicle, err, errlen)) return -1;
    double fmax = fastest_mode_hz(m);
    if (fmax > 0 && s->dt * fmax * SIM_STEPS_PER_PERIOD > 1) {
        snprintf(err, errlen, "dt: %g s cannot resolve the fastest mode of the truck (%.0f Hz); use dt <= %.4f",
                 s->dt, fmax, 1 / (fmax * SIM_STEPS_PER_PERIOD));
        return -1;
    }
    if (model_equilibrium(m, road0)) {
        snprintf(err, errlen, "road: no static equilibrium on the starting road heights");
        return -1;
    }
    return 0;
}

/* What the look-ahead sensor reads at road_now's place; a truck without
 * one (lookahead 0) reads its front wheels' road, which needs no second
 * evaluation of the road every step. */
static void read_ahead(Sim *sim)
{
    if (sim->scn.vehicle.lookahead > 0) road_heights_ahead(sim->road, sim->ahead_now);
    else memcpy(sim->ahead_now, sim->road_now, sizeof sim->ahead_now);   /* front left, front right */
}

static int build_road(Sim *sim, char *err, size_t errlen)
{
    RoadCfg rc = sim->scn.road;
    road_free(sim->road);
    sim->road = road_new(&rc, &sim->scn.vehicle, sim->scn.dt, err, errlen);
    if (!sim->road) return -1;
    road_heights(sim->road, sim->road_now);
    read_ahead(sim);
    memcpy(sim->road0, sim->road_now, sizeof sim->road0);
    sim->t = 0;
    return 0;
}

Sim *sim_new(const Scenario *s, char *err, size_t errlen)
{
    Sim *sim = calloc(1, sizeof *sim);
    if (!sim) {
        snprintf(err, errlen, "out of memory");
        return NULL;
    }
    sim->scn = *s;
    if (scenario_check(s, err, errlen) || build_road(sim, err, errlen) ||
        build_model(&sim->scn, sim->road0, &sim->model, err, errlen)) {
        sim_free(sim);
        return NULL;
    }
    return sim;
}

Sim *sim_build(const Scenario *s, SimMakeCtrl make, void *ud, int *status, char *err, size_t errlen)
{
    Sim *sim = sim_new(s, err, errlen);
    *status = EXIT_INPUT;
    if (!sim) return NULL;
    scenario_fill_controllers(&sim->scn);
    for (int i = 0; i < sim->scn.ncontrollers; i++) {
        const char *name = sim->scn.controllers[i];
        Ctrl *c = make ? make(ud, &sim->scn, &sim->model, name, status, err, errlen)
                       : scenario_ctrl_new(&sim->scn, name, &sim->model, err, errlen);
        if (!c) {
            sim_free(sim);
            return NULL;
        }
        sim_add_lane(sim, c);
    }
    *status = EXIT_OK;
    return sim;
}

int sim_run(Sim *sim, SimObserver obs, void *ud)
{
    long n = lround(sim->scn.duration / sim->scn.dt);
    for (long k = 0; k < n; k++) {
        if (sim_step(sim)) return -1;
        if (obs && obs(ud, sim)) return 1;
    }
    return 0;
}

void sim_free(Sim *sim)
{
    if (!sim) return;
    for (int i = 0; i < sim->nlanes; i++) ctrl_free(sim->lanes[i].ctrl);
    road_free(sim->road);
    free(sim);
}

int sim_add_lane(Sim *sim, Ctrl *c)
{
    assert(c);
    if (sim->nlanes == SIM_MAX_LANES) return -1;
    Lane *l = &sim->lanes[sim->nlanes];
    memset(l, 0, sizeof *l);
    l->ctrl = c;
    l->enabled = 1;
    lane_to_equilibrium(sim, l);
    return sim->nlanes++;
}

void sim_replace_ctrl(Sim *sim, int lane, Ctrl *c)
{
    assert(lane >= 0 && lane < sim->nlanes && c);
    Lane *l = &sim->lanes[lane];
    ctrl_free(l->ctrl);
    l->ctrl = c;
    l->fallback = 0;
    l->nfaults = 0;          /* the faults and the compute time were the old controller's */
    l->ctrl_time_s = 0;
    l->ctrl_steps = 0;
}

void sim_sensors(const Sim *sim, const Lane *l, Sensors *s)
{
    const Model *m = &sim->model;
    const ModelForces *f = &l->forces;
    s->t = sim->t;
    s->dt = sim->scn.dt;
    s->speed = road_speed(sim->road);
    for (int j = 0; j < NQ; j++) {
        s->q[j] = l->x[j] - m->q0[j];
        s->qd[j] = l->x[NQ + j];
    }
    for (int r = 0; r < 3; r++) {
        s->cab_vel[r] = l->x[NQ + Q_ZC + r];
        s->cab_acc[r] = l->xdot[NQ + Q_ZC + r];
    }
    for (int i = 0; i < NMOUNT; i++) {
        s->mount_travel[i] = f->mount_travel[i];
        s->mount_vel[i] = f->mount_rate[i];
        s->mount_passive[i] = f->mount_passive[i];
        actuator_band(&sim->scn.actuator, s->mount_passive[i], &s->band_lo[i], &s->band_hi[i]);
        s->tire_force[i] = f->elem[E_TIRE + i];
        s->road[i] = sim->road_now[i];
    }
    memcpy(s->road_ahead, sim->ahead_now, sizeof s->road_ahead);
}

static void record_fault(Sim *sim, Lane *l, const char *why)
{
    l->fallback = 1;
    if (l->nfaults == SIM_MAX_FAULTS) return;
    SimFault *f = &l->faults[l->nfaults++];
    f->t = sim->t;
    snprintf(f->msg, sizeof f->msg, "%s: %.250s; passive from t = %.3f s", l->ctrl->name, why, sim->t);
}

static void publish(Sim *sim, int lane)
{
    if (sim->lane_out) atomic_store_explicit(sim->lane_out, lane, memory_order_relaxed);
}

/* Asks the lane's controller for its forces, guarding against faults. */
static void ask_controller(Sim *sim, Lane *l)
{
    Sensors s;
    double u[NMOUNT] = { 0 };
    if (!l->fallback) {
        int reads = ctrl_reads_sensors(l->ctrl);
        if (reads) sim_sensors(sim, l, &s);
        l->ctrl->err[0] = 0;
        double t0 = now_s();
        publish(sim, (int)(l - sim->lanes));
        int rc = l->ctrl->ops->step(l->ctrl, reads ? &s : NULL, u);
        publish(sim, -1);
        l->step_time_s = now_s() - t0;
        l->ctrl_time_s += l->step_time_s;
        l->ctrl_steps++;
        if (rc) {
            record_fault(sim, l, l->ctrl->err[0] ? l->ctrl->err : "controller failed");
        } else {
            for (int i = 0; i < NMOUNT; i++)
                if (!isfinite(u[i])) {
                    record_fault(sim, l, "returned a non-finite force");
                    break;
                }
        }
        if (!l->fallback && sim->lim.step_s > 0 && l->ctrl_time_s > SIM_CTRL_GRACE_S &&
            l->ctrl_time_s > sim->lim.step_s * (double)l->ctrl_steps) {
            char why[160];
            snprintf(why, sizeof why, "took %.3g ms per step on average, over the limit of %g ms per step",
                     1e3 * l->ctrl_time_s / (double)l->ctrl_steps, 1e3 * sim->lim.step_s);
            record_fault(sim, l, why);
        }
        if (l->fallback) memset(u, 0, sizeof u);
    } else {
        l->step_time_s = 0;
    }
    memcpy(l->u_req, u, sizeof u);
    for (int i = 0; i < NMOUNT; i++)
        l->u_cmd[i] = actuator_lag(&sim->scn.actuator, l->u_cmd[i], u[i], sim->scn.dt);
}

static int check_state(Sim *sim, const Lane *l)
{
    for (int j = 0; j < NX; j++) {
        double d = j < NQ ? l->x[j] - sim->model.q0[j] : 0;
        if (!isfinite(l->x[j]) || fabs(d) > SIM_RUNAWAY) {
            snprintf(sim->err, sizeof sim->err,
                     "the simulation diverged at t = %.4f s: %s%s is %g under controller %s",
                     sim->t, params_coord_name(j % NQ), j < NQ ? "" : " rate",
                     j < NQ ? d : l->x[j], l->ctrl->name);
            sim->status = EXIT_SIM;
            return -1;
        }
    }
    return 0;
}

static void feed_metrics(Sim *sim, Lane *l)
{
    const Model *m = &sim->model;
    MetricsSample ms;
    ms.n_clipped = 0;
    ms.clip_excess = 0;
    for (int i = 0; i < NMOUNT; i++) {
        ms.mount_travel[i] = l->forces.mount_travel[i];
        ms.on_bumpstop[i] = l->forces.on_bumpstop[i];
        ms.tire_force[i] = l->forces.elem[E_TIRE + i];
        ms.tire_static[i] = m->f0[E_TIRE + i];
        if (l->forces.mount_excess[i] > SIM_CLIP_EPS) {
            ms.n_clipped++;
            ms.clip_excess += l->forces.mount_excess[i];
        }
    }
    for (int r = 0; r < 3; r++) ms.cab_acc[r] = l->xdot[NQ + Q_ZC + r];
    ms.step_time_s = l->step_time_s;
    metrics_add(&l->metrics, sim->t, &ms);
}

int sim_step(Sim *sim)
{
    double next[NWHEEL];
    const double dt = sim->scn.dt;
    if (sim->lim.cpu_s > 0 && ++sim->steps % SIM_CPU_EVERY == 0 && cpu_s() - sim->cpu0 > sim->lim.cpu_s) {
        snprintf(sim->err, sizeof sim->err, "the run stopped at t = %.3f s: its CPU time limit of %g s is used up",
                 sim->t, sim->lim.cpu_s);
        sim->status = EXIT_SCRIPT;
        return -1;
    }
    road_advance(sim->road);
    road_heights(sim->road, next);
    for (int k = 0; k < sim->nlanes; k++) {
        Lane *l = &sim->lanes[k];
        if (!l->enabled) continue;
        ask_controller(sim, l);
        model_step(&sim->model, l->x, sim->road_now, next, &sim->scn.actuator, l->u_cmd, dt);
        model_deriv(&sim->model, l->x, next, &sim->scn.actuator, l->u_cmd, l->xdot, &l->forces);
        if (check_state(sim, l)) return -1;
    }
    sim->t += dt;
    memcpy(sim->road_now, next, sizeof next);
    read_ahead(sim);
    for (int k = 0; k < sim->nlanes; k++)
        if (sim->lanes[k].enabled) feed_metrics(sim, &sim->lanes[k]);
    return 0;
}

int sim_restart(Sim *sim)
{
    char err[256];
    /* the same seed gives the same road, so the truck is still the same */
    if (build_road(sim, err, sizeof err)) {
        snprintf(sim->err, sizeof sim->err, "%s", err);
        return -1;
    }
    for (int k = 0; k < sim->nlanes; k++) {
        lane_to_equilibrium(sim, &sim->lanes[k]);
        publish(sim, k);
        ctrl_reset(sim->lanes[k].ctrl);
        publish(sim, -1);
    }
    return 0;
}

int sim_model_for(const Sim *sim, const Scenario *s, Model *m, char *err, size_t errlen)
{
    Scenario t = *s;
    t.dt = sim->scn.dt;            /* the step is fixed for the life of a run */
    if (scenario_check(&t, err, errlen)) return -1;
    return build_model(&t, sim->road0, m, err, errlen);
}

void sim_take(Sim *sim, const Scenario *s, const Model *m)
{
    double dt = sim->scn.dt;
    sim->scn = *s;
    sim->scn.dt = dt;
    if (!m) return;
    /* each truck keeps its deviation from equilibrium, so the traces go on */
    for (int k = 0; k < sim->nlanes; k++)
        for (int j = 0; j < NQ; j++) sim->lanes[k].x[j] += m->q0[j] - sim->model.q0[j];
    sim->model = *m;
    /* the sensors read the forces of the last step: those of the new truck */
    for (int k = 0; k < sim->nlanes; k++) {
        Lane *l = &sim->lanes[k];
        model_deriv(&sim->model, l->x, sim->road_now, &sim->scn.actuator, l->u_cmd, l->xdot, &l->forces);
    }
}

void sim_metrics_restart(Sim *sim)
{
    for (int k = 0; k < sim->nlanes; k++) {
        Lane *l = &sim->lanes[k];
        metrics_init(&l->metrics, sim->scn.dt, sim->t + sim->scn.settle);
        l->since = sim->t;
    }
}

int sim_passive_lane(const Sim *sim)
{
    for (int i = 0; i < sim->nlanes; i++)
        if (strcmp(sim->lanes[i].ctrl->name, "passive") == 0) return i;
    return -1;
}

void sim_emit_lane(Sim *sim, int i, Emit *e)
{
    assert(i >= 0 && i < sim->nlanes);
    const Lane *l = &sim->lanes[i];
    int ref = sim_passive_lane(sim);
    MetricsResult r, pr;
    metrics_result(&l->metrics, &r);
    if (ref >= 0) metrics_result(&sim->lanes[ref].metrics, &pr);
    e->open(e, NULL, 0);
    e->str(e, "controller", l->ctrl->name);
    metrics_emit(e, &r, ref >= 0 ? &pr : NULL);
    e->num(e, "counted_from_s", l->since + sim->scn.settle);
    e->boolean(e, "fallback", l->fallback);
    if (l->ctrl->ops->emit) l->ctrl->ops->emit(l->ctrl, e);
    e->open(e, "faults", 1);
    for (int k = 0; k < l->nfaults; k++) {
        e->open(e, NULL, 0);
        e->num(e, "t", l->faults[k].t);
        e->str(e, "message", l->faults[k].msg);
        e->close(e);
    }
    e->close(e);
    e->close(e);
}

void sim_publish_lane(Sim *sim, atomic_int *where) { sim->lane_out = where; }

void sim_set_limits(Sim *sim, const SimLimits *lim)
{
    sim->lim = *lim;
    sim->cpu0 = cpu_s();
}
int sim_status(const Sim *sim) { return sim->status; }
const char *sim_error(const Sim *sim) { return sim->err; }
double sim_time(const Sim *sim) { return sim->t; }
int sim_nlanes(const Sim *sim) { return sim->nlanes; }
Lane *sim_lane(Sim *sim, int i)
{
    assert(i >= 0 && i < sim->nlanes);
    return &sim->lanes[i];
}
Road *sim_road(Sim *sim) { return sim->road; }
const Model *sim_model(const Sim *sim) { return &sim->model; }
const Scenario *sim_scenario(const Sim *sim) { return &sim->scn; }
