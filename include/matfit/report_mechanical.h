/* matfit — reports of the mechanical fits (modulus, hyperelastic). */
#ifndef MATFIT_REPORT_MECHANICAL_H
#define MATFIT_REPORT_MECHANICAL_H

#include <jansson.h>
#include <stdio.h>

#include "matfit/hyperelastic.h"
#include "matfit/modulus.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Each fit's text report to out, and its JSON document: a new reference
 * the caller owns (json_decref), NULL when out of memory. */
void mf_report_modulus(FILE *out, const mf_modulus_result *r);
json_t *mf_report_modulus_json(const mf_modulus_result *r);

/* Validation data (may be NULL): per-mode errors of the chosen model on
 * recordings it was not fitted to. */
void mf_report_hyper(FILE *out, const mf_hyper_result *r,
                     const mf_hyper_data *validate);
json_t *mf_report_hyper_json(const mf_hyper_result *r,
                             const mf_hyper_data *validate);
/* The tensile strength of the n recordings pulled to break (nothing for
 * none), and its JSON object {files, strength_Pa, stderr, break_stretch,
 * break_stretch_stderr}. */
void mf_report_hyper_strength(FILE *out, size_t n, double strength_Pa, double se,
                              double stretch, double stretch_se);
json_t *mf_report_hyper_strength_json(size_t n, double strength_Pa, double se, double stretch,
                                      double stretch_se);

#ifdef __cplusplus
}
#endif

#endif
