/* The report of a sample's DSC scans across rates (mf_dsc_rates_fit):
 * each scan's midpoint, the two lines and the verdict. */
#include <math.h>

#include "matfit/memtext.h"
#include "matfit/report.h"
#include "matfit/report_diagnose.h"

void mf_report_dsc_rates(FILE *out, const mf_dsc_rates *R, const char *const *paths)
{
    fprintf(out, "The glass transition across rates (%zu scans at %zu rates):\n", R->n,
            R->nrates);
    for (size_t i = 0; i < R->n; i++)
        fprintf(out, "    %8.3g degC/min  midpoint %8.2f +/- %.2f degC  %s\n", R->rate[i],
                R->tg[i], R->se[i], paths[i]);
    fprintf(out, "As a lag:            Tg = %.2f +/- %.2f degC + rate * (%.3g +/- %.2g s)  "
                 "chi-square %.3g\n",
            R->tg0, R->se_tg0, R->tau, R->se_tau, R->chi2_lag);
    fprintf(out, "As the glass's kinetics: Tg = %.2f +/- %.2f degC + (%.3g +/- %.2g K) * "
                 "log10(rate / (K/min))  chi-square %.3g\n",
            R->tg1, R->se_tg1, R->kin, R->se_kin, R->chi2_kin);
    fprintf(out, "Verdict: %s - %s.\n", R->verdict, R->why);
}

json_t *mf_report_dsc_rates_json(const mf_dsc_rates *R, const char *const *paths)
{
    json_t *scans = json_array();
    for (size_t i = 0; scans && i < R->n; i++)
        json_array_append_new(scans, json_pack("{s:s, s:o, s:o, s:o}", "file", paths[i],
                                               "rate_C_per_min", mf_json_num(R->rate[i]),
                                               "tg_midpoint_C", mf_json_num(R->tg[i]),
                                               "stderr_C", mf_json_num(R->se[i])));
    json_t *lag = json_pack("{s:o, s:o, s:o, s:o, s:o}", "tau_s", mf_json_num(R->tau),
                            "tau_stderr_s", mf_json_num(R->se_tau), "tg0_C",
                            mf_json_num(R->tg0), "tg0_stderr_C", mf_json_num(R->se_tg0),
                            "chi2", mf_json_num(R->chi2_lag));
    json_t *kin = json_pack("{s:o, s:o, s:o, s:o, s:o}", "K_per_decade", mf_json_num(R->kin),
                            "K_per_decade_stderr", mf_json_num(R->se_kin),
                            "tg_at_1K_per_min_C", mf_json_num(R->tg1), "tg_stderr_C",
                            mf_json_num(R->se_tg1), "chi2", mf_json_num(R->chi2_kin));
    return json_pack("{s:s, s:o, s:I, s:o, s:o, s:s, s:s}", "analysis", "dsc_across_rates",
                     "scans", scans ? scans : json_null(), "rates", (json_int_t)R->nrates,
                     "lag", lag ? lag : json_null(), "kinetics", kin ? kin : json_null(),
                     "verdict", R->verdict, "why", R->why);
}

struct rates_text {
    const mf_dsc_rates *R;
    const char *const *paths;
};

static void write_rates(FILE *fp, const void *ctx)
{
    const struct rates_text *t = ctx;
    mf_report_dsc_rates(fp, t->R, t->paths);
}

char *mf_report_dsc_rates_text(const mf_dsc_rates *R, const char *const *paths)
{
    struct rates_text t = {R, paths};
    return mf_memtext(write_rates, &t);
}
