/* matfit — the noise floor of a recording from the data alone.
 *
 * For AR(1) noise of variance σ² and coefficient φ, third differences at
 * lag k have variance σ²·g(φ^k), g(x) = 20 − 30x + 12x² − 2x³; the ratio
 * of lags 2 and 1 gives φ, the lag-1 variance then σ.  Third differences
 * cancel a signal's local slope and curvature, and robust variances (the
 * smallest 98 % of the squares) ignore the few samples at a kink, so both
 * come from the data alone (diagnose/pipeline.c builds its floor on them;
 * model/calibrate.c weights a recording's channels by them). */
#ifndef MATFIT_NOISE_H
#define MATFIT_NOISE_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The noise sd and AR(1) φ of y[0..n) (φ in [−0.5, 0.95]); *sd NAN and
 * *phi 0 when n < 12 or out of memory.  Nothing is kept. */
void mf_noise_ar1(const double *y, size_t n, double *sd, double *phi);
/* The noise sd of y given φ (third differences at lag 1); NAN when
 * n < 12 or out of memory. */
double mf_noise_sd_given_phi(const double *y, size_t n, double phi);

#ifdef __cplusplus
}
#endif

#endif
