/* Synthetic raw recordings with known truth, in the FORMATS.md contract.
 *
 * Used by datasets/gen/generate.c to write the bundled reference batch and
 * by the tests to recover truth over randomised cases.  Each generator
 * writes one raw file to a FILE* and fills a truth struct; the noise comes
 * from the caller's seeded GSL generator. */
#ifndef MATFIT_SYNTH_H
#define MATFIT_SYNTH_H

#include <gsl/gsl_rng.h>
#include <stdio.h>

/* ---- resistance sweep: heating then cooling, with hysteresis -------- */
struct synth_resistance {
    double L_mm, W_mm, t_mm;
    double rho25;      /* Ω·m on the heating branch at 25 °C */
    double alpha;      /* 1/K, linear coefficient of the heating branch */
    double curv;       /* 1/K², quadratic coefficient (heating branch) */
    double hyst;       /* cooling − heating at mid-range, fraction of ρ */
    double Tmin, Tmax, step;  /* °C */
    double noise_rel;  /* relative noise of R */
    double noise_T;    /* °C */
};
struct synth_resistance_truth {
    double rho_ref, slope;     /* best line through both noise-free branches, ref 25 °C */
    double max_fraction, at_C; /* hysteresis: largest gap / heating branch */
    double loop_area;          /* ∫ (cool − heat) dT, Ω·m·K */
};
void synth_resistance_default(struct synth_resistance *p);
int synth_resistance(FILE *fp, const struct synth_resistance *p, gsl_rng *rng,
                     struct synth_resistance_truth *t);

/* ---- Joule heating then natural cooling (the paper's Figure 10) ------ */
struct synth_joule {
    double L_mm, W_mm, t_mm, density;  /* kg/m³ */
    double c;          /* J/(kg·K) */
    double h;          /* W/(m²·K) */
    double ambient;    /* °C, true */
    double ambient_logged; /* °C, written in the metadata */
    double rho25, alpha;   /* resistivity law, Ω·m and 1/K */
    double current;    /* A while on */
    double t_on;       /* s at which the source switches on */
    double tg;         /* switch off when T reaches this, °C */
    double t_end;      /* s */
    double dt;         /* sampling interval, s */
    double noise_T, noise_V;  /* °C, relative */
    int log_voltage;   /* write voltage_V */
};
struct synth_joule_truth {
    double C, H, c, h, ambient, t_off;
};
void synth_joule_default(struct synth_joule *p);
/* The sample's surface A (m²), its lumped time constant C/H (s) and the
 * current that heats it by dTss K at steady state (A), at rho25. */
double synth_joule_area(const struct synth_joule *p);
double synth_joule_tau(const struct synth_joule *p);
double synth_joule_current_for(const struct synth_joule *p, double dTss);
int synth_joule(FILE *fp, const struct synth_joule *p, gsl_rng *rng,
                struct synth_joule_truth *t);

/* ---- DSC heating scan ----------------------------------------------- */
#define SYNTH_DSC_MAXPEAKS 6
struct synth_dsc_peak {
    double center, sl, sr;  /* °C: bi-Gaussian, left and right widths */
    double enthalpy;        /* J/g, > 0 */
    int exo;
    double dcp;             /* J/(g·K) change of cp across it (sigmoidal) */
};
struct synth_dsc {
    double mass_mg, rate;   /* °C/min */
    double T0, T1, dT;      /* range and sampling, °C */
    double cp0, cp_slope;   /* glassy cp at 25 °C, J/(g·K), and slope */
    double tg_mid, tg_sigma;/* erf step: centre and sd, °C */
    double dcp_tg, cp_slope2;  /* step height J/(g·K), rubbery slope */
    size_t npeaks;
    struct synth_dsc_peak peaks[SYNTH_DSC_MAXPEAKS];
    double drift0, drift1, drift2;  /* instrument baseline, mW, per °C, per °C² */
    double wiggle_amp, wiggle_period; /* mW, °C */
    double noise;           /* mW */
    int exo_up;
    int no_tg;              /* baseline or noise only */
    double filler_fraction; /* written as metadata when > 0 (CPLA's carbon) */
};
struct synth_dsc_truth {
    double onset, midpoint, inflection, end, delta_cp;
    size_t npeaks;
    double p_onset[SYNTH_DSC_MAXPEAKS], p_peak[SYNTH_DSC_MAXPEAKS],
        p_end[SYNTH_DSC_MAXPEAKS], p_enthalpy[SYNTH_DSC_MAXPEAKS];
    int p_exo[SYNTH_DSC_MAXPEAKS];
};
void synth_dsc_default(struct synth_dsc *p);
int synth_dsc(FILE *fp, const struct synth_dsc *p, gsl_rng *rng,
              struct synth_dsc_truth *t);

/* ---- TMA -------------------------------------------------------------- */
struct synth_tma {
    double L0_mm, rate;
    double T0, T1, dT;
    double cte_below, cte_above;   /* 1/K */
    double Tg, width;              /* log-cosh blend, °C */
    double noise_um;
};
void synth_tma_default(struct synth_tma *p);
int synth_tma(FILE *fp, const struct synth_tma *p, gsl_rng *rng);
/* The same with an effect of printed parts above Tg: 1 shrinkage (an erf
 * relaxation with a slow tail), 2 probe indentation (growing as the
 * modulus falls), 3 cold crystallisation (an erf densification 30 K past
 * Tg with a tail), 4 the probe seating at the start (a hyperbolic
 * settle); strength in strain. */
int synth_tma_effect(FILE *fp, const struct synth_tma *p, int effect,
                     double strength, gsl_rng *rng);

/* ---- tensile specimen (ASTM D638 Type I) ----------------------------- */
struct synth_tensile {
    double temperature_C;
    double E;            /* Pa, the specimen's true modulus */
    double prop_limit;   /* strain at the end of the linear region */
    double sigma_u;      /* Pa, plateau the curve bends towards */
    double toe;          /* strain of slack take-up (0: none) */
    double strain_end;
    double width_mm, thickness_mm, gauge_mm, rate_mm_min, sample_hz;
    double noise_N;      /* load-cell noise */
    int force_extension; /* write extension_mm,force_N instead of strain,stress */
    char specimen[32];
    /* the artefacts of real recordings (0: none) */
    double strain_noise;   /* extensometer jitter, sd in strain (reversals) */
    double machine_K;      /* N/mm: the crosshead also measures the machine's
                            * deflection F/K (force_extension only) */
    double unload_at;      /* strain where a load–unload–reload cycle starts */
    double unload_to;      /* the strain the unloading returns to */
    double extenso_off_at; /* strain where the extensometer comes off: the
                            * strain signal freezes there while force rises */
};
void synth_tensile_default(struct synth_tensile *p);
int synth_tensile(FILE *fp, const struct synth_tensile *p, gsl_rng *rng);
/* The noise-free stress (Pa) at engineering strain e. */
double synth_tensile_stress(const struct synth_tensile *p, double e);
/* E(T) of the reference material: the paper's 1 GPa at 25 °C, 60 % at
 * 55 °C, 13.6 MPa at 80 °C, as a log-logistic curve (PARAMS.md). */
double synth_cpla_modulus(double T);
/* The log-logistic E(T) of PARAMS.md: p = {E_glassy, E_rubbery, T_m, s}. */
double synth_loglogistic(double T, const double p[4]);

/* ---- hyperelastic recording --------------------------------------- */
struct synth_hyper {
    int mode;              /* 0 uniaxial, 1 equibiaxial, 2 planar */
    int N;
    double mu[3], alpha[3];/* Ogden's convention, Pa */
    double lmax;           /* largest stretch */
    int npoints;
    double noise_rel;      /* relative stress noise */
    double rate_mm_min;
    char material[48];
};
void synth_hyper_default(struct synth_hyper *p);
int synth_hyper(FILE *fp, const struct synth_hyper *p, gsl_rng *rng);
double synth_ogden_stress(int mode, int N, const double *mu,
                          const double *alpha, double l);

/* ---- concealed effects in joule recordings (issue: diagnose) -------- */
enum synth_effect {
    SYN_CLEAN = 0,
    SYN_LAG,        /* a two-pole probe */
    SYN_ENCAP,      /* a three-node network: sample, silicone, holder */
    SYN_CONV,       /* natural convection (Churchill-like power) + radiation */
    SYN_DRIFT,      /* ambient drifting along a curve */
    SYN_CSTEP,      /* an erf-shaped heat-capacity step */
    SYN_OUT_OFFSET, /* outside: the probe's offset jumps once */
    SYN_OUT_DROPOUT,/* outside: the power drops out, not logged */
    SYN_OUT_HVAC,   /* outside: the ambient oscillates */
    SYN_OUT_HSTEP,  /* outside: the loss jumps at an instant (a draught) */
    SYN_NEFFECTS
};
const char *synth_effect_name(int e);
struct synth_concealed {
    struct synth_joule base;
    int effect;
    double strength;  /* 0..1, weak to strong */
    int effect2;      /* a second effect at once (SYN_CLEAN: none) */
    double strength2;
    /* a heat-capacity step's height (ΔC/C) and temperature given, as a
     * cross-test case's DSC would (0: from the strength and the Tg) */
    double cstep_dC, cstep_T;
    double phi;       /* AR(1) of the noise, 0 white */
    double event_t;   /* outside effects: when */
};
/* Writes the recording; returns each effect's main parameter in *param
 * and *param2 (either may be NULL). */
int synth_concealed(FILE *fp, const struct synth_concealed *p, gsl_rng *rng,
                    double *param, double *param2);

/* ---- an actuator's hinge heating (matfit calibrate) ------------------ */
#include "matfit/actuator.h"
/* Writes an `actuator_heating` recording of hinge 1 of actuator a on
 * materials m: V volts from 10 s to 250 s, 400 s in 0.5 s steps; with
 * sheet, physics the bundled model lacks: the neck's conduction warms the
 * sheet beside it (a third node of its own heat capacity losing to the
 * air through the silicone) instead of a sink at ambient; the IR reads
 * the encapsulation's face, face_fraction of the silicone node's rise
 * (1: the node itself); noise sd_T (degC) and sd_I (A).  Without sheet
 * and with face_fraction 1 it is the bundled model's own network. */
int synth_actuator_heating(FILE *fp, const mf_actuator *a, const mf_materials *m, double V,
                           int sheet, double face_fraction, double sd_T, double sd_I,
                           gsl_rng *rng);

#endif
