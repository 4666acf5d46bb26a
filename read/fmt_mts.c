/* MTS TestSuite (MPT) export: a descriptor line "MTS793|MPT|DEU|x|x|,|.|:|..."
 * whose sixth field is the decimal mark, an operator block "Key :<TAB>Value"
 * (Masse, Durchmesser, Länge), then data blocks "Datenerfassung", each with
 * a names row and a units row and tab-separated rows.  The first block is
 * read; a later block with other channels is named in the note. */
#define _GNU_SOURCE
#include "internal.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const struct mf_keymap keys[] = {
    {"durchmesser*", "diameter_mm"}, {"diameter*", "diameter_mm"},
    {"l\xC3\xA4nge*", "gauge_length_mm"}, {"l\xEF\xBF\xBDnge*", "gauge_length_mm"},
    {"length*", "gauge_length_mm"},  {"masse*", "mass_g"},
    {"probenbezeichnung*", "specimen"}, {NULL, NULL}};

static int detect(const struct mf_text *t)
{
    return t->nlines && strncmp(t->line[0], "MTS", 3) == 0 && strchr(t->line[0], '|') ? 95 : 0;
}

/* Inputs/Returns: as struct mf_format's parse (read/internal.h). */
static int parse(const struct mf_text *t, struct mf_table *tb, mf_error *err)
{
    char *d = strdup(t->line[0]), *f[16];
    if (!d)
        return mf_fail(err, MF_ENOMEM, "%s: out of memory", tb->name);
    size_t n = mf_split(d, '|', f, 16);
    if (!tb->decimal && n >= 6 && (f[5][0] == ',' || f[5][0] == '.'))
        tb->decimal = f[5][0];
    free(d);
    size_t blk = (size_t)-1, blk2 = (size_t)-1;
    for (size_t i = 1; i < t->nlines; i++) {
        if (strncmp(t->line[i], "Datenerfassung", 14) == 0 ||
            strncmp(t->line[i], "Data Acquisition", 16) == 0) {
            if (blk == (size_t)-1)
                blk = i;
            else if (blk2 == (size_t)-1)
                blk2 = i;
            continue;
        }
        if (blk != (size_t)-1)
            continue;
        const char *c = strchr(t->line[i], ':');
        if (c && c > t->line[i])
            mf_table_meta_n(tb, t->line[i], (size_t)(c - t->line[i]), c + 1,
                            strlen(c + 1), (long)i + 1);
    }
    if (blk == (size_t)-1 || blk + 2 >= t->nlines)
        return mf_fail(err, MF_EINPUT, "%s: an MTS export without a data block "
                       "('Datenerfassung' and its names and units rows)", tb->name);
    /* the operator block's numbers carry the descriptor's decimal mark */
    for (size_t i = 0; i < tb->nmeta; i++)
        if (tb->decimal == ',')
            for (char *p = tb->meta[i].value; *p; p++)
                if (*p == ',' && p[1] >= '0' && p[1] <= '9')
                    *p = '.';
    mf_table_translate(tb, keys);
    mf_table_translate(tb, mf_keys_common);
    tb->delimiter = '\t';
    char *bn = strdup(t->line[blk + 1]), *bu = strdup(t->line[blk + 2]);
    char *fn[128], *fu[128];
    size_t nn = bn ? mf_split(bn, '\t', fn, 128) : 0, nu = bu ? mf_split(bu, '\t', fu, 128) : 0;
    nn = nn > 128 ? 128 : nn;
    nu = nu > 128 ? 128 : nu;
    char *units[128];
    for (size_t j = 0; j < nn; j++)
        units[j] = j < nu ? fu[j] : (char *)"";
    int rc = nn ? mf_table_columns(tb, nn, fn, units, (long)blk + 2) : MF_EINPUT;
    free(bn);
    free(bu);
    if (rc != MF_OK)
        return mf_fail(err, MF_EINPUT, "%s:%zu: the data block has no names row",
                       tb->name, blk + 2);
    size_t end;
    if ((rc = mf_table_rows(tb, t, blk + 3, blk2 == (size_t)-1 ? t->nlines : blk2, 1, 0,
                            &end, err)) != MF_OK)
        return rc;
    tb->kind = "tensile";
    if (blk2 != (size_t)-1)
        snprintf(tb->note, sizeof tb->note,
                 "a second data block on line %zu (other channels) is not read", blk2 + 1);
    return MF_OK;
}

const struct mf_format mf_fmt_mts = {"MTS TestSuite (MPT export)", detect, parse};
