/* matfit — every figure drawn by one renderer, gnuplot (pipeline/gnuplot.c):
 * the report's figures of each fit and the library's own figure documents
 * (a prediction's, the actuator's joints, a quantity's control chart
 * across lots) alike, with one terminal, font, frame and legend, as SVG
 * and at twice the size as PNG for slides.  A figure's data and script
 * are kept beside it, runnable from any folder (`gnuplot -e png=1
 * X.gp`).  gnuplot runs from an argument vector, never a shell. */
#ifndef MATFIT_GNUPLOT_H
#define MATFIT_GNUPLOT_H

#include <jansson.h>
#include <stdio.h>

#include "matfit/error.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The look every figure shares: the script's opening (terminal SVG w x h
 * or PNG at twice that, font, title, grid, the key outside the data), for
 * a script of the figure base in its own folder. */
void mf_gnuplot_preamble(FILE *gp, const char *base, const char *title, int w, int h);

/* A figure document (matfit/report.h's shape: title, x and y labels, a log
 * y axis, series of lines, points, bands and error bars with their names
 * and colours, regions shaded, a residual pane) as dir/base.gp and
 * dir/base.dat.  95 % bands share one legend entry; a band too thin to
 * see is said in a note on the figure, not in the legend.  MF_EIO naming
 * the file that could not be written. */
int mf_gnuplot_script(const json_t *fig, const char *dir, const char *base, int w, int h,
                      mf_error *err);

/* Runs dir/base.gp, writing dir/base.EXT (ext "svg" or "png") through a
 * temporary name renamed when gnuplot succeeded; its errors appended to
 * dir/gnuplot.log.  MF_EIO saying what failed (gnuplot missing: how to
 * get it). */
int mf_gnuplot_draw(const char *dir, const char *base, const char *ext, mf_error *err);

/* A figure document drawn as the SVG file at path (atomically; its script
 * and data in a scratch folder beside it, removed after).  MF_EIO as
 * above. */
int mf_gnuplot_figure(const json_t *fig, const char *path, mf_error *err);
/* The same from the figure's JSON text, as SVG text (mf_free), drawn in a
 * scratch folder of $TMPDIR (else /tmp): a notebook's figure is then the
 * report's and --figure's.  NULL with err (not JSON; gnuplot missing or
 * failing). */
char *mf_gnuplot_figure_text(const char *fig_json, mf_error *err);

#ifdef __cplusplus
}
#endif

#endif
