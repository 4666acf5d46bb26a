/* Actuator bending, locking and payload (include/matfit/actuator.h).
 *
 * Section (y upward from the bottom of the encapsulation, m):
 *   silicone sheet [0, b]; CPLA [b, b+t], w wide (the neck at a hinge),
 *   with silicone filling the notches beside it; silicone margin
 *   [b+t, b+t+m]; the chamber floor, a continuous silicone layer
 *   [y₀, y₀+f] (y₀ = b+t+m; the paper's thin layer "covering the hollow
 *   chambers"); then the ribbed half-disc body of radius R, flat side at
 *   y₀+f, hollowed by the half-disc chamber of radius r.  All layers are as
 *   wide as the sheet.  The body above the floor is a row of chambers with
 *   gaps between them (the paper's "topographical features"): only the
 *   share body_continuity of it carries axial strain along the length.
 * Composite beam: EA = ΣEᵢAᵢ, ES = ΣEᵢAᵢȳᵢ, EI = ΣEᵢ(Iᵢ + Aᵢȳᵢ²);
 * neutral axis y_na = ES/EA, EI_na = EI − EA·y_na².  The pressure p on the
 * chamber's end walls is an axial force F = p·A_ch at the chamber centroid,
 * so the curvature is κ = F·(y_ch − y_na)/EI_na (linear), or the solution of
 * the section's force and moment balance with the silicone's Ogden stress
 * (nonlinear).  A joint's angle is κ over the hinge length. */
#include "matfit/actuator.h"
#include "matfit/constants.h"

#include <assert.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "matfit/ogden.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif


enum { SIL, CPLA, RIBBED };

struct part {
    double A, ybar, Iown; /* area, centroid, own second moment */
    int mat;
    double y0, y1;        /* its extent, bottom to top */
};

/* The parts of the section; returns their count. */
static int parts(const mf_actuator *a, double w_cpla, double t_cpla,
                 struct part *p, double *y_ch, double *A_ch)
{
    double W = a->sheet_width_mm * 1e-3, b = a->encap_below_mm * 1e-3,
           m = a->encap_above_mm * 1e-3, t = t_cpla * 1e-3, w = w_cpla * 1e-3,
           R = a->body_radius_mm * 1e-3, r = a->chamber_radius_mm * 1e-3,
           floor_m = a->chamber_floor_mm * 1e-3;
    int k = 0;
    p[k++] = (struct part){W * b, b / 2, W * b * b * b / 12, SIL, 0, b};
    p[k++] = (struct part){w * t, b + t / 2, w * t * t * t / 12, CPLA, b, b + t};
    if (W > w) /* the silicone in the notches */
        p[k++] = (struct part){(W - w) * t, b + t / 2, (W - w) * t * t * t / 12, SIL, b, b + t};
    p[k++] = (struct part){W * m, b + t + m / 2, W * m * m * m / 12, SIL, b + t, b + t + m};
    double y0 = b + t + m;
    p[k++] = (struct part){W * floor_m, y0 + floor_m / 2, W * floor_m * floor_m * floor_m / 12,
                           SIL, y0, y0 + floor_m};
    /* half-discs: area πR²/2, centroid 4R/(3π) above the flat side, own
     * second moment (π/8 − 8/(9π))R⁴ */
    double yb = y0 + floor_m;
    double Ab = M_PI * R * R / 2, cb = 4 * R / (3 * M_PI);
    double Ib = (M_PI / 8 - 8 / (9 * M_PI)) * R * R * R * R;
    double Ac = M_PI * r * r / 2, cc = 4 * r / (3 * M_PI);
    double Ic = (M_PI / 8 - 8 / (9 * M_PI)) * r * r * r * r;
    p[k++] = (struct part){Ab, yb + cb, Ib, RIBBED, yb, yb + R};
    p[k++] = (struct part){-Ac, yb + cc, -Ic, RIBBED, yb, yb + r}; /* the chamber */
    *y_ch = yb + cc;
    *A_ch = Ac;
    return k;
}

static double part_E(const mf_actuator *a, int mat, double E_cpla, double E_sil)
{
    return mat == CPLA ? E_cpla : mat == RIBBED ? a->body_continuity * E_sil : E_sil;
}

void mf_section_props(const mf_actuator *a, double w_cpla_mm, double t_cpla_mm,
                      double E_cpla, double E_sil, mf_section *s)
{
    struct part p[8];
    double ych, Ach;
    int k = parts(a, w_cpla_mm, t_cpla_mm, p, &ych, &Ach);
    memset(s, 0, sizeof *s);
    for (int i = 0; i < k; i++) {
        double E = part_E(a, p[i].mat, E_cpla, E_sil);
        s->EA += E * p[i].A;
        s->ES += E * p[i].A * p[i].ybar;
        s->EI += E * (p[i].Iown + p[i].A * p[i].ybar * p[i].ybar);
    }
    s->y_na = s->ES / s->EA;
    s->EI_na = s->EI - s->EA * s->y_na * s->y_na;
    double Qb = 0, Qa = 0, yc0 = p[1].y0, yc1 = p[1].y1;
    assert(p[1].mat == CPLA);
    for (int i = 0; i < k; i++) {
        double E = part_E(a, p[i].mat, E_cpla, E_sil);
        double d = p[i].ybar - s->y_na;
        double c = E * (p[i].Iown + p[i].A * d * d);
        if (p[i].mat == CPLA) {
            s->EI_cpla += c;
            /* its farthest fibre: the part is a rectangle, t² = 12·I/A */
            double h = sqrt(12 * p[i].Iown / p[i].A);
            s->c_cpla = fmax(s->c_cpla, fabs(d) + h / 2);
        } else {
            s->EI_sil += c;
            if (p[i].A > 0) /* a solid part (the chamber is a hole in one) */
                s->c_sil = fmax(s->c_sil, fmax(fabs(p[i].y0 - s->y_na),
                                               fabs(p[i].y1 - s->y_na)));
        }
        /* the first moment, about the neutral axis, of what lies beyond
         * each face of the CPLA (Jourawski's shear flow at the bond) */
        if (p[i].y1 <= yc0 + 1e-15)
            Qb += E * p[i].A * d;
        else if (p[i].y0 >= yc1 - 1e-15)
            Qa += E * p[i].A * d;
    }
    s->Q_bond = fmax(fabs(Qb), fabs(Qa));
    s->w_bond = w_cpla_mm * 1e-3;
}

/* The pressure's force and its line of action. */
static void pressure_load(const mf_actuator *a, double t_mm, double p,
                          double *F, double *y)
{
    struct part parts_[8];
    double A;
    parts(a, a->sheet_width_mm, t_mm, parts_, y, &A);
    *F = p * A * a->chamber_fraction;
}

/* The axial strain the pressure's resultant gives the section, ε₀ = F/EA
 * (the silicone's farthest fibre carries it beside its bending strain). */
static double pressure_strain(const mf_actuator *a, double t_mm, double p, const mf_section *sec)
{
    double F, yF;
    pressure_load(a, t_mm, p, &F, &yF);
    return F / sec->EA;
}

/* Widths of CPLA and of (effective) silicone at height y, for the strip
 * integration of the nonlinear balance: the ribbed body counts with its
 * continuous share. */
static void width_at(const mf_actuator *a, double w_mm, double t_mm, double y,
                     double *w_cpla, double *w_sil)
{
    double W = a->sheet_width_mm * 1e-3, b = a->encap_below_mm * 1e-3,
           m = a->encap_above_mm * 1e-3, t = t_mm * 1e-3, w = w_mm * 1e-3,
           R = a->body_radius_mm * 1e-3, r = a->chamber_radius_mm * 1e-3,
           floor_m = a->chamber_floor_mm * 1e-3;
    *w_cpla = 0;
    if (y >= b && y < b + t) {
        *w_cpla = w;
        *w_sil = W - w;
        return;
    }
    double yb = b + t + m + floor_m;
    if (y < yb) {
        *w_sil = W;
        return;
    }
    double u = y - yb;
    double wb = u < R ? 2 * sqrt(R * R - u * u) : 0;
    if (u < r)
        wb -= 2 * sqrt(r * r - u * u);
    *w_sil = wb > 0 ? a->body_continuity * wb : 0;
}

struct nl {
    const mf_actuator *a;
    const mf_materials *m;
    double w_mm, t_mm, Ec, F, yF;
};

/* Axial force and moment (about y = 0) of the strain field ε0 + κy. */
static void nl_resultants(const struct nl *s, double e0, double k, double *N,
                          double *M)
{
    double top = (s->a->encap_below_mm + s->t_mm + s->a->encap_above_mm +
                  s->a->body_radius_mm + s->a->chamber_floor_mm) * 1e-3;
    int steps = 600;
    double dy = top / steps;
    *N = *M = 0;
    for (int i = 0; i < steps; i++) {
        double y = (i + 0.5) * dy;
        double wc, ws;
        width_at(s->a, s->w_mm, s->t_mm, y, &wc, &ws);
        double e = e0 + k * y, sig;
        if (s->m->ogden_N > 0)
            sig = mf_ogden_stress(MF_UNIAXIAL, s->m->ogden_N, s->m->ogden_mu,
                                  s->m->ogden_alpha, 1 + e);
        else
            sig = 3 * s->m->mu0 * e;
        double f = (sig * ws + s->Ec * e * wc) * dy;
        *N += f;
        *M += f * y;
    }
}

/* Curvature of one segment. */
/* Why a segment's curvature could not be found (curvature's return). */
enum { CURV_OK = 0, CURV_E, CURV_NONLINEAR };

/* A segment's curvature into *kappa under the pressure p: CURV_OK;
 * CURV_E when E(T) cannot be evaluated at T; CURV_NONLINEAR when the
 * section's Ogden equilibrium (--nonlinear) is not found (Newton did not
 * converge, or left finite numbers): never a curvature that did not
 * converge, which was returned as if it had. */
static int curvature(const mf_materials *m, const mf_actuator *a,
                     const mf_bending_options *o, double w_mm, double t_mm, double T, double p,
                     double *kappa, double *stretch)
{
    double Ec;
    if (mf_quantity_eval(&m->E, T, &Ec, NULL) != MF_OK || !isfinite(Ec))
        return CURV_E;
    double F, yF;
    pressure_load(a, t_mm, p, &F, &yF);
    mf_section s;
    mf_section_props(a, w_mm, t_mm, Ec, 3 * m->mu0, &s);
    double k_lin = F * (yF - s.y_na) / s.EI_na;
    *kappa = k_lin;
    /* the silicone's farthest fibre on the linear section, |ε₀| + c_s·|κ|:
     * its stretch for the prediction's Drucker and burst checks */
    double e_axial = fabs(F / s.EA), c_sil = s.c_sil; /* ε₀ = F/EA */
    *stretch = 1 + e_axial + c_sil * fabs(k_lin);
    if (!o || !o->nonlinear || p == 0)
        return isfinite(k_lin) ? CURV_OK : CURV_E;
    /* Newton on (ε0, κ): N = F, M = F·yF; from the linear solution */
    struct nl st = {a, m, w_mm, t_mm, Ec, F, yF};
    double e0 = F / s.EA - k_lin * s.y_na, k = k_lin;
    int converged = 0;
    for (int it = 0; it < 50 && !converged; it++) {
        double N, M, N1, M1, N2, M2;
        nl_resultants(&st, e0, k, &N, &M);
        double fN = N - F, fM = M - F * yF;
        double he = 1e-7, hk = 1e-4 * (fabs(k) + 1e-3);
        nl_resultants(&st, e0 + he, k, &N1, &M1);
        nl_resultants(&st, e0, k + hk, &N2, &M2);
        double a11 = (N1 - N) / he, a12 = (N2 - N) / hk;
        double a21 = (M1 - M) / he, a22 = (M2 - M) / hk;
        double det = a11 * a22 - a12 * a21;
        if (det == 0 || !isfinite(det))
            break;
        double de = (fN * a22 - fM * a12) / det, dk = (a11 * fM - a21 * fN) / det;
        e0 -= de;
        k -= dk;
        if (!isfinite(k) || !isfinite(e0))
            break;
        converged = fabs(dk) < 1e-10 * (fabs(k) + 1e-6) && fabs(de) < 1e-12;
    }
    if (!converged)
        return CURV_NONLINEAR;
    *kappa = k;
    *stretch = 1 + e_axial + c_sil * fabs(k);
    return CURV_OK;
}

double mf_hinge_temperature(const mf_materials *m, const mf_actuator *a,
                            const mf_bending_options *o)
{
    if (o && isfinite(o->hinge_T_C))
        return o->hinge_T_C;
    mf_hinge_geom g;
    mf_hinge_of_actuator(a, &g);
    mf_heating_options ho = {MF_DRIVE_VOLTAGE, o && o->drive_V > 0 ? o->drive_V : 12.0,
                             1.0, 1.0, 1.0, 0};
    if (o && o->drive_A > 0) {
        ho.drive = MF_DRIVE_CURRENT;
        ho.value = o->drive_A;
    }
    mf_heating_result *hr = NULL;
    if (mf_heating_run(m, a, &g, &ho, &hr, NULL) != MF_OK)
        return NAN;
    double T = hr->steady_C;
    mf_heating_result_free(hr);
    return T;
}

/* Segments along the actuator: rigid stretches and the three hinges. */
/* The steps a segment's arc is integrated in, and the shape's points it
 * keeps of them (one at the base, then SHAPE_PTS per segment: every other
 * step). */
#define SHAPE_SUB 8
#define SHAPE_PTS (SHAPE_SUB / 2)

struct seg {
    double len, w_mm, t_mm;
    int hinge; /* 0 for rigid, else 1..nhinges */
};

static int segments(const mf_actuator *a, struct seg *s)
{
    int k = 0;
    double x = 0, hl = a->hinge_length_mm;
    assert(a->nhinges >= 1 && a->nhinges <= MF_HINGES_MAX);
    for (int h = 0; h < a->nhinges; h++) {
        double start = a->hinge_pos_mm[h] - hl / 2;
        if (start > x)
            s[k++] = (struct seg){start - x, a->sheet_width_mm, a->sheet_thickness_mm, 0};
        s[k++] = (struct seg){hl, a->hinge_width_mm, a->hinge_thickness_mm, h + 1};
        x = start + hl;
    }
    if (a->length_mm > x)
        s[k++] = (struct seg){a->length_mm - x, a->sheet_width_mm, a->sheet_thickness_mm, 0};
    return k;
}

/* Integrates the constant-curvature segments into the shape. */
static void shape(const struct seg *s, int ns, const double *kappa,
                  mf_bending_row *row)
{
    double x = 0, y = 0, th = 0;
    size_t np = 0;
    row->shape_x[np] = 0;
    row->shape_y[np++] = 0;
    for (int i = 0; i < ns; i++) {
        int sub = SHAPE_SUB;
        double ds = s[i].len * 1e-3 / sub;
        for (int j = 0; j < sub; j++) {
            double dth = kappa[i] * ds;
            /* exact arc step; bending toward the CPLA side (−y) */
            if (fabs(dth) > 1e-12) {
                x += (sin(th + dth) - sin(th)) / kappa[i];
                y -= (cos(th) - cos(th + dth)) / kappa[i];
            } else {
                x += ds * cos(th);
                y -= ds * sin(th);
            }
            th += dth;
            assert(np < sizeof row->shape_x / sizeof row->shape_x[0]);
            if (j % (SHAPE_SUB / SHAPE_PTS) == SHAPE_SUB / SHAPE_PTS - 1) {
                row->shape_x[np] = x * 1e3;
                row->shape_y[np++] = y * 1e3;
            }
        }
    }
    row->nshape = np;
    row->tip_x_mm = x * 1e3;
    row->tip_y_mm = y * 1e3;
    row->tip_angle_deg = th * 180 / M_PI;
}

int mf_bending_predict(const mf_materials *m, const mf_actuator *a,
                       const mf_bending_options *o, double p, unsigned active,
                       mf_bending_row *row, mf_error *err)
{
    memset(row, 0, sizeof *row);
    row->nhinges = a->nhinges;
    row->pressure_Pa = p;
    row->active = active;
    double Th = mf_hinge_temperature(m, a, o);
    if (!isfinite(Th))
        return mf_fail(err, MF_EDOMAIN,
                       "bending: no steady hinge temperature under the drive");
    struct seg s[2 * MF_HINGES_MAX + 2];
    int ns = segments(a, s);
    double kappa[2 * MF_HINGES_MAX + 2];
    for (int i = 0; i < ns; i++) {
        int hot = s[i].hinge && (active & (1u << (s[i].hinge - 1)));
        double Ti = hot ? Th : a->ambient_C;
        if (s[i].hinge && o && o->use_each && isfinite(o->hinge_T_each[s[i].hinge - 1]))
            Ti = o->hinge_T_each[s[i].hinge - 1];
        double stretch;
        int cs = curvature(m, a, o, s[i].w_mm, s[i].t_mm, Ti, p, &kappa[i], &stretch);
        if (cs == CURV_E)
            return mf_fail(err, MF_EDOMAIN, "bending: E at %g degC cannot be evaluated (the "
                           "parameter file's E(T))", Ti);
        if (cs == CURV_NONLINEAR)
            return mf_fail(err, MF_EDOMAIN, "bending --nonlinear: no equilibrium of the "
                           "silicone's Ogden section at %g psi (%s %d): the pressure is past "
                           "the range where the section carries it (the silicone stretched "
                           "beyond its Ogden curve, or unstable); a lower pressure, or the "
                           "linearised model", p / MF_PA_PER_PSI,
                           s[i].hinge ? "hinge" : "segment", s[i].hinge ? s[i].hinge : i + 1);
        if (s[i].hinge)
            row->joint_deg[s[i].hinge - 1] = kappa[i] * s[i].len * 1e-3 * 180 / M_PI;
        /* the silicone's largest stretch over the finger */
        if (stretch > row->silicone_stretch) {
            row->silicone_stretch = stretch;
            row->silicone_hinge = s[i].hinge;
        }
    }
    if (!o || !o->joints_only)
        shape(s, ns, kappa, row);
    return MF_OK;
}

/* The arm about shape point k of a vertical load at the tip (m), the
 * finger's base axis mount_deg below the horizontal: the tip's offset
 * across gravity, |rx·cos m + ry·sin m| in the finger's frame (x along
 * the base, y the shape's; the finger curls to -y).  Horizontal (0): the
 * distance along the base axis, the longest; pointing down (90): the
 * curl's sideways offset. */
static double load_arm(const mf_actuator *a, const mf_bending_row *sh, size_t k)
{
    double m = a->mount_deg * M_PI / 180;
    double rx = (sh->tip_x_mm - sh->shape_x[k]) * 1e-3, ry = (sh->tip_y_mm - sh->shape_y[k]) * 1e-3;
    return fmax(fabs(rx * cos(m) + ry * sin(m)), 1e-6);
}


int mf_lock_predict(const mf_materials *m, const mf_actuator *a,
                    const mf_bending_options *o, double p, unsigned active,
                    mf_lock_result *r, mf_error *err)
{
    memset(r, 0, sizeof *r);
    r->nhinges = a->nhinges;
    /* the hinge temperature once: the bending and the fixity both take it */
    double Th = mf_hinge_temperature(m, a, o);
    mf_bending_options oh;
    if (o) {
        oh = *o;
        oh.hinge_T_C = Th;
    }
    mf_bending_row row;
    int rc = mf_bending_predict(m, a, o ? &oh : NULL, p, active, &row, err);
    if (rc)
        return rc;
    r->silicone_stretch = row.silicone_stretch;
    double Eg;
    if (mf_quantity_eval(&m->E, a->ambient_C, &Eg, err) != MF_OK)
        return MF_EDOMAIN;
    struct seg s[2 * MF_HINGES_MAX + 2];
    int ns = segments(a, s);
    /* Cooled under pressure, the glassy CPLA is stress-free in the bent
     * shape; with the pressure off it balances the silicone's restoring
     * moment: EI_c(κ − κ_a) + EI_s·κ = 0. */
    double kappa_l[2 * MF_HINGES_MAX + 2];
    mf_bending_row locked;
    memset(&locked, 0, sizeof locked);
    for (int i = 0; i < ns; i++) {
        mf_section sec;
        mf_section_props(a, s[i].w_mm, s[i].t_mm, Eg, 3 * m->mu0, &sec);
        double ka = s[i].hinge ? row.joint_deg[s[i].hinge - 1] * M_PI / 180 /
                                     (s[i].len * 1e-3)
                               : 0;
        /* Shape fixity (the two-phase shape-memory model, Liu et al. 2006):
         * bent at T, the CPLA carries the curvature with E(T); the glass
         * that forms as it cools under the pressure holds the share
         * 1 − E(T)/E(ambient) of it stress-free.  A hinge bent glassy
         * (f ≈ 0) springs back, one bent rubbery (f ≈ 1) keeps its shape;
         * with the pressure off the fixed curvature κ₀ = f·κ_a balances
         * the silicone: EI_c(κ − κ₀) + EI_s·κ = 0.  A rigid stretch: 0. */
        double f = 0;
        if (s[i].hinge) {
            int h = s[i].hinge - 1;
            int hot = active & (1u << h);
            double Ti = hot ? Th : a->ambient_C, Ei;
            if (o && o->use_each && isfinite(o->hinge_T_each[h]))
                Ti = o->hinge_T_each[h];
            if (mf_quantity_eval(&m->E, Ti, &Ei, err) != MF_OK)
                return MF_EDOMAIN;
            f = fmin(1, fmax(0, 1 - Ei / Eg));
            r->temperature_C[h] = Ti;
            r->fixity[h] = f;
        }
        kappa_l[i] = sec.EI_cpla * f * ka / (sec.EI_cpla + sec.EI_sil);
        if (s[i].hinge) {
            int h = s[i].hinge - 1;
            r->active_deg[h] = row.joint_deg[h];
            r->fixed_deg[h] = f * row.joint_deg[h];
            r->locked_deg[h] = kappa_l[i] * s[i].len * 1e-3 * 180 / M_PI;
            r->recovered_deg[h] = r->active_deg[h] - r->locked_deg[h];
        }
    }
    if (o && o->joints_only) {
        /* the locked joints only (a history's step): no shapes, so no
         * payload, whose arms are taken along them */
        for (int st = 0; st < 2; st++)
            r->rotation_g[st] = r->strength_g[st] = r->silicone_g[st] = r->bond_g[st] =
                r->drop_g[st] = NAN;
        return MF_OK;
    }
    shape(s, ns, kappa_l, &locked);
    /* Payload at the tip, in the passive locked state (the locked shape,
     * E at ambient) and the active one (the bent shape, E at each hinge's
     * temperature, the pressure on), by four criteria:
     *   rotation: a hinge turns by Δθ = W·arm·L_h/EI_na; the largest W
     *   keeping every Δθ below the tolerance (the finger opens enough to
     *   drop the object);
     *   strength: the CPLA's farthest fibre reaches strength(T): its stress
     *   E_c(T)·c·(κ_pre + W·arm/EI_na) with κ_pre the curvature it already
     *   carries elastically (locked: κ − f·κ_a; active: κ_a from flat),
     *   for a glassy hinge only;
     *   silicone body: its farthest fibre reaches the silicone's strain at
     *   break (a kinematic strain, ε = ε₀ + κ·d, against the uniaxial
     *   test's: the stretch at break, or where the Ogden curve reaches the
     *   strength), |ε₀| + c_s·(|κ| + W·arm/EI_na) with κ the curvature the
     *   silicone carries from flat and ε₀ = F/EA the pressure's stretch;
     *   bond: the shear stress at a face of the CPLA, Jourawski's
     *   τ = V·Q/(EI_na·w) for the composite section (V = W, the tip load's
     *   shear, the same along the finger), reaches the bond's shear
     *   strength (peel at the ends and the pressure's load transfer are
     *   not in it).
     *   object drop: the tip moves by the stated object's radius; each
     *   step of the shape turns by Δθ = W·arm·ds/EI_na about its midpoint
     *   c, the tip by Σ Δθ·perp(tip − c) (the finger's whole compliance,
     *   hinges and the stretches between them).
     * arm: the horizontal distance to the tip (load_arm: the tip load
     * hangs vertically, the base axis mount_deg below the horizontal) from
     * a hinge's centre
     * (rotation, strength), from a segment's base end (silicone: the
     * largest moment along it), from a step's midpoint (drop); silicone,
     * bond and drop on every segment.  A segment's points in the shape are
     * SHAPE_PTS·i (its base) to SHAPE_PTS·(i + 1), its centre between. */
    double tol = a->lock_tolerance_deg * M_PI / 180;
    double cm = cos(a->mount_deg * M_PI / 180), sm = sin(a->mount_deg * M_PI / 180);
    double eps_b = mf_silicone_break_strain(m, NULL);
    for (int st = 0; st < 2; st++) {
        const mf_bending_row *sh = st == 0 ? &locked : &row;
        r->rotation_g[st] = r->strength_g[st] = r->silicone_g[st] = r->bond_g[st] = HUGE_VAL;
        r->rotation_hinge[st] = r->strength_hinge[st] = r->silicone_hinge[st] =
            r->bond_hinge[st] = 0;
        r->silicone_at_mm[st] = r->bond_at_mm[st] = NAN;
        double x = 0, dx = 0, dy = 0; /* the tip's move per newton */
        for (int i = 0; i < ns; i++) {
            int h = s[i].hinge - 1;
            double T = st == 0 || !s[i].hinge ? a->ambient_C : r->temperature_C[h], Ec;
            if (mf_quantity_eval(&m->E, T, &Ec, err) != MF_OK)
                return MF_EDOMAIN;
            mf_section sec;
            mf_section_props(a, s[i].w_mm, s[i].t_mm, Ec, 3 * m->mu0, &sec);
            double L = s[i].len * 1e-3;
            size_t i0 = (size_t)(SHAPE_PTS * i);
            assert(i0 + SHAPE_PTS < sh->nshape);
            double arm0 = load_arm(a, sh, i0);
            /* the curvature the section carries from flat: locked, the
             * locked shape's; active, the bent one's */
            double ka = s[i].hinge ? row.joint_deg[h] * M_PI / 180 / L : 0;
            double kflat = st == 0 ? kappa_l[i] : ka;
            if (isfinite(eps_b)) {
                double e0 = 0;
                if (st == 1)
                    e0 = pressure_strain(a, s[i].t_mm, p, &sec);
                double Wsil =
                    fmax(0, ((eps_b - fabs(e0)) / sec.c_sil - fabs(kflat)) * sec.EI_na / arm0);
                if (Wsil < r->silicone_g[st]) {
                    r->silicone_g[st] = Wsil;
                    r->silicone_hinge[st] = s[i].hinge;
                    r->silicone_at_mm[st] = x;
                }
            }
            /* the drop's compliance over the shape's points along the
             * segment (SHAPE_PTS steps, from its point SHAPE_PTS·i), each
             * step turning by |arm|·ds/EI about its midpoint */
            for (size_t k = i0; k < i0 + SHAPE_PTS; k++) {
                double cx = 0.5 * (sh->shape_x[k] + sh->shape_x[k + 1]),
                       cy = 0.5 * (sh->shape_y[k] + sh->shape_y[k + 1]);
                double rx = (sh->tip_x_mm - cx) * 1e-3, ry = (sh->tip_y_mm - cy) * 1e-3;
                double dth = fabs(rx * cm + ry * sm) * (L / SHAPE_PTS) / sec.EI_na;
                dx += -dth * ry;
                dy += dth * rx;
            }
            if (m->bond_strength > 0 && sec.Q_bond > 0) {
                double Wb = m->bond_strength * sec.EI_na * sec.w_bond / sec.Q_bond;
                if (Wb < r->bond_g[st]) {
                    r->bond_g[st] = Wb;
                    r->bond_hinge[st] = s[i].hinge;
                    r->bond_at_mm[st] = x;
                }
            }
            if (s[i].hinge) {
                double arm = load_arm(a, sh, i0 + SHAPE_PTS / 2);
                double W = tol * sec.EI_na / (arm * L);
                if (W < r->rotation_g[st]) {
                    r->rotation_g[st] = W;
                    r->rotation_hinge[st] = s[i].hinge;
                }
                double kpre = st == 0 ? fabs(kappa_l[i] - r->fixity[h] * ka) : fabs(ka);
                /* only a glassy hinge (E at least 90 % of E(ambient)): a
                 * rubbery one reaches its strength at large strains, beyond
                 * the linear section */
                double sig;
                if (m->has_strength && Ec >= 0.9 * Eg &&
                    mf_quantity_eval(&m->strength, T, &sig, NULL) == MF_OK) {
                    double Ws = fmax(0, (sig / (Ec * sec.c_cpla) - kpre) * sec.EI_na / arm);
                    if (Ws < r->strength_g[st]) {
                        r->strength_g[st] = Ws;
                        r->strength_hinge[st] = s[i].hinge;
                    }
                }
            }
            x += s[i].len;
        }
        const double g_per_N = 1e3 / 9.80665;
        r->rotation_g[st] *= g_per_N;
        r->strength_g[st] = m->has_strength && r->strength_g[st] < HUGE_VAL
                                ? r->strength_g[st] * g_per_N
                                : NAN;
        r->silicone_g[st] = r->silicone_g[st] < HUGE_VAL ? r->silicone_g[st] * g_per_N : NAN;
        r->bond_g[st] = r->bond_g[st] < HUGE_VAL ? r->bond_g[st] * g_per_N : NAN;
        double per_N = hypot(dx, dy);
        r->drop_g[st] = a->object_mm > 0 && per_N > 0 ? 0.5 * a->object_mm * 1e-3 / per_N * g_per_N
                                                     : NAN;
    }
    return MF_OK;
}

double mf_silicone_break_strain(const mf_materials *m, enum mf_break_source *source)
{
    enum mf_break_source how = MF_BREAK_NONE;
    double eps = NAN;
    /* (a zeroed or NAN strength: none given) */
    if (m->sil_break_stretch > 1) {
        how = MF_BREAK_STRETCH;
        eps = m->sil_break_stretch - 1;
    } else if (m->sil_strength > 0 && m->ogden_N > 0) {
        /* the uniaxial Ogden curve up to the strength, by bisection */
        double lo = 1, hi = MF_BREAK_MAX_STRETCH;
        how = MF_BREAK_UNREACHED;
        if (mf_ogden_stress(MF_UNIAXIAL, m->ogden_N, m->ogden_mu, m->ogden_alpha, hi) >=
            m->sil_strength) {
            for (int it = 0; it < 100; it++) {
                double mid = 0.5 * (lo + hi);
                if (mf_ogden_stress(MF_UNIAXIAL, m->ogden_N, m->ogden_mu, m->ogden_alpha, mid) <
                    m->sil_strength)
                    lo = mid;
                else
                    hi = mid;
            }
            how = MF_BREAK_OGDEN;
            eps = 0.5 * (lo + hi) - 1;
        }
    } else if (m->sil_strength > 0 && m->mu0 > 0) {
        how = MF_BREAK_LINEAR;
        eps = m->sil_strength / (3 * m->mu0);
    }
    if (source)
        *source = how;
    return eps;
}

double mf_lock_payload(const mf_lock_result *r, int state, int *hinge, const char **criterion)
{
    int st = state ? 1 : 0;
    /* the criteria in the order they are reported; the lowest governs of
     * the failures and one opening criterion: the object's drop where one
     * is stated, else a hinge's rotation by the tolerance (the drop's
     * stand-in; always defined) */
    const double w[5] = {r->rotation_g[st], r->strength_g[st], r->silicone_g[st], r->bond_g[st],
                         r->drop_g[st]};
    const int hg[5] = {r->rotation_hinge[st], r->strength_hinge[st], r->silicone_hinge[st],
                       r->bond_hinge[st], 0};
    static const char *const name[5] = {"hinge_rotation", "hinge_strength", "silicone_body",
                                        "cpla_silicone_bond", "object_drop"};
    int k = isfinite(w[4]) ? 4 : 0;
    for (int c = 1; c < 4; c++)
        if (isfinite(w[c]) && w[c] < w[k])
            k = c;
    if (hinge)
        *hinge = hg[k];
    if (criterion)
        *criterion = name[k];
    return w[k];
}

int mf_lock_time(const mf_materials *m, const mf_actuator *a, const mf_bending_options *o,
                 double *seconds, double *T90, mf_error *err)
{
    double Ea, Eh, Th = mf_hinge_temperature(m, a, o);
    if (!isfinite(Th) || mf_quantity_eval(&m->E, a->ambient_C, &Ea, err) != MF_OK ||
        mf_quantity_eval(&m->E, Th, &Eh, err) != MF_OK)
        return mf_fail(err, MF_EDOMAIN, "lock: no hinge temperature or E(T) there");
    /* the temperature where E(T) is 90 % of E(ambient), by bisection
     * between the ambient and the hinge (E falls with T through Tg) */
    double lo = a->ambient_C, hi = Th, target = 0.9 * Ea;
    if (!(Eh < target))
        return mf_fail(err, MF_EDOMAIN, "lock: the hinge at %.1f degC keeps E above 90 %% of "
                       "its ambient value: it never softens, so it does not lock", Th);
    for (int k = 0; k < 60; k++) {
        double mid = 0.5 * (lo + hi), Em;
        if (mf_quantity_eval(&m->E, mid, &Em, err) != MF_OK)
            return MF_EDOMAIN;
        if (Em >= target)
            lo = mid;
        else
            hi = mid;
    }
    double Tl = 0.5 * (lo + hi);
    /* heated to its steady state, then off: the hinge's cooling history */
    mf_hinge_geom g;
    mf_hinge_of_actuator(a, &g);
    mf_heating_options ho = {o && o->drive_A > 0 ? MF_DRIVE_CURRENT : MF_DRIVE_VOLTAGE,
                             o && o->drive_A > 0 ? o->drive_A
                             : o && o->drive_V > 0 ? o->drive_V
                                                   : 12.0,
                             1800, 3600, 0.5, 0};
    mf_heating_result *hr = NULL;
    if (mf_heating_run(m, a, &g, &ho, &hr, err) != MF_OK)
        return MF_EDOMAIN;
    double t = NAN;
    for (size_t k = 1; k < hr->n; k++)
        if (hr->t[k] > ho.t_on && hr->T[k - 1] > Tl && hr->T[k] <= Tl) {
            double f = (hr->T[k - 1] - Tl) / (hr->T[k - 1] - hr->T[k]);
            t = hr->t[k - 1] + f * (hr->t[k] - hr->t[k - 1]) - ho.t_on;
            break;
        }
    mf_heating_result_free(hr);
    if (!isfinite(t))
        return mf_fail(err, MF_EDOMAIN, "lock: the hinge does not cool to %.1f degC within "
                       "%g s of switch-off", Tl, ho.t_end - ho.t_on);
    *seconds = t;
    if (T90)
        *T90 = Tl;
    return MF_OK;
}
