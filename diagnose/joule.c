/* The registry of a joule recording: the paper's Equation (2) as the base,
 * and the physics it leaves out, one entry each
 * (include/matfit/diagnose.h). */
#include "matfit/diagnose.h"
#include "internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "matfit/fit_inputs.h"
#include "matfit/joule.h"
#include "matfit/plausible.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

enum { M_LAG, M_ENCAP, M_CONV, M_DRIFT, M_CSTEP, M_PICKUP, M_RAD, M_LATENT, M_COUNT };

static const mf_mechanism registry[M_COUNT] = {
    {"sensor_lag",
     "the temperature probe responds with a first-order lag, so the recording "
     "trails the sample on every change of the drive",
     "record with a second, faster probe (a fine thermocouple) or change the "
     "drive in steps and compare the first seconds",
     1, {"tau_sensor"}, {"s"}, {1e-3}, {120}, {1e-3}, {{3}, {15}}, 2, 0,
     0, {0}, 1, 1.0,
     "sample faster (several samples per second of the probe's lag) and switch "
     "the drive in one sharp step"},
    {"encapsulation",
     "a second thermal mass (silicone, holder) is coupled to the sample and "
     "the loss to ambient goes through it, giving a fast and a slow time "
     "constant",
     "record long enough to see the slow tail, or measure the holder's "
     "temperature",
     2, {"C2_over_C", "G_over_H"}, {"1", "1"}, {1e-3, 0.05}, {20, 200},
     {1e-3, 100}, {{0.5, 3}, {3, 0.8}}, 2, 0,
     0, {0, 1.5}, 1, 0.3,
     "record a longer cooling tail, at least five time constants after the "
     "drive goes off"},
    {"natural_convection",
     "the loss is not linear in T - Ta: the convection coefficient grows with "
     "the temperature difference (a power law)",
     "hold the sample at two or more steady temperatures and compare the "
     "losses per kelvin",
     1, {"n_convection"}, {"1"}, {-0.5}, {1.5}, {0}, {{0.4}, {1.0}}, 2, 0,
     0, {0}, 1, 0.25,
     "add a second current step to another steady temperature: two steady "
     "states separate a power-law loss from a linear H"},
    {"ambient_drift",
     "the ambient temperature drifts during the record, so the sample cools "
     "towards a moving target",
     "log the ambient with a second probe through the whole recording",
     1, {"drift"}, {"K/s"}, {-0.05}, {0.05}, {0}, {{0.005}, {-0.005}}, 2, 0,
     0, {0}, 1, 1e-3,
     "record a longer quiet stretch before the drive and after the cooling, "
     "or log the ambient with a second probe"},
    {"heat_capacity_step",
     "the specific heat rises through the glass transition (a sigmoidal step "
     "at Tg, as DSC shows), slowing the heating above it",
     "compare with the DSC heat-capacity step, or heat through Tg at two "
     "currents",
     2, {"dC_over_C", "T_step"}, {"1", "degC"}, {-0.6, 20}, {3, 120},
     {0, 55}, {{0.5, 40}, {0.5, 55}, {0.5, 70}}, 3, 1,
     0, {0, NAN}, 1, 0.2,
     "heat further past Tg, or more slowly, so that the recording spends "
     "longer above the transition"},
    {"drive_pickup",
     "the probe reads an offset while the drive's current flows (a "
     "thermocouple touching the heated track picks up its voltage, a ground "
     "loop): the reading steps at switch-on and back at switch-off, which no "
     "heat flow does",
     "insulate the probe electrically from the sample, or read it once with "
     "the drive briefly interrupted: a pickup vanishes at once, heat does not",
     1, {"offset"}, {"K"}, {-10}, {10}, {0}, {{0.5}, {-0.5}}, 2, 0,
     0, {0}, 1, 0.3,
     "interrupt the drive for a second during the heating: the reading's "
     "instant step is the pickup"},
    {"radiation",
     "the sample also radiates, a loss growing as the fourth power of its "
     "absolute temperature (Stefan-Boltzmann over its surface), felt most at "
     "the top of the heating",
     "hold the sample at two steady temperatures far apart: radiation grows "
     "as T^4, convection more slowly",
     1, {"emissivity"}, {"1"}, {0}, {1}, {0}, {{0.5}, {0.9}}, 2, 0,
     0, {0}, 1, 0.9,
     "heat hotter: radiation grows as T^4"},
    {"latent_heat",
     "a phase change in the sample (a melt, a wax or a filler's transition) "
     "takes up heat over a range of temperature: the heating stalls there "
     "and the cooling is held back through it",
     "run a DSC of the sample over the range: a latent peak at the same "
     "temperature",
     3, {"L_over_C", "T_latent", "w_latent"}, {"K", "degC", "K"}, {0, 20, 0.5},
     {50, 250, 20}, {0, 55, 3}, {{2, 40, 3}, {2, 55, 3}, {2, 70, 3}}, 3, 1,
     0, {0, NAN, 3}, 1, 1,
     "heat through the transition more slowly, so that it spends longer there"},
};

const mf_mechanism *mf_joule_registry(size_t *n)
{
    *n = M_COUNT;
    return registry;
}

struct mf_diag_joule {
    mf_joule_result *jr; /* the drive and the Eq. (2) fit */
    int borrowed;        /* jr is the caller's (mf_diag_joule_from_fit) */
    double dC_abs;       /* the DSC's step: delta cp × the sample's mass, J/K */
    /* the specific heat a candidate may imply: the plausible range of the
     * material class the plain fit's own c falls in (NAN: no gate) */
    double c_lo, c_hi;
    int cls;
    mf_mechanism reg[M_COUNT]; /* this recording's: a melt's starts in its range */
    double T_lo, T_hi;         /* the range its temperature covered */
};

/* A candidate's heat capacity against the sample's mass: C/m within the
 * plausible specific heat of the class the plain Eq. (2) fit's c falls in
 * (issue "every number right or flagged"): a mechanism that explains the
 * recording by collapsing C to a sixth of m c is no explanation.  A latent
 * heat: under 300 J/g of the sample, inside the recorded range. */
static int joule_plausible(void *ctx, unsigned mask, const double *p, char *why, size_t cap)
{
    const mf_diag_joule *j = ctx;
    double m = j->jr->mass_kg, c = m > 0 ? p[0] / m : NAN;
    if (mask & (1u << M_LATENT)) {
        /* a latent heat of a polymer, a wax or a filler: under 300 J/g */
        size_t off = 4;
        for (size_t k = 0; k < M_LATENT; k++)
            off += (mask & (1u << k)) ? registry[k].nextra : 0;
        double L = m > 0 ? p[0] * p[off] / m / 1e3 : NAN;
        if (L > 300) {
            snprintf(why, cap, "its latent heat is %.3g J/g of the sample: more than any "
                     "polymer's or wax's melt (about 300 J/g at most)", L);
            return 0;
        }
        /* a transition seen whole: two of its widths inside the range the
         * sample's temperature covered (not a bump at the start standing
         * in for a lag) */
        double lo = j->T_lo, hi = j->T_hi, Tl = p[off + 1], w = p[off + 2];
        if (Tl - 2 * w < lo || Tl + 2 * w > hi) {
            snprintf(why, cap, "its transition at %.4g degC (width %.2g K) is not inside the "
                     "recorded %.4g-%.4g degC: not a phase change seen whole", Tl, w, lo, hi);
            return 0;
        }
    }
    if (!isfinite(j->c_lo) || !isfinite(c) || (c >= j->c_lo && c <= j->c_hi))
        return 1;
    snprintf(why, cap, "C %.3g J/K is %.0f J/(kg*K) for the sample's %.3g g: outside the "
             "%s range %g-%g J/(kg*K)", p[0], c, 1e3 * m, mf_class_name(j->cls), j->c_lo,
             j->c_hi);
    return 0;
}

/* The DSC's step is an absolute height, delta cp × m: over the heat
 * capacity C the fit finds, not the base's (which absorbed the step). */
static void evid_update(void *ctx, const double *p, double *ev)
{
    const mf_diag_joule *j = ctx;
    if (p[0] > 0)
        ev[0] = j->dC_abs / p[0];
}

void mf_diag_joule_free(mf_diag_joule *j)
{
    if (!j)
        return;
    if (!j->borrowed)
        mf_joule_result_free(j->jr);
    free(j);
}

/* State: y[0] the sample, y[1] the second node (encapsulation); the probe
 * (sensor lag) filters y[0] exactly over each step, whatever integrates
 * the nodes.  The mechanisms of mask compose: the drift moves the ambient,
 * convection bends the loss of whichever node meets the air, the step
 * raises the sample's heat capacity, the lag filters what is read. */
struct jp {
    double C, H, Ta, T0;
    double e[M_COUNT][3];
    unsigned mask;
    double t0;
    double area;       /* m², the sample's radiating surface */
};

#define STEFAN_BOLTZMANN 5.670374419e-8 /* W/(m² K⁴), CODATA 2018 */

#define HAS(p, k) ((p)->mask & (1u << (k)))

static void rhs(const struct jp *p, double t, const double *y, double P, double *f)
{
    double T = y[0], Ta = p->Ta, C = p->C;
    if (HAS(p, M_DRIFT))
        Ta += p->e[M_DRIFT][0] * (t - p->t0);
    if (HAS(p, M_CSTEP))
        /* a logistic of 1 K scale: 10–90 % over 4.4 K, as a DSC's glass
         * step (ISO 11357-2's onset to endset); a wider one biases the
         * height a DSC's delta cp is compared with */
        C *= 1 + p->e[M_CSTEP][0] / (1 + exp(-(T - p->e[M_CSTEP][1]) / 1.0));
    if (HAS(p, M_LATENT)) {
        /* a latent heat L = L_over_C C spread as a Gaussian in T */
        double w = p->e[M_LATENT][2], z = (T - p->e[M_LATENT][1]) / w;
        C += p->C * p->e[M_LATENT][0] * exp(-0.5 * z * z) / (w * sqrt(2 * M_PI));
    }
    double Tout = HAS(p, M_ENCAP) ? y[1] : T; /* the node that meets the air */
    double loss = p->H * (Tout - Ta);
    if (HAS(p, M_CONV)) {
        double d = fabs(Tout - Ta) / 10.0;
        loss *= d > 0 ? pow(d, p->e[M_CONV][0]) : 0;
    }
    if (HAS(p, M_RAD)) {
        double a = Tout + 273.15, b = Ta + 273.15;
        loss += p->e[M_RAD][0] * STEFAN_BOLTZMANN * p->area * (a * a * a * a - b * b * b * b);
    }
    if (HAS(p, M_ENCAP)) {
        double C2 = p->C * p->e[M_ENCAP][0], G = p->H * p->e[M_ENCAP][1];
        f[0] = (P - G * (T - y[1])) / C;
        f[1] = (G * (T - y[1]) - loss) / C2;
    } else {
        f[0] = (P - loss) / C;
        f[1] = 0;
    }
}


/* y' = A·y + c over h for a 2×2 system, exactly: y* = −A⁻¹c and
 * e^{Ah} by Sylvester's formula (the network's eigenvalues are real). */
static void step2(double *y, const double A[2][2], const double c[2], double h)
{
    double det = A[0][0] * A[1][1] - A[0][1] * A[1][0];
    double ys[2] = {-(A[1][1] * c[0] - A[0][1] * c[1]) / det,
                    -(-A[1][0] * c[0] + A[0][0] * c[1]) / det};
    double tr = A[0][0] + A[1][1], disc = tr * tr / 4 - det;
    disc = disc > 0 ? sqrt(disc) : 0;
    double l1 = tr / 2 + disc, l2 = tr / 2 - disc, E[2][2];
    if (disc > 1e-12 * fabs(tr)) {
        double e1 = exp(l1 * h), e2 = exp(l2 * h);
        double p = (l1 * e2 - l2 * e1) / (l1 - l2), q = (e1 - e2) / (l1 - l2);
        for (int i = 0; i < 2; i++)
            for (int j = 0; j < 2; j++)
                E[i][j] = q * A[i][j] + (i == j ? p : 0);
    } else {
        double e = exp(l1 * h);
        for (int i = 0; i < 2; i++)
            for (int j = 0; j < 2; j++)
                E[i][j] = e * ((i == j ? 1 : 0) + (A[i][j] - (i == j ? l1 : 0)) * h);
    }
    double d0 = y[0] - ys[0], d1 = y[1] - ys[1];
    y[0] = ys[0] + E[0][0] * d0 + E[0][1] * d1;
    y[1] = ys[1] + E[1][0] * d0 + E[1][1] * d1;
}

static void rk4(const struct jp *p, const mf_joule_drive *d, size_t i,
                double *y, double t, double h)
{
    double k1[2], k2[2], k3[2], k4[2], yt[2];
    rhs(p, t, y, mf_joule_power(d, i, y[0]), k1);
    for (int q = 0; q < 2; q++)
        yt[q] = y[q] + 0.5 * h * k1[q];
    rhs(p, t + h / 2, yt, mf_joule_power(d, i, yt[0]), k2);
    for (int q = 0; q < 2; q++)
        yt[q] = y[q] + 0.5 * h * k2[q];
    rhs(p, t + h / 2, yt, mf_joule_power(d, i, yt[0]), k3);
    for (int q = 0; q < 2; q++)
        yt[q] = y[q] + h * k3[q];
    rhs(p, t + h, yt, mf_joule_power(d, i, yt[0]), k4);
    for (int q = 0; q < 2; q++)
        y[q] += h / 6 * (k1[q] + 2 * k2[q] + 2 * k3[q] + k4[q]);
}

static void rk2(const struct jp *p, const mf_joule_drive *d, size_t i,
                double *y, double t, double h)
{
    double k1[2], k2[2], yt[2];
    rhs(p, t, y, mf_joule_power(d, i, y[0]), k1);
    for (int q = 0; q < 2; q++)
        yt[q] = y[q] + 0.5 * h * k1[q];
    rhs(p, t + h / 2, yt, mf_joule_power(d, i, yt[0]), k2);
    for (int q = 0; q < 2; q++)
        y[q] += h * k2[q];
}

/* One exponential Rosenbrock–Euler step of the two nodes: the right-hand
 * side linearised about y (its Jacobian by differences), y' = A·y + c
 * solved exactly over h (step2). */
static void exp_step(const struct jp *p, const mf_joule_drive *d, size_t i, double *y,
                     double t, double h)
{
    double f[2], fd[2], yd[2], A[2][2], c[2];
    rhs(p, t, y, mf_joule_power(d, i, y[0]), f);
    for (int j = 0; j < 2; j++) {
        const double dy = 1e-4;
        yd[0] = y[0];
        yd[1] = y[1];
        yd[j] += dy;
        rhs(p, t, yd, mf_joule_power(d, i, yd[0]), fd);
        A[0][j] = (fd[0] - f[0]) / dy;
        A[1][j] = (fd[1] - f[1]) / dy;
    }
    c[0] = f[0] - A[0][0] * y[0] - A[0][1] * y[1];
    c[1] = f[1] - A[1][0] * y[0] - A[1][1] * y[1];
    step2(y, (const double(*)[2])A, c, h);
}

/* The recorded temperature for the base and the mechanisms of mask: the
 * exact linear steps where the power is linear in T, else RK4 (RK2 where a
 * step is under a hundredth of the time constant), exponential Rosenbrock
 * steps for the encapsulation's stiff network; the probe's lag exact.
 * Inputs:  par the base (C, H, Ta, T0), then the extras of mask in
 *          registry order
 * Outputs: out [n], degC
 * Returns: 0, or -1 when par cannot be simulated */
static int simulate(void *ctx, unsigned mask, const double *par, double *out)
{
    mf_diag_joule *j = ctx;
    const mf_joule_drive *d = &j->jr->drive;
    struct jp p = {par[0], par[1], par[2], par[3], {{0}}, mask, d->t[0], j->jr->area_m2};
    size_t off = 4;
    for (size_t k = 0; k < M_COUNT; k++)
        if (HAS(&p, k))
            for (size_t q = 0; q < registry[k].nextra; q++)
                p.e[k][q] = par[off++];
    if (!(p.C > 0) || !(p.H > 0))
        return -1;
    /* linear power in T (constant current, linear R): exact steps for the
     * base and the encapsulation; the probe's lag exact over each step */
    int linear = !d->use_iv && !d->voltage_source && !d->rho && d->has_R;
    unsigned nodes = mask & ~(1u << M_LAG);
    int lag = HAS(&p, M_LAG);
    double y[2] = {p.T0, p.T0}, probe = p.T0;
    out[0] = p.T0;
    for (size_t i = 0; i + 1 < d->n; i++) {
        double dt = d->t[i + 1] - d->t[i], I2 = d->I[i] * d->I[i], a, b;
        double T0 = y[0];
        if (linear && nodes == 0) {
            mf_joule_step_coef(d, i, p.C, p.H, p.Ta, &a, &b);
            y[0] = mf_linode_step(y[0], a, b, dt);
        } else if (linear && nodes == (1u << M_ENCAP)) {
            double C2 = p.C * p.e[M_ENCAP][0], G = p.H * p.e[M_ENCAP][1];
            const double A[2][2] = {{(I2 * d->dRdT - G) / p.C, G / p.C},
                                    {G / C2, -(G + p.H) / C2}};
            double c[2] = {I2 * (d->R_ref - d->dRdT * d->T_ref) / p.C,
                           p.H * p.Ta / C2};
            step2(y, A, c, dt);
        } else {
            if (HAS(&p, M_ENCAP)) {
                /* the second node can be fast (a small C2): stiff.
                 * Exponential Rosenbrock–Euler steps, exact for the
                 * linearised network, stable at any step; four a sample,
                 * or one where the sample is short beside the network's
                 * fastest rate (a dense recording: the error of one step,
                 * second order, is then below the four's of a sparse one) */
                double C2 = p.C * p.e[M_ENCAP][0], G = p.H * p.e[M_ENCAP][1];
                int ns = dt * ((G + p.H) / C2 + G / p.C) < 0.02 ? 1 : 4;
                double h = dt / ns, t = d->t[i];
                for (int s = 0; s < ns; s++, t += h)
                    exp_step(&p, d, i, y, t, h);
            } else if (dt * p.H / p.C < 0.01) {
                /* a step under a hundredth of the time constant: the
                 * midpoint rule's error (dt/tau)^2 is far below the
                 * noise, at half of RK4's cost */
                rk2(&p, d, i, y, d->t[i], dt);
            } else {
                rk4(&p, d, i, y, d->t[i], dt);
            }
        }
        if (lag)
            probe = mf_diag_lag_step(probe, T0, y[0], p.e[M_LAG][0], dt);
        if (!isfinite(y[0]) || !isfinite(y[1]) || !isfinite(probe))
            return -1;
        out[i + 1] = lag ? probe : y[0];
    }
    /* the pickup is electrical: read, not lagged, while the current flows */
    if (HAS(&p, M_PICKUP))
        for (size_t i = 0; i < d->n; i++) {
            /* a sample's current: its interval's, the last one's for the last */
            size_t k = i + 1 < d->n || i == 0 ? i : i - 1;
            if (d->I[k] > 0)
                out[i] += p.e[M_PICKUP][0];
        }
    return 0;
}

/* The model of j->jr (set): the base parameters from the fit, or the
 * parameter file's simulation; the registry.  On error j is freed. */
static int setup(mf_diag_joule *j, const mf_params *params, int recalibrate,
                 mf_diag_joule **out, mf_diag_model *model, mf_error *err);

int mf_diag_joule_alloc(mf_dataset *ds, const mf_params *params,
                        int recalibrate, mf_diag_joule **out,
                        mf_diag_model *model, mf_error *err)
{
    *out = NULL; /* on any failure too */
    mf_diag_joule *j = calloc(1, sizeof *j);
    if (!j)
        return mf_fail(err, MF_ENOMEM, "out of memory");
    /* the Joule kind's own fit (matfit joule's defaults), so that a
     * batch's diagnosis, which takes the batch's fit, is this one */
    mf_joule_options o;
    mf_joule_options_default(&o);
    mf_quantity rho;
    mf_joule_options_from_params(&o, params, &rho);
    int rc = mf_joule_fit(ds, &o, &j->jr, err);
    if (rc != MF_OK) {
        free(j);
        return rc;
    }
    return setup(j, params, recalibrate, out, model, err);
}

int mf_diag_joule_from_fit(const mf_joule_result *jr, const mf_params *params,
                           int recalibrate, mf_diag_joule **out, mf_diag_model *model,
                           mf_error *err)
{
    *out = NULL; /* on any failure too */
    mf_diag_joule *j = calloc(1, sizeof *j);
    if (!j)
        return mf_fail(err, MF_ENOMEM, "out of memory");
    j->jr = (mf_joule_result *)jr; /* read only: borrowed */
    j->borrowed = 1;
    return setup(j, params, recalibrate, out, model, err);
}

/* Inputs:  j the model so far (owned: freed on failure); params the
 *          parameter file or NULL; recalibrate
 * Returns: MF_OK with *out = j and *model its model; else err set, j
 *          freed, *out NULL. */
static int setup(mf_diag_joule *j, const mf_params *params, int recalibrate,
                 mf_diag_joule **out, mf_diag_model *model, mf_error *err)
{
    mf_joule_result *jr = j->jr;
    memset(model, 0, sizeof *model);
    model->n = jr->n;
    model->t = jr->t;
    model->y = jr->T;
    model->unit = "degC";
    model->nbase = 4;
    for (int k = 0; k < 4; k++) {
        model->base[k] = jr->par[k];
        model->base[k].value = jr->lsq->value[k];
    }
    if (params && !recalibrate) {
        /* the base is the simulation of the parameter file */
        mf_quantity c, h;
        if (mf_params_get(params, "specific_heat", &c, err) != MF_OK ||
            mf_params_get(params, "h", &h, err) != MF_OK) {
            mf_diag_joule_free(j);
            return MF_EINPUT;
        }
        model->base[0].value = c.value * jr->mass_kg;
        model->base[1].value = h.value * jr->area_m2;
        model->base[2].value = jr->ambient_logged;
        model->base[3].value = jr->T[0];
        for (int k = 0; k < 4; k++) {
            model->base[k].fixed = 1;
            model->base[k].lower = -HUGE_VAL;
            model->base[k].upper = HUGE_VAL;
        }
    }
    /* evidence from the batch's DSC: the heat-capacity step at its Tg,
     * its height the DSC's delta cp times the sample's mass over the
     * lumped C (docs: the evidence is tried beside the free step) */
    mf_quantity tg, dcp;
    if (params && mf_params_get(params, "tg_dsc", &tg, NULL) == MF_OK && !tg.is_function &&
        mf_params_get(params, "delta_cp", &dcp, NULL) == MF_OK && !dcp.is_function &&
        jr->mass_kg > 0 && model->base[0].value > 0) {
        model->has_evidence = 1;
        model->evid_mech = M_CSTEP;
        j->dC_abs = dcp.value * 1000.0 * jr->mass_kg;
        model->evid_update = evid_update;
        model->evid_value[0] = j->dC_abs / model->base[0].value;
        model->evid_value[1] = tg.value;
        model->evid_se[0] = model->evid_value[0] * dcp.se / dcp.value;
        model->evid_se[1] = tg.se;
        model->evid_quantity[0] = "delta_cp";
        model->evid_quantity[1] = "tg_dsc";
    }
    size_t q = 0;
    while (q < jr->n && jr->I[q] <= 0)
        q++;
    model->quiet_end = q;
    /* where the drive stops, the cooling begins: the last row with current */
    for (size_t i = jr->n; i-- > q;)
        if (jr->drive.I && jr->drive.I[i] > 0) {
            if (i + 1 < jr->n) {
                model->has_drive_off = 1;
                model->t_drive_off = jr->t[i + 1];
            }
            break;
        }
    model->nmech = M_COUNT;
    /* a latent heat's starts at a third and two thirds of the recorded
     * range (two fits, not three at fixed temperatures) */
    memcpy(j->reg, registry, sizeof registry);
    j->T_lo = HUGE_VAL;
    j->T_hi = -HUGE_VAL;
    for (size_t i = 0; i < jr->n; i++) {
        j->T_lo = fmin(j->T_lo, jr->T[i]);
        j->T_hi = fmax(j->T_hi, jr->T[i]);
    }
    mf_mechanism *lt = &j->reg[M_LATENT];
    lt->nstarts = 2;
    for (int k = 0; k < 2; k++)
        lt->starts[k][1] = j->T_lo + (k ? 0.65 : 0.35) * (j->T_hi - j->T_lo);
    model->mech = j->reg;
    model->simulate = simulate;
    model->ctx = j;
    /* the class the plain fit's specific heat falls in (the first whose
     * plausible range holds it): the range a mechanism's C must keep */
    j->c_lo = j->c_hi = NAN;
    const mf_plausible_range *pr = mf_plausible_find("specific_heat");
    double c0 = jr->mass_kg > 0 ? model->base[0].value / jr->mass_kg : NAN;
    for (int k = MF_CLASS_POLYMER; pr && isfinite(c0) && k < MF_NCLASSES; k++)
        if (c0 >= pr->plausible[k][0] && c0 <= pr->plausible[k][1]) {
            j->c_lo = pr->plausible[k][0];
            j->c_hi = pr->plausible[k][1];
            j->cls = k;
            break;
        }
    /* always: a latent heat's place needs no class; the heat capacity's
     * gate applies where a class was found */
    model->plausible = joule_plausible;
    *out = j;
    return MF_OK;
}
