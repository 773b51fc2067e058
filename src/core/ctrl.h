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

#include "emit.h"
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
    double road_ahead[2];              /* left, right track vehicle.lookahead ahead of the front
                                        * axle [m]; with no sensor (0 m) the front wheels' road */
    double q[NQ], qd[NQ];              /* full state, relative to equilibrium */
} Sensors;

/* The sensor view as a schema: one row per field of Sensors, walked by
 * every writer of it (the Lua controllers' sensors table, docs/controllers.md),
 * so a new sensor is one row here and one member above. */
typedef struct SensorField {
    const char *name;
    size_t offset;                     /* of the first double in Sensors */
    int n;                             /* 1: a number; more: a list or named axes */
    const char *const *keys;           /* names of the n values, or NULL: a list 1..n */
    const char *unit, *help;
} SensorField;

/* Ends with a row whose name is NULL. */
extern const SensorField sensor_fields[];

typedef struct Ctrl Ctrl;

typedef struct CtrlOps {
    /* Writes the requested extra mount forces u (positive pushes the cab up).
     * Returns 0, or -1 with c->err set; the runner then falls back to passive. */
    int (*step)(Ctrl *c, const Sensors *s, double u[NMOUNT]);
    void (*reset)(Ctrl *c);      /* forget integrators and history (may be NULL) */
    void (*free)(Ctrl *c);       /* releases c->state (may be NULL) */
    void (*emit)(Ctrl *c, Emit *e);  /* its own figures in a result, e.g. the MPC's
                                      * solve times as "qp" (may be NULL) */
} CtrlOps;

struct Ctrl {
    const CtrlOps *ops;
    void *state;
    char name[64];
    char err[256];
    /* What made it (kind, settings, source text), hashed: a reload keeps a
     * running controller, its integrators and plans, when the new one would
     * have the same fingerprint. */
    unsigned long long fp;
};

/* Allocates a Ctrl with the given ops and state, which it then owns
 * (ctrl_free calls ops->free).  NULL when out of memory: state is then not
 * taken and the caller frees it, as the makers of pid.c and mpc.c do. */
Ctrl *ctrl_new(const CtrlOps *ops, void *state, const char *name);
/* Frees c and, through ops->free, its state; NULL is harmless. */
void ctrl_free(Ctrl *c);
void ctrl_reset(Ctrl *c);

/* The passive truck: no request, the damper follows its curve. */
Ctrl *ctrl_passive_new(void);

/* Whether c's step reads its Sensors.  The passive controller does not: the
 * runner then builds no sensor view for it and passes NULL. */
int ctrl_reads_sensors(const Ctrl *c);

#endif
