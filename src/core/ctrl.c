/*
 * ctrl.c -- controller objects and the passive controller.
 */
#include "ctrl.h"

#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const axis_keys[] = { "heave", "pitch", "roll" };

#define S1(name, member, unit, help) { name, offsetof(Sensors, member), 1, NULL, unit, help }
#define SV(name, member, n, keys, unit, help) { name, offsetof(Sensors, member), n, keys, unit, help }
const SensorField sensor_fields[] = {
    S1("t", t, "s", "simulated time at the start of the step"),
    S1("dt", dt, "s", "simulation step"),
    S1("speed", speed, "m/s", "vehicle speed"),
    SV("cab_vel", cab_vel, 3, axis_keys, "m/s, rad/s", "cab heave (up +), pitch (nose up +), roll (left up +) velocity"),
    SV("cab_acc", cab_acc, 3, axis_keys, "m/s^2, rad/s^2", "cab accelerations, from the model (measured, not differentiated)"),
    SV("mount_travel", mount_travel, NMOUNT, NULL, "m", "mount deflection from static, compression +"),
    SV("mount_vel", mount_vel, NMOUNT, NULL, "m/s", "mount compression rate"),
    SV("mount_passive", mount_passive, NMOUNT, NULL, "N", "passive damper force at mount_vel"),
    SV("band_lo", band_lo, NMOUNT, NULL, "N", "lowest total damper force the actuator can give now"),
    SV("band_hi", band_hi, NMOUNT, NULL, "N", "highest total damper force the actuator can give now"),
    SV("tire_force", tire_force, NWHEEL, NULL, "N", "tire force, static load included"),
    SV("road", road, NWHEEL, NULL, "m", "road height under each wheel"),
    SV("road_ahead", road_ahead, 2, NULL, "m",
       "left, right track height vehicle.lookahead ahead of the front axle (the look-ahead sensor)"),
    SV("q", q, NQ, NULL, "m, rad", "all ten coordinates from static equilibrium"),
    SV("qd", qd, NQ, NULL, "m/s, rad/s", "their rates"),
    { NULL, 0, 0, NULL, NULL, NULL }
};

Ctrl *ctrl_new(const CtrlOps *ops, void *state, const char *name)
{
    Ctrl *c = calloc(1, sizeof *c);
    if (!c) return NULL;
    c->ops = ops;
    c->state = state;
    snprintf(c->name, sizeof c->name, "%s", name);
    return c;
}

void ctrl_free(Ctrl *c)
{
    if (!c) return;
    if (c->ops->free) c->ops->free(c);
    free(c);
}

void ctrl_reset(Ctrl *c)
{
    if (c->ops->reset) c->ops->reset(c);
}

static int passive_step(Ctrl *c, const Sensors *s, double u[NMOUNT])
{
    (void)c, (void)s;
    memset(u, 0, sizeof(double) * NMOUNT);
    return 0;
}

static const CtrlOps passive_ops = { passive_step, NULL, NULL, NULL };

Ctrl *ctrl_passive_new(void) { return ctrl_new(&passive_ops, NULL, "passive"); }

int ctrl_reads_sensors(const Ctrl *c) { return c->ops != &passive_ops; }
