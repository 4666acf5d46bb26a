/* matfit — reports of the mechanical fits (modulus, hyperelastic). */
#ifndef MATFIT_REPORT_MECHANICAL_H
#define MATFIT_REPORT_MECHANICAL_H

#include <jansson.h>
#include <stdio.h>

#include "matfit/modulus.h"

void mf_report_modulus(FILE *out, const mf_modulus_result *r);
json_t *mf_report_modulus_json(const mf_modulus_result *r);

#endif
