/*
 * afile.h -- files written atomically: a temporary file beside the target,
 * renamed over it only when complete.
 *
 * An interrupted program therefore leaves either no file or the previous
 * complete one, never half a file.  SIGINT and SIGTERM remove the temporary
 * file of the write in progress (afile_install_signal_cleanup); SIGKILL
 * can leave a stray ".NAME.tmp*" beside the target, but never a partial NAME.
 */
#ifndef CABLAB_AFILE_H
#define CABLAB_AFILE_H

#include <stddef.h>
#include <stdio.h>

typedef struct AFile {
    FILE *f;
    char path[1024];
    char tmp[1100];
} AFile;

/* Opens a temporary file for `path`.  Returns the stream, or NULL with a
 * message naming the path. */
FILE *afile_open(AFile *a, const char *path, char *err, size_t errlen);

/* Flushes, syncs, closes and renames over the target.  Returns 0, or -1
 * (the temporary file is removed) with a message. */
int afile_commit(AFile *a, char *err, size_t errlen);

/* Gives up: closes and removes the temporary file. */
void afile_abort(AFile *a);

/* SIGINT/SIGTERM remove the temporary file in progress, then end the
 * program with the usual signal status. */
void afile_install_signal_cleanup(void);

#endif
