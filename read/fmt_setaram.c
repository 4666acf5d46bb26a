/* Setaram exports.  Calisto (TG-DSC): a title with the sample name, blocks
 * "TG :" / "HeatFlow :" with " Initial Mass : 34.04 mg", then a names row
 * "Index Time Furnace Sample TG HeatFlow" without units, blank-aligned.
 * Setaram's units for those signals are s, °C, °C, mg and mW.  The
 * micro-DSC layout (pyDSC's "Setaram3temptime"): the sample name, a names
 * row, a units row "/°C /s /mW", tab-separated. */
#define _GNU_SOURCE
#include "internal.h"

#include <string.h>
#include <strings.h>

static const char *const units_default[] = {
    "Time", "s", "Furnace", "°C", "Sample", "°C", "TG", "mg",
    "HeatFlow", "mW", "Heat Flow", "mW", NULL};

static const struct mf_keymap keys[] = {{"initial mass", "mass_mg"}, {NULL, NULL}};

static int detect(const struct mf_text *t)
{
    int heatflow = 0, mass = 0, units = 0;
    for (size_t i = 0; i < t->nlines && i < 40; i++) {
        const char *s = t->line[i];
        if (strstr(s, "HeatFlow") || strstr(s, "Heat Flow"))
            heatflow = 1;
        if (strstr(s, "Initial Mass :"))
            mass = 1;
        if (strncmp(s, "/\xC2\xB0" "C", 4) == 0 || strncmp(s, "/K\t", 3) == 0)
            units = 1;
    }
    return heatflow && (mass || units) ? 80 : 0;
}

static int parse(const struct mf_text *t, struct mf_table *tb, mf_error *err)
{
    struct mf_generic_cfg cfg = {keys, units_default, 0};
    int rc = mf_generic_parse(t, tb, &cfg, err);
    if (rc == MF_OK)
        tb->kind = "dsc";
    return rc;
}

const struct mf_format mf_fmt_setaram = {"Setaram (Calisto / micro-DSC)", detect, parse};
