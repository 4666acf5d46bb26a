/* The figure documents the kinds draw (mf_fitset_figure): series of
 * points and lines, and the residuals below, as JSON for any plotter. */
#include "kind.h"

#include <stdlib.h>

#include "matfit/report.h"

json_t *mf_fig_new(const char *title, const char *xlabel, const char *ylabel, int ylog)
{
    return json_pack("{s:s, s:{s:s}, s:{s:s, s:b}, s:[], s:{s:s, s:[]}}", "title", title,
                     "x", "label", xlabel, "y", "label", ylabel, "log", ylog, "series",
                     "residual", "label", "", "series");
}

/* At most MF_FIG_MAX_POINTS of a series are drawn: every k-th row
 * (a plot of 5 M rows shows nothing 2000 do not; the data stay whole in
 * the dataset). */
static json_t *values(const double *v, size_t n, size_t stride, double scale)
{
    json_t *a = json_array();
    for (size_t i = 0; a && i < n; i += stride)
        json_array_append_new(a, mf_json_num(scale * v[i]));
    return a;
}

static void add(json_t *to, const char *name, const char *kind, const double *x,
                const double *y, size_t n, double xscale, double yscale)
{
    size_t stride = n > MF_FIG_MAX_POINTS ? (n + MF_FIG_MAX_POINTS - 1) / MF_FIG_MAX_POINTS : 1;
    json_array_append_new(to, json_pack("{s:s, s:s, s:o, s:o}", "name", name, "kind", kind,
                                        "x", values(x, n, stride, xscale), "y",
                                        values(y, n, stride, yscale)));
}

void mf_fig_add(json_t *fig, const char *name, const char *kind, const double *x,
                const double *y, size_t n, double xscale, double yscale)
{
    if (fig)
        add(json_object_get(fig, "series"), name, kind, x, y, n, xscale, yscale);
}

void mf_fig_residual(json_t *fig, const char *label, const char *name, const double *x,
                     const double *r, size_t n, double xscale, double rscale)
{
    json_t *res = fig ? json_object_get(fig, "residual") : NULL;
    if (!res)
        return;
    json_object_set_new(res, "label", json_string(label));
    add(json_object_get(res, "series"), name, "points", x, r, n, xscale, rscale);
}

void mf_fig_band(json_t *fig, const char *name, const double *x, const double *lo,
                 const double *hi, size_t n)
{
    json_t *all = fig ? json_object_get(fig, "series") : NULL;
    if (!all)
        return;
    add(all, name, "band", x, lo, n, 1, 1);
    size_t stride = n > MF_FIG_MAX_POINTS ? (n + MF_FIG_MAX_POINTS - 1) / MF_FIG_MAX_POINTS : 1;
    json_object_set_new(json_array_get(all, json_array_size(all) - 1), "y2",
                        values(hi, n, stride, 1));
}
