/* matfit — incompressible hyperelastic models of the silicone.
 *
 * Convention (Ogden's own): W = Σ μᵢ/αᵢ (λ₁^αᵢ + λ₂^αᵢ + λ₃^αᵢ − 3), initial
 * shear modulus μ₀ = Σ μᵢαᵢ/2, with μᵢαᵢ > 0.  Nominal (engineering) stress
 * in the loaded direction:
 *   uniaxial     P = Σ μᵢ (λ^(αᵢ−1) − λ^(−αᵢ/2−1))
 *   equibiaxial  P = Σ μᵢ (λ^(αᵢ−1) − λ^(−2αᵢ−1))
 *   planar       P = Σ μᵢ (λ^(αᵢ−1) − λ^(−αᵢ−1))
 * Several recordings of different modes are fitted jointly.  The Ogden fit
 * is a variable projection: for fixed α the stresses are linear in
 * cᵢ = μᵢαᵢ ≥ 0 (non-negative least squares, exact over active sets), the α
 * are searched globally in a box (NLopt DIRECT-L, then BOBYQA), and the
 * joint (c, α) problem is refined by Levenberg–Marquardt for the
 * uncertainties.  Neo-Hookean, Mooney–Rivlin and Yeoh are fitted for
 * comparison.  Drucker stability (d(true stress)/d(log strain) > 0 in all
 * three modes) gives the stable stretch range. */
#ifndef MATFIT_HYPERELASTIC_H
#define MATFIT_HYPERELASTIC_H

#include "matfit/dataset.h"
#include "matfit/warning.h"
#include "matfit/lsq.h"

#include "matfit/ogden.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Above this many points the Ogden fit's search over the exponents runs on
 * an evenly strided subset of this size; the coefficients and the joint
 * refinement use every point (linear cost in points). */
#define MF_HYPER_SEARCH_POINTS 2000

typedef struct mf_hyper_data {
    size_t n, cap;
    double *stretch, *stress; /* stress in Pa, nominal */
    int *mode;
    double lo[MF_NMODES], hi[MF_NMODES]; /* stretch range per mode */
    size_t count[MF_NMODES];
    /* the files behind each mode, for the messages: the first one's path
     * (owned) and how many */
    char *first_file[MF_NMODES];
    size_t files[MF_NMODES];
    /* what was read of each recording, said: a loading and unloading
     * recording gives its first loading (the branch and its hysteresis
     * noted here), unless a segment was chosen (--segment) */
    mf_warnings notes;
    double hysteresis;        /* the largest share of a loading's work the
                               * unloading does not return (NAN: none) */
} mf_hyper_data;

/* An empty pooled data set; mf_hyper_data_free releases what
 * mf_hyper_data_add allocated (and leaves it empty). */
void mf_hyper_data_init(mf_hyper_data *d);
void mf_hyper_data_free(mf_hyper_data *d);
/* Adds a `uniaxial`-kind file (its `mode` metadata): its first loading,
 * up to the largest stretch before the stretch falls (a Mullins cycle, a
 * load-unload test), the branch said in d->notes with the hysteresis of
 * the unloading after it; every row where the user chose what to read
 * (--segment N: a branch; --segment all). */
int mf_hyper_data_add(mf_hyper_data *d, mf_dataset *ds, mf_error *err);

/* The tensile strength of a uniaxial recording pulled to break (its
 * metadata to_break = yes; an export's "Type of test = Pull-to-failure"):
 * its largest nominal stress (ASTM D412's tensile strength) into
 * *strength_Pa and the stretch there into *stretch; *found 0 (and MF_OK)
 * where the recording does not say it broke or is not uniaxial.  Errors
 * name the file; nothing is allocated. */
int mf_hyper_break(mf_dataset *ds, double *strength_Pa, double *stretch, int *found,
                   mf_error *err);

/* The residuals' weights follow the data's noise model: relative for a
 * scatter proportional to the stress (a load cell's percentage of
 * reading), absolute for a constant one (a digitised curve, a load cell's
 * resolution); AUTO (the default) chooses by the likelihood of the two
 * variance models on a two-term fit, and says so. */
enum mf_hyper_weight { MF_WEIGHT_RELATIVE = 0, MF_WEIGHT_ABSOLUTE, MF_WEIGHT_AUTO };

typedef struct mf_hyper_options {
    int terms;   /* 1, 2 or 3; 0: the best by AICc */
    int weight;  /* enum mf_hyper_weight (default MF_WEIGHT_AUTO) */
    int maxeval; /* of each global search over α (DIRECT-L, then MLSL), per N
                    (default 200: Treloar and the randomised recoveries reach
                    the same optimum with 150) */
} mf_hyper_options;
/* Fills *o with the defaults (N by AICc, weights by the noise model). */
void mf_hyper_options_default(mf_hyper_options *o);

typedef struct mf_hyper_model {
    char name[32];
    int N;                 /* Ogden terms, 0 for the comparison models */
    size_t np;
    double p[6], se[6];    /* Ogden: μ₁, α₁, μ₂, α₂, ...; others: C's in Pa */
    double cov[36];        /* Ogden: their covariance (np × np, row-major) */
    int has_cov;           /* 0 where it could not be estimated */
    double mu0, se_mu0;    /* initial shear modulus */
    double chi2, aicc, rel_rms, mode_rms[MF_NMODES];
    double stable_lo, stable_hi;
    int unstable_in_data;  /* rejected */
    int at_bound;          /* an exponent at the search's bound (+-12): not
                            * determined by the data, rejected; a term's
                            * weight at zero: its errors are null */
    int ok;
    char note[200];
} mf_hyper_model;

/* The one point that moves the chosen model's mu0 most (DFBETA, the
 * linearised change without it, then an exact refit when that change
 * exceeds the 95 % interval). */
typedef struct mf_hyper_influence {
    size_t index;             /* into the pooled data */
    double stretch, stress_Pa;
    int mode;
    double leverage;          /* h_ii of the weighted fit */
    double dmu0_linear;       /* Pa: mu0 without it minus mu0, linearised */
    double mu0_without, se_mu0_without; /* the refit's (NAN: not refitted) */
    int dominates;            /* the refit moves mu0 beyond its interval */
} mf_hyper_influence;

typedef struct mf_hyper_result {
    mf_hyper_model ogden[3];  /* N = 1, 2, 3 */
    mf_hyper_model cmp[3];    /* neo-Hookean, Mooney–Rivlin, Yeoh */
    int best;                 /* index into ogden[] */
    int weight;               /* the weighting used (never AUTO) */
    char weight_note[200];    /* why: given, or the noise model estimated */
    mf_hyper_influence influence;
    double mu_initial, se_mu_initial; /* the data's own small-strain shear
                                       * modulus (neo-Hookean through the
                                       * points below stretch 1.1; NAN when
                                       * fewer than 3) */
    int modes_present;
    mf_warnings warnings;     /* what the data do not support (warning.h) */
} mf_hyper_result;

/* Releases what a result owns (its warnings); a zeroed or cleared result
 * may be fitted into again. */
void mf_hyper_result_clear(mf_hyper_result *r);
int mf_hyper_fit(const mf_hyper_data *d, const mf_hyper_options *o,
                 mf_hyper_result *r, mf_error *err);

/* Relative RMS error of a model over data (all points, and per mode). */
double mf_hyper_rel_rms(const mf_hyper_data *d, int N, const double *mu,
                        const double *alpha, double mode_rms[MF_NMODES]);

#ifdef __cplusplus
}
#endif

#endif
