/* The silicone's hyperelastic model as a fit kind (matfit/fitkind.h): the
 * files pooled and fitted jointly (the combine). */
#include "kind.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "matfit/report.h"
#include "matfit/report_mechanical.h"
#include "matfit/stats.h"

/* Per file: the dataset itself is the result (the fit is joint). */
static void *ofit(mf_dataset *ds, void *opts, mf_error *err)
{
    (void)opts;
    (void)err;
    return ds;
}
static void ofree(void *r) { (void)r; }
static int ostatus(const void *r, char *why, size_t n)
{
    (void)r;
    (void)why;
    (void)n;
    return MF_OK;
}

static int ocombine(void *const *res, mf_dataset *const *ds, size_t n,
                    void *opts, mf_error *err)
{
    (void)res;
    mf_ogden_kind_opts *oc = opts;
    if (oc->vbad)
        return mf_fail(err, MF_EINPUT, "a --validate file could not be read");
    mf_hyper_data d;
    mf_hyper_data_init(&d);
    int rc = MF_OK;
    for (size_t i = 0; i < n && rc == MF_OK; i++)
        rc = mf_hyper_data_add(&d, ds[i], err);
    if (rc == MF_OK)
        rc = mf_hyper_fit(&d, &oc->o, &oc->res, err);
    oc->data_lo = HUGE_VAL;
    oc->data_hi = -HUGE_VAL;
    for (size_t i = 0; i < d.n; i++) {
        oc->data_lo = fmin(oc->data_lo, d.stretch[i]);
        oc->data_hi = fmax(oc->data_hi, d.stretch[i]);
    }
    mf_hyper_data_free(&d);
    /* the tensile strength where recordings were pulled to break (ASTM
     * D412: the stress at break, the curve's largest): their mean, the
     * between-specimen scatter over sqrt(n) its standard error */
    double *sv = malloc(2 * (n ? n : 1) * sizeof *sv), *lv = sv ? sv + n : NULL;
    oc->breaks = 0;
    oc->strength_Pa = oc->strength_se = oc->break_stretch = oc->break_stretch_se = NAN;
    if (rc == MF_OK && !sv)
        rc = mf_fail(err, MF_ENOMEM, "out of memory");
    for (size_t i = 0; rc == MF_OK && i < n; i++) {
        int found;
        rc = mf_hyper_break(ds[i], &sv[oc->breaks], &lv[oc->breaks], &found, err);
        oc->breaks += rc == MF_OK && found;
    }
    if (rc == MF_OK && oc->breaks) {
        double k = (double)oc->breaks;
        oc->strength_Pa = oc->break_stretch = 0;
        for (size_t i = 0; i < oc->breaks; i++) {
            oc->strength_Pa += sv[i] / k;
            oc->break_stretch += lv[i] / k;
        }
        if (oc->breaks > 1) {
            oc->strength_se = mf_sd(sv, oc->breaks) / sqrt(k);
            oc->break_stretch_se = mf_sd(lv, oc->breaks) / sqrt(k);
        }
    }
    free(sv);
    /* a recording whose strain came from the crosshead (Marechal et al.'s
     * Dragon Skin 30 curve, for one) overstates the stretch */
    for (size_t i = 0; rc == MF_OK && i < n; i++) {
        const char *sm = mf_dataset_meta_string(ds[i], "strain_measurement");
        if (sm && strcmp(sm, "crosshead") == 0) {
            mf_warn(&oc->res.warnings, MF_SEV_WARNING, "silicone",
                    "%s: strain from the crosshead (grips and shoulders "
                    "included): stretches overstated, moduli understated",
                    mf_dataset_path(ds[i]));
        }
    }
    return rc;
}

static void oreport(FILE *fp, void *const *res, mf_dataset *const *ds, size_t n,
                    void *opts)
{
    (void)res;
    (void)ds;
    (void)n;
    mf_ogden_kind_opts *oc = opts;
    mf_report_hyper(fp, &oc->res, &oc->validate);
    mf_report_hyper_strength(fp, oc->breaks, oc->strength_Pa, oc->strength_se,
                             oc->break_stretch, oc->break_stretch_se);
}

static json_t *ojson(void *const *res, mf_dataset *const *ds, size_t n,
                     void *opts)
{
    (void)res;
    (void)ds;
    (void)n;
    mf_ogden_kind_opts *oc = opts;
    json_t *doc = mf_report_hyper_json(&oc->res, &oc->validate);
    if (doc && oc->breaks)
        json_object_set_new(doc, "tensile_strength",
                            mf_report_hyper_strength_json(oc->breaks, oc->strength_Pa,
                                                          oc->strength_se, oc->break_stretch,
                                                          oc->break_stretch_se));
    return doc;
}

static int oparams(mf_params *P, void *const *res, mf_dataset *const *ds,
                   size_t n, void *opts, const mf_prov *prov, mf_error *err)
{
    (void)res;
    (void)ds;
    (void)n;
    mf_ogden_kind_opts *oc = opts;
    const mf_hyper_model *b = &oc->res.ogden[oc->res.best];
    mf_function fn = {.npar = (size_t)(2 * b->N), .range = {1, 1}};
    snprintf(fn.form, sizeof fn.form, "ogden%d", b->N);
    snprintf(fn.variable, sizeof fn.variable, "stretch");
    for (int k = 0; k < 2 * b->N; k++) {
        fn.value[k] = b->p[k];
        fn.se[k] = b->se[k];
        snprintf(fn.units[k], sizeof fn.units[k], "%s", k % 2 ? "1" : "Pa");
    }
    /* the covariance, as every fitted function's (the terms are strongly
     * correlated: their standard errors alone overstate a prediction's) */
    fn.has_cov = b->has_cov;
    memcpy(fn.cov, b->cov, fn.npar * fn.npar * sizeof *fn.cov);
    /* the range the data cover (what `check` compares and `eval` warns
     * beyond); the wider Drucker-stable range is in the details */
    fn.range[0] = oc->data_lo;
    fn.range[1] = oc->data_hi;
    char meth[200];
    snprintf(meth, sizeof meth,
             "incompressible Ogden N = %d (Ogden's convention), %s residuals (%.80s), "
             "variable projection with NNLS on mu*alpha",
             b->N, oc->res.weight == MF_WEIGHT_RELATIVE ? "relative" : "absolute",
             oc->res.weight_note[0] ? oc->res.weight_note : "as given");
    int rc = mf_params_set_function(P, "silicone", "silicone hyperelastic model "
                                    "(uniaxial nominal stress)", "Pa", &fn, meth,
                                    prov, err);
    if (rc)
        return rc;
    char details[160];
    snprintf(details, sizeof details, "{\"stable_range\": [%.6g, %.6g]}", b->stable_lo,
             b->stable_hi);
    if ((rc = mf_params_set_details(P, "silicone", details, err)) != MF_OK)
        return rc;
    if ((rc = mf_params_set_scalar(P, "shear_modulus", "initial shear modulus of the silicone",
                                   b->mu0, "Pa", b->se_mu0, meth, prov, err)) != MF_OK ||
        !oc->breaks)
        return rc;
    /* the silicone body's payload criterion (docs/ACTUATOR.md) */
    static const char bm[] = "ASTM D412: the largest nominal stress of each recording "
                             "pulled to break (to_break = yes), their mean; the standard "
                             "error their scatter over sqrt(n), null for one";
    if ((rc = mf_params_set_scalar(P, "silicone_strength",
                                   "silicone tensile strength (nominal stress at break)",
                                   oc->strength_Pa, "Pa", oc->strength_se, bm, prov, err)) !=
        MF_OK)
        return rc;
    return mf_params_set_scalar(P, "silicone_break_stretch", "silicone stretch at break",
                                oc->break_stretch, "1", oc->break_stretch_se, bm, prov, err);
}

static void oopts(void *opts)
{
    mf_ogden_kind_opts *o = opts;
    mf_hyper_options_default(&o->o);
    mf_hyper_data_init(&o->validate);
}
static void oclear(void *opts)
{
    mf_ogden_kind_opts *o = opts;
    mf_hyper_data_free(&o->validate);
    mf_hyper_result_clear(&o->res);
}

static void owarnings(void *const *res, mf_dataset *const *ds, size_t n, void *opts,
                      mf_warnings *out)
{
    (void)res;
    (void)ds;
    (void)n;
    mf_warnings_append(out, &((mf_ogden_kind_opts *)opts)->res.warnings);
}

#define OGDEN_OPTIONS "terms weight validate"
static int oset(void *opts, const char *name, const char *value, mf_error *err)
{
    mf_ogden_kind_opts *o = opts;
    int w;
    if (strcmp(name, "terms") == 0) {
        if (mf_opt_word(name, value, "1|2|3", &w, err) != MF_OK)
            return MF_EINVAL;
        o->o.terms = w + 1;
        return MF_OK;
    }
    if (strcmp(name, "weight") == 0) {
        if (mf_opt_word(name, value, "relative|absolute|auto", &w, err) != MF_OK)
            return MF_EINVAL;
        o->o.weight = w == 0 ? MF_WEIGHT_RELATIVE : w == 1 ? MF_WEIGHT_ABSOLUTE : MF_WEIGHT_AUTO;
        return MF_OK;
    }
    if (strcmp(name, "validate") == 0) {
        /* a recording not fitted, read as it is (a contract file or an
         * export matfit recognises), for per-mode errors */
        mf_dataset *ds = NULL;
        int rc = mf_dataset_open(value ? value : "", NULL, 0, &ds, err);
        if (rc == MF_OK)
            rc = mf_hyper_data_add(&o->validate, ds, err);
        mf_dataset_free(ds);
        return rc == MF_OK ? MF_OK : MF_EINVAL;
    }
    return mf_opt_unknown("ogden", name, OGDEN_OPTIONS, err);
}

/* One recording's nominal stress with the chosen Ogden model of the joint
 * fit, residuals in MPa. */
static json_t *ofigure(void *const *res, mf_dataset *const *ds, size_t n, size_t i,
                       void *opts)
{
    (void)res, (void)n;
    const mf_ogden_kind_opts *oc = opts;
    const mf_hyper_model *b = &oc->res.ogden[oc->res.best];
    if (!b->ok)
        return NULL;
    mf_dataset *d = ds[i];
    const char *ms = mf_dataset_meta_string(d, "mode");
    int mode = ms && !strcmp(ms, "equibiaxial") ? MF_EQUIBIAXIAL
               : ms && !strcmp(ms, "planar")    ? MF_PLANAR
                                                : MF_UNIAXIAL;
    const double *l = mf_dataset_column(d, "stretch", NULL);
    const double *P = mf_dataset_column(d, "nominal_stress_MPa", NULL);
    size_t m = mf_dataset_rows(d);
    double mu[3], al[3], *y = l && P ? malloc(2 * (m ? m : 1) * sizeof *y) : NULL;
    if (!y)
        return NULL;
    for (int k = 0; k < b->N; k++) {
        mu[k] = b->p[2 * k];
        al[k] = b->p[2 * k + 1];
    }
    for (size_t k = 0; k < m; k++) {
        y[k] = mf_ogden_stress(mode, b->N, mu, al, l[k]) / 1e6;
        y[m + k] = P[k] - y[k];
    }
    char title[160], name[32];
    snprintf(title, sizeof title, "Silicone (%s): nominal stress and the Ogden fit",
             ms ? ms : "uniaxial");
    snprintf(name, sizeof name, "Ogden N=%d", b->N);
    json_t *f = mf_fig_new(title, "stretch", "nominal stress (MPa)", 0);
    mf_fig_add(f, "data", "points", l, P, m, 1, 1);
    mf_fig_add(f, name, "line", l, y, m, 1, 1);
    mf_fig_residual(f, "data - fit (MPa)", "residual", l, y + m, m, 1, 1);
    free(y);
    return f;
}
const mf_fitkind mf_fitkind_ogden = {
    .warnings = owarnings,
    .name = "ogden", .test = "uniaxial", .opts_size = sizeof(mf_ogden_kind_opts),
    .opts_default = oopts, .opts_clear = oclear, .fit = ofit, .free = ofree,
    .status = ostatus, .json = ojson, .to_params = oparams, .combine = ocombine,
    .report_all = oreport,
    .set = oset, .options = OGDEN_OPTIONS, .figure = ofigure};
