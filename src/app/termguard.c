/*
 * termguard.c -- stderr (and a terminal's stdout) through an escaping
 * stream (termguard.h).
 *
 * glibc's fopencookie gives a FILE whose writes come here; each is cut at
 * carriage returns and NULs (which script_escape_text cannot take) and
 * into pieces that end on a whole UTF-8 character, escaped and written to
 * the descriptor.  The stream has no descriptor of its own (fileno is -1),
 * so the program asks isatty of STDERR_FILENO, never of fileno(stderr).
 */
#define _GNU_SOURCE
#include "termguard.h"

#include <errno.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "script.h"

/* Bytes escaped at a time: an escape is at most 4 bytes a byte. */
#define GUARD_PIECE 256

static int write_all(int fd, const char *p, size_t n)
{
    while (n > 0) {
        ssize_t w = write(fd, p, n);
        if (w < 0 && errno == EINTR) continue;
        if (w <= 0) return -1;
        p += w;
        n -= (size_t)w;
    }
    return 0;
}

static ssize_t guard_write(void *cookie, const char *buf, size_t size)
{
    int fd = (int)(intptr_t)cookie;
    char piece[GUARD_PIECE + 1], out[4 * GUARD_PIECE + 1];
    for (size_t i = 0; i < size;) {
        if (buf[i] == '\r' || buf[i] == '\0') {
            if (write_all(fd, buf[i] ? "\r" : "\\0", buf[i] ? 1 : 2)) return -1;
            i++;
            continue;
        }
        size_t n = 0;
        while (i + n < size && n < GUARD_PIECE && buf[i + n] != '\r' && buf[i + n] != '\0') n++;
        /* a piece cut for its length ends where a character starts */
        if (n == GUARD_PIECE && i + n < size)
            while (n > 1 && ((unsigned char)buf[i + n] & 0xC0) == 0x80) n--;
        memcpy(piece, buf + i, n);
        piece[n] = 0;
        if (write_all(fd, out, script_escape_text(out, sizeof out, piece))) return -1;
        i += n;
    }
    return (ssize_t)size;
}

/* A FILE that escapes into fd, buffered as mode says. */
static FILE *guarded(int fd, int mode)
{
    cookie_io_functions_t io = { .write = guard_write };
    FILE *f = fopencookie((void *)(intptr_t)fd, "w", io);
    if (f && setvbuf(f, NULL, mode, mode == _IONBF ? 0 : BUFSIZ) != 0) {
        fclose(f);
        f = NULL;
    }
    return f;
}

void term_guard(int with_stdout)
{
    FILE *f;
    if ((f = guarded(STDERR_FILENO, _IONBF))) stderr = f;
    if (with_stdout && isatty(STDOUT_FILENO) && (f = guarded(STDOUT_FILENO, _IOLBF))) {
        fflush(stdout);
        stdout = f;
    }
}
