/*
 * jsonread.h -- a small JSON reader: a text into a tree of values, enough
 * for the lines cablab itself writes (`run --jsonl`), strict about the rest.
 *
 * Numbers are read by strtod (so also "inf", "nan" and hex, which cablab
 * never writes and a caller checks as numbers), null is a number NAN of
 * type JV_NULL, strings are decoded to UTF-8 (\uXXXX, surrogate pairs),
 * and nesting deeper than 32 is refused.  Objects keep their members in
 * order and duplicates as they come: jv_get returns the first.  Nothing is
 * global; a tree may be read from any thread that owns it.
 */
#ifndef CABLAB_JSONREAD_H
#define CABLAB_JSONREAD_H

typedef enum { JV_NULL, JV_BOOL, JV_NUM, JV_STR, JV_ARR, JV_OBJ } JvType;

typedef struct Jv {
    JvType t;
    double num;             /* JV_NUM, JV_BOOL (0 or 1), JV_NULL (NAN) */
    char *str;              /* JV_STR: NUL-terminated */
    int n;
    char **keys;            /* JV_OBJ: n keys */
    struct Jv *items;       /* JV_ARR, JV_OBJ: n values */
} Jv;

/* Reads text, a NUL-terminated string holding one JSON value with only
 * whitespace around it, into *v, which the caller then frees with jv_free.
 * Returns 0, or -1 for text that is not such a value or when memory ran
 * out; *v is then empty (nothing to free, jv_free harmless). */
int jv_read(const char *text, Jv *v);

/* Frees what v holds (not v itself). */
void jv_free(Jv *v);

/* Object o's member key, or NULL when o is NULL, not an object or lacks it. */
const Jv *jv_get(const Jv *o, const char *key);

/* The number member key (null: NAN), or NAN when there is none. */
double jv_num(const Jv *o, const char *key);

/* The string member key, or NULL when there is none. */
const char *jv_str(const Jv *o, const char *key);

#endif
