/* matfit — Joule heating and cooling of a sample: the paper's Equation (2),
 *     C·dT/dt = P(t) − H·(T − Tₐ),   C = m·c,  H = h·A,
 * with P = I·V when the voltage across the sample is recorded and I²·R(T)
 * from the fitted resistivity otherwise; drive columns are zero-order hold
 * (FORMATS.md).  Where the equation is linear in T (P = I·V, or constant
 * current with linear R(T)) each sample interval is stepped exactly;
 * otherwise GSL odeiv2 integrates it. */
#ifndef MATFIT_JOULE_H
#define MATFIT_JOULE_H

#include "matfit/dataset.h"
#include "matfit/warning.h"
#include "matfit/lsq.h"
#include "matfit/params.h"

#ifdef __cplusplus
extern "C" {
#endif

/* How the recorded drive becomes power. */
typedef struct mf_joule_drive {
    size_t n;
    const double *t, *I, *V; /* V: NULL when not recorded */
    const double *P;         /* a logged heater power (W) instead of I and V,
                              * or NULL (a PWM heater, a teaching kit) */
    int use_iv;              /* P = I·V (or the logged P) */
    int voltage_source;      /* drive = voltage: V is the set-point */
    /* R(T) = R_ref + dRdT·(T − T_ref): from the parameter file or from V/I */
    int has_R;
    double R_ref, dRdT, T_ref;
    const mf_quantity *rho; /* a non-linear resistivity form, or NULL */
    double geo;             /* R = ρ·geo, geo = L/(W·t) in 1/m */
} mf_joule_drive;

/* Power over interval i (from t[i] to t[i+1]) at sample temperature T. */
double mf_joule_power(const mf_joule_drive *d, size_t i, double T);

/* The exact step's coefficients over sample i (the power held or linear in
 * T): dT/dt = a·T + b, for the lumped model C, H, Ta. */
void mf_joule_step_coef(const mf_joule_drive *d, size_t i, double C, double H,
                        double Ta, double *a, double *b);
/* Simulates the lumped model over the recording's time base: T[0] = T0.
 * Returns MF_OK or MF_EDOMAIN where the model cannot be integrated. */
int mf_joule_simulate(const mf_joule_drive *d, double C, double H, double Ta,
                      double T0, double *T);

/* dT/dt = a·T + b over dt, exactly (a = 0 allowed, a > 0 runs away). */
double mf_linode_step(double T, double a, double b, double dt);

typedef struct mf_joule_options {
    /* R(T) where given (not owned; NULL: the recording's own V/I), the
     * switch-off temperature (NAN: MF_TG_DEFAULT_C): passed in, the fit
     * reads no parameter file (mf_joule_options_from_params does) */
    const mf_quantity *resistivity;
    double tg_C;
    int fix_ambient;         /* keep Tₐ at the recorded ambient */
    int n_starts;            /* multistart, default 3 */
    int numeric_jacobian;    /* central differences instead of the exact
                                steps' sensitivities (for checking them) */
} mf_joule_options;

/* Fills *o with the defaults (3 starts, Tg from MF_TG_DEFAULT_C). */
void mf_joule_options_default(mf_joule_options *o);

typedef struct mf_joule_result {
    size_t n;
    double *t, *T, *Tmodel, *I, *V; /* copies of the recording and the fit */
    mf_joule_drive drive;
    mf_lsq_param par[4];            /* C, H, Ta, T0 */
    mf_lsq_result *lsq;
    double mass_kg, area_m2, ambient_logged;
    double C, H, Ta, T0, se_C, se_H, se_Ta;
    double c, h, se_c, se_h;
    double rmse, noise_sd;
    /* closed forms for the recorded drive */
    double drive_current, drive_voltage, tg_C;
    double steady_C, steady_current_A, time_to_tg_s, cooling_time_s,
        runaway_current_A;
    char power_source[64];
    char notes[512];
    /* what the data do not support: a fit far above the noise floor */
    double floor_ratio;      /* rmse / noise floor */
    mf_warnings warnings;     /* what the data do not support (warning.h) */
    int status;
    char reason[400];
} mf_joule_result;

/* Fits Eq. (2) to a joule recording; *out is the caller's
 * (mf_joule_result_free), NULL on error with err naming the file. */
int mf_joule_fit(mf_dataset *ds, const mf_joule_options *opt,
                 mf_joule_result **out, mf_error *err);
void mf_joule_result_free(mf_joule_result *r);

/* Closed forms of Equation (2) with R(T) = R_ref + dRdT·(T − T_ref). */
/* Steady state under constant current I; NAN above the runaway current. */
double mf_joule_steady_current(double I, double R_ref, double dRdT,
                               double T_ref, double H, double Ta);
/* Self-limiting steady state under constant voltage V. */
double mf_joule_steady_voltage(double V, double R_ref, double dRdT,
                               double T_ref, double H, double Ta);
/* Time from T0 to T1 under constant current; NAN if never reached. */
double mf_joule_time_to(double I, double R_ref, double dRdT, double T_ref,
                        double C, double H, double Ta, double T0, double T1);
/* Current above which no steady state exists (dRdT > 0), else INFINITY. */
double mf_joule_runaway_current(double dRdT, double H);

#ifdef __cplusplus
}
#endif

#endif
