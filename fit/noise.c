/* The noise floor of a recording from the data alone
 * (include/matfit/noise.h): robust variances of third differences. */
#include "matfit/noise.h"
#include "matfit/stats.h"

#include <math.h>
#include <stdlib.h>

/* Robust and efficient variance of zero-mean x: the mean of the smallest
 * 98 % of the squares, divided by its value for a normal variable
 * (E[x²; |x| < z₀.₉₉]/0.98 = 0.87346 σ²), so the few samples at a kink of
 * the signal are ignored at little cost in precision. */
static double robust_var(const double *x, size_t n)
{
    double *c = malloc(n * sizeof *c);
    if (!c)
        return NAN;
    for (size_t i = 0; i < n; i++)
        c[i] = x[i] * x[i];
    size_t m = (size_t)(0.98 * (double)n);
    if (m < 1)
        m = 1;
    /* the m smallest: every value below the m-th, and enough ties of it */
    double q = mf_select(c, n, m - 1), s = 0;
    size_t below = 0;
    for (size_t i = 0; i < n; i++)
        if (c[i] < q) {
            s += c[i];
            below++;
        }
    s += (double)(m - below) * q;
    free(c);
    return s / (double)m / 0.87346;
}

/* For AR(1) noise of variance σ² and coefficient φ, third differences at
 * lag k, x[i] − 3x[i+k] + 3x[i+2k] − x[i+3k], have variance σ²·g(φ^k) with
 * g(x) = 20 − 30x + 12x² − 2x³; the ratio g(φ²)/g(φ) is monotone in φ
 * (0.35 at −0.5, 1 at 0, 1.99 at 0.9).  Third differences cancel the
 * signal's local slope and curvature (what remains is its third derivative
 * times Δt³), and robust variances ignore the few samples at a kink, so φ
 * and σ come from the data alone. */
static double g3(double x)
{
    return 20 - 30 * x + 12 * x * x - 2 * x * x * x;
}

static double ratio_lag(double f)
{
    return g3(f * f) / g3(f);
}

double mf_noise_sd_given_phi(const double *y, size_t n, double f)
{
    if (n < 12)
        return NAN;
    double *a = malloc(n * sizeof *a);
    if (!a)
        return NAN;
    for (size_t i = 0; i + 3 < n; i++)
        a[i] = y[i] - 3 * y[i + 1] + 3 * y[i + 2] - y[i + 3];
    double v1 = robust_var(a, n - 3);
    free(a);
    return sqrt(v1 / g3(f));
}

void mf_noise_ar1(const double *y, size_t n, double *sd, double *phi)
{
    *sd = NAN;
    *phi = 0;
    if (n < 12)
        return;
    double *a = malloc(n * sizeof *a), *b = malloc(n * sizeof *b);
    if (!a || !b) {
        free(a);
        free(b);
        return;
    }
    for (size_t i = 0; i + 3 < n; i++)
        a[i] = y[i] - 3 * y[i + 1] + 3 * y[i + 2] - y[i + 3];
    for (size_t i = 0; i + 6 < n; i++)
        b[i] = y[i] - 3 * y[i + 2] + 3 * y[i + 4] - y[i + 6];
    double v1 = robust_var(a, n - 3), v2 = robust_var(b, n - 6);
    double R = v2 / v1;
    double lo = -0.5, hi = 0.95, f;
    if (R <= ratio_lag(lo))
        f = lo;
    else if (R >= ratio_lag(hi))
        f = hi;
    else {
        for (int it = 0; it < 60; it++) {
            double mid = 0.5 * (lo + hi);
            if (ratio_lag(mid) < R)
                lo = mid;
            else
                hi = mid;
        }
        f = 0.5 * (lo + hi);
    }
    *phi = f;
    *sd = sqrt(v1 / g3(f));
    free(a);
    free(b);
}

