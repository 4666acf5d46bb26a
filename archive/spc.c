/* Control charts across lots (include/matfit/spc.h): the between-lot
 * scatter by successive differences, phase-I limits, Nelson's rules, a
 * step or trend located by BIC, and the chart's own false-alarm rate by
 * simulation. */
#include "matfit/spc.h"

#include <stdio.h>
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
/* The simulations behind false_alarm (a rate near 0.2 known to +-0.01). */
#define SPC_SIMS 2000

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

/* tau^2 from the successive differences of the used lots (in order):
 * the root of sum d^2 / (2 tau^2 + v) = m, v = s_a^2 + s_b^2 (the
 * expectation of each term is 1), by bisection; differences wider than
 * SPC_DIFF_OUT of their sigma at the previous estimate are left out.
 * Returns tau^2 >= 0, or NAN when no difference is left. */
static double tau2_mssd(const double *x, const double *se, const int *used, size_t n,
                        double prev)
{
    double lo = 0, hi = 0, sum0 = 0;
    size_t m = 0, a = n;
    for (size_t i = 0; i < n; i++) {
        if (!used[i])
            continue;
        if (a < n) {
            double d = x[i] - x[a], v = own(se, i) + own(se, a);
            if (!isfinite(prev) || d * d <= SPC_DIFF_OUT * SPC_DIFF_OUT * (2 * prev + v)) {
                hi = fmax(hi, d * d);
                sum0 += v > 0 ? d * d / v : (d != 0 ? HUGE_VAL : 0);
                m++;
            }
        }
        a = i;
    }
    if (!m)
        return NAN;
    if (sum0 <= (double)m)
        return 0; /* the lots' own errors explain the differences */
    for (int it = 0; it < 80; it++) {
        double t = 0.5 * (lo + hi), f = 0;
        a = n;
        for (size_t i = 0; i < n; i++) {
            if (!used[i])
                continue;
            if (a < n) {
                double d = x[i] - x[a], v = own(se, i) + own(se, a);
                if (!isfinite(prev) || d * d <= SPC_DIFF_OUT * SPC_DIFF_OUT * (2 * prev + v))
                    f += d * d / (2 * t + v);
            }
            a = i;
        }
        if (f > (double)m)
            lo = t;
        else
            hi = t;
    }
    return 0.5 * (lo + hi);
}

/* Limits, z and rules of s for x, se and the lots allowed (ok[i]): phase
 * I rounds, then every lot's z against the final limits and the rules
 * along the series.  Returns MF_OK or MF_EINPUT (err: too few lots, or
 * values without any scatter or uncertainty). */
static int estimate(mf_spc *s, const double *x, const double *se, const int *ok,
                    unsigned rules, mf_error *err)
{
    size_t n = s->n, nok = 0;
    for (size_t i = 0; i < n; i++) {
        s->used[i] = ok[i];
        nok += ok[i] != 0;
    }
    if (nok < MF_SPC_MIN_LOTS)
        return mf_fail(err, MF_EINPUT, "%zu lot%s with a value: control limits need %d", nok,
                       nok == 1 ? "" : "s", MF_SPC_MIN_LOTS);
    double tau2 = NAN, mu = 0, W = 0;
    for (int round = 0; round < SPC_PHASE1_ROUNDS; round++) {
        double t = tau2_mssd(x, se, s->used, n, NAN);
        if (isfinite(t)) /* once more without the differences that jump */
            t = tau2_mssd(x, se, s->used, n, t);
        if (!isfinite(t))
            break;
        tau2 = t;
        mu = W = 0;
        for (size_t i = 0; i < n; i++)
            if (s->used[i]) {
                double v = tau2 + own(se, i);
                if (!(v > 0))
                    return mf_fail(err, MF_EINPUT, "the lots' values do not vary and carry "
                                                   "no uncertainty: no limits can be set");
                mu += x[i] / v;
                W += 1 / v;
            }
        mu /= W;
        size_t out = 0, nused = 0;
        for (size_t i = 0; i < n; i++)
            if (s->used[i] && fabs(x[i] - mu) > 3 * sqrt(tau2 + own(se, i)))
                out++;
        for (size_t i = 0; i < n; i++)
            nused += s->used[i] != 0;
        /* set the lots beyond aside only while enough remain */
        if (!out || nused - out < MF_SPC_MIN_LOTS)
            break;
        for (size_t i = 0; i < n; i++)
            if (s->used[i] && fabs(x[i] - mu) > 3 * sqrt(tau2 + own(se, i)))
                s->used[i] = 0;
    }
    if (!isfinite(tau2) || !(W > 0))
        return mf_fail(err, MF_EINPUT, "the lots' values do not vary and carry no "
                                       "uncertainty: no limits can be set");
    s->centre = mu;
    s->centre_se = sqrt(1 / W);
    s->tau = sqrt(tau2);
    s->rules = rules;
    s->any = 0;
    double ww = 0;
    size_t nw = 0;
    s->nused = 0;
    for (size_t i = 0; i < n; i++) {
        double sd = sqrt(tau2 + own(se, i));
        s->lcl[i] = mu - 3 * sd;
        s->ucl[i] = mu + 3 * sd;
        s->z[i] = ok[i] && sd > 0 ? (x[i] - mu) / sd : NAN;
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
    double bic0 = chi2_of(x, se, ok, n, tau2, 0, 0, NULL, NULL) + ln;
    double b, bse, best = bic0;
    double bt = chi2_of(x, se, ok, n, tau2, 2, 0, &b, &bse) + 2 * ln;
    if (bt < best) {
        best = bt;
        s->change = MF_SPC_TREND;
        s->slope = b, s->slope_se = bse;
    }
    /* a step with at least two lots either side */
    size_t before = 0;
    for (size_t m = 1; m < n; m++) {
        before += ok[m - 1] != 0;
        if (!ok[m] || before < 2 || nok - before < 2)
            continue;
        double bs = chi2_of(x, se, ok, n, tau2, 1, m, &b, &bse) + 3 * ln;
        if (bs < best) {
            best = bs;
            s->change = MF_SPC_STEP;
            s->step_at = m;
            s->step = b, s->step_se = bse;
            s->slope = s->slope_se = NAN;
        }
    }
    s->delta_bic = bic0 - best;
    if (s->delta_bic < MF_SPC_CHANGE_BIC) {
        s->change = MF_SPC_STABLE;
        s->step = s->step_se = s->slope = s->slope_se = NAN;
        s->step_at = 0;
    }
}

/* The chance that a series of this chart's length, own errors and tau,
 * in control, fires a rule somewhere: the same estimation on SPC_SIMS
 * seeded simulations (fixed seed: the same series states the same rate). */
static double false_alarm(const mf_spc *s, const double *se, const int *ok)
{
    size_t n = s->n;
    mf_spc *t = mf_spc_alloc(n);
    double *x = malloc((n ? n : 1) * sizeof *x);
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    double rate = NAN;
    if (t && x && r) {
        gsl_rng_set(r, 20261222u + (unsigned long)n);
        size_t alarms = 0, runs = 0;
        for (int k = 0; k < SPC_SIMS; k++) {
            for (size_t i = 0; i < n; i++)
                x[i] = ok[i] ? gsl_ran_gaussian(r, sqrt(s->tau * s->tau + own(se, i))) : NAN;
            if (estimate(t, x, se, ok, s->rules, NULL) != MF_OK)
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
    int *ok = malloc((n ? n : 1) * sizeof *ok);
    if (!ok)
        return mf_fail(err, MF_ENOMEM, "out of memory");
    for (size_t i = 0; i < n; i++)
        ok[i] = (!accepted || accepted[i]) && isfinite(x[i]) && (!se || !(se[i] < 0));
    int rc = estimate(s, x, se, ok, rules & MF_SPC_RULES_ALL, err);
    if (rc == MF_OK) {
        locate(s, x, se, ok);
        s->false_alarm = rules & MF_SPC_NO_RATE ? NAN : false_alarm(s, se, ok);
    }
    free(ok);
    return rc;
}
