/* matfit — reports of the electrical and Joule-heating fits. */
#ifndef MATFIT_REPORT_ELECTRICAL_H
#define MATFIT_REPORT_ELECTRICAL_H

#include <jansson.h>
#include <stdio.h>

#include "matfit/joule.h"
#include "matfit/resistivity.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Each fit's text report to out, and its JSON document: a new reference
 * the caller owns (json_decref), NULL when out of memory. */
void mf_report_resistivity(FILE *out, const mf_resistivity_result *r);
json_t *mf_report_resistivity_json(const mf_resistivity_result *r);

void mf_report_joule(FILE *out, const mf_joule_result *r);
json_t *mf_report_joule_json(const mf_joule_result *r);

#ifdef __cplusplus
}
#endif

#endif
