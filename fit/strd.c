/* NIST StRD nonlinear regression problems (include/matfit/strd.h).
 * The models are NIST's, as printed in each file's `model` line. */
#include "matfit/strd.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef double (*strd_model)(const double *b, double x, double x2);

#define M(name) static double name(const double *b, double x, double x2)
M(m_bennett5) { (void)x2; return b[0] * pow(b[1] + x, -1.0 / b[2]); }
M(m_boxbod) { (void)x2; return b[0] * (1 - exp(-b[1] * x)); }
M(m_chwirut) { (void)x2; return exp(-b[0] * x) / (b[1] + b[2] * x); }
M(m_danwood) { (void)x2; return b[0] * pow(x, b[1]); }
M(m_enso)
{
    (void)x2;
    const double tp = 2 * 3.14159265358979323846 * x;
    return b[0] + b[1] * cos(tp / 12) + b[2] * sin(tp / 12) +
           b[4] * cos(tp / b[3]) + b[5] * sin(tp / b[3]) +
           b[7] * cos(tp / b[6]) + b[8] * sin(tp / b[6]);
}
M(m_eckerle4)
{
    (void)x2;
    double z = (x - b[2]) / b[1];
    return (b[0] / b[1]) * exp(-0.5 * z * z);
}
M(m_gauss)
{
    (void)x2;
    return b[0] * exp(-b[1] * x) +
           b[2] * exp(-(x - b[3]) * (x - b[3]) / (b[4] * b[4])) +
           b[5] * exp(-(x - b[6]) * (x - b[6]) / (b[7] * b[7]));
}
M(m_rational33)
{
    (void)x2;
    return (b[0] + x * (b[1] + x * (b[2] + x * b[3]))) /
           (1 + x * (b[4] + x * (b[5] + x * b[6])));
}
M(m_kirby2)
{
    (void)x2;
    return (b[0] + x * (b[1] + x * b[2])) / (1 + x * (b[3] + x * b[4]));
}
M(m_lanczos)
{
    (void)x2;
    return b[0] * exp(-b[1] * x) + b[2] * exp(-b[3] * x) +
           b[4] * exp(-b[5] * x);
}
M(m_mgh09)
{
    (void)x2;
    return b[0] * (x * x + x * b[1]) / (x * x + x * b[2] + b[3]);
}
M(m_mgh10) { (void)x2; return b[0] * exp(b[1] / (x + b[2])); }
M(m_mgh17)
{
    (void)x2;
    return b[0] + b[1] * exp(-x * b[3]) + b[2] * exp(-x * b[4]);
}
M(m_misra1a) { (void)x2; return b[0] * (1 - exp(-b[1] * x)); }
M(m_misra1b) { (void)x2; return b[0] * (1 - pow(1 + b[1] * x / 2, -2)); }
M(m_misra1c) { (void)x2; return b[0] * (1 - pow(1 + 2 * b[1] * x, -0.5)); }
M(m_misra1d) { (void)x2; return b[0] * b[1] * x / (1 + b[1] * x); }
M(m_nelson) { return b[0] - b[1] * x * exp(-b[2] * x2); }
M(m_rat42) { (void)x2; return b[0] / (1 + exp(b[1] - b[2] * x)); }
M(m_rat43)
{
    (void)x2;
    return b[0] / pow(1 + exp(b[1] - b[2] * x), 1 / b[3]);
}
M(m_roszman1)
{
    (void)x2;
    const double pi = 3.141592653589793238462643383279;
    return b[0] - b[1] * x - atan(b[2] / (x - b[3])) / pi;
}
#undef M

static const struct {
    const char *name;
    strd_model f;
    size_t np;
} models[] = {
    {"Bennett5", m_bennett5, 3}, {"BoxBOD", m_boxbod, 2},
    {"Chwirut1", m_chwirut, 3},  {"Chwirut2", m_chwirut, 3},
    {"DanWood", m_danwood, 2},   {"ENSO", m_enso, 9},
    {"Eckerle4", m_eckerle4, 3}, {"Gauss1", m_gauss, 8},
    {"Gauss2", m_gauss, 8},      {"Gauss3", m_gauss, 8},
    {"Hahn1", m_rational33, 7},  {"Kirby2", m_kirby2, 5},
    {"Lanczos1", m_lanczos, 6},  {"Lanczos2", m_lanczos, 6},
    {"Lanczos3", m_lanczos, 6},  {"MGH09", m_mgh09, 4},
    {"MGH10", m_mgh10, 3},       {"MGH17", m_mgh17, 5},
    {"Misra1a", m_misra1a, 2},   {"Misra1b", m_misra1b, 2},
    {"Misra1c", m_misra1c, 2},   {"Misra1d", m_misra1d, 2},
    {"Nelson", m_nelson, 3},     {"Rat42", m_rat42, 3},
    {"Rat43", m_rat43, 4},       {"Roszman1", m_roszman1, 4},
    {"Thurber", m_rational33, 7},
};
#define NMODELS (sizeof models / sizeof models[0])

/* "a,b,c" into v[]; returns the count or -1. */
static int parse_list(const char *s, double *v, size_t max)
{
    size_t k = 0;
    const char *p = s;
    while (*p) {
        char *end;
        double d = strtod(p, &end);
        if (end == p || k >= max || !isfinite(d))
            return -1;
        v[k++] = d;
        p = end;
        while (*p == ' ')
            p++;
        if (*p == ',')
            p++;
        else if (*p)
            return -1;
    }
    return (int)k;
}

static int list_key(mf_dataset *ds, const char *key, double *v, size_t np,
                    mf_error *err)
{
    const char *s = mf_dataset_meta_string(ds, key);
    if (!s)
        return mf_fail(err, MF_EINPUT,
                       "%s:1: metadata '%s' is missing; expected %zu "
                       "comma-separated numbers",
                       mf_dataset_path(ds), key, np);
    if (parse_list(s, v, MF_STRD_MAXP) != (int)np)
        return mf_fail(err, MF_EINPUT,
                       "%s: metadata '%s' = '%s': expected %zu comma-separated "
                       "numbers",
                       mf_dataset_path(ds), key, s, np);
    return MF_OK;
}

int mf_strd_load(mf_dataset *ds, mf_strd *pb, mf_error *err)
{
    memset(pb, 0, sizeof *pb);
    const char *name = mf_dataset_meta_string(ds, "problem");
    if (!name)
        return mf_fail(err, MF_EINPUT,
                       "%s:1: metadata 'problem' is missing; expected the "
                       "NIST problem name",
                       mf_dataset_path(ds));
    size_t m = 0;
    while (m < NMODELS && strcmp(models[m].name, name) != 0)
        m++;
    if (m == NMODELS)
        return mf_fail(err, MF_EINPUT,
                       "%s: problem '%s' is not one of the 27 NIST StRD "
                       "nonlinear problems",
                       mf_dataset_path(ds), name);
    pb->model = (int)m;
    snprintf(pb->name, sizeof pb->name, "%s", name);
    const char *d = mf_dataset_meta_string(ds, "difficulty");
    snprintf(pb->difficulty, sizeof pb->difficulty, "%s", d ? d : "");
    pb->np = models[m].np;
    int rc;
    if ((rc = list_key(ds, "start1", pb->start[0], pb->np, err)) ||
        (rc = list_key(ds, "start2", pb->start[1], pb->np, err)) ||
        (rc = list_key(ds, "certified", pb->certified, pb->np, err)) ||
        (rc = list_key(ds, "certified_sd", pb->certified_sd, pb->np, err)) ||
        (rc = mf_dataset_meta_number(ds, "certified_rss", &pb->certified_rss,
                                     err)))
        return rc;
    pb->n = mf_dataset_rows(ds);
    int nelson = strcmp(name, "Nelson") == 0;
    pb->nx = nelson ? 2 : 1;
    if (!(pb->x[0] = mf_dataset_column(ds, nelson ? "x1" : "x", err)))
        return MF_EINPUT;
    if (nelson && !(pb->x[1] = mf_dataset_column(ds, "x2", err)))
        return MF_EINPUT;
    if (!(pb->y = mf_dataset_column(ds, "y", err)))
        return MF_EINPUT;
    if (nelson) {
        pb->ylog = malloc(pb->n * sizeof *pb->ylog);
        if (!pb->ylog)
            return mf_fail(err, MF_ENOMEM, "out of memory");
        for (size_t i = 0; i < pb->n; i++) {
            if (!(pb->y[i] > 0))
                return mf_fail(err, MF_EINPUT,
                               "%s:%ld: y must be positive for log y",
                               mf_dataset_path(ds),
                               mf_dataset_row_line(ds, i));
            pb->ylog[i] = log(pb->y[i]);
        }
        pb->y = pb->ylog;
    }
    for (size_t j = 0; j < pb->np; j++) {
        snprintf(pb->pname[j], sizeof pb->pname[j], "b%d", (int)(j + 1) % 100);
        pb->par[j] = mf_lsq_par(pb->pname[j], "", 0.0);
    }
    return MF_OK;
}

void mf_strd_release(mf_strd *pb)
{
    free(pb->ylog);
    pb->ylog = NULL;
}

static int strd_resid(const double *b, double *r, void *data)
{
    const mf_strd *pb = data;
    strd_model f = models[pb->model].f;
    for (size_t i = 0; i < pb->n; i++)
        r[i] = pb->y[i] - f(b, pb->x[0][i], pb->nx > 1 ? pb->x[1][i] : 0.0);
    return 0;
}

int mf_strd_fit(mf_strd *pb, int start, const mf_lsq_options *opt,
                mf_lsq_result *res, mf_error *err)
{
    if (start != 1 && start != 2)
        return mf_fail(err, MF_EINVAL, "start must be 1 or 2");
    for (size_t j = 0; j < pb->np; j++)
        pb->par[j].value = pb->start[start - 1][j];
    mf_lsq_problem prob = {
        .n = pb->n, .np = pb->np, .params = pb->par, .f = strd_resid,
        .data = pb, .tss = mf_lsq_tss(pb->y, NULL, pb->n)};
    return mf_lsq_fit(&prob, opt, res, err);
}

double mf_lre(double a, double b)
{
    if (a == b)
        return 11.0;
    double e = b != 0 ? fabs(a - b) / fabs(b) : fabs(a);
    double l = -log10(e);
    return l > 11 ? 11 : (l < 0 ? 0 : l);
}
