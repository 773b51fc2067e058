/*
 * mpc.h -- model predictive control of the four cab mounts (paper 3.4).
 *
 * Every ts seconds the controller predicts N steps of the linearised truck
 * (zero-order hold), and chooses the mount forces (a move a step, or held
 * over blocks of steps: mpc.moves, mpc_block.h) that minimise the cab
 * accelerations and velocities plus an input weight, with the infinite-
 * horizon Riccati cost as terminal weight, subject to the semi-active band
 * at every step of the horizon (exact at the first step; at the later ones
 * taken at the mount velocity the last plan predicts), a softened
 * mount-travel limit (and, if asked, tire-load limit), and in active mode
 * the force limit.  The condensed
 * dense QP is solved by qp.h, warm started, with an iteration cap: a
 * capped solve's first move still lies in the band and is used; a failed
 * one leaves the mounts passive for that sample.
 *
 * The prediction is the truck linearised about static equilibrium
 * (model = "lti") or, by default, the linear time-varying model of
 * mpc_ltv.h along the last plan (model = "ltv"): the plan's state
 * trajectory is predicted with the real dampers and tires, and the QP's
 * sensitivities are the linearisation's (docs/controllers.md).  Re-solving
 * faster than ts, the re-solves of one model step share that
 * linearisation while it moves little (relinearise).
 *
 * With q_iso the cost also weights the cab accelerations through the ISO
 * 2631-1 filters the results report (Wk heave, We pitch and roll), whose
 * states are run on the measured accelerations and join the model, the
 * terminal cost included: the MPC then lowers what a driver feels.
 *
 * Between samples the chosen force is held as the linear model sees it:
 * the damper's own nonlinear curve is compensated so that the total force
 * follows c v + u with the model's linear damper c.  A first move at an
 * edge of the band is asked for beyond that edge (edge_request), so that
 * the damper, which clips into its band at every instant, holds the edge
 * while the mount's velocity moves it within the step.
 */
#ifndef CABLAB_MPC_H
#define CABLAB_MPC_H

#include <stddef.h>

#include "actuator.h"
#include "ctrl.h"
#include "fields.h"
#include "model.h"

typedef struct MpcCfg {
    int horizon;            /* N steps */
    int moves;              /* most free moves per mount over the horizon (mpc_block.h); 0, or horizon
                             * and more: one a step */
    double ts;              /* sample time of the prediction model [s] */
    double resolve;         /* re-solve period [s], a multiple of dt; 0 = ts */
    double q_acc[3];        /* weights on cab heave, pitch, roll acceleration */
    double q_vel[3];        /* weights on cab heave, pitch, roll velocity */
    double q_iso[3];        /* weights on ISO 2631-1 weighted cab heave (Wk), pitch and roll (We)
                             * acceleration: the filters' states join the model */
    double q_travel;        /* weight on each mount's travel [1/mm^2]: keeps an active cab from drifting */
    double r;               /* weight on each mount force [1/kN^2] */
    int terminal;           /* Riccati terminal cost */
    int band_horizon;       /* semi-active band over the whole horizon (else first step only) */
    int edge_request;       /* a first move at a band edge is asked for beyond it, so that the
                             * damper's own clipping holds the edge as the band moves in the step */
    int preview;            /* rear wheels meet what the front wheels met L/u earlier */
    int front_preview;      /* front wheels previewed from the look-ahead sensor, vehicle.lookahead
                             * ahead (no paper controller had one: reported apart) */
    int tire_rows;          /* soft tire-load limit: off by default, the stiff tire turns
                             * mm of road forecast error into kN of predicted load */
    double rho_travel;      /* penalty per mm of travel beyond the limit */
    double rho_tire;        /* penalty per kN of dynamic tire load beyond the static load */
    int max_iter;           /* QP active-set changes before giving up */
    int model;              /* MPC_MODEL_LTI or MPC_MODEL_LTV (mpc_ltv.h) */
    int relinearise;        /* re-solves that share one linearisation of the LTV plan (its
                             * defects and the band's predicted velocities), at most ts / resolve;
                             * 0: ts / resolve, once a model step, but at most 4 ms of re-solves
                             * (RELIN_MAX_S); 1: every re-solve (the old path) */
    int fast;               /* the same arithmetic, reorganised: products four rows at a time,
                             * zero columns left out (the same bits; off: the old loops, which
                             * cablab bench measures against); on by default where the build
                             * has AVX (MPC_GEMV_NATIVE) */
} MpcCfg;

/* The prediction model: one linearisation about static equilibrium, or the
 * linear time-varying model along the last plan with the real dampers. */
enum { MPC_MODEL_LTI = 0, MPC_MODEL_LTV = 1 };

/* Solve figures in wall time.  solves and the times are the warm-started
 * solves; cold ones (first of a run, after a fallback) apart.  A step is
 * everything a sample costs: prediction along the plan, offsets, bounds and
 * the QP. */
typedef struct MpcStats {
    long solves, cold_solves, fallbacks;
    long capped;             /* solves stopped by max_iter (their first move still in the band) */
    long linearisations;     /* of the LTV plan: as many as solves unless re-solves share them */
    double us_median, us_p99, us_max, us_mean;
    double iterations_mean;
    double cold_us_max;
    double step_us_median, step_us_p99, step_us_mean;
    /* RMS over the horizon of predicted minus measured cab heave, pitch,
     * roll acceleration, replayed on the run's trajectory under the forces
     * the dampers gave: [0] under the MPC's road forecast, [1] under the
     * road that came; by model [MPC_MODEL_LTI or _LTV]; and the RMS of the
     * measured ones (0 when the solve period is not ts) */
    double pred_err_rms[2][2][3], acc_rms[3];
} MpcStats;

void mpc_cfg_default(MpcCfg *c);
extern const Field mpc_fields[];

/* Builds the controller for truck m, actuator act, simulation step dt.
 * NULL with a message naming the field on bad settings. */
Ctrl *mpc_new(const MpcCfg *c, const Model *m, const ActuatorCfg *act, double dt,
              char *err, size_t errlen);

/* The infinite-horizon LQR of the same stage cost at sample time c->ts:
 * u = -K [q; qd] (N per m, rad, m/s, rad/s, deviations from equilibrium),
 * u on top of the linear damper c v.  Returns 0, or -1 with a message. */
int mpc_lqr_gain(const MpcCfg *c, const Model *m, double K[NMOUNT][NX], char *err, size_t errlen);

/* The forces the last solve planned for steps 0..N-1 of its horizon, in N
 * on top of the linear damper, mount after mount a step (n >= N NMOUNT
 * entries): what tests check the QP's optimum against.  Returns N, or -1
 * if c is not an MPC controller or n is too small. */
int mpc_plan(const Ctrl *c, double *u, int n);

/* Solve statistics so far; -1 if c is not an MPC controller. */
int mpc_stats(const Ctrl *c, MpcStats *st);

#endif
