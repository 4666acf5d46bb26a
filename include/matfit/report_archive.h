/* matfit — the lot archive's and the control charts' reports
 * (reports/archive_report.c): the documents of matfit/archive.h as the
 * tables, CSV and SVG figures `matfit archive`, `trend` and `check
 * --against-history` print.  They format; the library decided. */
#ifndef MATFIT_REPORT_ARCHIVE_H
#define MATFIT_REPORT_ARCHIVE_H

#include <jansson.h>
#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

/* mf_archive_list's lots, one line each. */
void mf_report_archive_list(FILE *out, const json_t *lots);
/* mf_archive_show's lot: its record, inputs, quantities and warnings. */
void mf_report_archive_show(FILE *out, const json_t *lot);
/* mf_archive_export's table as CSV (RFC 4180: a header line, fields with
 * a comma, quote or line break quoted, numbers at 17 digits, NULL empty). */
void mf_report_archive_csv(FILE *out, const json_t *table);
/* mf_archive_trend's chart as a table: each lot's value, interval, z,
 * limits and the rules that fired; the centre, the scatter, the located
 * change and the false-alarm rate. */
void mf_report_trend(FILE *out, const json_t *trend);
/* The same as text, malloc'd, the caller's (mf_free); NULL when out of
 * memory. */
char *mf_report_trend_text(const json_t *trend);
/* The chart as a figure document for mf_svg_figure (matfit/report.h): the
 * lots in test order with their 95 % intervals, the centre line and each
 * lot's 3-sigma limits, the lots where a rule fired marked, a located step
 * or trend shaded; mark_id (may be NULL) a lot drawn larger (the batch
 * report's "this lot").  A new reference; NULL when out of memory. */
json_t *mf_trend_figure(const json_t *trend, const char *mark_id);
/* mf_archive_check's document: a line per quantity and point, the
 * unjudged ones with their reason, the verdict. */
void mf_report_history_check(FILE *out, const json_t *doc);
/* The same as text, malloc'd, the caller's (mf_free); NULL when out of
 * memory. */
char *mf_report_history_check_text(const json_t *doc);

#ifdef __cplusplus
}
#endif

#endif
