/* matfit — a whole input file in memory, for the readers that parse from a
 * buffer (raw files, parameter files). */
#ifndef MATFIT_SLURP_H
#define MATFIT_SLURP_H

#include <stddef.h>
#include <stdio.h>
#include "matfit/error.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Reads fp to its end into a new buffer (*buf, freed by the caller), *len
 * bytes.  size_hint: the file's size when known (0: unknown, e.g. a pipe;
 * the buffer then grows as the data come).  path names the file in
 * messages. */
int mf_slurp(FILE *fp, const char *path, size_t size_hint, char **buf, size_t *len,
             mf_error *err);

/* MF_EIO: the regular file `path`, `was` bytes when opened, gave `read`
 * (an instrument rewriting it): the message says to read it again. */
int mf_slurp_changed(const char *path, size_t was, size_t read, mf_error *err);

/* The largest JSON input (a parameter file, a geometry, a tolerance file)
 * read unless the caller says otherwise (MATFIT_MAX_BYTES in the
 * environment raises it). */
#define MF_JSON_MAX_BYTES ((size_t)64 << 20)

/* A whole regular file: refused before it is opened when it is a folder, a
 * FIFO, a socket or a device (a FIFO would block, /dev/zero never end), or
 * larger than max_bytes (0: MF_JSON_MAX_BYTES; the message says how to
 * raise it); a file whose size changes while it is read (an instrument
 * rewriting it) is an error naming it, never a partial read.  *buf (the
 * caller frees it) holds *len bytes and a NUL after them.  "-" is standard
 * input (mf_slurp_stdin). */
int mf_slurp_path(const char *path, size_t max_bytes, char **buf, size_t *len, mf_error *err);

/* The path "-": standard input, read to its end (a pipe, a terminal, a
 * redirected file alike) and refused once past max bytes (reading stops
 * there: a stream that never ends is not read until memory runs out).
 * MF_STDIN_NAME names it in messages.  *buf as mf_slurp_path's. */
#define MF_STDIN_NAME "<stdin>"
int mf_slurp_stdin(size_t max, char **buf, size_t *len, mf_error *err);
/* Non-zero when path is "-", standard input. */
int mf_path_is_stdin(const char *path);

/* max_bytes as given, else MATFIT_MAX_BYTES from the environment, else
 * dflt. */
size_t mf_slurp_limit(size_t max_bytes, size_t dflt);

#ifdef __cplusplus
}
#endif

#endif
