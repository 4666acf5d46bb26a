/* Joule heating and cooling (include/matfit/joule.h): the paper's
 * Equation (2), its closed forms, and the fit of C, H and Tₐ. */
#include "matfit/joule.h"
#include "matfit/constants.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>
#include <math.h>

#include "matfit/guard.h"
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "matfit/stats.h"

double mf_linode_step(double T, double a, double b, double dt)
{
    if (fabs(a * dt) < 1e-12)
        return T + (a * T + b) * dt;
    double Ts = -b / a;
    return Ts + (T - Ts) * exp(a * dt);
}

void mf_joule_step_coef(const mf_joule_drive *d, size_t i, double C, double H,
                        double Ta, double *a, double *b)
{
    if (d->use_iv) {
        *a = -H / C;
        *b = ((d->P ? d->P[i] : d->I[i] * d->V[i]) + H * Ta) / C;
    } else {
        double I2 = d->I[i] * d->I[i];
        *a = (I2 * d->dRdT - H) / C;
        *b = (I2 * (d->R_ref - d->dRdT * d->T_ref) + H * Ta) / C;
    }
}

static double resistance(const mf_joule_drive *d, double T)
{
    if (d->rho) {
        double rho;
        if (mf_quantity_eval(d->rho, T, &rho, NULL) != MF_OK)
            return NAN;
        return rho * d->geo;
    }
    return d->R_ref + d->dRdT * (T - d->T_ref);
}

double mf_joule_power(const mf_joule_drive *d, size_t i, double T)
{
    if (d->use_iv)
        return d->P ? d->P[i] : d->I[i] * d->V[i];
    if (d->voltage_source) {
        double R = resistance(d, T);
        return d->V[i] * d->V[i] / R;
    }
    return d->I[i] * d->I[i] * resistance(d, T);
}

struct ode_ctx {
    const mf_joule_drive *d;
    size_t i;
    double C, H, Ta;
};

static int ode_rhs(double t, const double y[], double f[], void *p)
{
    (void)t;
    const struct ode_ctx *o = p;
    double P = mf_joule_power(o->d, o->i, y[0]);
    if (!isfinite(P))
        return GSL_EDOM;
    f[0] = (P - o->H * (y[0] - o->Ta)) / o->C;
    return GSL_SUCCESS;
}

int mf_joule_simulate(const mf_joule_drive *d, double C, double H, double Ta,
                      double T0, double *T)
{
    if (!(C > 0) || !(H >= 0))
        return MF_EDOMAIN;
    /* linear in T: exact steps; otherwise odeiv2 */
    int linear = d->use_iv || (!d->voltage_source && !d->rho && d->has_R);
    T[0] = T0;
    if (linear) {
        for (size_t i = 0; i + 1 < d->n; i++) {
            double dt = d->t[i + 1] - d->t[i];
            double a, b;
            mf_joule_step_coef(d, i, C, H, Ta, &a, &b);
            T[i + 1] = mf_linode_step(T[i], a, b, dt);
            if (!isfinite(T[i + 1]))
                return MF_EDOMAIN;
        }
        return MF_OK;
    }
    struct ode_ctx o = {d, 0, C, H, Ta};
    gsl_odeiv2_system sys = {ode_rhs, NULL, 1, &o};
    gsl_odeiv2_driver *drv = gsl_odeiv2_driver_alloc_y_new(
        &sys, gsl_odeiv2_step_rkf45, 1e-3, 1e-9, 1e-9);
    if (!drv)
        return MF_ENOMEM;
    int rc = MF_OK;
    double y[1] = {T0};
    for (size_t i = 0; i + 1 < d->n; i++) {
        o.i = i;
        double t = d->t[i];
        gsl_odeiv2_driver_reset(drv);
        if (gsl_odeiv2_driver_apply(drv, &t, d->t[i + 1], y) != GSL_SUCCESS ||
            !isfinite(y[0])) {
            rc = MF_EDOMAIN;
            break;
        }
        T[i + 1] = y[0];
    }
    gsl_odeiv2_driver_free(drv);
    return rc;
}

/* ---- closed forms ---------------------------------------------------- */

double mf_joule_runaway_current(double dRdT, double H)
{
    return dRdT > 0 ? sqrt(H / dRdT) : INFINITY;
}

double mf_joule_steady_current(double I, double R_ref, double dRdT,
                               double T_ref, double H, double Ta)
{
    double I2 = I * I, den = H - I2 * dRdT;
    if (!(den > 0))
        return NAN;
    return (I2 * (R_ref - dRdT * T_ref) + H * Ta) / den;
}

double mf_joule_steady_voltage(double V, double R_ref, double dRdT,
                               double T_ref, double H, double Ta)
{
    /* H(T − Ta)(R0 + k(T − Tr)) = V²: a quadratic in x = T − Ta */
    double R_a = R_ref + dRdT * (Ta - T_ref);
    if (fabs(dRdT) < 1e-300)
        return Ta + V * V / (H * R_a);
    double a = H * dRdT, b = H * R_a, c = -V * V;
    double disc = b * b - 4 * a * c;
    if (disc < 0)
        return NAN;
    double x = (-b + sqrt(disc)) / (2 * a);
    return Ta + x;
}

double mf_joule_time_to(double I, double R_ref, double dRdT, double T_ref,
                        double C, double H, double Ta, double T0, double T1)
{
    double I2 = I * I;
    double a = (I2 * dRdT - H) / C;
    double b = (I2 * (R_ref - dRdT * T_ref) + H * Ta) / C;
    if (fabs(a) < 1e-300)
        return b != 0 ? (T1 - T0) / b : NAN;
    double Ts = -b / a;
    double ratio = (T1 - Ts) / (T0 - Ts);
    if (!(ratio > 0))
        return NAN;
    double t = log(ratio) / a;
    return t >= 0 ? t : NAN;
}

/* ---- the fit --------------------------------------------------------- */

void mf_joule_options_default(mf_joule_options *o)
{
    memset(o, 0, sizeof *o);
    o->tg_C = NAN;
    o->n_starts = 3;
}

void mf_joule_result_free(mf_joule_result *r)
{
    if (!r)
        return;
    mf_warnings_free(&r->warnings);
    free(r->t);
    free(r->T);
    free(r->Tmodel);
    free(r->I);
    free(r->V);
    mf_lsq_result_free(r->lsq);
    free((void *)r->drive.rho);
    free(r);
}

static int joule_resid(const double *p, double *res, void *data)
{
    mf_joule_result *r = data;
    if (mf_joule_simulate(&r->drive, p[0], p[1], p[2], p[3], r->Tmodel) !=
        MF_OK)
        return -1;
    for (size_t i = 0; i < r->n; i++)
        res[i] = r->T[i] - r->Tmodel[i];
    return 0;
}

/* The Jacobian of the exact steps, by forward sensitivities: with
 *   T' = Ts + (T − Ts)·E,  E = e^{a·dt},  Ts = −b/a,
 * for θ ∈ {C, H, Ta}: dT'/dθ = E·dT/dθ + (T − Ts)·E·dt·da/dθ + (1 − E)·dTs/dθ,
 * dTs/dθ = −(db/dθ + Ts·da/dθ)/a (Ts does not depend on C), and
 * dT'/dT0 = E·dT/dT0; the residual is the recording minus the model.  One
 * pass costs about what one simulation does, where central differences
 * take eight. */
static int joule_jac(const double *p, double *J, void *data)
{
    mf_joule_result *r = data;
    const mf_joule_drive *d = &r->drive;
    double C = p[0], H = p[1], Ta = p[2];
    if (!(C > 0) || !(H >= 0))
        return -1;
    double T = p[3], s[4] = {0, 0, 0, 1}; /* dT/d(C, H, Ta, T0) */
    for (size_t i = 0;; i++) {
        for (int k = 0; k < 4; k++)
            J[i * 4 + k] = -s[k];
        if (i + 1 >= d->n)
            break;
        double dt = d->t[i + 1] - d->t[i], a, b;
        mf_joule_step_coef(d, i, C, H, Ta, &a, &b);
        /* da/dθ and db/dθ for θ = C, H, Ta (a = (·)/C − H/C, b = (·)/C + H·Ta/C) */
        double da[3] = {-a / C, -1 / C, 0}, db[3] = {-b / C, Ta / C, H / C};
        if (fabs(a * dt) < 1e-12) {
            /* the explicit step mf_linode_step takes there */
            double Tn = T + (a * T + b) * dt;
            for (int k = 0; k < 3; k++)
                s[k] = s[k] * (1 + a * dt) + (T * da[k] + db[k]) * dt;
            s[3] *= 1 + a * dt;
            T = Tn;
        } else {
            double E = exp(a * dt), Ts = -b / a;
            for (int k = 0; k < 3; k++) {
                double dTs = k == 0 ? 0 : -(db[k] + Ts * da[k]) / a;
                s[k] = E * s[k] + (T - Ts) * E * dt * da[k] + (1 - E) * dTs;
            }
            s[3] *= E;
            T = Ts + (T - Ts) * E;
        }
        if (!isfinite(T))
            return -1;
    }
    return 0;
}

/* A copy of r's recording thinned to every stride-th row, in sub (its
 * arrays in *buf, the caller frees): the exact steps take any interval,
 * the drive held over it.  Returns: MF_OK or MF_ENOMEM. */
static int thinned(const mf_joule_result *r, size_t stride, mf_joule_result *sub, double **buf)
{
    size_t m = (r->n - 1) / stride + 1;
    *sub = *r;
    double *t = *buf = malloc(5 * m * sizeof *t);
    if (!t)
        return MF_ENOMEM;
    double *T = t + m, *I = t + 2 * m, *V = t + 3 * m;
    for (size_t i = 0; i < m; i++) {
        t[i] = r->t[i * stride];
        T[i] = r->T[i * stride];
        I[i] = r->I[i * stride];
        V[i] = r->V ? r->V[i * stride] : 0;
    }
    sub->n = m;
    sub->t = t;
    sub->T = T;
    sub->I = I;
    sub->V = r->V ? V : NULL;
    sub->Tmodel = t + 4 * m;
    sub->drive.n = m;
    sub->drive.t = t;
    sub->drive.I = I;
    sub->drive.V = sub->V;
    sub->drive.P = r->drive.P ? I : NULL;
    return MF_OK;
}

static double *copy_col(const double *v, size_t n)
{
    double *c = malloc(n * sizeof *c);
    if (c)
        memcpy(c, v, n * sizeof *c);
    return c;
}

/* What the recording can support.  With Ta free, one current step shows
 * only the steady rise P/H above Ta and the time constant C/H: H and Ta
 * are then one pair (the covariance singular), which only fixing Ta or a
 * second step (a different P) separates.  A parameter at its bound is no
 * estimate.  A fit far above the noise floor (rmse over three times the
 * second-difference noise) is valid but misses physics: said, with the
 * command that locates it. */
static void judge(mf_joule_result *r, const mf_joule_options *opt, const char *path)
{
    static const char *const name[4] = {"C", "H", "Ta", "T0"};
    if (r->status == MF_ESINGULAR && !opt->fix_ambient) {
        snprintf(r->reason, sizeof r->reason,
                 "Ta and H cannot both be estimated from this recording (the "
                 "covariance is singular): one drive level shows only Ta + P/H; "
                 "--fix-ambient holds Ta at the logged ambient_C (%.4g degC), or a "
                 "second current step separates them",
                 r->ambient_logged);
        return;
    }
    if (r->status == MF_OK)
        for (int j = 0; j < 4; j++)
            if (!r->par[j].fixed && r->lsq->at_bound[j]) {
                r->status = MF_EDOMAIN;
                snprintf(r->reason, sizeof r->reason,
                         "%s = %.4g is at its bound: not an estimate (the recording "
                         "does not constrain it%s)",
                         name[j], r->lsq->value[j],
                         j < 2 ? "; does the temperature move with the drive?" : "");
                return;
            }
    r->floor_ratio = r->noise_sd > 0 ? r->rmse / r->noise_sd : NAN;
    mf_lack_of_fit lof;
    mf_lack_of_fit_eval(r->lsq->resid, r->n, r->noise_sd, &lof);
    if (r->status == MF_OK && r->floor_ratio > 3)
        mf_warn(&r->warnings, MF_SEV_WARNING, "heat_capacity",
                 "rmse %.3g K is %.1f times the noise floor (%.3g K), worst between t = "
                 "%.4g and %.4g s: the lumped model misses something; 'matfit diagnose "
                 "%s' locates it and names the physics",
                 r->rmse, r->floor_ratio, r->noise_sd, r->t[lof.worst_a], r->t[lof.worst_b],
                 path);
}

/* The resistance law R(T) of the drive: from the resistivity passed in
 * (opt->resistivity) through the sample's geometry; none otherwise (the
 * recording's own V/I gives it in power_source).  MF_ENOMEM frees r. */
static int resistance_law(mf_joule_result *r, const mf_joule_options *opt, mf_error *err)
{
    mf_joule_drive *d = &r->drive;
    int have_params_rho = opt->resistivity != NULL;
    if (have_params_rho) {
        const mf_quantity rq = *opt->resistivity;
        if (rq.is_function && strcmp(rq.fn.form, "linear") == 0) {
            d->has_R = 1;
            d->T_ref = rq.fn.value[2];
            d->R_ref = rq.fn.value[0] * d->geo;
            d->dRdT = rq.fn.value[1] * d->geo;
        } else {
            mf_quantity *q = malloc(sizeof *q);
            if (!q) {
                mf_joule_result_free(r);
                return mf_fail(err, MF_ENOMEM, "out of memory");
            }
            *q = rq;
            d->rho = q;
            d->has_R = 1;
            double r0, r1;
            mf_quantity_eval(q, 25.0, &r0, NULL);
            mf_quantity_eval(q, 26.0, &r1, NULL);
            d->R_ref = r0 * d->geo;
            d->dRdT = (r1 - r0) * d->geo;
        }
    }
    return MF_OK;
}

/* What heats the sample, and how the fit computes its power (the
 * recording's P, I·V with R(T) from its own V/I, or I²R(T) / V²/R(T) by the
 * law passed in); said in r->power_source.  MF_EINPUT (naming the file and
 * what is missing) frees r.
 * Inputs:  I, T the current and temperature; logged_P 1 when the
 *          recording has P; vsource 1 for a voltage source */
static int power_source(mf_joule_result *r, mf_dataset *ds, const double *I, const double *T,
                        int logged_P, int vsource, mf_error *err)
{
    mf_joule_drive *d = &r->drive;
    const char *path = mf_dataset_path(ds);
    size_t n = r->n;
    if (logged_P) {
        /* the logged power held between samples: no R(T), no closed forms
         * in current or voltage */
        d->use_iv = 1;
        snprintf(r->power_source, sizeof r->power_source,
                 "P logged (power_W, held between samples)");
    } else if (r->V) {
        /* V is measured at the samples while only the drive is held
         * between them: P = I·V at each sample, and between samples
         * V/I = R(T) by its law fitted on the recording itself (linear in
         * T), so the power follows the temperature as it does physically. */
        size_t k = 0;
        double *x = malloc(n * sizeof *x), *y = malloc(n * sizeof *y);
        for (size_t i = 0; x && y && i < n; i++)
            if (I[i] > 0 && r->V[i] > 0) {
                x[k] = T[i];
                y[k++] = r->V[i] / I[i];
            }
        double coef[2], xc, xs;
        int ok = x && y && k >= 4 &&
                 mf_polyfit(x, y, k, 1, NULL, coef, &xc, &xs) >= 0;
        free(x);
        free(y);
        if (ok) {
            free((void *)d->rho);
            d->rho = NULL;
            d->has_R = 1;
            d->dRdT = coef[1] / xs;
            d->R_ref = coef[0] + d->dRdT * (d->T_ref - xc);
            snprintf(r->power_source, sizeof r->power_source,
                     "P = I*V, V/I = R(T) linear from the recording");
        } else {
            d->use_iv = 1;
            snprintf(r->power_source, sizeof r->power_source,
                     "P = I*V (held between samples)");
        }
    } else if (d->has_R) {
        snprintf(r->power_source, sizeof r->power_source,
                 vsource ? "P = V^2/R(T) (resistivity from --params)"
                         : "P = I^2*R(T) (resistivity from --params)");
        if (vsource) {
            mf_joule_result_free(r);
            return mf_fail(err, MF_EINPUT,
                           "%s: drive = voltage needs the voltage_V column "
                           "(the set-point)",
                           path);
        }
    } else {
        mf_joule_result_free(r);
        return mf_fail(err, MF_EINPUT,
                       "%s:%ld: no voltage_V column, so the power needs R(T): "
                       "give a parameter file with 'resistivity' (--params)",
                       path, mf_dataset_header_line(ds));
    }

    return MF_OK;
}

/* The closed forms (the paper's Eq. 2 solved) for the recorded drive
 * (constant current while on): steady state, time to Tg, the runaway
 * current, the cooling time. */
static void closed_forms(mf_joule_result *r, const mf_joule_options *opt, const double *I,
                         int logged_P, int vsource)
{
    const mf_joule_drive *d = &r->drive;
    size_t n = r->n;
    double sumI = 0, sumV = 0;
    size_t kon = 0;
    for (size_t i = 0; i < n; i++)
        if (I[i] > 0) {
            sumI += I[i];
            sumV += r->V ? r->V[i] : 0;
            kon++;
        }
    r->drive_current = logged_P ? NAN : kon ? sumI / kon : 0;
    r->drive_voltage = kon && r->V ? sumV / kon : NAN;
    double tg = isfinite(opt->tg_C) ? opt->tg_C : MF_TG_DEFAULT_C;
    r->tg_C = tg;
    r->steady_C = r->time_to_tg_s = r->runaway_current_A = NAN;
    r->steady_current_A = r->drive_current;
    if (d->has_R && r->drive_current > 0) {
        if (vsource && isfinite(r->drive_voltage)) {
            r->steady_C = mf_joule_steady_voltage(r->drive_voltage, d->R_ref,
                                                  d->dRdT, d->T_ref, r->H, r->Ta);
            double Rss = d->R_ref + d->dRdT * (r->steady_C - d->T_ref);
            r->steady_current_A = r->drive_voltage / Rss;
        } else {
            r->steady_C = mf_joule_steady_current(r->drive_current, d->R_ref,
                                                  d->dRdT, d->T_ref, r->H, r->Ta);
        }
        r->time_to_tg_s = mf_joule_time_to(r->drive_current, d->R_ref, d->dRdT,
                                           d->T_ref, r->C, r->H, r->Ta, r->Ta,
                                           tg);
        r->runaway_current_A = mf_joule_runaway_current(d->dRdT, r->H);
        if (!isfinite(r->steady_C))
            snprintf(r->notes, sizeof r->notes,
                     "%.4g A is above the runaway current %.4g A: no steady "
                     "state exists",
                     r->drive_current, r->runaway_current_A);
    }
    r->cooling_time_s = tg - r->Ta > 1 ? r->C / r->H * log((tg - r->Ta) / 1.0)
                                       : NAN;
}

/* The fit behind mf_joule_fit: Eq. (2) on the heating and cooling
 * recording, with the power as the recording gives it.
 * Inputs:  ds   a Joule recording: read, never changed
 *          opt  the options (NULL: the defaults)
 * Returns: MF_OK with *out the result; MF_EINPUT / MF_ENOMEM / the fit's
 *          status with err set and *out untouched. */
static int joule_fit(mf_dataset *ds, const mf_joule_options *opt,
                     mf_joule_result **out, mf_error *err)
{
    mf_joule_options defo;
    if (!opt) {
        mf_joule_options_default(&defo);
        opt = &defo;
    }
    const char *path = mf_dataset_path(ds);
    double L, W, th, Ta_log, dens, mass_g;
    int rc;
    if ((rc = mf_dataset_meta_number(ds, "length_mm", &L, err)) ||
        (rc = mf_dataset_meta_number(ds, "width_mm", &W, err)) ||
        (rc = mf_dataset_meta_number(ds, "thickness_mm", &th, err)) ||
        (rc = mf_dataset_meta_number(ds, "ambient_C", &Ta_log, err)) ||
        (rc = mf_dataset_meta_number_or(ds, "density_kg_m3", NAN, &dens, err)) ||
        (rc = mf_dataset_meta_number_or(ds, "mass_g", NAN, &mass_g, err)))
        return rc;
    if (!(L > 0 && W > 0 && th > 0))
        return mf_fail(err, MF_EINPUT,
                       "%s: length_mm, width_mm and thickness_mm must be "
                       "positive",
                       path);
    L *= 1e-3;
    W *= 1e-3;
    th *= 1e-3;
    double m = isfinite(mass_g) ? mass_g * 1e-3 : dens * L * W * th;
    if (!(m > 0))
        return mf_fail(err, MF_EINPUT,
                       "%s: the sample mass (mass_g, or density_kg_m3 with the "
                       "geometry) must be positive",
                       path);
    size_t n = mf_dataset_rows(ds);
    const double *t = mf_dataset_column(ds, "time_s", err);
    /* a logged heater power (a PWM heater) stands for I and V */
    int logged_P = !mf_dataset_has(ds, "current_A") && mf_dataset_has(ds, "power_W");
    const double *I = t ? mf_dataset_column(ds, logged_P ? "power_W" : "current_A", err)
                        : NULL;
    const double *T = I ? mf_dataset_response(ds, "temperature_C", err) : NULL;
    if (!T)
        return MF_EINPUT;
    if ((rc = mf_dataset_check_increasing(ds, "time_s", t, "rows in recording order",
                                          err)))
        return rc;
    const char *drive = mf_dataset_meta_string(ds, "drive");
    int vsource = drive && strcmp(drive, "voltage") == 0;

    mf_joule_result *r = calloc(1, sizeof *r);
    if (!r)
        return mf_fail(err, MF_ENOMEM, "out of memory");
    r->n = n;
    r->t = copy_col(t, n);
    r->T = copy_col(T, n);
    r->I = copy_col(I, n);
    r->Tmodel = malloc(n * sizeof *r->Tmodel);
    if (mf_dataset_has(ds, "voltage_V"))
        r->V = copy_col(mf_dataset_column(ds, "voltage_V", NULL), n);
    if (!r->t || !r->T || !r->I || !r->Tmodel ||
        (mf_dataset_has(ds, "voltage_V") && !r->V)) {
        mf_joule_result_free(r);
        return mf_fail(err, MF_ENOMEM, "out of memory");
    }
    r->mass_kg = m;
    r->area_m2 = 2 * (L * W + L * th + W * th);
    r->ambient_logged = Ta_log;
    mf_joule_drive *d = &r->drive;
    d->n = n;
    d->t = r->t;
    d->I = r->I; /* with a logged power, the power (positive while on) */
    d->V = r->V;
    d->P = logged_P ? r->I : NULL;
    d->voltage_source = vsource;
    d->geo = L / (W * th);
    d->T_ref = 25.0;

    if ((rc = resistance_law(r, opt, err)) != MF_OK)
        return rc;
    if ((rc = power_source(r, ds, I, T, logged_P, vsource, err)) != MF_OK)
        return rc;

    /* Starting values: c of a polymer, h of natural convection. */
    double C0 = m * 1500, H0 = r->area_m2 * 20;
    r->par[0] = mf_lsq_par_bounded("C", "J/K", C0, C0 / 50, C0 * 50);
    r->par[1] = mf_lsq_par_bounded("H", "W/K", H0, H0 / 50, H0 * 50);
    r->par[2] = mf_lsq_par_bounded("Ta", "degC", Ta_log, Ta_log - 20,
                                   Ta_log + 20);
    r->par[2].fixed = opt->fix_ambient;
    r->par[3] = mf_lsq_par_bounded("T0", "degC", T[0], T[0] - 20, T[0] + 20);
    /* the exact steps (power linear in T) have an analytic Jacobian */
    int linear = d->use_iv || (!d->voltage_source && !d->rho && d->has_R);
    mf_lsq_problem pb = {.n = n, .np = 4, .params = r->par, .f = joule_resid,
                         .df = linear && !opt->numeric_jacobian ? joule_jac : NULL,
                         .data = r,
                         .tss = mf_lsq_tss(T, NULL, n)};
    mf_lsq_options lo;
    mf_lsq_options_default(&lo);
    lo.global = MF_GLOBAL_MULTISTART;
    lo.n_starts = opt->n_starts > 0 ? opt->n_starts : 8;
    r->lsq = mf_lsq_result_alloc(n, 4);
    if (!r->lsq) {
        mf_joule_result_free(r);
        return mf_fail(err, MF_ENOMEM, "out of memory");
    }
    /* a long recording: the starts' search on 1 row in stride, the fit
     * itself from its best on every row (mf_lsq_fit_thinned) */
    size_t stride = lo.n_starts > 1 ? mf_lsq_search_stride(n) : 1;
    mf_joule_result sub;
    double *sbuf = NULL;
    mf_lsq_problem sp = pb;
    if (stride > 1) {
        if (thinned(r, stride, &sub, &sbuf) != MF_OK) {
            mf_joule_result_free(r);
            return mf_fail(err, MF_ENOMEM, "out of memory");
        }
        sp.n = sub.n;
        sp.data = &sub;
        sp.tss = mf_lsq_tss(sub.T, NULL, sub.n);
    }
    rc = mf_lsq_fit_thinned(&pb, stride > 1 ? &sp : NULL, stride, &lo, r->lsq, err);
    free(sbuf);
    if (!mf_lsq_ran(rc)) {
        mf_joule_result_free(r);
        return rc;
    }
    r->status = r->lsq->status;
    snprintf(r->reason, sizeof r->reason, "%s", r->lsq->reason);
    double *p = r->lsq->value;
    joule_resid(p, r->lsq->resid, r); /* leaves Tmodel at the solution */
    r->C = p[0];
    r->H = p[1];
    r->Ta = p[2];
    r->T0 = p[3];
    r->se_C = r->lsq->se[0];
    r->se_H = r->lsq->se[1];
    r->se_Ta = r->lsq->estimated[2] ? r->lsq->se[2] : NAN;
    r->c = r->C / m;
    r->se_c = r->se_C / m;
    r->h = r->H / r->area_m2;
    r->se_h = r->se_H / r->area_m2;
    r->rmse = sqrt(r->lsq->chi2 / (double)n);
    r->noise_sd = mf_noise_sd_diff2(T, n);
    judge(r, opt, path);
    if (isfinite(mass_g) && isfinite(dens)) {
        /* both given: mass_g is used; a contradiction is said */
        double mv = dens * L * W * th * 1e3;
        if (fabs(mv - mass_g) > 0.05 * mass_g) {
            mf_warn(&r->warnings, MF_SEV_WARNING, "specific_heat",
                    "mass_g = %.4g g and density_kg_m3 x volume = %.4g g disagree by %.0f %%: "
                    "mass_g is used",
                    mass_g, mv, 100 * fabs(mv - mass_g) / mass_g);
        }
    }

    closed_forms(r, opt, I, logged_P, vsource);
    *out = r;
    return MF_OK;
}

/* Every failure names the file (and its line where the message has one);
 * GSL's handler is off inside (matfit/guard.h). */
int mf_joule_fit(mf_dataset *ds, const mf_joule_options *opt,
                 mf_joule_result **out, mf_error *err)
{
    *out = NULL; /* on any failure too */
    MF_GUARD_BEGIN;
    int rc = joule_fit(ds, opt, out, err);
    MF_GUARD_END;
    if (rc != MF_OK)
        mf_error_at(err, mf_dataset_path(ds));
    return rc;
}
