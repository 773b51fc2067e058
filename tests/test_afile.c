/* test_afile.c -- atomic writes, through O_TMPFILE and through the named
 * temporary file (CABLAB_AFILE=rename): the target appears only complete,
 * keeps its mode, and an aborted write leaves the previous file and no
 * temporary behind; a FIFO is written into, not replaced; "-" is stdout;
 * a failed write is reported by commit with the file's name. */
#include <dirent.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include "afile.h"
#include "testutil.h"

static int count_entries(const char *dir)
{
    int n = 0;
    DIR *d = opendir(dir);
    for (struct dirent *e; d && (e = readdir(d));)
        if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) n++;
    if (d) closedir(d);
    return n;
}

static int first_line_is(const char *path, const char *want)
{
    char got[64] = "";
    FILE *r = fopen(path, "r");
    int ok = r && fgets(got, sizeof got, r) && strcmp(got, want) == 0;
    if (r) fclose(r);
    return ok;
}

static void atomic(const char *dir, const char *kind)
{
    char path[256], err[256];
    struct stat st;
    snprintf(path, sizeof path, "%s/out.csv", dir);
    AFile a;
    FILE *f = afile_open(&a, path, err, sizeof err);
    CHECK(f != NULL, "%s: open: %s", kind, err);
    if (!f) return;
    fputs("first\n", f);
    CHECK(access(path, F_OK) != 0, "%s: target absent while writing", kind);
    CHECK(afile_commit(&a, err, sizeof err) == 0, "%s: commit: %s", kind, err);
    CHECK(first_line_is(path, "first\n"), "%s: content after commit", kind);
    CHECK(count_entries(dir) == 1, "%s: nothing beside the file (%d entries)", kind, count_entries(dir));

    chmod(path, 0600);
    f = afile_open(&a, path, err, sizeof err);
    fputs("second\n", f);
    CHECK(afile_commit(&a, err, sizeof err) == 0, "%s: commit over a file: %s", kind, err);
    CHECK(first_line_is(path, "second\n") && stat(path, &st) == 0 && (st.st_mode & 0777) == 0600,
          "%s: replaced, and the mode 0600 kept (%o)", kind, (unsigned)(st.st_mode & 0777));

    f = afile_open(&a, path, err, sizeof err);
    fputs("half a fi", f);
    afile_abort(&a);
    CHECK(first_line_is(path, "second\n"), "%s: abort keeps the previous file", kind);
    CHECK(count_entries(dir) == 1, "%s: no temporary file left (%d entries)", kind, count_entries(dir));
    unlink(path);
}

int main(void)
{
    char dir[] = "/tmp/cablab-afile-XXXXXX", path[256], err[256], got[64] = "";
    AFile a;
    CHECK(mkdtemp(dir) != NULL, "temp dir");
    atomic(dir, "O_TMPFILE");
    setenv("CABLAB_AFILE", "rename", 1);
    atomic(dir, "rename");
    unsetenv("CABLAB_AFILE");

    /* a FIFO with a reader already there, so that open does not block */
    snprintf(path, sizeof path, "%s/fifo", dir);
    CHECK(mkfifo(path, 0600) == 0, "mkfifo");
    int rd = open(path, O_RDONLY | O_NONBLOCK);
    FILE *f = afile_open(&a, path, err, sizeof err);
    CHECK(f != NULL, "open a FIFO: %s", err);
    if (f) {
        fputs("into the pipe\n", f);
        CHECK(afile_commit(&a, err, sizeof err) == 0, "commit into a FIFO: %s", err);
    }
    ssize_t n = read(rd, got, sizeof got - 1);
    got[n > 0 ? n : 0] = 0;
    CHECK(strcmp(got, "into the pipe\n") == 0, "the reader got the data (%s)", got);
    struct stat st;
    CHECK(stat(path, &st) == 0 && S_ISFIFO(st.st_mode), "still a FIFO");
    close(rd);
    unlink(path);

    CHECK(afile_open(&a, "-", err, sizeof err) == stdout, "- is stdout");
    CHECK(afile_commit(&a, err, sizeof err) == 0, "commit of stdout: %s", err);

    /* /dev/full of our own, so that a regression cannot replace the real one */
    snprintf(path, sizeof path, "%s/full", dir);
    if (mknod(path, S_IFCHR | 0600, makedev(1, 7)) == 0) {
        f = afile_open(&a, path, err, sizeof err);
        CHECK(f != NULL, "open a full device: %s", err);
        if (f) {
            fputs("no room\n", f);
            CHECK(afile_commit(&a, err, sizeof err) == -1 && strstr(err, path),
                  "a full device fails at commit, named: %s", err);
        }
        CHECK(stat(path, &st) == 0 && S_ISCHR(st.st_mode), "still a character device");
        unlink(path);
    } else {
        printf("  (no mknod here: the full-device case is not tried)\n");
    }

    CHECK(afile_open(&a, "/nonexistent-dir/x.csv", err, sizeof err) == NULL && strstr(err, "/nonexistent-dir/x.csv"),
          "unwritable path named: %s", err);
    CHECK(afile_open(&a, "", err, sizeof err) == NULL, "empty name refused");
    rmdir(dir);
    return tu_done("test_afile");
}
