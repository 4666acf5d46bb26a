/* The FORMATS.md v1 reader: what it accepts and how it refuses. */
#include "harness.h"

#include <sys/wait.h>
#include <unistd.h>

#include "matfit/dataset.h"
#include "matfit/import.h"
#include "matfit/slurp.h"

static mf_dataset *read_ok(const char *text)
{
    mf_error err = {0};
    mf_dataset *ds = NULL;
    int rc = mf_dataset_read_mem("mem.csv", text, strlen(text), 0, &ds, &err);
    if (rc != MF_OK)
        print_error("unexpected error: %s\n", err.msg);
    assert_int_equal(rc, MF_OK);
    return ds;
}

/* Reads text expecting failure; the message must contain each of the
 * fragments (file:line and what was expected). */
static void read_bad(const char *text, const char *frag1, const char *frag2)
{
    mf_error err = {0};
    mf_dataset *ds = NULL;
    int rc = mf_dataset_read_mem("bad.csv", text, strlen(text), 0, &ds, &err);
    assert_int_not_equal(rc, MF_OK);
    assert_null(ds);
    if (!strstr(err.msg, frag1) || (frag2 && !strstr(err.msg, frag2))) {
        print_error("message '%s' lacks '%s' / '%s'\n", err.msg, frag1,
                    frag2 ? frag2 : "");
        fail();
    }
}

static void test_basic_tensile(void **s)
{
    (void)s;
    mf_dataset *ds = read_ok("# test = tensile\n# temperature_C = 25\n"
                             "# operator = ann\n"
                             "strain,stress_MPa\n0,0\n0.001,1\n0.002,2\n"
                             "0.003,3\n0.004,4\n");
    assert_string_equal(mf_dataset_kind(ds), "tensile");
    assert_int_equal(mf_dataset_rows(ds), 5);
    assert_int_equal(mf_dataset_header_line(ds), 4);
    assert_int_equal(mf_dataset_row_line(ds, 0), 5);
    const double *e = mf_dataset_column(ds, "strain", NULL);
    assert_non_null(e);
    assert_close_abs(e[4], 0.004, 0);
    double t;
    assert_int_equal(mf_dataset_meta_number(ds, "temperature_C", &t, NULL), 0);
    assert_close_abs(t, 25, 0);
    assert_string_equal(mf_dataset_meta_string(ds, "operator"), "ann");
    mf_dataset_free(ds);
}

static void test_bom_crlf_blank_order_extra(void **s)
{
    (void)s;
    mf_dataset *ds = read_ok("\xEF\xBB\xBF# test : dsc\r\n# mass_mg = 5.2\r\n"
                             "# rate_C_per_min = 10\r\n\r\n"
                             "note,heat_flow_mW,temperature_C\r\n"
                             "a,1.5,30\r\n\r\nb,1.25,31\r\n"
                             "c,1e0,32\r\nd,-2.5E-1,33\r\n"
                             "e,1,34\r\nf,1,35\r\ng,1,36\r\nh,1,37\r\n"
                             "i,1,38\r\nj,1,39\r\nk,1,40\r\nl,1,41\r\n"
                             "m,1,42\r\nn,1,43\r\no,1,44\r\np,1,45\r\n"
                             "q,1,46\r\nr,1,47\r\ns,1,48\r\nt,1,49\r\n");
    assert_string_equal(mf_dataset_kind(ds), "dsc");
    assert_int_equal(mf_dataset_rows(ds), 20);
    const double *T = mf_dataset_column(ds, "temperature_C", NULL);
    const double *q = mf_dataset_column(ds, "heat_flow_mW", NULL);
    assert_close_abs(T[1], 31, 0);
    assert_close_abs(q[3], -0.25, 0);
    assert_int_equal(mf_dataset_col_is_read(ds, 0), 0); /* extra: ignored */
    assert_int_equal(mf_dataset_row_line(ds, 1), 8);     /* blank skipped */
    mf_dataset_free(ds);
}

static void test_alternatives(void **s)
{
    (void)s;
    mf_dataset *ds = read_ok("# test = uniaxial\n# mode = planar\n"
                             "strain,stress_MPa\n0.1,0.2\n0.5,0.4\n1.0,0.9\n");
    assert_true(mf_dataset_has(ds, "stretch"));
    const double *l = mf_dataset_column(ds, "stretch", NULL);
    const double *p = mf_dataset_column(ds, "nominal_stress_MPa", NULL);
    assert_close_abs(l[2], 2.0, 1e-15);
    assert_close_abs(p[1], 0.4, 0);
    mf_dataset_free(ds);
    ds = read_ok("# test = bending\npressure_kPa,active,joint1_deg\n"
                 "68.94757293168361,1,10\n");
    const double *psi = mf_dataset_column(ds, "pressure_psi", NULL);
    assert_close_rel(psi[0], 10.0, 1e-14);
    mf_error err = {0};
    assert_null(mf_dataset_column(ds, "joint2_deg", &err));
    assert_non_null(strstr(err.msg, "joint2_deg"));
    mf_dataset_free(ds);
}

static void test_meta_accessors(void **s)
{
    (void)s;
    mf_dataset *ds = read_ok("# test = tma\n# initial_height_mm = 1.7\n"
                             "# rate_C_per_min = 3\n# sample = A\n"
                             "temperature_C,dimension_change_um\n"
                             "20,0\n21,1\n22,2\n23,3\n24,4\n25,5\n26,6\n"
                             "27,7\n");
    double v;
    mf_error err = {0};
    assert_int_equal(mf_dataset_meta_number(ds, "sample", &v, &err),
                     MF_EINPUT);
    assert_non_null(strstr(err.msg, "mem.csv:4"));
    assert_int_equal(mf_dataset_meta_number(ds, "absent_mm", &v, &err),
                     MF_EINPUT);
    assert_non_null(strstr(err.msg, "absent_mm"));
    assert_int_equal(mf_dataset_meta_number_or(ds, "absent_mm", 7, &v, &err),
                     MF_OK);
    assert_close_abs(v, 7, 0);
    assert_null(mf_dataset_meta_string(ds, "absent"));
    mf_dataset_free(ds);
}

static void test_errors_located(void **s)
{
    (void)s;
    read_bad("strain,stress_MPa\n0,0\n", "bad.csv:1", "test");
    read_bad("# test = nonsense\nx\n1\n", "bad.csv:1", "not a kind");
    read_bad("# test = tensile\nstrain,stress_MPa\n0,0\n", "temperature_C",
             "required");
    read_bad("# test = tensile\n# temperature_C = 25\nstrain\n0\n0\n0\n0\n0\n",
             "bad.csv:3", "stress_MPa");
    read_bad("# test = tensile\n# temperature_C = 25\nstrain,stress_MPa\n"
             "0,0\n0.1,abc\n",
             "bad.csv:5", "expected a number");
    read_bad("# test = tensile\n# temperature_C = 25\nstrain,stress_MPa\n"
             "0,0\n0.1,nan\n",
             "bad.csv:5", "finite");
    read_bad("# test = tensile\n# temperature_C = 25\nstrain,stress_MPa\n"
             "0,0\n0.1,1,7\n",
             "bad.csv:5", "expected 2");
    read_bad("# test = tensile\n# temperature_C = 25\nstrain,stress_MPa\n"
             "0,0\n0.1,1\n",
             "bad.csv:3", "at least 5");
    read_bad("# test = tensile\n# temperature_C = warm\nstrain,stress_MPa\n"
             "0,0\n",
             "bad.csv:2", "number");
    read_bad("# test = dsc\n# mass_mg = 5\n# rate_C_per_min = 10\n# exo = left\n"
             "temperature_C,heat_flow_mW\n1,1\n",
             "bad.csv:4", "up");
    read_bad("# test = tensile\n# test = dsc\n", "bad.csv:2", "twice");
    read_bad("", "bad.csv", "test");
    read_bad("# test = tensile\n# temperature_C = 25\n", "bad.csv", "header");
    read_bad("# test = tensile\n# temperature_C = 25\nstrain,strain\n",
             "bad.csv:3", "twice");
    read_bad("# test = joule\n# length_mm = 1\n# width_mm = 1\n"
             "# thickness_mm = 1\n# mass_g = 1\ntime_s,current_A,temperature_C\n",
             "bad.csv", "ambient_C");
    read_bad("# test = tensile\n# temperature_C = 25\nstrain,stress_MPa\n"
             "0,0x10\n",
             "bad.csv:4", "number");
    read_bad("# test = tensile\n# temperature_C = 25\nstrain,stress_MPa\n0,0\n"
             "# late = 1\n",
             "bad.csv:5", "after the header");
}

/* A file of any length streams: 200 000 rows through the reader. */
static void test_long_file(void **s)
{
    (void)s;
    size_t n = 200000;
    size_t cap = n * 40 + 200;
    char *buf = malloc(cap);
    assert_non_null(buf);
    size_t o = (size_t)snprintf(buf, cap,
                                "# test = joule\n# length_mm = 10\n"
                                "# width_mm = 10\n# thickness_mm = 2\n"
                                "# density_kg_m3 = 1210\n# ambient_C = 22\n"
                                "time_s,current_A,temperature_C\n");
    for (size_t i = 0; i < n; i++)
        o += (size_t)snprintf(buf + o, cap - o, "%zu.5,0.05,%zu.25\n", i,
                              i % 100);
    mf_error err = {0};
    mf_dataset *ds = NULL;
    assert_int_equal(mf_dataset_read_mem("long.csv", buf, o, 0, &ds, &err),
                     MF_OK);
    assert_int_equal(mf_dataset_rows(ds), n);
    const double *t = mf_dataset_column(ds, "time_s", NULL);
    assert_close_abs(t[n - 1], (double)(n - 1) + 0.5, 0);
    assert_int_equal(mf_dataset_row_line(ds, n - 1), (long)(n + 7));
    mf_dataset_free(ds);
    /* the same from a file (over a megabyte: mapped, not copied), and a
     * file that stops in the middle of its last row */
    char path[] = "/tmp/mf_long_XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    FILE *fp = fdopen(fd, "w");
    assert_non_null(fp);
    assert_int_equal(fwrite(buf, 1, o, fp), o);
    fclose(fp);
    assert_int_equal(mf_dataset_read(path, 0, &ds, &err), MF_OK);
    assert_int_equal(mf_dataset_rows(ds), n);
    t = mf_dataset_column(ds, "time_s", NULL);
    assert_close_abs(t[n - 1], (double)(n - 1) + 0.5, 0);
    mf_dataset_free(ds);
    assert_int_equal(truncate(path, (off_t)o - 2), 0); /* "…,99.2", no newline */
    assert_int_equal(mf_dataset_read(path, 0, &ds, &err), MF_OK);
    assert_close_abs(mf_dataset_column(ds, "temperature_C", NULL)[n - 1], 99.2, 1e-12);
    mf_dataset_free(ds);
    unlink(path);
    free(buf);
}

static void test_any_kind(void **s)
{
    (void)s;
    mf_error err = {0};
    mf_dataset *ds = NULL;
    const char *t = "# test = nist-strd\nx,y\n1,2\n3,4\n";
    assert_int_equal(mf_dataset_read_mem("n.csv", t, strlen(t), 0, &ds, &err),
                     MF_EINPUT);
    assert_int_equal(
        mf_dataset_read_mem("n.csv", t, strlen(t), MF_READ_ANY_KIND, &ds, &err),
        MF_OK);
    assert_int_equal(mf_dataset_rows(ds), 2);
    mf_dataset_free(ds);
}

/* Every number the reader converts is the double strtod gives, bit for
 * bit: random decimals of 1–25 digits, leading zeros, signs, exponents
 * from −340 to 280 (the fast exact path, its strtod fallback, subnormals
 * and underflow), in
 * plain and in quoted fields (libcsv's path). */
static void test_numbers_exact(void **s)
{
    (void)s;
    unsigned long x = 88172645463325252UL; /* xorshift, seeded */
    size_t n = 4000, cap = n * 96 + 256, len = 0;
    char *buf = malloc(cap), (*txt)[48] = malloc(n * sizeof *txt);
    assert_non_null(buf);
    assert_non_null(txt);
    len += (size_t)snprintf(buf + len, cap - len, "# test = tensile\n# temperature_C = 25\nstrain,stress_MPa\n");
    for (size_t i = 0; i < n; i++) {
        char *t = txt[i];
        size_t k = 0;
        x ^= x << 13, x ^= x >> 7, x ^= x << 17;
        if (x % 3 == 0)
            t[k++] = '-';
        else if (x % 7 == 0)
            t[k++] = '+';
        int nd = 1 + (int)((x >> 8) % 25), dot = (int)((x >> 16) % (unsigned)(nd + 1));
        int lead0 = (x >> 24) % 4 == 0;
        for (int d = 0; d < nd; d++) {
            if (d == dot && d > 0)
                t[k++] = '.';
            x ^= x << 13, x ^= x >> 7, x ^= x << 17;
            t[k++] = (char)('0' + ((lead0 && d < 3) ? 0 : (int)(x % 10)));
        }
        if ((x >> 32) % 3 == 0)
            k += (size_t)snprintf(t + k, 48 - k, "e%d", (int)((x >> 40) % 621) - 340);
        t[k] = '\0';
        int quote = (x >> 50) % 5 == 0;
        len += (size_t)snprintf(buf + len, cap - len, quote ? "\"%s\",1\n" : "%s,1\n", t);
    }
    mf_error err = {0};
    mf_dataset *ds = NULL;
    int rc = mf_dataset_read_mem("num.csv", buf, len, 0, &ds, &err);
    if (rc != MF_OK)
        print_error("%s\n", err.msg);
    assert_int_equal(rc, MF_OK);
    const double *v = mf_dataset_column(ds, "strain", NULL);
    for (size_t i = 0; i < n; i++) {
        double w = strtod(txt[i], NULL);
        if (memcmp(&w, &v[i], sizeof w) != 0) {
            print_error("'%s': read %.17g, strtod %.17g\n", txt[i], v[i], w);
            fail();
        }
    }
    mf_dataset_free(ds);
    free(buf);
    free(txt);
}

/* MF_READ_HEAD: the metadata and the header only, so a file whose rows are
 * bad still tells what it is; its header is still checked. */
static void test_read_head(void **s)
{
    (void)s;
    const char *t = "# test = tensile\n# temperature_C = 25\nstrain,stress_MPa\n"
                    "0,0\n0.001,abc\n";
    mf_error err = {0};
    mf_dataset *ds = NULL;
    assert_int_not_equal(mf_dataset_read_mem("h.csv", t, strlen(t), 0, &ds, &err), MF_OK);
    assert_int_equal(mf_dataset_read_mem("h.csv", t, strlen(t), MF_READ_HEAD, &ds, &err),
                     MF_OK);
    assert_string_equal(mf_dataset_kind(ds), "tensile");
    assert_int_equal(mf_dataset_rows(ds), 0);
    assert_int_equal(mf_dataset_header_line(ds), 3);
    mf_dataset_free(ds);
    /* a header the kind does not accept is refused even so */
    const char *bad = "# test = tensile\n# temperature_C = 25\nfoo,bar\n0,0\n";
    ds = NULL;
    assert_int_not_equal(mf_dataset_read_mem("h2.csv", bad, strlen(bad), MF_READ_HEAD, &ds, &err),
                         MF_OK);
    assert_null(ds);
}

static void test_kinds_table(void **s)
{
    (void)s;
    /* the contract's seven, and the actuator's heating recording */
    assert_int_equal(mf_kind_count(), 8);
    assert_true(mf_kind_known("joule"));
    assert_true(mf_kind_known("actuator_heating"));
    assert_false(mf_kind_known("jouleX"));
}

/* A message given context keeps its cause (mf_fail may take err->msg as
 * an argument), and mf_error_at names the file once. */
static void test_error_context(void **s)
{
    (void)s;
    mf_error e = {0};
    mf_fail(&e, MF_EINPUT, "line 3: expected a number");
    assert_int_equal(mf_fail(&e, e.code, "the actuator model: %s", e.msg), MF_EINPUT);
    assert_string_equal(e.msg, "the actuator model: line 3: expected a number");
    assert_int_equal(mf_error_at(&e, "a.csv"), MF_EINPUT);
    assert_string_equal(e.msg, "a.csv: the actuator model: line 3: expected a number");
    mf_error_at(&e, "a.csv"); /* named already: unchanged */
    assert_string_equal(e.msg, "a.csv: the actuator model: line 3: expected a number");
    mf_error ok = {0};
    assert_int_equal(mf_error_at(&ok, "a.csv"), MF_OK); /* nothing to name */
    assert_string_equal(ok.msg, "");
    assert_int_equal(mf_error_at(NULL, "a.csv"), MF_OK);
}

/* A file that changes under the reader: a size other than the one it had
 * when opened is an error naming it (no partial read, no SIGBUS); a file
 * truncated while another process rewrites it, read over and over, gives
 * whole datasets or that error, never a signal. */
static void test_file_changing(void **s)
{
    (void)s;
    char path[] = "/tmp/mf_changing_XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    FILE *fp = fdopen(fd, "w");
    fprintf(fp, "# test = tma\n# initial_height_mm = 2\n# rate_C_per_min = 3\n"
                "time_s,temperature_C,dimension_change_um\n");
    for (int i = 0; i < 60000; i++)
        fprintf(fp, "%d,%.3f,%.5f\n", i, 25 + 0.001 * i, 0.1 * i);
    fclose(fp);
    struct stat st;
    assert_int_equal(stat(path, &st), 0);
    FILE *in = fopen(path, "rb");
    char *buf = NULL;
    size_t len = 0;
    mf_error e = {0};
    assert_int_equal(mf_slurp(in, path, (size_t)st.st_size + 4096, &buf, &len, &e), MF_EIO);
    assert_non_null(strstr(e.msg, "changed while it was read"));
    assert_non_null(strstr(e.msg, path));
    fclose(in);
    pid_t child = fork();
    if (child == 0) { /* the instrument: truncate and rewrite, 200 times */
        for (int k = 0; k < 200; k++) {
            FILE *w = fopen(path, "r+");
            if (w) {
                int wfd = fileno(w);
                if (ftruncate(wfd, st.st_size / 2) != 0 || ftruncate(wfd, st.st_size) != 0)
                    _exit(1);
                fclose(w);
            }
        }
        _exit(0);
    }
    for (int k = 0; k < 30; k++) {
        mf_dataset *ds = NULL;
        int rc = mf_dataset_open(path, NULL, 0, &ds, &e);
        assert_true(rc == MF_OK || rc == MF_EIO || rc == MF_EINPUT);
        mf_dataset_free(ds);
    }
    int status;
    waitpid(child, &status, 0);
    unlink(path);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_basic_tensile),
        cmocka_unit_test(test_bom_crlf_blank_order_extra),
        cmocka_unit_test(test_alternatives),
        cmocka_unit_test(test_meta_accessors),
        cmocka_unit_test(test_errors_located),
        cmocka_unit_test(test_long_file),
        cmocka_unit_test(test_any_kind),
        cmocka_unit_test(test_kinds_table),
        cmocka_unit_test(test_numbers_exact),
        cmocka_unit_test(test_read_head),
        cmocka_unit_test(test_error_context),
        cmocka_unit_test(test_file_changing),
    };
    return cmocka_run_group_tests_name("dataset", tests, NULL, NULL);
}
