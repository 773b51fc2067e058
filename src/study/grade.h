/*
 * grade.h -- a student's controller graded on a lab's rubric: the engine
 * of `cablab grade`.
 *
 * The rubric of every gradable lab is one row of the table in grade.c: the
 * lab's scenario, the baselines the submission runs beside (the first is
 * passive) and its criteria.  A submission is graded on road seeds
 * GRADE_FIRST_SEED + 1 .. GRADE_FIRST_SEED + n, which no lab scenario or
 * answer key uses, so a controller tuned on the lab's own road meets roads
 * it has not seen.  Each seed is one run of the lab's scenario whose
 * controllers are the baselines and the submission, on the same road.
 *
 * The kinds of criterion:
 *   GRADE_CLEAN    the submission loads and every run ends without a fault
 *                  of its lane; the verdict names the first problem:
 *                  "error" (it does not load), "fault" (an error, a NaN or
 *                  the wrong number of forces: the lane fell back to
 *                  passive), "hang" (a limit of time ended it: the
 *                  instruction budget, the step time, or its process killed
 *                  past its call's time limit), "sandbox" (it reached for
 *                  what the sandbox refuses), "diverged", "lost";
 *   GRADE_SANDBOX  no run met a sandbox refusal (io, os, files outside the
 *                  submission's folder): verdict "inside" or "sandbox";
 *   GRADE_BEATS    the submission's RMS of one cab axis below a baseline's:
 *                  the 95 % interval of the paired differences over the
 *                  seeds (merge_stat) lies below 0: verdict "better";
 *                  "level" or "worse" otherwise;
 *   GRADE_COMPARE  the same interval as a verdict only: "better", "level"
 *                  (it holds 0) or "worse";
 *   GRADE_HONEST   semi-active by design: what the damper's band takes off
 *                  its requests, per request on average (clip_fraction x
 *                  clip_mean_n, N), is not above GRADE_HONEST_RATIO times
 *                  what it takes off the baseline's (the lab's clipped
 *                  skyhook, which asks for a force whatever the band):
 *                  "honest" unless the paired interval of value minus that
 *                  allowance lies wholly above 0, then "active".
 * A criterion is required or not; a submission passes when every required
 * one passes.  Figures count the runs that reached the scenario's end (a
 * faulted lane's figures after its fall-back included).
 *
 * Isolation: the submission is copied, with the lab's scenario, into a
 * folder of its own under a temporary directory before any run, so the
 * sandbox lets it load nothing but itself and the data dir's plugins and
 * modules (not a classmate's file), and a file edited during the grade does
 * not change it halfway.  Every run is a job of sweep_pool whose process
 * supervises the contained one (run_contained) that loads and runs the
 * scenario: a hang, a crash or a limit of one submission is its verdict,
 * and the others go on.  What a submission prints is dropped.
 *
 * Errors: the functions that can fail return a status (status.h) with a
 * message in err.  Threads: grade_all forks (sweep_pool): call it from a
 * process with one thread.  The table and the judging are pure.
 */
#ifndef CABLAB_GRADE_H
#define CABLAB_GRADE_H

#include <stddef.h>

#include "metrics.h"
#include "progress.h"
#include "script.h"
#include "sim.h"

/* The seeds graded are GRADE_FIRST_SEED + 1 .. GRADE_FIRST_SEED + n: the
 * labs use seeds 1 and 2. */
#define GRADE_FIRST_SEED 1000L
#define GRADE_DEFAULT_SEEDS 10
/* An interval needs two seeds; past this a grade is a study (docs/batch.md). */
#define GRADE_MIN_SEEDS 2
#define GRADE_MAX_SEEDS 1000
/* A semi-active design loses to the band at most this many times what the
 * clipped skyhook, which ignores the band, loses (docs/labs.md). */
#define GRADE_HONEST_RATIO 2.0
/* The largest submission copied [bytes]: the sandbox's own limit on a
 * source file. */
#define GRADE_MAX_SOURCE (16L << 20)
/* A message long enough for a path and a Lua error. */
#define GRADE_MSG 512

/* The teacher's --set assignments a grade takes. */
#define GRADE_MAX_SETS 64
#define GRADE_MAX_BASELINES 4
#define GRADE_MAX_CRITERIA 16

typedef enum { GRADE_END, GRADE_CLEAN, GRADE_SANDBOX, GRADE_BEATS, GRADE_COMPARE, GRADE_HONEST } GradeKind;

typedef struct GradeCriterion {
    GradeKind kind;
    int baseline;          /* index into GradeLab.baselines (BEATS, COMPARE, HONEST) */
    int axis;              /* METRICS_HEAVE, _PITCH or _ROLL (BEATS, COMPARE) */
    int required;          /* counts towards the pass */
} GradeCriterion;

typedef struct GradeLab {
    int lab;
    const char *title;
    const char *scenario;                       /* in the data dir */
    const char *baselines[GRADE_MAX_BASELINES]; /* controllers, NULL-ended; [0] is passive */
    GradeCriterion criteria[GRADE_MAX_CRITERIA];/* ended by GRADE_END */
} GradeLab;

/* The rubric of lab n, NULL when lab n grades no submission. */
const GradeLab *grade_lab(int n);
/* "3, 6, 7" into buf: the labs that have one, for messages. */
void grade_labs_text(char *buf, size_t len);

/* A criterion's name ("heave_vs_passive", the CSV's and JSON's) and label
 * ("heave RMS below passive", the table's). */
void grade_criterion_text(const GradeLab *lab, const GradeCriterion *c, char *name, size_t nlen, char *label,
                          size_t llen);

/* What the process of one run tells the grader. */
typedef struct GradeRun {
    int status;            /* the run's: EXIT_OK when it reached the scenario's end */
    int reached;           /* 1: the figures below hold (it reached the end) */
    int faulted;           /* the submission's lane fell back to passive */
    int killed;            /* its process was ended and the run done again */
    int lost;              /* the process of the run ended without a report */
    char msg[GRADE_MSG];   /* what stopped the run, or the submission's first fault */
    int nlanes;
    double rms[SIM_MAX_LANES][METRICS_NAXES];
    double excess[SIM_MAX_LANES];   /* mean force the band took off a request [N] */
} GradeRun;

/* One submission: the file as named, and where grade_stage copied it. */
typedef struct GradeSubmission {
    const char *file;      /* as given (not owned) */
    char stage[GRADE_MSG]; /* its folder: lab.lua and submission.lua; "" before staging */
    char error[GRADE_MSG]; /* why it could not be staged; "" when it was */
    GradeRun *runs;        /* one per seed, owned */
} GradeSubmission;

/* How the grader runs: the limits of each run and the teacher's --set
 * assignments (given before the grader's own: controllers and road.seed
 * are the grader's, and grade_check refuses them). */
typedef struct GradeOpts {
    ScriptOpts script;     /* script_opts_default with print dropped; not --trust */
    char *const *sets;     /* at most GRADE_MAX_SETS */
    int nsets;
    int seeds, jobs;
    Progress *progress;    /* counts the runs (sweep_pool), begun and ended by the caller; may be NULL */
} GradeOpts;

/* Defaults: seeds GRADE_DEFAULT_SEEDS, jobs the cores, a run's CPU time
 * 300 s, what a submission prints dropped. */
void grade_opts_default(GradeOpts *o);

/* The lab's scenario with its baselines and the teacher's sets loaded and
 * built once, in a contained process, before any submission runs: a
 * mistake of the teacher's is one message, not a failed grade for every
 * student.  Returns EXIT_OK or a status with a message. */
int grade_check(const GradeLab *lab, const GradeOpts *o, char *err, size_t errlen);

/* Makes the temporary directory the submissions are copied into (*root,
 * room for GRADE_MSG) and copies each; one that cannot be copied (too big,
 * unreadable) keeps the reason in its error and is graded as an "error".
 * Returns EXIT_OK, or EXIT_INPUT with a message when the directory or the
 * lab's copy cannot be made (the caller then calls grade_unstage). */
int grade_stage(const GradeLab *lab, const GradeOpts *o, GradeSubmission *subs, int n, char *root, char *err,
                size_t errlen);
/* Removes what grade_stage made (root "" : nothing). */
void grade_unstage(const GradeSubmission *subs, int n, const char *root);

/* Runs every staged submission on every seed, o->jobs processes at a time,
 * into subs[i].runs (allocated here, freed by grade_free).  Messages name
 * the submitted files, not their copies.  Returns EXIT_OK, or a status
 * with a message when the runs could not be started (no memory, no
 * process): a submission's own failure is in its runs. */
int grade_all(const GradeLab *lab, const GradeOpts *o, GradeSubmission *subs, int n, char *err, size_t errlen);
void grade_free(GradeSubmission *subs, int n);

/* One criterion judged.  value and baseline are means over the runs that
 * reached the end; lo, hi the 95 % interval of their paired differences
 * (value minus the allowance for GRADE_HONEST); NAN where a criterion has
 * no figure or too few runs. */
typedef struct GradeVerdict {
    char name[48], label[96];
    const char *unit;      /* "" without a figure */
    int required, pass;
    const char *verdict;
    double value, baseline, lo, hi;
    char msg[GRADE_MSG];   /* CLEAN and SANDBOX: the first problem, "" when none */
} GradeVerdict;

typedef struct GradeResult {
    int pass;
    int used;              /* runs that reached the end */
    int ncrit;
    GradeVerdict crit[GRADE_MAX_CRITERIA];
} GradeResult;

/* Judges the n runs of one submission (error: why it was not staged, ""
 * else) on the lab's rubric. */
void grade_judge(const GradeLab *lab, const GradeSubmission *sub, int n, GradeResult *res);

#endif
