/* The CI gate (include/matfit/check.h): a parameter file against a
 * reference with tolerances; the decision in one place for the command
 * line and a binding. */
#include "matfit/check.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "matfit/slurp.h"
#include "matfit/warning.h"

/* One tolerance object: only its known keys, each a non-negative number. */
static int tolerance_ok(const char *name, const char *where, const json_t *t, mf_error *err)
{
    if (!json_is_object(t))
        return mf_fail(err, MF_EINPUT, "%s: %s: expected an object of relative, absolute "
                       "and sigma", name, where);
    const char *k;
    json_t *v;
    json_object_foreach((json_t *)t, k, v)
    {
        if (strcmp(k, "relative") && strcmp(k, "absolute") && strcmp(k, "sigma") &&
            strcmp(k, "comment"))
            return mf_fail(err, MF_EINPUT, "%s: %s: unknown key '%s'; expected relative, "
                           "absolute or sigma", name, where, k);
        if (strcmp(k, "comment") != 0 &&
            (!json_is_number(v) || !(json_number_value(v) >= 0) ||
             !isfinite(json_number_value(v))))
            return mf_fail(err, MF_EINPUT, "%s: %s.%s: expected a finite, non-negative "
                           "number", name, where, k);
    }
    return MF_OK;
}

int mf_tolerances_parse(const char *name, const char *buf, size_t len, json_t **out,
                        mf_error *err)
{
    *out = NULL;
    json_error_t je;
    json_t *t = json_loadb(buf, len, JSON_REJECT_DUPLICATES, &je);
    if (!t)
        return mf_fail(err, MF_EINPUT, "%s:%d:%d: not a tolerance file: %s", name, je.line,
                       je.column, je.text);
    int rc = json_is_object(t) ? MF_OK
                               : mf_fail(err, MF_EINPUT, "%s: expected a JSON object "
                                         "(docs/tolerances.json)", name);
    const char *k;
    json_t *v;
    if (rc == MF_OK)
        json_object_foreach(t, k, v)
        {
            if (rc != MF_OK)
                break;
            if (strcmp(k, "default") == 0)
                rc = tolerance_ok(name, "default", v, err);
            else if (strcmp(k, "quantities") == 0) {
                if (!json_is_object(v)) {
                    rc = mf_fail(err, MF_EINPUT, "%s: quantities: expected an object of "
                                 "tolerances by quantity", name);
                    break;
                }
                const char *q;
                json_t *tq;
                json_object_foreach(v, q, tq)
                {
                    char where[160];
                    snprintf(where, sizeof where, "quantities.%.100s", q);
                    if ((rc = tolerance_ok(name, where, tq, err)) != MF_OK)
                        break;
                }
            } else if (strcmp(k, "comment") != 0)
                rc = mf_fail(err, MF_EINPUT, "%s: unknown key '%s'; expected default, "
                             "quantities or comment", name, k);
        }
    if (rc != MF_OK) {
        json_decref(t);
        return rc;
    }
    *out = t;
    return MF_OK;
}

int mf_tolerances_read(const char *path, json_t **out, mf_error *err)
{
    char *buf = NULL;
    size_t len = 0;
    *out = NULL;
    int rc = mf_slurp_path(path, 0, &buf, &len, err);
    if (rc == MF_OK)
        rc = mf_tolerances_parse(mf_path_is_stdin(path) ? MF_STDIN_NAME : path, buf, len, out, err);
    free(buf);
    return rc;
}

/* The limit for |new - ref| from a tolerance entry: the largest of its
 * relative, absolute and sigma (combined standard errors) limits. */
static double limit_of(const json_t *t, double ref, double se_ref, double se_new)
{
    double lim = 0;
    json_t *v;
    if ((v = json_object_get(t, "relative")))
        lim = fmax(lim, json_number_value(v) * fabs(ref));
    if ((v = json_object_get(t, "absolute")))
        lim = fmax(lim, json_number_value(v));
    if ((v = json_object_get(t, "sigma")) && isfinite(se_ref) && isfinite(se_new))
        lim = fmax(lim, json_number_value(v) * hypot(se_ref, se_new));
    return lim;
}

/* A row that is a verdict without numbers. */
static void verdict(json_t *rows, int *fails, const char *quantity, json_t *at,
                    const char *result)
{
    (*fails)++;
    json_t *r = json_pack("{s:s, s:s}", "quantity", quantity, "result", result);
    if (r && at)
        json_object_set_new(r, "at", at);
    else
        json_decref(at);
    json_array_append_new(rows, r);
}

json_t *mf_check_json(const mf_params *N, const mf_params *R, const json_t *tol,
                      int fail_on_warning, const char *new_name, const char *ref_name)
{
    json_t *rows = json_array(), *warns = json_array();
    json_t *fallback = json_pack("{s:f}", "relative", 0.10);
    json_t *deflt = tol ? json_object_get(tol, "default") : NULL;
    int fails = 0;
    if (!rows || !warns || !fallback)
        goto nomem;
    /* one material, and something to compare */
    const char *mn = mf_params_material(N), *mr = mf_params_material(R);
    if (strcmp(mn ? mn : "", mr ? mr : "") != 0) {
        fails++;
        json_array_append_new(rows, json_pack("{s:s, s:s, s:s, s:s}", "quantity", "material",
                                              "reference", mr ? mr : "", "new", mn ? mn : "",
                                              "result", "DIFFERENT MATERIAL"));
    }
    if (mf_params_count(R) == 0)
        verdict(rows, &fails, "(all)", NULL, "EMPTY REFERENCE");
    for (size_t k = 0; k < mf_params_count(N); k++)
        if (!mf_params_has(R, mf_params_name(N, k)))
            verdict(rows, &fails, mf_params_name(N, k), NULL, "NOT IN REFERENCE");
    for (size_t k = 0; k < mf_params_count(R); k++) {
        const char *name = mf_params_name(R, k);
        mf_quantity qr, qn;
        mf_params_get(R, name, &qr, NULL);
        const json_t *t = tol ? json_object_get(json_object_get(tol, "quantities"), name) : NULL;
        if (!t)
            t = deflt ? deflt : fallback;
        if (mf_params_get(N, name, &qn, NULL) != MF_OK) {
            verdict(rows, &fails, name, NULL, "MISSING");
            continue;
        }
        int npts = qr.is_function ? 5 : 1;
        for (int i = 0; i < npts; i++) {
            double x = qr.is_function
                           ? qr.fn.range[0] + (qr.fn.range[1] - qr.fn.range[0]) * i / 4.0
                           : 0;
            json_t *at = qr.is_function ? json_real(x) : json_null();
            double vr, vn;
            if (mf_quantity_eval(&qr, x, &vr, NULL) != MF_OK ||
                mf_quantity_eval(&qn, x, &vn, NULL) != MF_OK || !isfinite(vr) ||
                !isfinite(vn)) {
                verdict(rows, &fails, name, at, "NOT EVALUABLE"); /* cannot pass */
                continue;
            }
            double lim = limit_of(t, vr, mf_quantity_eval_se(&qr, x),
                                  mf_quantity_eval_se(&qn, x));
            int pass = fabs(vn - vr) <= lim;
            fails += !pass;
            json_array_append_new(rows, json_pack("{s:s, s:o, s:f, s:f, s:f, s:f, s:s, s:s}",
                                                  "quantity", name, "at", at, "reference", vr,
                                                  "new", vn, "difference", vn - vr, "limit",
                                                  lim, "unit", qr.unit, "result",
                                                  pass ? "PASS" : "FAIL"));
        }
    }
    /* the warnings the new file carries, as its fits gave them */
    int nwarn = 0;
    for (size_t k = 0; k < mf_params_count(N); k++) {
        const char *qn = mf_params_name(N, k);
        for (size_t i = 0; i < mf_params_warnings(N, qn); i++) {
            int sev;
            const char *msg = mf_params_warning(N, qn, i, &sev);
            nwarn += sev == MF_SEV_WARNING;
            json_array_append_new(warns, json_pack("{s:s, s:s, s:s}", "quantity", qn,
                                                   "severity",
                                                   sev == MF_SEV_NOTE ? "note" : "warning",
                                                   "message", msg ? msg : ""));
        }
    }
    json_decref(fallback);
    int wfail = fail_on_warning && nwarn > 0;
    return json_pack("{s:s, s:s, s:i, s:b, s:b, s:o, s:o}", "new", new_name ? new_name : "",
                     "reference", ref_name ? ref_name : "", "failures", fails, "pass",
                     fails == 0 && !wfail, "failed_on_warning", wfail, "rows", rows,
                     "warnings", warns);
nomem:
    json_decref(rows);
    json_decref(warns);
    json_decref(fallback);
    return NULL;
}
