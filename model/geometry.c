/* The actuator's geometry and material data (include/matfit/actuator.h,
 * docs/ACTUATOR.md).  Every dimension the paper does not give is an
 * assumption, listed by mf_actuator_assumptions(). */
#include "matfit/actuator.h"
#include "matfit/slurp.h"
#include "matfit/constants.h"

#include <assert.h>
#include <jansson.h>
#include <math.h>
#include <stdlib.h>
#include <stdio.h>
#include <string.h>

/* The made dimensions with a standard error: the printed CPLA sheet's
 * (its neck, its length and thickness, the sheet's), then the poured
 * silicone's (the sheet below from stock, the margin above poured). */
static const struct {
    const char *key;
    size_t off;
    double se;
} uncertain[MF_ACTUATOR_NSE] = {
    {"hinge_width_mm", offsetof(mf_actuator, hinge_width_mm), MF_PRINT_SE_MM},
    {"hinge_thickness_mm", offsetof(mf_actuator, hinge_thickness_mm), MF_PRINT_SE_MM},
    {"hinge_length_mm", offsetof(mf_actuator, hinge_length_mm), MF_PRINT_SE_MM},
    {"sheet_thickness_mm", offsetof(mf_actuator, sheet_thickness_mm), MF_PRINT_SE_MM},
    {"sheet_width_mm", offsetof(mf_actuator, sheet_width_mm), MF_PRINT_SE_MM},
    {"encap_below_mm", offsetof(mf_actuator, encap_below_mm), MF_PRINT_SE_MM},
    {"encap_above_mm", offsetof(mf_actuator, encap_above_mm), MF_POUR_SE_MM},
};

int mf_actuator_uncertain(size_t k, const char **name, size_t *offset)
{
    if (k >= MF_ACTUATOR_NSE)
        return MF_EINVAL;
    *name = uncertain[k].key;
    *offset = uncertain[k].off;
    return MF_OK;
}

/* The index of key among the uncertain dimensions, or -1. */
static int uncertain_index(const char *key)
{
    for (int k = 0; k < MF_ACTUATOR_NSE; k++)
        if (strcmp(uncertain[k].key, key) == 0)
            return k;
    return -1;
}

void mf_actuator_default(mf_actuator *a)
{
    memset(a, 0, sizeof *a);
    a->length_mm = 140;          /* paper */
    a->body_radius_mm = 10;      /* paper */
    a->chamber_radius_mm = 7;    /* assumption */
    a->chamber_fraction = 0.8;   /* assumption */
    a->chamber_floor_mm = 1.0;   /* assumption */
    a->sheet_width_mm = 20;      /* paper */
    /* assumptions, chosen together so that the model reproduces the
     * paper's three observations with the reference batch's materials:
     * about 60 mA at 12 V (the neck's R ≈ 200 Ω), the encapsulation's
     * surface near Tg (the paper's IR reading), and an actuator that stays
     * straight under 24 psi with no hinge heated (docs/ACTUATOR.md) */
    a->sheet_thickness_mm = 5.0;
    a->hinge_width_mm = 6.0;     /* the neck between the two notches */
    a->hinge_thickness_mm = 5.0; /* no groove: the neck is the sheet's thickness */
    a->hinge_length_mm = 10;
    a->nhinges = MF_HINGES;      /* paper: three hinges */
    a->hinge_pos_mm[0] = 30;     /* assumptions: hinge centres from the clamp */
    a->hinge_pos_mm[1] = 70;
    a->hinge_pos_mm[2] = 110;
    a->encap_below_mm = 2;       /* paper: a 2 mm silicone sheet */
    a->encap_above_mm = 2;       /* paper: a 2 mm margin above the sheet */
    a->body_continuity = 0.1;    /* assumption: the ribbed body */
    a->encap_top_exposed = 0;    /* paper: bonded to the body */
    a->silicone_density = 1080;  /* Dragon Skin 30 data sheet */
    a->silicone_cp = 1200;       /* assumption (silicone rubber) */
    a->silicone_k = 0.20;        /* assumption (silicone rubber) */
    a->cpla_k = 0.30;            /* assumption (carbon-filled PLA) */
    a->ambient_C = 22;
    a->lock_tolerance_deg = 1.0;
    a->object_mm = 0;            /* no object stated */
    a->mount_deg = 0;            /* assumption: base horizontal (the worst case) */
    for (int k = 0; k < MF_ACTUATOR_NSE; k++)
        a->se[k] = uncertain[k].se;

    snprintf(a->source, sizeof a->source, "the paper's actuator (defaults)");
}

const char *mf_actuator_assumptions(void)
{
    return "chamber_radius_mm = 7: the chambers as half-discs of 7 mm radius\n"
           "chamber_fraction = 0.8: chambers over 80 % of the length\n"
           "sheet_thickness_mm = 5.0: the printed CPLA sheet\n"
           "hinge_width_mm = 6, hinge_length_mm = 10, hinge_thickness_mm = 5: "
           "each indentation as two notches leaving a 6 mm neck 10 mm long, "
           "chosen so that the neck's resistance is about 200 ohm at its "
           "working temperature (the paper: 12 V, 60 mA) and the surface "
           "over it near Tg (the paper's IR reading)\n"
           "body_continuity = 0.1: a tenth of the ribbed body above the "
           "chamber floor carries strain continuously along the length\n"
           "encap_top_exposed = 0: the encapsulation's top face is bonded to "
           "the body and loses no heat to the air\n"
           "hinge_pos_mm = 30, 70, 110: hinge centres from the clamped end\n"
           "silicone_cp = 1200 J/(kg*K), silicone_k = 0.20 W/(m*K)\n"
           "cpla_k = 0.30 W/(m*K) (the paper measured it; the value is not "
           "in its text)\n"
           "chamber_floor_mm = 1: the floor covering the chambers, a "
           "continuous silicone layer as wide as the sheet\n";
}

int mf_actuator_load(const char *path, mf_actuator *a, mf_error *err)
{
    char *buf = NULL;
    size_t len = 0;
    /* a regular file of bounded size (a FIFO would block, /dev/zero never
     * end), then one parse */
    int rc = mf_slurp_path(path, 0, &buf, &len, err);
    if (rc != MF_OK)
        return rc;
    rc = mf_actuator_parse(mf_path_is_stdin(path) ? MF_STDIN_NAME : path, buf, len, a, err);
    free(buf);
    return rc;
}

int mf_actuator_parse(const char *path, const char *buf, size_t len, mf_actuator *a,
                      mf_error *err)
{
    json_error_t je;
    int rc;
    json_t *root = json_loadb(buf, len, JSON_REJECT_DUPLICATES, &je);
    if (!root)
        return mf_fail(err, MF_EINPUT, "%s:%d:%d: not valid JSON: %s", path,
                       je.line, je.column, je.text);
    if (!json_is_object(root)) {
        json_decref(root);
        return mf_fail(err, MF_EINPUT, "%s: expected a JSON object of "
                                       "geometry keys (docs/ACTUATOR.md)",
                       path);
    }
    static const struct {
        const char *key;
        size_t off;
    } keys[] = {
#define K(f) {#f, offsetof(mf_actuator, f)}
        K(length_mm), K(body_radius_mm), K(chamber_radius_mm),
        K(chamber_fraction), K(chamber_floor_mm), K(sheet_width_mm), K(sheet_thickness_mm),
        K(hinge_width_mm), K(hinge_thickness_mm), K(hinge_length_mm),
        K(encap_below_mm), K(encap_above_mm), K(body_continuity),
        K(encap_top_exposed), K(silicone_density), K(silicone_cp), K(silicone_k),
        K(cpla_k), K(ambient_C), K(lock_tolerance_deg), K(object_mm),
        K(mount_deg),
#undef K
    };
    const char *key;
    json_t *v;
    rc = MF_OK;
    json_object_foreach(root, key, v)
    {
        if (strcmp(key, "hinge_pos_mm") == 0) {
            /* any number of hinges, 1 to MF_HINGES_MAX (a hinge set
             * names each by one digit) */
            size_t nh = json_is_array(v) ? json_array_size(v) : 0;
            if (nh < 1 || nh > MF_HINGES_MAX) {
                rc = mf_fail(err, MF_EINPUT,
                             "%s: 'hinge_pos_mm' must be an array of 1 to %d numbers (the "
                             "hinges' centres from the clamp)",
                             path, MF_HINGES_MAX);
                break;
            }
            size_t i;
            for (i = 0; i < nh; i++) {
                json_t *x = json_array_get(v, i);
                if (!json_is_number(x) || !isfinite(json_number_value(x)))
                    break;
                a->hinge_pos_mm[i] = json_number_value(x);
            }
            if (i == nh)
                a->nhinges = (int)nh;
            if (i < nh) {
                /* ["a", 70, 110] put a hinge at 0 mm */
                rc = mf_fail(err, MF_EINPUT, "%s: 'hinge_pos_mm' entry %zu is not a number",
                             path, i + 1);
                break;
            }
            continue;
        }
        size_t k = 0;
        while (k < sizeof keys / sizeof keys[0] && strcmp(keys[k].key, key) != 0)
            k++;
        if (k == sizeof keys / sizeof keys[0]) {
            rc = mf_fail(err, MF_EINPUT,
                         "%s: unknown geometry key '%s' (docs/ACTUATOR.md)",
                         path, key);
            break;
        }
        /* {"value": v, "se": s}: a made dimension with its own standard
         * error (0: exact) */
        if (json_is_object(v)) {
            int u = uncertain_index(key);
            json_t *val = json_object_get(v, "value"), *se = json_object_get(v, "se");
            if (u < 0) {
                rc = mf_fail(err, MF_EINPUT, "%s: '%s' takes a number (only a made dimension "
                             "takes {\"value\", \"se\"}: %s, ...)", path, key, uncertain[0].key);
                break;
            }
            if (!json_is_number(val) || !json_is_number(se) || json_object_size(v) != 2 ||
                !(json_number_value(se) >= 0) || !isfinite(json_number_value(se)) ||
                !(json_number_value(se) < 0.5 * json_number_value(val))) {
                rc = mf_fail(err, MF_EINPUT, "%s: '%s' must be a number or {\"value\": V, "
                             "\"se\": S} with 0 <= S < V/2 (a standard error in mm)", path, key);
                break;
            }
            a->se[u] = json_number_value(se);
            v = val;
        }
        if (strcmp(key, "encap_top_exposed") == 0) {
            if (!json_is_number(v) ||
                (json_number_value(v) != 0 && json_number_value(v) != 1)) {
                rc = mf_fail(err, MF_EINPUT, "%s: '%s' must be 0 or 1", path, key);
                break;
            }
        } else if (!json_is_number(v) || !(json_number_value(v) > 0 ||
                                           strcmp(key, "ambient_C") == 0 ||
                                           strcmp(key, "mount_deg") == 0)) {
            rc = mf_fail(err, MF_EINPUT, "%s: '%s' must be a positive number",
                         path, key);
            break;
        }
        *(double *)((char *)a + keys[k].off) = json_number_value(v);
        size_t l = strlen(a->stated);
        /* the table's keys are short: every one fits (asserted) */
        assert(l + strlen(key) + 2 < sizeof a->stated);
        snprintf(a->stated + l, sizeof a->stated - l, "%s%s ", l ? "" : " ", key);
    }
    json_decref(root);
    if (rc == MF_OK)
        snprintf(a->source, sizeof a->source, "%s", path);
    if (rc == MF_OK && a->chamber_radius_mm >= a->body_radius_mm - 1)
        rc = mf_fail(err, MF_EINPUT,
                     "%s: chamber_radius_mm must leave at least 1 mm of wall "
                     "inside body_radius_mm",
                     path);
    if (rc == MF_OK && a->hinge_width_mm > a->sheet_width_mm)
        rc = mf_fail(err, MF_EINPUT, "%s: hinge_width_mm must not exceed "
                                     "sheet_width_mm", path);
    if (rc == MF_OK && a->hinge_thickness_mm > a->sheet_thickness_mm)
        rc = mf_fail(err, MF_EINPUT, "%s: hinge_thickness_mm must not exceed "
                                     "sheet_thickness_mm", path);
    if (rc == MF_OK && a->body_continuity > 1)
        rc = mf_fail(err, MF_EINPUT, "%s: body_continuity is a share, at most 1",
                     path);
    if (rc == MF_OK && !(a->mount_deg >= 0 && a->mount_deg <= 90))
        rc = mf_fail(err, MF_EINPUT, "%s: mount_deg = %g: expected the finger's base axis "
                     "below the horizontal, 0 (across the load) to 90 (pointing down)", path,
                     a->mount_deg);
    if (rc == MF_OK && a->chamber_fraction > 1)
        rc = mf_fail(err, MF_EINPUT, "%s: chamber_fraction is a share of the length, at most 1",
                     path);
    if (rc == MF_OK && !(a->ambient_C > -273.15 && a->ambient_C < MF_CPLA_MELT_ONSET_C))
        rc = mf_fail(err, MF_EINPUT, "%s: ambient_C = %g: expected a temperature above "
                     "absolute zero (-273.15 degC) and below the CPLA's melting onset (%g degC)",
                     path, a->ambient_C, MF_CPLA_MELT_ONSET_C);
    /* each hinge inside the finger, none overlapping the next: a hinge at
     * 500 mm on a 140 mm finger gave a 460 mm tip */
    for (size_t i = 0; rc == MF_OK && i < (size_t)a->nhinges; i++) {
        double x = a->hinge_pos_mm[i], half = 0.5 * a->hinge_length_mm;
        if (!(x - half >= 0 && x + half <= a->length_mm))
            rc = mf_fail(err, MF_EINPUT, "%s: hinge %zu at %g mm (%g mm long) is not inside "
                         "the finger (0 to %g mm)", path, i + 1, x, a->hinge_length_mm,
                         a->length_mm);
        else if (i > 0 && !(x - half >= a->hinge_pos_mm[i - 1] + half))
            rc = mf_fail(err, MF_EINPUT, "%s: hinges %zu and %zu (at %g and %g mm, %g mm long) "
                         "overlap or are out of order", path, i, i + 1, a->hinge_pos_mm[i - 1],
                         x, a->hinge_length_mm);
    }
    return rc;
}

int mf_materials_from_params(const mf_params *P, const mf_actuator *a,
                             mf_materials *m, mf_error *err)
{
    memset(m, 0, sizeof *m);
    int rc;
    if ((rc = mf_params_get(P, "E", &m->E, err)) ||
        (rc = mf_params_get(P, "resistivity", &m->rho, err)))
        return mf_fail(err, MF_EINPUT,
                       "the parameter file needs 'E' (matfit modulus) and "
                       "'resistivity' (matfit resistivity) for the actuator "
                       "model: %s",
                       err ? err->msg : "");
    mf_quantity q;
    size_t o = 0;
#define OR(name, field, dflt)                                                  \
    do {                                                                       \
        if (mf_params_get(P, name, &q, NULL) == MF_OK && !q.is_function)       \
            m->field = q.value;                                                \
        else {                                                                 \
            m->field = (dflt);                                                 \
            o += (size_t)snprintf(m->assumed + o, sizeof m->assumed - o,       \
                                  "%s%s = %g", o ? ", " : "", name,            \
                                  (double)(dflt));                             \
        }                                                                      \
    } while (0)
    OR("specific_heat", c_cpla, 1800.0);
    OR("density", density, 1210.0);
    OR("h", h, 20.0);
    OR("conductivity", k_cpla, a->cpla_k);
    OR("tg_dsc", tg_C, MF_TG_DEFAULT_C);
#undef OR
    /* the temperatures a hinge must stay below: the file's, else the
     * stated defaults (matfit/constants.h) */
    m->melt_C = mf_params_get(P, "cpla_melt_onset", &q, NULL) == MF_OK && !q.is_function
                    ? q.value
                    : MF_CPLA_MELT_ONSET_C;
    m->silicone_max_C =
        mf_params_get(P, "silicone_max_temperature", &q, NULL) == MF_OK && !q.is_function
            ? q.value
            : MF_SILICONE_MAX_C;
    /* the CPLA's strength(T), optional: the payload's strength criterion */
    m->has_strength = mf_params_get(P, "strength", &m->strength, NULL) == MF_OK &&
                      m->strength.is_function;
    /* the silicone's and the bond's strengths, optional: their criteria */
    static const char *const opt[3] = {"silicone_strength", "silicone_break_stretch",
                                       "bond_strength"};
    double *dst[3] = {&m->sil_strength, &m->sil_break_stretch, &m->bond_strength};
    for (int k = 0; k < 3; k++)
        *dst[k] = mf_params_get(P, opt[k], &q, NULL) == MF_OK && !q.is_function &&
                          q.value > (k == 1 ? 1 : 0)
                      ? q.value
                      : NAN;
    if (mf_params_get(P, "silicone", &q, NULL) == MF_OK && q.is_function &&
        strncmp(q.fn.form, "ogden", 5) == 0) {
        m->ogden_N = (int)q.fn.npar / 2;
        m->mu0 = 0;
        for (int k = 0; k < m->ogden_N; k++) {
            m->ogden_mu[k] = q.fn.value[2 * k];
            m->ogden_alpha[k] = q.fn.value[2 * k + 1];
            m->mu0 += 0.5 * m->ogden_mu[k] * m->ogden_alpha[k];
        }
        /* the file's shear_modulus could feed the same input: said */
        mf_quantity s;
        if (mf_params_get(P, "shear_modulus", &s, NULL) == MF_OK && !s.is_function &&
            fabs(s.value - m->mu0) > 1e-9 * fabs(m->mu0))
            snprintf(m->chosen, sizeof m->chosen,
                     "the silicone's initial shear modulus %.4g Pa from 'silicone' (%s), "
                     "not 'shear_modulus' (%.4g Pa)",
                     m->mu0, q.fn.form, s.value);
    } else if (mf_params_get(P, "shear_modulus", &q, NULL) == MF_OK) {
        m->mu0 = q.value;
    } else {
        m->mu0 = 0.2e6; /* Dragon Skin 30-like */
        o += (size_t)snprintf(m->assumed + o, sizeof m->assumed - o,
                              "%sshear_modulus = 0.2 MPa", o ? ", " : "");
    }
    return MF_OK;
}
