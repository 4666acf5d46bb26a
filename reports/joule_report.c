/* Text and JSON reports of the Joule heating/cooling fit. */
#include <math.h>

#include "matfit/report.h"
#include "matfit/report_electrical.h"

void mf_report_joule(FILE *out, const mf_joule_result *r)
{
    fprintf(out, "Lumped model C*dT/dt = P(t) - H*(T - Ta)  [paper, Eq. 2]; "
                 "power: %s\n", r->power_source);
    mf_report_lsq(out, r->lsq, 0.1);
    fprintf(out, "Derived (mass %.4g g, area %.4g mm^2):\n", r->mass_kg * 1e3,
            r->area_m2 * 1e6);
    fprintf(out, "    c  = %.5g +/- %.3g J/(kg*K)\n", r->c, r->se_c);
    fprintf(out, "    h  = %.5g +/- %.3g W/(m^2*K)\n", r->h, r->se_h);
    fprintf(out, "    time constant C/H = %.4g s\n", r->C / r->H);
    fprintf(out, "    rmse %.4g degC against a noise floor of %.4g degC\n",
            r->rmse, r->noise_sd);
    mf_report_warnings(out, &r->warnings);
    fprintf(out, "Closed forms for the recorded drive (%.4g A):\n",
            r->drive_current);
    if (isfinite(r->steady_C))
        fprintf(out, "    steady state %.2f degC at %.4g A\n", r->steady_C,
                r->steady_current_A);
    else
        fprintf(out, "    no steady state%s%s\n", r->notes[0] ? ": " : "",
                r->notes);
    if (isfinite(r->time_to_tg_s))
        fprintf(out, "    time to reach Tg = %.1f degC from ambient: %.1f s\n",
                r->tg_C, r->time_to_tg_s);
    else
        fprintf(out, "    Tg = %.1f degC is not reached under this drive\n",
                r->tg_C);
    fprintf(out, "    passive cooling from Tg to within 1 K of ambient: %.1f s\n",
            r->cooling_time_s);
    if (isfinite(r->runaway_current_A))
        fprintf(out, "    runaway current (no steady state above): %.4g A\n",
                r->runaway_current_A);
}

json_t *mf_report_joule_json(const mf_joule_result *r)
{
    json_t *doc = json_pack(
        "{s:o, s:o, s:o, s:o, s:o, s:o, s:o, s:o, s:o, s:o, s:o, s:o, s:o, "
        "s:o, s:o, s:o, s:o, s:o, s:o, s:o, s:o, s:s, s:o}",
        "heat_capacity_J_per_K", mf_json_num(r->C), "heat_capacity_stderr",
        mf_json_num(r->se_C), "loss_W_per_K", mf_json_num(r->H),
        "loss_stderr", mf_json_num(r->se_H), "specific_heat_J_per_kgK",
        mf_json_num(r->c), "specific_heat_stderr", mf_json_num(r->se_c),
        "h_W_per_m2K", mf_json_num(r->h), "h_stderr", mf_json_num(r->se_h),
        "ambient_C", mf_json_num(r->Ta), "ambient_stderr",
        mf_json_num(r->se_Ta), "rmse_C", mf_json_num(r->rmse),
        "noise_floor_C", mf_json_num(r->noise_sd), "time_constant_s",
        mf_json_num(r->C / r->H), "drive_current_A",
        mf_json_num(r->drive_current), "steady_C", mf_json_num(r->steady_C),
        "steady_current_A", mf_json_num(r->steady_current_A), "tg_C",
        mf_json_num(r->tg_C), "time_to_tg_s", mf_json_num(r->time_to_tg_s),
        "cooling_time_s", mf_json_num(r->cooling_time_s),
        "runaway_current_A",
        isfinite(r->runaway_current_A) ? json_real(r->runaway_current_A)
                                       : json_null(),
        "mass_kg", mf_json_num(r->mass_kg), "power", r->power_source, "fit",
        mf_report_lsq_json(r->lsq));
    json_object_set_new(doc, "warnings", mf_report_warnings_json(&r->warnings));
    json_object_set_new(doc, "floor_ratio", mf_json_num(r->floor_ratio));
    return doc;
}
