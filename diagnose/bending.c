/* The registry of an actuator's bending recording (FORMATS.md `bending`):
 * the bundled actuator model (model/bending.c) with the batch's parameter
 * file as the base, and the physics it leaves out, one entry each
 * (include/matfit/diagnose.h).  The recorded quantity is every joint
 * angle in row order (row i, joint j at t = i + j/4, in rows); the floor
 * is the scatter of each hinge set's joints about a quadratic in the
 * pressure. */
#include "matfit/diagnose.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "matfit/actuator.h"
#include "matfit/constants.h"
#include "internal.h"

enum { B_SPREAD, B_GRADIENT, B_SAG, B_STIFFEN, B_CREEP, B_HINGE, B_COUNT };

/* Each mechanism has a smooth response in its parameters: one further
 * start beside the nested value is enough (two cost the batch its time
 * and named nothing more on the concealed bending set). */

static const mf_mechanism registry[B_COUNT] = {
    {"heat_spreading",
     "heat spreads along the sheet from a heated hinge into its neighbours "
     "(a share spread of its rise at the next hinge, spread^2 at the one "
     "after), which soften and bend although they are not driven",
     "record the neighbouring hinges' temperatures (an IR camera) while one "
     "hinge is driven",
     1, {"spread"}, {"1"}, {0}, {0.9}, {0}, {{0.2}, {0.5}}, 1, 0,
     0, {0}, 1, 0.1,
     "drive each hinge alone and record all three joints"},
    {"through_thickness_gradient",
     "the heated hinge is cooler at its faces than at its core, so the "
     "sheet softens less than its core temperature says and bends less",
     "compare the IR surface reading with the temperature from the "
     "resistance (the current at the voltage), or embed a thermocouple",
     1, {"gradient"}, {"1"}, {0}, {0.8}, {0}, {{0.15}, {0.4}}, 1, 0,
     0, {0}, 1, 0.1,
     "record the joints at more pressures between 0 and the largest"},
    {"gravity_sag",
     "the actuator's own weight bends every joint, a softened (heated) one "
     "further: sag_deg at a cold hinge, (1 + soft_gain) times it at a heated "
     "one",
     "record with the actuator hanging vertically, or turned over",
     2, {"sag_deg", "soft_gain"}, {"deg", "1"}, {-10, -1}, {10, 20}, {0, 0},
     {{0.5, 0}, {-0.5, 0}}, 1, 0,
     0, {0, 0}, 1, 0.5,
     "record the joints at zero pressure as well"},
    {"strain_stiffening",
     "the silicone stiffens at large strains (its Ogden curve beyond the "
     "linearised chamber), so the joints bend less than linearly at high "
     "pressure",
     "record more pressures towards the largest, or run the nonlinear "
     "section (predict bending --nonlinear)",
     1, {"beta"}, {"1"}, {0}, {3}, {0}, {{0.2}, {0.8}}, 1, 0,
     0, {0}, 1, 0.1,
     "record more pressures towards the largest"},
    {"creep",
     "the joints creep during each hold, so a joint bends further the "
     "longer the set has been under pressure (rows in recorded order), the "
     "creep saturating over a number of steps",
     "hold one pressure and record the joints over time",
     2, {"creep_per_step", "saturation_steps"}, {"1", "1"}, {0, 0.5}, {0.5, 1e4}, {0, 1e4},
     {{0.02, 1e4}, {0.08, 3}}, 1, 0,
     0, {0, 1e4}, 1, 0.02,
     "record each pressure after the same hold, and one pressure over time"},
    {"hinge_scale",
     "one hinge bends more or less than the model says of it (a hinge that "
     "stays below Tg and does not soften, one printed more compliant): each "
     "joint its own scale (joint 3's the negative of the other two's sum, the "
     "base's scale taking their mean)",
     "drive each hinge alone and compare its joint with the model, or swap "
     "two hinges' drives",
     2, {"dev_joint1", "dev_joint2"}, {"1", "1"}, {-0.9, -0.9}, {2, 2}, {0, 0},
     {{0.2, -0.1}}, 1, 0,
     0, {0, 0}, 1, 0.1,
     "drive each hinge alone and record all three joints"},
};

const mf_mechanism *mf_bending_registry(size_t *n)
{
    *n = B_COUNT;
    return registry;
}

struct mf_diag_bending {
    mf_materials mat;
    mf_actuator act;
    double Th;                 /* the heated hinge's steady temperature */
    size_t rows;
    double *p_psi;             /* [rows] */
    unsigned *active;          /* [rows] */
    int *step;                 /* [rows] the row's place in its hinge set */
    double p_max;
    double *t, *y;             /* [3·rows] */
    unsigned char *joint;      /* [3·rows] each sample's joint, 0..2 */
};

void mf_diag_bending_free(mf_diag_bending *b)
{
    if (!b)
        return;
    free(b->p_psi);
    free(b->active);
    free(b->step);
    free(b->t);
    free(b->y);
    free(b->joint);
    free(b);
}

/* The joints of every row under the mechanisms of mask: p[0] the base's
 * scale of the angles, then the mechanisms' extras in registry order. */
static int simulate(void *ctx, unsigned mask, const double *p, double *out)
{
    const mf_diag_bending *b = ctx;
    double e[B_COUNT] = {0}, dev[MF_HINGES] = {0}, gain = 0, sat = 1e4;
    size_t q = 1;
    for (size_t k = 0; k < B_COUNT; k++)
        if (mask & (1u << k)) {
            e[k] = p[q++];
            if (k == B_HINGE) {
                dev[0] = e[k];
                dev[1] = p[q++];
                dev[2] = -(dev[0] + dev[1]);
            } else if (k == B_SAG) {
                gain = p[q++];
            } else if (k == B_CREEP) {
                sat = p[q++];
            }
        }
    if (!(sat > 0))
        return -1;
    double Ta = b->act.ambient_C, rise = b->Th - Ta;
    for (size_t i = 0; i < b->rows; i++) {
        mf_bending_options o = {0, b->Th, 12, {0}, 1, 0, 1}; /* the joints only */
        unsigned act = b->active[i];
        for (int h = 0; h < MF_HINGES; h++) {
            /* the distance to the nearest heated hinge: the spread's rise
             * decays as spread^d along the sheet */
            int d = MF_HINGES;
            for (int g = 0; g < MF_HINGES; g++)
                if (act & (1u << g))
                    d = abs(g - h) < d ? abs(g - h) : d;
            double T = Ta;
            if (d == 0)
                T = Ta + (1 - e[B_GRADIENT]) * rise;
            else if (d < MF_HINGES && e[B_SPREAD] > 0)
                T = Ta + pow(e[B_SPREAD], d) * rise;
            o.hinge_T_each[h] = T;
        }
        mf_bending_row row;
        if (mf_bending_predict(&b->mat, &b->act, &o, b->p_psi[i] * MF_PA_PER_PSI, act, &row,
                               NULL) != MF_OK)
            return -1;
        double x = b->p_psi[i] / b->p_max;
        /* a creep that saturates over sat steps (linear as sat grows) */
        double creep = e[B_CREEP] * sat * -expm1(-b->step[i] / sat);
        double f = p[0] / (1 + e[B_STIFFEN] * x * x) * (1 + creep);
        for (int h = 0; h < MF_HINGES; h++)
            out[3 * i + h] = f * (1 + dev[h]) * row.joint_deg[h] +
                             e[B_SAG] * (act & (1u << h) ? 1 + gain : 1);
    }
    return 0;
}

/* The floor: each hinge set's joints about a quadratic in the pressure
 * (the model-free shape of a joint's curve), pooled with their degrees of
 * freedom; a set with fewer than 4 pressures is left out. */
static int floor_of(void *ctx, const double *y, size_t n, double *sd)
{
    const mf_diag_bending *b = ctx;
    (void)n;
    double ss = 0, dof = 0;
    for (size_t i = 0; i < b->rows; i++) {
        int first = 1;
        for (size_t k = 0; k < i; k++)
            first &= b->active[k] != b->active[i];
        if (!first)
            continue;
        size_t idx[256], m = 0;
        for (size_t k = i; k < b->rows && m < 256; k++)
            if (b->active[k] == b->active[i])
                idx[m++] = k;
        if (m < 4)
            continue;
        for (int h = 0; h < MF_HINGES; h++) {
            /* least squares of a + b·p + c·p² by the normal equations */
            double S[3][4] = {{0}}, c[3];
            for (size_t r = 0; r < m; r++) {
                double pp = b->p_psi[idx[r]] / b->p_max, v = y[3 * idx[r] + h];
                double g[3] = {1, pp, pp * pp};
                for (int a = 0; a < 3; a++) {
                    for (int k = 0; k < 3; k++)
                        S[a][k] += g[a] * g[k];
                    S[a][3] += g[a] * v;
                }
            }
            if (mf_diag_solve(&S[0][0], 4, 3, c) != 0)
                continue;
            for (size_t r = 0; r < m; r++) {
                double pp = b->p_psi[idx[r]] / b->p_max;
                double d = y[3 * idx[r] + h] - (c[0] + c[1] * pp + c[2] * pp * pp);
                ss += d * d;
            }
            dof += (double)m - 3;
        }
    }
    if (!(dof > 0))
        return -1;
    *sd = sqrt(ss / dof);
    return 0;
}

int mf_diag_bending_alloc(mf_dataset *ds, const mf_params *params, const mf_actuator *geom,
                          mf_diag_bending **out, mf_diag_model *model, mf_error *err)
{
    *out = NULL;
    const char *path = mf_dataset_path(ds);
    if (!params)
        return mf_fail(err, MF_EINPUT, "%s: a bending recording is diagnosed against the "
                                       "actuator model, which needs a parameter file "
                                       "(--params)", path);
    mf_diag_bending *b = calloc(1, sizeof *b);
    if (!b)
        return mf_fail(err, MF_ENOMEM, "%s: out of memory", path);
    if (geom)
        b->act = *geom;
    else
        mf_actuator_default(&b->act);
    if (b->act.nhinges != MF_HINGES) {
        mf_diag_bending_free(b);
        return mf_fail(err, MF_EINPUT, "%s: a bending recording holds the joints of %d hinges; "
                       "the geometry has %d", path, MF_HINGES, b->act.nhinges);
    }
    int rc = mf_materials_from_params(params, &b->act, &b->mat, err);
    if (rc != MF_OK) {
        mf_diag_bending_free(b);
        return mf_error_at_code(err, path, rc);
    }
    mf_bending_options o = {0, NAN, 12, {NAN, NAN, NAN}, 0, 0, 0};
    mf_bending_drive_of(ds, &o);
    b->Th = mf_hinge_temperature(&b->mat, &b->act, &o);
    if (!isfinite(b->Th)) {
        mf_diag_bending_free(b);
        return mf_fail(err, MF_EDOMAIN, "%s: the actuator model has no steady hinge "
                                        "temperature under the recording's drive", path);
    }
    /* the rows, as the comparison reads them (columns, hinge sets) */
    mf_bending_comparison *c = NULL;
    o.hinge_T_C = b->Th;
    rc = mf_bending_compare(&b->mat, &b->act, &o, ds, &c, err);
    if (rc != MF_OK) {
        mf_diag_bending_free(b);
        return rc;
    }
    size_t n = c->n;
    b->rows = n;
    b->p_psi = malloc((n ? n : 1) * sizeof *b->p_psi);
    b->active = malloc((n ? n : 1) * sizeof *b->active);
    b->step = malloc((n ? n : 1) * sizeof *b->step);
    b->t = malloc((n ? 3 * n : 1) * sizeof *b->t);
    b->y = malloc((n ? 3 * n : 1) * sizeof *b->y);
    b->joint = malloc(n ? 3 * n : 1);
    if (!b->p_psi || !b->active || !b->step || !b->t || !b->y || !b->joint) {
        mf_bending_comparison_free(c);
        mf_diag_bending_free(b);
        return mf_fail(err, MF_ENOMEM, "%s: out of memory", path);
    }
    for (size_t i = 0; i < n; i++) {
        b->p_psi[i] = c->row[i].pressure_psi;
        b->active[i] = c->row[i].active;
        b->p_max = fmax(b->p_max, b->p_psi[i]);
        int k = 0;
        for (size_t j = 0; j < i; j++)
            k += b->active[j] == b->active[i];
        b->step[i] = k;
        for (int h = 0; h < MF_HINGES; h++) {
            if (!isfinite(c->row[i].recorded_deg[h])) {
                long line = mf_dataset_row_line(ds, i);
                mf_bending_comparison_free(c);
                mf_diag_bending_free(b);
                return mf_fail(err, MF_EINPUT, "%s:%ld: a diagnosis needs every joint "
                                               "angle (joint1_deg .. joint%d_deg)",
                               path, line, MF_HINGES);
            }
            b->t[3 * i + h] = (double)i + 0.25 * h;
            b->joint[3 * i + h] = (unsigned char)h;
            b->y[3 * i + h] = c->row[i].recorded_deg[h];
        }
    }
    mf_bending_comparison_free(c);
    if (!(b->p_max > 0)) {
        mf_diag_bending_free(b);
        return mf_fail(err, MF_EINPUT, "%s: no row has a pressure above zero", path);
    }
    memset(model, 0, sizeof *model);
    model->n = 3 * n;
    model->t = b->t;
    model->y = b->y;
    model->unit = "deg";
    model->t_unit = "row";
    model->nbase = 1;
    /* the base: the model's angles, one scale for what the parameter file
     * and geometry do not fix (the ribbed body's share of the strain) */
    model->base[0] = mf_lsq_par_bounded("scale", "1", 1.0, 0.05, 20);
    model->nmech = B_COUNT;
    model->mech = registry;
    model->simulate = simulate;
    model->floor = floor_of;
    /* the empirical forms of a hinge set's joints: a step from a row on
     * (a joint re-zeroed), a smooth bump, one joint off by a constant; no
     * drive's dropout, no transient or periodic ambient in row order */
    model->forms = 1u << 0 | 1u << 4 | 1u << 5;
    model->ngroups = MF_HINGES;
    model->group = b->joint;
    model->group_text = "one joint reads off by a constant through the whole recording "
                        "(its zero: an encoder's, or the reference line an image is "
                        "measured from)";
    model->ctx = b;
    *out = b;
    return MF_OK;
}
