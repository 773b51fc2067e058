/*
 * scenario.h -- everything one run needs, as plain data.
 *
 * A scenario is filled from defaults, then from a Lua table (src/lua), then
 * from `--set path=value`.  The sections table maps the dotted names of
 * SPEC 7 ("road.speed", "vehicle.cab_mass", "mpc.horizon") onto the C
 * structs, so every front end validates the same way.
 */
#ifndef CABLAB_SCENARIO_H
#define CABLAB_SCENARIO_H

#include "actuator.h"
#include "fields.h"
#include "params.h"
#include "mpc.h"
#include "pid.h"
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
    PidCfg pid;
    FuzzyPidCfg fuzzy_pid;
    MpcCfg mpc;
    int ncontrollers;
    char controllers[SCENARIO_MAX_CTRL][SCENARIO_CTRL_NAME];  /* built-in name or a .lua path */
} Scenario;

typedef struct ScenarioSection {
    const char *name;        /* "" for the top-level fields */
    const Field *fields;
    size_t offset;           /* of the section's struct in Scenario */
} ScenarioSection;

/* Ends with a row whose fields is NULL. */
extern const ScenarioSection scenario_sections[];

void scenario_default(Scenario *s);

/* Finds the section named `name` ("" = top level); NULL if there is none. */
const ScenarioSection *scenario_section(const char *name);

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
