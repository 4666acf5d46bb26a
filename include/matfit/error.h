/* matfit — error codes and the message buffer every module fills.
 *
 * Numerics never print and never exit: a function that can fail returns one
 * of these codes and, when given an mf_error, writes a message that names the
 * file, line and expectation.  Only cli/ talks to the user.
 */
#ifndef MATFIT_ERROR_H
#define MATFIT_ERROR_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

enum mf_status {
    MF_OK = 0,
    MF_EINPUT = 1,    /* malformed input file or value */
    MF_EIO = 2,       /* cannot open, read or write */
    MF_ENOMEM = 3,    /* out of memory */
    MF_EINVAL = 4,    /* invalid argument from the caller */
    MF_ENOCONV = 5,   /* fit did not converge */
    MF_ESINGULAR = 6, /* covariance singular: parameters not estimable */
    MF_EDOMAIN = 7    /* model evaluated outside its domain */
};

typedef struct mf_error {
    int code;
    char msg[1024];
} mf_error;

/* Sets err (if non-NULL) and returns code, so callers can `return mf_fail(...)`.
 * The arguments may include err->msg itself (the message is formatted apart,
 * then copied): a caller adds context to a cause it received. */
int mf_fail(mf_error *err, int code, const char *fmt, ...)
    __attribute__((format(__printf__, 3, 4)));

/* Names where a failure happened: prefixes err's message with "where: "
 * unless it already names it (a fit's dataset path, the parameter file
 * being written).  Returns err->code (MF_OK when err is NULL or clear). */
int mf_error_at(mf_error *err, const char *where);
/* The same for a failure rc (not MF_OK) a callee returned: err located at
 * where, and given rc and its status text where the callee left it
 * clear; returns rc whatever err holds (NULL too), never MF_OK.  For
 * "return mf_error_at_code(err, path, rc);": mf_error_at alone returned
 * MF_OK for a failure the callee did not describe. */
int mf_error_at_code(mf_error *err, const char *where, int rc);

void mf_error_clear(mf_error *err);

/* A static phrase for a status code (never NULL). */
const char *mf_strstatus(int code);

#ifdef __cplusplus
}
#endif

#endif
