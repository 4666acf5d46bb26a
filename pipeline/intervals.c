/* 95 % intervals of the actuator model's predictions from the parameter
 * file's uncertainties (include/matfit/predict.h: mf_predict_intervals).
 *
 * The model's uncertain inputs are blocks: each fitted function's
 * parameters with their covariance (E(T), resistivity(T), the silicone's
 * Ogden terms), each scalar with its standard error (c, h, Tg, the shear
 * modulus, the conductivity where fitted); inputs without one (assumed,
 * or a density given as a constant) are held; so are the made dimensions
 * the geometry holds exact (se 0), the others are one block each.  A block's covariance C is
 * factored as C = L Lᵀ by its eigenvectors (L = V √Λ, negative eigenvalues
 * of a nearly singular covariance clipped to zero), so that correlated
 * parameters move together:
 *   - linearisation (GUM, JCGM 100:2008 §5): every output's variance is
 *     Σ_k ((f(θ + L_k) − f(θ − L_k)) / 2)², a central difference one
 *     standard deviation wide along each column L_k (a secant, so that an
 *     output on an output grid, the time to Tg, is not differentiated
 *     below its resolution); interval ±1.96 σ;
 *   - Monte Carlo (JCGM 101:2008): θ = θ̂ + L z, z ~ N(0, I) from a seeded
 *     generator, the model run per draw, the 2.5 and 97.5 percentiles.
 * Blocks are independent of each other (different tests). */
#include "matfit/predict.h"

#include <gsl/gsl_eigen.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <gsl/gsl_sort.h>
#include <gsl/gsl_statistics_double.h>
#include <assert.h>
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "matfit/constants.h"
#include "matfit/guard.h"
#include "kind.h"

/* The most parameters one block has (a form's, MF_FORM_MAXP). */
#define MAXB MF_FORM_MAXP
/* The most blocks: E, resistivity, c, h, Tg, the conductivity, the
 * silicone (or its shear modulus), its strength and stretch at break, the
 * bond's strength: 10; then the made dimensions with a standard error
 * (mf_actuator_uncertain); gather_inputs asserts it holds. */
#define MAXBLOCKS (12 + MF_ACTUATOR_NSE)

struct block {
    const char *name;      /* the parameter file's quantity */
    size_t n;
    double *x[MAXB];       /* into the working materials */
    double x0[MAXB];
    double L[MAXB * MAXB]; /* columns: C = L Lᵀ */
};

/* E(T)'s other forms (the modulus fit's details.forms): their Akaike
 * weights and values; the model-selection part of the uncertainty. */
#define MAXFORMS 4
struct form {
    char name[32];
    double weight, value[MF_FORM_MAXP];
    double L[MAXB * MAXB]; /* its own covariance's factor (zero: none) */
    size_t npar;
};

struct inputs {
    mf_materials m;        /* the working copies the blocks point into */
    mf_actuator act;
    size_t nb;
    struct block b[MAXBLOCKS];
    int ogden;             /* mu0 follows the Ogden terms */
    size_t nforms;         /* E(T)'s forms other than the file's, weight > 0 */
    size_t e_block;        /* E's block (nb: none): its draws move a form too */
    struct form forms[MAXFORMS];
    double best_weight;    /* the file's form's */
};

/* L of a covariance (n × n, row-major) by its eigenvectors; MF_ENOMEM. */
static int factor(const double *C, size_t n, double *L)
{
    gsl_matrix *A = gsl_matrix_alloc(n, n), *V = gsl_matrix_alloc(n, n);
    gsl_vector *ev = gsl_vector_alloc(n);
    gsl_eigen_symmv_workspace *w = gsl_eigen_symmv_alloc(n);
    int rc = A && V && ev && w ? MF_OK : MF_ENOMEM;
    if (rc == MF_OK) {
        for (size_t i = 0; i < n; i++)
            for (size_t j = 0; j < n; j++)
                gsl_matrix_set(A, i, j, 0.5 * (C[i * n + j] + C[j * n + i]));
        if (gsl_eigen_symmv(A, ev, V, w) != GSL_SUCCESS)
            rc = MF_EINPUT;
        for (size_t k = 0; rc == MF_OK && k < n; k++) {
            double s = sqrt(fmax(gsl_vector_get(ev, k), 0));
            for (size_t i = 0; i < n; i++)
                L[i * n + k] = gsl_matrix_get(V, i, k) * s;
        }
    }
    gsl_eigen_symmv_free(w);
    gsl_vector_free(ev);
    gsl_matrix_free(V);
    gsl_matrix_free(A);
    return rc;
}

/* A function quantity's parameters as a block (its covariance, or its
 * standard errors where the file holds none). */
static int add_function(struct inputs *in, const char *name, mf_function *fn)
{
    if (in->nb == MAXBLOCKS || fn->npar == 0 || fn->npar > MAXB)
        return MF_OK;
    struct block *b = &in->b[in->nb];
    double C[MAXB * MAXB] = {0};
    int any = 0;
    for (size_t i = 0; i < fn->npar; i++)
        for (size_t j = 0; j < fn->npar; j++) {
            double c = fn->has_cov ? fn->cov[i * fn->npar + j]
                       : i == j    ? fn->se[i] * fn->se[i]
                                   : 0;
            C[i * fn->npar + j] = isfinite(c) ? c : 0;
            any |= i == j && C[i * fn->npar + j] > 0;
        }
    if (!any)
        return MF_OK;
    b->name = name;
    b->n = fn->npar;
    for (size_t i = 0; i < fn->npar; i++) {
        b->x[i] = &fn->value[i];
        b->x0[i] = fn->value[i];
    }
    int rc = factor(C, b->n, b->L);
    if (rc == MF_OK)
        in->nb++;
    return rc == MF_EINPUT ? MF_OK : rc;
}

static void add_scalar(struct inputs *in, const mf_params *P, const char *name, double *x)
{
    mf_quantity q;
    if (in->nb == MAXBLOCKS || mf_params_get(P, name, &q, NULL) != MF_OK || q.is_function ||
        !(q.se > 0) || !isfinite(q.se))
        return;
    struct block *b = &in->b[in->nb++];
    b->name = name;
    b->n = 1;
    b->x[0] = x;
    b->x0[0] = *x;
    b->L[0] = q.se;
}

/* The model's uncertain inputs from P, pointing into in->m (a copy of m);
 * the silicone as the model uses it: the Ogden terms for the nonlinear
 * section balance, the initial shear modulus (its own quantity and
 * standard error) for the linearised one.
 * Inputs:  P the parameter file; m, a the estimate's materials and actuator;
 *          nonlinear 1 for the Ogden section balance
 * Outputs: *in the blocks (materials, made dimensions), E(T)'s other forms
 * Returns: MF_OK or MF_ENOMEM (a covariance's factor). */
static int gather_inputs(const mf_params *P, const mf_materials *m, const mf_actuator *a,
                         int nonlinear, struct inputs *in)
{
    memset(in, 0, sizeof *in);
    in->m = *m;
    in->act = *a;
    int rc;
    if ((rc = add_function(in, "E", &in->m.E.fn)) != MF_OK ||
        (rc = add_function(in, "resistivity", &in->m.rho.fn)) != MF_OK)
        return rc;
    add_scalar(in, P, "specific_heat", &in->m.c_cpla);
    add_scalar(in, P, "h", &in->m.h);
    add_scalar(in, P, "tg_dsc", &in->m.tg_C);
    add_scalar(in, P, "conductivity", &in->m.k_cpla);
    /* the payload's silicone and bond criteria, where the file has them */
    add_scalar(in, P, "silicone_strength", &in->m.sil_strength);
    add_scalar(in, P, "silicone_break_stretch", &in->m.sil_break_stretch);
    add_scalar(in, P, "bond_strength", &in->m.bond_strength);
    /* the silicone: the Ogden terms (μ₁, α₁, μ₂, α₂, ...) as the model
     * holds them, or the shear modulus */
    mf_quantity q;
    if (nonlinear && in->m.ogden_N > 0 && mf_params_get(P, "silicone", &q, NULL) == MF_OK &&
        q.is_function && q.fn.npar == 2 * (size_t)in->m.ogden_N && in->nb < MAXBLOCKS) {
        size_t before = in->nb;
        /* the block is made from the file's function (its covariance),
         * then pointed at the model's own terms */
        if ((rc = add_function(in, "silicone", &q.fn)) != MF_OK)
            return rc;
        if (in->nb > before) {
            struct block *b = &in->b[in->nb - 1];
            for (int k = 0; k < in->m.ogden_N; k++) {
                b->x[2 * k] = &in->m.ogden_mu[k];
                b->x[2 * k + 1] = &in->m.ogden_alpha[k];
            }
            in->ogden = 1;
        }
    } else {
        add_scalar(in, P, "shear_modulus", &in->m.mu0);
    }
    /* E(T)'s other forms with their weights (model selection) */
    in->e_block = in->nb;
    for (size_t b = 0; b < in->nb; b++)
        if (strcmp(in->b[b].name, "E") == 0)
            in->e_block = b;
    json_t *det = mf_params_details(P, "E");
    size_t i;
    json_t *f;
    json_array_foreach(json_object_get(det, "forms"), i, f)
    {
        const char *nm = json_string_value(json_object_get(f, "form"));
        double w = json_number_value(json_object_get(f, "weight"));
        json_t *vals = json_object_get(f, "values");
        if (!nm || !(w > 0) || json_array_size(vals) != in->m.E.fn.npar)
            continue;
        if (strcmp(nm, in->m.E.fn.form) == 0) {
            in->best_weight = w;
            continue;
        }
        if (in->nforms == MAXFORMS || w < 1e-6) /* a form the data rule out adds nothing */
            continue;
        struct form *F = &in->forms[in->nforms++];
        snprintf(F->name, sizeof F->name, "%s", nm);
        F->weight = w;
        F->npar = json_array_size(vals);
        for (size_t k = 0; k < F->npar; k++)
            F->value[k] = json_number_value(json_array_get(vals, k));
        json_t *cov = json_object_get(f, "cov");
        double C[MAXB * MAXB] = {0};
        if (json_array_size(cov) == F->npar * F->npar) {
            for (size_t k = 0; k < F->npar * F->npar; k++)
                C[k] = json_number_value(json_array_get(cov, k));
            if (factor(C, F->npar, F->L) != MF_OK)
                memset(F->L, 0, sizeof F->L);
        }
    }
    json_decref(det);
    if (!(in->best_weight > 0)) /* a file without its own form's weight: none */
        in->nforms = 0;
    /* the made dimensions: printed, poured (docs/ACTUATOR.md, "Uncertainty") */
    for (size_t k = 0; k < MF_ACTUATOR_NSE; k++) {
        const char *name;
        size_t off;
        if (mf_actuator_uncertain(k, &name, &off) != MF_OK || !(a->se[k] > 0))
            continue;
        struct block *b = &in->b[in->nb++];
        b->name = name;
        b->n = 1;
        b->x[0] = (double *)((char *)&in->act + off);
        b->x0[0] = *b->x[0];
        b->L[0] = a->se[k];
    }
    assert(in->nb <= MAXBLOCKS); /* every input found room */
    return MF_OK;
}

/* Sets every block's inputs to θ̂ + Σ_k s[b][k] L_k (s NULL: the
 * estimate θ̂), and the shear modulus that follows the Ogden terms. */
static void set_inputs(struct inputs *in, double (*s)[MAXB])
{
    for (size_t j = 0; j < in->nb; j++) {
        struct block *b = &in->b[j];
        for (size_t i = 0; i < b->n; i++) {
            double v = b->x0[i];
            for (size_t k = 0; s && k < b->n; k++)
                v += b->L[i * b->n + k] * s[j][k];
            *b->x[i] = v;
        }
    }
    if (in->ogden) {
        in->m.mu0 = 0;
        for (int k = 0; k < in->m.ogden_N; k++)
            in->m.mu0 += 0.5 * in->m.ogden_mu[k] * in->m.ogden_alpha[k];
    }
}

/* ---- the outputs of a prediction, as numbers ---------------------------
 * heating: steady_C, surface_C, steady_current_A, steady_power_W,
 *          time_to_tg_s, cooling_time_s, then per step of its history
 *          each of heating_series (a sweep: each row's cooling time);
 * bending: hinge_temperature_C, then per row the nh joints, tip x, y,
 *          angle (ROW(L) each); lock: the active and locked joints,
 *          max_payload_g;
 * transient: max_hinge_C, time_to_tg_s, the nh locked joints, then per
 *          step each of transient_series and each joint's.
 * bending with --compare: then per row of the comparison its three
 * predicted joints (a recording's, MF_HINGES).
 * The layout's nh: the actuator's hinges.
 * The layout's nt: the steps of the estimate's history (its document's
 * time_s); a run at other inputs that ends sooner (--stop-at-tg) leaves
 * the rest NAN; nc: the comparison's rows, their pressure and hinge set
 * (from the document). */

struct layout {
    size_t nt, nc;
    double *cmp_Pa;
    unsigned *cmp_set;
    size_t nh;
};
#define ROW(L) ((L)->nh + 3)

static const char *const heating_series[] = {"temperature_C", "silicone_C", "current_A"};
#define HEATING_SERIES (sizeof heating_series / sizeof heating_series[0])
static const char *const transient_series[] = {"current_A", "hinge_C", "E_hinge_Pa"};
/* the fixed series, then each joint's (jointK_deg) */
#define TRANSIENT_FIXED (sizeof transient_series / sizeof transient_series[0])
#define TRANSIENT_SERIES(L) (TRANSIENT_FIXED + (L)->nh)
#define TRANSIENT_SCALARS(L) (2 + (L)->nh)

static size_t count_outputs(const mf_predict_options *o, const struct layout *L)
{
    size_t nt = L->nt;
    if (o->what == MF_PREDICT_HEATING) {
        if (!o->sweep)
            return 6 + HEATING_SERIES * nt;
        size_t n = 0;
        for (double t = o->sweep_mm[0]; t <= o->sweep_mm[1] + 1e-9; t += o->sweep_mm[2])
            n++;
        return n;
    }
    if (o->what == MF_PREDICT_BENDING)
        return 1 + ROW(L) * o->na * o->np + MF_HINGES * L->nc;
    if (o->what == MF_PREDICT_TRANSIENT)
        return TRANSIENT_SCALARS(L) + TRANSIENT_SERIES(L) * nt;
    return 2 * L->nh + 1;
}

/* Copies up to nt steps of each history into y (series after series). */
static void histories(double *y, size_t nt, const double *const *src, size_t ns, size_t n)
{
    for (size_t s = 0; s < ns; s++)
        memcpy(y + s * nt, src[s], (n < nt ? n : nt) * sizeof *y);
}

/* Runs the model at in->m into y (NAN where an output is not defined or
 * the model fails at these inputs).
 * Inputs:  in the sampled inputs; a0 the actuator; Lo the outputs' layout
 * Outputs: y[ny]
 * Returns: nothing. */
static void run_outputs(const struct inputs *in, const mf_predict_options *o, double *y,
                        size_t ny, const struct layout *Lo)
{
    const mf_actuator *a0 = &in->act; /* the sampled dimensions */
    size_t nt = Lo->nt;
    const mf_materials *m = &in->m;
    for (size_t i = 0; i < ny; i++)
        y[i] = NAN;
    if (o->what == MF_PREDICT_HEATING) {
        mf_hinge_geom g;
        mf_predict_geometry(a0, o, &g);
        if (o->sweep) {
            size_t k = 0;
            for (double t = o->sweep_mm[0]; k < ny && t <= o->sweep_mm[1] + 1e-9;
                 t += o->sweep_mm[2], k++) {
                g.t_mm = t;
                mf_heating_result *r = NULL;
                if (mf_heating_run(m, a0, &g, &mf_predict_sweep_drive, &r, NULL) == MF_OK)
                    y[k] = r->cooling_time_s;
                mf_heating_result_free(r);
            }
            return;
        }
        mf_heating_result *r = NULL;
        if (mf_heating_run(m, a0, &g, &o->ho, &r, NULL) == MF_OK) {
            double v[6] = {r->steady_C,       r->steady_surface_C, r->steady_current_A,
                           r->steady_power_W, r->time_to_tg_s,     r->cooling_time_s};
            memcpy(y, v, sizeof v);
            const double *src[HEATING_SERIES] = {r->T, r->Ts, r->I};
            histories(y + 6, nt, src, HEATING_SERIES, r->n);
        }
        mf_heating_result_free(r);
        return;
    }
    if (o->what == MF_PREDICT_BENDING) {
        mf_bending_options bo;
        if (mf_predict_hinge_drives(m, a0, o, &bo, NULL) != MF_OK)
            return; /* a drive per hinge with no steady state at these inputs */
        y[0] = mf_hinge_temperature(m, a0, &o->bo);
        bo.hinge_T_C = y[0]; /* the heating model once per draw, not per row */
        size_t k = 1;
        for (size_t i = 0; i < o->na; i++)
            for (size_t q = 0; q < o->np; q++, k += ROW(Lo)) {
                mf_bending_row row;
                if (isfinite(y[0]) &&
                    mf_bending_predict(m, a0, &bo, o->pressure[q] * o->unit_Pa, o->active[i],
                                       &row, NULL) == MF_OK) {
                    for (size_t j = 0; j < Lo->nh; j++)
                        y[k + j] = row.joint_deg[j];
                    y[k + Lo->nh] = row.tip_x_mm;
                    y[k + Lo->nh + 1] = row.tip_y_mm;
                    y[k + Lo->nh + 2] = row.tip_angle_deg;
                }
            }
        for (size_t c = 0; c < Lo->nc; c++, k += MF_HINGES) {
            mf_bending_row row;
            if (isfinite(y[0]) && mf_bending_predict(m, a0, &bo, Lo->cmp_Pa[c], Lo->cmp_set[c],
                                                     &row, NULL) == MF_OK)
                memcpy(y + k, row.joint_deg, MF_HINGES * sizeof *y);
        }
        return;
    }
    if (o->what == MF_PREDICT_TRANSIENT) {
        mf_transient_options to = {o->ho, o->pressure[0] * o->unit_Pa, o->active[0],
                                   o->release_s};
        mf_transient_result *r = NULL;
        if ((o->ndrive ? mf_transient_run_each(m, a0, &o->bo, &to, o->drive_each, o->ndrive,
                                               &r, NULL)
                       : mf_transient_run(m, a0, &o->bo, &to, &r, NULL)) == MF_OK) {
            y[0] = r->max_T;
            y[1] = r->time_to_tg_s;
            memcpy(y + 2, r->locked_deg, Lo->nh * sizeof *y);
            const double *src[TRANSIENT_FIXED + MF_HINGES_MAX] = {r->I, r->T, r->E};
            for (size_t j = 0; j < Lo->nh; j++)
                src[TRANSIENT_FIXED + j] = r->joint[j];
            histories(y + TRANSIENT_SCALARS(Lo), nt, src, TRANSIENT_SERIES(Lo), r->n);
        }
        mf_transient_result_free(r);
        return;
    }
    mf_actuator a;
    mf_predict_lock_actuator(a0, o, &a);
    mf_lock_result r;
    mf_bending_options hb;
    if (mf_predict_hinge_drives(m, &a, o, &hb, NULL) == MF_OK &&
        mf_lock_predict(m, &a, &hb, o->pressure[0] * o->unit_Pa, o->active[0], &r, NULL) ==
        MF_OK) {
        for (size_t j = 0; j < Lo->nh; j++) {
            y[j] = r.active_deg[j];
            y[Lo->nh + j] = r.locked_deg[j];
        }
        y[2 * Lo->nh] = mf_lock_payload(&r, o->active_state, NULL, NULL);
    }
}

/* ---- the intervals into the document ---------------------------------- */

static json_t *pair(double lo, double hi)
{
    if (!isfinite(lo) || !isfinite(hi))
        return json_null();
    return json_pack("[f, f]", lo, hi);
}

static void put(json_t *obj, const char *key, const double *lo, const double *hi, size_t i)
{
    char k[64];
    snprintf(k, sizeof k, "%s_ci95", key);
    json_object_set_new(obj, k, pair(lo[i], hi[i]));
}

static void put_array(json_t *obj, const char *key, const double *lo, const double *hi,
                      size_t i, size_t n)
{
    char k[64];
    snprintf(k, sizeof k, "%s_ci95", key);
    json_t *a = json_array();
    for (size_t j = 0; j < n; j++)
        json_array_append_new(a, pair(lo[i + j], hi[i + j]));
    json_object_set_new(obj, k, a);
}

static void annotate(json_t *doc, const mf_predict_options *o, const double *lo,
                     const double *hi, const struct layout *L)
{
    size_t nt = L->nt;
    if (o->what == MF_PREDICT_HEATING && o->sweep) {
        size_t i;
        json_t *row;
        json_array_foreach(json_object_get(doc, "rows"), i, row)
            put(row, "cooling_time_s", lo, hi, i);
        return;
    }
    if (o->what == MF_PREDICT_HEATING) {
        static const char *const keys[6] = {"steady_C",       "surface_C",
                                            "steady_current_A", "steady_power_W",
                                            "time_to_tg_s",   "cooling_time_s"};
        for (size_t i = 0; i < 6; i++)
            put(doc, keys[i], lo, hi, i);
        for (size_t s = 0; s < HEATING_SERIES; s++)
            put_array(doc, heating_series[s], lo, hi, 6 + s * nt, nt);
        return;
    }
    if (o->what == MF_PREDICT_TRANSIENT) {
        put(doc, "max_hinge_C", lo, hi, 0);
        put(doc, "time_to_tg_s", lo, hi, 1);
        put_array(doc, "locked_joint_deg", lo, hi, 2, L->nh);
        for (size_t s = 0; s < TRANSIENT_SERIES(L); s++) {
            char key[32];
            if (s < TRANSIENT_FIXED)
                snprintf(key, sizeof key, "%s", transient_series[s]);
            else
                snprintf(key, sizeof key, "joint%zu_deg", s - TRANSIENT_FIXED + 1);
            put_array(doc, key, lo, hi, TRANSIENT_SCALARS(L) + s * nt, nt);
        }
        return;
    }
    if (o->what == MF_PREDICT_BENDING) {
        put(doc, "hinge_temperature_C", lo, hi, 0);
        size_t i;
        json_t *row;
        json_array_foreach(json_object_get(doc, "rows"), i, row)
        {
            size_t k = 1 + ROW(L) * i;
            put_array(row, "joint_deg", lo, hi, k, L->nh);
            put(row, "tip_x_mm", lo, hi, k + L->nh);
            put(row, "tip_y_mm", lo, hi, k + L->nh + 1);
            put(row, "tip_angle_deg", lo, hi, k + L->nh + 2);
        }
        size_t k = 1 + ROW(L) * o->na * o->np;
        json_array_foreach(json_object_get(json_object_get(doc, "comparison"), "rows"), i, row)
        {
            if (i < L->nc)
                put_array(row, "predicted_deg", lo, hi, k + MF_HINGES * i, MF_HINGES);
        }
        return;
    }
    put_array(doc, "active_joint_deg", lo, hi, 0, L->nh);
    put_array(doc, "locked_joint_deg", lo, hi, L->nh, L->nh);
    put(doc, "max_payload_g", lo, hi, 2 * L->nh);
}

/* E(T) as another form, at its estimate moved by its own covariance's
 * factor along z (NULL: at its estimate). */
static void other_form(struct inputs *in, const struct form *F, const double *z)
{
    mf_function *fn = &in->m.E.fn;
    snprintf(fn->form, sizeof fn->form, "%s", F->name);
    for (size_t i = 0; i < F->npar; i++) {
        double v = F->value[i];
        for (size_t k = 0; z && k < F->npar; k++)
            v += F->L[i * F->npar + k] * z[k];
        fn->value[i] = v;
    }
}

/* The other forms' weights together. */
static double total_weight(const struct inputs *in)
{
    double w = 0;
    for (size_t f = 0; f < in->nforms; f++)
        w += in->forms[f].weight;
    return w;
}

/* Linearisation: var_i = Σ over every block column of the half
 * difference squared; lo/hi = y ± 1.96 σ (NAN where an output is
 * undefined at the estimate or at a step); contrib (NULL: not wanted,
 * else [(nb + 1) × ny], zeroed by the caller) each block's part of var_i,
 * the last row E(T)'s other forms'. */
static int linear(struct inputs *in, const mf_predict_options *o, size_t ny,
                  const struct layout *Lo, double *lo, double *hi, double *contrib)
{
    double *y0 = malloc(3 * ny * sizeof *y0), *yp = y0 + ny, *ym = y0 + 2 * ny;
    double *var = calloc(ny, sizeof *var);
    if (!y0 || !var) {
        free(y0);
        free(var);
        return MF_ENOMEM;
    }
    set_inputs(in, NULL);
    run_outputs(in, o, y0, ny, Lo);
    for (size_t b = 0; b < in->nb; b++)
        for (size_t k = 0; k < in->b[b].n; k++) {
            double s[MAXBLOCKS][MAXB] = {{0}};
            s[b][k] = 1;
            set_inputs(in, s);
            run_outputs(in, o, yp, ny, Lo);
            s[b][k] = -1;
            set_inputs(in, s);
            run_outputs(in, o, ym, ny, Lo);
            for (size_t i = 0; i < ny; i++) {
                double d = 0.5 * (yp[i] - ym[i]);
                var[i] += d * d; /* NAN stays NAN */
                if (contrib)
                    contrib[b * ny + i] += d * d;
            }
        }
    /* model selection (Burnham & Anderson 2002, 4.3): each other form of
     * E(T), weighted by its Akaike weight, adds w_f (y_f - y)^2, its
     * prediction's distance from the file's form's; an output a form
     * does not define adds nothing (its interval stays the form's) */
    for (size_t f = 0; f < in->nforms; f++) {
        mf_function keep = in->m.E.fn;
        other_form(in, &in->forms[f], NULL);
        run_outputs(in, o, yp, ny, Lo);
        in->m.E.fn = keep;
        for (size_t i = 0; i < ny; i++) {
            double d = yp[i] - y0[i], v = in->forms[f].weight * d * d;
            if (!isfinite(v))
                continue;
            var[i] += v;
            if (contrib)
                contrib[in->nb * ny + i] += v;
        }
    }
    for (size_t i = 0; i < ny; i++) {
        double sd = sqrt(var[i]);
        lo[i] = y0[i] - 1.959963984540054 * sd;
        hi[i] = y0[i] + 1.959963984540054 * sd;
    }
    set_inputs(in, NULL);
    free(y0);
    free(var);
    return MF_OK;
}

/* The most draws x outputs held at once (64 MB of doubles): a history's
 * outputs beyond it are taken in chunks, the same draws (the generator
 * reseeded) run again for each. */
#define MC_STORE ((size_t)1 << 23)

/* The draws of one block, drawn in order by one generator (so that the
 * results do not depend on how many threads evaluate them): every block's
 * z ~ N(0, I), then the E(T) form's uniform where there are forms. */
#define MC_BLOCK 512
struct mc_draws {
    double z[MC_BLOCK][MAXBLOCKS][MAXB];
    double u[MC_BLOCK];
};

/* One thread's share of a block: draws [a, b) evaluated on its own copy of
 * the inputs, their outputs c0.. into Y (row d0 + q of nc), the draws an
 * output was undefined in counted into bad. */
struct mc_job {
    struct inputs *in;
    const mf_predict_options *o;
    const struct layout *Lo;
    const struct mc_draws *D;
    size_t a, b, d0, c0, nc, ny;
    double *Y, *y;
    size_t bad;
};

static void *mc_run(void *arg)
{
    struct mc_job *j = arg;
    struct inputs *in = j->in;
    MF_GUARD_BEGIN;
    for (size_t q = j->a; q < j->b; q++) {
        set_inputs(in, (double (*)[MAXB])j->D->z[q]);
        /* the draw's E(T) form by the Akaike weights: another form at its
         * own estimate (its parameters' spread is its own fit's, not the
         * file's covariance) */
        mf_function keep = in->m.E.fn;
        if (in->nforms) {
            double u = j->D->u[q] * (in->best_weight + total_weight(in)), c = in->best_weight;
            for (size_t f = 0; f < in->nforms && u >= c; f++) {
                c += in->forms[f].weight;
                if (u < c)
                    other_form(in, &in->forms[f],
                               in->e_block < in->nb ? j->D->z[q][in->e_block] : NULL);
            }
        }
        run_outputs(in, j->o, j->y, j->ny, j->Lo);
        in->m.E.fn = keep;
        int bad = 0;
        for (size_t i = 0; i < j->ny; i++)
            bad |= !isfinite(j->y[i]);
        j->bad += j->c0 == 0 && bad;
        memcpy(j->Y + (j->d0 + q) * j->nc, j->y + j->c0, j->nc * sizeof *j->Y);
    }
    MF_GUARD_END;
    return NULL;
}

/* Monte Carlo: the percentiles of each output over the draws where it is
 * defined; undefined (NAN) where fewer than 95 % of the draws define it.
 * The draws are made in order by one generator, in blocks, and each block
 * evaluated on two threads where in2 is given (a second copy of the
 * inputs): the same draws, so the same intervals, on one core or two.
 * Inputs:  in (and in2, NULL: one thread) the blocks; o the options
 *          (draws, seed, progress); ny, Lo the outputs
 * Outputs: lo, hi [ny]; *failed the draws some output was undefined in
 * Returns: MF_OK or MF_ENOMEM. */
static int monte_carlo(struct inputs *in, struct inputs *in2, const mf_predict_options *o,
                       size_t ny, const struct layout *Lo, double *lo, double *hi,
                       size_t *failed)
{
    size_t nd = o->draws ? o->draws : 1000;
    size_t chunk = MC_STORE / nd ? MC_STORE / nd : 1;
    if (chunk > ny)
        chunk = ny;
    double *Y = malloc(nd * (chunk ? chunk : 1) * sizeof *Y),
           *y = malloc(2 * (ny ? ny : 1) * sizeof *y), *col = malloc(nd * sizeof *col);
    struct mc_draws *D = malloc(sizeof *D);
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    if (!Y || !y || !col || !D || !rng) {
        free(Y);
        free(y);
        free(col);
        free(D);
        gsl_rng_free(rng);
        return MF_ENOMEM;
    }
    *failed = 0;
    size_t nchunks = (ny + chunk - 1) / (chunk ? chunk : 1);
    for (size_t c0 = 0; c0 < ny; c0 += chunk) {
        size_t nc = ny - c0 < chunk ? ny - c0 : chunk;
        gsl_rng_set(rng, o->seed);
        for (size_t d0 = 0; d0 < nd; d0 += MC_BLOCK) {
            size_t nb = nd - d0 < MC_BLOCK ? nd - d0 : MC_BLOCK;
            if (o->progress)
                o->progress(o->progress_ctx, (c0 / chunk) * nd + d0, nchunks * nd,
                            "Monte Carlo draws");
            for (size_t q = 0; q < nb; q++) {
                for (size_t j = 0; j < in->nb; j++)
                    for (size_t k = 0; k < in->b[j].n; k++)
                        D->z[q][j][k] = gsl_ran_ugaussian(rng);
                D->u[q] = in->nforms ? gsl_rng_uniform(rng) : 0;
            }
            struct mc_job job[2];
            for (int t = 0; t < 2; t++)
                job[t] = (struct mc_job){.in = t ? in2 : in, .o = o, .Lo = Lo, .D = D,
                                         .a = t ? nb / 2 : 0, .b = t || !in2 ? nb : nb / 2,
                                         .d0 = d0, .c0 = c0, .nc = nc, .ny = ny, .Y = Y,
                                         .y = y + (size_t)t * ny};
            pthread_t th;
            int two = in2 && nb > 1 && pthread_create(&th, NULL, mc_run, &job[1]) == 0;
            if (!two)
                job[0].b = nb; /* one thread does the block */
            mc_run(&job[0]);
            if (two)
                pthread_join(th, NULL);
            *failed += job[0].bad + (two ? job[1].bad : 0);
        }
        for (size_t i = 0; i < nc; i++) {
            size_t m = 0;
            for (size_t d = 0; d < nd; d++)
                if (isfinite(Y[d * nc + i]))
                    col[m++] = Y[d * nc + i];
            lo[c0 + i] = hi[c0 + i] = NAN;
            if (m >= 2 && (double)m >= 0.95 * (double)nd) {
                gsl_sort(col, 1, m);
                lo[c0 + i] = gsl_stats_quantile_from_sorted_data(col, 1, m, 0.025);
                hi[c0 + i] = gsl_stats_quantile_from_sorted_data(col, 1, m, 0.975);
            }
        }
    }
    if (o->progress)
        o->progress(o->progress_ctx, nchunks * nd, nchunks * nd, "Monte Carlo draws");
    set_inputs(in, NULL);
    if (in2)
        set_inputs(in2, NULL);
    free(Y);
    free(y);
    free(col);
    free(D);
    gsl_rng_free(rng);
    return MF_OK;
}

/* The scalar outputs' names (histories and shapes are not ranked):
 * their indices into the outputs in idx[], their names in name[]; the
 * count. */
static size_t scalar_outputs(const mf_predict_options *o, const json_t *doc,
                             const struct layout *L, size_t *idx, char (*name)[96],
                             size_t max)
{
    size_t n = 0;
#define ADD(i, ...)                                                                        \
    do {                                                                                   \
        if (n < max) {                                                                     \
            idx[n] = (i);                                                                  \
            snprintf(name[n++], sizeof name[0], __VA_ARGS__);                              \
        }                                                                                  \
    } while (0)
    size_t i;
    json_t *row;
    if (o->what == MF_PREDICT_HEATING && o->sweep) {
        json_array_foreach(json_object_get(doc, "rows"), i, row)
            ADD(i, "cooling_time_s at %g mm",
                json_number_value(json_object_get(row, "thickness_mm")));
    } else if (o->what == MF_PREDICT_HEATING) {
        static const char *const keys[6] = {"steady_C",       "surface_C",
                                            "steady_current_A", "steady_power_W",
                                            "time_to_tg_s",   "cooling_time_s"};
        for (size_t k = 0; k < 6; k++)
            ADD(k, "%s", keys[k]);
    } else if (o->what == MF_PREDICT_TRANSIENT) {
        ADD(0, "max_hinge_C");
        ADD(1, "time_to_tg_s");
        for (size_t j = 0; j < L->nh; j++)
            ADD(2 + j, "locked_joint%zu_deg", j + 1);
    } else if (o->what == MF_PREDICT_BENDING) {
        ADD(0, "hinge_temperature_C");
        json_array_foreach(json_object_get(doc, "rows"), i, row)
        {
            const char *act = json_string_value(json_object_get(row, "active"));
            double psi = json_number_value(json_object_get(row, "pressure_psi"));
            for (size_t j = 0; j < L->nh; j++)
                ADD(1 + ROW(L) * i + j, "joint%zu_deg at %g psi, hinges %s", j + 1, psi,
                    act ? act : "?");
            ADD(1 + ROW(L) * i + L->nh + 2, "tip_angle_deg at %g psi, hinges %s", psi, act ? act : "?");
        }
    } else {
        for (size_t j = 0; j < L->nh; j++)
            ADD(j, "active_joint%zu_deg", j + 1);
        for (size_t j = 0; j < L->nh; j++)
            ADD(L->nh + j, "locked_joint%zu_deg", j + 1);
        ADD(2 * L->nh, "max_payload_g");
    }
#undef ADD
    return n;
}

/* The sensitivity document: per scalar output its value's standard
 * deviation and each input's share of its variance, largest first
 * (inputs with none left out): [{output, sd, inputs: [{input, share,
 * sd}]}]; an output undefined at the estimate, or with no variance, has
 * sd null and no inputs.  A new reference, NULL when out of memory. */
static json_t *sensitivity_json(const struct inputs *in, const mf_predict_options *o,
                                const json_t *doc, const struct layout *L, size_t ny,
                                const double *contrib)
{
    size_t max = ny + 8; /* at most one name per output */
    size_t nrow = in->nb + 1; /* the blocks, then E(T)'s form */
    size_t *idx = malloc(max * sizeof *idx), *order = malloc(nrow * sizeof *order);
    char(*name)[96] = malloc(max * sizeof *name);
    json_t *all = json_array();
    if (!idx || !order || !name || !all) {
        free(idx);
        free(order);
        free(name);
        json_decref(all);
        return NULL;
    }
    size_t n = scalar_outputs(o, doc, L, idx, name, max);
    for (size_t q = 0; q < n; q++) {
        size_t i = idx[q];
        assert(i < ny);
        double var = 0;
        for (size_t b = 0; b < nrow; b++)
            var += contrib[b * ny + i];
        json_t *list = json_array();
        for (size_t b = 0; b < nrow; b++)
            order[b] = b;
        /* largest share first (insertion: a dozen inputs) */
        for (size_t b = 1; b < nrow; b++)
            for (size_t c = b; c > 0 && contrib[order[c] * ny + i] > contrib[order[c - 1] * ny + i];
                 c--) {
                size_t t = order[c];
                order[c] = order[c - 1];
                order[c - 1] = t;
            }
        int defined = isfinite(var) && var > 0;
        for (size_t k = 0; defined && k < nrow; k++) {
            double v = contrib[order[k] * ny + i];
            if (v > 0)
                json_array_append_new(list, json_pack("{s:s, s:f, s:f}", "input",
                                                      order[k] < in->nb ? in->b[order[k]].name
                                                                        : "E (its form)",
                                                      "share", v / var, "sd", sqrt(v)));
        }
        json_array_append_new(all, json_pack("{s:s, s:o, s:o}", "output", name[q], "sd",
                                             defined ? json_real(sqrt(var)) : json_null(),
                                             "inputs", list));
    }
    free(idx);
    free(order);
    free(name);
    return all;
}

int mf_predict_intervals(const mf_params *P, const mf_materials *m, const mf_actuator *a,
                         const mf_predict_options *o, json_t *doc, mf_error *err)
{
    if (o->uncertainty == MF_UNC_NONE && !o->sensitivity)
        return MF_OK;
    struct inputs *in = malloc(sizeof *in);
    /* the layout from the estimate's document: its history's steps, the
     * comparison's rows */
    json_t *crow = json_object_get(json_object_get(doc, "comparison"), "rows");
    struct layout L = {json_array_size(json_object_get(doc, "time_s")), json_array_size(crow),
                       NULL, NULL, (size_t)a->nhinges};
    L.cmp_Pa = malloc((L.nc ? L.nc : 1) * sizeof *L.cmp_Pa);
    L.cmp_set = malloc((L.nc ? L.nc : 1) * sizeof *L.cmp_set);
    for (size_t c = 0; L.cmp_Pa && L.cmp_set && c < L.nc; c++) {
        json_t *r = json_array_get(crow, c);
        const char *act = json_string_value(json_object_get(r, "active"));
        L.cmp_Pa[c] = json_number_value(json_object_get(r, "pressure_psi")) * MF_PA_PER_PSI;
        if (!act || mf_hinge_set_parse(act, strlen(act), &L.cmp_set[c]) != MF_OK)
            L.cmp_set[c] = 0, L.cmp_Pa[c] = NAN; /* not the library's document */
    }
    size_t ny = count_outputs(o, &L), failed = 0;
    double *lo = malloc(2 * (ny ? ny : 1) * sizeof *lo), *hi = lo ? lo + ny : NULL;
    int rc = in && lo && L.cmp_Pa && L.cmp_set ? MF_OK : MF_ENOMEM;
    MF_GUARD_BEGIN;
    if (rc == MF_OK)
        rc = gather_inputs(P, m, a, o->what != MF_PREDICT_HEATING && o->bo.nonlinear, in);
    /* the sensitivity by linearisation whatever the intervals' method */
    double *contrib = NULL;
    if (rc == MF_OK && o->sensitivity &&
        !(contrib = calloc((in->nb + 1) * (ny ? ny : 1), sizeof *contrib)))
        rc = MF_ENOMEM;
    if (rc == MF_OK && (o->uncertainty == MF_UNC_LINEAR || o->sensitivity))
        rc = linear(in, o, ny, &L, lo, hi, contrib);
    /* the Monte Carlo on both cores: a second copy of the inputs for the
     * second thread (none when it cannot be had: one thread, same result) */
    struct inputs *in2 = NULL;
    if (rc == MF_OK && o->uncertainty == MF_UNC_MC && (o->draws ? o->draws : 1000) >= 64 &&
        (in2 = malloc(sizeof *in2)) &&
        gather_inputs(P, m, a, o->what != MF_PREDICT_HEATING && o->bo.nonlinear, in2) != MF_OK) {
        free(in2);
        in2 = NULL;
    }
    if (rc == MF_OK && o->uncertainty == MF_UNC_MC)
        rc = monte_carlo(in, in2, o, ny, &L, lo, hi, &failed);
    free(in2);
    MF_GUARD_END;
    if (rc == MF_OK && contrib) {
        json_t *sj = sensitivity_json(in, o, doc, &L, ny, contrib);
        if (!sj)
            rc = MF_ENOMEM;
        else
            json_object_set_new(doc, "sensitivity", sj);
    }
    free(contrib);
    if (rc == MF_OK && o->uncertainty != MF_UNC_NONE) {
        annotate(doc, o, lo, hi, &L);
        json_t *used = json_array();
        for (size_t b = 0; b < in->nb; b++)
            json_array_append_new(used, json_string(in->b[b].name));
        if (in->nforms)
            json_array_append_new(used, json_string("E (its form)"));
        json_t *u = json_pack("{s:s, s:o}", "method",
                              o->uncertainty == MF_UNC_MC ? "monte carlo (JCGM 101)"
                                                          : "linearisation (GUM)",
                              "inputs", used);
        if (u && o->uncertainty == MF_UNC_MC) {
            json_object_set_new(u, "draws", json_integer((json_int_t)(o->draws ? o->draws : 1000)));
            json_object_set_new(u, "seed", json_integer((json_int_t)o->seed));
            json_object_set_new(u, "draws_undefined", json_integer((json_int_t)failed));
        }
        json_object_set_new(doc, "uncertainty", u);
    }
    free(in);
    free(lo);
    free(L.cmp_Pa);
    free(L.cmp_set);
    return rc == MF_OK ? MF_OK : mf_fail(err, rc, "predict: intervals: out of memory");
}
