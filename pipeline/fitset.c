/* One driver for every fit kind (include/matfit/fitkind.h): read each
 * file, fit it, judge it, combine, and from the set the reports and the
 * parameter quantities. */
#include "matfit/fitkind.h"

#include <assert.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "matfit/guard.h"
#include "matfit/memtext.h"
#include "matfit/plausible.h"
#include "matfit/report.h"
#include "matfit/stats.h"
#include "kind.h"

#include <math.h>

const mf_fitkind *mf_fitkind_find(const char *name)
{
    for (const mf_fitkind *const *k = mf_fitkinds; *k; k++)
        if (strcmp((*k)->name, name) == 0)
            return *k;
    return NULL;
}

void *mf_fitkind_opts_alloc(const mf_fitkind *k)
{
    void *o = calloc(1, k->opts_size);
    if (o && k->opts_default)
        k->opts_default(o);
    return o;
}

void mf_fitkind_opts_free(const mf_fitkind *k, void *opts)
{
    if (!opts)
        return;
    if (k->opts_clear)
        k->opts_clear(opts);
    free(opts);
}

/* A dataset of the set (f->ds, owned): kind checked, fitted, judged;
 * f->ok when all held. */
static void fit_loaded(const mf_fitkind *k, void *opts, mf_fitset_file *f)
{
    mf_error err = {0};
    if (strcmp(mf_dataset_kind(f->ds), k->test) != 0) {
        snprintf(f->msg, sizeof f->msg, "%s: test = %s, but the %s fit needs test = %s",
                 f->path, mf_dataset_kind(f->ds), k->name, k->test);
        return;
    }
    f->res = k->fit(f->ds, opts, &err);
    if (!f->res) {
        mf_error_at(&err, f->path);
        snprintf(f->msg, sizeof f->msg, "%s", err.msg);
        return;
    }
    char why[512] = "";
    if (k->status(f->res, why, sizeof why) != MF_OK) {
        snprintf(f->msg, sizeof f->msg, "%s: the fit is not valid: %s", f->path, why);
        return;
    }
    f->ok = 1;
}

/* One file: read (its hash as it is read: the parameter file's
 * provenance), then fit_loaded. */
static void run_file(const mf_fitkind *k, void *opts, mf_fitset_file *f,
                     const mf_read_opts *ro)
{
    mf_error err = {0};
    /* the command is the kind where the file does not say it */
    mf_read_opts hint = ro ? *ro : (mf_read_opts){0};
    if (!hint.kind_hint)
        hint.kind_hint = k->test;
    if (mf_dataset_open(f->path, &hint, MF_READ_SHA256, &f->ds, &err) != MF_OK) {
        snprintf(f->msg, sizeof f->msg, "%s", err.msg);
        return;
    }
    fit_loaded(k, opts, f);
}

int mf_fitset_alloc(const mf_fitkind *k, void *opts, const char *const *paths, size_t n,
                    mf_fitset **out, mf_error *err)
{
    *out = NULL;
    mf_fitset *s = calloc(1, sizeof *s);
    if (s) {
        s->file = calloc(n ? n : 1, sizeof *s->file);
        s->ds = calloc(n ? n : 1, sizeof *s->ds);
        s->res = calloc(n ? n : 1, sizeof *s->res);
    }
    if (!s || !s->file || !s->ds || !s->res) {
        mf_fitset_free(s);
        return mf_fail(err, MF_ENOMEM, "%s: out of memory", k->name);
    }
    s->kind = k;
    s->opts = opts;
    s->n = n;
    for (size_t i = 0; i < n; i++)
        s->file[i].path = paths[i];
    *out = s;
    return MF_OK;
}

void mf_fitset_run_file(mf_fitset *s, size_t i, const mf_read_opts *ro)
{
    MF_GUARD_BEGIN;
    assert(i < s->n);
    run_file(s->kind, s->opts, &s->file[i], ro);
    MF_GUARD_END;
}

void mf_fitset_fit_dataset(mf_fitset *s, size_t i, mf_dataset *ds)
{
    MF_GUARD_BEGIN;
    assert(i < s->n && !s->file[i].ds);
    s->file[i].ds = ds;
    fit_loaded(s->kind, s->opts, &s->file[i]);
    MF_GUARD_END;
}

int mf_fitset_finish(mf_fitset *s, unsigned flags, int combine)
{
    MF_GUARD_BEGIN;
    const mf_fitkind *k = s->kind;
    s->flags = flags;
    s->nread = 0;
    for (size_t i = 0; i < s->n; i++) {
        mf_fitset_file *f = &s->file[i];
        if (!f->ds && (flags & MF_FITSET_SKIP_UNREADABLE)) {
            f->skipped = 1; /* left out, said, and the status tells */
            s->skipped = 1;
            continue;
        }
        if (!f->ok && (flags & MF_FITSET_PARTIAL)) {
            f->skipped = 1; /* left out: the others stand without it */
            s->failed = 1;
            continue;
        }
        if (!f->ok)
            s->bad = 1;
        if (f->ds) {
            s->ds[s->nread] = f->ds;
            s->res[s->nread] = f->res;
            s->nread++;
        }
    }
    if (s->nread == 0 && !s->bad) {
        if (!s->failed) /* (failed files have each said why) */
            snprintf(s->msg, sizeof s->msg, "%s: none of the input files could be read",
                     k->name);
        s->bad = 1;
    }
    if (combine)
        mf_fitset_combine(s);
    MF_GUARD_END;
    return s->bad || s->skipped || s->failed ? MF_EINPUT : MF_OK;
}

/* The set's quantities (as the parameter file would get them) against the
 * plausibility table for the files' material class: implausible ones are
 * warned of, an impossible one fails the set with the reason.  A set whose
 * quantities cannot be made is left to mf_fitset_to_params to say so. */
static void judge(mf_fitset *s)
{
    if (s->judged || s->bad || !s->nread)
        return;
    s->judged = 1;
    /* an assumption made at reading is said where the numbers are */
    for (size_t i = 0; i < s->nread; i++) {
        const mf_source *src = mf_dataset_source(s->ds[i]);
        for (size_t k = 0; src && k < src->ncols; k++)
            if (src->cols[k].assumed)
                mf_warn(&s->plausibility, MF_SEV_NOTE, "",
                        "%s: column '%s' states no unit: taken as %s, the unit of %s "
                        "(--map %s='%s*F' converts another)",
                        mf_dataset_path(s->ds[i]), src->cols[k].header, src->cols[k].assumed,
                        src->cols[k].contract, src->cols[k].contract, src->cols[k].header);
    }
    mf_params *P = mf_params_alloc("", "");
    mf_prov *prov = mf_prov_alloc();
    mf_error e = {0};
    if (P && prov && s->kind->to_params(P, s->res, s->ds, s->nread, s->opts, prov, &e) == MF_OK) {
        double E = NAN;
        mf_params_eval(P, "E", 25, &E, NULL, NULL, NULL);
        s->cls = mf_class_of_files(s->ds, s->nread, E, s->cls_how, sizeof s->cls_how);
        size_t before = s->plausibility.n;
        int v = mf_params_plausibility(P, s->cls, s->ds, s->nread, &s->plausibility);
        if (s->plausibility.n > before)
            mf_warn(&s->plausibility, MF_SEV_NOTE, "",
                    "plausible ranges taken for material class %s (%s; docs/PLAUSIBILITY.md)",
                    mf_class_name(s->cls), s->cls_how);
        if (v == MF_IMPOSSIBLE) {
            const char *why = "";
            for (size_t i = before; i < s->plausibility.n; i++)
                if (strstr(s->plausibility.w[i].message, "physically impossible")) {
                    why = s->plausibility.w[i].message;
                    break;
                }
            snprintf(s->msg, sizeof s->msg, "%s: not a result: %s", s->kind->name, why);
            s->bad = 1;
        }
    }
    mf_prov_free(prov);
    mf_params_free(P);
}

int mf_fitset_combine(mf_fitset *s)
{
    if (s->bad)
        return MF_EINPUT;
    MF_GUARD_BEGIN;
    mf_error e = {0};
    if (s->kind->combine && s->kind->combine(s->res, s->ds, s->nread, s->opts, &e) != MF_OK) {
        snprintf(s->msg, sizeof s->msg, "%s", e.msg);
        s->bad = 1;
    }
    judge(s);
    if (!s->bad && (s->flags & MF_FITSET_STRICT)) {
        mf_warnings w = {0};
        mf_fitset_warnings(s, &w);
        size_t nw = 0, first = 0;
        for (size_t i = w.n; i-- > 0;)
            if (w.w[i].severity == MF_SEV_WARNING) {
                nw++;
                first = i;
            }
        if (nw || w.nomem) {
            snprintf(s->msg, sizeof s->msg, "%s: --strict: %zu warning%s, the first: %s",
                     s->kind->name, nw, nw == 1 ? "" : "s",
                     nw ? w.w[first].message : "(lost: out of memory)");
            s->bad = 1;
        }
        mf_warnings_free(&w);
    }
    MF_GUARD_END;
    return s->bad ? MF_EINPUT : MF_OK;
}

int mf_fitset_run(const mf_fitkind *k, void *opts, const char *const *paths, size_t n,
                  const mf_read_opts *ro, unsigned flags, mf_fitset **out, mf_error *err)
{
    *out = NULL; /* on any failure too */
    int rc = mf_fitset_alloc(k, opts, paths, n, out, err);
    if (rc != MF_OK)
        return rc;
    for (size_t i = 0; i < n; i++)
        mf_fitset_run_file(*out, i, ro);
    return mf_fitset_finish(*out, flags, 1);
}

json_t *mf_fitset_json(const mf_fitset *s)
{
    json_t *doc = s->kind->json(s->res, s->ds, s->nread, s->opts);
    /* the set's plausibility warnings, beside the kind's own ("warnings") */
    if (doc && s->plausibility.n)
        json_object_set_new(doc, "plausibility", mf_report_warnings_json(&s->plausibility));
    /* the files left out, each with why: the document is of the others */
    json_t *errs = doc && (s->skipped || s->failed) ? json_array() : NULL;
    for (size_t k = 0; errs && k < s->n; k++)
        if (s->file[k].skipped)
            json_array_append_new(errs, json_pack("{s:s, s:s}", "file", s->file[k].path,
                                                  "message", s->file[k].msg));
    if (errs)
        json_object_set_new(doc, "errors", errs);
    return doc;
}

void mf_fitset_report(const mf_fitset *s, FILE *fp)
{
    if (s->kind->report_all) {
        s->kind->report_all(fp, s->res, s->ds, s->nread, s->opts);
    } else {
        for (size_t i = 0; i < s->nread; i++) {
            fprintf(fp, "== %s\n", mf_dataset_path(s->ds[i]));
            s->kind->report(fp, s->res[i]);
        }
    }
    mf_report_warnings(fp, &s->plausibility);
}

int mf_fitset_stage_params(const mf_fitset *s, const char *path, const char *material,
                           const char *batch, mf_atomic *staged, int *lock, mf_error *err)
{
    assert(s && path && staged && lock);
    memset(staged, 0, sizeof *staged);
    if (s->bad || !s->nread)
        return mf_fail(err, MF_EINVAL, "%s: not written: the fits did not all succeed", path);
    const char *mat = material ? material : mf_dataset_meta_string(s->ds[0], "material");
    const char *bat = batch ? batch : mf_dataset_meta_string(s->ds[0], "batch");
    /* read, updated and staged under the lock: another run's update
     * between the read and the rename would be lost */
    *lock = mf_params_lock(path);
    mf_params *P = NULL;
    int rc = access(path, F_OK) == 0 ? mf_params_read(path, &P, err)
             : (P = mf_params_alloc(mat ? mat : "", bat ? bat : ""))
                 ? MF_OK
                 : mf_fail(err, MF_ENOMEM, "%s: out of memory", path);
    char *text = NULL;
    if (rc == MF_OK)
        rc = mf_fitset_to_params(s, P, err);
    if (rc == MF_OK && !(text = mf_params_dumps(P)))
        rc = mf_fail(err, MF_ENOMEM, "%s: out of memory", path);
    if (rc == MF_OK)
        rc = mf_atomic_open(staged, path, err);
    if (rc == MF_OK && fputs(text, staged->fp) < 0) {
        mf_atomic_abort(staged);
        rc = mf_fail(err, MF_EIO, "%s: cannot write", path);
    }
    free(text);
    mf_params_free(P);
    if (rc != MF_OK) {
        mf_params_unlock(*lock);
        *lock = -1;
    }
    return rc;
}

int mf_fitkind_opts_params_file(const mf_fitkind *k, void *opts, const char *path,
                                int optional, mf_params **P, mf_error *err)
{
    *P = NULL;
    if (!k->from_params)
        return mf_fail(err, MF_EINVAL, "--params: the %s fit takes nothing from a parameter "
                       "file", k->name);
    if (optional && access(path, F_OK) != 0)
        return MF_OK;
    int rc = mf_params_read(path, P, err);
    if (rc == MF_OK && (rc = mf_fitkind_opts_params(k, opts, *P, err)) != MF_OK) {
        mf_params_free(*P);
        *P = NULL;
    }
    return rc;
}

int mf_fitset_to_params(const mf_fitset *s, mf_params *P, mf_error *err)
{
    if (s->bad || !s->nread)
        return mf_fail(err, MF_EINVAL, "%s: a set with failures has no parameter "
                       "quantities", s->kind->name);
    MF_GUARD_BEGIN;
    mf_prov *prov = mf_prov_alloc();
    int rc = prov ? MF_OK : mf_fail(err, MF_ENOMEM, "%s: out of memory", s->kind->name);
    for (size_t i = 0; rc == MF_OK && i < s->nread; i++)
        rc = mf_prov_add_dataset(prov, s->ds[i], err);
    if (rc == MF_OK)
        rc = s->kind->to_params(P, s->res, s->ds, s->nread, s->opts, prov, err);
    /* the set's warnings go with the quantities they concern (those the
     * set wrote; a warning about one it could not write stays in the
     * reports) */
    if (rc == MF_OK) {
        mf_warnings w = {0};
        mf_fitset_warnings(s, &w);
        for (size_t i = 0; rc == MF_OK && i < w.n; i++)
            if (w.w[i].quantity[0] && mf_params_has(P, w.w[i].quantity))
                rc = mf_params_add_warning(P, w.w[i].quantity, w.w[i].severity,
                                           w.w[i].message, err);
        mf_warnings_free(&w);
    }
    mf_prov_free(prov);
    MF_GUARD_END;
    /* a quantity the files cannot give names the files it came from */
    if (rc != MF_OK && rc != MF_ENOMEM && err) {
        char where[1200];
        snprintf(where, sizeof where, "%s%s", mf_dataset_path(s->ds[0]),
                 s->nread > 1 ? " and the set's other files" : "");
        mf_error_at(err, where);
    }
    return rc;
}

void mf_fitset_warnings(const mf_fitset *s, mf_warnings *out)
{
    if (s->kind->warnings && !s->bad && s->nread)
        s->kind->warnings(s->res, s->ds, s->nread, s->opts, out);
    if (!s->bad)
        mf_warnings_append(out, &s->plausibility);
}

/* Each file's warnings, prefixed with its path (the per-file kinds). */
void mf_fitset_file_warnings(mf_warnings *out, mf_dataset *ds, const mf_warnings *w)
{
    for (size_t i = 0; i < w->n; i++)
        mf_warn(out, w->w[i].severity, w->w[i].quantity, "%s: %s", mf_dataset_path(ds),
                w->w[i].message);
    if (w->nomem)
        out->nomem = 1;
}

void mf_fitset_free(mf_fitset *s)
{
    if (!s)
        return;
    for (size_t i = 0; s->file && i < s->n; i++) {
        if (s->file[i].res)
            s->kind->free(s->file[i].res);
        mf_dataset_free(s->file[i].ds);
    }
    mf_warnings_free(&s->plausibility);
    free(s->file);
    free(s->ds);
    free(s->res);
    free(s);
}

json_t *mf_kind_files_json(void *const *res, mf_dataset *const *ds, size_t n,
                           json_t *(*one)(const void *res))
{
    json_t *doc = n == 1 ? one(res[0]) : json_object();
    json_t *files = json_array();
    if (!doc || !files) {
        json_decref(doc);
        json_decref(files);
        return NULL;
    }
    for (size_t i = 0; i < n; i++) {
        json_t *f = one(res[i]);
        json_object_set_new(f, "file", json_string(mf_dataset_path(ds[i])));
        json_array_append_new(files, f);
    }
    json_object_set_new(doc, "files", files);
    return doc;
}

void mf_kind_means(void *const *res, size_t n, size_t nq,
                   void (*get)(const void *res, double *v, double *se), double *m,
                   double *sem)
{
    mf_kind_means_parts(res, n, nq, get, m, sem, NULL, NULL);
}

int mf_kind_uncertainty_details(mf_params *P, const char *name, size_t n, double internal,
                                double external, const char *extra, mf_error *err)
{
    if (n < 2 && !extra)
        return MF_OK;
    char d[640], a[40], b[40];
    snprintf(a, sizeof a, isfinite(internal) ? "%.10g" : "null", internal);
    snprintf(b, sizeof b, isfinite(external) ? "%.10g" : "null", external);
    if (n < 2)
        snprintf(d, sizeof d, "{%s}", extra);
    else
        snprintf(d, sizeof d,
                 "{\"files\": %zu, \"fit_stderr\": %s, \"scatter_stderr\": %s, \"stderr_is\": "
                 "\"the larger of the two (GUM Type A)\"%s%s}",
                 n, a, b, extra ? ", " : "", extra ? extra : "");
    return mf_params_set_details(P, name, d, err);
}

void mf_kind_means_parts(void *const *res, size_t n, size_t nq,
                         void (*get)(const void *res, double *v, double *se), double *m,
                         double *sem, double *internal, double *external)
{
    double *x = malloc((n ? n : 1) * nq * sizeof *x), *s = malloc((n ? n : 1) * nq * sizeof *s);
    for (size_t q = 0; q < nq; q++)
        m[q] = sem[q] = NAN;
    if (x && s) {
        /* x[q*n + i]: quantity q of result i */
        double *v = malloc(nq * sizeof *v), *e = malloc(nq * sizeof *e);
        for (size_t i = 0; v && e && i < n; i++) {
            get(res[i], v, e);
            for (size_t q = 0; q < nq; q++) {
                x[q * n + i] = v[q];
                s[q * n + i] = e[q];
            }
        }
        if (v && e)
            for (size_t q = 0; q < nq; q++)
                mf_weighted_mean_parts(x + q * n, s + q * n, n, &m[q], &sem[q],
                                       internal ? &internal[q] : NULL,
                                       external ? &external[q] : NULL);
        free(v);
        free(e);
    }
    free(x);
    free(s);
}

int mf_fitkind_opts_set(const mf_fitkind *k, void *opts, const char *name, const char *value,
                        mf_error *err)
{
    if (!k->set)
        return mf_opt_unknown(k->name, name, "", err);
    return k->set(opts, name, value, err);
}

int mf_fitkind_opts_params(const mf_fitkind *k, void *opts, const mf_params *P,
                           mf_error *err)
{
    return k->from_params && P ? k->from_params(opts, P, err) : MF_OK;
}

static void write_report(FILE *fp, const void *s) { mf_fitset_report(s, fp); }

char *mf_fitset_report_text(const mf_fitset *s) { return mf_memtext(write_report, s); }

json_t *mf_fitset_figure(const mf_fitset *s, size_t i)
{
    if (!s->kind->figure || i >= s->nread || !s->res[i])
        return NULL;
    return s->kind->figure(s->res, s->ds, s->nread, i, s->opts);
}

json_t *mf_fitset_status_json(const mf_fitset *s)
{
    json_t *files = json_array();
    for (size_t k = 0; files && k < s->n; k++) {
        const mf_fitset_file *f = &s->file[k];
        json_array_append_new(files, json_pack("{s:s, s:b, s:b, s:s}", "path", f->path, "ok",
                                               f->ok, "skipped", f->skipped, "message",
                                               f->msg));
    }
    return json_pack("{s:b, s:s, s:o}", "ok", !s->bad && !s->skipped, "message", s->msg,
                     "files", files);
}

json_t *mf_fitset_warnings_json(const mf_fitset *s)
{
    mf_warnings w = {0};
    mf_fitset_warnings(s, &w);
    json_t *doc = mf_report_warnings_json(&w);
    mf_warnings_free(&w);
    return doc;
}
