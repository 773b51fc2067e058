/*
 * mpc_ltv.h -- the MPC's prediction along its last plan with the truck's
 * real dampers and tires (the linear time-varying model of mpc.model = "ltv").
 *
 * The frame suspension dampers are three to four times stiffer in rebound
 * than in compression, so one linearisation cannot predict the truck.  Here
 * each stage of the horizon takes the discretisation of the damper sides
 * (compression or rebound) the plan predicts there, looked up from a table
 * built once (2^4 side combinations of the four frame dampers, each one
 * matrix exponential at build time, none in the loop), and adds the part of
 * every nonlinear force the side's linear law misses -- the cubic damper
 * curve beyond its small-velocity slope, the tire's quadratic stiffness and
 * lift-off, the mount bump stops -- as a force held over the stage.  Along
 * the plan the prediction is then the nonlinear truck's (up to the hold of
 * those forces over ts): the real-time iteration's linearisation point.
 *
 * The mount dampers need no sides: the MPC chooses the mount's total force
 * (its request compensates the damper curve, see mpc.h), so their side
 * changes the band, not the model.
 */
#ifndef CABLAB_MPC_LTV_H
#define CABLAB_MPC_LTV_H

#include "model.h"

#define MPC_SIDES 16   /* compression or rebound of each frame damper */

typedef struct MpcStage {
    double Ad[NX][NX];
    double Bd[NX][NMOUNT];   /* per kN of mount force */
    double Ed[NX][NWHEEL];   /* per m of road height */
    double Gs[NX][NWHEEL];   /* per N of frame damper force beyond the side's slope */
    double Gt[NX][NWHEEL];   /* per N of tire force beyond the static tangent */
} MpcStage;

typedef struct MpcLtv {
    Model m;
    MpcStage side[MPC_SIDES];
    double c_side[NWHEEL][2];   /* frame damper compression, rebound slope at 0 [N s/m] */
    /* the fast stage: Ad x four rows at a time and the four-column inputs
     * (Bd, Ed, Gs, Gt) of each side stored by columns (mpc_gemv.h), the
     * same bits sooner; mpc_ltv_init leaves fast off */
    int fast;
    double in_cols[MPC_SIDES][4][NWHEEL][NX];
} MpcLtv;

/* Builds the table at sample time ts.  Returns 0, or -1 if a discretisation
 * fails or memory runs out. */
int mpc_ltv_init(MpcLtv *t, const Model *m, double ts);

/* Side combination of state x: bit i set when frame damper i is in rebound. */
int mpc_ltv_sides(const MpcLtv *t, const double x[NX]);

/* One stage from x (deviation from equilibrium) under mount forces u [kN]
 * and road deviation w [m] held over ts: x+ into xn (may not alias x).
 * sides (may be NULL) gets the side combination used. */
void mpc_ltv_step(const MpcLtv *t, const double x[NX], const double u[NMOUNT], const double w[NWHEEL],
                  double xn[NX], int *sides);

#endif
