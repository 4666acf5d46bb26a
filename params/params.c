/* The parameter file (include/matfit/params.h, docs/PARAMS.md).
 * Kept in memory as the jansson tree it is written from, so that reading and
 * writing round-trip exactly (JSON_REAL_PRECISION(17)). */
#define _GNU_SOURCE
#include "matfit/params.h"
#include "matfit/json.h"
#include "matfit/import.h"
#include "matfit/plausible.h"
#include "matfit/warning.h"

#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <errno.h>
#include <string.h>
#include <time.h>

#include "matfit/atomic.h"
#include "matfit/slurp.h"
#include "matfit/sha256.h"
#include "matfit/warning.h"
#include "matfit/stats.h"
#include "matfit/version.h"

struct mf_params {
    json_t *root;
};

struct mf_prov {
    json_t *files;
    json_t *settings;
};

/* Units a parameter file may use, ASCII-spelled. */
static const char *units[] = {
    "1",        "Pa",       "MPa",       "K",        "degC",     "1/K",
    "s",        "m",        "mm",        "kg",       "g",        "kg/m^3",
    "J/K",      "W/K",      "J/(kg*K)",  "J/(g*K)",  "J/g",      "W/(m^2*K)",
    "W/(m*K)",  "ohm",      "ohm*m",     "ohm*m/K",  "A",        "V",
    "W",        "psi",      "deg",       "m^2/s",    "Pa*s",
};

/* Quantities whose unit is fixed by docs/PARAMS.md. */
static const struct {
    const char *name, *unit;
} fixed_units[] = {
    {"E", "Pa"},
    {"tg_dsc", "degC"},
    {"tg_tma", "degC"},
    {"delta_cp", "J/(g*K)"},
    {"cp", "J/(kg*K)"},
    {"cte_below", "1/K"},
    {"cte_above", "1/K"},
    {"resistivity", "ohm*m"},
    {"resistivity_alpha", "1/K"},
    {"heat_capacity", "J/K"},
    {"loss_coefficient", "W/K"},
    {"specific_heat", "J/(kg*K)"},
    {"h", "W/(m^2*K)"},
    {"density", "kg/m^3"},
    {"conductivity", "W/(m*K)"},
    {"actuator_hinge_width", "mm"},
    {"actuator_body_continuity", "1"},
    {"shear_modulus", "Pa"},
    {"crystallinity", "1"},
    {"bond_strength", "Pa"},
    {"silicone_strength", "Pa"},
    {"silicone_break_stretch", "1"},
    {"strength", "Pa"},
};

int mf_unit_known(const char *u)
{
    for (size_t i = 0; u && i < sizeof units / sizeof units[0]; i++)
        if (strcmp(units[i], u) == 0)
            return 1;
    return 0;
}

static const char *fixed_unit(const char *name)
{
    for (size_t i = 0; i < sizeof fixed_units / sizeof fixed_units[0]; i++)
        if (strcmp(fixed_units[i].name, name) == 0)
            return fixed_units[i].unit;
    return NULL;
}

void mf_time_now(char *buf, size_t n)
{
    /* SOURCE_DATE_EPOCH (reproducible builds) fixes the time for tests. */
    const char *sde = getenv("SOURCE_DATE_EPOCH");
    time_t t = sde ? (time_t)strtoll(sde, NULL, 10) : time(NULL);
    struct tm tm;
    gmtime_r(&t, &tm);
    strftime(buf, n, "%Y-%m-%dT%H:%M:%SZ", &tm);
}


/* A standard error of exactly 0 is one that could not be estimated (a
 * fixed parameter, a singular fit), never a perfect measurement: null. */
static json_t *se_or_null(double se)
{
    return isfinite(se) && se > 0 ? json_real(se) : json_null();
}

/* ---- provenance ------------------------------------------------------ */

mf_prov *mf_prov_alloc(void)
{
    mf_prov *p = calloc(1, sizeof *p);
    if (!p)
        return NULL;
    p->files = json_array();
    p->settings = json_object();
    if (!p->files || !p->settings) {
        mf_prov_free(p);
        return NULL;
    }
    return p;
}

void mf_prov_free(mf_prov *p)
{
    if (!p)
        return;
    json_decref(p->files);
    json_decref(p->settings);
    free(p);
}

int mf_prov_add_dataset(mf_prov *p, const mf_dataset *ds, mf_error *err)
{
    char hex[65];
    int rc = mf_dataset_sha256(ds, hex, err);
    if (rc != MF_OK)
        return rc;
    json_t *meta = json_object();
    for (size_t i = 0; i < mf_dataset_nmeta(ds); i++)
        json_object_set_new(meta, mf_dataset_meta_key(ds, i),
                            json_string(mf_dataset_meta_value(ds, i)));
    json_t *f = json_pack("{s:s, s:s, s:I, s:o}", "path", mf_dataset_path(ds),
                          "sha256", hex, "rows",
                          (json_int_t)mf_dataset_rows(ds), "metadata", meta);
    /* a column read with an assumed unit: said where the numbers go */
    const mf_source *src = mf_dataset_source(ds);
    json_t *assumed = NULL;
    for (size_t k = 0; f && src && k < src->ncols; k++) {
        if (!src->cols[k].assumed)
            continue;
        if (!assumed)
            json_object_set_new(f, "assumed_units", assumed = json_object());
        json_object_set_new(assumed, src->cols[k].contract,
                            json_pack("{s:s, s:s}", "column", src->cols[k].header, "unit",
                                      src->cols[k].assumed));
    }
    if (!f || json_array_append_new(p->files, f) != 0)
        return mf_fail(err, MF_ENOMEM, "out of memory");
    return MF_OK;
}

int mf_prov_add_setting(mf_prov *p, const char *key, const char *value)
{
    return json_object_set_new(p->settings, key, json_string(value)) == 0
               ? MF_OK
               : MF_ENOMEM;
}

static json_t *prov_json(const mf_prov *prov)
{
    char now[32];
    mf_time_now(now, sizeof now);
    /* "o" steals the reference of a new value, "O" adds one to a kept one */
    json_t *files = prov ? json_incref(prov->files) : json_array();
    json_t *settings = prov ? json_incref(prov->settings) : json_object();
    return json_pack("{s:o, s:o, s:s, s:s}", "files", files, "settings",
                     settings, "matfit_version", MF_VERSION, "time", now);
}

/* ---- the file -------------------------------------------------------- */

mf_params *mf_params_alloc(const char *material, const char *batch)
{
    mf_params *P = calloc(1, sizeof *P);
    if (!P)
        return NULL;
    char now[32];
    mf_time_now(now, sizeof now);
    P->root = json_pack("{s:s, s:i, s:s, s:s, s:s, s:s, s:{}}", "schema",
                        MF_PARAMS_SCHEMA, "schema_version",
                        MF_PARAMS_SCHEMA_VERSION, "material",
                        material ? material : "", "batch", batch ? batch : "",
                        "matfit_version", MF_VERSION, "created", now,
                        "quantities");
    if (!P->root) {
        free(P);
        return NULL;
    }
    return P;
}

void mf_params_free(mf_params *P)
{
    if (!P)
        return;
    json_decref(P->root);
    free(P);
}

static const char *str_field(const json_t *o, const char *k)
{
    const char *s = json_string_value(json_object_get(o, k));
    return s ? s : "";
}

const char *mf_params_material(const mf_params *P)
{
    return str_field(P->root, "material");
}
const char *mf_params_batch(const mf_params *P)
{
    return str_field(P->root, "batch");
}

static json_t *quantities(const mf_params *P)
{
    return json_object_get(P->root, "quantities");
}

static int check_unit(const char *name, const char *unit, mf_error *err)
{
    if (!mf_unit_known(unit))
        return mf_fail(err, MF_EINVAL,
                       "quantity '%s': unit '%s' is not one of the units of "
                       "docs/PARAMS.md",
                       name, unit ? unit : "(none)");
    const char *fu = fixed_unit(name);
    if (fu && strcmp(fu, unit) != 0)
        return mf_fail(err, MF_EINVAL,
                       "quantity '%s': unit '%s' where '%s' is expected", name,
                       unit, fu);
    return MF_OK;
}

int mf_params_set_measured(mf_params *P, const char *name, double value, const char *unit,
                           double se, const char *method, const mf_prov *prov, mf_error *err)
{
    const mf_plausible_range *row = mf_plausible_find(name);
    const char *to = fixed_unit(name) ? fixed_unit(name) : row ? row->unit : unit;
    double v = value, s = se;
    if (!(isfinite(v) && (isnan(s) || (s >= 0 && isfinite(s)))))
        return mf_fail(err, MF_EINVAL, "quantity '%s': %g +- %g is not a value with a "
                       "standard error", name, value, se);
    if (strcmp(unit, to) != 0 && mf_params_unit_convert(unit, to, &v, &s, err) != MF_OK) {
        char m[sizeof err->msg];
        snprintf(m, sizeof m, "%s", err->msg);
        return mf_fail(err, MF_EINVAL, "quantity '%s' (kept in %s): %s", name, to, m);
    }
    /* what no material can have is refused; what this one is unlikely to
     * have is kept with the warning (matfit/plausible.h) */
    mf_warnings w = {0};
    int verdict = mf_plausible_check(name, mf_class_of_name(mf_params_material(P)), v, NULL,
                                     "the value or its unit as given", NULL, &w);
    int rc = MF_OK;
    if (verdict == MF_IMPOSSIBLE)
        rc = mf_fail(err, MF_EINVAL, "quantity '%s' = %g %s: %s", name, value, unit,
                     w.n ? w.w[0].message : "physically impossible");
    if (rc == MF_OK)
        rc = mf_params_set_scalar(P, name, name, v, to, s, method, prov, err);
    if (rc == MF_OK && verdict == MF_IMPLAUSIBLE && w.n)
        rc = mf_params_add_warning(P, name, MF_SEV_WARNING, w.w[0].message, err);
    mf_warnings_free(&w);
    return rc;
}

int mf_params_set_scalar(mf_params *P, const char *name,
                         const char *description, double value,
                         const char *unit, double se, const char *method,
                         const mf_prov *prov, mf_error *err)
{
    int rc = check_unit(name, unit, err);
    if (rc)
        return rc;
    if (!isfinite(value))
        return mf_fail(err, MF_EINVAL, "quantity '%s': value is not finite",
                       name);
    json_t *q = json_pack("{s:s, s:o, s:s, s:o, s:s, s:o}", "description",
                          description ? description : "", "value",
                          json_real(value), "unit", unit, "stderr",
                          se_or_null(se), "method", method ? method : "",
                          "provenance", prov_json(prov));
    if (!q || json_object_set_new(quantities(P), name, q) != 0)
        return mf_fail(err, MF_ENOMEM, "out of memory");
    return MF_OK;
}

int mf_params_set_function(mf_params *P, const char *name,
                           const char *description, const char *unit,
                           const mf_function *fn, const char *method,
                           const mf_prov *prov, mf_error *err)
{
    int rc = check_unit(name, unit, err);
    if (rc)
        return rc;
    const mf_form *form = mf_form_find(fn->form);
    if (!form || form->npar != fn->npar)
        return mf_fail(err, MF_EINVAL,
                       "quantity '%s': form '%s' with %zu parameters is not "
                       "one of docs/PARAMS.md",
                       name, fn->form, fn->npar);
    json_t *pars = json_object();
    for (size_t j = 0; j < fn->npar; j++) {
        if (!isfinite(fn->value[j])) {
            json_decref(pars);
            return mf_fail(err, MF_EINVAL,
                           "quantity '%s': parameter '%s' is not finite", name,
                           form->par[j]);
        }
        if (!mf_unit_known(fn->units[j])) {
            json_decref(pars);
            return mf_fail(err, MF_EINVAL,
                           "quantity '%s': parameter '%s' has unit '%s', not "
                           "one of docs/PARAMS.md",
                           name, form->par[j], fn->units[j]);
        }
        json_object_set_new(pars, form->par[j],
                            json_pack("{s:o, s:s, s:o}", "value",
                                      json_real(fn->value[j]), "unit",
                                      fn->units[j], "stderr",
                                      se_or_null(fn->se[j])));
    }
    json_t *cov = json_null();
    if (fn->has_cov) {
        cov = json_array();
        for (size_t a = 0; a < fn->npar; a++) {
            json_t *row = json_array();
            for (size_t b = 0; b < fn->npar; b++)
                json_array_append_new(
                    row, mf_json_num(fn->cov[a * fn->npar + b]));
            json_array_append_new(cov, row);
        }
    }
    json_t *f = json_pack("{s:s, s:s, s:s, s:o, s:o, s:[f,f]}", "form",
                          fn->form, "equation", form->equation, "variable",
                          fn->variable, "parameters", pars, "covariance", cov,
                          "range", fn->range[0], fn->range[1]);
    json_t *q = json_pack("{s:s, s:s, s:o, s:s, s:o}", "description",
                          description ? description : "", "unit", unit,
                          "function", f, "method", method ? method : "",
                          "provenance", prov_json(prov));
    if (!q || json_object_set_new(quantities(P), name, q) != 0)
        return mf_fail(err, MF_ENOMEM, "out of memory");
    return MF_OK;
}

int mf_params_set_details(mf_params *P, const char *name, const char *json,
                          mf_error *err)
{
    json_t *q = json_object_get(quantities(P), name);
    if (!q)
        return mf_fail(err, MF_EINVAL, "quantity '%s' is not in the file",
                       name);
    json_error_t je;
    json_t *d = json_loads(json, 0, &je);
    if (!d || !json_is_object(d)) {
        json_decref(d);
        return mf_fail(err, MF_EINVAL,
                       "quantity '%s': details are not a JSON object", name);
    }
    json_object_set_new(q, "details", d);
    return MF_OK;
}

int mf_params_add_warning(mf_params *P, const char *name, int severity, const char *message,
                          mf_error *err)
{
    json_t *q = json_object_get(quantities(P), name);
    if (!q)
        return mf_fail(err, MF_EINVAL, "quantity '%s' is not in the file", name);
    json_t *w = json_object_get(q, "warnings");
    if (!w) {
        w = json_array();
        if (!w || json_object_set_new(q, "warnings", w) != 0)
            return mf_fail(err, MF_ENOMEM, "out of memory");
    }
    json_t *x = json_pack("{s:s, s:s}", "severity",
                          severity == MF_SEV_NOTE ? "note" : "warning", "message", message);
    if (!x || json_array_append_new(w, x) != 0)
        return mf_fail(err, MF_ENOMEM, "out of memory");
    return MF_OK;
}

size_t mf_params_warnings(const mf_params *P, const char *name)
{
    return json_array_size(json_object_get(json_object_get(quantities(P), name), "warnings"));
}

const char *mf_params_warning(const mf_params *P, const char *name, size_t i, int *severity)
{
    json_t *x = json_array_get(
        json_object_get(json_object_get(quantities(P), name), "warnings"), i);
    const char *sev = json_string_value(json_object_get(x, "severity"));
    if (severity)
        *severity = sev && strcmp(sev, "note") == 0 ? MF_SEV_NOTE : MF_SEV_WARNING;
    return json_string_value(json_object_get(x, "message"));
}

size_t mf_params_count(const mf_params *P)
{
    return json_object_size(quantities(P));
}

const char *mf_params_name(const mf_params *P, size_t i)
{
    const char *key;
    json_t *v;
    size_t k = 0;
    json_object_foreach(quantities(P), key, v)
    {
        if (k++ == i)
            return key;
    }
    return NULL;
}

int mf_params_has(const mf_params *P, const char *name)
{
    return json_object_get(quantities(P), name) != NULL;
}

int mf_params_copy(mf_params *dst, const mf_params *src, const char *name,
                   mf_error *err)
{
    json_t *q = json_object_get(quantities(src), name);
    if (!q)
        return mf_fail(err, MF_EINVAL, "quantity '%s' is not in the file",
                       name);
    json_object_set_new(quantities(dst), name, json_deep_copy(q));
    return MF_OK;
}

static double num_field(const json_t *o, const char *k)
{
    const json_t *v = json_object_get(o, k);
    return json_is_number(v) ? json_number_value(v) : NAN;
}

static void copy_str(char *dst, size_t n, const char *s)
{
    snprintf(dst, n, "%s", s ? s : "");
}

json_t *mf_params_details(const mf_params *P, const char *name)
{
    json_t *d = json_object_get(json_object_get(quantities(P), name), "details");
    return d ? json_deep_copy(d) : NULL;
}

int mf_params_get(const mf_params *P, const char *name, mf_quantity *q,
                  mf_error *err)
{
    json_t *o = json_object_get(quantities(P), name);
    if (!o)
        return mf_fail(err, MF_EINPUT,
                       "the parameter file has no quantity '%s'", name);
    memset(q, 0, sizeof *q);
    copy_str(q->name, sizeof q->name, name);
    copy_str(q->unit, sizeof q->unit, str_field(o, "unit"));
    copy_str(q->description, sizeof q->description,
             str_field(o, "description"));
    copy_str(q->method, sizeof q->method, str_field(o, "method"));
    json_t *f = json_object_get(o, "function");
    if (!f) {
        q->value = num_field(o, "value");
        q->se = num_field(o, "stderr");
        return MF_OK;
    }
    q->is_function = 1;
    mf_function *fn = &q->fn;
    copy_str(fn->form, sizeof fn->form, str_field(f, "form"));
    copy_str(fn->variable, sizeof fn->variable, str_field(f, "variable"));
    const mf_form *form = mf_form_find(fn->form);
    if (!form)
        return mf_fail(err, MF_EINPUT, "quantity '%s': unknown form '%s'",
                       name, fn->form);
    fn->npar = form->npar;
    json_t *pars = json_object_get(f, "parameters");
    for (size_t j = 0; j < form->npar; j++) {
        json_t *pj = json_object_get(pars, form->par[j]);
        copy_str(fn->names[j], sizeof fn->names[j], form->par[j]);
        copy_str(fn->units[j], sizeof fn->units[j], str_field(pj, "unit"));
        fn->value[j] = num_field(pj, "value");
        fn->se[j] = num_field(pj, "stderr");
    }
    json_t *cov = json_object_get(f, "covariance");
    if (json_is_array(cov)) {
        fn->has_cov = 1;
        for (size_t a = 0; a < fn->npar; a++)
            for (size_t b = 0; b < fn->npar; b++)
                fn->cov[a * fn->npar + b] =
                    json_number_value(json_array_get(json_array_get(cov, a), b));
    }
    json_t *range = json_object_get(f, "range");
    fn->range[0] = json_number_value(json_array_get(range, 0));
    fn->range[1] = json_number_value(json_array_get(range, 1));
    return MF_OK;
}

int mf_quantity_eval(const mf_quantity *q, double x, double *y, mf_error *err)
{
    if (!q->is_function) {
        *y = q->value;
        return MF_OK;
    }
    const mf_form *form = mf_form_find(q->fn.form);
    if (!form)
        return mf_fail(err, MF_EINPUT, "quantity '%s': unknown form '%s'",
                       q->name, q->fn.form);
    double v = form->eval(q->fn.value, x);
    if (!isfinite(v))
        return mf_fail(err, MF_EDOMAIN,
                       "quantity '%s' cannot be evaluated at %g", q->name, x);
    *y = v;
    return MF_OK;
}

struct form_at {
    const mf_form *form;
    double x;
};

static double form_at_x(const double *p, void *d)
{
    const struct form_at *f = d;
    return f->form->eval(p, f->x);
}

double mf_quantity_eval_se(const mf_quantity *q, double x)
{
    if (!q->is_function)
        return q->se;
    const mf_function *fn = &q->fn;
    const mf_form *form = mf_form_find(fn->form);
    if (!form || !fn->has_cov)
        return NAN;
    struct form_at fa = {form, x};
    return mf_delta_se(fn->value, fn->cov, fn->npar, form_at_x, &fa);
}

#define DUMP_FLAGS MF_JSON_FLAGS

char *mf_params_dumps(const mf_params *P)
{
    return json_dumps(P->root, DUMP_FLAGS);
}

int mf_params_eval(const mf_params *P, const char *name, double x, double *y, double *se,
                   int *outside, mf_error *err)
{
    mf_quantity q;
    int rc = mf_params_get(P, name, &q, err);
    if (rc != MF_OK)
        return rc;
    if ((rc = mf_quantity_eval(&q, x, y, err)) != MF_OK)
        return rc;
    if (se)
        *se = q.is_function ? mf_quantity_eval_se(&q, x) : q.se;
    if (outside)
        *outside = q.is_function && isfinite(q.fn.range[0]) && isfinite(q.fn.range[1]) &&
                   (x < q.fn.range[0] || x > q.fn.range[1]);
    return MF_OK;
}

int mf_params_write(const mf_params *P, const char *path, mf_error *err)
{
    mf_atomic a;
    int rc = mf_atomic_open(&a, path, err);
    if (rc)
        return rc;
    if (json_dumpf(P->root, a.fp, DUMP_FLAGS) != 0 || fputc('\n', a.fp) == EOF) {
        int e = errno;
        mf_atomic_abort(&a);
        return mf_fail(err, MF_EIO, "%s: cannot write: %s", path,
                       e ? strerror(e) : "out of memory or a write error");
    }
    return mf_atomic_commit(&a, err);
}

/* ---- reading and validation ----------------------------------------- */

static int bad(mf_error *err, const char *file, const char *path,
               const char *what)
{
    return mf_fail(err, MF_EINPUT, "%s: %s: %s", file, path, what);
}

static int validate_unc(const json_t *o, const char *file, const char *where,
                        mf_error *err)
{
    const json_t *se = json_object_get(o, "stderr");
    if (se && !json_is_null(se) &&
        !(json_is_number(se) && json_number_value(se) >= 0))
        return bad(err, file, where,
                   "'stderr' must be a non-negative number or null");
    return MF_OK;
}

/* Why an npar x npar covariance (numbers, checked) cannot be one, or NULL:
 * every entry finite, the matrix symmetric (to 1e-9 of its scale) and
 * positive semi-definite (a Cholesky factorisation with a tolerance of
 * 1e-10 of the largest variance; a fixed parameter's zero row is allowed).
 * An asymmetric or indefinite one would make every 95 % interval computed
 * from it meaningless, or NaN. */
static const char *cov_invalid(const json_t *cov, size_t n)
{
    double c[MF_FORM_MAXP * MF_FORM_MAXP], big = 0;
    for (size_t a = 0; a < n; a++)
        for (size_t b = 0; b < n; b++) {
            c[a * n + b] = json_number_value(json_array_get(json_array_get(cov, a), b));
            if (!isfinite(c[a * n + b]))
                return "'function.covariance' entries must be finite";
            big = fmax(big, fabs(c[a * n + b]));
        }
    for (size_t a = 0; a < n; a++)
        for (size_t b = 0; b < a; b++)
            if (fabs(c[a * n + b] - c[b * n + a]) > 1e-9 * big)
                return "'function.covariance' must be symmetric";
    /* Cholesky, in place on the lower triangle */
    double tol = 1e-10 * big;
    for (size_t j = 0; j < n; j++) {
        double d = c[j * n + j];
        for (size_t k = 0; k < j; k++)
            d -= c[j * n + k] * c[j * n + k];
        if (d < -tol)
            return "'function.covariance' must be positive semi-definite (a variance "
                   "below zero, or correlations beyond one)";
        double l = d > tol ? sqrt(d) : 0;
        c[j * n + j] = l;
        for (size_t i = j + 1; i < n; i++) {
            double v = c[i * n + j];
            for (size_t k = 0; k < j; k++)
                v -= c[i * n + k] * c[j * n + k];
            if (l == 0 && fabs(v) > sqrt(tol) * sqrt(big))
                return "'function.covariance' must be positive semi-definite (a "
                       "parameter without variance that correlates)";
            c[i * n + j] = l > 0 ? v / l : 0;
        }
    }
    return NULL;
}

/* The parameter file's schema (docs/PARAMS.md): every key, type, unit
 * and uncertainty.
 * Inputs:  root  the parsed document; file for messages
 * Returns: MF_OK, or MF_EINPUT with err naming the file and the quantity. */
static int validate(const json_t *root, const char *file, mf_error *err)
{
    char where[160];
    if (!json_is_object(root))
        return mf_fail(err, MF_EINPUT, "%s: expected a JSON object", file);
    const char *schema = json_string_value(json_object_get(root, "schema"));
    if (!schema || strcmp(schema, MF_PARAMS_SCHEMA) != 0)
        return mf_fail(err, MF_EINPUT,
                       "%s: 'schema' must be \"%s\"; this is not a matfit "
                       "parameter file",
                       file, MF_PARAMS_SCHEMA);
    const json_t *ver = json_object_get(root, "schema_version");
    if (!json_is_integer(ver))
        return mf_fail(err, MF_EINPUT,
                       "%s: 'schema_version' must be an integer", file);
    if (json_integer_value(ver) != MF_PARAMS_SCHEMA_VERSION)
        return mf_fail(err, MF_EINPUT,
                       "%s: schema_version %lld is not supported; this matfit "
                       "(%s) reads schema_version %d",
                       file, (long long)json_integer_value(ver), MF_VERSION,
                       MF_PARAMS_SCHEMA_VERSION);
    for (const char *const *k = (const char *const[]){"material", "batch",
                                                      "created", NULL};
         *k; k++)
        if (!json_is_string(json_object_get(root, *k)))
            return mf_fail(err, MF_EINPUT, "%s: '%s' must be a string", file,
                           *k);
    const json_t *qs = json_object_get(root, "quantities");
    if (!json_is_object(qs))
        return mf_fail(err, MF_EINPUT, "%s: 'quantities' must be an object",
                       file);
    const char *name;
    json_t *q;
    json_object_foreach((json_t *)qs, name, q)
    {
        snprintf(where, sizeof where, "quantities.%s", name);
        if (!json_is_object(q))
            return bad(err, file, where, "expected an object");
        const char *unit = json_string_value(json_object_get(q, "unit"));
        mf_error uerr;
        if (check_unit(name, unit, &uerr) != MF_OK)
            return bad(err, file, where, uerr.msg);
        if (!json_is_string(json_object_get(q, "method")))
            return bad(err, file, where, "'method' must be a string");
        const json_t *prov = json_object_get(q, "provenance");
        if (!json_is_object(prov) ||
            !json_is_array(json_object_get(prov, "files")))
            return bad(err, file, where,
                       "'provenance' must be an object with a 'files' array");
        const json_t *fi;
        size_t idx;
        json_array_foreach(json_object_get(prov, "files"), idx, fi)
        {
            const char *h = json_string_value(json_object_get(fi, "sha256"));
            if (!json_is_string(json_object_get(fi, "path")) || !h ||
                strlen(h) != 64 || strspn(h, "0123456789abcdef") != 64)
                return bad(err, file, where,
                           "each provenance file needs a 'path' and a "
                           "64-digit hex 'sha256'");
        }
        const json_t *wa = json_object_get(q, "warnings"), *wx;
        if (wa && !json_is_array(wa))
            return bad(err, file, where, "'warnings' must be an array");
        json_array_foreach(wa, idx, wx)
        {
            const char *sev = json_string_value(json_object_get(wx, "severity"));
            if (!sev || (strcmp(sev, "note") && strcmp(sev, "warning")) ||
                !json_is_string(json_object_get(wx, "message")))
                return bad(err, file, where,
                           "each warning needs a 'severity' (note or warning) and a "
                           "'message'");
        }
        const json_t *f = json_object_get(q, "function");
        const json_t *v = json_object_get(q, "value");
        if (!f == !v)
            return bad(err, file, where,
                       "expected exactly one of 'value' (a scalar) or "
                       "'function'");
        if (v) {
            if (!json_is_number(v))
                return bad(err, file, where, "'value' must be a number");
            int rc = validate_unc(q, file, where, err);
            if (rc)
                return rc;
            continue;
        }
        const char *fname = json_string_value(json_object_get(f, "form"));
        const mf_form *form = mf_form_find(fname);
        if (!form)
            return bad(err, file, where,
                       "'function.form' is not a form of docs/PARAMS.md");
        if (!json_is_string(json_object_get(f, "variable")))
            return bad(err, file, where, "'function.variable' must be a string");
        const json_t *pars = json_object_get(f, "parameters");
        if (!json_is_object(pars) || json_object_size(pars) != form->npar)
            return bad(err, file, where,
                       "'function.parameters' must hold exactly the form's "
                       "parameters");
        for (size_t j = 0; j < form->npar; j++) {
            const json_t *pj = json_object_get(pars, form->par[j]);
            char pw[224];
            snprintf(pw, sizeof pw, "%s.function.parameters.%s", where,
                     form->par[j]);
            if (!json_is_object(pj) ||
                !json_is_number(json_object_get(pj, "value")))
                return bad(err, file, pw, "expected an object with a 'value'");
            if (!mf_unit_known(json_string_value(json_object_get(pj, "unit"))))
                return bad(err, file, pw,
                           "'unit' is not one of docs/PARAMS.md");
            int rc = validate_unc(pj, file, pw, err);
            if (rc)
                return rc;
        }
        const json_t *cov = json_object_get(f, "covariance");
        if (cov && !json_is_null(cov)) {
            if (!json_is_array(cov) || json_array_size(cov) != form->npar)
                return bad(err, file, where,
                           "'function.covariance' must be an npar x npar "
                           "array or null");
            for (size_t a = 0; a < form->npar; a++) {
                const json_t *row = json_array_get(cov, a);
                if (!json_is_array(row) || json_array_size(row) != form->npar)
                    return bad(err, file, where,
                               "'function.covariance' must be an npar x npar "
                               "array or null");
                for (size_t b = 0; b < form->npar; b++)
                    if (!json_is_number(json_array_get(row, b)))
                        return bad(err, file, where,
                                   "'function.covariance' entries must be "
                                   "numbers");
            }
            const char *why = cov_invalid(cov, form->npar);
            if (why)
                return bad(err, file, where, why);
        }
        const json_t *range = json_object_get(f, "range");
        if (!json_is_array(range) || json_array_size(range) != 2 ||
            !json_is_number(json_array_get(range, 0)) ||
            !json_is_number(json_array_get(range, 1)))
            return bad(err, file, where,
                       "'function.range' must be two numbers");
    }
    return MF_OK;
}

static int from_root(json_t *root, const char *name, mf_params **out,
                     mf_error *err)
{
    int rc = validate(root, name, err);
    if (rc) {
        json_decref(root);
        return rc;
    }
    mf_params *P = calloc(1, sizeof *P);
    if (!P) {
        json_decref(root);
        return mf_fail(err, MF_ENOMEM, "out of memory");
    }
    P->root = root;
    *out = P;
    return MF_OK;
}

int mf_params_parse(const char *name, const char *buf, size_t len,
                    mf_params **out, mf_error *err)
{
    *out = NULL; /* on any failure too */
    json_error_t je;
    json_t *root = json_loadb(buf, len, JSON_REJECT_DUPLICATES, &je);
    if (!root)
        return mf_fail(err, MF_EINPUT, "%s:%d:%d: not valid JSON: %s", name,
                       je.line, je.column, je.text);
    return from_root(root, name, out, err);
}

int mf_params_read(const char *path, mf_params **out, mf_error *err)
{
    *out = NULL; /* on any failure too */
    /* the whole file, then one parse from memory (jansson's stream reader
     * takes a getc per character); a FIFO, a device or a runaway file is
     * refused before it is read */
    char *buf = NULL;
    size_t len = 0;
    int rc = mf_slurp_path(path, 0, &buf, &len, err);
    if (rc == MF_OK)
        rc = mf_params_parse(mf_path_is_stdin(path) ? MF_STDIN_NAME : path, buf, len, out, err);
    free(buf);
    return rc;
}

json_t *mf_params_inputs(const mf_params *P)
{
    json_t *files = json_array(), *seen = json_object();
    const char *name;
    json_t *q;
    json_object_foreach(quantities(P), name, q)
    {
        size_t i;
        json_t *f;
        json_array_foreach(json_object_get(json_object_get(q, "provenance"), "files"), i, f)
        {
            const char *h = json_string_value(json_object_get(f, "sha256"));
            const char *p = json_string_value(json_object_get(f, "path"));
            char key[4300];
            snprintf(key, sizeof key, "%s %s", h ? h : "", p ? p : "");
            if (!files || !seen || json_object_get(seen, key))
                continue;
            json_object_set_new(seen, key, json_true());
            json_array_append(files, f);
        }
    }
    json_decref(seen);
    return files;
}
