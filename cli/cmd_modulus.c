/* matfit modulus FILE...: Young's modulus of tensile specimens and E(T). */
#include "cli_fit.h"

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

/* The machine's compliance: metadata every recording is read with. */
static int mopt(int opt, const char *arg, void *ctx)
{
    (void)ctx;
    switch (opt) {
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
    static const struct option extra[] = {
        {"method", required_argument, NULL, 'm'},
        {"toe", required_argument, NULL, 't'},
        {"room", required_argument, NULL, 'r'},
        {"tg", required_argument, NULL, 'g'},
        {"machine-stiffness", required_argument, NULL, 'K'},
        {"machine-compliance", required_argument, NULL, 'C'},
        {0, 0, 0, 0}};
    /* the library's kind as it is, its options its own (Tg from --params
     * through the kind's from_params, in the fit driver) */
    void *o = mf_fitkind_opts_alloc(&mf_fitkind_modulus);
    if (!o) {
        cli_msg("modulus: out of memory");
        return CLI_INPUT;
    }
    int rc = cli_run_fits(&mf_fitkind_modulus, argc, argv, extra, mopt, o);
    mf_fitkind_opts_free(&mf_fitkind_modulus, o);
    return rc;
}
