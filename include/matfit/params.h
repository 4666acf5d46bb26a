/* matfit — the parameter file (docs/PARAMS.md, schema version 1).
 *
 * One JSON file per material batch: every fitted quantity with its value,
 * unit, standard error, method and provenance (the input files with their
 * SHA-256, their metadata, the matfit version and the time).  A quantity is
 * either a scalar or a function of one variable (a form of
 * include/matfit/forms.h with its parameters and their covariance).
 * Written atomically; read back exactly (17 significant digits); the reader
 * validates the schema and the units.
 */
#ifndef MATFIT_PARAMS_H
#define MATFIT_PARAMS_H

#include <stddef.h>
#include "matfit/dataset.h"
#include "matfit/error.h"
#include "matfit/forms.h"

#ifdef __cplusplus
extern "C" {
#endif

#define MF_PARAMS_SCHEMA "matfit.params"
#define MF_PARAMS_SCHEMA_VERSION 1

typedef struct mf_params mf_params;
typedef struct mf_prov mf_prov;

/* The time matfit records (a parameter file's creation, an archive's
 * added and removed), UTC ISO 8601 "YYYY-MM-DDTHH:MM:SSZ", into buf[n]
 * (n >= 21); SOURCE_DATE_EPOCH fixes it (reproducible runs). */
void mf_time_now(char *buf, size_t n);

/* Provenance: the raw files a quantity was fitted from. */
mf_prov *mf_prov_alloc(void);
void mf_prov_free(mf_prov *p);
/* Hashes the dataset's file and records its metadata. */
int mf_prov_add_dataset(mf_prov *p, const mf_dataset *ds, mf_error *err);
/* Records a named setting of the fit (an option the user gave). */
int mf_prov_add_setting(mf_prov *p, const char *key, const char *value);

typedef struct mf_function {
    char form[32];
    char variable[32];   /* e.g. "temperature_C" */
    size_t npar;
    char names[MF_FORM_MAXP][32];
    char units[MF_FORM_MAXP][24];
    double value[MF_FORM_MAXP];
    double se[MF_FORM_MAXP];     /* NAN where not estimated */
    double cov[MF_FORM_MAXP * MF_FORM_MAXP];
    int has_cov;
    double range[2];             /* the fitted data's range of the variable */
} mf_function;

typedef struct mf_quantity {
    char name[64];
    char unit[32];
    char description[160];
    char method[256];
    int is_function;
    double value;   /* scalar */
    double se;      /* NAN where not estimated */
    mf_function fn; /* function */
} mf_quantity;

/* An empty parameter file of that material and batch (strings copied),
 * the caller's (mf_params_free); NULL when out of memory. */
mf_params *mf_params_alloc(const char *material, const char *batch);
/* Frees P; NULL is allowed. */
void mf_params_free(mf_params *P);
const char *mf_params_material(const mf_params *P);
const char *mf_params_batch(const mf_params *P);

/* Sets (or replaces) a quantity in P, copying every string; se NAN
 * where not estimated (written null); MF_EINVAL for a non-finite value,
 * P then unchanged. */
int mf_params_set_scalar(mf_params *P, const char *name,
                         const char *description, double value,
                         const char *unit, double se, const char *method,
                         const mf_prov *prov, mf_error *err);
int mf_params_set_function(mf_params *P, const char *name,
                           const char *description, const char *unit,
                           const mf_function *fn, const char *method,
                           const mf_prov *prov, mf_error *err);
/* Appends a warning to the quantity's "warnings" ({severity, message}: what
 * its data do not support, as the fit said it; replaced with the quantity).
 * MF_EINVAL when the quantity is not in P. */
int mf_params_add_warning(mf_params *P, const char *name, int severity, const char *message,
                          mf_error *err);
/* The quantity's warnings: how many, and the i-th's severity and message
 * (owned by P); 0 when none or no such quantity. */
size_t mf_params_warnings(const mf_params *P, const char *name);
const char *mf_params_warning(const mf_params *P, const char *name, size_t i, int *severity);
/* Attaches a JSON text as the quantity's "details" (fit-specific extras:
 * events, alternatives); it must parse as a JSON object. */
int mf_params_set_details(mf_params *P, const char *name, const char *json,
                          mf_error *err);

/* The quantity's "details" (a new reference, json_t of <jansson.h>), or
 * NULL when it has none (or out of memory). */
struct json_t;
struct json_t *mf_params_details(const mf_params *P, const char *name);

/* Every input file the quantities of P were fitted from, once each (by
 * its path and SHA-256), as a JSON array of the provenance's file objects
 * {path, sha256, rows, metadata} in the order first met: a new reference
 * (json_t of <jansson.h>), NULL when out of memory. */
struct json_t *mf_params_inputs(const mf_params *P);

/* The quantities of P, by index (names owned by P). */
size_t mf_params_count(const mf_params *P);
const char *mf_params_name(const mf_params *P, size_t i);
int mf_params_has(const mf_params *P, const char *name);
int mf_params_get(const mf_params *P, const char *name, mf_quantity *q,
                  mf_error *err);
/* Copies quantity `name` (with provenance and details) from src. */
int mf_params_copy(mf_params *dst, const mf_params *src, const char *name,
                   mf_error *err);

/* Value of a quantity at x (scalars ignore x). */
int mf_quantity_eval(const mf_quantity *q, double x, double *y, mf_error *err);
/* Standard error of a function quantity at x by the delta method (NAN where
 * no covariance is stored). */
double mf_quantity_eval_se(const mf_quantity *q, double x);

/* The quantity `name` of P at x: *y its value, *se (may be NULL) its
 * standard error (NAN where not estimated), *outside (may be NULL) set
 * when x lies beyond the range the function was fitted on.  MF_EINPUT
 * when P has no such quantity (err names it), or mf_quantity_eval's. */
int mf_params_eval(const mf_params *P, const char *name, double x, double *y, double *se,
                   int *outside, mf_error *err);

/* A measured scalar given in any unit of its dimension (0.3 MPa, 300 kPa,
 * 43.5 psi) stored in the unit the file keeps it in (docs/PARAMS.md: Pa
 * for a strength), se converted alike; MF_EINVAL, P unchanged, for a unit
 * of another dimension (naming the units it takes), or a value no
 * material can have (matfit/plausible.h); an implausible one is kept with
 * a warning on the quantity. */
int mf_params_set_measured(mf_params *P, const char *name, double value, const char *unit,
                           double se, const char *method, const mf_prov *prov, mf_error *err);
/* The same from text, "NAME=VALUE[+-SE] UNIT" ("bond_strength=0.3 MPa",
 * "k=0.21+-0.01 W/(m*K)"), its method and provenance "given: source".
 * MF_EINVAL (err saying what was expected) for text that is not such an
 * assignment or an empty source; MF_EINPUT for a value refused as
 * mf_params_set_measured refuses it (err names the assignment); P unchanged
 * on failure. */
int mf_params_set_text(mf_params *P, const char *assignment, const char *source, mf_error *err);
/* A unit's dimension ("stress", "length", ...), NULL when not one of
 * docs/PARAMS.md's; and the conversion of *v (and *se, may be NULL) from
 * one unit to another of its dimension (MF_EINVAL, unchanged, otherwise). */
const char *mf_params_unit_dimension(const char *unit);
int mf_params_unit_convert(const char *from, const char *to, double *v, double *se,
                           mf_error *err);

/* Every quantity of P judged against the plausibility table
 * (matfit/plausible.h) for the material class cls: a scalar by its value,
 * a function over the range it was fitted on (its ends and middle; the
 * worst point is said).  Warnings are appended to w (ds[nds], may be NULL:
 * the files the quantities came from, for the assumed units they were read
 * with).  Returns the worst verdict (MF_PLAUSIBLE, MF_IMPLAUSIBLE,
 * MF_IMPOSSIBLE); P is not changed. */
struct mf_warnings;
int mf_params_plausibility(const mf_params *P, int cls, struct mf_dataset *const *ds,
                           size_t nds, struct mf_warnings *w);

/* The update lock of the parameter file at path (an exclusive flock on
 * its directory, which a rename does not replace), for a read, update and
 * write that other writers must not interleave: the descriptor to give
 * back to mf_params_unlock, or -1 when no lock could be taken (the write
 * then says what is wrong).  Blocks while another process holds it. */
int mf_params_lock(const char *path);
void mf_params_unlock(int fd);

/* Writes P to path atomically (a temporary file renamed): the previous
 * file stays whole on error; MF_EIO with err naming the path. */
int mf_params_write(const mf_params *P, const char *path, mf_error *err);
/* Serialised text (caller frees). */
char *mf_params_dumps(const mf_params *P);
int mf_params_read(const char *path, mf_params **out, mf_error *err);
/* The same from memory (name stands for the file in messages). */
int mf_params_parse(const char *name, const char *buf, size_t len,
                    mf_params **out, mf_error *err);

/* The units a parameter file may use. */
int mf_unit_known(const char *unit);

#ifdef __cplusplus
}
#endif

#endif
