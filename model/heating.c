/* Hinge heating and cooling (include/matfit/actuator.h): the paper's
 * Equation (2) for a bare sample, and a two-node network for the
 * encapsulated hinge:
 *   C₁ dT₁/dt = P(T₁) − G₁₂ (T₁ − T₂) − H₁ (T₁ − Tₐ)     (CPLA hinge)
 *   C₂ dT₂/dt = G₁₂ (T₁ − T₂) − H₂ (T₂ − Tₐ)             (silicone around it)
 * P = V²/R(T₁) at constant voltage, I²·R(T₁) at constant current,
 * R = ρ(T)·L/(W·t) over the neck L × W × t.  G₁₂ is conduction through half
 * of each silicone layer over the neck's faces, H₂ convection with the
 * fitted h from the encapsulation's exposed faces (the bottom and the two
 * sides; the top too only when encap_top_exposed, for it is bonded to the
 * body), H₁ conduction along the neck into the unheated CPLA.  The surface
 * an IR thermometer sees is the silicone node. */
#include "matfit/actuator.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

void mf_hinge_of_actuator(const mf_actuator *a, mf_hinge_geom *g)
{
    g->L_mm = a->hinge_length_mm;
    g->W_mm = a->hinge_width_mm;
    g->t_mm = a->hinge_thickness_mm;
    g->encapsulated = 1;
}

void mf_heating_result_free(mf_heating_result *r)
{
    if (!r)
        return;
    free(r->t);
    free(r->T);
    free(r->Ts);
    free(r->I);
    free(r);
}

struct net {
    const mf_materials *m;
    const mf_heating_options *o;
    double geo;      /* L/(W·t), 1/m */
    double C1, C2, G12, H1, H2, Ta;
    int two, on;
};

static double resistance(const struct net *n, double T)
{
    double rho;
    if (mf_quantity_eval(&n->m->rho, T, &rho, NULL) != MF_OK || !(rho > 0))
        return NAN;
    return rho * n->geo;
}

static double power(const struct net *n, double T, double *I)
{
    if (!n->on) {
        *I = 0;
        return 0;
    }
    double R = resistance(n, T);
    if (n->o->drive == MF_DRIVE_VOLTAGE) {
        *I = n->o->value / R;
        return n->o->value * n->o->value / R;
    }
    *I = n->o->value;
    return n->o->value * n->o->value * R;
}

static int rhs(double t, const double y[], double f[], void *p)
{
    (void)t;
    const struct net *n = p;
    double I, P = power(n, y[0], &I);
    if (!isfinite(P))
        return GSL_EDOM;
    if (n->two) {
        f[0] = (P - n->G12 * (y[0] - y[1]) - n->H1 * (y[0] - n->Ta)) / n->C1;
        f[1] = (n->G12 * (y[0] - y[1]) - n->H2 * (y[1] - n->Ta)) / n->C2;
    } else {
        f[0] = (P - n->H1 * (y[0] - n->Ta)) / n->C1;
        f[1] = 0;
    }
    return GSL_SUCCESS;
}

/* The effective loss H of the network at steady state. */
/* Where the hinge's temperature crosses level within an output step [t0,
 * t1], from the state y0 at t0 under the drive n->on says: bisection on
 * fresh integrations to 1e-6 of the time, so the time to Tg and the
 * cooling time do not depend on the output step (--dt moved the time to
 * Tg from 74.9 to 90 s at --dt 100 with a crossing interpolated linearly).
 * The state at the crossing into y (may be NULL).  t1 when the integrator
 * fails (the caller's step succeeded, so it does not). */
static double crossing(gsl_odeiv2_system *sys, const double y0[2], double t0, double t1,
                       double level, int rising, double *y)
{
    gsl_odeiv2_driver *d =
        gsl_odeiv2_driver_alloc_y_new(sys, gsl_odeiv2_step_rk8pd, 1e-3, 1e-10, 1e-10);
    double lo = t0, hi = t1, at[2] = {y0[0], y0[1]};
    for (int it = 0; d && it < 80 && hi - lo > 1e-6; it++) {
        double mid = 0.5 * (lo + hi), t = t0, z[2] = {y0[0], y0[1]};
        gsl_odeiv2_driver_reset(d);
        if (gsl_odeiv2_driver_apply(d, &t, mid, z) != GSL_SUCCESS)
            break;
        if ((z[0] >= level) == rising) {
            hi = mid;
            at[0] = z[0];
            at[1] = z[1];
        } else {
            lo = mid;
        }
    }
    if (d)
        gsl_odeiv2_driver_free(d);
    if (y) {
        y[0] = at[0];
        y[1] = at[1];
    }
    return hi;
}

static double h_eff(const struct net *n)
{
    return n->two ? n->H1 + 1.0 / (1.0 / n->G12 + 1.0 / n->H2) : n->H1;
}

int mf_heating_run(const mf_materials *m, const mf_actuator *a,
                   const mf_hinge_geom *g, const mf_heating_options *o,
                   mf_heating_result **out, mf_error *err)
{
    *out = NULL; /* on any failure too */
    double L = g->L_mm * 1e-3, W = g->W_mm * 1e-3, t = g->t_mm * 1e-3;
    if (!(L > 0 && W > 0 && t > 0) || !(o->dt > 0) || !(o->t_end > 0))
        return mf_fail(err, MF_EINVAL, "heating: dimensions and times must be "
                                       "positive");
    struct net n = {.m = m, .o = o, .geo = L / (W * t), .Ta = a->ambient_C};
    n.C1 = m->density * L * W * t * m->c_cpla;
    if (g->encapsulated) {
        double b = a->encap_below_mm * 1e-3, mg = a->encap_above_mm * 1e-3;
        /* the encapsulation is as wide as the sheet, with the margin */
        double Ws = fmax(W, a->sheet_width_mm * 1e-3);
        double Wo = Ws + 2 * mg, to = t + b + mg;
        n.two = 1;
        n.C2 = a->silicone_density * a->silicone_cp * (L * Wo * to - L * W * t);
        n.G12 = a->silicone_k * L * W * (1.0 / (b / 2) + 1.0 / (mg / 2));
        n.H2 = m->h * ((a->encap_top_exposed ? 2 : 1) * L * Wo + 2 * L * to);
        /* conduction along the neck into the cold CPLA on both sides */
        n.H1 = 2 * m->k_cpla * W * t / L;
    } else {
        n.H1 = m->h * 2 * (L * W + L * t + W * t);
    }
    mf_heating_result *r = calloc(1, sizeof *r);
    if (!r)
        return mf_fail(err, MF_ENOMEM, "out of memory");
    /* the output grid, the switch-off off it, and the ends */
    size_t cap = (size_t)ceil(o->t_end / o->dt) + 3;
    r->t = malloc(cap * sizeof *r->t);
    r->T = malloc(cap * sizeof *r->T);
    r->Ts = malloc(cap * sizeof *r->Ts);
    r->I = malloc(cap * sizeof *r->I);
    if (!r->t || !r->T || !r->Ts || !r->I) {
        mf_heating_result_free(r);
        return mf_fail(err, MF_ENOMEM, "out of memory");
    }
    r->C1 = n.C1;
    r->C2 = n.C2;
    r->G12 = n.G12;
    r->H1 = n.H1;
    r->H2 = n.H2;
    /* steady state under the drive: P(T) = H_eff (T − Ta), by bisection
     * (P decreases with T at constant voltage for a rising R; at constant
     * current a root exists below the runaway current) */
    double He = h_eff(&n);
    n.on = 1;
    double lo = n.Ta, hi = n.Ta + 2000, I;
    double flo = power(&n, lo, &I) - He * (lo - n.Ta);
    double fhi = power(&n, hi, &I) - He * (hi - n.Ta);
    r->steady_C = r->steady_surface_C = NAN;
    if (flo > 0 && fhi < 0) {
        for (int it = 0; it < 200; it++) {
            double mid = 0.5 * (lo + hi);
            double f = power(&n, mid, &I) - He * (mid - n.Ta);
            if (f > 0)
                lo = mid;
            else
                hi = mid;
        }
        r->steady_C = 0.5 * (lo + hi);
        r->steady_power_W = power(&n, r->steady_C, &r->steady_current_A);
        r->R_ss = resistance(&n, r->steady_C);
        /* the silicone node carries what the sheet does not conduct away */
        r->steady_surface_C =
            n.two ? n.Ta + (r->steady_C - n.Ta) / (1.0 / n.G12 + 1.0 / n.H2) / n.H2
                  : r->steady_C;
    }
    /* no steady state under a current: I^2 R(T) outgrows the losses where
     * I^2 dR/dT > H_eff, a thermal runaway, not a temperature (the history
     * would climb to thousands of degrees, or NaN): refused, naming the
     * current above which it runs away.  A drive switched off at Tg
     * (stop_at_tg) ends before it. */
    if (!isfinite(r->steady_C) && o->drive == MF_DRIVE_CURRENT && !o->stop_at_tg) {
        double dR = (resistance(&n, n.Ta + 100) - resistance(&n, n.Ta)) / 100;
        double Istar = dR > 0 ? sqrt(He / dR) : NAN;
        mf_heating_result_free(r);
        return mf_fail(err, MF_EDOMAIN,
                       "heating: no steady state at %g A: a thermal runaway above %.4g A (the "
                       "hinge's resistance rises with its temperature faster than it loses "
                       "heat); expected a current below it, or a voltage drive",
                       o->value, Istar);
    }
    /* the history */
    gsl_odeiv2_system sys = {rhs, NULL, 2, &n};
    gsl_odeiv2_driver *drv =
        gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, 1e-3, 1e-8, 1e-8);
    if (!drv) {
        mf_heating_result_free(r);
        return mf_fail(err, MF_ENOMEM, "out of memory");
    }
    double y[2] = {n.Ta, n.Ta}, time = 0;
    double t_off = o->t_on;
    r->time_to_tg_s = r->cooling_time_s = NAN;
    int rc = MF_OK;
    int integ_on = -1; /* the drive state of the last integration */
    for (size_t k = 0;; k++) {
        n.on = time < t_off - 1e-12;
        double Ik;
        power(&n, y[0], &Ik);
        r->t[k] = time;
        r->T[k] = y[0];
        r->Ts[k] = n.two ? y[1] : y[0];
        r->I[k] = Ik;
        r->n = k + 1;
        if (k > 0 && isnan(r->time_to_tg_s) && y[0] >= m->tg_C && r->T[k - 1] < m->tg_C) {
            /* the crossing within the step, under the step's drive */
            double y0[2] = {r->T[k - 1], r->Ts[k - 1]}, yc[2];
            n.on = r->t[k - 1] < t_off - 1e-12;
            r->time_to_tg_s = crossing(&sys, y0, r->t[k - 1], time, m->tg_C, 1, yc);
            n.on = time < t_off - 1e-12;
            if (o->stop_at_tg && time < t_off + 1e-12) {
                /* switch off at the crossing itself: back to it, and on
                 * from there without the drive */
                t_off = time = r->time_to_tg_s;
                y[0] = yc[0];
                y[1] = n.two ? yc[1] : yc[0];
                n.on = 0;
                r->t[k] = time;
                r->T[k] = y[0];
                r->Ts[k] = y[1];
                r->I[k] = 0;
                gsl_odeiv2_driver_reset(drv);
            }
        }
        /* the crossing of ambient + 1 K, linearly within its output step
         * as the time to Tg is (not the step's end: a cooling time on the
         * output grid would move by dt at once) */
        if (!isnan(r->time_to_tg_s) && isnan(r->cooling_time_s) && time > t_off &&
            y[0] <= n.Ta + 1.0) {
            double t0 = k > 0 ? r->t[k - 1] : time, T0 = k > 0 ? r->T[k - 1] : y[0];
            if (T0 > n.Ta + 1.0 && t0 >= t_off - 1e-12) {
                /* within the step (the drive off: the switch-off is a
                 * sample), found as the time to Tg is */
                double y0[2] = {T0, r->Ts[k - 1]};
                n.on = 0;
                r->cooling_time_s = crossing(&sys, y0, t0, time, n.Ta + 1.0, 0, NULL) - t_off;
            } else {
                double f = T0 > y[0] && T0 > n.Ta + 1.0 ? (T0 - (n.Ta + 1.0)) / (T0 - y[0])
                                                        : 1.0;
                r->cooling_time_s = fmax(t0, t_off) + f * (time - fmax(t0, t_off)) - t_off;
            }
        }
        if (k + 1 >= cap || time >= o->t_end - 1e-12)
            break;
        double t1 = (floor(time / o->dt + 1e-9) + 1) * o->dt;
        /* the switch-off is a sample of its own where it falls between
         * output steps: the drive holds on over a whole step otherwise (at
         * --dt 100 the hinge heated until 200 s for --on 180) */
        if (time < t_off - 1e-12 && t1 > t_off + 1e-12)
            t1 = t_off;
        t1 = fmin(t1, o->t_end);
        /* the drive switches on a step boundary; the integrator restarts
         * its step size there (a kink in the solution), and keeps it
         * across smooth output steps */
        n.on = time < t_off - 1e-12;
        if (n.on != integ_on)
            gsl_odeiv2_driver_reset(drv);
        integ_on = n.on;
        if (gsl_odeiv2_driver_apply(drv, &time, t1, y) != GSL_SUCCESS) {
            rc = mf_fail(err, MF_EDOMAIN,
                         "heating: the model could not be integrated past "
                         "t = %g s (runaway?)",
                         time);
            break;
        }
    }
    gsl_odeiv2_driver_free(drv);
    if (rc != MF_OK) {
        mf_heating_result_free(r);
        return rc;
    }
    *out = r;
    return MF_OK;
}
