/* The functional forms of the parameter file (include/matfit/forms.h).
 * E(T) forms: the four-parameter log-logistic (dose-response) curve in
 * absolute temperature, Mahieux–Reifsnider's Weibull form (Compos. A 2001)
 * and Gibson's tanh form (Gibson et al., J. Compos. Mater. 2006). */
#include "matfit/forms.h"
#include "matfit/ogden.h"

#include <math.h>
#include <string.h>

#define KELVIN 273.15

static double f_constant(const double *p, double x)
{
    (void)x;
    return p[0];
}
static void g_constant(const double *p, double x, double *g)
{
    (void)p;
    (void)x;
    g[0] = 1;
}

/* y = value + slope·(x − ref): the paper's linear resistivity. */
static double f_linear(const double *p, double x)
{
    return p[0] + p[1] * (x - p[2]);
}
static void g_linear(const double *p, double x, double *g)
{
    g[0] = 1;
    g[1] = x - p[2];
    g[2] = -p[1];
}

/* E = E_r + (E_g − E_r) / (1 + (T/T_m)^s), T in kelvin. */
static double f_log_logistic(const double *p, double x)
{
    double t = (x + KELVIN) / (p[2] + KELVIN);
    if (t <= 0)
        return p[0];
    return p[1] + (p[0] - p[1]) / (1.0 + pow(t, p[3]));
}
/* u = t^s, D = 1 + u: ∂/∂T_m = (E_g − E_r)·s·u/((T_m + K)·D²),
 * ∂/∂s = −(E_g − E_r)·u·ln t/D² */
static void g_log_logistic(const double *p, double x, double *g)
{
    double t = (x + KELVIN) / (p[2] + KELVIN);
    if (t <= 0) {
        g[0] = 1;
        g[1] = g[2] = g[3] = 0;
        return;
    }
    double u = pow(t, p[3]), D = 1 + u, dE = p[0] - p[1];
    g[0] = 1 / D;
    g[1] = 1 - 1 / D;
    g[2] = dE * p[3] * u / ((p[2] + KELVIN) * D * D);
    g[3] = -dE * u * log(t) / (D * D);
}

/* E = E_r + (E_g − E_r)·exp(−(T/T_β)^m), T in kelvin. */
static double f_weibull(const double *p, double x)
{
    double t = (x + KELVIN) / (p[2] + KELVIN);
    if (t <= 0)
        return p[0];
    return p[1] + (p[0] - p[1]) * exp(-pow(t, p[3]));
}
/* v = t^m, e = exp(−v): ∂/∂T_β = (E_g − E_r)·e·m·v/(T_β + K),
 * ∂/∂m = −(E_g − E_r)·e·v·ln t */
static void g_weibull(const double *p, double x, double *g)
{
    double t = (x + KELVIN) / (p[2] + KELVIN);
    if (t <= 0) {
        g[0] = 1;
        g[1] = g[2] = g[3] = 0;
        return;
    }
    double v = pow(t, p[3]), e = exp(-v), dE = p[0] - p[1];
    g[0] = e;
    g[1] = 1 - e;
    g[2] = dE * e * p[3] * v / (p[2] + KELVIN);
    g[3] = -dE * e * v * log(t);
}

/* E = (E_g + E_r)/2 − (E_g − E_r)/2 · tanh(k·(T − T_k)). */
static double f_tanh(const double *p, double x)
{
    return 0.5 * (p[0] + p[1]) - 0.5 * (p[0] - p[1]) * tanh(p[3] * (x - p[2]));
}
static void g_tanh(const double *p, double x, double *g)
{
    double th = tanh(p[3] * (x - p[2])), sech2 = 1 - th * th, h = 0.5 * (p[0] - p[1]);
    g[0] = 0.5 * (1 - th);
    g[1] = 0.5 * (1 + th);
    g[2] = h * p[3] * sech2;
    g[3] = -h * (x - p[2]) * sech2;
}

/* Sigmoidal step between two straight lines (cp through Tg):
 * y = (a + b·(x−x0))·(1−σ) + (a + Δ + b2·(x−x0))·σ, σ = 1/(1+exp(−(x−x0)/w)). */
static double f_step(const double *p, double x)
{
    double z = (x - p[3]) / p[4];
    double s = 1.0 / (1.0 + exp(-z));
    return (p[0] + p[1] * (x - p[3])) * (1 - s) +
           (p[0] + p[2] + p[5] * (x - p[3])) * s;
}
/* with the lines y₁, y₂: ∂σ/∂x0 = −σ(1−σ)/w, ∂σ/∂w = −σ(1−σ)(x−x0)/w² */
static void g_step(const double *p, double x, double *g)
{
    double d = x - p[3], z = d / p[4];
    double s = 1.0 / (1.0 + exp(-z)), ds = s * (1 - s);
    double jump = (p[0] + p[2] + p[5] * d) - (p[0] + p[1] * d);
    g[0] = 1;
    g[1] = d * (1 - s);
    g[2] = s;
    g[3] = -p[1] * (1 - s) - p[5] * s - jump * ds / p[4];
    g[4] = -jump * ds * d / (p[4] * p[4]);
    g[5] = d * s;
}

/* Ogden, uniaxial nominal stress at stretch x (Ogden's convention; the
 * parameters interleaved μ₁, α₁, μ₂, α₂, ...): the physics of ogden.c. */
static double ogden_uni(const double *p, int N, double x)
{
    double s = 0, lx = log(x);
    for (int i = 0; i < N; i++)
        s += p[2 * i] * mf_ogden_basis(MF_UNIAXIAL, p[2 * i + 1], x, lx);
    return s;
}
/* ∂/∂μᵢ = x^(αᵢ−1) − x^(−αᵢ/2−1), ∂/∂αᵢ = μᵢ·ln x·(x^(αᵢ−1) + x^(−αᵢ/2−1)/2) */
static void ogden_grad(const double *p, int N, double x, double *g)
{
    double lx = log(x);
    for (int i = 0; i < N; i++) {
        double a = pow(x, p[2 * i + 1] - 1), b = pow(x, -p[2 * i + 1] / 2 - 1);
        g[2 * i] = a - b;
        g[2 * i + 1] = p[2 * i] * lx * (a + 0.5 * b);
    }
}
static void g_ogden1(const double *p, double x, double *g) { ogden_grad(p, 1, x, g); }
static void g_ogden2(const double *p, double x, double *g) { ogden_grad(p, 2, x, g); }
static void g_ogden3(const double *p, double x, double *g) { ogden_grad(p, 3, x, g); }
static double f_ogden1(const double *p, double x) { return ogden_uni(p, 1, x); }
static double f_ogden2(const double *p, double x) { return ogden_uni(p, 2, x); }
static double f_ogden3(const double *p, double x) { return ogden_uni(p, 3, x); }

static const mf_form forms[] = {
    {"constant", 1, {"value"}, "y = value", f_constant, g_constant},
    {"linear", 3, {"value", "slope", "ref"}, "y = value + slope*(x - ref)",
     f_linear, g_linear},
    {"log_logistic", 4, {"E_glassy", "E_rubbery", "T_m", "s"},
     "E = E_rubbery + (E_glassy - E_rubbery)/(1 + ((T+273.15)/(T_m+273.15))^s)",
     f_log_logistic, g_log_logistic},
    {"weibull", 4, {"E_glassy", "E_rubbery", "T_beta", "m"},
     "E = E_rubbery + (E_glassy - E_rubbery)*exp(-((T+273.15)/(T_beta+273.15))^m)",
     f_weibull, g_weibull},
    {"tanh", 4, {"E_glassy", "E_rubbery", "T_k", "k"},
     "E = (E_glassy+E_rubbery)/2 - (E_glassy-E_rubbery)/2*tanh(k*(T - T_k))",
     f_tanh, g_tanh},
    {"step", 6, {"value", "slope", "delta", "x0", "width", "slope2"},
     "y = (value + slope*(x-x0))*(1-s) + (value + delta + slope2*(x-x0))*s, "
     "s = 1/(1+exp(-(x-x0)/width))",
     f_step, g_step},
    {"ogden1", 2, {"mu1", "alpha1"},
     "P = sum mu_i*(x^(alpha_i-1) - x^(-alpha_i/2-1)), W = sum mu_i/alpha_i*"
     "(l1^alpha_i + l2^alpha_i + l3^alpha_i - 3)",
     f_ogden1, g_ogden1},
    {"ogden2", 4, {"mu1", "alpha1", "mu2", "alpha2"},
     "P = sum mu_i*(x^(alpha_i-1) - x^(-alpha_i/2-1)), W = sum mu_i/alpha_i*"
     "(l1^alpha_i + l2^alpha_i + l3^alpha_i - 3)",
     f_ogden2, g_ogden2},
    {"ogden3", 6, {"mu1", "alpha1", "mu2", "alpha2", "mu3", "alpha3"},
     "P = sum mu_i*(x^(alpha_i-1) - x^(-alpha_i/2-1)), W = sum mu_i/alpha_i*"
     "(l1^alpha_i + l2^alpha_i + l3^alpha_i - 3)",
     f_ogden3, g_ogden3},
};
#define NFORMS (sizeof forms / sizeof forms[0])

const mf_form *mf_form_find(const char *name)
{
    for (size_t i = 0; name && i < NFORMS; i++)
        if (strcmp(forms[i].name, name) == 0)
            return &forms[i];
    return NULL;
}

size_t mf_form_count(void) { return NFORMS; }
const mf_form *mf_form_at(size_t i) { return i < NFORMS ? &forms[i] : NULL; }
