/* The tensile modulus as a fit kind (matfit/fitkind.h): each specimen's
 * modulus and strength, then E(T) over them (the combine). */
#include "matfit/fitkind.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "matfit/report.h"
#include "matfit/report_mechanical.h"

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
    mf_specimen *all = malloc(n * sizeof *all);
    if (!all)
        return mf_fail(err, MF_ENOMEM, "out of memory");
    for (size_t i = 0; i < n; i++)
        all[i] = *(const mf_specimen *)res[i];
    /* Tg comes in with the options (a batch passes DSC's): the fit
     * layer reads no parameter file */
    int rc = mf_modulus_fit(all, n, mc->room_C, mc->tg_C, &mc->res, err);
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
    return mf_report_modulus_json(((mf_modulus_kind_opts *)opts)->res);
}

static int mparams(mf_params *P, void *const *res, mf_dataset *const *ds,
                   size_t n, void *opts, const mf_prov *prov, mf_error *err)
{
    (void)res;
    (void)ds;
    (void)n;
    return mf_modulus_to_params(((mf_modulus_kind_opts *)opts)->res, P, prov, err);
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
    o->res = NULL;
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
    for (size_t g = 0; g < r->ngroups; g++) {
        const mf_temp_group *G = &r->groups[g];
        if (G->outlier != MF_NO_OUTLIER)
            mf_warn(out, MF_SEV_NOTE, "E",
                    "%s: an outlier of the %.4g degC specimens (Grubbs G %.2f > %.2f)",
                    r->spec[G->first + G->outlier].file, G->temperature_C, G->grubbs_G,
                    G->grubbs_crit);
    }
}

const mf_fitkind mf_fitkind_modulus = {
    .warnings = mwarnings,
    .name = "modulus", .test = "tensile", .opts_size = sizeof(mf_modulus_kind_opts),
    .opts_default = mopts, .opts_clear = mclear, .fit = mfit, .free = mfree,
    .status = mstatus, .json = mjson, .to_params = mparams, .combine = mcombine,
    .report_all = mreport_all};
