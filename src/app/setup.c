/*
 * setup.c -- see setup.h.
 */
#include "setup.h"

#include <stdio.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"

/* Progress is worth showing only for runs longer than this [s of wall time]. */
#define PROGRESS_AFTER_S 1.0


int setup_build(Setup *su, char *err, size_t errlen)
{
    sim_free(su->sim);
    su->sim = sim_new(&su->scn, err, errlen);
    if (!su->sim) return EXIT_INPUT;
    for (int i = 0; i < su->scn.ncontrollers; i++) {
        Ctrl *c = script_make_ctrl(su->script, &su->scn, sim_model(su->sim), su->scn.controllers[i], err, errlen);
        if (!c) return script_status(su->script);
        sim_add_lane(su->sim, c);
    }
    return EXIT_OK;
}

int setup_load(Setup *su, const char *path, const ScriptOpts *opts, char *const *sets, int nsets,
               char *err, size_t errlen)
{
    memset(su, 0, sizeof *su);
    su->script = script_new(opts, err, errlen);
    if (!su->script) return EXIT_SCRIPT;
    int rc = script_load_scenario(su->script, path, &su->scn, err, errlen);
    if (rc) return rc;
    if (script_is_program(su->script)) return EXIT_OK;
    for (int i = 0; i < nsets; i++)
        if ((rc = script_set_text(su->script, &su->scn, sets[i], err, errlen))) return rc;
    if (su->scn.ncontrollers == 0) scenario_add_controller(&su->scn, "passive", err, errlen);
    return setup_build(su, err, errlen);
}

static double wall_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* A header cell "NAME_suffix", quoted as CSV wants when the name needs it. */
static void csv_name(FILE *f, const char *name, const char *suffix)
{
    if (!strpbrk(name, ",\"\r\n")) {
        fprintf(f, ",%s_%s", name, suffix);
        return;
    }
    fputs(",\"", f);
    for (const char *p = name; *p; p++) {
        if (*p == '"') fputc('"', f);
        fputc(*p, f);
    }
    fprintf(f, "_%s\"", suffix);
}

static void csv_header(FILE *f, Sim *sim)
{
    static const char *const cols[] = { "heave", "pitch", "roll", "f1", "f2", "f3", "f4" };
    fputs("t,q1,q2,q3,q4", f);
    for (int i = 0; i < sim_nlanes(sim); i++)
        for (size_t c = 0; c < sizeof cols / sizeof cols[0]; c++) csv_name(f, sim_lane(sim, i)->ctrl->name, cols[c]);
    fputc('\n', f);
}

static void csv_row(FILE *f, Sim *sim)
{
    Sensors s;
    sim_sensors(sim, sim_lane(sim, 0), &s);
    fprintf(f, "%.6f,%.6g,%.6g,%.6g,%.6g", sim_time(sim), s.road[0], s.road[1], s.road[2], s.road[3]);
    for (int i = 0; i < sim_nlanes(sim); i++) {
        const Lane *l = sim_lane(sim, i);
        fprintf(f, ",%.6g,%.6g,%.6g", l->xdot[NQ + Q_ZC], l->xdot[NQ + Q_THC], l->xdot[NQ + Q_PHC]);
        for (int m = 0; m < NMOUNT; m++) fprintf(f, ",%.6g", l->forces.mount_damper[m]);
    }
    fputc('\n', f);
}

int setup_run(Setup *su, FILE *csv)
{
    Sim *sim = su->sim;
    long n = (long)(su->scn.duration / su->scn.dt + 0.5);
    int tty = isatty(STDERR_FILENO), shown = 0;
    double t0 = wall_s(), last = t0;
    if (csv) csv_header(csv, sim);
    for (long k = 0; k < n; k++) {
        if (sim_step(sim)) {
            if (shown) fputc('\n', stderr);
            return EXIT_SIM;
        }
        if (csv) csv_row(csv, sim);
        if (tty && (k & 1023) == 0) {
            double now = wall_s();
            if (now - t0 > PROGRESS_AFTER_S && now - last > 0.2) {
                double eta = (now - t0) * (double)(n - k) / (double)(k + 1);
                fprintf(stderr, "\rcablab: %5.1f of %g s simulated, %.0f s left ", sim_time(sim), su->scn.duration, eta);
                last = now, shown = 1;
            }
        }
    }
    if (shown) fprintf(stderr, "\r%60s\r", "");
    return EXIT_OK;
}

void setup_free(Setup *su)
{
    sim_free(su->sim);
    script_free(su->script);
    memset(su, 0, sizeof *su);
}
