/* matfit — temperature-dependent resistivity with its hysteresis.
 *
 * ρ = R·W·t/L (current along the length).  The paper's linear
 * approximation ρ(T) = ρ_ref + k·(T − T_ref) over both branches, separate
 * linear fits of the heating and cooling branches (split at the highest
 * temperature, from the order of the rows), the hysteresis from smooth
 * (polynomial, degree by BIC) fits of each branch, and a plain statement of
 * whether the linear approximation is adequate against the noise. */
#ifndef MATFIT_RESISTIVITY_H
#define MATFIT_RESISTIVITY_H

#include "matfit/dataset.h"
#include "matfit/lsq.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct mf_resistivity_options {
    double ref_C; /* T_ref, default 25 */
} mf_resistivity_options;

/* Fills *o with the defaults (T_ref 25 degC). */
void mf_resistivity_options_default(mf_resistivity_options *o);

typedef struct mf_branch_fit {
    size_t from, to;    /* rows [from, to) */
    double rho_ref, slope, se_rho_ref, se_slope;
    int deg;            /* smooth fit degree */
    double coef[6], xc, xs;
    double Tlo, Thi;
} mf_branch_fit;

typedef struct mf_resistivity_result {
    size_t n;
    double *T, *rho;    /* data, ρ in Ω·m */
    double ref_C;
    mf_lsq_result *lin; /* both branches: rho_ref, slope */
    /* the standard errors and the covariance of rho_ref and slope from the
     * measurement noise (noise_sd); se_*_lof: from the line's residuals,
     * which hold its lack of fit as well (lin->se) */
    double rho_ref, slope, alpha, se_rho_ref, se_slope, se_alpha, cov_rs;
    double se_rho_ref_lof, se_slope_lof;
    int has_cooling;
    mf_branch_fit heat, cool;
    /* hysteresis (where both branches exist) */
    double max_fraction, at_C, loop_area; /* loop area in Ω·m·K */
    /* adequacy of the linear approximation */
    double noise_sd, linear_rms, ratio;
    double max_deviation; /* largest |smooth branch − line| / ρ */
    int adequate;
    char verdict[256];
} mf_resistivity_result;

/* Fits rho(T) with its hysteresis; *out is the caller's
 * (mf_resistivity_result_free), NULL on error with err naming the file. */
int mf_resistivity_fit(mf_dataset *ds, const mf_resistivity_options *opt,
                       mf_resistivity_result **out, mf_error *err);
void mf_resistivity_result_free(mf_resistivity_result *r);

#ifdef __cplusplus
}
#endif

#endif
