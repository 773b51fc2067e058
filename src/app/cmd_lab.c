/*
 * cmd_lab.c -- `cablab lab N`: where a lab starts, and its answer key.
 *
 * The labs are the table of lab_table.c.  `cablab lab N` prints the
 * handout, the scenario and the first commands; `--answers` runs every
 * step in this process, through the same command functions a user calls,
 * prints what they print, and then the step's key: the expected answer
 * and why, from the numbers of the run (its --json document, run first
 * where the command has one) and of its baseline's run.  So the key is
 * computed, never stored: after a teacher changes the lab's scenario, or
 * passes --set (given to every step that runs the lab's scenario, and its
 * vehicle settings to `modes`), the key follows.  The closing figure of
 * each lab is its last step, drawn when --plot names a file.  Lab 5's rule
 * surface is drawn here, from the fuzzy system of the lab's scenario.
 */
#include <assert.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "fuzzy.h"
#include "lab.h"
#include "pid.h"
#include "plot.h"
#include "run.h"

static int cmd_surface(int argc, char **argv);

/* The commands a step may run; json: it has a --json document. */
static const struct {
    const char *name;
    int (*run)(int argc, char **argv);
    int json;
} step_commands[] = {
    { "run", cmd_run, 1 },   { "modes", cmd_modes, 1 }, { "road", cmd_road, 1 },         { "frf", cmd_frf, 1 },
    { "psd", cmd_psd, 1 },   { "tune", cmd_tune, 1 },   { "surface", cmd_surface, 0 }, { "terms", lab_cmd_terms, 0 },
};

static const char usage[] =
    "usage: cablab lab N [--answers [--plot FILE]] [--set KEY=VALUE]...\n"
    "\n"
    "Lab N of the course (1-7): prints its handout, its scenario and the\n"
    "commands to start with.  --answers runs every question's command and\n"
    "prints the answer key, computed by the program now: each question's\n"
    "output, then its expected answer and why, from the numbers of the run.\n"
    "Change the lab's scenario, or pass --set (to every question that runs\n"
    "the scenario; its vehicle.* settings also to `modes`), and the key\n"
    "follows.  --plot FILE also draws the lab's closing figure (.png, .svg\n"
    "or .pdf).\n"
    "\n"
    "  --answers       compute and print the answer key\n"
    "  --plot FILE     with --answers: the figure the student should have made\n"
    "  --set K=V       a scenario override for the key, e.g. vehicle.cab_mass=1100\n"
    "  -h, --help      this text\n";

/* ---- what the keys read ------------------------------------------------- */

/* Width of the key's lines, and the indent of their continuations. */
#define KEY_WIDTH 100
#define KEY_INDENT 10

static void key_line(const char *label, const char *fmt, va_list ap)
{
    char text[4096];
    vsnprintf(text, sizeof text, fmt, ap);
    int col = printf("%-*s", KEY_INDENT, label);
    for (const char *w = text; *w;) {
        size_t n = strcspn(w, " ");
        if (col > KEY_INDENT && col + (int)n + 1 > KEY_WIDTH) col = printf("\n%*s", KEY_INDENT, "") - 1;
        else if (col > KEY_INDENT) col += printf(" ");
        col += printf("%.*s", (int)n, w);
        w += n + strspn(w + n, " ");
    }
    printf("\n");
}

void lab_expect(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    key_line("expected:", fmt, ap);
    va_end(ap);
}

void lab_why(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    key_line("why:", fmt, ap);
    va_end(ap);
}

const Jv *lab_lane(const LabRun *r, const char *ctrl)
{
    const Jv *res = jv_get(&r->json, "results");
    for (int i = 0; res && res->t == JV_ARR && i < res->n; i++) {
        const char *name = jv_str(&res->items[i], "controller");
        if (name && strcmp(name, ctrl) == 0) return &res->items[i];
    }
    return NULL;
}

double lab_num(const LabRun *r, const char *ctrl, const char *path)
{
    const Jv *v = r ? lab_lane(r, ctrl) : NULL;
    char key[64];
    for (const char *p = path; v && *p;) {
        size_t n = strcspn(p, ".");
        snprintf(key, sizeof key, "%.*s", (int)n, p);
        v = jv_get(v, key);
        p += n + (p[n] == '.');
    }
    return v && (v->t == JV_NUM || v->t == JV_BOOL) ? v->num : NAN;
}

/* ---- running a step ------------------------------------------------------- */

/* The whole of file f as a string (its owner frees it); NULL when out of memory. */
static char *slurp(FILE *f)
{
    long n = ftell(f);
    char *s = n >= 0 ? malloc((size_t)n + 1) : NULL;
    rewind(f);
    if (s) s[fread(s, 1, (size_t)n, f)] = '\0';
    return s;
}

/* Runs fn with stdout and stderr each into a temporary file, whose text is
 * then *out and *err (the caller's to free).  The status of fn, or
 * EXIT_INPUT with a message when the files could not be made. */
static int capture(int (*fn)(int, char **), int argc, char **argv, char **out, char **err)
{
    FILE *f[2] = { tmpfile(), tmpfile() };
    int saved[2] = { -1, -1 }, rc = EXIT_INPUT;
    *out = *err = NULL;
    fflush(stdout);
    fflush(stderr);
    for (int k = 0; k < 2; k++)
        if (!f[k] || (saved[k] = dup(k + 1)) < 0 || dup2(fileno(f[k]), k + 1) < 0) goto restore;
    rc = fn(argc, argv);
restore:
    fflush(stdout);
    fflush(stderr);
    for (int k = 0; k < 2; k++)
        if (saved[k] >= 0) {
            dup2(saved[k], k + 1);
            close(saved[k]);
        }
    if (f[0] && f[1] && saved[1] >= 0) {
        fseek(f[0], 0, SEEK_END);
        fseek(f[1], 0, SEEK_END);
        *out = slurp(f[0]);
        *err = slurp(f[1]);
    }
    if (!*out || !*err) {
        fprintf(stderr, "cablab lab: no room for a question's output (a temporary file or memory)\n");
        rc = EXIT_INPUT;
    }
    for (int k = 0; k < 2; k++)
        if (f[k]) fclose(f[k]);
    return rc;
}

static int is_figure(const LabStep *st)
{
    for (int k = 0; st->args[k]; k++)
        if (strcmp(st->args[k], "@P") == 0) return 1;
    return 0;
}

/* What a step's arguments expand from. */
typedef struct StepEnv {
    const Lab *lab;
    const char *data, *plot;
    char *const *sets;       /* the teacher's */
    int nsets;
    const LabRun *runs;      /* the steps before */
} StepEnv;

/* Room in a step's argv: its own words, the teacher's sets, what "@TN"
 * adds (a tuned controller's few vectors), --json and the NULL. */
#define STEP_ARGV (LAB_STEP_MAX_ARGS + 2 * CLI_MAX_SETS + 2 * 8 + 2)

static void add_arg(LabRun *r, int *argc, const char *fmt, ...) __attribute__((format(printf, 3, 4)));

/* Appends one argument to r->argv (a copy; NULL when out of memory, which
 * step_argv checks). */
static void add_arg(LabRun *r, int *argc, const char *fmt, ...)
{
    char buf[1200];
    va_list ap;
    assert(*argc < STEP_ARGV - 2);
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    r->argv[(*argc)++] = strdup(buf);
}

/* The lab's scenario with the assignments sets.  0, or a status with a message. */
static int load_lab(const StepEnv *e, char *const *sets, int nsets, Scenario *scn, char *err, size_t errlen)
{
    char path[1200];
    Script *script = NULL;
    ScriptOpts opts;
    script_opts_default(&opts);
    snprintf(path, sizeof path, "%s/%s", e->data, e->lab->scenario);
    int rc = run_load(path, &opts, sets, nsets, &script, scn, err, errlen);
    script_free(script);
    return rc;
}

/* "KEY=@xF": F times KEY's value in the lab's scenario with the teacher's
 * sets.  0, or a status with a message. */
static int scale_arg(const StepEnv *e, const char *arg, LabRun *r, int *argc)
{
    char key[128], err[512];
    const char *at = strstr(arg, "=@x");
    snprintf(key, sizeof key, "%.*s", (int)(at - arg), arg);
    Scenario scn;
    int rc = load_lab(e, e->sets, e->nsets, &scn, err, sizeof err);
    const char *dot = strchr(key, '.');
    char name[64];
    snprintf(name, sizeof name, "%.*s", dot ? (int)(dot - key) : 0, key);
    const ScenarioSection *sec = scenario_section(name);
    const Field *fd = sec ? field_find(sec->fields, dot ? dot + 1 : key) : NULL;
    double v = fd && !rc ? field_get_num(fd, (const char *)&scn + sec->offset) : NAN;
    if (rc || isnan(v)) {
        fprintf(stderr, "cablab lab: %s: %s\n", arg, rc ? err : "no such number in the scenario");
        return rc ? rc : EXIT_INPUT;
    }
    add_arg(r, argc, "%s=%.6g", key, v * atof(at + 3));
    return 0;
}

/* "@TN": the fields step N's tune found (its --json "params"), as --set
 * pairs, a vector's entries comma-separated, to the 5 digits of the Lua
 * table a student copies them from. */
static void tuned_args(const StepEnv *e, int n, LabRun *r, int *argc)
{
    assert(n >= 1 && n <= LAB_MAX_STEPS && e->runs[n - 1].argv);   /* a tune that ran before */
    const Jv *p = jv_get(&e->runs[n - 1].json, "params");
    for (int i = 0; p && p->t == JV_ARR && i < p->n; i++) {
        const char *path = jv_str(&p->items[i], "path");
        const Jv *v = jv_get(&p->items[i], "tuned");
        char vals[512] = "";
        for (int k = 0; v && v->t == JV_ARR && k < v->n; k++)
            snprintf(vals + strlen(vals), sizeof vals - strlen(vals), "%s%.5g", k ? "," : "", v->items[k].num);
        if (v && v->t == JV_NUM) snprintf(vals, sizeof vals, "%.5g", v->num);
        if (!path || !*vals) continue;
        add_arg(r, argc, "--set");
        add_arg(r, argc, "%s=%s", path, vals);
    }
}

/* Expands step st into r->argv.  0, or a status with a message. */
static int step_argv(const StepEnv *e, const LabStep *st, LabRun *r)
{
    int argc = 0, rc = 0;
    r->argv = calloc(STEP_ARGV, sizeof(char *));
    if (!r->argv) return EXIT_INPUT;
    add_arg(r, &argc, "%s", st->args[0]);
    /* the teacher's sets before the question's own, so that the last --set,
     * the question's, wins */
    for (int k = 0; k < e->nsets && st->sets != LAB_SETS_NONE; k++) {
        if (st->sets == LAB_SETS_VEHICLE && strncmp(e->sets[k], "vehicle.", 8) != 0) continue;
        add_arg(r, &argc, "--set");
        add_arg(r, &argc, "%s", e->sets[k]);
    }
    for (int k = 1; st->args[k] && !rc; k++) {
        const char *a = st->args[k];
        if (strcmp(a, "@S") == 0) add_arg(r, &argc, "%s/%s", e->data, e->lab->scenario);
        else if (strncmp(a, "@D/", 3) == 0) add_arg(r, &argc, "%s/%s", e->data, a + 3);
        else if (strcmp(a, "@P") == 0) add_arg(r, &argc, "%s", e->plot);
        else if (strncmp(a, "@T", 2) == 0) tuned_args(e, atoi(a + 2), r, &argc);
        else if (strstr(a, "=@x")) rc = scale_arg(e, a, r, &argc);
        else add_arg(r, &argc, "%s", a);
    }
    for (int k = 0; k < argc; k++)
        if (!r->argv[k]) rc = EXIT_INPUT;
    return rc;
}

/* The lab's scenario with the step's --set values, for its key (which
 * prints NAN for what it cannot read when this fails). */
static void step_scenario(const StepEnv *e, LabRun *r)
{
    char *sets[STEP_ARGV / 2], err[512];
    int n = 0;
    for (int k = 0; r->argv[k] && r->argv[k + 1]; k++)
        if (strcmp(r->argv[k], "--set") == 0) sets[n++] = r->argv[k + 1];
    r->has_scn = load_lab(e, sets, n, &r->scn, err, sizeof err) == 0;
    if (!r->has_scn) fprintf(stderr, "cablab lab: the key reads the scenario: %s\n", err);
}

/* Runs one step: its heading (the question and every --set it runs with),
 * the command, what it prints, and its key.  Returns the command's status. */
static int lab_step(const StepEnv *e, const LabStep *st, LabRun *r)
{
    int rc = step_argv(e, st, r), argc = 0;
    if (rc) return rc;
    char **argv = r->argv;
    while (argv[argc]) argc++;
    int nsets = 0;
    printf("\n== %s", st->question);
    for (int k = 0; k + 1 < argc; k++)
        if (strcmp(argv[k], "--set") == 0) printf("%s%s", nsets++ ? ", " : " (", argv[k + 1]);
    printf("%s\n", nsets ? ")" : "");
    /* surface and terms are no commands of their own: say what they compute */
    const char *what = strcmp(argv[0], "surface") == 0 ? "# fuzzy inference of the scenario's fuzzy_pid over (e, ec):"
                       : strcmp(argv[0], "terms") == 0 ? "# the scenario's fuzzy_pid lane, counted over its terms:"
                                                       : NULL;
    printf("%s", what ? what : "$ cablab");
    for (int k = what ? 1 : 0; k < argc; k++) printf(" %s", argv[k]);
    printf("\n");
    size_t c = 0;
    while (c < sizeof step_commands / sizeof step_commands[0] && strcmp(argv[0], step_commands[c].name)) c++;
    assert(c < sizeof step_commands / sizeof step_commands[0]);
    int (*fn)(int, char **) = step_commands[c].run;
    if (st->key && step_commands[c].json && !st->text) {
        char *out, *err;
        argv[argc] = "--json";
        rc = capture(fn, argc + 1, argv, &out, &err);
        argv[argc] = NULL;
        if (!rc && jv_read(out, &r->json)) {
            fprintf(stderr, "cablab lab: %s --json printed no JSON document\n", argv[0]);
            rc = EXIT_INPUT;
        }
        if (rc) fputs(err ? err : "", stderr);
        free(out);
        free(err);
        if (rc) return rc;
    }
    rc = capture(fn, argc, argv, &r->out, &r->err);
    fputs(r->out ? r->out : "", stdout);
    fputs(r->err ? r->err : "", stderr);
    fflush(stdout);
    if (rc || !st->key) return rc;
    if (st->sets != LAB_SETS_NONE) step_scenario(e, r);
    LabKey k = { r, st->base ? &e->runs[st->base - 1] : NULL, e->runs };
    if (st->base) printf("baseline: %s\n", e->lab->steps[st->base - 1].question);
    st->key(&k);
    fflush(stdout);
    return 0;
}

typedef struct LabArgs {
    int n, answers;           /* n: 0 until given */
    const char *plot;
    char *sets[CLI_MAX_SETS];
    int nsets;
} LabArgs;

static const CliOpt options[] = {
    { "N", CLI_WHOLE, .off = offsetof(LabArgs, n), .lo = 1, .hi = LAB_COUNT },
    { "--answers", CLI_FLAG, .off = offsetof(LabArgs, answers) },
    { "--plot", CLI_STR, .off = offsetof(LabArgs, plot) },
    { "--set", CLI_LIST, .off = offsetof(LabArgs, sets), .max = CLI_MAX_SETS, .count = offsetof(LabArgs, nsets) },
    { .kind = CLI_END },
};

static void free_runs(LabRun *runs)
{
    for (int k = 0; k < LAB_MAX_STEPS; k++) {
        LabRun *r = &runs[k];
        for (int j = 0; r->argv && r->argv[j]; j++) free(r->argv[j]);
        free(r->argv);
        free(r->out);
        free(r->err);
        jv_free(&r->json);
    }
}

int cmd_lab(int argc, char **argv)
{
    LabArgs a = { .n = 0 };
    char err[256];
    int rc = cli_parse("lab", usage, options, argc, argv, &a);
    if (rc) return rc == CLI_HELPED ? EXIT_OK : rc;
    if (!a.n) return cli_fail("lab", "which lab? 1-%d, e.g. cablab lab 1", LAB_COUNT);
    if (a.plot && !a.answers) return cli_fail("lab", "--plot draws the answer key's figure: give --answers too");
    if (a.plot && plot_check_path(a.plot, err, sizeof err)) return cli_fail("lab", "%s", err);

    const Lab *lab = &lab_table[a.n - 1];
    ScriptOpts o;
    script_opts_default(&o);
    const char *data = o.data_dir ? o.data_dir : ".";
    printf("Lab %d: %s\n", a.n, lab->title);
    printf("handout:   %s/%s\n", data, lab->handout);
    printf("scenario:  %s/%s\n", data, lab->scenario);
    if (!a.answers) {
        printf("\nstart with:\n");
        for (int k = 0; k < 2 && lab->steps[k].question; k++) {
            printf("  cablab");
            for (int j = 0; lab->steps[k].args[j]; j++) {
                const char *arg = lab->steps[k].args[j];
                if (strcmp(arg, "@S") == 0) printf(" %s/%s", data, lab->scenario);
                else if (strncmp(arg, "@D/", 3) == 0) printf(" %s/%s", data, arg + 3);
                else printf(" %s", arg);
            }
            printf("    # %s\n", lab->steps[k].question);
        }
        printf("\nthe answer key, computed now: cablab lab %d --answers [--plot FILE.png]\n", a.n);
        return EXIT_OK;
    }
    LabRun runs[LAB_MAX_STEPS];
    memset(runs, 0, sizeof runs);
    StepEnv env = { lab, data, a.plot, a.sets, a.nsets, runs };
    for (int k = 0; k < LAB_MAX_STEPS && lab->steps[k].question; k++) {
        const LabStep *st = &lab->steps[k];
        if (is_figure(st) && !a.plot) {
            printf("\n== %s: cablab lab %d --answers --plot FILE.png draws it\n", st->question, a.n);
            continue;
        }
        if ((rc = lab_step(&env, st, &runs[k]))) {
            fprintf(stderr, "cablab lab: question \"%s\" failed with exit status %d\n", st->question, rc);
            break;
        }
    }
    free_runs(runs);
    return rc;
}

/* Grid points per input of the drawn surface: 12 k + 1 lands on every
 * term centre of the seven-term partition. */
#define SURFACE_POINTS 49

typedef struct SurfaceArgs {
    CliScenario sa;
    const char *plot;
} SurfaceArgs;

static const CliOpt surface_options[] = {
    { .kind = CLI_GROUP, .off = offsetof(SurfaceArgs, sa), .group = cli_scenario_options },
    { "--plot", CLI_STR, .off = offsetof(SurfaceArgs, plot) },
    { .kind = CLI_END },
};

static const char surface_usage[] = "usage (a step of cablab lab): surface SCENARIO [--plot FILE] [--set K=V]...\n";

/* Lab 5's figure: the heave rule surfaces over the grid (plot_surface), and
 * the (e, ec) a run of the scenario gives its fuzzy PID, as pid.c forms
 * them, after the settle time; without a fuzzy_pid lane, the surfaces
 * alone. */
static int surface_figure(const CliScenario *sa, const Scenario *scn, const FuzzyCfg *c, const char *path)
{
    static const char *const unit[FUZZY_NOUT] = { "N s/m", "N/m", "N s^2/m" };   /* heave's K0, pid.h */
    const FuzzyAxisCfg *ax = &c->axis[FUZZY_HEAVE];
    double e[SURFACE_POINTS], ec[SURFACE_POINTS], d[FUZZY_NOUT][SURFACE_POINTS * SURFACE_POINTS], out[FUZZY_NOUT];
    for (int i = 0; i < SURFACE_POINTS; i++) {
        e[i] = ax->e_range * (2.0 * i / (SURFACE_POINTS - 1) - 1);
        ec[i] = ax->ec_range * (2.0 * i / (SURFACE_POINTS - 1) - 1);
    }
    for (int i = 0; i < SURFACE_POINTS; i++)
        for (int j = 0; j < SURFACE_POINTS; j++) {
            fuzzy_infer(c, FUZZY_HEAVE, e[i], ec[j], out);
            for (int o = 0; o < FUZZY_NOUT; o++) d[o][i * SURFACE_POINTS + j] = out[o];
        }
    char err[512], title[1024], name[256];
    Run *run = NULL;
    PlotTrace tr;
    ScriptOpts opts;
    script_opts_default(&opts);
    plot_trace_init(&tr, (int)(scn->duration / scn->dt / PLOT_TRACE_POINTS) + 1, scn->settle, 0);
    int rc = run_open(&run, sa->path, &opts, sa->sets, sa->nsets, err, sizeof err), lane = -1;
    Sim *sim = rc ? NULL : run_sim(run);
    for (int i = 0; sim && i < sim_nlanes(sim); i++)
        if (strcmp(sim_lane(sim, i)->ctrl->name, "fuzzy_pid") == 0) lane = i;
    if (!rc && lane >= 0 && (rc = run_to_end(run, plot_trace_row, &tr))) snprintf(err, sizeof err, "%s", sim_error(sim));
    double *ve = NULL, *vec = NULL;
    if (!rc && lane >= 0 && tr.n && (!(ve = malloc(tr.n * sizeof *ve)) || !(vec = malloc(tr.n * sizeof *vec)))) {
        snprintf(err, sizeof err, "out of memory");
        rc = EXIT_INPUT;
    }
    for (size_t k = 0; ve && vec && k < tr.n; k++) ve[k] = -tr.vel[lane][k], vec[k] = -tr.acc[lane][FUZZY_HEAVE][k];
    snprintf(name, sizeof name, "Fuzzy PID rule surfaces of heave: %s", scn->name);
    PlotSurface ps = {
        .title = plot_title(title, sizeof title, name, sa->sets, sa->nsets), .n = SURFACE_POINTS, .e = e, .ec = ec,
        .d = { d[0], d[1], d[2] }, .unit = { unit[0], unit[1], unit[2] },
        .e_label = "e = -heave velocity [m/s]", .ec_label = "ec = -heave acceleration [m/s²]",
        .nvisit = ve && vec ? tr.n : 0, .ve = ve, .vec = vec,
    };
    if (!rc && plot_surface(path, &ps, err, sizeof err)) rc = EXIT_INPUT;
    if (rc) fprintf(stderr, "cablab lab: %s\n", err);
    free(ve);
    free(vec);
    plot_trace_free(&tr);
    run_free(run);
    return rc;
}

/* The fuzzy PID's gain changes over (e, ec) for cab heave, from the
 * scenario's fuzzy system (direct inference, as the LUT is tested against
 * it). */
static int cmd_surface(int argc, char **argv)
{
    SurfaceArgs a = { .plot = NULL };
    const CliScenario *sa = &a.sa;
    char err[512];
    int rc = cli_parse("lab", surface_usage, surface_options, argc, argv, &a);
    if (rc) return rc == CLI_HELPED ? EXIT_OK : rc;
    Scenario scn;
    Script *script = NULL;
    ScriptOpts opts;
    script_opts_default(&opts);
    rc = run_load(sa->path, &opts, sa->sets, sa->nsets, &script, &scn, err, sizeof err);
    script_free(script);
    if (rc) {
        fprintf(stderr, "cablab lab: %s\n", err);
        return rc;
    }
    const FuzzyPidCfg *fp = scenario_ctrl_cfg_const(&scn, "fuzzy_pid");
    if (!fp) {
        fprintf(stderr, "cablab lab: %s has no fuzzy_pid settings\n", sa->path);
        return EXIT_INPUT;
    }
    const FuzzyCfg *c = &fp->fuzzy;
    const FuzzyAxisCfg *ax = &c->axis[FUZZY_HEAVE];
    double d[FUZZY_NOUT];
    if (!a.plot) {
        printf("dKp of heave at the term centres (rows e, columns ec)\n%10s", "e \\ ec");
        for (int j = 0; j < FUZZY_NTERMS; j++) printf(" %8.3g", ax->ec_range * (j - 3) / 3.0);
        printf("\n");
        for (int i = 0; i < FUZZY_NTERMS; i++) {
            double e = ax->e_range * (i - 3) / 3.0;
            printf("%10.3g", e);
            for (int j = 0; j < FUZZY_NTERMS; j++) {
                fuzzy_infer(c, FUZZY_HEAVE, e, ax->ec_range * (j - 3) / 3.0, d);
                /* a centroid of a symmetric set is 0 up to round-off (-7e-15) */
                printf(" %8.1f", fabs(d[FUZZY_DKP]) < 1e-9 * ax->out_range[FUZZY_DKP] ? 0.0 : d[FUZZY_DKP]);
            }
            printf("\n");
        }
        return EXIT_OK;
    }
    return surface_figure(sa, &scn, c, a.plot);
}
