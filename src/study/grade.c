/*
 * grade.c -- see grade.h.  The rubrics are the table below; a run is a pool
 * job (sweep.h) that supervises the contained process (run.h) running the
 * lab's scenario on one seed, and sends its GradeRun back through the
 * pool's pipe; the judging walks the runs with merge_stat's paired
 * intervals.
 */
#include "grade.h"

#include <assert.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "merge.h"
#include "run.h"
#include "status.h"
#include "sweep.h"

/* A criterion on each of the three cab axes. */
#define ON_AXES(kind, base, req) \
    { kind, base, METRICS_HEAVE, req }, { kind, base, METRICS_PITCH, req }, { kind, base, METRICS_ROLL, req }
/* What every rubric asks first: it runs cleanly, inside the sandbox. */
#define RUNS_CLEAN { GRADE_CLEAN, 0, 0, 1 }, { GRADE_SANDBOX, 0, 0, 1 }

/* Baseline 0 is passive, 1 the clipped skyhook of plugins/skyhook.lua. */
static const GradeLab rubrics[] = {
    { 3, "skyhook and the semi-active band", "scenarios/labs/lab3_skyhook.lua",
      { "passive", "plugins/skyhook.lua" },
      { RUNS_CLEAN, ON_AXES(GRADE_BEATS, 0, 1), ON_AXES(GRADE_COMPARE, 1, 0), { GRADE_HONEST, 1, 0, 1 } } },
    { 6, "MPC weights, horizon and constraints", "scenarios/labs/lab6_mpc.lua",
      { "passive", "plugins/skyhook.lua", "mpc" },
      { RUNS_CLEAN, ON_AXES(GRADE_BEATS, 0, 1), ON_AXES(GRADE_COMPARE, 1, 0), ON_AXES(GRADE_COMPARE, 2, 0),
        { GRADE_HONEST, 1, 0, 1 } } },
    { 7, "your own controller in Lua", "scenarios/labs/lab7_own.lua",
      { "passive", "plugins/skyhook.lua" },
      { RUNS_CLEAN, ON_AXES(GRADE_BEATS, 0, 1), ON_AXES(GRADE_COMPARE, 1, 0), { GRADE_HONEST, 1, 0, 1 } } },
};
#define NLABS (sizeof rubrics / sizeof rubrics[0])

const GradeLab *grade_lab(int n)
{
    for (size_t i = 0; i < NLABS; i++)
        if (rubrics[i].lab == n) return &rubrics[i];
    return NULL;
}

void grade_labs_text(char *buf, size_t len)
{
    size_t at = 0;
    *buf = 0;
    for (size_t i = 0; i < NLABS && at < len; i++)
        at += (size_t)snprintf(buf + at, len - at, "%s%d", i ? ", " : "", rubrics[i].lab);
}

static int nbaselines(const GradeLab *lab)
{
    int n = 0;
    while (n < GRADE_MAX_BASELINES && lab->baselines[n]) n++;
    return n;
}

/* The file name of a path. */
static const char *base_of(const char *path)
{
    const char *slash = strrchr(path, '/');
    return slash ? slash + 1 : path;
}

/* "plugins/skyhook.lua" is "skyhook", "mpc" is "mpc". */
static void baseline_name(const GradeLab *lab, int b, char *buf, size_t len)
{
    const char *base = base_of(lab->baselines[b]);
    size_t n = strlen(base);
    if (n > 4 && strcmp(base + n - 4, ".lua") == 0) n -= 4;
    snprintf(buf, len, "%.*s", (int)n, base);
}

static const char *const axis_names[METRICS_NAXES] = { "heave", "pitch", "roll" };
static const char *const axis_units[METRICS_NAXES] = { "m/s^2", "rad/s^2", "rad/s^2" };

void grade_criterion_text(const GradeLab *lab, const GradeCriterion *c, char *name, size_t nlen, char *label,
                          size_t llen)
{
    char base[64];
    const char *axis = axis_names[c->axis];
    baseline_name(lab, c->baseline, base, sizeof base);
    switch (c->kind) {
    case GRADE_CLEAN:
        snprintf(name, nlen, "runs");
        snprintf(label, llen, "runs without a fault");
        break;
    case GRADE_SANDBOX:
        snprintf(name, nlen, "sandbox");
        snprintf(label, llen, "stays inside the sandbox");
        break;
    case GRADE_HONEST:
        snprintf(name, nlen, "honest");
        snprintf(label, llen, "band's cut per request (x%g %s)", GRADE_HONEST_RATIO, base);
        break;
    default:
        snprintf(name, nlen, "%s_vs_%s", axis, base);
        snprintf(label, llen, "%s RMS %s %s", axis, c->kind == GRADE_BEATS ? "below" : "against", base);
        break;
    }
}

/* What a submission prints goes nowhere: a step that prints would flood. */
static void drop_print(void *ud, const char *line)
{
    (void)ud, (void)line;
}

/* A run's process may spend this much CPU time [s]: a lab's run takes
 * well under 10 s, so this only stops what the other limits miss. */
#define GRADE_MAX_CPU_S 300.0

void grade_opts_default(GradeOpts *o)
{
    memset(o, 0, sizeof *o);
    script_opts_default(&o->script);
    o->script.print = drop_print;
    o->script.max_cpu_s = GRADE_MAX_CPU_S;
    o->seeds = GRADE_DEFAULT_SEEDS;
    o->jobs = sweep_cores();
}

/* ---- one run ------------------------------------------------------------- */

/* A submission's folder holds the lab's scenario as STAGED_LAB and the
 * submission under its own name in STAGED_SUB, where no name collides. */
#define STAGED_LAB "lab.lua"
#define STAGED_SUB "submission"
/* The longest text whose copies' paths are put back to the names given: a
 * message of the run (GRADE_MSG) or a line it writes on stderr. */
#define GRADE_TEXT 2048

/* Where the copy of s is: stage/submission/NAME.lua. */
static void staged_path(const GradeSubmission *s, char *buf, size_t len)
{
    snprintf(buf, len, "%s/" STAGED_SUB "/%s", s->stage, base_of(s->file));
}

/* One run as its processes see it: sub NULL is the check of the lab. */
typedef struct GradeJob {
    const GradeLab *lab;
    const GradeOpts *o;
    const GradeSubmission *sub;
    long seed;
    ScriptOpts opts;       /* o->script, and the controllers run_contained fails */
} GradeJob;

/* Room for the grader's assignments: the controllers and the seed. */
#define JOB_SETS 2

/* The teacher's sets, then controllers=... (the baselines, and the
 * submission unless this is the check) and road.seed=S, into sets. */
static int job_sets(const GradeJob *job, char *ctrl, size_t ctrl_len, char *seed, size_t seed_len, char **sets)
{
    int n = 0, at = snprintf(ctrl, ctrl_len, "controllers=");
    for (; n < job->o->nsets; n++) sets[n] = job->o->sets[n];
    for (int b = 0; b < nbaselines(job->lab); b++)
        at += snprintf(ctrl + at, ctrl_len - (size_t)at, "%s%s", b ? "," : "", job->lab->baselines[b]);
    if (job->sub) snprintf(ctrl + at, ctrl_len - (size_t)at, "," STAGED_SUB "/%s", base_of(job->sub->file));
    sets[n++] = ctrl;
    if (job->sub) {
        snprintf(seed, seed_len, "%s=%ld", SWEEP_SEED_KEY, job->seed);
        sets[n++] = seed;
    }
    return n;
}

/* The run's figures, or what stopped it, into reply (a GradeRun). */
static int job_body(void *ud, void *reply)
{
    const GradeJob *job = ud;
    GradeRun *r = reply;
    const ScriptOpts *opts = &job->opts;
    char *sets[GRADE_MAX_SETS + JOB_SETS], ctrl[1024], seed[64], path[GRADE_MSG + 16], err[GRADE_MSG];
    int nb = nbaselines(job->lab), nsets = job_sets(job, ctrl, sizeof ctrl, seed, sizeof seed, sets);
    Run *run = NULL;
    if (job->sub) snprintf(path, sizeof path, "%s/" STAGED_LAB, job->sub->stage);
    else snprintf(path, sizeof path, "%s/%s", opts->data_dir ? opts->data_dir : ".", job->lab->scenario);
    r->status = run_open(&run, path, opts, sets, nsets, err, sizeof err);
    Sim *sim = run ? run_sim(run) : NULL;
    if (r->status) snprintf(r->msg, sizeof r->msg, "%s", err);
    else if (!sim) {
        snprintf(r->msg, sizeof r->msg, "%s is a program, not a scenario table", job->lab->scenario);
        r->status = EXIT_INPUT;
    }
    if (r->status || !job->sub) goto done;
    /* a lane is named after its file: one named like a baseline would
     * share its name in every message and in a fault's fall-back
     * (run_contained's doom) */
    const char *name = sim_lane(sim, nb)->ctrl->name;
    for (int b = 0; b < nb; b++)
        if (strcmp(sim_lane(sim, b)->ctrl->name, name) == 0) {
            snprintf(r->msg, sizeof r->msg, "%.300s: its lane is named \"%.60s\" after the file, as the lab's "
                     "baseline %s: rename the file", job->sub->file, name, job->lab->baselines[b]);
            r->status = EXIT_INPUT;
            goto done;
        }
    run_set_progress(run, 0);
    r->status = run_to_end(run, NULL, NULL);
    if (r->status) snprintf(r->msg, sizeof r->msg, "%s", sim_error(sim));
    const Lane *l = sim_lane(sim, nb);
    if (l->fallback && l->nfaults) {
        r->faulted = 1;
        if (!r->status) snprintf(r->msg, sizeof r->msg, "%s", l->faults[0].msg);
    }
    r->nlanes = sim_nlanes(sim);
    for (int i = 0; i < r->nlanes; i++) {
        MetricsResult m;
        metrics_result(&sim_lane(sim, i)->metrics, &m);
        for (int a = 0; a < METRICS_NAXES; a++) r->rms[i][a] = m.rms[a];
        r->excess[i] = m.clip_fraction * m.clip_mean_n;
    }
    r->reached = r->status == EXIT_OK;   /* last: a process that dies before leaves it 0 */
done:
    run_free(run);
    return r->status;
}

/* The contained run of job, its report into *r. */
static int job_run(GradeJob *job, GradeRun *r, const char *prefix)
{
    ScriptDoom doom[SIM_MAX_LANES];
    job->opts = job->o->script;
    int rc = run_contained(&job->opts, doom, job_body, job, r, sizeof *r, NULL, prefix);
    if (rc && !r->status) {
        /* the process died outside a controller's step: run_contained said how */
        r->status = rc;
        r->lost = 1;
        snprintf(r->msg, sizeof r->msg, "its run's process was ended outside a controller step");
    }
    return rc;
}

int grade_check(const GradeLab *lab, const GradeOpts *o, char *err, size_t errlen)
{
    for (int i = 0; i < o->nsets; i++)
        if (strncmp(o->sets[i], "controllers=", sizeof "controllers=" - 1) == 0 ||
            strncmp(o->sets[i], SWEEP_SEED_KEY "=", sizeof SWEEP_SEED_KEY) == 0) {
            snprintf(err, errlen, "--set %s: the grader sets the controllers and the road seeds itself", o->sets[i]);
            return EXIT_INPUT;
        }
    GradeJob job = { lab, o, NULL, 0, o->script };
    GradeRun r = { 0 };
    if (job_run(&job, &r, "cablab grade: the lab's scenario"))
        snprintf(err, errlen, "lab %d: %s", lab->lab, *r.msg ? r.msg : "its scenario could not be checked");
    return r.status;
}

/* ---- staging ------------------------------------------------------------- */

/* Copies the file at from to the new file to; at most GRADE_MAX_SOURCE
 * bytes.  0, or -1 with a message naming from. */
static int copy_file(const char *from, const char *to, char *err, size_t errlen)
{
    FILE *in = fopen(from, "rb"), *out = NULL;
    char buf[65536];
    long total = 0;
    size_t n;
    int rc = -1;
    if (!in) {
        snprintf(err, errlen, "%s: cannot open (%s)", from, strerror(errno));
        goto done;
    }
    if (!(out = fopen(to, "wbx"))) {
        snprintf(err, errlen, "%s: cannot copy it to %s (%s)", from, to, strerror(errno));
        goto done;
    }
    while ((n = fread(buf, 1, sizeof buf, in)) > 0) {
        if ((total += (long)n) > GRADE_MAX_SOURCE) {
            snprintf(err, errlen, "%s: larger than %ld MiB, the most a script may be", from, GRADE_MAX_SOURCE >> 20);
            goto done;
        }
        if (fwrite(buf, 1, n, out) != n) break;
    }
    if (ferror(in)) snprintf(err, errlen, "%s: read error (%s)", from, strerror(errno));
    else if (fflush(out) || ferror(out)) snprintf(err, errlen, "%s: cannot copy it to %s (%s)", from, to, strerror(errno));
    else rc = 0;
done:
    if (in) fclose(in);
    if (out && fclose(out) && !rc) rc = -1, snprintf(err, errlen, "%s: closing its copy failed", from);
    return rc;
}

int grade_stage(const GradeLab *lab, const GradeOpts *o, GradeSubmission *subs, int n, char *root, char *err,
                size_t errlen)
{
    const char *tmp = getenv("TMPDIR");
    char scenario[GRADE_MSG], path[GRADE_MSG + 32];
    snprintf(root, GRADE_MSG, "%s/cablab-grade-XXXXXX", tmp && *tmp ? tmp : "/tmp");
    if (!mkdtemp(root)) {
        snprintf(err, errlen, "making a folder for the copies in %s: %s", tmp && *tmp ? tmp : "/tmp", strerror(errno));
        *root = 0;
        return EXIT_INPUT;
    }
    snprintf(scenario, sizeof scenario, "%s/%s", o->script.data_dir ? o->script.data_dir : ".", lab->scenario);
    for (int i = 0; i < n; i++) {
        GradeSubmission *s = &subs[i];
        snprintf(s->stage, sizeof s->stage, "%s/%d", root, i + 1);
        if (mkdir(s->stage, 0700)) {
            snprintf(err, errlen, "%s: %s", s->stage, strerror(errno));
            *s->stage = 0;
            return EXIT_INPUT;
        }
        snprintf(path, sizeof path, "%s/" STAGED_LAB, s->stage);
        if (copy_file(scenario, path, err, errlen)) return EXIT_INPUT;
        snprintf(path, sizeof path, "%s/" STAGED_SUB, s->stage);
        if (mkdir(path, 0700)) {
            snprintf(err, errlen, "%s: %s", path, strerror(errno));
            return EXIT_INPUT;
        }
        staged_path(s, path, sizeof path);
        if (strchr(base_of(s->file), ','))     /* the controllers list is comma-separated */
            snprintf(s->error, sizeof s->error, "%s: a file name with a comma cannot be listed among the "
                     "controllers: rename it", s->file);
        else copy_file(s->file, path, s->error, sizeof s->error);
    }
    return EXIT_OK;
}

void grade_unstage(const GradeSubmission *subs, int n, const char *root)
{
    char path[GRADE_MSG + 32];
    for (int i = 0; i < n && *subs[i].stage; i++) {
        snprintf(path, sizeof path, "%s/" STAGED_LAB, subs[i].stage);
        unlink(path);
        staged_path(&subs[i], path, sizeof path);
        unlink(path);
        snprintf(path, sizeof path, "%s/" STAGED_SUB, subs[i].stage);
        rmdir(path);
        rmdir(subs[i].stage);
    }
    if (*root) rmdir(root);
}

/* ---- the runs ------------------------------------------------------------ */

typedef struct Pool {
    const GradeLab *lab;
    const GradeOpts *o;
    GradeSubmission *subs;
} Pool;

/* Lua names a long file "..." and its tail: where text at p is that (a
 * tail that holds the whole file name), the length of the name as written,
 * else 0. */
static size_t tail_at(const char *p, const char *from)
{
    size_t nf = strlen(from);
    const char *slash = strrchr(from, '/');
    if (strncmp(p, "...", 3) || !slash) return 0;
    for (size_t j = 1; j <= (size_t)(slash - from); j++)
        if (strncmp(p + 3, from + j, nf - j) == 0) return 3 + nf - j;
    return 0;
}

/* Every occurrence of from in text, whole or as Lua's shortened name,
 * replaced by to (text has room for len). */
static void replace_all(char *text, size_t len, const char *from, const char *to)
{
    char out[GRADE_TEXT];
    size_t at = 0, nf = strlen(from), hit;
    const char *s = text;
    for (const char *p = text; *p && at < sizeof out;) {
        hit = strncmp(p, from, nf) == 0 ? nf : tail_at(p, from);
        if (!hit) {
            p++;
            continue;
        }
        at += (size_t)snprintf(out + at, sizeof out - at, "%.*s%s", (int)(p - s), s, to);
        s = p += hit;
    }
    if (s == text) return;
    if (at < sizeof out) snprintf(out + at, sizeof out - at, "%s", s);
    snprintf(text, len, "%s", out);
}

/* The names the teacher gave in text, for the paths of s's copies. */
static void given_names(const Pool *p, const GradeSubmission *s, char *text, size_t len)
{
    char staged[GRADE_MSG + 32];
    staged_path(s, staged, sizeof staged);
    replace_all(text, len, staged, s->file);
    snprintf(staged, sizeof staged, "%s/" STAGED_LAB, s->stage);
    replace_all(text, len, staged, p->lab->scenario);
}

/* Copies the lines of f to stderr with the teacher's names in them. */
static void relay(const Pool *p, const GradeSubmission *s, FILE *f)
{
    char line[GRADE_TEXT];
    rewind(f);
    while (fgets(line, sizeof line, f)) {
        given_names(p, s, line, sizeof line);
        fputs(line, stderr);
    }
}

/* Job j is submission j / seeds on seed j % seeds. */
static int pool_job(void *ud, long j, FILE *out)
{
    const Pool *p = ud;
    const GradeSubmission *s = &p->subs[j / p->o->seeds];
    GradeJob job = { p->lab, p->o, s, GRADE_FIRST_SEED + 1 + j % p->o->seeds, p->o->script };
    GradeRun r = { 0 };
    char prefix[GRADE_MSG + 64];
    if (*s->error) r.status = EXIT_INPUT;     /* not staged: nothing to run */
    else {
        /* what the run says on stderr (a killed step's message) names the
         * copy: it passes through a file to say the teacher's names; without
         * the file, it goes out as it is */
        FILE *said = tmpfile();
        int err_fd = said ? dup(STDERR_FILENO) : -1;
        fflush(stderr);
        if (err_fd >= 0 && dup2(fileno(said), STDERR_FILENO) < 0) close(err_fd), err_fd = -1;
        snprintf(prefix, sizeof prefix, "cablab grade: %s, seed %ld", s->file, job.seed);
        job_run(&job, &r, prefix);
        fflush(stderr);
        if (err_fd >= 0) {
            dup2(err_fd, STDERR_FILENO);
            close(err_fd);
            relay(p, s, said);
        }
        if (said) fclose(said);
    }
    return fwrite(&r, sizeof r, 1, out) == 1 ? r.status : EXIT_SIM;
}

static int pool_done(void *ud, long j, int status, const char *out, size_t len)
{
    Pool *p = ud;
    GradeSubmission *s = &p->subs[j / p->o->seeds];
    GradeRun *r = &s->runs[j % p->o->seeds];
    if (len == sizeof *r) memcpy(r, out, sizeof *r);
    else {
        memset(r, 0, sizeof *r);
        r->status = status ? status : EXIT_SIM;
        r->lost = 1;
        snprintf(r->msg, sizeof r->msg, "the process of its run ended without a report");
    }
    given_names(p, s, r->msg, sizeof r->msg);   /* the files the teacher gave, not their copies */
    return 0;
}

int grade_all(const GradeLab *lab, const GradeOpts *o, GradeSubmission *subs, int n, char *err, size_t errlen)
{
    assert(o->seeds >= 1 && o->jobs >= 1);
    Pool p = { lab, o, subs };
    for (int i = 0; i < n; i++)
        if (!(subs[i].runs = calloc((size_t)o->seeds, sizeof *subs[i].runs))) {
            snprintf(err, errlen, "out of memory");
            return EXIT_SCRIPT;
        }
    if (sweep_pool(o->jobs, (long)n * o->seeds, pool_job, pool_done, &p, o->progress)) {
        snprintf(err, errlen, "starting the runs: %s", strerror(errno));
        return EXIT_SIM;
    }
    return EXIT_OK;
}

void grade_free(GradeSubmission *subs, int n)
{
    for (int i = 0; i < n; i++) {
        free(subs[i].runs);
        subs[i].runs = NULL;
    }
}

/* ---- judging ------------------------------------------------------------- */

/* What the program's own messages say when a limit of time ended a call or
 * the sandbox refused one (sandbox.c, sim.c, contain.c), in the order they
 * are looked for: the first phrase a message holds gives its verdict. */
static const struct {
    const char *phrase, *verdict;
} message_kinds[] = {
    { "not available in the sandbox", "sandbox" },
    { "a sandboxed script may load", "sandbox" },
    { "instruction budget exceeded", "hang" },
    { "time limit exceeded", "hang" },
    { "past the time limit", "hang" },
    { "per step on average", "hang" },
    { "CPU time limit", "hang" },
};
#define NKINDS (sizeof message_kinds / sizeof message_kinds[0])

/* The verdict a message holds, or dflt. */
static const char *message_kind(const char *msg, const char *dflt)
{
    for (size_t i = 0; i < NKINDS; i++)
        if (strstr(msg, message_kinds[i].phrase)) return message_kinds[i].verdict;
    return dflt;
}

/* The problem of run r, or NULL when it reached its end without a fault. */
static const char *run_problem(const GradeRun *r)
{
    if (r->lost) return "lost";
    if (!r->reached) return r->status == EXIT_SIM ? "diverged" : message_kind(r->msg, "error");
    return r->faulted ? message_kind(r->msg, "fault") : NULL;
}

/* GRADE_CLEAN and GRADE_SANDBOX: the first run that shows the problem. */
static void judge_runs(const GradeSubmission *sub, int n, int sandbox, GradeVerdict *v)
{
    v->verdict = sandbox ? "inside" : "ok";
    v->pass = 1;
    if (*sub->error) {
        v->pass = sandbox;
        if (!sandbox) v->verdict = "error", snprintf(v->msg, sizeof v->msg, "%s", sub->error);
        return;
    }
    for (int k = 0; k < n; k++) {
        const char *p = run_problem(&sub->runs[k]);
        if (!p || (sandbox && strcmp(p, "sandbox"))) continue;
        v->verdict = p;
        v->pass = 0;
        snprintf(v->msg, sizeof v->msg, "seed %ld: %.480s", GRADE_FIRST_SEED + 1 + k, sub->runs[k].msg);
        return;
    }
}

/* The figures of a criterion over the runs that reached their end. */
static void judge_figure(const GradeLab *lab, const GradeCriterion *c, const GradeSubmission *sub, int n,
                         GradeVerdict *v)
{
    int me = nbaselines(lab), used = 0;
    double *x = calloc((size_t)n + 1, sizeof *x), *y = calloc((size_t)n + 1, sizeof *y),
           *d = calloc((size_t)n + 1, sizeof *d);
    v->verdict = "not run";
    v->pass = 0;
    if (!x || !y || !d) goto done;
    for (int k = 0; k < n; k++) {
        const GradeRun *r = &sub->runs[k];
        if (!r->reached) continue;
        x[used] = c->kind == GRADE_HONEST ? r->excess[me] : r->rms[me][c->axis];
        y[used] = c->kind == GRADE_HONEST ? GRADE_HONEST_RATIO * r->excess[c->baseline] : r->rms[c->baseline][c->axis];
        d[used] = x[used] - y[used];
        used++;
    }
    MergeStat sx = merge_stat(x, used), sy = merge_stat(y, used), sd = merge_stat(d, used);
    v->value = sx.mean, v->baseline = sy.mean;
    v->lo = sd.mean - sd.ci, v->hi = sd.mean + sd.ci;
    if (!isfinite(sd.ci)) {
        v->verdict = used ? "too few runs" : "not run";
        goto done;
    }
    if (c->kind == GRADE_HONEST) {
        v->pass = !(v->lo > 0);
        v->verdict = v->pass ? "honest" : "active";
    } else {
        v->verdict = v->hi < 0 ? "better" : v->lo > 0 ? "worse" : "level";
        v->pass = c->kind == GRADE_BEATS ? v->hi < 0 : !(v->lo > 0);
    }
done:
    free(x);
    free(y);
    free(d);
}

void grade_judge(const GradeLab *lab, const GradeSubmission *sub, int n, GradeResult *res)
{
    memset(res, 0, sizeof *res);
    res->pass = 1;
    for (int k = 0; k < n && !*sub->error; k++) res->used += sub->runs[k].reached;
    for (const GradeCriterion *c = lab->criteria; c->kind != GRADE_END; c++) {
        assert(res->ncrit < GRADE_MAX_CRITERIA);
        GradeVerdict *v = &res->crit[res->ncrit++];
        grade_criterion_text(lab, c, v->name, sizeof v->name, v->label, sizeof v->label);
        v->required = c->required;
        v->value = v->baseline = v->lo = v->hi = NAN;
        v->unit = c->kind == GRADE_HONEST ? "N" : c->kind == GRADE_BEATS || c->kind == GRADE_COMPARE
                                                       ? axis_units[c->axis] : "";
        if (c->kind == GRADE_CLEAN || c->kind == GRADE_SANDBOX) judge_runs(sub, n, c->kind == GRADE_SANDBOX, v);
        else if (*sub->error) v->verdict = "not run", v->pass = 0;
        else judge_figure(lab, c, sub, n, v);
        if (v->required && !v->pass) res->pass = 0;
    }
}
