/* testutil.h -- tiny assertion helpers shared by the C tests. */
#ifndef CABLAB_TESTUTIL_H
#define CABLAB_TESTUTIL_H

extern int tu_failures;

/* Records a failure (with file:line) when cond is false; keeps going. */
#define CHECK(cond, ...) tu_check((cond), __FILE__, __LINE__, __VA_ARGS__)
/* |a - b| <= tol */
#define CHECK_NEAR(a, b, tol, what) tu_near((a), (b), (tol), __FILE__, __LINE__, (what))
/* |a - b| <= rel * |b| */
#define CHECK_REL(a, b, rel, what) tu_rel((a), (b), (rel), __FILE__, __LINE__, (what))

void tu_check(int cond, const char *file, int line, const char *fmt, ...);
void tu_near(double a, double b, double tol, const char *file, int line, const char *what);
void tu_rel(double a, double b, double rel, const char *file, int line, const char *what);
/* Prints a summary and returns the process exit status. */
int tu_done(const char *name);

#endif
