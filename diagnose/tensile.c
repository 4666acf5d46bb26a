/* The registry of a tensile specimen (include/matfit/diagnose.h): the
 * specimen fit's own line (fit/modulus.c: ASTM D638 / ISO 527-1, its toe
 * compensated by Appendix X1) as the base, from the start of the
 * modulus's strain range to twice its end (within the proportional limit),
 * and what a real test adds there.  The independent variable is the strain, the recorded
 * quantity the engineering stress in MPa. */
#include "matfit/diagnose.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "matfit/modulus.h"

enum { S_TOE, S_YIELD, S_SLIP, S_SEAT, S_COUNT };

static const mf_mechanism registry[S_COUNT] = {
    {"residual_toe",
     "the specimen's slack is still being taken up inside the modulus's strain "
     "range, past what the standard's toe compensation (ASTM D638 X1: the "
     "linear part extended to zero stress) removes: the range starts below "
     "its line",
     "preload the specimen before the test, or move the modulus's strain range "
     "above the take-up",
     1, {"toe_width"}, {"1"}, {1e-6}, {0.01}, {1e-6}, {{2e-4}, {5e-4}}, 2, 1,
     0, {0}, 1, 2e-4,
     "apply a small preload before zeroing the strain"},
    {"early_yield",
     "the material yields (or creeps) before the modulus's strain range ends: "
     "past a strain the curve bends below its line, inside the range the "
     "modulus is read on",
     "read the modulus over a lower strain range, or test faster",
     2, {"softening", "strain_at_bend"}, {"1", "1"}, {0, -1}, {1e4, 1}, {0, 0},
     {{10, 0}, {10, 0}, {10, 0}}, 3, 1,
     0, {0, INFINITY}, 1, 5,
     "take the chord range lower (--chord), below where the curve bends"},
    {"grip_slip",
     "the specimen slips in a grip: the strain jumps at one load while the "
     "stress stays, the curve shifted by the slip after it",
     "mark the specimen at the grips and look for a shift after the test, or "
     "tighten the grips",
     2, {"slip", "strain_at_slip"}, {"1", "1"}, {0, -1}, {0.01, 1}, {0, 0},
     {{1e-4, 0}, {3e-4, 0}, {1e-4, 0}}, 3, 1,
     0, {0, INFINITY}, 1, 2e-4,
     "use an extensometer on the gauge section: a slip at the grips is not in "
     "its strain"},
    {"seating_compliance",
     "the load train seats as the load rises (grips, pins, the specimen's "
     "shoulders): a crosshead strain holds an extra compliance that stiffens "
     "away, so the curve starts soft and steepens",
     "measure the strain with an extensometer, or the machine's compliance "
     "with a rigid specimen (--machine-compliance)",
     2, {"seat_compliance", "seat_stress"}, {"1/MPa", "MPa"}, {0, 0.01}, {0.01, 1e4},
     {0, 1}, {{1e-5, 1}, {1e-5, 10}, {1e-4, 3}}, 3, 1,
     0, {0, 5}, 1, 1e-5,
     "use an extensometer, or correct the crosshead for the machine's "
     "compliance"},
};

struct mf_diag_tensile {
    size_t n;
    double *e, *s;         /* strain, stress (MPa) over the window */
    int crosshead;         /* the strain is the crosshead's, uncorrected */
    mf_mechanism reg[S_COUNT];
};

/* stress at apparent strain x of the line E (x - x0) with the mechanisms
 * of mask (extras in registry order, p[2..]); the seating compliance makes
 * the apparent strain x = e + c s0 ln(1 + s/s0), solved for the stress by
 * Newton's method from the line's */
static int simulate(void *ctx, unsigned mask, const double *p, double *out)
{
    const struct mf_diag_tensile *d = ctx;
    double E = p[0], x0 = p[1], w = 0, b = 0, xb = 0, slip = 0, es = 0, c = 0, s0 = 1;
    size_t q = 2;
    if (mask & (1u << S_TOE))
        w = p[q++];
    if (mask & (1u << S_YIELD)) {
        b = p[q++];
        xb = p[q++] - x0; /* the bend's strain, from the line's origin */
    }
    if (mask & (1u << S_SLIP)) {
        slip = p[q++];
        es = p[q++];
    }
    if (mask & (1u << S_SEAT)) {
        c = p[q++];
        s0 = p[q++];
    }
    if (!(E > 0) || ((mask & (1u << S_TOE)) && !(w > 0)) || !(s0 > 0))
        return -1;
    double ds = 1e-3 * (d->e[d->n - 1] - d->e[0]);
    for (size_t i = 0; i < d->n; i++) {
        double x = d->e[i] - x0;
        if (mask & (1u << S_SLIP))
            x -= slip / (1 + exp(-(d->e[i] - es) / fmax(ds, 1e-7)));
        /* the line, taken up over w past the origin (softplus) */
        double xe = x;
        if (w > 0)
            xe = x > 30 * w ? x : w * log1p(exp(x / w));
        double s = E * (xe - b * pow(fmax(xe - xb, 0), 2));
        if (mask & (1u << S_SEAT)) {
            /* x = e + c s0 ln(1 + s/s0), the stress from E e (1 - b e) */
            double sig = fmax(s, 0);
            for (int it = 0; it < 30 && sig > 0; it++) {
                double e = xe - c * s0 * log1p(sig / s0);
                double f = E * (e - b * pow(fmax(e - xb, 0), 2)) - sig;
                double de_ds = -c / (1 + sig / s0);
                double df = E * (1 - 2 * b * fmax(e - xb, 0)) * de_ds - 1;
                double step = f / df;
                sig -= step;
                if (sig < 0)
                    sig = 0;
                if (fabs(step) < 1e-12 * (1 + sig))
                    break;
            }
            s = sig;
        }
        out[i] = s;
        if (!isfinite(s))
            return -1;
    }
    return 0;
}

/* a slip or a seating the strain source allows: a machine's seating needs
 * a crosshead strain (an extensometer on the gauge section does not see
 * it); an early yield that keeps the stress rising over the window */
static int plausible(void *ctx, unsigned mask, const double *p, char *why, size_t cap)
{
    const struct mf_diag_tensile *d = ctx;
    size_t q = 2 + ((mask & (1u << S_TOE)) != 0);
    if ((mask & (1u << S_YIELD)) && 2 * p[q] * fmax(d->e[d->n - 1] - p[q + 1], 0) > 0.9) {
        snprintf(why, cap, "its bend takes the slope to nothing inside the window: a "
                 "yield point, not a bend within the modulus's range");
        return 0;
    }
    if ((mask & (1u << S_SEAT)) && !d->crosshead) {
        snprintf(why, cap, "the strain is an extensometer's: the load train's seating "
                 "is not in it");
        return 0;
    }
    return 1;
}

int mf_diag_tensile_alloc(mf_dataset *ds, mf_diag_tensile **out, mf_diag_model *model,
                          mf_error *err)
{
    *out = NULL; /* on any failure too */
    mf_specimen sp;
    mf_specimen_options so;
    mf_specimen_options_default(&so);
    int rc = mf_specimen_fit(ds, &so, &sp, err);
    if (rc != MF_OK)
        return rc;
    double *e = NULL, *s = NULL;
    size_t n = 0;
    rc = mf_tensile_curve(ds, &e, &s, &n, err);
    if (rc != MF_OK)
        return rc;
    /* the window: the start of the strain range the modulus is read on (a
     * toe the standard's compensation leaves before it does not touch the
     * modulus) to twice its end, within what the fit takes to be linear
     * (its proportional limit: past it a bend is the material's, as the
     * standard says), in the first loading (up to the largest stress) */
    double from = sp.toe_strain + sp.fit_lo;
    double to = sp.toe_strain + fmin(2 * sp.fit_hi, fmax(sp.prop_limit_strain, sp.fit_hi));
    size_t imax = 0;
    for (size_t i = 1; i < n; i++)
        if (s[i] > s[imax])
            imax = i;
    mf_diag_tensile *d = calloc(1, sizeof *d);
    size_t k = 0;
    if (d) {
        d->e = malloc((n ? n : 1) * sizeof *d->e);
        d->s = malloc((n ? n : 1) * sizeof *d->s);
    }
    if (!d || !d->e || !d->s) {
        free(e);
        free(s);
        mf_diag_tensile_free(d);
        return mf_fail(err, MF_ENOMEM, "out of memory");
    }
    for (size_t i = 0; i <= imax && i < n; i++)
        if (e[i] >= from && e[i] <= to) {
            d->e[k] = e[i];
            d->s[k++] = s[i] / 1e6;
        }
    free(e);
    free(s);
    d->n = k;
    if (k < 30) {
        mf_diag_tensile_free(d);
        return mf_fail(err, MF_EINPUT, "%s: %zu points where the modulus's line holds "
                       "(strain %.3g-%.3g); a diagnosis needs at least 30",
                       mf_dataset_path(ds), k, from, to);
    }
    d->crosshead = sp.crosshead_uncorrected;
    memcpy(d->reg, registry, sizeof registry);
    /* a slip's and a bend's starts along the window, a bend's softening
     * one that halves the slope by the window's end from there */
    double span = d->e[k - 1] - d->e[0];
    for (int j = 0; j < 3; j++) {
        d->reg[S_SLIP].starts[j][1] = d->e[0] + (0.25 + 0.25 * j) * span;
        d->reg[S_YIELD].starts[j][1] = d->e[0] + (0.3 + 0.25 * j) * span;
        d->reg[S_YIELD].starts[j][0] = 0.25 / ((0.7 - 0.25 * j) * span);
    }
    d->reg[S_SLIP].lo[1] = d->reg[S_YIELD].lo[1] = d->e[0];
    d->reg[S_SLIP].hi[1] = d->reg[S_YIELD].hi[1] = d->e[k - 1];
    d->reg[S_YIELD].probe[1] = d->e[0] + 0.5 * span;
    memset(model, 0, sizeof *model);
    model->n = k;
    model->t = d->e;
    model->t_unit = "strain";
    model->y = d->s;
    model->unit = "MPa";
    model->nbase = 2;
    double E = sp.modulus_Pa / 1e6;
    model->base[0] = mf_lsq_par_bounded("E", "MPa", E, 1e-3, 1e7);
    model->base[1] = mf_lsq_par("strain_origin", "1", sp.toe_strain - sp.intercept_Pa / 1e6 / E);
    model->nmech = S_COUNT;
    model->mech = d->reg;
    model->simulate = simulate;
    model->plausible = plausible;
    model->ctx = d;
    *out = d;
    return MF_OK;
}

void mf_diag_tensile_free(mf_diag_tensile *d)
{
    if (!d)
        return;
    free(d->e);
    free(d->s);
    free(d);
}

const mf_mechanism *mf_tensile_registry(size_t *n)
{
    *n = S_COUNT;
    return registry;
}
