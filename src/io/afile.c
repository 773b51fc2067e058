/*
 * afile.c -- see afile.h.
 *
 * An O_TMPFILE file has no name until commit, and a file cannot be linked
 * over an existing name, so commit links it under a fresh hidden name and
 * renames that over the target: the name exists for two system calls.
 * Linking goes through /proc/self/fd, which needs no privilege (linkat's
 * AT_EMPTY_PATH needs CAP_DAC_READ_SEARCH); without /proc the named
 * temporary file is used from the start.
 *
 * Only one atomic write is in progress at a time in cablab, so the signal
 * handler needs just the one name, kept in a static buffer it may read
 * without locking (unlink is async-signal-safe).
 */
#define _GNU_SOURCE     /* O_TMPFILE */
#include "afile.h"

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* A new file is readable by all, as the files of any other program. */
#define NEW_FILE_MODE 0644
/* Fresh temporary names tried before giving up: each clash means another
 * cablab with our pid's name left one behind, so a few are plenty. */
#define TMP_NAME_TRIES 100

static char pending[PATH_MAX];
static volatile sig_atomic_t have_pending;

static void set_pending(const char *tmp)
{
    have_pending = 0;
    memcpy(pending, tmp, sizeof pending);
    have_pending = 1;
}

static int fail(const AFile *a, int e, char *err, size_t errlen)
{
    snprintf(err, errlen, "%s: could not be written (%s)", a->name, strerror(e));
    return -1;
}

/* Names that stand for an open descriptor: writing through them must reach
 * that descriptor, and replacing them is meaningless. */
static int names_descriptor(const char *name)
{
    return !strncmp(name, "/dev/fd/", 8) || !strncmp(name, "/proc/", 6)
        || !strcmp(name, "/dev/stderr");
}

/* A hidden name beside the target, ".NAME.tmpPID-TRY", in a->tmp.
 * Returns -1 (errno ENAMETOOLONG) when it does not fit. */
static int tmp_name(AFile *a, int try)
{
    const char *slash = strrchr(a->path, '/');
    int dirlen = slash ? (int)(slash - a->path + 1) : 0;
    int n = snprintf(a->tmp, sizeof a->tmp, "%.*s.%s.tmp%ld-%d", dirlen, a->path,
                     a->path + dirlen, (long)getpid(), try);
    if (n < 0 || (size_t)n >= sizeof a->tmp) {
        errno = ENAMETOOLONG;
        return -1;
    }
    return 0;
}

/* The directory that holds a->path, for O_TMPFILE. */
static void dir_of(const AFile *a, char *dir, size_t len)
{
    const char *slash = strrchr(a->path, '/');
    if (!slash) snprintf(dir, len, ".");
    else if (slash == a->path) snprintf(dir, len, "/");
    else snprintf(dir, len, "%.*s", (int)(slash - a->path), a->path);
}

/* The unnamed file, or -1 with errno set; EOPNOTSUPP means "use a name". */
static int open_tmpfile(const AFile *a)
{
    const char *force = getenv("CABLAB_AFILE");
    char dir[PATH_MAX], proc[64];
    if (force && !strcmp(force, "rename")) {
        errno = EOPNOTSUPP;
        return -1;
    }
    dir_of(a, dir, sizeof dir);
    int fd = open(dir, O_TMPFILE | O_WRONLY | O_CLOEXEC, NEW_FILE_MODE);
    /* EISDIR: a kernel older than O_TMPFILE took it for O_DIRECTORY */
    if (fd < 0 && (errno == EISDIR || errno == EINVAL)) errno = EOPNOTSUPP;
    if (fd < 0) return -1;
    snprintf(proc, sizeof proc, "/proc/self/fd/%d", fd);
    if (access(proc, F_OK) != 0) {
        close(fd);
        errno = EOPNOTSUPP;
        return -1;
    }
    return fd;
}

static int open_named(AFile *a)
{
    for (int try = 0; try < TMP_NAME_TRIES; try++) {
        if (tmp_name(a, try)) return -1;
        /* O_EXCL: never follows a link someone planted under the name */
        int fd = open(a->tmp, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, NEW_FILE_MODE);
        if (fd >= 0) {
            set_pending(a->tmp);
            return fd;
        }
        if (errno != EEXIST) return -1;
    }
    return -1;
}

FILE *afile_open(AFile *a, const char *name, char *err, size_t errlen)
{
    struct stat st;
    memset(a, 0, sizeof *a);
    if (!strcmp(name, "-") || !strcmp(name, "/dev/stdout")) {
        snprintf(a->name, sizeof a->name, "stdout");
        a->kind = AFILE_STDOUT;
        return a->f = stdout;
    }
    size_t len = strlen(name);
    if (!len || len >= sizeof a->name || name[len - 1] == '/') {
        snprintf(err, errlen, "%.*s: not a usable file name", (int)(len < 200 ? len : 200), name);
        return NULL;
    }
    memcpy(a->name, name, len + 1);
    memcpy(a->path, name, len + 1);
    int exists = stat(name, &st) == 0;
    int fd;
    if ((exists && !S_ISREG(st.st_mode)) || names_descriptor(name)) {
        a->kind = AFILE_DIRECT;
        /* no O_CREAT, no O_TRUNC: a pipe or a device is written as it is */
        fd = open(name, O_WRONLY | O_NOCTTY | O_CLOEXEC);
    } else {
        char real[PATH_MAX];
        if (exists && realpath(name, real)) snprintf(a->path, sizeof a->path, "%s", real);
        a->kind = AFILE_TMPFILE;
        fd = open_tmpfile(a);
        if (fd < 0 && errno == EOPNOTSUPP) {
            a->kind = AFILE_RENAME;
            fd = open_named(a);
        }
        if (fd >= 0 && exists && fchmod(fd, st.st_mode & 0777) != 0) {
            int e = errno;
            close(fd);
            if (a->kind == AFILE_RENAME) unlink(a->tmp);
            errno = e;
            fd = -1;
        }
    }
    if (fd < 0) {
        snprintf(err, errlen, "%s: cannot write here (%s)", name, strerror(errno));
        have_pending = 0;
        return NULL;
    }
    if (!(a->f = fdopen(fd, "w"))) {
        int e = errno;
        close(fd);
        if (a->kind == AFILE_RENAME) unlink(a->tmp);
        have_pending = 0;
        snprintf(err, errlen, "%s: %s", name, strerror(e));
    }
    return a->f;
}

/* Gives the unnamed file a->path as its name. */
static int link_into_place(AFile *a, FILE *f)
{
    char proc[64];
    snprintf(proc, sizeof proc, "/proc/self/fd/%d", fileno(f));
    for (int try = 0; try < TMP_NAME_TRIES; try++) {
        if (tmp_name(a, try)) return -1;
        set_pending(a->tmp);
        if (linkat(AT_FDCWD, proc, AT_FDCWD, a->tmp, AT_SYMLINK_FOLLOW) == 0) {
            if (rename(a->tmp, a->path) == 0) return 0;
            int e = errno;
            unlink(a->tmp);
            errno = e;
            return -1;
        }
        if (errno != EEXIST) return -1;
    }
    return -1;
}

int afile_commit(AFile *a, char *err, size_t errlen)
{
    FILE *f = a->f;
    int rc = 0, e = 0;
    a->f = NULL;
    /* fflush reports a failed write of the buffer; ferror one of before */
    if (fflush(f) != 0) e = errno;
    else if (ferror(f)) e = EIO;
    if (a->kind == AFILE_STDOUT) return e ? fail(a, e, err, errlen) : 0;
    /* a pipe or a device has nothing to sync; a file must reach the disk
     * before its name does, or a crash can leave the name on no data */
    if (!e && a->kind != AFILE_DIRECT && fsync(fileno(f)) != 0) e = errno;
    if (!e && a->kind == AFILE_TMPFILE && link_into_place(a, f) != 0) e = errno;
    if (fclose(f) != 0 && !e) e = errno;
    if (!e && a->kind == AFILE_RENAME && rename(a->tmp, a->path) != 0) e = errno;
    if (e) {
        if (a->kind == AFILE_RENAME) unlink(a->tmp);
        rc = fail(a, e, err, errlen);
    }
    have_pending = 0;
    return rc;
}

void afile_abort(AFile *a)
{
    if (a->kind == AFILE_STDOUT) {
        fflush(a->f);
        a->f = NULL;
        return;
    }
    if (a->f) fclose(a->f);
    a->f = NULL;
    if (a->kind == AFILE_RENAME) unlink(a->tmp);
    have_pending = 0;
}

static void on_signal(int sig)
{
    if (have_pending) unlink(pending);
    signal(sig, SIG_DFL);
    raise(sig);
}

void afile_install_signal_cleanup(void)
{
    static const int sigs[] = { SIGINT, SIGTERM, SIGHUP, SIGQUIT };
    struct sigaction sa, old;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    for (size_t i = 0; i < sizeof sigs / sizeof sigs[0]; i++)
        if (sigaction(sigs[i], NULL, &old) == 0 && old.sa_handler != SIG_IGN)
            sigaction(sigs[i], &sa, NULL);
}
