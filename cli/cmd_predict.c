/* matfit predict heating|bending|lock: the actuator model on a parameter
 * file. */
#include "cli.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "matfit/actuator.h"
#include "matfit/constants.h"
#include "matfit/report_actuator.h"
#include "matfit/report.h"

const char cmd_predict_usage[] =
    "Usage: matfit predict heating|bending|lock --params FILE [OPTIONS]\n"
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
    "Common: --params FILE (required), --geometry FILE, --csv, --json,\n"
    "  -o FILE, -h.\n";

#define MAXP 32
#define MAXA 16

struct predict_opts {
    const char *params, *geometry, *compare;
    int csv;
    mf_heating_options ho;
    int bare;
    double sample[3];
    int sweep;
    double sw_a, sw_b, sw_s;
    double pressures[MAXP];
    int np;
    double unit;       /* Pa per unit */
    unsigned active[MAXA];
    int na;
    mf_bending_options bo;
    double tolerance;
};

static int parse_list(const char *arg, double *v, int max)
{
    int n = 0;
    const char *p = arg;
    while (*p && n < max) {
        char *end;
        v[n++] = strtod(p, &end);
        if (end == p)
            return -1;
        p = end;
        if (*p == ',')
            p++;
        else if (*p)
            return -1;
    }
    return *p ? -1 : n;
}

static int parse_active(const char *arg, unsigned *v, int max)
{
    int n = 0;
    const char *p = arg;
    while (*p && n < max) {
        size_t len = strcspn(p, ",");
        if (mf_hinge_set_parse(p, len, &v[n]) != MF_OK)
            return -1;
        n++;
        p += len;
        if (*p == ',')
            p++;
    }
    return n;
}

static void active_name(unsigned a, char *buf) { mf_hinge_set_name(a, buf); }

static int popt(int opt, const char *arg, void *ctx)
{
    struct predict_opts *o = ctx;
    double v[3];
    switch (opt) {
    case 'P': o->params = arg; return CLI_OK;
    case 'G': o->geometry = arg; return CLI_OK;
    case 'C': o->compare = arg; return CLI_OK;
    case 'c': o->csv = 1; return CLI_OK;
    case 'V':
        o->ho.drive = MF_DRIVE_VOLTAGE;
        o->bo.drive_V = 0;
        if (cli_number("predict", "--voltage", arg, &o->ho.value) || !(o->ho.value > 0))
            return cli_usage("predict", "--voltage takes a positive number");
        o->bo.drive_V = o->ho.value;
        return CLI_OK;
    case 'I':
        o->ho.drive = MF_DRIVE_CURRENT;
        if (cli_number("predict", "--current", arg, &o->ho.value) || !(o->ho.value > 0))
            return cli_usage("predict", "--current takes a positive number");
        return CLI_OK;
    case 'n': return cli_number("predict", "--on", arg, &o->ho.t_on);
    case 'd': return cli_number("predict", "--duration", arg, &o->ho.t_end);
    case 't': return cli_number("predict", "--dt", arg, &o->ho.dt);
    case 'g': o->ho.stop_at_tg = 1; return CLI_OK;
    case 's':
        if (sscanf(arg, "%lfx%lfx%lf", &v[0], &v[1], &v[2]) != 3 ||
            !(v[0] > 0 && v[1] > 0 && v[2] > 0))
            return cli_usage("predict", "--sample takes LxWxT in mm, e.g. 10x10x2");
        memcpy(o->sample, v, sizeof v);
        o->bare = 1;
        return CLI_OK;
    case 'S':
        if (sscanf(arg, "thickness=%lf:%lf:%lf", &o->sw_a, &o->sw_b, &o->sw_s) != 3 ||
            !(o->sw_a > 0 && o->sw_b >= o->sw_a && o->sw_s > 0))
            return cli_usage("predict", "--sweep takes thickness=A:B:STEP in mm");
        o->sweep = 1;
        return CLI_OK;
    case 'p':
        if ((o->np = parse_list(arg, o->pressures, MAXP)) <= 0)
            return cli_usage("predict", "--pressure takes numbers separated by commas");
        return CLI_OK;
    case 'u':
        if (strcmp(arg, "psi") == 0)
            o->unit = MF_PA_PER_PSI;
        else if (strcmp(arg, "kPa") == 0)
            o->unit = 1000;
        else
            return cli_usage("predict", "--unit takes psi or kPa");
        return CLI_OK;
    case 'a':
        if ((o->na = parse_active(arg, o->active, MAXA)) <= 0)
            return cli_usage("predict", "--active takes hinge digits 1-%d or "
                                        "none, separated by commas",
                             MF_HINGES);
        return CLI_OK;
    case 'N': o->bo.nonlinear = 1; return CLI_OK;
    case 'T': return cli_number("predict", "--hinge-temperature", arg, &o->bo.hinge_T_C);
    case 'L': return cli_number("predict", "--tolerance", arg, &o->tolerance);
    default: return CLI_USAGE;
    }
}

static int heating(struct predict_opts *o, const mf_materials *m,
                   const mf_actuator *a, FILE *fp, int json)
{
    mf_hinge_geom g;
    mf_hinge_of_actuator(a, &g);
    if (o->bare) {
        g = (mf_hinge_geom){o->sample[0], o->sample[1], o->sample[2], 0};
    }
    mf_error err = {0};
    if (o->sweep) {
        if (!o->bare)
            g = (mf_hinge_geom){10, 10, 2, 0};
        json_t *rows = json_array();
        if (!json && !o->csv)
            fprintf(fp, "Cooling from Tg = %.1f degC to %.1f degC (+1 K), bare "
                        "%gx%g mm sample:\n",
                        m->tg_C, a->ambient_C + 1, g.L_mm, g.W_mm);
        if (o->csv)
            fprintf(fp, "thickness_mm,cooling_time_s\n");
        for (double t = o->sw_a; t <= o->sw_b + 1e-9; t += o->sw_s) {
            g.t_mm = t;
            /* heat to Tg at a current that gets there, then cool */
            mf_heating_options ho = {MF_DRIVE_CURRENT, 0.2, 1e6, 5000, 0.25, 1};
            mf_heating_result *r = NULL;
            if (mf_heating_run(m, a, &g, &ho, &r, &err) != MF_OK)
                return cli_fail(&err);
            if (json)
                json_array_append_new(rows, json_pack("{s:f, s:o}", "thickness_mm", t,
                                                      "cooling_time_s",
                                                      mf_json_num(r->cooling_time_s)));
            else if (o->csv)
                fprintf(fp, "%g,%.4g\n", t, r->cooling_time_s);
            else
                fprintf(fp, "    thickness %5.2f mm: %7.1f s\n", t, r->cooling_time_s);
            mf_heating_result_free(r);
        }
        if (json)
            cli_json(fp, json_pack("{s:s, s:o}", "sweep", "thickness", "rows", rows));
        else
            json_decref(rows);
        return CLI_OK;
    }
    mf_heating_result *r = NULL;
    if (mf_heating_run(m, a, &g, &o->ho, &r, &err) != MF_OK)
        return cli_fail(&err);
    if (json) {
        cli_json(fp, mf_report_heating_json(r, m, &g, &o->ho));
    } else if (o->csv) {
        fprintf(fp, "time_s,temperature_C,silicone_C,current_A\n");
        for (size_t k = 0; k < r->n; k++)
            fprintf(fp, "%g,%.5g,%.5g,%.5g\n", r->t[k], r->T[k], r->Ts[k], r->I[k]);
    } else {
        fprintf(fp, "Hinge heating (%s, %gx%gx%g mm), %s %g %s for %g s, ambient "
                    "%g degC\n",
                g.encapsulated ? "encapsulated in silicone" : "bare sample", g.L_mm,
                g.W_mm, g.t_mm, o->ho.drive == MF_DRIVE_VOLTAGE ? "constant voltage"
                                                                 : "constant current",
                o->ho.value, o->ho.drive == MF_DRIVE_VOLTAGE ? "V" : "A", o->ho.t_on,
                a->ambient_C);
        fprintf(fp, "    steady state %.2f degC at %.4g A (%.3g W, R %.1f ohm)\n",
                r->steady_C, r->steady_current_A, r->steady_power_W, r->R_ss);
        if (g.encapsulated)
            fprintf(fp, "    the encapsulation's surface over it (an IR thermometer's "
                        "reading): %.1f degC\n",
                    r->steady_surface_C);
        if (isfinite(r->time_to_tg_s))
            fprintf(fp, "    time to reach Tg = %.1f degC: %.1f s\n", m->tg_C, r->time_to_tg_s);
        else
            fprintf(fp, "    Tg = %.1f degC is not reached\n", m->tg_C);
        if (isfinite(r->cooling_time_s))
            fprintf(fp, "    cooling to within 1 K of ambient after switch-off: %.1f s\n",
                    r->cooling_time_s);
        else if (isfinite(r->time_to_tg_s))
            fprintf(fp, "    not back within 1 K of ambient by t = %g s (--duration)\n",
                    o->ho.t_end);
        fprintf(fp, "    network: C1 %.3g J/K, C2 %.3g J/K, G12 %.3g W/K, H1 %.3g "
                    "W/K, H2 %.3g W/K\n",
                r->C1, r->C2, r->G12, r->H1, r->H2);
    }
    mf_heating_result_free(r);
    return CLI_OK;
}

/* The comparison with a bending recording (mf_bending_compare), said. */
static int compare(struct predict_opts *o, const mf_materials *m,
                   const mf_actuator *a, FILE *fp, json_t *doc)
{
    mf_error err = {0};
    mf_dataset *ds = NULL;
    if (cli_open(o->compare, 0, &ds, &err) != MF_OK)
        return cli_fail(&err);
    mf_bending_comparison *c = NULL;
    int rc = mf_bending_compare(m, a, &o->bo, ds, &c, &err);
    mf_dataset_free(ds);
    if (rc != MF_OK)
        return cli_fail(&err);
    if (fp)
        mf_report_comparison(fp, c, o->compare);
    if (doc)
        json_object_set_new(doc, "comparison", mf_report_comparison_json(c, o->compare));
    mf_bending_comparison_free(c);
    return CLI_OK;
}

static int bending(struct predict_opts *o, const mf_materials *m,
                   const mf_actuator *a, FILE *fp, int json)
{
    mf_error err = {0};
    double Th = mf_hinge_temperature(m, a, &o->bo);
    json_t *rows = json_array();
    if (o->csv)
        fprintf(fp, "pressure_psi,active,joint1_deg,joint2_deg,joint3_deg,tip_x_mm,"
                    "tip_y_mm,tip_angle_deg\n");
    else if (!json)
        fprintf(fp, "Bending (%s silicone; activated hinges at %.1f degC, the "
                    "others at %.1f degC)\n    %8s %6s %8s %8s %8s   %s\n",
                o->bo.nonlinear ? "Ogden" : "linearised", Th, a->ambient_C,
                o->unit == 1000 ? "kPa" : "psi", "active", "joint1", "joint2",
                "joint3", "tip x, y (mm), angle (deg)");
    for (int ia = 0; ia < o->na; ia++)
        for (int ip = 0; ip < o->np; ip++) {
            mf_bending_row row;
            double pPa = o->pressures[ip] * o->unit;
            if (mf_bending_predict(m, a, &o->bo, pPa, o->active[ia], &row, &err) != MF_OK) {
                json_decref(rows);
                return cli_fail(&err);
            }
            char an[8];
            active_name(o->active[ia], an);
            double psi = pPa / MF_PA_PER_PSI;
            if (json)
                json_array_append_new(rows, mf_report_bending_row_json(&row, o->active[ia]));
            else if (o->csv)
                fprintf(fp, "%g,%s,%.4g,%.4g,%.4g,%.4g,%.4g,%.4g\n", psi, an,
                        row.joint_deg[0], row.joint_deg[1], row.joint_deg[2],
                        row.tip_x_mm, row.tip_y_mm, row.tip_angle_deg);
            else
                fprintf(fp, "    %8g %6s %8.2f %8.2f %8.2f   %.1f, %.1f, %.1f\n",
                        o->pressures[ip], an, row.joint_deg[0], row.joint_deg[1],
                        row.joint_deg[2], row.tip_x_mm, row.tip_y_mm, row.tip_angle_deg);
        }
    if (json) {
        json_t *doc = mf_report_bending_json(Th, o->bo.nonlinear, rows);
        if (o->compare && compare(o, m, a, NULL, doc) != CLI_OK) {
            json_decref(doc);
            return CLI_INPUT;
        }
        cli_json(fp, doc);
    } else {
        json_decref(rows);
        if (o->compare && !o->csv)
            return compare(o, m, a, fp, NULL);
    }
    return CLI_OK;
}

static int lock(struct predict_opts *o, const mf_materials *m,
                const mf_actuator *a0, FILE *fp, int json)
{
    mf_actuator a = *a0;
    if (o->tolerance > 0)
        a.lock_tolerance_deg = o->tolerance;
    mf_lock_result r;
    mf_error err = {0};
    double p = o->pressures[0] * o->unit;
    if (mf_lock_predict(m, &a, &o->bo, p, o->active[0], &r, &err) != MF_OK)
        return cli_fail(&err);
    char an[8];
    active_name(o->active[0], an);
    if (json)
        cli_json(fp, mf_report_lock_json(&r, p, o->active[0], a.lock_tolerance_deg));
    else
        fprintf(fp, "Lock at %g psi, hinges %s: active %.2f %.2f %.2f deg -> locked "
                    "%.2f %.2f %.2f deg after pressure off\n    largest tip payload "
                    "before a hinge turns by %g deg: %.0f g (hinge %d); the paper "
                    "held 800 g without dropping it\n",
                p / MF_PA_PER_PSI, an, r.active_deg[0], r.active_deg[1],
                r.active_deg[2], r.locked_deg[0], r.locked_deg[1], r.locked_deg[2],
                a.lock_tolerance_deg, r.max_payload_g, r.limiting_hinge);
    return CLI_OK;
}

int cmd_predict(int argc, char **argv)
{
    if (argc < 2 || argv[1][0] == '-') {
        if (argc >= 2 && (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0)) {
            fputs(cmd_predict_usage, stdout);
            return CLI_OK;
        }
        return cli_usage("predict", "expected heating, bending or lock");
    }
    const char *what = argv[1];
    if (strcmp(what, "heating") && strcmp(what, "bending") && strcmp(what, "lock"))
        return cli_usage("predict", "unknown model '%s'; expected heating, bending "
                                    "or lock",
                         what);
    static const struct option extra[] = {
        {"params", required_argument, NULL, 'P'},
        {"geometry", required_argument, NULL, 'G'},
        {"compare", required_argument, NULL, 'C'},
        {"csv", no_argument, NULL, 'c'},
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
        {0, 0, 0, 0}};
    struct predict_opts o;
    memset(&o, 0, sizeof o);
    o.ho = (mf_heating_options){MF_DRIVE_VOLTAGE, 12, 180, 1200, 0.5, 0};
    o.bo = (mf_bending_options){0, NAN, 12, {NAN, NAN, NAN}, 0};
    o.unit = MF_PA_PER_PSI;
    int lockmode = strcmp(what, "lock") == 0;
    double dp[] = {4, 8, 12, 16, 18, 20, 24};
    if (lockmode) {
        o.pressures[0] = 24;
        o.np = 1;
        o.active[0] = 7;
        o.na = 1;
    } else {
        memcpy(o.pressures, dp, sizeof dp);
        o.np = 7;
        o.active[0] = 1;
        o.active[1] = 2;
        o.active[2] = 4;
        o.active[3] = 7;
        o.na = 4;
    }
    struct cli_common c;
    int first;
    int rc = cli_parse("predict", argc - 1, argv + 1, extra, &c, popt, &o, &first);
    if (rc)
        return rc < 0 ? CLI_OK : rc;
    if (first < argc - 1)
        return cli_usage("predict", "unexpected argument '%s'", argv[first + 1]);
    if (!o.params)
        return cli_usage("predict", "--params FILE is required");
    if (!(o.ho.dt > 0 && o.ho.t_end > 0))
        return cli_usage("predict", "--dt and --duration must be positive");
    mf_error err = {0};
    mf_params *P = NULL;
    mf_actuator a;
    mf_actuator_default(&a);
    mf_materials m;
    if (mf_params_read(o.params, &P, &err) != MF_OK ||
        (o.geometry && mf_actuator_load(o.geometry, &a, &err) != MF_OK) ||
        mf_materials_from_params(P, &a, &m, &err) != MF_OK) {
        mf_params_free(P);
        return cli_fail(&err);
    }
    if (m.assumed[0])
        cli_msg("note: not in %s, assumed: %s", o.params, m.assumed);
    struct cli_out out;
    if ((rc = cli_out_open(&out, c.output)) != CLI_OK) {
        mf_params_free(P);
        return rc;
    }
    if (strcmp(what, "heating") == 0)
        rc = heating(&o, &m, &a, out.fp, c.json);
    else if (strcmp(what, "bending") == 0)
        rc = bending(&o, &m, &a, out.fp, c.json);
    else
        rc = lock(&o, &m, &a, out.fp, c.json);
    mf_params_free(P);
    int orc = cli_out_close(&out, rc == CLI_OK);
    return rc == CLI_OK ? orc : rc;
}
