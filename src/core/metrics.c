/*
 * metrics.c -- running sums behind the ride metrics.
 *
 * metrics_add only accumulates (squares, fourth powers, maxima, edge
 * counts); every root and ratio is taken in metrics_result.  That keeps the
 * per-step cost to three filter runs and a few dozen multiply-adds for each
 * controller in a comparison.
 */
#include "metrics.h"

#include "iso2631.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define MM_PER_M 1e3
#define US_PER_S 1e6

/* Weighting per axis: vertical Wk, rotational We (ISO 2631-1). */
static const IsoWeighting axis_weighting[METRICS_NAXES] = {ISO_WK, ISO_WE, ISO_WE};

int metrics_init(Metrics *m, double dt, double settle)
{
    memset(m, 0, sizeof *m);
    if (!(dt > 0.0) || !(settle >= 0.0)) return -1;
    m->dt = dt;
    m->settle = settle;
    for (int a = 0; a < METRICS_NAXES; a++)
        if (iso_weighting_design(&m->weight[a], axis_weighting[a], 1.0 / dt) != 0 ||
            filter_butter_bandpass(&m->band[a], METRICS_BAND_LO_HZ, METRICS_BAND_HI_HZ, 1.0 / dt) != 0)
            return -1;
    return 0;
}

/* 1 on the step where flag goes from 0 to 1; remembers flag in *was. */
static int rising(int *was, int flag)
{
    int edge = flag && !*was;
    *was = flag;
    return edge;
}

void metrics_add(Metrics *m, double t, const MetricsSample *s)
{
    double aw[METRICS_NAXES], ab[METRICS_NAXES];
    int edges_stop = 0, edges_lift = 0;
    for (int a = 0; a < METRICS_NAXES; a++) {
        aw[a] = filter_run(&m->weight[a], s->cab_acc[a]);
        ab[a] = filter_run(&m->band[a], s->cab_acc[a]);
    }
    for (int i = 0; i < METRICS_NCORNERS; i++) {
        edges_stop += rising(&m->was_on_stop[i], s->on_bumpstop[i] != 0);
        edges_lift += rising(&m->was_lifted[i], s->tire_force[i] <= 0.0);
    }
    if (t < m->settle - 0.5 * m->dt) return;

    m->n++;
    for (int a = 0; a < METRICS_NAXES; a++) {
        double x = s->cab_acc[a], w2 = aw[a] * aw[a];
        m->sq[a] += x * x;
        m->peak[a] = fmax(m->peak[a], fabs(x));
        m->bsq[a] += ab[a] * ab[a];
        m->wsq[a] += w2;
        m->w4[a] += w2 * w2;
        m->wpeak[a] = fmax(m->wpeak[a], fabs(aw[a]));
    }
    for (int i = 0; i < METRICS_NCORNERS; i++) {
        double z = s->mount_travel[i], dyn = s->tire_force[i] - s->tire_static[i];
        m->travel_sq += z * z;
        m->travel_max = fmax(m->travel_max, fabs(z));
        m->tire_sq += dyn * dyn;
        /* a tire without static load has no meaningful ratio */
        if (s->tire_static[i] > 0.0)
            m->tire_ratio_max = fmax(m->tire_ratio_max, fabs(dyn) / s->tire_static[i]);
    }
    m->bumpstop_hits += edges_stop;
    m->liftoffs += edges_lift;
    m->clipped += s->n_clipped;
    m->clip_excess += s->clip_excess;
    m->step_sum += s->step_time_s;
    m->step_max = fmax(m->step_max, s->step_time_s);
}

void metrics_result(const Metrics *m, MetricsResult *r)
{
    memset(r, 0, sizeof *r);
    if (m->n == 0) return;
    double n = (double)m->n, corners = n * METRICS_NCORNERS;
    r->n = m->n;
    r->duration = n * m->dt;
    for (int a = 0; a < METRICS_NAXES; a++) {
        r->rms[a] = sqrt(m->sq[a] / n);
        r->peak[a] = m->peak[a];
        r->rms_band[a] = sqrt(m->bsq[a] / n);
        r->wrms[a] = sqrt(m->wsq[a] / n);
        /* VDV = (integral of a_w^4 dt)^(1/4) */
        r->vdv[a] = sqrt(sqrt(m->w4[a] * m->dt));
        r->crest[a] = r->wrms[a] > 0.0 ? m->wpeak[a] / r->wrms[a] : 0.0;
    }
    r->mount_travel_rms_mm = sqrt(m->travel_sq / corners) * MM_PER_M;
    r->mount_travel_max_mm = m->travel_max * MM_PER_M;
    r->bumpstop_hits = m->bumpstop_hits;
    r->tire_load_rms = sqrt(m->tire_sq / corners);
    r->tire_load_ratio_max = m->tire_ratio_max;
    r->liftoffs = m->liftoffs;
    r->clip_fraction = m->clipped / corners;
    r->clip_mean_n = m->clipped > 0 ? m->clip_excess / m->clipped : 0.0;
    r->step_us_mean = m->step_sum / n * US_PER_S;
    r->step_us_max = m->step_max * US_PER_S;
}


#define MF(group, key, label, unit, fmt, member, best, red, live) \
    { group, key, label, unit, fmt, offsetof(MetricsResult, member), 0, best, red, live }
#define MI(group, key, label, member) \
    { group, key, label, "", "%.0f", offsetof(MetricsResult, member), 1, 1, 0, 0 }
const MetricsField metrics_fields[] = {
    MF("rms", "heave", "heave rms     m/s^2", "m/s^2", "%.4f", rms[METRICS_HEAVE], 1, 1, 1),
    MF("rms", "pitch", "pitch rms   rad/s^2", "rad/s^2", "%.4f", rms[METRICS_PITCH], 1, 1, 1),
    MF("rms", "roll", "roll  rms   rad/s^2", "rad/s^2", "%.4f", rms[METRICS_ROLL], 1, 1, 1),
    MF("rms_band", "heave", "heave band    m/s^2", "m/s^2", "%.4f", rms_band[METRICS_HEAVE], 1, 0, 0),
    MF("rms_band", "pitch", "pitch band  rad/s^2", "rad/s^2", "%.4f", rms_band[METRICS_PITCH], 1, 0, 0),
    MF("rms_band", "roll", "roll  band  rad/s^2", "rad/s^2", "%.4f", rms_band[METRICS_ROLL], 1, 0, 0),
    MF("peak", "heave", NULL, "m/s^2", "%.4f", peak[METRICS_HEAVE], 1, 0, 0),
    MF("peak", "pitch", NULL, "rad/s^2", "%.4f", peak[METRICS_PITCH], 1, 0, 0),
    MF("peak", "roll", NULL, "rad/s^2", "%.4f", peak[METRICS_ROLL], 1, 0, 0),
    MF("iso2631", "heave_wk", "heave Wk      m/s^2", "m/s^2", "%.4f", wrms[METRICS_HEAVE], 1, 1, 0),
    MF("iso2631", "pitch_we", "pitch We    rad/s^2", "rad/s^2", "%.4f", wrms[METRICS_PITCH], 1, 1, 0),
    MF("iso2631", "roll_we", "roll  We    rad/s^2", "rad/s^2", "%.4f", wrms[METRICS_ROLL], 1, 1, 0),
    MF("iso2631", "vdv_heave", "heave VDV  m/s^1.75", "m/s^1.75", "%.4f", vdv[METRICS_HEAVE], 1, 1, 0),
    MF("iso2631", "vdv_pitch", NULL, "rad/s^1.75", "%.4f", vdv[METRICS_PITCH], 1, 0, 0),
    MF("iso2631", "vdv_roll", NULL, "rad/s^1.75", "%.4f", vdv[METRICS_ROLL], 1, 0, 0),
    MF("iso2631", "crest_heave", NULL, "", "%.2f", crest[METRICS_HEAVE], 1, 0, 0),
    MF(NULL, "mount_travel_max_mm", "travel max       mm", "mm", "%.2f", mount_travel_max_mm, 1, 0, 0),
    MF(NULL, "mount_travel_rms_mm", NULL, "mm", "%.2f", mount_travel_rms_mm, 1, 0, 0),
    MI(NULL, "bumpstop_hits", "bump-stop hits     ", bumpstop_hits),
    MF(NULL, "tire_load_rms_n", NULL, "N", "%.1f", tire_load_rms, 1, 0, 0),
    MF(NULL, "tire_load_ratio_max", "tire load max/stat ", "", "%.3f", tire_load_ratio_max, 1, 0, 0),
    MI(NULL, "liftoffs", "lift-offs          ", liftoffs),
    MF(NULL, "clip_fraction", "clipped fraction   ", "", "%.3f", clip_fraction, 0, 0, 0),
    MF(NULL, "clip_mean_n", NULL, "N", "%.1f", clip_mean_n, 0, 0, 0),
    MF("step_time_us", "mean", "step time        us", "us", "%.2f", step_us_mean, 0, 0, 0),
    MF("step_time_us", "max", NULL, "us", "%.2f", step_us_max, 0, 0, 0),
    { NULL, NULL, NULL, NULL, NULL, 0, 0, 0, 0, 0 }
};

/* Two names equal, NULL equal to NULL only. */
static int same(const char *a, const char *b) { return a == b || (a && b && strcmp(a, b) == 0); }

int metrics_schema_check(const MetricsField *fields, char *err, size_t errlen)
{
    for (const MetricsField *f = fields; f->key; f++) {
        const char *g = f->group ? f->group : "";
        if (same(f->group, "reduction_pct"))
            return snprintf(err, errlen, "%s.%s: \"reduction_pct\" is the reductions' object, not a group", g,
                            f->key), -1;
        if (f->reduction && !f->label)
            return snprintf(err, errlen, "%s.%s: a figure with a reduction needs a table label", g, f->key), -1;
        for (const MetricsField *e = fields; e < f; e++) {
            if (same(e->group, f->group) && strcmp(e->key, f->key) == 0)
                return snprintf(err, errlen, "%s.%s: a second row of that name", g, f->key), -1;
            if (e->reduction && f->reduction && strcmp(e->key, f->key) == 0)
                return snprintf(err, errlen, "%s.%s: reduction_pct.%s is already %s.%s's", g, f->key, f->key,
                                e->group ? e->group : "", e->key), -1;
            /* a group seen before, left, and met again */
            if (f->group && same(e->group, f->group) && !same(f[-1].group, f->group))
                return snprintf(err, errlen, "%s.%s: the rows of group %s must stand together", g, f->key, g), -1;
        }
    }
    return 0;
}

double metrics_value(const MetricsField *f, const MetricsResult *r)
{
    const char *p = (const char *)r + f->offset;
    return f->is_int ? (double)*(const int *)p : *(const double *)p;
}

double metrics_reduction_pct(double value, double passive)
{
    return fabs(passive) > METRICS_ROUND_OFF ? (passive - value) / passive * 100.0 : NAN;
}

void metrics_change_text(char *buf, size_t len, double reduction_pct)
{
    long r = lround(-reduction_pct);
    if (r == 0) snprintf(buf, len, "0%%");
    else snprintf(buf, len, "%+ld%%", r);
}

void metrics_emit(Emit *e, const MetricsResult *r, const MetricsResult *ref)
{
    const char *open = NULL;     /* the group being written */
    /* no sample counted yet (a run that stopped before settle): no figure,
     * which JSON writes as null, rather than a zero that looks like a ride */
    int none = r->n == 0;
    for (const MetricsField *f = metrics_fields; f->key; f++) {
        if (open && (!f->group || strcmp(open, f->group) != 0)) {
            e->close(e);
            open = NULL;
        }
        if (f->group && !open) e->open(e, open = f->group, 0);
        e->num(e, f->key, none ? NAN : metrics_value(f, r));
    }
    if (open) e->close(e);
    if (!ref) return;
    e->open(e, "reduction_pct", 0);
    for (const MetricsField *f = metrics_fields; f->key; f++)
        if (f->reduction)
            e->num(e, f->key, none || ref->n == 0 ? NAN
                                                  : metrics_reduction_pct(metrics_value(f, r), metrics_value(f, ref)));
    e->close(e);
}
