/*
 * cmd_tune.c -- `cablab tune`: find a controller's gains by minimising the
 * ride objective on a scenario's road, and write them as Lua.
 *
 * The objective compares the controller's RMS cab acceleration with the
 * references' on the same road, axis by axis (heave, pitch, roll).  With
 * several references (--reference A,B) each axis takes the lowest of
 * their RMS, so that J < 1 with "max" beats every one of them on every
 * axis, not just the one that is best overall.  --iso adds the ISO 2631-1
 * weighted heave (Wk), pitch and roll (We), each against the passive
 * truck: what a driver feels, not only what the accelerometer reads.
 * "mean" is J = the mean of the ratios, "max" the worst of them, which
 * will not buy one axis with another.  J = 1 is the reference (passive by
 * default), lower is better.  With --seeds N every figure is the RMS
 * over N roads (the scenario's seed and the ones after it), so the gains
 * fit the road's statistics rather than one stretch of it.  --axes keeps
 * J to some of the axes: what a controller can reach on one axis when the
 * others are let go is the edge of the trade-off it makes between them.
 * GSL's Nelder-Mead simplex (nmsimplex2) searches in log space, so every
 * gain stays positive and the steps are relative.
 *
 * Nelder-Mead is sequential: each step depends on the last.  What it does
 * not need in order is known before it starts: the reference runs and the
 * first simplex (the start point and one vertex per parameter), so these
 * are simulated at once on the machine's cores (sweep_pool, -j) and kept;
 * the search then reads them in its own order, counting each as one
 * evaluation as if it had run there, so -j changes the time and nothing
 * else.  Without --trust the whole search runs in one contained process
 * (run_guarded), which may start no other: the batch then runs there, one
 * simulation after the other, a few of the search's evaluations.
 *
 * What the search found (TuneResult) is the contained process's reply:
 * the parent writes the Lua table and the --json document from it, after
 * the process has ended well, so a search that died or was refused leaves
 * no half of either.  The document's figures are named as the metrics
 * schema names them (rms.heave, iso2631.heave_wk), its fields listed in
 * the tables doc_json and fig_json that its writer walks.
 */
#include <assert.h>
#include <errno.h>
#include <gsl/gsl_multimin.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "afile.h"
#include "builtin.h"
#include "cli.h"
#include "json.h"
#include "metrics.h"
#include "run.h"
#include "sweep.h"

#define MAX_PARAMS 12
#define MAX_FIELD 16         /* entries of a tuned field: a built-in vector has 3, a plugin's a few */
#define MAX_SETS 64
#define INITIAL_STEP 0.5     /* in log space: the first simplex spans x0.6 .. x1.65 */
#define FAILED_J 1e3         /* objective of a point whose simulation failed */
#define REF_EPS 1e-9         /* a reference RMS below this is round-off, not motion */
#define MAX_JOBS 1024        /* as run's -j */
#define MAX_REFS 4           /* --reference A,B,...: a handful of rivals, not a sweep */
#define MAX_SEEDS 100        /* --seeds: roads a point is judged on */
#define TEXT_(x) #x
#define TEXT(x) TEXT_(x)     /* a number above as the usage prints it */

/* The figures J compares, in this order in every array below: the RMS of
 * the three cab axes, then (with --iso) their ISO 2631-1 weighted RMS;
 * each is the metrics schema's row at its offset (fig_field). */
#define NFIG (2 * METRICS_NAXES)
static const char *const fig_name[NFIG] = { "heave", "pitch", "roll", "heave Wk", "pitch We", "roll We" };
static const size_t fig_offset[NFIG] = {
    offsetof(MetricsResult, rms[METRICS_HEAVE]),  offsetof(MetricsResult, rms[METRICS_PITCH]),
    offsetof(MetricsResult, rms[METRICS_ROLL]),   offsetof(MetricsResult, wrms[METRICS_HEAVE]),
    offsetof(MetricsResult, wrms[METRICS_PITCH]), offsetof(MetricsResult, wrms[METRICS_ROLL]),
};
#define ISO_TEXT "and ISO 2631 weighted / passive"   /* what --iso adds to J */

static const char usage[] =
    "usage: cablab tune SCENARIO --controller NAME [--param PATH[=VALUE]]...\n"
    "                   [--objective mean|max] [--reference NAME[,NAME]...] [--iso]\n"
    "                   [--axes AXIS[,AXIS]...] [--evaluations N] [--seeds N]\n"
    "                   [--set KEY=VALUE]... [--out FILE] [--json] [-j N] [--trust]\n"
    "\n"
    "Tunes a controller on the scenario's road by Nelder-Mead (GSL nmsimplex2),\n"
    "minimising J over the ratios rms / rms_ref of the cab heave, pitch and\n"
    "roll acceleration (1 = the reference, passive by default): their mean,\n"
    "or with --objective max the worst of them.  Gains are searched in log\n"
    "space (they stay positive).  The result is printed as a Lua table for\n"
    "the controller's section of a scenario, e.g.\n"
    "`pid = require \"gains.class_a_pid\"`.\n"
    "\n"
    "  --controller N   pid, fuzzy_pid, mpc, or a plugin such as plugins/skyhook.lua\n"
    "  --param P[=V]    a field to tune (a whole vector is tuned entry by entry);\n"
    "                   defaults: pid and fuzzy_pid kp, kd; mpc q_acc, q_vel, r.\n"
    "                   Plugin parameters need a start value: skyhook.c_sky=5000\n"
    "  --objective O    mean (default) or max of the ratios\n"
    "  --reference R    the controllers the ratios compare with (default passive),\n"
    "                   up to " TEXT(MAX_REFS) ", comma-separated: each axis takes the lowest RMS\n"
    "                   of them, so with plugins/skyhook.lua,plugins/lqr.lua and\n"
    "                   max, J < 1 beats both on every axis\n"
    "  --iso            the ISO 2631 weighted heave (Wk), pitch and roll (We) enter\n"
    "                   J too, each as a ratio to the passive truck's\n"
    "  --axes A         the axes J counts, of heave, pitch and roll (default all\n"
    "                   three; with --iso their weighted figures alike): e.g.\n"
    "                   --axes heave shows how far heave alone can go\n"
    "  --evaluations N  points to try (default 80)\n"
    "  --seeds N        judge every point on N roads, the scenario's road.seed and\n"
    "                   the N - 1 after it, by the RMS over all of them (default 1):\n"
    "                   gains that fit one stretch of road may not fit the next\n"
    "  --set K=V        scenario overrides, e.g. duration=20 to tune faster\n"
    "  --out FILE       write the Lua table there (atomically) instead of stdout\n"
    "  --json           print one JSON document instead of the Lua table (with\n"
    "                   --out the table still goes to FILE): J, the start and\n"
    "                   tuned value of each field, each figure of the tuned\n"
    "                   controller, passive and the references (docs/cli.md)\n"
    "  -j N             simulations at a time for the references and the first\n"
    "                   simplex, one process each (default: every core); without\n"
    "                   --trust the search runs in one contained process, and they\n"
    "                   run one after the other there\n"
    "  --trust          full Lua libraries for the scenario and plugins\n"
    "                   (docs/security.md)\n"
    "  -h, --help       this text\n";

/* One tuned scalar: entry `index` of the field result.field[field]. */
typedef struct Param {
    int field, index;
    double value;
} Param;

/* A tuned field, whole: a number (n 1) or a vector, with its untuned
 * (zero) entries as they were. */
typedef struct TunedField {
    char path[96];
    int n;
    double start[MAX_FIELD], tuned[MAX_FIELD];
} TunedField;

/* A point simulated ahead, in log space, and what became of it. */
typedef struct Ahead {
    double x[MAX_PARAMS];
    double fig[NFIG];
    int ok;
    char err[512];
} Ahead;

/* What the search found: the contained process's reply (no pointers), from
 * which the parent writes the Lua table and the document. */
typedef struct TuneResult {
    char scenario[128];          /* the scenario's name */
    double duration;
    double j0, best;             /* J at the start, and the lowest seen */
    int evals, failed;           /* points tried; of them, simulations that failed */
    TunedField field[MAX_PARAMS];
    int nfield;
    double fig[NFIG];            /* the tuned controller's figures at the best J */
    double ref_fig[MAX_REFS + 1][NFIG];   /* what each of Tune.ref[] scored */
    double base[NFIG];           /* the denominators of J's ratios */
    int base_from[NFIG];         /* the index in ref[] each one came from */
} TuneResult;

typedef struct Tune {
    Run *run;
    const char *name;
    char refbuf[1024];           /* --reference, split at its commas */
    const char *ref[MAX_REFS + 1];  /* the references, then passive if it is none of them */
    int nref, nruns;             /* references; runs of ref[] (nref, or nref + 1) */
    int passive;                 /* index of passive in ref[] */
    int nfig;                    /* figures in J: the RMS, and the ISO ones with --iso */
    unsigned axes;               /* bit a: axis a (and its ISO figure) counts in J */
    char axes_text[64];          /* "heave, pitch and roll", for stderr and the file */
    char jdef[1200];             /* "rms / min(rms_a, rms_b) per axis", for stderr and the file */
    Param p[MAX_PARAMS];
    int np;
    int max_evals;
    int seeds, seed0;            /* --seeds, and the first road's seed */
    int worst;                 /* objective: 1 max of the ratios, 0 their mean */
    Progress progress;         /* the search's evaluations, on a terminal */
    double best_x[MAX_PARAMS];   /* the parameters of the best J seen */
    char err[512];
    Ahead ahead[MAX_PARAMS + 1];  /* the first simplex, simulated in parallel */
    int nahead;
    TuneResult res;
    /* the rest of the command line, as cli_parse leaves it */
    const char *scenario, *out, *reference;
    char *params[MAX_PARAMS], *sets[MAX_SETS];
    int nparams, nsets, jobs, iso, trust, json;
} Tune;

/* The current values of the field at path (built-in sections only). */
static int field_values(const Scenario *s, const char *path, double *v, int *n)
{
    char sec[64];
    const char *dot = strchr(path, '.');
    if (!dot || (size_t)(dot - path) >= sizeof sec) return -1;
    memcpy(sec, path, (size_t)(dot - path));
    sec[dot - path] = 0;
    const ScenarioSection *ss = scenario_section(sec);
    const Field *f = ss ? field_find(ss->fields, dot + 1) : NULL;
    if (!f || (f->kind != FIELD_NUM && f->kind != FIELD_VEC)) return -1;
    *n = f->kind == FIELD_VEC ? f->n : 1;
    memcpy(v, (const char *)s + ss->offset + f->offset, sizeof(double) * (size_t)*n);
    return 0;
}

/* The field at path in t->res, added (with its start values v[n]) when it
 * is not there yet; its index, or -1 when there is no room. */
static int tuned_field(Tune *t, const char *path, const double *v, int n)
{
    TuneResult *r = &t->res;
    for (int f = 0; f < r->nfield; f++)
        if (strcmp(r->field[f].path, path) == 0) return f;
    if (r->nfield == MAX_PARAMS) return -1;
    TunedField *tf = &r->field[r->nfield];
    snprintf(tf->path, sizeof tf->path, "%s", path);
    tf->n = n;
    memcpy(tf->start, v, sizeof(double) * (size_t)n);
    memcpy(tf->tuned, v, sizeof(double) * (size_t)n);
    return r->nfield++;
}

static int add_param(Tune *t, const char *spec)
{
    char path[96];
    double v[MAX_FIELD];
    int n = 1;
    const char *eq = strchr(spec, '=');
    size_t len = eq ? (size_t)(eq - spec) : strlen(spec);
    if (len >= sizeof path) return cli_fail("tune", "--param %s: name too long", spec);
    memcpy(path, spec, len);
    path[len] = 0;
    if (eq) {
        /* P=V, or P=V1,V2,V3 for a vector field: the start, set first */
        char text[256], *save = NULL;
        snprintf(text, sizeof text, "%s", eq + 1);
        n = 0;
        for (char *tok = strtok_r(text, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
            if (n == MAX_FIELD) return cli_fail("tune", "--param %s: too many numbers", path);
            if (cli_number("tune", "--param", tok, 1e-12, 1e12, &v[n++])) return EXIT_INPUT;
        }
        int want = n;
        double cur[MAX_FIELD];
        if (field_values(run_scenario(t->run), path, cur, &want) == 0 && want != n)
            return cli_fail("tune", "--param %s takes %d numbers (e.g. %s=%s), got %d", path, want, path,
                            want == 3 ? "6000,1500,3000" : "1", n);
        if (n > 1 && script_set_text(run_script(t->run), run_scenario(t->run), spec, t->err, sizeof t->err))
            return cli_fail("tune", "%s", t->err);
    } else if (field_values(run_scenario(t->run), path, v, &n)) {
        return cli_fail("tune", "--param %s: not a numeric field (give plugin parameters a start value, P=V)", path);
    }
    int field = tuned_field(t, path, v, n);
    for (int i = 0; i < n; i++) {
        if (t->np == MAX_PARAMS || field < 0) return cli_fail("tune", "at most %d tuned numbers", MAX_PARAMS);
        if (!(v[i] > 0)) continue;     /* a zero gain stays off: log space cannot start there */
        t->p[t->np++] = (Param){ field, i, v[i] };
    }
    return 0;
}

/* Splits --reference A,B,... into t->ref, adds passive when it is none of
 * them (the ISO ratios and the document compare with it) and names J's
 * denominators in t->jdef.  An empty entry or too many
 * is refused, naming the flag. */
static int set_references(Tune *t, const char *list)
{
    if (strlen(list) >= sizeof t->refbuf) return cli_fail("tune", "--reference: a list of %zu characters at most", sizeof t->refbuf - 1);
    snprintf(t->refbuf, sizeof t->refbuf, "%s", list);
    t->passive = -1;
    char *rest = t->refbuf;
    for (char *s; (s = strsep(&rest, ","));) {
        if (!*s) return cli_fail("tune", "--reference \"%s\": an empty name (give A,B,... with one comma between)", list);
        if (t->nref == MAX_REFS) return cli_fail("tune", "--reference \"%s\": at most %d controllers", list, MAX_REFS);
        if (scenario_ctrl_check(s, t->err, sizeof t->err)) return cli_fail("tune", "--reference: %s", t->err);
        if (strcmp(s, "passive") == 0) t->passive = t->nref;
        t->ref[t->nref++] = s;
    }
    t->nruns = t->nref;
    if (t->passive < 0) t->ref[t->passive = t->nruns++] = "passive";
    /* fits: refbuf's characters, and under 10 more for each of MAX_REFS names */
    int used = snprintf(t->jdef, sizeof t->jdef, "rms / %s", t->nref > 1 ? "min(" : "");
    for (int k = 0; k < t->nref; k++) used += snprintf(t->jdef + used, sizeof t->jdef - (size_t)used, "%srms_%s", k ? ", " : "", t->ref[k]);
    if (t->nref > 1) snprintf(t->jdef + used, sizeof t->jdef - (size_t)used, ") per axis");
    return 0;
}

/* The denominators of the ratios, once the references have run: for each
 * axis the lowest RMS of the references (and which one it was), for the
 * ISO figures the passive truck's; for every figure, in J or not. */
static void set_base(Tune *t)
{
    TuneResult *r = &t->res;
    for (int a = 0; a < NFIG; a++) {
        int from = a < METRICS_NAXES ? 0 : t->passive;
        for (int k = 1; a < METRICS_NAXES && k < t->nref; k++)
            if (r->ref_fig[k][a] < r->ref_fig[from][a]) from = k;
        r->base_from[a] = from;
        r->base[a] = r->ref_fig[from][a];
    }
}

/* Field f's values at the current parameters (t->p[].value) into v. */
static void field_now(const Tune *t, int f, double *v)
{
    const TunedField *tf = &t->res.field[f];
    memcpy(v, tf->start, sizeof(double) * (size_t)tf->n);
    for (int i = 0; i < t->np; i++)
        if (t->p[i].field == f) v[t->p[i].index] = t->p[i].value;
}

/* Writes the parameters into the scenario, each field whole (through the
 * script, so plugin parameters work too), to the digits of a double: the
 * values that run are those the result reports. */
static int apply(Tune *t)
{
    for (int f = 0; f < t->res.nfield; f++) {
        const TunedField *tf = &t->res.field[f];
        char set[96 + 1 + MAX_FIELD * 25];   /* path=, and each %.17g with its comma */
        double v[MAX_FIELD];
        int used = snprintf(set, sizeof set, "%s=", tf->path);
        field_now(t, f, v);
        for (int k = 0; k < tf->n; k++) used += snprintf(set + used, sizeof set - (size_t)used, "%s%.17g", k ? "," : "", v[k]);
        if (script_set_text(run_script(t->run), run_scenario(t->run), set, t->err, sizeof t->err)) return -1;
    }
    return 0;
}

/* The metrics schema's row of figure f (fig_offset): its group and key. */
static const MetricsField *fig_field(int f)
{
    const MetricsField *m = metrics_fields;
    while (m->key && m->offset != fig_offset[f]) m++;
    assert(m->key);      /* fig_offset holds offsets of MetricsResult's rows */
    return m;
}

/* Runs the scenario with one controller (with the current parameters when
 * it is the tuned one); fig[NFIG] out, the ISO figures whether J counts
 * them or not (they cost nothing more). */
static int simulate(Tune *t, const char *name, int tuned, double fig[NFIG])
{
    Scenario *scn = run_scenario(t->run);
    double sum2[NFIG] = { 0 };
    int rc = 0;
    scn->ncontrollers = 0;
    if (scenario_add_controller(scn, name, t->err, sizeof t->err)) return -1;
    if (tuned && apply(t)) return -1;
    /* the RMS over every road: the root of the mean square of each */
    for (int k = 0; k < t->seeds && !rc; k++) {
        MetricsResult r;
        scn->road.seed = t->seed0 + k;
        if (run_rebuild(t->run, t->err, sizeof t->err) || run_to_end(t->run, NULL, NULL)) {
            if (sim_error(run_sim(t->run))[0]) snprintf(t->err, sizeof t->err, "%s", sim_error(run_sim(t->run)));
            rc = -1;
            break;
        }
        metrics_result(&sim_lane(run_sim(t->run), 0)->metrics, &r);
        for (int f = 0; f < NFIG; f++) {
            double v = metrics_value(fig_field(f), &r);
            sum2[f] += v * v;
        }
    }
    scn->road.seed = t->seed0;
    for (int f = 0; f < NFIG && !rc; f++) fig[f] = sqrt(sum2[f] / t->seeds);
    return rc;
}

/* The point x if it was simulated ahead, else NULL. */
static const Ahead *ahead_of(const Tune *t, const gsl_vector *x)
{
    for (int k = 0; k < t->nahead; k++) {
        int same = 1;
        for (int i = 0; i < t->np && same; i++) same = t->ahead[k].x[i] == gsl_vector_get(x, (size_t)i);
        if (same) return &t->ahead[k];
    }
    return NULL;
}

/* The tuned controller's figures at the current parameters, simulated or
 * as simulated ahead. */
static int evaluate(Tune *t, const gsl_vector *x, double fig[NFIG])
{
    const Ahead *a = ahead_of(t, x);
    if (!a) return simulate(t, t->name, 1, fig);
    if (!a->ok) return snprintf(t->err, sizeof t->err, "%s", a->err), -1;
    memcpy(fig, a->fig, sizeof a->fig);
    return 0;
}

/* Whether figure a enters J: it is one of J's figures (the ISO ones with
 * --iso), its axis is one of --axes and the reference moved on it (a bump across both tracks has no roll). */
static int counts(const Tune *t, int a)
{
    return a < t->nfig && (t->axes >> (a % METRICS_NAXES) & 1) && t->res.base[a] >= REF_EPS;
}

/* --axes heave,roll into t->axes and the words J's description uses. */
static int set_axes(Tune *t, const char *list)
{
    char buf[64];
    if (strlen(list) >= sizeof buf) return cli_fail("tune", "--axes \"%s\": heave, pitch, roll, comma-separated", list);
    snprintf(buf, sizeof buf, "%s", list);
    t->axes = 0;
    char *rest = buf;
    for (char *tok; (tok = strsep(&rest, ","));) {
        int a = 0;
        while (a < METRICS_NAXES && strcmp(tok, fig_name[a])) a++;
        if (a == METRICS_NAXES)
            return cli_fail("tune", "--axes \"%s\": \"%s\" is not an axis (heave, pitch, roll, comma-separated)", list, tok);
        t->axes |= 1u << a;
    }
    int n = 0, left = 0;
    for (int a = 0; a < METRICS_NAXES; a++) left += t->axes >> a & 1;
    t->axes_text[0] = '\0';
    for (int a = 0; a < METRICS_NAXES; a++) {
        if (!(t->axes >> a & 1)) continue;
        size_t used = strlen(t->axes_text);
        snprintf(t->axes_text + used, sizeof t->axes_text - used, "%s%s", n == 0 ? "" : left == 1 ? " and " : ", ",
                 fig_name[a]);
        n++, left--;
    }
    return 0;
}

static double objective(const gsl_vector *x, void *ctx)
{
    Tune *t = ctx;
    double fig[NFIG];
    for (int i = 0; i < t->np; i++) t->p[i].value = exp(gsl_vector_get(x, (size_t)i));
    if (t->res.evals >= t->max_evals) return t->res.best + 1;   /* spent: no more simulations */
    t->res.evals++;
    if (evaluate(t, x, fig)) {
        t->res.failed++;
        return FAILED_J;     /* a diverged or refused point is simply bad */
    }
    double j = 0;
    int axes = 0;
    for (int a = 0; a < t->nfig; a++) {
        if (!counts(t, a)) continue;
        double ratio = fig[a] / t->res.base[a];
        j = t->worst ? fmax(j, ratio) : j + ratio;
        axes++;
    }
    if (!t->worst && axes) j /= axes;
    if (j < t->res.best) {
        t->res.best = j;
        for (int i = 0; i < t->np; i++) t->best_x[i] = t->p[i].value;
        memcpy(t->res.fig, fig, sizeof t->res.fig);
    }
    char best[64];
    snprintf(best, sizeof best, "best J = %.4f", t->res.best);
    progress_update(&t->progress, t->res.evals, t->max_evals, best);
    return j;
}

/* Jobs 0 .. nruns - 1 of the batch are the references, job nruns + k the
 * point ahead[k]; the figures go back as hex floats, exactly. */
static int batch_job(void *ud, long job, FILE *out)
{
    Tune *t = ud;
    double fig[NFIG];
    int tuned = job >= t->nruns;
    if (tuned)
        for (int i = 0; i < t->np; i++) t->p[i].value = exp(t->ahead[job - t->nruns].x[i]);
    if (simulate(t, tuned ? t->name : t->ref[job], tuned, fig)) {
        fputs(t->err, out);
        return EXIT_SIM;
    }
    for (int a = 0; a < NFIG; a++) fprintf(out, "%a ", fig[a]);
    return EXIT_OK;
}

static int batch_done(void *ud, long job, int status, const char *out, size_t len)
{
    Tune *t = ud;
    int tuned = job >= t->nruns;
    Ahead *a = tuned ? &t->ahead[job - t->nruns] : NULL;
    double *fig = a ? a->fig : t->res.ref_fig[job];
    int ok = status == EXIT_OK, used = 0;
    const char *p = out;
    for (int k = 0; k < NFIG && ok; k++, p += used) ok = sscanf(p, "%la %n", &fig[k], &used) == 1;
    /* a process that died wrote nothing: say so rather than nothing */
    const char *why = ok ? "" : len ? out : "the simulation's process ended without a result";
    int whylen = len && !ok ? (int)len : (int)strlen(why);
    if (a) {
        snprintf(a->err, sizeof a->err, "%.*s", whylen, why);
        a->ok = ok;
        return 0;
    }
    if (!ok)    /* without every reference there is nothing to compare */
        snprintf(t->err, sizeof t->err, "reference %s: %.*s", t->ref[job], whylen, why);
    return ok ? 0 : -1;
}

/* The batch in this process, one job after the other, handed back as the
 * pool hands it: a contained process may start no other (contain.h), and
 * the batch is a few of the search's evaluations.  0, or batch_done's -1. */
static int batch_here(Tune *t, Progress *progress)
{
    long n = t->nruns + t->nahead;
    for (long k = 0; k < n; k++) {
        char *buf = NULL;
        size_t len = 0;
        FILE *f = open_memstream(&buf, &len);
        if (!f) return snprintf(t->err, sizeof t->err, "out of memory"), -1;
        int status = batch_job(t, k, f);
        fclose(f);
        progress_update(progress, k + 1, n, NULL);
        int stop = batch_done(t, k, status, buf, len);
        free(buf);
        if (stop) return stop;
        t->err[0] = '\0';    /* a point's failure is its own (batch_done kept it) */
    }
    return 0;
}

/* The references and the points the search starts with, as nmsimplex2
 * makes them: x0 (evaluated twice, for J at the start and by the
 * minimiser's set), then x0 with step_i added to entry i, as many as the
 * evaluation cap will ask for.  Returns -1 when a reference failed. */
static int simulate_ahead(Tune *t, const gsl_vector *x, const gsl_vector *step, int jobs)
{
    int nvertices = t->max_evals - 2 < t->np ? t->max_evals - 2 : t->np;
    t->nahead = 1 + (nvertices > 0 ? nvertices : 0);
    for (int k = 0; k < t->nahead; k++)
        for (int i = 0; i < t->np; i++)
            t->ahead[k].x[i] = gsl_vector_get(x, (size_t)i) + (k == i + 1 ? gsl_vector_get(step, (size_t)i) : 0);
    t->err[0] = '\0';
    Progress progress;
    progress_begin(&progress, "tune", "simulation");
    int rc = contain_board ? batch_here(t, &progress)
                           : sweep_pool(jobs, t->nruns + t->nahead, batch_job, batch_done, t, &progress);
    progress_end(&progress);
    if (rc && !t->err[0])
        snprintf(t->err, sizeof t->err, "starting the simulations: %s", strerror(errno));
    return t->err[0] ? -1 : 0;
}

/* The Lua table of the tuned fields (each field once, whole), headed by
 * the command that found them so that it can be run again. */
static void write_lua(FILE *f, const Tune *t, int argc, char **argv)
{
    const TuneResult *r = &t->res;
    char date[32];
    time_t now = time(NULL);
    strftime(date, sizeof date, "%Y-%m-%d", localtime(&now));
    fprintf(f, "-- Gains for %s found on %s by\n--   cablab", t->name, date);
    for (int i = 0; i < argc; i++) fprintf(f, " %s", argv[i]);
    fputc('\n', f);
    if (t->seeds > 1)
        fprintf(f, "-- (%d points, each on %d roads of %g s).", r->evals, t->seeds, r->duration);
    else
        fprintf(f, "-- (%d simulations of %g s).", r->evals, r->duration);
    fprintf(f, "  Objective J = %s over %s of\n", t->worst ? "the largest" : "the mean", t->axes_text);
    fprintf(f, "-- %s of the cab acceleration%s%s: %.4f at the start, %.4f tuned.\n", t->jdef,
            t->nfig > METRICS_NAXES ? ",\n-- " : "", t->nfig > METRICS_NAXES ? ISO_TEXT : "", r->j0, r->best);
    fprintf(f, "return {\n");
    for (int i = 0; i < r->nfield; i++) {
        const TunedField *tf = &r->field[i];
        fprintf(f, "  %s = %s", strchr(tf->path, '.') + 1, tf->n > 1 ? "{ " : "");
        for (int k = 0; k < tf->n; k++) fprintf(f, "%s%.5g", k ? ", " : "", tf->tuned[k]);
        fprintf(f, "%s,\n", tf->n > 1 ? " }" : "");
    }
    fprintf(f, "}\n");
}

/* ---- the --json document ------------------------------------------------ */

/* A number, or an array for a vector field. */
static void json_values(Json *j, const double *v, int n)
{
    if (n == 1) {
        json_num(j, v[0]);
        return;
    }
    json_array(j);
    for (int k = 0; k < n; k++) json_num(j, v[k]);
    json_end(j);
}

static void d_version(Json *j, const Tune *t) { (void)t, json_str(j, CABLAB_VERSION); }
static void d_scn_name(Json *j, const Tune *t) { json_str(j, t->res.scenario); }
static void d_scn_file(Json *j, const Tune *t) { json_str(j, t->scenario); }
static void d_duration(Json *j, const Tune *t) { json_num(j, t->res.duration); }
static void d_controller(Json *j, const Tune *t) { json_str(j, t->name); }
static void d_kind(Json *j, const Tune *t) { json_str(j, t->worst ? "max" : "mean"); }
static void d_iso(Json *j, const Tune *t) { json_bool(j, t->nfig > METRICS_NAXES); }
static void d_seeds(Json *j, const Tune *t) { json_int(j, t->seeds); }
static void d_j0(Json *j, const Tune *t) { json_num(j, t->res.j0); }
static void d_best(Json *j, const Tune *t) { json_num(j, t->res.best); }
static void d_evals(Json *j, const Tune *t) { json_int(j, t->res.evals); }
static void d_failed(Json *j, const Tune *t) { json_int(j, t->res.failed); }

/* An array of the n strings s. */
static void json_strings(Json *j, const char *const *s, int n)
{
    json_array(j);
    for (int i = 0; i < n; i++) json_str(j, s[i]);
    json_end(j);
}

static void d_overrides(Json *j, const Tune *t) { json_strings(j, (const char *const *)t->sets, t->nsets); }
static void d_references(Json *j, const Tune *t) { json_strings(j, t->ref, t->nref); }

static void d_axes(Json *j, const Tune *t)
{
    json_array(j);
    for (int a = 0; a < METRICS_NAXES; a++)
        if (t->axes >> a & 1) json_str(j, fig_name[a]);
    json_end(j);
}

static void d_params(Json *j, const Tune *t)
{
    json_array(j);
    for (int i = 0; i < t->res.nfield; i++) {
        const TunedField *tf = &t->res.field[i];
        json_object(j);
        json_kstr(j, "path", tf->path);
        json_key(j, "start");
        json_values(j, tf->start, tf->n);
        json_key(j, "tuned");
        json_values(j, tf->tuned, tf->n);
        json_end(j);
    }
    json_end(j);
}

/* What the document says of figure f. */
static void f_tuned(Json *j, const Tune *t, int f) { json_num(j, t->res.fig[f]); }
static void f_passive(Json *j, const Tune *t, int f) { json_num(j, t->res.ref_fig[t->passive][f]); }
static void f_best_ref(Json *j, const Tune *t, int f) { json_str(j, t->ref[t->res.base_from[f]]); }
static void f_in_j(Json *j, const Tune *t, int f) { json_bool(j, counts(t, f)); }

static void f_ratio(Json *j, const Tune *t, int f)
{
    json_num(j, t->res.base[f] >= REF_EPS ? t->res.fig[f] / t->res.base[f] : NAN);
}

static void f_references(Json *j, const Tune *t, int f)
{
    json_array(j);
    for (int k = 0; k < t->nref; k++) json_num(j, t->res.ref_fig[k][f]);
    json_end(j);
}

/* The object of each figure, under "figures", GROUP, KEY (the metrics
 * schema's names): these fields, in this order. */
static const struct {
    const char *key;
    void (*write)(Json *j, const Tune *t, int f);
} fig_json[] = {
    { "tuned", f_tuned },           { "passive", f_passive }, { "references", f_references },
    { "best_reference", f_best_ref }, { "ratio", f_ratio },   { "in_j", f_in_j },
};

static void d_figures(Json *j, const Tune *t)
{
    const char *group = NULL;
    json_object(j);
    for (int f = 0; f < NFIG; f++) {
        const MetricsField *m = fig_field(f);
        if (!group || strcmp(group, m->group)) {
            if (group) json_end(j);
            json_key(j, group = m->group);
            json_object(j);
        }
        json_key(j, m->key);
        json_object(j);
        for (size_t k = 0; k < sizeof fig_json / sizeof fig_json[0]; k++) {
            json_key(j, fig_json[k].key);
            fig_json[k].write(j, t, f);
        }
        json_end(j);
    }
    json_end(j);
    json_end(j);
}

/* The document, top to bottom: a row's group (NULL: the top level) is an
 * object of its own, its rows together. */
static const struct {
    const char *group, *key;
    void (*write)(Json *j, const Tune *t);
} doc_json[] = {
    { NULL, "cablab", d_version },
    { "scenario", "name", d_scn_name },
    { "scenario", "file", d_scn_file },
    { "scenario", "duration", d_duration },
    { "scenario", "overrides", d_overrides },
    { NULL, "controller", d_controller },
    { "objective", "kind", d_kind },
    { "objective", "axes", d_axes },
    { "objective", "iso", d_iso },
    { "objective", "references", d_references },
    { "objective", "seeds", d_seeds },
    { NULL, "j_start", d_j0 },
    { NULL, "j_tuned", d_best },
    { NULL, "simulations", d_evals },
    { NULL, "failed", d_failed },
    { NULL, "params", d_params },
    { NULL, "figures", d_figures },
};

static void write_json(FILE *f, const Tune *t)
{
    Json j;
    const char *group = NULL;
    json_init(&j, f);
    json_object(&j);
    for (size_t k = 0; k < sizeof doc_json / sizeof doc_json[0]; k++) {
        const char *g = doc_json[k].group;
        if (group && (!g || strcmp(g, group))) json_end(&j);
        if (g && (!group || strcmp(g, group))) {
            json_key(&j, g);
            json_object(&j);
        }
        group = g;
        json_key(&j, doc_json[k].key);
        doc_json[k].write(&j, t);
    }
    if (group) json_end(&j);
    json_end(&j);
    fputc('\n', f);
}

static int axes_opt(const char *cmd, const CliOpt *opt, char *const *vals, void *at)
{
    (void)cmd, (void)opt;
    return set_axes(at, vals[0]);
}

static int objective_opt(const char *cmd, const CliOpt *opt, char *const *vals, void *at)
{
    (void)opt;
    if (strcmp(vals[0], "mean") && strcmp(vals[0], "max"))
        return cli_fail(cmd, "--objective: mean or max, not \"%s\"", vals[0]);
    ((Tune *)at)->worst = strcmp(vals[0], "max") == 0;
    return 0;
}

static const CliOpt options[] = {
    { "scenario", CLI_STR, .off = offsetof(Tune, scenario) },
    { "--iso", CLI_FLAG, .off = offsetof(Tune, iso) },
    { "--controller", CLI_STR, .off = offsetof(Tune, name) },
    { "--out", CLI_STR, .off = offsetof(Tune, out) },
    { "--json", CLI_FLAG, .off = offsetof(Tune, json) },
    { "--reference", CLI_STR, .off = offsetof(Tune, reference) },
    { "--axes", CLI_CALL, .call = axes_opt },
    { "--objective", CLI_CALL, .call = objective_opt },
    { "--param", CLI_LIST, .off = offsetof(Tune, params), .max = MAX_PARAMS, .count = offsetof(Tune, nparams) },
    { "--set", CLI_LIST, .off = offsetof(Tune, sets), .max = MAX_SETS, .count = offsetof(Tune, nsets) },
    { "--evaluations", CLI_INT, .off = offsetof(Tune, max_evals), .lo = 2, .hi = 1e6 },
    { "--seeds", CLI_WHOLE, .off = offsetof(Tune, seeds), .lo = 1, .hi = MAX_SEEDS },
    { "-j", CLI_INT, .off = offsetof(Tune, jobs), .lo = 1, .hi = MAX_JOBS },
    { "--trust", CLI_FLAG, .off = offsetof(Tune, trust) },
    { .kind = CLI_END },
};

/* The search as its contained process (run_guarded) sees it; its reply
 * is the TuneResult. */
typedef struct TuneJob {
    Tune *t;
    ScriptOpts opts;
} TuneJob;

static int tune_body(void *ud, void *reply)
{
    TuneJob *job = ud;
    Tune *t = job->t;
    int rc;
    rc = run_open(&t->run, t->scenario, &job->opts, t->sets, t->nsets, t->err, sizeof t->err);
    if (!rc && !run_sim(t->run)) {
        snprintf(t->err, sizeof t->err, "%s is a program, not a scenario table: nothing to tune", t->scenario);
        rc = EXIT_INPUT;
    }
    if (rc) {
        fprintf(stderr, "cablab tune: %s\n", t->err);
        goto done;
    }
    t->seed0 = run_scenario(t->run)->road.seed;
    /* without --param, the controller's own defaults */
    const Builtin *b = t->nparams ? NULL : builtin_find(t->name);
    if (!t->nparams && !(b && b->tunable && b->tunable[0])) {
        rc = b ? cli_fail("tune", "%s has no gains to tune", t->name)
               : cli_fail("tune", "name the parameters of %s and their start values with --param, "
                          "e.g. --param skyhook.c_sky=5000", t->name);
        goto done;
    }
    for (int i = 0; i < t->nparams; i++)
        if ((rc = add_param(t, t->params[i]))) goto done;
    for (int i = 0; b && b->tunable[i] && i < MAX_PARAMS; i++)
        if ((rc = add_param(t, b->tunable[i]))) goto done;
    if (t->np == 0) {
        rc = cli_fail("tune", "no positive parameter to tune");
        goto done;
    }
    gsl_multimin_fminimizer *mm = gsl_multimin_fminimizer_alloc(gsl_multimin_fminimizer_nmsimplex2, (size_t)t->np);
    gsl_vector *x = gsl_vector_alloc((size_t)t->np), *step = gsl_vector_alloc((size_t)t->np);
    gsl_multimin_function fn = { objective, (size_t)t->np, t };
    for (int i = 0; i < t->np; i++) gsl_vector_set(x, (size_t)i, log(t->p[i].value));
    gsl_vector_set_all(step, INITIAL_STEP);
    t->res.best = INFINITY;
    if (simulate_ahead(t, x, step, t->jobs)) {
        fprintf(stderr, "cablab tune: %s\n", t->err);
        rc = EXIT_SIM;
        goto done_min;
    }
    set_base(t);
    fprintf(stderr, "cablab tune: J = %s over %s of %s%s%s\n", t->worst ? "the largest" : "the mean", t->axes_text, t->jdef,
            t->nfig > METRICS_NAXES ? " " : "", t->nfig > METRICS_NAXES ? ISO_TEXT : "");
    progress_begin(&t->progress, "tune", "evaluation");
    t->res.j0 = objective(x, t);
    if (t->res.j0 >= FAILED_J) {
        progress_end(&t->progress);
        fprintf(stderr, "cablab tune: the starting point does not run: %s\n", t->err);
        rc = EXIT_INPUT;
        goto done_min;
    }
    gsl_multimin_fminimizer_set(mm, &fn, x, step);
    while (t->res.evals < t->max_evals && gsl_multimin_fminimizer_iterate(mm) == GSL_SUCCESS)
        if (gsl_multimin_test_size(gsl_multimin_fminimizer_size(mm), 1e-3) == GSL_SUCCESS) break;
    progress_end(&t->progress);
    for (int a = 0; a < t->nfig; a++) {
        char ratio[32] = "not in J: no motion";
        if (counts(t, a)) snprintf(ratio, sizeof ratio, "x%.3f", t->res.fig[a] / t->res.base[a]);
        else if (!(t->axes >> (a % METRICS_NAXES) & 1)) snprintf(ratio, sizeof ratio, "not in J: --axes");
        fprintf(stderr, "cablab tune: %-8s  %s %.4f  best reference %.4f (%s)  %s\n", fig_name[a], t->name,
                t->res.fig[a], t->res.base[a], t->ref[t->res.base_from[a]], ratio);
    }
    if (t->res.failed)
        fprintf(stderr, "cablab tune: %d of %d simulations failed (last: %s)\n", t->res.failed, t->res.evals, t->err);
    for (int i = 0; i < t->np; i++) t->p[i].value = t->best_x[i];
    for (int f = 0; f < t->res.nfield; f++) field_now(t, f, t->res.field[f].tuned);
    snprintf(t->res.scenario, sizeof t->res.scenario, "%s", run_scenario(t->run)->name);
    t->res.duration = run_scenario(t->run)->duration;
done_min:
    gsl_multimin_fminimizer_free(mm);
    gsl_vector_free(x);
    gsl_vector_free(step);
    if (rc) goto done;

    *(TuneResult *)reply = t->res;
done:
    run_free(t->run);
    return rc;
}

int cmd_tune(int argc, char **argv)
{
    static Tune t;
    int rc;
    ScriptOpts opts;

    memset(&t, 0, sizeof t);
    t.max_evals = 80;
    t.seeds = 1;
    t.reference = "passive";
    t.jobs = sweep_cores();
    set_axes(&t, "heave,pitch,roll");
    script_opts_default(&opts);
    if ((rc = cli_parse("tune", usage, options, argc, argv, &t))) return rc == CLI_HELPED ? EXIT_OK : rc;
    t.nfig = t.iso ? NFIG : METRICS_NAXES;
    opts.trust = t.trust;
    if (t.json) opts.print = script_print_stderr;     /* stdout is the document */
    if (!t.scenario || !t.name)
        return cli_fail("tune", "which %s? e.g. cablab tune scenarios/paper_class_a.lua --controller pid",
                        t.scenario ? "controller (--controller NAME)" : t.name ? "scenario" : "scenario and controller");
    if (scenario_ctrl_check(t.name, t.err, sizeof t.err)) return cli_fail("tune", "--controller: %s", t.err);
    if ((rc = set_references(&t, t.reference))) return rc;
    /* the output first: a search of minutes must not end in "cannot write here" */
    AFile af;
    FILE *outf = NULL;
    if (t.out && cli_same_file(t.out, t.scenario))
        return cli_fail("tune", "--out %s: that is the scenario, an input of the search", t.out);
    if (t.out && !(outf = afile_open(&af, t.out, t.err, sizeof t.err))) {
        fprintf(stderr, "cablab tune: %s\n", t.err);
        return EXIT_INPUT;
    }

    TuneJob job = { &t, opts };
    TuneResult r;
    char err[512];       /* not t.err: the search's own, with --trust in this process */
    rc = run_guarded(&opts, tune_body, &job, &r, sizeof r, err, sizeof err);
    if (*err) fprintf(stderr, "cablab tune: %s\n", err);
    if (rc) {     /* the search failed or its process died: no file, no document */
        if (outf) afile_abort(&af);
        return rc;
    }
    t.res = r;
    if (outf) {
        write_lua(outf, &t, argc, argv);
        if (afile_commit(&af, t.err, sizeof t.err)) {
            fprintf(stderr, "cablab tune: %s\n", t.err);
            return EXIT_INPUT;
        }
        fprintf(stderr, "cablab tune: wrote %s (J %.4f -> %.4f)\n", t.out, r.j0, r.best);
    }
    if (t.json) write_json(stdout, &t);
    else if (!outf) write_lua(stdout, &t, argc, argv);
    return EXIT_OK;
}
