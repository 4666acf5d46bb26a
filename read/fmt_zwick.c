/* ZwickRoell testXpert text export: quoted "key" value "unit" lines (German
 * or English user interface; values may be text such as "nicht bekannt"),
 * the machine's own results among them, then a quoted names row and a
 * quoted units row, tab-separated rows.  The keys below are testXpert's.
 * The instrument's results are kept as metadata (reported_*) for
 * comparison, never used as inputs. */
#define _GNU_SOURCE
#include "internal.h"

#include <string.h>

static const struct mf_keymap keys[] = {
    {"probenbreite*", "width_mm"},       {"specimen width*", "width_mm"},
    {"probendicke*", "thickness_mm"},    {"specimen thickness*", "thickness_mm"},
    {"messl\xC3\xA4nge*", "gauge_length_mm"}, {"gauge length*", "gauge_length_mm"},
    {"anfangsmessl\xC3\xA4nge*", "gauge_length_mm"},
    {"pr\xC3\xBC" "fgeschwindigkeit*", "rate_mm_per_min"}, {"test speed*", "rate_mm_per_min"},
    {"vorkraft*", "preload_N"},          {"preload*", "preload_N"},
    {"e-modul*", "reported_modulus_MPa"}, {"modulus*", "reported_modulus_MPa"},
    {"kraftmaximum*", "reported_strength_MPa"},
    {"dehnung bei fmax*", "reported_strain_at_max_pct"},
    {"aktuelle probe*", "specimen"},     {"pr\xC3\xBC" "ftemperatur*", "temperature_C"},
    {NULL, NULL}};

static int detect(const struct mf_text *t)
{
    int quoted = 0, german = 0;
    for (size_t i = 0; i < t->nlines && i < 80; i++) {
        const char *s = t->line[i];
        if (s[0] == '"' && strchr(s, '\t'))
            quoted++;
        if (strstr(s, "Standardkraft") || strstr(s, "Probenbreite") || strstr(s, "testXpert") ||
            strstr(s, "Standard force"))
            german = 1;
    }
    return quoted >= 3 && german ? 90 : 0;
}

static int parse(const struct mf_text *t, struct mf_table *tb, mf_error *err)
{
    struct mf_generic_cfg cfg = {keys, NULL, 0};
    int rc = mf_generic_parse(t, tb, &cfg, err);
    if (rc == MF_OK)
        tb->kind = "tensile";
    return rc;
}

const struct mf_format mf_fmt_zwick = {"ZwickRoell testXpert (text export)", detect, parse};
