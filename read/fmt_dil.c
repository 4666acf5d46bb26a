/* Dilatometer exports (Bähr / TA Instruments DIL 805, WinTA ".asc"; Linseis
 * and NETZSCH DIL write the same shape): a path line naming the .PAR
 * programme, one names line whose names are separated by " - " or " / "
 * ("No.   Temperature [°C] - Change in Length [µm]"), sometimes a units line
 * ("s °C %", which may list fewer units than names), then blank-aligned
 * rows that start with a row counter, comma decimals possible.  A relative
 * change in length in % needs no initial length. */
#define _GNU_SOURCE
#include "internal.h"

#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int detect(const struct mf_text *t)
{
    for (size_t i = 0; i < t->nlines && i < 6; i++)
        if (strstr(t->line[i], ".PAR") || strstr(t->line[i], "DIL805") ||
            strstr(t->line[i], "WinTA") || strstr(t->line[i], "WinTa"))
            return 90;
    return 0;
}

/* Splits the names line at " - " and " / ", the first piece also at runs
 * of two or more blanks ("No.   Temperature [°C]"). */
static size_t split_names(char *s, char **out, size_t max)
{
    size_t n = 0;
    char *p = s;
    while (*p && n < max) {
        while (*p == ' ')
            p++;
        if (!*p)
            break;
        char *e = p;
        while (*e && !((e[0] == ' ' && (e[1] == '-' || e[1] == '/') && e[2] == ' ') ||
                       (n == 0 && e[0] == ' ' && e[1] == ' ')))
            e++;
        char *next = *e ? (e[1] == ' ' ? e + 2 : e + 3) : e;
        while (e > p && e[-1] == ' ')
            e--;
        *e = '\0';
        out[n++] = p;
        p = next;
    }
    return n;
}

/* Inputs/Returns: as struct mf_format's parse (read/internal.h). */
static int parse(const struct mf_text *t, struct mf_table *tb, mf_error *err)
{
    size_t a, b;
    char d = mf_find_data(t, 0, tb->delimiter ? tb->delimiter : ' ', tb->decimal, &a, &b);
    if (!d)
        return mf_fail(err, MF_EINPUT, "%s: a dilatometer export without rows of "
                       "numbers", tb->name);
    tb->delimiter = d;
    /* the names line: the first line with " - " or " / " above the data */
    size_t hn = (size_t)-1, hu = (size_t)-1;
    for (size_t i = 0; i < a; i++)
        if (strstr(t->line[i], " - ") || strstr(t->line[i], " / "))
            hn = i;
    if (hn == (size_t)-1)
        return mf_fail(err, MF_EINPUT, "%s:%zu: no names line above the data; "
                       "expected 'Temperature [°C] - Change in Length [µm]'",
                       tb->name, a + 1);
    for (size_t i = hn + 1; i < a; i++)
        if (t->len[i] && !mf_line_numeric(t->line[i], ' ', 0, 1))
            hu = i;
    for (size_t i = 0; i < hn; i++)
        if (t->len[i] && !mf_table_meta_get(tb, "programme"))
            for (const char *s = t->line[i]; *s; s++)
                if (!isspace((unsigned char)*s)) {
                    mf_table_meta(tb, "programme", s, (long)i + 1);
                    break;
                }
    char *bn = strdup(t->line[hn]), *bu = hu != (size_t)-1 ? strdup(t->line[hu]) : NULL;
    char *names[64], *units[64], *uf[64];
    size_t nn = bn ? split_names(bn, names, 63) : 0, nu = 0;
    if (bu) {
        nu = mf_split(bu, ' ', uf, 64);
        nu = nu > 64 ? 64 : nu;
    }
    /* the rows' width decides whether a counter column is unnamed */
    char *tmp = strdup(t->line[a]), *f[64];
    size_t w = tmp ? mf_split(tmp, d, f, 64) : 0;
    free(tmp);
    int shift = nn + 1 == w;
    if (shift) {
        memmove(names + 1, names, nn * sizeof *names);
        names[0] = (char *)"No.";
        nn++;
    }
    for (size_t j = 0; j < nn; j++)
        units[j] = (char *)"";
    for (size_t k = 0; k < nu; k++)
        if (k + (size_t)shift < nn)
            units[k + (size_t)shift] = uf[k];
    int rc = MF_OK;
    if (nn != w)
        rc = mf_fail(err, MF_EINPUT, "%s:%zu: the names line holds %zu names but the "
                     "rows on line %zu hold %zu values", tb->name, hn + 1, nn, a + 1, w);
    else if (mf_table_columns(tb, nn, names, nu ? units : NULL, (long)hn + 1) != MF_OK)
        rc = mf_fail(err, MF_ENOMEM, "%s: out of memory", tb->name);
    free(bn);
    free(bu);
    if (rc != MF_OK)
        return rc;
    tb->kind = "tma";
    size_t end;
    return mf_table_rows(tb, t, a, t->nlines, 0, 0, &end, err);
}

const struct mf_format mf_fmt_dil = {"dilatometer (DIL 805 / WinTA .asc)", detect, parse};
