/* matfit — a report written to memory instead of a file: the text a
 * FILE*-writing report makes, as a string for a program (a binding) that
 * has no FILE*. */
#ifndef MATFIT_MEMTEXT_H
#define MATFIT_MEMTEXT_H

#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

/* What write(fp, ctx) writes, as a malloc'd string (mf_free); NULL when
 * out of memory. */
char *mf_memtext(void (*write)(FILE *fp, const void *ctx), const void *ctx);

#ifdef __cplusplus
}
#endif

#endif
