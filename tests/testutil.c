/* testutil.c -- see testutil.h. */
#include "testutil.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>

int tu_failures;

void tu_check(int cond, const char *file, int line, const char *fmt, ...)
{
    if (cond) return;
    va_list ap;
    va_start(ap, fmt);
    fprintf(stderr, "%s:%d: FAILED: ", file, line);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
    tu_failures++;
}

void tu_near(double a, double b, double tol, const char *file, int line, const char *what)
{
    int ok = fabs(a - b) <= tol;
    printf("  %-48s %.6g vs %.6g (tol %.3g) %s\n", what, a, b, tol, ok ? "ok" : "FAIL");
    tu_check(ok, file, line, "%s: %.9g vs %.9g, tol %.3g", what, a, b, tol);
}

void tu_rel(double a, double b, double rel, const char *file, int line, const char *what)
{
    int ok = fabs(a - b) <= rel * fabs(b);
    printf("  %-48s %.6g vs %.6g (rel %.3g) %s\n", what, a, b, rel, ok ? "ok" : "FAIL");
    tu_check(ok, file, line, "%s: %.9g vs %.9g, rel %.3g", what, a, b, rel);
}

int tu_done(const char *name)
{
    printf("%s: %s (%d failed checks)\n", name, tu_failures ? "FAILED" : "passed", tu_failures);
    return tu_failures ? 1 : 0;
}
