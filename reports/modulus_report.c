/* Text and JSON reports of the modulus and E(T) fits. */
#include <math.h>
#include <string.h>

#include "matfit/forms.h"
#include "matfit/report.h"
#include "matfit/report_mechanical.h"

static const char *method_name(int m)
{
    return m == MF_MODULUS_REGRESSION ? "regression"
                                      : m == MF_MODULUS_TANGENT ? "tangent" : "chord";
}

void mf_report_modulus(FILE *out, const mf_modulus_result *r)
{
    fprintf(out, "Specimens (%zu):\n", r->n);
    fprintf(out, "    %-32s %7s %12s %9s %8s %8s %9s %10s %9s  %s\n", "file", "T degC",
            "E MPa", "+/- MPa", "PL %", "toe %", "R2", "sigma_m MPa", "e_m %", "method");
    for (size_t i = 0; i < r->n; i++) {
        const mf_specimen *s = &r->spec[i];
        const char *f = strrchr(s->file, '/');
        fprintf(out, "    %-32.32s %7.1f %12.2f %9.2f %8.3f %8.3f %9.6f %10.4g %9.4g  %s%s%s\n",
                f ? f + 1 : s->file, s->temperature_C, s->modulus_Pa / 1e6,
                s->se_Pa / 1e6, 100 * s->prop_limit_strain, 100 * s->toe_strain,
                s->r2, s->strength_Pa / 1e6, 100 * s->strain_at_strength,
                method_name(s->method), s->method_note[0] ? ": " : "", s->method_note);
        if (s->loading_note[0])
            fprintf(out, "        %s\n", s->loading_note);
        if (s->lof_note[0])
            fprintf(out, "        %s\n", s->lof_note);
    }
    fprintf(out, "By temperature (outliers: Grubbs, two-sided, alpha = 0.05; "
                 "flagged, not dropped):\n");
    for (size_t g = 0; g < r->ngroups; g++) {
        const mf_temp_group *G = &r->groups[g];
        if (r->nmaterials > 1 || G->material[0])
            fprintf(out, "    %-16.16s", G->material[0] ? G->material : "(no material)");
        fprintf(out, "    %6.1f degC  n %zu  mean %10.2f MPa  sd ", G->temperature_C, G->n,
                G->mean_Pa / 1e6);
        if (isfinite(G->sd_Pa))
            fprintf(out, "%8.2f MPa", G->sd_Pa / 1e6);
        else
            fprintf(out, "%8s    ", "-");
        for (size_t k = 0; k < G->n; k++)
            if (G->outlier == k)
                fprintf(out, "  OUTLIER %s (G %.2f > %.2f)",
                        strrchr(r->spec[G->first + k].file, '/')
                            ? strrchr(r->spec[G->first + k].file, '/') + 1
                            : r->spec[G->first + k].file,
                        G->grubbs_G, G->grubbs_crit);
        fputc('\n', out);
    }
    if (!r->fitted) {
        if (r->nmaterials > 1)
            fprintf(out, "E(T) not fitted: the specimens are of %zu materials (each "
                         "needs its own E(T)).\n", r->nmaterials);
        else
            fprintf(out, "E(T) not fitted: it needs at least 5 test temperatures "
                         "and a converged model.\n");
        return;
    }
    mf_report_warnings(out, &r->warnings);
    fprintf(out, "E(T) in log E, models by AICc:\n");
    for (int k = 0; k < MF_ET_MODELS; k++) {
        const mf_et_model *m = &r->models[k];
        if (!m->ok) {
            fprintf(out, "    %-13s did not converge: %s\n", m->name,
                    m->lsq ? m->lsq->reason : "");
            continue;
        }
        fprintf(out, "    %-13s AICc %9.2f  weight %.3f  rms(log E) %.4f%s\n",
                m->name, m->aicc, m->weight, m->rmse_log,
                k == r->best ? "   <- chosen" : "");
        for (int j = 0; j < 4; j++)
            fprintf(out, "        %-10s %.6g +/- %.3g %s\n", m->par[j].name,
                    m->lsq->value[j], m->lsq->se[j], m->par[j].unit);
    }
    fprintf(out, "E at %.1f degC: %.4g +/- %.3g MPa\n", r->room_C,
            r->E_room / 1e6, r->se_E_room / 1e6);
    fprintf(out, "E at %.1f degC (highest tested): %.4g MPa, a reduction of "
                 "%.2f %%\n",
            r->T_max, r->E_max_T / 1e6, 100 * r->reduction);
    fprintf(out, "E(Tg = %.1f)/E(%.1f) = %.1f %%\n", r->tg_C, r->room_C,
            100 * r->ratio_tg);
    fprintf(out, "Onset of the modulus drop (ASTM E1640-style tangents in log "
                 "E): %.2f degC\n",
            r->onset_C);
}

static json_t *model_json(const mf_et_model *m)
{
    json_t *p = json_object();
    for (int j = 0; j < 4; j++)
        json_object_set_new(p, m->par[j].name,
                            json_pack("{s:o, s:o, s:s}", "value",
                                      mf_json_num(m->lsq->value[j]), "stderr",
                                      m->lsq->estimated[j] ? mf_json_num(m->lsq->se[j])
                                                           : json_null(),
                                      "unit", m->par[j].unit));
    return json_pack("{s:s, s:s, s:o, s:o, s:o, s:o, s:b}", "name", m->name,
                     "equation", mf_form_find(m->name)->equation, "parameters",
                     p, "aicc", mf_json_num(m->aicc), "akaike_weight",
                     mf_json_num(m->weight), "rms_log", mf_json_num(m->rmse_log),
                     "converged", m->ok);
}

json_t *mf_report_modulus_json(const mf_modulus_result *r)
{
    json_t *sp = json_array(), *bt = json_array();
    for (size_t i = 0; i < r->n; i++) {
        const mf_specimen *s = &r->spec[i];
        int outlier = 0;
        for (size_t g = 0; g < r->ngroups; g++)
            if (i >= r->groups[g].first && i < r->groups[g].first + r->groups[g].n)
                outlier = r->groups[g].outlier == i - r->groups[g].first;
        json_array_append_new(
            sp, json_pack("{s:s, s:o, s:o, s:o, s:o, s:o, s:o, s:[o,o], s:o, s:o, s:s, s:s, s:b}",
                          "file", s->file, "temperature_C",
                          mf_json_num(s->temperature_C), "modulus_Pa",
                          mf_json_num(s->modulus_Pa), "modulus_stderr",
                          mf_json_num(s->se_Pa), "proportional_limit_strain",
                          mf_json_num(s->prop_limit_strain),
                          "proportional_limit_MPa", mf_json_num(s->prop_limit_MPa),
                          "toe_strain", mf_json_num(s->toe_strain),
                          "fit_range_strain", mf_json_num(s->fit_lo),
                          mf_json_num(s->fit_hi), "intercept_Pa",
                          mf_json_num(s->intercept_Pa), "rsquared",
                          mf_json_num(s->r2), "method", method_name(s->method),
                          "note", s->method_note, "outlier", outlier));
        json_t *last = json_array_get(sp, json_array_size(sp) - 1);
        json_object_set_new(last, "strength_Pa", mf_json_num(s->strength_Pa));
        json_object_set_new(last, "strain_at_strength", mf_json_num(s->strain_at_strength));
        json_object_set_new(last, "loading", json_string(s->loading_note));
        json_object_set_new(last, "lack_of_fit", s->lack_of_fit ? json_string(s->lof_note)
                                                                : json_null());
    }
    for (size_t g = 0; g < r->ngroups; g++) {
        const mf_temp_group *G = &r->groups[g];
        json_array_append_new(
            bt, json_pack("{s:s, s:o, s:o, s:o, s:I, s:o, s:o}", "material", G->material,
                          "temperature_C",
                          mf_json_num(G->temperature_C), "mean_Pa",
                          mf_json_num(G->mean_Pa), "sd_Pa", mf_json_num(G->sd_Pa),
                          "n", (json_int_t)G->n, "grubbs_G", mf_json_num(G->grubbs_G),
                          "grubbs_critical",
                          isfinite(G->grubbs_crit) ? json_real(G->grubbs_crit)
                                                   : json_null()));
    }
    json_t *model = json_null();
    if (r->fitted) {
        model = model_json(&r->models[r->best]);
        json_t *alt = json_array();
        for (int k = 0; k < MF_ET_MODELS; k++)
            if (k != r->best && r->models[k].lsq)
                json_array_append_new(alt, model_json(&r->models[k]));
        json_object_set_new(model, "alternatives", alt);
    }
    json_t *warnings = mf_report_warnings_json(&r->warnings);
    return json_pack("{s:o, s:o, s:o, s:o, s:{s:o, s:o, s:o, s:o, s:o, s:o, s:o, s:o, "
                     "s:o}}",
                     "warnings", warnings,
                     "specimens", sp, "by_temperature", bt, "model", model,
                     "summary", "room_C", mf_json_num(r->room_C), "E_room_Pa",
                     mf_json_num(r->E_room), "E_room_stderr",
                     mf_json_num(r->se_E_room), "T_max_C", mf_json_num(r->T_max),
                     "E_T_max_Pa", mf_json_num(r->E_max_T), "reduction",
                     mf_json_num(r->reduction), "tg_C", mf_json_num(r->tg_C),
                     "E_tg_over_E_room", mf_json_num(r->ratio_tg), "onset_C",
                     mf_json_num(r->onset_C));
}
