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
} mf_hyper_data;

/* An empty pooled data set; mf_hyper_data_free releases what
 * mf_hyper_data_add allocated (and leaves it empty). */
void mf_hyper_data_init(mf_hyper_data *d);
void mf_hyper_data_free(mf_hyper_data *d);
/* Adds a `uniaxial`-kind file (its `mode` metadata). */
int mf_hyper_data_add(mf_hyper_data *d, mf_dataset *ds, mf_error *err);

/* The tensile strength of a uniaxial recording pulled to break (its
 * metadata to_break = yes; an export's "Type of test = Pull-to-failure"):
 * its largest nominal stress (ASTM D412's tensile strength) into
 * *strength_Pa and the stretch there into *stretch; *found 0 (and MF_OK)
 * where the recording does not say it broke or is not uniaxial.  Errors
 * name the file; nothing is allocated. */
int mf_hyper_break(mf_dataset *ds, double *strength_Pa, double *stretch, int *found,
                   mf_error *err);

enum mf_hyper_weight { MF_WEIGHT_RELATIVE = 0, MF_WEIGHT_ABSOLUTE };

typedef struct mf_hyper_options {
    int terms;   /* 1, 2 or 3; 0: the best by AICc */
    int weight;  /* enum mf_hyper_weight */
    int maxeval; /* of each global search over α (DIRECT-L, then MLSL), per N
                    (default 200: Treloar and the randomised recoveries reach
                    the same optimum with 150) */
} mf_hyper_options;
/* Fills *o with the defaults (N by AICc, relative residuals). */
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
    int ok;
    char note[200];
} mf_hyper_model;

typedef struct mf_hyper_result {
    mf_hyper_model ogden[3];  /* N = 1, 2, 3 */
    mf_hyper_model cmp[3];    /* neo-Hookean, Mooney–Rivlin, Yeoh */
    int best;                 /* index into ogden[] */
    int weight;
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

#endif
