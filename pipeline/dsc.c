/* The DSC as a fit kind (matfit/fitkind.h): one analysis per scan; Tg and
 * delta cp combined over the scans by inverse-variance weights. */
#include "kind.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "matfit/report.h"
#include "matfit/report_thermal.h"
#include "matfit/stats.h"

static void *dfit(mf_dataset *ds, void *opts, mf_error *err)
{
    mf_dsc_result *r = NULL;
    return mf_dsc_fit(ds, opts, &r, err) == MF_OK ? r : NULL;
}
static void dfree(void *r) { mf_dsc_result_free(r); }
static int dstatus(const void *res, char *why, size_t n)
{
    const mf_dsc_result *r = res;
    if (r->impossible[0]) {
        snprintf(why, n, "%s", r->impossible);
        return MF_EINPUT;
    }
    return MF_OK; /* an analysis without a glass transition is still valid */
}
static void dreport(FILE *fp, const void *r) { mf_report_dsc(fp, r); }

static json_t *done_json(const void *r) { return mf_report_dsc_json(r); }
static json_t *djson(void *const *res, mf_dataset *const *ds, size_t n,
                     void *opts)
{
    (void)opts;
    return mf_kind_files_json(res, ds, n, done_json);
}

/* Inputs/Returns: as mf_fitkind's to_params (include/matfit/fitkind.h). */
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
            int finite = 1;
            for (int j = 0; j < 6; j++) {
                fn.value[j] = first->cp_par[j];
                fn.se[j] = first->cp_se[j];
            }
            for (int j = 0; j < 36; j++)
                finite &= isfinite(fn.cov[j] = first->cp_cov[j]);
            fn.has_cov = finite; /* the covariance, as every fitted function's */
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
            char m[256];
            snprintf(m, sizeof m,
                     "Xc = (dHm - dHcc)/(w*dH100), w = %.4g (filler fraction: %.60s), "
                     "dH100 = %.4g J/g",
                     1 - r->filler_fraction, r->filler_source, r->dh100);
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

static void dopts(void *o) { mf_dsc_options_default(o); }

static void dwarnings(void *const *res, mf_dataset *const *ds, size_t n, void *opts,
                      mf_warnings *out)
{
    (void)opts;
    for (size_t i = 0; i < n; i++)
        mf_fitset_file_warnings(out, ds[i], &((const mf_dsc_result *)res[i])->warnings);
}

#define DSC_OPTIONS "filler-fraction dh100 threshold tg-before tg-after"
static int dset(void *opts, const char *name, const char *value, mf_error *err)
{
    mf_dsc_options *o = opts;
    double v, r[2];
    if (strcmp(name, "filler-fraction") == 0) {
        /* w = 1 - F must stay positive: the crystallinity divides by it */
        if (mf_opt_number(name, value, 0, 1, &v, err) != MF_OK || v == 1)
            return mf_fail(err, MF_EINVAL, "option '%s' takes a number in [0, 1), not '%s'",
                           name, value ? value : "");
        o->filler_fraction = v;
    } else if (strcmp(name, "dh100") == 0 || strcmp(name, "threshold") == 0) {
        if (mf_opt_number(name, value, 1, 0, &v, err) != MF_OK || !(v > 0))
            return mf_fail(err, MF_EINVAL, "option '%s' takes a positive number, not '%s'",
                           name, value ? value : "");
        if (name[0] == 'd') {
            o->dh100 = v;
            o->dh100_set = 1;
        } else
            o->threshold = v;
    } else if (strcmp(name, "tg-before") == 0 || strcmp(name, "tg-after") == 0) {
        if (mf_opt_range(name, value, r, err) != MF_OK)
            return MF_EINVAL;
        memcpy(name[3] == 'b' ? o->tg_before : o->tg_after, r, sizeof r);
    } else
        return mf_opt_unknown("dsc", name, DSC_OPTIONS, err);
    return MF_OK;
}

/* The scan in W/g (exo up) with the glass transition's two baselines. */
static json_t *dfigure(void *const *res, mf_dataset *const *ds, size_t n, size_t i, void *opts)
{
    (void)ds, (void)n, (void)opts;
    const mf_dsc_result *r = res[i];
    json_t *f = mf_fig_new("DSC: heat flow with the glass transition", "temperature (degC)",
                           "heat flow (W/g, exo up)", 0);
    double *b = malloc(2 * (r->n ? r->n : 1) * sizeof *b);
    mf_fig_add(f, "heat flow", "line", r->T, r->y, r->n, 1, 1);
    if (b && r->tg.found) {
        for (size_t k = 0; k < r->n; k++) {
            b[k] = r->tg.before[0] + r->tg.before[1] * r->T[k];
            b[r->n + k] = r->tg.after[0] + r->tg.after[1] * r->T[k];
        }
        mf_fig_add(f, "baseline before Tg", "line", r->T, b, r->n, 1, 1);
        mf_fig_add(f, "baseline after Tg", "line", r->T, b + r->n, r->n, 1, 1);
    }
    if (b && r->tg.found) {
        /* the inflection tangent across the step only, as the report draws it */
        for (size_t k = 0; k < r->n; k++)
            b[k] = r->T[k] >= r->tg.onset - 8 && r->T[k] <= r->tg.end + 8
                       ? r->tg.tangent[0] + r->tg.tangent[1] * r->T[k]
                       : NAN;
        mf_fig_add(f, "inflection tangent", "line", r->T, b, r->n, 1, 1);
    }
    if (b && r->nevents) {
        /* each event's area, its enthalpy, shaded between the baseline it
         * was integrated against and the curve (the report's figure) */
        mf_fig_add(f, "event baselines", "line", r->T, r->baseline, r->n, 1, 1);
        mf_fig_band(f, "event areas (enthalpy)", r->T, r->baseline, r->y, r->n);
        for (size_t k = 0; k < r->n; k++)
            b[k] = isfinite(r->baseline[k]) ? r->y[k] - r->baseline[k] : NAN;
        mf_fig_residual(f, "minus baseline (W/g)", "events", r->T, b, r->n, 1, 1);
    }
    free(b);
    if (!b) {
        json_decref(f);
        return NULL;
    }
    return f;
}
const mf_fitkind mf_fitkind_dsc = {
    .warnings = dwarnings,
    .name = "dsc", .test = "dsc", .opts_size = sizeof(mf_dsc_options),
    .opts_default = dopts, .fit = dfit, .free = dfree, .status = dstatus,
    .report = dreport, .json = djson, .to_params = dparams,
    .set = dset, .options = DSC_OPTIONS, .figure = dfigure};
