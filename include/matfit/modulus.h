/* matfit — Young's modulus of tensile specimens, and E(T) through the glass
 * transition.
 *
 * Per specimen (stress and strain, or force and extension with the
 * geometry): ISO 527-1 chord modulus, the least-squares slope between
 * 0.05 % and 0.25 % strain (default); or `regression` / `tangent` over the
 * linear region below the proportional limit found from the data.  Where
 * the chord is too noisy to mean anything (relative standard error above
 * 1 %, as on soft curves above Tg), the specimen falls back to the
 * regression over its linear region and says so.  A toe
 * (slack at the start) is compensated as ASTM D638 Appendix X1 says: the
 * steepest linear part extended to zero stress defines the strain origin.
 *
 * Grouped by temperature: mean, sd, n, and outliers flagged by Grubbs'
 * two-sided test (α = 0.05), never dropped silently.
 *
 * E(T) is fitted in log E to all specimens: the four-parameter
 * log-logistic model (default), Mahieux–Reifsnider (Weibull) and Gibson
 * (tanh), compared by AICc with Akaike weights. */
#ifndef MATFIT_MODULUS_H
#define MATFIT_MODULUS_H

#include "matfit/dataset.h"
#include "matfit/warning.h"
#include "matfit/lsq.h"

#ifdef __cplusplus
extern "C" {
#endif

enum mf_modulus_method {
    MF_MODULUS_CHORD = 0,
    MF_MODULUS_REGRESSION,
    MF_MODULUS_TANGENT
};

typedef struct mf_specimen_options {
    int method;
    double chord_lo, chord_hi; /* strain, default 0.0005 and 0.0025 */
    int toe;                   /* -1 auto (default), 0 off, 1 on */
} mf_specimen_options;
/* Fills *o with the defaults (ISO 527-1 chord 0.05-0.25 %, toe auto). */
void mf_specimen_options_default(mf_specimen_options *o);

typedef struct mf_specimen {
    char file[512];
    double temperature_C;
    double modulus_Pa, se_Pa;
    double prop_limit_strain;  /* end of the linear region */
    double prop_limit_MPa;
    double toe_strain;         /* strain offset removed (0 without toe) */
    double r2;                 /* of the modulus fit */
    size_t npoints;            /* in the modulus fit */
    double fit_lo, fit_hi;     /* its strain range (after toe correction) */
    double intercept_Pa;       /* of the fitted line, stress = a + E·strain */
    int method;                /* the method used */
    char method_note[96];      /* why, where the chord fell back */
    char material[64];         /* metadata material (and /group), "" if none:
                                * specimens group by it and by temperature */
    double strength_Pa;        /* tensile strength: the maximum stress */
    double strain_at_strength; /* engineering strain there */
    char loading_note[160];    /* what of the recording the modulus used:
                                * the first loading, the part before the
                                * extensometer came off, the compliance
                                * correction ("" when all of it, as given) */
    char strain_source[128];   /* where the strain came from: the file's
                                * strain column, or the crosshead (with or
                                * without the machine's compliance) */
    int crosshead_uncorrected; /* strain from the crosshead and no machine
                                * compliance given: E is low by the
                                * machine's share of the deflection */
    double gauge_length_mm, area_mm2; /* NAN where the file has none */
    int lack_of_fit;           /* the line, from its range's start to twice
                                * its end (within the proportional limit),
                                * leaves structured residuals above the
                                * noise (mf_lack_of_fit) */
    char lof_note[200];        /* what, "" when none */
} mf_specimen;

/* The loading curve of a tensile recording: strain and engineering stress
 * (Pa), from strain/stress_MPa or from force/extension and the geometry.
 * A crosshead extension is corrected for the machine's compliance when the
 * metadata give machine_stiffness_N_per_mm (x − F/K) or machine_compliance
 * (a file of force and machine displacement, read like any export,
 * interpolated; a relative path is taken from the recording's folder).
 * Allocates both arrays; the caller frees them; MF_EINPUT with a located
 * message on a bad compliance table. */
int mf_tensile_curve(mf_dataset *ds, double **strain, double **stress_Pa,
                     size_t *n, mf_error *err);

/* One specimen's modulus, strength and strain at maximum into the
 * caller's *out (nothing allocated); on error err names the file. */
int mf_specimen_fit(mf_dataset *ds, const mf_specimen_options *o,
                    mf_specimen *out, mf_error *err);

#define MF_NO_OUTLIER ((size_t)-1)

typedef struct mf_temp_group {
    char material[64];    /* of its specimens */
    double temperature_C;
    size_t n;
    double mean_Pa, sd_Pa;
    size_t first;         /* index of its first specimen (sorted by T) */
    size_t outlier;       /* the member Grubbs flags (index in the group;
                           * one at most), MF_NO_OUTLIER when none */
    double grubbs_G, grubbs_crit;
} mf_temp_group;

#define MF_ET_MODELS 3

typedef struct mf_et_model {
    const char *name;   /* form name: log_logistic, weibull, tanh */
    mf_lsq_param par[4];
    mf_lsq_result *lsq;
    double aicc, weight, rmse_log;
    int ok;
} mf_et_model;

typedef struct mf_modulus_result {
    size_t n;
    mf_specimen *spec;         /* sorted by temperature */
    size_t ngroups;
    mf_temp_group *groups;
    size_t nmaterials;         /* distinct materials among the specimens */
    int fitted;                /* E(T) fitted (needs >= 5 temperatures of
                                * one material) */
    mf_et_model models[MF_ET_MODELS];
    int best;                  /* index by AICc */
    double room_C, tg_C;
    double E_room, se_E_room, E_max_T, T_max, reduction;
    double ratio_tg;           /* E(Tg)/E(room) */
    double onset_C;            /* E1640-style onset of the drop */
    double et_chi2_red;        /* the E(T) model's misses at the test
                                * temperatures over their own scatter */
    mf_warnings warnings;     /* what the data do not support (warning.h) */
} mf_modulus_result;

/* Fits E(T) to the specimens (copied); tg_C may be NAN (then 55). */
int mf_modulus_fit(const mf_specimen *spec, size_t n, double room_C,
                   double tg_C, mf_modulus_result **out, mf_error *err);
void mf_modulus_result_free(mf_modulus_result *r);

/* The machine's compliance from a gauge-length series (ASTM D638's
 * compliance note; ISO 527-1 sec. 5.1.5): for specimens whose strain came
 * from an uncorrected crosshead, at the one temperature with the most of
 * them, the apparent compliance L/(A*E_app) = L/(A*E) + C is a line in
 * L/A whose intercept is the machine's C (mm/N) and whose slope is 1/E.
 * MF_OK with *C, *se_C (mm/N), *E_Pa, *T_C (the temperature used); MF_EINPUT
 * when fewer than three such specimens or fewer than two gauge lengths
 * (or cross-sections) allow it. */
int mf_machine_compliance_estimate(const mf_specimen *spec, size_t n, double *C,
                                   double *se_C, double *E_Pa, double *T_C);

/* Grubbs' critical value for n values at two-sided α. */
double mf_grubbs_critical(size_t n, double alpha);



#ifdef __cplusplus
}
#endif

#endif
