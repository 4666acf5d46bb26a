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

struct modulus_cli {
    mf_specimen_options so;
    double room, tg;
    const char *params;
    int params_optional; /* --params-if-present */
    mf_modulus_result *res;
};

static void *mfit(mf_dataset *ds, void *opts, mf_error *err)
{
    struct modulus_cli *mc = opts;
    mf_specimen *sp = malloc(sizeof *sp);
    if (!sp) {
        mf_fail(err, MF_ENOMEM, "out of memory");
        return NULL;
    }
    if (mf_specimen_fit(ds, &mc->so, sp, err) != MF_OK) {
        free(sp);
        return NULL;
    }
    return sp;
}
static void mfree(void *r) { free(r); }
static int mstatus(const void *r, char *why, size_t n)
{
    (void)r;
    (void)why;
    (void)n;
    return MF_OK;
}

static int mcombine(void *const *res, mf_dataset *const *ds, size_t n,
                    void *opts, mf_error *err)
{
    (void)ds;
    struct modulus_cli *mc = opts;
    mf_specimen *all = malloc(n * sizeof *all);
    if (!all)
        return mf_fail(err, MF_ENOMEM, "out of memory");
    for (size_t i = 0; i < n; i++)
        all[i] = *(const mf_specimen *)res[i];
    double tg = mc->tg;
    if (!isfinite(tg) && mc->params && cli_params_wait)
        cli_params_wait(); /* tg_dsc may still be on its way (batch) */
    /* a batch without DSC has no parameter file yet: no tg_dsc to take
     * (--params-if-present); a file the user named must be there */
    if (!isfinite(tg) && mc->params && !mc->params_optional &&
        access(mc->params, F_OK) != 0) {
        free(all);
        return mf_fail(err, MF_EIO, "%s: cannot open: %s (--params: the parameter file "
                       "to take tg_dsc from)", mc->params, strerror(errno));
    }
    if (!isfinite(tg) && mc->params && access(mc->params, F_OK) == 0) {
        mf_params *P = NULL;
        mf_quantity q;
        if (mf_params_read(mc->params, &P, err) != MF_OK) {
            free(all);
            return MF_EINPUT;
        }
        if (mf_params_get(P, "tg_dsc", &q, NULL) == MF_OK)
            tg = q.value;
        mf_params_free(P);
    }
    int rc = mf_modulus_fit(all, n, mc->room, tg, &mc->res, err);
    free(all);
    return rc;
}

static void mreport_all(FILE *fp, void *const *res, mf_dataset *const *ds,
                        size_t n, void *opts)
{
    (void)res;
    (void)ds;
    (void)n;
    mf_report_modulus(fp, ((struct modulus_cli *)opts)->res);
}

static json_t *mjson(void *const *res, mf_dataset *const *ds, size_t n,
                     void *opts)
{
    (void)res;
    (void)ds;
    (void)n;
    return mf_report_modulus_json(((struct modulus_cli *)opts)->res);
}

static int mparams(mf_params *P, void *const *res, mf_dataset *const *ds,
                   size_t n, void *opts, const mf_prov *prov, mf_error *err)
{
    (void)res;
    (void)ds;
    (void)n;
    return mf_modulus_to_params(((struct modulus_cli *)opts)->res, P, prov, err);
}

static int mopt(int opt, const char *arg, void *ctx)
{
    struct modulus_cli *mc = ctx;
    switch (opt) {
    case 'm':
        if (strcmp(arg, "chord") == 0)
            mc->so.method = MF_MODULUS_CHORD;
        else if (strcmp(arg, "regression") == 0)
            mc->so.method = MF_MODULUS_REGRESSION;
        else if (strcmp(arg, "tangent") == 0)
            mc->so.method = MF_MODULUS_TANGENT;
        else
            return cli_usage("modulus", "--method takes chord, regression or "
                                        "tangent, not '%s'",
                             arg);
        return CLI_OK;
    case 't':
        if (strcmp(arg, "auto") == 0)
            mc->so.toe = -1;
        else if (strcmp(arg, "on") == 0)
            mc->so.toe = 1;
        else if (strcmp(arg, "off") == 0)
            mc->so.toe = 0;
        else
            return cli_usage("modulus", "--toe takes auto, on or off");
        return CLI_OK;
    case 'r': return cli_number("modulus", "--room", arg, &mc->room);
    case 'g': return cli_number("modulus", "--tg", arg, &mc->tg);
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
    static const struct fit_kind kind = {
        "modulus", "tensile", mfit, mfree, mstatus, NULL, mjson, mparams,
        mcombine, mreport_all};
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
    struct modulus_cli mc = {.room = 25, .tg = NAN};
    mf_specimen_options_default(&mc.so);
    int rc = cli_run_fits(&kind, argc, argv, extra, mopt, &mc);
    mf_modulus_result_free(mc.res);
    return rc;
}
