/* Mapping an export's table onto the contract: the test kind, the contract
 * columns (by the user's --map, else by the names instruments give them),
 * unit conversion, and the columns the contract asks for that follow from
 * others (stress from force over the cross-section, a heat flow per mass
 * times the mass, a relative length change). */
#define _GNU_SOURCE
#include "internal.h"
#include "matfit/bigalloc.h"

#include <ctype.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <regex.h>
#include <strings.h>

/* The names instruments give each contract column, normalised (lower
 * case, punctuation dropped, blanks single), best first.  A "~" entry
 * matches a name that contains it. */
static const struct {
    const char *canon;
    const char *dim; /* the unit dimension the column must have ("" any) */
    const char *names[16];
} synonyms[] = {
    {"temperature_C", "temperature",
     {"temperature_c", "sample temperature", "ts", "sample", "temperature", "temp",
      "sample temp", "t sample", "furnace temperature", "furnace", "program temperature",
      "tr", "~temperature", NULL}},
    {"time_s", "time",
     {"time_s", "time", "t", "laufzeit", "prüfzeit", "test time", "zeit", "elapsed time",
      "~time", NULL}},
    {"heat_flow_mW", "power|specific power",
     {"heat_flow_mw", "heat flow", "heatflow", "dsc", "heat flow normalized", "power",
      "value", "hf", "~heat flow", NULL}},
    {"dimension_change_um", "length|relative",
     {"dimension_change_um", "change in length", "dimension change", "dl", "delta l",
      "length change", "dimension", "rel change in length", "expansion", "~change in length",
      NULL}},
    {"strain", "relative",
     {"strain", "engineering strain", "tensile strain", "dehnung", "nominal strain",
      "compressive strain", "strain 1", "strain1", "_strain1", "_strain", "extensometer strain",
      NULL}},
    {"stress_MPa", "stress",
     {"stress_mpa", "engineering stress", "stress", "tensile stress", "spannung",
      "nominal stress", "compressive stress", NULL}},
    {"force_N", "force",
     {"force_n", "force", "load", "standardkraft", "kraft", "ch 1 kraft", "standard force",
      "_load", NULL}},
    {"extension_mm", "length",
     {"extension_mm", "extension", "displacement", "standardweg", "ch 1 weg", "weg",
      "crosshead", "standard travel", "_extension", "system displacement",
      "system displacement mm", "machine displacement", "deflection", NULL}},
    {"resistance_ohm", "resistance",
     {"resistance_ohm", "resistance", "r", "widerstand", NULL}},
    {"current_A", "current", {"current_a", "current", "i", NULL}},
    {"power_W", "power", {"power_w", "heater power", "power", NULL}},
    {"voltage_V", "voltage", {"voltage_v", "voltage", "u", "v", NULL}},
    {"stretch", "relative", {"stretch", "lambda", NULL}},
    {"nominal_stress_MPa", "stress", {"nominal_stress_mpa", NULL}},
    {"pressure_psi", "stress", {"pressure_psi", NULL}},
    {"pressure_kPa", "stress", {"pressure_kpa", NULL}},
    {"active", "", {"active", NULL}},
    {"joint1_deg", "angle", {"joint1_deg", NULL}},
    {"joint2_deg", "angle", {"joint2_deg", NULL}},
    {"joint3_deg", "angle", {"joint3_deg", NULL}},
};
#define NSYN (sizeof synonyms / sizeof synonyms[0])

/* The columns each kind reads (FORMATS.md). */
static const char *const kind_cols[][8] = {
    {"tensile", "strain", "stress_MPa", "extension_mm", "force_N", "time_s", NULL},
    {"dsc", "temperature_C", "heat_flow_mW", "time_s", NULL},
    {"tma", "temperature_C", "dimension_change_um", "time_s", NULL},
    {"resistance", "temperature_C", "resistance_ohm", "time_s", NULL},
    {"uniaxial", "stretch", "nominal_stress_MPa", "strain", "stress_MPa", NULL},
    {"joule", "time_s", "current_A", "voltage_V", "power_W", "temperature_C", NULL},
    {"bending", "pressure_psi", "pressure_kPa", "active", "joint1_deg", "joint2_deg",
     "joint3_deg", NULL},
    {"tga", "temperature_C", "time_s", NULL},
    {"actuator_heating", "time_s", "voltage_V", "current_A", "temperature_C", NULL},
};

static void normalise(const char *s, char *o, size_t n)
{
    size_t k = 0;
    int sp = 0;
    for (; *s && k + 4 < n; s++) {
        unsigned char c = (unsigned char)*s;
        if (c >= 0x80) { /* UTF-8: kept (ü, ä) */
            o[k++] = (char)c;
            sp = 0;
        } else if (isalnum(c) || c == '_') {
            if (sp && k)
                o[k++] = ' ';
            o[k++] = (char)tolower(c);
            sp = 0;
        } else {
            sp = 1;
        }
    }
    o[k] = '\0';
}

static int dim_ok(const char *want, const char *unit)
{
    if (!want[0] || !unit[0])
        return 1;
    const char *d = mf_unit_dimension(unit);
    if (!d)
        return 0;
    size_t l = strlen(d);
    for (const char *p = want; *p;) {
        size_t m = strcspn(p, "|");
        if (m == l && strncmp(p, d, l) == 0)
            return 1;
        p += m + (p[m] == '|');
    }
    return 0;
}

/* The table column automatic mapping gives canon, or -1 (taken: columns
 * already bound, or NULL for none). */
static long find_auto(const struct mf_table *tb, size_t s, const int *taken)
{
    for (size_t k = 0; synonyms[s].names[k]; k++) {
        const char *want = synonyms[s].names[k];
        int contains = want[0] == '~';
        for (size_t j = 0; j < tb->ncols; j++) {
            if (taken && taken[j])
                continue;
            char nm[128];
            normalise(tb->cols[j].name, nm, sizeof nm);
            if (strncmp(nm, "true ", 5) == 0)
                continue; /* true stress/strain are not the contract's */
            int hit = contains ? strstr(nm, want + 1) != NULL : strcmp(nm, want) == 0;
            if (hit && dim_ok(synonyms[s].dim, tb->cols[j].unit))
                return (long)j;
        }
    }
    return -1;
}

struct mapped {
    const char *canon;
    long col;         /* table column, -1 for derived */
    double scale, offset;
    int per_mass, relative;
    char unit[40];       /* the unit --map NAME=HEADER@UNIT says the column is in */
    char how[192];
    const char *assumed; /* the contract's unit, taken for a column with none */
};

/* The unit a contract column's name carries (FORMATS.md), taken for an
 * export's column that states none; NULL where the column has no unit
 * (active). */
static const char *contract_unit(const char *canon)
{
    static const struct {
        const char *suffix, *unit;
    } u[] = {{"_mW", "mW"}, {"_MPa", "MPa"}, {"_C", "degC"}, {"_s", "s"}, {"_um", "um"},
             {"_N", "N"},   {"_mm", "mm"},   {"_ohm", "ohm"}, {"_A", "A"}, {"_V", "V"},
             {"_W", "W"},   {"_psi", "psi"}, {"_kPa", "kPa"}, {"_deg", "deg"}};
    size_t n = strlen(canon);
    for (size_t i = 0; i < sizeof u / sizeof u[0]; i++) {
        size_t k = strlen(u[i].suffix);
        if (n > k && strcmp(canon + n - k, u[i].suffix) == 0)
            return u[i].unit;
    }
    if (strcmp(canon, "strain") == 0 || strcmp(canon, "stretch") == 0)
        return "1 (not %)";
    return NULL;
}

/* A column's name as its export writes it: "Name (unit)", or "Name". */
static void full_name(const struct mf_tcol *c, char *out, size_t cap)
{
    snprintf(out, cap, "%s%s%s%s", c->name, c->unit[0] ? " (" : "", c->unit,
             c->unit[0] ? ")" : "");
}

int mf_map_unit_check(const char *entry, const char *canon, const char *unit, mf_error *err)
{
    double sc, off;
    if (!unit[0] || mf_unit_factor(unit, canon, &sc, &off) < 0)
        return mf_fail(err, MF_EINVAL, "--map '%s': '%s' is not a unit of %s; expected "
                       "NAME=HEADER@UNIT with UNIT one the column could be in", entry, unit,
                       canon);
    return MF_OK;
}

/* A --map entry for canon: "NAME=HEADER[@UNIT][*F|/F]", HEADER a
 * column's name (with or without its unit), "#N", the N-th column, or
 * "~REGEX", the first column whose name matches (POSIX ERE, any case);
 * @UNIT the column's unit where the export states none or another.
 * Outputs: m->col, m->unit, and m->scale and m->how where a factor is given
 * Returns: 1 mapped, 0 no entry for canon, -1 with err naming the entry
 *          (no such column, a factor that is not a normal number). */
static int user_map(const struct mf_table *tb, const mf_read_opts *o, const char *canon,
                    struct mapped *m, mf_error *err)
{
    for (size_t i = 0; o && i < o->nmap; i++) {
        const char *e = o->map[i], *eq = strchr(e, '=');
        if (!eq || (size_t)(eq - e) != strlen(canon) || strncmp(e, canon, strlen(canon)) != 0)
            continue;
        char hdr[256];
        snprintf(hdr, sizeof hdr, "%s", eq + 1);
        double factor = NAN;
        char *op = strrchr(hdr, '*');
        char *dv = strrchr(hdr, '/');
        char *use = op && (!dv || op > dv) ? op : dv;
        if (use && use[1]) {
            double f = NAN;
            if (mf_number_parse(use + 1, strlen(use + 1), &f) == 0 ||
                strspn(use + 1, "0123456789.+-eE") == strlen(use + 1)) {
                /* a factor: it must scale, and stay a normal double both
                 * ways (1/1e-320 overflows, *1e-320 gives subnormals) */
                double g = *use == '*' ? f : 1 / f;
                if (!(isfinite(f) && fabs(f) >= DBL_MIN && isfinite(g) && fabs(g) >= DBL_MIN)) {
                    mf_fail(err, MF_EINVAL,
                            "--map %s: the factor '%s' is not a finite, non-zero, normal "
                            "number; expected HEADER*F or HEADER/F with F such a number",
                            e, use + 1);
                    return -1;
                }
                factor = g;
                *use = '\0';
            }
        }
        char *at = strrchr(hdr, '@');
        if (at) {
            /* a unit longer than any is none */
            if (mf_map_unit_check(e, canon, strlen(at + 1) < sizeof m->unit ? at + 1 : "",
                                  err) != MF_OK)
                return -1;
            snprintf(m->unit, sizeof m->unit, "%s", at + 1);
            *at = '\0';
        }
        size_t hl = strlen(hdr);
        while (hl && hdr[hl - 1] == ' ')
            hdr[--hl] = '\0';
        if (hdr[0] == '~') {
            /* a pattern: the export names the column a little differently
             * from file to file ("Force (kN) #2"), a recipe still finds it */
            regex_t re;
            if (regcomp(&re, hdr + 1, REG_EXTENDED | REG_ICASE | REG_NOSUB) != 0) {
                mf_fail(err, MF_EINVAL, "--map %s: '%s' is not a POSIX extended regular "
                        "expression", e, hdr + 1);
                return -1;
            }
            size_t j = 0;
            for (; j < tb->ncols; j++) {
                char full[300];
                full_name(&tb->cols[j], full, sizeof full);
                if (regexec(&re, full, 0, NULL, 0) == 0)
                    break;
            }
            regfree(&re);
            if (j == tb->ncols) {
                mf_fail(err, MF_EINPUT, "%s:%ld: --map %s: no column's name matches '%s'; "
                        "expected one of the names 'matfit info' lists to match", tb->name,
                        tb->header_line, e, hdr + 1);
                return -1;
            }
            snprintf(hdr, sizeof hdr, "#%zu", j + 1);
        }
        /* "#N": the N-th column (1-based), whatever it is named: a header in
         * an encoding the terminal cannot type, or none */
        if (hdr[0] == '#') {
            char *end;
            long pos = strtol(hdr + 1, &end, 10);
            if (end == hdr + 1 || *end || pos < 1 || (size_t)pos > tb->ncols) {
                mf_fail(err, MF_EINPUT, "%s:%ld: --map %s: no column %s; expected #1 to #%zu "
                        "(the table's columns in order)", tb->name, tb->header_line, e, hdr,
                        tb->ncols);
                return -1;
            }
            m->col = pos - 1;
            if (isfinite(factor)) { /* else the column's unit converts it */
                m->scale = factor;
                m->offset = 0;
                snprintf(m->how, sizeof m->how, "column %ld x %g (--map)", pos, factor);
            }
            return 1;
        }
        for (size_t j = 0; j < tb->ncols; j++) {
            char full[300];
            full_name(&tb->cols[j], full, sizeof full);
            if (strcmp(full, hdr) != 0 && strcasecmp(tb->cols[j].name, hdr) != 0)
                continue;
            m->col = (long)j;
            if (isfinite(factor)) {
                m->scale = factor;
                m->offset = 0;
                snprintf(m->how, sizeof m->how, "x %g (--map)", factor);
            }
            return 1;
        }
        mf_fail(err, MF_EINPUT,
                "%s:%ld: --map %s: no column '%s' in the header; expected one of "
                "the names 'matfit info' lists",
                tb->name, tb->header_line, e, hdr);
        return -1;
    }
    return 0;
}

static const char *const *cols_of(const char *kind)
{
    for (size_t k = 0; k < sizeof kind_cols / sizeof kind_cols[0]; k++)
        if (strcmp(kind_cols[k][0], kind) == 0)
            return kind_cols[k] + 1;
    return NULL;
}

const char *mf_map_infer_kind(const struct mf_table *tb);
const char *mf_map_infer_kind(const struct mf_table *tb)
{
    const char *std = mf_table_meta_get(tb, "standard");
    if (std && (strstr(std, "D412") || strstr(std, "ISO 37")))
        return "uniaxial"; /* rubber in tension */
    /* a stretch is a rubber's measure, not a tensile test's strain */
    for (size_t s = 0; s < NSYN; s++)
        if (strcmp(synonyms[s].canon, "stretch") == 0 && find_auto(tb, s, NULL) >= 0)
            return "uniaxial";
    struct {
        const char *kind, *canon;
    } by[] = {{"dsc", "heat_flow_mW"},         {"tma", "dimension_change_um"},
              {"resistance", "resistance_ohm"}, {"tensile", "force_N"},
              {"tensile", "stress_MPa"},        {"joule", "current_A"}};
    for (size_t b = 0; b < sizeof by / sizeof by[0]; b++)
        for (size_t s = 0; s < NSYN; s++)
            if (strcmp(synonyms[s].canon, by[b].canon) == 0 && find_auto(tb, s, NULL) >= 0)
                return by[b].kind;
    return NULL;
}

/* A metadata number, NAN when absent or not a number. */
static double meta_num(mf_dataset *ds, const char *key)
{
    double v = NAN;
    mf_dataset_meta_number_or(ds, key, NAN, &v, NULL);
    return v;
}

/* A column derived from another: name = factor × from. */
static int derive(mf_dataset *ds, const char *name, const char *from, double factor,
                  const char *file, mf_error *err)
{
    size_t n = mf_dataset_rows(ds);
    const double *x = mf_dataset_column(ds, from, NULL);
    double *v = malloc((n ? n : 1) * sizeof *v);
    if (!v || !x) {
        free(v);
        return mf_fail(err, MF_ENOMEM, "%s: out of memory", file);
    }
    for (size_t i = 0; i < n; i++)
        v[i] = factor * x[i];
    if (mf_dataset_add_column(ds, name, v) != MF_OK)
        return mf_fail(err, MF_ENOMEM, "%s: out of memory", file);
    return MF_OK;
}

int mf_map_columns(const struct mf_table *tb, const mf_read_opts *o, mf_dataset *ds,
                   struct mf_source_owned *src, mf_error *err);
int mf_map_columns(const struct mf_table *tb, const mf_read_opts *o, mf_dataset *ds,
                   struct mf_source_owned *src, mf_error *err)
{
    const char *kind = mf_dataset_kind(ds);
    const char *const *want = cols_of(kind);
    if (!want)
        return mf_fail(err, MF_EINPUT, "%s: test kind '%s' has no columns matfit reads",
                       tb->name, kind);
    /* every --map names a column of the kind, once: an unknown target
     * (heat_flow_mw) or a second binding would otherwise be ignored */
    for (size_t i = 0; o && i < o->nmap; i++) {
        const char *e = o->map[i], *eq = strchr(e, '=');
        size_t nl = eq ? (size_t)(eq - e) : strlen(e);
        int known = 0;
        for (size_t w = 0; want[w]; w++)
            known |= strlen(want[w]) == nl && strncmp(want[w], e, nl) == 0;
        if (!known) {
            char names[256] = "";
            size_t l = 0;
            for (size_t w = 0; want[w] && l + 32 < sizeof names; w++)
                l += (size_t)snprintf(names + l, sizeof names - l, "%s%s", w ? ", " : "",
                                      want[w]);
            return mf_fail(err, MF_EINVAL, "--map %s: test = %s has no column '%.*s'; expected "
                           "one of %s", e, kind, (int)nl, e, names);
        }
        for (size_t j = 0; j < i; j++)
            if (strncmp(o->map[j], e, nl) == 0 && o->map[j][nl] == '=')
                return mf_fail(err, MF_EINVAL, "--map %s: column '%.*s' is bound twice (also "
                               "--map %s); expected one binding per column", e, (int)nl, e,
                               o->map[j]);
    }
    int *taken = calloc(tb->ncols + 1, sizeof *taken);
    struct mapped m[12];
    size_t nm = 0;
    if (!taken)
        return mf_fail(err, MF_ENOMEM, "%s: out of memory", tb->name);
    int rc = MF_OK;
    for (size_t w = 0; want[w] && nm < 12; w++) {
        struct mapped x = {want[w], -1, 1, 0, 0, 0, "", "", NULL};
        int u = user_map(tb, o, want[w], &x, err);
        if (u < 0) {
            rc = MF_EINPUT;
            goto done;
        }
        if (!u) {
            size_t s = 0;
            while (s < NSYN && strcmp(synonyms[s].canon, want[w]) != 0)
                s++;
            if (s == NSYN || (x.col = find_auto(tb, s, taken)) < 0)
                continue;
        }
        taken[x.col] = 1;
        const struct mf_tcol *c = &tb->cols[x.col];
        const char *unit = x.unit[0] ? x.unit : c->unit;
        /* no unit and no factor: the contract's unit is taken, and said
         * (matfit info, the fit's notes, the parameter file's provenance) */
        if (!x.how[0] && !unit[0] && (x.assumed = contract_unit(want[w])))
            snprintf(x.how, sizeof x.how, "no unit stated: taken as %s (--map %s=%.60s@UNIT "
                     "says another)", x.assumed, want[w], c->name);
        if (!x.how[0] && unit[0]) {
            int f = mf_unit_factor(unit, want[w], &x.scale, &x.offset);
            if (f < 0) {
                rc = mf_fail(err, MF_EINPUT,
                             "%s:%ld: column '%s' is in '%s', which is not a unit of "
                             "%s; expected a unit of its kind, or --map %s=HEADER*FACTOR",
                             tb->name, tb->header_line, c->name, c->unit, want[w], want[w]);
                goto done;
            }
            x.per_mass = f == 1 && strcmp(want[w], "heat_flow_mW") == 0;
            x.relative = f == 1 && !x.per_mass;
            if (x.unit[0])
                snprintf(x.how, sizeof x.how, "taken as %s (--map)", unit);
            if (x.scale != 1 || x.offset != 0) {
                size_t l = strlen(x.how);
                snprintf(x.how + l, sizeof x.how - l, "%s%s x %g%s%g", l ? ": " : "", unit,
                         x.scale, x.offset < 0 ? " - " : " + ", fabs(x.offset));
            }
        }
        m[nm++] = x;
    }
    /* a rubber's table: a stretch beside a stress is its nominal stress (the
     * engineering stress on the undeformed section), a Stretch,Stress table
     * a uniaxial test's */
    if (strcmp(kind, "uniaxial") == 0) {
        long st = -1, ns = -1, ss = -1, sn = -1;
        for (size_t k = 0; k < nm; k++) {
            const char *c = m[k].canon;
            if (!strcmp(c, "stretch"))
                st = (long)k;
            else if (!strcmp(c, "nominal_stress_MPa"))
                ns = (long)k;
            else if (!strcmp(c, "stress_MPa"))
                ss = (long)k;
            else if (!strcmp(c, "strain"))
                sn = (long)k;
        }
        if (st >= 0 && ns < 0 && ss >= 0 && sn < 0) {
            m[ss].canon = "nominal_stress_MPa";
            if (m[ss].assumed) /* its unit note names the column it became */
                snprintf(m[ss].how, sizeof m[ss].how, "no unit stated: taken as %s (--map "
                         "nominal_stress_MPa=%.60s*F converts another)", m[ss].assumed,
                         tb->cols[m[ss].col].name);
        }
    }
    /* the values, converted; a cell that is not a number is an error */
    size_t n = tb->nrows;
    for (size_t k = 0; k < nm; k++) {
        const struct mf_tcol *c = &tb->cols[m[k].col];
        double *v = mf_big_realloc(NULL, (n ? n : 1) * sizeof *v);
        if (!v) {
            rc = mf_fail(err, MF_ENOMEM, "%s: out of memory", tb->name);
            goto done;
        }
        for (size_t i = 0; i < n; i++) {
            if (isnan(c->v[i])) {
                free(v);
                rc = mf_fail(err, MF_EINPUT,
                             "%s:%ld: column '%s' (%s) holds '%s'; expected a number",
                             tb->name, tb->row_line[i], c->name, m[k].canon,
                             c->bad_line == tb->row_line[i] && c->bad_text ? c->bad_text : "");
                goto done;
            }
            v[i] = m[k].scale * c->v[i] + m[k].offset;
        }
        if (m[k].per_mass) {
            double mass = meta_num(ds, "mass_mg");
            if (!(mass > 0)) {
                free(v);
                rc = mf_fail(err, MF_EINPUT,
                             "%s:%ld: column '%s' is a heat flow per mass (%s); the "
                             "sample mass is needed: --meta mass_mg=VALUE",
                             tb->name, tb->header_line, c->name, c->unit);
                goto done;
            }
            for (size_t i = 0; i < n; i++)
                v[i] *= mass;
            snprintf(m[k].how, sizeof m[k].how, "%s x mass_mg", c->unit);
        }
        if (m[k].relative) {
            /* a relative change: µm per mm of initial length × L0 */
            double L0 = meta_num(ds, "initial_height_mm");
            if (!(L0 > 0)) {
                L0 = 1;
                mf_dataset_set_meta(ds, "initial_height_mm", "1", 0);
                mf_dataset_set_meta(ds, "length_basis",
                                    "relative (the export gives the relative change; "
                                    "initial_height_mm = 1 is nominal)", 0);
            }
            for (size_t i = 0; i < n; i++)
                v[i] *= 1e3 * L0;
            snprintf(m[k].how, sizeof m[k].how, "%s relative x initial_height_mm",
                     c->unit);
        }
        if ((rc = mf_dataset_add_column(ds, m[k].canon, v)) != MF_OK) {
            rc = mf_fail(err, MF_ENOMEM, "%s: out of memory", tb->name);
            goto done;
        }
    }
    src->cols = calloc(nm + 2, sizeof *src->cols);
    if (!src->cols) {
        rc = mf_fail(err, MF_ENOMEM, "%s: out of memory", tb->name);
        goto done;
    }
    for (size_t k = 0; k < nm; k++) {
        const struct mf_tcol *c = &tb->cols[m[k].col];
        src->cols[k] = (mf_source_col){mf_source_str(src, m[k].canon),
                                       mf_source_str(src, c->name),
                                       mf_source_str(src, c->unit),
                                       mf_source_str(src, m[k].how),
                                       m[k].assumed};
    }
    src->pub.ncols = nm;
    /* stress from force over the cross-section where the export gives
     * force and strain (testXpert without a gauge length, a cylinder) */
    if ((strcmp(kind, "tensile") == 0 || strcmp(kind, "uniaxial") == 0) &&
        !mf_dataset_has(ds, "stress_MPa") && mf_dataset_has(ds, "force_N")) {
        double w = meta_num(ds, "width_mm"), th = meta_num(ds, "thickness_mm");
        double dia = meta_num(ds, "diameter_mm"), area = w * th;
        const char *how = "force_N / (width_mm x thickness_mm)";
        if (!(area > 0) && dia > 0) {
            area = M_PI * dia * dia / 4;
            how = "force_N / (pi diameter_mm^2 / 4)";
        }
        int have_strain = mf_dataset_has(ds, "strain");
        double L = meta_num(ds, "gauge_length_mm");
        if (area > 0 && (have_strain || (dia > 0 && L > 0))) {
            if ((rc = derive(ds, "stress_MPa", "force_N", 1 / area, tb->name, err)) != MF_OK)
                goto done;
            src->cols[src->pub.ncols++] =
                (mf_source_col){"stress_MPa", "", "", mf_source_str(src, how), NULL};
            if (!have_strain && mf_dataset_has(ds, "extension_mm")) {
                if ((rc = derive(ds, "strain", "extension_mm", 1 / L, tb->name, err)) != MF_OK)
                    goto done;
                src->cols[src->pub.ncols++] =
                    (mf_source_col){"strain", "", "", "extension_mm / gauge_length_mm",
                                    NULL};
            }
        }
    }
done:
    free(taken);
    return rc;
}
