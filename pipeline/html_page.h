/* The batch report's page sections that do not draw (pipeline/html_page.c):
 * the header with matfit's version, the date and the inputs with their
 * hashes, the parameter table with each function as its equation.  Not
 * public: pipeline/html.c's. */
#ifndef MATFIT_HTML_PAGE_H
#define MATFIT_HTML_PAGE_H

#include <stdio.h>

#include "matfit/params.h"

/* matfit's version, the date (SOURCE_DATE_EPOCH where set: reproducible)
 * and every input file of P's quantities, once, with its rows and SHA-256
 * (the parameter file's provenance), as a paragraph and a table. */
void mf_html_inputs(FILE *o, const mf_params *P);
/* P's quantities as a table: a scalar's value and standard error; a
 * function as its equation (docs/PARAMS.md's, written in the quantity's
 * own names: strength's parameters are strength's, not E's) and a table of
 * its parameters with their standard errors and units. */
void mf_html_params(FILE *o, const mf_params *P);

#endif
