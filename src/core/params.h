/*
 * params.h -- the truck's parameter set and the names of its coordinates.
 *
 * One plain struct holds every number the model uses; params_fields lists
 * them by the names a scenario's `vehicle = {...}` table and `--set
 * vehicle.NAME=...` use.  SI units throughout, except the fitted curves,
 * which keep the units of the paper's fits (see damper/tire in model.h).
 */
#ifndef CABLAB_PARAMS_H
#define CABLAB_PARAMS_H

#include "fields.h"

/* Generalised coordinates, in this order everywhere (state x = [q; qdot]). */
enum {
    Q_ZW1, Q_ZW2, Q_ZW3, Q_ZW4,   /* wheel heave: 1 FL, 2 FR, 3 RR, 4 RL */
    Q_ZF, Q_THF, Q_PHF,           /* frame heave, pitch (nose up +), roll (left up +) */
    Q_ZC, Q_THC, Q_PHC,           /* cab heave, pitch, roll */
    NQ
};
#define NX (2 * NQ)
#define NWHEEL 4
#define NMOUNT 4

/* A damper fit F = c1 v^3 + c2 v^2 + c3 v, v in mm/s, F in N, one polynomial
 * for compression and one for tension, both evaluated on |v|. */
typedef struct DamperFit {
    double comp[3];
    double tens[3];
} DamperFit;

/* The farthest a look-ahead sensor reads: the road is generated that far
 * ahead of the front axle (a 20 m lidar horizon is well beyond what a
 * cab controller's horizon of tenths of a second covers at highway speed). */
#define PARAMS_LOOKAHEAD_MAX 20.0

/* The paper prints the tire fit F = k1 x^2 + k2 x without units; F is in
 * N, x is read in one of these (docs/model.md, section 6). */
typedef enum { TIRE_FIT_MM, TIRE_FIT_CM } TireFitUnit;

/* The typical values the paper's gaps were first closed with (docs/model.md,
 * section 4): the starting point of a calibration and the springs of the
 * paper's literal reading (lua/vehicles/paper_literal.lua). */
#define PARAMS_GAP_SUSP_FRONT 300e3    /* N/m: a medium truck's front leaf spring */
#define PARAMS_GAP_SUSP_REAR 450e3     /* N/m: stiffer at the loaded rear axle */
#define PARAMS_GAP_MOUNT_FRONT 60e3    /* N/m: cab modes near 1-2.5 Hz */
#define PARAMS_GAP_MOUNT_REAR 40e3

/* The paper's Table 1 inertias [kg m^2], printed as x- and y-direction;
 * its equations pair the x values with pitch. */
#define PARAMS_PAPER_I_FRAME_X 813.0
#define PARAMS_PAPER_I_FRAME_Y 764.0
#define PARAMS_PAPER_I_CAB_X 346.0
#define PARAMS_PAPER_I_CAB_Y 2264.0

typedef struct Params {
    double d1, d2, d3, d4;           /* frame suspension points from frame CoM [m] */
    double b1, b2;                   /* frame-side cab mounts, x from frame CoM [m] */
    double a1, a2, a3, a4;           /* cab-side mounts from cab CoM [m] */
    double m_wheel_front, m_wheel_rear, m_frame, m_cab;          /* [kg] */
    double i_frame_pitch, i_frame_roll, i_cab_pitch, i_cab_roll; /* [kg m^2] */
    double k_susp_front, k_susp_rear;     /* frame suspension springs, per corner [N/m] */
    double k_mount_front, k_mount_rear;   /* cab mount springs, per corner [N/m] */
    DamperFit susp_front, susp_rear, mount_front, mount_rear;
    double tire_pressure_kpa;
    double tire_alpha[4];            /* k1 = a1 p + a2, k2 = a3 p + a4 (p in kPa) */
    int tire_fit_unit;               /* TireFitUnit: the length x of the fit is in */
    double s_max;                    /* cab mount travel before the bump stop [m] */
    double lookahead;                /* road look-ahead sensor: reads the road this far ahead
                                      * of the front axle [m]; 0 = the truck has none */
    double k_bumpstop;               /* bump stop stiffness [N/m] */
    double g;                        /* [m/s^2] */
} Params;

void params_default(Params *p);

/* Per metre, in the unit the tire fit's x is read in (1000 for mm). */
double params_tire_unit_per_m(const Params *p);

/* Cross-field checks that a per-field range cannot express; returns NULL or
 * a message naming the field. */
const char *params_check(const Params *p);

extern const Field params_fields[];

/* "cab heave", "frame pitch", "wheel 3 heave" ... */
const char *params_coord_name(int q);

#endif
