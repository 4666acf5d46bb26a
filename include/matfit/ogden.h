/* matfit — the incompressible Ogden model (Ogden's convention: W = Σ μᵢ/αᵢ
 * (λ₁^αᵢ + λ₂^αᵢ + λ₃^αᵢ − 3)), its nominal stresses in the three test modes
 * and its Drucker-stable range.  Physics below the fits (hyperelastic.h)
 * and the actuator model (actuator.h), which both use it. */
#ifndef MATFIT_OGDEN_H
#define MATFIT_OGDEN_H

#ifdef __cplusplus
extern "C" {
#endif

enum mf_mode { MF_UNIAXIAL = 0, MF_EQUIBIAXIAL, MF_PLANAR, MF_NMODES };
/* "uniaxial", "equibiaxial", "planar" ("?" for another value). */
const char *mf_mode_name(int mode);

/* One term's nominal stress per unit μ at stretch l (ln l given). */
double mf_ogden_basis(int mode, double alpha, double l, double lnl);
/* The same and its derivative in α (for the fits' analytic Jacobian). */
double mf_ogden_basis_d(int mode, double alpha, double l, double lnl, double *dalpha);
/* Nominal stress of an Ogden model of N terms. */
double mf_ogden_stress(int mode, int N, const double *mu, const double *alpha,
                       double lambda);
/* Stable range: the widest [lo, hi] around 1 where Drucker holds. */
void mf_ogden_stable_range(int N, const double *mu, const double *alpha,
                           double *lo, double *hi);

#ifdef __cplusplus
}
#endif

#endif
