/* matfit — a whole input file in memory, for the readers that parse from a
 * buffer (raw files, parameter files). */
#ifndef MATFIT_SLURP_H
#define MATFIT_SLURP_H

#include <stddef.h>
#include <stdio.h>
#include "matfit/error.h"

/* Reads fp to its end into a new buffer (*buf, freed by the caller), *len
 * bytes.  size_hint: the file's size when known (0: unknown, e.g. a pipe;
 * the buffer then grows as the data come).  path names the file in
 * messages. */
int mf_slurp(FILE *fp, const char *path, size_t size_hint, char **buf, size_t *len,
             mf_error *err);

#endif
