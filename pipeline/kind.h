/* What the pipeline's kind files share (not public). */
#ifndef MATFIT_PIPELINE_KIND_H
#define MATFIT_PIPELINE_KIND_H

#include "matfit/fitkind.h"
#include "matfit/predict.h"

/* Appends w's warnings to out, each message prefixed with ds's path. */
void mf_fitset_file_warnings(mf_warnings *out, mf_dataset *ds, const mf_warnings *w);

/* The kinds' JSON document over files: the one file's document, or an
 * object, with every file's document (one(res[i]), its "file" added) in
 * "files".  A new reference, NULL when out of memory. */
json_t *mf_kind_files_json(void *const *res, mf_dataset *const *ds, size_t n,
                           json_t *(*one)(const void *res));

/* Inverse-variance weighted means over n results of nq quantities each
 * (get gives one result's values v[nq] and standard errors se[nq]) into
 * m[nq], sem[nq]; NAN where out of memory. */
void mf_kind_means(void *const *res, size_t n, size_t nq,
                   void (*get)(const void *res, double *v, double *se), double *m,
                   double *sem);

/* mf_kind_means with each quantity's two errors over the files
 * (mf_weighted_mean_parts) into internal[nq], external[nq] (either may
 * be NULL). */
void mf_kind_means_parts(void *const *res, size_t n, size_t nq,
                         void (*get)(const void *res, double *v, double *se), double *m,
                         double *sem, double *internal, double *external);
/* For a quantity combined over n >= 2 files: its details say both the
 * files' fit error and their scatter (docs/PARAMS.md); nothing for one.
 * extra (may be NULL): more members, "\"key\": value, ...", written
 * whatever n is. */
int mf_kind_uncertainty_details(mf_params *P, const char *name, size_t n, double internal,
                                double external, const char *extra, mf_error *err);

/* A kind option's value: a finite number (in [lo, hi] when lo <= hi), a
 * word among words ("a|b|c": its index), a range "A:B" with A < B.
 * MF_EINVAL with a message naming the option and what it takes. */
int mf_opt_number(const char *name, const char *value, double lo, double hi, double *out,
                  mf_error *err);
int mf_opt_word(const char *name, const char *value, const char *words, int *out,
                mf_error *err);
int mf_opt_range(const char *name, const char *value, double out[2], mf_error *err);
/* MF_EINVAL: the kind has no option of that name (listing those it has). */
int mf_opt_unknown(const char *kind, const char *name, const char *names, mf_error *err);

/* ---- what a prediction runs on (pipeline/predict.c), for its document
 * and its intervals (pipeline/intervals.c) alike ------------------------ */

/* The hinges' temperatures under o's drives: o->bo, and with per-hinge
 * drives (o->ndrive) each driven hinge's steady temperature under its own
 * drive in bo->hinge_T_each (use_each).  MF_EINVAL when the drives are not
 * one per hinge of a, MF_EDOMAIN naming a hinge with no steady state (a
 * thermal runaway); *bo is o->bo then. */
int mf_predict_hinge_drives(const mf_materials *m, const mf_actuator *a,
                            const mf_predict_options *o, mf_bending_options *bo,
                            mf_error *err);

/* The hinge a heating prediction heats: a bare sample (o->bare), the
 * sweep's 10 x 10 mm sample, or the actuator's encapsulated hinge. */
void mf_predict_geometry(const mf_actuator *a, const mf_predict_options *o, mf_hinge_geom *g);
/* The sweep's drive: heated to Tg at 0.2 A, switched off there. */
extern const mf_heating_options mf_predict_sweep_drive;
/* The actuator a lock runs on: a0 with o's tolerance where given. */
void mf_predict_lock_actuator(const mf_actuator *a0, const mf_predict_options *o,
                              mf_actuator *a);

/* ---- figures (pipeline/figure.c) ----------------------------------- */

#define MF_FIG_MAX_POINTS 2000

/* An empty figure document (mf_fitset_figure), NULL when out of memory. */
json_t *mf_fig_new(const char *title, const char *xlabel, const char *ylabel, int ylog);
/* Adds a series of n points (kind "points" or "line"), x and y scaled;
 * NAN is drawn as a gap (null).  fig may be NULL (nothing happens). */
void mf_fig_add(json_t *fig, const char *name, const char *kind, const double *x,
                const double *y, size_t n, double xscale, double yscale);
/* Adds a residual series (the pane below, labelled label). */
/* A band between lo and hi over x (a shaded area; undefined rows, NAN,
 * break it into pieces). */
void mf_fig_band(json_t *fig, const char *name, const double *x, const double *lo,
                 const double *hi, size_t n);
void mf_fig_residual(json_t *fig, const char *label, const char *name, const double *x,
                     const double *r, size_t n, double xscale, double rscale);

#endif
