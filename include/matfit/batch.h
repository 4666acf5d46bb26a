/* matfit — a filament batch as a library pipeline.
 *
 * mf_batch_discover finds a folder's raw files (every file of any
 * sub-folder except sidecars, documents, figures, hidden files and the
 * output folder; symlinks followed) and what each is (its test kind and
 * material, from its head).  mf_batch_run fits one material's files with
 * every fit kind (matfit/fitkind.h) and builds the parameter file:
 *
 *     DSC ──Tg──> modulus (E(Tg)/E(room))
 *     TMA, resistivity, Joule, Ogden: independent
 *     all fits ──> parameter file (one write, by rename)
 *     each Joule recording ──> its diagnosis (matfit/diagnose.h)
 *     parameter file ──> actuator model: heating, bending (and the
 *                        comparison with a bending recording), lock
 *
 * The independent fits run in parallel threads (opts.threads); the
 * modulus's E(T) step waits for DSC's Tg, passed in memory.  The
 * parameter file's quantities come in a fixed order whatever finished
 * first.  The result holds every job's set (status and messages per file),
 * for the caller to report; nothing prints.
 */
#ifndef MATFIT_BATCH_H
#define MATFIT_BATCH_H

#include <stddef.h>

#include "matfit/progress.h"
#include "matfit/diagnose.h"
#include "matfit/error.h"
#include "matfit/fitkind.h"
#include "matfit/import.h"
#include "matfit/params.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct mf_batch_file {
    char *path;     /* owned */
    char kind[16];  /* the file's test kind */
    char *material; /* owned; "" when the file names none */
    unsigned long long dev, ino, size; /* what the path names (one file
                                        * through two names is one) */
    int link;       /* the path is a symbolic link (its target's name is
                     * the one kept of the two) */
} mf_batch_file;

typedef struct mf_batch_files {
    size_t n;
    mf_batch_file *file;  /* [n], sorted by path */
    size_t nproblems;
    char **problem;       /* [nproblems] a file or folder that could not be
                           * read or was left out (a FIFO, a link leaving
                           * the folder), each message naming it (owned) */
    size_t nnotes;
    char **note;          /* [nnotes] what discovery decided that the user
                           * should know: a file reached twice (a link, a
                           * copy with the same content) counted once */
} mf_batch_files;

enum {
    /* follow a symbolic link that leaves the batch folder (by default it
     * is left out and said: a batch is what its folder holds) */
    MF_BATCH_FOLLOW_LINKS = 1
};

/* Finds the raw files under dir (out, when inside dir, and skip_out, an
 * enclosing run's output folder, are not walked; either may be NULL).
 * Each file is counted once: two names of one file, or two files of the
 * same content (SHA-256), are one raw file (the first path kept, the rest
 * in note[]), so a recording is never pooled twice.  *files is allocated
 * (mf_batch_files_free) even when some files could not be read (their
 * messages in problem[]).  MF_OK, or MF_EIO/MF_ENOMEM with err set and
 * *files NULL. */
int mf_batch_discover(const char *dir, const char *out, const char *skip_out,
                      const mf_read_opts *ro, unsigned flags, mf_batch_files **files,
                      mf_error *err);
void mf_batch_files_free(mf_batch_files *f);

/* The materials the files belong to (a file without 'material' belongs to
 * dflt; the silicone's 'uniaxial' and the actuator's 'bending' recordings
 * belong to every material): up to max names into names[] (pointers into
 * files or dflt); returns how many there are (more than max: the caller's
 * limit). */
size_t mf_batch_materials(const mf_batch_files *f, const char *dflt, const char **names,
                          size_t max);
/* Non-zero for the kinds whose recordings every material's run takes. */
int mf_batch_shared_kind(const char *kind);

typedef struct mf_batch_options {
    const char *out;      /* the output folder (exists) */
    const char *material; /* the parameter file's material */
    const char *batch;    /* its batch name */
    const char *only;     /* only files of this material (and shared kinds); NULL: all */
    const char *dflt;     /* the material of a file that names none */
    double filler_fraction; /* DSC crystallinity; NAN (default): each file's
                             * 'filler_fraction' metadata, else 0 */
    const mf_read_opts *read; /* for every file; NULL: none */
    int reports;          /* OUT/<kind>.txt per fit */
    int json;             /* OUT/<kind>.json per fit as well */
    int threads;          /* workers for the independent fits (1 or 2; 0: 2) */
    int diagnose;         /* the diagnosis of every Joule recording (1) */
    int detection_limits; /* each diagnosis with its detection limits (0) */
    int intervals;        /* the actuator model's outputs with their 95 %
                           * intervals (1; the report's bands) */
    int strict;           /* a fit's warning fails its job (0; --strict) */
    int actuator;         /* the actuator model on the new parameters (1):
                           * OUT/heating.json, bending.json, lock.json and,
                           * with a bending recording, bending_compare.txt */
    int report;           /* OUT/report.html and OUT/figures/ (mf_batch_html)
                           * once the run is done (0) */
    int png;              /* the figures as PNG as well (0) */
    const char *db;       /* a lot archive (matfit/archive.h): the report
                           * charts each quantity's history with this lot
                           * in it (NULL: none) */
    mf_progress_fn progress; /* the run's progress: units done of the
                              * schedule, then the report (NULL: none) */
    void *progress_ctx;
} mf_batch_options;
/* Fills *o with the batch's defaults (reports, JSON, diagnosis, actuator model). */
void mf_batch_options_default(mf_batch_options *o);

typedef struct mf_batch_job {
    const mf_fitkind *kind;
    void *opts;       /* the kind's options (owned) */
    mf_fitset *set;   /* NULL when the batch has no files of its kind */
    int status;       /* MF_OK, or why the job failed */
    char msg[1100];   /* the job's own failure (a report or the
                       * parameter quantities), "" when none */
} mf_batch_job;

/* The diagnosis of one Joule recording against the lumped Eq. (2). */
typedef struct mf_batch_diagnosis {
    const char *path;      /* the recording (the batch files' string) */
    mf_dataset *ds;        /* the Joule job's reading of it (owned by its set;
                            * a bending recording's: owned here) */
    mf_diag_joule *joule;  /* owned: the model behind m (on the Joule job's fit) */
    mf_diag_bending *bending; /* owned: a bending recording's model */
    /* owned: a lack-of-fit diagnosis by its kind's registry
     * (mf_diagnosis_run; m and r are its own), NULL otherwise */
    struct mf_diagnosis *lof;
    const mf_fitkind *kind; /* the fit whose lack of fit it diagnoses
                             * (lof_diag); NULL otherwise */
    mf_diag_model m;
    mf_diag_result *r;     /* NULL when it could not run (msg says why);
                            * lof's own where lof is set */
    char msg[1100];
} mf_batch_diagnosis;

typedef struct mf_batch_result {
    size_t njobs;
    mf_batch_job *job;     /* [njobs], in mf_fitkinds order */
    size_t ndiag;
    mf_batch_diagnosis *diag; /* [ndiag] (opts.diagnose) */
    /* the first bending recording against the actuator model on the new
     * parameters (opts.diagnose and opts.actuator; path NULL: none):
     * OUT/bending_diagnose.txt and .json */
    mf_batch_diagnosis bending_diag;
    /* every recording whose fit warns of a lack of fit and whose kind has
     * a registry - a resistance sweep whose linear fit is not adequate, a
     * TMA run whose two lines leave structured residuals, a DSC scan whose
     * step model at Tg does, a silicone recording whose Ogden fit does or
     * with branches after its first loading - diagnosed against its fit's
     * model (opts.diagnose): OUT/resistance_diagnose.txt,
     * OUT/tma_diagnose.txt, OUT/dsc_diagnose.txt, OUT/uniaxial_diagnose.txt
     * and their .json */
    size_t nlof_diag;
    mf_batch_diagnosis *lof_diag; /* [nlof_diag] */
    mf_params *params;     /* the quantities written, NULL when none */
    char params_path[4200];/* OUT/params.json, "" when not written */
    int bad;               /* some job failed, or no parameter file */
    int actuator_ran;      /* the actuator model's outputs were written */
    char actuator_note[1400]; /* what it assumed, or why it did not run */
    char msg[1100];        /* the batch's own failure, "" when none */
    size_t disagree;       /* pairs of the batch's tests that disagree
                            * (matfit/consistency.h): said, not a failure */
    size_t nfiles;         /* the raw files the run's fits read */
    int report_written;    /* opts.report: OUT/report.html was written */
    char report_msg[1100]; /* opts.report: why it was not, "" when it was */
    struct json_t *history; /* opts.db: mf_archive_place's document (owned),
                             * NULL when none */
    char history_msg[1100]; /* opts.db: why there is none, "" otherwise */
    int lock_fd;           /* OUT/.matfit.lock, held (flock) until the
                            * result is freed: one run writes a folder at a
                            * time (-1: none) */
} mf_batch_result;

/* Runs every fit kind on files (those of opts->only), writes OUT/params.json
 * once by rename (the previous file stays whole until then, and after any
 * failure to write the new one) and, as asked, each fit's reports and
 * (opts.report) the HTML report, whose failure is the run's (bad).  The
 * output folder is locked first (OUT/.matfit.lock, until
 * mf_batch_result_free): a folder another run is writing, or one that
 * cannot be written, fails at once with MF_EIO and *out NULL.  *out is the result (mf_batch_result_free) whatever
 * the jobs did; returns MF_OK when all succeeded, MF_EINPUT when some
 * failed (said in the result), MF_ENOMEM with err set and *out NULL when
 * the batch cannot start. */
int mf_batch_run(const mf_batch_files *files, const mf_batch_options *opts,
                 mf_batch_result **out, mf_error *err);
/* Every fit's warnings and every diagnosis without an explanation, in the
 * jobs' order, appended to out (the HTML report's and a caller's list). */
void mf_batch_warnings(const mf_batch_result *r, mf_warnings *out);
/* OUT/report.html and OUT/figures/ (gnuplot SVG, with their data and
 * scripts; png: PNG as well) from the batch's results; the actuator
 * figure from OUT/bending.json where the caller wrote one (matfit batch
 * does).  nfiles: the raw files the batch read, for the page.  MF_OK, or
 * MF_EIO (gnuplot missing or failing: named) / MF_ENOMEM; the page is
 * written atomically or not at all. */
int mf_batch_html(const char *out, const mf_batch_result *r, size_t nfiles, int png,
                  mf_error *err);
void mf_batch_result_free(mf_batch_result *r);

/* ---- a folder of several materials --------------------------------- */

/* The material of a file that names none, when the options name none. */
#define MF_BATCH_DEFAULT_MATERIAL "CPLA"

/* One material's run of a folder. */
typedef struct mf_batch_material_run {
    char *material;          /* owned */
    char *out;               /* its output folder (owned): OUT, or
                              * OUT/<material> when the folder holds several */
    mf_batch_result *result; /* NULL when the run could not start (msg) */
    int rc;                  /* mf_batch_run's, or the reason it did not start */
    char msg[1100];          /* why it could not start, "" when it ran */
} mf_batch_material_run;

typedef struct mf_batch_runs {
    size_t n;
    mf_batch_material_run *run; /* [n], in the order of the files' materials */
} mf_batch_runs;

/* Runs a folder's files once per material: several materials are never
 * pooled.  A file without a 'material' belongs to opts->material, else
 * opts->dflt, else MF_BATCH_DEFAULT_MATERIAL; the silicone's and the
 * actuator's recordings belong to every run.  One material (or
 * opts->only): one run into opts->out, its parameter file naming
 * opts->material, else that material.  Several: one run each into
 * opts->out/<material>/ (created; '/', spaces, control characters and a
 * leading '.' in the name become '_'), each naming its material.  No limit
 * on the number of materials.  *out (mf_batch_runs_free) holds every run
 * whatever it did; returns MF_OK when every run succeeded, else the first
 * failure's code (each run says its own).  opts->only naming no file's
 * material: MF_EINPUT with err saying so and *out NULL; MF_ENOMEM
 * likewise. */
int mf_batch_run_materials(const mf_batch_files *files, const mf_batch_options *opts,
                           mf_batch_runs **out, mf_error *err);
void mf_batch_runs_free(mf_batch_runs *r);
/* For a binding: the runs' count, and run i's material, output folder,
 * result (NULL when it did not start), return code and message (owned by
 * r; NULL for i out of range). */
size_t mf_batch_runs_count(const mf_batch_runs *r);
const char *mf_batch_runs_material(const mf_batch_runs *r, size_t i);
const char *mf_batch_runs_out(const mf_batch_runs *r, size_t i);
const mf_batch_result *mf_batch_runs_result(const mf_batch_runs *r, size_t i);
int mf_batch_runs_rc(const mf_batch_runs *r, size_t i);
const char *mf_batch_runs_message(const mf_batch_runs *r, size_t i);

/* ---- for a program that does not share these structs (a binding) ----- */

/* Options with the batch's defaults (mf_batch_options_free); NULL when out
 * of memory. */
mf_batch_options *mf_batch_options_alloc(void);
void mf_batch_options_free(mf_batch_options *o);
/* Sets an option by name: "out", "material", "batch", "only",
 * "default-material" (the strings are the caller's, read by mf_batch_run,
 * not copied), "filler-fraction", "threads" (0, 1 or 2), and the flags
 * "reports", "json", "diagnose", "detection-limits", "intervals",
 * "actuator", "strict", "report", "png" ("0" or "1").  MF_EINVAL with
 * err naming the option. */
int mf_batch_options_set(mf_batch_options *o, const char *name, const char *value,
                         mf_error *err);
/* The reading options of every file (the caller's, e.g. an
 * mf_read_config's; NULL: none). */
void mf_batch_options_set_read(mf_batch_options *o, const mf_read_opts *ro);
/* The parameter file the run built (owned by r), NULL when none. */
const mf_params *mf_batch_result_params(const mf_batch_result *r);
/* {ok, params_path, jobs: [{kind, ran, ok, status, message, files: [{path,
 * ok, skipped, message}]}], diagnoses: [{path, verdict, message}],
 * actuator_ran, actuator_note, message, consistency (matfit/consistency.h)}:
 * a new reference, NULL when out of memory. */
json_t *mf_batch_result_json(const mf_batch_result *r);

#ifdef __cplusplus
}
#endif

#endif
