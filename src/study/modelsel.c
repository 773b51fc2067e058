/*
 * modelsel.c -- the candidates of modelsel.h, measured and ranked.
 *
 * Each reading is one small table; a candidate is one row of each, so a
 * new reading is one more row and every candidate sees it.  The springs
 * are gaps for every candidate alike, so each candidate is judged after
 * the same calibration, not with the typical springs, which would judge
 * the springs instead.  Implausible candidates are not calibrated: the
 * springs could make up for a tire six times too stiff at two RMS values,
 * and that is the fit the road test cannot be trusted to reject.
 */
#include "modelsel.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "linear.h"
#include "model.h"
#include "road.h"
#include "status.h"

static const struct {
    const char *name;
    int unit;
} tires[] = {
    { "mm", TIRE_FIT_MM },   /* the fit read in mm and N */
    { "cm", TIRE_FIT_CM },   /* in cm and N */
};

/* The frame pitch inertia from a dynamic index DI = k^2 / (d1 d2): the
 * radius of gyration k against the axles' distances from the centre of
 * mass; 0 keeps the table's value. */
static const struct {
    const char *name;
    double frame_pitch, frame_roll, cab_pitch, cab_roll;
    double dynamic_index;
} inertias[] = {
    /* the x-direction values with pitch, as the paper's equations pair them */
    { "paper", PARAMS_PAPER_I_FRAME_X, PARAMS_PAPER_I_FRAME_Y, PARAMS_PAPER_I_CAB_X, PARAMS_PAPER_I_CAB_Y, 0 },
    /* I_x with roll, the usual meaning of an x-axis inertia */
    { "swapped", PARAMS_PAPER_I_FRAME_Y, PARAMS_PAPER_I_FRAME_X, PARAMS_PAPER_I_CAB_Y, PARAMS_PAPER_I_CAB_X, 0 },
    /* the paper's pairing, the frame's pitch from the index: 0.5 is the low
     * end of trucks' (mass near the middle), 1 the high end */
    { "index 0.5", 0, PARAMS_PAPER_I_FRAME_Y, PARAMS_PAPER_I_CAB_X, PARAMS_PAPER_I_CAB_Y, 0.5 },
    { "index 1", 0, PARAMS_PAPER_I_FRAME_Y, PARAMS_PAPER_I_CAB_X, PARAMS_PAPER_I_CAB_Y, 1.0 },
};

/* The paper's accelerometer sat on the seat floor; the centre of mass is
 * the simplification a model makes, kept in the table to show what it
 * changes, not as a reading of the test. */
static const struct {
    const char *name;
    double x, y;
    int where_measured;
} sensors[] = {
    { "centre", 0, 0, 0 },
    { "seat floor", VAL_SEAT_FLOOR_X_M, VAL_SEAT_FLOOR_Y_M, 1 },
};

#define COUNT(a) (sizeof(a) / sizeof((a)[0]))
#define NCOHERENCE 3

int msel_cfg_check(const MselCfg *cfg, char *err, size_t errlen)
{
    int a0 = cfg->fit_seed, a1 = cfg->fit_seed + cfg->fit_seeds - 1;
    int b0 = cfg->check_seed, b1 = cfg->check_seed + cfg->check_seeds - 1;
    if (cfg->npts < 1 || cfg->npts > MSEL_MAX_POINTS) {
        snprintf(err, errlen, "the report takes 1 to %d training points", MSEL_MAX_POINTS);
        return -1;
    }
    if (a0 <= b1 && b0 <= a1) {
        snprintf(err, errlen, "the check roads (seeds %d-%d) overlap the fit's (%d-%d): the check would not be "
                 "independent", b0, b1, a0, a1);
        return -1;
    }
    return 0;
}

double msel_accuracy(double m, const ValRms *r, double *lo, double *hi)
{
    double a = val_accuracy_pct(m, r->min), b = val_accuracy_pct(m, r->max);
    *lo = fmin(a, b);
    /* the best road is one that hits M, if M lies within the spread */
    *hi = m >= r->min && m <= r->max ? 100.0 : fmax(a, b);
    return val_accuracy_pct(m, r->mean);
}

/* The vehicle of a candidate, with the typical springs. */
static void candidate_vehicle(Params *p, int t, int i)
{
    params_default(p);
    p->tire_fit_unit = tires[t].unit;
    p->k_susp_front = PARAMS_GAP_SUSP_FRONT;
    p->k_susp_rear = PARAMS_GAP_SUSP_REAR;
    p->k_mount_front = PARAMS_GAP_MOUNT_FRONT;
    p->k_mount_rear = PARAMS_GAP_MOUNT_REAR;
    p->i_frame_pitch = inertias[i].dynamic_index > 0 ? inertias[i].dynamic_index * p->m_frame * p->d1 * p->d2
                                                     : inertias[i].frame_pitch;
    p->i_frame_roll = inertias[i].frame_roll;
    p->i_cab_pitch = inertias[i].cab_pitch;
    p->i_cab_roll = inertias[i].cab_roll;
}

/* Static tire state and modes.  An exit status. */
static int measure_structure(MselRow *r, char *err, size_t errlen)
{
    static const int wheel[2] = { 0, 2 };        /* front-left, rear-right */
    Model m;
    Linear lin;
    Mode modes[NQ];
    if (model_init(&m, &r->vehicle, err, errlen)) return EXIT_INPUT;
    for (int k = 0; k < 2; k++) {
        r->tire_defl_mm[k] = m.defl0[E_TIRE + wheel[k]] * 1e3;
        r->tire_k[k] = m.k[E_TIRE + wheel[k]];
    }
    if (linear_new(&lin, &m) || linear_modes(&lin, modes)) {
        linear_free(&lin);
        snprintf(err, errlen, "the eigenvalue problem could not be solved");
        return EXIT_SIM;
    }
    linear_free(&lin);
    r->hop_hz[0] = INFINITY;
    r->hop_hz[1] = 0;
    for (int k = 0; k < NQ; k++) {
        if (strstr(modes[k].dominant, "wheels")) {
            r->hop_hz[0] = fmin(r->hop_hz[0], modes[k].freq_hz);
            r->hop_hz[1] = fmax(r->hop_hz[1], modes[k].freq_hz);
        }
        if (strcmp(modes[k].dominant, "frame heave") == 0) r->frame_heave_hz = modes[k].freq_hz;
        if (strcmp(modes[k].dominant, "frame pitch") == 0) r->frame_pitch_hz = modes[k].freq_hz;
    }
    return EXIT_OK;
}

static const char *implausible(const MselRow *r, int sensor)
{
    for (int k = 0; k < 2; k++) {
        if (r->tire_k[k] < MSEL_TIRE_K_MIN || r->tire_k[k] > MSEL_TIRE_K_MAX) return "tire stiffness";
        if (r->tire_defl_mm[k] < MSEL_TIRE_DEFL_MIN_MM || r->tire_defl_mm[k] > MSEL_TIRE_DEFL_MAX_MM)
            return "tire deflection";
    }
    if (r->hop_hz[0] < MSEL_HOP_MIN_HZ || r->hop_hz[1] > MSEL_HOP_MAX_HZ) return "wheel hop";
    if (r->frame_heave_hz > MSEL_FRAME_MAX_HZ || r->frame_pitch_hz > MSEL_FRAME_MAX_HZ) return "frame modes";
    return sensors[sensor].where_measured ? NULL : "sensor point";
}

/* The passive truck of scn on the check roads at every training speed. */
static int check_roads(const MselCfg *cfg, const Scenario *scn, ValSetup v, ValRms *out, char *err, size_t errlen)
{
    double speeds[MSEL_MAX_POINTS];
    for (int i = 0; i < cfg->npts; i++) speeds[i] = cfg->pts[i].kmh / KMH_PER_MS;
    v.seeds = cfg->check_seeds;
    v.seed = cfg->check_seed;
    v.duration = cfg->check_duration;
    return val_simulate_speeds(scn, &v, speeds, cfg->npts, out, err, errlen);
}

/* The calibration of a plausible candidate and its check.  An exit status. */
static int calibrate(const MselCfg *cfg, const Scenario *base, MselRow *r, char *err, size_t errlen)
{
    static Calib c;            /* large (a Scenario); one report at a time */
    ValSetup v = r->setup;
    v.seeds = cfg->fit_seeds;
    v.seed = cfg->fit_seed;
    v.duration = cfg->fit_duration;
    calib_init(&c, base, &v, cfg->pts, cfg->npts);
    for (const char *names[] = { "susp_springs", "mount_springs" }, **n = names; n < names + 2; n++)
        if (calib_add(&c, *n, 1, err, errlen)) return EXIT_INPUT;
    int rc = calib_fit(&c);
    if (rc) {
        snprintf(err, errlen, "%s", c.err);
        return rc;
    }
    r->calibrated = 1;
    r->scale[0] = c.par[0];
    r->scale[1] = c.par[1];
    r->poor = calib_poor(&c, NULL);
    if ((rc = check_roads(cfg, &c.scn, r->setup, r->fitted, err, errlen))) return rc;
    r->score = INFINITY;
    for (int i = 0; i < cfg->npts; i++) r->score = fmin(r->score, val_accuracy_pct(cfg->pts[i].rms, r->fitted[i].mean));
    return EXIT_OK;
}

static int measure(const MselCfg *cfg, MselRow *r, int sensor, char *err, size_t errlen)
{
    static Scenario s;         /* large; one report at a time */
    int rc = measure_structure(r, err, errlen);
    if (rc) return rc;
    scenario_default(&s);
    s.vehicle = r->vehicle;
    s.road.gq = cfg->gq;
    s.road.coherence = r->setup.coherence;
    if ((rc = check_roads(cfg, &s, r->setup, r->gap, err, errlen))) return rc;
    r->implausible = implausible(r, sensor);
    r->score = NAN;
    return r->implausible ? EXIT_OK : calibrate(cfg, &s, r, err, errlen);
}

int msel_run(const MselCfg *cfg, MselRow **rows, int *n, char *err, size_t errlen)
{
    const char *const *coherence = field_find(road_fields, "coherence")->choices;
    int total = (int)(COUNT(tires) * COUNT(inertias) * NCOHERENCE * COUNT(sensors)), k = 0, rc = EXIT_OK;
    MselRow *r = calloc((size_t)total, sizeof *r);
    if (msel_cfg_check(cfg, err, errlen)) {
        free(r);
        return EXIT_INPUT;
    }
    if (!r) {
        snprintf(err, errlen, "out of memory");
        return EXIT_SIM;
    }
    for (size_t t = 0; t < COUNT(tires); t++)
        for (size_t i = 0; i < COUNT(inertias); i++)
            for (int c = 0; c < NCOHERENCE; c++)
                for (size_t s = 0; s < COUNT(sensors) && rc == EXIT_OK; s++, k++) {
                    MselRow *row = &r[k];
                    row->tire = tires[t].name;
                    row->inertia = inertias[i].name;
                    row->coherence = coherence[c];
                    row->sensor = sensors[s].name;
                    candidate_vehicle(&row->vehicle, (int)t, (int)i);
                    val_setup_default(&row->setup);
                    row->setup.coherence = c;
                    row->setup.sensor[0] = sensors[s].x;
                    row->setup.sensor[1] = sensors[s].y;
                    rc = measure(cfg, row, (int)s, err, errlen);
                    if (cfg->progress)
                        fprintf(cfg->progress, "candidate %2d/%d  tire %s, inertia %s, %s, %s: %s\n", k + 1, total,
                                row->tire, row->inertia, row->coherence, row->sensor,
                                rc ? "failed" : row->implausible ? row->implausible : "calibrated");
                }
    if (rc) {
        free(r);
        return rc;
    }
    *rows = r;
    *n = total;
    return EXIT_OK;
}

void msel_fitted_vehicle(const MselRow *r, Params *p)
{
    *p = r->vehicle;
    p->k_susp_front *= r->scale[0].value;
    p->k_susp_rear *= r->scale[0].value;
    p->k_mount_front *= r->scale[1].value;
    p->k_mount_rear *= r->scale[1].value;
}

int msel_chosen(const MselRow *rows, int n)
{
    int best = -1;
    for (int k = 0; k < n; k++) {
        const MselRow *r = &rows[k];
        if (r->implausible || !r->calibrated || r->poor) continue;
        if (best < 0 || r->score > rows[best].score) best = k;
    }
    return best;
}
