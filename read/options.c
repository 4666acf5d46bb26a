/* Reading options by name (include/matfit/import.h: mf_read_config): the
 * --kind, --meta, --map, ... of every command, for the CLI and a binding
 * alike; the configuration owns its strings. */
#include "matfit/import.h"

#include "internal.h" /* mf_map_unit_check */

#include <errno.h>
#include <regex.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct mf_read_config {
    mf_read_opts o;   /* pointers into what follows */
    char **meta, **map, **meta_from;
    size_t cap_meta, cap_map, cap_meta_from;
    char *kind, *segment, *encoding;
};

mf_read_config *mf_read_config_alloc(void) { return calloc(1, sizeof(mf_read_config)); }

void mf_read_config_free(mf_read_config *c)
{
    if (!c)
        return;
    for (size_t i = 0; i < c->o.nmeta; i++)
        free(c->meta[i]);
    for (size_t i = 0; i < c->o.nmap; i++)
        free(c->map[i]);
    for (size_t i = 0; i < c->o.nmeta_from; i++)
        free(c->meta_from[i]);
    free(c->meta);
    free(c->map);
    free(c->meta_from);
    free(c->kind);
    free(c->segment);
    free(c->encoding);
    free(c);
}

const mf_read_opts *mf_read_config_opts(const mf_read_config *c) { return &c->o; }

/* Appends a copy of s to *arr (grown by doubling: no cap). */
static int push(char ***arr, size_t *n, size_t *cap, const char *s)
{
    if (*n == *cap) {
        size_t nc = *cap ? 2 * *cap : 8;
        char **a = realloc(*arr, nc * sizeof *a);
        if (!a)
            return MF_ENOMEM;
        *arr = a;
        *cap = nc;
    }
    if (!((*arr)[*n] = strdup(s)))
        return MF_ENOMEM;
    (*n)++;
    return MF_OK;
}

static int replace(char **slot, const char *s)
{
    char *d = strdup(s);
    if (!d)
        return MF_ENOMEM;
    free(*slot);
    *slot = d;
    return MF_OK;
}

int mf_read_config_set(mf_read_config *c, const char *name, const char *value, mf_error *err)
{
    const char *v = value ? value : "";
    int rc = MF_OK;
    if (strcmp(name, "kind") == 0) {
        if (!mf_kind_known(v))
            return mf_fail(err, MF_EINVAL, "--kind '%s': expected tensile, dsc, tma, "
                           "resistance, uniaxial, joule or bending", v);
        if ((rc = replace(&c->kind, v)) == MF_OK)
            c->o.kind = c->kind;
    } else if (strcmp(name, "meta") == 0 || strcmp(name, "map") == 0) {
        int meta = name[1] == 'e';
        if (!strchr(v, '=') || v[0] == '=')
            return mf_fail(err, MF_EINVAL, "--%s '%s': expected %s", name, v,
                           meta ? "KEY=VALUE" : "NAME=HEADER");
        const char *at = meta ? NULL : strrchr(v, '@');
        if (at) {
            /* NAME=HEADER@UNIT[*F]: the unit checked against the contract
             * column now, a usage error and not the file's */
            char unit[48], canon[64];
            size_t ul = strcspn(at + 1, "*"), cl = (size_t)(strchr(v, '=') - v);
            snprintf(unit, sizeof unit, "%.*s", (int)ul, at + 1);
            snprintf(canon, sizeof canon, "%.*s", (int)cl, v);
            if (ul >= sizeof unit)
                unit[0] = '\0'; /* too long for any unit */
            if (mf_map_unit_check(v, canon, unit, err) != MF_OK)
                return MF_EINVAL;
        }
        rc = meta ? push(&c->meta, &c->o.nmeta, &c->cap_meta, v)
                  : push(&c->map, &c->o.nmap, &c->cap_map, v);
        c->o.meta = (const char *const *)c->meta;
        c->o.map = (const char *const *)c->map;
    } else if (strcmp(name, "delimiter") == 0) {
        if (strcmp(v, "tab") == 0 || strcmp(v, "\\t") == 0)
            c->o.delimiter = '\t';
        else if (strcmp(v, "space") == 0 || strcmp(v, " ") == 0)
            c->o.delimiter = ' ';
        else if (strlen(v) == 1 && strchr(",;\t|", v[0]))
            c->o.delimiter = v[0];
        else
            return mf_fail(err, MF_EINVAL, "--delimiter '%s': expected , ; | tab or space", v);
    } else if (strcmp(name, "decimal") == 0) {
        if (strcmp(v, ",") != 0 && strcmp(v, ".") != 0)
            return mf_fail(err, MF_EINVAL, "--decimal '%s': expected , or .", v);
        c->o.decimal = v[0];
    } else if (strcmp(name, "thousands") == 0) {
        if (strcmp(v, "space") == 0)
            c->o.thousands = ' ';
        else if (strlen(v) == 1 && strchr(",. '", v[0]))
            c->o.thousands = v[0];
        else
            return mf_fail(err, MF_EINVAL, "--thousands '%s': expected , . ' or space", v);
    } else if (strcmp(name, "segment") == 0) {
        if ((rc = replace(&c->segment, v)) == MF_OK)
            c->o.segment = c->segment;
    } else if (strcmp(name, "meta-from") == 0) {
        /* KEY=REGEX: the metadata from the first line above the table the
         * regular expression matches, its first group (POSIX ERE) */
        const char *eq = strchr(v, '=');
        regex_t re;
        if (!eq || eq == v || !eq[1] || regcomp(&re, eq + 1, REG_EXTENDED) != 0)
            return mf_fail(err, MF_EINVAL, "--meta-from '%s': expected KEY=REGEX, a POSIX "
                           "extended regular expression with one group, e.g. "
                           "'width_mm=Width: *([0-9.]+)'", v);
        size_t groups = re.re_nsub;
        regfree(&re);
        if (groups < 1)
            return mf_fail(err, MF_EINVAL, "--meta-from '%s': the expression has no group "
                           "(the value is the first one: '(...)')", v);
        rc = push(&c->meta_from, &c->o.nmeta_from, &c->cap_meta_from, v);
        c->o.meta_from = (const char *const *)c->meta_from;
    } else if (strcmp(name, "recipe") == 0) {
        return mf_read_config_recipe(c, v, err);
    } else if (strcmp(name, "encoding") == 0) {
        if (!v[0] || strlen(v) > 40)
            return mf_fail(err, MF_EINVAL, "--encoding '%s': expected an encoding's name "
                           "(GBK, SHIFT_JIS, CP1252, ...)", v);
        if ((rc = replace(&c->encoding, v)) == MF_OK)
            c->o.encoding = c->encoding;
    } else if (strcmp(name, "no-sidecar") == 0 || strcmp(name, "skip-bad-rows") == 0) {
        if (value && strcmp(v, "0") && strcmp(v, "1"))
            return mf_fail(err, MF_EINVAL, "--%s takes no value (or 0 or 1), not '%s'", name,
                           v);
        *(name[0] == 'n' ? &c->o.no_sidecar : &c->o.skip_bad_rows) =
            !value || strcmp(v, "1") == 0;
    } else if (strcmp(name, "header-line") == 0 || strcmp(name, "data-line") == 0) {
        /* where the table is, for an export whose preamble looks like rows
         * (a column of settings) or whose header the search cannot find */
        int header = name[0] == 'h';
        char *end;
        errno = 0;
        long n = strtol(v, &end, 10);
        if (header && strcmp(v, "none") == 0)
            n = -1;
        else if (errno || end == v || *end || n < 1 || n > 100000000L)
            return mf_fail(err, MF_EINVAL, "--%s '%s': expected a line number (1 is the "
                           "file's first line)%s", name, v,
                           header ? " or none (the table has no names row)" : "");
        *(header ? &c->o.header_line : &c->o.data_line) = n;
        if (c->o.header_line > 0 && c->o.data_line > 0 && c->o.data_line <= c->o.header_line) {
            long h = c->o.header_line, d = c->o.data_line;
            *(header ? &c->o.header_line : &c->o.data_line) = 0;
            return mf_fail(err, MF_EINVAL, "--data-line %ld is not below --header-line %ld; "
                           "expected the table's rows after its names", d, h);
        }
    } else if (strcmp(name, "max-bytes") == 0) {
        char *end;
        errno = 0;
        unsigned long long n = strtoull(v, &end, 10);
        if (errno || end == v || *end || n == 0 || v[0] == '-')
            return mf_fail(err, MF_EINVAL, "--max-bytes '%s': expected a positive number of "
                           "bytes", v);
        c->o.max_bytes = (size_t)n;
    } else
        return mf_fail(err, MF_EINVAL, "no reading option '%s' (there are: %s)", name,
                       MF_READ_OPTIONS);
    return rc == MF_OK ? MF_OK : mf_fail(err, MF_ENOMEM, "out of memory");
}
