/* "Every number right or flagged" (docs/PLAUSIBILITY.md): each case a
 * generator provokes, randomised, beside a clean twin on which matfit stays
 * silent — the plausibility table, a heat flow read in the wrong unit, a
 * constant response, a crosshead strain and the machine's compliance from
 * a gauge-length series, units given to params --set, a cycled silicone
 * recording, one point deciding an Ogden fit, the noise model's weights,
 * a file reached twice by a batch, values no instrument records, the
 * filler fraction's one rule, --strict. */
#include "harness.h"

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <unistd.h>

#include "matfit/batch.h"
#include "matfit/dsc.h"
#include "matfit/fitkind.h"
#include "matfit/hyperelastic.h"
#include "matfit/import.h"
#include "matfit/modulus.h"
#include "matfit/params.h"
#include "matfit/plausible.h"
#include "synth.h"

/* A memory stream's text, the caller's. */
static char *text_of(void (*write)(FILE *, void *), void *arg, size_t *len)
{
    char *buf = NULL;
    FILE *fp = open_memstream(&buf, len);
    write(fp, arg);
    fclose(fp);
    return buf;
}

static mf_dataset *open_text(const char *name, const char *txt, size_t len,
                             const mf_read_opts *o, mf_error *e)
{
    mf_dataset *ds = NULL;
    return mf_dataset_open_mem(name, txt, len, o, 0, &ds, e) == MF_OK ? ds : NULL;
}

static int has_warning(const mf_warnings *w, const char *needle)
{
    for (size_t i = 0; i < w->n; i++)
        if (strstr(w->w[i].message, needle))
            return 1;
    return 0;
}

/* The table itself: for every row and class, possible ⊇ plausible, a
 * source and a cause; a value inside is plausible, one outside the
 * plausible range but possible is implausible, one outside possible is
 * impossible — at random points of each range. */
static void test_table(void **s)
{
    (void)s;
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 26);
    assert_true(mf_plausible_count() >= 15);
    for (size_t i = 0; i < mf_plausible_count(); i++) {
        const mf_plausible_range *r = mf_plausible_at(i);
        assert_true(r->source[0] && r->cause[0] && r->unit[0]);
        assert_ptr_equal(mf_plausible_find(r->quantity), r);
        for (int c = 1; c < MF_NCLASSES; c++) {
            const double *p = r->plausible[c];
            assert_true(p[0] < p[1]);
            assert_true(p[0] >= r->possible[0] && p[1] <= r->possible[1]);
            double v = gsl_ran_flat(rng, p[0], p[1]);
            if (v == 0)
                continue;
            assert_int_equal(mf_plausible_check(r->quantity, c, v, NULL, NULL, NULL, NULL),
                             MF_PLAUSIBLE);
        }
        mf_warnings w = {0};
        double hi = r->possible[1] * gsl_ran_flat(rng, 1.5, 100) + 1;
        assert_int_equal(mf_plausible_check(r->quantity, MF_CLASS_POLYMER, hi, "x: ", NULL,
                                            NULL, &w),
                         MF_IMPOSSIBLE);
        assert_int_equal(w.n, 1);
        assert_non_null(strstr(w.w[0].message, "physically impossible"));
        assert_non_null(strstr(w.w[0].message, r->quantity));
        mf_warnings_free(&w);
    }
    /* a metal's modulus is implausible for an elastomer, not impossible */
    assert_int_equal(mf_plausible_check("E", MF_CLASS_ELASTOMER, 2e11, NULL, NULL, NULL, NULL),
                     MF_IMPLAUSIBLE);
    assert_int_equal(mf_class_of_name("CPLA"), MF_CLASS_POLYMER);
    assert_int_equal(mf_class_of_name("Dragon Skin 30"), MF_CLASS_ELASTOMER);
    assert_int_equal(mf_class_of_name("steel SA540"), MF_CLASS_METAL);
    assert_int_equal(mf_class_of_name("a tape"), MF_CLASS_UNKNOWN);
    assert_int_equal(mf_class_of_modulus(2.4e9), MF_CLASS_POLYMER);
    assert_int_equal(mf_class_of_modulus(1e6), MF_CLASS_ELASTOMER);
    assert_int_equal(mf_class_of_modulus(2e11), MF_CLASS_METAL);
    gsl_rng_free(rng);
}

/* docs/PLAUSIBILITY.md holds every row of the table as the code has it. */
static void plaus_row(char *buf, size_t n, const mf_plausible_range *r)
{
    snprintf(buf, n, "| `%s` | %s | %g to %g | %g to %g | %g to %g | %g to %g | %g to %g |",
             r->quantity, r->unit, r->possible[0], r->possible[1], r->plausible[1][0],
             r->plausible[1][1], r->plausible[2][0], r->plausible[2][1], r->plausible[3][0],
             r->plausible[3][1], r->plausible[4][0], r->plausible[4][1]);
}

static void test_docs_table(void **s)
{
    (void)s;
    FILE *fp = fopen("docs/PLAUSIBILITY.md", "rb");
    assert_non_null(fp);
    char *doc = malloc(1 << 20);
    size_t len = fread(doc, 1, (1 << 20) - 1, fp);
    doc[len] = '\0';
    fclose(fp);
    for (size_t i = 0; i < mf_plausible_count(); i++) {
        char row[1024];
        plaus_row(row, sizeof row, mf_plausible_at(i));
        if (!strstr(doc, row)) {
            print_error("docs/PLAUSIBILITY.md lacks the row\n%s\n", row);
            fail();
        }
    }
    free(doc);
}

/* A DSC export whose heat flow column states no unit, written in uW: read
 * as the contract's mW its melting peaks are thousands of J/g, and the fit
 * refuses, naming the column and the unit that makes them plausible; with
 * the unit stated (--map ...*0.001) the same file gives the generator's
 * enthalpies and no plausibility warning.  Random masses, rates, noise. */
struct dsc_export {
    struct synth_dsc p;
    gsl_rng *rng;
    double scale;
};
static void write_dsc_export(FILE *fp, void *arg)
{
    struct dsc_export *x = arg;
    char *buf;
    size_t len;
    FILE *m = open_memstream(&buf, &len);
    synth_dsc(m, &x->p, x->rng, NULL);
    fclose(m);
    /* the contract's rows under an export's header: no '#' lines */
    fprintf(fp, "Time (s)\tTemperature (°C)\tpower\n");
    char *line = strtok(buf, "\n");
    for (; line; line = strtok(NULL, "\n")) {
        double t, T, q;
        if (line[0] == '#' || sscanf(line, "%lf,%lf,%lf", &t, &T, &q) != 3)
            continue;
        fprintf(fp, "%.3f\t%.4f\t%.6f\n", t, T, q * x->scale);
    }
    free(buf);
}

static void test_dsc_unit(void **s)
{
    (void)s;
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 11357);
    for (int k = 0; k < 6; k++) {
        struct dsc_export x = {.rng = rng, .scale = 1000};
        synth_dsc_default(&x.p);
        x.p.mass_mg = gsl_ran_flat(rng, 3, 15);
        x.p.rate = gsl_ran_flat(rng, 5, 20);
        x.p.noise = gsl_ran_flat(rng, 0.002, 0.01) * x.p.mass_mg / 8;
        size_t len;
        char *txt = text_of(write_dsc_export, &x, &len);
        char mass[64], rate[64];
        snprintf(mass, sizeof mass, "mass_mg=%.6g", x.p.mass_mg);
        snprintf(rate, sizeof rate, "rate_C_per_min=%.6g", x.p.rate);
        const char *meta[] = {mass, rate, "exo=up"};
        const char *map[] = {"heat_flow_mW=power*0.001"};
        for (int stated = 0; stated < 2; stated++) {
            mf_read_opts o = {.kind = "dsc", .meta = meta, .nmeta = 3};
            if (stated) {
                o.map = map;
                o.nmap = 1;
            }
            mf_error e = {0};
            mf_dataset *ds = open_text("nano.txt", txt, len, &o, &e);
            if (!ds)
                print_error("%s\n", e.msg);
            assert_non_null(ds);
            const mf_source_col *c = mf_dataset_assumed_unit(ds, "heat_flow_mW");
            void *opts = mf_fitkind_opts_alloc(&mf_fitkind_dsc);
            mf_fitset *set = NULL;
            const char *paths[] = {"nano.txt"};
            assert_int_equal(mf_fitset_alloc(&mf_fitkind_dsc, opts, paths, 1, &set, &e), MF_OK);
            mf_fitset_fit_dataset(set, 0, ds);
            int rc = mf_fitset_finish(set, 0, 1);
            if (!stated) {
                assert_non_null(c);
                assert_string_equal(c->assumed, "mW");
                assert_int_not_equal(rc, MF_OK);
                assert_non_null(strstr(set->file[0].msg, "physically impossible"));
                assert_non_null(strstr(set->file[0].msg, "in uW"));
                assert_non_null(strstr(set->file[0].msg, "heat_flow_mW='power*0.001'"));
            } else {
                assert_null(c);
                if (rc != MF_OK)
                    print_error("%s %s\n", set->file[0].msg, set->msg);
                assert_int_equal(rc, MF_OK);
                const mf_dsc_result *r = set->res[0];
                assert_true(r->nevents >= 2);
                for (size_t i = 0; i < r->nevents; i++)
                    assert_true(r->events[i].enthalpy < 60);
                mf_warnings w = {0};
                mf_fitset_warnings(set, &w);
                assert_false(has_warning(&w, "physically impossible"));
                assert_false(has_warning(&w, "plausible range"));
                mf_warnings_free(&w);
            }
            mf_fitset_free(set);
            mf_fitkind_opts_free(&mf_fitkind_dsc, opts);
        }
        free(txt);
    }
    gsl_rng_free(rng);
}

/* A response that does not vary, at a random level, is no fit (TMA's
 * dimension, a resistance); a subnormal one is refused by its line; the
 * same files with a slope are read. */
static void test_constant_response(void **s)
{
    (void)s;
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 831);
    for (int k = 0; k < 10; k++) {
        double level = gsl_ran_flat(rng, -50, 50), slope = k % 2 ? 0 : gsl_ran_flat(rng, 0.1, 1);
        int tma = k % 4 < 2;
        char *buf;
        size_t len;
        FILE *fp = open_memstream(&buf, &len);
        fprintf(fp, tma ? "# test = tma\n# initial_height_mm = 2\n# rate_C_per_min = 3\n"
                          "time_s,temperature_C,dimension_change_um\n"
                        : "# test = resistance\n# length_mm = 10\n# width_mm = 10\n"
                          "# thickness_mm = 2\ntime_s,temperature_C,resistance_ohm\n");
        for (int i = 0; i < 200; i++)
            fprintf(fp, "%d,%.3f,%.6f\n", i, 25 + 0.3 * i,
                    (tma ? level : 200 + fabs(level)) + slope * i);
        fclose(fp);
        mf_error e = {0};
        mf_dataset *ds = open_text("flat.csv", buf, len, NULL, &e);
        assert_non_null(ds);
        const double *v = mf_dataset_response(ds, tma ? "dimension_change_um" : "resistance_ohm",
                                              &e);
        if (slope == 0) {
            assert_null(v);
            assert_non_null(strstr(e.msg, "on every row"));
            assert_non_null(strstr(e.msg, "flat.csv"));
        } else {
            assert_non_null(v);
        }
        mf_dataset_free(ds);
        free(buf);
    }
    /* subnormal resistances: not representable, refused at their line */
    const char *sub = "# test = resistance\n# length_mm = 10\n# width_mm = 10\n"
                      "# thickness_mm = 2\ntime_s,temperature_C,resistance_ohm\n"
                      "0,25,2.5e-311\n1,26,2.6e-311\n2,27,2.7e-311\n3,28,2.8e-311\n";
    mf_error e = {0};
    mf_dataset *ds = open_text("sub.csv", sub, strlen(sub), NULL, &e);
    assert_non_null(ds);
    assert_null(mf_dataset_response(ds, "resistance_ohm", &e));
    assert_non_null(strstr(e.msg, "sub.csv:6"));
    assert_non_null(strstr(e.msg, "subnormal"));
    mf_dataset_free(ds);
    gsl_rng_free(rng);
}

/* A generated bar pulled to 3 % at 23 degC: strain from the crosshead of a
 * machine of stiffness K (N/mm) or, extenso, from an extensometer; noise_N
 * NAN for the generator's default.  The dataset is the caller's. */
static mf_dataset *crosshead_bar(const char *name, double E, double gauge_mm, double K,
                                 int extenso, double noise_N, gsl_rng *rng, mf_error *e)
{
    struct synth_tensile p;
    synth_tensile_default(&p);
    p.E = E;
    p.temperature_C = 23;
    p.gauge_mm = gauge_mm;
    p.prop_limit = 0.012;
    p.sigma_u = E * 0.02;
    p.strain_end = 0.03;
    if (!isnan(noise_N))
        p.noise_N = noise_N;
    p.force_extension = !extenso;
    p.machine_K = extenso ? 0 : K;
    char *buf;
    size_t len;
    FILE *fp = open_memstream(&buf, &len);
    synth_tensile(fp, &p, rng);
    fclose(fp);
    mf_dataset *ds = open_text(name, buf, len, NULL, e);
    free(buf);
    return ds;
}

/* A crosshead strain on a compliant machine (random stiffness 500-5000
 * N/mm, random true E): every specimen says it, and three gauge lengths
 * tell the machine's compliance and the specimen's E back within their
 * errors; the twin with an extensometer's strain column is silent. */
static void test_crosshead(void **s)
{
    (void)s;
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 638);
    for (int k = 0; k < 8; k++) {
        double K = gsl_ran_flat(rng, 500, 5000), E = gsl_ran_flat(rng, 1.5e9, 3.5e9);
        double gauge[] = {20, 35, 50, 80, 115};
        mf_specimen sp[5], ext[5];
        for (int g = 0; g < 5; g++) {
            for (int extenso = 0; extenso < 2; extenso++) {
                mf_error e = {0};
                mf_dataset *ds = crosshead_bar("bar.csv", E, gauge[g], K, extenso, 0.02, rng, &e);
                assert_non_null(ds);
                mf_specimen *out = extenso ? &ext[g] : &sp[g];
                assert_int_equal(mf_specimen_fit(ds, NULL, out, &e), MF_OK);
                assert_int_equal(out->crosshead_uncorrected, !extenso);
                mf_dataset_free(ds);
            }
        }
        double C, se, Ehat, T;
        assert_int_equal(mf_machine_compliance_estimate(sp, 5, &C, &se, &Ehat, &T), MF_OK);
        if (k == 0) {
            /* the set says it, with the machine's compliance (and its
             * extensometer twin says nothing of the crosshead) */
            for (int extenso = 0; extenso < 2; extenso++) {
                void *opts = mf_fitkind_opts_alloc(&mf_fitkind_modulus);
                const char *paths[5] = {"g1", "g2", "g3", "g4", "g5"};
                mf_fitset *set = NULL;
                mf_error e = {0};
                assert_int_equal(mf_fitset_alloc(&mf_fitkind_modulus, opts, paths, 5, &set, &e),
                                 MF_OK);
                for (int g = 0; g < 5; g++)
                    mf_fitset_fit_dataset(set, (size_t)g, crosshead_bar(paths[g], E, gauge[g], K,
                                                                       extenso, NAN, rng, &e));
                assert_int_equal(mf_fitset_finish(set, 0, 1), MF_OK);
                mf_warnings w = {0};
                mf_fitset_warnings(set, &w);
                assert_int_equal(has_warning(&w, "take their strain from the crosshead"), !extenso);
                assert_int_equal(has_warning(&w, "the machine's compliance:"), !extenso);
                mf_warnings_free(&w);
                mf_fitset_free(set);
                mf_fitkind_opts_free(&mf_fitkind_modulus, opts);
            }
        }
        assert_true(fabs(C - 1 / K) < 3 * se + 0.05 / K);
        assert_close_rel(Ehat, E, 0.05);
        assert_int_equal(mf_machine_compliance_estimate(ext, 5, &C, &se, &Ehat, &T), MF_EINPUT);
        /* the uncorrected E reads low, as the warning says */
        assert_true(sp[0].modulus_Pa < 0.97 * E);
    }
    gsl_rng_free(rng);
}

/* params --set's conversion: a random strength in a random unit of
 * stress is kept in Pa; a unit of another dimension and a negative
 * strength are refused with P unchanged; an implausible one is kept with
 * a warning. */
static void test_set_units(void **s)
{
    (void)s;
    static const struct {
        const char *unit;
        double f;
    } u[] = {{"Pa", 1}, {"kPa", 1e3}, {"MPa", 1e6}, {"GPa", 1e9}, {"psi", 6894.757293168361},
             {"N/mm^2", 1e6}};
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 31);
    for (int k = 0; k < 30; k++) {
        mf_params *P = mf_params_alloc("CPLA", "B1");
        size_t j = gsl_rng_uniform_int(rng, sizeof u / sizeof u[0]);
        double pa = exp(gsl_ran_flat(rng, log(5e4), log(5e6))), v = pa / u[j].f;
        mf_error e = {0};
        assert_int_equal(mf_params_set_measured(P, "bond_strength", v, u[j].unit, 0.1 * v,
                                                "lap shear", NULL, &e), MF_OK);
        mf_quantity q;
        assert_int_equal(mf_params_get(P, "bond_strength", &q, NULL), MF_OK);
        assert_string_equal(q.unit, "Pa");
        assert_close_rel(q.value, pa, 1e-12);
        assert_close_rel(q.se, 0.1 * pa, 1e-12);
        assert_int_equal(mf_params_warnings(P, "bond_strength"), 0);
        mf_params_free(P);
    }
    mf_params *P = mf_params_alloc("CPLA", "B1");
    mf_error e = {0};
    assert_int_equal(mf_params_set_measured(P, "bond_strength", 0.3, "W/K", NAN, "x", NULL, &e),
                     MF_EINVAL);
    assert_non_null(strstr(e.msg, "not of stress"));
    assert_int_equal(mf_params_set_measured(P, "bond_strength", -5, "Pa", NAN, "x", NULL, &e),
                     MF_EINVAL);
    assert_int_equal(mf_params_has(P, "bond_strength"), 0);
    assert_int_equal(mf_params_set_measured(P, "silicone_strength", 4, "MPa", NAN, "x", NULL, &e),
                     MF_OK);
    double y;
    assert_int_equal(mf_params_eval(P, "silicone_strength", 0, &y, NULL, NULL, NULL), MF_OK);
    assert_close_rel(y, 4e6, 1e-12);
    assert_int_equal(mf_params_set_measured(P, "bond_strength", 0.3, "Pa", NAN, "x", NULL, &e),
                     MF_OK);
    assert_int_equal(mf_params_warnings(P, "bond_strength"), 1);
    mf_params_free(P);
    gsl_rng_free(rng);
}

/* A random two-term Ogden silicone: alpha1 in [a_lo, a_hi], alpha2 in
 * [4, 6], mu0 in [mu0_lo, mu0_hi] of which the second term carries the
 * share `stiff`; returns mu0 (Pa), mu[2] and alpha[2] in Ogden's
 * convention (mu0 = sum mu*alpha/2). */
static double random_ogden2(gsl_rng *rng, double a_lo, double a_hi, double mu0_lo,
                            double mu0_hi, double stiff, double mu[2], double alpha[2])
{
    alpha[0] = gsl_ran_flat(rng, a_lo, a_hi);
    alpha[1] = gsl_ran_flat(rng, 4, 6);
    double mu0 = gsl_ran_flat(rng, mu0_lo, mu0_hi);
    mu[1] = stiff * mu0 * 2 / alpha[1];
    mu[0] = (2 * mu0 - mu[1] * alpha[1]) / alpha[0];
    return mu0;
}

/* An Ogden recording of random truth: loading, a softer unloading (the
 * Mullins effect, a random share), and a reloading.  The default fit takes
 * the first loading and gets mu0 back, saying the branch and the
 * hysteresis; the clean twin (one loading) says nothing of branches. */
struct cycled {
    double mu[2], alpha[2], soft, lmax;
    int cycled;
    gsl_rng *rng;
};
static void write_cycled(FILE *fp, void *arg)
{
    struct cycled *c = arg;
    fprintf(fp, "# test = uniaxial\n# mode = uniaxial\n# material = silicone\n"
                "stretch,nominal_stress_MPa\n");
    int n = 60;
    for (int pass = 0; pass < (c->cycled ? 3 : 1); pass++)
        for (int i = 1; i <= n; i++) {
            int k = pass == 1 ? n - i : i;
            double l = 1 + (c->lmax - 1) * k / n;
            double P = synth_ogden_stress(0, 2, c->mu, c->alpha, l);
            P *= pass == 0 ? 1 : c->soft;
            fprintf(fp, "%.6f,%.8g\n", l, P * 1e-6 * (1 + 0.003 * gsl_ran_gaussian(c->rng, 1)));
        }
}

static void test_ogden_branch(void **s)
{
    (void)s;
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 412);
    for (int k = 0; k < 8; k++) {
        struct cycled c = {{0}, {0}, gsl_ran_flat(rng, 0.5, 0.85), gsl_ran_flat(rng, 2.5, 4),
                           k % 4 != 3, rng};
        double mu0 = random_ogden2(rng, 1.3, 2.5, 0.05e6, 0.5e6, 0.05, c.mu, c.alpha);
        size_t len;
        char *txt = text_of(write_cycled, &c, &len);
        mf_error e = {0};
        mf_dataset *ds = open_text("cyc.csv", txt, len, NULL, &e);
        assert_non_null(ds);
        mf_hyper_data d;
        mf_hyper_data_init(&d);
        assert_int_equal(mf_hyper_data_add(&d, ds, &e), MF_OK);
        mf_hyper_result r;
        assert_int_equal(mf_hyper_fit(&d, NULL, &r, &e), MF_OK);
        assert_close_rel(r.ogden[r.best].mu0, mu0, 0.03);
        assert_int_equal(has_warning(&r.warnings, "the first loading"), c.cycled);
        if (c.cycled) {
            /* the loss of a unloading at soft × the loading's stress */
            assert_close_abs(d.hysteresis, 1 - c.soft, 0.05);
            assert_true(has_warning(&r.warnings, "hysteresis"));
        }
        mf_hyper_result_clear(&r);
        mf_hyper_data_free(&d);
        /* every row, as asked: the softer branches pull mu0 down */
        if (c.cycled) {
            mf_read_opts o = {.segment = "all"};
            mf_dataset *all = open_text("cyc.csv", txt, len, &o, &e);
            assert_non_null(all);
            mf_hyper_data_init(&d);
            assert_int_equal(mf_hyper_data_add(&d, all, &e), MF_OK);
            assert_int_equal(mf_hyper_fit(&d, NULL, &r, &e), MF_OK);
            assert_false(has_warning(&r.warnings, "the first loading"));
            assert_true(r.ogden[r.best].mu0 < 0.97 * mu0);
            mf_hyper_result_clear(&r);
            mf_hyper_data_free(&d);
            mf_dataset_free(all);
        }
        mf_dataset_free(ds);
        free(txt);
    }
    gsl_rng_free(rng);
}

/* Treloar-like data of random truth: relative noise picks relative
 * weights, absolute noise absolute ones; one misread small-strain point
 * (a third of its stress) under relative weights is named as deciding the
 * fit, with the refit's mu0 near the truth; the clean twin names none. */
struct digitised {
    double mu[2], alpha[2];
    int absolute, bad;
    gsl_rng *rng;
};
static void write_digitised(FILE *fp, void *arg)
{
    struct digitised *x = arg;
    fprintf(fp, "# test = uniaxial\n# mode = uniaxial\nstretch,nominal_stress_MPa\n");
    double l = 1.02;
    for (int i = 0; i < 30; i++, l *= 1.07) {
        double P = synth_ogden_stress(0, 2, x->mu, x->alpha, l) * 1e-6;
        double noise = x->absolute ? 0.004 * gsl_ran_gaussian(x->rng, 1)
                                   : 0.01 * P * gsl_ran_gaussian(x->rng, 1);
        if (x->bad && i == 0)
            P *= 0.3;
        fprintf(fp, "%.5f,%.6g\n", l, P + noise);
    }
}

static void test_ogden_weights(void **s)
{
    (void)s;
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 1944);
    for (int k = 0; k < 12; k++) {
        struct digitised x = {{0}, {0}, k % 2, k % 4 >= 2, rng};
        double mu0 = random_ogden2(rng, 1.2, 2.2, 0.3e6, 0.6e6, 0.02, x.mu, x.alpha);
        size_t len;
        char *txt = text_of(write_digitised, &x, &len);
        mf_error e = {0};
        mf_dataset *ds = open_text("treloar.csv", txt, len, NULL, &e);
        assert_non_null(ds);
        mf_hyper_data d;
        mf_hyper_data_init(&d);
        assert_int_equal(mf_hyper_data_add(&d, ds, &e), MF_OK);
        mf_hyper_result r;
        if (!x.bad) {
            assert_int_equal(mf_hyper_fit(&d, NULL, &r, &e), MF_OK);
            assert_int_equal(r.weight, x.absolute ? MF_WEIGHT_ABSOLUTE : MF_WEIGHT_RELATIVE);
            assert_non_null(strstr(r.weight_note, "estimated"));
            assert_false(has_warning(&r.warnings, "one point decides"));
            mf_hyper_result_clear(&r);
        } else {
            mf_hyper_options o;
            mf_hyper_options_default(&o);
            o.weight = MF_WEIGHT_RELATIVE;
            assert_int_equal(mf_hyper_fit(&d, &o, &r, &e), MF_OK);
            assert_true(has_warning(&r.warnings, "one point decides"));
            assert_true(r.influence.dominates);
            assert_close_abs(r.influence.stretch, 1.02, 1e-9);
            /* without it, the truth within the refit's own error */
            assert_true(fabs(r.influence.mu0_without - mu0) <
                        3 * r.influence.se_mu0_without + 0.03 * mu0);
            mf_hyper_result_clear(&r);
        }
        mf_hyper_data_free(&d);
        mf_dataset_free(ds);
        free(txt);
    }
    gsl_rng_free(rng);
}

/* A recording with slack at the start (a toe: no stress until the grips
 * take up 3-8 % stretch, random) gives a mu0 that disagrees with the
 * data's own initial slope, flagged; its twin without slack is silent. */
struct toe {
    double mu[2], alpha[2], slack;
    gsl_rng *rng;
};
static void write_toe(FILE *fp, void *arg)
{
    struct toe *t = arg;
    fprintf(fp, "# test = uniaxial\n# mode = uniaxial\nstretch,nominal_stress_MPa\n");
    for (int i = 1; i <= 120; i++) {
        double l = 1 + 2.0 * i / 120, le = l / (1 + t->slack);
        double P = le > 1 ? synth_ogden_stress(0, 2, t->mu, t->alpha, le) : 0;
        fprintf(fp, "%.5f,%.7g\n", l,
                (P * (1 + 0.003 * gsl_ran_gaussian(t->rng, 1)) +
                 200 * gsl_ran_gaussian(t->rng, 1)) * 1e-6);
    }
}

static void test_ogden_initial_slope(void **s)
{
    (void)s;
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 412412);
    for (int k = 0; k < 8; k++) {
        struct toe t = {{0}, {0}, k % 2 ? gsl_ran_flat(rng, 0.03, 0.08) : 0, rng};
        random_ogden2(rng, 1.5, 2.2, 0.1e6, 0.4e6, 0.05, t.mu, t.alpha);
        size_t len;
        char *txt = text_of(write_toe, &t, &len);
        mf_error e = {0};
        mf_dataset *ds = open_text("toe.csv", txt, len, NULL, &e);
        mf_hyper_data d;
        mf_hyper_data_init(&d);
        assert_int_equal(mf_hyper_data_add(&d, ds, &e), MF_OK);
        mf_hyper_result r;
        assert_int_equal(mf_hyper_fit(&d, NULL, &r, &e), MF_OK);
        assert_int_equal(has_warning(&r.warnings, "initial slope"), t.slack > 0);
        mf_hyper_result_clear(&r);
        mf_hyper_data_free(&d);
        mf_dataset_free(ds);
        free(txt);
    }
    gsl_rng_free(rng);
}

/* A parameter at a bound is no estimate: on Treloar's uniaxial curve
 * alone the three-term Ogden fit drives an exponent to the search's bound
 * (+-12); that model is rejected (said), the chosen one has every
 * exponent inside and no error that is exactly 0. */
static void test_ogden_bound(void **s)
{
    (void)s;
    char path[600];
    snprintf(path, sizeof path, "%s/external/treloar/treloar_uniaxial.csv", mf_test_shared());
    char dir[600];
    snprintf(dir, sizeof dir, "%s/external/treloar", mf_test_shared());
    MF_REQUIRE_EXTERNAL(dir);
    mf_error e = {0};
    mf_dataset *ds = NULL;
    assert_int_equal(mf_dataset_open(path, NULL, 0, &ds, &e), MF_OK);
    mf_hyper_data d;
    mf_hyper_data_init(&d);
    assert_int_equal(mf_hyper_data_add(&d, ds, &e), MF_OK);
    mf_hyper_result r;
    assert_int_equal(mf_hyper_fit(&d, NULL, &r, &e), MF_OK);
    int rejected = 0;
    for (int k = 0; k < 3; k++)
        rejected |= r.ogden[k].ok && r.ogden[k].at_bound;
    assert_true(rejected);
    const mf_hyper_model *b = &r.ogden[r.best];
    assert_false(b->at_bound);
    for (size_t j = 0; j < b->np; j++) {
        assert_true(fabs(b->p[2 * (j / 2) + 1]) < 12 - 1e-6);
        assert_true(!(b->se[j] == 0));
    }
    mf_hyper_result_clear(&r);
    mf_hyper_data_free(&d);
    mf_dataset_free(ds);
}

/* A batch folder holding two recordings, a symbolic link to one, a copy
 * of the other, a FIFO, and a link leaving the folder: two raw files,
 * each counted once (two notes), two problems; with links followed, the
 * outside file is the batch's too. */
static void test_batch_once(void **s)
{
    (void)s;
    char dir[] = "/tmp/mf_batch_once_XXXXXX", p[600], q[600];
    assert_non_null(mkdtemp(dir));
    const char *ref[] = {"datasets/cpla-ref/joule_50mA_1.csv", "datasets/cpla-ref/joule_50mA_2.csv"};
    for (int i = 0; i < 2; i++) {
        snprintf(p, sizeof p, "%s/j%d.csv", dir, i + 1);
        FILE *in = fopen(ref[i], "rb"), *out = fopen(p, "wb");
        assert_true(in && out);
        int ch;
        while ((ch = fgetc(in)) != EOF)
            fputc(ch, out);
        fclose(in);
        fclose(out);
    }
    snprintf(p, sizeof p, "%s/j2.csv", dir);
    snprintf(q, sizeof q, "%s/copy.csv", dir);
    FILE *in = fopen(p, "rb"), *out = fopen(q, "wb");
    int ch;
    while ((ch = fgetc(in)) != EOF)
        fputc(ch, out);
    fclose(in);
    fclose(out);
    snprintf(p, sizeof p, "%s/alias.csv", dir);
    assert_int_equal(symlink("j1.csv", p), 0);
    snprintf(p, sizeof p, "%s/fifo.csv", dir);
    assert_int_equal(mkfifo(p, 0600), 0);
    char cwd[512], target[1200];
    assert_non_null(getcwd(cwd, sizeof cwd));
    snprintf(target, sizeof target, "%s/datasets/cpla-ref/dsc.csv", cwd);
    snprintf(p, sizeof p, "%s/outside.csv", dir);
    assert_int_equal(symlink(target, p), 0);
    for (int follow = 0; follow < 2; follow++) {
        mf_batch_files *f = NULL;
        mf_error e = {0};
        assert_int_equal(mf_batch_discover(dir, NULL, NULL, NULL,
                                           follow ? MF_BATCH_FOLLOW_LINKS : 0, &f, &e),
                         MF_OK);
        assert_int_equal(f->n, 2u + (size_t)follow);
        assert_int_equal(f->nnotes, 2);
        assert_int_equal(f->nproblems, 2u - (size_t)follow);
        for (size_t i = 0; i < f->n; i++) /* the files' own names are kept */
            assert_null(strstr(f->file[i].path, "alias"));
        mf_batch_files_free(f);
    }
    const char *names[] = {"j1.csv", "j2.csv", "copy.csv", "alias.csv", "fifo.csv", "outside.csv"};
    for (size_t i = 0; i < 6; i++) {
        snprintf(p, sizeof p, "%s/%s", dir, names[i]);
        unlink(p);
    }
    rmdir(dir);
}

/* Values no instrument records, refused at their line; the twins read. */
static void test_impossible_reading(void **s)
{
    (void)s;
    static const struct {
        const char *bad, *good, *where;
    } cases[] = {
        {"# test = tensile\n# temperature_C = -500\n# width_mm = 10\n# thickness_mm = 2\n"
         "# gauge_length_mm = 50\nstrain,stress_MPa\n0,0\n0.01,10\n0.02,20\n",
         "# test = tensile\n# temperature_C = -50\n# width_mm = 10\n# thickness_mm = 2\n"
         "# gauge_length_mm = 50\nstrain,stress_MPa\n0,0\n0.01,10\n0.02,20\n", "x.csv:2"},
        {"# test = tensile\n# temperature_C = 23\n# width_mm = 10\n# thickness_mm = 2\n"
         "# gauge_length_mm = 50\nstrain,stress_MPa\n0,0\n0.01,1e308\n0.02,20\n",
         "# test = tensile\n# temperature_C = 23\n# width_mm = 10\n# thickness_mm = 2\n"
         "# gauge_length_mm = 50\nstrain,stress_MPa\n0,0\n0.01,10\n0.02,20\n", "x.csv:8"},
        {"# test = bending\n# hinges = 3\npressure_psi,active,joint1_deg\n4,1,1e300\n",
         "# test = bending\n# hinges = 3\npressure_psi,active,joint1_deg\n4,1,30\n", "x.csv:4"},
        {"# test = actuator_heating\n# ambient_C = 22\n# hinge = 9\n# drive = voltage\n"
         "time_s,voltage_V,current_A\n0,0,0\n1,12,0.05\n",
         "# test = actuator_heating\n# ambient_C = 22\n# hinge = 2\n# drive = voltage\n"
         "time_s,voltage_V,current_A\n0,0,0\n1,12,0.05\n", "x.csv:3"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        mf_error e = {0};
        mf_dataset *ds = NULL;
        assert_int_not_equal(
            mf_dataset_read_mem("x.csv", cases[i].bad, strlen(cases[i].bad), 0, &ds, &e), MF_OK);
        assert_non_null(strstr(e.msg, cases[i].where));
        assert_non_null(strstr(e.msg, "expected"));
        ds = NULL;
        if (mf_dataset_read_mem("x.csv", cases[i].good, strlen(cases[i].good), 0, &ds, &e) !=
                MF_OK &&
            !strstr(e.msg, "needs at least")) {
            print_error("%s\n", e.msg);
            fail();
        }
        mf_dataset_free(ds);
    }
    /* the same limits at random values on either side of them */
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 27315);
    for (int k = 0; k < 40; k++) {
        int over = k % 2;
        double T = over ? -273.15 - exp(gsl_ran_flat(rng, log(0.01), log(1e4)))
                        : gsl_ran_flat(rng, -273.0, 3000);
        double S = over ? exp(gsl_ran_flat(rng, log(1.01e5), log(1e300))) : gsl_ran_flat(rng, 0, 5e3);
        double J = over ? gsl_ran_flat(rng, 361, 1e6) : gsl_ran_flat(rng, -359, 359);
        char buf[600];
        snprintf(buf, sizeof buf, "# test = tensile\n# temperature_C = %.6g\n# width_mm = 10\n"
                 "# thickness_mm = 2\n# gauge_length_mm = 50\nstrain,stress_MPa\n0,0\n"
                 "0.01,%.6g\n", T, S);
        mf_dataset *d2 = NULL;
        mf_error e2 = {0};
        int rc = mf_dataset_read_mem("r.csv", buf, strlen(buf), 0, &d2, &e2);
        assert_int_equal(rc != MF_OK && !strstr(e2.msg, "needs at least"), over);
        mf_dataset_free(d2);
        snprintf(buf, sizeof buf, "# test = bending\n# hinges = 3\npressure_psi,active,"
                 "joint1_deg\n4,1,%.6g\n", J);
        d2 = NULL;
        rc = mf_dataset_read_mem("b.csv", buf, strlen(buf), 0, &d2, &e2);
        assert_int_equal(rc != MF_OK, over);
        mf_dataset_free(d2);
    }
    gsl_rng_free(rng);
    /* a DSC rate no calorimeter runs */
    const char *dsc = "# test = dsc\n# mass_mg = 8\n# rate_C_per_min = 1e-30\n"
                      "time_s,temperature_C,heat_flow_mW\n0,25,1\n";
    mf_error e = {0};
    mf_dataset *ds = NULL;
    assert_int_not_equal(mf_dataset_read_mem("r.csv", dsc, strlen(dsc), 0, &ds, &e), MF_OK);
    assert_non_null(strstr(e.msg, "r.csv:3: rate_C_per_min"));
}

/* One filler-fraction rule: the reference DSC states 0.2 in its metadata,
 * the option overrides it, and a file that states none is taken as
 * unfilled and says so. */
static void test_filler_rule(void **s)
{
    (void)s;
    mf_error e = {0};
    mf_dataset *ds = NULL;
    assert_int_equal(mf_dataset_open("datasets/cpla-ref/dsc.csv", NULL, 0, &ds, &e), MF_OK);
    mf_dsc_options o;
    mf_dsc_options_default(&o);
    mf_dsc_result *r = NULL;
    assert_int_equal(mf_dsc_fit(ds, &o, &r, &e), MF_OK);
    assert_close_abs(r->filler_fraction, 0.2, 1e-12);
    assert_string_equal(r->filler_source, "metadata filler_fraction");
    double xc = r->xc;
    mf_dsc_result_free(r);
    o.filler_fraction = 0;
    assert_int_equal(mf_dsc_fit(ds, &o, &r, &e), MF_OK);
    assert_close_rel(r->xc, 0.8 * xc, 1e-9);
    assert_string_equal(r->filler_source, "--filler-fraction");
    mf_dsc_result_free(r);
    mf_dataset_free(ds);
}

/* --strict: a set whose fit warns fails, naming the warning; without it
 * the same set succeeds. */
static void test_strict(void **s)
{
    (void)s;
    const char *paths[] = {"datasets/cpla-ref/resistance.csv"}; /* its line's lack of fit */
    for (int strict = 0; strict < 2; strict++) {
        void *opts = mf_fitkind_opts_alloc(&mf_fitkind_resistivity);
        mf_fitset *set = NULL;
        mf_error e = {0};
        int rc = mf_fitset_run(&mf_fitkind_resistivity, opts, paths, 1, NULL,
                               strict ? MF_FITSET_STRICT : 0, &set, &e);
        assert_int_equal(rc, strict ? MF_EINPUT : MF_OK);
        if (strict)
            assert_non_null(strstr(set->msg, "--strict"));
        mf_fitset_free(set);
        mf_fitkind_opts_free(&mf_fitkind_resistivity, opts);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_table),           cmocka_unit_test(test_docs_table),
        cmocka_unit_test(test_dsc_unit),
        cmocka_unit_test(test_constant_response), cmocka_unit_test(test_crosshead),
        cmocka_unit_test(test_set_units),       cmocka_unit_test(test_ogden_branch),
        cmocka_unit_test(test_ogden_weights),   cmocka_unit_test(test_ogden_bound),
        cmocka_unit_test(test_ogden_initial_slope),
        cmocka_unit_test(test_batch_once),
        cmocka_unit_test(test_impossible_reading), cmocka_unit_test(test_filler_rule),
        cmocka_unit_test(test_strict),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
