/* The driver every fit command shares (cli/cli.h: struct fit_kind). */
#include "cli.h"

#include <stdlib.h>
#include <string.h>
#include <unistd.h>

struct fit_opts {
    const char *write_params;
    const char *json_out;
    int skip_unreadable;
    const char *material, *batch;
    cli_optfn fn;
    void *opts;
    const char *cmd;
};

static int fit_opt(int opt, const char *arg, void *ctx)
{
    struct fit_opts *f = ctx;
    switch (opt) {
    case 'W': f->write_params = arg; return CLI_OK;
    case 'j': f->json_out = arg; return CLI_OK;
    case 'U': f->skip_unreadable = 1; return CLI_OK;
    case 'M': f->material = arg; return CLI_OK;
    case 'B': f->batch = arg; return CLI_OK;
    default: {
        int h = cli_read_handle(f->cmd, opt, arg);
        if (h >= 0)
            return h;
        return f->fn ? f->fn(opt, arg, f->opts) : CLI_USAGE;
    }
    }
}

int cli_params_load(const char *path, const char *material, const char *batch,
                    mf_params **P)
{
    if (access(path, F_OK) == 0) {
        mf_error err = {0};
        if (mf_params_read(path, P, &err) != MF_OK)
            return cli_fail(&err);
        return CLI_OK;
    }
    *P = mf_params_alloc(material ? material : "", batch ? batch : "");
    return *P ? CLI_OK : CLI_INPUT;
}

int cli_run_fits(const struct fit_kind *k, int argc, char **argv,
                 const struct option *extra, cli_optfn fn, void *opts)
{
    static const struct option base[] = {
        {"write-params", required_argument, NULL, 'W'},
        {"material", required_argument, NULL, 'M'},
        {"batch", required_argument, NULL, 'B'},
        {"json-out", required_argument, NULL, 'j'},
        {"skip-unreadable", no_argument, NULL, 'U'},
        CLI_READ_LONGOPTS,
    };
    struct option *all = cli_options_join(base, sizeof base / sizeof base[0], extra);
    if (!all) {
        cli_msg("%s: out of memory", k->cmd);
        return CLI_INPUT;
    }
    struct fit_opts fo = {.fn = fn, .opts = opts, .cmd = k->cmd};
    struct cli_common c;
    int first;
    int rc = cli_parse(k->cmd, argc, argv, all, &c, fit_opt, &fo, &first);
    free(all);
    if (rc)
        return rc < 0 ? CLI_OK : rc;
    if (first >= argc)
        return cli_usage(k->cmd, "no input files");
    size_t n = (size_t)(argc - first);
    mf_dataset **ds = calloc(n, sizeof *ds);
    void **res = calloc(n, sizeof *res);
    if (!ds || !res) {
        free(ds);
        free(res);
        cli_msg("%s: out of memory", k->cmd);
        return CLI_INPUT;
    }
    int bad = 0, skipped = 0;
    size_t m = 0; /* the files read */
    for (size_t a = 0; a < n; a++) {
        const char *path = argv[first + (int)a];
        mf_error err = {0};
        size_t i = m;
        if (cli_open(path, 0, &ds[i], &err) != MF_OK) {
            if (fo.skip_unreadable) {
                /* left out, said, and the exit status will tell */
                cli_msg("skipped: %s", err.msg);
                skipped = 1;
                continue;
            }
            cli_fail(&err);
            bad = 1;
            continue;
        }
        m++;
        if (strcmp(mf_dataset_kind(ds[i]), k->test) != 0) {
            cli_msg("%s: test = %s, but 'matfit %s' needs test = %s", path,
                    mf_dataset_kind(ds[i]), k->cmd, k->test);
            bad = 1;
            continue;
        }
        res[i] = k->fit(ds[i], opts, &err);
        if (!res[i]) {
            cli_fail(&err);
            bad = 1;
            continue;
        }
        char why[256] = "";
        if (k->status(res[i], why, sizeof why) != MF_OK) {
            cli_msg("%s: the fit is not valid: %s", path, why);
            bad = 1;
        }
    }
    n = m;
    if (n == 0 && !bad) {
        cli_msg("%s: none of the input files could be read", k->cmd);
        bad = 1;
    }
    if (!bad && k->combine) {
        mf_error err = {0};
        if (k->combine(res, ds, n, opts, &err) != MF_OK) {
            cli_fail(&err);
            bad = 1;
        }
    }
    struct cli_out out;
    if (!bad && (rc = cli_out_open(&out, c.output)) == CLI_OK) {
        if (c.json)
            cli_json(out.fp, k->json(res, ds, n, opts));
        else if (k->report_all)
            k->report_all(out.fp, res, ds, n, opts);
        else
            for (size_t i = 0; i < n; i++) {
                fprintf(out.fp, "== %s\n", mf_dataset_path(ds[i]));
                k->report(out.fp, res[i]);
            }
        /* --json-out: the JSON document as well as the text (batch) */
        if (fo.json_out && cli_json_file(fo.json_out, k->json(res, ds, n, opts)) != CLI_OK)
            bad = 1;
        /* The parameter file is written only when every fit is valid and
         * every other output of the run was written: all or nothing. */
        if (fo.write_params && !bad) {
            mf_params *P = NULL;
            const char *mat = fo.material ? fo.material
                                          : mf_dataset_meta_string(ds[0], "material");
            const char *bat = fo.batch ? fo.batch
                                       : mf_dataset_meta_string(ds[0], "batch");
            mf_error err = {0};
            mf_prov *prov = mf_prov_alloc();
            int prc = CLI_OK;
            if (!prov) {
                cli_msg("%s: out of memory", k->cmd);
                prc = CLI_INPUT;
            }
            for (size_t i = 0; prc == CLI_OK && i < n; i++)
                if (mf_prov_add_dataset(prov, ds[i], &err) != MF_OK)
                    prc = cli_fail(&err);
            /* read, update and replace the file under its lock */
            int lk = prc == CLI_OK ? cli_params_lock(fo.write_params) : -1;
            if (prc == CLI_OK)
                prc = cli_params_load(fo.write_params, mat, bat, &P);
            if (prc == CLI_OK &&
                (k->to_params(P, res, ds, n, opts, prov, &err) != MF_OK ||
                 mf_params_write(P, fo.write_params, &err) != MF_OK))
                prc = cli_fail(&err);
            cli_params_unlock(lk);
            if (prc != CLI_OK)
                bad = 1;
            mf_prov_free(prov);
            mf_params_free(P);
        }
        rc = cli_out_close(&out, !bad);
    } else if (bad) {
        rc = CLI_INPUT;
    }
    for (size_t i = 0; i < n; i++) {
        if (res[i])
            k->free(res[i]);
        mf_dataset_free(ds[i]);
    }
    free(ds);
    free(res);
    if (skipped && rc == CLI_OK)
        rc = CLI_INPUT;
    return rc;
}
