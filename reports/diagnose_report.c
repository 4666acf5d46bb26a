/* Text and JSON reports of a diagnosis. */
#include <math.h>
#include <string.h>

#include "matfit/report.h"
#include "matfit/report_diagnose.h"

static const mf_diag_candidate *chosen(const mf_diag_result *r)
{
    return r->best >= 0 ? &r->cand[r->best] : NULL;
}

void mf_report_diagnose(FILE *out, const mf_diag_model *m, const mf_diag_result *r)
{
    fprintf(out, "Noise floor (from the data alone): %.4g %s, AR(1) phi = %.3f "
                 "(white innovations %.4g)\n",
            r->noise_sd, m->unit, r->phi, r->innov_sd);
    fprintf(out, "Base model: rmse %.4g %s = %.2f x the floor; whitened: "
                 "Durbin-Watson %.2f, runs z %.1f\n",
            r->rmse_before, m->unit, r->rmse_before / r->noise_sd, r->dw, r->runs_z);
    if (!r->mismatch) {
        fprintf(out, "Verdict: none - the base model's residual is white at the "
                     "noise floor.\n");
        return;
    }
    fprintf(out, "Mismatch located in %zu region%s:", r->nregions,
            r->nregions == 1 ? "" : "s");
    for (size_t k = 0; k < r->nregions; k++)
        fprintf(out, " %.1f-%.1f s", r->region_from[k], r->region_to[k]);
    if (!r->nregions)
        fprintf(out, " throughout (no single stretch stands out)");
    fputc('\n', out);
    fprintf(out, "Candidates (BIC on whitened residuals; a mechanism needs "
                 "delta BIC >= 10 and to explain >= 90 %% of the variance above "
                 "the floor):\n");
    for (size_t k = 0; k < r->ncand; k++) {
        const mf_diag_candidate *c = &r->cand[k];
        fprintf(out, "    %-20s delta BIC %8.1f  weight %.3f  explains %5.1f %%  "
                     "rmse %.4g%s%s\n",
                c->mech->id, c->delta_bic, c->weight, 100 * c->explained, c->rmse,
                c->evidence ? "  (the batch's evidence)" : "",
                (int)k == r->best ? "   <- best" : "");
    }
    if (m->has_evidence && r->evid_cand >= 0) {
        const mf_diag_candidate *e = &r->cand[r->evid_cand];
        fprintf(out, "Evidence from the batch's other tests (%s):", e->mech->id);
        for (size_t j = 0; j < e->mech->nextra; j++)
            if (m->evid_quantity[j])
                fprintf(out, " %s = %.4g (from %s);", e->mech->names[j], m->evid_value[j],
                        m->evid_quantity[j]);
        fprintf(out, " the recording %s with it\n",
                r->evid_agrees ? "agrees" : "does not agree");
    }
    const mf_diag_candidate *b = chosen(r);
    if (strcmp(r->verdict, "unexplained") == 0) {
        fprintf(out, "Verdict: unexplained - no mechanism of the registry explains "
                     "the mismatch");
        if (b)
            fprintf(out, " (best partial: %s, %.0f %% of the excess)", b->mech->id,
                    100 * b->explained);
        fputs(".\n", out);
        return;
    }
    fprintf(out, "Verdict: %s - %s.\n", b->mech->id, b->mech->explanation);
    fprintf(out, "    rmse %.4g -> %.4g %s against the floor %.4g (%.0f %% of the "
                 "excess variance removed; %.0f %% remains)\n",
            r->rmse_before, r->rmse_after, m->unit, r->noise_sd, 100 * b->explained,
            100 * (1 - b->explained));
    for (size_t j = 0; j < b->mech->nextra; j++)
        fprintf(out, "    %s = %.5g +/- %.3g %s\n", b->mech->names[j],
                b->p[m->nbase + j], b->se[m->nbase + j], b->mech->units[j]);
    fprintf(out, "    the base parameters moved:");
    for (size_t j = 0; j < m->nbase; j++)
        fprintf(out, " %s %.5g -> %.5g;", m->base[j].name, r->base_p[j], b->p[j]);
    fputc('\n', out);
    if (r->runner_up >= 0)
        fprintf(out, "    runner-up: %s (delta BIC %.1f, Akaike weight %.3f)\n",
                r->cand[r->runner_up].mech->id, r->cand[r->runner_up].delta_bic,
                r->cand[r->runner_up].weight);
    for (size_t k = 0; k < r->ncand; k++)
        if (r->indistinct[k])
            fprintf(out, "    the data cannot tell it from %s; to separate them: %s\n",
                    r->cand[k].mech->id, r->cand[k].mech->experiment);
}

json_t *mf_report_diagnose_json(const mf_diag_model *m, const mf_diag_result *r)
{
    json_t *reg = json_array(), *cand = json_array();
    for (size_t k = 0; k < r->nregions; k++)
        json_array_append_new(reg, json_pack("{s:f, s:f, s:s}", "from",
                                             r->region_from[k], "to", r->region_to[k],
                                             "unit", "s"));
    for (size_t k = 0; k < r->ncand; k++) {
        const mf_diag_candidate *c = &r->cand[k];
        json_t *p = json_object();
        for (size_t j = 0; j < c->mech->nextra; j++)
            json_object_set_new(p, c->mech->names[j],
                                json_pack("{s:o, s:o, s:s}", "value",
                                          mf_json_num(c->p[m->nbase + j]), "stderr",
                                          mf_json_num(c->se[m->nbase + j]), "unit",
                                          c->mech->units[j]));
        for (size_t j = 0; j < m->nbase; j++)
            json_object_set_new(p, m->base[j].name,
                                json_pack("{s:o, s:o, s:s}", "value", mf_json_num(c->p[j]),
                                          "stderr", mf_json_num(c->se[j]), "unit",
                                          m->base[j].unit));
        json_array_append_new(
            cand, json_pack("{s:s, s:o, s:o, s:o, s:o, s:o, s:s, s:s, s:b}", "mechanism",
                            c->mech->id, "delta_bic", mf_json_num(c->delta_bic), "rmse",
                            mf_json_num(c->rmse), "akaike_weight", mf_json_num(c->weight),
                            "explained", mf_json_num(c->explained), "parameters", p,
                            "explanation", c->mech->explanation, "experiment",
                            c->mech->experiment, "indistinct", r->indistinct[k]));
        if (c->evidence)
            json_object_set_new(json_array_get(cand, json_array_size(cand) - 1), "evidence",
                                json_true());
    }
    /* what the batch's other tests said, and whether the recording agrees */
    json_t *ev = json_array();
    if (m->has_evidence && r->evid_cand >= 0) {
        const mf_diag_candidate *e = &r->cand[r->evid_cand];
        for (size_t j = 0; j < e->mech->nextra; j++)
            if (m->evid_quantity[j])
                json_array_append_new(
                    ev, json_pack("{s:s, s:s, s:o, s:b, s:b}", "quantity", m->evid_quantity[j],
                                  "parameter", e->mech->names[j], "value",
                                  mf_json_num(m->evid_value[j]), "used", 1, "agrees",
                                  r->evid_agrees));
    }
    json_t *base = json_object();
    for (size_t j = 0; j < m->nbase; j++)
        json_object_set_new(base, m->base[j].name,
                            json_pack("{s:o, s:o, s:s}", "value", mf_json_num(r->base_p[j]),
                                      "stderr", mf_json_num(r->base_se[j]), "unit",
                                      m->base[j].unit));
    const mf_diag_candidate *b = chosen(r);
    json_t *doc = json_pack("{s:b, s:s, s:o, s:o, s:o, s:o, s:o, s:o, s:o, s:o, s:o, s:o, s:o, s:s}",
                     "mismatch", r->mismatch, "verdict", r->verdict, "regions", reg,
                     "noise_floor", mf_json_num(r->noise_sd), "noise_phi",
                     mf_json_num(r->phi), "rmse_before", mf_json_num(r->rmse_before),
                     "rmse_after", mf_json_num(r->rmse_after), "delta_bic",
                     b ? mf_json_num(b->delta_bic) : json_real(0), "explained",
                     mf_json_num(r->explained), "durbin_watson", mf_json_num(r->dw),
                     "runs_z", isfinite(r->runs_z) ? json_real(r->runs_z) : json_null(),
                     "base", base, "candidates", cand, "unit", m->unit);
    if (doc)
        json_object_set_new(doc, "evidence", ev);
    else
        json_decref(ev);
    return doc;
}
