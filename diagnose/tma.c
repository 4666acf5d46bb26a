/* The registry of a TMA recording: the segmented expansion of ASTM E831 as
 * the base, and what printed parts add above Tg (include/matfit/diagnose.h).
 * The independent variable is the temperature; regions are in °C. */
#include "matfit/diagnose.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "matfit/tma.h"

enum { T_SHRINK, T_INDENT, T_COUNT };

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
};

struct tma_ctx {
    mf_tma_result *r;
    double *yus;      /* strain in µm/m, the recorded quantity */
};

static int simulate(void *ctx, unsigned mask, const double *p, double *out)
{
    struct tma_ctx *c = ctx;
    const mf_tma_result *r = c->r;
    for (size_t i = 0; i < r->n; i++) {
        double T = r->T[i], e = mf_tma_model_eval(1, p, T);
        size_t q = 5; /* the extras, in registry order */
        if (mask & (1u << T_SHRINK)) {
            e += p[q] / (1 + exp(-(T - p[q + 1]) / 2.0));
            q += 2;
        }
        if ((mask & (1u << T_INDENT)) && T > p[3])
            e += p[q] * (T - p[3]) * (T - p[3]);
        out[i] = 1e6 * e;
    }
    return 0;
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
    model->nmech = T_COUNT;
    model->mech = registry;
    model->simulate = simulate;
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
