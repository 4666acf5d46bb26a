/* A filament batch as a library pipeline (include/matfit/batch.h):
 * discovery, the fits in parallel threads with the one dependency kept
 * (DSC's Tg into the modulus's E(T)), the parameter file written once. */
#define _XOPEN_SOURCE 700
#include "matfit/batch.h"

#include <assert.h>
#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "matfit/atomic.h"
#include "matfit/guard.h"
#include "matfit/report_diagnose.h"

/* ---- discovery ---------------------------------------------------------- */

/* Every file of the folder is a raw file (a FORMATS.md file or an export,
 * whatever its name) except a sidecar (FILE.meta), a hidden file, and the
 * documents and outputs that sit beside data (README.md, *.json, figures). */
static int raw_candidate(const char *base)
{
    static const char *const skip[] = {".meta", ".md", ".json", ".html", ".svg",
                                       ".png", ".pdf", ".gp", ".pc", ".partial", NULL};
    if (base[0] == '.')
        return 0;
    size_t l = strlen(base);
    for (const char *const *e = skip; *e; e++) {
        size_t el = strlen(*e);
        if (l > el && strcmp(base + l - el, *e) == 0)
            return 0;
    }
    return 1;
}

struct walk {
    mf_batch_files *f;
    size_t cap, pcap;
    const mf_read_opts *ro;
    char out_real[4096], skip_real[4096]; /* "" when none */
    struct { dev_t dev; ino_t ino; } *seen; /* the folders on the path (loops) */
    size_t nseen, seencap;
    int nomem;
};

static void problem(struct walk *w, const char *fmt, const char *path, const char *why)
{
    if (w->f->nproblems == w->pcap) {
        size_t c = w->pcap ? 2 * w->pcap : 8;
        char **p = realloc(w->f->problem, c * sizeof *p);
        if (!p) {
            w->nomem = 1;
            return;
        }
        w->f->problem = p;
        w->pcap = c;
    }
    size_t l = strlen(fmt) + strlen(path) + strlen(why) + 1;
    char *m = malloc(l);
    if (!m) {
        w->nomem = 1;
        return;
    }
    snprintf(m, l, fmt, path, why);
    w->f->problem[w->f->nproblems++] = m;
}

/* Non-zero when the resolved path lies inside the folder root ("" never). */
static int inside(const char *path, const char *root)
{
    size_t l = strlen(root);
    return l && strncmp(path, root, l) == 0 && (path[l] == '/' || path[l] == '\0');
}

static void add_file(struct walk *w, const char *path)
{
    mf_error err = {0};
    mf_dataset *ds = NULL;
    /* what the file is, from its metadata and header; the fit that takes
     * it reads the rows, and leaves it out if they are bad */
    if (mf_dataset_open(path, w->ro, MF_READ_HEAD, &ds, &err) != MF_OK) {
        problem(w, "skipped: %s%s", "", err.msg);
        return;
    }
    if (w->f->n == w->cap) {
        size_t c = w->cap ? 2 * w->cap : 64;
        mf_batch_file *nf = realloc(w->f->file, c * sizeof *nf);
        if (!nf) {
            w->nomem = 1;
            mf_dataset_free(ds);
            return;
        }
        w->f->file = nf;
        w->cap = c;
    }
    mf_batch_file *b = &w->f->file[w->f->n];
    const char *m = mf_dataset_meta_string(ds, "material");
    b->path = strdup(path);
    b->material = strdup(m ? m : "");
    snprintf(b->kind, sizeof b->kind, "%s", mf_dataset_kind(ds));
    mf_dataset_free(ds);
    if (!b->path || !b->material) {
        free(b->path);
        free(b->material);
        w->nomem = 1;
        return;
    }
    w->f->n++;
}

static void walk_dir(struct walk *w, const char *dir)
{
    DIR *d = opendir(dir);
    if (!d) {
        problem(w, "skipped: %s: cannot read: %s", dir, strerror(errno));
        return;
    }
    struct dirent *e;
    while (!w->nomem && (e = readdir(d))) {
        if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
            continue;
        size_t l = strlen(dir) + strlen(e->d_name) + 2;
        char *p = malloc(l);
        if (!p) {
            w->nomem = 1;
            break;
        }
        snprintf(p, l, "%s/%s", dir, e->d_name);
        struct stat st;
        if (stat(p, &st) != 0) { /* follows symlinks */
            struct stat ls;
            if (lstat(p, &ls) == 0 && S_ISLNK(ls.st_mode))
                problem(w, "skipped: %s: %s", p, "a symbolic link to nothing");
            else
                problem(w, "skipped: %s: cannot read: %s", p, strerror(errno));
            free(p);
            continue;
        }
        char rp[4096];
        int have_rp = realpath(p, rp) != NULL;
        if (have_rp && (inside(rp, w->out_real) || inside(rp, w->skip_real))) {
            free(p); /* the outputs: this run's, and an enclosing run's */
            continue;
        }
        if (S_ISDIR(st.st_mode)) {
            if (e->d_name[0] == '.') {
                free(p);
                continue;
            }
            /* a folder already on the path is a symlink loop */
            int loop = 0;
            for (size_t i = 0; i < w->nseen; i++)
                loop |= w->seen[i].dev == st.st_dev && w->seen[i].ino == st.st_ino;
            if (!loop) {
                if (w->nseen == w->seencap) {
                    size_t c = w->seencap ? 2 * w->seencap : 16;
                    void *ns = realloc(w->seen, c * sizeof *w->seen);
                    if (!ns) {
                        w->nomem = 1;
                        free(p);
                        break;
                    }
                    w->seen = ns;
                    w->seencap = c;
                }
                w->seen[w->nseen].dev = st.st_dev;
                w->seen[w->nseen].ino = st.st_ino;
                w->nseen++;
                walk_dir(w, p);
                w->nseen--;
            }
        } else if (S_ISREG(st.st_mode) && raw_candidate(e->d_name)) {
            add_file(w, p);
        }
        free(p);
    }
    closedir(d);
}

static int cmp_file(const void *a, const void *b)
{
    return strcmp(((const mf_batch_file *)a)->path, ((const mf_batch_file *)b)->path);
}

int mf_batch_discover(const char *dir, const char *out, const char *skip_out,
                      const mf_read_opts *ro, mf_batch_files **files, mf_error *err)
{
    *files = NULL;
    struct stat st;
    if (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode))
        return mf_fail(err, MF_EIO, "%s: not a folder", dir);
    struct walk w = {.ro = ro};
    w.f = calloc(1, sizeof *w.f);
    if (!w.f)
        return mf_fail(err, MF_ENOMEM, "%s: out of memory", dir);
    if (!out || !realpath(out, w.out_real))
        w.out_real[0] = '\0';
    if (!skip_out || !realpath(skip_out, w.skip_real))
        w.skip_real[0] = '\0';
    if ((w.seen = malloc(sizeof *w.seen))) {
        w.seen[0].dev = st.st_dev;
        w.seen[0].ino = st.st_ino;
        w.nseen = w.seencap = 1;
        walk_dir(&w, dir);
    } else {
        w.nomem = 1;
    }
    free(w.seen);
    if (w.nomem) {
        mf_batch_files_free(w.f);
        return mf_fail(err, MF_ENOMEM, "%s: out of memory", dir);
    }
    /* a stable order, whatever the file system returns */
    if (w.f->n)
        qsort(w.f->file, w.f->n, sizeof *w.f->file, cmp_file);
    *files = w.f;
    return MF_OK;
}

void mf_batch_files_free(mf_batch_files *f)
{
    if (!f)
        return;
    for (size_t i = 0; i < f->n; i++) {
        free(f->file[i].path);
        free(f->file[i].material);
    }
    for (size_t i = 0; i < f->nproblems; i++)
        free(f->problem[i]);
    free(f->file);
    free(f->problem);
    free(f);
}

int mf_batch_shared_kind(const char *kind)
{
    return strcmp(kind, "uniaxial") == 0 || strcmp(kind, "bending") == 0;
}

size_t mf_batch_materials(const mf_batch_files *f, const char *dflt, const char **names,
                          size_t max)
{
    size_t nm = 0, all = 0;
    for (size_t i = 0; i < f->n; i++) {
        if (mf_batch_shared_kind(f->file[i].kind))
            continue;
        const char *m = f->file[i].material[0] ? f->file[i].material : dflt;
        /* counted once: the first file of its material (the earlier ones
         * of that material are among the files before) */
        int first = 1;
        for (size_t j = 0; j < i && first; j++)
            if (!mf_batch_shared_kind(f->file[j].kind) &&
                strcmp(f->file[j].material[0] ? f->file[j].material : dflt, m) == 0)
                first = 0;
        if (!first)
            continue;
        if (nm < max)
            names[nm++] = m;
        all++;
    }
    return all;
}

/* ---- the run ------------------------------------------------------------ */

void mf_batch_options_default(mf_batch_options *o)
{
    memset(o, 0, sizeof *o);
    o->dflt = "CPLA";
    o->filler_fraction = 0.2;
    o->reports = 1;
    o->json = 1;
    o->diagnose = 1;
}

struct run {
    const mf_batch_files *files;
    const mf_batch_options *o;
    mf_batch_result *r;
    const char **paths; /* scratch per job: [files->n] */
};

/* The files of kind test that belong to this run, into paths. */
static size_t files_of(const struct run *u, const char *test, const char **paths)
{
    size_t k = 0;
    for (size_t i = 0; i < u->files->n; i++) {
        const mf_batch_file *f = &u->files->file[i];
        if (strcmp(f->kind, test) != 0)
            continue;
        const char *m = f->material[0] ? f->material : u->o->dflt;
        if (u->o->only && strcmp(m, u->o->only) != 0 && !mf_batch_shared_kind(f->kind))
            continue;
        paths[k++] = f->path;
    }
    return k;
}

/* One job's fits (no combine for the modulus: that waits for DSC's Tg). */
static void run_job(struct run *u, mf_batch_job *j, const char **paths)
{
    size_t n = files_of(u, j->kind->test, paths);
    if (!n)
        return;
    mf_error err = {0};
    /* the modulus's E(T) needs Tg: its combine runs after the join */
    mf_fitkind k = *j->kind;
    if (j->kind == &mf_fitkind_modulus)
        k.combine = NULL;
    j->status = mf_fitset_run(&k, j->opts, paths, n, u->o->read,
                              MF_FITSET_SKIP_UNREADABLE, &j->set, &err);
    if (!j->set)
        snprintf(j->msg, sizeof j->msg, "%s", err.msg);
    else
        j->set->kind = j->kind; /* the real kind, for the reports */
}

/* The diagnosis of every Joule recording (the batch's own reading, no
 * parameter file: the recording's own calibration). */
static void run_diagnoses(struct run *u, const char **paths)
{
    size_t n = files_of(u, "joule", paths);
    mf_batch_result *r = u->r;
    if (!n || !(r->diag = calloc(n, sizeof *r->diag)))
        return; /* none, or said below (ndiag 0 with Joule files: out of memory) */
    r->ndiag = n;
    for (size_t i = 0; i < n; i++) {
        mf_batch_diagnosis *d = &r->diag[i];
        mf_error err = {0};
        d->path = paths[i];
        if (mf_dataset_open(d->path, u->o->read, 0, &d->ds, &err) != MF_OK ||
            mf_diag_joule_alloc(d->ds, NULL, 0, &d->joule, &d->m, &err) != MF_OK ||
            mf_diagnose(&d->m, &d->r, &err) != MF_OK) {
            mf_error_at(&err, d->path);
            snprintf(d->msg, sizeof d->msg, "%s", err.msg);
            d->r = NULL;
        }
    }
}

/* The job index of the diagnosis in the workers' lists (after the fits). */
enum { DIAGNOSIS = 100 };

struct worker {
    struct run *u;
    const int *mine; /* job indices, −1 ended */
    const char **paths;
};

static void *work(void *arg)
{
    struct worker *w = arg;
    for (const int *i = w->mine; *i >= 0; i++)
        if (*i == DIAGNOSIS)
            run_diagnoses(w->u, w->paths);
        else
            run_job(w->u, &w->u->r->job[*i], w->paths);
    return NULL;
}

/* A JSON document (taken) to path, atomically; MF_OK or the error. */
static int write_json(const char *path, json_t *doc, mf_error *err)
{
    mf_atomic a;
    int rc = doc ? mf_atomic_open(&a, path, err)
                 : mf_fail(err, MF_ENOMEM, "%s: out of memory", path);
    if (rc == MF_OK) {
        if (json_dumpf(doc, a.fp, JSON_INDENT(2) | JSON_REAL_PRECISION(17)) != 0 ||
            fputc('\n', a.fp) == EOF) {
            mf_atomic_abort(&a);
            rc = mf_fail(err, MF_EIO, "%s: cannot write", path);
        } else {
            rc = mf_atomic_commit(&a, err);
        }
    }
    json_decref(doc);
    return rc;
}

/* OUT/<kind>.txt and .json of one job; MF_OK or MF_EIO with j->msg. */
static int write_reports(const struct run *u, mf_batch_job *j)
{
    char path[4300];
    mf_error err = {0};
    if (u->o->reports) {
        snprintf(path, sizeof path, "%s/%s.txt", u->o->out, j->kind->name);
        mf_atomic a;
        if (mf_atomic_open(&a, path, &err) != MF_OK) {
            snprintf(j->msg, sizeof j->msg, "%s", err.msg);
            return MF_EIO;
        }
        mf_fitset_report(j->set, a.fp);
        if (mf_atomic_commit(&a, &err) != MF_OK) {
            snprintf(j->msg, sizeof j->msg, "%s", err.msg);
            return MF_EIO;
        }
    }
    if (u->o->json) {
        snprintf(path, sizeof path, "%s/%s.json", u->o->out, j->kind->name);
        int rc = write_json(path, mf_fitset_json(j->set), &err);
        if (rc != MF_OK) {
            snprintf(j->msg, sizeof j->msg, "%s", err.msg);
            return rc;
        }
    }
    return MF_OK;
}

/* OUT/diagnose.txt (each recording's) and OUT/diagnose.json (one
 * recording: its document; several: the array), as `matfit diagnose`
 * writes them; MF_OK or the error in msg. */
static int write_diagnoses(const struct run *u, char *msg, size_t nmsg)
{
    const mf_batch_result *r = u->r;
    char path[4300];
    mf_error err = {0};
    int rc = MF_OK;
    if (u->o->reports) {
        snprintf(path, sizeof path, "%s/diagnose.txt", u->o->out);
        mf_atomic a;
        if ((rc = mf_atomic_open(&a, path, &err)) == MF_OK) {
            for (size_t i = 0; i < r->ndiag; i++) {
                if (!r->diag[i].r)
                    continue; /* said by the caller (diag[i].msg) */
                fprintf(a.fp, "== %s\n", r->diag[i].path);
                mf_report_diagnose(a.fp, &r->diag[i].m, r->diag[i].r);
            }
            rc = mf_atomic_commit(&a, &err);
        }
    }
    if (rc == MF_OK && u->o->json) {
        snprintf(path, sizeof path, "%s/diagnose.json", u->o->out);
        json_t *all = json_array();
        for (size_t i = 0; all && i < r->ndiag; i++) {
            if (!r->diag[i].r)
                continue;
            json_t *doc = mf_report_diagnose_json(&r->diag[i].m, r->diag[i].r);
            json_object_set_new(doc, "file", json_string(r->diag[i].path));
            json_array_append_new(all, doc);
        }
        json_t *doc = json_array_size(all) == 1 ? json_incref(json_array_get(all, 0))
                                                : json_incref(all);
        json_decref(all);
        rc = write_json(path, doc, &err);
    }
    if (rc != MF_OK)
        snprintf(msg, nmsg, "%s", err.msg);
    return rc;
}

static mf_batch_job *job_of(mf_batch_result *r, const mf_fitkind *k)
{
    for (size_t i = 0; i < r->njobs; i++)
        if (r->job[i].kind == k)
            return &r->job[i];
    return NULL;
}

int mf_batch_run(const mf_batch_files *files, const mf_batch_options *o,
                 mf_batch_result **out, mf_error *err)
{
    *out = NULL;
    mf_batch_result *r = calloc(1, sizeof *r);
    size_t nk = 0;
    while (mf_fitkinds[nk])
        nk++;
    const char **paths = malloc(2 * (files->n ? files->n : 1) * sizeof *paths);
    if (r)
        r->job = calloc(nk, sizeof *r->job);
    if (!r || !r->job || !paths) {
        free(paths);
        mf_batch_result_free(r);
        return mf_fail(err, MF_ENOMEM, "batch: out of memory");
    }
    r->njobs = nk;
    for (size_t i = 0; i < nk; i++) {
        r->job[i].kind = mf_fitkinds[i];
        if (!(r->job[i].opts = mf_fitkind_opts_alloc(mf_fitkinds[i]))) {
            free(paths);
            mf_batch_result_free(r);
            return mf_fail(err, MF_ENOMEM, "batch: out of memory");
        }
    }
    ((mf_dsc_options *)job_of(r, &mf_fitkind_dsc)->opts)->filler_fraction = o->filler_fraction;
    /* Outermost bracket of GSL's handler: the threads' own brackets then
     * only save and restore "off" (matfit/guard.h). */
    MF_GUARD_BEGIN;
    struct run u = {files, o, r, paths};
    /* Two workers, each a fixed list: DSC, TMA, Ogden on one (DSC first,
     * so its Tg is ready early); the specimens, Joule, resistivity on the
     * other.  One worker: all of them in turn. */
    /* the diagnosis (the longest job after the specimens) beside them */
    static const int w0[] = {0, 3, 5, DIAGNOSIS, -1}, w1[] = {1, 2, 4, -1},
                     all[] = {0, 1, 2, 3, 4, 5, DIAGNOSIS, -1},
                     w0_fits[] = {0, 3, 5, -1}, all_fits[] = {0, 1, 2, 3, 4, 5, -1};
    /* the lists name mf_fitkinds' order */
    assert(nk == 6 && mf_fitkinds[0] == &mf_fitkind_dsc && mf_fitkinds[1] == &mf_fitkind_modulus &&
           mf_fitkinds[2] == &mf_fitkind_joule && mf_fitkinds[3] == &mf_fitkind_tma &&
           mf_fitkinds[4] == &mf_fitkind_resistivity && mf_fitkinds[5] == &mf_fitkind_ogden);
    int threads = o->threads == 1 ? 1 : 2;
    pthread_t th;
    const int *one = o->diagnose ? all : all_fits, *first = o->diagnose ? w0 : w0_fits;
    struct worker wa = {&u, threads == 2 ? first : one, paths},
                  wb = {&u, w1, paths + (files->n ? files->n : 1)};
    int started = threads == 2 && pthread_create(&th, NULL, work, &wb) == 0;
    if (threads == 2 && !started)
        wa.mine = one; /* no second thread: every job here */
    work(&wa);
    if (started)
        pthread_join(th, NULL);
    /* the one dependency: the modulus's E(T) with DSC's Tg (the weighted
     * mean the parameter file gets) */
    mf_batch_job *jd = job_of(r, &mf_fitkind_dsc), *jm = job_of(r, &mf_fitkind_modulus);
    mf_params *P = mf_params_alloc(o->material ? o->material : o->dflt,
                                   o->batch ? o->batch : "");
    if (!P) {
        MF_GUARD_END;
        free(paths);
        mf_batch_result_free(r);
        return mf_fail(err, MF_ENOMEM, "batch: out of memory");
    }
    if (jm->set && !jm->set->bad) {
        mf_modulus_kind_opts *mo = jm->opts;
        if (jd->set && !jd->set->bad) {
            mf_params *T = mf_params_alloc("", "");
            mf_quantity q;
            mf_error e = {0};
            if (T && mf_fitset_to_params(jd->set, T, &e) == MF_OK &&
                mf_params_get(T, "tg_dsc", &q, NULL) == MF_OK)
                mo->tg_C = q.value;
            mf_params_free(T);
        }
        mf_error e = {0};
        if (mf_fitkind_modulus.combine(jm->set->res, jm->set->ds, jm->set->nread, mo, &e) !=
            MF_OK) {
            snprintf(jm->set->msg, sizeof jm->set->msg, "%s", e.msg);
            jm->set->bad = 1;
            jm->status = MF_EINPUT;
        }
    }
    /* the diagnoses: each said where it failed, then their reports */
    if (o->diagnose) {
        size_t njoule = files_of(&u, "joule", paths);
        if (njoule && !r->ndiag) {
            snprintf(r->msg, sizeof r->msg, "batch: the diagnosis: out of memory");
            r->bad = 1;
        }
        for (size_t i = 0; i < r->ndiag; i++)
            if (!r->diag[i].r)
                r->bad = 1;
        if (r->ndiag && (o->reports || o->json) &&
            write_diagnoses(&u, r->msg, sizeof r->msg) != MF_OK)
            r->bad = 1;
    }
    /* reports, then the quantities in the fixed order */
    int nq = 0;
    for (size_t i = 0; i < nk; i++) {
        mf_batch_job *j = &r->job[i];
        if (!j->set)
            continue;
        if (j->set->bad || j->set->skipped)
            r->bad = 1;
        if (j->set->bad)
            continue;
        if (write_reports(&u, j) != MF_OK) {
            j->status = MF_EIO;
            r->bad = 1;
            continue;
        }
        mf_error e = {0};
        if (mf_fitset_to_params(j->set, P, &e) != MF_OK) {
            snprintf(j->msg, sizeof j->msg, "%s", e.msg);
            j->status = MF_EINPUT;
            r->bad = 1;
            continue;
        }
        nq++;
    }
    MF_GUARD_END;
    free(paths);
    /* the parameter file, whole, in one rename; none written is said (and
     * an older one does not stand for this run) */
    char final[4200];
    snprintf(final, sizeof final, "%s/params.json", o->out);
    if (nq) {
        mf_error e = {0};
        if (mf_params_write(P, final, &e) != MF_OK) {
            snprintf(r->msg, sizeof r->msg, "%s", e.msg);
            r->bad = 1;
            mf_params_free(P);
        } else {
            r->params = P;
            snprintf(r->params_path, sizeof r->params_path, "%s", final);
        }
    } else {
        unlink(final);
        snprintf(r->msg, sizeof r->msg,
                 "batch: no quantity could be fitted: no parameter file written");
        r->bad = 1;
        mf_params_free(P);
    }
    *out = r;
    return r->bad ? MF_EINPUT : MF_OK;
}

void mf_batch_warnings(const mf_batch_result *r, mf_warnings *out)
{
    for (size_t i = 0; i < r->njobs; i++)
        if (r->job[i].set)
            mf_fitset_warnings(r->job[i].set, out);
    for (size_t i = 0; i < r->ndiag; i++) {
        const mf_batch_diagnosis *d = &r->diag[i];
        if (d->r && strcmp(d->r->verdict, "unexplained") == 0)
            mf_warn(out, MF_SEV_WARNING, "", "%s: the diagnosis finds a mismatch no "
                    "mechanism of its registry explains (diagnose.txt)", d->path);
    }
}

void mf_batch_result_free(mf_batch_result *r)
{
    if (!r)
        return;
    for (size_t i = 0; r->job && i < r->njobs; i++) {
        mf_fitset_free(r->job[i].set);
        mf_fitkind_opts_free(r->job[i].kind, r->job[i].opts);
    }
    free(r->job);
    for (size_t i = 0; i < r->ndiag; i++) {
        mf_diag_result_free(r->diag[i].r);
        mf_diag_joule_free(r->diag[i].joule);
        mf_dataset_free(r->diag[i].ds);
    }
    free(r->diag);
    mf_params_free(r->params);
    free(r);
}
