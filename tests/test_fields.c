/* test_fields.c -- field tables: ranges, kinds and messages that name the field. */
#include "fields.h"
#include "params.h"
#include "testutil.h"

#include <string.h>

int main(void)
{
    Params p;
    char err[256];
    params_default(&p);
    const Field *f = field_find(params_fields, "tire_pressure_kpa");
    CHECK(f != NULL, "tire_pressure_kpa is a field");
    CHECK(field_set_text(f, &p, "900", "vehicle.", err, sizeof err) == 0, "900 kPa accepted");
    CHECK(p.tire_pressure_kpa == 900, "value stored");
    CHECK(field_set_text(f, &p, "-5", "vehicle.", err, sizeof err) == -1, "negative pressure refused");
    CHECK(strstr(err, "vehicle.tire_pressure_kpa") != NULL, "message names the field: %s", err);
    CHECK(field_set_text(f, &p, "9x", "vehicle.", err, sizeof err) == -1, "junk refused");
    CHECK(field_set_text(f, &p, "nan", "vehicle.", err, sizeof err) == -1, "nan refused");
    CHECK(p.tire_pressure_kpa == 900, "failed sets leave the value alone");

    f = field_find(params_fields, "mount_damper_front_compression");
    CHECK(f && field_set_text(f, &p, "0,0.01,10", "", err, sizeof err) == 0, "vector accepted");
    CHECK(p.mount_front.comp[2] == 10, "vector stored");
    CHECK(field_set_text(f, &p, "1,2", "", err, sizeof err) == -1 && strstr(err, "3 numbers"),
          "wrong length refused: %s", err);
    CHECK(field_find(params_fields, "no_such_thing") == NULL, "unknown name not found");

    static const char *const modes[] = {"semi-active", "active", NULL};
    struct { int mode; } cfg = {0};
    Field e = {"mode", FIELD_ENUM, 0, 1, 0, 0, modes, "", ""};
    CHECK(field_set_text(&e, &cfg, "active", "actuator.", err, sizeof err) == 0 && cfg.mode == 1,
          "enum by name");
    CHECK(field_set_text(&e, &cfg, "bogus", "actuator.", err, sizeof err) == -1 &&
          strstr(err, "semi-active|active"), "enum lists its choices: %s", err);
    params_default(&p);
    CHECK(params_check(&p) == NULL, "defaults are consistent");
    return tu_done("test_fields");
}
