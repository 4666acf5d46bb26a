/* Incompressible hyperelastic fits (include/matfit/hyperelastic.h). */
#include "matfit/hyperelastic.h"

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
    o->weight = MF_WEIGHT_RELATIVE;
    o->maxeval = 200;
}

void mf_hyper_data_init(mf_hyper_data *d)
{
    memset(d, 0, sizeof *d);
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
    mf_hyper_data_init(d);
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
    const double *P = l ? mf_dataset_column(ds, "nominal_stress_MPa", err) : NULL;
    if (!P)
        return mf_error_at(err, mf_dataset_path(ds));
    if (!d->first_file[mode] && !(d->first_file[mode] = strdup(mf_dataset_path(ds))))
        return mf_fail(err, MF_ENOMEM, "%s: out of memory", mf_dataset_path(ds));
    d->files[mode]++;
    size_t n = mf_dataset_rows(ds);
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
    const double *P = l ? mf_dataset_column(ds, "nominal_stress_MPa", err) : NULL;
    if (!P)
        return mf_error_at(err, mf_dataset_path(ds));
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

/* Non-negative least squares for N ≤ 3, exactly: every active set. */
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
    if (!m->unstable_in_data && (m->stable_lo > 0.051 || m->stable_hi < 19.9))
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

static int hyper_fit_run(const mf_hyper_data *d, const mf_hyper_options *o,
                 mf_hyper_result *r, mf_error *err)
{
    mf_hyper_options defo;
    if (!o) {
        mf_hyper_options_default(&defo);
        o = &defo;
    }
    memset(r, 0, sizeof *r); /* the caller clears a used one first */
    r->weight = o->weight;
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
    double best = HUGE_VAL;
    r->best = -1;
    for (int N = 1; N <= 3; N++) {
        if (o->terms && N != o->terms)
            continue;
        if ((size_t)(2 * N + 1) >= d->n)
            continue;
        if (fit_ogden(d, o, N, &r->ogden[N - 1]) != MF_OK)
            return mf_fail(err, MF_ENOMEM, "%s: out of memory",
                           files_of(d, -1, fb, sizeof fb));
        const mf_hyper_model *m = &r->ogden[N - 1];
        if (!m->unstable_in_data && m->aicc < best) {
            best = m->aicc;
            r->best = N - 1;
        }
    }
    for (int k = 0; k < 3; k++)
        fit_comparison(d, k, o->weight, &r->cmp[k]);
    if (r->best < 0)
        return mf_fail(err, MF_ENOCONV,
                       "%s: no Ogden model is stable over the data (Drucker): the "
                       "fit is rejected",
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
