/* A parameter file's quantities against what is physically possible and
 * plausible for the material (include/matfit/params.h,
 * mf_params_plausibility; the table in physics/plausible.c). */
#include "matfit/params.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "matfit/plausible.h"
#include "matfit/warning.h"

int mf_params_plausibility(const mf_params *P, int cls, struct mf_dataset *const *ds,
                           size_t nds, struct mf_warnings *w)
{
    int worst = MF_PLAUSIBLE;
    for (size_t i = 0; i < mf_params_count(P); i++) {
        const char *name = mf_params_name(P, i);
        const mf_plausible_range *r = mf_plausible_find(name);
        mf_quantity q;
        if (!r || mf_params_get(P, name, &q, NULL) != MF_OK || strcmp(q.unit, r->unit) != 0)
            continue;
        if (!q.is_function) {
            int v = mf_plausible_judge(name, cls, q.value, NULL, ds, nds, NULL, w);
            worst = v > worst ? v : worst;
            continue;
        }
        if (!(isfinite(q.fn.range[0]) && isfinite(q.fn.range[1])))
            continue; /* no range fitted over: nothing to sample */
        /* the ends and the middle of the fitted range: a form is monotone
         * or has one turn there, so these bound it well enough for a range
         * that spans decades */
        double xs[3] = {q.fn.range[0], 0.5 * (q.fn.range[0] + q.fn.range[1]), q.fn.range[1]};
        double bad_x = NAN, bad_y = NAN;
        int verdict = MF_PLAUSIBLE; /* the worst point's, the first of equals */
        for (int k = 0; k < 3; k++) {
            double y;
            if (mf_quantity_eval(&q, xs[k], &y, NULL) != MF_OK)
                continue;
            int v = mf_plausible_check(name, cls, y, NULL, NULL, NULL, NULL);
            if (v > verdict) {
                verdict = v;
                bad_x = xs[k];
                bad_y = y;
            }
        }
        if (verdict == MF_PLAUSIBLE)
            continue;
        char what[96];
        snprintf(what, sizeof what, "at %s = %.4g: ", q.fn.variable, bad_x);
        int v = mf_plausible_judge(name, cls, bad_y, what, ds, nds, NULL, w);
        worst = v > worst ? v : worst;
    }
    return worst;
}
