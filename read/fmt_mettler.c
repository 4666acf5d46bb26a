/* Mettler Toledo STARe export: "Key:" lines each followed by indented value
 * lines (SampleID: "name, 4.9292 mg", Method:, ...), "Curve:" then a names
 * row and a units row "[s] [°C] [°C] [mg]", fixed-width rows, and a
 * trailer (LastKeyWD:, the STARe version).  The signal column is "Value":
 * its unit says what it is (mg: TGA, mW or W/g: DSC, µm: TMA). */
#define _GNU_SOURCE
#include "internal.h"

#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

static int detect(const struct mf_text *t)
{
    int curve = 0, sample = 0;
    for (size_t i = 0; i < t->nlines && i < 200; i++) {
        if (strncmp(t->line[i], "Curve:", 6) == 0)
            curve = 1;
        if (strncmp(t->line[i], "SampleID:", 9) == 0)
            sample = 1;
    }
    for (size_t i = t->nlines > 5 ? t->nlines - 5 : 0; i < t->nlines; i++)
        if (strstr(t->line[i], "STARe"))
            return 95;
    return curve && sample ? 85 : 0;
}

static int parse(const struct mf_text *t, struct mf_table *tb, mf_error *err)
{
    size_t curve = (size_t)-1;
    for (size_t i = 0; i < t->nlines; i++) {
        const char *s = t->line[i];
        size_t l = t->len[i];
        if (strncmp(s, "Curve:", 6) == 0) {
            curve = i;
            break;
        }
        if (l > 1 && s[l - 1] == ':' && !isspace((unsigned char)s[0])) {
            /* "Key:" and its indented value lines */
            char val[512] = "";
            size_t o = 0, k = i + 1;
            for (; k < t->nlines && isspace((unsigned char)t->line[k][0]) && t->len[k]; k++) {
                const char *v = t->line[k];
                while (isspace((unsigned char)*v))
                    v++;
                if (*v && o < sizeof val - 2)
                    o += (size_t)snprintf(val + o, sizeof val - o, "%s%s", o ? "; " : "", v);
            }
            mf_table_meta_n(tb, s, l - 1, val, strlen(val), (long)i + 1);
            if (strncmp(s, "SampleID:", 9) == 0) {
                /* "SR_TGA_K001_PP, 4.9292 mg" */
                const char *c = strrchr(val, ',');
                if (c) {
                    mf_table_meta_n(tb, "sample", 6, val, (size_t)(c - val), (long)i + 2);
                    char num[32];
                    if (sscanf(c + 1, " %31[0-9.] mg", num) == 1)
                        mf_table_meta(tb, "mass_mg", num, (long)i + 2);
                }
            }
        }
    }
    if (curve == (size_t)-1)
        return mf_fail(err, MF_EINPUT, "%s: a STARe export without its 'Curve:' "
                       "block; expected 'Curve:' before the names row", tb->name);
    tb->delimiter = ' ';
    struct mf_generic_cfg cfg = {NULL, NULL, curve + 1};
    int rc = mf_generic_parse(t, tb, &cfg, err);
    if (rc != MF_OK)
        return rc;
    for (size_t j = 0; j < tb->ncols; j++)
        if (strcasecmp(tb->cols[j].name, "Value") == 0) {
            const char *d = mf_unit_dimension(tb->cols[j].unit);
            tb->kind = !d ? NULL : strcmp(d, "mass") == 0 ? "tga"
                       : strcmp(d, "power") == 0 || strcmp(d, "specific power") == 0 ? "dsc"
                       : strcmp(d, "length") == 0 ? "tma" : NULL;
        }
    return MF_OK;
}

const struct mf_format mf_fmt_mettler = {"Mettler Toledo STARe (export)", detect, parse};
