/* matfit info FILE...: validate raw files against FORMATS.md and say what
 * they hold. */
#include "cli_read.h"

#include <math.h>

#include "matfit/dataset.h"
#include "matfit/import.h"
#include "matfit/report.h"

const char cmd_info_usage[] =
    "Usage: matfit info [OPTIONS] FILE...\n"
    "Validate each raw file against the FORMATS.md v1 contract for its kind\n"
    "(known test, required keys and columns, at least the rows the kind\n"
    "needs) and print what it holds: kind, metadata, columns, rows, ranges.\n"
    "An instrument export is read as recorded: the format detected, its\n"
    "encoding, delimiter and decimal mark, the metadata found, each contract\n"
    "column with the export's column and unit it comes from, the segments,\n"
    "and what is still missing (then the exit status is 1).\n"
    "\n"
    CLI_READ_USAGE
    "  --write-recipe R      the recipe that reads the (one) file as it was read\n"
    "                        here, written to R (atomically): --recipe R reads\n"
    "                        the lab's next export the same way\n"
    "  --json        machine-readable output\n"
    "  -o FILE       write the output to FILE (atomically)\n"
    "  -h, --help    this help\n"
    "\n"
    "Exit status: 0 all files valid, 1 any file invalid, 2 bad usage.\n";

/* How an export was read (format, encoding, mapping, segments), said from
 * the library's description's "source". */
static void say_source(json_t *d, FILE *fp)
{
    json_t *s = json_object_get(d, "source");
    if (!s)
        return;
#define STR(o, k) json_string_value(json_object_get(o, k))
    const char *enc = STR(s, "encoding");
    fprintf(fp, "  format: %s; encoding %s; delimiter %s; decimal mark '%s'\n", STR(s, "format"),
            enc && *enc ? enc : "?", STR(s, "delimiter"), STR(s, "decimal"));
    if (STR(s, "sidecar"))
        fprintf(fp, "  sidecar: %s\n", STR(s, "sidecar"));
    size_t k;
    json_t *c;
    json_array_foreach(json_object_get(s, "mapping"), k, c)
    {
        const char *h = STR(c, "from"), *u = STR(c, "unit"), *how = STR(c, "conversion");
        fprintf(fp, "  %-22s <- %s%s%s%s%s%s%s\n", STR(c, "column"), h[0] ? "'" : "",
                h[0] ? h : "(derived)", h[0] ? "'" : "", u[0] ? " in " : "", u,
                how[0] ? ", " : "", how);
    }
    json_t *segs = json_object_get(s, "segments");
    if (json_array_size(segs) > 1) {
        fprintf(fp, "  segments: %zu\n", json_array_size(segs));
        json_array_foreach(segs, k, c)
        {
            fprintf(fp, "  %c%3zu %-10s lines %" JSON_INTEGER_FORMAT "-%" JSON_INTEGER_FORMAT,
                    json_is_true(json_object_get(c, "used")) ? '*' : ' ', k + 1,
                    STR(c, "type"), json_integer_value(json_object_get(c, "first_line")),
                    json_integer_value(json_object_get(c, "last_line")));
            if (json_is_number(json_object_get(c, "from")))
                fprintf(fp, ", %.4g -> %.4g", json_number_value(json_object_get(c, "from")),
                        json_number_value(json_object_get(c, "to")));
            fputc('\n', fp);
        }
    }
    if (STR(s, "note"))
        fprintf(fp, "  read: %s\n", STR(s, "note"));
#undef STR
}

/* Each column's range, from the library's description d. */
static void say_ranges(const mf_dataset *ds, json_t *d, FILE *fp)
{
    size_t j;
    json_t *c;
    json_array_foreach(json_object_get(d, "columns"), j, c)
    {
        const char *name = json_string_value(json_object_get(c, "name"));
        if (!json_is_true(json_object_get(c, "read")))
            fprintf(fp, "  %-22s (not used by test = %s)\n", name, mf_dataset_kind(ds));
        else
            fprintf(fp, "  %-22s %.6g .. %.6g\n", name,
                    json_number_value(json_object_get(c, "min")),
                    json_number_value(json_object_get(c, "max")));
    }
}

static int info_opt(int opt, const char *arg, void *ctx)
{
    if (opt == 'R') {
        *(const char **)ctx = arg;
        return CLI_OK;
    }
    int h = cli_read_handle("info", opt, arg);
    return h >= 0 ? h : CLI_USAGE;
}

/* --write-recipe: the library's recipe of how ds was read, atomically. */
static int write_recipe(const char *path, const mf_dataset *ds)
{
    char *text = mf_dataset_recipe(ds, &cli_read_global.o);
    if (!text) {
        cli_msg("%s: out of memory", path);
        return CLI_INPUT;
    }
    mf_error err = {0};
    mf_atomic a;
    int rc = mf_atomic_open(&a, path, &err);
    if (rc == MF_OK && fputs(text, a.fp) < 0)
        rc = mf_fail(&err, MF_EIO, "%s: cannot write", path);
    if (rc == MF_OK)
        rc = mf_atomic_commit(&a, &err);
    else if (a.fp)
        mf_atomic_abort(&a);
    free(text);
    return rc == MF_OK ? CLI_OK : cli_fail(&err);
}

int cmd_info(int argc, char **argv)
{
    struct cli_common c;
    int first;
    static const struct option extra[] = {
        CLI_READ_LONGOPTS, {"write-recipe", required_argument, NULL, 'R'}, {0, 0, 0, 0}};
    const char *recipe = NULL;
    int rc = cli_parse("info", argc, argv, extra, &c, info_opt, &recipe, &first);
    if (rc)
        return rc < 0 ? CLI_OK : rc;
    if (first >= argc)
        return cli_usage("info", "no input files");
    if (recipe && argc - first != 1)
        return cli_usage("info", "--write-recipe writes the recipe of one file, not %d",
                         argc - first);
    struct cli_out out;
    if ((rc = cli_out_open(&out, c.output)) != CLI_OK)
        return rc;
    json_t *all = json_array();
    int bad = 0;
    for (int i = first; i < argc; i++) {
        mf_error err = {0};
        mf_dataset *ds = NULL;
        if (cli_open(argv[i], MF_READ_LENIENT, &ds, &err) != MF_OK) {
            cli_fail(&err);
            bad = 1;
            continue;
        }
        json_t *d = mf_dataset_describe(ds);
        if (!d) {
            cli_msg("%s: out of memory", argv[i]);
            mf_dataset_free(ds);
            bad = 1;
            continue;
        }
        mf_error miss = {0};
        int missing = mf_dataset_source(ds) && mf_kind_known(mf_dataset_kind(ds)) &&
                      mf_dataset_missing(ds, &miss) != MF_OK;
        if (!c.json) {
            fprintf(out.fp, "%s: test = %s, %zu rows (header on line %ld)\n",
                    mf_dataset_path(ds), mf_dataset_kind(ds),
                    mf_dataset_rows(ds), mf_dataset_header_line(ds));
            for (size_t k = 0; k < mf_dataset_nmeta(ds); k++)
                fprintf(out.fp, "  # %s = %s\n", mf_dataset_meta_key(ds, k),
                        mf_dataset_meta_value(ds, k));
        }
        if (!c.json) {
            say_source(d, out.fp);
            say_ranges(ds, d, out.fp);
        }
        if (!mf_kind_known(mf_dataset_kind(ds))) {
            if (!c.json)
                fprintf(out.fp, "  test = %s is not a matfit test kind: read, not fitted\n",
                        mf_dataset_kind(ds));
        }
        if (missing) {
            json_object_set_new(d, "missing", json_string(miss.msg));
            cli_msg("%s", miss.msg);
            bad = 1;
        }
        json_array_append_new(all, d);
        if (recipe && !missing && write_recipe(recipe, ds) != CLI_OK)
            bad = 1;
        else if (recipe && missing)
            cli_msg("%s: no recipe written: the reading is not complete (above)", recipe);
        mf_dataset_free(ds);
    }
    if (c.json && !bad)
        cli_json(out.fp, json_incref(all));
    json_decref(all);
    return cli_out_close(&out, !bad);
}
