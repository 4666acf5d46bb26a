/* matfit — thermal expansion by TMA (ASTM E831).
 *
 * Strain ε = ΔL/L₀ against temperature; the coefficient of linear thermal
 * expansion is its slope.  Below and above the glass transition the slopes
 * differ: a segmented fit of two lines meeting at the break — sharp, or
 * smoothly blended (softplus of width w) — chosen by BIC, gives both CTEs
 * with standard errors and Tg by TMA as the intersection of the two lines.
 * The linear ranges (where the blend is negligible) are reported, and the
 * E831 mean coefficients over them are given beside the model slopes. */
#ifndef MATFIT_TMA_H
#define MATFIT_TMA_H

#include "matfit/dataset.h"
#include "matfit/warning.h"
#include "matfit/lsq.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The linear regions a transformation divides a run into, at most. */
#define MF_TMA_MAX_REGIONS 8
/* Above this many rows the segmented fit's multistart search runs on an
 * evenly strided subset of this size, and one local fit on all rows
 * finishes it (linear cost in rows): the least-squares layer's rule. */
#define MF_TMA_SEARCH_ROWS MF_LSQ_SEARCH_ROWS

typedef struct mf_tma_options {
    double break_guess_C; /* NAN: found from the data */
} mf_tma_options;
/* Fills *o with the defaults (break search from the data). */
void mf_tma_options_default(mf_tma_options *o);

typedef struct mf_tma_model {
    int smooth;               /* 0 sharp, 1 blended */
    mf_lsq_param par[5];      /* eps0, cte_below, cte_above, T_break, width */
    mf_lsq_result *lsq;
    double bic;
} mf_tma_model;

typedef struct mf_tma_result {
    size_t n;
    double *T, *eps;          /* data: °C and strain (1) */
    double L0_mm;
    mf_tma_model sharp, blended;
    const mf_tma_model *best; /* by BIC */
    double cte_below, cte_above, se_below, se_above;  /* 1/K */
    double break_C, se_break;
    double width_C;           /* the sampling interval for the sharp model */
    double below_range[2], above_range[2];           /* linear ranges, °C */
    double e831_below, e831_above;                    /* mean CTEs over them */
    double e831_se_below, e831_se_above;
    double rmse_um;
    /* a single straight line, the simpler model the break must beat by
     * ΔBIC ≥ 10 to be a result */
    double bic_line, cte_line;
    /* a contraction on heating (a phase change, shrinkage of residual
     * stress) is not a glass transition: where the strain falls beyond its
     * noise, and the CTE of each linear region around it */
    int transformation;
    double contraction[2];            /* °C, the first contracting run */
    size_t nregions;
    struct mf_tma_region {
        double from, to, cte, se;     /* °C, 1/K */
    } regions[MF_TMA_MAX_REGIONS];
    size_t regions_left_out;          /* beyond MF_TMA_MAX_REGIONS: said */
    double lof_ratio, lof_runs_z;     /* lack of fit (mf_lack_of_fit_eval) */
    mf_warnings warnings;     /* what the data do not support (warning.h) */
    int status;
    char reason[240];
} mf_tma_result;

/* Fits a TMA heating run (ASTM E831); *out is the caller's
 * (mf_tma_result_free), NULL on error with err naming the file. */
int mf_tma_fit(mf_dataset *ds, const mf_tma_options *opt, mf_tma_result **out,
               mf_error *err);
void mf_tma_result_free(mf_tma_result *r);

/* The segmented model at T (p: eps0, below, above, break, width). */
double mf_tma_model_eval(int smooth, const double *p, double T);
/* Its gradient in the five parameters, g[5] (the fit's Jacobian). */
void mf_tma_model_grad(int smooth, const double *p, double T, double *g);

#ifdef __cplusplus
}
#endif

#endif
