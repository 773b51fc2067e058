/* test_csv.c -- the CSV reader takes what loggers and spreadsheets write
 * and refuses the rest with the line and column named. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "csv.h"
#include "testutil.h"

/* Reads text as a file; returns csv_read's status. */
static int read_text(const char *text, size_t len, const char *column, CsvSeries *s, char *err, size_t errlen)
{
    FILE *f = fmemopen((void *)text, len, "r");
    if (!f) return -2;
    int rc = csv_read(f, column, s, err, errlen);
    fclose(f);
    return rc;
}

#define READ(text, column, s, err) read_text((text), strlen(text), (column), (s), (err), sizeof (err))

/* The read must fail with a message containing want: one line, the line
 * number first. */
static void refused(const char *text, size_t len, const char *column, const char *want)
{
    CsvSeries s;
    char err[256] = "";
    int rc = read_text(text, len, column, &s, err, sizeof err);
    CHECK(rc == -1 && s.v == NULL && s.n == 0, "refused: rc %d for %s", rc, want);
    CHECK(strstr(err, want) != NULL, "message \"%s\" lacks \"%s\"", err, want);
    CHECK(strchr(err, '\n') == NULL && strchr(err, '\r') == NULL, "one line: \"%s\"", err);
    printf("  refused: %s\n", err);
}

static void test_good(void)
{
    CsvSeries s;
    char err[256] = "";
    CHECK(READ("t,ax,ay,az\n0,1,2,3\n0.01,4,5,6e-1\n", NULL, &s, err) == 0, "plain: %s", err);
    CHECK(s.n == 2 && s.t && s.t[1] == 0.01 && s.v[0] == 1 && s.v[1] == 4, "plain values");
    CHECK(strcmp(s.column, "ax") == 0 && strcmp(s.time, "t") == 0, "plain names %s %s", s.column, s.time);
    csv_free(&s);

    /* as European and Chinese loggers write: ';' between fields, decimal commas */
    CHECK(READ("t;az\n0;0,5\n0,001;-1,25e1\n", "az", &s, err) == 0, "semicolons and decimal commas: %s", err);
    CHECK(s.n == 2 && s.t[1] == 0.001 && s.v[0] == 0.5 && s.v[1] == -12.5, "decimal commas read as points");
    csv_free(&s);
    refused("t;az\n0;1,000.5\n", strlen("t;az\n0;1,000.5\n"), "az", "2: column 2");

    CHECK(READ("time,ax,az\n0,1,-2.5\n1,1,+3\n", "az", &s, err) == 0, "by name: %s", err);
    CHECK(s.n == 2 && s.v[0] == -2.5 && s.v[1] == 3, "by name values");
    csv_free(&s);

    /* no time column: the first numeric one is the data */
    CHECK(READ("label,az\nx,0.5\ny,0.25\n", NULL, &s, err) == 0, "no time: %s", err);
    CHECK(s.t == NULL && s.n == 2 && s.v[1] == 0.25 && strcmp(s.column, "az") == 0 && !*s.time,
          "no time column values");
    csv_free(&s);

    /* CRLF, a byte order mark, quoted names, spaces, blank lines at the end */
    CHECK(READ("\xEF\xBB\xBF\"Time_s\", \"cab az\"\r\n 0 , \"1.5\" \r\n1,2\r\n\r\n  \r\n", "cab az", &s, err) == 0,
          "spreadsheet flavour: %s", err);
    CHECK(s.n == 2 && s.t && s.t[1] == 1 && s.v[0] == 1.5 && strcmp(s.time, "Time_s") == 0,
          "spreadsheet flavour values");
    csv_free(&s);

    CHECK(READ("\"a \"\"b\"\"\",t\n1,0\n", "a \"b\"", &s, err) == 0 && s.n == 1 && s.v[0] == 1, "doubled quotes: %s",
          err);
    csv_free(&s);
    csv_free(&s);   /* twice is harmless */
}

/* A string literal that may hold NUL bytes, and its length. */
#define REFUSED(lit, column, want) refused((lit), sizeof (lit) - 1, (column), (want))

static void test_bad(void)
{
    REFUSED("t,az\n0,1\n0.1,2\n0.2,1.2.3\n", NULL, "4: column 2: \"1.2.3\" is not a number");
    REFUSED("t,ax,ay,az_g\n0,1,2,3\n", "az", "1: no column \"az\"; columns are: t, ax, ay, az_g");
    REFUSED("t,ax\n0,1\n0.1,2\n", "t", "1: column \"t\" is the time column, not a measurement; columns are: t, ax");
    REFUSED("Time,ax\n0,1\n0.1,2\n", "Time", "1: column \"Time\" is the time column");
    REFUSED("", NULL, "1: the file is empty");
    REFUSED("\n\n", NULL, "the file is empty");
    REFUSED("t,az\n", NULL, "1: a header but no data rows");
    REFUSED("t,az\n0,1\n1,2,3\n", NULL, "3: 3 fields where the header has 2");
    REFUSED("t,az\n0,nan\n", NULL, "2: column 2: \"nan\" is not a number");
    REFUSED("t,az\n0,1e999\n", NULL, "is not a number");
    REFUSED("t,az\n0,0x10\n", NULL, "is not a number");
    REFUSED("t,az\n0,\n", NULL, "2: column 2: \"\" is not a number");
    REFUSED("t,az\n0,1\n0,2\n", NULL, "3: column 1: time 0 does not come after 0");
    REFUSED("t,az\n0,1\n\n1,2\n", NULL, "3: a blank line between data rows");
    REFUSED("t,az\n0,\"1\n", NULL, "2: column 2: the quote is not closed");
    REFUSED("t,az\n0,\"1\"x\n", NULL, "2: column 2: text after the closing quote");
    REFUSED("t,az,az\n0,1,2\n", "az", "column \"az\" appears twice");
    REFUSED("t,az\n0,\x1b[31m\n", NULL, "\"?[31m\" is not a number");
    REFUSED("t,az\n0,1\n1,\0\n", NULL, "3: a NUL byte");
    REFUSED("t\n0\n", NULL, "1: no data column besides the time column");
}

/* Lines and columns are bounded: a huge line is refused at its limit. */
static void test_limits(void)
{
    size_t n = 3 * CSV_MAX_LINE;
    char *big = malloc(n + 16);
    if (!big) {
        CHECK(0, "out of memory");
        return;
    }
    memcpy(big, "t,az\n0,", 7);
    memset(big + 7, '1', n);
    memcpy(big + 7 + n, "\n", 2);
    refused(big, strlen(big), NULL, "2: line longer than 4096 bytes");

    /* a line of exactly the limit is fine */
    memset(big + 5, '1', CSV_MAX_LINE);
    big[5] = '0', big[6] = ',';
    memcpy(big + 5 + CSV_MAX_LINE, "\n", 2);
    CsvSeries s;
    char err[256] = "";
    CHECK(read_text(big, strlen(big), NULL, &s, err, sizeof err) == -1 && strstr(err, "is not a number"),
          "a line of exactly the limit is read (and its huge number refused): %s", err);

    size_t cols = CSV_MAX_COLUMNS + 1, k = 0;
    for (size_t i = 0; i < cols; i++) k += (size_t)snprintf(big + k, 8, "%sc", i ? "," : "");
    big[k++] = '\n', big[k] = 0;
    refused(big, k, NULL, "1: more than 256 columns");
    free(big);

    /* a short err buffer is filled, never overrun */
    char small[8];
    CHECK(READ("t,ax\n0,1\n", "nope", &s, small) == -1 && strlen(small) == sizeof small - 1, "short err: %s", small);
}

int main(void)
{
    test_good();
    test_bad();
    test_limits();
    return tu_done("test_csv");
}
