/* The pipeline as a library (matfit/batch.h, matfit/fitkind.h): the
 * reference batch end to end, through the library alone and under GSL's
 * default (aborting) error handler, its parameter file checked quantity
 * by quantity against the generator's truth (datasets/cpla-ref.truth.json)
 * at stated tolerances. */
#define _XOPEN_SOURCE 700
#include "harness.h"

#include <gsl/gsl_errno.h>
#include <jansson.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "matfit/batch.h"
#include "matfit/fitkind.h"
#include "matfit/forms.h"

static double truth_num(json_t *t, const char *file, const char *a, const char *b)
{
    json_t *v = json_object_get(json_object_get(json_object_get(t, "files"), file), a);
    if (b)
        v = json_object_get(v, b);
    assert_non_null(v);
    return json_number_value(v);
}

static double value(const mf_params *P, const char *name, double x)
{
    mf_quantity q;
    mf_error e = {0};
    assert_int_equal(mf_params_get(P, name, &q, &e), MF_OK);
    if (!q.is_function)
        return q.value;
    double y;
    assert_int_equal(mf_quantity_eval(&q, x, &y, &e), MF_OK);
    return y;
}

/* Relative tolerance, said when it fails. */
static void near(const char *what, double got, double want, double rel)
{
    if (!(fabs(got - want) <= rel * fabs(want)))
        print_error("%s: %.6g, truth %.6g (tolerance %.3g %%)\n", what, got, want, 100 * rel);
    assert_true(fabs(got - want) <= rel * fabs(want));
}

static void test_reference_batch_truth(void **s)
{
    (void)s;
    /* GSL's default handler aborts on any GSL_ERROR: the library keeps it
     * off inside its calls and restores it (matfit/guard.h) */
    gsl_set_error_handler(NULL);
    char out[] = "/tmp/mf_pipeline_XXXXXX";
    assert_non_null(mkdtemp(out));
    mf_batch_files *f = NULL;
    mf_error e = {0};
    assert_int_equal(mf_batch_discover("datasets/cpla-ref", out, NULL, NULL, &f, &e), MF_OK);
    assert_int_equal(f->nproblems, 0);
    assert_int_equal(f->n, 59);
    const char *mats[4];
    assert_int_equal(mf_batch_materials(f, "CPLA", mats, 4), 1);
    mf_batch_options o;
    mf_batch_options_default(&o);
    o.out = out;
    o.material = "CPLA";
    o.batch = "cpla-ref";
    mf_batch_result *r = NULL;
    int rc = mf_batch_run(f, &o, &r, &e);
    for (size_t i = 0; rc != MF_OK && r && i < r->njobs; i++)
        if (r->job[i].set)
            for (size_t k = 0; k < r->job[i].set->n; k++)
                if (r->job[i].set->file[k].msg[0])
                    print_error("%s\n", r->job[i].set->file[k].msg);
    assert_int_equal(rc, MF_OK);
    assert_non_null(r->params);
    /* the handler the caller set is back */
    assert_true(gsl_set_error_handler_off() == NULL);
    gsl_set_error_handler(NULL);

    json_t *t = json_load_file("datasets/cpla-ref.truth.json", 0, NULL);
    assert_non_null(t);
    const mf_params *P = r->params;
    /* DSC: Tg and Δcp of the generator's erf step (ISO 11357-2 midpoint) */
    assert_true(fabs(value(P, "tg_dsc", 0) - truth_num(t, "dsc.csv", "tg", "midpoint_C")) < 0.5);
    near("delta_cp", value(P, "delta_cp", 0), truth_num(t, "dsc.csv", "tg", "delta_cp_J_per_gK"),
         0.03);
    /* crystallinity (dHm − dHcc)/(w dH100) of the three events, w = 0.8 */
    json_t *ev = json_object_get(json_object_get(json_object_get(t, "files"), "dsc.csv"), "events");
    double dh = 0;
    for (size_t i = 0; i < json_array_size(ev); i++) {
        json_t *x = json_array_get(ev, i);
        double h = json_number_value(json_object_get(x, "enthalpy_J_per_g"));
        dh += strcmp(json_string_value(json_object_get(x, "kind")), "exotherm") == 0 ? -h : h;
    }
    assert_true(fabs(value(P, "crystallinity", 0) - dh / (0.8 * 93)) < 0.01);
    /* TMA (ASTM E831) */
    near("cte_below", value(P, "cte_below", 0), truth_num(t, "tma.csv", "cte_below_per_C", NULL),
         0.01);
    near("cte_above", value(P, "cte_above", 0), truth_num(t, "tma.csv", "cte_above_per_C", NULL),
         0.01);
    assert_true(fabs(value(P, "tg_tma", 0) - truth_num(t, "tma.csv", "break_C", NULL)) < 0.5);
    /* Joule (Eq. 2): every recording drawn from one truth */
    const char *jf = "joule_50mA_1.csv";
    near("heat_capacity", value(P, "heat_capacity", 0),
         truth_num(t, jf, "heat_capacity_J_per_K", NULL), 0.01);
    near("loss_coefficient", value(P, "loss_coefficient", 0),
         truth_num(t, jf, "loss_W_per_K", NULL), 0.01);
    near("specific_heat", value(P, "specific_heat", 0),
         truth_num(t, jf, "specific_heat_J_per_kgK", NULL), 0.01);
    near("h", value(P, "h", 0), truth_num(t, jf, "h_W_per_m2K", NULL), 0.01);
    /* resistivity: ρ(25 °C) of the best line through both branches; its
     * coefficient within the hysteresis the line averages over */
    double rho = truth_num(t, "resistance.csv", "rho_ref_ohm_m", NULL);
    near("resistivity(25)", value(P, "resistivity", 25), rho, 0.01);
    near("resistivity_alpha", value(P, "resistivity_alpha", 0),
         truth_num(t, "resistance.csv", "slope_ohm_m_per_C", NULL) / rho, 0.03);
    /* the silicone */
    near("shear_modulus", value(P, "shear_modulus", 0),
         truth_num(t, "silicone_uniaxial.csv", "initial_shear_modulus_Pa", NULL), 0.01);
    /* E(T) against the generator's log-logistic, across the transition */
    json_t *tp = json_object_get(json_object_get(json_object_get(t, "files"), "tensile"),
                                 "E_T_parameters");
    const mf_form *ll = mf_form_find("log_logistic");
    assert_non_null(ll);
    double p[4] = {json_number_value(json_object_get(tp, "E_glassy")),
                   json_number_value(json_object_get(tp, "E_rubbery")),
                   json_number_value(json_object_get(tp, "T_m")),
                   json_number_value(json_object_get(tp, "s"))};
    for (double T = 25; T <= 80; T += 11) {
        char what[32];
        snprintf(what, sizeof what, "E(%g)", T);
        near(what, value(P, "E", T), ll->eval(p, T), 0.12);
    }
    json_decref(t);
    mf_batch_result_free(r);
    mf_batch_files_free(f);
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf %s", out);
    assert_int_equal(system(cmd), 0);
}

/* A fit set through the library: a file that is not there and a file of
 * another kind are each said with the file's name; the set is bad and
 * yields no parameter quantities. */
static void test_fitset_messages(void **s)
{
    (void)s;
    const char *paths[] = {"datasets/cpla-ref/tma.csv", "/nonexistent/x.csv",
                           "datasets/cpla-ref/dsc.csv"};
    void *o = mf_fitkind_opts_alloc(&mf_fitkind_tma);
    assert_non_null(o);
    mf_fitset *set = NULL;
    mf_error e = {0};
    assert_int_equal(mf_fitset_run(&mf_fitkind_tma, o, paths, 3, NULL, 0, &set, &e), MF_EINPUT);
    assert_true(set->file[0].ok);
    assert_non_null(strstr(set->file[1].msg, "/nonexistent/x.csv"));
    assert_non_null(strstr(set->file[2].msg, "datasets/cpla-ref/dsc.csv: test = dsc"));
    mf_params *P = mf_params_alloc("CPLA", "b");
    assert_int_equal(mf_fitset_to_params(set, P, &e), MF_EINVAL);
    mf_params_free(P);
    mf_fitset_free(set);
    /* skipping the unreadable one: the rest fit, the set says it skipped */
    const char *two[] = {"datasets/cpla-ref/tma.csv", "/nonexistent/x.csv"};
    assert_int_equal(mf_fitset_run(&mf_fitkind_tma, o, two, 2, NULL, MF_FITSET_SKIP_UNREADABLE,
                                   &set, &e),
                     MF_EINPUT);
    assert_int_equal(set->bad, 0);
    assert_int_equal(set->skipped, 1);
    assert_int_equal(set->nread, 1);
    mf_fitset_free(set);
    mf_fitkind_opts_free(&mf_fitkind_tma, o);
    assert_null(mf_fitkind_find("nonesuch"));
    assert_true(mf_fitkind_find("ogden") == &mf_fitkind_ogden);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_reference_batch_truth),
        cmocka_unit_test(test_fitset_messages),
    };
    return cmocka_run_group_tests_name("pipeline", tests, NULL, NULL);
}
