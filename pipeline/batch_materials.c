/* A folder of several materials: one batch run per material, never pooled
 * (include/matfit/batch.h, mf_batch_run_materials).  A CPLA and a PETG
 * filament in one folder are two batches with two parameter files; pooling
 * them would fit one modulus to two materials and shrink its uncertainty. */
#include <assert.h>
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "matfit/batch.h"

/* A folder name from a material: one path component, never "." or "..",
 * never hidden, no control characters (a name written by the lab). */
static char *safe_name(const char *m)
{
    char *s = strdup(m);
    if (!s)
        return NULL;
    for (char *p = s; *p; p++)
        if (*p == '/' || *p == ' ' || (unsigned char)*p < 0x20 || *p == 0x7f)
            *p = '_';
    if (s[0] == '.')
        s[0] = '_';
    return s;
}

void mf_batch_runs_free(mf_batch_runs *r)
{
    if (!r)
        return;
    for (size_t i = 0; i < r->n; i++) {
        mf_batch_result_free(r->run[i].result);
        free(r->run[i].material);
        free(r->run[i].out);
    }
    free(r->run);
    free(r);
}

/* Run k of r: material m into folder dir (both copied). */
static int run_into(mf_batch_material_run *run, const mf_batch_files *files,
                    const mf_batch_options *opts, const char *m, const char *dir,
                    const char *only, const char *dflt)
{
    run->material = strdup(m);
    run->out = strdup(dir);
    if (!run->material || !run->out)
        return MF_ENOMEM;
    mf_batch_options o = *opts;
    o.out = run->out;
    o.only = only;
    o.dflt = dflt;
    o.material = only ? only : (opts->material ? opts->material : run->material);
    mf_error e = {0};
    run->rc = mf_batch_run(files, &o, &run->result, &e);
    if (!run->result)
        snprintf(run->msg, sizeof run->msg, "%s", e.msg[0] ? e.msg : mf_strstatus(run->rc));
    return run->rc == MF_ENOMEM && !run->result ? MF_ENOMEM : MF_OK;
}

int mf_batch_run_materials(const mf_batch_files *files, const mf_batch_options *opts,
                           mf_batch_runs **out, mf_error *err)
{
    assert(files && opts && opts->out && out);
    *out = NULL;
    const char *dflt = opts->material  ? opts->material
                       : opts->dflt    ? opts->dflt
                                       : MF_BATCH_DEFAULT_MATERIAL;
    size_t nm = mf_batch_materials(files, dflt, NULL, 0);
    const char **mats = malloc((nm ? nm : 1) * sizeof *mats);
    mf_batch_runs *r = calloc(1, sizeof *r);
    if (!mats || !r) {
        free(mats);
        free(r);
        return mf_fail(err, MF_ENOMEM, "batch: out of memory");
    }
    mf_batch_materials(files, dflt, mats, nm);
    int rc = MF_OK;
    if (opts->only) {
        int any = 0;
        for (size_t i = 0; i < nm; i++)
            any |= strcmp(mats[i], opts->only) == 0;
        if (!any) {
            rc = mf_fail(err, MF_EINPUT, "no raw files of material '%s' (the folder's: %s%s%s)",
                         opts->only, nm ? mats[0] : "none", nm > 1 ? ", " : "",
                         nm > 1 ? mats[1] : "");
            goto done;
        }
    }
    size_t nrun = opts->only || nm <= 1 ? 1 : nm;
    r->run = calloc(nrun, sizeof *r->run);
    if (!r->run) {
        rc = mf_fail(err, MF_ENOMEM, "batch: out of memory");
        goto done;
    }
    r->n = nrun;
    if (nrun == 1) {
        const char *m = opts->only ? opts->only : nm ? mats[0] : dflt;
        if (run_into(&r->run[0], files, opts, m, opts->out, opts->only, dflt) != MF_OK) {
            rc = mf_fail(err, MF_ENOMEM, "batch: out of memory");
            goto done;
        }
    } else {
        for (size_t k = 0; k < nm; k++) {
            char *safe = safe_name(mats[k]);
            size_t len = safe ? strlen(opts->out) + strlen(safe) + 2 : 0;
            char *dir = safe ? malloc(len) : NULL;
            if (!dir) {
                free(safe);
                rc = mf_fail(err, MF_ENOMEM, "batch: out of memory");
                goto done;
            }
            snprintf(dir, len, "%s/%s", opts->out, safe);
            free(safe);
            mf_batch_material_run *run = &r->run[k];
            if (mkdir(dir, 0755) != 0 && errno != EEXIST) {
                run->material = strdup(mats[k]);
                run->out = dir;
                run->rc = MF_EIO;
                snprintf(run->msg, sizeof run->msg, "%s: cannot create: %s", dir,
                         strerror(errno));
                if (!run->material) {
                    rc = mf_fail(err, MF_ENOMEM, "batch: out of memory");
                    goto done;
                }
                continue;
            }
            int st = run_into(run, files, opts, mats[k], dir, mats[k], dflt);
            free(dir);
            if (st != MF_OK) {
                rc = mf_fail(err, MF_ENOMEM, "batch: out of memory");
                goto done;
            }
        }
    }
    for (size_t k = 0; k < r->n && rc == MF_OK; k++)
        if (r->run[k].rc != MF_OK) {
            rc = r->run[k].rc;
            mf_fail(err, rc, "%s: %s", r->run[k].material,
                    r->run[k].msg[0]                                 ? r->run[k].msg
                    : r->run[k].result && r->run[k].result->msg[0] ? r->run[k].result->msg
                                                                     : "some fits failed");
        }
done:
    free(mats);
    if (rc == MF_ENOMEM || (rc == MF_EINPUT && !r->n)) {
        mf_batch_runs_free(r);
        return rc;
    }
    *out = r;
    return rc;
}

size_t mf_batch_runs_count(const mf_batch_runs *r) { return r ? r->n : 0; }

/* Whether run i exists. */
#define RUN(r, i) ((r) && (i) < (r)->n)

const char *mf_batch_runs_material(const mf_batch_runs *r, size_t i)
{
    return RUN(r, i) ? r->run[i].material : NULL;
}

const char *mf_batch_runs_out(const mf_batch_runs *r, size_t i)
{
    return RUN(r, i) ? r->run[i].out : NULL;
}

const mf_batch_result *mf_batch_runs_result(const mf_batch_runs *r, size_t i)
{
    return RUN(r, i) ? r->run[i].result : NULL;
}

int mf_batch_runs_rc(const mf_batch_runs *r, size_t i)
{
    return RUN(r, i) ? r->run[i].rc : MF_EINVAL;
}

const char *mf_batch_runs_message(const mf_batch_runs *r, size_t i)
{
    return RUN(r, i) ? r->run[i].msg : NULL;
}
