/* The physically possible and the plausible range of every quantity matfit
 * reads or writes, per material class (include/matfit/plausible.h;
 * docs/PLAUSIBILITY.md lists the same table).
 *
 * Why two ranges: a possible range is a law of nature (no enthalpy of
 * fusion exceeds boron's ~4.6 kJ/g, no solid's modulus diamond's 1.2 TPa),
 * so a value outside it is a misread input, never a material; a plausible
 * range is what specimens of a class measure, so a value outside it is
 * reported with a warning and left to the user.  The ranges are wide on
 * purpose: a warning that fires on real materials teaches users to ignore
 * it (the real exports of ../shared/real/ raise none). */
#include "matfit/plausible.h"
#include "matfit/import.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <strings.h>

#define U NAN /* unbounded */

/* Rows: quantity, unit, possible, plausible for {unknown (the union, filled
 * in by range_of), polymer, elastomer, metal, other}, the raw column it
 * scales with, the likeliest cause, the source. */
static const mf_plausible_range table[] = {
    {"tg_dsc", "degC", {-273.15, 1e4},
     {{0}, {-150, 500}, {-150, 60}, {-273.15, 1e4}, {-273.15, 1e4}},
     "", "the glass step taken from another event (a melting onset, an instrument's "
         "start-up transient), or the temperature column's unit",
     "polymers' Tg lie between silicone's -125 degC and polyimides' ~400 degC, below "
     "their decomposition (~500 degC) (Brandrup & Immergut, Polymer Handbook, 4th ed., "
     "VI/193)"},
    {"tg_tma", "degC", {-273.15, 1e4},
     {{0}, {-150, 500}, {-150, 60}, {-273.15, 1e4}, {-273.15, 1e4}},
     "", "the break taken from another event (seating, a shrinkage), or the temperature "
         "column's unit",
     "as tg_dsc (Polymer Handbook VI/193)"},
    {"delta_cp", "J/(g*K)", {0, 20},
     {{0}, {0.01, 1.0}, {0.01, 1.0}, {0.001, 1.0}, {0.001, 5}},
     "heat_flow_mW", "the heat flow's unit (uW taken as mW multiplies it by 1000) or the "
                     "sample mass",
     "Wunderlich's bead rule, ~11.3 J/(mol*K) per mobile unit: 0.1-0.6 J/(g*K) for "
     "amorphous polymers, less when filled or crystalline (Wunderlich, Thermal "
     "Analysis of Polymeric Materials, 2005, sec. 2.5); no cp exceeds hydrogen's "
     "14.3 J/(g*K)"},
    {"cp", "J/(kg*K)", {50, 2e4},
     {{0}, {700, 3500}, {900, 2500}, {100, 1000}, {100, 5000}},
     "heat_flow_mW", "the heat flow's unit or the sample mass",
     "Dulong-Petit's limit puts metals at 100-900 J/(kg*K) (lead 129, aluminium "
     "897); polymers 1000-2500 (PLA ~1800 at Tg, PE 2300); water 4186; no solid or "
     "liquid above hydrogen's 14300 (CRC Handbook, 97th ed., 4-127, 6-1)"},
    {"specific_heat", "J/(kg*K)", {50, 2e4},
     {{0}, {700, 3500}, {900, 2500}, {100, 1000}, {100, 5000}},
     "", "the heat capacity C against the sample's mass m (density x volume): C "
         "absorbs heat the sample does not hold (a fixture, the thermocouple) or misses "
         "it (a reading artefact), or the density or dimensions are wrong",
     "as cp: C / (m) must be a specific heat (CRC Handbook 4-127)"},
    {"enthalpy", "J/g", {0, 5000},
     {{0}, {0.01, 350}, {0.01, 350}, {0.01, 2000}, {0.01, 2000}},
     "heat_flow_mW", "the heat flow's unit (uW taken as mW multiplies it by 1000) or the "
                     "sample mass",
     "100 % crystalline polyethylene melts with 293 J/g, the largest of any polymer; "
     "water 334 J/g; boron's ~4.6 kJ/g is the largest heat of fusion per gram of any "
     "element (Wunderlich 2005 app.; CRC Handbook 6-146)"},
    {"crystallinity", "1", {0, 1},
     {{0}, {0, 1}, {0, 1}, {0, 1}, {0, 1}},
     "", "dH100 or the filler fraction does not describe the sample",
     "a mass fraction (ISO 11357-3)"},
    {"E", "Pa", {0, 1.2e12},
     {{0}, {1e5, 5e10}, {1e4, 1e8}, {1e10, 1.2e12}, {1e3, 1.2e12}},
     "stress_MPa", "the stress column's unit, the cross-section, or a strain from the "
                   "crosshead (machine compliance)",
     "polymers from ~1 MPa above Tg to ~40 GPa fibre-filled; elastomers 10 kPa to "
     "100 MPa; metals 10-410 GPa (lead 16, tungsten 411); nothing stiffer than "
     "diamond's 1.2 TPa (Ashby, Materials Selection in Mechanical Design, 4th ed., "
     "ch. 4)"},
    {"strength", "Pa", {0, 1e11},
     {{0}, {1e5, 4e9}, {1e4, 1e8}, {1e7, 6e9}, {1e3, 1e11}},
     "stress_MPa", "the stress column's unit or the cross-section",
     "Ashby ch. 4; no solid's ideal strength exceeds ~100 GPa"},
    {"shear_modulus", "Pa", {0, 5e11},
     {{0}, {3e4, 2e10}, {1e3, 1e8}, {4e9, 2.5e11}, {1e2, 5e11}},
     "stress_MPa", "the stress column's unit, or one point dominating the fit "
                   "(--weight), or loading and unloading fitted together (--segment)",
     "silicones' initial shear modulus 5 kPa (Ecoflex 00-10) to ~1 MPa (Sylgard "
     "184); Treloar's rubber 0.4 MPa (Treloar 1944; Ashby ch. 4)"},
    {"cte_below", "1/K", {-1e-3, 1e-2},
     {{0}, {5e-6, 1e-3}, {5e-5, 1e-3}, {1e-7, 5e-5}, {-2e-5, 1e-3}},
     "dimension_change_um", "the dimension column's unit or the specimen's initial "
                            "height",
     "polymers 20-200e-6/K below Tg, 2-4x that above; metals 0.5-30e-6/K (Invar 1.2, "
     "zinc 30); ZrW2O8 -9e-6/K is among the most negative known (ASTM E831; CRC "
     "Handbook 12-219)"},
    {"cte_above", "1/K", {-1e-3, 1e-2},
     {{0}, {5e-6, 1.5e-3}, {5e-5, 1.5e-3}, {1e-7, 5e-5}, {-2e-5, 1.5e-3}},
     "dimension_change_um", "the dimension column's unit or the specimen's initial "
                            "height",
     "as cte_below (ASTM E831; CRC Handbook 12-219)"},
    {"resistivity", "ohm*m", {1e-9, 1e20},
     {{0}, {1e-6, 1e16}, {1e-6, 1e16}, {1e-8, 2e-6}, {1e-9, 1e18}},
     "resistance_ohm", "the resistance column's unit or the sample's dimensions",
     "silver's 1.6e-8 ohm*m is the lowest of any material at room temperature; carbon-"
     "filled polymers 1e-4 to 1e2 (CPLA ~1e-3 to 1e-1), insulators to 1e16 (CRC "
     "Handbook 12-39; the paper's CPLA)"},
    {"resistivity_vi", "ohm*m", {1e-9, 1e20},
     {{0}, {1e-6, 1e16}, {1e-6, 1e16}, {1e-8, 2e-6}, {1e-9, 1e18}},
     "", "the current or voltage column's unit or the sample's dimensions",
     "as resistivity (CRC Handbook 12-39)"},
    {"resistivity_alpha", "1/K", {-0.2, 0.2},
     {{0}, {-0.05, 0.05}, {-0.05, 0.05}, {-1e-3, 7e-3}, {-0.1, 0.1}},
     "", "a temperature column in K taken as degC, or a drift of the resistance with "
         "time",
     "pure metals +3.9e-3 (copper) to +6.5e-3/K (iron), alloys near 0; carbon "
     "composites -1e-2 to +1e-2 (CRC Handbook 12-39)"},
    {"heat_capacity", "J/K", {0, 1e6},
     {{0}, {1e-4, 1e3}, {1e-4, 1e3}, {1e-4, 1e3}, {1e-4, 1e3}},
     "", "the temperature or current column's unit",
     "a laboratory sample of up to a few grams: 1e-4 to 1e3 J/K"},
    {"loss_coefficient", "W/K", {0, 1e4},
     {{0}, {1e-6, 10}, {1e-6, 10}, {1e-6, 10}, {1e-6, 10}},
     "", "the temperature or current column's unit",
     "a small sample in air: h (2-500 W/(m^2*K)) times its area"},
    {"h", "W/(m^2*K)", {0, 1e6},
     {{0}, {1, 1000}, {1, 1000}, {1, 1000}, {1, 1000}},
     "", "the sample's dimensions, or losses through the leads and fixture counted as "
         "convection",
     "free convection in air 2-25, forced air 25-250, with radiation ~5-10 more "
     "(Incropera & DeWitt, Fundamentals of Heat and Mass Transfer, 6th ed., Table "
     "1.1); boiling water reaches 1e5"},
    {"density", "kg/m^3", {1, 2.3e4},
     {{0}, {800, 2500}, {800, 2500}, {1500, 2.3e4}, {1, 2.3e4}},
     "", "the density's unit (g/cm^3 written as kg/m^3)",
     "polymers 850 (PP) to 2200 (PTFE); metals 1740 (Mg) to 22590 (Os), the densest "
     "element (CRC Handbook 4-127)"},
    {"silicone_strength", "Pa", {0, 1e11},
     {{0}, {1e5, 4e9}, {1e4, 2e7}, {1e7, 6e9}, {1e3, 1e11}},
     "stress_MPa", "the stress column's unit or the cross-section",
     "silicones 0.5-10 MPa (Ecoflex 00-30 1.38, Dragon Skin 30 3.45: Smooth-On data "
     "sheets)"},
    {"bond_strength", "Pa", {0, 1e10},
     {{0}, {1e3, 1e8}, {1e3, 1e8}, {1e3, 1e9}, {1e3, 1e9}},
     "", "the value's unit (MPa written as Pa)",
     "silicone-to-thermoplastic bonds shear at 0.05-2 MPa (lap shear, ASTM D3163; "
     "primed silicone on PLA ~0.3 MPa)"},
    {"conductivity", "W/(m*K)", {1e-3, 5000},
     {{0}, {0.05, 20}, {0.05, 5}, {5, 450}, {1e-3, 2500}},
     "", "the value's unit",
     "polymers 0.1-0.5 W/(m*K), filled to ~20; metals 7 (Ti alloys) to 430 (silver); "
     "diamond ~2200 (CRC Handbook 12-203)"},
    {"silicone_break_stretch", "1", {1, 100},
     {{0}, {1, 20}, {1, 20}, {1, 2}, {1, 20}},
     "", "a crosshead strain including the grips' slack",
     "silicones break at 300-1000 % elongation (stretch 4-11; Smooth-On data sheets)"},
    /* the actuator's calibrated geometry (matfit calibrate): not a material's,
     * the same for every class; a value past the finger's own size is no
     * calibration */
    {"actuator_hinge_width", "mm", {0, 140},
     {{0}, {0.5, 20}, {0.5, 20}, {0.5, 20}, {0.5, 20}},
     "", "a calibration that compensated another error (the hinge's resistivity or h)",
     "the paper's neck is 6 mm in a 20 mm sheet on a 140 mm finger"},
    {"actuator_body_continuity", "1", {0, 1},
     {{0}, {0.05, 1}, {0.05, 1}, {0.05, 1}, {0.05, 1}},
     "", "a calibration that compensated another error (the silicone's modulus)",
     "a share of the body's bending stiffness carried across a hinge, 0 to 1 by "
     "definition (docs/ACTUATOR.md)"},
};
#define NROWS (sizeof table / sizeof table[0])

const char *mf_class_name(int cls)
{
    static const char *const names[MF_NCLASSES] = {"unknown", "polymer", "elastomer",
                                                   "metal", "other"};
    return cls >= 0 && cls < MF_NCLASSES ? names[cls] : "unknown";
}

/* Words in a material's name that say its class; matched case-insensitively
 * as substrings (so "CPLA" is a PLA and "Dragon Skin 30" a silicone). */
static const struct {
    const char *word;
    int cls;
} words[] = {
    {"silicone", MF_CLASS_ELASTOMER}, {"ecoflex", MF_CLASS_ELASTOMER},
    {"dragon skin", MF_CLASS_ELASTOMER}, {"dragonskin", MF_CLASS_ELASTOMER},
    {"rubber", MF_CLASS_ELASTOMER},   {"elastomer", MF_CLASS_ELASTOMER},
    {"pdms", MF_CLASS_ELASTOMER},     {"sylgard", MF_CLASS_ELASTOMER},
    {"vhb", MF_CLASS_ELASTOMER},      {"polyurethane", MF_CLASS_ELASTOMER},
    {"tpu", MF_CLASS_ELASTOMER},      {"polymer", MF_CLASS_POLYMER},
    {"pla", MF_CLASS_POLYMER},        {"abs", MF_CLASS_POLYMER},
    {"petg", MF_CLASS_POLYMER},       {"nylon", MF_CLASS_POLYMER},
    {"polyamide", MF_CLASS_POLYMER},  {"pp", MF_CLASS_POLYMER},
    {"pe", MF_CLASS_POLYMER},         {"peek", MF_CLASS_POLYMER},
    {"pmma", MF_CLASS_POLYMER},       {"epoxy", MF_CLASS_POLYMER},
    {"vero", MF_CLASS_POLYMER},       {"resin", MF_CLASS_POLYMER},
    {"pluronic", MF_CLASS_POLYMER},   {"poly", MF_CLASS_POLYMER},
    {"metal", MF_CLASS_METAL},        {"steel", MF_CLASS_METAL},
    {"alumin", MF_CLASS_METAL},       {"copper", MF_CLASS_METAL},
    {"zircaloy", MF_CLASS_METAL},     {"zry", MF_CLASS_METAL},
    {"titanium", MF_CLASS_METAL},     {"brass", MF_CLASS_METAL},
    {"nickel", MF_CLASS_METAL},       {"platinum", MF_CLASS_METAL},
    {"ceramic", MF_CLASS_OTHER},      {"glass", MF_CLASS_OTHER},
    {"concrete", MF_CLASS_OTHER},     {"other", MF_CLASS_OTHER},
};

static int is_letter(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }

/* w in s (case-insensitive): a long word anywhere ("polymer" in "a polymer
 * film", "alumin" in "aluminium"); a short one ("pe", "pp", "abs") as a
 * whole word, or ending an abbreviation in capitals ("CPLA", "HDPE"), never
 * inside an ordinary word ("tape", "supply"). */
static int has_word(const char *s, const char *w)
{
    size_t n = strlen(w);
    for (const char *p = s; *p; p++) {
        if (strncasecmp(p, w, n) != 0)
            continue;
        if (n >= 5)
            return 1;
        if (is_letter(p[n]))
            continue;
        const char *b = p; /* the word's start */
        while (b > s && is_letter(b[-1]))
            b--;
        int caps = 1;
        for (const char *q = b; q < p + n; q++)
            caps &= !(*q >= 'a' && *q <= 'z');
        if (b == p || caps)
            return 1;
    }
    return 0;
}

int mf_class_of_name(const char *name)
{
    if (!name || !name[0])
        return MF_CLASS_UNKNOWN;
    for (size_t i = 0; i < sizeof words / sizeof words[0]; i++)
        if (has_word(name, words[i].word))
            return words[i].cls;
    return MF_CLASS_UNKNOWN;
}

int mf_class_of_modulus(double E)
{
    if (!(E > 0) || !isfinite(E))
        return MF_CLASS_UNKNOWN;
    if (E < 5e7)
        return MF_CLASS_ELASTOMER;
    if (E <= 2e10)
        return MF_CLASS_POLYMER;
    if (E >= 4e10)
        return MF_CLASS_METAL;
    return MF_CLASS_OTHER;
}

const mf_plausible_range *mf_plausible_find(const char *quantity)
{
    for (size_t i = 0; quantity && i < NROWS; i++)
        if (strcmp(table[i].quantity, quantity) == 0)
            return &table[i];
    return NULL;
}

size_t mf_plausible_count(void) { return NROWS; }

const mf_plausible_range *mf_plausible_at(size_t i) { return i < NROWS ? &table[i] : NULL; }

/* The plausible range for cls; for an unknown class, the union of all. */
static void range_of(const mf_plausible_range *r, int cls, double out[2])
{
    if (cls > MF_CLASS_UNKNOWN && cls < MF_NCLASSES) {
        out[0] = r->plausible[cls][0];
        out[1] = r->plausible[cls][1];
        return;
    }
    out[0] = HUGE_VAL;
    out[1] = -HUGE_VAL;
    for (int c = 1; c < MF_NCLASSES; c++) {
        out[0] = fmin(out[0], r->plausible[c][0]);
        out[1] = fmax(out[1], r->plausible[c][1]);
    }
}

int mf_plausible_check(const char *quantity, int cls, double value, const char *what,
                       const char *cause, const char *wq, mf_warnings *w)
{
    const mf_plausible_range *r = mf_plausible_find(quantity);
    if (!r || !isfinite(value))
        return MF_PLAUSIBLE;
    double lo = r->possible[0], hi = r->possible[1], p[2];
    /* a possible bound of 0 is exclusive for a quantity that must be
     * positive (a modulus, a density), inclusive for a fraction */
    int strict0 = lo == 0 && strcmp(r->unit, "1") != 0;
    int verdict = MF_PLAUSIBLE;
    if ((strict0 ? !(value > lo) : value < lo) || value > hi)
        verdict = MF_IMPOSSIBLE;
    range_of(r, cls, p);
    if (verdict == MF_PLAUSIBLE && (value < p[0] || value > p[1]))
        verdict = MF_IMPLAUSIBLE;
    if (verdict == MF_PLAUSIBLE || !w)
        return verdict;
    if (verdict == MF_IMPOSSIBLE)
        mf_warn(w, MF_SEV_WARNING, wq ? wq : r->quantity,
                "%s%s = %.4g %s is physically impossible (any material's lies between "
                "%g%s and %g %s); likeliest cause: %s",
                what ? what : "", r->quantity, value, r->unit, lo,
                strict0 ? " (exclusive)" : "", hi, r->unit, cause ? cause : r->cause);
    else
        mf_warn(w, MF_SEV_WARNING, wq ? wq : r->quantity,
                "%s%s = %.4g %s is outside the plausible range for %s%s (%g to %g %s); "
                "likeliest cause: %s",
                what ? what : "", r->quantity, value, r->unit,
                cls == MF_CLASS_UNKNOWN ? "any material class" : "a ",
                cls == MF_CLASS_UNKNOWN ? "" : mf_class_name(cls), p[0], p[1], r->unit,
                cause ? cause : r->cause);
    return verdict;
}

/* Other units of a column's dimension, as factors to the contract's unit:
 * the units an instrument that states none most often writes. */
static const struct {
    const char *column, *unit;
    double factor;
} alternatives[] = {
    {"heat_flow_mW", "uW", 1e-3},  {"heat_flow_mW", "W", 1e3},
    {"heat_flow_mW", "nW", 1e-6},  {"stress_MPa", "kPa", 1e-3},
    {"stress_MPa", "Pa", 1e-6},    {"stress_MPa", "GPa", 1e3},
    {"stress_MPa", "psi", 6.894757293168361e-3},
    {"dimension_change_um", "mm", 1e3}, {"dimension_change_um", "nm", 1e-3},
    {"resistance_ohm", "kOhm", 1e3}, {"resistance_ohm", "mOhm", 1e-3},
    {"resistance_ohm", "MOhm", 1e6},
};

int mf_plausible_judge(const char *quantity, int cls, double value, const char *what,
                       struct mf_dataset *const *ds, size_t nds, const char *wq,
                       mf_warnings *w)
{
    const mf_plausible_range *r = mf_plausible_find(quantity);
    if (!r || mf_plausible_check(quantity, cls, value, NULL, NULL, NULL, NULL) == MF_PLAUSIBLE)
        return MF_PLAUSIBLE;
    char cause[640] = "";
    for (size_t i = 0; r->column[0] && !cause[0] && i < nds; i++) {
        const mf_source_col *c = mf_dataset_assumed_unit(ds[i], r->column);
        if (!c)
            continue;
        int n = snprintf(cause, sizeof cause, "column '%s' of %s states no unit and was "
                         "taken as %s", c->header, mf_dataset_path(ds[i]), c->assumed);
        for (size_t a = 0; a < sizeof alternatives / sizeof alternatives[0]; a++) {
            double alt = value * alternatives[a].factor;
            if (strcmp(alternatives[a].column, r->column) != 0 ||
                mf_plausible_check(quantity, cls, alt, NULL, NULL, NULL, NULL) != MF_PLAUSIBLE)
                continue;
            snprintf(cause + n, sizeof cause - (size_t)n,
                     "; in %s it gives %s = %.4g %s: --map %s='%s*%g' states it",
                     alternatives[a].unit, quantity, alt, r->unit, r->column, c->header,
                     alternatives[a].factor);
            n = -1;
            break;
        }
        if (n >= 0)
            snprintf(cause + n, sizeof cause - (size_t)n,
                     ": --map %s='%s*F' states its unit", r->column, c->header);
    }
    return mf_plausible_check(quantity, cls, value, what, cause[0] ? cause : NULL, wq, w);
}

int mf_class_of_files(struct mf_dataset *const *ds, size_t n, double E_room_Pa, char *how,
                      size_t hn)
{
    static const char *const keys[] = {"class", "material", "sample", NULL};
    for (size_t k = 0; keys[k]; k++)
        for (size_t i = 0; i < n; i++) {
            const char *v = mf_dataset_meta_string(ds[i], keys[k]);
            int c = mf_class_of_name(v);
            if (c != MF_CLASS_UNKNOWN) {
                if (how)
                    snprintf(how, hn, "metadata %s = %s", keys[k], v);
                return c;
            }
        }
    int c = mf_class_of_modulus(E_room_Pa);
    if (how)
        snprintf(how, hn, c != MF_CLASS_UNKNOWN ? "inferred from E(25 degC) = %.3g Pa"
                                                : "not stated: --meta class=polymer|"
                                                  "elastomer|metal|other states it",
                 E_room_Pa);
    return c;
}
