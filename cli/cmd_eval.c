/* matfit eval PARAMS QUANTITY X...: evaluate a quantity of a parameter file
 * (E(T), resistivity(T), ...) at the given values of its variable. */
#include "cli.h"

#include <math.h>
#include <stdlib.h>

#include "matfit/params.h"
#include "matfit/report.h"

const char cmd_eval_usage[] =
    "Usage: matfit eval [OPTIONS] PARAMS QUANTITY X...\n"
    "Evaluate QUANTITY of the parameter file PARAMS at each X (for\n"
    "temperature-dependent quantities X is the temperature in degC), with its\n"
    "standard error by the delta method where the file holds a covariance.\n"
    "A QUANTITY without X prints its value. 'matfit params PARAMS' lists the\n"
    "quantities.\n"
    "\n"
    "  --json        machine-readable output\n"
    "  -o FILE       write the output to FILE (atomically)\n"
    "  -h, --help    this help\n"
    "\n"
    "Example: matfit eval out/params.json E 25 55 80\n";

int cmd_eval(int argc, char **argv)
{
    struct cli_common c;
    int first;
    int rc = cli_parse("eval", argc, argv, NULL, &c, NULL, NULL, &first);
    if (rc)
        return rc < 0 ? CLI_OK : rc;
    if (argc - first < 2)
        return cli_usage("eval", "expected PARAMS QUANTITY [X...]");
    double *xs = calloc((size_t)argc, sizeof *xs);
    int nx = 0;
    for (int i = first + 2; i < argc; i++)
        if (cli_number("eval", "X", argv[i], &xs[nx++]) != CLI_OK) {
            free(xs);
            return CLI_USAGE;
        }
    mf_error err = {0};
    mf_params *P = NULL;
    mf_quantity q;
    if (mf_params_read(argv[first], &P, &err) != MF_OK ||
        mf_params_get(P, argv[first + 1], &q, &err) != MF_OK) {
        mf_params_free(P);
        free(xs);
        mf_error_at(&err, argv[first]);
        return cli_fail(&err);
    }
    if (q.is_function && nx == 0) {
        mf_params_free(P);
        free(xs);
        return cli_usage("eval", "quantity '%s' is a function of %s: give "
                                 "values to evaluate it at",
                         q.name, q.fn.variable);
    }
    struct cli_out out;
    if ((rc = cli_out_open(&out, c.output)) != CLI_OK) {
        mf_params_free(P);
        free(xs);
        return rc;
    }
    json_t *rows = json_array();
    int ok = 1;
    int n = nx ? nx : 1;
    /* tab-separated, one value per field (a spreadsheet, awk, gnuplot take
     * it as it is): the variable, the value, its standard error (NA where
     * none could be estimated), the unit, a flag */
    if (!c.json && q.is_function)
        fprintf(out.fp, "# %s (%s) [%s], form %s\n# %s\tvalue\tstderr\tunit\tflag\n",
                q.name, q.description, q.unit, q.fn.form,
                q.fn.variable[0] ? q.fn.variable : "x");
    else if (!c.json)
        fprintf(out.fp, "# quantity\tvalue\tstderr\tunit\n");
    for (int i = 0; i < n && ok; i++) {
        double y;
        if (mf_quantity_eval(&q, xs[i], &y, &err) != MF_OK) {
            mf_error_at(&err, argv[first]);
            cli_fail(&err);
            ok = 0;
            break;
        }
        double se = mf_quantity_eval_se(&q, xs[i]);
        int outside = q.is_function &&
                      (xs[i] < q.fn.range[0] || xs[i] > q.fn.range[1]);
        if (outside)
            cli_msg("warning: %s at %g lies outside the fitted range "
                    "[%g, %g]",
                    q.name, xs[i], q.fn.range[0], q.fn.range[1]);
        if (c.json)
            json_array_append_new(
                rows, json_pack("{s:o, s:o, s:o, s:b}", "x",
                                q.is_function ? mf_json_num(xs[i]) : json_null(),
                                "value", mf_json_num(y), "stderr",
                                mf_json_num(se), "extrapolated", outside));
        else {
            if (q.is_function)
                fprintf(out.fp, "%g\t", xs[i]);
            else
                fprintf(out.fp, "%s\t", q.name);
            fprintf(out.fp, "%.10g\t", y);
            if (isfinite(se))
                fprintf(out.fp, "%.4g", se);
            else
                fputs("NA", out.fp);
            fprintf(out.fp, "\t%s%s%s\n", q.unit, q.is_function ? "\t" : "",
                    outside ? "extrapolated" : "");
        }
    }
    if (c.json && ok)
        cli_json(out.fp, json_pack("{s:s, s:s, s:o}", "quantity", q.name,
                                   "unit", q.unit, "values",
                                   json_incref(rows)));
    json_decref(rows);
    mf_params_free(P);
    free(xs);
    return cli_out_close(&out, ok);
}
