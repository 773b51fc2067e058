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

int cmd_modes(int argc, char **argv)
{
    Scenario scn;
    Model m;
    Linear lin;
    Mode modes[NQ];
    char err[256];
    int json = 0;

    scenario_default(&scn);
    for (int i = 1; i < argc; i++) {
        CliCommon k = cli_common(argv[i], usage, &json);
        if (k == CLI_HELP) return EXIT_OK;
        if (k == CLI_JSON) continue;
        if (strcmp(argv[i], "--set") == 0 && i + 1 < argc) {
            if (strncmp(argv[++i], "vehicle.", 8) != 0)
                return cli_fail("modes", "--set %s: only vehicle.* settings change the modes", argv[i]);
            if (scenario_set_text(&scn, argv[i], err, sizeof err)) return cli_fail("modes", "%s", err);
        } else {
            return cli_fail("modes", "unknown argument \"%s\"", argv[i]);
        }
    }
    if (model_init(&m, &scn.vehicle, err, sizeof err)) return cli_fail("modes", "%s", err);
    if (linear_new(&lin, &m) || linear_modes(&lin, modes)) {
        fprintf(stderr, "cablab modes: the eigenvalue problem could not be solved\n");
        return EXIT_SIM;
    }
    linear_free(&lin);
    if (json) {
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
