/* A measured value given as text, "NAME=VALUE[+-SE] UNIT" (matfit params
 * --set, Python's ParamSet.set): parsed here so that every caller reads
 * it alike, then stored by mf_params_set_measured (include/matfit/params.h). */
#include "matfit/params.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The longest quantity name and unit an assignment may carry (the
 * parameter file's names and units are far shorter). */
#define SET_NAME_MAX 64
#define SET_UNIT_MAX 32

static int parse(const char *arg, char *name, double *v, double *se, char *unit,
                 mf_error *err)
{
    const char *eq = strchr(arg, '=');
    if (!eq || eq == arg || (size_t)(eq - arg) >= SET_NAME_MAX)
        return mf_fail(err, MF_EINVAL, "--set '%s': expected NAME=VALUE[+-SE] UNIT", arg);
    snprintf(name, SET_NAME_MAX, "%.*s", (int)(eq - arg), arg);
    char *end;
    errno = 0;
    *v = strtod(eq + 1, &end);
    if (end == eq + 1 || errno || !isfinite(*v))
        return mf_fail(err, MF_EINVAL, "--set '%s': '%s' is not a number", arg, eq + 1);
    *se = NAN;
    if (strncmp(end, "+-", 2) == 0) {
        const char *p = end + 2;
        *se = strtod(p, &end);
        if (end == p || !(*se >= 0) || !isfinite(*se))
            return mf_fail(err, MF_EINVAL, "--set '%s': the standard error after +- is not a "
                                           "non-negative number", arg);
    }
    while (*end == ' ')
        end++;
    if (!*end || strlen(end) >= SET_UNIT_MAX)
        return mf_fail(err, MF_EINVAL, "--set '%s': expected a unit after the value", arg);
    snprintf(unit, SET_UNIT_MAX, "%s", end);
    return MF_OK;
}

int mf_params_set_text(mf_params *P, const char *assignment, const char *source, mf_error *err)
{
    if (!source || !*source)
        return mf_fail(err, MF_EINVAL, "--set needs a source saying how the values were "
                                       "obtained (--source)");
    char name[SET_NAME_MAX], unit[SET_UNIT_MAX];
    double v = NAN, se = NAN;
    int rc = parse(assignment, name, &v, &se, unit, err);
    if (rc != MF_OK)
        return rc;
    mf_prov *prov = mf_prov_alloc();
    if (!prov)
        return mf_fail(err, MF_ENOMEM, "params: out of memory");
    if (mf_prov_add_setting(prov, "source", source) != MF_OK) {
        /* jansson refuses strings that are not UTF-8 */
        mf_prov_free(prov);
        return mf_fail(err, MF_EINVAL, "--source: expected UTF-8 text");
    }
    char method[300];
    snprintf(method, sizeof method, "given: %s", source);
    /* converted to the file's unit, refused in another dimension or beyond
     * what a material can have: a refused value, not a malformed option */
    rc = mf_params_set_measured(P, name, v, unit, se, method, prov, err);
    mf_prov_free(prov);
    if (rc != MF_OK) {
        mf_error_at(err, assignment);
        return rc == MF_ENOMEM ? rc : MF_EINPUT;
    }
    return MF_OK;
}
