/*
 * fuzz_scenario.c -- libFuzzer target: arbitrary bytes loaded as a
 * scenario file through the Lua layer (script_load_scenario), sandboxed,
 * which exercises the Lua parser behind the sandbox and cablab's
 * scenario-table validator (field names, types, ranges, controllers).
 *
 * script.h loads only from a path, so every input is written to one
 * temporary file of this process (mkstemps in /tmp, removed at exit).  The
 * instruction budget and the memory cap are kept small so that an input
 * that loops or allocates is stopped in milliseconds by the sandbox, as a
 * user's would be, instead of tripping the fuzzer's timeout.  The contract
 * checked beyond "no crash": the status is 0, 2 or 3, and a refusal comes
 * with a message.
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

#include "script.h"

#define FUZZ_LOAD_BUDGET 200000      /* VM instructions: well under 10 ms */
#define FUZZ_MEM_CAP (8u << 20)      /* bytes of Lua heap */
#define FUZZ_MAX_SIM_S 1.0           /* simulated seconds per input, all cablab.run/road calls */

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static char path[] = "/tmp/cablab-fuzz-XXXXXX.lua";

static void remove_path(void) { unlink(path); }

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static int have_path;
    ScriptOpts o;
    Scenario scn;
    char err[512] = "";

    if (!have_path) {
        int fd = mkstemps(path, 4);
        if (fd < 0) abort();
        close(fd);
        atexit(remove_path);
        have_path = 1;
    }
    FILE *f = fopen(path, "wb");
    if (!f) abort();
    if (fwrite(data, 1, size, f) != size || fclose(f)) abort();

    script_opts_default(&o);
    o.budget = o.load_budget = FUZZ_LOAD_BUDGET;
    o.mem_cap = FUZZ_MEM_CAP;
    o.max_sim_s = FUZZ_MAX_SIM_S;
    Script *s = script_new(&o, err, sizeof err);
    if (!s) abort();
    int rc = script_load_scenario(s, path, &scn, err, sizeof err);
    if ((rc != 0 && rc != 2 && rc != 3) || (rc && !*err)) abort();
    script_free(s);
    return 0;
}
