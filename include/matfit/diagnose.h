/* matfit — where a model and a recording differ, and why.
 *
 * The pipeline (diagnose/pipeline.c) is general; each kind of recording has
 * a registry of named mechanisms (diagnose/joule.c), each a physical
 * extension of the base model with its own parameters, bounds and a
 * sentence of explanation.
 *   1. Noise floor from the data alone: robust variances of first and
 *      second differences give the AR(1) coefficient φ = 3 − V₂/V₁ and the
 *      noise sd (exact for AR(1) noise on a locally linear signal); the
 *      quiet stretch before the drive, where there is one, refines both.
 *   2. Base fit, on residuals whitened by φ (generalised least squares).
 *   3. Locate: whitened residuals against the floor — runs test,
 *      Durbin–Watson, windowed RMS — give the regions, in seconds.
 *   4–5. Every mechanism is fitted (starting from the base solution at the
 *      mechanism's nested value, so it never fits worse), compared by BIC
 *      on the whitened residuals; a mechanism needs ΔBIC ≥ 10; within 2 of
 *      the best, the simplest is preferred.
 *   6. Verdict: `none` when the base residual is white at the floor; the
 *      mechanism when it removes at least 90 % of the residual variance
 *      above the floor; `unexplained` otherwise. */
#ifndef MATFIT_DIAGNOSE_H
#define MATFIT_DIAGNOSE_H

#include <stddef.h>

#include "matfit/dataset.h"
#include "matfit/joule.h"
#include "matfit/lsq.h"
#include "matfit/params.h"

#define MF_DIAG_MAXP 8
#define MF_DIAG_MAXMECH 8
#define MF_DIAG_MAXREG 8

/* One named mechanism of a registry. */
typedef struct mf_mechanism {
    const char *id;
    const char *explanation;   /* one sentence, plain words */
    const char *experiment;    /* what would tell it from the others */
    size_t nextra;
    const char *names[3], *units[3];
    double lo[3], hi[3];
    double nested[3];          /* the extra parameters' values that give the base */
    double starts[3][3];       /* further starts of the extra parameters */
    size_t nstarts;
} mf_mechanism;

/* What the pipeline needs of a kind of recording. */
typedef struct mf_diag_model {
    size_t n;
    const double *t, *y;       /* time (s) and the recorded quantity */
    const char *unit;          /* of y */
    size_t nbase;
    mf_lsq_param base[MF_DIAG_MAXP]; /* names, units, starts, bounds */
    size_t nmech;
    const mf_mechanism *mech;
    /* model values at t for the base (mech < 0) or a mechanism; p holds the
     * base parameters then the mechanism's extra ones */
    int (*simulate)(void *ctx, int mech, const double *p, double *out);
    void *ctx;
    size_t quiet_end;          /* rows [0, quiet_end) before the drive */
    /* evidence from the batch's other tests (a parameter file): mechanism
     * evid_mech with its extra parameters at evid_value, tried beside the
     * free fit and compared by BIC (has_evidence 0: none) */
    int has_evidence, evid_mech;
    double evid_value[3];
    const char *evid_quantity[3]; /* the parameter file's quantity behind each */
} mf_diag_model;

typedef struct mf_diag_candidate {
    const mf_mechanism *mech;
    double p[MF_DIAG_MAXP + 3], se[MF_DIAG_MAXP + 3];
    double rmse, rmse_white, delta_bic, weight, explained;
    int ok;
    int evidence;              /* its extra parameters were the evidence's */
} mf_diag_candidate;

typedef struct mf_diag_result {
    size_t n;
    double noise_sd, phi, innov_sd;  /* floor, AR(1), white innovations */
    double base_p[MF_DIAG_MAXP], base_se[MF_DIAG_MAXP];
    double rmse_before, rmse_after, white_rms_before;
    double dw, runs_z;
    int mismatch;
    size_t nregions;
    double region_from[MF_DIAG_MAXREG], region_to[MF_DIAG_MAXREG];
    size_t ncand;
    mf_diag_candidate cand[MF_DIAG_MAXMECH];
    int best;                       /* index into cand, or -1 */
    int runner_up;
    int indistinct[MF_DIAG_MAXMECH];/* candidates within ΔBIC 2 of the best */
    char verdict[32];               /* none | mechanism id | unexplained */
    double *model_base, *model_best;/* [n] */
    /* with evidence: its candidate (index, −1: none) and whether the
     * recording agrees with it (its ΔBIC within 10 of the free fit's) */
    int evid_cand, evid_agrees;
    double explained;               /* of the chosen (or best partial) */
} mf_diag_result;

/* Diagnoses a model against its recording; *out is the caller's
 * (mf_diag_result_free), NULL on error (too short, base not fittable). */
int mf_diagnose(const mf_diag_model *m, mf_diag_result **out, mf_error *err);
/* Frees a result of mf_diagnose; NULL is allowed. */
void mf_diag_result_free(mf_diag_result *r);

/* The noise floor of y alone: AR(1) φ and the noise sd (see above). */
void mf_noise_ar1(const double *y, size_t n, double *sd, double *phi);

/* ---- joule (diagnose/joule.c) -------------------------------------- */

typedef struct mf_diag_joule mf_diag_joule;

/* Builds the model of a joule recording: the lumped Eq. (2) and its
 * registry.  With params (may be NULL) the resistivity law comes from the
 * file and, unless recalibrate, the base parameters are fixed at the
 * simulation of the parameter file. */
int mf_diag_joule_alloc(mf_dataset *ds, const mf_params *params,
                        int recalibrate, mf_diag_joule **out,
                        mf_diag_model *model, mf_error *err);
/* The same from a Joule fit already made (mf_joule_fit with its default
 * options, as mf_diag_joule_alloc makes it: a batch's); jr is the
 * caller's and must outlive *out. */
int mf_diag_joule_from_fit(const mf_joule_result *jr, const mf_params *params,
                           int recalibrate, mf_diag_joule **out, mf_diag_model *model,
                           mf_error *err);
void mf_diag_joule_free(mf_diag_joule *j);
const mf_mechanism *mf_joule_registry(size_t *n);

/* ---- TMA (diagnose/tma.c) ----------------------------------------- */

typedef struct mf_diag_tma mf_diag_tma;
/* The segmented ASTM E831 expansion as the base; mechanisms of printed
 * parts above Tg (residual_stress_shrinkage, probe_indentation).  The
 * independent variable is the temperature. */
int mf_diag_tma_alloc(mf_dataset *ds, mf_diag_tma **out, mf_diag_model *model,
                      mf_error *err);
void mf_diag_tma_free(mf_diag_tma *t);
const mf_mechanism *mf_tma_registry(size_t *n);

#endif
