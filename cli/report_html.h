/* The batch report page (cli/report_html.c). */
#ifndef MATFIT_CLI_REPORT_HTML_H
#define MATFIT_CLI_REPORT_HTML_H

#include <stddef.h>

#include "matfit/error.h"

/* png: each figure also as PNG (gnuplot's png terminal). */
int mf_html_report(const char *out, const char *const *paths,
                   const char *const *kinds, size_t n, int png, mf_error *err);

#endif
