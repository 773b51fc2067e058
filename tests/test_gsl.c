/*
 * test_gsl.c -- GSL failures are statuses, never an abort: the core's
 * constructor (src/core/gsl_errors.c) has turned GSL's aborting handler off
 * in this test as in every program that links the core, and in-range
 * extreme MPC weights (bad input never crashes) give the MPC's and
 * the LQR's error with the settings named.
 */
#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <stdio.h>
#include <string.h>

#include "mpc.h"
#include "testutil.h"

/* cab heave acceleration weighed 1e18 times the damper force: both inside
 * their documented ranges, and the Riccati iteration breaks down */
static void extreme(MpcCfg *c)
{
    mpc_cfg_default(c);
    c->q_acc[0] = 1e9;
    c->q_acc[1] = c->q_acc[2] = 1;
    c->r = 1e-9;
}

int main(void)
{
    /* a singular system: GSL's own handler would print and abort */
    double a[4] = { 1, 2, 2, 4 }, bv[2] = { 1, 1 }, xv[2];
    gsl_matrix_view A = gsl_matrix_view_array(a, 2, 2);
    gsl_vector_view b = gsl_vector_view_array(bv, 2), x = gsl_vector_view_array(xv, 2);
    gsl_permutation *perm = gsl_permutation_alloc(2);
    int sign;
    gsl_linalg_LU_decomp(&A.matrix, perm, &sign);
    CHECK(gsl_linalg_LU_solve(&A.matrix, perm, &b.vector, &x.vector) != GSL_SUCCESS,
          "a singular LU solve returns a status");
    gsl_permutation_free(perm);

    Params p;
    Model m;
    MpcCfg c;
    ActuatorCfg act;
    char err[256] = "";
    double K[NMOUNT][NX];
    params_default(&p);
    CHECK(model_init(&m, &p, err, sizeof err) == 0, "model: %s", err);
    actuator_cfg_default(&act);
    extreme(&c);
    Ctrl *ctl = mpc_new(&c, &m, &act, c.ts, err, sizeof err);
    CHECK(ctl == NULL && strstr(err, "mpc.q_acc") && strstr(err, "mpc.r"),
          "mpc_new refuses q_acc = 1e9,1,1 with r = 1e-9, naming them: %s", err);
    if (ctl) ctrl_free(ctl);
    printf("  %s\n", err);
    err[0] = 0;
    CHECK(mpc_lqr_gain(&c, &m, K, err, sizeof err) == -1 && strstr(err, "q_acc") && strstr(err, "r)"),
          "mpc_lqr_gain refuses them too: %s", err);
    printf("  %s\n", err);

    /* and the defaults still solve */
    mpc_cfg_default(&c);
    CHECK(mpc_lqr_gain(&c, &m, K, err, sizeof err) == 0, "default weights: %s", err);
    return tu_done("test_gsl");
}
