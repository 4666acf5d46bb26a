/* matfit diagnose FILE...: where model and recording differ, and why. */
#include "cli_read.h"

#include <stdlib.h>
#include <string.h>

#include "matfit/report.h"
#include "matfit/diagnosis.h"
#include "matfit/report_diagnose.h"

const char cmd_diagnose_usage[] =
    "Usage: matfit diagnose [OPTIONS] FILE...\n"
    "Compare each recording with its kind's model: a joule recording with\n"
    "the lumped Equation (2), a dsc scan with the ISO 11357-2 step model at\n"
    "its Tg, a tma run with the segmented expansion of ASTM E831, a\n"
    "resistance sweep with the linear R(T), a uniaxial recording with the\n"
    "Ogden fit of its first loading, an actuator's bending recording with\n"
    "the actuator model on --params, a hinge's heating recording\n"
    "(actuator_heating) with its model. Estimate the noise floor from the\n"
    "data alone (with its AR(1) colour), fit the base model, locate where\n"
    "it and the recording differ, fit every named mechanism of the kind's\n"
    "registry (docs/DIAGNOSE.md lists them; e.g. dsc: thermal_lag,\n"
    "curved_baseline, enthalpy_relaxation, second_glass_step,\n"
    "cold_crystallisation, pan_contact), compare them by BIC and give the\n"
    "verdict: none, the mechanism, or unexplained (a mechanism whose\n"
    "parameters no such sample has is not an explanation). After the best\n"
    "mechanism a second is added when the pair gains delta BIC >= 10 and\n"
    "explains >= 90 % of the excess where the one did not (verdict a+b).\n"
    "An unexplained mismatch gets an empirical block: the best generic form\n"
    "within the located regions, not physics we know. The detection limits\n"
    "say, per mechanism, the smallest strength this recording's noise and\n"
    "protocol would show (50 % detection over noise realisations injected\n"
    "into the base fit), with protocol advice.\n"
    "\n"
    "  --params FILE   simulate the base from the parameter file (its\n"
    "                  resistivity, specific heat and h) instead of fitting it\n"
    "  --recalibrate   with --params: refit the base parameters\n"
    "  --geometry FILE a bending recording's actuator (docs/ACTUATOR.md;\n"
    "                  default: the paper's)\n"
    "                  With the DSC's tg_dsc and delta_cp in --params, the\n"
    "                  heat-capacity step is tried at the DSC's Tg and height\n"
    "                  too, by BIC; the JSON's evidence says if they agree.\n"
    "  --across-rates  the files are one sample's heating scans at several\n"
    "                  rates: name a lag between sensor and sample (Tg moving\n"
    "                  with the rate) or the glass's kinetics (with log rate)\n"
    "  --no-limits     skip the detection limits (the slow part)\n"
    "  --replicates N  noise realisations per detection limit (default 32)\n"
    "  --seed S        of those realisations (default 1): reproducible\n"
    "  --threads N     fit the mechanisms on N threads, 1 or 2 (default 2;\n"
    "                  the verdict is the same)\n"
    "  --json          machine-readable output\n"
    "  --json-out FILE the JSON document as well, to FILE (atomically)\n"
    CLI_READ_USAGE
    "  -o FILE         write the output to FILE (atomically)\n"
    "  -h, --help      this help\n"
    "\n"
    "Files are diagnosed one by one: one that cannot be (another kind, a bad\n"
    "file) is said, and in --json its entry {file, ok: false, error}.\n"
    "Exit status: 0 every diagnosis ran (whatever its verdict), 1 bad input.\n";

struct dg {
    const char *params_path, *json_out;
    mf_params *P;
    int recal, rates;
    mf_diag_options o;
};

static int dopt(int opt, const char *arg, void *ctx)
{
    struct dg *d = ctx;
    if (opt == 'P') {
        d->params_path = arg;
        return CLI_OK;
    }
    if (opt == 'r') {
        d->recal = 1;
        return CLI_OK;
    }
    if (opt == 'A') {
        d->rates = 1;
        return CLI_OK;
    }
    if (opt == 'j') {
        d->json_out = arg;
        return CLI_OK;
    }
    if (opt == 'L' || opt == 'R' || opt == 'S' || opt == 'T' || opt == 'G') {
        const char *name = opt == 'L'   ? "limits"
                           : opt == 'R' ? "replicates"
                           : opt == 'S' ? "seed"
                           : opt == 'G' ? "geometry"
                                        : "threads";
        mf_error err = {0};
        if (mf_diag_options_set(&d->o, name, opt == 'L' ? "0" : arg, &err) != MF_OK)
            return cli_usage("diagnose", "--%s: %s", opt == 'L' ? "no-limits" : name, err.msg);
        return CLI_OK;
    }
    int h = cli_read_handle("diagnose", opt, arg);
    return h >= 0 ? h : CLI_USAGE;
}

/* --across-rates: the files as one sample's scans, one document */
static int across_rates(char **paths, size_t n, const struct cli_common *c,
                        const char *json_out)
{
    mf_dataset **ds = calloc(n, sizeof *ds);
    mf_error err = {0};
    mf_dsc_rates *R = NULL;
    int rc = CLI_OK;
    if (!ds) {
        cli_msg("diagnose: out of memory");
        return CLI_INPUT;
    }
    for (size_t i = 0; rc == CLI_OK && i < n; i++)
        if (cli_open(paths[i], 0, &ds[i], &err) != MF_OK)
            rc = cli_fail(&err);
    if (rc == CLI_OK && mf_dsc_rates_fit(ds, n, &R, &err) != MF_OK)
        rc = cli_fail(&err);
    struct cli_out out;
    if (rc == CLI_OK && (rc = cli_out_open(&out, c->output)) == CLI_OK) {
        json_t *doc = mf_report_dsc_rates_json(R, (const char *const *)paths);
        if (c->json)
            cli_json(out.fp, json_incref(doc));
        else
            mf_report_dsc_rates(out.fp, R, (const char *const *)paths);
        int ok = !json_out || cli_json_file(json_out, json_incref(doc)) == CLI_OK;
        json_decref(doc);
        rc = cli_out_close(&out, ok);
    }
    mf_dsc_rates_free(R);
    for (size_t i = 0; i < n; i++)
        mf_dataset_free(ds[i]);
    free(ds);
    return rc;
}

int cmd_diagnose(int argc, char **argv)
{
    static const struct option extra[] = {
        {"params", required_argument, NULL, 'P'},
        {"recalibrate", no_argument, NULL, 'r'},
        {"across-rates", no_argument, NULL, 'A'},
        {"json-out", required_argument, NULL, 'j'},
        {"no-limits", no_argument, NULL, 'L'},
        {"replicates", required_argument, NULL, 'R'},
        {"seed", required_argument, NULL, 'S'},
        {"threads", required_argument, NULL, 'T'},
        {"geometry", required_argument, NULL, 'G'},
        CLI_READ_LONGOPTS,
        {0, 0, 0, 0}};
    struct dg d = {0};
    mf_diag_options_default(&d.o);
    d.o.threads = 2;
    struct cli_common c;
    int first;
    int rc = cli_parse("diagnose", argc, argv, extra, &c, dopt, &d, &first);
    if (rc)
        return rc < 0 ? CLI_OK : rc;
    if (first >= argc)
        return cli_usage("diagnose", "no input files");
    mf_error err = {0};
    if (d.params_path && mf_params_read(d.params_path, &d.P, &err) != MF_OK)
        return cli_fail(&err);
    if (d.rates) {
        mf_params_free(d.P);
        return across_rates(argv + first, (size_t)(argc - first), &c, d.json_out);
    }
    struct cli_out out;
    if ((rc = cli_out_open(&out, c.output)) != CLI_OK) {
        mf_params_free(d.P);
        return rc;
    }
    json_t *all = json_array();
    int bad = 0;
    for (int i = first; i < argc; i++) {
        mf_dataset *ds = NULL;
        mf_diagnosis *dg = NULL;
        if (cli_open(argv[i], 0, &ds, &err) != MF_OK ||
            mf_diagnosis_run(ds, d.P, d.recal, &d.o, &dg, &err) != MF_OK) {
            /* file by file: one that cannot be diagnosed (another kind, a
             * bad file) says why in its entry; the others stand */
            cli_fail(&err);
            bad = 1;
            json_array_append_new(all, json_pack("{s:s, s:b, s:s}", "file", argv[i], "ok", 0,
                                                 "error", err.msg));
        } else {
            if (c.json || d.json_out) {
                json_t *doc = mf_diagnosis_json(dg, ds);
                json_array_append_new(all, doc);
            }
            if (!c.json) {
                fprintf(out.fp, "== %s\n", argv[i]);
                mf_report_diagnose(out.fp, &dg->m, dg->r);
            }
        }
        mf_diagnosis_free(dg);
        mf_dataset_free(ds);
    }
    /* one file: its document; several: the array, a failed file's entry
     * among them (on standard output only: -o and --json-out are written
     * when every file was diagnosed) */
    int several = argc - first > 1;
    json_t *doc = several ? all : json_array_get(all, 0);
    if (c.json && (!bad || (several && !out.to_file)))
        cli_json(out.fp, json_incref(doc));
    if (d.json_out && !bad && cli_json_file(d.json_out, json_incref(doc)) != CLI_OK)
        bad = 1;
    if (bad && several && (out.to_file || d.json_out))
        cli_msg("diagnose: not written: a file could not be diagnosed");
    json_decref(all);
    mf_params_free(d.P);
    return cli_out_close(&out, !bad);
}
