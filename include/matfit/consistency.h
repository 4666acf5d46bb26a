/* matfit — do the batch's tests agree?  The same property measured by two
 * tests of one parameter file, each pair with its difference, the
 * combined standard uncertainty, an allowance for what the two methods
 * measure differently, and a verdict:
 *
 *   Tg by DSC (ISO 11357-2 midpoint), by TMA (ASTM E831 intersection) and
 *     by the E(T) transition (the fitted form's midpoint): allowance 5 K
 *     between DSC and TMA, 10 K against the mechanical transition;
 *   the Joule recordings' lumped c against the DSC's cp averaged over the
 *     recordings' temperatures: allowance 10 % (the lumped C holds the
 *     leads and the thermocouple as well);
 *   the resistance test's resistivity at 25 degC against the Joule
 *     recordings' V/I: allowance 5 % (contacts).
 *
 * agree: |difference| <= 2·u_c + allowance (k = 2 on the combined
 * standard uncertainty u_c = sqrt(u_a² + u_b²); a missing uncertainty
 * counts 0).  A pair whose quantities the file lacks is not listed. */
#ifndef MATFIT_CONSISTENCY_H
#define MATFIT_CONSISTENCY_H

#include <jansson.h>

#include "matfit/params.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The pairs P allows: [{property, a, b, value_a, value_b, unit, difference,
 * u_combined, allowance, agree}] (a new reference; NULL when out of
 * memory); *disagree (may be NULL) the pairs that do not agree. */
json_t *mf_consistency_json(const mf_params *P, size_t *disagree);

#ifdef __cplusplus
}
#endif

#endif
