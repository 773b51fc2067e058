/*
 * builtin.h -- the registry of the controllers that come with cablab.
 *
 * One row per built-in controller: its name (also the scenario section of
 * its settings, "mpc" for mpc.horizon), its settings as a field table with
 * their defaults, how to make it, and the settings `cablab tune` varies when
 * told nothing else.  The scenario keeps each controller's settings as
 * opaque bytes in a slot of this table, so scenario.h knows no controller
 * and a new controller is one row here and its own files.  A controller's
 * figures for results (the MPC's solve times) come from its CtrlOps.emit.
 */
#ifndef CABLAB_BUILTIN_H
#define CABLAB_BUILTIN_H

#include <stddef.h>

#include "ctrl.h"
#include "fields.h"
#include "model.h"
#include "scenario.h"

typedef struct Builtin {
    const char *name;
    const char *summary;               /* one line, for help */
    const Field *fields;               /* its settings (NULL: none) */
    size_t cfg_size;                   /* bytes of its settings struct */
    void (*defaults)(void *cfg);       /* may be NULL when there are no settings */
    /* Makes it with settings cfg for truck m in scenario s (actuator, dt).
     * NULL with a message naming the field. */
    Ctrl *(*make)(const void *cfg, const Scenario *s, const Model *m, char *err, size_t errlen);
    const char *const *tunable;        /* --set paths tune varies by default, NULL-terminated; may be NULL */
} Builtin;

/* Ends with a row whose name is NULL; at most SCENARIO_MAX_BUILTIN rows. */
extern const Builtin builtin_ctrls[];

/* The row named name, or NULL. */
const Builtin *builtin_find(const char *name);

/* 1 if name is a built-in controller ("passive", "pid", ...). */
int builtin_is(const char *name);

/* A comma-separated list of the built-in names, for messages. */
const char *builtin_names(void);

/* Makes the built-in controller `name` with the scenario's settings for a
 * truck m, and sets its fingerprint.  NULL with a message when the name is
 * unknown or its settings are inconsistent. */
Ctrl *builtin_new(const char *name, const Scenario *s, const Model *m, char *err, size_t errlen);

#endif
