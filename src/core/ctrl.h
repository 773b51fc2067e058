/*
 * ctrl.h -- the controller interface: one sensor view in, four forces out.
 *
 * Built-in controllers (passive, pid, fuzzy_pid, mpc) and the Lua ones of
 * the scripting layer all implement CtrlOps, so the runner (sim.h) steps
 * them alike and compares them on the same road.
 */
#ifndef CABLAB_CTRL_H
#define CABLAB_CTRL_H

#include <stddef.h>

#include "params.h"

/* What every controller sees each step.  Displacements are relative to the
 * static equilibrium; mount quantities are compression-positive (frame-side
 * point rising towards the cab). */
typedef struct Sensors {
    double t, dt;
    double speed;                      /* vehicle speed [m/s] */
    double cab_vel[3], cab_acc[3];     /* heave [m/s, m/s^2], pitch, roll [rad/s, rad/s^2] */
    double mount_travel[NMOUNT];       /* [m] */
    double mount_vel[NMOUNT];          /* [m/s] */
    double mount_passive[NMOUNT];      /* passive damper force at mount_vel [N] */
    double band_lo[NMOUNT], band_hi[NMOUNT]; /* total damper force the actuator can give now [N] */
    double tire_force[NWHEEL];         /* [N], static load included */
    double road[NWHEEL];               /* road heights under the wheels [m] */
    double q[NQ], qd[NQ];              /* full state, relative to equilibrium */
} Sensors;

typedef struct Ctrl Ctrl;

typedef struct CtrlOps {
    /* Writes the requested extra mount forces u (positive pushes the cab up).
     * Returns 0, or -1 with c->err set; the runner then falls back to passive. */
    int (*step)(Ctrl *c, const Sensors *s, double u[NMOUNT]);
    void (*reset)(Ctrl *c);      /* forget integrators and history (may be NULL) */
    void (*free)(Ctrl *c);       /* releases c->state (may be NULL) */
} CtrlOps;

struct Ctrl {
    const CtrlOps *ops;
    void *state;
    char name[64];
    char err[256];
};

/* Allocates a Ctrl with the given ops and state; NULL on failure. */
Ctrl *ctrl_new(const CtrlOps *ops, void *state, const char *name);
void ctrl_free(Ctrl *c);
void ctrl_reset(Ctrl *c);

/* The passive truck: no request, the damper follows its curve. */
Ctrl *ctrl_passive_new(void);

#endif
