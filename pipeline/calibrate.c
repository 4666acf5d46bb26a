/* The calibration as the CLI and a binding run it
 * (include/matfit/calibrate.h): a parameter file and the recordings in, a
 * new parameter file, the document and the text out. */
#include "matfit/calibrate.h"

#include <stdlib.h>
#include <string.h>

#include "matfit/memtext.h"

static void write_report(FILE *fp, const void *ctx) { mf_report_calibration(fp, ctx); }

int mf_calibrate_params(const mf_params *P, const char *geometry, mf_dataset *heating,
                        mf_dataset *bending, const char *set, mf_params **out, json_t **doc,
                        char **text, mf_error *err)
{
    *out = NULL;
    if (doc)
        *doc = NULL;
    if (text)
        *text = NULL;
    unsigned mask = 0;
    if (set && *set &&
        (mf_hinge_set_parse(set, strlen(set), &mask) != MF_OK || !mask || (mask >> MF_HINGES)))
        return mf_fail(err, MF_EINVAL, "the hinge set to calibrate on takes heated hinges as "
                                       "digits 1-%d, not '%s'", MF_HINGES, set);
    mf_actuator a;
    mf_actuator_default(&a);
    if (geometry && mf_actuator_load(geometry, &a, err) != MF_OK)
        return MF_EINPUT;
    /* the recordings hold the joints of the paper's three hinges */
    if (a.nhinges != MF_HINGES)
        return mf_fail(err, MF_EINPUT, "%s: %d hinges; a calibration takes the recordings of an "
                       "actuator of %d (their joint1_deg to joint%d_deg)", geometry, a.nhinges,
                       MF_HINGES, MF_HINGES);
    /* a calibration already in the file is where this one starts */
    mf_actuator_from_params(P, &a, NULL, 0);
    mf_materials m;
    int rc = mf_materials_from_params(P, &a, &m, err);
    if (rc != MF_OK)
        return rc;
    /* the conductivity is the parameter file's where it has one */
    mf_quantity kq;
    int fit_k = mf_params_get(P, "conductivity", &kq, NULL) != MF_OK;
    mf_calibration *c = malloc(sizeof *c);
    if (!c)
        return mf_fail(err, MF_ENOMEM, "out of memory");
    rc = mf_calibrate(&m, fit_k, &a, heating, bending, mask, c, err);
    /* the new file: a copy of P with the calibrated quantities */
    char *dump = rc == MF_OK ? mf_params_dumps(P) : NULL;
    if (rc == MF_OK && !dump)
        rc = mf_fail(err, MF_ENOMEM, "out of memory");
    if (rc == MF_OK)
        rc = mf_params_parse("the parameter file", dump, strlen(dump), out, err);
    free(dump);
    if (rc == MF_OK)
        rc = mf_calibration_to_params(c, heating, bending, *out, err);
    if (rc == MF_OK && doc && !(*doc = mf_calibration_json(c)))
        rc = mf_fail(err, MF_ENOMEM, "out of memory");
    if (rc == MF_OK && text && !(*text = mf_memtext(write_report, c)))
        rc = mf_fail(err, MF_ENOMEM, "out of memory");
    if (rc != MF_OK) {
        mf_params_free(*out);
        *out = NULL;
        if (doc) {
            json_decref(*doc);
            *doc = NULL;
        }
        if (text) {
            free(*text);
            *text = NULL;
        }
    }
    free(c);
    return rc;
}
