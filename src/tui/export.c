/*
 * export.c -- see export.h.
 */
#include "export.h"

#include <math.h>
#include <time.h>
#include <unistd.h>

#include "afile.h"
#include "csv.h"

/* More exports than this in one second are refused, not renamed. */
#define EXPORTS_PER_SECOND 100

static const char *const axis_names[METRICS_NAXES] = { "heave", "pitch", "roll" };

int export_csv(const Snap *s, FILE *f)
{
    const Hist *h = &s->hist;
    fprintf(f, "t");
    for (int l = 0; l < h->nlanes; l++)
        for (int a = 0; a < METRICS_NAXES; a++) csv_put_name(f, s->lane[l].name, axis_names[a]);
    fprintf(f, "\n");
    for (int k = 0; k < h->count; k++) {
        fprintf(f, "%.3f", hist_t(h, k));
        for (int l = 0; l < h->nlanes; l++)
            for (int a = 0; a < METRICS_NAXES; a++) {
                double v = hist_v(h, l, a, k);
                if (isnan(v)) fprintf(f, ",");
                else fprintf(f, ",%.6g", v);
            }
        fprintf(f, "\n");
    }
    return ferror(f) ? -1 : 0;
}

int export_traces(const Snap *s, char *msg, size_t len)
{
    char stamp[48], name[64], err[256];
    time_t now = time(NULL);
    strftime(stamp, sizeof stamp, "cablab-export-%Y%m%d-%H%M%S", localtime(&now));
    /* two exports in one second get -2, -3, ...: an export never replaces one */
    snprintf(name, sizeof name, "%s.csv", stamp);
    for (int k = 2; access(name, F_OK) == 0 && k < EXPORTS_PER_SECOND; k++)
        snprintf(name, sizeof name, "%s-%d.csv", stamp, k);
    if (access(name, F_OK) == 0) {
        snprintf(msg, len, "export failed: %d exports this second already; press e again", EXPORTS_PER_SECOND);
        return -1;
    }
    AFile af;
    FILE *f = afile_open(&af, name, err, sizeof err);
    if (!f) {
        snprintf(msg, len, "export failed: %s", err);
        return -1;
    }
    if (export_csv(s, f)) {
        afile_abort(&af);
        snprintf(msg, len, "export failed: %s: write error", name);
        return -1;
    }
    if (afile_commit(&af, err, sizeof err)) {
        snprintf(msg, len, "export failed: %s", err);
        return -1;
    }
    snprintf(msg, len, "exported %d rows to %s", s->hist.count, name);
    return 0;
}
