/* matfit strd FILE...: fit NIST StRD problems and compare with the
 * certified values (a self-check of the least-squares core). */
#include "cli.h"

#include <stdlib.h>
#include <string.h>

#include "matfit/report.h"
#include "matfit/selfcheck.h"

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
    /* the library fits and judges; here it is only said */
    for (int i = first; i < argc && all; i++) {
        mf_error err = {0};
        json_t *doc = NULL;
        int ok = 0;
        if (mf_strd_check(argv[i], so.start, so.min_digits, &doc, &ok, &err) != MF_OK) {
            cli_fail(&err);
            bad = 1;
            continue;
        }
        bad |= !ok;
        if (!c.json)
            mf_report_strd(out.fp, doc);
        json_array_extend(all, doc);
        json_decref(doc);
    }
    if (c.json)
        cli_json(out.fp, json_incref(all));
    json_decref(all);
    /* A disagreeing fit is still a complete report: keep the output. */
    int orc = cli_out_close(&out, 1);
    return bad ? CLI_INPUT : orc;
}
