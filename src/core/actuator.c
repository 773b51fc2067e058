/*
 * actuator.c -- the semi-active band, the active limit and the force lag.
 */
#include "actuator.h"

#include <math.h>
#include <stddef.h>

void actuator_cfg_default(ActuatorCfg *c)
{
    *c = (ActuatorCfg){ .mode = ACT_SEMI_ACTIVE, .soft = 0.2, .hard = 3.0, .f_max = 2000, .lag = 0 };
}

const char *actuator_cfg_check(const ActuatorCfg *c)
{
    if (c->soft > 1) return "actuator.soft: must not exceed 1 (it is a fraction of the passive force)";
    if (c->hard < 1) return "actuator.hard: must be at least 1 (it is a multiple of the passive force)";
    return NULL;
}

static const char *const modes[] = { "semi-active", "active", NULL };

const Field actuator_fields[] = {
    { "mode", FIELD_ENUM, offsetof(ActuatorCfg, mode), 1, 0, 0, modes, "", "semi-active or active" },
    { "soft", FIELD_NUM, offsetof(ActuatorCfg, soft), 1, 0, 1, NULL, "", "softest setting, fraction of passive" },
    { "hard", FIELD_NUM, offsetof(ActuatorCfg, hard), 1, 1, 20, NULL, "", "hardest setting, multiple of passive" },
    { "f_max", FIELD_NUM, offsetof(ActuatorCfg, f_max), 1, 0, 1e5, NULL, "N", "active mode force limit" },
    { "lag", FIELD_NUM, offsetof(ActuatorCfg, lag), 1, 0, 1, NULL, "s", "first-order force lag, 0 = ideal" },
    { 0 }
};

void actuator_band(const ActuatorCfg *c, double passive, double *lo, double *hi)
{
    if (c->mode == ACT_ACTIVE) {
        *lo = passive - c->f_max;
        *hi = passive + c->f_max;
    } else {
        /* passive carries the sign of the relative velocity: order the ends */
        double a = c->soft * passive, b = c->hard * passive;
        *lo = fmin(a, b);
        *hi = fmax(a, b);
    }
}

double actuator_apply(const ActuatorCfg *c, double passive, double u, double *excess)
{
    double lo, hi, want = passive + u;
    actuator_band(c, passive, &lo, &hi);
    double f = want < lo ? lo : want > hi ? hi : want;
    if (excess) *excess = fabs(want - f);
    return f;
}

double actuator_lag(const ActuatorCfg *c, double lagged, double u, double dt)
{
    if (c->lag <= 0) return u;
    return lagged + (1 - exp(-dt / c->lag)) * (u - lagged);
}
