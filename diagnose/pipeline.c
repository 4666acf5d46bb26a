/* The diagnosis pipeline (include/matfit/diagnose.h). */
#include "matfit/diagnose.h"

#include <assert.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "matfit/noise.h"
#include "matfit/stats.h"
#include "internal.h"

void mf_diag_result_free(mf_diag_result *r)
{
    if (!r)
        return;
    free(r->model_base);
    free(r->model_best);
    free(r->empirical.model);
    free(r);
}

void mf_diag_options_default(mf_diag_options *o)
{
    memset(o, 0, sizeof *o);
    o->pairs = 1;
    o->empirical = 1;
    o->limits = 1;
    o->replicates = 32;
    o->seed = 1;
    o->threads = 1;
}

/* ---- fitting -------------------------------------------------------- */

size_t mf_diag_np(const mf_diag_model *m, unsigned mask)
{
    size_t np = m->nbase;
    for (size_t k = 0; k < m->nmech; k++)
        if (mask & (1u << k))
            np += m->mech[k].nextra;
    return np;
}

size_t mf_diag_offset(const mf_diag_model *m, unsigned mask, size_t k)
{
    return mf_diag_np(m, mask & ((1u << k) - 1));
}

struct fitctx {
    const mf_diag_model *m;
    unsigned mask;
    double phi;
    double *model;
    /* forward differences need the residual at p: the last one computed */
    size_t np;
    const mf_lsq_param *par;
    double last_p[MF_DIAG_NP];
    double *last_r, *rp;     /* [n] */
    int have_last;
};

/* Whitened residuals: u_i = e_i − φ·e_{i−1}, u_0 = e_0·√(1−φ²). */
static int residuals(struct fitctx *f, const double *p, double *r)
{
    const mf_diag_model *m = f->m;
    if (m->simulate(m->ctx, f->mask, p, f->model) != 0)
        return -1;
    double prev = 0;
    for (size_t i = 0; i < m->n; i++) {
        double e = m->y[i] - f->model[i];
        r[i] = i ? e - f->phi * prev : e * sqrt(1 - f->phi * f->phi);
        prev = e;
    }
    return 0;
}

static int white_resid(const double *p, double *r, void *data)
{
    struct fitctx *f = data;
    if (residuals(f, p, r) != 0)
        return -1;
    if (f->last_r) {
        memcpy(f->last_p, p, f->np * sizeof *p);
        memcpy(f->last_r, r, f->m->n * sizeof *r);
        f->have_last = 1;
    }
    return 0;
}

/* The Jacobian by forward differences (np + 1 simulations at most, np
 * when the residual at p was the last computed, as it is after each
 * accepted step): a diagnosis compares chi-squares by BIC to a part in
 * 10⁴, which forward differences give at half the cost of central ones. */
static int white_jac(const double *p, double *J, void *data)
{
    struct fitctx *f = data;
    size_t n = f->m->n, np = f->np;
    if (!f->have_last || memcmp(p, f->last_p, np * sizeof *p) != 0) {
        if (white_resid(p, f->last_r, f) != 0)
            return -1;
    }
    double q[MF_DIAG_NP];
    memcpy(q, p, np * sizeof *q);
    for (size_t k = 0; k < np; k++) {
        if (f->par[k].fixed) {
            for (size_t i = 0; i < n; i++)
                J[i * np + k] = 0;
            continue;
        }
        double h = 1.5e-8 * fmax(fabs(p[k]), 1e-3);
        /* step inwards at an upper bound */
        if (isfinite(f->par[k].upper) && p[k] + h > f->par[k].upper)
            h = -h;
        q[k] = p[k] + h;
        int rc = residuals(f, q, f->rp);
        q[k] = p[k];
        if (rc != 0)
            return -1;
        for (size_t i = 0; i < n; i++)
            J[i * np + k] = (f->rp[i] - f->last_r[i]) / h;
    }
    return 0;
}

void mf_diag_fit_mask(const mf_diag_model *m, unsigned mask, int add, double phi,
                      const double *start, double *model, double stop_chi2,
                      const double *fix, struct mf_diag_fit *out)
{
    size_t np = mf_diag_np(m, mask);
    assert(np <= MF_DIAG_NP);
    mf_lsq_param par[MF_DIAG_NP];
    for (size_t j = 0; j < m->nbase; j++) {
        par[j] = m->base[j];
        par[j].value = start[j];
    }
    for (size_t k = 0; k < m->nmech; k++) {
        if (!(mask & (1u << k)))
            continue;
        const mf_mechanism *me = &m->mech[k];
        size_t off = mf_diag_offset(m, mask, k);
        for (size_t j = 0; j < me->nextra; j++)
            par[off + j] = mf_lsq_par_bounded(me->names[j], me->units[j], start[off + j],
                                              me->lo[j], me->hi[j]);
    }
    const mf_mechanism *me = add >= 0 ? &m->mech[add] : NULL;
    size_t aoff = add >= 0 ? mf_diag_offset(m, mask, (size_t)add) : 0;
    double *last_r = malloc(m->n * sizeof *last_r), *rp = malloc(m->n * sizeof *rp);
    struct fitctx f = {m, mask, phi, model, np, par, {0}, last_r, rp, 0};
    mf_lsq_options o;
    mf_lsq_options_default(&o);
    o.max_iter = 80;
    o.polish = 0; /* BIC needs chi-square to a part in 1e4, not 1e12 */
    o.methods = 2;
    if (me) {
        /* a mechanism from its nested value: that start can sit where one
         * of its parameters has no gradient (a step of height zero has no
         * temperature); a budget that finds a real improvement, and the
         * further starts for the rest */
        o.max_iter = 40;
        o.methods = 1;
    }
    out->ok = 0;
    out->oom = 0;
    out->chi2 = HUGE_VAL;
    /* starts: the given one (the nested value: the base solution itself),
     * then the added mechanism's further starts */
    size_t ns = me && !fix ? 1 + me->nstarts : 1;
    size_t s0 = me && !fix && me->skip_nested && me->nstarts ? 1 : 0;
    if (mf_diag_np(m, mask) > m->nbase + (me ? me->nextra : 0)) {
        /* a second mechanism beside a fitted one: from its solution and
         * the registry's first further start, with a shorter budget */
        ns = ns > 2 ? 2 : ns;
        o.max_iter = 30;
    }
    for (size_t s = s0; s < ns; s++) {
        /* further starts only while the fit is still far from the floor */
        if (s > s0 && out->ok && out->chi2 < 1.05 * (double)m->n * stop_chi2)
            break;
        if (s > 0) {
            /* a further start explores: a shorter budget, one method */
            o.max_iter = 30;
            o.methods = 1;
        }
        for (size_t j = 0; me && j < me->nextra; j++) {
            if (s > 0)
                par[aoff + j].value = me->starts[s - 1][j];
            if (fix) {
                /* the evidence's value, held (a parameter at it, not fitted) */
                par[aoff + j] = mf_lsq_par(me->names[j], me->units[j], fix[j]);
                par[aoff + j].fixed = 1;
            }
        }
        f.have_last = 0;
        mf_lsq_problem pb = {.n = m->n, .np = np, .params = par, .f = white_resid,
                             .df = last_r && rp ? white_jac : NULL, .data = &f};
        mf_lsq_result *res = mf_lsq_result_alloc(m->n, np);
        if (!res) {
            out->oom = 1;
            break;
        }
        /* a start that cannot run is not a candidate (out->ok stays as it
         * was): its message would add nothing to the diagnosis */
        mf_error lerr = {0};
        int rc = mf_lsq_fit(&pb, &o, res, &lerr);
        if (mf_lsq_ran(rc) && res->chi2 < out->chi2) {
            out->chi2 = res->chi2;
            memcpy(out->p, res->value, np * sizeof *out->p);
            memcpy(out->se, res->se, np * sizeof *out->se);
            for (size_t a = 0; a < m->nbase; a++)
                for (size_t b = 0; b < m->nbase; b++)
                    out->corr[a * m->nbase + b] = res->corr[a * np + b];
            out->ok = 1;
        }
        mf_lsq_result_free(res);
    }
    free(last_r);
    free(rp);
}

double mf_diag_lag_step(double x, double Ta, double Tb, double tau, double h)
{
    double s = (Tb - Ta) / h, e = exp(-h / tau);
    return Tb - s * tau + (x - Ta + s * tau) * e;
}

double mf_diag_bic(double chi2, size_t n, size_t k)
{
    return (double)n * log(chi2 / (double)n) + (double)k * log((double)n);
}

void mf_diag_whiten(const double *e, double *u, size_t n, double phi)
{
    for (size_t i = n; i-- > 0;)
        u[i] = i ? e[i] - phi * e[i - 1] : e[0] * sqrt(1 - phi * phi);
}

void mf_diag_unwhiten(const double *u, double *e, size_t n, double phi)
{
    for (size_t i = 0; i < n; i++)
        e[i] = i ? u[i] + phi * e[i - 1] : u[0] / sqrt(1 - phi * phi);
}

int mf_diag_solve(double *A, size_t stride, size_t k, double *x)
{
#define AT(i, j) A[(i) * stride + (j)]
    for (size_t c = 0; c < k; c++) {
        size_t piv = c;
        for (size_t i = c + 1; i < k; i++)
            if (fabs(AT(i, c)) > fabs(AT(piv, c)))
                piv = i;
        if (!(fabs(AT(piv, c)) > 0))
            return -1;
        if (piv != c)
            for (size_t j = 0; j <= k; j++) {
                double t = AT(c, j);
                AT(c, j) = AT(piv, j);
                AT(piv, j) = t;
            }
        for (size_t i = 0; i < k; i++) {
            if (i == c)
                continue;
            double f = AT(i, c) / AT(c, c);
            for (size_t j = c; j <= k; j++)
                AT(i, j) -= f * AT(c, j);
        }
    }
    for (size_t i = 0; i < k; i++)
        x[i] = AT(i, k) / AT(i, i);
#undef AT
    return 0;
}

double mf_diag_project_out(const double *Q, size_t rank, double *u, size_t n)
{
    double removed = 0;
    for (size_t c = 0; c < rank; c++) {
        const double *q = Q + c * n;
        double d = 0;
        for (size_t i = 0; i < n; i++)
            d += q[i] * u[i];
        for (size_t i = 0; i < n; i++)
            u[i] -= d * q[i];
        removed += d * d;
    }
    return removed;
}

size_t mf_diag_jacobian(const mf_diag_model *m, unsigned mask, const double *p, size_t from,
                        size_t to, const double *mu, double *out)
{
    size_t n = m->n, c = 0;
    double q[MF_DIAG_NP];
    for (size_t j = from; j < to; j++) {
        if (j < m->nbase && m->base[j].fixed)
            continue;
        memcpy(q, p, mf_diag_np(m, mask) * sizeof *q);
        double h = 1e-6 * fmax(fabs(p[j]), 1e-3);
        q[j] += h;
        double *col = out + c * n;
        if (m->simulate(m->ctx, mask, q, col) != 0)
            return (size_t)-1;
        for (size_t i = 0; i < n; i++)
            col[i] = (col[i] - mu[i]) / h;
        c++;
    }
    return c;
}

size_t mf_diag_orthonormal(const double *A, size_t na, double phi, int whiten, double *Q,
                           size_t rank, size_t n)
{
    for (size_t c = 0; c < na; c++) {
        double *col = Q + rank * n, n0 = 0, nn = 0;
        if (whiten)
            mf_diag_whiten(A + c * n, col, n, phi);
        else
            memmove(col, A + c * n, n * sizeof *col);
        for (size_t i = 0; i < n; i++)
            n0 += col[i] * col[i];
        /* twice, for orthogonality to rounding */
        mf_diag_project_out(Q, rank, col, n);
        mf_diag_project_out(Q, rank, col, n);
        for (size_t i = 0; i < n; i++)
            nn += col[i] * col[i];
        if (!(nn > 1e-12 * n0))
            continue; /* no new direction: the model does not depend on it here */
        nn = sqrt(nn);
        for (size_t i = 0; i < n; i++)
            col[i] /= nn;
        rank++;
    }
    return rank;
}

size_t mf_diag_basis(const mf_diag_model *m, unsigned mask, const double *p, size_t from,
                     size_t to, double phi, const double *mu, double *work, double *Q,
                     size_t rank)
{
    /* one column at a time through work (the caller's [n]) */
    for (size_t j = from; j < to; j++) {
        size_t c = mf_diag_jacobian(m, mask, p, j, j + 1, mu, work);
        if (c == (size_t)-1)
            return c;
        rank = mf_diag_orthonormal(work, c, phi, 1, Q, rank, m->n);
    }
    return rank;
}

/* ---- the pipeline --------------------------------------------------- */

/* 1. The noise floor, from the data alone: AR(1) of the whole record,
 * pooled with the quiet stretch before the drive where there is one. */
void mf_diag_floor(const double *y, size_t n, size_t quiet_end, double *sd, double *phi,
                   double *isd)
{
    mf_noise_ar1(y, n, sd, phi);
    if (quiet_end >= 30) {
        /* the quiet stretch before the drive: a flat record of the noise */
        double *q = malloc(quiet_end * sizeof *q);
        if (q) {
            double mean = 0;
            for (size_t i = 0; i < quiet_end; i++)
                mean += y[i];
            mean /= (double)quiet_end;
            for (size_t i = 0; i < quiet_end; i++)
                q[i] = y[i] - mean;
            double a1 = mf_acf1(q, quiet_end), sdq = mf_sd(q, quiet_end);
            /* pool the two estimates of φ, weighted by their lengths */
            double wq = (double)quiet_end / (double)n;
            *phi = (1 - wq) * *phi + wq * a1;
            *sd = (1 - wq) * *sd + wq * sdq;
            free(q);
        }
    }
    *isd = *sd * sqrt(1 - *phi * *phi);
}

/* A second estimate of φ: the lag-1 autocorrelation of an ordinary
 * (unwhitened) base fit's residuals e (accurate on a clean record,
 * inflated by a mismatch, never deflated by one).  Where it is the
 * smaller, the difference-based value was inflated by the signal (it is
 * ill-conditioned at large φ), and the residuals' value is taken.
 * (From an ordinary fit: whitening with an overestimated φ would let the
 * fit follow the noise's slow part and bias the residuals' φ low.)
 * Returns whether it changed the floor. */
int mf_diag_refine_floor(const double *y, const double *e, size_t n, double *sd, double *phi,
                         double *isd)
{
    double phi_res = mf_acf1(e, n);
    if (!(phi_res < *phi && phi_res > -0.5))
        return 0;
    *phi = phi_res;
    *sd = mf_noise_sd_given_phi(y, n, *phi);
    *isd = *sd * sqrt(1 - *phi * *phi);
    return 1;
}

/* 2. The base fit, whitened by the AR(1) noise, into base and
 * r->model_base; work holds the raw and u the whitened residuals.
 * MF_ENOCONV when the base model cannot be fitted. */
static int base_fit(const mf_diag_model *m, mf_diag_result *r, double *work, double *u,
                    struct mf_diag_fit *base, mf_error *err)
{
    size_t n = m->n;
    double start[MF_DIAG_NP];
    for (size_t j = 0; j < m->nbase; j++)
        start[j] = m->base[j].value;
    mf_diag_fit_mask(m, 0, -1, r->phi, start, r->model_base, 0, NULL, base);
    if (!base->ok && base->oom)
        return mf_fail(err, MF_ENOMEM, "out of memory");
    if (!base->ok)
        return mf_fail(err, MF_ENOCONV,
                       "diagnosis: the base model could not be fitted to the "
                       "recording");
    /* the floor refined from an ordinary fit's residuals (the AR(1) floor
     * only: a kind's own floor is white) */
    struct mf_diag_fit ols;
    if (m->floor)
        goto fitted;
    mf_diag_fit_mask(m, 0, -1, 0.0, base->p, r->model_base, 0, NULL, &ols);
    m->simulate(m->ctx, 0, ols.ok ? ols.p : base->p, r->model_base);
    for (size_t i = 0; i < n; i++)
        work[i] = m->y[i] - r->model_base[i];
    if (mf_diag_refine_floor(m->y, work, n, &r->noise_sd, &r->phi, &r->innov_sd))
        mf_diag_fit_mask(m, 0, -1, r->phi, base->p, r->model_base, 0, NULL, base);
fitted:
    memcpy(r->base_p, base->p, m->nbase * sizeof *r->base_p);
    memcpy(r->base_se, base->se, m->nbase * sizeof *r->base_se);
    memcpy(r->base_corr, base->corr, sizeof r->base_corr);
    m->simulate(m->ctx, 0, base->p, r->model_base);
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
int mf_diag_locate(const double *t, const double *e, const double *u, size_t n, double sd,
                   double phi, double isd, double white_rms, size_t *nreg, double *from,
                   double *to, size_t *nfound, double *dw, double *runs_z)
{
    double d = mf_durbin_watson(u, n), z = mf_runs_z(u, n);
    if (dw)
        *dw = d;
    if (runs_z)
        *runs_z = z;
    int mismatch = white_rms / isd > 1.2 || z < -6;
    /* windowed RMS of the whitened residuals, and of their running mean */
    size_t w = n / 25 > 10 ? n / 25 : 10, found = 0;
    *nreg = 0;
    int *flag = calloc(n, sizeof *flag);
    for (size_t i = 0; flag && i + w <= n; i += w / 2 ? w / 2 : 1) {
        double s2 = 0, s1 = 0;
        for (size_t k = i; k < i + w; k++) {
            s2 += u[k] * u[k];
            s1 += e[k];
        }
        double rms = sqrt(s2 / w);
        /* a raw-residual mean beyond 4.5 sd of its own noise (coloured) */
        double sd_mean = sd * sqrt((1 + phi) / (1 - phi) / w);
        if (rms > 2.0 * isd || fabs(s1 / w) > 4.5 * sd_mean)
            for (size_t k = i; k < i + w; k++)
                flag[k] = 1;
    }
    for (size_t i = 0; flag && i < n;) {
        if (!flag[i]) {
            i++;
            continue;
        }
        size_t j = i;
        while (j < n && flag[j])
            j++;
        if (from && *nreg < MF_DIAG_MAXREG) {
            from[*nreg] = t[i];
            to[*nreg] = t[j - 1];
            (*nreg)++;
        }
        found++;
        i = j;
    }
    free(flag);
    if (nfound)
        *nfound = found;
    return mismatch || found;
}

/* A candidate from a fit of mask: its RMSE, ΔBIC against the base (k
 * parameters counted) and the share of the excess it explains. */
static void score(const mf_diag_model *m, mf_diag_result *r, mf_diag_candidate *c,
                  unsigned mask, const struct mf_diag_fit *f, double bic_base, size_t k,
                  double *work)
{
    size_t n = m->n;
    double excess0 = r->rmse_before * r->rmse_before - r->noise_sd * r->noise_sd;
    c->mask = mask;
    c->mech = c->mech2 = NULL;
    c->id[0] = '\0';
    for (size_t j = 0; j < m->nmech; j++)
        if (mask & (1u << j)) {
            if (!c->mech)
                c->mech = &m->mech[j];
            else
                c->mech2 = &m->mech[j];
            size_t l = strlen(c->id);
            snprintf(c->id + l, sizeof c->id - l, "%s%s", l ? "+" : "", m->mech[j].id);
        }
    memcpy(c->p, f->p, sizeof c->p);
    memcpy(c->se, f->se, sizeof c->se);
    c->ok = 1;
    c->rmse_white = sqrt(f->chi2 / n);
    m->simulate(m->ctx, mask, f->p, work);
    double s2 = 0;
    for (size_t i = 0; i < n; i++)
        s2 += (m->y[i] - work[i]) * (m->y[i] - work[i]);
    c->rmse = sqrt(s2 / n);
    c->delta_bic = bic_base - mf_diag_bic(f->chi2, n, k);
    /* explained: of the residual variance above the noise floor */
    double excess = c->rmse * c->rmse - r->noise_sd * r->noise_sd;
    c->explained = excess0 > 0 ? fmax(0, 1 - fmax(excess, 0) / excess0) : 0;
    /* a fit whose parameters no such sample has is not an explanation */
    c->implausible = 0;
    c->implausible_why[0] = '\0';
    if (m->plausible &&
        !m->plausible(m->ctx, mask, f->p, c->implausible_why, sizeof c->implausible_why))
        c->implausible = 1;
}

/* The start of mask from the base and, for a pair, the single
 * mechanism's solution: every extra at its nested value otherwise. */
static void start_of(const mf_diag_model *m, unsigned mask, const double *base,
                     const mf_diag_candidate *from, double *start)
{
    memcpy(start, base, m->nbase * sizeof *start);
    for (size_t k = 0; k < m->nmech; k++) {
        if (!(mask & (1u << k)))
            continue;
        size_t off = mf_diag_offset(m, mask, k);
        const mf_mechanism *me = &m->mech[k];
        int have = from && (from->mask & (1u << k));
        size_t foff = have ? mf_diag_offset(m, from->mask, k) : 0;
        for (size_t j = 0; j < me->nextra; j++)
            start[off + j] = have ? from->p[foff + j] : me->nested[j];
        if (have)
            memcpy(start, from->p, m->nbase * sizeof *start);
    }
}

/* A batch of independent fits (the registry's mechanisms, or the pairs
 * with the best), run on up to `threads` threads: each fit owns its
 * scratch, the model's simulate reads only its context. */
struct fit_job {
    const mf_diag_model *m;
    unsigned mask;
    int add;
    double phi, stop;
    double start[MF_DIAG_NP];
    struct mf_diag_fit out;
};

struct fit_pool {
    struct fit_job *jobs;
    size_t njobs, next;
    pthread_mutex_t lock;
};

static void *fit_worker(void *arg)
{
    struct fit_pool *pl = arg;
    double *model = NULL;
    for (;;) {
        pthread_mutex_lock(&pl->lock);
        size_t i = pl->next++;
        pthread_mutex_unlock(&pl->lock);
        if (i >= pl->njobs)
            break;
        struct fit_job *j = &pl->jobs[i];
        if (!model && !(model = malloc(j->m->n * sizeof *model))) {
            j->out.ok = 0;
            j->out.oom = 1;
            continue; /* out of memory: the fit did not run */
        }
        mf_diag_fit_mask(j->m, j->mask, j->add, j->phi, j->start, model, j->stop, NULL,
                         &j->out);
    }
    free(model);
    return NULL;
}

static void run_fits(struct fit_job *jobs, size_t njobs, int threads)
{
    struct fit_pool pl = {jobs, njobs, 0, PTHREAD_MUTEX_INITIALIZER};
    pthread_t t;
    int extra = threads > 1 && njobs > 1 && pthread_create(&t, NULL, fit_worker, &pl) == 0;
    fit_worker(&pl);
    if (extra)
        pthread_join(t, NULL);
}

/* 4–5. Every mechanism of the registry, fitted from the base solution,
 * never worse than the base it extends; the best by ΔBIC into r->best.
 * Inputs:  m the model and registry; base the base fit; work scratch;
 *          threads 1 or 2
 * Outputs: r->cand, r->best
 * Returns: nothing; *oom set when a candidate could not be fitted for
 *          want of memory. */
static void try_mechanisms(const mf_diag_model *m, mf_diag_result *r,
                             const struct mf_diag_fit *base, double *work, int threads,
                             int *oom)
{
    size_t n = m->n;
    double best_d = -HUGE_VAL;
    double bic_base = mf_diag_bic(base->chi2, n, m->nbase);
    /* further starts stop once a fit is within a tenth of the base's
     * (whitened) excess of the floor: they are there to escape a start
     * that explains little, not to polish one that explains most */
    double isd2 = r->innov_sd * r->innov_sd;
    double stop = isd2 + 0.1 * fmax(base->chi2 / (double)n - isd2, 0);
    r->best = r->runner_up = -1;
    struct fit_job jobs[MF_DIAG_MAXMECH];
    size_t nj = m->nmech < MF_DIAG_MAXMECH ? m->nmech : MF_DIAG_MAXMECH;
    for (size_t k = 0; k < nj; k++) {
        jobs[k] = (struct fit_job){.m = m, .mask = 1u << k, .add = (int)k, .phi = r->phi,
                                   .stop = stop};
        start_of(m, 1u << k, base->p, NULL, jobs[k].start);
    }
    run_fits(jobs, nj, threads);
    for (size_t k = 0; k < nj; k++)
        *oom |= jobs[k].out.oom;
    for (size_t k = 0; k < nj; k++) {
        mf_diag_candidate *c = &r->cand[r->ncand++];
        unsigned mask = 1u << k;
        struct mf_diag_fit *f = &jobs[k].out;
        if (!f->ok || f->chi2 > base->chi2) {
            /* never worse than the base it extends */
            memcpy(f->p, jobs[k].start, sizeof f->p);
            memset(f->se, 0, sizeof f->se);
            f->chi2 = base->chi2;
        }
        score(m, r, c, mask, f, bic_base, mf_diag_np(m, mask), work);
        if (!c->implausible && c->delta_bic > best_d) {
            best_d = c->delta_bic;
            r->best = (int)r->ncand - 1;
        }
    }
    /* the evidence's variant of its mechanism: no extra parameter fitted
     * (BIC counts none), beside the free one */
    r->evid_cand = -1;
    if (m->has_evidence && m->evid_mech >= 0 && (size_t)m->evid_mech < m->nmech &&
        r->ncand < MF_DIAG_MAXCAND) {
        int k = m->evid_mech;
        unsigned mask = 1u << k;
        double start[MF_DIAG_NP], ev[3];
        start_of(m, mask, base->p, NULL, start);
        memcpy(ev, m->evid_value, sizeof ev);
        struct mf_diag_fit f;
        /* evidence that depends on the fitted base (a step of given absolute
         * height over a fitted heat capacity): fitted again until it holds */
        for (int it = 0; it < 5; it++) {
            mf_diag_fit_mask(m, mask, k, r->phi, start, work, r->innov_sd * r->innov_sd, ev,
                             &f);
            *oom |= f.oom;
            if (!f.ok || !m->evid_update)
                break;
            double nv[3];
            memcpy(nv, ev, sizeof nv);
            m->evid_update(m->ctx, f.p, nv);
            int moved = 0;
            for (size_t j = 0; j < m->mech[k].nextra; j++)
                moved |= fabs(nv[j] - ev[j]) > 1e-4 * fabs(ev[j]);
            memcpy(ev, nv, sizeof ev);
            memcpy(start, f.p, sizeof start);
            if (!moved)
                break;
        }
        memcpy(r->evid_value, ev, sizeof ev);
        if (f.ok) {
            mf_diag_candidate *c = &r->cand[r->ncand++];
            score(m, r, c, mask, &f, bic_base, m->nbase, work);
            c->evidence = 1;
            r->evid_cand = (int)r->ncand - 1;
            /* the free variant of the same mechanism: its values against
             * the evidence's, each within 2 combined standard errors */
            const mf_diag_candidate *fr = &r->cand[k];
            size_t off = m->nbase;
            int agrees = 1, tested = 0;
            for (size_t j = 0; j < m->mech[k].nextra; j++) {
                double se_e = m->evid_se[j];
                if (isfinite(se_e) && m->evid_value[j] != 0)
                    se_e *= fabs(ev[j] / m->evid_value[j]); /* scaled as the value was */
                r->evid_se[j] = se_e;
                r->evid_free[j] = fr->p[off + j];
                double se = hypot(isfinite(se_e) ? se_e : 0, fr->se[off + j]);
                r->evid_z[j] = se > 0 ? (fr->p[off + j] - ev[j]) / se : NAN;
                if (isfinite(r->evid_z[j])) {
                    tested = 1;
                    agrees &= fabs(r->evid_z[j]) <= 2;
                }
            }
            r->evid_agrees = tested ? agrees : c->delta_bic >= fr->delta_bic - 10;
            if (!c->implausible && c->delta_bic > best_d) {
                best_d = c->delta_bic;
                r->best = r->evid_cand;
            }
        }
    }
}

/* 6. Forward selection: the best single mechanism, and where none of its
 * pairs is accepted the runner-up single, each with every other one; a
 * pair replaces the best when it
 * gains ΔBIC ≥ 10 over its better member and explains ≥ 90 % of the
 * excess where the single one did not.  (Relaxing the last - trying a
 * pair wherever the single one's residual is still a located mismatch, or
 * still above the floor by a fifth of its variance - named false pairs on
 * single effects whose physics is richer than the registry's, and was
 * left out.)
 * Inputs:  base the base fit; work [n] scratch; threads 1 or 2
 * Outputs: r's pair candidates appended, r->best the pair when one wins;
 *          *oom set when a fit ran out of memory */
static void try_pairs(const mf_diag_model *m, mf_diag_result *r,
                      const struct mf_diag_fit *base, double *work, int threads, int *oom)
{
    if (r->best < 0)
        return;
    const mf_diag_candidate *b0 = &r->cand[r->best];
    if (b0->explained >= 0.90 || b0->delta_bic < 10)
        return; /* explained by one, or by none */
    /* the seeds: the best single and the next plausible one (a broad
     * mechanism - a curved baseline - can take a little of everything and
     * come first without being either member of the pair) */
    size_t n = m->n, seed[2] = {(size_t)r->best, (size_t)r->best}, nseed = 1;
    for (size_t k = 0; k < r->ncand; k++) {
        const mf_diag_candidate *c = &r->cand[k];
        if (k != seed[0] && !c->mech2 && !c->implausible && c->ok && c->delta_bic >= 10 &&
            c->mask != b0->mask &&
            (nseed == 1 || c->delta_bic > r->cand[seed[1]].delta_bic)) {
            seed[1] = k;
            nseed = 2;
        }
    }
    double bic_base = mf_diag_bic(base->chi2, n, m->nbase);
    int pair = -1;
    /* the best single's pairs first; the runner-up's only when none of
     * those is accepted (half the fits where the best's pair is right) */
    for (size_t s = 0; s < nseed && pair < 0 && !*oom; s++) {
        struct fit_job jobs[MF_DIAG_MAXMECH];
        size_t nj = 0;
        const mf_diag_candidate *b = &r->cand[seed[s]];
        for (size_t k = 0; k < m->nmech && r->ncand + nj < MF_DIAG_MAXCAND; k++) {
            unsigned mask = b->mask | (1u << k);
            int dup = (b->mask & (1u << k)) != 0;
            for (size_t q = 0; q < r->ncand && !dup; q++)
                dup = r->cand[q].mask == mask;
            if (dup)
                continue;
            jobs[nj] = (struct fit_job){.m = m, .mask = mask, .add = (int)k, .phi = r->phi,
                                        .stop = r->innov_sd * r->innov_sd};
            start_of(m, mask, base->p, b, jobs[nj].start);
            nj++;
        }
        run_fits(jobs, nj, threads);
        for (size_t q = 0; q < nj; q++)
            *oom |= jobs[q].out.oom;
        for (size_t q = 0; q < nj; q++) {
            const struct mf_diag_fit *f = &jobs[q].out;
            if (!f->ok)
                continue;
            unsigned mask = jobs[q].mask;
            mf_diag_candidate *c = &r->cand[r->ncand++];
            score(m, r, c, mask, f, bic_base, mf_diag_np(m, mask), work);
            /* over its better single member, seeded or not */
            double single = r->cand[seed[s]].delta_bic;
            for (size_t k = 0; k < r->ncand - 1; k++)
                if (!r->cand[k].mech2 && r->cand[k].ok && (r->cand[k].mask & mask) &&
                    r->cand[k].delta_bic > single)
                    single = r->cand[k].delta_bic;
            c->delta_bic_pair = c->delta_bic - single;
            if (!c->implausible && c->delta_bic_pair >= 10 && c->explained >= 0.90 &&
                (pair < 0 || c->delta_bic > r->cand[pair].delta_bic))
                pair = (int)r->ncand - 1;
        }
    }
    if (pair >= 0)
        r->best = pair;
}

/* Of the mechanisms the data cannot tell from the best, the simplest; the
 * BIC weights; the runner-up. */
static void choose(mf_diag_result *r)
{
    if (r->best < 0)
        return;
    const mf_diag_candidate *b = &r->cand[r->best];
    for (size_t k = 0; k < r->ncand; k++) {
        const mf_diag_candidate *c = &r->cand[k];
        /* another explanation (the evidence's variant of the same one is
         * not a rival: its agreement is said apart) */
        if ((int)k != r->best && c->mask != b->mask && c->delta_bic >= b->delta_bic - 2 &&
            c->delta_bic >= 10 && !c->implausible)
            r->indistinct[k] = 1;
    }
    size_t nb = b->mech->nextra + (b->mech2 ? b->mech2->nextra : 0);
    for (size_t k = 0; k < r->ncand; k++) {
        const mf_diag_candidate *c = &r->cand[k];
        size_t nc = c->mech->nextra + (c->mech2 ? c->mech2->nextra : 0);
        if (r->indistinct[k] && nc < nb) {
            r->best = (int)k;
            b = c;
            nb = nc;
        }
    }
    /* the weights against the largest ΔBIC of all the candidates (a pair
     * that was not chosen can exceed the chosen one's: against that one,
     * exp overflows and the weights are inf/inf) */
    double top = -HUGE_VAL, wsum = 0;
    for (size_t k = 0; k < r->ncand; k++)
        top = fmax(top, r->cand[k].delta_bic);
    for (size_t k = 0; k < r->ncand; k++)
        wsum += exp(0.5 * (r->cand[k].delta_bic - top));
    for (size_t k = 0; k < r->ncand; k++)
        r->cand[k].weight = exp(0.5 * (r->cand[k].delta_bic - top)) / wsum;
    double second = -HUGE_VAL;
    for (size_t k = 0; k < r->ncand; k++)
        if ((int)k != r->best && r->cand[k].mask != b->mask && !r->cand[k].implausible &&
            r->cand[k].delta_bic > second) {
            second = r->cand[k].delta_bic;
            r->runner_up = (int)k;
        }
    r->indistinct[r->best] = 0;
}

/* 7. The verdict: the best mechanism (or pair) when it gains ΔBIC ≥ 10
 * and explains ≥ 90 % of the excess variance, `unexplained` otherwise. */
static void verdict(const mf_diag_model *m, mf_diag_result *r)
{
    size_t n = m->n;
    const mf_diag_candidate *b = r->best >= 0 ? &r->cand[r->best] : NULL;
    if (b && b->delta_bic >= 10 && b->explained >= 0.90)
        snprintf(r->verdict, sizeof r->verdict, "%s", b->id);
    else
        snprintf(r->verdict, sizeof r->verdict, "unexplained");
    r->explained = b ? b->explained : 0;
    if (b) {
        m->simulate(m->ctx, b->mask, b->p, r->model_best);
        r->rmse_after = b->rmse;
    } else {
        memcpy(r->model_best, r->model_base, n * sizeof *r->model_best);
        r->rmse_after = r->rmse_before;
    }
}

int mf_diagnose(const mf_diag_model *m, const mf_diag_options *o, mf_diag_result **out,
                mf_error *err)
{
    size_t n = m->n;
    *out = NULL;
    mf_diag_options def;
    if (!o) {
        mf_diag_options_default(&def);
        o = &def;
    }
    if (n < 30)
        return mf_fail(err, MF_EINPUT,
                       "diagnosis needs at least 30 samples, the recording has "
                       "%zu",
                       n);
    assert(m->nmech <= MF_DIAG_MAXMECH && m->nbase <= MF_DIAG_MAXP);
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
    if (m->floor) {
        r->phi = 0;
        if (m->floor(m->ctx, m->y, n, &r->noise_sd) != 0 || !(r->noise_sd > 0)) {
            free(work);
            free(u);
            mf_diag_result_free(r);
            return mf_fail(err, MF_EINPUT, "diagnosis: the recording's noise cannot be "
                                           "estimated (too few repeated points)");
        }
        r->innov_sd = r->noise_sd;
    } else {
        mf_diag_floor(m->y, n, m->quiet_end, &r->noise_sd, &r->phi, &r->innov_sd);
    }
    struct mf_diag_fit base;
    int rc = base_fit(m, r, work, u, &base, err);
    if (rc != MF_OK) {
        free(work);
        free(u);
        mf_diag_result_free(r);
        return rc;
    }
    r->mismatch = mf_diag_locate(m->t, work, u, n, r->noise_sd, r->phi, r->innov_sd,
                                 r->white_rms_before, &r->nregions, r->region_from,
                                 r->region_to, &r->nregions_found, &r->dw, &r->runs_z);
    if (!r->mismatch) {
        snprintf(r->verdict, sizeof r->verdict, "none");
        r->best = r->runner_up = -1;
        r->rmse_after = r->rmse_before;
        memcpy(r->model_best, r->model_base, n * sizeof *r->model_best);
    } else {
        int threads = o->threads > 1 ? 2 : 1, oom = 0;
        try_mechanisms(m, r, &base, work, threads, &oom);
        if (o->pairs && !oom)
            try_pairs(m, r, &base, work, threads, &oom);
        if (oom)
            rc = mf_fail(err, MF_ENOMEM, "out of memory");
        choose(r);
        verdict(m, r);
        if (rc == MF_OK && o->empirical && strcmp(r->verdict, "unexplained") == 0)
            rc = mf_diag_empirical_fit(m, r, err);
    }
    free(work);
    free(u);
    if (rc == MF_OK && o->limits)
        rc = mf_diag_limits(m, o, r, err);
    if (rc != MF_OK) {
        mf_diag_result_free(r);
        return rc;
    }
    *out = r;
    return MF_OK;
}
