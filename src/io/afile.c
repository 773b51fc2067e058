/*
 * afile.c -- see afile.h.
 *
 * Only one atomic write is in progress at a time in cablab, so the signal
 * handler needs just the one path, kept in a static buffer it may read
 * without locking (unlink is async-signal-safe).
 */
#include "afile.h"

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static char pending[1100];
static volatile sig_atomic_t have_pending;

FILE *afile_open(AFile *a, const char *path, char *err, size_t errlen)
{
    const char *slash = strrchr(path, '/');
    size_t dirlen = slash ? (size_t)(slash - path + 1) : 0;
    memset(a, 0, sizeof *a);
    if (strlen(path) >= sizeof a->path || !*path || path[strlen(path) - 1] == '/') {
        snprintf(err, errlen, "%s: not a usable file name", path);
        return NULL;
    }
    snprintf(a->path, sizeof a->path, "%s", path);
    snprintf(a->tmp, sizeof a->tmp, "%.*s.%s.tmpXXXXXX", (int)dirlen, path, path + dirlen);
    int fd = mkstemp(a->tmp);
    if (fd < 0) {
        snprintf(err, errlen, "%s: cannot write here (%s)", path, strerror(errno));
        return NULL;
    }
    fchmod(fd, 0644);
    a->f = fdopen(fd, "w");
    if (!a->f) {
        close(fd);
        unlink(a->tmp);
        snprintf(err, errlen, "%s: %s", path, strerror(errno));
        return NULL;
    }
    memcpy(pending, a->tmp, sizeof pending);
    have_pending = 1;
    return a->f;
}

int afile_commit(AFile *a, char *err, size_t errlen)
{
    int bad = fflush(a->f) != 0 || ferror(a->f) || fsync(fileno(a->f)) != 0;
    bad |= fclose(a->f) != 0;
    a->f = NULL;
    if (!bad && rename(a->tmp, a->path) == 0) {
        have_pending = 0;
        return 0;
    }
    snprintf(err, errlen, "%s: could not be written (%s)", a->path, strerror(errno));
    unlink(a->tmp);
    have_pending = 0;
    return -1;
}

void afile_abort(AFile *a)
{
    if (a->f) fclose(a->f);
    a->f = NULL;
    unlink(a->tmp);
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
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
}
