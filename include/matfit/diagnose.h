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
 *   6. Forward selection: after the best mechanism, a second one is
 *      added when the pair gains ΔBIC ≥ 10 over the single one and explains
 *      ≥ 90 % of the excess variance where the single one did not.
 *   7. Verdict: `none` when the base residual is white at the floor; the
 *      mechanism (or the pair, `a+b` in registry order) when it removes at
 *      least 90 % of the residual variance above the floor; `unexplained`
 *      otherwise, with the empirical block (diagnose/empirical.c): the best
 *      generic form localised to the regions, "not physics we know".
 *   8. Detection limits (diagnose/limits.c): per mechanism, the smallest
 *      strength this recording's noise and protocol would show. */
#ifndef MATFIT_DIAGNOSE_H
#define MATFIT_DIAGNOSE_H

#include <stddef.h>

#include "matfit/dataset.h"
#include "matfit/joule.h"
#include "matfit/lsq.h"
#include "matfit/noise.h" /* mf_noise_ar1: the floor */
#include "matfit/params.h"

#ifdef __cplusplus
extern "C" {
#endif

#define MF_DIAG_MAXP 8     /* base parameters */
#define MF_DIAG_MAXMECH 8  /* mechanisms of a registry */
#define MF_DIAG_MAXX 6     /* extra parameters of two mechanisms */
#define MF_DIAG_MAXREG 8   /* located regions (the first 8; the text says so) */
/* candidates: every mechanism, the evidence's variant, the pairs with the best */
#define MF_DIAG_MAXCAND (2 * MF_DIAG_MAXMECH + 1)
#define MF_DIAG_MAXEMP 8   /* parameters of an empirical form */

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
    /* 1: the nested value is a degenerate start (a parameter without
     * gradient there, as a step's temperature at zero height): the fit
     * begins at the further starts */
    int skip_nested;
    /* detection limits: the parameter whose size is the strength, the
     * other parameters' values while it is probed (NAN: the middle of the
     * recorded y range, as for a step's temperature; INFINITY: the middle
     * of the t range), and the direction the strength grows from nested */
    size_t strength;
    double probe[3];
    double sign;
    double typical;            /* a strength such effects commonly have */
    const char *advice;        /* the protocol change that would show it */
} mf_mechanism;

/* What the pipeline needs of a kind of recording. */
typedef struct mf_diag_model {
    size_t n;
    const double *t, *y;       /* time (s) and the recorded quantity */
    const char *unit;          /* of y */
    const char *t_unit;        /* of t (NULL: "s") */
    size_t nbase;
    mf_lsq_param base[MF_DIAG_MAXP]; /* names, units, starts, bounds */
    size_t nmech;
    const mf_mechanism *mech;
    /* model values at t for the base (mask 0) or the mechanisms of mask
     * (bit k: mechanism k); p holds the base parameters, then the extra
     * ones of each mechanism of mask in registry order; nonzero when the
     * parameters cannot be simulated */
    int (*simulate)(void *ctx, unsigned mask, const double *p, double *out);
    void *ctx;
    size_t quiet_end;          /* rows [0, quiet_end) before the drive */
    int has_drive_off;         /* a drive that stops: from t_drive_off on the
                                * recording cools (0: none, or not known) */
    double t_drive_off;
    /* optional: the empirical forms that suit the recording (bit k: form k
     * of diagnose/empirical.c: offset_step, input_dropout, transient_loss,
     * periodic_ambient, smooth_basis, group_offset); 0: all but the
     * group's */
    unsigned forms;
    /* optional: each sample's group (a hinge set's joint), ngroups of them,
     * for the group_offset form, and that form's words */
    size_t ngroups;
    const unsigned char *group;
    const char *group_text;
    /* optional: the noise sd of y from the data by the kind's own rule
     * (white noise, φ = 0), where the differences of a time series do not
     * apply (a bending recording's angles jump between hinge sets);
     * nonzero when it cannot be estimated.  NULL: the AR(1) floor. */
    int (*floor)(void *ctx, const double *y, size_t n, double *sd);
    /* evidence from the batch's other tests (a parameter file): mechanism
     * evid_mech with its extra parameters at evid_value, tried beside the
     * free fit and compared by BIC (has_evidence 0: none) */
    int has_evidence, evid_mech;
    double evid_value[3];
    double evid_se[3];         /* their standard errors (NAN: none given) */
    const char *evid_quantity[3]; /* the parameter file's quantity behind each */
    /* optional: the evidence's values given the fitted parameters p (a
     * step's height over the fitted heat capacity), iterated to a fixed
     * point; NULL: the values are fixed */
    void (*evid_update)(void *ctx, const double *p, double *evid_value);
    /* optional: whether the parameters p of mask (the base's and the
     * mechanisms') are physically plausible for the sample (a heat
     * capacity against its mass, a probe's lag time): 1, or 0 with why
     * filled.  An implausible candidate is no explanation: it is listed,
     * never the verdict.  NULL: every fit is. */
    int (*plausible)(void *ctx, unsigned mask, const double *p, char *why, size_t cap);
} mf_diag_model;

typedef struct mf_diag_candidate {
    const mf_mechanism *mech;  /* the first (or only) mechanism */
    const mf_mechanism *mech2; /* the second of a pair; NULL */
    unsigned mask;             /* bit k: mechanism k of the registry */
    char id[64];               /* "a" or "a+b" (registry order) */
    double p[MF_DIAG_MAXP + MF_DIAG_MAXX], se[MF_DIAG_MAXP + MF_DIAG_MAXX];
    double rmse, rmse_white, delta_bic, weight, explained;
    /* a pair: its ΔBIC over its better single mechanism */
    double delta_bic_pair;
    int ok;
    int evidence;              /* its extra parameters were the evidence's */
    int implausible;           /* its parameters leave the plausible range
                                * (mf_diag_model.plausible): never chosen */
    char implausible_why[200]; /* why, "" when plausible */
} mf_diag_candidate;

/* The empirical block: the best generic form for a mismatch the registry
 * does not explain, added to the base model within the located regions. */
typedef struct mf_diag_empirical {
    int ok;
    const char *form;          /* offset_step | transient_loss | input_dropout |
                                * periodic_ambient | smooth_basis | group_offset */
    const char *description;   /* what the form is, in words */
    size_t np;
    const char *names[MF_DIAG_MAXEMP], *units[MF_DIAG_MAXEMP];
    double value[MF_DIAG_MAXEMP];
    double explains;           /* of the excess variance above the floor */
    double rmse_after, delta_bic;
    double *model;             /* [n] the base model with the form */
} mf_diag_empirical;

/* The smallest strength of a mechanism this recording would show. */
typedef struct mf_diag_limit {
    const mf_mechanism *mech;
    const char *parameter, *unit;
    double value;              /* NAN: not detected even at the largest tried */
    double largest;            /* the largest strength tried */
    int at_most;               /* the verdict names the mechanism at value and
                                * the detector placed no limit below it: value
                                * is a bound, the recording's own strength */
    int advise;                /* the limit exceeds the mechanism's typical size */
} mf_diag_limit;

typedef struct mf_diag_options {
    int pairs;                 /* forward selection of a second mechanism */
    int empirical;             /* the empirical block for `unexplained` */
    int limits;                /* detection limits */
    unsigned replicates;       /* noise realisations per limit (≥ 3) */
    unsigned long seed;        /* of the injected noise: reproducible */
    int threads;               /* the mechanisms' fits on 1 or 2 threads (the
                                * verdict is the same either way) */
    const char *geometry;      /* a bending recording's actuator: a geometry
                                * file (docs/ACTUATOR.md; the caller's
                                * string); NULL: the paper's */
} mf_diag_options;

/* Every step on, detection limits by 32 realisations, seed 1, one thread. */
void mf_diag_options_default(mf_diag_options *o);

typedef struct mf_diag_result {
    size_t n;
    double noise_sd, phi, innov_sd;  /* floor, AR(1), white innovations */
    double base_p[MF_DIAG_MAXP], base_se[MF_DIAG_MAXP];
    double base_corr[MF_DIAG_MAXP * MF_DIAG_MAXP]; /* [nbase·nbase] */
    double rmse_before, rmse_after, white_rms_before;
    double dw, runs_z;
    int mismatch;
    size_t nregions;
    double region_from[MF_DIAG_MAXREG], region_to[MF_DIAG_MAXREG];
    size_t nregions_found;          /* may exceed MF_DIAG_MAXREG */
    size_t ncand;
    mf_diag_candidate cand[MF_DIAG_MAXCAND];
    int best;                       /* index into cand, or -1 */
    int runner_up;
    int indistinct[MF_DIAG_MAXCAND];/* candidates within ΔBIC 2 of the best */
    char verdict[64];               /* none | id | a+b | unexplained */
    mf_diag_empirical empirical;    /* with `unexplained` (ok 0: none) */
    size_t nlimits;                 /* 0 when not asked for */
    mf_diag_limit limit[MF_DIAG_MAXMECH];
    double *model_base, *model_best;/* [n] */
    /* with evidence: its candidate (index, −1: none) and whether the
     * recording agrees with it: the free fit's value of each parameter
     * within 2 combined standard errors of the evidence's (z), or, where
     * neither has one, the evidence's ΔBIC within 10 of the free fit's */
    int evid_cand, evid_agrees;
    double evid_value[3], evid_se[3]; /* the evidence's values as used */
    double evid_free[3], evid_z[3];   /* the free fit's values; the z of each */
    double explained;               /* of the chosen (or best partial) */
} mf_diag_result;

/* Diagnoses a model against its recording with options o (NULL: the
 * defaults); *out is the caller's (mf_diag_result_free), NULL on error
 * (too short, base not fittable). */
int mf_diagnose(const mf_diag_model *m, const mf_diag_options *o, mf_diag_result **out,
                mf_error *err);
/* Frees a result of mf_diagnose; NULL is allowed. */
void mf_diag_result_free(mf_diag_result *r);


/* The empirical block of r (diagnose/empirical.c): fills r->empirical
 * (its model malloc'd, freed with r); MF_ENOMEM, or MF_OK with ok 0 when
 * no form removes anything. */
int mf_diag_empirical_fit(const mf_diag_model *m, mf_diag_result *r, mf_error *err);

/* The detection limits of every mechanism of m's registry for r's base
 * fit and noise (diagnose/limits.c): injects each mechanism at growing
 * strength into the base model, adds AR(1) noise of r's floor (o's
 * replicates and seed), runs the detector (a located mismatch and the
 * mechanism's ΔBIC ≥ 10) and takes the median of the realisations'
 * thresholds, the 50 % detection point.  Fills r->limit; MF_ENOMEM. */
int mf_diag_limits(const mf_diag_model *m, const mf_diag_options *o, mf_diag_result *r,
                   mf_error *err);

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

/* ---- an actuator's bending recording (diagnose/bending.c) ---------- */

#include "matfit/actuator.h"

typedef struct mf_diag_bending mf_diag_bending;
/* The bundled actuator model (geometry geom, NULL: the paper's) with the
 * materials of params (required) as the base, one free scale of the
 * angles; mechanisms of a real actuator the model leaves out
 * (heat_spreading, through_thickness_gradient, gravity_sag,
 * strain_stiffening, creep).  The recorded quantity: every joint angle in
 * row order, t = row + joint/4. */
int mf_diag_bending_alloc(mf_dataset *ds, const mf_params *params, const mf_actuator *geom,
                          mf_diag_bending **out, mf_diag_model *model, mf_error *err);
void mf_diag_bending_free(mf_diag_bending *b);
const mf_mechanism *mf_bending_registry(size_t *n);

/* ---- an actuator hinge's heating recording (diagnose/actuator_heating.c) */

typedef struct mf_diag_actuator_heating mf_diag_actuator_heating;
/* The bundled heating model (the hinge and the silicone over it) of the
 * geometry geom (required: the caller applies a calibration) on the
 * materials of params (required) as the base, two free scales (the
 * neck's resistance, the encapsulation's loss); mechanisms a real
 * actuator adds (heat_spreading into the sheet beside the neck,
 * through_thickness_gradient of the IR's face, sensor_lag).  The recorded
 * quantity: the IR reading (temperature_C). */
int mf_diag_actuator_heating_alloc(mf_dataset *ds, const mf_params *params,
                                   const mf_actuator *geom, mf_diag_actuator_heating **out,
                                   mf_diag_model *model, mf_error *err);
void mf_diag_actuator_heating_free(mf_diag_actuator_heating *h);
const mf_mechanism *mf_actuator_heating_registry(size_t *n);

/* ---- resistance (diagnose/resistance.c) ---------------------------- */

typedef struct mf_diag_resistance mf_diag_resistance;
/* The linear resistance R = R25 (1 + alpha (T - 25)) over the recording's
 * time as the base; thermal_lag (the sample trailing the sensor: a
 * hysteresis growing with the rate), resistance_drift (with time),
 * nonlinear_tcr (a coefficient that changes over the range),
 * material_hysteresis (a lens between the branches).  Needs
 * time_s; MF_EINPUT naming the file otherwise.  The caller frees *out
 * (mf_diag_resistance_free); model points into it. */
int mf_diag_resistance_alloc(mf_dataset *ds, mf_diag_resistance **out, mf_diag_model *model,
                             mf_error *err);
void mf_diag_resistance_free(mf_diag_resistance *d);
const mf_mechanism *mf_resistance_registry(size_t *n);

/* ---- DSC (diagnose/dsc.c) ----------------------------------------- */

typedef struct mf_diag_dsc mf_diag_dsc;
/* The DSC fit's step model of the glass transition (mf_dsc_fit, ISO
 * 11357-2: two lines joined by a logistic step) over the fit's window as
 * the base, in W/g exothermic up against the sample temperature; what a
 * real scan adds there: thermal_lag (the sample trailing the sensor),
 * curved_baseline, enthalpy_relaxation (an endothermic overshoot),
 * second_glass_step, cold_crystallisation (an exotherm overlapping the
 * step), pan_contact (a sudden step in the baseline).  MF_EINPUT naming
 * the file when the scan has no glass transition.  The caller frees *out
 * (mf_diag_dsc_free); model points into it. */
int mf_diag_dsc_alloc(mf_dataset *ds, mf_diag_dsc **out, mf_diag_model *model, mf_error *err);
void mf_diag_dsc_free(mf_diag_dsc *d);
const mf_mechanism *mf_dsc_registry(size_t *n);

/* ---- a sample's DSC scans at several rates (diagnose/dsc_rates.c) --- */

/* The thermal lag between sensor and sample across rates: the glass
 * transition's midpoint against the rate, as a lag (Tg = tg0 + tau * rate,
 * rate in K/s) and as the glass's own kinetics (Tg = tg1 + kin *
 * log10(rate in K/min)), each by weighted least squares.  verdict:
 * thermal_lag | glass_kinetics (three rates or more, the one that fits
 * better by half the chi-square, within its plausible size) | none (no
 * shift beyond 3 standard errors) | rate_dependent (two rates, or both
 * fit alike) | unexplained (a fall with rate, or an implausible size). */
typedef struct mf_dsc_rates {
    size_t n, nrates;          /* scans, distinct rates */
    double *rate, *tg, *se, *logr; /* [n]: degC/min, midpoint degC, its se, log10 rate */
    double tau, se_tau, tg0, se_tg0, chi2_lag;  /* s, degC */
    double kin, se_kin, tg1, se_tg1, chi2_kin;  /* K per decade, degC at 1 K/min */
    char verdict[32];
    char why[400];
} mf_dsc_rates;

/* Fits every scan of ds[0..n) (one sample's heating scans; each must show
 * its glass transition) and the two lines; *out is the caller's
 * (mf_dsc_rates_free).  MF_EINPUT naming the file when a scan has no
 * glass transition or is a cooling one, or when fewer than two rates. */
int mf_dsc_rates_fit(mf_dataset *const *ds, size_t n, mf_dsc_rates **out, mf_error *err);
void mf_dsc_rates_free(mf_dsc_rates *R);

/* ---- a silicone's uniaxial recording (diagnose/uniaxial.c) -------- */

typedef struct mf_diag_uniaxial mf_diag_uniaxial;
/* The Ogden fit of the recording's first loading (mf_hyper_fit, N by
 * AICc) as the base over every row in the order recorded; what an
 * elastomer adds: mullins_softening (softer below the largest stretch
 * seen), hysteresis (every unloading below its loading), slack (the
 * stretch zeroed off by a factor lambda0), viscoelastic (one Prony term on
 * the time, where the file gives it or its rate and gauge length do).
 * The caller frees *out (mf_diag_uniaxial_free); model points into it. */
int mf_diag_uniaxial_alloc(mf_dataset *ds, mf_diag_uniaxial **out, mf_diag_model *model,
                           mf_error *err);
void mf_diag_uniaxial_free(mf_diag_uniaxial *d);
const mf_mechanism *mf_uniaxial_registry(size_t *n);

/* ---- a tensile specimen (diagnose/tensile.c) ------------------------ */

typedef struct mf_diag_tensile mf_diag_tensile;
/* The specimen fit's line (mf_specimen_fit: the chord or regression
 * modulus, the toe compensated) as the base from the start of the
 * modulus's strain range to twice its end (within the proportional limit),
 * stress in MPa against strain; what a real test
 * adds: residual_toe (a take-up inside the modulus's range), early_yield
 * (a bend inside the modulus's range), grip_slip (a strain jump at one
 * load), seating_compliance (a crosshead strain's stiffening extra
 * compliance; plausible only for a crosshead strain).  The caller frees
 * *out (mf_diag_tensile_free); model points into it. */
int mf_diag_tensile_alloc(mf_dataset *ds, mf_diag_tensile **out, mf_diag_model *model,
                          mf_error *err);
void mf_diag_tensile_free(mf_diag_tensile *d);
const mf_mechanism *mf_tensile_registry(size_t *n);

/* ---- TMA (diagnose/tma.c) ----------------------------------------- */

typedef struct mf_diag_tma mf_diag_tma;
/* The segmented ASTM E831 expansion as the base; mechanisms of printed
 * parts above Tg (residual_stress_shrinkage, probe_indentation).  The
 * independent variable is the temperature. */
int mf_diag_tma_alloc(mf_dataset *ds, mf_diag_tma **out, mf_diag_model *model,
                      mf_error *err);
void mf_diag_tma_free(mf_diag_tma *t);
const mf_mechanism *mf_tma_registry(size_t *n);

#ifdef __cplusplus
}
#endif

#endif
