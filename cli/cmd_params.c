/* matfit params FILE...: validate parameter files and list what they hold. */
#include "cli.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "matfit/params.h"

const char cmd_params_usage[] =
    "Usage: matfit params [OPTIONS] PARAMS...\n"
    "Validate parameter files (docs/PARAMS.md: schema, version, units) and\n"
    "list their quantities with units, uncertainties and methods.\n"
    "With --set, add or replace measured quantities no fit here produces (a\n"
    "datasheet's thermal conductivity, say) in one file, written to -o:\n"
    "  matfit params p.json --set 'conductivity=0.30+-0.02 W/(m*K)' \\\n"
    "                --source 'hot-disk, ISO 22007-2' -o p2.json\n"
    "\n"
    "  --set 'NAME=VALUE[+-SE] UNIT'  a scalar quantity (repeatable); the unit\n"
    "                must be the quantity's unit (docs/PARAMS.md)\n"
    "  --source TEXT how the set values were obtained (their method; required\n"
    "                with --set)\n"
    "  --json        print the validated file(s) as JSON\n"
    "  -o FILE       write the output to FILE (atomically)\n"
    "  -h, --help    this help\n";

struct popts {
    const char *set[32];
    int nset;
    const char *source;
};

static int popt(int opt, const char *arg, void *ctx)
{
    struct popts *o = ctx;
    if (opt == 's') {
        if (o->nset >= 32)
            return cli_usage("params", "at most 32 --set options");
        o->set[o->nset++] = arg;
    } else if (opt == 'S')
        o->source = arg;
    else
        return CLI_USAGE;
    return CLI_OK;
}

/* --set: one file in, the same with the given quantities, written atomically. */
static int set_quantities(const char *path, const struct popts *o, const char *dest)
{
    if (!dest)
        return cli_usage("params", "--set needs -o FILE for the new parameter file");
    if (!o->source || !*o->source)
        return cli_usage("params", "--set needs --source saying how the values were obtained");
    mf_error err = {0};
    mf_params *P = NULL;
    /* read, update and replace under the file's lock, as the fits do, so
     * that a fit writing the same file beside it loses no update */
    int lk = mf_params_lock(dest);
    if (mf_params_read(path, &P, &err) != MF_OK) {
        mf_params_unlock(lk);
        return cli_fail(&err);
    }
    int rc = CLI_OK;
    for (int k = 0; k < o->nset; k++) {
        /* parsed, converted to the file's unit and judged by the library */
        int st = mf_params_set_text(P, o->set[k], o->source, &err);
        if (st != MF_OK) {
            rc = st == MF_EINVAL ? cli_usage("params", "%s", err.msg) : cli_fail(&err);
            break;
        }
        /* a value set is NAME=...: its warnings under NAME */
        char qn[64];
        snprintf(qn, sizeof qn, "%.*s", (int)strcspn(o->set[k], "="), o->set[k]);
        for (size_t i = 0; i < mf_params_warnings(P, qn); i++)
            cli_msg("warning: %s: %s", o->set[k], mf_params_warning(P, qn, i, NULL));
    }
    if (rc == CLI_OK && mf_params_write(P, dest, &err) != MF_OK)
        rc = cli_fail(&err);
    mf_params_unlock(lk);
    mf_params_free(P);
    return rc;
}

int cmd_params(int argc, char **argv)
{
    static const struct option extra[] = {{"set", required_argument, NULL, 's'},
                                          {"source", required_argument, NULL, 'S'},
                                          {0, 0, 0, 0}};
    struct popts o = {0};
    struct cli_common c;
    int first;
    int rc = cli_parse("params", argc, argv, extra, &c, popt, &o, &first);
    if (rc)
        return rc < 0 ? CLI_OK : rc;
    if (first >= argc)
        return cli_usage("params", "no parameter files");
    if (o.nset) {
        if (first != argc - 1)
            return cli_usage("params", "--set takes exactly one parameter file");
        return set_quantities(argv[first], &o, c.output);
    }
    if (o.source)
        return cli_usage("params", "--source goes with --set");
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
