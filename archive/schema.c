/* The archive's schema and its migrations (docs/ARCHIVE.md).  The version
 * lives in mf_meta; each migration moves it up by one inside a write
 * transaction, so a killed process leaves the archive at a version, never
 * between two.  A migration is never edited once released: a new version
 * adds a step. */
#include "internal.h"

#include <stdio.h>
#include <assert.h>
#include <jansson.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include "matfit/params.h"

/* The most parameters mf_archive_sql passes (its callers need at most 14). */
#define ARCHIVE_SQL_MAXP 16

int mf_archive_sql(mf_archive *A, mf_db_rows *rows, mf_error *err, const char *sql, ...)
{
    const char *p[ARCHIVE_SQL_MAXP];
    size_t n = 0;
    va_list ap;
    va_start(ap, sql);
    const char *s;
    while ((s = va_arg(ap, const char *)) != NULL) {
        assert(n < ARCHIVE_SQL_MAXP);
        p[n++] = s;
    }
    va_end(ap);
    return A->db->exec(A->db, sql, n, p, rows, err);
}

/* Version 1: lots, their quantities and inputs. */
static const char *const schema_v1[] = {
    "CREATE TABLE mf_lot (id TEXT PRIMARY KEY, lot TEXT NOT NULL, material TEXT NOT NULL, "
    "tested TEXT NOT NULL, seq BIGINT NOT NULL, added_at TEXT NOT NULL, "
    "matfit_version TEXT NOT NULL, source TEXT, params TEXT NOT NULL, summary TEXT)",
    "CREATE TABLE mf_quantity (lot_id TEXT NOT NULL REFERENCES mf_lot(id), name TEXT NOT "
    "NULL, unit TEXT, is_function BIGINT NOT NULL, value DOUBLE PRECISION, stderr DOUBLE "
    "PRECISION, function TEXT, PRIMARY KEY (lot_id, name))",
    "CREATE TABLE mf_input (lot_id TEXT NOT NULL REFERENCES mf_lot(id), path TEXT NOT NULL, "
    "sha256 TEXT NOT NULL, nrows BIGINT, PRIMARY KEY (lot_id, sha256, path))",
    NULL};

/* Version 2: the operator, a lot's status with the reason it was removed,
 * its warnings, and the index the trend reads in order. */
static const char *const schema_v2[] = {
    "ALTER TABLE mf_lot ADD COLUMN operator TEXT",
    "ALTER TABLE mf_lot ADD COLUMN status TEXT NOT NULL DEFAULT 'accepted'",
    "ALTER TABLE mf_lot ADD COLUMN reason TEXT",
    "ALTER TABLE mf_lot ADD COLUMN removed_at TEXT",
    "CREATE TABLE mf_warning (lot_id TEXT NOT NULL REFERENCES mf_lot(id), quantity TEXT NOT "
    "NULL, severity BIGINT NOT NULL, message TEXT NOT NULL)",
    "CREATE INDEX mf_lot_order ON mf_lot (material, tested, seq)",
    NULL};

/* Version 2's data for the lots a version-1 archive holds: the warnings
 * their parameter files carry (the operator was not recorded then: it
 * stays NULL). */
static int backfill_v2(mf_archive *A, mf_error *err)
{
    mf_db_rows r;
    if (mf_archive_sql(A, &r, err, "SELECT id, params FROM mf_lot", NULL) != MF_OK)
        return MF_EIO;
    int rc = MF_OK;
    for (size_t i = 0; i < r.nrow && rc == MF_OK; i++) {
        const char *id = mf_db_cell(&r, i, 0), *text = mf_db_cell(&r, i, 1);
        mf_params *P = NULL;
        mf_error perr = {0};
        if (!text || mf_params_parse(id, text, strlen(text), &P, &perr) != MF_OK) {
            rc = mf_fail(err, MF_EINPUT, "%s: lot %.12s: its parameter file does not read "
                                         "(%s); the migration to version 2 stopped",
                         A->db->where, id, perr.msg);
            break;
        }
        rc = mf_archive_put_warnings(A, id, P, err);
        mf_params_free(P);
    }
    mf_db_rows_free(&r);
    return rc;
}

/* The version recorded, 0 for a database without mf_meta (new), -1 when
 * it cannot be read for another reason (err). */
static int version_of(mf_archive *A, mf_error *err)
{
    mf_db_rows r;
    mf_error e = {0};
    if (mf_archive_sql(A, &r, &e, "SELECT value FROM mf_meta WHERE key = 'schema_version'",
                       NULL) != MF_OK) {
        if (strstr(e.msg, "mf_meta")) /* no such table / relation: a new archive */
            return 0;
        *err = e;
        return -1;
    }
    const char *v = mf_db_cell(&r, 0, 0);
    int ver = v ? atoi(v) : 0;
    mf_db_rows_free(&r);
    return ver;
}

int mf_archive_schema(mf_archive *A, int create, mf_error *err)
{
    int ver = version_of(A, err);
    if (ver < 0)
        return MF_EIO;
    A->found_version = ver;
    if (ver == 0 && !create)
        return mf_fail(err, MF_EINPUT, "%s: holds no matfit archive (matfit archive add "
                                       "creates one)", A->db->where);
    if (ver > MF_ARCHIVE_SCHEMA_VERSION)
        return mf_fail(err, MF_EINPUT, "%s: archive schema version %d is newer than this "
                                       "matfit's (%d): upgrade matfit to use it",
                       A->db->where, ver, MF_ARCHIVE_SCHEMA_VERSION);
    if (ver == MF_ARCHIVE_SCHEMA_VERSION)
        return MF_OK;
    static const char *const *const steps[] = {schema_v1, schema_v2};
    for (;;) {
        /* under the write lock: another process may have migrated first */
        if (A->db->begin(A->db, err) != MF_OK)
            return MF_EIO;
        int rc = MF_OK;
        if (A->db->exec(A->db, "CREATE TABLE IF NOT EXISTS mf_meta (key TEXT PRIMARY KEY, "
                               "value TEXT NOT NULL)", 0, NULL, NULL, err) != MF_OK ||
            (ver = version_of(A, err)) < 0) {
            mf_db_rollback(A->db);
            return MF_EIO;
        }
        if (ver >= MF_ARCHIVE_SCHEMA_VERSION) {
            mf_db_rollback(A->db);
            return MF_OK;
        }
        for (const char *const *s = steps[ver]; *s && rc == MF_OK; s++)
            rc = A->db->exec(A->db, *s, 0, NULL, NULL, err);
        if (rc == MF_OK && ver + 1 == 2)
            rc = backfill_v2(A, err);
        char v[8];
        snprintf(v, sizeof v, "%d", ver + 1);
        if (rc == MF_OK)
            rc = ver == 0 ? mf_archive_sql(A, NULL, err, "INSERT INTO mf_meta VALUES "
                                                         "('schema_version', $1)", v, NULL)
                          : mf_archive_sql(A, NULL, err, "UPDATE mf_meta SET value = $1 WHERE "
                                                         "key = 'schema_version'", v, NULL);
        if (rc != MF_OK) {
            mf_db_rollback(A->db);
            return mf_error_at_code(err, A->db->where, rc);
        }
        if (mf_db_commit(A->db, err) != MF_OK)
            return MF_EIO;
    }
}
