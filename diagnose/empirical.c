/* The empirical block (include/matfit/diagnose.h): when no mechanism of
 * the registry explains a mismatch, the best of a few generic shapes is
 * fitted to the base model's residual within the located regions, so the
 * user sees where, what shape and how large, and reads "not physics we
 * know" rather than a wrong name.  Each form is linear in its amplitudes
 * (solved exactly on the whitened residual) and searched on a grid of its
 * shape parameters, then refined on a finer grid about the best; forms
 * are compared by BIC counting every parameter, amplitudes and shape. */
#include "matfit/diagnose.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#define NLIN 12 /* the largest number of amplitudes (the smooth basis) */

struct emp {
    const mf_diag_model *m;
    const mf_diag_result *r;
    size_t n;
    double *u;       /* whitened base residual, less its projection on Q */
    double *u0;      /* the same, whole */
    double *B;       /* [NLIN·n] the forms' bases, raw */
    double *W;       /* [NLIN·n] whitened, less their projections on Q */
    double *Q;       /* [nbase·n] the base's whitened Jacobian, orthonormal:
                      * the base parameters move with the form (to first
                      * order), so a form is never judged against a base
                      * that could have absorbed part of it */
    size_t rank;
    double t_lo, t_hi;   /* the located span (the whole record without regions) */
    double t_on;         /* the drive's start */
    /* the best so far */
    double chi2, bic;
    int have;
    double amp[NLIN];
    double shape[4];
    int form;
};

enum { F_STEP, F_DROPOUT, F_TRANSIENT, F_PERIODIC, F_SMOOTH, F_GROUP, F_COUNT };

static const char *form_name[F_COUNT] = {"offset_step", "input_dropout", "transient_loss",
                                         "periodic_ambient", "smooth_basis", "group_offset"};
static const char *form_text[F_COUNT] = {
    "the recorded value jumps by a constant offset at one instant (a sensor "
    "offset step, a re-seated probe)",
    "the drive's effect drops out for a while during the heating and recovers "
    "with the sample's own lag (power lost, not logged)",
    "a transient extra loss (or gain) rises and decays smoothly once (a "
    "draught, a touch)",
    "a periodic term over the whole record (an ambient cycling, as an air "
    "conditioner's)",
    "a smooth bump of no recognised shape within the located regions "
    "(Gaussian basis functions)",
    "one group of the samples reads off by a constant through the whole "
    "recording"};
/* The same forms in words for a recording that is not a heated sample's
 * temperature in time (a resistance sweep, a TMA run, a hinge set's
 * joints): no drive, no ambient, no draught to name. */
static const char *form_text_other[F_COUNT] = {
    "the recorded value jumps by a constant offset at one point (a sensor "
    "offset step, a re-seated probe or contact)",
    "the recorded value sags for a while and recovers with a lag (an input "
    "lost for a time)",
    "a transient excursion rises and decays smoothly once",
    "a periodic term over the whole record (a cyclic disturbance of the room "
    "or the instrument)",
    "a smooth bump of no recognised shape within the located regions "
    "(Gaussian basis functions)",
    "one group of the samples reads off by a constant through the whole "
    "recording"};

/* The least-squares amplitudes of k whitened bases against u; the chi²
 * (HUGE_VAL when singular).  Normal equations (k ≤ NLIN, well
 * conditioned by construction). */
static double solve(const struct emp *E, size_t k, double *a)
{
    size_t n = E->n;
    double A[NLIN][NLIN + 1];
    for (size_t i = 0; i < k; i++) {
        for (size_t j = i; j < k; j++) {
            double s = 0;
            for (size_t q = 0; q < n; q++)
                s += E->W[i * n + q] * E->W[j * n + q];
            A[i][j] = A[j][i] = s;
        }
        double s = 0;
        for (size_t q = 0; q < n; q++)
            s += E->W[i * n + q] * E->u[q];
        A[i][k] = s;
    }
    if (mf_diag_solve(&A[0][0], NLIN + 1, k, a) != 0)
        return HUGE_VAL;
    double chi2 = 0;
    for (size_t q = 0; q < n; q++) {
        double e = E->u[q];
        for (size_t i = 0; i < k; i++)
            e -= a[i] * E->W[i * n + q];
        chi2 += e * e;
    }
    return chi2;
}

static void whiten_bases(struct emp *E, size_t k)
{
    size_t n = E->n;
    for (size_t i = 0; i < k; i++) {
        mf_diag_whiten(E->B + i * n, E->W + i * n, n, E->r->phi);
        mf_diag_project_out(E->Q, E->rank, E->W + i * n, n);
    }
}

/* The bases of form f with shape s (t0, duration, tau, period...) into
 * E->B; returns the number of amplitudes, 0 when the shape is void. */
static size_t bases(struct emp *E, int f, const double *s)
{
    size_t n = E->n;
    const double *t = E->m->t;
    double *b = E->B;
    switch (f) {
    case F_STEP:
        for (size_t q = 0; q < n; q++)
            b[q] = t[q] >= s[0] ? 1 : 0;
        return 1;
    case F_DROPOUT: /* −1 while the drive is out, through a first-order lag */
        for (size_t q = 0; q < n; q++) {
            double x = t[q] - s[0];
            b[q] = x < 0 ? 0
                   : x < s[1] ? -(1 - exp(-x / s[2]))
                              : -(1 - exp(-s[1] / s[2])) * exp(-(x - s[1]) / s[2]);
        }
        return 1;
    case F_TRANSIENT: /* a gamma bump, 1 at its peak t0 + tau */
        for (size_t q = 0; q < n; q++) {
            double x = (t[q] - s[0]) / s[2];
            b[q] = x <= 0 ? 0 : x * exp(1 - x);
        }
        return 1;
    case F_PERIODIC:
        for (size_t q = 0; q < n; q++) {
            b[q] = sin(2 * M_PI * t[q] / s[3]);
            b[n + q] = cos(2 * M_PI * t[q] / s[3]);
        }
        return 2;
    case F_SMOOTH: { /* K Gaussians over the located span */
        size_t K = (size_t)s[1];
        double w = (E->t_hi - E->t_lo) / (double)(K > 1 ? K - 1 : 1);
        for (size_t k = 0; k < K; k++) {
            double c = E->t_lo + w * (double)k;
            for (size_t q = 0; q < n; q++) {
                double z = (t[q] - c) / w;
                b[k * n + q] = exp(-0.5 * z * z);
            }
        }
        return K;
    }
    case F_GROUP: /* one group's samples (a joint of a hinge set) */
        for (size_t q = 0; q < n; q++)
            b[q] = E->m->group[q] == (unsigned char)s[0] ? 1 : 0;
        return 1;
    default: return 0;
    }
}

static size_t nshape(int f)
{
    return f == F_STEP ? 1 : f == F_DROPOUT ? 3 : f == F_TRANSIENT ? 2 : f == F_PERIODIC ? 1
           : f == F_GROUP ? 1 : 0;
}

/* Tries form f at shape s: keeps it when its BIC is the best so far. */
static void try_shape(struct emp *E, int f, const double *s)
{
    size_t k = bases(E, f, s);
    if (!k)
        return;
    whiten_bases(E, k);
    double a[NLIN];
    double chi2 = solve(E, k, a);
    if (!(chi2 < HUGE_VAL) || chi2 <= 0)
        return;
    if (f == F_DROPOUT && a[0] < 0)
        return; /* a dropout only ever removes heat */
    double b = mf_diag_bic(chi2, E->n, E->m->nbase + k + nshape(f));
    if (!E->have || b < E->bic) {
        E->have = 1;
        E->bic = b;
        E->chi2 = chi2;
        E->form = f;
        memcpy(E->amp, a, k * sizeof *a);
        memcpy(E->shape, s, sizeof E->shape);
    }
}

/* The grid of form f over the span, then a finer grid about its best.
 * Inputs:  f the form (F_*)
 * Outputs: E's best shape, amplitudes and BIC where the grid improves it
 * Returns: nothing. */
static void search(struct emp *E, int f)
{
    double span = E->t_hi - E->t_lo, len = E->m->t[E->n - 1] - E->m->t[0];
    double dt = len / (double)(E->n - 1);
    double s[4] = {0};
    int had = E->have;
    double bic0 = E->bic, step0 = dt;
    if (f == F_SMOOTH) {
        for (size_t K = 2; K <= NLIN; K++) {
            s[1] = (double)K;
            try_shape(E, f, s);
        }
        return;
    }
    if (f == F_GROUP) {
        for (size_t g = 0; g < E->m->ngroups; g++) {
            s[0] = (double)g;
            try_shape(E, f, s);
        }
        return;
    }
    if (f == F_PERIODIC) {
        for (int i = 0; i <= 60; i++) {
            s[3] = 8 * dt * pow(2 * len / (8 * dt), i / 60.0);
            try_shape(E, f, s);
        }
    } else {
        /* events from a little before the located span to its end */
        double from = E->t_lo - 0.05 * len, to = E->t_hi;
        if (f == F_DROPOUT && from < E->t_on)
            from = E->t_on; /* the drive must be on */
        int nt = f == F_STEP ? 200 : 40;
        step0 = (to - from) / nt;
        for (int i = 0; i <= nt; i++) {
            s[0] = from + (to - from) * i / nt;
            if (f == F_STEP) {
                try_shape(E, f, s);
                continue;
            }
            for (int j = 0; j < 6; j++) {
                s[2] = len * 0.005 * pow(2.2, j);
                if (f == F_TRANSIENT) {
                    try_shape(E, f, s);
                    continue;
                }
                for (int w = 0; w < 6; w++) {
                    s[1] = fmax(dt, span * 0.04 * pow(1.9, w));
                    try_shape(E, f, s);
                }
            }
        }
    }
    if (!E->have || E->form != f || (had && E->bic >= bic0))
        return;
    /* refine about the best of this form: each shape parameter in turn */
    for (int pass = 0; pass < 2; pass++)
        for (size_t j = 0; j < 4; j++) {
            if (E->shape[j] == 0)
                continue;
            double c = E->shape[j], h = j == 0 ? step0 : 0.25 * c;
            for (int q = -4; q <= 4; q++) {
                double v[4];
                memcpy(v, E->shape, sizeof v);
                v[j] = c + h * q / 4.0;
                if (j > 0 && v[j] <= 0)
                    continue;
                try_shape(E, f, v);
            }
        }
}

int mf_diag_empirical_fit(const mf_diag_model *m, mf_diag_result *r, mf_error *err)
{
    size_t n = m->n;
    mf_diag_empirical *out = &r->empirical;
    free(out->model);
    memset(out, 0, sizeof *out);
    struct emp E = {.m = m, .r = r, .n = n};
    E.u = malloc(n * sizeof *E.u);
    E.u0 = malloc(n * sizeof *E.u0);
    E.B = malloc(NLIN * n * sizeof *E.B);
    E.W = malloc(NLIN * n * sizeof *E.W);
    E.Q = malloc((m->nbase ? m->nbase : 1) * n * sizeof *E.Q);
    out->model = malloc(n * sizeof *out->model);
    if (!E.u || !E.u0 || !E.B || !E.W || !E.Q || !out->model) {
        free(E.u);
        free(E.u0);
        free(E.B);
        free(E.W);
        free(E.Q);
        free(out->model);
        out->model = NULL;
        return mf_fail(err, MF_ENOMEM, "out of memory");
    }
    for (size_t i = 0; i < n; i++)
        E.B[i] = m->y[i] - r->model_base[i];
    mf_diag_whiten(E.B, E.u0, n, r->phi);
    memcpy(E.u, E.u0, n * sizeof *E.u);
    double chi2_0 = 0;
    for (size_t i = 0; i < n; i++)
        chi2_0 += E.u[i] * E.u[i];
    E.rank = mf_diag_basis(m, 0, r->base_p, 0, m->nbase, r->phi, r->model_base, E.W, E.Q, 0);
    if (E.rank == (size_t)-1)
        E.rank = 0;
    mf_diag_project_out(E.Q, E.rank, E.u, n);
    /* the located span: from the first region's start to the last's end */
    E.t_lo = m->t[0];
    E.t_hi = m->t[n - 1];
    if (r->nregions) {
        E.t_lo = r->region_from[0];
        E.t_hi = r->region_to[r->nregions - 1];
    }
    if (E.t_hi <= E.t_lo)
        E.t_hi = E.t_lo + (m->t[n - 1] - m->t[0]) / 25;
    E.t_on = m->t[m->quiet_end < n ? m->quiet_end : 0];
    /* the forms the recording's kind allows (all but the group's where it
     * does not say: a group needs its samples' groups) */
    for (int f = 0; f < F_COUNT; f++)
        if (m->forms ? (m->forms & (1u << f)) != 0 : f != F_GROUP)
            if (f != F_GROUP || (m->group && m->ngroups))
                search(&E, f);
    double bic0 = mf_diag_bic(chi2_0, n, m->nbase);
    if (E.have && bic0 - E.bic >= 10) {
        /* the form's term, raw, at its amplitudes, and the base's first-
         * order move: the projection on Q of what the term leaves, raw */
        size_t k = bases(&E, E.form, E.shape);
        double s2 = 0, peak = 0;
        for (size_t i = 0; i < n; i++) {
            double term = 0;
            for (size_t j = 0; j < k; j++)
                term += E.amp[j] * E.B[j * n + i];
            out->model[i] = term;
            peak = fmax(peak, fabs(term));
        }
        mf_diag_whiten(out->model, E.W, n, r->phi);
        for (size_t i = 0; i < n; i++)
            E.u[i] = E.u0[i] - E.W[i]; /* what the term leaves, whitened */
        memcpy(E.W, E.u, n * sizeof *E.u);
        mf_diag_project_out(E.Q, E.rank, E.W, n);
        for (size_t i = 0; i < n; i++)
            E.u[i] -= E.W[i];          /* its part along the base's Jacobian */
        mf_diag_unwhiten(E.u, E.W, n, r->phi);
        for (size_t i = 0; i < n; i++) {
            out->model[i] += r->model_base[i] + E.W[i];
            double e = m->y[i] - out->model[i];
            s2 += e * e;
        }
        out->ok = 1;
        out->form = form_name[E.form];
        /* the words of a heated sample's temperature in time (a drive, an
         * ambient) only for such a recording */
        int thermal = m->unit && strcmp(m->unit, "degC") == 0 &&
                      (!m->t_unit || strcmp(m->t_unit, "s") == 0);
        out->description = thermal ? form_text[E.form] : form_text_other[E.form];
        if (E.form == F_GROUP && m->group_text)
            out->description = m->group_text;
        /* a sag during the cooling is not the drive's: it is already off */
        if (thermal && E.form == F_DROPOUT && m->has_drive_off && E.shape[0] >= m->t_drive_off)
            out->description = "the recorded value sags for a while during the cooling, "
                               "with the drive already off, and recovers with a lag: the "
                               "reading lost for a time (a probe losing its contact), not "
                               "the input";
        out->rmse_after = sqrt(s2 / n);
        out->delta_bic = bic0 - E.bic;
        /* of the excess above the floor, on the whitened residuals (the
         * raw variance can sit at the floor for a step the base absorbed
         * half of, while its whitened residual does not); all of it when
         * the form removes more than the floor leaves */
        double excess0 = chi2_0 - (double)n * r->innov_sd * r->innov_sd;
        double removed = fmax(chi2_0 - E.chi2, 0);
        out->explains = excess0 > removed ? removed / excess0 : 1;
        size_t q = 0;
        const char *tu = m->t_unit ? m->t_unit : "s";
#define PAR(nm, un, v)                                                                     \
    do {                                                                                   \
        out->names[q] = nm;                                                                \
        out->units[q] = un;                                                                \
        out->value[q++] = v;                                                               \
    } while (0)
        switch (E.form) {
        case F_STEP:
            PAR("t_event", tu, E.shape[0]);
            PAR("offset", m->unit, E.amp[0]);
            break;
        case F_DROPOUT:
            PAR("t_event", tu, E.shape[0]);
            PAR("duration", tu, E.shape[1]);
            PAR("tau", tu, E.shape[2]);
            PAR("depth", m->unit, E.amp[0]);
            break;
        case F_TRANSIENT:
            PAR("t_event", tu, E.shape[0]);
            PAR("tau", tu, E.shape[2]);
            PAR("amplitude", m->unit, E.amp[0]);
            break;
        case F_PERIODIC:
            PAR("period", tu, E.shape[3]);
            PAR("amplitude", m->unit, hypot(E.amp[0], E.amp[1]));
            PAR("phase", "rad", atan2(E.amp[1], E.amp[0]));
            break;
        case F_GROUP:
            PAR("group", "1", E.shape[0] + 1);
            PAR("offset", m->unit, E.amp[0]);
            break;
        default:
            PAR("from", tu, E.t_lo);
            PAR("to", tu, E.t_hi);
            PAR("basis_functions", "1", (double)k);
            PAR("peak", m->unit, peak);
            break;
        }
#undef PAR
        out->np = q;
    } else {
        free(out->model);
        out->model = NULL;
    }
    free(E.u);
    free(E.u0);
    free(E.B);
    free(E.W);
    free(E.Q);
    return MF_OK;
}
