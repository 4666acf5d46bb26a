/* The diagnosis on recordings with concealed effects (datasets/concealed/,
 * written by datasets/gen/generate.c with physics richer than the
 * registry's; the truth in datasets/concealed.truth.json):
 *   ≥ 90 % of the single-mechanism cases named correctly; every clean
 *   recording `none`; an effect outside the registry a mismatch with a
 *   region covering it, `unexplained` (one exception allowed: a strong
 *   loss jump that a pair mimics), with an empirical block removing most
 *   of the excess, of the right form where the shape is unambiguous;
 *   after a correct identification at least 90 % of the excess variance
 *   gone, mostly to within 1.2x the noise floor; two effects at once named
 *   as the pair in at least half the cases, and never a mechanism that is
 *   not there.  And the detection limits against the observed detection
 *   rate of generated recordings, within a factor of 1.5. */
#include "harness.h"

#include <math.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <jansson.h>

#include "matfit/diagnose.h"
#include "matfit/diagnosis.h"
#include "matfit/dsc.h"
#include "matfit/ogden.h"
#include "matfit/report_diagnose.h"
#include "synth.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* the verdicts alone: the detection limits have their own test */
static const mf_diag_options no_limits = {
    .pairs = 1, .empirical = 1, .limits = 0, .replicates = 32, .seed = 1, .threads = 2};

static void test_concealed(void **s)
{
    (void)s;
    json_error_t je;
    json_t *truth = json_load_file("datasets/concealed.truth.json", 0, &je);
    assert_non_null(truth);
    json_t *files = json_object_get(truth, "files");
    const char *name;
    json_t *t;
    int mech = 0, mech_ok = 0, clean = 0, outside = 0, tight = 0, pairs = 0, pair_ok = 0;
    int misnamed = 0, forms = 0;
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
        assert_int_equal(mf_diagnose(&m, &no_limits, &r, &err), MF_OK);
        if (strcmp(effect, "none") == 0) {
            clean++;
            if (strcmp(r->verdict, "none") != 0)
                print_error("%s: clean, verdict %s\n", name, r->verdict);
            assert_string_equal(r->verdict, "none");
            assert_false(r->mismatch);
        } else if (strncmp(effect, "outside:", 8) == 0) {
            outside++;
            json_t *ej = json_object_get(t, "event_s");
            double ev = json_number_value(ej);
            int covered = 0;
            for (size_t k = 0; k < r->nregions; k++)
                covered |= r->region_from[k] <= ev && ev <= r->region_to[k];
            if (!r->mismatch || !covered || strcmp(r->verdict, "unexplained") != 0)
                print_message("%s: %s at %.1f s: mismatch %d, covered %d, verdict %s\n",
                              name, effect, ev, r->mismatch, covered, r->verdict);
            assert_true(r->mismatch);
            assert_true(covered);
            if (strcmp(r->verdict, "unexplained") != 0) {
                misnamed++;
            } else {
                /* the empirical block: where, what shape, how large */
                const mf_diag_empirical *e = &r->empirical;
                assert_true(e->ok);
                assert_non_null(e->model);
                if (e->explains < 0.8)
                    print_error("%s: %s: the empirical %s explains %.2f\n", name, effect, e->form, e->explains);
                assert_true(e->explains >= 0.8);
                const char *want = strcmp(effect, "outside:offset_jump") == 0 ? "offset_step"
                                   : strcmp(effect, "outside:ambient_oscillation") == 0
                                       ? "periodic_ambient"
                                       : NULL;
                if (want && strcmp(e->form, want) != 0)
                    print_error("%s: %s read as the empirical %s\n", name, effect, e->form);
                if (want)
                    assert_string_equal(e->form, want);
                if (strcmp(effect, "outside:power_dropout") == 0)
                    assert_true(strcmp(e->form, "input_dropout") == 0 ||
                                strcmp(e->form, "transient_loss") == 0);
                forms++;
            }
        } else if (strchr(effect, '+')) {
            /* two at once: the pair, or one of its two, never another */
            pairs++;
            pair_ok += strcmp(r->verdict, effect) == 0;
            char want[128];
            snprintf(want, sizeof want, "+%s+", effect);
            char got[80];
            snprintf(got, sizeof got, "%s", r->verdict);
            for (char *tok = strtok(got, "+"); tok; tok = strtok(NULL, "+")) {
                char w[96];
                snprintf(w, sizeof w, "+%s+", tok);
                if (!strstr(want, w))
                    print_error("%s: %s read as %s\n", name, effect, r->verdict);
                assert_non_null(strstr(want, w));
            }
            if (strcmp(r->verdict, effect) == 0)
                assert_non_null(r->cand[r->best].mech2);
            else
                print_message("%s: %s read as %s (explained %.2f by one)\n", name, effect,
                              r->verdict, r->explained);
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
                  "%d clean; %d outside (%d misnamed, %d empirical blocks); pairs %d/%d named\n",
                  mech_ok, mech, tight, clean, outside, misnamed, forms, pair_ok, pairs);
    assert_true(mech >= 30 && clean >= 6 && outside >= 10 && pairs >= 10);
    assert_true(mech_ok >= 0.9 * mech);
    assert_true(2 * tight > mech_ok); /* "mostly" */
    assert_true(misnamed <= 1);
    assert_true(2 * pair_ok >= pairs);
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
        assert_int_equal(mf_diagnose(&m, &no_limits, &r, &err), MF_OK);
        if (strcmp(effect, "none") == 0) {
            clean++;
            assert_string_equal(r->verdict, "none");
        } else {
            mech++;
            ok += strcmp(r->verdict, effect) == 0;
            if (strcmp(r->verdict, effect) != 0)
                print_message("%s: %s read as %s\n", name, effect, r->verdict);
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

/* A Joule recording of the generator into a dataset (in memory). */
static mf_dataset *recording(const struct synth_concealed *c, unsigned long seed)
{
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, seed);
    char *buf = NULL;
    size_t len = 0;
    FILE *fp = open_memstream(&buf, &len);
    synth_concealed(fp, c, rng, NULL, NULL);
    fclose(fp);
    gsl_rng_free(rng);
    mf_dataset *ds = NULL;
    mf_error err = {0};
    assert_int_equal(mf_dataset_read_mem("limit.csv", buf, len, 0, &ds, &err), MF_OK);
    free(buf);
    return ds;
}

/* Whether the full diagnosis sees mechanism id in ds: a located mismatch
 * and the mechanism's own ΔBIC ≥ 10 (the limits' detector). */
/* What the detection limits' detector asks of a full diagnosis: a located
 * mismatch and the mechanism id alone at ΔBIC >= 10, its own fit (not the
 * evidence's), plausible. */
static int seen_in(const mf_diag_result *r, const char *id)
{
    int yes = 0;
    for (size_t k = 0; r->mismatch && k < r->ncand; k++)
        yes |= !r->cand[k].mech2 && !r->cand[k].evidence && !r->cand[k].implausible &&
               strcmp(r->cand[k].mech->id, id) == 0 && r->cand[k].delta_bic >= 10;
    return yes;
}

/* The strength seen half the time: the first crossing of 0.5 by frac[]
 * over mult[] (n of them), interpolated in log strength; NAN when none. */
static double half_crossing(const double *mult, const double *frac, int n)
{
    if (frac[0] >= 0.5)
        return mult[0];
    for (int q = 0; q + 1 < n; q++)
        if (frac[q] < 0.5 && frac[q + 1] >= 0.5) {
            double f = (0.5 - frac[q]) / (frac[q + 1] - frac[q]);
            return exp(log(mult[q]) + f * (log(mult[q + 1]) - log(mult[q])));
        }
    return NAN;
}

/* Whether the full diagnosis of ds, by its kind's registry, sees
 * mechanism id (seen_in): the detection limits' question asked of the
 * pipeline itself. */
static int seen(mf_dataset *ds, const char *id)
{
    static const mf_diag_options o = {.replicates = 8, .seed = 1, .threads = 1};
    mf_diagnosis *dg = NULL;
    mf_error err = {0};
    if (mf_diagnosis_run(ds, NULL, 0, &o, &dg, &err) != MF_OK)
        fail_msg("%s", err.msg);
    int yes = seen_in(dg->r, id);
    mf_diagnosis_free(dg);
    return yes;
}


/* A thermocouple that picks up the drive: +0.3-0.9 K on the reading while
 * the current flows (added to a clean generated recording's rows with the
 * current on).  Named drive_pickup, its offset within its interval, and
 * the base's heat capacity the sample's (within 10 % of the generator's
 * m c), not an encapsulation with C collapsed to a sixth of it. */
static void test_pickup(void **s)
{
    (void)s;
    gsl_rng *g = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(g, 906);
    for (int trial = 0; trial < 6; trial++) {
        struct synth_concealed c;
        memset(&c, 0, sizeof c);
        synth_joule_default(&c.base);
        c.base.noise_T = gsl_ran_flat(g, 0.03, 0.08);
        c.base.h = gsl_ran_flat(g, 30, 50);
        double off = gsl_ran_flat(g, 0.3, 0.9);
        char *buf = NULL, *out = NULL;
        size_t len = 0, olen = 0;
        FILE *fp = open_memstream(&buf, &len);
        gsl_rng *r2 = gsl_rng_alloc(gsl_rng_mt19937);
        gsl_rng_set(r2, 2000 + (unsigned long)trial);
        synth_concealed(fp, &c, r2, NULL, NULL);
        fclose(fp);
        gsl_rng_free(r2);
        /* the columns by the header; the offset on each row the current is on */
        FILE *o = open_memstream(&out, &olen);
        int icur = -1, itemp = -1, header = 0;
        for (char *line = strtok(buf, "\n"); line; line = strtok(NULL, "\n")) {
            if (line[0] == '#' || header == 0) {
                if (line[0] != '#') {
                    header = 1;
                    /* a column's index: the commas before its name */
                    const char *pc = strstr(line, "current_A"), *pt = strstr(line, "temperature_C");
                    icur = itemp = 0;
                    for (const char *q = line; pc && q < pc; q++)
                        icur += *q == ',';
                    for (const char *q = line; pt && q < pt; q++)
                        itemp += *q == ',';
                    if (!pc)
                        icur = -1;
                    if (!pt)
                        itemp = -1;
                }
                fprintf(o, "%s\n", line);
                continue;
            }
            double v[8] = {0};
            int n = 0;
            for (char *q = line; n < 8 && *q;) {
                v[n++] = strtod(q, &q);
                if (*q == ',')
                    q++;
            }
            if (icur >= 0 && itemp >= 0 && v[icur] > 0)
                v[itemp] += off;
            for (int k = 0; k < n; k++)
                fprintf(o, "%s%.6g", k ? "," : "", v[k]);
            fputc('\n', o);
        }
        fclose(o);
        free(buf);
        assert_true(icur >= 0 && itemp >= 0);
        mf_dataset *ds = NULL;
        mf_error err = {0};
        assert_int_equal(mf_dataset_read_mem("pickup.csv", out, olen, 0, &ds, &err), MF_OK);
        free(out);
        mf_diag_joule *j = NULL;
        mf_diag_model m;
        assert_int_equal(mf_diag_joule_alloc(ds, NULL, 0, &j, &m, &err), MF_OK);
        mf_diag_result *r = NULL;
        assert_int_equal(mf_diagnose(&m, &no_limits, &r, &err), MF_OK);
        if (strcmp(r->verdict, "drive_pickup") != 0)
            print_error("trial %d (offset %.2f K): verdict %s\n", trial, off, r->verdict);
        assert_string_equal(r->verdict, "drive_pickup");
        const mf_diag_candidate *b = &r->cand[r->best];
        double got = b->p[m.nbase], se = b->se[m.nbase];
        assert_true(fabs(got - off) <= 3 * se + 0.02);
        double C = synth_joule_area(&c.base) > 0 ? c.base.L_mm * c.base.W_mm * c.base.t_mm *
                                                       1e-9 * c.base.density * c.base.c
                                                 : NAN;
        assert_close_rel(b->p[0], C, 0.10);
        /* a candidate whose C leaves any range a polymer's specific heat
         * falls in (polymer 900-2500, elastomer 700-3500: the class is the
         * plain fit's) for the sample's mass is flagged, with the reason,
         * and never chosen */
        int flagged = 0;
        for (size_t k = 0; k < r->ncand; k++) {
            double cm = r->cand[k].p[0] / (C / c.base.c);
            if (cm < 700 || cm > 3500) {
                assert_true(r->cand[k].implausible);
                assert_non_null(strstr(r->cand[k].implausible_why, "J/(kg*K) for the sample's"));
                assert_true((int)k != r->best);
                flagged++;
            }
        }
        if (trial == 0)
            print_message("pickup: %d implausible candidate(s) flagged\n", flagged);
        mf_diag_result_free(r);
        mf_diag_joule_free(j);
        mf_dataset_free(ds);
    }
    gsl_rng_free(g);
}

/* A resistance sweep, heating then cooling at rate K/min, sampled every
 * dt s: R = R0 (1 + alpha x + c3 x^3 + curv x^2) on the sample's own
 * temperature, x = Ts - 25, with physics richer than the registry's: the
 * sample lags the sensor through two poles (tau, 0.4 tau), the drift
 * accelerates (d t + 0.3 d t^2 / t_end), the hysteresis lens is skewed
 * (u^1.3 (1-u)); relative noise 0.2 %, the sensor's 0.05 K. */
static mf_dataset *res_sweep(gsl_rng *g, double tau, double drift, double curv, double hyst)
{
    double rate = gsl_ran_flat(g, 0.5, 2) / 60, dt = 5, Tmin = 23, Tmax = 80;
    double R0 = gsl_ran_flat(g, 100, 400), alpha = gsl_ran_flat(g, 0.002, 0.006);
    double tend = 2 * (Tmax - Tmin) / rate + 600;
    char *buf = NULL;
    size_t len = 0;
    FILE *fp = open_memstream(&buf, &len);
    fprintf(fp, "# test = resistance\n# length_mm = 10\n# width_mm = 10\n# thickness_mm = 2\n"
                "time_s,temperature_C,resistance_ohm\n");
    double y1 = Tmin, y2 = Tmin;
    for (double t = 0; t <= tend; t += dt) {
        double up = (Tmax - Tmin) / rate, T;
        if (t < 300)
            T = Tmin;
        else if (t < 300 + up)
            T = Tmin + rate * (t - 300);
        else if (t < 300 + 2 * up)
            T = Tmax - rate * (t - 300 - up);
        else
            T = Tmin;
        /* two poles: the holder, then the sample (exact enough at dt << tau) */
        if (tau > 0) {
            y1 += (T - y1) * (1 - exp(-dt / tau));
            y2 += (y1 - y2) * (1 - exp(-dt / (0.4 * tau)));
        } else {
            y1 = y2 = T;
        }
        double x = y2 - 25, u = (y2 - Tmin) / (Tmax - Tmin);
        int cooling = t >= 300 + up;
        double lens = cooling && u > 0 && u < 1 ? 4.5 * pow(u, 1.3) * (1 - u) : 0;
        double R = R0 * (1 + alpha * x + curv * x * x + 0.1 * curv / 50 * x * x * x +
                         hyst * lens) *
                   (1 + drift * t + 0.3 * drift * t * t / tend);
        fprintf(fp, "%.1f,%.4f,%.8g\n", t, T + gsl_ran_gaussian(g, 0.05),
                R * (1 + gsl_ran_gaussian(g, 0.002)));
    }
    fclose(fp);
    mf_dataset *ds = NULL;
    mf_error err = {0};
    assert_int_equal(mf_dataset_read_mem("sweep.csv", buf, len, 0, &ds, &err), MF_OK);
    free(buf);
    return ds;
}

/* The resistance registry on generated sweeps: every clean one `none`; a
 * lag, a drift, a curvature and a hysteresis each named (at least 90 % of
 * them, none misnamed as an effect that is not there), randomised in rate,
 * R0, alpha, size and seed. */
static void test_resistance(void **s)
{
    (void)s;
    gsl_rng *g = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(g, 1921);
    static const char *const want[] = {"none", "thermal_lag", "resistance_drift",
                                       "nonlinear_tcr", "material_hysteresis"};
    int named = 0, total = 0;
    for (int trial = 0; trial < 20; trial++) {
        int e = trial % 5;
        double tau = e == 1 ? gsl_ran_flat(g, 60, 200) : 0;
        double drift = e == 2 ? gsl_ran_flat(g, 2e-6, 6e-6) * (gsl_rng_uniform(g) < 0.5 ? -1 : 1)
                              : 0;
        double curv = e == 3 ? gsl_ran_flat(g, 2e-5, 6e-5) : 0;
        double hyst = e == 4 ? gsl_ran_flat(g, 0.01, 0.03) : 0;
        mf_dataset *ds = res_sweep(g, tau, drift, curv, hyst);
        mf_diag_resistance *d = NULL;
        mf_diag_model m;
        mf_error err = {0};
        assert_int_equal(mf_diag_resistance_alloc(ds, &d, &m, &err), MF_OK);
        mf_diag_result *r = NULL;
        assert_int_equal(mf_diagnose(&m, &no_limits, &r, &err), MF_OK);
        if (e == 0) {
            if (strcmp(r->verdict, "none") != 0)
                print_error("clean sweep %d: %s\n", trial, r->verdict);
            assert_string_equal(r->verdict, "none");
        } else {
            total++;
            named += strcmp(r->verdict, want[e]) == 0;
            if (strcmp(r->verdict, want[e]) != 0)
                print_message("sweep %d: %s read as %s\n", trial, want[e], r->verdict);
            /* never an effect that is not there */
            if (strcmp(r->verdict, "unexplained") != 0)
                assert_non_null(strstr(r->verdict, want[e]));
        }
        mf_diag_result_free(r);
        mf_diag_resistance_free(d);
        mf_dataset_free(ds);
    }
    print_message("resistance: %d/%d named\n", named, total);
    assert_true(named >= 0.9 * total);
    gsl_rng_free(g);
}

/* The score of a registry over generated recordings: effect bits name the
 * mechanisms id[0..nid) (an effect with the bit `outside` is outside the
 * registry).  score_one checks one verdict - a clean recording `none`, an
 * outside effect `unexplained` with an empirical block, never a mechanism
 * that is not there - and counts singles and pairs named; score_end
 * asserts at least 80 % of the singles and half the pairs. */
struct score {
    const char *const *id;
    int nid;
    unsigned outside;
    int named, total, pairs, npairs;
};

static const char *score_want(const struct score *sc, unsigned e, char *want, size_t n)
{
    want[0] = '\0';
    for (int k = 0; k < sc->nid; k++)
        if (e & (1u << k))
            snprintf(want + strlen(want), n - strlen(want), "%s%s", *want ? "+" : "",
                     sc->id[k]);
    if (!*want)
        snprintf(want, n, "%s", e ? "outside the registry" : "none");
    return want;
}

/* 1 when r names exactly the single mechanism e (for a parameter check) */
static int score_one(struct score *sc, unsigned e, const mf_diag_result *r, int trial)
{
    char want[96];
    score_want(sc, e, want, sizeof want);
    print_message("recording %d: %s -> %s (explained %.2f)\n", trial, want, r->verdict,
                  r->explained);
    if (e == 0) {
        assert_string_equal(r->verdict, "none");
        return 0;
    }
    if (e & sc->outside) {
        assert_string_equal(r->verdict, "unexplained");
        assert_true(r->empirical.ok);
        return 0;
    }
    int pair = (e & (e - 1)) != 0, hit = strcmp(r->verdict, want) == 0;
    sc->npairs += pair;
    sc->pairs += pair && hit;
    sc->total += !pair;
    sc->named += !pair && hit;
    for (int k = 0; k < sc->nid; k++)
        if (!(e & (1u << k)) && strstr(r->verdict, sc->id[k]))
            fail_msg("recording %d: %s read as %s", trial, want, r->verdict);
    return !pair && hit;
}

/* The diagnosis of ds by its kind's registry (mf_diagnosis_run, as matfit
 * diagnose picks it), without the limits; the test fails naming why when
 * it cannot run.  The caller frees it (mf_diagnosis_free). */
static mf_diagnosis *diagnose_kind(mf_dataset *ds, int trial)
{
    mf_diagnosis *dg = NULL;
    mf_error err = {0};
    if (mf_diagnosis_run(ds, NULL, 0, &no_limits, &dg, &err) != MF_OK)
        fail_msg("recording %d: %s", trial, err.msg);
    if (getenv("MATFIT_DEBUG"))
        mf_report_diagnose(stdout, &dg->m, dg->r);
    return dg;
}

static void score_end(const struct score *sc, const char *what)
{
    print_message("%s: %d/%d singles, %d/%d pairs named\n", what, sc->named, sc->total,
                  sc->pairs, sc->npairs);
    assert_true(sc->named >= 0.8 * sc->total);
    assert_true(2 * sc->pairs >= sc->npairs);
}

/* A DSC heating scan around a glass transition, with physics richer than
 * the DSC registry's (an erf step, not a logistic; a three-stage lag; a
 * bounded rational bow of the baseline; a gamma-shaped overshoot; an erf second step; a bi-Gaussian
 * crystallisation; a contact step that settles exponentially; AR(1)
 * noise): effect bits 1 lag, 2 curve, 4 relax, 8 step2, 16 cc, 32
 * contact, 64 a periodic wiggle (outside the registry).  The effect's
 * size comes from g within ranges each detectable alone. */
static int dump_scan; /* write the next scan to $MATFIT_DUMP (debugging) */
/* one sample at several rates: the rate (K/min) and Tg held where > 0; the
 * sample's temperature behind the sensor's by rate x shift_s (a ramp
 * through the pan's first-order lag: a steady delay, invisible in one
 * scan); its kinetic shift of Tg (K per decade of rate about 10 K/min) */
static struct {
    double rate, Tg, shift_s, kin;
    double hcc, cc_off, jump, ct_off; /* a crystallisation's or a contact's
                                        * size (J/g; W/g) and offset from Tg
                                        * (K), held where nonzero */
} scan_force;

static mf_dataset *dsc_scan(gsl_rng *g, unsigned effect, double *truth /* [4] */)
{
    double beta = gsl_ran_flat(g, 5, 20) / 60, mass = gsl_ran_flat(g, 5, 10);
    double Tg = gsl_ran_flat(g, 50, 110), sg = gsl_ran_flat(g, 1.5, 3);
    double dcp = gsl_ran_flat(g, 0.25, 0.5), H = mass * beta * dcp; /* mW */
    double noise = H * gsl_ran_flat(g, 0.003, 0.008), phi = gsl_ran_flat(g, 0.2, 0.6);
    double T0 = Tg - 30, T1 = Tg + 45, dT = 0.1;
    int exo_up = gsl_rng_uniform(g) < 0.5;
    double tau = fmin(gsl_ran_flat(g, 1.5, 2.5) * sg / beta / 1.55, 40);
    if (scan_force.rate > 0) {
        beta = scan_force.rate / 60;
        Tg = scan_force.Tg + scan_force.kin * log10(scan_force.rate / 10) +
             beta * scan_force.shift_s;
        sg = 2;
        dcp = 0.35;
        mass = 8;
        H = mass * beta * dcp;
        noise = H * 0.004;
        T0 = Tg - 30;
        T1 = Tg + 45;
    }
    double c2 = H * gsl_ran_flat(g, 1.2, 2.4) * (gsl_rng_uniform(g) < 0.5 ? -1 : 1);
    double xb = gsl_ran_flat(g, -10, 10);
    double hrel = gsl_ran_flat(g, 0.6, 2), Trel = Tg + sg * gsl_ran_flat(g, 0.5, 1.2);
    double d2 = gsl_ran_flat(g, 0.3, 0.6) * dcp, T2 = Tg + 2.5 * sg + gsl_ran_flat(g, 2, 5);
    double s2 = gsl_ran_flat(g, 1, 2);
    if (effect & (effect - 1)) {
        /* two at once: sizes of one order, neither hiding the other */
        hrel *= 0.5;
        d2 *= 0.5;
    }
    double hcc = gsl_ran_flat(g, 1, 3), Tcc = Tg + 2.5 * sg + gsl_ran_flat(g, 6, 10);
    double sl = gsl_ran_flat(g, 2, 3), sr = gsl_ran_flat(g, 3, 5);
    double jump = H * gsl_ran_flat(g, 0.08, 0.15) * (gsl_rng_uniform(g) < 0.5 ? -1 : 1) *
                  (effect & (effect - 1) ? 2 : 1);
    double Tct = Tg - 2.5 * sg - gsl_ran_flat(g, 2, 6); /* in the lower baseline */
    double wig = H * gsl_ran_flat(g, 0.02, 0.04), per = gsl_ran_flat(g, 5, 9);
    if (scan_force.hcc > 0) {
        hcc = scan_force.hcc;
        Tcc = Tg + scan_force.cc_off;
        sl = sr = 3;
    }
    if (scan_force.jump != 0) {
        jump = scan_force.jump * mass;
        Tct = Tg + scan_force.ct_off;
    }
    if (truth) {
        truth[0] = 1.55 * tau;
        truth[1] = hrel;
        truth[2] = hcc;
        truth[3] = Tg;
    }
    char *buf = NULL;
    size_t len = 0;
    FILE *fp = open_memstream(&buf, &len);
    fprintf(fp, "# test = dsc\n# mass_mg = %.6g\n# rate_C_per_min = %.6g\n# exo = %s\n",
            mass, beta * 60, exo_up ? "up" : "down");
    if (dump_scan)
        fprintf(fp, "# truth = Tg %g sg %g dcp %g tau %g c2 %g hrel %g Trel %g d2 %g T2 %g "
                    "hcc %g Tcc %g jump %g Tct %g\n", Tg, sg, dcp, tau, c2, hrel, Trel, d2, T2,
                hcc, Tcc, jump / mass, Tct);
    fprintf(fp, "time_s,temperature_C,heat_flow_mW\n");
    size_t n = (size_t)((T1 - T0) / dT + 0.5) + 1;
    double *hf = malloc(n * sizeof *hf);
    for (size_t i = 0; i < n; i++) {
        double T = T0 + dT * (double)i, x = T - Tg;
        double cp = 1.2 + 0.004 * x + dcp * 0.5 * (1 + erf(x / (sqrt(2) * sg))) +
                    (x > 0 ? 0.001 * x : 0) * 0.5 * (1 + erf(x / (sqrt(2) * sg)));
        double v = -mass * beta * cp + 0.01 + 0.0002 * (T - T0); /* endothermic down */
        if (effect & 2)
            v += c2 * (x - xb) * (x - xb) / (2500 + (x - xb) * (x - xb)); /* a bounded bow */
        if ((effect & 4) && T > Trel - sg) {
            double z = (T - Trel + sg) / (0.8 * sg);
            v -= mass * beta * hrel * z * z * exp(-z) / (2 * 0.8 * sg);
        }
        if (effect & 8)
            v -= mass * beta * d2 * 0.5 * (1 + erf((T - T2) / (sqrt(2) * s2)));
        if (effect & 16) {
            double s = T < Tcc ? sl : sr;
            v += mass * beta * hcc * exp(-0.5 * (T - Tcc) * (T - Tcc) / (s * s)) /
                 (sqrt(2 * M_PI) * 0.5 * (sl + sr));
        }
        if ((effect & 32) && T > Tct)
            v += jump * (1 - exp(-(T - Tct) / 0.3));
        if (effect & 64)
            v += wig * sin(2 * M_PI * T / per); /* the cell's controller hunting */
        hf[i] = v;
    }
    if (effect & 1) {
        /* three stages: the holder, the pan, the sample */
        /* in 20 substeps a sample, the input interpolated: a continuous lag */
        double y1 = hf[0], y2 = hf[0], y3 = hf[0], h = dT / beta / 20, prev = hf[0];
        for (size_t i = 0; i < n; i++) {
            for (int k = 1; k <= 20; k++) {
                double in = prev + (hf[i] - prev) * k / 20.0;
                y1 += (in - y1) * (1 - exp(-h / tau));
                y2 += (y1 - y2) * (1 - exp(-h / (0.4 * tau)));
                y3 += (y2 - y3) * (1 - exp(-h / (0.15 * tau)));
            }
            prev = hf[i];
            hf[i] = y3;
        }
    }
    double e = 0;
    for (size_t i = 0; i < n; i++) {
        double T = T0 + dT * (double)i;
        e = phi * e + sqrt(1 - phi * phi) * gsl_ran_gaussian(g, noise);
        fprintf(fp, "%.3f,%.3f,%.7f\n", (T - T0) / beta, T, (exo_up ? 1 : -1) * (hf[i] + e));
    }
    free(hf);
    fclose(fp);
    mf_dataset *ds = NULL;
    mf_error err = {0};
    if (dump_scan && getenv("MATFIT_DUMP")) {
        FILE *dump = fopen(getenv("MATFIT_DUMP"), "w");
        if (dump) {
            fwrite(buf, 1, len, dump);
            fclose(dump);
        }
    }
    dump_scan = 0;
    assert_int_equal(mf_dataset_read_mem("scan.csv", buf, len, 0, &ds, &err), MF_OK);
    free(buf);
    return ds;
}

/* The DSC registry on generated scans (dsc_scan): every clean scan
 * `none`; a lag, a curved baseline, an overshoot, a second step, a cold
 * crystallisation and a contact step each named (at least 80 % of them),
 * never an effect that is not there; two at once named as the pair in at
 * least half the cases; a periodic wiggle outside the registry
 * `unexplained` with an empirical form that removes most of it.
 * Randomised in rate, mass, Tg, its width, the sizes and the noise. */
static void test_dsc(void **s)
{
    (void)s;
    gsl_rng *g = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(g, 11357);
    static const char *const id[6] = {"thermal_lag",          "curved_baseline",
                                      "enthalpy_relaxation",  "second_glass_step",
                                      "cold_crystallisation", "pan_contact"};
    static const unsigned cases[] = {0, 1, 2, 4, 8, 16, 32, 4 | 32, 8 | 32, 64};
    struct score sc = {id, 6, 64, 0, 0, 0, 0};
    for (int trial = 0; trial < 20; trial++) {
        unsigned e = cases[trial % 10];
        double truth[4];
        if (getenv("MATFIT_TRIAL") && atoi(getenv("MATFIT_TRIAL")) != trial) {
            mf_dataset_free(dsc_scan(g, e, truth));
            continue;
        }
        dump_scan = getenv("MATFIT_DUMP") != NULL;
        mf_dataset *ds = dsc_scan(g, e, truth);
        mf_diagnosis *dg = diagnose_kind(ds, trial);
        const mf_diag_result *r = dg->r;
        /* an enthalpy is the same whatever the peak's shape: a named
         * crystallisation's within a quarter (or three standard errors)
         * of the generator's; an overshoot's within a half, as its area
         * trades against the step's own shape (docs/DIAGNOSE.md) */
        if (score_one(&sc, e, r, trial) && (e == 4 || e == 16)) {
            const mf_diag_candidate *c = &r->cand[r->best];
            size_t nb = dg->m.nbase;
            double H = c->p[nb], se = c->se[nb], t = e == 4 ? truth[1] : truth[2];
            print_message("    enthalpy %.3g +/- %.2g J/g, generated %.3g\n", H, se, t);
            assert_true(fabs(H - t) <= fmax(3 * se, (e == 4 ? 0.5 : 0.25) * t));
        }
        mf_diagnosis_free(dg);
        mf_dataset_free(ds);
    }
    score_end(&sc, "dsc");
    gsl_rng_free(g);
}

/* The DSC fit beside what the registry names: a contact's step in the
 * lower baseline is never taken for the glass transition (the largest
 * endothermic step is), and said; a crystallisation straight after the
 * step leaves no upper baseline, and the step is still found, across it,
 * with the overlap or the step model's lack of fit said.  Randomised
 * scans of dsc_scan; the generator's Tg is the erf step's centre. */
static void test_dsc_fit_overlaps(void **s)
{
    (void)s;
    gsl_rng *g = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(g, 113572);
    for (int trial = 0; trial < 12; trial++) {
        unsigned e = trial % 2 ? 16 : 32;
        double truth[4];
        mf_dataset *ds = dsc_scan(g, e, truth);
        mf_dsc_result *r = NULL;
        mf_error err = {0};
        assert_int_equal(mf_dsc_fit(ds, NULL, &r, &err), MF_OK);
        const char *w = mf_warnings_str(&r->warnings);
        print_message("scan %d (%s): Tg %s %.2f, generated %.2f\n", trial,
                      e == 16 ? "crystallisation" : "contact", r->tg.found ? "found" : "not found",
                      r->tg.midpoint, truth[3]);
        assert_true(r->tg.found);
        assert_true(fabs(r->tg.midpoint - truth[3]) < (e == 16 ? 2.0 : 1.0));
        /* said: as a step of its own, an overlap, or the step model's lack
         * of fit over a baseline that holds it */
        if (!strstr(w, e == 32 ? "further step of the heat flow" : "overlaps a thermal event"))
            assert_non_null(strstr(w, "lack of fit at the glass transition"));
        mf_dsc_result_free(r);
        mf_dataset_free(ds);
    }
    gsl_rng_free(g);
}

/* A sample's scans at 5, 10, 20 and 40 K/min: with a lag the midpoint
 * moves in proportion to the rate (thermal_lag, its lag within three
 * standard errors of the generator's), with the glass's kinetics in
 * proportion to its logarithm (glass_kinetics), with neither not at all
 * (none); two rates alone say rate_dependent.  Randomised Tg, lag, shift
 * and noise. */
static void test_dsc_rates(void **s)
{
    (void)s;
    gsl_rng *g = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(g, 11358);
    static const double rates[4] = {5, 10, 20, 40};
    for (int trial = 0; trial < 6; trial++) {
        int kind = trial % 3; /* 0 lag, 1 kinetics, 2 neither */
        scan_force.Tg = gsl_ran_flat(g, 50, 100);
        scan_force.shift_s = kind == 0 ? gsl_ran_flat(g, 4, 15) : 0;
        scan_force.kin = kind == 1 ? gsl_ran_flat(g, 2, 5) : 0;
        mf_dataset *ds[4];
        for (int k = 0; k < 4; k++) {
            scan_force.rate = rates[k];
            ds[k] = dsc_scan(g, 0, NULL);
        }
        mf_dsc_rates *R = NULL;
        mf_error err = {0};
        if (mf_dsc_rates_fit(ds, 4, &R, &err) != MF_OK)
            fail_msg("rates %d: %s", trial, err.msg);
        print_message("rates %d: %s (lag %.3g +/- %.2g s, generated %.3g; kinetics %.3g +/- "
                      "%.2g K/decade, generated %.3g)\n", trial, R->verdict, R->tau,
                      R->se_tau, scan_force.shift_s, R->kin, R->se_kin, scan_force.kin);
        static const char *const want[3] = {"thermal_lag", "glass_kinetics", "none"};
        assert_string_equal(R->verdict, want[kind]);
        if (kind == 0)
            assert_true(fabs(R->tau - scan_force.shift_s) <
                        fmax(3 * R->se_tau, 0.1 * scan_force.shift_s));
        mf_dsc_rates_free(R);
        /* two rates: a shift, but not which */
        if (kind < 2) {
            assert_int_equal(mf_dsc_rates_fit(ds + 1, 2, &R, &err), MF_OK);
            assert_string_equal(R->verdict, "rate_dependent");
            mf_dsc_rates_free(R);
        }
        for (int k = 0; k < 4; k++)
            mf_dataset_free(ds[k]);
    }
    memset(&scan_force, 0, sizeof scan_force);
    gsl_rng_free(g);
}

/* A silicone's cyclic uniaxial recording (three cycles to growing
 * stretches, at a constant stretch rate), with physics richer than the
 * uniaxial registry's: a two-term Ogden solid; effect bits 1 Mullins
 * softening (Ogden-Roxburgh: 1 - erf((Wmax - W)/m)/r on the strain
 * energy), 2 a hysteresis of its own shape on the unloadings, 4 a slack
 * taken up smoothly (softplus), 8 two Prony terms (tau and 5 tau), 16 a
 * grip slip (outside the registry: from a moment in the second loading
 * the specimen is stretched less than the crosshead says); AR(1) noise,
 * relative and absolute. */
static mf_dataset *uni_rec(gsl_rng *g, unsigned effect, double *soft_at_1)
{
    double mu[2] = {gsl_ran_flat(g, 0.03, 0.1), gsl_ran_flat(g, 2e-4, 1e-3)};
    double al[2] = {gsl_ran_flat(g, 1.5, 3), gsl_ran_flat(g, 4, 7)};
    double A = gsl_ran_flat(g, 0.6, 1.0), rate = gsl_ran_flat(g, 0.05, 0.2); /* 1/s */
    double r = gsl_ran_flat(g, 1.5, 3), h = gsl_ran_flat(g, 0.12, 0.25);
    *soft_at_1 = erf(2.5) / r; /* the loss of stress back at stretch 1 */
    double l0 = gsl_ran_flat(g, 1.03, 1.07), gv = gsl_ran_flat(g, 0.15, 0.3);
    double tv = gsl_ran_flat(g, 2, 8), phi = gsl_ran_flat(g, 0.2, 0.5);
    double slip = gsl_ran_flat(g, 0.06, 0.1), lslip = 1 + gsl_ran_flat(g, 0.5, 0.9) * A;
    int slipped = 0;
    char *buf = NULL;
    size_t len = 0;
    FILE *fp = open_memstream(&buf, &len);
    fprintf(fp, "# test = uniaxial\n# mode = uniaxial\n# material = silicone (generated)\n"
                "time_s,stretch,nominal_stress_MPa\n");
    /* the path: 1 -> 1 + A/2 -> 1.02 -> 1 + A -> 1.02 -> 1 + 1.5 A -> 1.02 */
    double tops[3] = {1 + 0.5 * A, 1 + A, 1 + 1.5 * A}, l = 1.01, t = 0, M = 1, e = 0;
    double Wmax = 0, y1 = 0, y2 = 0, prev = 0;
#define OGW(x) (mu[0] / al[0] * (pow(x, al[0]) + 2 * pow(x, -al[0] / 2) - 3) + \
                mu[1] / al[1] * (pow(x, al[1]) + 2 * pow(x, -al[1] / 2) - 3))
    for (int c = 0; c < 3; c++) {
        for (int dir = 1; dir >= -1; dir -= 2) {
            double to = dir > 0 ? tops[c] : 1.02;
            while (dir > 0 ? l < to : l > to) {
                l += dir * 0.01;
                t += 0.01 / rate;
                double le = l;
                if ((effect & 16) && c == 1 && dir > 0 && l >= lslip)
                    slipped = 1;
                if (slipped)
                    le = l - slip * (l - 1);
                if (effect & 4) /* a slack taken up over a few thousandths */
                    le = 1 + 0.004 * log1p(exp((le / l0 - 1) / 0.004));
                double s = le > 1 ? mf_ogden_stress(MF_UNIAXIAL, 2, mu, al, le) : 0;
                if (effect & 4)
                    s /= l0;
                M = fmax(M, l);
                double W = OGW(le);
                Wmax = fmax(Wmax, W);
                double u = (l - 1) / (M - 1);
                if ((effect & 1) && l < M - 1e-9)
                    s *= 1 - erf((Wmax - W) / (0.4 * Wmax)) / r;
                if ((effect & 2) && dir < 0)
                    s *= 1 - h * pow(1 - u, 0.7) * (1 + 0.3 * u);
                if (effect & 8) {
                    /* two Prony terms, tau and 5 tau */
                    double dt = 0.01 / rate, e1 = exp(-dt / tv), e2 = exp(-dt / (5 * tv));
                    y1 = y1 * e1 + (s - prev) * tv / dt * (1 - e1);
                    y2 = y2 * e2 + (s - prev) * 5 * tv / dt * (1 - e2);
                    prev = s;
                    s = (1 - gv) * s + 0.5 * gv * (y1 + y2);
                }
                e = phi * e + sqrt(1 - phi * phi) * gsl_ran_gaussian(g, 1);
                fprintf(fp, "%.3f,%.5f,%.7g\n", t, l, s * (1 + 0.003 * e) + 1e-5 * gsl_ran_gaussian(g, 1));
            }
        }
    }
#undef OGW
    fclose(fp);
    mf_dataset *ds = NULL;
    mf_error err = {0};
    assert_int_equal(mf_dataset_read_mem("uniaxial.csv", buf, len, 0, &ds, &err), MF_OK);
    free(buf);
    return ds;
}

/* The uniaxial registry on generated cyclic recordings (uni_rec): every
 * clean one `none`; a Mullins softening, a hysteresis, a slack and a
 * viscoelastic relaxation each named (at least 80 % of them), never an
 * effect that is not there.  Randomised Ogden terms, stretches, rate,
 * sizes and noise. */
static void test_uniaxial(void **s)
{
    (void)s;
    gsl_rng *g = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(g, 412);
    static const char *const id[4] = {"mullins_softening", "hysteresis", "slack",
                                      "viscoelastic"};
    static const unsigned cases[] = {0, 1, 2, 4, 8, 1 | 8, 1 | 4, 16};
    struct score sc = {id, 4, 16, 0, 0, 0, 0};
    for (int trial = 0; trial < 16; trial++) {
        unsigned e = cases[trial % 8];
        double soft;
        mf_dataset *ds = uni_rec(g, e, &soft);
        mf_diagnosis *dg = diagnose_kind(ds, trial);
        const mf_diag_result *r = dg->r;
        /* a named softening is the generator's loss back at stretch 1 */
        if (score_one(&sc, e, r, trial) && e == 1) {
            const mf_diag_candidate *c = &r->cand[r->best];
            size_t nb = dg->m.nbase;
            print_message("    softening %.3g +/- %.2g, generated %.3g\n", c->p[nb], c->se[nb],
                          soft);
            assert_true(fabs(c->p[nb] - soft) < fmax(3 * c->se[nb], 0.2 * soft));
        }
        mf_diagnosis_free(dg);
        mf_dataset_free(ds);
    }
    score_end(&sc, "uniaxial");
    gsl_rng_free(g);
}

/* A tensile specimen's curve to 2 % strain (chord modulus 0.05-0.25 %)
 * with physics richer than the tensile registry's: a linear solid that
 * bends past 1.5 %; effect bits 1 a slack taken up exponentially well into
 * the modulus's range, 2 a bend inside it (a power 1.7 past a strain), 4 a
 * grip slip (a smoothstep of the strain at one load), 8 a crosshead strain
 * with a seating compliance growing as a power 0.7 of the stress, 16 a
 * load-cell vibration (outside the registry); AR(1) noise. */
static mf_dataset *ten_rec(gsl_rng *g, unsigned effect)
{
    double E = gsl_ran_flat(g, 500, 3000); /* MPa */
    double t = gsl_ran_flat(g, 1.5e-3, 2.5e-3), xb = gsl_ran_flat(g, 2.5e-3, 3.5e-3);
    double kb = gsl_ran_flat(g, 0.3, 0.6), es = gsl_ran_flat(g, 1.5e-3, 3.5e-3);
    double slip = gsl_ran_flat(g, 1e-4, 2e-4), cs = gsl_ran_flat(g, 1e-4, 2e-4);
    double noise = E * 5e-3 * gsl_ran_flat(g, 5e-4, 1e-3), phi = gsl_ran_flat(g, 0, 0.4);
    char *buf = NULL;
    size_t len = 0;
    FILE *fp = open_memstream(&buf, &len);
    fprintf(fp, "# test = tensile\n# temperature_C = 25\n# specimen = gen\n# width_mm = 13\n"
                "# thickness_mm = 2\n# gauge_length_mm = 50\n# rate_mm_per_min = 1\n%s"
                "strain,stress_MPa\n", effect & 8 ? "# strain_source = crosshead\n" : "");
    double e0 = 0;
    for (int i = 0; i <= 8000; i++) {
        double e = 2.5e-6 * i, x = e;
        if (effect & 1) /* the slack: strain of the specimen itself */
            x = e - t * (1 - exp(-e / t));
        if (effect & 4) {
            double z = (e - es) / 5e-5, sm = z <= 0 ? 0 : z >= 1 ? 1 : z * z * (3 - 2 * z);
            x -= slip * sm;
        }
        double sgm = E * x;
        if (x > 0.015)
            sgm = E * 0.015 + E * 0.005 * tanh((x - 0.015) / 0.005);
        if ((effect & 2) && x > xb)
            sgm -= E * kb * pow(x - xb, 1.7) / pow(0.002, 0.7);
        double ea = e;
        if (effect & 8) /* the crosshead also reads the seating */
            ea = e + cs * pow(fmax(sgm, 0) / (E * 0.005), 0.7);
        if (effect & 16)
            sgm += 0.004 * E * 0.005 * sin(2 * M_PI * i / 140.0);
        e0 = phi * e0 + sqrt(1 - phi * phi) * gsl_ran_gaussian(g, noise);
        fprintf(fp, "%.8f,%.6f\n", ea, sgm + e0);
    }
    fclose(fp);
    mf_dataset *ds = NULL;
    mf_error err = {0};
    assert_int_equal(mf_dataset_read_mem("tensile.csv", buf, len, 0, &ds, &err), MF_OK);
    free(buf);
    return ds;
}

/* The tensile registry on generated specimens (ten_rec): every clean one
 * `none`; a slack into the modulus's range, a bend inside it, a grip slip
 * and a crosshead's seating each named (at least 80 % of them), never an
 * effect that is not there; a vibration outside the registry
 * `unexplained`.  Randomised modulus, sizes, places and noise. */
static void test_tensile(void **s)
{
    (void)s;
    gsl_rng *g = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(g, 638);
    static const char *const id[4] = {"residual_toe", "early_yield", "grip_slip",
                                      "seating_compliance"};
    static const unsigned cases[] = {0, 1, 2, 4, 8, 16, 2 | 4, 1 | 4};
    struct score sc = {id, 4, 16, 0, 0, 0, 0};
    for (int trial = 0; trial < 16; trial++) {
        unsigned e = cases[trial % 8];
        mf_dataset *ds = ten_rec(g, e);
        mf_diagnosis *dg = diagnose_kind(ds, trial);
        score_one(&sc, e, dg->r, trial);
        mf_diagnosis_free(dg);
        mf_dataset_free(ds);
    }
    score_end(&sc, "tensile");
    gsl_rng_free(g);
}

/* The DSC registry's detection limits against the observed detection rate
 * (as test_limits for a Joule recording): a clean scan's limits for a
 * crystallisation (H_cc) and a contact (jump), then scans of the
 * generator (a bi-Gaussian, an exponentially settling step: not the
 * registry's forms) at 0.5x to 2x each limit at the limits' probe
 * places, diagnosed in full; the strength seen half the time within a
 * factor of 1.5 of the limit. */
static void test_limits_dsc(void **s)
{
    (void)s;
    gsl_rng *g = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(g, 113573);
    static const double mult[] = {0.5, 0.7, 1.0, 1.4, 2.0};
    enum { NM = 5, REP = 6 };
    memset(&scan_force, 0, sizeof scan_force);
    scan_force.rate = 10;
    scan_force.Tg = gsl_ran_flat(g, 55, 95);
    mf_dataset *ds0 = dsc_scan(g, 0, NULL);
    mf_diag_dsc *d = NULL;
    mf_diag_model m;
    mf_error err = {0};
    assert_int_equal(mf_diag_dsc_alloc(ds0, &d, &m, &err), MF_OK);
    mf_diag_options o;
    mf_diag_options_default(&o);
    o.replicates = 16;
    mf_diag_result *r = NULL;
    assert_int_equal(mf_diagnose(&m, &o, &r, &err), MF_OK);
    assert_string_equal(r->verdict, "none");
    for (int which = 0; which < 2; which++) {
        const char *id = which == 0 ? "cold_crystallisation" : "pan_contact";
        const mf_diag_limit *lim = NULL;
        for (size_t k = 0; k < r->nlimits; k++)
            if (strcmp(r->limit[k].mech->id, id) == 0)
                lim = &r->limit[k];
        assert_non_null(lim);
        assert_true(isfinite(lim->value) && lim->value > 0);
        /* the probe's place, as an offset from the fitted step's centre */
        double off = lim->mech->probe[1], x0 = r->base_p[3];
        double frac[NM];
        for (int q = 0; q < NM; q++) {
            int yes = 0;
            for (int k = 0; k < REP; k++) {
                memset(&scan_force.hcc, 0, 4 * sizeof scan_force.hcc);
                if (which == 0) {
                    scan_force.hcc = lim->value * mult[q];
                    scan_force.cc_off = x0 + off - scan_force.Tg;
                } else {
                    scan_force.jump = lim->value * mult[q];
                    scan_force.ct_off = x0 + off - scan_force.Tg;
                }
                dump_scan = which == 1 && getenv("MATFIT_DUMP");
                mf_dataset *ds = dsc_scan(g, which == 0 ? 16 : 32, NULL);
                yes += seen(ds, id);
                mf_dataset_free(ds);
            }
            frac[q] = (double)yes / REP;
        }
        double obs = half_crossing(mult, frac, NM);
        print_message("%s: limit %.4g %s; observed detection at 0.5..2x: %.2f %.2f %.2f "
                      "%.2f %.2f; 50 %% at %.2fx\n", id, lim->value, lim->unit, frac[0],
                      frac[1], frac[2], frac[3], frac[4], obs);
        assert_true(isfinite(obs));
        assert_true(obs >= 1 / 1.5 && obs <= 1.5);
    }
    memset(&scan_force, 0, sizeof scan_force);
    mf_diag_result_free(r);
    mf_diag_dsc_free(d);
    mf_dataset_free(ds0);
    gsl_rng_free(g);
}

/* The detection limits never contradict the verdict: on the concealed
 * encapsulations (a second thermal mass, C2/C 1.8-6.8 as fitted), the
 * named mechanism's limit is a number at most its fitted strength (before,
 * five of them said it "would not be seen even at C2/C = 20" while naming
 * it), probed at the recording's own coupling. */
static void test_limits_agree(void **s)
{
    (void)s;
    static const char *const recs[] = {"rec_20.csv", "rec_26.csv", "rec_31.csv",
                                       "rec_37.csv", "rec_40.csv"};
    int bounds = 0;
    for (size_t q = 0; q < sizeof recs / sizeof recs[0]; q++) {
        char path[128];
        snprintf(path, sizeof path, "datasets/concealed/%s", recs[q]);
        mf_dataset *ds = NULL;
        mf_error err = {0};
        assert_int_equal(mf_dataset_read(path, 0, &ds, &err), MF_OK);
        mf_diag_joule *j = NULL;
        mf_diag_model m;
        assert_int_equal(mf_diag_joule_alloc(ds, NULL, 0, &j, &m, &err), MF_OK);
        mf_diag_options o;
        mf_diag_options_default(&o);
        o.replicates = 16;
        mf_diag_result *r = NULL;
        assert_int_equal(mf_diagnose(&m, &o, &r, &err), MF_OK);
        assert_true(r->best >= 0);
        if (q == 0) {
            /* the limits on two threads are those of one, bit for bit */
            mf_diag_options o2 = o;
            o2.threads = 2;
            mf_diag_result *r2 = NULL;
            assert_int_equal(mf_diagnose(&m, &o2, &r2, &err), MF_OK);
            assert_int_equal(r2->nlimits, r->nlimits);
            for (size_t k = 0; k < r->nlimits; k++)
                assert_memory_equal(&r2->limit[k].value, &r->limit[k].value, sizeof(double));
            mf_diag_result_free(r2);
        }
        const mf_diag_candidate *c = &r->cand[r->best];
        for (size_t k = 0; k < r->nlimits; k++) {
            const mf_diag_limit *l = &r->limit[k];
            size_t mk = (size_t)(l->mech - m.mech);
            if (!(c->mask & (1u << mk)) || strcmp(r->verdict, "unexplained") == 0)
                continue;
            size_t off = m.nbase;
            for (size_t z = 0; z < mk; z++)
                if (c->mask & (1u << z))
                    off += m.mech[z].nextra;
            double strength = l->mech->sign * (c->p[off + l->mech->strength] -
                                               l->mech->nested[l->mech->strength]);
            print_message("%s: %s named at %.3g, limit %.3g%s\n", recs[q], l->mech->id,
                          strength, l->value, l->at_most ? " (at most)" : "");
            assert_true(isfinite(l->value));
            assert_true(l->value <= strength * (1 + 1e-9));
            bounds += l->at_most;
        }
        mf_diag_result_free(r);
        mf_diag_joule_free(j);
        mf_dataset_free(ds);
    }
    /* most are limits found below the fitted strength, not bounds */
    assert_true(bounds <= 2);
}

/* The TMA registry beyond shrinkage and indentation: runs to 110 degC of
 * a cold crystallisation (an erf densification 30 K past Tg with a tail)
 * and the probe seating (a hyperbolic settle), from the generator (not
 * the registry's forms), and clean runs:
 * every clean one `none`, at least 80 % named, none misnamed.  Randomised
 * Tg, CTEs, sizes and noise. */
static void test_tma_more(void **s)
{
    (void)s;
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 8312);
    static const char *const id[5] = {"none", "", "", "cold_crystallisation",
                                      "probe_seating"};
    int named = 0, total = 0;
    for (int trial = 0; trial < 12; trial++) {
        int effect = (int[]){0, 3, 4}[trial % 3];
        struct synth_tma p;
        synth_tma_default(&p);
        p.T1 = 110;
        p.Tg = gsl_ran_flat(rng, 50, 65);
        p.cte_below = gsl_ran_flat(rng, 100e-6, 200e-6);
        p.cte_above = p.cte_below * gsl_ran_flat(rng, 2, 3);
        double strength = effect == 3 ? gsl_ran_flat(rng, 1e-3, 3e-3)
                                      : gsl_ran_flat(rng, 2e-4, 5e-4);
        char *buf;
        size_t len;
        FILE *fp = open_memstream(&buf, &len);
        synth_tma_effect(fp, &p, effect, strength, rng);
        fclose(fp);
        mf_dataset *ds = NULL;
        mf_error err = {0};
        assert_int_equal(mf_dataset_read_mem("tma.csv", buf, len, 0, &ds, &err), MF_OK);
        free(buf);
        mf_diag_tma *tm = NULL;
        mf_diag_model m;
        assert_int_equal(mf_diag_tma_alloc(ds, &tm, &m, &err), MF_OK);
        mf_diag_result *r = NULL;
        assert_int_equal(mf_diagnose(&m, &no_limits, &r, &err), MF_OK);
        print_message("run %d: %s -> %s\n", trial, id[effect], r->verdict);
        if (effect == 0) {
            assert_string_equal(r->verdict, "none");
        } else {
            total++;
            named += strcmp(r->verdict, id[effect]) == 0;
            /* never a contraction or a lag that is not there */
            static const char *const others[] = {"residual_stress_shrinkage",
                                                 "probe_indentation", "cold_crystallisation",
                                                 "probe_seating"};
            for (int k = 0; k < 4; k++)
                if (strcmp(others[k], id[effect]) != 0 && strstr(r->verdict, others[k]))
                    fail_msg("run %d: %s read as %s", trial, id[effect], r->verdict);
        }
        mf_diag_result_free(r);
        mf_diag_tma_free(tm);
        mf_dataset_free(ds);
    }
    print_message("tma: %d/%d of the new mechanisms named\n", named, total);
    assert_true(named >= 0.8 * total);
    gsl_rng_free(rng);
}

/* An input_dropout during the cooling is described as what it is: a clean
 * generated recording whose reading sags for a while after the drive has
 * stopped (a probe losing contact) is unexplained, its empirical block a
 * sag during the cooling "with the drive already off", not the drive's
 * effect dropping out. */
static void test_cooling_sag(void **s)
{
    (void)s;
    struct synth_joule p;
    synth_joule_default(&p);
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 606);
    char *buf = NULL;
    size_t len = 0;
    FILE *fp = open_memstream(&buf, &len);
    struct synth_joule_truth tr;
    synth_joule(fp, &p, rng, &tr);
    fclose(fp);
    gsl_rng_free(rng);
    /* the reading sags by 1.5 K over a tenth of the cooling, recovering */
    double tau = synth_joule_tau(&p), t1 = tr.t_off + 0.5 * tau, t2 = t1 + 0.3 * tau;
    char *out = NULL;
    size_t olen = 0;
    FILE *o = open_memstream(&out, &olen);
    char *save = NULL;
    for (char *line = strtok_r(buf, "\n", &save); line; line = strtok_r(NULL, "\n", &save)) {
        double t, I, V, T;
        if (line[0] != '#' && sscanf(line, "%lf,%lf,%lf,%lf", &t, &I, &V, &T) == 4) {
            double x = t - t1, sag = 0;
            if (t >= t1)
                sag = t < t2 ? 1.5 * (1 - exp(-x / (0.05 * tau)))
                             : 1.5 * (1 - exp(-(t2 - t1) / (0.05 * tau))) *
                                   exp(-(t - t2) / (0.05 * tau));
            fprintf(o, "%.3f,%.6g,%.6g,%.4f\n", t, I, V, T - sag);
        } else {
            fprintf(o, "%s\n", line);
        }
    }
    fclose(o);
    free(buf);
    mf_dataset *ds = NULL;
    mf_error err = {0};
    assert_int_equal(mf_dataset_read_mem("sag.csv", out, olen, 0, &ds, &err), MF_OK);
    free(out);
    mf_diag_joule *j = NULL;
    mf_diag_model m;
    assert_int_equal(mf_diag_joule_alloc(ds, NULL, 0, &j, &m, &err), MF_OK);
    assert_true(m.has_drive_off && fabs(m.t_drive_off - tr.t_off) < 2 * p.dt);
    mf_diag_result *r = NULL;
    assert_int_equal(mf_diagnose(&m, &no_limits, &r, &err), MF_OK);
    print_message("cooling sag: %s, %s (%s)\n", r->verdict,
                  r->empirical.ok ? r->empirical.form : "-",
                  r->empirical.ok ? r->empirical.description : "-");
    assert_string_equal(r->verdict, "unexplained");
    assert_true(r->empirical.ok);
    if (strcmp(r->empirical.form, "input_dropout") == 0)
        assert_non_null(strstr(r->empirical.description, "drive already off"));
    else
        assert_null(strstr(r->empirical.description, "drive's effect"));
    mf_diag_result_free(r);
    mf_diag_joule_free(j);
    mf_dataset_free(ds);
}

/* A lumped Joule recording of a CPLA-like sample (the paper's geometry,
 * c 1500 J/(kg K), h 30 W/(m² K), a linear R(T)) with, where asked, what
 * the registry's forms only approximate: 1 grey-body radiation at an
 * emissivity (Stefan-Boltzmann over the sample's surface), 2 a latent heat
 * of an asymmetric melt (a peak that ends sharply); the ODE by RK4 in 20
 * substeps a sample, white noise of 0.05 K.  truth[0] the emissivity or
 * the latent heat over C (K). */
static mf_dataset *joule_phys(gsl_rng *g, int effect, double *truth)
{
    double L = 0.021, W = 0.0115, th = 0.0029, rho = 1210, c = 1500, h = 30;
    double m = L * W * th * rho, A = 2 * (L * W + L * th + W * th), C = m * c, H = h * A;
    double Ta = 24.5, R25 = 40, alpha = 0.002, eps = gsl_ran_flat(g, 0.6, 0.95);
    double dTss = gsl_ran_flat(g, 70, 110), I = sqrt(H * dTss / R25);
    double Tm = Ta + gsl_ran_flat(g, 0.45, 0.65) * dTss, Lat = C * gsl_ran_flat(g, 3, 6);
    double tau = C / H, dt = tau / 40, t_on = 30 * dt, t_off = t_on + 3 * tau, t_end = t_off + 3 * tau;
    if (truth)
        truth[0] = effect == 1 ? eps : Lat / C;
    char *buf = NULL;
    size_t len = 0;
    FILE *fp = open_memstream(&buf, &len);
    fprintf(fp, "# test = joule\n# length_mm = %g\n# width_mm = %g\n# thickness_mm = %g\n"
                "# density_kg_m3 = %g\n# ambient_C = %g\n# drive = current\n"
                "time_s,current_A,voltage_V,temperature_C\n", L * 1e3, W * 1e3, th * 1e3, rho, Ta);
    double T = Ta;
    for (double t = 0; t <= t_end + 1e-9; t += dt) {
        double Ii = t >= t_on && t < t_off ? I : 0, R = R25 * (1 + alpha * (T - 25));
        fprintf(fp, "%.3f,%.6g,%.6g,%.4f\n", t, Ii, Ii * R, T + gsl_ran_gaussian(g, 0.05));
        for (int k = 0; k < 20; k++) {
            double hh = dt / 20, kk[4], Tk = T;
            for (int st = 0; st < 4; st++) {
                double Tx = st == 0 ? T : T + (st == 3 ? 1 : 0.5) * hh * kk[st - 1];
                double P = Ii * Ii * R25 * (1 + alpha * (Tx - 25)), loss = H * (Tx - Ta);
                if (effect == 1)
                    loss += eps * 5.670374419e-8 * A *
                            (pow(Tx + 273.15, 4) - pow(Ta + 273.15, 4));
                double Ce = C;
                if (effect == 2) {
                    /* an asymmetric melt: rising over 6 K, ending within 1 K */
                    double x = Tx - Tm;
                    double f = x < 0 ? exp(-0.5 * x * x / 9) : exp(-0.5 * x * x / 0.5);
                    Ce += Lat * f / (sqrt(2 * M_PI) * 0.5 * (3 + sqrt(0.5)));
                }
                kk[st] = (P - loss) / Ce;
            }
            T = Tk + hh / 6 * (kk[0] + 2 * kk[1] + 2 * kk[2] + kk[3]);
        }
    }
    fclose(fp);
    mf_dataset *ds = NULL;
    mf_error err = {0};
    assert_int_equal(mf_dataset_read_mem("phys.csv", buf, len, 0, &ds, &err), MF_OK);
    free(buf);
    return ds;
}

/* Radiation and a latent heat are in the Joule registry: generated
 * recordings with grey-body radiation (emissivity 0.6-0.95) or an
 * asymmetric melt inside the heating's range are named `radiation` and
 * `latent_heat`, the emissivity within a quarter of the generator's, the
 * latent heat within a third; a clean recording of the same generator
 * `none`.  Randomised emissivity, drive, melt and seed. */
static void test_joule_phys(void **s)
{
    (void)s;
    gsl_rng *g = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(g, 1879);
    static const char *const want[3] = {"none", "radiation", "latent_heat"};
    for (int trial = 0; trial < 6; trial++) {
        int e = trial % 3;
        double truth[1];
        mf_dataset *ds = joule_phys(g, e, truth);
        mf_diag_joule *j = NULL;
        mf_diag_model m;
        mf_error err = {0};
        assert_int_equal(mf_diag_joule_alloc(ds, NULL, 0, &j, &m, &err), MF_OK);
        mf_diag_result *r = NULL;
        assert_int_equal(mf_diagnose(&m, &no_limits, &r, &err), MF_OK);
        double v = NAN;
        if (e && r->best >= 0 && strcmp(r->verdict, want[e]) == 0)
            v = r->cand[r->best].p[m.nbase];
        print_message("recording %d: %s -> %s (%.3g, generated %.3g)\n", trial, want[e],
                      r->verdict, v, e ? truth[0] : 0.0);
        if (getenv("MATFIT_DEBUG"))
            mf_report_diagnose(stdout, &m, r);
        assert_string_equal(r->verdict, want[e]);
        if (e)
            assert_true(fabs(v - truth[0]) < (e == 1 ? 0.25 : 0.34) * truth[0]);
        mf_diag_result_free(r);
        mf_diag_joule_free(j);
        mf_dataset_free(ds);
    }
    gsl_rng_free(g);
}

/* A shrinkage and an indentation have a sign: a TMA run that expands by a
 * step above Tg (a shrinkage's mirror image) is never named a shrinkage
 * with a positive "shrinkage", nor an indentation with a positive one;
 * a true shrinkage is named with its negative sign.  Randomised strength
 * and seed. */
static void test_tma_signs(void **s)
{
    (void)s;
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 831);
    for (int trial = 0; trial < 8; trial++) {
        struct synth_tma p;
        synth_tma_default(&p);
        double strength = gsl_ran_flat(rng, 1e-3, 3e-3);
        int mirror = trial % 2 == 0;
        char *buf;
        size_t len;
        FILE *fp = open_memstream(&buf, &len);
        synth_tma_effect(fp, &p, 1, mirror ? -strength : strength, rng);
        fclose(fp);
        mf_dataset *ds = NULL;
        mf_error err = {0};
        assert_int_equal(mf_dataset_read_mem("tma.csv", buf, len, 0, &ds, &err), MF_OK);
        free(buf);
        mf_diag_tma *tm = NULL;
        mf_diag_model m;
        assert_int_equal(mf_diag_tma_alloc(ds, &tm, &m, &err), MF_OK);
        mf_diag_result *r = NULL;
        assert_int_equal(mf_diagnose(&m, &no_limits, &r, &err), MF_OK);
        for (size_t k = 0; k < r->ncand; k++) {
            const mf_diag_candidate *c = &r->cand[k];
            /* whatever was tried: a shrinkage, an indentation and a
             * densification never positive (a seating has no such sign) */
            for (size_t q = 0; q < m.nmech; q++)
                if ((c->mask & (1u << q)) && strcmp(m.mech[q].id, "probe_seating") != 0) {
                    size_t off = m.nbase;
                    for (size_t z = 0; z < q; z++)
                        if (c->mask & (1u << z))
                            off += m.mech[z].nextra;
                    assert_true(c->p[off] <= 0);
                }
        }
        if (mirror)
            assert_string_not_equal(r->verdict, "residual_stress_shrinkage");
        else
            assert_string_equal(r->verdict, "residual_stress_shrinkage");
        mf_diag_result_free(r);
        mf_diag_tma_free(tm);
        mf_dataset_free(ds);
    }
    gsl_rng_free(rng);
}

/* The detection limits against the observed detection rate: a clean
 * recording's limits for the sensor lag and the heat-capacity step, then
 * recordings of the generator (two-pole probe, erf-shaped step: not the
 * registry's forms) at 0.5x to 2x each limit, diagnosed in full; the
 * strength detected half the time, interpolated in log strength, within a
 * factor of 1.5 of the limit.  Randomised bases, seeded. */
static void test_limits(void **s)
{
    (void)s;
    gsl_rng *g = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(g, 4242);
    static const double mult[] = {0.5, 0.7, 1.0, 1.4, 2.0};
    enum { NM = 5, REP = 8 };
    for (int trial = 0; trial < 2; trial++) {
        struct synth_concealed c;
        memset(&c, 0, sizeof c);
        synth_joule_default(&c.base);
        struct synth_joule *b = &c.base;
        b->h = gsl_ran_flat(g, 25, 50);
        b->noise_T = gsl_ran_flat(g, 0.04, 0.1);
        double dTss = gsl_ran_flat(g, 50, 80);
        b->current = synth_joule_current_for(b, dTss);
        b->tg = b->ambient + 0.7 * dTss;
        double tau = synth_joule_tau(b);
        b->dt = tau / 40;
        b->t_on = 30 * b->dt;
        b->t_end = b->t_on + 6 * tau;
        c.effect = SYN_CLEAN;
        mf_dataset *ds0 = recording(&c, 100 + trial);
        mf_diag_joule *j = NULL;
        mf_diag_model m;
        mf_error err = {0};
        assert_int_equal(mf_diag_joule_alloc(ds0, NULL, 0, &j, &m, &err), MF_OK);
        mf_diag_result *r = NULL;
        assert_int_equal(mf_diagnose(&m, NULL, &r, &err), MF_OK);
        assert_string_equal(r->verdict, "none");
        assert_int_equal(r->nlimits, m.nmech); /* one per mechanism */
        for (int which = 0; which < 2; which++) {
            const char *id = which == 0 ? "sensor_lag" : "heat_capacity_step";
            const mf_diag_limit *lim = NULL;
            for (size_t k = 0; k < r->nlimits; k++)
                if (strcmp(r->limit[k].mech->id, id) == 0)
                    lim = &r->limit[k];
            assert_non_null(lim);
            assert_true(isfinite(lim->value) && lim->value > 0);
            double frac[NM];
            for (int q = 0; q < NM; q++) {
                double v = lim->value * mult[q];
                struct synth_concealed e = c;
                if (which == 0) {
                    /* the two-pole probe, its lags summing to v */
                    e.effect = SYN_LAG;
                    e.strength = (v / 1.4 / tau - 0.05) / 0.25;
                } else {
                    e.effect = SYN_CSTEP;
                    e.cstep_dC = v;
                    e.cstep_T = b->ambient + 0.5 * (b->tg - b->ambient);
                }
                int yes = 0;
                for (int k = 0; k < REP; k++) {
                    mf_dataset *ds = recording(&e, 1000 * (unsigned long)trial + 50 * q + k);
                    yes += seen(ds, id);
                    mf_dataset_free(ds);
                }
                frac[q] = (double)yes / REP;
            }
            /* the observed 50 % point: the first crossing, in log strength */
            double obs = half_crossing(mult, frac, NM);
            print_message("%s: limit %.4g %s; observed detection at 0.5..2x: %.2f %.2f %.2f "
                          "%.2f %.2f; 50 %% at %.2fx\n",
                          id, lim->value, lim->unit, frac[0], frac[1], frac[2], frac[3],
                          frac[4], obs);
            /* within a factor of 1.5: the crossing lies in [1/1.5, 1.5] */
            assert_true(isfinite(obs));
            assert_true(obs >= 1 / 1.5 && obs <= 1.5);
        }
        mf_diag_result_free(r);
        mf_diag_joule_free(j);
        mf_dataset_free(ds0);
    }
    gsl_rng_free(g);
}

int main(void)
{
    gsl_set_error_handler_off();
    if (getenv("MATFIT_TEST"))
        cmocka_set_test_filter(getenv("MATFIT_TEST")); /* one test, by name */
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_noise_floor),
        cmocka_unit_test(test_concealed),
        cmocka_unit_test(test_concealed_tma),
        cmocka_unit_test(test_tma_signs),
        cmocka_unit_test(test_tma_more),
        cmocka_unit_test(test_pickup),
        cmocka_unit_test(test_cooling_sag),
        cmocka_unit_test(test_joule_phys),
        cmocka_unit_test(test_resistance),
        cmocka_unit_test(test_dsc),
        cmocka_unit_test(test_dsc_fit_overlaps),
        cmocka_unit_test(test_dsc_rates),
        cmocka_unit_test(test_uniaxial),
        cmocka_unit_test(test_tensile),
        cmocka_unit_test(test_limits_dsc),
        cmocka_unit_test(test_limits_agree),
        cmocka_unit_test(test_limits),
    };
    return cmocka_run_group_tests_name("diagnose", tests, NULL, NULL);
}
