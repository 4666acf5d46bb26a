/* NETZSCH Proteus ASCII export: "#KEY:VALUE" lines (#FORMAT:NETZSCH5,
 * #DECIMAL:POINT|COMMA, #SEPARATOR:SEMICOLON|COMMA|TAB, #MTYPE, #SAMPLE
 * MASS /mg, #EXO:1|-1, #RANGE and #SEG. n with the programmed rates, which
 * may hold a comma even where the data use points), a "##" names row with
 * units after '/', then the rows; a Segment column numbers the segments. */
#define _GNU_SOURCE
#include "internal.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

static const struct mf_keymap keys[] = {
    {"sample mass /mg", "mass_mg"}, {"sample", "sample"},
    {"instrument", "instrument"}, {"material", "material"}, {NULL, NULL}};

static int detect(const struct mf_text *t)
{
    for (size_t i = 0; i < t->nlines && i < 10; i++)
        if (strncmp(t->line[i], "#FORMAT:NETZSCH", 15) == 0 ||
            strncmp(t->line[i], "#EXPORTTYPE:", 12) == 0 ||
            strncmp(t->line[i], "#INSTRUMENT:NETZSCH", 19) == 0)
            return 95;
    return 0;
}

/* Inputs/Returns: as struct mf_format's parse (read/internal.h). */
static int parse(const struct mf_text *t, struct mf_table *tb, mf_error *err)
{
    size_t hdr = (size_t)-1;
    for (size_t i = 0; i < t->nlines; i++) {
        const char *s = t->line[i];
        if (strncmp(s, "##", 2) == 0) {
            hdr = i;
            break;
        }
        if (s[0] != '#')
            continue;
        const char *c = strchr(s, ':');
        if (!c)
            continue;
        mf_table_meta_n(tb, s + 1, (size_t)(c - s - 1), c + 1, strlen(c + 1), (long)i + 1);
    }
    if (hdr == (size_t)-1)
        return mf_fail(err, MF_EINPUT, "%s: a NETZSCH export without its '##' "
                       "row of column names; expected a line '##Temp./°C;...'",
                       tb->name);
    const char *v;
    if (!tb->decimal && (v = mf_table_meta_get(tb, "DECIMAL")))
        tb->decimal = strcasecmp(v, "COMMA") == 0 ? ',' : '.';
    if (!tb->delimiter && (v = mf_table_meta_get(tb, "SEPARATOR")))
        tb->delimiter = strcasecmp(v, "SEMICOLON") == 0 ? ';'
                        : strcasecmp(v, "TAB") == 0   ? '\t' : ',';
    if (!tb->delimiter)
        tb->delimiter = ';';
    if ((v = mf_table_meta_get(tb, "MTYPE")))
        tb->kind = strncasecmp(v, "DSC", 3) == 0 ? "dsc"
                   : strncasecmp(v, "DIL", 3) == 0 || strncasecmp(v, "TMA", 3) == 0 ? "tma"
                   : strncasecmp(v, "TG", 2) == 0 ? "tga" : NULL;
    if ((v = mf_table_meta_get(tb, "EXO")))
        mf_table_meta(tb, "exo", v[0] == '-' ? "down" : "up", 0);
    /* "#RANGE:37°C/15,0(K/min)/1000°C/...": the first programmed rate */
    if ((v = mf_table_meta_get(tb, "RANGE"))) {
        const char *k = strstr(v, "(K/min)");
        if (k) {
            const char *a = k;
            while (a > v && a[-1] != '/')
                a--;
            char num[32];
            snprintf(num, sizeof num, "%.*s", (int)(k - a), a);
            for (char *p = num; *p; p++)
                if (*p == ',')
                    *p = '.';
            mf_table_meta(tb, "rate_C_per_min", num, 0);
        }
    }
    mf_table_translate(tb, keys);
    char *buf = strdup(t->line[hdr] + 2), *f[256];
    if (!buf)
        return mf_fail(err, MF_ENOMEM, "%s: out of memory", tb->name);
    size_t n = mf_split(buf, tb->delimiter, f, 256);
    n = n > 256 ? 256 : n;
    while (n && !f[n - 1][0])
        n--;
    int rc = mf_table_columns(tb, n, f, NULL, (long)hdr + 1);
    free(buf);
    if (rc != MF_OK)
        return mf_fail(err, MF_ENOMEM, "%s: out of memory", tb->name);
    size_t end;
    if ((rc = mf_table_rows(tb, t, hdr + 1, t->nlines, 0, 0, &end, err)) != MF_OK)
        return rc;
    mf_table_markers_from(tb, "Segment");
    return MF_OK;
}

const struct mf_format mf_fmt_netzsch = {"NETZSCH Proteus (ASCII export)", detect, parse};
