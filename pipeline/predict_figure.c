/* A prediction's figure (include/matfit/predict.h): the history of a
 * heating run or of the protocol in time, or the joints against the
 * pressure per hinge set with their 95 % bands; the document shape of
 * pipeline/figure.c, drawn by the CLI (mf_svg_figure), the batch's report
 * and the Python package alike. */
#include "matfit/predict.h"

#include <stdlib.h>
#include <string.h>

#include "matfit/report.h"

/* The series {name, kind, x, y} over two of the document's arrays. */
static json_t *series(const char *name, const char *kind, json_t *x, json_t *y)
{
    return json_pack("{s:s, s:s, s:O, s:O}", "name", name, "kind", kind, "x", x, "y", y);
}

static json_t *figure(const char *title, const char *xl, const char *yl, const char *rl)
{
    return json_pack("{s:s, s:{s:s}, s:{s:s, s:b}, s:[], s:{s:s, s:[]}}", "title", title, "x",
                     "label", xl, "y", "label", yl, "log", 0, "series", "residual", "label",
                     rl, "series");
}

/* A band series over x between lo and hi (borrowed). */
static json_t *band_series(json_t *x, json_t *lo, json_t *hi)
{
    json_t *b = series("  95 % band", "band", x, lo);
    json_object_set(b, "y2", hi);
    return b;
}

/* The 95 % band of a history where the document carries one (key_ci95,
 * a pair per step): appended to list after its line; none where a step's
 * interval is undefined. */
static void band_of(json_t *list, const json_t *d, const char *key, json_t *t)
{
    char k[64];
    snprintf(k, sizeof k, "%s_ci95", key);
    json_t *ci = json_object_get(d, k);
    if (!json_is_array(ci) || json_array_size(ci) != json_array_size(t) || !list)
        return;
    json_t *lo = json_array(), *hi = json_array();
    size_t i;
    json_t *pr;
    int whole = lo && hi;
    json_array_foreach(ci, i, pr)
    {
        whole &= json_array_size(pr) == 2;
        if (!whole)
            break;
        json_array_append(lo, json_array_get(pr, 0));
        json_array_append(hi, json_array_get(pr, 1));
    }
    if (whole)
        json_array_append_new(list, band_series(t, lo, hi));
    json_decref(lo);
    json_decref(hi);
}

static json_t *history(const json_t *d, const char *what)
{
    json_t *t = json_object_get(d, "time_s");
    if (!json_is_array(t))
        return NULL;
    json_t *f;
    if (strcmp(what, "transient") == 0) {
        f = figure("The protocol in time: joints under the pressure, then released",
                   "time (s)", "joint angle (deg)", "hinge (degC)");
        /* every joint the document has: joint1_deg, joint2_deg, ... */
        size_t nh = json_array_size(json_object_get(d, "locked_joint_deg"));
        for (size_t j = 1; f && j <= nh; j++) {
            char key[16], name[32];
            snprintf(key, sizeof key, "joint%zu_deg", j);
            snprintf(name, sizeof name, "joint %zu (deg)", j);
            json_array_append_new(json_object_get(f, "series"),
                                  series(name, "line", t, json_object_get(d, key)));
            band_of(json_object_get(f, "series"), d, key, t);
        }
        if (f)
            json_array_append_new(json_object_get(json_object_get(f, "residual"), "series"),
                                  series("hinge (degC)", "points", t,
                                         json_object_get(d, "hinge_C")));
        return f;
    }
    char title[96];
    snprintf(title, sizeof title, "Hinge heating and cooling (steady %.1f degC)",
             json_number_value(json_object_get(d, "steady_C")));
    f = figure(title, "time (s)", "temperature (degC)", "current (A)");
    if (!f)
        return NULL;
    json_t *s = json_object_get(f, "series");
    json_array_append_new(s, series("hinge", "line", t, json_object_get(d, "temperature_C")));
    band_of(s, d, "temperature_C", t);
    json_array_append_new(s, series("silicone over it", "line", t,
                                    json_object_get(d, "silicone_C")));
    band_of(s, d, "silicone_C", t);
    json_array_append_new(json_object_get(json_object_get(f, "residual"), "series"),
                          series("current (A)", "points", t, json_object_get(d, "current_A")));
    return f;
}

/* Joint 1 against the pressure for each hinge set, and its band where the
 * rows carry one (joint_deg_ci95). */
static json_t *bending(const json_t *d)
{
    json_t *rows = json_object_get(d, "rows");
    if (!json_is_array(rows) || !json_array_size(rows))
        return NULL;
    json_t *f = figure("Bending: joint 1 against the pressure", "pressure (psi)",
                       "joint 1 (deg)", "");
    json_t *all = f ? json_object_get(f, "series") : NULL;
    size_t i, k;
    json_t *r, *q;
    json_array_foreach(rows, i, r)
    {
        const char *act = json_string_value(json_object_get(r, "active"));
        int first = 1;
        json_array_foreach(rows, k, q)
        {
            if (k >= i)
                break;
            const char *a2 = json_string_value(json_object_get(q, "active"));
            first &= !(act && a2 && strcmp(act, a2) == 0);
        }
        if (!act || !first || !all)
            continue;
        json_t *x = json_array(), *y = json_array(), *lo = json_array(), *hi = json_array();
        int band = 1;
        json_array_foreach(rows, k, q)
        {
            const char *a2 = json_string_value(json_object_get(q, "active"));
            if (!a2 || strcmp(a2, act) != 0)
                continue;
            json_array_append(x, json_object_get(q, "pressure_psi"));
            json_array_append(y, json_array_get(json_object_get(q, "joint_deg"), 0));
            json_t *ci = json_array_get(json_object_get(q, "joint_deg_ci95"), 0);
            band &= json_array_size(ci) == 2 && json_is_number(json_array_get(ci, 0));
            if (band) {
                json_array_append(lo, json_array_get(ci, 0));
                json_array_append(hi, json_array_get(ci, 1));
            }
        }
        char name[64];
        snprintf(name, sizeof name, "joint 1, hinges %s", act);
        json_array_append_new(all, series(name, "line", x, y));
        if (band)
            json_array_append_new(all, band_series(x, lo, hi));
        json_decref(x);
        json_decref(y);
        json_decref(lo);
        json_decref(hi);
    }
    return f;
}

/* The tornado of the headline output's sensitivity (the payload for a
 * lock, the first row's joint 1 for bending, else the first output):
 * one bar per input, its share of the variance, the largest at the top;
 * NULL without a sensitivity. */
static json_t *tornado(const json_t *doc)
{
    const json_t *all = json_object_get(doc, "sensitivity");
    size_t n = json_array_size(all), pick = 0;
    if (!n)
        return NULL;
    for (size_t i = 0; i < n; i++)
        if (strcmp(json_string_value(json_object_get(json_array_get(all, i), "output")),
                   "max_payload_g") == 0)
            pick = i + 1;
    pick = pick ? pick - 1
           : strncmp(json_string_value(json_object_get(json_array_get(all, 0), "output")),
                     "hinge_temperature_C", 19) == 0 && n > 1
               ? 1
               : 0;
    const json_t *s = json_array_get(all, pick);
    char title[160];
    snprintf(title, sizeof title, "What %s depends on", json_string_value(json_object_get(s, "output")));
    json_t *f = figure(title, "share of the variance", "inputs, the largest at the top", "");
    json_t *list = json_object_get(f, "series");
    const json_t *in = json_object_get(s, "inputs");
    size_t k;
    json_t *e;
    json_array_foreach(in, k, e)
    {
        /* a bar: a band from 0 to the share, rank k + 1 from the top */
        double sh = json_number_value(json_object_get(e, "share"));
        double y = (double)(json_array_size(in) - k);
        char name[96];
        snprintf(name, sizeof name, "%zu %s %.0f %%", k + 1,
                 json_string_value(json_object_get(e, "input")), 100 * sh);
        json_t *b = json_pack("{s:s, s:s, s:[f,f], s:[f,f], s:[f,f]}", "name", name, "kind",
                              "band", "x", 0.0, sh, "y", y - 0.35, y - 0.35, "y2", y + 0.35,
                              y + 0.35);
        json_array_append_new(list, b);
    }
    return f;
}

json_t *mf_predict_figure(const json_t *doc, const char *what)
{
    if (!doc || !what)
        return NULL;
    if (strcmp(what, "sensitivity") == 0)
        return tornado(doc);
    if (strcmp(what, "bending") == 0)
        return bending(doc);
    if (strcmp(what, "heating") == 0 || strcmp(what, "transient") == 0)
        return history(doc, what);
    return NULL;
}

char *mf_predict_figure_text(const char *doc_json, const char *what)
{
    json_t *doc = doc_json ? json_loads(doc_json, 0, NULL) : NULL;
    json_t *f = mf_predict_figure(doc, what);
    json_decref(doc);
    if (!f)
        return NULL;
    char *s = json_dumps(f, JSON_COMPACT | JSON_REAL_PRECISION(17));
    json_decref(f);
    return s;
}
