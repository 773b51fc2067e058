/*
 * actuator.h -- what a cab mount damper can do with a requested force.
 *
 * A controller asks for u_i [N] (positive pushes the cab up and the frame
 * down, i.e. along the mount's compression force).  In semi-active mode the
 * damper adds u_i to its passive curve but stays inside the dissipative band
 * [soft, hard] x passive(v): it can never push along the motion.  In active
 * mode an ideal force |u_i| <= f_max is added to the passive damper.
 */
#ifndef CABLAB_ACTUATOR_H
#define CABLAB_ACTUATOR_H

#include "fields.h"

typedef enum { ACT_SEMI_ACTIVE, ACT_ACTIVE } ActuatorMode;

typedef struct ActuatorCfg {
    int mode;       /* ActuatorMode */
    double soft;    /* softest setting as a fraction of the passive force */
    double hard;    /* hardest setting as a multiple of the passive force */
    double f_max;   /* active mode: force limit [N] */
    double lag;     /* first-order lag time constant of the force [s], 0 = ideal */
} ActuatorCfg;

void actuator_cfg_default(ActuatorCfg *c);
const char *actuator_cfg_check(const ActuatorCfg *c);   /* NULL or a message */
extern const Field actuator_fields[];

/* The range [lo, hi] of total mount damper force available when the passive
 * curve gives `passive` [N] at the present relative velocity. */
void actuator_band(const ActuatorCfg *c, double passive, double *lo, double *hi);

/* Total damper force for a request u on top of `passive`, clipped into the
 * band.  *excess (may be NULL) gets |requested - applied|. */
double actuator_apply(const ActuatorCfg *c, double passive, double u, double *excess);

/* One step of the force lag: returns the force the damper follows now. */
double actuator_lag(const ActuatorCfg *c, double lagged, double u, double dt);

#endif
