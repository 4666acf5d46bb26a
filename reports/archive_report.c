/* The lot archive's tables, CSV and control charts
 * (include/matfit/report_archive.h). */
#include "matfit/report_archive.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "matfit/memtext.h"
#include "matfit/report.h"
#include "matfit/spc.h"

#define STR(o, k) json_string_value(json_object_get(o, k))
#define NUM(o, k) json_number_value(json_object_get(o, k))

static const char *or_dash(const char *s)
{
    return s && *s ? s : "-";
}

void mf_report_archive_list(FILE *out, const json_t *lots)
{
    fprintf(out, "%-12s %-20s %-10s %-10s %-12s %4s %4s  %s\n", "id", "lot", "material", "date",
            "operator", "qty", "warn", "status");
    size_t i;
    json_t *l;
    json_array_foreach(lots, i, l)
    {
        fprintf(out, "%-12.12s %-20s %-10s %-10.10s %-12s %4lld %4lld  %s%s%s\n", STR(l, "id"),
                STR(l, "lot"), STR(l, "material"), STR(l, "date"), or_dash(STR(l, "operator")),
                (long long)json_integer_value(json_object_get(l, "quantities")),
                (long long)json_integer_value(json_object_get(l, "warnings")),
                STR(l, "status"), STR(l, "reason") ? ": " : "",
                STR(l, "reason") ? STR(l, "reason") : "");
    }
    if (!json_array_size(lots))
        fputs("(the archive holds no lot)\n", out);
}

void mf_report_archive_show(FILE *out, const json_t *lot)
{
    fprintf(out, "lot %s (id %s)\n  material %s, tested %s, operator %s\n  added %s from %s "
                 "by matfit %s\n  status %s%s%s\n",
            STR(lot, "lot"), STR(lot, "id"), STR(lot, "material"), STR(lot, "date"),
            or_dash(STR(lot, "operator")), STR(lot, "added_at"), or_dash(STR(lot, "source")),
            STR(lot, "matfit_version"), STR(lot, "status"), STR(lot, "reason") ? ": " : "",
            STR(lot, "reason") ? STR(lot, "reason") : "");
    size_t i;
    json_t *e;
    fputs("inputs:\n", out);
    json_array_foreach(json_object_get(lot, "inputs"), i, e)
        fprintf(out, "  %.16s  %s\n", STR(e, "sha256"), STR(e, "path"));
    fputs("quantities:\n", out);
    const char *name;
    json_object_foreach(json_object_get(lot, "quantities"), name, e)
    {
        const json_t *f = json_object_get(e, "function");
        if (json_is_object(f)) {
            fprintf(out, "  %-22s %s of %s (", name, STR(f, "form"), STR(f, "variable"));
            const char *pn;
            json_t *p;
            int first = 1;
            json_object_foreach(json_object_get(f, "parameters"), pn, p)
            {
                fprintf(out, "%s%s=%.6g", first ? "" : ", ", pn, NUM(p, "value"));
                first = 0;
            }
            fprintf(out, ") %s\n", or_dash(STR(e, "unit")));
        } else if (json_is_number(json_object_get(e, "stderr"))) {
            fprintf(out, "  %-22s %.6g +/- %.2g %s\n", name, NUM(e, "value"), NUM(e, "stderr"),
                    or_dash(STR(e, "unit")));
        } else {
            fprintf(out, "  %-22s %.6g (no stderr) %s\n", name, NUM(e, "value"),
                    or_dash(STR(e, "unit")));
        }
    }
    json_array_foreach(json_object_get(lot, "warnings"), i, e)
        fprintf(out, "%s %s: %s\n", strcmp(STR(e, "severity"), "note") == 0 ? "Note" : "WARNING",
                STR(e, "quantity"), STR(e, "message"));
}

/* One CSV field (RFC 4180). */
static void csv_field(FILE *out, const json_t *v)
{
    if (json_is_number(v)) {
        fprintf(out, "%.17g", json_number_value(v));
        return;
    }
    const char *s = json_string_value(v);
    if (!s)
        return;
    if (!strpbrk(s, ",\"\r\n")) {
        fputs(s, out);
        return;
    }
    fputc('"', out);
    for (; *s; s++) {
        if (*s == '"')
            fputc('"', out);
        fputc(*s, out);
    }
    fputc('"', out);
}

void mf_report_archive_csv(FILE *out, const json_t *table)
{
    size_t i, j;
    json_t *c, *row;
    json_array_foreach(json_object_get(table, "columns"), j, c)
    {
        if (j)
            fputc(',', out);
        csv_field(out, c);
    }
    fputs("\r\n", out);
    json_array_foreach(json_object_get(table, "rows"), i, row)
    {
        json_array_foreach(row, j, c)
        {
            if (j)
                fputc(',', out);
            csv_field(out, c);
        }
        fputs("\r\n", out);
    }
}

/* The rules of a lot ("1,5") into buf, "" when none. */
static const char *rules_text(const json_t *rules, char *buf, size_t n)
{
    size_t k, u = 0;
    json_t *r;
    buf[0] = '\0';
    json_array_foreach(rules, k, r)
        if (u + 4 < n)
            u += (size_t)snprintf(buf + u, n - u, "%s%lld", k ? "," : "",
                                  (long long)json_integer_value(r));
    return buf;
}

void mf_report_trend(FILE *out, const json_t *t)
{
    const json_t *at = json_object_get(t, "at");
    fprintf(out, "Trend of %s", STR(t, "quantity"));
    if (json_is_number(at))
        fprintf(out, " at %s = %g", STR(t, "variable"), json_number_value(at));
    fprintf(out, " (%s) across %lld lots of %s\n", or_dash(STR(t, "unit")),
            (long long)json_integer_value(json_object_get(t, "charted")), STR(t, "material"));
    fprintf(out, "%-4s %-20s %-10s %14s %11s %8s %14s %14s  %s\n", "#", "lot", "date", "value",
            "stderr", "z", "LCL", "UCL", "rules");
    size_t i;
    json_t *l;
    json_array_foreach(json_object_get(t, "lots"), i, l)
    {
        if (!json_is_number(json_object_get(l, "value"))) {
            fprintf(out, "%-4zu %-20s %-10.10s %14s  (not charted: %s)\n", i + 1, STR(l, "lot"),
                    STR(l, "date"), "-", STR(l, "note"));
            continue;
        }
        char rb[40];
        const json_t *se = json_object_get(l, "stderr");
        char ses[24] = "-";
        if (json_is_number(se))
            snprintf(ses, sizeof ses, "%.3g", json_number_value(se));
        fprintf(out, "%-4zu %-20s %-10.10s %14.6g %11s %8.2f %14.6g %14.6g  %s%s\n", i + 1,
                STR(l, "lot"), STR(l, "date"), NUM(l, "value"), ses, NUM(l, "z"), NUM(l, "lcl"),
                NUM(l, "ucl"), rules_text(json_object_get(l, "rules"), rb, sizeof rb),
                json_is_true(json_object_get(l, "used")) ? "" : " (set aside from the limits)");
    }
    fprintf(out, "centre %.6g +/- %.2g; between-lot sd %.3g; lots' own sd (rms) %.3g; limits "
                 "centre +- 3 sqrt(%.3g^2 + own^2) (the between-lot sd with its own "
                 "uncertainty), centre from %lld lots\n",
            NUM(t, "centre"), NUM(t, "centre_stderr"), NUM(t, "tau"), NUM(t, "within"),
            NUM(t, "tau_limit"), (long long)json_integer_value(json_object_get(t, "used")));
    const json_t *ch = json_object_get(t, "change");
    const char *kind = STR(ch, "kind");
    if (kind && strcmp(kind, "step") == 0)
        fprintf(out, "step located before lot %s (%s): %+.4g +/- %.2g (BIC %.1f below a "
                     "constant process)\n",
                STR(ch, "at_lot"), STR(ch, "at_date"), NUM(ch, "size"), NUM(ch, "size_stderr"),
                NUM(ch, "delta_bic"));
    else if (kind && strcmp(kind, "trend") == 0)
        fprintf(out, "trend located: %+.4g +/- %.2g per lot (BIC %.1f below a constant "
                     "process)\n",
                NUM(ch, "per_lot"), NUM(ch, "per_lot_stderr"), NUM(ch, "delta_bic"));
    else
        fputs("no step or trend located\n", out);
    json_array_foreach(json_object_get(t, "removed"), i, l)
        fprintf(out, "removed (not charted): %s %s: %s\n", STR(l, "lot"), STR(l, "date"),
                STR(l, "reason"));
    size_t nooc = json_array_size(json_object_get(t, "out_of_control"));
    json_array_foreach(json_object_get(t, "rules"), i, l)
    {
        int k = (int)json_integer_value(l);
        fprintf(out, "rule %d: %s\n", k, mf_spc_rule_text(k));
    }
    const json_t *fa = json_object_get(t, "false_alarm");
    if (json_is_number(fa))
        fprintf(out, "an in-control series like this one fires some rule %.0f %% of the time "
                     "(simulated)\n", 100 * json_number_value(fa));
    fprintf(out, "%s: %zu lot%s where a rule fired\n", nooc ? "OUT OF CONTROL" : "IN CONTROL",
            nooc, nooc == 1 ? "" : "s");
}

/* A series object of kind with name, and empty x, y (and y2) arrays. */
static json_t *series(json_t *all, const char *kind, const char *name, int y2)
{
    json_t *s = json_pack("{s:s, s:s, s:[], s:[]}", "kind", kind, "name", name, "x", "y");
    if (y2)
        json_object_set_new(s, "y2", json_array());
    json_array_append_new(all, s);
    return s;
}

static void add(json_t *s, double x, double y, double y2)
{
    json_array_append_new(json_object_get(s, "x"), json_real(x));
    json_array_append_new(json_object_get(s, "y"), isfinite(y) ? json_real(y) : json_null());
    if (json_object_get(s, "y2"))
        json_array_append_new(json_object_get(s, "y2"),
                              isfinite(y2) ? json_real(y2) : json_null());
}

json_t *mf_trend_figure(const json_t *t, const char *mark_id)
{
    char title[300], ylab[160];
    const json_t *at = json_object_get(t, "at");
    if (json_is_number(at))
        snprintf(title, sizeof title, "%s at %g: control chart across lots",
                 STR(t, "quantity"), json_number_value(at));
    else
        snprintf(title, sizeof title, "%s: control chart across lots", STR(t, "quantity"));
    snprintf(ylab, sizeof ylab, "%s (%s)", STR(t, "quantity"), or_dash(STR(t, "unit")));
    json_t *all = json_array();
    json_t *val = series(all, "points", "lot (95 % interval)", 0);
    json_t *bars = series(all, "errorbars", "", 1);
    json_t *cen = series(all, "line", "centre", 0);
    json_t *lim = series(all, "line", "3-sigma limits", 0);
    json_t *lim2 = series(all, "line", "", 0);
    json_t *bad = series(all, "points", "a rule fired", 0);
    json_t *mark = mark_id ? series(all, "points", "this lot", 0) : NULL;
    json_object_set_new(val, "size", json_real(3));
    /* one colour per meaning: the lots and their intervals, the limits */
    json_object_set_new(val, "colour", json_string("#1f77b4"));
    json_object_set_new(bars, "colour", json_string("#1f77b4"));
    json_object_set_new(cen, "colour", json_string("#2ca02c"));
    json_object_set_new(lim, "colour", json_string("#d62728"));
    json_object_set_new(lim2, "colour", json_string("#d62728"));
    json_object_set_new(bad, "colour", json_string("#ff7f0e"));
    if (mark)
        json_object_set_new(mark, "colour", json_string("#9467bd"));
    json_object_set_new(bad, "size", json_real(4.5));
    if (mark)
        json_object_set_new(mark, "size", json_real(6));
    json_object_del(bars, "name");
    json_object_del(lim2, "name");
    size_t i;
    json_t *l;
    double c = NUM(t, "centre");
    json_array_foreach(json_object_get(t, "lots"), i, l)
    {
        double x = (double)(i + 1), v = NUM(l, "value"), se = NUM(l, "stderr");
        if (!json_is_number(json_object_get(l, "value")))
            continue;
        add(val, x, v, NAN);
        if (json_is_number(json_object_get(l, "stderr")))
            add(bars, x, v - 1.96 * se, v + 1.96 * se);
        /* each lot's limits, as steps across its width */
        add(lim, x - 0.5, NUM(l, "lcl"), NAN);
        add(lim, x + 0.5, NUM(l, "lcl"), NAN);
        add(lim2, x - 0.5, NUM(l, "ucl"), NAN);
        add(lim2, x + 0.5, NUM(l, "ucl"), NAN);
        add(cen, x - 0.5, c, NAN);
        add(cen, x + 0.5, c, NAN);
        if (json_array_size(json_object_get(l, "rules")))
            add(bad, x, v, NAN);
        if (mark && STR(l, "id") && strcmp(STR(l, "id"), mark_id) == 0)
            add(mark, x, v, NAN);
    }
    json_t *fig = json_pack("{s:s, s:{s:s}, s:{s:s}, s:o}", "title", title, "x", "label",
                            mark_id ? "lot, in test order (this lot last)"
                                    : "lot, in test order (the table numbers them)",
                            "y", "label", ylab, "series", all);
    const json_t *ch = json_object_get(t, "change");
    if (STR(ch, "kind") && strcmp(STR(ch, "kind"), "step") == 0) {
        json_array_foreach(json_object_get(t, "lots"), i, l)
            if (STR(l, "lot") && strcmp(STR(l, "lot"), STR(ch, "at_lot")) == 0)
                break;
        json_object_set_new(fig, "regions",
                            json_pack("[[f, f]]", (double)i + 0.5,
                                      (double)json_array_size(json_object_get(t, "lots")) + 0.5));
    }
    return fig;
}

void mf_report_history_check(FILE *out, const json_t *doc)
{
    fprintf(out, "%s against the history of %lld lots of %s in %s\n", STR(doc, "new"),
            (long long)json_integer_value(json_object_get(doc, "lots")), STR(doc, "material"),
            STR(doc, "archive"));
    fprintf(out, "rule 1 at |z| > %.2f: %lld quantities judged at once, their false alarms "
                 "held to 0.27 %% together\n",
            NUM(doc, "z_limit"), (long long)json_integer_value(json_object_get(doc, "quantities")));
    fprintf(out, "%-22s %8s %14s %14s %12s %8s %5s  %-7s %s\n", "quantity", "at", "new",
            "centre", "between sd", "z", "lots", "rules", "result");
    size_t k;
    json_t *r;
    json_array_foreach(json_object_get(doc, "rows"), k, r)
    {
        char a[24] = "", rb[40];
        if (json_is_number(json_object_get(r, "at")))
            snprintf(a, sizeof a, "%.4g", NUM(r, "at"));
        fprintf(out, "%-22s %8s %14.6g %14.6g %12.4g %8.2f %5lld  %-7s %s\n",
                STR(r, "quantity"), a, NUM(r, "value"), NUM(r, "centre"), NUM(r, "tau"),
                NUM(r, "z"), (long long)json_integer_value(json_object_get(r, "lots")),
                rules_text(json_object_get(r, "rules"), rb, sizeof rb), STR(r, "result"));
    }
    json_array_foreach(json_object_get(doc, "unjudged"), k, r)
    {
        char a[24] = "";
        if (json_is_number(json_object_get(r, "at")))
            snprintf(a, sizeof a, " at %.4g", NUM(r, "at"));
        fprintf(out, "not judged: %s%s: %s\n", STR(r, "quantity"), a, STR(r, "reason"));
    }
    long long bad = json_integer_value(json_object_get(doc, "out_of_control"));
    if (json_is_true(json_object_get(doc, "pass")))
        fprintf(out, "IN CONTROL: every judged quantity within the process's history\n");
    else if (STR(doc, "reason"))
        fprintf(out, "FAIL: %s\n", STR(doc, "reason"));
    else
        fprintf(out, "OUT OF CONTROL: %lld quantit%s where a rule fired\n", bad,
                bad == 1 ? "y" : "ies");
}

/* The reports as mf_memtext's writers (a FILE* and a document). */
static void trend_w(FILE *fp, const void *doc)
{
    mf_report_trend(fp, doc);
}

static void history_w(FILE *fp, const void *doc)
{
    mf_report_history_check(fp, doc);
}

char *mf_report_trend_text(const json_t *trend)
{
    return mf_memtext(trend_w, trend);
}

char *mf_report_history_check_text(const json_t *doc)
{
    return mf_memtext(history_w, doc);
}
