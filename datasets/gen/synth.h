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
int synth_joule(FILE *fp, const struct synth_joule *p, gsl_rng *rng,
                struct synth_joule_truth *t);

#endif
