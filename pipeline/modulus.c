/* The tensile modulus as a fit kind (matfit/fitkind.h): each specimen's
 * modulus and strength, then E(T) over them (the combine). */
#include "kind.h"
#include <stdio.h>

#include <jansson.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "matfit/report.h"
#include "matfit/report_mechanical.h"

/* ---- E(T) and the strength into the parameter file (docs/PARAMS.md) -- */

/* E(T) where it was fitted; a series at one temperature: E constant there,
 * its standard error the between-specimen scatter over √n (GUM Type A;
 * null for one specimen); two to four temperatures: E_<T>C per temperature
 * (an E(T) needs five).  Specimens of several materials are refused: one
 * parameter file holds one material. */
/* The quantity `name` (E, or the strength) of a fit over the specimens'
 * values (their moduli, or their strengths in the moduli's place: what
 * names them in the method).
 * Returns: MF_OK with the quantity and its details in P; else err says
 *          why (P keeps what it had). */
static int et_to_params(const mf_modulus_result *r, mf_params *P, const mf_prov *prov,
                        const char *name, const char *desc, const char *values,
                        mf_error *err)
{
    if (r->nmaterials > 1) {
        char list[400] = "";
        size_t o = 0;
        for (size_t g = 0; g < r->ngroups && o + 70 < sizeof list; g++)
            if (g == 0 || strcmp(r->groups[g].material, r->groups[g - 1].material) != 0)
                o += (size_t)snprintf(list + o, sizeof list - o, "%s'%s'", o ? ", " : "",
                                      r->groups[g].material);
        return mf_fail(err, MF_EINPUT,
                       "the specimens are of %zu materials (%s): a parameter file holds "
                       "one; write each material's from its own files",
                       r->nmaterials, list);
    }
    if (!r->fitted && r->ngroups >= 5)
        return mf_fail(err, MF_ENOCONV,
                       "%s(T) was not fitted: no model converged on %zu temperatures; "
                       "nothing to write",
                       name, r->ngroups);
    if (!r->fitted) {
        int rc = MF_OK;
        for (size_t g = 0; g < r->ngroups && rc == MF_OK; g++) {
            const mf_temp_group *G = &r->groups[g];
            double se = G->n > 1 && isfinite(G->sd_Pa) ? G->sd_Pa / sqrt((double)G->n) : NAN;
            char meth[240], qname[48], details[400], sd[32], fse[32], sse[32];
            snprintf(meth, sizeof meth,
                     "mean of the %s of %zu specimen%s at %.4g degC; its "
                     "uncertainty the between-specimen scatter over sqrt(n) (GUM Type A)",
                     values, G->n, G->n == 1 ? "" : "s", G->temperature_C);
            /* both parts (GUM Type A): the specimens' own fit errors
             * combined, sqrt(sum se^2)/n (null where a value has none: a
             * strength), and their scatter, the one the file uses (the
             * specimens differ more than their fits say) */
            double ss = 0;
            for (size_t k = 0; k < G->n; k++)
                ss += r->spec[G->first + k].se_Pa * r->spec[G->first + k].se_Pa;
            double fit_se = sqrt(ss) / (double)G->n;
            snprintf(sd, sizeof sd, isfinite(G->sd_Pa) ? "%.8g" : "null", G->sd_Pa);
            snprintf(fse, sizeof fse, isfinite(fit_se) ? "%.8g" : "null", fit_se);
            snprintf(sse, sizeof sse, isfinite(se) ? "%.8g" : "null", se);
            snprintf(details, sizeof details,
                     "{\"temperature_C\": %.6g, \"n\": %zu, \"sd_Pa\": %s, "
                     "\"fit_stderr\": %s, \"scatter_stderr\": %s, \"stderr_is\": "
                     "\"the between-specimen scatter (GUM Type A)\"}",
                     G->temperature_C, G->n, sd, fse, sse);
            if (r->ngroups == 1) {
                mf_function fn = {.npar = 1};
                snprintf(fn.form, sizeof fn.form, "constant");
                snprintf(fn.variable, sizeof fn.variable, "temperature_C");
                fn.value[0] = G->mean_Pa;
                fn.se[0] = se;
                snprintf(fn.units[0], sizeof fn.units[0], "Pa");
                fn.range[0] = fn.range[1] = G->temperature_C;
                char d[160];
                snprintf(qname, sizeof qname, "%s", name);
                snprintf(d, sizeof d, "%s (one test temperature)", desc);
                rc = mf_params_set_function(P, qname, d, "Pa", &fn, meth, prov, err);
            } else {
                char d[160];
                snprintf(qname, sizeof qname, "%s_%.0fC", name, G->temperature_C);
                snprintf(d, sizeof d, "%s at one test temperature", desc);
                rc = mf_params_set_scalar(P, qname, d, G->mean_Pa, "Pa", se, meth, prov, err);
            }
            if (rc == MF_OK)
                rc = mf_params_set_details(P, qname, details, err);
        }
        return rc;
    }
    const mf_et_model *m = &r->models[r->best];
    mf_function fn = {.npar = 4, .has_cov = 1};
    snprintf(fn.form, sizeof fn.form, "%s", m->name);
    snprintf(fn.variable, sizeof fn.variable, "temperature_C");
    for (int j = 0; j < 4; j++) {
        fn.value[j] = m->lsq->value[j];
        fn.se[j] = m->lsq->estimated[j] ? m->lsq->se[j] : NAN;
        snprintf(fn.units[j], sizeof fn.units[j], "%s", m->par[j].unit);
    }
    memcpy(fn.cov, m->lsq->cov, 16 * sizeof *fn.cov);
    fn.range[0] = r->spec[0].temperature_C;
    fn.range[1] = r->spec[r->n - 1].temperature_C;
    char meth[200];
    snprintf(meth, sizeof meth,
             "%s of the %s of %zu specimens, fitted in log; chosen by AICc (weight %.3f)",
             m->name, values, r->n, m->weight);
    int rc = mf_params_set_function(P, name, desc, "Pa", &fn, meth, prov, err);
    if (rc || strcmp(name, "E") != 0)
        return rc;
    /* every form that converged with its Akaike weight and values: the
     * predictions' intervals add the spread between the forms (model
     * selection is uncertain where the weights are shared: a replicate
     * batch may choose another form, which extrapolates differently) */
    json_t *forms = json_array();
    for (int k = 0; forms && k < MF_ET_MODELS; k++) {
        const mf_et_model *f = &r->models[k];
        if (!(f->ok && f->lsq && isfinite(f->weight)))
            continue;
        json_t *cov = json_array();
        for (int j = 0; cov && j < 16; j++)
            json_array_append_new(cov, json_real(isfinite(f->lsq->cov[j]) ? f->lsq->cov[j] : 0));
        json_array_append_new(forms, json_pack("{s:s, s:f, s:[f,f,f,f], s:o}", "form", f->name,
                                               "weight", f->weight, "values", f->lsq->value[0],
                                               f->lsq->value[1], f->lsq->value[2],
                                               f->lsq->value[3], "cov",
                                               cov ? cov : json_array()));
    }
    json_t *d = json_pack("{s:f, s:f, s:f, s:f, s:f, s:f, s:f, s:o}", "E_room_Pa", r->E_room,
                          "room_C", r->room_C, "reduction_to_T_max", r->reduction, "T_max_C",
                          r->T_max, "E_tg_over_E_room", r->ratio_tg, "tg_C", r->tg_C,
                          "onset_C", r->onset_C, "forms", forms ? forms : json_array());
    char *text = d ? json_dumps(d, JSON_COMPACT | JSON_REAL_PRECISION(17)) : NULL;
    json_decref(d);
    if (!text)
        return mf_fail(err, MF_ENOMEM, "E: out of memory");
    rc = mf_params_set_details(P, "E", text, err);
    free(text);
    return rc;
}

int mf_modulus_to_params(const mf_modulus_result *r, mf_params *P, const mf_prov *prov,
                         mf_error *err)
{
    return et_to_params(r, P, prov, "E", "Young's modulus", "ISO 527-1 moduli", err);
}

int mf_strength_to_params(const mf_modulus_result *r, mf_params *P, const mf_prov *prov,
                          mf_error *err)
{
    return et_to_params(r, P, prov, "strength", "tensile strength (the maximum stress)",
                        "strengths (ISO 527-1 maximum stresses)", err);
}

static void *mfit(mf_dataset *ds, void *opts, mf_error *err)
{
    mf_modulus_kind_opts *mc = opts;
    mf_specimen *sp = malloc(sizeof *sp);
    if (!sp) {
        mf_fail(err, MF_ENOMEM, "out of memory");
        return NULL;
    }
    if (mf_specimen_fit(ds, &mc->spec, sp, err) != MF_OK) {
        free(sp);
        return NULL;
    }
    return sp;
}
static void mfree(void *r) { free(r); }
static int mstatus(const void *r, char *why, size_t n)
{
    (void)r;
    (void)why;
    (void)n;
    return MF_OK;
}

static int mcombine(void *const *res, mf_dataset *const *ds, size_t n,
                    void *opts, mf_error *err)
{
    (void)ds;
    mf_modulus_kind_opts *mc = opts;
    mf_specimen *all = calloc(n ? n : 1, sizeof *all);
    if (!all)
        return mf_fail(err, MF_ENOMEM, "out of memory");
    for (size_t i = 0; i < n; i++)
        all[i] = *(const mf_specimen *)res[i];
    /* Tg comes in with the options (a batch passes DSC's): the fit
     * layer reads no parameter file */
    int rc = mf_modulus_fit(all, n, mc->room_C, mc->tg_C, &mc->res, err);
    /* the strength against temperature by the same forms (their maximum
     * stresses in the moduli's place); where they do not fit, no strength
     * is a result, and E stands */
    size_t k = 0;
    for (size_t i = 0; rc == MF_OK && i < n; i++)
        if (isfinite(all[i].strength_Pa) && all[i].strength_Pa > 0) {
            all[k] = all[i];
            all[k].se_Pa = NAN; /* a maximum has no fit error */
            all[k++].modulus_Pa = all[i].strength_Pa;
        }
    mf_modulus_result_free(mc->strength);
    mc->strength = NULL;
    if (rc == MF_OK && k == n &&
        mf_modulus_fit(all, k, mc->room_C, mc->tg_C, &mc->strength, NULL) != MF_OK)
        mc->strength = NULL;
    free(all);
    return rc;
}

static void mreport_all(FILE *fp, void *const *res, mf_dataset *const *ds,
                        size_t n, void *opts)
{
    (void)res;
    (void)ds;
    (void)n;
    mf_report_modulus(fp, ((mf_modulus_kind_opts *)opts)->res);
}

static json_t *mjson(void *const *res, mf_dataset *const *ds, size_t n,
                     void *opts)
{
    (void)res;
    (void)ds;
    (void)n;
    const mf_modulus_kind_opts *mc = opts;
    json_t *doc = mf_report_modulus_json(mc->res);
    if (doc && mc->strength) {
        json_t *sd = mf_report_modulus_json(mc->strength);
        json_object_set(doc, "strength_model", json_object_get(sd, "model"));
        json_decref(sd);
    }
    return doc;
}

static int mparams(mf_params *P, void *const *res, mf_dataset *const *ds,
                   size_t n, void *opts, const mf_prov *prov, mf_error *err)
{
    (void)res;
    (void)ds;
    (void)n;
    const mf_modulus_kind_opts *mc = opts;
    int rc = mf_modulus_to_params(mc->res, P, prov, err);
    /* the strength where the data support it (a payload's criterion) */
    if (rc == MF_OK && mc->strength && mf_strength_to_params(mc->strength, P, prov, NULL) != MF_OK)
        mf_error_clear(err);
    return rc;
}

static void mopts(void *opts)
{
    mf_modulus_kind_opts *o = opts;
    mf_specimen_options_default(&o->spec);
    o->room_C = 25;
    o->tg_C = NAN;
}
static void mclear(void *opts)
{
    mf_modulus_kind_opts *o = opts;
    mf_modulus_result_free(o->res);
    mf_modulus_result_free(o->strength);
    o->res = o->strength = NULL;
}

/* E(T)'s warnings and every Grubbs outlier (a note: it is kept, flagged). */
static void mwarnings(void *const *res, mf_dataset *const *ds, size_t n, void *opts,
                      mf_warnings *out)
{
    (void)res;
    (void)ds;
    (void)n;
    const mf_modulus_result *r = ((mf_modulus_kind_opts *)opts)->res;
    if (!r)
        return;
    mf_warnings_append(out, &r->warnings);
    /* a strain from the crosshead measures the machine too: said once for
     * the set, with the machine's compliance where a gauge-length series
     * lets the data tell it */
    size_t nc = 0, first = 0;
    for (size_t i = r->n; i-- > 0;)
        if (r->spec[i].crosshead_uncorrected) {
            nc++;
            first = i;
        }
    if (nc) {
        double C, se, E, T;
        char est[320] = "";
        if (mf_machine_compliance_estimate(r->spec, r->n, &C, &se, &E, &T) == MF_OK)
            snprintf(est, sizeof est,
                     "; the specimens' gauge lengths at %.4g degC tell the machine's "
                     "compliance: %.3g +/- %.2g mm/N (a stiffness of %.4g N/mm), with it E = "
                     "%.4g MPa", T, C, se, C > 0 ? 1 / C : NAN, E * 1e-6);
        mf_warn(out, MF_SEV_WARNING, "E",
                "%zu of %zu specimens (the first %s) take their strain from the crosshead "
                "and no machine compliance is given: E includes the deflection of the "
                "machine, grips and load train and reads low (ASTM D638 measures the "
                "modulus with an extensometer); --machine-stiffness N/mm, "
                "--machine-compliance FILE or metadata machine_stiffness_N_per_mm corrects it%s",
                nc, r->n, r->spec[first].file, est);
    }
    for (size_t g = 0; g < r->ngroups; g++) {
        const mf_temp_group *G = &r->groups[g];
        if (G->outlier != MF_NO_OUTLIER)
            mf_warn(out, MF_SEV_NOTE, "E",
                    "%s: an outlier of the %.4g degC specimens (Grubbs G %.2f > %.2f)",
                    r->spec[G->first + G->outlier].file, G->temperature_C, G->grubbs_G,
                    G->grubbs_crit);
    }
}

#define MODULUS_OPTIONS "method toe room tg"
static int mset(void *opts, const char *name, const char *value, mf_error *err)
{
    mf_modulus_kind_opts *o = opts;
    int w;
    if (strcmp(name, "method") == 0) {
        if (mf_opt_word(name, value, "chord|regression|tangent", &w, err) != MF_OK)
            return MF_EINVAL;
        o->spec.method = w == 0 ? MF_MODULUS_CHORD
                         : w == 1 ? MF_MODULUS_REGRESSION : MF_MODULUS_TANGENT;
        return MF_OK;
    }
    if (strcmp(name, "toe") == 0) {
        if (mf_opt_word(name, value, "auto|on|off", &w, err) != MF_OK)
            return MF_EINVAL;
        o->spec.toe = w == 0 ? -1 : w == 1 ? 1 : 0;
        return MF_OK;
    }
    if (strcmp(name, "room") == 0)
        return mf_opt_number(name, value, 1, 0, &o->room_C, err);
    if (strcmp(name, "tg") == 0)
        return mf_opt_number(name, value, 1, 0, &o->tg_C, err);
    return mf_opt_unknown("modulus", name, MODULUS_OPTIONS, err);
}

/* A specimen's stress-strain curve with its modulus line over the strain
 * range it was fitted on (ISO 527-1 chord or the regression range), strain
 * from the toe-compensated origin (ASTM D638 X1). */
static json_t *mfigure(void *const *res, mf_dataset *const *ds, size_t n, size_t i,
                       void *opts)
{
    (void)n, (void)opts;
    const mf_specimen *sp = res[i];
    double *e = NULL, *sg = NULL;
    size_t m = 0;
    if (mf_tensile_curve(ds[i], &e, &sg, &m, NULL) != MF_OK)
        return NULL;
    double *line = malloc(2 * (m ? m : 1) * sizeof *line);
    json_t *f = NULL;
    if (line) {
        for (size_t k = 0; k < m; k++) {
            e[k] -= sp->toe_strain;
            int in = e[k] >= sp->fit_lo && e[k] <= sp->fit_hi;
            line[k] = in ? sp->intercept_Pa + sp->modulus_Pa * e[k] : NAN;
            line[m + k] = in ? sg[k] - line[k] : NAN;
        }
        char title[160];
        snprintf(title, sizeof title, "Tensile at %g degC: E = %.4g MPa", sp->temperature_C,
                 sp->modulus_Pa / 1e6);
        f = mf_fig_new(title, "strain (%, from the toe-compensated origin)", "stress (MPa)", 0);
        mf_fig_add(f, "stress-strain", "line", e, sg, m, 100, 1e-6);
        mf_fig_add(f, "modulus line", "line", e, line, m, 100, 1e-6);
        mf_fig_residual(f, "data - line (MPa)", "over the fitted range", e, line + m, m, 100,
                        1e-6);
    }
    free(line);
    free(e);
    free(sg);
    return f;
}
/* Tg for E(Tg)/E(room) from the parameter file's DSC, where not given. */
static int mfrom_params(void *opts, const mf_params *P, mf_error *err)
{
    (void)err;
    mf_modulus_kind_opts *o = opts;
    mf_quantity q;
    if (!isfinite(o->tg_C) && mf_params_get(P, "tg_dsc", &q, NULL) == MF_OK)
        o->tg_C = q.value;
    return MF_OK;
}

const mf_fitkind mf_fitkind_modulus = {
    .warnings = mwarnings, .from_params = mfrom_params,
    .name = "modulus", .test = "tensile", .opts_size = sizeof(mf_modulus_kind_opts),
    .opts_default = mopts, .opts_clear = mclear, .fit = mfit, .free = mfree,
    .status = mstatus, .json = mjson, .to_params = mparams, .combine = mcombine,
    .report_all = mreport_all,
    .set = mset, .options = MODULUS_OPTIONS, .figure = mfigure};
