/* The units a measured quantity may be given in, converted to the unit the
 * parameter file keeps it in (include/matfit/params.h,
 * mf_params_set_measured; docs/PARAMS.md).  Each unit is a factor and an
 * offset to its dimension's SI unit, so any two of one dimension convert
 * and two of different dimensions are refused by name. */
#include "matfit/params.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static const struct {
    const char *unit, *dim;
    double factor, offset; /* SI = factor * value + offset */
} units[] = {
    {"Pa", "stress", 1, 0},          {"kPa", "stress", 1e3, 0},
    {"MPa", "stress", 1e6, 0},       {"GPa", "stress", 1e9, 0},
    {"N/mm^2", "stress", 1e6, 0},    {"psi", "stress", 6894.757293168361, 0},
    {"m", "length", 1, 0},           {"mm", "length", 1e-3, 0},
    {"cm", "length", 1e-2, 0},       {"um", "length", 1e-6, 0},
    {"in", "length", 0.0254, 0},
    {"K", "temperature", 1, 0},      {"degC", "temperature", 1, 273.15},
    {"1/K", "per kelvin", 1, 0},     {"ppm/K", "per kelvin", 1e-6, 0},
    {"s", "time", 1, 0},             {"ms", "time", 1e-3, 0},
    {"min", "time", 60, 0},          {"h", "time", 3600, 0},
    {"kg", "mass", 1, 0},            {"g", "mass", 1e-3, 0},
    {"mg", "mass", 1e-6, 0},
    {"kg/m^3", "density", 1, 0},     {"g/cm^3", "density", 1e3, 0},
    {"J/K", "heat capacity", 1, 0},  {"mJ/K", "heat capacity", 1e-3, 0},
    {"W/K", "thermal conductance", 1, 0}, {"mW/K", "thermal conductance", 1e-3, 0},
    {"J/(kg*K)", "specific heat", 1, 0}, {"J/(g*K)", "specific heat", 1e3, 0},
    {"J/g", "specific enthalpy", 1, 0},  {"J/kg", "specific enthalpy", 1e-3, 0},
    {"W/(m^2*K)", "heat transfer coefficient", 1, 0},
    {"W/(m*K)", "thermal conductivity", 1, 0},
    {"mW/(m*K)", "thermal conductivity", 1e-3, 0},
    {"ohm", "resistance", 1, 0},     {"kohm", "resistance", 1e3, 0},
    {"mohm", "resistance", 1e-3, 0},
    {"ohm*m", "resistivity", 1, 0},  {"ohm*cm", "resistivity", 1e-2, 0},
    {"ohm*mm", "resistivity", 1e-3, 0},
    {"ohm*m/K", "resistivity per kelvin", 1, 0},
    {"A", "current", 1, 0},          {"mA", "current", 1e-3, 0},
    {"V", "voltage", 1, 0},          {"mV", "voltage", 1e-3, 0},
    {"W", "power", 1, 0},            {"mW", "power", 1e-3, 0},
    {"deg", "angle", 1, 0},          {"rad", "angle", 57.29577951308232, 0},
    {"m^2/s", "diffusivity", 1, 0},  {"mm^2/s", "diffusivity", 1e-6, 0},
    {"Pa*s", "viscosity", 1, 0},
    {"1", "dimensionless", 1, 0},    {"%", "dimensionless", 1e-2, 0},
};
#define NUNITS (sizeof units / sizeof units[0])

static int find(const char *u)
{
    for (size_t i = 0; u && i < NUNITS; i++)
        if (strcmp(units[i].unit, u) == 0)
            return (int)i;
    return -1;
}

const char *mf_params_unit_dimension(const char *unit)
{
    int i = find(unit);
    return i < 0 ? NULL : units[i].dim;
}

int mf_params_unit_convert(const char *from, const char *to, double *v, double *se,
                           mf_error *err)
{
    int a = find(from), b = find(to);
    if (a < 0 || b < 0)
        return mf_fail(err, MF_EINVAL, "unit '%s' is not one of the units of docs/PARAMS.md",
                       a < 0 ? from : to);
    if (strcmp(units[a].dim, units[b].dim) != 0) {
        char alts[256] = "";
        size_t o = 0;
        for (size_t i = 0; i < NUNITS && o + 16 < sizeof alts; i++)
            if (strcmp(units[i].dim, units[b].dim) == 0)
                o += (size_t)snprintf(alts + o, sizeof alts - o, "%s%s", o ? ", " : "",
                                      units[i].unit);
        return mf_fail(err, MF_EINVAL, "'%s' is a unit of %s, not of %s: expected %s",
                       from, units[a].dim, units[b].dim, alts);
    }
    double si = units[a].factor * *v + units[a].offset;
    *v = (si - units[b].offset) / units[b].factor;
    if (se)
        *se *= units[a].factor / units[b].factor; /* an offset does not scale an error */
    return MF_OK;
}
