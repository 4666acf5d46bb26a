/* matfit — the actuator model's predictions as documents: what
 * `matfit predict heating|bending|lock --json` prints, for the CLI, the
 * batch and a binding alike (the model itself: matfit/actuator.h).
 *
 * Options are set by the CLI's names (mf_predict_set), so a program and
 * the command line say the same thing the same way.  Nothing prints.
 */
#ifndef MATFIT_PREDICT_H
#define MATFIT_PREDICT_H

#include <jansson.h>
#include <stddef.h>

#include "matfit/progress.h"
#include "matfit/actuator.h"
#include "matfit/error.h"
#include "matfit/import.h"
#include "matfit/params.h"

#ifdef __cplusplus
extern "C" {
#endif

enum { MF_PREDICT_HEATING = 0, MF_PREDICT_BENDING, MF_PREDICT_LOCK, MF_PREDICT_TRANSIENT };
/* How intervals are made (mf_predict_intervals). */
enum { MF_UNC_NONE = 0, MF_UNC_LINEAR, MF_UNC_MC };

typedef struct mf_predict_options {
    int what;                  /* MF_PREDICT_* */
    mf_heating_options ho;     /* heating: drive, times */
    int bare;                  /* heating: a bare sample of sample_mm */
    double sample_mm[3];       /* L, W, t */
    int sweep;                 /* heating: cooling time against thickness */
    double sweep_mm[3];        /* from, to, step */
    size_t np;
    double *pressure;          /* [np] in the unit below (owned) */
    double unit_Pa;            /* Pa per pressure unit (psi by default) */
    size_t na;
    unsigned *active;          /* [na] hinge sets (bit i: hinge i+1; owned) */
    mf_bending_options bo;
    double tolerance_deg;      /* lock: NAN: the geometry's */
    double object_mm;          /* lock: the held object's diameter; NAN: the geometry's */
    double mount_deg;          /* lock: the base axis below the horizontal; NAN: the
                                * geometry's (mf_actuator.mount_deg) */
    char *compare;             /* bending: a recording to compare with (owned) */
    int uncertainty;           /* MF_UNC_*: linearisation by default */
    size_t draws;              /* Monte Carlo draws (default 1000) */
    unsigned long seed;        /* of the draws (default 1): reproducible */
    mf_progress_fn progress;   /* the draws' progress (NULL: none); */
    void *progress_ctx;        /* its ctx, the caller's */
    double release_s;          /* transient: the pressure off (default 600 s) */
    int active_state;          /* lock: the payload of the active state
                                * (pressure on, hinges heated), not the
                                * passive locked one */
    /* bending, lock: each hinge's own drive (--voltage 12,0,9: one value
     * per hinge of the geometry, 0 for a hinge not driven; its hinge set
     * the driven hinges); ndrive 0: one drive for the heated hinges */
    size_t ndrive;
    double drive_each[MF_HINGES_MAX];
    int sensitivity;           /* each uncertain input's share of each scalar
                                * output's variance, linearised (JSON
                                * "sensitivity"; mf_predict_intervals) */
    int strict;                /* a failure of the design (a hinge past the
                                * CPLA's melting onset or the silicone's
                                * limit) fails the prediction */
    unsigned given;            /* the options set (mf_predict_set): bit k for
                                * the k-th name of MF_PREDICT_OPTIONS */
} mf_predict_options;

/* The names mf_predict_set takes, separated by spaces. */
#define MF_PREDICT_OPTIONS                                                                 \
    "voltage current on duration dt stop-at-tg sample sweep pressure unit active "        \
    "nonlinear hinge-temperature tolerance compare uncertainty draws seed release state "      \
    "object strict mount sensitivity"

/* The defaults of `matfit predict what` ("heating", "bending", "lock" or
 * "transient": the activation and locking protocol in time, 24 psi held
 * from 0 to 600 s, 12 V on for 180 s, to 900 s in steps of 1 s, all
 * three hinges; no intervals);
 * MF_EINVAL for another word, MF_ENOMEM.  Clear with mf_predict_options_clear. */
int mf_predict_options_init(mf_predict_options *o, const char *what, mf_error *err);
void mf_predict_options_clear(mf_predict_options *o);
/* The same on the heap, for a program that does not share the struct:
 * NULL with err set (unknown what, out of memory); freed (and cleared)
 * by mf_predict_options_free (NULL is allowed). */
mf_predict_options *mf_predict_options_alloc(const char *what, mf_error *err);
void mf_predict_options_free(mf_predict_options *o);
/* Sets an option by its CLI name from its text (a flag takes NULL or "1");
 * MF_EINVAL with err naming the option, o then unchanged, also for an
 * option the model does not use (--sweep for bending, --tolerance for
 * heating, ...): no option is silently ignored. */
int mf_predict_set(mf_predict_options *o, const char *name, const char *value,
                   mf_error *err);

/* MF_OK when o's options go together, else MF_EINVAL saying which do not
 * (mf_predict_json checks it first; a front end may check before it loads
 * anything). */
int mf_predict_check(const mf_predict_options *o, mf_error *err);

/* The model on m and a as o asks, as a document: heating {steady_C, ...,
 * with "warnings" [{severity, quantity, message}] where a fitted function
 * (E, resistivity) is evaluated beyond the range it was fitted on, or one
 * of two quantities that could feed an input was used (m->chosen); MF_EINVAL
 * for options that contradict each other (a sweep's own drive and
 * --voltage, --hinge-temperature and a drive, a lock of several pressures).
 * time_s, temperature_C, silicone_C, current_A} (or a thickness sweep),
 * bending {hinge_temperature_C, silicone, rows[], comparison}, lock {...}.
 * ro reads the comparison's recording (may be NULL).  *doc is a new
 * reference; on error NULL and err names the cause. */
int mf_predict_json(const mf_materials *m, const mf_actuator *a, const mf_predict_options *o,
                    const mf_read_opts *ro, json_t **doc, mf_error *err);

/* Adds to doc (mf_predict_json's for m, a and o) 95 % intervals from
 * the parameter file P's uncertainties (each fitted function's
 * covariance, each scalar's standard error; m's inputs P does not give
 * with one are held), as o->uncertainty asks: by linearisation or by
 * Monte Carlo (o->draws from o->seed).  Keys: <key>_ci95 [lo, hi] beside
 * each scalar output (steady_C_ci95, time_to_tg_s_ci95, max_payload_g_ci95,
 * hinge_temperature_C_ci95, a bending row's joint_deg_ci95 as one pair per
 * joint, ...; null where the output is undefined), and "uncertainty":
 * {method, inputs, draws, seed, draws_undefined}.  MF_OK (nothing done for
 * MF_UNC_NONE) or MF_ENOMEM. */
int mf_predict_intervals(const mf_params *P, const mf_materials *m, const mf_actuator *a,
                         const mf_predict_options *o, json_t *doc, mf_error *err);

/* mf_predict_json from a parameter file, with its intervals
 * (mf_predict_intervals): P's materials for the actuator of geometry (a
 * JSON file, docs/ACTUATOR.md; NULL: the paper's), the quantities P lacks
 * and the model assumed named in assumed[nassumed] ("" when none; may be
 * NULL). */
int mf_predict_params_json(const mf_params *P, const char *geometry,
                           const mf_predict_options *o, const mf_read_opts *ro,
                           json_t **doc, char *assumed, size_t nassumed, mf_error *err);

/* A prediction's figure (pipeline/predict_figure.c) from its document
 * (mf_predict_json's, with intervals where computed): heating and
 * transient, the history (temperatures, the joints; the current or the
 * hinge below); bending, joint 1 against the pressure per hinge set with
 * its 95 % band where the rows carry one; "sensitivity" (any prediction
 * made with the sensitivity option), the tornado of its headline output
 * (lock: the payload; bending: the first row's joint 1; else the first):
 * each input's share of the variance, the largest at the top.  A new
 * reference; NULL for a prediction without one (lock, a sweep, no
 * sensitivity) or when out of memory. */
json_t *mf_predict_figure(const json_t *doc, const char *what);
/* The same from the document's JSON text, as JSON text (mf_free); NULL
 * as above or for text that is not JSON. */
char *mf_predict_figure_text(const char *doc_json, const char *what);

#ifdef __cplusplus
}
#endif

#endif
