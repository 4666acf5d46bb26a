/* matfit calibrate: the actuator's unknown constants fitted to its own
 * recordings, stored in a new parameter file (matfit/calibrate.h). */
#include "cli_read.h"

#include <stdlib.h>
#include <string.h>

#include "matfit/calibrate.h"

const char cmd_calibrate_usage[] =
    "Usage: matfit calibrate --params FILE [--heating FILE] [--bending FILE\n"
    "       [--set S]] [--geometry FILE] -o NEW.json\n"
    "Fit what the material fits and the geometry file do not give to the\n"
    "actuator's own recordings, apart from prediction: from a hinge's heating\n"
    "recording (test = actuator_heating: the IR surface temperature and the\n"
    "current under a voltage step) the neck's width (the current) and, when\n"
    "the parameter file has none, the CPLA's conductivity; from a bending\n"
    "recording, on one hinge set only, the share of the ribbed body that\n"
    "carries strain. The other hinge sets are then predicted, not fitted, and\n"
    "their error reported beside the geometry as given (the validation).\n"
    "NEW.json is the parameter file with the calibrated quantities\n"
    "(actuator_hinge_width, conductivity, actuator_body_continuity), each\n"
    "with its standard error and its recording's provenance; `matfit\n"
    "predict` and `batch` use them. A fit that does not converge or ends at a\n"
    "bound writes nothing.\n"
    "\n"
    "  --params FILE    the batch's parameter file (required)\n"
    "  --heating FILE   a hinge's heating recording (actuator_heating)\n"
    "  --bending FILE   a bending recording\n"
    "  --set S          the hinge set to calibrate on (digits, e.g. 1 or 12;\n"
    "                   default: the recording's first)\n"
    "  --geometry FILE  the actuator's geometry (docs/ACTUATOR.md; default:\n"
    "                   the paper's)\n"
    "  -o FILE          the new parameter file (required; atomically)\n"
    "  --json           the calibration as JSON on stdout\n"
    "  --json-out FILE  the JSON document as well, to FILE (atomically)\n"
    CLI_READ_USAGE
    "  -h, --help       this help\n"
    "\n"
    "Exit status: 0 calibrated, 1 bad input or a fit the data cannot support,\n"
    "2 bad usage.\n";

struct cal {
    const char *params, *heating, *bending, *geometry, *json_out, *set;
};

static int copt(int opt, const char *arg, void *ctx)
{
    struct cal *c = ctx;
    switch (opt) {
    case 'P': c->params = arg; return CLI_OK;
    case 'H': c->heating = arg; return CLI_OK;
    case 'B': c->bending = arg; return CLI_OK;
    case 'G': c->geometry = arg; return CLI_OK;
    case 'S': c->set = arg; return CLI_OK;
    case 'j': c->json_out = arg; return CLI_OK;
    default: {
        int h = cli_read_handle("calibrate", opt, arg);
        return h >= 0 ? h : CLI_USAGE;
    }
    }
}

int cmd_calibrate(int argc, char **argv)
{
    static const struct option extra[] = {
        {"params", required_argument, NULL, 'P'},
        {"heating", required_argument, NULL, 'H'},
        {"bending", required_argument, NULL, 'B'},
        {"geometry", required_argument, NULL, 'G'},
        {"set", required_argument, NULL, 'S'},
        {"json-out", required_argument, NULL, 'j'},
        CLI_READ_LONGOPTS,
        {0, 0, 0, 0}};
    struct cal c = {0};
    struct cli_common cm;
    int first;
    int rc = cli_parse("calibrate", argc, argv, extra, &cm, copt, &c, &first);
    if (rc)
        return rc < 0 ? CLI_OK : rc;
    if (first < argc)
        return cli_usage("calibrate", "unexpected operand '%s' (the recordings come with "
                         "--heating and --bending)", argv[first]);
    if (!c.params)
        return cli_usage("calibrate", "--params FILE is required");
    if (!c.heating && !c.bending)
        return cli_usage("calibrate", "nothing to calibrate on: give --heating FILE, "
                         "--bending FILE or both");
    if (!cm.output)
        return cli_usage("calibrate", "-o NEW.json is required (the new parameter file)");
    if (c.set && !c.bending)
        return cli_usage("calibrate", "--set takes effect with --bending only");
    unsigned set = 0;
    if (c.set && (mf_hinge_set_parse(c.set, strlen(c.set), &set) != MF_OK || !set ||
                  (set >> MF_HINGES))) /* a recording's hinges */
        return cli_usage("calibrate", "--set takes heated hinges as digits 1-%d, not '%s'",
                         MF_HINGES, c.set);
    mf_error err = {0};
    mf_params *P = NULL, *N = NULL;
    mf_dataset *hd = NULL, *bd = NULL;
    json_t *doc = NULL;
    char *text = NULL;
    rc = CLI_INPUT;
    if (mf_params_read(c.params, &P, &err) != MF_OK ||
        (c.heating && cli_open(c.heating, 0, &hd, &err) != MF_OK) ||
        (c.bending && cli_open(c.bending, 0, &bd, &err) != MF_OK) ||
        mf_calibrate_params(P, c.geometry, hd, bd, c.set, &N, &doc, &text, &err) != MF_OK) {
        /* a recording's own error names it; otherwise it is the parameter
         * file's (what it lacks) */
        if (!(c.heating && strstr(err.msg, c.heating)) && !(c.bending && strstr(err.msg, c.bending)))
            mf_error_at(&err, c.params);
        cli_fail(&err);
        goto done;
    }
    json_object_set_new(doc, "params_path", json_string(cm.output));
    /* the documents first: nothing is written unless every one can be */
    if (c.json_out && cli_json_file(c.json_out, json_incref(doc)) != CLI_OK)
        goto done;
    if (mf_params_write(N, cm.output, &err) != MF_OK) {
        cli_fail(&err);
        goto done;
    }
    if (cm.json)
        cli_json(stdout, json_incref(doc));
    else
        fputs(text, stdout);
    fprintf(stderr, "matfit calibrate: %s written\n", cm.output);
    rc = CLI_OK;
done:
    json_decref(doc);
    free(text);
    mf_dataset_free(hd);
    mf_dataset_free(bd);
    mf_params_free(N);
    mf_params_free(P);
    return rc;
}
