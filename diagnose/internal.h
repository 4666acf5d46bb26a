/* What the diagnosis's files share (not public): the whitened fit of a
 * set of mechanisms, the BIC, the located mismatch. */
#ifndef MATFIT_DIAGNOSE_INTERNAL_H
#define MATFIT_DIAGNOSE_INTERNAL_H

#include "matfit/diagnose.h"

#define MF_DIAG_NP (MF_DIAG_MAXP + MF_DIAG_MAXX)

struct mf_diag_fit {
    double p[MF_DIAG_NP], se[MF_DIAG_NP];
    double corr[MF_DIAG_MAXP * MF_DIAG_MAXP]; /* of the base parameters */
    double chi2;
    int ok;
    int oom;          /* a fit could not run for want of memory */
};

/* The number of parameters of mask (base and extras) and where mechanism
 * k's extras begin in p (k must be in mask). */
size_t mf_diag_np(const mf_diag_model *m, unsigned mask);
size_t mf_diag_offset(const mf_diag_model *m, unsigned mask, size_t k);

/* Fits the mechanisms of mask on residuals whitened by φ, from start (the
 * base, then each mechanism's extras in registry order); the mechanism
 * add (−1: none) is also tried from its registry's further starts while
 * the fit is far from stop_chi2 per sample; fix (may be NULL): add's
 * extras held at these values.  model is [n] scratch.  out->ok 0 when no
 * start ran; out->oom 1 when that was for want of memory. */
void mf_diag_fit_mask(const mf_diag_model *m, unsigned mask, int add, double phi,
                      const double *start, double *model, double stop_chi2,
                      const double *fix, struct mf_diag_fit *out);

double mf_diag_bic(double chi2, size_t n, size_t k);

/* A first-order lag x' = (T - x)/tau over a step h with T linear from Ta to
 * Tb, exactly: a probe's or a sample's temperature trailing another's. */
double mf_diag_lag_step(double x, double Ta, double Tb, double tau, double h);

/* The noise floor of y from the data alone (with the quiet stretch
 * [0, quiet_end) before the drive pooled in): sd, AR(1) φ, innovations. */
void mf_diag_floor(const double *y, size_t n, size_t quiet_end, double *sd, double *phi,
                   double *isd);
/* The floor refined from an ordinary base fit's residuals e (see
 * diagnose/pipeline.c); returns whether it changed. */
int mf_diag_refine_floor(const double *y, const double *e, size_t n, double *sd, double *phi,
                         double *isd);

/* Whitening by φ: u_i = e_i − φ·e_{i−1}, u_0 = e_0·√(1−φ²); and back. */
void mf_diag_whiten(const double *e, double *u, size_t n, double phi);
void mf_diag_unwhiten(const double *u, double *e, size_t n, double phi);

/* The raw Jacobian columns of mask at p for the parameters [from, to)
 * (fixed base parameters left out), by forward differences against the
 * model mu at p, into out ([cols·n]); their count, (size_t)-1 when p
 * cannot be simulated. */
size_t mf_diag_jacobian(const mf_diag_model *m, unsigned mask, const double *p, size_t from,
                        size_t to, const double *mu, double *out);
/* Columns A[0..na) ([na·n]), whitened by φ when whiten, orthonormalised
 * (modified Gram–Schmidt, twice) after the rank columns already in Q;
 * a column with no new direction is dropped.  Returns the new rank. */
size_t mf_diag_orthonormal(const double *A, size_t na, double phi, int whiten, double *Q,
                           size_t rank, size_t n);

/* The whitened Jacobian of the mechanisms of mask at p, by forward
 * differences, for the parameters from `from` to `to` (exclusive) of p,
 * fixed base parameters left out, orthonormalised (modified Gram–Schmidt)
 * after the rank columns already in Q ([cols·n]); mu is the model at p,
 * work [n] scratch.  Returns the new rank, or (size_t)-1 when p cannot be
 * simulated. */
size_t mf_diag_basis(const mf_diag_model *m, unsigned mask, const double *p, size_t from,
                     size_t to, double phi, const double *mu, double *work, double *Q,
                     size_t rank);
/* Solves the k×k system in A (row-major, row stride `stride`, the
 * right-hand side in column k) by Gauss–Jordan with partial pivoting into
 * x; nonzero when singular.  A is overwritten. */
int mf_diag_solve(double *A, size_t stride, size_t k, double *x);

/* u less its projection on the rank orthonormal columns of Q (in place);
 * returns the squared norm removed. */
double mf_diag_project_out(const double *Q, size_t rank, double *u, size_t n);

/* Whether the whitened residuals u (of the raw ones e) show a mismatch at
 * the floor (sd, φ, innovations isd), and its regions in t: the first
 * MF_DIAG_MAXREG into from/to, their count returned in *nfound (NULL
 * allowed, as are from/to).  white_rms is the RMS of u. */
int mf_diag_locate(const double *t, const double *e, const double *u, size_t n, double sd,
                   double phi, double isd, double white_rms, size_t *nreg, double *from,
                   double *to, size_t *nfound, double *dw, double *runs_z);

#endif
