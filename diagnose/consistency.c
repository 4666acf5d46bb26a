/* Whether a parameter file's tests agree (include/matfit/consistency.h). */
#include "matfit/consistency.h"

#include <math.h>
#include <string.h>

#include "matfit/json.h"

static json_t *num(double v) { return mf_json_num(v); }

static void pair(json_t *out, size_t *bad, const char *prop, const char *a, const char *b,
                 double va, double ua, double vb, double ub, const char *unit, double allow)
{
    double d = va - vb;
    double uc = sqrt((isfinite(ua) ? ua * ua : 0) + (isfinite(ub) ? ub * ub : 0));
    int agree = fabs(d) <= 2 * uc + allow;
    if (!agree && bad)
        (*bad)++;
    json_array_append_new(out, json_pack("{s:s, s:s, s:s, s:o, s:o, s:o, s:o, s:s, s:o, s:o, "
                                         "s:o, s:b}",
                                         "property", prop, "a", a, "b", b, "value_a", num(va),
                                         "u_a", num(ua), "value_b", num(vb), "u_b", num(ub),
                                         "unit", unit, "difference", num(d), "u_combined",
                                         num(uc), "allowance", num(allow), "agree", agree));
}

/* A scalar's value and standard error, or 0 when P lacks it. */
static int scalar(const mf_params *P, const char *name, double *v, double *se)
{
    mf_quantity q;
    if (mf_params_get(P, name, &q, NULL) != MF_OK || q.is_function)
        return 0;
    *v = q.value;
    *se = q.se;
    return 1;
}

/* The E(T) form's transition temperature: its midpoint parameter. */
static int transition(const mf_params *P, double *v, double *se)
{
    mf_quantity q;
    if (mf_params_get(P, "E", &q, NULL) != MF_OK || !q.is_function)
        return 0;
    static const char *const mids[] = {"T_k", "T_m", "T_beta"};
    for (size_t j = 0; j < q.fn.npar; j++)
        for (size_t k = 0; k < sizeof mids / sizeof mids[0]; k++)
            if (strcmp(q.fn.names[j], mids[k]) == 0) {
                *v = q.fn.value[j];
                *se = q.fn.se[j];
                return 1;
            }
    return 0;
}

/* cp of the DSC (J/(kg·K)) averaged over [lo, hi], with the mean of its
 * delta-method standard errors there. */
static int cp_over(const mf_params *P, double lo, double hi, double *v, double *se)
{
    mf_quantity q;
    if (mf_params_get(P, "cp", &q, NULL) != MF_OK || !q.is_function || !(hi > lo))
        return 0;
    double s = 0, e = 0;
    int n = 41;
    for (int i = 0; i < n; i++) {
        double T = lo + (hi - lo) * i / (n - 1), y;
        if (mf_quantity_eval(&q, T, &y, NULL) != MF_OK)
            return 0;
        s += y;
        e += mf_quantity_eval_se(&q, T);
    }
    *v = s / n;
    *se = e / n;
    return 1;
}

json_t *mf_consistency_json(const mf_params *P, size_t *disagree)
{
    json_t *out = json_array();
    if (!out)
        return NULL;
    if (disagree)
        *disagree = 0;
    double a = NAN, ua = NAN, b = NAN, ub = NAN, c = NAN, uc = NAN;
    int dsc = scalar(P, "tg_dsc", &a, &ua), tma = scalar(P, "tg_tma", &b, &ub);
    int et = transition(P, &c, &uc);
    if (dsc && tma)
        pair(out, disagree, "glass transition", "tg_dsc", "tg_tma", a, ua, b, ub, "degC", 5);
    if (dsc && et)
        pair(out, disagree, "glass transition", "tg_dsc", "E(T) transition", a, ua, c, uc,
             "degC", 10);
    if (tma && et)
        pair(out, disagree, "glass transition", "tg_tma", "E(T) transition", b, ub, c, uc,
             "degC", 10);
    /* c over the recordings' temperatures */
    mf_quantity sh;
    if (mf_params_get(P, "specific_heat", &sh, NULL) == MF_OK && !sh.is_function) {
        json_t *det = mf_params_details(P, "specific_heat");
        json_t *rg = json_object_get(det, "temperature_range_C");
        double lo = json_number_value(json_array_get(rg, 0)),
               hi = json_number_value(json_array_get(rg, 1));
        if (json_is_array(rg) && cp_over(P, lo, hi, &b, &ub))
            pair(out, disagree, "specific heat", "specific_heat (Joule, lumped)",
                 "cp (DSC, over the same temperatures)", sh.value, sh.se, b, ub, "J/(kg*K)",
                 0.10 * fabs(b));
        json_decref(det);
    }
    /* the resistivity at 25 degC, two ways */
    mf_quantity rq;
    if (scalar(P, "resistivity_vi", &a, &ua) &&
        mf_params_get(P, "resistivity", &rq, NULL) == MF_OK) {
        double y;
        if (mf_quantity_eval(&rq, 25.0, &y, NULL) == MF_OK)
            pair(out, disagree, "resistivity at 25 degC", "resistivity (resistance test)",
                 "resistivity_vi (Joule V/I)", y, mf_quantity_eval_se(&rq, 25.0), a, ua,
                 "ohm*m", 0.05 * fabs(y));
    }
    return out;
}
