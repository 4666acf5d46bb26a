/* matfit — material cards for finite-element solvers from a parameter file.
 *
 * CalculiX and Abaqus write the Ogden energy as Σ 2μᵢ/αᵢ² (λ₁^αᵢ + … − 3):
 * their μᵢ is αᵢμᵢ/2 of Ogden's (docs/PARAMS.md).  ANSYS keeps Ogden's
 * μᵢ/αᵢ.  Compressibility D₁ = 2/K from a stated bulk modulus (CalculiX
 * silently replaces D₁ = 0 with K = 20 μ₀).  The CTE is written as the
 * secant coefficient about the reference temperature ZERO, which is what
 * *EXPANSION (and ANSYS ALPX with REFT) expect, from the TMA's two tangent
 * coefficients meeting at the break. */
#ifndef MATFIT_EXPORT_H
#define MATFIT_EXPORT_H

#include <stdio.h>

#include "matfit/error.h"
#include "matfit/params.h"

#ifdef __cplusplus
extern "C" {
#endif

enum mf_fe_format { MF_FE_CALCULIX = 0, MF_FE_ABAQUS, MF_FE_ANSYS };

typedef struct mf_export_options {
    int format;
    double poisson;      /* of the CPLA, default 0.35 */
    double bulk_factor;  /* silicone K = factor·μ₀, default 1000 */
    double zero_C;       /* expansion reference, NAN: the TMA's start */
    int points;          /* temperature table rows, default 12 */
} mf_export_options;
/* Fills *o with the defaults. */
void mf_export_options_default(mf_export_options *o);
/* Sets an option by its name on the command line: "format" (calculix,
 * abaqus, ansys), "poisson" (in (-1, 0.5)), "bulk-factor" (> 0), "zero"
 * (-273.15 to 1e4 degC), "points" (2 to 1000).  MF_EINVAL with err saying
 * what the option takes, *o unchanged. */
int mf_export_options_set(mf_export_options *o, const char *name, const char *value,
                          mf_error *err);
/* For a binding: options with the defaults (mf_export_options_free; NULL
 * when out of memory). */
mf_export_options *mf_export_options_alloc(void);
void mf_export_options_free(mf_export_options *o);

/* Writes the material cards of P to out; refuses (MF_EINPUT, nothing
 * written) a quantity that cannot be evaluated or is not positive. */
int mf_export_cards(FILE *out, const mf_params *P, const mf_export_options *o,
                    mf_error *err);
/* The same as text, malloc'd, the caller's (mf_free) in *text; on failure
 * *text NULL and err set as mf_export_cards's. */
int mf_export_cards_text(const mf_params *P, const mf_export_options *o, char **text,
                         mf_error *err);

/* The total thermal strain of the TMA's two lines from zero_C to T, and
 * the secant coefficient the cards carry. */
double mf_export_thermal_strain(const mf_params *P, double zero_C, double T);

#ifdef __cplusplus
}
#endif

#endif
