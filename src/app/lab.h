/*
 * lab.h -- the labs of the course: the table that defines them, and what
 * an answer key reads of a question's run.
 *
 * A lab is a list of steps, each a question of the handout, the cablab
 * command that answers it and a key: a function that prints what the
 * answer is ("expected:") and why ("why:"), both from the numbers of the
 * command's --json document (its printed lines where it has none: the
 * lab's own steps) and from the models of the step's scenario, so the key
 * follows the scenario and never goes stale.
 * cmd_lab.c runs the steps (the engine); lab_table.c holds the table and
 * its keys; lab_linear.c the linearised ride the lab 2 keys compare with;
 * lab_terms.c lab 5.3's count of the fuzzy inputs over the terms.
 *
 * Contract: everything here is read-only after the program starts; the
 * LabRuns a key reads belong to the engine, which frees them after the
 * lab.  One thread.
 */
#ifndef CABLAB_LAB_H
#define CABLAB_LAB_H

#include "jsonread.h"
#include "scenario.h"

/* Which of the teacher's --set a step takes. */
typedef enum { LAB_SETS_NONE, LAB_SETS_ALL, LAB_SETS_VEHICLE } LabSets;

#define LAB_STEP_MAX_ARGS 24   /* lab 6's tune steps: 22 words and the NULL */
#define LAB_MAX_STEPS 10       /* lab 6: nine questions and its figure */

/* What one step printed, and its --json document when its command has one. */
typedef struct LabRun {
    char *out, *err;       /* stdout and stderr, NUL-terminated ("" when nothing) */
    Jv json;               /* JV_NULL: no document */
    char **argv;           /* the command as it ran, NULL-ended */
    Scenario scn;          /* the lab's scenario with the step's sets, for the keys */
    int has_scn;
} LabRun;

/* What a key reads: its step's run, its baseline's (the step it changes;
 * NULL when none), and every run of the lab so far by step index. */
typedef struct LabKey {
    const LabRun *run, *base;
    const LabRun *runs;
} LabKey;

typedef void (*LabKeyFn)(const LabKey *k);

/* In args: "@S" is the lab's scenario, "@D/..." a path in the data dir,
 * "@P" the --plot file; "KEY=@xF" is F times KEY's value in the lab's
 * scenario with the teacher's sets; "@TN" the fields that step N's tune
 * found (its --json document's "params"), as --set pairs. */
typedef struct LabStep {
    const char *question;
    const char *args[LAB_STEP_MAX_ARGS];   /* the command and its arguments, NULL-ended */
    LabSets sets;
    int base;              /* 1-based index of the step this one changes; 0: none */
    LabKeyFn key;          /* NULL only for the closing figure */
    int text;              /* 1: no --json document (a program prints its own) */
} LabStep;

typedef struct Lab {
    const char *title, *handout, *scenario;
    LabStep steps[LAB_MAX_STEPS];          /* the last one with "@P" is the figure */
} Lab;

/* The labs of the course, lab N at N - 1 (its size checked where the table is). */
#define LAB_COUNT 7
extern const Lab lab_table[LAB_COUNT];

/* The key's lines: "expected: ..." and "why: ...", wrapped to the terminal
 * width the rest of the key keeps. */
void lab_expect(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
void lab_why(const char *fmt, ...) __attribute__((format(printf, 1, 2)));

/* Run r's result for controller ctrl (its "results" entry), NULL if none. */
const Jv *lab_lane(const LabRun *r, const char *ctrl);

/* A number of lane ctrl by a dotted path ("rms.heave", "liftoffs"); NAN
 * when the run, the lane or the path is missing. */
double lab_num(const LabRun *r, const char *ctrl, const char *path);

/* Lab 5.3's step `terms SCENARIO [--set K=V]...`: the shares of the run's
 * steps whose fuzzy_pid heave inputs lie nearest each term (lab_terms.c).
 * An exit status; a message on stderr when it fails. */
int lab_cmd_terms(int argc, char **argv);

/* The linearised truck's cab RMS on the scenario's ISO 8608 road (lab_linear.c). */
typedef struct LabRide {
    double rms[3];         /* heave, pitch, roll acceleration */
} LabRide;

/* Which speed-dependent parts of the input follow the speed: the rear
 * wheels' delay L/v, the right track's coherence filter; a part not
 * following stays as at speed v_ref. */
enum { LAB_FOLLOW_DELAY = 1, LAB_FOLLOW_COHERENCE = 2, LAB_FOLLOW_ALL = 3 };

/* The RMS of the linearised truck of scn on scn's random road at speed v
 * with coherence coh (RoadCoherence), from the frequency responses of the
 * four wheels and the road's time PSD.  0, or -1 with a message. */
int lab_ride(const Scenario *scn, double v, int coh, int follow, double v_ref, LabRide *out, char *err,
             size_t errlen);

/* The correlation of the two tracks' road velocities over [f1, f2] Hz at
 * speed v under coherence coh (the real part of their cross-spectrum,
 * weighted by the velocity PSD). */
double lab_track_correlation(const Scenario *scn, double v, int coh, double f1, double f2);

#endif
