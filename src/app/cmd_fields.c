/*
 * cmd_fields.c -- `cablab fields`: every setting a scenario table, `--set`
 * and `cablab tune --param` accept, from the field tables themselves, so the
 * list cannot drift from what the program takes.
 */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "json.h"

static const char usage[] =
    "usage: cablab fields [SECTION] [--json]\n"
    "\n"
    "Lists every scenario setting as --set writes it (road.speed, mpc.horizon),\n"
    "with its kind, accepted range, unit and meaning.  SECTION (road, vehicle,\n"
    "actuator, pid, fuzzy_pid, mpc, or \"top\" for duration, dt, settle, name)\n"
    "lists one section.  A plugin's parameters are its own (STEM.NAME, e.g.\n"
    "skyhook.c_sky): see the plugin file.\n"
    "\n"
    "  --json          one JSON document: {\"fields\": [{\"path\", \"kind\", \"lo\", \"hi\",\n"
    "                  \"unit\", \"help\"}, ...]}\n"
    "  -h, --help      this text\n";

typedef struct FieldsArgs {
    int json;
    const char *section;      /* NULL: all of them */
} FieldsArgs;

static const CliOpt options[] = {
    { "section", CLI_STR, .off = offsetof(FieldsArgs, section) },
    { "--json", CLI_FLAG, .off = offsetof(FieldsArgs, json) },
    { .kind = CLI_END },
};

/* "[0.5, 60]" for a ranged number, "" otherwise. */
static void range_text(const Field *f, char *buf, size_t len)
{
    buf[0] = 0;
    if (f->kind == FIELD_NUM || f->kind == FIELD_INT || f->kind == FIELD_VEC) snprintf(buf, len, "[%g, %g]", f->lo, f->hi);
}

int cmd_fields(int argc, char **argv)
{
    FieldsArgs a = { 0 };
    int rc = cli_parse("fields", usage, options, argc, argv, &a);
    if (rc) return rc == CLI_HELPED ? EXIT_OK : rc;
    /* the top-level fields are the section without a name */
    const char *only = a.section && strcmp(a.section, "top") == 0 ? "" : a.section;
    if (only && !scenario_section(only)) {
        CliNear near = { only, { NULL }, 0, 0 };
        const ScenarioSection *sec;
        char hint[128];
        for (int i = 0; (sec = scenario_section_at(i)); i++) cli_near_add(&near, *sec->name ? sec->name : "top");
        return cli_fail("fields", "no section \"%s\"%s", only, cli_near_text(&near, hint, sizeof hint));
    }
    Json j;
    if (a.json) {
        json_init(&j, stdout);
        json_object(&j);
        json_key(&j, "fields");
        json_array(&j);
    }
    const ScenarioSection *sec;
    for (int i = 0; (sec = scenario_section_at(i)); i++) {
        if (only && strcmp(sec->name, only) != 0) continue;
        for (const Field *f = sec->fields; f->name; f++) {
            char path[128], kind[160], range[64];
            snprintf(path, sizeof path, "%s%s%s", sec->name, *sec->name ? "." : "", f->name);
            field_kind_name(f, kind, sizeof kind);
            range_text(f, range, sizeof range);
            if (!a.json) {
                printf("%-26s %-22s %-18s %-8s %s\n", path, kind, range, f->unit, f->help);
                continue;
            }
            json_object(&j);
            json_kstr(&j, "path", path);
            json_kstr(&j, "kind", kind);
            if (*range) {
                json_knum(&j, "lo", f->lo);
                json_knum(&j, "hi", f->hi);
            }
            json_kstr(&j, "unit", f->unit);
            json_kstr(&j, "help", f->help);
            json_end(&j);
        }
    }
    if (a.json) {
        json_end(&j);
        json_end(&j);
        fputc('\n', stdout);
    }
    return EXIT_OK;
}
