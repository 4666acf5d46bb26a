/* matfit — GSL's error handler around the library's work.
 *
 * GSL's default error handler aborts the program on any GSL_ERROR.  Every
 * public matfit entry point that reaches GSL (the fits, the least-squares
 * core, the fit sets, the batch, the actuator model) brackets its work
 * with MF_GUARD_BEGIN / MF_GUARD_END: GSL's handler is off inside, so a
 * GSL failure is a returned status, and the host program's handler (the
 * default or its own) is restored on the way out.  The brackets nest.
 * gsl_set_error_handler is process-wide: a caller that runs matfit in
 * several threads brackets the whole parallel section once from one
 * thread (mf_batch_run does), so the inner brackets only ever save and
 * restore "off".
 */
#ifndef MATFIT_GUARD_H
#define MATFIT_GUARD_H

#include <gsl/gsl_errno.h>

#ifdef __cplusplus
extern "C" {
#endif

#define MF_GUARD_BEGIN gsl_error_handler_t *mf_guard_old_ = gsl_set_error_handler_off()
#define MF_GUARD_END gsl_set_error_handler(mf_guard_old_)

#ifdef __cplusplus
}
#endif

#endif
