/*
 * validation.h -- what `cablab validate` and `cablab calibrate` share: the
 * band-passed RMS of a signal, the simulated one at a measuring point of
 * the cab over several road realisations, the accuracy of Eq. 26, the
 * measuring point's bounds and the record a calibrated vehicle set keeps.
 *
 * Both commands compare the same thing: the RMS of the vertical
 * acceleration at a point on the cab floor, band-passed 0.5-15 Hz (the
 * paper's filter), with a measured RMS.  Keeping the simulation in one
 * place makes a calibration reproduce exactly what validate then shows.
 *
 * Contract: errors come back as an exit status and a one-line message in
 * err.  val_simulate and val_simulate_speeds run the roads on their own
 * threads (each with its own Sim) and return when all are done; the first
 * failure in seed order is the one reported, whatever thread met it.
 * val_meta_fields fills its table's enum choices on each call: call it
 * before starting threads, as the commands do.
 */
#ifndef CABLAB_VALIDATION_H
#define CABLAB_VALIDATION_H

#include "filter.h"
#include "scenario.h"
#include "status.h"

#define BAND_LO_HZ 0.5      /* the paper's band of road-induced cab vibration */
#define BAND_HI_HZ 15.0
/* Left out of both RMS: the band-pass's slowest poles, at the 0.5 Hz edge,
 * decay with a time constant of about 0.45 s, so after 2 s their start-up
 * transient is down to about 1 %. */
#define SKIP_S 2.0
#define MIN_COUNTED_S 1.0   /* a signal must leave at least this much after SKIP_S */
#define KMH_PER_MS 3.6
/* Straightedge readings accepted: the smallest gives a positive IRI
 * (0.0606 / 0.9043 = 0.067 mm), the largest is a 10 cm hole, not a road. */
#define RULER_MM_MIN 0.07
#define RULER_MM_MAX 100.0
/* Road realisations averaged: enough to see the spread, few enough that a
 * mistyped count does not run for an hour. */
#define VAL_MAX_SEEDS 64

/* The cab floor a measuring point must lie on, from the cab's centre of
 * mass: a cab-over medium truck's cab is about 2 m long and 2.3 m wide, its
 * centre of mass near the middle of the floor (docs/validate.md). */
#define CAB_FLOOR_HALF_LENGTH_M 1.0
#define CAB_FLOOR_HALF_WIDTH_M 1.15
/* The driver's seat floor, where the paper's accelerometer sat: 0.5 m left
 * of the centre line (a left-hand-drive truck; half the mount track) and
 * 0.5 m behind the cab's centre of mass (the seats stand behind the engine
 * tunnel; the front wall and dashboard are ahead).  An assumption: the
 * paper gives no dimensions (docs/validate.md). */
#define VAL_SEAT_FLOOR_X_M (-0.5)
#define VAL_SEAT_FLOOR_Y_M 0.5

/* The RMS of a signal after the validation band-pass, streamed: no buffer,
 * whatever the length.  Samples within SKIP_S of the start only run the
 * filter. */
typedef struct BandRms {
    Filter f;
    long skip, seen, counted;
    double sq;
} BandRms;

/* 0, or -1 when fs cannot carry the band (it needs above 2 BAND_HI_HZ). */
int band_rms_init(BandRms *b, double fs);
void band_rms_add(BandRms *b, double x);
double band_rms(const BandRms *b);

/* How a simulated RMS is made, beyond the scenario (speed, roughness,
 * coherence, vehicle, duration, first seed): where the sensor sits and how
 * many roads (seeds seed, seed + 1, ...) are averaged.  A calibrated
 * vehicle set records these as its calibration table (val_meta_fields),
 * so that validating with the set measures what the fit measured. */
typedef struct ValSetup {
    double sensor[2];          /* x forward, y left from the cab's CoM [m] */
    int coherence;             /* RoadCoherence */
    int seeds, seed;
    double duration;           /* simulated time per road [s] */
} ValSetup;

/* The fields of that record: sensor = {x, y}, coherence, seeds, seed,
 * duration. */
const Field *val_meta_fields(void);

/* Sensor 0,0, pade, 1 seed from seed 1, 60 s. */
void val_setup_default(ValSetup *v);

/* Parses "X,Y" [m]; 0, or -1 with a message naming the flag when it is not
 * two numbers or lies off the cab floor. */
int val_parse_sensor(const char *flag, const char *text, double sensor[2], char *err, size_t errlen);

/* The simulated RMS over the seeds: their mean, sample standard deviation
 * (0 for one seed), smallest and largest; and how much of the unfiltered
 * signal lies above the band (wheel hop, a stiff frame mode), which the
 * band-pass then leaves out. */
typedef struct ValRms {
    int n;
    double mean, sd, min, max;
    double hi_share;    /* mean over the roads of the share of the raw signal's variance above BAND_HI_HZ */
} ValRms;

/* Runs the passive truck of scn (its road speed, roughness and vehicle;
 * duration, seed and coherence from v) once per seed and band-passes the
 * vertical acceleration at v->sensor: z_c'' + x th_c'' + y ph_c'' (pitch
 * nose-up and roll left-up positive, so a point ahead and to the left rises
 * with both).  Returns an exit status with a message. */
int val_simulate(const Scenario *scn, const ValSetup *v, ValRms *out, char *err, size_t errlen);

/* The same at n speeds [m/s] instead of the scenario's (out[i] for
 * speeds[i]), all roads of all speeds sharing the threads. */
#define VAL_MAX_SPEEDS 16
int val_simulate_speeds(const Scenario *scn, const ValSetup *v, const double *speeds, int n, ValRms *out,
                        char *err, size_t errlen);

/* Eq. 26: (1 - |M - S| / M) x 100 %; NAN when M is 0. */
double val_accuracy_pct(double measured, double simulated);

/* Applies "path=value" to the scenario, a bad value reported against the
 * flag, without the scenario path the user never typed.  0 or -1. */
int val_set(Scenario *scn, const char *flag, const char *path, const char *value, char *err, size_t errlen);
int val_set_num(Scenario *scn, const char *flag, const char *path, double v, char *err, size_t errlen);

/* The options validate and calibrate share, as given (NULL when absent).
 * They are applied over the defaults and over the calibration record of
 * the vehicle set, whatever their order on the command line. */
typedef struct ValOptions {
    const char *vehicle, *sensor, *coherence, *seeds, *seed, *duration;
    int nrough;               /* --gq and --ruler-mm seen */
    double gq;                /* G_q(n0) of the last of them [m^3] */
} ValOptions;

/* Their help lines, for the commands' usage texts. */
#define VAL_OPTIONS_HELP \
    "  --gq G           road roughness G_q(n0) in m^3, e.g. 20e-6\n" \
    "  --ruler-mm D     roughness from a 3 m straightedge reading D in mm\n" \
    "                   (IRI = 0.9043 D - 0.0606, G_q(n0) = (IRI / 0.6)^2 1e-6 m^3)\n" \
    "  --sensor X,Y     where the sensor sat, m from the cab's centre of mass,\n" \
    "                   x forward, y left (default -0.5,0.5, the driver's seat\n" \
    "                   floor): the simulated signal is z'' + X pitch'' + Y roll''\n" \
    "  --coherence C    right track from the left: independent (default), pade,\n" \
    "                   wavelength\n" \
    "  --vehicle V      a vehicle set: a name (lua/vehicles/V.lua, e.g.\n" \
    "                   validated, paper_literal) or a .lua file; a calibrated set also\n" \
    "                   gives the sensor, coherence, seeds and duration it was\n" \
    "                   fitted with, unless these flags say otherwise\n" \
    "  --seeds N        average over N roads, seeds S .. S+N-1 (default 1)\n" \
    "  --seed S         the first simulated road's random stream (default 1)\n"

/* Sets the roughness, the vehicle and *v from the options (on top of
 * defaults in scn and v).  Returns an exit status with a message. */
int val_options_apply(const ValOptions *o, Scenario *scn, ValSetup *v, char *err, size_t errlen);

/* Loads the vehicle set `name` (a name or a .lua file) into *p and, when it
 * holds one, its calibration record into *v.  Returns an exit status with a
 * message. */
int val_load_vehicle(const char *name, Params *p, ValSetup *v, char *err, size_t errlen);

#endif
