/* Text and JSON reports of the TMA fit. */
#include <math.h>

#include "matfit/report.h"
#include "matfit/report_thermal.h"

void mf_report_tma(FILE *out, const mf_tma_result *r)
{
    fprintf(out, "TMA (ASTM E831), initial height %.4g mm, %zu points; model "
                 "by BIC: %s (BIC sharp %.2f, blended %.2f)\n",
            r->L0_mm, r->n, r->best->smooth ? "smoothly blended" : "sharp",
            r->sharp.bic, r->blended.bic);
    if (r->transformation) {
        fprintf(out, "    TRANSFORMATION: the strain falls as the temperature rises between %.1f and "
                     "%.1f degC (a phase change or shrinkage): not a glass transition;\n"
                     "    the linear regions:\n",
                r->contraction[0], r->contraction[1]);
        for (size_t k = 0; k < r->nregions; k++)
            fprintf(out, "      %7.1f-%7.1f degC  CTE %.5g +/- %.3g um/(m*K)\n",
                    r->regions[k].from, r->regions[k].to, r->regions[k].cte * 1e6,
                    r->regions[k].se * 1e6);
        if (r->regions_left_out)
            fprintf(out, "      (%zu more regions not listed)\n", r->regions_left_out);
        fprintf(out, "    the two-line model (for comparison only):\n");
    }
    fprintf(out, "    CTE below  %.5g +/- %.3g um/(m*K)\n", r->cte_below * 1e6,
            r->se_below * 1e6);
    fprintf(out, "    CTE above  %.5g +/- %.3g um/(m*K)\n", r->cte_above * 1e6,
            r->se_above * 1e6);
    fprintf(out, "    %s %.2f +/- %.2f degC; blend width %.3g K\n",
            r->transformation ? "break of the two lines" : "Tg by TMA (intersection)",
            r->break_C, r->se_break, r->width_C);
    fprintf(out, "    linear ranges %.1f-%.1f and %.1f-%.1f degC: E831 mean "
                 "coefficients %.5g and %.5g um/(m*K)\n",
            r->below_range[0], r->below_range[1], r->above_range[0],
            r->above_range[1], r->e831_below * 1e6, r->e831_above * 1e6);
    fprintf(out, "    rmse %.3g um; %s\n", r->rmse_um, r->reason);
    mf_report_warnings(out, &r->warnings);
}

static json_t *checks_json(const mf_tma_result *r);

json_t *mf_report_tma_json(const mf_tma_result *r)
{
    json_t *doc = json_pack(
        "{s:o, s:o, s:o, s:o, s:o, s:o, s:s, s:o, s:[f,f], s:[f,f], s:o, s:o, "
        "s:o, s:o, s:{s:o, s:o}, s:o}",
        "cte_below_per_C", mf_json_num(r->cte_below), "cte_below_stderr",
        mf_json_num(r->se_below), "cte_above_per_C", mf_json_num(r->cte_above),
        "cte_above_stderr", mf_json_num(r->se_above), "break_C",
        mf_json_num(r->break_C), "break_stderr", mf_json_num(r->se_break),
        "model", r->best->smooth ? "blended" : "sharp", "width_C",
        mf_json_num(r->width_C), "below_range_C", r->below_range[0],
        r->below_range[1], "above_range_C", r->above_range[0],
        r->above_range[1], "e831_below_per_C", mf_json_num(r->e831_below),
        "e831_above_per_C", mf_json_num(r->e831_above), "rmse_um",
        mf_json_num(r->rmse_um), "initial_height_mm", mf_json_num(r->L0_mm),
        "bic", "sharp", mf_json_num(r->sharp.bic), "blended",
        mf_json_num(r->blended.bic), "fit", mf_report_lsq_json(r->best->lsq));
    json_object_set_new(doc, "checks", checks_json(r));
    json_object_set_new(doc, "warnings", mf_report_warnings_json(&r->warnings));
    return doc;
}

/* The honesty checks beside the fit: the single line, a transformation. */
static json_t *checks_json(const mf_tma_result *r)
{
    json_t *regions = json_array();
    for (size_t k = 0; k < r->nregions; k++)
        json_array_append_new(regions,
                              json_pack("{s:o, s:o, s:o, s:o}", "from_C",
                                        mf_json_num(r->regions[k].from), "to_C",
                                        mf_json_num(r->regions[k].to), "cte_per_C",
                                        mf_json_num(r->regions[k].cte), "cte_stderr",
                                        mf_json_num(r->regions[k].se)));
    return json_pack("{s:o, s:o, s:b, s:o, s:o}", "bic_line", mf_json_num(r->bic_line),
                     "cte_line_per_C", mf_json_num(r->cte_line), "transformation",
                     r->transformation, "contraction_C",
                     r->transformation ? json_pack("[o,o]", mf_json_num(r->contraction[0]),
                                                   mf_json_num(r->contraction[1]))
                                       : json_null(),
                     "regions", regions);
}
