/* Text and JSON reports of the hyperelastic fits. */
#include <math.h>

#include "matfit/report.h"
#include "matfit/report_mechanical.h"

static const char convention[] =
    "Ogden: W = sum mu_i/alpha_i*(l1^alpha_i + l2^alpha_i + l3^alpha_i - 3), "
    "initial shear modulus sum mu_i*alpha_i/2 (Abaqus/CalculiX write "
    "2*mu_i/alpha_i^2: their mu_i is alpha_i*mu_i/2 of these)";

static void model_line(FILE *out, const mf_hyper_model *m, int chosen)
{
    char modes[96] = "";
    size_t o = 0;
    for (int k = 0; k < MF_NMODES; k++)
        if (isfinite(m->mode_rms[k]))
            o += (size_t)snprintf(modes + o, sizeof modes - o, "%s%s %.2f %%",
                                  o ? ", " : "", mf_mode_name(k), 100 * m->mode_rms[k]);
    fprintf(out, "    %-14s AICc %9.2f  rel. rms %6.2f %% (%s)  mu0 %.4g MPa%s\n",
            m->name, m->aicc, 100 * m->rel_rms, modes, m->mu0 / 1e6,
            chosen ? "   <- chosen" : "");
}

static void validation(const mf_hyper_model *m, const mf_hyper_data *v,
                       double out[MF_NMODES])
{
    double mu[3], al[3];
    for (int k = 0; k < m->N; k++) {
        mu[k] = m->p[2 * k];
        al[k] = m->p[2 * k + 1];
    }
    mf_hyper_rel_rms(v, m->N, mu, al, out);
}

void mf_report_hyper(FILE *out, const mf_hyper_result *r,
                     const mf_hyper_data *validate)
{
    fprintf(out, "Incompressible hyperelastic fit, %s residuals; convention: "
                 "%s\n",
            r->weight == MF_WEIGHT_RELATIVE ? "relative" : "absolute", convention);
    if (r->weight_note[0])
        fprintf(out, "Weights: %s\n", r->weight_note);
    mf_report_warnings(out, &r->warnings);
    const mf_hyper_model *b = &r->ogden[r->best];
    fprintf(out, "Chosen: Ogden N = %d\n", b->N);
    for (int k = 0; k < b->N; k++)
        fprintf(out, "    mu%d = %.6g +/- %.3g MPa   alpha%d = %.6g +/- %.3g\n",
                k + 1, b->p[2 * k] / 1e6, b->se[2 * k] / 1e6, k + 1,
                b->p[2 * k + 1], b->se[2 * k + 1]);
    fprintf(out, "    initial shear modulus mu0 = %.5g +/- %.3g MPa\n",
            b->mu0 / 1e6, b->se_mu0 / 1e6);
    /* only the modes the data hold */
    fprintf(out, "    per mode relative rms:");
    for (int md = 0, first = 1; md < MF_NMODES; md++)
        if (isfinite(b->mode_rms[md])) {
            fprintf(out, "%s %s %.2f %%", first ? "" : ",", mf_mode_name(md),
                    100 * b->mode_rms[md]);
            first = 0;
        }
    fputc('\n', out);
    fprintf(out, "    Drucker-stable for stretch %.3g to %.3g%s%s\n", b->stable_lo,
            b->stable_hi, b->note[0] ? "; " : "", b->note);
    const mf_hyper_influence *inf = &r->influence;
    if (isfinite(inf->dmu0_linear))
        fprintf(out, "    most influential point: %s stretch %.4g (leverage %.2f): without it "
                     "mu0 would move by %.3g MPa (linearised)%s\n",
                mf_mode_name(inf->mode), inf->stretch, inf->leverage, inf->dmu0_linear * 1e-6,
                isfinite(inf->mu0_without) ? ", refitted" : "");
    if (isfinite(r->mu_initial))
        fprintf(out, "    the data's initial slope: mu = %.5g +/- %.2g MPa (neo-Hookean below "
                     "stretch 1.1)\n", r->mu_initial * 1e-6, r->se_mu_initial * 1e-6);
    fprintf(out, "Ogden N = 1, 2, 3 and the classical models:\n");
    for (int k = 0; k < 3; k++)
        if (r->ogden[k].ok)
            model_line(out, &r->ogden[k], k == r->best);
    for (int k = 0; k < 3; k++)
        if (r->cmp[k].ok)
            model_line(out, &r->cmp[k], 0);
    for (int k = 0; k < 3; k++)
        if (r->ogden[k].unstable_in_data || r->ogden[k].at_bound)
            fprintf(out, "    %s: %s\n", r->ogden[k].name, r->ogden[k].note);
    if (validate && validate->n) {
        double e[MF_NMODES];
        validation(b, validate, e);
        fprintf(out, "Validation on recordings not fitted:\n");
        for (int m = 0; m < MF_NMODES; m++)
            if (validate->count[m])
                fprintf(out, "    %-12s relative rms %.2f %%%s\n", mf_mode_name(m),
                        100 * e[m], e[m] > 0.2 ? "   WARNING: predicted badly" : "");
    }
}

static json_t *model_json(const mf_hyper_model *m)
{
    json_t *p = json_array(), *se = json_array(), *modes = json_object();
    for (size_t j = 0; j < m->np; j++) {
        json_array_append_new(p, mf_json_num(m->p[j]));
        json_array_append_new(se, mf_json_num(m->se[j]));
    }
    for (int k = 0; k < MF_NMODES; k++)
        json_object_set_new(modes, mf_mode_name(k), mf_json_num(m->mode_rms[k]));
    json_t *o = json_pack("{s:s, s:o, s:o, s:o, s:o, s:o, s:o, s:b}", "name",
                          m->name, "parameters", p, "stderr", se, "aicc",
                          mf_json_num(m->aicc), "relative_rms",
                          mf_json_num(m->rel_rms), "mode_relative_rms", modes,
                          "initial_shear_modulus_Pa", mf_json_num(m->mu0),
                          "stable_in_data", !m->unstable_in_data);
    if (o && m->N) {
        json_object_set_new(o, "exponent_at_bound", json_boolean(m->at_bound));
        if (m->note[0])
            json_object_set_new(o, "note", json_string(m->note));
    }
    return o;
}

json_t *mf_report_hyper_json(const mf_hyper_result *r, const mf_hyper_data *validate)
{
    const mf_hyper_model *b = &r->ogden[r->best];
    json_t *mu = json_array(), *al = json_array(), *smu = json_array(),
           *sal = json_array(), *modes = json_object(), *alts = json_array();
    for (int k = 0; k < b->N; k++) {
        json_array_append_new(mu, mf_json_num(b->p[2 * k]));
        json_array_append_new(al, mf_json_num(b->p[2 * k + 1]));
        json_array_append_new(smu, mf_json_num(b->se[2 * k]));
        json_array_append_new(sal, mf_json_num(b->se[2 * k + 1]));
    }
    for (int k = 0; k < MF_NMODES; k++)
        json_object_set_new(modes, mf_mode_name(k), mf_json_num(b->mode_rms[k]));
    for (int k = 0; k < 3; k++)
        if (r->ogden[k].ok)
            json_array_append_new(alts, model_json(&r->ogden[k]));
    for (int k = 0; k < 3; k++)
        if (r->cmp[k].ok)
            json_array_append_new(alts, model_json(&r->cmp[k]));
    json_t *doc = json_pack(
        "{s:s, s:i, s:s, s:o, s:o, s:o, s:o, s:o, s:o, s:{s:o, s:o}, s:o, "
        "s:o, s:o}",
        "convention", convention, "terms", b->N, "weight",
        r->weight == MF_WEIGHT_RELATIVE ? "relative" : "absolute", "mu_Pa", mu,
        "mu_stderr", smu, "alpha", al, "alpha_stderr", sal,
        "initial_shear_modulus_Pa", mf_json_num(b->mu0),
        "initial_shear_modulus_stderr", mf_json_num(b->se_mu0), "stable_range",
        "stretch_min", mf_json_num(b->stable_lo), "stretch_max",
        mf_json_num(b->stable_hi), "mode_relative_rms", modes, "models", alts,
        "warnings", mf_report_warnings_json(&r->warnings));
    json_object_set_new(doc, "weight_note", json_string(r->weight_note));
    json_object_set_new(doc, "initial_slope_shear_modulus_Pa", mf_json_num(r->mu_initial));
    json_object_set_new(doc, "initial_slope_shear_modulus_stderr",
                        mf_json_num(r->se_mu_initial));
    const mf_hyper_influence *inf = &r->influence;
    if (isfinite(inf->dmu0_linear))
        json_object_set_new(
            doc, "most_influential_point",
            json_pack("{s:o, s:o, s:s, s:o, s:o, s:o, s:o, s:b}", "stretch",
                      mf_json_num(inf->stretch), "stress_Pa", mf_json_num(inf->stress_Pa), "mode",
                      mf_mode_name(inf->mode), "leverage", mf_json_num(inf->leverage),
                      "mu0_change_linear_Pa", mf_json_num(inf->dmu0_linear), "mu0_without_Pa",
                      mf_json_num(inf->mu0_without), "mu0_without_stderr",
                      mf_json_num(inf->se_mu0_without), "dominates", inf->dominates));
    if (validate && validate->n) {
        double e[MF_NMODES];
        validation(b, validate, e);
        json_t *v = json_object();
        for (int m = 0; m < MF_NMODES; m++)
            if (validate->count[m])
                json_object_set_new(v, mf_mode_name(m), mf_json_num(e[m]));
        json_object_set_new(doc, "validation_relative_rms", v);
    }
    return doc;
}

void mf_report_hyper_strength(FILE *out, size_t n, double strength_Pa, double se,
                              double stretch, double stretch_se)
{
    if (!n)
        return;
    fprintf(out, "Tensile strength (ASTM D412, %zu recording%s pulled to break): %.4g", n,
            n > 1 ? "s" : "", strength_Pa * 1e-6);
    if (isfinite(se))
        fprintf(out, " +/- %.2g", se * 1e-6);
    fprintf(out, " MPa at stretch %.4g", stretch);
    if (isfinite(stretch_se))
        fprintf(out, " +/- %.2g", stretch_se);
    fprintf(out, "%s\n", n > 1 ? "" : " (one recording: no scatter, no standard error)");
}

json_t *mf_report_hyper_strength_json(size_t n, double strength_Pa, double se, double stretch,
                                      double stretch_se)
{
    return json_pack("{s:I, s:o, s:o, s:o, s:o}", "files", (json_int_t)n, "strength_Pa",
                     mf_json_num(strength_Pa), "stderr", mf_json_num(se), "break_stretch",
                     mf_json_num(stretch), "break_stretch_stderr", mf_json_num(stretch_se));
}
