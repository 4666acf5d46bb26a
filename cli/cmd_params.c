/* matfit params FILE...: validate parameter files and list what they hold. */
#include "cli.h"

#include <math.h>
#include <stdlib.h>

#include "matfit/params.h"

const char cmd_params_usage[] =
    "Usage: matfit params [OPTIONS] PARAMS...\n"
    "Validate parameter files (docs/PARAMS.md: schema, version, units) and\n"
    "list their quantities with units, uncertainties and methods.\n"
    "\n"
    "  --json        print the validated file(s) as JSON\n"
    "  -o FILE       write the output to FILE (atomically)\n"
    "  -h, --help    this help\n";

int cmd_params(int argc, char **argv)
{
    struct cli_common c;
    int first;
    int rc = cli_parse("params", argc, argv, NULL, &c, NULL, NULL, &first);
    if (rc)
        return rc < 0 ? CLI_OK : rc;
    if (first >= argc)
        return cli_usage("params", "no parameter files");
    struct cli_out out;
    if ((rc = cli_out_open(&out, c.output)) != CLI_OK)
        return rc;
    int bad = 0;
    for (int i = first; i < argc; i++) {
        mf_error err = {0};
        mf_params *P = NULL;
        if (mf_params_read(argv[i], &P, &err) != MF_OK) {
            cli_fail(&err);
            bad = 1;
            continue;
        }
        if (c.json) {
            char *s = mf_params_dumps(P);
            fprintf(out.fp, "%s\n", s ? s : "null");
            free(s);
        } else {
            fprintf(out.fp, "%s: material '%s', batch '%s', %zu quantities\n",
                    argv[i], mf_params_material(P), mf_params_batch(P),
                    mf_params_count(P));
            for (size_t k = 0; k < mf_params_count(P); k++) {
                mf_quantity q;
                if (mf_params_get(P, mf_params_name(P, k), &q, &err) != MF_OK)
                    continue;
                if (q.is_function)
                    fprintf(out.fp, "  %-20s %-10s %s(%s) on [%g, %g]\n",
                            q.name, q.unit, q.fn.form, q.fn.variable,
                            q.fn.range[0], q.fn.range[1]);
                else if (isfinite(q.se))
                    fprintf(out.fp, "  %-20s %-10s %.6g +/- %.3g\n", q.name,
                            q.unit, q.value, q.se);
                else
                    fprintf(out.fp, "  %-20s %-10s %.6g\n", q.name, q.unit,
                            q.value);
            }
        }
        mf_params_free(P);
    }
    return cli_out_close(&out, !bad);
}
