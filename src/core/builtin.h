/*
 * builtin.h -- the registry of the controllers that come with cablab.
 *
 * One row per built-in controller: its name (also the scenario section of
 * its settings, "mpc" for mpc.horizon), its settings as a field table with
 * their defaults, how to make it, and the settings `cablab tune` varies when
 * told nothing else.  The scenario keeps each controller's settings as
 * opaque bytes in a slot of this table, so scenario.h knows no controller
 * and a new controller is one row here and its own files.  The registry
 * knows no scenario: scenario.c reads it, not the other way round.  A controller's
 * figures for results (the MPC's solve times) come from its CtrlOps.emit.
 */
#ifndef CABLAB_BUILTIN_H
#define CABLAB_BUILTIN_H

#include <stddef.h>

#include "actuator.h"
#include "ctrl.h"
#include "fields.h"
#include "model.h"

/* Slots a scenario keeps for the built-in controllers' settings: room for
 * more than today's four, each larger than the largest settings struct
 * (checked in builtin.c). */
#define BUILTIN_MAX 8
#define BUILTIN_CFG_BYTES 1024

typedef struct Builtin {
    const char *name;
    const char *summary;               /* one line, for help */
    const Field *fields;               /* its settings (NULL: none) */
    size_t cfg_size;                   /* bytes of its settings struct */
    void (*defaults)(void *cfg);       /* may be NULL when there are no settings */
    /* Makes it with settings cfg for truck m, its actuators act and the
     * step dt [s].  NULL with a message naming the field. */
    Ctrl *(*make)(const void *cfg, const Model *m, const ActuatorCfg *act, double dt, char *err, size_t errlen);
    const char *const *tunable;        /* --set paths tune varies by default, NULL-terminated; may be NULL */
} Builtin;

/* Ends with a row whose name is NULL; at most BUILTIN_MAX rows. */
extern const Builtin builtin_ctrls[];

/* The row named name, or NULL. */
const Builtin *builtin_find(const char *name);

/* 1 if name is a built-in controller ("passive", "pid", ...). */
int builtin_is(const char *name);

/* A comma-separated list of the built-in names, for messages.  The list
 * is a static that the first call fills, so that call must not race
 * another: cablab calls it from the thread that reads scenarios (a
 * scenario_ctrl_new of an unknown name, a help text); once filled it may
 * be read from any thread. */
const char *builtin_names(void);

/* Makes the controller of row b with its settings cfg (b->cfg_size bytes,
 * NULL when b has no fields) through b->make, and sets its fingerprint
 * (the name and the settings).  NULL with make's message when the settings
 * are inconsistent.  scenario_ctrl_new finds b and cfg by name. */
Ctrl *builtin_make(const Builtin *b, const void *cfg, const Model *m, const ActuatorCfg *act, double dt, char *err,
                   size_t errlen);

#endif
