/* Material cards for CalculiX, Abaqus and ANSYS (include/matfit/export.h). */
#include "matfit/export.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>

#include "matfit/plausible.h"
#include <string.h>

void mf_export_options_default(mf_export_options *o)
{
    o->format = MF_FE_CALCULIX;
    o->poisson = 0.35;
    o->bulk_factor = 1000;
    o->zero_C = NAN;
    o->points = 12;
}

mf_export_options *mf_export_options_alloc(void)
{
    mf_export_options *o = malloc(sizeof *o);
    if (o)
        mf_export_options_default(o);
    return o;
}

void mf_export_options_free(mf_export_options *o) { free(o); }

/* A whole number-like text as a finite double, or 0. */
static int number(const char *s, double *v)
{
    char *end;
    errno = 0;
    *v = s ? strtod(s, &end) : NAN;
    return s && end != s && !*end && errno != ERANGE && isfinite(*v);
}

int mf_export_options_set(mf_export_options *o, const char *name, const char *value,
                          mf_error *err)
{
    double v;
    if (strcmp(name, "format") == 0) {
        static const char *const fmt[] = {"calculix", "abaqus", "ansys"};
        for (int i = 0; i < 3; i++)
            if (value && strcmp(value, fmt[i]) == 0) {
                o->format = i; /* enum mf_fe_format's order */
                return MF_OK;
            }
        return mf_fail(err, MF_EINVAL, "--format takes calculix, abaqus or ansys");
    }
    if (strcmp(name, "poisson") == 0) {
        if (!number(value, &v) || !(v > -1 && v < 0.5))
            return mf_fail(err, MF_EINVAL, "--poisson takes a value in (-1, 0.5)");
        o->poisson = v;
    } else if (strcmp(name, "bulk-factor") == 0) {
        if (!number(value, &v) || !(v > 0))
            return mf_fail(err, MF_EINVAL, "--bulk-factor takes a positive number");
        o->bulk_factor = v;
    } else if (strcmp(name, "zero") == 0) {
        if (!number(value, &v) || !(v >= -273.15 && v <= 1e4))
            return mf_fail(err, MF_EINVAL, "--zero takes a temperature from -273.15 to 1e4 degC");
        o->zero_C = v;
    } else if (strcmp(name, "points") == 0) {
        if (!number(value, &v) || v < 2 || v > 1000 || v != floor(v))
            return mf_fail(err, MF_EINVAL, "--points takes a whole number from 2 to 1000");
        o->points = (int)v;
    } else {
        return mf_fail(err, MF_EINVAL, "export: no option '%s' (format, poisson, "
                       "bulk-factor, zero, points)", name);
    }
    return MF_OK;
}

static int get(const mf_params *P, const char *name, mf_quantity *q)
{
    return mf_params_get(P, name, q, NULL) == MF_OK;
}

/* The two tangent CTEs meeting at tg_tma: ε(T) − ε(T0) integrated. */
double mf_export_thermal_strain(const mf_params *P, double T0, double T)
{
    mf_quantity a, b, g;
    if (!get(P, "cte_below", &a) || !get(P, "cte_above", &b) || !get(P, "tg_tma", &g))
        return NAN;
    double Tb = g.value;
    double e = 0, lo = T0 < T ? T0 : T, hi = T0 < T ? T : T0;
    double below = fmin(hi, Tb) - lo, above = hi - fmax(lo, Tb);
    e = (below > 0 ? a.value * below : 0) + (above > 0 ? b.value * above : 0);
    return T >= T0 ? e : -e;
}

/* The expansion reference: given, else 25 °C (the TMA runs start at room
 * temperature; strains are measured from there). */
static double zero_of(const mf_export_options *o)
{
    return isfinite(o->zero_C) ? o->zero_C : 25.0;
}

int mf_export_cards(FILE *out, const mf_params *P, const mf_export_options *o,
                    mf_error *err)
{
    mf_quantity E, rho, d, k, c, cp, ogden, tg;
    if (!get(P, "E", &E))
        return mf_fail(err, MF_EINPUT, "the parameter file has no 'E' (matfit modulus)");
    /* every value a card will hold, checked before a line is written: a
     * modulus, density, resistivity or specific heat that cannot be
     * evaluated, or is not positive, is no material card */
    {
        double lo0 = E.fn.range[0], hi0 = E.fn.range[1];
        int np0 = o->points > 1 ? o->points : 2;
        const char *names[] = {"E", "resistivity", "cp"};
        for (int q = 0; q < 3; q++) {
            mf_quantity Q;
            if (q == 0)
                Q = E;
            else if (!get(P, names[q], &Q) || !Q.is_function)
                continue;
            for (int i = 0; i < np0; i++) {
                double T = lo0 + (hi0 - lo0) * i / (np0 - 1), v = NAN;
                if (mf_quantity_eval(&Q, T, &v, NULL) != MF_OK || !isfinite(v) || !(v > 0) ||
                    mf_plausible_check(names[q], MF_CLASS_UNKNOWN, v, NULL, NULL, NULL,
                                       NULL) == MF_IMPOSSIBLE)
                    return mf_fail(err, MF_EINPUT,
                                   "'%s' at %.4g degC is %g: not a value for a material "
                                   "card (expected a finite, positive %s any material can "
                                   "have, docs/PLAUSIBILITY.md)",
                                   names[q], T, v, names[q]);
            }
        }
        static const char *const scalars[] = {"density", "conductivity", "specific_heat"};
        for (int q = 0; q < 3; q++) {
            mf_quantity Q;
            if (get(P, scalars[q], &Q) &&
                (!(isfinite(Q.value) && Q.value > 0) ||
                 mf_plausible_check(scalars[q], MF_CLASS_UNKNOWN, Q.value, NULL, NULL, NULL,
                                    NULL) == MF_IMPOSSIBLE))
                return mf_fail(err, MF_EINPUT,
                               "'%s' = %g: not a value for a material card (expected a "
                               "finite, positive value any material can have, "
                               "docs/PLAUSIBILITY.md)",
                               scalars[q], Q.value);
        }
    }
    int ans = o->format == MF_FE_ANSYS;
    const char *cm = ans ? "!" : "**";
    const char *fmt = o->format == MF_FE_ABAQUS ? "Abaqus" : ans ? "ANSYS" : "CalculiX";
    fprintf(out, "%s matfit material cards (%s), from the parameter file of '%s', "
                 "batch '%s'\n%s SI units: Pa, kg/m^3, W/(m*K), J/(kg*K), ohm*m; "
                 "temperatures in degC\n",
            cm, fmt, mf_params_material(P), mf_params_batch(P), cm);
    double lo = E.fn.range[0], hi = E.fn.range[1];
    int npt = o->points > 1 ? o->points : 2;
    double T0 = zero_of(o);
    int have_cte = get(P, "cte_below", &tg) && get(P, "tg_tma", &tg);
    if (ans) {
        fprintf(out, "MPTEMP\nMPTEMP,1");
        for (int i = 0; i < npt; i++)
            fprintf(out, "%s%.6g", i % 6 == 5 ? "\nMPTEMP,,": ",", lo + (hi - lo) * i / (npt - 1));
        fprintf(out, "\n! E(T): %s\n", E.fn.form);
        for (int i = 0; i < npt; i++) {
            double T = lo + (hi - lo) * i / (npt - 1), v;
            mf_quantity_eval(&E, T, &v, NULL);
            fprintf(out, "MPDATA,EX,1,%d,%.8g\n", i + 1, v);
        }
        fprintf(out, "MP,PRXY,1,%g\n", o->poisson);
        if (have_cte) {
            fprintf(out, "! ALPX: secant coefficient about REFT = %g degC\nMP,REFT,1,%g\n", T0, T0);
            for (int i = 0; i < npt; i++) {
                double T = lo + (hi - lo) * i / (npt - 1);
                double a = fabs(T - T0) > 1e-9 ? mf_export_thermal_strain(P, T0, T) / (T - T0)
                                               : mf_export_thermal_strain(P, T0, T0 + 1e-3) / 1e-3;
                fprintf(out, "MPDATA,ALPX,1,%d,%.8g\n", i + 1, a);
            }
        }
        if (get(P, "density", &d))
            fprintf(out, "MP,DENS,1,%.8g\n", d.value);
        if (get(P, "conductivity", &k))
            fprintf(out, "MP,KXX,1,%.8g\n", k.value);
        if (get(P, "specific_heat", &c))
            fprintf(out, "MP,C,1,%.8g\n", c.value);
        if (get(P, "resistivity", &rho))
            for (int i = 0; i < npt; i++) {
                double T = lo + (hi - lo) * i / (npt - 1), v;
                mf_quantity_eval(&rho, T, &v, NULL);
                fprintf(out, "MPDATA,RSVX,1,%d,%.8g\n", i + 1, v);
            }
    } else {
        fprintf(out, "*MATERIAL, NAME=CPLA\n");
        if (get(P, "density", &d))
            fprintf(out, "*DENSITY\n%.8g\n", d.value);
        fprintf(out, "** E(T) from the %s fit, Poisson's ratio %g (assumed)\n*ELASTIC\n",
                E.fn.form, o->poisson);
        for (int i = 0; i < npt; i++) {
            double T = lo + (hi - lo) * i / (npt - 1), v;
            mf_quantity_eval(&E, T, &v, NULL);
            fprintf(out, "%.8g, %g, %.6g\n", v, o->poisson, T);
        }
        if (have_cte) {
            fprintf(out, "** secant expansion coefficient about ZERO = %g degC (from the "
                         "TMA's tangent coefficients below and above tg_tma)\n"
                         "*EXPANSION, ZERO=%g\n", T0, T0);
            for (int i = 0; i < npt; i++) {
                double T = lo + (hi - lo) * i / (npt - 1);
                double a = fabs(T - T0) > 1e-9 ? mf_export_thermal_strain(P, T0, T) / (T - T0)
                                               : mf_export_thermal_strain(P, T0, T0 + 1e-3) / 1e-3;
                fprintf(out, "%.8g, %.6g\n", a, T);
            }
        }
        if (get(P, "conductivity", &k))
            fprintf(out, "*CONDUCTIVITY\n%.8g\n", k.value);
        if (get(P, "cp", &cp) && cp.is_function) {
            fprintf(out, "*SPECIFIC HEAT\n");
            for (int i = 0; i < npt; i++) {
                double T = lo + (hi - lo) * i / (npt - 1), v;
                mf_quantity_eval(&cp, T, &v, NULL);
                fprintf(out, "%.8g, %.6g\n", v, T);
            }
        } else if (get(P, "specific_heat", &c))
            fprintf(out, "*SPECIFIC HEAT\n%.8g\n", c.value);
        if (get(P, "resistivity", &rho)) {
            /* CalculiX reads *ELECTRICAL CONDUCTIVITY as part of an
             * electromagnetic analysis and then fails a plain static or
             * thermal step: written commented out, for a coupled run */
            int ccx = o->format == MF_FE_CALCULIX;
            const char *pre = ccx ? "** " : "";
            fprintf(out, "** electrical conductivity = 1/resistivity%s\n%s*ELECTRICAL "
                         "CONDUCTIVITY\n",
                    ccx ? " (uncomment for an electromagnetic/Joule analysis: CalculiX "
                          "rejects it in other steps)" : "",
                    pre);
            for (int i = 0; i < npt; i++) {
                double T = lo + (hi - lo) * i / (npt - 1), v;
                mf_quantity_eval(&rho, T, &v, NULL);
                fprintf(out, "%s%.8g, %.6g\n", pre, 1 / v, T);
            }
        }
    }
    if (get(P, "silicone", &ogden) && strncmp(ogden.fn.form, "ogden", 5) == 0) {
        int N = (int)ogden.fn.npar / 2;
        double mu0 = 0;
        for (int i = 0; i < N; i++)
            mu0 += 0.5 * ogden.fn.value[2 * i] * ogden.fn.value[2 * i + 1];
        double K = o->bulk_factor * mu0, D1 = 2 / K;
        if (ans) {
            fprintf(out, "! silicone: Ogden N=%d in Ogden's own convention (ANSYS: "
                         "W = sum mu_i/alpha_i*(...)), d1 = 2/K, K = %g Pa (%g mu0, "
                         "stated)\nTB,HYPER,2,,%d,OGDEN\nTBDATA,1",
                    N, K, o->bulk_factor, N);
            for (int i = 0; i < N; i++)
                fprintf(out, ",%.10g,%.10g", ogden.fn.value[2 * i], ogden.fn.value[2 * i + 1]);
            fprintf(out, ",%.10g", D1);
            for (int i = 1; i < N; i++)
                fprintf(out, ",0");
            fputc('\n', out);
        } else {
            fprintf(out, "*MATERIAL, NAME=SILICONE\n** Ogden N=%d: %s writes W = sum "
                         "2*mu_i/alpha_i^2*(...), so mu_i here = alpha_i*mu_i/2 of "
                         "Ogden's convention (matfit's JSON);\n** D1 = 2/K with K = %g Pa "
                         "(%g x mu0 = %g Pa, stated): CalculiX would replace D1 = 0 by "
                         "K = 20 mu0\n*HYPERELASTIC, OGDEN, N=%d\n",
                    N, fmt, K, o->bulk_factor, mu0, N);
            double vals[9];
            int nv = 0;
            for (int i = 0; i < N; i++) {
                double mu = ogden.fn.value[2 * i], a = ogden.fn.value[2 * i + 1];
                vals[nv++] = a * mu / 2;
                vals[nv++] = a;
            }
            vals[nv++] = D1;
            for (int i = 1; i < N; i++)
                vals[nv++] = 0;
            for (int i = 0; i < nv; i++)
                fprintf(out, "%.10g%s", vals[i], i == nv - 1 ? "\n" : (i % 8 == 7 ? "\n" : ", "));
        }
    }
    return MF_OK;
}

int mf_export_cards_text(const mf_params *P, const mf_export_options *o, char **text,
                         mf_error *err)
{
    char *buf = NULL;
    size_t len = 0;
    *text = NULL;
    FILE *fp = open_memstream(&buf, &len);
    if (!fp)
        return mf_fail(err, MF_ENOMEM, "export: out of memory");
    int rc = mf_export_cards(fp, P, o, err);
    if (fclose(fp) != 0 && rc == MF_OK)
        rc = mf_fail(err, MF_ENOMEM, "export: out of memory");
    if (rc != MF_OK) {
        free(buf);
        return rc;
    }
    *text = buf;
    return MF_OK;
}
