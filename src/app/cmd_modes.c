/*
 * cmd_modes.c -- `cablab modes`: natural frequencies, damping ratios and
 * dominant motion of the truck linearised about static equilibrium.
 */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "json.h"
#include "linear.h"

static const char usage[] =
    "usage: cablab modes [--json] [--set vehicle.NAME=VALUE]...\n"
    "\n"
    "Prints the ten modes of the truck linearised about its static equilibrium:\n"
    "the undamped natural frequency (K phi = w^2 M phi), the modal damping ratio\n"
    "phi'C phi / (2 w phi'M phi) and the body and direction with the most modal\n"
    "kinetic energy.  --set changes a vehicle parameter (names in docs/model.md).\n"
    "\n"
    "  --json          one JSON document: {\"modes\": [{\"freq_hz\", \"damping_ratio\", \"dominant\"}]}\n"
    "  --set K=V       override a vehicle parameter, e.g. --set vehicle.cab_mass=1100\n"
    "  -h, --help      this text\n";

typedef struct ModesArgs {
    Scenario scn;
    int json;
} ModesArgs;

/* --set K=V, of the vehicle only: nothing else moves a mode. */
static int vehicle_set(const char *cmd, const CliOpt *opt, char *const *vals, void *at)
{
    char err[256];
    (void)opt;
    if (strncmp(vals[0], "vehicle.", 8) != 0)
        return cli_fail(cmd, "--set %s: only vehicle.* settings change the modes", vals[0]);
    return scenario_set_text(&((ModesArgs *)at)->scn, vals[0], err, sizeof err) ? cli_fail(cmd, "%s", err) : 0;
}

static const CliOpt options[] = {
    { "--json", CLI_FLAG, .off = offsetof(ModesArgs, json) },
    { "--set", CLI_CALL, .call = vehicle_set },
    { .kind = CLI_END },
};

int cmd_modes(int argc, char **argv)
{
    ModesArgs a = { .json = 0 };
    Model m;
    Linear lin;
    Mode modes[NQ];
    char err[256];

    scenario_default(&a.scn);
    int rc = cli_parse("modes", usage, options, argc, argv, &a);
    if (rc) return rc == CLI_HELPED ? EXIT_OK : rc;
    if (model_init(&m, &a.scn.vehicle, err, sizeof err)) return cli_fail("modes", "%s", err);
    if (linear_new(&lin, &m) || linear_modes(&lin, modes)) {
        fprintf(stderr, "cablab modes: the eigenvalue problem could not be solved\n");
        return EXIT_SIM;
    }
    linear_free(&lin);
    if (a.json) {
        Json j;
        json_init(&j, stdout);
        json_object(&j);
        json_key(&j, "modes");
        json_array(&j);
        for (int k = 0; k < NQ; k++) {
            json_object(&j);
            json_knum(&j, "freq_hz", modes[k].freq_hz);
            json_knum(&j, "damping_ratio", modes[k].damping_ratio);
            json_kstr(&j, "dominant", modes[k].dominant);
            json_end(&j);
        }
        json_end(&j);
        json_end(&j);
        fputc('\n', stdout);
        return EXIT_OK;
    }
    printf("mode  freq [Hz]  damping  dominant\n");
    for (int k = 0; k < NQ; k++)
        printf("%4d  %9.3f  %7.3f  %s\n", k + 1, modes[k].freq_hz, modes[k].damping_ratio, modes[k].dominant);
    printf("\nstatic tire loads: front %.0f N, rear %.0f N per wheel\n", m.f0[E_TIRE + 0], m.f0[E_TIRE + 2]);
    return EXIT_OK;
}
