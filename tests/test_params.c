/* The parameter file: exact round trip, validation of schema and units,
 * provenance with SHA-256, atomic writing. */
#include "harness.h"

#include <unistd.h>

#include "matfit/forms.h"
#include "matfit/params.h"
#include "matfit/sha256.h"

static char tmpdir[256];

static int setup(void **s)
{
    (void)s;
    snprintf(tmpdir, sizeof tmpdir, "/tmp/mf_params_XXXXXX");
    return mkdtemp(tmpdir) ? 0 : -1;
}

static int teardown(void **s)
{
    (void)s;
    char cmd[300];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmpdir);
    return system(cmd) == 0 ? 0 : -1;
}

static void sha256_vectors(void)
{
    /* FIPS 180-4 examples */
    char hex[65];
    mf_sha256 h;
    mf_sha256_init(&h);
    mf_sha256_update(&h, "abc", 3);
    mf_sha256_final(&h, hex);
    assert_string_equal(hex, "ba7816bf8f01cfea414140de5dae2223b00361a396177a9c"
                             "b410ff61f20015ad");
    mf_sha256_init(&h);
    const char *m = "abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq";
    mf_sha256_update(&h, m, strlen(m));
    mf_sha256_final(&h, hex);
    assert_string_equal(hex, "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167"
                             "f6ecedd419db06c1");
    mf_sha256_init(&h);
    for (int i = 0; i < 1000000; i++)
        mf_sha256_update(&h, "a", 1);
    mf_sha256_final(&h, hex);
    assert_string_equal(hex, "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e"
                             "046d39ccc7112cd0");
}

/* Both implementations on the FIPS vectors, and on each other over random
 * messages of every length up to 300 bytes fed in random pieces. */
static void test_sha256_vectors(void **s)
{
    (void)s;
    int hw = mf_sha256_set_hw(0);
    sha256_vectors();
    mf_sha256_set_hw(1);
    sha256_vectors();
    unsigned long x = 2463534242UL;
    unsigned char msg[300];
    for (size_t len = 0; len <= sizeof msg; len++) {
        for (size_t i = 0; i < len; i++) {
            x ^= x << 13, x ^= x >> 17, x ^= x << 5;
            msg[i] = (unsigned char)x;
        }
        char h0[65], h1[65];
        for (int way = 0; way < 2; way++) {
            mf_sha256_set_hw(way);
            mf_sha256 h;
            mf_sha256_init(&h);
            size_t i = 0;
            while (i < len) {
                x ^= x << 13, x ^= x >> 17, x ^= x << 5;
                size_t piece = 1 + x % 97;
                if (piece > len - i)
                    piece = len - i;
                mf_sha256_update(&h, msg + i, piece);
                i += piece;
            }
            mf_sha256_final(&h, way ? h1 : h0);
        }
        assert_string_equal(h0, h1);
    }
    mf_sha256_set_hw(hw);
}

static void write_file(const char *path, const char *text)
{
    FILE *fp = fopen(path, "w");
    assert_non_null(fp);
    fputs(text, fp);
    fclose(fp);
}

static mf_params *sample(void)
{
    char raw[300];
    snprintf(raw, sizeof raw, "%s/raw.csv", tmpdir);
    write_file(raw, "# test = tma\n# initial_height_mm = 1.7\n# operator = x\n"
                    "temperature_C,dimension_change_um\n20,0\n21,0.3\n"
                    "22,0.6\n23,0.9\n24,1.2\n25,1.5\n26,1.8\n27,2.1\n");
    mf_dataset *ds = NULL;
    assert_int_equal(mf_dataset_read(raw, 0, &ds, NULL), MF_OK);
    mf_prov *prov = mf_prov_alloc();
    assert_int_equal(mf_prov_add_dataset(prov, ds, NULL), MF_OK);
    mf_prov_add_setting(prov, "method", "two-line");
    mf_params *P = mf_params_alloc("CPLA", "test-batch");
    /* values that need all 17 digits to come back exactly */
    assert_int_equal(mf_params_set_scalar(P, "cte_below", "CTE below Tg",
                                          1.6900000000000001e-4, "1/K",
                                          1.0 / 3.0 * 1e-6, "ASTM E831", prov,
                                          NULL),
                     MF_OK);
    assert_int_equal(mf_params_set_scalar(P, "density", "density", 1210.0,
                                          "kg/m^3", NAN, "given", NULL, NULL),
                     MF_OK);
    mf_function fn = {0};
    snprintf(fn.form, sizeof fn.form, "linear");
    snprintf(fn.variable, sizeof fn.variable, "temperature_C");
    fn.npar = 3;
    const char *u[3] = {"ohm*m", "ohm*m/K", "degC"};
    double v[3] = {0.0123456789012345678, 3.3e-5, 25}, se[3] = {1e-5, 1e-7, NAN};
    for (int j = 0; j < 3; j++) {
        snprintf(fn.units[j], sizeof fn.units[j], "%s", u[j]);
        fn.value[j] = v[j];
        fn.se[j] = se[j];
    }
    fn.has_cov = 1;
    fn.cov[0] = 1e-10;
    fn.cov[4] = 1e-14;
    fn.cov[1] = fn.cov[3] = -5e-13;
    fn.range[0] = 22;
    fn.range[1] = 55;
    assert_int_equal(mf_params_set_function(P, "resistivity", "resistivity",
                                            "ohm*m", &fn, "linear", prov, NULL),
                     MF_OK);
    mf_prov_free(prov);
    mf_dataset_free(ds);
    return P;
}

static void test_roundtrip_exact(void **s)
{
    (void)s;
    mf_params *P = sample();
    char path[300];
    snprintf(path, sizeof path, "%s/p.json", tmpdir);
    assert_int_equal(mf_params_write(P, path, NULL), MF_OK);
    mf_params *Q = NULL;
    mf_error err = {0};
    assert_int_equal(mf_params_read(path, &Q, &err), MF_OK);
    char *a = mf_params_dumps(P), *b = mf_params_dumps(Q);
    assert_string_equal(a, b);
    free(a);
    free(b);
    mf_quantity q;
    assert_int_equal(mf_params_get(Q, "cte_below", &q, NULL), MF_OK);
    assert_true(q.value == 1.6900000000000001e-4);
    assert_true(q.se == 1.0 / 3.0 * 1e-6);
    assert_int_equal(mf_params_get(Q, "density", &q, NULL), MF_OK);
    assert_true(isnan(q.se));
    assert_int_equal(mf_params_get(Q, "resistivity", &q, NULL), MF_OK);
    assert_true(q.is_function);
    assert_true(q.fn.value[0] == 0.0123456789012345678);
    double y;
    assert_int_equal(mf_quantity_eval(&q, 35, &y, NULL), MF_OK);
    assert_close_rel(y, 0.0123456789012345678 + 3.3e-5 * 10, 1e-15);
    double sey = mf_quantity_eval_se(&q, 35);
    assert_close_rel(sey, sqrt(1e-10 + 100 * 1e-14 - 2 * 10 * 5e-13), 1e-6);
    /* provenance: the raw file's SHA-256 and its metadata */
    char *txt = mf_params_dumps(Q);
    char raw[300], hex[65];
    snprintf(raw, sizeof raw, "%s/raw.csv", tmpdir);
    mf_sha256_file(raw, hex, NULL);
    assert_non_null(strstr(txt, hex));
    assert_non_null(strstr(txt, "\"operator\": \"x\""));
    free(txt);
    mf_params_free(P);
    mf_params_free(Q);
}

static void expect_reject(const char *json, const char *frag)
{
    mf_params *P = NULL;
    mf_error err = {0};
    assert_int_equal(mf_params_parse("p.json", json, strlen(json), &P, &err),
                     MF_EINPUT);
    assert_null(P);
    if (!strstr(err.msg, frag)) {
        print_error("'%s' lacks '%s'\n", err.msg, frag);
        fail();
    }
}

#define HEAD "{\"schema\":\"matfit.params\",\"schema_version\":1,"             \
             "\"material\":\"m\",\"batch\":\"b\",\"created\":\"t\","
#define PROV "\"provenance\":{\"files\":[]}"

static void test_validation(void **s)
{
    (void)s;
    expect_reject("{", "p.json:1:");
    expect_reject("[]", "JSON object");
    expect_reject("{\"schema\":\"other\"}", "not a matfit parameter file");
    expect_reject("{\"schema\":\"matfit.params\",\"schema_version\":2}",
                  "schema_version 2 is not supported");
    expect_reject(HEAD "\"quantities\":{\"E\":{\"value\":1,\"unit\":\"MPa\","
                       "\"method\":\"x\"," PROV "}}}",
                  "'MPa' where 'Pa' is expected");
    expect_reject(HEAD "\"quantities\":{\"q\":{\"value\":1,\"unit\":\"furlong\","
                       "\"method\":\"x\"," PROV "}}}",
                  "furlong");
    expect_reject(HEAD "\"quantities\":{\"q\":{\"value\":\"1\",\"unit\":\"1\","
                       "\"method\":\"x\"," PROV "}}}",
                  "'value' must be a number");
    expect_reject(HEAD "\"quantities\":{\"q\":{\"value\":1,\"unit\":\"1\","
                       "\"stderr\":-1,\"method\":\"x\"," PROV "}}}",
                  "stderr");
    expect_reject(HEAD "\"quantities\":{\"q\":{\"value\":1,\"unit\":\"1\","
                       "\"method\":\"x\"}}}",
                  "provenance");
    expect_reject(HEAD "\"quantities\":{\"q\":{\"function\":{\"form\":\"cubic\"},"
                       "\"unit\":\"1\",\"method\":\"x\"," PROV "}}}",
                  "form");
    expect_reject(HEAD "\"quantities\":{\"q\":{\"value\":1,\"unit\":\"1\","
                       "\"method\":\"x\",\"provenance\":{\"files\":[{\"path\":"
                       "\"a\",\"sha256\":\"xyz\"}]}}}}",
                  "sha256");
    expect_reject("{\"schema\":\"matfit.params\",\"schema\":\"matfit.params\"}",
                  "p.json:1:");
}

static void test_refuses_bad_values(void **s)
{
    (void)s;
    mf_params *P = mf_params_alloc("m", "b");
    mf_error err = {0};
    assert_int_equal(mf_params_set_scalar(P, "E", "", 1e9, "MPa", NAN, "", NULL,
                                          &err),
                     MF_EINVAL);
    assert_int_equal(mf_params_set_scalar(P, "E", "", NAN, "Pa", NAN, "", NULL,
                                          &err),
                     MF_EINVAL);
    assert_int_equal(mf_params_count(P), 0);
    mf_params_free(P);
}

static void test_atomic_no_leftovers(void **s)
{
    (void)s;
    mf_params *P = sample();
    char path[300];
    snprintf(path, sizeof path, "%s/missing-dir/p.json", tmpdir);
    mf_error err = {0};
    assert_int_equal(mf_params_write(P, path, &err), MF_EIO);
    assert_non_null(strstr(err.msg, "missing-dir"));
    /* a successful write leaves exactly one file, no temporary */
    snprintf(path, sizeof path, "%s/only.json", tmpdir);
    assert_int_equal(mf_params_write(P, path, &err), MF_OK);
    char cmd[400];
    snprintf(cmd, sizeof cmd, "test $(ls '%s' | grep -c tmp) -eq 0", tmpdir);
    assert_int_equal(system(cmd), 0);
    mf_params_free(P);
}

/* Every form's analytic gradient against central differences, at random
 * parameters and abscissae over the ranges the fits use. */
static void test_form_gradients(void **s)
{
    (void)s;
    unsigned long x = 977UL;
#define U(a, b) (x ^= x << 13, x ^= x >> 7, x ^= x << 17, (a) + ((b) - (a)) * (double)(x % 1000003) / 1000003.0)
    for (size_t f = 0; f < mf_form_count(); f++) {
        const mf_form *F = mf_form_at(f);
        for (int trial = 0; trial < 300; trial++) {
            double p[MF_FORM_MAXP], xv;
            const char *n = F->name;
            if (!strcmp(n, "log_logistic") || !strcmp(n, "weibull") || !strcmp(n, "tanh")) {
                p[0] = U(0.5e9, 3e9);
                p[1] = U(1e6, 50e6);
                p[2] = U(40, 90);
                p[3] = !strcmp(n, "tanh") ? U(0.02, 0.5) : U(5, 120);
                xv = U(15, 110);
            } else if (!strcmp(n, "step")) {
                for (int k = 0; k < 6; k++)
                    p[k] = U(-2, 2);
                p[3] = U(40, 70);
                p[4] = U(0.2, 5);
                xv = p[3] + U(-10, 10);
            } else if (!strncmp(n, "ogden", 5)) {
                for (size_t k = 0; k < F->npar; k += 2) {
                    p[k] = U(-1e6, 1e6);
                    p[k + 1] = U(-8, 8);
                }
                xv = U(0.4, 6);
            } else {
                for (size_t k = 0; k < F->npar; k++)
                    p[k] = U(-5, 5);
                xv = U(-10, 10);
            }
            double g[MF_FORM_MAXP];
            F->grad(p, xv, g);
            for (size_t k = 0; k < F->npar; k++) {
                double h = 1e-6 * (fabs(p[k]) > 1e-3 ? fabs(p[k]) : 1e-3), q[MF_FORM_MAXP];
                memcpy(q, p, sizeof q);
                q[k] = p[k] + h;
                double up = F->eval(q, xv);
                q[k] = p[k] - h;
                double fd = (up - F->eval(q, xv)) / (2 * h);
                double scale = fabs(F->eval(p, xv)) / (fabs(p[k]) > 1e-3 ? fabs(p[k]) : 1e-3);
                if (!(fabs(g[k] - fd) <= 1e-6 * (fabs(fd) + scale) + 1e-12)) {
                    print_error("%s d/d%s at x = %g: %.10g, differences %.10g\n", n,
                                F->par[k], xv, g[k], fd);
                    fail();
                }
            }
        }
    }
#undef U
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sha256_vectors),
        cmocka_unit_test(test_form_gradients),
        cmocka_unit_test(test_roundtrip_exact),
        cmocka_unit_test(test_validation),
        cmocka_unit_test(test_refuses_bad_values),
        cmocka_unit_test(test_atomic_no_leftovers),
    };
    return cmocka_run_group_tests_name("params", tests, setup, teardown);
}
