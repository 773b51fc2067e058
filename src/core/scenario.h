/*
 * scenario.h -- everything one run needs, as plain data.
 *
 * A scenario is filled from defaults, then from a Lua table (src/lua), then
 * from `--set path=value`.  The sections map the dotted names
 * ("road.speed", "vehicle.cab_mass", "mpc.horizon") onto the C structs, so
 * every front end validates the same way.  The built-in controllers'
 * settings are opaque slots here, one per row of the registry (builtin.h),
 * which gives their sections.
 */
#ifndef CABLAB_SCENARIO_H
#define CABLAB_SCENARIO_H

#include <stddef.h>

#include "actuator.h"
#include "builtin.h"
#include "fields.h"
#include "params.h"
#include "road.h"

#define SCENARIO_MAX_CTRL 9
#define SCENARIO_CTRL_NAME 256

typedef struct Scenario {
    char name[128];
    char file[1024];                /* where it was loaded from ("" if built in) */
    double duration, dt, settle;    /* [s] */
    RoadCfg road;
    Params vehicle;
    ActuatorCfg actuator;
    union {
        max_align_t align;
        unsigned char bytes[BUILTIN_CFG_BYTES];
    } ctrl_cfg[BUILTIN_MAX];  /* builtin_ctrls[i]'s settings in slot i */
    int ncontrollers;
    char controllers[SCENARIO_MAX_CTRL][SCENARIO_CTRL_NAME];  /* built-in name or a .lua path */
} Scenario;

typedef struct ScenarioSection {
    const char *name;        /* "" for the top-level fields */
    const Field *fields;
    size_t offset;           /* of the section's struct in Scenario */
} ScenarioSection;

void scenario_default(Scenario *s);

/* The i-th section: the top level (""), road, vehicle, actuator, then one
 * per built-in controller with settings; NULL past the last.  The
 * controllers' sections are built from the registry by the first call of
 * this or scenario_section (scenario_default does not): every front end
 * reads a scenario first, on its main thread, before any worker thread
 * starts, and a program of its own must do the same; after that any
 * thread may call them. */
const ScenarioSection *scenario_section_at(int i);

/* Finds the section named `name` ("" = top level); NULL if there is none. */
const ScenarioSection *scenario_section(const char *name);

/* The settings of built-in controller `name` in s (an MpcCfg for "mpc"),
 * NULL when there is no such controller. */
void *scenario_ctrl_cfg(Scenario *s, const char *name);
const void *scenario_ctrl_cfg_const(const Scenario *s, const char *name);

/* 0 when name can be a controller: a built-in one, or a plugin's .lua
 * file (whether it exists, loading it tells).  Else -1 with "unknown
 * controller "PID"; did you mean pid? (built in: ...)" in err: the one check
 * of a name, for every command that takes one. */
int scenario_ctrl_check(const char *name, char *err, size_t errlen);

/* Makes the built-in controller `name` with s's settings, actuators and
 * step for a truck m, its fingerprint set (builtin_make).  NULL with a
 * message when the name is unknown (scenario_ctrl_check's, after
 * "controllers: ") or its settings are inconsistent. */
Ctrl *scenario_ctrl_new(const Scenario *s, const char *name, const Model *m, char *err, size_t errlen);

/* Applies one `path=value` assignment ("road.speed=12", "duration=60").
 * Returns 0, or -1 with a message naming the path. */
int scenario_set_text(Scenario *s, const char *assignment, char *err, size_t errlen);

/* Appends a controller by name; -1 (message) when the list is full or the
 * name is empty or repeated. */
int scenario_add_controller(Scenario *s, const char *name, char *err, size_t errlen);

/* An empty controller list means the passive truck alone. */
void scenario_fill_controllers(Scenario *s);

/* Checks what single fields cannot: settle < duration, the vehicle, the
 * actuator.  Returns 0, or -1 with a message. */
int scenario_check(const Scenario *s, char *err, size_t errlen);

#endif
