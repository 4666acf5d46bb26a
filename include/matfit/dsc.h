/* matfit — differential scanning calorimetry of a heating scan.
 *
 * The heat flow is normalised to W/g with exothermic positive (from the
 * `exo` metadata, so either instrument convention works).  Events are found
 * where the smoothed derivative leaves its robust background by more than
 * its noise, and classified: a one-sided change of level is a step (the
 * glass transition), a departure that returns is a peak.
 *   Glass transition, ASTM E1356 / ISO 11357-2: straight baselines before
 *   and after, the tangent at the inflection, extrapolated onset and end,
 *   midpoint at half the step height between the extrapolated baselines,
 *   Δcp = step height / (mass × rate), on a fit of two lines joined by a
 *   logistic step to the data around the transition.
 *   Peaks, ISO 11357-3: extrapolated onset and end (tangents at the edge
 *   inflections against the baseline), peak temperature, enthalpy by
 *   integration over a linear baseline, or a sigmoidal one where the heat
 *   capacity differs across the event; overlapping peaks are separated by a
 *   fit of bi-Gaussian components.
 * Crystallinity Xc = (ΔHm − ΔHcc) / (w·ΔH°), w the polymer mass fraction. */
#ifndef MATFIT_DSC_H
#define MATFIT_DSC_H

#include "matfit/dataset.h"
#include "matfit/warning.h"
#include "matfit/lsq.h"

#ifdef __cplusplus
extern "C" {
#endif

#define MF_DSC_MAX_EVENTS 16
/* The overlapping peaks one event is separated into, at most. */
#define MF_DSC_MAX_COMPONENTS 8

typedef struct mf_dsc_options {
    double filler_fraction; /* mass fraction of filler (carbon); NAN (the
                             * default): the file's 'filler_fraction'
                             * metadata, else 0 (unfilled), said */
    double dh100;           /* J/g of 100 % crystalline polymer, default 93 */
    int dh100_set;          /* dh100 given (not PLA's default): no warning */
    double threshold;       /* detection threshold in noise sd, default 6 */
    double tg_before[2];    /* baseline ranges for Tg (NAN: from the data) */
    double tg_after[2];
} mf_dsc_options;
/* Fills *o with the defaults (the file's filler fraction, PLA's dH100,
 * threshold 6). */
void mf_dsc_options_default(mf_dsc_options *o);

typedef struct mf_dsc_tg {
    int found;
    double onset, midpoint, inflection, end;     /* °C */
    double se_onset, se_midpoint, se_inflection, se_end;
    double delta_cp, se_delta_cp;                /* J/(g·K) */
    /* the construction, in W/g against °C: y = a + b·T */
    double before[2], after[2], tangent[2];
    double before_range[2], after_range[2];
    double step_par[6];  /* the fitted step (form "step" in W/g) */
} mf_dsc_tg;

typedef struct mf_dsc_event {
    int exo;                   /* 1 exotherm, 0 endotherm */
    double onset, peak, end;   /* °C */
    double enthalpy, se_enthalpy;  /* J/g, a positive magnitude */
    double from, to;           /* integration limits, °C */
    int sigmoidal;             /* baseline kind */
    int component;             /* > 0: separated from an overlap (1, 2, ...) */
    double base_before[2], base_after[2]; /* baseline lines, W/g = a + b·T */
} mf_dsc_event;

typedef struct mf_dsc_result {
    size_t n;
    double *T, *y, *ys, *dy;  /* °C, W/g exo-up, smoothed, its derivative */
    double *baseline;         /* W/g: the baseline each event was integrated
                               * against, NAN outside the events */
    double mass_mg, rate_K_s, noise;
    int exo_up;
    int cooling;              /* a cooling scan (read from low to high
                               * temperature): its exotherms crystallise
                               * from the melt, Xc = (dHc - dHm)/(w dH100) */
    mf_dsc_tg tg;
    size_t nevents;
    mf_dsc_event events[MF_DSC_MAX_EVENTS];
    /* crystallinity */
    double dhm, dhcc, xc, filler_fraction, dh100;
    const char *filler_source; /* "--filler-fraction", "metadata
                                * filler_fraction" or "not stated: unfilled
                                * assumed" (static) */
    /* cp(T) in J/(kg·K): form "step" over the baseline regions */
    double cp_par[6], cp_se[6], cp_range[2];
    double cp_cov[36];        /* the parameters' covariance, row-major */
    int has_cp;
    char notes[256];
    int xc_invalid;           /* crystallinity outside [0, 1]: not a result */
    char impossible[640];     /* a value no material gives (an event's
                               * enthalpy per gram): the analysis is not a
                               * result, and this says why; "" otherwise */
    mf_warnings warnings;     /* what the data do not support (warning.h) */
} mf_dsc_result;

/* Analyses a DSC heating or cooling scan; *out is the caller's (mf_dsc_result_free),
 * NULL on error with err naming the file. */
int mf_dsc_fit(mf_dataset *ds, const mf_dsc_options *opt, mf_dsc_result **out,
               mf_error *err);
/* Frees a result of mf_dsc_fit and what it owns; NULL is allowed. */
void mf_dsc_result_free(mf_dsc_result *r);

#ifdef __cplusplus
}
#endif

#endif
