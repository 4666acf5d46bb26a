/* Instron Bluehill CSV: "Section : Key,Value" lines (Text Inputs : Specimen
 * label,"22L.3"; General : Start Date,...), a blank line, a names row and a
 * units row "(sec),(mm),(N)", comma-separated rows; "Total Cycle Count"
 * numbers the cycles of a cyclic test (its segments). */
#define _GNU_SOURCE
#include "internal.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

static int detect(const struct mf_text *t)
{
    int sect = 0, units = 0;
    for (size_t i = 0; i < t->nlines && i < 60; i++) {
        const char *s = t->line[i];
        if (strncmp(s, "Text Inputs :", 13) == 0 || strncmp(s, "General :", 9) == 0 ||
            strncmp(s, "Results Table", 13) == 0)
            sect = 1;
        if (strncmp(s, "(sec)", 5) == 0 || strncmp(s, "(s),", 4) == 0)
            units = 1;
    }
    return sect && units ? 90 : sect ? 50 : 0;
}

static int parse(const struct mf_text *t, struct mf_table *tb, mf_error *err)
{
    /* "Text Inputs : Specimen label,"22L.3"": key "Specimen label" */
    for (size_t i = 0; i < t->nlines && i < 200; i++) {
        const char *s = t->line[i], *c = strstr(s, " : ");
        if (!c)
            continue;
        const char *k = c + 3, *comma = strchr(k, ',');
        if (comma)
            mf_table_meta_n(tb, k, (size_t)(comma - k), comma + 1, strlen(comma + 1),
                            (long)i + 1);
    }
    int rc = mf_generic_parse(t, tb, NULL, err);
    if (rc != MF_OK)
        return rc;
    tb->kind = "tensile";
    mf_table_markers_from(tb, "Total Cycle Count");
    return MF_OK;
}

const struct mf_format mf_fmt_instron = {"Instron Bluehill (CSV)", detect, parse};
