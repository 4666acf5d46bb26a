/* The actuator model against a bending recording, and the hinge sets as
 * the recordings and the options write them (include/matfit/actuator.h). */
#include "matfit/actuator.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "matfit/constants.h"

int mf_hinge_set_parse(const char *s, size_t len, unsigned *mask)
{
    if (len == 4 && strncmp(s, "none", 4) == 0) {
        *mask = 0;
        return MF_OK;
    }
    unsigned m = 0;
    for (size_t i = 0; i < len; i++) {
        if (s[i] == '0' && len == 1)
            break; /* "0": none, as a recording's numeric column has it */
        if (s[i] < '1' || s[i] > '0' + MF_HINGES_MAX)
            return MF_EINPUT;
        m |= 1u << (s[i] - '1');
    }
    if (!len)
        return MF_EINPUT;
    *mask = m;
    return MF_OK;
}

int mf_hinge_set_from_number(double v, unsigned *mask)
{
    if (!(v >= 0) || v != floor(v) || v > 1e9)
        return MF_EINPUT;
    unsigned m = 0;
    for (long d = (long)v; d > 0; d /= 10) {
        if (d % 10 < 1 || d % 10 > MF_HINGES_MAX)
            return MF_EINPUT;
        m |= 1u << (d % 10 - 1);
    }
    *mask = m;
    return MF_OK;
}

void mf_hinge_set_name(unsigned mask, char buf[MF_HINGES_MAX + 2])
{
    if (!mask) {
        strcpy(buf, "none");
        return;
    }
    size_t k = 0;
    for (int h = 0; h < MF_HINGES_MAX; h++)
        if (mask & (1u << h))
            buf[k++] = (char)('1' + h);
    buf[k] = '\0';
}

void mf_bending_comparison_free(mf_bending_comparison *c)
{
    if (!c)
        return;
    free(c->row);
    free(c);
}

int mf_bending_compare(const mf_materials *m, const mf_actuator *a,
                       const mf_bending_options *o, mf_dataset *ds,
                       mf_bending_comparison **out, mf_error *err)
{
    *out = NULL;
    const char *path = mf_dataset_path(ds);
    if (strcmp(mf_dataset_kind(ds), "bending") != 0)
        return mf_fail(err, MF_EINPUT, "%s: test = %s; a comparison needs test = bending",
                       path, mf_dataset_kind(ds));
    /* a recording's joints are the paper's three hinges' (FORMATS.md) */
    if (a->nhinges != MF_HINGES)
        return mf_fail(err, MF_EINPUT, "%s: a bending recording holds the joints of %d hinges "
                       "(joint1_deg to joint%d_deg); the geometry has %d: compare it with an "
                       "actuator of %d hinges", path, MF_HINGES, MF_HINGES, a->nhinges,
                       MF_HINGES);
    const double *p = mf_dataset_column(ds, "pressure_psi", err);
    const double *act = p ? mf_dataset_column(ds, "active", err) : NULL;
    if (!act)
        return MF_EINPUT;
    const double *j[MF_HINGES];
    for (int h = 0; h < MF_HINGES; h++) {
        char name[16];
        snprintf(name, sizeof name, "joint%d_deg", (h + 1) % 10);
        j[h] = mf_dataset_has(ds, name) ? mf_dataset_column(ds, name, NULL) : NULL;
    }
    size_t n = mf_dataset_rows(ds);
    mf_bending_comparison *c = calloc(1, sizeof *c);
    if (c)
        c->row = calloc(n ? n : 1, sizeof *c->row);
    if (!c || !c->row) {
        mf_bending_comparison_free(c);
        return mf_fail(err, MF_ENOMEM, "%s: out of memory", path);
    }
    double ss = 0;
    for (size_t i = 0; i < n; i++) {
        mf_bending_compare_row *r = &c->row[i];
        r->pressure_psi = p[i];
        if (mf_hinge_set_from_number(act[i], &r->active) != MF_OK ||
            (r->active >> MF_HINGES)) {
            mf_bending_comparison_free(c);
            return mf_fail(err, MF_EINPUT,
                           "%s:%ld: active = %g; expected the heated hinges as digits 1-%d "
                           "(0: none)",
                           path, mf_dataset_row_line(ds, i), act[i], MF_HINGES);
        }
        mf_bending_row row;
        int rc = mf_bending_predict(m, a, o, p[i] * MF_PA_PER_PSI, r->active, &row, err);
        if (rc != MF_OK) {
            mf_bending_comparison_free(c);
            return mf_error_at_code(err, path, rc);
        }
        for (int h = 0; h < MF_HINGES; h++) {
            r->recorded_deg[h] = j[h] ? j[h][i] : NAN;
            r->predicted_deg[h] = row.joint_deg[h];
            if (isfinite(r->recorded_deg[h])) {
                double d = r->recorded_deg[h] - r->predicted_deg[h];
                ss += d * d;
                c->nangles++;
            }
        }
    }
    c->n = n;
    c->rms_deg = c->nangles ? sqrt(ss / (double)c->nangles) : NAN;
    *out = c;
    return MF_OK;
}

void mf_bending_drive_of(mf_dataset *ds, mf_bending_options *o)
{
    const char *d = mf_dataset_meta_string(ds, "drive");
    if (!d)
        return;
    char *end;
    double v = strtod(d, &end);
    while (*end == ' ')
        end++;
    if (!(v > 0))
        return;
    if (strncmp(end, "mA", 2) == 0)
        o->drive_A = v * 1e-3;
    else if (*end == 'A')
        o->drive_A = v;
    else if (*end == 'V')
        o->drive_V = v;
}

int mf_heating_recording_of(mf_dataset *ds, const double **t, const double **V,
                            const double **I, const double **T, double *ambient_C,
                            mf_error *err)
{
    const char *path = mf_dataset_path(ds);
    *t = mf_dataset_column(ds, "time_s", err);
    *V = *t ? mf_dataset_column(ds, "voltage_V", err) : NULL;
    *I = *V ? mf_dataset_column(ds, "current_A", err) : NULL;
    *T = *I ? mf_dataset_column(ds, "temperature_C", err) : NULL;
    if (!*T || mf_dataset_meta_number(ds, "ambient_C", ambient_C, err) != MF_OK)
        return mf_error_at_code(err, path, MF_EINPUT);
    return MF_OK;
}
