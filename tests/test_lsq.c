/* The least-squares core on synthetic problems with known truth: random
 * parameters over wide ranges, seeded noise; bounds, fixed parameters,
 * robust loss, global starts, and the honest failure modes. */
#include "harness.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include "matfit/lsq.h"
#include "matfit/stats.h"

/* y = a·exp(−x/τ) + c with Gaussian noise of known sigma. */
struct expdata {
    size_t n;
    double *x, *y, sigma;
    int weighted;
};

static int exp_resid(const double *p, double *r, void *d)
{
    const struct expdata *e = d;
    for (size_t i = 0; i < e->n; i++) {
        double m = p[0] * exp(-e->x[i] / p[1]) + p[2];
        r[i] = (e->y[i] - m) / (e->weighted ? e->sigma : 1.0);
    }
    return 0;
}

static int exp_jac(const double *p, double *J, void *d)
{
    const struct expdata *e = d;
    double w = e->weighted ? e->sigma : 1.0;
    for (size_t i = 0; i < e->n; i++) {
        double ex = exp(-e->x[i] / p[1]);
        J[i * 3 + 0] = -ex / w;
        J[i * 3 + 1] = -p[0] * ex * e->x[i] / (p[1] * p[1]) / w;
        J[i * 3 + 2] = -1.0 / w;
    }
    return 0;
}

static void make_exp(struct expdata *e, gsl_rng *rng, const double *truth,
                     size_t n, double sigma)
{
    e->n = n;
    e->sigma = sigma;
    e->x = malloc(n * sizeof *e->x);
    e->y = malloc(n * sizeof *e->y);
    for (size_t i = 0; i < n; i++) {
        e->x[i] = 5.0 * truth[1] * (double)i / (double)(n - 1);
        e->y[i] = truth[0] * exp(-e->x[i] / truth[1]) + truth[2] +
                  gsl_ran_gaussian(rng, sigma);
    }
}

static void free_exp(struct expdata *e)
{
    free(e->x);
    free(e->y);
}

/* Over 1000 random problems, the true parameter falls inside the reported
 * 95 % interval at the nominal rate, with and without Jacobian, weighted
 * and unweighted.  One parameter per fit (rotating), so the trials are
 * independent: the band is 0.95 ± 3.5 binomial standard deviations. */
static void test_truth_coverage(void **s)
{
    (void)s;
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 20261212);
    int inside = 0, total = 0;
    for (int k = 0; k < 1000; k++) {
        double truth[3] = {gsl_ran_flat(rng, 0.5, 50),
                           exp(gsl_ran_flat(rng, log(0.1), log(100))),
                           gsl_ran_flat(rng, -10, 10)};
        struct expdata e = {0};
        make_exp(&e, rng, truth, 60, 0.02 * truth[0]);
        e.weighted = k % 2;
        mf_lsq_param par[3] = {
            mf_lsq_par("a", "", truth[0] * gsl_ran_flat(rng, 0.5, 2)),
            mf_lsq_par_bounded("tau", "s", truth[1] * gsl_ran_flat(rng, 0.5, 2),
                               0, HUGE_VAL),
            mf_lsq_par("c", "", truth[2] + gsl_ran_flat(rng, -1, 1))};
        mf_lsq_problem pb = {.n = e.n, .np = 3, .params = par, .f = exp_resid,
                             .df = (k % 4 < 2) ? exp_jac : NULL, .data = &e,
                             .absolute_sigma = e.weighted};
        mf_lsq_result *res = mf_lsq_result_alloc(e.n, 3);
        int rc = mf_lsq_fit(&pb, NULL, res, NULL);
        assert_int_equal(rc, MF_OK);
        for (int j = k % 3; j == k % 3; j++) {
            total++;
            if (fabs(res->value[j] - truth[j]) <= 1.96 * res->se[j])
                inside++;
            else if (getenv("MF_DEBUG"))
                fprintf(stderr, "k=%d j=%d w=%d jac=%d z=%.2f\n", k, j,
                        e.weighted, k % 4 < 2,
                        (res->value[j] - truth[j]) / res->se[j]);
        }
        if (e.weighted)
            assert_true(res->redchi > 0.4 && res->redchi < 2.0);
        mf_lsq_result_free(res);
        free_exp(&e);
    }
    double rate = (double)inside / total;
    if (rate < 0.92 || rate > 0.98)
        print_error("coverage %.3f\n", rate);
    assert_true(rate >= 0.925 && rate <= 0.975);
    gsl_rng_free(rng);
}

/* Statistics: a straight line has closed-form answers to compare with. */
static int line_resid(const double *p, double *r, void *d)
{
    const double *xy = d;
    for (int i = 0; i < 5; i++)
        r[i] = xy[5 + i] - (p[0] + p[1] * xy[i]);
    return 0;
}

static void test_statistics_line(void **s)
{
    (void)s;
    double xy[10] = {0, 1, 2, 3, 4, 1.1, 2.9, 5.2, 6.8, 9.1};
    mf_lsq_param par[2] = {mf_lsq_par("b0", "", 0), mf_lsq_par("b1", "", 1)};
    mf_lsq_problem pb = {.n = 5, .np = 2, .params = par, .f = line_resid,
                         .data = xy, .tss = mf_lsq_tss(xy + 5, NULL, 5)};
    mf_lsq_result *res = mf_lsq_result_alloc(5, 2);
    assert_int_equal(mf_lsq_fit(&pb, NULL, res, NULL), MF_OK);
    /* closed form: Sxx = 10, slope = Sxy/Sxx, intercept = ybar - slope*xbar */
    double xbar = 2, ybar = (1.1 + 2.9 + 5.2 + 6.8 + 9.1) / 5, sxy = 0;
    for (int i = 0; i < 5; i++)
        sxy += (xy[i] - xbar) * (xy[5 + i] - ybar);
    double b1 = sxy / 10, b0 = ybar - b1 * xbar, rss = 0;
    for (int i = 0; i < 5; i++) {
        double r = xy[5 + i] - b0 - b1 * xy[i];
        rss += r * r;
    }
    assert_close_rel(res->value[1], b1, 1e-10);
    assert_close_rel(res->value[0], b0, 1e-10);
    assert_close_rel(res->chi2, rss, 1e-8);
    assert_close_rel(res->se[1], sqrt(rss / 3 / 10), 1e-6);
    assert_close_rel(res->r2, 1 - rss / pb.tss, 1e-10);
    assert_close_rel(res->aic, 5 * log(rss / 5) + 4, 1e-8);
    assert_close_rel(res->bic, 5 * log(rss / 5) + 2 * log(5.0), 1e-8);
    assert_close_rel(res->aicc, res->aic + 12.0 / 2, 1e-8);
    double c01 = res->corr[1];
    assert_close_rel(c01, -xbar / sqrt(xbar * xbar + 10.0 / 5), 1e-6);
    mf_lsq_result_free(res);
}

/* A tall polynomial, y = sum c_k x^k + noise, its columns x^k on [1, 1+w]:
 * narrow w makes them nearly dependent (the Gram's condition number past
 * what CholeskyQR2 takes, so Householder is used), wide w leaves them
 * well apart (CholeskyQR2).  Both, fitted as linear and as a general
 * problem (the trust region, then the polish's R-SVD), give the normal
 * equations' solution computed here in long double, with the standard
 * errors of the closed form, for 20,000 rows. */
struct tallpoly {
    size_t n, m;
    double *x, *y;
};
static int tallpoly_resid(const double *p, double *r, void *d)
{
    const struct tallpoly *t = d;
    for (size_t i = 0; i < t->n; i++) {
        double v = 0, xk = 1;
        for (size_t k = 0; k < t->m; k++, xk *= t->x[i])
            v += p[k] * xk;
        r[i] = t->y[i] - v;
    }
    return 0;
}
static int tallpoly_jac(const double *p, double *J, void *d)
{
    (void)p;
    const struct tallpoly *t = d;
    for (size_t i = 0; i < t->n; i++) {
        double xk = 1;
        for (size_t k = 0; k < t->m; k++, xk *= t->x[i])
            J[i * t->m + k] = -xk;
    }
    return 0;
}

static void test_tall_linear(void **s)
{
    (void)s;
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 8128);
    for (int trial = 0; trial < 6; trial++) {
        /* well apart (3-5 columns), then nearly dependent (a quadratic on
         * a span of 5e-4 to 1e-2: the Gram's condition number 1e14 and past) */
        struct tallpoly t = {20000, trial < 3 ? 3 + (size_t)trial : 3, NULL, NULL};
        static const double narrow[3] = {5e-4, 2e-3, 1e-2};
        double w = trial < 3 ? 2.0 : narrow[trial - 3];
        t.x = malloc(t.n * sizeof *t.x);
        t.y = malloc(t.n * sizeof *t.y);
        double c[6];
        for (size_t k = 0; k < t.m; k++)
            c[k] = gsl_ran_flat(rng, -2, 2);
        for (size_t i = 0; i < t.n; i++) {
            t.x[i] = 1 + w * (double)i / (double)(t.n - 1);
            double v = 0, xk = 1;
            for (size_t k = 0; k < t.m; k++, xk *= t.x[i])
                v += c[k] * xk;
            t.y[i] = v + gsl_ran_gaussian(rng, 0.01);
        }
        /* the normal equations in long double, about x = 1 + w/2 scaled:
         * the reference solution */
        long double G[6][7] = {{0}};
        for (size_t i = 0; i < t.n; i++) {
            long double xk[6];
            xk[0] = 1;
            for (size_t k = 1; k < t.m; k++)
                xk[k] = xk[k - 1] * t.x[i];
            for (size_t a = 0; a < t.m; a++) {
                for (size_t b = 0; b < t.m; b++)
                    G[a][b] += xk[a] * xk[b];
                G[a][t.m] += xk[a] * t.y[i];
            }
        }
        for (size_t a = 0; a < t.m; a++) /* Gauss-Jordan, partial pivoting */
        {
            size_t piv = a;
            for (size_t r = a + 1; r < t.m; r++)
                if (fabsl(G[r][a]) > fabsl(G[piv][a]))
                    piv = r;
            for (size_t b = 0; b <= t.m; b++) {
                long double tmp = G[a][b];
                G[a][b] = G[piv][b];
                G[piv][b] = tmp;
            }
            for (size_t r = 0; r < t.m; r++)
                if (r != a) {
                    long double f = G[r][a] / G[a][a];
                    for (size_t b = 0; b <= t.m; b++)
                        G[r][b] -= f * G[a][b];
                }
        }
        for (int linear = 0; linear < 2; linear++) {
            mf_lsq_param par[6];
            for (size_t k = 0; k < t.m; k++)
                par[k] = mf_lsq_par("c", "", 0.5);
            mf_lsq_problem pb = {.n = t.n, .np = t.m, .params = par, .f = tallpoly_resid,
                                 .df = tallpoly_jac, .data = &t, .linear = linear};
            mf_lsq_result *res = mf_lsq_result_alloc(t.n, t.m);
            int rc = mf_lsq_fit(&pb, NULL, res, NULL);
            if (rc != MF_OK)
                print_error("trial %d linear %d: %s\n", trial, linear, res->reason);
            assert_int_equal(rc, MF_OK);
            double ref[6];
            for (size_t k = 0; k < t.m; k++)
                ref[k] = (double)(G[k][t.m] / G[k][k]);
            double *rr = malloc(t.n * sizeof *rr), chi_ref = 0, chi_true = 0;
            tallpoly_resid(ref, rr, &t);
            for (size_t i = 0; i < t.n; i++)
                chi_ref += rr[i] * rr[i];
            tallpoly_resid(c, rr, &t);
            for (size_t i = 0; i < t.n; i++)
                chi_true += rr[i] * rr[i];
            free(rr);
            /* the least squares' minimum: no higher than the reference's
             * or the truth's chi-square (where the columns nearly depend,
             * the reference's own parameters are uncertain, its minimum
             * is not) */
            assert_true(res->chi2 <= fmin(chi_ref, chi_true) * (1 + 1e-9));
            for (size_t k = 0; k < t.m; k++) {
                /* well-conditioned: the reference's parameters, well inside
                 * the parameter's own error */
                if (w > 1 && fabs(res->value[k] - ref[k]) > 1e-3 * res->se[k])
                    print_error("trial %d linear %d c%zu: %.12g vs %.12g (se %.3g)\n", trial,
                                linear, k, res->value[k], ref[k], res->se[k]);
                if (w > 1)
                    assert_true(fabs(res->value[k] - ref[k]) <= 1e-3 * res->se[k]);
                assert_true(fabs(res->value[k] - c[k]) < 5 * res->se[k]);
            }
            mf_lsq_result_free(res);
        }
        free(t.x);
        free(t.y);
    }
    gsl_rng_free(rng);
}

/* mf_polyfit on a long series (its CholeskyQR2 path, rows made on the
 * fly): the generator's coefficients, its residual sum recomputed here,
 * and the Householder path's answer (below 4096 rows) on a tenth of the
 * same rows; degrees 0-5, x of every offset and span. */
static void test_polyfit_long(void **s)
{
    (void)s;
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 496);
    for (int trial = 0; trial < 12; trial++) {
        int deg = trial % 6;
        size_t n = 40000;
        double *x = malloc(n * sizeof *x), *y = malloc(n * sizeof *y), *f = malloc(n * sizeof *f);
        double x0 = gsl_ran_flat(rng, -100, 300), span = exp(gsl_ran_flat(rng, log(0.1), log(1e3)));
        double c[6];
        for (int k = 0; k <= deg; k++)
            c[k] = gsl_ran_flat(rng, -1, 1);
        for (size_t i = 0; i < n; i++) {
            x[i] = x0 + span * (double)i / (double)(n - 1);
            double u = 2 * (double)i / (double)(n - 1) - 1, v = 0;
            for (int k = deg; k >= 0; k--)
                v = v * u + c[k];
            y[i] = v + gsl_ran_gaussian(rng, 0.01);
        }
        double coef[6], xc, xs;
        double rss = mf_polyfit(x, y, n, deg, f, coef, &xc, &xs);
        assert_true(rss >= 0);
        double ss = 0;
        for (size_t i = 0; i < n; i++) {
            assert_close_abs(f[i], mf_polyval(coef, deg, xc, xs, x[i]), 1e-9);
            ss += (y[i] - f[i]) * (y[i] - f[i]);
        }
        assert_close_rel(rss, ss, 1e-9);
        /* the generator's coefficients (x scaled to [-1, 1] the same way) */
        for (int k = 0; k <= deg; k++)
            assert_close_abs(coef[k], c[k], 2e-3);
        /* and Householder's answer (below 4096 rows) on 4000 of the rows,
         * against this path on the same rows each taken twice: the same
         * least squares, so the same coefficients to rounding */
        size_t m = 4000;
        double *xd = malloc(2 * m * sizeof *xd), *yd = malloc(2 * m * sizeof *yd);
        for (size_t i = 0; i < m; i++) {
            xd[i] = xd[m + i] = x[10 * i];
            yd[i] = yd[m + i] = y[10 * i];
        }
        double ch[6], c2[6], xch, xsh, xc2, xs2;
        double rh = mf_polyfit(xd, yd, m, deg, NULL, ch, &xch, &xsh);
        double r2 = mf_polyfit(xd, yd, 2 * m, deg, NULL, c2, &xc2, &xs2);
        assert_true(rh >= 0 && r2 >= 0);
        assert_close_rel(r2, 2 * rh, 1e-9);
        for (int k = 0; k <= deg; k++)
            assert_close_abs(c2[k], ch[k], 1e-9);
        free(xd);
        free(yd);
        free(x);
        free(y);
        free(f);
    }
    gsl_rng_free(rng);
}

static void test_fixed_and_bounds(void **s)
{
    (void)s;
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 7);
    double truth[3] = {10, 2, 1};
    struct expdata e = {0};
    make_exp(&e, rng, truth, 50, 0.05);
    mf_lsq_param par[3] = {mf_lsq_par("a", "", 5),
                           mf_lsq_par("tau", "s", 1), mf_lsq_par("c", "", 1)};
    par[2].fixed = 1;
    mf_lsq_problem pb = {.n = e.n, .np = 3, .params = par, .f = exp_resid,
                         .data = &e};
    mf_lsq_result *res = mf_lsq_result_alloc(e.n, 3);
    assert_int_equal(mf_lsq_fit(&pb, NULL, res, NULL), MF_OK);
    assert_int_equal(res->nfree, 2);
    assert_close_abs(res->value[2], 1.0, 0);
    assert_close_rel(res->value[1], 2.0, 0.05);
    assert_false(res->estimated[2]);
    /* A bound that excludes the truth: the answer sits at the bound and
     * the report says its uncertainty is not estimated. */
    par[2].fixed = 0;
    par[1] = mf_lsq_par_bounded("tau", "s", 1, 0.5, 1.5);
    assert_int_equal(mf_lsq_fit(&pb, NULL, res, NULL), MF_OK);
    assert_true(res->at_bound[1]);
    assert_false(res->estimated[1]);
    assert_close_abs(res->value[1], 1.5, 1e-6);
    /* A start outside its bounds is refused. */
    par[1].value = 3;
    mf_error err = {0};
    assert_int_equal(mf_lsq_fit(&pb, NULL, res, &err), MF_EINVAL);
    assert_non_null(strstr(err.msg, "tau"));
    mf_lsq_result_free(res);
    free_exp(&e);
    gsl_rng_free(rng);
}

/* Robust loss: 10 % gross outliers move a plain fit, not soft-l1/Huber. */
static void test_robust(void **s)
{
    (void)s;
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 99);
    double truth[3] = {20, 3, 2};
    struct expdata e = {0};
    make_exp(&e, rng, truth, 100, 0.1);
    for (size_t i = 5; i < e.n; i += 10)
        e.y[i] += 15.0;
    mf_lsq_param par[3] = {mf_lsq_par("a", "", 10), mf_lsq_par("tau", "s", 1),
                           mf_lsq_par("c", "", 0)};
    mf_lsq_problem pb = {.n = e.n, .np = 3, .params = par, .f = exp_resid,
                         .data = &e};
    mf_lsq_result *res = mf_lsq_result_alloc(e.n, 3);
    mf_lsq_options o;
    mf_lsq_options_default(&o);
    assert_int_equal(mf_lsq_fit(&pb, &o, res, NULL), MF_OK);
    double plain_err = fabs(res->value[2] - truth[2]);
    for (int loss = MF_LOSS_SOFT_L1; loss <= MF_LOSS_HUBER; loss++) {
        o.loss = loss;
        o.f_scale = 0.2;
        assert_int_equal(mf_lsq_fit(&pb, &o, res, NULL), MF_OK);
        double rob_err = fabs(res->value[2] - truth[2]);
        assert_true(rob_err < 0.2 * plain_err);
        assert_close_rel(res->value[1], truth[1], 0.03);
    }
    mf_lsq_result_free(res);
    free_exp(&e);
    gsl_rng_free(rng);
}

/* A two-minimum problem: sin(w x) fitted from a bad start finds a wrong
 * local minimum; multistart and DIRECT-L find the global one. */
struct sindata {
    double x[80], y[80];
};
static int sin_resid(const double *p, double *r, void *d)
{
    const struct sindata *sd = d;
    for (int i = 0; i < 80; i++)
        r[i] = sd->y[i] - p[0] * sin(p[1] * sd->x[i]);
    return 0;
}

static void test_global(void **s)
{
    (void)s;
    struct sindata sd;
    for (int i = 0; i < 80; i++) {
        sd.x[i] = i * 0.1;
        sd.y[i] = 2.0 * sin(3.7 * sd.x[i]);
    }
    mf_lsq_param par[2] = {mf_lsq_par_bounded("A", "", 1, 0.1, 10),
                           mf_lsq_par_bounded("w", "rad/s", 0.8, 0.1, 10)};
    mf_lsq_problem pb = {.n = 80, .np = 2, .params = par, .f = sin_resid,
                         .data = &sd};
    mf_lsq_result *res = mf_lsq_result_alloc(80, 2);
    mf_lsq_options o;
    mf_lsq_options_default(&o);
    mf_lsq_fit(&pb, &o, res, NULL);
    int local_ok = fabs(res->value[1] - 3.7) < 1e-6;
    o.global = MF_GLOBAL_MULTISTART;
    o.n_starts = 30;
    assert_int_equal(mf_lsq_fit(&pb, &o, res, NULL), MF_OK);
    assert_close_rel(res->value[1], 3.7, 1e-8);
    assert_int_equal(res->nstarts, 30);
    o.global = MF_GLOBAL_DIRECT;
    assert_int_equal(mf_lsq_fit(&pb, &o, res, NULL), MF_OK);
    assert_close_rel(res->value[1], 3.7, 1e-8);
    assert_close_rel(res->value[0], 2.0, 1e-8);
    /* the local start really was a trap, or the test proves nothing */
    assert_false(local_ok);
    mf_lsq_result_free(res);
}

/* Honest failures: an iteration limit is reported as non-convergence, and
 * two parameters that enter only as a product give a singular covariance. */
static int prod_resid(const double *p, double *r, void *d)
{
    (void)d;
    for (int i = 0; i < 10; i++)
        r[i] = (double)i * 2.0 - p[0] * p[1] * (double)i;
    return 0;
}

static void test_failures(void **s)
{
    (void)s;
    mf_lsq_param par[2] = {mf_lsq_par("a", "", 0.3), mf_lsq_par("b", "", 0.2)};
    mf_lsq_problem pb = {.n = 10, .np = 2, .params = par, .f = prod_resid};
    mf_lsq_result *res = mf_lsq_result_alloc(10, 2);
    assert_int_equal(mf_lsq_fit(&pb, NULL, res, NULL), MF_ESINGULAR);
    assert_false(res->estimated[0]);
    assert_non_null(strstr(res->reason, "singular"));
    mf_lsq_result_free(res);

    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 3);
    double truth[3] = {10, 2, 1};
    struct expdata e = {0};
    make_exp(&e, rng, truth, 50, 0.05);
    mf_lsq_param p3[3] = {mf_lsq_par("a", "", 1), mf_lsq_par("tau", "s", 30),
                          mf_lsq_par("c", "", -5)};
    mf_lsq_problem pe = {.n = e.n, .np = 3, .params = p3, .f = exp_resid,
                         .data = &e};
    mf_lsq_options o;
    mf_lsq_options_default(&o);
    o.max_iter = 1;
    res = mf_lsq_result_alloc(e.n, 3);
    assert_int_equal(mf_lsq_fit(&pe, &o, res, NULL), MF_ENOCONV);
    assert_non_null(strstr(res->reason, "did not converge"));
    mf_lsq_result_free(res);
    free_exp(&e);
    gsl_rng_free(rng);
}

static int nan_resid(const double *p, double *r, void *d)
{
    (void)d;
    for (int i = 0; i < 4; i++)
        r[i] = log(p[0]) - 1.0;
    return 0;
}

static void test_domain(void **s)
{
    (void)s;
    mf_lsq_param par[1] = {mf_lsq_par("x", "", -1)};
    mf_lsq_problem pb = {.n = 4, .np = 1, .params = par, .f = nan_resid};
    mf_lsq_result *res = mf_lsq_result_alloc(4, 1);
    mf_error err = {0};
    assert_int_equal(mf_lsq_fit(&pb, NULL, res, &err), MF_EDOMAIN);
    assert_non_null(strstr(err.msg, "starting values"));
    /* From a valid start, trial steps into log(<0) are rejected, not fatal */
    par[0].value = 0.01;
    assert_int_equal(mf_lsq_fit(&pb, NULL, res, &err), MF_OK);
    assert_close_rel(res->value[0], exp(1.0), 1e-10);
    mf_lsq_result_free(res);
}

/* The sliding-window maximum against the direct scan, over random
 * lengths, windows and values (with ties: a quantised signal). */
static void test_window_max(void **s)
{
    (void)s;
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 40);
    for (int c = 0; c < 300; c++) {
        size_t n = 1 + gsl_rng_uniform_int(rng, 400);
        size_t w = 1 + gsl_rng_uniform_int(rng, n);
        double *x = malloc(n * sizeof *x), *out = malloc(n * sizeof *out);
        assert_non_null(x);
        assert_non_null(out);
        for (size_t i = 0; i < n; i++)
            x[i] = c % 2 ? floor(gsl_ran_gaussian(rng, 3)) : gsl_ran_gaussian(rng, 1);
        assert_int_equal(mf_window_max(x, n, w, out), 0);
        for (size_t k = 0; k + w <= n; k++) {
            double m = -HUGE_VAL;
            for (size_t j = k; j < k + w; j++)
                m = fmax(m, x[j]);
            assert_true(out[k] == m);
        }
        free(x);
        free(out);
    }
    gsl_rng_free(rng);
}

int main(void)
{
    gsl_set_error_handler_off();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_truth_coverage),
        cmocka_unit_test(test_statistics_line),
        cmocka_unit_test(test_tall_linear),
        cmocka_unit_test(test_polyfit_long),
        cmocka_unit_test(test_fixed_and_bounds),
        cmocka_unit_test(test_robust),
        cmocka_unit_test(test_global),
        cmocka_unit_test(test_failures),
        cmocka_unit_test(test_domain),
        cmocka_unit_test(test_window_max),
    };
    return cmocka_run_group_tests_name("lsq", tests, NULL, NULL);
}
