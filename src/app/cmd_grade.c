/*
 * cmd_grade.c -- `cablab grade LAB FILE|FOLDER`: the options, the order of
 * the work and the writers of a grade (the engine is src/study/grade.c).
 *
 * The outputs are opened before any run (a name that cannot be written
 * costs no runs) and committed at the end, atomically; the lab's scenario
 * is checked once; then every submission is copied and run on every seed.
 * One submission is a table of its criteria; a folder is the class table,
 * one line per submission.  --json and --csv hold every figure.  The exit
 * status says whether the grade was made, not whether it was passed: the
 * verdicts are in the output.
 */
#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "afile.h"
#include "cli.h"
#include "csv.h"
#include "grade.h"
#include "json.h"
#include "sandbox.h"

/* More submissions than this in one folder is not a class. */
#define MAX_SUBMISSIONS 4096
/* More processes than this is a typo: each holds a Lua state and a Sim. */
#define MAX_JOBS 1024

static const char usage[] =
    "usage: cablab grade LAB FILE|FOLDER [--seeds N] [-j N] [--json [FILE.json]]\n"
    "                    [--csv FILE] [--set KEY=VALUE]... [--max-cpu S]\n"
    "\n"
    "Grades a student's controller (a .lua file), or every .lua file of a folder,\n"
    "on the rubric of lab LAB: the lab's scenario with its baselines and the\n"
    "submission on road seeds 1001..1000+N, which no lab uses.  Each criterion\n"
    "gets a verdict: runs without a fault, stays inside the sandbox, cab heave,\n"
    "pitch and roll RMS below passive (the 95 % interval of the paired differences\n"
    "below 0), against the lab's other baselines (better, level or worse), and\n"
    "semi-active by design (docs/labs.md).  PASS when every required one passes.\n"
    "Each run is a contained process: a submission that faults, hangs or does not\n"
    "load gets its verdict and the others go on.\n"
    "\n"
    "  --seeds N       road seeds per submission (default 10, at least 2)\n"
    "  -j N            runs at a time, one process each (default: every core)\n"
    "  --json [F.json] one JSON document on stdout instead of the table, or into\n"
    "                  F.json (a name ending in .json) beside the table\n"
    "  --csv FILE      one row per submission (- is stdout)\n"
    "  --set K=V       a scenario override for every run, e.g. duration=5\n"
    "  --max-cpu S     CPU time each run may use (default 300)\n"
    "  -h, --help      this text\n"
    "\n"
    "exit status: 0 graded (PASS or FAIL is in the output), 2 bad command line or\n"
    "input, 3 the lab's own scenario failed with these settings.\n";

typedef struct GradeArgs {
    const char *lab_text, *target, *csv, *json_file;
    int json, npositional;
    char *sets[GRADE_MAX_SETS];
    int nsets;
    GradeOpts o;
} GradeArgs;

/* LAB, then FILE or FOLDER. */
static int positional(const char *cmd, const CliOpt *opt, char *const *vals, void *at)
{
    GradeArgs *a = at;
    (void)opt;
    if (a->npositional == 2) return cli_fail(cmd, "unexpected argument \"%s\": one LAB and one FILE or FOLDER", vals[0]);
    *(a->npositional++ ? &a->target : &a->lab_text) = vals[0];
    return 0;
}

static const CliOpt options[] = {
    { "lab and submission", CLI_CALL, .call = positional },
    { "--seeds", CLI_WHOLE, .off = offsetof(GradeArgs, o.seeds), .lo = GRADE_MIN_SEEDS, .hi = GRADE_MAX_SEEDS },
    { "-j", CLI_INT, .off = offsetof(GradeArgs, o.jobs), .lo = 1, .hi = MAX_JOBS },
    { "--json", CLI_FLAG, .off = offsetof(GradeArgs, json) },
    { "--csv", CLI_STR, .off = offsetof(GradeArgs, csv) },
    { "--set", CLI_LIST, .off = offsetof(GradeArgs, sets), .max = GRADE_MAX_SETS, .count = offsetof(GradeArgs, nsets) },
    { "--max-cpu", CLI_NUM, .off = offsetof(GradeArgs, o.script.max_cpu_s), .lo = 1, .hi = 1e9 },
    { .kind = CLI_END },
};

static int ends_with(const char *s, const char *tail)
{
    size_t n = strlen(s), m = strlen(tail);
    return n > m && strcmp(s + n - m, tail) == 0;
}

static int parse(int argc, char **argv, GradeArgs *a, const GradeLab **lab)
{
    memset(a, 0, sizeof *a);
    grade_opts_default(&a->o);
    /* --json takes the next word as its file when that ends in .json: the
     * table's option parser gives an option one fixed number of values */
    char **args = malloc(((size_t)argc + 1) * sizeof *args);
    int n = 0;
    if (!args) return fprintf(stderr, "cablab grade: out of memory\n"), EXIT_SCRIPT;
    for (int i = 0; i < argc; i++) {
        args[n++] = argv[i];
        if (i > 0 && strcmp(argv[i], "--json") == 0 && i + 1 < argc && ends_with(argv[i + 1], ".json"))
            a->json_file = argv[++i];
    }
    int rc = cli_parse("grade", usage, options, n, args, a);
    free(args);
    if (rc) return rc;
    a->o.sets = a->sets, a->o.nsets = a->nsets;
    if (!a->target) return cli_fail("grade", "which lab and which submission? e.g. cablab grade 7 mine.lua");
    char *end, labs[64];
    long l = strtol(a->lab_text, &end, 10);
    grade_labs_text(labs, sizeof labs);
    if (end == a->lab_text || *end || l < 1 || l > 99 || !(*lab = grade_lab((int)l)))
        return cli_fail("grade", "lab \"%s\": the labs with a rubric are %s", a->lab_text, labs);
    if (a->json && !a->json_file && a->csv && strcmp(a->csv, "-") == 0)
        return cli_fail("grade", "--json and --csv - both want stdout: give one of them a file");
    return 0;
}

static int by_name(const void *x, const void *y) { return strcmp(*(char *const *)x, *(char *const *)y); }

/* The submissions: the file, or every .lua file of the folder by name.
 * names holds what was allocated (freed by the caller). */
static int submissions(const char *target, GradeSubmission **subs, int *n, char ***names)
{
    struct stat st;
    *subs = NULL, *n = 0, *names = NULL;
    char esc[1100];
    sandbox_escape_text(esc, sizeof esc, target);
    if (stat(target, &st)) return cli_fail("grade", "%s: no such file or folder", esc);
    if (!S_ISDIR(st.st_mode)) {
        if (!ends_with(target, ".lua")) return cli_fail("grade", "%s: a submission is a .lua file (or a folder of them)", esc);
        if (!(*subs = calloc(1, sizeof **subs))) return EXIT_SCRIPT;
        (*subs)[0].file = target;
        *n = 1;
        return 0;
    }
    DIR *d = opendir(target);
    if (!d) return cli_fail("grade", "%s: cannot read the folder", esc);
    struct dirent *e;
    int rc = 0;
    *names = calloc(MAX_SUBMISSIONS, sizeof **names);
    while (*names && !rc && (e = readdir(d))) {
        char path[4096];
        if (!ends_with(e->d_name, ".lua")) continue;
        snprintf(path, sizeof path, "%s/%s", target, e->d_name);
        if (stat(path, &st) || !S_ISREG(st.st_mode)) continue;
        if (*n == MAX_SUBMISSIONS) rc = cli_fail("grade", "%s: more than %d submissions", esc, MAX_SUBMISSIONS);
        else if (!((*names)[(*n)++] = strdup(path))) rc = EXIT_SCRIPT;
    }
    closedir(d);
    if (!*names) return EXIT_SCRIPT;
    if (!rc && !*n) rc = cli_fail("grade", "%s: no .lua file in the folder", esc);
    if (rc) return rc;
    qsort(*names, (size_t)*n, sizeof **names, by_name);
    if (!(*subs = calloc((size_t)*n, sizeof **subs))) return EXIT_SCRIPT;
    for (int i = 0; i < *n; i++) (*subs)[i].file = (*names)[i];
    return 0;
}

/* ---- the writers ----------------------------------------------------- */

/* A message or a file name for the terminal (or a file): control bytes
 * escaped. */
static const char *esc(const char *s, char *buf, size_t len)
{
    sandbox_escape_text(buf, len, s);
    return buf;
}

static void seeds_text(const GradeOpts *o, char *buf, size_t len)
{
    snprintf(buf, len, "%d road seeds %ld..%ld", o->seeds, GRADE_FIRST_SEED + 1, GRADE_FIRST_SEED + o->seeds);
}

/* The table of one submission's criteria. */
static void write_table(FILE *f, const GradeLab *lab, const GradeArgs *a, const GradeSubmission *s,
                        const GradeResult *res)
{
    char b[1100], seeds[64];
    seeds_text(&a->o, seeds, sizeof seeds);
    fprintf(f, "lab %d, %s: %s\n%s, %d of %d runs reached the end\n\n", lab->lab, lab->title,
            esc(s->file, b, sizeof b), seeds, res->used, a->o.seeds);
    fprintf(f, "%-40s %-8s %9s %9s  %-22s %s\n", "criterion", "unit", "value", "baseline", "paired 95 % interval",
            "verdict");
    for (int i = 0; i < res->ncrit; i++) {
        const GradeVerdict *v = &res->crit[i];
        char val[32] = "", base[32] = "", ci[48] = "";
        if (isfinite(v->value)) snprintf(val, sizeof val, "%.4g", v->value);
        if (isfinite(v->baseline)) snprintf(base, sizeof base, "%.4g", v->baseline);
        if (isfinite(v->lo)) snprintf(ci, sizeof ci, "[%+.3g, %+.3g]", v->lo, v->hi);
        fprintf(f, "%-40s %-8s %9s %9s  %-22s %s%s\n", v->label, v->unit, val, base, ci, v->verdict,
                v->required ? (v->pass ? "" : "  FAIL") : "  (not required)");
        if (*v->msg) fprintf(f, "    %s\n", esc(v->msg, b, sizeof b));
    }
    fprintf(f, "\noverall: %s\n", res->pass ? "PASS" : "FAIL");
}

/* The class table: a line per submission, and what failed. */
static void write_class(FILE *f, const GradeLab *lab, const GradeArgs *a, const GradeSubmission *subs,
                        const GradeResult *res, int n)
{
    char b[1100], seeds[64];
    int passed = 0;
    seeds_text(&a->o, seeds, sizeof seeds);
    for (int i = 0; i < n; i++) passed += res[i].pass;
    fprintf(f, "lab %d, %s: %d submissions in %s, %s; %d passed\n\n%-32s %-6s %s\n", lab->lab, lab->title, n,
            esc(a->target, b, sizeof b), seeds, passed, "submission", "result", "failed criteria, and the others");
    for (int i = 0; i < n; i++) {
        const char *base = strrchr(subs[i].file, '/');
        fprintf(f, "%-32s %-6s", esc(base ? base + 1 : subs[i].file, b, sizeof b), res[i].pass ? "PASS" : "FAIL");
        int shown = 0;
        for (int c = 0; c < res[i].ncrit; c++)      /* the failed required ones first */
            if (res[i].crit[c].required && !res[i].crit[c].pass)
                fprintf(f, "%s%s %s", shown++ ? ", " : " ", res[i].crit[c].name, res[i].crit[c].verdict);
        for (int c = 0; c < res[i].ncrit; c++)
            if (!res[i].crit[c].required)
                fprintf(f, "%s%s %s", shown++ ? ", " : " ", res[i].crit[c].name, res[i].crit[c].verdict);
        fputc('\n', f);
    }
}

static void json_submission(Json *j, const GradeLab *lab, const GradeArgs *a, const GradeSubmission *s,
                            const GradeResult *res, int top)
{
    json_object(j);
    if (top) json_kstr(j, "cablab", CABLAB_VERSION);
    json_kint(j, "lab", lab->lab);
    json_kstr(j, "file", s->file);
    json_key(j, "pass");
    json_bool(j, res->pass);
    json_key(j, "seeds");
    json_array(j);
    json_int(j, GRADE_FIRST_SEED + 1);
    json_int(j, GRADE_FIRST_SEED + a->o.seeds);
    json_end(j);
    json_kint(j, "runs_reached_end", res->used);
    json_key(j, "criteria");
    json_array(j);
    for (int i = 0; i < res->ncrit; i++) {
        const GradeVerdict *v = &res->crit[i];
        json_object(j);
        json_kstr(j, "name", v->name);
        json_kstr(j, "label", v->label);
        json_key(j, "required");
        json_bool(j, v->required);
        json_key(j, "pass");
        json_bool(j, v->pass);
        json_kstr(j, "verdict", v->verdict);
        json_kstr(j, "unit", v->unit);
        json_knum(j, "value", v->value);
        json_knum(j, "baseline", v->baseline);
        json_key(j, "ci95");
        if (isfinite(v->lo)) {
            json_array(j);
            json_num(j, v->lo);
            json_num(j, v->hi);
            json_end(j);
        } else json_null(j);
        if (*v->msg) json_kstr(j, "message", v->msg);
        json_end(j);
    }
    json_end(j);
    json_end(j);
}

/* One submission: its document; a folder: the class around them. */
static void write_json(FILE *f, const GradeLab *lab, const GradeArgs *a, const GradeSubmission *subs,
                       const GradeResult *res, int n, int folder)
{
    Json j;
    json_init(&j, f);
    if (!folder) json_submission(&j, lab, a, subs, res, 1);
    else {
        int passed = 0;
        for (int i = 0; i < n; i++) passed += res[i].pass;
        json_object(&j);
        json_kstr(&j, "cablab", CABLAB_VERSION);
        json_kint(&j, "lab", lab->lab);
        json_kstr(&j, "folder", a->target);
        json_kint(&j, "submissions_passed", passed);
        json_key(&j, "submissions");
        json_array(&j);
        for (int i = 0; i < n; i++) json_submission(&j, lab, a, &subs[i], &res[i], 0);
        json_end(&j);
        json_end(&j);
    }
    fputc('\n', f);
}

/* Each criterion's columns after its verdict, as NAME_SUFFIX. */
static const char *const csv_figures[] = { "value", "baseline", "ci95_lo", "ci95_hi" };
#define NCSV_FIGURES (sizeof csv_figures / sizeof csv_figures[0])

static void csv_number(FILE *f, double v)
{
    if (isfinite(v)) fprintf(f, ",%.6g", v);
    else fputc(',', f);
}

static void write_csv(FILE *f, const GradeSubmission *subs, const GradeResult *res, int n)
{
    fputs("file,pass,runs_reached_end", f);
    for (int c = 0; c < res[0].ncrit; c++) {
        csv_put_name(f, res[0].crit[c].name, "verdict");
        for (size_t k = 0; k < NCSV_FIGURES; k++) csv_put_name(f, res[0].crit[c].name, csv_figures[k]);
    }
    fputs(",message\n", f);
    for (int i = 0; i < n; i++) {
        const char *msg = "";
        csv_put_cell(f, subs[i].file);
        fprintf(f, ",%d,%d", res[i].pass, res[i].used);
        for (int c = 0; c < res[i].ncrit; c++) {
            const GradeVerdict *v = &res[i].crit[c];
            fputc(',', f);
            csv_put_cell(f, v->verdict);
            double fig[NCSV_FIGURES] = { v->value, v->baseline, v->lo, v->hi };
            for (size_t k = 0; k < NCSV_FIGURES; k++) csv_number(f, fig[k]);
            if (!*msg) msg = v->msg;
        }
        fputc(',', f);
        csv_put_cell(f, msg);
        fputc('\n', f);
    }
}

/* ---- the command --------------------------------------------------------- */

/* An output that is a submission would replace it. */
static int output_is_input(const GradeArgs *a, const GradeSubmission *subs, int n)
{
    const char *outs[] = { a->csv, a->json_file }, *names[] = { "--csv", "--json" };
    for (int o = 0; o < 2; o++)
        for (int i = 0; i < n; i++)
            if (cli_same_file(outs[o], subs[i].file))
                return cli_fail("grade", "%s %s: that is a submission; write the output elsewhere", names[o], outs[o]);
    return 0;
}

/* Puts the output *f (NULL: none) into place; 0, or -1 with a message. */
static int commit(FILE **f, AFile *af, char *err, size_t errlen)
{
    if (!*f) return 0;
    *f = NULL;
    return afile_commit(af, err, errlen);
}

/* Grades subs and writes every output. */
static int grade(const GradeLab *lab, GradeArgs *a, GradeSubmission *subs, int n, int folder)
{
    AFile csv_af, json_af;
    FILE *csv = NULL, *json = NULL;
    GradeResult *res = calloc((size_t)n, sizeof *res);
    char err[1200], msg[1200], root[GRADE_MSG] = "";
    int rc = EXIT_INPUT;
    if (!res) return fprintf(stderr, "cablab grade: out of memory\n"), EXIT_SCRIPT;
    if (output_is_input(a, subs, n)) goto done;
    if (a->csv && !(csv = afile_open(&csv_af, a->csv, err, sizeof err))) goto failed;
    if (a->json_file && !(json = afile_open(&json_af, a->json_file, err, sizeof err))) goto failed;
    if ((rc = grade_check(lab, &a->o, err, sizeof err))) goto failed;
    if ((rc = grade_stage(lab, &a->o, subs, n, root, err, sizeof err))) goto failed;
    Progress progress;
    progress_begin(&progress, "grade", "run");
    a->o.progress = &progress;
    rc = grade_all(lab, &a->o, subs, n, err, sizeof err);
    progress_end(&progress);
    if (rc) goto failed;
    for (int i = 0; i < n; i++) grade_judge(lab, &subs[i], a->o.seeds, &res[i]);
    if (a->json && !a->json_file) write_json(stdout, lab, a, subs, res, n, folder);
    else if (folder) write_class(stdout, lab, a, subs, res, n);
    else write_table(stdout, lab, a, subs, res);
    if (json) write_json(json, lab, a, subs, res, n, folder);
    if (csv) write_csv(csv, subs, res, n);
    rc = commit(&json, &json_af, err, sizeof err) || commit(&csv, &csv_af, err, sizeof err) ? EXIT_INPUT : EXIT_OK;
    if (!rc) goto done;
failed:
    fprintf(stderr, "cablab grade: %s\n", esc(err, msg, sizeof msg));
done:
    if (csv) afile_abort(&csv_af);
    if (json) afile_abort(&json_af);
    grade_unstage(subs, n, root);
    grade_free(subs, n);
    free(res);
    return rc;
}

int cmd_grade(int argc, char **argv)
{
    GradeArgs a;
    const GradeLab *lab = NULL;
    GradeSubmission *subs = NULL;
    char **names = NULL;
    int n = 0;
    int rc = parse(argc, argv, &a, &lab);
    if (rc) return rc == CLI_HELPED ? EXIT_OK : rc;
    /* a relative path not found here names the shipped one, as run's
     * scenario does: `cablab grade 7 scenarios/labs/mine.lua` anywhere */
    char shipped[4096];
    a.target = script_find_scenario(a.target, a.o.script.data_dir, shipped, sizeof shipped);
    struct stat st;
    int folder = stat(a.target, &st) == 0 && S_ISDIR(st.st_mode);
    if (!(rc = submissions(a.target, &subs, &n, &names))) {
        afile_install_signal_cleanup();
        rc = grade(lab, &a, subs, n, folder);
    }
    for (int i = 0; names && i < n; i++) free(names[i]);
    free(names);
    free(subs);
    return rc;
}
