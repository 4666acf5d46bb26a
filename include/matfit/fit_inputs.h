/* matfit — what a fit takes from a parameter file: the quantities another
 * test of the batch measured (the resistivity's R(T) and the DSC's Tg for
 * a Joule fit), for the fit set, the diagnosis and a binding alike. */
#ifndef MATFIT_FIT_INPUTS_H
#define MATFIT_FIT_INPUTS_H

#include "matfit/joule.h"
#include "matfit/params.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The Joule fit's inputs from a parameter file: o->resistivity = R(T)
 * copied into *rho when P has 'resistivity', o->tg_C = tg_dsc when it was
 * NAN and P has one.  P and rho are the caller's (rho must outlive o); P
 * may be NULL (nothing is taken).  Cannot fail. */
void mf_joule_options_from_params(mf_joule_options *o, const mf_params *P, mf_quantity *rho);

#ifdef __cplusplus
}
#endif

#endif
