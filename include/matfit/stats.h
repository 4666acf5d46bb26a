/* matfit — model-free statistics shared by the fits and the diagnosis:
 * noise floor, serial correlation, residual-structure tests, polynomial
 * smoothing.  Plain arrays in, numbers out. */
#ifndef MATFIT_STATS_H
#define MATFIT_STATS_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Noise standard deviation from the data alone: the robust (MAD) scale of
 * second differences, d_i = y_{i-1} − 2y_i + y_{i+1}, divided by √6 — exact
 * for white noise on any curve that is locally linear over three samples. */
double mf_noise_sd_diff2(const double *y, size_t n);
/* The same from every stride-th second difference (each of consecutive
 * samples): a long record's noise from a subsample, NAN as above. */
double mf_noise_sd_diff2_every(const double *y, size_t n, size_t stride);

/* Median of a copy of x. */
double mf_median(const double *x, size_t n);
/* Standard deviation (n − 1) of x. */
double mf_sd(const double *x, size_t n);

/* Lag-1 autocorrelation of x about its mean. */
double mf_acf1(const double *x, size_t n);

/* Durbin–Watson statistic Σ(e_i − e_{i−1})² / Σ e_i² (≈ 2 for white). */
double mf_durbin_watson(const double *e, size_t n);

/* Wald–Wolfowitz runs test on the signs of e: the z score of the number of
 * runs (negative: fewer runs than chance, i.e. structure). */
double mf_runs_z(const double *e, size_t n);

/* Where a series stops rising at the scale of its trend (a heating scan, a
 * tensile loading): the trend is a centred moving mean over 2H+1 rows (H =
 * 8; n/50 below 400 rows, row by row for short series), and it falls when
 * it drops below its running maximum by more than the tolerance
 * mf_trend_tolerance gives, so that jitter between samples or a
 * controller's hold is no fall.  The noise behind the tolerance is computed
 * only once the trend dips at all.  out->at is n when it never falls.
 * Returns 0, or -1 when out of memory. */
typedef struct mf_trend_fall {
    size_t at, imax;   /* the first falling row (n: none); the maximum's row */
    double trend, max; /* the trend at the fall, its maximum before it */
    double tol;        /* the tolerance used (NAN when never needed) */
} mf_trend_fall;
int mf_trend_first_fall(const double *v, size_t n, mf_trend_fall *out);
/* The tolerance of a fall: six noise sd of v (second differences), and at
 * least 1e-4 of its span (a temperature held to 1e-6 K before a ramp is
 * not a reversal, whatever the ramp's own smoothness says). */
double mf_trend_tolerance(const double *v, size_t n);

/* Sliding-window maximum: out[k] = max(x[k .. k+w-1]) for k ≤ n − w, in
 * O(n) whatever w (van Herk / Gil–Werman: block prefix and suffix maxima).
 * out has n − w + 1 entries, caller-owned; w ≥ 1, w ≤ n.  Returns 0, or −1
 * when out of memory (out untouched). */
int mf_window_max(const double *x, size_t n, size_t w, double *out);

/* Lack of fit (ISO 11095 spirit, as `matfit diagnose` judges): residuals
 * systematically above the noise floor.  ratio = rms residual / noise;
 * runs_z the runs test of their signs.  worst_a..worst_b (indices,
 * inclusive) is the window of n/20 rows (10 at least) whose mean residual
 * is largest in its standard errors (score).  Systematic when the
 * residuals are structured (runs_z < −3) and above the noise (ratio > 2). */
typedef struct mf_lack_of_fit {
    double ratio, runs_z, score;
    int systematic;
    size_t worst_a, worst_b;
} mf_lack_of_fit;
/* Fills the caller's *out from residuals and their noise; no allocation
 * beyond scratch, nothing on failure but NAN ratios. */
void mf_lack_of_fit_eval(const double *resid, size_t n, double noise_sd,
                         mf_lack_of_fit *out);

/* Rows i0 .. i0 + cnt - 1 of a tall least-squares problem: their m values
 * into a (cnt x m, row-major), their right-hand sides into b[cnt]. */
typedef void (*mf_row_fn)(size_t i0, size_t cnt, double *a, double *b, void *ctx);
/* The most columns mf_cholqr2 takes. */
#define MF_CHOLQR_COLS 16
/* The triangular factor R (m x m, row-major, upper) of the n x m matrix
 * whose rows row() gives, by CholeskyQR2 (Yamamoto, Nakatsukasa,
 * Yanagisawa & Fukaya, ETNA 44, 2015: the Gram's Cholesky factor, then
 * again on A R1⁻¹, R = R2 R1; as accurate as Householder while A's
 * condition number is under ~1e7), in two passes over the rows (asked
 * for 64 at a time) and no copy of them; qtb (NULL: not wanted) = Qᵀ b.  Returns 0, or -1 (a Gram
 * not positive definite: A too ill-conditioned, or m over MF_CHOLQR_COLS):
 * the caller takes Householder. */
int mf_cholqr2(size_t n, size_t m, mf_row_fn row, void *ctx, double *R, double *qtb);

/* Least-squares polynomial of degree deg (≤ 5) in x (centred and scaled
 * internally); writes the fitted values into yfit (may be NULL) and the
 * coefficients of the scaled variable into coef (may be NULL); returns
 * the residual sum of squares, or -1 on failure. */
double mf_polyfit(const double *x, const double *y, size_t n, int deg,
                  double *yfit, double *coef, double *xc, double *xs);
double mf_polyval(const double *coef, int deg, double xc, double xs, double x);



/* Inverse-variance weighted mean of n estimates with standard errors; the
 * returned standard error is the larger of the internal one and the
 * external one from the scatter (Birge ratio), so disagreeing specimens
 * widen it.  With one estimate, its own. */
/* The weighted mean with its standard error (*se_mean: as
 * mf_weighted_mean gives it) and its two parts: internal, from the values'
 * own standard errors (1/sqrt(sum w)); external, from their scatter about
 * the mean (the Birge ratio times the internal one; NAN for one value).
 * Values without a standard error are weighted equally (internal NAN).
 * Any output but mean may be NULL. */
void mf_weighted_mean_parts(const double *x, const double *se, size_t n, double *mean,
                            double *se_mean, double *internal, double *external);
void mf_weighted_mean(const double *x, const double *se, size_t n,
                      double *mean, double *se_mean);
/* Least-squares line y = a + b·x: slope, its standard error, intercept and
 * R².  Returns 0, or -1 with fewer than 3 points or no spread in x. */
int mf_linreg(const double *x, const double *y, size_t n, double *slope,
              double *se_slope, double *intercept, double *r2);

/* Standard error of g(p) by the delta method: gradient by central
 * differences, cov is np × np. */
double mf_delta_se(const double *p, const double *cov, size_t np,
                   double (*g)(const double *p, void *d), void *d);

/* The k-th smallest of a[0..n) (0-based, n ≥ 1, k < n), rearranging a
 * so that a[i] ≤ a[k] for i < k: quickselect, O(n) expected. */
double mf_select(double *a, size_t n, size_t k);

#ifdef __cplusplus
}
#endif

#endif
