/* TA Instruments Universal Analysis / TRIOS text export: a header block of
 * "Key<TAB>value[<TAB>unit]" lines (Instrument, Module, Sample, Size in mg,
 * Exotherm Up|Down, Nsig and Sig1..SigN naming the signals with their
 * units, OrgMethod steps), then StartOfData and tab-separated rows.  Rows
 * whose time is a negative whole number (-3 first, -1 last, -2 between
 * method segments) are UA's markers, not data: they end a segment. */
#define _GNU_SOURCE
#include "internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

static const struct mf_keymap keys[] = {
    {"size", "mass_mg"}, {"sample", "sample"}, {"instrument", "instrument"},
    {NULL, NULL}};

static size_t start_of_data(const struct mf_text *t)
{
    for (size_t i = 0; i < t->nlines && i < 2000; i++)
        if (strncmp(t->line[i], "StartOfData", 11) == 0)
            return i;
    return (size_t)-1;
}

static int detect(const struct mf_text *t)
{
    if (start_of_data(t) == (size_t)-1)
        return 0;
    for (size_t i = 0; i < t->nlines && i < 200; i++)
        if (strncmp(t->line[i], "Sig1\t", 5) == 0 || strncmp(t->line[i], "Nsig\t", 5) == 0)
            return 95;
    return 60;
}

/* Inputs/Returns: as struct mf_format's parse (read/internal.h). */
static int parse(const struct mf_text *t, struct mf_table *tb, mf_error *err)
{
    size_t sod = start_of_data(t);
    char *names[256];
    size_t nsig = 0;
    int rc = MF_OK;
    for (size_t i = 0; i < sod; i++) {
        char *buf = strdup(t->line[i]), *f[8];
        if (!buf)
            return mf_fail(err, MF_ENOMEM, "%s: out of memory", tb->name);
        size_t n = mf_split(buf, '\t', f, 8);
        n = n > 8 ? 8 : n;
        if (n >= 2 && strncmp(f[0], "Sig", 3) == 0 && f[0][3] >= '1' && f[0][3] <= '9') {
            int k = atoi(f[0] + 3);
            if (k >= 1 && k <= 256 && (size_t)k > nsig) {
                for (size_t j = nsig; j < (size_t)k; j++)
                    names[j] = NULL;
                nsig = (size_t)k;
            }
            if (k >= 1 && k <= 256 && !names[k - 1])
                names[k - 1] = strdup(f[1]);
        } else if (n >= 2) {
            char val[256] = "";
            size_t o = 0;
            for (size_t k = 1; k < n && o < sizeof val - 2; k++)
                o += (size_t)snprintf(val + o, sizeof val - o, "%s%s", o ? " " : "", f[k]);
            if (strcmp(f[0], "OrgMethod") == 0) {
                /* "2: Ramp 10.00 °C/min to 120.00 °C": the first ramp rate */
                const char *r = strstr(val, "Ramp ");
                if (r && !mf_table_meta_get(tb, "rate_C_per_min")) {
                    char num[32];
                    if (sscanf(r + 5, "%31[0-9.]", num) == 1)
                        mf_table_meta(tb, "rate_C_per_min", num, (long)i + 1);
                }
            }
            if (strcmp(f[0], "Module") == 0) {
                tb->kind = strncasecmp(val, "DSC", 3) == 0 || strncasecmp(val, "MDSC", 4) == 0
                               ? "dsc"
                           : strncasecmp(val, "TMA", 3) == 0 ? "tma"
                           : strncasecmp(val, "TGA", 3) == 0 ? "tga"
                           : strncasecmp(val, "DMA", 3) == 0 ? "dma" : NULL;
            }
            mf_table_meta(tb, f[0], val, (long)i + 1);
        } else if (n == 1 && strncasecmp(f[0], "Exotherm", 8) == 0) {
            mf_table_meta(tb, "Exotherm", f[0] + 8, (long)i + 1);
        }
        free(buf);
    }
    const char *exo = mf_table_meta_get(tb, "Exotherm");
    if (exo)
        mf_table_meta(tb, "exo", strcasestr(exo, "down") ? "down" : "up", 0);
    mf_table_translate(tb, keys);
    for (size_t j = 0; j < nsig; j++)
        if (!names[j]) {
            rc = mf_fail(err, MF_EINPUT, "%s: signal Sig%zu is not named in the "
                         "header; expected a line 'Sig%zu<TAB>Name (unit)'",
                         tb->name, j + 1, j + 1);
            goto done;
        }
    if (nsig == 0) {
        rc = mf_fail(err, MF_EINPUT, "%s:%zu: StartOfData without Sig1..SigN lines "
                     "naming the columns", tb->name, sod + 1);
        goto done;
    }
    if ((rc = mf_table_columns(tb, nsig, names, NULL, (long)sod + 1)) != MF_OK) {
        rc = mf_fail(err, MF_ENOMEM, "%s: out of memory", tb->name);
        goto done;
    }
    tb->delimiter = '\t';
    if (!tb->decimal)
        tb->decimal = '.';
    size_t end;
    if ((rc = mf_table_rows(tb, t, sod + 1, t->nlines, 0, 0, &end, err)) != MF_OK)
        goto done;
    /* the marker rows: dropped, each one ends a segment */
    {
        size_t k = 0;
        int seg = 0, dropped = 0;
        double *t0 = tb->cols[0].v;
        for (size_t i = 0; i < tb->nrows; i++) {
            double v = t0[i];
            if (v < 0 && v == floor(v) && v >= -9) {
                if (k > 0)
                    seg++;
                dropped++;
                continue;
            }
            for (size_t j = 0; j < tb->ncols; j++)
                tb->cols[j].v[k] = tb->cols[j].v[i];
            tb->row_line[k] = tb->row_line[i];
            tb->marker[k] = seg;
            k++;
        }
        tb->nrows = k;
        if (dropped)
            snprintf(tb->note, sizeof tb->note, "%d marker row%s (negative time) left out",
                     dropped, dropped == 1 ? "" : "s");
    }
done:
    for (size_t j = 0; j < nsig; j++)
        free(names[j]);
    return rc;
}

const struct mf_format mf_fmt_ta = {"TA Instruments (Universal Analysis/TRIOS text)",
                                    detect, parse};
