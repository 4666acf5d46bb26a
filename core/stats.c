/* Model-free statistics (include/matfit/stats.h). */
#include "matfit/stats.h"

#include <assert.h>

#include <gsl/gsl_linalg.h>
#include <gsl/gsl_multifit.h>
#include <gsl/gsl_sort.h>
#include <gsl/gsl_statistics_double.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* The k-th smallest of a[0..n) (0-based), rearranging a so that a[i] ≤
 * a[k] for i < k: Hoare's quickselect with a median-of-three pivot, O(n)
 * expected. */
double mf_select(double *a, size_t n, size_t k)
{
    size_t lo = 0, hi = n - 1;
    while (hi > lo) {
        size_t mid = lo + (hi - lo) / 2;
        /* median of three into a[mid] */
        if (a[mid] < a[lo]) { double t = a[mid]; a[mid] = a[lo]; a[lo] = t; }
        if (a[hi] < a[lo]) { double t = a[hi]; a[hi] = a[lo]; a[lo] = t; }
        if (a[hi] < a[mid]) { double t = a[hi]; a[hi] = a[mid]; a[mid] = t; }
        double p = a[mid];
        size_t i = lo, j = hi;
        while (i <= j) {
            while (a[i] < p)
                i++;
            while (a[j] > p)
                j--;
            if (i <= j) {
                double t = a[i];
                a[i] = a[j];
                a[j] = t;
                i++;
                if (j == 0)
                    break;
                j--;
            }
        }
        if (k <= j)
            hi = j;
        else if (k >= i)
            lo = i;
        else
            break; /* a[j+1 .. i-1] all equal p */
    }
    return a[k];
}

/* The median of a[0..n), rearranging a: the middle value, or for even n the
 * mean of the two middle values (the upper one selected, the lower the
 * largest below it). */
static double median_inplace(double *a, size_t n)
{
    size_t k = n / 2;
    double hi = mf_select(a, n, k);
    if (n % 2)
        return hi;
    double lo = a[0];
    for (size_t i = 1; i < k; i++)
        lo = fmax(lo, a[i]);
    return (lo + hi) / 2;
}

double mf_median(const double *x, size_t n)
{
    if (n == 0)
        return NAN;
    double *c = malloc(n * sizeof *c);
    if (!c)
        return NAN;
    memcpy(c, x, n * sizeof *c);
    /* NaN has no rank: GSL's ordering of it is left to GSL */
    int nan = 0;
    for (size_t i = 0; i < n && !nan; i++)
        nan = isnan(c[i]);
    double m = nan ? gsl_stats_median(c, 1, n) : median_inplace(c, n);
    free(c);
    return m;
}

double mf_sd(const double *x, size_t n)
{
    if (n < 2)
        return NAN;
    double m = 0, s = 0;
    for (size_t i = 0; i < n; i++)
        m += x[i];
    m /= (double)n;
    for (size_t i = 0; i < n; i++)
        s += (x[i] - m) * (x[i] - m);
    return sqrt(s / (double)(n - 1));
}

double mf_noise_sd_diff2(const double *y, size_t n)
{
    return mf_noise_sd_diff2_every(y, n, 1);
}

double mf_noise_sd_diff2_every(const double *y, size_t n, size_t stride)
{
    if (n < 5 || stride == 0)
        return NAN;
    size_t m = (n - 2 + stride - 1) / stride;
    double *d = malloc(m * sizeof *d);
    if (!d)
        return NAN;
    int nan = 0;
    for (size_t i = 0; i < m; i++) {
        size_t j = i * stride;
        d[i] = y[j] - 2 * y[j + 1] + y[j + 2];
        nan |= isnan(d[i]);
    }
    if (nan) {
        free(d);
        return NAN;
    }
    /* the medians in place: d is scratch, its order free */
    double med = median_inplace(d, m);
    for (size_t i = 0; i < m; i++)
        d[i] = fabs(d[i] - med);
    /* 1.4826·MAD estimates the sd of d, which is √6 σ for white noise */
    double s = 1.482602218505602 * median_inplace(d, m) / sqrt(6.0);
    free(d);
    return s;
}

double mf_acf1(const double *x, size_t n)
{
    if (n < 3)
        return NAN;
    double m = 0;
    for (size_t i = 0; i < n; i++)
        m += x[i];
    m /= (double)n;
    double num = 0, den = 0;
    for (size_t i = 0; i < n; i++) {
        den += (x[i] - m) * (x[i] - m);
        if (i)
            num += (x[i] - m) * (x[i - 1] - m);
    }
    return den > 0 ? num / den : 0.0;
}

double mf_durbin_watson(const double *e, size_t n)
{
    double num = 0, den = 0;
    for (size_t i = 0; i < n; i++) {
        den += e[i] * e[i];
        if (i)
            num += (e[i] - e[i - 1]) * (e[i] - e[i - 1]);
    }
    return den > 0 ? num / den : 2.0;
}

double mf_runs_z(const double *e, size_t n)
{
    size_t np = 0, nm = 0, runs = 0;
    int prev = 0;
    for (size_t i = 0; i < n; i++) {
        int s = e[i] > 0 ? 1 : (e[i] < 0 ? -1 : 0);
        if (!s)
            continue;
        if (s > 0)
            np++;
        else
            nm++;
        if (s != prev)
            runs++;
        prev = s;
    }
    double N = (double)(np + nm);
    if (np == 0 || nm == 0)
        return -HUGE_VAL;
    double mu = 2.0 * np * nm / N + 1.0;
    double var = (mu - 1.0) * (mu - 2.0) / (N - 1.0);
    return var > 0 ? ((double)runs - mu) / sqrt(var) : 0.0;
}

/* Cholesky of the m x m symmetric G (row-major) into its upper factor R
 * (G = Rᵀ R, R's lower part zero).  Returns 0, or -1 when G is not
 * positive definite to working precision (a pivot under 1e-14 of the
 * diagonal's largest: the columns then nearly dependent). */
static int chol_upper(const double *G, size_t m, double *R)
{
    double dmax = 0;
    for (size_t i = 0; i < m; i++)
        dmax = fmax(dmax, G[i * m + i]);
    for (size_t i = 0; i < m * m; i++)
        R[i] = 0;
    for (size_t j = 0; j < m; j++) {
        double d = G[j * m + j];
        for (size_t k = 0; k < j; k++)
            d -= R[k * m + j] * R[k * m + j];
        if (!(d > 1e-14 * dmax))
            return -1;
        R[j * m + j] = sqrt(d);
        for (size_t i = j + 1; i < m; i++) {
            double v = G[j * m + i];
            for (size_t k = 0; k < j; k++)
                v -= R[k * m + j] * R[k * m + i];
            R[j * m + i] = v / R[j * m + j];
        }
    }
    return 0;
}

/* One pass of CholeskyQR over the rows: G = Σ qᵀq and c = Σ qᵀb, where q
 * is each row itself (R1 NULL) or the row times R1⁻¹ (forward
 * substitution), then G's upper factor into R.  Returns 0 or -1 (G not
 * positive definite). */
static int cholqr_pass(size_t n, size_t m, mf_row_fn row, void *ctx, const double *R1,
                       double *R, double *c)
{
    enum { BLOCK = 64 }; /* rows asked of row() at a time */
    double G[MF_CHOLQR_COLS * MF_CHOLQR_COLS] = {0}, a[BLOCK * MF_CHOLQR_COLS], bb[BLOCK];
    for (size_t j = 0; j < m; j++)
        c[j] = 0;
    for (size_t i0 = 0; i0 < n; i0 += BLOCK) {
        size_t cnt = n - i0 < BLOCK ? n - i0 : BLOCK;
        row(i0, cnt, a, bb, ctx);
        for (size_t r = 0; r < cnt; r++) {
            double *q = a + r * m; /* in place: the row becomes q */
            for (size_t j = 0; R1 && j < m; j++) {
                double v = q[j];
                for (size_t k = 0; k < j; k++)
                    v -= q[k] * R1[k * m + j];
                q[j] = v / R1[j * m + j];
            }
            for (size_t j = 0; j < m; j++) {
                for (size_t k = j; k < m; k++)
                    G[j * m + k] += q[j] * q[k];
                c[j] += q[j] * bb[r];
            }
        }
    }
    for (size_t j = 0; j < m; j++)
        for (size_t k = 0; k < j; k++)
            G[j * m + k] = G[k * m + j];
    return chol_upper(G, m, R);
}

int mf_cholqr2(size_t n, size_t m, mf_row_fn row, void *ctx, double *Rout, double *qtb)
{
    double R1[MF_CHOLQR_COLS * MF_CHOLQR_COLS], R2[MF_CHOLQR_COLS * MF_CHOLQR_COLS],
           c[MF_CHOLQR_COLS];
    if (m == 0 || m > MF_CHOLQR_COLS || n < m)
        return -1;
    /* R1 from AᵀA, then R2 from (A R1⁻¹)ᵀ(A R1⁻¹): R = R2 R1 */
    if (cholqr_pass(n, m, row, ctx, NULL, R1, c) != 0 ||
        cholqr_pass(n, m, row, ctx, R1, R2, c) != 0)
        return -1;
    for (size_t i = 0; i < m; i++)
        for (size_t j = 0; j < m; j++) {
            double v = 0;
            for (size_t k = i; k <= j; k++)
                v += R2[i * m + k] * R1[k * m + j];
            Rout[i * m + j] = v;
        }
    /* Qᵀ b = R2⁻ᵀ (Q1ᵀ b): forward substitution with R2ᵀ */
    for (size_t j = 0; qtb && j < m; j++) {
        double v = c[j];
        for (size_t k = 0; k < j; k++)
            v -= R2[k * m + j] * qtb[k];
        qtb[j] = v / R2[j * m + j];
    }
    return 0;
}

/* A polynomial's row: the scaled Vandermonde (1, u, u², ...) of x[i]. */
struct vander {
    const double *x, *y;
    double xc, xs;
    size_t p;
};
static void vander_row(size_t i0, size_t cnt, double *a, double *b, void *ctx)
{
    const struct vander *v = ctx;
    for (size_t r = 0; r < cnt; r++) {
        double u = (v->x[i0 + r] - v->xc) / v->xs, t = 1;
        for (size_t k = 0; k < v->p; k++, t *= u)
            a[r * v->p + k] = t;
        b[r] = v->y[i0 + r];
    }
}

/* mf_polyfit of a long series: R and Qᵀy by CholeskyQR2 over rows made
 * on the fly (no n x p matrix, two passes), the coefficients by back
 * substitution, the residual sum by a third pass (not from the norms,
 * which would cancel).  Returns 0 with *ss, yfit and coef set, or -1 (R
 * near singular: all x alike, or the Gram not positive definite) for
 * Householder to take over. */
static int polyfit_long(const double *x, const double *y, size_t n, int deg, double xc,
                        double xs, double *yfit, double *coef, double *ss)
{
    size_t p = (size_t)deg + 1;
    struct vander v = {x, y, xc, xs, p};
    double R[36], qty[6], cc[6];
    if (mf_cholqr2(n, p, vander_row, &v, R, qty) != 0)
        return -1;
    double r0 = fabs(R[0]), rmin = r0;
    for (size_t k = 1; k < p; k++)
        rmin = fmin(rmin, fabs(R[k * p + k]));
    if (!(r0 > 0 && rmin > 1e-10 * r0))
        return -1;
    for (size_t k = p; k-- > 0;) {
        double s = qty[k];
        for (size_t j = k + 1; j < p; j++)
            s -= R[k * p + j] * cc[j];
        cc[k] = s / R[k * p + k];
    }
    *ss = 0;
    for (size_t i = 0; i < n; i++) {
        double f = mf_polyval(cc, deg, xc, xs, x[i]);
        if (yfit)
            yfit[i] = f;
        *ss += (y[i] - f) * (y[i] - f);
    }
    for (size_t k = 0; coef && k < p; k++)
        coef[k] = cc[k];
    return 0;
}

double mf_polyfit(const double *x, const double *y, size_t n, int deg,
                  double *yfit, double *coef, double *xc_out, double *xs_out)
{
    if (deg < 0 || deg > 5 || n <= (size_t)deg)
        return -1;
    size_t p = (size_t)deg + 1;
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    for (size_t i = 0; i < n; i++) {
        if (x[i] < lo)
            lo = x[i];
        if (x[i] > hi)
            hi = x[i];
    }
    double xc = 0.5 * (lo + hi), xs = hi > lo ? 0.5 * (hi - lo) : 1.0;
    double ss;
    if (n >= 4096 && n >= 8 * p && polyfit_long(x, y, n, deg, xc, xs, yfit, coef, &ss) == 0) {
        if (xc_out)
            *xc_out = xc;
        if (xs_out)
            *xs_out = xs;
        return ss;
    }
    gsl_matrix *X = gsl_matrix_alloc(n, p), *QR = gsl_matrix_alloc(n, p);
    gsl_vector *Y = gsl_vector_alloc(n), *c = gsl_vector_alloc(p);
    gsl_vector *tau = gsl_vector_alloc(p), *res = gsl_vector_alloc(n);
    double chisq = -1;
    if (X && QR && Y && c && tau && res) {
        for (size_t i = 0; i < n; i++) {
            double u = (x[i] - xc) / xs, v = 1;
            for (size_t k = 0; k < p; k++, v *= u)
                gsl_matrix_set(X, i, k, v);
            gsl_vector_set(Y, i, y[i]);
        }
        /* Householder QR (x scaled to [−1, 1] keeps the Vandermonde
         * columns well conditioned); the SVD only when R is near singular
         * (all x alike) */
        int done = 0;
        gsl_matrix_memcpy(QR, X);
        if (gsl_linalg_QR_decomp(QR, tau) == 0) {
            double r0 = fabs(gsl_matrix_get(QR, 0, 0)), rmin = r0;
            for (size_t k = 1; k < p; k++)
                rmin = fmin(rmin, fabs(gsl_matrix_get(QR, k, k)));
            if (r0 > 0 && rmin > 1e-10 * r0 &&
                gsl_linalg_QR_lssolve(QR, tau, Y, c, res) == 0) {
                double ss = 0;
                for (size_t i = 0; i < n; i++)
                    ss += gsl_vector_get(res, i) * gsl_vector_get(res, i);
                chisq = ss;
                done = 1;
            }
        }
        if (!done) {
            gsl_matrix *cov = gsl_matrix_alloc(p, p);
            gsl_multifit_linear_workspace *w = gsl_multifit_linear_alloc(n, p);
            if (!cov || !w || gsl_multifit_linear(X, Y, c, cov, &chisq, w) != 0)
                chisq = -1;
            if (cov)
                gsl_matrix_free(cov);
            if (w)
                gsl_multifit_linear_free(w);
        }
        for (size_t k = 0; coef && k < p; k++)
            coef[k] = gsl_vector_get(c, k);
        for (size_t i = 0; yfit && i < n; i++) {
            double s = 0;
            for (size_t k = 0; k < p; k++)
                s += gsl_matrix_get(X, i, k) * gsl_vector_get(c, k);
            yfit[i] = s;
        }
    }
    if (xc_out)
        *xc_out = xc;
    if (xs_out)
        *xs_out = xs;
    if (X)
        gsl_matrix_free(X);
    if (QR)
        gsl_matrix_free(QR);
    if (Y)
        gsl_vector_free(Y);
    if (c)
        gsl_vector_free(c);
    if (tau)
        gsl_vector_free(tau);
    if (res)
        gsl_vector_free(res);
    return chisq;
}

double mf_polyval(const double *coef, int deg, double xc, double xs, double x)
{
    double u = (x - xc) / xs, s = 0;
    for (int k = deg; k >= 0; k--)
        s = s * u + coef[k];
    return s;
}

void mf_weighted_mean_parts(const double *x, const double *se, size_t n, double *mean,
                            double *se_mean, double *internal, double *external)
{
    double sw = 0, swx = 0;
    int weighted = 1;
    for (size_t i = 0; i < n; i++)
        if (!(se[i] > 0) || !isfinite(se[i]))
            weighted = 0;
    for (size_t i = 0; i < n; i++) {
        double w = weighted ? 1.0 / (se[i] * se[i]) : 1.0;
        sw += w;
        swx += w * x[i];
    }
    double m = swx / sw, in = weighted ? sqrt(1.0 / sw) : NAN, ex = NAN;
    *mean = m;
    if (n == 1) {
        in = se[0];
    } else {
        double chi2 = 0;
        for (size_t i = 0; i < n; i++) {
            double w = weighted ? 1.0 / (se[i] * se[i]) : 1.0;
            chi2 += w * (x[i] - m) * (x[i] - m);
        }
        ex = sqrt(chi2 / ((double)(n - 1) * sw));
    }
    /* the larger of the values' own errors and their scatter (Birge): a
     * scatter beyond what the fits say is an uncertainty they missed */
    if (se_mean)
        *se_mean = n == 1 ? in : isfinite(in) ? fmax(in, ex) : ex;
    if (internal)
        *internal = in;
    if (external)
        *external = ex;
}

void mf_weighted_mean(const double *x, const double *se, size_t n,
                      double *mean, double *se_mean)
{
    mf_weighted_mean_parts(x, se, n, mean, se_mean, NULL, NULL);
}

int mf_linreg(const double *x, const double *y, size_t n, double *slope,
              double *se_slope, double *intercept, double *r2)
{
    if (n < 3)
        return -1;
    double mx = 0, my = 0;
    for (size_t i = 0; i < n; i++) {
        mx += x[i];
        my += y[i];
    }
    mx /= (double)n;
    my /= (double)n;
    double sxx = 0, sxy = 0, syy = 0;
    for (size_t i = 0; i < n; i++) {
        sxx += (x[i] - mx) * (x[i] - mx);
        sxy += (x[i] - mx) * (y[i] - my);
        syy += (y[i] - my) * (y[i] - my);
    }
    if (!(sxx > 0))
        return -1;
    double b = sxy / sxx, a = my - b * mx;
    double rss = syy - b * sxy;
    if (rss < 0)
        rss = 0;
    *slope = b;
    if (intercept)
        *intercept = a;
    if (se_slope)
        *se_slope = sqrt(rss / (double)(n - 2) / sxx);
    if (r2)
        *r2 = syy > 0 ? 1 - rss / syy : 1;
    return 0;
}

double mf_delta_se(const double *p, const double *cov, size_t np,
                   double (*g)(const double *p, void *d), void *d)
{
    double q[16], grad[16];
    if (np > 16)
        return NAN;
    memcpy(q, p, np * sizeof *q);
    for (size_t j = 0; j < np; j++) {
        double h = 1e-6 * (fabs(p[j]) > 0 ? fabs(p[j]) : 1.0);
        q[j] = p[j] + h;
        double up = g(q, d);
        q[j] = p[j] - h;
        double dn = g(q, d);
        q[j] = p[j];
        grad[j] = (up - dn) / (2 * h);
    }
    double v = 0;
    for (size_t a = 0; a < np; a++)
        for (size_t b = 0; b < np; b++)
            v += grad[a] * grad[b] * cov[a * np + b];
    return v >= 0 ? sqrt(v) : NAN;
}

void mf_lack_of_fit_eval(const double *resid, size_t n, double noise_sd,
                         mf_lack_of_fit *out)
{
    out->ratio = out->runs_z = out->score = NAN;
    out->systematic = 0;
    out->worst_a = out->worst_b = 0;
    if (n < 10 || !(noise_sd > 0))
        return;
    double ss = 0;
    for (size_t i = 0; i < n; i++)
        ss += resid[i] * resid[i];
    out->ratio = sqrt(ss / (double)n) / noise_sd;
    out->runs_z = mf_runs_z(resid, n);

    size_t w = n / 20 > 10 ? n / 20 : 10;
    if (w > n)
        w = n;
    double sum = 0, best = -1;
    for (size_t i = 0; i < n; i++) {
        sum += resid[i];
        if (i >= w)
            sum -= resid[i - w];
        if (i + 1 >= w) {
            double sc = fabs(sum / (double)w) / (noise_sd / sqrt((double)w));
            if (sc > best) {
                best = sc;
                out->worst_a = i + 1 - w;
                out->worst_b = i;
            }
        }
    }
    out->score = best;
    out->systematic = out->ratio > 2 && out->runs_z < -3;
}

double mf_trend_tolerance(const double *v, size_t n)
{
    if (n == 0)
        return 0;
    double lo = v[0], hi = v[0];
    for (size_t i = 1; i < n; i++) {
        lo = fmin(lo, v[i]);
        hi = fmax(hi, v[i]);
    }
    double sd = n >= 3 ? mf_noise_sd_diff2(v, n) : 0;
    return fmax(6 * sd, 1e-4 * (hi - lo));
}

int mf_trend_first_fall(const double *v, size_t n, mf_trend_fall *out)
{
    out->at = n;
    out->imax = 0;
    out->trend = out->max = out->tol = NAN;
    if (n == 0)
        return 0;
    size_t H = n >= 400 ? 8 : n / 50;
    double *c = malloc((n + 1) * sizeof *c);
    if (!c)
        return -1;
    c[0] = 0;
    for (size_t i = 0; i < n; i++)
        c[i + 1] = c[i] + v[i];
    double smax = -HUGE_VAL, tol = -1;
    for (size_t i = 0; i < n; i++) {
        size_t a = i > H ? i - H : 0, b = i + H + 1 < n ? i + H + 1 : n;
        double m = (c[b] - c[a]) / (double)(b - a);
        if (m >= smax) {
            smax = m;
            out->imax = i;
            continue;
        }
        if (tol < 0)
            tol = out->tol = mf_trend_tolerance(v, n);
        if (m < smax - tol) {
            out->at = i;
            out->trend = m;
            break;
        }
    }
    out->max = smax;
    free(c);
    return 0;
}

int mf_window_max(const double *x, size_t n, size_t w, double *out)
{
    assert(w >= 1 && w <= n);
    /* g: maximum from each block's start (blocks of w), h: to each block's
     * end; a window [k, k+w−1] spans at most two blocks, so its maximum is
     * max(h[k], g[k+w−1]) */
    double *g = malloc(n * sizeof *g), *h = malloc(n * sizeof *h);
    if (!g || !h) {
        free(g);
        free(h);
        return -1;
    }
    for (size_t i = 0; i < n; i++)
        g[i] = i % w == 0 ? x[i] : fmax(g[i - 1], x[i]);
    for (size_t i = n; i-- > 0;)
        h[i] = (i + 1) % w == 0 || i + 1 == n ? x[i] : fmax(h[i + 1], x[i]);
    for (size_t k = 0; k + w <= n; k++)
        out[k] = fmax(h[k], g[k + w - 1]);
    free(g);
    free(h);
    return 0;
}
