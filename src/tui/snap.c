/*
 * snap.c -- the two slots of the snapshots, and the checks on what is read
 * (see snap.h).
 */
#include "snap.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "sandbox.h"
#include "seqlock.h"

/* Tries before a read gives up.  The slot `latest` names is written again
 * only after the other one has been, a few milliseconds later; a copy that
 * misses it that often means the writer died while writing. */
#define READ_TRIES 4

Snap *snap_begin(SnapBox *b)
{
    unsigned w = 1 - atomic_load_explicit(&b->latest, memory_order_relaxed) % 2;
    seqlock_begin(&b->slot[w].seq);
    return &b->slot[w].snap;
}

void snap_commit(SnapBox *b)
{
    unsigned w = 1 - atomic_load_explicit(&b->latest, memory_order_relaxed) % 2;
    seqlock_end(&b->slot[w].seq);
    atomic_store_explicit(&b->latest, w, memory_order_release);
}

/* Ends, escapes and flattens a string from the child: it goes onto one
 * line of the user's terminal. */
static void clean_text(char *s, size_t len)
{
    char raw[512];
    s[len - 1] = 0;
    snprintf(raw, sizeof raw, "%s", s);
    sandbox_escape_text(s, len, raw);
    for (char *p = s; *p; p++)
        if (*p == '\n' || *p == '\t') *p = ' ';
}

#define CLEAN(field) clean_text(field, sizeof field)

static int clamp(int v, int lo, int hi) { return v < lo ? lo : v > hi ? hi : v; }

static void check(Snap *s)
{
    s->nlanes = clamp(s->nlanes, 0, SIM_MAX_LANES);
    if (s->passive >= s->nlanes || s->passive < -1) s->passive = -1;
    CLEAN(s->road);
    CLEAN(s->message);
    CLEAN(s->fault);
    CLEAN(s->note);
    CLEAN(s->printed);
    for (int l = 0; l < s->nlanes; l++) CLEAN(s->lane[l].name);
    Hist *h = &s->hist;
    h->nlanes = clamp(h->nlanes, 0, s->nlanes);
    h->head = clamp(h->head, 0, HIST_LEN - 1);
    h->count = clamp(h->count, 0, HIST_LEN);
    /* the charts scale to the peak and place points by time: a
     * non-finite one would take the whole chart with it */
    for (int k = 0; k < HIST_LEN; k++)
        if (!isfinite(h->t[k])) h->t[k] = 0;
    for (int l = 0; l < h->nlanes; l++)
        for (int a = 0; a < METRICS_NAXES; a++)
            for (int k = 0; k < HIST_LEN; k++)
                if (!isfinite(h->v[l][a][k])) h->v[l][a][k] = NAN;
}

int snap_read(SnapBox *b, Snap *out)
{
    for (int i = 0; i < READ_TRIES; i++) {
        unsigned w = atomic_load_explicit(&b->latest, memory_order_acquire) % 2;
        if (seqlock_read(&b->slot[w].seq, out, &b->slot[w].snap, sizeof *out) == 0) {
            check(out);
            return 0;
        }
    }
    return -1;
}
