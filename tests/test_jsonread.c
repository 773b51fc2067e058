/* test_jsonread.c -- the JSON reader takes what the JSON writer writes
 * (escapes, surrogate pairs, null, nesting) and refuses the rest, leaving
 * nothing to free. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "json.h"
#include "jsonread.h"
#include "testutil.h"

static void refused(const char *text, const char *why)
{
    Jv v;
    int rc = jv_read(text, &v);
    CHECK(rc == -1, "%s: refused (rc %d)", why, rc);
    CHECK(v.n == 0 && !v.items && !v.keys && !v.str, "%s: nothing left to free", why);
    jv_free(&v);
}

/* What json.h writes, read back. */
static void test_round_trip(void)
{
    char *buf = NULL;
    size_t len = 0;
    Json j;
    FILE *f = open_memstream(&buf, &len);
    json_init(&j, f);
    json_object(&j);
    json_knum(&j, "x", -1.25e-3);
    json_kstr(&j, "name", "a \"quoted\"\\ line\n\ttab \xc3\xa9 \xf0\x9f\x9a\x9a");
    json_knum(&j, "nan", NAN);
    json_key(&j, "list");
    json_array(&j);
    json_int(&j, 1);
    json_bool(&j, 1);
    json_null(&j);
    json_end(&j);
    json_end(&j);
    fclose(f);

    Jv v;
    CHECK(jv_read(buf, &v) == 0 && v.t == JV_OBJ && v.n == 4, "the writer's object reads: %s", buf);
    const char *name = jv_str(&v, "name");
    CHECK(name && strcmp(name, "a \"quoted\"\\ line\n\ttab \xc3\xa9 \xf0\x9f\x9a\x9a") == 0, "string back: %s",
          name ? name : "(none)");
    CHECK(jv_num(&v, "x") == -1.25e-3, "number back");
    CHECK(isnan(jv_num(&v, "nan")) && jv_get(&v, "nan")->t == JV_NULL, "NaN was written as null, reads as NAN");
    const Jv *list = jv_get(&v, "list");
    CHECK(list && list->t == JV_ARR && list->n == 3 && list->items[0].num == 1 && list->items[1].t == JV_BOOL &&
              list->items[1].num == 1 && list->items[2].t == JV_NULL,
          "array back");
    CHECK(jv_get(&v, "missing") == NULL && isnan(jv_num(&v, "missing")) && jv_str(&v, "x") == NULL,
          "absent members and members of another type");
    CHECK(jv_get(list, "name") == NULL && jv_get(NULL, "name") == NULL, "members of a non-object");
    jv_free(&v);
    free(buf);
}

static void test_escapes(void)
{
    Jv v;
    /* U+00E9 and U+1F69A (a surrogate pair) as UTF-8; a lone high
     * surrogate is kept as its three bytes */
    CHECK(jv_read("\"\\u00e9\\ud83d\\ude9a\\/\"", &v) == 0 && v.t == JV_STR &&
              strcmp(v.str, "\xc3\xa9\xf0\x9f\x9a\x9a/") == 0,
          "\\u escapes to UTF-8");
    jv_free(&v);
    CHECK(jv_read("  {\"a\": 1, \"a\": 2} \r\n", &v) == 0 && jv_num(&v, "a") == 1, "whitespace around; the first "
                                                                                     "of two members");
    jv_free(&v);
}

static void test_refused(void)
{
    refused("", "empty");
    refused("{\"a\": 1} x", "trailing text");
    refused("{\"a\": 1", "unclosed object");
    refused("[1, 2", "unclosed array");
    refused("{\"a\" 1}", "no colon");
    refused("{1: 2}", "a key that is no string");
    refused("\"abc", "unclosed string");
    refused("\"\\u12g4\"", "bad \\u escape");
    refused("[1,]", "a comma before the end");
    refused("{\"a\": [1, {\"b\": \"x\", \"c\": [tru]}]}", "an error deep inside");
    char deep[128];
    memset(deep, '[', 40);
    memset(deep + 40, ']', 40);
    deep[80] = '\0';
    refused(deep, "nesting of 40");
    deep[32] = deep[33] = deep[34] = deep[35] = deep[36] = deep[37] = deep[38] = deep[39] = ' ';
    deep[40] = deep[41] = deep[42] = deep[43] = deep[44] = deep[45] = deep[46] = deep[47] = ' ';
    Jv v;
    CHECK(jv_read(deep, &v) == 0, "nesting of 32 reads");
    jv_free(&v);
}

int main(void)
{
    test_round_trip();
    test_escapes();
    test_refused();
    return tu_done("test_jsonread");
}
