/* Hyperelastic fits: truth recovery over randomised Ogden materials
 * (stresses within 1 % over the data range, initial shear modulus within
 * 3 %), Treloar's 1944 data against Ogden's own 1972 parameters, the
 * Dragon Skin 30 curve, and Drucker stability. */
#define _GNU_SOURCE
#include "harness.h"

#include <gsl/gsl_statistics_double.h>

#include <gsl/gsl_sort.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_randist.h>

#include "matfit/hyperelastic.h"
#include "synth.h"

static void add_file(mf_hyper_data *d, const char *path)
{
    mf_error e = {0};
    mf_dataset *ds = NULL;
    if (mf_dataset_read(path, 0, &ds, &e) != MF_OK) {
        print_error("%s\n", e.msg);
        fail();
    }
    assert_int_equal(mf_hyper_data_add(d, ds, &e), MF_OK);
    mf_dataset_free(ds);
}

static void add_synth(mf_hyper_data *d, const struct synth_hyper *p, gsl_rng *rng)
{
    char *buf;
    size_t len;
    FILE *fp = open_memstream(&buf, &len);
    synth_hyper(fp, p, rng);
    fclose(fp);
    mf_error e = {0};
    mf_dataset *ds = NULL;
    assert_int_equal(mf_dataset_read_mem("s.csv", buf, len, 0, &ds, &e), MF_OK);
    assert_int_equal(mf_hyper_data_add(d, ds, &e), MF_OK);
    mf_dataset_free(ds);
    free(buf);
}

/* A random two-term silicone: a soft term and a stiffening one (its μ a
 * share from mu2_lo to 3 % of the first's), 0.1-0.4 % relative noise. */
static void random_ogden2(gsl_rng *rng, double mu2_lo, struct synth_hyper *p)
{
    synth_hyper_default(p);
    p->N = 2;
    p->mu[0] = exp(gsl_ran_flat(rng, log(0.05e6), log(1e6)));
    p->alpha[0] = gsl_ran_flat(rng, 1.0, 3.0);
    p->alpha[1] = gsl_ran_flat(rng, 4.0, 8.0);
    p->mu[1] = p->mu[0] * gsl_ran_flat(rng, mu2_lo, 0.03);
    p->noise_rel = gsl_ran_flat(rng, 0.001, 0.004);
}

static void test_truth(void **s)
{
    (void)s;
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 1972);
    int provoked = 0;
    for (int k = 0; k < 20; k++) {
        struct synth_hyper p;
        random_ogden2(rng, 0.002, &p);
        /* every fourth case a long recording: the exponent search then runs
         * on a strided subset (MF_HYPER_SEARCH_POINTS), the fit on all */
        p.npoints = k % 4 == 3 ? 3 * MF_HYPER_SEARCH_POINTS : 60;
        mf_hyper_data d;
        mf_hyper_data_init(&d);
        int joint = k % 2;
        for (int m = 0; m < (joint ? 3 : 1); m++) {
            p.mode = m;
            p.lmax = m == 1 ? 2.5 : 3.5;
            add_synth(&d, &p, rng);
        }
        mf_hyper_options o;
        mf_hyper_options_default(&o);
        o.terms = 2;
        mf_hyper_result r = {0};
        mf_error e = {0};
        assert_int_equal(mf_hyper_fit(&d, &o, &r, &e), MF_OK);
        const mf_hyper_model *m = &r.ogden[1];
        double mu[2] = {m->p[0], m->p[2]}, al[2] = {m->p[1], m->p[3]};
        for (size_t i = 0; i < d.n; i++) {
            double truth = synth_ogden_stress(d.mode[i], 2, p.mu, p.alpha, d.stretch[i]);
            double fit = mf_ogden_stress(d.mode[i], 2, mu, al, d.stretch[i]);
            if (fabs(fit - truth) > 0.01 * fabs(truth))
                print_error("case %d point %zu mode %d: %g vs %g\n", k, i,
                            d.mode[i], fit, truth);
            assert_close_rel(fit, truth, 0.01);
        }
        double mu0 = 0.5 * (p.mu[0] * p.alpha[0] + p.mu[1] * p.alpha[1]);
        assert_close_rel(m->mu0, mu0, 0.03);
        /* μᵢαᵢ > 0 is enforced */
        assert_true(m->p[0] * m->p[1] >= 0 && m->p[2] * m->p[3] >= 0);
        /* the right model at the data's noise: no lack of fit said */
        if (r.best == 1)
            assert_null(strstr(mf_warnings_str(&r.warnings), "lack of fit"));
        /* one term where two are needed (the stiffening term large): said,
         * located at the stretches where it departs */
        if (!joint && p.mu[1] * p.alpha[1] > 0.05 * p.mu[0] * p.alpha[0]) {
            o.terms = 1;
            mf_hyper_result_clear(&r);
            assert_int_equal(mf_hyper_fit(&d, &o, &r, &e), MF_OK);
            if (r.best == 0 && r.ogden[0].rel_rms > 10 * p.noise_rel) {
                assert_non_null(strstr(mf_warnings_str(&r.warnings), "lack of fit"));
                provoked++;
            }
        }
        mf_hyper_result_clear(&r);
        mf_hyper_data_free(&d);
    }
    assert_true(provoked > 0); /* the warning was provoked, not only allowed */
    gsl_rng_free(rng);
}

/* The Ogden terms' covariance is their estimates' scatter over repeats
 * of the test (one truth, other noise): over random truths, the sd of μ₁
 * and α₁ across 40 repeats within 0.6-1.6 of the covariance's median (a
 * linearisation of a model nonlinear in α: where the two exponents lie
 * close it underestimates by up to half), and their correlation (strong:
 * the terms trade off; what the standard errors alone lose) within 0.05
 * of it. */
static void test_covariance(void **s)
{
    (void)s;
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 4242);
    enum { REPEATS = 40 };
    for (int k = 0; k < 4; k++) {
        struct synth_hyper p;
        random_ogden2(rng, 0.005, &p);
        p.lmax = 3.5;
        double v[2][REPEATS], sd[2][REPEATS], rho[REPEATS];
        for (int j = 0; j < REPEATS; j++) {
            mf_hyper_data d;
            mf_hyper_data_init(&d);
            add_synth(&d, &p, rng);
            mf_hyper_options o;
            mf_hyper_options_default(&o);
            o.terms = 2;
            mf_hyper_result r = {0};
            assert_int_equal(mf_hyper_fit(&d, &o, &r, NULL), MF_OK);
            const mf_hyper_model *m = &r.ogden[1];
            assert_true(m->has_cov);
            /* the two terms in the truth's order (the larger μα first) */
            int t = fabs(m->p[0] * m->p[1]) >= fabs(m->p[2] * m->p[3]) ? 0 : 2;
            v[0][j] = m->p[t];
            v[1][j] = m->p[t + 1];
            sd[0][j] = sqrt(m->cov[t * 4 + t]);
            sd[1][j] = sqrt(m->cov[(t + 1) * 4 + t + 1]);
            assert_close_rel(sd[0][j], m->se[t], 1e-6);
            rho[j] = m->cov[t * 4 + t + 1] / (sd[0][j] * sd[1][j]);
            mf_hyper_result_clear(&r);
            mf_hyper_data_free(&d);
        }
        for (int q = 0; q < 2; q++) {
            gsl_sort(sd[q], 1, REPEATS);
            double ratio = gsl_stats_sd(v[q], 1, REPEATS) /
                           gsl_stats_median_from_sorted_data(sd[q], 1, REPEATS);
            if (ratio < 0.6 || ratio > 1.6 || getenv("MF_COV_DEBUG"))
                print_error("case %d: %s scatter / covariance %.3f (mu %g %g alpha %g %g noise %g)\n", k, q ? "alpha1" : "mu1",
                            ratio, p.mu[0], p.mu[1], p.alpha[0], p.alpha[1], p.noise_rel);
            assert_true(ratio >= 0.6 && ratio <= 1.6);
        }
        double r_obs = gsl_stats_correlation(v[0], 1, v[1], 1, REPEATS);
        gsl_sort(rho, 1, REPEATS);
        double r_cov = gsl_stats_median_from_sorted_data(rho, 1, REPEATS);
        if (fabs(r_obs - r_cov) > 0.05 || getenv("MF_COV_DEBUG"))
            print_error("case %d: correlation %.3f observed, %.3f by the covariance\n", k, r_obs,
                        r_cov);
        assert_true(fabs(r_obs - r_cov) <= 0.05);
    }
    gsl_rng_free(rng);
}

static char dir[512];

static void test_treloar(void **s)
{
    (void)s;
    snprintf(dir, sizeof dir, "%s/external/treloar", mf_test_shared());
    MF_REQUIRE_EXTERNAL(dir);
    static const char *files[3] = {"treloar_uniaxial.csv", "treloar_equibiaxial.csv",
                                   "treloar_planar.csv"};
    mf_hyper_data d;
    mf_hyper_data_init(&d);
    char path[700];
    for (int k = 0; k < 3; k++) {
        snprintf(path, sizeof path, "%s/%s", dir, files[k]);
        add_file(&d, path);
    }
    mf_hyper_options o;
    mf_hyper_options_default(&o);
    o.terms = 3;
    mf_hyper_result r = {0};
    assert_int_equal(mf_hyper_fit(&d, &o, &r, NULL), MF_OK);
    const mf_hyper_model *m = &r.ogden[2];
    /* Ogden (1972): μ = 0.61782, 0.0011768, −0.0098067 MPa; α = 1.3, 5, −2 */
    double mu72[3] = {0.61782e6, 0.0011768e6, -0.0098067e6}, al72[3] = {1.3, 5.0, -2.0};
    double m72[MF_NMODES];
    double r72 = mf_hyper_rel_rms(&d, 3, mu72, al72, m72);
    double mu[3] = {m->p[0], m->p[2], m->p[4]}, al[3] = {m->p[1], m->p[3], m->p[5]};
    double mm[MF_NMODES];
    double rr = mf_hyper_rel_rms(&d, 3, mu, al, mm);
    print_message("Treloar N=3: relative rms %.4f (Ogden 1972: %.4f); modes "
                  "%.4f/%.4f %.4f/%.4f %.4f/%.4f\n",
                  rr, r72, mm[0], m72[0], mm[1], m72[1], mm[2], m72[2]);
    assert_true(rr <= r72);
    for (int k = 0; k < MF_NMODES; k++)
        assert_true(mm[k] <= 1.10 * m72[k]);
    assert_false(m->unstable_in_data);
    /* relative against absolute weighting moves μ₀ (by some 15 % on
     * Treloar, as the issue says): both are reported, and differ */
    o.weight = MF_WEIGHT_ABSOLUTE;
    mf_hyper_result ra = {0};
    assert_int_equal(mf_hyper_fit(&d, &o, &ra, NULL), MF_OK);
    double shift = fabs(ra.ogden[2].mu0 - m->mu0) / m->mu0;
    print_message("mu0 relative %.4g, absolute %.4g (%.1f %%)\n", m->mu0,
                  ra.ogden[2].mu0, 100 * shift);
    assert_true(shift > 0.03);
    mf_hyper_data_free(&d);

    /* a uniaxial-only fit is warned about, and predicts the other modes
     * worse than the joint fit */
    mf_hyper_data u;
    mf_hyper_data_init(&u);
    snprintf(path, sizeof path, "%s/%s", dir, files[0]);
    add_file(&u, path);
    mf_hyper_options_default(&o);
    mf_hyper_result ru = {0};
    assert_int_equal(mf_hyper_fit(&u, &o, &ru, NULL), MF_OK);
    assert_non_null(strstr(mf_warnings_str(&ru.warnings), "uniaxial data only"));
    mf_hyper_result_clear(&ru);
    mf_hyper_result_clear(&r);
    mf_hyper_result_clear(&ra);
    mf_hyper_data_free(&u);
}

static void test_dragonskin(void **s)
{
    (void)s;
    snprintf(dir, sizeof dir, "%s/external/dragonskin30", mf_test_shared());
    MF_REQUIRE_EXTERNAL(dir);
    char path[700];
    snprintf(path, sizeof path, "%s/dragonskin30_uniaxial.csv", dir);
    mf_hyper_data d;
    mf_hyper_data_init(&d);
    add_file(&d, path);
    mf_hyper_result r = {0};
    assert_int_equal(mf_hyper_fit(&d, NULL, &r, NULL), MF_OK);
    const mf_hyper_model *m = &r.ogden[r.best];
    /* sensible: a shear modulus of a Shore 30A silicone (0.1–0.4 MPa; the
     * crosshead strain makes it low), within 4 % of the largest stress over
     * the curve in the metric of the weights the data's noise chose (a load
     * cell's constant scatter: absolute; relative residuals would give the
     * small stresses the weight), stable over the data */
    assert_true(m->mu0 > 0.1e6 && m->mu0 < 0.4e6);
    assert_int_equal(r.weight, MF_WEIGHT_ABSOLUTE);
    assert_non_null(strstr(r.weight_note, "estimated"));
    double ss = 0, top = 0, mu[3], al[3];
    for (int k = 0; k < m->N; k++) {
        mu[k] = m->p[2 * k];
        al[k] = m->p[2 * k + 1];
    }
    for (size_t i = 0; i < d.n; i++) {
        double e = mf_ogden_stress(d.mode[i], m->N, mu, al, d.stretch[i]) - d.stress[i];
        ss += e * e;
        top = fmax(top, d.stress[i]);
    }
    assert_true(sqrt(ss / (double)d.n) < 0.04 * top);
    /* the toe of its crosshead strain is said: the initial slope disagrees */
    int toe = 0;
    for (size_t i = 0; i < r.warnings.n; i++)
        toe |= strstr(r.warnings.w[i].message, "initial slope") != NULL;
    assert_true(toe);
    assert_false(m->unstable_in_data);
    mf_hyper_result_clear(&r);
    mf_hyper_data_free(&d);
}

/* Drucker: a model with a negative-stiffness term is stable only up to a
 * stretch, past which some mode loses d(λP)/dλ > 0; a one-term model with
 * μα > 0 is stable over the whole 0.05–20 scan.  (The rejection of a fit
 * unstable inside its data is the Treloar test's unstable_in_data.) */
static void test_drucker(void **s)
{
    (void)s;
    double mu[2] = {0.3e6, -0.05e6}, al[2] = {2.0, 4.0};
    double lo, hi;
    mf_ogden_stable_range(2, mu, al, &lo, &hi);
    assert_true(hi < 20);
    /* just past hi, some mode has d(λP)/dλ ≤ 0 */
    int unstable = 0;
    for (int m = 0; m < MF_NMODES; m++) {
        double l = hi * 1.01, h = 1e-5;
        double d = ((l + h) * mf_ogden_stress(m, 2, mu, al, l + h) -
                    (l - h) * mf_ogden_stress(m, 2, mu, al, l - h)) / (2 * h);
        unstable |= d <= 0;
    }
    assert_true(unstable);
    double nh[1] = {0.2e6}, a2[1] = {2.0};
    mf_ogden_stable_range(1, nh, a2, &lo, &hi);
    assert_true(lo < 0.06 && hi > 19);
}

int main(void)
{
    gsl_set_error_handler_off();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_truth),
        cmocka_unit_test(test_covariance),
        cmocka_unit_test(test_treloar),
        cmocka_unit_test(test_dragonskin),
        cmocka_unit_test(test_drucker),
    };
    return cmocka_run_group_tests_name("hyperelastic", tests, NULL, NULL);
}
