/*
 * luactrl.h -- a controller written in Lua (a cablab.controller table),
 * behind the core's CtrlOps interface (for the files of the scripting
 * layer; the app reaches it through script_make_ctrl).
 *
 * Thread rules: a Lua controller steps on the thread that owns its Script.
 */
#ifndef CABLAB_LUACTRL_H
#define CABLAB_LUACTRL_H

#include <lua.h>

#include "ctrl.h"

/* The controller described by the cablab.controller table at ctrl_idx of L
 * (an instance loaded for this lane), with self.params already merged; the
 * file names it in messages.  Calls init.  Runs inside a protected call:
 * raises on failure. */
Ctrl *luactrl_new(lua_State *L, int ctrl_idx, const char *name, const char *file);

/* A controller that leaves its state (handed to a Sim outside it) keeps its
 * Script alive; one that a cablab.run inside the state made must not, or
 * the state and the controller would hold each other for ever.  No-op for
 * built-in controllers. */
void luactrl_retain(Ctrl *c);

/* 1 while a Lua controller's step runs on this thread. */
int luactrl_in_step(void);

#endif
