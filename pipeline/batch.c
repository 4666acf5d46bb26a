/* A filament batch as a library pipeline (include/matfit/batch.h):
 * discovery, the fits in parallel threads with the one dependency kept
 * (DSC's Tg into the modulus's E(T)), the parameter file written once. */
#define _XOPEN_SOURCE 700
#include "matfit/batch.h"

#include "matfit/archive.h"
#include "matfit/diagnosis.h"
#include "matfit/dsc.h"
#include "matfit/stats.h"
#include "matfit/consistency.h"
#include "matfit/sha256.h"
#include "matfit/calibrate.h"

#include <assert.h>
#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include "matfit/atomic.h"
#include "matfit/guard.h"
#include "matfit/json.h"
#include "matfit/constants.h"
#include "matfit/predict.h"
#include "matfit/report_actuator.h"
#include "matfit/report_diagnose.h"
#include "matfit/resistivity.h"
#include "matfit/tma.h"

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
    char root_real[4096];                 /* the batch folder, resolved */
    unsigned flags;                       /* MF_BATCH_FOLLOW_LINKS */
    size_t ncap;                          /* of f->note */
    struct { dev_t dev; ino_t ino; } *seen; /* the folders on the path (loops) */
    size_t nseen, seencap;
    int nomem;
};

/* Appends fmt with its two strings to a list of messages (*list, n, cap;
 * grown by doubling: no cap); out of memory is remembered in w. */
static void push_msg(struct walk *w, char ***list, size_t *n, size_t *cap, const char *fmt,
                     const char *a, const char *b)
{
    if (*n == *cap) {
        size_t c = *cap ? 2 * *cap : 8;
        char **p = realloc(*list, c * sizeof *p);
        if (!p) {
            w->nomem = 1;
            return;
        }
        *list = p;
        *cap = c;
    }
    size_t l = strlen(fmt) + strlen(a) + strlen(b) + 1;
    char *m = malloc(l);
    if (!m) {
        w->nomem = 1;
        return;
    }
    snprintf(m, l, fmt, a, b);
    (*list)[(*n)++] = m;
}

/* A file or folder left out (the exit status says so). */
static void problem(struct walk *w, const char *fmt, const char *path, const char *why)
{
    push_msg(w, &w->f->problem, &w->f->nproblems, &w->pcap, fmt, path, why);
}

/* What discovery decided that the user should know. */
static void note(struct walk *w, const char *fmt, const char *a, const char *b)
{
    push_msg(w, &w->f->note, &w->f->nnotes, &w->ncap, fmt, a, b);
}

/* Non-zero when the resolved path lies inside the folder root ("" never). */
static int inside(const char *path, const char *root)
{
    size_t l = strlen(root);
    return l && strncmp(path, root, l) == 0 && (path[l] == '/' || path[l] == '\0');
}

/* A candidate raw file, by path; what it is comes later (classify). */
static void add_file(struct walk *w, const char *path, const struct stat *st)
{
    if (w->f->n == w->cap) {
        size_t c = w->cap ? 2 * w->cap : 64;
        mf_batch_file *nf = realloc(w->f->file, c * sizeof *nf);
        if (!nf) {
            w->nomem = 1;
            return;
        }
        w->f->file = nf;
        w->cap = c;
    }
    mf_batch_file *b = &w->f->file[w->f->n];
    memset(b, 0, sizeof *b);
    if (!(b->path = strdup(path))) {
        w->nomem = 1;
        return;
    }
    b->dev = (unsigned long long)st->st_dev;
    b->ino = (unsigned long long)st->st_ino;
    b->size = (unsigned long long)st->st_size;
    struct stat ls;
    b->link = lstat(path, &ls) == 0 && S_ISLNK(ls.st_mode);
    w->f->n++;
}

/* Orders candidates by what they are (size, device, inode), then path. */
static int cmp_identity(const void *pa, const void *pb)
{
    const mf_batch_file *a = pa, *b = pb;
    if (a->size != b->size)
        return a->size < b->size ? -1 : 1;
    if (a->dev != b->dev)
        return a->dev < b->dev ? -1 : 1;
    if (a->ino != b->ino)
        return a->ino < b->ino ? -1 : 1;
    if (a->link != b->link)
        return a->link - b->link; /* the file's own name before a link's */
    return strcmp(a->path, b->path);
}

/* Counts each raw file once: a second name of one file (a hard or
 * symbolic link) and a second file of the same bytes are dropped, the
 * first path kept (a file's own name before a link's, then in byte order)
 * and the rest said.  Only files that
 * share a size are hashed, so a batch of distinct files reads nothing
 * here.  Pooling one recording twice would shrink every uncertainty. */
static void dedup(struct walk *w)
{
    mf_batch_files *f = w->f;
    if (f->n < 2)
        return;
    qsort(f->file, f->n, sizeof *f->file, cmp_identity);
    char (*hex)[65] = calloc(f->n, sizeof *hex);
    if (!hex) {
        w->nomem = 1;
        return;
    }
    size_t k = 0;
    for (size_t i = 0; i < f->n; i++) {
        mf_batch_file *b = &f->file[i];
        long dup = -1;
        /* earlier kept files of the same size: the same inode, or the
         * same content */
        for (size_t j = k; j-- > 0 && f->file[j].size == b->size && dup < 0;) {
            if (f->file[j].dev == b->dev && f->file[j].ino == b->ino) {
                dup = (long)j;
                break;
            }
            mf_error e = {0};
            if (!hex[j][0] && mf_sha256_file(f->file[j].path, hex[j], &e) != MF_OK)
                continue; /* unreadable: the fit that reads it says so */
            if (!hex[i][0] && mf_sha256_file(b->path, hex[i], &e) != MF_OK)
                break;
            if (strcmp(hex[i], hex[j]) == 0)
                dup = (long)j;
        }
        if (dup < 0) {
            memcpy(hex[k], hex[i], sizeof hex[k]);
            f->file[k++] = *b;
            continue;
        }
        const mf_batch_file *keep = &f->file[dup];
        note(w, keep->ino == b->ino && keep->dev == b->dev
                    ? "%s: counted once: it is %s through another name"
                    : "%s: counted once: the same content (SHA-256) as %s",
             b->path, keep->path);
        free(b->path);
        free(b->material);
    }
    f->n = k;
    free(hex);
}

/* What each file is, from its metadata and header (the fit that takes it
 * reads the rows, and leaves it out if they are bad): files k, k+step, ...
 * of the list; a file that cannot be read keeps its message in why[i]. */
struct classify {
    mf_batch_file *file;
    size_t n, k, step;
    const mf_read_opts *ro;
    char **why;
};

/* why[i] for a file whose classification ran out of memory (not freed). */
static char oom_mark[] = "out of memory";

static void *classify(void *arg)
{
    struct classify *c = arg;
    MF_GUARD_BEGIN;
    for (size_t i = c->k; i < c->n; i += c->step) {
        mf_error err = {0};
        mf_dataset *ds = NULL;
        mf_batch_file *b = &c->file[i];
        if (mf_dataset_open(b->path, c->ro, MF_READ_HEAD, &ds, &err) != MF_OK) {
            c->why[i] = strdup(err.msg[0] ? err.msg : "cannot be read");
            if (!c->why[i])
                c->why[i] = oom_mark;
            continue;
        }
        const char *m = mf_dataset_meta_string(ds, "material");
        b->material = strdup(m ? m : "");
        snprintf(b->kind, sizeof b->kind, "%s", mf_dataset_kind(ds));
        mf_dataset_free(ds);
        if (!b->material)
            c->why[i] = oom_mark;
    }
    MF_GUARD_END;
    return NULL;
}

/* Classifies every candidate in two threads, then keeps the readable ones
 * (in order) and says the others; 0, or −1 when out of memory. */
static int classify_all(struct walk *w)
{
    mf_batch_files *f = w->f;
    char **why = calloc(f->n ? f->n : 1, sizeof *why);
    if (!why)
        return -1;
    struct classify a = {f->file, f->n, 0, 2, w->ro, why}, b = a;
    b.k = 1;
    pthread_t th;
    MF_GUARD_BEGIN; /* the outer bracket around the threads' (guard.h) */
    int started = f->n > 1 && pthread_create(&th, NULL, classify, &b) == 0;
    if (!started)
        a.step = 1;
    classify(&a);
    if (started)
        pthread_join(th, NULL);
    MF_GUARD_END;
    int nomem = 0;
    size_t k = 0;
    for (size_t i = 0; i < f->n; i++) {
        if (!why[i]) {
            f->file[k++] = f->file[i];
            continue;
        }
        if (why[i] == oom_mark) {
            nomem = 1;
        } else {
            problem(w, "skipped: %s%s", "", why[i]);
            free(why[i]);
        }
        free(f->file[i].path);
        free(f->file[i].material);
    }
    f->n = k;
    free(why);
    return nomem || w->nomem ? -1 : 0;
}

/* Inputs:  dir a folder under the batch's
 * Outputs: w's files, problems and notes; w->nomem on an allocation failure
 * Returns: nothing. */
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
        /* "dir/" given: one slash between, never "dir//name" */
        size_t dl = strlen(dir);
        snprintf(p, l, "%s%s%s", dir, dl && dir[dl - 1] == '/' ? "" : "/", e->d_name);
        struct stat st, lst;
        /* a link that leaves the batch folder: not the batch's, unless
         * asked (a link to /dev/zero, to another lab's share) */
        char lrp[4096];
        if (!(w->flags & MF_BATCH_FOLLOW_LINKS) && lstat(p, &lst) == 0 &&
            S_ISLNK(lst.st_mode) && realpath(p, lrp) && !inside(lrp, w->root_real)) {
            problem(w, "skipped: %s: a symbolic link leaving the batch folder (to %s; "
                       "--follow-links follows it)", p, lrp);
            free(p);
            continue;
        }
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
            add_file(w, p, &st);
        } else if (!S_ISREG(st.st_mode) && e->d_name[0] != '.') {
            problem(w, "skipped: %s: %s", p,
                    S_ISFIFO(st.st_mode)  ? "a FIFO, not a regular file"
                    : S_ISSOCK(st.st_mode) ? "a socket, not a regular file"
                                           : "a device, not a regular file");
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
                      const mf_read_opts *ro, unsigned flags, mf_batch_files **files,
                      mf_error *err)
{
    *files = NULL;
    struct stat st;
    if (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode))
        return mf_fail(err, MF_EIO, "%s: not a folder", dir);
    struct walk w = {.ro = ro, .flags = flags};
    if (!realpath(dir, w.root_real))
        return mf_fail(err, MF_EIO, "%s: cannot resolve: %s", dir, strerror(errno));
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
    if (!w.nomem)
        dedup(&w);
    if (w.nomem || classify_all(&w) != 0) {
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
    for (size_t i = 0; i < f->nnotes; i++)
        free(f->note[i]);
    free(f->file);
    free(f->problem);
    free(f->note);
    free(f);
}

int mf_batch_shared_kind(const char *kind)
{
    return strcmp(kind, "uniaxial") == 0 || strcmp(kind, "bending") == 0 ||
           strcmp(kind, "actuator_heating") == 0;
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
    o->dflt = MF_BATCH_DEFAULT_MATERIAL;
    o->filler_fraction = NAN; /* the files' own, else unfilled (fit/dsc.c) */
    o->reports = 1;
    o->json = 1;
    o->diagnose = 1;
    o->actuator = 1;
    o->intervals = 1;
}

struct run {
    const mf_batch_files *files;
    const mf_batch_options *o;
    mf_batch_result *r;
    const char **paths; /* scratch per job: [files->n] */
    /* the actuator model's inputs and each output's failure ("" when ok) */
    mf_materials mat;
    mf_actuator act;
    int act_ok;          /* the parameter file has what the model needs */
    char actmsg[4][1100];
    mf_params *P;        /* the quantities, filled by the parameter unit */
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

static mf_batch_job *job_of(mf_batch_result *r, const mf_fitkind *k)
{
    for (size_t i = 0; i < r->njobs; i++)
        if (r->job[i].kind == k)
            return &r->job[i];
    return NULL;
}

/* A JSON document (taken) to path, atomically; MF_OK or the error. */
static int write_json(const char *path, json_t *doc, mf_error *err)
{
    mf_atomic a;
    int rc = doc ? mf_atomic_open(&a, path, err)
                 : mf_fail(err, MF_ENOMEM, "%s: out of memory", path);
    if (rc == MF_OK) {
        if (json_dumpf(doc, a.fp, MF_JSON_FLAGS) != 0 ||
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

/* ---- the graph: units of work and the threads that take them ----------
 *
 * Every file of every fit is a unit (its reading and its fit); each job's
 * gather (its files in order, and the kind's combine: the Ogden fit over
 * the pooled files, the modulus's E(T)) is a unit that waits for its files
 * — the modulus's also for DSC's, whose Tg it takes; every Joule
 * recording's diagnosis is a unit.  The workers take the first ready unit
 * in the array's order, which puts the long Ogden combine early and the
 * many specimens last, so both cores stay busy to the end. */

enum { U_FILE, U_GATHER, U_DIAG, U_HEATING, U_BENDING, U_LOCK, U_COMPARE, U_PARAMS };

struct unit {
    int type;
    mf_batch_job *job; /* U_FILE, U_GATHER */
    size_t i;          /* the file (U_FILE) or the diagnosis (U_DIAG) */
    int taken;
};

struct sched {
    struct run *u;
    struct unit *unit;
    size_t n, ndone;
    size_t *left;      /* [njobs] files not yet done per job */
    int *jdone;        /* [ndiag] the Joule job's file i is fitted */
    size_t gathers;    /* gathers not yet done */
    int params_done;   /* the parameter unit has run */
    int *gathered;     /* [njobs] */
    pthread_mutex_t mu;
    pthread_cond_t cv;
};

static size_t job_index(const struct run *u, const mf_batch_job *j)
{
    return (size_t)(j - u->r->job);
}

/* Non-zero when unit x may run now (under the lock). */
static int ready(const struct sched *s, const struct unit *x)
{
    if (x->type == U_DIAG)
        return s->jdone[x->i];
    if (x->type == U_PARAMS)
        return s->gathers == 0;
    if (x->type >= U_HEATING && x->type <= U_COMPARE)
        return s->params_done;
    if (x->type != U_GATHER)
        return 1;
    size_t k = job_index(s->u, x->job);
    if (s->left[k])
        return 0;
    if (x->job->kind == &mf_fitkind_modulus) {
        const mf_batch_job *d = job_of(s->u->r, &mf_fitkind_dsc);
        if (d->set && !s->gathered[job_index(s->u, d)])
            return 0;
    }
    return 1;
}

/* The diagnosis of Joule recording i from the Joule job's reading and fit
 * of it (no parameter file: the recording's own calibration), once that
 * file's unit is done. */
static void run_diagnosis(struct run *u, size_t i)
{
    mf_batch_diagnosis *d = &u->r->diag[i];
    const mf_fitset *js = job_of(u->r, &mf_fitkind_joule)->set;
    const mf_fitset_file *f = &js->file[i];
    assert(strcmp(f->path, d->path) == 0);
    mf_error err = {0};
    d->ds = f->ds;
    if (!f->res) {
        /* the Joule job says why (a file it could not read or fit) */
        snprintf(d->msg, sizeof d->msg, "%.500s: not diagnosed: %.560s", d->path,
                 f->msg[0] ? f->msg : "the Joule fit failed");
        return;
    }
    mf_diag_options o;
    mf_diag_options_default(&o);
    o.limits = u->o->detection_limits;
    MF_GUARD_BEGIN;
    if (mf_diag_joule_from_fit(f->res, NULL, 0, &d->joule, &d->m, &err) != MF_OK ||
        mf_diagnose(&d->m, &o, &d->r, &err) != MF_OK) {
        mf_error_at(&err, d->path);
        snprintf(d->msg, sizeof d->msg, "%s", err.msg);
        d->r = NULL;
    }
    MF_GUARD_END;
}

/* A job's gather: its files in order, then its combine; the modulus's
 * E(T) with DSC's Tg (the weighted mean the parameter file gets). */
static void gather(struct run *u, mf_batch_job *j)
{
    mf_fitset_finish(j->set, MF_FITSET_SKIP_UNREADABLE |
                                 (u->o->strict ? MF_FITSET_STRICT : 0), 0);
    if (j->kind == &mf_fitkind_modulus && !j->set->bad) {
        const mf_batch_job *jd = job_of(u->r, &mf_fitkind_dsc);
        if (jd->set && !jd->set->bad) {
            mf_params *T = mf_params_alloc("", "");
            mf_quantity q;
            mf_error e = {0};
            if (T && mf_fitset_to_params(jd->set, T, &e) == MF_OK &&
                mf_params_get(T, "tg_dsc", &q, NULL) == MF_OK)
                ((mf_modulus_kind_opts *)j->opts)->tg_C = q.value;
            mf_params_free(T);
        }
    }
    mf_fitset_combine(j->set);
    j->status = j->set->bad || j->set->skipped ? MF_EINPUT : MF_OK;
    /* its reports here, in parallel with the other jobs */
    if (!j->set->bad && write_reports(u, j) != MF_OK)
        j->status = MF_EIO;
}


/* One diagnosis's text under its heading "== FILE[ note]", and its JSON
 * document with its file (NULL when out of memory): the form every
 * diagnosis file of the batch holds. */
static void diag_text(FILE *fp, const mf_batch_diagnosis *d, const char *note)
{
    fprintf(fp, "== %s%s\n", d->path, note ? note : "");
    mf_report_diagnose(fp, &d->m, d->r);
}

static json_t *diag_doc(const mf_batch_diagnosis *d)
{
    json_t *doc = mf_report_diagnose_json(&d->m, d->r);
    if (doc)
        json_object_set_new(doc, "file", json_string(d->path));
    return doc;
}

/* The bending recording rec (its reading *ds, taken over) against the
 * actuator model on the batch's new parameters (matfit/diagnose.h):
 * OUT/bending_diagnose.txt and .json, the verdict in the result. */
static int diagnose_bending(struct run *u, const char *rec, mf_dataset **ds, mf_error *err)
{
    mf_batch_diagnosis *d = &u->r->bending_diag;
    mf_diag_options o;
    mf_diag_options_default(&o);
    o.limits = u->o->detection_limits;
    d->path = rec;
    d->ds = *ds;
    *ds = NULL;
    int rc = mf_diag_bending_alloc(d->ds, u->r->params, &u->act, &d->bending, &d->m, err);
    if (rc == MF_OK)
        rc = mf_diagnose(&d->m, &o, &d->r, err);
    if (rc != MF_OK) {
        mf_error_at(err, rec);
        snprintf(d->msg, sizeof d->msg, "%s", err->msg);
        return MF_OK; /* said in the result, as a Joule recording's is */
    }
    char path[4300];
    snprintf(path, sizeof path, "%s/bending_diagnose.txt", u->o->out);
    mf_atomic at;
    if ((rc = mf_atomic_open(&at, path, err)) != MF_OK)
        return rc;
    diag_text(at.fp, d, NULL);
    if ((rc = mf_atomic_commit(&at, err)) != MF_OK)
        return rc;
    json_t *doc = diag_doc(d);
    if (!doc)
        return mf_fail(err, MF_ENOMEM, "out of memory");
    snprintf(path, sizeof path, "%s/bending_diagnose.json", u->o->out);
    return write_json(path, doc, err);
}

/* One of the actuator model's outputs (the `matfit predict` defaults:
 * 12 V for 180 s; bending at 4-24 psi with nothing, each hinge and all
 * three heated; locking at 24 psi with all three), written to OUT. */
static void run_actuator(struct run *u, int type)
{
    const mf_materials *m = &u->mat;
    const mf_actuator *a = &u->act;
    mf_bending_options bo = {0, NAN, 12, {NAN, NAN, NAN}, 0, 0, 0};
    char path[4300];
    mf_error err = {0};
    int rc = MF_OK, k = type - U_HEATING;
    MF_GUARD_BEGIN;
    if (type != U_COMPARE) {
        static const char *const what[] = {"heating", "bending", "lock"};
        mf_predict_options po;
        json_t *doc = NULL;
        snprintf(path, sizeof path, "%s/%s.json", u->o->out, what[k]);
        /* the batch's bending table has the cold actuator beside the
         * heated sets */
        if ((rc = mf_predict_options_init(&po, what[k], &err)) == MF_OK &&
            (type != U_BENDING || (rc = mf_predict_set(&po, "active", "none,1,2,3,123",
                                                       &err)) == MF_OK) &&
            (rc = mf_predict_json(m, a, &po, u->o->read, &doc, &err)) == MF_OK &&
            (!u->o->intervals ||
             (rc = mf_predict_intervals(u->r->params, m, a, &po, doc, &err)) == MF_OK))
            rc = write_json(path, doc, &err);
        else
            json_decref(doc);
        mf_predict_options_clear(&po);
    } else {
        /* the first bending recording of the run */
        const char *rec = NULL;
        for (size_t i = 0; i < u->files->n && !rec; i++)
            if (strcmp(u->files->file[i].kind, "bending") == 0)
                rec = u->files->file[i].path; /* a shared kind: every run's */
        mf_dataset *ds = NULL;
        mf_bending_comparison *c = NULL;
        snprintf(path, sizeof path, "%s/bending_compare.txt", u->o->out);
        if (rec && (rc = mf_dataset_open(rec, u->o->read, 0, &ds, &err)) == MF_OK &&
            (rc = mf_bending_compare(m, a, &bo, ds, &c, &err)) == MF_OK) {
            mf_atomic at;
            if ((rc = mf_atomic_open(&at, path, &err)) == MF_OK) {
                mf_report_comparison(at.fp, c, rec);
                rc = mf_atomic_commit(&at, &err);
            }
        }
        mf_bending_comparison_free(c);
        if (rc == MF_OK && rec && u->o->diagnose)
            rc = diagnose_bending(u, rec, &ds, &err);
        mf_dataset_free(ds);
    }
    MF_GUARD_END;
    if (rc != MF_OK)
        snprintf(u->actmsg[k], sizeof u->actmsg[k], "%s", err.msg[0] ? err.msg : "failed");
}

static void run_params(struct run *u);

static void *work(void *arg)
{
    struct sched *s = arg;
    pthread_mutex_lock(&s->mu);
    while (s->ndone < s->n) {
        struct unit *x = NULL;
        for (size_t k = 0; k < s->n && !x; k++)
            if (!s->unit[k].taken && ready(s, &s->unit[k]))
                x = &s->unit[k];
        if (!x) {
            int waiting = 0; /* anything left to take at all? */
            for (size_t k = 0; k < s->n; k++)
                waiting |= !s->unit[k].taken;
            if (!waiting)
                break; /* the rest are running elsewhere */
            pthread_cond_wait(&s->cv, &s->mu);
            continue;
        }
        x->taken = 1;
        pthread_mutex_unlock(&s->mu);
        if (x->type == U_FILE)
            mf_fitset_run_file(x->job->set, x->i, s->u->o->read);
        else if (x->type == U_GATHER)
            gather(s->u, x->job);
        else if (x->type == U_DIAG)
            run_diagnosis(s->u, x->i);
        else if (x->type == U_PARAMS)
            run_params(s->u);
        else if (s->u->act_ok)
            run_actuator(s->u, x->type);
        pthread_mutex_lock(&s->mu);
        if (x->type == U_FILE) {
            s->left[job_index(s->u, x->job)]--;
            if (x->job->kind == &mf_fitkind_joule && s->jdone)
                s->jdone[x->i] = 1;
        }
        else if (x->type == U_GATHER) {
            s->gathered[job_index(s->u, x->job)] = 1;
            s->gathers--;
        } else if (x->type == U_PARAMS)
            s->params_done = 1;
        s->ndone++;
        /* under the lock: one caller at a time; the report is one step more */
        if (s->u->o->progress)
            s->u->o->progress(s->u->o->progress_ctx, s->ndone, s->n + (s->u->o->report != 0),
                              x->type == U_FILE     ? "reading and fitting"
                              : x->type == U_GATHER ? "combining"
                              : x->type == U_DIAG   ? "diagnosing"
                              : x->type == U_PARAMS ? "parameter file"
                                                    : "actuator model");
        pthread_cond_broadcast(&s->cv);
    }
    pthread_mutex_unlock(&s->mu);
    return NULL;
}

/* Runs the schedule's units in two threads (this one and a second; one
 * when opts.threads is 1 or a thread cannot start). */
static void run_units(struct sched *s)
{
    pthread_mutex_init(&s->mu, NULL);
    pthread_cond_init(&s->cv, NULL);
    pthread_t th;
    int started = s->u->o->threads != 1 && pthread_create(&th, NULL, work, s) == 0;
    work(s);
    if (started)
        pthread_join(th, NULL);
    pthread_mutex_destroy(&s->mu);
    pthread_cond_destroy(&s->cv);
}

/* The parameter unit, once every gather is done: the sets' quantities
 * in the fixed order, the file in one rename (none written is said, and an
 * older one does not stand for this run), then what the actuator model
 * takes from it.  Runs alone: the jobs are all done.
 * Returns: nothing; what failed is in u->r. */
static void run_params(struct run *u)
{
    mf_batch_result *r = u->r;
    const mf_batch_options *o = u->o;
    mf_params *P = u->P;
    int nq = 0;
    MF_GUARD_BEGIN;
    for (size_t i = 0; i < r->njobs; i++) {
        mf_batch_job *j = &r->job[i];
        if (!j->set)
            continue;
        if (j->set->bad || j->set->skipped)
            r->bad = 1;
        if (j->set->bad)
            continue;
        if (j->status == MF_EIO) { /* a report could not be written (j->msg) */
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
    char final[4200];
    snprintf(final, sizeof final, "%s/params.json", o->out);
    u->P = NULL;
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
        /* the last good parameter file survives any run that cannot write
         * a new one; the reason is the first failure, not a guess */
        const char *why = NULL;
        for (size_t i = 0; i < r->njobs && !why; i++)
            if (r->job[i].set && r->job[i].status == MF_EIO && r->job[i].msg[0])
                why = r->job[i].msg;
        struct stat st;
        int kept = stat(final, &st) == 0;
        snprintf(r->msg, sizeof r->msg, "batch: no parameter file written: %.800s%s%.200s",
                 why ? why : "no quantity could be fitted",
                 kept ? "; the previous one is kept: " : "", kept ? final : "");
        r->bad = 1;
        mf_params_free(P);
    }
    if (!o->actuator || !r->params)
        return;
    mf_error err = {0};
    mf_actuator_default(&u->act);
    mf_actuator_from_params(r->params, &u->act, NULL, 0); /* a calibration carried over */
    if (mf_materials_from_params(r->params, &u->act, &u->mat, &err) != MF_OK) {
        /* the model needs E and resistivity: said, not a failure of the fits */
        snprintf(r->actuator_note, sizeof r->actuator_note,
                 "the actuator model was not run: %s", err.msg);
        return;
    }
    if (u->mat.assumed[0])
        snprintf(r->actuator_note, sizeof r->actuator_note,
                 "the actuator model: not in the parameter file, assumed: %s",
                 u->mat.assumed);
    u->act_ok = 1;
}

/* After the schedule: the actuator model's outcome said in the note. */
static void actuator_notes(struct run *u)
{
    mf_batch_result *r = u->r;
    if (!u->act_ok)
        return;
    r->actuator_ran = 1;
    for (int k = 0; k < 4; k++)
        if (u->actmsg[k][0]) {
            size_t l = strlen(r->actuator_note);
            snprintf(r->actuator_note + l, sizeof r->actuator_note - l, "%s%s",
                     l ? "; " : "", u->actmsg[k]);
            /* a comparison that fails is the batch's failure (a bad
             * recording); the predictions' are notes */
            if (k == 3)
                r->bad = 1;
            r->actuator_ran = 0;
        }
}

static void sched_free(struct sched *s)
{
    free(s->unit);
    free(s->left);
    free(s->gathered);
    free(s->jdone);
}

/* The units of the run, in priority order, and the sets they fill;
 * MF_ENOMEM with err set (what was made is freed with the result). */
static int plan_sets(struct run *u, struct sched *s, mf_error *err)
{
    mf_batch_result *r = u->r;
    /* the jobs in the order their units are offered */
    static const mf_fitkind *const order[] = {&mf_fitkind_ogden, &mf_fitkind_dsc,
                                              &mf_fitkind_tma, &mf_fitkind_modulus,
                                              &mf_fitkind_joule, &mf_fitkind_resistivity};
    /* files, gathers, the parameter unit, four actuator units, diagnoses */
    size_t cap = 2 * u->files->n + r->njobs + 6, n = 0;
    s->unit = calloc(cap, sizeof *s->unit);
    s->left = calloc(r->njobs, sizeof *s->left);
    s->gathered = calloc(r->njobs, sizeof *s->gathered);
    if (!s->unit || !s->left || !s->gathered)
        return mf_fail(err, MF_ENOMEM, "batch: out of memory");
    const char **jp = u->paths;
    if (u->o->diagnose) {
        size_t nd = files_of(u, "joule", jp);
        if (nd && (!(r->diag = calloc(nd, sizeof *r->diag)) ||
                   !(s->jdone = calloc(nd, sizeof *s->jdone))))
            return mf_fail(err, MF_ENOMEM, "batch: out of memory");
        r->ndiag = nd;
        for (size_t i = 0; i < nd; i++)
            r->diag[i].path = jp[i];
    }
    for (size_t o = 0; o < sizeof order / sizeof order[0]; o++) {
        mf_batch_job *j = job_of(r, order[o]);
        size_t nf = files_of(u, j->kind->test, jp);
        if (nf) {
            if (mf_fitset_alloc(j->kind, j->opts, jp, nf, &j->set, err) != MF_OK)
                return MF_ENOMEM;
            s->left[job_index(u, j)] = nf;
            for (size_t i = 0; i < nf; i++)
                s->unit[n++] = (struct unit){U_FILE, j, i, 0};
            s->unit[n++] = (struct unit){U_GATHER, j, 0, 0};
            s->gathers++;
        }
    }
    /* the parameter file once every gather is done, the actuator model on
     * it; the diagnoses last, filling the cores while the modulus's E(T),
     * the parameter file and the model run (they need none of them) */
    s->unit[n++] = (struct unit){U_PARAMS, NULL, 0, 0};
    if (u->o->actuator) {
        int have_rec = files_of(u, "bending", jp) > 0;
        for (int t = U_HEATING; t <= (have_rec ? U_COMPARE : U_LOCK); t++)
            s->unit[n++] = (struct unit){t, NULL, 0, 0};
    }
    for (size_t d = 0; d < r->ndiag; d++)
        s->unit[n++] = (struct unit){U_DIAG, NULL, d, 0};
    assert(n <= cap);
    s->n = n;
    return MF_OK;
}


/* Whether a fit of kind k warns of a lack of fit that its kind's registry
 * can diagnose: a resistance sweep whose linear fit is not adequate, a TMA
 * run whose two lines leave residuals above the noise and structured (the
 * fit's own test: mf_lack_of_fit), a DSC scan whose step model at Tg does
 * (the same test) or whose step was read across an event, a silicone's
 * recording whose Ogden fit does or that has branches after its first
 * loading. */
static int misfit(const mf_fitkind *k, const mf_fitset *rs, size_t i)
{
    const void *res = rs->res[i];
    if (!res)
        return 0;
    if (k == &mf_fitkind_ogden) {
        /* the joint Ogden fit's own lack-of-fit test, or a recording with
         * branches after its first loading (they are not fitted: what
         * they show is the registry's) */
        const mf_ogden_kind_opts *oc = rs->opts;
        for (size_t w = 0; oc && w < oc->res.warnings.n; w++)
            if (strstr(oc->res.warnings.w[w].message, "lack of fit"))
                return 1;
        mf_trend_fall f;
        const double *l = mf_dataset_column(rs->ds[i], "stretch", NULL);
        return l && mf_trend_first_fall(l, mf_dataset_rows(rs->ds[i]), &f) == 0 &&
               f.at < mf_dataset_rows(rs->ds[i]);
    }
    if (k == &mf_fitkind_resistivity)
        return !((const mf_resistivity_result *)res)->adequate;
    if (k == &mf_fitkind_modulus)
        return ((const mf_specimen *)res)->lack_of_fit;
    if (k == &mf_fitkind_dsc) {
        /* the step model's own lack-of-fit test at Tg, or a step read
         * across an event (fit/dsc.c) */
        const mf_dsc_result *d = res;
        for (size_t i = 0; d->tg.found && i < d->warnings.n; i++)
            if (strcmp(d->warnings.w[i].quantity, "tg_dsc") == 0 ||
                strcmp(d->warnings.w[i].quantity, "tg_overlap") == 0)
                return 1;
        return 0;
    }
    const mf_tma_result *t = res;
    return t->lof_ratio > 2 && t->lof_runs_z < -3;
}

/* Every recording of kind k (resistivity, tma, dsc or ogden) whose fit warns of a lack
 * of fit, diagnosed against its fit's model on the job's own reading of
 * it; OUT/<base>.txt and .json.  One the diagnosis cannot take is said in
 * its entry, as a Joule recording's.
 * Returns: MF_OK, or MF_ENOMEM / the files' write error in err. */
static int diagnose_misfits(struct run *u, const mf_fitkind *k, const char *base,
                            mf_error *err)
{
    mf_batch_result *r = u->r;
    const mf_fitset *rs = job_of(r, k)->set;
    size_t want = 0;
    for (size_t i = 0; rs && i < rs->nread; i++)
        want += misfit(k, rs, i);
    if (!want)
        return MF_OK;
    mf_batch_diagnosis *grown = realloc(r->lof_diag, (r->nlof_diag + want) * sizeof *grown);
    if (!grown)
        return mf_fail(err, MF_ENOMEM, "out of memory");
    r->lof_diag = grown;
    memset(r->lof_diag + r->nlof_diag, 0, want * sizeof *grown);
    mf_diag_options o;
    mf_diag_options_default(&o);
    o.limits = u->o->detection_limits;
    json_t *all = json_array();
    char path[4300];
    snprintf(path, sizeof path, "%s/%s.txt", u->o->out, base);
    mf_atomic at;
    int rc = all ? mf_atomic_open(&at, path, err) : mf_fail(err, MF_ENOMEM, "out of memory");
    for (size_t i = 0; rc == MF_OK && i < rs->nread; i++) {
        if (!misfit(k, rs, i))
            continue;
        mf_batch_diagnosis *d = &r->lof_diag[r->nlof_diag++];
        d->ds = rs->ds[i];
        d->path = mf_dataset_path(d->ds);
        mf_error e = {0};
        MF_GUARD_BEGIN;
        d->kind = k;
        /* the kind's registry, as matfit diagnose picks it */
        if (mf_diagnosis_run(d->ds, NULL, 0, &o, &d->lof, &e) == MF_OK) {
            d->m = d->lof->m;
            d->r = d->lof->r;
        } else {
            mf_error_at(&e, d->path);
            snprintf(d->msg, sizeof d->msg, "%s", e.msg);
            d->r = NULL;
        }
        MF_GUARD_END;
        if (d->r) {
            diag_text(at.fp, d, " (its fit warns of a lack of fit)");
            json_t *doc = diag_doc(d);
            json_array_append_new(all, doc ? doc : json_null());
        } else {
            fprintf(at.fp, "== %s (its fit warns of a lack of fit)\nnot diagnosed: %s\n",
                    d->path, d->msg);
            json_array_append_new(all, json_pack("{s:s, s:b, s:s}", "file", d->path, "ok", 0,
                                                 "error", d->msg));
        }
    }
    if (rc == MF_OK && (rc = mf_atomic_commit(&at, err)) == MF_OK) {
        snprintf(path, sizeof path, "%s/%s.json", u->o->out, base);
        rc = write_json(path, all, err);
        all = NULL; /* taken */
    }
    json_decref(all);
    return rc;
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
                diag_text(a.fp, &r->diag[i], NULL);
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
            json_array_append_new(all, diag_doc(&r->diag[i]));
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


int mf_batch_run(const mf_batch_files *files, const mf_batch_options *o_in,
                 mf_batch_result **out, mf_error *err)
{
    *out = NULL;
    /* the output folder without its trailing slashes ("out/" given: the
     * files are out/params.json, never out//params.json) */
    mf_batch_options oc = *o_in;
    char outdir[4096];
    if (o_in->out) {
        snprintf(outdir, sizeof outdir, "%s", o_in->out);
        size_t ol = strlen(outdir);
        while (ol > 1 && outdir[ol - 1] == '/')
            outdir[--ol] = '\0';
        oc.out = outdir;
    }
    const mf_batch_options *o = &oc;
    mf_batch_result *r = calloc(1, sizeof *r);
    if (r)
        r->lock_fd = -1;
    size_t nk = 0;
    while (mf_fitkinds[nk])
        nk++;
    const char **paths = malloc((files->n ? files->n : 1) * sizeof *paths);
    if (r)
        r->job = calloc(nk, sizeof *r->job);
    if (!r || !r->job || !paths) {
        free(paths);
        mf_batch_result_free(r);
        return mf_fail(err, MF_ENOMEM, "batch: out of memory");
    }
    r->njobs = nk;
    r->lock_fd = -1;
    /* one run writes a folder at a time: two batches into one -o would
     * leave a report of one beside the parameter file of the other; and a
     * folder that cannot be written fails before any fit runs */
    char lock[4300];
    snprintf(lock, sizeof lock, "%s/.matfit.lock", o->out ? o->out : ".");
    r->lock_fd = open(lock, O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (r->lock_fd < 0 || flock(r->lock_fd, LOCK_EX | LOCK_NB) != 0) {
        int e = errno;
        free(paths);
        mf_batch_result_free(r);
        return e == EWOULDBLOCK
                   ? mf_fail(err, MF_EIO, "%s: another matfit run is writing this folder; "
                             "expected a folder no other run writes (wait for it, or -o "
                             "another)", o->out ? o->out : ".")
                   : mf_fail(err, MF_EIO, "%s: cannot write: %s", o->out ? o->out : ".",
                             strerror(e));
    }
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
    struct run u = {.files = files, .o = o, .r = r, .paths = paths};
    /* paths is scratch: the sets and diagnoses keep the files' own strings */
    struct sched s = {.u = &u};
    mf_params *P = NULL;
    int rc = MF_OK;
    if ((rc = plan_sets(&u, &s, err)) != MF_OK ||
        !(P = mf_params_alloc(o->material ? o->material : o->dflt, o->batch ? o->batch : ""))) {
        if (rc == MF_OK)
            mf_fail(err, MF_ENOMEM, "batch: out of memory");
        MF_GUARD_END;
        sched_free(&s);
        free(paths);
        mf_params_free(P);
        mf_batch_result_free(r);
        return MF_ENOMEM;
    }
    u.P = P;
    run_units(&s);
    sched_free(&s);
    actuator_notes(&u);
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
        mf_error de = {0};
        if ((o->reports || o->json) &&
            (diagnose_misfits(&u, &mf_fitkind_resistivity, "resistance_diagnose", &de) !=
                 MF_OK ||
             diagnose_misfits(&u, &mf_fitkind_tma, "tma_diagnose", &de) != MF_OK ||
             diagnose_misfits(&u, &mf_fitkind_dsc, "dsc_diagnose", &de) != MF_OK ||
             diagnose_misfits(&u, &mf_fitkind_ogden, "uniaxial_diagnose", &de) != MF_OK ||
             diagnose_misfits(&u, &mf_fitkind_modulus, "tensile_diagnose", &de) != MF_OK)) {
            snprintf(r->msg, sizeof r->msg, "%s", de.msg);
            r->bad = 1;
        }
    }
    MF_GUARD_END;
    free(paths);
    for (size_t i = 0; i < r->njobs; i++)
        r->nfiles += r->job[i].set ? r->job[i].set->n : 0;
    /* whether the tests agree: counted, said by the caller, not a failure
     * (matfit check --consistency gates it) */
    json_decref(r->params ? mf_consistency_json(r->params, &r->disagree) : NULL);
    /* the lot's place in the archive's history: asked for, so a database
     * that cannot be read fails the run (the rest stays written) */
    if (o->db && r->params) {
        mf_archive *A = NULL;
        mf_error e = {0};
        if (mf_archive_open(o->db, 0, &A, &e) != MF_OK ||
            !(r->history = mf_archive_place(A, r->params, NULL, MF_SPC_RULES_ALL, &e))) {
            snprintf(r->history_msg, sizeof r->history_msg, "%s", e.msg);
            r->bad = 1;
        }
        mf_archive_close(A);
    }
    if (o->report) {
        mf_error e = {0};
        if (o->progress)
            o->progress(o->progress_ctx, s.n, s.n + 1, "report");
        /* the page counts every raw file of the run (a bending recording is
         * read by the actuator model, not by a fit) */
        int hrc = mf_batch_html(o->out ? o->out : ".", r, files->n, o->png, &e);
        if (o->progress)
            o->progress(o->progress_ctx, s.n + 1, s.n + 1, "report");
        if (hrc == MF_OK) {
            r->report_written = 1;
        } else {
            snprintf(r->report_msg, sizeof r->report_msg, "%s", e.msg);
            r->bad = 1;
        }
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
    if (r->lock_fd >= 0)
        close(r->lock_fd); /* releases the folder's lock */
    for (size_t i = 0; r->job && i < r->njobs; i++) {
        mf_fitset_free(r->job[i].set);
        mf_fitkind_opts_free(r->job[i].kind, r->job[i].opts);
    }
    free(r->job);
    for (size_t i = 0; i < r->ndiag; i++) {
        mf_diag_result_free(r->diag[i].r);
        mf_diag_joule_free(r->diag[i].joule);
    }
    free(r->diag);
    mf_diag_result_free(r->bending_diag.r);
    mf_diag_bending_free(r->bending_diag.bending);
    mf_dataset_free(r->bending_diag.ds);
    for (size_t i = 0; i < r->nlof_diag; i++)
        mf_diagnosis_free(r->lof_diag[i].lof);
    free(r->lof_diag);
    mf_params_free(r->params);
    json_decref(r->history);
    free(r);
}
