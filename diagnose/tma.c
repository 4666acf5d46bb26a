/* The registry of a TMA recording: the segmented expansion of ASTM E831 as
 * the base, and what printed parts add (include/matfit/diagnose.h): above
 * Tg a shrinkage, an indentation, a cold crystallisation; at the start the
 * probe's seating.  A specimen's lag behind the sensor shows in one
 * heating run only at its start, as a seating does: it is told across
 * rates, not here.
 * The independent variable is the temperature; regions are in °C. */
#include "matfit/diagnose.h"
#include "internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "matfit/tma.h"

enum { T_SHRINK, T_INDENT, T_CC, T_SEAT, T_COUNT };

static const mf_mechanism registry[T_COUNT] = {
    {"residual_stress_shrinkage",
     "a printed part shrinks above Tg as the orientation frozen in by the "
     "nozzle relaxes, pulling the expansion below the two lines",
     "anneal the specimen above Tg and repeat the run: an annealed part does "
     "not shrink again",
     2, {"shrinkage", "T_shrink"}, {"1", "degC"}, {-0.02, 20}, {0, 150},
     {0, 60}, {{-1e-3, 60}, {-3e-3, 70}, {-1e-3, 50}}, 3, 1,
     0, {0, INFINITY}, -1, 1e-3,
     "run further above Tg, where the relaxation completes"},
    {"probe_indentation",
     "the probe's load indents the softened specimen above Tg, a contraction "
     "growing with the temperature past the transition",
     "repeat the run with a smaller probe force, or a wider probe",
     1, {"indentation"}, {"1/K^2"}, {-1e-4}, {0}, {0}, {{-1e-6}, {-1e-5}}, 2, 0,
     0, {0}, -1, 1e-7,
     "run further above Tg, or with a larger probe force, to make the "
     "indentation grow"},
    {"cold_crystallisation",
     "the amorphous part crystallises once it is mobile, well above Tg: the "
     "specimen densifies, a contraction of its own past the transition",
     "run a DSC of the same part: a cold-crystallisation exotherm at the same "
     "temperature; or anneal the specimen and repeat",
     3, {"densification", "T_cc", "w_cc"}, {"1", "degC", "K"}, {-0.05, 20, 1},
     {0, 300, 10}, {0, 100, 5}, {{-1e-3, 90, 5}, {-1e-3, 100, 5}, {-1e-3, 110, 5}}, 3, 1,
     0, {0, 100, 5}, -1, 1e-3,
     "run to 40 K past Tg, where a cold crystallisation shows"},
    {"probe_seating",
     "the probe settles onto the specimen as the run starts (an uneven face, "
     "a burr): the dimension changes fast at first, then follows the "
     "expansion",
     "polish the specimen's faces flat and parallel, or preload the probe and "
     "hold before the ramp",
     2, {"seating", "w_seat"}, {"1", "K"}, {-0.01, 0.2}, {0.01, 30}, {0, 3},
     {{-1e-4, 2}, {1e-4, 2}, {-1e-4, 8}}, 3, 1,
     0, {0, 3}, -1, 1e-4,
     "hold at the start temperature before the ramp until the reading settles"},
};

struct tma_ctx {
    mf_tma_result *r;
    double *yus;      /* strain in µm/m, the recorded quantity */
    mf_mechanism reg[T_COUNT]; /* this run's: temperatures from its Tg */
};

/* The strain (µm/m) of the base (the blended segmented model, p[0..4])
 * and the mechanisms of mask at every row; 0, or -1 when p cannot be
 * simulated. */
static int simulate(void *ctx, unsigned mask, const double *p, double *out)
{
    struct tma_ctx *c = ctx;
    const mf_tma_result *r = c->r;
    size_t q = 5; /* the extras, in registry order */
    double sh = 0, Tsh = 0, ind = 0, cc = 0, Tcc = 0, wcc = 1, seat = 0, ws = 1;
    if (mask & (1u << T_SHRINK)) {
        sh = p[q++];
        Tsh = p[q++];
    }
    if (mask & (1u << T_INDENT))
        ind = p[q++];
    if (mask & (1u << T_CC)) {
        cc = p[q++];
        Tcc = p[q++];
        wcc = p[q++];
    }
    if (mask & (1u << T_SEAT)) {
        seat = p[q++];
        ws = p[q++];
    }
    if (!(wcc > 0) || !(ws > 0))
        return -1;
    for (size_t i = 0; i < r->n; i++) {
        double T = r->T[i], e = mf_tma_model_eval(1, p, T);
        if (mask & (1u << T_SHRINK))
            e += sh / (1 + exp(-(T - Tsh) / 2.0));
        if ((mask & (1u << T_INDENT)) && T > p[3])
            e += ind * (T - p[3]) * (T - p[3]);
        if (mask & (1u << T_CC))
            e += cc / (1 + exp(-(T - Tcc) / wcc));
        if (mask & (1u << T_SEAT))
            e += seat * (1 - exp(-(T - r->T[0]) / ws));
        out[i] = 1e6 * e;
        if (!isfinite(out[i]))
            return -1;
    }
    return 0;
}

/* plausible for a printed part: a shrinkage as the orientation relaxes,
 * from Tg on (within 25 K of it); a cold crystallisation once the chains
 * are mobile, 10 K past Tg or more, and complete within the run (two of
 * its widths past its centre) */
static int plausible(void *ctx, unsigned mask, const double *p, char *why, size_t cap)
{
    const struct tma_ctx *c = ctx;
    double Tmax = c->r->T[c->r->n - 1];
    size_t q = 5;
    if (mask & (1u << T_SHRINK)) {
        if (p[q + 1] < p[3] - 10 || p[q + 1] > p[3] + 25) {
            snprintf(why, cap, "its shrinkage is centred at %.4g degC, %.3g K from Tg: "
                     "an orientation relaxes from Tg on", p[q + 1], p[q + 1] - p[3]);
            return 0;
        }
        q += 2;
    }
    q += (mask & (1u << T_INDENT)) != 0;
    if (mask & (1u << T_CC)) {
        if (p[q + 1] < p[3] + 10) {
            snprintf(why, cap, "its densification is centred at %.4g degC, less than 10 K "
                     "past Tg: a crystallisation needs mobile chains", p[q + 1]);
            return 0;
        }
        if (p[q + 1] + 2 * p[q + 2] > Tmax) {
            snprintf(why, cap, "its densification would still be going on at the run's "
                     "end (%.4g degC): a contraction that grows to the end is not a "
                     "crystallisation seen whole", Tmax);
            return 0;
        }
        q += 3;
    }
    return 1;
}

struct mf_diag_tma {
    struct tma_ctx c;
};

int mf_diag_tma_alloc(mf_dataset *ds, mf_diag_tma **out, mf_diag_model *model,
                      mf_error *err)
{
    *out = NULL; /* on any failure too */
    mf_diag_tma *t = calloc(1, sizeof *t);
    if (!t)
        return mf_fail(err, MF_ENOMEM, "out of memory");
    int rc = mf_tma_fit(ds, NULL, &t->c.r, err);
    if (rc != MF_OK) {
        free(t);
        return rc;
    }
    mf_tma_result *r = t->c.r;
    t->c.yus = malloc(r->n * sizeof *t->c.yus);
    if (!t->c.yus) {
        mf_diag_tma_free(t);
        return mf_fail(err, MF_ENOMEM, "out of memory");
    }
    for (size_t i = 0; i < r->n; i++)
        t->c.yus[i] = 1e6 * r->eps[i];
    memset(model, 0, sizeof *model);
    model->n = r->n;
    model->t = r->T;
    model->y = t->c.yus;
    model->unit = "um/m";
    model->t_unit = "degC";
    model->nbase = 5;
    /* the base: the blended segmented model, from its own fit */
    for (int k = 0; k < 5; k++) {
        model->base[k] = r->blended.par[k];
        model->base[k].value = r->blended.lsq->value[k];
        model->base[k].fixed = 0;
    }
    /* this run's registry: a crystallisation's starts and probe past its Tg */
    memcpy(t->c.reg, registry, sizeof registry);
    double Tg = r->blended.lsq->value[3], Tmax = r->T[r->n - 1];
    mf_mechanism *cc = &t->c.reg[T_CC];
    for (int k = 0; k < 3; k++)
        cc->starts[k][1] = fmin(Tg + 20 + 10 * k, Tmax - 2);
    cc->probe[1] = fmin(Tg + 30, Tmax - 5);
    model->nmech = T_COUNT;
    model->mech = t->c.reg;
    model->simulate = simulate;
    model->plausible = plausible;
    model->ctx = &t->c;
    *out = t;
    return MF_OK;
}

void mf_diag_tma_free(mf_diag_tma *t)
{
    if (!t)
        return;
    mf_tma_result_free(t->c.r);
    free(t->c.yus);
    free(t);
}

const mf_mechanism *mf_tma_registry(size_t *n)
{
    *n = T_COUNT;
    return registry;
}
