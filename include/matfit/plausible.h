/* matfit — what is physically possible, and what is plausible for a class of
 * material, for every quantity matfit reads or writes (docs/PLAUSIBILITY.md).
 *
 * One table (physics/plausible.c, each row with its source): for a quantity
 * of the parameter file (or a fit's own, such as a DSC event's enthalpy per
 * gram), the range no material can leave and, per material class, the range
 * a real specimen of that class falls in.  A value outside the possible range
 * is not a result (the fit that made it fails, naming the likeliest cause);
 * one outside the plausible range is a result with a warning naming the
 * quantity, its value, the range and the likeliest cause.
 */
#ifndef MATFIT_PLAUSIBLE_H
#define MATFIT_PLAUSIBLE_H

#include "matfit/warning.h"

#ifdef __cplusplus
extern "C" {
#endif

enum mf_class {
    MF_CLASS_UNKNOWN = 0, /* not stated and not inferred: any class's range */
    MF_CLASS_POLYMER,
    MF_CLASS_ELASTOMER,
    MF_CLASS_METAL,
    MF_CLASS_OTHER,       /* ceramics, glasses, liquids, composites, ... */
    MF_NCLASSES
};

enum mf_plausibility {
    MF_PLAUSIBLE = 0,
    MF_IMPLAUSIBLE = 1,   /* possible, but not for the class */
    MF_IMPOSSIBLE = 2     /* for any material */
};

typedef struct mf_plausible_range {
    const char *quantity;  /* the parameter file's name, e.g. "delta_cp" */
    const char *unit;      /* the unit the ranges are in (the file's) */
    double possible[2];    /* no material leaves it (NAN: unbounded) */
    double plausible[MF_NCLASSES][2]; /* [MF_CLASS_UNKNOWN]: the union */
    const char *column;    /* the raw column it scales with ("" none) */
    const char *cause;     /* the likeliest cause of an implausible value */
    const char *source;    /* where the ranges come from */
} mf_plausible_range;

/* "polymer", "elastomer", "metal", "other", "unknown". */
const char *mf_class_name(int cls);
/* The class a 'class' metadata value or a material's name says
 * ("polymer", "CPLA", "Dragon Skin 30", "steel SA540", ...);
 * MF_CLASS_UNKNOWN for NULL or a name not recognised. */
int mf_class_of_name(const char *name);
/* The class a Young's modulus at room temperature (Pa) suggests
 * (elastomer below 50 MPa, polymer to 20 GPa, metal from 40 GPa, other
 * between), MF_CLASS_UNKNOWN where not finite and positive. */
int mf_class_of_modulus(double E_Pa);

/* The class of the material the files ds[n] record: their 'class'
 * metadata, else their 'material' (or 'sample') name, else the class a
 * modulus at room temperature E_room_Pa suggests (NAN: none); how (n
 * bytes, may be NULL) says which, e.g. "metadata material = CPLA". */
struct mf_dataset;
int mf_class_of_files(struct mf_dataset *const *ds, size_t n, double E_room_Pa, char *how,
                      size_t hn);

/* The row for quantity, or NULL (a static table: never freed). */
const mf_plausible_range *mf_plausible_find(const char *quantity);
/* The number of rows and row i (for the docs and the tests). */
size_t mf_plausible_count(void);
const mf_plausible_range *mf_plausible_at(size_t i);

/* Judges value (in the row's unit) for cls.  Where it is implausible or
 * impossible and w is not NULL, appends a warning (severity
 * MF_SEV_WARNING, quantity wq or the row's) naming the quantity, its value,
 * the range, the class and, from cause (NULL: the row's), the likeliest
 * cause; what is prefixed to the message (e.g. "the melting peak at
 * 30.7 degC: "; may be NULL).  A quantity with no row, or a value that is
 * not finite, is MF_PLAUSIBLE (the fits judge NaN themselves). */
int mf_plausible_check(const char *quantity, int cls, double value, const char *what,
                       const char *cause, const char *wq, mf_warnings *w);

/* mf_plausible_check where the value came from the files ds[nds] (may be
 * NULL, 0): when the row's raw column was read from one of them with an
 * assumed unit (mf_dataset_assumed_unit), the cause names the column, the
 * unit taken and, where one makes the value plausible, the unit it was
 * likely in with the --map that states it. */
int mf_plausible_judge(const char *quantity, int cls, double value, const char *what,
                       struct mf_dataset *const *ds, size_t nds, const char *wq,
                       mf_warnings *w);

#ifdef __cplusplus
}
#endif

#endif
