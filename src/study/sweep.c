/*
 * sweep.c -- see sweep.h.
 *
 * Ranges are generated as start + i * step, never by repeated addition, so
 * 0.1:0.5:0.1 gives five values on every machine, and each value is
 * printed with the 10 significant digits of the JSON writer: the text that
 * goes into --set is the text that is written into the line.
 */
#define _GNU_SOURCE     /* sched_getaffinity, pipe2 */
#include "sweep.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <poll.h>
#include <sched.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "fields.h"
#include "status.h"

/* A range end within this fraction of a step still counts, so that
 * 0:1:0.1 ends at 1 despite round-off. */
#define RANGE_SLACK 1e-9
/* Room for one value's text: "%.10g" of a double, or a vector, a rule
 * table (49 terms) or a controllers list given as a list item. */
#define VALUE_MAX 512

void sweep_init(Sweep *s)
{
    memset(s, 0, sizeof *s);
    s->seed_axis = -1;
    s->size = 1;
}

void sweep_free(Sweep *s)
{
    for (int a = 0; a < s->naxes; a++) {
        for (long i = 0; i < s->axes[a].n; i++) free(s->axes[a].values[i]);
        free(s->axes[a].values);
        free(s->axes[a].key);
    }
    sweep_init(s);
}

int sweep_add_values(Sweep *s, const char *key, char *const *values, long n, char *err, size_t errlen)
{
    if (!*key) return snprintf(err, errlen, "a sweep needs KEY=LIST"), -1;
    if (n < 1) return snprintf(err, errlen, "%s: empty list", key), -1;
    if (s->naxes == SWEEP_MAX_AXES) return snprintf(err, errlen, "at most %d sweep axes", SWEEP_MAX_AXES), -1;
    for (int a = 0; a < s->naxes; a++)
        if (strcmp(s->axes[a].key, key) == 0) return snprintf(err, errlen, "%s: swept twice", key), -1;
    if (n > SWEEP_MAX_VARIANTS / s->size)
        return snprintf(err, errlen, "%s: the grid would have more than %ld variants", key, SWEEP_MAX_VARIANTS), -1;
    SweepAxis *ax = &s->axes[s->naxes];
    ax->key = strdup(key);
    ax->values = calloc((size_t)n, sizeof *ax->values);
    if (!ax->key || !ax->values) goto oom;
    for (ax->n = 0; ax->n < n; ax->n++) {
        if (!values[ax->n][0]) {
            snprintf(err, errlen, "%s: empty value in the list", key);
            goto fail;
        }
        if (!(ax->values[ax->n] = strdup(values[ax->n]))) goto oom;
    }
    if (strcmp(key, SWEEP_SEED_KEY) == 0) s->seed_axis = s->naxes;
    s->size *= n;
    s->naxes++;
    return 0;
oom:
    snprintf(err, errlen, "out of memory");
fail:
    for (long i = 0; i < ax->n; i++) free(ax->values[i]);
    free(ax->values);
    free(ax->key);
    memset(ax, 0, sizeof *ax);
    return -1;
}

static int number(const char *key, const char *text, double *v, char *err, size_t errlen)
{
    char *end;
    errno = 0;
    *v = strtod(text, &end);
    if (end == text || *end || errno == ERANGE || !isfinite(*v))
        return snprintf(err, errlen, "%s: \"%s\" is not a number", key, text), -1;
    return 0;
}

/* The values of a range, "start:stop[:step]" (step 1 by default, so that
 * road.seed=1:20 reads as it says) or "log:start:stop:n", as texts in *out
 * (n of them).  -1 with a message. */
static int range(const char *key, char *list, char ***out, long *n, char *err, size_t errlen)
{
    char *part[4];
    int nparts = 0, lg = strncmp(list, "log:", 4) == 0;
    int empty_part = list[0] == ':' || strstr(list, "::") || strchr(list, '\0')[-1] == ':';  /* strtok would skip it */
    for (char *p = list + (lg ? 4 : 0), *save = NULL; nparts < 4 && (p = strtok_r(p, ":", &save)); p = NULL)
        part[nparts++] = p;
    double a, b, c = 1;
    if (nparts < 2 + lg || nparts > 3 || empty_part)
        return snprintf(err, errlen, "%s: a range is start:stop[:step] or log:start:stop:n", key), -1;
    if (number(key, part[0], &a, err, errlen) || number(key, part[1], &b, err, errlen) ||
        (nparts == 3 && number(key, part[2], &c, err, errlen)))
        return -1;
    double count;
    if (lg) {
        if (a <= 0 || b <= 0) return snprintf(err, errlen, "%s: a log range needs start and stop above 0", key), -1;
        if (c < 1 || c != floor(c)) return snprintf(err, errlen, "%s: a log range needs a whole n >= 1", key), -1;
        count = c;
    } else {
        if (c == 0 || (b - a) / c < 0)
            return snprintf(err, errlen, "%s: the step %g does not go from %g to %g", key, c, a, b), -1;
        count = floor((b - a) / c + RANGE_SLACK) + 1;
    }
    if (count > SWEEP_MAX_VARIANTS)
        return snprintf(err, errlen, "%s: more than %ld values", key, SWEEP_MAX_VARIANTS), -1;
    *n = (long)count;
    *out = calloc((size_t)*n, sizeof **out);
    if (!*out) return snprintf(err, errlen, "out of memory"), -1;
    for (long i = 0; i < *n; i++) {
        double v = lg ? (*n == 1 ? a : a * pow(b / a, (double)i / (double)(*n - 1))) : a + (double)i * c;
        char text[32];
        snprintf(text, sizeof text, "%.10g", v);
        if (!((*out)[i] = strdup(text))) return snprintf(err, errlen, "out of memory"), -1;
    }
    return 0;
}

/* The items of "a,b,c" (or "a;b;c"), pointing into list, which is cut. */
static int items(const char *key, char *list, char ***out, long *n, char *err, size_t errlen)
{
    const char *sep = strchr(list, ';') ? ";" : ",";
    long count = 1;
    for (const char *p = list; *p; p++) count += *p == *sep;
    if (!(*out = calloc((size_t)count, sizeof **out))) return snprintf(err, errlen, "out of memory"), -1;
    *n = 0;
    for (char *p = list;; p++) {
        char *end = p + strcspn(p, sep);
        int last = !*end;
        *end = '\0';
        if (!*p) return snprintf(err, errlen, "%s: empty value in the list", key), -1;
        if (!((*out)[(*n)++] = strdup(p))) return snprintf(err, errlen, "out of memory"), -1;
        if (last) return 0;
        p = end;
    }
}

int sweep_add(Sweep *s, const char *spec, char *err, size_t errlen)
{
    const char *eq = strchr(spec, '=');
    char key[128], list[4096];
    if (!eq || eq == spec) return snprintf(err, errlen, "\"%s\": a sweep is KEY=LIST", spec), -1;
    snprintf(key, sizeof key, "%.*s", (int)(eq - spec), spec);
    if (!eq[1]) return snprintf(err, errlen, "%s: empty list", key), -1;
    if (strlen(eq + 1) >= sizeof list) return snprintf(err, errlen, "%s: the list is too long", key), -1;
    strcpy(list, eq + 1);
    char **values = NULL;
    long n = 0;
    int is_range = strchr(list, ':') && !strchr(list, ',') && !strchr(list, ';');
    int rc = is_range ? range(key, list, &values, &n, err, errlen) : items(key, list, &values, &n, err, errlen);
    if (!rc) rc = sweep_add_values(s, key, values, n, err, errlen);
    for (long i = 0; values && i < n; i++) free(values[i]);
    free(values);
    return rc;
}

long sweep_coord(const Sweep *s, long v, int a)
{
    for (int b = s->naxes - 1; b > a; b--) v /= s->axes[b].n;
    return v % s->axes[a].n;
}

long sweep_point(const Sweep *s, long v)
{
    long p = 0;
    for (int a = 0; a < s->naxes; a++)
        if (a != s->seed_axis) p = p * s->axes[a].n + sweep_coord(s, v, a);
    return p;
}

long sweep_npoints(const Sweep *s)
{
    return s->seed_axis < 0 ? s->size : s->size / s->axes[s->seed_axis].n;
}

long sweep_variant(const Sweep *s, long p, long k)
{
    long v = 0, stride = 1;
    for (int a = s->naxes - 1; a >= 0; a--) {
        long c = k;
        if (a != s->seed_axis) c = p % s->axes[a].n, p /= s->axes[a].n;
        v += c * stride;
        stride *= s->axes[a].n;
    }
    return v;
}

int sweep_sets(const Sweep *s, long v, char *buf, size_t len, char **sets)
{
    size_t used = 0;
    for (int a = 0; a < s->naxes; a++) {
        int k = snprintf(buf + used, len - used, "%s=%s", s->axes[a].key, s->axes[a].values[sweep_coord(s, v, a)]);
        if (k < 0 || (size_t)k >= len - used) return -1;
        sets[a] = buf + used;
        used += (size_t)k + 1;
    }
    return 0;
}

void sweep_name(const Sweep *s, long v, int with_seed, char *buf, size_t len)
{
    size_t used = 0;
    buf[0] = '\0';
    for (int a = 0; a < s->naxes && used < len; a++) {
        if (a == s->seed_axis && !with_seed) continue;
        int k = snprintf(buf + used, len - used, "%s%s=%s", used ? " " : "", s->axes[a].key,
                         s->axes[a].values[sweep_coord(s, v, a)]);
        if (k > 0) used += (size_t)k;
    }
    if (!buf[0]) snprintf(buf, len, "(the scenario as it is)");
}

/* Hashes a string with its terminator, so that "ab","c" differs from "a","bc". */
static unsigned long long hash_str(unsigned long long h, const char *t)
{
    return field_hash_bytes(h, t, strlen(t) + 1);
}

void sweep_id(const Sweep *s, const char *scenario, char *const *sets, int nsets, char id[17])
{
    unsigned long long h = hash_str(FIELD_HASH_SEED, scenario);
    for (int i = 0; i < nsets; i++) h = hash_str(h, sets[i]);
    for (int a = 0; a < s->naxes; a++) {
        h = hash_str(h, s->axes[a].key);
        for (long i = 0; i < s->axes[a].n; i++) h = hash_str(h, s->axes[a].values[i]);
    }
    snprintf(id, 17, "%016llx", h);
}

void sweep_json(Json *j, const Sweep *s, const char *id, const char *scenario, char *const *sets, int nsets)
{
    json_object(j);
    json_kstr(j, "id", id);
    json_kstr(j, "scenario", scenario);
    json_key(j, "sets");
    json_array(j);
    for (int i = 0; i < nsets; i++) json_str(j, sets[i]);
    json_end(j);
    json_key(j, "axes");
    json_array(j);
    for (int a = 0; a < s->naxes; a++) {
        json_object(j);
        json_kstr(j, "key", s->axes[a].key);
        json_key(j, "values");
        json_array(j);
        for (long i = 0; i < s->axes[a].n; i++) json_str(j, s->axes[a].values[i]);
        json_end(j);
        json_end(j);
    }
    json_end(j);
    json_kint(j, "variants", s->size);
    json_end(j);
}

int sweep_shard(const char *text, long *k, long *n, char *err, size_t errlen)
{
    char *end;
    errno = 0;
    *k = strtol(text, &end, 10);
    if (end == text || *end != '/') goto bad;
    const char *t = end + 1;
    *n = strtol(t, &end, 10);
    if (end == t || *end || errno) goto bad;
    if (*n < 1 || *k < 1 || *k > *n)
        return snprintf(err, errlen, "--shard %s: K must be 1 to N (shards are counted from 1)", text), -1;
    return 0;
bad:
    return snprintf(err, errlen, "--shard \"%s\": want K/N, e.g. 2/8", text), -1;
}

int sweep_in_shard(long v, long k, long n) { return v % n == k - 1; }

int sweep_cores(void)
{
    cpu_set_t set;
    if (sched_getaffinity(0, sizeof set, &set) == 0 && CPU_COUNT(&set) > 0) return CPU_COUNT(&set);
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n > 0 ? (int)n : 1;
}

/* ---- the pool ------------------------------------------------------------ */

typedef struct Slot {
    pid_t pid;
    int fd;                 /* read end of the job's pipe; -1 once at EOF */
    long job;
    char *buf;
    size_t len, cap;
    int status, done;
} Slot;

/* Starts job i in slot sl.  -1 when fork or pipe failed. */
static int start(Slot *sl, long i, PoolJob job, void *ud)
{
    int p[2];
    if (pipe2(p, O_CLOEXEC)) return -1;
    fflush(NULL);           /* or the child would write the parent's buffered output again */
    pid_t pid = fork();
    if (pid < 0) {
        close(p[0]);
        close(p[1]);
        return -1;
    }
    if (pid == 0) {
        close(p[0]);
        /* the parent's stdout is its result stream: what a job prints (a
         * trusted script's io.write) goes to stderr instead */
        dup2(STDERR_FILENO, STDOUT_FILENO);
        FILE *out = fdopen(p[1], "w");
        int rc = out ? job(ud, i, out) : EXIT_SIM;
        if (out && fclose(out) && !rc) rc = EXIT_INPUT;
        fflush(NULL);
        _exit(rc);          /* not exit: the parent's atexit handlers and buffers are its own */
    }
    close(p[1]);
    *sl = (Slot){ .pid = pid, .fd = p[0], .job = i };
    return 0;
}

/* Reads what is there; at EOF reaps the process.  -1 on a read error. */
static int drain(Slot *sl)
{
    if (sl->cap - sl->len < 4096) {
        size_t cap = sl->cap ? 2 * sl->cap : 16384;
        char *b = realloc(sl->buf, cap);
        if (!b) return -1;
        sl->buf = b, sl->cap = cap;
    }
    ssize_t k = read(sl->fd, sl->buf + sl->len, sl->cap - sl->len - 1);
    if (k < 0) return errno == EINTR || errno == EAGAIN ? 0 : -1;
    if (k > 0) {
        sl->len += (size_t)k;
        return 0;
    }
    close(sl->fd);
    sl->fd = -1;
    int ws;
    while (waitpid(sl->pid, &ws, 0) < 0 && errno == EINTR) {}
    sl->status = WIFEXITED(ws) ? WEXITSTATUS(ws) : EXIT_SIM;
    if (WIFSIGNALED(ws)) {
        fprintf(stderr, "cablab: a process of the pool died of signal %d\n", WTERMSIG(ws));
        sl->len = 0;        /* what it wrote may stop anywhere */
    }
    sl->done = 1;
    sl->buf[sl->len] = '\0';
    return 0;
}

/* A finished job whose result waits for an earlier one. */
typedef struct Finished {
    long job;
    int status;
    char *buf;
    size_t len;
} Finished;

int sweep_pool(int jobs, long n, PoolJob job, PoolDone done, void *ud, Progress *progress)
{
    if (jobs < 1) jobs = 1;
    if (jobs > n) jobs = (int)(n > 0 ? n : 1);
    Slot *slots = calloc((size_t)jobs, sizeof *slots);
    struct pollfd *pfd = calloc((size_t)jobs, sizeof *pfd);
    int *map = calloc((size_t)jobs, sizeof *map);
    /* a slot is free as soon as its job ends, so a slow job holds one core
     * only; the results that came early wait here */
    Finished *fin = NULL;
    size_t nfin = 0, capfin = 0;
    int rc = 0, running = 0;
    long next = 0, emitted = 0, finished = 0;   /* the next job to start, to hand back; those ended */
    if (!slots || !pfd || !map) rc = -1;
    while (!rc && emitted < n) {
        for (int s = 0; !rc && next < n && running < jobs; s++)
            if (!slots[s].pid) {
                if (start(&slots[s], next++, job, ud)) rc = -1;
                else running++;
            }
        for (size_t f = 0; !rc && f < nfin;)
            if (fin[f].job == emitted) {
                if (progress) progress_clear(progress);   /* done may write on the terminal */
                rc = done(ud, emitted++, fin[f].status, fin[f].buf ? fin[f].buf : "", fin[f].len);
                free(fin[f].buf);
                fin[f] = fin[--nfin];
                f = 0;
            } else {
                f++;
            }
        if (rc || emitted == n) break;
        int np = 0;
        for (int s = 0; s < jobs; s++)
            if (slots[s].pid) pfd[np] = (struct pollfd){ slots[s].fd, POLLIN, 0 }, map[np++] = s;
        if (poll(pfd, (nfds_t)np, -1) < 0 && errno != EINTR) rc = -1;
        for (int q = 0; !rc && q < np; q++) {
            Slot *sl = &slots[map[q]];
            if (!pfd[q].revents) continue;
            if (drain(sl)) {
                rc = -1;
            } else if (sl->done) {
                if (nfin == capfin) {
                    Finished *f = realloc(fin, (capfin ? 2 * capfin : 16) * sizeof *fin);
                    if (!f) {
                        rc = -1;
                        break;
                    }
                    fin = f, capfin = capfin ? 2 * capfin : 16;
                }
                fin[nfin++] = (Finished){ sl->job, sl->status, sl->buf, sl->len };
                *sl = (Slot){ 0 };
                running--;
                if (progress) progress_update(progress, ++finished, n, NULL);
            }
        }
    }
    /* stopped early: let the running jobs finish rather than leave them behind */
    for (int s = 0; slots && s < jobs; s++) {
        while (slots[s].pid && !slots[s].done)
            if (drain(&slots[s])) break;
        free(slots[s].buf);
    }
    for (size_t f = 0; f < nfin; f++) free(fin[f].buf);
    free(fin);
    free(slots);
    free(pfd);
    free(map);
    return rc;
}
