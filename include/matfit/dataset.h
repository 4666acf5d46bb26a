/* matfit — the raw-data reader (docs/FORMATS.md, contract v1).
 *
 * A dataset is one raw file: its metadata block, its header row, and the
 * numeric columns the kind knows.  Columns are looked up by canonical name;
 * the unit alternatives the contract allows (strain for stretch, kPa for psi,
 * ...) are converted on request.  Every error names the file, the line (and
 * column) and what was expected.
 */
#ifndef MATFIT_DATASET_H
#define MATFIT_DATASET_H

#include <stddef.h>
#include "matfit/error.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct mf_dataset mf_dataset;

/* Flags for mf_dataset_read. */
enum {
    /* Accept a `test` kind the contract does not list (e.g. the NIST StRD
     * files); every column is then read and must be numeric. */
    MF_READ_ANY_KIND = 1u << 0,
    /* Stop after the header row: the metadata and the column names,
     * checked as the kind asks, no rows (what a file is, without reading
     * it all). */
    MF_READ_HEAD = 1u << 1
};

/* Reads a FORMATS.md contract file into *out, owned by the caller
 * (mf_dataset_free); on error *out is untouched and err names the file,
 * the line and the expectation. */
int mf_dataset_read(const char *path, unsigned flags, mf_dataset **out,
                    mf_error *err);
/* The same, from memory; `name` stands for the file name in messages. */
int mf_dataset_read_mem(const char *name, const char *buf, size_t len,
                        unsigned flags, mf_dataset **out, mf_error *err);
/* Frees ds and everything it owns; NULL is allowed. */
void mf_dataset_free(mf_dataset *ds);

const char *mf_dataset_path(const mf_dataset *ds);
/* The SHA-256 of the file the dataset was read from, in hex: computed on
 * the first call (reading the file again) and kept.  MF_OK or MF_EIO. */
int mf_dataset_sha256(const mf_dataset *ds, char hex[65], mf_error *err);
const char *mf_dataset_kind(const mf_dataset *ds);
/* The data rows read (0 for a head-only read). */
size_t mf_dataset_rows(const mf_dataset *ds);
/* Source line of data row i (1-based line numbers), for messages from fits. */
long mf_dataset_row_line(const mf_dataset *ds, size_t i);
long mf_dataset_header_line(const mf_dataset *ds);

/* Header columns as written (all of them, including ignored extras). */
size_t mf_dataset_ncols(const mf_dataset *ds);
const char *mf_dataset_colname(const mf_dataset *ds, size_t j);
/* Non-zero if column j was read as numbers (known to the kind). */
int mf_dataset_col_is_read(const mf_dataset *ds, size_t j);

/* Non-zero if the column, or a convertible alternative, is present. */
int mf_dataset_has(const mf_dataset *ds, const char *canonical);
/* The column in the canonical unit (converted from an alternative where the
 * contract allows), or NULL with a located message.  Owned by the dataset. */
const double *mf_dataset_column(mf_dataset *ds, const char *canonical,
                                mf_error *err);
/* mf_dataset_column for a fit's response: NULL with err naming the file
 * and the column when its values are all equal (to 12 digits: the fit has
 * no parameter to estimate) or a nonzero value is subnormal (below
 * DBL_MIN: not representable to double precision; --map rescales it). */
const double *mf_dataset_response(mf_dataset *ds, const char *canonical, mf_error *err);

/* Metadata, in file order. */
size_t mf_dataset_nmeta(const mf_dataset *ds);
const char *mf_dataset_meta_key(const mf_dataset *ds, size_t i);
const char *mf_dataset_meta_value(const mf_dataset *ds, size_t i);
long mf_dataset_meta_line(const mf_dataset *ds, size_t i);

/* NULL when absent. */
const char *mf_dataset_meta_string(const mf_dataset *ds, const char *key);
/* MF_EINPUT with "file:line: key 'k' must be a number" or "missing" message. */
int mf_dataset_meta_number(const mf_dataset *ds, const char *key, double *out,
                           mf_error *err);
/* Like mf_dataset_meta_number but gives `dflt` when the key is absent. */
int mf_dataset_meta_number_or(const mf_dataset *ds, const char *key,
                              double dflt, double *out, mf_error *err);

/* MF_EINPUT, naming the file and line, unless column v (named `name`)
 * strictly increases; `what` says what the rows should be, e.g. "a heating
 * scan". */
int mf_dataset_check_increasing(const mf_dataset *ds, const char *name,
                                const double *v, const char *what,
                                mf_error *err);

/* MF_EINPUT, naming the file and line, unless column v rises at the scale
 * of its trend: a fall within six of its own noise standard deviations
 * or 1e-4 of its span (jitter, quantisation) is allowed, a larger one is a
 * reversal (a
 * segment boundary: the message says so); the last row must lie above
 * the first by more than the noise. */
int mf_dataset_check_rising(const mf_dataset *ds, const char *name,
                            const double *v, const char *what, mf_error *err);

/* ---- datasets made and described by a program ---------------------- */

/* A dataset from columns in memory, as if read from a contract file of
 * that test kind: meta[0..nmeta) are "key=value" strings (the file's
 * '# key = value' lines), cols[j] the nrows values of the column named
 * names[j] (canonical, e.g. "temperature_C"; copied).  The kind's checks
 * of the contract reader apply; a message names `name` and, for a row,
 * its 1-based row number as the line.  *out is the caller's
 * (mf_dataset_free); on error it is untouched. */
int mf_dataset_from_arrays(const char *name, const char *kind, const char *const *meta,
                           size_t nmeta, const char *const *names,
                           const double *const *cols, size_t ncols, size_t nrows,
                           mf_dataset **out, mf_error *err);

/* What ds is: {file, test, rows, header_line, metadata, columns: [{name,
 * read, min, max}], source (an export's format, encoding, mapping and
 * segments)} -- `matfit info --json`.  A new reference (json_t from
 * <jansson.h>), NULL when out of memory. */
struct json_t;
struct json_t *mf_dataset_describe(mf_dataset *ds);

/* The kinds of FORMATS.md v1, for `matfit info` and the batch runner. */
size_t mf_kind_count(void);
const char *mf_kind_name(size_t i);
int mf_kind_known(const char *kind);

#ifdef __cplusplus
}
#endif

#endif
