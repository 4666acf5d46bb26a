/* Every figure by one renderer (include/matfit/gnuplot.h): the shared
 * look of a script, a figure document translated into a script and its
 * data, and gnuplot run on it. */
#define _XOPEN_SOURCE 700
#define _GNU_SOURCE /* posix_spawn_file_actions_addchdir_np */
#include "matfit/gnuplot.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <spawn.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "matfit/atomic.h"
#include "matfit/report.h"
#include "matfit/slurp.h"

/* A band narrower than this share of the y axis's span is under 2 px of
 * a 520 px figure: not drawn as if seen. */
#define THIN_BAND 0.004

void mf_gnuplot_preamble(FILE *gp, const char *base, const char *title, int w, int h)
{
    fprintf(gp, "# %s (matfit): edit and rerun 'gnuplot %s.gp' to restyle,\n"
                "# or 'gnuplot -e png=1 %s.gp' for a PNG (twice the SVG's size, for slides);\n"
                "# from any folder: the data are read, and the figure written, beside\n"
                "# this script\n"
                "_dir = ''\ndo for [_i = 1:strlen(ARG0)] { if (ARG0[_i:_i] eq '/') { _dir = "
                "ARG0[1:_i] } }\nif (strlen(_dir) > 0) { cd _dir }\n"
                "if (exists('png')) {\n  set terminal pngcairo size %d,%d font 'sans,22' "
                "linewidth 2\n"
                "  set output (exists('outfile') ? outfile : '%s.png')\n"
                "} else {\n  set terminal svg size %d,%d dynamic font 'sans,11'\n"
                "  set output (exists('outfile') ? outfile : '%s.svg')\n}\n"
                "set title \"%s\" noenhanced\nset grid\n"
                "set key top left noenhanced\n",
            title, base, base, 2 * w, 2 * h, base, w, h, base, title);
}

/* s as a gnuplot single-quoted string's contents (a quote doubled). */
static void quoted(FILE *gp, const char *s)
{
    fputc('\'', gp);
    for (; s && *s; s++) {
        if (*s == '\'')
            fputc('\'', gp);
        if ((unsigned char)*s >= ' ')
            fputc(*s, gp);
    }
    fputc('\'', gp);
}

static const char *kind_of(const json_t *s)
{
    const char *k = json_string_value(json_object_get(s, "kind"));
    return k ? k : "line";
}

/* One series' rows as a data block: x y [y2], NaN where a value is not a
 * number; the block index is the series' place in the file. */
static void block(FILE *d, const json_t *s)
{
    const json_t *x = json_object_get(s, "x"), *y = json_object_get(s, "y"),
                 *y2 = json_object_get(s, "y2");
    size_t n = json_array_size(x) < json_array_size(y) ? json_array_size(x)
                                                      : json_array_size(y);
    for (size_t i = 0; i < n; i++) {
        const json_t *a = json_array_get(x, i), *b = json_array_get(y, i);
        fprintf(d, "%.10g %.10g", json_is_number(a) ? json_number_value(a) : NAN,
                json_is_number(b) ? json_number_value(b) : NAN);
        if (y2) {
            const json_t *c = json_array_get(y2, i);
            fprintf(d, " %.10g", json_is_number(c) ? json_number_value(c) : NAN);
        }
        fputc('\n', d);
    }
    if (!n) /* an empty series still takes its index */
        fputs("NaN NaN NaN\n", d);
    fputs("\n\n", d);
}

/* The span of every series' y (and y2) in all, for what "thin" means. */
static double y_span(const json_t *all)
{
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    size_t i;
    json_t *s;
    json_array_foreach(all, i, s)
    {
        static const char *const keys[] = {"y", "y2"};
        for (int k = 0; k < 2; k++) {
            size_t j;
            json_t *v;
            json_array_foreach(json_object_get(s, keys[k]), j, v)
                if (json_is_number(v) && isfinite(json_number_value(v))) {
                    lo = fmin(lo, json_number_value(v));
                    hi = fmax(hi, json_number_value(v));
                }
        }
    }
    return hi > lo ? hi - lo : 0;
}

/* The widest a band is, in y's units. */
static double band_width(const json_t *s)
{
    const json_t *a = json_object_get(s, "y"), *b = json_object_get(s, "y2");
    double w = 0;
    for (size_t i = 0; i < json_array_size(a) && i < json_array_size(b); i++) {
        double p = json_number_value(json_array_get(a, i)),
               q = json_number_value(json_array_get(b, i));
        if (isfinite(p) && isfinite(q))
            w = fmax(w, fabs(q - p));
    }
    return w;
}

/* Whether series s is a 95 % band too thin to see among all's span. */
static int thin_band(const json_t *s, double span)
{
    const char *name = json_string_value(json_object_get(s, "name"));
    return strcmp(kind_of(s), "band") == 0 && name && strstr(name, "95 % band") && span > 0 &&
           band_width(s) < THIN_BAND * span;
}

/* How many of all's 95 % bands are too thin to see. */
static size_t thin_bands(const json_t *all)
{
    double span = y_span(all);
    size_t i, n = 0;
    json_t *s;
    json_array_foreach(all, i, s) n += thin_band(s, span);
    return n;
}

/* Inputs:  gp the script; base the data file's stem; all the pane's
 *          series, their blocks from index first on.
 * Returns: nothing; one plot command for the pane (a band one legend
 *          entry for all the 95 % bands, an unnamed series none). */
static void plot(FILE *gp, const char *base, const json_t *all, size_t first)
{
    double span = y_span(all);
    int band_said = 0, any = 0;
    size_t i;
    json_t *s;
    fputs("plot ", gp);
    json_array_foreach(all, i, s)
    {
        const char *k = kind_of(s), *name = json_string_value(json_object_get(s, "name"));
        const char *c = mf_figure_colour(all, i);
        int band95 = strcmp(k, "band") == 0 && name && strstr(name, "95 % band");
        if (thin_band(s, span))
            continue; /* said in the figure's note, not drawn as if seen */
        fprintf(gp, "%s'%s.dat' i %zu ", any ? ", \\\n     " : "", base, first + i);
        any = 1;
        if (strcmp(k, "band") == 0)
            fprintf(gp, "u 1:2:3 w filledcurves fc rgb '%s' fs transparent solid 0.2 noborder ",
                    c);
        else if (strcmp(k, "errorbars") == 0)
            fprintf(gp, "u 1:(($2+$3)/2):2:3 w yerrorbars pt 7 ps 0 lc rgb '%s' ", c);
        else if (strcmp(k, "points") == 0)
            fprintf(gp, "u 1:2 w points pt 7 ps %.2f lc rgb '%s' ",
                    json_is_number(json_object_get(s, "size"))
                        ? json_number_value(json_object_get(s, "size")) / 3.0
                        : 0.5,
                    c);
        else
            fprintf(gp, "u 1:2 w lines lw 1.6 lc rgb '%s' ", c);
        if (band95) {
            if (band_said++)
                fputs("notitle", gp);
            else
                fputs("t 'shaded: 95 % bands'", gp);
        } else if (name && *name) {
            fputs("t ", gp);
            quoted(gp, name);
        } else {
            fputs("notitle", gp);
        }
    }
    if (!any) /* nothing to draw: an empty frame, not a script error */
        fputs("NaN notitle", gp);
    fputc('\n', gp);
}

/* Inputs:  fig the figure document; dir, base where its files go; w, h
 *          the SVG's size.
 * Returns: MF_OK, or MF_EIO naming the file that could not be written. */
int mf_gnuplot_script(const json_t *fig, const char *dir, const char *base, int w, int h,
                      mf_error *err)
{
    char gpath[4400], dpath[4400];
    snprintf(gpath, sizeof gpath, "%s/%s.gp", dir, base);
    snprintf(dpath, sizeof dpath, "%s/%s.dat", dir, base);
    FILE *d = fopen(dpath, "w");
    FILE *gp = d ? fopen(gpath, "w") : NULL;
    if (!d || !gp) {
        int e = errno;
        if (d)
            fclose(d);
        return mf_fail(err, MF_EIO, "%s: cannot write: %s", d ? gpath : dpath, strerror(e));
    }
    const json_t *all = json_object_get(fig, "series");
    const json_t *res = json_object_get(fig, "residual");
    const json_t *rs = json_object_get(res, "series");
    size_t i, nmain = json_array_size(all);
    json_t *s;
    json_array_foreach(all, i, s) block(d, s);
    json_array_foreach(rs, i, s) block(d, s);
    /* the title as a double-quoted string's contents: its quotes dropped */
    char title[400];
    snprintf(title, sizeof title, "%s", json_string_value(json_object_get(fig, "title"))
                                            ? json_string_value(json_object_get(fig, "title"))
                                            : "");
    for (char *p = title; *p; p++)
        if (*p == '"' || *p == '\\' || (unsigned char)*p < ' ')
            *p = '\'';
    mf_gnuplot_preamble(gp, base, title, w, h);
    /* the legend beside the data, never over it */
    fputs("set key outside right top Left reverse\n", gp);
    fputs("set xlabel ", gp);
    quoted(gp, json_string_value(json_object_get(json_object_get(fig, "x"), "label")));
    fputs(" noenhanced\nset ylabel ", gp);
    quoted(gp, json_string_value(json_object_get(json_object_get(fig, "y"), "label")));
    fputs(" noenhanced\n", gp);
    if (json_is_true(json_object_get(json_object_get(fig, "y"), "log")))
        fputs("set logscale y\n", gp);
    json_array_foreach(json_object_get(fig, "regions"), i, s)
        fprintf(gp, "set object %zu rect from first %.10g, graph 0 to first %.10g, graph 1 "
                    "fc rgb 'orange' fs transparent solid 0.2 noborder behind\n",
                i + 1, json_number_value(json_array_get(s, 0)),
                json_number_value(json_array_get(s, 1)));
    int has_res = json_array_size(rs) > 0;
    if (has_res) /* data above, residuals below on one x axis */
        fputs("set multiplot layout 2,1\nset lmargin 12\nset rmargin 28\n"
              "set autoscale xfix\n", gp);
    /* the bands too thin to see said on the figure, not drawn as if seen */
    size_t thin = thin_bands(all) + thin_bands(rs);
    if (thin)
        fprintf(gp, "set label 99 '%zu 95 %% band%s thinner than the line%s: not drawn' at "
                    "screen 0.99, screen 0.015 right font ',9' tc rgb '#555555' noenhanced\n",
                thin, thin == 1 ? "" : "s", thin == 1 ? "" : "s");
    plot(gp, base, all, 0);
    if (has_res) {
        fputs("unset label 99\nunset object\nunset logscale y\nset title ''\nset xlabel ''\n"
              "set ylabel ", gp);
        quoted(gp, json_string_value(json_object_get(res, "label")));
        fputs(" noenhanced\nset arrow from graph 0, first 0 to graph 1, first 0 nohead "
              "lc 'gray'\n", gp);
        plot(gp, base, rs, nmain);
        fputs("unset multiplot\n", gp);
    }
    int bad = ferror(d) || ferror(gp);
    bad |= fclose(d) != 0;
    bad |= fclose(gp) != 0;
    if (bad)
        return mf_fail(err, MF_EIO, "%s: cannot write", gpath);
    return MF_OK;
}

/* Draws figure name (its script name.gp in dir) as ext ("svg" or "png")
 * by gnuplot, run with an argument vector, never through a shell (a folder
 * named "it's here" is a folder), its errors appended to dir/gnuplot.log;
 * the figure is written to a temporary name and renamed when gnuplot
 * succeeded, so a killed run leaves no truncated figure.  MF_OK, or
 * MF_EIO with err saying what failed (gnuplot missing: how to get it). */
int mf_gnuplot_draw(const char *dir, const char *name, const char *ext, mf_error *err)
{
    char gp[128], tmp[160], set_out[200], fin[4500], tpath[4500];
    snprintf(gp, sizeof gp, "%s.gp", name);
    snprintf(tmp, sizeof tmp, "%s.%s.tmp.%ld.gnuplot", name, ext, (long)getpid());
    snprintf(set_out, sizeof set_out, "%soutfile='%s'", strcmp(ext, "png") == 0 ? "png=1; " : "",
             tmp);
    snprintf(fin, sizeof fin, "%s/%s.%s", dir, name, ext);
    snprintf(tpath, sizeof tpath, "%s/%s", dir, tmp);
    mf_atomic_sweep(fin); /* what a killed run's gnuplot left */
    char *argv[] = {"gnuplot", "-e", set_out, gp, NULL};
    posix_spawn_file_actions_t fa;
    if (posix_spawn_file_actions_init(&fa) != 0)
        return mf_fail(err, MF_ENOMEM, "%s: out of memory", fin);
    char log[4500];
    snprintf(log, sizeof log, "%s/gnuplot.log", dir);
    /* the actions run in order: the log (a path from here, perhaps
     * relative) opened before the child changes into the folder */
    int rc = posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0) ||
             posix_spawn_file_actions_addopen(&fa, 2, log, O_WRONLY | O_CREAT | O_APPEND, 0644) ||
             posix_spawn_file_actions_addchdir_np(&fa, dir);
    pid_t pid;
    extern char **environ;
    int e = rc ? rc : posix_spawnp(&pid, "gnuplot", &fa, NULL, argv, environ);
    posix_spawn_file_actions_destroy(&fa);
    if (e == ENOENT && access(dir, X_OK) != 0)
        return mf_fail(err, MF_EIO, "%s: cannot run gnuplot in it: %s", dir, strerror(errno));
    if (e == ENOENT)
        return mf_fail(err, MF_EIO, "gnuplot is needed for the figures (make deps installs "
                       "gnuplot-nox); matfit batch --no-report skips them");
    if (e)
        return mf_fail(err, MF_EIO, "%s: cannot run gnuplot: %s", fin, strerror(e));
    int st = 0;
    while (waitpid(pid, &st, 0) < 0 && errno == EINTR)
        ;
    if (!WIFEXITED(st) || WEXITSTATUS(st) != 0) {
        unlink(tpath);
        return mf_fail(err, MF_EIO, "gnuplot failed on %s/%s (see %s)", dir, gp, log);
    }
    if (rename(tpath, fin) != 0) {
        int re = errno;
        unlink(tpath);
        return mf_fail(err, MF_EIO, "%s: cannot write: %s", fin, strerror(re));
    }
    return MF_OK;
}


/* fig drawn as figure.svg in the scratch folder dir (mkdtemp's template,
 * made here) for the figure `what` names; the caller takes the figure
 * from it, then scratch_free.  MF_EIO as mf_gnuplot_draw, or naming what
 * when the folder cannot be made. */
static int scratch_draw(const json_t *fig, char *dir, const char *what, mf_error *err)
{
    if (!mkdtemp(dir))
        return mf_fail(err, MF_EIO, "%s: cannot make a scratch folder for the figure: %s", what,
                       strerror(errno));
    int rc = mf_gnuplot_script(fig, dir, "figure", 760, 520, err);
    return rc == MF_OK ? mf_gnuplot_draw(dir, "figure", "svg", err) : rc;
}

/* Removes what scratch_draw left in dir, and dir (nothing when it was
 * never made). */
static void scratch_free(const char *dir)
{
    static const char *const leave[] = {"figure.svg", "figure.gp", "figure.dat", "gnuplot.log"};
    char f[4500];
    for (size_t k = 0; k < sizeof leave / sizeof *leave; k++) {
        snprintf(f, sizeof f, "%s/%s", dir, leave[k]);
        unlink(f);
    }
    rmdir(dir);
}

int mf_gnuplot_figure(const json_t *fig, const char *path, mf_error *err)
{
    /* beside path, so that the figure is renamed into place */
    char dir[4096], scratch[4400], f[4500];
    const char *base = mf_path_dir(path, dir, sizeof dir);
    snprintf(scratch, sizeof scratch, "%s/.%s.gnuplot.XXXXXX", dir, base);
    int rc = scratch_draw(fig, scratch, path, err);
    snprintf(f, sizeof f, "%s/figure.svg", scratch);
    if (rc == MF_OK && rename(f, path) != 0)
        rc = mf_fail(err, MF_EIO, "%s: cannot write: %s", path, strerror(errno));
    scratch_free(scratch);
    return rc;
}

char *mf_gnuplot_figure_text(const char *fig_json, mf_error *err)
{
    json_t *fig = fig_json ? json_loads(fig_json, 0, NULL) : NULL;
    if (!fig) {
        mf_fail(err, MF_EINVAL, "a figure document: expected JSON");
        return NULL;
    }
    const char *tmp = getenv("TMPDIR");
    char dir[4096], path[4200];
    snprintf(dir, sizeof dir, "%s/matfit-figure.XXXXXX", tmp && *tmp ? tmp : "/tmp");
    char *text = NULL;
    size_t len = 0;
    if (scratch_draw(fig, dir, tmp && *tmp ? tmp : "/tmp", err) == MF_OK) {
        snprintf(path, sizeof path, "%s/figure.svg", dir);
        if (mf_slurp_path(path, SIZE_MAX, &text, &len, err) != MF_OK)
            text = NULL;
    }
    scratch_free(dir);
    json_decref(fig);
    return text;
}
