/* The registry of a DSC scan (include/matfit/diagnose.h): the fit's own
 * model of the glass transition as the base - two straight baselines
 * joined by a logistic step (ISO 11357-2, fit/dsc.c's "step" form) over
 * the fit's window, with the step's shape free (logistic to an erf's
 * lighter tails) - and what a real scan adds there.  The independent
 * variable is the sample temperature (°C), the recorded quantity the heat
 * flow in W/g, exothermic up (fit/dsc.c normalises either convention).
 * Positions are offsets from the step's centre x0, so that one registry
 * serves every material's Tg; each instance copies the registry and sets
 * the bounds, signs and starts its scan calls for. */
#include "matfit/diagnose.h"
#include "internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "matfit/dsc.h"
#include "matfit/forms.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

enum { D_LAG, D_CURVE, D_RELAX, D_STEP2, D_CC, D_CONTACT, D_COUNT };

static const mf_mechanism registry[D_COUNT] = {
    {"thermal_lag",
     "the sample's temperature trails the sensor's through the pan and its "
     "contact (two stages in series), so the step is smeared towards higher temperature on heating "
     "(lower on cooling) with a tail: an onset that moves with the rate",
     "repeat the scan at half and twice the rate and give the scans to "
     "matfit diagnose --across-rates: a lag's midpoint moves by the rate "
     "times tau, the glass's own by a few kelvin per decade of rate",
     2, {"tau_lag", "pan_share"}, {"s", "1"}, {1e-3, 0}, {120, 0.5}, {1e-3, 0.2},
     {{3, 0.2}, {10, 0.2}, {30, 0.2}}, 3, 1,
     0, {0}, 1, 5,
     "scan more slowly, or use a thinner specimen pressed flat in the pan"},
    {"curved_baseline",
     "the instrument's baseline is curved over the window (a drifting purge, "
     "the cell's asymmetry), so straight baselines before and after the step "
     "leave a bow",
     "run the empty pans over the same programme and subtract the baseline",
     2, {"curvature", "cubic"}, {"W/(g*K^2)", "W/(g*K^3)"}, {-1, -1}, {1, 1}, {0, 0},
     {{1e-6, 0}, {-1e-6, 0}}, 2, 0,
     0, {0}, 1, 1e-6,
     "subtract an empty-pan run, or widen the baseline ranges (--tg-before, "
     "--tg-after)"},
    {"enthalpy_relaxation",
     "an aged glass recovers the enthalpy it lost below Tg as an endothermic "
     "overshoot at the end of the step, pulling the upper baseline's start "
     "below the step model",
     "erase the thermal history (heat past Tg, cool at a known rate) and scan "
     "again: the overshoot goes, the step stays",
     3, {"H_relax", "T_relax_offset", "w_relax"}, {"J/g", "K", "K"},
     {0, 0, 0.3}, {20, 30, 6}, {0, 3, 2}, {{0.5, 2, 1.5}, {0.5, 5, 3}, {1, 1, 1}}, 3, 1,
     0, {0, 3, 2}, 1, 1,
     "use a second heating after a controlled cooling, where an overshoot is "
     "small"},
    {"second_glass_step",
     "a second glass transition near the first (a second phase, a plasticised "
     "or a filler-bound fraction), one step model spread over two",
     "run a blend-free reference, or scan more slowly to separate the steps",
     3, {"delta2", "T2_offset", "w2"}, {"W/g", "K", "K"},
     {-1, -60, 0.5}, {0, 60, 30}, {0, 15, 2}, {{0, 15, 2}, {0, -15, 2}, {0, 25, 3}}, 3, 1,
     0, {0, 15, 2}, 1, 0.02,
     "scan more slowly, or over a wider range, so that both steps have their "
     "own baselines"},
    {"cold_crystallisation",
     "the glass crystallises as soon as it is mobile, an exotherm overlapping "
     "the end of the step that the step model takes for its upper baseline",
     "anneal a specimen above Tg to complete the crystallisation and scan "
     "again: the exotherm goes, the step remains (smaller)",
     3, {"H_cc", "T_cc_offset", "w_cc"}, {"J/g", "K", "K"},
     {0, 0, 0.5}, {100, 60, 20}, {0, 10, 3}, {{1, 8, 3}, {1, 15, 5}, {1, 25, 6}}, 3, 1,
     0, {0, 12, 3}, 1, 2,
     "scan faster through Tg, where crystallisation has no time to start"},
    {"pan_contact",
     "the pan's contact with the sensor changes during the scan (the pan "
     "settling, the lid flattening): a sudden step in the baseline",
     "crimp the pan again, or press the specimen flat, and repeat the scan",
     2, {"jump", "T_contact_offset"}, {"W/g", "K"}, {-1, -60}, {1, 60}, {0, 0},
     {{0, -10}, {0, 10}, {0, 20}}, 3, 1,
     0, {0, INFINITY}, 1, 1e-3,
     "let the cell equilibrate before the scan and check the pan sits flat"},
};

struct mf_diag_dsc {
    mf_dsc_result *r;
    mf_mechanism reg[D_COUNT];  /* this scan's: bounds, signs, starts */
    size_t n;
    double *T, *y;              /* the window's copies */
    double rate;                /* K/s */
    double sharp;               /* K: a contact step's width (the sampling) */
    int cooling;                /* time runs from high to low T */
};

static double gauss(double T, double c, double w)
{
    return exp(-0.5 * (T - c) * (T - c) / (w * w));
}

/* The scan's heat flow for the base and the mechanisms of mask; the lag
 * last, on the whole signal in time order.
 * Inputs:  p the base (fit/dsc.c's "step" p[0..5], its shape p[6]), then
 *          the extras of mask in registry order
 * Outputs: out [n], W/g
 * Returns: 0, or -1 when p cannot be simulated (a width or lag <= 0) */
static int simulate(void *ctx, unsigned mask, const double *p, double *out)
{
    const struct mf_diag_dsc *d = ctx;
    double x0 = p[3], w = p[4], k3 = p[6];
    if (!(w > 0) || !(k3 >= 0))
        return -1;
    double tau = 0, tau2 = 0, curv = 0, cub = 0, x[3][3] = {{0}};
    size_t q = 7;
    if (mask & (1u << D_LAG)) {
        /* the total lag and the second stage's share of it */
        tau = p[q] * (1 - p[q + 1]);
        tau2 = p[q] * p[q + 1];
        q += 2;
    }
    if (mask & (1u << D_CURVE)) {
        curv = p[q++];
        cub = p[q++];
    }
    int peaks[3] = {D_RELAX, D_STEP2, D_CC};
    for (int k = 0; k < 3; k++)
        if (mask & (1u << peaks[k]))
            for (int j = 0; j < 3; j++)
                x[k][j] = p[q++];
    double jump = 0, Tc = 0;
    if (mask & (1u << D_CONTACT)) {
        jump = p[q++];
        Tc = x0 + p[q++];
    }
    /* a Gaussian of enthalpy H (J/g) over T: its height in W/g */
    double arelax = x[0][2] > 0 ? x[0][0] * d->rate / (sqrt(2 * M_PI) * x[0][2]) : 0;
    double acc = x[2][2] > 0 ? x[2][0] * d->rate / (sqrt(2 * M_PI) * x[2][2]) : 0;
    for (size_t i = 0; i < d->n; i++) {
        double T = d->T[i], dx = T - x0, z = dx / w;
        /* the step's shape: logistic at k3 = 0, an erf's lighter tails near
         * k3 = 0.044 (1/(1+exp(-1.5976 u - 0.0706 u^3)) approximates Phi(u)) */
        double sg = 1 / (1 + exp(-(z + k3 * z * z * z)));
        double v = (p[0] + p[1] * dx) * (1 - sg) + (p[0] + p[2] + p[5] * dx) * sg +
                   (curv + cub * dx) * dx * dx;
        if (mask & (1u << D_RELAX))
            v -= arelax * gauss(T, x0 + x[0][1], x[0][2]); /* endothermic */
        if (mask & (1u << D_STEP2))
            v += x[1][0] / (1 + exp(-(T - x0 - x[1][1]) / x[1][2]));
        if (mask & (1u << D_CC))
            v += acc * gauss(T, x0 + x[2][1], x[2][2]); /* exothermic */
        if (mask & (1u << D_CONTACT))
            v += jump / (1 + exp(-(T - Tc) / d->sharp));
        out[i] = v;
    }
    if (mask & (1u << D_LAG)) {
        if (!(tau > 0) || !(tau2 >= 0))
            return -1;
        /* the sample's signal through the pan's and the contact's lags in
         * series (two first-order stages, time order: dt = dT / rate) */
        size_t n = d->n;
        double s1 = out[d->cooling ? n - 1 : 0], s2 = s1, prev = s1, prev1 = s1;
        for (size_t k = 1; k < n; k++) {
            size_t i = d->cooling ? n - 1 - k : k, j = d->cooling ? i + 1 : i - 1;
            double h = fabs(d->T[i] - d->T[j]) / d->rate;
            double in = out[i];
            if (h > 0) {
                s1 = mf_diag_lag_step(s1, prev, in, tau, h);
                s2 = tau2 > 0 ? mf_diag_lag_step(s2, prev1, s1, tau2, h) : s1;
            }
            prev = in;
            prev1 = s1;
            out[i] = s2;
        }
    }
    for (size_t i = 0; i < d->n; i++)
        if (!isfinite(out[i]))
            return -1;
    return 0;
}

/* plausible for a DSC: a sample-sensor lag of a crimped pan is seconds, not
 * minutes; an overshoot of a few J/g, past the step's midpoint; a
 * crystallisation at most the fully crystalline polymer's enthalpy,
 * beginning (two of its widths before its peak) once the glass is mobile
 * (past the step's midpoint by the step's width); a heat-
 * capacity step of a polymer, and a second one resolved from the first
 * (centres two widths apart: closer, the two are one step's shape) */
static int plausible(void *ctx, unsigned mask, const double *p, char *why, size_t cap)
{
    const struct mf_diag_dsc *d = ctx;
    double dcp = fabs(p[2]) / d->rate, w = p[4];
    if (dcp > 2) {
        snprintf(why, cap, "its heat-capacity step %.3g J/(g*K) is more than a polymer's "
                 "glass transition gives (at most about 1)", dcp);
        return 0;
    }
    size_t q = 7;
    if (mask & (1u << D_LAG)) {
        if (p[q] > 60) {
            snprintf(why, cap, "its lag of %.3g s is more than a pan's contact gives "
                     "(seconds)", p[q]);
            return 0;
        }
        q += 2;
    }
    q += (mask & (1u << D_CURVE)) ? 2 : 0;
    if (mask & (1u << D_RELAX)) {
        if (p[q] > 10) {
            snprintf(why, cap, "its overshoot of %.3g J/g is more than an aged glass "
                     "recovers (a few J/g)", p[q]);
            return 0;
        }
        if (p[q + 1] < w) {
            snprintf(why, cap, "its overshoot peaks %.2g K past the step's midpoint, "
                     "inside the step (width %.2g K): an aged glass's comes at its end",
                     p[q + 1], w);
            return 0;
        }
        q += 3;
    }
    if (mask & (1u << D_STEP2)) {
        if (fabs(p[q + 1]) < 2 * (w + p[q + 2])) {
            snprintf(why, cap, "its second step lies %.2g K from the first, within two "
                     "of their widths (%.2g, %.2g K): one step's shape, not two",
                     p[q + 1], w, p[q + 2]);
            return 0;
        }
        q += 3;
    }
    if (mask & (1u << D_CC)) {
        if (p[q] > d->r->dh100) {
            snprintf(why, cap, "its crystallisation of %.3g J/g exceeds the fully "
                     "crystalline polymer's %.3g J/g", p[q], d->r->dh100);
            return 0;
        }
        if (p[q + 1] - 2 * p[q + 2] < w) {
            snprintf(why, cap, "its crystallisation begins %.2g K past the step's "
                     "midpoint, before the glass is mobile (the step's width %.2g K)",
                     p[q + 1] - 2 * p[q + 2], w);
            return 0;
        }
    }
    return 1;
}

/* the line through rows [a, b) of the prefix sums P (1, t, t², e, t·e),
 * evaluated at t0; 0 when the rows are too few */
static int side_line(const double (*P)[5], size_t a, size_t b, double t0, double *at)
{
    double S[5];
    for (int k = 0; k < 5; k++)
        S[k] = P[b][k] - P[a][k];
    double det = S[0] * S[2] - S[1] * S[1];
    if (b < a + 3 || !(fabs(det) > 0))
        return 0;
    double slope = (S[0] * S[4] - S[1] * S[3]) / det;
    *at = (S[3] - slope * S[1]) / S[0] + slope * t0;
    return 1;
}

/* a start for the contact step: where the residuals of the fit's step
 * model jump most between a line through the rows just before and one
 * through the rows just after (about 3 K each side, by prefix sums): a
 * contact's step is sharp, the other mechanisms' residuals smooth on that
 * scale */
static double contact_start(const struct mf_diag_dsc *d, const double *sp, double *jump)
{
    const mf_form *f = mf_form_find("step");
    size_t n = d->n, best = n / 2;
    double span = d->T[n - 1] - d->T[0];
    size_t m = (size_t)fmax(5, 3.0 / span * (double)n);
    double (*P)[5] = malloc((n + 1) * sizeof *P);
    if (!P)
        return 0;
    memset(P[0], 0, sizeof P[0]);
    for (size_t i = 0; i < n; i++) {
        double t = d->T[i] - sp[3], e = d->y[i] - f->eval(sp, d->T[i]);
        double v[5] = {1, t, t * t, e, t * e};
        for (int k = 0; k < 5; k++)
            P[i + 1][k] = P[i][k] + v[k];
    }
    double bestj = -1;
    *jump = 0;
    for (size_t k = m; k + m <= n; k++) {
        double t0 = d->T[k] - sp[3], L, R;
        if (fabs(t0) < 3 * sp[4])
            continue; /* the step's own shape and what overlaps it */
        if (!side_line((const double (*)[5])P, k - m, k, t0, &L) ||
            !side_line((const double (*)[5])P, k, k + m, t0, &R))
            continue;
        if (fabs(R - L) > bestj) {
            bestj = fabs(R - L);
            *jump = R - L;
            best = k;
        }
    }
    free(P);
    return d->T[best] - sp[3];
}

int mf_diag_dsc_alloc(mf_dataset *ds, mf_diag_dsc **out, mf_diag_model *model, mf_error *err)
{
    *out = NULL; /* on any failure too */
    mf_diag_dsc *d = calloc(1, sizeof *d);
    if (!d)
        return mf_fail(err, MF_ENOMEM, "out of memory");
    int rc = mf_dsc_fit(ds, NULL, &d->r, err);
    if (rc != MF_OK) {
        free(d);
        return rc;
    }
    const mf_dsc_result *r = d->r;
    const mf_dsc_tg *tg = &r->tg;
    if (!tg->found) {
        mf_diag_dsc_free(d);
        return mf_fail(err, MF_EINPUT, "%s: no glass transition found; a DSC scan's "
                       "diagnosis is of the step model at Tg (ISO 11357-2)",
                       mf_dataset_path(ds));
    }
    /* the fit's window, before the lower baseline to after the upper, and
     * at least 10 K either side of the step (ISO 11357-2's baselines), so
     * that an event the fit kept out of its baselines is in view */
    double wlo = fmin(tg->before_range[0], tg->before_range[1] - 10);
    double whi = fmax(tg->after_range[1], tg->after_range[0] + 10);
    size_t a = 0, b = r->n;
    while (a < r->n && r->T[a] < wlo)
        a++;
    while (b > a && r->T[b - 1] > whi)
        b--;
    d->n = b - a;
    if (d->n < 30) {
        mf_diag_dsc_free(d);
        return mf_fail(err, MF_EINPUT, "%s: %zu points around the glass transition; "
                       "a diagnosis needs at least 30", mf_dataset_path(ds), d->n);
    }
    d->T = malloc(d->n * sizeof *d->T);
    d->y = malloc(d->n * sizeof *d->y);
    if (!d->T || !d->y) {
        mf_diag_dsc_free(d);
        return mf_fail(err, MF_ENOMEM, "out of memory");
    }
    memcpy(d->T, r->T + a, d->n * sizeof *d->T);
    memcpy(d->y, r->y + a, d->n * sizeof *d->y);
    d->rate = fabs(r->rate_K_s);
    d->cooling = r->cooling;
    double span = d->T[d->n - 1] - d->T[0];
    /* a contact's step settles over the cell's response, a few tenths of
     * a kelvin at the usual rates (never under two samples) */
    d->sharp = fmax(2 * span / (double)d->n, 0.3);
    /* this scan's registry: offsets within the window, a second step and
     * a lag's sign with the first step's */
    memcpy(d->reg, registry, sizeof registry);
    const double *sp = tg->step_par;
    double lo = d->T[0] - sp[3], hi = d->T[d->n - 1] - sp[3];
    double big = 4 * fabs(sp[2]) + 10 * r->noise + 1e-9;
    mf_mechanism *s2 = &d->reg[D_STEP2], *ct = &d->reg[D_CONTACT];
    s2->lo[0] = sp[2] < 0 ? -big : 0;
    s2->hi[0] = sp[2] < 0 ? 0 : big;
    s2->sign = sp[2] < 0 ? -1 : 1;
    s2->lo[1] = lo;
    s2->hi[1] = hi;
    s2->hi[2] = 0.5 * span;
    /* a second step's starts: just past and before the first (a blend's
     * steps overlap), and well past it */
    /* (the fit's one step may already span both: then each start splits
     * it, the second at its upper or lower half) */
    static const double at[3][3] = {{0.5, 1.5, 0.5}, {0.5, -1.5, 0.5}, {0.3, 4, 1}};
    for (int k = 0; k < 3; k++) {
        s2->starts[k][0] = at[k][0] * sp[2];
        s2->starts[k][1] = fmin(fmax(at[k][1] * sp[4], lo + 2), hi - 2);
        s2->starts[k][2] = fmin(fmax(at[k][2] * sp[4], 0.5), 0.5 * span);
    }
    s2->probe[1] = fmin(15, 0.7 * hi);
    /* the limits probe a contact in the lower baseline's middle, a
     * crystallisation where the window has room for it (offsets, not the
     * pipeline's absolute middle of the range) */
    ct->probe[1] = 0.5 * lo;
    d->reg[D_CC].probe[1] = fmin(12, 0.7 * hi);
    ct->lo[0] = -big;
    ct->hi[0] = big;
    ct->lo[1] = lo;
    ct->hi[1] = hi;
    double j0 = 0, c0 = contact_start(d, sp, &j0);
    for (int k = 0; k < 3; k++)
        ct->starts[k][0] = fmin(fmax(j0, -big), big);
    ct->starts[0][1] = c0;
    ct->starts[1][1] = fmax(c0 - 2 * d->sharp, lo);
    ct->starts[2][1] = fmin(c0 + 2 * d->sharp, hi);
    /* a lag's starts: a fraction of the step's width in time, and more */
    for (int k = 0; k < 3; k++)
        d->reg[D_LAG].starts[k][0] = fmin((0.5 + 1.5 * k) * sp[4] / d->rate, 100);
    d->reg[D_RELAX].hi[1] = fmin(30, hi);
    d->reg[D_CC].hi[1] = hi;
    d->reg[D_CC].hi[2] = fmin(10, 0.25 * span); /* a peak, not a bow */
    d->reg[D_CURVE].lo[0] = -big / (span * span) * 4;
    d->reg[D_CURVE].hi[0] = big / (span * span) * 4;
    d->reg[D_CURVE].lo[1] = -big / (span * span * span) * 8;
    d->reg[D_CURVE].hi[1] = big / (span * span * span) * 8;
    memset(model, 0, sizeof *model);
    model->n = d->n;
    model->t = d->T;
    model->y = d->y;
    model->unit = "W/g";
    model->t_unit = "degC";
    model->nbase = 7;
    static const char *const names[6] = {"value", "slope", "delta", "x0", "width", "slope2"};
    static const char *const units[6] = {"W/g", "W/(g*K)", "W/g", "degC", "K", "W/(g*K)"};
    for (int k = 0; k < 6; k++)
        model->base[k] = mf_lsq_par(names[k], units[k], sp[k]);
    model->base[3] = mf_lsq_par_bounded("x0", "degC", sp[3], d->T[0], d->T[d->n - 1]);
    model->base[4] = mf_lsq_par_bounded("width", "K", sp[4], 0.02, 0.5 * span);
    /* the step's own shape, so that a transition's breadth is not taken for
     * a mechanism: ISO 11357-2 does not fix it */
    model->base[6] = mf_lsq_par_bounded("shape", "1", 0.02, 0, 0.2);
    model->nmech = D_COUNT;
    model->mech = d->reg;
    model->simulate = simulate;
    model->plausible = plausible;
    model->ctx = d;
    *out = d;
    return MF_OK;
}

void mf_diag_dsc_free(mf_diag_dsc *d)
{
    if (!d)
        return;
    mf_dsc_result_free(d->r);
    free(d->T);
    free(d->y);
    free(d);
}

const mf_mechanism *mf_dsc_registry(size_t *n)
{
    *n = D_COUNT;
    return registry;
}
