/* The table an export parses into, and the pieces every format module
 * shares: field splitting, delimiter and decimal-mark sniffing, "Name
 * (unit)" headers, header-key translation and the one row loop. */
#define _GNU_SOURCE /* strdup, strndup, strncasecmp */
#include "internal.h"
#include "matfit/bigalloc.h"

#include <assert.h>
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

void mf_table_free(struct mf_table *tb)
{
    for (size_t i = 0; i < tb->nmeta; i++) {
        free(tb->meta[i].key);
        free(tb->meta[i].value);
    }
    free(tb->meta);
    for (size_t j = 0; j < tb->ncols; j++) {
        free(tb->cols[j].name);
        free(tb->cols[j].unit);
        free(tb->cols[j].v);
        free(tb->cols[j].bad_text);
    }
    free(tb->cols);
    free(tb->row_line);
    free(tb->marker);
    tb->meta = NULL;
    tb->cols = NULL;
    tb->row_line = NULL;
    tb->marker = NULL;
    tb->nmeta = tb->ncols = tb->nrows = 0;
}

static char *trim_n(const char *s, size_t n)
{
    while (n && (isspace((unsigned char)*s) || *s == '"')) {
        s++;
        n--;
    }
    while (n && (isspace((unsigned char)s[n - 1]) || s[n - 1] == '"'))
        n--;
    return strndup(s, n);
}

const char *mf_table_meta_get(const struct mf_table *tb, const char *key)
{
    for (size_t i = 0; i < tb->nmeta; i++)
        if (strcmp(tb->meta[i].key, key) == 0)
            return tb->meta[i].value;
    return NULL;
}

int mf_table_meta_n(struct mf_table *tb, const char *key, size_t klen,
                    const char *value, size_t vlen, long line)
{
    char *k = trim_n(key, klen), *v = trim_n(value, vlen);
    if (!k || !v || !*k || mf_table_meta_get(tb, k)) {
        int rc = (!k || !v) ? MF_ENOMEM : MF_OK;
        free(k);
        free(v);
        return rc;
    }
    if (tb->nmeta == tb->capmeta) {
        size_t cap = tb->capmeta ? 2 * tb->capmeta : 16;
        struct mf_tmeta *m = realloc(tb->meta, cap * sizeof *m);
        if (!m) {
            free(k);
            free(v);
            return MF_ENOMEM;
        }
        tb->meta = m;
        tb->capmeta = cap;
    }
    tb->meta[tb->nmeta++] = (struct mf_tmeta){k, v, line};
    return MF_OK;
}

int mf_table_meta(struct mf_table *tb, const char *key, const char *value,
                  long line)
{
    return mf_table_meta_n(tb, key, strlen(key), value, strlen(value), line);
}


/* Non-zero when u[0..un) is an instrument's channel label ("Strain 1",
 * "Ch 2", "Extensometer 1"): a word and a number, not a unit. */
static int channel_label(const char *u, size_t un)
{
    size_t k = 0;
    while (k < un && isspace((unsigned char)u[k]))
        k++;
    static const char *const chan[] = {"strain", "extensometer", "channel", "ch"};
    for (size_t c = 0; c < sizeof chan / sizeof chan[0]; c++) {
        size_t cl = strlen(chan[c]);
        if (un - k > cl && strncasecmp(u + k, chan[c], cl) == 0) {
            size_t d = k + cl;
            while (d < un && u[d] == ' ')
                d++;
            size_t digits = d;
            while (digits < un && isdigit((unsigned char)u[digits]))
                digits++;
            if (digits > d && digits == un)
                return 1;
        }
    }
    return 0;
}

/* "Temperature [°C]", "Time (min)", "temp(°C)", "Temp./°C", "Mass/%":
 * the name and the unit.  A '/' separates a unit only when what follows
 * is short and has no blank-separated words (NETZSCH writes
 * "Gas Flow(purge2)/(ml/min)"). */
void mf_name_unit(const char *s, char **name, char **unit)
{
    size_t n = strlen(s);
    while (n && isspace((unsigned char)s[n - 1]))
        n--;
    const char *u = NULL;
    size_t un = 0, nn = n;
    if (n && (s[n - 1] == ')' || s[n - 1] == ']')) {
        char open = s[n - 1] == ')' ? '(' : '[';
        int depth = 0;
        for (size_t i = n; i-- > 0;) {
            if (s[i] == s[n - 1])
                depth++;
            else if (s[i] == open && --depth == 0) {
                u = s + i + 1;
                un = n - 1 - (i + 1);
                nn = i;
                break;
            }
        }
        /* "Gas Flow(purge2)/(ml/min)": the unit follows a '/' */
        if (u && nn && s[nn - 1] == '/')
            nn--;
    }
    if (!u) {
        const char *sl = strrchr(s, '/');
        if (sl && sl > s && (size_t)(s + n - sl) <= 12 && !memchr(sl, ' ', (size_t)(s + n - sl))) {
            u = sl + 1;
            un = (size_t)(s + n - u);
            nn = (size_t)(sl - s);
        }
    }
    /* "Tensile strain (Strain 1)": an extensometer's channel in the
     * parentheses, not a unit (Instron Bluehill); the name keeps it out,
     * also before a unit ("Tensile strain (Strain 1) (mm/mm)") */
    if (u && channel_label(u, un)) {
        u = NULL;
    } else if (u) {
        size_t e = nn;
        while (e > 0 && s[e - 1] == ' ')
            e--;
        size_t o = e;
        while (o > 0 && s[o - 1] != '(')
            o--;
        if (e > 1 && s[e - 1] == ')' && o > 0 && channel_label(s + o, e - 1 - o))
            nn = o - 1;
    }
    *name = trim_n(s, nn);
    *unit = u ? trim_n(u, un) : strdup("");
}

int mf_table_columns(struct mf_table *tb, size_t n, char *const *names,
                     char *const *units, long header_line)
{
    tb->cols = calloc(n ? n : 1, sizeof *tb->cols);
    if (!tb->cols)
        return MF_ENOMEM;
    tb->ncols = n;
    for (size_t j = 0; j < n; j++) {
        struct mf_tcol *c = &tb->cols[j];
        if (units && units[j] && units[j][0]) {
            char *u = trim_n(units[j], strlen(units[j]));
            /* a units row writes "(sec)", "[°C]", "/°C" */
            if (u && (u[0] == '(' || u[0] == '[' || u[0] == '/')) {
                size_t l = strlen(u);
                memmove(u, u + 1, l);
                if (l > 1 && (u[l - 2] == ')' || u[l - 2] == ']'))
                    u[l - 2] = '\0';
            }
            c->name = trim_n(names[j], strlen(names[j]));
            c->unit = u;
        } else {
            mf_name_unit(names[j] ? names[j] : "", &c->name, &c->unit);
        }
        if (!c->name || !c->unit)
            return MF_ENOMEM;
    }
    tb->header_line = header_line;
    return MF_OK;
}

size_t mf_split(char *line, char delim, char **field, size_t max)
{
    size_t nf = 0;
    char *p = line;
    if (delim == ' ') {
        for (;;) {
            while (*p == ' ' || *p == '\t')
                p++;
            if (!*p)
                break;
            char *a = p;
            if (*p == '"') {
                a = ++p;
                while (*p && *p != '"')
                    p++;
                if (*p)
                    *p++ = '\0';
            }
            while (*p && *p != ' ' && *p != '\t')
                p++;
            if (*p)
                *p++ = '\0';
            if (nf < max)
                field[nf] = a;
            nf++;
        }
        return nf;
    }
    for (;;) {
        while (*p == ' ' || (*p == '\t' && delim != '\t'))
            p++;
        char *a = p, *e;
        if (*p == '"') {
            a = ++p;
            while (*p && !(*p == '"' && p[1] != '"'))
                p += *p == '"' ? 2 : 1;
            e = p;
            if (*p)
                p++;
            while (*p && *p != delim)
                p++;
        } else {
            while (*p && *p != delim)
                p++;
            e = p;
            while (e > a && (e[-1] == ' ' || (e[-1] == '\t' && delim != '\t')))
                e--;
        }
        int more = *p == delim;
        *e = '\0';
        if (nf < max)
            field[nf] = a;
        nf++;
        if (!more)
            break;
        p++;
    }
    return nf;
}

static int grouped(const char *s, char dec, char mark, double *v);

int mf_data_fields(char *const *f, size_t n)
{
    size_t num = 0;
    double v;
    for (size_t k = 0; k < n; k++) {
        size_t l = strlen(f[k]);
        if (mf_number_parse(f[k], l, &v) == 0 || mf_number_parse_dec(f[k], l, ',', &v) == 0 ||
            grouped(f[k], '.', 0, &v) == 0 || grouped(f[k], ',', 0, &v) == 0 ||
            grouped(f[k], '.', '\'', &v) == 0 || grouped(f[k], ',', '\'', &v) == 0)
            num++;
    }
    return num >= 2 && 3 * num >= 2 * n;
}

static int is_num_dec(const char *s, size_t n, char dec)
{
    double v;
    if (dec)
        return mf_number_parse_dec(s, n, dec, &v) == 0;
    return mf_number_parse(s, n, &v) == 0 || mf_number_parse_dec(s, n, ',', &v) == 0;
}

int mf_line_numeric(const char *line, char delim, char dec, size_t min)
{
    char tmp[4096];
    size_t n = strlen(line);
    if (n >= sizeof tmp)
        n = sizeof tmp - 1;
    memcpy(tmp, line, n);
    tmp[n] = '\0';
    char *f[256];
    size_t nf = mf_split(tmp, delim, f, 256);
    if (nf > 256)
        nf = 256;
    size_t good = 0;
    for (size_t i = 0; i < nf; i++) {
        size_t l = strlen(f[i]);
        if (l == 0 && i + 1 == nf)
            continue; /* a trailing delimiter */
        if (!is_num_dec(f[i], l, dec))
            return 0;
        good++;
    }
    return good >= min;
}

/* A number with its thousands grouped ("1,004.80328" in a quoted field of
 * a comma-delimited Instron export; "1.004,5"; "1 004,5"): mark the
 * grouping character (0: the one of ',' and '.' that is not the decimal
 * mark, and then only as digits in groups of three, so that "1,5" or
 * "12,34" never lose a mark); the digits then parsed as usual.  0 and *v,
 * or -1 (not such a number). */
static int grouped(const char *s, char dec, char mark, double *v)
{
    if (!mark)
        mark = dec == ',' ? '.' : ',';
    if (mark == dec)
        return -1;
    char buf[96];
    size_t n = 0, run = 0, groups = 0;
    int in_int = 1, lead = 1, seen_mark = 0;
    for (const char *p = s; *p; p++) {
        if (n + 1 >= sizeof buf)
            return -1;
        if (*p == mark && in_int) {
            /* a group mark needs a digit before it and, in groups of three,
             * a first group of 1-3 digits */
            if (lead || (seen_mark ? run != 3 : run < 1 || run > 3))
                return -1;
            seen_mark = 1;
            run = 0;
            groups++;
            continue;
        }
        if (*p >= '0' && *p <= '9') {
            run++;
            lead = 0;
        } else if (*p == dec || *p == 'e' || *p == 'E') {
            if (seen_mark && in_int && run != 3)
                return -1;
            in_int = 0;
        } else if ((*p == '-' || *p == '+') && lead) {
            /* a sign */
        } else if (*p != ' ' || mark == ' ') {
            if (*p != ' ')
                return -1;
        }
        buf[n++] = *p;
    }
    if (!groups || (in_int && run != 3))
        return -1;
    return mf_number_parse_dec(buf, n, dec, v);
}

/* The decimal mark, from the cells of lines [a, b): a comma is a decimal
 * mark when some cell reads "0,5" or has other than three digits after
 * it (a thousands separator groups three); 0 when the cells cannot tell. */
static char sniff_decimal(const struct mf_text *t, size_t a, size_t b, char delim,
                          int *ambiguous)
{
    int point = 0, comma = 0, group = 0;
    size_t seen = 0;
    *ambiguous = 0;
    if (delim == ',')
        return '.';
    for (size_t i = a; i < b && seen < 400; i++) {
        const char *s = t->line[i];
        size_t n = t->len[i];
        if (!n)
            continue;
        seen++;
        for (size_t k = 0; k < n; k++) {
            if (s[k] == '.' && k + 1 < n && isdigit((unsigned char)s[k + 1]))
                point = 1;
            if (s[k] == ',' && k > 0 && isdigit((unsigned char)s[k - 1]) && k + 1 < n &&
                isdigit((unsigned char)s[k + 1])) {
                size_t d = 0;
                while (k + 1 + d < n && isdigit((unsigned char)s[k + 1 + d]))
                    d++;
                size_t st = k;
                while (st > 0 && isdigit((unsigned char)s[st - 1]))
                    st--;
                int lead0 = s[st] == '0' && k - st == 1;
                if (d != 3 || lead0)
                    comma = 1;
                else
                    group = 1;
            }
        }
    }
    if (comma && !point)
        return ',';
    if (point && !comma && !group)
        return '.';
    if (point && group && !comma)
        *ambiguous = 1; /* "1,234.5": grouping with a point */
    if (!point && !comma && group)
        *ambiguous = 1; /* "1,234" alone */
    if (point && comma)
        *ambiguous = 1;
    return *ambiguous ? 0 : '.';
}

/* Room for `want` rows at least (the columns, line numbers and markers
 * resized together); MF_ENOMEM leaves what was there. */
static int reserve(struct mf_table *tb, size_t want)
{
    if (want <= tb->caprows)
        return MF_OK;
    size_t cap = want;
    long *rl = mf_big_realloc(tb->row_line, cap * sizeof *rl);
    if (!rl)
        return MF_ENOMEM;
    tb->row_line = rl;
    int *mk = mf_big_realloc(tb->marker, cap * sizeof *mk);
    if (!mk)
        return MF_ENOMEM;
    tb->marker = mk;
    for (size_t j = 0; j < tb->ncols; j++) {
        double *v = mf_big_realloc(tb->cols[j].v, cap * sizeof *v);
        if (!v)
            return MF_ENOMEM;
        tb->cols[j].v = v;
    }
    tb->caprows = cap;
    return MF_OK;
}

static int grow(struct mf_table *tb)
{
    if (tb->nrows < tb->caprows)
        return MF_OK;
    return reserve(tb, tb->caprows ? 2 * tb->caprows : 1024);
}

/* One row of plain numbers read in place, the common case at speed: a
 * delimiter other than white space, no quote, exactly the header's count
 * of fields, each a number in the table's decimal mark (spaces about a
 * field, and tabs where they are not the delimiter, trimmed as mf_split
 * trims them).  1 with v[] filled, 0 where the row needs the general path
 * (a quote, grouping, a missing or extra field, text, a bad number). */
static int plain_row(const struct mf_table *tb, const char *s, size_t n, double *v)
{
    char d = tb->delimiter;
    if (d == ' ' || tb->ncols < 2 || memchr(s, '"', n))
        return 0;
    const char *p = s, *end = s + n;
    for (size_t j = 0; j < tb->ncols; j++) {
        const char *q = memchr(p, d, (size_t)(end - p));
        if (!q) {
            if (j + 1 != tb->ncols)
                return 0; /* too few fields */
            q = end;
        } else if (j + 1 == tb->ncols) {
            return 0; /* more fields than the header's */
        }
        const char *a = p, *e = q;
        while (a < e && (*a == ' ' || (*a == '\t' && d != '\t')))
            a++;
        while (e > a && (e[-1] == ' ' || (e[-1] == '\t' && d != '\t')))
            e--;
        if (e == a || mf_number_parse_dec(a, (size_t)(e - a), tb->decimal, &v[j]) != 0)
            return 0;
        p = q + 1;
    }
    return 1;
}

int mf_table_rows(struct mf_table *tb, const struct mf_text *t, size_t a,
                  size_t b, int stop_at_text, int marker, size_t *end,
                  mf_error *err)
{
    /* every module decides the delimiter before its rows (the generic one
     * by the longest run of numeric rows, mf_find_data) */
    assert(tb->delimiter);
    if (!tb->decimal) {
        int amb;
        tb->decimal = sniff_decimal(t, a, b, tb->delimiter, &amb);
        if (amb)
            return mf_fail(err, MF_EINPUT,
                           "%s:%zu: the decimal mark cannot be told from the "
                           "numbers (a comma with three digits after it may "
                           "group thousands); --decimal , or --decimal . decides",
                           tb->name, a + 1);
    }
    size_t maxf = tb->ncols + 8;
    char **f = malloc(maxf * sizeof *f);
    size_t cap = 256;
    char *tmp = malloc(cap);
    if (!f || !tmp) {
        free(f);
        free(tmp);
        return mf_fail(err, MF_ENOMEM, "%s: out of memory", tb->name);
    }
    int rc = MF_OK;
    size_t i;
    /* the columns sized once for every line the range can hold (no
     * doubling, no copies of a growing column) */
    double *vals = malloc(tb->ncols * sizeof *vals);
    if (!vals || reserve(tb, tb->nrows + (b > a ? b - a : 0)) != MF_OK) {
        free(f);
        free(tmp);
        free(vals);
        return mf_fail(err, MF_ENOMEM, "%s: out of memory", tb->name);
    }
    for (i = a; i < b; i++) {
        size_t n = t->len[i];
        const char *s = t->line[i];
        size_t lead = 0;
        while (lead < n && (s[lead] == ' ' || s[lead] == '\t'))
            lead++;
        if (lead == n)
            continue;
        if (plain_row(tb, s, n, vals)) {
            for (size_t j = 0; j < tb->ncols; j++)
                tb->cols[j].v[tb->nrows] = vals[j];
            tb->row_line[tb->nrows] = (long)i + 1;
            tb->marker[tb->nrows] = marker;
            tb->nrows++;
            continue;
        }
        if (n + 1 > cap) {
            cap = 2 * (n + 1);
            char *nt = realloc(tmp, cap);
            if (!nt) {
                rc = mf_fail(err, MF_ENOMEM, "%s: out of memory", tb->name);
                break;
            }
            tmp = nt;
        }
        memcpy(tmp, s, n + 1);
        size_t nf = mf_split(tmp, tb->delimiter, f, maxf);
        size_t stored = nf < maxf ? nf : maxf;
        /* a trailing delimiter gives one empty field more */
        while (stored > tb->ncols && stored && f[stored - 1][0] == '\0')
            stored--;
        if (stop_at_text && !mf_data_fields(f, stored))
            break;
        if (stored < tb->ncols) {
            rc = mf_fail(err, MF_EINPUT,
                         "%s:%zu: row has %zu field%s; expected %zu as in the "
                         "header on line %ld",
                         tb->name, i + 1, stored, stored == 1 ? "" : "s",
                         tb->ncols, tb->header_line);
            break;
        }
        if ((rc = grow(tb)) != MF_OK) {
            rc = mf_fail(err, MF_ENOMEM, "%s: out of memory", tb->name);
            break;
        }
        for (size_t j = 0; j < tb->ncols; j++) {
            struct mf_tcol *c = &tb->cols[j];
            double v;
            int pr = mf_number_parse_dec(f[j], strlen(f[j]), tb->decimal, &v);
            if (pr != 0)
                pr = grouped(f[j], tb->decimal, tb->thousands, &v);
            if (pr != 0) {
                v = NAN;
                if (!c->bad_line) {
                    c->bad_line = (long)i + 1;
                    c->bad_text = strndup(f[j], 40);
                }
            }
            c->v[tb->nrows] = v;
        }
        tb->row_line[tb->nrows] = (long)i + 1;
        tb->marker[tb->nrows] = marker;
        tb->nrows++;
    }
    free(f);
    free(tmp);
    free(vals);
    if (end)
        *end = i;
    return rc;
}

static int key_matches(const char *pat, const char *key)
{
    size_t pl = strlen(pat);
    if (pl && pat[pl - 1] == '*')
        return strncasecmp(pat, key, pl - 1) == 0;
    return strcasecmp(pat, key) == 0;
}

void mf_table_translate(struct mf_table *tb, const struct mf_keymap *map)
{
    size_t n0 = tb->nmeta;
    for (size_t i = 0; i < n0; i++)
        for (const struct mf_keymap *m = map; m->src; m++) {
            if (!key_matches(m->src, tb->meta[i].key))
                continue;
            const char *val = tb->meta[i].value;
            const char *us = strrchr(m->dst, '_');
            double x, sc, of;
            char num[64], unit[32] = "";
            /* "20.8210 mg", "15,0(K/min)", "4.28": a number, then a unit */
            size_t k = 0;
            while (val[k] && (isdigit((unsigned char)val[k]) || val[k] == '.' ||
                              val[k] == ',' || val[k] == '-' || val[k] == '+' ||
                              val[k] == 'e' || val[k] == 'E') && k < sizeof num - 1) {
                num[k] = val[k];
                k++;
            }
            num[k] = '\0';
            while (k && (num[k - 1] == 'e' || num[k - 1] == 'E' || num[k - 1] == ','))
                num[--k] = '\0';
            const char *rest = val + k;
            while (*rest == ' ' || *rest == '(' || *rest == '[')
                rest++;
            size_t ul = strcspn(rest, ")] \t");
            if (ul >= sizeof unit)
                ul = sizeof unit - 1;
            memcpy(unit, rest, ul);
            unit[ul] = '\0';
            if (strcmp(m->dst, "to_break") == 0) {
                /* "Pull-to-failure", "tensile to break": the recording's
                 * end is the specimen's break (its maximum, ASTM D412's
                 * tensile strength) */
                int brk = strcasestr(val, "failure") || strcasestr(val, "break") ||
                          strcasestr(val, "rupture");
                mf_table_meta(tb, m->dst, brk ? "yes" : "no", tb->meta[i].line);
                break;
            }
            if (!us || strcmp(m->dst, "exo") == 0 || strcmp(m->dst, "specimen") == 0 ||
                strcmp(m->dst, "sample") == 0 || strcmp(m->dst, "material") == 0 ||
                strcmp(m->dst, "standard") == 0 || strcmp(m->dst, "instrument") == 0) {
                mf_table_meta(tb, m->dst, val, tb->meta[i].line);
                break;
            }
            if (mf_number_parse_dec(num, strlen(num), strchr(num, ',') ? ',' : '.', &x) != 0)
                break; /* "nicht bekannt": not a value */
            if (unit[0] && mf_unit_factor(unit, m->dst, &sc, &of) == 0)
                x = sc * x + of;
            char buf[64];
            snprintf(buf, sizeof buf, "%.10g", x);
            mf_table_meta(tb, m->dst, buf, tb->meta[i].line);
            break;
        }
}

void mf_table_markers_from(struct mf_table *tb, const char *column)
{
    for (size_t j = 0; j < tb->ncols; j++)
        if (strcasecmp(tb->cols[j].name, column) == 0)
            for (size_t i = 0; i < tb->nrows; i++)
                tb->marker[i] = mf_marker_of(tb->cols[j].v[i]);
}
