/* The design's text (include/matfit/report_design.h). */
#include "matfit/report_design.h"

#include "matfit/memtext.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define STR(o, k) json_string_value(json_object_get(o, k))
#define NUM(o, k) json_number_value(json_object_get(o, k))

void mf_report_design(FILE *out, const json_t *doc)
{
    const json_t *st = json_object_get(doc, "setting");
    fprintf(out, "Design (hinges %s at %g psi, %s %g unless varied; %lld model evaluations)\n",
            STR(st, "active"), NUM(st, "pressure_psi"), STR(st, "drive_is"), NUM(st, "drive"),
            (long long)json_integer_value(json_object_get(doc, "evaluations")));
    const char *k;
    json_t *v;
    json_object_foreach((json_t *)json_object_get(doc, "design"), k, v)
        fprintf(out, "  %-22s %.6g\n", k, json_number_value(v));
    fprintf(out, "%-22s %12s %12s %26s  %s\n", "target", "wanted", "predicted", "95 % interval",
            "met");
    size_t i;
    json_array_foreach(json_object_get(doc, "targets"), i, v)
    {
        const json_t *ci = json_object_get(v, "ci95");
        char c[64] = "-";
        if (json_is_array(ci))
            snprintf(c, sizeof c, "[%.5g, %.5g]", json_number_value(json_array_get(ci, 0)),
                     json_number_value(json_array_get(ci, 1)));
        fprintf(out, "%-22s %12.6g %12.6g %26s  %s\n", STR(v, "key"), NUM(v, "target"),
                NUM(v, "value"), c, json_is_true(json_object_get(v, "met")) ? "yes" : "NO");
    }
    json_array_foreach(json_object_get(doc, "limits"), i, v)
        fprintf(out, "limit %-16s %s %-10.6g %12.6g  %s\n", STR(v, "key"), STR(v, "op"),
                NUM(v, "bound"), NUM(v, "value"),
                json_is_true(json_object_get(v, "active")) ? "active" : "held");
    json_array_foreach(json_object_get(doc, "active"), i, v)
        fprintf(out, "active: %s at its %s (%g)\n", STR(v, "what"), STR(v, "bound"),
                NUM(v, "value"));
    json_object_foreach((json_t *)json_object_get(doc, "sensitivity"), k, v)
    {
        fprintf(out, "sensitivity of %s (%% per %% of):", k);
        const char *n;
        json_t *e;
        json_object_foreach(v, n, e)
            if (json_is_number(e))
                fprintf(out, " %s %+.3g", n, json_number_value(e));
        fputc('\n', out);
    }
    if (json_is_true(json_object_get(doc, "feasible")))
        fprintf(out, "FEASIBLE: every target met within its interval, every limit held\n");
    else
        fprintf(out, "NOT MET: %s\n", STR(doc, "message"));
}

static void design_w(FILE *fp, const void *doc)
{
    mf_report_design(fp, doc);
}

char *mf_report_design_text(const json_t *doc)
{
    return mf_memtext(design_w, doc);
}
