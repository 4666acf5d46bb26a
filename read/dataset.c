/* The contract reader: docs/FORMATS.md, contract v1, and the dataset every
 * reader builds.
 *
 * The reader takes the file in pieces of whole lines (all of it at once
 * from memory; a large file 256 KB at a time, read/import.c), so a file is
 * never whole in memory beside its numbers.  The metadata block is parsed
 * by hand, quoted rows through libcsv, and a plain row of numbers in one
 * pass over its bytes (fast_row, the hot loop; read/number.c converts).
 * Only the columns the kind knows are stored; extra columns are ignored as
 * the contract says.  Each data row keeps its source line (as an offset
 * while rows are consecutive lines) so that a fit can name the line of a
 * bad value long after reading.  The importer (read/import.c)
 * builds datasets from exports through the hooks at the end of this file.
 */
#define _GNU_SOURCE /* strdup, strncasecmp */
#include "matfit/dataset.h"
#include "matfit/sha256.h"

#include <csv.h>
#include <assert.h>
#include <ctype.h>
#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdint.h>
#include <sys/stat.h>
#include <stdlib.h>
#include <string.h>

#include "matfit/bigalloc.h"
#include "matfit/slurp.h"
#include "matfit/stats.h"
#include "internal.h"

/* ---- the kinds of the contract -------------------------------------- */

/* Entries in `req_keys` and `req_cols` are alternatives separated by '|';
 * in `req_cols` an alternative may need several columns joined by '+'. */
struct kind_spec {
    const char *name;
    const char *req_keys[4];
    const char *num_keys[8];  /* keys that, when present, must be numbers */
    const char *enum_keys[3]; /* "key=a|b": allowed values */
    const char *req_cols[3];
    const char *opt_cols[4];
    size_t min_rows;
};

static const struct kind_spec kinds[] = {
    {"tensile",
     {"temperature_C"},
     {"temperature_C", "width_mm", "thickness_mm", "gauge_length_mm",
      "rate_mm_per_min"},
     {NULL},
     {"strain+stress_MPa|extension_mm+force_N"},
     {"time_s"},
     5},
    {"dsc",
     {"mass_mg", "rate_C_per_min"},
     {"mass_mg", "rate_C_per_min"},
     {"exo=up|down"},
     {"temperature_C", "heat_flow_mW"},
     {"time_s"},
     20},
    {"tma",
     {"initial_height_mm"},
     {"initial_height_mm", "rate_C_per_min"},
     {NULL},
     {"temperature_C", "dimension_change_um"},
     {"time_s"},
     8},
    {"resistance",
     {"length_mm", "width_mm", "thickness_mm"},
     {"length_mm", "width_mm", "thickness_mm"},
     {NULL},
     {"temperature_C", "resistance_ohm"},
     {"time_s"},
     4},
    {"uniaxial",
     {NULL},
     {NULL},
     {"mode=uniaxial|equibiaxial|planar", "to_break=yes|no"},
     {"stretch+nominal_stress_MPa|strain+stress_MPa"},
     {"time_s"},
     3},
    {"joule",
     {"length_mm", "width_mm", "thickness_mm", "density_kg_m3|mass_g"},
     {"length_mm", "width_mm", "thickness_mm", "density_kg_m3", "mass_g",
      "ambient_C"},
     {"drive=current|voltage"},
     {"time_s", "current_A|power_W", "temperature_C"},
     {"voltage_V", "power_W"},
     10},
    {"bending",
     {NULL},
     {"hinges"},
     {NULL},
     {"pressure_psi|pressure_kPa", "active",
      "joint1_deg"},
     {"joint2_deg", "joint3_deg"},
     1},
    /* an actuator's hinge under a voltage step: the IR reading of its
     * encapsulation and the current (docs/FORMATS.md; matfit calibrate) */
    {"actuator_heating",
     {"ambient_C"},
     {"ambient_C", "hinge"},
     {"drive=voltage"},
     {"time_s", "voltage_V", "current_A"},
     {"temperature_C"},
     10},
};
#define NKINDS (sizeof kinds / sizeof kinds[0])

/* `ambient_C` is required for joule: listed separately so the table above
 * stays within its fixed widths. */
static const char *joule_extra_req = "ambient_C";

/* Conversions between the unit alternatives the contract allows:
 * canonical = scale * alternative + offset. */
static const struct alias {
    const char *canonical, *alternative;
    double scale, offset;
} aliases[] = {
    {"stretch", "strain", 1.0, 1.0},
    {"strain", "stretch", 1.0, -1.0},
    {"nominal_stress_MPa", "stress_MPa", 1.0, 0.0},
    {"stress_MPa", "nominal_stress_MPa", 1.0, 0.0},
    {"pressure_psi", "pressure_kPa", 1.0 / 6.894757293168361, 0.0},
    {"pressure_kPa", "pressure_psi", 6.894757293168361, 0.0},
};
#define NALIASES (sizeof aliases / sizeof aliases[0])

size_t mf_kind_count(void) { return NKINDS; }
const char *mf_kind_name(size_t i) { return i < NKINDS ? kinds[i].name : NULL; }

static const struct kind_spec *find_kind(const char *name)
{
    for (size_t i = 0; i < NKINDS; i++)
        if (strcmp(kinds[i].name, name) == 0)
            return &kinds[i];
    return NULL;
}

int mf_kind_known(const char *kind) { return kind && find_kind(kind) != NULL; }

/* ---- the dataset ---------------------------------------------------- */

struct column {
    char *name;
    int read;      /* stored as numbers */
    double *v;     /* rows values when read */
};

struct meta {
    char *key, *value;
    long line;
};

struct derived {
    char *name;
    double *v;
};

struct mf_dataset {
    char *path;
    char sha256[65]; /* of the file, once asked (mf_dataset_sha256), else "" */
    char *kind;
    struct meta *meta;
    size_t nmeta, capmeta;
    struct column *cols;
    size_t ncols;
    long header_line;
    /* row i's source line: row_line[i], or line0 + line_step * i while the
     * rows are consecutive lines (a file without blank lines among its rows,
     * the common case, keeps no array) */
    long *row_line;
    long line0, line_step;
    size_t nrows, caprows;
    struct derived *der;
    size_t nder;
    struct mf_source_owned *src; /* how an export was read, or NULL */
    int reversed;                /* rows in reverse recording order (a cooling
                                  * scan read low to high) */
};

void mf_dataset_free(mf_dataset *ds)
{
    if (!ds)
        return;
    free(ds->path);
    free(ds->kind);
    for (size_t i = 0; i < ds->nmeta; i++) {
        free(ds->meta[i].key);
        free(ds->meta[i].value);
    }
    free(ds->meta);
    for (size_t j = 0; j < ds->ncols; j++) {
        free(ds->cols[j].name);
        free(ds->cols[j].v);
    }
    free(ds->cols);
    free(ds->row_line);
    for (size_t i = 0; i < ds->nder; i++) {
        free(ds->der[i].name);
        free(ds->der[i].v);
    }
    free(ds->der);
    mf_source_free(ds->src);
    free(ds);
}

const char *mf_dataset_path(const mf_dataset *ds) { return ds->path; }
const char *mf_dataset_kind(const mf_dataset *ds) { return ds->kind; }
size_t mf_dataset_rows(const mf_dataset *ds) { return ds->nrows; }
long mf_dataset_header_line(const mf_dataset *ds) { return ds->header_line; }
long mf_dataset_row_line(const mf_dataset *ds, size_t i)
{
    return i >= ds->nrows ? -1
           : ds->row_line ? ds->row_line[i]
                          : ds->line0 + ds->line_step * (long)i;
}
size_t mf_dataset_ncols(const mf_dataset *ds) { return ds->ncols; }
const char *mf_dataset_colname(const mf_dataset *ds, size_t j)
{
    return j < ds->ncols ? ds->cols[j].name : NULL;
}
int mf_dataset_col_is_read(const mf_dataset *ds, size_t j)
{
    return j < ds->ncols && ds->cols[j].read;
}
size_t mf_dataset_nmeta(const mf_dataset *ds) { return ds->nmeta; }
const char *mf_dataset_meta_key(const mf_dataset *ds, size_t i)
{
    return i < ds->nmeta ? ds->meta[i].key : NULL;
}
const char *mf_dataset_meta_value(const mf_dataset *ds, size_t i)
{
    return i < ds->nmeta ? ds->meta[i].value : NULL;
}
long mf_dataset_meta_line(const mf_dataset *ds, size_t i)
{
    return i < ds->nmeta ? ds->meta[i].line : -1;
}

static const struct meta *find_meta(const mf_dataset *ds, const char *key)
{
    for (size_t i = 0; i < ds->nmeta; i++)
        if (strcmp(ds->meta[i].key, key) == 0)
            return &ds->meta[i];
    return NULL;
}

const char *mf_dataset_meta_string(const mf_dataset *ds, const char *key)
{
    const struct meta *m = find_meta(ds, key);
    return m ? m->value : NULL;
}

static int meta_number(const mf_dataset *ds, const struct meta *m, double *out,
                       mf_error *err)
{
    int rc = mf_number_parse(m->value, strlen(m->value), out);
    if (rc == -2)
        return mf_fail(err, MF_EINPUT,
                       "%s:%ld: metadata '%s' = '%s' is not finite; expected a "
                       "finite number",
                       ds->path, m->line, m->key, m->value);
    if (rc != 0)
        return mf_fail(err, MF_EINPUT,
                       "%s:%ld: metadata '%s' = '%s': expected a number "
                       "(digits with '.' as decimal mark)",
                       ds->path, m->line, m->key, m->value);
    return MF_OK;
}

int mf_dataset_meta_number(const mf_dataset *ds, const char *key, double *out,
                           mf_error *err)
{
    const struct meta *m = find_meta(ds, key);
    if (!m)
        return mf_fail(err, MF_EINPUT,
                       "%s:1: metadata key '%s' is missing; expected a line "
                       "'# %s = NUMBER' before the header",
                       ds->path, key, key);
    return meta_number(ds, m, out, err);
}

int mf_dataset_meta_number_or(const mf_dataset *ds, const char *key,
                              double dflt, double *out, mf_error *err)
{
    const struct meta *m = find_meta(ds, key);
    if (!m) {
        *out = dflt;
        return MF_OK;
    }
    return meta_number(ds, m, out, err);
}

static const struct column *find_col(const mf_dataset *ds, const char *name)
{
    for (size_t j = 0; j < ds->ncols; j++)
        if (ds->cols[j].read && strcmp(ds->cols[j].name, name) == 0)
            return &ds->cols[j];
    return NULL;
}

int mf_dataset_has(const mf_dataset *ds, const char *canonical)
{
    if (find_col(ds, canonical))
        return 1;
    for (size_t a = 0; a < NALIASES; a++)
        if (strcmp(aliases[a].canonical, canonical) == 0 &&
            find_col(ds, aliases[a].alternative))
            return 1;
    return 0;
}

const double *mf_dataset_response(mf_dataset *ds, const char *canonical, mf_error *err)
{
    const double *v = mf_dataset_column(ds, canonical, err);
    if (!v || !ds->nrows)
        return v;
    double lo = v[0], hi = v[0];
    for (size_t i = 0; i < ds->nrows; i++) {
        if (v[i] != 0 && fabs(v[i]) < DBL_MIN) {
            mf_fail(err, MF_EINPUT, "%s:%ld: %s = %g is subnormal (below %g): not "
                    "representable to double precision; expected the column in a unit "
                    "that keeps it normal (--map %s=HEADER*F rescales it)", ds->path,
                    mf_dataset_row_line(ds, i), canonical, v[i], DBL_MIN, canonical);
            return NULL;
        }
        lo = fmin(lo, v[i]);
        hi = fmax(hi, v[i]);
    }
    if (hi - lo <= 1e-12 * fmax(fabs(lo), fabs(hi))) {
        mf_fail(err, MF_EINPUT, "%s:%ld: %s is %g on every row; expected a response that "
                "varies (a constant has no parameter to estimate)", ds->path,
                ds->header_line, canonical, lo);
        return NULL;
    }
    return v;
}

const double *mf_dataset_column(mf_dataset *ds, const char *canonical,
                                mf_error *err)
{
    const struct column *c = find_col(ds, canonical);
    if (c)
        return c->v;
    for (size_t i = 0; i < ds->nder; i++)
        if (strcmp(ds->der[i].name, canonical) == 0)
            return ds->der[i].v;
    for (size_t a = 0; a < NALIASES; a++) {
        if (strcmp(aliases[a].canonical, canonical) != 0)
            continue;
        const struct column *alt = find_col(ds, aliases[a].alternative);
        if (!alt)
            continue;
        struct derived *d = realloc(ds->der, (ds->nder + 1) * sizeof *d);
        if (!d)
            goto nomem;
        ds->der = d;
        double *v = malloc((ds->nrows ? ds->nrows : 1) * sizeof *v);
        char *nm = strdup(canonical);
        if (!v || !nm) {
            free(v);
            free(nm);
            goto nomem;
        }
        for (size_t i = 0; i < ds->nrows; i++)
            v[i] = aliases[a].scale * alt->v[i] + aliases[a].offset;
        ds->der[ds->nder].name = nm;
        ds->der[ds->nder].v = v;
        ds->nder++;
        return v;
    }
    mf_fail(err, MF_EINPUT, "%s:%ld: column '%s' is missing (test = %s)",
            ds->path, ds->header_line, canonical, ds->kind);
    return NULL;
nomem:
    mf_fail(err, MF_ENOMEM, "%s: out of memory", ds->path);
    return NULL;
}

int mf_dataset_check_increasing(const mf_dataset *ds, const char *name,
                                const double *v, const char *what,
                                mf_error *err)
{
    for (size_t i = 1; i < ds->nrows; i++)
        if (!(v[i] > v[i - 1]))
            return mf_fail(err, MF_EINPUT,
                           "%s:%ld: %s = %g does not increase (previous row %g); "
                           "expected %s",
                           ds->path, mf_dataset_row_line(ds, i), name, v[i], v[i - 1], what);
    return MF_OK;
}

/* A measured channel rises at the scale of its trend: jitter between
 * samples (a furnace settling before the ramp, a quantised sensor) is not
 * a reversal.  The tolerance is six noise standard deviations of the
 * channel itself (second differences, which a ramp does not bias). */
int mf_dataset_check_rising(const mf_dataset *ds, const char *name,
                            const double *v, const char *what, mf_error *err)
{
    size_t n = ds->nrows;
    if (n < 2)
        return MF_OK;
    /* a reversal is the trend (a moving mean: a noise spike near ambient
     * does not set the maximum) falling below its own maximum */
    mf_trend_fall f;
    if (mf_trend_first_fall(v, n, &f) != 0)
        return mf_fail(err, MF_ENOMEM, "%s: out of memory", ds->path);
    if (f.at < n)
        return mf_fail(err, MF_EINPUT,
                       "%s:%ld: %s falls to %g, %g below its trend's %g on line %ld, "
                       "more than its noise allows (%.3g); the rows reverse "
                       "here, expected %s (a file of several segments: "
                       "'matfit info' lists them, --segment chooses)",
                       ds->path, mf_dataset_row_line(ds, f.at), name, f.trend, f.max - f.trend, f.max,
                       mf_dataset_row_line(ds, f.imax), f.tol, what);
    double tol = isnan(f.tol) ? mf_trend_tolerance(v, n) : f.tol;
    if (!(v[n - 1] - v[0] > tol))
        return mf_fail(err, MF_EINPUT,
                       "%s:%ld: %s goes from %g to %g (line %ld), within its "
                       "noise; expected %s",
                       ds->path, mf_dataset_row_line(ds, 0), name, v[0], v[n - 1],
                       mf_dataset_row_line(ds, n - 1), what);
    return MF_OK;
}

/* ---- reading -------------------------------------------------------- */

struct reader {
    mf_dataset *ds;
    mf_error *err;
    int failed;
    long line;
    /* header pass */
    int in_header;
    char **hdr;
    size_t nhdr, caphdr;
    /* data pass */
    size_t field;  /* index of the field within the current row */
    int row_open;
};

static char *trimdup(const char *s, size_t len)
{
    while (len && isspace((unsigned char)*s)) {
        s++;
        len--;
    }
    while (len && isspace((unsigned char)s[len - 1]))
        len--;
    char *d = malloc(len + 1);
    if (d) {
        memcpy(d, s, len);
        d[len] = '\0';
    }
    return d;
}

static void fail_nomem(struct reader *r)
{
    if (!r->failed)
        mf_fail(r->err, MF_ENOMEM, "%s: out of memory", r->ds->path);
    r->failed = 1;
}

static void take_field(struct reader *r, const char *str, size_t len)
{
    if (r->failed)
        return;
    if (r->in_header) {
        if (r->nhdr == r->caphdr) {
            size_t cap = r->caphdr ? 2 * r->caphdr : 16;
            char **h = realloc(r->hdr, cap * sizeof *h);
            if (!h) {
                fail_nomem(r);
                return;
            }
            r->hdr = h;
            r->caphdr = cap;
        }
        char *name = trimdup(str, len);
        if (!name) {
            fail_nomem(r);
            return;
        }
        r->hdr[r->nhdr++] = name;
        return;
    }
    mf_dataset *ds = r->ds;
    size_t j = r->field++;
    if (j >= ds->ncols || !ds->cols[j].read)
        return; /* an extra field: counted, checked for raggedness later */
    double v;
    int rc = mf_number_parse(str, len, &v);
    if (rc != 0) {
        char shown[48];
        size_t n = len < sizeof shown - 4 ? len : sizeof shown - 4;
        memcpy(shown, str, n);
        shown[n] = '\0';
        if (n < len)
            strcat(shown, "...");
        if (len == 0)
            mf_fail(r->err, MF_EINPUT,
                    "%s:%ld: column %zu ('%s') is empty; expected a number",
                    ds->path, r->line, j + 1, ds->cols[j].name);
        else if (rc == -2 || strncasecmp(shown, "nan", 3) == 0 ||
                 strncasecmp(shown, "inf", 3) == 0 ||
                 strncasecmp(shown, "-inf", 4) == 0 ||
                 strncasecmp(shown, "+inf", 4) == 0)
            mf_fail(r->err, MF_EINPUT,
                    "%s:%ld: column %zu ('%s') holds '%s'; expected a finite "
                    "number (NaN and infinite values are not allowed)",
                    ds->path, r->line, j + 1, ds->cols[j].name, shown);
        else
            mf_fail(r->err, MF_EINPUT,
                    "%s:%ld: column %zu ('%s') holds '%s'; expected a number "
                    "(digits with '.' as decimal mark)",
                    ds->path, r->line, j + 1, ds->cols[j].name, shown);
        r->failed = 1;
        return;
    }
    ds->cols[j].v[ds->nrows] = v;
}

/* libcsv's field callback */
static void on_field(void *s, size_t len, void *data)
{
    take_field(data, s ? s : "", len);
}

static void on_row(int c, void *data)
{
    (void)c;
    struct reader *r = data;
    r->row_open = 0;
}

/* Room for one more row; the first allocation takes `hint` rows (the
 * lines left after the header), so a file is not copied as it grows. */
static int grow_rows(mf_dataset *ds, size_t hint)
{
    if (ds->nrows < ds->caprows)
        return 0;
    size_t cap = ds->caprows ? 2 * ds->caprows : (hint > 256 ? hint : 256);
    if (ds->row_line) {
        long *rl = realloc(ds->row_line, cap * sizeof *rl);
        if (!rl)
            return -1;
        ds->row_line = rl;
    }
    for (size_t j = 0; j < ds->ncols; j++) {
        if (!ds->cols[j].read)
            continue;
        double *v = mf_big_realloc(ds->cols[j].v, cap * sizeof *v);
        if (!v)
            return -1;
        ds->cols[j].v = v;
    }
    ds->caprows = cap;
    return 0;
}

static int is_blank(const char *s, size_t n)
{
    for (size_t i = 0; i < n; i++)
        if (!isspace((unsigned char)s[i]))
            return 0;
    return 1;
}

/* "# key = value" (or "key: value"); lines with neither are comments. */
static int add_meta(struct reader *r, const char *s, size_t n)
{
    mf_dataset *ds = r->ds;
    size_t i = 1; /* past '#' */
    size_t sep = 0;
    for (size_t k = i; k < n; k++)
        if (s[k] == '=' || s[k] == ':') {
            sep = k;
            break;
        }
    if (!sep)
        return 0; /* a comment */
    char *key = trimdup(s + i, sep - i);
    char *val = trimdup(s + sep + 1, n - sep - 1);
    if (!key || !val) {
        free(key);
        free(val);
        fail_nomem(r);
        return -1;
    }
    if (key[0] == '\0') {
        mf_fail(r->err, MF_EINPUT,
                "%s:%ld: metadata line has no key; expected '# key = value'",
                ds->path, r->line);
        free(key);
        free(val);
        r->failed = 1;
        return -1;
    }
    const struct meta *prev = find_meta(ds, key);
    if (prev) {
        mf_fail(r->err, MF_EINPUT,
                "%s:%ld: metadata key '%s' given twice (first on line %ld)",
                ds->path, r->line, key, prev->line);
        free(key);
        free(val);
        r->failed = 1;
        return -1;
    }
    if (ds->nmeta == ds->capmeta) {
        size_t cap = ds->capmeta ? 2 * ds->capmeta : 16;
        struct meta *m = realloc(ds->meta, cap * sizeof *m);
        if (!m) {
            free(key);
            free(val);
            fail_nomem(r);
            return -1;
        }
        ds->meta = m;
        ds->capmeta = cap;
    }
    ds->meta[ds->nmeta].key = key;
    ds->meta[ds->nmeta].value = val;
    ds->meta[ds->nmeta].line = r->line;
    ds->nmeta++;
    return 0;
}

static int kind_knows_col(const struct kind_spec *k, const char *name)
{
    const char *const *lists[2] = {k->req_cols, k->opt_cols};
    size_t sizes[2] = {3, 4};
    size_t len = strlen(name);
    for (int l = 0; l < 2; l++)
        for (size_t i = 0; i < sizes[l] && lists[l][i]; i++) {
            const char *p = lists[l][i];
            while (*p) {
                size_t m = strcspn(p, "|+");
                if (m == len && strncmp(p, name, len) == 0)
                    return 1;
                p += m;
                if (*p)
                    p++;
            }
        }
    return 0;
}

/* The header row names the columns; decide which are read. */
static int take_header(struct reader *r, const struct kind_spec *k)
{
    mf_dataset *ds = r->ds;
    ds->cols = calloc(r->nhdr ? r->nhdr : 1, sizeof *ds->cols);
    if (!ds->cols) {
        fail_nomem(r);
        return -1;
    }
    ds->ncols = r->nhdr;
    for (size_t j = 0; j < r->nhdr; j++) {
        ds->cols[j].name = r->hdr[j];
        r->hdr[j] = NULL;
        if (ds->cols[j].name[0] == '\0') {
            mf_fail(r->err, MF_EINPUT,
                    "%s:%ld: column %zu of the header is empty; expected a "
                    "column name",
                    ds->path, r->line, j + 1);
            r->failed = 1;
            return -1;
        }
        for (size_t i = 0; i < j; i++)
            if (strcmp(ds->cols[i].name, ds->cols[j].name) == 0) {
                mf_fail(r->err, MF_EINPUT,
                        "%s:%ld: column '%s' appears twice in the header "
                        "(columns %zu and %zu)",
                        ds->path, r->line, ds->cols[j].name, i + 1, j + 1);
                r->failed = 1;
                return -1;
            }
        ds->cols[j].read = k ? kind_knows_col(k, ds->cols[j].name) : 1;
    }
    ds->header_line = r->line;
    return 0;
}

/* Checks an alternatives list "a+b|c+d" against present columns (or keys). */
static int alt_satisfied(const char *spec, int (*has)(const mf_dataset *,
                                                      const char *),
                         const mf_dataset *ds)
{
    const char *p = spec;
    while (*p) {
        size_t alen = strcspn(p, "|");
        int ok = 1;
        const char *q = p;
        while (q < p + alen) {
            size_t m = strcspn(q, "+|");
            size_t left = (size_t)(p + alen - q);
            if (m > left)
                m = left;
            char name[64];
            if (m >= sizeof name)
                m = sizeof name - 1;
            memcpy(name, q, m);
            name[m] = '\0';
            if (!has(ds, name))
                ok = 0;
            q += m;
            if (*q == '+')
                q++;
        }
        if (ok)
            return 1;
        p += alen;
        if (*p == '|')
            p++;
    }
    return 0;
}

static int has_col_exact(const mf_dataset *ds, const char *name)
{
    return find_col(ds, name) != NULL;
}
static int has_key(const mf_dataset *ds, const char *name)
{
    return find_meta(ds, name) != NULL;
}

static void spell_alternatives(const char *spec, char *out, size_t n)
{
    size_t o = 0;
    for (const char *p = spec; *p && o + 8 < n; p++) {
        if (*p == '|') {
            o += snprintf(out + o, n - o, "' or '");
        } else if (*p == '+') {
            o += snprintf(out + o, n - o, "' with '");
        } else {
            out[o++] = *p;
        }
    }
    out[o < n ? o : n - 1] = '\0';
}

/* The kind's metadata and columns, then (rows) its minimum of rows. */
/* Values outside any physical range: a temperature below absolute zero, a
 * non-positive mass or dimension, a bending row whose active hinges are
 * not hinges of the actuator, and magnitudes no instrument of the kind
 * records (a heat flow over 1 kW, a force over 100 MN, a resistance over
 * 1e15 ohm) — typed values, not measurements.
 * Returns: MF_OK, or MF_EINPUT with err naming the file, line and value. */
static int physical_range(mf_dataset *ds, mf_error *err)
{
    /* Positive metadata, below what a laboratory specimen can be (10 kg,
     * 100 m) and, for a scanning rate, within what any calorimeter or
     * dilatometer runs: 1e-5 K/min (0.6 mK/h, below a micro-DSC's slowest)
     * to 1e8 K/min (fast-scanning chip calorimetry, ~1e6 K/s). */
    static const struct {
        const char *key;
        double lo, hi; /* lo: exclusive when 0 (positive), inclusive otherwise */
        const char *what;
    } pos[] = {{"mass_mg", 0, 1e7, "a laboratory specimen's"},
               {"mass_g", 0, 1e4, "a laboratory specimen's"},
               {"length_mm", 0, 1e5, "a laboratory specimen's"},
               {"width_mm", 0, 1e5, "a laboratory specimen's"},
               {"thickness_mm", 0, 1e5, "a laboratory specimen's"},
               {"initial_height_mm", 0, 1e5, "a laboratory specimen's"},
               {"gauge_length_mm", 0, 1e5, "a laboratory specimen's"},
               {"density_kg_m3", 0, 1e5, "a material's (at most 1e5 kg/m^3)"},
               {"diameter_mm", 0, 1e5, "a laboratory specimen's"},
               {"rate_C_per_min", 1e-5, 1e8, "a scanning rate an instrument runs"},
               {"rate_mm_per_min", 0, 1e8, "a crosshead speed a machine runs"}};
    for (size_t q = 0; q < sizeof pos / sizeof pos[0]; q++) {
        const struct meta *m = find_meta(ds, pos[q].key);
        double v;
        if (!m || mf_number_parse(m->value, strlen(m->value), &v) != 0)
            continue; /* absent, or not a number: the kind's checks say so */
        if (!(v > 0))
            return mf_fail(err, MF_EINPUT, "%s:%ld: %s = %g; expected a positive value",
                           ds->path, m->line, pos[q].key, v);
        if (v < pos[q].lo || v > pos[q].hi)
            return mf_fail(err, MF_EINPUT, "%s:%ld: %s = %g; expected %s (%g to %g)",
                           ds->path, m->line, pos[q].key, v, pos[q].what,
                           pos[q].lo, pos[q].hi);
    }
    /* a temperature stated in the header: a test's, the room's, a Tg */
    static const char *const temps[] = {"temperature_C", "ambient_C", "tg_C", NULL};
    for (size_t q = 0; temps[q]; q++) {
        const struct meta *m = find_meta(ds, temps[q]);
        double v;
        if (m && mf_number_parse(m->value, strlen(m->value), &v) == 0 &&
            !(v >= -273.15 && v <= 1e4))
            return mf_fail(err, MF_EINPUT, "%s:%ld: %s = %g; expected a temperature at or "
                           "above absolute zero (-273.15 degC) and below 1e4 degC",
                           ds->path, m->line, temps[q], v);
    }
    static const struct {
        const char *col;
        double lo, hi;
        const char *what;
    } lim[] = {{"temperature_C", -273.15, 1e5, "a temperature at or above absolute zero"},
               {"heat_flow_mW", -1e6, 1e6, "a heat flow an instrument records (under 1 kW)"},
               {"force_N", -1e8, 1e8, "a force a testing machine records (under 100 MN)"},
               {"resistance_ohm", -1e15, 1e15, "a resistance under 1e15 ohm"},
               {"current_A", -1e4, 1e4, "a current under 10 kA"},
               /* 100 GPa: above the ideal strength of any solid (diamond's
                * is ~90 GPa), so no recorded stress exceeds it */
               {"stress_MPa", -1e5, 1e5, "a stress under 100 GPa (any solid's ideal strength)"},
               {"nominal_stress_MPa", -1e5, 1e5,
                "a stress under 100 GPa (any solid's ideal strength)"},
               {"joint1_deg", -360, 360, "a joint's rotation within one turn"},
               {"joint2_deg", -360, 360, "a joint's rotation within one turn"},
               {"joint3_deg", -360, 360, "a joint's rotation within one turn"},
               {"voltage_V", -1e5, 1e5, "a voltage under 100 kV"},
               {"pressure_psi", -1e5, 1e5, "a pressure under 1e5 psi"},
               {"pressure_kPa", -7e5, 7e5, "a pressure under 700 MPa"}};
    for (size_t q = 0; q < sizeof lim / sizeof lim[0]; q++) {
        const struct column *c = find_col(ds, lim[q].col);
        for (size_t i = 0; c && i < ds->nrows; i++)
            if (c->v[i] < lim[q].lo || c->v[i] > lim[q].hi)
                return mf_fail(err, MF_EINPUT, "%s:%ld: %s = %g; expected %s",
                               ds->path, mf_dataset_row_line(ds, i), lim[q].col, c->v[i], lim[q].what);
    }
    const struct column *act = find_col(ds, "active");
    const struct meta *heated = find_meta(ds, "hinge");
    if (act || heated) {
        double h = 3; /* the paper's actuator where the file does not say */
        const struct meta *m = find_meta(ds, "hinges");
        if (m && (mf_number_parse(m->value, strlen(m->value), &h) != 0 || !(h >= 1 && h <= 9)))
            return mf_fail(err, MF_EINPUT, "%s:%ld: hinges = %s; expected a count of 1 to 9",
                           ds->path, m->line, m->value);
        double hv;
        if (heated && (mf_number_parse(heated->value, strlen(heated->value), &hv) != 0 ||
                       hv != floor(hv) || hv < 1 || hv > h))
            return mf_fail(err, MF_EINPUT, "%s:%ld: hinge = %s; expected the heated hinge's "
                           "number, 1 to %g (metadata hinges%s)", ds->path, heated->line,
                           heated->value, h, m ? "" : ", 3 where not stated");
    }
    if (act) {
        double h = 3;
        const struct meta *m = find_meta(ds, "hinges");
        if (m)
            mf_number_parse(m->value, strlen(m->value), &h);
        for (size_t i = 0; i < ds->nrows; i++) {
            double a = act->v[i];
            if (a < 0 || a != floor(a) || a > 987654321)
                return mf_fail(err, MF_EINPUT, "%s:%ld: active = %g; expected the activated "
                               "hinges as digits (0 for none)", ds->path, mf_dataset_row_line(ds, i), a);
            for (long d = (long)a; d > 0; d /= 10)
                if (d % 10 > (long)h)
                    return mf_fail(err, MF_EINPUT, "%s:%ld: active = %g names hinge %ld; the "
                                   "actuator has %g (metadata hinges)", ds->path,
                                   mf_dataset_row_line(ds, i), a, d % 10, h);
        }
    }
    return MF_OK;
}

/* Inputs:  k the kind's table; test_line the 'test' line; rows the count
 * Returns: MF_OK, or MF_EINPUT with err naming the line and what the kind
 *          needs. */
static int validate_kind(mf_dataset *ds, const struct kind_spec *k,
                         long test_line, int rows, mf_error *err)
{
    int rc_range;
    char alts[256];
    for (size_t i = 0; i < 4 && k->req_keys[i]; i++)
        if (!alt_satisfied(k->req_keys[i], has_key, ds)) {
            spell_alternatives(k->req_keys[i], alts, sizeof alts);
            return mf_fail(err, MF_EINPUT,
                           "%s:%ld: metadata '%s' is required for test = %s; "
                           "expected a line '# key = value' for it before the "
                           "header",
                           ds->path, test_line, alts, k->name);
        }
    if (strcmp(k->name, "joule") == 0 && !has_key(ds, joule_extra_req))
        return mf_fail(err, MF_EINPUT,
                       "%s:%ld: metadata '%s' is required for test = joule; "
                       "expected a line '# %s = ...' before the header",
                       ds->path, test_line, joule_extra_req, joule_extra_req);
    for (size_t i = 0; i < 8 && k->num_keys[i]; i++) {
        const struct meta *m = find_meta(ds, k->num_keys[i]);
        double v;
        if (m && meta_number(ds, m, &v, err) != MF_OK)
            return MF_EINPUT;
    }
    for (size_t i = 0; i < 3 && k->enum_keys[i]; i++) {
        const char *eq = strchr(k->enum_keys[i], '=');
        char key[32];
        size_t kl = (size_t)(eq - k->enum_keys[i]);
        memcpy(key, k->enum_keys[i], kl);
        key[kl] = '\0';
        const struct meta *m = find_meta(ds, key);
        if (!m)
            continue;
        const char *p = eq + 1;
        int ok = 0;
        while (*p) {
            size_t len = strcspn(p, "|");
            if (strlen(m->value) == len && strncmp(m->value, p, len) == 0)
                ok = 1;
            p += len;
            if (*p)
                p++;
        }
        if (!ok) {
            spell_alternatives(eq + 1, alts, sizeof alts);
            return mf_fail(err, MF_EINPUT,
                           "%s:%ld: metadata '%s' = '%s'; expected '%s'",
                           ds->path, m->line, key, m->value, alts);
        }
    }
    for (size_t i = 0; i < 3 && k->req_cols[i]; i++)
        if (!alt_satisfied(k->req_cols[i], has_col_exact, ds)) {
            spell_alternatives(k->req_cols[i], alts, sizeof alts);
            return mf_fail(err, MF_EINPUT,
                           "%s:%ld: column '%s' is required for test = %s; the "
                           "header does not name it",
                           ds->path, ds->header_line, alts, k->name);
        }
    /* what no instrument records: refused at reading, at its line */
    if (rows && (rc_range = physical_range(ds, err)) != MF_OK)
        return rc_range;
    /* rows are in the order they were recorded (FORMATS.md): a time that
     * goes backwards is a shuffled or spliced file */
    const struct column *tc = rows ? find_col(ds, "time_s") : NULL;
    for (size_t i = 1; tc && i < ds->nrows; i++)
        if (ds->reversed ? tc->v[i] > tc->v[i - 1] : tc->v[i] < tc->v[i - 1])
            return mf_fail(err, MF_EINPUT,
                           "%s:%ld: time_s = %g goes backwards (previous row %g); expected "
                           "the rows in the order they were recorded",
                           ds->path, mf_dataset_row_line(ds, i), tc->v[i], tc->v[i - 1]);
    if (rows && ds->nrows < k->min_rows)
        return mf_fail(err, MF_EINPUT,
                       "%s:%ld: %zu data row%s; test = %s needs at least %zu",
                       ds->path, ds->header_line, ds->nrows,
                       ds->nrows == 1 ? "" : "s", k->name, k->min_rows);
    return MF_OK;
}

/* The reader proper, over the whole file in memory: lines are found with
 * memchr and parsed in place (no per-line copy). */
/* The line after the metadata is the header: the kind it announces (# test
 * = KIND, on *test_line), known unless MF_READ_ANY_KIND, into *k and the
 * dataset; MF_EINPUT naming the line otherwise. */
static int begin_header(struct reader *r, const char *name, unsigned flags,
                        const struct kind_spec **k, long *test_line)
{
    mf_dataset *ds = r->ds;
    const char *kind = mf_dataset_meta_string(ds, "test");
    if (!kind)
        return mf_fail(r->err, MF_EINPUT,
                       "%s:%ld: metadata '# test = KIND' is missing "
                       "before the header; expected one of tensile, "
                       "dsc, tma, resistance, uniaxial, joule, bending",
                       name, r->line);
    for (size_t i = 0; i < ds->nmeta; i++)
        if (strcmp(ds->meta[i].key, "test") == 0)
            *test_line = ds->meta[i].line;
    *k = find_kind(kind);
    if (!*k && !(flags & MF_READ_ANY_KIND))
        return mf_fail(r->err, MF_EINPUT,
                       "%s:%ld: test = '%s' is not a kind of the "
                       "contract; expected one of tensile, dsc, tma, "
                       "resistance, uniaxial, joule, bending",
                       name, *test_line, kind);
    if (!(ds->kind = strdup(kind)))
        return mf_fail(r->err, MF_ENOMEM, "%s: out of memory", name);
    r->in_header = 1;
    return MF_OK;
}

/* Row ds->nrows, its values stored, is on `line`: counted, its line kept
 * as nothing while the rows are consecutive lines (line0 + i), in an array
 * of every row's line from the first that is not (a blank line among the
 * rows).  Returns: 0, or -1 out of memory (the row not counted). */
static int end_row(mf_dataset *ds, long line)
{
    if (!ds->row_line) {
        if (ds->nrows == 0) {
            ds->line0 = line;
            ds->line_step = 1;
        }
        if (line == ds->line0 + (long)ds->nrows) {
            ds->nrows++;
            return 0;
        }
        long *rl = malloc(ds->caprows * sizeof *rl);
        if (!rl)
            return -1;
        for (size_t i = 0; i < ds->nrows; i++)
            rl[i] = ds->line0 + (long)i;
        ds->row_line = rl;
    }
    assert(ds->nrows < ds->caprows);
    ds->row_line[ds->nrows++] = line;
    return 0;
}

/* The common data row in one pass over its bytes, straight from the
 * buffer: every field a number (an unread column's any unquoted text)
 * with spaces or tabs around it as libcsv trims them, ',' between, and
 * the line's end ('\r's then '\n', or the file's end).  No line search,
 * no field split, no copy: the reader's hot loop.
 * Inputs:  s .. end  the file from the row's first byte
 * Returns: the bytes the row takes with its line end, its values stored in
 *          row ds->nrows (room made by the caller); 0 when the line is
 *          anything else - blank, a comment, a quote, a NUL, a missing,
 *          extra, bad or infinite field - and the general path reads it
 *          (and names what is wrong), the values left are overwritten. */
static size_t fast_row(mf_dataset *ds, const char *s, const char *end)
{
    const char *p = s;
    size_t nr = ds->nrows;
    for (size_t j = 0; j < ds->ncols; j++) {
        while (p < end && (*p == ' ' || *p == '\t'))
            p++;
        if (ds->cols[j].read) {
            double v;
            const char *q = mf_number_scan(p, end, &v);
            if (!q || !isfinite(v))
                return 0;
            ds->cols[j].v[nr] = v;
            p = q;
        } else {
            if (j == 0 && (p == end || *p == '\n' || *p == '\r' || *p == '#'))
                return 0; /* a blank line, or a comment where none may be */
            while (p < end && *p != ',' && *p != '\n' && *p != '\r' && *p != '"' && *p != '\0')
                p++;
            if (p < end && (*p == '"' || *p == '\0'))
                return 0;
        }
        while (p < end && (*p == ' ' || *p == '\t'))
            p++;
        if (j + 1 < ds->ncols) {
            if (p == end || *p != ',')
                return 0;
            p++;
        }
    }
    while (p < end && *p == '\r')
        p++;
    if (p < end && *p++ != '\n')
        return 0;
    return (size_t)(p - s);
}

/* A data row without quotes: its fields are the comma-separated pieces, as
 * libcsv would give them, without its per-character machinery (the
 * reader's hot loop). */
static inline void plain_row(struct reader *r, const char *s, size_t n)
{
    size_t a = 0;
    for (;;) {
        const char *c = memchr(s + a, ',', n - a);
        size_t b = c ? (size_t)(c - s) : n, e = b;
        /* libcsv trims spaces and tabs around unquoted fields */
        while (a < e && (s[a] == ' ' || s[a] == '\t'))
            a++;
        while (e > a && (s[e - 1] == ' ' || s[e - 1] == '\t'))
            e--;
        take_field(r, s + a, e - a);
        if (!c)
            break;
        a = b + 1;
    }
    on_row(0, r);
}

/* The contract reader's state between pieces of a file (read/internal.h):
 * the lines read so far, the header's kind, the parser of quoted rows. */
struct mf_contract_reader {
    struct reader r;
    struct csv_parser p;
    char *name;
    unsigned flags;
    const struct kind_spec *k;
    long test_line;
    int have_header;
    int done; /* MF_READ_HEAD: the header read, the rest unwanted */
    int rc;   /* the first failure, kept: every later call returns it */
    size_t rows_hint, size, seen;
};

int mf_contract_reader_alloc(const char *name, unsigned flags, size_t size,
                             mf_contract_reader **out, mf_error *err)
{
    *out = NULL;
    mf_contract_reader *rd = calloc(1, sizeof *rd);
    mf_dataset *ds = calloc(1, sizeof *ds);
    if (!rd || !ds || !(ds->path = strdup(name)) || !(rd->name = strdup(name)) ||
        csv_init(&rd->p, CSV_APPEND_NULL) != 0) {
        if (ds)
            free(ds->path);
        free(ds);
        if (rd)
            free(rd->name);
        free(rd);
        return mf_fail(err, MF_ENOMEM, "%s: out of memory", name);
    }
    rd->r = (struct reader){.ds = ds, .err = err};
    rd->flags = flags;
    rd->test_line = 1;
    rd->size = size;
    *out = rd;
    return MF_OK;
}

void mf_contract_reader_free(mf_contract_reader *rd)
{
    if (!rd)
        return;
    for (size_t j = 0; j < rd->r.nhdr; j++)
        free(rd->r.hdr[j]);
    free(rd->r.hdr);
    csv_free(&rd->p);
    mf_dataset_free(rd->r.ds);
    free(rd->name);
    free(rd);
}

/* The rows the file holds, for the columns' one allocation: the lines
 * left in this piece, and where the file's size is known and more is to
 * come, as many again for the bytes not yet seen at this piece's density
 * (a few percent over: room reserved, never touched, costs no memory). */
static size_t rows_expected(const mf_contract_reader *rd, const char *rest, size_t n,
                            int last)
{
    size_t lines = 1;
    for (const char *q = rest; (q = memchr(q, '\n', (size_t)(rest + n - q))); q++)
        lines++;
    size_t after = rd->seen + n;
    if (last || !rd->size || rd->size <= after || n == 0)
        return lines;
    double more = (double)(rd->size - after) * (double)lines / (double)n;
    return lines + (size_t)(1.03 * more) + 64;
}

/* Whole lines of buf[0, len) through the contract reader: metadata, the
 * header, rows (fast_row, else libcsv for a quoted row).  A last line
 * without its '\n' waits for the next piece unless `last`.
 * Inputs:  rd the reader; buf, len the bytes after those fed before
 * Outputs: *used the bytes taken (whole lines; all of them when last)
 * Returns: MF_OK, or the failure (err names the file and line), which
 *          every later call returns too. */
static int contract_lines(mf_contract_reader *rd, const char *buf, size_t len, int last,
                          size_t *used, mf_error *err)
{
    struct reader *r = &rd->r;
    mf_dataset *ds = r->ds;
    const char *name = rd->name;
    size_t pos = 0;
    int rc = MF_OK;
    r->err = err;
    *used = 0;
    if (rd->rc || rd->done)
        return rd->rc;
    size_t stop = len;
    if (!last) {
        const char *nl = memrchr(buf, '\n', len);
        stop = nl ? (size_t)(nl - buf) + 1 : 0;
    }
    while (pos < stop) {
        if (rd->have_header) {
            if (grow_rows(ds, rd->rows_hint) != 0) {
                rc = mf_fail(err, MF_ENOMEM, "%s: out of memory", name);
                goto done;
            }
            size_t n = fast_row(ds, buf + pos, buf + stop);
            if (n) {
                pos += n;
                if (end_row(ds, ++r->line) != 0) {
                    rc = mf_fail(err, MF_ENOMEM, "%s: out of memory", name);
                    goto done;
                }
                continue;
            }
        }
        r->line++;
        const char *s = buf + pos;
        const char *nl = memchr(s, '\n', stop - pos);
        size_t n = nl ? (size_t)(nl - s) + 1 : stop - pos;
        pos += n;
        if (r->line == 1 && n >= 3 && (unsigned char)s[0] == 0xEF &&
            (unsigned char)s[1] == 0xBB && (unsigned char)s[2] == 0xBF) {
            s += 3;
            n -= 3;
        }
        while (n && (s[n - 1] == '\n' || s[n - 1] == '\r'))
            n--;
        if (is_blank(s, n))
            continue;
        if (memchr(s, '\0', n)) {
            rc = mf_fail(err, MF_EINPUT,
                         "%s:%ld: line holds a NUL byte; expected UTF-8 text",
                         name, r->line);
            goto done;
        }
        size_t lead = 0;
        while (lead < n && isspace((unsigned char)s[lead]))
            lead++;
        if (s[lead] == '#') {
            if (rd->have_header) {
                rc = mf_fail(err, MF_EINPUT,
                             "%s:%ld: a '#' line after the header row; "
                             "expected metadata before the header and only "
                             "data rows after it",
                             name, r->line);
                goto done;
            }
            if (add_meta(r, s + lead, n - lead) != 0) {
                rc = err && err->code ? err->code : MF_EINPUT;
                goto done;
            }
            continue;
        }
        if (!rd->have_header) {
            if ((rc = begin_header(r, name, rd->flags, &rd->k, &rd->test_line)) != MF_OK)
                goto done;
        } else {
            r->field = 0; /* room for the row made above */
        }
        r->row_open = 1;
        if (rd->have_header && !memchr(s, '"', n) && !memchr(s, '\r', n)) {
            plain_row(r, s, n);
        } else if (csv_parse(&rd->p, s, n, on_field, on_row, r) != n ||
                   csv_fini(&rd->p, on_field, on_row, r) != 0) {
            if (!r->failed)
                mf_fail(err, MF_EINPUT, "%s:%ld: malformed CSV (%s)", name,
                        r->line, csv_strerror(csv_error(&rd->p)));
            rc = err && err->code ? err->code : MF_EINPUT;
            goto done;
        }
        if (r->failed) {
            rc = err && err->code ? err->code : MF_EINPUT;
            goto done;
        }
        if (r->in_header) {
            r->in_header = 0;
            rd->have_header = 1;
            if (take_header(r, rd->k) != 0) {
                rc = err && err->code ? err->code : MF_EINPUT;
                goto done;
            }
            if (rd->flags & MF_READ_HEAD) {
                /* what the file is: metadata and columns as the kind asks */
                if (rd->k)
                    rc = validate_kind(ds, rd->k, rd->test_line, 0, err);
                rd->done = 1;
                pos = len;
                goto done;
            }
            rd->rows_hint = rows_expected(rd, buf + pos, len - pos, last);
            continue;
        }
        if (r->field != ds->ncols) {
            rc = mf_fail(err, MF_EINPUT,
                         "%s:%ld: row has %zu field%s; expected %zu as in the "
                         "header on line %ld",
                         name, r->line, r->field, r->field == 1 ? "" : "s",
                         ds->ncols, ds->header_line);
            goto done;
        }
        if (end_row(ds, r->line) != 0) {
            rc = mf_fail(err, MF_ENOMEM, "%s: out of memory", name);
            goto done;
        }
    }
done:
    rd->seen += pos;
    rd->rc = rc;
    *used = pos;
    return rc;
}

int mf_contract_reader_feed(mf_contract_reader *rd, const char *buf, size_t len,
                            size_t *used, mf_error *err)
{
    return contract_lines(rd, buf, len, 0, used, err);
}

int mf_contract_reader_finish(mf_contract_reader *rd, const char *rest, size_t len,
                              mf_dataset **out, mf_error *err)
{
    *out = NULL;
    size_t used;
    int rc = contract_lines(rd, rest, len, 1, &used, err);
    mf_dataset *ds = rd->r.ds;
    if (rc == MF_OK && rd->done) {
        /* MF_READ_HEAD: what the header said is all that was wanted */
    } else if (rc == MF_OK && !rd->have_header) {
        if (!mf_dataset_meta_string(ds, "test"))
            rc = mf_fail(err, MF_EINPUT,
                         "%s:%ld: metadata '# test = KIND' is missing and no "
                         "header row follows; expected a FORMATS.md v1 file",
                         rd->name, rd->r.line ? rd->r.line : 1);
        else
            rc = mf_fail(err, MF_EINPUT,
                         "%s:%ld: no header row; expected a line of column "
                         "names after the metadata",
                         rd->name, rd->r.line ? rd->r.line : 1);
    } else if (rc == MF_OK && rd->k) {
        rc = validate_kind(ds, rd->k, rd->test_line, 1, err);
    } else if (rc == MF_OK && ds->nrows < 1) {
        rc = mf_fail(err, MF_EINPUT, "%s:%ld: no data rows after the header",
                     rd->name, ds->header_line);
    }
    if (rc == MF_OK) {
        *out = ds;
        rd->r.ds = NULL;
    }
    mf_contract_reader_free(rd);
    return rc;
}

/* A FORMATS.md file from memory: the contract reader given it whole.
 * Returns: MF_OK with *out the dataset (mf_dataset_free); else err names
 *          the file and line, and *out is NULL. */
static int read_buf(const char *buf, size_t len, const char *name, unsigned flags,
                    mf_dataset **out, mf_error *err)
{
    mf_contract_reader *rd;
    int rc = mf_contract_reader_alloc(name, flags, len, &rd, err);
    return rc != MF_OK ? rc : mf_contract_reader_finish(rd, buf, len, out, err);
}

int mf_dataset_read(const char *path, unsigned flags, mf_dataset **out,
                    mf_error *err)
{
    *out = NULL; /* on any failure too */
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return mf_fail(err, MF_EIO, "%s: cannot open: %s", path,
                       strerror(errno));
    /* read whole, not mapped: a mapped file that an instrument truncates
     * while it is parsed kills the process with SIGBUS; a read one whose
     * size changes is an error naming it (mf_slurp) */
    struct stat st;
    int regular = fstat(fileno(fp), &st) == 0 && S_ISREG(st.st_mode);
    size_t hint = regular && st.st_size > 0 ? (size_t)st.st_size : 0, len = 0;
    char *buf = NULL;
    int rc = mf_slurp(fp, path, hint, &buf, &len, err);
    fclose(fp);
    if (rc == MF_OK)
        rc = read_buf(buf, len, path, flags, out, err);
    free(buf);
    return rc;
}

int mf_dataset_read_mem(const char *name, const char *buf, size_t len,
                        unsigned flags, mf_dataset **out, mf_error *err)
{
    *out = NULL; /* on any failure too */
    return read_buf(buf ? buf : "", buf ? len : 0, name, flags, out, err);
}

/* ---- building a dataset (the importer, read/import.c) --------------- */

mf_dataset *mf_dataset_new(const char *path, const char *kind)
{
    mf_dataset *ds = calloc(1, sizeof *ds);
    if (!ds)
        return NULL;
    ds->path = strdup(path);
    ds->kind = strdup(kind ? kind : "");
    if (!ds->path || !ds->kind) {
        mf_dataset_free(ds);
        return NULL;
    }
    return ds;
}

int mf_dataset_add_meta(mf_dataset *ds, const char *key, const char *value,
                        long line)
{
    if (ds->nmeta == ds->capmeta) {
        size_t cap = ds->capmeta ? 2 * ds->capmeta : 16;
        struct meta *m = realloc(ds->meta, cap * sizeof *m);
        if (!m)
            return MF_ENOMEM;
        ds->meta = m;
        ds->capmeta = cap;
    }
    struct meta *m = &ds->meta[ds->nmeta];
    m->key = strdup(key);
    m->value = strdup(value);
    m->line = line;
    if (!m->key || !m->value) {
        free(m->key);
        free(m->value);
        return MF_ENOMEM;
    }
    ds->nmeta++;
    return MF_OK;
}

int mf_dataset_set_meta(mf_dataset *ds, const char *key, const char *value,
                        long line)
{
    for (size_t i = 0; i < ds->nmeta; i++)
        if (strcmp(ds->meta[i].key, key) == 0) {
            char *v = strdup(value);
            if (!v)
                return MF_ENOMEM;
            free(ds->meta[i].value);
            ds->meta[i].value = v;
            ds->meta[i].line = line;
            return MF_OK;
        }
    return mf_dataset_add_meta(ds, key, value, line);
}

int mf_dataset_add_column(mf_dataset *ds, const char *name, double *v)
{
    struct column *c = realloc(ds->cols, (ds->ncols + 1) * sizeof *c);
    if (!c) {
        free(v);
        return MF_ENOMEM;
    }
    ds->cols = c;
    c[ds->ncols].name = strdup(name);
    c[ds->ncols].read = 1;
    c[ds->ncols].v = v;
    if (!c[ds->ncols].name) {
        free(v);
        return MF_ENOMEM;
    }
    ds->ncols++;
    return MF_OK;
}

void mf_dataset_set_rows(mf_dataset *ds, size_t n, long *row_line,
                         long header_line)
{
    free(ds->row_line);
    ds->row_line = row_line;
    ds->nrows = ds->caprows = n;
    ds->header_line = header_line;
}

void mf_dataset_keep_rows(mf_dataset *ds, size_t a, size_t b)
{
    assert(a <= b && b < ds->nrows);
    size_t m = b - a + 1;
    if (ds->row_line)
        memmove(ds->row_line, ds->row_line + a, m * sizeof *ds->row_line);
    else
        ds->line0 += ds->line_step * (long)a;
    for (size_t j = 0; j < ds->ncols; j++)
        if (ds->cols[j].read)
            memmove(ds->cols[j].v, ds->cols[j].v + a, m * sizeof(double));
    for (size_t i = 0; i < ds->nder; i++)
        memmove(ds->der[i].v, ds->der[i].v + a, m * sizeof(double));
    ds->nrows = m;
}

static void reverse(double *v, size_t n)
{
    for (size_t i = 0; i < n / 2; i++) {
        double t = v[i];
        v[i] = v[n - 1 - i];
        v[n - 1 - i] = t;
    }
}

void mf_dataset_reverse_rows(mf_dataset *ds)
{
    size_t n = ds->nrows;
    ds->reversed = !ds->reversed;
    for (size_t i = 0; ds->row_line && i < n / 2; i++) {
        long t = ds->row_line[i];
        ds->row_line[i] = ds->row_line[n - 1 - i];
        ds->row_line[n - 1 - i] = t;
    }
    if (!ds->row_line && n) {
        ds->line0 += ds->line_step * (long)(n - 1);
        ds->line_step = -ds->line_step;
    }
    for (size_t j = 0; j < ds->ncols; j++)
        if (ds->cols[j].read)
            reverse(ds->cols[j].v, n);
    for (size_t i = 0; i < ds->nder; i++)
        reverse(ds->der[i].v, n);
}

int mf_dataset_validate(mf_dataset *ds, mf_error *err)
{
    const struct kind_spec *k = find_kind(ds->kind);
    if (!k)
        return mf_fail(err, MF_EINPUT,
                       "%s: test = '%s' is not a kind of the contract; expected "
                       "one of tensile, dsc, tma, resistance, uniaxial, joule, "
                       "bending (--kind sets it)",
                       ds->path, ds->kind);
    const struct meta *t = find_meta(ds, "test");
    long tl = t && t->line > 0 ? t->line : ds->header_line > 0 ? ds->header_line : 1;
    return validate_kind(ds, k, tl, 1, err);
}

void mf_dataset_set_source(mf_dataset *ds, struct mf_source_owned *src)
{
    mf_source_free(ds->src);
    ds->src = src;
}

const mf_source *mf_dataset_source(const mf_dataset *ds)
{
    return ds->src ? &ds->src->pub : NULL;
}

const mf_source_col *mf_dataset_assumed_unit(const mf_dataset *ds, const char *col)
{
    const mf_source *s = mf_dataset_source(ds);
    for (size_t k = 0; s && k < s->ncols; k++)
        if (s->cols[k].assumed && strcmp(s->cols[k].contract, col) == 0)
            return &s->cols[k];
    return NULL;
}

int mf_dataset_missing(mf_dataset *ds, mf_error *err)
{
    int rc = mf_dataset_validate(ds, err);
    size_t l = err ? strlen(err->msg) : 0;
    if (rc != MF_OK && err && ds->src && l + 90 < sizeof err->msg)
        snprintf(err->msg + l, sizeof err->msg - l,
                 " (an export: --meta KEY=VALUE, --map NAME=HEADER or a sidecar "
                 "FILE.meta supplies it)");
    return rc;
}

int mf_dataset_sha256(const mf_dataset *ds, char hex[65], mf_error *err)
{
    /* computed once and kept: the cache is the dataset's, which one thread
     * uses at a time */
    mf_dataset *m = (mf_dataset *)ds;
    if (!m->sha256[0]) {
        int rc = mf_sha256_file(ds->path, m->sha256, err);
        if (rc != MF_OK) {
            m->sha256[0] = '\0';
            return rc;
        }
    }
    memcpy(hex, m->sha256, 65);
    return MF_OK;
}

void mf_dataset_set_sha256(mf_dataset *ds, const char hex[65])
{
    memcpy(ds->sha256, hex, 65);
}

int mf_dataset_from_arrays(const char *name, const char *kind, const char *const *meta,
                           size_t nmeta, const char *const *names,
                           const double *const *cols, size_t ncols, size_t nrows,
                           mf_dataset **out, mf_error *err)
{
    *out = NULL; /* on any failure too */
    if (!name || !kind || (nmeta && !meta) || (ncols && (!names || !cols)))
        return mf_fail(err, MF_EINVAL, "mf_dataset_from_arrays: NULL argument");
    if (!find_kind(kind))
        return mf_fail(err, MF_EINPUT,
                       "%s: test = '%s' is not a kind of the contract; expected one of "
                       "tensile, dsc, tma, resistance, uniaxial, joule, bending",
                       name, kind);
    mf_dataset *ds = mf_dataset_new(name, kind);
    long *rl = ds ? malloc((nrows ? nrows : 1) * sizeof *rl) : NULL;
    if (!rl) {
        mf_dataset_free(ds);
        return mf_fail(err, MF_ENOMEM, "%s: out of memory", name);
    }
    for (size_t i = 0; i < nrows; i++)
        rl[i] = (long)i + 1;
    mf_dataset_set_rows(ds, nrows, rl, 0);
    int rc = mf_dataset_set_meta(ds, "test", kind, 0);
    for (size_t i = 0; rc == MF_OK && i < nmeta; i++) {
        const char *eq = meta[i] ? strchr(meta[i], '=') : NULL;
        if (!eq || eq == meta[i]) {
            mf_dataset_free(ds);
            return mf_fail(err, MF_EINPUT, "%s: metadata '%s': expected key=value", name,
                           meta[i] ? meta[i] : "(null)");
        }
        char key[256];
        snprintf(key, sizeof key, "%.*s", (int)(eq - meta[i]), meta[i]);
        rc = strcmp(key, "test") == 0 ? MF_OK : mf_dataset_set_meta(ds, key, eq + 1, 0);
    }
    for (size_t j = 0; rc == MF_OK && j < ncols; j++) {
        for (size_t k = 0; k < j; k++)
            if (strcmp(names[k], names[j]) == 0) {
                mf_dataset_free(ds);
                return mf_fail(err, MF_EINPUT, "%s: column '%s' given twice", name, names[j]);
            }
        double *v = malloc((nrows ? nrows : 1) * sizeof *v);
        if (!v) {
            rc = MF_ENOMEM;
            break;
        }
        for (size_t i = 0; i < nrows; i++)
            if (!isfinite(v[i] = cols[j][i])) {
                free(v);
                mf_dataset_free(ds);
                return mf_fail(err, MF_EINPUT, "%s:%zu: column '%s' is not a finite number "
                               "(row %zu); expected a number in every row",
                               name, i + 1, names[j], i + 1);
            }
        rc = mf_dataset_add_column(ds, names[j], v);
    }
    if (rc == MF_ENOMEM) {
        mf_dataset_free(ds);
        return mf_fail(err, MF_ENOMEM, "%s: out of memory", name);
    }
    if ((rc = mf_dataset_validate(ds, err)) != MF_OK) {
        mf_dataset_free(ds);
        return rc;
    }
    /* the provenance's hash: of the kind, the metadata, the column names
     * and the values' bytes, in order (the same arrays give the same hash) */
    mf_sha256 h;
    char hex[65];
    mf_sha256_init(&h);
    mf_sha256_update(&h, kind, strlen(kind) + 1);
    for (size_t i = 0; i < nmeta; i++)
        mf_sha256_update(&h, meta[i], strlen(meta[i]) + 1);
    for (size_t j = 0; j < ncols; j++) {
        mf_sha256_update(&h, names[j], strlen(names[j]) + 1);
        mf_sha256_update(&h, cols[j], nrows * sizeof(double));
    }
    mf_sha256_final(&h, hex);
    mf_dataset_set_sha256(ds, hex);
    *out = ds;
    return MF_OK;
}
