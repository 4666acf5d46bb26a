/* What the archive's sources share (archive/schema.c, archive.c,
 * history.c); not installed. */
#ifndef MATFIT_ARCHIVE_INTERNAL_H
#define MATFIT_ARCHIVE_INTERNAL_H

#include "db.h"
#include "matfit/archive.h"

struct mf_archive {
    mf_db *db;
    int found_version; /* the schema version before this open migrated it */
};

/* Creates the schema of a new archive (create) or migrates an older one
 * to MF_ARCHIVE_SCHEMA_VERSION (one transaction per step: a step is
 * whole or not done); records the version found in A.  MF_EINPUT for a
 * newer schema, or for none without create. */
int mf_archive_schema(mf_archive *A, int create, mf_error *err);

/* Runs one statement of up to 16 text parameters, NULL-terminated
 * (a shorthand for db->exec). */
int mf_archive_sql(mf_archive *A, mf_db_rows *rows, mf_error *err, const char *sql, ...);

/* The id of the lot named by text (its name, or a prefix of at least 8
 * hex digits of its id) into id[65]; MF_EINPUT (err listing the matches)
 * for none or several. */
int mf_archive_find(mf_archive *A, const char *text, char id[65], mf_error *err);

/* Inside a write transaction: the warnings of every quantity of P as
 * lot id's rows of mf_warning (a new lot's, a migrated one's).  MF_OK or
 * the database's failure (err). */
int mf_archive_put_warnings(mf_archive *A, const char *id, const mf_params *P, mf_error *err);

/* The id P would be recorded under (the SHA-256 of its material and its
 * inputs' hashes) into id[65]; MF_ENOMEM only. */
int mf_archive_identity(const mf_params *P, char id[65], mf_error *err);

#endif
