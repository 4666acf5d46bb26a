/* Text and JSON reports of the resistivity fit. */
#include <math.h>

#include "matfit/report.h"
#include "matfit/report_electrical.h"

void mf_report_resistivity(FILE *out, const mf_resistivity_result *r)
{
    fprintf(out, "Resistivity rho(T) = rho_ref + k*(T - %g degC), both branches "
                 "(%zu points)\n", r->ref_C, r->n);
    fprintf(out, "    rho_ref = %.6g +/- %.3g ohm*m\n", r->rho_ref, r->se_rho_ref);
    fprintf(out, "    k       = %.6g +/- %.3g ohm*m/K\n", r->slope, r->se_slope);
    if (r->se_rho_ref < r->se_rho_ref_lof)
        fprintf(out, "    (errors from the measurement noise; from the line's residuals, "
                     "which hold its lack of fit: +/- %.3g and +/- %.3g)\n",
                r->se_rho_ref_lof, r->se_slope_lof);
    fprintf(out, "    alpha   = k/rho_ref = %.6g +/- %.3g 1/K\n", r->alpha,
            r->se_alpha);
    fprintf(out, "    R-squared = %.6f\n", r->lin->r2);
    fprintf(out, "Branches (linear, and smooth of the degree BIC chose):\n");
    fprintf(out, "    heating rows %zu-%zu: rho_ref %.6g +/- %.3g, k %.6g +/- "
                 "%.3g, smooth degree %d\n",
            r->heat.from + 1, r->heat.to, r->heat.rho_ref, r->heat.se_rho_ref,
            r->heat.slope, r->heat.se_slope, r->heat.deg);
    if (r->has_cooling) {
        fprintf(out, "    cooling rows %zu-%zu: rho_ref %.6g +/- %.3g, k %.6g "
                     "+/- %.3g, smooth degree %d\n",
                r->cool.from + 1, r->cool.to, r->cool.rho_ref,
                r->cool.se_rho_ref, r->cool.slope, r->cool.se_slope,
                r->cool.deg);
        fprintf(out, "Hysteresis (from the smooth branch fits):\n");
        fprintf(out, "    largest gap %.3f %% of the heating branch at %.1f "
                     "degC; loop area %.4g ohm*m*K\n",
                100 * r->max_fraction, r->at_C, r->loop_area);
    } else {
        fprintf(out, "    no cooling branch: hysteresis not measured\n");
    }
    fprintf(out, "Linear approximation: %s (noise %.3g ohm*m, linear rms %.3g)\n",
            r->verdict, r->noise_sd, r->linear_rms);
}

static json_t *branch_json(const mf_branch_fit *b)
{
    return json_pack("{s:I, s:I, s:o, s:o, s:o, s:o, s:i}", "first_row",
                     (json_int_t)b->from + 1, "last_row", (json_int_t)b->to,
                     "rho_ref_ohm_m", mf_json_num(b->rho_ref), "rho_ref_stderr",
                     mf_json_num(b->se_rho_ref), "slope_ohm_m_per_C",
                     mf_json_num(b->slope), "slope_stderr",
                     mf_json_num(b->se_slope), "smooth_degree", b->deg);
}

json_t *mf_report_resistivity_json(const mf_resistivity_result *r)
{
    json_t *branches = json_pack("{s:o}", "heating", branch_json(&r->heat));
    if (r->has_cooling)
        json_object_set_new(branches, "cooling", branch_json(&r->cool));
    return json_pack(
        "{s:o, s:o, s:o, s:o, s:o, s:o, s:o, s:o, s:o, s:o, s:o, s:o, s:o, s:{s:o, s:o, "
        "s:o, s:s}, s:{s:o, s:o, s:o, s:o, s:b, s:s}}",
        "rho_ref_ohm_m", mf_json_num(r->rho_ref), "rho_ref_stderr",
        mf_json_num(r->se_rho_ref), "rho_ref_stderr_with_lack_of_fit",
        mf_json_num(r->se_rho_ref_lof), "slope_stderr_with_lack_of_fit",
        mf_json_num(r->se_slope_lof), "rho_slope_covariance", mf_json_num(r->cov_rs),
        "ref_C", mf_json_num(r->ref_C),
        "slope_ohm_m_per_C", mf_json_num(r->slope), "slope_stderr",
        mf_json_num(r->se_slope), "alpha_per_C", mf_json_num(r->alpha),
        "alpha_stderr", mf_json_num(r->se_alpha), "rsquared",
        mf_json_num(r->lin->r2), "points", json_integer((json_int_t)r->n),
        "branches", branches, "hysteresis", "max_fraction",
        mf_json_num(r->max_fraction), "at_C", mf_json_num(r->at_C),
        "loop_area", mf_json_num(r->loop_area), "loop_area_unit", "ohm*m*K",
        "linear_adequacy", "noise_sd_ohm_m", mf_json_num(r->noise_sd),
        "linear_rms_ohm_m", mf_json_num(r->linear_rms), "max_deviation_fraction",
        mf_json_num(r->max_deviation), "ratio",
        mf_json_num(r->ratio), "adequate", r->adequate, "verdict", r->verdict);
}
