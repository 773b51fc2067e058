/*
 * report.c -- see report.h.
 */
#include "report.h"

#include <math.h>
#include <string.h>

#include "cli.h"
#include "json.h"
#include "mpc.h"

static const char *const class_names = "ABCDEFGH";

/* Below this a passive figure is round-off, not motion (a flat road's roll):
 * no reduction is shown against it. */
#define REF_EPS 1e-9

/* Reduction in % against the passive value, NAN when there is none. */
static double reduction(double v, double passive)
{
    return passive > REF_EPS ? metrics_reduction_pct(v, passive) : NAN;
}

/* The lane named "passive", the reference of the reductions; -1 if none. */
static int passive_lane(Sim *sim)
{
    for (int i = 0; i < sim_nlanes(sim); i++)
        if (strcmp(sim_lane(sim, i)->ctrl->name, "passive") == 0) return i;
    return -1;
}

typedef struct Row {
    const char *label;
    double (*get)(const MetricsResult *r);
    const char *fmt;
    int lower_is_better;
    int reduction;          /* show % against passive */
} Row;

static double g_heave(const MetricsResult *r) { return r->rms[0]; }
static double g_pitch(const MetricsResult *r) { return r->rms[1]; }
static double g_roll(const MetricsResult *r) { return r->rms[2]; }
static double g_wk(const MetricsResult *r) { return r->wrms[0]; }
static double g_wep(const MetricsResult *r) { return r->wrms[1]; }
static double g_wer(const MetricsResult *r) { return r->wrms[2]; }
static double g_vdv(const MetricsResult *r) { return r->vdv[0]; }
static double g_travel(const MetricsResult *r) { return r->mount_travel_max_mm; }
static double g_hits(const MetricsResult *r) { return r->bumpstop_hits; }
static double g_tire(const MetricsResult *r) { return r->tire_load_ratio_max; }
static double g_lift(const MetricsResult *r) { return r->liftoffs; }
static double g_clip(const MetricsResult *r) { return 100 * r->clip_fraction; }
static double g_step(const MetricsResult *r) { return r->step_us_mean; }

static const Row rows[] = {
    { "heave rms     m/s^2", g_heave, "%.4f", 1, 1 },
    { "pitch rms   rad/s^2", g_pitch, "%.4f", 1, 1 },
    { "roll  rms   rad/s^2", g_roll, "%.4f", 1, 1 },
    { "heave Wk      m/s^2", g_wk, "%.4f", 1, 1 },
    { "pitch We    rad/s^2", g_wep, "%.4f", 1, 1 },
    { "roll  We    rad/s^2", g_wer, "%.4f", 1, 1 },
    { "heave VDV  m/s^1.75", g_vdv, "%.4f", 1, 1 },
    { "travel max       mm", g_travel, "%.2f", 1, 0 },
    { "bump-stop hits     ", g_hits, "%.0f", 1, 0 },
    { "tire load max/stat ", g_tire, "%.3f", 1, 0 },
    { "lift-offs          ", g_lift, "%.0f", 1, 0 },
    { "clipped           %", g_clip, "%.1f", 0, 0 },
    { "step time        us", g_step, "%.2f", 0, 0 },
};
#define NROWS (sizeof rows / sizeof rows[0])

void report_table(FILE *f, Sim *sim)
{
    const Scenario *s = sim_scenario(sim);
    int n = sim_nlanes(sim), ref = passive_lane(sim);
    MetricsResult res[SIM_MAX_LANES];
    for (int i = 0; i < n; i++) metrics_result(&sim_lane(sim, i)->metrics, &res[i]);

    fprintf(f, "%s\n", s->name);
    if (s->road.kind == ROAD_BUMP)
        fprintf(f, "road: bump %.3f m high, %.2f m long, %.1f m/s", s->road.height, s->road.length, s->road.speed);
    else
        fprintf(f, "road: ISO 8608 class %c, G_q(n0) %.3g m^3, %.1f m/s, seed %d", class_names[s->road.cls],
                road_cfg_gq(&s->road), s->road.speed, s->road.seed);
    fprintf(f, "; %g s at dt %g s, settle %g s\n\n", sim_time(sim), s->dt, s->settle);
    fprintf(f, "%-20s", "");
    for (int i = 0; i < n; i++) fprintf(f, "  %-16.16s", sim_lane(sim, i)->ctrl->name);
    fputc('\n', f);
    for (size_t r = 0; r < NROWS; r++) {
        int best = -1;
        for (int i = 0; i < n && rows[r].lower_is_better; i++)
            if (best < 0 || rows[r].get(&res[i]) < rows[r].get(&res[best])) best = i;
        fprintf(f, "%-20s", rows[r].label);
        for (int i = 0; i < n; i++) {
            char cell[40], num[24];
            double v = rows[r].get(&res[i]);
            snprintf(num, sizeof num, rows[r].fmt, v);
            double red = ref >= 0 ? reduction(v, rows[r].get(&res[ref])) : NAN;
            if (rows[r].reduction && i != ref && isfinite(red))
                snprintf(cell, sizeof cell, "%s %+.0f%%", num, -red);
            else
                snprintf(cell, sizeof cell, "%s", num);
            fprintf(f, "  %-15.15s%c", cell, i == best && n > 1 ? '*' : ' ');
        }
        fputc('\n', f);
    }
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

static void json_axes(Json *j, const char *key, const double v[3], const char *const names[3])
{
    json_key(j, key);
    json_object(j);
    for (int r = 0; r < 3; r++) json_knum(j, names[r], v[r]);
    json_end(j);
}

void report_qp_fields(Json *j, const MpcStats *ms)
{
    json_kint(j, "solves", ms->solves);
    json_kint(j, "fallbacks", ms->fallbacks);
    json_kint(j, "capped", ms->capped);
    json_knum(j, "median_us", ms->us_median);
    json_knum(j, "p99_us", ms->us_p99);
    json_knum(j, "max_us", ms->us_max);
    json_knum(j, "mean_us", ms->us_mean);
    json_knum(j, "iterations_mean", ms->iterations_mean);
    json_knum(j, "cold_max_us", ms->cold_us_max);
}

void report_json(FILE *f, Sim *sim, const char *diverged)
{
    static const char *const axes[3] = { "heave", "pitch", "roll" };
    static const char *const kinds[] = { "iso8608", "bump" };
    const Scenario *s = sim_scenario(sim);
    int ref = passive_lane(sim);
    MetricsResult pr;
    char cls[2] = { class_names[s->road.cls], 0 };
    Json j;
    if (ref >= 0) metrics_result(&sim_lane(sim, ref)->metrics, &pr);

    json_init(&j, f);
    json_object(&j);
    json_kstr(&j, "cablab", CABLAB_VERSION_STRING);
    json_key(&j, "scenario");
    json_object(&j);
    json_kstr(&j, "name", s->name);
    json_kstr(&j, "file", s->file);
    json_knum(&j, "duration", s->duration);
    json_knum(&j, "dt", s->dt);
    json_knum(&j, "settle", s->settle);
    json_key(&j, "road");
    json_object(&j);
    json_kstr(&j, "kind", kinds[s->road.kind]);
    /* a class only describes a random road whose G_q it set */
    json_key(&j, "class");
    if (s->road.kind == ROAD_ISO8608 && s->road.gq == 0) json_str(&j, cls);
    else json_null(&j);
    json_knum(&j, "gq_n0", road_cfg_gq(&s->road));
    json_knum(&j, "speed", s->road.speed);
    json_kint(&j, "seed", s->road.seed);
    json_end(&j);
    json_end(&j);
    json_knum(&j, "simulated_s", sim_time(sim));
    if (diverged) json_kstr(&j, "error", diverged);
    json_key(&j, "results");
    json_array(&j);
    for (int i = 0; i < sim_nlanes(sim); i++) {
        const Lane *l = sim_lane(sim, i);
        MetricsResult r;
        MpcStats ms;
        metrics_result(&l->metrics, &r);
        json_object(&j);
        json_kstr(&j, "controller", l->ctrl->name);
        json_axes(&j, "rms", r.rms, axes);
        json_axes(&j, "peak", r.peak, axes);
        if (ref >= 0) {
            double red[3];
            for (int a = 0; a < 3; a++) red[a] = reduction(r.rms[a], pr.rms[a]);
            json_axes(&j, "reduction_pct", red, axes);
        }
        json_key(&j, "iso2631");
        json_object(&j);
        json_knum(&j, "heave_wk", r.wrms[0]);
        json_knum(&j, "pitch_we", r.wrms[1]);
        json_knum(&j, "roll_we", r.wrms[2]);
        json_knum(&j, "vdv_heave", r.vdv[0]);
        json_knum(&j, "vdv_pitch", r.vdv[1]);
        json_knum(&j, "vdv_roll", r.vdv[2]);
        json_knum(&j, "crest_heave", r.crest[0]);
        json_end(&j);
        json_knum(&j, "mount_travel_max_mm", r.mount_travel_max_mm);
        json_knum(&j, "mount_travel_rms_mm", r.mount_travel_rms_mm);
        json_kint(&j, "bumpstop_hits", r.bumpstop_hits);
        json_knum(&j, "tire_load_rms_n", r.tire_load_rms);
        json_knum(&j, "tire_load_ratio_max", r.tire_load_ratio_max);
        json_kint(&j, "liftoffs", r.liftoffs);
        json_knum(&j, "clip_fraction", r.clip_fraction);
        json_knum(&j, "clip_mean_n", r.clip_mean_n);
        json_key(&j, "step_time_us");
        json_object(&j);
        json_knum(&j, "mean", r.step_us_mean);
        json_knum(&j, "max", r.step_us_max);
        json_end(&j);
        if (mpc_stats(l->ctrl, &ms) == 0) {
            json_key(&j, "qp");
            json_object(&j);
            report_qp_fields(&j, &ms);
            json_end(&j);
        }
        json_key(&j, "faults");
        json_array(&j);
        for (int k = 0; k < l->nfaults; k++) {
            json_object(&j);
            json_knum(&j, "t", l->faults[k].t);
            json_kstr(&j, "message", l->faults[k].msg);
            json_end(&j);
        }
        json_end(&j);
        json_end(&j);
    }
    json_end(&j);
    json_end(&j);
    fputc('\n', f);
}
