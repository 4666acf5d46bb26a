/* matfit design: the actuator designed to targets (matfit/design.h). */
#include "cli.h"

#include <string.h>

#include "matfit/design.h"
#include "matfit/params.h"
#include "matfit/report_design.h"

const char cmd_design_usage[] =
    "Usage: matfit design --params P --target KEY=VALUE... --vary NAME=LO:HI...\n"
    "                     [--limit KEY<=VALUE...] [--geometry G] [--write-geometry F]\n"
    "The inverse question of predict (docs/ACTUATOR.md, \"Design\"): the neck,\n"
    "sheet, drive and pressure that give the targets, the hinge kept below the\n"
    "CPLA's melting onset and the silicone's limit, no runaway, every --limit\n"
    "held. NLopt: DIRECT-L over the ranges, then COBYLA with the constraints.\n"
    "Prints the design, each target's prediction with its 95 % interval (the\n"
    "parameter file's and the geometry's uncertainty), the limits, what is\n"
    "active and each target's sensitivity to each varied dimension. A target\n"
    "that cannot be met is said with by how much and what stops it (exit 1).\n"
    "\n"
    "  --params FILE       the parameter file (required)\n"
    "  --target KEY=VALUE  repeatable; KEY: steady_current_A steady_C\n"
    "                      steady_power_W time_to_tg_s cooling_time_s\n"
    "                      steady_resistance_ohm joint_deg tip_angle_deg\n"
    "                      max_payload_g time_to_lock_s\n"
    "  --vary NAME=LO:HI   repeatable; NAME: hinge_width_mm hinge_length_mm\n"
    "                      hinge_thickness_mm sheet_thickness_mm sheet_width_mm\n"
    "                      encap_above_mm encap_below_mm hinge1_pos_mm..\n"
    "                      voltage current pressure_psi\n"
    "  --limit KEY<=VALUE  or KEY>=VALUE, on the same outputs (a supply's current)\n"
    "  --pressure PSI, --active SET, --voltage V | --current A   what is not\n"
    "                      varied (default 24 psi, hinges 123, 12 V)\n"
    "  --geometry FILE     the actuator to start from (docs/ACTUATOR.md)\n"
    "  --write-geometry F  the design as a geometry file predict --geometry takes\n"
    "  --json              the library's document\n"
    "  -o FILE             write the output to FILE (atomically)\n"
    "  -h, --help          this help\n";

struct dopts {
    const char *params, *geometry, *write;
    mf_design_spec *s;
    mf_error err;
    int bad;
};

static int dopt(int opt, const char *arg, void *ctx)
{
    struct dopts *d = ctx;
    static const char *const kind[] = {"target", "vary", "limit", "pressure", "active",
                                       "voltage", "current"};
    if (opt == 'P') {
        d->params = arg;
        return CLI_OK;
    }
    if (opt == 'G') {
        d->geometry = arg;
        return CLI_OK;
    }
    if (opt == 'W') {
        d->write = arg;
        return CLI_OK;
    }
    if (opt >= 0x501 && opt <= 0x507) {
        if (mf_design_spec_add(d->s, kind[opt - 0x501], arg, &d->err) != MF_OK)
            return cli_usage("design", "%s", d->err.msg);
        return CLI_OK;
    }
    return CLI_USAGE;
}

int cmd_design(int argc, char **argv)
{
    static const struct option extra[] = {
        {"params", required_argument, NULL, 'P'},   {"geometry", required_argument, NULL, 'G'},
        {"write-geometry", required_argument, NULL, 'W'},
        {"target", required_argument, NULL, 0x501}, {"vary", required_argument, NULL, 0x502},
        {"limit", required_argument, NULL, 0x503},  {"pressure", required_argument, NULL, 0x504},
        {"active", required_argument, NULL, 0x505}, {"voltage", required_argument, NULL, 0x506},
        {"current", required_argument, NULL, 0x507}, {0, 0, 0, 0}};
    struct dopts d = {0};
    d.s = mf_design_spec_alloc();
    if (!d.s) {
        cli_msg("design: out of memory");
        return CLI_INPUT;
    }
    struct cli_common c;
    int first;
    int rc = cli_parse("design", argc, argv, extra, &c, dopt, &d, &first);
    if (rc) {
        mf_design_spec_free(d.s);
        return rc < 0 ? CLI_OK : rc;
    }
    if (first != argc || !d.params) {
        mf_design_spec_free(d.s);
        return cli_usage("design", first != argc ? "takes no operand" : "--params P is "
                                                                        "required");
    }
    mf_error err = {0};
    mf_params *P = NULL;
    json_t *doc = NULL;
    if (mf_params_read(d.params, &P, &err) != MF_OK ||
        mf_design_run(P, d.geometry, d.s, &doc, &err) != MF_OK) {
        mf_params_free(P);
        mf_design_spec_free(d.s);
        return err.code == MF_EINVAL ? cli_usage("design", "%s", err.msg) : cli_fail(&err);
    }
    mf_params_free(P);
    mf_design_spec_free(d.s);
    int feasible = json_is_true(json_object_get(doc, "feasible"));
    if (d.write && (rc = cli_json_file(d.write, json_incref(json_object_get(doc, "geometry")))) !=
                       CLI_OK) {
        json_decref(doc);
        return rc;
    }
    struct cli_out out;
    rc = cli_out_open(&out, c.output);
    if (rc == CLI_OK) {
        if (c.json)
            rc = cli_json(out.fp, json_incref(doc));
        else
            mf_report_design(out.fp, doc);
        int orc = cli_out_close(&out, rc == CLI_OK);
        rc = rc != CLI_OK ? rc : orc;
    }
    json_decref(doc);
    if (rc == CLI_OK && !feasible)
        cli_msg("design: a target is not met (said above)");
    return rc != CLI_OK ? rc : feasible ? CLI_OK : CLI_INPUT;
}
