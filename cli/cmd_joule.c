/* matfit joule FILE...: C and H of Joule heating and cooling (Eq. 2). */
#include "cli.h"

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

/* The library's options first (the kind casts opts to them), then the
 * parameter file --params names, read when the first file is fitted. */
struct joule_cli {
    mf_joule_options o;
    const char *params_path;
    mf_params *P;
    mf_quantity rho; /* R(T) of P, which the options point to */
};

static void *jfit(mf_dataset *ds, void *opts, mf_error *err)
{
    struct joule_cli *jc = opts;
    if (jc->params_path && !jc->P) {
        if (mf_params_read(jc->params_path, &jc->P, err) != MF_OK)
            return NULL;
        mf_joule_options_from_params(&jc->o, jc->P, &jc->rho);
    }
    return mf_fitkind_joule.fit(ds, &jc->o, err);
}
static int jopt(int opt, const char *arg, void *ctx)
{
    struct joule_cli *jc = ctx;
    switch (opt) {
    case 'P': jc->params_path = arg; return CLI_OK;
    default: return CLI_USAGE;
    }
}

int cmd_joule(int argc, char **argv)
{
    mf_fitkind kind = mf_fitkind_joule;
    kind.fit = jfit;
    static const struct option extra[] = {
        {"params", required_argument, NULL, 'P'},
        {"tg", required_argument, NULL, 'g'},
        {"fix-ambient", no_argument, NULL, 'f'},
        {"starts", required_argument, NULL, 's'},
        {0, 0, 0, 0}};
    struct joule_cli jc = {.params_path = NULL, .P = NULL};
    mf_joule_options_default(&jc.o);
    int rc = cli_run_fits(&kind, argc, argv, extra, jopt, &jc);
    mf_params_free(jc.P);
    return rc;
}
