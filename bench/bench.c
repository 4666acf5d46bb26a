/* matfit benchmarks (bench/README.md): each fit's median time over
 * repeated runs, with its parameters, as JSON lines on stdout for
 * bench/run.sh to tabulate beside the Python stack. */
#define _GNU_SOURCE
#include <gsl/gsl_errno.h>
#include <gsl/gsl_rng.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "matfit/diagnose.h"
#include "matfit/fitkind.h"
#include "matfit/import.h"
#include "matfit/json.h"
#include "matfit/dsc.h"
#include "matfit/resistivity.h"
#include "matfit/forms.h"
#include "matfit/hyperelastic.h"
#include "matfit/joule.h"
#include "matfit/lsq.h"
#include "matfit/modulus.h"
#include "matfit/tma.h"
#include "synth.h"

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

static int cmpd(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median(double *v, int n)
{
    qsort(v, (size_t)n, sizeof *v, cmpd);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

#define TIME(label, reps, body, params_json)                                   \
    do {                                                                       \
        double t_[64];                                                         \
        for (int r_ = 0; r_ < (reps); r_++) {                                  \
            double s_ = now();                                                 \
            body;                                                              \
            t_[r_] = now() - s_;                                               \
        }                                                                      \
        printf("{\"bench\": \"%s\", \"median_s\": %.6g, \"reps\": %d%s}\n",    \
               label, median(t_, reps), reps, params_json);                    \
        fflush(stdout);                                                        \
    } while (0)

static mf_dataset *read_or_die(const char *path)
{
    mf_error e = {0};
    mf_dataset *ds = NULL;
    if (mf_dataset_read(path, 0, &ds, &e) != MF_OK) {
        fprintf(stderr, "bench: %s\n", e.msg);
        exit(1);
    }
    return ds;
}

/* ---- E(T): the 4-parameter log-logistic, plain LM from a fixed start -- */
struct et {
    double T[64], E[64];
    size_t n;
};
static int et_resid(const double *p, double *r, void *d)
{
    const struct et *e = d;
    const mf_form *f = mf_form_find("log_logistic");
    for (size_t i = 0; i < e->n; i++) {
        double m = f->eval(p, e->T[i]);
        if (!(m > 0))
            return -1;
        r[i] = log(e->E[i]) - log(m);
    }
    return 0;
}

/* ---- TMA: the blended model from a fixed start -------------------------- */
struct tmadata {
    const double *T;
    double *eps;
    size_t n;
};
static int tma_resid(const double *p, double *r, void *d)
{
    const struct tmadata *t = d;
    for (size_t i = 0; i < t->n; i++)
        r[i] = t->eps[i] - mf_tma_model_eval(1, p, t->T[i]);
    return 0;
}

/* Its Jacobian as the library's TMA fit has it (fit/tma.c: analytic, by
 * mf_tma_model_grad): what matfit's fit costs, not a finite-difference
 * stand-in for it. */
static int tma_jac(const double *p, double *J, void *d)
{
    const struct tmadata *t = d;
    for (size_t i = 0; i < t->n; i++) {
        mf_tma_model_grad(1, p, t->T[i], J + 5 * i);
        for (int k = 0; k < 5; k++)
            J[5 * i + k] = -J[5 * i + k];
    }
    return 0;
}

static char pbuf[4096];
static const char *pjson(const char *const *names, const double *v, size_t n)
{
    size_t o = (size_t)snprintf(pbuf, sizeof pbuf, ", \"parameters\": {");
    for (size_t i = 0; i < n; i++)
        o += (size_t)snprintf(pbuf + o, sizeof pbuf - o, "%s\"%s\": %.17g",
                              i ? ", " : "", names[i], v[i]);
    snprintf(pbuf + o, sizeof pbuf - o, "}");
    return pbuf;
}

/* ---- Ogden by 20 LM starts, as the SciPy side does ------------------- */
static uint64_t sm_state;
static double sm_uniform(double a, double b)
{
    uint64_t z = (sm_state += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    z ^= z >> 31;
    return a + (b - a) * (double)(z >> 11) * 0x1.0p-53;
}

struct ogj {
    const mf_hyper_data *d;
    int N;
};

static int ogj_resid(const double *p, double *r, void *data)
{
    const struct ogj *o = data;
    double mu[3], al[3];
    for (int k = 0; k < o->N; k++) {
        mu[k] = p[2 * k];
        al[k] = p[2 * k + 1];
    }
    for (size_t i = 0; i < o->d->n; i++) {
        double m = mf_ogden_stress(o->d->mode[i], o->N, mu, al, o->d->stretch[i]);
        r[i] = (m - o->d->stress[i]) / o->d->stress[i];
    }
    return 0;
}

/* Returns the best sum of squares of the 20 runs. */
static double ogden_lm20(const struct ogj *o)
{
    sm_state = 1;
    int np = 2 * o->N;
    double best = HUGE_VAL;
    mf_lsq_result *res = mf_lsq_result_alloc(o->d->n, (size_t)np);
    for (int s = 0; s < 20; s++) {
        mf_lsq_param par[6];
        for (int k = 0; k < o->N; k++) {
            double a = sm_uniform(-8, 8);
            double mu = sm_uniform(0.05e6, 1e6) * (a < 0 ? -1 : 1);
            par[2 * k] = mf_lsq_par("mu", "Pa", mu);
            par[2 * k + 1] = mf_lsq_par("alpha", "1", a);
        }
        mf_lsq_problem pb = {.n = o->d->n, .np = (size_t)np, .params = par,
                             .f = ogj_resid, .data = (void *)o};
        mf_lsq_options lo;
        mf_lsq_options_default(&lo);
        lo.methods = 1;   /* Levenberg–Marquardt only */
        lo.polish = 0;
        /* MINPACK's max_nfev = 2000 with forward differences: 2000/(np+1)
         * Jacobians; GSL's iterations take one Jacobian each */
        lo.max_iter = 2000 / (np + 1);
        mf_lsq_fit(&pb, &lo, res, NULL);
        if (isfinite(res->chi2) && res->chi2 < best)
            best = res->chi2;
    }
    mf_lsq_result_free(res);
    return best;
}


/* ---- scaling in rows: every fit on one recording of 10^4 .. 5x10^6 rows --
 * The recording is generated at the density that gives the row count (the
 * same physics, finer sampling), read from memory, and fitted once (twice
 * below 10^6 rows); the time is the fit's alone.  The goal: every
 * fit linear or n log n in rows. */
/* The recording of `kind` at the density that gives `rows` rows, written
 * to fp (a contract file). */
static void synth_rows(FILE *fp, const char *kind, size_t rows, gsl_rng *rng)
{
    double n = (double)rows;
    if (strcmp(kind, "dsc") == 0) {
        struct synth_dsc p;
        synth_dsc_default(&p);
        p.dT = (p.T1 - p.T0) / n;
        synth_dsc(fp, &p, rng, NULL);
    } else if (strcmp(kind, "tma") == 0) {
        struct synth_tma p;
        synth_tma_default(&p);
        p.dT = (p.T1 - p.T0) / n;
        synth_tma(fp, &p, rng);
    } else if (strcmp(kind, "resistivity") == 0) {
        struct synth_resistance p;
        synth_resistance_default(&p);
        p.step = 2 * (p.Tmax - p.Tmin) / n; /* heating and cooling */
        synth_resistance(fp, &p, rng, NULL);
    } else if (strcmp(kind, "joule") == 0) {
        struct synth_joule p;
        synth_joule_default(&p);
        p.dt = p.t_end / n;
        synth_joule(fp, &p, rng, NULL);
    } else if (strcmp(kind, "tensile") == 0) {
        struct synth_tensile p;
        synth_tensile_default(&p);
        p.strain_end = 0.05;
        /* rows = strain_end / (rate/gauge/60) * hz */
        p.sample_hz = n * (p.rate_mm_min / p.gauge_mm / 60) / p.strain_end;
        synth_tensile(fp, &p, rng);
    } else if (strcmp(kind, "ogden") == 0) {
        struct synth_hyper p;
        synth_hyper_default(&p);
        p.npoints = (int)rows;
        synth_hyper(fp, &p, rng);
    }
}

static mf_dataset *gen_rows(const char *kind, size_t rows, gsl_rng *rng)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *fp = open_memstream(&buf, &len);
    synth_rows(fp, kind, rows, rng);
    fclose(fp);
    mf_dataset *ds = NULL;
    mf_error e = {0};
    if (mf_dataset_read_mem(kind, buf, len, 0, &ds, &e) != MF_OK) {
        fprintf(stderr, "bench: %s rows %zu: %s\n", kind, rows, e.msg);
        exit(1);
    }
    free(buf);
    return ds;
}

/* One fit of the kind on ds; non-zero when it did not succeed. */
static int fit_rows(const char *kind, mf_dataset *ds)
{
    mf_error e = {0};
    int rc = MF_OK;
    if (strcmp(kind, "dsc") == 0) {
        mf_dsc_options o;
        mf_dsc_options_default(&o);
        mf_dsc_result *r = NULL;
        rc = mf_dsc_fit(ds, &o, &r, &e);
        mf_dsc_result_free(r);
    } else if (strcmp(kind, "tma") == 0) {
        mf_tma_options o;
        mf_tma_options_default(&o);
        mf_tma_result *r = NULL;
        rc = mf_tma_fit(ds, &o, &r, &e);
        mf_tma_result_free(r);
    } else if (strcmp(kind, "resistivity") == 0) {
        mf_resistivity_options o;
        mf_resistivity_options_default(&o);
        mf_resistivity_result *r = NULL;
        rc = mf_resistivity_fit(ds, &o, &r, &e);
        mf_resistivity_result_free(r);
    } else if (strcmp(kind, "joule") == 0) {
        mf_joule_options o;
        mf_joule_options_default(&o);
        o.n_starts = 1;
        mf_joule_result *r = NULL;
        rc = mf_joule_fit(ds, &o, &r, &e);
        mf_joule_result_free(r);
    } else if (strcmp(kind, "tensile") == 0) {
        mf_specimen sp;
        rc = mf_specimen_fit(ds, NULL, &sp, &e);
    } else if (strcmp(kind, "ogden") == 0) {
        mf_hyper_data d;
        mf_hyper_data_init(&d);
        mf_hyper_options o;
        mf_hyper_options_default(&o);
        o.terms = 2;
        mf_hyper_result r = {0};
        rc = mf_hyper_data_add(&d, ds, &e);
        if (rc == MF_OK)
            rc = mf_hyper_fit(&d, &o, &r, &e);
        mf_hyper_result_clear(&r);
        mf_hyper_data_free(&d);
    }
    if (rc != MF_OK)
        fprintf(stderr, "bench: %s on %zu rows: %s\n", kind, mf_dataset_rows(ds), e.msg);
    return rc != MF_OK;
}

static void rows_scaling(size_t max_rows, const char *only)
{
    static const char *const kinds[] = {"dsc", "tma", "resistivity", "joule", "tensile",
                                        "ogden"};
    for (size_t k = 0; k < sizeof kinds / sizeof kinds[0]; k++) {
        if (only && strcmp(only, kinds[k]) != 0)
            continue;
        /* 10^4, 10^5, ... and max_rows last */
        for (size_t rows = 10000; rows <= max_rows;
             rows = rows < max_rows && rows * 10 > max_rows ? max_rows : rows * 10) {
            gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
            gsl_rng_set(rng, 11);
            mf_dataset *ds = gen_rows(kinds[k], rows, rng);
            gsl_rng_free(rng);
            char label[64], extra[96];
            snprintf(label, sizeof label, "rows_%s_%zu", kinds[k], rows);
            int failed = 0;
            snprintf(extra, sizeof extra, ", \"rows\": %zu", mf_dataset_rows(ds));
            TIME(label, rows < 1000000 ? 2 : 1, failed |= fit_rows(kinds[k], ds), extra);
            if (failed)
                printf("{\"bench\": \"%s_failed\"}\n", label);
            mf_dataset_free(ds);
        }
    }
}

/* What the Python package does for one fit, in C: the kind's options, the
 * set of one file (read from path, or made from the file's columns in
 * memory), the JSON document and the warnings as text, freed -- the floor
 * under matfit.<kind>(...) (bench/python_api.py times the same calls). */
static double api_once(const mf_fitkind *k, const char *path, mf_dataset *from)
{
    void *o = mf_fitkind_opts_alloc(k);
    mf_fitset *s = NULL;
    mf_fitset_alloc(k, o, &path, 1, &s, NULL);
    if (from) {
        size_t nc = 0, nm = mf_dataset_nmeta(from), rows = mf_dataset_rows(from);
        const char *names[16];
        const double *cols[16];
        char *meta[64];
        for (size_t j = 0; j < mf_dataset_ncols(from) && nc < 16; j++)
            if (mf_dataset_col_is_read(from, j)) {
                names[nc] = mf_dataset_colname(from, j);
                cols[nc] = mf_dataset_column(from, names[nc], NULL);
                nc++;
            }
        for (size_t i = 0; i < nm && i < 64; i++) {
            size_t l = strlen(mf_dataset_meta_key(from, i)) + strlen(mf_dataset_meta_value(from, i)) + 2;
            meta[i] = malloc(l);
            snprintf(meta[i], l, "%s=%s", mf_dataset_meta_key(from, i), mf_dataset_meta_value(from, i));
        }
        mf_dataset *ds = NULL;
        mf_dataset_from_arrays("<arrays>", mf_dataset_kind(from), (const char *const *)meta,
                               nm < 64 ? nm : 64, names, cols, nc, rows, &ds, NULL);
        for (size_t i = 0; i < nm && i < 64; i++)
            free(meta[i]);
        mf_fitset_fit_dataset(s, 0, ds);
    } else
        mf_fitset_run_file(s, 0, NULL);
    int rc = mf_fitset_finish(s, 0, 1);
    free(mf_json_text(mf_fitset_json(s)));
    free(mf_json_text(mf_fitset_warnings_json(s)));
    mf_fitset_free(s);
    mf_fitkind_opts_free(k, o);
    return rc;
}

/* One diagnosis of the Joule recording ds with options o, its verdict
 * into verdict (may be NULL). */
static void diagnose_once(mf_dataset *ds, const mf_diag_options *o, char *verdict, size_t n)
{
    mf_diag_joule *j = NULL;
    mf_diag_model m;
    mf_diag_result *r = NULL;
    mf_diag_joule_alloc(ds, NULL, 0, &j, &m, NULL);
    mf_diagnose(&m, o, &r, NULL);
    if (verdict)
        snprintf(verdict, n, "%s", r ? r->verdict : "failed");
    mf_diag_result_free(r);
    mf_diag_joule_free(j);
}

static void diagnose_full(void)
{
    /* the whole diagnosis of a recording with a mismatch: two
     * effects at once (a two-pole probe and a heat-capacity step, physics the
     * registry only approximates), the second-mechanism search and the
     * detection limits (the defaults); and of a clean one */
    for (int run = 0; run < 3; run++) {
        /* clean and a pair at ~1000 samples, the pair at ~5000 (issue: a
         * 5000-sample diagnosis with the pair search and the limits) */
        int pair = run > 0, mult = run == 2 ? 5 : 1;
        struct synth_concealed c;
        memset(&c, 0, sizeof c);
        synth_joule_default(&c.base);
        c.base.dt = 0.26 / mult;
        if (pair) {
            c.effect = SYN_LAG;
            c.strength = 0.9;
            c.effect2 = SYN_CSTEP;
            c.strength2 = 0.8;
        }
        gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
        gsl_rng_set(rng, 11);
        char *buf;
        size_t len;
        FILE *fp = open_memstream(&buf, &len);
        synth_concealed(fp, &c, rng, NULL, NULL);
        fclose(fp);
        gsl_rng_free(rng);
        mf_dataset *ds = NULL;
        mf_dataset_read_mem("full.csv", buf, len, 0, &ds, NULL);
        free(buf);
        char extra[160], verdict[80];
        mf_diag_options all;
        mf_diag_options_default(&all);
        all.threads = 2; /* as matfit diagnose runs it */
        diagnose_once(ds, &all, verdict, sizeof verdict);
        snprintf(extra, sizeof extra, ", \"samples\": %zu, \"verdict\": \"%s\"",
                 mf_dataset_rows(ds), verdict);
        TIME(run == 2 ? "diagnose_full_pair_5000" : pair ? "diagnose_full_pair"
                                                          : "diagnose_full_clean",
             3, diagnose_once(ds, &all, NULL, 0), extra);
        mf_dataset_free(ds);
    }
}

int main(int argc, char **argv)
{
    gsl_set_error_handler_off();
    if (argc > 3 && strcmp(argv[1], "api") == 0) {
        /* bench api FILE KIND: one fit through the calls the Python
         * package makes, from the file and from its columns in memory */
        const mf_fitkind *k = mf_fitkind_find(argv[3]);
        mf_dataset *from = read_or_die(argv[2]);
        char label[64];
        int bad = 0;
        for (int w = 0; w < 5; w++)
            bad |= api_once(k, argv[2], NULL) != MF_OK;
        snprintf(label, sizeof label, "api_%s_c_path", argv[3]);
        TIME(label, 51, bad |= api_once(k, argv[2], NULL) != MF_OK, "");
        snprintf(label, sizeof label, "api_%s_c_arrays", argv[3]);
        TIME(label, 51, bad |= api_once(k, argv[2], from) != MF_OK, "");
        mf_dataset_free(from);
        return bad;
    }
    if (argc > 1 && strcmp(argv[1], "diagnose") == 0) {
        /* bench diagnose: only the whole diagnosis of 1000 samples */
        diagnose_full();
        return 0;
    }
    if (argc == 5 && strcmp(argv[1], "write") == 0) {
        /* bench write KIND ROWS FILE: the rows benchmark's recording as a
         * file, for the whole-process comparison with numpy/SciPy */
        gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
        gsl_rng_set(rng, 20261222);
        FILE *fp = fopen(argv[4], "w");
        if (!fp) {
            perror(argv[4]);
            return 1;
        }
        synth_rows(fp, argv[2], (size_t)strtod(argv[3], NULL), rng);
        gsl_rng_free(rng);
        return fclose(fp) != 0;
    }
    if (argc > 1 && strcmp(argv[1], "rows") == 0) {
        /* bench rows [MAX [KIND]]: only the scaling in rows (default 5e6) */
        rows_scaling(argc > 2 ? (size_t)strtod(argv[2], NULL) : 5000000,
                     argc > 3 ? argv[3] : NULL);
        return 0;
    }
    const char *ref = argc > 1 ? argv[1] : "datasets/cpla-ref";
    const char *treloar = argc > 2 ? argv[2] : "../shared/external/treloar";
    char path[1024];
    int reps = 9;

    /* E(T) on the reference specimens' moduli */
    {
        struct et e = {.n = 0};
        static const int temps[10] = {25, 35, 45, 50, 55, 60, 65, 70, 75, 80};
        for (int t = 0; t < 10; t++)
            for (int k = 1; k <= 5; k++) {
                snprintf(path, sizeof path, "%s/tensile/tensile_%02dC_%d.csv", ref, temps[t], k);
                mf_dataset *ds = read_or_die(path);
                mf_specimen sp;
                mf_specimen_fit(ds, NULL, &sp, NULL);
                e.T[e.n] = sp.temperature_C;
                e.E[e.n++] = sp.modulus_Pa;
                mf_dataset_free(ds);
            }
        FILE *f = fopen("build/bench/et.csv", "w");
        for (size_t i = 0; f && i < e.n; i++)
            fprintf(f, "%.17g,%.17g\n", e.T[i], e.E[i]);
        if (f)
            fclose(f);
        mf_lsq_param par[4] = {mf_lsq_par("E_glassy", "Pa", 1e9), mf_lsq_par("E_rubbery", "Pa", 1e7),
                               mf_lsq_par("T_m", "degC", 55), mf_lsq_par("s", "1", 50)};
        mf_lsq_problem pb = {.n = e.n, .np = 4, .params = par, .f = et_resid, .data = &e};
        mf_lsq_result *res = mf_lsq_result_alloc(e.n, 4);
        const char *nm[4] = {"E_glassy", "E_rubbery", "T_m", "s"};
        TIME("et_logistic", reps, mf_lsq_fit(&pb, NULL, res, NULL), pjson(nm, res->value, 4));
        mf_lsq_result_free(res);
    }
    /* TMA segmented (blended) fit */
    {
        snprintf(path, sizeof path, "%s/tma.csv", ref);
        mf_dataset *ds = read_or_die(path);
        double L0;
        mf_dataset_meta_number(ds, "initial_height_mm", &L0, NULL);
        size_t n = mf_dataset_rows(ds);
        const double *T = mf_dataset_column(ds, "temperature_C", NULL);
        const double *dl = mf_dataset_column(ds, "dimension_change_um", NULL);
        struct tmadata t = {T, malloc(n * sizeof(double)), n};
        FILE *f = fopen("build/bench/tma.csv", "w");
        for (size_t i = 0; i < n; i++) {
            t.eps[i] = dl[i] * 1e-3 / L0;
            if (f)
                fprintf(f, "%.17g,%.17g\n", T[i], t.eps[i]);
        }
        if (f)
            fclose(f);
        mf_lsq_param par[5] = {mf_lsq_par("eps_break", "1", 0.005), mf_lsq_par("cte_below", "1/K", 1.5e-4),
                               mf_lsq_par("cte_above", "1/K", 4e-4), mf_lsq_par("T_break", "degC", 52),
                               mf_lsq_par("width", "K", 1.0)};
        mf_lsq_problem pb = {.n = n, .np = 5, .params = par, .f = tma_resid, .df = tma_jac,
                             .data = &t};
        mf_lsq_result *res = mf_lsq_result_alloc(n, 5);
        const char *nm[5] = {"eps_break", "cte_below", "cte_above", "T_break", "width"};
        TIME("tma_segmented", reps, mf_lsq_fit(&pb, NULL, res, NULL), pjson(nm, res->value, 5));
        mf_lsq_result_free(res);
        free(t.eps);
        mf_dataset_free(ds);
    }
    /* Ogden N = 2 and 3 on Treloar (joint): matfit's own global method */
    {
        mf_hyper_data d;
        mf_hyper_data_init(&d);
        static const char *files[3] = {"treloar_uniaxial.csv", "treloar_equibiaxial.csv",
                                       "treloar_planar.csv"};
        int have = 1;
        for (int k = 0; k < 3; k++) {
            snprintf(path, sizeof path, "%s/%s", treloar, files[k]);
            mf_dataset *ds = NULL;
            if (mf_dataset_read(path, 0, &ds, NULL) != MF_OK) {
                have = 0;
                break;
            }
            mf_hyper_data_add(&d, ds, NULL);
            mf_dataset_free(ds);
        }
        for (int N = 2; have && N <= 3; N++) {
            mf_hyper_options o;
            mf_hyper_options_default(&o);
            o.terms = N;
            mf_hyper_result r = {0};
            char label[32];
            snprintf(label, sizeof label, "ogden%d_treloar", N);
            TIME(label, 5, (mf_hyper_result_clear(&r), mf_hyper_fit(&d, &o, &r, NULL)), "");
            double mu[3], al[3];
            for (int k = 0; k < N; k++) {
                mu[k] = r.ogden[N - 1].p[2 * k];
                al[k] = r.ogden[N - 1].p[2 * k + 1];
            }
            printf("{\"bench\": \"%s_result\", \"relative_rms\": %.10g, \"mu0_Pa\": %.10g}\n",
                   label, mf_hyper_rel_rms(&d, N, mu, al, NULL), r.ogden[N - 1].mu0);
        }
        /* the same fit the SciPy side makes: 20 Levenberg–Marquardt starts
         * drawn from one generator both sides implement (splitmix64), the
         * same local budget (2000 residual evaluations each), relative
         * residuals, the best cost kept */
        for (int N = 2; have && N <= 3; N++) {
            struct ogj oj = {&d, N};
            char label[40];
            snprintf(label, sizeof label, "ogden%d_treloar_lm20", N);
            double best = HUGE_VAL;
            TIME(label, 3, best = ogden_lm20(&oj), "");
            printf("{\"bench\": \"%s_result\", \"relative_rms\": %.10g}\n", label,
                   sqrt(best / (double)d.n));
        }
        mf_hyper_data_free(&d);
    }
    /* Joule ODE fit (Eq. 2) */
    {
        snprintf(path, sizeof path, "%s/joule_50mA_1.csv", ref);
        mf_dataset *ds = read_or_die(path);
        mf_joule_result *r = NULL;
        mf_joule_options o;
        mf_joule_options_default(&o);
        o.n_starts = 1;
        TIME("joule_fit", reps, (mf_joule_result_free(r), mf_joule_fit(ds, &o, &r, NULL)), "");
        const char *nm[4] = {"C", "H", "Ta", "T0"};
        printf("{\"bench\": \"joule_fit_result\"%s}\n", pjson(nm, r->lsq->value, 4));
        mf_joule_result_free(r);
        mf_dataset_free(ds);
    }
    /* scaling: the Joule fit and the diagnosis on 1x .. 8x the length (the
     * verdict's steps; the detection limits are timed apart) */
    static const mf_diag_options bo_nolim = {
        .pairs = 1, .empirical = 1, .limits = 0, .replicates = 32, .seed = 1, .threads = 1};
    for (int mult = 1; mult <= 8; mult *= 2) {
        struct synth_joule p;
        synth_joule_default(&p);
        p.dt = 0.26 / mult; /* ~1000 samples at 1x */
        gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
        gsl_rng_set(rng, 7);
        char *buf;
        size_t len;
        FILE *fp = open_memstream(&buf, &len);
        synth_joule(fp, &p, rng, NULL);
        fclose(fp);
        gsl_rng_free(rng);
        mf_dataset *ds = NULL;
        mf_dataset_read_mem("scale.csv", buf, len, 0, &ds, NULL);
        free(buf);
        size_t n = mf_dataset_rows(ds);
        char label[64], extra[64];
        snprintf(extra, sizeof extra, ", \"samples\": %zu", n);
        snprintf(label, sizeof label, "joule_fit_x%d", mult);
        mf_joule_options o;
        mf_joule_options_default(&o);
        o.n_starts = 1;
        mf_joule_result *jr = NULL;
        TIME(label, 3, (mf_joule_result_free(jr), jr = NULL, mf_joule_fit(ds, &o, &jr, NULL)), extra);
        mf_joule_result_free(jr);
        snprintf(label, sizeof label, "diagnose_x%d", mult);
        TIME(label, 3, diagnose_once(ds, &bo_nolim, NULL, 0), extra);
        mf_dataset_free(ds);
    }
    diagnose_full();
    /* scaling: tensile specimens, 10, 100, 1000 */
    for (int count = 10; count <= 1000; count *= 10) {
        struct synth_tensile p;
        synth_tensile_default(&p);
        p.sample_hz = 100; /* ~5000 rows a specimen */
        p.strain_end = 0.05;
        gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
        gsl_rng_set(rng, 9);
        char *buf;
        size_t len;
        FILE *fp = open_memstream(&buf, &len);
        synth_tensile(fp, &p, rng);
        fclose(fp);
        gsl_rng_free(rng);
        mf_dataset *ds = NULL;
        mf_dataset_read_mem("t.csv", buf, len, 0, &ds, NULL);
        char label[64], extra[64];
        snprintf(label, sizeof label, "tensile_x%d", count);
        snprintf(extra, sizeof extra, ", \"rows_each\": %zu", mf_dataset_rows(ds));
        TIME(label, 3,
             for (int k = 0; k < count; k++) {
                 mf_dataset *d2 = NULL;
                 mf_dataset_read_mem("t.csv", buf, len, 0, &d2, NULL);
                 mf_specimen sp;
                 mf_specimen_fit(d2, NULL, &sp, NULL);
                 mf_dataset_free(d2);
             },
             extra);
        free(buf);
        mf_dataset_free(ds);
    }
    return 0;
}
