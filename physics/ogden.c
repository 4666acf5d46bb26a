/* The incompressible Ogden model's stresses and its Drucker stability
 * (include/matfit/ogden.h): physics that the silicone's fit and the
 * actuator model both use, below both. */
#include "matfit/ogden.h"

#include <math.h>

const char *mf_mode_name(int mode)
{
    static const char *names[MF_NMODES] = {"uniaxial", "equibiaxial", "planar"};
    return mode >= 0 && mode < MF_NMODES ? names[mode] : "?";
}

/* Ogden basis: the stress of one term per unit μ,
 *   uniaxial λ^(α−1) − λ^(−α/2−1), equibiaxial λ^(α−1) − λ^(−2α−1),
 *   planar λ^(α−1) − λ^(−α−1),
 * from one exponential e = λ^α = exp(α·ln λ) (ln λ given): the powers are
 * e/λ and 1/(λ·√e), 1/(λ·e²), 1/(λ·e) — a third of the cost of two pow()
 * calls, in the fits' innermost loop. */
double mf_ogden_basis(int mode, double a, double l, double lnl)
{
    double e = exp(a * lnl);
    double up = e / l;
    switch (mode) {
    case MF_EQUIBIAXIAL: return up - 1.0 / (l * e * e);
    case MF_PLANAR: return up - 1.0 / (l * e);
    default: return up - 1.0 / (l * sqrt(e));
    }
}

double mf_ogden_stress(int mode, int N, const double *mu, const double *alpha,
                       double l)
{
    double s = 0, lnl = log(l);
    for (int i = 0; i < N; i++)
        s += mu[i] * mf_ogden_basis(mode, alpha[i], l, lnl);
    return s;
}

/* Drucker: d(λP)/dλ > 0 in each mode's loaded direction (true stress
 * against logarithmic strain). */
static int drucker_ok(int N, const double *mu, const double *alpha, double l)
{
    for (int m = 0; m < MF_NMODES; m++) {
        double h = 1e-5 * l;
        double up = (l + h) * mf_ogden_stress(m, N, mu, alpha, l + h);
        double dn = (l - h) * mf_ogden_stress(m, N, mu, alpha, l - h);
        if (!((up - dn) / (2 * h) > 0))
            return 0;
    }
    return 1;
}

void mf_ogden_stable_range(int N, const double *mu, const double *alpha,
                           double *lo, double *hi)
{
    *lo = 1.0;
    *hi = 1.0;
    for (int k = 1; k <= 2000; k++) { /* up to λ = 20 */
        double l = exp(log(20.0) * k / 2000);
        if (!drucker_ok(N, mu, alpha, l))
            break;
        *hi = l;
    }
    for (int k = 1; k <= 2000; k++) { /* down to λ = 0.05 */
        double l = exp(log(0.05) * k / 2000);
        if (!drucker_ok(N, mu, alpha, l))
            break;
        *lo = l;
    }
}


double mf_ogden_basis_d(int mode, double a, double l, double lnl, double *dalpha)
{
    /* B = λ^(α−1) − λ^(−kα−1) with k = ½ (uniaxial), 2 (equibiaxial), 1
     * (planar): ∂B/∂α = ln λ·(λ^(α−1) + k·λ^(−kα−1)) */
    double e = exp(a * lnl);
    double up = e / l;
    double k, dn;
    switch (mode) {
    case MF_EQUIBIAXIAL:
        k = 2;
        dn = 1.0 / (l * e * e);
        break;
    case MF_PLANAR:
        k = 1;
        dn = 1.0 / (l * e);
        break;
    default:
        k = 0.5;
        dn = 1.0 / (l * sqrt(e));
        break;
    }
    *dalpha = lnl * (up + k * dn);
    return up - dn;
}
