/*
 * afile.h -- output files that appear only complete, and outputs that are
 * not files at all.
 *
 * What afile_open does depends on what the name is:
 *   - "-" or "/dev/stdout": the program's stdout, flushed (not closed) at
 *     commit;
 *   - an existing FIFO, character device or socket, or a name for an
 *     already open descriptor (/dev/stderr, /dev/fd/N, /proc/...): opened
 *     and written directly, never replaced, since replacing a pipe or a
 *     device by a regular file breaks whoever reads it (and, as root,
 *     the system);
 *   - a regular file or a new name: written atomically.  The data go to an
 *     unnamed file (O_TMPFILE) in the target's directory that is linked
 *     into place at commit, so an interrupted program, even by SIGKILL,
 *     leaves the previous complete file and nothing beside it.  Where the
 *     file system has no O_TMPFILE, a hidden ".NAME.tmp*" beside the
 *     target is renamed over it instead; the fatal signals remove it
 *     (afile_install_signal_cleanup), SIGKILL cannot.
 * A symbolic link to a regular file is followed: the file it points to is
 * replaced and the link stays.  An existing file keeps its permission
 * bits; a new one gets 0644 less the umask.
 *
 * CABLAB_AFILE=rename in the environment forces the named temporary file,
 * so that the tests reach that path on file systems that have O_TMPFILE.
 */
#ifndef CABLAB_AFILE_H
#define CABLAB_AFILE_H

#include <limits.h>
#include <stddef.h>
#include <stdio.h>

typedef enum { AFILE_STDOUT, AFILE_DIRECT, AFILE_TMPFILE, AFILE_RENAME } AFileKind;

typedef struct AFile {
    FILE *f;
    AFileKind kind;
    char name[PATH_MAX];    /* as the user gave it, for messages */
    char path[PATH_MAX];    /* what is replaced: name with links followed */
    char tmp[PATH_MAX];     /* AFILE_RENAME's temporary file, AFILE_TMPFILE's link at commit */
} AFile;

/* Opens the output for `name`.  Returns the stream, or NULL with a message
 * naming it. */
FILE *afile_open(AFile *a, const char *name, char *err, size_t errlen);

/* Finishes the output: flushes and checks every write, syncs and puts a
 * file into place, closes.  Returns 0, or -1 with a message naming the
 * file (an atomic write then leaves the previous file as it was). */
int afile_commit(AFile *a, char *err, size_t errlen);

/* Gives up: an atomic write leaves the previous file as it was; what was
 * written into a pipe or a device stays written. */
void afile_abort(AFile *a);

/* SIGINT, SIGTERM, SIGHUP and SIGQUIT remove the named temporary file in
 * progress, then end the program with the usual signal status.  A signal
 * that is ignored (nohup) stays ignored. */
void afile_install_signal_cleanup(void);

#endif
