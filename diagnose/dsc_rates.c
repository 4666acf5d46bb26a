/* A sample's DSC scans at several rates (include/matfit/diagnose.h): the
 * thermal lag between sensor and sample identified from how the glass
 * transition moves with the rate.  A lag of tau moves every temperature
 * the sensor reads by rate x tau, linear in the rate; the glass's own
 * kinetics moves Tg by a few kelvin per decade of rate, linear in its
 * logarithm (ISO 11357-2 asks for the rate to be stated for that reason).
 * Both lines are fitted to the midpoints by weighted least squares (each
 * scan's own standard error, scaled by the scatter where the points allow);
 * with three rates or more the better is named, with two the shift is
 * given as a lag's upper bound. */
#include "matfit/diagnose.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "matfit/dsc.h"

/* a lag a crimped pan's contact can give (s); the glass's kinetics (K per
 * decade of rate), both well past what is found in polymers */
#define LAG_PLAUSIBLE_S 60
#define KINETICS_PLAUSIBLE_K 10

/* The weighted line y = a + b x through n points of standard errors se:
 * a, b, their standard errors (scaled by the Birge ratio when n > 2 and
 * the scatter exceeds the errors) and the chi-square; 0, or -1 when the x
 * do not spread. */
static int wline(const double *x, const double *y, const double *se, size_t n, double *a,
                 double *b, double *sa, double *sb, double *chi2)
{
    double S = 0, Sx = 0, Sy = 0, Sxx = 0, Sxy = 0;
    for (size_t i = 0; i < n; i++) {
        double w = 1 / (se[i] * se[i]);
        S += w;
        Sx += w * x[i];
        Sy += w * y[i];
        Sxx += w * x[i] * x[i];
        Sxy += w * x[i] * y[i];
    }
    double D = S * Sxx - Sx * Sx;
    if (!(D > 0))
        return -1;
    *b = (S * Sxy - Sx * Sy) / D;
    *a = (Sy - *b * Sx) / S;
    *chi2 = 0;
    for (size_t i = 0; i < n; i++) {
        double e = (y[i] - *a - *b * x[i]) / se[i];
        *chi2 += e * e;
    }
    double birge = n > 2 ? fmax(1, *chi2 / (double)(n - 2)) : 1;
    *sa = sqrt(Sxx / D * birge);
    *sb = sqrt(S / D * birge);
    return 0;
}

int mf_dsc_rates_fit(mf_dataset *const *ds, size_t n, mf_dsc_rates **out, mf_error *err)
{
    *out = NULL; /* on any failure too */
    if (n < 2)
        return mf_fail(err, MF_EINPUT, "the lag across rates needs scans at two rates at "
                       "least; %zu given", n);
    mf_dsc_rates *R = calloc(1, sizeof *R);
    if (R) {
        R->rate = calloc(n, sizeof *R->rate);
        R->tg = calloc(n, sizeof *R->tg);
        R->se = calloc(n, sizeof *R->se);
        R->logr = calloc(n, sizeof *R->logr);
    }
    if (!R || !R->rate || !R->tg || !R->se || !R->logr) {
        mf_dsc_rates_free(R);
        return mf_fail(err, MF_ENOMEM, "out of memory");
    }
    R->n = n;
    for (size_t i = 0; i < n; i++) {
        mf_dsc_result *r = NULL;
        int rc = mf_dsc_fit(ds[i], NULL, &r, err);
        if (rc == MF_OK && !r->tg.found)
            rc = mf_fail(err, MF_EINPUT, "%s: no glass transition found; the lag across "
                         "rates is read from the glass transition's midpoint",
                         mf_dataset_path(ds[i]));
        if (rc == MF_OK && r->cooling)
            rc = mf_fail(err, MF_EINPUT, "%s: a cooling scan; the lag across rates takes "
                         "heating scans (a lag moves a cooling scan's Tg down)",
                         mf_dataset_path(ds[i]));
        if (rc != MF_OK) {
            mf_dsc_result_free(r);
            mf_dsc_rates_free(R);
            return rc;
        }
        R->rate[i] = 60 * r->rate_K_s;
        R->tg[i] = r->tg.midpoint;
        /* a standard error no smaller than the sensor's reading allows
         * (0.05 K): the fit's own is of the step's shape, not of the scale */
        R->se[i] = hypot(isfinite(r->tg.se_midpoint) ? r->tg.se_midpoint : 0, 0.05);
        R->logr[i] = log10(R->rate[i]);
        mf_dsc_result_free(r);
    }
    /* distinct rates: a tenth apart */
    for (size_t i = 0; i < n; i++) {
        int seen = 0;
        for (size_t j = 0; j < i; j++)
            seen |= fabs(R->rate[i] - R->rate[j]) < 0.1 * R->rate[i];
        R->nrates += !seen;
    }
    if (R->nrates < 2) {
        double rate = R->rate[0];
        mf_dsc_rates_free(R);
        return mf_fail(err, MF_EINPUT, "the scans were made at one rate (%.3g degC/min); "
                       "the lag across rates needs two rates at least", rate);
    }
    double *rs = malloc(n * sizeof *rs);
    if (!rs) {
        mf_dsc_rates_free(R);
        return mf_fail(err, MF_ENOMEM, "out of memory");
    }
    for (size_t i = 0; i < n; i++)
        rs[i] = R->rate[i] / 60; /* K/s: the slope is the lag in s */
    wline(rs, R->tg, R->se, n, &R->tg0, &R->tau, &R->se_tg0, &R->se_tau, &R->chi2_lag);
    wline(R->logr, R->tg, R->se, n, &R->tg1, &R->kin, &R->se_tg1, &R->se_kin, &R->chi2_kin);
    free(rs);
    double zl = R->se_tau > 0 ? R->tau / R->se_tau : 0;
    double zk = R->se_kin > 0 ? R->kin / R->se_kin : 0;
    if (fabs(zl) < 3 && fabs(zk) < 3) {
        snprintf(R->verdict, sizeof R->verdict, "none");
        snprintf(R->why, sizeof R->why, "the midpoint does not move with the rate beyond its "
                 "uncertainty (lag %.3g +/- %.2g s)", R->tau, R->se_tau);
    } else if (R->tau < 0) {
        snprintf(R->verdict, sizeof R->verdict, "unexplained");
        snprintf(R->why, sizeof R->why, "the midpoint falls as the rate rises (%.3g s per "
                 "K/s): neither a lag nor the glass's kinetics; the scans may not be of one "
                 "sample", R->tau);
    } else if (R->nrates < 3) {
        snprintf(R->verdict, sizeof R->verdict, "rate_dependent");
        snprintf(R->why, sizeof R->why, "the midpoint rises with the rate; two rates cannot "
                 "tell a lag (at most %.3g +/- %.2g s) from the glass's own kinetics "
                 "(%.3g K per decade): a third rate would", R->tau, R->se_tau, R->kin);
    } else if (R->chi2_lag <= 0.5 * R->chi2_kin || R->chi2_kin <= 0.5 * R->chi2_lag) {
        int lag = R->chi2_lag < R->chi2_kin;
        double v = lag ? R->tau : R->kin, lim = lag ? LAG_PLAUSIBLE_S : KINETICS_PLAUSIBLE_K;
        if (v > lim) {
            snprintf(R->verdict, sizeof R->verdict, "unexplained");
            snprintf(R->why, sizeof R->why, "the midpoint's rise with the rate is best a %s of "
                     "%.3g %s, more than a %s gives (%g)", lag ? "lag" : "kinetic shift", v,
                     lag ? "s" : "K per decade", lag ? "pan's contact" : "glass", lim);
        } else {
            snprintf(R->verdict, sizeof R->verdict, "%s", lag ? "thermal_lag" : "glass_kinetics");
            snprintf(R->why, sizeof R->why, lag
                     ? "the midpoint rises in proportion to the rate: a lag of %.3g +/- %.2g s "
                       "between sensor and sample (chi-square %.3g against %.3g for the "
                       "glass's kinetics)"
                     : "the midpoint rises with the logarithm of the rate: the glass's own "
                       "kinetics, %.3g +/- %.2g K per decade (chi-square %.3g against %.3g "
                       "for a lag)",
                     lag ? R->tau : R->kin, lag ? R->se_tau : R->se_kin,
                     lag ? R->chi2_lag : R->chi2_kin, lag ? R->chi2_kin : R->chi2_lag);
        }
    } else {
        snprintf(R->verdict, sizeof R->verdict, "rate_dependent");
        snprintf(R->why, sizeof R->why, "the midpoint rises with the rate, as a lag (%.3g +/- "
                 "%.2g s) or as the glass's kinetics (%.3g K per decade) alike (chi-square "
                 "%.3g and %.3g): rates further apart would tell", R->tau, R->se_tau,
                 R->kin, R->chi2_lag, R->chi2_kin);
    }
    *out = R;
    return MF_OK;
}

void mf_dsc_rates_free(mf_dsc_rates *R)
{
    if (!R)
        return;
    free(R->rate);
    free(R->tg);
    free(R->se);
    free(R->logr);
    free(R);
}
