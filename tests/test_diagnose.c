/* The diagnosis on recordings with concealed effects (datasets/concealed/,
 * written by datasets/gen/generate.c with physics richer than the
 * registry's; the truth in datasets/concealed.truth.json):
 *   ≥ 90 % of the mechanism cases named correctly; every clean recording
 *   `none`; every effect outside the registry a mismatch with a region
 *   covering it and the verdict `unexplained`; after a correct
 *   identification at least 90 % of the excess variance gone, mostly to
 *   within 1.2× the noise floor. */
#include "harness.h"

#include <gsl/gsl_errno.h>
#include <jansson.h>

#include "matfit/diagnose.h"

static void test_concealed(void **s)
{
    (void)s;
    json_error_t je;
    json_t *truth = json_load_file("datasets/concealed.truth.json", 0, &je);
    assert_non_null(truth);
    json_t *files = json_object_get(truth, "files");
    const char *name;
    json_t *t;
    int mech = 0, mech_ok = 0, clean = 0, outside = 0, tight = 0;
    json_object_foreach(files, name, t)
    {
        if (strncmp(name, "rec_", 4) != 0)
            continue; /* the joule recordings */
        const char *effect = json_string_value(json_object_get(t, "effect"));
        char path[256];
        snprintf(path, sizeof path, "datasets/concealed/%s", name);
        mf_error err = {0};
        mf_dataset *ds = NULL;
        assert_int_equal(mf_dataset_read(path, 0, &ds, &err), MF_OK);
        mf_diag_joule *j = NULL;
        mf_diag_model m;
        assert_int_equal(mf_diag_joule_alloc(ds, NULL, 0, &j, &m, &err), MF_OK);
        mf_diag_result *r = NULL;
        assert_int_equal(mf_diagnose(&m, &r, &err), MF_OK);
        if (strcmp(effect, "none") == 0) {
            clean++;
            if (strcmp(r->verdict, "none") != 0)
                print_error("%s: clean, verdict %s\n", name, r->verdict);
            assert_string_equal(r->verdict, "none");
            assert_false(r->mismatch);
        } else if (strncmp(effect, "outside:", 8) == 0) {
            outside++;
            double ev = json_number_value(json_object_get(t, "event_s"));
            int covered = 0;
            for (size_t k = 0; k < r->nregions; k++)
                covered |= r->region_from[k] <= ev && ev <= r->region_to[k];
            if (!r->mismatch || !covered || strcmp(r->verdict, "unexplained") != 0)
                print_error("%s: %s at %.1f s: mismatch %d, covered %d, verdict %s\n",
                            name, effect, ev, r->mismatch, covered, r->verdict);
            assert_true(r->mismatch);
            assert_true(covered);
            assert_string_equal(r->verdict, "unexplained");
        } else {
            mech++;
            if (strcmp(r->verdict, effect) == 0) {
                mech_ok++;
                assert_true(r->explained >= 0.90);
                tight += r->rmse_after <= 1.2 * r->noise_sd;
            } else {
                print_message("%s: %s (strength %.2f, phi %.2f) read as %s\n", name,
                              effect, json_number_value(json_object_get(t, "strength")),
                              json_number_value(json_object_get(t, "noise_phi")),
                              r->verdict);
            }
        }
        mf_diag_result_free(r);
        mf_diag_joule_free(j);
        mf_dataset_free(ds);
    }
    print_message("mechanisms %d/%d named, %d of them to within 1.2x the floor; "
                  "%d clean; %d outside\n",
                  mech_ok, mech, tight, clean, outside);
    assert_true(mech >= 30 && clean >= 6 && outside >= 3);
    assert_true(mech_ok >= 0.9 * mech);
    assert_true(2 * tight > mech_ok); /* "mostly" */
    json_decref(truth);
}

/* The noise floor of pure AR(1) noise on a smooth curve, from the data.
 * (The difference estimator is ill-conditioned for φ above ~0.6, where
 * the pipeline refines φ from the base residuals; tested up to 0.6.) */
static void test_noise_floor(void **s)
{
    (void)s;
    unsigned long x = 12345;
    for (int k = 0; k < 5; k++) {
        double phi = 0.15 * k, sd = 0.1, e = 0;
        size_t n = 4000;
        double *y = malloc(n * sizeof *y);
        for (size_t i = 0; i < n; i++) {
            /* Box–Muller from a small LCG */
            x = x * 6364136223846793005UL + 1442695040888963407UL;
            double u1 = ((x >> 11) + 0.5) / 9007199254740992.0;
            x = x * 6364136223846793005UL + 1442695040888963407UL;
            double u2 = ((x >> 11) + 0.5) / 9007199254740992.0;
            double g = sqrt(-2 * log(u1)) * cos(2 * 3.141592653589793 * u2);
            e = i ? phi * e + sd * sqrt(1 - phi * phi) * g : sd * g;
            y[i] = 30 + 20 * (1 - exp(-(double)i / 800)) + e;
        }
        double est, f;
        mf_noise_ar1(y, n, &est, &f);
        assert_close_abs(f, phi, 0.08);
        assert_close_rel(est, sd, 0.12);
        free(y);
    }
}

/* Beyond joule: TMA runs of printed parts (shrinkage, indentation) and
 * clean runs, from the same generator. */
static void test_concealed_tma(void **s)
{
    (void)s;
    json_t *truth = json_load_file("datasets/concealed.truth.json", 0, NULL);
    assert_non_null(truth);
    const char *name;
    json_t *t;
    int mech = 0, ok = 0, clean = 0;
    json_object_foreach(json_object_get(truth, "files"), name, t)
    {
        if (strncmp(name, "tma_", 4) != 0)
            continue;
        const char *effect = json_string_value(json_object_get(t, "effect"));
        char path[256];
        snprintf(path, sizeof path, "datasets/concealed/%s", name);
        mf_dataset *ds = NULL;
        mf_error err = {0};
        assert_int_equal(mf_dataset_read(path, 0, &ds, &err), MF_OK);
        mf_diag_tma *tm = NULL;
        mf_diag_model m;
        assert_int_equal(mf_diag_tma_alloc(ds, &tm, &m, &err), MF_OK);
        mf_diag_result *r = NULL;
        assert_int_equal(mf_diagnose(&m, &r, &err), MF_OK);
        if (strcmp(effect, "none") == 0) {
            clean++;
            assert_string_equal(r->verdict, "none");
        } else {
            mech++;
            ok += strcmp(r->verdict, effect) == 0;
        }
        mf_diag_result_free(r);
        mf_diag_tma_free(tm);
        mf_dataset_free(ds);
    }
    print_message("tma: %d/%d named, %d clean\n", ok, mech, clean);
    assert_true(mech >= 12 && clean >= 2);
    assert_true(ok >= 0.9 * mech);
    json_decref(truth);
}

int main(void)
{
    gsl_set_error_handler_off();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_noise_floor),
        cmocka_unit_test(test_concealed),
        cmocka_unit_test(test_concealed_tma),
    };
    return cmocka_run_group_tests_name("diagnose", tests, NULL, NULL);
}
