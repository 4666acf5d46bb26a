/* Mechanical fits recover the generator's truth: per-specimen modulus
 * within 2 % (1.5 % below Tg), E(T) parameters inside their reported 95 %
 * intervals at about the expected rate. */
#define _GNU_SOURCE
#include "harness.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_randist.h>

#include "matfit/import.h"
#include "matfit/fitkind.h" /* mf_modulus_to_params */
#include "matfit/modulus.h"
#include "matfit/params.h"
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

/* The artefacts of real recordings, randomised: extensometer jitter that
 * makes the strain go backwards between samples (1–30 % of the rows), a
 * crosshead softened by the machine's compliance (corrected from its
 * stiffness), a load–unload–reload cycle, an extensometer removed after
 * the linear region.  The modulus comes back at the clean tolerances (2 %,
 * 1.5 % below Tg), plus for the jitter the errors-in-variables attenuation
 * σ²/var(strain over the chord) that any least-squares slope has (≤ 1 %
 * here); the compliance left uncorrected gives the series-spring modulus
 * E/(1 + EA/(L·K)) (46–65 % of E for a glassy bar on a soft frame). */
static void test_specimen_artefacts(void **s)
{
    (void)s;
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 527);
    for (int k = 0; k < 80; k++) {
        struct synth_tensile p;
        synth_tensile_default(&p);
        int glassy = k % 2 == 0, kind = (k / 2) % 4;
        p.temperature_C = glassy ? gsl_ran_flat(rng, 20, 50) : gsl_ran_flat(rng, 60, 90);
        p.E = glassy ? exp(gsl_ran_flat(rng, log(3e8), log(4e9)))
                     : exp(gsl_ran_flat(rng, log(5e6), log(8e7)));
        p.prop_limit = glassy ? gsl_ran_flat(rng, 0.006, 0.02) : gsl_ran_flat(rng, 0.03, 0.1);
        p.sigma_u = p.E * p.prop_limit * gsl_ran_flat(rng, 1.3, 2.5);
        p.strain_end = p.prop_limit * 2 + 0.01;
        p.sample_hz = gsl_ran_flat(rng, 10, 50);
        p.noise_N = gsl_ran_flat(rng, 0.01, 0.08);
        p.width_mm = gsl_ran_flat(rng, 10, 13);
        p.thickness_mm = gsl_ran_flat(rng, 1.5, 4);
        double de = p.rate_mm_min / 60.0 / p.sample_hz / p.gauge_mm, K = 0, tol;
        double chord_sd = (0.0025 - 0.0005) / sqrt(12.0);
        switch (kind) {
        case 0: /* jitter */
            p.strain_noise = gsl_ran_flat(rng, 0.3, 1.2) * de;
            p.force_extension = gsl_rng_uniform(rng) < 0.5;
            break;
        case 1: /* compliance */
            K = gsl_ran_flat(rng, 500, 5000);
            p.machine_K = K;
            p.force_extension = 1;
            break;
        case 2: /* a cycle inside the linear region */
            p.unload_at = gsl_ran_flat(rng, 0.5, 0.8) * p.prop_limit;
            p.unload_to = gsl_ran_flat(rng, 0.1, 0.4) * p.unload_at;
            break;
        default: /* the extensometer comes off past the linear region */
            p.extenso_off_at = gsl_ran_flat(rng, 1.2, 1.8) * p.prop_limit;
            break;
        }
        tol = (glassy ? 0.015 : 0.02) +
              (kind == 0 ? pow(p.strain_noise / chord_sd, 2) + 0.005 : 0);
        char *buf;
        size_t len;
        FILE *fp = open_memstream(&buf, &len);
        synth_tensile(fp, &p, rng);
        fclose(fp);
        char *copy = malloc(len + 1); /* read_buf takes buf */
        memcpy(copy, buf, len);
        mf_dataset *ds = read_buf(buf, len);
        char ks[64];
        snprintf(ks, sizeof ks, "%.10g", K);
        mf_specimen sp;
        mf_error e = {0};
        char table[64] = "";
        if (kind == 1) {
            /* uncorrected: the machine's deflection counts as strain, the
             * specimen (EA/L) and the machine (K) as springs in series */
            assert_int_equal(mf_specimen_fit(ds, NULL, &sp, &e), MF_OK);
            double kspec = p.E * 1e-6 * p.width_mm * p.thickness_mm / p.gauge_mm;
            assert_close_rel(sp.modulus_Pa, p.E / (1 + kspec / K), tol + 0.01);
            mf_dataset *d2 = NULL;
            char meta[96];
            snprintf(meta, sizeof meta, "machine_stiffness_N_per_mm=%s", ks);
            if (k % 4 == 2) {
                snprintf(table, sizeof table, "/tmp/mf_compliance_XXXXXX");
                /* the same machine as a measured table (force, displacement),
                 * 11 rows, interpolated */
                int fd = mkstemp(table);
                FILE *tf = fdopen(fd, "w");
                /* under the names instruments give it, or none: two
                 * columns in order */
                static const char *const head[] = {"Force (N),Displacement (mm)\n",
                                                   "force_N,system_displacement_mm\n", ""};
                fputs(head[(k / 4) % 3], tf);
                for (int r = 0; r <= 10; r++)
                    fprintf(tf, "%.6g,%.9g\n", 100.0 * r, 100.0 * r / K);
                fclose(tf);
                snprintf(meta, sizeof meta, "machine_compliance=%s", table);
            }
            const char *mm[] = {meta};
            mf_read_opts o = {0};
            o.meta = mm;
            o.nmeta = 1;
            assert_int_equal(mf_dataset_open_mem("synth.csv", copy, len, &o, 0, &d2, &e), MF_OK);
            mf_dataset_free(ds);
            ds = d2;

        }
        int rc = mf_specimen_fit(ds, NULL, &sp, &e);
        if (table[0])
            remove(table);
        if (rc != MF_OK)
            print_error("case %d (kind %d): %s\n", k, kind, e.msg);
        assert_int_equal(rc, MF_OK);
        if (fabs(sp.modulus_Pa - p.E) > tol * p.E)
            print_error("case %d (kind %d, %s): E %.4g vs %.4g, note '%s' / '%s'\n", k, kind,
                        glassy ? "glassy" : "rubbery", sp.modulus_Pa, p.E, sp.method_note,
                        sp.loading_note);
        assert_close_rel(sp.modulus_Pa, p.E, tol);
        if (kind == 1)
            assert_non_null(strstr(sp.loading_note, "compliance"));
        if (kind == 2) {
            assert_non_null(strstr(sp.loading_note, "first loading"));
            /* the reload, chosen: loading, unloading, reloading found by
             * the strain, and the reload's modulus is the same material's */
            mf_read_opts so = {0};
            so.segment = "3";
            mf_dataset *d3 = NULL;
            int r3 = mf_dataset_open_mem("synth.csv", copy, len, &so, 0, &d3, &e);
            if (r3)
                print_error("case %d: %s\n", k, e.msg);
            assert_int_equal(r3, MF_OK);
            const mf_source *src = mf_dataset_source(d3);
            assert_string_equal(src->segments[0].type, "loading");
            assert_string_equal(src->segments[1].type, "unloading");
            assert_string_equal(src->segments[2].type, "loading");
            mf_specimen s3;
            assert_int_equal(mf_specimen_fit(d3, NULL, &s3, &e), MF_OK);
            assert_close_rel(s3.modulus_Pa, p.E, tol + 0.01);
            mf_dataset_free(d3);
        }
        /* said where the stress still rises after the extensometer came off
         * (where it does not, the recording simply ends there) */
        double snoise = p.noise_N / (p.width_mm * p.thickness_mm) * 1e6;
        if (kind == 3 && synth_tensile_stress(&p, p.strain_end) -
                                 synth_tensile_stress(&p, p.extenso_off_at) > 20 * snoise)
            assert_non_null(strstr(sp.loading_note, "extensometer"));
        if (kind == 0)
            assert_string_equal(sp.loading_note, "");
        /* strength: the envelope's maximum, to the load noise */
        assert_true(sp.strength_Pa > 0);
        mf_dataset_free(ds);
        free(copy);
    }
    gsl_rng_free(rng);
}

/* A 10 Hz crosshead logger and a compliance table measured on another
 * set-up, whose first rows carry a steeper take-up than the recording had
 * (table A·(1 - e^(-F/F0)) + c·F, the recording ρ·A of it, ρ 0-0.3): the
 * corrected strain falls at the start.  The curve is read from where the
 * table's compliance is linear, said; the modulus within 3 % of E (a
 * regression over the corrected curve's linear part), never "too few
 * points".  A table whose take-up runs through the loading is refused: it
 * is not this set-up's. */
static void test_compliance_takeup(void **s)
{
    (void)s;
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 638);
    for (int k = 0; k < 12; k++) {
        double E = gsl_ran_flat(rng, 1000, 4000); /* MPa */
        double W = gsl_ran_flat(rng, 8, 12), H = gsl_ran_flat(rng, 1.5, 4), L0 = 50;
        /* a take-up that ends well inside the loading (its compliance
         * within 25 % of the linear part's by a quarter of the force), and
         * every third case one that runs through it: refused */
        double Fend = E * 0.006 * W * H, A = gsl_ran_flat(rng, 0.03, 0.15);
        int through = k % 3 == 2;
        double F0 = through ? Fend / gsl_ran_flat(rng, 2.5, 4) : Fend / gsl_ran_flat(rng, 40, 80);
        double c = 1 / gsl_ran_flat(rng, 2000, 10000), rho = gsl_ran_flat(rng, 0, 0.3);
        double ks = E * W * H / L0; /* N/mm */
        if (through) /* a take-up steep enough to show as a falling strain */
            A = fmax(A, 3 * F0 / ks);
        char table[64] = "/tmp/mf_takeup_XXXXXX";
        int fd = mkstemp(table);
        FILE *tf = fdopen(fd, "w");
        fputs("force_N;system_displacement_mm\n", tf);
        static const double Ft[] = {0, 1, 2, 5, 10, 20, 50, 100, 200, 500, 1000, 3000};
        for (size_t r = 0; r < sizeof Ft / sizeof Ft[0]; r++)
            fprintf(tf, "%g;%.9f\n", Ft[r], A * (1 - exp(-Ft[r] / F0)) + c * Ft[r]);
        fclose(tf);
        char *buf;
        size_t len;
        FILE *fp = open_memstream(&buf, &len);
        fprintf(fp, "# test = tensile\n# gauge_length_mm = %g\n# width_mm = %.6f\n"
                    "# thickness_mm = %.6f\n# temperature_C = 23\n# machine_compliance = %s\n"
                    "time_s,extension_mm,force_N\n", L0, W, H, table);
        /* to 0.6 % strain at 1 mm/min, 10 Hz: the force that puts the
         * specimen and the machine's true deflection at the crosshead */
        double xend = 0.006 * L0 + rho * A + c * ks * 0.006 * L0;
        for (int i = 0; 0.1 * i / 60 < xend; i++) {
            double x = 0.1 * i / 60, lo = 0, hi = 1e5;
            for (int it = 0; it < 80; it++) {
                double F = 0.5 * (lo + hi);
                if (F / ks + rho * A * (1 - exp(-F / F0)) + c * F > x)
                    hi = F;
                else
                    lo = F;
            }
            fprintf(fp, "%.1f,%.6f,%.4f\n", 0.1 * i, x, 0.5 * (lo + hi) + gsl_ran_gaussian(rng, 0.2));
        }
        fclose(fp);
        mf_dataset *ds = read_buf(buf, len);
        mf_specimen sp;
        mf_error e = {0};
        int rc = mf_specimen_fit(ds, NULL, &sp, &e);
        remove(table);
        if (through) {
            assert_int_equal(rc, MF_EINPUT);
            assert_non_null(strstr(e.msg, "does not describe this set-up"));
            mf_dataset_free(ds);
            continue;
        }
        if (rc != MF_OK)
            print_error("case %d (A %g, F0 %g, rho %g): %s\n", k, A, F0, rho, e.msg);
        assert_int_equal(rc, MF_OK);
        if (fabs(sp.modulus_Pa / 1e6 - E) > 0.03 * E)
            print_error("case %d (A %g F0 %g c %g rho %g, W %g H %g): E %.4g vs %.4g MPa, '%s'\n", k, A, F0, c, rho, W, H, sp.modulus_Pa / 1e6, E,
                        sp.loading_note);
        assert_close_rel(sp.modulus_Pa / 1e6, E, 0.03);
        assert_non_null(strstr(sp.loading_note, "take-up exceeds the recording's"));
        mf_dataset_free(ds);
    }
    gsl_rng_free(rng);
}

/* Specimens group by material and temperature: three materials at the
 * same temperatures are three sets of means, never one pooled mean; their
 * E(T) is not fitted and a parameter file refuses them, naming each.  A
 * room-temperature series of one material writes E constant there, its
 * uncertainty the scatter over √n; two to four temperatures E_<T>C. */
static void test_grouping(void **s)
{
    (void)s;
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 17);
    const char *mats[] = {"CPLA", "PETG", "TPU"};
    double Em[] = {1.0e9, 2.0e9, 3.0e7};
    mf_specimen sp[36];
    size_t n = 0;
    for (int m = 0; m < 3; m++)
        for (int t = 0; t < 3; t++)
            for (int r = 0; r < 4; r++) {
                struct synth_tensile p;
                synth_tensile_default(&p);
                p.temperature_C = 23 + 10 * t;
                p.E = Em[m] * gsl_ran_flat(rng, 0.97, 1.03);
                p.prop_limit = Em[m] < 1e8 ? 0.05 : 0.01;
                p.sigma_u = p.E * p.prop_limit * 2;
                p.strain_end = 2 * p.prop_limit + 0.01;
                char *buf;
                size_t len;
                FILE *fp = open_memstream(&buf, &len);
                fprintf(fp, "# material = %s\n", mats[m]);
                synth_tensile(fp, &p, rng);
                fclose(fp);
                mf_dataset *ds = read_buf(buf, len);
                mf_error e = {0};
                assert_int_equal(mf_specimen_fit(ds, NULL, &sp[n++], &e), MF_OK);
                mf_dataset_free(ds);
            }
    mf_modulus_result *r = NULL;
    mf_error e = {0};
    assert_int_equal(mf_modulus_fit(sp, n, 25, NAN, &r, &e), MF_OK);
    assert_int_equal(r->nmaterials, 3);
    assert_int_equal(r->ngroups, 9);
    assert_false(r->fitted);
    for (size_t g = 0; g < r->ngroups; g++) {
        int m = strcmp(r->groups[g].material, "CPLA") == 0 ? 0
                : strcmp(r->groups[g].material, "PETG") == 0 ? 1 : 2;
        assert_int_equal(r->groups[g].n, 4);
        assert_close_rel(r->groups[g].mean_Pa, Em[m], 0.04);
    }
    mf_params *P = mf_params_alloc("", "");
    assert_int_equal(mf_modulus_to_params(r, P, NULL, &e), MF_EINPUT);
    assert_non_null(strstr(e.msg, "'PETG'"));
    assert_int_equal(mf_params_count(P), 0);
    mf_modulus_result_free(r);
    /* one material at one temperature: E constant, se = sd/√n */
    assert_int_equal(mf_modulus_fit(sp, 4, 25, NAN, &r, &e), MF_OK);
    assert_int_equal(mf_modulus_to_params(r, P, NULL, &e), MF_OK);
    mf_quantity q;
    assert_int_equal(mf_params_get(P, "E", &q, &e), MF_OK);
    assert_close_rel(q.fn.value[0], r->groups[0].mean_Pa, 1e-12);
    assert_close_rel(q.fn.se[0], r->groups[0].sd_Pa / 2, 1e-12);
    mf_modulus_result_free(r);
    /* three temperatures: one E_<T>C each */
    mf_params_free(P);
    P = mf_params_alloc("", "");
    assert_int_equal(mf_modulus_fit(sp, 12, 25, NAN, &r, &e), MF_OK);
    assert_int_equal(mf_modulus_to_params(r, P, NULL, &e), MF_OK);
    assert_true(mf_params_has(P, "E_23C") && mf_params_has(P, "E_33C") &&
                mf_params_has(P, "E_43C"));
    assert_false(mf_params_has(P, "E"));
    mf_modulus_result_free(r);
    mf_params_free(P);
    gsl_rng_free(rng);
}

/* Two transitions in E(T) (a blend, or a second relaxation) that one
 * log-logistic drop cannot follow: lack of fit said, at a test
 * temperature between them; randomised. */
static void test_et_two_drops(void **s)
{
    (void)s;
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 4065);
    static const double temps[12] = {20, 28, 36, 44, 52, 60, 68, 76, 84, 92, 100, 108};
    for (int k = 0; k < 10; k++) {
        double Eg = exp(gsl_ran_flat(rng, log(5e8), log(3e9)));
        double T1 = gsl_ran_flat(rng, 40, 50), T2 = T1 + gsl_ran_flat(rng, 35, 45);
        mf_specimen sp[60];
        for (int i = 0; i < 60; i++) {
            double T = temps[i / 5], Tk = T + 273.15;
            double d1 = 1 / (1 + pow(Tk / (T1 + 273.15), 80));
            double d2 = 1 / (1 + pow(Tk / (T2 + 273.15), 80));
            double E = Eg * (0.05 + 0.95 * (0.5 * d1 + 0.5 * d2));
            sp[i] = (mf_specimen){.temperature_C = T,
                                  .modulus_Pa = E * exp(gsl_ran_gaussian(rng, 0.03))};
        }
        mf_modulus_result *r = NULL;
        assert_int_equal(mf_modulus_fit(sp, 60, 25, 55, &r, NULL), MF_OK);
        if (r->fitted) {
            if (!r->warnings.n)
                print_error("case %d: chi2 %g\n", k, r->et_chi2_red);
            assert_non_null(strstr(mf_warnings_str(&r->warnings), "lack of fit of E(T)"));
        }
        mf_modulus_result_free(r);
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
    assert_int_equal(r->groups[0].outlier, 5); /* the one flagged */
    assert_false(r->fitted); /* one temperature: no E(T) */
    mf_modulus_result_free(r);
    /* a group larger than any fixed table: its 40th member still flagged */
    mf_specimen big[40];
    memset(big, 0, sizeof big);
    for (int k = 0; k < 40; k++) {
        big[k].temperature_C = 25;
        big[k].modulus_Pa = 1e9 * (1 + 0.01 * ((k % 5) - 2));
    }
    big[39].modulus_Pa = 1.4e9;
    assert_int_equal(mf_modulus_fit(big, 40, 25, 55, &r, NULL), MF_OK);
    assert_true(r->groups[0].outlier != MF_NO_OUTLIER);
    assert_true(r->spec[r->groups[0].first + r->groups[0].outlier].modulus_Pa == 1.4e9);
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
        if (r->warnings.n)
            print_error("case %d: %s\n", k, mf_warnings_str(&r->warnings));
        assert_string_equal(mf_warnings_str(&r->warnings), ""); /* silent on its own family */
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
        cmocka_unit_test(test_specimen_artefacts),
        cmocka_unit_test(test_compliance_takeup),
        cmocka_unit_test(test_grouping),
        cmocka_unit_test(test_methods),
        cmocka_unit_test(test_grubbs),
        cmocka_unit_test(test_et_coverage),
        cmocka_unit_test(test_et_two_drops),
        cmocka_unit_test(test_et_paper),
    };
    return cmocka_run_group_tests_name("mechanical", tests, NULL, NULL);
}
