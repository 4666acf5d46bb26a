/* Text and JSON reports of an actuator calibration
 * (include/matfit/calibrate.h). */
#include <math.h>

#include "matfit/calibrate.h"
#include "matfit/report.h"

void mf_report_calibration(FILE *out, const mf_calibration *c)
{
    fprintf(out, "Calibrated (the actuator model fitted to its own recordings):\n");
    for (size_t j = 0; j < c->npar; j++) {
        const mf_cal_param *q = &c->par[j];
        fprintf(out, "    %-16s %.4g +/- %.2g %s (was %.4g; from %s; as %s)\n", q->key, q->value,
                q->se, q->unit, q->before, q->from, q->quantity);
    }
    if (c->note[0])
        fprintf(out, "    %s\n", c->note);
    if (c->warn[0])
        fprintf(out, "    warning: %s\n", c->warn);
    if (c->heating)
        fprintf(out, "Heating at %.3g V: rms %.3g degC (the recording's noise %.3g), %.3g mA "
                     "(noise %.3g)\n",
                c->heat_V, c->heat_rms_C, c->heat_noise_C, 1e3 * c->heat_rms_A,
                1e3 * c->heat_noise_A);
    if (!c->bending)
        return;
    char name[MF_HINGES_MAX + 2];
    mf_hinge_set_name(c->cal_set, name);
    fprintf(out, "Bending, calibrated on hinge set %s: rms %.3g deg (the geometry as given: "
                 "%.3g)\n",
            name, c->cal_rms_deg, c->cal_rms_default);
    if (!c->nval) {
        fprintf(out, "Validation: the recording has no other hinge set to predict\n");
        return;
    }
    fprintf(out, "Validation (the other hinge sets, predicted, not fitted):\n");
    for (size_t k = 0; k < c->nval; k++) {
        mf_hinge_set_name(c->val[k].set, name);
        fprintf(out, "    set %-4s %3zu angles: rms %.3g deg (the geometry as given: %.3g)\n",
                name, c->val[k].n, c->val[k].rms_deg, c->val[k].rms_deg_default);
    }
    if (c->nsets_found > c->nval)
        fprintf(out, "    (the first %zu of %zu sets)\n", c->nval, c->nsets_found);
}

json_t *mf_calibration_json(const mf_calibration *c)
{
    json_t *par = json_object(), *val = json_array();
    for (size_t j = 0; j < c->npar; j++) {
        const mf_cal_param *q = &c->par[j];
        json_object_set_new(par, q->key,
                            json_pack("{s:o, s:o, s:s, s:o, s:s, s:s}", "value",
                                      mf_json_num(q->value), "stderr", mf_json_num(q->se),
                                      "unit", q->unit, "before", mf_json_num(q->before),
                                      "from", q->from, "quantity", q->quantity));
    }
    for (size_t k = 0; k < c->nval; k++) {
        char name[MF_HINGES_MAX + 2];
        mf_hinge_set_name(c->val[k].set, name);
        json_array_append_new(val, json_pack("{s:s, s:I, s:o, s:o}", "set", name, "angles",
                                             (json_int_t)c->val[k].n, "rms_deg",
                                             mf_json_num(c->val[k].rms_deg),
                                             "rms_deg_default",
                                             mf_json_num(c->val[k].rms_deg_default)));
    }
    json_t *doc = json_pack("{s:o, s:o, s:s, s:[]}", "calibrated", par, "validation", val,
                            "note", c->note, "warnings");
    if (doc && c->warn[0])
        json_array_append_new(json_object_get(doc, "warnings"), json_string(c->warn));
    if (!doc)
        return NULL;
    if (c->heating)
        json_object_set_new(doc, "heating",
                            json_pack("{s:o, s:o, s:o, s:o, s:o}", "voltage_V",
                                      mf_json_num(c->heat_V), "rms_C",
                                      mf_json_num(c->heat_rms_C), "noise_C",
                                      mf_json_num(c->heat_noise_C), "rms_A",
                                      mf_json_num(c->heat_rms_A), "noise_A",
                                      mf_json_num(c->heat_noise_A)));
    if (c->bending) {
        char name[MF_HINGES_MAX + 2];
        mf_hinge_set_name(c->cal_set, name);
        json_object_set_new(doc, "bending",
                            json_pack("{s:s, s:o, s:o}", "calibration_set", name, "rms_deg",
                                      mf_json_num(c->cal_rms_deg), "rms_deg_default",
                                      mf_json_num(c->cal_rms_default)));
    }
    return doc;
}
