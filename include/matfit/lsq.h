/* matfit — the one least-squares API every fit uses.
 *
 * A problem is a residual function r(p) of n residuals in np parameters
 * (each with a name, unit, start, bounds and a fixed flag), optionally with
 * its analytic Jacobian.  GSL's trust-region Levenberg–Marquardt
 * (gsl_multifit_nlinear) does the local work, bounds are honoured by the
 * smooth MINUIT/lmfit transformation, and global starts come from seeded
 * multistart or NLopt's DIRECT-L inside the bounds.
 *
 * The result carries what a fit report needs: values, standard errors,
 * covariance and correlation (scaled by the reduced chi-square as lmfit and
 * scipy do, unscaled when the residuals carry true sigmas), chi-square,
 * reduced chi-square, R², AIC, AICc, BIC, evaluation counts, and whether and
 * why it converged.  A fit that did not converge, or whose covariance is
 * singular, says so in `status`; callers never print its parameters as if
 * they were fine.
 */
#ifndef MATFIT_LSQ_H
#define MATFIT_LSQ_H

#include <stddef.h>
#include "matfit/error.h"

#ifdef __cplusplus
extern "C" {
#endif

/* r[i], i < n.  Non-zero return: p is outside the model's domain. */
typedef int (*mf_lsq_residual_fn)(const double *p, double *r, void *data);
/* J[i*np + k] = d r[i] / d p[k] for every parameter, fixed ones included. */
typedef int (*mf_lsq_jacobian_fn)(const double *p, double *J, void *data);

typedef struct mf_lsq_param {
    const char *name;
    const char *unit;   /* "" for dimensionless */
    double value;       /* start */
    double lower;       /* -HUGE_VAL for none */
    double upper;       /* +HUGE_VAL for none */
    int fixed;
} mf_lsq_param;

/* Sets a free, unbounded parameter. */
mf_lsq_param mf_lsq_par(const char *name, const char *unit, double start);
mf_lsq_param mf_lsq_par_bounded(const char *name, const char *unit,
                                double start, double lower, double upper);

enum mf_lsq_loss { MF_LOSS_LINEAR = 0, MF_LOSS_SOFT_L1, MF_LOSS_HUBER };
enum mf_lsq_global {
    MF_GLOBAL_NONE = 0,
    MF_GLOBAL_MULTISTART, /* n_starts seeded random starts in the bounds */
    MF_GLOBAL_DIRECT      /* NLopt DIRECT-L on chi-square, then GSL */
};

typedef struct mf_lsq_problem {
    size_t n;
    size_t np;
    const mf_lsq_param *params;
    mf_lsq_residual_fn f;
    mf_lsq_jacobian_fn df; /* NULL: central differences */
    void *data;
    int absolute_sigma;    /* residuals are divided by true sigmas */
    double tss;            /* sum of squares about the mean, for R² (0: none) */
    int linear;            /* the residuals are affine in the parameters: with
                            * no bound, loss or global phase, the minimum is
                            * one Gauss-Newton step, taken without the trust
                            * region (and checked stationary) */
} mf_lsq_problem;

typedef struct mf_lsq_options {
    int max_iter;          /* per local run; default 1000 */
    double xtol, gtol, ftol;
    int loss;              /* enum mf_lsq_loss */
    double f_scale;        /* residual scale of the robust loss */
    int global;            /* enum mf_lsq_global */
    int n_starts;          /* multistart: number of starts (default 20) */
    unsigned long seed;    /* multistart seed */
    int global_maxeval;    /* DIRECT: chi-square evaluations (default 4000) */
    int polish;            /* Gauss–Newton polish of a converged run (1) */
    int methods;           /* trust-region methods to try in turn (1–4, 4) */
    int near;              /* the start is in the minimum's basin already (a
                            * search on a thinned copy found it): Gauss-Newton
                            * steps alone, the trust region only if they do
                            * not reach a stationary point (0) */
} mf_lsq_options;

/* Fills *o with the defaults (1000 iterations, 20 starts, every method). */
void mf_lsq_options_default(mf_lsq_options *opt);

typedef struct mf_lsq_result {
    size_t n, np, nfree;
    double *value;      /* [np] */
    double *se;         /* [np] standard errors (0 for fixed / at bound) */
    double *cov;        /* [np*np] */
    double *corr;       /* [np*np] */
    double *resid;      /* [n] residuals at the solution */
    int *at_bound;      /* [np] */
    int *estimated;     /* [np] 1 when a standard error was computed */
    const mf_lsq_param *params; /* the problem's, for names and units */
    double chi2, redchi, r2, aic, aicc, bic;
    int nfev, njev, niter, nstarts;
    int status;         /* MF_OK, MF_ENOCONV or MF_ESINGULAR */
    char method[96];
    char reason[160];
} mf_lsq_result;

/* A multistart's search for the basin needs the curve's shape, not every
 * sample: a fit of more rows than this searches on a thinned copy (every
 * mf_lsq_search_stride(n)-th row) and fits the whole recording from the
 * best start found, saying so in its method. */
#define MF_LSQ_SEARCH_ROWS 5000
/* The stride that thins n rows to at most MF_LSQ_SEARCH_ROWS (1: none). */
size_t mf_lsq_search_stride(size_t n);
/* pb fitted from where opt's fit of `thin` ended: thin is the same model
 * and parameters over a copy of pb's rows thinned to 1 in `stride` (the
 * caller's, as mf_lsq_search_stride gives it), where the global phase and
 * the trust region see the curve's shape at a fraction of the cost; pb
 * then runs on every row by Gauss-Newton from there (opt->near), so the
 * estimate and its errors are every row's.  thin NULL or stride 1: plain
 * mf_lsq_fit.  res as mf_lsq_fit fills it, its method naming both stages,
 * its starts and evaluations both stages'; pb->params (the given starts)
 * unchanged.  Returns: as mf_lsq_fit (a failure of the thinned stage is
 * the result's). */
int mf_lsq_fit_thinned(const mf_lsq_problem *pb, const mf_lsq_problem *thin, size_t stride,
                       const mf_lsq_options *opt, mf_lsq_result *res, mf_error *err);

/* A result for n residuals and np parameters, owned by the caller
 * (mf_lsq_result_free); NULL when out of memory. */
mf_lsq_result *mf_lsq_result_alloc(size_t n, size_t np);
void mf_lsq_result_free(mf_lsq_result *res);

/* Returns res->status, or MF_EINVAL / MF_EDOMAIN / MF_ENOMEM with a message
 * when the problem cannot be started.  The caller owns pb and res; res holds
 * the outcome whenever mf_lsq_ran(rc). */
int mf_lsq_fit(const mf_lsq_problem *pb, const mf_lsq_options *opt,
               mf_lsq_result *res, mf_error *err);
/* Non-zero when mf_lsq_fit's return says the fit ran (res holds its
 * outcome: converged, or flagged MF_ENOCONV / MF_ESINGULAR), zero when it
 * could not run (the error says why).  The one place that tells the two
 * apart, so that callers do not list codes. */
int mf_lsq_ran(int rc);

/* Information criteria from chi-square, n points and k free parameters
 * (lmfit's definitions: AIC = n ln(chi2/n) + 2k, BIC = n ln(chi2/n) + k ln n,
 * AICc = AIC + 2k(k+1)/(n-k-1)). */
double mf_aic(double chi2, size_t n, size_t k);
double mf_aicc(double chi2, size_t n, size_t k);
double mf_bic(double chi2, size_t n, size_t k);

/* Sum of squares of y (weights w or NULL) about its (weighted) mean. */
double mf_lsq_tss(const double *y, const double *w, size_t n);

#ifdef __cplusplus
}
#endif

#endif
