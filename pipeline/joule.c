/* Joule heating as a fit kind (matfit/fitkind.h): C and H of Eq. 2 per
 * recording, combined by inverse-variance weights.  Tg and R(T) where a
 * recording lacks them come from mf_joule_options.params, in memory. */
#include "kind.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "matfit/report.h"
#include "matfit/report_electrical.h"
#include "matfit/stats.h"

static void *jfit(mf_dataset *ds, void *opts, mf_error *err)
{
    mf_joule_result *r = NULL;
    return mf_joule_fit(ds, opts, &r, err) == MF_OK ? r : NULL;
}
static void jfree(void *r) { mf_joule_result_free(r); }
static int jstatus(const void *res, char *why, size_t n)
{
    const mf_joule_result *r = res;
    snprintf(why, n, "%s", r->reason);
    return r->status;
}
static void jreport(FILE *fp, const void *r) { mf_report_joule(fp, r); }

/* C, H, c, h of one recording (the order of the combined means). */
static void jget(const void *res, double *v, double *se)
{
    const mf_joule_result *r = res;
    v[0] = r->C;
    v[1] = r->H;
    v[2] = r->c;
    v[3] = r->h;
    se[0] = r->se_C;
    se[1] = r->se_H;
    se[2] = r->se_c;
    se[3] = r->se_h;
}
static json_t *jone(const void *r) { return mf_report_joule_json(r); }

static json_t *jjson(void *const *res, mf_dataset *const *ds, size_t n,
                     void *opts)
{
    (void)opts;
    json_t *doc = mf_kind_files_json(res, ds, n, jone);
    if (doc && n > 1) {
        double m[4], se[4];
        mf_kind_means(res, n, 4, jget, m, se);
        const char *k[4] = {"heat_capacity_J_per_K", "loss_W_per_K",
                            "specific_heat_J_per_kgK", "h_W_per_m2K"};
        const char *ks[4] = {"heat_capacity_stderr", "loss_stderr",
                             "specific_heat_stderr", "h_stderr"};
        for (int q = 0; q < 4; q++) {
            json_object_set_new(doc, k[q], mf_json_num(m[q]));
            json_object_set_new(doc, ks[q], mf_json_num(se[q]));
        }
        json_object_set_new(doc, "combined", json_string("weighted mean"));
    }
    return doc;
}

/* Inputs/Returns: as mf_fitkind's to_params (include/matfit/fitkind.h). */
static int jparams(mf_params *P, void *const *res, mf_dataset *const *ds,
                   size_t n, void *opts, const mf_prov *prov,
                   mf_error *err)
{
    (void)opts;
    (void)ds;
    double m[4], se[4], in[4], ex[4];
    mf_kind_means_parts(res, n, 4, jget, m, se, in, ex);
    const char *meth = "least squares of the lumped model (paper, Eq. 2) to "
                       "the recorded temperature";
    int rc;
    if ((rc = mf_params_set_scalar(P, "heat_capacity",
                                   "lumped heat capacity C = m*c of the Joule "
                                   "sample",
                                   m[0], "J/K", se[0], meth, prov, err)) ||
        (rc = mf_params_set_scalar(P, "loss_coefficient",
                                   "lumped loss H = h*A of the Joule sample",
                                   m[1], "W/K", se[1], meth, prov, err)) ||
        (rc = mf_params_set_scalar(P, "specific_heat",
                                   "specific heat c = C/m", m[2], "J/(kg*K)",
                                   se[2], meth, prov, err)) ||
        (rc = mf_params_set_scalar(P, "h",
                                   "heat-transfer coefficient h = H/A "
                                   "(whole surface)",
                                   m[3], "W/(m^2*K)", se[3], meth, prov, err)))
        return rc;
    /* over several recordings, both parts of each uncertainty; c with the
     * temperatures it is an average over (the consistency check compares
     * it with the DSC's cp there) */
    double Tlo = HUGE_VAL, Thi = -HUGE_VAL;
    for (size_t i = 0; i < n; i++) {
        const mf_joule_result *r = res[i];
        for (size_t k = 0; k < r->n; k++) {
            Tlo = fmin(Tlo, r->T[k]);
            Thi = fmax(Thi, r->T[k]);
        }
    }
    char range[96];
    snprintf(range, sizeof range, "\"temperature_range_C\": [%.6g, %.6g]", Tlo, Thi);
    static const char *const names[4] = {"heat_capacity", "loss_coefficient", "specific_heat",
                                         "h"};
    for (int q = 0; q < 4; q++)
        if ((rc = mf_kind_uncertainty_details(P, names[q], n, in[q], ex[q],
                                              q == 2 ? range : NULL, err)) != MF_OK)
            return rc;
    /* the resistivity the recordings' own V/I gave (every recording with
     * its voltage): at 25 degC, their mean, its scatter as the error */
    double rv[64], sum = 0;
    size_t nv = 0;
    for (size_t i = 0; i < n && nv < sizeof rv / sizeof rv[0]; i++) {
        const mf_joule_result *r = res[i];
        if (!strstr(r->power_source, "V/I") || !(r->drive.geo > 0))
            continue;
        rv[nv] = (r->drive.R_ref + r->drive.dRdT * (25.0 - r->drive.T_ref)) / r->drive.geo;
        sum += rv[nv++];
    }
    if (nv && nv == n) {
        double mean = sum / (double)nv, ss = 0;
        for (size_t i = 0; i < nv; i++)
            ss += (rv[i] - mean) * (rv[i] - mean);
        double se = nv > 1 ? sqrt(ss / (double)(nv - 1) / (double)nv) : NAN;
        rc = mf_params_set_scalar(P, "resistivity_vi",
                                  "resistivity at 25 degC from the Joule recordings' V/I",
                                  mean, "ohm*m", se,
                                  "V/I of each recording, linear in T, at 25 degC over L/(W*t); "
                                  "the recordings' mean, its error their scatter over sqrt(n)",
                                  prov, err);
    }
    /* The density the fit used, where the recording gave it. */
    double dens;
    if (mf_dataset_meta_number_or(ds[0], "density_kg_m3", NAN, &dens, NULL) ==
            MF_OK &&
        isfinite(dens) && !mf_params_has(P, "density"))
        rc = mf_params_set_scalar(P, "density", "density (as recorded)", dens,
                                  "kg/m^3", NAN, "given in the recording",
                                  prov, err);
    return rc;
}

static void jopts(void *o) { mf_joule_options_default(o); }

static void jwarnings(void *const *res, mf_dataset *const *ds, size_t n, void *opts,
                      mf_warnings *out)
{
    (void)opts;
    for (size_t i = 0; i < n; i++)
        mf_fitset_file_warnings(out, ds[i], &((const mf_joule_result *)res[i])->warnings);
}

#define JOULE_OPTIONS "tg fix-ambient starts"
static int jset(void *opts, const char *name, const char *value, mf_error *err)
{
    mf_joule_options *o = opts;
    double v;
    if (strcmp(name, "tg") == 0)
        return mf_opt_number(name, value, 1, 0, &o->tg_C, err);
    if (strcmp(name, "fix-ambient") == 0) {
        int on = 1;
        if (value && mf_opt_word(name, value, "0|1", &on, err) != MF_OK)
            return MF_EINVAL;
        o->fix_ambient = on;
        return MF_OK;
    }
    if (strcmp(name, "starts") == 0) {
        if (mf_opt_number(name, value, 1, 1000, &v, err) != MF_OK || v != floor(v))
            return mf_fail(err, MF_EINVAL, "option '%s' takes a whole number from 1 to 1000, "
                           "not '%s'", name, value ? value : "");
        o->n_starts = (int)v;
        return MF_OK;
    }
    return mf_opt_unknown("joule", name, JOULE_OPTIONS, err);
}

/* The recording with the fitted Eq. (2), residuals in K. */
static json_t *jfigure(void *const *res, mf_dataset *const *ds, size_t n, size_t i, void *opts)
{
    (void)ds, (void)n, (void)opts;
    const mf_joule_result *r = res[i];
    double *d = malloc((r->n ? r->n : 1) * sizeof *d);
    if (!d)
        return NULL;
    for (size_t k = 0; k < r->n; k++)
        d[k] = r->T[k] - r->Tmodel[k];
    json_t *f = mf_fig_new("Joule heating and cooling: the recording and Eq. (2)", "time (s)",
                           "temperature (degC)", 0);
    mf_fig_add(f, "recording", "points", r->t, r->T, r->n, 1, 1);
    mf_fig_add(f, "Eq. (2)", "line", r->t, r->Tmodel, r->n, 1, 1);
    mf_fig_residual(f, "recording - model (K)", "residual", r->t, d, r->n, 1, 1);
    free(d);
    return f;
}
/* The options as mf_fitkind_opts_alloc makes them: the fit's first (the
 * kind's callbacks take them as mf_joule_options), then the storage of
 * the parameter file's R(T) they may point to. */
struct joule_kind_opts {
    mf_joule_options o;
    mf_quantity rho;
};
static int jfrom_params(void *opts, const mf_params *P, mf_error *err)
{
    (void)err;
    struct joule_kind_opts *jk = opts;
    mf_joule_options_from_params(&jk->o, P, &jk->rho);
    return MF_OK;
}

const mf_fitkind mf_fitkind_joule = {
    .warnings = jwarnings, .from_params = jfrom_params,
    .name = "joule", .test = "joule", .opts_size = sizeof(struct joule_kind_opts),
    .opts_default = jopts, .fit = jfit, .free = jfree, .status = jstatus,
    .report = jreport, .json = jjson, .to_params = jparams,
    .set = jset, .options = JOULE_OPTIONS, .figure = jfigure};

