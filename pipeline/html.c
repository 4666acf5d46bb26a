/* The batch's HTML report (include/matfit/batch.h: mf_batch_html):
 * every figure drawn by gnuplot (matfit/gnuplot.h: one look) from data and
 * script files kept beside them (so users can restyle them), the library's
 * own figure documents translated, and one self-contained HTML page, written
 * atomically.  Drawn from what the batch holds: each fit's datasets and
 * results (no raw file is read again), the fit's own model curves (the
 * Joule curve is the fit whose C and H went into the parameter file), the
 * diagnoses, and the warnings as data (mf_batch_warnings). */
#define _XOPEN_SOURCE 700
#define _GNU_SOURCE /* posix_spawn_file_actions_addchdir_np */
#include "matfit/batch.h"

#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <errno.h>
#include <string.h>
#include <sys/wait.h>
#include <spawn.h>
#include <fcntl.h>
#include <unistd.h>
#include <sys/stat.h>

#include "matfit/atomic.h"
#include "matfit/consistency.h"
#include "matfit/diagnose.h"
#include "matfit/forms.h"
#include "matfit/hyperelastic.h"
#include "matfit/joule.h"
#include "matfit/modulus.h"
#include "matfit/params.h"
#include "matfit/tma.h"
#include "matfit/report.h"
#include "matfit/predict.h"
#include "matfit/gnuplot.h"
#include "matfit/report_archive.h"
#include "html_page.h"

struct fig {
    char name[64], title[160];
};

struct ctx {
    const char *out;
    char figdir[4200];
    struct fig *figs; /* [nfig], grown (no cap) */
    int nfig, figcap, nomem;
    const mf_batch_result *r;
    mf_error fail; /* a figure that could not be written (fail.code) */
};

/* The kind's set when its fits all succeeded, else NULL. */
static const mf_fitset *set_of(const struct ctx *c, const mf_fitkind *k)
{
    for (size_t i = 0; i < c->r->njobs; i++)
        if (c->r->job[i].kind == k && c->r->job[i].set && !c->r->job[i].set->bad &&
            c->r->job[i].set->nread)
            return c->r->job[i].set;
    return NULL;
}

/* The kind's JSON document, from its results (a new reference), or NULL. */
static json_t *load_kind(const struct ctx *c, const mf_fitkind *k)
{
    const mf_fitset *s = set_of(c, k);
    return s ? mf_fitset_json(s) : NULL;
}

/* The kind's first dataset, or NULL (owned by the set). */
static mf_dataset *first_ds(const struct ctx *c, const mf_fitkind *k)
{
    const mf_fitset *s = set_of(c, k);
    return s ? s->ds[0] : NULL;
}

/* The dataset the set read from path, or NULL (owned by the set). */
static mf_dataset *ds_of(const mf_fitset *s, const char *path)
{
    for (size_t i = 0; s && path && i < s->nread; i++)
        if (strcmp(mf_dataset_path(s->ds[i]), path) == 0)
            return s->ds[i];
    return NULL;
}

static FILE *fopen_in(const char *dir, const char *name, const char *mode)
{
    char p[4400];
    snprintf(p, sizeof p, "%s/%s", dir, name);
    return fopen(p, mode);
}

static json_t *load(const struct ctx *c, const char *name)
{
    char p[4400];
    snprintf(p, sizeof p, "%s/%s", c->out, name);
    return json_load_file(p, 0, NULL);
}

/* Starts a figure's script: SVG, the title, and a residual pane where
 * asked (data and fit above, residuals below). */
/* Room for one more figure; 0 when out of memory (said by c->nomem). */
static int room(struct ctx *c)
{
    if (c->nfig == c->figcap) {
        int cap = c->figcap ? 2 * c->figcap : 16;
        struct fig *f = realloc(c->figs, (size_t)cap * sizeof *f);
        if (!f) {
            c->nomem = 1;
            return 0;
        }
        c->figs = f;
        c->figcap = cap;
    }
    return 1;
}

static FILE *script_sized(struct ctx *c, const char *name, const char *title, int w, int h);

static FILE *script(struct ctx *c, const char *name, const char *title)
{
    return script_sized(c, name, title, 760, 520);
}

/* A figure's gnuplot script, begun: the terminal (SVG w x h; PNG at twice
 * that for slides), the title, the grid and the key. */
static FILE *script_sized(struct ctx *c, const char *name, const char *title, int w, int h)
{
    if (!room(c))
        return NULL;
    FILE *gp = fopen_in(c->figdir, name, "w");
    if (!gp)
        return NULL;
    char base[64];
    snprintf(base, sizeof base, "%.*s", (int)(strlen(name) - 3), name);
    mf_gnuplot_preamble(gp, base, title, w, h);
    snprintf(c->figs[c->nfig].name, sizeof c->figs[0].name, "%s", base);
    snprintf(c->figs[c->nfig].title, sizeof c->figs[0].title, "%s", title);
    c->nfig++;
    return gp;
}

/* Two panes, data and fit above, residuals below on the same x axis: the
 * top one is begun here, the bottom one drawn by residual_pane(). */
static void top_pane(FILE *gp)
{
    /* the panes share their x axis: one left margin, the data's x range */
    fprintf(gp, "set multiplot layout 2,1\nset lmargin 12\nset autoscale xfix\n"
                "set format x ''\n");
}

static void residual_pane(FILE *gp, const char *xlabel, const char *ylabel,
                          const char *plot)
{
    fprintf(gp, "unset arrow\nunset logscale y\nset format x '%%g'\n"
                "set title ''\nset key off\nset xlabel '%s'\nset ylabel '%s'\n"
                "set arrow from graph 0, first 0 to graph 1, first 0 nohead lc 'gray'\n"
                "plot %s\nunset multiplot\n",
            xlabel, ylabel, plot);
}

static double line_at(json_t *l, double T)
{
    return json_number_value(json_object_get(l, "intercept")) +
           json_number_value(json_object_get(l, "slope")) * T;
}

/* Inputs:  c the report's context (the batch's results)
 * Outputs: figures/dsc.* appended to c->figs; a failure in c->fail
 * Returns: nothing. */
/* y at the row whose x is nearest to x0 (NAN for no rows). */
static double nearest(const double *x, const double *y, size_t n, double x0)
{
    size_t b = 0;
    for (size_t i = 1; i < n; i++)
        if (fabs(x[i] - x0) < fabs(x[b] - x0))
            b = i;
    return n ? y[b] : NAN;
}

/* The DSC figure: the scan, the glass transition's construction with
 * onset, midpoint and end labelled on the curve, each event's area shaded
 * against its baseline and its enthalpy on its peak, the legend below.
 * Inputs:  c the report (its DSC set and dsc.json)
 * Returns: nothing; dsc.dat, dsc_events.dat and dsc.gp written, none where
 *          the batch has no DSC fit. */
static void fig_dsc(struct ctx *c)
{
    json_t *j = load_kind(c, &mf_fitkind_dsc);
    mf_dataset *ds = first_ds(c, &mf_fitkind_dsc);
    if (!j || !ds)
        goto out;
    double mass, sgn = 1;
    mf_dataset_meta_number(ds, "mass_mg", &mass, NULL);
    const char *exo = mf_dataset_meta_string(ds, "exo");
    if (exo && strcmp(exo, "down") == 0)
        sgn = -1;
    const double *T = mf_dataset_column(ds, "temperature_C", NULL);
    const double *q = mf_dataset_column(ds, "heat_flow_mW", NULL);
    FILE *d = fopen_in(c->figdir, "dsc.dat", "w");
    json_t *tg = json_object_get(j, "tg");
    json_t *con = json_object_get(tg, "construction");
    /* the inflection tangent is drawn across the step only, lest it set the scale */
    double tlo = json_number_value(json_object_get(tg, "onset_C")) - 8;
    double thi = json_number_value(json_object_get(tg, "end_C")) + 8;
    for (size_t i = 0; d && i < mf_dataset_rows(ds); i++) {
        double t = T[i];
        fprintf(d, "%g %g", t, sgn * q[i] / mass);
        if (con) {
            double tan = line_at(json_object_get(con, "tangent"), t);
            fprintf(d, " %g %g %g", line_at(json_object_get(con, "before"), t),
                    line_at(json_object_get(con, "after"), t),
                    t >= tlo && t <= thi ? tan : NAN);
        } else
            fprintf(d, " NaN NaN NaN");
        fputc('\n', d);
    }
    if (d)
        fclose(d);
    /* one block per thermal event: the curve and the baseline the fit
     * integrated it against (ISO 11357-3; dsc.json, row by row), so the
     * area, the enthalpy, is shaded between them */
    json_t *base = json_object_get(j, "event_baseline_W_per_g");
    FILE *ev = fopen_in(c->figdir, "dsc_events.dat", "w");
    char evplot[4096] = "", labels[4096] = "";
    int seen_kind = 0, nlab = 0;
    size_t k;
    json_t *e;
    json_array_foreach(json_object_get(j, "events"), k, e)
    {
        json_t *lim = json_object_get(e, "limits_C");
        double lo = json_number_value(json_array_get(lim, 0));
        double hi = json_number_value(json_array_get(lim, 1));
        int exo_ev = strcmp(json_string_value(json_object_get(e, "kind")), "exotherm") == 0;
        for (size_t i = 0; ev && i < mf_dataset_rows(ds); i++) {
            json_t *bl = json_array_get(base, i);
            if (T[i] >= lo && T[i] <= hi && json_is_number(bl))
                fprintf(ev, "%g %g %g\n", T[i], sgn * q[i] / mass, json_number_value(bl));
        }
        if (ev)
            fprintf(ev, "\n\n");
        size_t used = strlen(evplot);
        /* one legend entry per kind; the enthalpy labelled on its peak */
        snprintf(evplot + used, sizeof evplot - used,
                 "'dsc_events.dat' i %zu u 1:2:3 w filledcurves fc '%s' fs transparent "
                 "solid 0.35 noborder t '%s', ",
                 k, exo_ev ? "red" : "blue",
                 (exo_ev ? !(seen_kind & 1) : !(seen_kind & 2))
                     ? (exo_ev ? "exotherm (area: enthalpy)" : "endotherm (area: enthalpy)")
                     : "");
        seen_kind |= exo_ev ? 1 : 2;
        double pk = json_number_value(json_object_get(e, "peak_C"));
        double ypk = nearest(T, q, mf_dataset_rows(ds), pk) * sgn / mass;
        if (isfinite(pk) && isfinite(ypk) && nlab < 16) {
            used = strlen(labels);
            snprintf(labels + used, sizeof labels - used,
                     "set label '%.1f J/g' at %g, %g center offset 0,%s noenhanced\n",
                     json_number_value(json_object_get(e, "enthalpy_J_per_g")), pk, ypk,
                     exo_ev ? "0.9" : "-0.9");
            nlab++;
        }
    }
    if (ev)
        fclose(ev);
    FILE *gp = script(c, "dsc.gp", "DSC: heat flow with the glass transition and events");
    if (!gp)
        goto out;
    /* the legend below the plot, never over the step; onset, midpoint and
     * end marked on the curve and labelled (as TRIOS does) */
    fprintf(gp, "set xlabel 'temperature (degC)'\nset ylabel 'heat flow (W/g, exo up)'\n"
                "set key below horizontal maxrows 2\n%s", labels);
    if (json_is_object(tg)) {
        static const char *const at[] = {"onset_C", "midpoint_C", "end_C"};
        static const char *const nm[] = {"onset", "midpoint", "end"};
        for (int a = 0; a < 3; a++) {
            double x = json_number_value(json_object_get(tg, at[a]));
            double yv = nearest(T, q, mf_dataset_rows(ds), x) * sgn / mass;
            if (!isfinite(x) || !isfinite(yv))
                continue;
            fprintf(gp, "set arrow from %g, graph 0 to %g, graph 1 nohead dt %d lc 'gray'\n"
                        "set label '%s %.1f' at %g, %g point pt 7 ps 0.8 lc 'black' "
                        "offset %s noenhanced\n",
                    x, x, a == 1 ? 3 : 2, nm[a], x, x, yv,
                    a == 0 ? "-1,1.2 right" : a == 1 ? "1,0.6 left" : "1,-1 left");
        }
    }
    fprintf(gp, "plot %s'dsc.dat' u 1:2 w l lw 1.5 lc 'black' t 'heat flow'", evplot);
    if (con)
        fprintf(gp, ", '' u 1:3 w l dt 2 lw 1.5 lc 'dark-orange' t 'baseline before Tg', "
                    "'' u 1:4 w l dt 2 lw 1.5 lc 'dark-cyan' t 'baseline after Tg', "
                    "'' u 1:5 w l dt 4 lw 1.5 lc 'dark-red' t 'inflection tangent'");
    fprintf(gp, "\n");
    fclose(gp);
out:
    json_decref(j);
}

static void fig_tma(struct ctx *c)
{
    json_t *j = load_kind(c, &mf_fitkind_tma);
    mf_dataset *ds = first_ds(c, &mf_fitkind_tma);
    if (!j || !ds)
        goto out;
    double L0;
    mf_dataset_meta_number(ds, "initial_height_mm", &L0, NULL);
    const double *T = mf_dataset_column(ds, "temperature_C", NULL);
    const double *dl = mf_dataset_column(ds, "dimension_change_um", NULL);
    json_t *pp = json_object_get(json_object_get(j, "fit"), "parameters");
    double p[5];
    const char *nm[5] = {"eps_break", "cte_below", "cte_above", "T_break", "width"};
    for (int i = 0; i < 5; i++)
        p[i] = json_number_value(json_object_get(json_object_get(pp, nm[i]), "value"));
    FILE *d = fopen_in(c->figdir, "tma.dat", "w");
    /* the axes fit the data: the two lines extended over the whole range
     * would otherwise set them (to -10,000 um/m below a break) */
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    for (size_t i = 0; i < mf_dataset_rows(ds); i++) {
        lo = fmin(lo, 1e6 * dl[i] * 1e-3 / L0);
        hi = fmax(hi, 1e6 * dl[i] * 1e-3 / L0);
    }
    double padv = 0.08 * (hi - lo > 0 ? hi - lo : 1);
    for (size_t i = 0; d && i < mf_dataset_rows(ds); i++) {
        double eps = dl[i] * 1e-3 / L0, m = mf_tma_model_eval(1, p, T[i]);
        fprintf(d, "%g %g %g %g %g %g\n", T[i], 1e6 * eps, 1e6 * m, 1e6 * (eps - m),
                1e6 * (p[0] + p[1] * (T[i] - p[3])), 1e6 * (p[0] + p[2] * (T[i] - p[3])));
    }
    if (d)
        fclose(d);
    FILE *gp = script(c, "tma.gp", "TMA: strain with the two lines and the break");
    if (!gp)
        goto out;
    top_pane(gp);
    fprintf(gp, "set ylabel 'dL/L0 (um/m)'\nset yrange [%g:%g]\n"
                "set arrow from %g, graph 0 to %g, graph 1 nohead dt 3\n"
                "set label 'break %.1f degC' at %g, graph 0.95 offset 0.5,0 noenhanced\n"
                "plot 'tma.dat' u 1:2 w p pt 7 ps 0.3 t 'data', '' u 1:3 w l lw 2 t "
                "'segmented fit', '' u 1:5 w l dt 2 t 'below Tg, extended', '' u 1:6 w l "
                "dt 2 t 'above Tg, extended'\nunset label\nset autoscale y\n",
            lo - padv, hi + padv, p[3], p[3], p[3], p[3]);
    residual_pane(gp, "temperature (degC)", "residual (um/m)",
                  "'tma.dat' u 1:4 w p pt 7 ps 0.3");
    fclose(gp);
out:
    json_decref(j);
}

static void fig_resistivity(struct ctx *c)
{
    json_t *j = load_kind(c, &mf_fitkind_resistivity);
    mf_dataset *ds = first_ds(c, &mf_fitkind_resistivity);
    if (!j || !ds)
        goto out;
    double L, W, t;
    mf_dataset_meta_number(ds, "length_mm", &L, NULL);
    mf_dataset_meta_number(ds, "width_mm", &W, NULL);
    mf_dataset_meta_number(ds, "thickness_mm", &t, NULL);
    const double *T = mf_dataset_column(ds, "temperature_C", NULL);
    const double *R = mf_dataset_column(ds, "resistance_ohm", NULL);
    double r0 = json_number_value(json_object_get(j, "rho_ref_ohm_m"));
    double k = json_number_value(json_object_get(j, "slope_ohm_m_per_C"));
    double ref = json_number_value(json_object_get(j, "ref_C"));
    FILE *d = fopen_in(c->figdir, "resistivity.dat", "w");
    size_t imax = 0;
    for (size_t i = 0; i < mf_dataset_rows(ds); i++)
        if (T[i] > T[imax])
            imax = i;
    for (size_t i = 0; d && i < mf_dataset_rows(ds); i++) {
        if (i == imax + 1)
            fprintf(d, "\n\n"); /* the cooling branch: a second data block */
        double rho = R[i] * W * t / L * 1e-3;
        fprintf(d, "%g %g %g\n", T[i], rho, r0 + k * (T[i] - ref));
    }
    if (d)
        fclose(d);
    FILE *gp = script(c, "resistivity.gp", "Resistivity: heating and cooling branches");
    if (gp) {
        top_pane(gp);
        fprintf(gp, "set ylabel 'resistivity (ohm m)'\n"
                    "plot 'resistivity.dat' i 0 u 1:2 w lp pt 7 ps 0.5 t 'heating', '' i 1 "
                    "u 1:2 w lp pt 5 ps 0.5 t 'cooling', '' i 0:1 u 1:3 w l lw 2 lc 'black' "
                    "t 'linear approximation'\n");
        residual_pane(gp, "temperature (degC)", "data - line (ohm m)",
                      "'resistivity.dat' i 0 u 1:($2-$3) w lp pt 7 ps 0.5, '' i 1 u "
                      "1:($2-$3) w lp pt 5 ps 0.5");
        fclose(gp);
    }
out:
    json_decref(j);
}

static double form_at(json_t *model, double T)
{
    const mf_form *f = mf_form_find(json_string_value(json_object_get(model, "name")));
    if (!f)
        return NAN;
    double p[MF_FORM_MAXP];
    json_t *pars = json_object_get(model, "parameters");
    for (size_t i = 0; i < f->npar; i++)
        p[i] = json_number_value(json_object_get(json_object_get(pars, f->par[i]), "value"));
    return f->eval(p, T);
}

static void fig_modulus(struct ctx *c)
{
    json_t *j = load_kind(c, &mf_fitkind_modulus);
    if (!j)
        return;
    FILE *d = fopen_in(c->figdir, "modulus.dat", "w");
    size_t k;
    json_t *s;
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    json_array_foreach(json_object_get(j, "specimens"), k, s)
    {
        double T = json_number_value(json_object_get(s, "temperature_C"));
        lo = fmin(lo, T);
        hi = fmax(hi, T);
        double E = json_number_value(json_object_get(s, "modulus_Pa"));
        json_t *m = json_object_get(j, "model");
        if (d)
            fprintf(d, "%g %g %g\n", T, E / 1e6,
                    json_is_object(m) ? log(E / form_at(m, T)) : NAN);
    }
    if (d) {
        json_t *m = json_object_get(j, "model");
        fprintf(d, "\n\n");
        for (int i = 0; json_is_object(m) && i <= 200; i++) {
            double T = lo + (hi - lo) * i / 200.0;
            fprintf(d, "%g %g", T, form_at(m, T) / 1e6);
            json_t *a;
            size_t q;
            json_array_foreach(json_object_get(m, "alternatives"), q, a)
                fprintf(d, " %g", form_at(a, T) / 1e6);
            fputc('\n', d);
        }
        fclose(d);
    }
    FILE *gp = script(c, "modulus.gp", "Young's modulus against temperature (log axis)");
    if (gp) {
        json_t *m = json_object_get(j, "model");
        top_pane(gp);
        fprintf(gp, "set logscale y\nset ylabel 'E (MPa)'\n"
                    "set key bottom left\nplot 'modulus.dat' i 0 u 1:2 w p pt 7 ps 0.6 t "
                    "'specimens', '' i 1 u 1:2 w l lw 2 t '%s (chosen)'",
                json_is_object(m) ? json_string_value(json_object_get(m, "name")) : "");
        json_t *a;
        size_t q;
        json_array_foreach(json_object_get(m, "alternatives"), q, a)
            fprintf(gp, ", '' i 1 u 1:%zu w l dt 2 t '%s'", q + 3,
                    json_string_value(json_object_get(a, "name")));
        fprintf(gp, "\n");
        residual_pane(gp, "temperature (degC)", "ln E - ln model",
                      "'modulus.dat' i 0 u 1:3 w p pt 7 ps 0.6");
        fclose(gp);
    }
    json_decref(j);
}

/* Stress-strain curves, one specimen per temperature, each with its
 * modulus line drawn over the strain range it was fitted on (the ISO 527-1
 * chord, or the regression range where the chord fell back), strains from
 * the toe-compensated origin (ASTM D638 X1).
 * Inputs/Outputs/Returns: as fig_dsc. */
/* A step of 1, 2 or 5 x 10^k at least raw (1 for none). */
static double nice_step(double raw)
{
    if (!(raw > 0) || !isfinite(raw))
        return 1;
    double p = pow(10, floor(log10(raw))), m = raw / p;
    return (m <= 1 ? 1 : m <= 2 ? 2 : m <= 5 ? 5 : 10) * p;
}

/* The tensile curves by temperature, one panel each (small multiples):
 * every specimen's curve, its modulus line over the strain range it was
 * fitted on (thick), that range shaded, and the panel's mean modulus.
 * Inputs:  c the report (its modulus set and modulus.json)
 * Returns: nothing; tensile.dat and tensile.gp written, none without a
 *          modulus fit. */
static void fig_tensile(struct ctx *c)
{
    const mf_fitset *set = set_of(c, &mf_fitkind_modulus);
    json_t *j = load_kind(c, &mf_fitkind_modulus);
    if (!j)
        return;
    json_t *groups = json_object_get(j, "by_temperature");
    size_t ng = json_array_size(groups);
    FILE *d = fopen_in(c->figdir, "tensile.dat", "w");
    /* blocks in order: per group, per specimen; each block's group index */
    int *grp = malloc((json_array_size(json_object_get(j, "specimens")) + 1) * sizeof *grp);
    /* per panel: the strain and stress its curves reach, the fitted range */
    struct panel {
        double xmax, ymax, lo, hi;
    } *pn = calloc(ng ? ng : 1, sizeof *pn);
    int blocks = 0;
    size_t g;
    json_t *gr;
    json_array_foreach(groups, g, gr)
    {
        double Tg = json_number_value(json_object_get(gr, "temperature_C"));
        const char *mat = json_string_value(json_object_get(gr, "material"));
        size_t k;
        json_t *s;
        json_array_foreach(json_object_get(j, "specimens"), k, s)
        {
            const char *smat = json_string_value(json_object_get(s, "material"));
            if (!d || !grp || !pn ||
                json_number_value(json_object_get(s, "temperature_C")) != Tg ||
                (mat && smat && strcmp(mat, smat) != 0))
                continue;
            mf_dataset *ds = ds_of(set, json_string_value(json_object_get(s, "file")));
            json_t *rg = json_object_get(s, "fit_range_strain");
            double lo = json_number_value(json_array_get(rg, 0));
            double hi = json_number_value(json_array_get(rg, 1));
            double E = json_number_value(json_object_get(s, "modulus_Pa"));
            double a = json_number_value(json_object_get(s, "intercept_Pa"));
            double toe = json_number_value(json_object_get(s, "toe_strain"));
            double es = json_number_value(json_object_get(s, "strain_at_strength"));
            double *e = NULL, *sg = NULL;
            size_t n = 0;
            if (json_is_number(json_array_get(rg, 0)) && ds &&
                mf_tensile_curve(ds, &e, &sg, &n, NULL) == MF_OK) {
                /* to the strength, or three times the fitted range */
                double xend = fmax(isfinite(es) ? es : 0, 3 * hi);
                for (size_t i = 0; i < n; i++) {
                    double x = e[i] - toe;
                    if (x > xend)
                        break;
                    fprintf(d, "%g %g", 100 * x, sg[i] / 1e6);
                    pn[g].ymax = fmax(pn[g].ymax, sg[i] / 1e6);
                    if (x >= lo && x <= hi)
                        fprintf(d, " %g\n", (a + E * x) / 1e6);
                    else
                        fprintf(d, " NaN\n");
                }
                fprintf(d, "\n\n");
                pn[g].xmax = fmax(pn[g].xmax, 100 * xend);
                pn[g].lo = 100 * lo;
                pn[g].hi = 100 * hi;
                grp[blocks++] = (int)g;
            }
            free(e);
            free(sg);
        }
    }
    if (d)
        fclose(d);
    FILE *gp = NULL;
    int cols = ng <= 3 ? (int)ng : ng <= 8 ? 4 : 5, rows = cols ? ((int)ng + cols - 1) / cols : 0;
    if (blocks && rows)
        gp = script_sized(c, "tensile.gp", "Tensile curves by temperature: each specimen, its "
                          "modulus line over its fitted strain range (shaded)", 250 * cols,
                          230 * rows + 60);
    if (gp) {
        fprintf(gp, "set multiplot layout %d,%d title \"Tensile curves by temperature: each "
                    "specimen, its modulus line over its fitted strain range (shaded)\" "
                    "noenhanced\nset title ''\nset key off\nset xlabel 'strain (%%)'\n"
                    "set ylabel 'stress (MPa)'\nset lmargin 9\n",
                rows, cols);
        json_array_foreach(groups, g, gr)
        {
            /* four or five ticks a panel: a small one is read at a glance */
            fprintf(gp, "set title '%g degC (n %lld): E %.4g MPa' noenhanced\n"
                        "set xrange [0:%g]\nset xtics %g\nset ytics %g\nset yrange [0:*]\n"
                        "set object 1 rect from %g, graph 0 to %g, graph 1 "
                        "behind fc 'gray' fs solid 0.25 noborder\nplot ",
                    json_number_value(json_object_get(gr, "temperature_C")),
                    (long long)json_integer_value(json_object_get(gr, "n")),
                    json_number_value(json_object_get(gr, "mean_Pa")) / 1e6,
                    pn[g].xmax > 0 ? pn[g].xmax : 1, nice_step(pn[g].xmax / 4),
                    nice_step(pn[g].ymax / 4), pn[g].lo, pn[g].hi);
            int first = 1;
            for (int b = 0; b < blocks; b++)
                if (grp[b] == (int)g) {
                    fprintf(gp, "%s'tensile.dat' i %d u 1:2 w l lc %d, '' i %d u 1:3 w l lw 4 "
                                "lc %d", first ? "" : ", ", b, b % 8 + 1, b, b % 8 + 1);
                    first = 0;
                }
            if (first)
                fprintf(gp, "NaN");
            fprintf(gp, "\nunset object 1\n");
        }
        fprintf(gp, "unset multiplot\n");
        fclose(gp);
    }
    free(grp);
    free(pn);
    json_decref(j);
}

static void fig_ogden(struct ctx *c)
{
    const mf_fitset *set = set_of(c, &mf_fitkind_ogden);
    json_t *j = load_kind(c, &mf_fitkind_ogden);
    if (!j)
        return;
    double mu[3], al[3];
    int N = (int)json_integer_value(json_object_get(j, "terms"));
    for (int k = 0; k < N && k < 3; k++) {
        mu[k] = json_number_value(json_array_get(json_object_get(j, "mu_Pa"), (size_t)k));
        al[k] = json_number_value(json_array_get(json_object_get(j, "alpha"), (size_t)k));
    }
    FILE *d = fopen_in(c->figdir, "ogden.dat", "w");
    int blocks = 0;
    char names[16][96];
    for (size_t i = 0; d && set && i < set->nread && blocks < 16; i++) {
        mf_dataset *ds = set->ds[i];
        const char *ms = mf_dataset_meta_string(ds, "mode");
        int mode = ms && !strcmp(ms, "equibiaxial") ? MF_EQUIBIAXIAL
                   : ms && !strcmp(ms, "planar") ? MF_PLANAR : MF_UNIAXIAL;
        const double *l = mf_dataset_column(ds, "stretch", NULL);
        const double *P = mf_dataset_column(ds, "nominal_stress_MPa", NULL);
        for (size_t r = 0; r < mf_dataset_rows(ds); r++) {
            fprintf(d, "%g %g %g", l[r], P[r], mf_ogden_stress(mode, N, mu, al, l[r]) / 1e6);
            /* each term's own share of the stress (the modes named) */
            for (int k = 0; k < N && k < 3; k++)
                fprintf(d, " %g", mf_ogden_stress(mode, 1, mu + k, al + k, l[r]) / 1e6);
            fputc('\n', d);
        }
        fprintf(d, "\n\n");
        if (blocks < 16) {
            const char *base = strrchr(mf_dataset_path(ds), '/');
            snprintf(names[blocks], sizeof names[0], "%s (%s)",
                     base ? base + 1 : mf_dataset_path(ds), ms ? ms : "uniaxial");
            blocks++;
        }
    }
    if (d)
        fclose(d);
    FILE *gp = script(c, "ogden.gp", "Silicone: nominal stress, data and Ogden fit");
    if (gp) {
        top_pane(gp);
        fprintf(gp, "set ylabel 'nominal stress (MPa)'\nplot ");
        for (int b = 0; b < blocks; b++) {
            fprintf(gp, "%s'ogden.dat' i %d u 1:2 w p pt 7 ps 0.4 t '%s', '' i %d u "
                        "1:3 w l lw 2 t '%sOgden, %d term%s'",
                    b ? ", " : "", b, names[b], b, b ? "" : "", N, N == 1 ? "" : "s");
            for (int k = 0; b == 0 && k < N && k < 3; k++)
                fprintf(gp, ", '' i 0 u 1:%d w l dt %d lw 1.5 t 'term %d: mu %.3g MPa, "
                            "alpha %.3g'",
                        4 + k, k + 2, k + 1, mu[k] / 1e6, al[k]);
        }
        fprintf(gp, "\n");
        residual_pane(gp, "stretch", "data - fit (MPa)",
                      "for [b=0:*] 'ogden.dat' i b u 1:($2-$3) w p pt 7 ps 0.4");
        fclose(gp);
    }
    json_decref(j);
}

/* Joule recordings with the fitted Eq. (2) (the fit whose C and H went
 * into the parameter file), and the first recording's diagnosis.
 * Inputs/Outputs/Returns: as fig_dsc. */
static void fig_joule(struct ctx *c)
{
    const mf_fitset *set = set_of(c, &mf_fitkind_joule);
    FILE *d = fopen_in(c->figdir, "joule.dat", "w");
    FILE *dg = fopen_in(c->figdir, "diagnose.dat", "w");
    FILE *gr = fopen_in(c->figdir, "diagnose_regions.gp", "w");
    int blocks = 0, obj = 0, dblocks = 0;
    for (size_t i = 0; d && set && i < set->nread; i++) {
        const mf_joule_result *jr = set->res[i];
        for (size_t k = 0; k < jr->n; k++)
            fprintf(d, "%g %g %g\n", jr->t[k], jr->T[k], jr->Tmodel[k]);
        fprintf(d, "\n\n");
        blocks++;
    }
    for (size_t i = 0; dg && gr && i < c->r->ndiag; i++) {
        const mf_batch_diagnosis *x = &c->r->diag[i];
        if (!x->r)
            continue;
        for (size_t k = 0; k < x->m.n; k++)
            fprintf(dg, "%g %g %g %g %g\n", x->m.t[k], x->m.y[k], x->r->model_base[k],
                    x->r->model_best[k], x->m.y[k] - x->r->model_base[k]);
        fprintf(dg, "\n\n");
        for (size_t k = 0; k < x->r->nregions && dblocks == 0; k++)
            fprintf(gr, "set object %d rect from %g, graph 0 to %g, graph 1 fc rgb "
                        "'orange' fs transparent solid 0.2 noborder\n",
                    ++obj, x->r->region_from[k], x->r->region_to[k]);
        dblocks++;
    }
    if (d)
        fclose(d);
    if (dg)
        fclose(dg);
    if (gr)
        fclose(gr);
    if (!blocks && !dblocks)
        return;
    FILE *gp = blocks ? script(c, "joule.gp", "Joule heating and cooling: recordings and "
                                             "Eq. (2)")
                      : NULL;
    if (gp) {
        top_pane(gp);
        fprintf(gp, "set ylabel 'temperature (degC)'\nset key top right\nplot ");
        for (int b = 0; b < blocks; b++)
            /* a recording and its model in one colour, one legend entry */
            fprintf(gp, "%s'joule.dat' i %d u 1:2 w p pt 7 ps 0.25 lc %d notitle, '' i %d "
                        "u 1:3 w l lw 1.5 lc %d t 'recording %d (points) and Eq. (2)'",
                    b ? ", " : "", b, b % 8 + 1, b, b % 8 + 1, b + 1);
        fprintf(gp, "\n");
        residual_pane(gp, "time (s)", "recording - model (K)",
                      "for [b=0:*] 'joule.dat' i b u 1:($2-$3) w l lc b%8+1");
        fclose(gp);
    }
    gp = dblocks ? script(c, "diagnose.gp", "Diagnosis of the first recording: base and "
                                            "improved model, residual, located regions")
                 : NULL;
    if (gp) {
        top_pane(gp);
        fprintf(gp, "load 'diagnose_regions.gp'\nset ylabel "
                    "'temperature (degC)'\nset key top right\nplot 'diagnose.dat' i 0 u 1:2 w "
                    "p pt 7 ps 0.25 t 'recording', '' i 0 u 1:3 w l lw 1.5 t 'base', '' i 0 "
                    "u 1:4 w l dt 2 lw 1.5 t 'with the mechanism'\n");
        /* the located regions stay shaded under the residual */
        residual_pane(gp, "time (s)", "residual (K): base, improved dashed",
                      "'diagnose.dat' i 0 u 1:5 w l, '' i 0 u 1:($2-$4) w l dt 2");
        fclose(gp);
    }
}

/* The actuator's bent shapes at 12 and 24 psi per hinge set, on a canvas
 * of the shapes' own aspect (equal axes), the legend below.
 * Inputs:  c the report (bending.json)
 * Returns: nothing; bending.dat and bending.gp written, none without the
 *          actuator model's output. */
static void fig_bending(struct ctx *c)
{
    json_t *j = load(c, "bending.json");
    if (!j)
        return;
    size_t k;
    json_t *row;
    /* the canvas of the shapes' own aspect (equal axes: mm are mm), so an
     * equal aspect leaves no empty half-page */
    double x0 = HUGE_VAL, x1 = -HUGE_VAL, y0 = HUGE_VAL, y1 = -HUGE_VAL;
    json_array_foreach(json_object_get(j, "rows"), k, row)
    {
        size_t q;
        json_t *v;
        json_array_foreach(json_object_get(row, "shape_x_mm"), q, v)
        {
            x0 = fmin(x0, json_number_value(v));
            x1 = fmax(x1, json_number_value(v));
        }
        json_array_foreach(json_object_get(row, "shape_y_mm"), q, v)
        {
            y0 = fmin(y0, json_number_value(v));
            y1 = fmax(y1, json_number_value(v));
        }
    }
    double aspect = x1 > x0 && y1 >= y0 ? (y1 - y0) / (x1 - x0) : 0.5;
    int h = (int)fmin(700, fmax(300, 620 * aspect + 200));
    FILE *d = fopen_in(c->figdir, "bending.dat", "w");
    FILE *gp = script_sized(c, "bending.gp", "Actuator: bent shapes at 12 psi (thin) and 24 psi",
                            760, h);
    int b = 0;
    if (d && gp) {
        fprintf(gp, "set size ratio -1\nset xlabel 'x (mm)'\nset ylabel 'y (mm)'\n"
                    "set key below horizontal maxcols 4\nplot ");
        /* a colour per activated set (black: none heated); 24 psi bold,
         * 12 psi thin */
        const char *sets[8] = {0};
        int nsets = 0;
        json_array_foreach(json_object_get(j, "rows"), k, row)
        {
            double p = json_number_value(json_object_get(row, "pressure_psi"));
            if (p != 12 && p != 24)
                continue;
            const char *act = json_string_value(json_object_get(row, "active"));
            if (!act)
                continue;
            int si = 0;
            while (si < nsets && strcmp(sets[si], act) != 0)
                si++;
            if (si == nsets && nsets < 8)
                sets[nsets++] = act;
            int none = strcmp(act, "none") == 0;
            json_t *sx = json_object_get(row, "shape_x_mm"), *sy = json_object_get(row, "shape_y_mm");
            for (size_t q = 0; q < json_array_size(sx); q++)
                fprintf(d, "%g %g\n", json_number_value(json_array_get(sx, q)),
                        json_number_value(json_array_get(sy, q)));
            fprintf(d, "\n\n");
            static const char *colour[8] = {"1", "2", "3", "4", "6", "7", "8", "9"};
            fprintf(gp, "%s'bending.dat' i %d w l lw %s lc %s t '%g psi, %s%s'",
                    b ? ", " : "", b, p == 24 ? "2.5" : "1",
                    none ? "rgb 'black'" : colour[si], p, none ? "nothing heated" : "hinges ",
                    none ? "" : act);
            b++;
        }
        fprintf(gp, "\n");
    }
    if (d)
        fclose(d);
    if (gp)
        fclose(gp);
    json_decref(j);
}

/* The joints against the pressure with their 95 % bands (the
 * prediction's own figure, pipeline/predict_figure.c), from
 * OUT/bending.json as the batch wrote it with its intervals. */
static void fig_bending_joints(struct ctx *c)
{
    json_t *j = load(c, "bending.json");
    json_t *f = j ? mf_predict_figure(j, "bending") : NULL;
    json_decref(j);
    if (!f)
        return;
    /* drawn by gnuplot as every figure of the report (one look) */
    if (room(c) && mf_gnuplot_script(f, c->figdir, "bending_joints", 760, 520, &c->fail) == MF_OK) {
        struct fig *g = &c->figs[c->nfig++];
        snprintf(g->name, sizeof g->name, "bending_joints");
        snprintf(g->title, sizeof g->title, "Actuator: joint 1 against the pressure, with its "
                                            "95 %% band");
    }
    json_decref(f);
}

/* The lot in the archive's history (opts.db, mf_archive_place): a
 * control chart per quantity with this lot marked (mf_trend_figure),
 * drawn by gnuplot as every figure of the report. */
static void fig_history(struct ctx *c)
{
    const json_t *h = c->r->history;
    const char *id = json_string_value(json_object_get(h, "id"));
    size_t i;
    json_t *ch;
    json_array_foreach(json_object_get(h, "charts"), i, ch)
    {
        const char *q = json_string_value(json_object_get(ch, "quantity"));
        json_t *f = mf_trend_figure(ch, id);
        if (!f || !q || !room(c)) {
            json_decref(f);
            c->nomem |= !f;
            return;
        }
        struct fig *g = &c->figs[c->nfig];
        snprintf(g->name, sizeof g->name, "history_%.50s", q);
        int rc = mf_gnuplot_script(f, c->figdir, g->name, 760, 520, &c->fail);
        json_decref(f);
        if (rc != MF_OK)
            return;
        const json_t *at = json_object_get(ch, "at");
        if (json_is_number(at))
            snprintf(g->title, sizeof g->title, "Lot history: %.60s at %g, this lot among "
                                                "%lld", q, json_number_value(at),
                     (long long)json_integer_value(json_object_get(ch, "charted")) - 1);
        else
            snprintf(g->title, sizeof g->title, "Lot history: %.60s, this lot among %lld", q,
                     (long long)json_integer_value(json_object_get(ch, "charted")) - 1);
        c->nfig++;
    }
}

/* Text as HTML: the markup characters and both quotes (an attribute's
 * value too); NULL writes nothing. */
static void embed_file(FILE *o, const char *dir, const char *name, int escape)
{
    FILE *f = fopen_in(dir, name, "r");
    if (!f)
        return;
    char buf[8192];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf - 1, f)) > 0) {
        buf[n] = '\0';
        if (escape)
            mf_report_xml_text(o, buf);
        else
            fwrite(buf, 1, n, o);
    }
    fclose(f);
}

/* A figure's title marked with its anchor: open NAME'>TITLE close (the
 * contents' link and the section's heading alike). */
static void fig_link(FILE *o, const struct fig *f, const char *open, const char *close)
{
    fputs(open, o);
    mf_report_xml_text(o, f->name);
    fputs("'>", o);
    mf_report_xml_text(o, f->title);
    fputs(close, o);
}

int mf_batch_html(const char *out, const mf_batch_result *r, size_t nfiles, int png,
                  mf_error *err)
{
    struct ctx c = {.out = out, .r = r};
    snprintf(c.figdir, sizeof c.figdir, "%s/figures", out);
    mkdir(c.figdir, 0755);
    fig_dsc(&c);
    fig_tma(&c);
    fig_resistivity(&c);
    fig_tensile(&c);
    fig_modulus(&c);
    fig_ogden(&c);
    fig_joule(&c);
    fig_bending(&c);
    fig_bending_joints(&c);
    if (r->history)
        fig_history(&c);
    if (c.fail.code) {
        free(c.figs);
        if (err)
            *err = c.fail;
        return MF_EIO;
    }
    for (int k = 0; k < c.nfig; k++) {
        /* the PNG from the same script, which switches to PNG when png is
         * defined (a replot would redraw only a multiplot's last pane) */
        if (mf_gnuplot_draw(c.figdir, c.figs[k].name, "svg", err) != MF_OK ||
            (png && mf_gnuplot_draw(c.figdir, c.figs[k].name, "png", err) != MF_OK)) {
            free(c.figs);
            return MF_EIO;
        }
    }
    /* the page, atomically */
    char final[4400];
    snprintf(final, sizeof final, "%s/report.html", out);
    mf_atomic a;
    if (c.nomem) {
        free(c.figs);
        return mf_fail(err, MF_ENOMEM, "%s: out of memory", final);
    }
    int orc = mf_atomic_open(&a, final, err);
    if (orc != MF_OK) {
        free(c.figs);
        return orc;
    }
    FILE *o = a.fp;
    const mf_params *P = r->params;
    /* whether the tests agree with each other (matfit/consistency.h): known
     * before the contents are listed */
    size_t nbad = 0;
    json_t *cons = P ? mf_consistency_json(P, &nbad) : NULL;
    fprintf(o, "<!DOCTYPE html>\n<html><head><meta charset='utf-8'><title>matfit batch "
               "report</title>\n<style>body{font-family:sans-serif;max-width:1000px;margin:"
               "auto;padding:1em}table{border-collapse:collapse}td,th{border:1px solid "
               "#ccc;padding:3px 8px;text-align:left;vertical-align:top}table.par td{border:"
               "none;padding:0 8px 0 0}pre{background:#f6f6f6;padding:8px;white-space:"
               "pre-wrap;overflow-wrap:anywhere;font-size:12px}code{overflow-wrap:anywhere}"
               "figure{margin:0}figure svg{max-width:100%%;height:auto}"
               ".warn{background:#fff3cd;padding:8px}nav li{margin:2px 0}"
               "</style></head><body>\n<h1>matfit batch report</h1>\n");
    /* the contents */
    fprintf(o, "<nav><ul><li><a href='#batch'>Batch</a></li><li><a href='#warnings'>"
               "Warnings</a></li><li><a href='#parameters'>Parameters</a></li>");
    if (cons && json_array_size(cons))
        fprintf(o, "<li><a href='#consistency'>Consistency</a></li>");
    for (int k = 0; k < c.nfig; k++)
        fig_link(o, &c.figs[k], "<li><a href='#fig-", "</a></li>");
    fprintf(o, "</ul></nav>\n");
    /* everything written into the page is escaped: a folder's name (the
     * batch's by default) or --material with markup must not inject */
    fprintf(o, "<h2 id='batch'>Batch</h2><p>Material <b>");
    mf_report_xml_text(o, P ? mf_params_material(P) : "?");
    fprintf(o, "</b>, batch <b>");
    mf_report_xml_text(o, P ? mf_params_batch(P) : "?");
    fprintf(o, "</b>; %zu raw files.</p>\n", nfiles);
    mf_html_inputs(o, P);
    /* warnings first: every fit's and diagnosis's, as data */
    fprintf(o, "<h2 id='warnings'>Warnings</h2><div class='warn'><ul>\n");
    mf_warnings w = {0};
    mf_batch_warnings(r, &w);
    int nw = 0;
    for (size_t k = 0; k < w.n; k++, nw++) {
        fprintf(o, "<li>%s%s", w.w[k].severity == MF_SEV_NOTE ? "note" : "warning",
                w.w[k].quantity[0] ? ", " : "");
        mf_report_xml_text(o, w.w[k].quantity);
        fprintf(o, ": ");
        mf_report_xml_text(o, w.w[k].message);
        fprintf(o, "</li>\n");
    }
    if (w.nomem) {
        fprintf(o, "<li>warning: a warning was lost (out of memory)</li>\n");
        nw++;
    }
    mf_warnings_free(&w);
    if (!nw)
        fprintf(o, "<li>none</li>\n");
    fprintf(o, "</ul></div>\n<h2 id='parameters'>Parameters</h2>\n");
    mf_html_params(o, P);
    if (cons && json_array_size(cons)) {
        fprintf(o, "<h2 id='consistency'>Consistency</h2><p>One property by two tests: agree when the "
                   "difference is within twice the combined standard uncertainty plus the "
                   "allowance for what the methods measure differently (%zu disagree).</p>"
                   "<table><tr><th>property</th><th>a</th><th>b</th><th>a</th><th>b</th>"
                   "<th>difference</th><th>u_c</th><th>allowance</th><th>verdict</th></tr>\n",
                nbad);
        size_t k;
        json_t *pr;
        json_array_foreach(cons, k, pr)
        {
            fprintf(o, "<tr><td>");
            mf_report_xml_text(o, json_string_value(json_object_get(pr, "property")));
            fprintf(o, "</td><td>");
            mf_report_xml_text(o, json_string_value(json_object_get(pr, "a")));
            fprintf(o, "</td><td>");
            mf_report_xml_text(o, json_string_value(json_object_get(pr, "b")));
            fprintf(o, "</td><td>%.6g</td><td>%.6g</td><td>%.4g ",
                    json_number_value(json_object_get(pr, "value_a")),
                    json_number_value(json_object_get(pr, "value_b")),
                    json_number_value(json_object_get(pr, "difference")));
            mf_report_xml_text(o, json_string_value(json_object_get(pr, "unit")));
            fprintf(o, "</td><td>%.3g</td><td>%.3g</td><td>%s</td></tr>\n",
                    json_number_value(json_object_get(pr, "u_combined")),
                    json_number_value(json_object_get(pr, "allowance")),
                    json_is_true(json_object_get(pr, "agree")) ? "agree" : "<b>disagree</b>");
        }
        fprintf(o, "</table>\n");
    }
    json_decref(cons);
    for (int k = 0; k < c.nfig; k++) {
        fig_link(o, &c.figs[k], "<h2 id='fig-", "</h2>\n<figure>");
        char svg[96];
        snprintf(svg, sizeof svg, "%s.svg", c.figs[k].name);
        embed_file(o, c.figdir, svg, 0);
        fprintf(o, "</figure>\n");
        char txt[96];
        /* the tensile curves precede the modulus figure, whose report follows it */
        const char *rep = strcmp(c.figs[k].name, "bending") == 0 ||
                                  strcmp(c.figs[k].name, "bending_joints") == 0 ||
                                  strcmp(c.figs[k].name, "tensile") == 0 ||
                                  strncmp(c.figs[k].name, "history_", 8) == 0
                              ? NULL
                              : c.figs[k].name;
        if (rep) {
            snprintf(txt, sizeof txt, "%s.txt", rep);
            fprintf(o, "<pre>");
            embed_file(o, out, txt, 1);
            fprintf(o, "</pre>\n");
        }
        /* a fit that warned of a lack of fit: its diagnosis beside it */
        static const struct {
            const char *fig, *file;
            const mf_fitkind *kind;
        } lof[] = {{"resistivity", "resistance_diagnose.txt", &mf_fitkind_resistivity},
                   {"tma", "tma_diagnose.txt", &mf_fitkind_tma},
                   {"dsc", "dsc_diagnose.txt", &mf_fitkind_dsc},
                   {"ogden", "uniaxial_diagnose.txt", &mf_fitkind_ogden},
                   {"tensile", "tensile_diagnose.txt", &mf_fitkind_modulus}};
        for (size_t l = 0; l < sizeof lof / sizeof lof[0]; l++) {
            int have = 0;
            for (size_t q = 0; q < r->nlof_diag; q++)
                have |= r->lof_diag[q].kind == lof[l].kind;
            if (have && strcmp(c.figs[k].name, lof[l].fig) == 0) {
                fprintf(o, "<h3>Diagnosis of the fit's lack of fit</h3>\n<pre>");
                embed_file(o, out, lof[l].file, 1);
                fprintf(o, "</pre>\n");
            }
        }
    }
    fprintf(o, "<p>Figures: SVG drawn by gnuplot from the data and scripts in "
               "figures/, every one of them (the fits', the actuator's, the lot history's); "
               "<code>gnuplot -e png=1 "
               "figures/X.gp</code>, from any folder, writes X.png beside its script at a "
               "resolution for slides.</p></body></html>\n");
    free(c.figs);
    return mf_atomic_commit(&a, err);
}
