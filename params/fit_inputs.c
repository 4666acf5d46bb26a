/* What a fit takes from a parameter file (include/matfit/fit_inputs.h):
 * the quantities another test measured that a fit of this one needs, in
 * the params room so that the fit set and the diagnosis both reach them
 * from below. */
#include "matfit/fit_inputs.h"

#include <math.h>

void mf_joule_options_from_params(mf_joule_options *o, const mf_params *P, mf_quantity *rho)
{
    mf_quantity q;
    if (!P)
        return;
    if (mf_params_get(P, "resistivity", rho, NULL) == MF_OK)
        o->resistivity = rho;
    if (!isfinite(o->tg_C) && mf_params_get(P, "tg_dsc", &q, NULL) == MF_OK)
        o->tg_C = q.value;
}
