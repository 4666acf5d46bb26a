/* Segments of a recording: heat–cool–heat, isothermal holds, marked blocks.
 *
 * Where the export marks its segments (a NETZSCH `Segment` column, TA or
 * PerkinElmer stage blocks, a Bluehill cycle count) the runs of equal
 * marker are the segments.  Otherwise the temperature decides: its local
 * rate, a least-squares slope over a window of rows (so that jitter between
 * samples does not count), is compared with a threshold set by the
 * channel's own noise (the standard error of that slope for white noise of
 * the second-difference noise level) and by the scan itself (5 % of the
 * fastest sustained rate, so that a hold is not a slow ramp).  Runs shorter
 * than the window are absorbed by their neighbours.  ISO 11357-1 numbers
 * the heating and cooling runs of a programme as its segments.
 */
#include "internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "matfit/bigalloc.h"
#include "matfit/stats.h"

/* Appends segment [a, b] to *seg (its lines are the caller's to set). */
static int push(mf_segment **seg, size_t *nseg, size_t *cap, size_t a, size_t b,
                const double *T, const char *type)
{
    if (*nseg == *cap) {
        size_t c = *cap ? 2 * *cap : 8;
        mf_segment *s = realloc(*seg, c * sizeof *s);
        if (!s)
            return MF_ENOMEM;
        *seg = s;
        *cap = c;
    }
    (*seg)[(*nseg)++] = (mf_segment){a, b, -1, -1, type, T ? T[a] : NAN, T ? T[b] : NAN};
    return MF_OK;
}

/* Heating, cooling and isothermal runs of rows [0, n) of T (x: time or
 * NULL), appended to *seg with row numbers offset by off. */
/* The channel's scale: the smallest run that is a ramp, the slowest rate
 * that is one (per unit of x), and the names of rising, falling and held
 * runs. */
struct channel {
    double min_span, floor_rate;
    const char *up, *down, *hold;
};
static const struct channel temperature = {1.0, 0.02 / 60, "heating", "cooling", "isothermal"};

/* A short reversal inside one ramp — a cooling's sample warming by its own
 * crystallisation (recalescence: the TA 2920 eicosane run rises at its
 * exotherm), a heating's brief dip — is the ramp's, not a segment: the
 * rows between two runs of one direction whose span and length are both
 * under a sixth of the smaller run's take that direction.  A programme's
 * own segments are long beside any such fold.
 * Inputs:  T the temperatures; cls each row's class (+1, -1, 0), n rows;
 *          tol the least run against the ramp that is a reversal (noise)
 * Outputs: cls with such folds taken into their ramp */
static void fold_reversals(const double *T, signed char *cls, size_t n, double tol)
{
    /* prev: the last directed run [pa, pb); a run of the other direction
     * after it is remembered as the fold candidate until the next run of
     * prev's direction, or a long run, ends it */
    size_t pa = 0, pb = 0;
    int have = 0;
    for (size_t a = 0, i = 1; i <= n; i++) {
        if (i < n && cls[i] == cls[a])
            continue;
        if (cls[a] != 0) {
            if (have && cls[pa] == cls[a] && a > pb) {
                /* rows [pb, a) lie between two runs of one direction */
                double lo = T[pb], hi = T[pb], back = 0, ext = T[pb - 1];
                for (size_t k = pb; k < a; k++) {
                    lo = fmin(lo, T[k]);
                    hi = fmax(hi, T[k]);
                    /* how far T runs against the ramp: a reversal, where
                     * a programme's hold between two ramps stays level */
                    ext = cls[a] < 0 ? fmin(ext, T[k]) : fmax(ext, T[k]);
                    back = fmax(back, cls[a] < 0 ? T[k] - ext : ext - T[k]);
                }
                int inner = back > tol;
                double sp = fmin(fabs(T[pb - 1] - T[pa]), fabs(T[i - 1] - T[a]));
                size_t len = (pb - pa) < (i - a) ? pb - pa : i - a;
                if (inner && hi - lo < sp / 6 && 6 * (a - pb) < len) {
                    for (size_t k = pb; k < a; k++)
                        cls[k] = cls[a];
                    a = pa; /* one run from pa on */
                }
            }
            /* a short run of the other direction does not end the ramp
             * it may be folded into */
            int fold = have && cls[pa] == -cls[a] &&
                       6 * (i - a) < pb - pa && fabs(T[i - 1] - T[a]) <
                                                   fabs(T[pb - 1] - T[pa]) / 6;
            if (!fold) {
                pa = a;
                pb = i;
                have = 1;
            }
        }
        a = i;
    }
}

/* The rows off..off+n-1 split where the temperature's rate changes sign
 * (heating, cooling, isothermal).
 * Inputs:  T, x the channels; off the first row's index in the file;
 *          n rows; ch the rates
 * Outputs: segments appended to *seg (*nseg, *cap grown)
 * Returns: MF_OK or MF_ENOMEM (the segments so far kept). */
static int by_temperature(const double *T, const double *x, size_t off, size_t n,
                          mf_segment **seg, size_t *nseg, size_t *cap,
                          const struct channel *ch)
{
    /* the scales of the thresholds - the noise, the rates' 95th
     * percentile - from at most 100,000 rows of a long record (every
     * sub-th): the estimates' own scatter is then a fraction of a percent,
     * far inside the factors (5, 6, 0.05) they are multiplied by */
    size_t sub = n > 200000 ? n / 100000 : 1;
    double sd = n >= 3 ? mf_noise_sd_diff2_every(T, n, sub) : 0;
    if (n < 3)
        return push(seg, nseg, cap, off, off + n - 1, T - off, ch->hold);
    /* the local rate by a windowed least-squares slope over rows
     * [i - w, i + w], its sums kept as the window slides (no prefix
     * arrays: the memory a million rows take is the time they take) */
    size_t w = n / 100 > 5 ? n / 100 : 5;
    if (w > 500)
        w = 500;
    double *r = mf_big_realloc(NULL, n * sizeof *r),
           *ar = mf_big_realloc(NULL, ((n + sub - 1) / sub) * sizeof *ar);
    signed char *cls = mf_big_realloc(NULL, n);
    if (!r || !ar || !cls) {
        free(r);
        free(ar);
        free(cls);
        return MF_ENOMEM;
    }
    double x0 = x ? x[0] : 0;
    double sx = 0, st = 0, sxx = 0, sxt = 0;
    size_t wa = 0, wb = 0; /* the window's rows [wa, wb) */
    for (size_t i = 0; i < n; i++) {
        size_t na = i > w ? i - w : 0, nb = i + w < n ? i + w + 1 : n;
        if (i % 8192 == 0) {
            /* summed afresh now and then: the rounding of a million
             * additions and subtractions never accumulates */
            sx = st = sxx = sxt = 0;
            wb = wa = na;
        }
        for (; wb < nb; wb++) {
            double xi = (x ? x[wb] : (double)wb) - x0, ti = T[wb] - T[0];
            sx += xi;
            st += ti;
            sxx += xi * xi;
            sxt += xi * ti;
        }
        for (; wa < na; wa++) {
            double xi = (x ? x[wa] : (double)wa) - x0, ti = T[wa] - T[0];
            sx -= xi;
            st -= ti;
            sxx -= xi * xi;
            sxt -= xi * ti;
        }
        double m = (double)(wb - wa);
        double den = sxx - sx * sx / m;
        r[i] = den > 0 ? (sxt - sx * st / m) / den : 0;
        if (i % sub == 0)
            ar[i / sub] = fabs(r[i]);
    }
    size_t nar = (n + sub - 1) / sub;
    double dxm = x && n > 1 ? fabs(x[n - 1] - x[0]) / (double)(n - 1) : 1;
    if (!(dxm > 0))
        dxm = 1;
    /* the 95th percentile by selection, not a sort: linear in the rows */
    double p95 = mf_select(ar, nar, (size_t)(0.95 * (double)(nar - 1)));
    double m = (double)(2 * w + 1);
    double se = sd * sqrt(12.0 / (m * m * m)) / dxm;
    /* a programme's slowest ramp is ~0.01 K/min (micro-DSC 0.1 K/min and
     * up): below 0.02 K/min = 3.3e-4 K/s a run is a hold */
    double floor_rate = x ? ch->floor_rate : 0;
    double th = fmax(fmax(5 * se, 0.05 * p95), floor_rate);
    for (size_t i = 0; i < n; i++)
        cls[i] = r[i] > th ? 1 : r[i] < -th ? -1 : 0;
    /* absorb runs shorter than the window into the run before them (the
     * first run into the one after it), until none is left */
    for (int pass = 0; pass < 8; pass++) {
        int changed = 0;
        size_t a = 0;
        for (size_t i = 1; i <= n; i++) {
            if (i < n && cls[i] == cls[a])
                continue;
            if (i - a < w && !(a == 0 && i == n)) {
                int to = a > 0 ? cls[a - 1] : cls[i];
                for (size_t k = a; k < i; k++)
                    cls[k] = to;
                changed = 1;
            }
            a = i;
        }
        if (!changed)
            break;
    }
    /* a ramp of under 1 K is a controller settling, not a segment */
    for (size_t a = 0, i = 1; i <= n; i++)
        if (i == n || cls[i] != cls[a]) {
            if (cls[a] != 0 && fabs(T[i - 1] - T[a]) < ch->min_span)
                for (size_t k = a; k < i; k++)
                    cls[k] = 0;
            a = i;
        }
    if (ch == &temperature) {
        double lo = T[0], hi = T[0];
        for (size_t i = 1; i < n; i++) {
            lo = fmin(lo, T[i]);
            hi = fmax(hi, T[i]);
        }
        fold_reversals(T, cls, n, fmax(6 * sd, 1e-4 * (hi - lo)));
    }
    int rc = MF_OK;
    size_t a = 0;
    for (size_t i = 1; i <= n && rc == MF_OK; i++)
        if (i == n || cls[i] != cls[a]) {
            const char *type = cls[a] > 0 ? ch->up : cls[a] < 0 ? ch->down : ch->hold;
            rc = push(seg, nseg, cap, off + a, off + i - 1, T - off, type);
            a = i;
        }
    free(r);
    free(ar);
    free(cls);
    return rc;
}

int mf_segments_find(const double *T, const double *x, const int *marker, size_t n,
                     int strain, mf_segment **seg, size_t *nseg)
{
    /* a strain channel: ramps of 2 % of its span or more, any rate */
    struct channel sc = {0, 0, "loading", "unloading", "hold"};
    const struct channel *ch = &temperature;
    if (strain && T && n) {
        double lo = T[0], hi = T[0];
        for (size_t i = 1; i < n; i++) {
            lo = T[i] < lo ? T[i] : lo;
            hi = T[i] > hi ? T[i] : hi;
        }
        sc.min_span = 0.02 * (hi - lo);
        ch = &sc;
    }
    *seg = NULL;
    *nseg = 0;
    size_t cap = 0;
    if (n == 0)
        return MF_OK;
    int marked = 0;
    for (size_t i = 0; marker && i < n; i++)
        if (marker[i] != marker[0])
            marked = 1;
    if (!marked && T)
        return by_temperature(T, x, 0, n, seg, nseg, &cap, ch);
    /* marked blocks, each divided by its temperature where there is one */
    size_t a = 0;
    for (size_t i = 1; i <= n; i++)
        if (i == n || (marker && marker[i] != marker[a])) {
            int rc = T ? by_temperature(T + a, x ? x + a : NULL, a, i - a, seg, nseg, &cap, ch)
                       : push(seg, nseg, &cap, a, i - 1, NULL, "block");
            if (rc != MF_OK)
                return MF_ENOMEM;
            a = i;
        }
    return MF_OK;
}
