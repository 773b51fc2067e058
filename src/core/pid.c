/*
 * pid.c -- the PID and fuzzy PID cab controllers.
 *
 * Both share one loop; the fuzzy variant only adds dK(e, ec) from the fuzzy
 * system (evaluated through its lookup table unless direct inference is
 * asked for) to the initial gains each step, per axis.
 */
#include "pid.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "alloc.h"

typedef struct Pid {
    PidCfg cfg;
    Alloc alloc;
    FuzzyCfg fuzzy;
    FuzzyLut *lut;          /* NULL for the plain PID */
    int fuzzy_on;
    double integ[3];
    double u_prev[NMOUNT];
} Pid;

void pid_cfg_default(PidCfg *c)
{
    /* Starting gains; the scenarios ship tuned ones (docs/controllers.md). */
    *c = (PidCfg){
        .kp = { 6000, 1500, 3000 },
        .ki = { 0, 0, 0 },
        .kd = { 50, 10, 20 },
        .beta = { 1, 1, 1 },
        .i_limit = { 0.05, 0.02, 0.02 },
    };
}

void fuzzy_pid_cfg_default(FuzzyPidCfg *c)
{
    pid_cfg_default(&c->pid);
    fuzzy_cfg_default(&c->fuzzy);
}

#define GAINS(T, base)                                                                          \
    { "kp", FIELD_VEC, offsetof(T, base kp), 3, -1e7, 1e7, NULL, "", "proportional gains on -velocity: heave, pitch, roll" }, \
    { "ki", FIELD_VEC, offsetof(T, base ki), 3, -1e8, 1e8, NULL, "", "integral gains: heave, pitch, roll" },                  \
    { "kd", FIELD_VEC, offsetof(T, base kd), 3, -1e6, 1e6, NULL, "", "gains on -acceleration: heave, pitch, roll" },         \
    { "beta", FIELD_VEC, offsetof(T, base beta), 3, 0, 10, NULL, "", "allocation weights of the three axis commands" },      \
    { "i_limit", FIELD_VEC, offsetof(T, base i_limit), 3, 0, 10, NULL, "m, rad", "anti-windup clamp of the integral" }

const Field pid_fields[] = { GAINS(PidCfg, ), { 0 } };

const Field fuzzy_pid_fields[] = { GAINS(FuzzyPidCfg, pid.), FUZZY_FIELDS(FuzzyPidCfg, fuzzy.), { 0 } };

static int clipping(const Pid *p, const Sensors *s)
{
    for (int i = 0; i < NMOUNT; i++) {
        double want = s->mount_passive[i] + p->u_prev[i];
        if (want < s->band_lo[i] || want > s->band_hi[i]) return 1;
    }
    return 0;
}

static int pid_step(Ctrl *c, const Sensors *s, double u[NMOUNT])
{
    Pid *p = c->state;
    double tau[3];
    int frozen = clipping(p, s);
    for (int r = 0; r < 3; r++) {
        double e = -s->cab_vel[r], ec = -s->cab_acc[r];
        double kp = p->cfg.kp[r], ki = p->cfg.ki[r], kd = p->cfg.kd[r];
        if (p->fuzzy_on) {
            double d[FUZZY_NOUT];
            if (p->lut) fuzzy_lut_eval(p->lut, r, e, ec, d);
            else fuzzy_infer(&p->fuzzy, r, e, ec, d);
            kp += d[0], ki += d[1], kd += d[2];
        }
        if (!frozen) {
            double lim = p->cfg.i_limit[r];
            p->integ[r] = fmin(lim, fmax(-lim, p->integ[r] + e * s->dt));
        }
        tau[r] = kp * e + ki * p->integ[r] + kd * ec;
    }
    alloc_apply(&p->alloc, p->cfg.beta, tau, u);
    memcpy(p->u_prev, u, sizeof p->u_prev);
    return 0;
}

static void pid_reset(Ctrl *c)
{
    Pid *p = c->state;
    memset(p->integ, 0, sizeof p->integ);
    memset(p->u_prev, 0, sizeof p->u_prev);
}

static void pid_free(Ctrl *c)
{
    Pid *p = c->state;
    fuzzy_lut_free(p->lut);
    free(p);
}

static const CtrlOps pid_ops = { pid_step, pid_reset, pid_free, NULL };

static Ctrl *make(const PidCfg *cfg, const FuzzyCfg *fz, const Model *m, const char *name,
                  char *err, size_t errlen)
{
    Pid *p = calloc(1, sizeof *p);
    Ctrl *c = NULL;
    const char *msg = fz ? fuzzy_cfg_check(fz) : NULL;
    if (!p) {
        snprintf(err, errlen, "out of memory");
        return NULL;
    }
    p->cfg = *cfg;
    if (msg) {
        snprintf(err, errlen, "fuzzy_pid: %s", msg);
        goto fail;
    }
    if (alloc_init(&p->alloc, &m->p)) {
        snprintf(err, errlen, "vehicle: the cab mounts cannot control heave, pitch and roll (degenerate geometry)");
        goto fail;
    }
    if (fz) {
        p->fuzzy = *fz;
        p->fuzzy_on = 1;
        if (fz->use_lut && !(p->lut = fuzzy_lut_new(fz))) {
            snprintf(err, errlen, "fuzzy_pid: could not build the lookup table");
            goto fail;
        }
    }
    c = ctrl_new(&pid_ops, p, name);
    if (c) return c;
    snprintf(err, errlen, "out of memory");
fail:
    fuzzy_lut_free(p->lut);
    free(p);
    return NULL;
}

Ctrl *pid_new(const PidCfg *c, const Model *m, char *err, size_t errlen)
{
    return make(c, NULL, m, "pid", err, errlen);
}

Ctrl *fuzzy_pid_new(const FuzzyPidCfg *c, const Model *m, char *err, size_t errlen)
{
    return make(&c->pid, &c->fuzzy, m, "fuzzy_pid", err, errlen);
}
