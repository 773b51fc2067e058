/*
 * fuzz_fields.c -- libFuzzer target: field_set_text, the parser behind
 * `--set` and the TUI's edits, with one input applied to every field of
 * every scenario section (numbers, integers, booleans, enums, vectors,
 * strings, rule tables).
 *
 * Each field gets a fresh default Scenario, so that one field's bad value
 * cannot hide another's bug.  A refusal must come with a message, and a
 * string field must stay NUL-terminated inside its buffer.
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "scenario.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static Scenario def, s;   /* static: a Scenario is several kB */
    char err[256], prefix[80];
    char *text = malloc(size + 1);
    if (!text) return 0;
    memcpy(text, data, size);
    text[size] = 0;
    scenario_default(&def);
    const ScenarioSection *sec;
    for (int i = 0; (sec = scenario_section_at(i)); i++) {
        snprintf(prefix, sizeof prefix, "%s%s", sec->name, *sec->name ? "." : "");
        for (const Field *f = sec->fields; f->name; f++) {
            s = def;
            err[0] = 0;
            char *base = (char *)&s + sec->offset;
            if (field_set_text(f, base, text, prefix, err, sizeof err) != 0 && !*err) abort();
            if (f->kind == FIELD_STR && !memchr(base + f->offset, 0, (size_t)f->n)) abort();
        }
    }
    free(text);
    return 0;
}
