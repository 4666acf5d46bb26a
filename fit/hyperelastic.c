/* Incompressible hyperelastic fits (include/matfit/hyperelastic.h). */
#include "matfit/hyperelastic.h"
#include "matfit/import.h"

#include <assert.h>
#include <math.h>

#include "matfit/guard.h"
#include <nlopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "matfit/stats.h"

void mf_hyper_options_default(mf_hyper_options *o)
{
    o->terms = 0;
    o->weight = MF_WEIGHT_AUTO;
    o->maxeval = 200;
}

void mf_hyper_data_init(mf_hyper_data *d)
{
    memset(d, 0, sizeof *d);
    d->hysteresis = NAN;
    for (int m = 0; m < MF_NMODES; m++) {
        d->lo[m] = HUGE_VAL;
        d->hi[m] = -HUGE_VAL;
    }
}

void mf_hyper_data_free(mf_hyper_data *d)
{
    free(d->stretch);
    free(d->stress);
    free(d->mode);
    for (int m = 0; m < MF_NMODES; m++)
        free(d->first_file[m]);
    mf_warnings_free(&d->notes);
    mf_hyper_data_init(d);
}

/* The work of the nominal stress over rows [a, b] of a branch, over the
 * stretches at or above lo (trapezoids; a falling branch gives a negative
 * work, its magnitude is returned). */
static double branch_work(const double *l, const double *P, size_t a, size_t b, double lo)
{
    double w = 0;
    for (size_t i = a; i < b; i++)
        if (l[i] >= lo && l[i + 1] >= lo)
            w += 0.5 * (P[i] + P[i + 1]) * (l[i + 1] - l[i]);
    return fabs(w);
}

/* The rows of a recording fitted: its first loading, to the largest
 * stretch before the stretch falls (a Mullins cycle or a load-unload
 * test: the later branches are softer, and fitting them together gives a
 * modulus of neither), said in d->notes with the hysteresis of the
 * unloading that follows (1 - W_unload/W_load over the stretches both
 * cover: the Mullins and viscoelastic loss).  Every row when the user
 * chose what to read (--segment N: a branch; --segment all). */
static size_t first_branch(mf_hyper_data *d, mf_dataset *ds, const double *l,
                           const double *P, size_t n)
{
    const mf_source *src = mf_dataset_source(ds);
    mf_trend_fall f;
    if ((src && src->segment_chosen) || n < 3 || mf_trend_first_fall(l, n, &f) != 0 ||
        f.at >= n)
        return n;
    size_t top = f.imax, end = n - 1;
    /* the unloading: from the top to where the stretch rises again */
    double tol = isfinite(f.tol) ? f.tol : 0, lo = l[top];
    for (size_t i = top + 1; i < n; i++) {
        if (l[i] > lo + tol) {
            end = i - 1;
            break;
        }
        lo = fmin(lo, l[i]);
    }
    double wl = branch_work(l, P, 0, top, lo), wu = branch_work(l, P, top, end, lo);
    double loss = wl > 0 ? 1 - wu / wl : NAN;
    if (isfinite(loss) && !(d->hysteresis >= loss))
        d->hysteresis = loss;
    mf_warn(&d->notes, MF_SEV_NOTE, "silicone",
            "%s: the stretch falls from line %ld (stretch %.4g): the first loading "
            "(lines %ld-%ld) is fitted, the %zu rows after it are not (a Mullins or "
            "load-unload cycle: --segment N fits another branch, 'matfit info --segment "
            "all' lists them); hysteresis: the unloading returns %.3g %% of the loading's "
            "work over stretch %.4g-%.4g (a loss of %.3g %%)",
            mf_dataset_path(ds), mf_dataset_row_line(ds, top), l[top],
            mf_dataset_row_line(ds, 0), mf_dataset_row_line(ds, top), n - top - 1,
            wl > 0 ? 100 * wu / wl : NAN, lo, l[top], 100 * loss);
    return top + 1;
}

/* "FILE" or "FILE and N more" for mode m (every mode when m < 0), into buf. */
static const char *files_of(const mf_hyper_data *d, int m, char *buf, size_t n)
{
    size_t o = 0, more = 0;
    buf[0] = '\0';
    for (int k = 0; k < MF_NMODES; k++) {
        if ((m >= 0 && k != m) || !d->files[k])
            continue;
        if (!o && d->first_file[k])
            o = (size_t)snprintf(buf, n, "%s", d->first_file[k]);
        more += d->files[k];
    }
    if (more > 1 && o < n)
        snprintf(buf + o, n - o, " and %zu more", more - 1);
    return buf[0] ? buf : "hyperelastic data";
}

int mf_hyper_data_add(mf_hyper_data *d, mf_dataset *ds, mf_error *err)
{
    const char *ms = mf_dataset_meta_string(ds, "mode");
    int mode = MF_UNIAXIAL;
    if (ms && strcmp(ms, "equibiaxial") == 0)
        mode = MF_EQUIBIAXIAL;
    else if (ms && strcmp(ms, "planar") == 0)
        mode = MF_PLANAR;
    const double *l = mf_dataset_column(ds, "stretch", err);
    const double *P = l ? mf_dataset_response(ds, "nominal_stress_MPa", err) : NULL;
    if (!P)
        return mf_error_at_code(err, mf_dataset_path(ds), MF_EINPUT);
    if (!d->first_file[mode] && !(d->first_file[mode] = strdup(mf_dataset_path(ds))))
        return mf_fail(err, MF_ENOMEM, "%s: out of memory", mf_dataset_path(ds));
    d->files[mode]++;
    size_t n = first_branch(d, ds, l, P, mf_dataset_rows(ds));
    if (d->n + n > d->cap) {
        size_t cap = (d->n + n) * 2;
        double *a = realloc(d->stretch, cap * sizeof *a);
        if (a)
            d->stretch = a;
        double *b = realloc(d->stress, cap * sizeof *b);
        if (b)
            d->stress = b;
        int *c = realloc(d->mode, cap * sizeof *c);
        if (c)
            d->mode = c;
        if (!a || !b || !c)
            return mf_fail(err, MF_ENOMEM, "%s: out of memory", mf_dataset_path(ds));
        d->cap = cap;
    }
    for (size_t i = 0; i < n; i++) {
        if (!(l[i] > 0))
            return mf_fail(err, MF_EINPUT,
                           "%s:%ld: stretch %g; expected a positive stretch",
                           mf_dataset_path(ds), mf_dataset_row_line(ds, i), l[i]);
        /* the undeformed point carries no information on the model */
        if (fabs(l[i] - 1) < 1e-9)
            continue;
        d->stretch[d->n] = l[i];
        d->stress[d->n] = P[i] * 1e6;
        d->mode[d->n] = mode;
        d->n++;
        d->count[mode]++;
        d->lo[mode] = fmin(d->lo[mode], l[i]);
        d->hi[mode] = fmax(d->hi[mode], l[i]);
    }
    return MF_OK;
}

int mf_hyper_break(mf_dataset *ds, double *strength_Pa, double *stretch, int *found,
                   mf_error *err)
{
    const char *tb = mf_dataset_meta_string(ds, "to_break");
    const char *ms = mf_dataset_meta_string(ds, "mode");
    *found = 0;
    *strength_Pa = *stretch = NAN;
    if (!tb || strcmp(tb, "yes") != 0 || (ms && strcmp(ms, "uniaxial") != 0))
        return MF_OK;
    const double *l = mf_dataset_column(ds, "stretch", err);
    const double *P = l ? mf_dataset_response(ds, "nominal_stress_MPa", err) : NULL;
    if (!P)
        return mf_error_at_code(err, mf_dataset_path(ds), MF_EINPUT);
    size_t n = mf_dataset_rows(ds), im = 0;
    for (size_t i = 1; i < n; i++)
        if (P[i] > P[im])
            im = i;
    if (!n || !(P[im] > 0))
        return mf_fail(err, MF_EINPUT, "%s: pulled to break (to_break = yes), yet no positive "
                       "stress: expected the curve to its break", mf_dataset_path(ds));
    *strength_Pa = P[im] * 1e6;
    *stretch = l[im];
    *found = 1;
    return MF_OK;
}

/* ---- the models ------------------------------------------------------ */

/* Invariant models: stress = Σ C_k · basis_k(mode, λ). */
static double inv_basis(int model, int k, int mode, double l)
{
    double I1, dI1, dI2 = 0;
    switch (mode) {
    case MF_EQUIBIAXIAL:
        I1 = 2 * l * l + pow(l, -4);
        dI1 = 2 * (l - pow(l, -5));      /* ½·dI1/dλ: two loaded directions */
        dI2 = 2 * (l * l * l - pow(l, -3));
        break;
    case MF_PLANAR:
        I1 = l * l + 1 + 1 / (l * l);
        dI1 = 2 * (l - pow(l, -3));
        dI2 = dI1;
        break;
    default:
        I1 = l * l + 2 / l;
        dI1 = 2 * (l - 1 / (l * l));
        dI2 = 2 * (1 - pow(l, -3));
        break;
    }
    if (model == 1) /* Mooney–Rivlin: C10, C01 */
        return k == 0 ? dI1 : dI2;
    if (model == 2) /* Yeoh: C10, C20, C30 */
        return (k + 1) * pow(I1 - 3, k) * dI1;
    return dI1;     /* neo-Hookean: C10 */
}

double mf_hyper_rel_rms(const mf_hyper_data *d, int N, const double *mu,
                        const double *alpha, double mode_rms[MF_NMODES])
{
    double s = 0, sm[MF_NMODES] = {0};
    size_t cm[MF_NMODES] = {0};
    for (size_t i = 0; i < d->n; i++) {
        double e = (mf_ogden_stress(d->mode[i], N, mu, alpha, d->stretch[i]) -
                    d->stress[i]) / d->stress[i];
        s += e * e;
        sm[d->mode[i]] += e * e;
        cm[d->mode[i]]++;
    }
    for (int m = 0; mode_rms && m < MF_NMODES; m++)
        mode_rms[m] = cm[m] ? sqrt(sm[m] / cm[m]) : NAN;
    return d->n ? sqrt(s / d->n) : NAN;
}

/* Lack of fit of the chosen model, mode by mode: its residuals against the
 * data's own noise (second differences of the stress in recorded order;
 * sparse, strongly curved data such as Treloar's overstate that noise and
 * are then never flagged).  Said in the warnings, with the stretch range
 * where the model departs most. */
static void lack_of_fit(const mf_hyper_data *d, mf_hyper_result *r)
{
    const mf_hyper_model *m = &r->ogden[r->best];
    double mu[3], al[3];
    for (int k = 0; k < m->N; k++) {
        mu[k] = m->p[2 * k];
        al[k] = m->p[2 * k + 1];
    }
    for (int mode = 0; mode < MF_NMODES; mode++) {
        size_t c = 0;
        double *res = malloc(d->n * sizeof *res), *y = malloc(d->n * sizeof *y);
        size_t *at = malloc(d->n * sizeof *at);
        if (!res || !y || !at) {
            free(res);
            free(y);
            free(at);
            return;
        }
        for (size_t i = 0; i < d->n; i++)
            if (d->mode[i] == mode) {
                y[c] = d->stress[i];
                res[c] = d->stress[i] - mf_ogden_stress(mode, m->N, mu, al, d->stretch[i]);
                at[c++] = i;
            }
        mf_lack_of_fit lof;
        mf_lack_of_fit_eval(res, c, c >= 10 ? mf_noise_sd_diff2(y, c) : 0, &lof);
        if (lof.systematic) {
            mf_warn(&r->warnings, MF_SEV_WARNING, "silicone",
                    "lack of fit (%s): residuals %.1f times the noise, structured (runs "
                    "z %.1f), worst at stretch %.3g-%.3g: Ogden N = %d does not follow "
                    "these data to their noise",
                    mf_mode_name(mode), lof.ratio, lof.runs_z,
                     d->stretch[at[lof.worst_a]], d->stretch[at[lof.worst_b]], m->N);
        }
        free(res);
        free(y);
        free(at);
    }
}

/* ---- variable projection ------------------------------------------- */

struct vp {
    const mf_hyper_data *d;
    int N, weight;
    double *A;      /* n × N design, then the n right-hand sides */
    double *lnl;    /* ln λ of each point */
    double best_c[3];
};

static double weight_of(const struct vp *v, size_t i)
{
    return v->weight == MF_WEIGHT_RELATIVE ? 1.0 / fabs(v->d->stress[i]) : 1e-6;
}

/* Non-negative least squares for N ≤ 3, exactly: every active set.
 * Inputs:  A (n x N, row-major), b; N <= 3
 * Outputs: c the coefficients, each >= 0
 * Returns: the residual sum of squares (HUGE_VAL when no active set
 *          solves). */
static double nnls_small(const double *A, const double *b, size_t n, int N,
                         double *c)
{
    double best = HUGE_VAL;
    double cb[3] = {0};
    /* the Gram matrix AᵀA, Aᵀb and bᵀb once; each subset's residual from
     * them (bᵀb − 2cᵀAᵀb + cᵀAᵀAc), the chosen one's again directly */
    double G[3][3] = {{0}}, g[3] = {0}, bb = 0;
    for (size_t i = 0; i < n; i++) {
        const double *ai = A + i * N;
        for (int p = 0; p < N; p++) {
            for (int q = p; q < N; q++)
                G[p][q] += ai[p] * ai[q];
            g[p] += ai[p] * b[i];
        }
        bb += b[i] * b[i];
    }
    for (int p = 0; p < N; p++)
        for (int q = 0; q < p; q++)
            G[p][q] = G[q][p];
    int found = 0;
    for (int mask = 1; mask < (1 << N); mask++) {
        int idx[3], k = 0;
        for (int j = 0; j < N; j++)
            if (mask & (1 << j))
                idx[k++] = j;
        /* normal equations on the subset (k ≤ 3), by Cholesky-free Gauss */
        double M[3][4] = {{0}};
        for (int p = 0; p < k; p++) {
            for (int q = 0; q < k; q++)
                M[p][q] = G[idx[p]][idx[q]];
            M[p][3] = g[idx[p]];
        }
        int singular = 0;
        for (int p = 0; p < k && !singular; p++) {
            int piv = p;
            for (int q = p + 1; q < k; q++)
                if (fabs(M[q][p]) > fabs(M[piv][p]))
                    piv = q;
            if (fabs(M[piv][p]) < 1e-300) {
                singular = 1;
                break;
            }
            for (int c2 = 0; c2 < 4; c2++) {
                double t = M[p][c2];
                M[p][c2] = M[piv][c2];
                M[piv][c2] = t;
            }
            for (int q = 0; q < k; q++)
                if (q != p) {
                    double f = M[q][p] / M[p][p];
                    for (int c2 = p; c2 < 4; c2++)
                        M[q][c2] -= f * M[p][c2];
                }
        }
        if (singular)
            continue;
        double cc[3] = {0};
        int neg = 0;
        for (int p = 0; p < k; p++) {
            cc[idx[p]] = M[p][3] / M[p][p];
            if (cc[idx[p]] < 0)
                neg = 1;
        }
        if (neg)
            continue;
        double r2 = bb;
        for (int p = 0; p < N; p++) {
            r2 -= 2 * cc[p] * g[p];
            for (int q = 0; q < N; q++)
                r2 += cc[p] * G[p][q] * cc[q];
        }
        if (r2 < best) {
            best = r2;
            memcpy(cb, cc, sizeof cb);
            found = 1;
        }
    }
    memcpy(c, cb, (size_t)N * sizeof *c);
    if (!found)
        return HUGE_VAL;
    double r2 = 0;
    for (size_t i = 0; i < n; i++) {
        double m = 0;
        for (int j = 0; j < N; j++)
            m += A[i * N + j] * cb[j];
        r2 += (m - b[i]) * (m - b[i]);
    }
    return r2;
}

/* The projected objective: for these α, the best c ≥ 0. */
static double vp_obj(unsigned N, const double *alpha, double *grad, void *data)
{
    (void)grad;
    struct vp *v = data;
    const mf_hyper_data *d = v->d;
    double *b = v->A + d->n * N;
    for (unsigned j = 0; j < N; j++)
        if (fabs(alpha[j]) < 1e-6)
            return 1e300;
    for (size_t i = 0; i < d->n; i++) {
        double w = weight_of(v, i);
        for (unsigned j = 0; j < N; j++)
            v->A[i * N + j] = w * mf_ogden_basis(d->mode[i], alpha[j], d->stretch[i],
                                              v->lnl[i]) / alpha[j];
        b[i] = w * d->stress[i];
    }
    double c[3];
    double r2 = nnls_small(v->A, b, d->n, (int)N, c);
    if (!isfinite(r2))
        return 1e300;
    memcpy(v->best_c, c, N * sizeof *c);
    return r2;
}

/* Joint refinement in (c, α) by the shared least-squares core. */
struct joint {
    const mf_hyper_data *d;
    int N, weight;
};

static int joint_resid(const double *p, double *r, void *data)
{
    const struct joint *j = data;
    double mu[3], al[3];
    for (int k = 0; k < j->N; k++) {
        al[k] = p[2 * k + 1];
        if (fabs(al[k]) < 1e-9)
            return -1;
        mu[k] = p[2 * k] / al[k];
    }
    for (size_t i = 0; i < j->d->n; i++) {
        double m = mf_ogden_stress(j->d->mode[i], j->N, mu, al, j->d->stretch[i]);
        double w = j->weight == MF_WEIGHT_RELATIVE ? 1.0 / fabs(j->d->stress[i]) : 1e-6;
        r[i] = w * (m - j->d->stress[i]);
    }
    return 0;
}

/* J[i][2k] = ∂r/∂c_k = w·B_k/α_k, J[i][2k+1] = ∂r/∂α_k = w·c_k·(∂B_k/∂α −
 * B_k/α_k)/α_k, with μ_k = c_k/α_k (Ogden's convention). */
static int joint_jac(const double *p, double *J, void *data)
{
    const struct joint *j = data;
    size_t np = 2 * (size_t)j->N;
    for (int k = 0; k < j->N; k++)
        if (fabs(p[2 * k + 1]) < 1e-9)
            return -1;
    for (size_t i = 0; i < j->d->n; i++) {
        double l = j->d->stretch[i], lnl = log(l);
        double w = j->weight == MF_WEIGHT_RELATIVE ? 1.0 / fabs(j->d->stress[i]) : 1e-6;
        for (int k = 0; k < j->N; k++) {
            double c = p[2 * k], a = p[2 * k + 1], dB;
            double B = mf_ogden_basis_d(j->d->mode[i], a, l, lnl, &dB);
            J[i * np + 2 * k] = w * B / a;
            J[i * np + 2 * k + 1] = w * c * (dB - B / a) / a;
        }
    }
    return 0;
}

struct mu0_of {
    int N;
};
static double mu0_g(const double *p, void *d)
{
    const struct mu0_of *m = d;
    double s = 0;
    for (int k = 0; k < m->N; k++)
        s += p[2 * k];
    return 0.5 * s;
}
struct mu_of {
    int k;
};
static double mu_g(const double *p, void *d)
{
    const struct mu_of *m = d;
    return p[2 * m->k] / p[2 * m->k + 1];
}

static void finish_model(const mf_hyper_data *d, mf_hyper_model *m)
{
    size_t k = m->np;
    m->aicc = mf_aicc(m->chi2 > 0 ? m->chi2 : 1e-300, d->n, k);
}

/* The projection's workspace over data d (freed by vp_free). */
static int vp_init(struct vp *v, const mf_hyper_data *d, int N, int weight)
{
    *v = (struct vp){d, N, weight, malloc((d->n * N + d->n) * sizeof(double)),
                     malloc(d->n * sizeof(double)), {0}};
    if (!v->A || !v->lnl) {
        free(v->A);
        free(v->lnl);
        return MF_ENOMEM;
    }
    for (size_t i = 0; i < d->n; i++)
        v->lnl[i] = log(d->stretch[i]);
    return MF_OK;
}
static void vp_free(struct vp *v)
{
    free(v->A);
    free(v->lnl);
}

/* Every stride-th point of d into s (arrays owned by s, freed with
 * mf_hyper_data_free); MF_ENOMEM. */
static int hyper_subset(const mf_hyper_data *d, size_t stride, mf_hyper_data *s)
{
    mf_hyper_data_init(s);
    size_t n = (d->n + stride - 1) / stride;
    s->stretch = malloc(n * sizeof *s->stretch);
    s->stress = malloc(n * sizeof *s->stress);
    s->mode = malloc(n * sizeof *s->mode);
    if (!s->stretch || !s->stress || !s->mode) {
        mf_hyper_data_free(s);
        return MF_ENOMEM;
    }
    for (size_t i = 0; i < n; i++) {
        s->stretch[i] = d->stretch[i * stride];
        s->stress[i] = d->stress[i * stride];
        s->mode[i] = d->mode[i * stride];
    }
    s->n = s->cap = n;
    return MF_OK;
}

/* BOBYQA from x (the optimum there on return) in the box [−12, 12]^N, to
 * a relative step xtol within maxeval evaluations; the objective at it,
 * HUGE_VAL when NLopt cannot start. */
/* An NLopt optimiser of the projected objective over α in the box
 * [−12, 12]^N, stopping after maxeval evaluations; NULL when out of
 * memory. */
static nlopt_opt alpha_opt(nlopt_algorithm alg, int N, struct vp *v, int maxeval)
{
    static const double lb[3] = {-12, -12, -12}, ub[3] = {12, 12, 12};
    nlopt_opt o = nlopt_create(alg, (unsigned)N);
    if (o) {
        nlopt_set_lower_bounds(o, lb);
        nlopt_set_upper_bounds(o, ub);
        nlopt_set_min_objective(o, vp_obj, v);
        nlopt_set_maxeval(o, maxeval);
    }
    return o;
}

static double polish_alpha(struct vp *v, int N, double *x, double xtol, int maxeval)
{
    double f = HUGE_VAL;
    nlopt_opt l = alpha_opt(NLOPT_LN_BOBYQA, N, v, maxeval);
    if (!l)
        return HUGE_VAL;
    nlopt_set_xtol_rel(l, xtol);
    nlopt_optimize(l, x, &f);
    nlopt_destroy(l);
    return f;
}

/* The search over α: DIRECT-L over the box and MLSL from low-discrepancy
 * (Sobol) starts with BOBYQA, both deterministic; each one's best and the
 * start x polished by BOBYQA, the lowest kept (the two global searches
 * can each stop in a narrow valley of a degenerate pair of terms, e.g. a
 * large negative exponent standing in for a stiffening term).  x holds the
 * start and the optimum.  MF_OK or MF_ENOMEM. */
static int search_alpha(struct vp *v, int N, int maxeval, double *x)
{
    double cand[3][3], f = HUGE_VAL;
    for (int c = 0; c < 3; c++)
        memcpy(cand[c], x, sizeof cand[c]);
    nlopt_opt g = alpha_opt(NLOPT_GN_DIRECT_L, N, v, maxeval * N);
    if (!g)
        return MF_ENOMEM;
    nlopt_optimize(g, cand[0], &f);
    nlopt_destroy(g);
    nlopt_opt ml = alpha_opt(NLOPT_G_MLSL_LDS, N, v, maxeval * N);
    nlopt_opt loc = nlopt_create(NLOPT_LN_BOBYQA, (unsigned)N);
    if (!ml || !loc) {
        nlopt_destroy(ml);
        nlopt_destroy(loc);
        return MF_ENOMEM;
    }
    nlopt_set_xtol_rel(loc, 1e-6);
    nlopt_set_maxeval(loc, 300);
    nlopt_set_local_optimizer(ml, loc);
    memcpy(cand[1], cand[0], sizeof cand[1]);
    nlopt_optimize(ml, cand[1], &f);
    nlopt_destroy(loc);
    nlopt_destroy(ml);
    /* the two global candidates polished (the second only where it is not
     * the first's point); the start first roughly, and fully only where it
     * leads lower */
    double best = HUGE_VAL;
    for (int c = 0; c < 2; c++) {
        int same = c == 1;
        for (int k = 0; same && k < N; k++)
            same = fabs(cand[1][k] - cand[0][k]) <= 1e-6 * (1 + fabs(cand[0][k]));
        if (same)
            continue;
        double fc = polish_alpha(v, N, cand[c], 1e-10, 4000);
        if (fc < best) {
            best = fc;
            memcpy(x, cand[c], sizeof cand[c]);
        }
    }
    double fs = polish_alpha(v, N, cand[2], 1e-5, 300);
    if (fs < best && (fs = polish_alpha(v, N, cand[2], 1e-10, 4000)) < best) {
        best = fs;
        memcpy(x, cand[2], sizeof cand[2]);
    }
    return best < HUGE_VAL ? MF_OK : MF_ENOMEM;
}

/* The N-term Ogden fit: a search over the alphas, the mu's by
 * non-negative least squares for each, then the joint refinement.
 * Inputs:  d  the joint data (every mode), o the options, N in 1..3
 * Outputs: *m the model (cleared first; m->lsq owned by it)
 * Returns: MF_OK, the least-squares status, or MF_ENOMEM. */
static int fit_ogden(const mf_hyper_data *d, const mf_hyper_options *o, int N,
                     mf_hyper_model *m)
{
    memset(m, 0, sizeof *m);
    snprintf(m->name, sizeof m->name, "ogden%d", N);
    m->N = N;
    m->np = 2 * (size_t)N;
    double x[3];
    for (int j = 0; j < N; j++)
        x[j] = j == 0 ? 2.0 : (j == 1 ? 5.0 : -2.0);
    /* The search over α on every k-th point of a long recording (at most
     * MF_HYPER_SEARCH_POINTS), the projection and the joint refinement on
     * every point: linear cost in points with a small constant. */
    struct vp v;
    int rc;
    if (d->n > MF_HYPER_SEARCH_POINTS) {
        mf_hyper_data sub;
        if (hyper_subset(d, (d->n + MF_HYPER_SEARCH_POINTS - 1) / MF_HYPER_SEARCH_POINTS,
                         &sub) != MF_OK)
            return MF_ENOMEM;
        if ((rc = vp_init(&v, &sub, N, o->weight)) == MF_OK) {
            rc = search_alpha(&v, N, o->maxeval, x);
            vp_free(&v);
        }
        mf_hyper_data_free(&sub);
        if (rc != MF_OK)
            return rc;
        if (vp_init(&v, d, N, o->weight) != MF_OK)
            return MF_ENOMEM;
    } else {
        if (vp_init(&v, d, N, o->weight) != MF_OK)
            return MF_ENOMEM;
        if ((rc = search_alpha(&v, N, o->maxeval, x)) != MF_OK) {
            vp_free(&v);
            return rc;
        }
    }
    double fmin = vp_obj((unsigned)N, x, NULL, &v);
    double c[3];
    memcpy(c, v.best_c, sizeof c);
    vp_free(&v);
    /* the terms in a canonical order, α₁ > α₂ > α₃, so that the same
     * model always reads the same whatever the search found first */
    for (int a = 1; a < N; a++)
        for (int b = a; b > 0 && x[b] > x[b - 1]; b--) {
            double t = x[b];
            x[b] = x[b - 1];
            x[b - 1] = t;
            t = c[b];
            c[b] = c[b - 1];
            c[b - 1] = t;
        }
    /* joint (c, α) refinement for the covariance; c ≥ 0 keeps μα ≥ 0 */
    mf_lsq_param par[6];
    char names[6][16];
    for (int k = 0; k < N; k++) {
        snprintf(names[2 * k], sizeof names[0], "c%d", (k + 1) % 10);
        snprintf(names[2 * k + 1], sizeof names[0], "alpha%d", (k + 1) % 10);
        par[2 * k] = mf_lsq_par_bounded(names[2 * k], "Pa", c[k], 0, HUGE_VAL);
        par[2 * k + 1] = mf_lsq_par_bounded(names[2 * k + 1], "1", x[k], -12, 12);
    }
    struct joint jd = {d, N, o->weight};
    mf_lsq_problem pb = {.n = d->n, .np = 2 * (size_t)N, .params = par,
                         .f = joint_resid, .df = joint_jac, .data = &jd};
    mf_lsq_result *res = mf_lsq_result_alloc(d->n, 2 * (size_t)N);
    if (!res)
        return MF_ENOMEM;
    /* a refinement that cannot run or does not improve leaves the
     * projected optimum, which stands on its own: its error is not the
     * fit's (below), so it is kept here, not passed up */
    mf_error lerr = {0};
    /* it starts at the projection's optimum: one trust-region method and a
     * bounded number of steps polish it (on millions of points the ladder
     * of methods would otherwise run each to its iteration limit) */
    mf_lsq_options lo;
    mf_lsq_options_default(&lo);
    lo.methods = 1;
    lo.max_iter = 200;
    rc = mf_lsq_fit(&pb, &lo, res, &lerr);
    double *p = res->value;
    /* keep the projected optimum if the refinement did not improve it */
    if (!(rc == MF_OK || rc == MF_ESINGULAR) || !(res->chi2 <= fmin * (1 + 1e-9))) {
        for (int k = 0; k < N; k++) {
            p[2 * k] = c[k];
            p[2 * k + 1] = x[k];
        }
        res->chi2 = fmin;
        /* no covariance there: the errors are not estimated (null) */
        for (int j = 0; j < 4 * N * N; j++)
            res->cov[j] = NAN;
        for (int j = 0; j < 2 * N; j++)
            res->se[j] = NAN;
    }
    m->chi2 = res->chi2;
    double mu[3], al[3];
    for (int k = 0; k < N; k++) {
        al[k] = p[2 * k + 1];
        mu[k] = p[2 * k] / al[k];
        m->p[2 * k] = mu[k];
        m->p[2 * k + 1] = al[k];
        struct mu_of mk = {k};
        m->se[2 * k] = mf_delta_se(p, res->cov, 2 * (size_t)N, mu_g, &mk);
        m->se[2 * k + 1] = res->se[2 * k + 1];
        /* a parameter at a bound has no error the data give: null, never
         * 0; an exponent there is a model the data do not determine */
        int cb = fabs(p[2 * k]) <= 1e-12 * (fabs(p[2 * k]) + 1), ab = fabs(fabs(al[k]) - 12) < 1e-6;
        if (cb || ab) {
            m->se[2 * k] = m->se[2 * k + 1] = NAN;
            for (size_t j = 0; j < 2 * (size_t)N; j++)
                res->cov[(2 * k) * 2 * N + j] = res->cov[j * 2 * N + 2 * k] =
                    res->cov[(2 * k + 1) * 2 * N + j] = res->cov[j * 2 * N + 2 * k + 1] = NAN;
        }
        if (ab && !m->at_bound) {
            m->at_bound = 1;
            snprintf(m->note, sizeof m->note, "alpha%d at the search's bound (%+g): not "
                     "determined by the data: rejected", k + 1, al[k]);
        }
    }
    /* the covariance of (μ, α) from that of (c, α), c = μα: J C Jᵀ with
     * ∂μ/∂c = 1/α, ∂μ/∂α = −c/α² */
    size_t np = 2 * (size_t)N;
    double J[36] = {0};
    for (int k = 0; k < N; k++) {
        J[(2 * k) * np + 2 * k] = 1 / p[2 * k + 1];
        J[(2 * k) * np + 2 * k + 1] = -p[2 * k] / (p[2 * k + 1] * p[2 * k + 1]);
        J[(2 * k + 1) * np + 2 * k + 1] = 1;
    }
    m->has_cov = 1;
    for (size_t i = 0; i < np; i++)
        for (size_t j = 0; j < np; j++) {
            double v = 0;
            for (size_t a = 0; a < np; a++)
                for (size_t b = 0; b < np; b++)
                    v += J[i * np + a] * res->cov[a * np + b] * J[j * np + b];
            m->cov[i * np + j] = v;
            m->has_cov &= isfinite(v);
        }
    struct mu0_of mo = {N};
    m->mu0 = mu0_g(p, &mo);
    m->se_mu0 = mf_delta_se(p, res->cov, 2 * (size_t)N, mu0_g, &mo);
    mf_lsq_result_free(res);
    m->rel_rms = mf_hyper_rel_rms(d, N, mu, al, m->mode_rms);
    mf_ogden_stable_range(N, mu, al, &m->stable_lo, &m->stable_hi);
    for (int md = 0; md < MF_NMODES; md++)
        if (d->count[md] && (d->lo[md] < m->stable_lo || d->hi[md] > m->stable_hi)) {
            m->unstable_in_data = 1;
            snprintf(m->note, sizeof m->note,
                     "Drucker-unstable inside the %s data (stable only for "
                     "stretch %.3g-%.3g): rejected",
                     mf_mode_name(md), m->stable_lo, m->stable_hi);
        }
    if (!m->unstable_in_data && !m->at_bound && (m->stable_lo > 0.051 || m->stable_hi < 19.9))
        snprintf(m->note, sizeof m->note,
                 "stable for stretch %.3g-%.3g; unstable beyond (outside the "
                 "data)",
                 m->stable_lo, m->stable_hi);
    finish_model(d, m);
    m->ok = 1;
    return MF_OK;
}

/* The comparison models are linear in their constants: the weighted basis
 * B (n × k) and the weighted stresses b are computed once, r = B·p − b and
 * the Jacobian is B itself. */
struct lin {
    size_t n;
    int k;
    double *B, *b;
};

static int lin_resid(const double *p, double *r, void *data)
{
    const struct lin *L = data;
    for (size_t i = 0; i < L->n; i++) {
        double m = 0;
        for (int j = 0; j < L->k; j++)
            m += p[j] * L->B[i * L->k + j];
        r[i] = m - L->b[i];
    }
    return 0;
}

static int lin_jac(const double *p, double *J, void *data)
{
    (void)p;
    const struct lin *L = data;
    memcpy(J, L->B, L->n * (size_t)L->k * sizeof *J);
    return 0;
}

/* A comparison model (neo-Hookean, Mooney-Rivlin, Yeoh), linear in its
 * parameters.
 * Inputs:  d the joint data; model 0..2; weight MF_WEIGHT_*
 * Outputs: *m (cleared first; m->ok 0 when the fit failed)
 * Returns: nothing. */
static void fit_comparison(const mf_hyper_data *d, int model, int weight,
                           mf_hyper_model *m)
{
    static const char *names[3] = {"neo-Hookean", "Mooney-Rivlin", "Yeoh"};
    static const char *pn[3][3] = {{"C10"}, {"C10", "C01"}, {"C10", "C20", "C30"}};
    memset(m, 0, sizeof *m);
    snprintf(m->name, sizeof m->name, "%s", names[model]);
    int k = model == 0 ? 1 : (model == 1 ? 2 : 3);
    m->np = (size_t)k;
    double guess = 0.2e6;
    for (size_t i = 0; i < d->n; i++)
        if (d->mode[i] == MF_UNIAXIAL || i == 0) {
            guess = d->stress[i] / inv_basis(0, 0, d->mode[i], d->stretch[i]);
            break;
        }
    mf_lsq_param par[3];
    for (int j = 0; j < k; j++)
        par[j] = mf_lsq_par(pn[model][j], "Pa", j == 0 ? guess : 0.0);
    struct lin L = {d->n, k, malloc(d->n * (size_t)k * sizeof(double)),
                    malloc(d->n * sizeof(double))};
    mf_lsq_result *res = mf_lsq_result_alloc(d->n, (size_t)k);
    if (!res || !L.B || !L.b) {
        /* not fitted: m->ok stays 0, and the comparison says so */
        free(L.B);
        free(L.b);
        mf_lsq_result_free(res);
        return;
    }
    for (size_t i = 0; i < d->n; i++) {
        double w = weight == MF_WEIGHT_RELATIVE ? 1.0 / fabs(d->stress[i]) : 1e-6;
        for (int j = 0; j < k; j++)
            L.B[i * k + j] = w * inv_basis(model, j, d->mode[i], d->stretch[i]);
        L.b[i] = w * d->stress[i];
    }
    mf_lsq_problem pb = {.n = d->n, .np = (size_t)k, .params = par,
                         .f = lin_resid, .df = lin_jac, .data = &L};
    /* a comparison that fails is reported as not fitted (m->ok), which is
     * all its error would say */
    mf_error lerr = {0};
    int rc = mf_lsq_fit(&pb, NULL, res, &lerr);
    free(L.B);
    free(L.b);
    m->ok = rc == MF_OK;
    for (int j = 0; j < k; j++) {
        m->p[j] = res->value[j];
        m->se[j] = res->se[j];
    }
    m->chi2 = res->chi2;
    /* μ₀ = 2(C10 + C01) */
    m->mu0 = 2 * (m->p[0] + (model == 1 ? m->p[1] : 0));
    m->se_mu0 = 2 * (model == 1 ? sqrt(res->cov[0] + res->cov[3] + 2 * res->cov[1])
                                : m->se[0]);
    double s = 0, sm[MF_NMODES] = {0};
    size_t cm[MF_NMODES] = {0};
    for (size_t i = 0; i < d->n; i++) {
        double mod = 0;
        for (int j = 0; j < k; j++)
            mod += m->p[j] * inv_basis(model, j, d->mode[i], d->stretch[i]);
        double e = (mod - d->stress[i]) / d->stress[i];
        s += e * e;
        sm[d->mode[i]] += e * e;
        cm[d->mode[i]]++;
    }
    m->rel_rms = sqrt(s / d->n);
    for (int md = 0; md < MF_NMODES; md++)
        m->mode_rms[md] = cm[md] ? sqrt(sm[md] / cm[md]) : NAN;
    m->stable_lo = m->stable_hi = NAN;
    finish_model(d, m);
    mf_lsq_result_free(res);
}

/* Ogden N = 1..3 (o->terms: that one), the best by AICc among those
 * Drucker-stable over the data into *best (-1: none); MF_ENOMEM. */
static int select_ogden(const mf_hyper_data *d, const mf_hyper_options *o,
                        mf_hyper_model models[3], int *best)
{
    double aicc = HUGE_VAL;
    *best = -1;
    for (int N = 1; N <= 3; N++) {
        if (o->terms && N != o->terms)
            continue;
        if ((size_t)(2 * N + 1) >= d->n)
            continue;
        if (fit_ogden(d, o, N, &models[N - 1]) != MF_OK)
            return MF_ENOMEM;
        const mf_hyper_model *m = &models[N - 1];
        if (!m->unstable_in_data && !m->at_bound && m->aicc < aicc) {
            aicc = m->aicc;
            *best = N - 1;
        }
    }
    return MF_OK;
}

/* -2 ln L of model m's residuals under a variance model, its sd profiled
 * out: constant (absolute) or proportional to the stress (relative, whose
 * Jacobian adds 2 sum ln|P|) — the two noise models compared on one scale
 * (a Box-Cox-like choice of the variance function). */
static double noise_model_n2ll(const mf_hyper_data *d, const mf_hyper_model *m, int rel)
{
    double mu[3], al[3], rss = 0, slog = 0;
    for (int k = 0; k < m->N; k++) {
        mu[k] = m->p[2 * k];
        al[k] = m->p[2 * k + 1];
    }
    for (size_t i = 0; i < d->n; i++) {
        double P = fabs(d->stress[i]) > 0 ? fabs(d->stress[i]) : 1e-300;
        double e = mf_ogden_stress(d->mode[i], m->N, mu, al, d->stretch[i]) - d->stress[i];
        rss += rel ? (e / P) * (e / P) : e * e;
        slog += rel ? log(P) : 0;
    }
    double n = (double)d->n;
    return n * log(fmax(rss, 1e-300) / n) + 2 * slog;
}

/* The exponent g of the noise's growth with the stress, sd ~ P^g, from the
 * data alone (a dense recording): each point's departure from the chord
 * of its neighbours (which a smooth curve at this sampling leaves near
 * zero), their median absolute size in the lower and the upper half of the
 * stresses against the halves' median stresses.  NAN where the stresses
 * span less than a factor of three or the halves hold fewer than 20. */
static double noise_growth(const mf_hyper_data *d)
{
    size_t n = d->n;
    double *e = malloc(n * sizeof *e), *p = malloc(n * sizeof *p), g = NAN;
    size_t m = 0;
    for (size_t i = 1; e && p && i + 1 < n; i++) {
        if (d->mode[i - 1] != d->mode[i] || d->mode[i + 1] != d->mode[i])
            continue;
        double l0 = d->stretch[i - 1], l1 = d->stretch[i], l2 = d->stretch[i + 1];
        if (!(l0 < l1 && l1 < l2))
            continue;
        double w = (l1 - l0) / (l2 - l0);
        /* the chord's residual has variance sd^2 (1 + w^2 + (1-w)^2) */
        e[m] = fabs(d->stress[i] - ((1 - w) * d->stress[i - 1] + w * d->stress[i + 1])) /
               sqrt(1 + w * w + (1 - w) * (1 - w));
        p[m++] = fabs(d->stress[i]);
    }
    if (m >= 40) {
        double *ps = malloc(m * sizeof *ps), *lo = malloc(m * sizeof *lo),
               *hi = malloc(m * sizeof *hi), *plo = malloc(m * sizeof *plo),
               *phi = malloc(m * sizeof *phi);
        if (ps && lo && hi && plo && phi) {
            memcpy(ps, p, m * sizeof *ps);
            double med = mf_select(ps, m, m / 2);
            size_t a = 0, b = 0;
            for (size_t i = 0; i < m; i++) {
                if (p[i] < med) {
                    lo[a] = e[i];
                    plo[a++] = p[i];
                } else {
                    hi[b] = e[i];
                    phi[b++] = p[i];
                }
            }
            if (a >= 20 && b >= 20) {
                double slo = mf_select(lo, a, a / 2), shi = mf_select(hi, b, b / 2);
                double mlo = mf_select(plo, a, a / 2), mhi = mf_select(phi, b, b / 2);
                if (mhi > 3 * mlo && slo > 0 && shi > 0)
                    g = log(shi / slo) / log(mhi / mlo);
            }
        }
        free(ps);
        free(lo);
        free(hi);
        free(plo);
        free(phi);
    }
    free(e);
    free(p);
    return g;
}

/* The weighting: as given, or (AUTO) the noise model of the data — from
 * the data alone where they are dense (noise_growth: relative when the
 * scatter grows at least as the square root of the stress), else by the
 * likelihood of a two-term fit under each (one term for few points). */
static int choose_weight(const mf_hyper_data *d, const mf_hyper_options *o,
                         mf_hyper_result *r)
{
    if (o->weight != MF_WEIGHT_AUTO) {
        r->weight = o->weight;
        snprintf(r->weight_note, sizeof r->weight_note, "%s (as given)",
                 o->weight == MF_WEIGHT_RELATIVE ? "relative" : "absolute");
        return MF_OK;
    }
    double g = noise_growth(d);
    if (isfinite(g)) {
        r->weight = g >= 0.5 ? MF_WEIGHT_RELATIVE : MF_WEIGHT_ABSOLUTE;
        snprintf(r->weight_note, sizeof r->weight_note,
                 "%s (estimated: the point-to-point scatter grows as the stress to the "
                 "power %.2f; --weight states it)", g >= 0.5 ? "relative" : "absolute", g);
        return MF_OK;
    }
    int N = d->n > 5 ? 2 : 1;
    mf_hyper_options t = *o;
    mf_hyper_model mr, ma;
    t.weight = MF_WEIGHT_RELATIVE;
    if (fit_ogden(d, &t, N, &mr) != MF_OK)
        return MF_ENOMEM;
    t.weight = MF_WEIGHT_ABSOLUTE;
    if (fit_ogden(d, &t, N, &ma) != MF_OK)
        return MF_ENOMEM;
    double lr = noise_model_n2ll(d, &mr, 1), la = noise_model_n2ll(d, &ma, 0);
    r->weight = lr <= la ? MF_WEIGHT_RELATIVE : MF_WEIGHT_ABSOLUTE;
    snprintf(r->weight_note, sizeof r->weight_note,
             "%s (estimated: the scatter is %s the stress, -2 ln L %.4g against %.4g for "
             "%s weights; --weight states it)",
             lr <= la ? "relative" : "absolute",
             lr <= la ? "proportional to" : "independent of", fmin(lr, la), fmax(lr, la),
             lr <= la ? "absolute" : "relative");
    return MF_OK;
}

/* The data without point i (for the refit that tells an influential
 * point's effect exactly). */
static int hyper_without(const mf_hyper_data *d, size_t skip, mf_hyper_data *s)
{
    mf_hyper_data_init(s);
    s->stretch = malloc(d->n * sizeof *s->stretch);
    s->stress = malloc(d->n * sizeof *s->stress);
    s->mode = malloc(d->n * sizeof *s->mode);
    if (!s->stretch || !s->stress || !s->mode) {
        mf_hyper_data_free(s);
        return MF_ENOMEM;
    }
    for (size_t i = 0; i < d->n; i++) {
        if (i == skip)
            continue;
        s->stretch[s->n] = d->stretch[i];
        s->stress[s->n] = d->stress[i];
        s->mode[s->n] = d->mode[i];
        s->count[d->mode[i]]++;
        s->lo[d->mode[i]] = fmin(s->lo[d->mode[i]], d->stretch[i]);
        s->hi[d->mode[i]] = fmax(s->hi[d->mode[i]], d->stretch[i]);
        s->n++;
    }
    s->cap = d->n;
    return MF_OK;
}

/* out = a^-1 for an m x m matrix (m <= 6; Gauss-Jordan with partial
 * pivoting, no allocation: it runs inside a fit that may be short of
 * memory); -1 when singular to working precision.  a is overwritten. */
static int invert_small(double *a, double *out, size_t m)
{
    assert(m <= 6);
    for (size_t i = 0; i < m; i++)
        for (size_t j = 0; j < m; j++)
            out[i * m + j] = i == j;
    double scale = 0;
    for (size_t i = 0; i < m * m; i++)
        scale = fmax(scale, fabs(a[i]));
    for (size_t c = 0; c < m; c++) {
        size_t piv = c;
        for (size_t r = c + 1; r < m; r++)
            if (fabs(a[r * m + c]) > fabs(a[piv * m + c]))
                piv = r;
        if (!(fabs(a[piv * m + c]) > 1e-14 * scale))
            return -1;
        for (size_t j = 0; j < m; j++) {
            double t = a[c * m + j];
            a[c * m + j] = a[piv * m + j];
            a[piv * m + j] = t;
            t = out[c * m + j];
            out[c * m + j] = out[piv * m + j];
            out[piv * m + j] = t;
        }
        double d = a[c * m + c];
        for (size_t j = 0; j < m; j++) {
            a[c * m + j] /= d;
            out[c * m + j] /= d;
        }
        for (size_t r = 0; r < m; r++) {
            if (r == c)
                continue;
            double f = a[r * m + c];
            for (size_t j = 0; j < m; j++) {
                a[r * m + j] -= f * a[c * m + j];
                out[r * m + j] -= f * out[c * m + j];
            }
        }
    }
    return 0;
}

/* The point that moves the chosen model's mu0 most (Belsley, Kuh & Welsch's
 * DFBETA on the weighted joint problem: without point i the parameters
 * move by -(J'J)^-1 J_i' r_i / (1 - h_ii)), then an exact refit without it
 * when that linearised change exceeds mu0's 95 % interval: one point may
 * not decide a fit unseen.
 * Returns: MF_OK (r->influence set) or MF_ENOMEM. */
static int influence(const mf_hyper_data *d, const mf_hyper_options *o, mf_hyper_result *r)
{
    const mf_hyper_model *b = &r->ogden[r->best];
    mf_hyper_influence *f = &r->influence;
    *f = (mf_hyper_influence){0, NAN, NAN, 0, NAN, NAN, NAN, NAN, 0};
    size_t np = b->np, n = d->n;
    if (n <= np + 1)
        return MF_OK;
    double p[6];
    for (int k = 0; k < b->N; k++) {
        p[2 * k] = b->p[2 * k] * b->p[2 * k + 1]; /* c = mu * alpha */
        p[2 * k + 1] = b->p[2 * k + 1];
    }
    struct joint jd = {d, b->N, r->weight};
    double *J = malloc(n * np * sizeof *J), *res = malloc(n * sizeof *res);
    double A[36], Ai[36];
    int rc = J && res ? MF_OK : MF_ENOMEM;
    if (rc == MF_OK && (joint_jac(p, J, &jd) != 0 || joint_resid(p, res, &jd) != 0))
        rc = -1;
    if (rc == MF_OK) {
        for (size_t a = 0; a < np; a++)
            for (size_t c = 0; c < np; c++) {
                double v = 0;
                for (size_t i = 0; i < n; i++)
                    v += J[i * np + a] * J[i * np + c];
                A[a * np + c] = v;
            }
        if (invert_small(A, Ai, np) != 0)
            rc = -1;
    }
    double worst = -1;
    for (size_t i = 0; rc == MF_OK && i < n; i++) {
        double u[6], h = 0, dmu0 = 0;
        for (size_t a = 0; a < np; a++) {
            u[a] = 0;
            for (size_t c = 0; c < np; c++)
                u[a] += Ai[a * np + c] * J[i * np + c];
            h += J[i * np + a] * u[a];
        }
        if (!(h < 1 - 1e-9))
            continue;
        for (int k = 0; k < b->N; k++)
            dmu0 -= 0.5 * u[2 * k] * res[i] / (1 - h);
        if (isfinite(dmu0) && fabs(dmu0) > worst) {
            worst = fabs(dmu0);
            *f = (mf_hyper_influence){i, d->stretch[i], d->stress[i], d->mode[i], h, dmu0,
                                      NAN, NAN, 0};
        }
    }
    free(J);
    free(res);
    if (rc != MF_OK)
        return rc == MF_ENOMEM ? rc : MF_OK; /* a singular J'J: no influence to tell */
    if (!(worst > 1.96 * b->se_mu0))
        return MF_OK;
    /* the refit chooses its model again: a point that decides the fit
     * may have decided its number of terms too */
    mf_hyper_data w;
    mf_hyper_model ms[3];
    memset(ms, 0, sizeof ms);
    mf_hyper_options t = *o;
    t.weight = r->weight;
    int wb;
    if (hyper_without(d, f->index, &w) != MF_OK)
        return MF_ENOMEM;
    rc = select_ogden(&w, &t, ms, &wb);
    mf_hyper_data_free(&w);
    if (rc != MF_OK)
        return rc;
    if (wb < 0)
        return MF_OK; /* no stable model without it: nothing to compare */
    const mf_hyper_model m = ms[wb];
    f->mu0_without = m.mu0;
    f->se_mu0_without = m.se_mu0;
    f->dominates = fabs(m.mu0 - b->mu0) > 1.96 * b->se_mu0;
    if (f->dominates)
        mf_warn(&r->warnings, MF_SEV_WARNING, "silicone",
                "one point decides the fit: without the %s point at stretch %.4g (%.4g MPa, "
                "leverage %.2f) mu0 = %.4g +/- %.2g MPa instead of %.4g +/- %.2g MPa, beyond "
                "its 95 %% interval (a misread or digitised point, or the weighting: %s)",
                mf_mode_name(f->mode), f->stretch, f->stress_Pa * 1e-6, f->leverage,
                m.mu0 * 1e-6, m.se_mu0 * 1e-6, b->mu0 * 1e-6, b->se_mu0 * 1e-6,
                r->weight_note);
    return MF_OK;
}

/* The data's own small-strain shear modulus: the neo-Hookean stress
 * P = mu (lambda - lambda^-k) (k = 2, 5, 3 uniaxial, equibiaxial, planar),
 * whose slope at lambda = 1 is every model's 3 mu (or 6 mu, 4 mu), through
 * the points below stretch 1.1 by least squares, with the 5 % the
 * neo-Hookean form can miss over that range added to its error; the
 * chosen model's mu0 is flagged when it disagrees beyond both errors. */
static void initial_slope(const mf_hyper_data *d, mf_hyper_result *r)
{
    static const double kexp[MF_NMODES] = {2, 5, 3};
    double sxx = 0, sxy = 0;
    size_t m = 0;
    for (size_t i = 0; i < d->n; i++)
        if (d->stretch[i] > 1 && d->stretch[i] <= 1.1) {
            double x = d->stretch[i] - pow(d->stretch[i], -kexp[d->mode[i]]);
            sxx += x * x;
            sxy += x * d->stress[i];
            m++;
        }
    r->mu_initial = r->se_mu_initial = NAN;
    if (m < 3 || !(sxx > 0))
        return;
    double mu = sxy / sxx, rss = 0;
    for (size_t i = 0; i < d->n; i++)
        if (d->stretch[i] > 1 && d->stretch[i] <= 1.1) {
            double x = d->stretch[i] - pow(d->stretch[i], -kexp[d->mode[i]]);
            rss += (d->stress[i] - mu * x) * (d->stress[i] - mu * x);
        }
    r->mu_initial = mu;
    r->se_mu_initial = sqrt(rss / (double)(m - 1) / sxx + 0.05 * mu * 0.05 * mu);
    const mf_hyper_model *b = &r->ogden[r->best];
    double tol = 2 * hypot(r->se_mu_initial, isfinite(b->se_mu0) ? b->se_mu0 : 0);
    if (fabs(b->mu0 - mu) > tol)
        mf_warn(&r->warnings, MF_SEV_WARNING, "silicone",
                "mu0 = %.4g MPa disagrees with the data's own initial slope, mu = %.4g +/- "
                "%.2g MPa (neo-Hookean through the %zu points below stretch 1.1): the model "
                "misses small strains (one point deciding the fit, the weighting, or a toe: "
                "%s)", b->mu0 * 1e-6, mu * 1e-6, r->se_mu_initial * 1e-6, m, r->weight_note);
}

static int hyper_fit_run(const mf_hyper_data *d, const mf_hyper_options *o,
                 mf_hyper_result *r, mf_error *err)
{
    mf_hyper_options defo;
    if (!o) {
        mf_hyper_options_default(&defo);
        o = &defo;
    }
    memset(r, 0, sizeof *r); /* the caller clears a used one first */
    r->influence.index = 0;
    r->mu_initial = r->se_mu_initial = NAN;
    char fb[1200];
    if (d->n < 4)
        return mf_fail(err, MF_EINPUT,
                       "%s: %zu points off the undeformed state; "
                       "at least 4 are needed for a hyperelastic fit",
                       files_of(d, -1, fb, sizeof fb), d->n);
    for (int m = 0; m < MF_NMODES; m++) {
        r->modes_present += d->count[m] > 0;
        /* a constant stretch (a stuck extensometer, a file of one point
         * repeated) determines no model: the curve needs a range */
        if (d->count[m] && d->hi[m] - d->lo[m] < 0.01)
            return mf_fail(err, MF_EINPUT,
                           "%s: the %s stretch spans only %.4g to %.4g; "
                           "expected a loading over a range of stretches",
                           files_of(d, m, fb, sizeof fb), mf_mode_name(m), d->lo[m],
                           d->hi[m]);
    }
    if (choose_weight(d, o, r) != MF_OK)
        return mf_fail(err, MF_ENOMEM, "%s: out of memory", files_of(d, -1, fb, sizeof fb));
    mf_hyper_options ow = *o;
    ow.weight = r->weight;
    o = &ow;
    if (select_ogden(d, o, r->ogden, &r->best) != MF_OK)
        return mf_fail(err, MF_ENOMEM, "%s: out of memory", files_of(d, -1, fb, sizeof fb));
    for (int k = 0; k < 3; k++)
        fit_comparison(d, k, o->weight, &r->cmp[k]);
    if (r->best < 0)
        return mf_fail(err, MF_ENOCONV,
                       "%s: no Ogden model is stable over the data (Drucker) with its "
                       "exponents inside the search's bounds: the fit is rejected",
                       files_of(d, -1, fb, sizeof fb));
    if (r->modes_present == 1) {
        int m = d->count[MF_UNIAXIAL] ? MF_UNIAXIAL
                                      : (d->count[MF_EQUIBIAXIAL] ? MF_EQUIBIAXIAL
                                                                  : MF_PLANAR);
        mf_warn(&r->warnings, MF_SEV_NOTE, "silicone",
                 "fitted to %s data only: the other modes are extrapolations "
                 "the data do not constrain (check them with --validate)",
                 mf_mode_name(m));
    }
    mf_warnings_append(&r->warnings, &d->notes);
    if (influence(d, o, r) == MF_ENOMEM)
        return mf_fail(err, MF_ENOMEM, "%s: out of memory", files_of(d, -1, fb, sizeof fb));
    initial_slope(d, r);
    lack_of_fit(d, r);
    return MF_OK;
}

/* GSL's handler is off inside (matfit/guard.h). */
int mf_hyper_fit(const mf_hyper_data *d, const mf_hyper_options *o,
                 mf_hyper_result *r, mf_error *err)
{
    MF_GUARD_BEGIN;
    int rc = hyper_fit_run(d, o, r, err);
    MF_GUARD_END;
    return rc;
}

void mf_hyper_result_clear(mf_hyper_result *r)
{
    mf_warnings_free(&r->warnings);
}
