/*
 * pid.h -- three-axis PID control of the cab (paper 3.2), and the fuzzy
 * gain-scheduled variant (paper 3.3).
 *
 * Per axis (heave, pitch, roll) the error is e = 0 - cab velocity and its
 * rate ec = 0 - cab acceleration (measured, not differentiated); the command
 * Kp e + Ki int(e) + Kd ec is a heave force or a pitch/roll moment, and the
 * three are allocated to the four mounts (alloc.h).  The integral is clamped
 * (anti-windup) and is not fed while the actuator clips the request.
 */
#ifndef CABLAB_PID_H
#define CABLAB_PID_H

#include <stddef.h>

#include "ctrl.h"
#include "fields.h"
#include "fuzzy.h"
#include "model.h"

typedef struct PidCfg {
    double kp[3];        /* N/(m/s), N m/(rad/s): heave, pitch, roll */
    double ki[3];        /* N/m, N m/rad */
    double kd[3];        /* N/(m/s^2), N m/(rad/s^2) */
    double beta[3];      /* allocation weights of the axis commands */
    double i_limit[3];   /* anti-windup clamp of the integral of e [m, rad] */
} PidCfg;

typedef struct FuzzyPidCfg {
    PidCfg pid;          /* the initial gains K0 */
    FuzzyCfg fuzzy;      /* the gain scheduler: K = K0 + dK(e, ec) */
} FuzzyPidCfg;

void pid_cfg_default(PidCfg *c);
void fuzzy_pid_cfg_default(FuzzyPidCfg *c);
extern const Field pid_fields[];
extern const Field fuzzy_pid_fields[];

/* The plain PID; NULL with a message on failure. */
Ctrl *pid_new(const PidCfg *c, const Model *m, char *err, size_t errlen);

/* The fuzzy PID: a PID whose gains the fuzzy system adjusts every step. */
Ctrl *fuzzy_pid_new(const FuzzyPidCfg *c, const Model *m, char *err, size_t errlen);

#endif
