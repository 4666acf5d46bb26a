/* What the pipeline's kind files share (not public). */
#ifndef MATFIT_PIPELINE_KIND_H
#define MATFIT_PIPELINE_KIND_H

#include "matfit/fitkind.h"

/* Appends w's warnings to out, each message prefixed with ds's path. */
void mf_fitset_file_warnings(mf_warnings *out, mf_dataset *ds, const mf_warnings *w);

/* The kinds' JSON document over files: the one file's document, or an
 * object, with every file's document (one(res[i]), its "file" added) in
 * "files".  A new reference, NULL when out of memory. */
json_t *mf_kind_files_json(void *const *res, mf_dataset *const *ds, size_t n,
                           json_t *(*one)(const void *res));

/* Inverse-variance weighted means over n results of nq quantities each
 * (get gives one result's values v[nq] and standard errors se[nq]) into
 * m[nq], sem[nq]; NAN where out of memory. */
void mf_kind_means(void *const *res, size_t n, size_t nq,
                   void (*get)(const void *res, double *v, double *se), double *m,
                   double *sem);

#endif
