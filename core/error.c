/* Error helpers shared by every module (see include/matfit/error.h). */
#include "matfit/error.h"
#include "matfit/version.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

int mf_fail(mf_error *err, int code, const char *fmt, ...)
{
    if (err) {
        /* formatted apart: an argument may be err->msg itself */
        char buf[sizeof err->msg];
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(buf, sizeof buf, fmt, ap);
        va_end(ap);
        memcpy(err->msg, buf, sizeof buf);
        err->code = code;
    }
    return code;
}

int mf_error_at(mf_error *err, const char *where)
{
    if (!err)
        return MF_OK;
    if (err->code == MF_OK || !where || !where[0])
        return err->code;
    if (strstr(err->msg, where))
        return err->code; /* it names it already (with its line) */
    return mf_fail(err, err->code, "%s: %s", where,
                   err->msg[0] ? err->msg : mf_strstatus(err->code));
}

int mf_error_at_code(mf_error *err, const char *where, int rc)
{
    if (rc == MF_OK)
        rc = MF_EINPUT; /* a failure, whatever the caller passed */
    if (err && err->code == MF_OK)
        mf_fail(err, rc, "%s", mf_strstatus(rc));
    mf_error_at(err, where);
    return rc;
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
