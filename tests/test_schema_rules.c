/* test_schema_rules.c -- the rules of the metrics schema that its writers
 * rely on: metrics_schema_check passes the real table and refuses each
 * broken one (a p95.heave with a reduction shadowing rms.heave in
 * reduction_pct), the TUI's live rows are as many as its table reserves,
 * and merge's short column names tell the figures apart. */
#include <stdio.h>
#include <string.h>

#include "merge.h"
#include "metrics.h"
#include "table.h"
#include "testutil.h"

#define ROW(group, key, label, red) { group, key, label, "", "%.4f", 0, 0, 1, red, 0 }
#define END { NULL, NULL, NULL, NULL, NULL, 0, 0, 0, 0, 0 }

static void refused(const MetricsField *t, const char *want)
{
    char err[256] = "";
    CHECK(metrics_schema_check(t, err, sizeof err) == -1 && strstr(err, want), "refused with \"%s\": %s", want,
          err);
}

int main(void)
{
    char err[256] = "";
    CHECK(metrics_schema_check(metrics_fields, err, sizeof err) == 0, "metrics_fields keeps the rules: %s", err);

    const MetricsField shadow[] = { ROW("rms", "heave", "heave rms", 1), ROW("p95", "heave", "heave p95", 1), END };
    refused(shadow, "reduction_pct.heave is already rms.heave's");
    const MetricsField no_red[] = { ROW("rms", "heave", "heave rms", 1), ROW("p95", "heave", NULL, 0), END };
    CHECK(metrics_schema_check(no_red, err, sizeof err) == 0, "the same key without a reduction is another "
                                                              "group's: %s", err);
    const MetricsField twice[] = { ROW("rms", "heave", "a", 0), ROW("rms", "heave", "b", 0), END };
    refused(twice, "a second row");
    const MetricsField apart[] = { ROW("rms", "heave", "a", 0), ROW(NULL, "n", "b", 0), ROW("rms", "roll", "c", 0),
                                   END };
    refused(apart, "stand together");
    const MetricsField unlabelled[] = { ROW("rms", "heave", NULL, 1), END };
    refused(unlabelled, "needs a table label");
    const MetricsField reserved[] = { ROW("reduction_pct", "heave", NULL, 0), END };
    refused(reserved, "not a group");

    /* the TUI's table has a header and a row per live figure */
    int live = 0;
    for (const MetricsField *f = metrics_fields; f->key; f++) live += f->live;
    CHECK(live == TABLE_ROWS - 1, "%d live figures for the TUI's %d rows", live, TABLE_ROWS - 1);

    /* merge's rows: the labels differ */
    Merge m;
    merge_init(&m, NULL, 0);
    for (int a = 0; a < m.nfig; a++)
        for (int b = 0; b < a; b++)
            CHECK(strcmp(m.fig[a].f->label, m.fig[b].f->label) != 0, "merge rows \"%s\" of %s.%s and %s.%s differ",
                  m.fig[a].f->label, m.fig[a].f->group, m.fig[a].f->key, m.fig[b].f->group, m.fig[b].f->key);
    merge_free(&m);
    return tu_done("test_schema_rules");
}
