/* Error helpers shared by every module (see include/matfit/error.h). */
#include "matfit/error.h"
#include "matfit/version.h"

#include <stdarg.h>
#include <stdio.h>

int mf_fail(mf_error *err, int code, const char *fmt, ...)
{
    if (err) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(err->msg, sizeof err->msg, fmt, ap);
        va_end(ap);
        err->code = code;
    }
    return code;
}

void mf_error_clear(mf_error *err)
{
    if (err) {
        err->code = MF_OK;
        err->msg[0] = '\0';
    }
}

const char *mf_strstatus(int code)
{
    switch (code) {
    case MF_OK: return "success";
    case MF_EINPUT: return "bad input";
    case MF_EIO: return "input/output error";
    case MF_ENOMEM: return "out of memory";
    case MF_EINVAL: return "invalid argument";
    case MF_ENOCONV: return "fit did not converge";
    case MF_ESINGULAR: return "singular covariance";
    case MF_EDOMAIN: return "outside the model's domain";
    default: return "unknown error";
    }
}

const char *mf_version(void) { return MF_VERSION; }
