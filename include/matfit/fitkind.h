/* matfit — the fit kinds as data, and one driver for all of them.
 *
 * Each fit kind (DSC, TMA, modulus, Ogden, resistivity, Joule) is an
 * mf_fitkind: what raw files it takes, its options, how it fits one file,
 * whether a result may be reported, its JSON document, and the one function
 * that turns its results (one file or many) into parameter-file quantities.
 * mf_fitset_run reads and fits a list of files with a kind; the parameter
 * file, the text and JSON reports and the batch (matfit/batch.h) are built
 * from the set, so a C program does what `matfit dsc ... --write-params`
 * does without the front end.
 *
 * Nothing here prints or exits: per-file problems are kept in the set
 * (mf_fitset_file.msg) for the caller to show.
 */
#ifndef MATFIT_FITKIND_H
#define MATFIT_FITKIND_H

#include <jansson.h>
#include <stdio.h>

#include "matfit/atomic.h"
#include "matfit/dataset.h"
#include "matfit/error.h"
#include "matfit/import.h"
#include "matfit/params.h"
#include "matfit/warning.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct mf_fitkind {
    const char *name; /* the command, e.g. "resistivity" */
    const char *test; /* the raw-file kind it takes, e.g. "resistance" */
    size_t opts_size; /* of the kind's options (mf_fitkind_opts_alloc) */
    void (*opts_default)(void *opts);
    /* Frees what the options own (a combined result); NULL: nothing. */
    void (*opts_clear)(void *opts);
    /* Fits one file: the result, or NULL with err set (naming the file). */
    void *(*fit)(mf_dataset *ds, void *opts, mf_error *err);
    void (*free)(void *res);
    /* MF_OK when the result may be reported as valid; else why. */
    int (*status)(const void *res, char *why, size_t n);
    /* The text report of one file (NULL when report_all is given). */
    void (*report)(FILE *fp, const void *res);
    /* The JSON document for all files (combined values at the top); a new
     * reference, NULL when out of memory. */
    json_t *(*json)(void *const *res, mf_dataset *const *ds, size_t n, void *opts);
    /* Adds the kind's quantities, combined over the files, to P.
     * Inputs:  res, ds[n] the files' results and readings; opts the
     *          kind's options; prov the provenance every quantity takes
     * Returns: MF_OK; else err says why (MF_EINPUT: a value the data
     *          cannot support, MF_ENOMEM), and P may hold some of the
     *          kind's quantities: the caller discards it (mf_batch_run
     *          writes no parameter file then). */
    int (*to_params)(mf_params *P, void *const *res, mf_dataset *const *ds, size_t n,
                     void *opts, const mf_prov *prov, mf_error *err);
    /* Optional: a fit across all files (kept in opts), after the per-file
     * fits; MF_OK or an error that fails the set. */
    int (*combine)(void *const *res, mf_dataset *const *ds, size_t n, void *opts,
                   mf_error *err);
    /* Optional: one text report for all files. */
    void (*report_all)(FILE *fp, void *const *res, mf_dataset *const *ds, size_t n,
                       void *opts);
    /* Appends what the data do not support, over all files (each message
     * naming its file where the fit is per file), to out. */
    void (*warnings)(void *const *res, mf_dataset *const *ds, size_t n, void *opts,
                     mf_warnings *out);
    /* Sets the option of that name (the CLI's long option without "--",
     * e.g. "filler-fraction") from its text; a flag takes NULL or "1".
     * MF_OK, or MF_EINVAL with a message naming the option. */
    int (*set)(void *opts, const char *name, const char *value, mf_error *err);
    /* The names set takes, separated by spaces. */
    const char *options;
    /* Optional: the figure of file i of the set (its data, the fitted
     * curve over it and the residuals) as a JSON document (see
     * mf_fitset_figure). */
    json_t *(*figure)(void *const *res, mf_dataset *const *ds, size_t n, size_t i,
                      void *opts);
    /* Optional: what the kind takes from a parameter file (Joule: R(T) and
     * Tg; modulus: Tg), into options made by mf_fitkind_opts_alloc. */
    int (*from_params)(void *opts, const mf_params *P, mf_error *err);
} mf_fitkind;

/* The kinds, in the batch's order; NULL-terminated. */
extern const mf_fitkind *const mf_fitkinds[];
/* The kind of that name ("dsc", "tma", "modulus", "ogden", "resistivity",
 * "joule"), or NULL. */
const mf_fitkind *mf_fitkind_find(const char *name);

/* A kind's options with their defaults (zeroed, then opts_default); the
 * caller frees them with mf_fitkind_opts_free.  NULL when out of memory. */
void *mf_fitkind_opts_alloc(const mf_fitkind *k);
void mf_fitkind_opts_free(const mf_fitkind *k, void *opts);
/* What the kind takes from the parameter file P (k->from_params; P is
 * the caller's and must outlive opts), into opts from mf_fitkind_opts_alloc;
 * MF_OK where the kind takes nothing. */
int mf_fitkind_opts_params(const mf_fitkind *k, void *opts, const mf_params *P,
                           mf_error *err);
/* Sets a kind's option by its CLI name (k->set); MF_EINVAL with err set
 * for an unknown name or a value it does not take, opts then unchanged. */
int mf_fitkind_opts_set(const mf_fitkind *k, void *opts, const char *name, const char *value,
                        mf_error *err);

/* ---- the options the kinds take beyond their fit's own --------------- */

#include "matfit/dsc.h"
#include "matfit/fit_inputs.h"
#include "matfit/hyperelastic.h"
#include "matfit/joule.h"
#include "matfit/modulus.h"
#include "matfit/resistivity.h"
#include "matfit/tma.h"

/* modulus: the specimen fits, then E(T) over them (mf_modulus_fit) */
typedef struct mf_modulus_kind_opts {
    mf_specimen_options spec;
    double room_C; /* E(room) (default 25) */
    double tg_C;   /* for E(Tg)/E(room); NAN: the fit's default (a batch
                    * passes DSC's tg_dsc) */
    mf_modulus_result *res; /* set by combine; freed by opts_clear */
    mf_modulus_result *strength; /* the same forms over the specimens'
                                  * strengths (NULL where not fitted) */
} mf_modulus_kind_opts;

/* Adds the modulus quantities to P (docs/PARAMS.md): E(T) where it was
 * fitted; one test temperature: E constant there with its between-specimen
 * scatter; two to four: E_<T>C per temperature.  P is the caller's; on
 * error (specimens of several materials, no converged E(T)) P is left as it
 * was and err says why. */
/* Adds E (a function of T, constant, or E_<T>C) to P; MF_EINPUT when r
 * holds nothing the data support; P is unchanged then. */
int mf_modulus_to_params(const mf_modulus_result *r, mf_params *P,
                         const mf_prov *prov, mf_error *err);
/* The same for a fit of the specimens' strengths (mf_modulus_fit on
 * specimens whose modulus_Pa holds their strength_Pa): 'strength' (the
 * maximum stress against temperature, the E(T) forms in log), or
 * strength_<T>C per temperature. */
int mf_strength_to_params(const mf_modulus_result *r, mf_params *P,
                          const mf_prov *prov, mf_error *err);

/* ogden: the files pooled and fitted once (combine); validate holds
 * recordings not fitted, for per-mode errors (filled by the caller with
 * mf_hyper_data_add; vbad when one could not be read: the fit fails) */
typedef struct mf_ogden_kind_opts {
    mf_hyper_options o;
    mf_hyper_data validate;  /* owned: freed by opts_clear */
    int vbad;
    mf_hyper_result res;     /* set by combine */
    double data_lo, data_hi; /* the fitted data's stretch range */
    /* the recordings pulled to break (mf_hyper_break): how many, the mean
     * strength (Pa) and stretch at break, their scatter over sqrt(n)
     * (NAN for one) */
    size_t breaks;
    double strength_Pa, strength_se, break_stretch, break_stretch_se;
} mf_ogden_kind_opts;

/* (a Joule fit's inputs from a parameter file: matfit/fit_inputs.h) */

/* dsc: mf_dsc_options; tma: mf_tma_options; resistivity:
 * mf_resistivity_options; joule: mf_joule_options (its params, not owned,
 * may give Tg and R(T) where a recording lacks them). */
extern const mf_fitkind mf_fitkind_dsc, mf_fitkind_tma, mf_fitkind_modulus,
    mf_fitkind_ogden, mf_fitkind_resistivity, mf_fitkind_joule;

/* ---- a kind over a list of files -------------------------------------- */

typedef struct mf_fitset_file {
    const char *path; /* the caller's string */
    mf_dataset *ds;   /* NULL when it could not be read */
    void *res;        /* NULL when not read or the fit failed */
    int ok;           /* read, fitted, and valid */
    int skipped;      /* left out: could not be read (MF_FITSET_SKIP_UNREADABLE),
                       * or read and fitted (MF_FITSET_PARTIAL) */
    char msg[1100];   /* what went wrong, naming the file; "" when ok */
} mf_fitset_file;

typedef struct mf_fitset {
    const mf_fitkind *kind;
    void *opts;              /* the caller's, not owned */
    size_t n;                /* files given */
    mf_fitset_file *file;    /* [n] */
    size_t nread;            /* files read (ds, res of those in order below) */
    mf_dataset **ds;         /* [nread] the files read, in order */
    void **res;              /* [nread] their results (NULL where failed) */
    int bad;                 /* some file failed, or the combine did */
    int skipped;             /* some file was left out unread */
    char msg[1100];          /* the combine's or the set's failure */
    /* the set's quantities against the plausibility table
     * (matfit/plausible.h), judged once the set is combined: the material
     * class they were judged for and how it was told, the warnings (part
     * of mf_fitset_warnings); an impossible quantity fails the set */
    int cls;
    char cls_how[160];
    mf_warnings plausibility;
    int judged;
    unsigned flags;          /* mf_fitset_finish's */
    int failed;              /* some file failed and was left out
                              * (MF_FITSET_PARTIAL): the rest stand
                              * combined, the set is still a failure */
} mf_fitset;

enum {
    MF_FITSET_SKIP_UNREADABLE = 1, /* a file that cannot be read is left out */
    /* --strict: a warning (MF_SEV_WARNING, not a note) fails the set, so
     * an implausible result is not written */
    MF_FITSET_STRICT = 2,
    /* a file that cannot be read or fitted is left out and said, and the
     * others are combined (a list with one bad file still shows the good
     * ones): s->failed, the run returns MF_EINPUT, and what the set writes
     * (a parameter file) is the caller's to withhold */
    MF_FITSET_PARTIAL = 4
};

/* Reads each path with ro (mf_dataset_open), checks its test kind, fits it,
 * checks the result, then the kind's combine when every file succeeded.
 * *out is the set (free with mf_fitset_free) whatever happened to the
 * files; returns MF_OK when every file and the combine succeeded, MF_EINPUT
 * when any failed (their messages in the set), MF_ENOMEM with err set and
 * *out NULL when the set itself cannot be made. */
int mf_fitset_run(const mf_fitkind *k, void *opts, const char *const *paths, size_t n,
                  const mf_read_opts *ro, unsigned flags, mf_fitset **out, mf_error *err);

/* The same in stages, for a caller that schedules the files itself (the
 * batch's threads): mf_fitset_alloc makes the set (paths are the caller's);
 * mf_fitset_run_file reads and fits file i — calls for different i may run
 * in parallel threads, opts being only read by the per-file fits;
 * mf_fitset_finish gathers the files in order (and, when combine, runs the
 * kind's combine); mf_fitset_combine runs it later (the modulus's E(T)
 * once Tg is known).  finish and combine return as mf_fitset_run does. */
int mf_fitset_alloc(const mf_fitkind *k, void *opts, const char *const *paths, size_t n,
                    mf_fitset **out, mf_error *err);
void mf_fitset_run_file(mf_fitset *s, size_t i, const mf_read_opts *ro);
/* Instead of reading file i: fits ds (made by the caller, e.g.
 * mf_dataset_from_arrays; the set takes it and frees it). */
void mf_fitset_fit_dataset(mf_fitset *s, size_t i, mf_dataset *ds);
int mf_fitset_finish(mf_fitset *s, unsigned flags, int combine);
int mf_fitset_combine(mf_fitset *s);

/* The set's JSON document (a new reference; NULL when out of memory); the
 * files left out (skipped, or failed under MF_FITSET_PARTIAL) listed in
 * its "errors", each {"file", "message"}. */
json_t *mf_fitset_json(const mf_fitset *s);
/* The set's text report to fp (each file's, or the kind's report_all). */
void mf_fitset_report(const mf_fitset *s, FILE *fp);
/* The same as text, malloc'd, the caller's (mf_free); NULL out of memory. */
char *mf_fitset_report_text(const mf_fitset *s);
/* The figure of the set's file i (0 <= i < nread): {"title", "x": {label},
 * "y": {label, log}, "series": [{name, kind: "points"|"line", x: [..],
 * y: [..]}], "residual": {label, series: [..]}} -- what the data were
 * and what the fit made of them, for a plot.  A new reference; NULL when
 * the kind draws none, i has no result, or out of memory. */
json_t *mf_fitset_figure(const mf_fitset *s, size_t i);
/* Adds the set's quantities to P, with the files' provenance.  Only for a
 * set without failures (MF_EINVAL otherwise). */
int mf_fitset_to_params(const mf_fitset *s, mf_params *P, mf_error *err);
/* The parameter file at path updated with the set's quantities, staged
 * for the caller to commit with its other outputs (mf_atomic_commit_all)
 * or abort: under the file's update lock (*lock, held until
 * mf_params_unlock after the commit, as matfit's fit commands do), the
 * file read where it exists, else a new one naming material and batch
 * (NULL: the first file's 'material' and 'batch' metadata, else "").
 * MF_OK with *staged open; otherwise err says why, nothing is staged and
 * the lock is released (*lock -1). */
int mf_fitset_stage_params(const mf_fitset *s, const char *path, const char *material,
                           const char *batch, mf_atomic *staged, int *lock, mf_error *err);
/* What the kind takes from the parameter file at path (its Tg, R(T)), as
 * mf_fitkind_opts_params does: *P the file (the caller's, to outlive
 * opts; NULL when optional and the file does not exist).  MF_EINVAL with
 * err set for a kind that takes nothing from a parameter file (an option
 * that would be ignored), else mf_params_read's or the hook's failure. */
int mf_fitkind_opts_params_file(const mf_fitkind *k, void *opts, const char *path,
                                int optional, mf_params **P, mf_error *err);
/* Appends the set's warnings to out (the kind's warnings callback). */
void mf_fitset_warnings(const mf_fitset *s, mf_warnings *out);
/* The same as a JSON array of {severity, quantity, message}. */
json_t *mf_fitset_warnings_json(const mf_fitset *s);
/* What happened to each file: {ok, message (the set's own failure, "" when
 * none), files: [{path, ok, skipped, message}]} -- a new reference, NULL
 * when out of memory. */
json_t *mf_fitset_status_json(const mf_fitset *s);
void mf_fitset_free(mf_fitset *s);

#ifdef __cplusplus
}
#endif

#endif
