/* matfit — the CI gate: a new batch's parameter file against a reference
 * with tolerances per quantity (docs/tolerances.json is the default file
 * and documents the format).  The library makes the whole decision — the
 * limits, the functions sampled across the reference's range, the
 * material, the missing and extra quantities, the warnings — so a C or
 * Python caller gets what `matfit check` prints.
 */
#ifndef MATFIT_CHECK_H
#define MATFIT_CHECK_H

#include <jansson.h>
#include <stddef.h>

#include "matfit/error.h"
#include "matfit/params.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A tolerance file from memory (name stands for it in messages): a JSON
 * object with an optional "default" tolerance and "quantities" {name:
 * tolerance}, each tolerance an object of "relative", "absolute" and
 * "sigma" (non-negative numbers; the largest limit applies) and an
 * optional "comment".  *out is a new reference (json_decref); MF_EINPUT
 * with err naming the file, the key and what was expected. */
int mf_tolerances_parse(const char *name, const char *buf, size_t len, json_t **out,
                        mf_error *err);
/* The same from a regular file of bounded size (matfit/slurp.h). */
int mf_tolerances_read(const char *path, json_t **out, mf_error *err);

/* The gate's document (a new reference; NULL when out of memory):
 * {"new", "reference", "failures", "pass", "rows": [{quantity, at,
 * reference, new, difference, limit, unit, result}], "warnings": [...]}.
 * A scalar is compared once, a function at five points across the
 * reference's fitted range; |new - ref| <= the tolerance's limit (10 % of
 * the reference where neither the quantity nor "default" has one) passes;
 * another material, an empty reference, a quantity missing on either side
 * or one that cannot be evaluated fails.  fail_on_warning: a warning the
 * new file carries fails too.  new_name, ref_name: the files, as said. */
json_t *mf_check_json(const mf_params *N, const mf_params *R, const json_t *tolerances,
                      int fail_on_warning, const char *new_name, const char *ref_name);

#ifdef __cplusplus
}
#endif

#endif
