/* A figure document (the mf_fig_* shape of pipeline/figure.c: title, x and
 * y labels, a logarithmic y where it says so, series of lines, points and
 * bands, shaded x regions, a residual pane) as a self-contained SVG: for
 * the CLI, the report where gnuplot is not wanted and the Python package's
 * notebook views (include/matfit/report.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "matfit/report.h"

#define W 760.0
#define H_MAIN 380.0
#define H_RES 130.0
#define L_MARGIN 70.0
#define R_MARGIN 200.0  /* the legend */
#define T_MARGIN 40.0
#define GAP 45.0

static const char *const colour[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd",
                                     "#ff7f0e", "#8c564b", "#e377c2", "#17becf"};
#define NCOLOUR (sizeof colour / sizeof colour[0])

static size_t colour_of(const json_t *all, size_t i);
const char *mf_figure_colour(const json_t *all, size_t i)
{
    const char *own = json_string_value(json_object_get(json_array_get(all, i), "colour"));
    return own ? own : colour[colour_of(all, i) % NCOLOUR];
}


struct range {
    double lo, hi;
};

/* A value on an axis: its log10 on a logarithmic one (NAN for v <= 0). */
static double on_axis(double v, int lg)
{
    return !lg ? v : v > 0 ? log10(v) : NAN;
}

static void extend(struct range *r, const json_t *a, int lg)
{
    size_t i;
    json_t *v;
    json_array_foreach(a, i, v)
    {
        double d = on_axis(json_number_value(v), lg);
        if (json_is_number(v) && isfinite(d)) {
            r->lo = fmin(r->lo, d);
            r->hi = fmax(r->hi, d);
        }
    }
}

/* A tick step of 1, 2 or 5 × 10^k giving about 5 ticks over r. */
static double tick_step(struct range r)
{
    double span = r.hi - r.lo, raw = span / 5, p = pow(10, floor(log10(raw)));
    double m = raw / p;
    return (m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10) * p;
}

static void pad(struct range *r)
{
    if (!(r->hi > r->lo)) {
        double c = isfinite(r->lo) ? r->lo : 0;
        r->lo = c - 1;
        r->hi = c + 1;
    }
    double s = tick_step(*r);
    r->lo = floor(r->lo / s) * s;
    r->hi = ceil(r->hi / s) * s;
}

struct pane {
    double x0, y0, w, h;
    struct range xr, yr;  /* yr in log10 where ylog */
    int ylog;
};

static double px(const struct pane *p, double x)
{
    return p->x0 + (x - p->xr.lo) / (p->xr.hi - p->xr.lo) * p->w;
}

/* The pixel of a data value (ya: already on the axis's scale). */
static double py_axis(const struct pane *p, double ya)
{
    return p->y0 + p->h - (ya - p->yr.lo) / (p->yr.hi - p->yr.lo) * p->h;
}

static double py(const struct pane *p, double y)
{
    return py_axis(p, on_axis(y, p->ylog));
}

static void axes(FILE *o, const struct pane *p, const char *xlabel, const char *ylabel)
{
    fprintf(o, "<rect x='%.1f' y='%.1f' width='%.1f' height='%.1f' fill='none' "
               "stroke='#333'/>\n",
            p->x0, p->y0, p->w, p->h);
    double sx = tick_step(p->xr), sy = tick_step(p->yr);
    for (double x = p->xr.lo; x <= p->xr.hi + 1e-9 * sx; x += sx)
        fprintf(o, "<line x1='%.1f' y1='%.1f' x2='%.1f' y2='%.1f' stroke='#ddd'/>"
                   "<text x='%.1f' y='%.1f' font-size='11' text-anchor='middle'>%g</text>\n",
                px(p, x), p->y0, px(p, x), p->y0 + p->h, px(p, x), p->y0 + p->h + 14,
                fabs(x) < 1e-12 * sx ? 0.0 : x);
    for (double y = p->yr.lo; y <= p->yr.hi + 1e-9 * sy; y += sy)
        fprintf(o, "<line x1='%.1f' y1='%.1f' x2='%.1f' y2='%.1f' stroke='#ddd'/>"
                   "<text x='%.1f' y='%.1f' font-size='11' text-anchor='end'>%.*g</text>\n",
                p->x0, py_axis(p, y), p->x0 + p->w, py_axis(p, y), p->x0 - 5, py_axis(p, y) + 4,
                p->ylog ? 3 : 6, p->ylog ? pow(10, y) : fabs(y) < 1e-12 * sy ? 0.0 : y);
    fprintf(o, "<text x='%.1f' y='%.1f' font-size='12' text-anchor='middle'>", p->x0 + p->w / 2,
            p->y0 + p->h + 32);
    mf_report_xml_text(o, xlabel);
    /* the y label along its pane, its font shrunk to fit the pane's
     * height (a residual pane's label is never clipped), and no smaller
     * than 8 px: a longer one is shortened by the caller */
    double fs = 12, len = ylabel ? (double)strlen(ylabel) : 0;
    if (len * 0.6 * fs > p->h + 2 * GAP * 0.6)
        fs = fmax(8, (p->h + 2 * GAP * 0.6) / (len * 0.6));
    fprintf(o, "</text>\n<text x='%.1f' y='%.1f' font-size='%.1f' text-anchor='middle' "
               "transform='rotate(-90 %.1f %.1f)'>",
            p->x0 - 50, p->y0 + p->h / 2, fs, p->x0 - 50, p->y0 + p->h / 2);
    mf_report_xml_text(o, ylabel);
    fputs("</text>\n", o);
}

/* Each point's interval, y to y2, as a bar with caps (a control chart's
 * lots). */
static void errorbars(FILE *o, const struct pane *p, const json_t *s, size_t n, const char *c)
{
    const json_t *x = json_object_get(s, "x"), *y = json_object_get(s, "y");
    const json_t *y2 = json_object_get(s, "y2");
    for (size_t i = 0; i < n && i < json_array_size(y2); i++) {
        double X = px(p, json_number_value(json_array_get(x, i)));
        double A = py(p, json_number_value(json_array_get(y, i))),
               B = py(p, json_number_value(json_array_get(y2, i)));
        if (json_is_number(json_array_get(y, i)) && json_is_number(json_array_get(y2, i)) &&
            isfinite(A) && isfinite(B))
            fprintf(o, "<path d='M%.1f,%.1fV%.1fM%.1f,%.1fh6M%.1f,%.1fh6' stroke='%s' "
                       "stroke-width='1' fill='none'/>\n",
                    X, A, B, X - 3, A, X - 3, B, c);
    }
}

/* One series: a line (broken at a missing value), points, error bars, or
 * a band between y and y2.
 * Inputs:  o the stream; p the pane; s the series; c its colour.
 * Returns: nothing; a series of too few defined points draws nothing. */
static void series(FILE *o, const struct pane *p, const json_t *s, const char *c)
{
    const char *kind = json_string_value(json_object_get(s, "kind"));
    const json_t *x = json_object_get(s, "x"), *y = json_object_get(s, "y");
    size_t n = json_array_size(x) < json_array_size(y) ? json_array_size(x)
                                                      : json_array_size(y);
    if (kind && strcmp(kind, "band") == 0) {
        const json_t *y2 = json_object_get(s, "y2");
        if (json_array_size(y2) < n)
            return;
        /* one polygon per run of rows where both edges are defined (a
         * DSC's events: shaded each between its baseline and the curve) */
        for (size_t a = 0; a < n;) {
            size_t b = a;
            while (b < n && json_is_number(json_array_get(y, b)) &&
                   json_is_number(json_array_get(y2, b)) &&
                   isfinite(py(p, json_number_value(json_array_get(y, b)))) &&
                   isfinite(py(p, json_number_value(json_array_get(y2, b)))))
                b++;
            if (b - a >= 2) {
                fprintf(o, "<polygon fill='%s' fill-opacity='0.2' stroke='none' points='", c);
                for (size_t i = a; i < b; i++)
                    fprintf(o, "%.1f,%.1f ", px(p, json_number_value(json_array_get(x, i))),
                            py(p, json_number_value(json_array_get(y, i))));
                for (size_t i = b; i-- > a;)
                    fprintf(o, "%.1f,%.1f ", px(p, json_number_value(json_array_get(x, i))),
                            py(p, json_number_value(json_array_get(y2, i))));
                fputs("'/>\n", o);
            }
            a = b > a ? b : a + 1;
        }
        return;
    }
    if (kind && strcmp(kind, "errorbars") == 0) {
        errorbars(o, p, s, n, c);
        return;
    }
    int points = kind && strcmp(kind, "points") == 0, open = 0;
    const json_t *size = json_object_get(s, "size"); /* a point's radius, px */
    double rad = json_is_number(size) ? json_number_value(size) : 1.6;
    for (size_t i = 0; i < n; i++) {
        const json_t *xv = json_array_get(x, i), *yv = json_array_get(y, i);
        double X = px(p, json_number_value(xv)), Y = py(p, json_number_value(yv));
        int ok = json_is_number(xv) && json_is_number(yv) && isfinite(Y);
        if (points) {
            if (ok)
                fprintf(o, "<circle cx='%.1f' cy='%.1f' r='%.1f' fill='%s'/>\n", X, Y, rad, c);
            continue;
        }
        if (!ok) {
            if (open)
                fputs("'/>\n", o);
            open = 0;
            continue;
        }
        if (!open)
            fprintf(o, "<polyline fill='none' stroke='%s' stroke-width='1.6' points='", c);
        fprintf(o, "%.1f,%.1f ", X, Y);
        open = 1;
    }
    if (open)
        fputs("'/>\n", o);
}

/* A series' colour: its own, or for a band its line's (the series before
 * it). */
static size_t colour_of(const json_t *all, size_t i)
{
    size_t c = 0;
    for (size_t k = 0; k <= i; k++) {
        const char *kind = json_string_value(json_object_get(json_array_get(all, k), "kind"));
        int band = kind && strcmp(kind, "band") == 0;
        if (k == i)
            return band && c ? c - 1 : c;
        c += !band;
    }
    return c;
}

/* The widest a band is drawn, in pixels of pane p (0 for no points). */
static double band_px(const struct pane *p, const json_t *band)
{
    const json_t *lo = json_object_get(band, "y"), *hi = json_object_get(band, "y2");
    double w = 0;
    for (size_t i = 0; i < json_array_size(lo) && i < json_array_size(hi); i++) {
        double a = json_number_value(json_array_get(lo, i)),
               b = json_number_value(json_array_get(hi, i));
        if (isfinite(a) && isfinite(b))
            w = fmax(w, fabs(py(p, b) - py(p, a)));
    }
    return w;
}

/* The legend: an entry per series; the 95 % bands one entry between them
 * ("shaded: 95 % bands") rather than one each, and such a band too thin to
 * see (under 2 px) said below the legend, not drawn as if seen.
 * Returns the y below the last line written. */
static double legend(FILE *o, const struct pane *p, const json_t *all, double x, double y)
{
    size_t i, row = 0, nband = 0, thin = 0;
    json_t *s;
    json_array_foreach(all, i, s)
    {
        const char *kind = json_string_value(json_object_get(s, "kind"));
        const char *name = json_string_value(json_object_get(s, "name"));
        int band = kind && strcmp(kind, "band") == 0;
        if (band && name && strstr(name, "95 % band")) {
            nband++;
            thin += band_px(p, s) < 2;
            continue;
        }
        if (!name) /* a series drawn without an entry (a second limit) */
            continue;
        const char *c = mf_figure_colour(all, i);
        double yy = y + 16 * (double)row++;
        if (band) /* a band of its own (a bar, an event's area): its entry */
            fprintf(o, "<rect x='%.1f' y='%.1f' width='18' height='8' fill='%s' "
                       "fill-opacity='0.2'/>",
                    x, yy - 7, c);
        else
            fprintf(o, "<line x1='%.1f' y1='%.1f' x2='%.1f' y2='%.1f' stroke='%s' "
                       "stroke-width='2'/>",
                    x, yy - 3, x + 18, yy - 3, c);
        fprintf(o, "<text x='%.1f' y='%.1f' font-size='11'>", x + 24, yy);
        mf_report_xml_text(o, json_string_value(json_object_get(s, "name")));
        fputs("</text>\n", o);
    }
    if (nband > thin) {
        double yy = y + 16 * (double)row++;
        fprintf(o, "<rect x='%.1f' y='%.1f' width='18' height='8' fill='gray' "
                   "fill-opacity='0.3'/><text x='%.1f' y='%.1f' font-size='11'>shaded: 95 %% "
                   "band%s</text>\n",
                x, yy - 7, x + 24, yy, nband - thin == 1 ? "" : "s");
    }
    if (thin) {
        double yy = y + 16 * (double)row++;
        fprintf(o, "<text x='%.1f' y='%.1f' font-size='10' fill='#555'>%zu 95 %% band%s "
                   "thinner than</text><text x='%.1f' y='%.1f' font-size='10' fill='#555'>"
                   "the line%s: not visible</text>\n",
                x, yy, thin, thin == 1 ? "" : "s", x, yy + 12, thin == 1 ? "" : "s");
        row++;
    }
    return y + 16 * (double)row;
}

void mf_svg_figure(FILE *o, const json_t *fig)
{
    const json_t *all = json_object_get(fig, "series");
    const json_t *res = json_object_get(fig, "residual");
    const json_t *rs = json_object_get(res, "series");
    int has_res = json_array_size(rs) > 0;
    int ylog = json_is_true(json_object_get(json_object_get(fig, "y"), "log"));
    struct pane main = {L_MARGIN, T_MARGIN, W - L_MARGIN - R_MARGIN, H_MAIN - T_MARGIN - GAP,
                        {HUGE_VAL, -HUGE_VAL}, {HUGE_VAL, -HUGE_VAL}, ylog};
    size_t i;
    json_t *s;
    json_array_foreach(all, i, s)
    {
        extend(&main.xr, json_object_get(s, "x"), 0);
        extend(&main.yr, json_object_get(s, "y"), ylog);
        extend(&main.yr, json_object_get(s, "y2"), ylog);
    }
    json_array_foreach(rs, i, s) extend(&main.xr, json_object_get(s, "x"), 0);
    pad(&main.xr);
    pad(&main.yr);
    double height = H_MAIN + (has_res ? H_RES : 0);
    fprintf(o, "<svg xmlns='http://www.w3.org/2000/svg' width='%.0f' height='%.0f' "
               "viewBox='0 0 %.0f %.0f' font-family='sans-serif'>\n"
               "<rect width='100%%' height='100%%' fill='white'/>\n"
               "<text x='%.1f' y='22' font-size='14' text-anchor='middle'>",
            W, height, W, height, W / 2);
    mf_report_xml_text(o, json_string_value(json_object_get(fig, "title")));
    fputs("</text>\n", o);
    axes(o, &main, json_string_value(json_object_get(json_object_get(fig, "x"), "label")),
         json_string_value(json_object_get(json_object_get(fig, "y"), "label")));
    /* the regions the figure marks (a diagnosis's located mismatch) */
    json_array_foreach(json_object_get(fig, "regions"), i, s)
    {
        double a = px(&main, json_number_value(json_array_get(s, 0))),
               b = px(&main, json_number_value(json_array_get(s, 1)));
        fprintf(o, "<rect x='%.1f' y='%.1f' width='%.1f' height='%.1f' fill='orange' "
                   "fill-opacity='0.2'/>\n",
                fmax(main.x0, fmin(a, b)), main.y0, fmax(fabs(b - a), 1), main.h);
    }
    json_array_foreach(all, i, s) series(o, &main, s, mf_figure_colour(all, i));
    legend(o, &main, all, W - R_MARGIN + 15, T_MARGIN + 10);
    if (has_res) {
        struct pane rp = {L_MARGIN, H_MAIN, main.w, H_RES - GAP, main.xr,
                          {HUGE_VAL, -HUGE_VAL}, 0};
        json_array_foreach(rs, i, s) extend(&rp.yr, json_object_get(s, "y"), 0);
        pad(&rp.yr);
        axes(o, &rp, "", json_string_value(json_object_get(res, "label")));
        json_array_foreach(rs, i, s) series(o, &rp, s, colour[(i + 4) % NCOLOUR]);
    }
    fputs("</svg>\n", o);
}

char *mf_svg_figure_text(const char *fig_json)
{
    json_t *fig = fig_json ? json_loads(fig_json, 0, NULL) : NULL;
    char *buf = NULL;
    size_t len = 0;
    FILE *o = fig ? open_memstream(&buf, &len) : NULL;
    if (o) {
        mf_svg_figure(o, fig);
        if (fclose(o) != 0) {
            free(buf);
            buf = NULL;
        }
    }
    json_decref(fig);
    return buf;
}
