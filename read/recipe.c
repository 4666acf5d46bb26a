/* Import recipes (include/matfit/import.h, docs/FORMATS.md "Import
 * recipes"): a lab describes an export matfit does not know once, as a
 * small JSON file of the reading options, and never again.  A recipe is
 * the options themselves, applied one by one through mf_read_config_set,
 * so it can say nothing an option cannot and every value is checked as
 * the option checks it. */
#define _GNU_SOURCE /* strdup */
#include "internal.h"

#include <dirent.h>
#include <fnmatch.h>
#include <jansson.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "matfit/dataset.h"
#include "matfit/import.h"
#include "matfit/slurp.h"

#define RECIPE_VERSION 1
#define RECIPE_SUFFIX ".recipe.json"

/* One option of the recipe, err prefixed with the file and the key. */
static int apply(mf_read_config *c, const char *name, const char *key, const char *opt,
                 const char *value, mf_error *err)
{
    mf_error e = {0};
    if (mf_read_config_set(c, opt, value, &e) == MF_OK)
        return MF_OK;
    return mf_fail(err, MF_EINPUT, "%s: '%s': %s", name, key, e.msg);
}

/* "KEY=VALUE" of a JSON scalar (a string, or a number written exactly);
 * NULL for another type or out of memory. */
static char *pair(const char *key, const json_t *v)
{
    char num[40];
    const char *s = json_is_string(v) ? json_string_value(v) : NULL;
    if (!s && json_is_integer(v)) {
        snprintf(num, sizeof num, "%lld", (long long)json_integer_value(v));
        s = num;
    } else if (!s && json_is_real(v)) {
        snprintf(num, sizeof num, "%.17g", json_real_value(v));
        s = num;
    }
    if (!s)
        return NULL;
    size_t l = strlen(key) + strlen(s) + 2;
    char *kv = malloc(l);
    if (kv)
        snprintf(kv, l, "%s=%s", key, s);
    return kv;
}

/* A "columns" entry: HEADER, N (the N-th column) or {"column": HEADER|N
 * or "pattern": REGEX, "unit": U, "factor": F}, as --map's
 * NAME=HEADER|#N|~REGEX[@U][*F]; NULL for any other shape. */
static char *column_map(const char *canon, const json_t *v)
{
    int obj = json_is_object(v);
    const json_t *col = obj ? json_object_get(v, "column") : v;
    const json_t *pat = obj ? json_object_get(v, "pattern") : NULL;
    const json_t *f = obj ? json_object_get(v, "factor") : NULL;
    const json_t *u = obj ? json_object_get(v, "unit") : NULL;
    size_t keys = 1 + (f != NULL) + (u != NULL);
    if (obj && (json_object_size(v) != keys || (col != NULL) == (pat != NULL) ||
                (f && !json_is_number(f)) || (u && !json_is_string(u)) ||
                (pat && !json_is_string(pat))))
        return NULL;
    char head[300];
    if (pat)
        snprintf(head, sizeof head, "~%s", json_string_value(pat));
    else if (json_is_string(col))
        snprintf(head, sizeof head, "%s", json_string_value(col));
    else if (json_is_integer(col))
        snprintf(head, sizeof head, "#%lld", (long long)json_integer_value(col));
    else
        return NULL;
    const char *unit = u ? json_string_value(u) : "";
    size_t l = strlen(canon) + strlen(head) + strlen(unit) + 48;
    char *m = malloc(l);
    if (!m)
        return NULL;
    int n = snprintf(m, l, "%s=%s%s%s", canon, head, u ? "@" : "", unit);
    if (f)
        snprintf(m + n, l - (size_t)n, "*%.17g", json_number_value(f));
    return m;
}

int mf_read_config_recipe_mem(mf_read_config *c, const char *name, const char *buf, size_t len,
                              mf_error *err)
{
    json_error_t je;
    json_t *root = json_loadb(buf, len, JSON_REJECT_DUPLICATES, &je);
    if (!root)
        return mf_fail(err, MF_EINPUT, "%s:%d:%d: not a recipe: %s (expected a JSON object, "
                       "docs/FORMATS.md \"Import recipes\")", name, je.line, je.column, je.text);
    int rc = MF_OK;
    const json_t *ver = json_object_get(root, "matfit_recipe");
    if (!json_is_object(root) || !json_is_integer(ver) ||
        json_integer_value(ver) != RECIPE_VERSION)
        rc = mf_fail(err, MF_EINPUT, "%s: expected a recipe: a JSON object with "
                     "\"matfit_recipe\": %d", name, RECIPE_VERSION);
    /* each key, as the option of its name */
    static const struct {
        const char *key, *opt;
    } scalar[] = {{"kind", "kind"},         {"encoding", "encoding"},
                  {"delimiter", "delimiter"}, {"decimal", "decimal"},
                  {"thousands", "thousands"}, {"segment", "segment"}};
    const char *key;
    json_t *v;
    json_object_foreach(root, key, v)
    {
        if (rc != MF_OK)
            break;
        if (!strcmp(key, "matfit_recipe") || !strcmp(key, "files") || !strcmp(key, "format") ||
            !strcmp(key, "note")) {
            if (strcmp(key, "matfit_recipe") && !json_is_string(v))
                rc = mf_fail(err, MF_EINPUT, "%s: '%s' takes a string", name, key);
            continue;
        }
        size_t k = 0;
        while (k < sizeof scalar / sizeof scalar[0] && strcmp(scalar[k].key, key) != 0)
            k++;
        if (k < sizeof scalar / sizeof scalar[0]) {
            rc = json_is_string(v) ? apply(c, name, key, scalar[k].opt, json_string_value(v), err)
                                   : mf_fail(err, MF_EINPUT, "%s: '%s' takes a string", name,
                                             key);
        } else if (!strcmp(key, "header_line") || !strcmp(key, "data_line")) {
            char num[32];
            if (json_is_integer(v))
                snprintf(num, sizeof num, "%lld", (long long)json_integer_value(v));
            if (json_is_integer(v) || (key[0] == 'h' && json_is_string(v) &&
                                       !strcmp(json_string_value(v), "none")))
                rc = apply(c, name, key, key[0] == 'h' ? "header-line" : "data-line",
                           json_is_integer(v) ? num : "none", err);
            else
                rc = mf_fail(err, MF_EINPUT, "%s: '%s' takes a line number%s", name, key,
                             key[0] == 'h' ? " or \"none\"" : "");
        } else if (!strcmp(key, "skip_bad_rows")) {
            rc = json_is_boolean(v) ? apply(c, name, key, "skip-bad-rows",
                                            json_is_true(v) ? "1" : "0", err)
                                    : mf_fail(err, MF_EINPUT, "%s: '%s' takes true or false",
                                              name, key);
        } else if (!strcmp(key, "columns") || !strcmp(key, "meta") ||
                   !strcmp(key, "meta_from")) {
            if (!json_is_object(v)) {
                rc = mf_fail(err, MF_EINPUT, "%s: '%s' takes an object", name, key);
                continue;
            }
            const char *k2;
            json_t *v2;
            json_object_foreach(v, k2, v2)
            {
                int cols = key[0] == 'c', from = !strcmp(key, "meta_from");
                char *s = cols ? column_map(k2, v2) : pair(k2, v2);
                if (!s) {
                    rc = mf_fail(err, MF_EINPUT, "%s: '%s' entry '%s': expected %s", name, key,
                                 k2,
                                 cols   ? "a header, a column number or {\"column\" or \"pattern\", "
                                          "\"unit\", \"factor\"}"
                                 : from ? "a regular expression (a string)"
                                        : "a string or a number");
                    break;
                }
                rc = apply(c, name, key, cols ? "map" : from ? "meta-from" : "meta", s, err);
                free(s);
                if (rc != MF_OK)
                    break;
            }
        } else {
            rc = mf_fail(err, MF_EINPUT, "%s: unknown recipe key '%s' (a recipe holds kind, "
                         "encoding, delimiter, decimal, thousands, header_line, data_line, "
                         "segment, skip_bad_rows, columns, meta, meta_from, files, format, "
                         "note)", name, key);
        }
    }
    json_decref(root);
    return rc;
}

int mf_read_config_recipe(mf_read_config *c, const char *path, mf_error *err)
{
    char *buf = NULL;
    size_t len = 0;
    int rc = mf_slurp_path(path, 0, &buf, &len, err);
    if (rc == MF_OK)
        rc = mf_read_config_recipe_mem(c, path, buf, len, err);
    free(buf);
    return rc;
}

/* The mark as a recipe writes it. */
static const char *mark(char c, char buf[2])
{
    if (c == '\t')
        return "tab";
    if (c == ' ')
        return "space";
    buf[0] = c;
    buf[1] = '\0';
    return buf;
}

/* "KEY=VALUE" strings into obj as KEY: VALUE (obj NULL: nothing). */
static void pairs_into(json_t *obj, const char *const *kv, size_t n)
{
    for (size_t i = 0; obj && i < n; i++) {
        const char *eq = strchr(kv[i], '=');
        if (!eq)
            continue;
        char k[128];
        snprintf(k, sizeof k, "%.*s", (int)(eq - kv[i]), kv[i]);
        json_object_set_new(obj, k, json_string(eq + 1));
    }
}

char *mf_dataset_recipe(const mf_dataset *ds, const mf_read_opts *o)
{
    const mf_source *src = mf_dataset_source(ds);
    json_t *doc = json_pack("{s:i, s:s}", "matfit_recipe", RECIPE_VERSION, "format",
                            src && src->format ? src->format : "contract (FORMATS.md v1)");
    if (!doc)
        return NULL;
    /* a kind --kind takes (a TGA's is the format's to tell, not an option) */
    if (mf_kind_known(mf_dataset_kind(ds)))
        json_object_set_new(doc, "kind", json_string(mf_dataset_kind(ds)));
    char b1[2], b2[2], b3[2];
    /* the encoding where the options named it: one detected (a UTF-16
     * byte-order mark, CP1252's bytes) is detected again */
    if (o && o->encoding)
        json_object_set_new(doc, "encoding", json_string(o->encoding));
    if (src && src->delimiter)
        json_object_set_new(doc, "delimiter", json_string(mark(src->delimiter, b1)));
    if (src && src->decimal)
        json_object_set_new(doc, "decimal", json_string(mark(src->decimal, b2)));
    if (o && o->thousands)
        json_object_set_new(doc, "thousands", json_string(mark(o->thousands, b3)));
    if (o && o->segment)
        json_object_set_new(doc, "segment", json_string(o->segment));
    if (o && o->skip_bad_rows)
        json_object_set_new(doc, "skip_bad_rows", json_true());
    if (o && o->header_line)
        json_object_set_new(doc, "header_line", o->header_line < 0
                                                    ? json_string("none")
                                                    : json_integer(o->header_line));
    if (o && o->data_line)
        json_object_set_new(doc, "data_line", json_integer(o->data_line));
    /* every contract column bound to an export's, with a --map factor */
    json_t *cols = json_object();
    for (size_t i = 0; src && cols && i < src->ncols; i++) {
        const mf_source_col *c = &src->cols[i];
        if (!c->header || !c->header[0])
            continue; /* derived */
        /* the binding's "how" says a --map unit ("taken as kN (--map)...") or a
         * factor ("x 1000 (--map)"), read/map.c */
        double f;
        char unit[48];
        const char *x = c->how ? strstr(c->how, "x ") : NULL;
        int given = c->how && strstr(c->how, "(--map)") != NULL;
        int in = given && sscanf(c->how, "taken as %47s (--map)", unit) == 1;
        int factor = given && !in && x && sscanf(x + 2, "%lf", &f) == 1;
        json_t *v = c->header[0] == '#' ? json_integer(strtol(c->header + 1, NULL, 10))
                                        : json_string(c->header);
        if (in)
            v = json_pack("{s:o, s:s}", "column", v, "unit", unit);
        else if (factor)
            v = json_pack("{s:o, s:f}", "column", v, "factor", f);
        json_object_set_new(cols, c->contract, v);
    }
    json_object_set_new(doc, "columns", cols ? cols : json_object());
    /* the metadata and patterns the options gave (the file's own it has) */
    json_t *meta = json_object(), *from = json_object();
    if (o) {
        pairs_into(meta, o->meta, o->nmeta);
        pairs_into(from, o->meta_from, o->nmeta_from);
    }
    if (meta && json_object_size(meta))
        json_object_set_new(doc, "meta", meta);
    else
        json_decref(meta);
    if (from && json_object_size(from))
        json_object_set_new(doc, "meta_from", from);
    else
        json_decref(from);
    char *text = json_dumps(doc, JSON_INDENT(2) | JSON_REAL_PRECISION(17));
    json_decref(doc);
    if (!text)
        return NULL;
    /* a newline at the end, as a file written by hand has */
    size_t l = strlen(text);
    char *out = realloc(text, l + 2);
    if (!out) {
        free(text);
        return NULL;
    }
    out[l] = '\n';
    out[l + 1] = '\0';
    return out;
}

static int by_name(const struct dirent **a, const struct dirent **b)
{
    return strcmp((*a)->d_name, (*b)->d_name);
}

static int is_recipe(const struct dirent *e)
{
    size_t l = strlen(e->d_name), k = strlen(RECIPE_SUFFIX);
    return l > k && strcmp(e->d_name + l - k, RECIPE_SUFFIX) == 0;
}

int mf_recipe_find(const char *dir, const char *base, char **path, mf_error *err)
{
    *path = NULL;
    struct dirent **list = NULL;
    int n = scandir(dir && dir[0] ? dir : ".", &list, is_recipe, by_name);
    int rc = MF_OK;
    for (int i = 0; i < n; i++) {
        if (rc == MF_OK && !*path) {
            size_t l = strlen(dir) + strlen(list[i]->d_name) + 2;
            char *p = malloc(l);
            if (!p) {
                rc = mf_fail(err, MF_ENOMEM, "out of memory");
            } else {
                snprintf(p, l, "%s/%s", dir && dir[0] ? dir : ".", list[i]->d_name);
                char *buf = NULL;
                size_t len = 0;
                json_error_t je;
                json_t *r = NULL;
                rc = mf_slurp_path(p, 0, &buf, &len, err);
                if (rc == MF_OK && !(r = json_loadb(buf, len, 0, &je)))
                    rc = mf_fail(err, MF_EINPUT, "%s:%d:%d: not a recipe: %s", p, je.line,
                                 je.column, je.text);
                const char *glob = json_string_value(json_object_get(r, "files"));
                if (rc == MF_OK && glob && fnmatch(glob, base, 0) == 0)
                    *path = p;
                else
                    free(p);
                json_decref(r);
                free(buf);
            }
        }
        free(list[i]);
    }
    free(list);
    return rc;
}
