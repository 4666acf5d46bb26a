/* matfit design (pipeline/design.c): designs recovered from targets the
 * model itself computed for random geometries and drives (randomised,
 * seeded), infeasible targets said infeasible with what stops them, the
 * hinge's temperature limit held, and a bad specification refused. */
#include "harness.h"

#include <gsl/gsl_rng.h>
#include <unistd.h>

#include "matfit/design.h"
#include "matfit/params.h"
#include "matfit/predict.h"

#define PARAMS "datasets/cpla-ref.reference.json"

static mf_params *params(void)
{
    mf_params *P = NULL;
    mf_error err = {0};
    assert_int_equal(mf_params_read(PARAMS, &P, &err), MF_OK);
    return P;
}

/* The heating model's steady current and time to Tg for a geometry file
 * and a voltage (the targets a known design meets). */
static void truth(const mf_params *P, const char *geom, double volts, double *I, double *t)
{
    mf_error err = {0};
    mf_predict_options o;
    assert_int_equal(mf_predict_options_init(&o, "heating", &err), MF_OK);
    char v[32];
    snprintf(v, sizeof v, "%.17g", volts);
    assert_int_equal(mf_predict_set(&o, "voltage", v, &err), MF_OK);
    assert_int_equal(mf_predict_set(&o, "uncertainty", "none", &err), MF_OK);
    json_t *doc = NULL;
    assert_int_equal(mf_predict_params_json(P, geom, &o, NULL, &doc, NULL, 0, &err), MF_OK);
    *I = json_number_value(json_object_get(doc, "steady_current_A"));
    const json_t *tt = json_object_get(doc, "time_to_tg_s");
    *t = json_is_number(tt) ? json_number_value(tt) : NAN; /* null: Tg never reached */
    json_decref(doc);
    mf_predict_options_clear(&o);
}

static void test_design_recovers_known(void **state)
{
    (void)state;
    mf_params *P = params();
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(r, 30001);
    /* 10 in check-full, 3 in check, 1 under the sanitizers (the same code
     * paths, five times slower) */
    int trials = getenv("MATFIT_FULL") ? 10 : getenv("MATFIT_SANITIZED") ? 1 : 3;
    for (int k = 0; k < trials; k++) {
        /* a random neck and drive whose hinge reaches Tg; its current and
         * time to Tg the targets */
        double w, th, V, I, t;
        do {
            w = 3 + 6 * gsl_rng_uniform(r), th = 0.7 + 1.1 * gsl_rng_uniform(r);
            V = 8 + 6 * gsl_rng_uniform(r);
            char geom[64];
            snprintf(geom, sizeof geom, "/tmp/mf_design_%d_%d.json", (int)getpid(), k);
            FILE *f = fopen(geom, "w");
            fprintf(f, "{\"hinge_width_mm\": %.6f, \"hinge_thickness_mm\": %.6f}\n", w, th);
            fclose(f);
            truth(P, geom, V, &I, &t);
            unlink(geom);
        } while (!isfinite(t));
        mf_design_spec *s = mf_design_spec_alloc();
        mf_error err = {0};
        char a[64], b[64];
        snprintf(a, sizeof a, "steady_current_A=%.9g", I);
        snprintf(b, sizeof b, "time_to_tg_s=%.9g", t);
        assert_int_equal(mf_design_spec_add(s, "target", a, &err), MF_OK);
        assert_int_equal(mf_design_spec_add(s, "target", b, &err), MF_OK);
        assert_int_equal(mf_design_spec_add(s, "vary", "hinge_width_mm=2:10", &err), MF_OK);
        assert_int_equal(mf_design_spec_add(s, "vary", "hinge_thickness_mm=0.5:2", &err), MF_OK);
        assert_int_equal(mf_design_spec_add(s, "vary", "voltage=6:15", &err), MF_OK);
        json_t *doc = NULL;
        assert_int_equal(mf_design_run(P, NULL, s, &doc, &err), MF_OK);
        if (!json_is_true(json_object_get(doc, "feasible"))) {
            char *t2 = json_dumps(doc, JSON_INDENT(1));
            print_error("trial %d: w %.3f t %.3f V %.3f (I %.5g, t_tg %.4g): %s\n", k, w, th, V,
                        I, t, t2);
            free(t2);
        }
        assert_true(json_is_true(json_object_get(doc, "feasible")));
        size_t i;
        json_t *tg;
        json_array_foreach(json_object_get(doc, "targets"), i, tg)
        {
            assert_true(json_is_true(json_object_get(tg, "met")));
            /* met within its interval, and close in any case */
            assert_true(fabs(json_number_value(json_object_get(tg, "deviation"))) < 0.02);
        }
        /* the geometry file predict takes carries the design */
        assert_true(json_is_number(json_object_get(json_object_get(doc, "geometry"),
                                                   "hinge_width_mm")));
        json_decref(doc);
        mf_design_spec_free(s);
    }
    gsl_rng_free(r);
    mf_params_free(P);
}

static void test_design_infeasible(void **state)
{
    (void)state;
    mf_params *P = params();
    mf_error err = {0};
    /* 2 A at no more than 12 V: by how much, and the voltage's bound */
    mf_design_spec *s = mf_design_spec_alloc();
    assert_int_equal(mf_design_spec_add(s, "target", "steady_current_A=2", &err), MF_OK);
    assert_int_equal(mf_design_spec_add(s, "vary", "voltage=6:12", &err), MF_OK);
    json_t *doc = NULL;
    assert_int_equal(mf_design_run(P, NULL, s, &doc, &err), MF_OK);
    assert_false(json_is_true(json_object_get(doc, "feasible")));
    const char *msg = json_string_value(json_object_get(doc, "message"));
    assert_non_null(strstr(msg, "steady_current_A reaches"));
    assert_non_null(strstr(msg, "voltage at its upper"));
    json_decref(doc);
    mf_design_spec_free(s);
    /* a hinge at 200 degC: the melting onset stops it, and is held */
    s = mf_design_spec_alloc();
    assert_int_equal(mf_design_spec_add(s, "target", "steady_C=200", &err), MF_OK);
    assert_int_equal(mf_design_spec_add(s, "vary", "voltage=6:40", &err), MF_OK);
    assert_int_equal(mf_design_run(P, NULL, s, &doc, &err), MF_OK);
    assert_false(json_is_true(json_object_get(doc, "feasible")));
    json_t *t0 = json_array_get(json_object_get(doc, "targets"), 0);
    assert_true(json_number_value(json_object_get(t0, "value")) < 200);
    assert_non_null(strstr(json_string_value(json_object_get(doc, "message")),
                           "melting onset"));
    json_decref(doc);
    mf_design_spec_free(s);
    /* a supply limit held while a target is met */
    s = mf_design_spec_alloc();
    assert_int_equal(mf_design_spec_add(s, "target", "time_to_tg_s=60", &err), MF_OK);
    assert_int_equal(mf_design_spec_add(s, "limit", "steady_current_A<=0.05", &err), MF_OK);
    assert_int_equal(mf_design_spec_add(s, "vary", "voltage=6:20", &err), MF_OK);
    assert_int_equal(mf_design_spec_add(s, "vary", "hinge_width_mm=2:10", &err), MF_OK);
    assert_int_equal(mf_design_run(P, NULL, s, &doc, &err), MF_OK);
    json_t *l0 = json_array_get(json_object_get(doc, "limits"), 0);
    assert_true(json_number_value(json_object_get(l0, "value")) <= 0.05 * (1 + 1e-6));
    json_decref(doc);
    mf_design_spec_free(s);
    mf_params_free(P);
}

static void test_design_bad_spec(void **state)
{
    (void)state;
    mf_error err = {0};
    mf_design_spec *s = mf_design_spec_alloc();
    assert_int_equal(mf_design_spec_add(s, "vary", "neck=1:2", &err), MF_EINVAL);
    assert_non_null(strstr(err.msg, "hinge_width_mm"));
    assert_int_equal(mf_design_spec_add(s, "vary", "hinge_width_mm=5:2", &err), MF_EINVAL);
    assert_int_equal(mf_design_spec_add(s, "target", "speed=3", &err), MF_EINVAL);
    assert_int_equal(mf_design_spec_add(s, "limit", "steady_C=3", &err), MF_EINVAL);
    assert_int_equal(mf_design_spec_add(s, "target", "steady_C=abc", &err), MF_EINVAL);
    for (int k = 0; k < MF_DESIGN_MAX; k++)
        assert_int_equal(mf_design_spec_add(s, "target", "steady_C=60", &err), MF_OK);
    assert_int_equal(mf_design_spec_add(s, "target", "steady_C=60", &err), MF_EINVAL);
    assert_non_null(strstr(err.msg, "at most"));
    mf_params *P = params();
    json_t *doc = NULL;
    assert_int_equal(mf_design_run(P, NULL, s, &doc, &err), MF_EINVAL); /* nothing varied */
    mf_params_free(P);
    mf_design_spec_free(s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_design_recovers_known),
        cmocka_unit_test(test_design_infeasible),
        cmocka_unit_test(test_design_bad_spec),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
