/*
 * road.h -- the road under the four wheels: ISO 8608 random profiles and bumps.
 *
 * The random profile is the paper's filtered white noise (first-order, cut-on
 * at n_min) followed by a second-order low-pass at n_max that stands in for
 * the tire's enveloping of short wavelengths.  The whole chain -- left track,
 * optional independent track, coherence filter -- is one continuous linear
 * system in distance driven by spatial white noise, sampled exactly (matrix
 * exponential and the discrete noise covariance, Van Loan's method) on a
 * fixed 1 cm grid, started from its stationary distribution, and read
 * between grid points by cubic Hermite interpolation of heights and slopes.
 * So the profile q(x) is a function of distance alone: one seed gives the
 * same road at any dt and any speed (runs at dt 1 ms and 0.5 ms, or at 5 and
 * 10 m/s, can be compared without sampling noise), the PSD is right, there
 * is no start-up transient, and a live change of speed only changes how fast
 * the same road goes by, its height and slope continuous.
 *
 * Wheels: 1 FL, 2 FR, 3 RR, 4 RL.  Wheel 1 runs on the generated left track,
 * wheel 2 on the right track made from it by the chosen coherence:
 *   pade         q2 = (1 - tau s)/(1 + tau s) q1, tau = B/(2u): the paper's
 *                first-order Pade form of the delay e^(-sB/u).  An all-pass,
 *                so q2 has q1's PSD; fully coherent in magnitude, the phase
 *                turns with frequency.
 *   independent  q2 is a second profile with the same PSD, drawn from its
 *                own random stream.
 *   wavelength   q2 = L(s) q1 + H(s) q_ind, L = 1/(1 + tau s),
 *                H = tau s/(1 + tau s), tau = B/u.  |L|^2 + |H|^2 = 1, so the
 *                PSD is kept, while the coherence |L|^2 = 1/(1 + (2 pi n B)^2)
 *                is 1 at long wavelengths and falls below 1/2 for wavelengths
 *                shorter than 2 pi B.
 * The left track and its random stream are the same in all three modes, so
 * for one seed only the right track changes with the coherence option.
 * Rear wheels 4 and 3 meet what wheels 1 and 2 met L metres earlier: the front
 * profile is kept by distance, so the rear stays right through speed changes,
 * and it is pre-filled so the rear wheels see real road from t = 0.
 *
 * Bumps are raised cosines h/2 (1 - cos(2 pi x/l)), 0 <= x <= l, added on top
 * of the profile; a bump "reached" at time T starts under the front wheels at
 * T, peaks l/(2u) later, and the rear wheels meet it L metres after.
 */
#ifndef CABLAB_ROAD_H
#define CABLAB_ROAD_H

#include <stddef.h>

#include "fields.h"
#include "params.h"

/* The kinds that come with cablab, the first rows of the kind table. */
enum { ROAD_ISO8608, ROAD_BUMP };
typedef enum { ROAD_COH_PADE, ROAD_COH_INDEPENDENT, ROAD_COH_WAVELENGTH } RoadCoherence;
typedef enum { ROAD_SIDE_BOTH, ROAD_SIDE_LEFT, ROAD_SIDE_RIGHT } RoadSide;

#define ROAD_NCLASS 8          /* ISO 8608 classes A..H */

typedef struct RoadCfg {
    int kind;                  /* the row of the kind table (road_kind_at): "iso8608", "bump", ... */
    int cls;                   /* ISO class, 0..7 = A..H */
    double gq;                 /* G_q(n0) [m^3]; 0 = take it from the class */
    double speed;              /* vehicle speed u [m/s], > 0 */
    int seed;                  /* random stream; same seed, same road */
    int coherence;             /* RoadCoherence of the right track to the left */
    double n0, n_min, n_max;   /* reference, low cut-on, high cut-off [cycles/m] */
    double height, length;     /* bump: height h [m] (negative: a pothole), length l [m] */
    int side;                  /* RoadSide the bump is on */
    double bump_at;            /* s until the front wheels reach the bump */
    double wheelbase, track;   /* L = d1 + d2, B = d3 + d4 [m], and how far ahead the */
    double lookahead;          /* look-ahead sensor reads: road_new takes them from the
                                * vehicle it lays the road out for (their one owner);
                                * not settings, a caller's are ignored */
} RoadCfg;

typedef struct Road Road;

/* A kind of road: one row of the kind table, which the "kind" field's
 * names, the run's header and JSON, and the TUI all read, so a new kind is
 * a row and its functions (here or registered by a caller), nothing more.
 * A kind reads the road fields it names in `fields`; all kinds have speed. */
typedef struct RoadKind {
    const char *name;              /* road.kind in a scenario: "iso8608" */
    const char *const *fields;     /* the road fields it reads besides speed, NULL-terminated */
    /* 1: the ISO 8608 random profile of road.class / road.gq_n0 lies under
     * it (seed, coherence, n0, n_min, n_max); 0: that profile is flat
     * (G_q 0, until a live change raises it). */
    int random;
    /* Lays what the kind adds once when the road starts (the bump of a
     * bump road); 0, or -1 when out of memory.  NULL: nothing. */
    int (*lay)(Road *r, const RoadCfg *c);
    /* The height the kind adds at distance x [m] of track 0 (left) or 1
     * (right), on top of the profile and the bumps.  NULL: none. */
    double (*height)(const RoadCfg *c, double x, int track);
    /* What the road is, in a few words with its figures, for a run's
     * header: "ISO 8608 class A, G_q(n0) 1.6e-05 m^3, 10.0 m/s, seed 1". */
    void (*describe)(const RoadCfg *c, char *buf, size_t len);
} RoadKind;

/* Room in the kind table. */
#define ROAD_MAX_KINDS 8

/* Adds kind k (kept, not copied; it must outlive the program's roads) as
 * the next row, its name a new choice of road.kind.  Returns its index, or
 * -1 when the table is full or the name is taken.  Its fields must be
 * road_fields' names (asserted).  Threads: the table is
 * shared by every road, so call it before any thread reads a scenario
 * (cablab's own kinds need no call). */
int road_kind_register(const RoadKind *k);

/* Row i of the kind table, NULL beyond its end; the kind of c. */
const RoadKind *road_kind_at(int i);
const RoadKind *road_kind_of(const RoadCfg *c);

/* c described by its kind (RoadKind.describe) into buf; returns buf. */
const char *road_describe(const RoadCfg *c, char *buf, size_t len);

/* The ISO 8608 class that sets c's G_q(n0) -- road.class of a random road
 * without road.gq_n0 -- or -1 when none does. */
int road_cfg_class(const RoadCfg *c);

/* Rows "kind", "class", "gq_n0", "speed", "seed", "coherence", "n0", "n_min",
 * "n_max", "height", "length", "side", "bump_at". */
extern const Field road_fields[];

/* Class A, 10 m/s, seed 1, pade, n0 0.1, n_min 0.011, n_max 2.83, bump 0.05 m
 * by 1 m on both sides at 1 s. */
void road_cfg_default(RoadCfg *c);

/* Effective G_q(n0) [m^3]: gq if set, else the class's; 0 for a kind
 * without the random profile (a bump road). */
double road_cfg_gq(const RoadCfg *c);

/* Geometric mean G_q(n0) of ISO class cls (0 = A: 16e-6 ... 7 = H:
 * 262144e-6 m^3); NAN outside 0..7. */
double road_class_gq(int cls);

/* The ISO 8608 class whose band holds G_q(n0) = gq: each class spans a
 * factor of 2 either side of its geometric mean (A: 8e-6 .. 32e-6 m^3).
 * -1 for gq <= 0 or beyond class H. */
int road_class_of_gq(double gq);

/* Three-metre straightedge: maximum gap d [mm] to IRI [m/km] (paper Eq. 24),
 * and to G_q(n0) = (IRI/0.6)^2 1e-6 m^3 (Eq. 25; 3 mm gives about 20e-6). */
double road_iri_from_straightedge(double d_mm);
double road_gq_from_straightedge(double d_mm);

/* A road read every dt seconds, at t = 0 with the front axle at x = 0,
 * laid out for the axles and tracks of vehicle (d1 + d2, d3 + d4).
 * Returns NULL with a message naming the field in err on a bad
 * configuration (also when dt is not positive and finite, or moves the
 * axle more than 1 m per step -- the road is a function of distance and
 * takes any finer step; whether dt resolves the truck is the model's check)
 * or when out of memory. */
Road *road_new(const RoadCfg *c, const Params *vehicle, double dt, char *err, size_t errlen);
void road_free(Road *r);

/* Heights under the four wheels now [m]: q[0] FL, q[1] FR, q[2] RR, q[3] RL. */
void road_heights(const Road *r, double q[4]);
/* Heights the vehicle's look-ahead sensor reads now, its lookahead ahead of
 * the front axle, bumps included [m]: q[0] left track, q[1] right.  The
 * same profile the front wheels meet lookahead / speed later. */
void road_heights_ahead(const Road *r, double q[2]);
/* Moves on by one dt. */
void road_advance(Road *r);
double road_time(const Road *r);
/* Distance travelled by the front axle [m]. */
double road_position(const Road *r);
double road_speed(const Road *r);
/* G_q(n0) now [m^3] (0 on a flat bump road until road_set_gq). */
double road_gq(const Road *r);

/* Live changes (TUI); the profile continues, nothing restarts.  A new speed
 * changes only how fast the same road goes by.  A new roughness
 * scales the noise driving the profile, so the profile's level moves to the
 * new one over the profile's correlation length (about 1/(2 pi n_min), 15 m)
 * instead of jumping under the tires.  Both return 0, or -1 (nothing
 * changed) for a value road_new would refuse. */
int road_set_speed(Road *r, double u);
int road_set_gq(Road *r, double gq);

/* Adds a bump (RoadSide side) that the front wheels reach delay_s from now,
 * on top of whatever road.  Returns 0, or -1 on a bad value (length <= 0,
 * non-finite height, delay_s < 0) or when out of memory. */
int road_add_bump(Road *r, double height, double length, int side, double delay_s);

#endif
