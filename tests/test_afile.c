/* test_afile.c -- atomic writes: the target appears only complete, an
 * aborted write leaves the previous file and no temporary behind. */
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "afile.h"
#include "testutil.h"

static int count_entries(const char *dir)
{
    int n = 0;
    DIR *d = opendir(dir);
    for (struct dirent *e; d && (e = readdir(d));)
        if (e->d_name[0] != '.' || (strcmp(e->d_name, ".") && strcmp(e->d_name, ".."))) n++;
    if (d) closedir(d);
    return n;
}

int main(void)
{
    char dir[] = "/tmp/cablab-afile-XXXXXX", path[256], err[256], got[64] = "";
    CHECK(mkdtemp(dir) != NULL, "temp dir");
    snprintf(path, sizeof path, "%s/out.csv", dir);
    AFile a;
    FILE *f = afile_open(&a, path, err, sizeof err);
    CHECK(f != NULL, "open: %s", err);
    fputs("first\n", f);
    CHECK(access(path, F_OK) != 0, "target absent while writing");
    CHECK(afile_commit(&a, err, sizeof err) == 0, "commit: %s", err);
    FILE *r = fopen(path, "r");
    CHECK(r && fgets(got, sizeof got, r) && strcmp(got, "first\n") == 0, "content after commit");
    if (r) fclose(r);
    f = afile_open(&a, path, err, sizeof err);
    fputs("half a fi", f);
    afile_abort(&a);
    r = fopen(path, "r");
    CHECK(r && fgets(got, sizeof got, r) && strcmp(got, "first\n") == 0, "abort keeps the previous file");
    if (r) fclose(r);
    CHECK(count_entries(dir) == 1, "no temporary file left (%d entries)", count_entries(dir));
    CHECK(afile_open(&a, "/nonexistent-dir/x.csv", err, sizeof err) == NULL && strstr(err, "/nonexistent-dir/x.csv"),
          "unwritable path named: %s", err);
    unlink(path);
    rmdir(dir);
    return tu_done("test_afile");
}
