/* matfit archive add|list|show|export|remove and matfit trend: the lot
 * archive (matfit/archive.h) said as tables, CSV, SVG and JSON. */
#include "cli.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "matfit/archive.h"
#include "matfit/gnuplot.h"
#include "matfit/report.h"
#include "matfit/report_archive.h"

const char cmd_archive_usage[] =
    "Usage: matfit archive add OUT/|PARAMS.json [--lot L] [--operator O] [--date D]\n"
    "       matfit archive list | show LOT | export --csv | remove LOT --reason TEXT\n"
    "Every batch on record (docs/ARCHIVE.md). add records a batch's output folder\n"
    "(its params.json and the fits' summary statistics) or a parameter file as a\n"
    "lot: quantities with uncertainties and covariances, warnings, each input's\n"
    "SHA-256, matfit's version, the date, operator and lot name (from the options,\n"
    "else the inputs' 'lot', 'operator' and 'date' metadata, else the file's batch\n"
    "and creation date). The same inputs added again are the same lot: nothing is\n"
    "written and that is said. A lot is never deleted: remove marks it removed with\n"
    "the reason, and it no longer sets control limits. LOT is a lot's name or the\n"
    "first 8 or more hex digits of its id.\n"
    "\n"
    "  --db DB           the archive: a SQLite file (created; WAL mode, safe with\n"
    "                    concurrent writers) or postgresql://... (libpq); default\n"
    "                    $MATFIT_DB, else for add matfit-archive.db beside OUT/\n"
    "  --lot L, --operator O, --date YYYY-MM-DD   what add records the lot as\n"
    "  --reason TEXT     why a lot is removed (required by remove)\n"
    "  --csv             export: every quantity of every lot as CSV (a function's\n"
    "                    parameters a row each)\n"
    "  --json            the library's document\n"
    "  -o FILE           write the output to FILE (atomically)\n"
    "  -h, --help        this help\n";

const char cmd_trend_usage[] =
    "Usage: matfit trend QUANTITY [--at X] [--db DB] [--svg FILE] [--rules R]\n"
    "The lot-to-lot control chart of one quantity of the archive (E at 25 degC:\n"
    "'trend E --at 25'; tg_dsc, resistivity --at 25, heat_capacity, shear_modulus,\n"
    "...): each accepted lot's value with its own standard error, the centre line\n"
    "and each lot's limits centre +- 3 sqrt(tau^2 + s_i^2), tau the between-lot\n"
    "scatter (from successive differences, so a step or drift does not widen the\n"
    "limits that should catch it) separated from the lot's own s_i; lots beyond 3\n"
    "sigma set aside from the limits and estimated again (phase I). Nelson's rules\n"
    "flagged at each lot, a step or trend located by BIC, and the chance that an\n"
    "in-control series like this one fires a rule (simulated). Exits 1 when a rule\n"
    "fired, so a CI job can run it.\n"
    "\n"
    "  --at X            the point of a function quantity (its variable's unit)\n"
    "  --db DB           the archive (default $MATFIT_DB)\n"
    "  --material M      the lots of material M (needed when the archive holds\n"
    "                    several)\n"
    "  --rules R         the rules: 'all' (default: Nelson's 1-8), 'we' (Western\n"
    "                    Electric: 1, 2, 5, 6) or a list '1,2,5'\n"
    "  --svg FILE        the chart as SVG as well (atomically)\n"
    "  --json            the library's document\n"
    "  -o FILE           write the table to FILE (atomically)\n"
    "  -h, --help        this help\n";

struct aopts {
    const char *db, *lot, *oper, *date, *reason, *svg, *material, *rules;
    double at;
    int has_at, csv;
};

static int aopt(int opt, const char *arg, void *ctx)
{
    struct aopts *o = ctx;
    switch (opt) {
    case 0x401: o->db = arg; break;
    case 0x402: o->lot = arg; break;
    case 0x403: o->oper = arg; break;
    case 0x404: o->date = arg; break;
    case 0x405: o->reason = arg; break;
    case 0x406: o->csv = 1; break;
    case 0x407: o->svg = arg; break;
    case 0x408: o->material = arg; break;
    case 0x409: o->rules = arg; break;
    case 0x40a:
        if (cli_number("trend", "--at", arg, &o->at))
            return CLI_USAGE;
        o->has_at = 1;
        break;
    default: return CLI_USAGE;
    }
    return CLI_OK;
}

/* The archive location: --db, else $MATFIT_DB, else (for add) beside the
 * batch; NULL when none. */
static const char *db_of(const struct aopts *o, const char *batch, char *buf, size_t n)
{
    if (o->db)
        return o->db;
    const char *env = getenv("MATFIT_DB");
    if (env && *env)
        return env;
    if (!batch)
        return NULL;
    /* the folder the batch is in: OUT/ and OUT name one batch */
    char path[4096], dir[4096];
    snprintf(path, sizeof path, "%s", batch);
    for (size_t l = strlen(path); l > 1 && path[l - 1] == '/';)
        path[--l] = '\0';
    mf_path_dir(path, dir, sizeof dir);
    snprintf(buf, n, "%s/matfit-archive.db", dir);
    return buf;
}

static int parse(const char *cmd, int argc, char **argv, struct aopts *o, struct cli_common *c,
                 int *first)
{
    static const struct option extra[] = {
        {"db", required_argument, NULL, 0x401},       {"lot", required_argument, NULL, 0x402},
        {"operator", required_argument, NULL, 0x403}, {"date", required_argument, NULL, 0x404},
        {"reason", required_argument, NULL, 0x405},   {"csv", no_argument, NULL, 0x406},
        {"svg", required_argument, NULL, 0x407},      {"material", required_argument, NULL, 0x408},
        {"rules", required_argument, NULL, 0x409},    {"at", required_argument, NULL, 0x40a},
        {0, 0, 0, 0}};
    return cli_parse(cmd, argc, argv, extra, c, aopt, o, first);
}

/* A document said: JSON, or render(fp, doc). */
static int say(const struct cli_common *c, json_t *doc, void (*render)(FILE *, const json_t *))
{
    struct cli_out out;
    int rc = cli_out_open(&out, c->output);
    if (rc != CLI_OK) {
        json_decref(doc);
        return rc;
    }
    if (c->json)
        rc = cli_json(out.fp, json_incref(doc));
    else
        render(out.fp, doc);
    json_decref(doc);
    return cli_out_close(&out, rc == CLI_OK) != CLI_OK ? CLI_INPUT : rc;
}

static void render_added(FILE *fp, const json_t *d)
{
    const char *id = json_string_value(json_object_get(d, "id"));
    if (json_is_true(json_object_get(d, "added")))
        fprintf(fp, "added lot %s (id %.12s, tested %s, %lld input files)\n",
                json_string_value(json_object_get(d, "lot")), id,
                json_string_value(json_object_get(d, "date")),
                (long long)json_integer_value(json_object_get(d, "inputs")));
    else
        fprintf(fp, "lot %s (id %.12s) is already on record (%s): the same inputs; nothing "
                    "written\n",
                json_string_value(json_object_get(d, "lot")), id,
                json_string_value(json_object_get(d, "status")));
}

static void render_removed(FILE *fp, const json_t *d)
{
    fprintf(fp, "removed lot %s: %s\n", json_string_value(json_object_get(d, "lot")),
            json_string_value(json_object_get(d, "reason")));
}

int cmd_archive(int argc, char **argv)
{
    struct aopts o = {0};
    struct cli_common c;
    int first;
    int rc = parse("archive", argc, argv, &o, &c, &first);
    if (rc)
        return rc < 0 ? CLI_OK : rc;
    if (first >= argc)
        return cli_usage("archive", "expected add, list, show, export or remove");
    const char *sub = argv[first], *arg = first + 1 < argc ? argv[first + 1] : NULL;
    int nargs = argc - first - 1;
    static const char *const one[] = {"add", "show", "remove"};
    int wants = 0;
    for (size_t k = 0; k < 3; k++)
        wants |= strcmp(sub, one[k]) == 0;
    if (strcmp(sub, "add") && strcmp(sub, "list") && strcmp(sub, "show") &&
        strcmp(sub, "export") && strcmp(sub, "remove"))
        return cli_usage("archive", "unknown subcommand '%s' (add, list, show, export, remove)",
                         sub);
    if (nargs != wants)
        return cli_usage("archive", wants ? "%s takes one operand" : "%s takes no operand",
                         sub);
    if ((o.lot || o.oper || o.date) && strcmp(sub, "add"))
        return cli_usage("archive", "--lot, --operator and --date are add's");
    if (o.reason && strcmp(sub, "remove"))
        return cli_usage("archive", "--reason is remove's");
    if (strcmp(sub, "remove") == 0 && !o.reason)
        return cli_usage("archive", "remove needs --reason TEXT (it is kept with the lot)");
    if (strcmp(sub, "export") == 0 && !o.csv && !c.json)
        return cli_usage("archive", "export writes --csv (or --json)");
    if (o.svg || o.material || o.rules || o.has_at)
        return cli_usage("archive", "--svg, --material, --rules and --at are trend's");
    char buf[4200];
    const char *db = db_of(&o, strcmp(sub, "add") == 0 ? arg : NULL, buf, sizeof buf);
    if (!db)
        return cli_usage("archive", "no archive: --db DB, or MATFIT_DB in the environment");
    mf_error err = {0};
    mf_archive *A = NULL;
    if (mf_archive_open(db, strcmp(sub, "add") == 0 ? MF_ARCHIVE_CREATE : 0, &A, &err) != MF_OK)
        return cli_fail(&err);
    if (mf_archive_found_version(A) && mf_archive_found_version(A) < MF_ARCHIVE_SCHEMA_VERSION)
        cli_msg("archive: %s migrated from schema version %d to %d", db,
                mf_archive_found_version(A), MF_ARCHIVE_SCHEMA_VERSION);
    json_t *doc = NULL;
    if (strcmp(sub, "add") == 0) {
        mf_archive_lot_info info = {o.lot, o.oper, o.date, NULL};
        if (mf_archive_add_path(A, arg, &info, &doc, &err) == MF_OK)
            rc = say(&c, doc, render_added);
        else
            rc = cli_fail(&err);
    } else if (strcmp(sub, "list") == 0) {
        rc = (doc = mf_archive_list(A, &err)) ? say(&c, doc, mf_report_archive_list)
                                               : cli_fail(&err);
    } else if (strcmp(sub, "show") == 0) {
        rc = (doc = mf_archive_show(A, arg, &err)) ? say(&c, doc, mf_report_archive_show)
                                                    : cli_fail(&err);
    } else if (strcmp(sub, "export") == 0) {
        rc = (doc = mf_archive_export(A, &err)) ? say(&c, doc, mf_report_archive_csv)
                                                 : cli_fail(&err);
    } else {
        if (mf_archive_remove(A, arg, o.reason, &err) == MF_OK)
            rc = say(&c, json_pack("{s:s, s:s}", "lot", arg, "reason", o.reason),
                     render_removed);
        else
            rc = cli_fail(&err);
    }
    mf_archive_close(A);
    return rc;
}

int cmd_trend(int argc, char **argv)
{
    struct aopts o = {0};
    struct cli_common c;
    int first;
    int rc = parse("trend", argc, argv, &o, &c, &first);
    if (rc)
        return rc < 0 ? CLI_OK : rc;
    if (first != argc - 1)
        return cli_usage("trend", "expected one QUANTITY");
    if (o.lot || o.oper || o.date || o.reason || o.csv)
        return cli_usage("trend", "--lot, --operator, --date, --reason and --csv are "
                                  "archive's");
    if (o.svg && c.output && strcmp(o.svg, c.output) == 0)
        return cli_usage("trend", "--svg and -o name one file");
    mf_error err = {0};
    unsigned rules = MF_SPC_RULES_ALL;
    if (o.rules && mf_spc_rules_parse(o.rules, &rules, &err) != MF_OK)
        return cli_usage("trend", "%s", err.msg);
    char buf[8];
    const char *db = db_of(&o, NULL, buf, sizeof buf);
    if (!db)
        return cli_usage("trend", "no archive: --db DB, or MATFIT_DB in the environment");
    mf_archive *A = NULL;
    if (mf_archive_open(db, 0, &A, &err) != MF_OK)
        return cli_fail(&err);
    json_t *doc = mf_archive_trend(A, argv[first], o.has_at, o.at, o.material, rules, &err);
    mf_archive_close(A);
    if (!doc)
        return cli_fail(&err);
    size_t ooc = json_array_size(json_object_get(doc, "out_of_control"));
    if (o.svg) { /* drawn by gnuplot as every figure (one look) */
        json_t *fig = mf_trend_figure(doc, NULL);
        if (!fig) {
            cli_msg("trend: out of memory");
            rc = CLI_INPUT;
        } else if (mf_gnuplot_figure(fig, o.svg, &err) != MF_OK) {
            rc = cli_fail(&err);
        }
        json_decref(fig);
    }
    if (rc == CLI_OK)
        rc = say(&c, doc, mf_report_trend);
    else
        json_decref(doc);
    if (rc == CLI_OK && ooc)
        cli_msg("trend: %zu lot%s out of control", ooc, ooc == 1 ? "" : "s");
    return rc != CLI_OK ? rc : ooc ? CLI_INPUT : CLI_OK;
}
