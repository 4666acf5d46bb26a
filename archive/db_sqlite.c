/* The archive's SQLite connection (archive/db.h): one file, WAL mode so
 * that readers never block the writer, a busy timeout so that concurrent
 * writers queue instead of failing, and every statement prepared with its
 * parameters bound as text. */
#include "db.h"

#include <stdio.h>
#include <sqlite3.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

/* How long a writer waits for another to finish before it gives up: long
 * enough for many processes adding at once (each holds the lock for
 * milliseconds), short enough that a stuck holder is reported. */
#define SQLITE_BUSY_MS 120000

struct db_sqlite {
    mf_db base;
    sqlite3 *h;
};

static int fail(mf_db *db, sqlite3 *h, const char *sql, mf_error *err)
{
    return mf_fail(err, MF_EIO, "%s: %s (in: %.80s)", db->where, sqlite3_errmsg(h), sql);
}

/* The interface's exec (archive/db.h) on SQLite.
 * Inputs:  db the connection; sql one statement; param[np] its $k values
 *          (NULL: SQL NULL); rows (may be NULL) for what it returns.
 * Returns: MF_OK, MF_EIO naming the database and SQLite's message, or
 *          MF_ENOMEM; rows is empty on failure. */
static int sq_exec(mf_db *db, const char *sql, size_t np, const char *const *param,
                   mf_db_rows *rows, mf_error *err)
{
    sqlite3 *h = ((struct db_sqlite *)db)->h;
    sqlite3_stmt *st = NULL;
    if (rows)
        memset(rows, 0, sizeof *rows);
    if (sqlite3_prepare_v2(h, sql, -1, &st, NULL) != SQLITE_OK)
        return fail(db, h, sql, err);
    /* $k by name: the statement may use them in any order */
    for (size_t k = 0; k < np; k++) {
        char name[24];
        snprintf(name, sizeof name, "$%zu", k + 1);
        int idx = sqlite3_bind_parameter_index(st, name);
        if (idx == 0)
            continue;
        int rc = param[k] ? sqlite3_bind_text(st, idx, param[k], -1, SQLITE_TRANSIENT)
                          : sqlite3_bind_null(st, idx);
        if (rc != SQLITE_OK) {
            sqlite3_finalize(st);
            return fail(db, h, sql, err);
        }
    }
    size_t cap = 0, ncol = (size_t)sqlite3_column_count(st);
    int rc;
    while ((rc = sqlite3_step(st)) == SQLITE_ROW) {
        if (!rows)
            continue;
        rows->ncol = ncol;
        if ((rows->nrow + 1) * ncol > cap) {
            size_t nc = cap ? 2 * cap : 16 * (ncol ? ncol : 1);
            char **c = realloc(rows->cell, nc * sizeof *c);
            if (!c)
                goto oom;
            rows->cell = c;
            cap = nc;
        }
        for (size_t j = 0; j < ncol; j++) {
            const unsigned char *t = sqlite3_column_text(st, (int)j);
            char **cell = &rows->cell[rows->nrow * ncol + j];
            *cell = t ? strdup((const char *)t) : NULL;
            if (t && !*cell) {
                for (size_t q = 0; q < j; q++)
                    free(rows->cell[rows->nrow * ncol + q]);
                goto oom;
            }
        }
        rows->nrow++;
    }
    if (rc != SQLITE_DONE) {
        int r = fail(db, h, sql, err);
        sqlite3_finalize(st);
        mf_db_rows_free(rows);
        return r;
    }
    sqlite3_finalize(st);
    return MF_OK;
oom:
    sqlite3_finalize(st);
    mf_db_rows_free(rows);
    return mf_fail(err, MF_ENOMEM, "%s: out of memory", db->where);
}

static int sq_begin(mf_db *db, mf_error *err)
{
    return sq_exec(db, "BEGIN IMMEDIATE", 0, NULL, NULL, err);
}

static void sq_close(mf_db *db)
{
    if (!db)
        return;
    sqlite3_close(((struct db_sqlite *)db)->h);
    free(db);
}

int mf_db_sqlite_open(const char *path, int create, mf_db **out, mf_error *err)
{
    *out = NULL;
    struct stat st;
    if (!create && stat(path, &st) != 0)
        return mf_fail(err, MF_EINPUT, "%s: no archive there (matfit archive add creates one)",
                       path);
    struct db_sqlite *d = calloc(1, sizeof *d);
    if (!d)
        return mf_fail(err, MF_ENOMEM, "%s: out of memory", path);
    d->base.engine = "sqlite";
    d->base.exec = sq_exec;
    d->base.begin = sq_begin;
    d->base.close = sq_close;
    snprintf(d->base.where, sizeof d->base.where, "%s", path);
    if (sqlite3_open_v2(path, &d->h, SQLITE_OPEN_READWRITE | (create ? SQLITE_OPEN_CREATE : 0),
                        NULL) !=
        SQLITE_OK) {
        int rc = mf_fail(err, MF_EIO, "%s: cannot open the archive: %s", path,
                         d->h ? sqlite3_errmsg(d->h) : "out of memory");
        sq_close(&d->base);
        return rc;
    }
    sqlite3_busy_timeout(d->h, SQLITE_BUSY_MS);
    sqlite3_extended_result_codes(d->h, 1);
    mf_db_rows r;
    /* WAL: one writer and many readers at once; synchronous=FULL: a
     * committed lot survives a power cut as well as a killed process;
     * foreign keys: a lot's rows go with it */
    static const char *const setup[] = {"PRAGMA journal_mode=WAL", "PRAGMA synchronous=FULL",
                                        "PRAGMA foreign_keys=ON"};
    for (size_t k = 0; k < sizeof setup / sizeof *setup; k++) {
        if (sq_exec(&d->base, setup[k], 0, NULL, &r, err) != MF_OK) {
            sq_close(&d->base);
            return mf_error_at_code(err, path, MF_EIO);
        }
        if (k == 0 && (!mf_db_cell(&r, 0, 0) || strcmp(mf_db_cell(&r, 0, 0), "wal") != 0)) {
            mf_db_rows_free(&r);
            sq_close(&d->base);
            return mf_fail(err, MF_EIO, "%s: the archive cannot use WAL mode (a file system "
                                        "without shared memory?)", path);
        }
        mf_db_rows_free(&r);
    }
    *out = &d->base;
    return MF_OK;
}
