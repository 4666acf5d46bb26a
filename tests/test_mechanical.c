/* Mechanical fits recover the generator's truth: per-specimen modulus
 * within 2 % (1.5 % below Tg), E(T) parameters inside their reported 95 %
 * intervals at about the expected rate. */
#define _GNU_SOURCE
#include "harness.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_randist.h>

#include "matfit/modulus.h"
#include "synth.h"

static mf_dataset *read_buf(char *buf, size_t len)
{
    mf_error e = {0};
    mf_dataset *ds = NULL;
    if (mf_dataset_read_mem("synth.csv", buf, len, 0, &ds, &e) != MF_OK) {
        print_error("%s\n", e.msg);
        fail();
    }
    free(buf);
    return ds;
}

static int specimen(const struct synth_tensile *p, gsl_rng *rng,
                    const mf_specimen_options *o, mf_specimen *sp)
{
    char *buf;
    size_t len;
    FILE *fp = open_memstream(&buf, &len);
    synth_tensile(fp, p, rng);
    fclose(fp);
    mf_dataset *ds = read_buf(buf, len);
    mf_error e = {0};
    int rc = mf_specimen_fit(ds, o, sp, &e);
    if (rc != MF_OK)
        print_error("%s\n", e.msg);
    mf_dataset_free(ds);
    return rc;
}

static void test_specimen_truth(void **s)
{
    (void)s;
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 638);
    for (int k = 0; k < 120; k++) {
        struct synth_tensile p;
        synth_tensile_default(&p);
        int glassy = k % 2 == 0;
        p.temperature_C = glassy ? gsl_ran_flat(rng, 20, 50) : gsl_ran_flat(rng, 60, 90);
        p.E = glassy ? exp(gsl_ran_flat(rng, log(3e8), log(4e9)))
                     : exp(gsl_ran_flat(rng, log(5e6), log(8e7)));
        p.prop_limit = glassy ? gsl_ran_flat(rng, 0.006, 0.02) : gsl_ran_flat(rng, 0.03, 0.1);
        p.sigma_u = p.E * p.prop_limit * gsl_ran_flat(rng, 1.3, 2.5);
        p.strain_end = p.prop_limit * 2 + 0.01;
        p.toe = gsl_rng_uniform(rng) < 0.3 ? gsl_ran_flat(rng, 0.001, 0.004) : 0;
        p.sample_hz = gsl_ran_flat(rng, 10, 50);
        p.noise_N = gsl_ran_flat(rng, 0.01, 0.08);
        p.width_mm = gsl_ran_flat(rng, 10, 13);
        p.thickness_mm = gsl_ran_flat(rng, 1.5, 4);
        p.force_extension = k % 3 == 0;
        mf_specimen sp;
        assert_int_equal(specimen(&p, rng, NULL, &sp), MF_OK);
        double tol = glassy ? 0.015 : 0.02;
        if (fabs(sp.modulus_Pa - p.E) > tol * p.E)
            print_error("case %d: E %.4g vs %.4g (%s, toe %.4g/%.4g, note "
                        "'%s')\n",
                        k, sp.modulus_Pa, p.E, glassy ? "glassy" : "rubbery",
                        sp.toe_strain, p.toe / 2, sp.method_note);
        assert_close_rel(sp.modulus_Pa, p.E, tol);
        /* the proportional limit: not before the true end of the linear
         * part, and not after the curve departs from the line by the
         * larger of 1.5 % and six noise sd (what the data can resolve) */
        double e0 = p.prop_limit + p.toe / 2, e1 = e0;
        double snoise = p.noise_N / (p.width_mm * p.thickness_mm) * 1e6;
        while (e1 < p.strain_end) {
            double line = p.E * (e1 - p.toe / 2);
            double dev = line - synth_tensile_stress(&p, e1);
            if (dev > fmax(0.015 * line, 6 * snoise))
                break;
            e1 += 1e-5;
        }
        if (sp.prop_limit_strain < 0.9 * e0 || sp.prop_limit_strain > e1)
            print_error("case %d: proportional limit %.4g outside [%.4g, %.4g]\n",
                        k, sp.prop_limit_strain, 0.9 * e0, e1);
        assert_true(sp.prop_limit_strain >= 0.9 * e0 && sp.prop_limit_strain <= e1);
        if (p.toe > 0 && fabs(sp.toe_strain - p.toe / 2) > 0.3 * p.toe)
            print_error("case %d (%s): toe %.4g vs %.4g, E %.3g, pl %.3g, "
                        "noise %.3g N, hz %.1f\n",
                        k, glassy ? "glassy" : "rubbery", sp.toe_strain,
                        p.toe / 2, p.E, p.prop_limit, p.noise_N, p.sample_hz);
        /* a toe that is found is found right; a large one is always found
         * (a short one on a soft, noisy curve is below the resolution of
         * the slope windows, and the modulus above shows it harmless) */
        if (sp.toe_strain > 0)
            assert_close_abs(sp.toe_strain, p.toe / 2, 0.3 * fmax(p.toe, 0.001));
        if (p.toe >= 0.003)
            assert_true(sp.toe_strain > 0);
    }
    gsl_rng_free(rng);
}

static void test_methods(void **s)
{
    (void)s;
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 5);
    struct synth_tensile p;
    synth_tensile_default(&p);
    mf_specimen_options o;
    mf_specimen_options_default(&o);
    for (int m = MF_MODULUS_CHORD; m <= MF_MODULUS_TANGENT; m++) {
        o.method = m;
        mf_specimen sp;
        assert_int_equal(specimen(&p, rng, &o, &sp), MF_OK);
        assert_close_rel(sp.modulus_Pa, p.E, 0.015);
        assert_int_equal(sp.method, m);
    }
    gsl_rng_free(rng);
}

static void test_grubbs(void **s)
{
    (void)s;
    /* Grubbs' table, α = 0.05 two-sided: n = 5 → 1.715, n = 10 → 2.290 */
    assert_close_abs(mf_grubbs_critical(5, 0.05), 1.715, 0.002);
    assert_close_abs(mf_grubbs_critical(10, 0.05), 2.290, 0.002);
    mf_specimen sp[6] = {{.temperature_C = 25, .modulus_Pa = 1.00e9},
                         {.temperature_C = 25, .modulus_Pa = 1.01e9},
                         {.temperature_C = 25, .modulus_Pa = 0.99e9},
                         {.temperature_C = 25, .modulus_Pa = 1.005e9},
                         {.temperature_C = 25, .modulus_Pa = 0.995e9},
                         {.temperature_C = 25, .modulus_Pa = 1.30e9}};
    mf_modulus_result *r = NULL;
    assert_int_equal(mf_modulus_fit(sp, 6, 25, 55, &r, NULL), MF_OK);
    assert_int_equal(r->ngroups, 1);
    assert_int_equal(r->groups[0].n, 6);
    int flagged = 0;
    for (int k = 0; k < 6; k++)
        flagged += r->groups[0].outlier[k];
    assert_int_equal(flagged, 1);
    assert_int_equal(r->groups[0].outlier[5], 1);
    assert_false(r->fitted); /* one temperature: no E(T) */
    mf_modulus_result_free(r);
}

/* E(T) with 10 temperatures × 5 specimens, 3 % specimen scatter: the true
 * parameters inside the reported 95 % intervals at about 95 %. */
static void test_et_coverage(void **s)
{
    (void)s;
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 1640);
    static const double temps[10] = {25, 35, 45, 50, 55, 60, 65, 70, 75, 80};
    int inside = 0, total = 0, best_ll = 0;
    const int N = 60;
    for (int k = 0; k < N; k++) {
        double p[4] = {exp(gsl_ran_flat(rng, log(5e8), log(3e9))),
                       exp(gsl_ran_flat(rng, log(3e6), log(3e7))),
                       gsl_ran_flat(rng, 50, 62), gsl_ran_flat(rng, 40, 120)};
        mf_specimen sp[50];
        for (int i = 0; i < 50; i++) {
            double T = temps[i / 5];
            double E = p[1] + (p[0] - p[1]) /
                                  (1 + pow((T + 273.15) / (p[2] + 273.15), p[3]));
            sp[i] = (mf_specimen){.temperature_C = T,
                                  .modulus_Pa = E * exp(gsl_ran_gaussian(rng, 0.03))};
        }
        mf_modulus_result *r = NULL;
        assert_int_equal(mf_modulus_fit(sp, 50, 25, 55, &r, NULL), MF_OK);
        assert_true(r->fitted);
        const mf_et_model *m = &r->models[0];
        assert_string_equal(m->name, "log_logistic");
        assert_true(m->ok);
        best_ll += r->best == 0;
        for (int j = 0; j < 4; j++) {
            if (!m->lsq->estimated[j])
                continue;
            total++;
            inside += fabs(m->lsq->value[j] - p[j]) <= 1.96 * m->lsq->se[j];
        }
        mf_modulus_result_free(r);
    }
    double rate = (double)inside / total;
    if (rate < 0.88 || rate > 0.99)
        print_error("coverage %.3f of %d\n", rate, total);
    assert_true(total >= 4 * N * 0.9);
    assert_true(rate >= 0.88 && rate <= 0.99);
    /* the true family is preferred by AICc more often than not */
    assert_true(best_ll > N / 2);
    gsl_rng_free(rng);
}

/* The paper's numbers from the reference E(T): 1 GPa at 25 °C, 13.6 MPa at
 * 80 °C (98.6 % reduction), E(55)/E(25) = 60 %. */
static void test_et_paper(void **s)
{
    (void)s;
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 3);
    static const double temps[10] = {25, 35, 45, 50, 55, 60, 65, 70, 75, 80};
    mf_specimen sp[50];
    for (int i = 0; i < 50; i++)
        sp[i] = (mf_specimen){.temperature_C = temps[i / 5],
                              .modulus_Pa = synth_cpla_modulus(temps[i / 5]) *
                                            exp(gsl_ran_gaussian(rng, 0.02))};
    mf_modulus_result *r = NULL;
    assert_int_equal(mf_modulus_fit(sp, 50, 25, 55, &r, NULL), MF_OK);
    assert_close_rel(r->E_room, 1.0e9, 0.03);
    assert_close_rel(r->E_max_T, 13.6e6, 0.10);
    assert_close_abs(r->reduction, 0.986, 0.003);
    assert_close_abs(r->ratio_tg, 0.60, 0.05);
    assert_true(r->onset_C > 45 && r->onset_C < 57);
    mf_modulus_result_free(r);
    gsl_rng_free(rng);
}

int main(void)
{
    gsl_set_error_handler_off();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_specimen_truth),
        cmocka_unit_test(test_methods),
        cmocka_unit_test(test_grubbs),
        cmocka_unit_test(test_et_coverage),
        cmocka_unit_test(test_et_paper),
    };
    return cmocka_run_group_tests_name("mechanical", tests, NULL, NULL);
}
