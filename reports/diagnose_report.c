/* Text and JSON reports of a diagnosis. */
#include <math.h>
#include <string.h>

#include "matfit/report.h"
#include "matfit/report_diagnose.h"

static const mf_diag_candidate *chosen(const mf_diag_result *r)
{
    return r->best >= 0 ? &r->cand[r->best] : NULL;
}

static const char *tunit(const mf_diag_model *m) { return m->t_unit ? m->t_unit : "s"; }

/* The mechanisms of c in order (one or two), into mech[2]; their count. */
static size_t mechs_of(const mf_diag_candidate *c, const mf_mechanism *mech[2])
{
    mech[0] = c->mech;
    mech[1] = c->mech2;
    return c->mech2 ? 2 : 1;
}

/* The first extra parameter of mechanism me in c's parameter vector. */
static size_t extra_at(const mf_diag_model *m, const mf_diag_candidate *c,
                       const mf_mechanism *me)
{
    size_t off = m->nbase;
    for (size_t k = 0; k < m->nmech; k++) {
        if (&m->mech[k] == me)
            return off;
        if (c->mask & (1u << k))
            off += m->mech[k].nextra;
    }
    return off;
}

/* Pairs of base parameters too correlated for the protocol to separate. */
static int correlated(const mf_diag_model *m, const mf_diag_result *r, size_t a, size_t b)
{
    return fabs(r->base_corr[a * m->nbase + b]) > 0.95;
}

static void report_limits(FILE *out, const mf_diag_model *m, const mf_diag_result *r)
{
    if (!r->nlimits)
        return;
    fprintf(out, "Detection limits (50 %% detection over realisations of this "
                 "recording's noise, injected into the base fit):\n");
    for (size_t k = 0; k < r->nlimits; k++) {
        const mf_diag_limit *l = &r->limit[k];
        if (l->at_most)
            fprintf(out, "    a %s is seen here at %s = %.3g %s (the verdict's); the "
                    "injected noise placed no limit below it, so the limit is at most "
                    "that\n", l->mech->id, l->parameter, l->value, l->unit);
        else if (isfinite(l->value))
            fprintf(out, "    a %s with %s under %.3g %s would not be seen here\n",
                    l->mech->id, l->parameter, l->value, l->unit);
        else
            fprintf(out, "    a %s would not be seen here even at %s = %.3g %s\n",
                    l->mech->id, l->parameter, l->largest, l->unit);
    }
    int any = 0;
    for (size_t k = 0; k < r->nlimits; k++)
        if (r->limit[k].advise) {
            if (!any++)
                fprintf(out, "Protocol advice:\n");
            fprintf(out, "    %s: effects as large as %.3g %s would be missed; %s\n",
                    r->limit[k].mech->id, r->limit[k].mech->typical, r->limit[k].unit,
                    r->limit[k].mech->advice);
        }
    for (size_t a = 0; a < m->nbase; a++)
        for (size_t b = a + 1; b < m->nbase; b++)
            if (correlated(m, r, a, b)) {
                if (!any++)
                    fprintf(out, "Protocol advice:\n");
                fprintf(out, "    %s and %s are correlated at %.2f in the base fit: a "
                             "second drive level (another current step) would "
                             "separate them\n",
                        m->base[a].name, m->base[b].name, r->base_corr[a * m->nbase + b]);
            }
}

static void report_empirical(FILE *out, const mf_diag_model *m, const mf_diag_result *r)
{
    const mf_diag_empirical *e = &r->empirical;
    if (!e->ok)
        return;
    fprintf(out, "Empirical block (not physics we know): %s - %s\n", e->form, e->description);
    fprintf(out, "   ");
    for (size_t j = 0; j < e->np; j++)
        fprintf(out, " %s = %.4g %s;", e->names[j], e->value[j], e->units[j]);
    fputc('\n', out);
    fprintf(out, "    it removes %.0f %% of the excess variance: rmse %.4g -> %.4g %s "
                 "(delta BIC %.1f)\n",
            100 * e->explains, r->rmse_before, e->rmse_after, m->unit, e->delta_bic);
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
        report_limits(out, m, r);
        return;
    }
    fprintf(out, "Mismatch located in %zu region%s:", r->nregions_found,
            r->nregions_found == 1 ? "" : "s");
    for (size_t k = 0; k < r->nregions; k++)
        fprintf(out, " %.4g-%.4g %s", r->region_from[k], r->region_to[k], tunit(m));
    if (r->nregions_found > r->nregions)
        fprintf(out, " (the first %zu listed)", r->nregions);
    if (!r->nregions_found)
        fprintf(out, " throughout (no single stretch stands out)");
    fputc('\n', out);
    fprintf(out, "Candidates (BIC on whitened residuals; a mechanism needs "
                 "delta BIC >= 10 and to explain >= 90 %% of the variance above "
                 "the floor; a second one is added when the pair gains 10 more):\n");
    for (size_t k = 0; k < r->ncand; k++) {
        const mf_diag_candidate *c = &r->cand[k];
        fprintf(out, "    %-20s delta BIC %8.1f  weight %.3f  explains %5.1f %%  "
                     "rmse %.4g%s%s\n",
                c->id, c->delta_bic, c->weight, 100 * c->explained, c->rmse,
                c->evidence ? "  (the batch's evidence)" : "",
                (int)k == r->best ? "   <- best" : "");
        if (c->implausible)
            fprintf(out, "        not an explanation: %s\n", c->implausible_why);
    }
    if (m->has_evidence && r->evid_cand >= 0) {
        const mf_diag_candidate *e = &r->cand[r->evid_cand];
        fprintf(out, "Evidence from the batch's other tests (%s):", e->mech->id);
        for (size_t j = 0; j < e->mech->nextra; j++)
            if (m->evid_quantity[j])
                fprintf(out, " %s = %.4g +/- %.2g (from %s; the recording alone %.4g, z %.1f);",
                        e->mech->names[j], r->evid_value[j], r->evid_se[j],
                        m->evid_quantity[j], r->evid_free[j], r->evid_z[j]);
        fprintf(out, " the recording %s with it\n",
                r->evid_agrees ? "agrees" : "does not agree");
    }
    const mf_diag_candidate *b = chosen(r);
    if (strcmp(r->verdict, "unexplained") == 0) {
        fprintf(out, "Verdict: unexplained - no mechanism of the registry explains "
                     "the mismatch");
        if (b)
            fprintf(out, " (best partial: %s, %.0f %% of the excess)", b->id,
                    100 * b->explained);
        fputs(".\n", out);
        report_empirical(out, m, r);
        report_limits(out, m, r);
        return;
    }
    const mf_mechanism *mech[2];
    size_t nm = mechs_of(b, mech);
    if (nm == 1)
        fprintf(out, "Verdict: %s - %s.\n", b->id, b->mech->explanation);
    else
        fprintf(out, "Verdict: %s - two mechanisms at once: %s; and %s.\n", b->id,
                mech[0]->explanation, mech[1]->explanation);
    fprintf(out, "    rmse %.4g -> %.4g %s against the floor %.4g (%.0f %% of the "
                 "excess variance removed; %.0f %% remains)\n",
            r->rmse_before, r->rmse_after, m->unit, r->noise_sd, 100 * b->explained,
            100 * (1 - b->explained));
    if (nm == 2)
        fprintf(out, "    the pair gains delta BIC %.1f over %s alone\n", b->delta_bic_pair,
                mech[0]->id);
    for (size_t q = 0; q < nm; q++) {
        size_t off = extra_at(m, b, mech[q]);
        for (size_t j = 0; j < mech[q]->nextra; j++)
            fprintf(out, "    %s%s%s = %.5g +/- %.3g %s\n", nm == 2 ? mech[q]->id : "",
                    nm == 2 ? ": " : "", mech[q]->names[j], b->p[off + j], b->se[off + j],
                    mech[q]->units[j]);
    }
    fprintf(out, "    the base parameters moved:");
    for (size_t j = 0; j < m->nbase; j++)
        fprintf(out, " %s %.5g -> %.5g;", m->base[j].name, r->base_p[j], b->p[j]);
    fputc('\n', out);
    if (r->runner_up >= 0)
        fprintf(out, "    runner-up: %s (delta BIC %.1f, Akaike weight %.3f)\n",
                r->cand[r->runner_up].id, r->cand[r->runner_up].delta_bic,
                r->cand[r->runner_up].weight);
    for (size_t k = 0; k < r->ncand; k++)
        if (r->indistinct[k])
            fprintf(out, "    the data cannot tell it from %s; to separate them: %s\n",
                    r->cand[k].id, r->cand[k].mech->experiment);
    report_limits(out, m, r);
}

static json_t *pval(double v, double se, const char *unit)
{
    return json_pack("{s:o, s:o, s:s}", "value", mf_json_num(v), "stderr", mf_json_num(se),
                     "unit", unit);
}

static json_t *candidate_json(const mf_diag_model *m, const mf_diag_result *r, size_t k)
{
    const mf_diag_candidate *c = &r->cand[k];
    const mf_mechanism *mech[2];
    size_t nm = mechs_of(c, mech);
    json_t *p = json_object(), *ids = json_array();
    for (size_t q = 0; q < nm; q++) {
        json_array_append_new(ids, json_string(mech[q]->id));
        size_t off = extra_at(m, c, mech[q]);
        for (size_t j = 0; j < mech[q]->nextra; j++)
            json_object_set_new(p, mech[q]->names[j],
                                pval(c->p[off + j], c->se[off + j], mech[q]->units[j]));
    }
    for (size_t j = 0; j < m->nbase; j++)
        json_object_set_new(p, m->base[j].name, pval(c->p[j], c->se[j], m->base[j].unit));
    json_t *o = json_pack("{s:s, s:o, s:o, s:o, s:o, s:o, s:o, s:s, s:s, s:b}", "mechanism",
                          c->id, "mechanisms", ids, "delta_bic", mf_json_num(c->delta_bic),
                          "rmse", mf_json_num(c->rmse), "akaike_weight",
                          mf_json_num(c->weight), "explained", mf_json_num(c->explained),
                          "parameters", p, "explanation", c->mech->explanation,
                          "experiment", c->mech->experiment, "indistinct", r->indistinct[k]);
    if (o)
        json_object_set_new(o, "implausible", c->implausible
                                                  ? json_string(c->implausible_why)
                                                  : json_null());
    if (o && c->evidence)
        json_object_set_new(o, "evidence", json_true());
    if (o && nm == 2)
        json_object_set_new(o, "delta_bic_over_single", mf_json_num(c->delta_bic_pair));
    return o;
}

static json_t *empirical_json(const mf_diag_result *r)
{
    const mf_diag_empirical *e = &r->empirical;
    if (!e->ok)
        return json_null();
    json_t *p = json_object();
    for (size_t j = 0; j < e->np; j++)
        json_object_set_new(p, e->names[j],
                            json_pack("{s:o, s:s}", "value", mf_json_num(e->value[j]), "unit",
                                      e->units[j]));
    return json_pack("{s:s, s:s, s:o, s:o, s:o, s:o}", "form", e->form, "description",
                     e->description, "parameters", p, "explains", mf_json_num(e->explains),
                     "rmse_after", mf_json_num(e->rmse_after), "delta_bic",
                     mf_json_num(e->delta_bic));
}

static json_t *limits_json(const mf_diag_model *m, const mf_diag_result *r, json_t **advice)
{
    json_t *o = json_object();
    *advice = json_array();
    for (size_t k = 0; k < r->nlimits; k++) {
        const mf_diag_limit *l = &r->limit[k];
        json_object_set_new(o, l->mech->id,
                            json_pack("{s:s, s:o, s:s, s:o, s:o, s:b, s:b}", "parameter",
                                      l->parameter, "value", mf_json_num(l->value), "unit",
                                      l->unit, "largest_tried", mf_json_num(l->largest),
                                      "typical", mf_json_num(l->mech->typical), "advise",
                                      l->advise, "at_most", l->at_most));
        if (l->advise)
            json_array_append_new(*advice, json_pack("{s:s, s:s}", "mechanism", l->mech->id,
                                                     "advice", l->mech->advice));
    }
    for (size_t a = 0; a < m->nbase; a++)
        for (size_t b = a + 1; b < m->nbase; b++)
            if (correlated(m, r, a, b))
                json_array_append_new(
                    *advice, json_pack("{s:[s,s], s:o, s:s}", "parameters", m->base[a].name,
                                       m->base[b].name, "correlation",
                                       mf_json_num(r->base_corr[a * m->nbase + b]), "advice",
                                       "a second drive level (another current step) would "
                                       "separate them"));
    return o;
}

json_t *mf_report_diagnose_json(const mf_diag_model *m, const mf_diag_result *r)
{
    json_t *reg = json_array(), *cand = json_array();
    for (size_t k = 0; k < r->nregions; k++)
        json_array_append_new(reg, json_pack("{s:f, s:f, s:s}", "from",
                                             r->region_from[k], "to", r->region_to[k],
                                             "unit", tunit(m)));
    for (size_t k = 0; k < r->ncand; k++)
        json_array_append_new(cand, candidate_json(m, r, k));
    /* what the batch's other tests said, and whether the recording agrees */
    json_t *ev = json_array();
    if (m->has_evidence && r->evid_cand >= 0) {
        const mf_diag_candidate *e = &r->cand[r->evid_cand];
        for (size_t j = 0; j < e->mech->nextra; j++)
            if (m->evid_quantity[j])
                json_array_append_new(
                    ev, json_pack("{s:s, s:s, s:o, s:o, s:o, s:o, s:b, s:b}", "quantity",
                                  m->evid_quantity[j], "parameter", e->mech->names[j],
                                  "value", mf_json_num(r->evid_value[j]), "stderr",
                                  mf_json_num(r->evid_se[j]), "recording_value",
                                  mf_json_num(r->evid_free[j]), "z", mf_json_num(r->evid_z[j]),
                                  "used", 1, "agrees", r->evid_agrees));
    }
    json_t *base = json_object();
    for (size_t j = 0; j < m->nbase; j++)
        json_object_set_new(base, m->base[j].name, pval(r->base_p[j], r->base_se[j],
                                                        m->base[j].unit));
    const mf_diag_candidate *b = chosen(r);
    json_t *ids = json_array();
    if (b && strcmp(r->verdict, "unexplained") != 0 && strcmp(r->verdict, "none") != 0) {
        json_array_append_new(ids, json_string(b->mech->id));
        if (b->mech2)
            json_array_append_new(ids, json_string(b->mech2->id));
    }
    json_t *doc = json_pack("{s:b, s:s, s:o, s:o, s:o, s:o, s:o, s:o, s:o, s:o, s:o, s:o, s:o, s:s}",
                     "mismatch", r->mismatch, "verdict", r->verdict, "regions", reg,
                     "noise_floor", mf_json_num(r->noise_sd), "noise_phi",
                     mf_json_num(r->phi), "rmse_before", mf_json_num(r->rmse_before),
                     "rmse_after", mf_json_num(r->rmse_after), "delta_bic",
                     b ? mf_json_num(b->delta_bic) : json_real(0), "explained",
                     mf_json_num(r->explained), "durbin_watson", mf_json_num(r->dw),
                     "runs_z", isfinite(r->runs_z) ? json_real(r->runs_z) : json_null(),
                     "base", base, "candidates", cand, "unit", m->unit);
    if (!doc) {
        json_decref(ev);
        json_decref(ids);
        return NULL;
    }
    json_object_set_new(doc, "evidence", ev);
    json_object_set_new(doc, "mechanisms", ids);
    json_object_set_new(doc, "regions_found", json_integer((json_int_t)r->nregions_found));
    json_object_set_new(doc, "empirical", empirical_json(r));
    if (r->nlimits) {
        json_t *advice;
        json_object_set_new(doc, "detection_limits", limits_json(m, r, &advice));
        json_object_set_new(doc, "advice", advice);
    }
    return doc;
}
