/* test_json.c -- the JSON writer escapes every string, writes valid UTF-8
 * whatever bytes it is given, and never writes NaN.
 *
 * Hostile byte strings (overlong forms, surrogates, truncated sequences,
 * bytes above 0xF4, terminal escapes) are checked against the exact output;
 * then every two-byte string and many random longer ones go to Python,
 * whose strict UTF-8 decoder and JSON parser must accept the document and
 * whose decode(errors="replace") (the same U+FFFD per maximal invalid
 * prefix, Unicode 3.9) must give the same strings back. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

#include "json.h"
#include "testutil.h"

#define FFFD "\xEF\xBF\xBD"
/* random strings for Python: enough to meet each lead byte with every kind
 * of bad continuation many times over */
#define RANDOM_STRINGS 20000
#define RANDOM_MAX_LEN 12

/* The JSON string json_str writes for s, without its quotes. */
static char *encode(const char *s)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    Json j;
    json_init(&j, f);
    json_str(&j, s);
    fclose(f);
    memmove(buf, buf + 1, len - 2);
    buf[len - 2] = 0;
    return buf;
}

static const struct { const char *in, *out, *what; } cases[] = {
    { "caf\xC3\xA9 \xE2\x82\xAC \xF0\x9F\x98\x80", "caf\xC3\xA9 \xE2\x82\xAC \xF0\x9F\x98\x80", "valid 2-, 3- and 4-byte" },
    { "\xED\x9F\xBF\xEE\x80\x80\xF4\x8F\xBF\xBF", "\xED\x9F\xBF\xEE\x80\x80\xF4\x8F\xBF\xBF", "U+D7FF, U+E000, U+10FFFF kept" },
    { "\xC0\xAF", FFFD FFFD, "overlong '/' in two bytes" },
    { "\xE0\x80\xAF", FFFD FFFD FFFD, "overlong '/' in three bytes" },
    { "\xF0\x80\x80\xAF", FFFD FFFD FFFD FFFD, "overlong '/' in four bytes" },
    { "\xED\xA0\x80", FFFD FFFD FFFD, "high surrogate U+D800" },
    { "\xED\xBF\xBF", FFFD FFFD FFFD, "low surrogate U+DFFF" },
    { "\xF4\x90\x80\x80", FFFD FFFD FFFD FFFD, "above U+10FFFF" },
    { "\xF5\x80\x80\x80", FFFD FFFD FFFD FFFD, "lead byte 0xF5" },
    { "\xFE\xFF", FFFD FFFD, "0xFE, 0xFF" },
    { "\x80" "a\xBF", FFFD "a" FFFD, "lone continuation bytes" },
    { "a\xE2\x82", "a" FFFD, "truncated at the end: one replacement" },
    { "\xE2\x82" "z", FFFD "z", "truncated before ASCII" },
    { "\xF0\x9F\x98\xC3\xA9", FFFD "\xC3\xA9", "truncated before a valid sequence" },
    { "\x1B[31mred\x07", "\\u001b[31mred\\u0007", "terminal escape and bell" },
    { "\x7F", "\\u007f", "DEL" },
    { "\xC2\x9B" "31m\xC2\x85", "\\u009b31m\\u0085", "C1 controls CSI and NEL" },
    { "\xC2\xA0", "\xC2\xA0", "U+00A0 kept" },
    { "q\"b\\s\n\r\t", "q\\\"b\\\\s\\n\\r\\t", "quote, backslash, newline, return, tab" },
};

/* Python checks the document: [[hex of the bytes, the string], ...]. */
static const char py_check[] =
    "python3 -c '\n"
    "import json, sys\n"
    "d = json.loads(sys.stdin.buffer.read().decode(\"utf-8\"))\n"
    "bad = [(h, s) for h, s in d if bytes.fromhex(h).decode(\"utf-8\", \"replace\") != s]\n"
    "print(\"  python: %d strings, %d differ\" % (len(d), len(bad)), bad[:3])\n"
    "sys.exit(1 if bad else 0)'";

static void put_pair(Json *j, const unsigned char *s, size_t n)
{
    char hex[2 * RANDOM_MAX_LEN + 1];
    for (size_t i = 0; i < n; i++) snprintf(hex + 2 * i, 3, "%02x", s[i]);
    hex[2 * n] = 0;
    json_array(j);
    json_str(j, hex);
    json_str(j, (const char *)s);
    json_end(j);
}

/* Numerical Recipes' LCG, high bits only (the low ones are poor). */
static uint32_t lcg(uint32_t *seed)
{
    *seed = *seed * 1664525u + 1013904223u;
    return *seed >> 8;
}

static void python_agrees(void)
{
    FILE *py = popen(py_check, "w");
    CHECK(py != NULL, "python3 started");
    if (!py) return;
    Json j;
    unsigned char s[RANDOM_MAX_LEN + 1];
    uint32_t seed = 12345;      /* a fixed seed: the same strings every run */
    json_init(&j, py);
    json_array(&j);
    for (int a = 1; a < 256; a++)
        for (int b = 0; b < 256; b++) {
            s[0] = (unsigned char)a;
            s[1] = (unsigned char)b;
            s[2] = 0;
            put_pair(&j, s, b ? 2 : 1);
        }
    for (int i = 0; i < RANDOM_STRINGS; i++) {
        size_t n = 1 + lcg(&seed) % RANDOM_MAX_LEN;
        for (size_t k = 0; k < n; k++) {
            unsigned c = lcg(&seed) & 0xFF;
            /* three in four bytes high, where UTF-8 goes wrong; never NUL */
            s[k] = (unsigned char)(lcg(&seed) % 4 ? 0x80 | c : c ? c : 'x');
        }
        s[n] = 0;
        put_pair(&j, s, n);
    }
    json_end(&j);
    int st = pclose(py);
    if (WIFEXITED(st) && WEXITSTATUS(st) == 127) {
        printf("  (no python3: the decoder comparison is not run)\n");
        return;
    }
    CHECK(WIFEXITED(st) && WEXITSTATUS(st) == 0, "python parses the document and decodes alike");
}

int main(void)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    Json j;
    json_init(&j, f);
    json_object(&j);
    json_kstr(&j, "name", "a \"quoted\" back\\slash\nline\x01\x1f tab\t");
    json_knum(&j, "nan", NAN);
    json_knum(&j, "inf", -INFINITY);
    json_knum(&j, "x", 0.25);
    json_key(&j, "list");
    json_array(&j);
    json_int(&j, 1);
    json_object(&j);
    json_kint(&j, "k", 2);
    json_end(&j);
    json_null(&j);
    json_end(&j);
    json_end(&j);
    fclose(f);
    const char *want = "{\"name\":\"a \\\"quoted\\\" back\\\\slash\\nline\\u0001\\u001f tab\\t\","
                       "\"nan\":null,\"inf\":null,\"x\":0.25,\"list\":[1,{\"k\":2},null]}";
    printf("  %s\n", buf);
    CHECK(strcmp(buf, want) == 0, "document as expected:\n%s\n%s", buf, want);
    for (const char *p = buf; *p; p++) CHECK((unsigned char)*p >= 0x20, "no raw control character");
    free(buf);

    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        char *got = encode(cases[i].in);
        CHECK(strcmp(got, cases[i].out) == 0, "%s: got \"%s\"", cases[i].what, got);
        free(got);
    }
    python_agrees();
    return tu_done("test_json");
}
