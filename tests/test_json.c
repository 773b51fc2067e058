/* test_json.c -- the JSON writer escapes every string and never writes NaN. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "json.h"
#include "testutil.h"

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
    return tu_done("test_json");
}
