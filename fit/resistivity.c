/* Resistivity versus temperature with hysteresis (include/matfit/resistivity.h).
 * The paper's linear approximation of ρ(T) makes Equation (2) solvable in
 * closed form; this file says how good that approximation is. */
#include "matfit/resistivity.h"

#include <math.h>

#include "matfit/guard.h"
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "matfit/stats.h"

void mf_resistivity_options_default(mf_resistivity_options *o)
{
    o->ref_C = 25.0;
}

struct line_data {
    const double *T, *rho;
    size_t from, to;
    double ref;
};

static int line_resid(const double *p, double *r, void *d)
{
    const struct line_data *ld = d;
    for (size_t i = ld->from; i < ld->to; i++)
        r[i - ld->from] = ld->rho[i] - (p[0] + p[1] * (ld->T[i] - ld->ref));
    return 0;
}

static int line_jac(const double *p, double *J, void *d)
{
    (void)p;
    const struct line_data *ld = d;
    for (size_t i = ld->from; i < ld->to; i++) {
        J[2 * (i - ld->from)] = -1.0;
        J[2 * (i - ld->from) + 1] = -(ld->T[i] - ld->ref);
    }
    return 0;
}

/* Linear ρ(T) over rows [from, to) through the shared least-squares core. */
static int fit_line(struct line_data *ld, mf_lsq_result **res_out,
                    mf_error *err)
{
    size_t n = ld->to - ld->from;
    double guess = ld->rho[ld->from];
    mf_lsq_param par[2] = {mf_lsq_par("rho_ref", "ohm*m", guess),
                           mf_lsq_par("slope", "ohm*m/K", 0.0)};
    mf_lsq_problem pb = {.n = n, .np = 2, .params = par, .f = line_resid,
                         .df = line_jac, .data = ld,
                         .tss = mf_lsq_tss(ld->rho + ld->from, NULL, n), .linear = 1};
    mf_lsq_result *res = mf_lsq_result_alloc(n, 2);
    if (!res)
        return mf_fail(err, MF_ENOMEM, "out of memory");
    int rc = mf_lsq_fit(&pb, NULL, res, err);
    /* the result keeps pointers to the parameter names: static strings */
    res->params = NULL;
    if (rc != MF_OK) {
        if (!err || !err->msg[0])
            mf_fail(err, rc, "linear resistivity fit: %s", res->reason);
        mf_lsq_result_free(res);
        return rc;
    }
    *res_out = res;
    return MF_OK;
}

/* Smooth branch fit: polynomial degree 1..3 by BIC. */
static void smooth_branch(const double *T, const double *rho,
                          mf_branch_fit *b, double *rss_out)
{
    size_t n = b->to - b->from;
    double best = HUGE_VAL;
    b->Tlo = HUGE_VAL;
    b->Thi = -HUGE_VAL;
    for (size_t i = b->from; i < b->to; i++) {
        if (T[i] < b->Tlo)
            b->Tlo = T[i];
        if (T[i] > b->Thi)
            b->Thi = T[i];
    }
    for (int deg = 1; deg <= 3 && (size_t)deg + 2 < n; deg++) {
        double coef[6], xc, xs;
        double rss = mf_polyfit(T + b->from, rho + b->from, n, deg, NULL, coef,
                                &xc, &xs);
        if (rss < 0)
            continue;
        double bic = mf_bic(rss > 0 ? rss : 1e-300, n, (size_t)deg + 1);
        if (bic < best) {
            best = bic;
            b->deg = deg;
            memcpy(b->coef, coef, sizeof coef);
            b->xc = xc;
            b->xs = xs;
            *rss_out = rss;
        }
    }
}

void mf_resistivity_result_free(mf_resistivity_result *r)
{
    if (!r)
        return;
    free(r->T);
    free(r->rho);
    mf_lsq_result_free(r->lin);
    free(r);
}

/* The fit behind mf_resistivity_fit: rho(T) by branch, the linear law
 * and its hysteresis.
 * Inputs:  ds   a resistivity recording: read, never changed
 *          opt  the options (NULL: the defaults)
 * Returns: MF_OK with *out the result; MF_EINPUT / MF_ENOMEM with err set
 *          and *out untouched (NULL from mf_resistivity_fit). */
static int resistivity_fit(mf_dataset *ds, const mf_resistivity_options *opt,
                           mf_resistivity_result **out, mf_error *err)
{
    mf_resistivity_options defo;
    if (!opt) {
        mf_resistivity_options_default(&defo);
        opt = &defo;
    }
    double L, W, t;
    int rc;
    if ((rc = mf_dataset_meta_number(ds, "length_mm", &L, err)) ||
        (rc = mf_dataset_meta_number(ds, "width_mm", &W, err)) ||
        (rc = mf_dataset_meta_number(ds, "thickness_mm", &t, err)))
        return rc;
    if (!(L > 0 && W > 0 && t > 0))
        return mf_fail(err, MF_EINPUT,
                       "%s: length_mm, width_mm and thickness_mm must be "
                       "positive",
                       mf_dataset_path(ds));
    const double *T = mf_dataset_column(ds, "temperature_C", err);
    const double *R = mf_dataset_response(ds, "resistance_ohm", err);
    if (!T || !R)
        return MF_EINPUT;
    size_t n = mf_dataset_rows(ds);
    mf_resistivity_result *r = calloc(1, sizeof *r);
    if (!r)
        return mf_fail(err, MF_ENOMEM, "out of memory");
    r->n = n;
    r->ref_C = opt->ref_C;
    r->T = malloc(n * sizeof *r->T);
    r->rho = malloc(n * sizeof *r->rho);
    if (!r->T || !r->rho) {
        mf_resistivity_result_free(r);
        return mf_fail(err, MF_ENOMEM, "out of memory");
    }
    double geo = (W * 1e-3) * (t * 1e-3) / (L * 1e-3);
    size_t imax = 0;
    for (size_t i = 0; i < n; i++) {
        if (!(R[i] > 0)) {
            mf_resistivity_result_free(r);
            return mf_fail(err, MF_EINPUT,
                           "%s:%ld: resistance_ohm = %g; expected a positive "
                           "resistance",
                           mf_dataset_path(ds), mf_dataset_row_line(ds, i),
                           R[i]);
        }
        r->T[i] = T[i];
        r->rho[i] = R[i] * geo;
        if (T[i] > T[imax])
            imax = i;
    }
    /* The branches come from the order of the rows, so the rows must be in
     * recording order: a temperature that turns back and forth at the scale
     * of its trend (a moving mean against six noise sd) more than a heat–
     * cool run with a few controller overshoots would is a shuffled or
     * spliced file, whose "hysteresis" would be an artefact. */
    {
        size_t turns = 0, H = n >= 400 ? 8 : n / 50;
        double lo = T[0], hi = T[0];
        for (size_t i = 1; i < n; i++) {
            lo = fmin(lo, T[i]);
            hi = fmax(hi, T[i]);
        }
        /* 2 % of the span: the noise of a shuffled file is no guide */
        double tol = 0.02 * (hi - lo);
        double ext = NAN;
        int dir = 0;
        long first_turn = 0;
        for (size_t i = 0; i < n; i++) {
            size_t a = i > H ? i - H : 0, b = i + H + 1 < n ? i + H + 1 : n;
            double m = 0;
            for (size_t k = a; k < b; k++)
                m += T[k];
            m /= (double)(b - a);
            if (isnan(ext)) {
                ext = m;
                continue;
            }
            if (dir >= 0 && m > ext)
                ext = m, dir = dir ? dir : (m > T[0] + tol ? 1 : 0);
            else if (dir <= 0 && m < ext)
                ext = m, dir = dir ? dir : (m < T[0] - tol ? -1 : 0);
            if ((dir > 0 && m < ext - tol) || (dir < 0 && m > ext + tol)) {
                if (!turns)
                    first_turn = mf_dataset_row_line(ds, i);
                turns++;
                dir = -dir;
                ext = m;
            }
        }
        if (turns > 10) {
            mf_resistivity_result_free(r);
            return mf_fail(err, MF_EINPUT,
                           "%s:%ld: the temperature turns back %zu times (first here): the "
                           "heating and cooling branches follow from the order of the rows, "
                           "so expected them in recording order (a heating, then a cooling)",
                           mf_dataset_path(ds), first_turn, turns);
        }
    }
    /* Branches from the order of the rows: heating up to the hottest row,
     * cooling after it. */
    r->heat.from = 0;
    r->heat.to = imax + 1;
    r->cool.from = imax + 1;
    r->cool.to = n;
    r->has_cooling = n - (imax + 1) >= 4 && imax + 1 >= 4;

    struct line_data ld = {r->T, r->rho, 0, n, opt->ref_C};
    if ((rc = fit_line(&ld, &r->lin, err)) != MF_OK) {
        mf_resistivity_result_free(r);
        return rc;
    }
    r->rho_ref = r->lin->value[0];
    r->slope = r->lin->value[1];
    r->alpha = r->slope / r->rho_ref;

    mf_branch_fit *br[2] = {&r->heat, &r->cool};
    double rss_s = 0, dof_s = 0;
    for (int b = 0; b < (r->has_cooling ? 2 : 1); b++) {
        struct line_data bl = {r->T, r->rho, br[b]->from, br[b]->to,
                               opt->ref_C};
        if (!r->has_cooling) {
            bl.from = 0;
            bl.to = n;
            br[b]->to = n;
        }
        mf_lsq_result *lr = NULL;
        if ((rc = fit_line(&bl, &lr, err)) != MF_OK) {
            mf_resistivity_result_free(r);
            return rc;
        }
        br[b]->rho_ref = lr->value[0];
        br[b]->slope = lr->value[1];
        br[b]->se_rho_ref = lr->se[0];
        br[b]->se_slope = lr->se[1];
        mf_lsq_result_free(lr);
        double rss = 0;
        smooth_branch(r->T, r->rho, br[b], &rss);
        rss_s += rss;
        dof_s += (double)(br[b]->to - br[b]->from) - (br[b]->deg + 1);
    }
    /* Measurement noise from the smooth branch fits (they follow both the
     * curvature and the hysteresis); the linear fit is adequate when its
     * residuals are not much larger. */
    r->noise_sd = dof_s > 0 ? sqrt(rss_s / dof_s) : NAN;
    r->linear_rms = sqrt(r->lin->chi2 / (double)(n > 2 ? n - 2 : 1));
    r->ratio = r->linear_rms / r->noise_sd;
    r->adequate = r->ratio < 1.5;
    /* The line's standard errors from the measurement noise, not from its
     * residuals: the residuals also hold the curvature and the hysteresis
     * the line leaves out, the same in every repeat of the test — a bias
     * of the approximation (stated by ratio and max_deviation), not a
     * scatter of the estimate.  For a model linear in its parameters the
     * estimate's covariance is σ²(JᵀJ)⁻¹ whatever the model misses (its
     * expectation is the best line through the true curve), so the
     * residual-based covariance is scaled by (σ_noise/rms)².  The
     * residual-based errors stay beside them (se_*_lof). */
    double s = isfinite(r->ratio) && r->ratio > 1 ? 1 / r->ratio : 1;
    r->se_rho_ref_lof = r->lin->se[0];
    r->se_slope_lof = r->lin->se[1];
    r->se_rho_ref = s * r->se_rho_ref_lof;
    r->se_slope = s * r->se_slope_lof;
    r->cov_rs = s * s * r->lin->cov[1];
    /* δα by the delta method on α = k/ρ_ref */
    double va = r->alpha * r->alpha *
                (r->se_slope * r->se_slope / (r->slope * r->slope) +
                 r->se_rho_ref * r->se_rho_ref / (r->rho_ref * r->rho_ref) -
                 2 * r->cov_rs / (r->slope * r->rho_ref));
    r->se_alpha = va > 0 ? sqrt(va) : NAN;

    if (r->has_cooling) {
        double lo = fmax(r->heat.Tlo, r->cool.Tlo);
        double hi = fmin(r->heat.Thi, r->cool.Thi);
        int m = 400;
        r->max_fraction = 0;
        r->loop_area = 0;
        for (int i = 0; i <= m; i++) {
            double x = lo + (hi - lo) * i / m;
            double h = mf_polyval(r->heat.coef, r->heat.deg, r->heat.xc,
                                  r->heat.xs, x);
            double c = mf_polyval(r->cool.coef, r->cool.deg, r->cool.xc,
                                  r->cool.xs, x);
            double f = (c - h) / h;
            if (fabs(f) > fabs(r->max_fraction)) {
                r->max_fraction = f;
                r->at_C = x;
            }
            r->loop_area += (c - h) * (hi - lo) / m * (i == 0 || i == m ? 0.5 : 1);
        }
    } else {
        r->max_fraction = r->at_C = r->loop_area = NAN;
    }
    r->max_deviation = 0;
    for (int b = 0; b < (r->has_cooling ? 2 : 1); b++)
        for (size_t i = br[b]->from; i < br[b]->to; i++) {
            double sm = mf_polyval(br[b]->coef, br[b]->deg, br[b]->xc,
                                   br[b]->xs, r->T[i]);
            double li = r->rho_ref + r->slope * (r->T[i] - opt->ref_C);
            r->max_deviation = fmax(r->max_deviation, fabs(sm - li) / sm);
        }
    snprintf(r->verdict, sizeof r->verdict,
             "the linear approximation's residuals are %.2f times the "
             "measurement noise, its largest systematic deviation %.2f %% of "
             "rho: %s",
             r->ratio, 100 * r->max_deviation,
             r->adequate ? "adequate"
                         : "not adequate (curvature or hysteresis beyond the "
                           "noise; use the branch fits)");
    *out = r;
    return MF_OK;
}

/* Every failure names the file (and its line where the message has one);
 * GSL's handler is off inside (matfit/guard.h). */
int mf_resistivity_fit(mf_dataset *ds, const mf_resistivity_options *opt,
                       mf_resistivity_result **out, mf_error *err)
{
    *out = NULL; /* on any failure too */
    MF_GUARD_BEGIN;
    int rc = resistivity_fit(ds, opt, out, err);
    MF_GUARD_END;
    if (rc != MF_OK)
        mf_error_at(err, mf_dataset_path(ds));
    return rc;
}
