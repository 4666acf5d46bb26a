/* matfit — the diagnosis of one recording, whatever its kind: a Joule
 * heating recording against the lumped Eq. (2), a TMA run against its
 * segmented fit (matfit/diagnose.h has the machinery), with its document
 * and its figure, for the CLI, the batch and a binding alike. */
#ifndef MATFIT_DIAGNOSIS_H
#define MATFIT_DIAGNOSIS_H

#include <jansson.h>

#include "matfit/dataset.h"
#include "matfit/diagnose.h"
#include "matfit/params.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct mf_diagnosis {
    mf_diag_model m;        /* the base model behind the verdict */
    mf_diag_result *r;      /* the verdict, regions, candidates (owned) */
    mf_diag_joule *joule;   /* owned; NULL for a TMA run */
    mf_diag_tma *tma;       /* owned; NULL for a Joule recording */
    mf_diag_bending *bending; /* owned; for an actuator's bending recording */
    mf_diag_actuator_heating *aheat; /* owned; for an actuator hinge's heating */
    mf_diag_resistance *resistance;  /* owned; for a resistance recording */
    mf_diag_dsc *dsc;                /* owned; for a DSC scan */
    mf_diag_uniaxial *uni;           /* owned; for a uniaxial recording */
    mf_diag_tensile *ten;            /* owned; for a tensile specimen */
} mf_diagnosis;

/* The pipeline's options (mf_diag_options_default) for a binding:
 * mf_diag_options_free; NULL when out of memory. */
mf_diag_options *mf_diag_options_alloc(void);
void mf_diag_options_free(mf_diag_options *o);
/* Sets an option by name: the flags "pairs", "empirical", "limits" ("0"
 * or "1"; NULL: "1"), "replicates" (3–1000), "seed", "threads" (1 or 2;
 * 0: 2), "geometry" (a path, the caller's string, read by the run).
 * MF_EINVAL with err naming the option and what it takes. */
int mf_diag_options_set(mf_diag_options *o, const char *name, const char *value,
                        mf_error *err);

/* Diagnoses ds (any kind but the parameters' own: joule, dsc, tma,
 * resistance, tensile, uniaxial, bending or actuator_heating; ds must
 * outlive *out) with
 * the pipeline's options o (NULL: mf_diag_options_default): with P (may
 * be NULL) a Joule recording's R(T) comes from the parameter file and,
 * unless recalibrate, the base parameters are its simulation; a bending
 * or actuator_heating recording needs P (the actuator model's materials)
 * and takes o's geometry, with P's calibration applied.  *out is the
 * caller's (mf_diagnosis_free); on error NULL and err names the file. */
int mf_diagnosis_run(mf_dataset *ds, const mf_params *P, int recalibrate,
                     const mf_diag_options *o, mf_diagnosis **out, mf_error *err);
void mf_diagnosis_free(mf_diagnosis *d);

/* `matfit diagnose --json`'s document of d, "file" set to ds's path; a new
 * reference, NULL when out of memory. */
json_t *mf_diagnosis_json(const mf_diagnosis *d, const mf_dataset *ds);
/* Its text report, malloc'd (mf_free); NULL when out of memory. */
char *mf_diagnosis_text(const mf_diagnosis *d);
/* Its figure (the mf_fitset_figure document): the recording, the base
 * model and the model with the mechanism, the base residual below, the
 * located regions in "regions": [[from, to], ...]. */
json_t *mf_diagnosis_figure(const mf_diagnosis *d);

#ifdef __cplusplus
}
#endif

#endif
