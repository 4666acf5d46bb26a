/* matfit — the report of a diagnosis. */
#ifndef MATFIT_REPORT_DIAGNOSE_H
#define MATFIT_REPORT_DIAGNOSE_H

#include <jansson.h>
#include <stdio.h>

#include "matfit/diagnose.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Each fit's text report to out, and its JSON document: a new reference
 * the caller owns (json_decref), NULL when out of memory. */
void mf_report_diagnose(FILE *out, const mf_diag_model *m, const mf_diag_result *r);
json_t *mf_report_diagnose_json(const mf_diag_model *m, const mf_diag_result *r);
/* The same for a sample's scans across rates (mf_dsc_rates_fit); paths
 * [R->n] name the scans. */
void mf_report_dsc_rates(FILE *out, const mf_dsc_rates *R, const char *const *paths);
json_t *mf_report_dsc_rates_json(const mf_dsc_rates *R, const char *const *paths);
/* The text of mf_report_dsc_rates, malloc'd (mf_free); NULL when out of
 * memory. */
char *mf_report_dsc_rates_text(const mf_dsc_rates *R, const char *const *paths);

#ifdef __cplusplus
}
#endif

#endif
