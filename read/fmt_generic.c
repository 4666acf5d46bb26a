/* Generic delimited text: a preamble of key/value lines, a names row (units
 * in the names or in a row of their own), numeric rows.  The delimiter is
 * the one that gives the longest run of consistent numeric rows; the
 * decimal mark is read off the cells (read/table.c).  Most instrument
 * modules are this layout with a table of their own keys. */
#define _GNU_SOURCE
#include "internal.h"

#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <strings.h>
#include <string.h>

const struct mf_keymap mf_keys_common[] = {
    {"specimen thickness*", "thickness_mm"}, {"thickness*", "thickness_mm"},
    {"specimen width*", "width_mm"},         {"width*", "width_mm"},
    {"gauge length*", "gauge_length_mm"},    {"specimen length*", "gauge_length_mm"},
    {"diameter*", "diameter_mm"},            {"speed*", "rate_mm_per_min"},
    {"sample mass*", "mass_mg"},             {"initial mass*", "mass_mg"},
    {"sample weight*", "mass_mg"},           {"heating rate*", "rate_C_per_min"},
    {"material", "material"},                {"standard", "standard"},
    {"specimen label", "specimen"},          {"specimen", "specimen"},
    {"sample", "sample"},                    {"instrument", "instrument"},
    {"type of test*", "to_break"},           {NULL, NULL}};

/* Fields of line i split by d, in a fresh copy (*buf, freed by caller). */
static size_t fields_of(const struct mf_text *t, size_t i, char d, char **buf,
                        char **f, size_t max)
{
    *buf = strdup(t->line[i]);
    if (!*buf)
        return 0;
    size_t n = mf_split(*buf, d, f, max);
    if (n > max)
        n = max;
    while (n && f[n - 1][0] == '\0')
        n--; /* trailing delimiters */
    return n;
}

static int blank_line(const struct mf_text *t, size_t i)
{
    for (size_t k = 0; k < t->len[i]; k++) {
        char c = t->line[i][k];
        if (c != ' ' && c != '\t' && c != ';' && c != ',' && c != '"')
            return 0;
    }
    return 1;
}

/* A names row of width fields: none of them a number (a header repeated
 * before a block). */
static int names_row(const struct mf_text *t, size_t i, char d, size_t width)
{
    char *buf, *f[256];
    size_t n = fields_of(t, i, d, &buf, f, 256);
    int names = n == width;
    for (size_t k = 0; names && k < n; k++) {
        double v;
        names = mf_number_parse(f[k], strlen(f[k]), &v) != 0;
    }
    free(buf);
    return names;
}

static size_t numeric_width(const struct mf_text *t, size_t i, char d)
{
    /* a line without the delimiter is one field, never a data row (two
     * numbers at least): said without splitting it, which every candidate
     * delimiter but the file's would otherwise do on every line */
    if (!memchr(t->line[i], d, t->len[i]))
        return 0;
    char *buf, *f[256];
    size_t n = fields_of(t, i, d, &buf, f, 256);
    if (!mf_data_fields(f, n))
        n = 0;
    free(buf);
    return n;
}

char mf_find_data(const struct mf_text *t, size_t from, char d, char dec, size_t *a,
                  size_t *b)
{
    static const char cand[] = {'\t', ';', ',', ' '};
    size_t best = 0;
    char bestd = 0;
    for (size_t c = 0; c < sizeof cand; c++) {
        if ((d && cand[c] != d) || (!d && dec == ',' && cand[c] == ','))
            continue; /* a comma decimal mark is not the delimiter too */
        size_t i = from;
        /* a long file: look for the first run only in its first lines,
         * then measure that run to its end */
        while (i < t->nlines) {
            size_t w = blank_line(t, i) ? 0 : numeric_width(t, i, cand[c]);
            if (w < 2) {
                i++;
                continue;
            }
            size_t s = i, run = 0;
            while (i < t->nlines) {
                if (blank_line(t, i)) {
                    i++;
                    continue;
                }
                if (numeric_width(t, i, cand[c]) != w)
                    break;
                run++;
                i++;
                if (run > 64)
                    break; /* long enough to be the data */
            }
            if (run > best) {
                best = run;
                bestd = cand[c];
                *a = s;
                *b = i;
            }
            if (run > 64)
                break;
        }
    }
    return best >= 1 ? bestd : 0;
}

/* A row of units: every field short and unit-like ("(sec)", "[°C]",
 * "/mW", "mm", "%", "") or empty. */
static int units_row(char **f, size_t n)
{
    size_t known = 0;
    for (size_t k = 0; k < n; k++) {
        const char *s = f[k];
        size_t l = strlen(s);
        if (l == 0)
            continue;
        if (l > 14)
            return 0;
        char u[32];
        size_t a = 0, e = l;
        if (s[0] == '(' || s[0] == '[' || s[0] == '/')
            a = 1;
        if (e > a && (s[e - 1] == ')' || s[e - 1] == ']'))
            e--;
        snprintf(u, sizeof u, "%.*s", (int)(e - a), s + a);
        if (mf_unit_dimension(u) || a == 1)
            known++;
        else
            return 0;
    }
    return known > 0;
}

/* "key<delim>value<delim>unit" or "key: value" preamble lines. */
static void preamble(const struct mf_text *t, struct mf_table *tb, size_t a,
                     size_t b, char d)
{
    for (size_t i = a; i < b; i++) {
        if (blank_line(t, i))
            continue;
        char *buf, *f[16];
        size_t n = fields_of(t, i, d == ' ' ? '\t' : d, &buf, f, 16);
        if (n >= 2 && f[0][0]) {
            char val[512] = "";
            size_t o = 0;
            for (size_t k = 1; k < n && o < sizeof val - 2; k++)
                if (f[k][0])
                    o += (size_t)snprintf(val + o, sizeof val - o, "%s%s", o ? " " : "", f[k]);
            mf_table_meta(tb, f[0], val, (long)i + 1);
        } else if (n == 1) {
            const char *c = strchr(f[0], ':');
            if (c && c > f[0])
                mf_table_meta_n(tb, f[0], (size_t)(c - f[0]), c + 1, strlen(c + 1),
                                (long)i + 1);
            else if (!mf_table_meta_get(tb, "title"))
                mf_table_meta(tb, "title", f[0], (long)i + 1);
        }
        free(buf);
    }
}

/* Translates with the module's table and the common one; a key naming
 * its unit in brackets ("Specimen Width (mm)") gives the unit. */
static void translate(struct mf_table *tb, const struct mf_keymap *km)
{
    size_t n0 = tb->nmeta;
    for (size_t i = 0; i < n0; i++) {
        char *name, *unit;
        mf_name_unit(tb->meta[i].key, &name, &unit);
        if (name && unit && unit[0] && mf_unit_dimension(unit) &&
            strcmp(name, tb->meta[i].key) != 0 &&
            !strpbrk(tb->meta[i].value, "abcdfghijklnopqrstuvwxyz")) {
            char v[600];
            snprintf(v, sizeof v, "%s %s", tb->meta[i].value, unit);
            free(tb->meta[i].key);
            tb->meta[i].key = name;
            free(tb->meta[i].value);
            tb->meta[i].value = strdup(v);
            name = NULL;
        }
        free(name);
        free(unit);
    }
    if (km)
        mf_table_translate(tb, km);
    mf_table_translate(tb, mf_keys_common);
}

/* A names row of blank-separated columns: names may hold single blanks
 * ("Heat Flow [mW]"), so columns are split at runs of two or more blanks
 * or tabs where that gives the rows' width; otherwise at every blank, a
 * "(unit)" or "[unit]" token joining the name before it. */
static size_t blank_names(const struct mf_text *t, size_t i, size_t width, char **buf,
                          char **f, size_t max)
{
    *buf = strdup(t->line[i]);
    if (!*buf)
        return 0;
    char *p = *buf;
    size_t n = 0;
    while (*p && n < max) {
        while (*p == ' ' || *p == '\t')
            p++;
        if (!*p)
            break;
        f[n++] = p;
        while (*p && *p != '\t' && !(p[0] == ' ' && (p[1] == ' ' || p[1] == '\t' || !p[1])))
            p++;
        if (*p)
            *p++ = '\0';
    }
    if (n == width)
        return n;
    /* every blank, then with "(unit)" tokens joined to their names */
    char *b2 = strdup(t->line[i]), *g[256];
    if (!b2)
        return n;
    size_t m = mf_split(b2, ' ', g, 256);
    m = m > 256 ? 256 : m;
    size_t k = m;
    if (m != width) {
        k = 0;
        for (size_t j = 0; j < m; j++) {
            if (k && (g[j][0] == '(' || g[j][0] == '[')) {
                g[j][-1] = ' '; /* rejoin: the split wrote a NUL there */
                continue;
            }
            g[k++] = g[j];
        }
    }
    if (k != width || k > max) {
        free(b2);
        return n; /* the two-blank split, the most faithful */
    }
    free(*buf);
    *buf = b2;
    memcpy(f, g, k * sizeof *f);
    return k;
}

/* Where each blank-separated token of s ends (byte offsets). */
static size_t token_ends(const char *s, size_t *end, size_t max)
{
    size_t n = 0, i = 0;
    while (s[i] && n < max) {
        while (s[i] == ' ' || s[i] == '\t')
            i++;
        if (!s[i])
            break;
        while (s[i] && s[i] != ' ' && s[i] != '\t')
            i++;
        end[n++] = i;
    }
    return n;
}

/* A two-dimensional table, as sensors' tables are published (Pt100: a row
 * per 10 degC, a column per degree, 0 to 9): a header of consecutive
 * integers from 0 after a first cell, then rows whose first cells step
 * evenly.  Line i is the header candidate.  1 when it is one. */
static int two_d_table(const struct mf_text *t, size_t i, char d)
{
    if (i + 2 >= t->nlines)
        return 0;
    char *buf, *f[256];
    size_t n = fields_of(t, i, d, &buf, f, 256);
    int is = n >= 6;
    for (size_t k = 1; is && k < n; k++) {
        double v;
        is = mf_number_parse(f[k], strlen(f[k]), &v) == 0 && v == (double)(k - 1);
    }
    free(buf);
    double first[3];
    for (size_t r = 0; is && r < 3; r++) {
        n = fields_of(t, i + 1 + r, d, &buf, f, 256);
        is = n >= 2 && mf_number_parse(f[0], strlen(f[0]), &first[r]) == 0;
        free(buf);
    }
    return is && first[1] - first[0] > 0 && first[2] - first[1] == first[1] - first[0];
}

/* A table without a names row (a logger's bare columns): its columns named
 * by position, #1 to #N, for --map NAME=#N, and said.
 * Inputs:  a the first data line; d the delimiter
 * Returns: MF_OK with tb's columns and rows; else err says why. */
static int headerless(const struct mf_text *t, struct mf_table *tb, size_t a, char d,
                      mf_error *err)
{
    size_t width = numeric_width(t, a, d);
    char **names = calloc(width ? width : 1, sizeof *names);
    int rc = names ? MF_OK : mf_fail(err, MF_ENOMEM, "%s: out of memory", tb->name);
    for (size_t k = 0; rc == MF_OK && k < width; k++) {
        char nm[16];
        snprintf(nm, sizeof nm, "#%zu", k + 1);
        if (!(names[k] = strdup(nm)))
            rc = mf_fail(err, MF_ENOMEM, "%s: out of memory", tb->name);
    }
    if (rc == MF_OK && mf_table_columns(tb, width, names, NULL, 0) != MF_OK)
        rc = mf_fail(err, MF_ENOMEM, "%s: out of memory", tb->name);
    size_t end = a;
    if (rc == MF_OK)
        rc = mf_table_rows(tb, t, a, t->nlines, 1, 0, &end, err);
    if (rc == MF_OK)
        snprintf(tb->note, sizeof tb->note, "no names row: the columns are #1 to #%zu "
                 "(--map NAME=#N binds them)", width);
    for (size_t k = 0; names && k < width; k++)
        free(names[k]);
    free(names);
    return rc;
}

/* The fields of a header line i (names or units) split as the rows are:
 * blank-separated names aligned on width columns, else by d. */
static size_t header_fields(const struct mf_text *t, size_t i, char d, size_t width,
                            char **buf, char **f)
{
    return d == ' ' ? blank_names(t, i, width, buf, f, 256) : fields_of(t, i, d, buf, f, 256);
}

int mf_generic_parse(const struct mf_text *t, struct mf_table *tb,
                     const struct mf_generic_cfg *cfg, mf_error *err)
{
    size_t a, b;
    /* where the user placed the table (--data-line, --header-line), the
     * search starts there: a preamble of numbers above it is not taken */
    size_t from = tb->want_data > 0     ? (size_t)tb->want_data - 1
                  : tb->want_header > 0 ? (size_t)tb->want_header
                  : cfg                 ? cfg->skip_lines
                                        : 0;
    if (from >= t->nlines && (tb->want_data > 0 || tb->want_header > 0))
        return mf_fail(err, MF_EINPUT, "%s: --%s %ld is past the table's possible start (the "
                       "file has %zu lines); expected the line of the %s", tb->name,
                       tb->want_data > 0 ? "data-line" : "header-line",
                       tb->want_data > 0 ? tb->want_data : tb->want_header, t->nlines,
                       tb->want_data > 0 ? "table's first row" : "column names");
    char d = from < t->nlines ? mf_find_data(t, from, tb->delimiter, tb->decimal, &a, &b) : 0;
    if (!d && (tb->want_data > 0 || tb->want_header > 0))
        return mf_fail(err, MF_EINPUT, "%s:%zu: no rows of numbers from line %zu on%s (the "
                       "file has %zu lines); expected the table there (--%s)", tb->name,
                       from + 1, from + 1, tb->delimiter ? " split by the given delimiter" : "",
                       t->nlines, tb->want_data > 0 ? "data-line" : "header-line");
    if (!d)
        return mf_fail(err, MF_EINPUT,
                       "%s: no rows of numbers found%s%s",
                       tb->name, tb->delimiter ? " split by the given delimiter" : "",
                       tb->delimiter ? "" : " (tried tab, ';', ',' and blanks)");
    if (tb->want_data > 0 && a != from)
        return mf_fail(err, MF_EINPUT, "%s:%zu: --data-line %ld: '%.60s' is not the first row "
                       "of a table (the rows below it start on line %zu); expected a row of "
                       "numbers", tb->name, from + 1, tb->want_data, t->line[from], a + 1);
    tb->delimiter = d;
    /* a sensor's published two-dimensional table is not a recording */
    for (size_t i = a > 0 ? a - 1 : a; i <= a; i++)
        if (two_d_table(t, i, d))
            return mf_fail(err, MF_EINPUT,
                           "%s:%zu: a two-dimensional table (a row per step of the first "
                           "column, a column per units digit 0-9, as a sensor's table is "
                           "published), not a recording; expected one reading per row "
                           "(write each cell as its own row: value of the first column "
                           "plus the column's digit)", tb->name, i + 1);
    size_t h = a;
    while (h > 0 && blank_line(t, h - 1))
        h--;
    if (h == 0 || tb->want_header < 0)
        return headerless(t, tb, a, d, err);
    char *b1 = NULL, *b2 = NULL, *f1[256], *f2[256];
    size_t width = numeric_width(t, a, d);
    size_t n1 = 0, n2, hline = h - 1, uline = h - 1, pre_end = h - 1;
    char **names = f2, **units = NULL;
    size_t nn;
    if (tb->want_header > 0) {
        /* the names on the given line, and a units row under them */
        hline = pre_end = (size_t)tb->want_header - 1;
        if (hline >= a)
            return mf_fail(err, MF_EINPUT, "%s:%zu: --header-line %ld is not above the "
                           "table (its first row is line %zu); expected the line of the "
                           "column names", tb->name, hline + 1, tb->want_header, a + 1);
        n1 = header_fields(t, hline, d, width, &b1, f1);
        names = f1;
        nn = n1;
        uline = hline + 1;
        while (uline < a && blank_line(t, uline))
            uline++;
        n2 = 0;
        if (uline < a) {
            n2 = header_fields(t, uline, d, width, &b2, f2);
            if (units_row(f2, n2))
                units = f2;
            else
                n2 = 0;
        }
    } else {
        n2 = header_fields(t, h - 1, d, width, &b2, f2);
        nn = n2;
    }
    if (!tb->want_header && units_row(f2, n2) && h >= 2) {
        size_t h1 = h - 1;
        while (h1 > 0 && blank_line(t, h1 - 1))
            h1--;
        if (h1 > 0) {
            n1 = header_fields(t, h1 - 1, d, width, &b1, f1);
            names = f1;
            nn = n1;
            units = f2;
            hline = h1 - 1;
            pre_end = h1 - 1;
        }
    }
    int rc = MF_OK;
    char *pad[256];
    size_t np = 0;
    /* a units row may be shorter than the names ("s °C %" under four) */
    char *u[256];
    for (size_t k = 0; k < nn && k < 256; k++)
        u[k] = units && k < n2 && (n2 >= nn || d != ' ') ? units[k] : (char *)"";
    if (units && d == ' ' && n2 < nn) {
        /* fixed-width columns with a shorter units row (STARe: no unit
         * under "Index"): each unit belongs to the name it ends under */
        size_t en[256], eu[256];
        size_t kn = token_ends(t->line[hline], en, 256);
        size_t ku = token_ends(t->line[uline], eu, 256);
        for (size_t k = 0; k < ku && k < n2 && kn == nn; k++) {
            size_t best = 0;
            for (size_t j = 1; j < kn; j++)
                if ((en[j] > eu[k] ? en[j] - eu[k] : eu[k] - en[j]) <
                    (en[best] > eu[k] ? en[best] - eu[k] : eu[k] - en[best]))
                    best = j;
            u[best] = units[k];
        }
    }
    /* a counter column the names row does not name (DIL 805) */
    if (nn + 1 == width) {
        memmove(names + 1, names, nn * sizeof *names);
        memmove(u + 1, u, nn * sizeof *u);
        names[0] = pad[np++] = strdup("No.");
        u[0] = (char *)"";
        nn++;
    }
    if (nn < width) {
        rc = mf_fail(err, MF_EINPUT,
                     "%s:%zu: the header names %zu column%s but the rows on "
                     "line %zu hold %zu; expected a name for every column",
                     tb->name, hline + 1, nn, nn == 1 ? "" : "s", a + 1, width);
        goto done;
    }
    nn = width;
    if (cfg && cfg->units_default)
        for (size_t k = 0; k < nn; k++) {
            if (u[k][0] || strchr(names[k], '(') || strchr(names[k], '['))
                continue;
            for (const char *const *p = cfg->units_default; *p; p += 2)
                if (strcasecmp(p[0], names[k]) == 0)
                    u[k] = (char *)p[1];
        }
    if ((rc = mf_table_columns(tb, nn, names, units || (cfg && cfg->units_default) ? u : NULL,
                               (long)hline + 1)) != MF_OK) {
        rc = mf_fail(err, MF_ENOMEM, "%s: out of memory", tb->name);
        goto done;
    }
    preamble(t, tb, cfg ? cfg->skip_lines : 0, pre_end, d);
    translate(tb, cfg ? cfg->keymap : NULL);
    /* rows, then any further block of the same width: a new block where a
     * names row (a repeated header) or a blank line marks it, else the
     * lines between are rows that cannot be read inside one table (a
     * stray text line in a ramp, a logger's error), refused with their
     * line unless the user allows leaving them out */
    int block = 0;
    size_t i = a, end, skipped = 0, first_skip = 0;
    for (;;) {
        if ((rc = mf_table_rows(tb, t, i, t->nlines, 1, block, &end, err)) != MF_OK)
            goto done;
        i = end;
        int marked = 0;
        while (i < t->nlines && (blank_line(t, i) || numeric_width(t, i, d) != width)) {
            marked |= blank_line(t, i) || names_row(t, i, d, width);
            i++;
        }
        if (i >= t->nlines)
            break;
        if (!marked) {
            if (!tb->skip_bad_rows) {
                rc = mf_fail(err, MF_EINPUT,
                             "%s:%zu: '%.60s' is not a row of the table (lines %zu and %zu "
                             "around it are); expected %zu numbers: --skip-bad-rows leaves "
                             "such lines out", tb->name, end + 1, t->line[end], a + 1, i + 1,
                             width);
                goto done;
            }
            if (!skipped++)
                first_skip = end + 1;
            continue; /* the same block goes on */
        }
        block++;
    }
    if (skipped)
        snprintf(tb->note, sizeof tb->note, "%zu line%s inside the table that %s left out "
                 "(--skip-bad-rows), the first line %zu", skipped,
                 skipped == 1 ? "" : "s", skipped == 1 ? "is not a row" : "are not rows",
                 first_skip);
    if (end < t->nlines) {
        size_t l = strlen(tb->note);
        snprintf(tb->note + l, sizeof tb->note - l, "%slines %zu-%zu after the data are not rows",
                 l ? "; " : "", end + 1, t->nlines);
    }
done:
    for (size_t k = 0; k < np; k++)
        free(pad[k]);
    free(b1);
    free(b2);
    return rc;
}

static int detect(const struct mf_text *t)
{
    (void)t;
    return 1; /* the fallback */
}

static int parse(const struct mf_text *t, struct mf_table *tb, mf_error *err)
{
    return mf_generic_parse(t, tb, NULL, err);
}

const struct mf_format mf_fmt_generic = {"generic delimited text", detect, parse};
