/*
 * sim.h -- the runner: every controller of a scenario drives its own copy of
 * the truck over one road realisation, in lockstep.
 *
 * Each "lane" holds one controller, one truck state and its metrics.  The
 * road is generated once per step and shared, so comparisons are fair.  A
 * controller that fails (error, non-finite or wrong output) falls back to
 * passive for the rest of the run, as a real semi-active system does, and
 * the fault is recorded.  A non-finite or runaway state stops the run.
 *
 * The truck's static equilibrium is always solved on the road heights under
 * the wheels at t = 0, so a truck rebuilt later (a reload) is the same
 * truck when its parameters are the same.
 */
#ifndef CABLAB_SIM_H
#define CABLAB_SIM_H

#include <stdatomic.h>

#include "ctrl.h"
#include "emit.h"
#include "metrics.h"
#include "model.h"
#include "road.h"
#include "scenario.h"

#define SIM_MAX_LANES SCENARIO_MAX_CTRL
#define SIM_MAX_FAULTS 4

typedef struct SimFault {
    double t;
    char msg[384];
} SimFault;

typedef struct Lane {
    Ctrl *ctrl;
    int enabled;                 /* a disabled lane is not stepped (TUI toggle) */
    int fallback;                /* 1 after a fault: passive from then on */
    int nfaults;
    SimFault faults[SIM_MAX_FAULTS];
    double x[NX];                /* absolute state */
    double xdot[NX];             /* at the end of the last step */
    double u_req[NMOUNT];        /* what the controller asked */
    double u_cmd[NMOUNT];        /* after the actuator lag */
    ModelForces forces;          /* at the end of the last step (or reload): read by
                                  * the metrics and the next sensor view */
    Metrics metrics;
    double since;                /* time the metrics count from (before settle) [s] */
    double step_time_s;          /* controller compute time, last step */
    double ctrl_time_s;          /* and over all its steps */
    long ctrl_steps;
} Lane;

/* What a run may spend.  A limit of 0 is no limit. */
typedef struct SimLimits {
    /* A controller whose compute time averages more than this per step
     * (after a grace of SIM_CTRL_GRACE_S) faults and its lane runs
     * passive: a controller is real-time code, and one that takes a
     * second a step would make a 30 s run last hours. */
    double step_s;
    /* Process CPU time [s] after which the run stops (exit status 3): the
     * bound on everything, C work done for a script included. */
    double cpu_s;
} SimLimits;

/* Controller compute time a lane may use before the mean is held to
 * SimLimits.step_s [s]: start-up work (a first cold solve) is not a fault. */
#define SIM_CTRL_GRACE_S 1.0

typedef struct Sim Sim;

/* Makes the controller `name` of scenario s for truck m: the hook through
 * which a front end supplies the controllers it knows (the Lua layer's
 * plugins).  NULL with a message and *status (status.h) on failure. */
typedef Ctrl *(*SimMakeCtrl)(void *ud, const Scenario *s, const Model *m, const char *name,
                             int *status, char *err, size_t errlen);

/* The one way from a scenario to a runnable Sim: the truck, the road, and a
 * lane per listed controller (passive when none is listed), each made by
 * make (NULL: built-ins only).  All or nothing: NULL with a message and
 * *status set when any part fails. */
Sim *sim_build(const Scenario *s, SimMakeCtrl make, void *ud, int *status, char *err, size_t errlen);

/* Builds the truck and the road of a scenario (no lanes yet).  NULL with a
 * message naming the field when the scenario cannot run. */
Sim *sim_new(const Scenario *s, char *err, size_t errlen);
void sim_free(Sim *sim);

/* Called after each step of sim_run; returns 0 to go on, -1 to stop. */
typedef int (*SimObserver)(void *ud, Sim *sim);

/* Steps to the scenario's duration, calling obs (may be NULL) after every
 * step.  Returns 0, -1 when the simulation diverged (sim_error says why),
 * or 1 when obs stopped it. */
int sim_run(Sim *sim, SimObserver obs, void *ud);

/* Publishes into *where the index of the lane whose controller is running
 * (its step, or its reset), -1 in between: for a watchdog on another
 * thread that names a controller that does not return.  NULL stops. */
void sim_publish_lane(Sim *sim, atomic_int *where);

/* Sets the limits (copied); a new Sim has none. */
void sim_set_limits(Sim *sim, const SimLimits *lim);

/* The exit status (status.h) of the failure sim_error describes: EXIT_SIM
 * when the simulation diverged, EXIT_SCRIPT when a limit stopped it. */
int sim_status(const Sim *sim);

/* Adds a lane; the sim owns the controller (not NULL) from then on.
 * Returns the lane index, or -1 when full (c is then still the caller's). */
int sim_add_lane(Sim *sim, Ctrl *c);

/* Swaps a lane's controller (hot reload) for c (not NULL; the sim owns it
 * and frees the old one): the truck state and metrics go on; the old
 * controller's faults are forgotten with it.  lane < sim_nlanes. */
void sim_replace_ctrl(Sim *sim, int lane, Ctrl *c);

/* Advances every enabled lane by dt.  Returns 0, or -1 when the simulation
 * diverged (sim_error says when, which state and which controller). */
int sim_step(Sim *sim);

/* Back to equilibrium, a fresh road from the seed, metrics cleared. */
int sim_restart(Sim *sim);

/* Builds into *m the truck of scenario s at its equilibrium on the road
 * this sim started on (off to the side: sim is not touched).  Returns 0, or
 * -1 with a message naming the field. */
int sim_model_for(const Sim *sim, const Scenario *s, Model *m, char *err, size_t errlen);

/* Takes over scenario s and, when m is not NULL, the truck m built for it by
 * sim_model_for (hot reload): each lane keeps its deviation from
 * equilibrium.  The step dt stays, and so does the road object: what of
 * s->road may change on a running road (speed, roughness) the caller sets
 * on it; sim_restart then starts from s->road. */
void sim_take(Sim *sim, const Scenario *s, const Model *m);

/* Every lane's metrics start again now: they count from now + settle. */
void sim_metrics_restart(Sim *sim);

/* The lane named "passive", the reference of every reduction; -1 if none. */
int sim_passive_lane(const Sim *sim);

/* Writes lane i's result (0 <= i < sim_nlanes) through e: the controller's name, its metrics
 * with the reductions against the passive lane, fallback, the controller's
 * own figures, the faults, and the time its figures count from. */
void sim_emit_lane(Sim *sim, int i, Emit *e);

const char *sim_error(const Sim *sim);
double sim_time(const Sim *sim);
int sim_nlanes(const Sim *sim);
/* Lane i, 0 <= i < sim_nlanes (asserted: a bad index is a programming
 * error); valid until the next sim_add_lane or sim_free. */
Lane *sim_lane(Sim *sim, int i);
Road *sim_road(Sim *sim);
const Model *sim_model(const Sim *sim);
const Scenario *sim_scenario(const Sim *sim);
/* Sensor view of a lane now (what its controller will see next step),
 * from its state and Lane.forces: no element is evaluated again. */
void sim_sensors(const Sim *sim, const Lane *lane, Sensors *s);

#endif
