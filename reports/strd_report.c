/* The StRD self-check's lines (include/matfit/report.h: mf_report_strd),
 * from the verdict the library made (matfit/selfcheck.h). */
#include "matfit/report.h"

#include "matfit/memtext.h"

void mf_report_strd(FILE *out, const json_t *doc)
{
    size_t k;
    json_t *r;
    json_array_foreach(doc, k, r)
    {
        int conv = json_is_true(json_object_get(r, "converged"));
        fprintf(out, "%-9s %-7s start %d: %s  digits: parameters %4.1f, std. dev. %4.1f, RSS "
                     "%4.1f  (%d evals)\n",
                json_string_value(json_object_get(r, "problem")),
                json_string_value(json_object_get(r, "difficulty")),
                (int)json_integer_value(json_object_get(r, "start")),
                conv ? (json_is_true(json_object_get(r, "ok")) ? "ok  " : "LOW ") : "FAIL",
                json_number_value(json_object_get(r, "lre_parameters")),
                json_number_value(json_object_get(r, "lre_stderr")),
                json_number_value(json_object_get(r, "lre_rss")),
                (int)json_integer_value(json_object_get(r, "nfev")));
        if (!conv)
            fprintf(out, "    %s\n", json_string_value(json_object_get(r, "reason")));
    }
}

static void write_strd(FILE *fp, const void *doc) { mf_report_strd(fp, doc); }

char *mf_report_strd_text(const json_t *doc) { return mf_memtext(write_strd, doc); }
