/* matfit check NEW --against-history DB: a new lot against the process
 * the archive records (matfit/archive.h), said. */
#include "cli.h"
#include "cli_history.h"

#include "matfit/archive.h"
#include "matfit/params.h"
#include "matfit/report_archive.h"

/* check NEW --against-history DB: matfit/archive.h's gate, said. */
int cli_check_history(int argc, char **argv, int first, const char *history,
                      const char *rules_text, const struct cli_common *c)
{
    if (first != argc - 1)
        return cli_usage("check", "expected NEW.json --against-history DB");
    mf_error err = {0};
    /* the gate's default: rule 1 at the family-wise limit; the run rules
     * on request, each adding its own false alarms per quantity */
    unsigned rules = MF_SPC_RULE1;
    if (rules_text && mf_spc_rules_parse(rules_text, &rules, &err) != MF_OK)
        return cli_usage("check", "%s", err.msg);
    mf_params *N = NULL;
    mf_archive *A = NULL;
    if (mf_params_read(argv[first], &N, &err) != MF_OK)
        return cli_fail(&err);
    if (mf_archive_open(history, 0, &A, &err) != MF_OK) {
        mf_params_free(N);
        return cli_fail(&err);
    }
    json_t *doc = mf_archive_check(A, N, argv[first], rules, &err);
    mf_archive_close(A);
    mf_params_free(N);
    if (!doc)
        return cli_fail(&err);
    int pass = json_is_true(json_object_get(doc, "pass"));
    struct cli_out out;
    int rc = cli_out_open(&out, c->output);
    if (rc == CLI_OK) {
        if (c->json)
            rc = cli_json(out.fp, json_incref(doc));
        else
            mf_report_history_check(out.fp, doc);
        int orc = cli_out_close(&out, rc == CLI_OK);
        rc = rc != CLI_OK ? rc : orc != CLI_OK ? orc : pass ? CLI_OK : CLI_INPUT;
    }
    json_decref(doc);
    return rc;
}

