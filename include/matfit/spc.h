/* matfit — statistical process control across lots (archive/spc.c): the
 * control chart of one quantity's lot-to-lot series.
 *
 * Each lot i reports x_i with its own standard error s_i.  The process is
 * x_i = mu + b_i + e_i, b_i ~ N(0, tau^2) the lot-to-lot scatter and e_i ~
 * N(0, s_i^2) the lot's own measurement: the between-lot standard
 * deviation tau is separated from the lots' uncertainties, and lot i's
 * limits are mu +- k sqrt(tau_L^2 + s_i^2) (a lot measured less well
 * gets wider limits, as an individuals chart with known variances), tau_L
 * the between-lot scatter with its own uncertainty averaged in (the mean
 * of its generalised pivotal quantity: a short history whose tau came
 * out small or 0 does not promise narrow limits), k the Student
 * deviate of 3 sigma's tail for tau's degrees of freedom.  tau comes
 * from successive differences (the mean square successive difference,
 * von Neumann 1941; the individuals chart's moving range, ISO 7870-2), so
 * a step or a slow drift does not widen the limits that should catch it;
 * lots beyond 3 sigma are set aside and the limits estimated again (phase
 * I, ISO 7870-2 section 6; beyond 3 sigma of the median, which a step
 * does not drag as it drags a mean), a removed or rejected lot never
 * counts.
 *
 * The rules are Nelson's eight (J. Qual. Technol. 16, 1984), the first
 * four of which are the Western Electric rules (1956) with rule 2 at nine
 * points; each point says which fired at it.
 */
#ifndef MATFIT_SPC_H
#define MATFIT_SPC_H

#include <stddef.h>

#include "matfit/error.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The rules, as bits of a mask (MF_SPC_RULES_ALL: all eight). */
enum {
    MF_SPC_RULE1 = 1u << 0, /* one point beyond 3 sigma */
    MF_SPC_RULE2 = 1u << 1, /* nine in a row on one side of the centre */
    MF_SPC_RULE3 = 1u << 2, /* six in a row steadily increasing or decreasing */
    MF_SPC_RULE4 = 1u << 3, /* fourteen in a row alternating up and down */
    MF_SPC_RULE5 = 1u << 4, /* two of three beyond 2 sigma, one side */
    MF_SPC_RULE6 = 1u << 5, /* four of five beyond 1 sigma, one side */
    MF_SPC_RULE7 = 1u << 6, /* fifteen in a row within 1 sigma */
    MF_SPC_RULE8 = 1u << 7, /* eight in a row beyond 1 sigma, either side */
    MF_SPC_RULES_ALL = 0xffu,
    /* not a rule: mf_spc_fit leaves false_alarm NAN (a caller charting
     * many series that needs no rate skips its 1000 simulations) */
    MF_SPC_NO_RATE = 1u << 8
};
/* Rule 1's false-alarm rate at 3 sigma: a gate judging k quantities at
 * once holds their family to it (each at 1 - ALPHA / (2k) of the normal). */
#define MF_SPC_RULE1_ALPHA 0.0027

/* The fewest lots whose limits are estimated (below it mf_spc_fit refuses:
 * five differences cannot say what the process's scatter is). */
#define MF_SPC_MIN_LOTS 5

/* A rule's one-line statement ("one point beyond 3 sigma"), k in 1..8;
 * NULL otherwise. */
const char *mf_spc_rule_text(int k);
/* Parses "1,2,5,6" or "all" or "we" (Western Electric: 1, 2, 5, 6) into a
 * mask; MF_EINVAL naming what was expected. */
int mf_spc_rules_parse(const char *s, unsigned *mask, mf_error *err);

/* What the chart located beyond point-wise rules: none, a step (a shift of
 * the mean between two lots) or a linear trend over the lots, when its
 * BIC beats the constant process's by MF_SPC_CHANGE_BIC (the chi^2 gain
 * in the scale of the best model's own residual scatter where that
 * exceeds what tau and the lots' errors allow: in control, a change is
 * located in 1 to 3 % of series of 15 to 60 lots). */
enum { MF_SPC_STABLE = 0, MF_SPC_STEP = 1, MF_SPC_TREND = 2 };
#define MF_SPC_CHANGE_BIC 10.0

typedef struct mf_spc {
    size_t n;        /* lots in the series */
    size_t nused;    /* lots the limits were estimated from */
    double centre;   /* mu, the weighted mean of the lots used */
    double centre_se;
    double tau;      /* between-lot standard deviation (0: none seen) */
    double within;   /* root mean square of the lots' own s_i */
    double tau_limit; /* the between-lot sd the limits use: tau's
                         predictive (>= tau) */
    double nu;       /* the degrees of freedom of tau's estimate (2m/3 from m
                        successive differences): a lot's deviation over its
                        estimated sigma is Student's t, and z is its tail
                        on the normal scale */
    double *z;       /* mf_spc_z of each lot */
    double *lcl, *ucl; /* lot i's control limits */
    unsigned *fired; /* per lot, the rules that fired at it (mask) */
    int *used;       /* per lot, 1 when it counted in the limits */
    unsigned rules;  /* the rules applied */
    unsigned any;    /* the union of fired */
    int change;      /* MF_SPC_STABLE, _STEP or _TREND */
    size_t step_at;  /* a step: the first lot after it */
    double step, step_se;   /* its size (after - before) */
    double slope, slope_se; /* a trend: per lot */
    double delta_bic;       /* the change's BIC below the constant's */
    double false_alarm;     /* chance that an in-control series like this one
                               (its length, its s_i, the estimated tau)
                               fires any of the rules somewhere: 1000 seeded
                               simulations through the same estimation */
} mf_spc;

/* A chart for n lots, the caller's (mf_spc_free); NULL when out of memory. */
mf_spc *mf_spc_alloc(size_t n);
void mf_spc_free(mf_spc *s);

/* The chart of x[n] (lot order) with standard errors se[n] (NAN or 0
 * where a lot has none: it then counts with tau alone); accepted (may be
 * NULL: all) marks the lots that may set the limits (every lot with a
 * value is charted: z, rules; a lot not accepted is judged, never a
 * judge).  rules: the mask to
 * apply.  MF_EINPUT when fewer than MF_SPC_MIN_LOTS accepted lots have a
 * finite value (err says how many), MF_EINVAL for n not s's. */
int mf_spc_fit(mf_spc *s, const double *x, const double *se, const int *accepted,
               unsigned rules, mf_error *err);

/* A lot's z on this chart: (x - centre) / sqrt(tau_limit^2 + se^2) (se
 * NAN: none), a Student t of the chart's degrees of freedom (nu, the
 * lot's own se^2 known: Satterthwaite), turned into the normal deviate
 * of the same tail, so that 3 sigma and the zone rules keep their normal
 * rates with an estimated tau.  NAN for a chart without scatter. */
double mf_spc_z(const mf_spc *s, double x, double se);
/* How far from the centre a lot of standard error se (NAN: none) lies
 * when its mf_spc_z is zn: the chart's limits are the centre +- this at
 * zn = 3. */
double mf_spc_halfwidth(const mf_spc *s, double se, double zn);

/* The rules that fire at the last of n points whose z-scores are z (the
 * test of a new lot appended to the history), given the mask. */
unsigned mf_spc_rules_at(const double *z, size_t n, size_t i, unsigned rules);

#ifdef __cplusplus
}
#endif

#endif
