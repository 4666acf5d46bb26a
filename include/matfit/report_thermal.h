/* matfit — reports of the thermal-analysis fits (DSC, TMA). */
#ifndef MATFIT_REPORT_THERMAL_H
#define MATFIT_REPORT_THERMAL_H

#include <jansson.h>
#include <stdio.h>

#include "matfit/dsc.h"
#include "matfit/tma.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Each fit's text report to out, and its JSON document: a new reference
 * the caller owns (json_decref), NULL when out of memory. */
void mf_report_dsc(FILE *out, const mf_dsc_result *r);
json_t *mf_report_dsc_json(const mf_dsc_result *r);

void mf_report_tma(FILE *out, const mf_tma_result *r);
json_t *mf_report_tma_json(const mf_tma_result *r);

#ifdef __cplusplus
}
#endif

#endif
