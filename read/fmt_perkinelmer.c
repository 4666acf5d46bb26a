/* PerkinElmer Pyris text export: "Key:<TAB>value" preamble (Sample ID,
 * Sample Weight: 7.026 mg, Method Steps ...), then numbered stage blocks
 * "1) TGA Isothermal", "2) DSC Temperature Scan", the first with a two-line
 * column header ("Unsubtracted" over "Weight"), tab-indented rows, and a
 * trailer.  Pyris writes time in min, temperatures in °C, weight in mg,
 * heat flow in mW; each stage is a segment. */
#define _GNU_SOURCE
#include "internal.h"

#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

static const struct mf_keymap keys[] = {
    {"sample weight", "mass_mg"}, {"sample id", "sample"}, {NULL, NULL}};

/* "3) TGA Isothermal": a stage header (the method steps read "3)<TAB>"). */
static int stage_line(const char *s, int *num)
{
    size_t k = 0;
    while (isdigit((unsigned char)s[k]))
        k++;
    if (k == 0 || s[k] != ')' || s[k + 1] != ' ' || !isalpha((unsigned char)s[k + 2]))
        return 0;
    *num = atoi(s);
    return 1;
}

static int detect(const struct mf_text *t)
{
    int weight = 0, stage = 0, n;
    for (size_t i = 0; i < t->nlines && i < 400; i++) {
        if (strncmp(t->line[i], "Sample Weight:", 14) == 0 || strstr(t->line[i], "Pyris"))
            weight = 1;
        if (stage_line(t->line[i], &n))
            stage = 1;
    }
    return weight && stage ? 90 : 0;
}

static const char *kind_of(const char *s)
{
    return strstr(s, "DSC") ? "dsc" : strstr(s, "TGA") ? "tga" : strstr(s, "TMA") ? "tma" : NULL;
}

/* Inputs/Returns: as struct mf_format's parse (read/internal.h). */
static int parse(const struct mf_text *t, struct mf_table *tb, mf_error *err)
{
    size_t first = (size_t)-1;
    int num;
    for (size_t i = 0; i < t->nlines; i++) {
        if (stage_line(t->line[i], &num)) {
            first = i;
            break;
        }
        const char *c = strchr(t->line[i], ':');
        if (c && c > t->line[i] && !isspace((unsigned char)t->line[i][0]))
            mf_table_meta_n(tb, t->line[i], (size_t)(c - t->line[i]), c + 1, strlen(c + 1),
                            (long)i + 1);
    }
    if (first == (size_t)-1 || first + 3 >= t->nlines)
        return mf_fail(err, MF_EINPUT, "%s: a Pyris export without a stage block "
                       "('1) ... Isothermal' and its two header lines)", tb->name);
    mf_table_translate(tb, keys);
    tb->kind = kind_of(t->line[first]);
    /* the two header lines, merged column by column */
    char *b1 = strdup(t->line[first + 1]), *b2 = strdup(t->line[first + 2]);
    char *f1[64], *f2[64], *names[64];
    if (!b1 || !b2) {
        free(b1);
        free(b2);
        return mf_fail(err, MF_ENOMEM, "%s: out of memory", tb->name);
    }
    size_t n1 = mf_split(b1[0] == '\t' ? b1 + 1 : b1, '\t', f1, 64);
    size_t n2 = mf_split(b2[0] == '\t' ? b2 + 1 : b2, '\t', f2, 64);
    n1 = n1 > 64 ? 64 : n1;
    n2 = n2 > 64 ? 64 : n2;
    while (n1 && !f1[n1 - 1][0])
        n1--;
    static const char *const pe_units[][2] = {
        {"Time", "min"}, {"Temperature", "°C"}, {"Weight", "mg"},
        {"Heat Flow", "mW"}, {"Flow", "mL/min"}};
    char *units[64];
    for (size_t j = 0; j < n1; j++) {
        char nm[128];
        snprintf(nm, sizeof nm, "%s%s%s", f1[j], j < n2 && f2[j][0] ? " " : "",
                 j < n2 ? f2[j] : "");
        names[j] = strdup(nm);
        units[j] = (char *)"";
        for (size_t u = 0; u < sizeof pe_units / sizeof pe_units[0]; u++)
            if (strstr(nm, pe_units[u][0])) {
                units[j] = (char *)pe_units[u][1];
                break;
            }
    }
    int rc = mf_table_columns(tb, n1, names, units, (long)first + 2);
    for (size_t j = 0; j < n1; j++)
        free(names[j]);
    free(b1);
    free(b2);
    if (rc != MF_OK)
        return mf_fail(err, MF_ENOMEM, "%s: out of memory", tb->name);
    tb->delimiter = ' ';
    size_t i = first + 3;
    int stage = num;
    for (;;) {
        size_t end;
        if ((rc = mf_table_rows(tb, t, i, t->nlines, 1, stage, &end, err)) != MF_OK)
            return rc;
        if (end < t->nlines && stage_line(t->line[end], &num)) {
            stage = num;
            i = end + 1;
            continue;
        }
        if (end < t->nlines)
            snprintf(tb->note, sizeof tb->note, "lines %zu-%zu after the last stage are "
                     "the trailer", end + 1, t->nlines);
        break;
    }
    return MF_OK;
}

const struct mf_format mf_fmt_perkinelmer = {"PerkinElmer Pyris (text export)", detect,
                                             parse};
