/*
 * sandbox_io.c -- what passes between untrusted scripts and the machine:
 * the source files they are read from, the paths they may name, and their
 * text on the way to a terminal.
 *
 * A path a script names (a plugin, a module) is resolved with realpath and
 * must then lie inside an allowed directory, so neither "../" nor a
 * symbolic link leads out.  Every source file is opened without blocking
 * (a FIFO would hang the open), must be a regular file (a device such as
 * /dev/zero would be read for ever) and has a bounded size.
 */
#include "sandbox_io.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <lauxlib.h>

int sandbox_open_source(const char *path, int nofollow, const char **why)
{
    int fd = open(path, O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC | (nofollow ? O_NOFOLLOW : 0));
    struct stat st;
    if (fd < 0) {
        *why = errno == ELOOP ? "a symbolic link" : strerror(errno);
        return -1;
    }
    *why = NULL;
    if (fstat(fd, &st) != 0) *why = strerror(errno);
    else if (!S_ISREG(st.st_mode)) *why = "not a regular file";
    else if ((uintmax_t)st.st_size > SANDBOX_MAX_SOURCE) *why = "larger than 16 MiB";
    if (*why) {
        close(fd);
        return -1;
    }
    return fd;
}

/* Reads all of fd (a regular file: it may still grow, hence the bound)
 * into a malloc'd buffer; -1 when it does not fit. */
static long read_bounded(int fd, char **text)
{
    size_t cap = 4096, n = 0;
    char *buf = malloc(cap);
    while (buf) {
        if (n == cap) {
            char *more = cap <= SANDBOX_MAX_SOURCE ? realloc(buf, cap * 2) : NULL;
            if (!more) break;
            buf = more;
            cap *= 2;
        }
        ssize_t r = read(fd, buf + n, cap - n);
        if (r < 0 && errno == EINTR) continue;
        if (r < 0) break;
        if (r == 0) {
            *text = buf;
            return (long)n;
        }
        n += (size_t)r;
        if (n > SANDBOX_MAX_SOURCE) break;
    }
    free(buf);
    return -1;
}

int sandbox_load_file(lua_State *L, const char *path, const char *name, int nofollow, int env_idx)
{
    env_idx = lua_absindex(L, env_idx);
    const char *why;
    char *text = NULL;
    int fd = sandbox_open_source(path, nofollow, &why);
    if (fd < 0) {
        lua_pushfstring(L, "%s: cannot open (%s)", name, why);
        return LUA_ERRFILE;
    }
    long size = read_bounded(fd, &text);
    close(fd);
    if (size < 0) {
        lua_pushfstring(L, "%s: cannot read (%s)", name, "larger than 16 MiB, or a read error");
        return LUA_ERRFILE;
    }
    /* a "#!" first line is skipped as lua does, keeping its newline so that
     * line numbers stay right */
    size_t skip = 0;
    if (size > 0 && text[0] == '#')
        while (skip < (size_t)size && text[skip] != '\n') skip++;
    lua_pushfstring(L, "@%s", name);
    int status = luaL_loadbufferx(L, text + skip, (size_t)size - skip, lua_tostring(L, -1), "t");
    free(text);
    lua_remove(L, -2);
    if (status == LUA_OK) {
        lua_pushvalue(L, env_idx);
        lua_setupvalue(L, -2, 1);
    }
    return status;
}

int sandbox_path_inside(const char *path, const char *const *roots, int n, char *real, size_t len)
{
    char full[PATH_MAX], root[PATH_MAX];
    if (!realpath(path, full) || strlen(full) >= len) return -1;
    snprintf(real, len, "%s", full);
    for (int i = 0; i < n; i++) {
        if (!roots[i] || !realpath(*roots[i] ? roots[i] : ".", root)) continue;
        size_t k = strlen(root);
        /* "/a/b" holds "/a/b/c", not "/a/bc"; "/" holds everything */
        if (strncmp(full, root, k) == 0 && (full[k] == '/' || (k == 1 && root[0] == '/'))) return 0;
    }
    return 1;
}

/* Length of the UTF-8 sequence at s (at most n bytes) and its code point,
 * or 0 when it is not well-formed (overlong, surrogate, beyond U+10FFFF). */
static int utf8_sequence(const unsigned char *s, size_t n, unsigned long *cp)
{
    static const unsigned long least[] = { 0, 0, 0x80, 0x800, 0x10000 };
    int len = s[0] < 0x80 ? 1 : s[0] >= 0xc2 && s[0] < 0xe0 ? 2 : s[0] >= 0xe0 && s[0] < 0xf0 ? 3
            : s[0] >= 0xf0 && s[0] < 0xf5 ? 4 : 0;
    if (len == 0 || (size_t)len > n) return 0;
    unsigned long c = len == 1 ? s[0] : s[0] & (0x3f >> (len - 1));
    for (int i = 1; i < len; i++) {
        if ((s[i] & 0xc0) != 0x80) return 0;
        c = c << 6 | (s[i] & 0x3f);
    }
    if (c < least[len] || c > 0x10ffff || (c >= 0xd800 && c <= 0xdfff)) return 0;
    *cp = c;
    return len;
}

size_t sandbox_escape_text(char *dst, size_t len, const char *src)
{
    const unsigned char *s = (const unsigned char *)src;
    size_t n = strlen(src), out = 0;
    if (len == 0) return 0;
    for (size_t i = 0; i < n;) {
        unsigned long cp = 0;
        int k = utf8_sequence(s + i, n - i, &cp);
        char esc[16];
        const char *piece = esc;
        size_t plen;
        if (k == 0) {
            plen = (size_t)snprintf(esc, sizeof esc, "\\%u", s[i]);
            k = 1;
        } else if ((cp < 0x20 && cp != '\n' && cp != '\t') || cp == 0x7f) {
            plen = (size_t)snprintf(esc, sizeof esc, "\\%lu", cp);
        } else if (cp >= 0x80 && cp <= 0x9f) {
            plen = (size_t)snprintf(esc, sizeof esc, "\\u{%lX}", cp);
        } else {
            piece = (const char *)s + i;
            plen = (size_t)k;
        }
        if (out + plen >= len) break;   /* whole pieces only: never half an escape */
        memcpy(dst + out, piece, plen);
        out += plen;
        i += (size_t)k;
    }
    dst[out] = 0;
    return out;
}

void sandbox_put_line(FILE *f, const char *line)
{
    size_t n = strlen(line);
    char *esc = isatty(fileno(f)) ? malloc(4 * n + 1) : NULL;   /* an escape is at most 4 bytes a byte */
    if (esc) sandbox_escape_text(esc, 4 * n + 1, line);
    fputs(esc ? esc : line, f);
    fputc('\n', f);
    free(esc);
}
