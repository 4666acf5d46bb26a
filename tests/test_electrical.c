/* Resistivity and Joule fits recover the generator's truth over randomised
 * cases (geometry, currents, R(T), c, h, noise, sampling rate):
 * resistivity within 1 %, slope within 4 %, C and H within 2 %. */
#define _GNU_SOURCE
#include "harness.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_sort.h>
#include <gsl/gsl_statistics_double.h>

#include "matfit/fitkind.h"
#include "matfit/joule.h"
#include "matfit/lsq.h"
#include "matfit/resistivity.h"
#include "synth.h"

/* Writes a synthetic file to memory and reads it back through the reader. */
#define SYNTH_READ(call, ds)                                                   \
    do {                                                                       \
        char *buf_ = NULL;                                                     \
        size_t len_ = 0;                                                       \
        FILE *fp_ = open_memstream(&buf_, &len_);                              \
        call;                                                                  \
        fclose(fp_);                                                           \
        if (getenv("MF_DUMP")) {                                               \
            FILE *d_ = fopen(getenv("MF_DUMP"), "a");                          \
            fwrite(buf_, 1, len_, d_);                                         \
            fputs("\n#----\n", d_);                                           \
            fclose(d_);                                                        \
        }                                                                      \
        mf_error e_ = {0};                                                     \
        if (mf_dataset_read_mem("synth.csv", buf_, len_, 0, &(ds), &e_)) {     \
            print_error("%s\n", e_.msg);                                       \
            fail();                                                            \
        }                                                                      \
        free(buf_);                                                            \
    } while (0)

static void test_resistivity_truth(void **s)
{
    (void)s;
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 5150);
    for (int k = 0; k < 60; k++) {
        struct synth_resistance p;
        synth_resistance_default(&p);
        p.L_mm = gsl_ran_flat(rng, 5, 40);
        p.W_mm = gsl_ran_flat(rng, 3, 20);
        p.t_mm = gsl_ran_flat(rng, 0.5, 4);
        p.rho25 = exp(gsl_ran_flat(rng, log(0.01), log(5)));
        p.alpha = gsl_ran_flat(rng, -0.002, 0.012);
        p.curv = gsl_ran_flat(rng, -2e-5, 2e-5);
        p.hyst = gsl_ran_flat(rng, 0.0, 0.04);
        p.Tmin = gsl_ran_flat(rng, 18, 26);
        p.Tmax = gsl_ran_flat(rng, 50, 80);
        p.step = gsl_ran_flat(rng, 0.5, 2.5);
        p.noise_rel = gsl_ran_flat(rng, 0.0005, 0.004);
        struct synth_resistance_truth t;
        mf_dataset *ds = NULL;
        SYNTH_READ(synth_resistance(fp_, &p, rng, &t), ds);
        mf_resistivity_result *r = NULL;
        mf_error err = {0};
        assert_int_equal(mf_resistivity_fit(ds, NULL, &r, &err), MF_OK);
        assert_close_rel(r->rho_ref, t.rho_ref, 0.01);
        /* slope within 4 % of itself, or of the resistivity change over
         * the sweep where the truth is nearly flat */
        double tol = fmax(0.04 * fabs(t.slope),
                          0.004 * t.rho_ref / (p.Tmax - p.Tmin));
        assert_close_abs(r->slope, t.slope, tol);
        assert_true(r->has_cooling);
        /* hysteresis from the smooth branch fits, not the raw noise */
        assert_close_abs(r->max_fraction, t.max_fraction,
                         0.25 * fabs(t.max_fraction) + 2 * p.noise_rel);
        assert_close_abs(r->loop_area, t.loop_area,
                         0.25 * fabs(t.loop_area) +
                             2 * p.noise_rel * t.rho_ref * (p.Tmax - p.Tmin));
        if (p.hyst > 0.01)
            assert_close_abs(r->at_C, t.at_C, 0.25 * (p.Tmax - p.Tmin));
        mf_resistivity_result_free(r);
        mf_dataset_free(ds);
    }
    gsl_rng_free(rng);
}

/* The line's standard errors are its estimate's scatter over repeats of
 * the test (the same specimen, other noise), whatever curvature and
 * hysteresis the line leaves out: over random truths, the sd of rho_ref
 * and of the slope across 60 repeats within 0.75-1.33 of the median
 * reported error; the residuals' errors (with the lack of fit) are the
 * larger where the loop is strong. */
static void test_resistivity_stderr(void **s)
{
    (void)s;
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 7207);
    enum { REPEATS = 60 };
    for (int k = 0; k < 10; k++) {
        struct synth_resistance p;
        synth_resistance_default(&p);
        p.rho25 = exp(gsl_ran_flat(rng, log(0.01), log(5)));
        p.alpha = gsl_ran_flat(rng, 0.001, 0.01);
        p.curv = gsl_ran_flat(rng, -2e-5, 2e-5);
        p.hyst = k % 2 ? gsl_ran_flat(rng, 0.01, 0.04) : 0;
        p.Tmax = gsl_ran_flat(rng, 50, 80);
        p.step = gsl_ran_flat(rng, 0.5, 2);
        p.noise_rel = gsl_ran_flat(rng, 0.0005, 0.004);
        double v[2][REPEATS], se[2][REPEATS], lof = 0;
        for (int j = 0; j < REPEATS; j++) {
            mf_dataset *ds = NULL;
            SYNTH_READ(synth_resistance(fp_, &p, rng, NULL), ds);
            mf_resistivity_result *r = NULL;
            assert_int_equal(mf_resistivity_fit(ds, NULL, &r, NULL), MF_OK);
            v[0][j] = r->rho_ref;
            v[1][j] = r->slope;
            se[0][j] = r->se_rho_ref;
            se[1][j] = r->se_slope;
            assert_true(r->se_slope <= r->se_slope_lof * (1 + 1e-12));
            lof += r->se_slope_lof / r->se_slope / REPEATS;
            mf_resistivity_result_free(r);
            mf_dataset_free(ds);
        }
        for (int q = 0; q < 2; q++) {
            gsl_sort(se[q], 1, REPEATS);
            double ratio = gsl_stats_sd(v[q], 1, REPEATS) /
                           gsl_stats_median_from_sorted_data(se[q], 1, REPEATS);
            if (ratio < 0.75 || ratio > 1.33)
                print_error("case %d (hyst %.3g, curv %.3g): %s scatter / stderr %.3f\n", k,
                            p.hyst, p.curv, q ? "slope" : "rho_ref", ratio);
            assert_true(ratio >= 0.75 && ratio <= 1.33);
        }
        if (p.hyst > 0.02)
            assert_true(lof > 1.5);
    }
    gsl_rng_free(rng);
}

/* Adequacy: a straight, hysteresis-free sweep is called adequate; a strong
 * loop is not. */
static void test_resistivity_adequacy(void **s)
{
    (void)s;
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 11);
    struct synth_resistance p;
    synth_resistance_default(&p);
    p.curv = 0;
    p.hyst = 0;
    mf_dataset *ds = NULL;
    SYNTH_READ(synth_resistance(fp_, &p, rng, NULL), ds);
    mf_resistivity_result *r = NULL;
    assert_int_equal(mf_resistivity_fit(ds, NULL, &r, NULL), MF_OK);
    assert_true(r->adequate);
    mf_resistivity_result_free(r);
    mf_dataset_free(ds);
    p.hyst = 0.05;
    SYNTH_READ(synth_resistance(fp_, &p, rng, NULL), ds);
    assert_int_equal(mf_resistivity_fit(ds, NULL, &r, NULL), MF_OK);
    assert_false(r->adequate);
    assert_non_null(strstr(r->verdict, "not adequate"));
    mf_resistivity_result_free(r);
    mf_dataset_free(ds);
    gsl_rng_free(rng);
}

static void test_joule_truth(void **s)
{
    (void)s;
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 2718);
    for (int k = 0; k < 40; k++) {
        struct synth_joule p;
        synth_joule_default(&p);
        p.L_mm = gsl_ran_flat(rng, 6, 30);
        p.W_mm = gsl_ran_flat(rng, 5, 20);
        p.t_mm = gsl_ran_flat(rng, 0.5, 3);
        p.c = gsl_ran_flat(rng, 1200, 2400);
        p.h = gsl_ran_flat(rng, 8, 80);
        p.ambient = gsl_ran_flat(rng, 15, 30);
        p.ambient_logged = p.ambient + gsl_ran_flat(rng, -1, 1);
        p.rho25 = exp(gsl_ran_flat(rng, log(0.05), log(2)));
        p.alpha = gsl_ran_flat(rng, 0, 0.006);
        p.dt = gsl_ran_flat(rng, 0.1, 2.0);
        p.noise_T = gsl_ran_flat(rng, 0.02, 0.2);
        /* a current that heats by 40–90 K at steady state */
        double dTss = gsl_ran_flat(rng, 40, 90);
        p.current = synth_joule_current_for(&p, dTss);
        p.tg = p.ambient + gsl_ran_flat(rng, 0.4, 0.8) * dTss * 0.6;
        double tau = synth_joule_tau(&p);
        p.t_on = 5 * p.dt;
        p.t_end = p.t_on + 8 * tau;
        p.log_voltage = 1;
        struct synth_joule_truth tr;
        mf_dataset *ds = NULL;
        SYNTH_READ(synth_joule(fp_, &p, rng, &tr), ds);
        mf_joule_result *r = NULL;
        mf_error err = {0};
        int rc = mf_joule_fit(ds, NULL, &r, &err);
        if (rc != MF_OK)
            print_error("case %d: %s\n", k, err.msg);
        assert_int_equal(rc, MF_OK);
        if (r->status != MF_OK)
            print_error("case %d: %s (C %g/%g H %g/%g)\n", k, r->reason, r->C,
                        tr.C, r->H, tr.H);
        assert_int_equal(r->status, MF_OK);
        assert_string_equal(mf_warnings_str(&r->warnings), ""); /* silent at the noise floor */
        assert_close_rel(r->C, tr.C, 0.02);
        assert_close_rel(r->H, tr.H, 0.02);
        assert_close_rel(r->c, tr.c, 0.02);
        assert_close_rel(r->h, tr.h, 0.02);
        assert_close_abs(r->Ta, tr.ambient, 0.3);
        assert_true(r->rmse < 1.3 * p.noise_T);
        /* the analytic Jacobian of the exact steps gives the fit central
         * differences give: the same parameters and standard errors */
        mf_joule_options on;
        mf_joule_options_default(&on);
        on.numeric_jacobian = 1;
        mf_joule_result *rn = NULL;
        assert_int_equal(mf_joule_fit(ds, &on, &rn, &err), MF_OK);
        assert_int_equal(rn->status, MF_OK);
        for (int q = 0; q < 4; q++) {
            assert_close_rel(r->lsq->value[q], rn->lsq->value[q], 1e-7);
            assert_close_rel(r->lsq->se[q], rn->lsq->se[q], 1e-4);
        }
        mf_joule_result_free(rn);
        mf_joule_result_free(r);
        mf_dataset_free(ds);
    }
    gsl_rng_free(rng);
}

/* A long recording (12,000-40,000 rows): the starts search a thinned
 * copy, the fit runs on every row from their best and says so; the
 * estimates are the truth within four of their standard errors and 1 %. */
static void test_joule_long_thinned(void **s)
{
    (void)s;
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 31415);
    for (int k = 0; k < 4; k++) {
        struct synth_joule p;
        synth_joule_default(&p);
        p.c = gsl_ran_flat(rng, 1200, 2400);
        p.h = gsl_ran_flat(rng, 8, 80);
        p.noise_T = gsl_ran_flat(rng, 0.02, 0.2);
        p.current = synth_joule_current_for(&p, gsl_ran_flat(rng, 40, 90));
        double tau = synth_joule_tau(&p);
        p.t_end = 8 * tau;
        p.dt = p.t_end / gsl_ran_flat(rng, 12000, 40000);
        p.t_on = 5 * p.dt;
        p.log_voltage = 1;
        struct synth_joule_truth tr;
        mf_dataset *ds = NULL;
        SYNTH_READ(synth_joule(fp_, &p, rng, &tr), ds);
        assert_true(mf_dataset_rows(ds) > 2 * MF_LSQ_SEARCH_ROWS);
        mf_joule_result *r = NULL;
        mf_error err = {0};
        assert_int_equal(mf_joule_fit(ds, NULL, &r, &err), MF_OK);
        assert_int_equal(r->status, MF_OK);
        if (!strstr(r->lsq->method, "multistart on 1 row in"))
            print_error("method: %s\n", r->lsq->method);
        assert_non_null(strstr(r->lsq->method, "multistart on 1 row in"));
        assert_true(fabs(r->C - tr.C) < 4 * r->se_C + 0.01 * tr.C);
        assert_true(fabs(r->H - tr.H) < 4 * r->se_H + 0.01 * tr.H);
        assert_true(r->lsq->nstarts >= 2);
        mf_joule_result_free(r);
        mf_dataset_free(ds);
    }
    gsl_rng_free(rng);
}

/* Without voltage_V the power is I²R(T) from the parameter file. */
/* A recording rewritten with the columns given, from the dataset ds:
 * power_W = I·V (a logger's heater power), and the temperature plus
 * amp·sin(2πt/60 s) (an air conditioner's cycle, physics the lumped model
 * lacks). */
static mf_dataset *rewrite_joule(mf_dataset *ds, int power, double amp)
{
    char *buf;
    size_t len;
    FILE *fp = open_memstream(&buf, &len);
    for (size_t i = 0; i < mf_dataset_nmeta(ds); i++)
        fprintf(fp, "# %s = %s\n", mf_dataset_meta_key(ds, i), mf_dataset_meta_value(ds, i));
    const double *t = mf_dataset_column(ds, "time_s", NULL);
    const double *I = mf_dataset_column(ds, "current_A", NULL);
    const double *V = mf_dataset_column(ds, "voltage_V", NULL);
    const double *T = mf_dataset_column(ds, "temperature_C", NULL);
    fprintf(fp, power ? "time_s,power_W,temperature_C\n"
                      : "time_s,current_A,voltage_V,temperature_C\n");
    for (size_t i = 0; i < mf_dataset_rows(ds); i++) {
        if (power)
            fprintf(fp, "%.6f,%.10g,%.6f\n", t[i], I[i] * V[i],
                    T[i] + amp * sin(2 * M_PI * t[i] / 60));
        else
            fprintf(fp, "%.6f,%.10g,%.10g,%.6f\n", t[i], I[i], V[i],
                    T[i] + amp * sin(2 * M_PI * t[i] / 60));
    }
    fclose(fp);
    mf_dataset *out = NULL;
    mf_error e = {0};
    if (mf_dataset_read_mem("rewritten.csv", buf, len, 0, &out, &e) != MF_OK)
        print_error("%s\n", e.msg);
    free(buf);
    return out;
}

/* Recordings that test what the fit can support, randomised:
 *  - a logged heater power instead of I and V gives the same C and H;
 *  - a fit far above the noise floor (an ambient that oscillates, which the
 *    lumped model cannot follow) is valid but says so and points to
 *    matfit diagnose;
 *  - a recording that starts under drive and never cools has only
 *    Ta + P/H: the reason names Ta and H and --fix-ambient, which then
 *    recovers C and H from the logged ambient. */
static void test_joule_support(void **s)
{
    (void)s;
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 1802);
    for (int k = 0; k < 12; k++) {
        struct synth_joule p;
        synth_joule_default(&p);
        p.h = gsl_ran_flat(rng, 10, 40);
        p.noise_T = gsl_ran_flat(rng, 0.02, 0.1);
        p.ambient = gsl_ran_flat(rng, 18, 26);
        p.ambient_logged = p.ambient;
        p.log_voltage = 1;
        struct synth_joule_truth tr;
        mf_dataset *ds = NULL;
        SYNTH_READ(synth_joule(fp_, &p, rng, &tr), ds);
        mf_dataset *pw = rewrite_joule(ds, 1, 0);
        assert_non_null(pw);
        mf_joule_result *r = NULL;
        mf_error err = {0};
        assert_int_equal(mf_joule_fit(pw, NULL, &r, &err), MF_OK);
        assert_int_equal(r->status, MF_OK);
        assert_close_rel(r->C, tr.C, 0.02);
        assert_close_rel(r->H, tr.H, 0.02);
        assert_non_null(strstr(r->power_source, "power_W"));
        mf_joule_result_free(r);
        mf_dataset_free(pw);
        /* an oscillating ambient, 10-20 noise sd */
        mf_dataset *dr = rewrite_joule(ds, 0, gsl_ran_flat(rng, 10, 20) * p.noise_T);
        assert_int_equal(mf_joule_fit(dr, NULL, &r, &err), MF_OK);
        if (r->status == MF_OK) {
            if (!(r->floor_ratio > 3))
                print_error("case %d: floor ratio %g\n", k, r->floor_ratio);
            assert_true(r->floor_ratio > 3);
            assert_non_null(strstr(mf_warnings_str(&r->warnings), "matfit diagnose"));
        }
        mf_joule_result_free(r);
        mf_dataset_free(dr);
        mf_dataset_free(ds);
        /* one drive level, never switched off, from the start */
        p.t_on = 0;
        p.tg = 1e3;
        p.t_end = 400;
        SYNTH_READ(synth_joule(fp_, &p, rng, &tr), ds);
        assert_int_equal(mf_joule_fit(ds, NULL, &r, &err), MF_OK);
        if (r->status == MF_OK)
            print_error("case %d: one level fitted: Ta %g H %g (truth %g)\n", k, r->Ta, r->H,
                        tr.H);
        assert_int_not_equal(r->status, MF_OK);
        assert_true(strstr(r->reason, "Ta and H") || strstr(r->reason, "at its bound"));
        mf_joule_result_free(r);
        mf_joule_options o;
        mf_joule_options_default(&o);
        o.fix_ambient = 1;
        assert_int_equal(mf_joule_fit(ds, &o, &r, &err), MF_OK);
        assert_int_equal(r->status, MF_OK);
        assert_close_rel(r->H, tr.H, 0.05);
        mf_joule_result_free(r);
        mf_dataset_free(ds);
    }
    gsl_rng_free(rng);
}

static void test_joule_params_resistivity(void **s)
{
    (void)s;
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 31);
    struct synth_joule p;
    synth_joule_default(&p);
    p.log_voltage = 0;
    struct synth_joule_truth tr;
    mf_dataset *ds = NULL;
    SYNTH_READ(synth_joule(fp_, &p, rng, &tr), ds);
    mf_joule_result *r = NULL;
    mf_error err = {0};
    assert_int_equal(mf_joule_fit(ds, NULL, &r, &err), MF_EINPUT);
    assert_non_null(strstr(err.msg, "resistivity"));
    mf_params *P = mf_params_alloc("CPLA", "t");
    mf_function fn = {.form = "linear", .variable = "temperature_C", .npar = 3,
                      .units = {"ohm*m", "ohm*m/K", "degC"},
                      .value = {p.rho25, p.rho25 * p.alpha, 25},
                      .se = {NAN, NAN, NAN}, .range = {20, 60}};
    assert_int_equal(mf_params_set_function(P, "resistivity", "", "ohm*m", &fn,
                                            "test", NULL, NULL),
                     MF_OK);
    mf_joule_options o;
    mf_joule_options_default(&o);
    mf_quantity rho;
    mf_joule_options_from_params(&o, P, &rho);
    assert_int_equal(mf_joule_fit(ds, &o, &r, &err), MF_OK);
    assert_close_rel(r->C, tr.C, 0.02);
    assert_close_rel(r->H, tr.H, 0.02);
    /* closed forms: the steady state of the fitted model under the drive
     * equals a long simulation of it */
    double Tss = r->steady_C;
    double R0 = p.rho25 * (p.L_mm / (p.W_mm * p.t_mm)) * 1e3;
    double dR = R0 * p.alpha;
    double T = r->Ta;
    for (int i = 0; i < 200000; i++) {
        double P_ = p.current * p.current * (R0 + dR * (T - 25));
        T += 0.01 * (P_ - r->H * (T - r->Ta)) / r->C;
    }
    assert_close_abs(Tss, T, 1e-3);
    assert_close_rel(r->cooling_time_s, r->C / r->H * log(r->tg_C - r->Ta),
                     1e-12);
    mf_joule_result_free(r);
    mf_params_free(P);
    mf_dataset_free(ds);
    gsl_rng_free(rng);
}

static void test_closed_forms(void **s)
{
    (void)s;
    /* constant current, linear R: closed forms against direct integration */
    double C = 0.45, H = 0.012, Ta = 22, R0 = 250, dR = 1.0, Tr = 25, I = 0.05;
    double Tss = mf_joule_steady_current(I, R0, dR, Tr, H, Ta);
    assert_close_abs(H * (Tss - Ta), I * I * (R0 + dR * (Tss - Tr)), 1e-12);
    double t55 = mf_joule_time_to(I, R0, dR, Tr, C, H, Ta, Ta, 55);
    double T = Ta, time = 0, dt = 1e-3;
    while (T < 55) {
        T = mf_linode_step(T, (I * I * dR - H) / C,
                           (I * I * (R0 - dR * Tr) + H * Ta) / C, dt);
        time += dt;
    }
    assert_close_abs(t55, time, 2e-3);
    double Ir = mf_joule_runaway_current(dR, H);
    assert_close_rel(Ir, sqrt(H / dR), 1e-15);
    assert_true(isnan(mf_joule_steady_current(1.01 * Ir, R0, dR, Tr, H, Ta)));
    /* constant voltage: self-limiting */
    double V = 12, Tv = mf_joule_steady_voltage(V, R0, dR, Tr, H, Ta);
    assert_close_rel(H * (Tv - Ta), V * V / (R0 + dR * (Tv - Tr)), 1e-12);
}

int main(void)
{
    gsl_set_error_handler_off();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_resistivity_truth),
        cmocka_unit_test(test_resistivity_stderr),
        cmocka_unit_test(test_resistivity_adequacy),
        cmocka_unit_test(test_joule_truth),
        cmocka_unit_test(test_joule_long_thinned),
        cmocka_unit_test(test_joule_params_resistivity),
        cmocka_unit_test(test_joule_support),
        cmocka_unit_test(test_closed_forms),
    };
    return cmocka_run_group_tests_name("electrical", tests, NULL, NULL);
}
