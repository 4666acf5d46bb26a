/* matfit export --format calculix|abaqus|ansys PARAMS: material cards. */
#include "cli.h"


#include "matfit/export.h"

const char cmd_export_usage[] =
    "Usage: matfit export --format calculix|abaqus|ansys [OPTIONS] PARAMS\n"
    "Write material cards for finite-element solvers: density, E(T) as a\n"
    "temperature table, the CTE as a secant coefficient about the reference\n"
    "temperature, conductivity, specific heat, electrical conductivity\n"
    "(1/resistivity), and the silicone's Ogden model in the solver's own\n"
    "convention (Abaqus and CalculiX: their mu_i = alpha_i*mu_i/2 of Ogden's;\n"
    "ANSYS: Ogden's), with D1 = 2/K from a stated bulk modulus.\n"
    "\n"
    "  --format F        calculix (default), abaqus or ansys\n"
    "  --poisson NU      Poisson's ratio of the CPLA (default 0.35)\n"
    "  --bulk-factor X   silicone K = X*mu0 (default 1000)\n"
    "  --zero T          expansion reference temperature (default 25 degC)\n"
    "  --points N        rows of the temperature tables (default 12)\n"
    "  -o FILE           write the cards to FILE (atomically)\n"
    "  -h, --help        this help\n";

static int eopt(int opt, const char *arg, void *ctx)
{
    const char *name = opt == 'f'   ? "format"
                       : opt == 'p' ? "poisson"
                       : opt == 'k' ? "bulk-factor"
                       : opt == 'z' ? "zero"
                       : opt == 'n' ? "points"
                                    : NULL;
    if (!name)
        return CLI_USAGE;
    mf_error err = {0};
    /* the library checks each value (Python's matfit.export the same) */
    if (mf_export_options_set(ctx, name, arg, &err) != MF_OK)
        return cli_usage("export", "%s", err.msg);
    return CLI_OK;
}

int cmd_export(int argc, char **argv)
{
    static const struct option extra[] = {
        {"format", required_argument, NULL, 'f'},
        {"poisson", required_argument, NULL, 'p'},
        {"bulk-factor", required_argument, NULL, 'k'},
        {"zero", required_argument, NULL, 'z'},
        {"points", required_argument, NULL, 'n'},
        {0, 0, 0, 0}};
    mf_export_options o;
    mf_export_options_default(&o);
    struct cli_common c;
    int first;
    int rc = cli_parse("export", argc, argv, extra, &c, eopt, &o, &first);
    if (rc)
        return rc < 0 ? CLI_OK : rc;
    if (c.json)
        return cli_usage("export", "--json does not apply: export writes its format's text "
                         "(the parameter file is the JSON)");
    if (first != argc - 1)
        return cli_usage("export", "expected one parameter file");
    mf_error err = {0};
    mf_params *P = NULL;
    if (mf_params_read(argv[first], &P, &err) != MF_OK)
        return cli_fail(&err);
    struct cli_out out;
    if ((rc = cli_out_open(&out, c.output)) != CLI_OK) {
        mf_params_free(P);
        return rc;
    }
    int ok = mf_export_cards(out.fp, P, &o, &err) == MF_OK;
    if (!ok) {
        mf_error_at(&err, argv[first]); /* the parameter file the value came from */
        cli_fail(&err);
    }
    mf_params_free(P);
    return cli_out_close(&out, ok);
}
