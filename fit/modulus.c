/* Young's modulus per specimen (ISO 527-1, ASTM D638) and E(T) through the
 * glass transition (include/matfit/modulus.h). */
#include "matfit/modulus.h"
#include "matfit/constants.h"

#include <gsl/gsl_cdf.h>
#include <math.h>

#include "matfit/guard.h"
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "matfit/forms.h"
#include "matfit/import.h"
#include "matfit/stats.h"

void mf_specimen_options_default(mf_specimen_options *o)
{
    o->method = MF_MODULUS_CHORD;
    o->chord_lo = 0.0005;
    o->chord_hi = 0.0025;
    o->toe = -1;
}

/* Slope by least squares over the points with x in [lo, hi]. */
static void line_lack_of_fit(const double *e, const double *s, size_t n, double a, double b,
                             mf_specimen *sp);

static int slope_in(const double *x, const double *y, size_t n, double lo,
                    double hi, double *b, double *se, double *r2, size_t *np,
                    double *a)
{
    size_t i0 = 0;
    while (i0 < n && x[i0] < lo)
        i0++;
    size_t i1 = i0;
    while (i1 < n && x[i1] <= hi)
        i1++;
    *np = i1 - i0;
    return mf_linreg(x + i0, y + i0, i1 - i0, b, se, a, r2);
}

/* The linear part of the initial loading (ASTM D638 X1): local slopes of
 * overlapping windows; the plateau slope is the median of those within
 * 10 % of the steepest (the maximum alone is picked by the noise); the
 * linear part runs over the contiguous windows that agree with it, and one
 * regression over all of it gives the line whose zero-stress strain is the
 * toe-compensated origin.
 * Inputs:  e, s[n] strain and stress; smax the strength; win the window
 * Outputs: *slope, *origin, the range [*lo, *hi] (NAN when none)
 * Returns: nothing. */
static void linear_part(const double *e, const double *s, size_t n,
                        double smax, double win, double *slope,
                        double *origin, double *lo, double *hi)
{
    size_t cap = 64, nw = 0;
    double *wk = malloc(cap * sizeof *wk), *wse = malloc(cap * sizeof *wse);
    size_t *wi = malloc(cap * sizeof *wi), *wj = malloc(cap * sizeof *wj);
    *slope = NAN;
    *origin = 0;
    *lo = *hi = e[0];
    for (size_t i = 0; wk && wse && wi && wj && i < n && s[i] < 0.6 * smax;) {
        size_t j = i;
        while (j < n && e[j] < e[i] + win)
            j++;
        double k, se;
        if (j - i >= 8 && mf_linreg(e + i, s + i, j - i, &k, &se, NULL, NULL) == 0) {
            if (nw == cap) {
                cap *= 2;
                double *a1 = realloc(wk, cap * sizeof *wk), *a2 = realloc(wse, cap * sizeof *wse);
                size_t *a3 = realloc(wi, cap * sizeof *wi), *a4 = realloc(wj, cap * sizeof *wj);
                if (a1) wk = a1;
                if (a2) wse = a2;
                if (a3) wi = a3;
                if (a4) wj = a4;
                if (!a1 || !a2 || !a3 || !a4)
                    break;
            }
            wk[nw] = k;
            wse[nw] = se;
            wi[nw] = i;
            wj[nw++] = j;
        }
        size_t step = (j - i) / 4;
        i += step ? step : 1;
    }
    if (nw > 0) {
        double kmax = -HUGE_VAL;
        for (size_t w = 0; w < nw; w++)
            kmax = fmax(kmax, wk[w]);
        double *top = malloc(nw * sizeof *top);
        size_t nt = 0;
        for (size_t w = 0; top && w < nw; w++)
            if (wk[w] >= 0.9 * kmax)
                top[nt++] = wk[w];
        double kref = nt ? mf_median(top, nt) : kmax;
        free(top);
        size_t first = nw, last = nw;
        for (size_t w = 0; w < nw; w++) {
            int agrees = wk[w] >= kref - fmax(0.03 * kref, 2 * wse[w]);
            if (agrees && first == nw)
                first = last = w;
            else if (agrees && first < nw && last == w - 1)
                last = w;
            else if (first < nw && w > last + 2)
                break; /* the contiguous run has ended */
        }
        if (first < nw) {
            size_t i0 = wi[first], i1 = wj[last];
            double b, a;
            if (mf_linreg(e + i0, s + i0, i1 - i0, &b, NULL, &a, NULL) == 0 && b > 0) {
                *slope = b;
                *origin = -a / b;
                *lo = e[i0];
                *hi = e[i1 - 1];
            }
        }
    }
    free(wk);
    free(wse);
    free(wi);
    free(wj);
}

/* Strain and engineering stress (Pa) of a tensile recording: given
 * directly, or from force and extension with the specimen's geometry
 * (ASTM D638 §11: stress on the original cross-section, strain on the
 * gauge length).  The caller frees both arrays. */
/* The machine's displacement at each force, from its compliance table
 * (force, displacement), interpolated linearly and extended beyond the
 * table by its end segments.  disp[i] for F[i].
 * Inputs:  ds the recording (the table's relative path is from its folder);
 *          file the table; F[n] the recording's forces
 * Outputs: disp[n]
 * Returns: MF_OK; MF_EIO (the table cannot be read), MF_EINPUT naming the
 *          table (no force and displacement, a force that does not rise). */
static int compliance_table(mf_dataset *ds, const char *file, const double *F,
                            size_t n, double *disp, mf_error *err)
{
    char path[1024];
    const char *raw = mf_dataset_path(ds), *slash = strrchr(raw, '/');
    if (file[0] != '/' && slash)
        snprintf(path, sizeof path, "%.*s/%s", (int)(slash - raw), raw, file);
    else
        snprintf(path, sizeof path, "%s", file);
    mf_read_opts o = {0};
    o.kind = "tensile";
    o.no_sidecar = 1;
    mf_dataset *t = NULL;
    int rc = mf_dataset_open(path, &o, MF_READ_LENIENT, &t, err);
    if (rc == MF_EIO)
        return rc; /* not there, not readable: said as such */
    const double *tf = NULL, *tx = NULL;
    for (int pass = 0; pass < 2; pass++) {
        if (pass == 1) {
            /* named otherwise, or not named: two columns in order, force
             * then displacement */
            static const char *const bypos[] = {"force_N=#1", "extension_mm=#2"};
            mf_dataset_free(t);
            t = NULL;
            o.map = bypos;
            o.nmap = 2;
            mf_error e2 = {0};
            if (mf_dataset_open(path, &o, MF_READ_LENIENT, &t, &e2) != MF_OK)
                break;
            rc = MF_OK;
        }
        if (rc != MF_OK && pass == 0)
            continue;
        tf = mf_dataset_has(t, "force_N") ? mf_dataset_column(t, "force_N", NULL) : NULL;
        tx = mf_dataset_has(t, "extension_mm") ? mf_dataset_column(t, "extension_mm", NULL)
                                               : NULL;
        if (tf && tx)
            break;
    }
    size_t m = t ? mf_dataset_rows(t) : 0;
    if (!tf || !tx || m < 2) {
        mf_dataset_free(t);
        return mf_fail(err, MF_EINPUT,
                       "%s: a machine compliance table needs a force column (force_N, Force, "
                       "Load) and a displacement column (extension_mm, Displacement, "
                       "system_displacement_mm, Deflection), or two columns in that order, "
                       "and two rows at least (for %s)",
                       path, raw);
    }
    for (size_t k = 1; k < m; k++)
        if (!(tf[k] > tf[k - 1])) {
            long line = mf_dataset_row_line(t, k);
            mf_dataset_free(t);
            return mf_fail(err, MF_EINPUT,
                           "%s:%ld: the compliance table's force does not increase; "
                           "expected rows in increasing force",
                           path, line);
        }
    for (size_t i = 0; i < n; i++) {
        size_t k = 1;
        while (k + 1 < m && tf[k] < F[i])
            k++;
        double w = (F[i] - tf[k - 1]) / (tf[k] - tf[k - 1]);
        disp[i] = tx[k - 1] + w * (tx[k] - tx[k - 1]);
    }
    mf_dataset_free(t);
    return MF_OK;
}

int mf_tensile_curve(mf_dataset *ds, double **strain, double **stress_Pa,
                     size_t *nrows, mf_error *err)
{
    int rc;
    size_t n = mf_dataset_rows(ds);
    double *e = malloc((n ? n : 1) * sizeof *e), *s = malloc((n ? n : 1) * sizeof *s);
    if (!e || !s) {
        free(e);
        free(s);
        return mf_fail(err, MF_ENOMEM, "out of memory");
    }
    double K;
    const char *table = mf_dataset_meta_string(ds, "machine_compliance");
    int stiff = mf_dataset_meta_string(ds, "machine_stiffness_N_per_mm") != NULL;
    if (stiff && (rc = mf_dataset_meta_number(ds, "machine_stiffness_N_per_mm", &K, err))) {
        free(e);
        free(s);
        return rc;
    }
    if (stiff && !(K > 0)) {
        free(e);
        free(s);
        return mf_fail(err, MF_EINPUT, "%s: machine_stiffness_N_per_mm = %g; expected a "
                       "positive stiffness", mf_dataset_path(ds), K);
    }
    int machine = stiff || table;
    if (machine && !(mf_dataset_has(ds, "extension_mm") && mf_dataset_has(ds, "force_N"))) {
        free(e);
        free(s);
        return mf_fail(err, MF_EINPUT,
                       "%s: a machine compliance correction applies to a crosshead "
                       "extension, and the file has no extension_mm and force_N",
                       mf_dataset_path(ds));
    }
    if (!machine && mf_dataset_has(ds, "strain") && mf_dataset_has(ds, "stress_MPa")) {
        const double *ce = mf_dataset_column(ds, "strain", err);
        const double *cs = ce ? mf_dataset_response(ds, "stress_MPa", err) : NULL;
        if (!cs) {
            free(e);
            free(s);
            return MF_EINPUT;
        }
        for (size_t i = 0; i < n; i++) {
            e[i] = ce[i];
            s[i] = cs[i] * 1e6;
        }
    } else {
        double L, W, t;
        if ((rc = mf_dataset_meta_number(ds, "gauge_length_mm", &L, err)) ||
            (rc = mf_dataset_meta_number(ds, "width_mm", &W, err)) ||
            (rc = mf_dataset_meta_number(ds, "thickness_mm", &t, err))) {
            free(e);
            free(s);
            return rc;
        }
        const double *x = mf_dataset_column(ds, "extension_mm", err);
        const double *F = mf_dataset_response(ds, "force_N", err);
        if (!x || !F) {
            free(e);
            free(s);
            return MF_EINPUT;
        }
        /* the crosshead moves by the specimen's extension plus the
         * machine's own deflection (ASTM D638 §A: compliance) */
        if (table && (rc = compliance_table(ds, table, F, n, e, err)) != MF_OK) {
            free(e);
            free(s);
            return rc;
        }
        /* extension from the first row: an export's crosshead position is
         * not zeroed at the start of the test */
        double x0 = n ? x[0] - (table ? e[0] : stiff ? F[0] / K : 0) : 0;
        for (size_t i = 0; i < n; i++) {
            double xm = table ? e[i] : stiff ? F[i] / K : 0;
            e[i] = (x[i] - xm - x0) / L;
            s[i] = F[i] / (W * t) * 1e6; /* N/mm² = MPa */
        }
    }
    *strain = e;
    *stress_Pa = s;
    *nrows = n;
    return MF_OK;
}

/* The first loading of a recording, at the scale of the strain's trend:
 * jitter between samples (an extensometer, a compliance-corrected
 * crosshead) is not an unloading; a fall of the trend (a moving mean of
 * 2H+1 rows) below its running maximum by more than six noise sd (or 1e-4
 * of the span) is.  Returns the rows of the first loading. */
static size_t first_loading(const double *e, size_t n)
{
    mf_trend_fall f;
    if (n < 3 || mf_trend_first_fall(e, n, &f) != 0)
        return n;
    return f.at;
}

/* Where an extensometer came off: its strain frozen (unchanged) for 20
 * rows or more while the stress over that run still rises by more than
 * ten noise sd; n if never. */
static size_t extensometer_off(const double *e, const double *s, size_t n)
{
    double noise = -1; /* the stress noise, when a frozen run is found */
    for (size_t i = 1; i < n;) {
        size_t j = i;
        while (j < n && e[j] == e[i - 1])
            j++;
        if (j - i >= 20) {
            double top = s[i - 1];
            for (size_t k = i; k < j; k++)
                top = fmax(top, s[k]);
            if (noise < 0)
                noise = n >= 3 ? mf_noise_sd_diff2(s, n) : 0;
            if (top - s[i - 1] > 10 * noise)
                return i - 1;
        }
        i = j > i ? j : i + 1;
    }
    return n;
}

/* Where a recording's strain comes from (ASTM D638 sec. 5.2: the modulus
 * needs an extensometer; a crosshead also measures the machine, grips and
 * load train): sp->strain_source said, sp->crosshead_uncorrected set when
 * the crosshead is all there is and no compliance is given.  A strain
 * column is a crosshead's when the reader derived it from the extension
 * or the metadata says so (strain_source = crosshead). */
static void strain_source(mf_dataset *ds, mf_specimen *sp)
{
    int machine = mf_dataset_meta_string(ds, "machine_stiffness_N_per_mm") ||
                  mf_dataset_meta_string(ds, "machine_compliance");
    int crosshead = !(mf_dataset_has(ds, "strain") && mf_dataset_has(ds, "stress_MPa")) ||
                    machine;
    const mf_source *src = mf_dataset_source(ds);
    for (size_t k = 0; src && k < src->ncols; k++)
        if (strcmp(src->cols[k].contract, "strain") == 0 && !src->cols[k].header[0] &&
            strstr(src->cols[k].how, "extension_mm"))
            crosshead = 1;
    const char *stated = mf_dataset_meta_string(ds, "strain_source");
    if (stated && (strstr(stated, "crosshead") || strstr(stated, "position")))
        crosshead = 1;
    sp->crosshead_uncorrected = crosshead && !machine;
    snprintf(sp->strain_source, sizeof sp->strain_source, "%s",
             !crosshead ? "the file's strain column (an extensometer's, as taken)"
             : machine  ? "the crosshead, corrected for the machine's compliance"
                        : "the crosshead over the gauge length, no machine compliance "
                          "given");
    sp->gauge_length_mm = sp->area_mm2 = NAN;
    double L, W, t;
    if (mf_dataset_meta_number_or(ds, "gauge_length_mm", NAN, &L, NULL) == MF_OK)
        sp->gauge_length_mm = L;
    if (mf_dataset_meta_number_or(ds, "width_mm", NAN, &W, NULL) == MF_OK &&
        mf_dataset_meta_number_or(ds, "thickness_mm", NAN, &t, NULL) == MF_OK)
        sp->area_mm2 = W * t;
}

/* A machine compliance table whose first rows take up more slack than
 * the recording did (a steep take-up measured on another set-up): the
 * corrected strain falls while the force rises, to a minimum, and the
 * over-correction goes on shrinking until the table's own take-up ends.
 * Those rows are the table's residue, not the specimen: the curve is read
 * from where the table's compliance has reached its linear part (its
 * local slope within 25 % of its last segment's, ASTM D638 §A1: the
 * machine's linear compliance is what the correction may assume), its
 * strain counted from there.
 * Inputs:  e, s the curve (*n rows), *imax its maximum stress's row
 * Outputs: e, s shifted to start there, *n and *imax with them; *force the
 *          force at the new start (N)
 * Returns: MF_OK with *row0 the rows dropped (0 where no table is used, or
 *          the strain does not fall beyond 3x its noise before half the
 *          strength: a later fall is an unloading, the branch's); MF_EINPUT
 *          where the table's take-up runs past half the loading (err says
 *          so: the table is not this set-up's). */
static int takeup_residue(mf_dataset *ds, double *e, double *s, size_t *n, size_t *imax,
                          size_t *row0, double *force, mf_error *err)
{
    const char *table = mf_dataset_meta_string(ds, "machine_compliance");
    *row0 = 0;
    if (!table || *n < 40)
        return MF_OK;
    size_t imin = 0;
    for (size_t i = 1; i <= *imax; i++)
        if (e[i] < e[imin])
            imin = i;
    double tol = mf_trend_tolerance(e, *imax + 1);
    if (imin < 5 || !(e[0] - e[imin] > 3 * tol) || !(s[imin] < 0.5 * s[*imax]) ||
        *n - imin < 20)
        return MF_OK;
    /* the table's local compliance at each row's force, against its last
     * segment's (piecewise linear: a central difference inside a segment) */
    const double *F = mf_dataset_response(ds, "force_N", NULL);
    size_t m = *imax + 1, start = imin;
    /* one reading of the table: each row's force either side, and two
     * forces far past the largest (the table's last segment, extended) */
    double *q = F ? malloc(4 * (m + 1) * sizeof *q) : NULL;
    if (q) {
        double *d = q + 2 * (m + 1), fmax_ = 0;
        for (size_t i = 0; i < m; i++) {
            double h = 1e-6 * (1 + fabs(F[i]));
            q[2 * i] = F[i] - h;
            q[2 * i + 1] = F[i] + h;
            fmax_ = fmax(fmax_, F[i]);
        }
        q[2 * m] = fmax_ * 10;
        q[2 * m + 1] = fmax_ * 10 + 1;
        if (compliance_table(ds, table, q, 2 * (m + 1), d, NULL) == MF_OK) {
            double cend = d[2 * m + 1] - d[2 * m];
            for (size_t i = m; i-- > imin;) {
                double c = (d[2 * i + 1] - d[2 * i]) / (q[2 * i + 1] - q[2 * i]);
                if (!(c <= 1.25 * cend)) {
                    start = i + 1;
                    break;
                }
            }
        }
        free(q);
    }
    if (start > *imax / 2 || *n - start < 20)
        /* the table still takes up slack past half the test, where this
         * recording shows none: it is not this set-up's, and no part of
         * the curve is the specimen's alone */
        return mf_fail(err, MF_EINPUT, "%s:%ld: the machine compliance table (%s) takes up "
                       "more slack than this recording shows (the corrected strain falls %.3g "
                       "%% to line %ld) and its compliance is still above its linear part's at "
                       "line %ld, past half the loading: it does not describe this set-up; "
                       "expected a table measured on it (or machine_stiffness_N_per_mm)",
                       mf_dataset_path(ds), mf_dataset_row_line(ds, 0), table,
                       100 * (e[0] - e[imin]), mf_dataset_row_line(ds, imin),
                       mf_dataset_row_line(ds, start < *n ? start : *n - 1));
    double e0 = e[start];
    *force = F ? F[start] : NAN;
    memmove(e, e + start, (*n - start) * sizeof *e);
    memmove(s, s + start, (*n - start) * sizeof *s);
    *n -= start;
    *imax -= start;
    for (size_t i = 0; i < *n; i++)
        e[i] -= e0;
    *row0 = start;
    return MF_OK;
}

/* The loading branch of a tensile curve (e, s: n rows): the first loading,
 * up to its maximum stress, before any extensometer removal; said in
 * sp->loading_note.  *nout the rows used; MF_EINPUT (fewer than 20, the
 * cause named) leaves the caller to free the curve. */
static int loading_branch(mf_dataset *ds, const double *e, const double *s, size_t n,
                          size_t imax, size_t row0, double f0, mf_specimen *sp,
                          size_t *nout, mf_error *err)
{
    const char *path = mf_dataset_path(ds);
    if (mf_dataset_meta_string(ds, "machine_stiffness_N_per_mm") ||
        mf_dataset_meta_string(ds, "machine_compliance"))
        snprintf(sp->loading_note, sizeof sp->loading_note,
                 "crosshead extension corrected for the machine's compliance");
    if (row0) {
        size_t l = strlen(sp->loading_note);
        snprintf(sp->loading_note + l, sizeof sp->loading_note - l,
                 "%sthe table's take-up exceeds the recording's: read from line %ld "
                 "(%.4g N), where it is linear", l ? "; " : "", mf_dataset_row_line(ds, row0),
                 f0);
    }
    size_t nl = first_loading(e, imax + 1);
    size_t off = extensometer_off(e, s, n);
    if (off < nl) {
        size_t l = strlen(sp->loading_note);
        snprintf(sp->loading_note + l, sizeof sp->loading_note - l,
                 "%sthe strain freezes from line %ld (an extensometer removed): "
                 "the part before it", l ? "; " : "", mf_dataset_row_line(ds, row0 + off));
        nl = off;
    } else if (nl < imax + 1) {
        size_t l = strlen(sp->loading_note);
        snprintf(sp->loading_note + l, sizeof sp->loading_note - l,
                 "%sthe first loading, to line %ld (the strain reverses there: "
                 "an unloading)", l ? "; " : "", mf_dataset_row_line(ds, row0 + nl));
    }
    imax = 0;
    for (size_t i = 0; i < nl; i++)
        if (s[i] > s[imax])
            imax = i;
    n = nl ? imax + 1 : 0;
    *nout = n;
    if (n < 20)
        /* the cause, not only the count: a stress that never rises is a
         * recording without a loading */
        return mf_fail(err, MF_EINPUT,
                       "%s: only %zu point%s up to the maximum stress (line %ld)%s%s%s%s; the "
                       "modulus needs at least 20",
                       path, n, n == 1 ? "" : "s",
                       nl ? mf_dataset_row_line(ds, row0 + imax) : 0L,
                       n <= 2 ? ": the stress does not rise from its first value (a load "
                                "channel that records nothing?)"
                              : "",
                       sp->loading_note[0] ? " (" : "", sp->loading_note,
                       sp->loading_note[0] ? "; a strain channel that moves with the "
                                             "specimen can be bound with --map)" : "");
    return MF_OK;
}

/* The strain window of the local slopes: at least the chord's width, and
 * wide enough that a window's slope is resolved to ~1 % against the noise
 * (se/k = σ·√12·√Δε / (k·w^1.5)), from a crude slope of the lower third of
 * the curve. */
static double slope_window(const mf_specimen_options *o, const double *e, const double *s,
                           size_t n, double smax, double noise)
{
    double de = (e[n - 1] - e[0]) / (double)(n - 1);
    double win = fmax(o->chord_hi - o->chord_lo, 10 * de);
    size_t m = 0;
    while (m < n && s[m] < 0.3 * smax)
        m++;
    double kc;
    if (m >= 5 && mf_linreg(e, s, m, &kc, NULL, NULL, NULL) == 0 && kc > 0) {
        double w1 = pow(noise * sqrt(12.0 * de) / (0.01 * kc), 2.0 / 3.0);
        win = fmax(win, fmin(w1, 0.5 * (e[m - 1] - e[0])));
    }
    return win;
}

/* ASTM D638 X1 toe compensation: where the start is markedly less steep
 * than the steepest part (or o->toe = 1), strains are shifted to the
 * compensated origin (sp->toe_strain) and the take-up's end returned (0
 * without a toe). */
static double toe_compensation(const mf_specimen_options *o, double *e, const double *s,
                               size_t n, double smax, double win, double noise,
                               mf_specimen *sp)
{
    double kmax, origin, lin_lo, lin_hi0, toe_end = 0;
    linear_part(e, s, n, smax, win, &kmax, &origin, &lin_lo, &lin_hi0);
    if (o->toe == 0 || !isfinite(kmax))
        return 0;
    double k0, se0, r20;
    size_t np0;
    int have0 = slope_in(e, s, n, e[0], e[0] + win, &k0, &se0, &r20, &np0, NULL) == 0;
    int toe = o->toe == 1 || (have0 && k0 < 0.85 * kmax && origin > e[0] + 0.25 * win);
    if (!toe) {
        sp->toe_strain = 0;
        return 0;
    }
    /* strains from the compensated origin; the take-up ends where the
     * data meet the line (to the noise, or 0.2 %) and stay on it for 10
     * points */
    sp->toe_strain = origin;
    for (size_t i = 0; i < n; i++)
        e[i] -= origin;
    size_t run = 0;
    toe_end = lin_lo - origin > 0 ? lin_lo - origin : 0;
    for (size_t i = 0; i < n && e[i] < lin_hi0 - origin; i++) {
        if (e[i] <= 0)
            continue;
        double dev = kmax * e[i] - s[i];
        run = fabs(dev) < fmax(2 * noise, 0.002 * s[i]) ? run + 1 : 0;
        if (run >= 10) {
            toe_end = e[i - 9];
            break;
        }
    }
    return toe_end;
}

/* The proportional limit (sp->prop_limit_*): the first strain past which
 * the data fall below the line of the initial region by more than the
 * noise allows, for good (10 consecutive points), the reference line
 * refitted over half the linear region found so far (the first 0.25 %
 * alone is noisy on soft specimens).  MF_EINPUT when the initial region
 * has too few points. */
static int proportional_limit(const mf_specimen_options *o, const double *e, const double *s,
                              size_t n, double start, double win, double noise,
                              mf_specimen *sp, const char *path, mf_error *err)
{
    double b0, a0;
    {
        double hi = start + fmax(o->chord_hi, 2 * win);
        size_t i0 = 0;
        while (i0 < n && e[i0] < start)
            i0++;
        size_t i1 = i0;
        while (i1 < n && e[i1] <= hi)
            i1++;
        if (mf_linreg(e + i0, s + i0, i1 - i0, &b0, NULL, &a0, NULL) != 0)
            return mf_fail(err, MF_EINPUT,
                           "%s: too few points below %.3g %% strain for a "
                           "modulus",
                           path, 100 * hi);
    }
    double tol = 4 * noise;
    double lin_hi = start + fmax(o->chord_hi, 2 * win);
    size_t ip = n - 1;
    for (int it = 0; it < 4; it++) {
        size_t run = 0;
        ip = n - 1;
        for (size_t i = 0; i < n; i++) {
            if (e[i] <= start + fmax(o->chord_hi, 2 * win))
                continue;
            double dev = (a0 + b0 * e[i]) - s[i];
            if (dev > tol && dev > 0.005 * s[i])
                run++;
            else
                run = 0;
            if (run >= 10) {
                ip = i - 9;
                break;
            }
        }
        double next_hi = start + 0.5 * (e[ip] - start);
        if (next_hi <= lin_hi * 1.05)
            break;
        lin_hi = next_hi;
        size_t i0 = 0;
        while (i0 < n && e[i0] < start)
            i0++;
        size_t i1 = i0;
        while (i1 < n && e[i1] <= lin_hi)
            i1++;
        if (mf_linreg(e + i0, s + i0, i1 - i0, &b0, NULL, &a0, NULL) != 0)
            break;
    }
    sp->prop_limit_strain = e[ip];
    sp->prop_limit_MPa = s[ip] / 1e6;
    return MF_OK;
}

/* The modulus by the method asked (ISO 527-1 chord, falling back to the
 * regression where the chord is too noisy; the regression over the linear
 * region; the tangent): slope b, its se, r2, points np, intercept a and
 * the range in sp.  0, or −1 when it could not be computed.
 * Inputs:  o the method; e, s[n]; start, toe_end, smax, win from the
 *          specimen's analysis */
static int modulus_by_method(const mf_specimen_options *o, const double *e, const double *s,
                             size_t n, double start, double toe_end, double smax, double win,
                             mf_specimen *sp, double *b, double *se, double *r2, size_t *np,
                             double *a)
{
    int ok = -1;
    switch (o->method) {
    case MF_MODULUS_CHORD:
        /* a toe that reaches into the chord pushes the chord past it */
        sp->fit_lo = o->chord_lo;
        sp->fit_hi = o->chord_hi;
        if (toe_end > o->chord_lo) {
            sp->fit_lo = toe_end;
            sp->fit_hi = toe_end + (o->chord_hi - o->chord_lo);
            snprintf(sp->method_note, sizeof sp->method_note,
                     "chord moved past the toe: %.3g-%.3g %% strain",
                     100 * sp->fit_lo, 100 * sp->fit_hi);
        }
        ok = slope_in(e, s, n, sp->fit_lo, sp->fit_hi, b, se, r2, np, a);
        if (ok == 0 && *b > 0 && *se / *b > 0.01 &&
            0.8 * (sp->prop_limit_strain - start) > 2 * o->chord_hi) {
            double b2, se2, r22, a2;
            size_t np2;
            double hi2 = start + 0.8 * (sp->prop_limit_strain - start);
            if (slope_in(e, s, n, start, hi2, &b2, &se2, &r22, &np2, &a2) == 0 &&
                se2 < *se) {
                snprintf(sp->method_note, sizeof sp->method_note,
                         "chord too noisy (se %.1f %%): regression over the "
                         "linear region",
                         100 * *se / *b);
                *b = b2;
                *a = a2;
                *se = se2;
                *r2 = r22;
                *np = np2;
                sp->method = MF_MODULUS_REGRESSION;
                sp->fit_lo = start;
                sp->fit_hi = hi2;
            }
        }
        break;
    case MF_MODULUS_REGRESSION:
        /* the linear region, short of the proportional limit */
        sp->fit_lo = start;
        sp->fit_hi = start + 0.8 * (sp->prop_limit_strain - start);
        ok = slope_in(e, s, n, sp->fit_lo, sp->fit_hi, b, se, r2, np, a);
        break;
    case MF_MODULUS_TANGENT: {
        double k, org;
        size_t m = 0;
        while (m < n && e[m] <= sp->prop_limit_strain)
            m++;
        double l0, l1;
        linear_part(e, s, m, smax, win, &k, &org, &l0, &l1);
        *b = k;
        ok = isfinite(k) ? 0 : -1;
        sp->fit_lo = sp->fit_hi = NAN;
        double dummy;
        slope_in(e, s, n, 0, sp->prop_limit_strain, &dummy, se, r2, np, NULL);
        *a = -k * org; /* the tangent through its own zero-stress strain */
        break;
    }
    default:
        break;
    }
    return ok;
}

/* One specimen: strength, the loading branch, the slope window, the toe,
 * the proportional limit, the modulus.
 * Inputs:  ds a tensile curve; o the options
 * Outputs: *sp
 * Returns: MF_OK; MF_EINPUT with err naming the file, *sp not a result. */
static int specimen_fit(mf_dataset *ds, const mf_specimen_options *o,
                        mf_specimen *sp, mf_error *err)
{
    mf_specimen_options defo;
    if (!o) {
        mf_specimen_options_default(&defo);
        o = &defo;
    }
    const char *path = mf_dataset_path(ds);
    memset(sp, 0, sizeof *sp);
    snprintf(sp->file, sizeof sp->file, "%s", path);
    const char *mat = mf_dataset_meta_string(ds, "material");
    const char *grp = mf_dataset_meta_string(ds, "group");
    snprintf(sp->material, sizeof sp->material, "%s%s%s", mat ? mat : "", grp ? "/" : "",
             grp ? grp : "");
    sp->method = o->method;
    int rc;
    if ((rc = mf_dataset_meta_number(ds, "temperature_C", &sp->temperature_C,
                                     err)))
        return rc;
    size_t n;
    double *e, *s;
    if ((rc = mf_tensile_curve(ds, &e, &s, &n, err)))
        return rc;
    strain_source(ds, sp);
    size_t imax = 0;
    for (size_t i = 0; i < n; i++)
        if (s[i] > s[imax])
            imax = i;
    double f0 = NAN;
    size_t row0 = 0;
    if ((rc = takeup_residue(ds, e, s, &n, &imax, &row0, &f0, err)) != MF_OK) {
        free(e);
        free(s);
        return rc;
    }
    /* strength: the maximum stress of the whole recording (ISO 527-1 σm) */
    sp->strength_Pa = n ? s[imax] : NAN;
    sp->strain_at_strength = n ? e[imax] : NAN;
    if ((rc = loading_branch(ds, e, s, n, imax, row0, f0, sp, &n, err)) != MF_OK) {
        free(e);
        free(s);
        return rc;
    }
    double smax = s[n - 1];
    double noise = mf_noise_sd_diff2(s, n);
    double win = slope_window(o, e, s, n, smax, noise);
    double toe_end = toe_compensation(o, e, s, n, smax, win, noise, sp);
    double start = toe_end; /* the linear part begins after any take-up */
    if ((rc = proportional_limit(o, e, s, n, start, win, noise, sp, path, err)) != MF_OK) {
        free(e);
        free(s);
        return rc;
    }
    double b = NAN, se = NAN, r2 = NAN, a = 0;
    size_t np = 0;
    int ok = modulus_by_method(o, e, s, n, start, toe_end, smax, win, sp, &b, &se, &r2, &np, &a);
    if (ok == 0 && b > 0)
        line_lack_of_fit(e, s, n, a, b, sp);
    free(e);
    free(s);
    if (ok != 0 || !(b > 0))
        return mf_fail(err, MF_EINPUT,
                       "%s: no modulus: too few points in the strain range "
                       "%.3g-%.3g %% (%zu points)",
                       path, 100 * sp->fit_lo, 100 * sp->fit_hi, np);
    sp->modulus_Pa = b;
    sp->intercept_Pa = a;
    sp->se_Pa = se;
    sp->r2 = r2;
    sp->npoints = np;
    return MF_OK;
}

/* The line's own test (stats.h's mf_lack_of_fit: residuals above the
 * stress's noise and structured) from the start of the range it was read
 * on to twice its end, within the proportional limit reported: where the
 * standard takes the line to hold.  A toe still being taken up, a bend
 * before the limit, a slip - what matfit diagnose tells apart.  Sets
 * sp->lack_of_fit and its note. */
static void line_lack_of_fit(const double *e, const double *s, size_t n, double a, double b,
                             mf_specimen *sp)
{
    double hi = fmin(2 * sp->fit_hi, fmax(sp->prop_limit_strain, sp->fit_hi));
    size_t i0 = 0, i1;
    while (i0 < n && e[i0] < sp->fit_lo)
        i0++;
    for (i1 = i0; i1 < n && e[i1] <= hi; i1++)
        ;
    size_t m = i1 - i0;
    sp->lack_of_fit = 0;
    sp->lof_note[0] = '\0';
    double *res = m >= 10 ? malloc(m * sizeof *res) : NULL;
    if (!res)
        return;
    for (size_t i = 0; i < m; i++)
        res[i] = s[i0 + i] - (a + b * e[i0 + i]);
    mf_lack_of_fit lof;
    mf_lack_of_fit_eval(res, m, mf_noise_sd_diff2(s + i0, m), &lof);
    free(res);
    if (!lof.systematic)
        return;
    sp->lack_of_fit = 1;
    snprintf(sp->lof_note, sizeof sp->lof_note, "lack of fit: the line read on strain "
             "%.3g-%.3g %% leaves residuals %.1f times the noise to %.3g %%, structured "
             "(runs z %.1f): not straight there (matfit diagnose names what bends it)",
             100 * sp->fit_lo, 100 * sp->fit_hi, lof.ratio, 100 * hi, lof.runs_z);
}

/* ---- grouping -------------------------------------------------------- */

double mf_grubbs_critical(size_t n, double alpha)
{
    if (n < 3)
        return HUGE_VAL;
    double N = (double)n;
    double t = gsl_cdf_tdist_Qinv(alpha / (2 * N), N - 2);
    return (N - 1) / sqrt(N) * sqrt(t * t / (N - 2 + t * t));
}

/* by material, then temperature */
static int cmp_spec(const void *a, const void *b)
{
    const mf_specimen *x = a, *y = b;
    int c = strcmp(x->material, y->material);
    if (c)
        return c;
    return (x->temperature_C > y->temperature_C) -
           (x->temperature_C < y->temperature_C);
}

/* ---- E(T) ------------------------------------------------------------ */

struct et_data {
    const mf_specimen *spec;
    size_t n;
    const mf_form *form;
};

static int et_resid(const double *p, double *r, void *d)
{
    const struct et_data *ed = d;
    for (size_t i = 0; i < ed->n; i++) {
        double m = ed->form->eval(p, ed->spec[i].temperature_C);
        if (!(m > 0))
            return -1;
        r[i] = log(ed->spec[i].modulus_Pa) - log(m);
    }
    return 0;
}

/* r = ln E_obs − ln f: ∂r/∂p = −∂f/∂p / f */
static int et_jac(const double *p, double *J, void *d)
{
    const struct et_data *ed = d;
    size_t np = ed->form->npar;
    for (size_t i = 0; i < ed->n; i++) {
        double T = ed->spec[i].temperature_C, m = ed->form->eval(p, T);
        if (!(m > 0))
            return -1;
        ed->form->grad(p, T, J + np * i);
        for (size_t k = 0; k < np; k++)
            J[np * i + k] /= -m;
    }
    return 0;
}

struct et_eval {
    const mf_form *form;
    double T;
};
static double et_at(const double *p, void *d)
{
    const struct et_eval *e = d;
    return e->form->eval(p, e->T);
}

void mf_modulus_result_free(mf_modulus_result *r)
{
    if (!r)
        return;
    mf_warnings_free(&r->warnings);
    free(r->spec);
    free(r->groups);
    for (int k = 0; k < MF_ET_MODELS; k++)
        mf_lsq_result_free(r->models[k].lsq);
    free(r);
}

static double lnE(const mf_form *f, const double *p, double T)
{
    return log(f->eval(p, T));
}

/* Lack of fit of E(T): at each test temperature with replicates, the
 * model's miss of the mean ln E in units of that mean's standard error —
 * the between-specimen scatter in ln E pooled over the temperatures (one
 * group's five specimens estimate it too poorly) over √n; their mean square
 * over the groups, beyond the four parameters, above 9 (three standard
 * errors on average) says the model misses the data, at the worst
 * temperature. */
static void et_lack_of_fit(mf_modulus_result *r, const mf_form *f, const double *p)
{
    double ss = 0, chi2 = 0, worst = 0, Tw = NAN;
    size_t dof = 0, g_used = 0;
    double *mean = calloc(r->ngroups ? r->ngroups : 1, sizeof *mean);
    if (!mean)
        return;
    for (size_t g = 0; g < r->ngroups; g++) {
        const mf_temp_group *G = &r->groups[g];
        for (size_t k = 0; k < G->n; k++)
            mean[g] += log(r->spec[G->first + k].modulus_Pa);
        mean[g] /= (double)G->n;
        for (size_t k = 0; k < G->n; k++) {
            double d = log(r->spec[G->first + k].modulus_Pa) - mean[g];
            ss += d * d;
        }
        dof += G->n - 1;
    }
    double s = dof ? sqrt(ss / (double)dof) : NAN;
    for (size_t g = 0; s > 0 && g < r->ngroups; g++) {
        const mf_temp_group *G = &r->groups[g];
        double z = (mean[g] - lnE(f, p, G->temperature_C)) / (s / sqrt((double)G->n));
        chi2 += z * z;
        g_used++;
        if (fabs(z) > fabs(worst)) {
            worst = z;
            Tw = G->temperature_C;
        }
    }
    free(mean);
    r->et_chi2_red = g_used > 4 ? chi2 / (double)(g_used - 4) : NAN;
    if (r->et_chi2_red > 9)
        mf_warn(&r->warnings, MF_SEV_WARNING, "E",
                 "lack of fit of E(T): the %s model misses the test temperatures' mean "
                 "moduli by %.1f of their standard errors on average (reduced chi-square "
                 "%.3g), worst at %.4g degC (%.1f): the data hold more than one "
                 "transition, or the model's shape is wrong there",
                 r->models[r->best].name, sqrt(r->et_chi2_red), r->et_chi2_red, Tw, worst);
}

/* The fit behind mf_modulus_fit: the specimens grouped by temperature,
 * then every E(T) form, the best by BIC.
 * Inputs:  spec, n  the specimens (mf_specimen_fit's), read only
 *          room_C   room temperature (degC); tg_C the DSC's Tg or NAN
 * Returns: MF_OK with *out the result (grouped statistics only when too
 *          few temperatures); MF_EINVAL (no specimens) or MF_ENOMEM with
 *          err set and *out untouched. */
static int modulus_fit_run(const mf_specimen *spec, size_t n, double room_C,
                   double tg_C, mf_modulus_result **out, mf_error *err)
{
    if (n == 0)
        return mf_fail(err, MF_EINVAL, "no specimens");
    mf_modulus_result *r = calloc(1, sizeof *r);
    if (!r)
        return mf_fail(err, MF_ENOMEM, "out of memory");
    r->n = n;
    r->spec = malloc(n * sizeof *r->spec);
    r->groups = calloc(n, sizeof *r->groups);
    if (!r->spec || !r->groups) {
        mf_modulus_result_free(r);
        return mf_fail(err, MF_ENOMEM, "out of memory");
    }
    memcpy(r->spec, spec, n * sizeof *spec);
    qsort(r->spec, n, sizeof *r->spec, cmp_spec);
    /* groups: one material, temperatures within 0.5 °C (one test
     * temperature); three materials are never pooled into one mean */
    r->nmaterials = 1;
    for (size_t i = 1; i < n; i++)
        r->nmaterials += strcmp(r->spec[i].material, r->spec[i - 1].material) != 0;
    for (size_t i = 0; i < n;) {
        mf_temp_group *g = &r->groups[r->ngroups++];
        snprintf(g->material, sizeof g->material, "%s", r->spec[i].material);
        size_t j = i;
        double sum = 0;
        while (j < n && strcmp(r->spec[j].material, r->spec[i].material) == 0 &&
               r->spec[j].temperature_C - r->spec[i].temperature_C <= 0.5)
            sum += r->spec[j++].temperature_C;
        g->first = i;
        g->n = j - i;
        g->temperature_C = sum / (double)g->n;
        double *x = malloc(g->n * sizeof *x);
        if (!x) {
            mf_modulus_result_free(r);
            return mf_fail(err, MF_ENOMEM, "out of memory");
        }
        for (size_t k = 0; k < g->n; k++)
            x[k] = r->spec[i + k].modulus_Pa;
        double m = 0;
        for (size_t k = 0; k < g->n; k++)
            m += x[k];
        g->mean_Pa = m / (double)g->n;
        g->sd_Pa = g->n > 1 ? mf_sd(x, g->n) : NAN;
        /* Grubbs: the most extreme member, flagged when G exceeds the
         * two-sided critical value at α = 0.05 */
        g->grubbs_crit = mf_grubbs_critical(g->n, 0.05);
        g->grubbs_G = 0;
        g->outlier = MF_NO_OUTLIER;
        if (g->n >= 3 && g->sd_Pa > 0) {
            size_t kx = 0;
            for (size_t k = 0; k < g->n; k++)
                if (fabs(x[k] - g->mean_Pa) > fabs(x[kx] - g->mean_Pa))
                    kx = k;
            g->grubbs_G = fabs(x[kx] - g->mean_Pa) / g->sd_Pa;
            if (g->grubbs_G > g->grubbs_crit)
                g->outlier = kx;
        }
        free(x);
        i = j;
    }
    r->room_C = room_C;
    r->tg_C = isfinite(tg_C) ? tg_C : MF_TG_DEFAULT_C;
    if (r->ngroups < 5 || r->nmaterials > 1) {
        *out = r; /* grouped statistics only */
        return MF_OK;
    }
    /* E(T) in log E: three families, multistart inside wide bounds */
    double Emax = 0, Emin = HUGE_VAL, Tlo = r->spec[0].temperature_C,
           Thi = r->spec[n - 1].temperature_C;
    for (size_t g = 0; g < r->ngroups; g++) {
        Emax = fmax(Emax, r->groups[g].mean_Pa);
        Emin = fmin(Emin, r->groups[g].mean_Pa);
    }
    double Tmid = 0.5 * (Tlo + Thi), gm = sqrt(Emax * Emin);
    for (size_t g = 0; g + 1 < r->ngroups; g++)
        if (r->groups[g].mean_Pa >= gm && r->groups[g + 1].mean_Pa < gm)
            Tmid = 0.5 * (r->groups[g].temperature_C + r->groups[g + 1].temperature_C);
    static const char *names[MF_ET_MODELS] = {"log_logistic", "weibull", "tanh"};
    double best_aicc = HUGE_VAL;
    r->best = -1;
    for (int k = 0; k < MF_ET_MODELS; k++) {
        mf_et_model *m = &r->models[k];
        m->name = names[k];
        const mf_form *f = mf_form_find(m->name);
        m->par[0] = mf_lsq_par_bounded("E_glassy", "Pa", Emax, 0.3 * Emax, 3 * Emax);
        m->par[1] = mf_lsq_par_bounded("E_rubbery", "Pa", 0.7 * Emin,
                                       1e-3 * Emin, 3 * Emin);
        m->par[2] = mf_lsq_par_bounded(f->par[2], "degC", Tmid, Tlo - 30, Thi + 30);
        m->par[3] = k == 2 ? mf_lsq_par_bounded("k", "1/K", 0.2, 0.005, 5)
                           : mf_lsq_par_bounded(f->par[3], "1", 50, 1, 2000);
        struct et_data ed = {r->spec, n, f};
        double *lny = malloc(n * sizeof *lny);
        for (size_t i = 0; lny && i < n; i++)
            lny[i] = log(r->spec[i].modulus_Pa);
        mf_lsq_problem pb = {.n = n, .np = 4, .params = m->par, .f = et_resid,
                             .df = et_jac, .data = &ed, .tss = lny ? mf_lsq_tss(lny, NULL, n) : 0};
        free(lny);
        mf_lsq_options o;
        mf_lsq_options_default(&o);
        o.global = MF_GLOBAL_MULTISTART;
        o.n_starts = 12;
        m->lsq = mf_lsq_result_alloc(n, 4);
        if (!m->lsq) {
            mf_modulus_result_free(r);
            return mf_fail(err, MF_ENOMEM, "E(T): out of memory");
        }
        /* a model that cannot be fitted is not chosen (m->ok); that is
         * all its error would say, beside the comparison's report */
        mf_error lerr = {0};
        int rc = mf_lsq_fit(&pb, &o, m->lsq, &lerr);
        m->ok = rc == MF_OK;
        m->aicc = m->lsq->aicc;
        m->rmse_log = sqrt(m->lsq->chi2 / (double)n);
        if (m->ok && m->aicc < best_aicc) {
            best_aicc = m->aicc;
            r->best = k;
        }
    }
    if (r->best < 0) {
        *out = r;
        return MF_OK;
    }
    double wsum = 0;
    for (int k = 0; k < MF_ET_MODELS; k++)
        if (r->models[k].ok)
            wsum += exp(-0.5 * (r->models[k].aicc - best_aicc));
    for (int k = 0; k < MF_ET_MODELS; k++)
        r->models[k].weight =
            r->models[k].ok ? exp(-0.5 * (r->models[k].aicc - best_aicc)) / wsum
                            : 0;
    r->fitted = 1;
    const mf_et_model *bm = &r->models[r->best];
    const mf_form *f = mf_form_find(bm->name);
    const double *p = bm->lsq->value;
    r->E_room = f->eval(p, room_C);
    struct et_eval ev = {f, room_C};
    r->se_E_room = mf_delta_se(p, bm->lsq->cov, 4, et_at, &ev);
    r->T_max = Thi;
    r->E_max_T = f->eval(p, Thi);
    r->reduction = 1 - r->E_max_T / r->E_room;
    r->ratio_tg = f->eval(p, r->tg_C) / r->E_room;
    /* ASTM E1640-style onset in log E: the glassy tangent at the lowest
     * test temperature meets the tangent at the steepest point. */
    double h = 1e-3;
    double m1 = (lnE(f, p, Tlo + h) - lnE(f, p, Tlo - h)) / (2 * h);
    double b1 = lnE(f, p, Tlo) - m1 * Tlo;
    double Ti = Tlo, steep = 0;
    for (int i = 0; i <= 4000; i++) {
        double T = Tlo + (Thi - Tlo) * i / 4000.0;
        double sl = -(lnE(f, p, T + h) - lnE(f, p, T - h)) / (2 * h);
        if (sl > steep) {
            steep = sl;
            Ti = T;
        }
    }
    double m2 = -steep, b2 = lnE(f, p, Ti) - m2 * Ti;
    r->onset_C = fabs(m1 - m2) > 0 ? (b2 - b1) / (m1 - m2) : NAN;
    et_lack_of_fit(r, f, p);
    *out = r;
    return MF_OK;
}

/* ---- into the parameter file (docs/PARAMS.md) ----------------------- */

/* Every failure names the file (and its line where the message has one);
 * GSL's handler is off inside (matfit/guard.h). */
int mf_specimen_fit(mf_dataset *ds, const mf_specimen_options *o,
                    mf_specimen *sp, mf_error *err)
{
    MF_GUARD_BEGIN;
    int rc = specimen_fit(ds, o, sp, err);
    MF_GUARD_END;
    if (rc != MF_OK)
        mf_error_at(err, mf_dataset_path(ds));
    return rc;
}

/* GSL's handler is off inside (matfit/guard.h). */
int mf_modulus_fit(const mf_specimen *spec, size_t n, double room_C,
                   double tg_C, mf_modulus_result **out, mf_error *err)
{
    *out = NULL; /* on any failure too */
    MF_GUARD_BEGIN;
    int rc = modulus_fit_run(spec, n, room_C, tg_C, out, err);
    MF_GUARD_END;
    return rc;
}

int mf_machine_compliance_estimate(const mf_specimen *spec, size_t n, double *C,
                                   double *se_C, double *E_Pa, double *T_C)
{
    /* the temperature with the most crosshead specimens */
    double T = NAN;
    size_t best = 0;
    for (size_t i = 0; i < n; i++) {
        size_t c = 0;
        for (size_t j = 0; j < n; j++)
            c += spec[j].crosshead_uncorrected && spec[j].temperature_C == spec[i].temperature_C;
        if (spec[i].crosshead_uncorrected && c > best) {
            best = c;
            T = spec[i].temperature_C;
        }
    }
    if (best < 3)
        return MF_EINPUT;
    double *x = malloc(best * sizeof *x), *y = malloc(best * sizeof *y);
    size_t m = 0;
    for (size_t i = 0; x && y && i < n; i++) {
        const mf_specimen *p = &spec[i];
        if (!p->crosshead_uncorrected || p->temperature_C != T || !(p->modulus_Pa > 0) ||
            !(p->gauge_length_mm > 0) || !(p->area_mm2 > 0))
            continue;
        x[m] = p->gauge_length_mm / p->area_mm2;            /* 1/mm */
        y[m] = x[m] / (p->modulus_Pa * 1e-6);                /* mm/N */
        m++;
    }
    double slope = NAN, se_slope, icpt, r2;
    int ok = x && y && m >= 3 && mf_linreg(x, y, m, &slope, &se_slope, &icpt, &r2) == 0 &&
             slope > 0;
    if (ok) {
        /* the intercept's error: s·sqrt(1/m + xbar²/Sxx), from the slope's */
        double xbar = 0, sxx = 0;
        for (size_t i = 0; i < m; i++)
            xbar += x[i] / (double)m;
        for (size_t i = 0; i < m; i++)
            sxx += (x[i] - xbar) * (x[i] - xbar);
        double s_res = se_slope * sqrt(sxx);
        *C = icpt;
        *se_C = s_res * sqrt(1.0 / (double)m + xbar * xbar / sxx);
        *E_Pa = 1e6 / slope;
        *T_C = T;
    }
    free(x);
    free(y);
    return ok ? MF_OK : MF_EINPUT;
}
