/*
 * ctrl.c -- controller objects and the passive controller.
 */
#include "ctrl.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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

static const CtrlOps passive_ops = { passive_step, NULL, NULL };

Ctrl *ctrl_passive_new(void) { return ctrl_new(&passive_ops, NULL, "passive"); }
