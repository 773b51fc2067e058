/*
 * validation.c -- the simulated side of a validation, shared by `cablab
 * validate` and `cablab calibrate` (validation.h says why it is one place).
 *
 * The roads of one estimate are independent runs of the passive truck, so
 * they are spread over VAL_THREADS threads; each run is the same whatever
 * thread takes it (its road comes from its seed alone), so the result does
 * not depend on the thread count.  A vehicle set (--vehicle) is a script:
 * it is loaded in a contained process (run_guarded), and what comes back
 * is checked field by field as any untrusted input, so the threads and the
 * simulations stay in this process.
 */
#include "validation.h"

#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "run.h"
#include "sandbox.h"
#include "script.h"
#include "sim.h"
#include "status.h"

/* This machine's cores; more threads than roads are not started. */
#define VAL_THREADS 2
#define MSG_LEN 512

int band_rms_init(BandRms *b, double fs)
{
    memset(b, 0, sizeof *b);
    b->skip = (long)ceil(SKIP_S * fs);
    return filter_butter_bandpass(&b->f, BAND_LO_HZ, BAND_HI_HZ, fs);
}

void band_rms_add(BandRms *b, double x)
{
    double y = filter_run(&b->f, x);
    if (b->seen++ < b->skip) return;
    b->sq += y * y;
    b->counted++;
}

double band_rms(const BandRms *b) { return b->counted ? sqrt(b->sq / (double)b->counted) : 0; }

void val_setup_default(ValSetup *v)
{
    /* the sensor where the paper's sat, the road the road test chose */
    *v = (ValSetup){ .sensor = {VAL_SEAT_FLOOR_X_M, VAL_SEAT_FLOOR_Y_M}, .coherence = ROAD_COH_INDEPENDENT,
                     .seeds = 1, .seed = 1,
                     /* twice the paper's 30 s records: the simulated RMS of
                      * one road then scatters by a few percent, not ten */
                     .duration = 60 };
}

/* The coherence names are the road's own (road_fields), so the row's
 * choices are set on first use. */
static Field meta_fields[] = {
    { "sensor", FIELD_VEC, offsetof(ValSetup, sensor), 2, -CAB_FLOOR_HALF_WIDTH_M, CAB_FLOOR_HALF_WIDTH_M, NULL, "m",
      "measuring point x forward, y left from the cab's centre of mass" },
    { "coherence", FIELD_ENUM, offsetof(ValSetup, coherence), 1, 0, 0, NULL, "", "right track from the left" },
    { "seeds", FIELD_INT, offsetof(ValSetup, seeds), 1, 1, VAL_MAX_SEEDS, NULL, "", "road realisations averaged" },
    { "seed", FIELD_INT, offsetof(ValSetup, seed), 1, 0, 2147483647, NULL, "", "first road seed" },
    { "duration", FIELD_NUM, offsetof(ValSetup, duration), 1, SKIP_S + MIN_COUNTED_S, 86400, NULL, "s",
      "simulated time per road" },
    { 0 }
};

const Field *val_meta_fields(void)
{
    meta_fields[1].choices = field_find(road_fields, "coherence")->choices;
    return meta_fields;
}

int val_parse_sensor(const char *flag, const char *text, double sensor[2], char *err, size_t errlen)
{
    char *end;
    sensor[0] = strtod(text, &end);
    if (end == text || *end != ',') goto bad;
    const char *y = end + 1;
    sensor[1] = strtod(y, &end);
    if (end == y || *end || !isfinite(sensor[0]) || !isfinite(sensor[1])) goto bad;
    if (fabs(sensor[0]) > CAB_FLOOR_HALF_LENGTH_M || fabs(sensor[1]) > CAB_FLOOR_HALF_WIDTH_M) {
        snprintf(err, errlen, "%s: %g,%g m lies outside the cab: its floor spans x within +-%g m and y within "
                 "+-%g m of the cab's centre of mass", flag, sensor[0], sensor[1], CAB_FLOOR_HALF_LENGTH_M,
                 CAB_FLOOR_HALF_WIDTH_M);
        return -1;
    }
    return 0;
bad:
    snprintf(err, errlen, "%s: \"%s\" is not X,Y (two numbers in m, x forward and y left of the cab's centre of "
             "mass)", flag, text);
    return -1;
}

/* What one road gives: the band-passed RMS, and the share of the raw
 * signal's variance above the band. */
typedef struct RoadRms {
    double band, hi_share;
} RoadRms;

typedef struct Job {
    const Scenario *scn;
    const ValSetup *v;
    const double *speeds;      /* [m/s] */
    int njobs;                 /* speeds x seeds */
    RoadRms *rms;              /* one per job, speed-major */
    atomic_int next;
    /* the first failure, by seed order, so the message does not depend on
     * which thread got there first */
    pthread_mutex_t lock;
    int failed_seed, status;  /* failed_seed: the job */
    char err[MSG_LEN];
} Job;

typedef struct Probe {
    BandRms b;
    Filter hp;                 /* above the band: 4th-order high-pass at BAND_HI_HZ */
    double x, y;
    long seen;                 /* samples so far; those within SKIP_S only run the filters */
    double raw_sq, hi_sq;
} Probe;

/* The vertical acceleration of the measuring point: a point at (x, y) sits
 * at z + x th + y ph (small angles), and so does its acceleration. */
static int probe(void *ud, Sim *sim)
{
    Probe *p = ud;
    const double *a = sim_lane(sim, 0)->xdot + NQ;
    double v = a[Q_ZC] + p->x * a[Q_THC] + p->y * a[Q_PHC], h = filter_run(&p->hp, v);
    band_rms_add(&p->b, v);
    if (p->seen++ >= p->b.skip) {
        p->raw_sq += v * v;
        p->hi_sq += h * h;
    }
    return 0;
}

static int run_one(const Job *j, int job, RoadRms *rms, char *err, size_t errlen)
{
    Scenario s = *j->scn;
    int i = job % j->v->seeds;
    s.road.speed = j->speeds[job / j->v->seeds];
    Probe p = { .x = j->v->sensor[0], .y = j->v->sensor[1] };
    int rc = EXIT_INPUT;
    s.ncontrollers = 0;        /* the passive truck alone: the test truck had no controller */
    s.duration = j->v->duration;
    s.road.coherence = j->v->coherence;
    s.road.seed = j->v->seed + i;
    if (band_rms_init(&p.b, 1 / s.dt) || filter_butter_highpass4(&p.hp, BAND_HI_HZ, 1 / s.dt)) {
        snprintf(err, errlen, "dt: %g s is too coarse for the %g Hz band edge", s.dt, BAND_HI_HZ);
        return EXIT_INPUT;
    }
    Sim *sim = sim_build(&s, NULL, NULL, &rc, err, errlen);
    if (!sim) return rc;
    rc = EXIT_OK;
    if (sim_run(sim, probe, &p)) {
        snprintf(err, errlen, "road seed %d: %s", s.road.seed, sim_error(sim));
        rc = EXIT_SIM;
    }
    rms->band = band_rms(&p.b);
    rms->hi_share = p.raw_sq > 0 ? p.hi_sq / p.raw_sq : 0;
    sim_free(sim);
    return rc;
}

static void *worker(void *ud)
{
    Job *j = ud;
    char err[MSG_LEN];
    for (int i; (i = atomic_fetch_add(&j->next, 1)) < j->njobs;) {
        int rc = run_one(j, i, &j->rms[i], err, sizeof err);
        if (rc == EXIT_OK) continue;
        pthread_mutex_lock(&j->lock);
        if (j->failed_seed < 0 || i < j->failed_seed) {
            j->failed_seed = i;
            j->status = rc;
            snprintf(j->err, sizeof j->err, "%s", err);
        }
        pthread_mutex_unlock(&j->lock);
    }
    return NULL;
}

int val_simulate_speeds(const Scenario *scn, const ValSetup *v, const double *speeds, int n, ValRms *out,
                        char *err, size_t errlen)
{
    RoadRms rms[VAL_MAX_SPEEDS * VAL_MAX_SEEDS];
    pthread_t th[VAL_THREADS];
    Job j = { .scn = scn, .v = v, .speeds = speeds, .njobs = n * v->seeds, .rms = rms, .failed_seed = -1,
              .status = EXIT_OK };
    int nth = j.njobs < VAL_THREADS ? j.njobs : VAL_THREADS, started = 0;

    if (v->seeds < 1 || v->seeds > VAL_MAX_SEEDS || n < 1 || n > VAL_MAX_SPEEDS) {
        snprintf(err, errlen, "%d speeds of %d roads: at most %d of %d", n, v->seeds, VAL_MAX_SPEEDS, VAL_MAX_SEEDS);
        return EXIT_INPUT;
    }
    atomic_init(&j.next, 0);
    pthread_mutex_init(&j.lock, NULL);
    /* the calling thread is one of the workers */
    for (int t = 1; t < nth; t++)
        if (pthread_create(&th[t], NULL, worker, &j) == 0) started = t;
        else break;
    worker(&j);
    for (int t = 1; t <= started; t++) pthread_join(th[t], NULL);
    pthread_mutex_destroy(&j.lock);
    if (j.status != EXIT_OK) {
        snprintf(err, errlen, "%s", j.err);
        return j.status;
    }
    for (int k = 0; k < n; k++) {
        const RoadRms *x = rms + k * v->seeds;
        ValRms r = { .n = v->seeds, .min = INFINITY, .max = -INFINITY };
        for (int i = 0; i < r.n; i++) {
            r.mean += x[i].band / r.n;
            r.hi_share += x[i].hi_share / r.n;
            r.min = fmin(r.min, x[i].band);
            r.max = fmax(r.max, x[i].band);
        }
        for (int i = 0; i < r.n && r.n > 1; i++) r.sd += (x[i].band - r.mean) * (x[i].band - r.mean) / (r.n - 1);
        r.sd = sqrt(r.sd);
        out[k] = r;
    }
    return EXIT_OK;
}

int val_simulate(const Scenario *scn, const ValSetup *v, ValRms *out, char *err, size_t errlen)
{
    return val_simulate_speeds(scn, v, &scn->road.speed, 1, out, err, errlen);
}

double val_accuracy_pct(double measured, double simulated)
{
    return measured > 0 ? (1 - fabs(measured - simulated) / measured) * 100 : NAN;
}

/* A vehicle set's load, as its contained process sees it. */
typedef struct VehicleLoad {
    const char *name;
    Params p;            /* the set is read over these */
    ValSetup v;
} VehicleLoad;

/* What the process hands back: untrusted bytes, each field checked again
 * by its setter before anything uses them (copy_checked). */
typedef struct VehicleReply {
    Params p;
    ValSetup v;
    char msg[MSG_LEN];
} VehicleReply;

static int vehicle_body(void *ud, void *reply)
{
    const VehicleLoad *l = ud;
    VehicleReply *r = reply;
    ScriptOpts o;
    script_opts_default(&o);
    Script *s = script_new(&o, r->msg, sizeof r->msg);
    if (!s) return EXIT_SCRIPT;
    r->p = l->p;
    r->v = l->v;
    int rc = script_load_vehicle(s, l->name, &r->p, val_meta_fields(), &r->v, r->msg, sizeof r->msg);
    script_free(s);
    return rc;
}

/* Every field of table from src into dst through its setter, so that
 * each holds a value its range and kind allow (the kinds these records
 * have: numbers, vectors, choices; any other fails).  0, or -1 with a
 * message. */
static int copy_checked(const Field *table, void *dst, const void *src, char *err, size_t errlen)
{
    for (const Field *f = table; f->name; f++) {
        const char *at = (const char *)src + f->offset;
        int rc, n = 0, i;
        switch (f->kind) {
        case FIELD_VEC:
            rc = field_set_vec(f, dst, (const double *)(const void *)at, f->n, "", err, errlen);
            break;
        case FIELD_ENUM:
            memcpy(&i, at, sizeof i);
            while (f->choices[n]) n++;
            rc = i >= 0 && i < n ? field_set_text(f, dst, f->choices[i], "", err, errlen)
                                 : (snprintf(err, errlen, "%s: choice %d of %d", f->name, i, n), -1);
            break;
        default:
            rc = field_set_num(f, dst, field_get_num(f, src), "", err, errlen);
        }
        if (rc) return -1;
    }
    return 0;
}

int val_load_vehicle(const char *name, Params *p, ValSetup *v, char *err, size_t errlen)
{
    VehicleLoad l = { name, *p, *v };
    VehicleReply r;
    ScriptOpts o;
    char msg[MSG_LEN], esc[MSG_LEN];
    script_opts_default(&o);
    /* a vehicle set is a script: its load runs contained (run.h) */
    int rc = run_guarded(&o, vehicle_body, &l, &r, sizeof r, msg, sizeof msg);
    if (rc) {
        r.msg[sizeof r.msg - 1] = '\0';
        sandbox_escape_text(esc, sizeof esc, *msg ? msg : r.msg);
        snprintf(err, errlen, "--vehicle: %s", esc);
        return rc;
    }
    Params q = *p;
    ValSetup tmp = *v;
    const char *bad = NULL;
    if (copy_checked(params_fields, &q, &r.p, msg, sizeof msg) ||
        copy_checked(val_meta_fields(), &tmp, &r.v, msg, sizeof msg) || (bad = params_check(&q))) {
        snprintf(err, errlen, "--vehicle %s: its load handed back %s", name, bad ? bad : msg);
        return EXIT_SCRIPT;
    }
    if (fabs(tmp.sensor[0]) > CAB_FLOOR_HALF_LENGTH_M) {
        snprintf(err, errlen, "--vehicle %s: %s.sensor x = %g m lies outside the cab (+-%g m)", name,
                 VEHICLE_SET_META, tmp.sensor[0], CAB_FLOOR_HALF_LENGTH_M);
        return EXIT_INPUT;
    }
    *p = q;
    *v = tmp;
    return EXIT_OK;
}

int val_set(Scenario *scn, const char *flag, const char *path, const char *value, char *err, size_t errlen)
{
    char assignment[300], msg[320];
    snprintf(assignment, sizeof assignment, "%s=%s", path, value);
    if (scenario_set_text(scn, assignment, msg, sizeof msg) == 0) return 0;
    const char *colon = strstr(msg, ": ");
    snprintf(err, errlen, "%s: %s", flag, colon ? colon + 2 : msg);
    return -1;
}

int val_set_num(Scenario *scn, const char *flag, const char *path, double v, char *err, size_t errlen)
{
    char text[32];
    snprintf(text, sizeof text, "%.17g", v);
    return val_set(scn, flag, path, text, err, errlen);
}

/* An integer or number option through the record's own field, so that its
 * range is the one a vehicle set is checked against. */
static int meta_option(ValSetup *v, const char *flag, const char *name, const char *value, char *err, size_t errlen)
{
    char msg[320];
    if (!value) return 0;
    if (field_set_text(field_find(val_meta_fields(), name), v, value, "", msg, sizeof msg) == 0) return 0;
    const char *colon = strstr(msg, ": ");
    snprintf(err, errlen, "%s: %s", flag, colon ? colon + 2 : msg);
    return -1;
}

int val_options_apply(const ValOptions *o, Scenario *scn, ValSetup *v, char *err, size_t errlen)
{
    if (o->nrough != 1) {
        snprintf(err, errlen, "give the road roughness once: --gq G or --ruler-mm D");
        return EXIT_INPUT;
    }
    if (val_set_num(scn, "--gq", "road.gq_n0", o->gq, err, errlen)) return EXIT_INPUT;
    if (o->vehicle) {
        int rc = val_load_vehicle(o->vehicle, &scn->vehicle, v, err, errlen);
        if (rc) return rc;
    }
    if (o->sensor && val_parse_sensor("--sensor", o->sensor, v->sensor, err, errlen)) return EXIT_INPUT;
    if (meta_option(v, "--coherence", "coherence", o->coherence, err, errlen) ||
        meta_option(v, "--seeds", "seeds", o->seeds, err, errlen) ||
        meta_option(v, "--seed", "seed", o->seed, err, errlen) ||
        meta_option(v, "--duration", "duration", o->duration, err, errlen))
        return EXIT_INPUT;
    scn->road.coherence = v->coherence;
    return EXIT_OK;
}
