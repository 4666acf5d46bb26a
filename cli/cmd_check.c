/* matfit check NEW --against REFERENCE: gate a filament batch in CI. */
#include "cli.h"
#include "cli_history.h"

#include "matfit/check.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "matfit/consistency.h"
#include "matfit/report.h"

const char cmd_check_usage[] =
    "Usage: matfit check NEW.json --against REFERENCE.json [--tolerance FILE]\n"
    "       matfit check --consistency NEW.json\n"
    "       matfit check NEW.json --against-history DB [--rules R]\n"
    "Compare every quantity of a new batch's parameter file with a reference:\n"
    "scalars directly, functions at five points across the reference's range.\n"
    "Tolerances per quantity are relative, absolute, or in combined standard\n"
    "errors (docs/tolerances.json is the default file and documents the\n"
    "format). Prints quantity, reference, new, difference, limit and\n"
    "PASS/FAIL; exits 1 when any quantity is out of tolerance or missing.\n"
    "\n"
    "  --against FILE    the reference parameter file (required)\n"
    "  --tolerance FILE, --tolerances FILE\n"
    "                    tolerances (default: docs/tolerances.json of the\n"
    "                    checkout the binary was built in, or the installed\n"
    "                    PREFIX/share/matfit/tolerances.json; none found is an\n"
    "                    error, never a silent default)\n"
    "The two files must be of one material; a quantity missing on either side,\n"
    "or one that cannot be evaluated, fails; an empty reference fails.\n"
    "The warnings the new file carries (what its fits' data do not support)\n"
    "are listed after the table.\n"
    "  --fail-on-warning  fail as well when the new file carries a warning\n"
    "  --against-history DB  every quantity against the process: z against the\n"
    "                    between-lot distribution of DB's accepted lots (with\n"
    "                    the new lot's own uncertainty), functions at five points,\n"
    "                    beyond a limit that holds the whole gate's false alarms\n"
    "                    to 0.27 %; --rules we|all|1,2,5 adds Nelson's run rules\n"
    "                    at the new lot; exits 1 when out of control (ARCHIVE.md)\n"
    "  --consistency     whether the batch's tests agree with each other: Tg by\n"
    "                    DSC, TMA and the E(T) transition, the Joule c against\n"
    "                    the DSC's cp over the same temperatures, the\n"
    "                    resistivity against the Joule recordings' V/I; each\n"
    "                    pair's difference, combined uncertainty, allowance and\n"
    "                    verdict; exits 1 when a pair disagrees (docs/PARAMS.md)\n"
    "  --junit FILE      the result as JUnit XML as well (atomically), for CI\n"
    "                    systems that read it: a test case per quantity\n"
    "  --json            machine-readable output\n"
    "  -o FILE           write the output to FILE (atomically)\n"
    "  -h, --help        this help\n";

struct copts {
    const char *against, *tol, *junit, *history, *rules;
    int fail_on_warning, consistency;
};

static int copt(int opt, const char *arg, void *ctx)
{
    struct copts *o = ctx;
    if (opt == 'a')
        o->against = arg;
    else if (opt == 't')
        o->tol = arg;
    else if (opt == 'w')
        o->fail_on_warning = 1;
    else if (opt == 'c')
        o->consistency = 1;
    else if (opt == 0x301)
        o->junit = arg;
    else if (opt == 0x302)
        o->history = arg;
    else if (opt == 0x303)
        o->rules = arg;
    else
        return CLI_USAGE;
    return CLI_OK;
}

/* The tolerance file when none is given: beside the binary (its checkout's
 * docs/: build/matfit or build/asan/matfit → docs/tolerances.json) or
 * installed with it
 * (PREFIX/bin/matfit → PREFIX/share/matfit/tolerances.json); never the
 * working directory's, which would make the gate depend on where it runs. */
static int default_tolerances(char *out, size_t n)
{
    char exe[4096];
    ssize_t l = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (l <= 0)
        return -1;
    exe[l] = '\0';
    char *slash = strrchr(exe, '/');
    if (!slash)
        return -1;
    *slash = '\0'; /* the binary's folder */
    /* build/matfit, build/asan/matfit (the sanitizer build), PREFIX/bin */
    static const char *const rel[] = {"/../docs/tolerances.json",
                                      "/../../docs/tolerances.json",
                                      "/../share/matfit/tolerances.json"};
    for (size_t k = 0; k < 3; k++) {
        snprintf(out, n, "%s%s", exe, rel[k]);
        if (access(out, R_OK) == 0)
            return 0;
    }
    return -1;
}

/* check --consistency FILE: the pairs of matfit/consistency.h, said. */
static int check_consistency(const char *path, const struct cli_common *c)
{
    mf_error err = {0};
    mf_params *P = NULL;
    if (mf_params_read(path, &P, &err) != MF_OK)
        return cli_fail(&err);
    size_t bad = 0;
    json_t *pairs = mf_consistency_json(P, &bad);
    mf_params_free(P);
    if (!pairs) {
        cli_msg("check: out of memory");
        return CLI_INPUT;
    }
    struct cli_out out;
    int rc = cli_out_open(&out, c->output);
    if (rc != CLI_OK) {
        json_decref(pairs);
        return rc;
    }
    if (c->json) {
        rc = cli_json(out.fp, json_pack("{s:O, s:I}", "consistency", pairs, "disagree",
                                        (json_int_t)bad));
    } else {
        size_t k;
        json_t *p;
        fprintf(out.fp, "Consistency of %s (agree: |difference| <= 2 u_c + allowance)\n", path);
        json_array_foreach(pairs, k, p)
        {
            fprintf(out.fp, "  %-24s %-30s %-38s %12.6g %12.6g  diff %10.4g  u_c %9.3g  "
                            "allow %8.3g  %s\n",
                    json_string_value(json_object_get(p, "property")),
                    json_string_value(json_object_get(p, "a")),
                    json_string_value(json_object_get(p, "b")),
                    json_number_value(json_object_get(p, "value_a")),
                    json_number_value(json_object_get(p, "value_b")),
                    json_number_value(json_object_get(p, "difference")),
                    json_number_value(json_object_get(p, "u_combined")),
                    json_number_value(json_object_get(p, "allowance")),
                    json_is_true(json_object_get(p, "agree")) ? "agree" : "DISAGREE");
        }
        if (!json_array_size(pairs))
            fprintf(out.fp, "  no pair of tests of one property in the file\n");
    }
    json_decref(pairs);
    int orc = cli_out_close(&out, rc == CLI_OK);
    if (rc == CLI_OK && orc == CLI_OK && bad)
        cli_msg("check: %zu pair%s of tests disagree", bad, bad == 1 ? "" : "s");
    return rc != CLI_OK ? rc : orc != CLI_OK ? orc : bad ? CLI_INPUT : CLI_OK;
}

int cmd_check(int argc, char **argv)
{
    static const struct option extra[] = {
        {"against", required_argument, NULL, 'a'},
        {"tolerance", required_argument, NULL, 't'},
        {"tolerances", required_argument, NULL, 't'},
        {"fail-on-warning", no_argument, NULL, 'w'},
        {"consistency", no_argument, NULL, 'c'},
        {"junit", required_argument, NULL, 0x301},
        {"against-history", required_argument, NULL, 0x302},
        {"rules", required_argument, NULL, 0x303},
        {0, 0, 0, 0}};
    struct copts o = {0};
    struct cli_common c;
    int first;
    int rc = cli_parse("check", argc, argv, extra, &c, copt, &o, &first);
    if (rc)
        return rc < 0 ? CLI_OK : rc;
    if (o.history) {
        if (o.against || o.consistency || o.junit || o.tol || o.fail_on_warning)
            return cli_usage("check", "--against-history is a gate of its own (no --against, "
                                      "--consistency, --junit, --tolerances, "
                                      "--fail-on-warning)");
        return cli_check_history(argc, argv, first, o.history, o.rules, &c);
    }
    if (o.rules)
        return cli_usage("check", "--rules is --against-history's");
    if (o.junit && o.consistency)
        return cli_usage("check", "--junit is the --against gate's (--consistency has its "
                                  "own table)");
    if (first == argc - 1 && o.consistency && !o.against)
        return check_consistency(argv[first], &c);
    if (first != argc - 1 || !o.against)
        return cli_usage("check", "expected NEW.json --against REFERENCE.json, or "
                                  "--consistency NEW.json");
    if (o.consistency)
        return cli_usage("check", "--consistency takes the one file alone");
    if (o.junit && c.output && strcmp(o.junit, c.output) == 0)
        return cli_usage("check", "--junit and -o name one file");
    mf_error err = {0};
    mf_params *N = NULL, *R = NULL;
    if (mf_params_read(argv[first], &N, &err) != MF_OK ||
        mf_params_read(o.against, &R, &err) != MF_OK) {
        mf_params_free(N);
        return cli_fail(&err);
    }
    char found[4200];
    const char *tpath = o.tol;
    if (!tpath && default_tolerances(found, sizeof found) == 0)
        tpath = found;
    json_t *tol = NULL, *doc = NULL;
    if (!tpath) {
        cli_msg("check: no tolerance file beside the binary or installed with it; "
                "--tolerances FILE gives one (docs/tolerances.json documents the format)");
        rc = CLI_INPUT;
    } else if (mf_tolerances_read(tpath, &tol, &err) != MF_OK) {
        rc = cli_fail(&err);
    } else if (!(doc = mf_check_json(N, R, tol, o.fail_on_warning, argv[first], o.against))) {
        cli_msg("check: out of memory");
        rc = CLI_INPUT;
    }
    /* the library decided; here it is only said */
    struct cli_out out;
    if (doc && (rc = cli_out_open(&out, c.output)) == CLI_OK) {
        int pass = json_is_true(json_object_get(doc, "pass"));
        if (c.json)
            rc = cli_json(out.fp, json_incref(doc));
        else
            mf_report_check(out.fp, doc);
        /* the JUnit file whatever the verdict: a failing gate is what CI
         * shows from it */
        if (rc == CLI_OK && o.junit) {
            mf_atomic a;
            mf_error werr = {0};
            if (mf_atomic_open(&a, o.junit, &werr) != MF_OK) {
                rc = cli_fail(&werr);
            } else {
                mf_report_check_junit(a.fp, doc);
                if (mf_atomic_commit(&a, &werr) != MF_OK)
                    rc = cli_fail(&werr);
            }
        }
        int orc = cli_out_close(&out, rc == CLI_OK);
        rc = rc != CLI_OK ? rc : orc != CLI_OK ? orc : pass ? CLI_OK : CLI_INPUT;
    }
    json_decref(doc);
    json_decref(tol);
    mf_params_free(N);
    mf_params_free(R);
    return rc;
}
