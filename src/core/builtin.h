/*
 * builtin.h -- the controllers that come with cablab, made by name.
 *
 * The scripting layer asks here for every controller name that is not a
 * .lua file, so the list of built-ins lives in one place.
 */
#ifndef CABLAB_BUILTIN_H
#define CABLAB_BUILTIN_H

#include <stddef.h>

#include "ctrl.h"
#include "model.h"
#include "scenario.h"

/* 1 if name is a built-in controller ("passive", "pid", ...). */
int builtin_is(const char *name);

/* A comma-separated list of the built-in names, for messages. */
const char *builtin_names(void);

/* Makes the built-in controller `name` with the scenario's settings for a
 * truck m.  NULL with a message when the name is unknown or its settings
 * are inconsistent. */
Ctrl *builtin_new(const char *name, const Scenario *s, const Model *m, char *err, size_t errlen);

#endif
