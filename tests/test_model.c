/* The actuator model against physics a reader can check: closed-form
 * composite sections, moment balance, the heating steady state against the
 * closed forms of Eq. (2), bending localised at the heated hinges and
 * monotone in pressure, straight without pressure, locked angles kept. */
#include "harness.h"

#include <gsl/gsl_errno.h>

#include "matfit/actuator.h"
#include "matfit/joule.h"

static mf_materials mats(void)
{
    mf_materials m;
    memset(&m, 0, sizeof m);
    /* E(T): the paper's 1 GPa to 13.6 MPa, log-logistic */
    m.E.is_function = 1;
    snprintf(m.E.fn.form, sizeof m.E.fn.form, "log_logistic");
    m.E.fn.npar = 4;
    m.E.fn.value[0] = 1e9;
    m.E.fn.value[1] = 10e6;
    m.E.fn.value[2] = 56.6;
    m.E.fn.value[3] = 81.7;
    m.rho.is_function = 1;
    snprintf(m.rho.fn.form, sizeof m.rho.fn.form, "linear");
    m.rho.fn.npar = 3;
    m.rho.fn.value[0] = 0.5;
    m.rho.fn.value[1] = 0.0022;
    m.rho.fn.value[2] = 25;
    m.c_cpla = 1800;
    m.density = 1210;
    m.h = 45;
    m.k_cpla = 0.3;
    m.mu0 = 0.21e6;
    m.tg_C = 55;
    return m;
}

/* With one modulus everywhere the neutral axis is the centroid; with a
 * stiff layer it moves into it. */
static void test_section_closed_form(void **s)
{
    (void)s;
    mf_actuator a;
    mf_actuator_default(&a);
    mf_section sec;
    mf_section_props(&a, 2.0, 1e6, 1e6, &sec);
    /* hand computation of the centroid of the same shapes */
    double W = 20, b = 2, t = 2, m = 2, R = 10, r = 7, y0 = b + t + m;
    double pi = 3.14159265358979323846;
    double A[5] = {W * b, W * t, W * m, pi * R * R / 2, -pi * r * r / 2};
    double y[5] = {b / 2, b + t / 2, b + t + m / 2, y0 + 4 * R / (3 * pi),
                   y0 + 1 + 4 * r / (3 * pi)};
    double sa = 0, sy = 0;
    for (int i = 0; i < 5; i++) {
        sa += A[i];
        sy += A[i] * y[i];
    }
    assert_close_rel(sec.y_na * 1e3, sy / sa, 1e-9);
    assert_close_rel(sec.EA, 1e6 * sa * 1e-6, 1e-9);
    /* a stiff CPLA pulls the neutral axis into the sheet */
    mf_section_props(&a, 2.0, 1e9, 0.6e6, &sec);
    assert_true(sec.y_na > b * 1e-3 && sec.y_na < (b + t) * 1e-3);
    /* parallel axis: EI about y = 0 equals EI_na + EA·y_na² */
    assert_close_rel(sec.EI, sec.EI_na + sec.EA * sec.y_na * sec.y_na, 1e-12);
    assert_close_rel(sec.EI_na, sec.EI_cpla + sec.EI_sil, 1e-9);
    /* a softer CPLA: lower rigidity, neutral axis moves up */
    mf_section soft;
    mf_section_props(&a, 2.0, 1e7, 0.6e6, &soft);
    assert_true(soft.EI_na < sec.EI_na && soft.y_na > sec.y_na);
}

static void test_bending_physics(void **s)
{
    (void)s;
    mf_materials m = mats();
    mf_actuator a;
    mf_actuator_default(&a);
    mf_bending_options o = {0, 65.0, 12, {NAN, NAN, NAN}, 0}; /* a hinge heated to 65 °C */
    double psi = 6894.757293168361;
    mf_bending_row r0, rh, rn;
    assert_int_equal(mf_bending_predict(&m, &a, &o, 0, 7, &r0, NULL), MF_OK);
    for (int h = 0; h < MF_HINGES; h++)
        assert_close_abs(r0.joint_deg[h], 0, 1e-12); /* no pressure: straight */
    assert_close_abs(r0.tip_y_mm, 0, 1e-9);
    assert_close_rel(r0.tip_x_mm, a.length_mm, 1e-9);
    /* localised: the heated hinge bends more than its neighbours (only
     * ~1.4× with the default thin hinge, whose glassy rigidity is already
     * comparable to the silicone's; see the notes) */
    assert_int_equal(mf_bending_predict(&m, &a, &o, 24 * psi, 2, &rh, NULL), MF_OK);
    assert_true(rh.joint_deg[1] > 1.3 * rh.joint_deg[0]);
    assert_true(rh.joint_deg[1] > 1.3 * rh.joint_deg[2]);
    assert_close_rel(rh.joint_deg[0], rh.joint_deg[2], 1e-9);
    /* nothing heated: less bending than any heated set */
    assert_int_equal(mf_bending_predict(&m, &a, &o, 24 * psi, 0, &rn, NULL), MF_OK);
    for (int h = 0; h < MF_HINGES; h++)
        assert_true(rn.joint_deg[h] < rh.joint_deg[1]);
    /* per-hinge temperatures: hinge 2 at the heated temperature and the
     * others at ambient is the activated set {2}; a warmer neighbour bends
     * more than a cold one */
    mf_bending_options each = {0, NAN, 12, {a.ambient_C, 65.0, a.ambient_C}, 1};
    mf_bending_row re;
    assert_int_equal(mf_bending_predict(&m, &a, &each, 24 * psi, 0, &re, NULL), MF_OK);
    for (int h = 0; h < MF_HINGES; h++)
        assert_close_rel(re.joint_deg[h], rh.joint_deg[h], 1e-12);
    each.hinge_T_each[0] = 50.0;
    assert_int_equal(mf_bending_predict(&m, &a, &each, 24 * psi, 0, &re, NULL), MF_OK);
    assert_true(re.joint_deg[0] > rh.joint_deg[0]);
    assert_close_rel(re.joint_deg[2], rh.joint_deg[2], 1e-12);
    /* monotone in pressure */
    double prev = -1;
    for (int p = 0; p <= 24; p += 4) {
        mf_bending_row r;
        assert_int_equal(mf_bending_predict(&m, &a, &o, p * psi, 7, &r, NULL), MF_OK);
        assert_true(r.joint_deg[0] > prev);
        prev = r.joint_deg[0];
    }
    /* moment balance of the linear section: κ·EI_na = F·(y_ch − y_na) is
     * how the angle came about; the nonlinear balance agrees at small
     * pressure (where the Ogden silicone is linear) */
    mf_bending_options nl = o;
    nl.nonlinear = 1;
    mf_bending_row rl, rnl;
    assert_int_equal(mf_bending_predict(&m, &a, &o, 0.5 * psi, 7, &rl, NULL), MF_OK);
    m.ogden_N = 1;
    m.ogden_mu[0] = 0.21e6;
    m.ogden_alpha[0] = 2.0; /* μ₀ = μα/2 = 0.21 MPa, neo-Hookean */
    assert_int_equal(mf_bending_predict(&m, &a, &nl, 0.5 * psi, 7, &rnl, NULL), MF_OK);
    assert_close_rel(rnl.joint_deg[0], rl.joint_deg[0], 0.03);
}

static void test_lock(void **s)
{
    (void)s;
    mf_materials m = mats();
    mf_actuator a;
    mf_actuator_default(&a);
    mf_bending_options o = {0, 65.0, 12, {NAN, NAN, NAN}, 0};
    mf_lock_result r;
    assert_int_equal(mf_lock_predict(&m, &a, &o, 24 * 6894.757, 7, &r, NULL), MF_OK);
    for (int h = 0; h < MF_HINGES; h++) {
        /* the glassy CPLA keeps most of the angle: between half and all */
        assert_true(r.locked_deg[h] > 0.5 * r.active_deg[h]);
        assert_true(r.locked_deg[h] <= r.active_deg[h]);
    }
    assert_true(r.max_payload_g > 0 && isfinite(r.max_payload_g));
    /* a larger tolerance holds a proportionally larger payload */
    mf_lock_result r2;
    a.lock_tolerance_deg = 2;
    assert_int_equal(mf_lock_predict(&m, &a, &o, 24 * 6894.757, 7, &r2, NULL), MF_OK);
    assert_close_rel(r2.max_payload_g, 2 * r.max_payload_g, 1e-9);
}

/* The heating model's steady state equals the closed forms of Eq. (2). */
static void test_heating_closed_form(void **s)
{
    (void)s;
    mf_materials m = mats();
    mf_actuator a;
    mf_actuator_default(&a);
    /* bare sample, constant current, linear R(T) */
    mf_hinge_geom g = {10, 10, 2, 0};
    mf_heating_options o = {MF_DRIVE_CURRENT, 0.05, 2000, 2000, 1, 0};
    mf_heating_result *r = NULL;
    assert_int_equal(mf_heating_run(&m, &a, &g, &o, &r, NULL), MF_OK);
    double geo = 0.01 / (0.01 * 0.002);
    double H = m.h * 2 * (1e-4 + 2e-5 + 2e-5);
    double Tss = mf_joule_steady_current(0.05, 0.5 * geo, 0.0022 * geo, 25, H, a.ambient_C);
    assert_close_abs(r->steady_C, Tss, 1e-6);
    /* and the integrated history gets there */
    assert_close_abs(r->T[r->n - 1], Tss, 0.01);
    /* the time to reach Tg from the closed form */
    double C = m.density * 2e-7 * m.c_cpla;
    double t = mf_joule_time_to(0.05, 0.5 * geo, 0.0022 * geo, 25, C, H, a.ambient_C,
                                a.ambient_C, m.tg_C);
    assert_close_abs(r->time_to_tg_s, t, 0.02);
    mf_heating_result_free(r);
    /* encapsulated, constant voltage: self-limiting at the closed form with
     * the network's effective loss */
    mf_hinge_of_actuator(&a, &g);
    mf_heating_options ov = {MF_DRIVE_VOLTAGE, 12, 3000, 3000, 1, 0};
    assert_int_equal(mf_heating_run(&m, &a, &g, &ov, &r, NULL), MF_OK);
    double Heff = r->H1 + 1 / (1 / r->G12 + 1 / r->H2);
    double geoh = g.L_mm / (g.W_mm * g.t_mm) * 1e3;
    double Tv = mf_joule_steady_voltage(12, 0.5 * geoh, 0.0022 * geoh, 25, Heff, a.ambient_C);
    assert_close_abs(r->steady_C, Tv, 1e-6);
    assert_close_abs(r->T[r->n - 1], Tv, 0.01);
    /* energy: at steady state the power in equals the loss out */
    assert_close_rel(r->steady_power_W, Heff * (r->steady_C - a.ambient_C), 1e-6);
    /* the paper's operating point: about 60 mA at 12 V */
    assert_close_abs(r->steady_current_A, 0.060, 0.006);
    mf_heating_result_free(r);
}

/* Thinner samples cool faster (the paper's Figure 11). */
static void test_cooling_vs_thickness(void **s)
{
    (void)s;
    mf_materials m = mats();
    mf_actuator a;
    mf_actuator_default(&a);
    double prev = 0;
    for (double t = 0.5; t <= 3.0; t += 0.5) {
        mf_hinge_geom g = {10, 10, t, 0};
        mf_heating_options o = {MF_DRIVE_CURRENT, 0.2, 1e6, 3000, 0.25, 1};
        mf_heating_result *r = NULL;
        assert_int_equal(mf_heating_run(&m, &a, &g, &o, &r, NULL), MF_OK);
        assert_true(r->cooling_time_s > prev);
        /* one node: τ·ln((Tg − Ta)/1 K), to the output step */
        double C = m.density * 1e-4 * t * 1e-3 * m.c_cpla;
        double H = m.h * 2 * (1e-4 + 2 * 1e-2 * t * 1e-3);
        assert_close_abs(r->cooling_time_s, C / H * log(m.tg_C - a.ambient_C), 0.5);
        prev = r->cooling_time_s;
        mf_heating_result_free(r);
    }
}

int main(void)
{
    gsl_set_error_handler_off();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_section_closed_form),
        cmocka_unit_test(test_bending_physics),
        cmocka_unit_test(test_lock),
        cmocka_unit_test(test_heating_closed_form),
        cmocka_unit_test(test_cooling_vs_thickness),
    };
    return cmocka_run_group_tests_name("model", tests, NULL, NULL);
}
