/* DSC and TMA recover the generator's truth over randomised cases: Tg
 * onset and midpoint within 0.5 °C, Δcp within 10 %, peaks within 0.5 °C,
 * enthalpies within 5 %, CTEs within 2 %, break within 1 °C, and no event
 * at all on noise-only and baseline-only recordings. */
#define _GNU_SOURCE
#include "harness.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_randist.h>

#include "matfit/dsc.h"
#include "matfit/import.h"
#include "matfit/tma.h"
#include "synth.h"

static mf_dataset *read_synth(char *buf, size_t len)
{
    mf_error e = {0};
    mf_dataset *ds = NULL;
    if (getenv("MF_DUMP")) { /* for debugging: every synthetic file */
        FILE *d = fopen(getenv("MF_DUMP"), "a");
        fwrite(buf, 1, len, d);
        fputs("\n#----\n", d);
        fclose(d);
    }
    if (mf_dataset_read_mem("synth.csv", buf, len, 0, &ds, &e) != MF_OK) {
        print_error("%s\n", e.msg);
        fail();
    }
    free(buf);
    return ds;
}

static mf_dsc_result *run_dsc(const struct synth_dsc *p, gsl_rng *rng,
                              struct synth_dsc_truth *t)
{
    char *buf;
    size_t len;
    FILE *fp = open_memstream(&buf, &len);
    synth_dsc(fp, p, rng, t);
    fclose(fp);
    mf_dataset *ds = read_synth(buf, len);
    mf_dsc_result *r = NULL;
    mf_error e = {0};
    if (mf_dsc_fit(ds, NULL, &r, &e) != MF_OK) {
        print_error("%s\n", e.msg);
        fail();
    }
    mf_dataset_free(ds);
    return r;
}

static void random_instrument(struct synth_dsc *p, gsl_rng *rng)
{
    p->mass_mg = gsl_ran_flat(rng, 3, 15);
    p->rate = gsl_ran_flat(rng, 5, 20);
    p->dT = gsl_ran_flat(rng, 0.02, 0.15);
    p->drift0 = gsl_ran_flat(rng, -0.5, 0.5);
    p->drift1 = gsl_ran_flat(rng, -1.5e-3, 1.5e-3);
    p->drift2 = gsl_ran_flat(rng, -6e-6, 6e-6);
    p->noise = gsl_ran_flat(rng, 0.001, 0.008);
    p->exo_up = gsl_rng_uniform(rng) < 0.5;
}

static const mf_dsc_event *match(const mf_dsc_result *r, double peak, int exo)
{
    const mf_dsc_event *best = NULL;
    for (size_t k = 0; k < r->nevents; k++)
        if (r->events[k].exo == exo &&
            (!best || fabs(r->events[k].peak - peak) < fabs(best->peak - peak)))
            best = &r->events[k];
    return best;
}

/* ncase random scans (seeded), sampled every dT in [dT_lo, dT_hi] degC
 * (NAN: the instrument's own range), each event and the glass step
 * recovered against the generator's truth. */
static void dsc_truth_cases(unsigned long seed, int ncase, double dT_lo, double dT_hi)
{
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, seed);
    for (int k = 0; k < ncase; k++) {
        struct synth_dsc p;
        synth_dsc_default(&p);
        random_instrument(&p, rng);
        if (isfinite(dT_lo)) /* log-uniform: every density from 1e3 to 1e5 rows */
            p.dT = exp(gsl_ran_flat(rng, log(dT_lo), log(dT_hi)));
        p.tg_mid = gsl_ran_flat(rng, 40, 90);
        p.tg_sigma = gsl_ran_flat(rng, 0.6, 2.5);
        p.dcp_tg = gsl_ran_flat(rng, 0.2, 0.6);
        p.cp0 = gsl_ran_flat(rng, 1.0, 1.6);
        p.cp_slope = gsl_ran_flat(rng, 0.001, 0.005);
        p.cp_slope2 = gsl_ran_flat(rng, 0.0, 0.004);
        double c = p.tg_mid + 4 * p.tg_sigma + gsl_ran_flat(rng, 20, 35);
        p.npeaks = 0;
        int with_cc = gsl_rng_uniform(rng) < 0.7;
        if (with_cc) {
            double sl = gsl_ran_flat(rng, 1.5, 4), sr = gsl_ran_flat(rng, 1.5, 4);
            p.peaks[p.npeaks++] = (struct synth_dsc_peak){
                c, sl, sr, gsl_ran_flat(rng, 5, 30), 1, 0};
            c += 2.5 * sr + gsl_ran_flat(rng, 18, 30);
        }
        int nm = 1 + (int)gsl_rng_uniform_int(rng, 2);
        for (int j = 0; j < nm; j++) {
            double sl = gsl_ran_flat(rng, 1.5, 3.5), sr = gsl_ran_flat(rng, 1.2, 2.5);
            p.peaks[p.npeaks++] = (struct synth_dsc_peak){
                c, sl, sr, gsl_ran_flat(rng, 4, 35), 0,
                gsl_ran_flat(rng, -0.04, 0.04)};
            c += 2.5 * sr + gsl_ran_flat(rng, 18, 30);
        }
        p.T0 = p.tg_mid - 4 * p.tg_sigma - 22;
        p.T1 = c;
        struct synth_dsc_truth t;
        mf_dsc_result *r = run_dsc(&p, rng, &t);
        if (!r->tg.found)
            print_error("case %d: no Tg (truth %.2f)\n", k, t.midpoint);
        assert_true(r->tg.found);
        assert_close_abs(r->tg.onset, t.onset, 0.5);
        assert_close_abs(r->tg.midpoint, t.midpoint, 0.5);
        assert_close_abs(r->tg.end, t.end, 0.5);
        assert_close_rel(r->tg.delta_cp, t.delta_cp, 0.10);
        if (r->nevents != t.npeaks)
            print_error("case %d: %zu events for %zu peaks\n", k, r->nevents,
                        t.npeaks);
        assert_int_equal(r->nevents, t.npeaks);
        for (size_t j = 0; j < t.npeaks; j++) {
            const mf_dsc_event *e = match(r, t.p_peak[j], t.p_exo[j]);
            assert_non_null(e);
            assert_close_abs(e->peak, t.p_peak[j], 0.5);
            assert_close_abs(e->onset, t.p_onset[j], 0.5);
            if (fabs(e->end - t.p_end[j]) > 0.5 || fabs(e->onset - t.p_onset[j]) > 0.5)
                print_error("case %d peak %zu: c %.2f sl %.2f sr %.2f dH %.1f "
                            "exo %d dT %.3f noise %.4f rate %.1f [%.1f, %.1f] sig %d\n",
                            k, j, p.peaks[j].center, p.peaks[j].sl,
                            p.peaks[j].sr, p.peaks[j].enthalpy, p.peaks[j].exo,
                            p.dT, p.noise, p.rate, e->from, e->to, e->sigmoidal);
            assert_close_abs(e->end, t.p_end[j], 0.5);
            assert_close_rel(e->enthalpy, t.p_enthalpy[j], 0.05);
            /* the baseline kept for figures is the one integrated: the
             * area between it and the signal over the limits is ΔH·β */
            double area = 0;
            size_t inside = 0;
            for (size_t i = 1; i < r->n; i++) {
                if (r->T[i - 1] < e->from || r->T[i] > e->to)
                    continue;
                assert_true(isfinite(r->baseline[i]) && isfinite(r->baseline[i - 1]));
                area += 0.5 * ((r->y[i] - r->baseline[i]) + (r->y[i - 1] - r->baseline[i - 1])) *
                        (r->T[i] - r->T[i - 1]);
                inside++;
            }
            assert_true(inside > 10);
            assert_close_rel(fabs(area) / r->rate_K_s, e->enthalpy, 1e-9);
        }
        for (size_t i = 0; i < r->n; i++) {
            int in_event = 0;
            for (size_t j = 0; j < r->nevents; j++)
                in_event |= r->T[i] >= r->events[j].from && r->T[i] <= r->events[j].to;
            if (!in_event)
                assert_true(isnan(r->baseline[i]));
        }
        mf_dsc_result_free(r);
    }
    gsl_rng_free(rng);
}

static void test_dsc_truth(void **s)
{
    (void)s;
    dsc_truth_cases(1944, 40, NAN, NAN);
}

/* Densely sampled scans (0.001-0.02 degC a row, ~5,000-100,000 rows):
 * the glass step is still found and analysed (at 10,000 rows the start-up
 * hook once merged with it, and "no glass transition" came out), the
 * smoothing thinned above 64 rows a side still gives every event. */
static void test_dsc_dense(void **s)
{
    (void)s;
    dsc_truth_cases(2026, 8, 0.001, 0.02);
    /* the default instrument (its baseline wiggle) at 10,000 rows, the
     * scan that lost its glass transition, and at random densities */
    for (int k = 0; k < 5; k++) {
        gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
        gsl_rng_set(rng, k ? 77 + (unsigned long)k : 20261222);
        struct synth_dsc p;
        synth_dsc_default(&p);
        double rows = k ? exp(gsl_ran_flat(rng, log(3000), log(1e5))) : 1e4;
        p.dT = (p.T1 - p.T0) / rows;
        struct synth_dsc_truth t;
        mf_dsc_result *r = run_dsc(&p, rng, &t);
        if (!r->tg.found)
            print_error("%.0f rows: no Tg (truth %.2f)\n", rows, t.midpoint);
        assert_true(r->tg.found);
        assert_close_abs(r->tg.midpoint, t.midpoint, 0.5);
        assert_close_rel(r->tg.delta_cp, t.delta_cp, 0.10);
        mf_dsc_result_free(r);
        gsl_rng_free(rng);
    }
}

/* Two melting peaks that overlap are separated into two events. */
static void test_dsc_overlap(void **s)
{
    (void)s;
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 77);
    for (int k = 0; k < 12; k++) {
        struct synth_dsc p;
        synth_dsc_default(&p);
        random_instrument(&p, rng);
        p.noise = gsl_ran_flat(rng, 0.001, 0.004);
        double c1 = gsl_ran_flat(rng, 120, 140), sep = gsl_ran_flat(rng, 6, 9);
        p.npeaks = 2;
        p.peaks[0] = (struct synth_dsc_peak){c1, gsl_ran_flat(rng, 1.2, 2),
                                             gsl_ran_flat(rng, 1.0, 1.6),
                                             gsl_ran_flat(rng, 8, 20), 0, 0};
        p.peaks[1] = (struct synth_dsc_peak){c1 + sep, gsl_ran_flat(rng, 1.2, 2),
                                             gsl_ran_flat(rng, 1.0, 1.6),
                                             gsl_ran_flat(rng, 8, 20), 0, 0};
        p.T1 = c1 + sep + 25;
        struct synth_dsc_truth t;
        mf_dsc_result *r = run_dsc(&p, rng, &t);
        assert_int_equal(r->nevents, 2);
        for (size_t j = 0; j < 2; j++) {
            const mf_dsc_event *e = match(r, t.p_peak[j], 0);
            assert_true(e->component > 0);
            assert_close_abs(e->peak, t.p_peak[j], 0.5);
            assert_close_rel(e->enthalpy, t.p_enthalpy[j], 0.05);
        }
        mf_dsc_result_free(r);
    }
    gsl_rng_free(rng);
}

/* Noise alone, and a drifting, curved, wiggling baseline alone, give no
 * event and no glass transition. */
static void test_dsc_no_spurious(void **s)
{
    (void)s;
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 404);
    for (int k = 0; k < 40; k++) {
        struct synth_dsc p;
        synth_dsc_default(&p);
        random_instrument(&p, rng);
        p.no_tg = 1;
        p.npeaks = 0;
        if (k % 2 == 0) { /* noise only: flat instrument */
            p.drift1 = p.drift2 = 0;
            p.cp_slope = 0;
        } else {          /* baseline only, with instrument wiggles */
            p.wiggle_amp = gsl_ran_flat(rng, 0, 2.0) * p.noise;
            p.wiggle_period = gsl_ran_flat(rng, 2, 12);
        }
        mf_dsc_result *r = run_dsc(&p, rng, NULL);
        if (r->nevents || r->tg.found)
            print_error("case %d: %zu events, tg %d\n", k, r->nevents,
                        r->tg.found);
        assert_int_equal(r->nevents, 0);
        assert_false(r->tg.found);
        mf_dsc_result_free(r);
    }
    gsl_rng_free(rng);
}

/* Warnings that what the data say does not fit the assumptions: a
 * crystallinity outside [0, 1] (a ΔH100 too small for the sample), PLA's
 * ΔH100 defaulted for a material that is not PLA; silent on the reference
 * CPLA scan with its own ΔH100 and on PLA.  And an enthalpy's uncertainty
 * is never zero: it includes the integration limits' spread. */
static void test_dsc_warnings(void **s)
{
    (void)s;
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 113573);
    for (int k = 0; k < 12; k++) {
        struct synth_dsc p;
        synth_dsc_default(&p);
        random_instrument(&p, rng);
        char *buf;
        size_t len;
        FILE *fp = open_memstream(&buf, &len);
        const char *mat = k % 3 == 0 ? "CPLA" : k % 3 == 1 ? "PETG" : NULL;
        if (mat)
            fprintf(fp, "# material = %s\n", mat);
        synth_dsc(fp, &p, rng, NULL);
        fclose(fp);
        mf_dataset *ds = read_synth(buf, len);
        mf_dsc_options o;
        mf_dsc_options_default(&o);
        mf_dsc_result *r = NULL;
        mf_error e = {0};
        assert_int_equal(mf_dsc_fit(ds, &o, &r, &e), MF_OK);
        assert_true(r->nevents > 0);
        for (size_t i = 0; i < r->nevents; i++)
            assert_true(r->events[i].se_enthalpy > 0);
        if (k % 3 == 1)
            assert_non_null(strstr(mf_warnings_str(&r->warnings), "named 'PETG', not a PLA"));
        else
            assert_string_equal(mf_warnings_str(&r->warnings), "");
        assert_false(r->xc_invalid);
        mf_dsc_result_free(r);
        /* a ΔH100 far too small: Xc beyond 1 */
        o.dh100 = 1e-3;
        o.dh100_set = 1;
        assert_int_equal(mf_dsc_fit(ds, &o, &r, &e), MF_OK);
        if (fabs(r->dhm - r->dhcc) > 1e-2) {
            assert_true(r->xc_invalid);
            assert_non_null(strstr(mf_warnings_str(&r->warnings), "outside [0, 1]"));
        }
        mf_dsc_result_free(r);
        mf_dataset_free(ds);
    }
    gsl_rng_free(rng);
}

/* An enthalpic-relaxation overshoot on the glass transition (a small
 * endotherm riding the step, as on an aged glass, 0.5–2 J/g): found as an
 * event of its own beside the Tg, never folded silently into the step. */
static void test_dsc_tg_overshoot(void **s)
{
    (void)s;
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 11357);
    for (int k = 0; k < 12; k++) {
        struct synth_dsc p;
        synth_dsc_default(&p);
        random_instrument(&p, rng);
        p.npeaks = 1;
        p.peaks[0] = (struct synth_dsc_peak){p.tg_mid + gsl_ran_flat(rng, 0.5, 1.5) * p.tg_sigma,
                                             gsl_ran_flat(rng, 0.4, 0.8) * p.tg_sigma,
                                             gsl_ran_flat(rng, 0.3, 0.6) * p.tg_sigma,
                                             gsl_ran_flat(rng, 0.5, 2.0), 0, 0};
        mf_dsc_result *r = run_dsc(&p, rng, NULL);
        int near = 0;
        for (size_t i = 0; i < r->nevents; i++)
            near |= !r->events[i].exo && fabs(r->events[i].peak - p.peaks[0].center) < 3 * p.tg_sigma;
        if (!near)
            print_error("case %d: the overshoot at %.1f degC was not found\n", k,
                        p.peaks[0].center);
        assert_true(near);
        mf_dsc_result_free(r);
    }
    gsl_rng_free(rng);
}

/* Two glass transitions that overlap (a blend): the one-step model of ISO
 * 11357-2 cannot follow them and says so (lack of fit, located). */
static void test_dsc_two_steps(void **s)
{
    (void)s;
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 2002);
    int said = 0, ran = 0;
    for (int k = 0; k < 12; k++) {
        struct synth_dsc p;
        synth_dsc_default(&p);
        random_instrument(&p, rng);
        p.noise *= 0.3;
        p.npeaks = 1;
        double sep = gsl_ran_flat(rng, 2.5, 4) * p.tg_sigma;
        p.peaks[0] = (struct synth_dsc_peak){p.tg_mid + sep, p.tg_sigma, p.tg_sigma, 1e-4, 0,
                                             gsl_ran_flat(rng, 0.6, 1.0) * p.dcp_tg};
        mf_dsc_result *r = run_dsc(&p, rng, NULL);
        if (r->tg.found) {
            ran++;
            said += strstr(mf_warnings_str(&r->warnings), "lack of fit at the glass transition") != NULL;
        }
        mf_dsc_result_free(r);
    }
    fprintf(stderr, "two steps: lack of fit said in %d of %d\n", said, ran);
    assert_true(said > 0);
    gsl_rng_free(rng);
}

/* The paper's scan: Tg near 55 °C, two melting peaks at 124.4 and 154 °C,
 * cold crystallisation near 100 °C; crystallinity from its enthalpies. */
static void test_dsc_reference_shape(void **s)
{
    (void)s;
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 1);
    struct synth_dsc p;
    synth_dsc_default(&p);
    struct synth_dsc_truth t;
    mf_dsc_result *r = run_dsc(&p, rng, &t);
    assert_int_equal(r->nevents, 3);
    assert_close_abs(match(r, 124.4, 0)->peak, 124.4, 0.3);
    assert_close_abs(match(r, 154, 0)->peak, 154, 0.3);
    assert_close_abs(match(r, 100, 1)->peak, 100, 0.3);
    assert_close_rel(r->xc, (r->dhm - r->dhcc) / 93.0, 1e-12);
    assert_close_abs(r->xc, (6.0 + 24.0 - 18.0) / 93.0, 0.02);
    assert_true(r->has_cp);
    /* cp below Tg at 40 °C: cp0 + slope·15, in J/(kg·K), as the raw heat
     * flow carries it: with the instrument's drift (no empty-pan run) */
    const double *q = r->cp_par;
    double cp40 = (q[0] + q[1] * (40 - q[3])) * (1 - 1 / (1 + exp(-(40 - q[3]) / q[4]))) +
                  (q[0] + q[2] + q[5] * (40 - q[3])) / (1 + exp(-(40 - q[3]) / q[4]));
    double drift40 = p.drift0 + p.drift1 * 5 + p.drift2 * 25; /* mW */
    double cp_raw = 1.25 + 0.0035 * 15 - drift40 / p.mass_mg / (p.rate / 60);
    assert_close_rel(cp40, 1000 * cp_raw, 0.01);
    mf_dsc_result_free(r);
    gsl_rng_free(rng);
}


/* A heat-cool recording whose cooling crystallises with recalescence: the
 * sample's temperature T = Tprog + R·q_c(t) rises while the exotherm's
 * heat flow climbs faster than the cooling removes it (R chosen so the
 * rise is 1.2-2.5 times the rate), randomised rate, sampling, peak, width,
 * enthalpy and mass.  --segment cooling reads it in time order: one
 * exotherm at the programmed peak within 0.5 K, its enthalpy within 5 %,
 * Xc on cooling, the reversal said; without a time column it is refused
 * (nothing to read the order by). */
static void test_dsc_recalescence(void **s)
{
    (void)s;
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 2920);
    for (int trial = 0; trial < 16; trial++) {
        double rate = 1 + 9 * gsl_rng_uniform(rng), dt = 0.5 + 1.5 * gsl_rng_uniform(rng);
        double Tc = 30 + 90 * gsl_rng_uniform(rng), w = 0.6 + 2 * gsl_rng_uniform(rng);
        double H = 10 + 70 * gsl_rng_uniform(rng), mass = 2 + 8 * gsl_rng_uniform(rng);
        double Thi = Tc + 40, Tlo = Tc - 40, b = rate / 60; /* K/s */
        /* the exotherm in mW: H J/g over a Gaussian in program temperature */
        double amp = H * mass * b / (w * sqrt(M_PI)); /* mW at the peak */
        double slope = amp * sqrt(2 / M_E) / w * b;   /* its largest mW/s */
        double R = (1.2 + 1.3 * gsl_rng_uniform(rng)) * b / slope; /* K/mW */
        for (int with_time = 1; with_time >= 0; with_time--) {
            char *buf;
            size_t len;
            FILE *fp = open_memstream(&buf, &len);
            fprintf(fp, "# test = dsc\n# mass_mg = %.6f\n# rate_C_per_min = %.6f\n%s"
                        "temperature_C,heat_flow_mW\n", mass, rate, with_time ? "time_s," : "");
            double t = 0;
            for (double T = Tlo; T < Thi; T += b * dt, t += dt)
                fprintf(fp, with_time ? "%.3f,%.5f,%.6f\n" : "%.5f,%.6f\n",
                        with_time ? t : T, with_time ? T : -0.2, -0.2);
            for (double T = Thi; T > Tlo; T -= b * dt, t += dt) {
                double qc = amp * exp(-((T - Tc) / w) * ((T - Tc) / w));
                double Ts = T + R * qc + 0.0005 * (gsl_rng_uniform(rng) - 0.5);
                if (with_time)
                    fprintf(fp, "%.3f,%.5f,%.6f\n", t, Ts, 0.3 + qc);
                else
                    fprintf(fp, "%.5f,%.6f\n", Ts, 0.3 + qc);
            }
            fclose(fp);
            mf_read_opts o = {0};
            o.segment = "cooling";
            mf_dataset *ds = NULL;
            mf_error e = {0};
            assert_int_equal(mf_dataset_open_mem("cool.csv", buf, len, &o, 0, &ds, &e), MF_OK);
            free(buf);
            mf_dsc_result *r = NULL;
            int rc = mf_dsc_fit(ds, NULL, &r, &e);
            if (!with_time) {
                /* no time: the reversal cannot be read past */
                assert_int_equal(rc, MF_EINPUT);
                assert_non_null(strstr(e.msg, "reverse"));
                mf_dataset_free(ds);
                continue;
            }
            if (rc != MF_OK)
                print_error("trial %d (rate %g, Tc %g, w %g): %s\n", trial, rate, Tc, w, e.msg);
            assert_int_equal(rc, MF_OK);
            if (!r->cooling)
                print_error("trial %d: %zu rows, time %g .. %g\n", trial, mf_dataset_rows(ds),
                            mf_dataset_column(ds, "time_s", NULL)[0],
                            mf_dataset_column(ds, "time_s", NULL)[mf_dataset_rows(ds) - 1]);
            assert_true(r->cooling);
            if (r->nevents != 1)
                print_error("trial %d (rate %g, dt %g, Tc %g, w %g, H %g): %zu events, noise %g\n",
                            trial, rate, dt, Tc, w, H, r->nevents, r->noise);
            assert_int_equal(r->nevents, 1);
            assert_true(r->events[0].exo);
            assert_close_abs(r->events[0].peak, Tc, 0.5);
            assert_close_rel(r->events[0].enthalpy, H, 0.05);
            assert_close_rel(r->xc, H / 93, 0.05);
            int said = 0;
            for (size_t k = 0; k < r->warnings.n; k++)
                said |= strstr(r->warnings.w[k].message, "recalescence") != NULL;
            assert_true(said);
            mf_dsc_result_free(r);
            mf_dataset_free(ds);
        }
    }
    gsl_rng_free(rng);
}

/* Exo up and exo down give the same analysis of the same sample. */
static void test_dsc_sign_convention(void **s)
{
    (void)s;
    struct synth_dsc p;
    synth_dsc_default(&p);
    mf_dsc_result *r[2];
    for (int k = 0; k < 2; k++) {
        gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
        gsl_rng_set(rng, 9);
        p.exo_up = k;
        r[k] = run_dsc(&p, rng, NULL);
        gsl_rng_free(rng);
    }
    assert_int_equal(r[0]->nevents, r[1]->nevents);
    assert_close_abs(r[0]->tg.midpoint, r[1]->tg.midpoint, 1e-9);
    for (size_t j = 0; j < r[0]->nevents; j++) {
        assert_int_equal(r[0]->events[j].exo, r[1]->events[j].exo);
        assert_close_rel(r[0]->events[j].enthalpy, r[1]->events[j].enthalpy, 1e-9);
    }
    mf_dsc_result_free(r[0]);
    mf_dsc_result_free(r[1]);
}

static void test_tma_truth(void **s)
{
    (void)s;
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 831);
    for (int k = 0; k < 60; k++) {
        struct synth_tma p;
        synth_tma_default(&p);
        /* realistic TMA precision: mm-size specimens, sub-0.05 µm noise,
         * so that 2 % is within what the data can tell */
        p.L0_mm = gsl_ran_flat(rng, 1.0, 5);
        p.cte_below = gsl_ran_flat(rng, 40e-6, 200e-6);
        p.cte_above = p.cte_below * gsl_ran_flat(rng, 1.5, 4);
        p.Tg = gsl_ran_flat(rng, 40, 90);
        p.width = gsl_ran_flat(rng, 0.2, 4);
        p.noise_um = gsl_ran_flat(rng, 0.005, 0.05);
        p.T0 = p.Tg - gsl_ran_flat(rng, 20, 35);
        p.T1 = p.Tg + gsl_ran_flat(rng, 18, 30);
        /* every fifth case a long recording (> MF_TMA_SEARCH_ROWS rows): the
         * multistart search on a strided subset, the fit on all rows */
        p.dT = k % 5 == 0 ? gsl_ran_flat(rng, 0.004, 0.008) : gsl_ran_flat(rng, 0.05, 0.25);
        char *buf;
        size_t len;
        FILE *fp = open_memstream(&buf, &len);
        synth_tma(fp, &p, rng);
        fclose(fp);
        mf_dataset *ds = read_synth(buf, len);
        mf_tma_result *r = NULL;
        mf_error e = {0};
        assert_int_equal(mf_tma_fit(ds, NULL, &r, &e), MF_OK);
        if (r->status != MF_OK)
            print_error("case %d: %s; sharp %s / blended %s; w %.2f\n", k,
                        r->reason, r->sharp.lsq->reason, r->blended.lsq->reason,
                        p.width);
        assert_int_equal(r->status, MF_OK);
        assert_int_equal(r->transformation, 0); /* silent on a glass transition */
        if (r->warnings.n)
            print_error("case %d: %s\n", k, mf_warnings_str(&r->warnings));
        assert_string_equal(mf_warnings_str(&r->warnings), "");
        assert_close_rel(r->cte_below, p.cte_below, 0.02);
        assert_close_rel(r->cte_above, p.cte_above, 0.02);
        assert_close_abs(r->break_C, p.Tg, 1.0);
        /* and the reported uncertainties cover the errors */
        assert_true(fabs(r->cte_below - p.cte_below) < 4 * r->se_below);
        assert_true(fabs(r->cte_above - p.cte_above) < 4 * r->se_above);
        /* a rounded knee is recognised as one when it is wide enough */
        if (p.width > 2.5)
            assert_int_equal(r->best->smooth, 1);
        mf_tma_result_free(r);
        mf_dataset_free(ds);
    }
    gsl_rng_free(rng);
}

/* A run written here: strain = f(T) + noise (µm over L0 mm). */
static mf_dataset *tma_run(double L0, double T0, double T1, double dT, double noise_um,
                           double (*f)(double, const double *), const double *p,
                           gsl_rng *rng)
{
    char *buf;
    size_t len;
    FILE *fp = open_memstream(&buf, &len);
    fprintf(fp, "# test = tma\n# initial_height_mm = %.6g\ntemperature_C,dimension_change_um\n",
            L0);
    for (double T = T0; T <= T1; T += dT)
        fprintf(fp, "%.4f,%.6f\n", T, f(T, p) * L0 * 1e3 + gsl_ran_gaussian(rng, noise_um));
    fclose(fp);
    return read_synth(buf, len);
}

static double f_line(double T, const double *p) { return p[0] * (T - 20); }

/* expansion at p[0], a contraction of p[1] (strain) spread over [p[2], p[3]],
 * expansion at p[4] above */
static double f_phase(double T, const double *p)
{
    double e = p[0] * (fmin(T, p[2]) - 20);
    if (T > p[2])
        e -= p[1] * (fmin(T, p[3]) - p[2]) / (p[3] - p[2]);
    if (T > p[3])
        e += p[4] * (T - p[3]);
    return e;
}

/* What the data cannot support is not a result: one straight line, or pure
 * noise, has no transition (ΔBIC < 10 against the line); a contraction on
 * heating (a metal's phase change) is a transformation, located, with each
 * linear region's CTE, never "Tg by TMA". Randomised. */
static void test_tma_honesty(void **s)
{
    (void)s;
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 1356);
    for (int k = 0; k < 20; k++) {
        double L0 = gsl_ran_flat(rng, 1, 10), noise = gsl_ran_flat(rng, 0.01, 0.1);
        double p[5] = {gsl_ran_flat(rng, 10e-6, 200e-6)};
        mf_dataset *ds = tma_run(L0, 20, 120, 0.2, noise, f_line, p, rng);
        mf_tma_result *r = NULL;
        mf_error e = {0};
        int rc = mf_tma_fit(ds, NULL, &r, &e);
        if (rc)
            print_error("%s\n", e.msg);
        assert_int_equal(rc, MF_OK);
        assert_int_not_equal(r->status, MF_OK);
        assert_non_null(strstr(r->reason, "one straight line"));
        assert_close_rel(r->cte_line, p[0], 0.02);
        mf_tma_result_free(r);
        mf_dataset_free(ds);
        /* pure noise */
        p[0] = 0;
        ds = tma_run(L0, 20, 120, 0.2, noise, f_line, p, rng);
        assert_int_equal(mf_tma_fit(ds, NULL, &r, &e), MF_OK);
        if (r->status == MF_OK)
            print_error("noise %d: transformation %d, bic line %g best %g: %s\n", k,
                        r->transformation, r->bic_line, r->best->bic, r->reason);
        assert_int_not_equal(r->status, MF_OK);
        mf_tma_result_free(r);
        mf_dataset_free(ds);
        /* a phase change: expand, contract, expand */
        double Ta = gsl_ran_flat(rng, 500, 700), Tb = Ta + gsl_ran_flat(rng, 40, 120);
        double q[5] = {gsl_ran_flat(rng, 10e-6, 20e-6), gsl_ran_flat(rng, 1e-3, 4e-3), Ta, Tb,
                       gsl_ran_flat(rng, 15e-6, 30e-6)};
        ds = tma_run(10, 25, Tb + 100, 0.1, gsl_ran_flat(rng, 0.02, 0.2), f_phase, q, rng);
        assert_int_equal(mf_tma_fit(ds, NULL, &r, &e), MF_OK);
        assert_int_equal(r->transformation, 1);
        assert_close_abs(r->contraction[0], Ta, 0.05 * (Tb - Ta) + 0.04 * (Tb + 75));
        assert_close_abs(r->contraction[1], Tb, 0.05 * (Tb - Ta) + 0.04 * (Tb + 75));
        assert_int_equal(r->nregions, 3);
        assert_close_rel(r->regions[0].cte, q[0], 0.03);
        assert_true(r->regions[1].cte < 0);
        assert_close_rel(r->regions[2].cte, q[4], 0.1);
        mf_tma_result_free(r);
        mf_dataset_free(ds);
    }
    gsl_rng_free(rng);
}

/* Physics the two-line model lacks (the probe indenting the softened
 * sample above Tg, at strengths well above the noise): lack of fit said,
 * located above Tg. */
static void test_tma_lack_of_fit(void **s)
{
    (void)s;
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 2831);
    int said = 0;
    for (int k = 0; k < 10; k++) {
        struct synth_tma p;
        synth_tma_default(&p);
        p.noise_um = gsl_ran_flat(rng, 0.005, 0.02);
        char *buf;
        size_t len;
        FILE *fp = open_memstream(&buf, &len);
        synth_tma_effect(fp, &p, 2, gsl_ran_flat(rng, 2e-3, 5e-3), rng);
        fclose(fp);
        mf_dataset *ds = read_synth(buf, len);
        mf_tma_result *r = NULL;
        mf_error e = {0};
        assert_int_equal(mf_tma_fit(ds, NULL, &r, &e), MF_OK);
        if (r->status == MF_OK && !r->transformation) {
            if (!r->warnings.n)
                print_error("case %d: ratio %g runs %g, no warning\n", k, r->lof_ratio,
                            r->lof_runs_z);
            assert_non_null(strstr(mf_warnings_str(&r->warnings), "lack of fit"));
            said++;
        }
        mf_tma_result_free(r);
        mf_dataset_free(ds);
    }
    assert_true(said > 0);
    gsl_rng_free(rng);
}

/* The segmented model's gradient against central differences, sharp and
 * blended, at random parameters on both sides of the break. */
static void test_tma_gradient(void **s)
{
    (void)s;
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 831);
    for (int trial = 0; trial < 2000; trial++) {
        int smooth = trial % 2;
        double p[5] = {gsl_ran_flat(rng, -0.01, 0.01), gsl_ran_flat(rng, 0, 3e-4),
                       gsl_ran_flat(rng, 1e-4, 8e-4), gsl_ran_flat(rng, 40, 80),
                       gsl_ran_flat(rng, 0.2, 8)};
        double T = p[3] + gsl_ran_flat(rng, -40, 40), g[5];
        if (!smooth && fabs(T - p[3]) < 1e-3)
            continue; /* the kink itself */
        mf_tma_model_grad(smooth, p, T, g);
        for (int k = 0; k < 5; k++) {
            double h = 1e-6 * (fabs(p[k]) > 1e-4 ? fabs(p[k]) : 1e-4), q[5];
            memcpy(q, p, sizeof q);
            q[k] = p[k] + h;
            double up = mf_tma_model_eval(smooth, q, T);
            q[k] = p[k] - h;
            double fd = (up - mf_tma_model_eval(smooth, q, T)) / (2 * h);
            double scale = 1e-6 * (fabs(fd) + 1e-3 / (fabs(p[k]) > 1e-4 ? fabs(p[k]) : 1e-4));
            if (!(fabs(g[k] - fd) <= scale)) {
                print_error("%s d/dp%d at T - Tb = %g: %.10g vs %.10g\n",
                            smooth ? "blended" : "sharp", k, T - p[3], g[k], fd);
                fail();
            }
        }
    }
    gsl_rng_free(rng);
}

int main(void)
{
    gsl_set_error_handler_off();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_dsc_truth),
        cmocka_unit_test(test_dsc_dense),
        cmocka_unit_test(test_dsc_overlap),
        cmocka_unit_test(test_dsc_no_spurious),
        cmocka_unit_test(test_dsc_reference_shape),
        cmocka_unit_test(test_dsc_warnings),
        cmocka_unit_test(test_dsc_tg_overshoot),
        cmocka_unit_test(test_dsc_two_steps),
        cmocka_unit_test(test_dsc_sign_convention),
        cmocka_unit_test(test_dsc_recalescence),
        cmocka_unit_test(test_tma_truth),
        cmocka_unit_test(test_tma_gradient),
        cmocka_unit_test(test_tma_honesty),
        cmocka_unit_test(test_tma_lack_of_fit),
    };
    return cmocka_run_group_tests_name("thermal", tests, NULL, NULL);
}
