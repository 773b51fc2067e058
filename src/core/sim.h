/*
 * sim.h -- the runner: every controller of a scenario drives its own copy of
 * the truck over one road realisation, in lockstep.
 *
 * Each "lane" holds one controller, one truck state and its metrics.  The
 * road is generated once per step and shared, so comparisons are fair.  A
 * controller that fails (error, non-finite or wrong output) falls back to
 * passive for the rest of the run, as a real semi-active system does, and
 * the fault is recorded.  A non-finite or runaway state stops the run.
 */
#ifndef CABLAB_SIM_H
#define CABLAB_SIM_H

#include "ctrl.h"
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
    ModelForces forces;          /* at the end of the last step */
    Metrics metrics;
    double step_time_s;          /* controller compute time, last step */
} Lane;

typedef struct Sim Sim;

/* Builds the truck and the road of a scenario (no lanes yet).  NULL with a
 * message naming the field when the scenario cannot run. */
Sim *sim_new(const Scenario *s, char *err, size_t errlen);
void sim_free(Sim *sim);

/* Adds a lane; the sim owns the controller from then on.  Returns the lane
 * index or -1 when full. */
int sim_add_lane(Sim *sim, Ctrl *c);

/* Swaps a lane's controller (hot reload): the truck state and metrics go
 * on; the old controller's faults are forgotten with it. */
void sim_replace_ctrl(Sim *sim, int lane, Ctrl *c);

/* Advances every enabled lane by dt.  Returns 0, or -1 when the simulation
 * diverged (sim_error says when, which state and which controller). */
int sim_step(Sim *sim);

/* Back to equilibrium, a fresh road from the seed, metrics cleared. */
int sim_restart(Sim *sim);

/* Rebuilds the truck with new vehicle and actuator settings (hot reload);
 * each lane keeps its deviation from equilibrium and its metrics, and the
 * road continues. */
int sim_update(Sim *sim, const Scenario *s, char *err, size_t errlen);

const char *sim_error(const Sim *sim);
double sim_time(const Sim *sim);
int sim_nlanes(const Sim *sim);
Lane *sim_lane(Sim *sim, int i);
Road *sim_road(Sim *sim);
const Model *sim_model(const Sim *sim);
const Scenario *sim_scenario(const Sim *sim);
/* Sensor view of a lane now (what its controller will see next step). */
void sim_sensors(const Sim *sim, const Lane *lane, Sensors *s);

#endif
