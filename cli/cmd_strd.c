/* matfit strd FILE...: fit NIST StRD problems and compare with the
 * certified values (a self-check of the least-squares core). */
#include "cli.h"

#include <stdlib.h>
#include <string.h>

#include "matfit/report.h"
#include "matfit/strd.h"

const char cmd_strd_usage[] =
    "Usage: matfit strd [OPTIONS] FILE...\n"
    "Fit NIST StRD nonlinear regression problems (the files of\n"
    "shared/external/nist/) from their certified starting points and report\n"
    "the agreement with the certified parameters, standard deviations and\n"
    "residual sum of squares, as significant digits (LRE).\n"
    "\n"
    "  --start N     1 or 2 (default: both)\n"
    "  --min-digits D  fail unless parameters agree to D digits (default 6)\n"
    "  --json        machine-readable output\n"
    "  -o FILE       write the output to FILE (atomically)\n"
    "  -h, --help    this help\n"
    "\n"
    "Exit status: 0 every fit agrees, 1 a fit failed or disagrees, 2 bad "
    "usage.\n";

struct strd_opts {
    int start;
    double min_digits;
};

static int strd_opt(int opt, const char *arg, void *ctx)
{
    struct strd_opts *o = ctx;
    double v;
    if (opt == 's') {
        if (cli_number("strd", "--start", arg, &v) || (v != 1 && v != 2))
            return cli_usage("strd", "--start takes 1 or 2");
        o->start = (int)v;
        return CLI_OK;
    }
    if (opt == 'd')
        return cli_number("strd", "--min-digits", arg, &o->min_digits);
    return CLI_USAGE;
}

int cmd_strd(int argc, char **argv)
{
    static const struct option extra[] = {
        {"start", required_argument, NULL, 's'},
        {"min-digits", required_argument, NULL, 'd'},
        {0, 0, 0, 0}};
    struct strd_opts so = {0, 6.0};
    struct cli_common c;
    int first;
    int rc = cli_parse("strd", argc, argv, extra, &c, strd_opt, &so, &first);
    if (rc)
        return rc < 0 ? CLI_OK : rc;
    if (first >= argc)
        return cli_usage("strd", "no input files");
    struct cli_out out;
    if ((rc = cli_out_open(&out, c.output)) != CLI_OK)
        return rc;
    json_t *all = json_array();
    int bad = 0;
    for (int i = first; i < argc; i++) {
        mf_error err = {0};
        mf_dataset *ds = NULL;
        mf_strd pb;
        if (mf_dataset_read(argv[i], MF_READ_ANY_KIND, &ds, &err) != MF_OK ||
            mf_strd_load(ds, &pb, &err) != MF_OK) {
            cli_fail(&err);
            mf_dataset_free(ds);
            bad = 1;
            continue;
        }
        for (int s = 1; s <= 2; s++) {
            if (so.start && s != so.start)
                continue;
            mf_lsq_result *res = mf_lsq_result_alloc(pb.n, pb.np);
            if (!res)
                break;
            int frc = mf_strd_fit(&pb, s, NULL, res, &err);
            double minv = 11, mins = 11;
            for (size_t j = 0; j < pb.np && frc == MF_OK; j++) {
                double lv = mf_lre(res->value[j], pb.certified[j]);
                double ls = mf_lre(res->se[j], pb.certified_sd[j]);
                if (lv < minv)
                    minv = lv;
                if (ls < mins)
                    mins = ls;
            }
            double lrss = mf_lre(res->chi2, pb.certified_rss);
            int ok = frc == MF_OK && minv >= so.min_digits;
            if (!ok)
                bad = 1;
            if (c.json) {
                json_t *fit = frc == MF_OK || frc == MF_ENOCONV ||
                                      frc == MF_ESINGULAR
                                  ? mf_report_lsq_json(res)
                                  : json_null();
                json_array_append_new(
                    all, json_pack("{s:s, s:s, s:i, s:b, s:f, s:f, s:f, s:o}",
                                   "problem", pb.name, "difficulty",
                                   pb.difficulty, "start", s, "ok", ok,
                                   "lre_parameters", minv, "lre_stderr", mins,
                                   "lre_rss", lrss, "fit", fit));
            } else {
                fprintf(out.fp,
                        "%-9s %-7s start %d: %s  digits: parameters %4.1f, "
                        "std. dev. %4.1f, RSS %4.1f  (%d evals)\n",
                        pb.name, pb.difficulty, s,
                        frc == MF_OK ? (ok ? "ok  " : "LOW ")
                                     : "FAIL",
                        minv, mins, lrss, res->nfev);
                if (frc != MF_OK)
                    fprintf(out.fp, "    %s\n",
                            res->reason[0] ? res->reason : err.msg);
            }
            mf_lsq_result_free(res);
        }
        mf_strd_release(&pb);
        mf_dataset_free(ds);
    }
    if (c.json)
        cli_json(out.fp, json_incref(all));
    json_decref(all);
    /* A disagreeing fit is still a complete report: keep the output. */
    int orc = cli_out_close(&out, 1);
    return bad ? CLI_INPUT : orc;
}
