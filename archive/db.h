/* matfit — the connection under the lot archive (archive/archive.c): one
 * small interface that SQLite (archive/db_sqlite.c) and PostgreSQL
 * (archive/db_pg.c) implement, so that the schema, its migrations and
 * every query above it are one code path.  Internal to the archive room.
 *
 * The SQL above the interface is the subset both engines read alike:
 * parameters written $1, $2, ... (in order of first use), TEXT, BIGINT and
 * DOUBLE PRECISION columns, INSERT ... ON CONFLICT DO NOTHING RETURNING.
 * Every value crosses as text (a double as %.17g, so it reads back
 * exactly); a NULL parameter or cell is SQL NULL.
 */
#ifndef MATFIT_ARCHIVE_DB_H
#define MATFIT_ARCHIVE_DB_H

#include <stddef.h>

#include "matfit/error.h"

/* A result: nrow rows of ncol cells, row-major; a cell is NULL for SQL
 * NULL.  Owned by whoever ran the query (mf_db_rows_free). */
typedef struct mf_db_rows {
    size_t nrow, ncol;
    char **cell;
} mf_db_rows;

void mf_db_rows_free(mf_db_rows *r);
/* The cell at (i, j), NULL for SQL NULL or out of range. */
const char *mf_db_cell(const mf_db_rows *r, size_t i, size_t j);

typedef struct mf_db mf_db;
struct mf_db {
    const char *engine; /* "sqlite" or "postgresql" */
    /* Runs one statement with np text parameters; rows (may be NULL) gets
     * what it returns.  MF_EIO with err naming the database and the
     * engine's message. */
    int (*exec)(mf_db *db, const char *sql, size_t np, const char *const *param,
                mf_db_rows *rows, mf_error *err);
    /* Opens a write transaction that other writers wait for (SQLite: BEGIN
     * IMMEDIATE; PostgreSQL: BEGIN and the archive's advisory lock), so a
     * read-then-write inside it sees no interleaved writer. */
    int (*begin)(mf_db *db, mf_error *err);
    void (*close)(mf_db *db);
    char where[512]; /* the database as messages name it */
};

/* Opens the SQLite file at path (creating it when create) in WAL mode
 * with a busy timeout; *out is the caller's (db->close).  MF_EIO naming
 * the path; MF_EINPUT for no file there without create. */
int mf_db_sqlite_open(const char *path, int create, mf_db **out, mf_error *err);
/* Connects to the PostgreSQL server of a libpq URI
 * ("postgresql://..." or "postgres://..."); MF_EIO with libpq's reason. */
int mf_db_pg_open(const char *uri, mf_db **out, mf_error *err);

/* COMMIT or ROLLBACK of the transaction begin opened. */
int mf_db_commit(mf_db *db, mf_error *err);
void mf_db_rollback(mf_db *db);

#endif
