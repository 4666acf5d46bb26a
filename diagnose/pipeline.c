/* The diagnosis pipeline (include/matfit/diagnose.h). */
#include "matfit/diagnose.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "matfit/stats.h"

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Robust and efficient variance of zero-mean x: the mean of the smallest
 * 98 % of the squares, divided by its value for a normal variable
 * (E[x²; |x| < z₀.₉₉]/0.98 = 0.87346 σ²), so the few samples at a kink of
 * the signal are ignored at little cost in precision. */
static double robust_var(const double *x, size_t n)
{
    double *c = malloc(n * sizeof *c);
    if (!c)
        return NAN;
    for (size_t i = 0; i < n; i++)
        c[i] = x[i] * x[i];
    qsort(c, n, sizeof *c, cmp_double);
    size_t m = (size_t)(0.98 * (double)n);
    if (m < 1)
        m = 1;
    double s = 0;
    for (size_t i = 0; i < m; i++)
        s += c[i];
    free(c);
    return s / (double)m / 0.87346;
}

/* For AR(1) noise of variance σ² and coefficient φ, third differences at
 * lag k, x[i] − 3x[i+k] + 3x[i+2k] − x[i+3k], have variance σ²·g(φ^k) with
 * g(x) = 20 − 30x + 12x² − 2x³; the ratio g(φ²)/g(φ) is monotone in φ
 * (0.35 at −0.5, 1 at 0, 1.99 at 0.9).  Third differences cancel the
 * signal's local slope and curvature (what remains is its third derivative
 * times Δt³), and robust variances ignore the few samples at a kink, so φ
 * and σ come from the data alone. */
static double g3(double x)
{
    return 20 - 30 * x + 12 * x * x - 2 * x * x * x;
}

static double ratio_lag(double f)
{
    return g3(f * f) / g3(f);
}

/* The noise sd from third differences, given φ. */
static double sd_given_phi(const double *y, size_t n, double f)
{
    if (n < 12)
        return NAN;
    double *a = malloc(n * sizeof *a);
    if (!a)
        return NAN;
    for (size_t i = 0; i + 3 < n; i++)
        a[i] = y[i] - 3 * y[i + 1] + 3 * y[i + 2] - y[i + 3];
    double v1 = robust_var(a, n - 3);
    free(a);
    return sqrt(v1 / g3(f));
}

void mf_noise_ar1(const double *y, size_t n, double *sd, double *phi)
{
    *sd = NAN;
    *phi = 0;
    if (n < 12)
        return;
    double *a = malloc(n * sizeof *a), *b = malloc(n * sizeof *b);
    if (!a || !b) {
        free(a);
        free(b);
        return;
    }
    for (size_t i = 0; i + 3 < n; i++)
        a[i] = y[i] - 3 * y[i + 1] + 3 * y[i + 2] - y[i + 3];
    for (size_t i = 0; i + 6 < n; i++)
        b[i] = y[i] - 3 * y[i + 2] + 3 * y[i + 4] - y[i + 6];
    double v1 = robust_var(a, n - 3), v2 = robust_var(b, n - 6);
    double R = v2 / v1;
    double lo = -0.5, hi = 0.95, f;
    if (R <= ratio_lag(lo))
        f = lo;
    else if (R >= ratio_lag(hi))
        f = hi;
    else {
        for (int it = 0; it < 60; it++) {
            double mid = 0.5 * (lo + hi);
            if (ratio_lag(mid) < R)
                lo = mid;
            else
                hi = mid;
        }
        f = 0.5 * (lo + hi);
    }
    *phi = f;
    *sd = sqrt(v1 / g3(f));
    free(a);
    free(b);
}

void mf_diag_result_free(mf_diag_result *r)
{
    if (!r)
        return;
    free(r->model_base);
    free(r->model_best);
    free(r);
}

/* ---- fitting -------------------------------------------------------- */

struct fitctx {
    const mf_diag_model *m;
    int mech;
    double phi;
    double *model;
};

/* Whitened residuals: u_i = e_i − φ·e_{i−1}, u_0 = e_0·√(1−φ²). */
static int white_resid(const double *p, double *r, void *data)
{
    struct fitctx *f = data;
    const mf_diag_model *m = f->m;
    if (m->simulate(m->ctx, f->mech, p, f->model) != 0)
        return -1;
    double prev = 0;
    for (size_t i = 0; i < m->n; i++) {
        double e = m->y[i] - f->model[i];
        r[i] = i ? e - f->phi * prev : e * sqrt(1 - f->phi * f->phi);
        prev = e;
    }
    return 0;
}

struct fit_out {
    double p[MF_DIAG_MAXP + 3], se[MF_DIAG_MAXP + 3];
    double chi2;
    int ok;
};

static void fit_one(const mf_diag_model *m, int mech, double phi,
                    const double *start, double *model, double stop_chi2,
                    const double *fix, struct fit_out *out)
{
    size_t nb = m->nbase, ne = mech >= 0 ? m->mech[mech].nextra : 0;
    size_t np = nb + ne;
    mf_lsq_param par[MF_DIAG_MAXP + 3];
    for (size_t j = 0; j < nb; j++) {
        par[j] = m->base[j];
        par[j].value = start[j];
    }
    const mf_mechanism *me = mech >= 0 ? &m->mech[mech] : NULL;
    struct fitctx f = {m, mech, phi, model};
    mf_lsq_options o;
    mf_lsq_options_default(&o);
    o.max_iter = 80;
    o.polish = 0; /* BIC needs chi-square to a part in 1e4, not 1e12 */
    o.methods = 2;
    out->ok = 0;
    out->chi2 = HUGE_VAL;
    /* starts: the nested value (the base solution itself), then the
     * registry's further starts */
    size_t ns = me && !fix ? 1 + me->nstarts : 1;
    for (size_t s = 0; s < ns; s++) {
        /* further starts only while the fit is still far from the floor */
        if (s > 0 && out->ok && out->chi2 < 1.05 * (double)m->n * stop_chi2)
            break;
        for (size_t j = 0; j < ne; j++) {
            double v = s == 0 ? me->nested[j] : me->starts[s - 1][j];
            par[nb + j] = mf_lsq_par_bounded(me->names[j], me->units[j], v,
                                             me->lo[j], me->hi[j]);
            if (fix) {
                /* the evidence's value, held (a parameter at it, not fitted) */
                par[nb + j] = mf_lsq_par(me->names[j], me->units[j], fix[j]);
                par[nb + j].fixed = 1;
            }
        }
        mf_lsq_problem pb = {.n = m->n, .np = np, .params = par,
                             .f = white_resid, .data = &f};
        mf_lsq_result *res = mf_lsq_result_alloc(m->n, np);
        if (!res)
            return;
        /* a start that cannot run is not a candidate (out->ok stays as it
         * was): its message would add nothing to the diagnosis */
        mf_error lerr = {0};
        int rc = mf_lsq_fit(&pb, &o, res, &lerr);
        if (mf_lsq_ran(rc) && res->chi2 < out->chi2) {
            out->chi2 = res->chi2;
            memcpy(out->p, res->value, np * sizeof *out->p);
            memcpy(out->se, res->se, np * sizeof *out->se);
            out->ok = 1;
        }
        mf_lsq_result_free(res);
    }
}

static double bic(double chi2, size_t n, size_t k)
{
    return (double)n * log(chi2 / (double)n) + (double)k * log((double)n);
}

/* ---- the pipeline --------------------------------------------------- */

/* 1. The noise floor, from the data alone: AR(1) of the whole record,
 * pooled with the quiet stretch before the drive where there is one. */
static void noise_floor(const mf_diag_model *m, mf_diag_result *r)
{
    size_t n = m->n;
    mf_noise_ar1(m->y, n, &r->noise_sd, &r->phi);
    if (m->quiet_end >= 30) {
        /* the quiet stretch before the drive: a flat record of the noise */
        double s, f;
        mf_noise_ar1(m->y, m->quiet_end, &s, &f);
        double *q = malloc(m->quiet_end * sizeof *q);
        if (q) {
            double mean = 0;
            for (size_t i = 0; i < m->quiet_end; i++)
                mean += m->y[i];
            mean /= (double)m->quiet_end;
            for (size_t i = 0; i < m->quiet_end; i++)
                q[i] = m->y[i] - mean;
            double a1 = mf_acf1(q, m->quiet_end), sdq = mf_sd(q, m->quiet_end);
            /* pool the two estimates of φ, weighted by their lengths */
            double wq = (double)m->quiet_end / (double)n;
            r->phi = (1 - wq) * r->phi + wq * a1;
            r->noise_sd = (1 - wq) * r->noise_sd + wq * sdq;
            free(q);
        }
    }
    r->innov_sd = r->noise_sd * sqrt(1 - r->phi * r->phi);

}

/* 2. The base fit, whitened by the AR(1) noise, into base and
 * r->model_base; work holds the raw and u the whitened residuals.
 * MF_ENOCONV when the base model cannot be fitted. */
static int base_fit(const mf_diag_model *m, mf_diag_result *r, double *work, double *u,
                    struct fit_out *base, mf_error *err)
{
    size_t n = m->n;
    double start[MF_DIAG_MAXP + 3];
    for (size_t j = 0; j < m->nbase; j++)
        start[j] = m->base[j].value;
    fit_one(m, -1, r->phi, start, r->model_base, 0, NULL, base);
    if (!base->ok)
        return mf_fail(err, MF_ENOCONV,
                       "diagnosis: the base model could not be fitted to the "
                       "recording");
    /* A second estimate of φ: the base residuals' lag-1 autocorrelation
     * (accurate on a clean record, inflated by a mismatch, never deflated
     * by one).  Where it is the smaller, the difference-based value was
     * inflated by the signal (it is ill-conditioned at large φ), and the
     * residuals' value is taken. */
    /* (from an ordinary fit: whitening with an overestimated φ would let
     * the fit follow the noise's slow part and bias the residuals' φ low) */
    struct fit_out ols;
    fit_one(m, -1, 0.0, base->p, r->model_base, 0, NULL, &ols);
    m->simulate(m->ctx, -1, ols.ok ? ols.p : base->p, r->model_base);
    for (size_t i = 0; i < n; i++)
        work[i] = m->y[i] - r->model_base[i];
    double phi_res = mf_acf1(work, n);
    if (phi_res < r->phi && phi_res > -0.5) {
        r->phi = phi_res;
        r->noise_sd = sd_given_phi(m->y, n, r->phi);
        r->innov_sd = r->noise_sd * sqrt(1 - r->phi * r->phi);
        fit_one(m, -1, r->phi, base->p, r->model_base, 0, NULL, base);
    }
    memcpy(r->base_p, base->p, m->nbase * sizeof *r->base_p);
    memcpy(r->base_se, base->se, m->nbase * sizeof *r->base_se);
    m->simulate(m->ctx, -1, base->p, r->model_base);
    double ss = 0;
    for (size_t i = 0; i < n; i++) {
        work[i] = m->y[i] - r->model_base[i];
        ss += work[i] * work[i];
        u[i] = i ? work[i] - r->phi * work[i - 1] : work[i] * sqrt(1 - r->phi * r->phi);
    }
    r->rmse_before = sqrt(ss / n);
    r->white_rms_before = sqrt(base->chi2 / n);

    return MF_OK;
}

/* 3. Locate: white at the floor, or not; the windows whose whitened RMS or
 * raw-residual mean is beyond the noise, merged into regions. */
static void locate(const mf_diag_model *m, mf_diag_result *r, const double *work,
                   const double *u)
{
    size_t n = m->n;
    r->dw = mf_durbin_watson(u, n);
    r->runs_z = mf_runs_z(u, n);
    double ratio = r->white_rms_before / r->innov_sd;
    r->mismatch = ratio > 1.2 || r->runs_z < -6;
    /* windowed RMS of the whitened residuals, and of their running mean */
    size_t w = n / 25 > 10 ? n / 25 : 10;
    int *flag = calloc(n, sizeof *flag);
    for (size_t i = 0; flag && i + w <= n; i += w / 2 ? w / 2 : 1) {
        double s2 = 0, s1 = 0;
        for (size_t k = i; k < i + w; k++) {
            s2 += u[k] * u[k];
            s1 += work[k];
        }
        double rms = sqrt(s2 / w);
        /* a raw-residual mean beyond 4 sd of its own noise (coloured) */
        double sd_mean = r->noise_sd * sqrt((1 + r->phi) / (1 - r->phi) / w);
        if (rms > 2.0 * r->innov_sd || fabs(s1 / w) > 4.5 * sd_mean)
            for (size_t k = i; k < i + w; k++)
                flag[k] = 1;
    }
    for (size_t i = 0; flag && i < n && r->nregions < MF_DIAG_MAXREG;) {
        if (!flag[i]) {
            i++;
            continue;
        }
        size_t j = i;
        while (j < n && flag[j])
            j++;
        r->region_from[r->nregions] = m->t[i];
        r->region_to[r->nregions] = m->t[j - 1];
        r->nregions++;
        i = j;
    }
    free(flag);
    if (r->nregions)
        r->mismatch = 1;
}

/* 4–5. Every mechanism of the registry, fitted from the base solution,
 * never worse than the base it extends; the best by ΔBIC.  Returns the
 * best ΔBIC. */
static double try_mechanisms(const mf_diag_model *m, mf_diag_result *r,
                             const struct fit_out *base, double *work)
{
    size_t n = m->n;
    double best_d = -HUGE_VAL;
    double bic_base = bic(base->chi2, n, m->nbase);
    double excess0 = r->rmse_before * r->rmse_before - r->noise_sd * r->noise_sd;
    r->best = r->runner_up = -1;
    for (size_t k = 0; k < m->nmech && k < MF_DIAG_MAXMECH; k++) {
        mf_diag_candidate *c = &r->cand[r->ncand++];
        c->mech = &m->mech[k];
        struct fit_out f;
        fit_one(m, (int)k, r->phi, base->p, work, r->innov_sd * r->innov_sd, NULL, &f);
        if (!f.ok || f.chi2 > base->chi2) {
            /* never worse than the base it extends */
            memcpy(f.p, base->p, m->nbase * sizeof *f.p);
            for (size_t j = 0; j < c->mech->nextra; j++)
                f.p[m->nbase + j] = c->mech->nested[j];
            memset(f.se, 0, sizeof f.se);
            f.chi2 = base->chi2;
        }
        memcpy(c->p, f.p, sizeof c->p);
        memcpy(c->se, f.se, sizeof c->se);
        c->ok = 1;
        c->rmse_white = sqrt(f.chi2 / n);
        m->simulate(m->ctx, (int)k, f.p, work);
        double s2 = 0;
        for (size_t i = 0; i < n; i++)
            s2 += (m->y[i] - work[i]) * (m->y[i] - work[i]);
        c->rmse = sqrt(s2 / n);
        c->delta_bic = bic_base - bic(f.chi2, n, m->nbase + c->mech->nextra);
        /* explained: of the residual variance above the noise floor */
        double excess = c->rmse * c->rmse - r->noise_sd * r->noise_sd;
        c->explained = excess0 > 0 ? fmax(0, 1 - fmax(excess, 0) / excess0) : 0;
        if (c->delta_bic > best_d) {
            best_d = c->delta_bic;
            r->best = (int)r->ncand - 1;
        }
    }
    /* the evidence's variant of its mechanism: no extra parameter fitted
     * (BIC counts none), beside the free one */
    r->evid_cand = -1;
    if (m->has_evidence && m->evid_mech >= 0 && (size_t)m->evid_mech < m->nmech &&
        r->ncand < MF_DIAG_MAXMECH) {
        int k = m->evid_mech;
        const mf_mechanism *me = &m->mech[k];
        struct fit_out f;
        fit_one(m, k, r->phi, base->p, work, r->innov_sd * r->innov_sd, m->evid_value, &f);
        if (f.ok) {
            mf_diag_candidate *c = &r->cand[r->ncand++];
            c->mech = me;
            c->evidence = 1;
            memcpy(c->p, f.p, sizeof c->p);
            memcpy(c->se, f.se, sizeof c->se);
            c->ok = 1;
            c->rmse_white = sqrt(f.chi2 / n);
            m->simulate(m->ctx, k, f.p, work);
            double s2 = 0;
            for (size_t i = 0; i < n; i++)
                s2 += (m->y[i] - work[i]) * (m->y[i] - work[i]);
            c->rmse = sqrt(s2 / n);
            c->delta_bic = bic_base - bic(f.chi2, n, m->nbase);
            double excess = c->rmse * c->rmse - r->noise_sd * r->noise_sd;
            c->explained = excess0 > 0 ? fmax(0, 1 - fmax(excess, 0) / excess0) : 0;
            r->evid_cand = (int)r->ncand - 1;
            /* the free variant of the same mechanism */
            double free_d = -HUGE_VAL;
            for (size_t j = 0; j + 1 < r->ncand; j++)
                if (r->cand[j].mech == me && !r->cand[j].evidence)
                    free_d = r->cand[j].delta_bic;
            r->evid_agrees = c->delta_bic >= free_d - 10;
            if (c->delta_bic > best_d) {
                best_d = c->delta_bic;
                r->best = r->evid_cand;
            }
        }
    }
    return best_d;
}

/* Of the mechanisms the data cannot tell from the best, the simplest; the
 * BIC weights; the runner-up. */
static void choose(mf_diag_result *r, double best_d)
{
    if (r->best >= 0) {
        const mf_diag_candidate *b = &r->cand[r->best];
        for (size_t k = 0; k < r->ncand; k++) {
            const mf_diag_candidate *c = &r->cand[k];
            /* another mechanism (the evidence's variant of the same one is
             * not a rival: its agreement is said apart) */
            if ((int)k != r->best && c->mech != b->mech && c->delta_bic >= b->delta_bic - 2 &&
                c->delta_bic >= 10)
                r->indistinct[k] = 1;
        }
        for (size_t k = 0; k < r->ncand; k++)
            if (r->indistinct[k] && r->cand[k].mech->nextra < b->mech->nextra) {
                r->best = (int)k;
                b = &r->cand[k];
            }
        double wsum = 0;
        for (size_t k = 0; k < r->ncand; k++)
            wsum += exp(0.5 * (r->cand[k].delta_bic - best_d));
        for (size_t k = 0; k < r->ncand; k++)
            r->cand[k].weight = exp(0.5 * (r->cand[k].delta_bic - best_d)) / wsum;
        double second = -HUGE_VAL;
        for (size_t k = 0; k < r->ncand; k++)
            if ((int)k != r->best && r->cand[k].delta_bic > second) {
                second = r->cand[k].delta_bic;
                r->runner_up = (int)k;
            }
        r->indistinct[r->best] = 0;
    }
}

/* 6. The verdict: the best mechanism when it gains ΔBIC ≥ 10 and explains
 * ≥ 90 % of the excess variance, `unexplained` otherwise. */
static void verdict(const mf_diag_model *m, mf_diag_result *r)
{
    size_t n = m->n;
    const mf_diag_candidate *b = r->best >= 0 ? &r->cand[r->best] : NULL;
    if (b && b->delta_bic >= 10 && b->explained >= 0.90)
        snprintf(r->verdict, sizeof r->verdict, "%s", b->mech->id);
    else
        snprintf(r->verdict, sizeof r->verdict, "unexplained");
    r->explained = b ? b->explained : 0;
    if (b) {
        m->simulate(m->ctx, (int)(b->mech - m->mech), b->p, r->model_best); /* its mechanism */
        r->rmse_after = b->rmse;
    } else {
        memcpy(r->model_best, r->model_base, n * sizeof *r->model_best);
        r->rmse_after = r->rmse_before;
    }
}

int mf_diagnose(const mf_diag_model *m, mf_diag_result **out, mf_error *err)
{
    size_t n = m->n;
    if (n < 30)
        return mf_fail(err, MF_EINPUT,
                       "diagnosis needs at least 30 samples, the recording has "
                       "%zu",
                       n);
    mf_diag_result *r = calloc(1, sizeof *r);
    double *work = malloc(n * sizeof *work), *u = malloc(n * sizeof *u);
    if (!r || !work || !u) {
        free(r);
        free(work);
        free(u);
        return mf_fail(err, MF_ENOMEM, "out of memory");
    }
    r->evid_cand = -1;
    r->n = n;
    r->model_base = malloc(n * sizeof *r->model_base);
    r->model_best = malloc(n * sizeof *r->model_best);
    if (!r->model_base || !r->model_best) {
        free(work);
        free(u);
        mf_diag_result_free(r);
        return mf_fail(err, MF_ENOMEM, "out of memory");
    }
    noise_floor(m, r);
    struct fit_out base;
    int rc = base_fit(m, r, work, u, &base, err);
    if (rc != MF_OK) {
        free(work);
        free(u);
        mf_diag_result_free(r);
        return rc;
    }
    locate(m, r, work, u);
    if (!r->mismatch) {
        snprintf(r->verdict, sizeof r->verdict, "none");
        r->best = r->runner_up = -1;
        r->rmse_after = r->rmse_before;
        memcpy(r->model_best, r->model_base, n * sizeof *r->model_best);
    } else {
        choose(r, try_mechanisms(m, r, &base, work));
        verdict(m, r);
    }
    free(work);
    free(u);
    *out = r;
    return MF_OK;
}
