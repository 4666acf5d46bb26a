/* Thermal expansion by TMA, ASTM E831 (include/matfit/tma.h). */
#include "matfit/tma.h"

#include <math.h>

#include "matfit/guard.h"
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "matfit/stats.h"

void mf_tma_options_default(mf_tma_options *o) { o->break_guess_C = NAN; }

/* Softplus w·ln(1 + e^{x/w}), stable for large |x|. */
static double softplus(double x, double w)
{
    double z = x / w;
    return z > 30 ? x : (z < -30 ? 0.0 : w * log1p(exp(z)));
}

double mf_tma_model_eval(int smooth, const double *p, double T)
{
    double x = T - p[3];
    double hinge = smooth ? softplus(x, p[4]) : (x > 0 ? x : 0.0);
    return p[0] + p[1] * x + (p[2] - p[1]) * hinge;
}

/* ∂/∂(eps_break, cte_below, cte_above, T_break, width), with the hinge's
 * σ = ∂h/∂x (the logistic of x/w, or the step) and ∂h/∂w = (h − x·σ)/w */
void mf_tma_model_grad(int smooth, const double *p, double T, double *g)
{
    double x = T - p[3], h, sg, hw = 0;
    if (smooth) {
        /* the hinge as softplus() takes it, flat beyond its cut-offs */
        double z = x / p[4];
        h = softplus(x, p[4]);
        sg = z > 30 ? 1.0 : z < -30 ? 0.0 : 1 / (1 + exp(-z));
        if (fabs(z) <= 30)
            hw = (h - x * sg) / p[4];
    } else {
        h = x > 0 ? x : 0.0;
        sg = x > 0 ? 1.0 : 0.0;
    }
    g[0] = 1;
    g[1] = x - h;
    g[2] = h;
    g[3] = -p[1] - (p[2] - p[1]) * sg;
    g[4] = (p[2] - p[1]) * hw;
}

/* The rows fitted: every stride-th of T and eps, n of them. */
struct tma_data {
    const double *T, *eps;
    size_t n, stride;
    int smooth;
};

static int tma_resid(const double *p, double *r, void *d)
{
    const struct tma_data *td = d;
    for (size_t i = 0; i < td->n; i++)
        r[i] = td->eps[i * td->stride] - mf_tma_model_eval(td->smooth, p, td->T[i * td->stride]);
    return 0;
}

static int tma_jac(const double *p, double *J, void *d)
{
    const struct tma_data *td = d;
    for (size_t i = 0; i < td->n; i++) {
        mf_tma_model_grad(td->smooth, p, td->T[i * td->stride], J + 5 * i);
        for (int k = 0; k < 5; k++)
            J[5 * i + k] = -J[5 * i + k];
    }
    return 0;
}

void mf_tma_result_free(mf_tma_result *r)
{
    if (!r)
        return;
    mf_warnings_free(&r->warnings);
    free(r->T);
    free(r->eps);
    mf_lsq_result_free(r->sharp.lsq);
    mf_lsq_result_free(r->blended.lsq);
    free(r);
}

/* Start for the break: the temperature that best splits the data into two
 * straight lines (a scan over candidate breaks, each two linear fits).
 * Each fit's residual sum of squares comes from running sums,
 * RSS = Syy − Sxy²/Sxx over the segment's centred sums, in long double
 * about the first point so the subtraction keeps its digits: O(n) for the
 * whole scan where a least-squares fit per candidate was O(n²). */
static long double seg_rss(const long double *S, size_t a, size_t b)
{
    /* S holds prefix sums of 1, x, y, x², xy, y² (6 per index) */
    long double m = S[6 * b] - S[6 * a], sx = S[6 * b + 1] - S[6 * a + 1],
                sy = S[6 * b + 2] - S[6 * a + 2], sxx = S[6 * b + 3] - S[6 * a + 3],
                sxy = S[6 * b + 4] - S[6 * a + 4], syy = S[6 * b + 5] - S[6 * a + 5];
    long double cxx = sxx - sx * sx / m, cxy = sxy - sx * sy / m, cyy = syy - sy * sy / m;
    if (!(cxx > 0))
        return -1;
    long double r = cyy - cxy * cxy / cxx;
    return r > 0 ? r : 0;
}

/* The break's guess: the split of two straight lines with the least
 * residual, scanned over every row (a long run's every stride-th row: a
 * start for the fits, which refine it on every row). */
static double scan_break(const double *T_all, const double *e_all, size_t n_all)
{
    size_t stride = mf_lsq_search_stride(n_all), n = (n_all + stride - 1) / stride;
    double best = HUGE_VAL, Tb = T_all[n_all / 2];
    long double *S = malloc(6 * (n + 1) * sizeof *S);
    if (!S)
        return Tb;
    for (int q = 0; q < 6; q++)
        S[q] = 0;
    for (size_t i = 0; i < n; i++) {
        long double x = (long double)T_all[i * stride] - T_all[0],
                    y = (long double)e_all[i * stride] - e_all[0];
        long double v[6] = {1, x, y, x * x, x * y, y * y};
        for (int q = 0; q < 6; q++)
            S[6 * (i + 1) + q] = S[6 * i + q] + v[q];
    }
    for (size_t k = 5; k + 5 < n; k++) {
        long double r1 = seg_rss(S, 0, k), r2 = seg_rss(S, k, n);
        if (r1 >= 0 && r2 >= 0 && (double)(r1 + r2) < best) {
            best = (double)(r1 + r2);
            Tb = T_all[k * stride];
        }
    }
    free(S);
    return Tb;
}

/* Inputs:  smooth 1 for the smoothed break; Tb0 the break's guess; s1, s2
 *          the slopes' guesses
 * Outputs: *m the fitted model (m->lsq owned by it)
 * Returns: MF_OK or the least-squares status with err set. */
static int fit_model(mf_tma_result *r, mf_tma_model *m, int smooth, double Tb0,
                     double s1, double s2, mf_error *err)
{
    double Tlo = r->T[0], Thi = r->T[r->n - 1];
    double span = Thi - Tlo;
    double e0 = 0;
    {
        /* value at the break guess by interpolation */
        size_t k = 0;
        while (k + 1 < r->n && r->T[k] < Tb0)
            k++;
        e0 = r->eps[k];
    }
    m->smooth = smooth;
    m->par[0] = mf_lsq_par("eps_break", "1", e0);
    m->par[1] = mf_lsq_par("cte_below", "1/K", s1);
    m->par[2] = mf_lsq_par("cte_above", "1/K", s2);
    /* the start inside its bounds whatever the break scan found (on pure
     * noise it can find the very first point) */
    double blo = Tlo + 0.02 * span, bhi = Thi - 0.02 * span;
    m->par[3] = mf_lsq_par_bounded("T_break", "degC", fmin(fmax(Tb0, blo), bhi), blo, bhi);
    /* "Sharp" is sharp at the data's resolution: the blend with its width
     * fixed at two sampling intervals, so that the residuals stay smooth in
     * T_break (a true kink makes chi-square rugged from sample to sample
     * and stalls Levenberg–Marquardt). */
    double dTs = span / (double)(r->n - 1);
    m->par[4] = smooth ? mf_lsq_par_bounded("width", "K", fmax(0.03 * span, 4 * dTs),
                                            2 * dTs, 0.3 * span)
                       : mf_lsq_par("width", "K", 2 * dTs);
    m->par[4].fixed = !smooth;
    mf_lsq_options o;
    mf_lsq_options_default(&o);
    o.global = MF_GLOBAL_MULTISTART;
    o.n_starts = 6;
    /* A long recording: the multistart search on every stride-th row (at
     * most MF_LSQ_SEARCH_ROWS of them, the whole curve's shape), then one
     * local fit on every row from its optimum by Gauss-Newton (the trust
     * region if that does not settle), so the cost stays linear in rows
     * with a small constant.  The result is the fit to all the data, and
     * its method says so. */
    size_t stride = mf_lsq_search_stride(r->n);
    struct tma_data ts = {r->T, r->eps, (r->n + stride - 1) / stride, stride, smooth};
    struct tma_data td = {r->T, r->eps, r->n, 1, smooth};
    mf_lsq_problem pb = {.n = r->n, .np = 5, .params = m->par, .f = tma_resid,
                         .df = tma_jac,
                         .data = &td, .tss = mf_lsq_tss(r->eps, NULL, r->n)};
    mf_lsq_problem ps = pb;
    ps.n = ts.n;
    ps.data = &ts;
    ps.tss = 0;
    m->lsq = mf_lsq_result_alloc(r->n, 5);
    if (!m->lsq)
        return mf_fail(err, MF_ENOMEM, "out of memory");
    int rc = mf_lsq_fit_thinned(&pb, stride > 1 ? &ps : NULL, stride, &o, m->lsq, err);
    if (!mf_lsq_ran(rc))
        return rc;
    m->bic = m->lsq->bic;
    return MF_OK;
}

/* The rows [*i0, *i1) whose temperatures lie in [lo, hi] (T rising). */
static void rows_in(const double *T, size_t n, double lo, double hi, size_t *i0, size_t *i1)
{
    size_t a = 0;
    while (a < n && T[a] < lo)
        a++;
    size_t b = a;
    while (b < n && T[b] <= hi)
        b++;
    *i0 = a;
    *i1 = b;
}

/* A line fit of rows [a, b): slope, its standard error, and (rss not
 * NULL) the residual sum of squares. */
static int line_of(const double *T, const double *y, size_t a, size_t b, double *slope,
                   double *se, double *rss_out)
{
    if (b - a < 4)
        return -1;
    double c[2], xc, xs;
    double rss = mf_polyfit(T + a, y + a, b - a, 1, NULL, c, &xc, &xs);
    double mean = 0, sxx = 0;
    for (size_t i = a; i < b; i++)
        mean += T[i];
    mean /= (double)(b - a);
    for (size_t i = a; i < b; i++)
        sxx += (T[i] - mean) * (T[i] - mean);
    *slope = c[1] / xs;
    *se = sxx > 0 ? sqrt(rss / (double)(b - a - 2) / sxx) : NAN;
    if (rss_out)
        *rss_out = rss;
    return 0;
}

/* What the data support.  A break is a result only when it beats one
 * straight line by ΔBIC ≥ 10 (Kass & Raftery: "very strong"); a run whose
 * strain falls on heating — a windowed slope below zero by more than four
 * of its standard errors over at least 3 % of the span — holds a
 * transformation, not a glass transition (ASTM E831 measures expansion):
 * the run is divided there and each linear region's CTE reported.
 * Outputs: r's warnings and, for a transformation, its regions' CTEs
 * Returns: nothing. */
static void honesty(mf_tma_result *r)
{
    size_t n = r->n;
    double slope, se;
    double rss;
    if (line_of(r->T, r->eps, 0, n, &slope, &se, &rss) == 0) {
        r->cte_line = slope;
        r->bic_line = (double)n * log(rss / (double)n) + 2 * log((double)n);
    } else {
        r->cte_line = r->bic_line = NAN;
    }
    /* windowed slopes: 4 % of the span, 8 rows at least; each run of
     * falling windows over 3 % of the span is a candidate, and the first
     * whose fall is well above the noise — ten noise sd of the strain, its
     * own slope below zero by six standard errors — is the contraction */
    double span = r->T[n - 1] - r->T[0], sd = mf_noise_sd_diff2(r->eps, n);
    size_t w = 8;
    while (w < n / 4 && r->T[w] - r->T[0] < 0.04 * span)
        w++;
    size_t step = w / 2 ? w / 2 : 1, run_a = (size_t)-1;
    for (size_t i = 0; i + w <= n + step && !r->transformation; i += step) {
        double k, ks;
        int falls = i + w <= n && line_of(r->T, r->eps, i, i + w, &k, &ks, NULL) == 0 && k < 0 &&
                    -k > 4 * ks;
        if (falls && run_a == (size_t)-1)
            run_a = i;
        if (falls || run_a == (size_t)-1)
            continue;
        size_t run_b = i + w / 2 < n ? i + w / 2 : n - 1;
        double lo = r->T[run_a], hi = r->T[run_b];
        run_a = (size_t)-1;
        if (hi - lo < 0.03 * span)
            continue;
        size_t i0, i1;
        rows_in(r->T, n, lo, hi, &i0, &i1);
        if (line_of(r->T, r->eps, i0, i1, &k, &ks, NULL) == 0 && k < -6 * ks &&
            -k * (hi - lo) > 10 * sd) {
            r->transformation = 1;
            r->contraction[0] = lo;
            r->contraction[1] = hi;
        }
    }
    if (r->transformation) {
        double edges[3] = {r->T[0], r->contraction[0], r->contraction[1]};
        for (int k = 0; k < 3; k++) {
            double lo = edges[k], hi = k < 2 ? edges[k + 1] : r->T[n - 1];
            size_t i0, i1;
            rows_in(r->T, n, lo, hi, &i0, &i1);
            double cte, cse;
            if (hi > lo && line_of(r->T, r->eps, i0, i1, &cte, &cse, NULL) == 0) {
                if (r->nregions < MF_TMA_MAX_REGIONS)
                    r->regions[r->nregions++] = (struct mf_tma_region){lo, hi, cte, cse};
                else
                    r->regions_left_out++;
            }
        }
        snprintf(r->reason + strlen(r->reason), sizeof r->reason - strlen(r->reason),
                 "; the strain falls as the temperature rises between %.1f and %.1f degC: a "
                 "transformation (phase change, shrinkage), not a glass transition",
                 r->contraction[0], r->contraction[1]);
        return;
    }
    /* lack of fit of the chosen model: residuals structured above the noise */
    mf_lack_of_fit lof;
    mf_lack_of_fit_eval(r->best->lsq->resid, n, sd, &lof);
    r->lof_ratio = lof.ratio;
    r->lof_runs_z = lof.runs_z;
    if (r->status == MF_OK && lof.systematic)
        mf_warn(&r->warnings, MF_SEV_WARNING, "cte_above",
                 "lack of fit: residuals %.1f times the noise floor, structured (runs z "
                 "%.1f), worst between %.1f and %.1f degC: the two-line model misses "
                 "something there ('matfit diagnose' names TMA mechanisms)",
                 lof.ratio, lof.runs_z, r->T[lof.worst_a], r->T[lof.worst_b]);
    if (r->status == MF_OK && isfinite(r->bic_line) && !(r->best->bic < r->bic_line - 10)) {
        r->status = MF_EINPUT;
        snprintf(r->reason, sizeof r->reason,
                 "one straight line explains the data as well (BIC %.1f against %.1f "
                 "for the break, less than 10 better): no transition; the line's CTE "
                 "is %.4g 1/K",
                 r->bic_line, r->best->bic, r->cte_line);
    }
}

/* The fit behind mf_tma_fit (ASTM E831): the expansion's two lines and
 * their break, the smoothed form, the honesty checks.
 * Inputs:  ds   a TMA heating run: read, never changed
 *          opt  the options (NULL: the defaults)
 * Returns: MF_OK with *out the result; MF_EINPUT / MF_ENOMEM with err set
 *          and *out untouched. */
static int tma_fit(mf_dataset *ds, const mf_tma_options *opt, mf_tma_result **out,
                   mf_error *err)
{
    mf_tma_options defo;
    if (!opt) {
        mf_tma_options_default(&defo);
        opt = &defo;
    }
    double L0;
    int rc;
    if ((rc = mf_dataset_meta_number(ds, "initial_height_mm", &L0, err)))
        return rc;
    if (!(L0 > 0))
        return mf_fail(err, MF_EINPUT, "%s: initial_height_mm must be positive",
                       mf_dataset_path(ds));
    const double *T = mf_dataset_column(ds, "temperature_C", err);
    const double *dL = T ? mf_dataset_response(ds, "dimension_change_um", err) : NULL;
    if (!dL)
        return MF_EINPUT;
    size_t n = mf_dataset_rows(ds);
    if ((rc = mf_dataset_check_rising(ds, "temperature_C", T, "a heating scan",
                                          err)))
        return rc;
    mf_tma_result *r = calloc(1, sizeof *r);
    if (!r)
        return mf_fail(err, MF_ENOMEM, "out of memory");
    r->n = n;
    r->L0_mm = L0;
    r->T = malloc(n * sizeof *r->T);
    r->eps = malloc(n * sizeof *r->eps);
    if (!r->T || !r->eps) {
        mf_tma_result_free(r);
        return mf_fail(err, MF_ENOMEM, "out of memory");
    }
    for (size_t i = 0; i < n; i++) {
        r->T[i] = T[i];
        r->eps[i] = dL[i] * 1e-3 / L0; /* µm over mm */
    }
    double Tb0 = isfinite(opt->break_guess_C) ? opt->break_guess_C
                                              : scan_break(r->T, r->eps, n);
    size_t k = 0;
    while (k + 1 < n && r->T[k] < Tb0)
        k++;
    double c1[2], c2[2], xc1, xs1, xc2, xs2;
    if (k < 3 || n - k < 3 ||
        mf_polyfit(r->T, r->eps, k, 1, NULL, c1, &xc1, &xs1) < 0 ||
        mf_polyfit(r->T + k, r->eps + k, n - k, 1, NULL, c2, &xc2, &xs2) < 0) {
        mf_tma_result_free(r);
        return mf_fail(err, MF_EINPUT,
                       "%s: cannot find two linear ranges in %zu points",
                       mf_dataset_path(ds), n);
    }
    double s1 = c1[1] / xs1, s2 = c2[1] / xs2;
    if ((rc = fit_model(r, &r->sharp, 0, Tb0, s1, s2, err)) ||
        (rc = fit_model(r, &r->blended, 1, Tb0, s1, s2, err))) {
        mf_tma_result_free(r);
        return rc;
    }
    /* BIC chooses; a model that did not converge cannot win. */
    int sharp_ok = r->sharp.lsq->status == MF_OK;
    int blend_ok = r->blended.lsq->status == MF_OK;
    r->best = (blend_ok && (!sharp_ok || r->blended.bic < r->sharp.bic))
                  ? &r->blended
                  : &r->sharp;
    const mf_lsq_result *L = r->best->lsq;
    r->status = L->status;
    snprintf(r->reason, sizeof r->reason, "%s", L->reason);
    r->cte_below = L->value[1];
    r->cte_above = L->value[2];
    r->se_below = L->se[1];
    r->se_above = L->se[2];
    r->break_C = L->value[3];
    r->se_break = L->se[3];
    r->width_C = L->value[4];
    r->rmse_um = sqrt(L->chi2 / (double)n) * L0 * 1e3;
    /* Linear ranges: where the blend departs from its lines by less than
     * 1 % of the slope change (softplus: |x| > 4.6 w), plus a sample. */
    double margin = 4.6 * r->width_C;
    r->below_range[0] = r->T[0];
    r->below_range[1] = r->break_C - margin;
    r->above_range[0] = r->break_C + margin;
    r->above_range[1] = r->T[n - 1];
    double *sl[2] = {&r->e831_below, &r->e831_above};
    double *se[2] = {&r->e831_se_below, &r->e831_se_above};
    for (int b = 0; b < 2; b++) {
        const double *rg = b ? r->above_range : r->below_range;
        size_t i0, i1;
        rows_in(r->T, n, rg[0], rg[1], &i0, &i1);
        *sl[b] = *se[b] = NAN;
        line_of(r->T, r->eps, i0, i1, sl[b], se[b], NULL);
    }
    honesty(r);
    *out = r;
    return MF_OK;
}

/* Every failure names the file (and its line where the message has one);
 * GSL's handler is off inside (matfit/guard.h). */
int mf_tma_fit(mf_dataset *ds, const mf_tma_options *opt, mf_tma_result **out,
               mf_error *err)
{
    *out = NULL; /* on any failure too */
    MF_GUARD_BEGIN;
    int rc = tma_fit(ds, opt, out, err);
    MF_GUARD_END;
    if (rc != MF_OK)
        mf_error_at(err, mf_dataset_path(ds));
    return rc;
}
