/* matfit ogden FILE...: the silicone's hyperelastic model. */
#include "cli_fit.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "matfit/report.h"
#include "matfit/report_mechanical.h"

const char cmd_ogden_usage[] =
    "Usage: matfit ogden [OPTIONS] FILE...\n"
    "Fit the incompressible Ogden model (N = 1, 2 or 3 terms; default the best\n"
    "by AICc) to uniaxial, equibiaxial and planar recordings (test = uniaxial,\n"
    "mode from the metadata) jointly, with neo-Hookean, Mooney-Rivlin and Yeoh\n"
    "beside it. Global search over alpha by variable projection (mu*alpha > 0\n"
    "exactly), Drucker stability checked: a model unstable inside the data is\n"
    "rejected, instability outside it is a warning with the stretch.\n"
    "Convention: Ogden's own, W = sum mu_i/alpha_i*(l1^a_i + l2^a_i + l3^a_i - 3).\n"
    "\n"
    "  --terms N             1, 2 or 3 (default: best by AICc)\n"
    "  --weight W            relative, absolute or auto, the residuals' weights\n"
    "                        (default auto: the data's noise model, said)\n"
    "  --validate FILE       a recording not fitted, for per-mode errors\n"
    "                        (repeatable); warns when predicted badly\n"
    "  --write-params FILE   add 'silicone' and 'shear_modulus' to FILE\n"
    CLI_FIT_USAGE_TAIL;

static int oopt(int opt, const char *arg, void *ctx)
{
    mf_ogden_kind_opts *oc = ctx;
    switch (opt) {
    case 'V': {
        mf_error err = {0};
        mf_dataset *ds = NULL;
        if (cli_open(arg, 0, &ds, &err) != MF_OK ||
            mf_hyper_data_add(&oc->validate, ds, &err) != MF_OK) {
            cli_fail(&err);
            oc->vbad = 1;
        }
        mf_dataset_free(ds);
        return CLI_OK;
    }
    default: return CLI_USAGE;
    }
}

int cmd_ogden(int argc, char **argv)
{
    static const struct option extra[] = {
        {"terms", required_argument, NULL, 'n'},
        {"weight", required_argument, NULL, 'w'},
        {"validate", required_argument, NULL, 'V'},
        {0, 0, 0, 0}};
    mf_ogden_kind_opts oc;
    memset(&oc, 0, sizeof oc);
    mf_fitkind_ogden.opts_default(&oc);
    int rc = cli_run_fits(&mf_fitkind_ogden, argc, argv, extra, oopt, &oc);
    mf_fitkind_ogden.opts_clear(&oc);
    return rc;
}
