/* test_road_kind.c -- a road kind added from outside the core, through
 * road_kind_register alone: a sine road.  A scenario names it as road.kind,
 * the wheels meet its heights, and the run's header and JSON name it with
 * its own description -- never as an ISO 8608 class with G_q 0. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "jsonread.h"
#include "report.h"
#include "road.h"
#include "scenario.h"
#include "sim.h"
#include "testutil.h"

/* A sine of road.height amplitude and road.length wavelength, the same on
 * both tracks, on a flat profile. */
static double sine_height(const RoadCfg *c, double x, int track)
{
    (void)track;
    return c->height * sin(2 * M_PI * x / c->length);
}

static void sine_describe(const RoadCfg *c, char *buf, size_t len)
{
    snprintf(buf, len, "sine %.3f m amplitude, %.2f m wavelength, %.1f m/s", c->height, c->length, c->speed);
}

static const char *const sine_fields[] = { "height", "length", NULL };
static const RoadKind sine = { "sine", sine_fields, 0, NULL, sine_height, sine_describe };

/* What f (a memstream) holds, NUL-terminated, from a writer given f. */
static char *written(void (*write)(FILE *, Sim *), Sim *sim)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    write(f, sim);
    fclose(f);
    return buf;
}

static void table(FILE *f, Sim *sim) { report_table(f, sim, (ReportSets){ NULL, 0 }); }
static void doc(FILE *f, Sim *sim) { report_json(f, sim, NULL, (ReportSets){ NULL, 0 }); }

int main(void)
{
    char err[256] = "";
    int k = road_kind_register(&sine);
    CHECK(k >= 2 && road_kind_at(k) == &sine, "registered as row %d", k);
    CHECK(road_kind_register(&sine) == -1, "a name is registered once");
    for (int i = 0; road_kind_at(i); i++)
        for (const char *const *f = road_kind_at(i)->fields; *f; f++)
            CHECK(field_find(road_fields, *f) != NULL, "%s reads road.%s, a road field", road_kind_at(i)->name, *f);

    Scenario s;
    scenario_default(&s);
    CHECK(scenario_set_text(&s, "road.kind=sine", err, sizeof err) == 0 && s.road.kind == k,
          "road.kind=sine names it: %s", err);
    CHECK(scenario_set_text(&s, "road.kind=cosine", err, sizeof err) == -1 && strstr(err, "sine"),
          "an unknown kind is refused, the choices named: %s", err);
    scenario_set_text(&s, "road.height=0.02", err, sizeof err);
    scenario_set_text(&s, "road.length=3.7", err, sizeof err);
    scenario_set_text(&s, "duration=2", err, sizeof err);
    CHECK(road_cfg_gq(&s.road) == 0 && road_cfg_class(&s.road) == -1, "no random profile, no class");

    Sim *sim = sim_new(&s, err, sizeof err);
    CHECK(sim != NULL, "sim_new: %s", err);
    if (!sim) return tu_done("test_road_kind");
    sim_add_lane(sim, scenario_ctrl_new(&s, "passive", sim_model(sim), err, sizeof err));
    for (int i = 0; i < 1234; i++) sim_step(sim);
    double q[4], x = road_position(sim_road(sim)), xr = x - s.vehicle.d1 - s.vehicle.d2;
    road_heights(sim_road(sim), q);
    CHECK_NEAR(q[0], 0.02 * sin(2 * M_PI * x / 3.7), 1e-12, "front left on the sine");
    CHECK_NEAR(q[1], q[0], 1e-12, "front right the same");
    CHECK_NEAR(q[3], 0.02 * sin(2 * M_PI * xr / 3.7), 1e-12, "rear left a wheelbase behind");
    CHECK(fabs(q[3] - q[0]) > 1e-3, "which is another height");

    char *text = written(table, sim);
    CHECK(strstr(text, "road: sine 0.020 m amplitude, 3.70 m wavelength, 10.0 m/s") != NULL,
          "the header describes the sine road");
    CHECK(!strstr(text, "ISO 8608") && !strstr(text, "G_q"), "and no ISO class or G_q:\n%.300s", text);
    free(text);

    text = written(doc, sim);
    Jv d;
    CHECK(jv_read(text, &d) == 0, "run JSON parses");
    const Jv *road = jv_get(jv_get(&d, "scenario"), "road");
    CHECK(road && jv_str(road, "kind") && strcmp(jv_str(road, "kind"), "sine") == 0, "JSON road.kind is sine");
    CHECK(jv_get(road, "class") && jv_get(road, "class")->t == JV_NULL, "JSON road.class is null");
    CHECK(jv_num(road, "gq_n0") == 0, "JSON road.gq_n0 is 0");
    jv_free(&d);
    free(text);
    sim_free(sim);
    return tu_done("test_road_kind");
}
