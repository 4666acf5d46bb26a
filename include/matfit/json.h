/* matfit — JSON documents as text: the one formatting every output uses
 * (the CLI's --json, the parameter file's details, a binding's results),
 * so a document is the same bytes whoever asks for it. */
#ifndef MATFIT_JSON_H
#define MATFIT_JSON_H

#include <jansson.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Two-space indentation, doubles to 17 significant digits (round-trip). */
#define MF_JSON_FLAGS (JSON_INDENT(2) | JSON_REAL_PRECISION(17))

/* The document as text (MF_JSON_FLAGS), malloc'd, the caller's (mf_free);
 * takes the reference to doc (freed here).  NULL when doc is NULL or out
 * of memory. */
char *mf_json_text(json_t *doc);

/* A number for JSON: a real, or null where not finite (JSON has no NaN;
 * an estimate that could not be made is null, never 0).  A new reference,
 * NULL when out of memory. */
json_t *mf_json_num(double v);

/* Frees what the library returned as malloc'd memory (a binding that does
 * not share the C runtime's allocator calls this, not free()). */
void mf_free(void *p);

#ifdef __cplusplus
}
#endif

#endif
