/*
 * params.c -- default truck parameters (paper Table 1-3, gaps closed as
 * docs/model.md says) and their field table.
 */
#include "params.h"

#include <stddef.h>
#include <stdio.h>

void params_default(Params *p)
{
    *p = (Params){
        .d1 = 2.4, .d2 = 2.6, .d3 = 0.6, .d4 = 0.6,
        .b1 = 3.2, .b2 = 2.0,
        .a1 = 0.7, .a2 = 0.8, .a3 = 0.5,
        .a4 = 0.5,                          /* gap: taken equal to a3 */
        .m_wheel_front = 60, .m_wheel_rear = 90,
        .m_frame = 3150, .m_cab = 980,
        /* gap: the paper's 813 gives the frame a radius of gyration of
         * 0.5 m over a 5 m wheelbase; a dynamic index k^2 / (d1 d2) of 0.5,
         * the low end of trucks', gives m d1 d2 / 2 = 9828 (docs/model.md) */
        .i_frame_pitch = 9828, .i_frame_roll = PARAMS_PAPER_I_FRAME_Y,
        .i_cab_pitch = PARAMS_PAPER_I_CAB_X, .i_cab_roll = PARAMS_PAPER_I_CAB_Y,
        /* fitted to the road test (lua/vehicles/validated.lua): the
         * typical values PARAMS_GAP_* scaled, one factor per pair */
        .k_susp_front = 478355.1491, .k_susp_rear = 717532.7237,
        .k_mount_front = 76894.78113, .k_mount_rear = 51263.18742,
        /* paper Table 2; the rear frame suspension curve is not printed, so
         * the front one stands in for it */
        .susp_front  = { {0.000022, 0.021163, 7.101091}, {0.000073, -0.080829, 29.347936} },
        .susp_rear   = { {0.000022, 0.021163, 7.101091}, {0.000073, -0.080829, 29.347936} },
        .mount_front = { {0.000031, 0.027476, 11.389424}, {-0.000017, 0.011704, 6.975855} },
        .mount_rear  = { {-0.000023, -0.007452, 4.482131}, {0.000032, -0.022581, 6.182971} },
        .tire_pressure_kpa = 800,                      /* gap */
        .tire_alpha = {0.3857, 372.18, 0.0138, -4.8361},
        .tire_fit_unit = TIRE_FIT_CM,                  /* chosen by the road test */
        .s_max = 0.040, .k_bumpstop = 2e6,             /* gap */
        .g = 9.81,
    };
}

const char *params_check(const Params *p)
{
    if (p->b2 >= p->b1) return "vehicle.b2: the rear cab mounts must lie behind the front ones (b2 < b1)";
    if (p->b1 > p->d1 + 2.0) return "vehicle.b1: the cab mounts lie implausibly far ahead of the front axle";
    double k1 = p->tire_alpha[0] * p->tire_pressure_kpa + p->tire_alpha[1];
    double k2 = p->tire_alpha[2] * p->tire_pressure_kpa + p->tire_alpha[3];
    if (k1 < 0 || (k1 == 0 && k2 <= 0))
        return "vehicle.tire_pressure_kpa: the tire fit gives no stiffness at this pressure";
    return NULL;
}

static const char *const tire_unit_names[] = {"mm", "cm", NULL};

double params_tire_unit_per_m(const Params *p)
{
    return p->tire_fit_unit == TIRE_FIT_CM ? 100.0 : 1000.0;
}

#define NUM(name, member, lo, hi, unit, help) \
    { name, FIELD_NUM, offsetof(Params, member), 1, lo, hi, NULL, unit, help }
#define FIT(name, member, help) \
    { name, FIELD_VEC, offsetof(Params, member), 3, -1e3, 1e3, NULL, "N from mm/s", help }

const Field params_fields[] = {
    NUM("d1", d1, 0.1, 10, "m", "front axle ahead of the frame CoM"),
    NUM("d2", d2, 0.1, 10, "m", "rear axle behind the frame CoM"),
    NUM("d3", d3, 0.1, 2, "m", "right wheels from the frame CoM"),
    NUM("d4", d4, 0.1, 2, "m", "left wheels from the frame CoM"),
    NUM("b1", b1, -10, 10, "m", "front cab mounts ahead of the frame CoM"),
    NUM("b2", b2, -10, 10, "m", "rear cab mounts ahead of the frame CoM"),
    NUM("a1", a1, 0.05, 3, "m", "front cab mounts ahead of the cab CoM"),
    NUM("a2", a2, 0.05, 3, "m", "rear cab mounts behind the cab CoM"),
    NUM("a3", a3, 0.05, 2, "m", "right cab mounts from the cab CoM"),
    NUM("a4", a4, 0.05, 2, "m", "left cab mounts from the cab CoM"),
    NUM("wheel_mass_front", m_wheel_front, 1, 1e4, "kg", "unsprung mass per front wheel"),
    NUM("wheel_mass_rear", m_wheel_rear, 1, 1e4, "kg", "unsprung mass per rear wheel"),
    NUM("frame_mass", m_frame, 10, 1e5, "kg", "frame (sprung) mass"),
    NUM("cab_mass", m_cab, 10, 1e5, "kg", "cab mass"),
    NUM("frame_pitch_inertia", i_frame_pitch, 1, 1e6, "kg m^2", "frame pitch inertia"),
    NUM("frame_roll_inertia", i_frame_roll, 1, 1e6, "kg m^2", "frame roll inertia"),
    NUM("cab_pitch_inertia", i_cab_pitch, 1, 1e6, "kg m^2", "cab pitch inertia"),
    NUM("cab_roll_inertia", i_cab_roll, 1, 1e6, "kg m^2", "cab roll inertia"),
    NUM("susp_spring_front", k_susp_front, 1e3, 1e8, "N/m", "frame suspension spring per front corner"),
    NUM("susp_spring_rear", k_susp_rear, 1e3, 1e8, "N/m", "frame suspension spring per rear corner"),
    NUM("mount_spring_front", k_mount_front, 1e2, 1e8, "N/m", "cab mount spring per front corner"),
    NUM("mount_spring_rear", k_mount_rear, 1e2, 1e8, "N/m", "cab mount spring per rear corner"),
    FIT("susp_damper_front_compression", susp_front.comp, "frame suspension damper, front, compression c1 c2 c3"),
    FIT("susp_damper_front_tension", susp_front.tens, "frame suspension damper, front, tension c1 c2 c3"),
    FIT("susp_damper_rear_compression", susp_rear.comp, "frame suspension damper, rear, compression c1 c2 c3"),
    FIT("susp_damper_rear_tension", susp_rear.tens, "frame suspension damper, rear, tension c1 c2 c3"),
    FIT("mount_damper_front_compression", mount_front.comp, "cab mount damper, front, compression c1 c2 c3"),
    FIT("mount_damper_front_tension", mount_front.tens, "cab mount damper, front, tension c1 c2 c3"),
    FIT("mount_damper_rear_compression", mount_rear.comp, "cab mount damper, rear, compression c1 c2 c3"),
    FIT("mount_damper_rear_tension", mount_rear.tens, "cab mount damper, rear, tension c1 c2 c3"),
    NUM("tire_pressure_kpa", tire_pressure_kpa, 100, 1500, "kPa", "tire inflation pressure"),
    { "tire_alpha", FIELD_VEC, offsetof(Params, tire_alpha), 4, -1e4, 1e4, NULL, "",
      "tire fit: k1 = a1 p + a2, k2 = a3 p + a4" },
    { "tire_fit_unit", FIELD_ENUM, offsetof(Params, tire_fit_unit), 1, 0, 1, tire_unit_names, "",
      "length unit the tire fit's deflection x is read in (force in N): mm or cm" },
    NUM("lookahead", lookahead, 0, PARAMS_LOOKAHEAD_MAX, "m",
        "road look-ahead sensor: how far ahead of the front axle it reads the road (0: none)"),
    NUM("mount_travel_max", s_max, 0.002, 0.5, "m", "cab mount travel each way before the bump stop"),
    NUM("bumpstop_stiffness", k_bumpstop, 1e3, 1e9, "N/m", "cab mount bump stop stiffness"),
    NUM("gravity", g, 0, 30, "m/s^2", "gravitational acceleration"),
    { 0 }
};

const char *params_coord_name(int q)
{
    static const char *names[NQ] = {
        "wheel 1 heave", "wheel 2 heave", "wheel 3 heave", "wheel 4 heave",
        "frame heave", "frame pitch", "frame roll", "cab heave", "cab pitch", "cab roll"
    };
    return (q >= 0 && q < NQ) ? names[q] : "?";
}
