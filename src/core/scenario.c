/*
 * scenario.c -- scenario defaults, dotted-path assignment and checks.
 */
#include "scenario.h"

#include "builtin.h"

#include <stddef.h>
#include <stdio.h>
#include <string.h>
#include <strings.h>

void scenario_default(Scenario *s)
{
    memset(s, 0, sizeof *s);
    snprintf(s->name, sizeof s->name, "unnamed scenario");
    s->duration = 30;
    s->dt = 0.001;
    s->settle = 1;
    road_cfg_default(&s->road);
    params_default(&s->vehicle);
    actuator_cfg_default(&s->actuator);
    for (int i = 0; builtin_ctrls[i].name; i++)
        if (builtin_ctrls[i].defaults) builtin_ctrls[i].defaults(s->ctrl_cfg[i].bytes);
}

static const Field top_fields[] = {
    { "name", FIELD_STR, offsetof(Scenario, name), sizeof ((Scenario *)0)->name, 0, 0, NULL, "", "shown in tables and the TUI" },
    { "duration", FIELD_NUM, offsetof(Scenario, duration), 1, 0.01, 86400, NULL, "s", "simulated time" },
    /* the upper limit is loose on purpose: sim_new explains a dt that cannot
     * resolve the model's fastest mode */
    { "dt", FIELD_NUM, offsetof(Scenario, dt), 1, 1e-5, 0.1, NULL, "s", "integration step" },
    { "settle", FIELD_NUM, offsetof(Scenario, settle), 1, 0, 3600, NULL, "s", "time before metrics count" },
    { 0 }
};

static const ScenarioSection base_sections[] = {
    { "", top_fields, 0 },
    { "road", road_fields, offsetof(Scenario, road) },
    { "vehicle", params_fields, offsetof(Scenario, vehicle) },
    { "actuator", actuator_fields, offsetof(Scenario, actuator) },
};
#define NBASE ((int)(sizeof base_sections / sizeof base_sections[0]))

/* The controllers' sections, from the registry: the same for the whole
 * program, so built once (by the first caller, before any thread starts:
 * every front end reads a scenario first). */
static ScenarioSection ctrl_sections[BUILTIN_MAX];
static int nctrl_sections = -1;

static void build_ctrl_sections(void)
{
    nctrl_sections = 0;
    for (int i = 0; builtin_ctrls[i].name; i++)
        if (builtin_ctrls[i].fields)
            ctrl_sections[nctrl_sections++] = (ScenarioSection){
                builtin_ctrls[i].name, builtin_ctrls[i].fields,
                offsetof(Scenario, ctrl_cfg) + (size_t)i * sizeof ((Scenario *)0)->ctrl_cfg[0] };
}

const ScenarioSection *scenario_section_at(int i)
{
    if (nctrl_sections < 0) build_ctrl_sections();
    if (i < 0) return NULL;
    if (i < NBASE) return &base_sections[i];
    return i - NBASE < nctrl_sections ? &ctrl_sections[i - NBASE] : NULL;
}

const ScenarioSection *scenario_section(const char *name)
{
    const ScenarioSection *sec;
    for (int i = 0; (sec = scenario_section_at(i)); i++)
        if (strcmp(sec->name, name) == 0) return sec;
    return NULL;
}

const void *scenario_ctrl_cfg_const(const Scenario *s, const char *name)
{
    const Builtin *b = builtin_find(name);
    return b && b->fields ? s->ctrl_cfg[b - builtin_ctrls].bytes : NULL;
}

void *scenario_ctrl_cfg(Scenario *s, const char *name) { return (void *)scenario_ctrl_cfg_const(s, name); }

int scenario_ctrl_check(const char *name, char *err, size_t errlen)
{
    size_t n = strlen(name), k = strlen(".lua");
    if (builtin_find(name) || (n > k && strcmp(name + n - k, ".lua") == 0)) return 0;
    FieldSuggest sg = { name, NULL, 0 };
    for (const Builtin *b = builtin_ctrls; b->name; b++)
        if (strcasecmp(b->name, name) == 0) sg.best = b->name, sg.dist = 0;   /* PID: pid, the closest */
        else field_suggest(&sg, b->name);
    snprintf(err, errlen, "unknown controller \"%.60s\"%s%s%s (built in: %s; or a plugin's .lua file)", name,
             sg.best ? "; did you mean " : "", sg.best ? sg.best : "", sg.best ? "?" : "", builtin_names());
    return -1;
}

Ctrl *scenario_ctrl_new(const Scenario *s, const char *name, const Model *m, char *err, size_t errlen)
{
    const Builtin *b = builtin_find(name);
    char why[256];
    if (!b) {
        if (scenario_ctrl_check(name, why, sizeof why) == 0)
            snprintf(why, sizeof why, "\"%.60s\" is a plugin, not a built-in controller", name);
        snprintf(err, errlen, "controllers: %s", why);
        return NULL;
    }
    return builtin_make(b, scenario_ctrl_cfg_const(s, name), m, &s->actuator, s->dt, err, errlen);
}

/* "--set road.speeed: unknown setting (did you mean road.speed?)": the
 * field of a known section, or the section, closest to what was typed. */
static void unknown_setting(const char *path, const char *section, const ScenarioSection *sec, const char *key,
                            char *err, size_t errlen)
{
    FieldSuggest sg = { sec ? key : section, NULL, 0 };
    const ScenarioSection *c;
    if (sec)
        for (const Field *f = sec->fields; f->name; f++) field_suggest(&sg, f->name);
    else
        for (int i = 0; (c = scenario_section_at(i)); i++) field_suggest(&sg, c->name);
    if (sg.best && sec)
        snprintf(err, errlen, "--set %s: unknown setting (did you mean %s%s%s?); `cablab fields` lists them all",
                 path, section, *section ? "." : "", sg.best);
    else if (sg.best)
        snprintf(err, errlen, "--set %s: unknown section (did you mean %s.%s?); `cablab fields` lists them all",
                 path, sg.best, key);
    else
        snprintf(err, errlen, "--set %s: unknown setting; `cablab fields` lists them all (a plugin's parameters "
                 "are STEM.NAME, e.g. skyhook.c_sky)", path);
}

/* "controllers=passive,mpc,plugins/skyhook.lua": the list replaced whole,
 * and only if every name fits. */
static int set_controllers(Scenario *s, const char *list, char *err, size_t errlen)
{
    Scenario tmp = *s;
    char buf[SCENARIO_MAX_CTRL * SCENARIO_CTRL_NAME];
    if (strlen(list) >= sizeof buf) {
        snprintf(err, errlen, "--set controllers: the list is too long");
        return -1;
    }
    strcpy(buf, list);
    tmp.ncontrollers = 0;
    for (char *save = NULL, *name = strtok_r(buf, ",", &save); name; name = strtok_r(NULL, ",", &save))
        if (scenario_add_controller(&tmp, name, err, errlen)) return -1;
    if (tmp.ncontrollers == 0) {
        snprintf(err, errlen, "--set controllers: name at least one, e.g. controllers=passive,mpc");
        return -1;
    }
    memcpy(s->controllers, tmp.controllers, sizeof s->controllers);
    s->ncontrollers = tmp.ncontrollers;
    return 0;
}

int scenario_set_text(Scenario *s, const char *assignment, char *err, size_t errlen)
{
    char path[128], section[64] = "", prefix[80];
    const ScenarioSection *sec = NULL;
    const char *eq = strchr(assignment, '=');
    if (!eq || eq == assignment || (size_t)(eq - assignment) >= sizeof path) {
        snprintf(err, errlen, "--set %.60s: expected key=value, e.g. road.speed=12", assignment);
        return -1;
    }
    memcpy(path, assignment, (size_t)(eq - assignment));
    path[eq - assignment] = 0;
    if (strcmp(path, "controllers") == 0) return set_controllers(s, eq + 1, err, errlen);
    const char *dot = strchr(path, '.'), *key = path;
    section[0] = 0;
    if (dot) {
        if ((size_t)(dot - path) >= sizeof section) goto unknown;
        memcpy(section, path, (size_t)(dot - path));
        section[dot - path] = 0;
        key = dot + 1;
    }
    sec = scenario_section(section);
    const Field *f = sec ? field_find(sec->fields, key) : NULL;
    if (!f) goto unknown;
    snprintf(prefix, sizeof prefix, "%s%s", section, *section ? "." : "");
    return field_set_text(f, (char *)s + sec->offset, eq + 1, prefix, err, errlen);
unknown:
    unknown_setting(path, section, sec, key, err, errlen);
    return -1;
}

int scenario_add_controller(Scenario *s, const char *name, char *err, size_t errlen)
{
    if (!*name || strlen(name) >= SCENARIO_CTRL_NAME) {
        snprintf(err, errlen, "controllers: a controller name must be 1 to %d characters", SCENARIO_CTRL_NAME - 1);
        return -1;
    }
    for (int i = 0; i < s->ncontrollers; i++)
        if (strcmp(s->controllers[i], name) == 0) {
            snprintf(err, errlen, "controllers: \"%.60s\" is listed twice", name);
            return -1;
        }
    if (s->ncontrollers == SCENARIO_MAX_CTRL) {
        snprintf(err, errlen, "controllers: at most %d controllers per run", SCENARIO_MAX_CTRL);
        return -1;
    }
    snprintf(s->controllers[s->ncontrollers++], SCENARIO_CTRL_NAME, "%s", name);
    return 0;
}

void scenario_fill_controllers(Scenario *s)
{
    if (s->ncontrollers == 0) snprintf(s->controllers[s->ncontrollers++], SCENARIO_CTRL_NAME, "passive");
}

int scenario_check(const Scenario *s, char *err, size_t errlen)
{
    const char *msg = params_check(&s->vehicle);
    if (!msg) msg = actuator_cfg_check(&s->actuator);
    if (msg) {
        snprintf(err, errlen, "%s", msg);
        return -1;
    }
    if (s->settle >= s->duration) {
        snprintf(err, errlen, "settle: %g s leaves nothing to measure in a %g s run", s->settle, s->duration);
        return -1;
    }
    return 0;
}
