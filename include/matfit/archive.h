/* matfit — the lot archive (archive/archive.c, docs/ARCHIVE.md): every
 * batch a lab has measured, in one database, for the trend of a quantity
 * across lots and the gate of a new lot against the process's history.
 *
 * A lot is a parameter file with what it came from: its quantities (value,
 * standard error; a function's parameters and covariance), its warnings,
 * the hashes of its input files, matfit's version, the date it was tested,
 * the operator and the lot's name, and the fits' summary statistics.  Its
 * identity is the SHA-256 of its material and its inputs' hashes: the same
 * inputs added twice are one lot.  A lot is never deleted: `remove` marks
 * it removed with the reason, and it no longer sets control limits.
 *
 * The database is a SQLite file (WAL mode, concurrent writers queue) or a
 * PostgreSQL server ("postgresql://..." through libpq); both hold one
 * schema (MF_ARCHIVE_SCHEMA_VERSION, migrated forward on open) and run the
 * same queries.  Every result is a JSON document (jansson) so C, Python
 * and the CLI get the same thing.
 */
#ifndef MATFIT_ARCHIVE_H
#define MATFIT_ARCHIVE_H

#include <jansson.h>

#include "matfit/error.h"
#include "matfit/params.h"
#include "matfit/spc.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The schema this build writes; an older archive is migrated to it on
 * open, a newer one is refused (an older matfit must not write it). */
#define MF_ARCHIVE_SCHEMA_VERSION 2

typedef struct mf_archive mf_archive;

/* mf_archive_open's flags: MF_ARCHIVE_CREATE makes a new archive where
 * there is none (a SQLite file, the schema in a PostgreSQL database);
 * without it, a location that holds no archive is refused, so that a
 * mistyped name is not taken for an empty history. */
enum { MF_ARCHIVE_CREATE = 1 };

/* Opens the archive at location — a file path (SQLite) or a
 * "postgresql://" / "postgres://" URI — migrating an older schema (and
 * creating one with MF_ARCHIVE_CREATE).  *out is the caller's
 * (mf_archive_close).  MF_EIO naming the database and the engine's
 * reason; MF_EINPUT for no archive there (without MF_ARCHIVE_CREATE), an
 * archive of a newer schema or a file that is not an archive. */
int mf_archive_open(const char *location, int flags, mf_archive **out, mf_error *err);
void mf_archive_close(mf_archive *A);
/* "sqlite" or "postgresql"; and the schema version found before any
 * migration this open ran (equal to MF_ARCHIVE_SCHEMA_VERSION when none). */
const char *mf_archive_engine(const mf_archive *A);
int mf_archive_found_version(const mf_archive *A);

/* What a lot is recorded with beyond its parameter file (every field may
 * be NULL: the lot's name from the inputs' "lot" metadata, else the
 * file's batch; the operator from the inputs' "operator" metadata; the
 * date from their "date" metadata, else the file's creation date). */
typedef struct mf_archive_lot_info {
    const char *lot;
    const char *operator_name;
    const char *date;   /* YYYY-MM-DD (a time after it is kept) */
    const char *source; /* where the lot was added from, as said */
} mf_archive_lot_info;

/* Records P (and the fits' summary statistics: a JSON object, may be NULL)
 * as a lot, in one transaction: whole or not at all.  *doc (may be NULL) a
 * new reference {"id", "lot", "added": true|false, "status"} — added false
 * when the same inputs were already recorded (nothing is written).
 * MF_EINPUT for a date that is not YYYY-MM-DD; MF_EIO from the database. */
int mf_archive_add(mf_archive *A, const mf_params *P, const json_t *summary,
                   const mf_archive_lot_info *info, json_t **doc, mf_error *err);

/* The same from a path: a batch's output folder (its params.json, and
 * the fits' summary statistics: every top-level number of the folder's
 * other JSON reports and of their "summary" objects, by report) or a
 * parameter file alone (no summary).  info->source defaults to path.
 * MF_EINPUT naming the path when it is neither. */
int mf_archive_add_path(mf_archive *A, const char *path, const mf_archive_lot_info *info,
                        json_t **doc, mf_error *err);

/* Every lot, in test order (date, then the order added): [{"id", "lot",
 * "material", "date", "operator", "status", "reason", "quantities",
 * "warnings", "matfit_version", "added_at"}].  A new reference; NULL with
 * err on failure. */
json_t *mf_archive_list(mf_archive *A, mf_error *err);
/* One lot by its name or by a prefix of its id (at least 8 hex digits):
 * the list's fields with "inputs", "quantities" (each with value, stderr,
 * unit, or the function), "warnings", "summary" and "params" (the file).
 * MF_EINPUT (NULL) when no lot or more than one matches (err lists them). */
json_t *mf_archive_show(mf_archive *A, const char *lot, mf_error *err);
/* Marks the lot removed with the reason (non-empty) and the time: it stays
 * on record and no longer sets limits.  MF_EINPUT for no such lot, an
 * empty reason or a lot already removed. */
int mf_archive_remove(mf_archive *A, const char *lot, const char *reason, mf_error *err);
/* Every quantity of every lot as rows for a spreadsheet: {"columns": [...],
 * "rows": [[...]...]}: lot, id, date, operator, status, material,
 * quantity, parameter (a function's, "" for a scalar), value, stderr,
 * unit, variable, range_lo, range_hi.  NULL with err on failure. */
json_t *mf_archive_export(mf_archive *A, mf_error *err);

/* The lot-to-lot control chart of one quantity: a scalar's value, or a
 * function's at x (has_x; MF_EINPUT for a function without it, naming its
 * variable and range), over the accepted lots of material (NULL: the
 * archive's only material; MF_EINPUT when it holds several); the rules
 * mask of matfit/spc.h.  A lot whose function's fitted range does not
 * cover x is listed but not charted (said).  The document: {"quantity",
 * "at", "unit", "material", "lots": [{id, lot, date, value, stderr, z,
 * lcl, ucl, used, rules: [k...], note}], "centre", "centre_stderr", "tau",
 * "within", "rules", "false_alarm", "change": {kind, at_lot, size, ...},
 * "removed": [...], "out_of_control": [...]}.  NULL with err (fewer lots
 * than MF_SPC_MIN_LOTS is MF_EINPUT). */
json_t *mf_archive_trend(mf_archive *A, const char *quantity, int has_x, double x,
                         const char *material, unsigned rules, mf_error *err);

/* A lot's place in the history (the batch report's charts): for every
 * quantity of N (a function at 25 degC where it was fitted there, else at
 * the middle of its range) the chart of mf_archive_trend with N appended
 * as the last lot ("this": true), judged but not setting the limits (N
 * itself left out of the history when it is recorded).  The document:
 * {"id", "lot", "lots", "charts": [...], "skipped": [{quantity, reason}]}
 * (a quantity without enough history is skipped with its reason).  NULL
 * with err on failure. */
json_t *mf_archive_place(mf_archive *A, const mf_params *N, const char *name, unsigned rules,
                         mf_error *err);

/* A new lot's parameter file against the process: each quantity's z
 * against the between-lot distribution of the archive's accepted lots
 * of its material (the new lot itself left out when recorded), with the
 * new lot's own uncertainty; a function at five points across its fitted
 * range.  Rule 1 (when in rules) at |z| > z_limit, the limit that holds
 * the family of the k quantities judged to MF_SPC_RULE1_ALPHA
 * (Bonferroni; a function one quantity): a good lot fails the whole gate
 * as often as one quantity would at 3 sigma.  The other rules of the mask
 * fire at the new lot appended to each series (each adds its own rate
 * per quantity).  The document: {"new", "archive", "lots", "quantities",
 * "z_limit", "rows": [{quantity, at, value, stderr, centre, tau, z, lcl,
 * ucl, rules: [...], result}], "unjudged": [{quantity, reason}],
 * "out_of_control", "pass"}.  result: "in control",
 * "OUT OF CONTROL"; a quantity with too short a history is unjudged (its
 * reason said), never passed as judged.  NULL with err on failure. */
json_t *mf_archive_check(mf_archive *A, const mf_params *N, const char *new_name,
                         unsigned rules, mf_error *err);

#ifdef __cplusplus
}
#endif

#endif
