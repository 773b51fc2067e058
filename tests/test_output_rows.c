/* test_output_rows.c -- the --out file of a program's cablab.output rows: the
 * name says the format, a CSV's header is the first row's keys and a row
 * with other keys is refused naming the key, cells are quoted and empty
 * where a number is not finite, JSON lines may differ from line to line,
 * and an aborted file leaves the previous one as it was. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "output.h"
#include "testutil.h"

static char *slurp(const char *path)
{
    FILE *f = fopen(path, "r");
    static char buf[4096];
    size_t n = f ? fread(buf, 1, sizeof buf - 1, f) : 0;
    buf[n] = '\0';
    if (f) fclose(f);
    return buf;
}

int main(void)
{
    char err[256] = "", dir[] = "/tmp/test_output.XXXXXX", csv[300], jsonl[300];
    CHECK(mkdtemp(dir) != NULL, "a directory");
    snprintf(csv, sizeof csv, "%s/rows.csv", dir);
    snprintf(jsonl, sizeof jsonl, "%s/rows.jsonl", dir);

    CHECK(output_check_name(csv, err, sizeof err) == 0 && output_check_name(jsonl, err, sizeof err) == 0 &&
              output_check_name("-", err, sizeof err) == 0,
          ".csv, .jsonl and - are names");
    CHECK(output_check_name("rows.txt", err, sizeof err) == -1 && strstr(err, "--out rows.txt"),
          "another name is refused: %s", err);

    Output o;
    const ScriptCell r1[] = { { "a", 'n', 1.5, NULL }, { "b", 's', 0, "x,\"y\"" } };
    const ScriptCell r2[] = { { "a", 'n', NAN, NULL }, { "b", 'b', 1, NULL } };
    const ScriptCell r3[] = { { "a", 'n', 2, NULL } };
    CHECK(output_open(&o, csv, err, sizeof err) == 0, "open: %s", err);
    CHECK(output_row(&o, r1, 2, err, sizeof err) == 0 && output_row(&o, r2, 2, err, sizeof err) == 0, "two rows");
    CHECK(output_row(&o, r3, 1, err, sizeof err) == -1 && strstr(err, "row 3 lacks \"b\""),
          "a row without b is refused: %s", err);
    CHECK(output_close(&o, 1, err, sizeof err) == 0, "committed: %s", err);
    const char *text = slurp(csv);
    CHECK(strcmp(text, "a,b\n1.5,\"x,\"\"y\"\"\"\n,true\n") == 0, "the CSV: header, quoted cell, empty NaN:\n%s",
          text);

    /* an aborted file leaves the committed one */
    CHECK(output_open(&o, csv, err, sizeof err) == 0 && output_row(&o, r3, 1, err, sizeof err) == 0, "reopened");
    output_close(&o, 0, err, sizeof err);
    CHECK(strcmp(slurp(csv), "a,b\n1.5,\"x,\"\"y\"\"\"\n,true\n") == 0, "an aborted file changes nothing");

    CHECK(output_open(&o, jsonl, err, sizeof err) == 0, "open jsonl: %s", err);
    CHECK(output_row(&o, r1, 2, err, sizeof err) == 0 && output_row(&o, r3, 1, err, sizeof err) == 0,
          "JSON lines may differ in keys");
    CHECK(output_close(&o, 1, err, sizeof err) == 0, "committed: %s", err);
    text = slurp(jsonl);
    CHECK(strcmp(text, "{\"a\":1.5,\"b\":\"x,\\\"y\\\"\"}\n{\"a\":2}\n") == 0, "the JSON lines:\n%s", text);

    unlink(csv);
    unlink(jsonl);
    rmdir(dir);
    return tu_done("test_output_rows");
}
