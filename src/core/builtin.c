/*
 * builtin.c -- see builtin.h.
 */
#include "builtin.h"

#include "mpc.h"
#include "pid.h"

#include <assert.h>
#include <stdio.h>
#include <string.h>

static Ctrl *make_passive(const void *cfg, const Model *m, const ActuatorCfg *act, double dt, char *err, size_t errlen)
{
    (void)cfg, (void)m, (void)act, (void)dt;
    Ctrl *c = ctrl_passive_new();
    if (!c) snprintf(err, errlen, "out of memory");
    return c;
}

static Ctrl *make_pid(const void *cfg, const Model *m, const ActuatorCfg *act, double dt, char *err, size_t errlen)
{
    (void)act, (void)dt;
    return pid_new(cfg, m, err, errlen);
}

static Ctrl *make_fuzzy_pid(const void *cfg, const Model *m, const ActuatorCfg *act, double dt, char *err, size_t errlen)
{
    (void)act, (void)dt;
    return fuzzy_pid_new(cfg, m, err, errlen);
}

static Ctrl *make_mpc(const void *cfg, const Model *m, const ActuatorCfg *act, double dt, char *err, size_t errlen)
{
    return mpc_new(cfg, m, act, dt, err, errlen);
}

static void pid_defaults(void *cfg) { pid_cfg_default(cfg); }
static void fuzzy_pid_defaults(void *cfg) { fuzzy_pid_cfg_default(cfg); }
static void mpc_defaults(void *cfg) { mpc_cfg_default(cfg); }

/* What tune varies: the gains on velocity and acceleration of the PID
 * loops; the MPC's weights on cab acceleration and velocity against force. */
static const char *const pid_tunable[] = { "pid.kp", "pid.kd", NULL };
static const char *const fuzzy_pid_tunable[] = { "fuzzy_pid.kp", "fuzzy_pid.kd", NULL };
static const char *const mpc_tunable[] = { "mpc.q_acc", "mpc.q_vel", "mpc.r", NULL };

const Builtin builtin_ctrls[] = {
    { "passive", "the passive dampers, no request", NULL, 0, NULL, make_passive, NULL },
    { "pid", "three PID loops (heave, pitch, roll) and a weighted allocation", pid_fields, sizeof(PidCfg),
      pid_defaults, make_pid, pid_tunable },
    { "fuzzy_pid", "the PID loops with gains scheduled by Mamdani inference", fuzzy_pid_fields,
      sizeof(FuzzyPidCfg), fuzzy_pid_defaults, make_fuzzy_pid, fuzzy_pid_tunable },
    { "mpc", "model predictive control along its last plan, semi-active band over the horizon", mpc_fields,
      sizeof(MpcCfg), mpc_defaults, make_mpc, mpc_tunable },
    { NULL, NULL, NULL, 0, NULL, NULL, NULL }
};

static_assert(sizeof(PidCfg) <= BUILTIN_CFG_BYTES && sizeof(FuzzyPidCfg) <= BUILTIN_CFG_BYTES &&
                  sizeof(MpcCfg) <= BUILTIN_CFG_BYTES,
              "a controller's settings must fit a scenario slot: raise BUILTIN_CFG_BYTES");
static_assert(sizeof builtin_ctrls / sizeof builtin_ctrls[0] - 1 <= BUILTIN_MAX,
              "more built-in controllers than scenario slots: raise BUILTIN_MAX");

const Builtin *builtin_find(const char *name)
{
    for (const Builtin *b = builtin_ctrls; b->name; b++)
        if (strcmp(b->name, name) == 0) return b;
    return NULL;
}

int builtin_is(const char *name) { return builtin_find(name) != NULL; }

const char *builtin_names(void)
{
    static char list[128];
    if (!list[0])
        for (size_t i = 0, used = 0; builtin_ctrls[i].name && used < sizeof list; i++)
            used += (size_t)snprintf(list + used, sizeof list - used, "%s%s", i ? ", " : "", builtin_ctrls[i].name);
    return list;
}

Ctrl *builtin_make(const Builtin *b, const void *cfg, const Model *m, const ActuatorCfg *act, double dt, char *err,
                   size_t errlen)
{
    Ctrl *c = b->make(cfg, m, act, dt, err, errlen);
    if (!c) return NULL;
    c->fp = field_hash_bytes(FIELD_HASH_SEED, b->name, strlen(b->name));
    if (b->fields) c->fp = field_hash(b->fields, cfg, c->fp);
    return c;
}
