/* The actuator model against physics a reader can check: closed-form
 * composite sections, moment balance, the heating steady state against the
 * closed forms of Eq. (2), bending localised at the heated hinges and
 * monotone in pressure, straight without pressure, locked angles kept. */
#include "harness.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_rng.h>

#include <gsl/gsl_randist.h>

#include "matfit/actuator.h"
#include "matfit/calibrate.h"
#include "matfit/constants.h"
#include "matfit/joule.h"
#include "matfit/ogden.h"
#include "synth.h"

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

/* The section against a hand computation of the same shapes, over random
 * geometries: with one modulus everywhere and the body fully continuous
 * the neutral axis is the centroid; the ribbed body counts with its share;
 * a stiff layer pulls the neutral axis into it. */
static void test_section_closed_form(void **s)
{
    (void)s;
    double pi = 3.14159265358979323846;
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 6061);
    for (int trial = 0; trial < 200; trial++) {
        mf_actuator a;
        mf_actuator_default(&a);
        a.sheet_width_mm = 12 + 16 * gsl_rng_uniform(rng);
        a.encap_below_mm = 0.5 + 3 * gsl_rng_uniform(rng);
        a.encap_above_mm = 0.5 + 3 * gsl_rng_uniform(rng);
        a.body_radius_mm = 6 + 8 * gsl_rng_uniform(rng);
        a.chamber_radius_mm = (0.3 + 0.6 * gsl_rng_uniform(rng)) * (a.body_radius_mm - 1);
        a.body_continuity = 0.02 + 0.98 * gsl_rng_uniform(rng);
        double t = 0.5 + 5 * gsl_rng_uniform(rng);
        double w = a.sheet_width_mm * (0.1 + 0.9 * gsl_rng_uniform(rng));
        double W = a.sheet_width_mm, b = a.encap_below_mm, m = a.encap_above_mm,
               R = a.body_radius_mm, r = a.chamber_radius_mm, f = 1.0;
        double y0 = b + t + m + f;
        /* sheet, CPLA + notches (one band), margin, floor, body, chamber */
        double A[6] = {W * b, W * t, W * m, W * f, pi * R * R / 2, -pi * r * r / 2};
        double y[6] = {b / 2, b + t / 2, b + t + m / 2, b + t + m + f / 2,
                       y0 + 4 * R / (3 * pi), y0 + 4 * r / (3 * pi)};
        double c[6] = {1, 1, 1, 1, a.body_continuity, a.body_continuity};
        double sa = 0, sy = 0;
        for (int i = 0; i < 6; i++) {
            sa += c[i] * A[i];
            sy += c[i] * A[i] * y[i];
        }
        mf_section sec;
        mf_section_props(&a, w, t, 1e6, 1e6, &sec);
        assert_close_rel(sec.y_na * 1e3, sy / sa, 1e-9);
        assert_close_rel(sec.EA, 1e6 * sa * 1e-6, 1e-9);
        /* the CPLA's share alone: E·w·t³/12 + E·w·t·d² about the axis */
        double Ec = 1e9 * (0.2 + gsl_rng_uniform(rng)), Es = 0.6e6;
        mf_section_props(&a, w, t, Ec, Es, &sec);
        double d = (b + t / 2) * 1e-3 - sec.y_na;
        assert_close_rel(sec.EI_cpla, Ec * (w * t * t * t / 12 * 1e-12 + w * t * 1e-6 * d * d),
                         1e-9);
        /* the bond's shear flow: the first moment about the axis of what
         * lies below the CPLA (the sheet) and above it (margin, floor,
         * body less its chamber), the larger of the two; with the CPLA's
         * band they sum to zero (the axis is the section's centroid in E) */
        double ym = sec.y_na * 1e3, Qb = Es * A[0] * (y[0] - ym), Qa = 0;
        for (int i = 2; i < 6; i++)
            Qa += Es * c[i] * A[i] * (y[i] - ym);
        double Qc = (Ec * w + Es * (W - w)) * t * (y[1] - ym);
        assert_close_rel(sec.Q_bond, fmax(fabs(Qb), fabs(Qa)) * 1e-9, 1e-9);
        assert_true(fabs(Qb + Qa + Qc) < 1e-9 * (fabs(Qb) + fabs(Qa) + fabs(Qc)));
        assert_close_rel(sec.w_bond, w * 1e-3, 1e-12);
        /* the silicone's farthest fibre: the sheet's bottom or the body's
         * crest */
        assert_close_rel(sec.c_sil * 1e3, fmax(ym, y0 + R - ym), 1e-9);
        /* parallel axis: EI about y = 0 equals EI_na + EA·y_na² */
        assert_close_rel(sec.EI, sec.EI_na + sec.EA * sec.y_na * sec.y_na, 1e-12);
        assert_close_rel(sec.EI_na, sec.EI_cpla + sec.EI_sil, 1e-9);
        /* a softer CPLA: lower rigidity, the neutral axis moves towards
         * the silicone's own centroid */
        mf_section soft, sil;
        mf_section_props(&a, w, t, Ec / 50, Es, &soft);
        mf_section_props(&a, w, t, 0, Es, &sil);
        assert_true(soft.EI_na < sec.EI_na);
        assert_true(fabs(soft.y_na - sil.y_na) < fabs(sec.y_na - sil.y_na));
        /* a CPLA far stiffer axially than all the silicone pulls the
         * neutral axis into the sheet */
        if (Ec * w * t * 1e-6 > 100 * sil.EA)
            assert_true(sec.y_na > b * 1e-3 && sec.y_na < (b + t) * 1e-3);
        /* a more continuous body is stiffer */
        mf_actuator a2 = a;
        a2.body_continuity = fmin(1, a.body_continuity * 1.5);
        mf_section stiffer;
        mf_section_props(&a2, w, t, Ec / 50, Es, &stiffer);
        assert_true(a2.body_continuity == a.body_continuity || stiffer.EI_na > soft.EI_na);
    }
    gsl_rng_free(rng);
}

static void test_bending_physics(void **s)
{
    (void)s;
    mf_materials m = mats();
    mf_actuator a;
    mf_actuator_default(&a);
    /* the hinge temperature from the heating model at 12 V */
    mf_bending_options o = {0, NAN, 12, {NAN, NAN, NAN}, 0, 0, 0};
    double Th = mf_hinge_temperature(&m, &a, &o);
    assert_true(Th > m.tg_C + 10 && Th < 90);
    double psi = 6894.757293168361;
    mf_bending_row r0, rh, rn, ra;
    assert_int_equal(mf_bending_predict(&m, &a, &o, 0, 7, &r0, NULL), MF_OK);
    for (int h = 0; h < MF_HINGES; h++)
        assert_close_abs(r0.joint_deg[h], 0, 1e-12); /* no pressure: straight */
    assert_close_abs(r0.tip_y_mm, 0, 1e-9);
    assert_close_rel(r0.tip_x_mm, a.length_mm, 1e-9);
    /* localised: the heated hinge bends many times more than its glassy
     * neighbours, which bend alike */
    assert_int_equal(mf_bending_predict(&m, &a, &o, 24 * psi, 2, &rh, NULL), MF_OK);
    assert_true(rh.joint_deg[1] > 10 * rh.joint_deg[0]);
    assert_true(rh.joint_deg[1] > 10 * rh.joint_deg[2]);
    assert_close_rel(rh.joint_deg[0], rh.joint_deg[2], 1e-9);
    /* straight when nothing is heated, at every pressure of the paper: no
     * joint turns by 1°, and the tip turns by less than a tenth of what it
     * does with every hinge heated */
    static const double ps[7] = {4, 8, 12, 16, 18, 20, 24};
    for (int k = 0; k < 7; k++) {
        assert_int_equal(mf_bending_predict(&m, &a, &o, ps[k] * psi, 0, &rn, NULL), MF_OK);
        assert_int_equal(mf_bending_predict(&m, &a, &o, ps[k] * psi, 7, &ra, NULL), MF_OK);
        for (int h = 0; h < MF_HINGES; h++)
            assert_true(rn.joint_deg[h] > 0 && rn.joint_deg[h] < 1.0);
        assert_true(rn.tip_angle_deg < 0.1 * ra.tip_angle_deg);
        assert_true(rn.tip_x_mm > 0.99 * a.length_mm);
    }
    /* per-hinge temperatures: hinge 2 at the heated temperature and the
     * others at ambient is the activated set {2}; a warmer neighbour bends
     * more than a cold one */
    mf_bending_options each = {0, NAN, 12, {a.ambient_C, Th, a.ambient_C}, 1, 0, 0};
    mf_bending_row re;
    assert_int_equal(mf_bending_predict(&m, &a, &each, 24 * psi, 0, &re, NULL), MF_OK);
    for (int h = 0; h < MF_HINGES; h++)
        assert_close_rel(re.joint_deg[h], rh.joint_deg[h], 1e-12);
    each.hinge_T_each[0] = 50.0;
    assert_int_equal(mf_bending_predict(&m, &a, &each, 24 * psi, 0, &re, NULL), MF_OK);
    assert_true(re.joint_deg[0] > rh.joint_deg[0]);
    assert_close_rel(re.joint_deg[2], rh.joint_deg[2], 1e-12);
    /* monotone in pressure, and (linear model) proportional to it */
    double prev = -1;
    mf_bending_row r4;
    assert_int_equal(mf_bending_predict(&m, &a, &o, 4 * psi, 7, &r4, NULL), MF_OK);
    for (int p = 0; p <= 24; p += 4) {
        mf_bending_row r;
        assert_int_equal(mf_bending_predict(&m, &a, &o, p * psi, 7, &r, NULL), MF_OK);
        assert_true(r.joint_deg[0] > prev);
        assert_close_rel(r.joint_deg[0], r4.joint_deg[0] * p / 4.0, 1e-9);
        prev = r.joint_deg[0];
    }
    /* moment balance by hand: κ·EI_na = F·(y_ch − y_na) for the heated
     * neck, F = p·A_ch·fraction with A_ch = πr²/2 at y_ch, its centroid */
    {
        double Ec;
        assert_int_equal(mf_quantity_eval(&m.E, Th, &Ec, NULL), MF_OK);
        mf_section sec;
        mf_section_props(&a, a.hinge_width_mm, a.hinge_thickness_mm, Ec, 3 * m.mu0, &sec);
        double pi = 3.14159265358979323846, r = a.chamber_radius_mm * 1e-3;
        double ych = (a.encap_below_mm + a.hinge_thickness_mm + a.encap_above_mm + 1) * 1e-3 +
                     4 * r / (3 * pi);
        double F = 24 * psi * pi * r * r / 2 * a.chamber_fraction;
        double kappa = F * (ych - sec.y_na) / sec.EI_na;
        assert_close_rel(rh.joint_deg[1], kappa * a.hinge_length_mm * 1e-3 * 180 / pi, 1e-9);
    }
    /* the nonlinear balance agrees with the linear one at small pressure
     * (where the Ogden silicone is linear) */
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
    mf_bending_options o = {0, NAN, 12, {NAN, NAN, NAN}, 0, 0, 0};
    mf_lock_result r;
    assert_int_equal(mf_lock_predict(&m, &a, &o, 24 * 6894.757, 7, &r, NULL), MF_OK);
    for (int h = 0; h < MF_HINGES; h++) {
        /* the glassy CPLA keeps nearly all of the angle against the soft
         * ribbed body (the paper: a small difference in shape between the
         * active and the passive state) */
        assert_true(r.locked_deg[h] > 0.9 * r.active_deg[h]);
        assert_true(r.locked_deg[h] <= r.active_deg[h]);
    }
    assert_true(r.rotation_g[0] > 0 && isfinite(r.rotation_g[0]));
    /* a larger tolerance holds a proportionally larger payload */
    mf_lock_result r2;
    a.lock_tolerance_deg = 2;
    assert_int_equal(mf_lock_predict(&m, &a, &o, 24 * 6894.757, 7, &r2, NULL), MF_OK);
    assert_close_rel(r2.rotation_g[0], 2 * r.rotation_g[0], 1e-9);
    /* without a strength in the file, no strength criterion */
    assert_true(isnan(r.strength_g[0]) && isnan(r.strength_g[1]));
    /* with one: evaluated for the glassy (passive) hinges, not the heated
     * (active, rubbery) ones; its load grows faster than the strength (the
     * stress a hinge already carries is taken off first) */
    m.has_strength = 1;
    m.strength = m.E;
    m.strength.fn = (mf_function){.form = "constant", .npar = 1, .value = {20e6},
                                  .range = {20, 90}};
    mf_lock_result rs, rs2;
    assert_int_equal(mf_lock_predict(&m, &a, &o, 24 * 6894.757, 7, &rs, NULL), MF_OK);
    assert_true(rs.strength_g[0] > 0 && isfinite(rs.strength_g[0]));
    assert_true(isnan(rs.strength_g[1]));
    m.strength.fn.value[0] = 40e6;
    assert_int_equal(mf_lock_predict(&m, &a, &o, 24 * 6894.757, 7, &rs2, NULL), MF_OK);
    assert_true(rs2.strength_g[0] >= 2 * rs.strength_g[0] - 1e-9);
    const char *crit;
    double g = mf_lock_payload(&rs, 0, NULL, &crit);
    assert_true(g == fmin(rs.rotation_g[0], rs.strength_g[0]));
    assert_string_equal(crit, rs.strength_g[0] < rs.rotation_g[0] ? "hinge_strength"
                                                                  : "hinge_rotation");
}

/* The payload's silicone and bond criteria: not evaluated without their
 * strengths; the bond's load proportional to its strength and, the tip
 * load's shear being the same along the finger, the same at any pressure
 * in the passive state; the silicone's falls with its stretch at break,
 * to zero where the strain it already carries reaches it, and the stretch
 * the Ogden curve reaches the strength at gives the load the strength
 * gives; the governing load is the lowest of the four. */
static void test_lock_silicone_bond(void **s)
{
    (void)s;
    mf_materials m = mats();
    m.ogden_N = 1;
    m.ogden_mu[0] = 2 * m.mu0 / 2.5;
    m.ogden_alpha[0] = 2.5;
    mf_actuator a;
    mf_actuator_default(&a);
    mf_bending_options o = {0, NAN, 12, {NAN, NAN, NAN}, 0, 0, 0};
    double p = 24 * 6894.757;
    mf_lock_result r0, r1, r2;
    assert_int_equal(mf_lock_predict(&m, &a, &o, p, 7, &r0, NULL), MF_OK);
    for (int st = 0; st < 2; st++)
        assert_true(isnan(r0.silicone_g[st]) && isnan(r0.bond_g[st]));
    m.bond_strength = 0.3e6;
    assert_int_equal(mf_lock_predict(&m, &a, &o, p, 7, &r1, NULL), MF_OK);
    m.bond_strength = 0.6e6;
    assert_int_equal(mf_lock_predict(&m, &a, &o, p, 7, &r2, NULL), MF_OK);
    for (int st = 0; st < 2; st++) {
        assert_true(r1.bond_g[st] > 0 && isfinite(r1.bond_g[st]));
        assert_close_rel(r2.bond_g[st], 2 * r1.bond_g[st], 1e-12);
    }
    mf_lock_result r12;
    assert_int_equal(mf_lock_predict(&m, &a, &o, p / 2, 7, &r12, NULL), MF_OK);
    assert_close_rel(r12.bond_g[0], r2.bond_g[0], 1e-12);
    /* the silicone: by its stretch at break */
    double prev = HUGE_VAL;
    for (double lb = 8; lb > 1.0001; lb = 1 + (lb - 1) / 2) {
        m.sil_break_stretch = lb;
        mf_lock_result rs;
        assert_int_equal(mf_lock_predict(&m, &a, &o, p, 7, &rs, NULL), MF_OK);
        assert_true(rs.silicone_g[1] <= prev);
        assert_true(rs.silicone_g[1] >= 0);
        prev = rs.silicone_g[1];
        const char *crit;
        double g = mf_lock_payload(&rs, 1, NULL, &crit);
        double lowest = fmin(fmin(rs.rotation_g[1], rs.silicone_g[1]), rs.bond_g[1]);
        if (isfinite(rs.strength_g[1]))
            lowest = fmin(lowest, rs.strength_g[1]);
        assert_true(g == lowest);
    }
    assert_true(prev == 0); /* a break strain under what it carries already */
    /* by its strength through the Ogden curve: the same as its stretch */
    m.sil_break_stretch = NAN;
    m.sil_strength = mf_ogden_stress(MF_UNIAXIAL, 1, m.ogden_mu, m.ogden_alpha, 3.2);
    mf_lock_result rsig, rlam;
    assert_int_equal(mf_lock_predict(&m, &a, &o, p, 7, &rsig, NULL), MF_OK);
    m.sil_break_stretch = 3.2;
    assert_int_equal(mf_lock_predict(&m, &a, &o, p, 7, &rlam, NULL), MF_OK);
    for (int st = 0; st < 2; st++)
        assert_close_rel(rsig.silicone_g[st], rlam.silicone_g[st], 1e-9);
    /* the object's drop: none stated, none evaluated, the rotation the
     * opening criterion; stated, its load proportional to the object's
     * size (the finger linear), lower for the soft active finger, and the
     * opening criterion in the rotation's place */
    assert_true(isnan(rlam.drop_g[0]) && isnan(rlam.drop_g[1]));
    mf_lock_result d1, d2;
    a.object_mm = 20;
    assert_int_equal(mf_lock_predict(&m, &a, &o, p, 7, &d1, NULL), MF_OK);
    a.object_mm = 60;
    assert_int_equal(mf_lock_predict(&m, &a, &o, p, 7, &d2, NULL), MF_OK);
    for (int st = 0; st < 2; st++) {
        assert_true(d1.drop_g[st] > 0 && isfinite(d1.drop_g[st]));
        assert_close_rel(d2.drop_g[st], 3 * d1.drop_g[st], 1e-12);
    }
    assert_true(d1.drop_g[1] < d1.drop_g[0]);
    /* a straight finger (no pressure, no hinge heated): the tip's move is
     * the cantilever's, ∫(L − x)²/EI dx over the segments, within the
     * midpoint rule's error */
    mf_lock_result dz;
    a.object_mm = 30;
    assert_int_equal(mf_lock_predict(&m, &a, &o, 0, 0, &dz, NULL), MF_OK);
    double Eg, L = a.length_mm * 1e-3, comp = 0, x0 = 0;
    assert_int_equal(mf_quantity_eval(&m.E, a.ambient_C, &Eg, NULL), MF_OK);
    for (int h = 0; h <= MF_HINGES; h++) {
        double hs = h < MF_HINGES ? (a.hinge_pos_mm[h] - a.hinge_length_mm / 2) * 1e-3 : L;
        mf_section sec;
        mf_section_props(&a, a.sheet_width_mm, a.sheet_thickness_mm, Eg, 3 * m.mu0, &sec);
        comp += (pow(L - x0, 3) - pow(L - hs, 3)) / 3 / sec.EI_na; /* the stretch */
        if (h == MF_HINGES)
            break;
        double he = hs + a.hinge_length_mm * 1e-3;
        mf_section_props(&a, a.hinge_width_mm, a.hinge_thickness_mm, Eg, 3 * m.mu0, &sec);
        comp += (pow(L - hs, 3) - pow(L - he, 3)) / 3 / sec.EI_na; /* the hinge */
        x0 = he;
    }
    assert_close_rel(dz.drop_g[0], 15e-3 / comp * 1e3 / 9.80665, 0.005);
    const char *crit;
    for (int st = 0; st < 2; st++) {
        double g = mf_lock_payload(&d2, st, NULL, &crit);
        double want = d2.drop_g[st];
        const double f[3] = {d2.strength_g[st], d2.silicone_g[st], d2.bond_g[st]};
        for (int c = 0; c < 3; c++)
            if (isfinite(f[c]))
                want = fmin(want, f[c]);
        assert_true(g == want);
        assert_true(strcmp(crit, "hinge_rotation") != 0);
    }
}

/* Locking by physics: the share a hinge holds is the fixity
 * 1 - E(T)/E(ambient) of the temperature it was bent at; a hinge that
 * never softened springs back; the fixity rises with the temperature;
 * the time to lock is the cooling to where E is back to 90 %. */
static void test_lock_physics(void **s)
{
    (void)s;
    mf_materials m = mats();
    mf_actuator a;
    mf_actuator_default(&a);
    double Ea, prev = -1;
    assert_int_equal(mf_quantity_eval(&m.E, a.ambient_C, &Ea, NULL), MF_OK);
    /* hinge 1 heated to T, the others cold, T from glassy to rubbery */
    for (double T = a.ambient_C; T <= 90; T += 8) {
        mf_bending_options o = {0, T, 12, {NAN, NAN, NAN}, 0, 0, 0};
        mf_lock_result r;
        assert_int_equal(mf_lock_predict(&m, &a, &o, 24 * 6894.757, 1, &r, NULL), MF_OK);
        double ET;
        assert_int_equal(mf_quantity_eval(&m.E, T, &ET, NULL), MF_OK);
        assert_close_abs(r.fixity[0], 1 - ET / Ea, 1e-12);
        assert_close_abs(r.temperature_C[0], T, 1e-12);
        assert_true(r.fixity[0] >= prev - 1e-12);
        prev = r.fixity[0];
        assert_close_abs(r.fixed_deg[0], r.fixity[0] * r.active_deg[0], 1e-12);
        assert_true(r.locked_deg[0] <= r.fixed_deg[0] + 1e-12);
        assert_close_abs(r.recovered_deg[0], r.active_deg[0] - r.locked_deg[0], 1e-12);
        /* the cold hinges were bent glassy: they spring back entirely */
        assert_close_abs(r.fixity[1], 0, 1e-12);
        assert_close_abs(r.locked_deg[1], 0, 1e-12);
    }
    assert_true(prev > 0.9); /* bent rubbery, it keeps its shape */
    /* the time to lock: after a steady state at 12 V, until E(T) = 0.9 E(ambient) */
    mf_bending_options o = {0, NAN, 12, {NAN, NAN, NAN}, 0, 0, 0};
    double t, T90, E90;
    assert_int_equal(mf_lock_time(&m, &a, &o, &t, &T90, NULL), MF_OK);
    assert_int_equal(mf_quantity_eval(&m.E, T90, &E90, NULL), MF_OK);
    assert_close_rel(E90, 0.9 * Ea, 1e-9);
    assert_true(t > 0 && t < 1800);
    /* a lower drive that never softens the hinge does not lock it */
    mf_bending_options weak = {0, NAN, 3, {NAN, NAN, NAN}, 0, 0, 0};
    mf_error e = {0};
    assert_int_equal(mf_lock_time(&m, &a, &weak, &t, &T90, &e), MF_EDOMAIN);
    assert_non_null(strstr(e.msg, "never softens"));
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
    /* the surface node at the closed form of the series path */
    assert_close_rel(r->steady_surface_C - a.ambient_C,
                     (r->steady_C - a.ambient_C) / (1 / r->G12 + 1 / r->H2) / r->H2, 1e-9);
    /* the paper's operating point: about 60 mA at 12 V, and the surface
     * over the hinge near the CPLA's Tg (58 °C by the paper's IR gun) */
    assert_close_abs(r->steady_current_A, 0.060, 0.006);
    assert_close_abs(r->steady_surface_C, 58, 6);
    assert_true(r->steady_C > r->steady_surface_C + 10);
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

/* Hinge sets as options and recordings write them, both ways. */
static void test_hinge_sets(void **s)
{
    (void)s;
    unsigned m = 99;
    assert_int_equal(mf_hinge_set_parse("13", 2, &m), MF_OK);
    assert_int_equal(m, 5u);
    assert_int_equal(mf_hinge_set_parse("none", 4, &m), MF_OK);
    assert_int_equal(m, 0u);
    /* any hinge 1-9 (the geometry says which it has: the prediction
     * refuses a hinge it lacks) */
    assert_int_equal(mf_hinge_set_parse("14", 2, &m), MF_OK);
    assert_int_equal(m, 9u);
    assert_int_equal(mf_hinge_set_parse("10", 2, &m), MF_EINPUT); /* no hinge 0 */
    assert_int_equal(mf_hinge_set_parse("1a", 2, &m), MF_EINPUT);
    assert_int_equal(mf_hinge_set_parse("", 0, &m), MF_EINPUT);
    assert_int_equal(mf_hinge_set_from_number(123, &m), MF_OK);
    assert_int_equal(m, 7u);
    assert_int_equal(mf_hinge_set_from_number(0, &m), MF_OK);
    assert_int_equal(m, 0u);
    assert_int_equal(mf_hinge_set_from_number(4, &m), MF_OK); /* a recording's: compare.c
                                                                 * holds it to three */
    assert_int_equal(m, 8u);
    assert_int_equal(mf_hinge_set_from_number(10, &m), MF_EINPUT);
    assert_int_equal(mf_hinge_set_from_number(1.5, &m), MF_EINPUT);
    assert_int_equal(mf_hinge_set_from_number(-1, &m), MF_EINPUT);
    char b[MF_HINGES_MAX + 2];
    mf_hinge_set_name(6u, b);
    assert_string_equal(b, "23");
    mf_hinge_set_name(0, b);
    assert_string_equal(b, "none");
}

/* A dataset from text written by fill (in memory). */
static mf_dataset *written(void (*fill)(FILE *, void *), void *ctx)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *fp = open_memstream(&buf, &len);
    fill(fp, ctx);
    fclose(fp);
    mf_dataset *ds = NULL;
    mf_error err = {0};
    assert_int_equal(mf_dataset_read_mem("cal.csv", buf, len, 0, &ds, &err), MF_OK);
    free(buf);
    return ds;
}

struct cal_truth {
    mf_actuator a;
    mf_materials m;
    gsl_rng *r;
};

static void fill_heating(FILE *fp, void *ctx)
{
    struct cal_truth *t = ctx;
    /* the bundled model's own network: no sheet node, the IR on the node */
    synth_actuator_heating(fp, &t->a, &t->m, 12.0, 0, 1.0, 0.1, 1e-4, t->r);
}

static void fill_bending(FILE *fp, void *ctx)
{
    struct cal_truth *t = ctx;
    fprintf(fp, "# test = bending\n# drive = 12 V\n"
                "pressure_psi,active,joint1_deg,joint2_deg,joint3_deg\n");
    static const unsigned sets[3] = {1, 2, 7};
    static const int names[3] = {1, 2, 123};
    mf_bending_options o = {0, NAN, 12, {NAN, NAN, NAN}, 0, 0, 0};
    o.hinge_T_C = mf_hinge_temperature(&t->m, &t->a, &o);
    for (int s = 0; s < 3; s++)
        for (int k = 1; k <= 6; k++) {
            mf_bending_row row;
            assert_int_equal(mf_bending_predict(&t->m, &t->a, &o, 4.0 * k * MF_PA_PER_PSI,
                                                sets[s], &row, NULL),
                             MF_OK);
            fprintf(fp, "%d,%d", 4 * k, names[s]);
            for (int h = 0; h < MF_HINGES; h++)
                fprintf(fp, ",%.4f", row.joint_deg[h] + gsl_ran_gaussian(t->r, 0.2));
            fputc('\n', fp);
        }
}

/* matfit calibrate's fits recover what made the recordings, over random
 * actuators, where the recordings are the bundled model's own physics (the
 * concealed physics of datasets/actuator/ is what validation is for): the
 * neck's width and the CPLA's conductivity from the heating within 3
 * standard errors (or 1 %), the body's continuity from one hinge set, and
 * the other sets then predicted to the recording's noise. */
static void test_calibrate_recovers(void **s)
{
    (void)s;
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(r, 31337);
    for (int trial = 0; trial < 4; trial++) {
        struct cal_truth t = {.m = mats(), .r = r};
        mf_actuator_default(&t.a);
        t.a.hinge_width_mm = gsl_ran_flat(r, 4, 9);
        t.m.k_cpla = t.a.cpla_k = gsl_ran_flat(r, 0.2, 0.9);
        t.a.body_continuity = gsl_ran_flat(r, 0.05, 0.4);
        mf_dataset *hd = written(fill_heating, &t), *bd = written(fill_bending, &t);
        mf_actuator a;
        mf_actuator_default(&a);
        mf_materials m = mats(); /* the conductivity starts at 0.3 */
        mf_calibration c;
        mf_error err = {0};
        int rc = mf_calibrate(&m, 1, &a, hd, bd, 1, &c, &err);
        if (rc != MF_OK)
            print_error("trial %d: %s\n", trial, err.msg);
        assert_int_equal(rc, MF_OK);
        assert_int_equal(c.npar, 3);
        const double truth[3] = {t.a.hinge_width_mm, t.a.cpla_k, t.a.body_continuity};
        for (int j = 0; j < 3; j++) {
            print_message("trial %d: %s %.4g +/- %.2g (truth %.4g)\n", trial, c.par[j].key,
                          c.par[j].value, c.par[j].se, truth[j]);
            assert_true(c.par[j].se > 0);
            assert_true(fabs(c.par[j].value - truth[j]) <=
                        fmax(3 * c.par[j].se, 0.01 * truth[j]));
        }
        assert_close_rel(a.hinge_width_mm, truth[0], 0.01);
        assert_true(c.heat_rms_C < 1.5 * c.heat_noise_C);
        assert_true(c.warn[0] == '\0'); /* the model's own physics: no lack of fit */
        assert_int_equal(c.nval, 2);
        for (size_t k = 0; k < c.nval; k++)
            assert_true(c.val[k].rms_deg < 0.3); /* the 0.2 deg noise */
        mf_dataset_free(hd);
        mf_dataset_free(bd);
    }
    gsl_rng_free(r);
}

int main(void)
{
    gsl_set_error_handler_off();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_section_closed_form),
        cmocka_unit_test(test_bending_physics),
        cmocka_unit_test(test_lock),
        cmocka_unit_test(test_lock_silicone_bond),
        cmocka_unit_test(test_lock_physics),
        cmocka_unit_test(test_heating_closed_form),
        cmocka_unit_test(test_cooling_vs_thickness),
        cmocka_unit_test(test_hinge_sets),
        cmocka_unit_test(test_calibrate_recovers),
    };
    return cmocka_run_group_tests_name("model", tests, NULL, NULL);
}
