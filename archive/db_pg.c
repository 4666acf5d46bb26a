/* The archive's PostgreSQL connection (archive/db.h), through libpq: a
 * lab's shared archive on a server.  Statements run with their parameters
 * as text (PQexecParams), so the SQL is the SQLite path's.  libpq is
 * loaded when a postgresql:// archive is first opened (dlopen), not linked:
 * it brings some twenty libraries (TLS, Kerberos, LDAP) whose loading
 * would otherwise cost every matfit process ~9 ms, archive or not. */
#include "db.h"

#include <dlfcn.h>
#include <libpq-fe.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* libpq's functions this file calls, resolved once (pq_load). */
static struct {
    PGconn *(*connectdb)(const char *);
    ConnStatusType (*status)(const PGconn *);
    char *(*error_message)(const PGconn *);
    void (*finish)(PGconn *);
    PGresult *(*exec_params)(PGconn *, const char *, int, const Oid *, const char *const *,
                             const int *, const int *, int);
    ExecStatusType (*result_status)(const PGresult *);
    char *(*result_error)(const PGresult *);
    void (*clear)(PGresult *);
    int (*ntuples)(const PGresult *);
    int (*nfields)(const PGresult *);
    int (*getisnull)(const PGresult *, int, int);
    char *(*getvalue)(const PGresult *, int, int);
} pq;
static pthread_once_t pq_once = PTHREAD_ONCE_INIT;
static char pq_error[300];

/* Resolves pq from libpq.so.5 (Debian's libpq5); pq_error says why not,
 * pq then all NULL. */
static void pq_load(void)
{
    void *h = dlopen("libpq.so.5", RTLD_NOW | RTLD_LOCAL);
    if (!h) {
        snprintf(pq_error, sizeof pq_error, "PostgreSQL archives need libpq (Debian's libpq5, "
                                            "which make deps installs): %s", dlerror());
        return;
    }
    static const char *const names[] = {"PQconnectdb",  "PQstatus",     "PQerrorMessage",
                                        "PQfinish",     "PQexecParams", "PQresultStatus",
                                        "PQresultErrorMessage", "PQclear", "PQntuples",
                                        "PQnfields",    "PQgetisnull",  "PQgetvalue"};
    _Static_assert(sizeof pq == sizeof names / sizeof *names * sizeof(void (*)(void)),
                   "one slot per name");
    unsigned char *slot = (unsigned char *)&pq;
    for (size_t k = 0; k < sizeof names / sizeof *names; k++) {
        /* dlsym's object pointer copied into a function pointer's bytes
         * (POSIX guarantees the two have one representation) */
        void *f = dlsym(h, names[k]);
        if (!f) {
            snprintf(pq_error, sizeof pq_error, "libpq.so.5 lacks %s", names[k]);
            memset(&pq, 0, sizeof pq);
            return;
        }
        memcpy(slot + k * sizeof(void (*)(void)), &f, sizeof f);
    }
}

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
    PGresult *res = pq.exec_params(c, sql, (int)np, NULL, param, NULL, NULL, 0);
    ExecStatusType st = res ? pq.result_status(res) : PGRES_FATAL_ERROR;
    if (st != PGRES_COMMAND_OK && st != PGRES_TUPLES_OK) {
        char msg[600];
        snprintf(msg, sizeof msg, "%s", res ? pq.result_error(res) : pq.error_message(c));
        size_t l = strlen(msg);
        while (l && (msg[l - 1] == '\n' || msg[l - 1] == ' '))
            msg[--l] = '\0';
        pq.clear(res);
        return mf_fail(err, MF_EIO, "%s: %s (in: %.80s)", db->where, msg, sql);
    }
    if (rows && st == PGRES_TUPLES_OK) {
        size_t n = (size_t)pq.ntuples(res), m = (size_t)pq.nfields(res);
        rows->cell = n && m ? calloc(n * m, sizeof *rows->cell) : NULL;
        if (n && m && !rows->cell) {
            pq.clear(res);
            return mf_fail(err, MF_ENOMEM, "%s: out of memory", db->where);
        }
        rows->nrow = n;
        rows->ncol = m;
        for (size_t i = 0; i < n; i++)
            for (size_t j = 0; j < m; j++) {
                if (pq.getisnull(res, (int)i, (int)j))
                    continue;
                char *v = strdup(pq.getvalue(res, (int)i, (int)j));
                if (!v) {
                    pq.clear(res);
                    mf_db_rows_free(rows);
                    return mf_fail(err, MF_ENOMEM, "%s: out of memory", db->where);
                }
                rows->cell[i * m + j] = v;
            }
    }
    pq.clear(res);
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
    pq.finish(((struct db_pg *)db)->c);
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
    pthread_once(&pq_once, pq_load);
    if (!pq.connectdb)
        return mf_fail(err, MF_EIO, "%s", pq_error);
    struct db_pg *d = calloc(1, sizeof *d);
    if (!d)
        return mf_fail(err, MF_ENOMEM, "%s: out of memory", uri);
    d->base.engine = "postgresql";
    d->base.exec = pg_exec;
    d->base.begin = pg_begin;
    d->base.close = pg_close;
    redact(uri, d->base.where, sizeof d->base.where);
    d->c = pq.connectdb(uri);
    if (!d->c || pq.status(d->c) != CONNECTION_OK) {
        char msg[600];
        snprintf(msg, sizeof msg, "%s", d->c ? pq.error_message(d->c) : "out of memory");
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
