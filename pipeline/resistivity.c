/* Resistivity as a fit kind (matfit/fitkind.h): rho(T_ref) and its slope,
 * combined over the sweeps by inverse-variance weights. */
#include "kind.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "matfit/report.h"
#include "matfit/report_electrical.h"
#include "matfit/stats.h"

static void *rfit(mf_dataset *ds, void *opts, mf_error *err)
{
    mf_resistivity_result *r = NULL;
    return mf_resistivity_fit(ds, opts, &r, err) == MF_OK ? r : NULL;
}
static void rfree(void *r) { mf_resistivity_result_free(r); }
static int rstatus(const void *res, char *why, size_t n)
{
    const mf_resistivity_result *r = res;
    snprintf(why, n, "%s", r->lin->reason);
    return r->lin->status;
}
static void rreport(FILE *fp, const void *r) { mf_report_resistivity(fp, r); }

/* rho(T_ref) and the slope of one sweep. */
static void rget(const void *res, double *v, double *se)
{
    const mf_resistivity_result *r = res;
    v[0] = r->rho_ref;
    v[1] = r->slope;
    se[0] = r->se_rho_ref;
    se[1] = r->se_slope;
}
static json_t *rone(const void *r) { return mf_report_resistivity_json(r); }

static json_t *rjson(void *const *res, mf_dataset *const *ds, size_t n,
                     void *opts)
{
    (void)opts;
    json_t *doc = mf_kind_files_json(res, ds, n, rone);
    if (doc && n > 1) {
        double m[2], se[2];
        mf_kind_means(res, n, 2, rget, m, se);
        double rho = m[0], se_rho = se[0], k = m[1], se_k = se[1];
        json_object_set_new(doc, "rho_ref_ohm_m", mf_json_num(rho));
        json_object_set_new(doc, "rho_ref_stderr", mf_json_num(se_rho));
        json_object_set_new(doc, "slope_ohm_m_per_C", mf_json_num(k));
        json_object_set_new(doc, "slope_stderr", mf_json_num(se_k));
        json_object_set_new(doc, "alpha_per_C", mf_json_num(k / rho));
        json_object_set_new(
            doc, "ref_C",
            mf_json_num(((const mf_resistivity_result *)res[0])->ref_C));
        json_object_set_new(doc, "combined", json_string("weighted mean"));
    }
    return doc;
}

/* Inputs/Returns: as mf_fitkind's to_params (include/matfit/fitkind.h). */
static int rparams(mf_params *P, void *const *res, mf_dataset *const *ds,
                   size_t n, void *opts, const mf_prov *prov,
                   mf_error *err)
{
    (void)opts;
    (void)ds;
    const mf_resistivity_result *r0 = res[0];
    double m[2], se[2];
    mf_kind_means(res, n, 2, rget, m, se);
    double rho = m[0], se_rho = se[0], k = m[1], se_k = se[1];
    mf_function fn = {.form = "linear", .variable = "temperature_C",
                      .npar = 3, .units = {"ohm*m", "ohm*m/K", "degC"},
                      .value = {rho, k, r0->ref_C},
                      .se = {se_rho, se_k, NAN}, .has_cov = 1};
    fn.cov[0] = se_rho * se_rho;
    fn.cov[4] = se_k * se_k;
    if (n == 1)
        fn.cov[1] = fn.cov[3] = r0->cov_rs;
    fn.range[0] = HUGE_VAL;
    fn.range[1] = -HUGE_VAL;
    for (size_t i = 0; i < n; i++) {
        const mf_resistivity_result *r = res[i];
        for (size_t j = 0; j < r->n; j++) {
            fn.range[0] = fmin(fn.range[0], r->T[j]);
            fn.range[1] = fmax(fn.range[1], r->T[j]);
        }
    }
    int rc = mf_params_set_function(
        P, "resistivity", "electrical resistivity (linear approximation)",
        "ohm*m", &fn,
        "rho = R*W*t/L; least squares over both branches (paper's linear "
        "approximation)",
        prov, err);
    if (rc)
        return rc;
    double alpha = k / rho;
    double se_a = fabs(alpha) * sqrt(pow(se_k / k, 2) + pow(se_rho / rho, 2));
    rc = mf_params_set_scalar(P, "resistivity_alpha",
                              "temperature coefficient k/rho_ref", alpha, "1/K",
                              n == 1 ? r0->se_alpha : se_a,
                              "k/rho_ref of the resistivity fit", prov, err);
    if (rc)
        return rc;
    /* the errors' two parts: the noise's (stderr, the covariance: what a
     * repeat of the test would scatter by) and the residuals' (with the
     * line's lack of fit, a bias of the approximation) */
    char details[768], ratio[32];
    snprintf(ratio, sizeof ratio, isfinite(r0->ratio) ? "%.6g" : "null", r0->ratio);
    snprintf(details, sizeof details,
             "{\"hysteresis_max_fraction\": %.6g, \"hysteresis_at_C\": %.6g, "
             "\"loop_area_ohm_m_K\": %.6g, \"linear_adequate\": %s, "
             "\"lack_of_fit_ratio\": %s, \"max_deviation_fraction\": %.6g, "
             "\"stderr_is\": \"the measurement noise's part (the smooth branch fits' "
             "residuals); the line's lack of fit is a bias, not in it\", "
             "\"stderr_with_lack_of_fit\": {\"value\": %.6g, \"slope\": %.6g}}",
             isfinite(r0->max_fraction) ? r0->max_fraction : 0.0,
             isfinite(r0->at_C) ? r0->at_C : 0.0,
             isfinite(r0->loop_area) ? r0->loop_area : 0.0,
             r0->adequate ? "true" : "false", ratio,
             r0->max_deviation, r0->se_rho_ref_lof, r0->se_slope_lof);
    return mf_params_set_details(P, "resistivity", details, err);
}

static void ropts(void *o) { mf_resistivity_options_default(o); }

/* The paper's linear approximation where the data say it is not enough. */
static void rwarnings(void *const *res, mf_dataset *const *ds, size_t n, void *opts,
                      mf_warnings *out)
{
    (void)opts;
    for (size_t i = 0; i < n; i++) {
        const mf_resistivity_result *r = res[i];
        if (!r->adequate)
            mf_warn(out, MF_SEV_WARNING, "resistivity", "%s: %s",
                    mf_dataset_path(ds[i]), r->verdict);
    }
}

static int rset(void *opts, const char *name, const char *value, mf_error *err)
{
    if (strcmp(name, "ref") != 0)
        return mf_opt_unknown("resistivity", name, "ref", err);
    return mf_opt_number(name, value, 1, 0, &((mf_resistivity_options *)opts)->ref_C, err);
}

/* Resistivity against temperature with the linear approximation. */
static json_t *rfigure(void *const *res, mf_dataset *const *ds, size_t n, size_t i,
                       void *opts)
{
    (void)ds, (void)n, (void)opts;
    const mf_resistivity_result *r = res[i];
    double *m = malloc(2 * (r->n ? r->n : 1) * sizeof *m);
    if (!m)
        return NULL;
    for (size_t k = 0; k < r->n; k++) {
        m[k] = r->rho_ref + r->slope * (r->T[k] - r->ref_C);
        m[r->n + k] = r->rho[k] - m[k];
    }
    json_t *f = mf_fig_new("Resistivity: the sweep and the linear approximation",
                           "temperature (degC)", "resistivity (ohm m)", 0);
    mf_fig_add(f, "data", "points", r->T, r->rho, r->n, 1, 1);
    mf_fig_add(f, "linear approximation", "line", r->T, m, r->n, 1, 1);
    mf_fig_residual(f, "data - line (ohm m)", "data - line", r->T, m + r->n, r->n, 1, 1);
    free(m);
    return f;
}
const mf_fitkind mf_fitkind_resistivity = {
    .warnings = rwarnings,
    .name = "resistivity", .test = "resistance",
    .opts_size = sizeof(mf_resistivity_options), .opts_default = ropts, .fit = rfit,
    .free = rfree, .status = rstatus, .report = rreport, .json = rjson,
    .to_params = rparams,
    .set = rset, .options = "ref", .figure = rfigure};
