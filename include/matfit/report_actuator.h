/* matfit — the actuator model's predictions as JSON documents and text
 * (the documents `matfit predict --json` prints and the batch writes). */
#ifndef MATFIT_REPORT_ACTUATOR_H
#define MATFIT_REPORT_ACTUATOR_H

#include <jansson.h>
#include <stdio.h>

#include "matfit/actuator.h"
#include "matfit/error.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The heating run's document: drive, steady state, times, the series. */
json_t *mf_report_heating_json(const mf_heating_result *r, const mf_materials *m,
                               const mf_hinge_geom *g, const mf_heating_options *ho);
/* One bending row: pressure, active set, joints, tip, shape. */
json_t *mf_report_bending_row_json(const mf_bending_row *row, unsigned active);
/* The bending document around its rows (taken). */
json_t *mf_report_bending_json(double hinge_T_C, int nonlinear, json_t *rows);
/* The lock document. */
json_t *mf_report_lock_json(const mf_lock_result *r, double pressure_Pa, unsigned active,
                            double tolerance_deg);
/* The comparison with a bending recording: text (to fp) and JSON. */
void mf_report_comparison(FILE *fp, const mf_bending_comparison *c, const char *file);
json_t *mf_report_comparison_json(const mf_bending_comparison *c, const char *file);
/* The same text from the comparison's document (a prediction's
 * "comparison", mf_report_comparison_json's), and where its rows carry
 * predicted_deg_ci95 a line of their half-widths' median and largest;
 * nothing for NULL. */
void mf_report_comparison_doc(FILE *fp, const json_t *cmp);
/* A prediction's text (csv: its history or rows as CSV, for heating,
 * bending and transient) from its document alone (mf_predict_json's, with
 * its "setting"); what is "heating", "bending", "lock" or "transient".
 * MF_OK; MF_EINVAL for a document without a setting or an unknown what;
 * MF_EIO when fp failed.  Writes to fp only. */
int mf_report_predict(FILE *fp, const json_t *doc, const char *what, int csv);
/* The same from the document's JSON text (a binding's), malloc'd, the
 * caller's (mf_free); NULL for text that is not such a document, an
 * unknown what, or out of memory. */
char *mf_report_predict_text(const char *doc_json, const char *what, int csv);

#ifdef __cplusplus
}
#endif

#endif
