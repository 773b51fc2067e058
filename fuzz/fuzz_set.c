/*
 * fuzz_set.c -- libFuzzer target: `--set path=value` (scenario_set_text)
 * on arbitrary bytes, applied to a default Scenario.
 *
 * The bytes are what a user can type after --set, so they are handed over
 * as a C string: a NUL-terminated copy, cut at the first NUL as argv would
 * be.  Beyond "no crash, no undefined behaviour", the target checks the
 * documented contract: a refusal comes with a message.
 */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "scenario.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    Scenario s;
    char err[256] = "";
    char *text = malloc(size + 1);
    if (!text) return 0;
    memcpy(text, data, size);
    text[size] = 0;
    scenario_default(&s);
    if (scenario_set_text(&s, text, err, sizeof err) != 0 && !*err) abort();
    free(text);
    return 0;
}
