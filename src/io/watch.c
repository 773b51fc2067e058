/*
 * watch.c -- directory watches with inotify, stat() polling as the fallback.
 *
 * Each file remembers the inotify watch of its directory (several files in
 * one directory share it: inotify hands back the same descriptor) or -1
 * when that watch could not be set up (no inotify, the directory does not
 * exist yet, the per-user watch limit).  Files without a watch are polled,
 * so one unwatchable directory does not blind the others.
 */
#include "watch.h"

#include <stdlib.h>
#include <string.h>
#include <sys/inotify.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

/* What a save looks like from the directory: written in place, renamed
 * over, or deleted and created again. */
#define WATCH_MASK (IN_CLOSE_WRITE | IN_MOVED_TO | IN_MOVED_FROM | IN_CREATE | IN_DELETE)

/* What stat() tells about a file, enough to see any save. */
typedef struct WatchStamp {
    int exists;
    ino_t ino;
    off_t size;
    struct timespec mtime;
} WatchStamp;

typedef struct WatchFile {
    char *dir;            /* the directory we watch */
    char *base;           /* the file's name in it */
    char *path;           /* as given, for stat() */
    int wd;               /* inotify watch of dir, -1: polled */
    WatchStamp stamp;     /* last seen (polled files) */
} WatchFile;

struct Watch {
    int fd;               /* inotify instance, -1 when unavailable */
    WatchFile *files;
    int nfiles, cap;
    struct timespec last_poll;
};

static WatchStamp stamp_of(const char *path)
{
    WatchStamp s = { 0 };
    struct stat st;
    if (stat(path, &st) == 0) {
        s.exists = 1;
        s.ino = st.st_ino;
        s.size = st.st_size;
        s.mtime = st.st_mtim;
    }
    return s;
}

static int stamp_equal(const WatchStamp *a, const WatchStamp *b)
{
    return a->exists == b->exists && a->ino == b->ino && a->size == b->size &&
           a->mtime.tv_sec == b->mtime.tv_sec && a->mtime.tv_nsec == b->mtime.tv_nsec;
}

static double elapsed_ms(const struct timespec *since)
{
    struct timespec now;
    clock_gettime(CLOCK_MONOTONIC, &now);
    return 1e3 * (double)(now.tv_sec - since->tv_sec) + 1e-6 * (double)(now.tv_nsec - since->tv_nsec);
}

Watch *watch_new(void)
{
    Watch *w = calloc(1, sizeof *w);
    if (!w) return NULL;
    const char *mode = getenv("CABLAB_WATCH");
    w->fd = mode && strcmp(mode, "poll") == 0 ? -1 : inotify_init1(IN_NONBLOCK | IN_CLOEXEC);
    clock_gettime(CLOCK_MONOTONIC, &w->last_poll);
    return w;
}

void watch_free(Watch *w)
{
    if (!w) return;
    watch_clear(w);
    if (w->fd >= 0) close(w->fd);
    free(w->files);
    free(w);
}

/* Splits path into a freshly allocated directory and base name. */
static int split_path(const char *path, char **dir, char **base)
{
    const char *slash = strrchr(path, '/');
    if (!slash) {
        *dir = strdup(".");
        *base = strdup(path);
    } else {
        size_t n = slash == path ? 1 : (size_t)(slash - path);   /* "/x" lives in "/" */
        *dir = strndup(path, n);
        *base = strdup(slash + 1);
    }
    if (*dir && *base) return 0;
    free(*dir);
    free(*base);
    return -1;
}

int watch_add(Watch *w, const char *path)
{
    for (int i = 0; i < w->nfiles; i++)
        if (strcmp(w->files[i].path, path) == 0) return 0;
    if (w->nfiles == w->cap) {
        int cap = w->cap ? 2 * w->cap : 8;
        WatchFile *f = realloc(w->files, (size_t)cap * sizeof *f);
        if (!f) return -1;
        w->files = f;
        w->cap = cap;
    }
    WatchFile *f = &w->files[w->nfiles];
    if (split_path(path, &f->dir, &f->base)) return -1;
    f->path = strdup(path);
    if (!f->path) {
        free(f->dir);
        free(f->base);
        return -1;
    }
    f->wd = w->fd >= 0 ? inotify_add_watch(w->fd, f->dir, WATCH_MASK) : -1;
    f->stamp = stamp_of(path);
    w->nfiles++;
    return 0;
}

void watch_clear(Watch *w)
{
    for (int i = 0; i < w->nfiles; i++) {
        WatchFile *f = &w->files[i];
        /* a shared directory watch goes with its first file; the later
         * removals fail with EINVAL, which is harmless */
        if (f->wd >= 0) inotify_rm_watch(w->fd, f->wd);
        free(f->dir);
        free(f->base);
        free(f->path);
    }
    w->nfiles = 0;
}

int watch_fd(const Watch *w) { return w->fd; }

int watch_polling(const Watch *w)
{
    if (w->fd < 0) return 1;
    for (int i = 0; i < w->nfiles; i++)
        if (w->files[i].wd < 0) return 1;
    return 0;
}

int watch_timeout_ms(const Watch *w) { return watch_polling(w) ? WATCH_POLL_MS : -1; }

/* Drains the inotify queue; 1 if an event named one of our files. */
static int read_events(Watch *w)
{
    /* aligned as inotify(7) asks; holds many events per read */
    char buf[4096] __attribute__((aligned(__alignof__(struct inotify_event))));
    int changed = 0;
    ssize_t len;
    while ((len = read(w->fd, buf, sizeof buf)) > 0) {
        for (char *p = buf; p < buf + len;) {
            const struct inotify_event *ev = (const struct inotify_event *)p;
            if (ev->mask & IN_Q_OVERFLOW) changed = 1;   /* lost events: assume the worst */
            for (int i = 0; i < w->nfiles; i++) {
                WatchFile *f = &w->files[i];
                if (f->wd != ev->wd) continue;
                if (ev->mask & IN_IGNORED) {
                    f->wd = -1;      /* the directory went away: poll from now on */
                    changed = 1;
                } else if (ev->len && strcmp(ev->name, f->base) == 0) {
                    changed = 1;
                }
            }
            p += sizeof *ev + ev->len;
        }
    }
    return changed;
}

static int poll_files(Watch *w)
{
    int changed = 0;
    if (elapsed_ms(&w->last_poll) < WATCH_POLL_MS) return 0;
    clock_gettime(CLOCK_MONOTONIC, &w->last_poll);
    for (int i = 0; i < w->nfiles; i++) {
        WatchFile *f = &w->files[i];
        if (f->wd >= 0) continue;
        WatchStamp now = stamp_of(f->path);
        if (!stamp_equal(&now, &f->stamp)) changed = 1;
        f->stamp = now;
    }
    return changed;
}

int watch_check(Watch *w)
{
    int changed = w->fd >= 0 ? read_events(w) : 0;
    return poll_files(w) | changed;
}
