/*
 * element.c -- damper and tire force laws (paper Eq. 5-7, with the extension beyond the fitted range of docs/model.md).
 *
 * A cubic fit can bend over before the end of its measured range and grows
 * cubically past it.  Both make a model stiff and unphysical, so each side
 * of a damper is trusted up to v_e = min(500 mm/s, first local maximum) and
 * continued linearly with the slope it has there (zero at a maximum).
 */
#include "element.h"

#include <math.h>

#define MM_PER_M 1000.0

static double poly(const double c[3], double v) { return ((c[0] * v + c[1]) * v + c[2]) * v; }
static double dpoly(const double c[3], double v) { return (3 * c[0] * v + 2 * c[1]) * v + c[2]; }

static int side_init(DamperSide *s, const double c[3])
{
    s->c[0] = c[0], s->c[1] = c[1], s->c[2] = c[2];
    if (!(c[2] > 0)) return -1;
    s->v_e = DAMPER_FIT_LIMIT_MMS;
    /* The first root of the derivative where it turns from rising to falling. */
    double a = 3 * c[0], b = 2 * c[1], disc = b * b - 4 * a * c[2];
    if (a != 0 && disc >= 0) {
        double r1 = (-b - sqrt(disc)) / (2 * a), r2 = (-b + sqrt(disc)) / (2 * a);
        double lo = fmin(r1, r2), hi = fmax(r1, r2);
        /* dpoly > 0 at 0; the first positive root where it goes negative */
        double root = lo > 0 ? lo : hi;
        if (root > 0 && root < s->v_e && dpoly(c, root * 1.0001) < 0) s->v_e = root;
    } else if (a == 0 && b < 0) {
        double root = -c[2] / b;
        if (root < s->v_e) s->v_e = root;
    }
    s->f_e = poly(c, s->v_e);
    /* flat beyond a maximum; otherwise go on with the slope at the limit */
    s->slope = s->v_e < DAMPER_FIT_LIMIT_MMS ? 0.0 : fmax(0.0, dpoly(c, s->v_e));
    return 0;
}

int damper_init(Damper *d, const DamperFit *fit)
{
    if (side_init(&d->comp, fit->comp) || side_init(&d->tens, fit->tens)) return -1;
    return 0;
}

static double side_force(const DamperSide *s, double vmm)
{
    return vmm <= s->v_e ? poly(s->c, vmm) : s->f_e + s->slope * (vmm - s->v_e);
}

double damper_force(const Damper *d, double v)
{
    double vmm = fabs(v) * MM_PER_M;
    return v >= 0 ? side_force(&d->comp, vmm) : -side_force(&d->tens, vmm);
}

double damper_slope0(const Damper *d)
{
    return 0.5 * (d->comp.c[2] + d->tens.c[2]) * MM_PER_M;
}

static void tire_coeffs(const Params *p, double *k1, double *k2)
{
    *k1 = p->tire_alpha[0] * p->tire_pressure_kpa + p->tire_alpha[1];
    *k2 = p->tire_alpha[2] * p->tire_pressure_kpa + p->tire_alpha[3];
}

double tire_force(const Params *p, double x)
{
    double k1, k2, xu = x * params_tire_unit_per_m(p);
    if (xu <= 0) return 0;
    tire_coeffs(p, &k1, &k2);
    return fmax(0.0, (k1 * xu + k2) * xu);
}

double tire_stiffness(const Params *p, double x)
{
    double k1, k2, per_m = params_tire_unit_per_m(p), xu = x * per_m;
    if (xu <= 0) return 0;
    tire_coeffs(p, &k1, &k2);
    if ((k1 * xu + k2) * xu <= 0) return 0;
    return (2 * k1 * xu + k2) * per_m;
}
