/* matfit — the actuator's unknown constants fitted to its own recordings,
 * apart from prediction (docs/ACTUATOR.md "Calibration").
 *
 * The fits give the materials; the geometry file the dimensions the paper
 * states.  What neither gives is calibrated here, each from the recording
 * that shows it:
 *   - from a hinge's heating recording (`actuator_heating`: the surface
 *     temperature an IR thermometer reads and the current, against time,
 *     under a voltage step): the neck's width (the current: R = ρ(T)L/(W t))
 *     and, when the parameter file has none, the CPLA's conductivity (the
 *     conduction along the neck into the cold sheet: the steady temperature
 *     and the time constant);
 *   - from a bending recording, on one hinge set only: the share of the
 *     ribbed body that carries strain (body_continuity).
 * Each is a least-squares fit of the bundled model (model/heating.c,
 * model/bending.c), weighted by the recording's own noise; the standard
 * errors are scaled by the fit's reduced chi-square (the model's own
 * error counts).  Validation is then honest: the other hinge sets are
 * predicted, not fitted, and their error reported beside the default
 * geometry's. */
#ifndef MATFIT_CALIBRATE_H
#define MATFIT_CALIBRATE_H

#include <jansson.h>
#include <stdio.h>

#include "matfit/actuator.h"
#include "matfit/dataset.h"
#include "matfit/params.h"

#ifdef __cplusplus
extern "C" {
#endif

#define MF_CAL_MAXPAR 3
#define MF_CAL_MAXSETS 8  /* hinge sets validated (the first 8 of a recording) */

typedef struct mf_cal_param {
    const char *key;        /* the geometry key (docs/ACTUATOR.md) */
    const char *quantity;   /* the parameter file's quantity */
    const char *unit;
    double value, se, before;
    const char *from;       /* the recording's path */
} mf_cal_param;

typedef struct mf_cal_set {
    unsigned set;           /* hinge set (bit i: hinge i+1) */
    size_t n;               /* its joint angles */
    double rms_deg;         /* predicted with the calibration */
    double rms_deg_default; /* with the geometry as given */
} mf_cal_set;

typedef struct mf_calibration {
    size_t npar;
    mf_cal_param par[MF_CAL_MAXPAR];
    int heating, bending;   /* which recordings were used */
    double heat_rms_C, heat_rms_A;       /* the heating fit's residuals */
    double heat_noise_C, heat_noise_A;   /* the recording's own noise */
    double heat_V;                       /* the step's voltage */
    unsigned cal_set;                    /* the bending calibration's set */
    double cal_rms_deg, cal_rms_default;
    size_t nval;
    mf_cal_set val[MF_CAL_MAXSETS];      /* the other sets, predicted */
    size_t nsets_found;                  /* may exceed MF_CAL_MAXSETS */
    char note[512];                      /* what was held and why */
    char warn[512];                      /* what the recordings do not support */
} mf_calibration;

/* Calibrates the actuator a (in: the geometry; out: with the calibrated
 * values) on materials m (mf_materials_from_params; the conductivity
 * calibrated too when fit_conductivity, as when the parameter file has
 * none) from the recordings given (heating and bending may be NULL, not
 * both): the heating first (it sets the hinge's temperature the bending
 * then uses), the bending on hinge set cal_set (0: the recording's
 * first).  *out is the caller's.  MF_EINPUT for a recording that cannot
 * be used (naming the file), MF_ENOCONV when a fit does not converge or
 * ends at a bound (the reason in err); a is unchanged then. */
int mf_calibrate(const mf_materials *m, int fit_conductivity, mf_actuator *a,
                 mf_dataset *heating, mf_dataset *bending, unsigned cal_set,
                 mf_calibration *out, mf_error *err);

/* P with the calibration's quantities added (actuator_hinge_width in mm,
 * conductivity when calibrated, actuator_body_continuity), each with its
 * standard error and its recording's provenance.  MF_ENOMEM. */
int mf_calibration_to_params(const mf_calibration *c, mf_dataset *heating, mf_dataset *bending,
                             mf_params *P, mf_error *err);

/* The geometry a with the calibrated quantities of P applied (actuator_*
 * quantities; the materials' conductivity is the parameter file's
 * already); their names, comma-separated, into applied (may be NULL). */
void mf_actuator_from_params(const mf_params *P, mf_actuator *a, char *applied, size_t n);

/* The whole job, as `matfit calibrate` runs it (pipeline/calibrate.c):
 * the geometry (a file, NULL: the paper's) with P's calibration applied,
 * P's materials, the conductivity calibrated where P has none, the hinge
 * set as digits (NULL or "": the recording's first); *out a new parameter
 * file (P with the calibrated quantities; mf_params_free), *doc its JSON
 * document and *text its report (either may be NULL; json_decref, free).
 * On error nothing is returned and err says why (MF_EINVAL for a bad set,
 * MF_EINPUT, MF_ENOCONV as mf_calibrate). */
int mf_calibrate_params(const mf_params *P, const char *geometry, mf_dataset *heating,
                        mf_dataset *bending, const char *set, mf_params **out, json_t **doc,
                        char **text, mf_error *err);

/* The calibration's text report, and its JSON document (a new reference,
 * NULL when out of memory). */
void mf_report_calibration(FILE *out, const mf_calibration *c);
json_t *mf_calibration_json(const mf_calibration *c);

#ifdef __cplusplus
}
#endif

#endif
