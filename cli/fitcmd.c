/* The driver every fit command shares: options, then the library's fit set
 * (matfit/fitkind.h), its reports and the parameter file. */
#include "cli_fit.h"
#include "matfit/params.h"

#include <stdlib.h>
#include <string.h>
#include <unistd.h>

struct fit_opts {
    const char *write_params;
    const char *params;  /* --params, --params-if-present: what the kind takes */
    int params_optional;
    const char *json_out;
    int skip_unreadable, strict;
    const char *material, *batch;
    cli_optfn fn;
    void *opts;
    const mf_fitkind *kind;
    const struct option *extra;
};

/* The kind's own option (the library's setter, matfit/fitkind.h: one
 * wording for the CLI and a binding), or -1 when opt is not one. */
static int kind_opt(struct fit_opts *f, int opt, const char *arg)
{
    for (const struct option *o = f->extra; o && o->name; o++) {
        if (o->val != opt)
            continue;
        const char *w = strstr(f->kind->options ? f->kind->options : "", o->name);
        size_t len = strlen(o->name);
        if (!w || (w[len] && w[len] != ' '))
            return -1;
        mf_error err = {0};
        if (mf_fitkind_opts_set(f->kind, f->opts, o->name, arg, &err) != MF_OK)
            return cli_usage(f->kind->name, "%s", err.msg);
        return CLI_OK;
    }
    return -1;
}

static int fit_opt(int opt, const char *arg, void *ctx)
{
    struct fit_opts *f = ctx;
    switch (opt) {
    case 'W': f->write_params = arg; return CLI_OK;
    case 'j': f->json_out = arg; return CLI_OK;
    case 'U': f->skip_unreadable = 1; return CLI_OK;
    case 'S': f->strict = 1; return CLI_OK;
    case 'p': f->params = arg; f->params_optional = 0; return CLI_OK;
    case 0x202: f->params = arg; f->params_optional = 1; return CLI_OK;
    case 'M': f->material = arg; return CLI_OK;
    case 'B': f->batch = arg; return CLI_OK;
    default: {
        int h = cli_read_handle(f->kind->name, opt, arg);
        if (h < 0)
            h = kind_opt(f, opt, arg);
        if (h >= 0)
            return h;
        return f->fn ? f->fn(opt, arg, f->opts) : CLI_USAGE;
    }
    }
}

int cli_run_fits(const mf_fitkind *k, int argc, char **argv,
                 const struct option *extra, cli_optfn fn, void *opts)
{
    static const struct option base[] = {
        {"write-params", required_argument, NULL, 'W'},
        {"material", required_argument, NULL, 'M'},
        {"batch", required_argument, NULL, 'B'},
        {"json-out", required_argument, NULL, 'j'},
        {"skip-unreadable", no_argument, NULL, 'U'},
        {"strict", no_argument, NULL, 'S'},
        {"params", required_argument, NULL, 'p'},
        {"params-if-present", required_argument, NULL, 0x202},
        CLI_READ_LONGOPTS,
    };
    struct option *all = cli_options_join(base, sizeof base / sizeof base[0], extra);
    if (!all) {
        cli_msg("%s: out of memory", k->name);
        return CLI_INPUT;
    }
    struct fit_opts fo = {.fn = fn, .opts = opts, .kind = k, .extra = extra};
    struct cli_common c;
    int first;
    int rc = cli_parse(k->name, argc, argv, all, &c, fit_opt, &fo, &first);
    free(all);
    if (rc)
        return rc < 0 ? CLI_OK : rc;
    if (first >= argc)
        return cli_usage(k->name, "no input files");
    size_t n = (size_t)(argc - first);
    /* what the kind takes from a parameter file (the library's hook: the
     * modulus its Tg, a Joule fit R(T) and Tg); a kind that takes nothing
     * refuses the option rather than ignore it.  P outlives the set. */
    mf_params *PP = NULL;
    if (fo.params) {
        mf_error perr = {0};
        int prc = mf_fitkind_opts_params_file(k, opts, fo.params, fo.params_optional, &PP,
                                              &perr);
        if (prc == MF_EINVAL)
            return cli_usage(k->name, "%s", perr.msg);
        if (prc != MF_OK)
            return cli_fail(&perr);
    }
    /* the library reads, fits and judges every file (matfit/fitkind.h);
     * here only what it found is said */
    mf_fitset *set = NULL;
    mf_error serr = {0};
    if (mf_fitset_run(k, opts, (const char *const *)argv + first, n, &cli_read_global.o,
                      (fo.skip_unreadable ? MF_FITSET_SKIP_UNREADABLE : 0) |
                          (fo.strict ? MF_FITSET_STRICT : 0) | MF_FITSET_PARTIAL, &set,
                      &serr) == MF_ENOMEM && !set) {
        mf_params_free(PP);
        return cli_fail(&serr);
    }
    for (size_t i = 0; i < set->n; i++) {
        const mf_fitset_file *f = &set->file[i];
        if (f->skipped && fo.skip_unreadable && !f->ds)
            cli_msg("skipped: %s", f->msg);
        else if (!f->ok)
            cli_msg("%s", f->msg);
    }
    if (set->msg[0])
        cli_msg("%s", set->msg);
    int bad = set->bad, skipped = set->skipped;
    n = set->nread;
    if (set->failed) {
        /* a list with a bad file: the others' results on standard output,
         * each left out in "errors", exit 1; nothing is written (-o, the
         * parameter file, --json-out): they would hold a set with a file
         * missing */
        if (!bad && !c.output) {
            if (c.json)
                cli_json(stdout, mf_fitset_json(set));
            else
                mf_fitset_report(set, stdout);
        }
        if (c.output || fo.json_out || fo.write_params)
            cli_msg("%s: not written: %s failed (the others are %s)", k->name,
                    n + 1 == set->n ? "a file" : "files",
                    c.output ? "not shown either" : "shown above");
        mf_fitset_free(set);
        mf_params_free(PP);
        return CLI_INPUT;
    }
    /* Every output of the run (-o, --json-out, the parameter file) is
     * written to its temporary file first and committed together only when
     * all were written: a full disk, a file-size limit or a failed fit
     * leaves the previous files as they were, never a mix of two runs. */
    struct cli_out out;
    mf_atomic staged[3];
    memset(staged, 0, sizeof staged);
    mf_error werr = {0};
    int lk = -1;
    if (!bad && (rc = cli_out_open(&out, c.output)) == CLI_OK) {
        if (c.json)
            bad |= cli_json(out.fp, mf_fitset_json(set)) != CLI_OK;
        else
            mf_fitset_report(set, out.fp);
        if (out.to_file) {
            staged[0] = out.a; /* committed with the others below */
            out.to_file = 0;
        }
        if (!bad && fo.json_out) {
            if (mf_atomic_open(&staged[1], fo.json_out, &werr) != MF_OK)
                bad = cli_fail(&werr) != CLI_OK;
            else if (cli_json(staged[1].fp, mf_fitset_json(set)) != CLI_OK)
                bad = 1;
        }
        /* The parameter file: read, updated and staged under its lock by
         * the library, written only when every fit is valid. */
        if (fo.write_params && !bad &&
            mf_fitset_stage_params(set, fo.write_params, fo.material, fo.batch, &staged[2],
                                   &lk, &werr) != MF_OK)
            bad = cli_fail(&werr) != CLI_OK;
        if (bad) {
            for (int k = 0; k < 3; k++)
                if (staged[k].fp)
                    mf_atomic_abort(&staged[k]);
            rc = CLI_INPUT;
        } else if (mf_atomic_commit_all(staged, 3, &werr) != MF_OK) {
            rc = cli_fail(&werr);
        } else {
            rc = cli_out_close(&out, 1); /* standard output's flush */
        }
        mf_params_unlock(lk);
    } else if (bad) {
        rc = CLI_INPUT;
    }
    mf_fitset_free(set);
    mf_params_free(PP);
    if (skipped && rc == CLI_OK)
        rc = CLI_INPUT;
    return rc;
}
