/* The least-squares core (include/matfit/lsq.h).
 *
 * Local work: GSL gsl_multifit_nlinear, trust-region Levenberg–Marquardt
 * with Moré scaling; when a run does not converge the next trust-region
 * method in a short ladder is tried from the same start (geodesic
 * acceleration, double dogleg, 2D subspace), the way a careful user would.
 * Bounds: the MINUIT transformation lmfit uses (p = lo + (hi-lo)(sin u+1)/2,
 * one-sided forms with sqrt(u²+1)), so the trust region works in an
 * unconstrained space.  Robust losses (soft-l1, Huber) are the scipy forms,
 * turned into an ordinary sum of squares by r̃ = sign(r)·f·sqrt(ρ(r²/f²)).
 * Covariance: (JᵀJ)⁻¹ of the Jacobian in the user's parameters at the
 * solution, rank checked by SVD (numpy's matrix_rank tolerance).
 */
#include "matfit/lsq.h"
#include "matfit/bigalloc.h"

#include <assert.h>
#include <float.h>
#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <gsl/gsl_rng.h>
#include <math.h>

#include "matfit/guard.h"
#include "matfit/stats.h"
#include <nlopt.h>
#include <stdlib.h>
#include <string.h>

/* Residual value used when the model cannot be evaluated: large enough to
 * reject any trust-region step, small enough that its square stays finite. */
#define MF_BAD_RESIDUAL 1e100

mf_lsq_param mf_lsq_par(const char *name, const char *unit, double start)
{
    mf_lsq_param p = {name, unit ? unit : "", start, -HUGE_VAL, HUGE_VAL, 0};
    return p;
}

mf_lsq_param mf_lsq_par_bounded(const char *name, const char *unit,
                                double start, double lower, double upper)
{
    mf_lsq_param p = {name, unit ? unit : "", start, lower, upper, 0};
    return p;
}

void mf_lsq_options_default(mf_lsq_options *o)
{
    memset(o, 0, sizeof *o);
    o->max_iter = 1000;
    o->xtol = 1e-12;
    o->gtol = 1e-12;
    o->ftol = 1e-15;
    o->loss = MF_LOSS_LINEAR;
    o->f_scale = 1.0;
    o->global = MF_GLOBAL_NONE;
    o->n_starts = 20;
    o->seed = 1;
    o->global_maxeval = 4000;
    o->polish = 1;
    o->methods = 4;
}

double mf_aic(double chi2, size_t n, size_t k)
{
    return (double)n * log(chi2 / (double)n) + 2.0 * (double)k;
}

double mf_bic(double chi2, size_t n, size_t k)
{
    return (double)n * log(chi2 / (double)n) + log((double)n) * (double)k;
}

double mf_aicc(double chi2, size_t n, size_t k)
{
    if (n <= k + 1)
        return HUGE_VAL;
    return mf_aic(chi2, n, k) +
           2.0 * (double)k * ((double)k + 1) / ((double)n - (double)k - 1);
}

size_t mf_lsq_search_stride(size_t n)
{
    return n > MF_LSQ_SEARCH_ROWS ? (n + MF_LSQ_SEARCH_ROWS - 1) / MF_LSQ_SEARCH_ROWS : 1;
}

double mf_lsq_tss(const double *y, const double *w, size_t n)
{
    double sw = 0, m = 0;
    for (size_t i = 0; i < n; i++) {
        double wi = w ? w[i] : 1.0;
        sw += wi;
        m += wi * y[i];
    }
    if (sw <= 0)
        return 0;
    m /= sw;
    double s = 0;
    for (size_t i = 0; i < n; i++) {
        double wi = w ? w[i] : 1.0;
        s += wi * (y[i] - m) * (y[i] - m);
    }
    return s;
}

mf_lsq_result *mf_lsq_result_alloc(size_t n, size_t np)
{
    mf_lsq_result *r = calloc(1, sizeof *r);
    if (!r)
        return NULL;
    r->n = n;
    r->np = np;
    r->value = calloc(np ? np : 1, sizeof *r->value);
    r->se = calloc(np ? np : 1, sizeof *r->se);
    size_t nn = np * np;
    r->cov = calloc(nn ? nn : 1, sizeof *r->cov);
    r->corr = calloc(nn ? nn : 1, sizeof *r->corr);
    r->resid = calloc(n ? n : 1, sizeof *r->resid);
    r->at_bound = calloc(np ? np : 1, sizeof *r->at_bound);
    r->estimated = calloc(np ? np : 1, sizeof *r->estimated);
    if (!r->value || !r->se || !r->cov || !r->corr || !r->resid ||
        !r->at_bound || !r->estimated) {
        mf_lsq_result_free(r);
        return NULL;
    }
    return r;
}

void mf_lsq_result_free(mf_lsq_result *r)
{
    if (!r)
        return;
    free(r->value);
    free(r->se);
    free(r->cov);
    free(r->corr);
    free(r->resid);
    free(r->at_bound);
    free(r->estimated);
    free(r);
}

/* ---- the working state ---------------------------------------------- */

struct ctx {
    const mf_lsq_problem *pb;
    const mf_lsq_options *opt;
    size_t n, np, nf;
    size_t *free_idx; /* [nf] index of each free parameter */
    double *p;        /* [np] user parameters (fixed ones stay) */
    double *r;        /* [n] raw residuals */
    double *Jfull;    /* [n*np] user Jacobian */
    double *rp;       /* [n] scratch for differences */
    double *rm;
    double *rp2, *rm2; /* fourth-order stencil */
    int fine;          /* polish and covariance: fourth-order differences */
    int nfev, njev;
};

static int has_lo(const mf_lsq_param *q) { return isfinite(q->lower); }
static int has_hi(const mf_lsq_param *q) { return isfinite(q->upper); }

static double to_external(const mf_lsq_param *q, double u)
{
    if (has_lo(q) && has_hi(q))
        return q->lower + (q->upper - q->lower) * (sin(u) + 1.0) / 2.0;
    if (has_lo(q))
        return q->lower - 1.0 + sqrt(u * u + 1.0);
    if (has_hi(q))
        return q->upper + 1.0 - sqrt(u * u + 1.0);
    return u;
}

static double dext_du(const mf_lsq_param *q, double u)
{
    if (has_lo(q) && has_hi(q))
        return (q->upper - q->lower) * cos(u) / 2.0;
    if (has_lo(q))
        return u / sqrt(u * u + 1.0);
    if (has_hi(q))
        return -u / sqrt(u * u + 1.0);
    return 1.0;
}

static double to_internal(const mf_lsq_param *q, double p)
{
    if (has_lo(q) && has_hi(q)) {
        double s = 2.0 * (p - q->lower) / (q->upper - q->lower) - 1.0;
        if (s > 1)
            s = 1;
        if (s < -1)
            s = -1;
        return asin(s);
    }
    if (has_lo(q)) {
        double a = p - q->lower + 1.0;
        return a * a > 1.0 ? sqrt(a * a - 1.0) : 0.0;
    }
    if (has_hi(q)) {
        double a = q->upper - p + 1.0;
        return a * a > 1.0 ? sqrt(a * a - 1.0) : 0.0;
    }
    return p;
}

/* Robust loss ρ(z), z = (r/f)², and ρ'(z): scipy.optimize.least_squares. */
static void loss_rho(int loss, double z, double *rho, double *drho)
{
    switch (loss) {
    case MF_LOSS_SOFT_L1:
        *rho = 2.0 * (sqrt(1.0 + z) - 1.0);
        *drho = 1.0 / sqrt(1.0 + z);
        return;
    case MF_LOSS_HUBER:
        if (z <= 1.0) {
            *rho = z;
            *drho = 1.0;
        } else {
            *rho = 2.0 * sqrt(z) - 1.0;
            *drho = 1.0 / sqrt(z);
        }
        return;
    default:
        *rho = z;
        *drho = 1.0;
    }
}

/* Residuals at user parameters p: raw into c->r, returns 0 when finite. */
static int eval_raw(struct ctx *c, const double *p, double *r)
{
    c->nfev++;
    if (c->pb->f(p, r, c->pb->data) != 0)
        return -1;
    for (size_t i = 0; i < c->n; i++)
        if (!isfinite(r[i]))
            return -1;
    return 0;
}

/* Transformed residual and d r̃ / d r for the robust loss. */
static double robust(const struct ctx *c, double r, double *dr)
{
    if (c->opt->loss == MF_LOSS_LINEAR) {
        if (dr)
            *dr = 1.0;
        return r;
    }
    double f = c->opt->f_scale;
    double z = (r / f) * (r / f), rho, drho;
    loss_rho(c->opt->loss, z, &rho, &drho);
    double s = r < 0 ? -1.0 : 1.0;
    double rt = s * f * sqrt(rho);
    if (dr)
        *dr = (rho > 0) ? drho * fabs(r) / (f * sqrt(rho)) : 1.0;
    return rt;
}

static void set_external(struct ctx *c, const gsl_vector *u)
{
    for (size_t k = 0; k < c->nf; k++) {
        size_t j = c->free_idx[k];
        c->p[j] = to_external(&c->pb->params[j], gsl_vector_get(u, k));
    }
}

static int gsl_f(const gsl_vector *u, void *data, gsl_vector *f)
{
    struct ctx *c = data;
    set_external(c, u);
    if (eval_raw(c, c->p, c->r) != 0) {
        for (size_t i = 0; i < c->n; i++)
            gsl_vector_set(f, i, MF_BAD_RESIDUAL);
        return GSL_SUCCESS;
    }
    double *fv = gsl_vector_ptr(f, 0);
    size_t stride = f->stride;
    for (size_t i = 0; i < c->n; i++)
        fv[i * stride] = robust(c, c->r[i], NULL);
    return GSL_SUCCESS;
}

/* User Jacobian at p into c->Jfull (analytic or finite differences); only
 * the columns of free parameters are filled by differences.  Central
 * differences (error O(h²)) while iterating; the five-point stencil
 * (error O(h⁴)) for the polish and the covariance, since with residuals
 * near rounding level (NIST Lanczos1) the Jacobian's own error decides
 * where Gauss–Newton stops. */
static int user_jacobian(struct ctx *c, const double *p_in, const double *r0)
{
    c->njev++;
    if (c->pb->df)
        return c->pb->df(p_in, c->Jfull, c->pb->data);
    double *p = c->p;
    if (p != p_in)
        memcpy(p, p_in, c->np * sizeof *p);
    const double h0 = c->fine ? pow(DBL_EPSILON, 0.2) : cbrt(DBL_EPSILON);
    for (size_t k = 0; k < c->nf; k++) {
        size_t j = c->free_idx[k];
        const mf_lsq_param *q = &c->pb->params[j];
        double pj = p[j];
        double h = h0 * (fabs(pj) > 0 ? fabs(pj) : 1.0);
        int wide = c->fine ? 2 : 1;
        int up_ok = !has_hi(q) || pj + wide * h <= q->upper;
        int dn_ok = !has_lo(q) || pj - wide * h >= q->lower;
        int okp = 0, okm = 0, ok4 = 0;
        if (up_ok) {
            p[j] = pj + h;
            okp = eval_raw(c, p, c->rp) == 0;
        }
        if (dn_ok) {
            p[j] = pj - h;
            okm = eval_raw(c, p, c->rm) == 0;
        }
        if (c->fine && okp && okm) {
            p[j] = pj + 2 * h;
            ok4 = eval_raw(c, p, c->rp2) == 0;
            p[j] = pj - 2 * h;
            ok4 = ok4 && eval_raw(c, p, c->rm2) == 0;
        }
        p[j] = pj;
        for (size_t i = 0; i < c->n; i++) {
            double d;
            if (ok4)
                d = (8.0 * (c->rp[i] - c->rm[i]) - (c->rp2[i] - c->rm2[i])) /
                    (12.0 * h);
            else if (okp && okm)
                d = (c->rp[i] - c->rm[i]) / (2 * h);
            else if (okp)
                d = (c->rp[i] - r0[i]) / h;
            else if (okm)
                d = (r0[i] - c->rm[i]) / h;
            else
                return -1;
            c->Jfull[i * c->np + j] = d;
        }
    }
    return 0;
}

static int gsl_df(const gsl_vector *u, void *data, gsl_matrix *J)
{
    struct ctx *c = data;
    set_external(c, u);
    double *p = malloc(c->np * sizeof *p);
    if (!p)
        return GSL_ENOMEM;
    memcpy(p, c->p, c->np * sizeof *p);
    /* the residuals are needed for a robust loss's weights and for
     * one-sided differences; an analytic Jacobian with the plain loss does
     * without them */
    int need_r = c->opt->loss != MF_LOSS_LINEAR || !c->pb->df;
    int bad = (need_r && eval_raw(c, p, c->r) != 0) || user_jacobian(c, p, c->r) != 0;
    /* the chain rule through the bound transforms: one factor per column */
    double dext[64];
    double *dx = c->nf <= 64 ? dext : malloc(c->nf * sizeof *dx);
    if (!dx) {
        free(p);
        return GSL_ENOMEM;
    }
    for (size_t k = 0; k < c->nf; k++)
        dx[k] = dext_du(&c->pb->params[c->free_idx[k]], gsl_vector_get(u, k));
    for (size_t i = 0; i < c->n; i++) {
        double dr = 1.0;
        if (!bad && need_r)
            robust(c, c->r[i], &dr);
        const double *Ji = c->Jfull + i * c->np;
        double *row = gsl_matrix_ptr(J, i, 0);
        for (size_t k = 0; k < c->nf; k++) {
            double v = bad ? 0.0 : Ji[c->free_idx[k]] * dr * dx[k];
            row[k] = isfinite(v) ? v : 0.0;
        }
    }
    if (dx != dext)
        free(dx);
    free(p);
    return GSL_SUCCESS;
}

static double chi2_at(struct ctx *c, const double *p)
{
    if (eval_raw(c, p, c->r) != 0)
        return HUGE_VAL;
    double s = 0;
    for (size_t i = 0; i < c->n; i++) {
        double t = robust(c, c->r[i], NULL);
        s += t * t;
    }
    return s;
}

/* Relative singular-value tolerance for the rank: numpy's matrix_rank
 * (max(n,m)·eps) for an analytic Jacobian; for differences, whose own
 * relative error is ~1e-12, anything below 1e-10 is indistinguishable from
 * an exact dependence between parameters. */
static double rank_tol(const struct ctx *c)
{
    double m = (double)(c->n > c->nf ? c->n : c->nf);
    return c->pb->df ? m * DBL_EPSILON : 1e-10;
}

/* A parameter resting on a bound (to 1e-9 of its range). */
static int on_bound(const struct ctx *c, size_t j)
{
    const mf_lsq_param *q = &c->pb->params[j];
    double span = (has_lo(q) && has_hi(q)) ? q->upper - q->lower
                                           : fabs(c->p[j]) + 1.0;
    return (has_lo(q) && c->p[j] - q->lower <= 1e-9 * span) ||
           (has_hi(q) && q->upper - c->p[j] <= 1e-9 * span);
}

/* Fills Js (n × nf, row-major) with the Jacobian of the transformed
 * residuals in the user's parameters at c->p (fourth-order differences);
 * r0 receives the transformed residuals.  Returns chi-square or HUGE_VAL. */
static double jac_at(struct ctx *c, double *Js, double *r0)
{
    double *p = malloc(c->np * sizeof *p);
    double chi = HUGE_VAL;
    if (!p)
        return chi;
    memcpy(p, c->p, c->np * sizeof *p);
    if (eval_raw(c, p, c->r) == 0) {
        memcpy(r0, c->r, c->n * sizeof *r0);
        c->fine = 1;
        int rc = user_jacobian(c, p, r0);
        c->fine = 0;
        memcpy(c->p, p, c->np * sizeof *p);
        if (rc == 0) {
            chi = 0;
            /* a parameter on its bound stays there: its column is left out
             * (the step the polish takes, and the gain it predicts, are
             * those of the parameters free to move) */
            for (size_t i = 0; i < c->n; i++) {
                double dr;
                double rt = robust(c, r0[i], &dr);
                for (size_t k = 0; k < c->nf; k++)
                    Js[i * c->nf + k] =
                        on_bound(c, c->free_idx[k])
                            ? 0.0
                            : c->Jfull[i * c->np + c->free_idx[k]] * dr;
                r0[i] = rt;
                chi += rt * rt;
            }
        }
    }
    free(p);
    return chi;
}

/* One row of a gsl_matrix (and of b) for mf_cholqr2. */
struct mat_rows {
    const gsl_matrix *A;
    const gsl_vector *b;
};
static void mat_row(size_t i0, size_t cnt, double *a, double *b, void *ctx)
{
    const struct mat_rows *mr = ctx;
    size_t m = mr->A->size2;
    for (size_t r = 0; r < cnt; r++) {
        memcpy(a + r * m, mr->A->data + (i0 + r) * mr->A->tda, m * sizeof *a);
        b[r] = mr->b ? mr->b->data[(i0 + r) * mr->b->stride] : 0;
    }
}

/* The R-SVD of a tall A (n >= 8 m and over 4096 rows): A = Q R (by
 * CholeskyQR2, else Householder), R = U_R S Vᵀ by Jacobi, so U = Q U_R is
 * never formed: with b given, utb[q] = u_qᵀ b = (U_Rᵀ Qᵀ b)_q, what the
 * caller wanted U for.  V and S as gsl_linalg_SV_decomp_jacobi fills them;
 * A may be left holding the Householder factors.  Returns 1 done (S all
 * zero when GSL failed: rank 0), 0 not taken (a short A, or no memory for
 * the scratch: A unchanged). */
static int tall_svd(gsl_matrix *A, gsl_matrix *V, gsl_vector *S, const gsl_vector *b,
                    double *utb)
{
    size_t n = A->size1, m = A->size2;
    if (n < 8 * m || n <= 4096)
        return 0;
    gsl_matrix *R = gsl_matrix_alloc(m, m);
    double *qtb = malloc(m * sizeof *qtb);
    if (!R || !qtb) {
        if (R)
            gsl_matrix_free(R);
        free(qtb);
        return 0;
    }
    int ok = 1;
    struct mat_rows mr = {A, b};
    if (mf_cholqr2(n, m, mat_row, &mr, R->data, b ? qtb : NULL) != 0) {
        /* Householder: A's columns too close to dependent for the Gram */
        gsl_vector *tau = gsl_vector_alloc(m);
        gsl_vector *qb = b ? gsl_vector_alloc(n) : NULL;
        if (!tau || (b && !qb)) {
            ok = 0;
        } else if (gsl_linalg_QR_decomp(A, tau) != GSL_SUCCESS) {
            ok = -1; /* A is no longer the Jacobian: rank 0 below */
        } else {
            for (size_t i = 0; i < m; i++)
                for (size_t j = 0; j < m; j++)
                    gsl_matrix_set(R, i, j, j >= i ? gsl_matrix_get(A, i, j) : 0.0);
            if (b) {
                gsl_vector_memcpy(qb, b);
                gsl_linalg_QR_QTvec(A, tau, qb);
                for (size_t i = 0; i < m; i++)
                    qtb[i] = gsl_vector_get(qb, i);
            }
        }
        if (tau)
            gsl_vector_free(tau);
        if (qb)
            gsl_vector_free(qb);
    }
    if (ok == 1 && gsl_linalg_SV_decomp_jacobi(R, V, S) != GSL_SUCCESS)
        ok = -1;
    if (ok == 1 && b)
        for (size_t q = 0; q < m; q++) {
            double t = 0;
            for (size_t i = 0; i < m; i++)
                t += gsl_matrix_get(R, i, q) * qtb[i];
            utb[q] = t;
        }
    gsl_matrix_free(R);
    free(qtb);
    if (ok == -1) {
        gsl_vector_set_zero(S);
        return 1;
    }
    return ok;
}

/* SVD of the column-scaled Jacobian A (n × m): fills V, S and the column
 * scales; returns the numerical rank, singular values below rel_tol·s_max
 * counting as zero. */
static size_t scaled_svd(gsl_matrix *A, gsl_matrix *V, gsl_vector *S,
                         double *colscale, double rel_tol, const gsl_vector *b,
                         double *utb)
{
    size_t m = A->size2;
    for (size_t q = 0; q < m; q++) {
        gsl_vector_view col = gsl_matrix_column(A, q);
        double nrm = gsl_blas_dnrm2(&col.vector);
        colscale[q] = nrm > 0 ? nrm : 1.0;
        gsl_vector_scale(&col.vector, 1.0 / colscale[q]);
    }
    /* one-sided Jacobi: accurate for the few columns of a fit, and it
     * allocates nothing (GSL 2.7's Golub–Kahan path allocates inside
     * gsl_linalg_bidiag_decomp and dereferences the result unchecked, so
     * an allocation failure there crashes the host program).  A tall A
     * (many rows) is first reduced to R, A = Q R (tall_svd: CholeskyQR2,
     * else Householder), and R's SVD taken, R = U_R S Vᵀ: the sweeps'
     * rotations then run over m rows instead of n (Golub & Van Loan, 4th
     * ed., §8.6.3, the R-SVD); where that scratch cannot be had, Jacobi on
     * A itself.  With b, utb[q] = u_qᵀ b (the only use of U), from either
     * path */
    if (!tall_svd(A, V, S, b, utb)) {
        if (gsl_linalg_SV_decomp_jacobi(A, V, S) != GSL_SUCCESS)
            return 0;
        for (size_t q = 0; b && q < m; q++) {
            gsl_vector_view uq = gsl_matrix_column(A, q);
            gsl_blas_ddot(&uq.vector, b, &utb[q]);
        }
    }
    double tol = gsl_vector_get(S, 0) * rel_tol;
    size_t rank = 0;
    for (size_t q = 0; q < m; q++)
        if (gsl_vector_get(S, q) > tol)
            rank++;
    return rank;
}

/* Gauss–Newton polish at c->p: near a minimum it converges where the
 * damped trust region crawls (ill-conditioned, near-zero residual problems
 * such as NIST Lanczos1).  Steps are halved until chi-square decreases and
 * kept inside the bounds.  Returns the rank of the Jacobian at the end;
 * *stationary is set when the full Gauss–Newton step predicts a reduction
 * of chi-square below 1e-10 of it: the point is a minimum to the precision
 * the residuals allow.  max_steps = 0 only checks.  *gain_se is the last
 * predicted reduction over the reduced chi-square: the squared distance
 * to the Gauss–Newton optimum in standard errors. */
static size_t polish(struct ctx *c, double *chi_out, int *stationary,
                     int max_steps, double *gain_se)
{
    size_t n = c->n, m = c->nf, rank = 0;
    /* every parameter free and no loss: the scaled Jacobian is the user's
     * own, taken in place (jac_at then writes each element onto itself),
     * an n x m copy saved; the next user_jacobian refills it anyway */
    int inplace = m == c->np && c->opt->loss == MF_LOSS_LINEAR;
    double *Js = inplace ? c->Jfull : malloc(n * m * sizeof *Js), *r0 = malloc(n * sizeof *r0);
    double *cs = malloc(m * sizeof *cs), *p0 = malloc(c->np * sizeof *p0);
    double *utb = malloc(m * sizeof *utb);
    gsl_matrix *V = gsl_matrix_alloc(m, m);
    gsl_vector *S = gsl_vector_alloc(m);
    gsl_vector *dx = gsl_vector_alloc(m);
    gsl_vector *b = gsl_vector_alloc(n);
    double chi = HUGE_VAL;
    *stationary = 0;
    *gain_se = HUGE_VAL;
    if (!Js || !r0 || !cs || !p0 || !utb || !V || !S || !dx || !b)
        goto out;
    for (int it = 0;; it++) {
        chi = jac_at(c, Js, r0);
        if (!isfinite(chi))
            break;
        gsl_matrix_view A = gsl_matrix_view_array(Js, n, m);
        size_t nbound = 0;
        for (size_t k = 0; k < m; k++)
            nbound += (size_t)on_bound(c, c->free_idx[k]);
        for (size_t i = 0; i < n; i++)
            gsl_vector_set(b, i, -r0[i]);
        rank = scaled_svd(&A.matrix, V, S, cs, rank_tol(c), b, utb);
        if (rank == 0) {
            rank = nbound;
            *stationary = nbound == m;
            break;
        }
        rank += nbound; /* resting on a bound is determined, not degenerate */
        /* Truncated-SVD solution of A dz = -r, then dx = dz / colscale. */
        gsl_vector_set_zero(dx);
        double predicted = 0; /* ||U1' r||²: the reduction a GN step promises */
        for (size_t q = 0; q < rank - nbound; q++) {
            double coef = utb[q];
            predicted += coef * coef;
            coef /= gsl_vector_get(S, q);
            for (size_t k = 0; k < m; k++)
                gsl_vector_set(dx, k, gsl_vector_get(dx, k) +
                                          coef * gsl_matrix_get(V, k, q));
        }
        double redchi = c->n > m ? chi / (double)(c->n - m) : chi;
        *gain_se = redchi > 0 ? predicted / redchi : 0.0;
        if (predicted <= 1e-10 * chi || chi == 0.0) {
            *stationary = 1;
            break;
        }
        if (it >= max_steps)
            break;
        memcpy(p0, c->p, c->np * sizeof *p0);
        int accepted = 0;
        double t = 1.0, chi_t = HUGE_VAL;
        for (int h = 0; h < 12 && !accepted; h++, t *= 0.5) {
            for (size_t k = 0; k < m; k++) {
                size_t j = c->free_idx[k];
                const mf_lsq_param *q = &c->pb->params[j];
                double v = p0[j] + t * gsl_vector_get(dx, k) / cs[k];
                if ((has_lo(q) && v < q->lower) || (has_hi(q) && v > q->upper))
                    v = p0[j]; /* a bound is reached: leave that one */
                c->p[j] = v;
            }
            chi_t = chi2_at(c, c->p);
            accepted = chi_t < chi;
        }
        if (!accepted) {
            memcpy(c->p, p0, c->np * sizeof *p0);
            break;
        }
        double gain = (chi - chi_t) / (chi > DBL_MIN ? chi : DBL_MIN);
        chi = chi_t;
        if (gain < 1e-14)
            break;
    }
out:
    if (!inplace)
        free(Js);
    free(r0);
    free(cs);
    free(p0);
    free(utb);
    if (V)
        gsl_matrix_free(V);
    if (S)
        gsl_vector_free(S);
    if (dx)
        gsl_vector_free(dx);
    if (b)
        gsl_vector_free(b);
    *chi_out = chi2_at(c, c->p);
    return rank;
}

/* ---- one local run --------------------------------------------------- */

struct run {
    double chi2;
    int converged;
    int info;
    int gsl_status;
    size_t niter;
    size_t rank;
    const char *trs;
};

static const gsl_multifit_nlinear_trs *ladder(int i, const char **name)
{
    switch (i) {
    case 0: *name = "Levenberg-Marquardt"; return gsl_multifit_nlinear_trs_lm;
    case 1: *name = "Levenberg-Marquardt with geodesic acceleration";
        return gsl_multifit_nlinear_trs_lmaccel;
    case 2: *name = "double dogleg"; return gsl_multifit_nlinear_trs_ddogleg;
    case 3: *name = "2D subspace"; return gsl_multifit_nlinear_trs_subspace2D;
    default: return NULL;
    }
}

/* Runs trust-region method `which` from external start p0; on return c->p
 * holds the end point.
 * Inputs:  which the method; p0 the start; max_iter; do_polish
 * Outputs: c->p the end point; out its chi-square and status
 * Returns: MF_OK or MF_ENOMEM. */
static int local_run(struct ctx *c, int which, const double *p0, int max_iter,
                     int do_polish, struct run *out)
{
    const char *name = NULL;
    const gsl_multifit_nlinear_trs *trs = ladder(which, &name);
    gsl_multifit_nlinear_parameters fp =
        gsl_multifit_nlinear_default_parameters();
    fp.trs = trs;
    fp.scale = gsl_multifit_nlinear_scale_more;
    /* a tall problem's steps by the normal equations (one pass over J per
     * step, where QR's Householder passes cost several): they only steer
     * the trust region, the end point is the Gauss-Newton polish's (SVD),
     * so its precision is QR's; small problems (NIST's) keep QR throughout */
    fp.solver = c->n > 20000 ? gsl_multifit_nlinear_solver_cholesky
                             : gsl_multifit_nlinear_solver_qr;
    if (trs == gsl_multifit_nlinear_trs_lmaccel)
        fp.avmax = 0.75;
    gsl_multifit_nlinear_workspace *w = gsl_multifit_nlinear_alloc(
        gsl_multifit_nlinear_trust, &fp, c->n, c->nf);
    gsl_vector *u = gsl_vector_alloc(c->nf);
    if (!w || !u) {
        if (w)
            gsl_multifit_nlinear_free(w);
        if (u)
            gsl_vector_free(u);
        return MF_ENOMEM;
    }
    for (size_t k = 0; k < c->nf; k++) {
        size_t j = c->free_idx[k];
        gsl_vector_set(u, k, to_internal(&c->pb->params[j], p0[j]));
    }
    gsl_multifit_nlinear_fdf fdf = {0};
    fdf.f = gsl_f;
    fdf.df = gsl_df;
    fdf.n = c->n;
    fdf.p = c->nf;
    fdf.params = c;
    gsl_multifit_nlinear_init(u, &fdf, w);
    int info = 0;
    /* a multistart's start (no polish) only has to find its basin: the
     * chi-square it ends at is compared with the others to 1e-8 */
    double xtol = c->opt->xtol, gtol = c->opt->gtol, ftol = c->opt->ftol;
    if (!do_polish) {
        xtol = fmax(xtol, 1e-9);
        gtol = fmax(gtol, 1e-9);
        ftol = fmax(ftol, 1e-12);
    }
    int st = gsl_multifit_nlinear_driver((size_t)max_iter, xtol, gtol, ftol, NULL,
                                         NULL, &info, w);
    size_t niter = gsl_multifit_nlinear_niter(w);
    gsl_vector *x = gsl_multifit_nlinear_position(w);
    set_external(c, x);
    out->chi2 = chi2_at(c, c->p);
    out->gsl_status = st;
    out->info = info;
    out->niter = niter;
    out->trs = name;
    /* GSL_ENOPROG (no step reduces chi-square) or the iteration limit at a
     * minimum reached to machine precision is success; judged by the scaled
     * gradient. */
    out->converged = (st == GSL_SUCCESS) && isfinite(out->chi2);
    gsl_multifit_nlinear_free(w);
    gsl_vector_free(u);
    out->rank = c->nf;
    /* A converged run ends with the Gauss–Newton polish; a run GSL stopped
     * for another reason (the iteration limit, or no progress possible from
     * a start that already was the minimum) counts as converged when the
     * Gauss–Newton step from it would move the parameters by less than
     * 0.1 of their standard errors (no step could improve chi-square
     * there, so the residuals are not smooth below that scale: the optimum
     * is not defined more finely than that); no further steps are taken. */
    if (isfinite(out->chi2)) {
        double chi, gain_se;
        int stationary;
        out->rank = polish(c, &chi, &stationary,
                           out->converged && c->opt->polish && do_polish ? 30 : 0,
                           &gain_se);
        out->chi2 = chi;
        if (!out->converged && (stationary || gain_se <= 1e-2)) {
            out->converged = 1;
            out->info = chi == 0.0 ? 4 : 3;
        }
    }
    return MF_OK;
}

/* ---- global starts --------------------------------------------------- */

static void random_start(struct ctx *c, gsl_rng *rng, double *p)
{
    for (size_t k = 0; k < c->nf; k++) {
        size_t j = c->free_idx[k];
        const mf_lsq_param *q = &c->pb->params[j];
        double x = gsl_rng_uniform(rng);
        if (has_lo(q) && has_hi(q)) {
            if (q->lower > 0 && q->upper / q->lower > 100)
                p[j] = exp(log(q->lower) + x * (log(q->upper) - log(q->lower)));
            else
                p[j] = q->lower + x * (q->upper - q->lower);
        } else {
            double s = q->value != 0 ? q->value : 1.0;
            double v = s * pow(10.0, 2.0 * x - 1.0);
            if (has_lo(q) && v < q->lower)
                v = q->lower + fabs(s) * x;
            if (has_hi(q) && v > q->upper)
                v = q->upper - fabs(s) * x;
            p[j] = v;
        }
    }
}

static double nlopt_obj(unsigned nx, const double *x, double *grad, void *d)
{
    (void)grad;
    struct ctx *c = d;
    double *p = malloc(c->np * sizeof *p);
    if (!p)
        return HUGE_VAL;
    for (size_t j = 0; j < c->np; j++)
        p[j] = c->pb->params[j].value;
    for (unsigned k = 0; k < nx; k++)
        p[c->free_idx[k]] = x[k];
    double v = chi2_at(c, p);
    free(p);
    return isfinite(v) ? v : DBL_MAX;
}

/* Finds a start by DIRECT-L over the bounded box; writes it into p0. */
static int direct_start(struct ctx *c, double *p0, mf_error *err)
{
    nlopt_opt o = nlopt_create(NLOPT_GN_DIRECT_L, (unsigned)c->nf);
    if (!o)
        return mf_fail(err, MF_ENOMEM, "out of memory (NLopt)");
    double *lb = malloc(c->nf * sizeof *lb), *ub = malloc(c->nf * sizeof *ub),
           *x = malloc(c->nf * sizeof *x);
    int rc = MF_OK;
    if (!lb || !ub || !x) {
        rc = mf_fail(err, MF_ENOMEM, "out of memory");
        goto out;
    }
    for (size_t k = 0; k < c->nf; k++) {
        const mf_lsq_param *q = &c->pb->params[c->free_idx[k]];
        if (!has_lo(q) || !has_hi(q)) {
            rc = mf_fail(err, MF_EINVAL,
                         "global search DIRECT-L needs finite bounds on every "
                         "free parameter; '%s' has none",
                         q->name);
            goto out;
        }
        lb[k] = q->lower;
        ub[k] = q->upper;
        x[k] = p0[c->free_idx[k]];
    }
    nlopt_set_lower_bounds(o, lb);
    nlopt_set_upper_bounds(o, ub);
    nlopt_set_min_objective(o, nlopt_obj, c);
    nlopt_set_maxeval(o, c->opt->global_maxeval);
    double fmin;
    nlopt_result nr = nlopt_optimize(o, x, &fmin);
    if (nr > 0 || nr == NLOPT_ROUNDOFF_LIMITED)
        for (size_t k = 0; k < c->nf; k++)
            p0[c->free_idx[k]] = x[k];
out:
    free(lb);
    free(ub);
    free(x);
    nlopt_destroy(o);
    return rc;
}

/* ---- statistics at the solution ------------------------------------- */

/* Inputs:  c    the solved problem (c->p the solution)
 * Outputs: res  values, residuals, chi-square, AIC/BIC, R^2, the
 *               covariance, standard errors and correlations; a parameter
 *               at a bound, or all of them where the covariance is
 *               singular, has estimated[j] 0 (written null, never 0)
 * Returns: nothing; res->status becomes MF_ESINGULAR for a singular
 *          covariance, MF_ENOMEM when memory ran out while estimating it. */
static void finish_stats(struct ctx *c, mf_lsq_result *res)
{
    const mf_lsq_problem *pb = c->pb;
    size_t n = c->n, np = c->np;
    memcpy(res->value, c->p, np * sizeof *c->p);
    double chi2 = chi2_at(c, c->p);
    memcpy(res->resid, c->r, n * sizeof *c->r);
    res->chi2 = chi2;
    res->nfree = c->nf;
    size_t k = c->nf;
    res->redchi = n > k ? chi2 / (double)(n - k) : HUGE_VAL;
    res->aic = mf_aic(chi2 > 0 ? chi2 : DBL_MIN, n, k);
    res->aicc = mf_aicc(chi2 > 0 ? chi2 : DBL_MIN, n, k);
    res->bic = mf_bic(chi2 > 0 ? chi2 : DBL_MIN, n, k);
    res->r2 = pb->tss > 0 ? 1.0 - chi2 / pb->tss : NAN;

    /* Which parameters get a standard error: free and not at a bound. */
    size_t *est = malloc((k ? k : 1) * sizeof *est);
    size_t ne = 0;
    for (size_t q = 0; q < k; q++) {
        size_t j = c->free_idx[q];
        const mf_lsq_param *pp = &pb->params[j];
        double span = (has_lo(pp) && has_hi(pp)) ? pp->upper - pp->lower
                                                 : fabs(c->p[j]) + 1.0;
        double tol = 1e-9 * span;
        res->at_bound[j] = (has_lo(pp) && c->p[j] - pp->lower <= tol) ||
                           (has_hi(pp) && pp->upper - c->p[j] <= tol);
        if (!res->at_bound[j] && est)
            est[ne++] = j;
    }
    memset(res->cov, 0, np * np * sizeof *res->cov);
    memset(res->corr, 0, np * np * sizeof *res->corr);
    memset(res->se, 0, np * sizeof *res->se);
    int singular = 0, oom = 0;
    if (!est || ne == 0 || n < ne) {
        oom = !est;
        singular = ne > 0 || oom;
        goto done;
    }
    double *pcopy = malloc(np * sizeof *pcopy);
    if (!pcopy) {
        singular = oom = 1;
        goto done;
    }
    memcpy(pcopy, c->p, np * sizeof *pcopy);
    double *r0 = malloc(n * sizeof *r0);
    if (!r0 || eval_raw(c, pcopy, c->r) != 0) {
        oom = !r0;
        free(r0);
        free(pcopy);
        singular = 1;
        goto done;
    }
    memcpy(r0, c->r, n * sizeof *r0);
    c->fine = 1;
    int jrc = user_jacobian(c, pcopy, r0);
    c->fine = 0;
    if (jrc != 0) {
        free(r0);
        free(pcopy);
        singular = 1;
        goto done;
    }
    memcpy(c->p, pcopy, np * sizeof *pcopy);
    /* every parameter estimated and no loss: the Jacobian is used in place
     * (nothing reads it after; the next user_jacobian refills it) */
    int inplace = ne == np && c->opt->loss == MF_LOSS_LINEAR;
    gsl_matrix_view Jv = gsl_matrix_view_array(c->Jfull, n, np);
    gsl_matrix *J = inplace ? &Jv.matrix : gsl_matrix_alloc(n, ne);
    gsl_matrix *V = gsl_matrix_alloc(ne, ne);
    gsl_vector *S = gsl_vector_alloc(ne);
    if (!J || !V || !S) {
        singular = oom = 1;
    } else {
        for (size_t i = 0; !inplace && i < n; i++) {
            double dr;
            robust(c, r0[i], &dr);
            for (size_t q = 0; q < ne; q++)
                gsl_matrix_set(J, i, q, c->Jfull[i * np + est[q]] * dr);
        }
        /* J = U S Vᵀ, (JᵀJ)⁻¹ = V S⁻² Vᵀ, on the column-scaled J so that
         * the rank test is not fooled by parameters of different sizes. */
        double *colscale = calloc(ne, sizeof *colscale);
        if (!colscale ||
            scaled_svd(J, V, S, colscale, rank_tol(c), NULL, NULL) < ne) {
            singular = 1;
            oom |= !colscale;
        } else {
            if (!singular) {
                double scale = pb->absolute_sigma ? 1.0 : res->redchi;
                if (n == ne)
                    scale = pb->absolute_sigma ? 1.0 : NAN;
                for (size_t a = 0; a < ne; a++)
                    for (size_t b = 0; b < ne; b++) {
                        double s = 0;
                        for (size_t q = 0; q < ne; q++) {
                            double sq = gsl_vector_get(S, q);
                            s += gsl_matrix_get(V, a, q) *
                                 gsl_matrix_get(V, b, q) / (sq * sq);
                        }
                        s *= scale / (colscale[a] * colscale[b]);
                        res->cov[est[a] * np + est[b]] = s;
                    }
                for (size_t a = 0; a < ne; a++) {
                    double va = res->cov[est[a] * np + est[a]];
                    res->se[est[a]] = va > 0 ? sqrt(va) : 0.0;
                    res->estimated[est[a]] = va > 0;
                }
                for (size_t a = 0; a < ne; a++)
                    for (size_t b = 0; b < ne; b++) {
                        double sa = res->se[est[a]], sb = res->se[est[b]];
                        res->corr[est[a] * np + est[b]] =
                            (sa > 0 && sb > 0)
                                ? res->cov[est[a] * np + est[b]] / (sa * sb)
                                : 0.0;
                    }
            }
        }
        free(colscale);
    }
    if (J && !inplace)
        gsl_matrix_free(J);
    if (V)
        gsl_matrix_free(V);
    if (S)
        gsl_vector_free(S);
    free(r0);
    free(pcopy);
done:
    free(est);
    if (singular) {
        memset(res->cov, 0, np * np * sizeof *res->cov);
        memset(res->se, 0, np * sizeof *res->se);
        memset(res->estimated, 0, np * sizeof *res->estimated);
        if (oom && (res->status == MF_OK || res->status == MF_ESINGULAR)) {
            res->status = MF_ENOMEM; /* not the data's fault: never "singular" */
            snprintf(res->reason, sizeof res->reason,
                     "converged, but out of memory while estimating the covariance");
        } else if (res->status == MF_OK) {
            res->status = MF_ESINGULAR;
            snprintf(res->reason, sizeof res->reason,
                     "converged, but the covariance is singular: some "
                     "parameters cannot be estimated from these data");
        }
    }
}

static const char *info_reason(int info)
{
    switch (info) {
    case 1: return "converged: step smaller than xtol";
    case 2: return "converged: gradient smaller than gtol";
    case 3: return "converged: Gauss-Newton step predicts no further reduction";
    case 4: return "converged: exact fit (zero residuals)";
    default: return "converged";
    }
}

/* Seeded multistart (opt->n_starts random starts inside the bounds, the
 * given start first): the best end point into p0 (best is scratch).  The
 * starts end unpolished (the local phase polishes the best), and stop
 * early once the best minimum has been reached from k = n_starts/4 + 1
 * (at least 2) of them: found again and again from random starts, a better
 * one is unlikely (the stopping rule of Rinnooy Kan & Timmer's multistart,
 * in its simplest form).  MF_OK or MF_ENOMEM. */
static int multistart(struct ctx *c, const mf_lsq_options *opt_in, double *p0, double *best,
                      mf_lsq_result *res, mf_error *err)
{
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    if (!rng)
        return mf_fail(err, MF_ENOMEM, "out of memory");
    gsl_rng_set(rng, opt_in->seed);
    double bestchi = HUGE_VAL;
    double *trial = malloc(c->np * sizeof *trial);
    if (!trial) {
        gsl_rng_free(rng);
        return mf_fail(err, MF_ENOMEM, "out of memory");
    }
    memcpy(best, p0, c->np * sizeof *p0);
    int need = opt_in->n_starts / 4 + 1 > 2 ? opt_in->n_starts / 4 + 1 : 2;
    int hits = 0, used = 0;
    for (int s = 0; s < opt_in->n_starts && hits < need; s++) {
        memcpy(trial, p0, c->np * sizeof *p0);
        if (s > 0)
            random_start(c, rng, trial);
        struct run rr;
        used++;
        if (local_run(c, 0, trial, 200, 0, &rr) != MF_OK || !isfinite(rr.chi2))
            continue;
        double tol = 1e-8 * (bestchi < HUGE_VAL ? bestchi : 0) + 1e-300;
        if (rr.chi2 < bestchi - tol) {
            bestchi = rr.chi2;
            memcpy(best, c->p, c->np * sizeof *best);
            hits = rr.converged;
        } else if (rr.converged && rr.chi2 <= bestchi + tol) {
            hits++;
        }
    }
    memcpy(p0, best, c->np * sizeof *p0);
    free(trial);
    gsl_rng_free(rng);
    res->nstarts = used;
    return MF_OK;
}

/* Gauss-Newton alone from p0 (the polish's steps, at most max_steps):
 * settled when stationary, or a step left that moves no parameter by a
 * tenth of its standard error (local_run's rule), at full rank.
 * Outputs: settled, c->p there and res's status, method (`method`) and
 *          reason set; else c->p back at p0 and res untouched
 * Returns: 1 settled, 0 not. */
static int gauss_newton_alone(struct ctx *c, const double *p0, int max_steps,
                              const char *method, mf_lsq_result *res)
{
    double chi, gain_se;
    int stationary;
    memcpy(c->p, p0, c->np * sizeof *p0);
    size_t rank = polish(c, &chi, &stationary, max_steps, &gain_se);
    if ((stationary || gain_se <= 1e-2) && rank == c->nf && isfinite(chi)) {
        res->status = MF_OK;
        snprintf(res->method, sizeof res->method, "%s", method);
        snprintf(res->reason, sizeof res->reason, "%s", info_reason(chi == 0.0 ? 4 : 3));
        return 1;
    }
    memcpy(c->p, p0, c->np * sizeof *p0);
    return 0;
}

/* The local phase: Gauss-Newton alone from a start in the basin
 * (opt->near), else the ladder of trust-region methods from p0.
 * Inputs:  c the problem; opt_in the options; p0 the start; gname the
 *          global phase's name for the method
 * Outputs: c->p and best the best end point (converged beats not, full
 *          rank beats degenerate, then the lower chi-square); res's
 *          method, status and reason
 * Returns: MF_OK, MF_ENOMEM, or MF_EDOMAIN when no step could be evaluated. */
static int local_phase(struct ctx *c, const mf_lsq_options *opt_in, double *p0, double *best,
                       const char *gname, mf_lsq_result *res, mf_error *err)
{
    int rc;
    struct run r, bestrun = {.chi2 = HUGE_VAL};
    int found = 0;
    int nmeth = opt_in->methods >= 1 ? opt_in->methods : 4;
    if (opt_in->near) {
        /* from inside the basin Gauss-Newton converges in a few steps where
         * the trust region's iterations each pass over the tall Jacobian
         * several times; a point that is not stationary after them goes to
         * the ladder below like any start */
        char method[sizeof res->method];
        snprintf(method, sizeof method, "%sGauss-Newton (SVD)", gname);
        if (gauss_newton_alone(c, p0, 30, method, res)) {
            memcpy(best, c->p, c->np * sizeof *best);
            return MF_OK;
        }
    }
    for (int which = 0; which < nmeth && ladder(which, &(const char *){NULL});
         which++) {
        if ((rc = local_run(c, which, p0, opt_in->max_iter, 1, &r)) != MF_OK) {
            mf_fail(err, rc, "least squares: out of memory");
            return rc;
        }
        res->niter += (int)r.niter;
        /* Better: converged beats not, full rank beats degenerate (a
         * plateau such as BoxBOD's b2 -> infinity), then lower chi-square. */
        int rgood = r.converged && r.rank == c->nf;
        int bgood = bestrun.converged && bestrun.rank == c->nf;
        if (!found || rgood > bgood ||
            (rgood == bgood && (r.converged > bestrun.converged ||
                                (r.converged == bestrun.converged &&
                                 r.chi2 < bestrun.chi2)))) {
            bestrun = r;
            memcpy(best, c->p, c->np * sizeof *best);
            found = 1;
        }
        if (rgood)
            break;
    }
    if (!found)
        return mf_fail(err, MF_EDOMAIN, "least squares: no step could be evaluated");
    memcpy(c->p, best, c->np * sizeof *best);
    snprintf(res->method, sizeof res->method, "%sGSL trust region (%s)", gname,
             bestrun.trs);
    if (bestrun.converged) {
        res->status = MF_OK;
        snprintf(res->reason, sizeof res->reason, "%s",
                 info_reason(bestrun.info));
    } else {
        res->status = MF_ENOCONV;
        if (bestrun.gsl_status == GSL_EMAXITER)
            snprintf(res->reason, sizeof res->reason,
                     "did not converge: iteration limit (%d) reached",
                     opt_in->max_iter);
        else
            snprintf(res->reason, sizeof res->reason,
                     "did not converge: %s",
                     gsl_strerror(bestrun.gsl_status));
    }
    return MF_OK;
}

/* The fit behind mf_lsq_fit: the starts, the trust-region ladder,
 * polish, statistics.
 * Inputs:  pb the problem; opt_in the options (NULL: the defaults)
 * Outputs: res (allocated for pb's sizes) the solution and statistics
 * Returns: MF_OK; MF_EINVAL (a problem res does not fit); MF_ENOCONV
 *          (res->status, the message in err) when no start converged. */
static int lsq_fit_run(const mf_lsq_problem *pb, const mf_lsq_options *opt_in,
               mf_lsq_result *res, mf_error *err)
{
    mf_lsq_options defopt;
    if (!opt_in) {
        mf_lsq_options_default(&defopt);
        opt_in = &defopt;
    }
    if (!pb || !pb->f || !pb->params || pb->np == 0 || pb->n == 0 || !res ||
        res->np != pb->np || res->n != pb->n)
        return mf_fail(err, MF_EINVAL, "least squares: invalid problem");
    struct ctx c = {.pb = pb, .opt = opt_in, .n = pb->n, .np = pb->np};
    res->params = pb->params;
    res->nfev = res->njev = res->niter = 0; /* a reused result starts afresh */
    res->nstarts = 1;
    res->status = MF_OK;
    res->reason[0] = '\0';
    memset(res->at_bound, 0, pb->np * sizeof *res->at_bound);
    memset(res->estimated, 0, pb->np * sizeof *res->estimated);
    for (size_t j = 0; j < pb->np; j++) {
        const mf_lsq_param *q = &pb->params[j];
        if (!isfinite(q->value) ||
            (has_lo(q) && has_hi(q) && !(q->lower < q->upper)) ||
            (has_lo(q) && q->value < q->lower) ||
            (has_hi(q) && q->value > q->upper))
            return mf_fail(err, MF_EINVAL,
                           "parameter '%s': start %g is not inside its bounds "
                           "[%g, %g]",
                           q->name, q->value, q->lower, q->upper);
        if (!q->fixed)
            c.nf++;
    }
    int rc = MF_OK;
    c.free_idx = malloc((c.nf ? c.nf : 1) * sizeof *c.free_idx);
    c.p = malloc(c.np * sizeof *c.p);
    c.r = malloc(c.n * sizeof *c.r);
    /* the differences' residual vectors only where there are differences
     * to take (no analytic Jacobian): four n-vectors a tall problem with
     * its own Jacobian does not need */
    int diff = pb->df == NULL;
    if (diff) {
        c.rp = malloc(c.n * sizeof *c.rp);
        c.rm = malloc(c.n * sizeof *c.rm);
        c.rp2 = malloc(c.n * sizeof *c.rp2);
        c.rm2 = malloc(c.n * sizeof *c.rm2);
    }
    c.Jfull = mf_big_realloc(NULL, c.n * c.np * sizeof *c.Jfull);
    if (c.Jfull)
        memset(c.Jfull, 0, c.n * c.np * sizeof *c.Jfull);
    double *p0 = malloc(c.np * sizeof *p0), *best = malloc(c.np * sizeof *best);
    if (!c.free_idx || !c.p || !c.r || (diff && (!c.rp || !c.rm || !c.rp2 || !c.rm2)) ||
        !c.Jfull || !p0 || !best) {
        rc = mf_fail(err, MF_ENOMEM, "least squares: out of memory");
        goto out;
    }
    for (size_t j = 0, k = 0; j < c.np; j++) {
        p0[j] = pb->params[j].value;
        if (!pb->params[j].fixed)
            c.free_idx[k++] = j;
    }
    memcpy(c.p, p0, c.np * sizeof *p0); /* fixed parameters stay as given */
    if (eval_raw(&c, p0, c.r) != 0) {
        rc = mf_fail(err, MF_EDOMAIN,
                     "least squares: the model cannot be evaluated at the "
                     "starting values (non-finite residuals)");
        goto out;
    }
    if (c.nf == 0) {
        memcpy(c.p, p0, c.np * sizeof *p0);
        snprintf(res->method, sizeof res->method, "evaluation (all fixed)");
        snprintf(res->reason, sizeof res->reason, "no free parameters");
        finish_stats(&c, res);
        goto out;
    }
    if (c.n < c.nf) {
        rc = mf_fail(err, MF_EINVAL,
                     "least squares: %zu data points cannot determine %zu "
                     "free parameters",
                     c.n, c.nf);
        goto out;
    }

    /* A linear model: Gauss-Newton from the start lands on the minimum in
     * one step (the polish's truncated SVD), a second confirms it; the
     * trust region's iterations would only repeat that at the cost of many
     * passes over a tall Jacobian. */
    int bounded = 0;
    for (size_t k = 0; k < c.nf; k++)
        bounded |= has_lo(&pb->params[c.free_idx[k]]) || has_hi(&pb->params[c.free_idx[k]]);
    /* what does not settle (a near-exact fit, whose chi-square is
     * rounding) goes the general way below from the start */
    if (pb->linear && !bounded && opt_in->loss == MF_LOSS_LINEAR &&
        opt_in->global == MF_GLOBAL_NONE &&
        gauss_newton_alone(&c, p0, 3, "linear least squares (Gauss-Newton, SVD)", res)) {
        finish_stats(&c, res);
        goto out;
    }

    /* Global phase: choose the start. */
    const char *gname = "";
    if (opt_in->global == MF_GLOBAL_DIRECT) {
        if ((rc = direct_start(&c, p0, err)) != MF_OK)
            goto out;
        gname = "DIRECT-L (NLopt), then ";
    } else if (opt_in->global == MF_GLOBAL_MULTISTART && opt_in->n_starts > 1) {
        if ((rc = multistart(&c, opt_in, p0, best, res, err)) != MF_OK)
            goto out;
        gname = "multistart, then ";
    }

    if ((rc = local_phase(&c, opt_in, p0, best, gname, res, err)) != MF_OK)
        goto out;
    finish_stats(&c, res);
out:
    res->nfev = c.nfev;
    res->njev = c.njev;
    free(c.free_idx);
    free(c.p);
    free(c.r);
    free(c.rp);
    free(c.rm);
    free(c.rp2);
    free(c.rm2);
    free(c.Jfull);
    free(p0);
    free(best);
    return rc != MF_OK ? rc : res->status;
}

/* GSL's handler is off inside (matfit/guard.h). */
int mf_lsq_fit(const mf_lsq_problem *pb, const mf_lsq_options *opt_in,
               mf_lsq_result *res, mf_error *err)
{
    MF_GUARD_BEGIN;
    int rc = lsq_fit_run(pb, opt_in, res, err);
    MF_GUARD_END;
    return rc;
}

int mf_lsq_fit_thinned(const mf_lsq_problem *pb, const mf_lsq_problem *thin, size_t stride,
                       const mf_lsq_options *opt, mf_lsq_result *res, mf_error *err)
{
    if (!thin || stride <= 1)
        return mf_lsq_fit(pb, opt, res, err);
    assert(thin->np == pb->np && thin->params == pb->params);
    mf_lsq_options o;
    if (opt)
        o = *opt;
    else
        mf_lsq_options_default(&o);
    mf_lsq_result *rs = mf_lsq_result_alloc(thin->n, thin->np);
    mf_lsq_param *par = malloc(pb->np * sizeof *par);
    if (!rs || !par) {
        mf_lsq_result_free(rs);
        free(par);
        return mf_fail(err, MF_ENOMEM, "least squares: out of memory");
    }
    int rc = mf_lsq_fit(thin, &o, rs, err);
    if (mf_lsq_ran(rc)) {
        /* every row from the thinned copy's end point */
        memcpy(par, pb->params, pb->np * sizeof *par);
        for (size_t k = 0; k < pb->np; k++)
            par[k].value = rs->value[k];
        mf_lsq_problem full = *pb;
        full.params = par;
        o.global = MF_GLOBAL_NONE;
        o.near = 1;
        rc = mf_lsq_fit(&full, &o, res, err);
        res->params = pb->params; /* the names and the given starts */
        if (mf_lsq_ran(rc)) {
            /* both stages named; where the first's name leaves no room,
             * a shorter form (never a name cut off) */
            char m[sizeof res->method];
            if ((size_t)snprintf(m, sizeof m, "%s on 1 row in %zu; every row: %s", rs->method,
                                 stride, res->method) >= sizeof m)
                snprintf(m, sizeof m, "%s on 1 row in %zu; every row: %s",
                         rs->nstarts > 1 ? "multistart" : "a fit", stride, res->method);
            memcpy(res->method, m, sizeof m);
            res->nstarts = rs->nstarts;
            res->nfev += rs->nfev;
            res->njev += rs->njev;
            res->niter += rs->niter;
        }
    }
    mf_lsq_result_free(rs);
    free(par);
    return rc;
}

int mf_lsq_ran(int rc)
{
    return rc == MF_OK || rc == MF_ENOCONV || rc == MF_ESINGULAR;
}
