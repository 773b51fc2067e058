/*
 * test_contain_filter.c -- the contained process itself (contain.h), below the
 * Lua layer: what the filter lets a child do and what ends it, and how
 * the supervisor reports the end.  A script cannot reach exec or a socket
 * (the sandbox has no such function), so these bodies are C: the filter
 * must hold even for code the sandbox never sees.
 */
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include "contain.h"
#include "status.h"
#include "testutil.h"

static const ContainLimits limits = { 2.0, 64u << 20 };

/* What each body tries; its exit status says what happened. */
static int body_exec(void *ud, void *reply)
{
    (void)ud, (void)reply;
    char *argv[] = { "/bin/true", NULL };
    execv(argv[0], argv);
    return 10;          /* not reached: the filter kills an exec */
}

static int body_socket(void *ud, void *reply)
{
    (void)ud, (void)reply;
    return socket(AF_INET, SOCK_STREAM, 0) >= 0 ? 10 : 11;
}

/* Opening for writing fails with EPERM; reading works; the answer goes
 * back through the reply. */
static int body_files(void *ud, void *reply)
{
    const char *dir = ud;
    char path[512];
    int *r = reply;
    snprintf(path, sizeof path, "%s/new.txt", dir);
    int fd = open(path, O_WRONLY | O_CREAT, 0644);
    r[0] = fd < 0 ? errno : 0;
    int rd = open("/proc/self/status", O_RDONLY);
    r[1] = rd >= 0;
    return 0;
}

/* A hang in C inside a "Lua call" whose time limit has passed. */
static int body_hang(void *ud, void *reply)
{
    (void)ud, (void)reply;
    contain_publish_who("plugins/hang.lua");
    contain_publish_step("hang", 1.5);
    atomic_store(&contain_board->lane, 2);
    struct timespec now;
    clock_gettime(CLOCK_MONOTONIC, &now);
    contain_publish_deadline((double)now.tv_sec + 1e-9 * (double)now.tv_nsec + 0.1);
    while (pause() == -1) {}    /* pause only returns -1 */
    return 0;
}

static int body_spin(void *ud, void *reply)
{
    (void)ud, (void)reply;
    volatile int spin = 1;      /* the supervisor ends it */
    while (spin) {}
    return 0;
}

static int body_exit(void *ud, void *reply)
{
    (void)ud, (void)reply;
    return EXIT_INPUT;
}

int main(void)
{
    ContainEnd end;
    int r[2] = { -1, -1 };

    CHECK(contain_run(&limits, body_exit, NULL, NULL, 0, &end) == 0, "contain_run starts a child");
    CHECK(!end.killed && end.status == EXIT_INPUT, "a child's exit status comes back (%d)", end.status);

    CHECK(contain_run(&limits, body_exec, NULL, NULL, 0, &end) == 0, "contain_run starts a child");
    CHECK(end.killed && strstr(end.why, "signal 31") && strstr(end.limit, "no exec"),
          "exec kills the child: %s: %s", end.why, end.limit);

    CHECK(contain_run(&limits, body_socket, NULL, NULL, 0, &end) == 0, "contain_run starts a child");
    CHECK(end.killed && strstr(end.why, "signal 31"), "a socket kills the child: %s", end.why);

    char dir[] = "/tmp/cablab-test_contain_filter-XXXXXX";
    CHECK(mkdtemp(dir) != NULL, "a scratch dir");
    CHECK(contain_run(&limits, body_files, dir, r, sizeof r, &end) == 0, "contain_run starts a child");
    CHECK(!end.killed && end.status == 0, "the file body ends (%s)", end.why);
    CHECK(r[0] == EPERM, "opening a new file for writing fails with EPERM (errno %d)", r[0]);
    CHECK(r[1] == 1, "opening a file for reading works");
    char path[600];
    snprintf(path, sizeof path, "%s/new.txt", dir);
    CHECK(access(path, F_OK) != 0, "no file was made");
    rmdir(dir);

    CHECK(contain_run(&limits, body_hang, NULL, NULL, 0, &end) == 0, "contain_run starts a child");
    CHECK(end.killed && strstr(end.limit, "past the time limit of its call"), "a hung call is killed: %s",
          end.limit);
    CHECK(strcmp(end.who, "plugins/hang.lua") == 0 && strcmp(end.ctrl, "hang") == 0 && end.lane == 2 &&
          end.t == 1.5, "the board names the call (%s, %s, lane %d, t %g)", end.who, end.ctrl, end.lane, end.t);
    char msg[600];
    contain_message(&end, msg, sizeof msg);
    CHECK(strstr(msg, "plugins/hang.lua: killed: still running 1.0 s past the time limit of its call") == msg,
          "the message: %s", msg);

    CHECK(contain_run(&limits, body_spin, NULL, NULL, 0, &end) == 0, "contain_run starts a child");
    CHECK(end.killed && strstr(end.limit, "CPU time limit of 2 s"), "a spinning child is stopped: %s", end.limit);
    CHECK(end.lane == -1 && !*end.who, "outside a call the board blames no one (%s)", end.who);

    return tu_done("test_contain_filter");
}
