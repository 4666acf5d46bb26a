/* matfit — allocation of arrays of megabytes (columns, whole files). */
#ifndef MATFIT_BIGALLOC_H
#define MATFIT_BIGALLOC_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* realloc(p, n), the result (the caller's, freed by free) backed by huge
 * pages where the system offers them (mf_big_advise); NULL as realloc. */
void *mf_big_realloc(void *p, size_t n);
/* Asks that the n bytes at p be backed by huge pages: only advice, for a
 * block of at least 4 MB; nothing happens elsewhere or when refused. */
void mf_big_advise(void *p, size_t n);

#ifdef __cplusplus
}
#endif

#endif
