/* TMA as a fit kind (matfit/fitkind.h): the CTEs and the break, combined
 * over the runs by inverse-variance weights. */
#include "kind.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "matfit/report.h"
#include "matfit/report_thermal.h"
#include "matfit/stats.h"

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

/* The CTEs below and above and the break of one run. */
static void tget(const void *res, double *v, double *se)
{
    const mf_tma_result *r = res;
    v[0] = r->cte_below;
    v[1] = r->cte_above;
    v[2] = r->break_C;
    se[0] = r->se_below;
    se[1] = r->se_above;
    se[2] = r->se_break;
}
static json_t *tone(const void *r) { return mf_report_tma_json(r); }

static json_t *tjson(void *const *res, mf_dataset *const *ds, size_t n,
                     void *opts)
{
    (void)opts;
    json_t *doc = mf_kind_files_json(res, ds, n, tone);
    if (doc && n > 1) {
        double m[3], se[3];
        mf_kind_means(res, n, 3, tget, m, se);
        json_object_set_new(doc, "cte_below_per_C", mf_json_num(m[0]));
        json_object_set_new(doc, "cte_below_stderr", mf_json_num(se[0]));
        json_object_set_new(doc, "cte_above_per_C", mf_json_num(m[1]));
        json_object_set_new(doc, "cte_above_stderr", mf_json_num(se[1]));
        json_object_set_new(doc, "break_C", mf_json_num(m[2]));
        json_object_set_new(doc, "break_stderr", mf_json_num(se[2]));
    }
    return doc;
}

static int tparams(mf_params *P, void *const *res, mf_dataset *const *ds,
                   size_t n, void *opts, const mf_prov *prov,
                   mf_error *err)
{
    (void)opts;
    double m[3], se[3];
    mf_kind_means(res, n, 3, tget, m, se);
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

static void topts(void *o) { mf_tma_options_default(o); }

static void twarnings(void *const *res, mf_dataset *const *ds, size_t n, void *opts,
                      mf_warnings *out)
{
    (void)opts;
    for (size_t i = 0; i < n; i++)
        mf_fitset_file_warnings(out, ds[i], &((const mf_tma_result *)res[i])->warnings);
}

static int tset(void *opts, const char *name, const char *value, mf_error *err)
{
    if (strcmp(name, "break") != 0)
        return mf_opt_unknown("tma", name, "break", err);
    return mf_opt_number(name, value, 1, 0, &((mf_tma_options *)opts)->break_guess_C, err);
}

/* Strain with the chosen segmented fit, residuals in um/m (ASTM E831). */
static json_t *tfigure(void *const *res, mf_dataset *const *ds, size_t n, size_t i, void *opts)
{
    (void)ds, (void)n, (void)opts;
    const mf_tma_result *r = res[i];
    if (!r->best || !r->best->lsq)
        return NULL;
    double *m = malloc(2 * (r->n ? r->n : 1) * sizeof *m);
    if (!m)
        return NULL;
    for (size_t k = 0; k < r->n; k++) {
        m[k] = mf_tma_model_eval(r->best->smooth, r->best->lsq->value, r->T[k]);
        m[r->n + k] = r->eps[k] - m[k];
    }
    json_t *f = mf_fig_new("TMA: strain with the two lines and the break",
                           "temperature (degC)", "dL/L0 (um/m)", 0);
    mf_fig_add(f, "data", "points", r->T, r->eps, r->n, 1, 1e6);
    mf_fig_add(f, r->best->smooth ? "blended fit" : "segmented fit", "line", r->T, m, r->n, 1,
               1e6);
    mf_fig_residual(f, "residual (um/m)", "data - fit", r->T, m + r->n, r->n, 1, 1e6);
    free(m);
    return f;
}
const mf_fitkind mf_fitkind_tma = {
    .warnings = twarnings,
    .name = "tma", .test = "tma", .opts_size = sizeof(mf_tma_options),
    .opts_default = topts, .fit = tfit, .free = tfree, .status = tstatus,
    .report = treport, .json = tjson, .to_params = tparams,
    .set = tset, .options = "break", .figure = tfigure};
