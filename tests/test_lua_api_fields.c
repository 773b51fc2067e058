/*
 * test_lua_api_fields.c -- docs/lua-api.md names every field of the
 * scenario, sensor and result tables: the schemas the program itself walks
 * (scenario_section_at, sensor_fields, metrics_fields) are read here, and
 * each name must stand in the document as `path`, so a field added to a
 * schema cannot go undocumented.  Run from the source root.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ctrl.h"
#include "metrics.h"
#include "scenario.h"
#include "testutil.h"

static char *slurp(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    rewind(f);
    char *s = malloc((size_t)n + 1);
    if (s && fread(s, 1, (size_t)n, f) != (size_t)n) n = 0;
    if (s) s[n] = 0;
    fclose(f);
    return s;
}

/* 1 when `a.b` (b may be NULL, a may be "") is in doc, backquoted. */
static int documented(const char *doc, const char *a, const char *b)
{
    char want[200];
    snprintf(want, sizeof want, "`%s%s%s`", a, *a && b ? "." : "", b ? b : "");
    return strstr(doc, want) != NULL;
}

int main(void)
{
    char *doc = slurp("docs/lua-api.md");
    CHECK(doc != NULL, "docs/lua-api.md is readable from the source root");
    if (!doc) return tu_done("test_lua_api_fields");
    int n = 0;
    const ScenarioSection *sec;
    for (int i = 0; (sec = scenario_section_at(i)); i++)
        for (const Field *f = sec->fields; f->name; f++, n++)
            CHECK(documented(doc, sec->name, f->name), "scenario field %s%s%s is documented", sec->name,
                  *sec->name ? "." : "", f->name);
    for (const SensorField *s = sensor_fields; s->name; s++, n++)
        CHECK(documented(doc, "s", s->name), "sensor s.%s is documented", s->name);
    for (const MetricsField *m = metrics_fields; m->key; m++, n++)
        CHECK(documented(doc, m->group ? m->group : "", m->key), "result field %s%s%s is documented",
              m->group ? m->group : "", m->group ? "." : "", m->key);
    CHECK(documented(doc, "controllers", NULL), "the controllers list is documented");
    printf("%d schema fields looked up in docs/lua-api.md\n", n);
    free(doc);
    return tu_done("test_lua_api_fields");
}
