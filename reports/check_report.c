/* The CI gate's table (include/matfit/report.h: mf_report_check), from the
 * document the library's decision made (matfit/check.h). */
#include "matfit/report.h"

#include <string.h>

#define STR(o, k) json_string_value(json_object_get(o, k))
#define NUM(o, k) json_number_value(json_object_get(o, k))

void mf_report_check(FILE *out, const json_t *doc)
{
    fprintf(out, "%-20s %8s %14s %14s %12s %12s  %s\n", "quantity", "at", "reference", "new",
            "difference", "limit", "result");
    size_t k;
    json_t *r;
    json_array_foreach(json_object_get(doc, "rows"), k, r)
    {
        const char *q = STR(r, "quantity"), *res = STR(r, "result");
        json_t *at = json_object_get(r, "at");
        char a[24] = "";
        if (json_is_number(at))
            snprintf(a, sizeof a, "%.4g", json_number_value(at));
        if (json_object_get(r, "limit"))
            fprintf(out, "%-20s %8s %14.6g %14.6g %12.4g %12.4g  %s\n", q, a, NUM(r, "reference"),
                    NUM(r, "new"), NUM(r, "difference"), NUM(r, "limit"), res);
        else if (strcmp(res, "DIFFERENT MATERIAL") == 0)
            fprintf(out, "%-20s %8s %14.14s %14.14s %12s %12s  %s\n", q, "", STR(r, "reference"),
                    STR(r, "new"), "", "", res);
        else
            fprintf(out, "%-20s %8s %14s %14s %12s %12s  %s\n", q, a, "", "", "", "", res);
    }
    json_array_foreach(json_object_get(doc, "warnings"), k, r)
        fprintf(out, "%s %s: %s\n", strcmp(STR(r, "severity"), "note") == 0 ? "Note" : "WARNING",
                STR(r, "quantity"), STR(r, "message"));
    int fails = (int)json_integer_value(json_object_get(doc, "failures"));
    int wfail = json_is_true(json_object_get(doc, "failed_on_warning"));
    fprintf(out, "%s: %d quantit%s out of tolerance%s\n", fails || wfail ? "FAIL" : "PASS", fails,
            fails == 1 ? "y" : "ies", wfail ? "; warnings present (--fail-on-warning)" : "");
}
