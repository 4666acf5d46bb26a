/* A quantity across the archive's lots (include/matfit/archive.h): the
 * control chart of its lot-to-lot series, and a new lot judged against
 * the process that series describes. */
#include "internal.h"

#include <stdio.h>
#include <gsl/gsl_cdf.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* The lots of one material in test order, each with its parameter file
 * read back (removed lots too: the chart lists them apart). */
struct history {
    size_t n;
    mf_db_rows rows; /* id, lot, tested, status, reason */
    mf_params **P;
};

static void history_free(struct history *h)
{
    for (size_t i = 0; h->P && i < h->n; i++)
        mf_params_free(h->P[i]);
    free(h->P);
    mf_db_rows_free(&h->rows);
}

/* The material to chart: the one given, else the archive's only one. */
static int material_of(mf_archive *A, const char *given, char out[128], mf_error *err)
{
    if (given) {
        snprintf(out, 128, "%s", given);
        return MF_OK;
    }
    mf_db_rows r;
    if (mf_archive_sql(A, &r, err, "SELECT DISTINCT material FROM mf_lot ORDER BY material",
                       NULL) != MF_OK)
        return MF_EIO;
    int rc = MF_OK;
    if (r.nrow == 1) {
        snprintf(out, 128, "%s", mf_db_cell(&r, 0, 0));
    } else if (!r.nrow) {
        rc = mf_fail(err, MF_EINPUT, "%s: the archive holds no lot", A->db->where);
    } else {
        char list[400] = "";
        size_t u = 0;
        for (size_t i = 0; i < r.nrow && u + 40 < sizeof list; i++)
            u += (size_t)snprintf(list + u, sizeof list - u, "%s%s", i ? ", " : "",
                                  mf_db_cell(&r, i, 0));
        rc = mf_fail(err, MF_EINPUT, "%s: the archive holds %zu materials (%s): --material "
                                     "names one", A->db->where, r.nrow, list);
    }
    mf_db_rows_free(&r);
    return rc;
}

/* Inputs: A, the material, the id of a lot to leave out (NULL: none).
 * Fills h with the material's lots; MF_EIO from the database, MF_EINPUT
 * for a lot whose stored file no longer reads (err names it). */
static int history_load(mf_archive *A, const char *material, const char *skip,
                        struct history *h, mf_error *err)
{
    memset(h, 0, sizeof *h);
    mf_db_rows r;
    if (mf_archive_sql(A, &r, err, "SELECT id, lot, tested, status, reason, params FROM mf_lot "
                                   "WHERE material = $1 AND id <> $2 ORDER BY tested, seq",
                       material, skip ? skip : "", NULL) != MF_OK)
        return MF_EIO;
    h->P = calloc(r.nrow ? r.nrow : 1, sizeof *h->P);
    if (!h->P) {
        mf_db_rows_free(&r);
        return mf_fail(err, MF_ENOMEM, "out of memory");
    }
    h->rows = r;
    h->n = r.nrow;
    for (size_t i = 0; i < h->n; i++) {
        const char *t = mf_db_cell(&r, i, 5);
        char name[100];
        snprintf(name, sizeof name, "%s: lot %.12s", A->db->where, mf_db_cell(&r, i, 0));
        if (mf_params_parse(name, t ? t : "", t ? strlen(t) : 0, &h->P[i], err) != MF_OK) {
            history_free(h);
            return MF_EINPUT;
        }
    }
    return MF_OK;
}

static int removed(const struct history *h, size_t i)
{
    const char *s = mf_db_cell(&h->rows, i, 3);
    return s && strcmp(s, "removed") == 0;
}

/* Lot i's value of the quantity at x: MF_OK with *v, *se; otherwise a
 * note (the lot has no such quantity, or its function was not fitted
 * over x) and MF_EINPUT. */
static int value_of(const struct history *h, size_t i, const char *q, double x, double *v,
                    double *se, char note[160])
{
    int outside = 0;
    mf_error e = {0};
    *v = *se = NAN;
    if (!mf_params_has(h->P[i], q)) {
        snprintf(note, 160, "no %s", q);
        return MF_EINPUT;
    }
    if (mf_params_eval(h->P[i], q, x, v, se, &outside, &e) != MF_OK) {
        snprintf(note, 160, "%s", e.msg);
        return MF_EINPUT;
    }
    if (outside) {
        snprintf(note, 160, "its %s was fitted over another range", q);
        *v = *se = NAN;
        return MF_EINPUT;
    }
    return MF_OK;
}

static json_t *num_or_null(double v)
{
    return isfinite(v) ? json_real(v) : json_null();
}

static json_t *rules_array(unsigned m)
{
    json_t *a = json_array();
    for (int k = 1; k <= 8; k++)
        if (m & (1u << (k - 1)))
            json_array_append_new(a, json_integer(k));
    return a;
}

/* The chart's located change as JSON, lot names from h's charted rows. */
static json_t *change_json(const mf_spc *s, const struct history *h, const size_t *idx)
{
    if (s->change == MF_SPC_STEP)
        return json_pack("{s:s, s:s, s:s, s:o, s:o, s:f}", "kind", "step", "at_lot",
                         mf_db_cell(&h->rows, idx[s->step_at], 1), "at_date",
                         mf_db_cell(&h->rows, idx[s->step_at], 2), "size", num_or_null(s->step),
                         "size_stderr", num_or_null(s->step_se), "delta_bic", s->delta_bic);
    if (s->change == MF_SPC_TREND)
        return json_pack("{s:s, s:o, s:o, s:f}", "kind", "trend", "per_lot",
                         num_or_null(s->slope), "per_lot_stderr", num_or_null(s->slope_se),
                         "delta_bic", s->delta_bic);
    return json_pack("{s:s}", "kind", "none");
}

/* A lot not in the archive appended to a chart (the batch report's
 * "this lot"): judged against the history, never setting its limits. */
struct extra {
    const mf_params *P;
    const char *id, *name;
};

/* Inputs: A and its loaded history h of material mat; the quantity (a
 * function's at x when has_x); the rules; e (may be NULL) a lot to
 * append.  Returns the chart's document (include/matfit/archive.h) or
 * NULL with err: no such quantity in any lot, a function without x, fewer
 * than MF_SPC_MIN_LOTS charted lots. */
static json_t *chart(mf_archive *A, const struct history *h, const char *mat,
                     const char *quantity, int has_x, double x, unsigned rules,
                     const struct extra *e, mf_error *err)
{
    /* the quantity's kind and unit from the first lot that has it */
    mf_quantity q = {0};
    int found = 0;
    for (size_t i = 0; i < h->n && !found; i++)
        found = mf_params_get(h->P[i], quantity, &q, NULL) == MF_OK;
    if (!found || (q.is_function && !has_x)) {
        if (!found) {
            /* the names there are, from the latest lot */
            char names[600] = "";
            size_t u = 0;
            const mf_params *L = h->n ? h->P[h->n - 1] : NULL;
            for (size_t i = 0; L && i < mf_params_count(L) && u + 40 < sizeof names; i++)
                u += (size_t)snprintf(names + u, sizeof names - u, "%s%s", i ? ", " : "",
                                      mf_params_name(L, i));
            mf_fail(err, MF_EINPUT, "%s: no lot of %s has a quantity '%s'%s%s%s", A->db->where,
                    mat, quantity, u ? " (the latest has: " : "", names, u ? ")" : "");
        }
        else
            mf_fail(err, MF_EINPUT, "%s is a function of %s (fitted over %g to %g): --at "
                                    "gives the point to chart", quantity, q.fn.variable,
                    q.fn.range[0], q.fn.range[1]);
        return NULL;
    }
    double *v = malloc((h->n + 2) * sizeof *v), *se = malloc((h->n + 2) * sizeof *se);
    size_t *idx = malloc((h->n + 2) * sizeof *idx), m = 0;
    int *acc = malloc((h->n + 2) * sizeof *acc);
    char (*note)[160] = calloc(h->n + 2, sizeof *note);
    mf_spc *s = NULL;
    json_t *doc = NULL;
    if (!v || !se || !idx || !note || !acc) {
        mf_fail(err, MF_ENOMEM, "out of memory");
        goto done;
    }
    for (size_t i = 0; i < h->n; i++)
        if (!removed(h, i) && value_of(h, i, quantity, x, &v[m], &se[m], note[i]) == MF_OK) {
            acc[m] = 1;
            idx[m++] = i;
        }
    /* the appended lot: its value at x, charted, not a judge */
    int extra = 0;
    if (e && mf_params_has(e->P, quantity) &&
        mf_params_eval(e->P, quantity, x, &v[m], &se[m], NULL, NULL) == MF_OK) {
        acc[m] = 0;
        idx[m++] = h->n;
        extra = 1;
    }
    if (!(s = mf_spc_alloc(m))) {
        mf_fail(err, MF_ENOMEM, "out of memory");
        goto done;
    }
    if (mf_spc_fit(s, v, se, acc, rules, err) != MF_OK) {
        mf_error_at(err, quantity);
        goto done;
    }
    json_t *lots = json_array(), *rem = json_array(), *ooc = json_array();
    for (size_t i = 0, k = 0; i < h->n + (size_t)extra; i++) {
        int mine = i == h->n;
        const char *id = mine ? e->id : mf_db_cell(&h->rows, i, 0),
                   *name = mine ? e->name : mf_db_cell(&h->rows, i, 1),
                   *date = mine ? "" : mf_db_cell(&h->rows, i, 2);
        if (!mine && removed(h, i)) {
            const char *why = mf_db_cell(&h->rows, i, 4);
            json_array_append_new(rem, json_pack("{s:s, s:s, s:s, s:s}", "id", id, "lot", name,
                                                 "date", date, "reason", why ? why : ""));
            continue;
        }
        if (k < m && idx[k] == i) {
            json_t *o = json_pack("{s:s, s:s, s:s, s:o, s:o, s:o, s:f, s:f, s:b, s:o}", "id",
                                  id, "lot", name, "date", date, "value", num_or_null(v[k]),
                                  "stderr", num_or_null(se[k]), "z", num_or_null(s->z[k]),
                                  "lcl", s->lcl[k], "ucl", s->ucl[k], "used", s->used[k],
                                  "rules", rules_array(s->fired[k]));
            if (mine)
                json_object_set_new(o, "this", json_true());
            json_array_append_new(lots, o);
            if (s->fired[k])
                json_array_append_new(ooc, json_pack("{s:s, s:s, s:o}", "lot", name, "date",
                                                     date, "rules", rules_array(s->fired[k])));
            k++;
        } else if (!mine) {
            json_array_append_new(lots, json_pack("{s:s, s:s, s:s, s:n, s:s}", "id", id, "lot",
                                                  name, "date", date, "value", "note", note[i]));
        }
    }
    doc = json_pack("{s:s, s:o, s:s, s:s, s:s, s:o, s:f, s:f, s:f, s:f, s:o, s:o, s:o, s:I, "
                    "s:I, s:o, s:o, s:o}",
                    "quantity", quantity, "at", has_x && q.is_function ? json_real(x) : json_null(),
                    "variable", q.is_function ? q.fn.variable : "", "unit", q.unit,
                    "material", mat, "lots", lots, "centre", s->centre, "centre_stderr",
                    s->centre_se, "tau", s->tau, "tau_limit", s->tau_limit, "within",
                    num_or_null(s->within), "rules",
                    rules_array(s->rules), "false_alarm", num_or_null(s->false_alarm),
                    "charted", (json_int_t)m, "used", (json_int_t)s->nused, "change",
                    change_json(s, h, idx), "removed", rem, "out_of_control", ooc);
done:
    mf_spc_free(s);
    free(v);
    free(se);
    free(idx);
    free(acc);
    free(note);
    return doc;
}

json_t *mf_archive_trend(mf_archive *A, const char *quantity, int has_x, double x,
                         const char *material, unsigned rules, mf_error *err)
{
    char mat[128];
    struct history h;
    if (material_of(A, material, mat, err) != MF_OK ||
        history_load(A, mat, NULL, &h, err) != MF_OK)
        return NULL;
    json_t *doc = chart(A, &h, mat, quantity, has_x, x, rules, NULL, err);
    history_free(&h);
    return doc;
}

json_t *mf_archive_place(mf_archive *A, const mf_params *N, const char *name, unsigned rules,
                         mf_error *err)
{
    struct history h;
    char id[65];
    if (mf_archive_identity(N, id, err) != MF_OK ||
        history_load(A, mf_params_material(N), id, &h, err) != MF_OK)
        return NULL;
    struct extra e = {N, id, name ? name : mf_params_batch(N)};
    json_t *charts = json_array(), *skipped = json_array();
    for (size_t i = 0; i < mf_params_count(N); i++) {
        const char *qn = mf_params_name(N, i);
        mf_quantity q;
        if (mf_params_get(N, qn, &q, NULL) != MF_OK)
            continue;
        /* a function at room temperature where it was fitted there (E at
         * 25 degC, rho(25)), else at the middle of its range */
        double x = NAN;
        if (q.is_function)
            x = strcmp(q.fn.variable, "temperature_C") == 0 && q.fn.range[0] <= 25 &&
                        q.fn.range[1] >= 25
                    ? 25
                    : 0.5 * (q.fn.range[0] + q.fn.range[1]);
        mf_error e2 = {0};
        json_t *c = chart(A, &h, mf_params_material(N), qn, q.is_function, x,
                          rules | MF_SPC_NO_RATE, &e, &e2);
        if (c)
            json_array_append_new(charts, c);
        else
            json_array_append_new(skipped, json_pack("{s:s, s:s}", "quantity", qn, "reason",
                                                     e2.msg));
    }
    history_free(&h);
    return json_pack("{s:s, s:s, s:I, s:o, s:o}", "id", id, "lot", e.name, "lots",
                     (json_int_t)h.n, "charts", charts, "skipped", skipped);
}

/* The points a new lot's quantity is judged at: a scalar's one, a
 * function's five across its fitted range (ends and quarters). */
static size_t points_of(const mf_quantity *q, double at[5])
{
    if (!q->is_function) {
        at[0] = NAN;
        return 1;
    }
    for (int k = 0; k < 5; k++)
        at[k] = q->fn.range[0] + (q->fn.range[1] - q->fn.range[0]) * k / 4.0;
    at[4] = q->fn.range[1]; /* the end itself, not past it by a rounding */
    return 5;
}

/* The gate's scratch and tallies over one pass of the new lot. */
/* A row of the gate waiting for rule 1's limit, which depends on how
 * many quantities are judged: its chart, the new lot's standard error
 * and the run rules that fired. */
struct pending {
    mf_spc *s;
    double nse;
    unsigned fired;
};

/* The gate's scratch and tallies over the new lot. */
struct gate {
    const struct history *h;
    unsigned rules;
    double *v, *se, *z;   /* h->n + 1 each */
    json_t *rows, *unjudged;
    struct pending *p;    /* [rows' size], grown */
    size_t cap, nq;
};

/* Inputs: the gate g, the new lot's value nv +- nse of quantity name at
 * x.  Appends the row for the gate's document (its z and the run rules
 * at the new lot appended to the series; rule 1 and the limits wait for
 * gate_finish), or the reason it cannot be judged to g->unjudged.
 * Returns 1 when a row was added, 0 otherwise (-1: out of memory). */
static int judge(struct gate *g, const char *name, const char *unit, double x, double nv,
                 double nse)
{
    const struct history *h = g->h;
    size_t m = 0, nnote = 0;
    char note[160] = "", last[160] = "";
    for (size_t i = 0; i < h->n; i++) {
        if (removed(h, i))
            continue;
        if (value_of(h, i, name, x, &g->v[m], &g->se[m], note) == MF_OK)
            m++;
        else
            nnote++, memcpy(last, note, sizeof last);
    }
    mf_spc *s = mf_spc_alloc(m);
    mf_error e = {0};
    if (s && m < MF_SPC_MIN_LOTS && nnote)
        mf_fail(&e, MF_EINPUT, "%zu lot%s with a value (control limits need %d); %zu without "
                               "(%s)", m, m == 1 ? "" : "s", MF_SPC_MIN_LOTS, nnote, last);
    if (!s || (m < MF_SPC_MIN_LOTS && nnote) ||
        mf_spc_fit(s, g->v, g->se, NULL, g->rules | MF_SPC_NO_RATE, &e) != MF_OK) {
        json_array_append_new(g->unjudged, json_pack("{s:s, s:o, s:s}", "quantity", name, "at",
                                                     num_or_null(x), "reason",
                                                     s ? e.msg : "out of memory"));
        mf_spc_free(s);
        return 0;
    }
    size_t n = json_array_size(g->rows);
    if (n == g->cap) {
        size_t cap = g->cap ? 2 * g->cap : 32;
        struct pending *p = realloc(g->p, cap * sizeof *p);
        if (!p) {
            mf_spc_free(s);
            return -1;
        }
        g->p = p, g->cap = cap;
    }
    memcpy(g->z, s->z, m * sizeof *g->z);
    g->z[m] = mf_spc_z(s, nv, nse);
    json_t *row = json_pack("{s:s, s:o, s:f, s:o, s:s, s:f, s:f, s:o, s:I}", "quantity", name,
                            "at", num_or_null(x), "value", nv, "stderr", num_or_null(nse),
                            "unit", unit, "centre", s->centre, "tau", s->tau, "z",
                            num_or_null(g->z[m]), "lots", (json_int_t)m);
    if (json_array_append_new(g->rows, row) != 0) { /* a row and its chart, or neither */
        mf_spc_free(s);
        return -1;
    }
    g->p[n] = (struct pending){s, nse, mf_spc_rules_at(g->z, m + 1, m, g->rules & ~MF_SPC_RULE1)};
    return 1;
}

/* Rule 1 at zlim and each row's limits and result, its chart freed;
 * returns how many rows a rule fired at. */
static size_t gate_finish(struct gate *g, double zlim)
{
    size_t bad = 0, i;
    json_t *row;
    json_array_foreach(g->rows, i, row)
    {
        struct pending *p = &g->p[i];
        unsigned fired = p->fired;
        if ((g->rules & MF_SPC_RULE1) &&
            fabs(json_number_value(json_object_get(row, "z"))) > zlim)
            fired |= MF_SPC_RULE1;
        double hw = mf_spc_halfwidth(p->s, p->nse, zlim);
        json_object_set_new(row, "lcl", json_real(p->s->centre - hw));
        json_object_set_new(row, "ucl", json_real(p->s->centre + hw));
        json_object_set_new(row, "rules", rules_array(fired));
        json_object_set_new(row, "result", json_string(fired ? "OUT OF CONTROL" : "in control"));
        mf_spc_free(p->s);
        p->s = NULL;
        bad += fired != 0;
    }
    return bad;
}

/* The gate over the new lot's quantities: each judged at its points;
 * g->nq counts the quantities judged (a function once).  MF_ENOMEM. */
static int gate_pass(struct gate *g, const mf_params *N)
{
    for (size_t i = 0; i < mf_params_count(N); i++) {
        const char *name = mf_params_name(N, i);
        mf_quantity q;
        if (mf_params_get(N, name, &q, NULL) != MF_OK)
            continue;
        double at[5];
        size_t np = points_of(&q, at);
        int any = 0;
        for (size_t k = 0; k < np; k++) {
            double nv;
            if (mf_quantity_eval(&q, at[k], &nv, NULL) != MF_OK)
                continue;
            double nse = q.is_function ? mf_quantity_eval_se(&q, at[k]) : q.se;
            int r = judge(g, name, q.unit, at[k], nv, nse);
            if (r < 0)
                return MF_ENOMEM;
            any |= r;
        }
        g->nq += any != 0;
    }
    return MF_OK;
}

json_t *mf_archive_check(mf_archive *A, const mf_params *N, const char *new_name,
                         unsigned rules, mf_error *err)
{
    struct history h;
    char id[65];
    /* a lot already recorded is not its own history */
    if (mf_archive_identity(N, id, err) != MF_OK ||
        history_load(A, mf_params_material(N), id, &h, err) != MF_OK)
        return NULL;
    struct gate g = {&h, rules, malloc((h.n + 2) * sizeof *g.v),
                     malloc((h.n + 2) * sizeof *g.se), malloc((h.n + 2) * sizeof *g.z),
                     json_array(), json_array(), NULL, 0, 0};
    json_t *doc = NULL;
    if (!g.v || !g.se || !g.z || !g.rows || !g.unjudged || gate_pass(&g, N) != MF_OK) {
        mf_fail(err, MF_ENOMEM, "out of memory");
        goto done;
    }
    /* rule 1 at a limit that holds the gate's false alarms over all its
     * quantities to rule 1's 0.27 % (Bonferroni; a function's five points
     * count as one quantity, being one fit) */
    double zlim = g.nq ? gsl_cdf_ugaussian_Qinv(MF_SPC_RULE1_ALPHA / (2.0 * (double)g.nq)) : 3;
    size_t bad = gate_finish(&g, zlim);
    int judged = json_array_size(g.rows) > 0;
    doc = json_pack("{s:s, s:s, s:s, s:I, s:O, s:O, s:I, s:b, s:o, s:I, s:f}", "new",
                    new_name ? new_name : "", "archive", A->db->where, "material",
                    mf_params_material(N), "lots", (json_int_t)h.n, "rows", g.rows, "unjudged",
                    g.unjudged, "out_of_control", (json_int_t)bad, "pass", judged && !bad,
                    "rules", rules_array(rules), "quantities", (json_int_t)g.nq, "z_limit",
                    zlim);
    if (!judged)
        json_object_set_new(doc, "reason",
                            json_string("no quantity has a history to be judged against"));
done:
    for (size_t i = 0; g.p && i < json_array_size(g.rows); i++)
        mf_spc_free(g.p[i].s); /* what gate_finish did not reach (NULL: freed) */
    free(g.p);
    json_decref(g.rows);
    json_decref(g.unjudged);
    free(g.v);
    free(g.se);
    free(g.z);
    history_free(&h);
    return doc;
}
