/* matfit — progress of long work (a batch, a Monte Carlo of 10^5 draws),
 * told to the caller: the library never prints, a front end draws it. */
#ifndef MATFIT_PROGRESS_H
#define MATFIT_PROGRESS_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Called as work advances: done of total steps of what (a static string);
 * from one thread at a time, never with done > total; done == total once
 * at the end.  ctx is the caller's.  It must return quickly and not call
 * back into the work. */
typedef void (*mf_progress_fn)(void *ctx, size_t done, size_t total, const char *what);

#ifdef __cplusplus
}
#endif

#endif
