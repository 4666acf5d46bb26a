/* The registry of a silicone's uniaxial recording (include/matfit/
 * diagnose.h): the Ogden fit of its first loading (fit/hyperelastic.c) as
 * the base, over every row in the order recorded (the unloading and the
 * reloading branches too), and what an elastomer adds to a hyperelastic
 * model.  The recorded quantity is the nominal stress (MPa); the
 * independent variable the time (s) where the file has it, or can be
 * derived from the crosshead rate and the gauge length, else the row.
 * Branches: M the largest stretch so far, u = (stretch - 1)/(M - 1) the
 * place below it; a row below M has been stretched further before. */
#include "matfit/diagnose.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "matfit/hyperelastic.h"
#include "matfit/ogden.h"
#include "matfit/stats.h"

enum { U_MULLINS, U_HYST, U_SLACK, U_VISCO, U_COUNT };

static const mf_mechanism registry[U_COUNT] = {
    {"mullins_softening",
     "once stretched, the elastomer is softer below the largest stretch it has "
     "seen (filler-rubber bonds broken on the first loading): reloading and "
     "unloading follow a softer curve than the virgin one (Ogden-Roxburgh)",
     "cycle several times to the same stretch: Mullins softening happens on the "
     "first cycle, and the later ones repeat",
     2, {"softening", "sharpness"}, {"1", "1"}, {0, 0.05}, {0.95, 30}, {0, 2},
     {{0.1, 2}, {0.3, 1}, {0.2, 6}}, 3, 0,
     0, {0, 2}, 1, 0.2,
     "precondition the specimen (a few cycles to the largest stretch) before "
     "the test, or record the first cycle and a repeat"},
    {"hysteresis",
     "every unloading lies below its loading (internal friction, the "
     "viscoelastic loss of a filled elastomer), while a reloading returns to "
     "the virgin curve",
     "repeat a cycle at a tenth of the rate: a viscous hysteresis shrinks, a "
     "rate-independent one does not",
     1, {"hysteresis"}, {"1"}, {0}, {0.95}, {0}, {{0.1}, {0.3}}, 2, 0,
     0, {0}, 1, 0.1,
     "record the unloading branch as well as the loading"},
    {"slack",
     "the specimen is slack (or pre-stretched) when the strain is zeroed: the "
     "stretch the machine reports is off by a factor, the stress rising later "
     "(or at once)",
     "preload the specimen to a small force before zeroing the extension",
     1, {"lambda0"}, {"1"}, {0.8}, {1.3}, {1}, {{1.02}, {0.98}}, 2, 0,
     0, {1}, 1, 0.02,
     "zero the extension at a small preload (ASTM D412 allows one)"},
    {"viscoelastic",
     "the stress relaxes with time (quasi-linear viscoelasticity, one Prony "
     "term g, tau): higher on a fast loading than on a slow one, lower on the "
     "unloading, relaxing at a hold",
     "hold at the largest stretch for a minute: a viscoelastic stress relaxes",
     2, {"g", "tau_relax"}, {"1", "s"}, {0, 0.01}, {0.95, 1e4}, {0, 10},
     {{0.1, 3}, {0.1, 30}, {0.1, 300}}, 3, 1,
     0, {0, 10}, 1, 0.1,
     "add a hold, or repeat at another rate"},
};

struct mf_diag_uniaxial {
    size_t n;
    int mode, N;
    double *t, *l, *P;  /* time (or row), stretch, stress (MPa) */
    double *u;          /* the place below the largest stretch so far */
    double p0;          /* MPa: the scale of the asinh the stresses are
                         * compared on (0: the stresses themselves) */
    unsigned char *below, *down; /* below it; on an unloading */
    mf_hyper_result fit;
};

/* The nominal stress for the base (the Ogden terms mu_i MPa, alpha_i) and
 * the mechanisms of mask (extras in registry order); 0, or -1 when p
 * cannot be simulated. */
static int simulate(void *ctx, unsigned mask, const double *p, double *out)
{
    const struct mf_diag_uniaxial *d = ctx;
    double mu[3], al[3];
    for (int k = 0; k < d->N; k++) {
        mu[k] = p[2 * k];
        al[k] = p[2 * k + 1];
    }
    size_t q = (size_t)(2 * d->N);
    double soft = 0, sharp = 1, hyst = 0, l0 = 1, g = 0, tau = 1;
    if (mask & (1u << U_MULLINS)) {
        soft = p[q++];
        sharp = p[q++];
    }
    if (mask & (1u << U_HYST))
        hyst = p[q++];
    if (mask & (1u << U_SLACK))
        l0 = p[q++];
    if (mask & (1u << U_VISCO)) {
        g = p[q++];
        tau = p[q++];
    }
    if (!(l0 > 0) || !(tau > 0))
        return -1;
    double relax = 0, prev = 0;
    for (size_t i = 0; i < d->n; i++) {
        double le = d->l[i] / l0;
        double v = le > 1 ? mf_ogden_stress(d->mode, d->N, mu, al, le) / l0 : 0;
        /* Ogden-Roxburgh's damage on the place below the largest stretch,
         * scaled so that softening is the loss of stress back at stretch 1 */
        if (d->below[i])
            v *= 1 - soft * erf(sharp * (1 - d->u[i])) / erf(sharp);
        if (d->down[i])
            v *= 1 - hyst * (1 - d->u[i]);
        if (mask & (1u << U_VISCO)) {
            /* one Prony term on the elastic stress, exactly for a stress
             * linear over each step (quasi-linear viscoelasticity) */
            double h = i ? d->t[i] - d->t[i - 1] : 0;
            if (h > 0) {
                double e = exp(-h / tau);
                relax = relax * e + (v - prev) * tau / h * (1 - e);
            }
            prev = v;
            v = (1 - g) * v + g * relax;
        }
        out[i] = d->p0 > 0 ? d->p0 * asinh(v / d->p0) : v;
        if (!isfinite(out[i]))
            return -1;
    }
    return 0;
}

/* plausible for a silicone: a small-strain shear modulus of an elastomer,
 * a softening and a loss below all of the stress, a zero within a third */
static int plausible(void *ctx, unsigned mask, const double *p, char *why, size_t cap)
{
    const struct mf_diag_uniaxial *d = ctx;
    double mu0 = 0;
    for (int k = 0; k < d->N; k++)
        mu0 += 0.5 * p[2 * k] * p[2 * k + 1];
    if (!(mu0 > 1e-4 && mu0 < 20)) {
        snprintf(why, cap, "its initial shear modulus %.3g MPa is not an elastomer's "
                 "(1e-4 to 20 MPa)", mu0);
        return 0;
    }
    size_t q = (size_t)(2 * d->N) + 2 * ((mask & (1u << U_MULLINS)) != 0) +
               ((mask & (1u << U_HYST)) != 0) + ((mask & (1u << U_SLACK)) != 0);
    if ((mask & (1u << U_VISCO)) && p[q + 1] > 10 * (d->t[d->n - 1] - d->t[0])) {
        snprintf(why, cap, "its relaxation time %.3g s is ten times the recording's "
                 "length: a stiffness, not a relaxation", p[q + 1]);
        return 0;
    }
    return 1;
}

/* The time of each row: time_s, or the crosshead's rate over the gauge
 * length (rate_mm_per_min, gauge_length_mm or length_mm); 1 when found,
 * 0 (t the row) otherwise. */
static int row_times(mf_dataset *ds, struct mf_diag_uniaxial *d)
{
    if (mf_dataset_has(ds, "time_s")) {
        const double *t = mf_dataset_column(ds, "time_s", NULL);
        int ok = t != NULL;
        for (size_t i = 1; ok && i < d->n; i++)
            ok = t[i] > t[i - 1];
        if (ok) {
            memcpy(d->t, t, d->n * sizeof *t);
            return 1;
        }
    }
    double v = NAN, L = NAN;
    mf_error e = {0};
    if (mf_dataset_meta_number_or(ds, "rate_mm_per_min", NAN, &v, &e) != MF_OK)
        v = NAN;
    if (mf_dataset_meta_number_or(ds, "gauge_length_mm", NAN, &L, &e) != MF_OK || isnan(L))
        if (mf_dataset_meta_number_or(ds, "length_mm", NAN, &L, &e) != MF_OK)
            L = NAN;
    int ok = v > 0 && L > 0;
    d->t[0] = 0;
    for (size_t i = 1; i < d->n; i++)
        d->t[i] = ok ? d->t[i - 1] + fabs(d->l[i] - d->l[i - 1]) * L / (v / 60) + 1e-9
                     : (double)i;
    return ok;
}

/* Where the first loading gives no Ogden fit (a slack's toe, flat at
 * zero, makes every model unstable): the same fit above the toe (stresses
 * past 5 % of the largest) as the base's start, the toe left to the
 * diagnosis.  hd is rewritten; MF_OK or the fit's error. */
static int above_toe(mf_hyper_data *hd, const mf_hyper_options *o, mf_hyper_result *fit,
                     mf_error *err)
{
    double pmax = 0;
    for (size_t i = 0; i < hd->n; i++)
        pmax = fmax(pmax, fabs(hd->stress[i]));
    size_t k = 0;
    for (size_t i = 0; i < hd->n; i++)
        if (fabs(hd->stress[i]) > 0.05 * pmax) {
            hd->stretch[k] = hd->stretch[i];
            hd->stress[k] = hd->stress[i];
            hd->mode[k++] = hd->mode[i];
        }
    hd->n = k;
    for (int m = 0; m < MF_NMODES; m++) {
        hd->count[m] = 0;
        hd->lo[m] = HUGE_VAL;
        hd->hi[m] = -HUGE_VAL;
    }
    for (size_t i = 0; i < k; i++) {
        int m = hd->mode[i];
        hd->count[m]++;
        hd->lo[m] = fmin(hd->lo[m], hd->stretch[i]);
        hd->hi[m] = fmax(hd->hi[m], hd->stretch[i]);
    }
    mf_hyper_result_clear(fit);
    memset(err, 0, sizeof *err);
    return mf_hyper_fit(hd, o, fit, err);
}

int mf_diag_uniaxial_alloc(mf_dataset *ds, mf_diag_uniaxial **out, mf_diag_model *model,
                           mf_error *err)
{
    *out = NULL; /* on any failure too */
    mf_diag_uniaxial *d = calloc(1, sizeof *d);
    if (!d)
        return mf_fail(err, MF_ENOMEM, "out of memory");
    mf_hyper_data hd;
    mf_hyper_data_init(&hd);
    mf_hyper_options ho;
    mf_hyper_options_default(&ho);
    int rc = mf_hyper_data_add(&hd, ds, err);
    if (rc == MF_OK)
        rc = mf_hyper_fit(&hd, &ho, &d->fit, err);
    if (rc != MF_OK && rc != MF_ENOMEM && hd.n)
        rc = above_toe(&hd, &ho, &d->fit, err);
    d->mode = hd.count[MF_EQUIBIAXIAL] ? MF_EQUIBIAXIAL
              : hd.count[MF_PLANAR]    ? MF_PLANAR
                                       : MF_UNIAXIAL;
    mf_hyper_data_free(&hd);
    const mf_hyper_model *b = rc == MF_OK ? &d->fit.ogden[d->fit.best] : NULL;
    if (rc == MF_OK && !b->ok)
        rc = mf_fail(err, MF_EINPUT, "%s: the Ogden fit of the first loading is not a "
                     "result (%s); a diagnosis needs its base", mf_dataset_path(ds), b->note);
    size_t n = mf_dataset_rows(ds);
    const double *l = rc == MF_OK ? mf_dataset_column(ds, "stretch", err) : NULL;
    const double *P = l ? mf_dataset_response(ds, "nominal_stress_MPa", err) : NULL;
    if (rc == MF_OK && !P)
        rc = MF_EINPUT;
    if (rc != MF_OK) {
        mf_diag_uniaxial_free(d);
        return mf_error_at_code(err, mf_dataset_path(ds), rc);
    }
    d->n = n;
    d->N = b->N;
    d->t = malloc(n * sizeof *d->t);
    d->l = malloc(n * sizeof *d->l);
    d->P = malloc(n * sizeof *d->P);
    d->u = malloc(n * sizeof *d->u);
    d->below = malloc(n);
    d->down = malloc(n);
    if (!d->t || !d->l || !d->P || !d->u || !d->below || !d->down) {
        mf_diag_uniaxial_free(d);
        return mf_fail(err, MF_ENOMEM, "out of memory");
    }
    memcpy(d->l, l, n * sizeof *l);
    /* a load cell's scatter is a share of the reading where the Ogden fit
     * found it so (its weighting): the stresses are then compared on
     * p0 asinh(P/p0), which is the stress itself below p0 (2 % of the
     * largest) and its logarithm's scale above, so that the noise is one
     * floor over the recording */
    double pmax = 0;
    for (size_t i = 0; i < n; i++)
        pmax = fmax(pmax, fabs(P[i]));
    d->p0 = d->fit.weight == MF_WEIGHT_RELATIVE ? 0.02 * pmax : 0;
    for (size_t i = 0; i < n; i++)
        d->P[i] = d->p0 > 0 ? d->p0 * asinh(P[i] / d->p0) : P[i];
    int timed = row_times(ds, d);
    /* the branches: the largest stretch so far, a row below it (by more
     * than the stretch's own jitter), and the direction of travel */
    double tol = mf_trend_tolerance(l, n), M = l[0];
    int dir = 1;
    for (size_t i = 0; i < n; i++) {
        M = fmax(M, l[i]);
        d->below[i] = l[i] < M - tol;
        if (i && l[i] < l[i - 1] - tol)
            dir = -1;
        else if (i && l[i] > l[i - 1] + tol)
            dir = 1;
        d->down[i] = dir < 0;
        d->u[i] = M > 1 ? fmin(fmax((l[i] - 1) / (M - 1), 0), 1) : 1;
    }
    memset(model, 0, sizeof *model);
    model->n = n;
    model->t = d->t;
    model->t_unit = timed ? "s" : "row";
    model->y = d->P;
    model->unit = d->p0 > 0 ? "MPa (asinh scale)" : "MPa";
    model->nbase = (size_t)(2 * d->N);
    static const char *const mun[3] = {"mu1", "mu2", "mu3"};
    static const char *const aln[3] = {"alpha1", "alpha2", "alpha3"};
    for (int k = 0; k < d->N; k++) {
        double mu = b->p[2 * k] / 1e6, al = b->p[2 * k + 1];
        /* mu_i alpha_i > 0 (Ogden's convention), the search's box for alpha */
        model->base[2 * k] = al > 0 ? mf_lsq_par_bounded(mun[k], "MPa", mu, 0, HUGE_VAL)
                                    : mf_lsq_par_bounded(mun[k], "MPa", mu, -HUGE_VAL, 0);
        model->base[2 * k + 1] = al > 0 ? mf_lsq_par_bounded(aln[k], "1", al, 0.05, 12)
                                        : mf_lsq_par_bounded(aln[k], "1", al, -12, -0.05);
    }
    /* the viscoelastic term needs the time: without it, not in the registry */
    model->nmech = timed ? U_COUNT : U_VISCO;
    model->mech = registry;
    model->simulate = simulate;
    model->plausible = plausible;
    model->ctx = d;
    *out = d;
    return MF_OK;
}

void mf_diag_uniaxial_free(mf_diag_uniaxial *d)
{
    if (!d)
        return;
    mf_hyper_result_clear(&d->fit);
    free(d->t);
    free(d->l);
    free(d->P);
    free(d->u);
    free(d->below);
    free(d->down);
    free(d);
}

const mf_mechanism *mf_uniaxial_registry(size_t *n)
{
    *n = U_COUNT;
    return registry;
}
