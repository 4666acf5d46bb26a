/* The batch report's page sections that do not draw (pipeline/html_page.h). */
#define _GNU_SOURCE /* gmtime_r */
#include "html_page.h"

#include <ctype.h>
#include <jansson.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "matfit/forms.h"
#include "matfit/report.h"
#include "matfit/version.h"


void mf_html_inputs(FILE *o, const mf_params *P)
{
    const char *sde = getenv("SOURCE_DATE_EPOCH");
    time_t t = sde ? (time_t)strtoll(sde, NULL, 10) : time(NULL);
    struct tm tm;
    char date[40];
    gmtime_r(&t, &tm);
    strftime(date, sizeof date, "%Y-%m-%d %H:%M UTC", &tm);
    fprintf(o, "<p>matfit %s, %s.</p>\n", mf_version(), date);
    /* the inputs as the parameter file's provenance records them */
    json_t *seen = P ? mf_params_inputs(P) : NULL;
    if (json_array_size(seen)) {
        fprintf(o, "<table><tr><th>input</th><th>rows</th><th>SHA-256</th></tr>\n");
        json_t *f;
        size_t k;
        json_array_foreach(seen, k, f)
        {
            const char *path = json_string_value(json_object_get(f, "path"));
            fprintf(o, "<tr><td>");
            mf_report_xml_text(o, path);
            json_t *rows = json_object_get(f, "rows");
            fprintf(o, "</td><td>");
            if (json_is_integer(rows))
                fprintf(o, "%lld", (long long)json_integer_value(rows));
            fprintf(o, "</td><td><code>");
            mf_report_xml_text(o, json_string_value(json_object_get(f, "sha256")));
            fprintf(o, "</code></td></tr>\n");
        }
        fprintf(o, "</table>\n");
    }
    json_decref(seen);
}

/* A form's parameter as the quantity names it: E's E_glassy is strength's
 * strength_glassy (the forms are shared; the names are E's). */
static void par_name(const mf_quantity *q, const char *par, char *out, size_t cap)
{
    if (strncmp(par, "E_", 2) == 0 && strcmp(q->name, "E") != 0)
        snprintf(out, cap, "%s_%s", q->name, par + 2);
    else
        snprintf(out, cap, "%s", par);
}

/* The variable's symbol in an equation: T for a temperature, else x. */
static const char *symbol(const mf_quantity *q)
{
    return strncmp(q->fn.variable, "temperature", 11) == 0 ? "T"
           : strcmp(q->fn.variable, "stretch") == 0         ? "lambda"
                                                            : "x";
}

/* The form's equation in q's names: its left side q(T), its parameters
 * renamed (par_name), its variable the quantity's symbol. */
static void equation(const mf_quantity *q, const mf_form *f, char *out, size_t cap)
{
    const char *eq = f->equation, *rhs = strstr(eq, " = ");
    size_t o = (size_t)snprintf(out, cap, "%s(%s) = ", q->name, symbol(q));
    const char *s = rhs ? rhs + 3 : eq;
    while (*s && o + 1 < cap) {
        if (isalpha((unsigned char)*s) || *s == '_') {
            const char *w = s;
            while (isalnum((unsigned char)*s) || *s == '_')
                s++;
            char word[64], named[96];
            snprintf(word, sizeof word, "%.*s", (int)(s - w), w);
            if (strcmp(word, "x") == 0 || strcmp(word, "T") == 0)
                snprintf(named, sizeof named, "%s", symbol(q));
            else
                par_name(q, word, named, sizeof named);
            o += (size_t)snprintf(out + o, cap - o, "%s", named);
        } else {
            out[o++] = *s++;
            out[o] = '\0';
        }
    }
}

void mf_html_params(FILE *o, const mf_params *P)
{
    fprintf(o, "<table><tr><th>quantity</th><th>value</th><th>unit</th><th>std. error</th>"
               "<th>method</th></tr>\n");
    for (size_t k = 0; P && k < mf_params_count(P); k++) {
        mf_quantity q;
        if (mf_params_get(P, mf_params_name(P, k), &q, NULL) != MF_OK)
            continue;
        fprintf(o, "<tr><td>");
        mf_report_xml_text(o, q.name);
        fprintf(o, "</td><td>");
        const mf_form *f = q.is_function ? mf_form_find(q.fn.form) : NULL;
        if (f) {
            char eq[512];
            equation(&q, f, eq, sizeof eq);
            fprintf(o, "<code>");
            mf_report_xml_text(o, eq);
            fprintf(o, "</code> (%s, fitted on %.4g to %.4g)<table class='par'>",
                    q.fn.form, q.fn.range[0], q.fn.range[1]);
            for (size_t j = 0; j < q.fn.npar; j++) {
                char pn[96];
                par_name(&q, q.fn.names[j], pn, sizeof pn);
                fprintf(o, "<tr><td>");
                mf_report_xml_text(o, pn);
                fprintf(o, "</td><td>%.5g</td><td>", q.fn.value[j]);
                if (isfinite(q.fn.se[j]))
                    fprintf(o, "&plusmn; %.3g", q.fn.se[j]);
                else
                    fprintf(o, "(not estimated)");
                fprintf(o, "</td><td>");
                mf_report_xml_text(o, q.fn.units[j]);
                fprintf(o, "</td></tr>");
            }
            fprintf(o, "</table>");
        } else if (q.is_function) {
            mf_report_xml_text(o, q.fn.form); /* a form this matfit does not know */
        } else {
            fprintf(o, "%.6g", q.value);
        }
        fprintf(o, "</td><td>");
        mf_report_xml_text(o, q.unit);
        fprintf(o, "</td><td>");
        if (!q.is_function && isfinite(q.se))
            fprintf(o, "%.3g", q.se);
        else if (!q.is_function)
            fprintf(o, "(not estimated)");
        else
            fprintf(o, "(per parameter)");
        fprintf(o, "</td><td>");
        mf_report_xml_text(o, q.method);
        fprintf(o, "</td></tr>\n");
    }
    fprintf(o, "</table>\n");
}
