/* Detection limits (include/matfit/diagnose.h): how weak an effect this
 * recording's noise and protocol would still show.  Each mechanism is
 * injected into the base fit at a strength s, AR(1) noise of the
 * recording's own floor is added (common realisations for every s), and
 * the detector runs: the base fit, the located mismatch (the pipeline's
 * own mf_diag_locate), the mechanism's fit and its ΔBIC ≥ 10 (the rivals
 * are left out: the question is whether the effect is seen, not whether
 * it is told from the others).  The base is fitted once to each noise-free
 * injected curve (what it absorbs of the effect); each noisy realisation
 * then has its floor estimated from the data as the pipeline does (the
 * third differences, the ordinary fit's residuals), and its fits are
 * linearised about that base fit (Gauss–Newton): the base fit's residual
 * is the whitened data less its projection on the base Jacobian, the
 * mechanism's the noise less its projection on the joint Jacobian.  That
 * is exact to first order in the noise, and makes each realisation cost
 * O(n·p²), so that many are affordable; the test (tests/test_diagnose.c) holds the limits against
 * the full nonlinear diagnosis of generated recordings.  The limit is the
 * strength seen in half the realisations, by bisection in log s. */
#include "matfit/diagnose.h"

#include <math.h>
#include <pthread.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* splitmix64, and normal deviates by Box–Muller: a seeded stream with no
 * allocation, the same on every platform */
static double unif(uint64_t *x)
{
    uint64_t z = (*x += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    z ^= z >> 31;
    return ((double)(z >> 11) + 0.5) / 9007199254740992.0;
}

static double gauss(uint64_t *x)
{
    double u1 = unif(x), u2 = unif(x);
    return sqrt(-2 * log(u1)) * cos(2 * M_PI * u2);
}

struct lim {
    const mf_diag_model *m;
    const mf_diag_result *r;
    size_t k, n, nb;
    unsigned R;
    double probe[3];          /* the mechanism's extras at strength 0 */
    double known;             /* a strength the recording shows the
                               * mechanism at (its verdict's), NAN: none */
    double yr[2], tr[2];      /* the recording's range of y and of t */
    size_t first, stride;     /* the mechanisms this worker takes */

    double *mu0, *mu, *delta, *y, *work, *u, *e;  /* [n] */
    double *noise;            /* [R·n] raw AR(1) noise realisations */
    double *J;                /* [nb·n] the base's raw Jacobian at the base fit */
    size_t nj;                /* its columns (the free parameters) */
    double *Jw;               /* [nb·n] J whitened by the recording's φ */
    double JtJ[MF_DIAG_MAXP][MF_DIAG_MAXP]; /* Jwᵀ·Jw: the chord steps' matrix */
    double *T;                /* [3·n] the mechanism's raw Jacobian at s */
    size_t nt;
    double *Q;                /* [(nb + 3)·n] orthonormal, whitened: scratch */
    double *Qraw;             /* [nb·n] the base's raw Jacobian, orthonormal */
    size_t rank_raw;
};

/* The mechanism's parameters at strength s (base, then its extras). */
static void params_at(const struct lim *L, double s, double *p)
{
    const mf_mechanism *me = &L->m->mech[L->k];
    memcpy(p, L->r->base_p, L->nb * sizeof *p);
    for (size_t j = 0; j < me->nextra; j++)
        p[L->nb + j] = L->probe[j];
    p[L->nb + me->strength] = me->nested[me->strength] + me->sign * s;
}

/* The detector on realisation q at strength s (the injected curve less
 * its base fit in L->delta, the mechanism's Jacobian in L->T): the floor
 * estimated from the data as the pipeline estimates it, the base fit and
 * the mechanism's fit linearised.  1 seen, 0 not. */
static int detect(struct lim *L, size_t q)
{
    const mf_diag_model *m = L->m;
    const mf_mechanism *me = &m->mech[L->k];
    size_t n = L->n, nb = L->nb;
    const double *e_q = L->noise + q * n;
    for (size_t i = 0; i < n; i++)
        L->y[i] = L->mu[i] + e_q[i];
    double sd, phi = 0, isd;
    if (m->floor) {
        /* the kind's own (white) floor */
        if (m->floor(m->ctx, L->y, n, &sd) != 0 || !(sd > 0))
            return 0;
        isd = sd;
    } else {
        mf_diag_floor(L->y, n, m->quiet_end, &sd, &phi, &isd);
        /* the ordinary fit's residual refines the floor */
        for (size_t i = 0; i < n; i++)
            L->e[i] = L->delta[i] + e_q[i];
        mf_diag_project_out(L->Qraw, L->rank_raw, L->e, n);
        mf_diag_refine_floor(L->y, L->e, n, &sd, &phi, &isd);
    }
    /* the whitened base fit's residual, and its raw form */
    size_t rank = mf_diag_orthonormal(L->J, L->nj, phi, 1, L->Q, 0, n);
    for (size_t i = 0; i < n; i++)
        L->work[i] = L->delta[i] + e_q[i];
    mf_diag_whiten(L->work, L->u, n, phi);
    mf_diag_project_out(L->Q, rank, L->u, n);
    double chi2_b = 0;
    for (size_t i = 0; i < n; i++)
        chi2_b += L->u[i] * L->u[i];
    mf_diag_unwhiten(L->u, L->e, n, phi);
    size_t nreg;
    if (!mf_diag_locate(m->t, L->e, L->u, n, sd, phi, isd, sqrt(chi2_b / n), &nreg, NULL, NULL,
                        NULL, NULL, NULL))
        return 0;
    /* the mechanism's fit: the noise less its projection on the joint
     * Jacobian */
    size_t rank_m = mf_diag_orthonormal(L->T, L->nt, phi, 1, L->Q, rank, n);
    mf_diag_whiten(e_q, L->u, n, phi);
    mf_diag_project_out(L->Q, rank_m, L->u, n);
    double chi2_m = 0;
    for (size_t i = 0; i < n; i++)
        chi2_m += L->u[i] * L->u[i];
    double dbic = mf_diag_bic(chi2_b, n, nb) -
                  mf_diag_bic(fmax(chi2_m, 1e-300), n, nb + me->nextra);
    return dbic >= 10;
}

/* The base fit to the noise-free injected curve L->mu, whitened by the
 * recording's φ: chord Gauss–Newton steps with the base's Jacobian at the
 * base fit (L->Jw, its normal matrix L->JtJ, both fixed), each one
 * simulation, from the base fit; what it cannot absorb into L->delta.
 * Nonzero when the base cannot be simulated. */
static int absorb(struct lim *L)
{
    const mf_diag_model *m = L->m;
    size_t n = L->n, nj = L->nj;
    double p[MF_DIAG_NP], A[MF_DIAG_MAXP][MF_DIAG_MAXP + 1];
    memcpy(p, L->r->base_p, L->nb * sizeof *p);
    const double *Jw = L->Jw;
    double prev = HUGE_VAL;
    for (int it = 0; it < 6; it++) {
        if (m->simulate(m->ctx, 0, p, L->work) != 0)
            return -1;
        for (size_t i = 0; i < n; i++)
            L->delta[i] = L->mu[i] - L->work[i];
        mf_diag_whiten(L->delta, L->u, n, L->r->phi);
        double ss = 0;
        for (size_t i = 0; i < n; i++)
            ss += L->u[i] * L->u[i];
        if (!(ss < prev * (1 - 1e-4)) || nj == 0)
            break; /* no longer improving */
        prev = ss;
        for (size_t a = 0; a < nj; a++) {
            memcpy(A[a], L->JtJ[a], nj * sizeof A[a][0]);
            double d = 0;
            for (size_t i = 0; i < n; i++)
                d += Jw[a * n + i] * L->u[i];
            A[a][nj] = d;
        }
        double step[MF_DIAG_MAXP];
        if (mf_diag_solve(&A[0][0], MF_DIAG_MAXP + 1, nj, step) != 0)
            break;
        for (size_t a = 0, c = 0; a < L->nb; a++)
            if (!m->base[a].fixed)
                p[a] += step[c++];
    }
    return 0;
}

/* Whether at least half of the realisations see strength s (stopping as
 * soon as the count decides); −1 when s cannot be simulated. */
static int seen(struct lim *L, double s)
{
    const mf_diag_model *m = L->m;
    const mf_mechanism *me = &m->mech[L->k];
    size_t nb = L->nb;
    double p[MF_DIAG_NP];
    params_at(L, s, p);
    unsigned mask = 1u << L->k;
    if (m->simulate(m->ctx, mask, p, L->mu) != 0)
        return -1;
    /* what the base fit makes of the noise-free injected curve (it absorbs
     * what it can: a mechanism's nested value need not be the base at the
     * base's own parameters), then linearised about that */
    if (absorb(L) != 0)
        return -1;
    L->nt = mf_diag_jacobian(L->m, mask, p, nb, nb + me->nextra, L->mu, L->T);
    if (L->nt == (size_t)-1)
        return -1;
    unsigned yes = 0, no = 0;
    for (size_t q = 0; q < L->R && 2 * yes < L->R && 2 * no <= L->R; q++) {
        if (detect(L, q))
            yes++;
        else
            no++;
    }
    return 2 * yes >= L->R;
}

static void one_limit(struct lim *L, mf_diag_limit *out)
{
    const mf_mechanism *me = &L->m->mech[L->k];
    size_t j = me->strength;
    double top = me->sign > 0 ? me->hi[j] - me->nested[j] : me->nested[j] - me->lo[j];
    out->mech = me;
    out->parameter = me->names[j];
    out->unit = me->units[j];
    out->value = NAN;
    out->largest = top;
    /* up from a thirtieth of the typical size by factors of 3 to the first
     * strength seen (down instead while the first is seen), then
     * bisection in log s to 5 %.  The search goes up, not down from the
     * bound: a detection need not be monotone at large strengths (an
     * encapsulation whose mass dwarfs the sample's looks lumped again) */
    double lo = fmin(me->typical / 27, top), hi = lo;
    if (seen(L, lo) == 1) {
        int steps = 0;
        do {
            hi = lo;
            lo /= 3;
            if (++steps > 12)
                return; /* seen at any strength: the detector is not working */
        } while (seen(L, lo) == 1);
    } else {
        do {
            if (hi >= top)
                return; /* not seen up to the largest: no limit (NAN) */
            lo = hi;
            hi = fmin(3 * hi, top);
            /* the strength the recording itself shows is a rung too: the
             * ladder must not step over where it is seen */
            if (L->known > lo && L->known < hi && seen(L, L->known) == 1)
                hi = L->known;
        } while (seen(L, hi) != 1);
    }
    while (hi / lo > 1.05) {
        double mid = sqrt(lo * hi);
        if (seen(L, mid) == 1)
            hi = mid;
        else
            lo = mid;
    }
    out->value = sqrt(lo * hi);
}

/* A worker's own scratch (the injected curve, its residuals, the
 * mechanism's Jacobian, the orthonormal columns); nonzero when one could
 * not be had (scratch_free releases what was). */
static int scratch_alloc(struct lim *L)
{
    size_t n = L->n;
    double **v[] = {&L->mu, &L->delta, &L->y, &L->work, &L->u, &L->e};
    int bad = 0;
    for (size_t i = 0; i < sizeof v / sizeof v[0]; i++)
        bad |= !(*v[i] = malloc(n * sizeof **v[i]));
    bad |= !(L->T = malloc(3 * n * sizeof *L->T));
    bad |= !(L->Q = malloc((L->nb + 3) * n * sizeof *L->Q));
    return bad;
}

static void scratch_free(struct lim *L)
{
    free(L->mu);
    free(L->delta);
    free(L->y);
    free(L->work);
    free(L->u);
    free(L->e);
    free(L->T);
    free(L->Q);
}

/* The limits of mechanisms first, first + stride, ... into r->limit[k]
 * (L's scratch its own; the rest shared and read only).  The verdict's
 * mechanisms are probed at this recording's own values of their other
 * parameters (the coupling of a second mass, a step's temperature): the
 * limit is then of the effect as it is here, and a mechanism named is
 * never one said to be below seeing. */
static void *limits_worker(void *arg)
{
    struct lim *L = arg;
    const mf_diag_model *m = L->m;
    mf_diag_result *r = (mf_diag_result *)L->r;
    const mf_diag_candidate *named =
        r->best >= 0 && strcmp(r->verdict, "none") != 0 && strcmp(r->verdict, "unexplained") != 0
            ? &r->cand[r->best]
            : NULL;
    for (size_t k = L->first; k < m->nmech && k < MF_DIAG_MAXMECH; k += L->stride) {
        const mf_mechanism *me = &m->mech[k];
        L->k = k;
        for (size_t j = 0; j < me->nextra; j++)
            L->probe[j] = isnan(me->probe[j])   ? 0.5 * (L->yr[0] + L->yr[1])
                          : isinf(me->probe[j]) ? 0.5 * (L->tr[0] + L->tr[1])
                                                : me->probe[j];
        L->known = NAN;
        if (named && (named->mask & (1u << k))) {
            size_t off = mf_diag_offset(m, named->mask, k);
            for (size_t j = 0; j < me->nextra; j++)
                if (j != me->strength && isfinite(named->p[off + j]))
                    L->probe[j] = named->p[off + j];
            L->known = me->sign * (named->p[off + me->strength] - me->nested[me->strength]);
        }
        mf_diag_limit *lim = &r->limit[k];
        one_limit(L, lim);
        /* the verdict names it at `known`: the limit is at most that (the
         * linearised detector can miss what the full diagnosis sees), and
         * is said to be a bound, never "not seen" */
        lim->at_most = isfinite(L->known) && L->known > 0 && !(lim->value <= L->known);
        if (lim->at_most)
            lim->value = L->known;
        lim->advise = !(lim->value <= me->typical);
    }
    return NULL;
}

int mf_diag_limits(const mf_diag_model *m, const mf_diag_options *o, mf_diag_result *r,
                   mf_error *err)
{
    size_t n = m->n, nb = m->nbase;
    unsigned R = o->replicates < 3 ? 3 : o->replicates;
    struct lim L = {.m = m, .r = r, .n = n, .nb = nb, .R = R};
    int rc = MF_OK, oom = scratch_alloc(&L) != 0;
    L.mu0 = malloc(n * sizeof *L.mu0);
    L.noise = malloc((size_t)R * n * sizeof *L.noise);
    L.J = malloc((nb ? nb : 1) * n * sizeof *L.J);
    L.Jw = malloc((nb ? nb : 1) * n * sizeof *L.Jw);
    L.Qraw = malloc((nb ? nb : 1) * n * sizeof *L.Qraw);
    r->nlimits = 0;
    if (oom || !L.mu0 || !L.noise || !L.J || !L.Jw || !L.Qraw) {
        rc = mf_fail(err, MF_ENOMEM, "out of memory");
        goto done;
    }
    if (m->simulate(m->ctx, 0, r->base_p, L.mu0) != 0)
        goto done; /* the base cannot be simulated: no limits */
    L.nj = mf_diag_jacobian(L.m, 0, r->base_p, 0, nb, L.mu0, L.J);
    if (L.nj == (size_t)-1)
        goto done;
    L.rank_raw = mf_diag_orthonormal(L.J, L.nj, 0, 0, L.Qraw, 0, n);
    /* the chord steps' Jacobian and normal matrix, fixed for the record */
    for (size_t c = 0; c < L.nj; c++)
        mf_diag_whiten(L.J + c * n, L.Jw + c * n, n, r->phi);
    for (size_t a = 0; a < L.nj; a++)
        for (size_t b = a; b < L.nj; b++) {
            double d = 0;
            for (size_t i = 0; i < n; i++)
                d += L.Jw[a * n + i] * L.Jw[b * n + i];
            L.JtJ[a][b] = L.JtJ[b][a] = d;
        }
    /* the noise realisations, common to every strength and mechanism:
     * AR(1) of the recording's own floor */
    uint64_t x = 0x6d61746669740000ULL ^ (uint64_t)o->seed;
    for (size_t q = 0; q < R; q++) {
        double e = 0;
        for (size_t i = 0; i < n; i++) {
            double g = gauss(&x);
            e = i ? r->phi * e + r->innov_sd * g : r->noise_sd * g;
            L.noise[q * n + i] = e;
        }
    }
    double ymin = HUGE_VAL, ymax = -HUGE_VAL, tmin = HUGE_VAL, tmax = -HUGE_VAL;
    for (size_t i = 0; i < n; i++) {
        ymin = fmin(ymin, m->y[i]);
        ymax = fmax(ymax, m->y[i]);
        tmin = fmin(tmin, m->t[i]);
        tmax = fmax(tmax, m->t[i]);
    }
    L.yr[0] = ymin;
    L.yr[1] = ymax;
    L.tr[0] = tmin;
    L.tr[1] = tmax;
    size_t nk = m->nmech < MF_DIAG_MAXMECH ? m->nmech : MF_DIAG_MAXMECH;
    /* the mechanisms on two threads where asked (odd ones on the second,
     * its own scratch; the limits the same either way) */
    struct lim L2 = L;
    L2.first = 1;
    L2.stride = 2;
    pthread_t th;
    int two = o->threads > 1 && nk > 1 && scratch_alloc(&L2) == 0;
    two = two && pthread_create(&th, NULL, limits_worker, &L2) == 0;
    L.first = 0;
    L.stride = two ? 2 : 1; /* without the second: every mechanism here */
    limits_worker(&L);
    if (two)
        pthread_join(th, NULL);
    if (o->threads > 1 && nk > 1)
        scratch_free(&L2);
    r->nlimits = nk;
done:
    scratch_free(&L);
    free(L.mu0);
    free(L.noise);
    free(L.J);
    free(L.Jw);
    free(L.Qraw);
    return rc;
}
