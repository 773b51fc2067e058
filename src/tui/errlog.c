/*
 * errlog.c -- the children's stderr, drained and bounded (see errlog.h).
 *
 * The buffer holds the newest bytes; when a read would overflow it, whole
 * lines go from the front (a single line longer than what is left is cut
 * where it must be).  Lines are escaped only on the way out, so the bound
 * is on what the child wrote, not on its escapes.
 */
#include "errlog.h"

#include <errno.h>
#include <fcntl.h>
#include <string.h>
#include <unistd.h>

#include "sandbox_io.h"

/* One read: half the buffer, so that what it pushes out is never more
 * than what is held. */
#define READ_CHUNK (ERRLOG_KEEP / 2)
/* The longest line written out: the whole buffer, escaped (a byte is at
 * most four). */
#define LINE_MAX_ESC (4 * ERRLOG_KEEP + 1)

int errlog_open(ErrLog *g)
{
    int p[2];
    memset(g, 0, sizeof *g);
    g->rd = g->wr = -1;
    if (pipe(p)) return -1;
    g->rd = p[0];
    g->wr = p[1];
    fcntl(g->rd, F_SETFL, O_NONBLOCK);
    return 0;
}

int errlog_fd(const ErrLog *g) { return g->wr; }

/* Drops at least need bytes from the front, up to the end of a line when
 * there is one. */
static void drop_front(ErrLog *g, size_t need)
{
    const char *nl = need < g->len ? memchr(g->buf + need, '\n', g->len - need) : NULL;
    size_t cut = nl ? (size_t)(nl - g->buf) + 1 : need < g->len ? need : g->len;
    for (size_t i = 0; i < cut; i++) g->dropped += g->buf[i] == '\n';
    if (cut && g->buf[cut - 1] != '\n') g->dropped++;    /* the line it cut into */
    memmove(g->buf, g->buf + cut, g->len - cut);
    g->len -= cut;
    g->mark = g->mark > cut ? g->mark - cut : 0;
}

void errlog_drain(ErrLog *g)
{
    char chunk[READ_CHUNK];
    if (g->rd < 0) return;
    for (size_t total = 0; total < ERRLOG_READ_MAX;) {
        ssize_t n = read(g->rd, chunk, sizeof chunk);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) return;               /* EAGAIN: nothing more for now */
        if (g->len + (size_t)n > sizeof g->buf) drop_front(g, g->len + (size_t)n - sizeof g->buf);
        memcpy(g->buf + g->len, chunk, (size_t)n);
        g->len += (size_t)n;
        total += (size_t)n;
    }
}

void errlog_mark(ErrLog *g)
{
    errlog_drain(g);
    g->mark = g->len;
}

/* The n bytes at src, escaped into dst: a NUL, which would end the text
 * for sandbox_escape_text, becomes "\0". */
static void escape_bytes(char *dst, size_t len, const char *src, size_t n)
{
    char piece[ERRLOG_KEEP + 1];
    size_t out = 0;
    dst[0] = 0;
    for (size_t i = 0; i <= n && out + 1 < len;) {
        const char *nul = memchr(src + i, 0, n - i);
        size_t k = nul ? (size_t)(nul - (src + i)) : n - i;
        memcpy(piece, src + i, k);
        piece[k] = 0;
        out += sandbox_escape_text(dst + out, len - out, piece);
        if (!nul) break;
        if (out + 3 < len) out += (size_t)snprintf(dst + out, len - out, "\\0");
        i += k + 1;
    }
}

int errlog_last(const ErrLog *g, char *dst, size_t len)
{
    size_t end = g->len;
    dst[0] = 0;
    while (end > g->mark) {
        size_t start = end;
        while (start > g->mark && g->buf[start - 1] != '\n') start--;
        size_t n = end - start;
        while (n && strchr(" \t\r\n", g->buf[start + n - 1])) n--;
        if (n) {
            escape_bytes(dst, len, g->buf + start, n);
            for (char *p = dst; *p; p++)
                if (*p == '\t') *p = ' ';
            return 0;
        }
        if (start == g->mark) break;
        end = start - 1;                 /* before the newline that ends the line above */
    }
    return -1;
}

void errlog_dump(const ErrLog *g, FILE *f, const char *prefix)
{
    static char line[LINE_MAX_ESC];
    if (g->dropped) fprintf(f, "%s(%ld earlier lines dropped)\n", prefix, g->dropped);
    for (size_t i = 0; i < g->len;) {
        const char *nl = memchr(g->buf + i, '\n', g->len - i);
        size_t n = nl ? (size_t)(nl - (g->buf + i)) : g->len - i;
        escape_bytes(line, sizeof line, g->buf + i, n);
        fprintf(f, "%s%s\n", prefix, line);
        i += n + 1;
    }
}

void errlog_close(ErrLog *g)
{
    if (g->rd >= 0) close(g->rd);
    if (g->wr >= 0) close(g->wr);
    g->rd = g->wr = -1;
}
