/*
 * json.h -- a small streaming JSON writer.
 *
 * Output is always valid JSON in valid UTF-8 whatever the data: strings
 * are escaped (quotes, backslashes, control characters as \u00XX), each
 * invalid UTF-8 sequence in them becomes U+FFFD, and a non-finite number
 * is written as null, since JSON has no NaN or infinity.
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
