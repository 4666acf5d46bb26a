/* matfit — SHA-256 (FIPS 180-4), for the provenance of parameter files. */
#ifndef MATFIT_SHA256_H
#define MATFIT_SHA256_H

#include <stddef.h>
#include <stdint.h>
#include "matfit/error.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct mf_sha256 {
    uint32_t h[8];
    uint64_t len;
    unsigned char buf[64];
    size_t nbuf;
} mf_sha256;

/* Incremental hashing into the caller's state: init, update, final. */
void mf_sha256_init(mf_sha256 *s);
void mf_sha256_update(mf_sha256 *s, const void *data, size_t n);
/* Writes 64 lower-case hex digits and a NUL into hex[65]. */
void mf_sha256_final(mf_sha256 *s, char hex[65]);
int mf_sha256_file(const char *path, char hex[65], mf_error *err);

/* The x86 SHA extensions are used where the processor has them; 0 forces
 * the portable code, 1 restores the choice (for tests and benchmarks).
 * Returns whether they were in use.  The choice is an atomic: hashing in
 * other threads meanwhile uses one or the other, both give the same digest. */
int mf_sha256_set_hw(int on);

#ifdef __cplusplus
}
#endif

#endif
