/* The registry of a resistance recording (include/matfit/diagnose.h): the
 * linear resistance of the paper's resistivity, R = R25 (1 + alpha (T -
 * 25)), as the base, over the recording's time; what a linear fit leaves
 * out, one entry each.  The independent variable is the time (a lag and a
 * drift are in time, not in temperature). */
#include "matfit/diagnose.h"
#include "internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "matfit/stats.h"

enum { R_LAG, R_DRIFT, R_CURVE, R_HYST, R_COUNT };

static const mf_mechanism registry[R_COUNT] = {
    {"thermal_lag",
     "the sample's temperature trails the sensor's as the chamber heats and "
     "cools, so the resistance rises late on heating and falls late on cooling: "
     "a hysteresis that grows with the rate",
     "repeat the sweep at half the rate: a lag's hysteresis halves, a "
     "material's does not",
     1, {"tau_sample"}, {"s"}, {1e-3}, {900}, {1e-3}, {{20}, {120}}, 2, 0,
     0, {0}, 1, 10,
     "sweep more slowly, or hold at each temperature until the resistance "
     "settles"},
    {"resistance_drift",
     "the resistance drifts with time whatever the temperature (a contact "
     "settling, the filler network ageing): heating and cooling at one "
     "temperature read differently in the order recorded",
     "hold at one temperature and log the resistance for as long as the sweep",
     1, {"drift"}, {"1/s"}, {-1e-3}, {1e-3}, {0}, {{1e-6}, {-1e-6}}, 2, 0,
     0, {0}, 1, 1e-6,
     "add a hold at the start and the end at one temperature"},
    {"nonlinear_tcr",
     "the resistance is not linear in the temperature: its coefficient itself "
     "changes over the range (a percolating filler, the matrix's expansion)",
     "fit the heating branch alone over two narrower ranges and compare the "
     "slopes",
     1, {"beta"}, {"1/K^2"}, {-1e-3}, {1e-3}, {0}, {{1e-5}, {-1e-5}}, 2, 0,
     0, {0}, 1, 1e-5,
     "sweep over a wider range of temperature"},
    {"material_hysteresis",
     "the material's own hysteresis: the cooling branch lies off the heating "
     "one by a lens that closes at both ends of the sweep (the filler network "
     "rebuilding behind the temperature), whatever the rate",
     "repeat the sweep at half the rate: a material's hysteresis stays, a "
     "lag's halves",
     1, {"hysteresis"}, {"1"}, {-0.2}, {0.2}, {0}, {{0.01}, {-0.01}}, 2, 0,
     0, {0}, 1, 0.01,
     "sweep through the whole range and back, so that both branches are "
     "recorded"},
};

struct mf_diag_resistance {
    size_t n;
    double *t, *T, *R; /* copies of the recording */
    double *lens;      /* per row: 4u(1-u) on the cooling rows (u the place
                        * in the swept range), 0 on the heating ones */
};


static int simulate(void *ctx, unsigned mask, const double *p, double *out)
{
    const struct mf_diag_resistance *d = ctx;
    double R25 = p[0], a = p[1], tau = 0, drift = 0, beta = 0, hyst = 0;
    size_t q = 2;
    if (mask & (1u << R_LAG))
        tau = p[q++];
    if (mask & (1u << R_DRIFT))
        drift = p[q++];
    if (mask & (1u << R_CURVE))
        beta = p[q++];
    if (mask & (1u << R_HYST))
        hyst = p[q++];
    if (!(R25 > 0) || ((mask & (1u << R_LAG)) && !(tau > 0)))
        return -1;
    double Ts = d->T[0];
    for (size_t i = 0; i < d->n; i++) {
        if (i && (mask & (1u << R_LAG)) && d->t[i] > d->t[i - 1])
            Ts = mf_diag_lag_step(Ts, d->T[i - 1], d->T[i], tau, d->t[i] - d->t[i - 1]);
        else if (!(mask & (1u << R_LAG)))
            Ts = d->T[i];
        double x = Ts - 25;
        out[i] = R25 * (1 + a * x + beta * x * x + hyst * d->lens[i]) *
                 (1 + drift * (d->t[i] - d->t[0]));
        if (!isfinite(out[i]))
            return -1;
    }
    return 0;
}

int mf_diag_resistance_alloc(mf_dataset *ds, mf_diag_resistance **out, mf_diag_model *model,
                             mf_error *err)
{
    *out = NULL; /* on any failure too */
    size_t n = mf_dataset_rows(ds);
    if (!mf_dataset_has(ds, "time_s"))
        return mf_fail(err, MF_EINPUT, "%s: a resistance recording's diagnosis needs its "
                       "time (time_s): a lag and a drift are in time", mf_dataset_path(ds));
    const double *t = mf_dataset_column(ds, "time_s", err);
    const double *T = t ? mf_dataset_column(ds, "temperature_C", err) : NULL;
    const double *R = T ? mf_dataset_response(ds, "resistance_ohm", err) : NULL;
    if (!R)
        return MF_EINPUT;
    for (size_t i = 1; i < n; i++)
        if (!(t[i] > t[i - 1]))
            return mf_fail(err, MF_EINPUT, "%s:%ld: time_s does not increase; expected the "
                           "rows in the order recorded", mf_dataset_path(ds),
                           mf_dataset_row_line(ds, i));
    mf_diag_resistance *d = calloc(1, sizeof *d);
    if (d) {
        d->t = malloc((n ? n : 1) * sizeof *d->t);
        d->T = malloc((n ? n : 1) * sizeof *d->T);
        d->R = malloc((n ? n : 1) * sizeof *d->R);
        d->lens = malloc((n ? n : 1) * sizeof *d->lens);
    }
    if (!d || !d->t || !d->T || !d->R || !d->lens) {
        mf_diag_resistance_free(d);
        return mf_fail(err, MF_ENOMEM, "out of memory");
    }
    d->n = n;
    memcpy(d->t, t, n * sizeof *t);
    memcpy(d->T, T, n * sizeof *T);
    memcpy(d->R, R, n * sizeof *R);
    /* the cooling rows: after the sweep's highest temperature (its trend:
     * the maximum of T); the lens 4u(1-u) over the swept range */
    double lo = T[0], hi = T[0];
    size_t imax = 0;
    for (size_t i = 0; i < n; i++) {
        lo = fmin(lo, T[i]);
        if (T[i] > hi) {
            hi = T[i];
            imax = i;
        }
    }
    for (size_t i = 0; i < n; i++) {
        double u = hi > lo ? (T[i] - lo) / (hi - lo) : 0;
        d->lens[i] = i > imax ? 4 * u * (1 - u) : 0;
    }
    /* the base's start: the least-squares line of R against T */
    double b = 0, a0 = 0;
    if (mf_linreg(T, R, n, &b, NULL, &a0, NULL) != 0 || !(a0 + 25 * b > 0)) {
        mf_diag_resistance_free(d);
        return mf_fail(err, MF_EINPUT, "%s: the resistance does not follow the temperature "
                       "(no line through it); expected a sweep in temperature",
                       mf_dataset_path(ds));
    }
    double R25 = a0 + 25 * b;
    memset(model, 0, sizeof *model);
    model->n = n;
    model->t = d->t;
    model->y = d->R;
    model->unit = "ohm";
    model->nbase = 2;
    model->base[0] = mf_lsq_par_bounded("R25", "ohm", R25, 0, HUGE_VAL);
    model->base[1] = mf_lsq_par_bounded("alpha", "1/K", b / R25, -1, 1);
    model->nmech = R_COUNT;
    model->mech = registry;
    model->simulate = simulate;
    model->ctx = d;
    *out = d;
    return MF_OK;
}

void mf_diag_resistance_free(mf_diag_resistance *d)
{
    if (!d)
        return;
    free(d->t);
    free(d->T);
    free(d->R);
    free(d->lens);
    free(d);
}

const mf_mechanism *mf_resistance_registry(size_t *n)
{
    *n = R_COUNT;
    return registry;
}
