/* matfit — NIST StRD nonlinear regression problems.
 *
 * The 27 problems of the NIST Statistical Reference Datasets, read from
 * files in the FORMATS.md layout (`# test = nist-strd`, the model, both
 * starts and the certified values as metadata, then x,y rows).  They prove
 * the least-squares core against certified answers, in the tests and from
 * the command line (`matfit strd FILE`).
 */
#ifndef MATFIT_STRD_H
#define MATFIT_STRD_H

#include "matfit/dataset.h"
#include "matfit/lsq.h"

#ifdef __cplusplus
extern "C" {
#endif

#define MF_STRD_MAXP 9

typedef struct mf_strd {
    char name[32];
    char difficulty[16];
    size_t np, n, nx;
    double start[2][MF_STRD_MAXP];
    double certified[MF_STRD_MAXP];
    double certified_sd[MF_STRD_MAXP];
    double certified_rss;
    const double *x[2];  /* x (and x2 for Nelson), owned by the dataset */
    const double *y;
    double *ylog;        /* Nelson is fitted on log y */
    int model;           /* index into the model table */
    mf_lsq_param par[MF_STRD_MAXP];
    char pname[MF_STRD_MAXP][8];
} mf_strd;

/* Reads the problem from a dataset of kind nist-strd (kept alive by the
 * caller while the problem is used). */
int mf_strd_load(mf_dataset *ds, mf_strd *pb, mf_error *err);
void mf_strd_release(mf_strd *pb);

/* Fits from start 1 or 2; res must be allocated for (pb->n, pb->np). */
int mf_strd_fit(mf_strd *pb, int start, const mf_lsq_options *opt,
                mf_lsq_result *res, mf_error *err);

/* Number of significant digits to which a agrees with the certified b
 * (the log relative error, as NIST's LRE; 11 for exact agreement). */
double mf_lre(double a, double b);

#ifdef __cplusplus
}
#endif

#endif
