/* matfit joule FILE...: C and H of Joule heating and cooling (Eq. 2). */
#include "cli_fit.h"

#include <math.h>
#include <stdlib.h>

#include "matfit/report.h"
#include "matfit/report_electrical.h"
#include "matfit/stats.h"

const char cmd_joule_usage[] =
    "Usage: matfit joule [OPTIONS] FILE...\n"
    "Fit the lumped thermal model of the paper's Equation (2),\n"
    "C*dT/dt = P(t) - H*(T - Ta), to Joule heating and cooling recordings\n"
    "(test = joule): C and H (and the ambient Ta, starting from the recorded\n"
    "one), with c = C/m in J/(kg*K) and h = H/A in W/(m^2*K). P = I*V when the\n"
    "voltage across the sample is recorded, I^2*R(T) from the resistivity of\n"
    "--params otherwise. Reports the steady state for the recorded drive, the\n"
    "time to reach Tg, the passive cooling time from Tg to within 1 K of\n"
    "ambient and the runaway current. Several recordings are combined by\n"
    "their inverse-variance weighted mean.\n"
    "\n"
    "  --params FILE         parameter file with 'resistivity' (and 'tg_dsc')\n"
    "  --tg T                Tg in degC (default: tg_dsc of --params, else 55)\n"
    "  --fix-ambient         keep Ta at the recorded ambient_C\n"
    "  --starts N            multistart starts (default 3)\n"
    "  --write-params FILE   add heat_capacity, loss_coefficient,\n"
    "                        specific_heat and h to the parameter file FILE\n"
    CLI_FIT_USAGE_TAIL;

int cmd_joule(int argc, char **argv)
{
    static const struct option extra[] = {
        {"tg", required_argument, NULL, 'g'},
        {"fix-ambient", no_argument, NULL, 'f'},
        {"starts", required_argument, NULL, 's'},
        {0, 0, 0, 0}};
    /* the library's kind as it is (R(T) and Tg from --params through its
     * from_params, in the fit driver) */
    void *o = mf_fitkind_opts_alloc(&mf_fitkind_joule);
    if (!o) {
        cli_msg("joule: out of memory");
        return CLI_INPUT;
    }
    int rc = cli_run_fits(&mf_fitkind_joule, argc, argv, extra, NULL, o);
    mf_fitkind_opts_free(&mf_fitkind_joule, o);
    return rc;
}
