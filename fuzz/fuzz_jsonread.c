/*
 * fuzz_jsonread.c -- libFuzzer target: jv_read on arbitrary bytes, as
 * `cablab merge` reads a line of a sweep's results.
 *
 * Beyond "no crash, no leak", the target checks what jsonread.h promises:
 * on success a tree whose every object has a key per member and whose
 * every string is there; on failure an empty value.
 */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "jsonread.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void check_tree(const Jv *v)
{
    if (v->t == JV_STR && !v->str) abort();
    if ((v->t == JV_ARR || v->t == JV_OBJ) && v->n && !v->items) abort();
    if (v->t != JV_ARR && v->t != JV_OBJ && v->n) abort();
    for (int i = 0; i < v->n; i++) {
        if (v->t == JV_OBJ && (!v->keys || !v->keys[i] || jv_get(v, v->keys[i]) == NULL)) abort();
        check_tree(&v->items[i]);
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    /* a line as getline hands it over: NUL-terminated, cut at a NUL inside */
    char *text = malloc(size + 1);
    if (!text) return 0;
    memcpy(text, data, size);
    text[size] = '\0';
    Jv v;
    if (jv_read(text, &v) == 0) check_tree(&v);
    else if (v.n || v.items || v.keys || v.str) abort();
    jv_free(&v);
    free(text);
    return 0;
}
