/* matfit resistivity FILE...: ρ(T) with hysteresis. */
#include "cli_fit.h"

#include <math.h>
#include <stdlib.h>

#include "matfit/report.h"
#include "matfit/report_electrical.h"
#include "matfit/stats.h"

const char cmd_resistivity_usage[] =
    "Usage: matfit resistivity [OPTIONS] FILE...\n"
    "Fit the temperature-dependent resistivity of resistance sweeps\n"
    "(test = resistance): rho = R*W*t/L, the linear approximation\n"
    "rho(T) = rho_ref + k*(T - T_ref) over both branches with standard errors,\n"
    "alpha = k/rho_ref, separate heating and cooling fits (branches from the\n"
    "order of the rows), the hysteresis (largest gap, where, loop area) from\n"
    "smooth fits of the branches, and whether the linear approximation is\n"
    "adequate against the measurement noise. Several files are combined by\n"
    "their inverse-variance weighted mean.\n"
    "\n"
    "  --ref T               reference temperature T_ref in degC (default 25)\n"
    "  --write-params FILE   add 'resistivity' and 'resistivity_alpha' to the\n"
    "                        parameter file FILE (created if absent)\n"
    CLI_FIT_USAGE_TAIL;

int cmd_resistivity(int argc, char **argv)
{
    static const struct option extra[] = {
        {"ref", required_argument, NULL, 'r'}, {0, 0, 0, 0}};
    mf_resistivity_options o;
    mf_resistivity_options_default(&o);
    return cli_run_fits(&mf_fitkind_resistivity, argc, argv, extra, NULL, &o);
}
