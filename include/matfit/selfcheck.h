/* matfit — the least-squares core against the NIST StRD certified values,
 * as a verdict: `matfit strd` and a binding get the same document.
 */
#ifndef MATFIT_SELFCHECK_H
#define MATFIT_SELFCHECK_H

#include <jansson.h>

#include "matfit/error.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Fits the StRD problem in path (shared/external/nist/) from its certified
 * start 1, 2, or both (start 0) and judges each fit against the certified
 * parameters, standard deviations and residual sum of squares, as
 * significant digits (NIST's LRE): ok when the fit converged and every
 * parameter agrees to min_digits.  *out: a new array of {problem,
 * difficulty, start, ok, lre_parameters, lre_stderr, lre_rss, nfev,
 * reason, fit}; *all_ok whether every start was ok.  MF_OK (whatever the
 * verdict), or MF_EINPUT/MF_ENOMEM with err naming the file and *out NULL
 * when the problem cannot be read. */
int mf_strd_check(const char *path, int start, double min_digits, json_t **out, int *all_ok,
                  mf_error *err);

#ifdef __cplusplus
}
#endif

#endif
