/* The diagnosis of one recording (include/matfit/diagnosis.h): the model
 * its kind calls for, the verdict, its document, text and figure. */
#include "matfit/calibrate.h"
#include "matfit/diagnosis.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "matfit/memtext.h"
#include "matfit/report_diagnose.h"
#include "kind.h"

#define DIAG_OPTIONS "pairs empirical limits replicates seed threads geometry"

mf_diag_options *mf_diag_options_alloc(void)
{
    mf_diag_options *o = malloc(sizeof *o);
    if (o)
        mf_diag_options_default(o);
    return o;
}

void mf_diag_options_free(mf_diag_options *o) { free(o); }

int mf_diag_options_set(mf_diag_options *o, const char *name, const char *value,
                        mf_error *err)
{
    static const char *const flags[] = {"pairs", "empirical", "limits"};
    int *slot[] = {&o->pairs, &o->empirical, &o->limits};
    for (size_t i = 0; i < sizeof flags / sizeof flags[0]; i++)
        if (name && strcmp(name, flags[i]) == 0) {
            int w = 1;
            if (value && mf_opt_word(name, value, "0|1", &w, err) != MF_OK)
                return MF_EINVAL;
            *slot[i] = w;
            return MF_OK;
        }
    double v;
    if (name && strcmp(name, "replicates") == 0) {
        if (mf_opt_number(name, value, 3, 1000, &v, err) != MF_OK || v != floor(v))
            return mf_fail(err, MF_EINVAL, "option 'replicates' takes a whole number in "
                           "[3, 1000], not '%s'", value ? value : "");
        o->replicates = (unsigned)v;
        return MF_OK;
    }
    if (name && strcmp(name, "seed") == 0) {
        if (mf_opt_number(name, value, 0, 4294967295.0, &v, err) != MF_OK || v != floor(v))
            return mf_fail(err, MF_EINVAL, "option 'seed' takes a whole number, not '%s'",
                           value ? value : "");
        o->seed = (unsigned long)v;
        return MF_OK;
    }
    if (name && strcmp(name, "geometry") == 0) {
        o->geometry = value && *value ? value : NULL;
        return MF_OK;
    }
    if (name && strcmp(name, "threads") == 0) {
        int w;
        if (mf_opt_word(name, value, "0|1|2", &w, err) != MF_OK)
            return MF_EINVAL;
        o->threads = w ? w : 2;
        return MF_OK;
    }
    return mf_opt_unknown("diagnose", name, DIAG_OPTIONS, err);
}

int mf_diagnosis_run(mf_dataset *ds, const mf_params *P, int recalibrate,
                     const mf_diag_options *o, mf_diagnosis **out, mf_error *err)
{
    *out = NULL;
    const char *kind = mf_dataset_kind(ds);
    int tma = strcmp(kind, "tma") == 0, bending = strcmp(kind, "bending") == 0;
    int aheat = strcmp(kind, "actuator_heating") == 0, res = strcmp(kind, "resistance") == 0;
    int dsc = strcmp(kind, "dsc") == 0, uni = strcmp(kind, "uniaxial") == 0;
    int ten = strcmp(kind, "tensile") == 0;
    if (!tma && !bending && !aheat && !res && !dsc && !uni && !ten && strcmp(kind, "joule") != 0)
        return mf_fail(err, MF_EINPUT, "%s: test = %s; a diagnosis takes joule recordings, "
                       "dsc scans, tma runs, resistance, tensile, uniaxial, bending and "
                       "actuator_heating recordings", mf_dataset_path(ds), kind);
    mf_diagnosis *d = calloc(1, sizeof *d);
    if (!d)
        return mf_fail(err, MF_ENOMEM, "%s: out of memory", mf_dataset_path(ds));
    int rc;
    if (bending || aheat) {
        mf_actuator geom;
        mf_actuator_default(&geom);
        rc = o && o->geometry ? mf_actuator_load(o->geometry, &geom, err) : MF_OK;
        if (rc == MF_OK)
            mf_actuator_from_params(P, &geom, NULL, 0); /* a calibration the file carries */
        if (rc == MF_OK)
            rc = bending ? mf_diag_bending_alloc(ds, P, &geom, &d->bending, &d->m, err)
                         : mf_diag_actuator_heating_alloc(ds, P, &geom, &d->aheat, &d->m, err);
        if (rc != MF_OK) {
            mf_diagnosis_free(d);
            return rc; /* the message names its file */
        }
    } else {
        rc = tma   ? mf_diag_tma_alloc(ds, &d->tma, &d->m, err)
             : dsc ? mf_diag_dsc_alloc(ds, &d->dsc, &d->m, err)
             : uni ? mf_diag_uniaxial_alloc(ds, &d->uni, &d->m, err)
             : ten ? mf_diag_tensile_alloc(ds, &d->ten, &d->m, err)
             : res ? mf_diag_resistance_alloc(ds, &d->resistance, &d->m, err)
                   : mf_diag_joule_alloc(ds, P, recalibrate, &d->joule, &d->m, err);
    }
    if (rc == MF_OK)
        rc = mf_diagnose(&d->m, o, &d->r, err);
    if (rc != MF_OK) {
        mf_diagnosis_free(d);
        return mf_error_at_code(err, mf_dataset_path(ds), rc);
    }
    *out = d;
    return MF_OK;
}

void mf_diagnosis_free(mf_diagnosis *d)
{
    if (!d)
        return;
    mf_diag_result_free(d->r);
    mf_diag_joule_free(d->joule);
    mf_diag_tma_free(d->tma);
    mf_diag_bending_free(d->bending);
    mf_diag_actuator_heating_free(d->aheat);
    mf_diag_resistance_free(d->resistance);
    mf_diag_dsc_free(d->dsc);
    mf_diag_uniaxial_free(d->uni);
    mf_diag_tensile_free(d->ten);
    free(d);
}

json_t *mf_diagnosis_json(const mf_diagnosis *d, const mf_dataset *ds)
{
    json_t *doc = mf_report_diagnose_json(&d->m, d->r);
    if (doc)
        json_object_set_new(doc, "file", json_string(mf_dataset_path(ds)));
    return doc;
}

static void write_report(FILE *fp, const void *ctx)
{
    const mf_diagnosis *d = ctx;
    mf_report_diagnose(fp, &d->m, d->r);
}

char *mf_diagnosis_text(const mf_diagnosis *d) { return mf_memtext(write_report, d); }

json_t *mf_diagnosis_figure(const mf_diagnosis *d)
{
    const mf_diag_result *r = d->r;
    size_t n = d->m.n;
    double *res = malloc((n ? n : 1) * sizeof *res);
    if (!res)
        return NULL;
    for (size_t k = 0; k < n; k++)
        res[k] = d->m.y[k] - r->model_base[k];
    char title[160], ylabel[64];
    snprintf(title, sizeof title, "Diagnosis: %s", r->verdict);
    snprintf(ylabel, sizeof ylabel, "recorded (%s)", d->m.unit ? d->m.unit : "");
    json_t *f = mf_fig_new(title,
                           d->tma       ? "temperature (degC)"
                           : d->bending ? "row + joint/4 (the recording's order)"
                                        : "time (s)",
                           ylabel, 0);
    mf_fig_add(f, "recording", "points", d->m.t, d->m.y, n, 1, 1);
    mf_fig_add(f, "base model", "line", d->m.t, r->model_base, n, 1, 1);
    if (r->best >= 0 && strcmp(r->verdict, "unexplained") != 0)
        mf_fig_add(f, r->cand[r->best].mech2 ? "with the two mechanisms" : "with the mechanism",
                   "line", d->m.t, r->model_best, n, 1, 1);
    if (r->empirical.ok) {
        char label[96];
        snprintf(label, sizeof label, "empirical: %s", r->empirical.form);
        mf_fig_add(f, label, "line", d->m.t, r->empirical.model, n, 1, 1);
    }
    mf_fig_residual(f, "recording - base model", "residual", d->m.t, res, n, 1, 1);
    free(res);
    json_t *reg = json_array();
    for (size_t k = 0; reg && k < r->nregions; k++)
        json_array_append_new(reg, json_pack("[f, f]", r->region_from[k], r->region_to[k]));
    if (f)
        json_object_set_new(f, "regions", reg);
    else
        json_decref(reg);
    return f;
}
