/* matfit — reports: the text report of a least-squares fit in the style
 * users know from lmfit, and its JSON form.  Reports only format results;
 * they never compute a fit. */
#ifndef MATFIT_REPORT_H
#define MATFIT_REPORT_H

#include <jansson.h>
#include <stdio.h>
#include "matfit/json.h" /* mf_json_num */
#include "matfit/lsq.h"
#include "matfit/warning.h"

#ifdef __cplusplus
extern "C" {
#endif

/* [[Fit Statistics]], [[Variables]] (value +/- stderr (rel%) unit),
 * [[Correlations]] above min_corr, and warnings. */
void mf_report_lsq(FILE *out, const mf_lsq_result *res, double min_corr);

/* {"method", "converged", "reason", "nfev", "ndata", "nvarys", "chisqr",
 *  "redchi", "aic", "aicc", "bic", "rsquared", "parameters": {name: {value,
 *  stderr, unit, fixed, at_bound}}, "correlations": {...}} */
json_t *mf_report_lsq_json(const mf_lsq_result *res);


/* The CI gate's document (mf_check_json, matfit/check.h) as the table
 * `matfit check` prints: quantity, at, reference, new, difference, limit
 * and result, the new file's warnings, and the verdict line. */
void mf_report_check(FILE *out, const json_t *doc);
/* s to out with XML's (and HTML's) five special characters escaped and a
 * control character XML cannot hold written as '?' (NULL: nothing). */
void mf_report_xml_text(FILE *out, const char *s);
/* The same document as JUnit XML for CI systems that read it: a test case
 * per quantity (a function's per point), a failure with the values and
 * the limit for each out of tolerance or missing, the warnings in
 * system-out (a failing case of their own under --fail-on-warning). */
void mf_report_check_junit(FILE *out, const json_t *doc);

/* The StRD self-check's verdict (mf_strd_check, matfit/selfcheck.h), one
 * line per problem and start. */
void mf_report_strd(FILE *out, const json_t *doc);
/* The same as text, malloc'd, the caller's (mf_free); NULL when out of
 * memory. */
char *mf_report_strd_text(const json_t *doc);

/* A fit's warnings, one per line ("WARNING: ..." or "Note: ..."). */
void mf_report_warnings(FILE *out, const mf_warnings *w);
/* The same as a JSON array of {severity, quantity, message} (a new
 * reference). */
json_t *mf_report_warnings_json(const mf_warnings *w);

/* Writes a figure document (pipeline/figure.c's shape: title, x and y
 * labels, series of lines, points (radius "size"), bands and error bars {x,
 * y, y2}, a residual pane)
 * to o as a self-contained SVG (reports/svg.c); nothing is allocated. */
void mf_svg_figure(FILE *o, const json_t *fig);
/* Series i's colour in a figure document's series (all): its own
 * "colour", else the palette's, a band the colour of the line before it
 * (every renderer colours a figure alike); a static string. */
const char *mf_figure_colour(const json_t *all, size_t i);
/* The same from the figure's JSON text, as text (mf_free); NULL for text
 * that is not JSON or when out of memory. */
char *mf_svg_figure_text(const char *fig_json);

#ifdef __cplusplus
}
#endif

#endif
