/* The kinds' option values from text (pipeline/kind.h): one wording of
 * what an option takes, for the CLI and for a binding alike. */
#include "kind.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

int mf_opt_number(const char *name, const char *value, double lo, double hi, double *out,
                  mf_error *err)
{
    char *end;
    double v = value ? strtod(value, &end) : NAN;
    int ok = value && end != value && !*end && isfinite(v) && (lo > hi || (v >= lo && v <= hi));
    if (!ok) {
        if (lo <= hi)
            return mf_fail(err, MF_EINVAL, "option '%s' takes a number in [%g, %g], not '%s'",
                           name, lo, hi, value ? value : "");
        return mf_fail(err, MF_EINVAL, "option '%s' takes a number, not '%s'", name,
                       value ? value : "");
    }
    *out = v;
    return MF_OK;
}

int mf_opt_word(const char *name, const char *value, const char *words, int *out,
                mf_error *err)
{
    size_t len = value ? strlen(value) : 0;
    int i = 0;
    for (const char *w = words; value && *w; i++) {
        size_t wl = strcspn(w, "|");
        if (wl == len && strncmp(w, value, len) == 0) {
            *out = i;
            return MF_OK;
        }
        w += wl + (w[wl] == '|');
    }
    return mf_fail(err, MF_EINVAL, "option '%s' takes %s, not '%s'", name, words,
                   value ? value : "");
}

int mf_opt_range(const char *name, const char *value, double out[2], mf_error *err)
{
    char *end;
    double a = value ? strtod(value, &end) : NAN, b = NAN;
    if (value && end != value && *end == ':') {
        const char *q = end + 1;
        b = strtod(q, &end);
        if (end == q || *end)
            b = NAN;
    }
    if (!(isfinite(a) && isfinite(b) && b > a))
        return mf_fail(err, MF_EINVAL, "option '%s' takes A:B with A < B (degC), not '%s'",
                       name, value ? value : "");
    out[0] = a;
    out[1] = b;
    return MF_OK;
}

int mf_opt_unknown(const char *kind, const char *name, const char *names, mf_error *err)
{
    return mf_fail(err, MF_EINVAL, "%s has no option '%s' (it takes: %s)", kind,
                   name ? name : "", names && *names ? names : "none");
}
