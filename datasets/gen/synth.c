/* Synthetic recordings with known truth (datasets/gen/synth.h). */
#include "synth.h"

#include <gsl/gsl_randist.h>
#include <math.h>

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
        if (p->log_voltage) {
            double V = I * R * (1 + gsl_ran_gaussian(rng, p->noise_V));
            fprintf(fp, "%.3f,%.6g,%.6g,%.4f\n", time, I, V, Tm);
        } else {
            fprintf(fp, "%.3f,%.6g,%.4f\n", time, I, Tm);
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
