/* Synthetic recordings with known truth (datasets/gen/synth.h). */
#include "synth.h"

#include <gsl/gsl_randist.h>
#include <math.h>
#include <string.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* ---- resistance ------------------------------------------------------ */

void synth_resistance_default(struct synth_resistance *p)
{
    /* the paper: 10 × 10 × 2 mm, room temperature to 55 °C and back */
    p->L_mm = 10;
    p->W_mm = 10;
    p->t_mm = 2;
    p->rho25 = 0.50;
    p->alpha = 0.004;
    p->curv = 1.5e-5;
    p->hyst = 0.012;
    p->Tmin = 23;
    p->Tmax = 55;
    p->step = 1;
    p->noise_rel = 0.002;
    p->noise_T = 0.05;
}

static double rho_heat(const struct synth_resistance *p, double T)
{
    double d = T - 25;
    return p->rho25 * (1 + p->alpha * d + p->curv * d * d);
}

/* The cooling branch lies above the heating one by a lens that closes at
 * both ends of the sweep. */
static double rho_cool(const struct synth_resistance *p, double T)
{
    double u = (T - p->Tmin) / (p->Tmax - p->Tmin);
    return rho_heat(p, T) + p->hyst * p->rho25 * 4 * u * (1 - u);
}

int synth_resistance(FILE *fp, const struct synth_resistance *p, gsl_rng *rng,
                     struct synth_resistance_truth *t)
{
    double geo = (p->L_mm * 1e-3) / (p->W_mm * 1e-3 * p->t_mm * 1e-3);
    fprintf(fp, "# test = resistance\n# length_mm = %.6g\n# width_mm = %.6g\n"
                "# thickness_mm = %.6g\n# sample = synthetic CPLA\n"
                "# generator = datasets/gen/synth.c\n"
                "time_s,temperature_C,resistance_ohm\n",
            p->L_mm, p->W_mm, p->t_mm);
    int nup = (int)floor((p->Tmax - p->Tmin) / p->step + 0.5);
    double sx = 0, sy = 0, sxx = 0, sxy = 0, n = 0, time = 0;
    for (int pass = 0; pass < 2; pass++)
        for (int k = pass; k <= nup; k++) {
            double T = pass == 0 ? p->Tmin + k * p->step
                                 : p->Tmax - k * p->step;
            double rho = pass == 0 ? rho_heat(p, T) : rho_cool(p, T);
            double R = rho * geo * (1 + gsl_ran_gaussian(rng, p->noise_rel));
            double Tm = T + gsl_ran_gaussian(rng, p->noise_T);
            fprintf(fp, "%.1f,%.4f,%.6g\n", time, Tm, R);
            time += 60;
            double x = T - 25;
            sx += x;
            sy += rho;
            sxx += x * x;
            sxy += x * rho;
            n++;
        }
    if (t) {
        t->slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
        t->rho_ref = (sy - t->slope * sx) / n;
        t->max_fraction = 0;
        t->loop_area = 0;
        int m = 2000;
        for (int i = 0; i <= m; i++) {
            double T = p->Tmin + (p->Tmax - p->Tmin) * i / m;
            double g = rho_cool(p, T) - rho_heat(p, T);
            double f = g / rho_heat(p, T);
            if (fabs(f) > fabs(t->max_fraction)) {
                t->max_fraction = f;
                t->at_C = T;
            }
            t->loop_area += g * (p->Tmax - p->Tmin) / m * (i == 0 || i == m ? 0.5 : 1);
        }
    }
    return 0;
}

/* ---- Joule heating and cooling -------------------------------------- */

void synth_joule_default(struct synth_joule *p)
{
    /* the paper's Figure 10: 10 × 10 × 2 mm at 50 mA until Tg, then
     * natural cooling (about 120 s from Tg to room temperature) */
    p->L_mm = 10;
    p->W_mm = 10;
    p->t_mm = 2;
    p->density = 1210;
    p->c = 1800;
    p->h = 45;
    p->ambient = 22.0;
    p->ambient_logged = 22.0;
    p->rho25 = 0.50;
    p->alpha = 0.004;
    p->current = 0.050;
    p->t_on = 10;
    p->tg = 55;
    p->t_end = 260;
    p->dt = 0.5;
    p->noise_T = 0.08;
    p->noise_V = 0.002;
    p->log_voltage = 1;
}

struct joule_state {
    const struct synth_joule *p;
    double C, H, R25, dRdT;
};

static double joule_rhs(const struct joule_state *s, double T, double I)
{
    double R = s->R25 + s->dRdT * (T - 25);
    return (I * I * R - s->H * (T - s->p->ambient)) / s->C;
}

double synth_joule_area(const struct synth_joule *p)
{
    double L = p->L_mm * 1e-3, W = p->W_mm * 1e-3, t = p->t_mm * 1e-3;
    return 2 * (L * W + L * t + W * t);
}

double synth_joule_tau(const struct synth_joule *p)
{
    double L = p->L_mm * 1e-3, W = p->W_mm * 1e-3, t = p->t_mm * 1e-3;
    return p->density * L * W * t * p->c / (p->h * synth_joule_area(p));
}

double synth_joule_current_for(const struct synth_joule *p, double dTss)
{
    double L = p->L_mm * 1e-3, W = p->W_mm * 1e-3, t = p->t_mm * 1e-3;
    return sqrt(p->h * synth_joule_area(p) * dTss / (p->rho25 * L / (W * t)));
}

int synth_joule(FILE *fp, const struct synth_joule *p, gsl_rng *rng,
                struct synth_joule_truth *t)
{
    double L = p->L_mm * 1e-3, W = p->W_mm * 1e-3, th = p->t_mm * 1e-3;
    double m = p->density * L * W * th, A = 2 * (L * W + L * th + W * th);
    struct joule_state s = {p, m * p->c, p->h * A, p->rho25 * L / (W * th),
                            p->rho25 * p->alpha * L / (W * th)};
    fprintf(fp, "# test = joule\n# length_mm = %.6g\n# width_mm = %.6g\n"
                "# thickness_mm = %.6g\n# density_kg_m3 = %.6g\n"
                "# ambient_C = %.4g\n# drive = current\n"
                "# generator = datasets/gen/synth.c\n",
            p->L_mm, p->W_mm, p->t_mm, p->density, p->ambient_logged);
    fprintf(fp, p->log_voltage ? "time_s,current_A,voltage_V,temperature_C\n"
                               : "time_s,current_A,temperature_C\n");
    /* RK4 on a step 20 times finer than the sampling; the source switches
     * on and off on sample instants (FORMATS.md: zero-order hold). */
    double T = p->ambient, I = 0, t_off = -1;
    int on = 0, done = 0;
    int nsteps = (int)floor(p->t_end / p->dt + 0.5);
    for (int k = 0; k <= nsteps; k++) {
        double time = k * p->dt;
        if (!done && !on && time >= p->t_on - 1e-9)
            on = 1;
        if (on && T >= p->tg) {
            on = 0;
            done = 1;
            t_off = time;
        }
        I = on ? p->current : 0.0;
        double R = s.R25 + s.dRdT * (T - 25);
        double Tm = T + gsl_ran_gaussian(rng, p->noise_T);
        /* milliseconds, or as many digits as a finer sampling needs */
        int td = p->dt >= 1e-3 ? 3 : 3 + (int)ceil(-log10(p->dt) - 3 + 1e-9);
        if (p->log_voltage) {
            double V = I * R * (1 + gsl_ran_gaussian(rng, p->noise_V));
            fprintf(fp, "%.*f,%.6g,%.6g,%.4f\n", td, time, I, V, Tm);
        } else {
            fprintf(fp, "%.*f,%.6g,%.4f\n", td, time, I, Tm);
        }
        double h = p->dt / 20;
        for (int j = 0; j < 20; j++) {
            double k1 = joule_rhs(&s, T, I);
            double k2 = joule_rhs(&s, T + 0.5 * h * k1, I);
            double k3 = joule_rhs(&s, T + 0.5 * h * k2, I);
            double k4 = joule_rhs(&s, T + h * k3, I);
            T += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
        }
    }
    if (t) {
        t->C = s.C;
        t->H = s.H;
        t->c = p->c;
        t->h = p->h;
        t->ambient = p->ambient;
        t->t_off = t_off;
    }
    return 0;
}

/* ---- DSC ----------------------------------------------------------------- */

void synth_dsc_default(struct synth_dsc *p)
{
    /* the paper: 35–185 °C at 10 °C/min; Tg 55 °C; melting at 124.4 and
     * 154 °C; PLA's cold crystallisation near 100 °C */
    memset(p, 0, sizeof *p);
    p->mass_mg = 8.0;
    p->rate = 10.0;
    p->T0 = 35;
    p->T1 = 185;
    p->dT = 0.05;
    p->cp0 = 1.25;
    p->cp_slope = 0.0035;
    p->tg_mid = 57.0;
    p->tg_sigma = 1.2;
    p->dcp_tg = 0.40;
    p->cp_slope2 = 0.0025;
    p->npeaks = 3;
    p->peaks[0] = (struct synth_dsc_peak){100.0, 3.5, 3.0, 18.0, 1, 0.0};
    p->peaks[1] = (struct synth_dsc_peak){124.4, 2.6, 1.8, 6.0, 0, 0.0};
    p->peaks[2] = (struct synth_dsc_peak){154.0, 3.0, 1.6, 24.0, 0, 0.03};
    p->drift0 = 0.05;
    p->drift1 = 4e-4;
    p->drift2 = 2e-6;
    p->wiggle_amp = 0.0;
    p->wiggle_period = 7.0;
    p->noise = 0.004;
    p->exo_up = 1;
}

static double bigauss_pdf(double T, double c, double sl, double sr)
{
    double s = T < c ? sl : sr;
    return 2.0 / (sqrt(2 * M_PI) * (sl + sr)) * exp(-0.5 * (T - c) * (T - c) / (s * s));
}

static double bigauss_cdf(double T, double c, double sl, double sr)
{
    double w = 2.0 / (sl + sr);
    if (T < c)
        return w * sl * 0.5 * erfc((c - T) / (sl * sqrt(2.0)));
    return w * sl * 0.5 + w * sr * 0.5 * erf((T - c) / (sr * sqrt(2.0)));
}

/* Exothermic-positive specific heat flow (W/g) without the instrument:
 * −β·cp(T) with an erf glass step, plus the peaks and their cp changes. */
static double dsc_signal(const struct synth_dsc *p, double T, int with_peaks)
{
    double beta = p->rate / 60.0;
    double cp = p->cp0 + p->cp_slope * (T - 25);
    if (!p->no_tg) {
        double F = 0.5 * erfc(-(T - p->tg_mid) / (p->tg_sigma * sqrt(2.0)));
        double rub = p->cp0 + p->cp_slope * (p->tg_mid - 25) + p->dcp_tg +
                     p->cp_slope2 * (T - p->tg_mid);
        cp = cp * (1 - F) + rub * F;
    }
    double y = -beta * cp;
    if (with_peaks)
        for (size_t k = 0; k < p->npeaks; k++) {
            const struct synth_dsc_peak *q = &p->peaks[k];
            double g = bigauss_pdf(T, q->center, q->sl, q->sr);
            y += (q->exo ? 1 : -1) * q->enthalpy * beta * g;
            y -= beta * q->dcp * bigauss_cdf(T, q->center, q->sl, q->sr);
        }
    return y;
}

int synth_dsc(FILE *fp, const struct synth_dsc *p, gsl_rng *rng,
              struct synth_dsc_truth *t)
{
    fprintf(fp, "# test = dsc\n# mass_mg = %.6g\n# rate_C_per_min = %.6g\n"
                "# exo = %s\n",
            p->mass_mg, p->rate, p->exo_up ? "up" : "down");
    if (p->filler_fraction > 0)
        fprintf(fp, "# filler_fraction = %.6g\n", p->filler_fraction);
    fprintf(fp, "# instrument = synthetic (datasets/gen/synth.c)\n"
                "time_s,temperature_C,heat_flow_mW\n");
    int n = (int)floor((p->T1 - p->T0) / p->dT + 0.5);
    for (int i = 0; i <= n; i++) {
        double T = p->T0 + i * p->dT;
        double x = T - p->T0;
        double hf = p->mass_mg * dsc_signal(p, T, 1) + p->drift0 +
                    p->drift1 * x + p->drift2 * x * x +
                    p->wiggle_amp * sin(2 * M_PI * T / p->wiggle_period) +
                    gsl_ran_gaussian(rng, p->noise);
        fprintf(fp, "%.3f,%.4f,%.6f\n", x / (p->rate / 60.0), T,
                (p->exo_up ? 1 : -1) * hf);
    }
    if (!t)
        return 0;
    memset(t, 0, sizeof *t);
    /* Tg truth: the ASTM E1356 construction on the noise-free curve, its
     * baselines fitted over fixed windows well clear of the step. */
    if (!p->no_tg) {
        double s = p->tg_sigma, c = p->tg_mid;
        double lo[2] = {c - 4 * s - 8, c - 4 * s}, hi[2] = {c + 4 * s, c + 4 * s + 8};
        double L[2][2];
        for (int b = 0; b < 2; b++) {
            const double *w = b ? hi : lo;
            double sx = 0, sy = 0, sxx = 0, sxy = 0;
            int m = 200;
            for (int i = 0; i <= m; i++) {
                double T = w[0] + (w[1] - w[0]) * i / m;
                double y = p->mass_mg * dsc_signal(p, T, 0) + p->drift0 +
                           p->drift1 * (T - p->T0) + p->drift2 * (T - p->T0) * (T - p->T0);
                sx += T;
                sy += y;
                sxx += T * T;
                sxy += T * y;
            }
            double k = m + 1;
            L[b][1] = (k * sxy - sx * sy) / (k * sxx - sx * sx);
            L[b][0] = (sy - L[b][1] * sx) / k;
        }
        double best = 0, Ti = c, h = 1e-4;
#define SIG(T) (p->mass_mg * dsc_signal(p, (T), 0) + p->drift0 + p->drift1 * ((T) - p->T0) + p->drift2 * ((T) - p->T0) * ((T) - p->T0))
        for (int i = -4000; i <= 4000; i++) {
            double T = c + 5 * s * i / 4000.0;
            double sl = fabs((SIG(T + h) - SIG(T - h)) / (2 * h) -
                             0.5 * (L[0][1] + L[1][1]));
            if (sl > best) {
                best = sl;
                Ti = T;
            }
        }
        double yi = SIG(Ti), si = (SIG(Ti + h) - SIG(Ti - h)) / (2 * h);
        t->inflection = Ti;
        t->onset = Ti - (yi - (L[0][0] + L[0][1] * Ti)) / (si - L[0][1]);
        t->end = Ti - (yi - (L[1][0] + L[1][1] * Ti)) / (si - L[1][1]);
        double a = t->onset - s, b = t->end + s;
        for (int it = 0; it < 200; it++) {
            double m = 0.5 * (a + b);
            double fm = SIG(m) - 0.5 * (L[0][0] + L[0][1] * m + L[1][0] + L[1][1] * m);
            double fa = SIG(a) - 0.5 * (L[0][0] + L[0][1] * a + L[1][0] + L[1][1] * a);
            if (fm * fa > 0)
                a = m;
            else
                b = m;
        }
#undef SIG
        t->midpoint = 0.5 * (a + b);
        double ht = (L[1][0] + L[1][1] * t->midpoint) - (L[0][0] + L[0][1] * t->midpoint);
        t->delta_cp = fabs(ht) / p->mass_mg / (p->rate / 60.0);
    }
    /* Peaks: the bi-Gaussian's tangent construction is exact:
     * onset c − 2σ_left, end c + 2σ_right. */
    t->npeaks = p->npeaks;
    for (size_t k = 0; k < p->npeaks; k++) {
        const struct synth_dsc_peak *q = &p->peaks[k];
        t->p_onset[k] = q->center - 2 * q->sl;
        t->p_peak[k] = q->center;
        t->p_end[k] = q->center + 2 * q->sr;
        t->p_enthalpy[k] = q->enthalpy;
        t->p_exo[k] = q->exo;
    }
    return 0;
}

/* ---- TMA ----------------------------------------------------------------- */

void synth_tma_default(struct synth_tma *p)
{
    /* the paper: ~12 × 12 × 1.7 mm, room temperature to 80 °C at 3 °C/min;
     * CTE 169 and 420.16 µm/(m·°C) below and above Tg */
    p->L0_mm = 1.7;
    p->rate = 3.0;
    p->T0 = 25;
    p->T1 = 80;
    p->dT = 0.1;
    p->cte_below = 169e-6;
    p->cte_above = 420.16e-6;
    p->Tg = 55;
    p->width = 1.5;
    p->noise_um = 0.03;
}

int synth_tma(FILE *fp, const struct synth_tma *p, gsl_rng *rng)
{
    return synth_tma_effect(fp, p, 0, 0, rng);
}

/* A log-cosh knee: the two lines meet at Tg, rounded over ~width. */
int synth_tma_effect(FILE *fp, const struct synth_tma *p, int effect,
                     double strength, gsl_rng *rng)
{
    fprintf(fp, "# test = tma\n# initial_height_mm = %.6g\n"
                "# rate_C_per_min = %.6g\n# sample = synthetic CPLA\n"
                "time_s,temperature_C,dimension_change_um\n",
            p->L0_mm, p->rate);
    int n = (int)floor((p->T1 - p->T0) / p->dT + 0.5);
    double a = 0.5 * (p->cte_below + p->cte_above), b = 0.5 * (p->cte_above - p->cte_below);
    double x0 = p->T0 - p->Tg;
    double e0 = a * x0 + b * p->width * log(cosh(x0 / p->width));
    for (int i = 0; i <= n; i++) {
        double T = p->T0 + i * p->dT, x = T - p->Tg;
        double eps = a * x + b * p->width * log(cosh(x / p->width)) - e0;
        if (effect == 1) /* relaxation of frozen-in orientation, with a tail */
            eps -= strength * (0.8 * 0.5 * erfc(-(T - p->Tg - 6) / 3.0) +
                               0.2 * (x > 0 ? 1 - exp(-x / 15) : 0));
        else if (effect == 2) /* indentation: compliance rising past Tg */
            eps -= x > 0 ? strength * pow(x / 20, 2.5) : 0;
        else if (effect == 3) /* cold crystallisation: densification well
                               * above Tg, an erf with a slow tail */
            eps -= strength * (0.85 * 0.5 * erfc(-(T - p->Tg - 30) / 5.0) +
                               0.15 * (x > 30 ? 1 - exp(-(x - 30) / 20) : 0));
        else if (effect == 4) /* the probe seating: a hyperbolic settle */
            eps -= strength * (1 - 1 / (1 + (T - p->T0) / 0.7));
        double dl = eps * p->L0_mm * 1e3 + gsl_ran_gaussian(rng, p->noise_um);
        fprintf(fp, "%.2f,%.4f,%.5f\n", (T - p->T0) / (p->rate / 60.0), T, dl);
    }
    return 0;
}

/* ---- tensile --------------------------------------------------------- */

void synth_tensile_default(struct synth_tensile *p)
{
    /* ASTM D638 Type I, 2 mm thick, 3 mm/min (the paper) */
    memset(p, 0, sizeof *p);
    p->temperature_C = 25;
    p->E = 1.0e9;
    p->prop_limit = 0.012;
    p->sigma_u = 30e6;
    p->toe = 0;
    p->strain_end = 0.03;
    p->width_mm = 13;
    p->thickness_mm = 2;
    p->gauge_mm = 50;
    p->rate_mm_min = 3;
    p->sample_hz = 20;
    p->noise_N = 0.05;
    snprintf(p->specimen, sizeof p->specimen, "S1");
}

double synth_loglogistic(double T, const double p[4])
{
    return p[1] + (p[0] - p[1]) / (1 + pow((T + 273.15) / (p[2] + 273.15), p[3]));
}

double synth_cpla_modulus(double T)
{
    static const double p[4] = {1.0e9, 10.0e6, 56.6, 81.7};
    return synth_loglogistic(T, p);
}

/* Slack taken up quadratically over `toe`, linear to the proportional
 * limit, then bending smoothly (tanh, C¹) towards a plateau. */
double synth_tensile_stress(const struct synth_tensile *p, double e)
{
    double x = e;
    if (p->toe > 0) {
        if (e < p->toe)
            return p->E * e * e / (2 * p->toe);
        x = e - p->toe / 2;
    }
    if (x <= p->prop_limit)
        return p->E * x;
    double sp = p->E * p->prop_limit, span = p->sigma_u - sp;
    return sp + span * tanh(p->E * (x - p->prop_limit) / span);
}

int synth_tensile(FILE *fp, const struct synth_tensile *p, gsl_rng *rng)
{
    double A = p->width_mm * p->thickness_mm; /* mm² */
    fprintf(fp, "# test = tensile\n# temperature_C = %.4g\n# specimen = %s\n"
                "# width_mm = %.6g\n# thickness_mm = %.6g\n"
                "# gauge_length_mm = %.6g\n# rate_mm_per_min = %.6g\n"
                "# standard = ASTM D638 Type I\n",
            p->temperature_C, p->specimen, p->width_mm, p->thickness_mm,
            p->gauge_mm, p->rate_mm_min);
    fprintf(fp, p->force_extension ? "time_s,extension_mm,force_N\n"
                                   : "time_s,strain,stress_MPa\n");
    double de = p->rate_mm_min / 60.0 / p->sample_hz / p->gauge_mm;
    int n = (int)ceil(p->strain_end / de);
    /* a load–unload–reload cycle: the strain path goes up to unload_at,
     * back to unload_to and up again; the stress follows the elastic line
     * below the curve's envelope */
    int cycle = p->unload_at > 0 && p->unload_to < p->unload_at;
    int extra = cycle ? 2 * (int)ceil((p->unload_at - p->unload_to) / de) : 0;
    double su = cycle ? synth_tensile_stress(p, p->unload_at) : 0;
    double frozen = NAN;
    for (int i = 0; i <= n + extra; i++) {
        double e = i * de, s;
        if (cycle && e > p->unload_at) {
            double back = e - p->unload_at, span = p->unload_at - p->unload_to;
            if (back <= 2 * span) { /* down, then up to unload_at again */
                double ec = back <= span ? p->unload_at - back : p->unload_to + (back - span);
                e = ec;
                s = fmax(0, su - p->E * (p->unload_at - ec));
            } else {
                e -= 2 * span;
                s = synth_tensile_stress(p, e);
            }
        } else {
            s = synth_tensile_stress(p, e);
        }
        double F = s * 1e-6 * A + gsl_ran_gaussian(rng, p->noise_N);
        double t = i / p->sample_hz;
        double em = e;
        if (p->strain_noise > 0)
            em += gsl_ran_gaussian(rng, p->strain_noise);
        if (p->extenso_off_at > 0 && e >= p->extenso_off_at) {
            if (isnan(frozen))
                frozen = em;
            em = frozen;
        }
        if (p->force_extension)
            fprintf(fp, "%.3f,%.7f,%.5f\n", t,
                    em * p->gauge_mm + (p->machine_K > 0 ? F / p->machine_K : 0), F);
        else
            fprintf(fp, "%.3f,%.8f,%.7f\n", t, em, F / A);
    }
    return 0;
}

/* ---- hyperelastic ------------------------------------------------------ */

void synth_hyper_default(struct synth_hyper *p)
{
    /* a Dragon Skin 30-like silicone to 250 % strain (ASTM D412 at
     * 500 mm/min, the paper) */
    memset(p, 0, sizeof *p);
    p->mode = 0;
    p->N = 2;
    p->mu[0] = 0.17e6;
    p->alpha[0] = 2.4;
    p->mu[1] = 0.0025e6;
    p->alpha[1] = 5.5;
    p->lmax = 3.5;
    p->npoints = 120;
    p->noise_rel = 0.005;
    p->rate_mm_min = 500;
    snprintf(p->material, sizeof p->material, "silicone (Dragon Skin 30-like)");
}

double synth_ogden_stress(int mode, int N, const double *mu, const double *alpha,
                          double l)
{
    double s = 0;
    for (int i = 0; i < N; i++) {
        double a = alpha[i];
        double second = mode == 1 ? pow(l, -2 * a - 1)
                                  : (mode == 2 ? pow(l, -a - 1) : pow(l, -a / 2 - 1));
        s += mu[i] * (pow(l, a - 1) - second);
    }
    return s;
}

int synth_hyper(FILE *fp, const struct synth_hyper *p, gsl_rng *rng)
{
    static const char *modes[3] = {"uniaxial", "equibiaxial", "planar"};
    fprintf(fp, "# test = uniaxial\n# mode = %s\n# material = %s\n"
                "# standard = ASTM D412\n# rate_mm_per_min = %.6g\n"
                "stretch,nominal_stress_MPa\n",
            modes[p->mode], p->material, p->rate_mm_min);
    for (int i = 1; i <= p->npoints; i++) {
        double l = 1 + (p->lmax - 1) * i / p->npoints;
        double P = synth_ogden_stress(p->mode, p->N, p->mu, p->alpha, l) *
                   (1 + gsl_ran_gaussian(rng, p->noise_rel));
        fprintf(fp, "%.6f,%.8f\n", l, P / 1e6);
    }
    return 0;
}

/* ---- concealed effects ----------------------------------------------------- */

const char *synth_effect_name(int e)
{
    static const char *names[SYN_NEFFECTS] = {
        "none", "sensor_lag", "encapsulation", "natural_convection",
        "ambient_drift", "heat_capacity_step", "outside:offset_jump",
        "outside:power_dropout", "outside:ambient_oscillation", "outside:loss_jump"};
    return e >= 0 && e < SYN_NEFFECTS ? names[e] : "?";
}

struct cstate {
    const struct synth_concealed *p;
    double C, H, A, R25, dRdT;
    double prm[SYN_NEFFECTS][4]; /* each effect's own parameters */
};

/* Whether the recording has effect e (first or second). */
static int has(const struct cstate *s, int e)
{
    return s->p->effect == e || (s->p->effect2 == e && e != SYN_CLEAN);
}

/* Richer physics than the registry's formulas, on purpose; two effects
 * compose as two mechanisms would. */
static void c_rhs(const struct cstate *s, double t, const double *y, double I,
                  double *f)
{
    const struct synth_joule *b = &s->p->base;
    double Ta = b->ambient, T = y[0];
    if (has(s, SYN_DRIFT)) /* a drift that is not quite linear: accelerating */
        Ta += s->prm[SYN_DRIFT][0] * t * (1 + 0.3 * t / b->t_end);
    if (has(s, SYN_OUT_HVAC))
        Ta += s->prm[SYN_OUT_HVAC][0] * sin(2 * M_PI * t / s->prm[SYN_OUT_HVAC][1]);
    double on = 1;
    if (has(s, SYN_OUT_DROPOUT) && t >= s->p->event_t &&
        t < s->p->event_t + s->prm[SYN_OUT_DROPOUT][0])
        on = 0;
    double P = on * I * I * (s->R25 + s->dRdT * (T - 25));
    double C = s->C;
    if (has(s, SYN_CSTEP))
        C *= 1 + s->prm[SYN_CSTEP][0] * 0.5 *
                     erfc(-(T - s->prm[SYN_CSTEP][1]) / (1.5 * sqrt(2.0)));
    /* the loss from the node that meets the air */
    double Tout = has(s, SYN_ENCAP) ? y[2] : T;
    double Hs = s->H;
    if (has(s, SYN_OUT_HSTEP) && t >= s->p->event_t)
        Hs *= s->prm[SYN_OUT_HSTEP][0];
    double loss = Hs * (Tout - Ta);
    if (has(s, SYN_CONV)) {
        /* h ∝ ΔT^n with a floor, plus radiation εσA(T⁴ − Ta⁴) */
        double d = fabs(Tout - Ta) + 1e-9;
        loss = Hs * (Tout - Ta) * pow(d / 15.0, s->prm[SYN_CONV][0]) +
               0.9 * 5.670374e-8 * s->A * (pow(Tout + 273.15, 4) - pow(Ta + 273.15, 4));
    }
    if (has(s, SYN_ENCAP)) {
        /* sample ↔ silicone ↔ holder → ambient, and a little directly */
        const double *q = s->prm[SYN_ENCAP];
        double C2 = s->C * q[0], C3 = s->C * q[1];
        double G12 = s->H * q[2], G23 = s->H * 3, H1 = 0.1 * s->H;
        f[0] = (P - G12 * (T - y[1]) - H1 * (T - Ta)) / C;
        f[1] = (G12 * (T - y[1]) - G23 * (y[1] - y[2])) / C2;
        f[2] = (G23 * (y[1] - y[2]) - loss) / C3;
    } else {
        f[0] = (P - loss) / C;
        f[1] = f[2] = 0;
    }
    /* the probe: two cascaded lags behind the sample */
    if (has(s, SYN_LAG)) {
        f[3] = (T - y[3]) / s->prm[SYN_LAG][0];
        f[4] = (y[3] - y[4]) / s->prm[SYN_LAG][1];
    } else {
        f[3] = f[4] = 0;
    }
}

/* Effect e's parameters at strength k (0..1, weak to strong). */
static void effect_params(struct cstate *s, int e, double k, double tau, gsl_rng *rng)
{
    const struct synth_joule *b = &s->p->base;
    double *q = s->prm[e];
    switch (e) {
    case SYN_LAG: q[0] = tau * (0.05 + 0.25 * k); q[1] = 0.4 * q[0]; break;
    case SYN_ENCAP: q[0] = 0.6 + 2.5 * k; q[1] = 1.5 + 3 * k; q[2] = 3.0 - 2.0 * k; break;
    case SYN_CONV: q[0] = 0.2 + 0.5 * k; break;
    case SYN_DRIFT: q[0] = (0.003 + 0.012 * k) * (gsl_rng_uniform(rng) < 0.5 ? -1 : 1); break;
    case SYN_CSTEP:
        /* cross-test cases give the step's temperature and height */
        q[0] = s->p->cstep_dC > 0 ? s->p->cstep_dC : 0.25 + 0.8 * k;
        q[1] = s->p->cstep_T > 0 ? s->p->cstep_T : b->ambient + 0.5 * (b->tg - b->ambient);
        break;
    case SYN_OUT_OFFSET: q[0] = (8 + 7 * k) * b->noise_T; break;
    case SYN_OUT_DROPOUT: q[0] = (0.05 + 0.1 * k) * tau; break;
    case SYN_OUT_HVAC: q[0] = 0.5 + 1.0 * k; q[1] = (1.5 + 1.5 * k) * tau; break;
    case SYN_OUT_HSTEP: q[0] = 1.15 + 0.35 * k; break;
    default: break;
    }
}

int synth_concealed(FILE *fp, const struct synth_concealed *p, gsl_rng *rng,
                    double *param, double *param2)
{
    const struct synth_joule *b = &p->base;
    double L = b->L_mm * 1e-3, W = b->W_mm * 1e-3, th = b->t_mm * 1e-3;
    double m = b->density * L * W * th, A = 2 * (L * W + L * th + W * th);
    struct cstate s = {p, m * b->c, b->h * A, A, b->rho25 * L / (W * th),
                       b->rho25 * b->alpha * L / (W * th), {{0}}};
    double tau = s.C / s.H;
    effect_params(&s, p->effect, p->strength, tau, rng);
    if (p->effect2 != SYN_CLEAN)
        effect_params(&s, p->effect2, p->strength2, tau, rng);
    if (param)
        *param = s.prm[p->effect][0];
    if (param2)
        *param2 = p->effect2 != SYN_CLEAN ? s.prm[p->effect2][0] : 0;
    fprintf(fp, "# test = joule\n# length_mm = %.6g\n# width_mm = %.6g\n"
                "# thickness_mm = %.6g\n# density_kg_m3 = %.6g\n"
                "# ambient_C = %.4g\n# drive = current\n",
            b->L_mm, b->W_mm, b->t_mm, b->density, b->ambient_logged);
    fprintf(fp, "time_s,current_A,voltage_V,temperature_C\n");
    double y[5] = {b->ambient, b->ambient, b->ambient, b->ambient, b->ambient};
    double noise = 0;
    int on = 0, done = 0;
    int nsteps = (int)floor(b->t_end / b->dt + 0.5);
    for (int i = 0; i <= nsteps; i++) {
        double time = i * b->dt;
        if (!done && !on && time >= b->t_on - 1e-9)
            on = 1;
        if (on && y[0] >= b->tg) {
            on = 0;
            done = 1;
        }
        double I = on ? b->current : 0.0;
        double Tm = has(&s, SYN_LAG) ? y[4] : y[0];
        if (has(&s, SYN_OUT_OFFSET) && time >= p->event_t)
            Tm += s.prm[SYN_OUT_OFFSET][0];
        /* AR(1) noise of sd noise_T */
        double e = gsl_ran_gaussian(rng, b->noise_T * sqrt(1 - p->phi * p->phi));
        noise = i ? p->phi * noise + e : gsl_ran_gaussian(rng, b->noise_T);
        double R = s.R25 + s.dRdT * (y[0] - 25);
        double V = I * R * (1 + gsl_ran_gaussian(rng, b->noise_V));
        fprintf(fp, "%.3f,%.6g,%.6g,%.4f\n", time, I, V, Tm + noise);
        int sub = 40;
        double h = b->dt / sub;
        for (int j = 0; j < sub; j++) {
            double t = time + j * h, k1[5], k2[5], k3[5], k4[5], yt[5];
            c_rhs(&s, t, y, I, k1);
            for (int q = 0; q < 5; q++)
                yt[q] = y[q] + 0.5 * h * k1[q];
            c_rhs(&s, t + h / 2, yt, I, k2);
            for (int q = 0; q < 5; q++)
                yt[q] = y[q] + 0.5 * h * k2[q];
            c_rhs(&s, t + h / 2, yt, I, k3);
            for (int q = 0; q < 5; q++)
                yt[q] = y[q] + h * k3[q];
            c_rhs(&s, t + h, yt, I, k4);
            for (int q = 0; q < 5; q++)
                y[q] += h / 6 * (k1[q] + 2 * k2[q] + 2 * k3[q] + k4[q]);
        }
    }
    return 0;
}

/* R of the neck at T (linear resistivity). */
static double neck_R(const mf_materials *m, double geo, double T)
{
    return (m->rho.fn.value[0] + m->rho.fn.value[1] * (T - m->rho.fn.value[2])) * geo;
}

int synth_actuator_heating(FILE *fp, const mf_actuator *a, const mf_materials *m, double V,
                           int sheet, double face_fraction, double sd_T, double sd_I,
                           gsl_rng *rng)
{
    /* the network's constants from the model's own geometry */
    mf_hinge_geom g;
    mf_hinge_of_actuator(a, &g);
    mf_heating_options ho = {MF_DRIVE_VOLTAGE, V, 1, 1, 1, 0};
    mf_heating_result *hr = NULL;
    if (mf_heating_run(m, a, &g, &ho, &hr, NULL) != MF_OK)
        return -1;
    double C1 = hr->C1, C2 = hr->C2, G12 = hr->G12, H2 = hr->H2, G13 = hr->H1;
    mf_heating_result_free(hr);
    /* the sheet beside the neck: 15 mm each side, losing through the
     * silicone to the air */
    double Ls = 15e-3, ts = a->sheet_thickness_mm * 1e-3, Ws = a->sheet_width_mm * 1e-3;
    double C3 = m->density * m->c_cpla * 2 * Ls * Ws * ts, H3 = 0.3 * m->h * 2 * Ls * Ws;
    double geo = g.L_mm / (g.W_mm * g.t_mm) * 1e3, Ta = a->ambient_C;
    fprintf(fp, "# test = actuator_heating\n# actuator = the paper's SPA\n"
                "# hinge = 1\n# ambient_C = %.2f\n# drive = voltage\n"
                "time_s,voltage_V,current_A,temperature_C\n", Ta);
    double y[3] = {Ta, Ta, Ta}, dt = 0.5;
    for (int k = 0; k <= 800; k++) {
        double time = k * dt, v = time >= 10 && time < 250 ? V : 0.0;
        double I = v / neck_R(m, geo, y[0]);
        double face = Ta + face_fraction * (y[1] - Ta);
        fprintf(fp, "%.1f,%.3f,%.6f,%.3f\n", time, v, I + gsl_ran_gaussian(rng, sd_I),
                face + gsl_ran_gaussian(rng, sd_T));
        const int sub = 50;
        double h = dt / sub;
        for (int s = 0; s < sub; s++) {
            double kk[4][3], yt[3] = {y[0], y[1], y[2]};
            for (int st = 0; st < 4; st++) {
                double P = v * v / neck_R(m, geo, yt[0]);
                /* the neck's conduction into the sheet node, or (the
                 * model's own) into a sink at ambient */
                double sink = sheet ? yt[2] : Ta;
                kk[st][0] = (P - G12 * (yt[0] - yt[1]) - G13 * (yt[0] - sink)) / C1;
                kk[st][1] = (G12 * (yt[0] - yt[1]) - H2 * (yt[1] - Ta)) / C2;
                kk[st][2] = sheet ? (G13 * (yt[0] - yt[2]) - H3 * (yt[2] - Ta)) / C3 : 0;
                double f = st < 2 ? 0.5 : 1.0;
                for (int q = 0; q < 3; q++)
                    yt[q] = y[q] + f * h * kk[st][q];
            }
            for (int q = 0; q < 3; q++)
                y[q] += h / 6 * (kk[0][q] + 2 * kk[1][q] + 2 * kk[2][q] + kk[3][q]);
        }
    }
    return 0;
}
