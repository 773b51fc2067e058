/*
 * builtin.c -- the registry of built-in controllers.
 */
#include "builtin.h"

#include "mpc.h"
#include "pid.h"

#include <stdio.h>
#include <string.h>

typedef Ctrl *(*BuiltinMake)(const Scenario *s, const Model *m, char *err, size_t errlen);

static Ctrl *make_passive(const Scenario *s, const Model *m, char *err, size_t errlen)
{
    (void)s, (void)m;
    Ctrl *c = ctrl_passive_new();
    if (!c) snprintf(err, errlen, "out of memory");
    return c;
}

static Ctrl *make_pid(const Scenario *s, const Model *m, char *err, size_t errlen)
{
    return pid_new(&s->pid, m, err, errlen);
}

static Ctrl *make_fuzzy_pid(const Scenario *s, const Model *m, char *err, size_t errlen)
{
    return fuzzy_pid_new(&s->fuzzy_pid, m, err, errlen);
}

static Ctrl *make_mpc(const Scenario *s, const Model *m, char *err, size_t errlen)
{
    return mpc_new(&s->mpc, m, &s->actuator, s->dt, err, errlen);
}

static const struct { const char *name; BuiltinMake make; } builtins[] = {
    { "passive", make_passive },
    { "pid", make_pid },
    { "fuzzy_pid", make_fuzzy_pid },
    { "mpc", make_mpc },
};
#define NBUILTIN (sizeof builtins / sizeof builtins[0])

int builtin_is(const char *name)
{
    for (size_t i = 0; i < NBUILTIN; i++)
        if (strcmp(builtins[i].name, name) == 0) return 1;
    return 0;
}

const char *builtin_names(void)
{
    static char list[128];
    if (!list[0])
        for (size_t i = 0, used = 0; i < NBUILTIN && used < sizeof list; i++)
            used += (size_t)snprintf(list + used, sizeof list - used, "%s%s", i ? ", " : "", builtins[i].name);
    return list;
}

Ctrl *builtin_new(const char *name, const Scenario *s, const Model *m, char *err, size_t errlen)
{
    for (size_t i = 0; i < NBUILTIN; i++) {
        if (strcmp(builtins[i].name, name) != 0) continue;
        Ctrl *c = builtins[i].make(s, m, err, errlen);
        /* its settings are the scenario section of its name, if it has one */
        const ScenarioSection *sec = scenario_section(name);
        if (c) c->fp = field_hash_bytes(FIELD_HASH_SEED, name, strlen(name));
        if (c && sec) c->fp = field_hash(sec->fields, (const char *)s + sec->offset, c->fp);
        return c;
    }
    snprintf(err, errlen, "controllers: \"%.60s\" is neither a built-in controller (%s) nor a .lua file",
             name, builtin_names());
    return NULL;
}
