/* A fit's warnings in the text and JSON reports (include/matfit/report.h):
 * the same list for both, and for the HTML report, which reads the JSON. */
#include "matfit/report.h"

void mf_report_warnings(FILE *out, const mf_warnings *w)
{
    for (size_t i = 0; i < w->n; i++)
        fprintf(out, "%s: %s\n", w->w[i].severity == MF_SEV_NOTE ? "Note" : "WARNING",
                w->w[i].message);
    if (w->nomem)
        fprintf(out, "WARNING: a warning was lost (out of memory)\n");
}

json_t *mf_report_warnings_json(const mf_warnings *w)
{
    json_t *a = json_array();
    for (size_t i = 0; a && i < w->n; i++)
        json_array_append_new(
            a, json_pack("{s:s, s:s, s:s}", "severity",
                         w->w[i].severity == MF_SEV_NOTE ? "note" : "warning", "quantity",
                         w->w[i].quantity, "message", w->w[i].message));
    if (a && w->nomem)
        json_array_append_new(a, json_pack("{s:s, s:s, s:s}", "severity", "warning",
                                           "quantity", "", "message",
                                           "a warning was lost (out of memory)"));
    return a;
}
