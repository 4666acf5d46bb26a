/* Control charts across lots (include/matfit/spc.h): the between-lot
 * scatter by successive differences, phase-I limits, Nelson's rules, a
 * step or trend located by BIC, and the chart's own false-alarm rate by
 * simulation. */
#include "matfit/spc.h"

#include <stdio.h>
#include <gsl/gsl_cdf.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Phase I: at most this many rounds of setting aside lots beyond 3 sigma
 * (each round re-estimates; ISO 7870-2 repeats "until no point is out"). */
#define SPC_PHASE1_ROUNDS 5
/* A successive difference this many of its own sigmas wide spans a step
 * or an outlier, not the process's scatter: left out of tau's estimate. */
#define SPC_DIFF_OUT 3.5
/* The nodes of tau's predictive mean (tau2_pred). */
#define SPC_PRED_NODES 16
/* The simulations behind false_alarm (a rate near 0.2 known to +-0.013). */
#define SPC_SIMS 1000

static const char *const rule_text[8] = {
    "one point beyond 3 sigma",
    "nine in a row on one side of the centre",
    "six in a row steadily increasing or decreasing",
    "fourteen in a row alternating up and down",
    "two of three beyond 2 sigma on one side",
    "four of five beyond 1 sigma on one side",
    "fifteen in a row within 1 sigma",
    "eight in a row beyond 1 sigma on either side"};

const char *mf_spc_rule_text(int k)
{
    return k >= 1 && k <= 8 ? rule_text[k - 1] : NULL;
}

int mf_spc_rules_parse(const char *s, unsigned *mask, mf_error *err)
{
    if (strcmp(s, "all") == 0) {
        *mask = MF_SPC_RULES_ALL;
        return MF_OK;
    }
    if (strcmp(s, "we") == 0) { /* Western Electric's four zone rules */
        *mask = MF_SPC_RULE1 | MF_SPC_RULE2 | MF_SPC_RULE5 | MF_SPC_RULE6;
        return MF_OK;
    }
    unsigned m = 0;
    const char *p = s;
    while (*p) {
        if (*p < '1' || *p > '8' || (p[1] && p[1] != ','))
            return mf_fail(err, MF_EINVAL, "rules '%s': expected 'all', 'we' or numbers "
                                           "1 to 8 separated by commas (\"1,2,5,6\")", s);
        m |= 1u << (*p - '1');
        p += p[1] ? 2 : 1;
    }
    if (!m)
        return mf_fail(err, MF_EINVAL, "rules '%s': no rule given", s);
    *mask = m;
    return MF_OK;
}

mf_spc *mf_spc_alloc(size_t n)
{
    mf_spc *s = calloc(1, sizeof *s);
    if (!s)
        return NULL;
    s->n = n;
    size_t m = n ? n : 1;
    s->z = malloc(m * sizeof *s->z);
    s->lcl = malloc(m * sizeof *s->lcl);
    s->ucl = malloc(m * sizeof *s->ucl);
    s->fired = calloc(m, sizeof *s->fired);
    s->used = calloc(m, sizeof *s->used);
    if (!s->z || !s->lcl || !s->ucl || !s->fired || !s->used) {
        mf_spc_free(s);
        return NULL;
    }
    return s;
}

void mf_spc_free(mf_spc *s)
{
    if (!s)
        return;
    free(s->z);
    free(s->lcl);
    free(s->ucl);
    free(s->fired);
    free(s->used);
    free(s);
}

/* A z this close to another (or to the centre) is a tie, not a side or
 * a rise: lots of identical values differ by rounding alone. */
#define SPC_TIE 1e-9

/* The lot's own variance: s_i^2, 0 where it has none. */
static double own(const double *se, size_t i)
{
    return se && isfinite(se[i]) ? se[i] * se[i] : 0;
}

unsigned mf_spc_rules_at(const double *z, size_t n, size_t i, unsigned rules)
{
    unsigned f = 0;
    if (i >= n || !isfinite(z[i]))
        return 0;
    /* the run of r points ending at i, all finite */
    size_t back = 0;
    while (back < i && isfinite(z[i - back - 1]))
        back++;
    size_t run = back + 1;
    if ((rules & MF_SPC_RULE1) && fabs(z[i]) > 3)
        f |= MF_SPC_RULE1;
    if ((rules & MF_SPC_RULE2) && run >= 9) {
        int up = 1, dn = 1;
        for (size_t k = i - 8; k <= i; k++)
            up &= z[k] > SPC_TIE, dn &= z[k] < -SPC_TIE;
        if (up || dn)
            f |= MF_SPC_RULE2;
    }
    if ((rules & MF_SPC_RULE3) && run >= 6) {
        int up = 1, dn = 1;
        for (size_t k = i - 4; k <= i; k++)
            up &= z[k] > z[k - 1] + SPC_TIE, dn &= z[k] < z[k - 1] - SPC_TIE;
        if (up || dn)
            f |= MF_SPC_RULE3;
    }
    if ((rules & MF_SPC_RULE4) && run >= 14) {
        int alt = 1;
        for (size_t k = i - 11; k <= i; k++)
            alt &= (z[k] - z[k - 1]) * (z[k - 1] - z[k - 2]) < -SPC_TIE * SPC_TIE;
        if (alt)
            f |= MF_SPC_RULE4;
    }
    /* the zone rules: a window ending at i in which i itself is beyond */
    for (int side = -1; side <= 1; side += 2) {
        if ((rules & MF_SPC_RULE5) && run >= 3 && side * z[i] > 2) {
            int c = 0;
            for (size_t k = i - 2; k <= i; k++)
                c += side * z[k] > 2;
            if (c >= 2)
                f |= MF_SPC_RULE5;
        }
        if ((rules & MF_SPC_RULE6) && run >= 5 && side * z[i] > 1) {
            int c = 0;
            for (size_t k = i - 4; k <= i; k++)
                c += side * z[k] > 1;
            if (c >= 4)
                f |= MF_SPC_RULE6;
        }
    }
    if ((rules & MF_SPC_RULE7) && run >= 15) {
        int in = 1;
        for (size_t k = i - 14; k <= i; k++)
            in &= fabs(z[k]) < 1;
        if (in)
            f |= MF_SPC_RULE7;
    }
    if ((rules & MF_SPC_RULE8) && run >= 8) {
        int out = 1, hi = 0, lo = 0;
        for (size_t k = i - 7; k <= i; k++) {
            out &= fabs(z[k]) > 1;
            hi |= z[k] > 1;
            lo |= z[k] < -1;
        }
        if (out && hi && lo)
            f |= MF_SPC_RULE8;
    }
    return f;
}

/* The successive differences of the used lots (in order): d[k] and
 * their own variance v[k] = s_a^2 + s_b^2; returns how many. */
static size_t differences(const double *x, const double *se, const int *used, size_t n,
                          double *d, double *v)
{
    size_t m = 0, a = n;
    for (size_t i = 0; i < n; i++) {
        if (!used[i])
            continue;
        if (a < n) {
            d[m] = x[i] - x[a];
            v[m] = own(se, i) + own(se, a);
            m++;
        }
        a = i;
    }
    return m;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* What the smallest keep of q chi^2_1 draws average: E[X | X < c] with
 * c chi^2_1's keep/q quantile, which is P(chi^2_3 < c) / (keep/q) (x
 * times chi^2_1's density is chi^2_3's). */
static double trim_target(size_t keep, size_t q)
{
    if (keep >= q)
        return 1;
    double p = (double)keep / (double)q;
    return gsl_cdf_chisq_P(gsl_cdf_chisq_Pinv(p, 1), 3) / p;
}

/* Inputs:  d[m], v[m] the differences and their own variances; w[m]
 *          scratch.
 * Returns: the robust start of tau^2 >= 0: the root in t of the mean of
 *          the smallest 90 % of r = d^2 / (2t + v) equal to what chi^2_1's
 *          smallest 90 % average (an outlier's two differences, a step's
 *          one, fall in the top 10 % of a series of 20), by bisection; NAN
 *          for no difference. */
static double tau2_robust(const double *d, const double *v, size_t m, double *w)
{
    if (!m)
        return NAN;
    double lo = 0, hi = 0, target = trim_target(m - m / 10, m);
    for (size_t j = 0; j < m; j++)
        hi = fmax(hi, d[j] * d[j]);
    for (int it = 0; it <= 52; it++) {
        double t = it == 0 ? 0 : 0.5 * (lo + hi);
        for (size_t j = 0; j < m; j++) {
            double den = 2 * t + v[j];
            w[j] = den > 0 ? d[j] * d[j] / den : (d[j] != 0 ? HUGE_VAL : 0);
        }
        qsort(w, m, sizeof *w, cmp_double);
        size_t keep = m - m / 10;
        double sum = 0;
        for (size_t j = 0; j < keep; j++)
            sum += w[j];
        double f = sum / (double)keep - target;
        if (it == 0) {
            if (f <= 0)
                return 0; /* the lots' own errors explain the differences */
            continue;
        }
        if (f > 0)
            lo = t;
        else
            hi = t;
    }
    return 0.5 * (lo + hi);
}

static double tau2_at(double q, const double *d, const double *v, size_t m);

/* tau^2 of the used lots: the robust start, then the refined estimate
 * (NAN when fewer than two lots are used; scratch holds 3n doubles). */
static double tau2_mssd(const double *x, const double *se, const int *used, size_t n,
                        double *scratch)
{
    double *d = scratch, *v = scratch + n, *w = scratch + 2 * n;
    size_t m = differences(x, se, used, n, d, v);
    double t = tau2_robust(d, v, m, w);
    if (!isfinite(t))
        return t;
    /* refined: the mean square successive difference, sum d^2 / (2 tau^2
     * + v) = k, over the k differences within SPC_DIFF_OUT of their own
     * sigma at the start (d and v compacted to them in place) */
    size_t k = 0;
    for (size_t j = 0; j < m; j++)
        if (d[j] * d[j] <= SPC_DIFF_OUT * SPC_DIFF_OUT * (2 * t + v[j]))
            d[k] = d[j], v[k] = v[j], k++;
    return k ? tau2_at((double)k, d, v, k) : NAN;
}

/* The tau^2 at which the chart's differences d[m], v[m] give sum d^2 /
 * (2 t + v) = q, 0 when even t = 0 leaves the sum below q.  Drawn for q
 * from the sum's distribution it is a generalised pivotal quantity for
 * tau^2 (as Paule-Mandel's interval for a between-study variance).
 * Successive differences share a lot: the sum of their m squares has the
 * mean of chi^2_m and about 1.5 times its variance (lag-one correlation
 * -1/2), a scaled chi-square 1.5 chi^2(2m/3). */
static double tau2_at(double q, const double *d, const double *v, size_t m)
{
    double s0 = 0, sd = 0;
    for (size_t j = 0; j < m; j++) {
        s0 += v[j] > 0 ? d[j] * d[j] / v[j] : (d[j] != 0 ? HUGE_VAL : 0);
        sd += d[j] * d[j];
    }
    if (s0 <= q)
        return 0;
    double lo = 0, hi = sd / (2 * q);
    for (int it = 0; it < 52; it++) {
        double t = 0.5 * (lo + hi), f = 0;
        for (size_t j = 0; j < m; j++)
            f += d[j] * d[j] / (2 * t + v[j]);
        if (f > q)
            lo = t;
        else
            hi = t;
    }
    return 0.5 * (lo + hi);
}

/* The nodes of tau2_pred for m differences (m 0: none yet). */
struct nodes {
    size_t m;
    double q[SPC_PRED_NODES];
};

/* The pivotal quantity's mean, by SPC_PRED_NODES equal-probability
 * nodes of q (deterministic: the same series gives the same limits). */
static double tau2_pred(const double *d, const double *v, size_t m, struct nodes *nd)
{
    if (nd->m != m) { /* the chi-square quantiles once per number of differences */
        double nu = 2.0 * (double)m / 3.0;
        for (int j = 0; j < SPC_PRED_NODES; j++)
            nd->q[j] = 1.5 * gsl_cdf_chisq_Pinv((j + 0.5) / SPC_PRED_NODES, nu);
        nd->m = m;
    }
    double sum = 0;
    for (int j = 0; j < SPC_PRED_NODES; j++)
        sum += tau2_at(nd->q[j], d, v, m);
    return sum / SPC_PRED_NODES;
}

/* The degrees of freedom of a lot's total variance tau_L^2 + s^2 (the
 * lot's own s^2 known, tau's from nu; Satterthwaite), infinite when tau_L
 * is 0. */
static double nu_eff(const mf_spc *s, double s2)
{
    double t2 = s->tau_limit * s->tau_limit;
    if (!(t2 > 0) || !(s->nu > 0))
        return HUGE_VAL;
    double r = 1 + s2 / t2;
    return s->nu * r * r;
}

/* The half-width, in total sigmas, whose Student tail equals the normal
 * tail at zn (3 for the limits): zn itself when nu_eff is large. */
static double limit_k(const mf_spc *s, double s2, double zn)
{
    double nu = nu_eff(s, s2);
    return nu > 1e6 ? zn : gsl_cdf_tdist_Qinv(gsl_cdf_ugaussian_Q(zn), nu);
}

double mf_spc_halfwidth(const mf_spc *s, double se, double zn)
{
    double s2 = isfinite(se) ? se * se : 0;
    return limit_k(s, s2, zn) * sqrt(s->tau_limit * s->tau_limit + s2);
}

double mf_spc_z(const mf_spc *s, double x, double se)
{
    double s2 = isfinite(se) ? se * se : 0;
    double sd = sqrt(s->tau_limit * s->tau_limit + s2);
    if (!(sd > 0) || !isfinite(x))
        return NAN;
    double t = (x - s->centre) / sd, nu = nu_eff(s, s2);
    if (nu > 1e6)
        return t;
    /* the same tail probability on the normal scale (Q, not P: exact far
     * out, where the rules look) */
    double q = gsl_cdf_tdist_Q(fabs(t), nu);
    double zn = q > 0 ? gsl_cdf_ugaussian_Qinv(q) : 40;
    return t < 0 ? -zn : zn;
}

/* Limits, z and rules of s for x, se and the lots allowed (ok[i]): phase
 * I rounds, then every lot's z against the final limits and the rules
 * along the series.  Returns MF_OK or MF_EINPUT (err: too few lots, or
 * values without any scatter or uncertainty). */
static int estimate(mf_spc *s, const double *x, const double *se, const int *ok,
                    const int *lim, unsigned rules, struct nodes *nd, mf_error *err)
{
    size_t n = s->n, nok = 0;
    for (size_t i = 0; i < n; i++) {
        s->used[i] = lim[i];
        nok += lim[i] != 0;
    }
    if (nok < MF_SPC_MIN_LOTS)
        return mf_fail(err, MF_EINPUT, "%zu lot%s with a value: control limits need %d", nok,
                       nok == 1 ? "" : "s", MF_SPC_MIN_LOTS);
    double mu = 0, W = 0;
    double *scratch = malloc(3 * n * sizeof *scratch);
    if (!scratch)
        return mf_fail(err, MF_ENOMEM, "out of memory");
    /* tau from every lot's successive differences, once: a difference
     * that jumps (across a step, to an outlier) is left out by tau2_mssd,
     * and setting lots aside cannot narrow it (lots near the centre alone
     * would scatter less than the process does) */
    double tau2 = tau2_mssd(x, se, s->used, n, scratch);
    for (int round = 0; isfinite(tau2) && round < SPC_PHASE1_ROUNDS; round++) {
        mu = W = 0;
        for (size_t i = 0; i < n; i++)
            if (s->used[i]) {
                double v = tau2 + own(se, i);
                if (!(v > 0)) {
                    free(scratch);
                    return mf_fail(err, MF_EINPUT, "the lots' values do not vary and carry "
                                                   "no uncertainty: no limits can be set");
                }
                mu += x[i] / v;
                W += 1 / v;
            }
        mu /= W;
        /* lots beyond 3 sigma of the median (a step's later lots pull a
         * mean towards them and the earlier ones out of its limits; the
         * median stays with the majority) */
        size_t out = 0, nused = 0;
        for (size_t i = 0; i < n; i++)
            if (s->used[i])
                scratch[nused++] = x[i];
        qsort(scratch, nused, sizeof *scratch, cmp_double);
        double med = nused % 2 ? scratch[nused / 2]
                               : 0.5 * (scratch[nused / 2 - 1] + scratch[nused / 2]);
        for (size_t i = 0; i < n; i++)
            if (s->used[i] && fabs(x[i] - med) > 3 * sqrt(tau2 + own(se, i)))
                out++;
        /* set the lots beyond aside only while enough remain */
        if (!out || nused - out < MF_SPC_MIN_LOTS)
            break;
        for (size_t i = 0; i < n; i++)
            if (s->used[i] && fabs(x[i] - med) > 3 * sqrt(tau2 + own(se, i)))
                s->used[i] = 0;
    }
    /* the between-lot variance the limits use: tau's own uncertainty
     * averaged in (a prediction, not the point estimate: a short series
     * whose tau came out small or 0 must not promise narrow limits) */
    double tlim2 = NAN;
    size_t m = 0;
    if (isfinite(tau2)) {
        m = differences(x, se, lim, n, scratch, scratch + n);
        tlim2 = m ? fmax(tau2, tau2_pred(scratch, scratch + n, m, nd)) : tau2;
    }
    s->nu = 2.0 * (double)m / 3.0;
    free(scratch);
    if (!isfinite(tau2) || !(W > 0))
        return mf_fail(err, MF_EINPUT, "the lots' values do not vary and carry no "
                                       "uncertainty: no limits can be set");
    s->centre = mu;
    s->centre_se = sqrt(1 / W);
    s->tau = sqrt(tau2);
    s->tau_limit = sqrt(tlim2);
    s->rules = rules;
    s->any = 0;
    double ww = 0;
    size_t nw = 0;
    s->nused = 0;
    for (size_t i = 0; i < n; i++) {
        double sd = sqrt(tlim2 + own(se, i)), k = limit_k(s, own(se, i), 3);
        s->lcl[i] = mu - k * sd;
        s->ucl[i] = mu + k * sd;
        s->z[i] = ok[i] ? mf_spc_z(s, x[i], se ? se[i] : NAN) : NAN;
        s->nused += s->used[i] != 0;
        if (ok[i]) {
            ww += own(se, i);
            nw++;
        }
    }
    s->within = nw ? sqrt(ww / (double)nw) : NAN;
    for (size_t i = 0; i < n; i++) {
        s->fired[i] = mf_spc_rules_at(s->z, n, i, rules);
        s->any |= s->fired[i];
    }
    return MF_OK;
}

/* Weighted least squares of x on (1, [i >= m] or i) over the lots ok:
 * chi^2 and the second coefficient with its standard error.  kind 0:
 * constant, 1: a step at m, 2: a line. */
static double chi2_of(const double *x, const double *se, const int *ok, size_t n, double tau2,
                      int kind, size_t m, double *b, double *b_se)
{
    double S = 0, Sx = 0, Sy = 0, Sxx = 0, Sxy = 0;
    for (size_t i = 0; i < n; i++) {
        if (!ok[i])
            continue;
        double w = 1 / (tau2 + own(se, i));
        double t = kind == 1 ? (i >= m) : kind == 2 ? (double)i : 0;
        S += w, Sx += w * t, Sy += w * x[i], Sxx += w * t * t, Sxy += w * t * x[i];
    }
    double det = S * Sxx - Sx * Sx, a, c = 0;
    if (kind == 0 || !(det > 0)) {
        a = Sy / S;
    } else {
        c = (S * Sxy - Sx * Sy) / det;
        a = (Sy - c * Sx) / S;
        if (b)
            *b = c, *b_se = sqrt(S / det);
    }
    double chi2 = 0;
    for (size_t i = 0; i < n; i++) {
        if (!ok[i])
            continue;
        double t = kind == 1 ? (i >= m) : kind == 2 ? (double)i : 0;
        double r = x[i] - a - c * t;
        chi2 += r * r / (tau2 + own(se, i));
    }
    return chi2;
}

/* A step or a trend, by BIC against the constant process (a step's
 * location counts as a parameter): every lot with a value, phase-I's
 * set-aside ones too (after a step they are the evidence). */
static void locate(mf_spc *s, const double *x, const double *se, const int *ok)
{
    size_t n = s->n, nok = 0;
    double tau2 = s->tau * s->tau;
    for (size_t i = 0; i < n; i++)
        nok += ok[i] != 0;
    s->change = MF_SPC_STABLE;
    s->delta_bic = 0;
    s->step_at = 0;
    s->step = s->step_se = s->slope = s->slope_se = NAN;
    if (nok < MF_SPC_MIN_LOTS || !(tau2 + s->within * s->within > 0))
        return;
    double ln = log((double)nok);
    double chi0 = chi2_of(x, se, ok, n, tau2, 0, 0, NULL, NULL);
    double b, bse, best = chi0 + ln, chibest = chi0;
    int kbest = 1;
    double ct = chi2_of(x, se, ok, n, tau2, 2, 0, &b, &bse);
    if (ct + 2 * ln < best) {
        best = ct + 2 * ln, chibest = ct, kbest = 2;
        s->change = MF_SPC_TREND;
        s->slope = b, s->slope_se = bse;
    }
    /* a step with at least two lots either side */
    size_t before = 0;
    for (size_t m = 1; m < n; m++) {
        before += ok[m - 1] != 0;
        if (!ok[m] || before < 2 || nok - before < 2)
            continue;
        double cs = chi2_of(x, se, ok, n, tau2, 1, m, &b, &bse);
        if (cs + 3 * ln < best) {
            best = cs + 3 * ln, chibest = cs, kbest = 3;
            s->change = MF_SPC_STEP;
            s->step_at = m;
            s->step = b, s->step_se = bse;
            s->slope = s->slope_se = NAN;
        }
    }
    /* the best model's residual scatter beyond what tau and the lots'
     * errors allow (tau from few differences may come out small): the
     * chi^2 gain is judged in that scale, and the change's errors too */
    double phi = nok > (size_t)kbest ? fmax(1, chibest / (double)(nok - (size_t)kbest)) : 1;
    s->delta_bic = (chi0 - chibest) / phi - (kbest - 1) * ln;
    s->step_se *= sqrt(phi);
    s->slope_se *= sqrt(phi);
    if (s->delta_bic < MF_SPC_CHANGE_BIC) {
        s->change = MF_SPC_STABLE;
        s->step = s->step_se = s->slope = s->slope_se = NAN;
        s->step_at = 0;
    }
}

/* A draw of tau^2 given the chart's differences (tau2_at of a draw of
 * the sum's distribution: a generalised pivotal quantity). */
static double tau2_draw(gsl_rng *r, const double *d, const double *v, size_t m)
{
    return tau2_at(1.5 * gsl_ran_chisq(r, 2.0 * (double)m / 3.0), d, v, m);
}

/* The chance that a series of this chart's length and own errors, in
 * control, fires a rule somewhere: SPC_SIMS seeded simulations, each with
 * a tau drawn as the data allow (tau2_draw), through the same estimation
 * (a fixed seed: the same series states the same rate). */
static double false_alarm(const mf_spc *s, const double *x0, const double *se, const int *ok)
{
    size_t n = s->n;
    mf_spc *t = mf_spc_alloc(n);
    double *x = malloc((n ? 3 * n : 1) * sizeof *x);
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    double rate = NAN;
    if (t && x && r) {
        double *d = x + n, *v = x + 2 * n;
        size_t m = differences(x0, se, s->used, n, d, v);
        gsl_rng_set(r, 20261222u + (unsigned long)n);
        size_t alarms = 0, runs = 0;
        struct nodes nd = {0};
        for (int k = 0; k < SPC_SIMS; k++) {
            double tau2 = m ? tau2_draw(r, d, v, m) : s->tau * s->tau;
            /* x is overwritten: the differences live past its n values */
            for (size_t i = 0; i < n; i++)
                x[i] = ok[i] ? gsl_ran_gaussian(r, sqrt(tau2 + own(se, i))) : NAN;
            if (estimate(t, x, se, ok, ok, s->rules, &nd, NULL) != MF_OK)
                continue;
            runs++;
            alarms += t->any != 0;
        }
        rate = runs ? (double)alarms / (double)runs : NAN;
    }
    gsl_rng_free(r);
    free(x);
    mf_spc_free(t);
    return rate;
}

int mf_spc_fit(mf_spc *s, const double *x, const double *se, const int *accepted,
               unsigned rules, mf_error *err)
{
    size_t n = s->n;
    int *ok = malloc((n ? 2 * n : 1) * sizeof *ok), *lim = ok + n;
    if (!ok)
        return mf_fail(err, MF_ENOMEM, "out of memory");
    /* every lot with a value is charted; the accepted ones set the limits */
    for (size_t i = 0; i < n; i++) {
        ok[i] = isfinite(x[i]) && (!se || !(se[i] < 0));
        lim[i] = ok[i] && (!accepted || accepted[i]);
    }
    struct nodes nd0 = {0};
    int rc = estimate(s, x, se, ok, lim, rules & MF_SPC_RULES_ALL, &nd0, err);
    if (rc == MF_OK) {
        locate(s, x, se, lim);
        s->false_alarm = rules & MF_SPC_NO_RATE ? NAN : false_alarm(s, x, se, lim);
    }
    free(ok);
    return rc;
}
