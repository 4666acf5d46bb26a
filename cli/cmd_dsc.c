/* matfit dsc FILE...: glass transition and thermal events by DSC. */
#include "cli.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "matfit/report.h"
#include "matfit/report_thermal.h"
#include "matfit/stats.h"

const char cmd_dsc_usage[] =
    "Usage: matfit dsc [OPTIONS] FILE...\n"
    "Analyse DSC heating scans (test = dsc): the glass transition by\n"
    "ASTM E1356 / ISO 11357-2 (onset, midpoint, inflection, end, delta cp),\n"
    "every other thermal event by ISO 11357-3 (exotherms and endotherms with\n"
    "onset, peak, end and enthalpy; overlapping peaks separated), the\n"
    "crystallinity Xc = (dHm - dHcc)/(w*dH100), and cp(T) over the baseline\n"
    "regions. The heat-flow sign comes from the 'exo' metadata.\n"
    "\n"
    "  --filler-fraction F   filler mass fraction, w = 1 - F (default 0)\n"
    "  --dh100 H             enthalpy of 100 % crystalline polymer, J/g\n"
    "                        (default 93, PLA)\n"
    "  --threshold K         event detection threshold in noise sd (default 6)\n"
    "  --tg-before A:B, --tg-after A:B\n"
    "                        baseline ranges for the glass transition, degC\n"
    "  --write-params FILE   add tg_dsc, delta_cp, cp and crystallinity to FILE\n"
    CLI_FIT_USAGE_TAIL;

static void *dfit(mf_dataset *ds, void *opts, mf_error *err)
{
    mf_dsc_result *r = NULL;
    return mf_dsc_fit(ds, opts, &r, err) == MF_OK ? r : NULL;
}
static void dfree(void *r) { mf_dsc_result_free(r); }
static int dstatus(const void *res, char *why, size_t n)
{
    (void)res;
    (void)why;
    (void)n;
    return MF_OK; /* an analysis without a glass transition is still valid */
}
static void dreport(FILE *fp, const void *r) { mf_report_dsc(fp, r); }

static json_t *djson(void *const *res, mf_dataset *const *ds, size_t n,
                     void *opts)
{
    (void)opts;
    json_t *doc = n == 1 ? mf_report_dsc_json(res[0]) : json_object();
    json_t *files = json_array();
    for (size_t i = 0; i < n; i++) {
        json_t *f = mf_report_dsc_json(res[i]);
        json_object_set_new(f, "file", json_string(mf_dataset_path(ds[i])));
        json_array_append_new(files, f);
    }
    json_object_set_new(doc, "files", files);
    return doc;
}

static int dparams(mf_params *P, void *const *res, mf_dataset *const *ds,
                   size_t n, void *opts, const mf_prov *prov,
                   mf_error *err)
{
    (void)opts;
    double *x = calloc(2 * n, sizeof *x), *s = calloc(2 * n, sizeof *s);
    size_t k = 0;
    const mf_dsc_result *first = NULL;
    for (size_t i = 0; x && s && i < n; i++) {
        const mf_dsc_result *r = res[i];
        if (!r->tg.found)
            continue;
        if (!first)
            first = r;
        x[k] = r->tg.midpoint;
        s[k] = r->tg.se_midpoint;
        x[n + k] = r->tg.delta_cp;
        s[n + k] = r->tg.se_delta_cp;
        k++;
    }
    int rc = MF_OK;
    if (k) {
        double tg, se_tg, dcp, se_dcp;
        mf_weighted_mean(x, s, k, &tg, &se_tg);
        mf_weighted_mean(x + n, s + n, k, &dcp, &se_dcp);
        const char *m = "ASTM E1356 / ISO 11357-2 midpoint on a heating scan";
        if ((rc = mf_params_set_scalar(P, "tg_dsc", "glass transition (DSC "
                                       "midpoint)", tg, "degC", se_tg, m, prov,
                                       err)) ||
            (rc = mf_params_set_scalar(P, "delta_cp", "heat-capacity step at Tg",
                                       dcp, "J/(g*K)", se_dcp, m, prov, err)))
            goto out;
        char details[256];
        snprintf(details, sizeof details,
                 "{\"onset_C\": %.6g, \"inflection_C\": %.6g, \"end_C\": %.6g}",
                 first->tg.onset, first->tg.inflection, first->tg.end);
        if ((rc = mf_params_set_details(P, "tg_dsc", details, err)))
            goto out;
        if (first->has_cp) {
            mf_function fn = {.form = "step", .variable = "temperature_C",
                              .npar = 6,
                              .units = {"J/(kg*K)", "J/(kg*K)", "J/(kg*K)",
                                        "degC", "K", "J/(kg*K)"}};
            for (int j = 0; j < 6; j++) {
                fn.value[j] = first->cp_par[j];
                fn.se[j] = first->cp_se[j];
            }
            /* the slopes are per kelvin: their unit is J/(kg*K) per K,
             * spelled as the parameter's own unit in docs/PARAMS.md */
            fn.range[0] = first->cp_range[0];
            fn.range[1] = first->cp_range[1];
            if ((rc = mf_params_set_function(
                     P, "cp", "specific heat from the DSC heat flow",
                     "J/(kg*K)", &fn,
                     "heat flow / (mass x rate) over the baseline regions "
                     "(assumes a baseline-corrected heat flow)",
                     prov, err)))
                goto out;
        }
    }
    {
        const mf_dsc_result *r = res[0];
        if (r->nevents && isfinite(r->xc) && !r->xc_invalid) {
            char m[160];
            snprintf(m, sizeof m,
                     "Xc = (dHm - dHcc)/(w*dH100), w = %.4g, dH100 = %.4g J/g",
                     1 - r->filler_fraction, r->dh100);
            rc = mf_params_set_scalar(P, "crystallinity",
                                      "crystallinity of the scanned sample",
                                      r->xc, "1", NAN, m, prov, err);
        } else if (!k) {
            /* nothing the data support: said, not an empty success */
            rc = mf_fail(err, MF_EINPUT,
                         "%s: no glass transition%s: nothing to write to the parameter "
                         "file",
                         mf_dataset_path(ds[0]),
                         r->xc_invalid ? " and a crystallinity outside [0, 1]"
                                       : " and no thermal event");
        }
    }
out:
    free(x);
    free(s);
    return rc;
}

static int range_arg(const char *arg, double *v)
{
    char *end;
    v[0] = strtod(arg, &end);
    if (end == arg || *end != ':')
        return CLI_USAGE;
    const char *b = end + 1;
    v[1] = strtod(b, &end);
    if (end == b || *end || !(v[1] > v[0]))
        return CLI_USAGE;
    return CLI_OK;
}

static int dopt(int opt, const char *arg, void *ctx)
{
    mf_dsc_options *o = ctx;
    switch (opt) {
    case 'f':
        if (cli_number("dsc", "--filler-fraction", arg, &o->filler_fraction))
            return CLI_USAGE;
        if (o->filler_fraction < 0 || o->filler_fraction >= 1)
            return cli_usage("dsc", "--filler-fraction must be in [0, 1)");
        return CLI_OK;
    case 'H':
        if (cli_number("dsc", "--dh100", arg, &o->dh100) || !(o->dh100 > 0))
            return cli_usage("dsc", "--dh100 takes a positive number");
        o->dh100_set = 1;
        return CLI_OK;
    case 'k':
        if (cli_number("dsc", "--threshold", arg, &o->threshold) ||
            !(o->threshold > 0))
            return cli_usage("dsc", "--threshold takes a positive number");
        return CLI_OK;
    case 'b':
        return range_arg(arg, o->tg_before) == CLI_OK
                   ? CLI_OK
                   : cli_usage("dsc", "--tg-before takes A:B with A < B");
    case 'a':
        return range_arg(arg, o->tg_after) == CLI_OK
                   ? CLI_OK
                   : cli_usage("dsc", "--tg-after takes A:B with A < B");
    default: return CLI_USAGE;
    }
}

int cmd_dsc(int argc, char **argv)
{
    static const struct fit_kind kind = {"dsc", "dsc", dfit, dfree, dstatus,
                                         dreport, djson, dparams, NULL, NULL};
    static const struct option extra[] = {
        {"filler-fraction", required_argument, NULL, 'f'},
        {"dh100", required_argument, NULL, 'H'},
        {"threshold", required_argument, NULL, 'k'},
        {"tg-before", required_argument, NULL, 'b'},
        {"tg-after", required_argument, NULL, 'a'},
        {0, 0, 0, 0}};
    mf_dsc_options o;
    mf_dsc_options_default(&o);
    return cli_run_fits(&kind, argc, argv, extra, dopt, &o);
}
