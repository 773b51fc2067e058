/*
 * emit.h -- a writer of nested records, so one walker serves every format.
 *
 * A result is written once, by a function that walks its schema and calls
 * these hooks (metrics_emit, sim_emit_lane); the JSON writer and the Lua
 * module each implement them.  So `run --json` and `cablab.run` cannot
 * drift: their keys come from the same calls.  Inside an array, key is NULL.
 */
#ifndef CABLAB_EMIT_H
#define CABLAB_EMIT_H

typedef struct Emit Emit;
struct Emit {
    void *ud;
    void (*open)(Emit *e, const char *key, int is_array);   /* an object, or an array */
    void (*close)(Emit *e);
    void (*num)(Emit *e, const char *key, double v);         /* non-finite: null */
    void (*str)(Emit *e, const char *key, const char *s);
    void (*boolean)(Emit *e, const char *key, int v);
};

#endif
