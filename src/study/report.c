/*
 * report.c -- see report.h.
 */
#include "report.h"

#include <math.h>
#include <string.h>

#include "status.h"
#include "json.h"


void report_table(FILE *f, Sim *sim, ReportSets sets)
{
    const Scenario *s = sim_scenario(sim);
    int n = sim_nlanes(sim), ref = sim_passive_lane(sim);
    MetricsResult res[SIM_MAX_LANES];
    for (int i = 0; i < n; i++) metrics_result(&sim_lane(sim, i)->metrics, &res[i]);

    fprintf(f, "%s\n", s->name);
    char road[256];
    fprintf(f, "road: %s", road_describe(&s->road, road, sizeof road));
    fprintf(f, "; %g s at dt %g s, settle %g s\n", sim_time(sim), s->dt, s->settle);
    if (sets.n) {
        fputs("overrides:", f);
        for (int i = 0; i < sets.n; i++) fprintf(f, " %s", sets.sets[i]);
        fputc('\n', f);
    }
    fputc('\n', f);
    int faulted = 0;
    fprintf(f, "%-20s", "");
    for (int i = 0; i < n; i++) {
        const Lane *l = sim_lane(sim, i);
        char head[80];
        /* a lane that fell back to passive is marked: its figures are not all its own */
        snprintf(head, sizeof head, "%.*s%s", l->fallback ? 14 : 16, l->ctrl->name, l->fallback ? " !" : "");
        faulted |= l->fallback;
        fprintf(f, "  %-16.16s", head);
    }
    fputc('\n', f);
    for (const MetricsField *row = metrics_fields; row->key; row++) {
        if (!row->label) continue;
        /* the best is marked only where the lanes differ: every lane at 0
         * bump-stop hits is not a result; lanes that tie for it share it */
        double lo = INFINITY, hi = -INFINITY;
        for (int i = 0; i < n; i++) {
            lo = fmin(lo, metrics_value(row, &res[i]));
            hi = fmax(hi, metrics_value(row, &res[i]));
        }
        int mark = row->lower_is_better && n > 1 && lo < hi && hi > METRICS_ROUND_OFF;
        fprintf(f, "%-20s", row->label);
        for (int i = 0; i < n; i++) {
            char cell[48], num[24], change[16];
            double v = metrics_value(row, &res[i]);
            snprintf(num, sizeof num, row->fmt, v);
            double red = ref >= 0 ? metrics_reduction_pct(v, metrics_value(row, &res[ref])) : NAN;
            metrics_change_text(change, sizeof change, red);
            if (row->reduction && i != ref && isfinite(red))
                snprintf(cell, sizeof cell, "%s %s", num, change);
            else
                snprintf(cell, sizeof cell, "%s", num);
            fprintf(f, "  %-15.15s%c", cell, mark && v == lo ? '*' : ' ');
        }
        fputc('\n', f);
    }
    if (faulted) fputs("! the controller faulted and its lane ran passive from then on (see the warnings)\n", f);
}

int report_faults(FILE *f, Sim *sim)
{
    int count = 0;
    for (int i = 0; i < sim_nlanes(sim); i++) {
        const Lane *l = sim_lane(sim, i);
        for (int k = 0; k < l->nfaults; k++, count++) fprintf(f, "cablab: warning: %s\n", l->faults[k].msg);
    }
    return count;
}

/* ---- Emit over Json ---------------------------------------------------- */

static void je_key(Emit *e, const char *key)
{
    if (key) json_key(e->ud, key);
}

static void je_open(Emit *e, const char *key, int is_array)
{
    je_key(e, key);
    if (is_array) json_array(e->ud);
    else json_object(e->ud);
}

static void je_close(Emit *e) { json_end(e->ud); }

static void je_num(Emit *e, const char *key, double v)
{
    je_key(e, key);
    json_num(e->ud, v);
}

static void je_str(Emit *e, const char *key, const char *s)
{
    je_key(e, key);
    json_str(e->ud, s);
}

static void je_bool(Emit *e, const char *key, int v)
{
    je_key(e, key);
    json_bool(e->ud, v);
}

void report_json_emit(Emit *e, Json *j)
{
    *e = (Emit){ j, je_open, je_close, je_num, je_str, je_bool };
}

void report_json_doc(Json *j, Sim *sim, const char *diverged, ReportSets sets)
{
    const Scenario *s = sim_scenario(sim);
    const char *const *classes = field_find(road_fields, "class")->choices;
    int cls = road_cfg_class(&s->road);
    Emit e;

    report_json_emit(&e, j);
    json_object(j);
    json_kstr(j, "cablab", CABLAB_VERSION);
    json_key(j, "scenario");
    json_object(j);
    json_kstr(j, "name", s->name);
    json_kstr(j, "file", s->file);
    json_knum(j, "duration", s->duration);
    json_knum(j, "dt", s->dt);
    json_knum(j, "settle", s->settle);
    json_key(j, "road");
    json_object(j);
    json_kstr(j, "kind", road_kind_of(&s->road)->name);
    /* the class the road's G_q lies in; a road without the random profile
     * (a bump road) has none */
    json_key(j, "class");
    if (cls >= 0) json_str(j, classes[cls]);
    else json_null(j);
    json_knum(j, "gq_n0", road_cfg_gq(&s->road));
    json_knum(j, "speed", s->road.speed);
    json_kint(j, "seed", s->road.seed);
    json_end(j);
    json_key(j, "overrides");
    json_array(j);
    for (int i = 0; i < sets.n; i++) json_str(j, sets.sets[i]);
    json_end(j);
    json_key(j, "settings");
    json_object(j);
    const ScenarioSection *sec;
    for (int i = 0; (sec = scenario_section_at(i)); i++) {
        if (!*sec->name) continue;          /* the top level is written above */
        e.open(&e, sec->name, 0);
        field_emit(&e, sec->fields, (const char *)s + sec->offset);
        e.close(&e);
    }
    json_end(j);
    json_end(j);
    json_knum(j, "simulated_s", sim_time(sim));
    if (diverged) json_kstr(j, "error", diverged);
    json_key(j, "results");
    json_array(j);
    for (int i = 0; i < sim_nlanes(sim); i++) sim_emit_lane(sim, i, &e);
    json_end(j);
    json_end(j);
}

void report_json(FILE *f, Sim *sim, const char *diverged, ReportSets sets)
{
    Json j;
    json_init(&j, f);
    report_json_doc(&j, sim, diverged, sets);
    fputc('\n', f);
}
