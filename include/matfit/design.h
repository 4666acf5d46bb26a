/* matfit — the inverse question (pipeline/design.c, docs/ACTUATOR.md
 * "Design"): which neck, sheet, drive and pressure give the current,
 * temperature, time, angle and payload a designer needs, with the hinge
 * kept below the CPLA's melting onset and the silicone's limit, no
 * runaway, and the designer's own limits held.  The bundled model
 * (matfit/predict.h) is searched by NLopt, a global stage (DIRECT-L) then
 * a local polish with the constraints (COBYLA), over the varied
 * dimensions' ranges.
 */
#ifndef MATFIT_DESIGN_H
#define MATFIT_DESIGN_H

#include <jansson.h>

#include "matfit/error.h"
#include "matfit/params.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The most targets, varied dimensions and limits one design takes (a
 * specification beyond it is refused, never cut short). */
#define MF_DESIGN_MAX 12

/* The outputs a target or limit names, separated by spaces: the heating
 * model's (at the drive), the bending model's joint of the first hinge of
 * the set and tip angle at the pressure, the lock's payload and time. */
#define MF_DESIGN_OUTPUTS                                                                  \
    "steady_current_A steady_C steady_power_W time_to_tg_s cooling_time_s "              \
    "steady_resistance_ohm joint_deg tip_angle_deg max_payload_g time_to_lock_s"
/* The dimensions and drives a design varies. */
#define MF_DESIGN_VARIABLES                                                                \
    "hinge_width_mm hinge_length_mm hinge_thickness_mm sheet_thickness_mm "               \
    "sheet_width_mm encap_above_mm encap_below_mm hinge1_pos_mm .. hinge9_pos_mm "         \
    "voltage current pressure_psi"

typedef struct mf_design_spec mf_design_spec;

/* An empty specification (24 psi, hinges 123, 12 V unless varied), the
 * caller's (mf_design_spec_free); NULL when out of memory. */
mf_design_spec *mf_design_spec_alloc(void);
void mf_design_spec_free(mf_design_spec *s);
/* Adds to s: kind "target" "KEY=VALUE", "vary" "NAME=LO:HI", "limit"
 * "KEY<=VALUE" or "KEY>=VALUE", or a setting: "pressure" (psi), "active"
 * (a hinge set, "123"), "voltage" or "current" (the drive when not
 * varied).  MF_EINVAL naming the text and what was expected (an unknown
 * key, LO >= HI, more than MF_DESIGN_MAX), s then unchanged. */
int mf_design_spec_add(mf_design_spec *s, const char *kind, const char *text, mf_error *err);

/* The design for P (its materials) on the actuator of geometry (a JSON
 * file, NULL: the paper's), as a document: {"design": {name: value},
 * "geometry": {the geometry file predict takes}, "targets": [{key, target,
 * value, ci95, met, deviation}], "limits": [{key, bound, value, active}],
 * "active": [what stops the design where a target is not met: a bound, a
 * limit, the temperature limit], "sensitivity": {target: {name:
 * elasticity}}, "feasible", "evaluations", "message"}.  A target not met
 * is a result (feasible false, said by how much and what stops it), not
 * an error.  MF_EINVAL for a specification without targets or varied
 * dimensions; MF_EINPUT from P or the geometry. *doc a new reference. */
int mf_design_run(const mf_params *P, const char *geometry, const mf_design_spec *s,
                  json_t **doc, mf_error *err);

#ifdef __cplusplus
}
#endif

#endif
