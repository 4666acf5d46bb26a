/* matfit predict heating|bending|lock: the actuator model on a parameter
 * file. */
#include "cli_read.h"

#include <stdlib.h>
#include <string.h>

#include "matfit/atomic.h"
#include "matfit/gnuplot.h"
#include "matfit/predict.h"
#include "matfit/report.h"
#include "matfit/report_actuator.h"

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
    "                              each hinge alone and all: 1,2,3,123)\n"
    "  --voltage V,V,...           (or --current) one drive per hinge, 0: off\n"
    "  --nonlinear                 the silicone's Ogden section balance\n"
    "  --hinge-temperature T       instead of the heating model at --voltage\n"
    "  --compare FILE              a bending recording to compare with\n"
    "lock: cooled under pressure, then pressure off: retained angles and the\n"
    "  largest tip payload before a hinge turns by --tolerance degrees.\n"
    "  --pressure P --active SET   one of each (default 24 psi, 123)\n"
    "  --tolerance DEG             (default 1)\n"
    "  --object MM                 the held object's diameter: it drops when the\n"
    "                              tip moves by its radius (default: none stated)\n"
    "  --mount DEG                 the base axis below the horizontal (default\n"
    "                              0; 90: pointing down, as a gripper holds)\n"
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
    "  --sensitivity                 each input's share of each output's\n"
    "                                variance, ranked (--figure: a tornado)\n"
    "Common: --params FILE (required), --geometry FILE, --csv, --json,\n"
    "--figure FILE.svg (heating, transient: the history; bending: joint 1\n"
    "against the pressure per hinge set with its 95 % band; written\n"
    "atomically, as a self-contained SVG),\n"
    "  -o FILE, -h, -q (no Monte Carlo progress bar on a terminal).\n"
    "An option the model does not use is refused (exit 2), as are options\n"
    "that contradict each other. E or the resistivity beyond its fitted range\n"
    "is warned of. A hinge past the CPLA's melting onset or the silicone's\n"
    "limit, a burst or unstable silicone, a joint past 90 deg are failures\n"
    "(--strict exits 1); a runaway current is refused, naming it.\n";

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

/* The predictions' names, in MF_PREDICT_* order (the figure's and the
 * text's argument). */
static const char *const what[] = {"heating", "bending", "lock", "transient"};

/* --figure FILE: the prediction's figure as SVG, atomically. */
static int write_figure(const json_t *doc, const struct predict_cli *pc)
{
    json_t *f = pc->o.sensitivity ? mf_predict_figure(doc, "sensitivity")
                : pc->o.sweep     ? NULL
                                  : mf_predict_figure(doc, what[pc->o.what]);
    if (!f)
        return cli_usage("predict", "--figure: %s has no figure (heating, bending and "
                         "transient have)", pc->o.sweep ? "a sweep" : what[pc->o.what]);
    /* drawn by gnuplot as every figure of the report (one look) */
    mf_error err = {0};
    int rc = mf_gnuplot_figure(f, pc->figure, &err);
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
        {"mount", required_argument, NULL, 'm'},
        {"sensitivity", no_argument, NULL, 'y'},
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
    pc.o.progress = cli_progress; /* the Monte Carlo's bar on a terminal */
    mf_params *P = NULL;
    json_t *doc = NULL;
    char assumed[256] = "";
    if (mf_params_read(pc.params, &P, &err) != MF_OK) {
        mf_predict_options_clear(&pc.o);
        return cli_fail(&err);
    }
    /* the model assembled from the file (and --geometry), run, with its
     * intervals: the library's one call, as Python's matfit.predict */
    rc = mf_predict_params_json(P, pc.geometry, &pc.o, &cli_read_global.o, &doc, assumed,
                                sizeof assumed, &err);
    if (assumed[0])
        cli_msg("note: not in %s, assumed: %s", pc.params, assumed);
    if (rc != MF_OK) {
        mf_params_free(P);
        mf_predict_options_clear(&pc.o);
        /* options that do not fit the actuator (a hinge it lacks, drives
         * not one per hinge): bad usage, as the other option checks */
        if (rc == MF_EINVAL)
            return cli_usage("predict", "%s", err.msg);
        if (!pc.geometry || !strstr(err.msg, pc.geometry))
            mf_error_at(&err, pc.params); /* what the parameter file lacks names it */
        return cli_fail(&err);
    }
    const char *applied =
        json_string_value(json_object_get(json_object_get(doc, "setting"), "geometry_calibrated"));
    if (applied)
        cli_msg("note: the geometry as calibrated in the parameter file: %s", applied);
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
        else if (mf_report_predict(out.fp, doc, what[pc.o.what], pc.csv) != MF_OK)
            rc = CLI_INPUT; /* a write error: cli_out_close names it */
        int orc = cli_out_close(&out, rc == CLI_OK);
        rc = rc == CLI_OK ? orc : rc;
    }
    json_decref(doc);
    mf_params_free(P);
    mf_predict_options_clear(&pc.o);
    return rc;
}
