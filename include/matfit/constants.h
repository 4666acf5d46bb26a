/* matfit — one home for each default and conversion factor that more than
 * one module uses. */
#ifndef MATFIT_CONSTANTS_H
#define MATFIT_CONSTANTS_H

#ifdef __cplusplus
extern "C" {
#endif

/* Pa per psi (the paper's pressures): 1 lbf/in² = 4.4482216152605 N /
 * (0.0254 m)² exactly. */
#define MF_PA_PER_PSI 6894.757293168361

/* The glass transition assumed where neither an option nor the parameter
 * file (tg_dsc) gives one, °C: the paper's CPLA softens from about 55 °C
 * (its Figure 8: E falls to 60 % at 55 °C). */
#define MF_TG_DEFAULT_C 55.0

/* The temperatures a hinge must stay below where the parameter file does
 * not state them, degC: the CPLA's melting onset (the paper's DSC of the
 * filament melts with its peak at 154 degC; the reference batch's
 * endotherm starts at ~148 degC) and the silicone's service limit
 * (Smooth-On's useful temperature range of Ecoflex and Dragon Skin reaches
 * 450 degF, 232 degC). */
#define MF_CPLA_MELT_ONSET_C 148.0
#define MF_SILICONE_MAX_C 232.0

/* The largest rotation of one joint the bending model describes, deg: its
 * joints are beams bent at small rotation (the paper's reach 20-30 deg);
 * past a quarter turn a hinge has folded onto its neighbour and the
 * kinematics no longer hold, so a larger angle is no prediction. */
#define MF_JOINT_MAX_DEG 90.0

/* The tip load the paper's finger held, active (22 psi, hinges at 12 V)
 * and passive (locked after 24 psi, pressure off), "without causing any
 * device failure or dropping the weights", g: a failure the lock model
 * predicts below it contradicts that demonstration, and the prediction
 * names the assumption it rests on (docs/ACTUATOR.md, "The paper's
 * payload"). */
#define MF_PAPER_PAYLOAD_G 800.0

/* The most steps a predicted history may take (--duration / --dt): its
 * document holds every step of each series (about 25 MB at this bound). */
#define MF_PREDICT_MAX_STEPS 100000

#ifdef __cplusplus
}
#endif

#endif
