/*
 * fields.h -- named, typed, range-checked fields of a configuration struct.
 *
 * Every configuration block of cablab (the vehicle parameter set, the road,
 * the actuator, each controller) describes its C struct with a table of
 * Field rows.  The Lua scenario loader, `--set key=value`, the JSON writer
 * and the docs all walk these tables, so a name means the same thing
 * everywhere and a bad value is rejected in one place, with the field named.
 */
#ifndef CABLAB_FIELDS_H
#define CABLAB_FIELDS_H

#include <stddef.h>

#include "emit.h"

typedef enum {
    FIELD_NUM,    /* double, checked against [lo, hi] */
    FIELD_INT,    /* int, checked against [lo, hi] */
    FIELD_BOOL,   /* int 0/1 */
    FIELD_ENUM,   /* int index into choices[] (NULL-terminated), given by name */
    FIELD_VEC,    /* n doubles, each checked against [lo, hi] */
    FIELD_STR,    /* char[n], copied and truncated-checked */
    FIELD_ENUMS   /* signed char[n], n names from choices[] (a rule table) */
} FieldKind;

typedef struct Field {
    const char *name;
    FieldKind kind;
    size_t offset;                 /* offsetof() in the owning struct */
    int n;                         /* FIELD_VEC/ENUMS: count; FIELD_STR: buffer size */
    double lo, hi;                 /* accepted range (inclusive) */
    const char *const *choices;    /* FIELD_ENUM only */
    const char *unit;              /* for help and docs, may be "" */
    const char *help;              /* one line */
} Field;

/* A table ends with a row whose name is NULL. */
const Field *field_find(const Field *table, const char *name);

/* Setters return 0, or -1 with a one-line reason in err naming the field
 * (prefix is prepended, e.g. "road." so that messages show the full path). */
int field_set_num(const Field *f, void *base, double v, const char *prefix,
                  char *err, size_t errlen);
int field_set_vec(const Field *f, void *base, const double *v, int n,
                  const char *prefix, char *err, size_t errlen);
int field_set_str(const Field *f, void *base, const char *s,
                  const char *prefix, char *err, size_t errlen);

/* Parses text the way `--set` gives it: a number, true/false, an enum name,
 * a comma-separated vector, a string, or for FIELD_ENUMS the n names
 * separated by spaces, commas or semicolons. */
int field_set_text(const Field *f, void *base, const char *text,
                   const char *prefix, char *err, size_t errlen);

/* Reads a field as a double (NUM, INT, BOOL, ENUM index); NAN otherwise. */
double field_get_num(const Field *f, const void *base);

/* FNV-1a of n bytes, continuing from h (start with FIELD_HASH_SEED). */
#define FIELD_HASH_SEED 14695981039346656037ull
unsigned long long field_hash_bytes(unsigned long long h, const void *p, size_t n);

/* A hash of every field's value in the struct at base: equal settings give
 * equal hashes (what a reload compares). */
unsigned long long field_hash(const Field *table, const void *base, unsigned long long h);

/* 1 if the structs at a and b hold the same value in every field of table
 * except those named in skip (NULL-terminated, may be NULL). */
int field_equal(const Field *table, const void *a, const void *b, const char *const *skip);

/* Writes every field of the struct at base through e, by name: numbers,
 * lists of numbers, choices and booleans as JSON and Lua would have them
 * (what a result file records of the settings it ran with). */
void field_emit(Emit *e, const Field *table, const void *base);

/* The closest of a set of names to a misspelt one, for "did you mean":
 * feed every candidate to field_suggest; best stays NULL when none is
 * close enough to be a plausible typo. */
typedef struct FieldSuggest {
    const char *name, *best;
    int dist;
} FieldSuggest;
void field_suggest(FieldSuggest *sg, const char *candidate);

/* "number", "integer", "boolean", "one of A|B|C", "3 numbers", "string". */
const char *field_kind_name(const Field *f, char *buf, size_t len);

#endif
