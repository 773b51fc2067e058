/*
 * hist.c -- ring buffers of decimated traces.
 */
#include "hist.h"

#include <math.h>
#include <string.h>

void hist_reset(Hist *h, double t)
{
    memset(h, 0, sizeof *h);
    h->t_next = t + HIST_PERIOD;
}

static void push_point(Hist *h, int nlanes)
{
    int slot = h->head;
    h->t[slot] = h->t_next;
    for (int l = 0; l < SIM_MAX_LANES; l++)
        for (int a = 0; a < METRICS_NAXES; a++)
            h->v[l][a][slot] = l < nlanes && h->nsum[l] ? (float)(h->sum[l][a] / h->nsum[l]) : NAN;
    memset(h->sum, 0, sizeof h->sum);
    memset(h->nsum, 0, sizeof h->nsum);
    h->head = (h->head + 1) % HIST_LEN;
    if (h->count < HIST_LEN) h->count++;
    h->nlanes = nlanes;
}

void hist_add(Hist *h, Sim *sim, double t)
{
    int n = sim_nlanes(sim);
    for (int l = 0; l < n; l++) {
        const Lane *lane = sim_lane(sim, l);
        if (!lane->enabled) continue;
        for (int a = 0; a < METRICS_NAXES; a++) h->sum[l][a] += lane->xdot[NQ + Q_ZC + a];
        h->nsum[l]++;
    }
    /* half a step of slack: t is built by repeated addition of dt */
    if (t >= h->t_next - 1e-9) {
        push_point(h, n);
        h->t_next += HIST_PERIOD;
    }
}

static int slot_of(const Hist *h, int k) { return (h->head - h->count + k + HIST_LEN) % HIST_LEN; }

double hist_t(const Hist *h, int k) { return h->t[slot_of(h, k)]; }

double hist_v(const Hist *h, int lane, int axis, int k) { return h->v[lane][axis][slot_of(h, k)]; }
