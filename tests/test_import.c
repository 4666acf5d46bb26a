/* The reader layer on instrument exports.
 *
 * Real files: every export in ../shared/real/ read in place, as recorded
 * (only --meta for what a file truly lacks), through the fit its kind calls
 * for, against the reference values its README states; the tolerance of
 * each says why.  Synthetic files: randomised delimited exports (delimiter,
 * decimal mark, unit spellings, encodings, line ends) read back to the
 * values written; heat–cool–heat runs with ramp-start jitter segmented. */
#include "harness.h"

#include <unistd.h>

#include "matfit/dsc.h"
#include "matfit/hyperelastic.h"
#include "matfit/import.h"
#include "matfit/modulus.h"
#include "matfit/resistivity.h"
#include "matfit/sha256.h"
#include "matfit/tma.h"

#include "internal.h" /* mf_number_parse: the reader's own number parser */

static char real_dir[512];

static const char *real(const char *rel)
{
    static char p[1024];
    snprintf(p, sizeof p, "%s/real/%s", mf_test_shared(), rel);
    return p;
}

#define REQUIRE_REAL()                                                         \
    do {                                                                       \
        snprintf(real_dir, sizeof real_dir, "%s/real", mf_test_shared());     \
        MF_REQUIRE_EXTERNAL(real_dir);                                         \
    } while (0)

static mf_dataset *open_with(const char *path, const char *kind, const char *const *meta,
                             size_t nmeta, const char *const *map, size_t nmap,
                             unsigned flags)
{
    mf_read_opts o = {0};
    o.kind = kind;
    o.meta = meta;
    o.nmeta = nmeta;
    o.map = map;
    o.nmap = nmap;
    mf_error err = {0};
    mf_dataset *ds = NULL;
    if (mf_dataset_open(path, &o, flags, &ds, &err) != MF_OK)
        print_error("%s\n", err.msg);
    assert_non_null(ds);
    return ds;
}

static double meta_d(const mf_dataset *ds, const char *key)
{
    const char *s = mf_dataset_meta_string(ds, key);
    return s ? atof(s) : NAN;
}

/* ZwickRoell testXpert, a polymer film: the machine's own E-Modul 1127.12
 * N/mm² and Kraftmaximum 37.9483 N/mm² at 306.402 % stand in the file.
 * matfit's ISO 527-1 chord (0.05–0.25 %) on the same Dehnung and force
 * over b0·a0 must agree to 1 % (both are chords on the same samples; the
 * machine's own filtering is unknown); the maximum is a plain maximum of
 * the same numbers, so 1e-5. */
static void zwick_film(void **state)
{
    (void)state;
    REQUIRE_REAL();
    const char *meta[] = {"temperature_C=23"};
    mf_dataset *ds = open_with(real("tensile/example.csv"), NULL, meta, 1, NULL, 0, 0);
    const mf_source *s = mf_dataset_source(ds);
    assert_non_null(strstr(s->format, "testXpert"));
    assert_string_equal(s->encoding, "Latin-1/CP1252");
    assert_close_rel(meta_d(ds, "width_mm"), 11.4, 1e-12);
    assert_close_rel(meta_d(ds, "thickness_mm"), 0.2, 1e-12);
    assert_null(mf_dataset_meta_string(ds, "gauge_length_mm")); /* "nicht bekannt" */
    mf_specimen sp;
    mf_error err = {0};
    assert_int_equal(mf_specimen_fit(ds, NULL, &sp, &err), MF_OK);
    assert_close_rel(sp.modulus_Pa / 1e6, meta_d(ds, "reported_modulus_MPa"), 0.01);
    assert_close_rel(sp.modulus_Pa / 1e6, 1127.12, 0.01);
    const double *st = mf_dataset_column(ds, "stress_MPa", &err);
    const double *e = mf_dataset_column(ds, "strain", &err);
    size_t imax = 0;
    for (size_t i = 0; i < mf_dataset_rows(ds); i++)
        if (st[i] > st[imax])
            imax = i;
    assert_close_rel(st[imax], 37.9483, 1e-5);
    assert_close_rel(e[imax], 3.06402, 1e-5);
    mf_dataset_free(ds);
}

/* MTS TestSuite, a cylinder in compression (Ø 100.1 mm): peak force
 * −472.9 kN is −60.1 MPa on the nominal area (README, three digits). */
static void mts_cylinder(void **state)
{
    (void)state;
    REQUIRE_REAL();
    const char *meta[] = {"temperature_C=20"};
    mf_dataset *ds = open_with(real("tensile/example4.csv"), NULL, meta, 1, NULL, 0, 0);
    const mf_source *s = mf_dataset_source(ds);
    assert_non_null(strstr(s->format, "MTS"));
    assert_int_equal(s->decimal, ',');
    assert_close_rel(meta_d(ds, "diameter_mm"), 100.1, 1e-12);
    assert_close_rel(meta_d(ds, "gauge_length_mm"), 299.8, 1e-12);
    mf_error err = {0};
    const double *st = mf_dataset_column(ds, "stress_MPa", &err);
    const double *F = mf_dataset_column(ds, "force_N", &err);
    assert_non_null(st);
    double lo = 0, Flo = 0;
    for (size_t i = 0; i < mf_dataset_rows(ds); i++) {
        lo = st[i] < lo ? st[i] : lo;
        Flo = F[i] < Flo ? F[i] : Flo;
    }
    assert_close_abs(Flo / 1e3, -472.9, 0.05);
    assert_close_abs(lo, -60.1, 0.05);
    assert_non_null(strstr(s->note, "second data block"));
    mf_dataset_free(ds);
}

/* Instron Bluehill, cyclic compression: three cycles by Total Cycle Count
 * (0–2), loads 0 to −53 N, 360 s (README). */
static void instron_cyclic(void **state)
{
    (void)state;
    REQUIRE_REAL();
    const char *meta[] = {"temperature_C=23", "width_mm=10", "thickness_mm=10",
                          "gauge_length_mm=20"};
    mf_dataset *ds = open_with(real("tensile/Specimen_RawData_6.csv"), NULL, meta, 4, NULL,
                               0, 0);
    const mf_source *s = mf_dataset_source(ds);
    assert_non_null(strstr(s->format, "Bluehill"));
    assert_string_equal(mf_dataset_meta_string(ds, "Specimen label"), "22L.3");
    /* three cycles (Total Cycle Count), each loaded and unloaded */
    size_t up = 0, down = 0;
    for (size_t k = 0; k < s->nsegments; k++) {
        up += strcmp(s->segments[k].type, "loading") == 0;
        down += strcmp(s->segments[k].type, "unloading") == 0;
    }
    assert_true(up >= 3 && down >= 3);
    mf_error err = {0};
    const double *F = mf_dataset_column(ds, "force_N", &err);
    const double *t = mf_dataset_column(ds, "time_s", &err);
    double lo = 0;
    for (size_t i = 0; i < mf_dataset_rows(ds); i++)
        lo = F[i] < lo ? F[i] : lo;
    assert_true(lo < -52 && lo > -54);
    assert_close_abs(t[mf_dataset_rows(ds) - 1], 360, 0.5);
    mf_dataset_free(ds);
}

/* DIL 805, steel SA540 heated to 820 °C: with L0 = 10 mm the heating slope
 * 60–660 °C is ≈ 1.5e-5 1/K (README, two digits: ±0.1e-5).  The file's
 * heating is its second of five segments, the one TMA reads by default. */
static void dil_steel(void **state)
{
    (void)state;
    REQUIRE_REAL();
    const char *meta[] = {"initial_height_mm=10"};
    mf_dataset *ds = open_with(real("dilatometry/dilation_file_example.asc"), NULL, meta, 1,
                               NULL, 0, 0);
    const mf_source *s = mf_dataset_source(ds);
    assert_non_null(strstr(s->format, "DIL 805"));
    assert_int_equal(s->nsegments, 5);
    assert_int_equal(s->segment_used, 1);
    assert_string_equal(s->segments[1].type, "heating");
    assert_string_equal(s->segments[3].type, "cooling");
    mf_tma_result *r = NULL;
    mf_error err = {0};
    assert_int_equal(mf_tma_fit(ds, NULL, &r, &err), MF_OK);
    assert_close_abs(r->cte_below, 1.5e-5, 0.1e-5);
    /* the steel contracts where it turns austenitic: a transformation,
     * not a glass transition; the ferrite's CTE is the first region's */
    assert_int_equal(r->transformation, 1);
    assert_close_abs(r->regions[0].cte, 1.5e-5, 0.1e-5);
    assert_true(r->contraction[0] > 600 && r->contraction[1] < 820);
    mf_tma_result_free(r);
    mf_dataset_free(ds);
}

/* DIL 805, Zircaloy-4 cooling from 1050 °C: comma decimals, a relative
 * change in %, four names over five columns; a cooling scan is read from
 * low to high temperature.  The α range's CTE of Zr alloys is 5–7e-6 1/K
 * (literature; the README states none for this file). */
static void dil_zircaloy(void **state)
{
    (void)state;
    REQUIRE_REAL();
    mf_dataset *ds = open_with(real("dilatometry/ejemplo_enfriamiento.asc"), NULL, NULL, 0,
                               NULL, 0, 0);
    const mf_source *s = mf_dataset_source(ds);
    assert_int_equal(s->decimal, ',');
    assert_non_null(strstr(s->note, "cooling"));
    assert_close_rel(meta_d(ds, "initial_height_mm"), 1, 0);
    mf_error err = {0};
    const double *T = mf_dataset_column(ds, "temperature_C", &err);
    assert_true(T[0] < T[mf_dataset_rows(ds) - 1]);
    assert_close_abs(T[0], 71.1, 0.1); /* the last row, 71.1 °C */
    mf_tma_result *r = NULL;
    assert_int_equal(mf_tma_fit(ds, NULL, &r, &err), MF_OK);
    assert_true(r->cte_below > 5e-6 && r->cte_below < 7e-6);
    /* α ⇄ β of Zry-4: roughly 800–980 °C (literature), a contraction on
     * the way up */
    assert_int_equal(r->transformation, 1);
    assert_true(r->contraction[0] > 750 && r->contraction[1] < 1000);
    mf_tma_result_free(r);
    mf_dataset_free(ds);
}

/* Setaram micro-DSC, Pluronic P85 8.5 wt % (45.1 mg of P85 in 530.6 mg):
 * the repo's own analysis puts the peak at 27.0 °C and ΔH at 2.04e5 J/mol
 * of P85 (4600 g/mol: 44.3 J/g).  The peak to 0.5 K (the scan is 0.5
 * K/min, rows 1–2 s apart); ΔH to 15 % (the source integrated an excess cp
 * over its own baseline, matfit a linear one over the detected event). */
static void setaram_p85(void **state)
{
    (void)state;
    REQUIRE_REAL();
    const char *meta[] = {"mass_mg=45.1"};
    mf_dataset *ds = open_with(real("dsc/P85_4"), NULL, meta, 1, NULL, 0, 0);
    const mf_source *s = mf_dataset_source(ds);
    assert_non_null(strstr(s->format, "Setaram"));
    assert_int_equal(s->nsegments, 2);
    assert_string_equal(s->segments[0].type, "cooling");
    assert_int_equal(s->segment_used, 1);
    mf_dsc_result *r = NULL;
    mf_error err = {0};
    assert_int_equal(mf_dsc_fit(ds, NULL, &r, &err), MF_OK);
    const mf_dsc_event *big = NULL;
    for (size_t i = 0; i < r->nevents; i++)
        if (!big || r->events[i].enthalpy > big->enthalpy)
            big = &r->events[i];
    assert_non_null(big);
    assert_int_equal(big->exo, 0); /* micellisation takes heat */
    assert_close_abs(big->peak, 27.0, 0.5);
    assert_close_rel(big->enthalpy, 2.04e5 / 4600, 0.15);
    /* a heat flow written to 0.01 mW: its uncertainty is never zero */
    assert_true(big->se_enthalpy > 0);
    mf_dsc_result_free(r);
    mf_dataset_free(ds);
}

/* TA Nano DSC (pyDSC layout), decanoic acid: power in µW (repo config),
 * 5.0 mg; the file's power maximum is at 30.8 °C (README).  The power is
 * endothermic-positive, so exo = down.  The melting peak to 0.3 K. */
static void ta_nano_decanoic(void **state)
{
    (void)state;
    REQUIRE_REAL();
    const char *meta[] = {"mass_mg=5", "exo=down"};
    const char *map[] = {"heat_flow_mW=power*0.001"};
    mf_dataset *ds = open_with(real("dsc/decanoic_acid_run4.txt"), NULL, meta, 2, map, 1, 0);
    mf_dsc_result *r = NULL;
    mf_error err = {0};
    assert_int_equal(mf_dsc_fit(ds, NULL, &r, &err), MF_OK);
    const mf_dsc_event *melt = NULL;
    for (size_t i = 0; i < r->nevents; i++)
        if (!r->events[i].exo && (!melt || r->events[i].enthalpy > melt->enthalpy) &&
            r->events[i].peak > 20)
            melt = &r->events[i];
    assert_non_null(melt);
    assert_close_abs(melt->peak, 30.8, 0.3);
    mf_dsc_result_free(r);
    mf_dataset_free(ds);
}

/* Setaram Calisto TG-DSC, UTF-16LE: 34.04 mg from the header, no units in
 * the names row (Setaram's s, °C, mW), heat → hold → cool: the heating is
 * read, its rate from the data (~20 K/min, README). */
static void setaram_calisto(void **state)
{
    (void)state;
    REQUIRE_REAL();
    mf_dataset *ds = open_with(real("dsc/sample_dsc_setaram.txt"), NULL, NULL, 0, NULL, 0, 0);
    const mf_source *s = mf_dataset_source(ds);
    assert_string_equal(s->encoding, "UTF-16LE");
    assert_close_rel(meta_d(ds, "mass_mg"), 34.04, 1e-12);
    assert_string_equal(s->segments[s->segment_used].type, "heating");
    assert_close_abs(meta_d(ds, "rate_C_per_min"), 20, 1.0);
    mf_dsc_result *r = NULL;
    mf_error err = {0};
    assert_int_equal(mf_dsc_fit(ds, NULL, &r, &err), MF_OK);
    mf_dsc_result_free(r);
    mf_dataset_free(ds);
}

/* Ecoflex 00-30 (Soft Robotics Materials Database), semicolon file with a
 * key block: ASTM D412 makes it a uniaxial (rubber) test, 3 × 6 mm.  The
 * file reads 0.030 MPa at engineering strain 1 and 1.36 MPa at ≈ 16
 * (README); the chosen Ogden model must give the former to 15 % (its rms
 * over the whole 0–1600 % range is a few per cent, more at small strain). */
static void ecoflex(void **state)
{
    (void)state;
    REQUIRE_REAL();
    mf_dataset *ds = open_with(real("hyperelastic/Ecoflex 00-30.csv"), NULL, NULL, 0, NULL,
                               0, 0);
    assert_string_equal(mf_dataset_kind(ds), "uniaxial");
    assert_close_rel(meta_d(ds, "thickness_mm"), 3, 0);
    assert_close_rel(meta_d(ds, "width_mm"), 6, 0);
    mf_error err = {0};
    const double *st = mf_dataset_column(ds, "stress_MPa", &err);
    double mx = 0;
    for (size_t i = 0; i < mf_dataset_rows(ds); i++)
        mx = st[i] > mx ? st[i] : mx;
    assert_close_abs(mx, 1.36, 0.005);
    mf_hyper_data d;
    mf_hyper_data_init(&d);
    assert_int_equal(mf_hyper_data_add(&d, ds, &err), MF_OK);
    mf_hyper_result r = {0};
    assert_int_equal(mf_hyper_fit(&d, NULL, &r, &err), MF_OK);
    const mf_hyper_model *m = &r.ogden[r.best];
    double P = 0, lam = 2;
    for (int k = 0; k < m->N; k++)
        P += m->p[2 * k] * (pow(lam, m->p[2 * k + 1] - 1) - pow(lam, -m->p[2 * k + 1] / 2 - 1));
    assert_close_rel(P / 1e6, 0.030, 0.15);
    mf_hyper_result_clear(&r);
    mf_hyper_data_free(&d);
    mf_dataset_free(ds);
}

/* MI 6010B bridge log, a Tinsley 10 Ω standard in an air bath stepped
 * 23 → 28 °C: 32 generic columns (README: col 5 the resistance, col 30 the
 * DUT temperature), so --map binds them; a unit geometry (1 mm each) makes
 * ρ in Ω·m equal R/1000.  Col 5 spans 10.000487–10.000737 Ω (README), so
 * R(25 °C) lies inside it and the TCR below 0.00025/(10 × 4.9 K). */
static void bridge_tcr(void **state)
{
    (void)state;
    REQUIRE_REAL();
    const char *meta[] = {"length_mm=1", "width_mm=1", "thickness_mm=1"};
    const char *map[] = {"resistance_ohm=val4", "temperature_C=dut_temp"};
    mf_dataset *ds = open_with(
        real("resistance/mi6010rfm_rs_t5685_10r_rx_xg9330_100_tcr_3458a_sr1010_r2_jan2025.dsv"),
        "resistance", meta, 3, map, 2, 0);
    assert_int_equal(mf_dataset_source(ds)->delimiter, ';');
    mf_resistivity_result *r = NULL;
    mf_error err = {0};
    assert_int_equal(mf_resistivity_fit(ds, NULL, &r, &err), MF_OK);
    double R25 = r->rho_ref * 1e3;
    assert_true(R25 > 10.000487 && R25 < 10.000737);
    assert_true(r->alpha > 0 && r->alpha < 0.00025 / (10 * 4.9));
    mf_resistivity_result_free(r);
    mf_dataset_free(ds);
}

/* The four TGA containers (README: read them to learn the layouts): read
 * as tga, not fitted; what each header states is found. */
static void tga_containers(void **state)
{
    (void)state;
    REQUIRE_REAL();
    struct {
        const char *file, *format, *enc;
        double mass;
        size_t min_segments;
    } c[] = {
        {"tga/TAInstruments_example_file.txt", "TA Instruments", "UTF-16LE", 20.821, 4},
        {"tga/netzsch_example3.txt", "NETZSCH", "Latin-1/CP1252", 4.28, 2},
        {"tga/MT_example_file.txt", "STARe", "Latin-1/CP1252", 4.9292, 4},
        {"tga/PerkinElmer_example_file.txt", "Pyris", "UTF-8", 7.026, 10},
    };
    for (size_t k = 0; k < sizeof c / sizeof c[0]; k++) {
        mf_dataset *ds = open_with(real(c[k].file), NULL, NULL, 0, NULL, 0, MF_READ_ANY_KIND);
        const mf_source *s = mf_dataset_source(ds);
        assert_string_equal(mf_dataset_kind(ds), "tga");
        assert_non_null(strstr(s->format, c[k].format));
        assert_string_equal(s->encoding, c[k].enc);
        assert_close_rel(meta_d(ds, "mass_mg"), c[k].mass, 1e-9);
        assert_true(s->nsegments >= c[k].min_segments);
        assert_true(mf_dataset_has(ds, "temperature_C") && mf_dataset_has(ds, "time_s"));
        mf_dataset_free(ds);
    }
    /* NETZSCH: its header's rate holds a comma (15,0 K/min), EXO:-1 */
    mf_dataset *ds = open_with(real("tga/netzsch_example3.txt"), NULL, NULL, 0, NULL, 0,
                               MF_READ_ANY_KIND);
    assert_close_rel(meta_d(ds, "rate_C_per_min"), 15.0, 0);
    assert_string_equal(mf_dataset_meta_string(ds, "exo"), "down");
    mf_dataset_free(ds);
    /* without the flag a container matfit has no fit for is refused */
    mf_error err = {0};
    ds = NULL;
    assert_int_equal(mf_dataset_open(real("tga/netzsch_example3.txt"), NULL, 0, &ds, &err),
                     MF_EINPUT);
    assert_non_null(strstr(err.msg, "no tga fit"));
}

/* ---- synthetic exports ------------------------------------------------ */

static uint64_t rng_state;
static double urand(void)
{
    rng_state = rng_state * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(rng_state >> 11) / 9007199254740992.0;
}

/* Appends s to buf in the encoding enc (0 UTF-8, 1 UTF-16LE, 2 Latin-1). */
static size_t put(char *buf, size_t o, const char *s, int enc)
{
    for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
        unsigned c = *p;
        if (c >= 0x80) { /* the only non-ASCII written: '°' (C2 B0) */
            p++;
            c = 0xB0;
        }
        if (enc == 1) {
            buf[o++] = (char)c;
            buf[o++] = 0;
        } else if (enc == 2 || c < 0x80) {
            buf[o++] = (char)c;
        } else {
            buf[o++] = (char)0xC2;
            buf[o++] = (char)0xB0;
        }
    }
    return o;
}

/* A generated file that did not read, kept for a look (its trial said). */
static void dump_failed(const char *path, const char *buf, size_t len)
{
    FILE *dump = fopen(path, "wb");
    if (dump) {
        fwrite(buf, 1, len, dump);
        fclose(dump);
    }
}

/* A DSC export of random layout: delimiter, decimal mark, unit spellings
 * (K or °C, min or s, W or mW), units in the names or in a row, encoding,
 * line ends; read back to the values written (to 1e-9 relative: the
 * numbers are printed with 12 digits). */
static void synthetic_layouts(void **state)
{
    (void)state;
    rng_state = 20261215;
    for (int trial = 0; trial < 200; trial++) {
        char delim = "\t;, "[(int)(urand() * 4)];
        char dec = delim != ',' && urand() < 0.5 ? ',' : '.';
        int kelvin = urand() < 0.5, minutes = urand() < 0.5, watts = urand() < 0.5;
        int units_row = urand() < 0.5 && delim != ' ', enc = (int)(urand() * 3);
        const char *eol = (const char *[]){"\n", "\r\n", "\r"}[(int)(urand() * 3)];
        size_t n = 60 + (size_t)(urand() * 200);
        double T0 = 20 + 30 * urand(), rate = 2 + 18 * urand(), mass = 2 + 10 * urand();
        char *buf = malloc(2 * 80 * n + 4096); /* UTF-16: two bytes a character */
        size_t o = 0;
        if (enc == 1) {
            buf[o++] = (char)0xFF;
            buf[o++] = (char)0xFE;
        }
        char line[512], d[2] = {delim, 0};
        /* blank-separated exports align their names with several blanks */
        const char *hd = delim == ' ' ? "   " : d;
        snprintf(line, sizeof line, "Sample: synthetic %d%s", trial, eol);
        o = put(buf, o, line, enc);
        snprintf(line, sizeof line, "Sample Mass: %.6f mg%s", mass, eol);
        if (dec == ',')
            for (char *p = line; *p; p++)
                if (*p == '.')
                    *p = ',';
        o = put(buf, o, line, enc);
        const char *tu = kelvin ? "K" : "\xC2\xB0" "C", *su = minutes ? "min" : "s",
                   *qu = watts ? "W" : "mW";
        if (units_row) {
            snprintf(line, sizeof line, "Time%sTemperature%sHeat Flow%s%s%s%s%s%s%s", hd, hd,
                     eol, su, hd, tu, hd, qu, eol);
        } else {
            int br = urand() < 0.5;
            snprintf(line, sizeof line, "Time %c%s%c%sTemperature %c%s%c%sHeat Flow %c%s%c%s",
                     br ? '[' : '(', su, br ? ']' : ')', hd, br ? '[' : '(', tu,
                     br ? ']' : ')', hd, br ? '[' : '(', qu, br ? ']' : ')', eol);
        }
        o = put(buf, o, line, enc);
        double *tt = malloc(n * sizeof *tt), *TT = malloc(n * sizeof *TT),
               *qq = malloc(n * sizeof *qq);
        for (size_t i = 0; i < n; i++) {
            tt[i] = (double)i * 0.5;
            TT[i] = T0 + rate / 60 * tt[i];
            qq[i] = -0.5 + 0.3 * sin((double)i / 9) + 0.01 * urand();
            snprintf(line, sizeof line, "%.12g%s%.12g%s%.12g%s", minutes ? tt[i] / 60 : tt[i],
                     d, kelvin ? TT[i] + 273.15 : TT[i], d, watts ? qq[i] / 1e3 : qq[i], eol);
            if (dec == ',')
                for (char *p = line; *p; p++)
                    if (*p == '.')
                        *p = ',';
            o = put(buf, o, line, enc);
        }
        mf_read_opts opt = {0};
        opt.kind = "dsc";
        /* "12,5" with three digits after a comma and nothing else could
         * group thousands: the test says which, as a user would */
        opt.decimal = dec;
        mf_dataset *ds = NULL;
        mf_error err = {0};
        int rc = mf_dataset_open_mem("synthetic", buf, o, &opt, 0, &ds, &err);
        if (rc != MF_OK) {
            print_error("trial %d (delim '%c', dec '%c', enc %d): %s\n", trial, delim, dec,
                        enc, err.msg);
            dump_failed("build/tests/synthetic_failed.txt", buf, o);
        }
        assert_int_equal(rc, MF_OK);
        assert_int_equal(mf_dataset_rows(ds), n);
        assert_close_rel(meta_d(ds, "mass_mg"), mass, 1e-6);
        const double *t = mf_dataset_column(ds, "time_s", &err);
        const double *T = mf_dataset_column(ds, "temperature_C", &err);
        const double *q = mf_dataset_column(ds, "heat_flow_mW", &err);
        for (size_t i = 0; i < n; i++) {
            assert_close_abs(t[i], tt[i], 1e-9 * (1 + tt[i]));
            assert_close_abs(T[i], TT[i], 1e-9 * 400);
            assert_close_abs(q[i], qq[i], 1e-9);
        }
        assert_close_rel(meta_d(ds, "rate_C_per_min"), rate, 1e-6);
        mf_dataset_free(ds);
        free(buf);
        free(tt);
        free(TT);
        free(qq);
    }
}

/* A number as an export writes it: dec the decimal mark, grouped by
 * thousands mark th (0: none) and quoted when the mark is the delimiter. */
static void number_text(char *o, size_t cap, double v, char dec, char th, char delim)
{
    char raw[64];
    snprintf(raw, sizeof raw, "%.9f", v);
    char *dot = strchr(raw, '.');
    size_t ip = dot ? (size_t)(dot - raw) : strlen(raw), sign = raw[0] == '-';
    size_t k = 0;
    int quote = th && th == delim;
    if (quote)
        o[k++] = '"';
    for (size_t i = 0; i < ip && k + 4 < cap; i++) {
        o[k++] = raw[i];
        size_t left = ip - i - 1;
        if (th && i >= sign && left > 0 && left % 3 == 0)
            o[k++] = th;
    }
    if (dot) {
        o[k++] = dec;
        for (const char *p = dot + 1; *p && k + 2 < cap; p++)
            o[k++] = *p;
    }
    if (quote)
        o[k++] = '"';
    o[k] = '\0';
}

/* Tensile exports of every layout issue "real files, round two" names, at
 * random: names with units, an MTS names row over a units row, a table with
 * no names row mapped by position, GBK names read with --encoding, a
 * contract-style preamble read with the options, a preamble of numbers
 * placed past by --header-line or --data-line; delimiters, decimal and
 * grouping marks (quoted "1,004.8" in comma-delimited files), force in N or
 * kN, a crosshead that runs negative, an extensometer's strain in mm/mm or
 * %.  Read back to the values written (the numbers carry 9 decimals). */
static void synthetic_tensile_layouts(void **state)
{
    (void)state;
    rng_state = 20261222;
    int seen[6] = {0};
    for (int trial = 0; trial < 240; trial++) {
        int layout = (int)(urand() * 6);
        seen[layout]++;
        char delim = ",;\t"[(int)(urand() * 3)];
        char dec = delim != ',' && urand() < 0.5 ? ',' : '.';
        char th = urand() < 0.5 ? (dec == '.' ? ',' : '.') : 0;
        int kn = urand() < 0.5, neg = urand() < 0.4, strain = (int)(urand() * 3);
        size_t n = 40 + (size_t)(urand() * 160);
        double Fmax = 200 + 3000 * urand(), xmax = 1 + 4 * urand();
        double L0 = round(25000 + 50000 * urand()) / 1000;
        char *buf = malloc(160 * (n + 200));
        size_t o = 0;
        char d[2] = {delim, 0};
        const char *su = strain == 2 ? "%" : "mm/mm";
        int gbk = layout == 3;
        /* the header (or none), with the preamble its layout has */
        if (layout == 4)
            o += (size_t)sprintf(buf + o, "# test = tensile\n# gauge_length_mm = %.3f\n"
                                 "# width_mm = 10\n# thickness_mm = 2\n# temperature_C = 23\n",
                                 L0);
        if (layout == 5)
            for (int i = 0; i < 70; i++) /* a settings table longer than 64 rows */
                o += (size_t)sprintf(buf + o, "%d%s%d%s%d\n", i, d, 2 * i, d, 3 * i);
        if (layout == 1) {
            o += (size_t)sprintf(buf + o, "_Time%s_Extension%s_Load%s%s\nsec%smm%s%s%s%s\n", d, d,
                                 strain ? d : "", strain ? "_Strain1" : "", d, d,
                                 kn ? "kN" : "N", strain ? d : "", strain ? su : "");
        } else if (layout == 3) {
            o += (size_t)sprintf(buf + o, "\xca\xb1\xbc\xe4 (s)%s\xce\xbb\xd2\xc6 (mm)%s\xc1\xa6 "
                                 "(%s)%s%s\n", d, d, kn ? "kN" : "N", strain ? d : "",
                                 strain == 1 ? "Strain 1 (mm/mm)" : strain ? "Strain (%)" : "");
        } else if (layout != 2) {
            const char *fn = urand() < 0.5 ? "Force" : "Load",
                       *xn = urand() < 0.5 ? "Extension" : "Crosshead";
            o += (size_t)sprintf(buf + o, "Time (s)%s%s (mm)%s%s (%s)%s%s\n", d, xn, d, fn,
                                 kn ? "kN" : "N", strain ? d : "",
                                 strain == 1 ? "Tensile strain (Strain 1) (mm/mm)"
                                 : strain    ? "Tensile strain (%)"
                                             : "");
        }
        size_t header = 0; /* the names row's line, for layout 5 */
        for (size_t i = 0; i < o; i++)
            header += buf[i] == '\n';
        double *F = malloc(n * sizeof *F), *X = malloc(n * sizeof *X), *E = malloc(n * sizeof *E);
        for (size_t i = 0; i < n; i++) {
            double u = (double)i / (double)(n - 1);
            X[i] = xmax * u;
            F[i] = Fmax * (u - 0.3 * u * u) + 0.5 * urand();
            E[i] = X[i] / L0;
            char a[64], b[64], c[64], e[64];
            number_text(a, sizeof a, 0.1 * (double)i, dec, 0, delim);
            number_text(b, sizeof b, neg ? -X[i] : X[i], dec, th, delim);
            number_text(c, sizeof c, kn ? F[i] / 1e3 : F[i], dec, th, delim);
            number_text(e, sizeof e, strain == 2 ? 100 * E[i] : E[i], dec, 0, delim);
            o += (size_t)sprintf(buf + o, "%s%s%s%s%s%s%s\n", a, d, b, d, c, strain ? d : "",
                                 strain ? e : "");
        }
        mf_read_opts opt = {0};
        const char *meta[5] = {NULL}, *map[4] = {NULL};
        char gl[64];
        snprintf(gl, sizeof gl, "gauge_length_mm=%.3f", L0);
        if (layout != 4) {
            opt.kind = "tensile";
            meta[0] = gl;
            meta[1] = "width_mm=10";
            meta[2] = "thickness_mm=2";
            meta[3] = "temperature_C=23";
            opt.meta = meta;
            opt.nmeta = 4;
        }
        opt.decimal = dec;
        opt.thousands = th;
        opt.delimiter = layout == 4 ? delim : 0; /* a contract-style file is told */
        char m3[64];
        if (layout == 2 || (gbk && urand() < 0.5)) { /* by position */
            map[0] = "time_s=#1";
            map[1] = "extension_mm=#2";
            snprintf(m3, sizeof m3, "force_N=#3%s", layout == 2 && kn ? "*1000" : "");
            map[2] = m3;
            map[3] = strain == 2 ? "strain=#4/100" : "strain=#4";
            opt.map = map;
            opt.nmap = strain ? 4 : 3;
        } else if (gbk) { /* by the decoded name */
            map[0] = "time_s=\xe6\x97\xb6\xe9\x97\xb4";
            map[1] = "extension_mm=\xe4\xbd\x8d\xe7\xa7\xbb";
            map[2] = "force_N=\xe5\x8a\x9b";
            opt.map = map;
            opt.nmap = 3;
        }
        if (gbk)
            opt.encoding = "GBK";
        if (layout == 5) {
            if (urand() < 0.5)
                opt.header_line = (long)header;
            else
                opt.data_line = (long)header + 1;
        }
        mf_dataset *ds = NULL;
        mf_error err = {0};
        int rc = mf_dataset_open_mem("layout", buf, o, &opt, 0, &ds, &err);
        if (rc != MF_OK) {
            print_error("trial %d (layout %d, delim '%c', dec '%c', th '%c', strain %d): %s\n",
                        trial, layout, delim, dec, th ? th : '0', strain, err.msg);
            dump_failed("build/tests/tensile_layout_failed.txt", buf, o);
        }
        assert_int_equal(rc, MF_OK);
        assert_int_equal(mf_dataset_rows(ds), n);
        assert_close_rel(meta_d(ds, "gauge_length_mm"), L0, 1e-9);
        const double *f = mf_dataset_column(ds, "force_N", &err);
        const double *x = mf_dataset_column(ds, "extension_mm", &err);
        assert_non_null(f);
        assert_non_null(x);
        const double *s = strain ? mf_dataset_column(ds, "strain", &err) : NULL;
        if (strain && !s)
            print_error("trial %d (layout %d, strain %d): %s\n", trial, layout, strain, err.msg);
        if (strain)
            assert_non_null(s);
        for (size_t i = 0; i < n; i++) {
            assert_close_abs(f[i], F[i], 1e-6);
            assert_close_abs(x[i], X[i], 1e-8); /* a negative crosshead flipped, said */
            if (s)
                assert_close_abs(s[i], E[i], 1e-8);
        }
        mf_dataset_free(ds);
        free(buf);
        free(F);
        free(X);
        free(E);
    }
    for (int l = 0; l < 6; l++)
        assert_true(seen[l] >= 20); /* every layout drawn */
}

/* The reader's number parser (its fast path, Clinger's, and strtod for
 * the rest) against the C library's strtod, bit for bit, on a randomised
 * corpus: doubles of every magnitude (normal and subnormal, random bits)
 * printed with 1 to 17 significant digits in %g, %e and %f forms, with and
 * without a sign; integers near 2^53 and powers of ten at the fast path's
 * edges (1e22, 1e23, 9007199254740993); a decimal comma through
 * mf_number_parse_dec; and what is not a number refused. */
static void number_parser_vs_strtod(void **state)
{
    (void)state;
    rng_state = 5348;
    char buf[128];
    size_t n = 0;
    for (int trial = 0; trial < 200000; trial++) {
        double v;
        uint64_t bits = 0;
        int how = trial % 5;
        if (how == 0) { /* random bits: every exponent, subnormals included */
            for (int k = 0; k < 4; k++)
                bits = bits << 16 | (uint64_t)(urand() * 65536);
            memcpy(&v, &bits, sizeof v);
            if (!isfinite(v))
                continue;
        } else if (how == 1) { /* a measurement's magnitude */
            v = (urand() - 0.5) * pow(10, -8 + 16 * urand());
        } else if (how == 2) { /* near 2^53 and the fast path's powers of ten */
            v = ldexp(1, 53) + (double)(long)(urand() * 64) - 32;
            v *= pow(10, (int)(urand() * 50) - 25);
        } else if (how == 4) { /* a short significand past 1e22: the extended fast path */
            v = (double)(long)(urand() * 1e6) * pow(10, 23 + (int)(urand() * 16));
        } else { /* short decimals, as instruments write them */
            v = round((urand() - 0.5) * 2e6) / pow(10, (int)(urand() * 7));
        }
        int digits = 1 + (int)(urand() * 17);
        switch ((int)(urand() * 3)) {
        case 0: snprintf(buf, sizeof buf, "%.*g", digits, v); break;
        case 1: snprintf(buf, sizeof buf, "%.*e", digits - 1, v); break;
        default:
            if (fabs(v) > 1e20 || (fabs(v) < 1e-6 && v != 0))
                snprintf(buf, sizeof buf, "%.*g", digits, v);
            else
                snprintf(buf, sizeof buf, "%.*f", digits % 10, v);
        }
        if (urand() < 0.1 && buf[0] != '-') { /* an explicit plus */
            memmove(buf + 1, buf, strlen(buf) + 1);
            buf[0] = '+';
        }
        double want = strtod(buf, NULL), got = NAN;
        int rc = mf_number_parse(buf, strlen(buf), &got);
        if (!isfinite(want)) { /* rounded past the largest double: flagged */
            assert_int_equal(rc, -2);
            continue;
        }
        if (rc != 0 || memcmp(&want, &got, sizeof want) != 0)
            print_error("'%s': strtod %.17g, the reader %.17g (rc %d)\n", buf, want, got, rc);
        assert_int_equal(rc, 0);
        assert_memory_equal(&want, &got, sizeof want);
        /* the same with a decimal comma */
        char *dot = strchr(buf, '.');
        if (dot) {
            *dot = ',';
            double gc = NAN;
            assert_int_equal(mf_number_parse_dec(buf, strlen(buf), ',', &gc), 0);
            assert_memory_equal(&want, &gc, sizeof want);
        }
        n++;
    }
    assert_true(n > 190000);
    /* the edges, one by one */
    static const char *const edge[] = {"9007199254740993", "9007199254740992", "1e22",
                                       "1e23", "8.98846567431158e307", "4.9e-324",
                                       "2.2250738585072011e-308", "-0", "0.1", "1e-400",
                                       "123456789012345678901234567890", ".5", "5.",
                                       "123e25", "9e37", "-9007199254740992e15",
                                       "900719925474099e23", "0e-99999", "1e38"};
    for (size_t k = 0; k < sizeof edge / sizeof edge[0]; k++) {
        double want = strtod(edge[k], NULL), got = NAN;
        assert_int_equal(mf_number_parse(edge[k], strlen(edge[k]), &got), 0);
        assert_memory_equal(&want, &got, sizeof want);
    }
    /* not numbers: refused, never read as strtod's prefix or its words */
    static const char *const bad[] = {"", "-", "1e", "1e+", "1.2.3", "0x1p3", "inf", "nan",
                                      "1,5", "12 34", "--1", "1d5"};
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        double got;
        assert_int_not_equal(mf_number_parse(bad[k], strlen(bad[k]), &got), 0);
    }
    double big;
    assert_int_equal(mf_number_parse("1e999", 5, &big), -2); /* not finite: said so */
}

/* A large contract file is read piece by piece (256 KB at a time, never
 * whole in memory): rows straddling the pieces, blank lines among the rows
 * (each row's line still its own), CRLF ends, spaces around fields, quoted
 * rows, numbers of every form; the values are strtod's, the hash the
 * file's.  A Latin-1 byte on the last line makes it read whole (converted,
 * said), with the same values. */
static void reader_in_pieces(void **state)
{
    (void)state;
    char path[] = "/tmp/matfit-pieces-XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    FILE *fp = fdopen(fd, "w");
    assert_non_null(fp);
    rng_state = 771;
    size_t n = 60000, line = 5;
    double *T = malloc(n * sizeof *T), *F = malloc(n * sizeof *F);
    long *L = malloc(n * sizeof *L);
    assert_true(T && F && L);
    fprintf(fp, "# test = dsc\n# mass_mg = 5\n# rate_C_per_min = 10\ntime_s,temperature_C,heat_flow_mW,note\n");
    for (size_t i = 0; i < n; i++) {
        char a[64], b[64];
        T[i] = 30 + 100.0 * (double)i / (double)n;
        snprintf(a, sizeof a, "%.*f", 1 + (int)(urand() * 6), T[i]);
        double q = (urand() - 0.5) * pow(10, -3 + 6 * urand());
        snprintf(b, sizeof b, urand() < 0.3 ? "%.17g" : urand() < 0.5 ? "%.6e" : "%.5f", q);
        T[i] = strtod(a, NULL);
        F[i] = strtod(b, NULL);
        if (urand() < 0.001) { /* a blank line among the rows */
            fputs(urand() < 0.5 ? "\n" : " \r\n", fp);
            line++;
        }
        double u = urand();
        if (u < 0.01)
            fprintf(fp, "%zu,\"%s\",%s,\"x, y\"\n", i, a, b); /* libcsv's path */
        else if (u < 0.05)
            fprintf(fp, " %zu ,\t%s , %s,plain\r\n", i, a, b);
        else
            fprintf(fp, "%zu,%s,%s,\n", i, a, b);
        L[i] = (long)line++;
    }
    long end_at = ftell(fp);
    assert_int_equal(fclose(fp), 0);
    for (int latin = 0; latin < 2; latin++) {
        if (latin) { /* a degree sign in Latin-1 in the last row's note */
            fp = fopen(path, "r+");
            assert_non_null(fp);
            fseek(fp, end_at - 1, SEEK_SET);
            fputs("\xb0\n", fp);
            fclose(fp);
        }
        mf_read_opts o = {0};
        mf_dataset *ds = NULL;
        mf_error err = {0};
        int rc = mf_dataset_open(path, &o, MF_READ_SHA256, &ds, &err);
        if (rc != MF_OK)
            print_error("%s\n", err.msg);
        assert_int_equal(rc, MF_OK);
        assert_string_equal(mf_dataset_source(ds)->encoding, latin ? "Latin-1/CP1252" : "UTF-8");
        char got[65], want[65];
        assert_int_equal(mf_dataset_sha256(ds, got, &err), MF_OK);
        assert_int_equal(mf_sha256_file(path, want, &err), MF_OK);
        assert_string_equal(got, want);
        /* the kind's last heating: every row here */
        assert_int_equal(mf_dataset_rows(ds), n);
        const double *t = mf_dataset_column(ds, "temperature_C", NULL);
        const double *f = mf_dataset_column(ds, "heat_flow_mW", NULL);
        for (size_t i = 0; i < n; i++) {
            if (t[i] != T[i] || f[i] != F[i] || mf_dataset_row_line(ds, i) != L[i])
                print_error("row %zu: %.17g %.17g line %ld, expected %.17g %.17g line %ld\n", i,
                            t[i], f[i], mf_dataset_row_line(ds, i), T[i], F[i], L[i]);
            assert_memory_equal(&t[i], &T[i], sizeof *t);
            assert_memory_equal(&f[i], &F[i], sizeof *f);
            assert_int_equal(mf_dataset_row_line(ds, i), L[i]);
        }
        mf_dataset_free(ds);
    }
    /* a bad value far into the file: named by its line, as whole */
    fp = fopen(path, "a");
    assert_non_null(fp);
    fprintf(fp, "%zu,131,12x5,\n", n);
    fclose(fp);
    mf_dataset *ds = NULL;
    mf_error err = {0};
    assert_int_equal(mf_dataset_open(path, NULL, 0, &ds, &err), MF_EINPUT);
    char at[64];
    snprintf(at, sizeof at, ":%zu: column 3", line);
    if (!strstr(err.msg, at))
        print_error("'%s' lacks '%s'\n", err.msg, at);
    assert_non_null(strstr(err.msg, at));
    unlink(path);
    free(T);
    free(F);
    free(L);
}

/* A comma that may group thousands, with nothing to tell: an error that
 * names the option that decides. */
static void ambiguous_decimal(void **state)
{
    (void)state;
    const char *txt = "Temperature (C);Heat Flow (mW)\n1,250;2,500\n1,375;2,625\n"
                      "1,500;2,750\n";
    mf_read_opts o = {0};
    o.kind = "dsc";
    mf_dataset *ds = NULL;
    mf_error err = {0};
    assert_int_equal(mf_dataset_open_mem("amb.txt", txt, strlen(txt), &o, 0, &ds, &err),
                     MF_EINPUT);
    assert_non_null(strstr(err.msg, "--decimal"));
    assert_non_null(strstr(err.msg, "amb.txt:2"));
}

/* An unrecognised file names the formats tried and the options. */
static void unrecognised(void **state)
{
    (void)state;
    const char *txt = "just some words\nand more words\n";
    mf_dataset *ds = NULL;
    mf_error err = {0};
    assert_int_equal(mf_dataset_open_mem("words.txt", txt, strlen(txt), NULL, 0, &ds, &err),
                     MF_EINPUT);
    assert_non_null(strstr(err.msg, "words.txt"));
    assert_non_null(strstr(err.msg, "NETZSCH"));
    assert_non_null(strstr(err.msg, "--map"));
    /* a recognised format, broken: the line is named */
    const char *ta = "Instrument\tDSC Q2000\nModule\tDSC\nSig1\tTime (min)\nSig2\t"
                     "Temperature (\xC2\xB0" "C)\nSig3\tHeat Flow (mW)\nStartOfData\n"
                     "0.1\t25.0\t-1.0\n0.2\t25.1\n";
    assert_int_equal(mf_dataset_open_mem("ta.txt", ta, strlen(ta), NULL, 0, &ds, &err),
                     MF_EINPUT);
    assert_non_null(strstr(err.msg, "ta.txt:8:"));
}

/* Heat–cool–heat with random rates, holds and ramp-start jitter: three
 * ramps found (with the holds between them), the last heating read by
 * default, a cooling segment when asked; the rows a heating scan at the
 * scale of its trend despite jitter of 1e-5–1e-3 °C at its start. */
static void segments_heat_cool_heat(void **state)
{
    (void)state;
    rng_state = 7;
    for (int trial = 0; trial < 40; trial++) {
        double r1 = 2 + 18 * urand(), r2 = 2 + 18 * urand(), dt = 0.5 + urand();
        double Tlo = 20 + 10 * urand(), Thi = 150 + 50 * urand(), jit = pow(10, -5 + 2 * urand());
        size_t cap = 40000, n = 0;
        double *T = malloc(cap * sizeof *T);
        size_t hold = 20 + (size_t)(urand() * 40);
        double Tc = Tlo;
        for (int leg = 0; leg < 4; leg++) { /* hold-heat, cool, hold-heat, hold */
            if (leg != 1) { /* hold with jitter, then a ramp */
                for (size_t k = 0; k < hold; k++)
                    T[n++] = Tc + jit * (urand() - 0.5);
                if (leg == 3)
                    break;
                double r = (leg == 0 ? r1 : r2) / 60 * dt;
                while (Tc < Thi && n < cap)
                    T[n++] = (Tc += r) + 0.002 * (urand() - 0.5);
            } else {
                double r = r1 / 60 * dt;
                while (Tc > Tlo && n < cap)
                    T[n++] = (Tc -= r) + 0.002 * (urand() - 0.5);
            }
        }
        char *buf = malloc(n * 64 + 256);
        size_t o = (size_t)sprintf(buf, "# test = dsc\n# mass_mg = 5\n# rate_C_per_min = %.4f\n"
                                        "time_s,temperature_C,heat_flow_mW\n", r2);
        for (size_t i = 0; i < n; i++)
            o += (size_t)sprintf(buf + o, "%.3f,%.6f,%.6f\n", (double)i * dt, T[i],
                                 -0.2 + 0.01 * urand());
        mf_dataset *ds = NULL;
        mf_error err = {0};
        assert_int_equal(mf_dataset_open_mem("hch.csv", buf, o, NULL, 0, &ds, &err), MF_OK);
        const mf_source *s = mf_dataset_source(ds);
        size_t heat = 0, cool = 0;
        for (size_t k = 0; k < s->nsegments; k++) {
            heat += strcmp(s->segments[k].type, "heating") == 0;
            cool += strcmp(s->segments[k].type, "cooling") == 0;
        }
        if (heat != 2 || cool != 1)
            for (size_t k = 0; k < s->nsegments; k++)
                print_error("trial %d: segment %zu %s lines %ld-%ld %g -> %g\n", trial, k + 1,
                            s->segments[k].type, s->segments[k].first_line,
                            s->segments[k].last_line, s->segments[k].from, s->segments[k].to);
        assert_int_equal(heat, 2);
        assert_int_equal(cool, 1);
        assert_string_equal(s->segments[s->segment_used].type, "heating");
        const double *TT = mf_dataset_column(ds, "temperature_C", &err);
        assert_true(TT[0] < Tlo + 3);
        assert_true(TT[mf_dataset_rows(ds) - 1] > Thi - 3);
        assert_int_equal(mf_dataset_check_rising(ds, "temperature_C", TT, "a heating scan",
                                                 &err),
                         MF_OK);
        mf_dataset_free(ds);
        /* the cooling, when chosen: read from low to high temperature */
        mf_read_opts opt = {0};
        opt.segment = "cooling";
        assert_int_equal(mf_dataset_open_mem("hch.csv", buf, o, &opt, 0, &ds, &err), MF_OK);
        TT = mf_dataset_column(ds, "temperature_C", &err);
        assert_true(TT[0] < TT[mf_dataset_rows(ds) - 1]);
        mf_dataset_free(ds);
        /* all rows: a real reversal is refused, at its line */
        opt.segment = "all";
        assert_int_equal(mf_dataset_open_mem("hch.csv", buf, o, &opt, 0, &ds, &err), MF_OK);
        TT = mf_dataset_column(ds, "temperature_C", &err);
        assert_int_equal(mf_dataset_check_rising(ds, "temperature_C", TT, "a heating scan",
                                                 &err),
                         MF_EINPUT);
        assert_non_null(strstr(err.msg, "reverse"));
        mf_dataset_free(ds);
        free(buf);
        free(T);
    }
}

/* A TA Universal Analysis DSC export as a DOS machine writes it: CP437
 * degree signs (0xF8), "Exotherm Down", marker rows between segments;
 * randomised mass, rate and signal. */
static void ta_dsc_cp437(void **state)
{
    (void)state;
    rng_state = 437;
    for (int trial = 0; trial < 20; trial++) {
        double mass = 2 + 10 * urand(), rate = 2 + 18 * urand();
        char *buf = malloc(200000);
        size_t o = (size_t)sprintf(buf,
                                   "Instrument\tDSC Q2000 V24.11\r\nModule\tDSC Standard Cell RC\r\n"
                                   "Sample\tpla %d\r\nSize\t%.4f\tmg\r\nExotherm Down\r\n"
                                   "OrgMethod\t1: Ramp %.2f \xf8" "C/min to 200.00 \xf8" "C\r\n"
                                   "Nsig\t3\r\nSig1\tTime (min)\r\nSig2\tTemperature (\xf8" "C)\r\n"
                                   "Sig3\tHeat Flow (mW)\r\nStartOfData\r\n-3.0\t1.0\t0\r\n",
                                   trial, mass, rate);
        for (int i = 0; i < 300; i++) {
            if (i == 150)
                o += (size_t)sprintf(buf + o, "-2.0\t1.0\t0\r\n");
            o += (size_t)sprintf(buf + o, "%.6f\t%.4f\t%.5f\r\n", i / 60.0, 25 + rate * i / 60.0,
                                 -1 - 0.002 * i + 0.01 * urand());
        }
        o += (size_t)sprintf(buf + o, "-1.0\t1.0\t0\r\n");
        mf_dataset *ds = NULL;
        mf_error err = {0};
        int rc = mf_dataset_open_mem("ta.txt", buf, o, NULL, MF_READ_LENIENT, &ds, &err);
        if (rc)
            print_error("%s\n", err.msg);
        assert_int_equal(rc, MF_OK);
        const mf_source *s = mf_dataset_source(ds);
        assert_non_null(strstr(s->encoding, "CP437"));
        assert_string_equal(mf_dataset_kind(ds), "dsc");
        assert_string_equal(mf_dataset_meta_string(ds, "exo"), "down");
        assert_close_rel(meta_d(ds, "mass_mg"), mass, 1e-4);
        assert_close_rel(meta_d(ds, "rate_C_per_min"), rate, 1e-3);
        assert_non_null(strstr(s->note, "3 marker rows"));
        /* the two marked blocks are one heating each: the last is read */
        assert_int_equal(s->nsegments, 2);
        assert_int_equal(mf_dataset_rows(ds), 150);
        const double *T = mf_dataset_column(ds, "temperature_C", &err);
        assert_close_abs(T[0], 25 + rate * 150 / 60.0, 1e-3);
        mf_dataset_free(ds);
        free(buf);
    }
}

/* A sidecar supplies what an export lacks; the command line overrides it. */
static void sidecar(void **state)
{
    (void)state;
    char dir[] = "/tmp/mf_sidecar_XXXXXX";
    assert_non_null(mkdtemp(dir));
    char f[600], m[640];
    snprintf(f, sizeof f, "%s/run.txt", dir);
    snprintf(m, sizeof m, "%s/run.txt.meta", dir);
    FILE *fp = fopen(f, "w");
    fprintf(fp, "t;T;P\n");
    for (int i = 0; i < 100; i++)
        fprintf(fp, "%d;%g;%g\n", i, 20 + 0.1 * i, -1.0 - 0.001 * i);
    fclose(fp);
    fp = fopen(m, "w");
    fprintf(fp, "# a sidecar\nkind = dsc\nmass_mg = 7.5\nrate_C_per_min = 6\n"
                "map temperature_C = T\nmap heat_flow_mW = P*1000\nmap time_s = t\n");
    fclose(fp);
    mf_dataset *ds = NULL;
    mf_error err = {0};
    int rc = mf_dataset_open(f, NULL, 0, &ds, &err);
    if (rc)
        print_error("%s\n", err.msg);
    assert_int_equal(rc, MF_OK);
    assert_string_equal(mf_dataset_kind(ds), "dsc");
    assert_close_rel(meta_d(ds, "mass_mg"), 7.5, 0);
    const double *q = mf_dataset_column(ds, "heat_flow_mW", &err);
    assert_close_rel(q[0], -1000, 1e-12);
    assert_non_null(mf_dataset_source(ds)->sidecar);
    mf_dataset_free(ds);
    const char *meta[] = {"mass_mg=8"};
    mf_read_opts o = {0};
    o.meta = meta;
    o.nmeta = 1;
    assert_int_equal(mf_dataset_open(f, &o, 0, &ds, &err), MF_OK);
    assert_close_rel(meta_d(ds, "mass_mg"), 8, 0);
    mf_dataset_free(ds);
    o.no_sidecar = 1;
    assert_int_equal(mf_dataset_open(f, &o, 0, &ds, &err), MF_EINPUT);
    remove(f);
    remove(m);
    rmdir(dir);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(zwick_film),        cmocka_unit_test(mts_cylinder),
        cmocka_unit_test(instron_cyclic),    cmocka_unit_test(dil_steel),
        cmocka_unit_test(dil_zircaloy),      cmocka_unit_test(setaram_p85),
        cmocka_unit_test(ta_nano_decanoic),  cmocka_unit_test(setaram_calisto),
        cmocka_unit_test(ecoflex),           cmocka_unit_test(bridge_tcr),
        cmocka_unit_test(tga_containers),    cmocka_unit_test(synthetic_layouts),
        cmocka_unit_test(ambiguous_decimal), cmocka_unit_test(unrecognised),
        cmocka_unit_test(segments_heat_cool_heat), cmocka_unit_test(sidecar),
        cmocka_unit_test(ta_dsc_cp437), cmocka_unit_test(synthetic_tensile_layouts),
        cmocka_unit_test(number_parser_vs_strtod), cmocka_unit_test(reader_in_pieces),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
