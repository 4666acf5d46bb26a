/* mf_dataset_open: a contract file read exactly, any other file detected,
 * parsed by its format module and mapped onto the contract; then the user's
 * metadata, the sidecar, the segment. */
#define _GNU_SOURCE
#include "internal.h"
#include "matfit/sha256.h"

#include <errno.h>
#include <regex.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>

#include "matfit/slurp.h"
#include "matfit/stats.h"

/* mf_dataset_open's own flag (above the public ones): the text is a
 * contract-style file read as an export with the options given */
#define READ_CONTRACT_STYLE (1u << 24)

int mf_map_columns(const struct mf_table *tb, const mf_read_opts *o, mf_dataset *ds,
                   struct mf_source_owned *src, mf_error *err);
const char *mf_map_infer_kind(const struct mf_table *tb);

static const struct mf_format *const formats[] = {
    &mf_fmt_ta,      &mf_fmt_netzsch, &mf_fmt_mettler, &mf_fmt_perkinelmer,
    &mf_fmt_setaram, &mf_fmt_dil,     &mf_fmt_mts,     &mf_fmt_zwick,
    &mf_fmt_instron, &mf_fmt_generic};
#define NFORMATS (sizeof formats / sizeof formats[0])

/* ---- the source description ----------------------------------------- */

const char *mf_source_str(struct mf_source_owned *s, const char *str)
{
    char **a = realloc(s->strings, (s->nstrings + 1) * sizeof *a);
    if (!a)
        return "";
    s->strings = a;
    char *d = strdup(str ? str : "");
    if (!d)
        return "";
    a[s->nstrings++] = d;
    return d;
}

void mf_source_free(struct mf_source_owned *s)
{
    if (!s)
        return;
    for (size_t i = 0; i < s->nstrings; i++)
        free(s->strings[i]);
    free(s->strings);
    free(s->cols);
    free(s->segs);
    free(s);
}

/* ---- the sidecar ------------------------------------------------------- */

/* FILE.meta: "# key = value" (or "key = value") lines, "map NAME = HEADER"
 * lines, and the reader's settings kind/test, delimiter, decimal, segment.
 * Its entries are kept in sc (strings owned by sc->buf). */
struct sidecar {
    char *path, *buf;
    const char *recipe; /* a folder recipe that applies (its path), or NULL */
    const char *kind, *segment;
    char delimiter, decimal;
    const char **meta, **map;
    size_t nmeta, nmap;
    long *meta_line;
};

static void sidecar_free(struct sidecar *sc)
{
    free(sc->path);
    free(sc->buf);
    free(sc->meta);
    free(sc->map);
    free(sc->meta_line);
}

/* Inputs:  path  the export (its sidecar is path.meta)
 * Outputs: *sc  the sidecar's metadata and maps (cleared first; sidecar_free)
 * Returns: MF_OK (also when there is none: sc->path NULL); MF_EINPUT for
 *          a sidecar that is there but cannot be read, MF_ENOMEM. */
static int sidecar_read(const char *path, struct sidecar *sc, mf_error *err)
{
    memset(sc, 0, sizeof *sc);
    size_t l = strlen(path);
    sc->path = malloc(l + 6);
    if (!sc->path)
        return mf_fail(err, MF_ENOMEM, "%s: out of memory", path);
    memcpy(sc->path, path, l);
    memcpy(sc->path + l, ".meta", 6);
    /* no sidecar: nothing to read; one that is there is read or refused,
     * never skipped (the fit would run on the export's own values) */
    struct stat st, ls;
    if (lstat(sc->path, &ls) != 0) {
        free(sc->path);
        sc->path = NULL;
        return MF_OK;
    }
    if (stat(sc->path, &st) != 0)
        return mf_fail(err, MF_EINPUT, "%s: a symbolic link to nothing; expected the sidecar "
                       "of %s (or --no-sidecar)", sc->path, path);
    if (!S_ISREG(st.st_mode))
        return mf_fail(err, MF_EINPUT, "%s: not a regular file (a folder, a FIFO or a device); "
                       "expected the sidecar of %s as text (or --no-sidecar)", sc->path, path);
    if (st.st_size >= (1 << 20))
        return mf_fail(err, MF_EINPUT, "%s: %lld bytes; a sidecar holds key = value lines, at "
                       "most 1 MiB (or --no-sidecar)", sc->path, (long long)st.st_size);
    if (S_ISLNK(ls.st_mode)) {
        /* a link to another sidecar is one, a link to any other file
         * (its lines would be copied into the parameter file's provenance)
         * is not */
        char *t = realpath(sc->path, NULL);
        size_t tl = t ? strlen(t) : 0;
        int meta = tl > 5 && strcmp(t + tl - 5, ".meta") == 0;
        free(t);
        if (!meta)
            return mf_fail(err, MF_EINPUT, "%s: a symbolic link to a file that is not a "
                           ".meta sidecar; expected a sidecar (or --no-sidecar)", sc->path);
    }
    FILE *fp = fopen(sc->path, "rb");
    if (!fp)
        return mf_fail(err, MF_EIO, "%s: cannot read: %s (or --no-sidecar)", sc->path,
                       strerror(errno));
    size_t len;
    char *raw = NULL;
    int rc = mf_slurp(fp, sc->path, 0, &raw, &len, err);
    fclose(fp);
    if (rc != MF_OK)
        return rc;
    /* a NUL-terminated copy: the lines are cut in place */
    sc->buf = malloc(len + 1);
    if (!sc->buf) {
        free(raw);
        return mf_fail(err, MF_ENOMEM, "%s: out of memory", sc->path);
    }
    memcpy(sc->buf, raw, len);
    sc->buf[len] = '\0';
    free(raw);
    if (memchr(sc->buf, '\0', len))
        return mf_fail(err, MF_EINPUT, "%s: holds a NUL byte; expected text", sc->path);
    size_t nl = 1;
    for (size_t i = 0; i < len; i++)
        nl += sc->buf[i] == '\n';
    sc->meta = calloc(nl, sizeof *sc->meta);
    sc->map = calloc(nl, sizeof *sc->map);
    sc->meta_line = calloc(nl, sizeof *sc->meta_line);
    if (!sc->meta || !sc->map || !sc->meta_line)
        return mf_fail(err, MF_ENOMEM, "%s: out of memory", sc->path);
    long line = 0;
    for (char *s = sc->buf, *next; s && *s; s = next) {
        line++;
        next = strchr(s, '\n');
        if (next)
            *next++ = '\0';
        size_t n = strlen(s);
        while (n && (s[n - 1] == '\r' || s[n - 1] == ' ' || s[n - 1] == '\t'))
            s[--n] = '\0';
        int hash = 0;
        while (*s == ' ' || *s == '\t' || *s == '#')
            hash |= *s++ == '#';
        if (!*s || (hash && !strpbrk(s, "=:")))
            continue; /* blank, or a comment */
        int is_map = strncmp(s, "map ", 4) == 0;
        if (is_map)
            s += 4;
        char *eq = strpbrk(s, "=:");
        if (!eq)
            return mf_fail(err, MF_EINPUT,
                           "%s:%ld: expected 'key = value' or 'map NAME = HEADER'",
                           sc->path, line);
        char *ke = eq;
        while (ke > s && (ke[-1] == ' ' || ke[-1] == '\t'))
            ke--;
        char *v = eq + 1;
        while (*v == ' ' || *v == '\t')
            v++;
        /* rewritten in place as "key=value" */
        size_t kl = (size_t)(ke - s);
        memmove(s + kl + 1, v, strlen(v) + 1);
        s[kl] = '=';
        char *val = s + kl + 1;
        if (is_map) {
            sc->map[sc->nmap++] = s;
        } else if (strncmp(s, "kind=", 5) == 0 || strncmp(s, "test=", 5) == 0) {
            sc->kind = val;
        } else if (strncmp(s, "segment=", 8) == 0) {
            sc->segment = val;
        } else if (strncmp(s, "delimiter=", 10) == 0) {
            sc->delimiter = strcmp(val, "tab") == 0 || strcmp(val, "\\t") == 0 ? '\t'
                            : strcmp(val, "space") == 0                        ? ' '
                                                                               : val[0];
        } else if (strncmp(s, "decimal=", 8) == 0) {
            sc->decimal = val[0];
        } else {
            /* a key given twice is an error, not the last one winning */
            for (size_t j = 0; j < sc->nmeta; j++)
                if (strncmp(sc->meta[j], s, kl + 1) == 0)
                    return mf_fail(err, MF_EINPUT, "%s:%ld: '%.*s' is given twice (also line "
                                   "%ld); expected each key once", sc->path, line, (int)kl, s,
                                   sc->meta_line[j]);
            sc->meta_line[sc->nmeta] = line;
            sc->meta[sc->nmeta++] = s;
        }
    }
    return MF_OK;
}

/* ---- options ------------------------------------------------------------ */

/* The user's --meta and the sidecar's entries onto the dataset: the
 * sidecar first, the command line over it. */
static int apply_meta(mf_dataset *ds, const struct sidecar *sc, const mf_read_opts *o,
                      mf_error *err)
{
    for (int pass = 0; pass < 2; pass++) {
        size_t n = pass == 0 ? sc->nmeta : (o ? o->nmeta : 0);
        for (size_t i = 0; i < n; i++) {
            const char *e = pass == 0 ? sc->meta[i] : o->meta[i];
            const char *eq = strchr(e, '=');
            if (!eq || eq == e)
                return mf_fail(err, MF_EINVAL, "%s%s%ld: '%s': expected KEY=VALUE",
                               pass ? "--meta" : sc->path, pass ? "" : ":",
                               pass ? 0L : sc->meta_line[i], e);
            char key[128];
            snprintf(key, sizeof key, "%.*s", (int)(eq - e), e);
            if (mf_dataset_set_meta(ds, key, eq + 1, pass ? 0 : sc->meta_line[i]) != MF_OK)
                return mf_fail(err, MF_ENOMEM, "out of memory");
        }
    }
    return MF_OK;
}

/* ---- segments ----------------------------------------------------------- */

/* Finds the segments of the dataset's rows and keeps the one asked for
 * (or the kind's default: DSC and TMA the last heating, ISO 11357-1's
 * second heating erasing the thermal history; the rest every row).
 * Inputs:  marker  the export's segment numbers per row (NULL: none);
 *          want    the segment asked for (NULL: the kind's default)
 * Outputs: ds's rows cut to the segment; src says which and why
 * Returns: MF_OK, MF_EINPUT (the segment asked for is not there: named),
 *          MF_ENOMEM; on failure the rows are unchanged. */
static int choose_segment(mf_dataset *ds, const int *marker, const char *want,
                          struct mf_source_owned *src, mf_error *err)
{
    const char *kind = mf_dataset_kind(ds);
    size_t n = mf_dataset_rows(ds);
    const double *T = mf_dataset_has(ds, "temperature_C")
                          ? mf_dataset_column(ds, "temperature_C", NULL) : NULL;
    const double *x = mf_dataset_has(ds, "time_s") ? mf_dataset_column(ds, "time_s", NULL)
                                                   : NULL;
    int thermal = strcmp(kind, "dsc") == 0 || strcmp(kind, "tma") == 0 ||
                  strcmp(kind, "tga") == 0;
    /* a tensile or uniaxial recording's cycles: loading and unloading by
     * its strain (a uniaxial one's stretch) */
    int tensile = strcmp(kind, "tensile") == 0, uniaxial = strcmp(kind, "uniaxial") == 0;
    const double *S = uniaxial ? (mf_dataset_has(ds, "stretch")
                                      ? mf_dataset_column(ds, "stretch", NULL) : NULL)
                      : !tensile ? NULL
                      : mf_dataset_has(ds, "strain") ? mf_dataset_column(ds, "strain", NULL)
                      : mf_dataset_has(ds, "extension_mm")
                          ? mf_dataset_column(ds, "extension_mm", NULL) : NULL;
    if (!thermal && !marker && !want)
        return MF_OK;
    if (n < 2)
        return MF_OK;
    mf_segment *seg;
    size_t ns;
    int rc = mf_segments_find(thermal ? T : S, thermal || S ? x : NULL, marker, n, S != NULL,
                              &seg, &ns);
    if (rc != MF_OK)
        return mf_fail(err, MF_ENOMEM, "out of memory");
    for (size_t k = 0; k < ns; k++) {
        seg[k].first_line = mf_dataset_row_line(ds, seg[k].first);
        seg[k].last_line = mf_dataset_row_line(ds, seg[k].last);
    }
    src->segs = seg;
    src->pub.segments = seg;
    src->pub.nsegments = ns;
    src->pub.segment_used = -1;
    long pick = -1;
    char note[320] = "";
    src->pub.segment_chosen = want != NULL;
    if (want && strcmp(want, "all") == 0) {
        snprintf(note, sizeof note, "all rows (--segment all)");
    } else if (want) {
        char *end;
        long k = strtol(want, &end, 10);
        if (*end == '\0' && end != want) {
            if (k < 1 || (size_t)k > ns)
                return mf_fail(err, MF_EINVAL,
                               "%s: --segment %s: the file has %zu segment%s "
                               "('matfit info' lists them)",
                               mf_dataset_path(ds), want, ns, ns == 1 ? "" : "s");
            pick = k - 1;
        } else if (strcmp(want, "heating") == 0 || strcmp(want, "cooling") == 0 ||
                   strcmp(want, "last-heating") == 0) {
            int last = strcmp(want, "last-heating") == 0;
            const char *type = last ? "heating" : want;
            for (size_t i = 0; i < ns; i++)
                if (strcmp(seg[i].type, type) == 0) {
                    pick = (long)i;
                    if (!last)
                        break;
                }
            if (pick < 0)
                return mf_fail(err, MF_EINPUT,
                               "%s: --segment %s: no %s segment among the file's %zu "
                               "('matfit info' lists them)",
                               mf_dataset_path(ds), want, type, ns);
        } else {
            return mf_fail(err, MF_EINVAL,
                           "--segment '%s': expected a number, heating, cooling, "
                           "last-heating or all",
                           want);
        }
        snprintf(note, sizeof note, "segment %ld (%s, --segment %s)", pick + 1,
                 seg[pick].type, want);
    } else if (thermal && ns > 1 && strcmp(kind, "tga") != 0) {
        for (size_t i = 0; i < ns; i++)
            if (strcmp(seg[i].type, "heating") == 0)
                pick = (long)i;
        if (pick < 0)
            return mf_fail(err, MF_EINPUT,
                           "%s: %zu segments and none of them heating; a %s fit "
                           "reads a heating scan by default: --segment N chooses "
                           "one ('matfit info' lists them)",
                           mf_dataset_path(ds), ns, kind);
        snprintf(note, sizeof note, "segment %ld of %zu: the last heating (the default "
                 "for %s; --segment chooses)", pick + 1, ns, kind);
    }
    if (pick >= 0) {
        src->pub.segment_used = (int)pick;
        mf_dataset_keep_rows(ds, seg[pick].first, seg[pick].last);
        if (tensile && pick > 0 && mf_dataset_has(ds, "strain")) {
            /* a later loading's strain from its own start (the extension is
             * counted from the first row by the modulus fit) */
            double *e = (double *)mf_dataset_column(ds, "strain", NULL);
            double e0 = e[0];
            for (size_t i = 0; i < mf_dataset_rows(ds); i++)
                e[i] -= e0;
            size_t l = strlen(note);
            snprintf(note + l, sizeof note - l, "; strain counted from the segment's start");
        }
    }
    /* a cooling scan is analysed from low to high temperature (DSC: the
     * crystallisation exotherm and Tg on cooling; TMA: the CTEs); the
     * rows are then in reverse recording order */
    n = mf_dataset_rows(ds);
    if ((strcmp(kind, "dsc") == 0 || strcmp(kind, "tma") == 0) && T && n > 1 &&
        (pick >= 0 ? strcmp(seg[pick].type, "cooling") == 0
                   : ns == 1 && strcmp(seg[0].type, "cooling") == 0)) {
        mf_dataset_reverse_rows(ds);
        size_t l = strlen(note);
        snprintf(note + l, sizeof note - l, "%sa cooling scan, read from low to high "
                 "temperature", l ? "; " : "");
    }
    if (note[0])
        src->pub.note = mf_source_str(src, note);
    return MF_OK;
}

/* A DSC export without a programmed rate: the rate of the segment read,
 * from a least-squares line of temperature against time. */
/* A crosshead that runs negative in tension (its extension falls as the
 * force rises to its maximum: a sign convention of some frames) is taken
 * as its negative, and said in note (append). */
static void crosshead_sign(mf_dataset *ds, char *note, size_t cap)
{
    if (strcmp(mf_dataset_kind(ds), "tensile") != 0 || !mf_dataset_has(ds, "extension_mm") ||
        !mf_dataset_has(ds, "force_N"))
        return;
    double *x = (double *)mf_dataset_column(ds, "extension_mm", NULL);
    const double *F = mf_dataset_column(ds, "force_N", NULL);
    size_t n = mf_dataset_rows(ds), im = 0;
    for (size_t i = 1; i < n; i++)
        if (F[i] > F[im])
            im = i;
    if (!x || !F || n < 2 || !(F[im] > 0) || !(x[im] - x[0] < 0))
        return;
    /* most of the loading moves it down: not a slack or a reset */
    size_t down = 0;
    for (size_t i = 1; i <= im; i++)
        down += x[i] < x[i - 1];
    if (2 * down < im)
        return;
    for (size_t i = 0; i < n; i++)
        x[i] = 0.0 - x[i]; /* never -0 */
    size_t l = strlen(note);
    snprintf(note + l, cap - l, "%sthe crosshead runs negative in tension (its extension falls "
             "as the force rises): taken as its negative, a sign convention (--map "
             "extension_mm=HEADER*-1 states it)", l ? "; " : "");
}

static int derive_rate(mf_dataset *ds)
{
    if (strcmp(mf_dataset_kind(ds), "dsc") != 0 || mf_dataset_meta_string(ds, "rate_C_per_min") ||
        !mf_dataset_has(ds, "time_s") || !mf_dataset_has(ds, "temperature_C"))
        return MF_OK;
    const double *t = mf_dataset_column(ds, "time_s", NULL);
    const double *T = mf_dataset_column(ds, "temperature_C", NULL);
    double slope;
    if (mf_linreg(t, T, mf_dataset_rows(ds), &slope, NULL, NULL, NULL) != 0)
        return MF_OK;
    char buf[64];
    snprintf(buf, sizeof buf, "%.10g", fabs(slope) * 60);
    if (mf_dataset_set_meta(ds, "rate_C_per_min", buf, 0) != MF_OK ||
        mf_dataset_set_meta(ds, "rate_source", "the temperature against time of the "
                            "segment read (the export does not state it)", 0) != MF_OK)
        return MF_ENOMEM;
    return MF_OK;
}

/* ---- the two paths -------------------------------------------------------- */

/* The bytes a head-only read of a contract file takes first. */
#define MF_HEAD_PREFIX ((size_t)64 << 10)

static int is_contract(const char *buf, size_t len)
{
    size_t i = 0;
    if (len >= 3 && (unsigned char)buf[0] == 0xEF && (unsigned char)buf[1] == 0xBB &&
        (unsigned char)buf[2] == 0xBF)
        i = 3;
    while (i < len) {
        while (i < len && (buf[i] == ' ' || buf[i] == '\t' || buf[i] == '\r' || buf[i] == '\n'))
            i++;
        if (i >= len || buf[i] != '#')
            return 0;
        i++;
        while (i < len && (buf[i] == ' ' || buf[i] == '\t'))
            i++;
        if (len - i >= 4 && strncmp(buf + i, "test", 4) == 0) {
            size_t k = i + 4;
            while (k < len && (buf[k] == ' ' || buf[k] == '\t'))
                k++;
            if (k < len && (buf[k] == '=' || buf[k] == ':'))
                return 1;
        }
        const char *nl = memchr(buf + i, '\n', len - i);
        if (!nl)
            return 0;
        i = (size_t)(nl - buf) + 1;
    }
    return 0;
}

/* --meta-from KEY=REGEX (a recipe's "meta_from"): the first line above the
 * table the expression matches gives KEY its first group, the line kept
 * for the provenance; --meta, applied after, wins.  A pattern no line
 * matches adds nothing (the kind's check then names what is missing).
 * Returns: MF_OK, MF_EINPUT for an expression that does not compile
 * (checked when it was given), MF_ENOMEM. */
static int meta_from(mf_dataset *ds, const struct mf_text *t, const struct mf_table *tb,
                     const mf_read_opts *o, mf_error *err)
{
    size_t above = tb->header_line > 0 ? (size_t)tb->header_line - 1
                   : tb->nrows         ? (size_t)tb->row_line[0] - 1
                                       : t->nlines;
    for (size_t p = 0; o && p < o->nmeta_from; p++) {
        const char *kv = o->meta_from[p], *eq = strchr(kv, '=');
        if (!eq)
            continue;
        char key[128];
        snprintf(key, sizeof key, "%.*s", (int)(eq - kv), kv);
        regex_t re;
        if (regcomp(&re, eq + 1, REG_EXTENDED) != 0)
            return mf_fail(err, MF_EINPUT, "%s: --meta-from %s: not a regular expression",
                           tb->name, kv);
        regmatch_t m[2];
        for (size_t i = 0; i < above && i < t->nlines; i++) {
            if (regexec(&re, t->line[i], 2, m, 0) != 0 || m[1].rm_so < 0)
                continue;
            char val[256];
            snprintf(val, sizeof val, "%.*s", (int)(m[1].rm_eo - m[1].rm_so),
                     t->line[i] + m[1].rm_so);
            if (mf_dataset_set_meta(ds, key, val, (long)i + 1) != MF_OK) {
                regfree(&re);
                return mf_fail(err, MF_ENOMEM, "%s: out of memory", tb->name);
            }
            break;
        }
        regfree(&re);
    }
    return MF_OK;
}

/* buf is UTF-8 already (open_buf converted it); enc names what the file
 * was written in.
 * Inputs:  name, buf, len  the export; enc its original encoding; o the
 *          reading options (maps, units); sc its sidecar; flags MF_READ_*
 * Outputs: src the provenance (format, maps, units said)
 * Returns: MF_OK with *out the dataset; else err names the file and line
 *          and *out is untouched (src is freed by the caller). */
static int import_export(const char *name, const char *buf, size_t len, const char *enc,
                         const mf_read_opts *o, const struct sidecar *sc, unsigned flags,
                         mf_dataset **out, struct mf_source_owned *src, mf_error *err)
{
    struct mf_text t;
    int rc = flags & MF_READ_SCRATCH ? mf_text_decode_scratch(name, (char *)buf, len, &t, err)
                                     : mf_text_decode(name, buf, len, &t, err);
    if (rc != MF_OK)
        return rc;
    struct mf_table tb = {.name = name};
    size_t nonblank = 0;
    for (size_t i = 0; i < t.nlines && !nonblank; i++)
        for (size_t k = 0; k < t.len[i]; k++)
            if (t.line[i][k] != ' ' && t.line[i][k] != '\t')
                nonblank = 1;
    if (!nonblank) {
        mf_text_free(&t);
        return mf_fail(err, MF_EINPUT,
                       "%s:1: the file is empty; expected a FORMATS.md file ('# test = "
                       "KIND', a header row, data rows) or an instrument export",
                       name);
    }
    const struct mf_format *f = &mf_fmt_generic;
    int best = 0;
    /* a table placed by the user (--header-line, --data-line) is read as
     * delimited text from there: the user knows the file, the sniffing
     * only guesses */
    int placed = o && (o->header_line || o->data_line);
    for (size_t i = 0; i < NFORMATS && !placed; i++) {
        int s = formats[i]->detect(&t);
        if (s > best) {
            best = s;
            f = formats[i];
        }
    }
    tb.format = f->name;
    tb.delimiter = o && o->delimiter ? o->delimiter : sc->delimiter;
    tb.decimal = o && o->decimal ? o->decimal : sc->decimal;
    tb.thousands = o ? o->thousands : 0;
    tb.skip_bad_rows = o && o->skip_bad_rows;
    tb.want_header = o ? o->header_line : 0;
    tb.want_data = o ? o->data_line : 0;
    mf_dataset *ds = NULL;
    rc = f->parse(&t, &tb, err);
    if (rc != MF_OK) {
        if (f == &mf_fmt_generic && (flags & READ_CONTRACT_STYLE)) {
            /* a contract-style file read with the options: said as such, not
             * as a file matfit recognises nothing in */
            char why[1024];
            snprintf(why, sizeof why, "%s", err ? err->msg : "");
            mf_fail(err, rc, "%s: a contract-style file ('# key = value' lines, then a table) "
                    "read as delimited text with the options given: %s", name, why);
        } else if (f == &mf_fmt_generic && !placed) {
            char why[1024];
            snprintf(why, sizeof why, "%s", err ? err->msg : "");
            mf_fail(err, rc,
                    "%s: neither a FORMATS.md file (no '# test = KIND' line) nor an "
                    "export matfit recognises (tried TA Instruments, NETZSCH Proteus, "
                    "Mettler STARe, PerkinElmer Pyris, Setaram, DIL 805, MTS, "
                    "ZwickRoell testXpert, Instron Bluehill, generic delimited text: %s); "
                    "--delimiter, --decimal, --kind, --map NAME=HEADER, --meta "
                    "KEY=VALUE (or a sidecar %s.meta) and --header-line N, --data-line N "
                    "(where the table is) make delimited text readable",
                    name, why, name);
        }
        goto done;
    }
    /* a delimiter the user gave that the format's reader did not split
     * by (an instrument's fixed layout): refused, never ignored */
    char want_d = o && o->delimiter ? o->delimiter : 0;
    if (want_d && tb.delimiter && tb.delimiter != want_d) {
        rc = mf_fail(err, MF_EINPUT, "%s: read as %s, whose columns are split by %s; "
                     "--delimiter '%s' does not apply to it (--header-line N reads the file "
                     "as delimited text with it instead)", name, f->name,
                     tb.delimiter == '\t' ? "tabs" : tb.delimiter == ' ' ? "blanks"
                     : tb.delimiter == ';' ? "';'" : tb.delimiter == ',' ? "','" : "'|'",
                     want_d == '\t' ? "tab" : want_d == ' ' ? "space"
                     : want_d == ';' ? ";" : want_d == ',' ? "," : "|");
        goto done;
    }
    const char *kind = o && o->kind ? o->kind : sc->kind;
    if (!kind)
        kind = tb.kind;
    /* the fit command is the kind (matfit joule FILE: joule), said, before
     * a guess from the columns */
    if (!kind && o && o->kind_hint) {
        kind = o->kind_hint;
        size_t l = strlen(tb.note);
        snprintf(tb.note + l, sizeof tb.note - l, "%stest = %s: the command's (the file does "
                 "not say its kind; --kind sets another)", l ? "; " : "", kind);
    }
    if (!kind)
        kind = mf_map_infer_kind(&tb);
    if (!kind && tb.header_line == 0) {
        rc = mf_fail(err, MF_EINPUT,
                     "%s: read as %s without a names row (its columns #1 to #%zu), but "
                     "the test kind cannot be told from it; --kind KIND and --map NAME=#N "
                     "(e.g. --map temperature_C=#1) read it",
                     name, f->name, tb.ncols);
        goto done;
    }
    if (!kind) {
        rc = mf_fail(err, MF_EINPUT,
                     "%s: read as %s (header on line %ld), but the test kind cannot "
                     "be told from it; --kind tensile|dsc|tma|resistance|uniaxial|joule|"
                     "bending sets it",
                     name, f->name, tb.header_line);
        goto done;
    }
    if (!(ds = mf_dataset_new(name, kind))) {
        rc = mf_fail(err, MF_ENOMEM, "%s: out of memory", name);
        goto done;
    }
    /* the export's own metadata, then the test kind */
    for (size_t i = 0; i < tb.nmeta; i++)
        if (mf_dataset_add_meta(ds, tb.meta[i].key, tb.meta[i].value, tb.meta[i].line) != MF_OK) {
            rc = mf_fail(err, MF_ENOMEM, "%s: out of memory", name);
            goto done;
        }
    if (mf_dataset_set_meta(ds, "test", kind, 0) != MF_OK ||
        (rc = meta_from(ds, &t, &tb, o, err)) != MF_OK ||
        (rc = apply_meta(ds, sc, o, err)) != MF_OK) {
        rc = rc ? rc : MF_ENOMEM;
        goto done;
    }
    long *rl = malloc((tb.nrows ? tb.nrows : 1) * sizeof *rl);
    if (!rl) {
        rc = mf_fail(err, MF_ENOMEM, "%s: out of memory", name);
        goto done;
    }
    if (tb.nrows)
        memcpy(rl, tb.row_line, tb.nrows * sizeof *rl);
    mf_dataset_set_rows(ds, tb.nrows, rl, tb.header_line);
    src->pub.format = f->name;
    src->pub.delimiter = tb.delimiter;
    src->pub.decimal = tb.decimal;
    src->pub.encoding = enc;
    if (strcmp(kind, "tga") == 0 || strcmp(kind, "dma") == 0) {
        /* a container matfit has no fit for: described, not fitted */
        if (!(flags & (MF_READ_LENIENT | MF_READ_ANY_KIND))) {
            rc = mf_fail(err, MF_EINPUT,
                         "%s: a %s export of a %s run; matfit has no %s fit (its "
                         "tests are tensile, dsc, tma, resistance, uniaxial, joule, "
                         "bending)",
                         name, f->name, kind, kind);
            goto done;
        }
    }
    if ((rc = mf_map_columns(&tb, o, ds, src, err)) != MF_OK)
        goto done;
    src->pub.cols = src->cols;
    {
        int marked = 0;
        for (size_t i = 1; i < tb.nrows; i++)
            if (tb.marker[i] != tb.marker[0])
                marked = 1;
        rc = choose_segment(ds, marked ? tb.marker : NULL,
                            o && o->segment ? o->segment : sc->segment, src, err);
        if (rc != MF_OK)
            goto done;
    }
    if (derive_rate(ds) != MF_OK) {
        rc = mf_fail(err, MF_ENOMEM, "%s: out of memory", name);
        goto done;
    }
    crosshead_sign(ds, tb.note, sizeof tb.note);
    if (tb.note[0] && !src->pub.note)
        src->pub.note = mf_source_str(src, tb.note);
    else if (tb.note[0]) {
        char both[512];
        snprintf(both, sizeof both, "%s; %s", src->pub.note, tb.note);
        src->pub.note = mf_source_str(src, both);
    }
    if (!(flags & MF_READ_LENIENT) && strcmp(kind, "tga") != 0 && strcmp(kind, "dma") != 0 &&
        (rc = mf_dataset_validate(ds, err)) != MF_OK) {
        size_t l = strlen(err ? err->msg : "");
        if (err && l + 80 < sizeof err->msg)
            snprintf(err->msg + l, sizeof err->msg - l,
                     " (an export: --meta KEY=VALUE, --map NAME=HEADER or a "
                     "sidecar FILE.meta supplies it)");
        goto done;
    }
done:
    mf_table_free(&tb);
    mf_text_free(&t);
    if (rc != MF_OK) {
        mf_dataset_free(ds);
        return rc;
    }
    *out = ds;
    return MF_OK;
}

/* A contract-style file ('# key = value' lines, then a table) with reading
 * options the contract reader does not take (--delimiter, --decimal,
 * --thousands, --map: a ';'-delimited file with decimal commas, a header
 * 'Extension (mm),Force (N)'): its '# key = value' lines become metadata
 * (before the caller's --meta, which overrides them; 'test' the kind where
 * --kind is not given), blanked in a copy so that every line keeps its
 * number, and the rest is read as an export with the options.
 * Returns: as import_export. */
static int contract_as_export(const char *name, const char *buf, size_t len, const char *enc,
                              const mf_read_opts *o, const struct sidecar *sc, unsigned flags,
                              mf_dataset **out, struct mf_source_owned *src, mf_error *err)
{
    char *copy = malloc(len + 1);
    size_t cap = 8, nm = 0;
    char **meta = malloc(cap * sizeof *meta);
    char *kind = NULL;
    int rc = copy && meta ? MF_OK : mf_fail(err, MF_ENOMEM, "%s: out of memory", name);
    if (rc == MF_OK)
        memcpy(copy, buf, len);
    size_t i = len >= 3 && (unsigned char)buf[0] == 0xEF ? 3 : 0;
    while (rc == MF_OK && i < len) {
        size_t e = i;
        while (e < len && copy[e] != '\n')
            e++;
        size_t a = i;
        while (a < e && (copy[a] == ' ' || copy[a] == '\t' || copy[a] == '\r'))
            a++;
        if (a == e) { /* a blank line */
            i = e + 1;
            continue;
        }
        if (copy[a] != '#')
            break; /* the table */
        const char *eq = memchr(copy + a, '=', e - a);
        if (eq) {
            size_t k0 = a + 1, k1 = (size_t)(eq - copy), v0 = k1 + 1, v1 = e;
            while (k0 < k1 && (copy[k0] == ' ' || copy[k0] == '\t'))
                k0++;
            while (k1 > k0 && (copy[k1 - 1] == ' ' || copy[k1 - 1] == '\t'))
                k1--;
            while (v0 < v1 && (copy[v0] == ' ' || copy[v0] == '\t'))
                v0++;
            while (v1 > v0 && (copy[v1 - 1] == ' ' || copy[v1 - 1] == '\t' || copy[v1 - 1] == '\r'))
                v1--;
            if (nm == cap) { /* room doubled: no cap */
                char **more = realloc(meta, 2 * cap * sizeof *meta);
                if (!more) {
                    rc = mf_fail(err, MF_ENOMEM, "%s: out of memory", name);
                    break;
                }
                meta = more;
                cap *= 2;
            }
            char *kv = malloc(k1 - k0 + v1 - v0 + 2);
            if (!kv) {
                rc = mf_fail(err, MF_ENOMEM, "%s: out of memory", name);
                break;
            }
            snprintf(kv, k1 - k0 + v1 - v0 + 2, "%.*s=%.*s", (int)(k1 - k0), copy + k0,
                     (int)(v1 - v0), copy + v0);
            if (k1 - k0 == 4 && strncmp(copy + k0, "test", 4) == 0) {
                free(kind);
                kind = kv;
                memmove(kind, kind + 5, strlen(kind + 5) + 1);
            } else {
                meta[nm++] = kv;
            }
        }
        memset(copy + i, ' ', e - i); /* blanked, its newline kept */
        i = e + 1;
    }
    if (rc == MF_OK) {
        /* the file's metadata, then the caller's (which overrides) */
        const char **all = malloc((nm + o->nmeta + 1) * sizeof *all);
        if (!all) {
            rc = mf_fail(err, MF_ENOMEM, "%s: out of memory", name);
        } else {
            for (size_t k = 0; k < nm; k++)
                all[k] = meta[k];
            for (size_t k = 0; k < o->nmeta; k++)
                all[nm + k] = o->meta[k];
            mf_read_opts m2 = *o;
            m2.meta = all;
            m2.nmeta = nm + o->nmeta;
            if (!m2.kind)
                m2.kind = kind;
            rc = import_export(name, copy, len, enc, &m2, sc,
                               (flags & ~(unsigned)MF_READ_SCRATCH) | READ_CONTRACT_STYLE, out,
                               src, err);
            free(all);
        }
    }
    for (size_t k = 0; k < nm; k++)
        free(meta[k]);
    free(meta);
    free(kind);
    free(copy);
    return rc;
}

/* A large file being read piece by piece (open_file's first piece, the
 * rest streamed by stream_contract). */
struct pieces {
    FILE *fp;          /* at the first byte after `piece` */
    const char *piece; /* the bytes read so far: the whole lines open_buf is
                        * given, then the start of the next line */
    size_t n, size;    /* their count; the file's size when it was opened */
};

/* A private return of open_buf: the file is to be read whole after all. */
#define MF_RESTART (-100)
/* A piece of a large file: small enough to stay in the cache. */
#define MF_PIECE ((size_t)256 << 10)

/* A contract file read through the contract reader piece by piece: never
 * whole in memory (a 27 MB file of three columns needs its 24 MB of
 * doubles and one piece), hashed as it goes.  For plain UTF-8 only: a
 * later line that is not (a Latin-1 degree sign in a row) returns
 * MF_RESTART and the file is read whole, as a converted one always is.
 * Inputs:  name for messages; pc the piece read and the file; flags
 * Returns: MF_OK with *out the dataset, MF_RESTART, or the failure. */
static int stream_contract(const char *name, const struct pieces *pc, unsigned flags,
                           mf_dataset **out, mf_error *err)
{
    mf_contract_reader *rd;
    int rc = mf_contract_reader_alloc(name, flags, pc->size, &rd, err);
    if (rc != MF_OK)
        return rc;
    size_t cap = 2 * MF_PIECE > pc->n ? 2 * MF_PIECE : 2 * pc->n, have = pc->n, total = pc->n;
    char *b = malloc(cap);
    if (!b) {
        mf_contract_reader_free(rd);
        return mf_fail(err, MF_ENOMEM, "%s: out of memory", name);
    }
    memcpy(b, pc->piece, have);
    mf_sha256 h;
    int hash = (flags & MF_READ_SHA256) != 0;
    mf_sha256_init(&h);
    if (hash)
        mf_sha256_update(&h, b, have);
    for (;;) {
        size_t used;
        if ((rc = mf_contract_reader_feed(rd, b, have, &used, err)) != MF_OK)
            break;
        if (!mf_text_is_utf8(b, used)) {
            rc = MF_RESTART;
            break;
        }
        memmove(b, b + used, have - used);
        have -= used;
        if (cap - have < MF_PIECE) { /* a line longer than a piece */
            char *g = realloc(b, 2 * cap);
            if (!g) {
                rc = mf_fail(err, MF_ENOMEM, "%s: out of memory", name);
                break;
            }
            b = g;
            cap *= 2;
        }
        size_t got = fread(b + have, 1, cap - have, pc->fp);
        if (got == 0)
            break;
        if (hash)
            mf_sha256_update(&h, b + have, got);
        have += got;
        total += got;
    }
    if (rc == MF_OK && ferror(pc->fp))
        rc = mf_fail(err, MF_EIO, "%s: read error: %s", name, strerror(errno));
    if (rc == MF_OK && pc->size && total != pc->size)
        rc = mf_slurp_changed(name, pc->size, total, err);
    if (rc == MF_OK && !mf_text_is_utf8(b, have))
        rc = MF_RESTART;
    if (rc != MF_OK) {
        mf_contract_reader_free(rd);
        free(b);
        return rc;
    }
    rc = mf_contract_reader_finish(rd, b, have, out, err);
    free(b);
    if (rc == MF_OK && hash) {
        char hex[65];
        mf_sha256_final(&h, hex);
        mf_dataset_set_sha256(*out, hex);
    }
    return rc;
}

/* Inputs:  name, buf, len the file (with `more`: its first whole lines,
 *          the rest to be streamed, or MF_RESTART when the file is not a
 *          plain contract file read without options); o the reading
 *          options; sc its sidecar; flags MF_READ_*
 * Returns: MF_OK with *out the dataset; else err names the file and line,
 *          and *out is untouched. */
static int open_buf(const char *name, const char *buf, size_t len, const mf_read_opts *o,
                    const struct sidecar *sc, unsigned flags, mf_dataset **out,
                    const struct pieces *more, mf_error *err)
{
    struct mf_source_owned *src = calloc(1, sizeof *src);
    if (!src)
        return mf_fail(err, MF_ENOMEM, "%s: out of memory", name);
    src->pub.segment_used = -1;
    src->pub.sidecar = sc->path ? mf_source_str(src, sc->path) : NULL;
    /* the command line's maps first (the first match binds), then the
     * sidecar's */
    mf_read_opts merged = o ? *o : (mf_read_opts){0};
    const char **maps = NULL;
    if (sc->nmap) {
        size_t nm = (o ? o->nmap : 0) + sc->nmap;
        maps = malloc(nm * sizeof *maps);
        if (!maps) {
            mf_source_free(src);
            return mf_fail(err, MF_ENOMEM, "%s: out of memory", name);
        }
        size_t k = 0;
        for (size_t i = 0; o && i < o->nmap; i++)
            maps[k++] = o->map[i];
        /* the command line's binding of a column overrides the sidecar's */
        for (size_t i = 0; i < sc->nmap; i++) {
            const char *eq = strchr(sc->map[i], '=');
            size_t nl = eq ? (size_t)(eq - sc->map[i]) : strlen(sc->map[i]);
            int over = 0;
            for (size_t j = 0; o && j < o->nmap; j++)
                over |= strncmp(o->map[j], sc->map[i], nl) == 0 && o->map[j][nl] == '=';
            if (!over)
                maps[k++] = sc->map[i];
        }
        merged.map = maps;
        merged.nmap = k;
    }
    o = &merged;
    /* the contract is comma-delimited with '.' decimals and its own column
     * names: a contract-style file given options that say otherwise is read
     * with them, never with them silently ignored */
    int said = o->delimiter || o->decimal || o->thousands || o->nmap || o->header_line ||
               o->data_line;
    if (more && (said || o->encoding || !is_contract(buf, len) || memchr(buf, '\0', len) ||
                 !mf_text_is_utf8(buf, len))) {
        free(maps);
        mf_source_free(src);
        return MF_RESTART; /* read whole: an export, a conversion, options */
    }
    mf_dataset *ds = NULL;
    int rc;
    /* a contract file written in Latin-1 or UTF-16 (a Windows editor): its
     * metadata kept whole, as UTF-8, for the provenance */
    size_t ulen = 0;
    const char *uenc = "UTF-8";
    char *u = NULL;
    /* the encoding the user names, else the file's (a BOM, valid UTF-8,
     * else CP1252) */
    int trc = o->encoding ? mf_text_iconv(name, buf, len, o->encoding, &u, &ulen, err)
                          : mf_text_to_utf8(buf, len, &u, &ulen, &uenc);
    if (o->encoding)
        uenc = o->encoding;
    if (trc != MF_OK && o->encoding) {
        free(maps);
        mf_source_free(src);
        return trc;
    }
    if (trc != MF_OK) {
        free(maps);
        mf_source_free(src);
        return trc == MF_EINPUT ? mf_text_damaged(name, len, err)
                                : mf_fail(err, MF_ENOMEM, "%s: out of memory", name);
    }
    int contract = is_contract(u ? u : buf, u ? ulen : len);
    if (said && contract) {
        rc = contract_as_export(name, u ? u : buf, u ? ulen : len, uenc, o, sc, flags, &ds, src,
                                err);
    } else if (contract) {
        unsigned cf = flags & ~(unsigned)MF_READ_LENIENT;
        rc = more ? stream_contract(name, more, cf, &ds, err)
                  : mf_dataset_read_mem(name, u ? u : buf, u ? ulen : len, cf, &ds, err);
        if (rc == MF_OK) {
            src->pub.format = "contract (FORMATS.md v1)";
            src->pub.encoding = uenc;
            src->pub.delimiter = ',';
            src->pub.decimal = '.';
            if ((rc = apply_meta(ds, sc, o, err)) == MF_OK && !(flags & MF_READ_HEAD))
                rc = choose_segment(ds, NULL, o && o->segment ? o->segment : sc->segment,
                                    src, err);
        }
    } else {
        rc = import_export(name, u ? u : buf, u ? ulen : len, uenc, o, sc,
                           u ? flags & ~(unsigned)MF_READ_SCRATCH : flags, &ds, src,
                           err);
    }
    free(maps);
    free(u);
    if (rc != MF_OK) {
        mf_dataset_free(ds);
        mf_source_free(src);
        return rc;
    }
    if (sc->recipe) {
        /* said: the folder's recipe read it */
        char both[640];
        snprintf(both, sizeof both, "%s%sthe recipe %s (its 'files' pattern matches)",
                 src->pub.note ? src->pub.note : "", src->pub.note ? "; " : "", sc->recipe);
        src->pub.note = mf_source_str(src, both);
    }
    mf_dataset_set_source(ds, src);
    *out = ds;
    return MF_OK;
}

int mf_dataset_open_mem(const char *name, const char *buf, size_t len,
                        const mf_read_opts *opts, unsigned flags, mf_dataset **out,
                        mf_error *err)
{
    *out = NULL; /* on any failure too */
    struct sidecar sc;
    memset(&sc, 0, sizeof sc);
    return open_buf(name, buf ? buf : "", buf ? len : 0, opts, &sc, flags, out, NULL, err);
}

/* a[0..na) then b[0..nb) into out (room for both); *n their count. */
static const char *const *concat(const char **out, const char *const *a, size_t na,
                                 const char *const *b, size_t nb, size_t *n)
{
    for (size_t i = 0; i < na; i++)
        out[i] = a[i];
    for (size_t i = 0; i < nb; i++)
        out[na + i] = b[i];
    *n = na + nb;
    return out;
}

/* The options of a folder's recipe r under the caller's o: o's settings
 * where given, o's maps before r's (the first binding wins), r's metadata
 * before o's (the later wins), every pattern.  The arrays of *m are new
 * (free m->map, m->meta, m->meta_from).  MF_OK or MF_ENOMEM. */
static int overlay(const mf_read_opts *r, const mf_read_opts *o, mf_read_opts *m)
{
    static const mf_read_opts none;
    if (!o)
        o = &none;
    *m = *r;
#define OVER(f)                                                                            \
    if (o->f)                                                                              \
        m->f = o->f;
    OVER(kind) OVER(delimiter) OVER(decimal) OVER(thousands) OVER(segment) OVER(encoding)
    OVER(no_sidecar) OVER(skip_bad_rows) OVER(max_bytes) OVER(kind_hint) OVER(header_line)
    OVER(data_line)
#undef OVER
    const char **map = malloc((o->nmap + r->nmap + 1) * sizeof *map);
    const char **meta = malloc((o->nmeta + r->nmeta + 1) * sizeof *meta);
    const char **from = malloc((o->nmeta_from + r->nmeta_from + 1) * sizeof *from);
    if (!map || !meta || !from) {
        free(map);
        free(meta);
        free(from);
        return MF_ENOMEM;
    }
    m->map = concat(map, o->map, o->nmap, r->map, r->nmap, &m->nmap);
    m->meta = concat(meta, r->meta, r->nmeta, o->meta, o->nmeta, &m->nmeta);
    m->meta_from = concat(from, o->meta_from, o->nmeta_from, r->meta_from, r->nmeta_from,
                          &m->nmeta_from);
    return MF_OK;
}

static int open_file(const char *path, const mf_read_opts *opts, unsigned flags,
                     mf_dataset **out, struct sidecar *sc, mf_error *err);

int mf_dataset_open(const char *path, const mf_read_opts *opts, unsigned flags,
                    mf_dataset **out, mf_error *err)
{
    *out = NULL; /* on any failure too */
    struct sidecar sc;
    memset(&sc, 0, sizeof sc);
    int rc = MF_OK;
    if (mf_path_is_stdin(path)) /* no sidecar, no folder beside it */
        return open_file(path, opts, flags, out, &sc, err);
    if (!(opts && opts->no_sidecar) && (rc = sidecar_read(path, &sc, err)) != MF_OK) {
        sidecar_free(&sc);
        return rc;
    }
    /* no FILE.meta: a folder recipe whose pattern matches the file
     * (docs/FORMATS.md, "Import recipes"), under the caller's options */
    char *rpath = NULL;
    if (!(opts && opts->no_sidecar) && !sc.path) {
        const char *sl = strrchr(path, '/');
        char dir[4096];
        snprintf(dir, sizeof dir, "%.*s", sl ? (int)(sl - path) : 1, sl ? path : ".");
        rc = mf_recipe_find(dir, sl ? sl + 1 : path, &rpath, err);
    }
    if (rc == MF_OK && rpath) {
        mf_read_config *cfg = mf_read_config_alloc();
        mf_read_opts merged;
        rc = cfg ? mf_read_config_recipe(cfg, rpath, err)
                 : mf_fail(err, MF_ENOMEM, "%s: out of memory", path);
        if (rc == MF_OK && overlay(mf_read_config_opts(cfg), opts, &merged) != MF_OK)
            rc = mf_fail(err, MF_ENOMEM, "%s: out of memory", path);
        if (rc == MF_OK) {
            sc.recipe = rpath;
            rc = open_file(path, &merged, flags, out, &sc, err);
            free((void *)merged.map);
            free((void *)merged.meta);
            free((void *)merged.meta_from);
        }
        mf_read_config_free(cfg);
    } else if (rc == MF_OK) {
        rc = open_file(path, opts, flags, out, &sc, err);
    }
    free(rpath);
    sidecar_free(&sc);
    return rc;
}

/* A whole file read (rc: its reading's status): parsed as name, hashed
 * where asked, and its buffer freed.  Returns: as mf_dataset_open. */
static int open_read(int rc, const char *name, char *buf, size_t len, const mf_read_opts *opts,
                     struct sidecar *sc, unsigned flags, mf_dataset **out, mf_error *err)
{
    /* the hash of the bytes as read, before an export's lines are cut in
     * this buffer (it is the reader's scratch: freed here) */
    char hex[65];
    if (rc == MF_OK && (flags & MF_READ_SHA256)) {
        mf_sha256 h;
        mf_sha256_init(&h);
        mf_sha256_update(&h, buf, len);
        mf_sha256_final(&h, hex);
    }
    if (rc == MF_OK)
        rc = open_buf(name, buf, len, opts, sc, flags | MF_READ_SCRATCH, out, NULL, err);
    if (rc == MF_OK && (flags & MF_READ_SHA256))
        mf_dataset_set_sha256(*out, hex);
    free(buf);
    return rc;
}

/* The file read with opts and its sidecar (or folder recipe) sc.
 * Returns: as mf_dataset_open; sc stays the caller's. */
static int open_file(const char *path, const mf_read_opts *opts, unsigned flags,
                     mf_dataset **out, struct sidecar *sc_, mf_error *err)
{
    struct sidecar *scp = sc_; /* the caller's */
    int rc;
    if (mf_path_is_stdin(path)) {
        /* "-": standard input, whole (no sidecar, no folder recipe) */
        char *buf = NULL;
        size_t len = 0;
        rc = mf_slurp_stdin(opts && opts->max_bytes ? opts->max_bytes : MF_READ_MAX_BYTES,
                            &buf, &len, err);
        return open_read(rc, MF_STDIN_NAME, buf, len, opts, scp, flags, out, err);
    }
    /* only regular files: opening a FIFO blocks, a device never ends */
    struct stat pst;
    if (stat(path, &pst) != 0)
        return mf_fail(err, MF_EIO, "%s: cannot open: %s", path, strerror(errno));
    if (S_ISDIR(pst.st_mode))
        return mf_fail(err, MF_EIO, "%s: is a directory; expected a file", path);
    if (!S_ISREG(pst.st_mode))
        return mf_fail(err, MF_EIO, "%s: not a regular file (a FIFO, socket or device); "
                       "expected a file", path);
    size_t limit = opts && opts->max_bytes ? opts->max_bytes : MF_READ_MAX_BYTES;
    if ((uintmax_t)pst.st_size > (uintmax_t)limit)
        return mf_fail(err, MF_EINPUT, "%s: %jd bytes, over the limit of %zu; --max-bytes "
                       "raises it", path, (intmax_t)pst.st_size, limit);
    FILE *fp = fopen(path, "rb");
    if (!fp) {
        return mf_fail(err, MF_EIO, "%s: cannot open: %s", path, strerror(errno));
    }
    struct stat st;
    if (fstat(fileno(fp), &st) == 0 && S_ISDIR(st.st_mode)) {
        fclose(fp);
        return mf_fail(err, MF_EIO, "%s: is a directory; expected a file", path);
    }
    size_t hint = fstat(fileno(fp), &st) == 0 && S_ISREG(st.st_mode) ? (size_t)st.st_size : 0;
    /* What a contract file is (MF_READ_HEAD: metadata and header) is in its
     * first lines: a long one is read only to MF_HEAD_PREFIX bytes (to the
     * last whole line), and whole only when the header runs past them or
     * the file is not a contract file (an export is detected whole). */
    if ((flags & MF_READ_HEAD) && hint > MF_HEAD_PREFIX) {
        char *pre = malloc(MF_HEAD_PREFIX);
        size_t got = pre ? fread(pre, 1, MF_HEAD_PREFIX, fp) : 0;
        while (got && pre[got - 1] != '\n')
            got--;
        if (got && is_contract(pre, got) &&
            open_buf(path, pre, got, opts, scp, flags, out, NULL, NULL) == MF_OK) {
            free(pre);
            fclose(fp);
            return MF_OK;
        }
        free(pre);
        rewind(fp);
    }
    /* a large plain contract file piece by piece (stream_contract), else
     * whole; never mapped: a mapped file truncated while it is parsed (an
     * instrument rewriting its export) is a SIGBUS, a read one that changes
     * size is an error naming it */
    if (!(flags & MF_READ_HEAD) && hint > MF_PIECE) {
        char *piece = malloc(MF_PIECE);
        size_t got = piece ? fread(piece, 1, MF_PIECE, fp) : 0;
        const char *nl = got ? memrchr(piece, '\n', got) : NULL;
        rc = MF_RESTART;
        if (nl) {
            struct pieces pc = {fp, piece, got, hint};
            rc = open_buf(path, piece, (size_t)(nl - piece) + 1, opts, scp, flags, out, &pc,
                          err);
        }
        free(piece);
        if (rc != MF_RESTART) {
            fclose(fp);
            return rc;
        }
        rewind(fp);
    }
    char *buf = NULL;
    size_t len = 0;
    rc = mf_slurp(fp, path, hint, &buf, &len, err);
    fclose(fp);
    return open_read(rc, path, buf, len, opts, scp, flags, out, err);
}
