/* matfit — the bundled actuator model: a silicone soft pneumatic actuator
 * with a CPLA sheet whose three heated hinges ("virtual joints") soften
 * (the paper, Figures 1–3 and 12–17).  The model reads only a parameter
 * file and a geometry (docs/ACTUATOR.md); it never sees raw data.
 *
 *   heating  — the hinge as a lumped node (Eq. 2 of the paper), bare, or
 *              encapsulated: a second node for the silicone around it, the
 *              loss to ambient going through it, and conduction along the
 *              sheet to the unheated CPLA.
 *   bending  — a chain of constant-curvature segments; each a composite
 *              section of silicone body, encapsulation and CPLA sheet; the
 *              chamber pressure acting on the chamber cross-section as an
 *              axial force above the neutral axis, which moves as the CPLA
 *              softens; E of the CPLA from E(T) at the segment's
 *              temperature; the silicone linearised (E = 3μ₀) or, as an
 *              option, the nonlinear Ogden section balance.
 *   lock     — cooled under pressure, then pressure off: the CPLA, now
 *              glassy and stress-free in the bent shape, holds it against
 *              the silicone; payload at the tip until a hinge angle
 *              changes by a tolerance. */
#ifndef MATFIT_ACTUATOR_H
#define MATFIT_ACTUATOR_H

#include <stddef.h>

#include "matfit/error.h"
#include "matfit/params.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The paper's actuator's hinges, and the joints a bending recording
 * holds (FORMATS.md: joint1_deg to joint3_deg). */
#define MF_HINGES 3
/* The most hinges a geometry may have: a hinge set is written as digits
 * 1-9 ("135"), one per hinge. */
#define MF_HINGES_MAX 9
/* The shape's points of a bending row: one at the base, then four per
 * segment, a finger of MF_HINGES_MAX hinges having 2 MF_HINGES_MAX + 1. */
#define MF_SHAPE_MAX (1 + 4 * (2 * MF_HINGES_MAX + 1))

/* The made dimensions that carry a standard error (mf_actuator.se). */
#define MF_ACTUATOR_NSE 7
/* A printed dimension's standard error, mm: an FDM print's tolerance of
 * +/-0.2 mm (half a 0.4 mm nozzle's line) as a rectangular distribution,
 * 0.2/sqrt(3) (GUM, JCGM 100:2008 4.3.7). */
#define MF_PRINT_SE_MM 0.115
/* A poured silicone layer's, mm: its margin poured by eye, +/-0.5 mm
 * rectangular, 0.5/sqrt(3). */
#define MF_POUR_SE_MM 0.29

typedef struct mf_actuator {
    /* body (paper: round profile of 10 mm radius, 140 mm long) */
    double length_mm, body_radius_mm;
    double chamber_radius_mm;     /* assumption: half-disc chamber */
    double chamber_fraction;      /* assumption: share of the length chambered */
    double chamber_floor_mm;      /* assumption: the silicone layer covering the
                                   * chambers, as wide as the sheet */
    /* CPLA sheet (paper: 20 × 140 mm), encapsulated in silicone */
    double sheet_width_mm, sheet_thickness_mm;
    /* the hinge: the paper's "local indentations in the flat sheet
     * geometry", taken as notches from both edges that leave a neck of
     * hinge_width_mm (filled by the encapsulating silicone); a groove is
     * hinge_thickness_mm < sheet_thickness_mm */
    double hinge_width_mm;        /* assumption */
    double hinge_thickness_mm;    /* assumption */
    double hinge_length_mm;       /* assumption */
    int nhinges;                    /* 1..MF_HINGES_MAX (default 3, the paper's) */
    double hinge_pos_mm[MF_HINGES_MAX]; /* assumption: centres from the clamp */
    double encap_below_mm, encap_above_mm; /* paper: 2 mm sheet, 2 mm margin */
    /* the body above the chamber floor is ribbed (the paper's "topographical
     * features", chambers separated by gaps): the share of it that carries
     * axial strain continuously along the length (assumption) */
    double body_continuity;
    /* 1: the encapsulation's top face loses heat to the air; 0 (default):
     * it is bonded to the body (paper: "bonded together using uncured
     * silicone"), whose air-filled chambers insulate it */
    double encap_top_exposed;
    /* thermal assumptions where the parameter file has no value */
    double silicone_density, silicone_cp, silicone_k; /* kg/m³, J/(kg·K), W/(m·K) */
    double cpla_k;                /* W/(m·K) */
    double ambient_C;
    /* payload: tolerance of a hinge's angle change; the diameter of the
     * object held at the tip (0: none stated), dropped when the tip moves
     * by its radius */
    double lock_tolerance_deg, object_mm;
    /* payload: how the finger is mounted, the angle of its base axis below
     * the horizontal (0: horizontal, the load across the finger and its
     * arms the longest; 90: pointing down, as a gripper's finger holds a
     * hanging load); the tip load acts vertically */
    double mount_deg;
    /* the standard errors of the made dimensions (mm, 0: exact), in the
     * order of mf_actuator_uncertain: by default a printer's and a
     * pourer's tolerance (MF_PRINT_SE_MM, MF_POUR_SE_MM); a geometry
     * entry {"value": v, "se": s} states its own */
    double se[MF_ACTUATOR_NSE];
    /* the names of the fields that are assumptions, for the report */
    char source[256];
    /* the keys a geometry file stated, each between spaces (" ambient_C
     * hinge_width_mm "; "" for none): what the user said explicitly, which
     * a calibration carried in a parameter file does not override */
    char stated[512];
} mf_actuator;

/* Fills *a with the paper's actuator (the assumptions listed by
 * mf_actuator_assumptions); nothing is allocated. */
void mf_actuator_default(mf_actuator *a);
/* Reads a JSON object whose keys override the defaults (docs/ACTUATOR.md):
 * a regular file of bounded size (matfit/slurp.h); MF_EINPUT/MF_EIO with
 * err naming the file (and the key) on error. */
int mf_actuator_load(const char *path, mf_actuator *a, mf_error *err);
/* The same from memory (path names it in messages). */
int mf_actuator_parse(const char *path, const char *buf, size_t len, mf_actuator *a,
                      mf_error *err);
/* The assumption list of the default geometry, one per line. */
const char *mf_actuator_assumptions(void);

/* Material data from the parameter file (quantities it lacks come from the
 * geometry's stated assumptions, and are listed). */
typedef struct mf_materials {
    mf_quantity E;            /* CPLA E(T), Pa */
    mf_quantity rho;          /* resistivity(T), Ω·m */
    double c_cpla, density, h;/* J/(kg·K), kg/m³, W/(m²·K) */
    double k_cpla;
    double mu0;               /* silicone initial shear modulus, Pa */
    int ogden_N;
    double ogden_mu[3], ogden_alpha[3];
    double tg_C;
    char assumed[256];        /* quantities taken from assumptions */
    char chosen[256];         /* where two quantities could feed one input,
                               * the one used ("" when none) */
    mf_quantity strength;     /* CPLA tensile strength(T), Pa, where the file */
    int has_strength;         /* has one (the payload's strength criterion) */
    /* the payload's silicone and bond criteria, NAN (or 0) where the file
     * has none: the silicone's tensile strength and stretch at break (Pa, 1;
     * silicone_strength, silicone_break_stretch) and the CPLA-silicone
     * bond's shear strength (Pa; bond_strength) */
    double sil_strength, sil_break_stretch, bond_strength;
    /* the temperatures a hinge must stay below (degC): the CPLA's melting
     * onset and the silicone's service limit, from the parameter file
     * (cpla_melt_onset, silicone_max_temperature) or the stated defaults
     * (MF_CPLA_MELT_ONSET_C, MF_SILICONE_MAX_C) */
    double melt_C, silicone_max_C;
} mf_materials;

/* The k-th made dimension with a standard error (k < MF_ACTUATOR_NSE):
 * its geometry key into *name and its offset in mf_actuator into *offset;
 * MF_EINVAL for k out of range (nothing set). */
int mf_actuator_uncertain(size_t k, const char **name, size_t *offset);

/* The model's materials from P (E, resistivity, silicone, Tg, ...), the
 * assumptions it had to make listed in m->assumed; MF_EINPUT naming the
 * quantity the model needs when P lacks it.  Nothing is allocated. */
int mf_materials_from_params(const mf_params *P, const mf_actuator *a,
                             mf_materials *m, mf_error *err);

/* ---- heating ------------------------------------------------------- */

typedef struct mf_hinge_geom {
    double L_mm, W_mm, t_mm;  /* the CPLA heated; current along L */
    int encapsulated;
} mf_hinge_geom;

/* The hinge of the actuator, or a bare sample L × W × t. */
void mf_hinge_of_actuator(const mf_actuator *a, mf_hinge_geom *g);

enum { MF_DRIVE_VOLTAGE = 0, MF_DRIVE_CURRENT };

typedef struct mf_heating_options {
    int drive;           /* MF_DRIVE_VOLTAGE or _CURRENT */
    double value;        /* V or A */
    double t_on;         /* s the drive is on; then passive cooling */
    double t_end;        /* s */
    double dt;           /* output step, s */
    int stop_at_tg;      /* switch off when the hinge reaches Tg */
} mf_heating_options;

typedef struct mf_heating_result {
    size_t n;
    double *t, *T, *Ts, *I;   /* hinge, silicone node, current */
    double steady_C, steady_current_A, steady_power_W;
    double steady_surface_C;  /* the silicone node: what an IR thermometer on
                                 the encapsulation reads (bare: = steady_C) */
    double time_to_tg_s, cooling_time_s;
    double C1, C2, G12, H1, H2; /* the network (J/K, W/K) */
    double R_ss;
} mf_heating_result;

/* Runs the hinge's heating and cooling; *out is the caller's
 * (mf_heating_result_free), NULL on error with err set. */
int mf_heating_run(const mf_materials *m, const mf_actuator *a,
                   const mf_hinge_geom *g, const mf_heating_options *o,
                   mf_heating_result **out, mf_error *err);
void mf_heating_result_free(mf_heating_result *r);

/* ---- bending -------------------------------------------------------- */

typedef struct mf_section {
    double EA, ES, EI;        /* about y = 0 (the sheet's bottom), N, N·m, N·m² */
    double y_na;              /* neutral axis, m */
    double EI_na;             /* flexural rigidity about it */
    double EI_cpla, EI_sil;   /* the two materials' shares about it */
    double c_cpla;            /* the CPLA's farthest fibre from it, m */
    double c_sil;             /* the silicone's farthest fibre from it, m */
    double Q_bond;            /* the larger first moment E·A·d (N·m) of what
                                 lies beyond either face of the CPLA */
    double w_bond;            /* the CPLA's width, the bond's, m */
} mf_section;

/* A layered section: rectangles (width, y0, y1, E) and the ribbed
 * half-disc body with its chamber; the CPLA w_cpla_mm wide (the neck at a
 * hinge, the sheet elsewhere), t_cpla_mm thick, of modulus E_cpla. */
void mf_section_props(const mf_actuator *a, double w_cpla_mm, double t_cpla_mm,
                      double E_cpla, double E_sil, mf_section *s);

typedef struct mf_bending_options {
    int nonlinear;            /* Ogden section balance */
    double hinge_T_C;         /* NAN: from the heating model at 12 V */
    double drive_V;           /* default 12 */
    /* optional, with use_each set (a zeroed struct must not mean 0 °C):
     * each hinge's own temperature, heated or not (NAN: the model's), for
     * heat spreading into neighbours; the reference batch's bending
     * recording is generated with it */
    double hinge_T_each[MF_HINGES_MAX];
    int use_each;
    double drive_A;           /* > 0: the hinges heated at this constant
                               * current instead of drive_V */
    int joints_only;          /* 1: the joint angles only, no shape or tip
                               * (a fit's residuals: the shape's sines and
                               * cosines are most of a row's cost); a lock:
                               * its joints only, no payload */
} mf_bending_options;

typedef struct mf_bending_row {
    double pressure_Pa;
    unsigned active;          /* bit i: hinge i+1 heated */
    int nhinges;              /* the actuator's: joint_deg[0..nhinges) */
    double joint_deg[MF_HINGES_MAX];
    double tip_x_mm, tip_y_mm, tip_angle_deg;
    double shape_x[MF_SHAPE_MAX], shape_y[MF_SHAPE_MAX];
    size_t nshape;
    /* the silicone's largest stretch, its farthest fibre 1 + |ε₀| + c_s·|κ|
     * (the linear section's kinematic strain), and the hinge of the
     * segment where it is (0: a stretch between hinges) */
    double silicone_stretch;
    int silicone_hinge;
} mf_bending_row;

/* The bent shape at pressure_Pa with the hinges of active heated, into
 * the caller's *row; MF_OK or an error naming the cause. */
int mf_bending_predict(const mf_materials *m, const mf_actuator *a,
                       const mf_bending_options *o, double pressure_Pa,
                       unsigned active, mf_bending_row *row, mf_error *err);

typedef struct mf_lock_result {
    int nhinges;              /* the actuator's: the arrays' [0..nhinges) */
    double active_deg[MF_HINGES_MAX], locked_deg[MF_HINGES_MAX];
    /* per hinge: the temperature it was bent at, the shape fixity
     * 1 − E(T)/E(ambient) (the share of its curvature the glass that forms
     * on cooling under load holds), the curvature so fixed as an angle,
     * and what it recovered after the pressure went off */
    double temperature_C[MF_HINGES_MAX], fixity[MF_HINGES_MAX];
    double fixed_deg[MF_HINGES_MAX], recovered_deg[MF_HINGES_MAX];
    /* the payload at the tip by each criterion, [0] the passive locked
     * state (pressure off, cooled), [1] the active one (pressure on,
     * hinges heated): a hinge turning by the tolerance (the finger opening
     * enough to drop the object), and the CPLA of a hinge reaching its
     * strength (NAN without 'strength' in the file); the hinge that
     * limits each (1-based).  The governing one: mf_lock_payload.  With
     * the options' joints_only every payload is NAN (not computed). */
    double rotation_g[2], strength_g[2];
    int rotation_hinge[2], strength_hinge[2];
    /* the silicone body reaching its break strain at its farthest fibre,
     * and the bond's shear stress its strength (NAN without them in the
     * file); where: the hinge, or 0 for a stretch between hinges (its
     * segment's base end: segment_mm from the base) */
    double silicone_g[2], bond_g[2];
    int silicone_hinge[2], bond_hinge[2];
    double silicone_at_mm[2], bond_at_mm[2];
    /* the object of the actuator's object_mm dropped: the tip moved by its
     * radius (NAN where none is stated) */
    double drop_g[2];
    double silicone_stretch;  /* the active (bent) state's, as mf_bending_row's */
} mf_lock_result;

/* Locking at pressure_Pa with the hinges of active heated, into the
 * caller's *r: each hinge bent at its temperature, cooled under the
 * pressure (a hinge holds the share fixity of its curvature: a glassy one
 * springs back), then the pressure off against the silicone; MF_OK or an
 * error naming the cause. */
int mf_lock_predict(const mf_materials *m, const mf_actuator *a,
                    const mf_bending_options *o, double pressure_Pa,
                    unsigned active, mf_lock_result *r, mf_error *err);

/* Where the payload's silicone criterion takes the silicone's strain at
 * break from (mf_silicone_break_strain). */
enum mf_break_source {
    MF_BREAK_NONE = 0,   /* no strength nor stretch at break in m */
    MF_BREAK_STRETCH,    /* sil_break_stretch − 1 */
    MF_BREAK_OGDEN,      /* where the Ogden curve reaches sil_strength */
    MF_BREAK_LINEAR,     /* sil_strength / (3 μ₀), no Ogden terms */
    MF_BREAK_UNREACHED   /* the Ogden curve stays under sil_strength to a
                            stretch of MF_BREAK_MAX_STRETCH: not evaluated */
};
#define MF_BREAK_MAX_STRETCH 50.0

/* The silicone's strain at break from m (NAN for MF_BREAK_NONE and
 * MF_BREAK_UNREACHED); *source (may be NULL) says from what.  Allocates
 * nothing, cannot fail. */
double mf_silicone_break_strain(const mf_materials *m, enum mf_break_source *source);

/* The governing payload of r in a state (0 passive, 1 active): the lowest
 * of the failures evaluated (the CPLA's strength, the silicone's and the
 * bond's where the file has them) and of one opening criterion (the
 * object's drop where one is stated, else a hinge's rotation by the
 * tolerance), its hinge (0: a stretch between hinges, or the
 * whole finger for the drop) and the criterion's name ("hinge_rotation",
 * "hinge_strength", "silicone_body", "cpla_silicone_bond", "object_drop")
 * into *hinge and *criterion (either may be NULL). */
double mf_lock_payload(const mf_lock_result *r, int state, int *hinge, const char **criterion);

/* The time a heated hinge takes to lock after its drive goes off: from
 * the switch-off after the steady state under o's drive until the hinge
 * has cooled to where E(T) is back to 90 % of E(ambient) (the glass holds
 * the shape).  *T90 (may be NULL) that temperature.  MF_OK; MF_EDOMAIN
 * when E(T) never recovers to it between the hinge's and the ambient
 * temperature, or the heating model cannot run. */
int mf_lock_time(const mf_materials *m, const mf_actuator *a, const mf_bending_options *o,
                 double *seconds, double *T90, mf_error *err);

/* ---- the protocol in time (transient.c) ------------------------------- */

/* The paper's activation and locking protocol as one run: the pressure
 * held from t = 0 to release_s, the drive (ho: voltage or current, on for
 * ho.t_on s, a history to ho.t_end in steps of ho.dt) heating the hinges
 * of active, then cooling; the joints quasi-static at every step. */
typedef struct mf_transient_options {
    mf_heating_options ho;
    double pressure_Pa;
    unsigned active;
    double release_s;
} mf_transient_options;

typedef struct mf_transient_result {
    size_t n;
    double *t, *I, *T, *E;     /* s, A, the heated hinges' degC, E(T) in Pa */
    double *p;                 /* Pa */
    int nhinges;               /* the actuator's: joint[0..nhinges) */
    double *joint[MF_HINGES_MAX];  /* deg */
    double max_T, time_to_tg_s;
    double locked_deg[MF_HINGES_MAX]; /* at the end */
    double silicone_stretch;   /* the silicone's largest stretch under the
                                * pressure (mf_bending_row's), 1 without */
    /* mf_transient_run_each: each driven hinge's temperature and current
     * (NULL for a hinge not driven, and from mf_transient_run); t, I, T, E
     * are then the hottest hinge's */
    double *T_each[MF_HINGES_MAX], *I_each[MF_HINGES_MAX];
} mf_transient_result;

/* Runs the protocol: the heating model's history of the hinge; under the
 * pressure, while a hinge warms it bends elastically at its temperature,
 * while it cools its shape is held (the glass that forms is stress-free
 * in it); at the release each joint is the lock model's (mf_lock_predict)
 * for a hinge bent at its highest temperature and cooled under the
 * pressure to the release's, and after it never grows (the glass formed
 * unloaded holds the released shape; a reheated hinge relaxes).  *out is the caller's (mf_transient_result_free), NULL on error. */
int mf_transient_run(const mf_materials *m, const mf_actuator *a, const mf_bending_options *o,
                     const mf_transient_options *to, mf_transient_result **out,
                     mf_error *err);
/* The same with one drive per hinge (drive[h] for hinge h + 1, 0: not
 * driven; ndrive = a->nhinges; to->ho.drive says volts or amperes): one
 * run per drive value, merged: a joint depends on its own hinge's
 * section and temperature only (the linear section balance of each
 * segment), so each joint is its own drive's run's.  The series t, I, T,
 * E are the hottest hinge's, time_to_tg_s the first hinge's to reach Tg;
 * T_each and I_each each driven hinge's.  MF_EINVAL for a drive count
 * that is not the actuator's hinges or no hinge driven; else as
 * mf_transient_run, err naming the hinge. */
int mf_transient_run_each(const mf_materials *m, const mf_actuator *a,
                          const mf_bending_options *o, const mf_transient_options *to,
                          const double *drive, size_t ndrive, mf_transient_result **out,
                          mf_error *err);
void mf_transient_result_free(mf_transient_result *r);

/* ---- hinge sets and the comparison with a bending recording (compare.c) */

/* A hinge set as the options write it: "none" or digits ("13": hinges 1
 * and 3) in s[0..len); MF_EINPUT for another character. */
int mf_hinge_set_parse(const char *s, size_t len, unsigned *mask);
/* The same as a recording's numeric column has it (13; 0: none). */
int mf_hinge_set_from_number(double v, unsigned *mask);
/* "none" or the digits, into buf. */
void mf_hinge_set_name(unsigned mask, char buf[MF_HINGES_MAX + 2]);

typedef struct mf_bending_compare_row {
    double pressure_psi;
    unsigned active;
    double recorded_deg[MF_HINGES];  /* NAN where the recording has none */
    double predicted_deg[MF_HINGES];
} mf_bending_compare_row;

typedef struct mf_bending_comparison {
    size_t n;
    mf_bending_compare_row *row; /* [n] (owned) */
    double rms_deg;              /* over the recorded angles; NAN: none */
    size_t nangles;
} mf_bending_comparison;

/* The model at every row of a `bending` recording ds against its angles.
 * *out is the caller's (mf_bending_comparison_free); on error it is NULL
 * and err names the file (and line). */
int mf_bending_compare(const mf_materials *m, const mf_actuator *a,
                       const mf_bending_options *o, mf_dataset *ds,
                       mf_bending_comparison **out, mf_error *err);
void mf_bending_comparison_free(mf_bending_comparison *c);
/* The columns of an `actuator_heating` recording (time_s, voltage_V,
 * current_A, temperature_C: borrowed from ds, valid while it lives) and
 * its ambient_C; an error naming the file where ds lacks one of them (its
 * kind is the caller's to check). */
int mf_heating_recording_of(mf_dataset *ds, const double **t, const double **V,
                            const double **I, const double **T, double *ambient_C,
                            mf_error *err);
/* The drive a bending recording says it was heated by (`drive = 12 V`,
 * `drive = 50 mA`, `drive = 0.05 A`: its leading number and unit) into
 * o->drive_V or o->drive_A; o unchanged where ds says none or neither. */
void mf_bending_drive_of(mf_dataset *ds, mf_bending_options *o);

/* The hinge temperature under the bending options (heating model). */
double mf_hinge_temperature(const mf_materials *m, const mf_actuator *a,
                            const mf_bending_options *o);

#ifdef __cplusplus
}
#endif

#endif
