/* The archive's PostgreSQL connection (archive/db.h), through libpq: a
 * lab's shared archive on a server.  Statements run with their parameters
 * as text (PQexecParams), so the SQL is the SQLite path's. */
#include "db.h"

#include <stdio.h>
#include <libpq-fe.h>
#include <stdlib.h>
#include <string.h>

/* The advisory lock every archive write transaction takes: writers queue
 * on it as SQLite's queue on its file lock, so a read-then-write (the
 * lot's sequence number, a schema migration) is never interleaved. */
#define PG_ARCHIVE_LOCK 0x6d66617263LL /* "mfarc" */

struct db_pg {
    mf_db base;
    PGconn *c;
};

static int pg_exec(mf_db *db, const char *sql, size_t np, const char *const *param,
                   mf_db_rows *rows, mf_error *err)
{
    PGconn *c = ((struct db_pg *)db)->c;
    if (rows)
        memset(rows, 0, sizeof *rows);
    PGresult *res = PQexecParams(c, sql, (int)np, NULL, param, NULL, NULL, 0);
    ExecStatusType st = res ? PQresultStatus(res) : PGRES_FATAL_ERROR;
    if (st != PGRES_COMMAND_OK && st != PGRES_TUPLES_OK) {
        char msg[600];
        snprintf(msg, sizeof msg, "%s", res ? PQresultErrorMessage(res) : PQerrorMessage(c));
        size_t l = strlen(msg);
        while (l && (msg[l - 1] == '\n' || msg[l - 1] == ' '))
            msg[--l] = '\0';
        PQclear(res);
        return mf_fail(err, MF_EIO, "%s: %s (in: %.80s)", db->where, msg, sql);
    }
    if (rows && st == PGRES_TUPLES_OK) {
        size_t n = (size_t)PQntuples(res), m = (size_t)PQnfields(res);
        rows->cell = n && m ? calloc(n * m, sizeof *rows->cell) : NULL;
        if (n && m && !rows->cell) {
            PQclear(res);
            return mf_fail(err, MF_ENOMEM, "%s: out of memory", db->where);
        }
        rows->nrow = n;
        rows->ncol = m;
        for (size_t i = 0; i < n; i++)
            for (size_t j = 0; j < m; j++) {
                if (PQgetisnull(res, (int)i, (int)j))
                    continue;
                char *v = strdup(PQgetvalue(res, (int)i, (int)j));
                if (!v) {
                    PQclear(res);
                    mf_db_rows_free(rows);
                    return mf_fail(err, MF_ENOMEM, "%s: out of memory", db->where);
                }
                rows->cell[i * m + j] = v;
            }
    }
    PQclear(res);
    return MF_OK;
}

static int pg_begin(mf_db *db, mf_error *err)
{
    char lock[64];
    snprintf(lock, sizeof lock, "SELECT pg_advisory_xact_lock(%lld)", PG_ARCHIVE_LOCK);
    if (pg_exec(db, "BEGIN", 0, NULL, NULL, err) != MF_OK)
        return MF_EIO;
    if (pg_exec(db, lock, 0, NULL, NULL, err) != MF_OK) {
        mf_db_rollback(db);
        return MF_EIO;
    }
    return MF_OK;
}

static void pg_close(mf_db *db)
{
    if (!db)
        return;
    PQfinish(((struct db_pg *)db)->c);
    free(db);
}

/* The URI as messages show it: without a password. */
static void redact(const char *uri, char *out, size_t n)
{
    const char *at = strchr(uri, '@'), *scheme = strstr(uri, "://");
    const char *colon = scheme ? strchr(scheme + 3, ':') : NULL;
    if (at && colon && colon < at)
        snprintf(out, n, "%.*s:***%s", (int)(colon - uri), uri, at);
    else
        snprintf(out, n, "%s", uri);
}

int mf_db_pg_open(const char *uri, mf_db **out, mf_error *err)
{
    *out = NULL;
    struct db_pg *d = calloc(1, sizeof *d);
    if (!d)
        return mf_fail(err, MF_ENOMEM, "%s: out of memory", uri);
    d->base.engine = "postgresql";
    d->base.exec = pg_exec;
    d->base.begin = pg_begin;
    d->base.close = pg_close;
    redact(uri, d->base.where, sizeof d->base.where);
    d->c = PQconnectdb(uri);
    if (!d->c || PQstatus(d->c) != CONNECTION_OK) {
        char msg[600];
        snprintf(msg, sizeof msg, "%s", d->c ? PQerrorMessage(d->c) : "out of memory");
        size_t l = strlen(msg);
        while (l && (msg[l - 1] == '\n' || msg[l - 1] == ' '))
            msg[--l] = '\0';
        int rc = mf_fail(err, MF_EIO, "%s: cannot connect to the archive: %s", d->base.where,
                         msg);
        pg_close(&d->base);
        return rc;
    }
    /* notices (an IF NOT EXISTS that found the table) are not news */
    mf_db_rows r;
    if (pg_exec(&d->base, "SET client_min_messages = warning", 0, NULL, &r, err) != MF_OK) {
        pg_close(&d->base);
        return MF_EIO;
    }
    mf_db_rows_free(&r);
    *out = &d->base;
    return MF_OK;
}
