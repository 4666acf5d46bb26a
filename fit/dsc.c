/* DSC of a heating scan: glass transition by ASTM E1356 / ISO 11357-2,
 * peaks by ISO 11357-3, crystallinity, cp(T) (include/matfit/dsc.h). */
#include "matfit/dsc.h"
#include "matfit/plausible.h"

#include <math.h>
#include <stdint.h>

#include "matfit/guard.h"
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "matfit/forms.h"
#include "matfit/stats.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif


void mf_dsc_options_default(mf_dsc_options *o)
{
    o->filler_fraction = NAN;
    o->dh100 = 93.0;
    o->dh100_set = 0;
    o->threshold = 6.0;
    o->tg_before[0] = o->tg_before[1] = NAN;
    o->tg_after[0] = o->tg_after[1] = NAN;
}

void mf_dsc_result_free(mf_dsc_result *r)
{
    if (!r)
        return;
    mf_warnings_free(&r->warnings);
    free(r->T);
    free(r->y);
    free(r->ys);
    free(r->dy);
    free(r->baseline);
    free(r);
}

/* ---- smoothing ------------------------------------------------------- */

/* Rows each side of the smoothing window's centre used at most. */
#define MF_DSC_SMOOTH_ROWS 64

/* Local quadratic least squares around point i over [i−hw, i+hw]: the
 * smoothed value and first derivative (a Savitzky–Golay filter on an
 * uneven grid). */
static void local_quad(const double *T, const double *y, size_t n, size_t i,
                       size_t hw, double *val, double *der)
{
    size_t a = i > hw ? i - hw : 0, b = i + hw < n ? i + hw : n - 1;
    double S[5] = {0}, R[3] = {0};
    /* the window keeps its width in kelvin (0.75 K), so its rows grow with
     * the sampling density: beyond MF_DSC_SMOOTH_ROWS each side, every
     * step-th row is taken, a least-squares fit on evenly thinned rows,
     * which keeps the filter linear in the number of rows */
    size_t step = hw > MF_DSC_SMOOTH_ROWS ? hw / MF_DSC_SMOOTH_ROWS : 1;
    for (size_t j = a; j <= b; j += step) {
        double u = T[j] - T[i], p = 1;
        for (int k = 0; k < 5; k++, p *= u)
            S[k] += p;
        R[0] += y[j];
        R[1] += y[j] * u;
        R[2] += y[j] * u * u;
    }
    /* normal equations [[S0 S1 S2][S1 S2 S3][S2 S3 S4]] c = R by Cramer */
    double m[3][3] = {{S[0], S[1], S[2]}, {S[1], S[2], S[3]}, {S[2], S[3], S[4]}};
    double det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                 m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                 m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    if (fabs(det) < 1e-300) {
        *val = y[i];
        *der = 0;
        return;
    }
    double c0 = (R[0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                 m[0][1] * (R[1] * m[2][2] - m[1][2] * R[2]) +
                 m[0][2] * (R[1] * m[2][1] - m[1][1] * R[2])) / det;
    double c1 = (m[0][0] * (R[1] * m[2][2] - m[1][2] * R[2]) -
                 R[0] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                 m[0][2] * (m[1][0] * R[2] - R[1] * m[2][0])) / det;
    *val = c0;
    *der = c1;
}

/* ---- detection ------------------------------------------------------- */

struct region {
    size_t a, b; /* inclusive indices */
    int step;
    double lev, abs_; /* net and total change of level across it (W/g) */
};

/* Robust cubic background of the derivative: refitted while excluding
 * points more than 3 robust sd away (and their neighbourhood). */
static double background(const double *T, const double *d, size_t n,
                         size_t hw, size_t step, double *bg)
{
    unsigned char *mask = malloc(n);
    double *x = malloc(n * sizeof *x), *v = malloc(n * sizeof *v),
           *res = malloc(n * sizeof *res);
    double s = NAN, coef[6] = {0}, xc = 0, xs = 1;
    if (!mask || !x || !v || !res)
        goto out;
    memset(mask, 1, n);
    for (int it = 0; it < 10; it++) {
        /* the cubic and the scatter from every step-th row: the derivative
         * is smoothed over 2 hw rows, so rows closer than that add no
         * independent information, only cost */
        size_t k = 0;
        for (size_t i = 0; i < n; i += step)
            if (mask[i]) {
                x[k] = T[i];
                v[k++] = d[i];
            }
        if (k < 10 || mf_polyfit(x, v, k, 3, NULL, coef, &xc, &xs) < 0)
            break;
        k = 0;
        for (size_t i = 0; i < n; i++) {
            bg[i] = mf_polyval(coef, 3, xc, xs, T[i]);
            if (mask[i] && i % step == 0)
                res[k++] = fabs(d[i] - bg[i]);
        }
        s = 1.482602218505602 * mf_median(res, k);
        /* the rows within 2 hw of any row beyond 3 s left out: the nearest
         * such row before and after each, by two sweeps (linear in the
         * rows, where clearing 4 hw rows around each took hw times that) */
        size_t R = 2 * hw, last = SIZE_MAX;
        for (size_t i = 0; i < n; i++) {
            if (fabs(d[i] - bg[i]) > 3 * s)
                last = i;
            mask[i] = !(last != SIZE_MAX && i - last <= R);
        }
        last = SIZE_MAX;
        for (size_t i = n; i-- > 0;) {
            if (fabs(d[i] - bg[i]) > 3 * s)
                last = i;
            if (last != SIZE_MAX && last - i <= R)
                mask[i] = 0;
        }
    }
out:
    free(mask);
    free(x);
    free(v);
    free(res);
    return s;
}

/* ---- the glass transition ------------------------------------------- */

struct step_data {
    const double *T, *y;
    size_t a, n, stride; /* rows a, a + stride, ...: n of them */
};

static int step_resid(const double *p, double *r, void *d)
{
    const struct step_data *sd = d;
    const mf_form *f = mf_form_find("step");
    for (size_t i = 0; i < sd->n; i++)
        r[i] = sd->y[sd->a + i * sd->stride] - f->eval(p, sd->T[sd->a + i * sd->stride]);
    return 0;
}

/* J = −∂(step)/∂p from the form's analytic gradient */
static int step_jac(const double *p, double *J, void *d)
{
    const struct step_data *sd = d;
    const mf_form *f = mf_form_find("step");
    for (size_t i = 0; i < sd->n; i++) {
        f->grad(p, sd->T[sd->a + i * sd->stride], J + 6 * i);
        for (int k = 0; k < 6; k++)
            J[6 * i + k] = -J[6 * i + k];
    }
    return 0;
}

static size_t index_at(const double *T, size_t n, double t)
{
    size_t lo = 0, hi = n;
    while (lo < hi) {
        size_t mid = (lo + hi) / 2;
        if (T[mid] < t)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo < n ? lo : n - 1;
}

static void line_fit(const double *T, const double *y, size_t a, size_t b,
                     double line[2])
{
    double c[2], xc, xs;
    if (b > a + 3 && mf_polyfit(T + a, y + a, b - a, 1, NULL, c, &xc, &xs) >= 0) {
        line[1] = c[1] / xs;
        line[0] = c[0] - line[1] * xc;
    } else {
        line[1] = 0;
        line[0] = y[a];
    }
}

static double form_slope(const mf_form *f, const double *p, double T)
{
    double h = 1e-4;
    return (f->eval(p, T + h) - f->eval(p, T - h)) / (2 * h);
}

/* ASTM E1356 / ISO 11357-2 on one step region: baselines before and
 * after, the midpoint, onset and end by tangents.
 * Inputs:  rg the step's region; lo_lim, hi_lim the baselines' limits
 * Outputs: r->tg
 * Returns: MF_OK; MF_EINPUT (baselines of fewer than five points),
 *          MF_ENOCONV, MF_ENOMEM with r->tg not set. */
static int analyse_tg(mf_dsc_result *r, const struct region *rg,
                      double lo_lim, double hi_lim, const mf_dsc_options *o,
                      mf_error *err)
{
    const double *T = r->T, *y = r->y;
    size_t n = r->n;
    double Ta = T[rg->a], Tb = T[rg->b];
    double b0 = isfinite(o->tg_before[0]) ? o->tg_before[0] : fmax(lo_lim, Ta - 10);
    double b1 = isfinite(o->tg_before[1]) ? o->tg_before[1] : Ta;
    double a0 = isfinite(o->tg_after[0]) ? o->tg_after[0] : Tb;
    double a1 = isfinite(o->tg_after[1]) ? o->tg_after[1] : fmin(hi_lim, Tb + 10);
    size_t ib0 = index_at(T, n, b0), ib1 = index_at(T, n, b1);
    size_t ia0 = index_at(T, n, a0), ia1 = index_at(T, n, a1);
    if (ib1 < ib0 + 4 || ia1 < ia0 + 4)
        return MF_EINPUT;
    double L1[2], L2[2];
    line_fit(T, y, ib0, ib1, L1);
    line_fit(T, y, ia0, ia1, L2);
    /* start: the steepest point of the smoothed curve inside the step */
    size_t im = rg->a;
    for (size_t i = rg->a; i <= rg->b; i++)
        if (fabs(r->ys[i + 1 < n ? i + 1 : i] - r->ys[i > 0 ? i - 1 : i]) >
            fabs(r->ys[im + 1 < n ? im + 1 : im] - r->ys[im > 0 ? im - 1 : im]))
            im = i;
    double x0 = T[im];
    double w0 = fmax((Tb - Ta) / 8, 3 * (T[1] - T[0]));
    mf_lsq_param par[6] = {
        mf_lsq_par("value", "W/g", L1[0] + L1[1] * x0),
        mf_lsq_par("slope", "W/(g*K)", L1[1]),
        mf_lsq_par("delta", "W/g", (L2[0] + L2[1] * x0) - (L1[0] + L1[1] * x0)),
        mf_lsq_par_bounded("x0", "degC", x0, Ta - 5, Tb + 5),
        mf_lsq_par_bounded("width", "K", w0, 0.02, 0.5 * (a1 - b0)),
        mf_lsq_par("slope2", "W/(g*K)", L2[1])};
    struct step_data sd = {T, y, ib0, ia1 - ib0 + 1, 1};
    mf_lsq_problem pb = {.n = sd.n, .np = 6, .params = par, .f = step_resid,
                         .df = step_jac, .data = &sd};
    mf_lsq_result *res = mf_lsq_result_alloc(sd.n, 6);
    if (!res)
        return mf_fail(err, MF_ENOMEM, "out of memory");
    /* a step that does not fit is no glass transition in this region (the
     * caller goes on to the next; the report says when none was found), so
     * its error is not the analysis's */
    mf_error lerr = {0};
    /* a dense window: the step's fit on 1 row in stride first, then every
     * row by Gauss-Newton from it (mf_lsq_fit_thinned) */
    size_t stride = mf_lsq_search_stride(sd.n);
    struct step_data th = {T, y, ib0, (sd.n - 1) / stride + 1, stride};
    mf_lsq_problem tp = pb;
    tp.n = th.n;
    tp.data = &th;
    int rc = mf_lsq_fit_thinned(&pb, stride > 1 ? &tp : NULL, stride, NULL, res, &lerr);
    if (rc != MF_OK) {
        mf_lsq_result_free(res);
        return MF_ENOCONV;
    }
    /* the step model against the data's noise (ISO 11357-2 assumes one
     * step: two overlapping ones, a blend, are not one) */
    {
        mf_lack_of_fit lof;
        mf_lack_of_fit_eval(res->resid, sd.n, r->noise, &lof);
        if (lof.systematic)
            mf_warn(&r->warnings, MF_SEV_WARNING, "tg_dsc", "lack of fit at the glass transition: the step model's residuals "
                    "are %.1f times the noise, structured (runs z %.1f), worst at "
                    "%.1f-%.1f degC (two overlapping steps, or an event inside the "
                    "window: --tg-before/--tg-after set the baselines)",
                 lof.ratio, lof.runs_z, T[ib0 + lof.worst_a], T[ib0 + lof.worst_b]);
    }
    const mf_form *f = mf_form_find("step");
    const double *p = res->value;
    mf_dsc_tg *tg = &r->tg;
    memcpy(tg->step_par, p, sizeof tg->step_par);
    /* extrapolated baselines of the fitted step, as y = a + b·T */
    tg->before[1] = p[1];
    tg->before[0] = p[0] - p[1] * p[3];
    tg->after[1] = p[5];
    tg->after[0] = p[0] + p[2] - p[5] * p[3];
    /* inflection: the steepest point of the fitted curve */
    double best = 0, Ti = p[3];
    for (int k = -400; k <= 400; k++) {
        double t = p[3] + p[4] * k / 40.0;
        double s = fabs(form_slope(f, p, t) - 0.5 * (p[1] + p[5]));
        if (s > best) {
            best = s;
            Ti = t;
        }
    }
    double yi = f->eval(p, Ti), si = form_slope(f, p, Ti);
    tg->inflection = Ti;
    tg->tangent[1] = si;
    tg->tangent[0] = yi - si * Ti;
    double l1 = tg->before[0] + tg->before[1] * Ti;
    double l2 = tg->after[0] + tg->after[1] * Ti;
    tg->onset = Ti - (yi - l1) / (si - tg->before[1]);
    tg->end = Ti - (yi - l2) / (si - tg->after[1]);
    /* midpoint: the curve crosses the line halfway between the baselines */
    double lo = tg->onset - 2 * p[4], hi = tg->end + 2 * p[4];
    for (int it = 0; it < 200; it++) {
        double mid = 0.5 * (lo + hi);
        double half = 0.5 * (tg->before[0] + tg->before[1] * mid +
                             tg->after[0] + tg->after[1] * mid);
        double flo = f->eval(p, lo) - 0.5 * (tg->before[0] + tg->before[1] * lo +
                                             tg->after[0] + tg->after[1] * lo);
        if ((f->eval(p, mid) - half) * flo > 0)
            lo = mid;
        else
            hi = mid;
    }
    tg->midpoint = 0.5 * (lo + hi);
    double h = (tg->after[0] + tg->after[1] * tg->midpoint) -
               (tg->before[0] + tg->before[1] * tg->midpoint);
    tg->delta_cp = fabs(h) / r->rate_K_s;
    tg->se_delta_cp = res->se[2] / r->rate_K_s;
    tg->se_midpoint = res->se[3];
    tg->se_inflection = res->se[3];
    /* onset and end sit two widths from the centre of a logistic */
    tg->se_onset = tg->se_end = hypot(res->se[3], 2 * res->se[4]);
    tg->before_range[0] = T[ib0];
    tg->before_range[1] = T[ib1];
    tg->after_range[0] = T[ia0];
    tg->after_range[1] = T[ia1];
    tg->found = 1;
    mf_lsq_result_free(res);
    return MF_OK;
}

/* A step region that left analyse_tg no baseline (it ran from the scan's
 * start-up hook, or into the next event, through a baseline whose wander
 * exceeds the derivative's noise): the step alone, from its steepest point
 * out to where the derivative's excess falls below 2 % of its peak (or
 * the noise), padded by the smoothing half-width, analysed again; said in
 * a note when it is found so.
 * Inputs:  rg the region; d, bg, sd the derivative, its background and
 *          noise; hw the half-width; lo, hi the baselines' limits
 * Outputs: r->tg (and the note) when the step is analysed */
static void tg_tightened(mf_dsc_result *r, const struct region *rg, const double *d,
                         const double *bg, double sd, size_t hw, double lo, double hi,
                         const mf_dsc_options *o, mf_error *err)
{
    size_t im = rg->a;
    for (size_t i = rg->a; i <= rg->b; i++)
        if (fabs(d[i] - bg[i]) > fabs(d[im] - bg[im]))
            im = i;
    double stop = fmax(sd, 0.02 * fabs(d[im] - bg[im]));
    size_t a = im, b = im;
    while (a > rg->a && fabs(d[a - 1] - bg[a - 1]) > stop)
        a--;
    while (b < rg->b && fabs(d[b + 1] - bg[b + 1]) > stop)
        b++;
    struct region t = *rg;
    t.a = a > rg->a + hw ? a - hw : rg->a;
    t.b = b + hw < rg->b ? b + hw : rg->b;
    if (t.a == rg->a && t.b == rg->b)
        return; /* nothing tighter to try */
    if (analyse_tg(r, &t, lo, hi, o, err) == MF_OK && r->tg.found)
        mf_warn(&r->warnings, MF_SEV_NOTE, "tg_region",
                "the glass step's region ran %.1f-%.1f degC (the baseline beside it wanders "
                "beyond the noise); the step was taken as %.1f-%.1f degC, where its rate "
                "exceeds 2 %% of its peak: --tg-before/--tg-after set the baselines",
                r->T[rg->a], r->T[rg->b], r->T[t.a], r->T[t.b]);
}

/* ---- peaks ----------------------------------------------------------- */

/* Normalised bi-Gaussian: area 1, widths sl (left) and sr (right). */
/* The glass transition read across rows a..b, a region it shares with an
 * event (the baselines within lo..hi), and said where found. */
static void tg_across(mf_dsc_result *r, size_t a, size_t b, double lo, double hi,
                      const mf_dsc_options *o, mf_error *err)
{
    struct region both = {a, b, 1, 0, 0};
    analyse_tg(r, &both, lo, hi, o, err);
    if (r->tg.found)
        mf_warn(&r->warnings, MF_SEV_WARNING, "tg_overlap", "the glass transition at %.1f "
                "degC overlaps a thermal event (%.1f-%.1f degC): its step is read across "
                "the region that holds both (matfit diagnose names what overlaps)",
                r->tg.midpoint, r->T[a], r->T[b]);
}

static double bigauss(double T, double c, double sl, double sr)
{
    double s = T < c ? sl : sr;
    double A = 2.0 / (sqrt(2 * M_PI) * (sl + sr));
    return A * exp(-0.5 * (T - c) * (T - c) / (s * s));
}

struct deconv {
    const double *T, *z;
    size_t a, n, k;
};

static int deconv_resid(const double *p, double *r, void *d)
{
    const struct deconv *dc = d;
    for (size_t i = 0; i < dc->n; i++) {
        double t = dc->T[dc->a + i], m = 0;
        for (size_t j = 0; j < dc->k; j++)
            m += p[4 * j] * bigauss(t, p[4 * j + 1], p[4 * j + 2], p[4 * j + 3]);
        r[i] = dc->z[dc->a + i] - m;
    }
    return 0;
}

static int add_event(mf_dsc_result *r, const mf_dsc_event *e)
{
    if (r->nevents >= MF_DSC_MAX_EVENTS)
        return -1;
    r->events[r->nevents++] = *e;
    return 0;
}

/* One region [a, b] of one sign s (+1 exotherm). */
/* The part of an enthalpy's uncertainty the integration limits make (ISO
 * 11357-3 leaves them to the operator): the event integrated over a linear
 * baseline between limits moved by ±10 % of its width, half the spread of
 * those areas. */
static double limits_spread(const double *T, const double *y, const double *ys, size_t n,
                            size_t a, size_t b)
{
    size_t d = (b - a) / 10;
    if (a < d)
        d = a;
    if (b + d >= n)
        d = n - 1 - b;
    if (d == 0)
        return 0;
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    for (int ia = -1; ia <= 1; ia++)
        for (int ib = -1; ib <= 1; ib++) {
            size_t a2 = (size_t)((long)a + ia * (long)d), b2 = (size_t)((long)b + ib * (long)d);
            double area = 0;
            for (size_t i = a2 + 1; i <= b2; i++) {
                /* the baseline through the smoothed signal at the limits */
                double B0 = ys[a2] + (ys[b2] - ys[a2]) * (T[i - 1] - T[a2]) / (T[b2] - T[a2]);
                double B1 = ys[a2] + (ys[b2] - ys[a2]) * (T[i] - T[a2]) / (T[b2] - T[a2]);
                area += 0.5 * ((y[i] - B1) + (y[i - 1] - B0)) * (T[i] - T[i - 1]);
            }
            lo = fmin(lo, fabs(area));
            hi = fmax(hi, fabs(area));
        }
    return 0.5 * (hi - lo);
}

/* The quiet lines beside an event [a, b] (ISO 11357-3 baselines): each side
 * a straight line over up to 6 °C of quiet data within [lo_lim, hi_lim]; a
 * side with less than 3 °C only sets the level, with the other's slope. */
struct event_lines {
    double L1[2], L2[2];  /* before and after: intercept, slope */
    double se1, se2;      /* each line's standard error at the centre */
    int have1, have2;     /* each a fitted line (not a level) */
    size_t qa0, qb1;      /* the quiet stretches: [qa0, a) and (b, qb1) */
};

static void quiet_lines(const mf_dsc_result *r, size_t a, size_t b, double lo_lim,
                        double hi_lim, struct event_lines *q)
{
    const double *T = r->T, *y = r->y;
    size_t n = r->n;
    double Ta = T[a], Tb = T[b], Tc = 0.5 * (Ta + Tb);
    q->qa0 = index_at(T, n, fmax(lo_lim, Ta - 6));
    q->qb1 = index_at(T, n, fmin(hi_lim, Tb + 6));
    q->L1[0] = r->ys[a];
    q->L1[1] = 0;
    q->L2[0] = r->ys[b];
    q->L2[1] = 0;
    q->se1 = q->se2 = HUGE_VAL;
    q->have1 = a > q->qa0 + 8 && Ta - T[q->qa0] >= 3.0;
    q->have2 = q->qb1 > b + 8 && T[q->qb1] - Tb >= 3.0;
    if (q->have1)
        line_fit(T, y, q->qa0, a, q->L1);
    if (q->have2)
        line_fit(T, y, b + 1, q->qb1, q->L2);
    for (int side = 0; side < 2; side++) {
        size_t i0 = side ? b + 1 : q->qa0, i1 = side ? q->qb1 : a;
        double *Lx = side ? q->L2 : q->L1, *sx = side ? &q->se2 : &q->se1;
        int have = side ? q->have2 : q->have1;
        if (i1 <= i0 + 2)
            continue;
        if (!have) { /* level only */
            Lx[1] = side ? (q->have1 ? q->L1[1] : 0) : (q->have2 ? q->L2[1] : 0);
            double mean = 0, tm = 0;
            for (size_t i = i0; i < i1; i++) {
                mean += y[i];
                tm += T[i];
            }
            mean /= (double)(i1 - i0);
            tm /= (double)(i1 - i0);
            Lx[0] = mean - Lx[1] * tm;
            continue;
        }
        /* standard error of the line's value at the centre */
        double tm = 0, sxx = 0, rss = 0;
        for (size_t i = i0; i < i1; i++)
            tm += T[i];
        tm /= (double)(i1 - i0);
        for (size_t i = i0; i < i1; i++) {
            double e = y[i] - (Lx[0] + Lx[1] * T[i]);
            rss += e * e;
            sxx += (T[i] - tm) * (T[i] - tm);
        }
        double s2 = rss / (double)(i1 - i0 - 2);
        *sx = sqrt(s2 * (1.0 / (double)(i1 - i0) + (Tc - tm) * (Tc - tm) / sxx));
    }
}

/* The event's baseline B[0..m) under [a, b]: the straight line between the
 * quiet lines' ends, and where the heat capacity differs across the event
 * (the lines disagree where they meet) the sigmoidal baseline of ISO
 * 11357-3, B = L1·(1 − F) + L2·F with F the partial area, iterated.  The
 * area against the straight line in *area_linear; returns whether it is
 * sigmoidal. */
static int event_baseline(const mf_dsc_result *r, size_t a, size_t b,
                          const struct event_lines *q, double *B, double *area_linear)
{
    const double *T = r->T, *y = r->y;
    const double *L1 = q->L1, *L2 = q->L2;
    double Ta = T[a], Tb = T[b], Tc = 0.5 * (Ta + Tb);
    double z0 = L1[0] + L1[1] * Ta, z1 = L2[0] + L2[1] * Tb;
    size_t m = b - a + 1;
    *area_linear = 0;
    for (size_t i = 0; i < m; i++)
        B[i] = z0 + (z1 - z0) * (T[a + i] - Ta) / (Tb - Ta);
    for (size_t i = 1; i < m; i++)
        *area_linear += 0.5 * ((y[a + i] - B[i]) + (y[a + i - 1] - B[i - 1])) *
                        (T[a + i] - T[a + i - 1]);
    double gap = (L2[0] + L2[1] * Tc) - (L1[0] + L1[1] * Tc);
    double zmax = 0;
    for (size_t i = 0; i < m; i++)
        zmax = fmax(zmax, fabs(r->ys[a + i] - B[i]));
    int sigmoidal = q->have1 && q->have2 && fabs(gap) > 5 * hypot(q->se1, q->se2) &&
                    fabs(gap) > 0.03 * zmax;
    for (int it = 0; sigmoidal && it < 4; it++) {
        double tot = 0, cum = 0;
        for (size_t i = 1; i < m; i++)
            tot += 0.5 * ((y[a + i] - B[i]) + (y[a + i - 1] - B[i - 1])) *
                   (T[a + i] - T[a + i - 1]);
        double prev = y[a] - B[0];
        for (size_t i = 0; i < m; i++) {
            double zi = y[a + i] - B[i];
            if (i)
                cum += 0.5 * (zi + prev) * (T[a + i] - T[a + i - 1]);
            prev = zi;
            double F = tot != 0 ? cum / tot : (double)i / (double)(m - 1);
            F = F < 0 ? 0 : (F > 1 ? 1 : F);
            double t = T[a + i];
            B[i] = (L1[0] + L1[1] * t) * (1 - F) + (L2[0] + L2[1] * t) * F;
        }
    }
    return sigmoidal;
}

/* The maxima of s·zs over [a, b] above thr (at most MF_DSC_MAX_COMPONENTS,
 * each prominent over the previous one) into peaks; their count, or −1
 * when out of memory.  A maximum is the first row of its ±hw window to
 * reach the window's largest value (a quantised plateau has one maximum):
 * the window's right part [i, i+hw] is at most v, its left part [i−hw, i)
 * below v.  Both by sliding-window maxima, so the scan is linear in the
 * event's rows whatever its width (the direct check was quadratic). */
static int event_maxima(const double *zs, size_t a, size_t b, int s, double thr,
                        size_t *peaks)
{
    size_t m = b - a + 1, np = 0, hw = 1;
    while (hw < m / 40)
        hw++;
    if (m <= 2 * hw)
        return 0; /* no row has a whole window */
    double *sv = malloc(m * sizeof *sv), *right = malloc(m * sizeof *right),
           *left = malloc(m * sizeof *left);
    if (sv && right && left)
        for (size_t i = 0; i < m; i++)
            sv[i] = s * zs[a + i];
    if (!sv || !right || !left || mf_window_max(sv, m, hw + 1, right) ||
        mf_window_max(sv, m, hw, left)) {
        free(sv);
        free(right);
        free(left);
        return -1;
    }
    for (size_t i = a + hw; i + hw <= b && np < MF_DSC_MAX_COMPONENTS; i++) {
        double v = s * zs[i];
        if (v < thr)
            continue;
        /* right[k] = max sv[k .. k+hw], left[k] = max sv[k .. k+hw−1] */
        if (right[i - a] > v || left[i - a - hw] >= v)
            continue;
        /* prominence: the dip to the previous maximum */
        if (np) {
            double dip = HUGE_VAL;
            for (size_t j = peaks[np - 1]; j <= i; j++)
                dip = fmin(dip, s * zs[j]);
            double smaller = fmin(v, s * zs[peaks[np - 1]]);
            if (dip > 0.8 * smaller) {
                if (v > s * zs[peaks[np - 1]])
                    peaks[np - 1] = i;
                continue;
            }
        }
        peaks[np++] = i;
    }
    free(sv);
    free(right);
    free(left);
    return (int)np;
}

/* One peak: its temperature (the vertex of a parabola through the smoothed
 * top), onset and end by the tangents at the edges' steepest points (the
 * slope from the local regression: the maximum of a difference quotient
 * would be biased steep by the noise), its enthalpy and the uncertainty
 * of it (the noise over the integral, the baseline level at both ends,
 * half the difference the choice of baseline makes, the limits). */
static void single_event(mf_dsc_result *r, size_t a, size_t b, size_t ip, int s,
                         const double *B, const double *z, const double *zs,
                         const struct event_lines *q, double area_linear, mf_dsc_event *e)
{
    const double *T = r->T;
    double Ta = T[a], Tb = T[b];
    size_t m = b - a + 1;
    double tp = T[ip];
    if (ip > a && ip < b) {
        double y0 = zs[ip - 1], y1 = zs[ip], y2 = zs[ip + 1];
        double den = y0 - 2 * y1 + y2;
        if (den != 0)
            tp = T[ip] + 0.5 * (y0 - y2) / den * 0.5 * (T[ip + 1] - T[ip - 1]);
    }
    size_t il = a, ir = b;
    double gl = 0, gr = 0;
    for (size_t i = a + 1; i < ip; i++) {
        double Bp = (B[i - a + 1] - B[i - a - 1]) / (T[i + 1] - T[i - 1]);
        double g = s * (r->dy[i] - Bp);
        if (g > gl) {
            gl = g;
            il = i;
        }
    }
    for (size_t i = ip + 1; i < b; i++) {
        double Bp = (B[i - a + 1] - B[i - a - 1]) / (T[i + 1] - T[i - 1]);
        double g = -s * (r->dy[i] - Bp);
        if (g > gr) {
            gr = g;
            ir = i;
        }
    }
    e->peak = tp;
    e->onset = gl > 0 ? T[il] - s * zs[il] / gl : Ta;
    e->end = gr > 0 ? T[ir] + s * zs[ir] / gr : Tb;
    double area = 0;
    for (size_t i = a + 1; i <= b; i++)
        area += 0.5 * (z[i] + z[i - 1]) * (T[i] - T[i - 1]);
    double beta = r->rate_K_s;
    e->enthalpy = fabs(area) / beta;
    double dT = (Tb - Ta) / (double)(m - 1);
    double s_noise = r->noise * dT * sqrt((double)m);
    double s_base = r->noise / sqrt(fmax(1.0, (double)(a - q->qa0))) * (Tb - Ta);
    double s_choice = 0.5 * fabs(fabs(area) - fabs(area_linear));
    double s_limits = limits_spread(T, r->y, r->ys, r->n, a, b);
    e->se_enthalpy = sqrt(s_noise * s_noise + s_base * s_base + s_choice * s_choice +
                          s_limits * s_limits) /
                     beta;
    add_event(r, e);
}

/* Overlapping peaks: a sum of bi-Gaussian components, one event each; when
 * they cannot be separated, said in the notes (the fit's error is not the
 * analysis's).  MF_ENOMEM or MF_OK. */
static int overlapping_events(mf_dsc_result *r, size_t a, size_t b, const size_t *peaks,
                              size_t k, const double *z, const double *zs, mf_dsc_event *e)
{
    const double *T = r->T;
    double Ta = T[a], Tb = T[b], beta = r->rate_K_s;
    size_t m = b - a + 1;
    mf_lsq_param *par = calloc(4 * k, sizeof *par);
    char (*names)[16] = calloc(4 * k, sizeof *names);
    if (!par || !names) {
        free(par);
        free(names);
        return MF_ENOMEM;
    }
    for (size_t j = 0; j < k; j++) {
        double left = j ? 0.5 * (T[peaks[j]] - T[peaks[j - 1]]) : T[peaks[j]] - Ta;
        double right = j + 1 < k ? 0.5 * (T[peaks[j + 1]] - T[peaks[j]]) : Tb - T[peaks[j]];
        double wl = fmax(left / 2.5, 0.05), wr = fmax(right / 2.5, 0.05);
        double h = zs[peaks[j]];
        double A0 = h * sqrt(2 * M_PI) * 0.5 * (wl + wr);
        snprintf(names[4 * j], 16, "area%d", (int)(j + 1) % 10);
        snprintf(names[4 * j + 1], 16, "center%d", (int)(j + 1) % 10);
        snprintf(names[4 * j + 2], 16, "wleft%d", (int)(j + 1) % 10);
        snprintf(names[4 * j + 3], 16, "wright%d", (int)(j + 1) % 10);
        par[4 * j] = mf_lsq_par(names[4 * j], "W*K/g", A0);
        par[4 * j + 1] = mf_lsq_par_bounded(names[4 * j + 1], "degC", T[peaks[j]], Ta, Tb);
        par[4 * j + 2] = mf_lsq_par_bounded(names[4 * j + 2], "K", wl, 0.01, Tb - Ta);
        par[4 * j + 3] = mf_lsq_par_bounded(names[4 * j + 3], "K", wr, 0.01, Tb - Ta);
    }
    struct deconv dc = {T, z, a, m, k};
    mf_lsq_problem pb = {.n = m, .np = 4 * k, .params = par, .f = deconv_resid, .data = &dc};
    mf_lsq_result *res = mf_lsq_result_alloc(m, 4 * k);
    mf_error lerr = {0};
    int rc = res ? MF_OK : MF_ENOMEM;
    if (res && mf_lsq_fit(&pb, NULL, res, &lerr) == MF_OK) {
        for (size_t j = 0; j < k; j++) {
            const double *q = res->value + 4 * j;
            e->component = (int)j + 1;
            e->peak = q[1];
            e->onset = q[1] - 2 * q[2];
            e->end = q[1] + 2 * q[3];
            e->enthalpy = fabs(q[0]) / beta;
            e->se_enthalpy = res->se[4 * j] / beta;
            add_event(r, e);
        }
    } else if (res) {
        snprintf(r->notes, sizeof r->notes,
                 "overlapping peaks between %.1f and %.1f degC could not "
                 "be separated",
                 Ta, Tb);
    }
    mf_lsq_result_free(res);
    free(par);
    free(names);
    return rc;
}

/* One thermal event over [a, b] (ISO 11357-3): its quiet lines, baseline,
 * maxima, then one peak's construction or the overlapping peaks' fit.
 * MF_OK, or MF_ENOMEM (the analysis then fails: out of memory must not
 * silently drop an event). */
static int analyse_peaks(mf_dsc_result *r, size_t a, size_t b, double lo_lim,
                         double hi_lim, double thr)
{
    const double *T = r->T, *y = r->y;
    size_t n = r->n, m = b - a + 1;
    struct event_lines q;
    quiet_lines(r, a, b, lo_lim, hi_lim, &q);
    double *B = malloc(m * sizeof *B), *z = malloc(n * sizeof *z),
           *zs = malloc(n * sizeof *zs);
    int rc = MF_OK;
    if (!B || !z || !zs) {
        rc = MF_ENOMEM;
        goto out;
    }
    double area_linear;
    int sigmoidal = event_baseline(r, a, b, &q, B, &area_linear);
    for (size_t i = 0; i < m; i++) {
        z[a + i] = y[a + i] - B[i];
        zs[a + i] = r->ys[a + i] - B[i];
    }
    /* the sign of the event, and its maxima (of s·zs) */
    double ext = 0;
    for (size_t i = a; i <= b; i++)
        if (fabs(zs[i]) > fabs(ext))
            ext = zs[i];
    int s = ext > 0 ? 1 : -1;
    size_t peaks[MF_DSC_MAX_COMPONENTS];
    int np = event_maxima(zs, a, b, s, thr * r->noise, peaks);
    if (np <= 0) {
        rc = np < 0 ? MF_ENOMEM : MF_OK;
        goto out;
    }
    mf_dsc_event e = {0};
    e.exo = s > 0;
    e.from = T[a];
    e.to = T[b];
    e.sigmoidal = sigmoidal;
    memcpy(e.base_before, q.L1, sizeof q.L1);
    memcpy(e.base_after, q.L2, sizeof q.L2);
    for (size_t i = 0; i < m; i++)
        r->baseline[a + i] = B[i];
    if (np == 1)
        single_event(r, a, b, peaks[0], s, B, z, zs, &q, area_linear, &e);
    else
        rc = overlapping_events(r, a, b, peaks, (size_t)np, z, zs, &e);
out:
    free(B);
    free(z);
    free(zs);
    return rc;
}

/* ---- cp(T) ------------------------------------------------------------ */

struct cp_data {
    const double *T, *cp;
    size_t n;
};

static int cp_resid(const double *p, double *r, void *d)
{
    const struct cp_data *c = d;
    const mf_form *f = mf_form_find("step");
    for (size_t i = 0; i < c->n; i++)
        r[i] = c->cp[i] - f->eval(p, c->T[i]);
    return 0;
}

static int cp_jac(const double *p, double *J, void *d)
{
    const struct cp_data *c = d;
    const mf_form *f = mf_form_find("step");
    for (size_t i = 0; i < c->n; i++) {
        f->grad(p, c->T[i], J + 6 * i);
        for (int k = 0; k < 6; k++)
            J[6 * i + k] = -J[6 * i + k];
    }
    return 0;
}

static void fit_cp(mf_dsc_result *r, const struct region *rg, size_t nr)
{
    size_t n = r->n, stride = n > 3000 ? n / 3000 : 1, k = 0;
    double *T = malloc(n * sizeof *T), *cp = malloc(n * sizeof *cp);
    if (!T || !cp)
        goto out;
    for (size_t i = 0; i < n; i += stride) {
        int inside = 0;
        for (size_t j = 0; j < nr; j++)
            if (!rg[j].step && i >= rg[j].a && i <= rg[j].b)
                inside = 1;
        if (inside)
            continue;
        T[k] = r->T[i];
        cp[k++] = -r->y[i] / r->rate_K_s * 1000.0; /* J/(kg·K) */
    }
    if (k < 12)
        goto out;
    const double *sp = r->tg.step_par;
    double sc = -1000.0 / r->rate_K_s;
    mf_lsq_param par[6] = {mf_lsq_par("value", "J/(kg*K)", sc * sp[0]),
                           mf_lsq_par("slope", "J/(kg*K)", sc * sp[1]),
                           mf_lsq_par("delta", "J/(kg*K)", sc * sp[2]),
                           mf_lsq_par("x0", "degC", sp[3]),
                           mf_lsq_par_bounded("width", "K", sp[4], 0.01, 50),
                           mf_lsq_par("slope2", "J/(kg*K)", sc * sp[5])};
    struct cp_data cd = {T, cp, k};
    mf_lsq_problem pb = {.n = k, .np = 6, .params = par, .f = cp_resid,
                         .df = cp_jac, .data = &cd};
    mf_lsq_result *res = mf_lsq_result_alloc(k, 6);
    /* no cp(T) where its fit fails (has_cp stays 0): reported as absent */
    mf_error lerr = {0};
    if (res && mf_lsq_fit(&pb, NULL, res, &lerr) == MF_OK) {
        memcpy(r->cp_par, res->value, sizeof r->cp_par);
        memcpy(r->cp_se, res->se, sizeof r->cp_se);
        memcpy(r->cp_cov, res->cov, sizeof r->cp_cov);
        r->cp_range[0] = r->T[0];
        r->cp_range[1] = r->T[n - 1];
        r->has_cp = 1;
    }
    mf_lsq_result_free(res);
out:
    free(T);
    free(cp);
}

/* ---- the temperature axis ------------------------------------------- */

/* How far T falls below its running maximum at the most (0 when it never
 * does), the row where into *at. */
static double largest_fold(const double *T, size_t n, size_t *at)
{
    double fall = 0, top = n ? T[0] : 0;
    *at = 0;
    for (size_t i = 0; i < n; i++) {
        if (top - T[i] > fall) {
            fall = top - T[i];
            *at = i;
        }
        top = fmax(top, T[i]);
    }
    return fall;
}

/* A sample temperature that reverses inside a scan recorded in time
 * order — recalescence, a crystallisation's heat outrunning the cooling
 * (the TA 2920 eicosane cooling run rises 0.01 K at its exotherm) — leaves
 * no monotone temperature to analyse against; the furnace's programmed
 * temperature is, and the least-squares line through the sample's T(t) is
 * that program as the sample follows it (ISO 11357-1 reads events against
 * the program where the sample's own temperature is not monotone).
 * Inputs:  T the rows' temperatures (rising in row order but for the
 *          reversal); rate the stated rate, K/min; fall, at the reversal's
 *          size and row (largest_fold), for the note
 * Returns: MF_OK with *prog a new array (the caller's) and note saying
 *          what was done; MF_EINPUT where the rows are not such a scan (no
 *          time column, time not monotone, the line's rate not the stated
 *          one within 25 %, or T off the line by more than 15 % of its
 *          span: segments, not a reversal); MF_ENOMEM. */
static int programmed_axis(mf_dataset *ds, const double *T, size_t n, double rate,
                           double fall, size_t at, double **prog, char *note, size_t cap)
{
    const double *t = mf_dataset_has(ds, "time_s") ? mf_dataset_column(ds, "time_s", NULL)
                                                   : NULL;
    if (!t || n < 3)
        return MF_EINPUT;
    int dir = t[n - 1] > t[0] ? 1 : -1;
    for (size_t i = 1; i < n; i++)
        if (!(dir * (t[i] - t[i - 1]) > 0))
            return MF_EINPUT;
    /* the line through the rows the fold leaves alone: refitted without
     * the rows off it by more than 3 robust sd (the fold would pull a
     * plain line towards itself and shift every event) */
    double b, a;
    double *xs = malloc(2 * n * sizeof *xs), *ys = xs ? xs + n : NULL;
    if (!xs)
        return MF_ENOMEM;
    if (mf_linreg(t, T, n, &b, NULL, &a, NULL) != 0) {
        free(xs);
        return MF_EINPUT;
    }
    for (int pass = 0; pass < 3; pass++) {
        for (size_t i = 0; i < n; i++)
            ys[i] = fabs(T[i] - (a + b * t[i]));
        double cut = 3 * 1.4826 * mf_median(ys, n);
        size_t m = 0;
        for (size_t i = 0; i < n; i++)
            if (fabs(T[i] - (a + b * t[i])) <= cut) {
                xs[m] = t[i];
                ys[m++] = T[i];
            }
        if (m < n / 2 || mf_linreg(xs, ys, m, &b, NULL, &a, NULL) != 0)
            break;
    }
    free(xs);
    if (!(dir * b > 0) || !(fabs(b) * 60 > 0.8 * rate && fabs(b) * 60 < 1.25 * rate))
        return MF_EINPUT;
    double dev = 0;
    for (size_t i = 0; i < n; i++)
        dev = fmax(dev, fabs(T[i] - (a + b * t[i])));
    if (!(dev < 0.15 * fabs(T[n - 1] - T[0])))
        return MF_EINPUT;
    double *p = malloc(n * sizeof *p);
    if (!p)
        return MF_ENOMEM;
    for (size_t i = 0; i < n; i++)
        p[i] = a + b * t[i];
    snprintf(note, cap, "the sample temperature reverses by %.3g K near %.2f degC (line %ld: "
             "recalescence, the heat of a crystallisation outrunning the %s); the events are "
             "located on the programmed temperature, the line through T(t) at %.4g degC/min, "
             "which the sample's own stays within %.2g K of", fall, T[at],
             mf_dataset_row_line(ds, at), dir < 0 ? "cooling" : "scan", fabs(b) * 60, dev);
    *prog = p;
    return MF_OK;
}

/* ---- the whole analysis --------------------------------------------- */

/* The analysis behind mf_dsc_fit (ISO 11357-1/-2, ASTM E1356): regions,
 * the glass transition, the events, cp.
 * Inputs:  ds   a heating scan (test = dsc): read, never changed
 *          opt  the options (NULL: mf_dsc_options_default)
 * Returns: MF_OK with *out the result (the caller's); MF_EINPUT (a file
 *          the analysis cannot take, err says why) or MF_ENOMEM with *out
 *          untouched (mf_dsc_fit has set it NULL). */
static int dsc_fit(mf_dataset *ds, const mf_dsc_options *opt, mf_dsc_result **out,
                   mf_error *err)
{
    mf_dsc_options defo;
    if (!opt) {
        mf_dsc_options_default(&defo);
        opt = &defo;
    }
    const char *path = mf_dataset_path(ds);
    double mass, rate;
    int rc;
    if ((rc = mf_dataset_meta_number(ds, "mass_mg", &mass, err)) ||
        (rc = mf_dataset_meta_number(ds, "rate_C_per_min", &rate, err)))
        return rc;
    if (!(mass > 0) || !(rate > 0))
        return mf_fail(err, MF_EINPUT,
                       "%s: mass_mg and rate_C_per_min must be positive (a "
                       "heating scan)",
                       path);
    const char *exo = mf_dataset_meta_string(ds, "exo");
    int exo_up = !exo || strcmp(exo, "down") != 0;
    const double *T = mf_dataset_column(ds, "temperature_C", err);
    const double *q = T ? mf_dataset_response(ds, "heat_flow_mW", err) : NULL;
    if (!q)
        return MF_EINPUT;
    size_t n = mf_dataset_rows(ds);
    /* a cooling scan is read from low to high temperature (read/import.c):
     * its time runs backwards along the rows, and its exotherms are the
     * crystallisation from the melt */
    const double *tcol = mf_dataset_has(ds, "time_s") ? mf_dataset_column(ds, "time_s", NULL)
                                                      : NULL;
    int cooling = tcol && n > 1 && tcol[n - 1] < tcol[0];
    double *prog = NULL;
    char axis_note[400] = "";
    /* a cooling scan's sample temperature that folds back at all (beyond
     * its noise: recalescence), or any scan whose rows reverse, is
     * analysed on the programmed temperature where the time allows */
    size_t fold_at;
    double fold = largest_fold(T, n, &fold_at);
    rc = mf_dataset_check_rising(ds, "temperature_C", T,
                                 cooling ? "a cooling scan" : "a heating scan", err);
    if (rc == MF_EINPUT || (rc == MF_OK && cooling && fold > mf_trend_tolerance(T, n))) {
        int prc = programmed_axis(ds, T, n, rate, fold, fold_at, &prog, axis_note,
                                  sizeof axis_note);
        if (prc == MF_ENOMEM)
            return mf_fail(err, MF_ENOMEM, "out of memory");
        if (prc == MF_OK) {
            T = prog;
            rc = MF_OK;
        } else if (rc == MF_OK) {
            /* a folded temperature is no axis, and no program stands in */
            return mf_fail(err, MF_EINPUT, "%s: the sample temperature of this cooling scan "
                           "folds back by %.3g K (recalescence) and no programmed temperature "
                           "can stand in for it (expected a time column along which the "
                           "temperature follows the stated %g degC/min within 15 %% of its "
                           "span); the events cannot be located", path, fold, rate);
        }
    }
    if (rc != MF_OK)
        return rc; /* err says where the rows reverse */
    if (n < 50) {
        free(prog);
        return mf_fail(err, MF_EINPUT,
                       "%s: %zu rows; the DSC analysis needs at least 50",
                       path, n);
    }
    /* the filler fraction is the sample's: the option, else the file's
     * metadata, else unfilled — one rule for `dsc`, `batch` and a binding,
     * and the choice is said (the crystallinity's w = 1 - F) */
    double ff = opt->filler_fraction;
    const char *fsrc = "--filler-fraction";
    if (!isfinite(ff)) {
        ff = 0;
        fsrc = "not stated: unfilled assumed (--filler-fraction or metadata "
                           "filler_fraction sets it)";
        if (mf_dataset_meta_string(ds, "filler_fraction")) {
            if ((rc = mf_dataset_meta_number_or(ds, "filler_fraction", 0, &ff, err)) != MF_OK) {
                free(prog);
                return rc;
            }
            if (!(ff >= 0 && ff < 1)) {
                free(prog);
                return mf_fail(err, MF_EINPUT, "%s: metadata filler_fraction = %g; expected a "
                               "mass fraction in [0, 1)", path, ff);
            }
            fsrc = "metadata filler_fraction";
        }
    }
    mf_dsc_result *r = calloc(1, sizeof *r);
    if (!r) {
        free(prog);
        return mf_fail(err, MF_ENOMEM, "out of memory");
    }
    r->n = n;
    r->cooling = cooling;
    r->mass_mg = mass;
    r->rate_K_s = rate / 60.0;
    r->exo_up = exo_up;
    r->filler_fraction = ff;
    r->filler_source = fsrc;
    r->dh100 = opt->dh100;
    r->T = malloc(n * sizeof *r->T);
    r->y = malloc(n * sizeof *r->y);
    r->ys = malloc(n * sizeof *r->ys);
    r->baseline = malloc(n * sizeof *r->baseline);
    double *d = r->dy = malloc(n * sizeof *d), *bg = malloc(n * sizeof *bg);
    struct region *rg = calloc(MF_DSC_MAX_EVENTS * 2, sizeof *rg);
    if (!r->T || !r->y || !r->ys || !r->baseline || !d || !bg || !rg) {
        free(prog);
        free(bg);
        free(rg);
        mf_dsc_result_free(r);
        return mf_fail(err, MF_ENOMEM, "out of memory");
    }
    /* W/g, exothermic positive: mW / mg = W/g */
    for (size_t i = 0; i < n; i++) {
        r->T[i] = T[i];
        r->y[i] = (exo_up ? 1 : -1) * q[i] / mass;
        r->baseline[i] = NAN;
    }
    free(prog);
    if (axis_note[0])
        mf_warn(&r->warnings, MF_SEV_NOTE, "temperature_axis", "%s", axis_note);
    r->noise = mf_noise_sd_diff2(r->y, n);
    if (!(r->noise > 0)) {
        /* a quantised heat flow (steps of q) whose second differences are
         * mostly zero: its noise is at least the rounding's, q/√12 */
        double q = HUGE_VAL;
        for (size_t i = 1; i < n; i++) {
            double d = fabs(r->y[i] - r->y[i - 1]);
            if (d > 0 && d < q)
                q = d;
        }
        r->noise = isfinite(q) ? q / sqrt(12.0) : 0;
    }
    double dTm = (r->T[n - 1] - r->T[0]) / (double)(n - 1);
    size_t hw = (size_t)fmax(3, floor(0.75 / dTm + 0.5));
    /* a dense recording (more than MF_DSC_SMOOTH_ROWS rows each side of the
     * 0.75 K window) is smoothed at every step-th row and interpolated
     * linearly between: the filter's output varies on the window's scale,
     * step rows are a 64th of its half-width, so the interpolation's error
     * is under 1e-3 of the curve's own change across the window */
    size_t step = hw > MF_DSC_SMOOTH_ROWS ? hw / MF_DSC_SMOOTH_ROWS : 1;
    for (size_t i = 0; i < n; i += step) {
        local_quad(r->T, r->y, n, i, hw, &r->ys[i], &d[i]);
        size_t a = i >= step ? i - step : 0;
        for (size_t j = a + 1; j < i; j++) {
            double w = (double)(j - a) / (double)(i - a);
            r->ys[j] = (1 - w) * r->ys[a] + w * r->ys[i];
            d[j] = (1 - w) * d[a] + w * d[i];
        }
    }
    for (size_t i = (n - 1) / step * step + 1; i < n; i++)
        local_quad(r->T, r->y, n, i, hw, &r->ys[i], &d[i]);
    double sd = background(r->T, d, n, hw, step, bg);

    /* Event regions: cores where the derivative is beyond thr·sd of its
     * background; cores closer than 3 °C are one event (the rising and
     * falling lobes of a peak); each is then extended to the first point
     * back within 1 sd, and padded by the smoothing half-width. */
    double thr = opt->threshold;
    size_t nr = 0;
    for (size_t i = 0; i < n && nr < MF_DSC_MAX_EVENTS * 2; i++) {
        if (fabs(d[i] - bg[i]) <= thr * sd)
            continue;
        size_t b = i;
        while (b + 1 < n && fabs(d[b + 1] - bg[b + 1]) > thr * sd)
            b++;
        if (nr && r->T[i] - r->T[rg[nr - 1].b] < 3.0)
            rg[nr - 1].b = b;
        else {
            rg[nr].a = i;
            rg[nr].b = b;
            nr++;
        }
        i = b;
    }
    for (size_t j = 0; j < nr; j++) {
        size_t a = rg[j].a, b = rg[j].b;
        while (a > 0 && fabs(d[a - 1] - bg[a - 1]) > sd)
            a--;
        while (b + 1 < n && fabs(d[b + 1] - bg[b + 1]) > sd)
            b++;
        rg[j].a = a > hw ? a - hw : 0;
        rg[j].b = b + hw < n ? b + hw : n - 1;
    }
    /* extension may make neighbours touch: then they are one region */
    {
        size_t k = 0;
        for (size_t j = 0; j < nr; j++) {
            if (k && rg[j].a <= rg[k - 1].b)
                rg[k - 1].b = rg[j].b > rg[k - 1].b ? rg[j].b : rg[k - 1].b;
            else
                rg[k++] = rg[j];
        }
        nr = k;
    }
    /* Classify: a step changes the level one way; a peak returns. */
    size_t keep = 0;
    for (size_t j = 0; j < nr; j++) {
        double lev = 0, abs_ = 0;
        for (size_t i = rg[j].a + 1; i <= rg[j].b; i++) {
            double dt = r->T[i] - r->T[i - 1];
            lev += (d[i] - bg[i]) * dt;
            abs_ += fabs(d[i] - bg[i]) * dt;
        }
        rg[j].step = fabs(lev) > 0.6 * abs_;
        rg[j].lev = lev;
        rg[j].abs_ = abs_;
        double size = rg[j].step ? fabs(lev) : 0.5 * abs_;
        if (size < thr * r->noise || rg[j].b - rg[j].a < 2 * hw)
            continue; /* noise, a wiggle or drift: not an event */
        rg[keep++] = rg[j];
    }
    nr = keep;
    /* the glass transition: the largest endothermic step (a scan's other
     * steps - a pan settling, a second phase - are smaller, and said) */
    size_t tgj = nr;
    for (size_t j = 0; j < nr; j++)
        if (rg[j].step && r->ys[rg[j].b] < r->ys[rg[j].a] &&
            (tgj == nr || fabs(rg[j].lev) > fabs(rg[tgj].lev)))
            tgj = j;
    for (size_t j = 0; j < nr; j++) {
        double lo = j ? r->T[rg[j - 1].b] : r->T[0];
        double hi = j + 1 < nr ? r->T[rg[j + 1].a] : r->T[n - 1];
        if (rg[j].step && j != tgj) {
            mf_warn(&r->warnings, MF_SEV_NOTE, "dsc_step", "a further step of the heat "
                    "flow at %.1f-%.1f degC (%.3g W/g), %s, is not analysed (a pan's "
                    "contact, a second phase: matfit diagnose)", r->T[rg[j].a],
                    r->T[rg[j].b], rg[j].lev,
                    rg[j].lev > 0 ? "exothermic, so not a glass transition"
                                  : "smaller than the glass transition's");
            continue;
        }
        if (rg[j].step) {
            /* an event straight after (or before) the step leaves no upper
             * (lower) baseline, less than 3 K: the step is read across it,
             * and said */
            int after = hi - r->T[rg[j].b] >= 3 || j + 1 == nr;
            int before = r->T[rg[j].a] - lo >= 3 || j == 0;
            if (after && before)
                analyse_tg(r, &rg[j], lo, hi, opt, err);
            if (!r->tg.found && after && before)
                tg_tightened(r, &rg[j], d, bg, sd, hw, lo, hi, opt, err);
            if (!r->tg.found && !after)
                tg_across(r, rg[j].a, rg[j + 1].b, lo,
                          j + 2 < nr ? r->T[rg[j + 2].a] : r->T[n - 1], opt, err);
            if (!r->tg.found && !before)
                tg_across(r, rg[j - 1].a, rg[j].b, j >= 2 ? r->T[rg[j - 2].b] : r->T[0], hi,
                          opt, err);
            continue;
        }
        /* a region holding an exotherm and an endotherm side by side is
         * split where the signal crosses the chord between its ends */
        size_t a = rg[j].a, b = rg[j].b;
        double ya = r->ys[a], yb = r->ys[b];
        double hmax = 0, hmin = 0;
        size_t imax = a, imin = a;
        for (size_t i = a; i <= b; i++) {
            double c = r->ys[i] - (ya + (yb - ya) * (r->T[i] - r->T[a]) /
                                            (r->T[b] - r->T[a]));
            if (c > hmax) {
                hmax = c;
                imax = i;
            }
            if (c < hmin) {
                hmin = c;
                imin = i;
            }
        }
        if (hmax > thr * r->noise && -hmin > thr * r->noise &&
            fmin(hmax, -hmin) > 0.1 * fmax(hmax, -hmin)) {
            size_t lo_i = imax < imin ? imax : imin, hi_i = imax < imin ? imin : imax;
            size_t cut = lo_i;
            double best = HUGE_VAL;
            for (size_t i = lo_i; i <= hi_i; i++) {
                double c = fabs(r->ys[i] - (ya + (yb - ya) * (r->T[i] - r->T[a]) /
                                                     (r->T[b] - r->T[a])));
                if (c < best) {
                    best = c;
                    cut = i;
                }
            }
            if (analyse_peaks(r, a, cut, lo, r->T[cut], thr) != MF_OK ||
                analyse_peaks(r, cut, b, r->T[cut], hi, thr) != MF_OK)
                goto nomem;
        } else if (analyse_peaks(r, a, b, lo, hi, thr) != MF_OK) {
            goto nomem;
        }
    }
    /* a glass step overlapped by an event (an aged glass's overshoot, a
     * crystallisation as soon as the glass is mobile): no step region of
     * its own, but a region whose level falls by a quarter of its total
     * change or more, beyond the threshold.  Its step model is fitted over
     * the region and said to hold an event (the lack-of-fit test there
     * says how well); a melting peak's change of heat capacity is a few
     * per cent of its total, far below */
    for (size_t j = 0; j < nr && !r->tg.found && !cooling; j++) {
        if (rg[j].step || !(rg[j].lev < 0) || -rg[j].lev < 0.25 * rg[j].abs_ ||
            -rg[j].lev < thr * r->noise)
            continue;
        double lo = j ? r->T[rg[j - 1].b] : r->T[0];
        double hi = j + 1 < nr ? r->T[rg[j + 1].a] : r->T[n - 1];
        tg_across(r, rg[j].a, rg[j].b, lo, hi, opt, err);
    }
    /* an endothermic step found but not analysed: "no glass transition"
     * would be a confident wrong answer; it is said, with where */
    if (!r->tg.found && tgj < nr)
        mf_warn(&r->warnings, MF_SEV_WARNING, "tg_dsc",
                "an endothermic step of the heat flow at %.1f-%.1f degC (%.3g W/g) could not "
                "be analysed as a glass transition (no baseline of five points either side, "
                "or the step model did not converge): --tg-before/--tg-after set the baselines",
                r->T[rg[tgj].a], r->T[rg[tgj].b], rg[tgj].lev);
    /* crystallinity: melting above Tg against cold crystallisation; on
     * cooling, the crystallisation from the melt itself (its exotherms:
     * Xc = ΔHc/(w·ΔH°), ISO 11357-3 §9), where nothing melts */
    for (size_t k = 0; k < r->nevents; k++) {
        const mf_dsc_event *e = &r->events[k];
        if (e->exo)
            r->dhcc += e->enthalpy;
        else if (!r->tg.found || e->peak > r->tg.midpoint)
            r->dhm += e->enthalpy;
    }
    double w = 1.0 - r->filler_fraction;
    double crystal = cooling ? r->dhcc - r->dhm : r->dhm - r->dhcc;
    r->xc = (w > 0 && opt->dh100 > 0) ? crystal / (w * opt->dh100) : NAN;
    /* Xc = (ΔHm − ΔHcc)/(w·ΔH°) is a fraction; outside [0, 1] the sample
     * is not what ΔH° and w describe.  ΔH° defaults to PLA's 93 J/g. */
    /* the sample's name, as the file gives it: its material, else its
     * sample or title line */
    const char *mat = mf_dataset_meta_string(ds, "material");
    if (!mat)
        mat = mf_dataset_meta_string(ds, "sample");
    if (!mat)
        mat = mf_dataset_meta_string(ds, "title");
    int pla = mat && (strstr(mat, "PLA") || strstr(mat, "pla"));
    if (r->nevents && isfinite(r->xc) && (r->xc < 0 || r->xc > 1)) {
        r->xc_invalid = 1;
        mf_warn(&r->warnings, MF_SEV_WARNING, "crystallinity", "crystallinity %.3g is outside [0, 1]: dH100 = %g J/g%s or the filler "
                "fraction %g does not describe this sample (--dh100, --filler-fraction set "
                "them); not written to a parameter file",
             r->xc, opt->dh100, opt->dh100_set ? "" : " (PLA's, the default)",
             r->filler_fraction);
    }
    if (r->nevents && !opt->dh100_set && mat && !pla)
        mf_warn(&r->warnings, MF_SEV_WARNING, "crystallinity",
                "dH100 defaulted to PLA's 93 J/g for a sample named '%s', not a PLA: the "
                "crystallinity assumes a PLA (--dh100 sets the sample's own)", mat);
    /* each event's enthalpy per gram against what any material (and
     * the sample's class) can give (matfit/plausible.h): 52,527 J/g is a
     * heat flow read in the wrong unit, not a melting */
    int cls = mf_class_of_files(&ds, 1, NAN, NULL, 0);
    for (size_t k = 0; k < r->nevents; k++) {
        const mf_dsc_event *e = &r->events[k];
        char what[96];
        snprintf(what, sizeof what, "the %s peaking at %.1f degC: ",
                 e->exo ? "exotherm" : "endotherm", e->peak);
        size_t before = r->warnings.n;
        if (mf_plausible_judge("enthalpy", cls, e->enthalpy, what, &ds, 1, "", &r->warnings) ==
                MF_IMPOSSIBLE && !r->impossible[0] && r->warnings.n > before)
            snprintf(r->impossible, sizeof r->impossible, "%s",
                     r->warnings.w[r->warnings.n - 1].message);
    }
    if (r->tg.found)
        fit_cp(r, rg, nr);
    free(bg);
    free(rg);
    *out = r;
    return MF_OK;
nomem:
    free(bg);
    free(rg);
    mf_dsc_result_free(r);
    return mf_fail(err, MF_ENOMEM, "out of memory");
}

/* Every failure names the file (and its line where the message has one);
 * GSL's handler is off inside (matfit/guard.h). */
int mf_dsc_fit(mf_dataset *ds, const mf_dsc_options *opt, mf_dsc_result **out,
               mf_error *err)
{
    *out = NULL; /* on any failure too */
    MF_GUARD_BEGIN;
    int rc = dsc_fit(ds, opt, out, err);
    MF_GUARD_END;
    if (rc != MF_OK)
        mf_error_at(err, mf_dataset_path(ds));
    return rc;
}
