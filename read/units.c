/* Units as exports write them, and their conversion to the units the
 * contract's names carry (FORMATS.md: °C, s, mW, µm, N, MPa, mm, ...). */
#define _GNU_SOURCE
#include "internal.h"

#include <string.h>
#include <strings.h>

struct unit {
    const char *spell; /* as written, matched case-sensitively ("mW" ≠ "MW") */
    const char *dim;
    double scale, offset; /* to the dimension's base: °C, s, mW, mW/mg, mm,
                           * 1 (relative), N, MPa, ohm, A, V, mg, K/min,
                           * kPa, degree */
};

static const struct unit units[] = {
    {"°C", "temperature", 1, 0},      {"ºC", "temperature", 1, 0},
    {"\xEF\xBF\xBD" "C", "temperature", 1, 0}, /* '°' mangled to U+FFFD */
    {"C", "temperature", 1, 0},       {"degC", "temperature", 1, 0},
    {"deg C", "temperature", 1, 0},   {"Celsius", "temperature", 1, 0},
    {"K", "temperature", 1, -273.15},
    {"s", "time", 1, 0},              {"sec", "time", 1, 0},
    {"seconds", "time", 1, 0},        {"ms", "time", 1e-3, 0},
    {"min", "time", 60, 0},           {"h", "time", 3600, 0},
    {"d", "time", 86400, 0},
    {"mW", "power", 1, 0},            {"W", "power", 1e3, 0},
    {"µW", "power", 1e-3, 0},         {"uW", "power", 1e-3, 0},
    {"μW", "power", 1e-3, 0},
    {"W/g", "specific power", 1, 0},  {"mW/mg", "specific power", 1, 0},
    {"mW/g", "specific power", 1e-3, 0}, {"W/kg", "specific power", 1e-3, 0},
    {"mm", "length", 1, 0},           {"µm", "length", 1e-3, 0},
    {"um", "length", 1e-3, 0},        {"μm", "length", 1e-3, 0},
    {"\xEF\xBF\xBD" "m", "length", 1e-3, 0},
    {"nm", "length", 1e-6, 0},        {"m", "length", 1e3, 0},
    {"cm", "length", 10, 0},          {"in", "length", 25.4, 0},
    {"%", "relative", 0.01, 0},       {"mm/mm", "relative", 1, 0},
    {"1", "relative", 1, 0},          {"-", "relative", 1, 0},
    {"ppm", "relative", 1e-6, 0},
    {"N", "force", 1, 0},             {"kN", "force", 1e3, 0},
    {"mN", "force", 1e-3, 0},         {"lbf", "force", 4.4482216152605, 0},
    {"MPa", "stress", 1, 0},          {"N/mm²", "stress", 1, 0},
    {"N/mm2", "stress", 1, 0},        {"N/mm^2", "stress", 1, 0},
    {"kPa", "stress", 1e-3, 0},       {"Pa", "stress", 1e-6, 0},
    {"GPa", "stress", 1e3, 0},        {"psi", "stress", 6.894757293168361e-3, 0},
    {"ohm", "resistance", 1, 0},      {"Ohm", "resistance", 1, 0},
    {"Ω", "resistance", 1, 0},        {"kOhm", "resistance", 1e3, 0},
    {"kΩ", "resistance", 1e3, 0},     {"mOhm", "resistance", 1e-3, 0},
    {"mΩ", "resistance", 1e-3, 0},
    {"A", "current", 1, 0},           {"mA", "current", 1e-3, 0},
    {"V", "voltage", 1, 0},           {"mV", "voltage", 1e-3, 0},
    {"mg", "mass", 1, 0},             {"g", "mass", 1e3, 0},
    {"µg", "mass", 1e-3, 0},          {"kg", "mass", 1e6, 0},
    {"K/min", "rate", 1, 0},          {"°C/min", "rate", 1, 0},
    {"C/min", "rate", 1, 0},          {"K/s", "rate", 60, 0},
    {"°C/s", "rate", 60, 0},          {"mm/min", "speed", 1, 0},
    {"mm/s", "speed", 60, 0},
    {"deg", "angle", 1, 0},           {"°", "angle", 1, 0},
    {"g/cm³", "density", 1e3, 0},     {"g/cm3", "density", 1e3, 0},
    {"kg/m³", "density", 1, 0},       {"kg/m3", "density", 1, 0},
};
#define NUNITS (sizeof units / sizeof units[0])

static const struct unit *find(const char *u)
{
    while (*u == ' ')
        u++;
    for (size_t i = 0; i < NUNITS; i++)
        if (strcmp(units[i].spell, u) == 0)
            return &units[i];
    for (size_t i = 0; i < NUNITS; i++)
        if (strcasecmp(units[i].spell, u) == 0 && strlen(u) > 2)
            return &units[i];
    return NULL;
}

const char *mf_unit_dimension(const char *unit)
{
    const struct unit *u = unit ? find(unit) : NULL;
    return u ? u->dim : NULL;
}

/* The unit a contract name carries, from its suffix. */
static const struct unit *canon_unit(const char *canon, const char **dim)
{
    static const struct {
        const char *suffix, *dim;
        double scale, offset;
    } suf[] = {
        {"_C", "temperature", 1, 0},     {"_s", "time", 1, 0},
        {"_mW", "power", 1, 0},          {"_W", "power", 1e3, 0},
        {"_um", "length", 1e-3, 0},
        {"_mm", "length", 1, 0},         {"_N", "force", 1, 0},
        {"_MPa", "stress", 1, 0},        {"_ohm", "resistance", 1, 0},
        {"_A", "current", 1, 0},         {"_V", "voltage", 1, 0},
        {"_mg", "mass", 1, 0},           {"_g", "mass", 1e3, 0},
        {"_C_per_min", "rate", 1, 0},    {"_mm_per_min", "speed", 1, 0},
        {"_kg_m3", "density", 1, 0},     {"_deg", "angle", 1, 0},
        {"_psi", "stress", 6.894757293168361e-3, 0},
        {"_kPa", "stress", 1e-3, 0},
    };
    static struct unit out;
    size_t cl = strlen(canon);
    const struct unit *best = NULL;
    size_t bestl = 0;
    for (size_t i = 0; i < sizeof suf / sizeof suf[0]; i++) {
        size_t sl = strlen(suf[i].suffix);
        if (cl > sl && strcmp(canon + cl - sl, suf[i].suffix) == 0 && sl > bestl) {
            out = (struct unit){suf[i].suffix, suf[i].dim, suf[i].scale, suf[i].offset};
            best = &out;
            bestl = sl;
        }
    }
    if (!best && (strcmp(canon, "strain") == 0 || strcmp(canon, "stretch") == 0)) {
        out = (struct unit){"1", "relative", 1, 0};
        best = &out;
    }
    *dim = best ? best->dim : NULL;
    return best;
}

int mf_unit_factor(const char *unit, const char *canon, double *scale,
                   double *offset)
{
    const char *cdim;
    const struct unit *c = canon_unit(canon, &cdim);
    const struct unit *u = find(unit);
    if (!c || !u)
        return -1;
    if (strcmp(u->dim, cdim) != 0) {
        /* per mass for a power, relative for a length: the caller scales */
        if ((strcmp(cdim, "power") == 0 && strcmp(u->dim, "specific power") == 0) ||
            (strcmp(cdim, "length") == 0 && strcmp(u->dim, "relative") == 0)) {
            *scale = u->scale;
            *offset = 0;
            return 1;
        }
        return -1;
    }
    /* value_base = u.scale·x + u.offset; canon = (base − c.offset)/c.scale */
    *scale = u->scale / c->scale;
    *offset = (u->offset - c->offset) / c->scale;
    return 0;
}
