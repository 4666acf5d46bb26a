/* What the pipeline's kind files share (not public). */
#ifndef MATFIT_PIPELINE_KIND_H
#define MATFIT_PIPELINE_KIND_H

#include "matfit/fitkind.h"

/* Appends w's warnings to out, each message prefixed with ds's path. */
void mf_fitset_file_warnings(mf_warnings *out, mf_dataset *ds, const mf_warnings *w);

#endif
