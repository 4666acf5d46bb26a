/* matfit predict heating|bending|lock: the actuator model on a parameter
 * file. */
#include "cli.h"

#include <assert.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "matfit/actuator.h"
#include "matfit/constants.h"
#include "matfit/atomic.h"
#include "matfit/calibrate.h"
#include "matfit/predict.h"
#include "matfit/report_actuator.h"
#include "matfit/report.h"

const char cmd_predict_usage[] =
    "Usage: matfit predict heating|bending|lock|transient --params FILE [OPTIONS]\n"
    "Run the bundled actuator model (docs/ACTUATOR.md) on a parameter file.\n"
    "\n"
    "heating: the hinge's temperature history under a drive, its steady\n"
    "  state and current, the time to reach Tg and the cooling time back to\n"
    "  within 1 K of ambient; encapsulated in silicone, or a bare sample.\n"
    "  --voltage V | --current A   the drive (default --voltage 12)\n"
    "  --on S                      seconds the drive is on (default 180)\n"
    "  --duration S, --dt S        length and step of the history (1200, 0.5)\n"
    "  --stop-at-tg                switch off when the hinge reaches Tg\n"
    "  --sample LxWxT              a bare sample in mm (e.g. 10x10x2)\n"
    "  --sweep thickness=A:B:S     cooling time from Tg against the sample\n"
    "                              thickness (the paper's Figure 11)\n"
    "bending: joint angles and tip pose per pressure and activated hinges.\n"
    "  --pressure P,P,...          pressures (default 4,8,12,16,18,20,24)\n"
    "  --unit psi|kPa              of the pressures (default psi)\n"
    "  --active SET,SET,...        hinge sets as digits, or none (default\n"
    "                              1,2,3,123)\n"
    "  --nonlinear                 the silicone's Ogden section balance\n"
    "  --hinge-temperature T       instead of the heating model at --voltage\n"
    "  --compare FILE              a bending recording to compare with\n"
    "lock: cooled under pressure, then pressure off: retained angles and the\n"
    "  largest tip payload before a hinge turns by --tolerance degrees.\n"
    "  --pressure P --active SET   one of each (default 24 psi, 123)\n"
    "  --tolerance DEG             (default 1)\n"
    "  --object MM                 the held object's diameter: it drops when the\n"
    "                              tip moves by its radius (default: none stated)\n"
    "  --state passive|active      the payload's state: locked, pressure off\n"
    "                              (default), or pressure on, hinges heated\n"
    "transient: the activation and locking protocol as one run: the pressure\n"
    "  held, the drive on, cooling, the release; per step the current, the\n"
    "  heated hinges' temperature and E, the pressure and the joints.\n"
    "  --pressure P --active SET   one of each (default 24 psi, 123)\n"
    "  --voltage V | --current A, --on S   the drive (default 12 V for 180 s)\n"
    "  --release S                 the pressure off (default 600 s)\n"
    "  --duration S, --dt S        (default 900 s, 1 s)\n"
    "  Intervals for every step's values too (heating's history as well).\n"
    "Uncertainty: every output's 95 % interval from the parameter file's\n"
    "  covariances and standard errors (JSON: <key>_ci95; text: the interval\n"
    "  after the value; docs/ACTUATOR.md):\n"
    "  --uncertainty linear|mc|none  linearisation (default), Monte Carlo, none\n"
    "  --draws N --seed S            Monte Carlo draws (1000) and seed (1)\n"
    "Common: --params FILE (required), --geometry FILE, --csv, --json,\n"
    "--figure FILE.svg (heating, transient: the history; bending: joint 1\n"
    "against the pressure per hinge set with its 95 % band; written\n"
    "atomically, as a self-contained SVG),\n"
    "  -o FILE, -h.\n"
    "An option the model does not use is refused (exit 2), as are options\n"
    "that contradict each other; --voltage and --current heat the hinges of\n"
    "bending and lock as they do heating's. Where E or the resistivity is\n"
    "evaluated beyond the range it was fitted on, a warning says so (stderr\n"
    "and the JSON's \"warnings\"), as matfit eval does. A hinge past the CPLA's\n"
    "melting onset or the silicone's service limit is a failure of the design\n"
    "(\"failure\" in the warnings; --strict exits 1 on it); a current above the\n"
    "thermal runaway's is refused, naming it.\n";

struct predict_cli {
    mf_predict_options o;      /* the library's, set by its option names */
    const char *params, *geometry, *figure;
    int csv;
    const struct option *longopts;
};

static int popt(int opt, const char *arg, void *ctx)
{
    struct predict_cli *c = ctx;
    switch (opt) {
    case 'P': c->params = arg; return CLI_OK;
    case 'G': c->geometry = arg; return CLI_OK;
    case 'c': c->csv = 1; return CLI_OK;
    case 'F': c->figure = arg; return CLI_OK;
    default:
        for (const struct option *o = c->longopts; o->name; o++)
            if (o->val == opt) {
                mf_error err = {0};
                if (mf_predict_set(&c->o, o->name, arg, &err) != MF_OK)
                    return cli_usage("predict", "%s", err.msg);
                return CLI_OK;
            }
        return CLI_USAGE;
    }
}

/* " +/- h" (half the 95 % interval the library put beside key), or "". */
static const char *pm(json_t *obj, const char *key, size_t i, char *buf, size_t n)
{
    char k[64];
    snprintf(k, sizeof k, "%s_ci95", key);
    json_t *ci = json_object_get(obj, k);
    if (json_is_array(ci) && json_is_array(json_array_get(ci, 0)))
        ci = json_array_get(ci, i); /* one pair per joint */
    buf[0] = '\0';
    if (json_is_array(ci) && json_array_size(ci) == 2)
        snprintf(buf, n, " +/- %.2g", 0.5 * (json_number_value(json_array_get(ci, 1)) -
                                            json_number_value(json_array_get(ci, 0))));
    return buf;
}

/* A history as CSV: a column per series, and beside each that carries
 * its interval (<key>_ci95, one pair per step) its bounds, <key>_lo and
 * <key>_hi (empty where undefined). */
static void csv_history(FILE *fp, json_t *d, const char *const *cols, size_t nc)
{
    json_t *ci[16];
    assert(nc <= sizeof ci / sizeof ci[0]);
    size_t n = json_array_size(json_object_get(d, cols[0]));
    for (size_t c = 0; c < nc; c++) {
        char k[64];
        snprintf(k, sizeof k, "%s_ci95", cols[c]);
        ci[c] = json_object_get(d, k);
        fprintf(fp, "%s%s", c ? "," : "", cols[c]);
        if (json_is_array(ci[c]))
            fprintf(fp, ",%s_lo,%s_hi", cols[c], cols[c]);
    }
    fputc('\n', fp);
    for (size_t k = 0; k < n; k++)
        for (size_t c = 0; c < nc; c++) {
            fprintf(fp, "%s%.6g", c ? "," : "",
                    json_number_value(json_array_get(json_object_get(d, cols[c]), k)));
            if (json_is_array(ci[c])) {
                json_t *pr = json_array_get(ci[c], k);
                if (json_array_size(pr) == 2)
                    fprintf(fp, ",%.6g,%.6g", json_number_value(json_array_get(pr, 0)),
                            json_number_value(json_array_get(pr, 1)));
                else
                    fputs(",,", fp);
            }
            if (c + 1 == nc)
                fputc('\n', fp);
        }
}

/* The heating history or the thickness sweep, as text or CSV, from the
 * library's document. */
static void heating_text(const mf_predict_options *o, const mf_materials *m,
                         const mf_actuator *a, json_t *d, FILE *fp, int csv)
{
    size_t k;
    json_t *row;
    if (o->sweep) {
        if (csv)
            fprintf(fp, "thickness_mm,cooling_time_s\n");
        else
            fprintf(fp, "Cooling from Tg = %.1f degC to %.1f degC (+1 K), bare %gx%g mm "
                        "sample:\n",
                    m->tg_C, a->ambient_C + 1, o->bare ? o->sample_mm[0] : 10,
                    o->bare ? o->sample_mm[1] : 10);
        json_array_foreach(json_object_get(d, "rows"), k, row)
        {
            double t = json_number_value(json_object_get(row, "thickness_mm"));
            json_t *ct = json_object_get(row, "cooling_time_s");
            double c = json_is_number(ct) ? json_number_value(ct) : NAN;
            char b[48];
            if (csv)
                fprintf(fp, "%g,%.4g\n", t, c);
            else
                fprintf(fp, "    thickness %5.2f mm: %7.1f s%s\n", t, c,
                        pm(row, "cooling_time_s", 0, b, sizeof b));
        }
        return;
    }
#define NUM(key) (json_is_number(json_object_get(d, key)) ? json_number_value(json_object_get(d, key)) : NAN)
    if (csv) {
        static const char *const cols[] = {"time_s", "temperature_C", "silicone_C",
                                           "current_A"};
        csv_history(fp, d, cols, sizeof cols / sizeof cols[0]);
        return;
    }
    mf_hinge_geom g;
    mf_hinge_of_actuator(a, &g);
    if (o->bare)
        g = (mf_hinge_geom){o->sample_mm[0], o->sample_mm[1], o->sample_mm[2], 0};
    int volt = o->ho.drive == MF_DRIVE_VOLTAGE;
    fprintf(fp, "Hinge heating (%s, %gx%gx%g mm), %s %g %s for %g s, ambient %g degC\n",
            g.encapsulated ? "encapsulated in silicone" : "bare sample", g.L_mm, g.W_mm,
            g.t_mm, volt ? "constant voltage" : "constant current", o->ho.value,
            volt ? "V" : "A", o->ho.t_on, a->ambient_C);
    double P = NUM("steady_power_W"), Iss = NUM("steady_current_A");
    char b1[48], b2[48], b3[48];
    fprintf(fp, "    steady state %.2f%s degC at %.4g%s A (%.3g%s W, R %.1f ohm)\n",
            NUM("steady_C"), pm(d, "steady_C", 0, b1, sizeof b1), Iss,
            pm(d, "steady_current_A", 0, b2, sizeof b2), P,
            pm(d, "steady_power_W", 0, b3, sizeof b3), NUM("steady_resistance_ohm"));
    if (g.encapsulated)
        fprintf(fp, "    the encapsulation's surface over it (an IR thermometer's reading): "
                    "%.1f%s degC\n",
                NUM("surface_C"), pm(d, "surface_C", 0, b1, sizeof b1));
    if (isfinite(NUM("time_to_tg_s")))
        fprintf(fp, "    time to reach Tg = %.1f degC: %.1f%s s\n", m->tg_C, NUM("time_to_tg_s"),
                pm(d, "time_to_tg_s", 0, b1, sizeof b1));
    else
        fprintf(fp, "    Tg = %.1f degC is not reached\n", m->tg_C);
    if (isfinite(NUM("cooling_time_s")))
        fprintf(fp, "    cooling to within 1 K of ambient after switch-off: %.1f%s s\n",
                NUM("cooling_time_s"), pm(d, "cooling_time_s", 0, b1, sizeof b1));
    else if (isfinite(NUM("time_to_tg_s")))
        fprintf(fp, "    not back within 1 K of ambient by t = %g s (--duration)\n",
                o->ho.t_end);
    json_t *net = json_object_get(d, "network");
    fprintf(fp, "    network: C1 %.3g J/K, C2 %.3g J/K, G12 %.3g W/K, H1 %.3g W/K, H2 %.3g W/K\n",
            json_number_value(json_object_get(net, "C1_J_per_K")),
            json_number_value(json_object_get(net, "C2_J_per_K")),
            json_number_value(json_object_get(net, "G12_W_per_K")),
            json_number_value(json_object_get(net, "H1_W_per_K")),
            json_number_value(json_object_get(net, "H2_W_per_K")));
#undef NUM
}

static void bending_text(const mf_predict_options *o, const mf_actuator *a, json_t *d,
                         FILE *fp, int csv)
{
    if (csv)
        fprintf(fp, "pressure_psi,active,joint1_deg,joint2_deg,joint3_deg,tip_x_mm,"
                    "tip_y_mm,tip_angle_deg\n");
    else
        fprintf(fp, "Bending (%s silicone; activated hinges at %.1f degC, the others at "
                    "%.1f degC)\n    %8s %6s %8s%-12s %8s%-12s %8s%-12s   %s\n",
                o->bo.nonlinear ? "Ogden" : "linearised",
                json_number_value(json_object_get(d, "hinge_temperature_C")), a->ambient_C,
                o->unit_Pa == 1000 ? "kPa" : "psi", "active", "joint1", "", "joint2", "",
                "joint3", "", "tip x, y (mm), angle (deg)");
    size_t k;
    json_t *row;
    json_array_foreach(json_object_get(d, "rows"), k, row)
    {
        json_t *j = json_object_get(row, "joint_deg");
        double psi = json_number_value(json_object_get(row, "pressure_psi"));
        const char *an = json_string_value(json_object_get(row, "active"));
        double j0 = json_number_value(json_array_get(j, 0)),
               j1 = json_number_value(json_array_get(j, 1)),
               j2 = json_number_value(json_array_get(j, 2));
        double tx = json_number_value(json_object_get(row, "tip_x_mm")),
               ty = json_number_value(json_object_get(row, "tip_y_mm")),
               ta = json_number_value(json_object_get(row, "tip_angle_deg"));
        if (csv)
            fprintf(fp, "%g,%s,%.4g,%.4g,%.4g,%.4g,%.4g,%.4g\n", psi, an, j0, j1, j2, tx, ty,
                    ta);
        else {
            char b[3][48];
            fprintf(fp, "    %8g %6s %8.2f%-12s %8.2f%-12s %8.2f%-12s   %.1f, %.1f, %.1f\n",
                    o->pressure[k % o->np], an, j0, pm(row, "joint_deg", 0, b[0], 48), j1,
                    pm(row, "joint_deg", 1, b[1], 48), j2, pm(row, "joint_deg", 2, b[2], 48),
                    tx, ty, ta);
        }
    }
}

/* The protocol in time: CSV per step, or what it reached and ended at. */
static void transient_text(json_t *d, FILE *fp, int csv)
{
    static const char *const cols[] = {"time_s",       "current_A",  "hinge_C",
                                       "E_hinge_Pa",   "pressure_psi", "joint1_deg",
                                       "joint2_deg",   "joint3_deg"};
    size_t nc = sizeof cols / sizeof cols[0], n = json_array_size(json_object_get(d, "time_s"));
    if (csv) {
        csv_history(fp, d, cols, nc);
        return;
    }
    json_t *p = json_object_get(d, "protocol");
    json_t *L = json_object_get(d, "locked_joint_deg");
    double jmax[3] = {0, 0, 0};
    for (int j = 0; j < 3; j++)
        for (size_t k = 0; k < n; k++)
            jmax[j] = fmax(jmax[j], json_number_value(json_array_get(
                                        json_object_get(d, cols[5 + j]), k)));
    fprintf(fp, "Protocol: %g psi held to %g s, hinges %s heated at %g %s for %g s\n",
            json_number_value(json_object_get(p, "pressure_psi")),
            json_number_value(json_object_get(p, "release_s")),
            json_string_value(json_object_get(p, "active")),
            json_number_value(json_object_get(p, "drive_value")),
            strcmp(json_string_value(json_object_get(p, "drive")), "voltage") ? "A" : "V",
            json_number_value(json_object_get(p, "on_s")));
    char b[5][48];
    fprintf(fp, "    hinge up to %.1f%s degC (Tg reached at %.1f%s s); joints up to %.2f %.2f "
                "%.2f deg under the pressure\n    after the release, at %g s: %.2f%s %.2f%s "
                "%.2f%s deg\n",
            json_number_value(json_object_get(d, "max_hinge_C")),
            pm(d, "max_hinge_C", 0, b[0], sizeof b[0]),
            json_number_value(json_object_get(d, "time_to_tg_s")),
            pm(d, "time_to_tg_s", 0, b[1], sizeof b[1]), jmax[0], jmax[1], jmax[2],
            json_number_value(json_array_get(json_object_get(d, "time_s"), n ? n - 1 : 0)),
            json_number_value(json_array_get(L, 0)), pm(d, "locked_joint_deg", 0, b[2], sizeof b[2]),
            json_number_value(json_array_get(L, 1)), pm(d, "locked_joint_deg", 1, b[3], sizeof b[3]),
            json_number_value(json_array_get(L, 2)), pm(d, "locked_joint_deg", 2, b[4], sizeof b[4]));
}

static void lock_text(json_t *d, FILE *fp)
{
    json_t *ad = json_object_get(d, "active_joint_deg"), *ld = json_object_get(d, "locked_joint_deg");
#define AT(a, i) json_number_value(json_array_get(a, i))
    char b[48];
    int lh = (int)json_integer_value(json_object_get(d, "limiting_hinge"));
    char open[64];
    json_t *obj = json_object_get(d, "object_mm");
    if (json_is_number(obj))
        snprintf(open, sizeof open, "a %g mm object dropped", json_number_value(obj));
    else
        snprintf(open, sizeof open, "a hinge turning by %g deg",
                 json_number_value(json_object_get(d, "tolerance_deg")));
    const char *gov = json_string_value(json_object_get(d, "payload_governing"));
    char where[32] = "between hinges";
    if (gov && strcmp(gov, "object_drop") == 0)
        snprintf(where, sizeof where, "the finger as a whole");
    else if (lh)
        snprintf(where, sizeof where, "hinge %d", lh);
    fprintf(fp, "Lock at %g psi, hinges %s: active %.2f %.2f %.2f deg -> locked %.2f %.2f "
                "%.2f deg after pressure off\n    tip payload (%s state; the first failure "
                "below, or the opening: %s): %.0f%s g by %s, %s; the paper held 800 g without "
                "dropping it\n",
            json_number_value(json_object_get(d, "pressure_psi")),
            json_string_value(json_object_get(d, "active")), AT(ad, 0), AT(ad, 1), AT(ad, 2),
            AT(ld, 0), AT(ld, 1), AT(ld, 2),
            json_string_value(json_object_get(d, "payload_state")), open,
            json_number_value(json_object_get(d, "max_payload_g")),
            pm(d, "max_payload_g", 0, b, sizeof b), gov ? gov : "?", where);
    size_t k;
    json_t *h;
    json_array_foreach(json_object_get(d, "payload_limits"), k, h)
    {
        json_t *l = json_object_get(h, "load_g");
        int hn = (int)json_integer_value(json_object_get(h, "hinge"));
        if (json_is_number(l) && !json_object_get(h, "hinge"))
            fprintf(fp, "        %-18s %8.0f g (a %g mm object)\n",
                    json_string_value(json_object_get(h, "criterion")), json_number_value(l),
                    json_number_value(json_object_get(h, "object_mm")));
        else if (json_is_number(l) && hn)
            fprintf(fp, "        %-18s %8.0f g (hinge %d)\n",
                    json_string_value(json_object_get(h, "criterion")), json_number_value(l), hn);
        else if (json_is_number(l))
            fprintf(fp, "        %-18s %8.0f g (the stretch from %.0f mm)\n",
                    json_string_value(json_object_get(h, "criterion")), json_number_value(l),
                    json_number_value(json_object_get(h, "at_mm")));
        else
            fprintf(fp, "        %-18s %8s   %s\n",
                    json_string_value(json_object_get(h, "criterion")), "-",
                    json_string_value(json_object_get(h, "text")));
    }
    json_array_foreach(json_object_get(d, "hinges"), k, h)
        fprintf(fp, "    hinge %d: bent at %.1f degC, fixity %.3f: %.2f deg fixed, %.2f locked, "
                    "%.2f recovered\n",
                (int)json_integer_value(json_object_get(h, "hinge")),
                json_number_value(json_object_get(h, "temperature_C")),
                json_number_value(json_object_get(h, "fixity")),
                json_number_value(json_object_get(h, "fixed_deg")),
                json_number_value(json_object_get(h, "locked_deg")),
                json_number_value(json_object_get(h, "recovered_deg")));
    json_t *t = json_object_get(d, "time_to_lock_s");
    if (json_is_number(t))
        fprintf(fp, "    time to lock after switch-off: %.1f s (cooled to %.1f degC, E back to "
                    "90 %% of its ambient value)\n",
                json_number_value(t),
                json_number_value(json_object_get(d, "lock_temperature_C")));
    else
        fprintf(fp, "    time to lock: none (%s)\n",
                json_string_value(json_object_get(json_object_get(d, "locking"),
                                                  "time_to_lock")));
#undef AT
}

/* --figure FILE: the prediction's figure as SVG, atomically. */
static int write_figure(const json_t *doc, const struct predict_cli *pc)
{
    static const char *const what[] = {"heating", "bending", "lock", "transient"};
    json_t *f = pc->o.sweep ? NULL : mf_predict_figure(doc, what[pc->o.what]);
    if (!f)
        return cli_usage("predict", "--figure: %s has no figure (heating, bending and "
                         "transient have)", pc->o.sweep ? "a sweep" : what[pc->o.what]);
    mf_error err = {0};
    mf_atomic at;
    int rc = mf_atomic_open(&at, pc->figure, &err);
    if (rc == MF_OK) {
        mf_svg_figure(at.fp, f);
        rc = mf_atomic_commit(&at, &err);
    }
    json_decref(f);
    return rc == MF_OK ? CLI_OK : cli_fail(&err);
}

int cmd_predict(int argc, char **argv)
{
    if (argc < 2 || argv[1][0] == '-') {
        if (argc >= 2 && (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0)) {
            fputs(cmd_predict_usage, stdout);
            return CLI_OK;
        }
        return cli_usage("predict", "expected heating, bending, lock or transient");
    }
    static const struct option extra[] = {
        {"params", required_argument, NULL, 'P'},
        {"geometry", required_argument, NULL, 'G'},
        {"compare", required_argument, NULL, 'C'},
        {"csv", no_argument, NULL, 'c'},
        {"figure", required_argument, NULL, 'F'},
        {"voltage", required_argument, NULL, 'V'},
        {"current", required_argument, NULL, 'I'},
        {"on", required_argument, NULL, 'n'},
        {"duration", required_argument, NULL, 'd'},
        {"dt", required_argument, NULL, 't'},
        {"stop-at-tg", no_argument, NULL, 'g'},
        {"sample", required_argument, NULL, 's'},
        {"sweep", required_argument, NULL, 'S'},
        {"pressure", required_argument, NULL, 'p'},
        {"unit", required_argument, NULL, 'u'},
        {"active", required_argument, NULL, 'a'},
        {"nonlinear", no_argument, NULL, 'N'},
        {"hinge-temperature", required_argument, NULL, 'T'},
        {"tolerance", required_argument, NULL, 'L'},
        {"object", required_argument, NULL, 'O'},
        {"uncertainty", required_argument, NULL, 'U'},
        {"draws", required_argument, NULL, 'D'},
        {"seed", required_argument, NULL, 'e'},
        {"release", required_argument, NULL, 'R'},
        {"state", required_argument, NULL, 'Z'},
        {"strict", no_argument, NULL, 'X'},
        {0, 0, 0, 0}};
    struct predict_cli pc = {.longopts = extra};
    mf_error err = {0};
    int rc = mf_predict_options_init(&pc.o, argv[1], &err);
    if (rc == MF_EINVAL)
        return cli_usage("predict", "%s", err.msg);
    if (rc != MF_OK)
        return cli_fail(&err);
    struct cli_common c;
    int first;
    rc = cli_parse("predict", argc - 1, argv + 1, extra, &c, popt, &pc, &first);
    if (!rc && pc.csv && pc.o.compare)
        rc = cli_usage("predict", "--compare prints its table as text: it does not apply "
                                  "with --csv");
    if (!rc && mf_predict_check(&pc.o, &err) != MF_OK)
        rc = cli_usage("predict", "%s", err.msg);
    if (rc || first < argc - 1 || !pc.params) {
        if (!rc)
            rc = first < argc - 1
                     ? cli_usage("predict", "unexpected argument '%s'", argv[first + 1])
                     : cli_usage("predict", "--params FILE is required");
        mf_predict_options_clear(&pc.o);
        return rc < 0 ? CLI_OK : rc;
    }
    mf_params *P = NULL;
    mf_actuator a;
    mf_actuator_default(&a);
    mf_materials m;
    json_t *doc = NULL;
    char applied[160] = "";
    if (mf_params_read(pc.params, &P, &err) != MF_OK ||
        (pc.geometry && mf_actuator_load(pc.geometry, &a, &err) != MF_OK) ||
        (mf_actuator_from_params(P, &a, applied, sizeof applied),
         mf_materials_from_params(P, &a, &m, &err)) != MF_OK) {
        mf_params_free(P);
        mf_predict_options_clear(&pc.o);
        mf_error_at(&err, pc.params); /* what the parameter file lacks names it */
        return cli_fail(&err);
    }
    if (applied[0])
        fprintf(stderr, "matfit: note: the geometry as calibrated in the parameter file: %s\n",
                applied);
    if (m.assumed[0])
        cli_msg("note: not in %s, assumed: %s", pc.params, m.assumed);
    /* (the comparison is in the document with its intervals; the text
     * says it as a table of its own after the rows) */
    rc = mf_predict_json(&m, &a, &pc.o, &cli_read_global.o, &doc, &err) == MF_OK &&
                 mf_predict_intervals(P, &m, &a, &pc.o, doc, &err) == MF_OK
             ? CLI_OK
             : cli_fail(&err);
    /* what the model evaluated beyond its data, and which of two inputs it
     * took: said as `matfit eval` says it (and in the JSON's warnings) */
    size_t wi;
    json_t *wv;
    json_array_foreach(json_object_get(doc, "warnings"), wi, wv)
        cli_msg("%s: %s", json_string_value(json_object_get(wv, "severity")),
                json_string_value(json_object_get(wv, "message")));
    if (rc == CLI_OK && pc.figure)
        rc = write_figure(doc, &pc);
    struct cli_out out;
    if (rc == CLI_OK && (rc = cli_out_open(&out, c.output)) == CLI_OK) {
        if (c.json)
            rc = cli_json(out.fp, json_incref(doc));
        else if (pc.o.what == MF_PREDICT_HEATING)
            heating_text(&pc.o, &m, &a, doc, out.fp, pc.csv);
        else if (pc.o.what == MF_PREDICT_BENDING) {
            bending_text(&pc.o, &a, doc, out.fp, pc.csv);
            if (!pc.csv) /* the comparison (--compare), from the document */
                mf_report_comparison_doc(out.fp, json_object_get(doc, "comparison"));
        } else if (pc.o.what == MF_PREDICT_LOCK)
            lock_text(doc, out.fp);
        else
            transient_text(doc, out.fp, pc.csv);
        int orc = cli_out_close(&out, rc == CLI_OK);
        rc = rc == CLI_OK ? orc : rc;
    }
    json_decref(doc);
    mf_params_free(P);
    mf_predict_options_clear(&pc.o);
    return rc;
}
