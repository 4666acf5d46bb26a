/* Text and JSON reports of a least-squares fit (include/matfit/report.h). */
#include "matfit/report.h"

#include <math.h>
#include <string.h>


void mf_report_lsq(FILE *out, const mf_lsq_result *r, double min_corr)
{
    fprintf(out, "[[Fit Statistics]]\n");
    fprintf(out, "    # fitting method   = %s\n", r->method);
    fprintf(out, "    # function evals   = %d\n", r->nfev);
    if (r->nstarts > 1)
        fprintf(out, "    # starts           = %d\n", r->nstarts);
    fprintf(out, "    # data points      = %zu\n", r->n);
    fprintf(out, "    # variables        = %zu\n", r->nfree);
    fprintf(out, "    chi-square         = %.10g\n", r->chi2);
    fprintf(out, "    reduced chi-square = %.10g\n", r->redchi);
    fprintf(out, "    Akaike info crit   = %.8g\n", r->aic);
    fprintf(out, "    Akaike info crit c = %.8g\n", r->aicc);
    fprintf(out, "    Bayesian info crit = %.8g\n", r->bic);
    if (isfinite(r->r2))
        fprintf(out, "    R-squared          = %.10g\n", r->r2);
    fprintf(out, "    status             = %s\n", r->reason);
    fprintf(out, "[[Variables]]\n");
    size_t w = 0;
    for (size_t j = 0; j < r->np; j++) {
        size_t l = strlen(r->params[j].name);
        if (l > w)
            w = l;
    }
    for (size_t j = 0; j < r->np; j++) {
        const mf_lsq_param *p = &r->params[j];
        const char *u = p->unit && *p->unit ? p->unit : "";
        fprintf(out, "    %s:%*s %.10g", p->name,
                (int)(w - strlen(p->name)), "", r->value[j]);
        if (p->fixed)
            fprintf(out, " (fixed)");
        else if (r->estimated[j]) {
            fprintf(out, " +/- %.4g", r->se[j]);
            if (r->value[j] != 0)
                fprintf(out, " (%.2f%%)", 100 * r->se[j] / fabs(r->value[j]));
        } else
            fprintf(out, " +/- (not estimated)");
        if (*u)
            fprintf(out, " %s", u);
        fprintf(out, " (init = %.6g)\n", p->value);
    }
    int header = 0;
    for (size_t a = 0; a < r->np; a++)
        for (size_t b = a + 1; b < r->np; b++) {
            double c = r->corr[a * r->np + b];
            if (fabs(c) < min_corr)
                continue;
            if (!header) {
                fprintf(out,
                        "[[Correlations]] (unreported correlations are < "
                        "%.3f)\n",
                        min_corr);
                header = 1;
            }
            fprintf(out, "    C(%s, %s) = %+.4f\n", r->params[a].name,
                    r->params[b].name, c);
        }
    int warned = 0;
    for (size_t j = 0; j < r->np; j++) {
        if (r->params[j].fixed)
            continue;
        if (r->at_bound[j] || !r->estimated[j]) {
            if (!warned)
                fprintf(out, "[[Warnings]]\n");
            warned = 1;
            if (r->at_bound[j])
                fprintf(out, "    %s is at a bound (%g): its uncertainty is "
                             "not estimated\n",
                        r->params[j].name, r->value[j]);
            else
                fprintf(out, "    %s: uncertainty not estimated\n",
                        r->params[j].name);
        }
    }
    if (r->status != MF_OK) {
        if (!warned)
            fprintf(out, "[[Warnings]]\n");
        fprintf(out, "    THE FIT IS NOT VALID: %s\n", r->reason);
    }
}

json_t *mf_report_lsq_json(const mf_lsq_result *r)
{
    json_t *pars = json_object();
    for (size_t j = 0; j < r->np; j++) {
        const mf_lsq_param *p = &r->params[j];
        json_object_set_new(
            pars, p->name,
            json_pack("{s:o, s:o, s:s, s:b, s:b, s:o}", "value",
                      mf_json_num(r->value[j]), "stderr",
                      r->estimated[j] ? mf_json_num(r->se[j]) : json_null(),
                      "unit", p->unit ? p->unit : "", "fixed", p->fixed,
                      "at_bound", r->at_bound[j], "init",
                      mf_json_num(p->value)));
    }
    json_t *corr = json_object();
    for (size_t a = 0; a < r->np; a++)
        for (size_t b = a + 1; b < r->np; b++)
            if (r->estimated[a] && r->estimated[b]) {
                char key[160];
                snprintf(key, sizeof key, "%s,%s", r->params[a].name,
                         r->params[b].name);
                json_object_set_new(corr, key,
                                    mf_json_num(r->corr[a * r->np + b]));
            }
    return json_pack("{s:s, s:b, s:s, s:i, s:I, s:I, s:o, s:o, s:o, s:o, "
                     "s:o, s:o, s:o, s:o}",
                     "method", r->method, "converged", r->status == MF_OK,
                     "reason", r->reason, "nfev", r->nfev, "ndata",
                     (json_int_t)r->n, "nvarys", (json_int_t)r->nfree,
                     "chisqr", mf_json_num(r->chi2), "redchi",
                     mf_json_num(r->redchi), "aic", mf_json_num(r->aic),
                     "aicc", mf_json_num(r->aicc), "bic", mf_json_num(r->bic),
                     "rsquared", mf_json_num(r->r2), "parameters", pars,
                     "correlations", corr);
}
