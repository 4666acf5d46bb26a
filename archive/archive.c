/* The lot archive (include/matfit/archive.h): opening it, recording a lot
 * whole in one transaction, listing, showing, removing with a reason and
 * exporting every quantity of every lot. */
#include "internal.h"

#include <stdio.h>
#include <ctype.h>
#include <dirent.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "matfit/sha256.h"
#include "matfit/version.h"
#include "matfit/warning.h"

int mf_archive_open(const char *location, int flags, mf_archive **out, mf_error *err)
{
    *out = NULL;
    if (!location || !*location)
        return mf_fail(err, MF_EINVAL, "no archive given");
    mf_archive *A = calloc(1, sizeof *A);
    if (!A)
        return mf_fail(err, MF_ENOMEM, "%s: out of memory", location);
    int pg = strncmp(location, "postgresql://", 13) == 0 ||
             strncmp(location, "postgres://", 11) == 0;
    int rc = pg ? mf_db_pg_open(location, &A->db, err)
                : mf_db_sqlite_open(location, flags & MF_ARCHIVE_CREATE, &A->db, err);
    if (rc == MF_OK)
        rc = mf_archive_schema(A, flags & MF_ARCHIVE_CREATE, err);
    if (rc != MF_OK) {
        mf_archive_close(A);
        return rc;
    }
    *out = A;
    return MF_OK;
}

void mf_archive_close(mf_archive *A)
{
    if (!A)
        return;
    if (A->db)
        A->db->close(A->db);
    free(A);
}

const char *mf_archive_engine(const mf_archive *A)
{
    return A->db->engine;
}

int mf_archive_found_version(const mf_archive *A)
{
    return A->found_version;
}

/* YYYY-MM-DD of a day that exists (ISO 8601), alone or followed by a
 * time ('T' or a space, then anything). */
static int is_date(const char *s)
{
    for (int k = 0; k < 10; k++)
        if (k == 4 || k == 7 ? s[k] != '-' : !isdigit((unsigned char)s[k]))
            return 0;
    if (s[10] && s[10] != 'T' && s[10] != ' ')
        return 0;
    int y = atoi(s), m = atoi(s + 5), d = atoi(s + 8);
    static const int days[12] = {31, 29, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
    if (m < 1 || m > 12 || d < 1 || d > days[m - 1])
        return 0;
    int leap = (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
    return !(m == 2 && d == 29 && !leap);
}

/* The first input's metadata value of key, NULL when none has it. */
static const char *meta_of(const json_t *files, const char *key)
{
    size_t i;
    json_t *f;
    json_array_foreach(files, i, f)
    {
        const char *v = json_string_value(json_object_get(json_object_get(f, "metadata"), key));
        if (v && *v)
            return v;
    }
    return NULL;
}

static int cmp_str(const void *a, const void *b)
{
    return strcmp(*(const char *const *)a, *(const char *const *)b);
}

/* Every input file of the parameter file's quantities, once each by hash
 * and path (a new array), and the lot's id: the SHA-256 of the material
 * and the sorted input hashes (a file of given values only: of its
 * quantities' names and values). */
static json_t *inputs_of(const json_t *root, const mf_params *P, char id[65])
{
    json_t *files = mf_params_inputs(P);
    if (!files)
        return NULL;
    size_t n = json_array_size(files);
    const char **h = malloc((n ? n : 1) * sizeof *h);
    if (!h) {
        json_decref(files);
        return NULL;
    }
    for (size_t i = 0; i < n; i++)
        h[i] = json_string_value(json_object_get(json_array_get(files, i), "sha256"));
    qsort(h, n, sizeof *h, cmp_str);
    mf_sha256 s;
    mf_sha256_init(&s);
    const char *mat = mf_params_material(P);
    mf_sha256_update(&s, mat, strlen(mat) + 1);
    for (size_t i = 0; i < n; i++)
        if (i == 0 || strcmp(h[i], h[i - 1]) != 0)
            mf_sha256_update(&s, h[i], strlen(h[i]) + 1);
    if (!n) /* given values only: what they are */
        for (size_t i = 0; i < mf_params_count(P); i++) {
            char *t = json_dumps(json_object_get(json_object_get(root, "quantities"),
                                                 mf_params_name(P, i)),
                                 JSON_SORT_KEYS | JSON_COMPACT);
            const char *nm = mf_params_name(P, i);
            mf_sha256_update(&s, nm, strlen(nm) + 1);
            if (t) /* its value and function, not the time it was written */
                mf_sha256_update(&s, t, strlen(t));
            free(t);
        }
    mf_sha256_final(&s, id);
    free(h);
    return files;
}

int mf_archive_identity(const mf_params *P, char id[65], mf_error *err)
{
    char *text = mf_params_dumps(P);
    json_t *root = text ? json_loads(text, 0, NULL) : NULL;
    json_t *files = root ? inputs_of(root, P, id) : NULL;
    free(text);
    json_decref(root);
    if (!files)
        return mf_fail(err, MF_ENOMEM, "out of memory");
    json_decref(files);
    return MF_OK;
}

/* A double as the database keeps it (exactly), or NULL for none. */
static const char *num(char buf[32], double v)
{
    if (!isfinite(v))
        return NULL;
    snprintf(buf, 32, "%.17g", v);
    return buf;
}

int mf_archive_put_warnings(mf_archive *A, const char *id, const mf_params *P, mf_error *err)
{
    int rc = MF_OK;
    for (size_t q = 0; q < mf_params_count(P) && rc == MF_OK; q++) {
        const char *name = mf_params_name(P, q);
        for (size_t w = 0; w < mf_params_warnings(P, name) && rc == MF_OK; w++) {
            int sev = 0;
            const char *msg = mf_params_warning(P, name, w, &sev);
            char s[8];
            snprintf(s, sizeof s, "%d", sev);
            rc = mf_archive_sql(A, NULL, err, "INSERT INTO mf_warning VALUES ($1, $2, $3, $4)",
                                id, name, s, msg, NULL);
        }
    }
    return rc;
}

/* Inputs: A inside a write transaction, the lot's id, P and its parsed
 * text root.  Writes the lot's quantity, input and warning rows.
 * Returns MF_OK or the database's failure (err). */
static int add_rows(mf_archive *A, const char *id, const mf_params *P, const json_t *root,
                    const json_t *files, mf_error *err)
{
    int rc = MF_OK;
    for (size_t i = 0; i < mf_params_count(P) && rc == MF_OK; i++) {
        const char *name = mf_params_name(P, i);
        const json_t *qj = json_object_get(json_object_get(root, "quantities"), name);
        const json_t *fn = json_object_get(qj, "function");
        char v[32], se[32];
        char *ftext = fn ? json_dumps(fn, JSON_COMPACT | JSON_REAL_PRECISION(17)) : NULL;
        const char *p[7] = {id, name, json_string_value(json_object_get(qj, "unit")),
                            fn ? "1" : "0",
                            fn ? NULL : num(v, json_number_value(json_object_get(qj, "value"))),
                            fn ? NULL : num(se, json_is_number(json_object_get(qj, "stderr"))
                                                    ? json_number_value(json_object_get(qj, "stderr"))
                                                    : NAN),
                            ftext};
        if (fn && !ftext)
            rc = mf_fail(err, MF_ENOMEM, "out of memory");
        else
            rc = A->db->exec(A->db, "INSERT INTO mf_quantity (lot_id, name, unit, is_function, "
                                    "value, stderr, function) VALUES ($1, $2, $3, $4, $5, $6, "
                                    "$7)", 7, p, NULL, err);
        free(ftext);
    }
    if (rc == MF_OK)
        rc = mf_archive_put_warnings(A, id, P, err);
    size_t k;
    json_t *f;
    json_array_foreach(files, k, f)
    {
        if (rc != MF_OK)
            break;
        char rows[32];
        const char *p[4] = {id, json_string_value(json_object_get(f, "path")),
                            json_string_value(json_object_get(f, "sha256")),
                            json_is_integer(json_object_get(f, "rows"))
                                ? (snprintf(rows, sizeof rows, "%lld",
                                            (long long)json_integer_value(json_object_get(f, "rows"))),
                                   rows)
                                : NULL};
        if (!p[1])
            p[1] = "";
        rc = A->db->exec(A->db, "INSERT INTO mf_input VALUES ($1, $2, $3, $4) ON CONFLICT DO "
                                "NOTHING", 4, p, NULL, err);
    }
    return rc;
}

/* Inputs: A, P and what the caller said of the lot.  Records the lot in
 * one write transaction (a lot already on record is left as it is).
 * Returns MF_OK with *doc when asked; MF_EINPUT for a bad date, MF_EIO
 * from the database (the transaction rolled back: nothing written). */
int mf_archive_add(mf_archive *A, const mf_params *P, const json_t *summary,
                   const mf_archive_lot_info *info, json_t **doc, mf_error *err)
{
    static const mf_archive_lot_info none = {0};
    if (!info)
        info = &none;
    if (doc)
        *doc = NULL;
    char *text = mf_params_dumps(P);
    json_t *root = text ? json_loads(text, 0, NULL) : NULL;
    char id[65];
    json_t *files = root ? inputs_of(root, P, id) : NULL;
    if (!files) {
        free(text);
        json_decref(root);
        return mf_fail(err, MF_ENOMEM, "out of memory");
    }
    const char *lot = info->lot ? info->lot : meta_of(files, "lot");
    if (!lot)
        lot = mf_params_batch(P);
    const char *oper = info->operator_name ? info->operator_name : meta_of(files, "operator");
    const char *date = info->date ? info->date : meta_of(files, "date");
    const char *created = json_string_value(json_object_get(root, "created"));
    if (!date)
        date = created;
    int rc = MF_OK;
    if (!date || strlen(date) < 10 || !is_date(date))
        rc = mf_fail(err, MF_EINPUT, "lot %s: date '%s': expected YYYY-MM-DD (--date, or the "
                                     "inputs' 'date' metadata)",
                     lot, date ? date : "");
    char stamp[32];
    mf_time_now(stamp, sizeof stamp);
    char *sum = summary ? json_dumps(summary, JSON_COMPACT | JSON_REAL_PRECISION(17)) : NULL;
    int added = 0;
    const char *status = "accepted";
    char have[16] = "";
    if (rc == MF_OK && (rc = A->db->begin(A->db, err)) == MF_OK) {
        mf_db_rows r = {0};
        rc = mf_archive_sql(A, &r, err, "SELECT status FROM mf_lot WHERE id = $1", id, NULL);
        if (rc == MF_OK && r.nrow) {
            snprintf(have, sizeof have, "%s", mf_db_cell(&r, 0, 0) ? mf_db_cell(&r, 0, 0) : "");
            status = have;
        }
        int exists = rc == MF_OK && r.nrow;
        mf_db_rows_free(&r);
        if (rc == MF_OK && !exists) {
            rc = mf_archive_sql(A, &r, err, "SELECT COALESCE(MAX(seq), 0) + 1 FROM mf_lot",
                                NULL);
            char seq[32];
            snprintf(seq, sizeof seq, "%s", rc == MF_OK && mf_db_cell(&r, 0, 0)
                                                ? mf_db_cell(&r, 0, 0) : "1");
            mf_db_rows_free(&r);
            const char *p[12] = {id, lot, mf_params_material(P), date, seq, stamp,
                                 MF_VERSION, info->source, text, sum, oper, "accepted"};
            if (rc == MF_OK)
                rc = A->db->exec(A->db, "INSERT INTO mf_lot (id, lot, material, tested, seq, "
                                        "added_at, matfit_version, source, params, summary, "
                                        "operator, status) VALUES ($1, $2, $3, $4, $5, $6, $7, "
                                        "$8, $9, $10, $11, $12)", 12, p, NULL, err);
            if (rc == MF_OK)
                rc = add_rows(A, id, P, root, files, err);
            added = 1;
        }
        if (rc == MF_OK && added)
            rc = mf_db_commit(A->db, err);
        else
            mf_db_rollback(A->db);
    }
    if (rc == MF_OK && doc)
        *doc = json_pack("{s:s, s:s, s:b, s:s, s:s, s:I}", "id", id, "lot", lot, "added", added,
                         "status", status, "date", date,
                         "inputs", (json_int_t)json_array_size(files));
    free(sum);
    free(text);
    json_decref(files);
    json_decref(root);
    return rc;
}

int mf_archive_find(mf_archive *A, const char *text, char id[65], mf_error *err)
{
    size_t l = strlen(text);
    int hex = l >= 8 && l <= 64;
    for (size_t k = 0; hex && k < l; k++)
        hex = isxdigit((unsigned char)text[k]) && !isupper((unsigned char)text[k]);
    char pat[80];
    snprintf(pat, sizeof pat, "%s%%", hex ? text : "-");
    mf_db_rows r;
    if (mf_archive_sql(A, &r, err, "SELECT id, lot, tested FROM mf_lot WHERE lot = $1 OR id "
                                   "LIKE $2 ORDER BY tested, seq", text, pat, NULL) != MF_OK)
        return MF_EIO;
    int rc = MF_OK;
    if (r.nrow == 1) {
        snprintf(id, 65, "%s", mf_db_cell(&r, 0, 0));
    } else if (!r.nrow) {
        rc = mf_fail(err, MF_EINPUT, "%s: no lot named '%s' or with an id starting so "
                                     "(matfit archive list shows them)", A->db->where, text);
    } else {
        char list[700] = "";
        size_t used = 0;
        for (size_t i = 0; i < r.nrow && used + 40 < sizeof list; i++)
            used += (size_t)snprintf(list + used, sizeof list - used, "%s%.12s (%s, %s)",
                                     i ? ", " : "", mf_db_cell(&r, i, 0), mf_db_cell(&r, i, 1),
                                     mf_db_cell(&r, i, 2));
        rc = mf_fail(err, MF_EINPUT, "%s: '%s' names %zu lots: %s; give the id", A->db->where,
                     text, r.nrow, list);
    }
    mf_db_rows_free(&r);
    return rc;
}

/* The lot rows of a SELECT of LOT_COLUMNS as list objects. */
#define LOT_COLUMNS                                                                          \
    "l.id, l.lot, l.material, l.tested, l.operator, l.status, l.reason, l.matfit_version, " \
    "l.added_at, (SELECT COUNT(*) FROM mf_quantity q WHERE q.lot_id = l.id), (SELECT "      \
    "COUNT(*) FROM mf_warning w WHERE w.lot_id = l.id), l.source, l.removed_at"

static json_t *str_or_null(const char *s)
{
    return s ? json_string(s) : json_null();
}

static json_t *lot_object(const mf_db_rows *r, size_t i)
{
    static const char *const key[] = {"id", "lot", "material", "date", "operator", "status",
                                      "reason", "matfit_version", "added_at", "quantities",
                                      "warnings", "source", "removed_at"};
    json_t *o = json_object();
    for (size_t j = 0; j < sizeof key / sizeof *key; j++) {
        const char *c = mf_db_cell(r, i, j);
        json_object_set_new(o, key[j], (j == 9 || j == 10) && c ? json_integer(atoll(c))
                                                                : str_or_null(c));
    }
    return o;
}

json_t *mf_archive_list(mf_archive *A, mf_error *err)
{
    mf_db_rows r;
    if (mf_archive_sql(A, &r, err, "SELECT " LOT_COLUMNS " FROM mf_lot l ORDER BY l.material, "
                                   "l.tested, l.seq", NULL) != MF_OK)
        return NULL;
    json_t *a = json_array();
    for (size_t i = 0; i < r.nrow; i++)
        json_array_append_new(a, lot_object(&r, i));
    mf_db_rows_free(&r);
    return a;
}

json_t *mf_archive_show(mf_archive *A, const char *lot, mf_error *err)
{
    char id[65];
    if (mf_archive_find(A, lot, id, err) != MF_OK)
        return NULL;
    mf_db_rows r, q, in, w, ps;
    if (mf_archive_sql(A, &r, err, "SELECT " LOT_COLUMNS " FROM mf_lot l WHERE l.id = $1", id,
                       NULL) != MF_OK)
        return NULL;
    json_t *o = lot_object(&r, 0);
    mf_db_rows_free(&r);
    int rc = mf_archive_sql(A, &q, err, "SELECT name, unit, is_function, value, stderr, "
                                        "function FROM mf_quantity WHERE lot_id = $1 ORDER BY "
                                        "name", id, NULL);
    if (rc == MF_OK)
        rc = mf_archive_sql(A, &in, err, "SELECT path, sha256, nrows FROM mf_input WHERE "
                                         "lot_id = $1 ORDER BY path", id, NULL);
    if (rc == MF_OK)
        rc = mf_archive_sql(A, &w, err, "SELECT quantity, severity, message FROM mf_warning "
                                        "WHERE lot_id = $1 ORDER BY quantity", id, NULL);
    if (rc == MF_OK)
        rc = mf_archive_sql(A, &ps, err, "SELECT summary, params FROM mf_lot WHERE id = $1", id,
                            NULL);
    if (rc != MF_OK) {
        json_decref(o);
        return NULL;
    }
    json_t *qs = json_object(), *ins = json_array(), *ws = json_array();
    for (size_t i = 0; i < q.nrow; i++) {
        json_t *e = json_object();
        json_object_set_new(e, "unit", str_or_null(mf_db_cell(&q, i, 1)));
        if (atoi(mf_db_cell(&q, i, 2))) {
            json_t *f = json_loads(mf_db_cell(&q, i, 5), 0, NULL);
            json_object_set_new(e, "function", f ? f : json_null());
        } else {
            const char *v = mf_db_cell(&q, i, 3), *s = mf_db_cell(&q, i, 4);
            json_object_set_new(e, "value", v ? json_real(strtod(v, NULL)) : json_null());
            json_object_set_new(e, "stderr", s ? json_real(strtod(s, NULL)) : json_null());
        }
        json_object_set_new(qs, mf_db_cell(&q, i, 0), e);
    }
    for (size_t i = 0; i < in.nrow; i++)
        json_array_append_new(ins, json_pack("{s:s, s:s, s:o}", "path", mf_db_cell(&in, i, 0),
                                             "sha256", mf_db_cell(&in, i, 1), "rows",
                                             mf_db_cell(&in, i, 2)
                                                 ? json_integer(atoll(mf_db_cell(&in, i, 2)))
                                                 : json_null()));
    for (size_t i = 0; i < w.nrow; i++)
        json_array_append_new(ws, json_pack("{s:s, s:s, s:s}", "quantity", mf_db_cell(&w, i, 0),
                                            "severity", atoll(mf_db_cell(&w, i, 1)) == MF_SEV_NOTE
                                                            ? "note" : "warning",
                                            "message", mf_db_cell(&w, i, 2)));
    json_t *sum = mf_db_cell(&ps, 0, 0) ? json_loads(mf_db_cell(&ps, 0, 0), 0, NULL) : NULL;
    json_t *par = mf_db_cell(&ps, 0, 1) ? json_loads(mf_db_cell(&ps, 0, 1), 0, NULL) : NULL;
    json_object_set_new(o, "inputs", ins);
    json_object_set_new(o, "quantities", qs);
    json_object_set_new(o, "warnings", ws);
    json_object_set_new(o, "summary", sum ? sum : json_null());
    json_object_set_new(o, "params", par ? par : json_null());
    mf_db_rows_free(&q);
    mf_db_rows_free(&in);
    mf_db_rows_free(&w);
    mf_db_rows_free(&ps);
    return o;
}

int mf_archive_remove(mf_archive *A, const char *lot, const char *reason, mf_error *err)
{
    if (!reason || !*reason)
        return mf_fail(err, MF_EINPUT, "removing lot %s: a reason is required (it is kept "
                                       "with the lot)", lot);
    char id[65], stamp[32];
    if (mf_archive_find(A, lot, id, err) != MF_OK)
        return MF_EINPUT;
    mf_time_now(stamp, sizeof stamp);
    if (A->db->begin(A->db, err) != MF_OK)
        return MF_EIO;
    mf_db_rows r;
    int rc = mf_archive_sql(A, &r, err, "SELECT status, reason FROM mf_lot WHERE id = $1", id,
                            NULL);
    if (rc == MF_OK && mf_db_cell(&r, 0, 0) && strcmp(mf_db_cell(&r, 0, 0), "removed") == 0)
        rc = mf_fail(err, MF_EINPUT, "lot %s (%.12s) is already removed: %s", lot, id,
                     mf_db_cell(&r, 0, 1) ? mf_db_cell(&r, 0, 1) : "");
    mf_db_rows_free(&r);
    if (rc == MF_OK)
        rc = mf_archive_sql(A, NULL, err, "UPDATE mf_lot SET status = 'removed', reason = $1, "
                                          "removed_at = $2 WHERE id = $3", reason, stamp, id,
                            NULL);
    if (rc == MF_OK)
        return mf_db_commit(A->db, err);
    mf_db_rollback(A->db);
    return rc;
}

/* One export row (columns of mf_archive_export). */
static json_t *export_row(const mf_db_rows *r, size_t i, const char *par, double v, double se,
                          const char *unit, const char *var, double lo, double hi)
{
    json_t *row = json_array();
    for (size_t j = 0; j < 7; j++)
        json_array_append_new(row, str_or_null(mf_db_cell(r, i, j)));
    json_array_append_new(row, json_string(par));
    json_array_append_new(row, isfinite(v) ? json_real(v) : json_null());
    json_array_append_new(row, isfinite(se) ? json_real(se) : json_null());
    json_array_append_new(row, str_or_null(unit));
    json_array_append_new(row, str_or_null(var));
    json_array_append_new(row, isfinite(lo) ? json_real(lo) : json_null());
    json_array_append_new(row, isfinite(hi) ? json_real(hi) : json_null());
    return row;
}

json_t *mf_archive_export(mf_archive *A, mf_error *err)
{
    mf_db_rows r;
    if (mf_archive_sql(A, &r, err, "SELECT l.lot, l.id, l.tested, l.operator, l.status, "
                                   "l.material, q.name, q.unit, q.is_function, q.value, "
                                   "q.stderr, q.function FROM mf_lot l JOIN mf_quantity q ON "
                                   "q.lot_id = l.id ORDER BY l.material, l.tested, l.seq, q.name",
                       NULL) != MF_OK)
        return NULL;
    json_t *rows = json_array();
    for (size_t i = 0; i < r.nrow; i++) {
        const char *unit = mf_db_cell(&r, i, 7);
        if (!atoi(mf_db_cell(&r, i, 8))) {
            const char *v = mf_db_cell(&r, i, 9), *s = mf_db_cell(&r, i, 10);
            json_array_append_new(rows, export_row(&r, i, "", v ? strtod(v, NULL) : NAN,
                                                   s ? strtod(s, NULL) : NAN, unit, NULL, NAN,
                                                   NAN));
            continue;
        }
        json_t *f = json_loads(mf_db_cell(&r, i, 11) ? mf_db_cell(&r, i, 11) : "", 0, NULL);
        const char *var = json_string_value(json_object_get(f, "variable"));
        const json_t *range = json_object_get(f, "range");
        double lo = json_number_value(json_array_get(range, 0)),
               hi = json_number_value(json_array_get(range, 1));
        const char *pn;
        json_t *p;
        json_object_foreach(json_object_get(f, "parameters"), pn, p)
        {
            const json_t *se = json_object_get(p, "stderr");
            json_array_append_new(rows, export_row(&r, i, pn,
                                                   json_number_value(json_object_get(p, "value")),
                                                   json_is_number(se) ? json_number_value(se)
                                                                      : NAN,
                                                   json_string_value(json_object_get(p, "unit")),
                                                   var, json_array_size(range) == 2 ? lo : NAN,
                                                   json_array_size(range) == 2 ? hi : NAN));
        }
        json_decref(f);
    }
    mf_db_rows_free(&r);
    return json_pack("{s:[ssssssssssssss], s:o}", "columns", "lot", "id", "date", "operator",
                     "status", "material", "quantity", "parameter", "value", "stderr", "unit",
                     "variable", "range_lo", "range_hi", "rows", rows);
}

/* The numbers of a report object o into the summary entry e. */
static void numbers_of(const json_t *o, json_t *e)
{
    const char *k;
    json_t *v;
    json_object_foreach((json_t *)o, k, v)
        if (json_is_number(v))
            json_object_set(e, k, v);
}

/* A batch folder's fits' summary statistics: {report: {key: number}} for
 * each *.json beside params.json (its top-level numbers and those of its
 * "summary" object); reports that do not read are left out. */
static json_t *summary_of(const char *dir)
{
    json_t *sum = json_object();
    DIR *d = opendir(dir);
    if (!d)
        return sum;
    struct dirent *de;
    while ((de = readdir(d))) {
        size_t l = strlen(de->d_name);
        if (de->d_name[0] == '.' || l < 6 || strcmp(de->d_name + l - 5, ".json") != 0 ||
            strcmp(de->d_name, "params.json") == 0)
            continue;
        char p[4200];
        snprintf(p, sizeof p, "%s/%s", dir, de->d_name);
        json_t *r = json_load_file(p, 0, NULL);
        if (!json_is_object(r)) {
            json_decref(r);
            continue;
        }
        json_t *e = json_object();
        numbers_of(r, e);
        if (json_is_object(json_object_get(r, "summary")))
            numbers_of(json_object_get(r, "summary"), e);
        if (json_object_size(e)) {
            char key[256];
            snprintf(key, sizeof key, "%.*s", (int)(l - 5), de->d_name);
            json_object_set(sum, key, e);
        }
        json_decref(e);
        json_decref(r);
    }
    closedir(d);
    return sum;
}

int mf_archive_add_path(mf_archive *A, const char *path, const mf_archive_lot_info *info,
                        json_t **doc, mf_error *err)
{
    struct stat st;
    if (stat(path, &st) != 0)
        return mf_fail(err, MF_EINPUT, "%s: no such batch folder or parameter file", path);
    int dir = S_ISDIR(st.st_mode);
    char pf[4200];
    snprintf(pf, sizeof pf, dir ? "%s/params.json" : "%s", path);
    mf_params *P = NULL;
    if (dir && stat(pf, &st) != 0)
        return mf_fail(err, MF_EINPUT, "%s: a batch folder has a params.json (matfit batch "
                                       "writes it); none here", path);
    if (mf_params_read(pf, &P, err) != MF_OK)
        return MF_EINPUT;
    mf_archive_lot_info in = info ? *info : (mf_archive_lot_info){0};
    if (!in.source)
        in.source = path;
    json_t *sum = dir ? summary_of(path) : NULL;
    int rc = mf_archive_add(A, P, sum, &in, doc, err);
    json_decref(sum);
    mf_params_free(P);
    return rc;
}
