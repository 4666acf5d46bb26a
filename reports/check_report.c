/* The CI gate's table (include/matfit/report.h: mf_report_check), from the
 * document the library's decision made (matfit/check.h). */
#include "matfit/report.h"

#include <stdio.h>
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

void mf_report_xml_text(FILE *out, const char *s)
{
    for (; s && *s; s++) {
        unsigned char c = (unsigned char)*s;
        switch (c) {
        case '&': fputs("&amp;", out); break;
        case '<': fputs("&lt;", out); break;
        case '>': fputs("&gt;", out); break;
        case '"': fputs("&quot;", out); break;
        case '\'': fputs("&apos;", out); break;
        default: fputc(c < 0x20 && c != '\n' && c != '\t' ? '?' : c, out);
        }
    }
}

void mf_report_check_junit(FILE *out, const json_t *doc)
{
    const json_t *rows = json_object_get(doc, "rows");
    size_t n = json_array_size(rows), fails = 0, k;
    json_t *r;
    json_array_foreach(rows, k, r)
        fails += strcmp(STR(r, "result"), "PASS") != 0;
    int wfail = json_is_true(json_object_get(doc, "failed_on_warning"));
    /* one test case per quantity (and point of a function); the new
     * file's warnings a case of their own when they fail the gate */
    fputs("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n", out);
    fprintf(out, "<testsuites name=\"matfit check\" tests=\"%zu\" failures=\"%zu\">\n",
            n + (size_t)wfail, fails + (size_t)wfail);
    fputs("  <testsuite name=\"", out);
    mf_report_xml_text(out, STR(doc, "new"));
    fprintf(out, "\" tests=\"%zu\" failures=\"%zu\" errors=\"0\" skipped=\"0\">\n",
            n + (size_t)wfail, fails + (size_t)wfail);
    fputs("    <properties><property name=\"reference\" value=\"", out);
    mf_report_xml_text(out, STR(doc, "reference"));
    fputs("\"/></properties>\n", out);
    json_array_foreach(rows, k, r)
    {
        const char *q = STR(r, "quantity"), *res = STR(r, "result");
        json_t *at = json_object_get(r, "at");
        char name[160];
        if (json_is_number(at))
            snprintf(name, sizeof name, "%s at %.4g", q, json_number_value(at));
        else
            snprintf(name, sizeof name, "%s", q);
        fputs("    <testcase classname=\"matfit.check\" name=\"", out);
        mf_report_xml_text(out, name);
        if (strcmp(res, "PASS") == 0) {
            fputs("\"/>\n", out);
            continue;
        }
        fputs("\">\n      <failure message=\"", out);
        char msg[400];
        if (json_object_get(r, "limit"))
            snprintf(msg, sizeof msg, "%s: reference %.6g, new %.6g %s, difference %.4g beyond "
                     "the limit %.4g", res, NUM(r, "reference"), NUM(r, "new"),
                     STR(r, "unit") ? STR(r, "unit") : "", NUM(r, "difference"), NUM(r, "limit"));
        else
            snprintf(msg, sizeof msg, "%s", res);
        mf_report_xml_text(out, msg);
        fputs("\"/>\n    </testcase>\n", out);
    }
    if (wfail) {
        fputs("    <testcase classname=\"matfit.check\" name=\"warnings\">\n      <failure "
              "message=\"the new file carries warnings (--fail-on-warning)\">", out);
        json_array_foreach(json_object_get(doc, "warnings"), k, r)
        {
            mf_report_xml_text(out, STR(r, "quantity"));
            fputs(": ", out);
            mf_report_xml_text(out, STR(r, "message"));
            fputc('\n', out);
        }
        fputs("</failure>\n    </testcase>\n", out);
    }
    /* every warning, for the CI's log */
    fputs("    <system-out>", out);
    json_array_foreach(json_object_get(doc, "warnings"), k, r)
    {
        mf_report_xml_text(out, STR(r, "severity"));
        fputs(" ", out);
        mf_report_xml_text(out, STR(r, "quantity"));
        fputs(": ", out);
        mf_report_xml_text(out, STR(r, "message"));
        fputc('\n', out);
    }
    fputs("</system-out>\n  </testsuite>\n</testsuites>\n", out);
}
