/* test_lua_util.h -- scratch files and one-call loading for the Lua layer tests. */
#ifndef CABLAB_TEST_LUA_UTIL_H
#define CABLAB_TEST_LUA_UTIL_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "script.h"

/* A fresh directory under /tmp for the files one test writes. */
static inline const char *tl_dir(void)
{
    static char dir[64];
    if (!dir[0]) {
        snprintf(dir, sizeof dir, "/tmp/cablab-test-XXXXXX");
        if (!mkdtemp(dir)) {
            perror("mkdtemp");
            exit(1);
        }
    }
    return dir;
}

/* Writes text to dir/name and returns the path (a static buffer per call slot). */
static inline const char *tl_write(const char *name, const char *text)
{
    static char paths[8][512];
    static int next;
    char *path = paths[next++ % 8];
    snprintf(path, 512, "%s/%s", tl_dir(), name);
    FILE *f = fopen(path, "wb");
    if (!f || fwrite(text, 1, strlen(text), f) != strlen(text) || fclose(f)) {
        perror(path);
        exit(1);
    }
    return path;
}

/* Loads text as a scenario file named name with fresh default options;
 * returns the status, err gets the message. */
static inline int tl_load(const char *name, const char *text, Scenario *scn, char *err, size_t errlen)
{
    ScriptOpts o;
    script_opts_default(&o);
    Script *s = script_new(&o, err, errlen);
    if (!s) return -1;
    int rc = script_load_scenario(s, tl_write(name, text), scn, err, errlen);
    script_free(s);
    return rc;
}

static inline double tl_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

#endif
