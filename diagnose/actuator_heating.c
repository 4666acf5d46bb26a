/* The registry of an actuator hinge's heating recording (`actuator_heating`:
 * the IR reading of the encapsulation under a voltage step): the bundled
 * heating model (model/heating.c: the hinge and the silicone over it, the
 * neck conducting into a sink at ambient) on the parameter file and the
 * geometry as the base, with two free scales — the neck's resistance (its
 * width) and the encapsulation's loss — and what a real actuator adds
 * (include/matfit/diagnose.h).  The recorded quantity is both channels,
 * each in units of its own noise (third differences): the IR reading, then
 * the current, on one axis (the current's block at t + the record's span
 * + one step).  The current is what tells a reading's face from the
 * hinge: R(T) gives the hinge's own temperature, the IR the silicone's. */
#include "matfit/diagnose.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "matfit/calibrate.h"

enum { A_SPREAD, A_FACE, A_LAG, A_COUNT };

static const mf_mechanism registry[A_COUNT] = {
    {"heat_spreading",
     "the neck's conduction warms the sheet beside it, which has a heat "
     "capacity of its own, instead of draining into a sheet at ambient: the "
     "hinge heats faster at first and cools more slowly",
     "record the sheet's temperature a hinge length away from the neck",
     1, {"C1_over_C3"}, {"1"}, {0}, {20}, {0}, {{0.5}, {3}}, 2, 0,
     0, {0}, 1, 0.2,
     "record the cooling for longer, and the sheet beside the neck"},
    {"through_thickness_gradient",
     "the IR reads the encapsulation's face, cooler than the silicone over "
     "the hinge on average: the reading is a share of the modelled rise",
     "compare the IR with the temperature the resistance gives (the current "
     "at the voltage)",
     1, {"face_drop"}, {"1"}, {0}, {0.6}, {0}, {{0.05}, {0.2}}, 2, 0,
     0, {0}, 1, 0.05,
     "log the current with the IR: R(T) gives the hinge's own temperature"},
    {"sensor_lag",
     "the IR thermometer responds with a first-order lag",
     "record with a faster thermometer, or compare the first seconds of the "
     "step",
     1, {"tau_sensor"}, {"s"}, {1e-3}, {120}, {1e-3}, {{3}, {15}}, 2, 0,
     0, {0}, 1, 1.0,
     "sample faster and switch the drive in one sharp step"},
};

const mf_mechanism *mf_actuator_heating_registry(size_t *n)
{
    *n = A_COUNT;
    return registry;
}

struct mf_diag_actuator_heating {
    mf_materials m;
    double C1, C2, G12, G13, H2, Ta, geo;
    double sdT, sdI;  /* each channel's noise */
    size_t n;         /* samples per channel */
    const double *t, *V;
    double *tt, *y;   /* [2n]: the IR block, then the current's */
};

void mf_diag_actuator_heating_free(mf_diag_actuator_heating *h)
{
    if (!h)
        return;
    free(h->y);
    free(h->tt);
    free(h);
}

static double neck_R(const mf_diag_actuator_heating *h, double T, double scale)
{
    double rho;
    if (mf_quantity_eval(&h->m.rho, T, &rho, NULL) != MF_OK)
        return NAN;
    return scale * rho * h->geo;
}

/* The network under the mechanisms of mask: p[0] the neck's resistance
 * scale, p[1] the encapsulation's loss scale, then the extras. */
static int simulate(void *ctx, unsigned mask, const double *p, double *out)
{
    const mf_diag_actuator_heating *h = ctx;
    double e[A_COUNT] = {0};
    size_t q = 2;
    for (size_t k = 0; k < A_COUNT; k++)
        if (mask & (1u << k))
            e[k] = p[q++];
    if (!(p[0] > 0) || !(p[1] > 0))
        return -1;
    double H2 = h->H2 * p[1], Ta = h->Ta;
    int sheet = (mask & (1u << A_SPREAD)) && e[A_SPREAD] > 0;
    double C3 = sheet ? h->C1 / e[A_SPREAD] : 0, H3 = 0.3 * H2; /* the sheet loses through */
    double y[3] = {Ta, Ta, Ta}, probe = Ta;
    double face = 1 - ((mask & (1u << A_FACE)) ? e[A_FACE] : 0);
    double tau = (mask & (1u << A_LAG)) ? e[A_LAG] : 0;
    for (size_t i = 0; i < h->n; i++) {
        double read = Ta + face * (y[1] - Ta);
        if (tau > 0 && i > 0) {
            double dt = h->t[i] - h->t[i - 1], a = exp(-dt / tau);
            probe = read + (probe - read) * a;
        } else {
            probe = read;
        }
        out[i] = probe / h->sdT;
        double R0 = neck_R(h, y[0], p[0]);
        out[h->n + i] = (R0 > 0 ? h->V[i] / R0 : 0) / h->sdI;
        if (i + 1 == h->n)
            break;
        double dt = h->t[i + 1] - h->t[i], V = h->V[i];
        /* RK4 in steps of at most a tenth of the fastest time constant */
        double fast = fmax(fmax((h->G12 + h->G13) / h->C1, (h->G12 + H2) / h->C2),
                           sheet ? (h->G13 + H3) / C3 : 0);
        int sub = (int)ceil(10 * dt * fast);
        sub = sub < 1 ? 1 : sub > 200 ? 200 : sub;
        double hh = dt / sub;
        for (int s = 0; s < sub; s++) {
            double k[4][3], yt[3] = {y[0], y[1], y[2]};
            for (int st = 0; st < 4; st++) {
                double R = neck_R(h, yt[0], p[0]);
                if (!(R > 0))
                    return -1;
                double P = V * V / R, sink = sheet ? yt[2] : Ta;
                k[st][0] = (P - h->G12 * (yt[0] - yt[1]) - h->G13 * (yt[0] - sink)) / h->C1;
                k[st][1] = (h->G12 * (yt[0] - yt[1]) - H2 * (yt[1] - Ta)) / h->C2;
                k[st][2] = sheet ? (h->G13 * (yt[0] - yt[2]) - H3 * (yt[2] - Ta)) / C3 : 0;
                double f = st < 2 ? 0.5 : 1.0;
                for (int c = 0; c < 3; c++)
                    yt[c] = y[c] + f * hh * k[st][c];
            }
            for (int c = 0; c < 3; c++)
                y[c] += hh / 6 * (k[0][c] + 2 * k[1][c] + 2 * k[2][c] + k[3][c]);
        }
        if (!isfinite(y[0]) || !isfinite(y[1]) || !isfinite(y[2]))
            return -1;
    }
    return 0;
}

int mf_diag_actuator_heating_alloc(mf_dataset *ds, const mf_params *params,
                                   const mf_actuator *geom, mf_diag_actuator_heating **out,
                                   mf_diag_model *model, mf_error *err)
{
    *out = NULL;
    const char *path = mf_dataset_path(ds);
    if (!params)
        return mf_fail(err, MF_EINPUT, "%s: a hinge's heating recording is diagnosed against "
                                       "the actuator model, which needs a parameter file "
                                       "(--params)", path);
    mf_diag_actuator_heating *h = calloc(1, sizeof *h);
    if (!h)
        return mf_fail(err, MF_ENOMEM, "%s: out of memory", path);
    mf_actuator a = *geom;
    const double *T = NULL, *I = NULL;
    h->n = mf_dataset_rows(ds);
    int rc = mf_materials_from_params(params, &a, &h->m, err);
    if (rc == MF_OK)
        rc = mf_heating_recording_of(ds, &h->t, &h->V, &I, &T, &a.ambient_C, err);
    if (rc != MF_OK) {
        mf_diag_actuator_heating_free(h);
        return mf_error_at_code(err, path, rc);
    }
    /* the network's constants from the model's own geometry */
    mf_hinge_geom g;
    mf_hinge_of_actuator(&a, &g);
    mf_heating_options ho = {MF_DRIVE_VOLTAGE, 12, 1, 1, 1, 0};
    mf_heating_result *hr = NULL;
    if ((rc = mf_heating_run(&h->m, &a, &g, &ho, &hr, err)) != MF_OK) {
        mf_diag_actuator_heating_free(h);
        return mf_error_at_code(err, path, rc);
    }
    h->C1 = hr->C1;
    h->C2 = hr->C2;
    h->G12 = hr->G12;
    h->G13 = hr->H1;
    h->H2 = hr->H2;
    mf_heating_result_free(hr);
    h->Ta = a.ambient_C;
    h->geo = g.L_mm / (g.W_mm * g.t_mm) * 1e3;
    double phi;
    mf_noise_ar1(T, h->n, &h->sdT, &phi);
    mf_noise_ar1(I, h->n, &h->sdI, &phi);
    if (!(h->sdT > 0) || !(h->sdI > 0)) {
        mf_diag_actuator_heating_free(h);
        return mf_fail(err, MF_EINPUT, "%s: the noise of the temperature or the current "
                                       "cannot be estimated (a constant column?)", path);
    }
    h->y = malloc((h->n ? 2 * h->n : 1) * sizeof *h->y);
    h->tt = malloc((h->n ? 2 * h->n : 1) * sizeof *h->tt);
    if (!h->y || !h->tt || h->n < 2) {
        mf_diag_actuator_heating_free(h);
        return h->n < 2 ? mf_fail(err, MF_EINPUT, "%s: fewer than 2 samples", path)
                        : mf_fail(err, MF_ENOMEM, "%s: out of memory", path);
    }
    double span = h->t[h->n - 1] - h->t[0] + (h->t[1] - h->t[0]);
    for (size_t i = 0; i < h->n; i++) {
        h->y[i] = T[i] / h->sdT;
        h->y[h->n + i] = I[i] / h->sdI;
        h->tt[i] = h->t[i];
        h->tt[h->n + i] = h->t[i] + span;
    }
    size_t q = 0;
    while (q < h->n && !(h->V[q] > 0))
        q++;
    memset(model, 0, sizeof *model);
    model->n = 2 * h->n;
    model->t = h->tt;
    model->y = h->y;
    model->unit = "noise units (the IR, then the current)";
    model->nbase = 2;
    model->base[0] = mf_lsq_par_bounded("R_scale", "1", 1.0, 0.2, 5);
    model->base[1] = mf_lsq_par_bounded("loss_scale", "1", 1.0, 0.1, 10);
    model->quiet_end = q;
    model->nmech = A_COUNT;
    model->mech = registry;
    model->simulate = simulate;
    model->ctx = h;
    *out = h;
    return MF_OK;
}
