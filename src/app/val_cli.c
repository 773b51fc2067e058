/*
 * val_cli.c -- the options `cablab validate` and `cablab calibrate` share
 * (validation.h's ValOptions), as an option table for cli_parse.  The
 * table lives with the front ends so that the engine knows no command line.
 */
#include "val_cli.h"

#include <errno.h>
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

/* as long as validation.c's messages */
#define MSG_LEN 512

/* --gq or --ruler-mm, checked by the road's own field. */
static int roughness(const char *cmd, const CliOpt *opt, char *const *vals, void *at)
{
    ValOptions *o = at;
    Scenario probe;
    char err[MSG_LEN], *end;
    const char *value = vals[0];
    scenario_default(&probe);
    if (strcmp(opt->name, "--gq") == 0) {
        if (val_set(&probe, opt->name, "road.gq_n0", value, err, sizeof err)) return cli_fail(cmd, "%s", err);
        /* in a scenario 0 means "G_q from the class", which is not what
         * someone giving --gq asked for */
        if (!(probe.road.gq > 0)) return cli_fail(cmd, "--gq: G_q(n0) must be above 0 m^3");
    } else {
        errno = 0;
        double d = strtod(value, &end);
        if (end == value || *end || errno == ERANGE || !(d >= RULER_MM_MIN && d <= RULER_MM_MAX))
            return cli_fail(cmd, "--ruler-mm: \"%s\" is not a reading in [%g, %g] mm", value, RULER_MM_MIN,
                            RULER_MM_MAX);
        if (val_set_num(&probe, opt->name, "road.gq_n0", road_gq_from_straightedge(d), err, sizeof err))
            return cli_fail(cmd, "%s", err);
    }
    o->gq = probe.road.gq;
    o->nrough++;
    return 0;
}

int val_point_opt(const char *cmd, const CliOpt *opt, char *const *vals, void *at)
{
    const Field *speed = field_find(road_fields, "speed");
    ValPoints *v = at;
    const char *text = vals[0];
    char *end;
    (void)opt;
    if (v->n == CALIB_MAX_POINTS) return cli_fail(cmd, "--point: at most %d points", CALIB_MAX_POINTS);
    CalibPoint p;
    p.kmh = strtod(text, &end);
    const char *r = end + 1;
    if (end == text || *end != ':' || (p.rms = strtod(r, &end), end == r) || *end || !isfinite(p.kmh) ||
        !isfinite(p.rms))
        return cli_fail(cmd, "--point: \"%s\" is not KMH:RMS (a speed in km/h, an RMS in m/s^2)", text);
    if (p.kmh < speed->lo * KMH_PER_MS || p.kmh > speed->hi * KMH_PER_MS)
        return cli_fail(cmd, "--point %s: the speed %g km/h is out of range [%g, %g]", text, p.kmh,
                        speed->lo * KMH_PER_MS, speed->hi * KMH_PER_MS);
    if (!(p.rms > 0))
        return cli_fail(cmd, "--point %s: the RMS %g m/s^2 must be above 0 (an RMS is never negative, and "
                        "0 cannot be matched in ratio)", text, p.rms);
    v->pts[v->n++] = p;
    return 0;
}

/* The options but the roughness are kept as given: val_options_apply reads
 * them over the vehicle set's record. */
const CliOpt val_cli_options[] = {
    { "--gq", CLI_CALL, .call = roughness },
    { "--ruler-mm", CLI_CALL, .call = roughness },
    { "--sensor", CLI_STR, .off = offsetof(ValOptions, sensor) },
    { "--coherence", CLI_STR, .off = offsetof(ValOptions, coherence) },
    { "--vehicle", CLI_STR, .off = offsetof(ValOptions, vehicle) },
    { "--seeds", CLI_STR, .off = offsetof(ValOptions, seeds) },
    { "--seed", CLI_STR, .off = offsetof(ValOptions, seed) },
    { "--duration", CLI_STR, .off = offsetof(ValOptions, duration) },
    { .kind = CLI_END },
};
