/* The actuator model's documents (include/matfit/report_actuator.h). */
#include "matfit/report_actuator.h"

#include <math.h>
#include <stdlib.h>

#include "matfit/constants.h"
#include "matfit/report.h"
#include "matfit/stats.h"

json_t *mf_report_heating_json(const mf_heating_result *r, const mf_materials *m,
                               const mf_hinge_geom *g, const mf_heating_options *ho)
{
    json_t *t = json_array(), *T = json_array(), *Ts = json_array(), *I = json_array();
    for (size_t k = 0; k < r->n; k++) {
        json_array_append_new(t, json_real(r->t[k]));
        json_array_append_new(T, json_real(r->T[k]));
        json_array_append_new(Ts, json_real(r->Ts[k]));
        json_array_append_new(I, json_real(r->I[k]));
    }
    json_t *doc = json_pack("{s:s, s:s, s:f, s:o, s:o, s:o, s:o, s:o, s:o, s:o, "
                     "s:o, s:o, s:o, s:o}",
                     "hinge", g->encapsulated ? "encapsulated" : "bare", "drive",
                     ho->drive == MF_DRIVE_VOLTAGE ? "voltage" : "current", "drive_value",
                     ho->value, "steady_C", mf_json_num(r->steady_C), "surface_C",
                     mf_json_num(r->steady_surface_C), "steady_current_A",
                     mf_json_num(r->steady_current_A), "steady_power_W",
                     mf_json_num(r->steady_power_W), "time_to_tg_s",
                     mf_json_num(r->time_to_tg_s), "cooling_time_s",
                     mf_json_num(r->cooling_time_s), "tg_C", mf_json_num(m->tg_C), "time_s",
                     t, "temperature_C", T, "silicone_C", Ts, "current_A", I);
    /* the two-node network behind it (docs/ACTUATOR.md) and R at steady state */
    if (doc) {
        json_object_set_new(doc, "steady_resistance_ohm", mf_json_num(r->R_ss));
        json_object_set_new(doc, "network",
                            json_pack("{s:o, s:o, s:o, s:o, s:o}", "C1_J_per_K",
                                      mf_json_num(r->C1), "C2_J_per_K", mf_json_num(r->C2),
                                      "G12_W_per_K", mf_json_num(r->G12), "H1_W_per_K",
                                      mf_json_num(r->H1), "H2_W_per_K", mf_json_num(r->H2)));
    }
    return doc;
}

/* n angles as a JSON array (a new reference). */
static json_t *angles(const double *v, int n)
{
    json_t *a = json_array();
    for (int k = 0; a && k < n; k++)
        json_array_append_new(a, json_real(v[k]));
    return a;
}

json_t *mf_report_bending_row_json(const mf_bending_row *row, unsigned active)
{
    char an[MF_HINGES_MAX + 2];
    mf_hinge_set_name(active, an);
    json_t *sx = json_array(), *sy = json_array();
    for (size_t k = 0; k < row->nshape; k++) {
        json_array_append_new(sx, json_real(row->shape_x[k]));
        json_array_append_new(sy, json_real(row->shape_y[k]));
    }
    return json_pack("{s:f, s:s, s:o, s:f, s:f, s:f, s:o, s:o, s:f, s:i}",
                     "pressure_psi", row->pressure_Pa / MF_PA_PER_PSI, "active", an,
                     "joint_deg", angles(row->joint_deg, row->nhinges), "tip_x_mm", row->tip_x_mm, "tip_y_mm", row->tip_y_mm, "tip_angle_deg",
                     row->tip_angle_deg, "shape_x_mm", sx, "shape_y_mm", sy,
                     "silicone_stretch", row->silicone_stretch, "silicone_hinge",
                     row->silicone_hinge);
}

json_t *mf_report_bending_json(double hinge_T_C, int nonlinear, json_t *rows)
{
    return json_pack("{s:f, s:s, s:o}", "hinge_temperature_C", hinge_T_C, "silicone",
                     nonlinear ? "ogden" : "linearised", "rows", rows);
}

json_t *mf_report_lock_json(const mf_lock_result *r, double pressure_Pa, unsigned active,
                            double tolerance_deg)
{
    char an[MF_HINGES_MAX + 2];
    mf_hinge_set_name(active, an);
    json_t *doc = json_pack("{s:f, s:s, s:o, s:o, s:f, s:i}", "pressure_psi",
                            pressure_Pa / MF_PA_PER_PSI, "active", an, "active_joint_deg",
                            angles(r->active_deg, r->nhinges), "locked_joint_deg",
                            angles(r->locked_deg, r->nhinges), "tolerance_deg", tolerance_deg,
                            "paper_payload_g", (int)MF_PAPER_PAYLOAD_G);
    if (doc)
        json_object_set_new(doc, "silicone_stretch", json_real(r->silicone_stretch));
    /* each hinge: bent at what temperature, how much of it the glass held */
    json_t *h = json_array();
    for (int k = 0; h && k < r->nhinges; k++)
        json_array_append_new(h, json_pack("{s:i, s:f, s:f, s:f, s:f, s:f, s:f}", "hinge", k + 1,
                                           "temperature_C", r->temperature_C[k], "fixity",
                                           r->fixity[k], "active_deg", r->active_deg[k],
                                           "fixed_deg", r->fixed_deg[k], "locked_deg",
                                           r->locked_deg[k], "recovered_deg",
                                           r->recovered_deg[k]));
    if (doc)
        json_object_set_new(doc, "hinges", h);
    else
        json_decref(h);
    return doc;
}

void mf_report_comparison(FILE *fp, const mf_bending_comparison *c, const char *file)
{
    json_t *doc = mf_report_comparison_json(c, file);
    mf_report_comparison_doc(fp, doc);
    json_decref(doc);
}

/* A document's number, NAN for null (an angle the recording lacks). */
static double num(const json_t *v)
{
    return json_is_number(v) ? json_number_value(v) : NAN;
}

void mf_report_comparison_doc(FILE *fp, const json_t *cmp)
{
    if (!cmp)
        return;
    json_t *rows = json_object_get(cmp, "rows");
    fprintf(fp, "Comparison with %s:\n    %6s %6s  %-21s  %-21s\n",
            json_string_value(json_object_get(cmp, "file")), "psi", "active", "recorded (deg)",
            "predicted (deg)");
    size_t i, nw = 0;
    json_t *r;
    double *hw = malloc((3 * json_array_size(rows) + 1) * sizeof *hw), big = 0;
    json_array_foreach(rows, i, r)
    {
        json_t *rec = json_object_get(r, "recorded_deg"), *pre = json_object_get(r, "predicted_deg"),
               *ci = json_object_get(r, "predicted_deg_ci95");
        fprintf(fp, "    %6.1f %6s ", num(json_object_get(r, "pressure_psi")),
                json_string_value(json_object_get(r, "active")));
        for (int h = 0; h < MF_HINGES; h++)
            fprintf(fp, " %6.1f", num(json_array_get(rec, (size_t)h)));
        fprintf(fp, "  ");
        for (int h = 0; h < MF_HINGES; h++) {
            fprintf(fp, " %6.1f", num(json_array_get(pre, (size_t)h)));
            json_t *pr = json_array_get(ci, (size_t)h);
            double w = 0.5 * (num(json_array_get(pr, 1)) - num(json_array_get(pr, 0)));
            if (hw && isfinite(w)) {
                hw[nw++] = w;
                big = fmax(big, w);
            }
        }
        fputc('\n', fp);
    }
    fprintf(fp, "    rms difference %.2f deg over %.0f angles\n",
            num(json_object_get(cmp, "rms_deg")), num(json_object_get(cmp, "angles")));
    if (nw)
        fprintf(fp, "    the predictions' 95 %% intervals: +/- %.2g deg (median), up to +/- "
                    "%.2g\n", mf_median(hw, nw), big);
    free(hw);
}

json_t *mf_report_comparison_json(const mf_bending_comparison *c, const char *file)
{
    json_t *rows = json_array();
    for (size_t i = 0; i < c->n; i++) {
        const mf_bending_compare_row *r = &c->row[i];
        char an[MF_HINGES_MAX + 2];
        mf_hinge_set_name(r->active, an);
        json_t *rec = json_array(), *pre = json_array();
        for (int h = 0; h < MF_HINGES; h++) {
            json_array_append_new(rec, mf_json_num(r->recorded_deg[h]));
            json_array_append_new(pre, json_real(r->predicted_deg[h]));
        }
        json_array_append_new(rows, json_pack("{s:f, s:s, s:o, s:o}", "pressure_psi",
                                              r->pressure_psi, "active", an, "recorded_deg",
                                              rec, "predicted_deg", pre));
    }
    return json_pack("{s:s, s:o, s:I, s:o}", "file", file, "rms_deg", mf_json_num(c->rms_deg),
                     "angles", (json_int_t)c->nangles, "rows", rows);
}
