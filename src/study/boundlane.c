/*
 * boundlane.c -- the lane "bound" of `cablab bound` and `run --bound`.
 *
 * The bound needs the road before the run: a first run of the scenario
 * records the road heights under the wheels at every step and the damper
 * multiplier every controller applied (its force over the passive force,
 * at the step's start, as the optimiser parametrises a schedule).  The
 * controllers with the lowest objectives give the starts, each averaged
 * over each control interval; Ipopt gives each a short budget and takes
 * the best on to the cap (bound_solve_starts); then the scenario is
 * built again from t = 0 and the optimum rides along as one more lane, so
 * that every figure of it in the table, the JSON and the plot is what the
 * simulation did with the schedule, not what the optimiser said.
 *
 * With --below the first run also sets the ceilings (bound.h): each figure
 * the objective counts at most the lowest the named controllers reached on
 * it, less the margin, so that the solve answers whether any damper
 * schedule is that much better than all of them on every axis at once.
 */
#include "boundlane.h"

#include <assert.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bound.h"
#include "status.h"

#define MAX_ITER_DEFAULT 300     /* enough on a 30 s road (docs/controllers.md) */
#define BOUND_TOL 1e-7           /* Ipopt's; the iteration cap ends most solves first */
#define STARTS_DEFAULT 3         /* the best three controllers' schedules (docs/controllers.md) */
#define SCOUT_SHARE 6            /* each start's short budget: a sixth of the cap, 50 of 300 */

static const char *const axis_name[BOUND_NFIG] = { "heave", "pitch", "roll", "heave_wk", "pitch_we", "roll_we" };

void bound_lane_cfg_default(BoundLaneCfg *c)
{
    *c = (BoundLaneCfg){ .grid_ms = 0, .max_iter = MAX_ITER_DEFAULT, .starts = STARTS_DEFAULT,
                         .axes = (1u << BOUND_NAXES) - 1 };
}

struct BoundLane {
    BoundLaneCfg cfg;
    Sim *sim;                    /* the replay's (borrowed from the Run) */
    int lane;                    /* of the replay in sim */
    long grid, nint, nvars;      /* control interval [steps], intervals, the program's variables */
    int nstarts, winner;         /* the starts tried, the one whose solve won */
    int start_lane[BOUND_LANE_MAX_STARTS];   /* their lanes in the first run */
    char start[BOUND_LANE_MAX_STARTS][64];   /* their controllers */
    double j_ctrl[BOUND_LANE_MAX_STARTS];    /* their objectives there */
    BoundInfo scout[BOUND_LANE_MAX_STARTS];  /* each after its short budget */
    int tied;                    /* left and right tied (bound_tied) */
    int below[SIM_MAX_LANES], nbelow;   /* the lanes --below names */
    double ceiling[BOUND_NFIG];  /* of --below, 0 where none */
    BoundInfo info;              /* the whole solve */
};

/* What the first run records: road heights and each lane's multipliers. */
typedef struct Record {
    long n, k;
    double *road;                        /* (n + 1) x NWHEEL */
    double *r[SIM_MAX_LANES];            /* n x NMOUNT each */
    double passive[SIM_MAX_LANES][NMOUNT];   /* at the start of the coming step */
} Record;

static void lane_passive(const Sim *sim, const Lane *l, double p[NMOUNT])
{
    Sensors s;
    sim_sensors(sim, l, &s);
    memcpy(p, s.mount_passive, sizeof s.mount_passive);
}

static int record_row(void *ud, Sim *sim)
{
    Record *rec = ud;
    if (rec->k >= rec->n) return 0;
    for (int i = 0; i < sim_nlanes(sim); i++) {
        const Lane *l = sim_lane(sim, i);
        double *r = rec->r[i] + (size_t)rec->k * NMOUNT;
        for (int m = 0; m < NMOUNT; m++) {
            double p = rec->passive[i][m];
            /* without motion any setting gives no force: call it passive */
            r[m] = fabs(p) > 0 ? 1 + l->u_cmd[m] / p : 1;
        }
        lane_passive(sim, l, rec->passive[i]);
    }
    Sensors s;
    sim_sensors(sim, sim_lane(sim, 0), &s);
    memcpy(rec->road + (size_t)++rec->k * NWHEEL, s.road, sizeof s.road);
    return 0;
}

static void record_free(Record *rec)
{
    free(rec->road);
    for (int i = 0; i < SIM_MAX_LANES; i++) free(rec->r[i]);
}

int bound_lane_axes(const char *list, unsigned *mask, char *err, size_t errlen)
{
    char buf[64], *rest = buf;
    *mask = 0;
    if (strlen(list) >= sizeof buf) return snprintf(err, errlen, "\"%.40s...\": heave, pitch, roll, comma-separated", list), -1;
    snprintf(buf, sizeof buf, "%s", list);
    for (char *tok; (tok = strsep(&rest, ","));) {
        int a = 0;
        while (a < BOUND_NAXES && strcmp(tok, axis_name[a])) a++;
        if (a == BOUND_NAXES) return snprintf(err, errlen, "\"%s\": \"%s\" is not an axis (heave, pitch, roll)", list, tok), -1;
        *mask |= 1u << a;
    }
    return 0;
}

/* A lane's figures in the order of bound.h. */
static void lane_figures(Sim *sim, int lane, double fig[BOUND_NFIG])
{
    MetricsResult r;
    metrics_result(&sim_lane(sim, lane)->metrics, &r);
    for (int a = 0; a < BOUND_NAXES; a++) fig[a] = r.rms[a], fig[BOUND_NAXES + a] = r.wrms[a];
}

/* The objective of a lane's result against the passive one (bound.h). */
static double lane_objective(Sim *sim, int lane, int ref, const BoundLaneCfg *cfg)
{
    double v[BOUND_NFIG], base[BOUND_NFIG], j = 0;
    int n = 0;
    lane_figures(sim, lane, v);
    lane_figures(sim, ref, base);
    for (int f = 0; f < BOUND_NFIG; f++)
        if (bound_counts(cfg->axes, cfg->iso, f, base)) j += v[f] / base[f], n++;
    return n ? j / n : NAN;
}

/* The lanes of the controllers cfg->below names into lanes (at most
 * SIM_MAX_LANES); their number, or -1 with a message naming the one that
 * is not in the run. */
static int below_lanes(Sim *sim, const char *list, int lanes[SIM_MAX_LANES], char *err, size_t errlen)
{
    char buf[512], *rest = buf;
    int n = 0;
    if (strlen(list) >= sizeof buf) return snprintf(err, errlen, "--below \"%.40s...\": too long a list", list), -1;
    snprintf(buf, sizeof buf, "%s", list);
    for (char *tok; (tok = strsep(&rest, ","));) {
        int i = 0;
        while (i < sim_nlanes(sim) && strcmp(sim_lane(sim, i)->ctrl->name, tok)) i++;
        if (i == sim_nlanes(sim) || n == SIM_MAX_LANES) {
            int len = snprintf(err, errlen, "--below %s: \"%s\" is not a controller of the run (it has", list, tok);
            for (int l = 0; l < sim_nlanes(sim) && len > 0 && (size_t)len < errlen; l++)
                len += snprintf(err + len, errlen - (size_t)len, "%s %s", l ? "," : "", sim_lane(sim, l)->ctrl->name);
            if (len > 0 && (size_t)len < errlen) snprintf(err + len, errlen - (size_t)len, ")");
            return -1;
        }
        lanes[n++] = i;
    }
    return n;
}

/* Each counted figure's ceiling: the lowest of the named lanes', less the
 * margin. */
static void below_ceilings(Sim *sim, const BoundLaneCfg *cfg, const int *lanes, int n, const double base[BOUND_NFIG],
                           double ceiling[BOUND_NFIG])
{
    for (int f = 0; f < BOUND_NFIG; f++) {
        ceiling[f] = 0;
        if (!bound_counts(cfg->axes, cfg->iso, f, base)) continue;
        double low = INFINITY, fig[BOUND_NFIG];
        for (int i = 0; i < n; i++) {
            lane_figures(sim, lanes[i], fig);
            low = fmin(low, fig[f]);
        }
        ceiling[f] = (1 - cfg->margin / 100) * low;
    }
}

/* Each start's short budget; with one start there is none. */
static int scout_iterations(const BoundLaneCfg *cfg, int nstarts)
{
    return nstarts > 1 ? cfg->max_iter / SCOUT_SHARE : 0;
}

static int fail(char *err, size_t errlen, int status, const char *msg)
{
    snprintf(err, errlen, "%s", msg);
    return status;
}

/* The replay's figures into rep; 1 when they meet every ceiling. */
static int ceilings_met(const BoundLane *bl, double rep[BOUND_NFIG])
{
    int met = 1;
    lane_figures(bl->sim, bl->lane, rep);
    for (int f = 0; f < BOUND_NFIG; f++)
        if (bl->ceiling[f] > 0) met &= rep[f] <= (1 + BOUND_CEILING_TOL) * bl->ceiling[f];
    return met;
}

/* The replay's own figures in its result: the solve, and the shares. */
static void bound_emit(void *ud, Emit *e)
{
    BoundLane *bl = ud;
    double pred, rep;
    bound_lane_objective(bl, &pred, &rep);
    e->open(e, "bound", 0);
    e->num(e, "objective_predicted", pred);
    e->num(e, "objective_replayed", rep);
    e->str(e, "start", bl->start[bl->winner]);
    e->num(e, "objective_start", bl->j_ctrl[bl->winner]);
    e->boolean(e, "tracks_tied", bl->tied);
    e->num(e, "scout_iterations", scout_iterations(&bl->cfg, bl->nstarts));
    e->open(e, "starts", 1);
    for (int i = 0; i < bl->nstarts; i++) {
        e->open(e, NULL, 0);
        e->str(e, "controller", bl->start[i]);
        e->num(e, "objective_controller", bl->j_ctrl[i]);
        e->num(e, "objective_scout", bl->scout[i].j);
        e->num(e, "solve_cpu_s", bl->scout[i].cpu_s);
        e->close(e);
    }
    e->close(e);
    e->num(e, "grid_ms", (double)bl->grid * sim_scenario(bl->sim)->dt * 1e3);
    e->num(e, "multipliers", (double)bl->nvars);
    e->num(e, "iterations", bl->info.iterations);
    e->num(e, "evaluations", (double)bl->info.evaluations);
    e->num(e, "solve_cpu_s", bl->info.cpu_s);
    e->str(e, "solver_status", bound_status_text(bl->info.status));
    e->boolean(e, "iso", bl->cfg.iso);
    e->open(e, "axes", 1);
    for (int a = 0; a < BOUND_NAXES; a++)
        if (bl->cfg.axes >> a & 1) e->str(e, NULL, axis_name[a]);
    e->close(e);
    /* (passive - controller) / (passive - bound), per axis */
    MetricsResult p, b;
    int ref = sim_passive_lane(bl->sim);
    metrics_result(&sim_lane(bl->sim, ref)->metrics, &p);
    metrics_result(&sim_lane(bl->sim, bl->lane)->metrics, &b);
    e->open(e, "share", 1);
    for (int i = 0; i < sim_nlanes(bl->sim); i++) {
        if (i == ref || i == bl->lane) continue;
        MetricsResult c;
        metrics_result(&sim_lane(bl->sim, i)->metrics, &c);
        e->open(e, NULL, 0);
        e->str(e, "controller", sim_lane(bl->sim, i)->ctrl->name);
        for (int f = 0; f < BOUND_NFIG; f++) {
            int a = f % BOUND_NAXES;
            double pv = f < BOUND_NAXES ? p.rms[a] : p.wrms[a], cv = f < BOUND_NAXES ? c.rms[a] : c.wrms[a];
            double bv = f < BOUND_NAXES ? b.rms[a] : b.wrms[a];
            e->num(e, axis_name[f], pv - bv > BOUND_ROUND_OFF ? (pv - cv) / (pv - bv) : NAN);
        }
        e->close(e);
    }
    e->close(e);
    if (bl->cfg.below) {
        double rep[BOUND_NFIG];
        e->open(e, "ceilings", 0);
        e->open(e, "below", 1);
        for (int i = 0; i < bl->nbelow; i++) e->str(e, NULL, sim_lane(bl->sim, bl->below[i])->ctrl->name);
        e->close(e);
        e->num(e, "margin_pct", bl->cfg.margin);
        e->boolean(e, "met", ceilings_met(bl, rep));
        e->open(e, "figures", 1);
        for (int f = 0; f < BOUND_NFIG; f++) {
            if (bl->ceiling[f] == 0) continue;
            e->open(e, NULL, 0);
            e->str(e, "figure", axis_name[f]);
            e->num(e, "ceiling", bl->ceiling[f]);
            e->num(e, "predicted", bl->info.fig[f]);
            e->num(e, "replayed", rep[f]);
            e->close(e);
        }
        e->close(e);
        e->close(e);
    }
    e->close(e);
}

int bound_lane_attach(Run *run, const BoundLaneCfg *cfg, BoundLane **out, char *err, size_t errlen)
{
    Scenario *scn = run_scenario(run);
    Record rec = { 0 };
    Bound *b = NULL;
    double *r = NULL, *x[BOUND_LANE_MAX_STARTS] = { NULL };
    BoundLane *bl = calloc(1, sizeof *bl);
    int rc;
    *out = NULL;
    assert(cfg->starts >= 1 && cfg->starts <= BOUND_LANE_MAX_STARTS);
    if (!bl) return fail(err, errlen, EXIT_SCRIPT, "out of memory");
    bl->cfg = *cfg;
    if (bound_check_actuator(&scn->actuator, err, errlen)) {
        rc = EXIT_INPUT;
        goto done;
    }
    double steps = cfg->grid_ms > 0 ? cfg->grid_ms * 1e-3 / scn->dt : 1;
    bl->grid = lround(steps);
    if (bl->grid < 1 || fabs(steps - (double)bl->grid) > 1e-9 * steps) {
        snprintf(err, errlen, "--grid %g: the control interval must be a whole number of steps of dt = %g ms",
                 cfg->grid_ms, scn->dt * 1e3);
        rc = EXIT_INPUT;
        goto done;
    }
    int has_passive = 0;
    for (int i = 0; i < scn->ncontrollers; i++) has_passive |= strcmp(scn->controllers[i], "passive") == 0;
    if (!has_passive && scenario_add_controller(scn, "passive", err, errlen)) {
        rc = EXIT_INPUT;
        goto done;
    }
    if ((rc = run_rebuild(run, err, errlen))) goto done;

    /* the first run: the road and what every controller did on it */
    Sim *sim = run_sim(run);
    if (cfg->below && (bl->nbelow = below_lanes(sim, cfg->below, bl->below, err, errlen)) < 0) {
        rc = EXIT_INPUT;
        goto done;
    }
    rec.n = lround(scn->duration / scn->dt);
    rec.road = malloc(sizeof(double) * NWHEEL * (size_t)(rec.n + 1));
    for (int i = 0; i < sim_nlanes(sim); i++) {
        rec.r[i] = malloc(sizeof(double) * NMOUNT * (size_t)rec.n);
        if (!rec.r[i]) break;
        lane_passive(sim, sim_lane(sim, i), rec.passive[i]);
    }
    if (!rec.road || (sim_nlanes(sim) && !rec.r[sim_nlanes(sim) - 1])) {
        rc = fail(err, errlen, EXIT_SCRIPT, "out of memory recording the road");
        goto done;
    }
    Sensors s0;
    sim_sensors(sim, sim_lane(sim, 0), &s0);
    memcpy(rec.road, s0.road, sizeof s0.road);
    if (!cfg->quiet) fprintf(stderr, "cablab bound: running the controllers on the road\n");
    if ((rc = run_to_end(run, record_row, &rec))) {
        snprintf(err, errlen, "%s", sim_error(sim));
        goto done;
    }

    /* the starts: the controllers of the lowest objectives, best first */
    int ref = sim_passive_lane(sim);
    double base[BOUND_NFIG], jl[SIM_MAX_LANES];
    lane_figures(sim, ref, base);
    for (int i = 0; i < sim_nlanes(sim); i++) jl[i] = lane_objective(sim, i, ref, cfg);
    if (bl->nbelow) below_ceilings(sim, cfg, bl->below, bl->nbelow, base, bl->ceiling);
    for (int i = 0; i < sim_nlanes(sim); i++) {
        if (sim_lane(sim, i)->fallback && i != ref) continue;
        int at = bl->nstarts;
        while (at > 0 && jl[i] < bl->j_ctrl[at - 1]) at--;
        if (at >= cfg->starts) continue;
        int last = bl->nstarts < cfg->starts ? bl->nstarts++ : cfg->starts - 1;
        memmove(bl->start_lane + at + 1, bl->start_lane + at, sizeof(int) * (size_t)(last - at));
        memmove(bl->j_ctrl + at + 1, bl->j_ctrl + at, sizeof(double) * (size_t)(last - at));
        bl->start_lane[at] = i;
        bl->j_ctrl[at] = jl[i];
    }
    for (int i = 0; i < bl->nstarts; i++)
        snprintf(bl->start[i], sizeof bl->start[i], "%s", sim_lane(sim, bl->start_lane[i])->ctrl->name);

    char berr[256];
    BoundSpec spec = { .model = sim_model(sim), .act = scn->actuator, .plant = BOUND_NONLINEAR, .dt = scn->dt,
                       .nsteps = rec.n, .road = rec.road, .grid = bl->grid, .iso = cfg->iso, .axes = cfg->axes };
    /* sample k is taken at (k + 1) dt; metrics count t >= settle - dt / 2 */
    spec.first = lround(ceil(scn->settle / scn->dt - 1.5));
    if (spec.first < 0) spec.first = 0;
    memcpy(spec.base, base, sizeof base);
    memcpy(spec.ceiling, bl->ceiling, sizeof bl->ceiling);
    if (!(b = bound_new(&spec, berr, sizeof berr))) {
        rc = fail(err, errlen, EXIT_INPUT, berr);
        goto done;
    }
    bl->nint = bound_intervals(b);
    bl->tied = bound_tied(b);
    bl->nvars = bound_nvars(b);
    r = malloc(sizeof(double) * NMOUNT * (size_t)bl->nint);
    for (int i = 0; i < bl->nstarts; i++)
        if (!(x[i] = malloc(sizeof(double) * (size_t)bound_nvars(b)))) break;
    if (!r || !x[bl->nstarts - 1]) {
        rc = fail(err, errlen, EXIT_SCRIPT, "out of memory");
        goto done;
    }
    double lo, hi;
    bound_box(&spec, &lo, &hi);
    for (int i = 0; i < bl->nstarts; i++) {
        const double *ri = rec.r[bl->start_lane[i]];
        for (long j = 0; j < bl->nint; j++)
            for (int m = 0; m < NMOUNT; m++) {
                double sum = 0;
                long k0 = j * bl->grid, k1 = k0 + bl->grid < rec.n ? k0 + bl->grid : rec.n;
                for (long k = k0; k < k1; k++) sum += fmin(hi, fmax(lo, ri[(size_t)k * NMOUNT + m]));
                r[j * NMOUNT + m] = sum / (double)(k1 - k0);
            }
        bound_variables(b, r, x[i]);
    }
    int scout = scout_iterations(cfg, bl->nstarts);
    if (!cfg->quiet && bl->nbelow) {
        fprintf(stderr, "cablab bound: ceilings %g %% below the lowest of %s:", cfg->margin, cfg->below);
        for (int f = 0, any = 0; f < BOUND_NFIG; f++)
            if (bl->ceiling[f] > 0) fprintf(stderr, "%s %s %.4f", any++ ? "," : "", axis_name[f], bl->ceiling[f]);
        fputc('\n', stderr);
    }
    if (!cfg->quiet) {
        fprintf(stderr, "cablab bound: %ld multipliers (%g ms grid%s) from the schedules of", bound_nvars(b),
                (double)bl->grid * scn->dt * 1e3, bl->tied ? ", left and right tied" : "");
        for (int i = 0; i < bl->nstarts; i++) fprintf(stderr, "%s %s (J %.4f)", i ? "," : "", bl->start[i], bl->j_ctrl[i]);
        if (bl->nstarts > 1) fprintf(stderr, ", %d Ipopt iterations each, then the best", scout);
        fprintf(stderr, " up to %d iterations\n", cfg->max_iter);
    }
    BoundSolveCfg sc = { cfg->max_iter, BOUND_TOL };
    bl->winner = bound_solve_starts(b, x, bl->nstarts, &sc, scout, bl->scout, &bl->info);
    if (bl->winner < 0) {
        rc = fail(err, errlen, EXIT_SIM, "the optimiser could not start (no starting schedule simulates)");
        goto done;
    }
    if (!cfg->quiet) {
        if (bl->nstarts > 1)
            for (int i = 0; i < bl->nstarts; i++)
                fprintf(stderr, "cablab bound: from %s J %.4f -> %.4f in %d iterations (%.1f s CPU)%s\n", bl->start[i],
                        bl->scout[i].j_start, bl->scout[i].j, bl->scout[i].iterations, bl->scout[i].cpu_s,
                        bl->scout[i].over > BOUND_CEILING_TOL ? ", ceilings missed" : "");
        fprintf(stderr, "cablab bound: from %s J %.4f -> %.4f in %d iterations (%ld simulations, %.1f s CPU in all)\n",
                bl->start[bl->winner], bl->info.j_start, bl->info.j, bl->info.iterations, bl->info.evaluations,
                bl->info.cpu_s);
    }
    bound_schedule(b, x[bl->winner], r);

    /* the replay: the same scenario from t = 0, the schedule one more lane */
    if ((rc = run_rebuild(run, err, errlen))) goto done;
    bl->sim = run_sim(run);
    Ctrl *c = bound_replay_new(r, bl->nint, bl->grid, bound_emit, bl);
    if (!c || (bl->lane = sim_add_lane(bl->sim, c)) < 0) {
        ctrl_free(c);
        rc = fail(err, errlen, EXIT_INPUT, "no room for one more lane: the scenario lists too many controllers");
        goto done;
    }
    *out = bl;
    bl = NULL;
    rc = EXIT_OK;
done:
    bound_free(b);
    free(r);
    for (int i = 0; i < BOUND_LANE_MAX_STARTS; i++) free(x[i]);
    record_free(&rec);
    free(bl);
    return rc;
}

void bound_lane_free(BoundLane *bl) { free(bl); }

void bound_lane_objective(const BoundLane *bl, double *predicted, double *replayed)
{
    *predicted = bl->info.j;
    *replayed = lane_objective(bl->sim, bl->lane, sim_passive_lane(bl->sim), &bl->cfg);
}

void bound_lane_print(FILE *f, BoundLane *bl)
{
    double pred, rep;
    bound_lane_objective(bl, &pred, &rep);
    char axes[64] = "";
    for (int a = 0; a < BOUND_NAXES; a++)
        if (bl->cfg.axes >> a & 1) snprintf(axes + strlen(axes), sizeof axes - strlen(axes), "%s%s", axes[0] ? "," : "", axis_name[a]);
    fprintf(f, "\nbound: J = %.4f replayed, %.4f predicted (mean of rms / passive over %s%s); from %s (%.4f),\n"
               "       %ld multipliers on a %g ms grid%s, %d Ipopt iterations (%s), %.1f s CPU\n",
            rep, pred, axes, bl->cfg.iso ? " and their ISO 2631 weighted" : "", bl->start[bl->winner],
            bl->j_ctrl[bl->winner], bl->nvars,
            (double)bl->grid * sim_scenario(bl->sim)->dt * 1e3, bl->tied ? " (left and right tied)" : "",
            bl->info.iterations, bound_status_text(bl->info.status), bl->info.cpu_s);
    if (bl->nstarts > 1) {
        fprintf(f, "starts (J after %d iterations each):", scout_iterations(&bl->cfg, bl->nstarts));
        for (int i = 0; i < bl->nstarts; i++) fprintf(f, "%s %s %.4f", i ? "," : "", bl->start[i], bl->scout[i].j);
        fputc('\n', f);
    }
    int ref = sim_passive_lane(bl->sim), nf = bl->cfg.iso ? BOUND_NFIG : BOUND_NAXES;
    MetricsResult p, b;
    metrics_result(&sim_lane(bl->sim, ref)->metrics, &p);
    metrics_result(&sim_lane(bl->sim, bl->lane)->metrics, &b);
    fprintf(f, "share of the possible reduction, (passive - controller) / (passive - bound):\n  %-14s", "");
    for (int k = 0; k < nf; k++) fprintf(f, " %9s", axis_name[k]);
    fputc('\n', f);
    for (int i = 0; i < sim_nlanes(bl->sim); i++) {
        if (i == ref || i == bl->lane) continue;
        MetricsResult c;
        metrics_result(&sim_lane(bl->sim, i)->metrics, &c);
        fprintf(f, "  %-14.14s", sim_lane(bl->sim, i)->ctrl->name);
        for (int k = 0; k < nf; k++) {
            int a = k % BOUND_NAXES;
            double pv = k < BOUND_NAXES ? p.rms[a] : p.wrms[a], cv = k < BOUND_NAXES ? c.rms[a] : c.wrms[a];
            double bv = k < BOUND_NAXES ? b.rms[a] : b.wrms[a];
            if (pv - bv > BOUND_ROUND_OFF) fprintf(f, " %8.0f%%", 100 * (pv - cv) / (pv - bv));
            else fprintf(f, " %9s", "-");
        }
        fputc('\n', f);
    }
    if (!bl->cfg.below) return;
    double fig[BOUND_NFIG];
    int met = ceilings_met(bl, fig);
    fprintf(f, "ceilings, %g %% below the lowest of %s on each figure J counts:\n", bl->cfg.margin, bl->cfg.below);
    for (int k = 0; k < BOUND_NFIG; k++)
        if (bl->ceiling[k] > 0)
            fprintf(f, "  %-9s at most %.4f: the bound %.4f (%+.1f %%)\n", axis_name[k], bl->ceiling[k], fig[k],
                    100 * (fig[k] / bl->ceiling[k] - 1));
    fprintf(f, "  %s\n", met ? "all met: a damper schedule does that on this road"
                             : "not all met: no schedule the solve found does that on this road");
}

