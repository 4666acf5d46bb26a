/* The actuator model's predictions as documents (include/matfit/predict.h):
 * the options by their CLI names, the runs, the JSON of `matfit predict`. */
#include "matfit/calibrate.h"
#include "matfit/predict.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "matfit/constants.h"
#include "matfit/ogden.h"
#include "matfit/guard.h"
#include "matfit/plausible.h"
#include "matfit/warning.h"
#include "matfit/report.h"
#include "matfit/report_actuator.h"
#include "kind.h"

int mf_predict_options_init(mf_predict_options *o, const char *what, mf_error *err)
{
    memset(o, 0, sizeof *o);
    /* `matfit predict`'s defaults: 12 V for 180 s of a 1200 s history;
     * bending at 4-24 psi with each hinge and all three heated; locking at
     * 24 psi with all three */
    o->ho = (mf_heating_options){MF_DRIVE_VOLTAGE, 12, 180, 1200, 0.5, 0};
    o->bo = (mf_bending_options){0, NAN, 12, {0}, 0, 0, 0};
    for (int h = 0; h < MF_HINGES_MAX; h++)
        o->bo.hinge_T_each[h] = NAN;
    o->unit_Pa = MF_PA_PER_PSI;
    o->tolerance_deg = NAN;
    o->object_mm = NAN;
    o->mount_deg = NAN;
    o->uncertainty = MF_UNC_LINEAR;
    o->draws = 1000;
    o->seed = 1;
    static const double psi[] = {4, 8, 12, 16, 18, 20, 24};
    static const unsigned sets[] = {1, 2, 4, 7};
    if (!what || (strcmp(what, "heating") && strcmp(what, "bending") && strcmp(what, "lock") &&
                  strcmp(what, "transient")))
        return mf_fail(err, MF_EINVAL, "unknown model '%s'; expected heating, bending, lock or "
                       "transient", what ? what : "");
    o->what = what[0] == 'h' ? MF_PREDICT_HEATING
              : what[0] == 'b' ? MF_PREDICT_BENDING
              : what[0] == 'l' ? MF_PREDICT_LOCK
                               : MF_PREDICT_TRANSIENT;
    int lock = o->what == MF_PREDICT_LOCK || o->what == MF_PREDICT_TRANSIENT;
    o->release_s = 600;
    if (o->what == MF_PREDICT_TRANSIENT) {
        /* the paper's protocol: on for over 2 min to the steady current,
         * cooled under the pressure, released once locked */
        o->ho = (mf_heating_options){MF_DRIVE_VOLTAGE, 12, 180, 900, 1, 0};
    }
    o->np = lock ? 1 : sizeof psi / sizeof psi[0];
    o->na = lock ? 1 : sizeof sets / sizeof sets[0];
    o->pressure = malloc(o->np * sizeof *o->pressure);
    o->active = malloc(o->na * sizeof *o->active);
    if (!o->pressure || !o->active) {
        mf_predict_options_clear(o);
        return mf_fail(err, MF_ENOMEM, "out of memory");
    }
    if (lock) {
        o->pressure[0] = 24;
        o->active[0] = 7;
    } else {
        memcpy(o->pressure, psi, sizeof psi);
        memcpy(o->active, sets, sizeof sets);
    }
    return MF_OK;
}

void mf_predict_options_clear(mf_predict_options *o)
{
    free(o->pressure);
    free(o->active);
    free(o->compare);
    o->pressure = NULL;
    o->active = NULL;
    o->compare = NULL;
    o->np = o->na = 0;
}

mf_predict_options *mf_predict_options_alloc(const char *what, mf_error *err)
{
    mf_predict_options *o = malloc(sizeof *o);
    if (!o) {
        mf_fail(err, MF_ENOMEM, "out of memory");
        return NULL;
    }
    if (mf_predict_options_init(o, what, err) != MF_OK) {
        free(o);
        return NULL;
    }
    return o;
}

void mf_predict_options_free(mf_predict_options *o)
{
    if (!o)
        return;
    mf_predict_options_clear(o);
    free(o);
}

/* "a,b,c" into a new array of numbers (or hinge sets); -1 when malformed. */
static long parse_list(const char *s, int sets, void **out)
{
    size_t n = 1, k = 0;
    for (const char *p = s; *p; p++)
        n += *p == ',';
    double *v = sets ? NULL : malloc(n * sizeof *v);
    unsigned *a = sets ? malloc(n * sizeof *a) : NULL;
    if (!v && !a)
        return -2;
    for (const char *p = s;; k++) {
        size_t len = strcspn(p, ",");
        char *end;
        if (len == 0 || (sets ? mf_hinge_set_parse(p, len, &a[k]) != MF_OK
                              : ((v[k] = strtod(p, &end)), end != p + len || !isfinite(v[k])))) {
            free(v);
            free(a);
            return -1;
        }
        p += len;
        if (!*p++)
            break;
    }
    *out = sets ? (void *)a : (void *)v;
    return (long)n;
}

static int positive(const char *name, const char *value, double *out, mf_error *err)
{
    double v;
    if (mf_opt_number(name, value, 1, 0, &v, err) != MF_OK || !(v > 0))
        return mf_fail(err, MF_EINVAL, "option '%s' takes a positive number, not '%s'", name,
                       value ? value : "");
    *out = v;
    return MF_OK;
}

/* The options each model uses, by index into MF_PREDICT_OPTIONS. */
static const char *const names[] = {"voltage", "current", "on", "duration", "dt",
                                    "stop-at-tg", "sample", "sweep", "pressure", "unit",
                                    "active", "nonlinear", "hinge-temperature", "tolerance",
                                    "compare", "uncertainty", "draws", "seed", "release",
                                    "state", "object", "strict", "mount", "sensitivity"};
#define BIT(k) (1u << (k))
#define OPT_DRIVE (BIT(0) | BIT(1))
#define OPT_TIME (BIT(2) | BIT(3) | BIT(4) | BIT(5))
#define OPT_UNC (BIT(15) | BIT(16) | BIT(17) | BIT(23))
#define OPT_BEND (BIT(8) | BIT(9) | BIT(10) | BIT(11) | BIT(12))
static const unsigned uses[4] = {
    OPT_DRIVE | OPT_TIME | BIT(6) | BIT(7) | OPT_UNC | BIT(21),  /* heating */
    OPT_DRIVE | OPT_BEND | BIT(14) | OPT_UNC | BIT(21),          /* bending */
    OPT_DRIVE | OPT_BEND | BIT(13) | OPT_UNC | BIT(19) | BIT(20) | BIT(21) | BIT(22), /* lock */
    OPT_DRIVE | BIT(2) | BIT(3) | BIT(4) | BIT(8) | BIT(9) | BIT(10) | BIT(11) |
        OPT_UNC | BIT(18) | BIT(21)};                  /* transient */
static const char *const model_name[4] = {"heating", "bending", "lock", "transient"};

static int set_one(mf_predict_options *o, const char *name, const char *value,
                   mf_error *err);

int mf_predict_set(mf_predict_options *o, const char *name, const char *value,
                   mf_error *err)
{
    size_t k = 0;
    while (k < sizeof names / sizeof names[0] && strcmp(names[k], name) != 0)
        k++;
    if (k == sizeof names / sizeof names[0])
        return mf_opt_unknown("predict", name, MF_PREDICT_OPTIONS, err);
    if (!(uses[o->what] & BIT(k)))
        return mf_fail(err, MF_EINVAL, "option '%s' does not apply to predict %s", name,
                       model_name[o->what]);
    int rc = set_one(o, name, value, err);
    if (rc == MF_OK)
        o->given |= BIT(k);
    return rc;
}


/* "AsBsC" with the separators a and b: three numbers by strtod (the C
 * locale's, core/clocale.h), x[3]; 0, or -1 when v is not that. */
static int three_numbers(const char *v, char a, char b, double x[3])
{
    const char *p = v;
    char *end;
    for (int k = 0; k < 3; k++) {
        x[k] = strtod(p, &end);
        if (end == p || (k < 2 && *end != (k == 0 ? a : b)) || (k == 2 && *end))
            return -1;
        p = end + 1;
    }
    return 0;
}

/* Inputs:  name, value  one option (already known to apply to o->what)
 * Returns: MF_OK with o changed; MF_EINVAL with err naming the option and
 *          what it takes, o unchanged. */
static int set_one(mf_predict_options *o, const char *name, const char *value,
                   mf_error *err)
{
    const char *v = value ? value : "";
    double x[3];
    int w;
    if ((strcmp(name, "voltage") == 0 || strcmp(name, "current") == 0) && strchr(v, ',')) {
        /* one drive per hinge (0: not driven): the hinge set is the driven
         * hinges */
        double d[MF_HINGES_MAX];
        size_t n = 0;
        unsigned mask = 0;
        double big = 0;
        for (const char *p = v;; n++) {
            char *end;
            double x1 = strtod(p, &end);
            if (n == MF_HINGES_MAX || end == p || !(x1 >= 0) || !isfinite(x1) ||
                (*end && *end != ','))
                return mf_fail(err, MF_EINVAL, "option '%s' takes one value, or one per hinge "
                               "separated by commas (0: not driven; at most %d), not '%s'",
                               name, MF_HINGES_MAX, v);
            d[n] = x1;
            if (x1 > 0)
                mask |= 1u << n;
            big = fmax(big, x1);
            if (!*end)
                break;
            p = end + 1;
        }
        n++;
        if (!mask)
            return mf_fail(err, MF_EINVAL, "option '%s' drives no hinge: '%s'", name, v);
        unsigned *act = malloc(sizeof *act);
        if (!act)
            return mf_fail(err, MF_ENOMEM, "out of memory");
        *act = mask;
        free(o->active);
        o->active = act;
        o->na = 1;
        o->ndrive = n;
        memcpy(o->drive_each, d, n * sizeof *d);
        o->ho.drive = name[0] == 'v' ? MF_DRIVE_VOLTAGE : MF_DRIVE_CURRENT;
        o->ho.value = big;
        o->bo.drive_V = name[0] == 'v' ? big : o->bo.drive_V;
        o->bo.drive_A = name[0] == 'v' ? 0 : big;
    } else if (strcmp(name, "voltage") == 0 || strcmp(name, "current") == 0) {
        if (positive(name, value, &x[0], err) != MF_OK)
            return MF_EINVAL;
        o->ndrive = 0;
        o->ho.drive = name[0] == 'v' ? MF_DRIVE_VOLTAGE : MF_DRIVE_CURRENT;
        o->ho.value = x[0];
        /* the hinges of bending and lock are heated the same way */
        if (name[0] == 'v') {
            o->bo.drive_V = x[0];
            o->bo.drive_A = 0;
        } else
            o->bo.drive_A = x[0];
    } else if (strcmp(name, "on") == 0) {
        if (mf_opt_number(name, value, 0, HUGE_VAL, &o->ho.t_on, err) != MF_OK)
            return MF_EINVAL;
    } else if (strcmp(name, "duration") == 0) {
        return positive(name, value, &o->ho.t_end, err);
    } else if (strcmp(name, "dt") == 0) {
        return positive(name, value, &o->ho.dt, err);
    } else if (strcmp(name, "stop-at-tg") == 0 || strcmp(name, "nonlinear") == 0 ||
               strcmp(name, "strict") == 0 || strcmp(name, "sensitivity") == 0) {
        w = 1;
        if (value && mf_opt_word(name, value, "0|1", &w, err) != MF_OK)
            return MF_EINVAL;
        *(strcmp(name, "strict") == 0        ? &o->strict
          : strcmp(name, "sensitivity") == 0 ? &o->sensitivity
          : name[0] == 's'            ? &o->ho.stop_at_tg
                                      : &o->bo.nonlinear) = w;
    } else if (strcmp(name, "sample") == 0) {
        if (three_numbers(v, 'x', 'x', x) != 0 ||
            !(x[0] > 0 && x[1] > 0 && x[2] > 0))
            return mf_fail(err, MF_EINVAL, "option 'sample' takes LxWxT in mm, e.g. 10x10x2, "
                           "not '%s'", v);
        memcpy(o->sample_mm, x, sizeof x);
        o->bare = 1;
    } else if (strcmp(name, "sweep") == 0) {
        if (strncmp(v, "thickness=", 10) != 0 || three_numbers(v + 10, ':', ':', x) != 0 ||
            !(x[0] > 0 && x[1] >= x[0] && x[2] > 0))
            return mf_fail(err, MF_EINVAL, "option 'sweep' takes thickness=A:B:STEP in mm, "
                           "not '%s'", v);
        memcpy(o->sweep_mm, x, sizeof x);
        o->sweep = 1;
    } else if (strcmp(name, "pressure") == 0 || strcmp(name, "active") == 0) {
        int sets = name[0] == 'a';
        void *arr = NULL;
        long n = parse_list(v, sets, &arr);
        if (n == -2)
            return mf_fail(err, MF_ENOMEM, "out of memory");
        if (n < 1)
            return sets ? mf_fail(err, MF_EINVAL, "option 'active' takes hinge digits 1-%d or "
                                  "none, separated by commas, not '%s'", MF_HINGES_MAX, v)
                        : mf_fail(err, MF_EINVAL, "option 'pressure' takes numbers separated "
                                  "by commas, not '%s'", v);
        if (sets) {
            free(o->active);
            o->active = arr;
            o->na = (size_t)n;
        } else {
            free(o->pressure);
            o->pressure = arr;
            o->np = (size_t)n;
        }
    } else if (strcmp(name, "unit") == 0) {
        if (mf_opt_word(name, value, "psi|kPa", &w, err) != MF_OK)
            return MF_EINVAL;
        o->unit_Pa = w == 0 ? MF_PA_PER_PSI : 1000;
    } else if (strcmp(name, "hinge-temperature") == 0) {
        return mf_opt_number(name, value, 1, 0, &o->bo.hinge_T_C, err);
    } else if (strcmp(name, "tolerance") == 0) {
        /* a hinge turning by more than a quarter turn has folded: no
         * opening criterion (MF_JOINT_MAX_DEG) */
        if (positive(name, value, &x[0], err) != MF_OK)
            return MF_EINVAL;
        if (x[0] > MF_JOINT_MAX_DEG)
            return mf_fail(err, MF_EINVAL, "option 'tolerance' takes a rotation up to %g deg "
                           "(a hinge turning further has folded), not %g", MF_JOINT_MAX_DEG,
                           x[0]);
        o->tolerance_deg = x[0];
    } else if (strcmp(name, "object") == 0) {
        return positive(name, value, &o->object_mm, err);
    } else if (strcmp(name, "mount") == 0) {
        if (mf_opt_number(name, value, 0, 90, &o->mount_deg, err) != MF_OK)
            return mf_fail(err, MF_EINVAL, "option 'mount' takes the base axis's angle below "
                           "the horizontal, 0 to 90 deg, not '%s'", value ? value : "");
    } else if (strcmp(name, "uncertainty") == 0) {
        if (mf_opt_word(name, value, "none|linear|mc", &w, err) != MF_OK)
            return MF_EINVAL;
        o->uncertainty = w == 0 ? MF_UNC_NONE : w == 1 ? MF_UNC_LINEAR : MF_UNC_MC;
    } else if (strcmp(name, "draws") == 0 || strcmp(name, "seed") == 0) {
        double lim = name[0] == 'd' ? 1e7 : 4294967295.0;
        if (mf_opt_number(name, value, name[0] == 'd' ? 2 : 0, lim, &x[0], err) != MF_OK ||
            x[0] != floor(x[0]))
            return mf_fail(err, MF_EINVAL, "option '%s' takes a whole number from %d to %.0f, "
                           "not '%s'", name, name[0] == 'd' ? 2 : 0, lim, v);
        if (name[0] == 'd')
            o->draws = (size_t)x[0];
        else
            o->seed = (unsigned long)x[0];
    } else if (strcmp(name, "state") == 0) {
        if (mf_opt_word(name, value, "passive|active", &w, err) != MF_OK)
            return MF_EINVAL;
        o->active_state = w;
    } else if (strcmp(name, "release") == 0) {
        if (mf_opt_number(name, value, 0, HUGE_VAL, &o->release_s, err) != MF_OK)
            return MF_EINVAL;
    } else if (strcmp(name, "compare") == 0) {
        char *c = strdup(v);
        if (!c)
            return mf_fail(err, MF_ENOMEM, "out of memory");
        free(o->compare);
        o->compare = c;
    }
    return MF_OK;
}

/* Heated to Tg at a current that gets there, then cooled. */
const mf_heating_options mf_predict_sweep_drive = {MF_DRIVE_CURRENT, 0.2, 1e6, 5000, 0.25, 1};

void mf_predict_geometry(const mf_actuator *a, const mf_predict_options *o, mf_hinge_geom *g)
{
    if (o->bare)
        *g = (mf_hinge_geom){o->sample_mm[0], o->sample_mm[1], o->sample_mm[2], 0};
    else if (o->sweep)
        *g = (mf_hinge_geom){10, 10, 2, 0};
    else
        mf_hinge_of_actuator(a, g);
}

void mf_predict_lock_actuator(const mf_actuator *a0, const mf_predict_options *o,
                              mf_actuator *a)
{
    *a = *a0;
    if (isfinite(o->tolerance_deg))
        a->lock_tolerance_deg = o->tolerance_deg;
    if (isfinite(o->object_mm))
        a->object_mm = o->object_mm;
    if (isfinite(o->mount_deg))
        a->mount_deg = o->mount_deg;
}

/* The per-hinge drives and each driven hinge's steady temperature:
 * {drive, value: [per hinge, 0 not driven], hinge_temperature_C: [per
 * hinge, null not driven]} (a new reference). */
static json_t *drives_json(const mf_predict_options *o, const mf_bending_options *hb)
{
    json_t *v = json_array(), *T = json_array();
    for (size_t h = 0; h < o->ndrive; h++) {
        json_array_append_new(v, json_real(o->drive_each[h]));
        json_array_append_new(T, mf_json_num(hb->hinge_T_each[h]));
    }
    return json_pack("{s:s, s:o, s:o}", "drive",
                     o->ho.drive == MF_DRIVE_VOLTAGE ? "voltage" : "current", "value", v,
                     "hinge_temperature_C", T);
}

/* Cooling from Tg against the bare sample's thickness (the paper's
 * Figure 11). */
static json_t *sweep_json(const mf_materials *m, const mf_actuator *a,
                          const mf_predict_options *o, mf_error *err)
{
    mf_hinge_geom g;
    mf_predict_geometry(a, o, &g);
    json_t *rows = json_array();
    for (double t = o->sweep_mm[0]; rows && t <= o->sweep_mm[1] + 1e-9; t += o->sweep_mm[2]) {
        g.t_mm = t;
        mf_heating_result *r = NULL;
        if (mf_heating_run(m, a, &g, &mf_predict_sweep_drive, &r, err) != MF_OK) {
            json_decref(rows);
            return NULL;
        }
        json_array_append_new(rows, json_pack("{s:f, s:o}", "thickness_mm", t,
                                              "cooling_time_s",
                                              mf_json_num(r->cooling_time_s)));
        mf_heating_result_free(r);
    }
    return rows ? json_pack("{s:s, s:o}", "sweep", "thickness", "rows", rows) : NULL;
}

static json_t *heating_json(const mf_materials *m, const mf_actuator *a,
                            const mf_predict_options *o, mf_error *err)
{
    if (o->sweep)
        return sweep_json(m, a, o, err);
    mf_hinge_geom g;
    mf_predict_geometry(a, o, &g);
    mf_heating_result *r = NULL;
    if (mf_heating_run(m, a, &g, &o->ho, &r, err) != MF_OK)
        return NULL;
    json_t *doc = mf_report_heating_json(r, m, &g, &o->ho);
    mf_heating_result_free(r);
    return doc;
}

/* Bending per pressure and hinge set, and the comparison with a recording.
 * Inputs:  m, a the materials and the actuator; o the options (their
 *          per-hinge drives, mf_predict_hinge_drives); ro the recording's
 *          reading options
 * Returns: the bending document (a new reference), or NULL with err set. */
static json_t *bending_json(const mf_materials *m, const mf_actuator *a,
                            const mf_predict_options *o, const mf_read_opts *ro,
                            mf_error *err)
{
    mf_bending_options hb;
    if (mf_predict_hinge_drives(m, a, o, &hb, err) != MF_OK)
        return NULL;
    json_t *rows = json_array();
    for (size_t i = 0; rows && i < o->na; i++)
        for (size_t q = 0; q < o->np; q++) {
            mf_bending_row row;
            if (mf_bending_predict(m, a, &hb, o->pressure[q] * o->unit_Pa, o->active[i],
                                   &row, err) != MF_OK) {
                json_decref(rows);
                return NULL;
            }
            json_array_append_new(rows, mf_report_bending_row_json(&row, o->active[i]));
        }
    json_t *doc = rows ? mf_report_bending_json(mf_hinge_temperature(m, a, &o->bo),
                                                o->bo.nonlinear, rows)
                       : NULL;
    if (doc && o->ndrive)
        json_object_set_new(doc, "drives", drives_json(o, &hb));
    if (doc && o->compare) {
        mf_dataset *ds = NULL;
        mf_bending_comparison *c = NULL;
        int rc = mf_dataset_open(o->compare, ro, 0, &ds, err);
        /* the recording's own drive ('drive = 9 V') unless one is given:
         * the comparison used 12 V whatever the recording said */
        mf_bending_options bo = hb, rec = o->bo;
        char said[256] = "";
        if (rc == MF_OK) {
            mf_bending_drive_of(ds, &rec);
            int differs = rec.drive_V != bo.drive_V || rec.drive_A != bo.drive_A;
            if (!(o->given & OPT_DRIVE))
                bo = rec;
            if (differs && (o->given & OPT_DRIVE))
                snprintf(said, sizeof said, "the comparison's hinges at the drive given (%g %s), "
                         "not the recording's own ('drive' metadata: %g %s)",
                         bo.drive_A > 0 ? bo.drive_A : bo.drive_V, bo.drive_A > 0 ? "A" : "V",
                         rec.drive_A > 0 ? rec.drive_A : rec.drive_V,
                         rec.drive_A > 0 ? "A" : "V");
            else if (differs)
                snprintf(said, sizeof said, "the comparison's hinges at the recording's own "
                         "drive, %g %s ('drive' metadata; --voltage or --current overrides it)",
                         bo.drive_A > 0 ? bo.drive_A : bo.drive_V, bo.drive_A > 0 ? "A" : "V");
        }
        if (rc == MF_OK && (rc = mf_bending_compare(m, a, &bo, ds, &c, err)) == MF_OK) {
            json_t *cj = mf_report_comparison_json(c, o->compare);
            if (cj && said[0])
                json_object_set_new(cj, "drive_note", json_string(said));
            json_object_set_new(doc, "comparison", cj);
        }
        mf_bending_comparison_free(c);
        mf_dataset_free(ds);
        if (rc != MF_OK) {
            json_decref(doc);
            return NULL;
        }
    }
    return doc;
}

/* A payload limit reached at a place along the finger: its load (null and
 * why where it is not evaluated), the hinge (0: a stretch), at_mm. */
static json_t *located(const char *criterion, double load_g, int hinge, double at_mm,
                       const char *what, const char *why_not)
{
    return json_pack("{s:s, s:o, s:i, s:o, s:s}", "criterion", criterion, "load_g",
                     mf_json_num(load_g), "hinge", hinge, "at_mm", mf_json_num(at_mm), "text",
                     isfinite(load_g) ? what : why_not);
}

/* The failures predicted below the load the paper's finger held without
 * failure (MF_PAPER_PAYLOAD_G), each with the assumptions it rests on:
 * the load's arm (the mount; the same failure with the finger pointing
 * down, as a gripper holds a hanging load, computed), the hinge's section
 * where the geometry file did not state it, and the strength behind the
 * criterion.  {held_g, below: [{criterion, load_g, hinge, assumptions,
 * load_g_pointing_down}]}: a new reference. */
static json_t *paper_payload(const mf_materials *m, const mf_actuator *a,
                             const mf_predict_options *o, const mf_bending_options *bo,
                             const mf_lock_result *r, double p)
{
    int st = o->active_state;
    const char *name[3] = {"hinge_strength", "silicone_body", "cpla_silicone_bond"};
    const double load[3] = {r->strength_g[st], r->silicone_g[st], r->bond_g[st]};
    const int hinge[3] = {r->strength_hinge[st], r->silicone_hinge[st], r->bond_hinge[st]};
    json_t *below = json_array();
    mf_lock_result down;
    int have_down = -1; /* not computed yet */
    for (int c = 0; c < 3; c++) {
        if (!(isfinite(load[c]) && load[c] < MF_PAPER_PAYLOAD_G))
            continue;
        if (have_down < 0) {
            mf_actuator ad = *a;
            ad.mount_deg = 90;
            have_down = a->mount_deg != 90 &&
                        mf_lock_predict(m, &ad, bo, p, o->active[0], &down, NULL) == MF_OK;
        }
        double ld = !have_down ? NAN
                    : c == 0   ? down.strength_g[st]
                    : c == 1   ? down.silicone_g[st]
                               : down.bond_g[st];
        char why[900];
        int n = snprintf(why, sizeof why, "the load's arm: the finger's base %g deg below the "
                         "horizontal (mount_deg; 0, the default, puts the load across the "
                         "finger, the longest arms)", a->mount_deg);
        if (c == 0 && !strstr(a->stated, " hinge_width_mm ") &&
            !strstr(a->stated, " hinge_thickness_mm "))
            n += snprintf(why + n, sizeof why - (size_t)n, "; the hinge's neck, %g x %g mm, "
                          "an assumption (the paper gives no neck dimensions)",
                          a->hinge_width_mm, a->hinge_thickness_mm);
        if (c == 0 && n < (int)sizeof why)
            n += snprintf(why + n, sizeof why - (size_t)n, "; the CPLA's strength at %g degC "
                          "from the tensile fits' maximum stress", a->ambient_C);
        if (c == 1 && n < (int)sizeof why)
            n += snprintf(why + n, sizeof why - (size_t)n, "; the silicone's strain at break "
                          "from the parameter file's silicone (the paper's body is Dragon "
                          "Skin 30)");
        if (c == 2 && n < (int)sizeof why)
            snprintf(why + n, sizeof why - (size_t)n, "; bond_strength as given");
        json_array_append_new(below, json_pack("{s:s, s:o, s:i, s:s, s:o}", "criterion",
                                               name[c], "load_g", mf_json_num(load[c]),
                                               "hinge", hinge[c], "assumptions", why,
                                               "load_g_pointing_down", mf_json_num(ld)));
    }
    return json_pack("{s:o, s:o}", "held_g", mf_json_num(MF_PAPER_PAYLOAD_G), "below", below);
}

/* Inputs:  m, a0 the materials and the actuator; o the options
 * Returns: the lock document (a new reference), or NULL with err set. */
static json_t *lock_json(const mf_materials *m, const mf_actuator *a0,
                         const mf_predict_options *o, mf_error *err)
{
    mf_actuator a;
    mf_predict_lock_actuator(a0, o, &a);
    double p = o->pressure[0] * o->unit_Pa;
    mf_lock_result r;
    mf_bending_options hb;
    if (mf_predict_hinge_drives(m, &a, o, &hb, err) != MF_OK ||
        mf_lock_predict(m, &a, &hb, p, o->active[0], &r, err) != MF_OK)
        return NULL;
    json_t *doc = mf_report_lock_json(&r, p, o->active[0], a.lock_tolerance_deg);
    /* the payload by every criterion in the state asked for, and the one
     * that governs (docs/ACTUATOR.md, "Lock and payload") */
    int st = o->active_state, gh;
    const char *gc;
    double gw = mf_lock_payload(&r, st, &gh, &gc);
    json_t *lim = json_array();
    json_array_append_new(
        lim, json_pack("{s:s, s:o, s:i, s:s}", "criterion", "hinge_rotation", "load_g",
                       mf_json_num(r.rotation_g[st]), "hinge", r.rotation_hinge[st], "text",
                       a.object_mm > 0 ? "a hinge turns by the tolerance (not governing: the "
                                         "object's drop is the opening criterion)"
                                       : "a hinge turns by the tolerance: the finger opens "
                                         "enough to drop the object (no object stated)"));
    json_array_append_new(
        lim, json_pack("{s:s, s:o, s:i, s:s}", "criterion", "hinge_strength", "load_g",
                       mf_json_num(r.strength_g[st]), "hinge", r.strength_hinge[st], "text",
                       !m->has_strength ? "not evaluated: the parameter file has no "
                                          "'strength' (matfit modulus writes it)"
                       : isfinite(r.strength_g[st])
                           ? "the CPLA's farthest fibre of a glassy hinge reaches "
                             "strength(T), with the stress it already carries"
                           : "not evaluated: every hinge is rubbery here (its strength is "
                             "reached at strains beyond the linear section)"));
    json_array_append_new(
        lim, located("silicone_body", r.silicone_g[st], r.silicone_hinge[st],
                     r.silicone_at_mm[st],
                     "the silicone's farthest fibre reaches its strain at break (the uniaxial "
                     "test's), with the strain it already carries",
                     "not evaluated: the parameter file has no 'silicone_strength' (a silicone "
                     "recording pulled to break gives it; or params --set)"));
    json_array_append_new(
        lim, located("cpla_silicone_bond", r.bond_g[st], r.bond_hinge[st], r.bond_at_mm[st],
                     "the shear stress at a face of the CPLA (Jourawski, the composite "
                     "section) reaches the bond's shear strength",
                     "not evaluated: the parameter file has no 'bond_strength' (a lap shear "
                     "test of the CPLA-silicone bond; params --set)"));
    json_array_append_new(
        lim, json_pack("{s:s, s:o, s:o, s:s}", "criterion", "object_drop", "load_g",
                       mf_json_num(r.drop_g[st]), "object_mm",
                       a.object_mm > 0 ? mf_json_num(a.object_mm) : json_null(), "text",
                       isfinite(r.drop_g[st])
                           ? "the tip moves by the object's radius: the finger opens enough to "
                             "drop it (every segment's compliance)"
                           : "not evaluated: no object stated (--object MM, its diameter)"));
    if (doc) {
        json_object_set_new(doc, "payload_state", json_string(st ? "active" : "passive"));
        json_object_set_new(doc, "object_mm",
                            a.object_mm > 0 ? mf_json_num(a.object_mm) : json_null());
        json_object_set_new(doc, "payload_limits", lim);
        json_object_set_new(doc, "payload_governing", json_string(gc));
        json_object_set_new(doc, "max_payload_g", mf_json_num(gw));
        json_object_set_new(doc, "limiting_hinge", json_integer(gh));
        json_object_set_new(doc, "paper_payload", paper_payload(m, &a, o, &hb, &r, p));
        if (o->ndrive)
            json_object_set_new(doc, "drives", drives_json(o, &hb));
    } else
        json_decref(lim);
    /* the time to lock: the heated hinges' cooling from the drive's
     * steady state (none heated, or a given temperature with no history
     * to cool along: null, and why) */
    double t = NAN, T90 = NAN;
    mf_error le = {0};
    const char *why = NULL;
    if (!(o->active[0] & ((1u << a.nhinges) - 1)))
        why = "no hinge is heated: none locks";
    else if (isfinite(o->bo.hinge_T_C))
        why = "--hinge-temperature gives no heating history to cool along";
    else if (mf_lock_time(m, &a, &o->bo, &t, &T90, &le) != MF_OK)
        why = le.msg;
    if (doc) {
        json_object_set_new(doc, "time_to_lock_s", mf_json_num(t));
        json_object_set_new(doc, "lock_temperature_C", mf_json_num(T90));
        json_object_set_new(doc, "locking",
                            json_pack("{s:s, s:s}", "criterion",
                                      "fixity 1 - E(T)/E(ambient) per hinge (the glass formed "
                                      "on cooling under load holds that share of its "
                                      "curvature); locked once E is back to 90 % of "
                                      "E(ambient)",
                                      "time_to_lock",
                                      why        ? why
                                      : o->ndrive ? "computed for the hottest hinge (the "
                                                    "largest drive): the last to lock"
                                                  : "computed"));
    }
    return doc;
}

/* The protocol in time: arrays per step and what it ends at.
 * Inputs:  m, a the materials and the actuator; o the options (one drive,
 *          or one per hinge: mf_transient_run_each)
 * Returns: the transient document (a new reference), or NULL with err set. */
static json_t *transient_json(const mf_materials *m, const mf_actuator *a,
                              const mf_predict_options *o, mf_error *err)
{
    mf_transient_options to = {o->ho, o->pressure[0] * o->unit_Pa, o->active[0], o->release_s};
    mf_transient_result *r = NULL;
    if ((o->ndrive ? mf_transient_run_each(m, a, &o->bo, &to, o->drive_each, o->ndrive, &r, err)
                   : mf_transient_run(m, a, &o->bo, &to, &r, err)) != MF_OK)
        return NULL;
    int nh = r->nhinges, nc = 5 + nh;
    json_t *cols[5 + MF_HINGES_MAX];
    const double *src[5 + MF_HINGES_MAX] = {r->t, r->I, r->T, r->E, r->p};
    for (int j = 0; j < nh; j++)
        src[5 + j] = r->joint[j];
    for (int c = 0; c < nc; c++) {
        cols[c] = json_array();
        for (size_t k = 0; cols[c] && k < r->n; k++)
            json_array_append_new(cols[c], mf_json_num(c == 4 ? src[c][k] / MF_PA_PER_PSI
                                                              : src[c][k]));
    }
    char an[MF_HINGES_MAX + 2];
    mf_hinge_set_name(o->active[0], an);
    json_t *locked = json_array();
    for (int j = 0; locked && j < nh; j++)
        json_array_append_new(locked, json_real(r->locked_deg[j]));
    json_t *doc = json_pack(
        "{s:{s:s, s:f, s:f, s:f, s:f, s:s, s:f}, s:o, s:o, s:o, s:o, s:o, s:o, s:o, s:o}",
        "protocol", "drive", o->ho.drive == MF_DRIVE_VOLTAGE ? "voltage" : "current",
        "drive_value", o->ho.value, "on_s", o->ho.t_on, "pressure_psi",
        to.pressure_Pa / MF_PA_PER_PSI, "release_s", o->release_s, "active", an, "dt_s",
        o->ho.dt, "time_s", cols[0], "current_A", cols[1], "hinge_C", cols[2], "E_hinge_Pa",
        cols[3], "pressure_psi", cols[4], "max_hinge_C", mf_json_num(r->max_T),
        "time_to_tg_s", mf_json_num(r->time_to_tg_s), "locked_joint_deg", locked);
    /* a column per joint: joint1_deg, joint2_deg, ... */
    for (int j = 0; j < nh; j++) {
        char key[32];
        snprintf(key, sizeof key, "joint%d_deg", j + 1);
        if (doc)
            json_object_set_new(doc, key, cols[5 + j]);
        else
            json_decref(cols[5 + j]);
    }
    if (doc)
        json_object_set_new(doc, "silicone_stretch", json_real(r->silicone_stretch));
    /* one drive per hinge: each driven hinge's own history (the series
     * above are the hottest hinge's) */
    if (doc && o->ndrive) {
        json_t *each = json_array();
        for (int j = 0; each && j < nh; j++) {
            if (!r->T_each[j])
                continue;
            json_t *T = json_array(), *I = json_array();
            for (size_t k = 0; T && I && k < r->n; k++) {
                json_array_append_new(T, mf_json_num(r->T_each[j][k]));
                json_array_append_new(I, mf_json_num(r->I_each[j][k]));
            }
            json_array_append_new(each, json_pack("{s:i, s:f, s:o, s:o}", "hinge", j + 1,
                                                  "drive_value", o->drive_each[j], "hinge_C",
                                                  T, "current_A", I));
        }
        json_object_set_new(doc, "hinges", each);
    }
    mf_transient_result_free(r);
    return doc;
}

/* A fitted function evaluated at T beyond its fitted range: said as
 * `matfit eval` says it. */
static void beyond(json_t *w, const mf_quantity *q, double T)
{
    if (!q->is_function || !isfinite(T) || (T >= q->fn.range[0] && T <= q->fn.range[1]))
        return;
    char msg[256];
    snprintf(msg, sizeof msg, "%s at %.4g degC lies outside the fitted range [%g, %g]", q->name,
             T, q->fn.range[0], q->fn.range[1]);
    json_array_append_new(w, json_pack("{s:s, s:s, s:s}", "severity", "warning", "quantity",
                                       q->name, "message", msg));
}

/* A hinge hotter than the CPLA's melting onset or the silicone's service
 * limit is a failure of the design, not a bending angle: said as a
 * "failure" (predict --strict exits 1 on it) with the temperature, the
 * limit and where the limit comes from. */
static void limits(json_t *w, const mf_materials *m, double T)
{
    static const char *const what[2] = {"the CPLA's melting onset", "the silicone's service "
                                                                    "limit"};
    double lim[2] = {m->melt_C, m->silicone_max_C};
    for (int k = 0; k < 2; k++) {
        if (!(isfinite(T) && isfinite(lim[k]) && T >= lim[k]))
            continue;
        char msg[320];
        snprintf(msg, sizeof msg, "the hinge reaches %.1f degC, above %s (%.0f degC%s): the "
                 "design fails there (the hinge would %s); lower the drive", T, what[k],
                 lim[k], k == 0 ? (m->melt_C == MF_CPLA_MELT_ONSET_C ? ", the paper's DSC"
                                                                      : ", cpla_melt_onset")
                                : (m->silicone_max_C == MF_SILICONE_MAX_C
                                       ? ", Smooth-On's data sheets"
                                       : ", silicone_max_temperature"),
                 k == 0 ? "melt" : "degrade its encapsulation");
        json_array_append_new(w, json_pack("{s:s, s:s, s:s}", "severity", "failure", "quantity",
                                           "temperature", "message", msg));
    }
}

/* The largest joint rotation of a document's angles (its rows' joint_deg,
 * the lock's active and locked angles, the transient's joint series). */
static double largest_joint(const json_t *doc)
{
    double big = 0;
    size_t i, k;
    json_t *row, *v;
    json_array_foreach(json_object_get(doc, "rows"), i, row)
        json_array_foreach(json_object_get(row, "joint_deg"), k, v)
            big = fmax(big, fabs(json_number_value(v)));
    static const char *const keys[] = {"active_joint_deg", "locked_joint_deg"};
    for (size_t j = 0; j < sizeof keys / sizeof keys[0]; j++)
        json_array_foreach(json_object_get(doc, keys[j]), k, v)
            big = fmax(big, fabs(json_number_value(v)));
    /* a history's joints, joint1_deg ... (as many as the actuator's) */
    for (int h = 1; h <= MF_HINGES_MAX; h++) {
        char key[16];
        snprintf(key, sizeof key, "joint%d_deg", h);
        json_array_foreach(json_object_get(doc, key), k, v)
            big = fmax(big, fabs(json_number_value(v)));
    }
    return big;
}

/* A joint past the bending model's validity (MF_JOINT_MAX_DEG) is no
 * prediction: a failure with the angle and the pressure's regime named
 * (1e6 psi gave 768,442 deg per joint as if it were one). */
static void joints_valid(json_t *w, const json_t *doc, const mf_predict_options *o)
{
    if (o->what == MF_PREDICT_HEATING)
        return;
    double big = largest_joint(doc);
    if (!(big > MF_JOINT_MAX_DEG))
        return;
    char msg[320];
    snprintf(msg, sizeof msg, "a joint turns by %.4g deg, beyond the %g deg the bending model "
             "describes (small rotations of beam-like joints): these angles are no "
             "prediction; the pressure is past the model's range (or the silicone's)", big,
             MF_JOINT_MAX_DEG);
    json_array_append_new(w, json_pack("{s:s, s:s, s:s}", "severity", "failure", "quantity",
                                       "joint_deg", "message", msg));
}

/* The silicone's largest stretch (the bent state's farthest fibre, every
 * row) against the silicone's own limits: past its stretch at break the
 * body bursts; past the Drucker-stable range of its Ogden terms the
 * fitted model has no physical stress there (docs/ACTUATOR.md, "Validity").
 * Either is a failure of the prediction, said with the stretch, the limit
 * and where. */
static void silicone_valid(json_t *w, const json_t *doc, const mf_materials *m,
                           const mf_predict_options *o)
{
    if (o->what == MF_PREDICT_HEATING)
        return;
    double big = json_number_value(json_object_get(doc, "silicone_stretch"));
    int where = -1;
    size_t i;
    json_t *row;
    json_array_foreach(json_object_get(doc, "rows"), i, row)
    {
        double l = json_number_value(json_object_get(row, "silicone_stretch"));
        if (l > big) {
            big = l;
            where = (int)json_integer_value(json_object_get(row, "silicone_hinge"));
        }
    }
    if (!(big > 1))
        return;
    char at[64] = "";
    if (where > 0)
        snprintf(at, sizeof at, " at hinge %d", where);
    else if (where == 0)
        snprintf(at, sizeof at, " between hinges");
    double eb = mf_silicone_break_strain(m, NULL);
    double lo = NAN, hi = NAN;
    if (m->ogden_N > 0)
        mf_ogden_stable_range(m->ogden_N, m->ogden_mu, m->ogden_alpha, &lo, &hi);
    char msg[400];
    if (isfinite(eb) && big >= 1 + eb)
        snprintf(msg, sizeof msg, "the silicone stretches to %.3g%s, past its stretch at break "
                 "(%.3g): the body bursts at this pressure; no prediction", big, at, 1 + eb);
    else if (isfinite(hi) && big > hi)
        snprintf(msg, sizeof msg, "the silicone stretches to %.3g%s, past the Drucker-stable "
                 "range of its Ogden terms (up to %.3g): the fitted model has no physical "
                 "stress there; no prediction", big, at, hi);
    else
        return;
    json_array_append_new(w, json_pack("{s:s, s:s, s:s}", "severity", "failure", "quantity",
                                       "silicone", "message", msg));
}

/* The temperatures the model evaluated E and the resistivity at (the
 * hinge's range over the history; the heated and the cold hinges), each
 * against its fitted range, and the choice between two inputs.
 * Outputs: doc's "warnings" array appended to
 * Returns: nothing. */
static void warnings(json_t *doc, const mf_materials *m, const mf_actuator *a,
                     const mf_predict_options *o)
{
    json_t *w = json_array();
    if (!w)
        return;
    if (o->what == MF_PREDICT_HEATING || o->what == MF_PREDICT_TRANSIENT) {
        double lo = HUGE_VAL, hi = -HUGE_VAL;
        size_t i;
        json_t *v;
        int tr = o->what == MF_PREDICT_TRANSIENT;
        json_array_foreach(json_object_get(doc, tr ? "hinge_C" : "temperature_C"), i, v)
        {
            lo = fmin(lo, json_number_value(v));
            hi = fmax(hi, json_number_value(v));
        }
        if (!o->sweep) {
            beyond(w, &m->rho, lo);
            beyond(w, &m->rho, hi);
        }
        if (tr) {
            beyond(w, &m->E, lo);
            beyond(w, &m->E, hi);
        }
        limits(w, m, hi);
    } else {
        double Th = mf_hinge_temperature(m, a, &o->bo);
        if (!(o->given & BIT(12))) /* the heating model's: R(T) up to it */
            beyond(w, &m->rho, Th);
        beyond(w, &m->E, Th);
        beyond(w, &m->E, a->ambient_C);
        limits(w, m, Th);
    }
    /* the silicone's limits first: a burst body is the cause of the
     * runaway joints, and --strict says the first failure */
    silicone_valid(w, doc, m, o);
    joints_valid(w, doc, o);
    const char *dn = json_string_value(json_object_get(json_object_get(doc, "comparison"),
                                                       "drive_note"));
    if (dn)
        json_array_append_new(w, json_pack("{s:s, s:s, s:s}", "severity", "note", "quantity",
                                           "drive", "message", dn));
    if (m->chosen[0])
        json_array_append_new(w, json_pack("{s:s, s:s, s:s}", "severity", "note", "quantity",
                                           "shear_modulus", "message", m->chosen));
    /* the silicone's strain at break: which quantity gave it (the model's
     * own choice, mf_silicone_break_strain) */
    enum mf_break_source how;
    mf_silicone_break_strain(m, &how);
    if (o->what == MF_PREDICT_LOCK && how != MF_BREAK_NONE) {
        char msg[256];
        double s = m->sil_strength * 1e-6;
        if (how == MF_BREAK_STRETCH)
            snprintf(msg, sizeof msg, "the silicone's strain at break from "
                     "silicone_break_stretch (%.4g)%s", m->sil_break_stretch,
                     m->sil_strength > 0 ? "; silicone_strength is not used" : "");
        else if (how == MF_BREAK_OGDEN)
            snprintf(msg, sizeof msg, "the silicone's strain at break where its Ogden curve "
                     "reaches silicone_strength (%.4g MPa)", s);
        else if (how == MF_BREAK_LINEAR)
            snprintf(msg, sizeof msg, "the silicone's strain at break as silicone_strength "
                     "(%.4g MPa) over 3 times its shear modulus (no Ogden terms: linear)", s);
        else
            snprintf(msg, sizeof msg, "the silicone's Ogden curve stays under "
                     "silicone_strength (%.4g MPa) to a stretch of %g: its criterion is not "
                     "evaluated", s, MF_BREAK_MAX_STRETCH);
        json_array_append_new(w, json_pack("{s:s, s:s, s:s}", "severity", "note", "quantity",
                                           how == MF_BREAK_STRETCH ? "silicone_break_stretch"
                                                                   : "silicone_strength",
                                           "message", msg));
    }
    size_t k;
    json_t *b;
    json_array_foreach(json_object_get(json_object_get(doc, "paper_payload"), "below"), k, b)
    {
        char msg[1400];
        double down = json_number_value(json_object_get(b, "load_g_pointing_down"));
        int n = snprintf(msg, sizeof msg, "%s at %.0f g is below the %.0f g the paper's finger "
                         "held without failure: it rests on %s",
                         json_string_value(json_object_get(b, "criterion")),
                         json_number_value(json_object_get(b, "load_g")), MF_PAPER_PAYLOAD_G,
                         json_string_value(json_object_get(b, "assumptions")));
        if (json_is_number(json_object_get(b, "load_g_pointing_down")) && n < (int)sizeof msg)
            snprintf(msg + n, sizeof msg - (size_t)n, "; with the finger pointing down "
                     "(--mount 90) it is %.0f g", down);
        json_array_append_new(w, json_pack("{s:s, s:s, s:s}", "severity", "note", "quantity",
                                           json_string_value(json_object_get(b, "criterion")),
                                           "message", msg));
    }
    json_object_set_new(doc, "warnings", w);
}

/* What the prediction was asked and ran on, for a reader of the document
 * alone (reports/predict_report.c renders from it): the ambient, Tg, the
 * hinge's (or the bare sample's) size, the drive and its times, the
 * pressures as given and their unit.  NULL when out of memory. */
static json_t *setting_json(const mf_materials *m, const mf_actuator *a,
                            const mf_predict_options *o)
{
    mf_hinge_geom g;
    mf_hinge_of_actuator(a, &g);
    if (o->bare)
        g = (mf_hinge_geom){o->sample_mm[0], o->sample_mm[1], o->sample_mm[2], 0};
    json_t *given = json_array();
    for (size_t k = 0; given && k < o->np; k++)
        json_array_append_new(given, json_real(o->pressure[k]));
    return given ? json_pack("{s:o, s:o, s:[f, f, f], s:b, s:b, s:s, s:f, s:f, s:f, s:[f, f], "
                             "s:s, s:o, s:b}",
                             "ambient_C", mf_json_num(a->ambient_C), "tg_C", mf_json_num(m->tg_C),
                             "hinge_mm", g.L_mm, g.W_mm, g.t_mm, "encapsulated", g.encapsulated,
                             "bare", o->bare, "drive",
                             o->ho.drive == MF_DRIVE_VOLTAGE ? "voltage" : "current",
                             "drive_value", o->ho.value, "on_s", o->ho.t_on, "duration_s",
                             o->ho.t_end, "sample_mm", o->bare ? o->sample_mm[0] : 10.0,
                             o->bare ? o->sample_mm[1] : 10.0, "pressure_unit",
                             o->unit_Pa == 1000 ? "kPa" : "psi", "pressure_given", given,
                             "nonlinear", o->bo.nonlinear)
                 : NULL;
}

/* The default hinge sets for an actuator of other than the paper's three
 * hinges (none given): bending each hinge alone and all of them, lock and
 * transient all of them; into *oo (a copy of o pointing at sets[]), and
 * o itself otherwise. */
static const mf_predict_options *hinge_defaults(const mf_predict_options *o,
                                                const mf_actuator *a, mf_predict_options *oo,
                                                unsigned sets[MF_HINGES_MAX + 1])
{
    if ((o->given & BIT(10)) || o->ndrive || a->nhinges == MF_HINGES)
        return o;
    size_t k = 0;
    if (o->what == MF_PREDICT_BENDING && a->nhinges > 1)
        for (int h = 0; h < a->nhinges; h++)
            sets[k++] = 1u << h;
    sets[k++] = (1u << a->nhinges) - 1; /* all of them (one hinge: itself) */
    *oo = *o;
    oo->active = sets;
    oo->na = k;
    return oo;
}

int mf_predict_json(const mf_materials *m, const mf_actuator *a, const mf_predict_options *o,
                    const mf_read_opts *ro, json_t **doc, mf_error *err)
{
    mf_error e = {0};
    json_t *d = NULL;
    *doc = NULL;
    mf_predict_options oo;
    unsigned sets[MF_HINGES_MAX + 1];
    o = hinge_defaults(o, a, &oo, sets);
    int rc = mf_predict_check(o, err);
    if (rc != MF_OK)
        return rc;
    /* a hinge set names hinges of this actuator */
    for (size_t i = 0; i < o->na; i++)
        if (o->active[i] >> a->nhinges) {
            char an[MF_HINGES_MAX + 2];
            mf_hinge_set_name(o->active[i], an);
            return mf_fail(err, MF_EINVAL, "option 'active': hinge set %s names a hinge this "
                           "actuator does not have (its geometry has %d: 1-%d)", an,
                           a->nhinges, a->nhinges);
        }
    /* an object larger than the finger is not one it can hold */
    if (o->what == MF_PREDICT_LOCK && isfinite(o->object_mm) && o->object_mm > a->length_mm)
        return mf_fail(err, MF_EINVAL, "predict lock: an object of %g mm is larger than the "
                       "finger that is to hold it (%g mm long); expected at most its length",
                       o->object_mm, a->length_mm);
    MF_GUARD_BEGIN;
    d = o->what == MF_PREDICT_HEATING   ? heating_json(m, a, o, &e)
        : o->what == MF_PREDICT_BENDING ? bending_json(m, a, o, ro, &e)
        : o->what == MF_PREDICT_LOCK    ? lock_json(m, a, o, &e)
                                        : transient_json(m, a, o, &e);
    MF_GUARD_END;
    if (!d)
        return mf_fail(err, e.code ? e.code : MF_ENOMEM, "%s",
                       e.msg[0] ? e.msg : "predict: out of memory");
    json_t *set = setting_json(m, a, o);
    if (!set || json_object_set_new(d, "setting", set) != 0) {
        json_decref(d);
        return mf_fail(err, MF_ENOMEM, "predict: out of memory");
    }
    warnings(d, m, a, o);
    /* --strict: a failure of the design is no prediction */
    size_t i;
    json_t *wv;
    json_array_foreach(json_object_get(d, "warnings"), i, wv)
        if (o->strict && strcmp(json_string_value(json_object_get(wv, "severity")), "failure") == 0) {
            rc = mf_fail(err, MF_EINPUT, "predict %s --strict: %s", model_name[o->what],
                         json_string_value(json_object_get(wv, "message")));
            json_decref(d);
            return rc;
        }
    *doc = d;
    return MF_OK;
}

int mf_predict_hinge_drives(const mf_materials *m, const mf_actuator *a,
                            const mf_predict_options *o, mf_bending_options *bo,
                            mf_error *err)
{
    *bo = o->bo;
    if (!o->ndrive)
        return MF_OK;
    if (o->ndrive != (size_t)a->nhinges)
        return mf_fail(err, MF_EINVAL, "predict %s: %zu drives, one per hinge, for an actuator "
                       "of %d hinges", model_name[o->what], o->ndrive, a->nhinges);
    int volt = o->ho.drive == MF_DRIVE_VOLTAGE;
    for (size_t h = 0; h < o->ndrive; h++) {
        bo->hinge_T_each[h] = NAN;
        if (!(o->drive_each[h] > 0))
            continue;
        mf_bending_options one = o->bo;
        one.drive_V = volt ? o->drive_each[h] : 0;
        one.drive_A = volt ? 0 : o->drive_each[h];
        double T = mf_hinge_temperature(m, a, &one);
        if (!isfinite(T)) {
            *bo = o->bo;
            return mf_fail(err, MF_EDOMAIN, "predict %s: hinge %zu at %g %s has no steady "
                           "state (a thermal runaway: its resistance rising faster than its "
                           "losses)", model_name[o->what], h + 1, o->drive_each[h],
                           volt ? "V" : "A");
        }
        bo->hinge_T_each[h] = T;
    }
    bo->use_each = 1;
    return MF_OK;
}

int mf_predict_check(const mf_predict_options *o, mf_error *err)
{
    if (!o->np || !o->na)
        return mf_fail(err, MF_EINVAL, "predict: no pressure or no hinge set given");
    if ((o->given & OPT_DRIVE) == OPT_DRIVE)
        return mf_fail(err, MF_EINVAL, "predict %s: --voltage and --current are two drives; "
                       "expected one of them", model_name[o->what]);
    for (size_t k = 0; k < o->np; k++)
        if (!(o->pressure[k] >= 0) || !isfinite(o->pressure[k]))
            return mf_fail(err, MF_EINVAL, "predict %s: pressure %g; expected a gauge "
                           "pressure of zero or more", model_name[o->what], o->pressure[k]);
    if (o->what == MF_PREDICT_HEATING && o->sweep && (o->given & (OPT_DRIVE | OPT_TIME)))
        return mf_fail(err, MF_EINVAL, "predict heating --sweep heats each sample to Tg at "
                       "0.2 A and lets it cool: --voltage, --current, --on, --duration, --dt "
                       "and --stop-at-tg do not apply to it");
    if (o->what != MF_PREDICT_HEATING && (o->given & BIT(12)) && (o->given & OPT_DRIVE))
        return mf_fail(err, MF_EINVAL, "predict %s: --hinge-temperature replaces the heating "
                       "model: --voltage and --current do not apply with it",
                       model_name[o->what]);
    if (o->ndrive && o->what == MF_PREDICT_HEATING)
        return mf_fail(err, MF_EINVAL, "predict heating heats one hinge: one drive (a drive "
                       "per hinge applies to bending, lock and transient)");
    if (o->ndrive && (o->given & BIT(10)))
        return mf_fail(err, MF_EINVAL, "predict %s: a drive per hinge names the heated hinges "
                       "(those not 0): --active does not apply with it", model_name[o->what]);
    if ((o->what == MF_PREDICT_LOCK || o->what == MF_PREDICT_TRANSIENT) &&
        (o->np > 1 || o->na > 1))
        return mf_fail(err, MF_EINVAL, "predict %s takes one pressure and one hinge set "
                       "(%zu and %zu given)", model_name[o->what], o->np, o->na);
    if (o->what == MF_PREDICT_TRANSIENT && !(o->ho.dt > 0 && o->ho.t_end > o->ho.dt))
        return mf_fail(err, MF_EINVAL, "predict transient: --duration must exceed --dt");
    if ((o->what == MF_PREDICT_TRANSIENT || (o->what == MF_PREDICT_HEATING && !o->sweep)) &&
        o->ho.t_end / o->ho.dt > MF_PREDICT_MAX_STEPS)
        return mf_fail(err, MF_EINVAL, "predict %s: --duration %g s at --dt %g s is %.3g steps, "
                       "more than a history may hold (%d, MF_PREDICT_MAX_STEPS): a larger "
                       "--dt, or a shorter --duration", model_name[o->what], o->ho.t_end,
                       o->ho.dt, o->ho.t_end / o->ho.dt, MF_PREDICT_MAX_STEPS);
    return MF_OK;
}

int mf_predict_params_json(const mf_params *P, const char *geometry,
                           const mf_predict_options *o, const mf_read_opts *ro,
                           json_t **doc, char *assumed, size_t nassumed, mf_error *err)
{
    mf_actuator a;
    mf_materials m;
    *doc = NULL;
    mf_actuator_default(&a);
    int lrc = geometry ? mf_actuator_load(geometry, &a, err) : MF_OK;
    if (lrc != MF_OK)
        return lrc;
    /* a value no material can have (a negative specific heat, h of 1e308)
     * is refused naming it, before the model fails on it as a "runaway" */
    mf_warnings w = {0};
    if (mf_params_plausibility(P, MF_CLASS_UNKNOWN, NULL, 0, &w) == MF_IMPOSSIBLE) {
        const char *why = "a quantity no material can have";
        for (size_t i = 0; i < w.n; i++)
            if (strstr(w.w[i].message, "impossible")) {
                why = w.w[i].message;
                break;
            }
        int rc = mf_fail(err, MF_EINPUT, "%s", why);
        mf_warnings_free(&w);
        return rc;
    }
    mf_warnings_free(&w);
    char applied[512] = "";
    mf_actuator_from_params(P, &a, applied, sizeof applied); /* a calibration the file carries */
    if ((lrc = mf_materials_from_params(P, &a, &m, err)) != MF_OK)
        return lrc;
    if (assumed && nassumed)
        snprintf(assumed, nassumed, "%s", m.assumed);
    mf_predict_options oo;
    unsigned sets[MF_HINGES_MAX + 1];
    o = hinge_defaults(o, &a, &oo, sets);
    int rc = mf_predict_json(&m, &a, o, ro, doc, err);
    /* said where it is made: the geometry the file's calibration set, and
     * what the model assumed for what the file lacks */
    if (rc == MF_OK && applied[0] &&
        json_object_set_new(json_object_get(*doc, "setting"), "geometry_calibrated",
                            json_string(applied)) != 0)
        rc = mf_fail(err, MF_ENOMEM, "predict: out of memory");
    if (rc == MF_OK && m.assumed[0] &&
        json_object_set_new(json_object_get(*doc, "setting"), "assumed",
                            json_string(m.assumed)) != 0)
        rc = mf_fail(err, MF_ENOMEM, "predict: out of memory");
    if (rc == MF_OK)
        rc = mf_predict_intervals(P, &m, &a, o, *doc, err);
    if (rc != MF_OK) {
        json_decref(*doc);
        *doc = NULL;
    }
    return rc;
}
