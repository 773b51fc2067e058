/*
 * lab_table.c -- the labs of the course, one table, and their keys.
 *
 * Each step of a lab is a question of its handout (docs/labs/labN.md), the
 * command that answers it, the step it changes (its baseline) and its key.
 * A key prints the answer ("expected:"; "yes:"/"no:" where the handout asks
 * which or whether) and the reason ("why:"), and cites in both the numbers
 * of this run and its baseline's, so that when the scenario or a teacher's
 * --set changes the run, the key's figures and verdicts change with it.
 * Runs are read from their --json documents (tune's too); the lab's own
 * steps (surface, terms, the sweep program) have none, and their keys read
 * the lines they print.
 */
#include <assert.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "element.h"
#include "iso2631.h"
#include "lab.h"
#include "linear.h"
#include "model.h"
#include "mpc.h"
#include "mpc_block.h"
#include "pid.h"
#include "sim.h"

static const char *const axis_name[3] = { "heave", "pitch", "roll" };

/* ---- the figures keys share --------------------------------------------- */

static double pct(double x, double base) { return 100 * (x / base - 1); }

/* "heave 0.612 -> 1.178 (+92%), pitch ..., roll ...": lane ctrl's RMS in b
 * and then in r (of lane ctrl_b in b). */
static const char *rms_changes(char *buf, size_t len, const LabRun *b, const char *ctrl_b, const LabRun *r,
                               const char *ctrl)
{
    size_t n = 0;
    buf[0] = '\0';
    for (int a = 0; a < 3 && n < len; a++) {
        char path[16];
        snprintf(path, sizeof path, "rms.%s", axis_name[a]);
        double x0 = lab_num(b, ctrl_b, path), x = lab_num(r, ctrl, path);
        n += (size_t)snprintf(buf + n, len - n, "%s%s %.4g -> %.4g (%+.0f%%)", a ? ", " : "", axis_name[a], x0, x,
                              pct(x, x0));
    }
    return buf;
}

/* The axes on which lane c beats lane d in run r, as "heave, roll", and
 * how many. */
static int axes_below(char *buf, size_t len, const LabRun *r, const char *c, const LabRun *rd, const char *d)
{
    int k = 0;
    buf[0] = '\0';
    for (int a = 0; a < 3; a++) {
        char path[16];
        snprintf(path, sizeof path, "rms.%s", axis_name[a]);
        if (lab_num(r, c, path) < lab_num(rd, d, path))
            snprintf(buf + strlen(buf), len - strlen(buf), "%s%s", k++ ? ", " : "", axis_name[a]);
    }
    if (!k) snprintf(buf, len, "none");
    return k;
}

static double axis_rms(const LabRun *r, const char *ctrl, int a)
{
    char path[16];
    snprintf(path, sizeof path, "rms.%s", axis_name[a]);
    return lab_num(r, ctrl, path);
}

/* The modes of the run's scenario (the truck as that step ran it). */
static int scn_modes(const LabRun *r, Mode modes[NQ])
{
    Model m;
    Linear lin;
    char err[256];
    if (!r->has_scn || model_init(&m, &r->scn.vehicle, err, sizeof err) || linear_new(&lin, &m)) return -1;
    int rc = linear_modes(&lin, modes);
    linear_free(&lin);
    return rc;
}

/* The frequency of the first mode whose dominant motion is `what`, NAN if none. */
static double mode_hz(const Mode *modes, const char *what)
{
    for (int k = 0; k < NQ; k++)
        if (strcmp(modes[k].dominant, what) == 0) return modes[k].freq_hz;
    return NAN;
}

/* The "modes" array of a `modes --json` run, and one mode's number. */
static const Jv *json_modes(const LabRun *r) { return jv_get(&r->json, "modes"); }

static double json_mode(const LabRun *r, const char *what, const char *key)
{
    const Jv *m = json_modes(r);
    for (int k = 0; m && k < m->n; k++)
        if (strcmp(jv_str(&m->items[k], "dominant") ? jv_str(&m->items[k], "dominant") : "", what) == 0)
            return jv_num(&m->items[k], key);
    return NAN;
}

/* A `frf --json` response by input and output, NULL if none. */
static const Jv *frf_response(const LabRun *r, const char *in, const char *out)
{
    const Jv *res = jv_get(&r->json, "responses");
    for (int k = 0; res && k < res->n; k++) {
        const char *i = jv_str(&res->items[k], "input"), *o = jv_str(&res->items[k], "output");
        if (i && o && strcmp(i, in) == 0 && strcmp(o, out) == 0) return &res->items[k];
    }
    return NULL;
}

/* Element k of array member key of o; NAN beyond it. */
static double jv_at(const Jv *o, const char *key, int k)
{
    const Jv *a = jv_get(o, key);
    return a && a->t == JV_ARR && k >= 0 && k < a->n ? a->items[k].num : NAN;
}

/* What a `tune --json` found: J at the start and tuned, and per axis the
 * tuned RMS and the best reference's (the one its ratio divides by). */
typedef struct Tuned {
    double j0, j, rms[3], ref[3];
} Tuned;

static Tuned tuned(const LabRun *r)
{
    Tuned t = { jv_num(&r->json, "j_start"), jv_num(&r->json, "j_tuned"), { NAN, NAN, NAN }, { NAN, NAN, NAN } };
    const Jv *rms = jv_get(jv_get(&r->json, "figures"), "rms");
    const Jv *refs = jv_get(jv_get(&r->json, "objective"), "references");
    for (int a = 0; a < 3; a++) {
        const Jv *f = jv_get(rms, axis_name[a]);
        const char *best = jv_str(f, "best_reference");
        t.rms[a] = jv_num(f, "tuned");
        for (int k = 0; best && refs && refs->t == JV_ARR && k < refs->n; k++)
            if (refs->items[k].t == JV_STR && strcmp(refs->items[k].str, best) == 0) t.ref[a] = jv_at(f, "references", k);
    }
    return t;
}

/* The value of field path ("pid.kp", "mine.gain") of a `tune --json`,
 * which ("start" or "tuned"), into v (at most max numbers); how many, 0 if
 * none. */
static int tune_values(const LabRun *r, const char *path, const char *which, double *v, int max)
{
    const Jv *p = jv_get(&r->json, "params");
    for (int i = 0; p && p->t == JV_ARR && i < p->n; i++) {
        const char *name = jv_str(&p->items[i], "path");
        const Jv *x = jv_get(&p->items[i], which);
        if (!name || strcmp(name, path) || !x) continue;
        if (x->t == JV_NUM) return v[0] = x->num, 1;
        int n = 0;
        for (; x->t == JV_ARR && n < x->n && n < max; n++) v[n] = x->items[n].num;
        return n;
    }
    return 0;
}

/* ---- lab 1 ---------------------------------------------------------------- */

static void key_modes(const LabKey *k)
{
    const Jv *m = json_modes(k->run);
    char list[1024] = "";
    for (int i = 0; m && i < m->n; i++)
        snprintf(list + strlen(list), sizeof list - strlen(list), "%s%s %.2f Hz (damping %.2f)", i ? ", " : "",
                 jv_str(&m->items[i], "dominant"), jv_num(&m->items[i], "freq_hz"),
                 jv_num(&m->items[i], "damping_ratio"));
    lab_expect("%s.  A cab mount controller acts between cab and frame: it moves the three cab modes (roll, "
               "heave, pitch) directly and the frame's only through the reaction on the frame; it cannot "
               "touch the wheel hop.", list);
    const Params *p = &k->run->scn.vehicle;
    double hop = NAN;   /* the lowest front wheel mode */
    for (int i = 0; m && i < m->n && isnan(hop); i++)
        if (strstr(jv_str(&m->items[i], "dominant") ? jv_str(&m->items[i], "dominant") : "", "front wheels"))
            hop = jv_num(&m->items[i], "freq_hz");
    double k_need = p->m_wheel_front * pow(2 * M_PI * hop, 2);
    double cab = json_mode(k->run, "cab heave", "freq_hz");
    double k_cab = 2 * (p->k_mount_front + p->k_mount_rear);
    lab_why("a wheel of %.0f kg hopping at %.1f Hz sits on k = m (2 pi f)^2 = %.0f kN/m: the suspension spring "
            "gives %.0f kN/m, the tire the other %.0f kN/m.  The cab's %.0f kg rest on mounts of %.0f kN/m in all "
            "(alone %.2f Hz; %.2f Hz with the frame's own springs in series): %.0f times less stiffness per kg, "
            "so the hop is %.1f times the cab heave frequency.",
            p->m_wheel_front, hop, k_need / 1e3, p->k_susp_front / 1e3, (k_need - p->k_susp_front) / 1e3,
            p->m_cab, k_cab / 1e3, sqrt(k_cab / p->m_cab) / (2 * M_PI), cab,
            (k_need / p->m_wheel_front) / (k_cab / p->m_cab), hop / cab);
}

static void key_heavier_cab(const LabKey *k)
{
    double m0 = k->base->scn.vehicle.m_cab, m1 = k->run->scn.vehicle.m_cab, law = sqrt(m0 / m1);
    static const char *const cab[3] = { "cab heave", "cab pitch", "cab roll" };
    static const char *const frame[3] = { "frame heave", "frame pitch", "frame roll" };
    char moved[512] = "", fr[512] = "";
    for (int i = 0; i < 3; i++) {
        double a = json_mode(k->base, cab[i], "freq_hz"), b = json_mode(k->run, cab[i], "freq_hz");
        double c = json_mode(k->base, frame[i], "freq_hz"), d = json_mode(k->run, frame[i], "freq_hz");
        snprintf(moved + strlen(moved), sizeof moved - strlen(moved), "%s%s %.3f -> %.3f Hz (x%.3f)", i ? ", " : "",
                 cab[i], a, b, b / a);
        snprintf(fr + strlen(fr), sizeof fr - strlen(fr), "%s%s x%.3f", i ? ", " : "", frame[i], d / c);
    }
    lab_expect("the cab of %.0f kg instead of %.0f: %s; the frame's modes move less (%s).", m1, m0, moved, fr);
    lab_why("one mass on one spring has f ~ 1/sqrt(m): sqrt(%.0f/%.0f) = %.3f.  The cab modes come near it; they "
            "fall by less where the cab and the frame move together (the frame's mass shares the mode), and the "
            "cab's pitch and roll inertia did not change, only its mass.", m0, m1, law);
}

static void key_frf_phase(const LabKey *k)
{
    const Jv *x = frf_response(k->run, "all", "cab_heave"), *a = frf_response(k->run, "all", "cab_heave_acc");
    double peak = jv_num(x, "peak_hz"), low = jv_at(x, "mag", 0), f0 = jv_at(&k->run->json, "freq_hz", 0);
    const Jv *m = json_modes(&k->runs[0]);
    int near = 0;
    for (int i = 1; m && i < m->n; i++)
        if (fabs(jv_num(&m->items[i], "freq_hz") - peak) < fabs(jv_num(&m->items[near], "freq_hz") - peak)) near = i;
    lab_expect("the transmissibility peaks at %.2f Hz, nearest the %s mode of 1.1 (%.2f Hz); at %.2g Hz it is "
               "%.4f.  The heave acceleration peaks at %.2f Hz instead.", peak,
               m ? jv_str(&m->items[near], "dominant") : "?", m ? jv_num(&m->items[near], "freq_hz") : NAN, f0, low,
               jv_num(a, "peak_hz"));
    lab_why("at zero frequency nothing accelerates, so no spring changes its force: the whole truck rises with "
            "the road, a transmissibility of 1 (%.4f at %.2g Hz).  The peak lies above the cab mode because "
            "the frame under the cab moves too (its heave mode %.2f Hz).  The acceleration is (2 pi f)^2 "
            "times the displacement: above the cab mode the displacement falls more slowly than 1/f^2 (the "
            "mount dampers pass the road's velocity on), so the acceleration keeps rising until the frame and "
            "the wheels stop following the road.", low, f0, json_mode(&k->runs[0], "frame heave", "freq_hz"));
}

static void key_frf_delayed(const LabKey *k)
{
    double delay = jv_num(&k->run->json, "rear_delay_s");
    const Params *p = &k->run->scn.vehicle;
    double v = k->run->scn.road.speed, L = p->d1 + p->d2;
    const Jv *h0 = frf_response(k->base, "all", "cab_heave_acc"), *h1 = frf_response(k->run, "all", "cab_heave_acc");
    const Jv *roll = frf_response(k->run, "all", "cab_roll_acc");
    double roll_max = 0;
    const Jv *mag = jv_get(roll, "mag");
    for (int i = 0; mag && i < mag->n; i++) roll_max = fmax(roll_max, jv_at(roll, "mag", i));
    lab_expect("the rear wheels meet the road %.3f s after the front ones: heave notches where the rear cancels "
               "the front (f = (k + 1/2) / %.3f s: %.2f, %.2f, %.2f Hz ...), pitch notches where they agree "
               "(%.2f, %.2f Hz ...), a comb of spacing %.2f Hz = v/L = %.0f m/s / %.2f m.  The heave "
               "acceleration peak moves %.2f -> %.2f Hz.  Roll: largest |H| %.2g, nothing.",
               delay, delay, 0.5 / delay, 1.5 / delay, 2.5 / delay, 1 / delay, 2 / delay, 1 / delay, v, L,
               jv_num(h0, "peak_hz"), jv_num(h1, "peak_hz"), roll_max);
    lab_why("the front and rear inputs add as 1 + e^(-i 2 pi f L/v) for heave and subtract for pitch: zero "
            "when the delay is an odd (heave) or whole (pitch) number of periods.  Both wheels of an axle "
            "meet the same height here, so nothing drives roll (the |H| of %.1g is round-off).", roll_max);
}

static void key_passive(const LabKey *k)
{
    const LabRun *r = k->run;
    double h = lab_num(r, "passive", "rms.heave"), wk = lab_num(r, "passive", "iso2631.heave_wk");
    double p = lab_num(r, "passive", "rms.pitch"), we = lab_num(r, "passive", "iso2631.pitch_we");
    Mode modes[NQ];
    double cab = scn_modes(r, modes) ? NAN : mode_hz(modes, "cab heave");
    lab_expect("heave %.4f m/s^2, Wk-weighted %.4f (x%.2f); pitch %.4f rad/s^2, We-weighted %.4f (x%.2f).  Wk "
               "weights heave, We pitch and roll.", h, wk, wk / h, p, we, we / p);
    lab_why("Wk (ISO 2631-1) follows what a seated body feels vertically, most between 4 and 8 Hz and %.2f at "
            "the cab heave mode of %.2f Hz, where most of the heave lies; We (rotation) falls above 1 Hz, "
            "%.2f at that mode.", iso_weighting_analog_gain(ISO_WK, cab), cab,
            iso_weighting_analog_gain(ISO_WE, cab));
}

/* ---- lab 2 ---------------------------------------------------------------- */

/* The octave bands of a `road --json` estimate: rows of n (the band's
 * centre), estimate, ISO line and ratio; their number. */
static int road_rows(const LabRun *r, double rows[][4], int max)
{
    static const char *const col[4] = { "n", "estimate", "iso", "ratio" };
    const Jv *b = jv_get(&r->json, "bands");
    int n = 0;
    for (; b && b->t == JV_ARR && n < b->n && n < max; n++)
        for (int c = 0; c < 4; c++) rows[n][c] = jv_num(&b->items[n], col[c]);
    return n;
}

/* A number of a `road --json` object ("fit", "road") by key. */
static double road_num(const LabRun *r, const char *obj, const char *key)
{
    return jv_num(jv_get(&r->json, obj), key);
}

static void key_road_psd(const LabKey *k)
{
    double rows[32][4];
    int n = road_rows(k->run, rows, 32);
    if (!n) {
        lab_expect("nothing: the estimate printed no rows");
        return;
    }
    RoadCfg c;
    road_cfg_default(&c);
    double lo = rows[0][0], hi = rows[n - 1][0], mid_dev = 0;
    for (int i = 1; i + 1 < n; i++) mid_dev = fmax(mid_dev, fabs(rows[i][3] - 1));
    lab_expect("on the line within %.0f%% inside; slope %.3f against -2.  Below it at both ends: x%.2f at %.3g "
               "cycles/m, x%.2f at %.3g cycles/m.", 100 * mid_dev, road_num(k->run, "fit", "slope"),
               rows[0][3], lo, rows[n - 1][3], hi);
    lab_why("the profile is the ISO line times n^2/(n^2 + n_min^2) (the cut-on, n_min %.3g: %.2f at %.3g) and "
            "1/(1 + (n/n_max)^4) (the tire's enveloping of short waves, n_max %.3g: %.2f at %.3g).", c.n_min,
            lo * lo / (lo * lo + c.n_min * c.n_min), lo, c.n_max, 1 / (1 + pow(hi / c.n_max, 4)), hi);
}

static void key_road_seed(const LabKey *k)
{
    double a[32][4], b[32][4];
    int n = road_rows(k->base, a, 32), m = road_rows(k->run, b, 32);
    if (!n || !m) {
        lab_expect("nothing: an estimate printed no rows");
        return;
    }
    double worst = 0, at = NAN;
    for (int i = 0; i < n && i < m; i++)
        if (fabs(log(b[i][1] / a[i][1])) > worst) worst = fabs(log(b[i][1] / a[i][1])), at = a[i][0];
    double g1 = road_num(k->base, "fit", "gq_n0"), g2 = road_num(k->run, "fit", "gq_n0");
    double length = road_num(k->run, "road", "speed") * road_num(k->run, "road", "duration");
    lab_expect("the band estimates differ by up to x%.2f (at %.3g cycles/m); the fitted G_q(n0) %.4g against "
               "%.4g m^3 (%+.1f%%).", exp(worst), at, g2, g1, pct(g2, g1));
    lab_why("each band averages the waves the %.0f m of road hold: %.0f waves in the lowest band (%.3g "
            "cycles/m), %.0f in the highest, and an average of N waves scatters by about 1/sqrt(N) (%.0f%% and "
            "%.0f%%).  The fit over many bands scatters less.", length, length * a[0][0], a[0][0],
            length * a[n - 1][0], 100 / sqrt(length * a[0][0]), 100 / sqrt(length * a[n - 1][0]));
}

/* The linearised ride of the run's scenario at speed v (NAN on failure). */
static LabRide ride(const LabRun *r, double v, int coh, int follow, double v_ref)
{
    LabRide out = { { NAN, NAN, NAN } };
    char err[256];
    if (!r->has_scn || lab_ride(&r->scn, v, coh, follow, v_ref, &out, err, sizeof err))
        out = (LabRide){ { NAN, NAN, NAN } };
    return out;
}

static void key_class_b(const LabKey *k)
{
    const LabRun *r = k->run;
    LabRide lin = ride(r, r->scn.road.speed, r->scn.road.coherence, LAB_FOLLOW_ALL, 0);
    lab_expect("heave %.4f m/s^2, pitch %.4f, roll %.4f rad/s^2 RMS; travel max %.2f mm.",
               axis_rms(r, "passive", 0), axis_rms(r, "passive", 1), axis_rms(r, "passive", 2),
               lab_num(r, "passive", "mount_travel_max_mm"));
    lab_why("the linearised truck on the same road spectrum gives heave %.4f, pitch %.4f, roll %.4f: the "
            "truck is nearly linear on class B, so every RMS scales with sqrt(G_q(n0)) (class A's G_q is a "
            "quarter of B's: half the RMS).", lin.rms[0], lin.rms[1], lin.rms[2]);
}

static void key_speed(const LabKey *k)
{
    const LabRun *r = k->run, *b = k->base;
    double v0 = b->scn.road.speed, v1 = r->scn.road.speed, lv = log(v1 / v0);
    int coh = r->scn.road.coherence;
    LabRide l0 = ride(b, v0, coh, LAB_FOLLOW_ALL, v0), l1 = ride(r, v1, coh, LAB_FOLLOW_ALL, v0);
    LabRide delay = ride(r, v1, coh, LAB_FOLLOW_DELAY, v0), cohf = ride(r, v1, coh, LAB_FOLLOW_COHERENCE, v0);
    LabRide none = ride(r, v1, coh, 0, v0);
    char e[3][160];
    for (int a = 0; a < 3; a++)
        snprintf(e[a], sizeof e[a], "%s v^%.2f (x%.2f; the linear truck v^%.2f)", axis_name[a],
                 log(axis_rms(r, "passive", a) / axis_rms(b, "passive", a)) / lv,
                 axis_rms(r, "passive", a) / axis_rms(b, "passive", a), log(l1.rms[a] / l0.rms[a]) / lv);
    lab_expect("from %.0f to %.0f m/s: %s, %s, %s; not the v^0.5 of a flat road velocity alone.  Lift-offs %g "
               "-> %g.", v0, v1, e[0], e[1], e[2], lab_num(b, "passive", "liftoffs"), lab_num(r, "passive", "liftoffs"));
    double B = r->scn.vehicle.d3 + r->scn.vehicle.d4;
    lab_why("at a fixed frequency the road's time PSD is G_q(n0) n0^2 v / f^2, so if the truck's response did "
            "not depend on the speed every RMS would grow as v^0.5 (the linear truck with the rear delay and "
            "the coherence held at %.0f m/s: heave v^%.2f, pitch v^%.2f, roll v^%.2f).  Two parts of the "
            "input follow the speed.  The rear wheels meet the road L/v later (the comb of lab 1.4): that "
            "alone gives heave v^%.2f, pitch v^%.2f, roll v^%.2f.  The right track's Pade filter, tau = B/2v, "
            "turns the tracks from in phase to opposite around f = v/(pi B), %.2f Hz at %.0f m/s and %.2f Hz "
            "at %.0f: that alone gives heave v^%.2f, pitch v^%.2f, roll v^%.2f.  So the %s does it: faster, "
            "more of the cab's band is driven by both tracks in phase (heave and pitch) and less by their "
            "difference (roll).",
            v0, log(none.rms[0] / l0.rms[0]) / lv, log(none.rms[1] / l0.rms[1]) / lv,
            log(none.rms[2] / l0.rms[2]) / lv, log(delay.rms[0] / l0.rms[0]) / lv,
            log(delay.rms[1] / l0.rms[1]) / lv, log(delay.rms[2] / l0.rms[2]) / lv, v0 / (M_PI * B), v0,
            v1 / (M_PI * B), v1, log(cohf.rms[0] / l0.rms[0]) / lv, log(cohf.rms[1] / l0.rms[1]) / lv,
            log(cohf.rms[2] / l0.rms[2]) / lv,
            fabs(log(cohf.rms[0] / none.rms[0])) > fabs(log(delay.rms[0] / none.rms[0])) ? "coherence"
                                                                                          : "wheelbase delay");
}

/* The road-velocity correlation of the tracks under coh in three bands. */
static const char *correlations(char *buf, size_t len, const LabRun *r, int coh)
{
    const Scenario *s = &r->scn;
    double v = s->road.speed, top = v * s->road.n_max;
    snprintf(buf, len, "%+.2f below 1 Hz, %+.2f from 1 to 5 Hz, %+.2f from 5 to %.0f Hz",
             lab_track_correlation(s, v, coh, v * s->road.n_min, 1), lab_track_correlation(s, v, coh, 1, 5),
             lab_track_correlation(s, v, coh, 5, top), top);
    return buf;
}

static void key_coherence(const LabKey *k)
{
    const LabRun *r = k->run, *b = k->base;
    int c0 = b->scn.road.coherence, c1 = r->scn.road.coherence;
    double v = r->scn.road.speed;
    LabRide l0 = ride(b, v, c0, LAB_FOLLOW_ALL, v), l1 = ride(r, v, c1, LAB_FOLLOW_ALL, v);
    static const char *const name[3] = { "pade", "independent", "wavelength" };
    char ch[512], cor0[160], cor1[160];
    int most = 0;
    for (int a = 1; a < 3; a++)
        if (fabs(log(axis_rms(r, "passive", a) / axis_rms(b, "passive", a))) >
            fabs(log(axis_rms(r, "passive", most) / axis_rms(b, "passive", most))))
            most = a;
    lab_expect("%s changes most.  %s: %s.  The linear truck: heave x%.2f, pitch x%.2f, roll x%.2f.",
               axis_name[most], name[c1], rms_changes(ch, sizeof ch, b, "passive", r, "passive"), l1.rms[0] / l0.rms[0],
               l1.rms[1] / l0.rms[1], l1.rms[2] / l0.rms[2]);
    lab_why("heave is driven by the sum of the tracks, roll by their difference: in a band where their "
            "velocities correlate by rho, heave gets (1 + rho)/2 of the input power and roll (1 - rho)/2.  "
            "Under %s the correlation is %s; under %s %s.  Where it falls from one to the other, heave "
            "loses and roll gains, and the reverse.", name[c0], correlations(cor0, sizeof cor0, b, c0), name[c1],
            correlations(cor1, sizeof cor1, r, c1));
}

/* The octave bands of lane ctrl's `axis` in a `psd --json` document (its
 * "octaves", the table psd prints): lo[k], hi[k], rms[k].  Returns the
 * bands (0 when the lane or the axis is missing). */
#define PSD_MAX_BANDS 24     /* as psd's: more than any --fmax makes */
static int psd_bands(const LabRun *r, const char *axis, const char *ctrl, double lo[], double hi[], double rms[])
{
    const Jv *b = jv_get(jv_get(lab_lane(r, ctrl), "octaves"), axis);
    int n = 0;
    for (; b && b->t == JV_ARR && n < b->n && n < PSD_MAX_BANDS; n++) {
        lo[n] = jv_num(&b->items[n], "lo_hz");
        hi[n] = jv_num(&b->items[n], "hi_hz");
        rms[n] = jv_num(&b->items[n], "rms");
    }
    return n;
}

static void key_psd_where(const LabKey *k)
{
    Mode modes[NQ];
    int ok = !scn_modes(k->run, modes);
    char list[512] = "";
    for (int a = 0; a < 3; a++) {
        double lo[PSD_MAX_BANDS] = { NAN }, hi[PSD_MAX_BANDS] = { NAN }, rms[PSD_MAX_BANDS] = { NAN }, all = 0;
        int best = 0, n = psd_bands(k->run, axis_name[a], "passive", lo, hi, rms);
        for (int b = 0; b < n; b++) {
            all += rms[b] * rms[b];
            if (rms[b] > rms[best]) best = b;
        }
        snprintf(list + strlen(list), sizeof list - strlen(list), "%s%s %.2f-%.2f Hz (%.0f%% of its variance)",
                 a ? ", " : "", axis_name[a], lo[best], hi[best], n ? 100 * rms[best] * rms[best] / all : NAN);
    }
    lab_expect("the passive cab's largest octave: %s.", list);
    lab_why("the cab moves where its modes are: cab heave %.2f Hz, frame heave %.2f, cab pitch %.2f, frame "
            "pitch %.2f, cab roll %.2f, frame roll %.2f Hz; an acceleration spectrum puts more weight on the "
            "higher of them (it grows as f^2 times the displacement).", ok ? mode_hz(modes, "cab heave") : NAN,
            ok ? mode_hz(modes, "frame heave") : NAN, ok ? mode_hz(modes, "cab pitch") : NAN,
            ok ? mode_hz(modes, "frame pitch") : NAN, ok ? mode_hz(modes, "cab roll") : NAN,
            ok ? mode_hz(modes, "frame roll") : NAN);
}

/* ---- lab 3 ---------------------------------------------------------------- */

static void key_skyhook(const LabKey *k)
{
    const LabRun *r = k->run;
    char ch[512];
    lab_expect("skyhook against passive: %s; clipped fraction %.3f, travel max %.2f mm against %.2f.",
               rms_changes(ch, sizeof ch, r, "passive", r, "skyhook"), lab_num(r, "skyhook", "clip_fraction"),
               lab_num(r, "skyhook", "mount_travel_max_mm"), lab_num(r, "passive", "mount_travel_max_mm"));
    lab_why("the skyhook asks each mount for a force against the cab's absolute velocity; a damper can only "
            "push against its own relative velocity, inside its band, so %.0f%% of the time the request is "
            "clipped to the band's edge (on average by %.0f N).", 100 * lab_num(r, "skyhook", "clip_fraction"),
            lab_num(r, "skyhook", "clip_mean_n"));
}

/* The rows of lab_skyhook_sweep.lua: value, skyhook, passive, change, clipped. */
static void key_sweep(const LabKey *k)
{
    double row[16][5];
    int n = 0;
    for (const char *l = k->run->out; *l && n < 16; l += strcspn(l, "\n") + (l[strcspn(l, "\n")] == '\n'))
        if (sscanf(l, "%lf %lf %lf %lf%% %lf", &row[n][0], &row[n][1], &row[n][2], &row[n][3], &row[n][4]) == 5) n++;
    int best = 0;
    if (!n) {
        lab_expect("nothing: the sweep printed no rows");
        return;
    }
    for (int i = 1; i < n; i++)
        if (row[i][1] < row[best][1]) best = i;
    lab_expect("the lowest heave at c_sky %.0f: %.4f m/s^2 (%+.0f%% against passive); at %.0f it is %.4f, and "
               "the clipped fraction %.3f at the best against %.3f at %.0f.", row[best][0], row[best][1],
               row[best][3], row[n - 1][0], row[n - 1][1], row[best][4], row[n - 1][4], row[n - 1][0]);
    /* the sweep's scenario is the defaults' truck and band (lua/lab_skyhook_sweep.lua) */
    Scenario d;
    Model m;
    char err[256];
    scenario_default(&d);
    double cm = model_init(&m, &d.vehicle, err, sizeof err) ? NAN : damper_slope0(&m.damper[E_MOUNT]);
    lab_why("the damper holds -c_sky v_cab only between %.2g and %.2g times its passive c_m v_mount (front c_m "
            "%.0f N s/m): at c_sky %.0f a request passes the hard end once the cab moves %.1f times as fast as "
            "the mount, at %.0f already at %.1f, so more is clipped (%.3f -> %.3f) and the force stops "
            "following the skyhook.", d.actuator.soft, d.actuator.hard, cm, row[best][0],
            d.actuator.hard * cm / row[best][0], row[n - 1][0], d.actuator.hard * cm / row[n - 1][0], row[best][4],
            row[n - 1][4]);
}

static void key_active(const LabKey *k)
{
    char list[512] = "";
    for (int a = 0; a < 3; a++) {
        double p = axis_rms(k->base, "passive", a), s = axis_rms(k->base, "skyhook", a),
               act = axis_rms(k->run, "skyhook", a);
        snprintf(list + strlen(list), sizeof list - strlen(list), "%s%s %+.0f%% semi-active, %+.0f%% active",
                 a ? ", " : "", axis_name[a], pct(s, p), pct(act, p));
    }
    lab_expect("against passive: %s.", list);
    lab_why("an active force may push as well as brake: the clipped fraction falls from %.3f to %.3f (what "
            "f_max still clips).  What the semi-active skyhook misses against the active one is the band's "
            "cost, axis by axis.", lab_num(k->base, "skyhook", "clip_fraction"),
            lab_num(k->run, "skyhook", "clip_fraction"));
}

/* How much a wider band at one end moved the skyhook's worst axis, in percent. */
static double band_gain(const LabRun *r, const LabRun *b, int *axis)
{
    double most = 0;
    *axis = 0;
    for (int a = 0; a < 3; a++) {
        double d = pct(axis_rms(r, "skyhook", a), axis_rms(b, "skyhook", a));
        if (fabs(d) > fabs(most)) most = d, *axis = a;
    }
    return most;
}

static void key_soft_end(const LabKey *k)
{
    char ch[512];
    lab_expect("soft end %.2g instead of %.2g: skyhook %s; clipped fraction %.3f -> %.3f.",
               k->run->scn.actuator.soft, k->base->scn.actuator.soft,
               rms_changes(ch, sizeof ch, k->base, "skyhook", k->run, "skyhook"),
               lab_num(k->base, "skyhook", "clip_fraction"), lab_num(k->run, "skyhook", "clip_fraction"));
    lab_why("a softer end lets the damper come nearer the zero force the skyhook asks for when the mount moves "
            "the wrong way: the requests it clips are clipped by less (mean %.0f -> %.0f N).",
            lab_num(k->base, "skyhook", "clip_mean_n"), lab_num(k->run, "skyhook", "clip_mean_n"));
}

static void key_hard_end(const LabKey *k)
{
    const LabRun *soft = &k->runs[3];   /* the soft end's step, the one before */
    int as, ah;
    double ds = band_gain(soft, k->base, &as), dh = band_gain(k->run, k->base, &ah);
    char ch[512];
    lab_expect("%s: the %s end matters more (soft end: %s %+.1f%%; hard end: %s %+.1f%%).  Hard end %.2g: "
               "skyhook %s; clipped fraction %.3f -> %.3f.", fabs(ds) > fabs(dh) ? "soft" : "hard",
               fabs(ds) > fabs(dh) ? "soft" : "hard", axis_name[as], ds, axis_name[ah], dh,
               k->run->scn.actuator.hard, rms_changes(ch, sizeof ch, k->base, "skyhook", k->run, "skyhook"),
               lab_num(k->base, "skyhook", "clip_fraction"), lab_num(k->run, "skyhook", "clip_fraction"));
    double c0 = lab_num(k->base, "skyhook", "clip_fraction"), cs = lab_num(soft, "skyhook", "clip_fraction"),
           chd = lab_num(k->run, "skyhook", "clip_fraction");
    lab_why("the clipped fraction says where the requests lie: %.3f of the steps clipped with the scenario's "
            "band; the wider soft end takes %.3f of them out of clipping, the wider hard end %.3f.  More of "
            "the skyhook's requests fall %s (%s), so that end is the one to widen.", c0, c0 - cs, c0 - chd,
            c0 - cs > c0 - chd ? "below the softest force the damper can give" : "beyond its hardest force",
            c0 - cs > c0 - chd ? "when the mount moves against the cab's velocity the skyhook asks for nearly "
                                 "nothing" : "the skyhook asks for more than the hard end when the cab moves fast");
}

/* The value of the step's last `--set key=...`, NAN when it has none. */
static double step_set(const LabRun *r, const char *key)
{
    double v = NAN;
    size_t n = strlen(key);
    for (int i = 0; r->argv[i] && r->argv[i + 1]; i++)
        if (strcmp(r->argv[i], "--set") == 0 && strncmp(r->argv[i + 1], key, n) == 0 && r->argv[i + 1][n] == '=')
            v = atof(r->argv[i + 1] + n + 1);
    return v;
}

/* 3.5: what the TUI's RMS table shows at the end of the scenario after the
 * gain was changed and saved: a reload that changes a controller restarts
 * every RMS, counted again after the settle time, so the headless run with
 * the new gain and the settle time moved past the save counts the same
 * seconds of the same road. */
static void key_tui_reload(const LabKey *k)
{
    const LabRun *r = k->run, *b = k->base;
    double save = r->scn.settle - b->scn.settle, c = step_set(r, "skyhook.c_sky");
    char list[512] = "";
    for (int a = 0; a < 3; a++)
        snprintf(list + strlen(list), sizeof list - strlen(list), "%s%s passive %.4f, skyhook %.4f (%+.0f%%)",
                 a ? "; " : "", axis_name[a], axis_rms(r, "passive", a), axis_rms(r, "skyhook", a),
                 pct(axis_rms(r, "skyhook", a), axis_rms(r, "passive", a)));
    lab_expect("saved at t = %.0f s with c_sky %.0f, the table at t = %.0f s (RMS from t=%.1f s, counted from "
               "%.0f s): %s.", save, c, r->scn.duration, save, r->scn.settle, list);
    lab_why("the reload replaces the skyhook's lane only, on the road that goes on, and restarts both lanes' "
            "RMS: over these %.0f s the skyhook's heave is %+.0f%% against passive, where the file's gain gave "
            "%+.0f%% over 3.1's %.0f s, and its clipped fraction %.3f against %.3f.", r->scn.duration - r->scn.settle,
            pct(axis_rms(r, "skyhook", 0), axis_rms(r, "passive", 0)),
            pct(axis_rms(b, "skyhook", 0), axis_rms(b, "passive", 0)), b->scn.duration - b->scn.settle,
            lab_num(r, "skyhook", "clip_fraction"), lab_num(b, "skyhook", "clip_fraction"));
}

/* ---- lab 4 ---------------------------------------------------------------- */

static void key_pid_file(const LabKey *k)
{
    char ch[512];
    const PidCfg *g = scenario_ctrl_cfg_const(&k->run->scn, "pid");
    lab_expect("PID against passive: %s; clipped fraction %.3f.", rms_changes(ch, sizeof ch, k->run, "passive",
               k->run, "pid"), lab_num(k->run, "pid", "clip_fraction"));
    lab_why("the file's gains: kp %.4g, %.4g, %.4g on -velocity, kd %.4g, %.4g, %.4g on -acceleration, heave, "
            "pitch, roll.  kp acts as a skyhook damping of each axis; kd as inertia added against the "
            "acceleration.", g->kp[0], g->kp[1], g->kp[2], g->kd[0], g->kd[1], g->kd[2]);
}

static void key_pid_builtin(const LabKey *k)
{
    char ch[512], below[64], above[64];
    axes_below(below, sizeof below, k->base, "pid", k->run, "pid");
    axes_below(above, sizeof above, k->run, "pid", k->base, "pid");
    lab_expect("the built-in gains: %s.  Against the file's gains they are worse on %s and better on %s.",
               rms_changes(ch, sizeof ch, k->run, "passive", k->run, "pid"), below, above);
    lab_why("each loop's gains act on their own axis (kp[1] and kd[1] on pitch, ...), through the allocation "
            "to the four mounts; the built-in pitch kp %.4g against the file's %.4g leaves pitch %+.0f%% "
            "against passive instead of %+.0f%%.",
            ((const PidCfg *)scenario_ctrl_cfg_const(&k->run->scn, "pid"))->kp[1],
            ((const PidCfg *)scenario_ctrl_cfg_const(&k->base->scn, "pid"))->kp[1],
            pct(axis_rms(k->run, "pid", 1), axis_rms(k->run, "passive", 1)),
            pct(axis_rms(k->base, "pid", 1), axis_rms(k->base, "passive", 1)));
}

static void key_tune_pid(const LabKey *k)
{
    Tuned t = tuned(k->run);
    const PidCfg *g = scenario_ctrl_cfg_const(&k->run->scn, "pid");
    double kp[3], kd[3];
    int np = tune_values(k->run, "pid.kp", "tuned", kp, 3), nd = tune_values(k->run, "pid.kd", "tuned", kd, 3);
    char ch[512] = "";
    for (int a = 0; a < 3 && np == 3 && nd == 3; a++)
        snprintf(ch + strlen(ch), sizeof ch - strlen(ch), "%s%s kp x%.2g, kd x%.2g", a ? "; " : "", axis_name[a],
                 kp[a] / g->kp[a], kd[a] / g->kd[a]);
    static const char *const gain[6] = { "heave kp", "pitch kp", "roll kp", "heave kd", "pitch kd", "roll kd" };
    int up = 0, down = 0;
    double x[6];
    for (int a = 0; a < 3; a++) x[a] = kp[a] / g->kp[a], x[3 + a] = kd[a] / g->kd[a];
    for (int i = 1; i < 6; i++) {
        if (x[i] > x[up]) up = i;
        if (x[i] < x[down]) down = i;
    }
    lab_expect("J %.4f at the start (the built-in gains) -> %.4f tuned; per axis rms/passive heave %.3f, pitch "
               "%.3f, roll %.3f.  The gains against the start: %s.  Up most: %s (x%.2g); down most: %s "
               "(x%.2g).", t.j0, t.j, t.rms[0] / t.ref[0], t.rms[1] / t.ref[1], t.rms[2] / t.ref[2], ch, gain[up],
               x[up], gain[down], x[down]);
    /* the cab alone on its four mounts: kp a damper, kd a mass */
    const Params *v = &k->run->scn.vehicle;
    double km = 2 * (v->k_mount_front + v->k_mount_rear), crit = 2 * sqrt(km * v->m_cab);
    Mode modes[NQ];
    double f = scn_modes(k->run, modes) ? NAN : mode_hz(modes, "cab heave");
    lab_why("kp on -velocity is a skyhook damper: heave kp %.0f -> %.0f N s/m on the %.0f kg cab on %.0f kN/m "
            "of mounts adds a damping ratio kp / 2 sqrt(k m) of %.2f -> %.2f.  kd on -acceleration is a mass: "
            "heave kd %.0f -> %.0f kg moves the cab heave mode %.2f Hz by sqrt(m / (m + kd)), to %.2f -> %.2f Hz.",
            g->kp[0], kp[0], v->m_cab, km / 1e3, g->kp[0] / crit, kp[0] / crit, g->kd[0], kd[0], f,
            f * sqrt(v->m_cab / (v->m_cab + g->kd[0])), f * sqrt(v->m_cab / (v->m_cab + kd[0])));
}

static void key_tune_mean(const LabKey *k)
{
    Tuned m = tuned(k->base), t = tuned(k->run);
    int worst = 0;
    for (int a = 1; a < 3; a++)
        if (t.rms[a] / m.rms[a] > t.rms[worst] / m.rms[worst]) worst = a;
    lab_expect("J (mean) %.4f -> %.4f.  Against the max-tuned gains the mean gives up most on %s: rms/passive "
               "%.3f instead of %.3f.", t.j0, t.j, axis_name[worst], t.rms[worst] / t.ref[worst],
               m.rms[worst] / m.ref[worst]);
    lab_why("the mean trades one axis against the others freely: an axis that is cheap to improve (here "
            "heave %.3f, pitch %.3f, roll %.3f of passive) pays for one that is not; the max only counts the "
            "worst axis.", t.rms[0] / t.ref[0], t.rms[1] / t.ref[1], t.rms[2] / t.ref[2]);
}

/* J of lane ctrl in run r: the worst rms/passive over the axes. */
static double j_max(const LabRun *r, const char *ctrl)
{
    double j = 0;
    for (int a = 0; a < 3; a++) j = fmax(j, axis_rms(r, ctrl, a) / axis_rms(r, "passive", a));
    return j;
}

static void key_other_road(const LabKey *k)
{
    char ch[512];
    lab_expect("the file's gains on class %c at %.0f m/s: %s; J (worst rms/passive) %.3f here against %.3f on "
               "the road they were tuned on.", 'A' + road_cfg_class(&k->run->scn.road), k->run->scn.road.speed,
               rms_changes(ch, sizeof ch, k->run, "passive", k->run, "pid"), j_max(k->run, "pid"),
               j_max(k->base, "pid"));
    lab_why("a linear controller's ratio to passive does not depend on how rough the road is, only on where "
            "in frequency the input lies; slower, the same road puts its power at lower frequencies (f = v n), "
            "and the semi-active band clips %.3f instead of %.3f of the time.",
            lab_num(k->run, "pid", "clip_fraction"), lab_num(k->base, "pid", "clip_fraction"));
}

static void key_carry_over(const LabKey *k)
{
    const LabRun *tune = &k->runs[2];
    Tuned t = tuned(tune);
    double jt = j_max(k->run, "pid"), jf = j_max(k->base, "pid");
    lab_expect("%s: the gains of 4.3 (J %.3f on the road they were tuned on) give J %.3f here, the file's %.3f.",
               jt <= jf ? "they carry over" : "they do not carry over", t.j, jt, jf);
    lab_why("20 short runs on one road fit that road's spectrum; the file's gains came from a longer search.  "
            "Whether gains carry over is whether J stays below 1 on the other road (%.3f) and keeps its order "
            "against the other gains.", jt);
}

/* ---- lab 5 ---------------------------------------------------------------- */

/* The 7 x 7 dKp table `surface` printed: d[i][j] at e term i, ec term j;
 * the term centres in e[] and ec[].  0, or -1 when it is not there. */
static int surface_table(const LabRun *r, double d[7][7], double e[7], double ec[7])
{
    const char *l = strstr(r->out, "e \\ ec");
    if (!l) return -1;
    l += strlen("e \\ ec");
    for (int j = 0; j < 7; j++) ec[j] = strtod(l, (char **)&l);
    for (int i = 0; i < 7; i++) {
        e[i] = strtod(l, (char **)&l);
        for (int j = 0; j < 7; j++) d[i][j] = strtod(l, (char **)&l);
    }
    return 0;
}

static void key_surface(const LabKey *k)
{
    double d[7][7], e[7], ec[7];
    int bi = 0, bj = 0, zeros = 0;
    if (surface_table(k->run, d, e, ec)) {
        lab_expect("nothing: no table was printed");
        return;
    }
    for (int i = 0; i < 7; i++)
        for (int j = 0; j < 7; j++) {
            if (fabs(d[i][j]) > fabs(d[bi][bj])) bi = i, bj = j;
            zeros += d[i][j] == 0;
        }
    lab_expect("dKp is largest, %+.1f, at e = %.3g, ec = %.3g; %d of the 49 centres give 0.  In the row e = 0 "
               "(ZE) it runs from %+.1f (ec %.3g) to %+.1f (ec %.3g).", d[bi][bj], e[bi], ec[bj], zeros, d[3][0],
               ec[0], d[3][6], ec[6]);
    lab_why("the rule table raises Kp where the error is large and still growing (e and ec of one sign: the "
            "cab moves away and accelerates away) and lowers it where the error already shrinks, so the gain "
            "follows the need to brake; a centroid over symmetric sets gives the 0s.");
}

static void key_fuzzy(const LabKey *k)
{
    const FuzzyPidCfg *f = scenario_ctrl_cfg_const(&k->run->scn, "fuzzy_pid");
    double dkp = f->fuzzy.axis[0].out_range[0], k0 = f->pid.kp[0];
    double d = pct(axis_rms(k->run, "fuzzy_pid", 0), axis_rms(k->run, "pid", 0));
    lab_expect("%s: fuzzy PID against PID, heave %+.2f%% (%.4f against %.4f m/s^2), pitch %+.2f%%, roll "
               "%+.2f%%, within the %.1f%% that dKp can reach.", fabs(d) < 100 * dkp / k0 ? "yes" : "no", d,
               axis_rms(k->run, "fuzzy_pid", 0), axis_rms(k->run, "pid", 0),
               pct(axis_rms(k->run, "fuzzy_pid", 1), axis_rms(k->run, "pid", 1)),
               pct(axis_rms(k->run, "fuzzy_pid", 2), axis_rms(k->run, "pid", 2)), 100 * dkp / k0);
    lab_why("dKp spans +-%.0f against K0's heave kp of %.0f: at most %.1f%% of the gain, so the scheduling "
            "can change the force by a few percent at most.", dkp, k0, 100 * dkp / k0);
}

/* The shares "e" (0) or "ec" (1) lie nearest each term, from `terms`. */
static int term_shares(const LabRun *r, int v, double s[7])
{
    const char *l = strstr(r->out, v ? "ec = -acceleration" : "e  = -velocity");
    if (!l) return -1;
    l += strlen(v ? "ec = -acceleration" : "e  = -velocity");
    strtod(l, (char **)&l);   /* the range */
    for (int k = 0; k < 7; k++) {
        s[k] = strtod(l, (char **)&l);
        if (*l == '%') l++;
    }
    return 0;
}

static void key_terms(const LabKey *k)
{
    double e[7], ec[7];
    term_shares(k->run, 0, e);
    term_shares(k->run, 1, ec);
    lab_expect("e lies on ZE %.1f%% of the time; ec leaves ZE %.1f%% of the time and sits on its end terms NB "
               "or PB %.1f%%.", e[3], 100 - ec[3], ec[0] + ec[6]);
    lab_why("e = -velocity is a few cm/s against its range, so the rules see only its middle row; ec = "
            "-acceleration is as large as its range, so the rule table mostly answers to ec alone, as a "
            "function of the sign of the acceleration.");
}

static void key_terms_wide(const LabKey *k)
{
    double a[7], b[7];
    term_shares(k->base, 1, a);
    term_shares(k->run, 1, b);
    const FuzzyPidCfg *f = scenario_ctrl_cfg_const(&k->run->scn, "fuzzy_pid");
    lab_expect("ec on NB or PB %.1f%% -> %.1f%% of the time, on ZE %.1f%% -> %.1f%%.", a[0] + a[6], b[0] + b[6],
               a[3], b[3]);
    lab_why("the inputs now lie nearer the middle terms, but whichever term fires, dKp stays within +-%.0f "
            "against K0's %.0f, so the ride cannot move by more than that share.",
            f->fuzzy.axis[0].out_range[0], f->pid.kp[0]);
}

static void key_fuzzy_wide(const LabKey *k)
{
    char ch[512];
    const FuzzyPidCfg *f = scenario_ctrl_cfg_const(&k->run->scn, "fuzzy_pid"), *f0 =
        scenario_ctrl_cfg_const(&k->base->scn, "fuzzy_pid");
    double scale = f->fuzzy.axis[0].out_range[0] / f0->fuzzy.axis[0].out_range[0], d[7][7], e[7], ec[7], sh[7];
    int ok = !surface_table(&k->runs[0], d, e, ec) && !term_shares(&k->runs[2], 0, sh);
    lab_expect("dKp up to +-%.0f against K0's %.0f: the fuzzy PID %s; clipped fraction %.3f -> %.3f.",
               f->fuzzy.axis[0].out_range[0], f->pid.kp[0],
               rms_changes(ch, sizeof ch, k->base, "fuzzy_pid", k->run, "fuzzy_pid"),
               lab_num(k->base, "fuzzy_pid", "clip_fraction"), lab_num(k->run, "fuzzy_pid", "clip_fraction"));
    lab_why("e sat on ZE %.1f%% of the time (5.3), so only the ZE row of the rule table fires: its dKp from "
            "%+.0f to %+.0f at the ends of ec, times %.0f here, %+.0f to %+.0f against K0's %.0f, and ec "
            "switches between its ends at the cab's frequencies, so the gain swings both ways and its effect "
            "averages out; what it changes, the band clips.", ok ? sh[3] : NAN, ok ? d[3][0] : NAN,
            ok ? d[3][6] : NAN, scale, ok ? scale * d[3][0] : NAN, ok ? scale * d[3][6] : NAN, f->pid.kp[0]);
}

/* The modes of modes[] in [lo, hi) Hz, as "modes in it: rear wheels roll
 * 18.55 Hz, ..."; "no mode in it" when there is none. */
static const char *modes_in(char *buf, size_t len, const Mode *modes, double lo, double hi)
{
    int n = 0;
    buf[0] = '\0';
    for (int i = 0; i < NQ; i++)
        if (modes[i].freq_hz >= lo && modes[i].freq_hz < hi)
            snprintf(buf + strlen(buf), len - strlen(buf), "%s%s %.2f Hz", n++ ? ", " : "modes in it: ",
                     modes[i].dominant, modes[i].freq_hz);
    if (!n) snprintf(buf, len, "no mode in it");
    return buf;
}

/* 5.4, measured: the octave where the fuzzy PID's heave differs most from
 * the PID's, against the one that holds most of the heave, with their
 * shares of the variance and the modes in them. */
static void key_psd_differ(const LabKey *k)
{
    double lo[PSD_MAX_BANDS], hi[PSD_MAX_BANDS], pid[PSD_MAX_BANDS], fz[PSD_MAX_BANDS], most = 0, var = 0;
    int n = psd_bands(k->run, "heave", "pid", lo, hi, pid), at = -1, big = 0;
    if (psd_bands(k->run, "heave", "fuzzy_pid", lo, hi, fz) != n) n = 0;
    for (int b = 0; b < n; b++) {
        double d = pct(fz[b], pid[b]);
        if (fabs(d) > fabs(most)) most = d, at = b;
        if (pid[b] > pid[big]) big = b;
        var += pid[b] * pid[b];
    }
    lab_expect("heave differs most in the %.2f-%.2f Hz octave: the fuzzy PID %+.2f%% against the PID.",
               at >= 0 ? lo[at] : NAN, at >= 0 ? hi[at] : NAN, most);
    const FuzzyPidCfg *f = k->run->has_scn ? scenario_ctrl_cfg_const(&k->run->scn, "fuzzy_pid") : NULL;
    Mode modes[NQ];
    char in_at[256] = "", in_big[256] = "";
    if (n && at >= 0 && !scn_modes(k->run, modes)) {
        modes_in(in_at, sizeof in_at, modes, lo[at], hi[at]);
        modes_in(in_big, sizeof in_big, modes, lo[big], hi[big]);
    }
    lab_why("measured, octave by octave: the %.2f-%.2f Hz octave holds %.1f%% of the PID's heave variance (%s); "
            "where the heave is largest, %.2f-%.2f Hz (%.0f%% of the variance; %s), the fuzzy PID is %+.2f%% against "
            "the PID.  The scheduling moves heave's kp by at most %.1f%% of K0 (dKp +-%.0f against %.0f, as in "
            "5.2), so every octave differs by little, and the largest share need not lie where the motion is.",
            at >= 0 ? lo[at] : NAN, at >= 0 ? hi[at] : NAN, at >= 0 ? 100 * pid[at] * pid[at] / var : NAN, in_at,
            n ? lo[big] : NAN, n ? hi[big] : NAN, n ? 100 * pid[big] * pid[big] / var : NAN, in_big,
            n ? pct(fz[big], pid[big]) : NAN, f ? 100 * f->fuzzy.axis[0].out_range[0] / f->pid.kp[0] : NAN,
            f ? f->fuzzy.axis[0].out_range[0] : NAN, f ? f->pid.kp[0] : NAN);
}

/* ---- lab 6 ---------------------------------------------------------------- */

static void key_mpc(const LabKey *k)
{
    char below[64], ch[512];
    int n = axes_below(below, sizeof below, k->run, "mpc", k->run, "skyhook");
    lab_expect("%s: the MPC beats the skyhook on %s (%d of 3): %s.  Step time %.0f us against %.1f.",
               n == 3 ? "yes" : "not on every axis", below, n,
               rms_changes(ch, sizeof ch, k->run, "skyhook", k->run, "mpc"), lab_num(k->run, "mpc", "step_time_us.mean"),
               lab_num(k->run, "skyhook", "step_time_us.mean"));
    const MpcCfg *m = scenario_ctrl_cfg_const(&k->run->scn, "mpc");
    lab_why("the MPC minimises the cab accelerations weighted by q_acc %.3g, %.3g, %.3g (heave, pitch, roll) "
            "over %d steps of %.0f ms, the band known at every step; an axis its weights care less for than "
            "the skyhook's damping does is left worse.  Solving a QP every %.0f ms costs %.0f times the "
            "skyhook's step.", m->q_acc[0], m->q_acc[1], m->q_acc[2], m->horizon, 1e3 * m->ts,
            1e3 * (m->resolve > 0 ? m->resolve : m->ts), lab_num(k->run, "mpc", "step_time_us.mean") /
            lab_num(k->run, "skyhook", "step_time_us.mean"));
}

/* Against the baseline, lane mpc: what moved, and the step time. */
static void key_mpc_change(const LabKey *k, const char *why)
{
    char ch[512], up[64], down[64];
    axes_below(down, sizeof down, k->run, "mpc", k->base, "mpc");
    axes_below(up, sizeof up, k->base, "mpc", k->run, "mpc");
    lab_expect("the MPC %s; better on %s, worse on %s; step time %.0f -> %.0f us.",
               rms_changes(ch, sizeof ch, k->base, "mpc", k->run, "mpc"), down, up,
               lab_num(k->base, "mpc", "step_time_us.mean"), lab_num(k->run, "mpc", "step_time_us.mean"));
    lab_why("%s  (The MPC's clipped fraction %.3f -> %.3f, its travel max %.2f -> %.2f mm.)", why,
            lab_num(k->base, "mpc", "clip_fraction"), lab_num(k->run, "mpc", "clip_fraction"),
            lab_num(k->base, "mpc", "mount_travel_max_mm"), lab_num(k->run, "mpc", "mount_travel_max_mm"));
}

static void key_horizon(const LabKey *k)
{
    const MpcCfg *m = scenario_ctrl_cfg_const(&k->run->scn, "mpc");
    Mode modes[NQ];
    double f = scn_modes(k->run, modes) ? NAN : mode_hz(modes, "cab heave");
    char why[512];
    snprintf(why, sizeof why, "%d steps of %.0f ms see %.0f ms ahead, %.2f of the cab heave period (%.2f s at "
             "%.2f Hz): the prediction ends before the motion it acts on turns, and the terminal weight has "
             "to stand in for the rest.  A QP of x%.2f the steps costs x%.2f the time per step.", m->horizon,
             1e3 * m->ts, 1e3 * m->horizon * m->ts, m->horizon * m->ts * f, 1 / f, f,
             (double)m->horizon / ((const MpcCfg *)scenario_ctrl_cfg_const(&k->base->scn, "mpc"))->horizon,
             lab_num(k->run, "mpc", "step_time_us.mean") / lab_num(k->base, "mpc", "step_time_us.mean"));
    key_mpc_change(k, why);
}

/* 6.9: a long horizon in few moves: the reach of its steps against the
 * size of its QP, whose variables are the moves (4 a move and 8 slacks). */
static void key_moves(const LabKey *k)
{
    const MpcCfg *m = scenario_ctrl_cfg_const(&k->run->scn, "mpc"),
                 *b = scenario_ctrl_cfg_const(&k->base->scn, "mpc");
    Mode modes[NQ];
    double f = scn_modes(k->run, modes) ? NAN : mode_hz(modes, "cab heave");
    MpcBlocks bl;
    int last = 0, moves = m->moves ? m->moves : m->horizon;
    if (mpc_blocks_init(&bl, m->horizon, m->moves) == 0) {
        last = bl.start[bl.M] - bl.start[bl.M - 1];
        mpc_blocks_free(&bl);
    }
    char why[640];
    snprintf(why, sizeof why, "%d steps of %.0f ms see %.0f ms ahead, %.2f of the cab heave period (%.2f Hz), "
             "but the QP chooses %d moves a mount, held over blocks of 1 to %d steps: %d variables against "
             "%d for the %d steps of the baseline (a move a step over %d steps would be %d; its time grows "
             "faster than the variables squared, `cablab bench`'s N = 80).  The cost still sees every step, so "
             "the reach is kept; what the blocks give up is freedom late in the plan, which is planned again "
             "before it is applied.", m->horizon, 1e3 * m->ts, 1e3 * m->horizon * m->ts, m->horizon * m->ts * f,
             f, moves, last, 4 * moves + 8, 4 * b->horizon + 8, b->horizon, m->horizon, 4 * m->horizon + 8);
    key_mpc_change(k, why);
}

/* The share of intervals of length h in which a velocity oscillating at f
 * Hz changes sign: it does so 2 f times a second. */
static double reversals(double f, double h) { return fmin(1, 2 * f * h); }

/* 6.3: a plan that spans a reversal of the mount's velocity counts, past
 * it, on forces a damper can only give with the band at every step. */
static void why_band_horizon(const LabKey *k, const Mode *modes, char *buf, size_t len)
{
    const MpcCfg *m = scenario_ctrl_cfg_const(&k->run->scn, "mpc");
    double h = m->horizon * m->ts, fh = mode_hz(modes, "cab heave"), fp = mode_hz(modes, "frame pitch");
    snprintf(buf, len, "with the band at the first step only, the plan may push later: a plan of %.0f ms spans a "
             "reversal of the mount's velocity (2 f H) %.0f%% of the time at the cab heave mode (%.2f Hz), %.0f%% "
             "at the frame pitch mode (%.2f Hz), and its first move is chosen for forces the damper cannot give "
             "after it.", 1e3 * h, 100 * reversals(fh, h), fh, 100 * reversals(fp, h), fp);
}

/* 6.4: q_vel v^2 against q_acc (2 pi f v)^2 at the modes. */
static void why_q_vel(const LabKey *k, const Mode *modes, char *buf, size_t len)
{
    const MpcCfg *m = scenario_ctrl_cfg_const(&k->run->scn, "mpc");
    double fh = mode_hz(modes, "cab heave"), fr = mode_hz(modes, "cab roll");
    snprintf(buf, len, "a velocity weights q_vel v^2 against q_acc (2 pi f v)^2: at the cab heave mode (%.2f Hz) "
             "heave's q_vel %.3g is %.2f of its acceleration weight, at the cab roll mode (%.2f Hz) roll's %.3g is "
             "%.1f times it, so the slow modes are damped most, like the skyhook, at the price of the faster "
             "accelerations.", fh, m->q_vel[0], m->q_vel[0] / (m->q_acc[0] * pow(2 * M_PI * fh, 2)), fr,
             m->q_vel[2], m->q_vel[2] / (m->q_acc[2] * pow(2 * M_PI * fr, 2)));
}

/* 6.8: a request held for the re-solve period at an edge meets a reversal
 * of the mount's velocity, where the edge crosses zero, in 2 f h of them. */
static void why_edge_request(const LabKey *k, const Mode *modes, char *buf, size_t len)
{
    const MpcCfg *m = scenario_ctrl_cfg_const(&k->run->scn, "mpc");
    double h = m->resolve > 0 ? m->resolve : m->ts, fh = mode_hz(modes, "cab heave"),
           fw = mode_hz(modes, "front wheels heave");
    snprintf(buf, len, "the request is held for %.0f ms, while the band moves with the mount's velocity: at an "
             "edge asked for as it is, the force falls inside the band as the velocity moves on, and the "
             "velocity reverses within the step in %.1f%% of the steps at the cab heave mode (%.2f Hz), %.0f%% "
             "at the front wheel hop (%.1f Hz).", 1e3 * h, 100 * reversals(fh, h), fh, 100 * reversals(fw, h), fw);
}

/* Why an MPC setting of lab 6 moves the ride, by the setting a step changes. */
static const struct {
    const char *set;
    void (*why)(const LabKey *k, const Mode *modes, char *buf, size_t len);
} mpc_why[] = {
    { "mpc.band_horizon=", why_band_horizon },
    { "mpc.q_vel=", why_q_vel },
    { "mpc.edge_request=", why_edge_request },
};

/* 6.3, 6.4, 6.8: what the step's setting changed, and why (mpc_why), from
 * the modes of the step's truck. */
static void key_mpc_setting(const LabKey *k)
{
    Mode modes[NQ];
    char why[768];
    size_t w = sizeof mpc_why / sizeof mpc_why[0];
    for (int i = 0; k->run->argv[i] && w == sizeof mpc_why / sizeof mpc_why[0]; i++)
        for (size_t c = 0; c < sizeof mpc_why / sizeof mpc_why[0]; c++)
            if (strncmp(k->run->argv[i], mpc_why[c].set, strlen(mpc_why[c].set)) == 0) w = c;
    assert(w < sizeof mpc_why / sizeof mpc_why[0]);   /* a step of the table sets one of them */
    if (scn_modes(k->run, modes))
        for (int i = 0; i < NQ; i++) modes[i] = (Mode){ .freq_hz = NAN };
    mpc_why[w].why(k, modes, why, sizeof why);
    key_mpc_change(k, why);
}

static void key_travel(const LabKey *k)
{
    const LabRun *r = k->run;
    double lim = 1e3 * r->scn.vehicle.s_max;
    static const char *const lane[3] = { "passive", "skyhook", "mpc" };
    char list[512] = "";
    int nearest = 0;
    for (int i = 0; i < 3; i++) {
        snprintf(list + strlen(list), sizeof list - strlen(list), "%s%s %.2f mm, %g hits", i ? "; " : "", lane[i],
                 lab_num(r, lane[i], "mount_travel_max_mm"), lab_num(r, lane[i], "bumpstop_hits"));
        if (fabs(lab_num(r, lane[i], "mount_travel_max_mm") - lim) <
            fabs(lab_num(r, lane[nearest], "mount_travel_max_mm") - lim))
            nearest = i;
    }
    lab_expect("limit %.1f mm (the largest travel in 6.1: %.2f mm): %s.  Nearest its limit: %s.", lim,
               fmax(lab_num(k->base, "skyhook", "mount_travel_max_mm"), lab_num(k->base, "mpc", "mount_travel_max_mm")),
               list, lane[nearest]);
    lab_why("the MPC keeps the travel as a softened constraint over its horizon, so it brakes before the stop; "
            "the skyhook does not know the stop, hits it, and pays in peaks: heave peak %.3f -> %.3f m/s^2, "
            "heave RMS %+.0f%%.", lab_num(k->base, "skyhook", "peak.heave"), lab_num(r, "skyhook", "peak.heave"),
            pct(axis_rms(r, "skyhook", 0), axis_rms(k->base, "skyhook", 0)));
}

static void key_tune_axis(const LabKey *k)
{
    Tuned t = tuned(k->run);
    lab_expect("J %.4f -> %.4f: heave %.4f against skyhook's %.4f (x%.3f); pitch %.4f against %.4f, roll %.4f "
               "against %.4f (not in J).", t.j0, t.j, t.rms[0], t.ref[0], t.rms[0] / t.ref[0], t.rms[1], t.ref[1],
               t.rms[2], t.ref[2]);
    lab_why("with only heave in J the optimiser spends the four mounts on heave: pitch x%.2f and roll x%.2f of "
            "the skyhook's, what heave's x%.3f costs.", t.rms[1] / t.ref[1], t.rms[2] / t.ref[2],
            t.rms[0] / t.ref[0]);
}

static void key_tune_trade(const LabKey *k)
{
    Tuned h = tuned(k->base), r = tuned(k->run);
    lab_expect("roll alone: J %.4f -> %.4f, roll x%.3f of skyhook's, while heave goes to x%.3f; tuned for heave, "
               "heave x%.3f and roll x%.3f.  %s", r.j0, r.j, r.rms[2] / r.ref[2], r.rms[0] / r.ref[0],
               h.rms[0] / h.ref[0], h.rms[2] / h.ref[2],
               r.rms[0] / r.ref[0] > 1 && h.rms[2] / h.ref[2] > r.rms[2] / r.ref[2]
                   ? "No: each axis goes below skyhook only at the other's cost."
                   : "Here one set does well on both.");
    lab_why("measured, not derived from a model: roll x%.3f and heave x%.3f of skyhook's tuned for roll, heave "
            "x%.3f and roll x%.3f tuned for heave.  The "
            "reason: heave is the mounts' sum, roll left against right, and a semi-active mount only brakes its "
            "own velocity, heave's plus or minus roll's, so a force that brakes one axis pushes the other on.",
            r.rms[2] / r.ref[2], r.rms[0] / r.ref[0], h.rms[0] / h.ref[0], h.rms[2] / h.ref[2]);
}

/* ---- lab 7 ---------------------------------------------------------------- */

static void key_mine(const LabKey *k)
{
    char ch[512], sk[512];
    lab_expect("mine against passive: %s; skyhook: %s.", rms_changes(ch, sizeof ch, k->run, "passive", k->run,
               "mine"), rms_changes(sk, sizeof sk, k->run, "passive", k->run, "skyhook"));
    double h = pct(axis_rms(k->run, "mine", 0), axis_rms(k->run, "passive", 0));
    lab_why("mine.lua asks all four mounts for one force against the cab's heave velocity, -gain v/4, less "
            "the passive force: it puts a heave skyhook in place of the mounts' passive damping, so pitch "
            "is left undamped (%+.0f%%) and roll %+.0f%%, and heave is %s passive (%+.0f%%), where the "
            "skyhook of the scenario, on every mount's own velocity, gets %+.0f%%.",
            pct(axis_rms(k->run, "mine", 1), axis_rms(k->run, "passive", 1)),
            pct(axis_rms(k->run, "mine", 2), axis_rms(k->run, "passive", 2)), h < 0 ? "below" : "above", h,
            pct(axis_rms(k->run, "skyhook", 0), axis_rms(k->run, "passive", 0)));
}

static void key_mine_gain(const LabKey *k)
{
    char ch[512];
    lab_expect("twice the gain: mine %s; clipped fraction %.3f -> %.3f.",
               rms_changes(ch, sizeof ch, k->base, "mine", k->run, "mine"), lab_num(k->base, "mine", "clip_fraction"),
               lab_num(k->run, "mine", "clip_fraction"));
    lab_why("a parameter is set like any scenario field; more damping of the cab's heave velocity lowers heave "
            "until the band clips it, as in lab 3.2.");
}

static void key_tune_mine(const LabKey *k)
{
    Tuned t = tuned(k->run);
    double gain = NAN, start = NAN;
    tune_values(k->run, "mine.gain", "tuned", &gain, 1);
    tune_values(k->run, "mine.gain", "start", &start, 1);
    lab_expect("gain %.0f (from %.0f): J %.4f -> %.4f; heave x%.3f, pitch x%.3f, roll x%.3f of passive.", gain,
               start, t.j0, t.j, t.rms[0] / t.ref[0], t.rms[1] / t.ref[1],
               t.rms[2] / t.ref[2]);
    lab_why("a Lua parameter is tuned like a built-in gain, in log space from its start value.  J is the mean "
            "of the three ratios: the gain buys heave (x%.3f) and roll at pitch's cost (x%.3f), since mine.lua "
            "damps heave only.", t.rms[0] / t.ref[0], t.rms[1] / t.ref[1]);
}

/* ---- the table ------------------------------------------------------------- */

/* Lab 6's trade between the axes: the MPC tuned on one axis against skyhook. */
#define TRADE_STEP(axis)                                                                              \
    "tune", "@S", "--controller", "mpc", "--reference", "plugins/skyhook.lua", "--axes", axis,      \
        "--objective", "max", "--param", "mpc.q_acc", "--param", "mpc.q_vel=50,50,50", "--param", \
        "mpc.r", "--set", "duration=5", "--set", "mpc.resolve=0.001", "--evaluations", "30"

/* Lab 4's built-in starting gains, and its tune from them. */
#define PID_BUILTIN "--set", "pid.kp=6000,1500,3000", "--set", "pid.kd=50,10,20"
#define PID_TUNE(objective) \
    "tune", "@S", "--controller", "pid", "--objective", objective, PID_BUILTIN, "--set", "duration=5", "--evaluations", "20"

const Lab lab_table[] = {
    { "the passive truck, its modes and frequency response", "docs/labs/lab1.md",
      "scenarios/labs/lab1_passive.lua", {
        { "1.1 the ten modes", { "modes" }, LAB_SETS_VEHICLE, 0, key_modes, 0 },
        { "1.2 a cab 20 % heavier", { "modes", "--set", "vehicle.cab_mass=@x1.2" }, LAB_SETS_VEHICLE, 1,
          key_heavier_cab, 0 },
        { "1.3 responses to all four wheels in phase", { "frf" }, LAB_SETS_VEHICLE, 0, key_frf_phase, 0 },
        { "1.4 the same at the scenario's speed, rear wheels delayed", { "frf", "@S" }, LAB_SETS_ALL, 3,
          key_frf_delayed, 0 },
        { "1.5 the passive ride on class A", { "run", "@S" }, LAB_SETS_ALL, 0, key_passive, 0 },
        { "figure: frequency responses", { "frf", "@S", "--plot", "@P" }, LAB_SETS_ALL, 0, NULL, 0 },
    } },
    { "ISO 8608 roads, PSD, speed and the left/right coherence", "docs/labs/lab2.md",
      "scenarios/labs/lab2_roads.lua", {
        { "2.1 the spatial PSD of a class B road against its line",
          { "road", "--class", "B", "--speed", "10", "--duration", "300", "--seed", "1", "--psd" }, LAB_SETS_NONE, 0,
          key_road_psd, 0 },
        { "2.1 the same road class, another seed: the scatter of the estimate",
          { "road", "--class", "B", "--speed", "10", "--duration", "300", "--seed", "2", "--psd" }, LAB_SETS_NONE, 1,
          key_road_seed, 0 },
        { "2.2 the passive ride at 10 m/s", { "run", "@S" }, LAB_SETS_ALL, 0, key_class_b, 0 },
        { "2.3 at 20 m/s", { "run", "@S", "--set", "road.speed=20" }, LAB_SETS_ALL, 3, key_speed, 0 },
        { "2.4 right track independent of the left", { "run", "@S", "--set", "road.coherence=independent" },
          LAB_SETS_ALL, 3, key_coherence, 0 },
        { "2.4 coherence falling with wavelength", { "run", "@S", "--set", "road.coherence=wavelength" },
          LAB_SETS_ALL, 3, key_coherence, 0 },
        { "2.5 where in frequency the cab moves", { "psd", "@S" }, LAB_SETS_ALL, 0, key_psd_where, 0 },
        { "figure: the road against the ISO classes",
          { "road", "--class", "B", "--speed", "10", "--duration", "300", "--seed", "1", "--plot", "@P" },
          LAB_SETS_NONE, 0, NULL, 0 },
    } },
    { "skyhook and the semi-active band", "docs/labs/lab3.md", "scenarios/labs/lab3_skyhook.lua", {
        { "3.1 passive against the clipped skyhook", { "run", "@S" }, LAB_SETS_ALL, 0, key_skyhook, 0 },
        { "3.2 the skyhook gain swept, with the clipped fraction", { "run", "@D/lua/lab_skyhook_sweep.lua" },
          LAB_SETS_NONE, 0, key_sweep, 1 },
        { "3.3 an ideal active force instead of the damper",
          { "run", "@S", "--set", "actuator.mode=active", "--set", "actuator.f_max=2000" }, LAB_SETS_ALL, 1,
          key_active, 0 },
        { "3.4 a wider band at the soft end alone", { "run", "@S", "--set", "actuator.soft=0.05" }, LAB_SETS_ALL, 1,
          key_soft_end, 0 },
        { "3.4 a wider band at the hard end alone", { "run", "@S", "--set", "actuator.hard=5" }, LAB_SETS_ALL, 1,
          key_hard_end, 0 },
        { "3.5 the TUI, c_sky doubled and saved at t = 5 s: the same run headless",
          { "run", "@S", "--set", "skyhook.c_sky=10000", "--set", "settle=6" }, LAB_SETS_ALL, 1, key_tui_reload, 0 },
        { "figure: time traces and RMS bars", { "run", "@S", "--plot", "@P" }, LAB_SETS_ALL, 0, NULL, 0 },
    } },
    { "PID tuning by hand and by cablab tune", "docs/labs/lab4.md", "scenarios/labs/lab4_pid.lua", {
        { "4.1 the gains of the scenario", { "run", "@S" }, LAB_SETS_ALL, 0, key_pid_file, 0 },
        { "4.2 by hand: the built-in starting gains", { "run", "@S", PID_BUILTIN }, LAB_SETS_ALL, 1,
          key_pid_builtin, 0 },
        { "4.3 by the optimiser from the built-in gains (worst axis, 20 short runs)", { PID_TUNE("max") },
          LAB_SETS_ALL, 0, key_tune_pid, 0 },
        { "4.3 the same by the mean of the axes", { PID_TUNE("mean") }, LAB_SETS_ALL, 3, key_tune_mean, 0 },
        { "4.4 the file's gains on a rougher road, slower",
          { "run", "@S", "--set", "road.class=B", "--set", "road.speed=5" }, LAB_SETS_ALL, 1, key_other_road, 0 },
        { "4.4 the gains of 4.3 on that road",
          { "run", "@S", "@T3", "--set", "road.class=B", "--set", "road.speed=5" }, LAB_SETS_ALL, 5,
          key_carry_over, 0 },
        { "figure: time traces and RMS bars", { "run", "@S", "--plot", "@P" }, LAB_SETS_ALL, 0, NULL, 0 },
    } },
    { "fuzzy PID and its rule surface", "docs/labs/lab5.md", "scenarios/labs/lab5_fuzzy.lua", {
        { "5.1 the gain changes at the term centres (heave)", { "surface", "@S" }, LAB_SETS_ALL, 0, key_surface, 0 },
        { "5.2 fuzzy PID against PID from the same K0", { "run", "@S" }, LAB_SETS_ALL, 0, key_fuzzy, 0 },
        { "5.3 where the heave inputs lie among the terms", { "terms", "@S" }, LAB_SETS_ALL, 0, key_terms, 0 },
        { "5.3 the same with the input ranges doubled",
          { "terms", "@S", "--set", "fuzzy_pid.ranges_heave=2,0.2,400,20,4" }, LAB_SETS_ALL, 3, key_terms_wide, 0 },
        { "5.3 the heave output ranges ten times the paper's",
          { "run", "@S", "--set", "fuzzy_pid.ranges_heave=1,0.1,4000,200,40" }, LAB_SETS_ALL, 2, key_fuzzy_wide, 0 },
        { "5.4 where in frequency the scheduling acts", { "psd", "@S" }, LAB_SETS_ALL, 0, key_psd_differ, 0 },
        { "figure: the rule surfaces dKp, dKi, dKd of heave", { "surface", "@S", "--plot", "@P" }, LAB_SETS_ALL, 0, NULL, 0 },
    } },
    { "MPC weights, horizon and constraints", "docs/labs/lab6.md", "scenarios/labs/lab6_mpc.lua", {
        { "6.1 MPC against skyhook", { "run", "@S" }, LAB_SETS_ALL, 0, key_mpc, 0 },
        { "6.2 a shorter horizon", { "run", "@S", "--set", "mpc.horizon=10" }, LAB_SETS_ALL, 1, key_horizon, 0 },
        { "6.3 the band known at the first step only", { "run", "@S", "--set", "mpc.band_horizon=false" },
          LAB_SETS_ALL, 1, key_mpc_setting, 0 },
        { "6.4 a weight on cab velocity too", { "run", "@S", "--set", "mpc.q_vel=50,50,50" }, LAB_SETS_ALL, 1,
          key_mpc_setting, 0 },
        { "6.5 a travel limit every controller reaches, softened in the MPC",
          { "run", "@S", "--set", "vehicle.mount_travel_max=0.003" }, LAB_SETS_ALL, 1, key_travel, 0 },
        { "6.6 tuned for heave alone, re-solved every 1 ms", { TRADE_STEP("heave") }, LAB_SETS_ALL, 0,
          key_tune_axis, 0 },
        { "6.7 tuned for roll alone", { TRADE_STEP("roll") }, LAB_SETS_ALL, 6, key_tune_trade, 0 },
        { "6.8 the first move asked for as it is", { "run", "@S", "--set", "mpc.edge_request=false" },
          LAB_SETS_ALL, 1, key_mpc_setting, 0 },
        { "6.9 four times the horizon in 10 moves",
          { "run", "@S", "--set", "mpc.horizon=80", "--set", "mpc.moves=10" }, LAB_SETS_ALL, 1, key_moves, 0 },
        { "figure: time traces and RMS bars", { "run", "@S", "--plot", "@P" }, LAB_SETS_ALL, 0, NULL, 0 },
    } },
    { "your own controller in Lua", "docs/labs/lab7.md", "scenarios/labs/lab7_own.lua", {
        { "7.1 mine.lua against skyhook", { "run", "@S" }, LAB_SETS_ALL, 0, key_mine, 0 },
        { "7.2 twice the gain", { "run", "@S", "--set", "mine.gain=8000" }, LAB_SETS_ALL, 1, key_mine_gain, 0 },
        { "7.3 its gain by the optimiser",
          { "tune", "@S", "--controller", "mine.lua", "--param", "mine.gain=4000", "--set", "duration=5",
            "--evaluations", "12" }, LAB_SETS_ALL, 0, key_tune_mine, 0 },
        { "figure: time traces and RMS bars", { "run", "@S", "--plot", "@P" }, LAB_SETS_ALL, 0, NULL, 0 },
    } },
};
_Static_assert(sizeof lab_table / sizeof lab_table[0] == LAB_COUNT, "LAB_COUNT is the number of labs");
