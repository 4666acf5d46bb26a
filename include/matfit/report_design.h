/* matfit — the design's report (reports/design_report.c): mf_design_run's
 * document (matfit/design.h) as the text `matfit design` prints. */
#ifndef MATFIT_REPORT_DESIGN_H
#define MATFIT_REPORT_DESIGN_H

#include <jansson.h>
#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The design, each target with its 95 % interval and whether it is met,
 * the limits, what is active, the sensitivities, the verdict. */
void mf_report_design(FILE *out, const json_t *doc);
/* The same as text, malloc'd, the caller's (mf_free); NULL when out of
 * memory. */
char *mf_report_design_text(const json_t *doc);

#ifdef __cplusplus
}
#endif

#endif
