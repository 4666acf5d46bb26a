/* Writes the bundled reference CPLA batch, shaped after the paper
 * (../shared/reference/000_1ef57b60abdccd94.txt), and its truth.
 *
 *   build/gen_reference DIR   writes the CSV files into DIR/cpla-ref/ and
 *                             the truth into DIR/cpla-ref.truth.json
 *
 * Every file comes from datasets/gen/synth.c with a fixed seed, so the
 * batch is reproducible to the byte; tests regenerate it and compare.
 * The truth is kept outside the batch folder: nothing in a recording gives
 * it away. */
#include <errno.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <math.h>
#include <jansson.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "matfit/actuator.h"
#include "matfit/constants.h"
#include "synth.h"

static char outdir[4096];
static json_t *truth;

/* A file under DIR (rel) or under DIR/cpla-ref (open_out). */
static FILE *open_rel(const char *rel)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/%s", outdir, rel);
    FILE *fp = fopen(path, "w");
    if (!fp) {
        fprintf(stderr, "gen_reference: %s: %s\n", path, strerror(errno));
        exit(1);
    }
    return fp;
}

static FILE *open_out(const char *name)
{
    char rel[512];
    snprintf(rel, sizeof rel, "cpla-ref/%s", name);
    return open_rel(rel);
}

static void mkdir_sub(const char *name)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/%s", outdir, name);
    if (mkdir(path, 0755) != 0 && errno != EEXIST) {
        fprintf(stderr, "gen_reference: %s: %s\n", path, strerror(errno));
        exit(1);
    }
}

/* --replicate K: every file's noise from other seeds (K = 0: the
 * reference batch's), the same truth: replicate batches for the tests of
 * the predictions' intervals. */
static unsigned long replicate;

/* --truth other: a second material for the held-out checks of the
 * predictions' intervals (tests/coverage.sh): a filament whose hinge runs
 * hotter (its resistivity 0.6 times the reference's, rising faster), with
 * a glass transition 8 K higher, a stiffer glass, a softer losses'
 * coefficient and a stiffer silicone; every recording as the reference
 * batch's otherwise.  The truth file says which. */
static int other_truth;
/* E(T) of the truth: {E_glassy, E_rubbery, T_m, s} (PARAMS.md's
 * log-logistic) */
static const double E_reference[4] = {1.0e9, 10.0e6, 56.6, 81.7};
static const double E_other[4] = {1.3e9, 13.0e6, 64.6, 81.7};

static gsl_rng *rng_for(unsigned long seed)
{
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(r, seed + 1000003UL * replicate);
    return r;
}

static void gen_resistance(void)
{
    struct synth_resistance p;
    struct synth_resistance_truth t;
    synth_resistance_default(&p);
    if (other_truth) {
        p.rho25 *= 0.6;
        p.alpha *= 1.4;
    }
    gsl_rng *r = rng_for(101);
    FILE *fp = open_out("resistance.csv");
    synth_resistance(fp, &p, r, &t);
    fclose(fp);
    gsl_rng_free(r);
    json_object_set_new(
        truth, "resistance.csv",
        json_pack("{s:f, s:f, s:f, s:f, s:f, s:f}", "rho_ref_ohm_m", t.rho_ref,
                  "slope_ohm_m_per_C", t.slope, "ref_C", 25.0,
                  "hysteresis_max_fraction", t.max_fraction, "hysteresis_at_C",
                  t.at_C, "loop_area_ohm_m_K", t.loop_area));
}

static void gen_joule(void)
{
    /* The paper repeated the 50 mA experiment five times; four here. */
    for (int k = 0; k < 4; k++) {
        struct synth_joule p;
        struct synth_joule_truth t;
        synth_joule_default(&p);
        if (other_truth) {
            p.rho25 *= 0.6;
            p.alpha *= 1.4;
            p.c = 1500;
            p.h = 35;
        }
        p.ambient = 22.0 + 0.3 * k;
        p.ambient_logged = 22.0;
        gsl_rng *r = rng_for(201 + (unsigned long)k);
        char name[64];
        snprintf(name, sizeof name, "joule_50mA_%d.csv", k + 1);
        FILE *fp = open_out(name);
        synth_joule(fp, &p, r, &t);
        fclose(fp);
        gsl_rng_free(r);
        json_object_set_new(
            truth, name,
            json_pack("{s:f, s:f, s:f, s:f, s:f, s:f}", "heat_capacity_J_per_K",
                      t.C, "loss_W_per_K", t.H, "specific_heat_J_per_kgK", t.c,
                      "h_W_per_m2K", t.h, "ambient_C", t.ambient, "switch_off_s",
                      t.t_off));
    }
}

static void gen_dsc(void)
{
    struct synth_dsc p;
    struct synth_dsc_truth t;
    synth_dsc_default(&p);
    p.filler_fraction = 0.2; /* the CPLA's carbon black (the paper's filament) */
    if (other_truth)
        p.tg_mid += 8;
    gsl_rng *r = rng_for(301);
    FILE *fp = open_out("dsc.csv");
    synth_dsc(fp, &p, r, &t);
    fclose(fp);
    gsl_rng_free(r);
    json_t *ev = json_array();
    for (size_t k = 0; k < t.npeaks; k++)
        json_array_append_new(
            ev, json_pack("{s:s, s:f, s:f, s:f, s:f}", "kind",
                          t.p_exo[k] ? "exotherm" : "endotherm", "onset_C",
                          t.p_onset[k], "peak_C", t.p_peak[k], "end_C",
                          t.p_end[k], "enthalpy_J_per_g", t.p_enthalpy[k]));
    json_object_set_new(
        truth, "dsc.csv",
        json_pack("{s:{s:f, s:f, s:f, s:f, s:f}, s:o}", "tg", "onset_C",
                  t.onset, "midpoint_C", t.midpoint, "inflection_C",
                  t.inflection, "end_C", t.end, "delta_cp_J_per_gK",
                  t.delta_cp, "events", ev));
}

static void gen_tma(void)
{
    struct synth_tma p;
    synth_tma_default(&p);
    if (other_truth) {
        p.Tg += 8;
        p.cte_below *= 1.2;
        p.cte_above *= 1.3;
    }
    gsl_rng *r = rng_for(401);
    FILE *fp = open_out("tma.csv");
    synth_tma(fp, &p, r);
    fclose(fp);
    gsl_rng_free(r);
    json_object_set_new(truth, "tma.csv",
                        json_pack("{s:f, s:f, s:f}", "cte_below_per_C",
                                  p.cte_below, "cte_above_per_C", p.cte_above,
                                  "break_C", p.Tg));
}

/* ASTM D638 Type I at 25–80 °C, five each (the paper); each specimen's
 * modulus scatters 2 % about E(T). */
/* The tensile sampling rate (Hz): the reference batch's 20, or a denser
 * one for the benchmark's batch (gen_reference DIR --tensile-hz HZ). */
static double tensile_hz = 20;

static void gen_tensile(void)
{
    static const double temps[10] = {25, 35, 45, 50, 55, 60, 65, 70, 75, 80};
    gsl_rng *r = rng_for(501);
    json_t *sp = json_object();
    mkdir_sub("cpla-ref/tensile");
    for (int t = 0; t < 10; t++)
        for (int k = 0; k < 5; k++) {
            struct synth_tensile p;
            synth_tensile_default(&p);
            const double *Et = other_truth ? E_other : E_reference;
            double T = temps[t], E = synth_loglogistic(T, Et) * exp(0.02 * gsl_ran_gaussian(r, 1));
            p.temperature_C = T;
            p.E = E;
            /* glassy: yield near 1.5 % strain; rubbery: long linear part */
            double Ts = T - (Et[2] - E_reference[2]);
            p.prop_limit = Ts < 55 ? 0.012 : (Ts < 65 ? 0.02 : 0.05);
            p.sigma_u = p.E * p.prop_limit * 1.6;
            p.strain_end = 2 * p.prop_limit + 0.01;
            p.toe = k == 4 ? 0.002 : 0.0; /* one specimen per temperature starts slack */
            p.sample_hz = tensile_hz;
            p.force_extension = k % 2;
            snprintf(p.specimen, sizeof p.specimen, "T%02d-%d", (int)T, k + 1);
            char name[64];
            snprintf(name, sizeof name, "tensile/tensile_%02dC_%d.csv", (int)T, k + 1);
            FILE *fp = open_out(name);
            synth_tensile(fp, &p, r);
            fclose(fp);
            json_object_set_new(sp, name, json_pack("{s:f, s:f}", "temperature_C", T,
                                                    "modulus_Pa", E));
        }
    gsl_rng_free(r);
    json_object_set_new(truth, "tensile",
                        json_pack("{s:s, s:{s:f, s:f, s:f, s:f}, s:o}", "E_T_form",
                                  "log_logistic", "E_T_parameters", "E_glassy",
                                  other_truth ? E_other[0] : E_reference[0], "E_rubbery",
                                  other_truth ? E_other[1] : E_reference[1], "T_m",
                                  other_truth ? E_other[2] : E_reference[2], "s",
                                  other_truth ? E_other[3] : E_reference[3],
                                  "specimens", sp));
}

/* The silicone: uniaxial to 250 % strain (ASTM D412, 500 mm/min). */
static void gen_silicone(void)
{
    struct synth_hyper p;
    synth_hyper_default(&p);
    if (other_truth) {
        p.mu[0] *= 1.4;
        p.mu[1] *= 1.4;
    }
    gsl_rng *r = rng_for(601);
    FILE *fp = open_out("silicone_uniaxial.csv");
    synth_hyper(fp, &p, r);
    fclose(fp);
    gsl_rng_free(r);
    json_object_set_new(
        truth, "silicone_uniaxial.csv",
        json_pack("{s:s, s:[f,f], s:[f,f], s:f}", "model", "ogden2", "mu_Pa",
                  p.mu[0], p.mu[1], "alpha", p.alpha[0], p.alpha[1],
                  "initial_shear_modulus_Pa",
                  0.5 * (p.mu[0] * p.alpha[0] + p.mu[1] * p.alpha[1])));
}

static void gen_concealed_tma(json_t *files);
static void gen_concealed_more(json_t *files);
static void gen_concealed_bending(json_t *files);
static void true_materials(mf_materials *m, const mf_actuator *a);
static void gen_actuator(void);
static void set_temperatures(unsigned set, double Th, double Ta, double fraction, int decay,
                             double *T);
static void write_bending(FILE *fp, const char *actuator, const mf_materials *m,
                          const mf_actuator *a, double Th, const unsigned *sets,
                          const int *names, int nsets, double noise_deg, gsl_rng *r);

/* Fisher–Yates over a[0..n) with r, so that names say nothing. */
static void shuffle(int *a, int n, gsl_rng *r)
{
    for (int i = n - 1; i > 0; i--) {
        int j = (int)gsl_rng_uniform_int(r, (unsigned long)i + 1);
        int t = a[i];
        a[i] = a[j];
        a[j] = t;
    }
}

/* A Joule recording's sample, drive and timing drawn over wide ranges:
 * 45-90 K of steady rise, the drive off at a Tg 50-75 % of the way up,
 * 40-150 samples per time constant, 7 time constants long. */
static void random_joule(struct synth_joule *b, gsl_rng *r)
{
    b->L_mm = gsl_ran_flat(r, 6, 25);
    b->W_mm = gsl_ran_flat(r, 5, 15);
    b->t_mm = gsl_ran_flat(r, 0.8, 3);
    b->c = gsl_ran_flat(r, 1300, 2300);
    b->h = gsl_ran_flat(r, 10, 60);
    b->ambient = gsl_ran_flat(r, 18, 28);
    b->ambient_logged = b->ambient + gsl_ran_flat(r, -0.5, 0.5);
    b->rho25 = exp(gsl_ran_flat(r, log(0.1), log(1.5)));
    b->alpha = gsl_ran_flat(r, 0.0, 0.005);
    b->noise_T = gsl_ran_flat(r, 0.03, 0.12);
    double dTss = gsl_ran_flat(r, 45, 90);
    b->current = synth_joule_current_for(b, dTss);
    b->tg = b->ambient + gsl_ran_flat(r, 0.5, 0.75) * dTss;
    double tau = synth_joule_tau(b);
    b->dt = tau / gsl_ran_flat(r, 40, 150);
    b->t_on = 30 * b->dt;
    b->t_end = b->t_on + 7 * tau;
}



/* The concealed set for the diagnosis: recordings with physics the
 * registry only approximates, clean ones, and effects outside it; shuffled
 * names, the truth in a separate file. */
static void gen_concealed(void)
{
    enum { PER = 7, CLEAN = 8, OUTSIDE = 2 };
    int effects[64], ne = 0;
    for (int e = SYN_LAG; e <= SYN_CSTEP; e++)
        for (int k = 0; k < PER; k++)
            effects[ne++] = e;
    for (int k = 0; k < CLEAN; k++)
        effects[ne++] = SYN_CLEAN;
    for (int e = SYN_OUT_OFFSET; e <= SYN_OUT_HVAC; e++)
        for (int k = 0; k < OUTSIDE; k++)
            effects[ne++] = e;
    gsl_rng *r = rng_for(701);
    /* shuffle, so that names say nothing */
    shuffle(effects, ne, r);
    mkdir_sub("concealed");
    json_t *files = json_object();
    int count[SYN_NEFFECTS] = {0};
    for (int i = 0; i < ne; i++) {
        struct synth_concealed c;
        memset(&c, 0, sizeof c);
        synth_joule_default(&c.base);
        random_joule(&c.base, r);
        const struct synth_joule *b = &c.base;
        double tau = synth_joule_tau(b);
        c.effect = effects[i];
        int e = c.effect;
        c.strength = e == SYN_CLEAN ? 0
                     : e >= SYN_OUT_OFFSET ? (double)(count[e] % OUTSIDE) / (OUTSIDE - 1)
                                           : (double)(count[e] % PER) / (PER - 1);
        count[e]++;
        c.phi = gsl_rng_uniform(r) < 0.5 ? 0 : gsl_ran_flat(r, 0.3, 0.75);
        /* outside effects: a dropout while the drive is on, the others
         * anywhere after the start */
        c.event_t = b->t_on + (e == SYN_OUT_DROPOUT ? gsl_ran_flat(r, 0.15, 0.45)
                               : e == SYN_OUT_OFFSET ? gsl_ran_flat(r, 2.0, 3.5)
                                                     : gsl_ran_flat(r, 0.5, 3)) * tau;
        char name[64];
        snprintf(name, sizeof name, "concealed/rec_%02d.csv", i + 1);
        FILE *fp = open_rel(name);
        double prm = 0;
        synth_concealed(fp, &c, r, &prm, NULL);
        fclose(fp);
        json_object_set_new(files, name + 10,
                            json_pack("{s:s, s:f, s:f, s:f, s:f, s:f}", "effect",
                                      synth_effect_name(e), "strength", c.strength,
                                      "parameter", prm, "noise_phi", c.phi,
                                      "noise_sd", b->noise_T, "event_s",
                                      e >= SYN_OUT_OFFSET ? c.event_t : 0.0));
    }
    gsl_rng_free(r);
    gen_concealed_tma(files);
    gen_concealed_more(files);
    gen_concealed_bending(files);
    char tp[4200];
    snprintf(tp, sizeof tp, "%s/concealed.truth.json", outdir);
    json_t *doc = json_pack("{s:s, s:o}", "generator", "datasets/gen/generate.c",
                            "files", files);
    json_dump_file(doc, tp, JSON_INDENT(2) | JSON_REAL_PRECISION(17) | JSON_SORT_KEYS);
    json_decref(doc);
}

/* More of the concealed set (rec_50 on, shuffled): two effects at once
 * (the verdict a+b in registry order), an effect outside the registry
 * (the loss jumping at an instant, a draught starting), and cross-test
 * cases: a heat-capacity step whose temperature and height are a DSC's,
 * given in the truth as tg_dsc (degC) and delta_cp (J/(g*K)). */
static void gen_concealed_more(json_t *files)
{
    enum { NPAIR = 10, NOUT = 4, NCROSS = 4, N = NPAIR + NOUT + NCROSS };
    static const int pairs[NPAIR][2] = {
        {SYN_LAG, SYN_DRIFT},   {SYN_LAG, SYN_CSTEP},   {SYN_CONV, SYN_DRIFT},
        {SYN_DRIFT, SYN_CSTEP}, {SYN_ENCAP, SYN_DRIFT}, {SYN_LAG, SYN_CONV},
        {SYN_CONV, SYN_CSTEP},  {SYN_ENCAP, SYN_CSTEP}, {SYN_LAG, SYN_DRIFT},
        {SYN_DRIFT, SYN_CSTEP}};
    gsl_rng *r = rng_for(901);
    int order[N];
    for (int i = 0; i < N; i++)
        order[i] = i;
    shuffle(order, N, r);
    for (int i = 0; i < N; i++) {
        int which = order[i];
        struct synth_concealed c;
        memset(&c, 0, sizeof c);
        synth_joule_default(&c.base);
        random_joule(&c.base, r);
        const struct synth_joule *b = &c.base;
        double tau = synth_joule_tau(b);
        c.phi = gsl_rng_uniform(r) < 0.5 ? 0 : gsl_ran_flat(r, 0.3, 0.75);
        char effect[96];
        json_t *t = json_object();
        if (which < NPAIR) {
            c.effect = pairs[which][0];
            c.effect2 = pairs[which][1];
            c.strength = gsl_ran_flat(r, 0.6, 1.0);
            c.strength2 = gsl_ran_flat(r, 0.6, 1.0);
            snprintf(effect, sizeof effect, "%s+%s", synth_effect_name(c.effect),
                     synth_effect_name(c.effect2));
            json_object_set_new(t, "effects", json_pack("[s,s]", synth_effect_name(c.effect),
                                                        synth_effect_name(c.effect2)));
            json_object_set_new(t, "strength2", json_real(c.strength2));
        } else if (which < NPAIR + NOUT) {
            c.effect = SYN_OUT_HSTEP;
            c.strength = (double)(which - NPAIR) / (NOUT - 1);
            c.event_t = b->t_on + gsl_ran_flat(r, 0.5, 2.5) * tau;
            snprintf(effect, sizeof effect, "%s", synth_effect_name(c.effect));
            json_object_set_new(t, "event_s", json_real(c.event_t));
        } else {
            /* the step at the DSC's Tg, its height the DSC's delta cp */
            c.effect = SYN_CSTEP;
            c.strength = 0.5;
            c.cstep_dC = gsl_ran_flat(r, 0.3, 0.9);
            c.cstep_T = b->ambient + gsl_ran_flat(r, 0.35, 0.6) * (b->tg - b->ambient);
            snprintf(effect, sizeof effect, "%s", synth_effect_name(c.effect));
            json_object_set_new(t, "tg_dsc", json_real(c.cstep_T));
            json_object_set_new(t, "delta_cp", json_real(c.cstep_dC * b->c / 1000));
            json_object_set_new(t, "cross_test", json_true());
        }
        char name[64];
        snprintf(name, sizeof name, "concealed/rec_%02d.csv", 50 + i);
        FILE *fp = open_rel(name);
        double prm = 0, prm2 = 0;
        synth_concealed(fp, &c, r, &prm, &prm2);
        fclose(fp);
        json_object_set_new(t, "effect", json_string(effect));
        json_object_set_new(t, "strength", json_real(c.strength));
        json_object_set_new(t, "parameter", json_real(prm));
        if (which < NPAIR)
            json_object_set_new(t, "parameter2", json_real(prm2));
        json_object_set_new(t, "noise_phi", json_real(c.phi));
        json_object_set_new(t, "noise_sd", json_real(b->noise_T));
        (void)tau;
        json_object_set_new(files, name + 10, t);
    }
    gsl_rng_free(r);
}

/* The temperature at which E(T) equals the mean of E over a parabolic
 * profile through the hinge's thickness, the core at T, the faces g of
 * the rise below it (Simpson over 9 points): a sheet hotter inside than
 * at its faces, richer than the registry's single temperature shift. */
static double layered_temperature(const mf_materials *m, double Ta, double T, double g)
{
    double Eavg = 0, wsum = 0;
    for (int k = 0; k <= 8; k++) {
        double z = -1 + k / 4.0, w = k == 0 || k == 8 ? 1 : k % 2 ? 4 : 2, E;
        mf_quantity_eval(&m->E, Ta + (T - Ta) * (1 - g * z * z), &E, NULL);
        Eavg += w * E;
        wsum += w;
    }
    Eavg /= wsum;
    double lo = Ta, hi = T;
    for (int it = 0; it < 60; it++) {
        double mid = 0.5 * (lo + hi), E;
        mf_quantity_eval(&m->E, mid, &E, NULL);
        if (E > Eavg)
            lo = mid; /* still too stiff: hotter */
        else
            hi = mid;
    }
    return 0.5 * (lo + hi);
}

/* Concealed bending recordings (bend_NN.csv, shuffled): the reference
 * actuator on the batch's true materials, the joints at the reference's
 * pressures and hinge sets, with physics richer than the bending
 * registry's: heat spreading that reaches the second neighbour (f²), a
 * through-thickness profile averaged in E, a sag that is larger at a
 * softened joint, the Ogden section's own stiffening (the model's
 * nonlinear balance), a creep that saturates; two at once; clean ones. */
static void gen_concealed_bending(json_t *files)
{
    enum { N = 14 };
    static const char *const eff[N] = {
        "none", "none", "none", "heat_spreading", "heat_spreading",
        "through_thickness_gradient", "through_thickness_gradient", "gravity_sag",
        "gravity_sag", "strain_stiffening", "strain_stiffening", "creep", "creep",
        "heat_spreading+gravity_sag"};
    static const double strength[N] = {0, 0, 0, 0.6, 0.85, 0.35, 0.55, 1.0, 1.8,
                                       1, 1, 0.15, 0.3, 0.8};
    mf_actuator a;
    mf_actuator_default(&a);
    mf_materials m, ms;
    true_materials(&m, &a);
    /* the stiffening cases' silicone: a second Ogden term that stiffens
     * hard at large stretch (the model's nonlinear balance carries it) */
    ms = m;
    ms.ogden_mu[1] = 0.001e6;
    ms.ogden_alpha[1] = 16;
    mf_bending_options o0 = {0, NAN, 12, {NAN, NAN, NAN}, 0, 0, 0};
    double Th = mf_hinge_temperature(&m, &a, &o0), Ta = a.ambient_C;
    gsl_rng *r = rng_for(1001);
    int order[N];
    for (int i = 0; i < N; i++)
        order[i] = i;
    shuffle(order, N, r);
    static const double psi[7] = {4, 8, 12, 16, 18, 20, 24};
    static const unsigned sets[4] = {1, 2, 4, 7};
    static const int names[4] = {1, 2, 3, 123};
    for (int i = 0; i < N; i++) {
        const char *e = eff[order[i]];
        double k = strength[order[i]], noise = gsl_ran_flat(r, 0.2, 0.4);
        int spread = strstr(e, "heat_spreading") != NULL, grad = strstr(e, "gradient") != NULL;
        int sag = strstr(e, "gravity_sag") != NULL, stiff = strstr(e, "stiffening") != NULL;
        int creep = strstr(e, "creep") != NULL;
        double s0 = sag ? (spread ? 1.2 : k) : 0;
        char name[64];
        snprintf(name, sizeof name, "concealed/bend_%02d.csv", i + 1);
        FILE *fp = open_rel(name);
        fprintf(fp, "# test = bending\n# actuator = the paper's SPA (concealed)\n"
                    "# hinges = 3\n# drive = 12 V per activated hinge\n"
                    "pressure_psi,active,joint1_deg,joint2_deg,joint3_deg\n");
        for (int s = 0; s < 4; s++)
            for (int q = 0; q < 7; q++) {
                mf_bending_options o = {stiff, Th, 12, {0}, 1, 0, 0};
                /* spreading decays as k^d along the sheet */
                set_temperatures(sets[s], Th, Ta, spread ? k : 0, 1, o.hinge_T_each);
                for (int h = 0; h < MF_HINGES; h++) {
                    if (!(sets[s] & (1u << h)))
                        continue;
                    double T = grad ? layered_temperature(&m, Ta, Th, k) : Th;
                    if (spread) /* the heat that spreads leaves the hinge */
                        T -= 0.1 * k * (Th - Ta);
                    o.hinge_T_each[h] = T;
                }
                mf_bending_row row;
                mf_bending_predict(stiff ? &ms : &m, &a, &o, psi[q] * MF_PA_PER_PSI, sets[s],
                                   &row, NULL);
                fprintf(fp, "%g,%d", psi[q], names[s]);
                for (int h = 0; h < MF_HINGES; h++) {
                    double v = row.joint_deg[h];
                    if (creep)
                        v *= 1 + k * (1 - exp(-q / 3.0));
                    if (sag)
                        v += s0 * (sets[s] & (1u << h) ? 1.5 : 1.0);
                    fprintf(fp, ",%.3f", v + gsl_ran_gaussian(r, noise));
                }
                fputc('\n', fp);
            }
        fclose(fp);
        json_object_set_new(files, name + 10,
                            json_pack("{s:s, s:f, s:f}", "effect", e, "strength", k,
                                      "noise_deg", noise));
    }
    gsl_rng_free(r);
}

/* The actuator's own recordings for `matfit calibrate` (datasets/actuator/,
 * the truth in datasets/actuator.truth.json): the reference actuator with
 * a neck 6.6 mm wide, a CPLA conducting 0.45 W/(m*K) and a ribbed body
 * whose share 0.14 carries strain (the geometry's defaults: 6, 0.30, 0.1),
 * and physics the bundled model lacks:
 *   heating_hinge1.csv — 12 V on hinge 1 (synth_actuator_heating: the
 *     sheet beside the neck warming as a node of its own, the IR reading
 *     the encapsulation's face at 92 % of its rise);
 *   bending.csv — six hinge sets at 4-24 psi: heat spreading into the
 *     neighbours (a quarter of the rise) and a 0.4 deg sag under gravity. */
static void gen_actuator(void)
{
    mf_actuator a;
    mf_actuator_default(&a);
    a.hinge_width_mm = 6.6;
    a.cpla_k = 0.45;
    a.body_continuity = 0.14;
    mf_materials m;
    true_materials(&m, &a);
    m.k_cpla = a.cpla_k;
    char sub[4200];
    snprintf(sub, sizeof sub, "%s/actuator", outdir);
    if (mkdir(sub, 0755) != 0 && errno != EEXIST) {
        fprintf(stderr, "gen_reference: %s: %s\n", sub, strerror(errno));
        exit(1);
    }
    gsl_rng *r = rng_for(1101);
    FILE *fp = open_rel("actuator/heating_hinge1.csv");
    synth_actuator_heating(fp, &a, &m, 12.0, 1, 0.92, 0.15, 2e-4, r);
    fclose(fp);
    mf_bending_options o0 = {0, NAN, 12, {NAN, NAN, NAN}, 0, 0, 0};
    double Th = mf_hinge_temperature(&m, &a, &o0);
    fp = open_rel("actuator/bending.csv");
    static const unsigned sets[6] = {1, 2, 4, 3, 6, 7};
    static const int names[6] = {1, 2, 3, 12, 23, 123};
    write_bending(fp, "the paper's SPA (calibration)", &m, &a, Th, sets, names, 6, 0.3, r);
    fclose(fp);
    gsl_rng_free(r);
    char tp[4300];
    snprintf(tp, sizeof tp, "%s/actuator.truth.json", outdir);
    json_t *doc = json_pack("{s:s, s:{s:f, s:f, s:f}, s:{s:f, s:f, s:f, s:f}}", "generator",
                            "datasets/gen/generate.c", "geometry", "hinge_width_mm",
                            a.hinge_width_mm, "cpla_k", a.cpla_k, "body_continuity",
                            a.body_continuity, "unmodelled", "hinge_temperature_C", Th,
                            "ir_face_fraction", 0.92, "spreading_fraction", 0.25, "sag_deg",
                            0.4);
    json_dump_file(doc, tp, JSON_INDENT(2) | JSON_REAL_PRECISION(17) | JSON_SORT_KEYS);
    json_decref(doc);
}

/* The concealed TMA runs: shrinkage and indentation of printed parts, and
 * clean runs, the truth beside the other concealed recordings'. */
static void gen_concealed_tma(json_t *files)
{
    gsl_rng *r = rng_for(801);
    int effects[14] = {1, 1, 1, 1, 1, 1, 2, 2, 2, 2, 2, 2, 0, 0};
    shuffle(effects, 14, r);
    int count[3] = {0};
    for (int i = 0; i < 14; i++) {
        struct synth_tma p;
        synth_tma_default(&p);
        p.L0_mm = gsl_ran_flat(r, 1, 4);
        p.cte_below = gsl_ran_flat(r, 60e-6, 200e-6);
        p.cte_above = p.cte_below * gsl_ran_flat(r, 1.8, 3.5);
        p.Tg = gsl_ran_flat(r, 45, 65);
        p.width = gsl_ran_flat(r, 0.5, 2.5);
        p.T0 = p.Tg - 25;
        p.T1 = p.Tg + 30;
        p.noise_um = gsl_ran_flat(r, 0.01, 0.04);
        int e = effects[i];
        double k = e ? (double)(count[e]++ % 6) / 5 : 0;
        /* weak to strong: 6 to 40 times the strain noise */
        double s = e ? (6 + 34 * k) * p.noise_um / (p.L0_mm * 1e3) : 0;
        char name[64];
        snprintf(name, sizeof name, "concealed/tma_%02d.csv", i + 1);
        FILE *fp = open_rel(name);
        synth_tma_effect(fp, &p, e, s, r);
        fclose(fp);
        static const char *names[3] = {"none", "residual_stress_shrinkage", "probe_indentation"};
        json_object_set_new(files, name + 10,
                            json_pack("{s:s, s:f, s:f}", "effect", names[e], "strength", k,
                                      "parameter", s));
    }
    gsl_rng_free(r);
}

/* The reference actuator's bending recording (FORMATS.md `bending`): the
 * model of model/bending.c on the batch's true materials, with physics the
 * model leaves out — heat spreading along the sheet into the neighbouring
 * hinges (+25 % of the heated hinge's rise), and a sag under gravity
 * (0.4° per hinge) — and 0.5° of reading noise. */
/* The reference batch's true materials, as the actuator model takes them
 * (the generators' own values: E(T), R(T), the silicone). */
static void true_materials(mf_materials *m, const mf_actuator *a)
{
    memset(m, 0, sizeof *m);
    m->E.is_function = 1;
    snprintf(m->E.fn.form, sizeof m->E.fn.form, "log_logistic");
    m->E.fn.npar = 4;
    double ep[4] = {1.0e9, 10.0e6, 56.6, 81.7};
    memcpy(m->E.fn.value, ep, sizeof ep);
    m->rho.is_function = 1;
    snprintf(m->rho.fn.form, sizeof m->rho.fn.form, "linear");
    m->rho.fn.npar = 3;
    struct synth_resistance sr;
    synth_resistance_default(&sr);
    m->rho.fn.value[0] = sr.rho25;
    m->rho.fn.value[1] = sr.rho25 * sr.alpha;
    m->rho.fn.value[2] = 25;
    m->c_cpla = 1800;
    m->density = 1210;
    m->h = 45;
    m->k_cpla = a->cpla_k;
    /* the silicone the uniaxial recording was generated from */
    struct synth_hyper hy;
    synth_hyper_default(&hy);
    m->ogden_N = hy.N;
    m->mu0 = 0;
    for (int k = 0; k < hy.N; k++) {
        m->ogden_mu[k] = hy.mu[k];
        m->ogden_alpha[k] = hy.alpha[k];
        m->mu0 += 0.5 * hy.mu[k] * hy.alpha[k];
    }
    m->tg_C = 57;
}

/* Each hinge's temperature in a heated set: Th at the heated ones, the
 * rest warmed by fraction^d of the rise at d hinges from the nearest
 * heated one (decay 0: only the next one, by fraction). */
static void set_temperatures(unsigned set, double Th, double Ta, double fraction, int decay,
                             double *T)
{
    for (int h = 0; h < MF_HINGES; h++) {
        int d = MF_HINGES;
        for (int g = 0; g < MF_HINGES; g++)
            if (set & (1u << g))
                d = abs(g - h) < d ? abs(g - h) : d;
        if (d == 0)
            T[h] = Th;
        else if (d < MF_HINGES && (decay || d == 1))
            T[h] = Ta + pow(fraction, decay ? d : 1) * (Th - Ta);
        else
            T[h] = Ta;
    }
}

/* A `bending` recording of actuator a on materials m, the hinges of each
 * set heated to Th with a quarter of the rise spreading into the next
 * hinge, a 0.4 deg sag under gravity and noise_deg of reading noise, at
 * the pressures 4-24 psi (rows in the order written). */
static void write_bending(FILE *fp, const char *actuator, const mf_materials *m,
                          const mf_actuator *a, double Th, const unsigned *sets,
                          const int *names, int nsets, double noise_deg, gsl_rng *r)
{
    fprintf(fp, "# test = bending\n# actuator = %s\n"
                "# hinges = 3\n# drive = 12 V per activated hinge\n"
                "pressure_psi,active,joint1_deg,joint2_deg,joint3_deg\n", actuator);
    static const double psi[7] = {4, 8, 12, 16, 18, 20, 24};
    for (int s = 0; s < nsets; s++)
        for (int k = 0; k < 7; k++) {
            mf_bending_options o = {0, Th, 12, {0}, 1, 0, 0};
            set_temperatures(sets[s], Th, a->ambient_C, 0.25, 0, o.hinge_T_each);
            mf_bending_row row;
            mf_bending_predict(m, a, &o, psi[k] * MF_PA_PER_PSI, sets[s], &row, NULL);
            fprintf(fp, "%g,%d", psi[k], names[s]);
            for (int h = 0; h < MF_HINGES; h++)
                fprintf(fp, ",%.2f", row.joint_deg[h] + 0.4 + gsl_ran_gaussian(r, noise_deg));
            fputc('\n', fp);
        }
}

static void gen_bending(void)
{
    mf_actuator a;
    mf_actuator_default(&a);
    mf_materials m;
    true_materials(&m, &a);
    mf_bending_options o0 = {0, NAN, 12, {NAN, NAN, NAN}, 0, 0, 0};
    double Th = mf_hinge_temperature(&m, &a, &o0);
    gsl_rng *r = rng_for(901);
    FILE *fp = open_out("bending.csv");
    static const unsigned sets[4] = {1, 2, 4, 7};
    static const int names[4] = {1, 2, 3, 123};
    write_bending(fp, "the paper's SPA (reference)", &m, &a, Th, sets, names, 4, 0.5, r);
    fclose(fp);
    gsl_rng_free(r);
    json_object_set_new(truth, "bending.csv",
                        json_pack("{s:f, s:f, s:f, s:f}", "hinge_C", Th,
                                  "spreading_fraction", 0.25, "sag_deg", 0.4,
                                  "noise_deg", 0.5));
}

int main(int argc, char **argv)
{
    if (argc < 2 || argc % 2) {
        fprintf(stderr, "usage: gen_reference DIR [--tensile-hz HZ] [--replicate K] "
                        "[--truth reference|other]\n");
        return 2;
    }
    for (int i = 2; i + 1 < argc; i += 2) {
        char *end;
        if (strcmp(argv[i], "--truth") == 0) {
            if (strcmp(argv[i + 1], "other") != 0 && strcmp(argv[i + 1], "reference") != 0) {
                fprintf(stderr, "gen_reference: --truth takes reference or other, not '%s'\n",
                        argv[i + 1]);
                return 2;
            }
            other_truth = strcmp(argv[i + 1], "other") == 0;
            continue;
        }
        double v = strtod(argv[i + 1], &end);
        if (strcmp(argv[i], "--tensile-hz") == 0 && end != argv[i + 1] && !*end && v > 0) {
            tensile_hz = v;
        } else if (strcmp(argv[i], "--replicate") == 0 && end != argv[i + 1] && !*end &&
                   v >= 0 && v == floor(v) && v < 1e6) {
            replicate = (unsigned long)v;
        } else {
            fprintf(stderr, "gen_reference: %s takes %s, not '%s'\n", argv[i],
                    strcmp(argv[i], "--replicate") == 0 ? "a whole number" : "a positive rate",
                    argv[i + 1]);
            return 2;
        }
    }
    snprintf(outdir, sizeof outdir, "%s", argv[1]);
    char sub[4200];
    snprintf(sub, sizeof sub, "%s/cpla-ref", outdir);
    mkdir(outdir, 0755);
    if (mkdir(sub, 0755) != 0 && errno != EEXIST) {
        fprintf(stderr, "gen_reference: %s: %s\n", sub, strerror(errno));
        return 1;
    }
    truth = json_object();
    gen_resistance();
    gen_joule();
    gen_dsc();
    gen_tma();
    gen_tensile();
    gen_silicone();
    gen_bending();
    if (!replicate && !other_truth) {
        gen_concealed(); /* the diagnosis's held-out set: the reference's only */
        gen_actuator();  /* the actuator's own recordings, for matfit calibrate */
    }
    char tp[4200];
    snprintf(tp, sizeof tp, "%s/cpla-ref.truth.json", outdir);
    json_t *doc = json_pack("{s:s, s:s, s:o}", "generator", "datasets/gen/generate.c",
                            "truth", other_truth ? "other" : "reference", "files", truth);
    if (json_dump_file(doc, tp, JSON_INDENT(2) | JSON_REAL_PRECISION(17) |
                                    JSON_SORT_KEYS) != 0) {
        fprintf(stderr, "gen_reference: cannot write %s\n", tp);
        return 1;
    }
    json_decref(doc);
    return 0;
}
