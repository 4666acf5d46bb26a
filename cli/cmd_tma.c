/* matfit tma FILE...: thermal expansion below and above Tg (ASTM E831). */
#include "cli.h"

#include <math.h>
#include <stdlib.h>

#include "matfit/report.h"
#include "matfit/report_thermal.h"
#include "matfit/stats.h"

const char cmd_tma_usage[] =
    "Usage: matfit tma [OPTIONS] FILE...\n"
    "Fit TMA heating runs (test = tma) by ASTM E831: strain dL/L0 against\n"
    "temperature, the coefficients of linear thermal expansion below and\n"
    "above the transition from a segmented fit of two lines (sharp, or\n"
    "smoothly blended: chosen by BIC) with standard errors, Tg by TMA as the\n"
    "intersection, and the linear ranges found from the data.\n"
    "\n"
    "  --break T             start the break search at T degC\n"
    "  --write-params FILE   add cte_below, cte_above and tg_tma to FILE\n"
    CLI_FIT_USAGE_TAIL;

static void *tfit(mf_dataset *ds, void *opts, mf_error *err)
{
    mf_tma_result *r = NULL;
    return mf_tma_fit(ds, opts, &r, err) == MF_OK ? r : NULL;
}
static void tfree(void *r) { mf_tma_result_free(r); }
static int tstatus(const void *res, char *why, size_t n)
{
    const mf_tma_result *r = res;
    snprintf(why, n, "%s", r->reason);
    return r->status;
}
static void treport(FILE *fp, const void *r) { mf_report_tma(fp, r); }

static void combine(void *const *res, size_t n, double m[3], double se[3])
{
    double *x = malloc(n * sizeof *x), *s = malloc(n * sizeof *s);
    for (int q = 0; x && s && q < 3; q++) {
        for (size_t i = 0; i < n; i++) {
            const mf_tma_result *r = res[i];
            x[i] = q == 0 ? r->cte_below : q == 1 ? r->cte_above : r->break_C;
            s[i] = q == 0 ? r->se_below : q == 1 ? r->se_above : r->se_break;
        }
        mf_weighted_mean(x, s, n, &m[q], &se[q]);
    }
    free(x);
    free(s);
}

static json_t *tjson(void *const *res, mf_dataset *const *ds, size_t n,
                     void *opts)
{
    (void)opts;
    json_t *doc = n == 1 ? mf_report_tma_json(res[0]) : json_object();
    json_t *files = json_array();
    for (size_t i = 0; i < n; i++) {
        json_t *f = mf_report_tma_json(res[i]);
        json_object_set_new(f, "file", json_string(mf_dataset_path(ds[i])));
        json_array_append_new(files, f);
    }
    if (n > 1) {
        double m[3], se[3];
        combine(res, n, m, se);
        json_object_set_new(doc, "cte_below_per_C", mf_json_num(m[0]));
        json_object_set_new(doc, "cte_below_stderr", mf_json_num(se[0]));
        json_object_set_new(doc, "cte_above_per_C", mf_json_num(m[1]));
        json_object_set_new(doc, "cte_above_stderr", mf_json_num(se[1]));
        json_object_set_new(doc, "break_C", mf_json_num(m[2]));
        json_object_set_new(doc, "break_stderr", mf_json_num(se[2]));
    }
    json_object_set_new(doc, "files", files);
    return doc;
}

static int tparams(mf_params *P, void *const *res, mf_dataset *const *ds,
                   size_t n, void *opts, const mf_prov *prov,
                   mf_error *err)
{
    (void)opts;
    double m[3], se[3];
    combine(res, n, m, se);
    const mf_tma_result *r = res[0];
    char meth[200];
    snprintf(meth, sizeof meth,
             "ASTM E831: slope of dL/L0 from a segmented (%s) fit, chosen by "
             "BIC",
             r->best->smooth ? "smoothly blended" : "sharp");
    int rc;
    for (size_t i = 0; i < n; i++)
        if (((const mf_tma_result *)res[i])->transformation) {
            /* below the transformation the run is an expansion (its first
             * linear region); what lies above is not the CTE above Tg */
            const mf_tma_result *t = res[i];
            return mf_fail(err, MF_EINPUT,
                           "%s: the strain falls as the temperature rises between %.1f and %.1f degC "
                           "(a transformation, not a glass transition): no cte_above or "
                           "tg_tma to write; the linear regions are in the report",
                           mf_dataset_path(ds[i]), t->contraction[0], t->contraction[1]);
        }
    if ((rc = mf_params_set_scalar(P, "cte_below",
                                   "linear thermal expansion below Tg", m[0],
                                   "1/K", se[0], meth, prov, err)) ||
        (rc = mf_params_set_scalar(P, "cte_above",
                                   "linear thermal expansion above Tg", m[1],
                                   "1/K", se[1], meth, prov, err)) ||
        (rc = mf_params_set_scalar(P, "tg_tma",
                                   "glass transition by TMA (intersection)",
                                   m[2], "degC", se[2], meth, prov, err)))
        return rc;
    /* the reference temperature of the expansion: the start of the run */
    char details[160];
    snprintf(details, sizeof details, "{\"reference_C\": %.6g}", r->T[0]);
    return mf_params_set_details(P, "cte_below", details, err);
}

static int topt(int opt, const char *arg, void *ctx)
{
    mf_tma_options *o = ctx;
    if (opt == 'b')
        return cli_number("tma", "--break", arg, &o->break_guess_C);
    return CLI_USAGE;
}

int cmd_tma(int argc, char **argv)
{
    static const struct fit_kind kind = {"tma", "tma", tfit, tfree, tstatus,
                                         treport, tjson, tparams, NULL, NULL};
    static const struct option extra[] = {
        {"break", required_argument, NULL, 'b'}, {0, 0, 0, 0}};
    mf_tma_options o;
    mf_tma_options_default(&o);
    return cli_run_fits(&kind, argc, argv, extra, topt, &o);
}
