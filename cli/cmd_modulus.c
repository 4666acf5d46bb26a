/* matfit modulus FILE...: Young's modulus of tensile specimens and E(T). */
#include "cli.h"

#include <unistd.h>

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "matfit/report.h"
#include "matfit/report_mechanical.h"

const char cmd_modulus_usage[] =
    "Usage: matfit modulus [OPTIONS] FILE...\n"
    "Young's modulus of tensile specimens (test = tensile), any number at any\n"
    "temperatures: per specimen by the ISO 527-1 chord (least-squares slope\n"
    "between 0.05 % and 0.25 % strain; a chord too noisy to resolve falls\n"
    "back to the regression over the linear region, and says so), with\n"
    "ASTM D638 toe compensation where the curve starts with slack; grouped by\n"
    "temperature with Grubbs outlier flags; and E(T) through the glass\n"
    "transition in log E: the log-logistic model, Mahieux-Reifsnider (Weibull)\n"
    "and Gibson (tanh), compared by AICc.\n"
    "\n"
    "  --method M            chord (default), regression or tangent\n"
    "  --toe auto|on|off     toe compensation (default auto)\n"
    "  --room T              room temperature in degC (default 25)\n"
    "  --tg T                Tg for E(Tg)/E(room) (default: tg_dsc of --params,\n"
    "                        else 55)\n"
    "  --params FILE         parameter file to take tg_dsc from\n"
    "  --params-if-present FILE  the same, when FILE exists (batch)\n"
    "  --write-params FILE   add 'E' (the chosen model) to FILE\n"
    "  --machine-stiffness K the machine's stiffness in N/mm: a crosshead\n"
    "                        extension is corrected by F/K (also the metadata\n"
    "                        machine_stiffness_N_per_mm, e.g. in a sidecar)\n"
    "  --machine-compliance FILE  a table of force and machine displacement\n"
    "                        (any delimited text; metadata machine_compliance)\n"
    "Each specimen's strength (the maximum stress) and strain there are\n"
    "reported. A recording that unloads is read to the end of its first\n"
    "loading, one whose extensometer comes off to the row before, and jitter\n"
    "in the strain (an extensometer, a corrected crosshead) is not an\n"
    "unloading; the report says what was used.\n"
    CLI_FIT_USAGE_TAIL;

/* The library's options first (the kind casts opts to them), then where
 * the Tg for E(Tg)/E(room) may come from. */
struct modulus_cli {
    mf_modulus_kind_opts k;
    const char *params;
    int params_optional; /* --params-if-present */
};

/* Before the library's E(T): Tg from the parameter file --params names,
 * where --tg did not give it. */
static int mcombine(void *const *res, mf_dataset *const *ds, size_t n, void *opts,
                    mf_error *err)
{
    struct modulus_cli *mc = opts;
    /* a batch without DSC has no parameter file yet: no tg_dsc to take
     * (--params-if-present); a file the user named must be there */
    if (!isfinite(mc->k.tg_C) && mc->params && !mc->params_optional &&
        access(mc->params, F_OK) != 0)
        return mf_fail(err, MF_EIO, "%s: cannot open: %s (--params: the parameter file "
                       "to take tg_dsc from)", mc->params, strerror(errno));
    if (!isfinite(mc->k.tg_C) && mc->params && access(mc->params, F_OK) == 0) {
        mf_params *P = NULL;
        mf_quantity q;
        if (mf_params_read(mc->params, &P, err) != MF_OK)
            return MF_EINPUT;
        if (mf_params_get(P, "tg_dsc", &q, NULL) == MF_OK)
            mc->k.tg_C = q.value;
        mf_params_free(P);
    }
    return mf_fitkind_modulus.combine(res, ds, n, &mc->k, err);
}

static int mopt(int opt, const char *arg, void *ctx)
{
    struct modulus_cli *mc = ctx;
    switch (opt) {
    case 'P': mc->params = arg; return CLI_OK;
    case 'Q': mc->params = arg; mc->params_optional = 1; return CLI_OK;
    case 'K': {
        double k;
        if (cli_number("modulus", "--machine-stiffness", arg, &k))
            return CLI_USAGE;
        if (!(k > 0))
            return cli_usage("modulus", "--machine-stiffness takes a positive N/mm");
        return cli_read_add_meta("modulus", "machine_stiffness_N_per_mm", arg);
    }
    case 'C': return cli_read_add_meta("modulus", "machine_compliance", arg);
    default: return CLI_USAGE;
    }
}

int cmd_modulus(int argc, char **argv)
{
    mf_fitkind kind = mf_fitkind_modulus;
    kind.combine = mcombine;
    static const struct option extra[] = {
        {"method", required_argument, NULL, 'm'},
        {"toe", required_argument, NULL, 't'},
        {"room", required_argument, NULL, 'r'},
        {"tg", required_argument, NULL, 'g'},
        {"params", required_argument, NULL, 'P'},
        {"params-if-present", required_argument, NULL, 'Q'},
        {"machine-stiffness", required_argument, NULL, 'K'},
        {"machine-compliance", required_argument, NULL, 'C'},
        {0, 0, 0, 0}};
    struct modulus_cli mc = {.params = NULL};
    mf_fitkind_modulus.opts_default(&mc.k);
    int rc = cli_run_fits(&kind, argc, argv, extra, mopt, &mc);
    mf_fitkind_modulus.opts_clear(&mc.k);
    return rc;
}
