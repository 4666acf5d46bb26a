/* Text and JSON reports of the DSC analysis. */
#include <math.h>
#include <string.h>

#include "matfit/report.h"
#include "matfit/report_thermal.h"

void mf_report_dsc(FILE *out, const mf_dsc_result *r)
{
    fprintf(out, "DSC %s scan: %.4g mg at %.4g degC/min, exo %s; noise "
                 "%.3g W/g\n", r->cooling ? "cooling" : "heating",
            r->mass_mg, r->rate_K_s * 60, r->exo_up ? "up" : "down", r->noise);
    const mf_dsc_tg *g = &r->tg;
    if (g->found) {
        fprintf(out, "Glass transition (ASTM E1356 / ISO 11357-2):\n");
        fprintf(out, "    onset      %8.2f +/- %.2f degC\n", g->onset, g->se_onset);
        fprintf(out, "    midpoint   %8.2f +/- %.2f degC\n", g->midpoint, g->se_midpoint);
        fprintf(out, "    inflection %8.2f +/- %.2f degC\n", g->inflection, g->se_inflection);
        fprintf(out, "    end        %8.2f +/- %.2f degC\n", g->end, g->se_end);
        fprintf(out, "    delta cp   %8.4f +/- %.4f J/(g*K)\n", g->delta_cp, g->se_delta_cp);
        fprintf(out, "    baselines %.1f-%.1f and %.1f-%.1f degC\n",
                g->before_range[0], g->before_range[1], g->after_range[0],
                g->after_range[1]);
    } else {
        fprintf(out, "No glass transition found.\n");
    }
    fprintf(out, "Thermal events (ISO 11357-3): %zu\n", r->nevents);
    for (size_t k = 0; k < r->nevents; k++) {
        const mf_dsc_event *e = &r->events[k];
        fprintf(out, "    %-9s onset %7.2f  peak %7.2f  end %7.2f degC  "
                     "%8.3f +/- %.3f J/g  (%s baseline%s)\n",
                e->exo ? "exotherm" : "endotherm", e->onset, e->peak, e->end,
                e->enthalpy, e->se_enthalpy,
                e->component ? "separated" : (e->sigmoidal ? "sigmoidal" : "linear"),
                e->component ? " from an overlap" : "");
    }
    if (r->cooling)
        fprintf(out, "Crystallinity on cooling Xc = (dHc - dHm)/(w*dH100) = (%.3f - %.3f)/"
                     "(%.3f*%.4g) = %.4f (filler fraction %g: %s)\n",
                r->dhcc, r->dhm, 1 - r->filler_fraction, r->dh100, r->xc, r->filler_fraction,
                r->filler_source ? r->filler_source : "given");
    else
        fprintf(out, "Crystallinity Xc = (dHm - dHcc)/(w*dH100) = (%.3f - %.3f)/"
                     "(%.3f*%.4g) = %.4f (filler fraction %g: %s)\n",
                r->dhm, r->dhcc, 1 - r->filler_fraction, r->dh100, r->xc, r->filler_fraction,
                r->filler_source ? r->filler_source : "given");
    if (r->has_cp)
        fprintf(out, "cp(T) over the baseline regions: %.4g J/(kg*K) at Tg "
                     "below, step %.4g (assumes the heat flow is "
                     "baseline-corrected, as no empty-pan run is given)\n",
                r->cp_par[0], r->cp_par[2]);
    if (r->notes[0])
        fprintf(out, "Note: %s\n", r->notes);
    mf_report_warnings(out, &r->warnings);
}

static json_t *line_json(const double *l)
{
    return json_pack("{s:o, s:o}", "intercept", mf_json_num(l[0]), "slope",
                     mf_json_num(l[1]));
}

json_t *mf_report_dsc_json(const mf_dsc_result *r)
{
    const mf_dsc_tg *g = &r->tg;
    json_t *tg = g->found
        ? json_pack("{s:o, s:o, s:o, s:o, s:o, s:o, s:o, s:o, s:o, s:o, s:{s:o, "
                    "s:o, s:o, s:[f,f], s:[f,f], s:s}}",
                    "onset_C", mf_json_num(g->onset), "onset_stderr",
                    mf_json_num(g->se_onset), "midpoint_C",
                    mf_json_num(g->midpoint), "midpoint_stderr",
                    mf_json_num(g->se_midpoint), "inflection_C",
                    mf_json_num(g->inflection), "inflection_stderr",
                    mf_json_num(g->se_inflection), "end_C", mf_json_num(g->end),
                    "end_stderr", mf_json_num(g->se_end), "delta_cp_J_per_gK",
                    mf_json_num(g->delta_cp), "delta_cp_stderr",
                    mf_json_num(g->se_delta_cp), "construction", "before",
                    line_json(g->before), "after", line_json(g->after),
                    "tangent", line_json(g->tangent), "before_range_C",
                    g->before_range[0], g->before_range[1], "after_range_C",
                    g->after_range[0], g->after_range[1], "unit", "W/g, exo up")
        : json_null();
    json_t *ev = json_array();
    for (size_t k = 0; k < r->nevents; k++) {
        const mf_dsc_event *e = &r->events[k];
        json_array_append_new(
            ev, json_pack("{s:s, s:o, s:o, s:o, s:o, s:o, s:[f,f], s:s, s:i, "
                          "s:o, s:o}",
                          "kind", e->exo ? "exotherm" : "endotherm", "onset_C",
                          mf_json_num(e->onset), "peak_C", mf_json_num(e->peak),
                          "end_C", mf_json_num(e->end), "enthalpy_J_per_g",
                          mf_json_num(e->enthalpy), "enthalpy_stderr",
                          mf_json_num(e->se_enthalpy), "limits_C", e->from,
                          e->to, "baseline",
                          e->component ? "deconvolved"
                                       : (e->sigmoidal ? "sigmoidal" : "linear"),
                          "component", e->component, "baseline_before",
                          line_json(e->base_before), "baseline_after",
                          line_json(e->base_after)));
    }
    /* per row of the recording, for figures of the integrated areas */
    json_t *base = json_array();
    for (size_t i = 0; i < r->n; i++)
        json_array_append_new(base, mf_json_num(r->baseline[i]));
    json_t *cp = r->has_cp
        ? json_pack("{s:s, s:[f,f,f,f,f,f], s:[f,f], s:s}", "form", "step",
                    "parameters", r->cp_par[0], r->cp_par[1], r->cp_par[2],
                    r->cp_par[3], r->cp_par[4], r->cp_par[5], "range_C",
                    r->cp_range[0], r->cp_range[1], "unit", "J/(kg*K)")
        : json_null();
    json_t *warnings = mf_report_warnings_json(&r->warnings);
    return json_pack("{s:s, s:o, s:o, s:o, s:o, s:o, s:{s:o, s:o, s:o, s:o, s:s, s:o, s:b}, s:o, "
                     "s:o, s:o}",
                     "scan", r->cooling ? "cooling" : "heating", "mass_mg", mf_json_num(r->mass_mg), "rate_C_per_min",
                     mf_json_num(r->rate_K_s * 60), "noise_W_per_g",
                     mf_json_num(r->noise), "tg", tg, "events", ev,
                     "crystallinity", "xc", mf_json_num(r->xc), "dhm_J_per_g",
                     mf_json_num(r->dhm), "dhcc_J_per_g", mf_json_num(r->dhcc),
                     "filler_fraction", mf_json_num(r->filler_fraction),
                     "filler_fraction_source", r->filler_source ? r->filler_source : "given",
                     "dh100_J_per_g", mf_json_num(r->dh100), "valid", !r->xc_invalid,
                     "cp", cp, "event_baseline_W_per_g", base, "warnings", warnings);
}
