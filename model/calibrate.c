/* Calibration of the actuator's unknown constants on its own recordings
 * (include/matfit/calibrate.h, docs/ACTUATOR.md). */
#include "matfit/calibrate.h"

#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "matfit/constants.h"
#include "matfit/lsq.h"
#include "matfit/noise.h"

/* ---- the heating recording ------------------------------------------ */

struct heat {
    mf_actuator a;
    mf_materials m;
    const double *t, *V, *I, *T;
    size_t n, first;     /* samples from `first` on are fitted */
    double t0, t_len, t_end, dt, V0, sdT, sdI;
    int fit_k;
};

/* The model at the recording's times from t0 on: Ts (what an IR reading
 * of the encapsulation sees) and the current, linearly between the
 * model's output steps; residuals weighted by the channels' noise. */
static int heat_resid(const double *p, double *r, void *data)
{
    struct heat *h = data;
    h->a.hinge_width_mm = p[0];
    if (h->fit_k)
        h->m.k_cpla = p[1];
    mf_hinge_geom g;
    mf_hinge_of_actuator(&h->a, &g);
    mf_heating_options ho = {MF_DRIVE_VOLTAGE, h->V0, h->t_len, h->t_end, h->dt, 0};
    mf_heating_result *hr = NULL;
    if (mf_heating_run(&h->m, &h->a, &g, &ho, &hr, NULL) != MF_OK)
        return -1;
    size_t k = 0, q = 0;
    for (size_t i = h->first; i < h->n; i++, q++) {
        double tt = h->t[i] - h->t0;
        while (k + 2 < hr->n && hr->t[k + 1] < tt)
            k++;
        double f = hr->t[k + 1] > hr->t[k] ? (tt - hr->t[k]) / (hr->t[k + 1] - hr->t[k]) : 0;
        f = f < 0 ? 0 : f > 1 ? 1 : f;
        double Ts = hr->Ts[k] + f * (hr->Ts[k + 1] - hr->Ts[k]);
        double I = hr->I[k] + f * (hr->I[k + 1] - hr->I[k]);
        if (tt > h->t_len + 1e-9 && hr->t[k] < h->t_len)
            I = 0; /* the drive is off by then */
        r[2 * q] = (h->T[i] - Ts) / h->sdT;
        r[2 * q + 1] = (h->I[i] - I) / h->sdI;
    }
    mf_heating_result_free(hr);
    return 0;
}

/* The step: its voltage (the mean while on), when it starts and how long
 * it lasts (the samples above half of it). */
static int step_of(struct heat *h, const char *path, mf_error *err)
{
    double vmax = 0;
    for (size_t i = 0; i < h->n; i++)
        vmax = fmax(vmax, h->V[i]);
    if (!(vmax > 0))
        return mf_fail(err, MF_EINPUT, "%s: the voltage never rises above zero: "
                                       "expected a voltage step", path);
    size_t on0 = h->n, on1 = 0, non = 0;
    double sum = 0;
    for (size_t i = 0; i < h->n; i++)
        if (h->V[i] > 0.5 * vmax) {
            on0 = i < on0 ? i : on0;
            on1 = i;
            sum += h->V[i];
            non++;
        }
    h->V0 = sum / (double)non;
    h->t0 = h->t[on0];
    h->t_len = (on1 + 1 < h->n ? h->t[on1 + 1] : h->t[on1]) - h->t0;
    h->t_end = h->t[h->n - 1] - h->t0;
    h->first = on0;
    h->dt = (h->t[h->n - 1] - h->t[0]) / (double)(h->n - 1);
    if (h->n - on0 < 10 || !(h->t_len > 0))
        return mf_fail(err, MF_EINPUT, "%s: fewer than 10 samples from the step on", path);
    return MF_OK;
}

/* A converged fit with no parameter at a bound, or MF_ENOCONV saying
 * which. */
static int fit_ok(int rc, const mf_lsq_result *res, const mf_lsq_param *par, size_t np,
                  const char *what, const char *path, mf_error *err)
{
    if (!mf_lsq_ran(rc) || res->status != MF_OK)
        return mf_fail(err, MF_ENOCONV, "%s: the %s calibration did not converge (%s)", path,
                       what, res->reason[0] ? res->reason : "no step reduced chi-square");
    for (size_t j = 0; j < np; j++)
        if (res->at_bound[j])
            return mf_fail(err, MF_ENOCONV,
                           "%s: the %s calibration ends with %s at its bound (%g %s): the "
                           "recording does not support a value",
                           path, what, par[j].name, res->value[j], par[j].unit);
    return MF_OK;
}

/* Inputs:  fit_k the heating parameter fitted; a, m the model; ds a
 *          test = actuator_heating recording
 * Outputs: a, m calibrated; c's rows
 * Returns: MF_OK; MF_EINPUT / MF_ENOCONV with err naming the recording,
 *          a and m unchanged. */
static int calibrate_heating(int fit_k, mf_actuator *a, mf_materials *m, mf_dataset *ds,
                             mf_calibration *c, mf_error *err)
{
    const char *path = mf_dataset_path(ds);
    if (strcmp(mf_dataset_kind(ds), "actuator_heating") != 0)
        return mf_fail(err, MF_EINPUT, "%s: test = %s; the heating calibration takes "
                                       "test = actuator_heating", path, mf_dataset_kind(ds));
    struct heat h = {.a = *a, .m = *m, .n = mf_dataset_rows(ds)};
    int rc = mf_heating_recording_of(ds, &h.t, &h.V, &h.I, &h.T, &h.a.ambient_C, err);
    if (rc != MF_OK)
        return rc;
    rc = step_of(&h, path, err);
    if (rc != MF_OK)
        return rc;
    double phi;
    mf_noise_ar1(h.T + h.first, h.n - h.first, &h.sdT, &phi);
    mf_noise_ar1(h.I + h.first, h.n - h.first, &h.sdI, &phi);
    if (!(h.sdT > 0) || !(h.sdI > 0))
        return mf_fail(err, MF_EINPUT, "%s: the noise of the temperature or the current "
                                       "cannot be estimated (a constant column?)", path);
    h.fit_k = fit_k;
    mf_lsq_param par[2] = {
        mf_lsq_par_bounded("hinge_width_mm", "mm", a->hinge_width_mm, 0.5,
                           a->sheet_width_mm),
        mf_lsq_par_bounded("cpla_k", "W/(m*K)", m->k_cpla, 0.02, 5.0)};
    size_t np = h.fit_k ? 2 : 1, nr = 2 * (h.n - h.first);
    mf_lsq_problem pb = {.n = nr, .np = np, .params = par, .f = heat_resid, .data = &h};
    mf_lsq_options o;
    mf_lsq_options_default(&o);
    o.max_iter = 200;
    mf_lsq_result *res = mf_lsq_result_alloc(nr, np);
    if (!res)
        return mf_fail(err, MF_ENOMEM, "out of memory");
    rc = fit_ok(mf_lsq_fit(&pb, &o, res, err), res, par, np, "heating", path, err);
    if (rc == MF_OK) {
        /* the channels' residuals at the solution, as the fit left them */
        double ssT = 0, ssI = 0;
        const double *r = res->resid;
        for (size_t q = 0; q < nr / 2; q++) {
            ssT += r[2 * q] * r[2 * q];
            ssI += r[2 * q + 1] * r[2 * q + 1];
        }
        c->heat_rms_C = sqrt(ssT / (double)(nr / 2)) * h.sdT;
        c->heat_rms_A = sqrt(ssI / (double)(nr / 2)) * h.sdI;
        c->heat_noise_C = h.sdT;
        c->heat_noise_A = h.sdI;
        c->heat_V = h.V0;
        /* a residual well above the recording's noise: the model lacks
         * physics the recording has, and what is calibrated is an
         * effective value for this model */
        if (c->heat_rms_C > 2 * h.sdT || c->heat_rms_A > 2 * h.sdI) {
            size_t l = strlen(c->warn);
            snprintf(c->warn + l, sizeof c->warn - l,
                     "%sthe heating fit leaves %.1fx the recording's temperature noise and "
                     "%.1fx its current noise: the model lacks physics this recording has, "
                     "so the calibrated values are effective ones for the bundled model",
                     l ? "; " : "", c->heat_rms_C / h.sdT, c->heat_rms_A / h.sdI);
        }
        mf_cal_param *w = &c->par[c->npar++];
        *w = (mf_cal_param){"hinge_width_mm", "actuator_hinge_width", "mm", res->value[0],
                            res->se[0], a->hinge_width_mm, path};
        a->hinge_width_mm = res->value[0];
        if (h.fit_k) {
            w = &c->par[c->npar++];
            *w = (mf_cal_param){"cpla_k", "conductivity", "W/(m*K)", res->value[1],
                                res->se[1], m->k_cpla, path};
            m->k_cpla = a->cpla_k = res->value[1];
        } else {
            snprintf(c->note, sizeof c->note, "the CPLA's conductivity held at %g W/(m*K) "
                                               "(the parameter file's)", m->k_cpla);
        }
        c->heating = 1;
    }
    mf_lsq_result_free(res);
    return rc;
}

/* ---- the bending recording ------------------------------------------ */

struct bend {
    mf_actuator a;
    const mf_materials *m;
    mf_bending_options bo;
    const mf_bending_comparison *rows;
    unsigned set;
};

static int bend_resid(const double *p, double *r, void *data)
{
    struct bend *b = data;
    b->a.body_continuity = p[0];
    size_t q = 0;
    for (size_t i = 0; i < b->rows->n; i++) {
        const mf_bending_compare_row *row = &b->rows->row[i];
        if (row->active != b->set)
            continue;
        mf_bending_row out;
        if (mf_bending_predict(b->m, &b->a, &b->bo, row->pressure_psi * MF_PA_PER_PSI,
                               row->active, &out, NULL) != MF_OK)
            return -1;
        for (int h = 0; h < MF_HINGES; h++)
            r[q++] = row->recorded_deg[h] - out.joint_deg[h];
    }
    return 0;
}

/* The RMS of the model with geometry a against the rows of set. */
static double set_rms(const mf_materials *m, const mf_actuator *a,
                      const mf_bending_options *bo, const mf_bending_comparison *c,
                      unsigned set, size_t *count)
{
    double ss = 0;
    size_t k = 0;
    for (size_t i = 0; i < c->n; i++) {
        if (c->row[i].active != set)
            continue;
        mf_bending_row out;
        if (mf_bending_predict(m, a, bo, c->row[i].pressure_psi * MF_PA_PER_PSI, set, &out,
                               NULL) != MF_OK)
            return NAN;
        for (int h = 0; h < MF_HINGES; h++) {
            double d = c->row[i].recorded_deg[h] - out.joint_deg[h];
            ss += d * d;
            k++;
        }
    }
    if (count)
        *count = k;
    return k ? sqrt(ss / (double)k) : NAN;
}

/* Inputs:  a0, m0 the uncalibrated model; a, m the model so far; ds a
 *          bending recording; cal_set the MF_CAL_* asked for
 * Outputs: a's calibrated geometry, c's rows
 * Returns: MF_OK; MF_EDOMAIN / MF_EINPUT / MF_ENOCONV with err naming the
 *          recording, a and c unchanged. */
static int calibrate_bending(const mf_actuator *a0, mf_actuator *a, const mf_materials *m,
                             const mf_materials *m0, mf_dataset *ds, unsigned cal_set,
                             mf_calibration *c, mf_error *err)
{
    const char *path = mf_dataset_path(ds);
    struct bend b = {.a = *a, .m = m, .bo = {0, NAN, 12, {NAN, NAN, NAN}, 0, 0, 0}};
    mf_bending_drive_of(ds, &b.bo);
    mf_bending_options bo0 = b.bo;
    b.bo.hinge_T_C = mf_hinge_temperature(m, a, &b.bo);
    b.bo.joints_only = bo0.joints_only = 1; /* residuals need no shape */
    bo0.hinge_T_C = mf_hinge_temperature(m0, a0, &bo0);
    if (!isfinite(b.bo.hinge_T_C) || !isfinite(bo0.hinge_T_C))
        return mf_fail(err, MF_EDOMAIN, "%s: the heating model has no steady hinge "
                                        "temperature under the recording's drive", path);
    mf_bending_comparison *rows = NULL;
    int rc = mf_bending_compare(m, a, &b.bo, ds, &rows, err);
    if (rc != MF_OK)
        return rc;
    b.rows = rows;
    /* the calibration's set: the one asked for, else the first */
    b.set = cal_set ? cal_set : rows->n ? rows->row[0].active : 0;
    size_t nr = 0;
    for (size_t i = 0; i < rows->n; i++) {
        if (rows->row[i].active != b.set)
            continue;
        for (int h = 0; h < MF_HINGES; h++)
            if (!isfinite(rows->row[i].recorded_deg[h])) {
                mf_bending_comparison_free(rows);
                return mf_fail(err, MF_EINPUT, "%s: the calibration needs every joint angle "
                                               "of its hinge set", path);
            }
        nr += MF_HINGES;
    }
    char name[MF_HINGES_MAX + 2];
    mf_hinge_set_name(b.set, name);
    if (nr < 2 * MF_HINGES) {
        mf_bending_comparison_free(rows);
        return mf_fail(err, MF_EINPUT, "%s: hinge set %s has fewer than 2 rows to calibrate "
                                       "on", path, name);
    }
    mf_lsq_param par = mf_lsq_par_bounded("body_continuity", "1", a->body_continuity, 1e-3, 1);
    mf_lsq_problem pb = {.n = nr, .np = 1, .params = &par, .f = bend_resid, .data = &b};
    mf_lsq_options o;
    mf_lsq_options_default(&o);
    mf_lsq_result *res = mf_lsq_result_alloc(nr, 1);
    if (!res) {
        mf_bending_comparison_free(rows);
        return mf_fail(err, MF_ENOMEM, "out of memory");
    }
    rc = fit_ok(mf_lsq_fit(&pb, &o, res, err), res, &par, 1, "bending", path, err);
    if (rc == MF_OK) {
        c->par[c->npar++] = (mf_cal_param){"body_continuity", "actuator_body_continuity", "1",
                                           res->value[0], res->se[0], a->body_continuity,
                                           path};
        a->body_continuity = res->value[0];
        c->bending = 1;
        c->cal_set = b.set;
        c->cal_rms_deg = set_rms(m, a, &b.bo, rows, b.set, NULL);
        c->cal_rms_default = set_rms(m0, a0, &bo0, rows, b.set, NULL);
        /* the other sets, predicted with the calibration and without */
        for (size_t i = 0; i < rows->n; i++) {
            unsigned s = rows->row[i].active;
            int seen = s == b.set;
            for (size_t k = 0; k < i; k++)
                seen |= rows->row[k].active == s;
            if (seen)
                continue;
            c->nsets_found++;
            if (c->nval >= MF_CAL_MAXSETS)
                continue;
            mf_cal_set *v = &c->val[c->nval++];
            v->set = s;
            v->rms_deg = set_rms(m, a, &b.bo, rows, s, &v->n);
            v->rms_deg_default = set_rms(m0, a0, &bo0, rows, s, NULL);
        }
    }
    mf_lsq_result_free(res);
    mf_bending_comparison_free(rows);
    return rc;
}

int mf_calibrate(const mf_materials *m0, int fit_conductivity, mf_actuator *a,
                 mf_dataset *heating, mf_dataset *bending, unsigned cal_set,
                 mf_calibration *out, mf_error *err)
{
    memset(out, 0, sizeof *out);
    if (!heating && !bending)
        return mf_fail(err, MF_EINVAL, "calibration: no recording to calibrate on");
    mf_actuator cal = *a;
    mf_materials m = *m0;
    int rc;
    if (heating &&
        (rc = calibrate_heating(fit_conductivity, &cal, &m, heating, out, err)) != MF_OK)
        return rc;
    if (bending && (rc = calibrate_bending(a, &cal, &m, m0, bending, cal_set, out, err)) !=
                       MF_OK)
        return rc;
    *a = cal;
    return MF_OK;
}

int mf_calibration_to_params(const mf_calibration *c, mf_dataset *heating, mf_dataset *bending,
                             mf_params *P, mf_error *err)
{
    static const char *const what[] = {"hinge_width_mm", "the neck's width between the "
                                                         "hinge's notches",
                                       "cpla_k", "the CPLA's thermal conductivity",
                                       "body_continuity", "the ribbed body's share that "
                                                          "carries strain"};
    for (size_t j = 0; j < c->npar; j++) {
        const mf_cal_param *q = &c->par[j];
        mf_dataset *ds = strcmp(q->key, "body_continuity") == 0 ? bending : heating;
        mf_prov *pv = mf_prov_alloc();
        if (!pv)
            return mf_fail(err, MF_ENOMEM, "out of memory");
        int rc = ds ? mf_prov_add_dataset(pv, ds, err) : MF_OK;
        char setting[64];
        if (rc == MF_OK && ds == bending) {
            char name[MF_HINGES_MAX + 2];
            mf_hinge_set_name(c->cal_set, name);
            snprintf(setting, sizeof setting, "%s", name);
            rc = mf_prov_add_setting(pv, "calibrated_on_hinge_set", setting) == 0
                     ? MF_OK
                     : mf_fail(err, MF_ENOMEM, "out of memory");
        }
        const char *desc = q->key;
        for (size_t k = 0; k + 1 < sizeof what / sizeof what[0]; k += 2)
            if (strcmp(what[k], q->key) == 0)
                desc = what[k + 1];
        if (rc == MF_OK)
            rc = mf_params_set_scalar(P, q->quantity, desc, q->value, q->unit, q->se,
                                      "matfit calibrate: the actuator model fitted to its "
                                      "recording",
                                      pv, err);
        mf_prov_free(pv);
        if (rc != MF_OK)
            return rc;
    }
    return MF_OK;
}

void mf_actuator_from_params(const mf_params *P, mf_actuator *a, char *applied, size_t n)
{
    static const struct {
        const char *quantity, *key; /* the parameter file's, the geometry file's */
        size_t off;
    } keys[] = {{"actuator_hinge_width", "hinge_width_mm", offsetof(mf_actuator, hinge_width_mm)},
                {"actuator_body_continuity", "body_continuity",
                 offsetof(mf_actuator, body_continuity)}};
    if (applied && n)
        applied[0] = '\0';
    for (size_t k = 0; P && k < sizeof keys / sizeof keys[0]; k++) {
        mf_quantity q;
        if (mf_params_get(P, keys[k].quantity, &q, NULL) != MF_OK || q.is_function ||
            !(q.value > 0))
            continue;
        double *field = (double *)((char *)a + keys[k].off);
        char word[64];
        snprintf(word, sizeof word, " %s ", keys[k].key);
        /* the user's explicit geometry wins over a calibration, and the
         * conflict is said (the calibrated value won without a word) */
        int explicit = strstr(a->stated, word) != NULL;
        /* a calibrated neck wider than this geometry's sheet, or a share
         * past 1, is no geometry: left out and said */
        int fits = field == &a->hinge_width_mm ? q.value <= a->sheet_width_mm : q.value <= 1;
        if (!explicit && fits)
            *field = q.value;
        if (applied && n) {
            size_t l = strlen(applied);
            if (!fits && field == &a->hinge_width_mm)
                snprintf(applied + l, n - l, "%snot %s = %g (wider than the sheet, "
                         "sheet_width_mm = %g)", l ? ", " : "", keys[k].quantity, q.value,
                         a->sheet_width_mm);
            else if (!fits)
                snprintf(applied + l, n - l, "%snot %s = %g (a share, at most 1)",
                         l ? ", " : "", keys[k].quantity, q.value);
            else if (explicit)
                snprintf(applied + l, n - l, "%snot %s = %g (the geometry file's %s = %g "
                         "wins)", l ? ", " : "", keys[k].quantity, q.value, keys[k].key, *field);
            else
                snprintf(applied + l, n - l, "%s%s", l ? ", " : "", keys[k].quantity);
        }
    }
}
