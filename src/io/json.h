/*
 * json.h -- a small streaming JSON writer.
 *
 * Output is always valid JSON in valid UTF-8 whatever the data: strings
 * are escaped (quotes, backslashes, control characters as \u00XX), each
 * invalid UTF-8 sequence in them becomes U+FFFD, and a non-finite number
 * is written as null, since JSON has no NaN or infinity.
 *
 * Errors: the writer does not check its writes.  A write error (a full
 * disk, a closed pipe) shows in ferror(f), which the caller checks after
 * the document, as an atomic file's commit does (afile.h); the calls then
 * keep writing into the failed stream harmlessly.  Nesting deeper than
 * JSON_MAX_DEPTH - 1 and a json_end with nothing open are programming
 * errors (asserted).  A Json belongs to the thread that writes its f.
 */
#ifndef CABLAB_JSON_H
#define CABLAB_JSON_H

#include <stdio.h>

#define JSON_MAX_DEPTH 16   /* cablab's documents nest four deep */

typedef struct Json {
    FILE *f;
    int depth;
    int count[JSON_MAX_DEPTH];   /* values written at each level, for commas */
    char close[JSON_MAX_DEPTH];  /* '}' or ']' for each open level */
    int after_key;
} Json;

void json_init(Json *j, FILE *f);
void json_object(Json *j);            /* { */
void json_array(Json *j);             /* [ */
void json_end(Json *j);               /* closes the innermost { or [ */
void json_key(Json *j, const char *k);
void json_str(Json *j, const char *s);
void json_num(Json *j, double v);
void json_int(Json *j, long v);
void json_bool(Json *j, int v);
void json_null(Json *j);

/* Shorthands for "key": value. */
void json_kstr(Json *j, const char *k, const char *s);
void json_knum(Json *j, const char *k, double v);
void json_kint(Json *j, const char *k, long v);

#endif
