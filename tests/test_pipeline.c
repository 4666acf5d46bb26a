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
#include "matfit/diagnosis.h"
#include "matfit/forms.h"
#include "matfit/import.h"
#include "matfit/json.h"
#include "matfit/predict.h"
#include "matfit/dsc.h"
#include "matfit/joule.h"
#include "matfit/modulus.h"
#include "matfit/params.h"
#include "matfit/resistivity.h"
#include "matfit/tma.h"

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
    assert_int_equal(mf_batch_discover("datasets/cpla-ref", out, NULL, NULL, 0, &f, &e), MF_OK);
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

/* The API a binding uses: a dataset from arrays fits as its file does,
 * options by name (and what a bad one says), the predictions and the
 * diagnosis as documents, reading options by name. */
static void test_binding_api(void **s)
{
    (void)s;
    mf_error e = {0};
    mf_dataset *file = NULL, *arr = NULL;
    assert_int_equal(mf_dataset_open("datasets/cpla-ref/tma.csv", NULL, 0, &file, &e), MF_OK);
    const char *names[3];
    const double *cols[3];
    size_t nc = 0;
    for (size_t j = 0; j < mf_dataset_ncols(file); j++)
        if (mf_dataset_col_is_read(file, j)) {
            names[nc] = mf_dataset_colname(file, j);
            cols[nc] = mf_dataset_column(file, names[nc], &e);
            nc++;
        }
    const char *meta[] = {"initial_height_mm=1.7", "rate_C_per_min=5"};
    assert_int_equal(mf_dataset_from_arrays("<arrays>", "tma", meta, 2, names, cols, nc,
                                            mf_dataset_rows(file), &arr, &e),
                     MF_OK);
    char h1[65];
    assert_int_equal(mf_dataset_sha256(arr, h1, &e), MF_OK); /* of the arrays, not a file */
    void *o = mf_fitkind_opts_alloc(&mf_fitkind_tma);
    const char *path = "<arrays>";
    mf_fitset *set = NULL;
    assert_int_equal(mf_fitset_alloc(&mf_fitkind_tma, o, &path, 1, &set, &e), MF_OK);
    mf_fitset_fit_dataset(set, 0, arr);
    assert_int_equal(mf_fitset_finish(set, 0, 1), MF_OK);
    json_t *a = mf_fitset_json(set);
    mf_fitset *fs = NULL;
    const char *fp = "datasets/cpla-ref/tma.csv";
    assert_int_equal(mf_fitset_run(&mf_fitkind_tma, o, &fp, 1, NULL, 0, &fs, &e), MF_OK);
    json_t *b = mf_fitset_json(fs);
    assert_true(json_equal(json_object_get(a, "cte_below_per_C"),
                           json_object_get(b, "cte_below_per_C")));
    json_t *fig = mf_fitset_figure(set, 0);
    assert_non_null(fig);
    assert_int_equal(json_array_size(json_object_get(fig, "series")), 2);
    assert_int_equal(json_array_size(json_object_get(json_array_get(json_object_get(fig, "series"), 0), "x")),
                     mf_dataset_rows(file));
    json_decref(fig);
    char *txt = mf_fitset_report_text(set);
    assert_non_null(strstr(txt, "CTE"));
    mf_free(txt);
    json_decref(a);
    json_decref(b);
    mf_fitset_free(fs);
    mf_fitset_free(set);
    /* a bad row of arrays: located by its row */
    double bad[3] = {30, NAN, 32};
    const double *bc[1] = {bad};
    const char *bn[1] = {"temperature_C"};
    assert_int_equal(mf_dataset_from_arrays("<a>", "tma", meta, 2, bn, bc, 1, 3, &arr, &e),
                     MF_EINPUT);
    assert_non_null(strstr(e.msg, "<a>:2:"));
    assert_int_equal(mf_dataset_from_arrays("<a>", "nonesuch", NULL, 0, bn, bc, 1, 3, &arr, &e),
                     MF_EINPUT);
    /* options by name */
    assert_int_equal(mf_fitkind_opts_set(&mf_fitkind_tma, o, "break", "50", &e), MF_OK);
    assert_true(((mf_tma_options *)o)->break_guess_C == 50);
    assert_int_equal(mf_fitkind_opts_set(&mf_fitkind_tma, o, "break", "5x", &e), MF_EINVAL);
    assert_non_null(strstr(e.msg, "option 'break' takes a number"));
    assert_int_equal(mf_fitkind_opts_set(&mf_fitkind_tma, o, "nope", "1", &e), MF_EINVAL);
    assert_non_null(strstr(e.msg, "tma has no option 'nope' (it takes: break)"));
    mf_fitkind_opts_free(&mf_fitkind_tma, o);
    void *d = mf_fitkind_opts_alloc(&mf_fitkind_dsc);
    assert_int_equal(mf_fitkind_opts_set(&mf_fitkind_dsc, d, "tg-before", "40:50", &e), MF_OK);
    assert_true(((mf_dsc_options *)d)->tg_before[1] == 50);
    assert_int_equal(mf_fitkind_opts_set(&mf_fitkind_dsc, d, "tg-before", "50:40", &e),
                     MF_EINVAL);
    assert_int_equal(mf_fitkind_opts_set(&mf_fitkind_dsc, d, "filler-fraction", "1", &e),
                     MF_EINVAL);
    mf_fitkind_opts_free(&mf_fitkind_dsc, d);
    /* reading options by name */
    mf_read_config *rc = mf_read_config_alloc();
    assert_int_equal(mf_read_config_set(rc, "meta", "mass_mg=8", &e), MF_OK);
    assert_int_equal(mf_read_config_set(rc, "meta", "rate_C_per_min=10", &e), MF_OK);
    assert_int_equal(mf_read_config_opts(rc)->nmeta, 2);
    assert_int_equal(mf_read_config_set(rc, "delimiter", "xx", &e), MF_EINVAL);
    assert_int_equal(mf_read_config_set(rc, "kind", "dsc", &e), MF_OK);
    assert_string_equal(mf_read_config_opts(rc)->kind, "dsc");
    mf_read_config_free(rc);
    /* predictions: lists without a cap, a bad one refused whole */
    mf_predict_options *po = mf_predict_options_alloc("bending", &e);
    assert_non_null(po);
    assert_int_equal(mf_predict_set(po, "pressure", "1,2,3,4,5,6,7,8,9,10,11,12,13,14,15,16,"
                                                    "17,18,19,20,21,22,23,24,25,26,27,28,29,30,"
                                                    "31,32,33,34,35", &e),
                     MF_OK);
    assert_int_equal(po->np, 35);
    assert_int_equal(mf_predict_set(po, "active", "none,13", &e), MF_OK);
    assert_int_equal(po->na, 2);
    assert_int_equal(po->active[1], 5);
    assert_int_equal(mf_predict_set(po, "active", "1x", &e), MF_EINVAL);
    assert_int_equal(po->na, 2);
    assert_int_equal(mf_predict_set(po, "pressure", "1,,2", &e), MF_EINVAL);
    assert_int_equal(po->np, 35);
    mf_predict_options_free(po);
    assert_null(mf_predict_options_alloc("wobble", &e));
    assert_non_null(strstr(e.msg, "unknown model 'wobble'"));
    /* the diagnosis of a Joule recording, its document and figure */
    mf_dataset *j = NULL;
    mf_diagnosis *dg = NULL;
    assert_int_equal(mf_dataset_open("datasets/cpla-ref/joule_50mA_1.csv", NULL, 0, &j, &e),
                     MF_OK);
    assert_int_equal(mf_diagnosis_run(j, NULL, 0, NULL, &dg, &e), MF_OK);
    json_t *dj = mf_diagnosis_json(dg, j);
    assert_string_equal(json_string_value(json_object_get(dj, "verdict")), "none");
    json_decref(dj);
    json_t *df = mf_diagnosis_figure(dg);
    assert_non_null(json_object_get(df, "regions"));
    json_decref(df);
    mf_diagnosis_free(dg);
    assert_int_equal(mf_diagnosis_run(file, NULL, 0, NULL, &dg, &e), MF_OK); /* a TMA run */
    mf_diagnosis_free(dg);
    mf_dataset_free(j);
    mf_dataset_free(file);
}

/* Every function that makes an object into *out sets it NULL when it
 * fails, whatever the caller left there (include/matfit: "NULL on
 * error"); a caller that frees *out after a failure frees nothing. */
static void test_out_null_on_failure(void **s)
{
    (void)s;
    static int sentinel;
    void *const poison = &sentinel;
    mf_error err = {0};
    const char *tensile = "# test = tensile\n# temperature_C = 25\nstrain,stress_MPa\n0,0\n"
                          "0.001,1\n0.002,2\n0.003,3\n0.004,4\n";
    mf_dataset *ds = NULL;
    assert_int_equal(mf_dataset_read_mem("t.csv", tensile, strlen(tensile), 0, &ds, &err),
                     MF_OK);
    /* a tensile reading handed to every fit that takes another kind */
    mf_dsc_result *d = poison;
    assert_int_not_equal(mf_dsc_fit(ds, NULL, &d, &err), MF_OK);
    assert_null(d);
    mf_tma_result *t = poison;
    assert_int_not_equal(mf_tma_fit(ds, NULL, &t, &err), MF_OK);
    assert_null(t);
    mf_resistivity_result *r = poison;
    assert_int_not_equal(mf_resistivity_fit(ds, NULL, &r, &err), MF_OK);
    assert_null(r);
    mf_joule_result *j = poison;
    assert_int_not_equal(mf_joule_fit(ds, NULL, &j, &err), MF_OK);
    assert_null(j);
    mf_modulus_result *m = poison;
    assert_int_not_equal(mf_modulus_fit(NULL, 0, 25, NAN, &m, &err), MF_OK);
    assert_null(m);
    mf_dataset_free(ds);
    /* the readers, on what they refuse */
    ds = poison;
    assert_int_not_equal(mf_dataset_read_mem("b.csv", "x", 1, 0, &ds, &err), MF_OK);
    assert_null(ds);
    ds = poison;
    assert_int_not_equal(mf_dataset_read("/nonexistent/b.csv", 0, &ds, &err), MF_OK);
    assert_null(ds);
    ds = poison;
    assert_int_not_equal(mf_dataset_open("/nonexistent/b.csv", NULL, 0, &ds, &err), MF_OK);
    assert_null(ds);
    ds = poison;
    assert_int_not_equal(mf_dataset_open_mem("b.txt", "\x01\x02", 2, NULL, 0, &ds, &err), MF_OK);
    assert_null(ds);
    mf_params *P = poison;
    assert_int_not_equal(mf_params_parse("p.json", "{", 1, &P, &err), MF_OK);
    assert_null(P);
    P = poison;
    assert_int_not_equal(mf_params_read("/nonexistent/p.json", &P, &err), MF_OK);
    assert_null(P);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_binding_api),
        cmocka_unit_test(test_out_null_on_failure),
        cmocka_unit_test(test_reference_batch_truth),
        cmocka_unit_test(test_fitset_messages),
    };
    return cmocka_run_group_tests_name("pipeline", tests, NULL, NULL);
}
